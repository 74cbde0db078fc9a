"""Elements of a linear graph and their terminal equations.

Every element is an *edge* from a ``tail`` node to a ``head`` node.  Its across
variable is the vertical displacement of the head relative to the tail,
``x = z_head - z_tail`` [m] (z up), measured from the reference configuration.
Its through variable ``g`` is the vertical force [N] the element exerts on its
head node (the tail receives ``-g``).  With these conventions the terminal
equations of the paper's Table 3 read:

=====================  =============================================  ===============
element                terminal equation (force on the head)          tree / cotree
=====================  =============================================  ===============
:class:`Mass`          g = -m z''  (tail is the ground; d'Alembert)   tree
:class:`Body`          g = -m z'', and  T = -I theta''                tree
:class:`RigidArm`      x = r_x0 sin(theta) + r_z0 (cos(theta) - 1)    tree (always)
:class:`Spring`        g = F0 - k x                                   either
:class:`Damper`        g = -c x'                                      either
:class:`SpringDamper`  g = F0 - k x - c x'                            either
:class:`Tire`          g = F0 - k x - c x'  (unilateral if asked)     either
:class:`ForceDriver`   g = F(t)                                       cotree (always)
:class:`MotionDriver`  x = r(t)                                       tree (always)
=====================  =============================================  ===============

``F0`` is the preload [N]: the force the element pushes its ends apart with in
the reference configuration.  A spring of free length ``L0`` mounted at length
``L`` has ``F0 = k (L0 - L)``; see :meth:`Spring.preload_from_lengths`.

Parameters may be numbers (validated at once) or sympy expressions (validated
when numbers are substituted); text such as ``"2*k_s"`` is read by the whitelist
parser of :mod:`motovert.graph.expressions`, never run as Python.
"""

import math
import numbers
from dataclasses import dataclass

import sympy as sp

from motovert.errors import GraphError, ParameterError
from motovert.graph.expressions import as_expression, parse_expression

__all__ = [
    "Element",
    "Mass",
    "Body",
    "RigidArm",
    "Spring",
    "Damper",
    "SpringDamper",
    "Tire",
    "ForceDriver",
    "MotionDriver",
    "ELEMENT_TYPES",
]


def _sympify(value, name, unit, what):
    """A sympy expression from a number, a sympy expression or an expression string.

    Strings go through the whitelist parser :func:`~motovert.graph.expressions.parse_expression`
    (never :func:`sympy.sympify`, which would run them as Python); anything else that
    is not a number or a sympy expression is a ParameterError naming the value.
    """
    if isinstance(value, str):
        return parse_expression(value, where=f"{what} {name}", unit=unit)
    try:
        return as_expression(value, where=f"{what} {name}")
    except ParameterError:
        if isinstance(value, numbers.Number) and not isinstance(value, bool):
            raise ParameterError(f"{what} {name} must be a finite real number [{unit}], got "
                                 f"{value!r:.40}") from None
        raise ParameterError(f"{what} {name} must be a number or a sympy expression "
                             f"[{unit}], got {value!r:.80}") from None


#: Why a name may be refused, appended to the message: names head tables, messages and
#: figure labels.
NAME_RULE = ("(a name is printable text without '$': a newline or an escape sequence would "
             "rewrite the terminal, a '$' starts mathtext in a figure label)")


def is_name(value):
    """True for a non-empty printable str without ``$`` (see :data:`NAME_RULE`)."""
    return isinstance(value, str) and bool(value) and value.isprintable() and "$" not in value


def _finite_real(expr, value, name, unit, what):
    """The float value of a numeric expression, or a ParameterError if not finite and real."""
    try:
        number = complex(expr)
    except (OverflowError, TypeError, ValueError):
        number = complex(math.inf)
    if number.imag != 0 or not math.isfinite(number.real):
        raise ParameterError(f"{what} {name} must be a finite real number [{unit}], "
                             f"got {value!s:.80}")
    return number.real


def _param(value, name, unit, what, *, strict):
    """Sympify a parameter; if it is a number, check it is finite and in range."""
    expr = _sympify(value, name, unit, what)
    if expr.is_number:
        number = complex(_finite_real(expr, value, name, unit, what))
        if strict and number.real <= 0:
            raise ParameterError(f"{what} {name} must be > 0 [{unit}], got {number.real}")
        if not strict and number.real < 0:
            raise ParameterError(f"{what} {name} must be >= 0 [{unit}], got {number.real}")
    return expr


def _signed(value, name, unit, what):
    """Sympify a signed parameter (a preload, a force, an offset): finite if numeric."""
    expr = _sympify(value, name, unit, what)
    if expr.is_number:
        _finite_real(expr, value, name, unit, what)
    return expr


