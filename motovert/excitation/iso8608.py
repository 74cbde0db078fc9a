"""Road roughness after ISO 8608:2016: the class table and the road spectra.

The vertical road profile h(x) [m] along the travelled distance x [m] is a
stationary random process with the one-sided spatial displacement PSD

    Gd(n) = Gd(n0) (n / n0)^-w      [m^3],

with the spatial frequency n [cycles/m], the reference n0 = 0.1 cycles/m and
the waviness w = 2 of ISO 8608.  At a constant speed V [m/s] a wheel sees the
temporal frequency f = n V [Hz] and the temporal PSD G(f) = Gd(f/V) / V
[m^2/Hz].

Random profiles with these spectra are :mod:`motovert.excitation.synthesis`.  This module
is pure numpy/scipy: it never imports python-control or matplotlib, so the road can feed
any layer.

References
----------
ISO 8608:2016, Mechanical vibration -- Road surface profiles -- Reporting of
measured data.

Agostinacchio, M., Ciampa, D. and Olita, S. (2014). The vibrations induced by
surface irregularities in road pavements -- a Matlab approach. European
Transport Research Review 6, 267-275. doi:10.1007/s12544-013-0127-8
"""

__all__ = [
    "RoadClass",
    "ISO8608_CLASSES",
    "N0",
    "road_class",
    "gd_n0",
    "spatial_psd",
    "temporal_psd",
    "velocity_psd",
    "acceleration_psd",
    "velocity_psd_level",
    "white_velocity_intensity",
    "band_variance",
    "BOUNDS",
]

import math
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from motovert._validate import (
    check_choice,
    check_frequencies,
    check_positive,
    check_real,
    check_speed,
)
from motovert.errors import InputError

#: ISO 8608 reference spatial frequency n0 [cycles/m].
N0 = 0.1

#: The class values :func:`gd_n0` knows.
BOUNDS = ("lower", "mean", "upper")

@dataclass(frozen=True)
class RoadClass:
    """One ISO 8608 road class: bounds and geometric mean of Gd(n0).

    Attributes
    ----------
    name : str
        Class letter, "A" (best) to "H" (worst).
    lower : float or None
        Lower bound of Gd(n0) [m^3]; None for class A (no lower bound).
    mean : float
        Geometric mean of Gd(n0) [m^3], the class value printed by ISO 8608.
    upper : float or None
        Upper bound of Gd(n0) [m^3]; None for class H (no upper bound).
    """

    name: str
    lower: float | None
    mean: float
    upper: float | None


#: The ISO 8608:2016 classes A..H, name -> :class:`RoadClass`; Gd(n0) in [m^3]
#: at n0 = 0.1 cycles/m.  Read-only.
ISO8608_CLASSES = MappingProxyType(
    {
        "A": RoadClass("A", None, 16e-6, 32e-6),
        "B": RoadClass("B", 32e-6, 64e-6, 128e-6),
        "C": RoadClass("C", 128e-6, 256e-6, 512e-6),
        "D": RoadClass("D", 512e-6, 1024e-6, 2048e-6),
        "E": RoadClass("E", 2048e-6, 4096e-6, 8192e-6),
        "F": RoadClass("F", 8192e-6, 16384e-6, 32768e-6),
        "G": RoadClass("G", 32768e-6, 65536e-6, 131072e-6),
        "H": RoadClass("H", 131072e-6, 262144e-6, None),
    }
)


# --------------------------------------------------------------------------- validation


def _lookup_class(name):
    if isinstance(name, RoadClass):
        return name
    key = name.strip().upper() if isinstance(name, str) else None
    if key not in ISO8608_CLASSES:
        valid = ", ".join(ISO8608_CLASSES)
        raise InputError(f"unknown ISO 8608 road class {name!r}; valid: {valid}")
    return ISO8608_CLASSES[key]


def as_gd_n0(value):
    """Gd(n0) [m^3] from a class name, a RoadClass (geometric mean) or a number."""
    if isinstance(value, (str, RoadClass)):
        return _lookup_class(value).mean
    return check_positive(value, "Gd(n0)", "m^3", label="road roughness", error=InputError)



