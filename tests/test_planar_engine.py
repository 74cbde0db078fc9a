"""The planar linear-graph engine against independent derivations.

* a vertical model written in planar elements gives exactly (sympy) the vertical engine's
  M, C, K and input maps (the paper's motorcycle);
* the geometric stiffness of preloaded inclined elements and of weights on turning arms
  equals the Hessian of a potential energy written here by hand;
* a trailing-arm quarter car, built from a graph file, equals the independent reference
  tests/references/trailing_arm.py (hand-written energies);
* the exact nonlinear equations linearise to the assembled matrices;
* bad graphs are refused naming the culprit.
"""

import numpy as np
import pytest
import sympy as sp
from references.trailing_arm import EXAMPLE, PARAMS, trailing_arm_numeric

from motovert.errors import GraphError
from motovert.graph import (
    FloatingJoint,
    ForceDriver,
    LineSpringDamper,
    PlanarArm,
    PlanarBody,
    PlanarForceDriver,
    PlanarGraph,
    PlanarMass,
    PlanarMotionDriver,
    PlanarTire,
    PrismaticJoint,
    RevoluteJoint,
    RotationalSpringDamper,
    formulate,
    solve_preloads,
)
from motovert.graph.topology import LinearGraph
from motovert.models import get_model, load_model

S = sp.symbols


def _planar_paper_motorcycle():
    """The paper's 4-DOF motorcycle in planar elements: the wheels on vertical sliders h
    below the body's arms, the suspensions along their (vertical) lines, vertical tyres."""
    m_s, I_y, m_uf, m_ur, a, b = S("m_s I_y m_uf m_ur a b")
    k_sf, k_sr, c_sf, c_sr, k_tf, k_tr, c_tf, c_tr = S("k_sf k_sr c_sf c_sr k_tf k_tr c_tf c_tr")
    h, g = S("h g")
    F = S("F_sf F_sr F_tf F_tr")
    G = PlanarGraph("Q", nodes=["E", "D", "A", "B", "C", "Pf", "Pr"])
    G.add(FloatingJoint("J0", "Q", "E", r0=(0, 2 * h), z="z_s", theta="theta"))
    G.add(PlanarArm("T12", "E", "D", r0=(a, 0)))
    G.add(PlanarArm("T11", "E", "A", r0=(-b, 0)))
    G.add(FloatingJoint("Jf", "Q", "B", r0=(a, h), z="z_uf"))
    G.add(FloatingJoint("Jr", "Q", "C", r0=(-b, h), z="z_ur"))
    G.add(PlanarMotionDriver("N1", "Q", "Pf", input="road_front", r0=(a, 0)))
    G.add(PlanarMotionDriver("N2", "Q", "Pr", input="road_rear", r0=(-b, 0)))
    G.add(PlanarBody("M3", "Q", "E", m=m_s, I=I_y))
    G.add(PlanarMass("M1", "Q", "B", m=m_uf))
    G.add(PlanarMass("M2", "Q", "C", m=m_ur))
    G.add(LineSpringDamper("K4", "B", "D", k=k_sf, c=c_sf, preload=F[0]))
    G.add(LineSpringDamper("K3", "C", "A", k=k_sr, c=c_sr, preload=F[1]))
    G.add(PlanarTire("K1", "Pf", "B", k=k_tf, c=c_tf, preload=F[2]))
    G.add(PlanarTire("K2", "Pr", "C", k=k_tr, c=c_tr, preload=F[3]))
    for name, node, m in (("Fp", "E", m_s), ("Wf", "B", m_uf), ("Wr", "C", m_ur)):
        G.add(PlanarForceDriver(name, "Q", node, value=-m * g))
    return G, F


def test_vertical_model_in_planar_elements_has_the_same_matrices():
    """Exactly the vertical engine's M, C, K, E (the lines stay vertical to first order and
    the arms lie on the centre line, so no geometric stiffness appears in either)."""
    G, F = _planar_paper_motorcycle()
    raw = formulate(G, coordinate_order=["z_s", "theta", "z_uf", "z_ur"])
    planar = raw.substitute(solve_preloads(raw, list(F))).linearize()
    vertical = get_model("motorcycle").linear
    positive = {x: sp.Symbol(x.name, positive=True) for x in S("h a b")}
    for key in ("M", "C", "K", "E_road", "E_road_vel", "E_force"):
        if key == "E_force":
            continue  # the planar graph has no actuators here
        diff = (getattr(planar, key) - getattr(vertical, key)).xreplace(positive)
        assert diff.applyfunc(sp.cancel) == sp.zeros(*diff.shape), key


