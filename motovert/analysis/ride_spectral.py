"""The spectral ride integration: output PSDs on a frequency grid, with analytic tails.

See :mod:`motovert.analysis.ride` for the method: ``S_y(f) = |H_f + H_r exp(-j 2 pi f
tau)|^2 G(f)`` integrated by the trapezoid rule on a log grid refined around lightly
damped poles, plus power-law tails outside the band (the front-rear cross term above it
through the exponential integrals E_n).
"""

__all__ = ["DEFAULT_BAND_HZ", "DEFAULT_POINTS_PER_DECADE", "ride_frequency_grid"]

import math
from contextlib import contextmanager
from dataclasses import dataclass, field

import numpy as np
from scipy import special

from motovert._validate import check_band, check_count, check_frequencies
from motovert.analysis.ride_setup import check_poles, delays
from motovert.analysis.weighting import weighting_magnitude
from motovert.errors import InputError

#: Default band of the spectral integration [Hz] (analytic tails are added outside it).
DEFAULT_BAND_HZ = (0.05, 500.0)
#: Default log-grid density [points per decade] (4000 points over the default band).
DEFAULT_POINTS_PER_DECADE = 1000

# Tail exponents beyond which the integral is taken to diverge (see the module docstring).
_P_HI_MAX, _P_LO_MIN = -1.5, -0.5
# A diverging tail whose integrand at the edge carries less than this share of the band
# integral (I_e f_e / integral) is negligible and not flagged.
_TAIL_NEGLIGIBLE = 1e-9
# Refinement around lightly damped poles: +-20 half-widths, 4 points per half-width.
_REFINE_HALF_WIDTHS, _REFINE_PER_HALF_WIDTH = 20, 4

# --------------------------------------------------------------------------- grid


def ride_frequency_grid(band_hz=DEFAULT_BAND_HZ, points_per_decade=DEFAULT_POINTS_PER_DECADE,
                        poles=None):
    """Frequency grid of the spectral ride integration [Hz].

    Log-spaced over the band, with extra uniform points around every lightly damped pole
    whose resonance half-width ``-Re(lambda) / 2 pi`` [Hz] is narrower than 4 log-grid
    steps (4 points per half-width over +-20 half-widths), so that the trapezoid rule
    resolves even very low damping.

    Parameters
    ----------
    band_hz : (float, float)
        Band (f_lo, f_hi) [Hz], 0 < f_lo < f_hi.
    points_per_decade : int
        Density of the log grid, >= 10.
    poles : array_like of complex, optional
        System poles [rad/s].

    Returns
    -------
    ndarray
        Increasing frequencies [Hz], from f_lo to f_hi.

    Examples
    --------
    >>> f = ride_frequency_grid((0.1, 10.0), 100)
    >>> f.size, float(f[0]), float(f[-1])
    (201, 0.1, 10.0)
    """
    lo, hi = check_band(band_hz, "ride frequency band")
    ppd = check_count(points_per_decade, "points_per_decade", 10)
    n = max(2, int(math.ceil(ppd * math.log10(hi / lo))) + 1)
    grids = [np.geomspace(lo, hi, n)]
    step = math.log(10.0) / ppd  # relative grid step df/f
    for lam in np.atleast_1d(poles if poles is not None else []):
        fd, gamma = abs(lam.imag) / (2 * np.pi), -lam.real / (2 * np.pi)
        if lam.imag <= 0 or gamma <= 0 or not lo < fd < hi or gamma > 4 * step * fd:
            continue
        k = _REFINE_HALF_WIDTHS * _REFINE_PER_HALF_WIDTH
        extra = fd + gamma * np.linspace(-_REFINE_HALF_WIDTHS, _REFINE_HALF_WIDTHS, 2 * k + 1)
        grids.append(extra[(extra > lo) & (extra < hi)])
    return np.unique(np.concatenate(grids))


def _custom_grid(freq_hz):
    f = np.asarray(freq_hz, dtype=float)
    if f.ndim != 1 or f.size < 2:
        raise InputError(f"ride frequency grid freq_hz must be 1-D with at least 2 values [Hz], "
                         f"got shape {f.shape}")
    check_frequencies(f, "ride frequency grid freq_hz", "Hz")
    if np.any(np.diff(f) <= 0):
        raise InputError("ride frequency grid freq_hz must be strictly increasing [Hz]")
    check_band((f[0], f[-1]), "ride frequency grid freq_hz")
    return f

# --------------------------------------------------------------------------- spectral core


def _trapezoid_weights(f):
    w = np.zeros_like(f)
    d = np.diff(f)
    w[:-1] += d / 2
    w[1:] += d / 2
    return w


