"""ISO 2631-1:1997 frequency weightings and the frequency-weighted RMS acceleration.

The frequency weighting W(p), p = j 2 pi f, of ISO 2631-1 Annex A (the same
filters as ISO 8041) is the product

    W = K Hh Hl Ht Hs

of a band limit (high-pass Hh at f1, low-pass Hl at f2, both second-order
Butterworth, Q1 = Q2 = 1/sqrt(2)), an acceleration-velocity transition Ht
and an upward step Hs:

    Hh = p^2 / (p^2 + w1 p / Q1 + w1^2)
    Hl = w2^2 / (p^2 + w2 p / Q2 + w2^2)
    Ht = (1 + p / w3) / (1 + p / (Q4 w4) + p^2 / w4^2)
    Hs = (1 + p / (Q5 w5) + p^2 / w5^2) / (1 + p / (Q6 w6) + p^2 / w6^2) (w5 / w6)^2

with w_i = 2 pi f_i.  Wk is the vertical (z) weighting of a seated person, Wd
the horizontal (x, y) one (no Hs), We the rotational one (no Hs; for the
pitch acceleration [rad/s^2]) and Wb the vertical weighting of BS 6841 /
ISO 2631-4 (railway).  The frequency-weighted RMS acceleration a_w [m/s^2]
feeds the comfort reactions of Annex C; the multiplying factors k of
Table 1 (seated comfort: 1 for the seat's x, y, z; 0.63, 0.4, 0.2 m/rad
for its rotations rx, ry, rz) combine the axes into the vector sum
``a_v = sqrt(sum (k_i a_wi)^2)`` (section 8.2).
"""

__all__ = [
    "WeightingParameters",
    "ISO2631_WEIGHTINGS",
    "weighting_filter",
    "weighting_realisation",
    "weighting_magnitude",
    "weighted_rms_psd",
    "weighted_time_history",
    "weighted_rms_time",
]

import math
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from motovert._recursion import zpk_cascade
from motovert._validate import check_frequencies, check_nonnegative, check_uniform_time
from motovert.errors import InputError

_Q_BAND = 1.0 / math.sqrt(2.0)  # Q1 = Q2 of the band-limiting Butterworth filters


@dataclass(frozen=True)
class WeightingParameters:
    """Parameters of one ISO 2631-1 Annex A weighting (frequencies [Hz], Q and K [-]).

    Attributes
    ----------
    name : str
        "Wk", "Wd" or "Wb".
    f1, f2 : float
        High-pass and low-pass band limits [Hz].
    f3, f4, q4 : float
        Acceleration-velocity transition: zero [Hz], pole [Hz], pole Q [-].
    f5, q5, f6, q6 : float or None
        Upward step: zero pair [Hz], Q [-], pole pair [Hz], Q [-]; None for Wd
        (no upward step).
    k : float
        Gain K [-].
    """

    name: str
    f1: float
    f2: float
    f3: float
    f4: float
    q4: float
    f5: float | None
    q5: float | None
    f6: float | None
    q6: float | None
    k: float


#: ISO 2631-1 Annex A (Table A.1) weighting parameters, name -> :class:`WeightingParameters`.
ISO2631_WEIGHTINGS = MappingProxyType(
    {
        "Wk": WeightingParameters("Wk", 0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91,
                                  1.0),
        "Wd": WeightingParameters("Wd", 0.4, 100.0, 2.0, 2.0, 0.63, None, None, None, None,
                                  1.0),
        "Wb": WeightingParameters("Wb", 0.4, 100.0, 16.0, 16.0, 0.55, 2.5, 0.9, 4.0, 0.95,
                                  1.024),
        "We": WeightingParameters("We", 0.4, 100.0, 1.0, 1.0, 0.63, None, None, None, None,
                                  1.0),
    }
)

# --------------------------------------------------------------------------- helpers


def _parameters(name):
    if not isinstance(name, str) or name not in ISO2631_WEIGHTINGS:
        valid = ", ".join(repr(n) for n in ISO2631_WEIGHTINGS)
        raise InputError(f"unknown ISO 2631-1 frequency weighting {name!r}; valid: {valid}")
    return ISO2631_WEIGHTINGS[name]


