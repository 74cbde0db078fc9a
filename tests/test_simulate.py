"""Tests of motovert.simulate: linear and nonlinear time simulation over road profiles.

Independent references (each test names its own):

* closed form: the base-excited mass-spring-damper ``m z'' + c (z' - r') + k (z - r) = 0``
  under a road step h has ``z/h = 1 - exp(-zeta w t) (cos(w_d t) - zeta w / w_d sin(w_d t))``
  (the Laplace transform of ``H(s) = (c s + k)/(m s^2 + c s + k)`` times h/s);
* hand-written quarter-car equations integrated with a plain ``scipy.integrate.solve_ivp``
  in this file (no motovert code in the right-hand side);
* ``tests/references/lagrangian.py::motorcycle_nonlinear_rhs``: the full nonlinear
  motorcycle with unilateral tyres derived by Lagrange's method (sympy.physics.mechanics);
* conservation of energy ``T + V`` (kinetic, spring with preload, gravity) written out by
  hand for the undamped motorcycle.

Tolerances are justified where they are used.  The two error sources are
``forced_response``'s input interpolation (linear between samples: relative error up to
``(omega dt)^2 / 8`` for a road component of angular frequency omega) and the tolerances of
``solve_ivp``.
"""

import doctest
import json
import math

import numpy as np
import pytest
import sympy as sp
from matplotlib.figure import Figure
from references.lagrangian import MOTORCYCLE_PARAMS, motorcycle_nonlinear_rhs
from scipy.integrate import solve_ivp

import motovert.simulate as simulate_pkg
from motovert.errors import InputError, MotovertError
from motovert.graph import ForceDriver, LinearGraph, Mass, MotionDriver, Tire
from motovert.models import Output, Schema, Spec, VehicleModel, get_model
from motovert.profiles import CosineBump, Samples, Sine, Step
from motovert.road import harmonic_profile
from motovert.simulate import (
    RandomRoad,
    SimulationResult,
    check_time_step,
    lift_off_intervals,
    road_from_spec,
    simulate,
    simulate_linear,
    simulate_nonlinear,
    time_grid,
)
from motovert.simulate import linear as linear_mod
from motovert.simulate import nonlinear as nonlinear_mod
from motovert.simulate import result as result_mod
from motovert.simulate import roads as roads_mod

G = 9.80665


def _rel(a, b):
    """Largest difference relative to the largest value of the reference b."""
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))) / np.max(np.abs(b)))


# --------------------------------------------------------------------------- a 1-DOF model
def _single_mass_model():
    """A mass m on a tyre (k, c) over the road: the base-excited oscillator, as a model."""
    m, k, c, g, F = sp.symbols("m k c g F_t")
    graph = LinearGraph("Q", nodes=["A", "P"], name="single_mass")
    graph.add(MotionDriver("N", "Q", "P", input="road"))
    graph.add(Mass("M", "Q", "A", m=m, coordinate="z"))
    graph.add(Tire("K", "P", "A", k=k, c=c, preload=F))
    graph.add(ForceDriver("W", "Q", "A", value=-m * g))
    schema = Schema("single_mass", {"m": Spec("mass", "kg"), "k": Spec("stiffness", "N/m"),
                                    "c": Spec("damping", "N s/m", "nonnegative")})

    def outputs(model):
        z, zdd = sp.Symbol("z"), sp.Symbol("z_ddot")
        return [Output("z", z, "m", "height"), Output("acc", zdd, "m/s^2", "acceleration"),
                Output("load", model.eom.through["K"], "N", "dynamic tyre load")]

    sets = {"test": ({"m": 100.0, "k": 1.0e4, "c": 400.0}, "zeta = 0.2, w = 10 rad/s")}
    return VehicleModel("single_mass", graph, [F], schema, sets, "test", ["z"], outputs)


@pytest.fixture(scope="module")
def single():
    return _single_mass_model()


def _closed_form_step(t, h, m=100.0, k=1.0e4, c=400.0):
    w = math.sqrt(k / m)
    zeta = c / (2 * math.sqrt(k * m))
    wd = w * math.sqrt(1 - zeta**2)
    t = np.asarray(t)
    z = h * (1 - np.exp(-zeta * w * t) * (np.cos(wd * t) - zeta * w / wd * np.sin(wd * t)))
    return np.where(t >= 0, z, 0.0)


def test_single_mass_step_response_equals_closed_form(single):
    # forced_response is exact (matrix exponential) for an input constant between samples;
    # the step sits at t = 0, so the only error is round-off: 1e-9 of h is generous.
    h = 0.01
    res = simulate_linear(single, road=Step(h), speed=1.0, duration=3.0, dt=1e-3)
    z = _closed_form_step(res.t, h)
    assert np.max(np.abs(res["z"] - z)) < 1e-9 * h
    # The tyre damper's impulse c h gives the mass the initial velocity c h / m.
    assert res.states["z_dot"][0] == pytest.approx(400.0 * h / 100.0, rel=1e-12)


