"""The damped roots of many sets without a state-matrix eigensolver: certified Aberth-Newton.

In the undamped modal coordinates of a set (``phi^T M phi = I``) the damped eigenvalues are
the 2n roots of the monic polynomial ``p(lambda) = det Q(lambda)``,
``Q = lambda^2 I + lambda Cm + Km`` (``Cm = phi^T C phi``, ``Km = phi^T K phi``): the
eigenvalues of the first-order state matrix.  Its real coefficients come once per set from
a Laplace expansion of Q with polynomial entries (products of whole arrays over a block of
sets); each mode's root is then found by Aberth-Ehrlich steps (Newton's method on p divided
by the other iterates' factors, so two modes never settle on one root) from the mode's own
decoupled root, evaluated by Horner's rule: no LAPACK call per set.

A row is *certified* only when its roots are proven complete and accurate; every other row
goes back to ``numpy.linalg.eigvals`` (the caller's fallback):

* A monic polynomial of degree N = 2n has a root within ``N |p(z) / p'(z)|`` of any z
  (``p'/p = sum_k 1 / (z - r_k)``).  With the rounding of the coefficients and of Horner's
  rule bounded (:func:`_certify`), each found root z_j, and its conjugate, has a true root
  within a proven radius R_j.
* The 2n disks are pairwise disjoint, so they hold 2n distinct roots: all of them, every
  one simple, n complex-conjugate pairs and no real root.
* ``R_j <= `` :data:`_ACCURACY` ``|z_j|`` and ``|Im z_j| - R_j > `` :data:`_REAL` times
  the largest ``|root|``: ``modal_analysis`` (which calls a root real when ``|Im| <= 1e-9``
  times the largest) sees the same n complex pairs.
"""

import numpy as np

__all__ = ["damped_roots", "characteristic_polynomial"]

#: Sets per block of the iteration: large enough that numpy's per-call overhead is small
#: (the roots of 10^5 sets took 1.3x the CPU time in blocks of 1024, 2.5x in 256; 4096 and
#: 8192 were alike).
_BLOCK = 4096
#: A row is tried for certification one step after its Newton quotients are below this
#: times |z| (the convergence is cubic: that step nears round-off); a row not certified
#: within _MAX_ITER steps goes to the eigensolver.
_CLOSE = 1e-4
_MAX_ITER = 12
#: The largest proven radius, relative to |z|, of a certified root.  It is a worst-case
#: bound; the actual differences from the eigensolver are round-off (~1e-14, see the tests).
_ACCURACY = 1e-10
#: Upper roots are kept this far (relative to the largest |root|, at least 1 rad/s) from the
#: real axis, 1000 times modal_analysis's 1e-9 test: its roots are classified alike.
_REAL = 1e-6


def _rounding(n):
    """Relative bound (times the magnitude expansion) on the rounding of p and p'.

    A coefficient is a sum of products along the expansion: n levels, each one
    multiplication, at most 2 additions of the product of polynomials and n - 1 of the
    Laplace sum, so at most n (n + 2) rounded real operations; each step of Horner's rule
    in complex arithmetic (a multiplication, within sqrt(2) gamma_2, and an addition) at
    most 4 more, over 2n steps, and as many again for p', whose recurrence also carries
    p's.  In units of the unit round-off u = eps / 2, with 1 % for the second-order terms
    of gamma_k = k u / (1 - k u).
    """
    return 1.01 * (n * (n + 2) + 16 * n) * np.finfo(float).eps / 2