def _sections(par):
    """The factors of W as (numerator, denominator) polynomials in s, descending powers."""
    w = {i: 2 * math.pi * f for i, f in enumerate(
        (par.f1, par.f2, par.f3, par.f4, par.f5, par.f6), start=1) if f is not None}
    sections = [
        ([1.0, 0.0, 0.0], [1.0, w[1] / _Q_BAND, w[1] ** 2]),  # Hh
        ([w[2] ** 2], [1.0, w[2] / _Q_BAND, w[2] ** 2]),  # Hl
        # Ht = (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2), scaled to a monic denominator
        ([w[4] ** 2 / w[3], w[4] ** 2], [1.0, w[4] / par.q4, w[4] ** 2]),
    ]
    if par.f5 is not None:
        # Hs = (s^2 + s w5/Q5 + w5^2) / (s^2 + s w6/Q6 + w6^2): the (w5/w6)^2 factor
        # cancels the normalisation of both quadratics
        sections.append(([1.0, w[5] / par.q5, w[5] ** 2], [1.0, w[6] / par.q6, w[6] ** 2]))
    return sections



def _signal(values, size, name, unit):
    arr = np.asarray(values, dtype=float)
    if arr.shape != (size,):
        raise InputError(
            f"{name} must be 1-D with one value per sample ({size}) [{unit}], got shape "
            f"{arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{name} must be finite [{unit}]")
    return arr


# --------------------------------------------------------------------------- weightings


def weighting_filter(name):
    """The ISO 2631-1 Annex A weighting W = K Hh Hl Ht Hs as a transfer function.

    Parameters
    ----------
    name : {"Wk", "Wd", "Wb", "We"}
        Weighting: Wk vertical (seated, z), Wd horizontal (x, y; no upward
        step Hs), Wb vertical after BS 6841 / ISO 2631-4, We rotational
        (rx, ry, rz; no upward step).

    Returns
    -------
    control.TransferFunction
        W(s) [-] from acceleration to weighted acceleration, input ``"acc"``,
        output ``"acc_<name>"`` (e.g. ``"acc_wk"``), named ``name``.

    Raises
    ------
    InputError
        Unknown weighting; the message lists the valid names.

    Examples
    --------
    >>> W = weighting_filter("Wk")
    >>> W.output_labels, round(float(abs(W(2j * np.pi * 4.0))), 3)
    (['acc_wk'], 0.967)
    """
    par = _parameters(name)
    num, den = np.array([par.k]), np.array([1.0])
    for n, d in _sections(par):
        num, den = np.polymul(num, n), np.polymul(den, d)
    import control  # here: the realisation and the magnitudes need none of it

    return control.tf(num, den, inputs="acc", outputs=f"acc_{name.lower()}", name=name)


def weighting_realisation(name):
    """The ISO 2631-1 weighting W = K Hh Hl Ht Hs as state-space arrays, in numpy.

    The factors in series, each second-order section ``s^2 + a1 s + w0^2`` in
    controllable canonical form with its second state scaled by ``w0``: no high-order
    polynomial is formed, so the entries stay about the size of the sections' own
    ``w_i`` (the expanded polynomial's coefficients span far more).

    Parameters
    ----------
    name : {"Wk", "Wd", "Wb", "We"}

    Returns
    -------
    (A, B, C, D) : tuple of ndarray
        ``x' = A x + B a``, ``a_w = C x + D a`` with ``a`` the acceleration [m/s^2]
        (shapes (n, n), (n, 1), (1, n), (1, 1)); its transfer function is
        :func:`weighting_filter`'s.

    Examples
    --------
    >>> A, B, C, D = weighting_realisation("Wk")
    >>> s = 2j * np.pi * 4.0
    >>> H = (C @ np.linalg.solve(s * np.eye(len(A)) - A, B) + D)[0, 0]
    >>> round(float(abs(H)), 3)
    0.967
    """
    par = _parameters(name)
    A, B = np.zeros((0, 0)), np.zeros((0, 1))
    C, D = np.zeros((1, 0)), np.array([[par.k]])
    for num, den in _sections(par):  # u -> section -> next section's input
        a1, a2 = den[1], den[2]
        b = np.concatenate([np.zeros(3 - len(num)), num])  # b0 s^2 + b1 s + b2
        w0 = math.sqrt(a2)  # second state scaled by w0: entries ~ w0, not w0^2
        As = np.array([[-a1, -w0], [w0, 0.0]])
        Bs = np.array([[1.0], [0.0]])
        Cs = np.array([[b[1] - b[0] * a1, (b[2] - b[0] * a2) / w0]])
        Ds = np.array([[b[0]]])
        n = A.shape[0]
        A = np.block([[A, np.zeros((n, 2))], [Bs @ C, As]])
        B = np.vstack([B, Bs @ D])
        C = np.hstack([Ds @ C, Cs])
        D = Ds @ D
    return A, B, C, D


