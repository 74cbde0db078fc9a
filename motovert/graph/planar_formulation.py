"""Equations of motion of a planar graph, exact, and their linearisation from the elements.

The cutset equations of the joint branches, projected on the joints' free directions (the
branch formulation with joint coordinates, i.e. virtual work), give with the chords'
measures ``m_k`` (:mod:`motovert.graph.planar_kinematics`) and their terminal equations
``g_k = F0_k - k_k (m_k - m_ref) - c_k m_k' - m_k m_k'' + u``:

    R(q'', q', q, r, r', u) = -sum_k g_k dm_k/dq = 0.

Linearised at rest at a static state (``g_k = f0_k``), with ``a_k = dm_k/dq``,
``s_k = dm_k/dr`` and ``H_k = d2m_k/dq2``:

    M = sum m_k a a^T,   C = sum c_k a a^T,   K = sum k_k a a^T - sum f0_k H_k,
    E_road = sum (-k_k a s^T + f0_k d2m_k/dq dr),   E_road_vel = -sum c_k a s^T,
    E_force[:, u] = sum a_k over the measures driven by input u.

``-f0 H`` is the geometric stiffness: a preloaded line whose direction turns, a weight
whose height is not linear in the coordinates.  The same sums are evaluated symbolically at
the reference (q = 0) and numerically at any state (for Newton's method on the static
residual ``R = -sum f0_k a_k``), vectorised over parameter sets.
"""

from functools import cache, cached_property

import numpy as np
import sympy as sp

from motovert.errors import GraphError
from motovert.graph.assembly import ParameterSymbols
from motovert.graph.formulation import (
    EquationsOfMotion,
    _check_no_clash,
    _order,
    _signals,
    _timed_symbols,
)
from motovert.graph.linear import LinearModel
from motovert.graph.planar_elements import LineForce, PlanarForceDriver, PlanarMotionDriver
from motovert.graph.planar_kinematics import joint_coordinates, planar_kinematics

__all__ = ["formulate_planar", "PlanarEquations", "PlanarLinearModel", "PlanarStructure"]


def _hessian(expr, wrt, needed=True):
    """Gradient and upper triangle of the Hessian (zeros if not ``needed``)."""
    grad = [sp.diff(expr, x) for x in wrt]
    zero = sp.Integer(0)
    return grad, [[(sp.diff(grad[i], wrt[j]) if needed else zero) if j >= i else None
                   for j in range(len(wrt))] for i in range(len(wrt))]


def _full(upper):
    n = len(upper)
    return [[upper[min(i, j)][max(i, j)] for j in range(n)] for i in range(n)]


