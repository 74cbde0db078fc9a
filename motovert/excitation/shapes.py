"""The analytic road profiles: step, ramp, cosine bump, sine and sine sweep.

Each is a :class:`~motovert.excitation.profile.Profile` (see its conventions): flat at 0
before its start ``x0``, right-continuous, with an exact analytic slope.

Symbols: r road height [m], x distance [m], h feature height [m], L feature length [m],
x0 feature start [m], L_r rise length of a smoothed step [m], A amplitude [m],
lambda wavelength [m], n = 1 / lambda spatial frequency [cycles/m], phi phase [rad].
"""

__all__ = ["Step", "Ramp", "CosineBump", "Sine", "Sweep"]

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from motovert.excitation.profile import (
    TWO_PI,
    Profile,
    as_distances,
    length_value,
    nonzero_value,
    positive_value,
    real_value,
    scalar_or_array,
    set_fields,
)


# --------------------------------------------------------------------------- step
@dataclass(frozen=True, init=False, repr=False)
class Step(Profile):
    """A step of height h at x0, sharp or smoothed by a half-cosine over ``rise_length``.

    ::

        r(x) = 0                                   x < x0
        r(x) = h/2 (1 - cos(pi (x - x0) / L_r))    x0 <= x < x0 + L_r   (if L_r > 0)
        r(x) = h                                   x >= x0 + L_r

    Parameters
    ----------
    height : float
        Step height h [m]; finite and nonzero, negative for a step down.
    x0 : float, optional
        Start of the step [m] (default 0).
    rise_length : float, optional
        Rise length L_r >= 0 [m] (default 0: a sharp step).  The parameter is stored
        as ``h``, ``x0`` and ``rise_length`` (``height`` is the method).

    Notes
    -----
    A sharp step (``rise_length=0``) has the slope h delta(x - x0), a Dirac impulse:
    :meth:`slope` returns only its regular part, **0 everywhere**.  In time the road
    velocity is h delta(t - t0) (t0 = x0 / V at the front wheel), an impulse.  A
    linear model whose tyre has a damping c_t (force c_t (r' - z_u') on the unsprung
    mass m_u) feels the impulse c_t h [N s], i.e. a jump of c_t h / m_u [m/s] in the
    unsprung velocity at t0, on top of the displacement step; feeding it the
    ``road_*_vel = 0`` of :func:`wheel_inputs` misses that jump.  Either give a
    ``rise_length > 0`` (finite, exact slope up to h pi / (2 L_r)) or add the jump
    yourself.  A tyre without damping sees only the displacement step: exact either way.

    Examples
    --------
    >>> step = Step(0.05, x0=1.0, rise_length=0.2)
    >>> step.height([0.0, 1.1, 2.0])
    array([0.   , 0.025, 0.05 ])
    >>> round(step.slope(1.1), 6)         # h pi / (2 L_r) at mid-rise
    0.392699
    >>> Step(0.05).slope(0.0)             # the Dirac is not returned
    0.0
    """

    kind: ClassVar[str] = "step"
    h: float
    x0: float
    rise_length: float

    def __init__(self, height, x0=0.0, rise_length=0.0):
        set_fields(
            self,
            h=nonzero_value(height, "h", "m", "step height", "negative for a step down"),
            x0=real_value(x0, "x0", "m", "step start"),
            rise_length=length_value(rise_length, "L_r", "step rise length",
                                     allow_zero=True),
        )

    @property
    def x_end(self):
        return self.x0 + self.rise_length

    def to_dict(self):
        return {"kind": self.kind, "height": self.h, "x0": self.x0,
                "rise_length": self.rise_length}

    def temporal_content(self, speed):
        """V / (2 L_r) (the half cosine of the rise); 0 for a sharp step, applied exactly."""
        if self.rise_length == 0:
            return 0.0, "a sharp step (its jump is applied exactly)"
        return speed / (2 * self.rise_length), f"the step's rise over {self.rise_length:g} m"

    def _height(self, x):
        s = x - self.x0
        if self.rise_length == 0:
            return np.where(s >= 0, self.h, 0.0)
        rising = (s >= 0) & (s < self.rise_length)
        smooth = 0.5 * self.h * (1.0 - np.cos(math.pi * s / self.rise_length))
        return np.where(rising, smooth, np.where(s >= 0, self.h, 0.0))

    def _slope(self, x):
        if self.rise_length == 0:
            return np.zeros_like(x)
        s = x - self.x0
        rising = (s >= 0) & (s < self.rise_length)
        k = math.pi / self.rise_length
        return np.where(rising, 0.5 * self.h * k * np.sin(k * s), 0.0)


