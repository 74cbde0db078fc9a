"""The linear-graph engine against independent derivations.

The oracle is ``tests/references/lagrangian.py``: Lagrange's equations derived with
``sympy.physics.mechanics`` (``LagrangesMethod``), sharing no code with the engine.  Linear
matrices are compared symbolically as exact identities (expand and cancel:
``engine - reference == zeros``); numeric checks state their tolerance and why.
"""

import numpy as np
import pytest
import scipy.linalg
import scipy.optimize
import sympy as sp
from references import lagrangian as ref
from sympy.physics.mechanics import dynamicsymbols
from sympy.physics.vector import ReferenceFrame

from motovert.graph import (
    Body,
    Damper,
    ForceDriver,
    LinearGraph,
    Mass,
    MotionDriver,
    RigidArm,
    Spring,
    SpringDamper,
    formulate,
    solve_preloads,
)
from motovert.models import get_model
from motovert.models.motorcycle import PRELOADS as MOTO_PRELOADS
from motovert.models.motorcycle import motorcycle_graph
from motovert.models.quarter_car import PRELOADS as QC_PRELOADS
from motovert.models.quarter_car import quarter_car_graph

S = sp.Symbol
G = S("g")
KEYS = ("M", "C", "K", "E_road", "E_road_vel", "E_force")
T = dynamicsymbols._t


def _exact(expr):
    """Decide a polynomial/rational identity deterministically: expand and cancel.

    (``sympy.simplify`` may call multivariate factorisation, whose random evaluation
    points can, rarely, take minutes; these identities need no trigonometric rewriting.)
    """
    if isinstance(expr, sp.MatrixBase):
        return expr.applyfunc(lambda e: sp.cancel(sp.expand(e)))
    return sp.cancel(sp.expand(expr))


def assert_same_linear(linear, reference):
    """Every matrix of a LinearModel equals the reference's, symbolically."""
    for key in KEYS:
        engine, expected = getattr(linear, key), reference[key]
        assert engine.shape == expected.shape, key
        assert _exact(engine - expected) == sp.zeros(*expected.shape), key


def balanced(graph, preloads, **kwargs):
    """Formulate, solve the preloads for static balance at q = 0, linearise."""
    eom = formulate(graph, **kwargs)
    return eom.substitute(solve_preloads(eom, preloads)).linearize()


# --------------------------------------------------------------------------------------------
# Graphs built here, for systems the model zoo does not have
# --------------------------------------------------------------------------------------------


def single_mass_graph():
    """Mass m on a spring-damper (k, c) to a moving base r, weight m g, force u up on the mass.

    Returns the graph and its preload symbol.
    """
    m, k, c, F = S("m"), S("k"), S("c"), S("F")
    graph = LinearGraph("Q", nodes=["A", "R"], name="single_mass")
    graph.add(MotionDriver("N", "Q", "R", input="r"))
    graph.add(SpringDamper("K", "R", "A", k=k, c=c, preload=F))
    graph.add(Mass("M", "Q", "A", m=m, coordinate="z"))
    graph.add(ForceDriver("W", "Q", "A", value=-m * G))
    graph.add(ForceDriver("U", "Q", "A", input="u"))
    return graph, [F]


def chain_graph(n):
    """road r -(k_1, c_1)- m_1 -(k_2, c_2)- ... - m_n, weights, force u_i up on mass i."""
    graph = LinearGraph("Q", nodes=["R", *(f"A{i}" for i in range(1, n + 1))], name="chain")
    graph.add(MotionDriver("N", "Q", "R", input="r"))
    below, preloads = "R", []
    for i in range(1, n + 1):
        m, F = S(f"m_{i}"), S(f"F_{i}")
        graph.add(Mass(f"M{i}", "Q", f"A{i}", m=m, coordinate=f"z_{i}"))
        graph.add(SpringDamper(f"K{i}", below, f"A{i}", k=S(f"k_{i}"), c=S(f"c_{i}"), preload=F))
        graph.add(ForceDriver(f"W{i}", "Q", f"A{i}", value=-m * G))
        graph.add(ForceDriver(f"U{i}", "Q", f"A{i}", input=f"u_{i}"))
        below = f"A{i}"
        preloads.append(F)
    return graph, preloads