class PlanarStructure(ParameterSymbols):
    """The measures, their derivatives in the joint variables and the linear assembly.

    The interface of :class:`~motovert.graph.assembly.LinearStructure` (``constants``,
    ``free_symbols``, ``symbolic``, ``numeric``), so :class:`LinearModel` and
    :func:`~motovert.graph.solve_preloads` work on planar graphs unchanged.
    """

    def __init__(self, kin, coordinates, road_names, force_names, tree):
        self.kin = kin
        self.n, self.n_road, self.n_force = len(coordinates), len(road_names), len(force_names)
        self.road = [sp.Symbol(r) for r in road_names]
        order = list(kin.names)
        # equation order: the user's coordinate order; kin.p is in tree order
        self.perm = [order.index(c) for c in coordinates]
        #: the equation rows in tree order (for the triangular inverse of dphi/dp)
        self.tree_order = sorted(range(len(coordinates)), key=lambda i: self.perm[i])
        self.p = [kin.p[i] for i in self.perm]
        self.phi = [kin.phi[i] for i in self.perm]
        self.measures = kin.measures
        self.chord_names = [c.name for c in tree.chords]
        self.branch_names = list(tree.branch_names)
        self.drivers = [b for b in tree.branches if isinstance(b, PlanarMotionDriver)]
        geo = set()
        for m in self.measures:
            geo |= sp.sympify(m.value).free_symbols
        for f in self.phi:
            geo |= sp.sympify(f).free_symbols
        self.geometry = sorted(geo - set(self.p) - set(self.road), key=lambda s: s.name)

    # -- derivatives in p, r ----------------------------------------------------------------
    @cached_property
    def derivatives(self):
        """Per measure (value, grad_p, hess_p, grad_r, d2/dp dr); per coordinate the gradient
        and Hessian of phi (sympy, in p, r and the geometry)."""
        p, r = self.p, self.road
        out = []
        for m in self.measures:
            _, _, k, f0 = (sp.sympify(v) for v in m.constants)
            # a measure without stiffness or static force (an inertia, an actuator) never
            # carries a force through its curvature: its Hessian is not needed
            grad, hess = _hessian(m.value, p, k != 0 or f0 != 0)
            grad_r = [sp.diff(m.value, x) for x in r]
            cross = [[sp.diff(g, x) for x in r] for g in grad]
            out.append((sp.sympify(m.value), grad, _full(hess), grad_r, cross))
        phis = []
        for f in self.phi:
            grad, hess = _hessian(f, p)
            phis.append((grad, _full(hess)))
        return out, phis

    def _rest(self):
        return {**dict.fromkeys(self.p, 0), **dict.fromkeys(self.road, 0)}

    @cached_property
    def back(self):
        """Every placeholder of the kinematics in the parameters alone."""
        back = dict(self.kin.back)
        for _ in range(len(back) + 1):
            new = {k: sp.sympify(v).xreplace(back) for k, v in back.items()}
            if new == back:
                break
            back = new
        return back

    @cached_property
    def to_q(self):
        """The measured joints' variables as functions of the coordinates (see
        :func:`motovert.graph.planar_equations._to_q`)."""
        from motovert.graph.planar_equations import _to_q

        return _to_q(self)

    def restore(self, expr):
        """``expr`` with the geometric placeholders replaced by their parameters."""
        return sp.sympify(expr).xreplace(self.back)

    # -- the constants ----------------------------------------------------------------------
    def constants(self, sub):
        """(m, c, k, F0) of every measure, the geometry symbols' values and the measures'
        reference values, in the parameters with ``sub`` applied."""
        out = [v for m in self.measures for v in m.constants]
        out += [self.back.get(g, g) for g in self.geometry]
        out += [self.restore(m.ref) for m in self.measures]
        return [sp.sympify(v).xreplace(sub) if sub else sp.sympify(v) for v in out]

    def balanced(self, sub):
        """False: the planar static state is always found by Newton's method (from q = 0 it
        stops after one step where the preloads balance the reference)."""
        return False

    # -- symbolic at q = 0 --------------------------------------------------------------------
    @cached_property
    def _reference_parts(self):
        """(measure, a, s, H, Hqr) at q = 0 in the placeholders: rational expressions."""
        rest = self._rest()
        measures, phis = self.derivatives
        at = [[sp.sympify(x).xreplace(rest) for x in grad] for grad, _ in phis]
        T = inverse(sp.Matrix(at), self.tree_order) if self.n else sp.zeros(0, 0)
        phi_hess = [(k, sp.Matrix(h).xreplace(rest)) for k, (_, h) in enumerate(phis)]
        phi_hess = [(k, h) for k, h in phi_hess if not h.is_zero_matrix]
        parts = []
        for meas, (_, grad, hess, grad_r, cross) in zip(self.measures, measures, strict=True):
            lengths = {meas.square: meas.ref ** 2} if meas.square is not None else {}
            gp = sp.Matrix(grad).xreplace(rest).xreplace(lengths)
            a = T.T * gp
            H = sp.Matrix(hess).xreplace(rest).xreplace(lengths)
            for k, h in phi_hess:
                if a[k] != 0:
                    H -= a[k] * h
            H = T.T * H * T if not H.is_zero_matrix else H
            s = (sp.Matrix(1, self.n_road, grad_r).xreplace(rest).xreplace(lengths)
                 if self.n_road else None)
            Hqr = (T.T * sp.Matrix(self.n, self.n_road, [x for row in cross for x in row])
                   .xreplace(rest).xreplace(lengths)) if self.n_road else None
            parts.append((meas, a, s, H, Hqr))
        return parts

    def _assemble(self, static):
        n, nr, nf = self.n, self.n_road, self.n_force
        if static:
            column = [sp.Integer(0)] * n
            for meas, a, _, _, _ in self._reference_parts:
                f0 = sp.sympify(meas.constants[3])
                column = [x + f0 * ai for x, ai in zip(column, a, strict=True)]
            return {"static": sp.Matrix(n, 1, column)}
        M, C, K = sp.zeros(n, n), sp.zeros(n, n), sp.zeros(n, n)
        Er, Ev, Ef = sp.zeros(n, nr), sp.zeros(n, nr), sp.zeros(n, nf)
        for meas, a, s, H, Hqr in self._reference_parts:
            mi, c, k, f0 = (sp.sympify(v) for v in meas.constants)
            outer = a * a.T
            M += mi * outer
            C += c * outer
            K += k * outer - f0 * H
            if nr:
                Er += -k * a * s + f0 * Hqr
                Ev += -c * a * s
            if meas.force is not None:
                Ef[:, meas.force] += a
        return {"M": M, "C": C, "K": K, "E_road": Er, "E_road_vel": Ev, "E_force": Ef}

    def symbolic(self, sub, *, static=False):
        """``M, C, K, E_road, E_road_vel, E_force`` at q = 0 (sympy, in the parameters); with
        ``static`` the column ``-R`` at rest at q = 0 under ``static``, and the same in the
        placeholders under ``atoms`` (``back`` restores them)."""
        parts = self._assemble(static)
        out = {key: X.applyfunc(lambda e: self.restore(e).xreplace(sub) if sub
                                else self.restore(e)) for key, X in parts.items()}
        if static and not sub:
            out |= {"atoms": parts["static"], "back": self.back}
        return out

    # -- numeric at any state -----------------------------------------------------------------
    @cached_property
    def _functions(self):
        """The derivatives and the inverse map p = psi(q), lambdified once."""
        measures, phis = self.derivatives
        flat = []
        for value, grad, hess, grad_r, cross in measures:
            flat += [value, *grad, *[x for row in hess for x in row], *grad_r,
                     *[x for row in cross for x in row]]
        for grad, hess in phis:
            flat += [*grad, *[x for row in hess for x in row]]
        args = [*self.p, *self.road, *self.geometry]
        q = [sp.Symbol(self.kin.names[i]) for i in self.perm]
        inverse = [self.kin.psi.get(x, qx) for x, qx in zip(self.p, q, strict=True)]
        return (_flat(args, flat), _flat([*q, *self.geometry], inverse) if self.n else None)

    def numeric(self, constants, q, zero=()):
        """Matrices, static residual ``R`` and element forces at the static state ``q``,
        vectorised over parameter sets (see :meth:`LinearStructure.numeric`)."""
        n, nr, nf = self.n, self.n_road, self.n_force
        nm = len(self.measures)
        shape = np.broadcast_shapes(constants.shape[:-1], q.shape[:-1])
        cols = np.moveaxis(constants, -1, 0)
        consts = cols[:4 * nm].reshape((nm, 4) + cols.shape[1:])
        geo = list(cols[4 * nm:4 * nm + len(self.geometry)])
        refs = cols[4 * nm + len(self.geometry):]
        derivs, inverse = self._functions
        qs = list(np.moveaxis(np.broadcast_to(q, shape + (n,)), -1, 0))
        p = list(inverse(*qs, *geo)) if n else []
        flat = derivs(*p, *([0.0] * nr), *geo)
        width = 1 + n + n * n + nr + n * nr
        phi_at = nm * width  # the measures come first, then the joints' phi
        T = np.empty(shape + (n, n))
        phi_hess = []
        for k in range(n):
            base = phi_at + k * (n + n * n)
            T[..., k, :] = np.moveaxis(flat[base:base + n], 0, -1)
            phi_hess.append(np.moveaxis(flat[base + n:base + n + n * n], 0, -1)
                            .reshape(shape + (n, n)))
        T = np.linalg.inv(T)  # dp/dq
        # Each measure's terms are summed in the joint coordinates p and mapped to q once
        # per matrix (X_q = T^T X_p T), not once per measure: with a = T^T g, a a^T =
        # T^T g g^T T, and the curvature correction sum_k a_k Phi_k is sum_j g_j Psi_j with
        # Psi_j = sum_k T_jk Phi_k.  (Batched products of 4x4 matrices cost ~1 us per set
        # each: per measure they were most of the time of a batch.)
        psi = ((T @ np.stack(phi_hess, -3).reshape(shape + (n, n * n))).reshape(shape + (n,) * 3)
               if n else None)
        acc = {"M": np.zeros(shape + (n, n)), "C": np.zeros(shape + (n, n)),
               "K": np.zeros(shape + (n, n)), "E_road": np.zeros(shape + (n, nr)),
               "E_road_vel": np.zeros(shape + (n, nr)), "E_force": np.zeros(shape + (n, nf)),
               "R": np.zeros(shape + (n,))}
        forces = []
        for i, meas in enumerate(self.measures):
            block = flat[i * width:(i + 1) * width]
            value = block[0]
            g = np.moveaxis(block[1:1 + n], 0, -1)
            hess = np.moveaxis(block[1 + n:1 + n + n * n], 0, -1).reshape(shape + (n, n))
            s = np.moveaxis(block[1 + n + n * n:1 + n + n * n + nr], 0, -1)
            cross = np.moveaxis(block[1 + n + n * n + nr:], 0, -1).reshape(shape + (n, nr))
            mi, c, k, f0 = consts[i]
            f = f0 - k * (value - refs[i])
            forces.append(f)
            outer = g[..., :, None] * g[..., None, :]
            curvature = hess - (g[..., :, None, None] * psi).sum(axis=-3) if n else hess
            acc["M"] += _times(mi, outer)
            acc["C"] += _times(c, outer)
            acc["K"] += _times(k, outer) - _times(f, curvature)
            if nr:
                gs = g[..., :, None] * s[..., None, :]
                acc["E_road"] += _times(f, cross) - _times(k, gs)
                acc["E_road_vel"] -= _times(c, gs)
            if meas.force is not None:
                acc["E_force"][..., :, meas.force] += g
            acc["R"] -= _times1(f, g)
        Tt = np.swapaxes(T, -1, -2)
        out = {name: Tt @ acc[name] @ T for name in ("M", "C", "K")}
        out.update({name: Tt @ acc[name] for name in ("E_road", "E_road_vel", "E_force")})
        out["R"] = (Tt @ acc["R"][..., None])[..., 0]
        out["chord_forces"] = self._chord_forces(forces)
        out["branch_forces"] = self._branch_forces(forces, flat, width, shape)
        return out

    def _chord_forces(self, forces):
        """One static force per chord: its (last) measure's, e.g. a body's inertia torque."""
        by_edge = {}
        for meas, f in zip(self.measures, forces, strict=True):
            by_edge[meas.edge.name] = f if meas.label != "theta" or meas.edge.name not in \
                by_edge else by_edge[meas.edge.name]
        return [by_edge[name] for name in self.chord_names]

    def _branch_forces(self, forces, flat, width, shape):
        """A motion driver's reaction (the force it supplies to its head); 0 for joints."""
        n, nr = self.n, self.n_road
        reactions = {}
        for _j, driver in enumerate(self.drivers):
            r = self.road.index(sp.Symbol(driver.input))
            total = np.zeros(shape)
            for i, f in enumerate(forces):
                total = total - f * flat[i * width + 1 + n + n * n + r]
            reactions[driver.name] = total
        return [reactions.get(b, np.zeros(shape)) for b in self.branch_names] if nr else \
            [np.zeros(shape) for _ in self.branch_names]


