"""Road profiles: the road height as a function of distance (the common interface).

A profile is an immutable object with two vectorised methods,

* ``height(x)``: the road height r [m] (positive up) at the distance x [m] along the road,
* ``slope(x)``: its derivative dr/dx [-],

plus ``to_dict()`` (a plain description that
:func:`~motovert.excitation.spec.profile_from_spec` turns back into the profile) and
``x_end`` (the distance beyond which the road no longer changes) [m].

Conventions
-----------
* Every analytic feature starts at its ``x0`` [m] and the road is flat at height 0
  before it, so with ``x0 >= 0`` the road is 0 for all x < 0: a bike that starts with
  its front wheel at x = 0 starts on flat road.
  :class:`~motovert.excitation.samples.Samples` holds its end values.
* Where a formula changes (a breakpoint, a kink) ``height`` and ``slope`` return the
  value just after it (they are right-continuous).
* :func:`~motovert.excitation.wheels.wheel_inputs` puts the front wheel at x = 0 at t = 0,
  moving forward at the constant speed V; the rear wheel trails by the wheelbase p, so it
  meets every point of the road p / V later.  The road velocities are V * slope, exactly.

Symbols: r road height [m], x distance [m], h feature height [m], L feature length [m],
x0 feature start [m], L_r rise length of a smoothed step [m], A amplitude [m],
lambda wavelength [m], n = 1 / lambda spatial frequency [cycles/m], phi phase [rad],
V forward speed [m/s], p wheelbase [m], t time [s].

This module is pure numpy: it imports neither the control layer nor matplotlib.
"""

__all__ = ["Profile"]

import math
from abc import ABC, abstractmethod
from typing import ClassVar

import numpy as np

from motovert._validate import check_nonnegative, check_positive, check_real
from motovert.errors import InputError

TWO_PI = 2.0 * math.pi


# --------------------------------------------------------------------------- helpers
#: Largest magnitude [m] of a profile's heights, lengths and positions: a road of
#: 1000 km.  Beyond it (1e308 m) the phases 2 pi x / L and the squares of the response
#: overflow double precision instead of giving a result.
ROAD_EXTENT_M = 1e6

#: Shortest feature length, rise or wavelength [m] (a micrometre): the spatial
#: frequency 1/L of a shorter one overflows double precision towards L = 0, and its
#: temporal content V / L needs more time steps than any run can hold.
MIN_ROAD_LENGTH_M = 1e-6


def on_road(value, name, unit, label, low=f"{-ROAD_EXTENT_M:g}"):
    """``value`` if it is not a distance [m] or its magnitude is at most ROAD_EXTENT_M."""
    if unit == "m" and abs(value) > ROAD_EXTENT_M:
        raise InputError(f"{label} {name} must be between {low} and {ROAD_EXTENT_M:g} [m], "
                         f"got {value:g}")
    return value


def real_value(value, name, unit, label):
    """A finite real profile parameter (:func:`~motovert._validate.check_real`,
    InputError); a distance [m] lies within +-ROAD_EXTENT_M.
    """
    return on_road(check_real(value, name, unit, label=label, error=InputError), name, unit,
                    label)


def positive_value(value, name, unit, label):
    """A finite profile parameter > 0 (:func:`~motovert._validate.check_positive`,
    InputError); a distance [m] is at most ROAD_EXTENT_M.
    """
    return on_road(check_positive(value, name, unit, label=label, error=InputError), name,
                    unit, label, low="0 (excluded)")


def length_value(value, name, label, *, allow_zero=False):
    """A feature length [m] from MIN_ROAD_LENGTH_M to ROAD_EXTENT_M (or 0 if ``allow_zero``,
    e.g. the rise of a sharp step)."""
    check = check_nonnegative if allow_zero else check_positive
    value = check(value, name, "m", label=label, error=InputError)
    if not (MIN_ROAD_LENGTH_M <= value <= ROAD_EXTENT_M or allow_zero and value == 0):
        zero = "0 or " if allow_zero else ""
        raise InputError(f"{label} {name} must be {zero}between {MIN_ROAD_LENGTH_M:g} and "
                         f"{ROAD_EXTENT_M:g} [m], got {value:g}")
    return value


def nonzero_value(value, name, unit, label, hint):
    """A finite, nonzero profile parameter; ``hint`` says what its sign means."""
    value = real_value(value, name, unit, label)
    if value == 0:
        raise InputError(f"{label} {name} must be nonzero [{unit}] ({hint}), got 0.0")
    return value


def as_distances(x):
    """The distance argument as a float array, or raise if it is not finite."""
    try:
        arr = np.asarray(x, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError(f"distance x must be real numbers [m], got {x!r}") from exc
    if not np.all(np.isfinite(arr)):
        raise InputError("distance x must be finite [m], got NaN or inf")
    return arr


def scalar_or_array(values, arr):
    """Return a float for a scalar argument, else the array."""
    return float(values) if arr.ndim == 0 else values


# --------------------------------------------------------------------------- base
class Profile(ABC):
    """Common interface of every road profile (see the module docstring).

    Subclasses implement ``_height(x)`` and ``_slope(x)`` on a finite float array.
    """

    kind: ClassVar[str] = ""

    def height(self, x):
        """Road height r at the distance x.

        Parameters
        ----------
        x : float or array_like
            Distance along the road [m], finite.

        Returns
        -------
        float or numpy.ndarray
            Road height [m], positive up; a float for a scalar ``x``, else an array
            of the shape of ``x``.

        Raises
        ------
        InputError
            If ``x`` is not a finite real number or array.
        """
        arr = as_distances(x)
        return scalar_or_array(self._height(arr), arr)

    def slope(self, x):
        """Road slope dr/dx at the distance x (see :meth:`height`) [-]."""
        arr = as_distances(x)
        return scalar_or_array(self._slope(arr), arr)

    @property
    @abstractmethod
    def x_end(self):
        """Distance beyond which the road height no longer changes [m] (inf if never)."""

    @abstractmethod
    def to_dict(self):
        """A plain dict ``{"kind": ..., **parameters}`` describing the profile."""

    def temporal_content(self, speed):
        """The road's fastest content at the wheel at the speed V [m/s].

        A feature of duration tau counts as one period, f = 1 / tau.  Each profile kind
        says what carries it (a wavelength, a bump length, a point spacing).

        Returns
        -------
        (float or None, str)
            The frequency f [Hz] (0: nothing to resolve; None: unknown) and a description
            of the feature that sets it.
        """
        return None, f"a {type(self).__name__} road of unknown content"

    def max_temporal_frequency(self, speed):
        """The highest significant temporal frequency f [Hz] at the speed V [m/s] (None if
        unknown): the first item of :meth:`temporal_content`.  A profile of its own kind may
        define just this method."""
        return self.temporal_content(speed)[0]

    @abstractmethod
    def _height(self, x): ...

    @abstractmethod
    def _slope(self, x): ...

    def __repr__(self):
        spec = self.to_dict()
        args = ", ".join(f"{k}={v!r}" for k, v in spec.items() if k != "kind")
        return f"{type(self).__name__}({args})"


def set_fields(obj, **values):
    """Set the fields of a frozen profile dataclass once, in its constructor."""
    for name, value in values.items():
        object.__setattr__(obj, name, value)