def own_motorcycle_graph():
    """The 4-DOF motorcycle built independently of the zoo: other node names and edge order,
    tyres as a separate Spring and Damper, actuators pushing body and wheel apart."""
    p = {name: S(name) for name in ref.MOTORCYCLE_PARAMS}
    P = sp.symbols("P_tf P_tr P_sf P_sr")
    graph = LinearGraph("ground", nodes=["road_f", "road_r", "wheel_f", "wheel_r", "cg",
                                         "fork_top", "shock_top"], name="own_motorcycle")
    graph.add(Spring("tyre_f", "road_f", "wheel_f", k=p["k_tf"], preload=P[0]))
    graph.add(Damper("tyre_f_damping", "road_f", "wheel_f", c=p["c_tf"]))
    graph.add(Spring("tyre_r", "road_r", "wheel_r", k=p["k_tr"], preload=P[1]))
    graph.add(Damper("tyre_r_damping", "road_r", "wheel_r", c=p["c_tr"]))
    graph.add(SpringDamper("fork", "wheel_f", "fork_top", k=p["k_sf"], c=p["c_sf"],
                           preload=P[2]))
    graph.add(SpringDamper("shock", "wheel_r", "shock_top", k=p["k_sr"], c=p["c_sr"],
                           preload=P[3]))
    graph.add(ForceDriver("act_f", "wheel_f", "fork_top", input="u_f"))
    graph.add(ForceDriver("act_r", "wheel_r", "shock_top", input="u_r"))
    graph.add(RigidArm("arm_f", "cg", "fork_top", body="frame", r0=(p["a"], 0)))
    graph.add(RigidArm("arm_r", "cg", "shock_top", body="frame", r0=(-p["b"], 0)))
    graph.add(Mass("wheel_f_mass", "ground", "wheel_f", m=p["m_uf"], coordinate="z_uf"))
    graph.add(Mass("wheel_r_mass", "ground", "wheel_r", m=p["m_ur"], coordinate="z_ur"))
    graph.add(Body("frame", "ground", "cg", m=p["m_s"], I=p["I_y"], coordinate="z_s",
                   angle="theta"))
    for node, mass in (("cg", "m_s"), ("wheel_f", "m_uf"), ("wheel_r", "m_ur")):
        graph.add(ForceDriver(f"weight_{node}", "ground", node, value=-p[mass] * G))
    graph.add(MotionDriver("road_front", "ground", "road_f", input="r_f"))
    graph.add(MotionDriver("road_rear", "ground", "road_r", input="r_r"))
    return graph, list(P)


# --------------------------------------------------------------------------------------------
# M, C, K, E against the Lagrangian references
# --------------------------------------------------------------------------------------------