def test_single_mass_nonlinear_step_between_samples_equals_closed_form(single):
    # A sharp step met at t0 = 0.5005 s, between two output samples: the integrator stops
    # there and adds the damper impulse, so the response is the closed form shifted by t0
    # (solve_ivp rtol 1e-10: errors ~1e-9 of h).
    h, t0 = 0.01, 0.5005
    res = simulate_nonlinear(single, road=Step(h, x0=t0), speed=1.0, duration=2.0, dt=1e-3,
                             rtol=1e-10, atol=1e-13)
    assert np.max(np.abs(res["z"] - _closed_form_step(res.t - t0, h))) < 1e-7 * h
    assert res.lift_off == []


def test_single_mass_linear_step_between_samples_is_resolved_to_one_step(single):
    # forced_response takes the road as linear between samples: a step between two
    # samples becomes a ramp over one dt, i.e. a time shift of at most dt.  The error is
    # then at most max|z'| dt ~ (c h / m + w h) dt.
    h, t0, dt = 0.01, 0.5005, 1e-3
    res = simulate_linear(single, road=Step(h, x0=t0), speed=1.0, duration=2.0, dt=dt)
    bound = (400.0 * h / 100.0 + 10.0 * h) * dt
    assert np.max(np.abs(res["z"] - _closed_form_step(res.t - t0, h))) < bound


# --------------------------------------------------------------------------- quarter car
QCAR = {"m_s": 118.0, "m_u": 22.0, "k_s": 24000.0, "c_s": 1800.0, "k_t": 190000.0,
        "c_t": 300.0}


def _bump(x, h, length, x0):
    s = x - x0
    inside = (s >= 0) & (s <= length)
    r = np.where(inside, 0.5 * h * (1 - np.cos(2 * np.pi * s / length)), 0.0)
    slope = np.where(inside, 0.5 * h * (2 * np.pi / length) * np.sin(2 * np.pi * s / length),
                     0.0)
    return r, slope


def _quarter_car_reference(t, h, length, x0, speed, p=QCAR):
    """Hand-written quarter car with tyre damping, integrated by plain solve_ivp."""
    ms, mu, ks, cs, kt, ct = (p[k] for k in ("m_s", "m_u", "k_s", "c_s", "k_t", "c_t"))

    def rhs(time, y):
        zs, zu, vs, vu = y
        r, slope = _bump(speed * time, h, length, x0)
        rd = speed * slope
        fs = ks * (zs - zu) + cs * (vs - vu)
        ft = kt * (r - zu) + ct * (rd - vu)
        return [vs, vu, -fs / ms, (fs + ft) / mu]

    sol = solve_ivp(rhs, (t[0], t[-1]), [0, 0, 0, 0], t_eval=t, rtol=1e-11, atol=1e-14,
                    max_step=1e-3)
    zs, zu, vs, vu = sol.y
    r, slope = _bump(speed * t, h, length, x0)
    rd = speed * slope
    fs = ks * (zs - zu) + cs * (vs - vu)
    return {"z_s": zs, "z_u": zu, "travel": zs - zu, "susp_force": -fs,
            "tire_force": kt * (r - zu) + ct * (rd - vu), "acc_s": -fs / ms}


@pytest.fixture(scope="module")
def qcar_reference():
    t = np.arange(1001) * 1e-3
    return _quarter_car_reference(t, 0.005, 0.5, 0.5, 10.0)


def test_quarter_car_linear_bump_equals_handwritten_solve_ivp(qcar_reference):
    # Road component omega = 2 pi V / L = 126 rad/s; with dt/10 the input interpolation
    # error is at most (omega dt / 10)^2 / 8 = 2e-5 of the bump: tolerance 1e-4 of the peak.
    res = simulate_linear("quarter_car", QCAR, road=CosineBump(0.005, 0.5, x0=0.5), speed=10.0,
                          duration=1.0, dt=1e-3, substeps=10)
    for name, ref in qcar_reference.items():
        assert _rel(res[name], ref) < 1e-4, name


def test_quarter_car_nonlinear_bump_equals_handwritten_solve_ivp(qcar_reference):
    # The quarter car is linear (no pitch) and over a 5 mm bump its tyre stays loaded, so
    # the nonlinear integration solves the same equations: only the solver tolerances
    # (rtol 1e-10 against 1e-11) differ.
    res = simulate_nonlinear("quarter_car", QCAR, road=CosineBump(0.005, 0.5, x0=0.5),
                             speed=10.0, duration=1.0, dt=1e-3, rtol=1e-10, atol=1e-13)
    assert res.lift_off == []
    for name, ref in qcar_reference.items():
        assert _rel(res[name], ref) < 1e-5, name


