"""From a linear graph to symbolic equations of motion (the branch formulation).

The method of the paper's Section 5, made general:

1. choose a tree (:meth:`LinearGraph.tree`): motion drivers, masses and rigid
   arms are branches, force drivers chords;
2. the *primary* variables are the across variables of the tree branches: a
   motion driver's is its prescribed input, a rigid arm's follows from its body's
   pitch, every other branch's is a generalised coordinate ``q``; each rigid body
   adds its pitch angle;
3. the **circuit equations** give every chord's across variable from the
   branches', ``x_c = B x_b``; the chords' **terminal equations** then give their
   through variables (forces) ``g_c``;
4. the **cutset equation** of each coordinate branch, ``g_b + sum_c B[c, b] g_c = 0``
   with ``g_b`` from the branch's terminal equation, is one equation of motion; the
   rotational cutset of each body, ``-I theta'' - sum_arms g_arm lever(theta) = 0``
   with the arm forces from their own cutsets, is another.

The equations are exact (nonlinear in the pitch through sin and cos) and are
returned as residuals ``R(q'', q', q, inputs) = 0`` with ``R = M(q) q'' - f``.
"""

from dataclasses import dataclass
from functools import cache, cached_property

import numpy as np
import sympy as sp

from motovert.errors import GraphError
from motovert.graph.assembly import LinearStructure
from motovert.graph.elements import Body, ForceDriver, Mass, MotionDriver, RigidArm

__all__ = ["formulate", "EquationsOfMotion", "Signals"]

#: The time symbol of every equation (the same as ``sympy.physics.vector.dynamicsymbols._t``,
#: without importing sympy.physics.vector, which pulls in sympy.physics.units).
t = sp.Symbol("t")


def _vlatex(expr):
    from sympy.physics.vector import vlatex  # only for printing: a slow import

    return vlatex(expr)


@dataclass(frozen=True)
class Signals:
    """Plain-symbol names of the coordinates and inputs and their derivatives.

    Attributes
    ----------
    q, qd, qdd : list of sympy.Symbol
        Coordinates (heights [m], angles [rad]) and their first and second time
        derivatives, named ``<q>``, ``<q>_dot``, ``<q>_ddot``.
    road, road_vel : list of sympy.Symbol
        Motion-driver inputs (displacement [m]) and their velocities ``<r>_dot`` [m/s].
    force : list of sympy.Symbol
        Force-driver inputs [N].
    """

    q: list
    qd: list
    qdd: list
    road: list
    road_vel: list
    force: list

    @property
    def inputs(self):
        """All input symbols: road displacements, road velocities, forces."""
        return [*self.road, *self.road_vel, *self.force]