CASES = {
    "single_mass": (lambda: balanced(*single_mass_graph()), ref.single_mass),
    "quarter_car_model": (lambda: get_model("quarter_car").linear, ref.quarter_car),
    "chain_3": (lambda: balanced(*chain_graph(3), coordinate_order=["z_1", "z_2", "z_3"]),
                lambda: ref.mass_chain(3)),
    "motorcycle_model": (lambda: get_model("motorcycle").linear, ref.motorcycle),
    "motorcycle_own_graph": (
        lambda: balanced(*own_motorcycle_graph(), coordinate_order=["z_s", "theta", "z_uf",
                                                                    "z_ur"]),
        ref.motorcycle),
    "half_car_model": (lambda: get_model("half_car").linear, ref.half_car_bounce_pitch),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_linear_matrices_equal_lagrangian_reference(case):
    engine, reference = CASES[case]
    linear, expected = engine(), reference()
    assert [q.name for q in linear.eom.signals.q] == expected["q"]
    assert_same_linear(linear, expected)
    # Balanced preloads: the reference configuration is the static equilibrium.
    assert linear.static_residual == sp.zeros(len(expected["q"]), 1)


def test_own_motorcycle_graph_names_its_signals_like_the_reference():
    linear = CASES["motorcycle_own_graph"][0]()
    s, expected = linear.eom.signals, ref.motorcycle()
    assert [r.name for r in s.road] == expected["road"]
    assert [u.name for u in s.force] == expected["force"]


# --------------------------------------------------------------------------------------------
# Statics
# --------------------------------------------------------------------------------------------


def test_quarter_car_without_preloads_sags_to_the_hand_statics():
    """No preloads, gravity on: Newton's equilibrium is the hand statics, and linearising about
    it gives the same numbers as the preloaded model.

    Hand statics: the tyre carries both weights, k_t z_u = -(m_s + m_u) g; the suspension the
    sprung weight, k_s (z_s - z_u) = -m_s g.  The problem is linear, so Newton lands on it in
    one step; rtol 1e-12 allows rounding with cond(K) ~ k_t/k_s ~ 10.
    """
    model = get_model("quarter_car")
    values = model.values()
    bare = formulate(quarter_car_graph()).substitute(dict.fromkeys(QC_PRELOADS, 0)).linearize()
    assert bare.static_residual != sp.zeros(2, 1)  # the weight is not balanced at q = 0

    ms, mu, ks, kt, g = (values[k] for k in ("m_s", "m_u", "k_s", "k_t", "g"))
    z_u = -(ms + mu) * g / kt
    z_s = z_u - ms * g / ks
    np.testing.assert_allclose(bare.static_equilibrium(values), [z_s, z_u], rtol=1e-12)

    unloaded, preloaded = bare.evaluate(values), model.linear.evaluate(values)
    np.testing.assert_allclose(unloaded.q_eq, [z_s, z_u], rtol=1e-12)
    np.testing.assert_array_equal(preloaded.q_eq, [0.0, 0.0])
    for key in KEYS:
        np.testing.assert_allclose(getattr(unloaded, key), getattr(preloaded, key),
                                   rtol=1e-12, atol=0, err_msg=key)
    # Same static loads either way: the tyre carries the whole weight.
    for name in ("K_t", "K_s"):
        np.testing.assert_allclose(unloaded.static_forces[name],
                                   preloaded.static_forces[name], rtol=1e-12)
    np.testing.assert_allclose(preloaded.static_forces["K_t"], (ms + mu) * g, rtol=1e-12)


def test_motorcycle_preloads_share_the_weight_by_the_lever_rule():
    """Static balance of the body on two suspensions a ahead and b behind its centre of mass."""
    ms, muf, mur, a, b = (S(n) for n in ("m_s", "m_uf", "m_ur", "a", "b"))
    sol = solve_preloads(formulate(motorcycle_graph()), MOTO_PRELOADS)
    F_sf, F_sr, F_tf, F_tr = MOTO_PRELOADS
    expected = {
        F_sf: ms * G * b / (a + b),
        F_sr: ms * G * a / (a + b),
        F_tf: ms * G * b / (a + b) + muf * G,
        F_tr: ms * G * a / (a + b) + mur * G,
    }
    assert set(sol) == set(expected)
    for symbol, value in expected.items():
        assert _exact(sol[symbol] - value) == 0, symbol
    # ... and the reference's preloads, solved from its own Lagrange equations.
    theirs = ref.motorcycle()["nonlinear"]["preloads"]
    for symbol, tag in zip(MOTO_PRELOADS, ("sf", "sr", "tf", "tr"), strict=True):
        assert _exact(sol[symbol] - theirs[tag]) == 0, tag


# --------------------------------------------------------------------------------------------
# A user-chosen tree
# --------------------------------------------------------------------------------------------


def _state_matrix(M, C, K):
    n = M.shape[0]
    Minv = np.linalg.inv(M)
    return np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])


def test_user_tree_gives_the_same_dynamics_in_deflection_coordinates():
    """Quarter car with the suspension K_s as a tree branch instead of the body mass M_s.

    The coordinates become q_u = [z_u, x_Ks] with x_Ks = z_s - z_u, i.e. q_d = S q_u for the
    default q_d = [z_s, z_u].  The equations must be the default ones in the new coordinates,
    combined by some invertible row operation P: M_u = P M_d S, C_u = P C_d S, K_u = P K_d S,
    E_u = P E_d.  Numerically the eigenvalues of the two state matrices agree.
    """
    default = balanced(quarter_car_graph(), QC_PRELOADS)
    user = balanced(quarter_car_graph(), QC_PRELOADS, tree=["N", "M_u", "K_s"])
    assert user.eom.coordinates == ["z_u", "x_K_s"]
    assert user.eom.tree.branch_names == ["N", "M_u", "K_s"]

    S_ = sp.Matrix([[1, 1], [1, 0]])  # z_s = z_u + x_Ks, z_u = z_u
    P = user.M * (default.M * S_).inv()
    for key in ("C", "K"):
        assert _exact(getattr(user, key) - P * getattr(default, key) * S_) == sp.zeros(2)
    for key in ("E_road", "E_road_vel", "E_force"):
        assert _exact(getattr(user, key) - P * getattr(default, key)) == sp.zeros(2, 1)

    values = get_model("quarter_car").values()
    a, b = default.evaluate(values), user.evaluate(values)
    ev_a = scipy.linalg.eigvals(_state_matrix(a.M, a.C, a.K))
    ev_b = scipy.linalg.eigvals(_state_matrix(b.M, b.C, b.K))
    # Pair them up optimally; both are O(1e2) rad/s, so 1e-8 relative is far above rounding.
    rows, cols = scipy.optimize.linear_sum_assignment(np.abs(ev_a[:, None] - ev_b[None, :]))
    np.testing.assert_allclose(ev_a[rows], ev_b[cols], rtol=1e-8)