def test_linear_realised_outputs_equal_output_rows(qcar_reference):
    # With tyre damping the tyre load is not realisable by the state space (it depends on
    # road velocity directly): it comes from the output rows.  The others come from
    # forced_response: both routes must agree on the outputs the state space has.
    res = simulate_linear("quarter_car", QCAR, road=CosineBump(0.01, 0.5, x0=0.5),
                          speed=10.0, duration=1.0, dt=1e-3)
    model = get_model("quarter_car")
    num = model.numeric(QCAR)
    maps = model.output_maps(num)
    q = np.vstack([res.states["z_s"], res.states["z_u"]])
    qd = np.vstack([res.states["z_s_dot"], res.states["z_u_dot"]])
    r, rd = res.inputs["road"][None], res.inputs["road_vel"][None]
    qdd = np.linalg.solve(num.M, -num.K @ q - num.C @ qd + num.E_road @ r
                          + num.E_road_vel @ rd)
    y = linear_mod._rows_apply(maps, q, qd, qdd, r, rd, np.zeros((1, q.shape[1])))
    for i, name in enumerate(model.output_names):
        assert np.allclose(res[name], y[i], rtol=1e-9, atol=1e-9 * np.max(np.abs(y[i]))), name


# --------------------------------------------------------------------------- motorcycle
SPORT = get_model("motorcycle").params("sport").to_dict()


def test_linear_and_nonlinear_agree_for_a_1mm_bump():
    # A 1 mm bump pitches the body by ~5e-4 rad: the geometric nonlinearity (sin, cos of
    # the arms, the static preloads' torque through cos) is of relative order theta ~ 1e-3
    # at most, the input interpolation with substeps 10 of order 2e-5.
    road = CosineBump(0.001, 0.5, x0=1.0)
    lin = simulate_linear("motorcycle", road=road, speed=10.0, duration=1.5, substeps=10)
    nl = simulate_nonlinear("motorcycle", road=road, speed=10.0, duration=1.5)
    assert nl.lift_off == [] and lin.lift_off == []
    for name in lin.outputs:
        assert _rel(nl[name], lin[name]) < 1e-3, name


@pytest.fixture(scope="module")
def big_bump():
    road = CosineBump(0.08, 0.3)
    kw = dict(road=road, speed=20.0, duration=0.6, dt=1e-3)
    return simulate_linear("motorcycle", **kw), simulate_nonlinear("motorcycle", **kw)


def test_large_bump_lifts_the_wheels_off(big_bump):
    lin, nl = big_bump
    static = get_model("motorcycle").static_loads()["forces"]
    # Nonlinear: the tyre cannot pull, so its load never drops below zero: the dynamic
    # load bottoms out at minus the static load, while the linear tyre pulls far beyond it.
    for tyre, edge in (("front", "K1"), ("rear", "K2")):
        assert nl.min(f"tire_force_{tyre}") == pytest.approx(-static[edge], abs=1e-6)
        assert lin.min(f"tire_force_{tyre}") < -1.5 * static[edge]
    tyres = [item["tire"] for item in nl.lift_off]
    assert tyres[:2] == ["front", "rear"]
    front = nl.lift_off[0]
    assert front["edge"] == "K1" and front["landed"]
    assert front["duration"] == pytest.approx(front["end"] - front["start"])
    # The front wheel leaves the ground as it runs off the bump (the bump lasts 15 ms).
    assert 0.005 < front["start"] < 0.02
    # Without the tyre pulling it back the wheel flies higher and longer than the linear
    # model predicts, and the linear model flags its own invalidity over shorter spans.
    assert nl.max("z_uf") > lin.max("z_uf")
    assert nl.lift_off[0]["duration"] > lin.lift_off[0]["duration"]
    assert [item["tire"] for item in lin.lift_off][:2] == ["front", "rear"]