class EquationsOfMotion:
    """Symbolic equations of motion generated from a linear graph.

    Do not build directly: use :func:`formulate`.  The exact nonlinear equations (and every
    edge's across and through variable) are built on first use; the linearisation needs
    only the graph's structure (:class:`~motovert.graph.assembly.LinearStructure`).

    Attributes
    ----------
    graph : LinearGraph
    tree : Tree
    coordinates : list of str
        Generalised coordinates, in equation order.
    signals : Signals
        Plain symbols of coordinates, inputs and derivatives: ``signals.q`` (each
        coordinate ``<q>``), ``signals.qd`` (``<q>_dot``), ``signals.qdd`` (``<q>_ddot``),
        ``signals.road`` and ``signals.road_vel`` (``<r>``, ``<r>_dot``),
        ``signals.force``.  Output expressions (:class:`~motovert.models.Output`) are
        written in these symbols, e.g. ``z_s_ddot`` for the body acceleration.
    residuals : sympy.Matrix
        ``R`` with ``R = 0`` the equations of motion, in plain symbols.
    across, through : dict of str -> sympy.Expr
        Every edge's across variable [m] and through variable [N] (force on its
        head; for the drivers and arms, from the cutset equations), in plain symbols.
    terminal_equations : dict of str -> sympy.Eq
        The terminal equation of every edge, as used.
    height : dict of str -> sympy.Expr
        Every node's height [m] from the tree paths.
    parameters : list of sympy.Symbol
        The free parameter symbols of the elements, sorted by name.
    structure : LinearStructure
        The circuit map and the elements' places, for the linearisation.
    substitution : dict of sympy.Symbol -> sympy.Expr
        The parameters replaced by :meth:`substitute` (empty for :func:`formulate`'s result).
    """

    def __init__(self, graph, tree, coordinates, signals, plain, structure, build,
                 substitution=None, balanced=False):
        self.graph = graph
        #: True when the substitution holds :func:`solve_preloads`' solution of these very
        #: equations: the reference configuration is then the static equilibrium.
        self.balanced = balanced
        self.tree = tree
        self.coordinates = coordinates
        self.signals = signals
        self.structure = structure
        self.substitution = dict(substitution or {})
        self._plain_fn = plain
        self._build = build
        known = {*signals.q, *signals.qd, *signals.qdd, *signals.inputs}
        self.parameters = sorted(structure.free_symbols(self.substitution) - known,
                                 key=lambda s: s.name)

    @cached_property
    def _kinematics(self):
        parts, sub = self._build("kinematics"), self.substitution
        return {key: {k: v.xreplace(sub) for k, v in parts[key].items()} if sub else parts[key]
                for key in ("across", "through", "height")}

    @cached_property
    def _equations(self):
        parts, sub = self._build("equations"), self.substitution
        if not sub:
            return parts
        return {"residuals": parts["residuals"].xreplace(sub),
                "terminal_equations": {k: sp.Eq(eq.lhs, eq.rhs.xreplace(sub), evaluate=False)
                                       for k, eq in parts["terminal_equations"].items()}}

    @property
    def residuals(self):
        """``R`` with ``R = 0`` the exact equations of motion (sympy column)."""
        return self._equations["residuals"]

    @property
    def across(self):
        """Every edge's across variable [m] (dict of sympy expressions)."""
        return self._kinematics["across"]

    @property
    def through(self):
        """Every edge's through variable [N] (dict of sympy expressions)."""
        return self._kinematics["through"]

    @property
    def terminal_equations(self):
        """The terminal equation of every edge (dict of ``sympy.Eq``)."""
        return self._equations["terminal_equations"]

    @property
    def height(self):
        """Every node's height [m] (dict of sympy expressions)."""
        return self._kinematics["height"]

    @property
    def nodes(self):
        """The names of the graph's nodes (the keys of :attr:`height`, none built)."""
        return list(self.graph.nodes)

    @property
    def edge_names(self):
        """The names of the graph's edges (the keys of :attr:`across` and :attr:`through`)."""
        return [e.name for e in self.graph.edges]

    def substitute(self, mapping):
        """A copy with parameter symbols replaced, e.g. by :func:`solve_preloads`' result."""
        new = {sp.sympify(k): sp.sympify(v) for k, v in mapping.items()}
        # one simultaneous replacement equal to the old one followed by the new one
        combined = {k: v.xreplace(new) for k, v in self.substitution.items()}
        combined |= {k: v for k, v in new.items() if k not in combined}
        balances = getattr(mapping, "balances", None)
        balanced = self.balanced or (balances is not None and balances(self))
        return type(self)(self.graph, self.tree, self.coordinates, self.signals,
                          self._plain_fn, self.structure, self._build, combined, balanced)

    # -- the nonlinear form ---------------------------------------------------------------
    @property
    def mass_matrix(self):
        """``M(q)`` [kg, kg m, kg m^2] of ``M(q) q'' = f(q, q', inputs)``."""
        return self.residuals.jacobian(self.signals.qdd)

    @property
    def forcing(self):
        """``f(q, q', inputs)`` of ``M(q) q'' = f``."""
        zero = dict.fromkeys(self.signals.qdd, 0)
        return -self.residuals.xreplace(zero)

    def linearize(self):
        """Linearise about the static equilibrium: a :class:`~motovert.graph.LinearModel`."""
        from motovert.graph.linear import LinearModel

        return LinearModel(self)

    # -- printing -------------------------------------------------------------------------
    def _timed(self, expr):
        """Rewrite plain symbols as functions of time for printing with dots."""
        return sp.sympify(expr).xreplace(self._plain_fn())

    def equations(self):
        """The equations of motion as ``sympy.Eq(M q'' row, f row)``, functions of time."""
        lhs = self.mass_matrix * sp.Matrix(self.signals.qdd)
        rhs = self.forcing
        return [sp.Eq(self._timed(sp.expand(lhs[i])), self._timed(rhs[i]))
                for i in range(len(self.coordinates))]

    def latex(self):
        """The equations of motion as LaTeX, one ``\\\\``-separated line per coordinate."""
        return " \\\\\n".join(_vlatex(eq) for eq in self.equations())

    def summary(self):
        """Every intermediate as text: tree, circuit matrix, terminal equations, the EOM."""
        tr = self.tree
        chords = [c.name for c in tr.chords]
        width = max(len(n) for n in [*tr.branch_names, *chords, "chord"]) + 1
        head = "".join(f"{b:>{width}}" for b in tr.branch_names)
        circuit = [f"{'chord':<{width}}{head}"] + [
            f"{c:<{width}}" + "".join(f"{v:>{width}d}" for v in row)
            for c, row in zip(chords, tr.circuit_matrix(), strict=True)]
        terminal = [f"  {name}: {eq.lhs} = {self._timed(eq.rhs)}" for name, eq in
                    self.terminal_equations.items()]
        return "\n".join([str(tr), "", "circuit matrix B (x_chords = B x_branches; "
                          "cutset equations g_branches = -B^T g_chords):", *circuit, "",
                          "terminal equations:", *terminal, "", str(self)])

    def summary_latex(self):
        """Cutset and circuit equations, terminal equations and the EOM as LaTeX."""
        terminal = " \\\\\n".join(_vlatex(sp.Eq(eq.lhs, self._timed(eq.rhs)))
                                  for eq in self.terminal_equations.values())
        return "\n\n".join([self.tree.to_latex(), terminal, self.latex()])

    def __str__(self):
        lines = [f"equations of motion of {self.graph.name or 'the graph'} "
                 f"(coordinates {', '.join(self.coordinates)}):"]
        lines += [f"  {eq.lhs} = {eq.rhs}" for eq in self.equations()]
        return "\n".join(lines)