def check_waviness(waviness):
    """The road waviness w [-] as a float > 0, or InputError."""
    return check_positive(waviness, "w", "-", label="waviness", error=InputError)


def check_n0(n0):
    """The reference spatial frequency n0 [cycles/m] as a float > 0, or InputError."""
    return check_positive(n0, "n0", "cycles/m", label="reference spatial frequency",
                          error=InputError)


def check_spatial_band(band):
    """A spatial frequency band (n1, n2) [cycles/m] with 0 < n1 < n2, or InputError."""
    try:
        n1, n2 = band
    except (TypeError, ValueError):
        raise InputError(
            f"spatial frequency band must be a pair (n1, n2) [cycles/m], got {band!r}"
        ) from None
    n1 = check_real(n1, "n1", "cycles/m", label="band lower spatial frequency",
                    error=InputError)
    n2 = check_real(n2, "n2", "cycles/m", label="band upper spatial frequency",
                    error=InputError)
    if n1 <= 0:
        raise InputError(
            f"band lower spatial frequency n1 must be > 0 [cycles/m], got {n1}"
        )
    if n2 <= n1:
        raise InputError(
            f"spatial frequency band must satisfy 0 < n1 < n2 [cycles/m], got n1={n1}, n2={n2}"
        )
    return n1, n2

def band_integral(gd, n0, w, a, b):
    """Closed form of the integral of Gd(n) over [a, b], stable for narrow bins and w ~ 1."""
    log_ratio = np.log(b / a)
    return gd * n0**w * a ** (1.0 - w) * log_ratio * _exprel((1.0 - w) * log_ratio)


def _exprel(x):
    """``(exp(x) - 1) / x``, 1 at x = 0, to round-off (``expm1`` keeps small x exact).

    numpy's own, not ``scipy.special.exprel``: importing scipy.special would add about
    half a second to every command that touches a road.
    """
    x = np.asarray(x, dtype=float)
    safe = np.where(x == 0.0, 1.0, x)
    return np.where(x == 0.0, 1.0, np.expm1(safe) / safe)


# --------------------------------------------------------------------------- classes


def road_class(name):
    """Look up an ISO 8608 road class by its letter.

    Parameters
    ----------
    name : str or RoadClass
        Class letter "A" to "H", case-insensitive (surrounding spaces ignored).
        A :class:`RoadClass` is returned unchanged.

    Returns
    -------
    RoadClass
        Lower bound, geometric mean and upper bound of Gd(n0) [m^3].

    Raises
    ------
    InputError
        If the name is not one of A..H; the message lists the valid classes.

    Examples
    --------
    >>> road_class("c").mean
    0.000256
    """
    return _lookup_class(name)


def gd_n0(road_class, bound="mean"):
    """Gd(n0), the displacement PSD at n0 = 0.1 cycles/m, of a road class [m^3].

    Parameters
    ----------
    road_class : str, RoadClass or float
        Class letter "A".."H" (case-insensitive), a :class:`RoadClass`, or a
        value of Gd(n0) [m^3] (> 0), which is returned as it is.
    bound : {"mean", "lower", "upper"}, optional
        Which value of the class: the geometric mean (default, the value ISO
        8608 prints as the class value), or the lower or upper class bound.

    Returns
    -------
    float
        Gd(n0) [m^3].

    Raises
    ------
    InputError
        Unknown class or bound, a non-positive number, or a bound the class
        lacks (class A has no lower bound, class H no upper bound).

    Warnings
    --------
    Many public codes (e.g. the 2^k form of Agostinacchio et al. 2014) use the
    class *upper* bound as "the class value": that is twice the PSD, and
    sqrt(2) times the RMS height, of the geometric mean used here by default.
    Say ``bound="upper"`` to reproduce them.

    Examples
    --------
    >>> gd_n0("C")
    0.000256
    >>> gd_n0("C", bound="upper")
    0.000512
    """
    bound = check_choice(bound, "road class bound", BOUNDS)
    if not isinstance(road_class, (str, RoadClass)):
        return as_gd_n0(road_class)
    cls = _lookup_class(road_class)
    value = getattr(cls, bound)
    if value is None:
        raise InputError(f"ISO 8608 road class {cls.name} has no {bound} bound of Gd(n0) [m^3]")
    return value