def test_nonlinear_equals_independent_lagrangian_with_unilateral_tyres():
    # tests/references/lagrangian.py derives the same nonlinear motorcycle by Lagrange's
    # method with max(F, 0) tyres; both integrated tightly (rtol 1e-10, 1e-11) over the
    # lift-off bump, the road evaluated exactly in both.  The kinks of max(F, 0) limit
    # the solvers to ~1e-8 of the peak: tolerance 1e-6.
    params = {**SPORT, "c_tf": 150.0, "c_tr": 150.0, "g": G}
    bump_h, bump_l, speed = 0.08, 0.3, 20.0
    res = simulate_nonlinear("motorcycle", params={k: params[k] for k in SPORT}, road=CosineBump(
        bump_h, bump_l), speed=speed, duration=0.4, dt=1e-3, rtol=1e-10, atol=1e-13)
    rhs = motorcycle_nonlinear_rhs({k: params[k] for k in (*MOTORCYCLE_PARAMS, "g")},
                                   unilateral=True)
    wheelbase = params["a"] + params["b"]

    def road(x):
        r, slope = _bump(np.array(x), bump_h, bump_l, 0.0)
        return float(r), float(speed * slope)

    def f(t, y):
        rf, rfd = road(speed * t)
        rr, rrd = road(speed * t - wheelbase)
        return rhs(t, y, rf, rfd, rr, rrd)

    sol = solve_ivp(f, (0, res.t[-1]), np.zeros(8), t_eval=res.t, rtol=1e-11, atol=1e-13,
                    max_step=1e-3)
    assert len(res.lift_off) >= 2
    for i, name in enumerate(("z_s", "theta", "z_uf", "z_ur")):
        assert _rel(res[name], sol.y[i]) < 1e-6, name


def _undamped():
    return {**SPORT, "c_sf": 0.0, "c_sr": 0.0, "c_tf": 0.0, "c_tr": 0.0}


X0 = {"z_s": 0.01, "theta": 0.01, "z_uf": 0.002, "z_ur": -0.002, "z_uf_dot": 0.1}
FLAT = Samples([0.0, 1.0], [0.0, 0.0])


def test_energy_is_conserved_without_dampers_linear():
    # Free vibration of M q'' + K q = 0: E = q'^T M q' / 2 + q^T K q / 2.  forced_response
    # propagates with the exact matrix exponential: E drifts by round-off only (1e-10).
    params = _undamped()
    res = simulate_linear("motorcycle", params, road=FLAT, speed=10.0, duration=3.0, x0=X0)
    num = get_model("motorcycle").numeric(params)
    q = np.vstack([res.states[c] for c in ("z_s", "theta", "z_uf", "z_ur")])
    qd = np.vstack([res.states[f"{c}_dot"] for c in ("z_s", "theta", "z_uf", "z_ur")])
    energy = 0.5 * np.einsum("it,ij,jt->t", qd, num.M, qd) + 0.5 * np.einsum(
        "it,ij,jt->t", q, num.K, q)
    assert np.ptp(energy) < 1e-10 * energy[0]
    assert np.ptp(res["z_s"]) > 0.01   # it does vibrate


def test_energy_is_conserved_without_dampers_nonlinear():
    # Exact energy of the nonlinear undamped motorcycle, by hand: kinetic energy, each
    # preloaded spring's k x^2 / 2 - P x (extension x, compressive preload P) and gravity
    # m g z.  Conserved up to the solver tolerance (rtol 1e-10: drift < 1e-7 of E).
    p = _undamped()
    res = simulate_nonlinear("motorcycle", p, road=FLAT, speed=10.0, duration=3.0, x0=X0,
                             unilateral=False, rtol=1e-10, atol=1e-13)
    s = res.states
    zs, th, zf, zr = (s[c] for c in ("z_s", "theta", "z_uf", "z_ur"))
    kinetic = 0.5 * (p["m_s"] * s["z_s_dot"] ** 2 + p["I_y"] * s["theta_dot"] ** 2
                     + p["m_uf"] * s["z_uf_dot"] ** 2 + p["m_ur"] * s["z_ur_dot"] ** 2)
    wb = p["a"] + p["b"]
    w_s, w_f, w_r = p["m_s"] * G, p["m_uf"] * G, p["m_ur"] * G
    P_sf, P_sr = w_s * p["b"] / wb, w_s * p["a"] / wb
    P_tf, P_tr = P_sf + w_f, P_sr + w_r
    springs = [(p["k_sf"], P_sf, zs + p["a"] * np.sin(th) - zf),
               (p["k_sr"], P_sr, zs - p["b"] * np.sin(th) - zr),
               (p["k_tf"], P_tf, zf), (p["k_tr"], P_tr, zr)]
    potential = sum(0.5 * k * x**2 - P * x for k, P, x in springs)
    potential = potential + w_s * zs + w_f * zf + w_r * zr
    energy = kinetic + potential
    assert np.ptp(energy) < 1e-7 * np.max(np.abs(kinetic))
    assert np.ptp(th) > 0.01


def test_rear_wheel_meets_the_road_a_plus_b_over_v_later():
    res = simulate_linear("motorcycle", road=CosineBump(0.01, 0.5), speed=14.0, duration=0.5)
    delay = (SPORT["a"] + SPORT["b"]) / 14.0       # 0.1 s = 100 samples
    k = round(delay / res.dt)
    assert np.allclose(res.inputs["road_rear"][k:], res.inputs["road_front"][:-k], atol=1e-15)
    assert np.allclose(res.inputs["road_front"][0], 0.0)


