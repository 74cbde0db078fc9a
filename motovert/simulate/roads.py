"""Road inputs of a time simulation: the ISO 8608 random profile and what each wheel sees.

:class:`RandomRoad` is an ISO 8608 random road as a :class:`~motovert.excitation.profile.Profile`
(:mod:`motovert.excitation.random_road`, re-exported here with :func:`road_from_spec`):
the harmonic superposition of :func:`motovert.excitation.synthesis.harmonic_profile`, with its exact
slope, so a simulation can evaluate it (and the road velocity V dr/dx) at any time.

:class:`RoadSignals` turns a profile into the road inputs of a model: the front wheel
is at x = 0 at t = 0 and moves forward at the speed V; a second road input (the rear
wheel) trails by the wheelbase p, so it meets every point of the road p / V later.
It also finds the road's jumps (a sharp step, a sine that starts with a nonzero
phase, a sweep that ends off zero), which the nonlinear integrator steps across
exactly.

Symbols: x distance [m], r road height [m], V speed [m/s], p wheelbase [m], t time [s],
Gd(n0) ISO 8608 roughness [m^3], n spatial frequency [cycles/m].
"""

import math
from bisect import bisect_right

import numpy as np

from motovert._validate import check_positive, check_speed
from motovert.errors import InputError
from motovert.excitation.random_road import RandomRoad
from motovert.excitation.spec import ROAD_KINDS, road_from_spec
from motovert.profiles import (
    Profile,
)

__all__ = ["RandomRoad", "RoadSignals", "HermiteTable", "road_from_spec", "road_frequency",
           "ROAD_KINDS"]


def road_frequency(profile, speed):
    """The highest significant temporal frequency of a road at the speed V.

    What each road kind carries, as the frequency f [Hz] of its fastest content at the
    wheel (a feature of duration tau counts as one period, f = 1 / tau):

    * :class:`~motovert.excitation.shapes.Sine`: V / lambda;
      :class:`~motovert.excitation.shapes.Sweep`: V / min(lambda_start, lambda_end);
    * :class:`~motovert.excitation.shapes.CosineBump` of length L: V / L (its cosine);
      :class:`~motovert.excitation.shapes.Step` with a rise L_r > 0: V / (2 L_r) (its half
      cosine), a sharp step: 0 (its jump is applied exactly);
      :class:`~motovert.excitation.shapes.Ramp` of length L: V / L (the ramp's duration);
    * :class:`RandomRoad`: n_max V, its fastest wave;
    * :class:`~motovert.excitation.samples.Samples`: V / (2 dx) with dx the median spacing of
      the points (the Nyquist frequency of the data); 0 for a flat profile.

    Each profile class gives its own
    (:meth:`~motovert.excitation.profile.Profile.temporal_content`);
    a profile of another kind may define just ``max_temporal_frequency(speed)`` [Hz].

    Parameters
    ----------
    profile : Profile
        The road.
    speed : float
        Forward speed V > 0 [m/s].

    Returns
    -------
    (float, str)
        The frequency f [Hz] (0: nothing to resolve; None: unknown) and a description
        of the feature that sets it.
    """
    V = float(speed)
    own = getattr(profile, "max_temporal_frequency", None)
    if isinstance(profile, Profile) and (type(profile).max_temporal_frequency
                                         is Profile.max_temporal_frequency):
        return profile.temporal_content(V)
    if callable(own):  # a road of its own kind that gives just the frequency
        return float(own(V)), f"the {type(profile).__name__} road"
    return None, f"a {type(profile).__name__} road of unknown content"


def _left(x):
    """The distance just before x (profiles are right-continuous)."""
    return np.nextafter(x, -np.inf)