@dataclass
class Spectra:
    f: np.ndarray
    A: np.ndarray  # (n_col, nf): |H_f|^2 + |H_r|^2 (or |H|^2 for one road)
    X: np.ndarray | None  # (n_col, nf): H_f conj(H_r)
    g: np.ndarray  # (nf,): input PSD shape n0^w f^-w [(m/s)^2 for velocity inputs]
    columns: list  # output names, then "weighted_acc_wk" if any
    H_front: np.ndarray = field(repr=False, default=None)
    H_rear: np.ndarray = field(repr=False, default=None)
    # (n_col,) bool: rows whose response grows like s (no finite tail above the band)
    improper: np.ndarray | None = field(repr=False, default=None)


def _spectra(setup, f):
    plant = setup.plant
    check_poles(plant, plant.poles())
    front, rear, single = plant.roads
    if rear is None:
        Hf, Hr = plant.response(f, [front], setup.outputs)[:, 0, :], None
    else:
        H = plant.response(f, [front, rear], setup.outputs)
        Hf, Hr = H[:, 0, :], H[:, 1, :]
    A = np.abs(Hf) ** 2 + (0.0 if Hr is None else np.abs(Hr) ** 2)
    X = None if Hr is None else Hf * np.conj(Hr)
    columns = list(setup.outputs)
    improper = list(plant.improper([front] if rear is None else [front, rear], columns))
    # ISO 2631-1 weighted rows: Wk on the comfort point, We on the pitch acceleration
    for output, weighting, column in ((setup.comfort_output, "Wk", "weighted_acc_wk"),
                                      (setup.pitch_output, "We", "weighted_acc_we")):
        if output is None:
            continue
        w2 = weighting_magnitude(weighting, f) ** 2
        k = setup.outputs.index(output)
        A = np.vstack([A, w2 * A[k]])
        X = None if X is None else np.vstack([X, w2 * X[k]])
        columns.append(column)
        improper.append(False)  # the weightings fall like f^-3 above 100 Hz
    g = setup.n0**setup.waviness * f ** (-setup.waviness)
    if single.endswith("_vel"):
        g = g * (2 * np.pi * f) ** 2
    return Spectra(f, A, X, g, columns, Hf, Hr, np.array(improper))


def _expn(n_max, z):
    """E_1..E_n_max(z) [-] for complex z != 0, by forward recursion from E_1 (scipy exp1).

    The recursion amplifies round-off by |z|^(n-1)/(n-1)! at most (4e-8 relative for n = 4
    at |z| = 1e3); where |z| is that large the cross-term tail is ~1/|z| of the direct one.
    """
    out = [special.exp1(z)]
    for k in range(1, n_max):
        out.append((np.exp(-z) - z * out[-1]) / k)
    return np.array(out)