def test_undamped_free_vibration_linear_agrees_with_nonlinear_for_small_amplitude():
    # Both from the same small initial state: the nonlinear terms are of relative order
    # theta ~ 1e-4 here.
    x0 = {k: v * 0.01 for k, v in X0.items()}
    kw = dict(road=FLAT, speed=10.0, duration=1.0, x0=x0)
    lin = simulate_linear("motorcycle", **kw)
    nl = simulate_nonlinear("motorcycle", **kw, rtol=1e-10, atol=1e-14)
    for name in ("z_s", "theta", "z_uf", "susp_force_front", "tire_force_rear"):
        assert _rel(nl[name], lin[name]) < 1e-3, name


# --------------------------------------------------------------------------- inputs
def test_actuator_force_deflects_the_suspension_by_u_over_k():
    # A constant force u pushing body and wheel apart extends the suspension by u / k_s in
    # the steady state (the tyre carries the unchanged weight).
    u = 120.0
    kw = dict(road=FLAT, speed=10.0, duration=4.0, forces={"force": lambda t: u})
    for res in (simulate_linear("quarter_car", **kw), simulate_nonlinear("quarter_car", **kw)):
        assert res["travel"][-1] == pytest.approx(u / 24000.0, rel=1e-5)
        assert res["tire_force"][-1] == pytest.approx(0.0, abs=1e-3)
        assert res.inputs["force"][-1] == u


def test_random_road_starts_from_equilibrium_on_the_road():
    road = RandomRoad("B", seed=4, n_waves=200)
    res = simulate_linear("motorcycle", road=road, speed=20.0, duration=0.01)
    model = get_model("motorcycle")
    num = model.numeric()
    r0 = np.array([res.inputs["road_front"][0], res.inputs["road_rear"][0]])
    q0 = np.linalg.solve(num.K, num.E_road @ r0)
    assert np.allclose([res.states[c][0] for c in model.coordinates], q0, rtol=1e-12)
    assert abs(r0[0]) > 1e-4            # the road really is not at 0 there


def test_random_road_linear_and_nonlinear_agree_on_a_smooth_road():
    # Class A at 10 m/s keeps both tyres loaded; the nonlinear terms stay below 1e-2 of
    # the response and the input interpolation error is (omega dt)^2 / 8 < 1e-2 for
    # the strongest (low-frequency) components.
    road = RandomRoad("A", seed=2, n_waves=300)
    kw = dict(road=road, speed=10.0, duration=2.0)
    lin, nl = simulate_linear("motorcycle", **kw), simulate_nonlinear("motorcycle", **kw)
    assert nl.lift_off == []
    for name in ("z_s", "theta", "susp_force_front", "susp_force_rear"):
        assert _rel(nl[name], lin[name]) < 2e-2, name


def test_random_road_is_the_road_modules_harmonic_profile():
    road = RandomRoad("C", seed=11, n_waves=300)
    x = np.linspace(-5.0, 300.0, 4001)           # evenly spaced: the fast path
    ref = harmonic_profile(x, "C", seed=11, n_waves=300)
    assert np.max(np.abs(road.height(x) - ref)) < 1e-13
    xr = np.random.default_rng(1).uniform(0, 300, 40)   # uneven: the direct sum
    assert np.max(np.abs(road.height(xr) - harmonic_profile(xr, "C", seed=11,
                                                            n_waves=300))) < 1e-13
    # The slope is the derivative of the height (central difference, h = 1e-5 m: the
    # truncation error h^2/6 max|r'''| is below 1e-6 here).
    h = 1e-5
    fd = (road.height(xr + h) - road.height(xr - h)) / (2 * h)
    assert np.max(np.abs(road.slope(xr) - fd)) < 1e-6


def test_random_road_round_trips_through_to_dict_and_its_seed():
    road = road_from_spec("iso", road_class="d", seed=5, n_waves=50)
    spec = road.to_dict()
    assert spec["kind"] == "iso" and spec["road_class"] == "D" and spec["seed"] == 5
    again = road_from_spec(**spec)
    x = np.linspace(0, 10, 7)
    assert np.array_equal(again.height(x), road.height(x))
    drawn = RandomRoad("A", seed=None, n_waves=10)
    assert isinstance(drawn.seed, int)
    assert np.array_equal(RandomRoad(**{k: v for k, v in drawn.to_dict().items()
                                        if k != "kind"}).height(x), drawn.height(x))