# --------------------------------------------------------------------------- ramp and bump
@dataclass(frozen=True, init=False, repr=False)
class _Feature(Profile):
    """A feature of height h [m] (nonzero) over the length L [m] (> 0) from x0 [m].

    What a ramp and a bump share: their parameters, checked and named by the ``kind``,
    their end ``x0 + L``, their description and their content at the wheel.
    """

    _hint: ClassVar[str] = ""
    h: float
    length: float
    x0: float

    def __init__(self, height, length, x0=0.0):
        set_fields(self, h=nonzero_value(height, "h", "m", f"{self.kind} height", self._hint),
             length=length_value(length, "L", f"{self.kind} length"),
             x0=real_value(x0, "x0", "m", f"{self.kind} start"))

    @property
    def x_end(self):
        return self.x0 + self.length

    def to_dict(self):
        return {"kind": self.kind, "height": self.h, "length": self.length, "x0": self.x0}

    def temporal_content(self, speed):
        """V / L: the feature's duration at the wheel counts as one period."""
        return speed / self.length, f"the {self.kind} of length {self.length:g} m"


# --------------------------------------------------------------------------- ramp
@dataclass(frozen=True, init=False, repr=False)
class Ramp(_Feature):
    """A straight ramp from x0 over the length L up to the height h, then flat.

    ::

        r(x) = 0                  x < x0
        r(x) = h (x - x0) / L     x0 <= x < x0 + L
        r(x) = h                  x >= x0 + L

    Parameters
    ----------
    height : float
        Height h at the top of the ramp [m]; finite and nonzero, negative downhill.
    length : float
        Ramp length L > 0 [m], measured along x.
    x0 : float, optional
        Foot of the ramp [m] (default 0).

    See Also
    --------
    Ramp.from_slope : the same ramp given by its slope h / L.

    Notes
    -----
    The slope is h / L on the ramp and 0 elsewhere; at the two kinks it takes the value
    just after the kink.  Stored as ``h``, ``length`` and ``x0``.

    Examples
    --------
    >>> ramp = Ramp.from_slope(0.1, length=2.0, x0=1.0)
    >>> ramp.height([0.0, 2.0, 5.0]), ramp.slope(2.0)
    (array([0. , 0.1, 0.2]), 0.1)
    """

    kind: ClassVar[str] = "ramp"
    _hint: ClassVar[str] = "negative for a downhill ramp"

    @classmethod
    def from_slope(cls, slope_value, length, x0=0.0):
        """A ramp of slope ``slope_value`` [-] (nonzero) over ``length`` [m] from ``x0`` [m]."""
        grade = nonzero_value(slope_value, "slope_value", "-", "ramp slope", "negative downhill")
        length = length_value(length, "L", "ramp length")
        return cls(grade * length, length, x0)

    @property
    def slope_value(self):
        """Slope h / L of the ramp [-]."""
        return self.h / self.length


    def _height(self, x):
        s = np.clip((x - self.x0) / self.length, 0.0, 1.0)
        return self.h * s

    def _slope(self, x):
        s = x - self.x0
        return np.where((s >= 0) & (s < self.length), self.slope_value, 0.0)