def weighting_magnitude(name, freq_hz):
    """Gain ``|W(j 2 pi f)|`` of an ISO 2631-1 weighting, from the Annex A formulas [-].

    Evaluated with numpy, factor by factor, for all frequencies at once.

    Parameters
    ----------
    name : {"Wk", "Wd", "Wb", "We"}
        Weighting.
    freq_hz : array_like
        Frequencies f [Hz], >= 0.

    Returns
    -------
    ndarray or float
        ``|W|`` [-], shaped like ``freq_hz`` (a float for a scalar).

    Examples
    --------
    >>> np.round(weighting_magnitude("Wk", [1.0, 8.0]), 3)
    array([0.482, 1.036])
    """
    par = _parameters(name)
    f = check_frequencies(freq_hz, "frequency f", "Hz", allow_zero=True)
    p = 2j * np.pi * f
    w1, w2, w3, w4 = (2 * np.pi * x for x in (par.f1, par.f2, par.f3, par.f4))
    hh = p**2 / (p**2 + w1 * p / _Q_BAND + w1**2)
    hl = w2**2 / (p**2 + w2 * p / _Q_BAND + w2**2)
    ht = (1 + p / w3) / (1 + p / (par.q4 * w4) + p**2 / w4**2)
    gain = par.k * hh * hl * ht
    if par.f5 is not None:
        w5, w6 = 2 * np.pi * par.f5, 2 * np.pi * par.f6
        gain = gain * ((1 + p / (par.q5 * w5) + p**2 / w5**2)
                       / (1 + p / (par.q6 * w6) + p**2 / w6**2) * (w5 / w6) ** 2)
    mag = np.abs(gain)
    return float(mag) if mag.ndim == 0 else mag


# --------------------------------------------------------------------------- weighted RMS


def weighted_rms_psd(freq_hz, acc_psd, weighting="Wk"):
    """Frequency-weighted RMS acceleration from a one-sided PSD [m/s^2].

    ``a_w = sqrt(integral |W(f)|^2 G_a(f) df)``, by the trapezoid rule on the
    given frequency grid (so the band is the grid's span).

    Parameters
    ----------
    freq_hz : array_like
        Increasing frequencies f [Hz], >= 0, at least 2.
    acc_psd : array_like
        One-sided acceleration PSD G_a(f) [(m/s^2)^2/Hz], >= 0, one per frequency.
    weighting : {"Wk", "Wd", "Wb", "We"} or None, optional
        Weighting; None gives the plain (unweighted) RMS.

    Returns
    -------
    float
        ``a_w = sqrt(integral |W|^2 G_a df)`` [m/s^2], by the trapezoid rule on the grid.

    Examples
    --------
    >>> f = np.linspace(0.0, 10.0, 11)
    >>> weighted_rms_psd(f, np.full(11, 0.1), weighting=None)  # sqrt(0.1 * 10)
    1.0
    """
    f = check_frequencies(freq_hz, "frequency f", "Hz", allow_zero=True)
    if f.ndim != 1 or f.size < 2:
        raise InputError(
            f"frequency f must be 1-D with at least 2 values [Hz], got shape {f.shape}"
        )
    if np.any(np.diff(f) <= 0):
        raise InputError("frequency f must be strictly increasing [Hz]")
    g = _signal(acc_psd, f.size, "acceleration PSD G_a", "(m/s^2)^2/Hz")
    if np.any(g < 0):
        raise InputError(
            f"acceleration PSD G_a must be >= 0 [(m/s^2)^2/Hz], got min {float(g.min())}"
        )
    if weighting is not None:
        g = g * weighting_magnitude(weighting, f) ** 2
    return math.sqrt(float(np.trapezoid(g, f)))


