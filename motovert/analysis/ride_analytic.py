"""Random-road variances in closed form, batched over parameter sets (ISO 8608, w = 2).

For waviness w = 2 the road's temporal velocity is white: one-sided PSD
``(2 pi f)^2 G(f) = 4 pi^2 n0^2 Gd(n0) V``, i.e. white noise ``u(t)`` of intensity
``W = 2 pi^2 n0^2 Gd(n0) V`` (``E[u(t) u(t')] = W delta(t - t')``); the front wheel sees
``u(t)``, the rear ``u(t - tau)``, ``tau = wheelbase / V``.  An output's response to the
road displacement of one wheel is ``H(s) = sum_k R_k / (s - lambda_k) + P0 + s P1`` (the
poles and residues of :func:`residues`); driven by road velocity it is
``H(s) / s = H(0) / s + sum_k (R_k / lambda_k) / (s - lambda_k)``.  So the output is the
white noise through the kernel (impulse response, s >= 0)::

    h(s) = d 1[0 <= s < tau] + sum_k a_k e^(lambda_k s)
           + sum_k b_k e^(lambda_k (s - tau)) 1[s >= tau]

with ``a_k = R_k,front / lambda_k``, ``b_k = R_k,rear / lambda_k`` and ``d = H_front(0) =
-H_rear(0)`` (an output with ``H_front(0) + H_rear(0) != 0``, an absolute height, follows
the road at low frequency and has no finite variance: it gets the integral from the
spectral band's lower edge, :func:`_band_limited`; one with ``P1 != 0`` has none at high
frequency and is left to the spectral path).  Its variance ``W integral h^2 ds`` is, with
``K_ij = 1 / (lambda_i + lambda_j)``::

    var / W = -a K a^T - b K b^T - 2 (a o e^(lambda tau)) K b^T
              + d^2 tau + 2 d sum_k a_k (e^(lambda_k tau) - 1) / lambda_k

The first two terms are the Lyapunov solutions ``c P c^T`` of ``A P + P A^T + b b^T = 0``
in A's eigenbasis (an elementwise division), the third the cross term
``2 c e^(A tau) Y c^T`` with ``A Y + Y A^T + b_f b_r^T = 0`` (the integral of the product of
the front kernel and the delayed rear one over s >= tau), the last two the window
``d (r(t) - r(t - tau))`` of the rigid pitch and its overlap with the front kernel
(``integral_0^tau e^(lambda s) ds``).  An ISO 2631-1 weighting ``W(s) = sum_k sigma_k /
(s - mu_k)`` (:func:`weighting_poles`, strictly proper) multiplies the kernel's transfer:
the weighted kernel has the poles lambda and mu, residues ``a W(lambda)`` and
``sigma (H_front(mu) / mu)`` (front; rear alike), no window (``W(0) = 0``).  Models with
road-velocity inputs take ``a_k = R_k`` and need ``P0 = P1 = 0``.

This is the exact integral over all frequencies (from f_lo for the heights), what
:func:`motovert.ride.ride_response` approximates by the trapezoid rule on its grid plus
power-law tails (see
:mod:`motovert.analysis.ride`): the two agree to that quadrature's error.
"""

import numpy as np

from motovert.analysis.weighting import weighting_filter

__all__ = ["residues", "weighting_poles", "analytic_variances"]

#: An output's static gain sum ``H_front(0) + H_rear(0)`` (or ``H(0)`` of one road) below
#: this share of the sizes of its terms is zero: the ride Lyapunov method's relative test.
_STATIC_ZERO = 1e-8
#: A polynomial part (``s P1``, or ``P0`` for road-velocity inputs) below this share of the
#: residues' size at the fastest pole is zero: it comes from exactly cancelling products.
_POLY_ZERO = 1e-12