# --------------------------------------------------------------------------- bump
@dataclass(frozen=True, init=False, repr=False)
class CosineBump(_Feature):
    """A (1 - cos) bump of height h and length L starting at x0; negative h is a pothole.

    ::

        r(x) = h/2 (1 - cos(2 pi (x - x0) / L))    0 <= x - x0 <= L
        r(x) = 0                                   otherwise

    Parameters
    ----------
    height : float
        Bump height h [m]: finite and nonzero; a negative height gives a pothole of
        depth -h.  A zero height (a flat road) is rejected as a likely mistake.
    length : float
        Bump length L > 0 [m].
    x0 : float, optional
        Start of the bump [m] (default 0).

    Notes
    -----
    The peak h is at x0 + L/2; the area under the bump is h L / 2.  Height and slope
    h pi / L sin(2 pi (x - x0) / L) are continuous; the curvature jumps at both ends.
    Stored as ``h``, ``length`` and ``x0``.

    Examples
    --------
    >>> bump = CosineBump(0.05, length=0.5, x0=1.0)
    >>> bump.height([0.0, 1.25, 2.0])
    array([0.  , 0.05, 0.  ])
    >>> CosineBump(-0.03, 0.4).height(0.2)    # a pothole
    -0.03
    """

    kind: ClassVar[str] = "bump"
    _hint: ClassVar[str] = "negative for a pothole"

    def _inside(self, x):
        s = x - self.x0
        return s, (s >= 0) & (s < self.length)

    def _height(self, x):
        s, inside = self._inside(x)
        return np.where(inside, 0.5 * self.h * (1.0 - np.cos(TWO_PI * s / self.length)), 0.0)

    def _slope(self, x):
        s, inside = self._inside(x)
        k = TWO_PI / self.length
        return np.where(inside, 0.5 * self.h * k * np.sin(k * s), 0.0)


# --------------------------------------------------------------------------- sine
@dataclass(frozen=True, repr=False)
class Sine(Profile):
    """A sinusoidal road that starts at x0 and goes on for ever.

    ::

        r(x) = A sin(2 pi (x - x0) / lambda + phi)    x >= x0
        r(x) = 0                                      x < x0

    Parameters
    ----------
    amplitude : float
        Amplitude A > 0 [m] (half the peak-to-peak height; use ``phase`` for the sign).
    wavelength : float
        Wavelength lambda > 0 [m]; at speed V the excitation frequency is V / lambda [Hz].
    phase : float, optional
        Phase phi at x0 [rad] (default 0).  A phase with sin(phi) != 0 makes the road
        jump by A sin(phi) at x0.
    x0 : float, optional
        Where the sine starts [m] (default 0).

    Examples
    --------
    >>> road = Sine(0.01, wavelength=4.0)
    >>> road.height([-1.0, 1.0]), road.slope(0.0)
    (array([0.  , 0.01]), 0.015707963267948967)
    """

    kind: ClassVar[str] = "sine"
    amplitude: float
    wavelength: float
    phase: float = 0.0
    x0: float = 0.0

    def __post_init__(self):
        set_fields(
            self,
            amplitude=positive_value(self.amplitude, "A", "m", "sine amplitude"),
            wavelength=length_value(self.wavelength, "lambda", "sine wavelength"),
            phase=real_value(self.phase, "phi", "rad", "sine phase"),
            x0=real_value(self.x0, "x0", "m", "sine start"),
        )

    @property
    def x_end(self):
        return math.inf

    def to_dict(self):
        return {"kind": self.kind, "amplitude": self.amplitude, "wavelength": self.wavelength,
                "phase": self.phase, "x0": self.x0}

    def temporal_content(self, speed):
        """V / lambda."""
        return speed / self.wavelength, f"the sine of wavelength {self.wavelength:g} m"

    def _height(self, x):
        s = x - self.x0
        arg = TWO_PI * s / self.wavelength + self.phase
        return np.where(s >= 0, self.amplitude * np.sin(arg), 0.0)

    def _slope(self, x):
        s = x - self.x0
        k = TWO_PI / self.wavelength
        return np.where(s >= 0, self.amplitude * k * np.cos(k * s + self.phase), 0.0)