def damped_roots(Cm, Km):
    """The upper damped roots of each set, and whether each row is certified.

    Parameters
    ----------
    Cm, Km : ndarray (m, n, n)
        ``phi^T C phi`` [1/s] and ``phi^T K phi`` [1/s^2], symmetric.

    Returns
    -------
    roots : ndarray of complex (m, n)
        One root of each conjugate pair [rad/s], ``Im > 0``, in the order of the modes
        they started from (not yet assigned to modes: that is the caller's projection).
    certified : ndarray of bool (m,)
        Rows whose roots are proven complete and accurate (see the module notes).
    """
    m, n = Cm.shape[:2]
    roots = np.full((m, n), np.nan, complex)
    certified = np.zeros(m, bool)
    coef = characteristic_polynomial(Cm, Km)
    scale = characteristic_polynomial(Cm, Km, absolute=True)
    with np.errstate(all="ignore"):  # a NaN row is not certified
        z = _start(Cm, Km)
        for start in range(0, m, _BLOCK):
            part = slice(start, start + _BLOCK)
            roots[part], certified[part] = _block_roots(z[part], coef[:, part], scale[:, part])
    return roots, certified


def characteristic_polynomial(Cm, Km, absolute=False):
    """Coefficients (2n + 1, m), constant term first, of ``det(lambda^2 I + lambda Cm + Km)``.

    ``absolute=True``: the same expansion of the entries' magnitudes with every term added
    (the permanent of ``|Q|``: the scale of the rounding of the coefficients and of Horner's
    rule).
    """
    n = Cm.shape[-1]
    if absolute:
        Cm, Km = np.abs(Cm), np.abs(Km)
    one = np.ones((1, Cm.shape[0]))
    entries = [[np.concatenate([Km[None, :, a, b], Cm[None, :, a, b]] + ([one] if a == b else []))
                for b in range(n)] for a in range(n)]
    memo = {}

    def det(rows, cols):
        r = rows[0]
        if len(rows) == 1:
            return entries[r][cols[0]]
        if (rows, cols) not in memo:
            total = np.zeros((2 * len(rows) + 1, one.shape[1]))
            for i, col in enumerate(cols):
                term = _times(entries[r][col], det(rows[1:], cols[:i] + cols[i + 1:]))
                if i % 2 == 0 or absolute:
                    total[:len(term)] += term
                else:
                    total[:len(term)] -= term
            memo[rows, cols] = total
        return memo[rows, cols]

    every = tuple(range(n))
    return det(every, every)


def _times(p, q):
    """Product of two stacks of polynomials (deg + 1, m), constant term first."""
    out = np.zeros((len(p) + len(q) - 1, p.shape[1]))
    for i in range(len(p)):
        out[i:i + len(q)] += p[i] * q
    return out


def _block_roots(z, coef, scale):
    """Roots (b, n) and certified (b,) of one block, from the start values z (b, n) and the
    coefficients (N + 1, b): Aberth-Ehrlich steps; a row whose Newton quotients were below
    :data:`_CLOSE` ``|z|`` before its last step is certified if it can be (its quotients are
    then near round-off), else it steps on, up to :data:`_MAX_ITER` steps."""
    b, n = z.shape
    roots = np.full((b, n), np.nan, complex)
    certified = np.zeros(b, bool)
    rows = np.arange(b)  # the rows still iterating, and whether each may be certified now
    close = np.zeros(b, bool)
    for _ in range(_MAX_ITER):
        p, dp = _horner(coef, z)
        newton = p / dp
        done = ~np.all(np.isfinite(newton), axis=-1)  # no root from here: not certified
        if close.any():
            zc, ok = _certify(z[close], p[close], dp[close], scale[:, close])
            mine = rows[close][ok]
            roots[mine], certified[mine] = zc[ok], True
            done[np.flatnonzero(close)[ok]] = True
        if done.any():
            keep = ~done
            rows, z, newton = rows[keep], z[keep], newton[keep]
            coef, scale = coef[:, keep], scale[:, keep]
            if not rows.size:
                break
        close = np.all(_square(newton) <= _CLOSE**2 * _square(z), axis=-1)
        z = z - _aberth(z, newton)
    return roots, certified


def _square(z):
    """|z|^2 without the square root (or the overflow guard) of numpy's complex abs."""
    return z.real**2 + z.imag**2


def _horner(coef, z):
    """``p(z), p'(z)`` (b, n) of the monic polynomials coef (N + 1, b), constant term first."""
    p = np.ones_like(z)
    dp = np.zeros_like(z)
    for k in range(len(coef) - 2, -1, -1):
        dp = dp * z + p
        p = p * z + coef[k][:, None]
    return p, dp


