"""Side-view geometry of the in-plane motorcycle: where every drawn point is, static or moved.

Pure numpy, no graph: the drawing of ``motorcycle_inplane`` (issue 14) and its mode shapes.
Ground axes: x forward from the rear-tyre contact point, z up, angles in rad, nose-up positive.
From the parameters ``p, epsilon, R_f, R_r, x_G, z_G, x_P, z_P, x_A, z_A, d_B``:

* the frame (CG ``G``, swingarm pivot ``P``, shock top ``A``, the fork's top and the
  steering head) moves rigidly with ``(z_s, theta)`` about ``G``: a frame point ``X`` goes to
  ``G + (0, z_s) + Rot(theta) (X - G)``;
* the front axle slides along the frame-fixed fork axis through its static position
  ``(p, R_f)``, direction (extension, down the axis) ``d = (sin epsilon, -cos epsilon)``
  turned with the frame: ``s`` is the fork extension [m];
* the swingarm turns by ``beta`` relative to the frame about ``P``; it carries the rear axle
  (static ``(0, R_r)``) and the shock's lower eye ``B`` at ``d_B`` from ``P`` towards the
  axle.

:meth:`BikeGeometry.pose` is exact rigid-body kinematics in the minimal coordinates
``(z_s, theta, s, beta)``.  The models' coordinates are ``q = (z_s, theta, z_uf, z_ur)``
(vertical axle displacements); :meth:`BikeGeometry.minimal_coordinates` maps ``q`` to
``(s, beta)`` either exactly (the default: the axles end exactly at heights ``R_f + z_uf``
and ``R_r + z_ur``, closed-form solutions) or by the first-order map
``s = (z_s + (p - x_G) theta - z_uf) / cos(epsilon)``,
``beta = (z_s - x_G theta - z_ur) / x_P``.

The parameters give no steering-head position, so the drawing places the fork's top on the
axis ``fork_length`` above the axle (default :data:`FORK_LENGTH_PER_RADIUS` front radii,
0.74 m on a 17-inch front wheel: a sports fork's axle-to-top-yoke length) and the head
tube's lower end :data:`HEAD_TUBE_SHARE` of that below the top.  These two points only shape
the drawn frame; no number of the model depends on them.
"""

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from motovert._validate import check_positive, check_real
from motovert.errors import InputError, ParameterError

__all__ = ["GEOMETRY_KEYS", "COORDINATES", "POINTS", "FORK_LENGTH_PER_RADIUS",
           "HEAD_TUBE_SHARE", "BikeGeometry", "Pose", "bike_geometry", "coordinate_vector",
           "has_bike_geometry"]

#: Parameter keys the side view needs, with their units and meanings (issue 14's names).
GEOMETRY_KEYS = {
    "p": ("m", "wheelbase"),
    "epsilon": ("rad", "caster angle of the fork axis from the vertical"),
    "R_f": ("m", "front loaded radius"),
    "R_r": ("m", "rear loaded radius"),
    "x_G": ("m", "frame CG, ahead of the rear axle"),
    "z_G": ("m", "frame CG height"),
    "x_P": ("m", "swingarm pivot, ahead of the rear axle"),
    "z_P": ("m", "swingarm pivot height"),
    "x_A": ("m", "shock top mount on the frame, ahead of the rear axle"),
    "z_A": ("m", "shock top mount height"),
    "d_B": ("m", "shock lower mount, distance from the pivot along the swingarm"),
}
#: The models' coordinates with their units: CG bounce, pitch, axle heights.
COORDINATES = {"z_s": "m", "theta": "rad", "z_uf": "m", "z_ur": "m"}
#: Names of the drawn points of a :class:`Pose`.
POINTS = ("G", "rear_axle", "front_axle", "pivot", "shock_top", "shock_bottom", "fork_top",
          "head_bottom")
#: Default drawn fork length (axle to top of the fork tubes) in front loaded radii [-].
FORK_LENGTH_PER_RADIUS = 2.5
#: Drawn head tube: the upper share of the fork length [-].
HEAD_TUBE_SHARE = 0.25
# Keys that must be > 0 for the geometry to exist (the others are any finite coordinate).
_POSITIVE = ("p", "R_f", "R_r", "x_P", "d_B")