def inverse(matrix, order):
    """The inverse of ``dphi/dp`` by substitution along the tree.

    A measured coordinate depends on its own joint variable and on those of the joints
    between it and the ground, so in tree ``order`` the matrix is lower triangular: each row
    of the inverse follows from the rows before it, without any simplification.  (Any other
    pattern is inverted over the expressions' fraction field.)
    """
    n = matrix.shape[0]
    rows = {}
    for k in order:
        others = [j for j in range(n) if j != k and matrix[k, j] != 0]
        if any(j not in rows for j in others):
            from sympy.polys.matrices import DomainMatrix

            return DomainMatrix.from_Matrix(matrix).to_field().inv().to_Matrix()
        row = [sp.Integer(int(i == k)) for i in range(n)]
        for j in others:
            row = [r - matrix[k, j] * t for r, t in zip(row, rows[j], strict=True)]
        rows[k] = [r / matrix[k, k] for r in row] if matrix[k, k] != 1 else row
    return sp.Matrix([rows[k] for k in range(n)])


def _flat(args, exprs):
    """``f(*values) -> ndarray (len(exprs), ...)``, lambdified once (with cse).

    Entries first: each is one contiguous block of the batch, as :meth:`numeric` reads
    them (stacked on the last axis, a batch's ~700 entries were a strided copy of the
    whole array, and then moved back).
    """
    raw = sp.lambdify(args, list(exprs), modules="numpy", cse=True)

    def evaluate(*values):
        shape = np.broadcast_shapes(*(np.shape(v) for v in values))
        out = np.empty((len(exprs),) + shape)
        for i, entry in enumerate(raw(*values)):
            out[i] = entry  # a constant entry is broadcast over the batch
        return out

    return evaluate


