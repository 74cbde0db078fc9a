"""The exact nonlinear equations of a planar graph in its coordinates (for printing, outputs
and the nonlinear simulation).

The joint variables are replaced by their closed forms ``p = psi(q)``
(:mod:`motovert.graph.planar_kinematics`), so every measure is an explicit function of the
coordinates and the road inputs; its rates follow by the chain rule on plain symbols (no
differentiation in time): ``m' = dm/dq q' + dm/dr r'`` and, for the inertias,
``m'' = dm/dq q'' + q'^T d2m/dq2 q'``.
"""

import sympy as sp

__all__ = ["planar_outputs", "planar_equations", "node_accelerations"]


def _to_q(structure):
    """Each measured joint's variable as an implemented function of the coordinates (and
    the geometry it needs): ``s_Jf -> s_Jf(z_s, theta, z_uf, ...)``.  Expressions then hold
    one call where the closed form would be copied into every term (the trees stay small,
    lambdify and cse stay fast); numerically the call is the closed form (it also takes
    complex arguments, for complex-step derivatives)."""
    from sympy.utilities.lambdify import implemented_function

    out = {}
    for p, closed in structure.kin.psi.items():
        closed = sp.sympify(closed).xreplace(structure.back)
        args = sorted(closed.free_symbols, key=lambda x: x.name)
        numeric = sp.lambdify(args, closed, modules="numpy")
        out[p] = implemented_function(str(p), numeric)(*args)
    return out


def _jacobian_maps(structure):
    """``T = (dphi/dp)^-1`` and the non-zero Hessians of phi, in the joint variables."""
    from motovert.graph.planar_formulation import _full, _hessian, inverse

    p, n = structure.p, structure.n
    J = sp.Matrix(n, n, lambda i, j: sp.diff(structure.phi[i], p[j]))
    T = inverse(J, structure.tree_order) if n else sp.zeros(0, 0)
    hessians = []
    for k, f in enumerate(structure.phi):
        if structure.kin.psi.get(p[k]) is not None:
            hessians.append((k, sp.Matrix(_full(_hessian(f, p)[1]))))
    return T, hessians


def _acceleration(grad, upper, T, phi_hessians, qd, qdd):
    """``m'' = dm/dq q'' + q'^T d2m/dq2 q'`` of a measure m of the joint variables, from its
    gradient ``grad`` in q and the upper triangle ``upper`` of its Hessian in the joint
    variables: ``d2m/dq2 = T^T (d2m/dp2 - sum_k m_q_k d2phi_k/dp2) T`` (the implicit-function
    rule, nothing differentiated through the closed forms)."""
    from motovert.graph.planar_formulation import _full

    H = sp.Matrix(_full(upper)) if grad else sp.zeros(0, 0)
    for j, h in phi_hessians:
        if grad[j] != 0:
            H -= grad[j] * h
    H = T.T * H * T
    qdv = sp.Matrix(qd)
    return sp.Add(*[g * a for g, a in zip(grad, qdd, strict=True)]) + (qdv.T * H * qdv)[0, 0]


