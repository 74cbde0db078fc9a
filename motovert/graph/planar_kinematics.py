"""Exact kinematics of a planar graph: node poses along the tree, chord measures by circuits.

Every tree branch's across variable is the head frame's pose relative to its tail frame in
ground axes, a function of the *joint variables* ``p`` (a rigid arm ``R(theta) r0``, a
slider ``R(theta) axis s``, a pin's relative rotation, a floating joint's motions, a motion
driver's prescribed input).  A node's pose is the sum along its tree path (the path
matrix); a chord's relative pose the circuit equation ``x_c = B x_b``.

Coordinates.  A joint's coordinate ``q_i`` is its joint variable ``p_i``, unless the joint
*measures* a node: then ``q_i = phi_i(p)`` is that node's vertical displacement (an axle's
height for a fork or a swingarm), an explicit function of ``p``.  The inverse ``p = psi(q)``
is closed-form: a slider moves the node affinely, a pin along a circle (an ``asin``).
Derivatives with respect to ``q`` follow from the implicit-function rule: with
``T = (dphi/dp)^-1``, ``dm/dq = T^T grad_p m`` and
``d2m/dq2 = T^T (hess_p m - sum_k (dm/dq)_k hess_p phi_k) T``.
"""

from dataclasses import dataclass

import sympy as sp

from motovert.errors import GraphError
from motovert.graph.planar_elements import (
    FloatingJoint,
    LineForce,
    LineSpringDamper,
    PlanarArm,
    PlanarBody,
    PlanarForceDriver,
    PlanarMass,
    PlanarMotionDriver,
    PlanarTire,
    PrismaticJoint,
    RevoluteJoint,
    RotationalSpringDamper,
)

__all__ = ["rotation", "Kinematics", "Measure", "planar_kinematics"]

_ZERO = sp.Integer(0)


def rotation(angle):
    """The rotation matrix of a plane vector (x, z) by ``angle`` [rad], positive nose-up."""
    c, s = sp.cos(angle), sp.sin(angle)
    return sp.Matrix([[c, -s], [s, c]])


@dataclass(frozen=True)
class Measure:
    """One work-conjugate scalar of a chord: ``value(p, r)``, its reference value and the
    constants ``(m, c, k, F0)`` of ``g = F0 - k (value - ref) - c value' - m value''``;
    ``force`` is the index of its force input or None; a length's ``square`` is its squared
    reference value (in the placeholders), whose root is the placeholder ``ref``."""

    edge: object
    label: str
    value: object
    ref: object
    constants: tuple
    force: object = None
    square: object = None


@dataclass(frozen=True)
class Kinematics:
    """Poses and measures of a planar graph (see :func:`planar_kinematics`).

    Attributes
    ----------
    p : list of sympy.Symbol
        Joint variables, one per coordinate (the coordinate's own symbol where the joint
        measures no node).
    phi : list of sympy.Expr
        The coordinates as functions of ``p``.
    psi : dict of sympy.Symbol -> sympy.Expr
        The joint variables that differ from their coordinate, as closed forms in ``q``.
    position, angle : dict of str -> sympy.Expr
        Every node's position ``(X, Z)`` (a 2x1 Matrix) [m] and angle [rad], in ``p``, ``r``.
    branch_across, chord_across : dict of str -> sympy.Matrix
        Every branch's and chord's pose of head relative to tail ``(dX, dZ, dtheta)``.
    measures : list of Measure
    variables : dict of str -> sympy.Symbol or dict
        Each joint's variable (a floating joint's by direction).
    names : list of str
        The coordinate of each joint variable (the order of ``p``).
    back : dict of sympy.Dummy -> sympy.Expr
        The geometric placeholders (an arm's components, a reference length) in the
        parameters: every expression above holds them, ``xreplace(back)`` restores.
    """

    p: list
    phi: list
    psi: dict
    position: dict
    angle: dict
    branch_across: dict
    chord_across: dict
    measures: list
    variables: dict
    back: dict
    names: list


def _order_branches(graph, branches):
    placed, ordered, pending = {graph.ground}, [], list(branches)
    while pending:
        for e in list(pending):
            if e.tail in placed:
                ordered.append(e)
                placed.add(e.head)
                pending.remove(e)
    return ordered


