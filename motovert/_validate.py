"""Small validators shared by every layer; they raise motovert errors in physics language."""

import math
from collections.abc import Iterable, Mapping
from numbers import Real

import numpy as np

from motovert.errors import InputError, ParameterError

__all__ = ["check_count", "check_real", "check_positive", "check_nonnegative", "check_choice",
           "check_uniform_time", "name_list", "check_speed", "check_frequencies", "check_band",
           "FREQ_RANGE_HZ", "check_options"]


def _describe(name, label):
    return f"{label} {name}" if label else name


def check_real(value, name, unit, *, label="", error=ParameterError):
    """Return ``value`` as a float, or raise if it is not a finite real number.

    Parameters
    ----------
    value : object
        The value to check.
    name : str
        Its symbol, e.g. ``"k_sf"``.
    unit : str
        Its unit, e.g. ``"N/m"``; printed in brackets.
    label : str, optional
        Words in front of the name, e.g. ``"front suspension stiffness"``.
    error : type, optional
        The exception class to raise (default :class:`ParameterError`).
    """
    who = _describe(name, label)
    if isinstance(value, bool) or not isinstance(value, (Real, np.floating, np.integer)):
        raise error(f"{who} must be a real number [{unit}], got {value!r}")
    try:
        value = float(value)
    except OverflowError:  # an int of 400 digits (not printed: str() of it may refuse)
        raise error(f"{who} must be finite [{unit}], got a {type(value).__name__} beyond "
                    "the float range (1.8e308)") from None
    if not math.isfinite(value):
        raise error(f"{who} must be finite [{unit}], got {value}")
    return value


def check_positive(value, name, unit, *, label="", error=ParameterError):
    """Return ``value`` as a float if it is finite and > 0, else raise (see :func:`check_real`)."""
    value = check_real(value, name, unit, label=label, error=error)
    if value <= 0:
        raise error(f"{_describe(name, label)} must be > 0 [{unit}], got {value}")
    return value


def check_nonnegative(value, name, unit, *, label="", error=ParameterError):
    """Return ``value`` as a float if it is finite and >= 0, else raise (see :func:`check_real`)."""
    value = check_real(value, name, unit, label=label, error=error)
    if value < 0:
        raise error(f"{_describe(name, label)} must be >= 0 [{unit}], got {value}")
    return value


def name_list(names, kind, *, error=InputError):
    """``names`` as a list of str: one name, or an iterable (list, tuple, ...) of names.

    Raises ``error`` naming ``kind`` (e.g. ``"output"``) for anything else: a
    number, None inside a list, a mapping, an unhashable item.
    """
    if isinstance(names, str):
        return [names]
    if isinstance(names, (Mapping, bytes)) or not isinstance(names, Iterable):
        raise error(f"{kind} names must be a name or a list of names, got "
                    f"{type(names).__name__} {names!r:.60}")
    names = list(names)
    bad = [n for n in names if not isinstance(n, str)]
    if bad:
        raise error(f"{kind} names must be strings, got {type(bad[0]).__name__} {bad[0]!r:.60}")
    return names


def check_count(n, name, minimum, *, error=InputError):
    """Return ``n`` as an int if it is a whole number (not a bool) >= ``minimum``, else raise."""
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < minimum:
        raise error(f"{name} must be a whole number >= {minimum}, got {n!r}")
    return int(n)


def check_options(options, function, taken, what, *, error=InputError):
    """Refuse a key of ``options`` (``**kwargs`` for ``function``) it does not accept.

    ``taken`` are ``function``'s parameters the caller sets itself (not the user's);
    ``what`` is ``(noun, whose)`` for the message, e.g. ``("ride option(s)", "of the
    equivalent linearisation")``.  Without the check, the key was a TypeError from deep
    inside the computation.
    """
    import inspect

    valid = [p for p in inspect.signature(function).parameters if p not in taken]
    unknown = sorted(str(k) for k in options if k not in valid)
    if unknown:
        raise error(f"unknown {what[0]} {', '.join(map(repr, unknown))} {what[1]}; valid: "
                    f"{', '.join(valid) or 'none'}")


