"""Elements of a planar linear graph: every node is a frame with (x, z, theta).

A planar graph (:class:`~motovert.graph.planar_graph.PlanarGraph`) lives in the vertical
plane, ground axes x forward and z up, angles positive nose-up (a point ahead of a frame's
origin rises when the frame turns by a positive angle).  Each edge's across variable is the
pose of its head frame relative to its tail frame, ``(X_head - X_tail, Z_head - Z_tail,
theta_head - theta_tail)`` in ground axes, so the circuit equations add across variables
exactly, translations and rotations alike.  Its through variable is the force and torque it
exerts on its head (the tail receives the opposite).

The tree is the kinematic tree (always branches):

=========================  ==========================================================
:class:`PlanarArm`         a body-fixed vector ``r0`` [m] (given in the reference pose):
                           ``x = R(theta_tail) r0``, the head turns with the tail
:class:`FloatingJoint`     relative ``x``, ``z``, ``theta`` in the tail's axes, each a
                           coordinate or held (a prescribed coordinate, e.g. the frame's
                           forward position at constant speed in a frame moving with it)
:class:`RevoluteJoint`     a pin: the head turns by the coordinate relative to the tail
:class:`PrismaticJoint`    a slider along the tail-fixed unit ``axis``: ``x = R s axis``
:class:`PlanarMotionDriver` prescribed ``x``, ``z`` or ``theta`` (an input signal, e.g. the
                           road height)
=========================  ==========================================================

The chords carry forces.  Each has one (or, for a body, three) work-conjugate scalar
*measures* of its across variable, with the terminal equation
``g = F0 - k (m - m_ref) - c m' - m_inertia m''`` on each:

=============================  ===============================================================
:class:`PlanarMass`            X, Z of its node (tail the ground): ``g = -m X''``, ``-m Z''``
:class:`PlanarBody`            X, Z, theta of its node (its centre of mass): also ``-I theta''``
:class:`LineSpring` etc.       the exact length between tail and head: the force acts along the
                               joining line, so the line of action turns; a preload ``F0``
                               through the turning line gives the geometric stiffness
:class:`RotationalSpringDamper` ``theta_head - theta_tail``
:class:`PlanarTire`            ``Z_head - Z_tail``: a vertical point contact under a wheel
                               centre (no horizontal force); unilateral in the nonlinear path
:class:`PlanarForceDriver`     ``x``, ``z`` or ``theta`` of head relative to tail
:class:`LineForce`             the length: an actuator along the line, pushing the ends apart
=============================  ===============================================================

Parameters are numbers, sympy expressions, or text read by the whitelist parser of
:mod:`motovert.graph.expressions` (never run as Python).
"""

from dataclasses import dataclass

import sympy as sp

from motovert.errors import GraphError
from motovert.graph.elements import (
    NAME_RULE,
    Element,
    ForceDriver,
    Mass,
    MotionDriver,
    SpringDamper,
    Tire,
    _check_spring_damper,
    _param,
    _signed,
    is_name,
)

__all__ = [
    "PlanarMass", "PlanarBody", "PlanarArm", "FloatingJoint", "RevoluteJoint",
    "PrismaticJoint", "PlanarMotionDriver", "LineSpring", "LineDamper", "LineSpringDamper",
    "RotationalSpringDamper", "PlanarTire", "PlanarForceDriver", "LineForce",
    "PLANAR_ELEMENT_TYPES", "DIRECTIONS",
]

#: The components a driver or a floating joint acts in.
DIRECTIONS = ("x", "z", "theta")


def _name_or_none(value, what, element):
    if value is not None and not is_name(value):
        raise GraphError(f"{element}: {what} must be a name or omitted, got {value!r:.60} "
                         f"{NAME_RULE}")
    return value


def _vector(value, what, element, unit="m"):
    if not isinstance(value, (tuple, list)) or len(value) != 2:
        raise GraphError(f"{element}: {what} must be a pair (x, z) [{unit}], got {value!r:.60}")
    return tuple(_signed(c, f"{what}[{i}]", unit, element) for i, c in enumerate(value))


def _direction(value, element):
    if value not in DIRECTIONS:
        raise GraphError(f"{element}: direction must be one of {', '.join(DIRECTIONS)}, got "
                         f"{value!r:.40}")
    return value


class _Planar:
    """Mixin: the element belongs to a planar graph; its kind word is ``KIND``."""

    planar = True
    KIND = ""

    @property
    def kind(self):
        return self.KIND