def residues(model, numeric, Y, lam, V, inputs, rows, Vi=None):
    """Poles' residues (m, n_out, n_in, 2n) and the polynomial part P0, P1 (m, n_out, n_in)
    of the outputs' responses to the road inputs ``inputs``: ``sum_k R_k / (s - lambda_k)
    + P0 + s P1``.

    ``Z(s)^-1 = U (sI - Lambda)^-1 W^T`` with ``U = V[:n]`` and ``W^T = V^-1[:, n:] M^-1``
    (the eigendecomposition of the state matrix ``A = V Lambda V^-1``), so the strictly
    proper ``Q = Z^-1 (E0 + s E1)`` has residues ``rho_k = U_k W_k^T (E0 + lambda_k E1)`` and
    an output ``y = (Yq + s Yqd + s^2 Yqdd) Q + D0 + s D1`` has residues
    ``(Yq + lambda_k Yqd + lambda_k^2 Yqdd) rho_k`` plus the polynomial part ``P0 + s P1``
    from ``U W^T = 0``, ``U Lambda W^T = M^-1`` and ``U Lambda^2 W^T = -M^-1 C M^-1``:
    ``P0 = D0 + Yqd M^-1 E1 + Yqdd M^-1 (E0 - C M^-1 E1)``, ``P1 = D1 + Yqdd M^-1 E1``.
    ``Vi``: ``V^-1`` when it is at hand.
    """
    n = numeric.M.shape[-1]
    M, C = numeric.M[rows], numeric.C[rows]
    Minv = np.linalg.inv(M)
    cols = [model.road_inputs.index(i) for i in inputs]
    E0, E1 = numeric.E_road[rows][..., cols], numeric.E_road_vel[rows][..., cols]
    D0, D1 = Y["road"][rows][..., cols], Y["road_vel"][rows][..., cols]
    Yq, Yqd, Yqdd = Y["q"][rows], Y["qd"][rows], Y["qdd"][rows]
    Vi = np.linalg.inv(V) if Vi is None else Vi
    U, Wt = V[:, :n, :], Vi[:, :, n:] @ Minv  # (m, n, 2n), (m, 2n, n)
    lr = lam[:, None, :]  # (m, 1, 2n)
    coef = Yq @ U + lr * (Yqd @ U) + lr**2 * (Yqdd @ U)  # (m, n_out, 2n)
    wE = Wt @ E0 + lam[:, :, None] * (Wt @ E1)  # (m, 2n, n_in)
    R = coef[:, :, None, :] * np.swapaxes(wE, -1, -2)[:, None, :, :]  # (m, o, i, 2n)
    ME1 = Minv @ E1
    P0 = D0 + Yqd @ ME1 + Yqdd @ (Minv @ (E0 - C @ ME1))
    P1 = D1 + Yqdd @ ME1
    return R, P0, P1


def weighting_poles(name):
    """Poles mu (n_w,) [rad/s] and residues sigma (n_w,) of an ISO 2631-1 weighting
    ``W(s) = sum_k sigma_k / (s - mu_k)`` (strictly proper, simple poles):
    ``sigma_k = N(mu_k) / D'(mu_k)`` of its transfer function N / D."""
    tf = weighting_filter(name)
    num, den = np.asarray(tf.num[0][0], float), np.asarray(tf.den[0][0], float)
    mu = np.roots(den)
    return mu, np.polyval(num, mu) / np.polyval(np.polyder(den), mu)


def _kernels(R, P0, P1, lam, velocity):
    """Front and rear kernel residues a, b (m, o, 2n), the window d (m, o), each row's
    finite outputs (m, o), the static gains H(0) (m, o, n_in; None for road velocities) and
    the outputs with a proper response (m, o; see the module docstring)."""
    size = np.abs(R).sum(axis=-1)  # (m, o, i)
    fastest = np.abs(lam).max(axis=-1)[:, None, None]
    proper = (np.abs(P1) * fastest <= _POLY_ZERO * (size + np.abs(P0))).all(axis=-1)
    static = None
    if velocity:
        a = R
        finite = proper & (np.abs(P0) <= _POLY_ZERO * size).all(axis=-1)
        d = np.zeros(R.shape[:2])
    else:
        a = R / lam[:, None, None, :]
        static = (P0 - a.sum(axis=-1)).real  # H(0) of each input
        scale = np.abs(P0) + np.abs(a).sum(axis=-1)
        total = static.sum(axis=-1)
        finite = proper & (np.abs(total) <= _STATIC_ZERO * scale.sum(axis=-1))
        d = (static[..., 0] - static[..., 1]) / 2 if R.shape[2] == 2 else np.zeros(R.shape[:2])
    b = a[:, :, 1] if R.shape[2] == 2 else None
    return a[:, :, 0], b, d, finite, static, proper


