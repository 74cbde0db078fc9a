"""Suspension hardware on the in-plane bike against its equations written out independently.

The reference is the hand-written Lagrangian of ``references.inplane`` (an independent
derivation of the mechanism from the issue's text: positions with explicit rotations,
energies by hand) in its minimal coordinates (z_s, theta, s, beta), with the fork and the
shock taken out of the energies (k = c = preload = 0) and put back as the total forces
``H`` of their hardware, pushing the ends apart along their lines: the fork's at its
extension s, the shock's at its eye-to-eye extension L - L_0, through the virtual work
``W = H_f s + H_r (L - L_0)`` the reference already writes for the actuators::

    H = F0 + S(-x) + B(-x) - D(x')

(F0 the static preload, solved here from the reference's own equations at rest, S the
spring, B the stop, D the damper, x the extension).  Lagrange's equations are formed
here by sympy and integrated by ``solve_ivp`` (DOP853, rtol 1e-9) with its own events at
the stop contacts.  motovert formulates the bike from its planar graph, cuts the fork and
the shock out as line forces and integrates with its compiled Dormand-Prince code,
restarting at each contact (rtol 1e-8): they agree to 1e-5 of the motion and 1e-6 s on
the contact times, as the vertical models' tests (tests/test_suspension_simulation.py)
argue.
"""

import bisect
from functools import lru_cache

import numpy as np
import pytest
import sympy as sp
from references.inplane import SPORT, hand_energies
from references.planar import G_SYM, G_VALUE
from scipy.integrate import solve_ivp

from motovert.models import get_model
from motovert.models.parameters import ParameterSet
from motovert.profiles import CosineBump
from motovert.simulate import simulate_nonlinear

DAMPER_V = [-2.0, -0.5, -0.1, 0.0, 0.1, 0.5, 2.0]
DAMPER_F = [-900.0, -500.0, -180.0, 0.0, 450.0, 1400.0, 2600.0]
# a progressive shock spring about the sport set's 134 N/mm at the static position
SHOCK_D = [-0.02, 0.0, 0.01, 0.02, 0.04]
SHOCK_F = [-2400.0, 0.0, 1340.0, 3000.0, 8000.0]
FRONT_STOP, REAR_STOP = (0.012, 4e5), (0.008, 1.5e6)   # (clearance [m], k [N/m])

HARDWARE = f"""
[curves.damper_front]
velocity = {DAMPER_V}
force = {DAMPER_F}
[bump_stops.front]
clearance = {FRONT_STOP[0]}
k = {FRONT_STOP[1]}
[curves.spring_rear]
deflection = {SHOCK_D}
force = {SHOCK_F}
[bump_stops.rear]
clearance = {REAR_STOP[0]}
k = {REAR_STOP[1]}
"""


def pl(xs, fs, v):
    """Piecewise-linear interpolation, extrapolated linearly (written out here)."""
    i = min(max(bisect.bisect_right(xs, v) - 1, 0), len(xs) - 2)
    return fs[i] + (fs[i + 1] - fs[i]) / (xs[i + 1] - xs[i]) * (v - xs[i])


def stop(d, clearance, k):
    return k * (d - clearance) if d > clearance else 0.0


def sport_toml():
    return "".join(f"{k} = {v!r}\n" for k, v in SPORT.items())