def _times(c, X):
    return c[..., None, None] * X if np.ndim(c) else c * X


def _times1(c, x):
    return c[..., None] * x if np.ndim(c) else c * x


class PlanarLinearModel(LinearModel):
    """The linearised planar equations (see :class:`~motovert.graph.LinearModel`).

    Outputs are linearised by complex-step differentiation of the exact output expressions
    (lambdified once): ``dy/dx = Im y(x + i h) / h`` with ``h = 1e-30`` has no subtractive
    cancellation, so the rows are exact to rounding (the expressions are analytic at any
    proper static state: lengths away from zero, levers away from vertical).
    """

    output_sources = False  # rows only from the expressions (complex steps)

    def output_function(self, exprs):
        s = self.eom.signals
        keys = ("q", "qd", "qdd", "road", "road_vel", "force")
        groups = [list(getattr(s, key)) for key in keys]
        params = list(self.eom.parameters)
        exprs = [sp.sympify(e) for e in exprs]
        args = [x for group in groups for x in group] + params
        fn = sp.lambdify(args, exprs, modules="numpy", cse=True) if exprs else None
        step = 1e-30

        def evaluate(numeric):
            shape = numeric.q_eq.shape[:-1]
            out = {key: np.zeros(shape + (len(exprs), len(g))) for key, g in zip(
                keys, groups, strict=True)}
            if fn is None:
                return out
            pvals = [np.asarray(numeric.values[p.name], dtype=float) for p in params]
            base = [list(np.moveaxis(numeric.q_eq, -1, 0))] + [
                [np.zeros(shape) for _ in g] for g in groups[1:]]
            for key, g, b in zip(keys, groups, range(len(keys)), strict=True):
                for j in range(len(g)):
                    point = [[v.astype(complex) for v in group] for group in base]
                    point[b][j] = point[b][j] + 1j * step
                    flat = [v for group in point for v in group]
                    with np.errstate(all="ignore"):
                        values = fn(*flat, *pvals)
                    for i, v in enumerate(values):
                        out[key][..., i, j] = np.imag(np.broadcast_to(v, shape)) / step
            return out

        return evaluate