def _start(Cm, Km):
    """Start values (b, n): each mode's decoupled root ``mu_j`` with the second-order
    correction of its coupling to the others, ``sum_k Q_jk^2 / Q_kk`` over ``dQ_jj``
    (the Schur complement of the other modes at ``mu_j``, one Newton step)."""
    n = Cm.shape[-1]
    cd, kd = np.einsum("...ii->...i", Cm), np.einsum("...ii->...i", Km)
    mu = -cd / 2 + 1j * np.sqrt(np.abs(kd - cd**2 / 4))
    shift = np.zeros_like(mu)
    for other in range(n):
        coupling = mu * Cm[:, :, other] + Km[:, :, other]  # Q_j,other(mu_j)
        term = coupling**2 / (mu * (mu + cd[:, other:other + 1]) + kd[:, other:other + 1])
        term[:, other] = 0  # the mode itself (0 / 0 when it is decoupled)
        shift += np.where(np.isfinite(term), term, 0)  # two equal decoupled roots: mu
    return mu + shift / (2 * mu + cd)


def _aberth(z, newton):
    """The Aberth-Ehrlich step (b, n) from the Newton quotients ``p / p'``: Newton on p over
    the other iterates' factors (the other upper roots and every conjugate).

    A root z_k and its conjugate pull as the real quadratic ``q_k = (z - z_k)(z - conj z_k)``:
    ``1 / (z - z_k) + 1 / (z - conj z_k) = q_k' / q_k``, with ``q_k' = 2 (z - Re z_k)``;
    z_j's own conjugate pulls as ``1 / (2 i Im z_j)``.
    """
    n = z.shape[-1]
    x2, r2 = 2 * z.real, z.real**2 + z.imag**2
    pull = -0.5j / z.imag  # 1 / (z - conj z) = 1 / (2 i Im z)
    for k in range(n):  # (b, n) arrays: a third faster than one (b, n, n) array
        q = z * (z - x2[:, k:k + 1]) + r2[:, k:k + 1]
        term = (2 * z - x2[:, k:k + 1]) * np.conj(q) / (q.real**2 + q.imag**2)  # q' / q
        term[:, k] = 0  # z_k itself (0 / 0)
        pull = pull + term
    return newton / (1 - newton * pull)


def _certify(z, p, dp, scale):
    """The roots z (r, n) with ``Im > 0`` (a conjugate found stands for its pair), and the
    rows (r,) proven complete and accurate (module notes), from p and p' at z and the
    coefficients ``scale`` (N + 1, r) of the magnitude expansion.

    The rounding of each coefficient is at most :func:`_rounding` times its magnitude
    expansion, and so is Horner's rule's times ``sum_k |a_k| |z|^k``, itself at most the
    magnitude expansion at ``|z|``: p and p' err by at most ``eps S(|z|)``, ``eps S'(|z|)``.
    """
    n = z.shape[-1]
    z = np.where(z.imag < 0, np.conj(z), z)
    bound, dbound = _horner(scale, np.abs(z))
    eps = _rounding(n)
    slope = np.abs(dp) - eps * dbound
    radius = np.where(slope > 0, 2 * n * (np.abs(p) + eps * bound) / slope, np.inf)
    top = np.maximum(np.abs(z).max(axis=-1, keepdims=True), 1.0)  # modal_analysis's scale
    ok = np.all((radius <= _ACCURACY * np.abs(z)) & (z.imag - radius > _REAL * top), axis=-1)
    # disjoint disks: z_i apart from z_j (i != j) and from every conjugate (the conjugate of
    # z_i itself is covered above: Im z_i > R_i)
    for k in range(n):
        apart = radius + radius[:, k:k + 1]
        clear = np.abs(z - z[:, k:k + 1]) > apart
        clear[:, k] = True
        ok &= np.all(clear & (np.abs(z - np.conj(z[:, k:k + 1])) > apart), axis=-1)
    return z, ok & np.all(np.isfinite(z), axis=-1)