class RoadSignals:
    """The road inputs of a model riding over a profile at constant speed.

    Parameters
    ----------
    profile : Profile
        The road, its x = 0 under the front wheel at t = 0.
    speed : float
        Forward speed V > 0 [m/s], constant.
    names : list of str
        The model's road inputs: one (a single wheel, at x = V t) or two (front at
        x = V t, rear at x = V t - p).
    wheelbase : float or None
        Wheelbase p [m]; needed for two road inputs.

    Attributes
    ----------
    offsets : numpy.ndarray
        Distance of each road input behind the front wheel [m]: [0] or [0, p].
    """

    def __init__(self, profile, speed, names, wheelbase=None):
        if not isinstance(profile, Profile):
            raise InputError(f"road must be a road profile (motovert.profiles or RandomRoad), "
                             f"got {profile!r}")
        self.profile = profile
        self.speed = check_speed(speed)
        self.names = list(names)
        if len(self.names) == 1:
            self.offsets = np.array([0.0])
        elif len(self.names) == 2:
            if wheelbase is None:
                raise InputError("a model with two road inputs needs its wheelbase")
            p = check_positive(wheelbase, "p", "m", label="wheelbase", error=InputError)
            self.offsets = np.array([0.0, p])
        else:
            raise InputError(f"a road profile drives a model with one or two road inputs "
                             f"(front, rear); this one has {len(self.names)}: "
                             f"{', '.join(self.names) or 'none'}")
        both = getattr(profile, "height_and_slope", None)
        V = self.speed
        if both is None:
            self._both = lambda x: (profile._height(x), V * profile._slope(x))
        else:
            def _both(x):
                h, slope = both(x)
                return h, V * slope

            self._both = _both

    def positions(self, t):
        """Distance along the road of each wheel at the times t: shape (n_road, len(t)) [m]."""
        return self.speed * np.asarray(t, dtype=float)[None, :] - self.offsets[:, None]

    def sample(self, t):
        """Road heights [m] and road velocities V dr/dx [m/s] at the times t [s].

        Returns two arrays of shape (n_road, len(t)).
        """
        return self._both(self.positions(np.atleast_1d(t)))

    def at(self, t):
        """Heights [m] and velocities [m/s] of every road input at one time t [s]."""
        return self._both(self.speed * t - self.offsets)

    def before(self, t):
        """Road heights [m] just before the time t [s] (the left limits)."""
        return self.profile._height(_left(self.speed * t - self.offsets))

    def jumps(self, t_end):
        """The road's discontinuities met in 0 <= t <= t_end.

        Returns a sorted list of ``(t, index, dr)``: the time [s], the road input's index
        and the jump r(t+) - r(t-) [m].
        """
        candidates = set()
        for attr in ("x0",):
            value = getattr(self.profile, attr, None)
            if value is not None and math.isfinite(value):
                candidates.add(float(value))
        if math.isfinite(self.profile.x_end):
            candidates.add(float(self.profile.x_end))
        out = []
        for x in sorted(candidates):
            dr = float(self.profile._height(np.array(x)) - self.profile._height(_left(
                np.array(x))))
            if dr == 0.0:
                continue
            for i, offset in enumerate(self.offsets):
                t = (x + offset) / self.speed
                if 0.0 <= t <= t_end:
                    out.append((t, i, dr))
        return sorted(out)


class HermiteTable:
    """Road inputs between known samples by cubic Hermite interpolation, for fast look-ups.

    Given the heights r_k [m] and exact velocities r'_k [m/s] of every road input at the
    increasing times t_k [s], :meth:`at` returns the cubic Hermite interpolant and its
    derivative at any t in [t_0, t_end] (clamped outside).  The pair is consistent (the
    velocity is the derivative of the height), exact at the nodes, and in between its
    error on a harmonic component of angular frequency omega is below
    ``(omega h)^4 / 384`` of its amplitude for the node spacing h.  Pure Python floats:
    about a microsecond per input and call, against tens for a numpy profile evaluation.
    """

    def __init__(self, t, r, rd):
        t = np.asarray(t, dtype=float)
        r = np.atleast_2d(np.asarray(r, dtype=float))
        rd = np.atleast_2d(np.asarray(rd, dtype=float))
        h = np.diff(t)
        if t.ndim != 1 or t.size < 2 or np.any(h <= 0):
            raise InputError("a road table needs at least 2 strictly increasing times [s]")
        y0, y1, m0, m1 = r[:, :-1], r[:, 1:], rd[:, :-1] * h, rd[:, 1:] * h
        coef = np.stack([y0, m0, 3 * (y1 - y0) - 2 * m0 - m1, 2 * (y0 - y1) + m0 + m1], axis=-1)
        self._t = t.tolist()
        self._inv = (1.0 / h).tolist()
        self._coef = np.moveaxis(coef, 0, 1).tolist()   # [interval][input] -> (c0, c1, c2, c3)
        self._last = len(self._inv) - 1

    def at(self, t):
        """Heights [m] and velocities [m/s] of every road input at the time t [s] (lists)."""
        i = bisect_right(self._t, t) - 1
        if i < 0:
            i = 0
        elif i > self._last:
            i = self._last
        inv = self._inv[i]
        s = (t - self._t[i]) * inv
        if s < 0.0:
            s = 0.0
        elif s > 1.0:
            s = 1.0
        r, rd = [], []
        for c0, c1, c2, c3 in self._coef[i]:
            r.append(((c3 * s + c2) * s + c1) * s + c0)
            rd.append(((3.0 * c3 * s + 2.0 * c2) * s + c1) * inv)
        return r, rd