# --------------------------------------------------------------------------- sweep
@dataclass(frozen=True, repr=False)
class Sweep(Profile):
    """A sine sweep whose spatial frequency goes linearly from 1/lambda_start to 1/lambda_end.

    Over 0 <= s = x - x0 < L the spatial frequency is **linear in s** (not in the
    wavelength)::

        n(s)   = n0 + (n1 - n0) s / L,            n0 = 1/lambda_start, n1 = 1/lambda_end
        phi(s) = 2 pi (n0 s + (n1 - n0) s^2 / (2 L))     (the exact integral of 2 pi n)
        r(x)   = A sin(phi(s))

    and the road is flat (0) before x0 and after x0 + L.  At the speed V the front wheel
    therefore sees a linear chirp in time, from V / lambda_start to V / lambda_end [Hz]
    over L / V seconds.

    Parameters
    ----------
    amplitude : float
        Amplitude A > 0 [m].
    wavelength_start, wavelength_end : float
        Wavelengths lambda_start, lambda_end > 0 [m] at the start and at the end; equal
        wavelengths give a plain sine of finite length.
    length : float
        Length L > 0 [m] of the sweep.
    x0 : float, optional
        Start of the sweep [m] (default 0).

    Notes
    -----
    The sweep starts at height 0 but ends at A sin(phi(L)) = A sin(2 pi N), where
    N = L (n0 + n1) / 2 is :attr:`cycles`: unless N is a whole number the road jumps
    back to 0 at x0 + L.  The slope A 2 pi n(s) cos(phi(s)) is analytic.

    Examples
    --------
    >>> sweep = Sweep(0.01, wavelength_start=10.0, wavelength_end=1.0, length=20.0)
    >>> sweep.spatial_frequency([0.0, 10.0, 19.999]).round(4)
    array([0.1 , 0.55, 1.  ])
    >>> sweep.cycles
    11.0
    """

    kind: ClassVar[str] = "sweep"
    amplitude: float
    wavelength_start: float
    wavelength_end: float
    length: float
    x0: float = 0.0

    def __post_init__(self):
        set_fields(
            self,
            amplitude=positive_value(self.amplitude, "A", "m", "sweep amplitude"),
            wavelength_start=length_value(self.wavelength_start, "lambda_start",
                                          "sweep start wavelength"),
            wavelength_end=length_value(self.wavelength_end, "lambda_end",
                                        "sweep end wavelength"),
            length=length_value(self.length, "L", "sweep length"),
            x0=real_value(self.x0, "x0", "m", "sweep start"),
        )

    @property
    def x_end(self):
        return self.x0 + self.length

    @property
    def cycles(self):
        """Number of cycles N = L (n0 + n1) / 2 over the sweep [-]."""
        return self.length * 0.5 * (1.0 / self.wavelength_start + 1.0 / self.wavelength_end)

    def to_dict(self):
        return {"kind": self.kind, "amplitude": self.amplitude,
                "wavelength_start": self.wavelength_start,
                "wavelength_end": self.wavelength_end, "length": self.length, "x0": self.x0}

    def temporal_content(self, speed):
        """V / min(lambda_start, lambda_end): the sweep's shortest wavelength."""
        lam = min(self.wavelength_start, self.wavelength_end)
        return speed / lam, f"the sweep's shortest wavelength {lam:g} m"

    def _rate(self):
        n0 = 1.0 / self.wavelength_start
        return n0, (1.0 / self.wavelength_end - n0) / self.length

    def _phase(self, s):
        n0, rate = self._rate()
        return TWO_PI * s * (n0 + 0.5 * rate * s)

    def phase(self, x):
        """Analytic phase phi [rad] at the distance x [m]: 0 before, phi(L) after the sweep."""
        arr = as_distances(x)
        s = np.clip(arr - self.x0, 0.0, self.length)
        return scalar_or_array(self._phase(s), arr)

    def spatial_frequency(self, x):
        """Instantaneous spatial frequency n = (dphi/dx) / (2 pi) [cycles/m]; 0 off the sweep."""
        arr = as_distances(x)
        s = arr - self.x0
        n0, rate = self._rate()
        inside = (s >= 0) & (s < self.length)
        return scalar_or_array(np.where(inside, n0 + rate * s, 0.0), arr)

    def _height(self, x):
        s = x - self.x0
        inside = (s >= 0) & (s < self.length)
        return np.where(inside, self.amplitude * np.sin(self._phase(s)), 0.0)

    def _slope(self, x):
        s = x - self.x0
        inside = (s >= 0) & (s < self.length)
        n0, rate = self._rate()
        dphi = TWO_PI * (n0 + rate * s)
        return np.where(inside, self.amplitude * dphi * np.cos(self._phase(s)), 0.0)
