"""Random road profiles with the ISO 8608 spectrum: harmonic superposition and shaping filter.

Two generators of the random road of :mod:`motovert.excitation.iso8608`:

* the harmonic superposition ``h(x) = sum_i A_i cos(2 pi n_i x + phi_i)`` with
  ``A_i = sqrt(2 Gd(n_i) dn_i)`` and random phases (:func:`harmonic_profile`), exact at
  any x, summed by :func:`harmonic_sum` (the one harmonic road of the package: the
  simulation's :class:`~motovert.excitation.random_road.RandomRoad` uses it too);
* the first-order shaping filter ``z' = -a z + b w`` driven by white noise
  (:func:`shaping_filter_profile`), integrated exactly on a uniform time grid;

and :func:`front_rear_profiles`, the same road under both wheels, delayed by the
wheelbase.  Pure numpy/scipy.

The harmonic road and the class-value convention follow Agostinacchio et al. (2014), see
:mod:`motovert.excitation.iso8608`.
"""

__all__ = [
    "MAX_WAVES",
    "harmonic_components",
    "harmonic_profile",
    "harmonic_sum",
    "shaping_filter_coefficients",
    "shaping_filter_psd",
    "shaping_filter_profile",
    "front_rear_profiles",
]

import math

import numpy as np

from motovert._validate import (
    check_choice,
    check_frequencies,
    check_positive,
    check_speed,
    check_uniform_time,
)
from motovert.errors import InputError
from motovert.excitation.iso8608 import (
    N0,
    as_gd_n0,
    band_integral,
    check_n0,
    check_spatial_band,
    check_waviness,
)

#: Most cosines of a harmonic profile (each costs its frequency, amplitude and phase).
MAX_WAVES = 1_000_000

_SPACINGS = ("log", "linear")
_METHODS = ("harmonic", "filter")
# Upper limit on the number of cosines evaluated at once by the harmonic sum
# (chunk rows x waves); 2**22 float64 values are 32 MiB per temporary array.
_CHUNK_ELEMENTS = 2**22

def _positions(x, what="positions x", unit="m"):
    arr = np.asarray(x, dtype=float)
    if arr.size == 0:
        raise InputError(f"{what} must not be empty [{unit}]")
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{what} must be finite [{unit}]")
    return arr


def _n_waves(n_waves):
    if isinstance(n_waves, bool) or not isinstance(n_waves, (int, np.integer)) or n_waves < 1:
        raise InputError(f"number of waves n_waves must be an integer >= 1, got {n_waves!r}")
    if n_waves > MAX_WAVES:
        raise InputError(f"number of waves n_waves must be <= {MAX_WAVES} (memory), got "
                         f"{n_waves}")
    return int(n_waves)

# --------------------------------------------------------------------------- harmonic profile


def harmonic_components(gd_n0, band=(0.01, 10.0), n_waves=1000, waviness=2.0, n0=N0,
                        spacing="log"):
    """Spatial frequencies and amplitudes of the harmonic-superposition road.

    The band is cut into ``n_waves`` bins [n_a, n_b] of width dn (equal in
    log or in linear scale).  Each bin gets one cosine of amplitude
    ``sqrt(2 Gd(n_i) dn)`` at the frequency n_i of the bin where Gd(n_i) dn is
    the exact integral of Gd over the bin (the geometric mean sqrt(n_a n_b)
    for w = 2).  The sum of the squared amplitudes over 2 is then exactly
    :func:`band_variance` of the band.

    Parameters
    ----------
    gd_n0 : float, str or RoadClass
        Gd(n0) [m^3], or a road class (its geometric mean).
    band : (float, float), optional
        Spatial frequency band (n1, n2) [cycles/m], 0 < n1 < n2.
    n_waves : int, optional
        Number of cosines (bins), >= 1.
    waviness : float, optional
        Waviness w [-].
    n0 : float, optional
        Reference spatial frequency [cycles/m].
    spacing : {"log", "linear"}, optional
        Bin spacing.  "log" (default) resolves the low frequencies that carry
        most of the variance with few waves; "linear" gives equal bins dn, the
        classic form, which needs dn small against 1/(profile length) to
        avoid a visibly repeating profile.

    Returns
    -------
    n : ndarray
        Spatial frequencies n_i [cycles/m], increasing.
    amplitude : ndarray
        Amplitudes sqrt(2 Gd(n_i) dn_i) [m].

    Examples
    --------
    >>> n, amp = harmonic_components("A", n_waves=50)
    >>> from motovert.road import band_variance
    >>> bool(np.isclose(np.sum(amp**2) / 2, band_variance("A", 0.01, 10.0), rtol=1e-12))
    True
    """
    n1, n2 = check_spatial_band(band)
    gd, w, n0 = as_gd_n0(gd_n0), check_waviness(waviness), check_n0(n0)
    n_waves = _n_waves(n_waves)
    spacing = check_choice(spacing, "spacing", _SPACINGS)
    edges = np.geomspace(n1, n2, n_waves + 1) if spacing == "log" else np.linspace(
        n1, n2, n_waves + 1)
    a, b = edges[:-1], edges[1:]
    integral = band_integral(gd, n0, w, a, b)
    n = n0 * (integral / ((b - a) * gd)) ** (-1.0 / w)  # Gd(n) (b - a) = integral
    return n, np.sqrt(2.0 * integral)