def check_choice(value, name, choices, *, error=InputError):
    """Return ``value`` if it is one of ``choices``, else raise listing the valid ones."""
    if value not in choices:
        valid = ", ".join(repr(c) for c in choices)
        raise error(f"unknown {name} {value!r}; valid: {valid}")
    return value


def check_uniform_time(t):
    """Return (t, dt) for a 1-D, increasing, uniformly spaced time grid [s]."""
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise InputError(
            f"time grid t must be 1-D with at least 2 samples [s], got shape {t.shape}"
        )
    if not np.all(np.isfinite(t)):
        raise InputError("time grid t must be finite [s]")
    steps = np.diff(t)
    dt = (t[-1] - t[0]) / (t.size - 1)
    if dt <= 0 or np.any(steps <= 0):
        raise InputError("time grid t must be strictly increasing [s]")
    if np.max(np.abs(steps - dt)) > 1e-6 * dt:
        raise InputError(
            "time grid t must be uniformly spaced [s]; steps range from "
            f"{steps.min():.6g} to {steps.max():.6g}"
        )
    return t, float(dt)


def check_speed(speed):
    """Return the forward speed V [m/s] as a float if it is finite and > 0, else InputError.

    The one wording of a bad speed everywhere: ``forward speed V must be > 0 [m/s]``.
    """
    return check_positive(speed, "V", "m/s", label="forward speed", error=InputError)


def check_frequencies(values, name="frequency f", unit="Hz", *, allow_zero=False):
    """Return ``values`` as a float array of frequencies: non-empty, finite, > 0 (or >= 0).

    Parameters
    ----------
    values : array_like
        The frequencies, any shape.
    name, unit : str
        Their name and unit in messages (``"frequency f"``, ``"Hz"``; ``"spatial frequency
        n"``, ``"cycles/m"``).
    allow_zero : bool, optional
        Accept 0 (default False: every frequency must be > 0).
    """
    arr = np.asarray(values, dtype=float)
    if arr.size == 0:
        raise InputError(f"{name} must not be empty [{unit}]")
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{name} must be finite [{unit}]")
    low = float(arr.min())
    if allow_zero and low < 0:
        raise InputError(f"{name} must be >= 0 [{unit}], got min {low}")
    if not allow_zero and low <= 0:
        raise InputError(f"{name} must be > 0 [{unit}], got min {low}")
    return arr


#: Frequencies motovert analyses [Hz]: 1e-9 Hz (a period of 32 years) to 1e9 Hz, six decades
#: beyond any vehicle mode on both sides, where ``omega^2 M``, the acceleration spectra
#: (``omega^4`` times a squared gain) and the road displacement PSD (``~ f^-2``) stay far
#: inside the float range.
FREQ_RANGE_HZ = (1e-9, 1e9)


def check_band(band, what="frequency band"):
    """Return ``(f_lo, f_hi)`` [Hz] as floats if 0 < f_lo < f_hi are finite, else raise.

    Both edges must lie in :data:`FREQ_RANGE_HZ` (1e-9 to 1e9 Hz).
    """
    try:
        lo, hi = band
    except (TypeError, ValueError):
        raise InputError(f"{what} must be a pair (f_lo, f_hi) [Hz], got {band!r}") from None
    lo = check_real(lo, "f_lo", "Hz", label=f"{what} lower edge", error=InputError)
    hi = check_real(hi, "f_hi", "Hz", label=f"{what} upper edge", error=InputError)
    if lo <= 0:
        raise InputError(f"{what} lower edge f_lo must be > 0 [Hz], got {lo}")
    if hi == lo:
        raise InputError(f"{what} is empty: f_lo = f_hi = {lo} [Hz]; need 0 < f_lo < f_hi")
    if hi < lo:
        raise InputError(f"{what} is inverted: f_lo = {lo} > f_hi = {hi} [Hz]; need "
                         "0 < f_lo < f_hi")
    low, high = FREQ_RANGE_HZ
    if lo < low or hi > high:
        raise InputError(f"{what} ({lo:g}, {hi:g}) [Hz] leaves the range {low:g} to {high:g} Hz "
                         "that motovert analyses (six decades beyond any vehicle mode)")
    return lo, hi