class PlanarEquations(EquationsOfMotion):
    """Exact equations of motion of a planar graph; build with :func:`formulate_planar`.

    Besides the attributes of :class:`~motovert.graph.EquationsOfMotion`, ``position`` and
    ``angle`` give every node's pose in the coordinates.
    """

    def linearize(self):
        return PlanarLinearModel(self)

    def _rows(self):
        rows, sub = self._build("kinematics")["rows"], self.substitution
        if not sub:
            return rows
        return [(m, v.xreplace(sub), [x.xreplace(sub) for x in grad],
                 [x.xreplace(sub) for x in grad_r], g.xreplace(sub))
                for m, v, grad, grad_r, g in rows]

    @property
    def mass_matrix(self):
        """``M(q) = sum_k m_k (dm_k/dq)(dm_k/dq)^T`` over the inertia measures (sympy)."""
        n = len(self.coordinates)
        M = sp.zeros(n, n)
        for m, _, grad, _, _ in self._rows():
            mi = sp.sympify(m.constants[0]).xreplace(self.substitution)
            if mi != 0:
                a = sp.Matrix(grad)
                M += mi * a * a.T
        return M

    @property
    def forcing(self):
        """``f(q, q', inputs)`` of ``M(q) q'' = f``: the measures' forces without the
        inertia of the accelerations, ``sum_k g_k(q'' = 0) dm_k/dq``."""
        zero = dict.fromkeys(self.signals.qdd, 0)
        n = len(self.coordinates)
        f = [sp.Integer(0)] * n
        for _, _, grad, _, g in self._rows():
            g0 = g.xreplace(zero)
            f = [fi + g0 * gi if gi != 0 else fi for fi, gi in zip(f, grad, strict=True)]
        return sp.Matrix(n, 1, f)

    # -- printing in the branch form: compact, in the joint variables ------------------------
    def _measure_symbol(self, m):
        return sp.Symbol(f"{m.label}_{m.edge.name}")

    def measures(self):
        """Every chord's measure (a length, a height difference, a CG coordinate) as an
        expression of the joint variables: ``{symbol: expression}``."""
        back, sub = self.structure.back, self.substitution
        return {self._measure_symbol(m): sp.sympify(m.value).xreplace(back).xreplace(sub)
                for m in self.structure.measures}

    def joint_variables(self):
        """The joint variables of the measured joints in closed form of the coordinates."""
        back = self.structure.back
        return {p: e.xreplace(back) for p, e in self.structure.kin.psi.items()}

    def equations(self):
        """The equations of motion in the branch (virtual-work) form, one per coordinate:
        ``sum_k g_k dm_k/dq_i = 0`` with the measures' forces ``g_k`` (their terminal
        equations in :meth:`compact_terminal_equations`)."""
        out = []
        for i, q in enumerate(self.signals.q):
            terms = [sp.Symbol(f"g_{m.label}_{m.edge.name}") *
                     sp.Derivative(sp.Function(str(self._measure_symbol(m)))(q), q)
                     for m, _, grad, _, _ in self._rows() if grad[i] != 0]
            out.append(sp.Eq(sp.Add(*terms), 0, evaluate=False))
        return out

    def compact_terminal_equations(self):
        """``g_k = F0 - k (m - m_ref) - c m' - m m'' (+ u)`` of every measure."""
        out = {}
        for m in self.structure.measures:
            x = self._measure_symbol(m)
            mi, c, k, f0 = (sp.sympify(v).xreplace(self.substitution) for v in m.constants)
            ref = sp.sympify(m.ref).xreplace(self.structure.back)
            g = f0 - k * (x - ref) - c * sp.Symbol(f"{x}_dot") - mi * sp.Symbol(f"{x}_ddot")
            if m.force is not None:
                g += self.signals.force[m.force]
            out[f"{m.edge.name}:{m.label}"] = sp.Eq(sp.Symbol(f"g_{x}"), g, evaluate=False)
        return out

    def latex(self):
        return " \\\\\n".join(sp.latex(eq) for eq in self.equations())

    def summary(self):
        """Tree, circuit matrix, joint variables, measures, terminal equations, the EOM."""
        tr = self.tree
        B = tr.circuit_matrix()
        lines = [str(tr), "", "circuit matrix B (chord poses = B branch poses, x, z, theta "
                 "alike):", "  " + " ".join(tr.branch_names)]
        lines += [f"  {c.name}: {' '.join(str(v) for v in row)}"
                  for c, row in zip(tr.chords, B, strict=True)]
        lines += ["", "joint variables of the measured joints:"]
        lines += [f"  {p} = {e}" for p, e in self.joint_variables().items()]
        lines += ["", "measures of the chords:"]
        lines += [f"  {k} = {v}" for k, v in self.measures().items()]
        lines += ["", "terminal equations:"]
        lines += [f"  {eq.lhs} = {eq.rhs}" for eq in self.compact_terminal_equations().values()]
        lines += ["", str(self)]
        return "\n".join(lines)

    def summary_latex(self):
        terminal = " \\\\\n".join(sp.latex(eq) for eq in
                                     self.compact_terminal_equations().values())
        return "\n\n".join([self.tree.to_latex(), terminal, self.latex()])

    def __str__(self):
        lines = [f"equations of motion of {self.graph.name or 'the graph'} (coordinates "
                 f"{', '.join(self.coordinates)}), branch form:"]
        lines += [f"  {eq.lhs} = 0" for eq in self.equations()]
        return "\n".join(lines)

    def _pose(self, key):
        parts, sub = self._build("kinematics")[key], self.substitution
        return {k: v.xreplace(sub) for k, v in parts.items()} if sub else dict(parts)

    @property
    def position(self):
        """Every node's position ``(X, Z)`` [m] in ground axes, in the coordinates."""
        return self._pose("position")

    @property
    def angle(self):
        """Every node's angle [rad], in the coordinates."""
        return self._pose("angle")