def test_preloaded_inclined_spring_geometric_stiffness_is_the_potentials_hessian():
    """A point mass free in x and z hangs from two inclined preloaded springs (a V): the
    stiffness matrix equals d2V/dq2 of V = sum(k/2 e^2 - P e) + m g z at the equilibrium,
    written here with plain sympy; the preloads' term P (d2L/dq2) is what makes K_xx > 0
    beyond the springs' axial k."""
    m, k1, k2, g = S("m k_1 k_2 g")
    x1, z1, x2, z2 = sp.Rational(-3, 10), sp.Rational(4, 10), sp.Rational(5, 10), sp.Rational(3, 10)
    P = S("P_1 P_2")
    G = PlanarGraph("Q", nodes=["W", "H1", "H2"])
    G.add(FloatingJoint("J", "Q", "W", x="x", z="z"))
    G.add(PlanarArm("A1", "Q", "H1", r0=(x1, z1)))
    G.add(PlanarArm("A2", "Q", "H2", r0=(x2, z2)))
    G.add(LineSpringDamper("S1", "W", "H1", k=k1, preload=-P[0]))  # in tension
    G.add(LineSpringDamper("S2", "W", "H2", k=k2, preload=-P[1]))
    G.add(PlanarMass("M", "Q", "W", m=m))
    G.add(PlanarForceDriver("Wt", "Q", "W", value=-m * g))
    raw = formulate(G)
    pre = solve_preloads(raw, list(P))
    K = raw.substitute(pre).linearize().K
    # by hand: lengths from the mass at (x, z) to the hooks
    x, z = S("x z")
    V = m * g * z
    for (hx, hz), k, p in (((x1, z1), k1, P[0]), ((x2, z2), k2, P[1])):
        L = sp.sqrt((hx - x) ** 2 + (hz - z) ** 2)
        e = L - L.subs({x: 0, z: 0})
        V += k * e**2 / 2 + p * e  # tension P pulls the ends together: work -(-P) e
    grad = [sp.diff(V, v).subs({x: 0, z: 0}) for v in (x, z)]
    hand_pre = sp.solve(grad, list(P), dict=True)[0]
    hessian = sp.hessian(V, (x, z)).subs({x: 0, z: 0}).subs(hand_pre)
    for p in P:
        assert sp.simplify(pre[p] - hand_pre[p]) == 0
    assert (K - hessian).applyfunc(sp.simplify) == sp.zeros(2, 2)
    assert sp.simplify(K[0, 0] - (k1 * x1**2 / (x1**2 + z1**2) + k2 * x2**2 / (x2**2 + z2**2))) != 0


def test_pendulum_on_a_torsion_spring():
    """A bar on a pin with a torsion spring, its CG at (l cos a, l sin a): K = k - m g l sin a
    ... written by hand from V = k phi^2/2 + m g l sin(a + phi) (the weight's geometric
    stiffness on a turning arm), M = I + m l^2; the preload balances the weight."""
    m, I, k, l, g, T0 = S("m I k l g T_0")  # noqa: E741 - the physics symbol
    a = sp.Rational(1, 3)
    G = PlanarGraph("Q", nodes=["P", "CG"])
    G.add(RevoluteJoint("J", "Q", "P", coordinate="phi"))
    G.add(PlanarArm("A", "P", "CG", r0=(l * sp.cos(a), l * sp.sin(a))))
    G.add(PlanarBody("B", "Q", "CG", m=m, I=I))
    G.add(RotationalSpringDamper("K", "Q", "P", k=k, preload=T0))
    G.add(PlanarForceDriver("W", "Q", "CG", value=-m * g))
    raw = formulate(G)
    pre = solve_preloads(raw, [T0])
    lin = raw.substitute(pre).linearize()
    phi = S("phi")
    V = k * phi**2 / 2 - pre[T0] * phi + m * g * l * sp.sin(a + phi)
    assert sp.simplify(sp.diff(V, phi).subs(phi, 0)) == 0
    assert sp.simplify(lin.K[0, 0] - sp.diff(V, phi, 2).subs(phi, 0)) == 0
    assert sp.simplify(lin.M[0, 0] - (I + m * l**2)) == 0