def _atoms(e, vector, label, back):
    """``vector`` with each composite geometric expression replaced by a positive-free
    placeholder symbol (recorded in ``back``): derivatives and the reference algebra then
    work on plain symbols, and ``back`` restores the parameters at the end."""
    out = []
    for i, v in enumerate(vector):
        v = sp.sympify(v)
        if v.is_number or isinstance(v, sp.Symbol):
            out.append(v)
        else:
            atom = sp.Dummy(f"{e.name}_{label}{'xz'[i]}")
            back[atom] = v
            out.append(atom)
    return sp.Matrix(out)


def _branch(e, theta_tail, variable, inputs, back):
    """(translation in ground axes, rotation) of branch ``e`` for its joint variable(s)."""
    R = rotation(theta_tail)
    if isinstance(e, PlanarArm):
        return R * _atoms(e, e.r0, "r", back), _ZERO
    if isinstance(e, FloatingJoint):
        x = variable.get("x", _ZERO)
        z = variable.get("z", _ZERO)
        return (R * (_atoms(e, e.r0, "r", back) + sp.Matrix([x, z])),
                variable.get("theta", _ZERO))
    if isinstance(e, PrismaticJoint):
        return R * _atoms(e, e.axis, "a", back) * variable, _ZERO
    if isinstance(e, RevoluteJoint):
        return sp.zeros(2, 1), variable
    if isinstance(e, PlanarMotionDriver):
        r = inputs[e.input]
        move = {"x": sp.Matrix([r, 0]), "z": sp.Matrix([0, r])}.get(e.direction, sp.zeros(2, 1))
        return _atoms(e, e.r0, "r", back) + move, r if e.direction == "theta" else _ZERO
    raise GraphError(f"{e.kind.replace('_', ' ')} {e.name!r} cannot be a tree branch")


def joint_coordinates(branches):
    """The coordinate names of the joints, in tree order."""
    names = []
    for e in branches:
        if isinstance(e, FloatingJoint):
            names += list(e.coordinates().values())
        elif isinstance(e, (RevoluteJoint, PrismaticJoint)):
            names.append(e.coordinate)
    return names


def planar_kinematics(graph, tree, road_names, force_names):
    """Poses, joint variables and chord measures of a planar graph (see the module doc)."""
    branches = _order_branches(graph, tree.branches)
    inputs = {n: sp.Symbol(n) for n in road_names}
    force_index = {n: i for i, n in enumerate(force_names)}
    coordinate, variable_of, measured = {}, {}, []
    for e in branches:
        if isinstance(e, FloatingJoint):
            variable_of[e.name] = {d: sp.Symbol(c) for d, c in e.coordinates().items()}
            coordinate.update({c: sp.Symbol(c) for c in e.coordinates().values()})
        elif isinstance(e, (RevoluteJoint, PrismaticJoint)):
            q = sp.Symbol(e.coordinate)
            word = "s" if isinstance(e, PrismaticJoint) else "beta"
            p = q if e.measure is None else sp.Symbol(f"{word}_{e.name}")
            variable_of[e.name] = p
            coordinate[e.coordinate] = p
            if e.measure is not None:
                measured.append(e)
    position, angle = {graph.ground: sp.zeros(2, 1)}, {graph.ground: _ZERO}
    across, back = {}, {}
    for e in branches:
        move, turn = _branch(e, angle[e.tail], variable_of.get(e.name), inputs, back)
        across[e.name] = sp.Matrix([move[0], move[1], turn])
        position[e.head] = position[e.tail] + move
        angle[e.head] = angle[e.tail] + turn
    p = [coordinate[n] for n in joint_coordinates(branches)]
    rest = {**dict.fromkeys(p, 0), **dict.fromkeys(inputs.values(), 0)}
    phi = list(p)
    psi = {}
    names = joint_coordinates(branches)
    for e in measured:
        i = names.index(e.coordinate)
        phi[i], psi[p[i]] = _measured(graph, e, p[i], sp.Symbol(e.coordinate), position,
                                      angle, rest, inputs, back)
    # psi of later joints may hold earlier joints' variables: resolve in tree order
    for key in list(psi):
        psi[key] = psi[key].xreplace(psi)
    chord_across, measures = _measures(graph, tree, across, position, angle, rest, inputs,
                                       force_index, back)
    return Kinematics(p=p, phi=phi, psi=psi, position=position, angle=angle,
                      branch_across=across, chord_across=chord_across, measures=measures,
                      variables=variable_of, back=back, names=names)