@lru_cache(maxsize=1)
def reference_equations():
    """``M(q)``, the right-hand side of Lagrange's equations without the fork and shock
    forces, and the shock's extension and gradient, in q = (z_s, theta, s, beta)."""
    q = sp.symbols("z_s theta s beta")
    qd = sp.symbols("z_s_dot theta_dot s_dot beta_dot")
    road, road_vel = sp.symbols("road_front road_rear"), sp.symbols("road_front_dot road_rear_dot")
    force = sp.symbols("H_f H_r")
    geo, T, V, R, W = hand_energies(q, qd, road, road_vel, force)
    values = {sp.Symbol(k): v for k, v in SPORT.items()}
    values.update({sp.Symbol(k): 0.0 for k in ("k_sf", "c_sf", "k_sr", "c_sr", "P_sf", "P_sr")})
    values[G_SYM] = G_VALUE
    # the reference keeps the swingarm length pivot-to-axle as a placeholder (a Dummy)
    arm = float(np.hypot(SPORT["x_P"], SPORT["R_r"] - SPORT["z_P"]))
    exprs = [sp.sympify(x) for x in (T, V, R, W, geo["shock_extension"])]
    values.update({d: arm for x in exprs for d in x.atoms(sp.Dummy)})
    T, V, R, W, ext = (x.xreplace(values) for x in exprs)
    momentum = [sp.diff(T, v) for v in qd]
    M = sp.Matrix(4, 4, lambda i, j: sp.diff(momentum[i], qd[j]))
    # M q'' = dT/dq - dV/dq - dR/dq' + dW/dq - (d momentum / dq) q'
    rhs = [sp.diff(T, x) - sp.diff(V, x) - sp.diff(R, v) + sp.diff(W, x)
           - sum(sp.diff(momentum[i], y) * w for y, w in zip(q, qd, strict=True))
           for i, (x, v) in enumerate(zip(q, qd, strict=True))]
    # statics: at rest at q = 0 on a flat road the fork and shock forces (their preloads)
    # and the tyre preloads balance the weights (linear in them: four equations)
    tyres = sp.symbols("P_tf P_tr")
    rest = dict.fromkeys([*q, *qd, *road, *road_vel], 0)
    static = sp.solve([f.xreplace(rest) for f in rhs], [*force, *tyres], dict=True)[0]
    pre = {"P_sf": float(static[force[0]]), "P_sr": float(static[force[1]]),
           **{str(x): float(static[x]) for x in tyres}}
    rhs = [f.xreplace({x: static[x] for x in tyres}) for f in rhs]
    grad = [sp.diff(ext, x) for x in q]
    args = [q, qd, road, road_vel, force]
    return (sp.lambdify([q], M, "numpy", cse=True), sp.lambdify(args, rhs, "math", cse=True),
            sp.lambdify([q], [ext, *grad], "math", cse=True), pre)


def inplane_reference(road_at, t_end, t_eval):
    """The reference run; ``road_at(t)`` gives the road heights and rates under the axles."""
    mass, rhs_fn, shock, pre = reference_equations()

    def forces(y):
        q, qd = list(y[:4]), list(y[4:])
        ext, *grad = shock(q)
        rate = sum(g * v for g, v in zip(grad, qd, strict=True))
        H_f = (pre["P_sf"] - SPORT["k_sf"] * q[2] + stop(-q[2], *FRONT_STOP)
               - pl(DAMPER_V, DAMPER_F, qd[2]))
        H_r = (pre["P_sr"] + pl(SHOCK_D, SHOCK_F, -ext) + stop(-ext, *REAR_STOP)
               - SPORT["c_sr"] * rate)
        return H_f, H_r, ext

    def rhs(t, y):
        H_f, H_r, _ = forces(y)
        r, rd = road_at(t)
        f = rhs_fn(list(y[:4]), list(y[4:]), list(r), list(rd), [H_f, H_r])
        return [*y[4:], *np.linalg.solve(mass(list(y[:4])), f)]

    def front_event(t, y):
        return -y[2] - FRONT_STOP[0]

    def rear_event(t, y):
        return -forces(y)[2] - REAR_STOP[0]

    sol = solve_ivp(rhs, (0.0, t_end), np.zeros(8), method="DOP853", rtol=1e-9, atol=1e-13,
                    t_eval=t_eval, events=[front_event, rear_event], max_step=1e-3)
    assert sol.status == 0
    travel_rear = np.array([shock(list(y[:4]))[0] for y in sol.y.T])
    return sol, travel_rear


def _pairs(times):
    times = list(times)
    return [(times[i], times[i + 1]) for i in range(0, len(times) - 1, 2)]