def _coordinate_name(edge):
    if isinstance(edge, Mass) and edge.coordinate:
        return edge.coordinate
    if isinstance(edge, Mass):
        return f"z_{edge.head}"
    return f"x_{edge.name}"


def _order(names, coordinate_order):
    if coordinate_order is None:
        return names
    wanted = list(coordinate_order)
    if sorted(wanted) != sorted(names):
        raise GraphError(f"coordinate_order {wanted} must be a permutation of {names}")
    return wanted


def formulate(graph, tree=None, coordinate_order=None):
    """Generate the equations of motion of a linear graph.

    Parameters
    ----------
    graph : LinearGraph
        The system.
    tree : iterable of str, optional
        Edge names to use as tree branches; chosen automatically by default.
    coordinate_order : iterable of str, optional
        A permutation of the coordinate names giving the equation order.

    Returns
    -------
    EquationsOfMotion

    Raises
    ------
    GraphError
        For a graph that cannot be formulated (see :meth:`LinearGraph.validate`).

    Examples
    --------
    >>> from motovert.graph import LinearGraph, Mass, SpringDamper, MotionDriver, formulate
    >>> import sympy as sp
    >>> m, k, c = sp.symbols("m k c")
    >>> g = LinearGraph("Q", nodes=["A", "R"])
    >>> _ = g.add(MotionDriver("N", "Q", "R", input="r")).add(SpringDamper("K", "R", "A", k=k, c=c))
    >>> _ = g.add(Mass("M", "Q", "A", m=m, coordinate="z"))
    >>> formulate(g).linearize().K
    Matrix([[k]])
    """
    if getattr(graph, "planar", False):
        from motovert.graph.planar_formulation import formulate_planar

        return formulate_planar(graph, tree, coordinate_order)
    tr = graph.tree(tree)
    branches, chords = tr.branches, tr.chords
    bodies = graph.bodies

    coordinate_of = {b.name: _coordinate_name(b) for b in branches
                     if not isinstance(b, (MotionDriver, RigidArm))}
    names = []
    for b in branches:
        if b.name in coordinate_of:
            names.append(coordinate_of[b.name])
            if isinstance(b, Body):
                names.append(b.angle)
    for body in bodies.values():
        if body.angle not in names:
            names.append(body.angle)
    if len(set(names)) != len(names):
        raise GraphError(f"two coordinates share a name: {names}")
    names = _order(names, coordinate_order)

    road_names = [b.input for b in branches if isinstance(b, MotionDriver)]
    force_names = [c.input for c in chords if isinstance(c, ForceDriver) and c.input]
    dupes = sorted({n for n in road_names + force_names if (road_names + force_names).count(n) > 1})
    if dupes or set(road_names + force_names) & set(names):
        raise GraphError(f"input names must be unique and differ from coordinates: "
                         f"{dupes or sorted(set(road_names + force_names) & set(names))}")
    signals = _signals(names, road_names, force_names)

    @cache
    def plain():  # for printing only: functions of time and their derivatives are slow
        return _timed_symbols(names, road_names, force_names)

    structure = LinearStructure(tr, names, coordinate_of, road_names, force_names)
    _check_no_clash(structure, signals)

    @cache
    def build(stage):
        if stage == "kinematics":
            return _kinematics(graph, tr, names, coordinate_of, signals, road_names,
                               force_names)
        return _equations(graph, tr, names, coordinate_of, build("kinematics"))

    return EquationsOfMotion(graph, tr, names, signals, plain, structure, build)