def harmonic_sum(x, n, amplitude, phase, slope=False):
    """The harmonic sum ``h(x) = sum_i A_i cos(2 pi n_i x + phi_i)`` (and its slope) at x.

    The one implementation of the harmonic road, used by :func:`harmonic_profile`,
    :func:`front_rear_profiles` and :class:`motovert.simulate.RandomRoad`.  Rows of
    evenly spaced distances (the last axis of ``x``, e.g. a time grid at constant
    speed) take the fast path: the sum over a block of B samples
    ``x_b + j dx`` (j = 0..B-1) is ``Re(sum_i R_ji c_ib)`` with the rotations
    ``R_ji = exp(i k_i j dx)`` and ``c_ib = A_i exp(i (k_i x_b + phi_i))``, so one complex
    matrix product ``R @ c`` gives every block at once (about B + N/B complex
    exponentials per wave instead of N cosines).  Every angle is formed directly (no
    recurrence), so the rounding stays that of one product: the sums agree with the
    wave-by-wave cosines to about 1e-15 of the road's amplitude.  Other x (uneven,
    unordered, scalars) are summed in bounded-memory chunks of cosines.

    Parameters
    ----------
    x : array_like
        Distances [m], any shape.
    n : array_like
        Spatial frequencies n_i [cycles/m], shape (W,).
    amplitude : array_like
        Amplitudes A_i [m], shape (W,).
    phase : array_like
        Phases phi_i [rad], shape (W,).
    slope : bool, optional
        Also return the slope ``dh/dx = -sum_i A_i 2 pi n_i sin(2 pi n_i x + phi_i)`` [-]
        (default False).

    Returns
    -------
    ndarray or (ndarray, ndarray)
        Heights [m] shaped like x (and slopes [-] if ``slope``).

    Examples
    --------
    >>> x = np.linspace(0.0, 10.0, 101)
    >>> h = harmonic_sum(x, [0.1, 1.0], [0.01, 0.001], [0.0, 1.0])
    >>> bool(np.allclose(h, 0.01 * np.cos(0.2 * np.pi * x) + 0.001 * np.cos(2 * np.pi * x + 1)))
    True
    """
    k = 2 * np.pi * np.asarray(n, dtype=float).ravel()
    amp = np.asarray(amplitude, dtype=float).ravel()
    phase = np.asarray(phase, dtype=float).ravel()
    arr = np.asarray(x, dtype=float)
    rows = arr.reshape(-1, arr.shape[-1]) if arr.ndim else arr.reshape(1, 1)
    h, s = np.empty_like(rows), np.empty_like(rows)
    for i, row in enumerate(rows):
        h[i], s[i] = _harmonic_row(row, k, amp, phase)
    h, s = h.reshape(arr.shape), s.reshape(arr.shape)
    return (h, s) if slope else h


def _even_step(x):
    """The step dx of an evenly spaced x (to a few roundings of its values), else None."""
    if x.size < 64:
        return None
    dx = (x[-1] - x[0]) / (x.size - 1)
    if not (math.isfinite(dx) and dx != 0.0):
        return None
    # Distances built as V t - offset carry a few roundings of |x|; beyond that the
    # row is not a grid.  The phase error this admits is k |x| * 16 eps, as small as
    # the rounding of k x in the cosines themselves.
    tol = 16 * np.finfo(float).eps * float(np.max(np.abs(x)))
    ideal = x[0] + np.arange(x.size) * dx
    return dx if float(np.max(np.abs(x - ideal))) <= tol else None