def test_inplane_bump_with_a_damper_curve_and_stops_matches_the_hand_written_lagrangian():
    model = get_model("motorcycle_inplane")
    pset = ParameterSet.from_toml(model.schema, sport_toml() + HARDWARE)
    h, L, x0, V, p = 0.05, 0.5, 0.3, 10.0, SPORT["p"]

    def bump(x):  # the (1 - cos) bump and its slope in closed form
        x = x - x0
        if not 0 <= x <= L:
            return 0.0, 0.0
        w = 2 * np.pi / L
        return h / 2 * (1 - np.cos(w * x)), h / 2 * w * np.sin(w * x)

    def road_at(t):  # (heights, rates) under the front and the rear axle
        (hf, sf), (hr, sr) = bump(V * t), bump(V * t - p)
        return (hf, hr), (V * sf, V * sr)

    res = simulate_nonlinear(model, pset, road=CosineBump(h, L, x0=x0), speed=V,
                             duration=0.3, dt=1e-3, rtol=1e-8, atol=1e-12, unilateral=False)
    sol, travel_rear = inplane_reference(road_at, float(res.t[-1]), res.t)
    # frame heave and pitch are coordinates of both; the fork's extension is the
    # reference's s, the shock's its L - L_0 (1e-5 of the motion: see the module doc)
    pairs = [("z_s", sol.y[0]), ("theta", sol.y[1]), ("travel_front", sol.y[2]),
             ("travel_rear", travel_rear)]
    for name, want in pairs:
        assert np.allclose(res[name], want, atol=1e-5 * np.abs(want).max()), name
    for k, corner in enumerate(["front", "rear"]):
        want = _pairs(sol.t_events[k])
        assert want, f"the bump must reach the {corner} stop for this test to mean anything"
        got = sorted((c["start"], c["end"]) for c in res.stop_contacts if c["corner"] == corner)
        assert len(got) == len(want)
        assert np.allclose(got, want, atol=1e-6)   # 1e-6 s: see the module docstring
    assert {c["edge"] for c in res.stop_contacts} == {"K4", "K3"}  # fork and shock


# -- graph-file models: the actuated spring-dampers are the corners -----------------------
QC_GRAPH = """
name = "file_qc"
ground = "Q"
nodes = ["S", "U", "P"]
body = "M_s"
edges = [
  {name = "N", type = "motion_driver", tail = "Q", head = "P", input = "road"},
  {name = "M_s", type = "mass", tail = "Q", head = "S", m = "m_s", coordinate = "z_s"},
  {name = "M_u", type = "mass", tail = "Q", head = "U", m = "m_u", coordinate = "z_u"},
  {name = "K_s", type = "spring_damper", tail = "U", head = "S", k = "k_s", c = "c_s", \
preload = "F_s"},
  {name = "K_t", type = "tire", tail = "P", head = "U", k = "k_t", preload = "F_t"},
  {name = "W_s", type = "force_driver", tail = "Q", head = "S", value = "-m_s*g"},
  {name = "W_u", type = "force_driver", tail = "Q", head = "U", value = "-m_u*g"},
  {name = "U_a", type = "force_driver", tail = "U", head = "S", input = "ACTUATOR"},
]
"""


def _graph_model(tmp_path, actuator="force"):
    path = tmp_path / f"qc_{actuator}.toml"
    path.write_text(QC_GRAPH.replace("ACTUATOR", actuator), encoding="utf-8")
    return get_model(str(path))