def _kinematics(graph, tr, names, coordinate_of, signals, road_names, force_names):
    """Exact across and through variables of every edge and the height of every node."""
    branches, chords = tr.branches, tr.chords
    # Position, velocity and acceleration symbols of every coordinate and road input.
    motion = {n: (q, qd, qdd) for n, q, qd, qdd in
              zip(names, signals.q, signals.qd, signals.qdd, strict=True)}
    motion |= {n: (r, rd, sp.Symbol(f"{n}_ddot")) for n, r, rd in
               zip(road_names, signals.road, signals.road_vel, strict=True)}
    force_of = dict(zip(force_names, signals.force, strict=True))

    # Branch across variables and their derivatives: coordinates, inputs, arm kinematics.
    # Derivatives come from the chain rule on plain symbols: no sympy diff in time.
    xb, vb, ab = [], [], []
    for b in branches:
        if isinstance(b, RigidArm):
            theta, thetad, thetadd = motion[graph.body_of(b).angle]
            lever = b.lever(theta)
            xb.append(b.across(theta))
            vb.append(lever * thetad)
            x0, z0 = b.r0  # d(lever)/d(theta) = -(x0 sin(theta) + z0 cos(theta))
            ab.append(lever * thetadd - (x0 * sp.sin(theta) + z0 * sp.cos(theta)) * thetad**2)
        else:
            key = b.input if isinstance(b, MotionDriver) else coordinate_of[b.name]
            for vector, value in zip((xb, vb, ab), motion[key], strict=True):
                vector.append(value)

    # Circuit equations give the chords' across variables; terminal equations their forces.
    circuit = tr.circuit_matrix()
    rows = [[(int(j), int(row[j])) for j in np.flatnonzero(row)] for row in circuit]
    columns = [[(int(c), int(circuit[c, j])) for c in np.flatnonzero(circuit[:, j])]
               for j in range(len(branches))]

    def combine(sparse, values):
        return sp.Add(*[sign * values[j] for j, sign in sparse])

    g_chord, through, across = [], {}, {}
    for c, row in zip(chords, rows, strict=True):
        x = combine(row, xb)
        if isinstance(c, ForceDriver):
            g = c.value + (force_of[c.input] if c.input else 0)
        else:
            g = c.force(x, combine(row, vb), combine(row, ab))
        g_chord.append(g)
        across[c.name], through[c.name] = x, sp.sympify(g)

    # Cutset equations give every branch's through variable from the chords'.
    for j, b in enumerate(branches):
        across[b.name], through[b.name] = xb[j], -combine(columns[j], g_chord)

    # Heights of all nodes from the tree paths.
    height = {node: sp.sympify(combine([(int(j), int(row[j])) for j in np.flatnonzero(row)],
                                       xb))
              for node, row in zip(graph.nodes, tr.path_matrix(), strict=True)}
    return {"across": across, "through": through, "height": height,
            "branch_motion": (xb, vb, ab), "motion": motion}