def _harmonic_row(x, k, amp, phase):
    """Heights and slopes of one row of distances (see :func:`harmonic_sum`)."""
    ka = k * amp
    dx = _even_step(x)
    if dx is None:
        h, s = np.empty_like(x), np.empty_like(x)
        rows = max(1, _CHUNK_ELEMENTS // (2 * k.size))
        for start in range(0, x.size, rows):
            angle = np.outer(x[start:start + rows], k) + phase
            h[start:start + rows] = np.cos(angle) @ amp
            s[start:start + rows] = -(np.sin(angle) @ ka)
        return h, s
    size, waves = x.size, k.size
    block = min(2048, max(1, math.isqrt(size - 1) + 1))
    turn = np.outer(np.arange(block) * dx, k)
    rotation = np.hstack([np.cos(turn), np.sin(turn)])                   # (B, 2W)
    starts = x[::block]                                                  # exact block starts
    h = np.empty(starts.size * block)
    s = np.empty(starts.size * block)
    per = max(1, _CHUNK_ELEMENTS // (4 * waves))                         # blocks per product
    for b0 in range(0, starts.size, per):
        xb = starts[b0:b0 + per]
        m = xb.size
        angle = np.outer(k, xb) + phase[:, None]                         # (W, nb)
        cos, sin = np.cos(angle), np.sin(angle)
        # Re and Im of exp(i k j dx) exp(i angle), real arithmetic: one product gives
        # the heights (A) and the slopes (k A) of every block.
        coef = np.empty((2 * waves, 2 * m))
        coef[:waves, :m] = amp[:, None] * cos
        coef[waves:, :m] = -amp[:, None] * sin
        coef[:waves, m:] = -ka[:, None] * sin
        coef[waves:, m:] = -ka[:, None] * cos
        z = rotation @ coef                                              # (B, 2 nb)
        lo, hi = b0 * block, (b0 + m) * block
        h[lo:hi] = z[:, :m].T.ravel()
        s[lo:hi] = z[:, m:].T.ravel()
    return h[:size], s[:size]


def _harmonic_setup(gd_n0, band, n_waves, seed, waviness, n0, spacing):
    n, amplitude = harmonic_components(gd_n0, band, n_waves, waviness, n0, spacing)
    phase = np.random.default_rng(seed).uniform(0.0, 2 * np.pi, n.size)
    return n, amplitude, phase


def harmonic_profile(x, gd_n0, band=(0.01, 10.0), n_waves=1000, seed=None, waviness=2.0,
                     n0=N0, spacing="log"):
    """Random road heights by harmonic superposition, h(x) = sum A_i cos(2 pi n_i x + phi_i).

    A_i = sqrt(2 Gd(n_i) dn_i) from :func:`harmonic_components`, phases phi_i
    uniform on [0, 2 pi) drawn from ``numpy.random.default_rng(seed)``.  The
    ensemble variance is exactly :func:`band_variance` of the band.  The sum is
    :func:`harmonic_sum` (fast on evenly spaced x, bounded memory for long profiles).

    Parameters
    ----------
    x : array_like
        Positions along the road [m], any shape and order.
    gd_n0 : float, str or RoadClass
        Gd(n0) [m^3], or a road class (its geometric mean).
    band : (float, float), optional
        Spatial frequency band (n1, n2) [cycles/m].
    n_waves : int, optional
        Number of cosines.
    seed : None, int or numpy.random.Generator, optional
        Seed of the phases; the same seed gives the same profile.
    waviness : float, optional
        Waviness w [-].
    n0 : float, optional
        Reference spatial frequency [cycles/m].
    spacing : {"log", "linear"}, optional
        Bin spacing, see :func:`harmonic_components`.

    Returns
    -------
    ndarray
        Heights h(x) [m], shaped like ``x``.

    Examples
    --------
    >>> x = np.linspace(0.0, 100.0, 1001)
    >>> h = harmonic_profile(x, "C", seed=1)
    >>> h.shape, bool(np.array_equal(h, harmonic_profile(x, "C", seed=1)))
    ((1001,), True)
    """
    x = _positions(x)
    n, amplitude, phase = _harmonic_setup(gd_n0, band, n_waves, seed, waviness, n0, spacing)
    return harmonic_sum(x, n, amplitude, phase)


# --------------------------------------------------------------------------- shaping filter


def shaping_filter_coefficients(speed, gd_n0, cutoff_n=0.01, n0=N0):
    """Coefficients of the road shaping filter z' = -a z + b w (w of unit intensity).

    a = 2 pi n_c V [1/s] and b = pi n0 sqrt(2 Gd(n0) V) [m/s^0.5], so that
    white noise of unit intensity (E[w(t) w(s)] = delta(t - s)) gives the
    one-sided PSD of :func:`shaping_filter_psd`, which equals the ISO 8608
    w = 2 spectrum well above the cut-off frequency n_c V.

    Parameters
    ----------
    speed : float
        Forward speed V [m/s], > 0.
    gd_n0 : float, str or RoadClass
        Gd(n0) [m^3], or a road class (its geometric mean).
    cutoff_n : float, optional
        Cut-off spatial frequency n_c [cycles/m], > 0.
    n0 : float, optional
        Reference spatial frequency [cycles/m].

    Returns
    -------
    a : float
        Pole magnitude 2 pi n_c V [1/s].
    b : float
        Input gain pi n0 sqrt(2 Gd(n0) V) [m/s^0.5].

    Examples
    --------
    >>> a, b = shaping_filter_coefficients(20.0, "C")
    >>> round(a, 6)
    1.256637
    """
    v, gd, n0 = check_speed(speed), as_gd_n0(gd_n0), check_n0(n0)
    nc = check_positive(cutoff_n, "n_c", "cycles/m", label="cut-off spatial frequency",
                        error=InputError)
    return 2 * math.pi * nc * v, math.pi * n0 * math.sqrt(2 * gd * v)


def shaping_filter_psd(freq_hz, speed, gd_n0, cutoff_n=0.01, n0=N0):
    """One-sided PSD of the shaping-filter road, Gd(n0) n0^2 V / (f^2 + (n_c V)^2) [m^2/Hz].

    Parameters
    ----------
    freq_hz : array_like
        Temporal frequencies f [Hz], >= 0.
    speed, gd_n0, cutoff_n, n0
        As in :func:`shaping_filter_coefficients`.

    Returns
    -------
    ndarray
        G(f) [m^2/Hz] of the filtered road (not the ISO spectrum below n_c V).

    Examples
    --------
    >>> from motovert.road import temporal_psd
    >>> bool(np.isclose(shaping_filter_psd(20.0, 20.0, "C"), temporal_psd(20.0, 20.0, "C"),
    ...                 rtol=1e-4))
    True
    """
    f = check_frequencies(freq_hz, "frequency f", "Hz", allow_zero=True)
    a, _ = shaping_filter_coefficients(speed, gd_n0, cutoff_n, n0)
    v, gd, n0 = check_speed(speed), as_gd_n0(gd_n0), check_n0(n0)
    return gd * n0**2 * v / (f**2 + (a / (2 * math.pi)) ** 2)


def _filter_samples(n_samples, dt, a, b, rng):
    """Exact discretisation of z' = -a z + b w, started in its stationary distribution."""
    from motovert._recursion import first_order

    phi = math.exp(-a * dt)
    stationary = b * b / (2 * a)
    innovation = stationary * -math.expm1(-2 * a * dt)  # b^2 (1 - e^{-2 a dt}) / (2 a)
    xi = rng.standard_normal(n_samples)
    xi[0] *= math.sqrt(stationary)
    xi[1:] *= math.sqrt(innovation)
    return first_order(phi, xi).real  # z_k = phi z_{k-1} + xi_k


def shaping_filter_profile(t, speed, gd_n0, cutoff_n=0.01, seed=None, n0=N0):
    """Random road heights at times t from the first-order shaping filter [m].

    Integrates z' = -a z + b w (see :func:`shaping_filter_coefficients`)
    exactly over each step dt: z_{k+1} = e^{-a dt} z_k + xi_k with
    xi_k ~ N(0, b^2 (1 - e^{-2 a dt}) / (2 a)), which is the dt -> 0 limit of
    driving it with unit-intensity discrete white noise w_k ~ N(0, 1/dt);
    z_0 is drawn from the stationary law N(0, b^2 / (2 a)), so the record is
    stationary from its first sample.

    Parameters
    ----------
    t : array_like
        Uniformly spaced, increasing times [s] (at least 2).
    speed, gd_n0, cutoff_n
        As in :func:`shaping_filter_coefficients`.
    seed : None, int or numpy.random.Generator, optional
        Seed of the noise; the same seed gives the same profile.
    n0 : float, optional
        Reference spatial frequency [cycles/m].

    Returns
    -------
    ndarray
        Heights z(t) [m].

    Raises
    ------
    InputError
        If t is not uniformly spaced, or for a bad speed, Gd(n0) or n_c.

    Examples
    --------
    >>> t = np.arange(0.0, 10.0, 0.01)
    >>> z = shaping_filter_profile(t, 20.0, "C", seed=3)
    >>> z.shape
    (1000,)
    """
    t, dt = check_uniform_time(t)
    a, b = shaping_filter_coefficients(speed, gd_n0, cutoff_n, n0)
    return _filter_samples(t.size, dt, a, b, np.random.default_rng(seed))


# --------------------------------------------------------------------------- two wheels


def front_rear_profiles(t, speed, wheelbase, gd_n0, *, method="harmonic", seed=None,
                        band=(0.01, 10.0), n_waves=1000, waviness=2.0, cutoff_n=0.01,
                        n0=N0, spacing="log"):
    """Road heights under the front and rear wheels, the same road delayed by wheelbase/V.

    The front wheel sees h(V t) and the rear wheel h(V t - wheelbase).

    * ``method="harmonic"``: one harmonic road (:func:`harmonic_profile`, one
      set of phases) evaluated at both position arrays: exact for any t.
    * ``method="filter"``: one shaping-filter record
      (:func:`shaping_filter_profile`) on the uniform time grid extended
      backwards to t[0] - wheelbase/V.  When the delay wheelbase/V is an
      integer multiple m of dt (to 1e-9 relative), the rear record is exactly
      the front record delayed by m samples; otherwise the rear heights are
      interpolated linearly between the samples, which slightly low-passes
      the rear road (by a fraction of a sample delay).

    Parameters
    ----------
    t : array_like
        Times [s]; uniformly spaced for ``method="filter"``.
    speed : float
        Forward speed V [m/s], > 0.
    wheelbase : float
        Wheelbase, the distance between the tyre contacts [m], > 0.
    gd_n0 : float, str or RoadClass
        Gd(n0) [m^3], or a road class (its geometric mean).
    method : {"harmonic", "filter"}, optional
        Profile generator.
    seed : None, int or numpy.random.Generator, optional
        Seed; the same seed gives the same pair of profiles.
    band, n_waves, waviness, spacing : optional
        Harmonic method only, see :func:`harmonic_profile`.
    cutoff_n : float, optional
        Filter method only, cut-off spatial frequency n_c [cycles/m].
    n0 : float, optional
        Reference spatial frequency [cycles/m].

    Returns
    -------
    front, rear : ndarray
        Heights under the front and the rear wheel [m], shaped like t.

    Examples
    --------
    >>> t = np.arange(0.0, 2.0, 0.001)
    >>> front, rear = front_rear_profiles(t, 20.0, 1.4, "C", method="filter", seed=0)
    >>> bool(np.array_equal(rear[70:], front[:-70]))  # 1.4 m / 20 m/s = 70 samples
    True
    """
    method = check_choice(method, "road profile method", _METHODS)
    v = check_speed(speed)
    length = check_positive(wheelbase, "p", "m", label="wheelbase", error=InputError)
    delay = length / v
    if method == "harmonic":
        t = _positions(t, "time t", "s")
        n, amplitude, phase = _harmonic_setup(gd_n0, band, n_waves, seed, waviness, n0,
                                              spacing)
        x = v * t
        return harmonic_sum(x, n, amplitude, phase), harmonic_sum(x - length, n, amplitude,
                                                                  phase)
    t, dt = check_uniform_time(t)
    a, b = shaping_filter_coefficients(v, gd_n0, cutoff_n, n0)
    steps = delay / dt
    m = round(steps)
    exact = abs(steps - m) <= 1e-9 * max(1.0, steps)
    if not exact:
        m = math.ceil(steps)
    z = _filter_samples(t.size + m, dt, a, b, np.random.default_rng(seed))
    front = z[m:]
    if exact:
        return front, z[:t.size].copy()
    t_ext = t[0] + (np.arange(t.size + m) - m) * dt
    return front, np.interp(t - delay, t_ext, z)
