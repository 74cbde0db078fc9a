"""The assembled linear matrices against the Jacobians of the full nonlinear equations.

``LinearModel`` assembles ``M, C, K`` and the input maps from the elements' terminal
constants through the circuit map (``motovert.graph.assembly``), symbolically at the
reference configuration and numerically at the (possibly Newton-solved) static
equilibrium.  The oracle here is the other route through the engine: the exact residuals
``R(q'', q', q, inputs)`` of ``formulate`` (built element by element with the rigid arms'
sin and cos), differentiated by sympy.  The symbolic identities are decided by expand and
cancel (deterministic, no simplify); the numeric ones at round-off.
"""

import numpy as np
import pytest
import sympy as sp

from motovert.graph import (
    Body,
    Damper,
    ForceDriver,
    LinearGraph,
    Mass,
    MotionDriver,
    RigidArm,
    SpringDamper,
    Tire,
    formulate,
    lambdify_array,
    solve_preloads,
)
from motovert.models import get_model

S = sp.Symbol
G = S("g")
KEYS = ("M", "C", "K", "E_road", "E_road_vel", "E_force")


def _exact(matrix):
    return matrix.applyfunc(lambda e: sp.cancel(sp.expand(e)))


def _full_jacobians(eom, point=None):
    """The six matrices as Jacobians of the full residuals at rest at ``point`` (default 0)."""
    s = eom.signals
    rest = {**dict.fromkeys([*s.qd, *s.qdd, *s.inputs], 0),
            **(point if point is not None else dict.fromkeys(s.q, 0))}
    R = eom.residuals

    def jac(wrt, sign):
        if not wrt:
            return sp.zeros(len(s.q), 0)
        return (sign * R.jacobian(wrt)).xreplace(rest)

    return {"M": jac(s.qdd, 1), "C": jac(s.qd, 1), "K": jac(s.q, 1), "E_road": jac(s.road, -1),
            "E_road_vel": jac(s.road_vel, -1), "E_force": jac(s.force, -1)}


def pitch_graph():
    """A body on two raised, off-centre arms (z0 != 0), a wheel below each on tyres, an arm
    driven by an actuator, preloads left as symbols; and a chord damper between the
    points (a chord across two arms)."""
    g = LinearGraph("Q", nodes=["E", "F", "R", "WF", "WR", "HF", "HR"])
    g.add(MotionDriver("NF", "Q", "HF", input="r_f"))
    g.add(MotionDriver("NR", "Q", "HR", input="r_r"))
    g.add(Body("B", "Q", "E", m=S("m"), I=S("I"), coordinate="z", angle="theta"))
    g.add(Mass("MF", "Q", "WF", m=S("m_f"), coordinate="z_f"))
    g.add(Mass("MR", "Q", "WR", m=S("m_r"), coordinate="z_r"))
    g.add(RigidArm("TF", "E", "F", body="B", r0=(S("a"), S("h_f"))))
    g.add(RigidArm("TR", "E", "R", body="B", r0=(-S("b"), -S("h_r"))))
    g.add(SpringDamper("KF", "WF", "F", k=S("k_f"), c=S("c_f"), preload=S("F_f")))
    g.add(SpringDamper("KR", "R", "WR", k=S("k_r"), c=S("c_r"), preload=-S("F_r")))
    g.add(Tire("TYF", "HF", "WF", k=S("kt_f"), c=S("ct_f"), preload=S("P_f")))
    g.add(Tire("TYR", "HR", "WR", k=S("kt_r"), preload=S("P_r")))
    g.add(Damper("D", "R", "F", c=S("c_p")))
    g.add(ForceDriver("W", "Q", "E", value=-S("m") * G))
    g.add(ForceDriver("WWF", "Q", "WF", value=-S("m_f") * G))
    g.add(ForceDriver("WWR", "Q", "WR", value=-S("m_r") * G))
    g.add(ForceDriver("U", "WF", "F", input="u"))
    return g, [S("F_f"), S("F_r"), S("P_f"), S("P_r")]