def test_graph_file_quarter_car_with_curves_matches_hand_written_equations(tmp_path):
    # the hand-written quarter car of tests/test_suspension_simulation.py (Newton's law
    # typed in, its own statics and events) with its parameter file: a damper and a
    # spring curve, a bump stop and a top-out spring on the one suspension
    from test_suspension_simulation import QC_TOML, quarter_car_reference

    model = _graph_model(tmp_path)
    assert model.schema.corners == {"front": ("k_s", "c_s"), "rear": ("k_s", "c_s")}
    pset = ParameterSet.from_toml(model.schema, QC_TOML)
    h, L, x0, V = 0.07, 0.5, 0.5, 10.0

    def road_h(t):
        x = V * t - x0
        return h / 2 * (1 - np.cos(2 * np.pi * x / L)) if 0 <= x <= L else 0.0

    res = simulate_nonlinear(model, pset, road=CosineBump(h, L, x0=x0), speed=V,
                             duration=0.3, dt=1e-3, rtol=1e-8, atol=1e-12)
    sol, _ = quarter_car_reference(road_h, 0.3, res.t)
    for i, name in enumerate(["z_s", "z_u"]):
        # 1e-5 of the motion, as for the built-in quarter car (see the module docstring)
        assert np.allclose(res.states[name], sol.y[i], atol=1e-5 * np.abs(sol.y[0]).max())
    want = _pairs(sol.t_events[0])
    got = sorted((c["start"], c["end"]) for c in res.stop_contacts if c["stop"] == "bump")
    assert want and len(got) == len(want)
    assert np.allclose(got, want, atol=1e-6)
    assert {c["edge"] for c in res.stop_contacts} == {"K_s"}


def test_a_linear_curve_reproduces_the_linear_graph_model(tmp_path):
    model = _graph_model(tmp_path, "force_rear")
    assert model.schema.corners == {"rear": ("k_s", "c_s")}
    base = "m_s = 118.0\nm_u = 22.0\nk_s = 24000.0\nc_s = 1800.0\nk_t = 190000.0\n"
    linear = (base + "[curves.damper_rear]\nvelocity = [-1.0, 0.0, 2.0]\n"
              "force = [-1800.0, 0.0, 3600.0]\n[curves.spring_rear]\n"
              "deflection = [-0.1, 0.0, 0.1]\nforce = [-2400.0, 0.0, 2400.0]\n")
    curved = ParameterSet.from_toml(model.schema, linear)
    plain = ParameterSet.from_toml(model.schema, base)
    # the tangents are the linear coefficients: every linear analysis is the same
    assert curved.to_dict() == plain.to_dict()
    # and the nonlinear simulation with the curves is the graph's own linear element's
    bump = CosineBump(0.04, 0.5, x0=0.3)
    runs = [simulate_nonlinear(model, p, road=bump, speed=10.0, duration=0.25, dt=1e-3,
                               rtol=1e-10, atol=1e-13) for p in (curved, plain)]
    for name in ("z_s", "z_u"):
        # two integrations of one equation at rtol 1e-10: equal far below the motion
        scale = np.abs(runs[1].states[name]).max()
        assert np.allclose(runs[0].states[name], runs[1].states[name], atol=1e-7 * scale)
    from motovert.suspension.equivalent import equivalent_linearisation

    eq = equivalent_linearisation(model, curved, road_class="C", speed=20.0)
    assert eq.coefficients == pytest.approx({"c_s": 1800.0, "k_s": 24000.0}, rel=1e-12)


