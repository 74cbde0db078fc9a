"""The damped roots of many sets without a state-matrix eigensolver: certified Newton.

In the undamped modal coordinates of a set (``phi^T M phi = I``) the damped eigenvalues are
the 2n roots of the monic polynomial ``f(lambda) = det Q(lambda)``,
``Q = lambda^2 I + lambda Cm + Km`` (``Cm = phi^T C phi``, ``Km = phi^T K phi``): the
eigenvalues of the first-order state matrix.  For each mode j Newton's method on f starts
from the mode's own decoupled root ``-c_jj / 2 + i sqrt(k_jj - c_jj^2 / 4)``; f and f' come
from a Laplace expansion of Q carried with its derivative (products of whole arrays over a
block of sets, no LAPACK call per root).

A row is *certified* only when its roots are proven complete and accurate; every other row
goes back to ``numpy.linalg.eigvals`` (the caller's fallback):

* A monic polynomial of degree N = 2n has a root within ``N |f(z) / f'(z)|`` of any z
  (``f'/f = sum_k 1 / (z - r_k)``).  With the rounding of the expansion bounded by the same
  expansion of ``|Q|`` (:data:`_ROUNDING`), each found root z_j, and its conjugate, has a
  true root within a proven radius R_j.
* The 2n disks are pairwise disjoint, so they hold 2n distinct roots: all of them, every
  one simple, n complex-conjugate pairs and no real root.
* ``R_j <= `` :data:`_ACCURACY` ``|z_j|`` and ``Im z_j - R_j > `` :data:`_REAL` times the
  largest |root|: the roots are as accurate as the eigensolver's, and ``modal_analysis``
  (which calls a root real when ``|Im| <= 1e-9`` times the largest) sees n complex pairs.
"""

import numpy as np

__all__ = ["damped_roots"]

#: Sets per block: the few dozen (block, n) intermediates of the expansion stay in the cache.
_BLOCK = 1024
#: A row takes one more step once its Newton quotients are below this times |z| (the
#: convergence is cubic: that step reaches round-off); a row not there within _MAX_ITER
#: steps is not certified.
_CLOSE = 1e-5
_MAX_ITER = 12
#: A proven radius of at most this relative size: the eigensolver's own error on these
#: roots is ~cond * eps * |A| (1e-13 relative and more), and the one-set comparison in the
#: tests asks 1e-9.
_ACCURACY = 1e-11
#: The upper roots are kept this far (relative to the largest |root|) from the real axis,
#: 1000 times modal_analysis's 1e-9 test: the eigensolver's roots are classified alike.
_REAL = 1e-6


def _rounding(n):
    """Relative bound on the rounding of the expansion: each of its products takes at most
    n - 1 multiplications and n additions, plus the ~4 operations forming an entry (and one
    more for the derivative); a complex operation errs by at most sqrt(2) eps."""
    return np.sqrt(2) * (2 * n + 5) * np.finfo(float).eps


def damped_roots(w2, Cm, Km):
    """The upper damped roots of each set, by Newton's method, and whether each row is certified.

    Parameters
    ----------
    w2 : ndarray (m, n)
        Undamped ``w^2`` [rad^2/s^2] (only for the start values' order: mode j starts from
        its own decoupled root).
    Cm, Km : ndarray (m, n, n)
        ``phi^T C phi`` [1/s] and ``phi^T K phi`` [1/s^2], symmetric.

    Returns
    -------
    roots : ndarray of complex (m, n)
        One root of each conjugate pair [rad/s], ``Im > 0``, in the modes' start order
        (not yet assigned to modes).
    certified : ndarray of bool (m,)
        Rows whose roots are proven complete and accurate (see the module notes).
    """
    m, n = w2.shape
    roots = np.full((m, n), np.nan, complex)
    certified = np.zeros(m, bool)
    for start in range(0, m, _BLOCK):
        part = slice(start, start + _BLOCK)
        roots[part], certified[part] = _block_roots(Cm[part], Km[part])
    return roots, certified


def _block_roots(Cm, Km):
    """Roots (b, n) and certified (b,) of one block: Aberth-Ehrlich steps until a row's
    Newton quotients are below :data:`_CLOSE` ``|z|``, one more step, then the row is
    certified at that last point (where its quotients are at round-off)."""
    b, n = Cm.shape[:2]
    c = np.moveaxis(Cm, 0, -1)[..., None]  # (n, n, b, 1): entries broadcast over the roots
    k = np.moveaxis(Km, 0, -1)[..., None]
    cd = np.einsum("ii...->...i", c[..., 0])  # (b, n) diagonal
    kd = np.einsum("ii...->...i", k[..., 0])
    roots = np.full((b, n), np.nan, complex)
    certified = np.zeros(b, bool)
    with np.errstate(all="ignore"):
        z = _start(c, k, cd, kd)
        rows = np.arange(b)  # the rows still iterating, and whether each takes its last step
        last = np.zeros(b, bool)
        for _ in range(_MAX_ITER):
            f, df = _det(_entries(z, c, k))
            newton = f / df
            if last.any():
                magnitudes = _entries(z[last], c[:, :, last], k[:, :, last], absolute=True)
                roots[rows[last]], certified[rows[last]] = _certify(
                    z[last], newton[last], df[last], magnitudes)
            # a NaN quotient also ends the row (it is then not certified)
            close = np.all(~(np.abs(newton) > _CLOSE * np.abs(z)), axis=-1)
            if last.any():
                keep = ~last
                rows, z, newton, close = rows[keep], z[keep], newton[keep], close[keep]
                c, k = c[:, :, keep], k[:, :, keep]
                if not rows.size:
                    break
            z = z - _aberth(z, newton)
            last = close
        roots[rows] = z  # not converged in _MAX_ITER steps: not certified
    return roots, certified