def _measured(graph, joint, p, q, position, angle, rest, inputs, back):
    """(phi, psi) of a joint that measures a node's height: q = phi(p), p = psi(q)."""
    node = joint.measure
    what = f"{joint.kind.replace('_', ' ')} {joint.name!r}"
    if node not in graph.body_nodes(joint.head):
        raise GraphError(f"{what}: measure {node!r} must be a node of the body it moves "
                         f"(joined to {joint.head!r} by rigid arms)")
    z = position[node][1]
    if z.free_symbols & set(inputs.values()):
        raise GraphError(f"{what}: the measured node {node!r} moves with a motion driver")
    z_ref = z.xreplace(rest)
    phi = z - z_ref
    if isinstance(joint, PrismaticJoint):
        slope = sp.diff(z, p)
        if slope.is_number and slope == 0:
            raise GraphError(f"{what}: a horizontal axis does not move {node!r} vertically")
        return phi, (q + z_ref - z.xreplace({p: 0})) / slope
    # a pin: z = z_head + r_x sin(phi) + r_z cos(phi) with phi the head's absolute angle
    lever = (position[node] - position[joint.head]).xreplace(rest)
    r_x, r_z = lever[0], lever[1]
    if sp.sympify(r_x).xreplace(back).is_number and sp.sympify(r_x).xreplace(back) == 0:
        raise GraphError(f"{what}: {node!r} is straight above or below the pin, its height "
                         "does not fix the rotation")
    tail_angle = angle[joint.tail]
    signed = r_x * sp.sqrt(1 + (r_z / r_x) ** 2)
    w = q + z_ref - position[joint.head][1]
    return phi, sp.asin(w / signed) - sp.atan(r_z / r_x) - tail_angle


def _measures(graph, tree, across, position, angle, rest, inputs, force_index, back):
    """Every chord's relative pose (circuit equations) and its scalar measures."""
    names = tree.branch_names
    chord_across, measures = {}, []
    for c, row in zip(tree.chords, tree.circuit_matrix(), strict=True):
        rel = sp.zeros(3, 1)
        for j, sign in enumerate(row):
            if sign:
                rel += int(sign) * across[names[j]]
        chord_across[c.name] = rel
        for label, value, constants, force in _chord_measures(c, rel, force_index):
            ref = value.xreplace(rest)
            square = None
            if label == "length":  # the reference length as a placeholder too
                square = (rel[0] ** 2 + rel[1] ** 2).xreplace(rest)
                atom = sp.Dummy(f"{c.name}_L", positive=True)
                back[atom] = ref
                ref = atom
            if isinstance(c, PlanarMass) and value.free_symbols & set(inputs.values()):
                raise GraphError(f"mass {c.name!r} moves with a motion driver: its inertia "
                                 "would need the input's acceleration")
            if square is not None and square.is_number and square == 0:
                raise GraphError(f"{c.kind.replace('_', ' ')} {c.name!r} has zero length in "
                                 "the reference pose: its line of action is undefined")
            measures.append(Measure(c, label, value, ref, constants, force, square))
    return chord_across, measures


def _chord_measures(c, rel, force_index):
    """[(label, value, (m, c, k, F0), force input index)] of one chord."""
    length = sp.sqrt(rel[0] ** 2 + rel[1] ** 2)
    u = force_index.get(c.input) if getattr(c, "input", None) else None
    if isinstance(c, PlanarBody):
        return [("x", rel[0], (c.m, 0, 0, 0), None), ("z", rel[1], (c.m, 0, 0, 0), None),
                ("theta", rel[2], (c.I, 0, 0, 0), None)]
    if isinstance(c, PlanarMass):
        return [("x", rel[0], (c.m, 0, 0, 0), None), ("z", rel[1], (c.m, 0, 0, 0), None)]
    if isinstance(c, LineSpringDamper):
        return [("length", length, (0, c.c, c.k, c.preload), None)]
    if isinstance(c, PlanarTire):
        return [("z", rel[1], (0, c.c, c.k, c.preload), None)]
    if isinstance(c, RotationalSpringDamper):
        return [("theta", rel[2], (0, c.c, c.k, c.preload), None)]
    if isinstance(c, LineForce):
        return [("length", length, (0, 0, 0, c.value), u)]
    if isinstance(c, PlanarForceDriver):
        k = {"x": 0, "z": 1, "theta": 2}[c.direction]
        return [(c.direction, rel[k], (0, 0, 0, c.value), u)]
    raise GraphError(f"{c.kind.replace('_', ' ')} {c.name!r} cannot be a chord of a planar "
                     "graph")