def integrate_spectra(sp_, speeds, taus, waviness):
    """Variance per unit Gd(n0) (n_v, n_col), tail shares (n_v, n_col), band-limited flags."""
    f, g = sp_.f, sp_.g
    wg = _trapezoid_weights(f) * g
    band = np.broadcast_to(sp_.A @ wg, (speeds.size, sp_.A.shape[0])).copy()
    lo = [0, min(int(np.searchsorted(f, 2 * f[0])), f.size - 1)]
    hi = [max(int(np.searchsorted(f, f[-1] / 2)) - 1, 0), f.size - 1]
    I_lo = np.broadcast_to((sp_.A[:, lo] * g[lo]).T, (speeds.size, 2, sp_.A.shape[0])).copy()
    I_hi = (sp_.A[:, hi] * g[hi]).T  # (2, n_col): the cross term is handled below
    if sp_.X is not None:
        E = np.exp(2j * np.pi * np.outer(taus, f))  # (n_v, nf)
        band += 2 * ((E * wg) @ sp_.X.T).real
        I_lo += 2 * (E[:, lo, None] * (sp_.X[:, lo] * g[lo]).T[None]).real
    I_lo = np.clip(I_lo, 0.0, None)
    tiny = np.finfo(float).tiny
    with np.errstate(divide="ignore", invalid="ignore"):
        p_lo = np.log((I_lo[:, 1] + tiny) / (I_lo[:, 0] + tiny)) / np.log(f[lo[1]] / f[0])
        p_hi = np.log((I_hi[1] + tiny) / (I_hi[0] + tiny)) / np.log(f[-1] / f[hi[0]])
        lo_size, hi_size = I_lo[:, 0] * f[0], np.broadcast_to(I_hi[1] * f[-1], band.shape)
        ok_lo, ok_hi = p_lo > _P_LO_MIN, np.broadcast_to(p_hi < _P_HI_MAX, band.shape)
        if sp_.improper is not None:
            # a response growing like s diverges above the band whatever the slope at its
            # edge (a tyre damper's crossover k/c may lie beyond f_hi): no tail, flagged
            ok_hi = ok_hi & ~sp_.improper
        tail = (np.where(ok_lo, lo_size / (p_lo + 1), 0.0)
                + np.where(ok_hi, hi_size / (-p_hi - 1), 0.0))
        if sp_.X is not None:
            # cross term beyond f_hi: (X g)_e (f/f_hi)^-n exp(j 2 pi f tau) integrates to
            # (X g)_e f_hi E_n(-j 2 pi f_hi tau): coherent (as 1/(n-1)) for a short delay,
            # averaging out as 1/(2 pi f_hi tau) for a long one
            Xg = sp_.X[:, hi] * g[hi]
            n = np.clip(np.rint(-np.log((np.abs(Xg[:, 1]) + tiny) / (np.abs(Xg[:, 0]) + tiny))
                                / np.log(f[-1] / f[hi[0]])), 2, 4).astype(int)
            En = _expn(4, -2j * np.pi * f[-1] * taus)  # (4, n_v)
            cross = 2 * (Xg[:, 1] * f[-1] * En[n - 1].T).real  # (n_v, n_col)
            tail += np.where(ok_hi, cross, 0.0)
    scale = np.maximum(band, tiny)
    flags = ((~ok_lo & (lo_size > _TAIL_NEGLIGIBLE * scale))
             | (~ok_hi & (hi_size > _TAIL_NEGLIGIBLE * scale)))
    factor = speeds[:, None] ** (waviness - 1)
    # a variance cancelled to round-off (pitch at zero delay) may come out slightly negative
    total = np.clip(band + tail, 0.0, None)
    with np.errstate(divide="ignore", invalid="ignore"):
        share = np.where(total > 0, np.abs(tail) / total, 0.0)
    return total * factor, np.clip(share, 0.0, 1.0), flags.any(axis=0)

# --------------------------------------------------------------------------- results


@contextmanager
def overflow_guard(speeds, gds, waviness, band_hz, freq_hz):
    """Turn a floating-point overflow of the spectral ride computation into an InputError.

    It names the road inputs and says which are outside a road's range (ISO 8608:
    Gd(n0) of the classes A-H from 1.6e-5 to 0.26 m^3, waviness near 2; road speeds up
    to ~100 m/s), so the user sees which option made the problem ill-posed.
    """
    try:
        with np.errstate(over="raise", invalid="raise"):
            yield
    except FloatingPointError:
        suspects = []
        gmax, vmax = float(np.max(gds)), float(np.max(speeds))
        if gmax > 1.0:
            suspects.append(f"Gd(n0) = {gmax:g} m^3 (class H is 0.26 m^3)")
        if not 0.5 <= waviness <= 5.0:
            suspects.append(f"waviness w = {waviness:g} (ISO 8608: 2)")
        if vmax > 1e3:
            suspects.append(f"speed V = {vmax:g} m/s")
        named = [f"V = {vmax:g} m/s", f"Gd(n0) = {gmax:g} m^3", f"w = {waviness:g}"]
        if freq_hz is not None:
            named.append("the custom grid freq_hz")
        elif band_hz is not None:  # the state-space paths have no band
            named.append(f"the band {tuple(float(b) for b in band_hz)} Hz")
        culprit = (", ".join(suspects) if suspects else
                   ", ".join(named[:-1]) + f" or {named[-1]}")
        raise InputError(f"the random-road response overflows double precision: {culprit} "
                         "makes the problem ill-posed") from None


def spectral_sweep(setup, speeds, gds, band_hz, points_per_decade, freq_hz):
    """Spectral RMS values over speeds x roughness values: (grid, spectra, delays, rms,
    tail shares, band-limited outputs).
    """
    plant = setup.plant
    f = (_custom_grid(freq_hz) if freq_hz is not None else
         ride_frequency_grid(band_hz, points_per_decade, plant.poles()))
    spectra = _spectra(setup, f)
    taus = delays(plant, speeds)
    var, tail, flags = integrate_spectra(spectra, speeds, taus, setup.waviness)
    rms = {c: np.sqrt(np.outer(var[:, k], gds)) for k, c in enumerate(spectra.columns)}
    return f, spectra, taus, rms, {c: tail[:, k] for k, c in enumerate(spectra.columns)}, [
        c for c, fl in zip(spectra.columns, flags, strict=True) if fl]