def weighted_time_history(t, acc, weighting="Wk"):
    """Acceleration time history filtered through an ISO 2631-1 weighting [m/s^2].

    Each section of the Annex A transfer function is discretised by the bilinear
    (Tustin) transform of its poles and zeros (as ``scipy.signal.bilinear_zpk``) and
    the sections are run in series from rest (:func:`motovert._recursion.zpk_cascade`,
    the numbers of ``scipy.signal.sosfilt`` without its import).  The bilinear
    transform maps the analogue frequency (fs/pi) tan(pi f/fs) to f: the frequency
    error is below 1 % for f < fs/18, so sample at least ~20 times the highest
    frequency that matters (Wk is small above 80 Hz).

    Parameters
    ----------
    t : array_like
        Uniformly spaced, increasing times [s].
    acc : array_like
        Acceleration a(t) [m/s^2], one value per time.
    weighting : {"Wk", "Wd", "Wb", "We"} or None, optional
        Weighting; None returns a copy of ``acc``.

    Returns
    -------
    ndarray
        Weighted acceleration a_w(t) [m/s^2], starting from rest (a filter
        transient of about 2-3 s follows the start, see
        :func:`weighted_rms_time`).

    Examples
    --------
    >>> t = np.arange(0.0, 1.0, 0.001)
    >>> weighted_time_history(t, np.zeros_like(t)).shape
    (1000,)
    """
    t, dt = check_uniform_time(t)
    a = _signal(acc, t.size, "acceleration a", "m/s^2")
    if weighting is None:
        return a.copy()
    return zpk_cascade(_digital_sections(_parameters(weighting), 1.0 / dt), a)


def _digital_sections(par, fs):
    """The Annex A sections by the bilinear transform at ``fs`` [Hz]: (zeros, poles, gain)
    in the z plane, a zero at z = -1 for each pole beyond the section's zeros."""
    sections = []
    for num, den in _sections(par):
        zeros, poles = np.roots(num), np.roots(den)
        gain = num[0] / den[0] * float(np.real(np.prod(2 * fs - zeros) / np.prod(2 * fs - poles)))
        digital_zeros = np.concatenate([(2 * fs + zeros) / (2 * fs - zeros),
                                        -np.ones(poles.size - zeros.size)])
        sections.append((digital_zeros, (2 * fs + poles) / (2 * fs - poles), gain))
    zeros, poles, gain = sections[0]
    sections[0] = (zeros, poles, par.k * gain)  # the weighting's own gain, once
    return sections


def weighted_rms_time(t, acc, weighting="Wk", settle_time=0.0):
    """Frequency-weighted RMS acceleration of a time history [m/s^2].

    Filters ``acc`` with :func:`weighted_time_history` (bilinear transform of
    the Annex A filter) and returns the RMS of the samples at
    t >= t[0] + settle_time.

    Parameters
    ----------
    t : array_like
        Uniformly spaced, increasing times [s].
    acc : array_like
        Acceleration a(t) [m/s^2].
    weighting : {"Wk", "Wd", "Wb", "We"} or None, optional
        Weighting; None gives the plain RMS.
    settle_time : float, optional
        Initial duration left out of the RMS [s], >= 0 and shorter than the
        record; the 0.4 Hz high-pass of the weightings settles in about 5 s
        (its transient decays as exp(-1.78 t) [t in s]).

    Returns
    -------
    float
        a_w, the RMS of the weighted record after ``settle_time`` [m/s^2].

    Examples
    --------
    >>> t = np.arange(0.0, 20.0, 0.002)
    >>> a = np.sin(2 * np.pi * 4.0 * t)
    >>> round(weighted_rms_time(t, a, settle_time=5.0) * math.sqrt(2), 3)
    0.967
    """
    t, _ = check_uniform_time(t)
    settle = check_nonnegative(settle_time, "settle_time", "s", label="settling time",
                               error=InputError)
    keep = t >= t[0] + settle
    if not np.any(keep):
        raise InputError(
            f"settling time settle_time must be shorter than the record of {t[-1] - t[0]:.6g} "
            f"[s], got {settle}"
        )
    aw = weighted_time_history(t, acc, weighting)[keep]
    return math.sqrt(float(np.mean(aw**2)))
