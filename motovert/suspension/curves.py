"""Force curves of real suspension hardware: damper force-velocity, progressive springs.

A :class:`Curve` is a table of knots ``(x_i, F_i)`` interpolated piecewise-linearly
and extrapolated linearly beyond its ends (with the slopes of the first and last
segments).  It is what a damper dyno or a spring tester prints: for a damper ``x`` is
the extension rate [m/s] (rebound positive) and ``F`` the resisting force [N], of the
same sign; for a spring ``x`` is the compression from the static ride position [m]
and ``F`` the change of spring force from the static preload [N], pushing apart.

Every curve is checked when it is made: at least two knots, finite numbers, ``x``
strictly increasing, ``F`` never decreasing (monotonic: a damper that pushed with the
motion, or a spring that got softer than flat, would feed energy in), and the curve
passes through (0, 0) (the static position carries no dynamic force; the static
preload is the model's own).  Anything else is a :class:`~motovert.errors.ParameterError`
naming the table key and the reason.
"""

import bisect
import math
from dataclasses import dataclass, field

import numpy as np

from motovert.errors import ParameterError

__all__ = ["Curve", "CURVE_COLUMNS"]

#: The two columns of each kind of curve: (abscissa, ordinate) keys and units.
CURVE_COLUMNS = {
    "damper": (("velocity", "m/s"), ("force", "N")),
    "spring": (("deflection", "m"), ("force", "N")),
}

# A curve "passes through (0, 0)" when its value at 0 is below this share of its force
# range: a table typed with round numbers hits 0 exactly, a computed one to round-off.
_ZERO_TOLERANCE = 1e-9