def _quadratic(x, K, y):
    """``x K y^T`` per row: x, y (m, c, p), K (m, p, p) -> (m, c), the real part."""
    return np.einsum("mcp,mpq,mcq->mc", x, K, y).real


def _weighted(a, b, d, lam, mu, sigma, k):
    """Kernel residues of output k weighted by ``W = sum sigma / (s - mu)``: poles
    (m, 2n + n_w), front and rear residues (m, 1, 2n + n_w)."""
    m = lam.shape[0]
    Wl = (sigma[None, None, :] / (lam[:, :, None] - mu[None, None, :])).sum(axis=-1)
    poles = np.concatenate([lam, np.broadcast_to(mu, (m, mu.size))], axis=-1)

    def at_mu(c, sign):  # sigma_k (G(mu_k) + d / mu_k) = sigma_k H(mu_k) / mu_k
        G = (c[:, k, None, :] / (mu[None, :, None] - lam[:, None, :])).sum(axis=-1)
        return sigma * (G + sign * d[:, k, None] / mu)

    front = np.concatenate([a[:, k] * Wl, at_mu(a, 1.0)], axis=-1)[:, None]
    rear = None if b is None else np.concatenate([b[:, k] * Wl, at_mu(b, -1.0)],
                                                 axis=-1)[:, None]
    return poles, front, rear


def _variance(poles, a, b, taus):
    """``integral h^2 ds`` (m, c, n_v) of the kernels without their window (see the module
    docstring), and the window's overlap ``sum_k a_k (e^(lambda_k tau) - 1) / lambda_k``
    (m, c, n_v; None for one road).  taus (m, n_v) [s]."""
    K = 1.0 / (poles[:, :, None] + poles[:, None, :])
    direct = -_quadratic(a, K, a)
    if b is None:
        return np.repeat(direct[..., None], taus.shape[1], axis=-1), None
    direct -= _quadratic(b, K, b)
    out = np.empty(direct.shape + (taus.shape[1],))
    overlap = np.empty_like(out)
    for v in range(taus.shape[1]):
        E = np.exp(poles * taus[:, v, None])  # (m, p)
        out[..., v] = direct - 2 * _quadratic(a * E[:, None, :], K, b)
        # integral_0^tau e^(lambda s) ds
        overlap[..., v] = (a * ((E - 1) / poles)[:, None, :]).sum(axis=-1).real
    return out, overlap


def _window(d, overlap, taus):
    """The window's part ``d^2 tau + 2 d overlap`` (m, c, n_v) of the variance."""
    return d[..., None] ** 2 * taus[:, None, :] + 2 * d[..., None] * overlap


