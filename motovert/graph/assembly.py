"""The linear matrices assembled from the elements through the circuit map (the fast path).

Every force element is linear in its across variable, ``g = F0 - k x - c x' - m x''``
(:func:`terminal_constants`), and the branch across variables are ``x_b = x_b(q) + S r``
with ``x_b(q)`` linear except for the rigid arms (``x0 sin(theta) + z0 (cos(theta) - 1)``).
With the circuit matrix ``B`` (``x_c = B x_b``) and the cutset forces ``G = -B^T g_c``, the
equations of motion of :func:`~motovert.graph.formulate` are

    R = J(q)^T G - own = 0,        J = dx_b/dq,

``own`` being the terminal forces of the coordinate branches themselves (their masses,
and their springs and dampers when the user's tree puts them in it) and, per body, its
inertia torque.  Differentiating once about a static state gives, with ``A = B J``:

    M = A^T diag(m_c) A + own masses and inertias
    C = A^T diag(c_c) A + own dampers
    K = A^T diag(k_c) A + own springs + sum_arms G_arm d(lever)/d(theta)   (geometric stiffness)
    E_road = -A^T diag(k_c) B S,   E_road_vel = -A^T diag(c_c) B S,   E_force = A^T P_u

(``P_u`` picks the force-driver chords of each force input).  The last term of ``K`` is
the stiffness a preload acting through a rotating arm adds: zero for arms on the centre
line (``z0 = 0``) at ``theta = 0``.  This module does that sum symbolically (at the
reference configuration) and numerically (at any static state, vectorised over parameter
sets, with the static residual and its Jacobian for Newton's method), so no Jacobian of
the full nonlinear equations and no lambdify of big matrices is ever needed.  The tests
check every matrix against the Jacobians of the full equations.
"""

from functools import cached_property

import numpy as np
import sympy as sp
from sympy.polys.domains import EXRAW
from sympy.polys.matrices import DomainMatrix

from motovert.errors import GraphError
from motovert.graph.elements import (
    Damper,
    ForceDriver,
    Mass,
    MotionDriver,
    RigidArm,
    Spring,
    SpringDamper,
)

__all__ = ["terminal_constants", "ParameterSymbols", "LinearStructure"]

_ZERO = sp.Integer(0)


def terminal_constants(edge):
    """``(m, c, k, F0)`` of a force element's terminal equation ``g = F0 - k x - c x' - m x''``.

    ``F0`` is a spring's preload or a force driver's constant value [N]; the units of
    ``m, c, k`` are [kg], [N s/m], [N/m].
    """
    if isinstance(edge, Mass):
        return edge.m, _ZERO, _ZERO, _ZERO
    if isinstance(edge, SpringDamper):
        return _ZERO, edge.c, edge.k, edge.preload
    if isinstance(edge, Spring):
        return _ZERO, _ZERO, edge.k, edge.preload
    if isinstance(edge, Damper):
        return _ZERO, edge.c, _ZERO, _ZERO
    if isinstance(edge, ForceDriver):
        return _ZERO, _ZERO, _ZERO, edge.value
    raise GraphError(f"{edge.kind.replace('_', ' ')} {edge.name!r} has no force terminal "
                     "equation")


def _sparse_add(into, key, value):
    into[key] = into.get(key, 0) + value


def _matrix(entries, shape):
    """A sympy Matrix from ``{(row, col): value}``, built sparse (no per-entry sympify of
    the zeros, which dominates for big sparse matrices)."""
    rows = {}
    for (p, q), value in entries.items():
        value = sp.sympify(value)
        if value != 0:
            rows.setdefault(p, {})[q] = value
    return sp.Matrix._fromrep(DomainMatrix(rows, shape, EXRAW))


class ParameterSymbols:
    """The parameter symbols of a structure, from its ``constants(sub)`` (a list of sympy
    expressions): shared by the one-dimensional and the planar structures."""

    @cached_property
    def _free(self):
        free = set()
        for v in self.constants({}):
            free |= v.free_symbols
        return frozenset(free)

    def free_symbols(self, sub):
        """The parameter symbols of all elements (with ``sub`` applied)."""
        free = set(self._free)
        for old in free & set(sub):
            free |= sp.sympify(sub[old]).free_symbols
        return free - set(sub)