@dataclass(frozen=True, eq=False)
class Curve:
    """A monotonic piecewise-linear curve through (0, 0), extrapolated linearly.

    Parameters
    ----------
    kind : {"damper", "spring"}
        What the curve describes (its units follow, see :data:`CURVE_COLUMNS`).
    x : sequence of float
        Knots of the abscissa, strictly increasing, 0 inside [x_0, x_n]
        ([m/s] for a damper, [m] for a spring).
    force : sequence of float
        Force at each knot [N], non-decreasing, 0 at x = 0.
    where : str, optional
        The table it came from (``"curves.damper_front"``), for messages and plots.

    Raises
    ------
    ParameterError
        For a curve that breaks a rule, naming ``where`` and the reason.

    Examples
    --------
    >>> c = Curve("damper", [-1.0, 0.0, 1.0], [-1000.0, 0.0, 3000.0])
    >>> c(0.5), c(2.0), c.tangent()
    (1500.0, 6000.0, 2000.0)
    """

    kind: str
    x: tuple
    force: tuple
    where: str = "curve"
    _slopes: tuple = field(init=False, repr=False)

    def __post_init__(self):
        if self.kind not in CURVE_COLUMNS:
            raise ParameterError(f"{self.where}: curve kind must be one of "
                                 f"{', '.join(CURVE_COLUMNS)}, got {self.kind!r:.40}")
        (xname, xunit), (fname, funit) = CURVE_COLUMNS[self.kind]
        x = _column(self.x, f"{self.where}.{xname}", xunit)
        f = _column(self.force, f"{self.where}.{fname}", funit)
        if x.size != f.size:
            raise ParameterError(f"{self.where}: {xname} and {fname} must have the same length, "
                                 f"got {x.size} and {f.size} values")
        if x.size < 2:
            raise ParameterError(f"{self.where}: a curve needs at least 2 points "
                                 f"({xname} [{xunit}], {fname} [{funit}]), got {x.size}")
        bad = np.flatnonzero(np.diff(x) <= 0)
        if bad.size:
            i = int(bad[0])
            raise ParameterError(f"{self.where}.{xname} must be strictly increasing [{xunit}]: "
                                 f"point {i + 2} is {x[i + 1]:g} after {x[i]:g}")
        bad = np.flatnonzero(np.diff(f) < 0)
        if bad.size:
            i = int(bad[0])
            raise ParameterError(f"{self.where}.{fname} must be monotonic (non-decreasing with "
                                 f"{xname}) [{funit}]: it falls from {f[i]:g} to {f[i + 1]:g} "
                                 f"between {xname} {x[i]:g} and {x[i + 1]:g} {xunit}")
        if not x[0] <= 0.0 <= x[-1]:
            raise ParameterError(f"{self.where}: the curve must pass through (0, 0), but its "
                                 f"{xname} range [{x[0]:g}, {x[-1]:g}] {xunit} excludes 0")
        at_zero = float(np.interp(0.0, x, f))
        scale = max(abs(float(f[0])), abs(float(f[-1])))
        if abs(at_zero) > _ZERO_TOLERANCE * scale:
            raise ParameterError(f"{self.where}: the curve must pass through (0, 0) (no force "
                                 f"at the static position), but {fname}({xname} = 0) = "
                                 f"{at_zero:g} {funit}")
        with np.errstate(over="ignore"):  # refused just below, naming the segment
            slopes = np.diff(f) / np.diff(x)
        bad = np.flatnonzero(~np.isfinite(slopes))
        if bad.size:
            i = int(bad[0])
            raise ParameterError(f"{self.where}: the slope of segment {i + 1} ({xname} {x[i]:g} "
                                 f"to {x[i + 1]:g} {xunit}, {fname} {f[i]:g} to {f[i + 1]:g} "
                                 f"{funit}) must be finite [{funit} per {xunit}]: it overflows "
                                 "double precision (1.8e308)")
        object.__setattr__(self, "x", tuple(float(v) for v in x))
        object.__setattr__(self, "force", tuple(float(v) for v in f))
        object.__setattr__(self, "_slopes", tuple(slopes.tolist()))

    # -- evaluation ---------------------------------------------------------------------------
    def __call__(self, value):
        """The force [N] at one abscissa value (a float: the integrator's hot path)."""
        x, f, s = self.x, self.force, self._slopes
        i = bisect.bisect_right(x, value) - 1
        i = 0 if i < 0 else (len(s) - 1 if i >= len(s) else i)
        return f[i] + s[i] * (value - x[i])

    def evaluate(self, values):
        """The force [N] at an array of abscissa values (vectorised :meth:`__call__`)."""
        v = np.asarray(values, dtype=float)
        x, f, s = np.array(self.x), np.array(self.force), np.array(self._slopes)
        i = np.clip(np.searchsorted(x, v, side="right") - 1, 0, s.size - 1)
        return f[i] + s[i] * (v - x[i])

    @property
    def slopes(self):
        """Slope of each segment [N s/m or N/m], ``len(x) - 1`` values."""
        return self._slopes

    def tangent(self):
        """The tangent at the static position, ``lim (F(h) - F(-h)) / 2h`` for h -> 0.

        Where 0 is a knot with different slopes either side (an asymmetric damper:
        rebound steeper than compression) this is the mean of the two one-sided
        slopes, the slope of the curve's odd part; elsewhere it is the slope itself.
        """
        x, s = self.x, self._slopes
        last = len(s) - 1
        left = min(max(bisect.bisect_left(x, 0.0) - 1, 0), last)    # segment ending at 0
        right = min(max(bisect.bisect_right(x, 0.0) - 1, 0), last)  # segment starting at 0
        return 0.5 * s[left] + 0.5 * s[right]  # halves first: two slopes near 1.8e308 add to inf

    def to_dict(self):
        """``{abscissa key: [...], "force": [...]}``, the TOML table's keys."""
        (xname, _), (fname, _) = CURVE_COLUMNS[self.kind]
        return {xname: list(self.x), fname: list(self.force)}


def _column(values, name, unit):
    """A 1-D float array of finite numbers, or a ParameterError naming ``name``."""
    if isinstance(values, (str, bytes)) or not hasattr(values, "__len__"):
        raise ParameterError(f"{name} must be a list of numbers [{unit}], got {values!r:.60}")
    out = []
    for i, v in enumerate(values):
        if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)):
            raise ParameterError(f"{name} must be a list of numbers [{unit}]: value {i + 1} is "
                                 f"{v!r:.40}")
        try:
            v = float(v)
        except OverflowError:  # a TOML integer of 400 digits (not printed: str() may refuse)
            raise ParameterError(f"{name} must be finite [{unit}]: value {i + 1} is an integer "
                                 "beyond the float range (1.8e308)") from None
        if not math.isfinite(v):
            raise ParameterError(f"{name} must be finite [{unit}]: value {i + 1} is {v}")
        out.append(v)
    return np.array(out, dtype=float)