def _check_spring_damper(element, what, k_unit, c_unit, preload_unit):
    """Check and set a spring-damper's stiffness ``k`` and damping ``c`` (either may be zero)
    and its signed ``preload``, in the units given (linear or torsional)."""
    object.__setattr__(element, "k", _param(element.k, "k", k_unit, f"stiffness of {what}",
                                            strict=False))
    object.__setattr__(element, "c", _param(element.c, "c", c_unit, f"damping of {what}",
                                            strict=False))
    object.__setattr__(element, "preload", _signed(element.preload, "preload", preload_unit,
                                                   what))


@dataclass(frozen=True)
class Element:
    """Base of all edges: a name, a tail node and a head node."""

    name: str
    tail: str
    head: str

    #: Tree priority: lower goes into the tree first; ``None`` never (always a chord).
    tree_priority = 3
    #: ``"tree"`` if the element must be a branch, ``"cotree"`` if it must be a chord.
    placement = None

    def __post_init__(self):
        if not is_name(self.name):
            raise GraphError(f"an element needs a non-empty name, got {self.name!r:.60} "
                             f"{NAME_RULE}")
        for end in ("tail", "head"):
            node = getattr(self, end)
            if not is_name(node):
                raise GraphError(f"edge {self.name!r}: {end} node must be a non-empty string, "
                                 f"got {node!r:.60} {NAME_RULE}")
        if self.tail == self.head:
            raise GraphError(f"edge {self.name!r} joins node {self.tail!r} to itself")

    @property
    def kind(self):
        """The element type as a lower-case word, e.g. ``"spring"``."""
        return _KIND_OF[type(self)]

    def force(self, x, xdot, xddot):
        """Through variable (force on the head [N]) for across ``x`` [m] and its derivatives."""
        raise NotImplementedError(f"{type(self).__name__} has no force terminal equation")

    def parameters(self):
        """The element's parameters as ``{label: sympy expression}``."""
        return {}


@dataclass(frozen=True)
class Mass(Element):
    """A translational mass ``m`` [kg] at ``head``; its tail must be the ground node.

    ``coordinate`` names the generalised coordinate (its absolute height) when
    the mass is a tree branch; default ``"z_<head>"``.
    """

    m: object = None
    coordinate: str = None
    tree_priority = 1

    def __post_init__(self):
        super().__post_init__()
        if self.coordinate is not None and not is_name(self.coordinate):
            raise GraphError(f"mass {self.name!r}: coordinate must be a name, got "
                             f"{self.coordinate!r:.60} {NAME_RULE}")
        object.__setattr__(self, "m", _param(self.m, "m", "kg", f"mass of {self.name!r}",
                                             strict=True))

    def force(self, x, xdot, xddot):
        return -self.m * xddot

    def parameters(self):
        return {"m": self.m}


@dataclass(frozen=True)
class Body(Mass):
    """A rigid body: a mass ``m`` [kg] at its centre ``head`` and a pitch inertia ``I`` [kg m^2].

    The body adds a rotation coordinate ``angle`` (pitch [rad], positive nose-up:
    a point ahead of the centre rises).  Points on the body are reached through
    :class:`RigidArm` edges.
    """

    I: object = None  # noqa: E741 - the physics symbol
    angle: str = None

    def __post_init__(self):
        super().__post_init__()
        object.__setattr__(self, "I", _param(self.I, "I", "kg m^2",
                                             f"pitch inertia of {self.name!r}", strict=True))
        if self.angle is None:
            object.__setattr__(self, "angle", f"theta_{self.name}")
        if not is_name(self.angle):
            raise GraphError(f"body {self.name!r}: angle must be a name, got "
                             f"{self.angle!r:.60} {NAME_RULE}")

    def torque(self, thetaddot):
        """Rotational through variable: the inertia torque ``-I theta''`` [N m]."""
        return -self.I * thetaddot

    def parameters(self):
        return {"m": self.m, "I": self.I}


@dataclass(frozen=True)
class RigidArm(Element):
    """A body-fixed vector ``r0 = (x0, z0)`` [m] from a body's centre (tail) to a point (head).

    ``x0`` points forward, ``z0`` up.  The point moves with the body's pitch
    ``theta`` through the rotation matrix ``R(theta)``: its height relative to
    the centre changes by ``x0 sin(theta) + z0 (cos(theta) - 1)``, and a vertical
    force ``F`` at the point exerts the torque ``F (x0 cos(theta) - z0 sin(theta))``
    on the body.

    ``body`` names the :class:`Body`: its edge name or, equally, its centre node (the
    arm's tail).
    """

    body: str = None
    r0: tuple = (0.0, 0.0)
    tree_priority = 2
    placement = "tree"

    def __post_init__(self):
        super().__post_init__()
        if not isinstance(self.body, str):
            raise GraphError(f"rigid arm {self.name!r} must name its body, got {self.body!r}")
        if not isinstance(self.r0, (tuple, list)) or len(self.r0) != 2:
            raise GraphError(f"rigid arm {self.name!r}: r0 must be (x0, z0) [m], got {self.r0!r}")
        r0 = tuple(_signed(c, f"r0[{i}]", "m", f"rigid arm {self.name!r}")
                   for i, c in enumerate(self.r0))
        object.__setattr__(self, "r0", r0)

    def across(self, theta):
        """Height of the point relative to the body centre, minus its reference value [m]."""
        x0, z0 = self.r0
        return x0 * sp.sin(theta) + z0 * (sp.cos(theta) - 1)

    def lever(self, theta):
        """Horizontal lever arm ``d(across)/d(theta)`` [m] of a vertical force at the point."""
        x0, z0 = self.r0
        return x0 * sp.cos(theta) - z0 * sp.sin(theta)

    def parameters(self):
        return {"x0": self.r0[0], "z0": self.r0[1]}