def test_hermite_table_is_exact_at_nodes_and_fourth_order_between():
    road = Sine(0.01, wavelength=2.0)
    sig = roads_mod.RoadSignals(road, 10.0, ["road"])
    t = np.arange(201) * 1e-3
    r, rd = sig.sample(t)
    table = roads_mod.HermiteTable(t, r, rd)
    assert table.at(t[37])[0][0] == pytest.approx(r[0, 37], abs=1e-17)
    fine = np.linspace(0.0, 0.2, 2001)
    got = np.array([table.at(x)[0][0] for x in fine])
    omega = 2 * np.pi * 10.0 / 2.0
    assert np.max(np.abs(got - sig.sample(fine)[0][0])) < 0.01 * (omega * 1e-3) ** 4 / 384


def test_road_jumps_are_found():
    sig = roads_mod.RoadSignals(Step(0.02, x0=1.0), 10.0, ["f", "r"], 1.5)
    assert sig.jumps(1.0) == [(0.1, 0, 0.02), (0.25, 1, 0.02)]
    assert roads_mod.RoadSignals(CosineBump(0.02, 1.0), 10.0, ["f"]).jumps(1.0) == []
    sine = roads_mod.RoadSignals(Sine(0.01, 2.0, phase=np.pi / 2, x0=0.5), 5.0, ["f"])
    assert sine.jumps(1.0) == [(0.1, 0, pytest.approx(0.01))]


def test_jump_impulse_of_a_damped_tyre_only_pushes_when_unilateral(single):
    # A sharp step down by h: a bilateral damped tyre would pull the mass down with the
    # impulse c h; a unilateral one cannot pull, so the mass starts at rest.
    down = Step(-0.01)
    a = simulate_nonlinear(single, road=down, speed=1.0, duration=0.05, unilateral=False)
    b = simulate_nonlinear(single, road=down, speed=1.0, duration=0.05, unilateral=True)
    assert a.states["z_dot"][0] == pytest.approx(-400.0 * 0.01 / 100.0)
    assert b.states["z_dot"][0] == 0.0


# --------------------------------------------------------------------------- result object
@pytest.fixture(scope="module")
def bump_result():
    return simulate_linear("motorcycle", road=CosineBump(0.005, 0.5), speed=10.0, duration=1.0)


def test_result_summaries_and_to_dict(bump_result):
    res = bump_result
    model = get_model("motorcycle")
    d = res.to_dict()
    assert {"t_end", "dt", "max", "min", "rms", "lift_off"} <= set(d)
    assert d["t_end"] == pytest.approx(1.0) and d["dt"] == pytest.approx(1e-3)
    for key in ("max", "min", "rms"):
        assert list(d[key]) == model.output_names
    y = res["susp_force_front"]
    assert d["max"]["susp_force_front"] == np.max(y)
    assert d["rms"]["susp_force_front"] == pytest.approx(np.sqrt(np.mean(y**2)))
    assert res.peak("theta") == np.max(np.abs(res["theta"]))
    assert res.peak_time("theta") == res.t[np.argmax(np.abs(res["theta"]))]
    json.dumps(d, allow_nan=False)
    assert d["units"]["theta"] == "rad" and d["nonlinear"] is False
    assert "no lift-off" in res.table()
    with pytest.raises(KeyError, match="no output 'nope'"):
        res.peak("nope")


def test_absolute_values_add_static_loads_and_sag(bump_result):
    model = get_model("motorcycle")
    loads = model.static_loads()
    res = simulate_linear("motorcycle", road=CosineBump(0.005, 0.5), speed=10.0, duration=1.0,
                          absolute=True)
    assert res.absolute
    assert res.static["tire_force_front"] == pytest.approx(loads["forces"]["K1"], rel=1e-12)
    assert res.static["susp_force_rear"] == pytest.approx(loads["forces"]["K3"], rel=1e-12)
    assert res.static["travel_front"] == pytest.approx(-loads["sag"]["K4"], rel=1e-12)
    assert res.static["z_uf"] == pytest.approx(-loads["sag"]["K1"], rel=1e-12)
    assert res.static["acc_s"] == 0.0
    for name in model.output_names:
        assert np.allclose(res[name], bump_result[name] + res.static[name], rtol=0,
                           atol=1e-12 * max(1.0, abs(res.static[name])))
        assert np.allclose(res.deviations()[name], bump_result[name], atol=1e-9)
    assert np.allclose(bump_result.absolute_values()["z_s"], res["z_s"])