# -- the trailing-arm quarter car, from a graph file --------------------------------------
TRAILING_ARM = """\
name = "trailing_arm"
planar = true
ground = "Q"
nodes = ["Bd", "A", "S", "SG", "W", "Sb", "R"]
coordinate_order = ["z_b", "z_w"]

[[edges]]
type = "floating_joint"
name = "J0"
tail = "Q"
head = "Bd"
r0 = ["x_P", "z_P"]
z = "z_b"

[[edges]]
type = "rigid_arm"
name = "Ta"
tail = "Bd"
head = "A"
r0 = ["x_A - x_P", "z_A - z_P"]

[[edges]]
type = "revolute_joint"
name = "Jp"
tail = "Bd"
head = "S"
coordinate = "z_w"
measure = "W"

[[edges]]
type = "rigid_arm"
name = "Tg"
tail = "S"
head = "SG"
r0 = ["-x_P/2", "(R - z_P)/2"]

[[edges]]
type = "rigid_arm"
name = "Tw"
tail = "S"
head = "W"
r0 = ["-x_P", "R - z_P"]

[[edges]]
type = "rigid_arm"
name = "Tb"
tail = "S"
head = "Sb"
r0 = ["-d_B*x_P/sqrt(x_P**2 + (R - z_P)**2)", "d_B*(R - z_P)/sqrt(x_P**2 + (R - z_P)**2)"]

[[edges]]
type = "motion_driver"
name = "N"
tail = "Q"
head = "R"
input = "road"

[[edges]]
type = "mass"
name = "Mb"
tail = "Q"
head = "Bd"
m = "m_b"

[[edges]]
type = "body"
name = "Ma"
tail = "Q"
head = "SG"
m = "m_a"
I = "I_a"

[[edges]]
type = "mass"
name = "Mw"
tail = "Q"
head = "W"
m = "m_w"

[[edges]]
type = "spring_damper"
name = "Ks"
tail = "Sb"
head = "A"
k = "k_s"
c = "c_s"
preload = "P_s"

[[edges]]
type = "line_force"
name = "U"
tail = "Sb"
head = "A"
input = "force"

[[edges]]
type = "tire"
name = "Kt"
tail = "R"
head = "W"
k = "k_t"
c = "c_t"
preload = "P_t"

[[edges]]
type = "force_driver"
name = "Wb"
tail = "Q"
head = "Bd"
value = "-m_b*g"

[[edges]]
type = "force_driver"
name = "Wa"
tail = "Q"
head = "SG"
value = "-m_a*g"

[[edges]]
type = "force_driver"
name = "Ww"
tail = "Q"
head = "W"
value = "-m_w*g"

[parameters]
x_A = {unit = "m", description = "spring's body eye ahead of the wheel centre"}
z_A = {unit = "m", description = "spring's body eye height"}
R = {unit = "m", description = "wheel centre height"}
d_B = {unit = "m", description = "spring's arm eye from the pivot"}
x_P = {unit = "m", description = "pivot ahead of the wheel centre"}
z_P = {unit = "m", description = "pivot height"}
"""


@pytest.fixture(scope="module")
def trailing_arm(tmp_path_factory):
    path = tmp_path_factory.mktemp("graphs") / "trailing_arm.toml"
    sets = "\n[sets.example]\n" + "\n".join(f"{k} = {v!r}" for k, v in EXAMPLE.items())
    path.write_text(TRAILING_ARM + sets, encoding="utf-8")
    return load_model(path)


def test_trailing_arm_graph_file_equals_the_reference(trailing_arm):
    """Tolerance 1e-10 of the largest entry: both sides are double-precision evaluations of
    exact expressions (rounding ~1e-15)."""
    ref = trailing_arm_numeric(EXAMPLE)
    num = trailing_arm.numeric("example")
    for key in ("M", "C", "K", "E_road", "E_road_vel", "E_force"):
        a, b = getattr(num, key), ref[key]
        assert np.max(np.abs(a - b)) <= 1e-10 * np.max(np.abs(b)), key
    assert num.static_forces["Ks"] == pytest.approx(ref["preloads"]["P_s"], rel=1e-10)
    assert sorted(trailing_arm.schema) == sorted(PARAMS)


def test_nonlinear_equations_linearise_to_the_assembled_matrices(trailing_arm):
    """Jacobians of the exact residuals equal the assembly: the residuals are lambdified and
    differentiated by complex steps (h = 1e-30: exact to rounding, so 1e-9 relative is
    safe), and the exact mass matrix at rest is the linear M."""
    eom = trailing_arm.eom
    s = eom.signals
    params = list(eom.parameters)
    values = trailing_arm.values("example")
    pv = [values[p.name] for p in params]
    groups = [list(s.q), list(s.qd), list(s.qdd), list(s.road), list(s.road_vel),
              list(s.force)]
    fn = sp.lambdify([x for g in groups for x in g] + params, list(eom.residuals), "numpy")
    num = trailing_arm.numeric("example")
    for key, b in (("K", 0), ("C", 1), ("M", 2)):
        jac = np.zeros((len(s.q), len(s.q)))
        for j in range(len(s.q)):
            point = [[0j] * len(g) for g in groups]
            point[b][j] = 1e-30j
            jac[:, j] = np.imag(fn(*[x for g in point for x in g], *pv)) / 1e-30
        assert np.allclose(jac, getattr(num, key), rtol=1e-9, atol=1e-9 * np.abs(jac).max())
    rest = {x: 0 for g in groups for x in g}
    mass = sp.lambdify(params, eom.mass_matrix.xreplace(rest), "numpy")(*pv)
    assert np.allclose(np.asarray(mass, dtype=float), num.M, rtol=1e-12)