# --------------------------------------------------------------------------------------------
# Topology: circuits, cutsets, incidence
# --------------------------------------------------------------------------------------------


def test_motorcycle_cutsets_and_circuits_are_dual():
    graph = motorcycle_graph()
    tree = graph.tree()
    B = tree.circuit_matrix()
    nb, nc = len(tree.branches), len(tree.chords)
    assert B.shape == (nc, nb)
    Q, Cm = tree.cutset_matrix(), tree.fundamental_circuits()
    np.testing.assert_array_equal(Q, np.hstack([np.eye(nb, dtype=int), B.T]))
    np.testing.assert_array_equal(Cm, np.hstack([-B, np.eye(nc, dtype=int)]))
    # Orthogonality (Tellegen): every cutset meets every circuit in a balanced way.
    np.testing.assert_array_equal(Q @ Cm.T, np.zeros((nb, nc), dtype=int))


def test_motorcycle_cutsets_follow_from_the_incidence_matrix():
    """Node balance A g = 0 in branch/chord order, [A_b, A_c] g = 0, is A_b (I, A_b^-1 A_c) g;
    for a tree A_b is unimodular, so the fundamental cutset matrix is A_b^-1 A exactly."""
    graph = motorcycle_graph()
    tree = graph.tree()
    A = graph.incidence_matrix()
    names = [e.name for e in graph.edges]
    order = [names.index(e.name) for e in [*tree.branches, *tree.chords]]
    A_ordered = A[:, order]
    A_b = A_ordered[:, : len(tree.branches)]
    assert round(abs(np.linalg.det(A_b))) == 1
    np.testing.assert_array_equal(np.rint(np.linalg.solve(A_b, A_ordered)).astype(int),
                                  tree.cutset_matrix())
    # Node heights from the tree paths reproduce the branch across variables: A_b^T P = I.
    P = tree.path_matrix()
    assert not P[0].any()  # the ground
    np.testing.assert_array_equal(A_b.T @ P[1:], np.eye(len(tree.branches), dtype=int))


def test_motorcycle_across_variables_are_incidence_times_node_heights():
    """x_edges = A^T z_nodes (ground dropped), symbolically, rigid-arm sines included."""
    graph = motorcycle_graph()
    eom = formulate(graph)
    A = sp.Matrix(graph.incidence_matrix())
    z = sp.Matrix([eom.height[n] for n in graph.nodes[1:]])
    x = sp.Matrix([eom.across[e.name] for e in graph.edges])
    assert _exact(A.T * z - x) == sp.zeros(len(graph.edges), 1)
    assert eom.height[graph.ground] == 0
    theta, z_s = S("theta"), S("z_s")
    assert _exact(eom.height["D"] - (z_s + S("a") * sp.sin(theta))) == 0


# --------------------------------------------------------------------------------------------
# Printing
# --------------------------------------------------------------------------------------------


def test_latex_names_every_coordinate():
    model = get_model("motorcycle")
    for text in (model.eom.latex(), model.linear.latex()):
        assert isinstance(text, str) and text
        for name in model.coordinates:
            assert sp.latex(S(name)) in text, name


def test_linear_latex_writes_derivatives_with_dots():
    """LinearModel.latex() should typeset q' and q'' as eom.latex() does (dot accents), not as
    subscripts of the plain symbols z_s_dot / z_s_ddot (``z_{s dot}``, ``z_{s \\dot{d}}``)."""
    model = get_model("quarter_car")
    text = model.linear.latex()
    assert r"\dot{z}_{s}" in model.eom.latex() and r"\ddot{z}_{s}" in model.eom.latex()
    assert r"\ddot{z}_{s}" in text
    assert r"\dot{z}_{s}" in text
    assert "dot}" not in text.replace(r"\dot{", "").replace(r"\ddot{", "")