def _cases():
    graph, preloads = pitch_graph()
    raw = formulate(graph)
    yield "pitch, raw preloads", raw
    yield "pitch, balanced", raw.substitute(solve_preloads(raw, preloads))
    for name in ("motorcycle", "quarter_car", "half_car"):
        model = get_model(name)
        yield f"{name}, raw", model.raw_eom
        yield f"{name}, balanced", model.eom


@pytest.mark.parametrize("label,eom", list(_cases()), ids=lambda x: x if isinstance(x, str)
                         else "")
def test_assembled_matrices_equal_jacobians_of_the_full_equations(label, eom):
    linear = eom.linearize()
    full = _full_jacobians(eom)
    for key in KEYS:
        assembled = getattr(linear, key)
        assert assembled.shape == full[key].shape, (label, key)
        assert _exact(assembled - full[key]).is_zero_matrix, (label, key)
    s = eom.signals
    at_rest = eom.residuals.xreplace({**dict.fromkeys([*s.q, *s.qd, *s.qdd, *s.inputs], 0)})
    assert _exact(linear.static_residual + at_rest).is_zero_matrix, label
    # the parameters are those of the full equations (and of the through variables)
    known = {*s.q, *s.qd, *s.qdd, *s.inputs}
    free = set().union(*(r.free_symbols for r in eom.residuals))
    free |= {x for g in eom.through.values() for x in g.free_symbols}
    assert set(eom.parameters) == free - known, label


def test_balanced_pitch_graph_is_at_equilibrium_and_has_geometric_stiffness():
    """With the preloads solved, q = 0 is the equilibrium, and the raised arms make K_tt
    differ from the sum of k x0^2 by the preloads times the arm heights."""
    graph, preloads = pitch_graph()
    raw = formulate(graph)
    linear = raw.substitute(solve_preloads(raw, preloads)).linearize()
    assert linear.static_residual.is_zero_matrix
    K_tt = linear.K[1, 1]
    assert sp.expand(K_tt - S("k_f") * S("a") ** 2 - S("k_r") * S("b") ** 2) != 0


VALUES = {"m": 180.0, "I": 40.0, "m_f": 12.0, "m_r": 15.0, "a": 0.7, "b": 0.75, "h_f": 0.12,
          "h_r": 0.08, "k_f": 2.2e4, "k_r": 2.8e4, "c_f": 1.2e3, "c_r": 1.5e3, "kt_f": 1.8e5,
          "ct_f": 150.0, "kt_r": 2.0e5, "c_p": 90.0, "F_f": 600.0, "F_r": 300.0, "P_f": 900.0,
          "P_r": 1100.0, "g": 9.80665}


def test_numeric_assembly_at_a_newton_equilibrium_equals_the_full_jacobians():
    """Preloads that do not balance the weights: Newton moves the equilibrium to a pitched
    state (theta_eq ~ 1e-2 rad), where the arms' sin/cos make every matrix differ from the
    reference one.  Assembled numbers against the lambdified Jacobians of the full residuals
    at that state: equal to 1e-9 relative (round-off of sums of ~1e5 N/m terms)."""
    graph, _ = pitch_graph()
    eom = formulate(graph)
    linear = eom.linearize()
    num = linear.evaluate(VALUES)
    s = eom.signals
    theta = num.q_eq[eom.coordinates.index("theta")]
    assert abs(theta) > 1e-3  # a genuinely pitched equilibrium
    point = {q: sp.Float(v, 30) for q, v in zip(s.q, num.q_eq, strict=True)}
    # the equilibrium is one: the full residual vanishes there
    rest = {**dict.fromkeys([*s.qd, *s.qdd, *s.inputs], 0), **point}
    values = {S(k): v for k, v in VALUES.items()}
    residual = np.array(eom.residuals.xreplace(rest).xreplace(values).evalf(), dtype=float)
    np.testing.assert_allclose(residual[:, 0], 0, atol=1e-8)
    full = _full_jacobians(eom, point)
    for key in KEYS:
        expected = np.array(full[key].xreplace(values).evalf(), dtype=float)
        np.testing.assert_allclose(getattr(num, key), expected, rtol=1e-9,
                                   atol=1e-9 * np.abs(expected).max(), err_msg=key)
    # static through variables at the equilibrium
    for name, expr in eom.through.items():
        expected = float(sp.sympify(sp.sympify(expr).xreplace(rest)).xreplace(values))
        np.testing.assert_allclose(num.static_forces[name], expected, rtol=1e-9, atol=1e-6,
                                   err_msg=name)