@dataclass(frozen=True)
class Spring(Element):
    """A linear spring ``k`` [N/m] with preload ``preload`` [N] (positive pushes the ends apart)."""

    k: object = None
    preload: object = 0

    def __post_init__(self):
        super().__post_init__()
        object.__setattr__(self, "k", _param(self.k, "k", "N/m", f"stiffness of {self.name!r}",
                                             strict=False))
        object.__setattr__(self, "preload", _signed(self.preload, "preload", "N",
                                                    f"{self.kind} {self.name!r}"))

    @staticmethod
    def preload_from_lengths(k, free_length, mounted_length):
        """Preload [N] of a spring k [N/m] of free_length [m] mounted at mounted_length [m]."""
        return k * (free_length - mounted_length)

    def force(self, x, xdot, xddot):
        return self.preload - self.k * x

    def parameters(self):
        return {"k": self.k, "preload": self.preload}


@dataclass(frozen=True)
class Damper(Element):
    """A linear viscous damper ``c`` [N s/m]."""

    c: object = None

    def __post_init__(self):
        super().__post_init__()
        object.__setattr__(self, "c", _param(self.c, "c", "N s/m", f"damping of {self.name!r}",
                                             strict=False))

    def force(self, x, xdot, xddot):
        return -self.c * xdot

    def parameters(self):
        return {"c": self.c}


@dataclass(frozen=True)
class SpringDamper(Element):
    """A spring ``k`` [N/m] and damper ``c`` [N s/m] in parallel (a suspension), preload [N]."""

    k: object = None
    c: object = 0
    preload: object = 0

    def __post_init__(self):
        super().__post_init__()
        _check_spring_damper(self, f"{self.kind} {self.name!r}", "N/m", "N s/m", "N")

    preload_from_lengths = Spring.preload_from_lengths

    def force(self, x, xdot, xddot):
        return self.preload - self.k * x - self.c * xdot

    def parameters(self):
        return {"k": self.k, "c": self.c, "preload": self.preload}


@dataclass(frozen=True)
class Tire(SpringDamper):
    """A tyre: radial spring ``k`` and damper ``c`` from the road point (tail) to the wheel (head).

    In the linear model it acts both ways.  In a nonlinear simulation with
    unilateral contact the total force (preload included) cannot go below zero:
    a tyre cannot pull the wheel down, it lifts off.
    """


@dataclass(frozen=True)
class ForceDriver(Element):
    """A prescribed force on the head [N]: a constant ``value`` plus an input signal ``input``.

    Use ``value`` for weight (``-m g`` on the body's node, tail the ground) and
    ``input`` to name an actuator force ``u(t)``.
    """

    value: object = 0
    input: str = None
    tree_priority = None
    placement = "cotree"

    def __post_init__(self):
        super().__post_init__()
        object.__setattr__(self, "value", _signed(self.value, "value", "N",
                                                  f"force driver {self.name!r}"))
        if self.input is not None and not is_name(self.input):
            raise GraphError(f"force driver {self.name!r}: input must be a name, "
                             f"got {self.input!r:.60} {NAME_RULE}")

    def parameters(self):
        return {"value": self.value}


@dataclass(frozen=True)
class MotionDriver(Element):
    """A prescribed across variable ``x = r(t)`` [m], e.g. the road height under a tyre.

    Its through variable is the reaction force the driver must supply.  ``input``
    names the displacement signal; its velocity is the signal ``<input>_dot``.
    """

    input: str = None
    tree_priority = 0
    placement = "tree"

    def __post_init__(self):
        super().__post_init__()
        if self.input is None:
            object.__setattr__(self, "input", f"r_{self.name}")
        if not is_name(self.input):
            raise GraphError(f"motion driver {self.name!r}: input must be a name, got "
                             f"{self.input!r:.60} {NAME_RULE}")


_KIND_OF = {
    Mass: "mass", Body: "body", RigidArm: "rigid_arm", Spring: "spring", Damper: "damper",
    SpringDamper: "spring_damper", Tire: "tire", ForceDriver: "force_driver",
    MotionDriver: "motion_driver",
}

#: Element classes by their ``kind`` word, for building graphs from dicts or TOML.
ELEMENT_TYPES = {kind: cls for cls, kind in _KIND_OF.items()}