class LinearStructure(ParameterSymbols):
    """What the linearisation needs of a formulated graph: the maps, the elements, their places.

    Build with :func:`~motovert.graph.formulate`; used by
    :class:`~motovert.graph.LinearModel` and :func:`~motovert.graph.solve_preloads`.

    Parameters
    ----------
    tree : Tree
    coordinates : list of str
    coordinate_of : dict of str -> str
        Coordinate name of each coordinate branch.
    road_names, force_names : list of str
        Motion-driver and force-driver input names, in signal order.
    """

    def __init__(self, tree, coordinates, coordinate_of, road_names, force_names):
        bodies = tree.graph.bodies
        index = {name: i for i, name in enumerate(coordinates)}
        road_index = {name: i for i, name in enumerate(road_names)}
        force_index = {name: i for i, name in enumerate(force_names)}
        self.n, self.n_road, self.n_force = len(coordinates), len(road_names), len(force_names)
        #: (kind, index, edge) of every branch: kind "coord" (index of its coordinate),
        #: "road" (index of its input) or "arm" (index of its body's angle).
        self.branches = []
        for b in tree.branches:
            if isinstance(b, MotionDriver):
                self.branches.append(("road", road_index[b.input], b))
            elif isinstance(b, RigidArm):
                self.branches.append(("arm", index[tree.graph.body_of(b).angle], b))
            else:
                self.branches.append(("coord", index[coordinate_of[b.name]], b))
        #: (edge, [(branch, sign)], force-input index or None) of every chord.
        self.chords = []
        for c, row in zip(tree.chords, tree.circuit_matrix(), strict=True):
            nonzero = [(int(j), int(row[j])) for j in np.flatnonzero(row)]
            u = force_index[c.input] if isinstance(c, ForceDriver) and c.input else None
            self.chords.append((c, nonzero, u))
            if isinstance(c, Mass) and any(self.branches[j][0] == "road" for j, _ in nonzero):
                raise GraphError(f"mass {c.name!r} moves with a motion driver: its inertia "
                                 "would need the road acceleration, which is not an input; "
                                 "make the mass a tree branch on its own node")
        #: (node, [(branch, sign)]) of the tree path from the ground to every node.
        self.paths = [(node, [(int(j), int(row[j])) for j in np.flatnonzero(row)])
                      for node, row in zip(tree.graph.nodes, tree.path_matrix(), strict=True)]
        self.bodies = [(index[b.angle], b) for b in bodies.values()]
        self.branch_names = [b.name for _, _, b in self.branches]
        self.chord_names = [c.name for c, _, _ in self.chords]

    # -- the constants ----------------------------------------------------------------------
    def constants(self, sub):
        """Every constant the assembly uses, with ``sub`` applied: a flat list of sympy exprs.

        Order: (m, c, k, F0) of each chord, (m, c, k, F0) of each coordinate branch, I of
        each body, (x0, z0) of each arm branch.
        """
        out = []
        for c, _, _ in self.chords:
            out += terminal_constants(c)
        for kind, _, b in self.branches:
            if kind == "coord":
                out += terminal_constants(b)
        out += [body.I for _, body in self.bodies]
        for kind, _, b in self.branches:
            if kind == "arm":
                out += b.r0
        if sub:
            out = [sp.sympify(v).xreplace(sub) for v in out]
        return [sp.sympify(v) for v in out]

    # -- symbolic, at the reference configuration q = 0 ------------------------------------
    def symbolic(self, sub, *, static=False):
        """``M, C, K, E_road, E_road_vel, E_force`` at q = 0 (a dict of sympy matrices).

        With ``static=True`` only the static residual: the column ``-R`` at rest at q = 0,
        under the key ``static``.
        """
        values = iter(self.constants(sub))
        chord_k = [tuple(next(values) for _ in range(4)) for _ in self.chords]
        own = {j: tuple(next(values) for _ in range(4))
               for j, (kind, _, _) in enumerate(self.branches) if kind == "coord"}
        inertia = [next(values) for _ in self.bodies]
        arm_r0 = {j: (next(values), next(values))
                  for j, (kind, _, _) in enumerate(self.branches) if kind == "arm"}
        # per branch {coordinate: dx_b/dq at 0}, and the arms' d(lever)/d(theta) at 0: with
        # x_b = x0 sin(theta) + z0 (cos(theta) - 1), the lever x0 cos - z0 sin is x0 at
        # theta = 0 and its derivative -x0 sin - z0 cos is -z0
        jac, curvature = {}, {}
        for j, (kind, i, _) in enumerate(self.branches):
            if kind == "coord":
                jac[j] = {i: 1}
            elif kind == "arm":
                x0, z0 = arm_r0[j]
                jac[j] = {i: x0}
                curvature[j] = -z0
            else:
                jac[j] = {}
        n, terms = self.n, {key: {} for key in ("M", "C", "K", "E_road", "E_road_vel",
                                                    "E_force")}
        if static:
            return {"static": self._static(chord_k, own, jac)}
        for (_, row, u), (m, c, k, _) in zip(self.chords, chord_k, strict=True):
            a, road = {}, {}
            for j, sign in row:
                kind, idx, _ = self.branches[j]
                if kind == "road":
                    _sparse_add(road, idx, sign)
                for q, value in jac[j].items():
                    _sparse_add(a, q, sign * value)
            a = {q: v for q, v in a.items() if v != 0}
            for key, coefficient in (("M", m), ("C", c), ("K", k)):
                if coefficient != 0:
                    for p, ap in a.items():
                        for q, aq in a.items():
                            _sparse_add(terms[key], (p, q), coefficient * (ap * aq))
            for key, coefficient in (("E_road", k), ("E_road_vel", c)):
                if coefficient != 0:
                    for p, ap in a.items():
                        for r, br in road.items():
                            _sparse_add(terms[key], (p, r), -coefficient * (ap * br))
            if u is not None:
                for p, ap in a.items():
                    _sparse_add(terms["E_force"], (p, u), ap)
        cut = self._cut(chord_k) if curvature else {}
        for j, (kind, i, _) in enumerate(self.branches):
            if kind == "coord":
                m, c, k, f0 = own[j]
                for key, coefficient in (("M", m), ("C", c), ("K", k)):
                    if coefficient != 0:
                        _sparse_add(terms[key], (i, i), coefficient)
            elif kind == "arm":
                geometric = cut[j] * curvature[j]
                if geometric != 0:
                    _sparse_add(terms["K"], (i, i), geometric)
        for (i, _), inertia_i in zip(self.bodies, inertia, strict=True):
            _sparse_add(terms["M"], (i, i), inertia_i)
        shapes = {"M": (n, n), "C": (n, n), "K": (n, n), "E_road": (n, self.n_road),
                  "E_road_vel": (n, self.n_road), "E_force": (n, self.n_force)}
        return {key: _matrix(terms[key], shape) for key, shape in shapes.items()}

    def _cut(self, chord_k):
        """Cutset force of every branch at rest at q = 0, where every across variable is
        zero and each chord carries its F0: ``G = -B^T F0`` as {branch: expr}."""
        cut = {}
        for (_, row, _), (_, _, _, f0) in zip(self.chords, chord_k, strict=True):
            if f0 != 0:
                for j, sign in row:
                    cut.setdefault(j, []).append(-sign * f0)
        return {j: sp.Add(*cut.get(j, ())) for j in range(len(self.branches))}

    def _static(self, chord_k, own, jac):
        """``-R = own - J^T G`` at rest at q = 0, a sympy column."""
        cut = self._cut(chord_k)
        residual = [[] for _ in range(self.n)]
        for j, (kind, i, _) in enumerate(self.branches):
            if kind == "coord":
                residual[i] += [own[j][3], -cut[j]]
            elif kind == "arm":
                residual[i].append(-jac[j][i] * cut[j])
        return sp.Matrix(self.n, 1, [sp.Add(*parts) for parts in residual])

    # -- numeric, at any static state --------------------------------------------------------
    @cached_property
    def _program(self):
        """Sparse recipe of the numeric assembly: per chord, its signed coordinate branches
        (a fixed coefficient), arm branches (times the arm's lever) and road branches."""
        coords = [(j, i) for j, (kind, i, _) in enumerate(self.branches) if kind == "coord"]
        arm_of = {j: a for a, j in enumerate(j for j, (kind, _, _) in enumerate(self.branches)
                                             if kind == "arm")}
        arms = [(j, i) for j, (kind, i, _) in enumerate(self.branches) if kind == "arm"]
        chords = []
        for _, row, u in self.chords:
            fixed, levered, road = {}, [], {}
            for j, sign in row:
                kind, idx, _ = self.branches[j]
                if kind == "coord":
                    _sparse_add(fixed, idx, sign)
                elif kind == "arm":
                    levered.append((arm_of[j], idx, sign))
                else:
                    _sparse_add(road, idx, sign)
            chords.append(({p: v for p, v in fixed.items() if v}, levered,
                           {r: v for r, v in road.items() if v}, row, u))
        return {"coords": coords, "arms": arms, "chords": chords}

    def numeric(self, constants, q, zero=()):
        """Numeric matrices at the static state ``q`` for evaluated constants.

        Vectorised over parameter sets: every operation is on arrays of the batch shape,
        one per non-zero term of the sparse assembly.

        Parameters
        ----------
        constants : ndarray, shape (..., n_constants)
            :meth:`constants` evaluated for one or many parameter sets.
        q : ndarray, shape (..., n)
            The static state [m, rad] (inputs zero, at rest).
        zero : collection of bool, optional
            Per constant, True if it is identically zero (its terms are skipped).

        Returns
        -------
        dict
            ``M, C, K, E_road, E_road_vel, E_force`` (..., n, .) and the residual ``R``
            (..., n) at rest as arrays; the static through variables [N] as lists of
            arrays (or floats), ``chord_forces`` in chord order and ``branch_forces`` in
            branch order.
        """
        program = self._program
        shape = np.broadcast_shapes(constants.shape[:-1], q.shape[:-1])
        n, nc, nb = self.n, len(self.chords), len(self.branches)
        zero = list(zero) or [False] * constants.shape[-1]
        # identically zero constants become None, and their terms are skipped
        col = iter([None if z else v for v, z in zip(np.moveaxis(constants, -1, 0), zero,
                                                     strict=True)])
        chord = [tuple(next(col) for _ in range(4)) for _ in range(nc)]
        col = iter([0.0 if v is None else v for v in col])
        own = [tuple(next(col) for _ in range(4)) for _ in program["coords"]]
        inertia = [next(col) for _ in self.bodies]
        lever, across, curvature = [], [], []
        for _, i in program["arms"]:
            x0, z0, theta = next(col), next(col), q[..., i]
            sin, cos = np.sin(theta), np.cos(theta)
            lever.append(x0 * cos - z0 * sin)
            across.append(x0 * sin + z0 * (cos - 1))
            curvature.append(-x0 * sin - z0 * cos)
        out = {key: np.zeros(shape + dims) for key, dims in (
            ("M", (n, n)), ("C", (n, n)), ("K", (n, n)), ("E_road", (n, self.n_road)),
            ("E_road_vel", (n, self.n_road)), ("E_force", (n, self.n_force)))}
        M, C, K = out["M"], out["C"], out["K"]
        xb = [0.0] * nb
        for j, i in program["coords"]:
            xb[j] = q[..., i]
        for a, (j, _) in enumerate(program["arms"]):
            xb[j] = across[a]
        g, G = [], [0.0] * nb
        for (fixed, levered, road, row, u), (m, c, k, f0) in zip(program["chords"], chord,
                                                                  strict=True):
            a = dict(fixed)
            for arm, p, sign in levered:
                a[p] = a.get(p, 0) + sign * lever[arm]
            for matrix, coefficient in ((M, m), (C, c), (K, k)):
                if coefficient is not None:
                    for p, ap in a.items():
                        for r, ar in a.items():
                            matrix[..., p, r] += coefficient * (ap * ar)  # symmetric
            for key, coefficient in (("E_road", k), ("E_road_vel", c)):
                if road and coefficient is not None:
                    for p, ap in a.items():
                        for r, br in road.items():
                            out[key][..., p, r] -= coefficient * ap * br
            if u is not None:
                for p, ap in a.items():
                    out["E_force"][..., p, u] += ap
            force = 0.0 if f0 is None else f0
            if k is not None:
                force = force - k * sum(sign * xb[j] for j, sign in row)
            g.append(force)
            for j, sign in row:
                G[j] = G[j] - sign * force
        R = np.zeros(shape + (n,))
        for (j, i), (om, oc, ok, of) in zip(program["coords"], own, strict=True):
            M[..., i, i] += om
            C[..., i, i] += oc
            K[..., i, i] += ok
            R[..., i] += G[j] - of + ok * q[..., i]
        for (i, _), value in zip(self.bodies, inertia, strict=True):
            M[..., i, i] += value
        for a, (j, i) in enumerate(program["arms"]):
            R[..., i] += lever[a] * G[j]
            K[..., i, i] += G[j] * curvature[a]
        out["R"], out["chord_forces"], out["branch_forces"] = R, g, G
        return out

    def linear_rows(self, constants, q, zero=()):
        """The linearised across and through variable of every edge and the height of every
        node at the static state ``q``: {(kind, name): {signal group: row}}.

        ``kind`` is ``"across"``, ``"through"`` or ``"height"``; the groups are ``q, qd,
        qdd, road, road_vel, force`` and each row an array (..., group size).  These are
        the Jacobians of :attr:`EquationsOfMotion.across`, ``through`` and ``height`` at
        rest at ``q``: a chord's ``g = F0 - k x - c x' - m x''`` with ``x = B x_b``
        gives rows ``-k A, -c A, -m A`` (``A = B J`` at ``q``), a branch's cutset force
        ``-B^T`` of the chords' rows, a node's height the path sum of branch rows.

        With ``q=None`` the rows are symbolic, at the reference configuration q = 0:
        ``constants`` is then :meth:`constants` (sympy) and each row an object array of
        sympy expressions (see :meth:`symbolic_rows`).
        """
        program = self._program
        symbolic = q is None
        shape = () if symbolic else np.broadcast_shapes(constants.shape[:-1], q.shape[:-1])
        widths = {"q": self.n, "qd": self.n, "qdd": self.n, "road": self.n_road,
                  "road_vel": self.n_road, "force": self.n_force}
        cols = list(constants) if symbolic else list(np.moveaxis(constants, -1, 0))
        zero = list(zero) or [False] * len(cols)

        def new():
            return {key: np.zeros(shape + (w,), dtype=object if symbolic else float)
                    for key, w in widths.items()}

        def add(into, rows, factor):  # factor: an integer sign
            for key, row in rows.items():
                into[key] += row if factor == 1 else factor * row

        start = 4 * len(self.chords) + 4 * len(program["coords"]) + len(self.bodies)
        branch = []
        arm_at = {j: a for a, (j, _) in enumerate(program["arms"])}
        for j, (kind, i, _) in enumerate(self.branches):
            rows = new()
            if kind == "coord":
                rows["q"][..., i] = 1
            elif kind == "road":
                rows["road"][..., i] = 1
            else:  # the arm's lever x0 cos(theta) - z0 sin(theta), x0 at theta = 0
                a = arm_at[j]
                x0, z0 = cols[start + 2 * a], cols[start + 2 * a + 1]
                rows["q"][..., i] = x0 if symbolic else \
                    x0 * np.cos(q[..., i]) - z0 * np.sin(q[..., i])
            branch.append(rows)
        out = {}
        for j, name in enumerate(self.branch_names):
            out[("across", name)] = branch[j]
        cut = [new() for _ in self.branches]
        for c, (edge, row, u) in enumerate(self.chords):
            x = new()
            for j, sign in row:
                add(x, branch[j], sign)
            out[("across", edge.name)] = x
            g = new()
            if u is not None:
                g["force"][..., u] = 1
            m, cc, k = (None if zero[4 * c + p] else cols[4 * c + p] for p in range(3))
            for value, source, target in ((k, "q", "q"), (cc, "q", "qd"), (m, "q", "qdd"),
                                          (k, "road", "road"), (cc, "road", "road_vel")):
                if value is not None:
                    g[target] -= value[..., None] * x[source] if np.ndim(value) else \
                        value * x[source]
            out[("through", edge.name)] = g
            for j, sign in row:
                add(cut[j], g, -sign)
        for j, name in enumerate(self.branch_names):
            out[("through", name)] = cut[j]
        for node, path in self.paths:
            h = new()
            for j, sign in path:
                add(h, branch[j], sign)
            out[("height", node)] = h
        return out

    def symbolic_rows(self, sub):
        """:meth:`linear_rows` at the reference configuration in sympy, ``sub`` applied:
        {(kind, name): {signal group: sympy row Matrix (1, group size)}}."""
        constants = self.constants(sub)
        rows = self.linear_rows(constants, None, [e == 0 for e in constants])
        return {key: {group: sp.Matrix(1, len(row), [sp.expand(e) for e in row])
                      for group, row in value.items()} for key, value in rows.items()}