def test_numeric_batch_equals_one_set_at_a_time():
    """Vectorised over parameter sets (and pitched equilibria): each set's matrices equal
    its own single evaluation to round-off (1e-12 relative)."""
    graph, _ = pitch_graph()
    linear = formulate(graph).linearize()
    heights = np.array([0.0, 0.05, 0.12, 0.2])
    batch = linear.evaluate({**VALUES, "h_f": heights})
    for i, h in enumerate(heights):
        one = linear.evaluate({**VALUES, "h_f": h})
        for key in (*KEYS, "q_eq"):
            np.testing.assert_allclose(getattr(batch, key)[i], getattr(one, key),
                                       rtol=1e-12, atol=1e-9, err_msg=key)


def test_lambdify_array_still_broadcasts_constants():
    x = S("x")
    f = lambdify_array([x], sp.Matrix([[x, 1]]))
    assert f(np.array([1.0, 2.0])).shape == (2, 1, 2)


def _compare_output_routes(linear, exprs, values):
    """Structure route (edges' across/through, heights, signals) against the symbolic
    Jacobians of the same expressions: both evaluate the same derivatives, so they agree
    to round-off (1e-12 relative to the largest entry)."""
    numeric = linear.evaluate(values)
    fast = linear.output_function(exprs)(numeric)
    slow = linear._symbolic_output_function(exprs)(numeric)
    for key in fast:
        scale = max(1.0, np.abs(slow[key]).max(initial=0))
        np.testing.assert_allclose(fast[key], slow[key], rtol=0, atol=1e-12 * scale,
                                   err_msg=key)


def test_output_rows_from_the_structure_equal_symbolic_jacobians_at_a_pitched_equilibrium():
    graph, _ = pitch_graph()
    eom = formulate(graph)
    exprs = [*eom.across.values(), *eom.through.values(), *eom.height.values(),
             *eom.signals.q, *eom.signals.qdd, *eom.signals.force,
             S("z") + 2 * S("theta_dot")]  # the last one takes the symbolic route
    _compare_output_routes(eom.linearize(), exprs, VALUES)


@pytest.mark.parametrize("name", ["motorcycle", "quarter_car", "half_car"])
def test_model_output_maps_equal_symbolic_jacobians(name):
    model = get_model(name)
    exprs = [o.expr for o in model.outputs.values()]
    _compare_output_routes(model.linear, exprs, model.values())


def _vertical_models():
    from pathlib import Path

    from motovert.models import MODELS

    for name in MODELS:
        model = get_model(name)
        if not getattr(model.graph, "planar", False):
            yield name, model
    yield "bounce_pitch.toml", get_model(Path(__file__).parent / "data" / "bounce_pitch.toml")


@pytest.mark.parametrize("label,model", list(_vertical_models()),
                         ids=lambda x: x if isinstance(x, str) else "")
def test_output_rows_from_the_structure_equal_the_full_formulation_symbolically(label, model):
    """Every edge's across and through variable and every node's height: the rows assembled
    from the structure (``output_rows``, no expression built) against the symbolic
    Jacobians of the exact expressions of ``formulate`` (``output``), decided by expand and
    cancel; and each model output that names a source uses exactly those rows."""
    linear, eom = model.linear, model.eom
    cases = [("across", n) for n in eom.across] + [("through", n) for n in eom.through]
    cases += [("height", n) for n in eom.height]
    for kind, name in cases:
        assembled = linear.output_rows(kind, name)
        full = linear.output(getattr(eom, kind)[name])
        for key, row in full.items():
            assert assembled[key].shape == row.shape, (label, kind, name, key)
            assert _exact(assembled[key] - row).is_zero_matrix, (label, kind, name, key)
    for output in model.outputs.values():
        if output.source is not None:
            assert output.expr == getattr(eom, output.source[0])[output.source[1]]