class _Joint(_Planar):
    """Mixin: a joint, a tree branch placed before the others (its motions are coordinates)."""

    tree_priority = 1
    placement = "tree"

    def _check_coordinate(self, default, what):
        """Name the one coordinate ``default`` if unnamed; check it and ``measure``."""
        if self.coordinate is None:
            object.__setattr__(self, "coordinate", default)
        _name_or_none(self.coordinate, "coordinate", what)
        _name_or_none(self.measure, "measure", what)


@dataclass(frozen=True)
class PlanarMass(_Planar, Mass):
    """A point mass ``m`` [kg] at node ``head`` (tail the ground): inertia in x and z."""

    KIND = "mass"
    tree_priority = None
    placement = "cotree"

    def __post_init__(self):
        super().__post_init__()
        if self.coordinate is not None:
            raise GraphError(f"planar mass {self.name!r}: its coordinates come from the joints, "
                             "give no coordinate")


@dataclass(frozen=True)
class PlanarBody(PlanarMass):
    """A rigid body: mass ``m`` [kg] at its centre of mass ``head``, pitch inertia ``I``
    [kg m^2] about it.  The body's other points are nodes reached by :class:`PlanarArm`."""

    KIND = "body"
    I: object = None  # noqa: E741 - the physics symbol

    def __post_init__(self):
        super().__post_init__()
        object.__setattr__(self, "I", _param(self.I, "I", "kg m^2",
                                             f"pitch inertia of {self.name!r}", strict=True))

    def parameters(self):
        return {"m": self.m, "I": self.I}


@dataclass(frozen=True)
class PlanarArm(_Planar, Element):
    """A body-fixed vector ``r0 = (x0, z0)`` [m] from node ``tail`` to node ``head`` of one
    body, given in the reference pose (ground axes); it turns with the body."""

    KIND = "rigid_arm"
    r0: tuple = (0.0, 0.0)
    tree_priority = 2
    placement = "tree"

    def __post_init__(self):
        super().__post_init__()
        object.__setattr__(self, "r0", _vector(self.r0, "r0", f"rigid arm {self.name!r}"))

    def parameters(self):
        return {"x0": self.r0[0], "z0": self.r0[1]}


@dataclass(frozen=True)
class FloatingJoint(_Joint, Element):
    """The head frame relative to the tail frame: reference offset ``r0`` [m] (tail axes) and
    the motions ``x``, ``z`` [m] (tail axes) and ``theta`` [rad], each a coordinate name or
    ``None`` (held at the reference: a prescribed coordinate)."""

    KIND = "floating_joint"
    r0: tuple = (0.0, 0.0)
    x: str = None
    z: str = None
    theta: str = None

    def __post_init__(self):
        super().__post_init__()
        what = f"floating joint {self.name!r}"
        object.__setattr__(self, "r0", _vector(self.r0, "r0", what))
        for d in DIRECTIONS:
            _name_or_none(getattr(self, d), f"coordinate {d}", what)

    def parameters(self):
        return {"x0": self.r0[0], "z0": self.r0[1]}

    def coordinates(self):
        """``{direction: coordinate name}`` of the free motions."""
        return {d: getattr(self, d) for d in DIRECTIONS if getattr(self, d)}


@dataclass(frozen=True)
class RevoluteJoint(_Joint, Element):
    """A pin: the head frame sits on the tail frame's origin and turns by the coordinate.

    ``coordinate`` names it; by default it is the relative rotation [rad].  With ``measure``
    (a node of the head's body) the coordinate is instead that node's vertical displacement
    [m] from the reference (e.g. a swingarm's axle height), and the rotation follows from it
    exactly (the point's lever must not be vertical).
    """

    KIND = "revolute_joint"
    coordinate: str = None
    measure: str = None

    def __post_init__(self):
        super().__post_init__()
        self._check_coordinate(f"beta_{self.name}", f"revolute joint {self.name!r}")


@dataclass(frozen=True)
class PrismaticJoint(_Joint, Element):
    """A slider: the head moves along the tail-fixed ``axis`` (a direction (x, z) in the
    reference pose; normalised) by the coordinate; it does not turn relative to the tail.

    By default the coordinate is the slide [m] along ``axis``.  With ``measure`` (a node of the
    head's body) it is that node's vertical displacement [m] instead (e.g. a fork's axle
    height); the slide follows exactly (the axis must not be horizontal).
    """

    KIND = "prismatic_joint"
    axis: tuple = (0.0, 1.0)
    coordinate: str = None
    measure: str = None

    def __post_init__(self):
        super().__post_init__()
        what = f"prismatic joint {self.name!r}"
        axis = _vector(self.axis, "axis", what, unit="-")
        norm = sp.trigsimp(sp.sqrt(axis[0] ** 2 + axis[1] ** 2))
        if norm.is_number and float(norm) == 0:
            raise GraphError(f"{what}: the axis must be a non-zero direction, got {self.axis!r}")
        object.__setattr__(self, "axis", (axis[0] / norm, axis[1] / norm))
        self._check_coordinate(f"s_{self.name}", what)

    def parameters(self):
        return {"axis_x": self.axis[0], "axis_z": self.axis[1]}