def test_bad_planar_graphs_are_refused_naming_the_culprit():
    lonely = PlanarGraph("Q", nodes=["A"])
    lonely.add(PlanarMass("M", "Q", "A", m=1.0))
    with pytest.raises(GraphError, match="'A' are not reached from the ground 'Q' by joints"):
        formulate(lonely)
    G = PlanarGraph("Q", nodes=["A"])
    G.add(FloatingJoint("J", "Q", "A", z="z"))
    G.add(PlanarMass("M", "Q", "A", m=1.0))
    G.add(LineSpringDamper("K", "Q", "A", k=1.0))
    with pytest.raises(GraphError, match="'K' has zero length"):
        formulate(G)
    with pytest.raises(GraphError, match="belongs in a PlanarGraph"):
        LinearGraph("Q", nodes=["A"]).add(PlanarMass("M", "Q", "A", m=1.0))
    with pytest.raises(GraphError, match="planar graph takes planar elements"):
        PlanarGraph("Q", nodes=["A"]).add(ForceDriver("F", "Q", "A", value=1.0))
    with pytest.raises(GraphError, match="unknown element type 'mass_driver'"):
        LinearGraph.from_dict({"planar": True, "ground": "Q", "nodes": ["A"], "edges": [
            {"type": "mass_driver", "name": "X", "tail": "Q", "head": "A"}]})
    H = PlanarGraph("Q", nodes=["A"])
    H.add(PrismaticJoint("P", "Q", "A", axis=(1, 0), coordinate="s", measure="A"))
    H.add(PlanarMass("M", "Q", "A", m=1.0))
    with pytest.raises(GraphError, match="horizontal axis"):
        formulate(H)


def test_user_guide_trailing_arm_equals_the_reference():
    """The user guide's planar example, run as printed, against the reference."""
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "docs" / "user_guide.md").read_text("utf-8")
    section = text[text.index("### A planar mechanism"):text.index("### What the engine")]
    code = section.split("```{code-block} python\n", 1)[1].split("```", 1)[0]
    namespace = {}
    exec(compile(code, "user_guide.md", "exec"), namespace)  # noqa: S102 - our own docs
    num = namespace["trailing_arm"].numeric("example")
    ref = trailing_arm_numeric(EXAMPLE)
    for key in ("M", "C", "K", "E_road", "E_road_vel", "E_force"):
        assert np.max(np.abs(getattr(num, key) - ref[key])) <= 1e-10 * np.max(np.abs(ref[key]))


def test_a_body_on_a_pin_has_its_exact_accelerations(trailing_arm):
    """``acc_s``/``acc_theta`` of the body on the swingarm pin (the graph file's default
    body ``Ma``) are the second time derivatives of its centre's height and of the pin's
    rotation along a nonlinear bump run, checked independently of the implicit-function
    rule they are built by: central second differences of the simulated signals.  Their
    error is h^2/12 times the fourth derivative plus the integrator's: measured 4.7e-3 of
    the peak at h = 0.4 ms and 1.1e-3 at 0.2 ms, so the residual falls as h^2 (a wrong
    acceleration would leave a residual that does not shrink); tolerances 2e-3 at 0.2 ms
    and a fall of more than 3x."""
    from motovert.profiles import CosineBump
    from motovert.simulate import simulate

    assert "'Ma'" in trailing_arm.outputs["acc_s"].description
    errors = {}
    for dt in (4e-4, 2e-4):
        run = simulate(trailing_arm, "example", road=CosineBump(0.03, 0.5), speed=10.0,
                       duration=0.3, dt=dt, nonlinear=True)
        for acc, position in (("acc_s", "height_SG"), ("acc_theta", "across_Jp")):
            x, a = np.asarray(run.outputs[position]), np.asarray(run.outputs[acc])
            second = (x[2:] - 2 * x[1:-1] + x[:-2]) / dt**2
            errors[acc, dt] = np.max(np.abs(second - a[1:-1])) / np.max(np.abs(a))
    for acc in ("acc_s", "acc_theta"):
        assert errors[acc, 2e-4] < 2e-3, errors
        assert errors[acc, 4e-4] > 3 * errors[acc, 2e-4], errors


def test_a_body_on_a_pin_rides(trailing_arm):
    # failed before: its acc_s held derivatives of the closed forms no printer could write
    from motovert.ride import ride_response

    ride = ride_response(trailing_arm, "example", road_class="C", speed=15.0)
    assert np.isfinite(ride.rms["acc_s"]) and ride.rms["acc_s"] > 0