def planar_outputs(structure, signals):
    """Every edge's across and through variable, every node's height, position and angle,
    in plain symbols of the coordinates, inputs and their rates.

    Gradients and Hessians in q come from those in the joint variables by the implicit-
    function rule (see :mod:`motovert.graph.planar_kinematics`); the closed forms
    ``p = psi(q)`` are put in last, so nothing is differentiated through them.
    """
    from motovert.graph.planar_formulation import _hessian

    kin, sub = structure.kin, structure.to_q
    p, n = structure.p, structure.n
    qd, qdd = signals.qd, signals.qdd
    road, road_vel = signals.road, signals.road_vel
    force = signals.force
    T, phi_hessians = _jacobian_maps(structure)
    measures, _ = structure.derivatives
    across, through, rows = {}, {}, []
    for m, (value, grad_p, _, grad_r, _) in zip(structure.measures, measures, strict=True):
        grad = list(T.T * sp.Matrix(grad_p)) if n else []
        rate = sp.Add(*[g * v for g, v in zip(grad, qd, strict=True)],
                      *[g * v for g, v in zip(grad_r, road_vel, strict=True)])
        mi, c, k, f0 = (sp.sympify(v) for v in m.constants)
        g = f0 - k * (value - m.ref) - c * rate
        if mi != 0:
            g -= mi * _acceleration(grad, _hessian(value, p)[1], T, phi_hessians, qd, qdd)
        if m.force is not None:
            g += force[m.force]
        rows.append((m, value, grad, grad_r, g))
        if m.label in ("length", "z") or m.edge.name not in across:
            across[m.edge.name] = value - m.ref
            through[m.edge.name] = g
    for driver in structure.drivers:
        r = road.index(sp.Symbol(driver.input))
        through[driver.name] = -sp.Add(*[g * grad_r[r] for _, _, _, grad_r, g in rows])
    for name, x in kin.branch_across.items():
        if name not in across:
            across[name] = _joint_variable(structure, name, x)
    rest = {**dict.fromkeys(structure.p, 0), **dict.fromkeys(structure.road, 0)}
    height = {n_: x[1] - x[1].xreplace(rest) for n_, x in kin.position.items()}

    def restore(d):
        return {k_: sp.sympify(v).xreplace(sub).xreplace(structure.back) for k_, v in d.items()}

    rows = [(m, value.xreplace(sub).xreplace(structure.back),
             [x.xreplace(sub).xreplace(structure.back) for x in grad],
             [x.xreplace(sub).xreplace(structure.back) for x in grad_r],
             g.xreplace(sub).xreplace(structure.back))
            for m, value, grad, grad_r, g in rows]
    return {"across": restore(across), "through": restore(through), "height": restore(height),
            "position": restore(kin.position), "angle": restore(kin.angle), "rows": rows}


def _joint_variable(structure, name, pose):
    """A branch's across variable as one scalar: a pin's rotation or a slider's slide, else
    the vertical component of its pose (a rigid arm's, a floating joint's, a road's)."""
    variable = structure.kin.variables.get(name)
    if isinstance(variable, sp.Basic):
        return variable
    return pose[1]


def planar_equations(structure, signals, kinematics):
    """The residuals ``R = -sum g_k dm_k/dq`` and the terminal equations."""
    n = len(signals.q)
    residual = [sp.Integer(0)] * n
    terminal = {}
    for m, _, grad, _, g in kinematics["rows"]:
        for i in range(n):
            if grad[i] != 0:
                residual[i] -= g * grad[i]
        key = m.edge.name if m.label in ("length", "z") else f"{m.edge.name}:{m.label}"
        terminal[key] = sp.Eq(sp.Symbol(f"g_{key}"), g, evaluate=False)
    for name, x in kinematics["across"].items():
        if name in structure.branch_names:
            terminal[name] = sp.Eq(sp.Symbol(f"x_{name}"), x, evaluate=False)
    return {"residuals": sp.Matrix(n, 1, residual), "terminal_equations": terminal}


def node_accelerations(structure, signals, node):
    """The exact vertical and angular accelerations of a node, in plain signal symbols.

    ``(z'', theta'')`` [m/s^2, rad/s^2] of ``node`` by the implicit-function rule of the
    measures (gradient ``T^T dm/dp`` and Hessian ``T^T (d2m/dp2 - sum_k m_q_k
    d2phi_k/dp2) T`` in the coordinates), so nothing is differentiated through the closed
    forms ``p = psi(q)``: ``m'' = dm/dq q'' + q'^T d2m/dq2 q'``.  The node must move with
    the joints alone (a body's centre), not with a road input.
    """
    from motovert.errors import GraphError
    from motovert.graph.planar_formulation import _hessian

    kin, p = structure.kin, structure.p
    T, phi_hessians = _jacobian_maps(structure)
    out = []
    for expr in (kin.position[node][1], kin.angle[node]):
        expr = sp.sympify(expr)
        if expr.free_symbols & set(structure.road):
            raise GraphError(f"node {node!r} moves with a road input: its acceleration "
                             "needs the road's, which is not a signal")
        grad_p, upper = _hessian(expr, p)
        grad = list(T.T * sp.Matrix(grad_p)) if structure.n else []
        acc = _acceleration(grad, upper, T, phi_hessians, signals.qd, signals.qdd)
        out.append(acc.xreplace(structure.to_q).xreplace(structure.back))
    return tuple(out)