def formulate_planar(graph, tree=None, coordinate_order=None):
    """Generate the exact equations of motion of a :class:`PlanarGraph` (see the module doc).

    Called by :func:`motovert.graph.formulate` for planar graphs.
    """
    tr = graph.tree(tree)
    names = joint_coordinates(tr.branches)
    if len(set(names)) != len(names):
        raise GraphError(f"two coordinates share a name: {names}")
    names = _order(names, coordinate_order)
    road_names = [b.input for b in tr.branches if isinstance(b, PlanarMotionDriver)]
    force_names = [c.input for c in tr.chords
                   if isinstance(c, (PlanarForceDriver, LineForce)) and c.input]
    everything = road_names + force_names
    dupes = sorted({n for n in everything if everything.count(n) > 1} | (set(everything)
                                                                          & set(names)))
    if dupes:
        raise GraphError(f"input names must be unique and differ from coordinates: {dupes}")
    signals = _signals(names, road_names, force_names)
    kin = planar_kinematics(graph, tr, road_names, force_names)
    structure = PlanarStructure(kin, names, road_names, force_names, tr)
    _check_no_clash(structure, signals)

    @cache
    def plain():
        return _timed_symbols(names, road_names, force_names)

    @cache
    def build(stage):
        from motovert.graph.planar_equations import planar_equations, planar_outputs

        if stage == "kinematics":
            return planar_outputs(structure, signals)
        return planar_equations(structure, signals, build("kinematics"))

    return PlanarEquations(graph, tr, names, signals, plain, structure, build)