def _band_limited(lam, a, b, static, taus, low_edge_hz, base, overlap):
    """``integral_{f_lo}^inf S df`` per unit W (m, o, n_v) of outputs that follow the road.

    Their velocity-driven response is ``T(s) = c / s + T_reg(s)`` with ``c = H_f(0) +
    H_r(0) != 0`` and ``T_reg = G_f + G_r e^(-s tau) + H_r(0) (e^(-s tau) - 1) / s``
    regular (the kernel of the module docstring with the window ``d = -H_r(0)``).  With
    ``w_lo = 2 pi f_lo``, ``integral_{w_lo}^inf |T|^2 dw = c^2 / w_lo + integral_{w_lo}^inf
    (|T_reg|^2 - 2 c Im(T_reg) / w) dw``; over all w, ``integral |T_reg|^2 dw = pi
    integral h^2 dt`` (Parseval) and ``integral Im(T_reg) / w dw = -pi T_reg(0) / 2``
    (``integral_0^inf sin(w t) / w dw = pi / 2``), ``T_reg(0) = -sum (a + b) / lambda -
    H_r(0) tau``; the parts below w_lo, where T_reg is smooth (its poles are the modes,
    far above), by 16-point Gauss-Legendre.  The variance is that over pi.  ``base`` and
    ``overlap`` are :func:`_variance`'s of the same kernels.
    """
    rear = static[..., 1] if b is not None else np.zeros(static.shape[:2])
    c = static.sum(axis=-1)  # (m, o)
    full = base if b is None else base + _window(-rear, overlap, taus)
    w_lo = 2 * np.pi * low_edge_hz
    x, wt = np.polynomial.legendre.leggauss(16)
    w = w_lo * (x + 1) / 2  # (g,)
    wt = wt * w_lo / 2
    s = 1j * w
    pole = 1.0 / (s[None, None, :] - lam[:, :, None])  # (m, 2n, g)
    inverse = (1.0 / lam)[..., None]  # (m, 2n, 1)
    Ta, zero_a = a @ pole, (a @ inverse)[..., 0]
    if b is not None:
        Tb, zero_b = b @ pole, (b @ inverse)[..., 0]
    out = np.empty(full.shape)
    for v in range(taus.shape[1]):
        tau = taus[:, v, None]  # (m, 1)
        T, zero = Ta, -zero_a
        if b is not None:
            T = (Ta + Tb * np.exp(-s * tau)[:, None, :]
                 + rear[..., None] * (np.expm1(-s * tau) / s)[:, None, :])
            zero = zero - zero_b - rear * tau
        low_power = ((T.real**2 + T.imag**2) * wt).sum(axis=-1)  # (m, o)
        low_im = (T.imag / w * wt).sum(axis=-1)
        out[..., v] = (full[..., v] + c * zero.real
                       + (c**2 / w_lo - low_power + 2 * c * low_im) / np.pi)
    return out


def analytic_variances(R, P0, P1, lam, taus, velocity, weights, low_edge_hz):
    """Variances per unit white-velocity intensity W (m, n_cols, n_v) of the outputs, then
    their weighted rows, and whether each was computed (m, n_cols): not for an output with
    an improper response (no finite variance at high frequency), left to the spectral path.

    Parameters
    ----------
    R, P0, P1 : from :func:`residues`, inputs (front[, rear])
    lam : ndarray (m, 2n)
        Poles [rad/s], all stable.
    taus : ndarray (m, n_v)
        Rear-wheel delays [s] per set and speed (ignored for one road).
    velocity : bool
        Road-velocity inputs (else displacements).
    weights : list of (output index, (mu, sigma))
        ISO 2631-1 weighted rows to append (:func:`weighting_poles`).
    low_edge_hz : float
        The spectral band's lower edge f_lo [Hz]: an output that follows the road at low
        frequency (no finite variance) gets ``integral_{f_lo}^inf S df`` instead, what the
        spectral method reports for it (:func:`_band_limited`).
    """
    a, b, d, finite, static, proper = _kernels(R, P0, P1, lam, velocity)
    base, overlap = _variance(lam, a, b, taus)
    var = base if b is None else base + _window(d, overlap, taus)
    strict = finite  # a weighted row needs its output's full variance
    if static is not None:  # the heights that follow the road: from the band's low edge
        limited = proper & ~finite
        if limited.any():
            var = np.where(limited[..., None], _band_limited(
                lam, a, b, static, taus, low_edge_hz, base, overlap), var)
        finite = finite | limited
    columns = [var]
    flags = [finite]
    for k, (mu, sigma) in weights:
        poles, front, rear = _weighted(a, b, d, lam, mu, sigma, k)
        columns.append(_variance(poles, front, rear, taus)[0])
        flags.append(strict[:, k:k + 1])
    return np.concatenate(columns, axis=1), np.concatenate(flags, axis=1)