# --------------------------------------------------------------------------- spectra


def spatial_psd(n, gd_n0, waviness=2.0, n0=N0):
    """One-sided spatial displacement PSD Gd(n) = Gd(n0) (n/n0)^-w [m^3].

    Parameters
    ----------
    n : array_like
        Spatial frequencies [cycles/m], > 0.
    gd_n0 : float, str or RoadClass
        Gd(n0) [m^3], or a road class (its geometric mean).
    waviness : float, optional
        Waviness w [-] (ISO 8608: 2).
    n0 : float, optional
        Reference spatial frequency [cycles/m] (ISO 8608: 0.1).

    Returns
    -------
    ndarray
        Gd(n) [m^3], shaped like ``n``.

    Examples
    --------
    >>> float(spatial_psd(0.2, "A"))
    4e-06
    """
    n = check_frequencies(n, "spatial frequency n", "cycles/m")
    gd, w, n0 = as_gd_n0(gd_n0), check_waviness(waviness), check_n0(n0)
    return gd * (n / n0) ** (-w)


def temporal_psd(freq_hz, speed, gd_n0, waviness=2.0, n0=N0):
    """One-sided temporal displacement PSD seen at speed V: G(f) = Gd(f/V)/V [m^2/Hz].

    Parameters
    ----------
    freq_hz : array_like
        Temporal frequencies f [Hz], > 0.
    speed : float
        Forward speed V [m/s], > 0.
    gd_n0 : float, str or RoadClass
        Gd(n0) [m^3], or a road class (its geometric mean).
    waviness : float, optional
        Waviness w [-] (ISO 8608: 2).
    n0 : float, optional
        Reference spatial frequency [cycles/m].

    Returns
    -------
    ndarray
        G(f) [m^2/Hz].

    Examples
    --------
    >>> float(temporal_psd(2.0, 20.0, "A"))  # n = 0.1 cycles/m: Gd(n0)/V
    8e-07
    """
    f = check_frequencies(freq_hz, "frequency f", "Hz")
    v = check_speed(speed)
    return spatial_psd(f / v, gd_n0, waviness, n0) / v


def _derivative_psd(freq_hz, speed, gd_n0, waviness, n0, order, what):
    f = check_frequencies(freq_hz, "frequency f", "Hz", allow_zero=True)
    v, gd, w, n0 = check_speed(speed), as_gd_n0(gd_n0), check_waviness(waviness), check_n0(n0)
    exponent = 2 * order - w
    if exponent < 0 and np.any(f == 0):
        raise InputError(
            f"frequency f must be > 0 [Hz] for the road {what} PSD with waviness w={w} "
            "(it diverges at f = 0)"
        )
    # (2 pi f)^(2 order) Gd(n0) (f/(n0 V))^-w / V, written so that f = 0 is finite
    return (2 * np.pi) ** (2 * order) * gd * n0**w * v ** (w - 1) * f**exponent


def velocity_psd(freq_hz, speed, gd_n0, waviness=2.0, n0=N0):
    """One-sided road-velocity PSD (2 pi f)^2 G(f) [(m/s)^2/Hz].

    For w = 2 it is white, equal to :func:`velocity_psd_level` at every f.

    Parameters
    ----------
    freq_hz : array_like
        Temporal frequencies f [Hz], >= 0 (f = 0 only if w <= 2).
    speed, gd_n0, waviness, n0
        As in :func:`temporal_psd`.

    Returns
    -------
    ndarray
        Velocity PSD [(m/s)^2/Hz].

    Examples
    --------
    >>> np.allclose(velocity_psd([0.0, 1.0, 10.0], 20.0, "C"), velocity_psd_level("C", 20.0))
    True
    """
    return _derivative_psd(freq_hz, speed, gd_n0, waviness, n0, 1, "velocity")


