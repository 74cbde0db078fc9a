"""The exact nonlinear equations of a planar graph in its coordinates (for printing, outputs
and the nonlinear simulation).

The joint variables are replaced by their closed forms ``p = psi(q)``
(:mod:`motovert.graph.planar_kinematics`), so every measure is an explicit function of the
coordinates and the road inputs; its rates follow by the chain rule on plain symbols (no
differentiation in time): ``m' = dm/dq q' + dm/dr r'`` and, for the inertias,
``m'' = dm/dq q'' + q'^T d2m/dq2 q'``.
"""

import sympy as sp

__all__ = ["planar_outputs", "planar_equations"]


def _to_q(structure):
    return dict(structure.kin.psi)


def planar_outputs(structure, signals):
    """Every edge's across and through variable, every node's height, position and angle,
    in plain symbols of the coordinates, inputs and their rates."""
    kin, sub = structure.kin, _to_q(structure)
    q, qd, qdd = signals.q, signals.qd, signals.qdd
    road, road_vel = signals.road, signals.road_vel
    force = signals.force
    across, through, rows = {}, {}, []
    for m in structure.measures:
        value = sp.sympify(m.value).xreplace(sub)
        grad = [sp.diff(value, x) for x in q]
        grad_r = [sp.diff(value, x) for x in road]
        rate = sp.Add(*[g * v for g, v in zip(grad, qd, strict=True)],
                      *[g * v for g, v in zip(grad_r, road_vel, strict=True)])
        mi, c, k, f0 = (sp.sympify(v) for v in m.constants)
        g = f0 - k * (value - m.ref) - c * rate
        if mi != 0:
            accel = sp.Add(*[gi * a for gi, a in zip(grad, qdd, strict=True)])
            accel += sp.Add(*[sp.diff(grad[i], q[j]) * qd[i] * qd[j]
                              for i in range(len(q)) for j in range(len(q))])
            g -= mi * accel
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
            across[name] = _joint_variable(structure, name, x.xreplace(sub))
    rest = {**dict.fromkeys(structure.p, 0), **dict.fromkeys(structure.road, 0)}
    position = {n: x.xreplace(sub) for n, x in kin.position.items()}
    height = {n: x[1] - x[1].xreplace(rest) for n, x in kin.position.items()}
    height = {n: h.xreplace(sub) for n, h in height.items()}
    back = structure.back

    def restore(d):
        return {k: sp.sympify(v).xreplace(back) for k, v in d.items()}

    rows = [(m, value.xreplace(back), [x.xreplace(back) for x in grad],
             [x.xreplace(back) for x in grad_r], g.xreplace(back))
            for m, value, grad, grad_r, g in rows]
    return {"across": restore(across), "through": restore(through), "height": restore(height),
            "position": restore(position),
            "angle": restore({n: a.xreplace(sub) for n, a in kin.angle.items()}), "rows": rows}


def _joint_variable(structure, name, pose):
    """A branch's across variable as one scalar: a pin's rotation or a slider's slide, else
    the vertical component of its pose (a rigid arm's, a floating joint's, a road's)."""
    variable = structure.kin.variables.get(name)
    if isinstance(variable, sp.Basic):
        return variable.xreplace(_to_q(structure))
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