def _equations(graph, tr, names, coordinate_of, kinematics):
    """The exact residuals (cutset equations with the terminal equations) and the terminal
    equations of every edge, from the kinematics."""
    branches, bodies = tr.branches, graph.bodies
    through, motion = kinematics["through"], kinematics["motion"]
    xb, vb, ab = kinematics["branch_motion"]
    terminal, residual_of = {}, {}
    for c in tr.chords:
        terminal[c.name] = sp.Eq(sp.Symbol(f"g_{c.name}"), through[c.name], evaluate=False)
    for j, b in enumerate(branches):
        if b.name in coordinate_of:
            own = b.force(xb[j], vb[j], ab[j])
            terminal[b.name] = sp.Eq(sp.Symbol(f"g_{b.name}"), own, evaluate=False)
            residual_of[coordinate_of[b.name]] = through[b.name] - own
        else:
            terminal[b.name] = sp.Eq(sp.Symbol(f"x_{b.name}"), xb[j], evaluate=False)

    # Rotational cutset of each body: inertia torque plus the torques of its arms.
    for body in bodies.values():
        theta, _, thetadd = motion[body.angle]
        arm_torque = sp.Add(*[through[a.name] * a.lever(theta) for a in branches
                              if isinstance(a, RigidArm) and graph.body_of(a) is body])
        residual_of[body.angle] = arm_torque - body.torque(thetadd)
        terminal[f"{body.name}:rotation"] = sp.Eq(sp.Symbol(f"T_{body.name}"),
                                                  body.torque(thetadd), evaluate=False)
    return {"residuals": sp.Matrix([residual_of[n] for n in names]),
            "terminal_equations": terminal}


def _check_no_clash(structure, signals):
    """Refuse parameter symbols named like a coordinate or an input (they would be confused
    with the signal in every expression)."""
    known = {s.name for s in [*signals.q, *signals.qd, *signals.qdd, *signals.inputs]}
    clash = {sym.name for sym in structure.free_symbols({})} & known
    if clash:
        raise GraphError(f"parameter name(s) {sorted(clash)} clash with coordinate or input "
                         "names")


def _signals(names, road_names, force_names):
    """Plain symbols of coordinates, inputs and derivatives: the :class:`Signals`."""
    return Signals(
        q=[sp.Symbol(n) for n in names], qd=[sp.Symbol(f"{n}_dot") for n in names],
        qdd=[sp.Symbol(f"{n}_ddot") for n in names], road=[sp.Symbol(n) for n in road_names],
        road_vel=[sp.Symbol(f"{n}_dot") for n in road_names],
        force=[sp.Symbol(n) for n in force_names])


def _timed_symbols(names, road_names, force_names):
    """A map from each plain symbol to its function of time (``z_s_dot -> z_s(t)'``),
    for printing with dots."""
    plain = {}
    for n in [*names, *road_names]:
        f = sp.Function(n)(t)
        plain |= {sp.Symbol(n): f, sp.Symbol(f"{n}_dot"): f.diff(t),
                  sp.Symbol(f"{n}_ddot"): f.diff(t, 2)}
    plain |= {sp.Symbol(n): sp.Function(n)(t) for n in force_names}
    return plain