def _start(c, k, cd, kd):
    """Start values (b, n): each mode's decoupled root ``mu_j`` with the second-order
    correction of its coupling to the others, ``sum_k Q_jk^2 / Q_kk`` over ``dQ_jj``
    (the Schur complement of the other modes at ``mu_j``, one Newton step)."""
    n = cd.shape[-1]
    mu = -cd / 2 + 1j * np.sqrt(np.abs(kd - cd**2 / 4))
    shift = np.zeros_like(mu)
    for other in range(n):
        coupling = mu * c[:, other, :, 0].T + k[:, other, :, 0].T  # Q_j,other(mu_j)
        coupling[:, other] = 0
        shift += coupling**2 / (mu * (mu + cd[:, other:other + 1]) + kd[:, other:other + 1])
    return mu + shift / (2 * mu + cd)


def _aberth(z, newton):
    """The Aberth-Ehrlich step (b, n) from the Newton steps ``f / f'``: Newton on f divided
    by the other iterates' factors (the other upper roots and every conjugate), so that two
    modes' iterates repel each other instead of meeting at one root."""
    n = z.shape[-1]
    near = _reciprocal(z[:, :, None] - z[:, None, :])  # (b, j, k)
    near[:, np.arange(n), np.arange(n)] = 0
    pull = near.sum(axis=-1) + _reciprocal(z[:, :, None] - np.conj(z[:, None, :])).sum(axis=-1)
    return newton / (1 - newton * pull)


def _reciprocal(w):
    """1 / w by its conjugate over |w|^2 (numpy's complex division is ~8x slower)."""
    return np.conj(w) / (w.real**2 + w.imag**2)


def _entries(z, c, k, absolute=False):
    """Q and dQ/dlambda at z as nested lists of (b, r) arrays (or their magnitude bounds)."""
    n = len(c)
    if absolute:
        z, c, k = np.abs(z), np.abs(c), np.abs(k)
    Q = [[None] * n for _ in range(n)]
    dQ = [[None] * n for _ in range(n)]
    for a in range(n):
        Q[a][a] = z * (z + c[a, a]) + k[a, a]
        dQ[a][a] = 2 * z + c[a, a]
        for b in range(a + 1, n):
            Q[a][b] = Q[b][a] = z * c[a, b] + k[a, b]
            dQ[a][b] = dQ[b][a] = c[a, b]
    return Q, dQ


def _det(entries, signed=True):
    """``(det Q, d det Q / dlambda)`` by Laplace expansion along the first remaining row,
    every minor computed once; ``signed=False`` adds every term (the bound of the expansion
    of |Q|)."""
    Q, dQ = entries
    memo = {}

    def det(rows, cols):
        r = rows[0]
        if len(rows) == 1:
            return Q[r][cols[0]], dQ[r][cols[0]]
        if (rows, cols) not in memo:
            value = deriv = None
            for i, col in enumerate(cols):
                d, dd = det(rows[1:], cols[:i] + cols[i + 1:])
                term, dterm = Q[r][col] * d, dQ[r][col] * d + Q[r][col] * dd
                if value is None:
                    value, deriv = term, dterm
                elif i % 2 == 0 or not signed:
                    value, deriv = value + term, deriv + dterm
                else:
                    value, deriv = value - term, deriv - dterm
            memo[rows, cols] = value, deriv
        return memo[rows, cols]

    every = tuple(range(len(Q)))
    return det(every, every)


def _certify(z, newton, df, magnitudes):
    """The roots z (r, n) with ``Im > 0`` (a conjugate found stands for its pair), and the
    rows (r,) proven complete and accurate (module notes), from the Newton quotients
    ``f / f'`` and f' at z; ``magnitudes``: :func:`_entries` of |Q| there."""
    n = z.shape[-1]
    z = np.where(z.imag < 0, np.conj(z), z)  # the same pair of roots
    bound, dbound = _det(magnitudes, signed=False)
    eps = _rounding(n)
    slope = np.abs(df) - eps * dbound
    # |f| + rounding over |f'| - rounding, with |f| = |newton| |f'|
    radius = np.where(slope > 0, 2 * n * (np.abs(newton * df) + eps * bound) / slope, np.inf)
    scale = np.abs(z).max(axis=-1, keepdims=True)
    ok = np.all((radius <= _ACCURACY * np.abs(z)) & (z.imag - radius > _REAL * scale), axis=-1)
    # disjoint disks: z_i apart from z_j (i != j) and from every conjugate (the conjugate of
    # z_i itself is covered above: Im z_i > R_i)
    apart = radius[:, :, None] + radius[:, None, :]
    other = ~np.eye(n, dtype=bool)
    ok &= np.all((np.abs(z[:, :, None] - z[:, None, :]) > apart) | ~other, axis=(-2, -1))
    ok &= np.all(np.abs(z[:, :, None] - np.conj(z[:, None, :])) > apart, axis=(-2, -1))
    return z, ok & np.all(np.isfinite(z), axis=-1)