def _rot(angle):
    """Rotation of plane vectors (x forward, z up) by ``angle`` [rad], positive nose-up."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s], [s, c]])


def has_bike_geometry(params):
    """True if ``params`` (a mapping) holds every key of :data:`GEOMETRY_KEYS`."""
    return isinstance(params, Mapping) and all(k in params for k in GEOMETRY_KEYS)


@dataclass(frozen=True)
class Pose:
    """The drawn points of the bike in one configuration.

    Attributes
    ----------
    points : dict of str -> numpy.ndarray
        ``(x, z)`` [m] of every name in :data:`POINTS`.
    radii : dict of str -> float
        Loaded radius [m] of the wheel centred on ``"rear_axle"`` and ``"front_axle"``.
    """

    points: dict
    radii: dict

    def __getitem__(self, name):
        return self.points[name]

    def wheel_outline(self, axle, n=49):
        """``(n, 2)`` points [m] of the wheel circle on ``axle`` (closed: first = last)."""
        t = np.linspace(0.0, 2.0 * np.pi, n)
        centre, r = self.points[axle], self.radii[axle]
        return np.column_stack([centre[0] + r * np.cos(t), centre[1] + r * np.sin(t)])

    def largest_displacement(self, other):
        """The largest distance [m] any point moved from ``other`` (the wheels move with
        their axles, so the points cover every drawn line)."""
        return max(float(np.hypot(*(self.points[k] - other.points[k]))) for k in POINTS)


@dataclass(frozen=True)
class BikeGeometry:
    """Validated side-view geometry (see the module docstring for the kinematics).

    Build it with :func:`bike_geometry`.  ``values`` holds the :data:`GEOMETRY_KEYS` as
    floats [m, rad]; ``fork_length`` [m] is the drawn fork (axle to top).
    """

    values: dict
    fork_length: float

    @property
    def arm_length(self):
        """Swingarm length, pivot to rear axle [m]."""
        v = self.values
        return math.hypot(v["x_P"], v["R_r"] - v["z_P"])

    def pose(self, z_s=0.0, theta=0.0, s=0.0, beta=0.0):
        """Exact positions of the drawn points for minimal coordinates [m, rad, m, rad].

        Returns
        -------
        Pose
        """
        v = self.values
        g0 = np.array([v["x_G"], v["z_G"]])
        turn = _rot(theta)
        cg = g0 + np.array([0.0, z_s])

        def frame(x, z):
            return cg + turn @ (np.array([x, z]) - g0)

        axis = np.array([math.sin(v["epsilon"]), -math.cos(v["epsilon"])])  # down the fork
        axle_f0 = np.array([v["p"], v["R_f"]])
        top = axle_f0 - self.fork_length * axis
        head = top + HEAD_TUBE_SHARE * self.fork_length * axis
        pivot = frame(v["x_P"], v["z_P"])
        arm = _rot(theta + beta) @ np.array([-v["x_P"], v["R_r"] - v["z_P"]])
        points = {
            "G": cg,
            "rear_axle": pivot + arm,
            "front_axle": frame(*axle_f0) + s * (turn @ axis),
            "pivot": pivot,
            "shock_top": frame(v["x_A"], v["z_A"]),
            "shock_bottom": pivot + arm * (v["d_B"] / self.arm_length),
            "fork_top": frame(*top),
            "head_bottom": frame(*head),
        }
        return Pose(points, {"rear_axle": v["R_r"], "front_axle": v["R_f"]})

    def static(self):
        """The static ride position (every coordinate zero)."""
        return self.pose()

    def minimal_coordinates(self, q, *, exact=True):
        """``(z_s, theta, s, beta)`` [m, rad, m, rad] of the model coordinates ``q``.

        Parameters
        ----------
        q : mapping or sequence
            ``z_s`` [m], ``theta`` [rad], ``z_uf`` [m], ``z_ur`` [m]: a mapping (missing keys
            are 0, other keys ignored, e.g. a mode shape) or a sequence in that order.
        exact : bool
            True: ``s`` and ``beta`` put the axles exactly at heights ``R_f + z_uf`` and
            ``R_r + z_ur`` (closed forms; the swingarm branch nearest its static angle).
            False: the first-order map of the module docstring.

        Raises
        ------
        InputError
            For a non-finite coordinate, or a displacement the mechanism cannot reach
            (the rear axle farther from the pivot than the arm, a fork at 90 deg).
        """
        z_s, theta, z_uf, z_ur = _coordinates(q)
        v = self.values
        if not exact:
            s = (z_s + (v["p"] - v["x_G"]) * theta - z_uf) / math.cos(v["epsilon"])
            return z_s, theta, s, (z_s - v["x_G"] * theta - z_ur) / v["x_P"]
        frame = self.pose(z_s, theta)
        # front: axle height = frame point height + s (Rot(theta) d)_z, (Rot d)_z = -cos(theta+eps)
        down = math.cos(theta + v["epsilon"])
        if down <= 1e-9:
            raise InputError(f"pitch theta = {theta:g} rad turns the fork axis (caster "
                             f"{v['epsilon']:g} rad) to or past horizontal: the front axle "
                             "height cannot be reached; valid theta + epsilon < pi/2 [rad]")
        s = float(frame.points["front_axle"][1] - v["R_f"] - z_uf) / down
        # rear: arm height L sin(phi + alpha) = wanted rise from the pivot, phi = theta + beta
        rise = v["R_r"] + z_ur - frame.points["pivot"][1]
        length = self.arm_length
        if abs(rise) > length:
            raise InputError(f"rear axle height z_ur = {z_ur:g} m puts the axle {abs(rise):.4g} "
                             f"m from the pivot's height, beyond the swingarm's reach "
                             f"({length:.4g} m): valid |R_r + z_ur - pivot height| <= {length:.4g}")
        alpha = math.atan2(v["R_r"] - v["z_P"], -v["x_P"])
        roots = (math.asin(rise / length), math.pi - math.asin(rise / length))
        betas = [math.remainder(r - alpha - theta, 2.0 * math.pi) for r in roots]
        return z_s, theta, s, min(betas, key=abs)

    def displaced(self, q, *, exact=True):
        """The pose for model coordinates ``q`` (see :meth:`minimal_coordinates`)."""
        return self.pose(*self.minimal_coordinates(q, exact=exact))

    def amplitude_for(self, q, displacement, *, exact=True):
        """The factor ``a`` [-] for which the pose of ``a q`` moves its farthest point by
        ``displacement`` [m] (exactly, to 1e-9 relative, under the exact kinematics).

        Raises
        ------
        InputError
            If ``q`` moves no point (all zero) or ``displacement`` is not > 0.
        """
        displacement = check_positive(displacement, "displacement", "m",
                                      label="largest drawn", error=InputError)
        q = coordinate_vector(q)
        norm = float(np.abs(q).max())
        if norm == 0.0:
            raise InputError("the coordinates q are all zero: nothing to scale")
        rest = self.static()
        # first guess from a tiny amplitude (first order), then rescale: the reach grows
        # almost linearly with the amplitude, so each pass gains a factor ~ a / (arm length)
        tiny = 1e-6 * displacement / norm
        a = tiny * displacement / rest.largest_displacement(self.displaced(tiny * q, exact=exact))
        for _ in range(50):
            reach = rest.largest_displacement(self.displaced(a * q, exact=exact))
            if abs(reach - displacement) <= 1e-9 * displacement:
                break
            a *= displacement / reach
        return float(a)


def coordinate_vector(q):
    """``q`` as a numpy array ``(z_s, theta, z_uf, z_ur)`` [m, rad, m, m].

    ``q`` is a mapping (missing keys 0, others ignored) or a sequence of 4 numbers.

    Raises
    ------
    InputError
        For another type, another length, or a non-finite entry.
    """
    return np.array(_coordinates(q))


def _coordinates(q):
    """``(z_s, theta, z_uf, z_ur)`` as floats from a mapping or a 4-sequence."""
    if isinstance(q, Mapping):
        values = [q.get(k, 0.0) for k in COORDINATES]
    elif isinstance(q, (Sequence, np.ndarray)) and not isinstance(q, str):
        values = list(np.ravel(np.asarray(q, dtype=object)))
        if len(values) != len(COORDINATES):
            raise InputError(f"coordinates q must have {len(COORDINATES)} entries "
                             f"({', '.join(COORDINATES)}), got {len(values)}")
    else:
        raise InputError(f"coordinates q must be a mapping or a sequence of "
                         f"({', '.join(COORDINATES)}), got {type(q).__name__}")
    return tuple(check_real(x, k, unit, label="coordinate", error=InputError)
                 for x, (k, unit) in zip(values, COORDINATES.items(), strict=True))


def bike_geometry(params, *, fork_length=None):
    """The side-view geometry of an in-plane motorcycle parameter set.

    Parameters
    ----------
    params : mapping
        At least the :data:`GEOMETRY_KEYS` (SI: m, rad); other keys are ignored, so a
        ``motorcycle_inplane`` :class:`~motovert.models.ParameterSet` fits as it is.
    fork_length : float, optional
        Drawn fork, axle to top [m] (default ``FORK_LENGTH_PER_RADIUS * R_f``).

    Returns
    -------
    BikeGeometry

    Raises
    ------
    ParameterError
        Naming a missing key, or a value that is not finite or out of its range: ``p``,
        ``R_f``, ``R_r``, ``x_P``, ``d_B`` > 0 [m]; ``epsilon`` in [0, pi/2) [rad].
    """
    if not isinstance(params, Mapping):
        raise ParameterError(f"the bike geometry needs a mapping of parameters, got "
                             f"{type(params).__name__}")
    missing = [k for k in GEOMETRY_KEYS if k not in params]
    if missing:
        raise ParameterError("the side view needs the geometry parameter(s) "
                             f"{', '.join(missing)} [m, rad]; it has {', '.join(params)}")
    values = {}
    for key, (unit, meaning) in GEOMETRY_KEYS.items():
        check = check_positive if key in _POSITIVE else check_real
        values[key] = check(params[key], key, unit, label=meaning)
    eps = values["epsilon"]
    if not 0.0 <= eps < math.pi / 2:
        raise ParameterError(f"caster angle of the fork axis from the vertical epsilon must be "
                             f"in [0, pi/2) [rad], got {eps}")
    if fork_length is None:
        fork_length = FORK_LENGTH_PER_RADIUS * values["R_f"]
    fork_length = check_positive(fork_length, "fork_length", "m", label="drawn fork length")
    return BikeGeometry(values, fork_length)