def test_inplane_and_graph_file_hardware_refusals(tmp_path):
    from motovert.errors import ParameterError
    from motovert.models import motorcycle_inplane, motorcycle_inplane_rider

    seat = "[bump_stops.seat]\nclearance = 0.02\nk = 1e5\n"
    with pytest.raises(ParameterError, match="unknown suspension corner 'seat' in "
                       r"\[bump_stops.seat\]: model motorcycle_inplane has the corners "
                       "front, rear"):
        ParameterSet.from_toml(motorcycle_inplane.SCHEMA, sport_toml() + seat)
    rider = motorcycle_inplane_rider.SCHEMA
    assert rider.corners == {"front": ("k_sf", "c_sf"), "rear": ("k_sr", "c_sr"),
                             "seat": ("k_r", "c_r")}
    # linear curves along the fork and the shock are the linear set: every linear
    # analysis of the in-plane bike is unchanged
    linear = (f"[curves.damper_front]\nvelocity = [-1.0, 0.0, 1.0]\nforce = "
              f"[{-SPORT['c_sf']}, 0.0, {SPORT['c_sf']}]\n[curves.spring_rear]\n"
              f"deflection = [-0.01, 0.0, 0.02]\nforce = "
              f"[{-0.01 * SPORT['k_sr']}, 0.0, {0.02 * SPORT['k_sr']}]\n")
    plain = ParameterSet.from_toml(motorcycle_inplane.SCHEMA, sport_toml())
    curved = ParameterSet.from_toml(motorcycle_inplane.SCHEMA, sport_toml() + linear)
    assert curved.to_dict() == pytest.approx(plain.to_dict(), rel=1e-15)
    assert curved.hardware.tangents() == pytest.approx({"c_sf": SPORT["c_sf"],
                                                        "k_sr": SPORT["k_sr"]}, rel=1e-15)
    # a graph file without an actuator in parallel with a spring-damper has no corners
    path = tmp_path / "bare.toml"
    path.write_text(QC_GRAPH.replace(
        '  {name = "U_a", type = "force_driver", tail = "U", head = "S", input = "ACTUATOR"},\n',
        ""), encoding="utf-8")
    bare = get_model(str(path))
    base = "m_s = 118.0\nm_u = 22.0\nk_s = 24000.0\nc_s = 1800.0\nk_t = 190000.0\n"
    with pytest.raises(ParameterError, match="model 'file_qc' has no suspension corners"):
        ParameterSet.from_toml(bare.schema, base + "[bump_stops.front]\nclearance = 0.02\n"
                               "k = 1e5\n")
    # the corner is named by its actuator's input
    named = _graph_model(tmp_path, "force_seat")
    with pytest.raises(ParameterError, match="model file_qc has the corners seat"):
        ParameterSet.from_toml(named.schema, base + "[bump_stops.front]\nclearance = 0.02\n"
                               "k = 1e5\n")


def test_planar_graph_corners_need_a_line_force():
    """On a planar graph the actuator that marks a corner must act along the element's
    line (a line_force); a vertical force driver on the same nodes does not."""
    from motovert.graph import (
        LineForce,
        LineSpringDamper,
        PlanarForceDriver,
        PlanarGraph,
        PlanarMass,
    )
    from motovert.models.custom import hardware_corners

    def graph(actuator):
        g = PlanarGraph("Q", nodes=["A", "B"], name="two_masses")
        g.add(PlanarMass("M1", "Q", "A", m=sp.Symbol("m_1")))
        g.add(PlanarMass("M2", "Q", "B", m=sp.Symbol("m_2")))
        g.add(LineSpringDamper("K", "A", "B", k=sp.Symbol("k"), c=sp.Symbol("c")))
        g.add(actuator)
        return g

    keys = {"m_1", "m_2", "k", "c"}
    along = graph(LineForce("U", "A", "B", input="force_rear"))
    assert hardware_corners(along, keys) == {"rear": ("k", "c")}
    vertical = graph(PlanarForceDriver("U", "A", "B", input="force_rear", direction="z"))
    assert hardware_corners(vertical, keys) == {}
    # a spring-damper whose stiffness is not a single parameter carries no hardware
    assert hardware_corners(along, keys - {"k"}) == {}


def test_cli_simulates_a_graph_file_with_hardware(tmp_path, capsys):
    import json

    from test_suspension_simulation import QC_TOML

    from motovert.cli import main

    path = tmp_path / "qc_force.toml"
    path.write_text(QC_GRAPH.replace("ACTUATOR", "force"), encoding="utf-8")
    params = tmp_path / "hardware.toml"
    params.write_text(QC_TOML, encoding="utf-8")
    status = main(["simulate", "--nonlinear", "--model", str(path), "--params", str(params),
                   "--road", "bump", "--height", "0.07", "--length", "0.5", "--speed", "10",
                   "--duration", "0.3", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert status == 0
    contacts = {(c["corner"], c["edge"], c["stop"]) for c in out["stop_contacts"]}
    assert ("rear", "K_s", "bump") in contacts and {c[:2] for c in contacts} == {("rear", "K_s")}
    status = main(["modes", "--model", str(path), "--params", str(params)])
    assert status == 0
    assert capsys.readouterr().out.startswith("linearisation: tangent at the static position")