def test_to_csv_writes_every_output_atomically(bump_result, tmp_path):
    path = tmp_path / "run.csv"
    assert bump_result.to_csv(path) == path
    header = path.read_text().splitlines()[0]
    assert header.startswith("t [s],z_s [m],theta [rad]")
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    assert data.shape == (bump_result.t.size, 1 + len(bump_result.outputs))
    assert np.allclose(data[:, 0], bump_result.t)
    assert np.allclose(data[:, 2], bump_result["theta"], rtol=1e-9, atol=1e-15)
    assert [p.name for p in tmp_path.iterdir()] == ["run.csv"]   # no temporary left


def test_lift_off_intervals_interpolate_the_crossings():
    t = np.arange(6.0)
    load = np.array([1.0, -1.0, -1.0, 3.0, 1.0, -1.0])
    got = lift_off_intervals(t, load, "front", "K1")
    assert got[0] == {"tire": "front", "edge": "K1", "start": 0.5, "end": 2.25,
                      "duration": 1.75, "landed": True}
    assert got[1]["start"] == 4.5 and got[1]["end"] == 5.0 and not got[1]["landed"]
    assert lift_off_intervals(t, np.ones(6), "rear", "K2") == []
    assert lift_off_intervals(t, -np.ones(6), "rear", "K2")[0]["start"] == 0.0


# --------------------------------------------------------------------------- plot
def test_plot_draws_the_papers_panels(bump_result):
    fig = bump_result.plot()
    axes = fig.axes
    assert [ax.get_title() for ax in axes] == ["suspension forces", "pitch angle",
                                               "displacements"]
    lines = [ax.get_lines() for ax in axes]
    assert np.allclose(lines[0][0].get_ydata(), bump_result["susp_force_front"])
    assert np.allclose(lines[0][1].get_ydata(), bump_result["susp_force_rear"])
    assert np.allclose(lines[1][0].get_ydata(), np.degrees(bump_result["theta"]))
    assert np.allclose(lines[2][0].get_ydata(), bump_result["z_front"] * 1e3)
    assert np.allclose(lines[2][1].get_ydata(), bump_result["z_rear"] * 1e3)
    assert np.allclose(lines[2][0].get_xdata(), bump_result.t)
    assert axes[1].get_ylabel() == "pitch [deg]" and axes[2].get_ylabel() == "displacement [mm]"


def test_plot_shades_lift_off_and_adapts_to_the_quarter_car(big_bump):
    _, nl = big_bump
    fig = nl.plot()
    patches = fig.axes[0].patches
    assert len(patches) == len(nl.lift_off)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert "front lift-off" in labels and "rear lift-off" in labels
    q = simulate_linear("quarter_car", road=CosineBump(0.01, 0.5), speed=10.0, duration=0.5)
    axes = q.plot(fig=Figure()).axes
    assert [ax.get_title() for ax in axes] == ["suspension forces", "tyre load",
                                               "displacements"]
    assert np.allclose(axes[1].get_lines()[0].get_ydata(), q["tire_force"])
    assert np.allclose(axes[2].get_lines()[1].get_ydata(), q["z_u"] * 1e3)


# --------------------------------------------------------------------------- errors
@pytest.mark.parametrize(("kw", "match"), [
    ({"duration": 0.0}, r"simulation duration T must be > 0 \[s\], got 0.0"),
    ({"duration": -1.0}, r"simulation duration T must be > 0 \[s\], got -1.0"),
    ({"dt": 0.0}, r"time step dt must be > 0 \[s\], got 0.0"),
    ({"dt": -1e-3}, r"time step dt must be > 0 \[s\]"),
    ({"dt": float("nan")}, r"time step dt must be finite \[s\]"),
    ({"dt": 2.0}, r"time step dt = 2 s must not exceed the simulation duration T = 1 s"),
    ({"speed": 0.0}, r"forward speed V must be > 0 \[m/s\], got 0.0"),
    ({"road": "bump"}, r"road must be a road profile"),
    ({"x0": [0.0, 1.0]}, r"initial state x0 must hold 8 values \[q, q'\]"),
    ({"x0": {"zs": 1.0}}, r"unknown initial state name\(s\) 'zs'; valid: z_s, theta"),
    ({"forces": {"force_middle": abs}}, r"unknown force input\(s\) 'force_middle'"),
    ({"forces": {"force_front": 3.0}}, r"force input 'force_front' must be a function"),
])
@pytest.mark.parametrize("nonlinear", [False, True])
def test_bad_inputs_raise_clear_errors(kw, match, nonlinear):
    args = dict(road=CosineBump(0.01, 0.5), speed=10.0, duration=1.0, dt=1e-3)
    args.update(kw)
    with pytest.raises(InputError, match=match):
        simulate("motorcycle", nonlinear=nonlinear, **args)