def acceleration_psd(freq_hz, speed, gd_n0, waviness=2.0, n0=N0):
    """One-sided road-acceleration PSD (2 pi f)^4 G(f) [(m/s^2)^2/Hz].

    Parameters
    ----------
    freq_hz : array_like
        Temporal frequencies f [Hz], >= 0 (f = 0 only if w <= 4).
    speed, gd_n0, waviness, n0
        As in :func:`temporal_psd`.

    Returns
    -------
    ndarray
        Acceleration PSD [(m/s^2)^2/Hz]; grows as f^2 for w = 2.

    Examples
    --------
    >>> a = acceleration_psd([1.0, 2.0], 20.0, "C")
    >>> float(a[1] / a[0])
    4.0
    """
    return _derivative_psd(freq_hz, speed, gd_n0, waviness, n0, 2, "acceleration")


def velocity_psd_level(gd_n0, speed, n0=N0):
    """Level of the white road-velocity PSD for w = 2: (2 pi n0)^2 Gd(n0) V [(m/s)^2/Hz].

    One-sided, per Hz.

    Parameters
    ----------
    gd_n0 : float, str or RoadClass
        Gd(n0) [m^3], or a road class (its geometric mean).
    speed : float
        Forward speed V [m/s], > 0.
    n0 : float, optional
        Reference spatial frequency [cycles/m].

    Returns
    -------
    float
        G_v [(m/s)^2/Hz].

    Examples
    --------
    >>> round(velocity_psd_level("A", 20.0), 12)
    0.000126330936
    """
    n0 = check_n0(n0)
    return (2 * math.pi * n0) ** 2 * as_gd_n0(gd_n0) * check_speed(speed)


def white_velocity_intensity(gd_n0, speed, n0=N0):
    """Intensity W of the white noise that, as road velocity, gives the w = 2 road [m^2/s].

    ``E[w(t) w(s)] = W delta(t - s)`` with W = G_v / 2 = 2 pi^2 n0^2 Gd(n0) V,
    half the one-sided level of :func:`velocity_psd_level` (a unit-intensity
    white noise has the one-sided PSD 2 per Hz).  Use it for Lyapunov
    (covariance) computations with a road-velocity input.

    Parameters
    ----------
    gd_n0, speed, n0
        As in :func:`velocity_psd_level`.

    Returns
    -------
    float
        W [m^2/s] ((m/s)^2 per Hz, two-sided).

    Examples
    --------
    >>> math.isclose(white_velocity_intensity("A", 20.0), velocity_psd_level("A", 20.0) / 2)
    True
    """
    n0 = check_n0(n0)
    return 2 * math.pi**2 * n0**2 * as_gd_n0(gd_n0) * check_speed(speed)


def band_variance(gd_n0, n1, n2, waviness=2.0, n0=N0):
    """Height variance of the road in the band n1 <= n <= n2 (closed form) [m^2].

    ``integral Gd(n) dn = Gd(n0) n0^w (n2^(1-w) - n1^(1-w)) / (1 - w)``,
    ``Gd(n0) n0 ln(n2/n1)`` for w = 1 and ``Gd(n0) n0^2 (1/n1 - 1/n2)`` for w = 2.

    Parameters
    ----------
    gd_n0 : float, str or RoadClass
        Gd(n0) [m^3], or a road class (its geometric mean).
    n1, n2 : float
        Band edges [cycles/m], 0 < n1 < n2.
    waviness : float, optional
        Waviness w [-].
    n0 : float, optional
        Reference spatial frequency [cycles/m].

    Returns
    -------
    float
        Variance [m^2].

    Examples
    --------
    >>> round(band_variance("A", 0.01, 10.0), 12)  # 16e-6 * 0.01 * 99.9
    1.5984e-05
    """
    n1, n2 = check_spatial_band((n1, n2))
    gd, w, n0 = as_gd_n0(gd_n0), check_waviness(waviness), check_n0(n0)
    return float(band_integral(gd, n0, w, n1, n2))