def test_linear_model_without_force_or_road_inputs_has_empty_input_maps():
    """A graph without force drivers with inputs (or without motion drivers) has E_force (or
    E_road, E_road_vel) of shape (n, 0), as LinearModel.evaluate already returns."""
    m, k, c = S("m"), S("k"), S("c")
    graph = LinearGraph("Q", nodes=["A"])
    graph.add(Mass("M", "Q", "A", m=m, coordinate="z"))
    graph.add(SpringDamper("K", "Q", "A", k=k, c=c))
    linear = formulate(graph).linearize()
    assert linear.K == sp.Matrix([[k]])
    for key in ("E_road", "E_road_vel", "E_force"):
        assert getattr(linear, key).shape == (1, 0), key
    assert "z" in linear.latex()
    assert linear.evaluate({"m": 1.0, "k": 2.0, "c": 3.0}).E_force.shape == (1, 0)


# --------------------------------------------------------------------------------------------
# Nonlinear equations
# --------------------------------------------------------------------------------------------


def _engine_symbols_rule(eom, q, road, force):
    """Map the reference's dynamicsymbols (and derivatives) to the engine's plain symbols."""
    s, rule = eom.signals, {}
    for f, x, xd, xdd in zip(q, s.q, s.qd, s.qdd, strict=True):
        rule.update({f.diff(T, 2): xdd, f.diff(T): xd, f: x})
    for f, x, xd in zip(road, s.road, s.road_vel, strict=True):
        rule.update({f.diff(T): xd, f: x})
    rule.update(dict(zip(force, s.force, strict=True)))
    return rule


def test_motorcycle_nonlinear_equations_have_rigid_arm_trigonometry():
    eom = get_model("motorcycle").eom
    theta = S("theta")
    assert eom.residuals.has(sp.sin(theta)) and eom.residuals.has(sp.cos(theta))
    assert eom.mass_matrix.free_symbols <= {S("m_s"), S("I_y"), S("m_uf"), S("m_ur")}


def test_motorcycle_nonlinear_equations_equal_lagrangian_reference():
    """M(q) and f(q, q', r, r', u) with gravity and preloads, exactly (expand and cancel: the
    trigonometric terms are the same polynomials in sin(theta), cos(theta) on both sides)."""
    eom = get_model("motorcycle").eom
    theirs = ref.motorcycle()["nonlinear"]
    rule = _engine_symbols_rule(eom, theirs["q"], theirs["road"], theirs["force"])
    zero = lambda e: sp.cancel(sp.expand(e))  # noqa: E731
    diff_m = (eom.mass_matrix - theirs["mass_matrix"].xreplace(rule)).applyfunc(zero)
    diff_f = (eom.forcing - theirs["forcing"].xreplace(rule)).applyfunc(zero)
    assert diff_m == sp.zeros(4, 4)
    assert diff_f == sp.zeros(4, 1)


def test_motorcycle_linearisation_at_theta_zero_is_the_linear_model():
    """First-order Taylor term of R(eps * signals) in eps (a second route to the Jacobians):
    R ~ eps (M q'' + C q' + K q - E_road r - E_road_vel r' - E_force u); the zeroth order
    vanishes (balanced preloads).  It is nonlinear: with the arms on the centre line
    (z0 = 0) the residual is odd in the signals, so the second order vanishes and the third
    (theta^3 of the sines, theta^2 z of the cosines) does not."""
    model = get_model("motorcycle")
    eom, linear = model.eom, model.linear
    s = eom.signals
    eps = sp.Dummy("eps")
    signals = [*s.q, *s.qd, *s.qdd, *s.road, *s.road_vel, *s.force]
    scaled = eom.residuals.xreplace({x: eps * x for x in signals})
    order0 = scaled.xreplace({eps: 0})
    order1 = scaled.diff(eps).xreplace({eps: 0})
    order2 = scaled.diff(eps, 2).xreplace({eps: 0})
    order3 = scaled.diff(eps, 3).xreplace({eps: 0})
    expected = (linear.M * sp.Matrix(s.qdd) + linear.C * sp.Matrix(s.qd)
                + linear.K * sp.Matrix(s.q) - linear.E_road * sp.Matrix(s.road)
                - linear.E_road_vel * sp.Matrix(s.road_vel)
                - linear.E_force * sp.Matrix(s.force))
    assert _exact(order0) == sp.zeros(4, 1)
    assert _exact(order1 - expected) == sp.zeros(4, 1)
    assert _exact(order2) == sp.zeros(4, 1)
    assert _exact(order3) != sp.zeros(4, 1)