def test_time_step_too_large_for_the_fastest_mode_names_the_numbers():
    # The sport bike's fastest mode is the front wheel hop at 16.9 Hz: dt <= 1/169 s.
    with pytest.raises(InputError, match=r"time step dt = 0.01 s is too large for the fastest "
                                         r"mode \(front hop, 16.9 Hz\): it needs dt <= "
                                         r"1/\(10 f\) = 0.005916 s"):
        simulate("motorcycle", road=CosineBump(0.01, 0.5), speed=10.0, duration=1.0, dt=0.01)
    assert check_time_step(get_model("motorcycle"), None, 0.005) == pytest.approx(0.005916,
                                                                                 rel=1e-3)
    # It can be turned off on purpose (a 1.5 m bump at 10 m/s is resolved by dt = 0.01 s:
    # 1/(10 f) = 0.015 s for its f = V / L = 6.7 Hz, so the road check leaves dt alone).
    res = simulate_linear("motorcycle", road=CosineBump(0.005, 1.5), speed=10.0, duration=1.0,
                          dt=0.01, check_dt=False, refine=False)
    assert res.dt == pytest.approx(0.01)


def test_solver_options_are_checked():
    road = CosineBump(0.01, 0.5)
    with pytest.raises(InputError, match="unknown solve_ivp method 'Euler'"):
        simulate_nonlinear("quarter_car", road=road, speed=10.0, duration=0.1, method="Euler")
    with pytest.raises(InputError, match="unknown road evaluation 'spline'"):
        simulate_nonlinear("quarter_car", road=road, speed=10.0, duration=0.1,
                           road_eval="spline")
    with pytest.raises(InputError, match="relative tolerance rtol must be > 0"):
        simulate_nonlinear("quarter_car", road=road, speed=10.0, duration=0.1, rtol=0)
    with pytest.raises(InputError, match="substeps must be a whole number >= 1, got 0"):
        simulate_linear("quarter_car", road=road, speed=10.0, duration=0.1, substeps=0)
    with pytest.raises(InputError, match="random road seed must be an integer >= 0"):
        RandomRoad("C", seed=-1)


def test_errors_are_motovert_errors_and_value_errors():
    with pytest.raises(MotovertError):
        time_grid(1.0, 0.0)
    with pytest.raises(ValueError):
        time_grid(-1.0, 1e-3)
    assert time_grid(1.0, 0.3).tolist() == pytest.approx([0.0, 0.3, 0.6, 0.9])
    assert time_grid(1.0, 0.25)[-1] == 1.0


def test_exact_and_table_road_evaluations_agree():
    road = CosineBump(0.01, 0.5, x0=0.3)
    kw = dict(road=road, speed=10.0, duration=0.5, rtol=1e-10, atol=1e-13)
    a = simulate_nonlinear("motorcycle", **kw, road_eval="exact")
    b = simulate_nonlinear("motorcycle", **kw, road_eval="table")
    # cubic Hermite error (omega dt)^4 / 384 = 6e-7 of the bump, omega = 126 rad/s
    assert _rel(b["z_uf"], a["z_uf"]) < 1e-5


def test_nonlinear_system_is_lambdified_once_per_model():
    model = get_model("quarter_car")
    assert nonlinear_mod.nonlinear_system(model) is nonlinear_mod.nonlinear_system(model)
    sys = nonlinear_mod.nonlinear_system(get_model("motorcycle"))
    assert sys.constant_mass and sys.tyre_names == ["K1", "K2"]


def test_half_car_without_tyres_simulates_and_never_lifts_off():
    # The half car has spring-dampers straight to the road (no Tire edges): no lift-off
    # bookkeeping, and its damper takes the road velocity directly.
    kw = dict(road=CosineBump(0.005, 0.5), speed=10.0, duration=1.0)
    lin = simulate_linear("half_car", substeps=10, **kw)
    nl = simulate_nonlinear("half_car", **kw)
    assert lin.lift_off == [] and nl.lift_off == []
    assert _rel(nl["theta"], lin["theta"]) < 2e-3


def test_docstring_examples_run():
    for module in (simulate_pkg, linear_mod, nonlinear_mod, result_mod, roads_mod):
        result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
        assert result.failed == 0, module.__name__


def test_result_is_a_simulation_result(bump_result):
    assert isinstance(bump_result, SimulationResult)
    assert bump_result.output_names == get_model("motorcycle").output_names


def test_sample_limit_message_is_short_at_absurd_steps():
    # 2 s at 1e-302 s is ~2e302 samples: the message states it in three digits, not 300.
    with pytest.raises(InputError, match=r"gives 2e\+302 samples, more than") as info:
        time_grid(2.0, 1e-302)
    assert len(str(info.value)) < 200
    with pytest.raises(InputError, match="gives 20000001 samples"):
        time_grid(2.0, 1e-7)