@dataclass(frozen=True)
class PlanarMotionDriver(_Planar, MotionDriver):
    """A prescribed motion ``input`` [m or rad] of the head relative to the tail in one
    ``direction`` (``"x"``, ``"z"`` or ``"theta"``, ground axes) from the reference offset
    ``r0`` [m]; the other two are held.  The road under a tyre is ``direction="z"``."""

    KIND = "motion_driver"
    direction: str = "z"
    r0: tuple = (0.0, 0.0)

    def __post_init__(self):
        super().__post_init__()
        what = f"motion driver {self.name!r}"
        _direction(self.direction, what)
        object.__setattr__(self, "r0", _vector(self.r0, "r0", what))

    def parameters(self):
        return {"x0": self.r0[0], "z0": self.r0[1]}


@dataclass(frozen=True)
class LineSpringDamper(_Planar, SpringDamper):
    """A spring ``k`` [N/m] and damper ``c`` [N s/m] along the line joining tail and head, of
    exact length ``L``: it pushes the ends apart with ``preload - k (L - L_ref) - c L'`` [N]
    (``L_ref`` the reference length, which must not be zero)."""

    KIND = "spring_damper"


@dataclass(frozen=True)
class LineSpring(LineSpringDamper):
    """A spring ``k`` [N/m] along the line joining tail and head (see :class:`LineSpringDamper`)."""

    KIND = "spring"

    def __post_init__(self):
        super().__post_init__()
        if self.c != 0:
            raise GraphError(f"spring {self.name!r} has no damping; use a spring_damper")


@dataclass(frozen=True)
class LineDamper(LineSpringDamper):
    """A damper ``c`` [N s/m] along the line joining tail and head."""

    KIND = "damper"
    k: object = 0

    def __post_init__(self):
        super().__post_init__()
        if self.k != 0 or self.preload != 0:
            raise GraphError(f"damper {self.name!r} has no stiffness or preload; use a "
                             "spring_damper")


@dataclass(frozen=True)
class RotationalSpringDamper(_Planar, Element):
    """A torsion spring ``k`` [N m/rad] and damper ``c`` [N m s/rad] between two frames: the
    torque on the head is ``preload - k (theta_head - theta_tail) - c (...)'`` [N m]."""

    KIND = "rotational_spring_damper"
    k: object = 0
    c: object = 0
    preload: object = 0

    def __post_init__(self):
        super().__post_init__()
        _check_spring_damper(self, f"rotational spring-damper {self.name!r}", "N m/rad",
                             "N m s/rad", "N m")

    def parameters(self):
        return {"k_theta": self.k, "c_theta": self.c, "preload_theta": self.preload}


@dataclass(frozen=True)
class PlanarTire(_Planar, Tire):
    """A vertical point-contact tyre from the road node (tail) to the wheel centre (head):
    ``preload - k dZ - c dZ'`` [N] upward on the wheel, ``dZ`` the change of the height
    difference; no horizontal force.  Unilateral (lift-off) in the nonlinear simulation."""

    KIND = "tire"


@dataclass(frozen=True)
class PlanarForceDriver(_Planar, ForceDriver):
    """A prescribed force [N] (torque [N m] for ``theta``) on the head in ``direction``
    (ground axes), the opposite on the tail: a constant ``value`` plus the input ``input``."""

    KIND = "force_driver"
    direction: str = "z"

    def __post_init__(self):
        super().__post_init__()
        _direction(self.direction, f"force driver {self.name!r}")


@dataclass(frozen=True)
class LineForce(_Planar, ForceDriver):
    """An actuator along the line joining tail and head: ``value + input`` [N], positive
    pushing the ends apart (the line turns with the mechanism)."""

    KIND = "line_force"


#: Planar element classes by their ``kind`` word, for graph files with ``planar = true``.
PLANAR_ELEMENT_TYPES = {cls.KIND: cls for cls in (
    PlanarMass, PlanarBody, PlanarArm, FloatingJoint, RevoluteJoint, PrismaticJoint,
    PlanarMotionDriver, LineSpring, LineDamper, LineSpringDamper, RotationalSpringDamper,
    PlanarTire, PlanarForceDriver, LineForce)}