# --------------------------------------------------------------------------------------------
# Geometric stiffness of a preloaded spring at a raised arm
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("spring_below", [True, False], ids=["spring_below", "spring_above"])
def test_raised_arm_adds_geometric_stiffness_of_the_preload(spring_below):
    """A body (m, I) with an arm r0 = (x0, z0), z0 != 0, to a point P; a spring-damper (k, c,
    preload F0) from P to a road node (``spring_above``: tail P, so F0 pushes P down) or from a
    road node to P (``spring_below``: F0 pushes P up).

    Independent derivation: P's height is z + r0 . N.z with r0 = x0 B.x + z0 B.z in the
    body frame B pitched by theta nose-up (sympy.physics.vector), less its reference value;
    the spring's extension delta is head minus tail, and its potential k delta^2/2 - F0 delta.
    K is the Hessian of the potential at q = 0: K_tt = k x0^2 + F0 z0 when F0 pushes P up and
    k x0^2 - F0 z0 when it pushes P down.
    """
    m, inertia, k, c, F0, x0, z0 = sp.symbols("m I k c F0 x0 z0")
    graph = LinearGraph("Q", nodes=["E", "P", "H"])
    graph.add(MotionDriver("N", "Q", "H", input="r"))
    graph.add(Body("B", "Q", "E", m=m, I=inertia, coordinate="z", angle="theta"))
    graph.add(RigidArm("T", "E", "P", body="B", r0=(x0, z0)))
    tail, head = ("H", "P") if spring_below else ("P", "H")
    graph.add(SpringDamper("K", tail, head, k=k, c=c, preload=F0))
    linear = formulate(graph).linearize()

    z, theta = sp.symbols("z theta")
    N = ReferenceFrame("N")
    B = N.orientnew("B", "Axis", (theta, -N.y))
    height_p = z + (x0 * B.x + z0 * B.z).dot(N.z) - z0
    delta = height_p if spring_below else -height_p  # road node H at r = 0
    potential = k * delta**2 / 2 - F0 * delta
    hessian = sp.hessian(potential, (z, theta)).xreplace({z: 0, theta: 0})
    assert _exact(linear.K - hessian) == sp.zeros(2)
    sign = 1 if spring_below else -1
    assert sp.expand(linear.K[1, 1] - (k * x0**2 + sign * F0 * z0)) == 0
    assert _exact(linear.M - sp.diag(m, inertia)) == sp.zeros(2)
    assert _exact(linear.C - c * sp.Matrix([[1, x0], [x0, x0**2]])) == sp.zeros(2)



def test_chain_preloads_are_the_weights_above_each_spring():
    """A chain of masses on springs: spring i carries every weight above it, the closed form
    F_i = g (m_i + ... + m_N); the sums are the very Add sympy builds from the terms
    (structural equality), and a random linear solve of the same statics agrees."""
    n = 12
    graph = LinearGraph("Q", nodes=["R", *(f"A{i}" for i in range(1, n + 1))])
    graph.add(MotionDriver("N", "Q", "R", input="r"))
    g, below, preloads = sp.Symbol("g"), "R", []
    for i in range(1, n + 1):
        m, F = sp.Symbol(f"m_{i}"), sp.Symbol(f"F_{i}")
        graph.add(Mass(f"M{i}", "Q", f"A{i}", m=m, coordinate=f"z_{i}"))
        graph.add(Spring(f"K{i}", below, f"A{i}", k=sp.Symbol(f"k_{i}"), preload=F))
        graph.add(ForceDriver(f"W{i}", "Q", f"A{i}", value=-m * g))
        below = f"A{i}"
        preloads.append(F)
    solution = solve_preloads(formulate(graph), preloads)
    for i, F in enumerate(preloads, start=1):
        closed = sp.Add(*[g * sp.Symbol(f"m_{j}") for j in range(i, n + 1)])
        assert solution[F] == closed  # structurally the Add of the terms
    # and sympy's own solve of the static equations (hand-written: F_i - F_{i+1} = m_i g)
    eqs = [preloads[i] - (preloads[i + 1] if i + 1 < n else 0) - sp.Symbol(f"m_{i + 1}") * g
           for i in range(n)]
    (reference,) = sp.linsolve(eqs, preloads)
    assert all(sp.expand(solution[F] - r) == 0 for F, r in zip(preloads, reference, strict=True))
