"""The nonlinear simulation with suspension hardware against equations written out here.

Each reference is Newton's second law of the vehicle typed in by hand (its own statics
for the preloads, the cosine bump in closed form) and integrated by
``scipy.integrate.solve_ivp`` (DOP853, rtol 1e-9) with its own events for the stop
contacts.  motovert formulates the same vehicle from its linear graph, cuts the
hardware suspensions out as force drivers and integrates with its compiled
Dormand-Prince code, restarting at every stop contact (rtol 1e-8); they agree to the
integrators' accuracy: 1e-5 of the motion (motovert's local error ~1e-8 accumulated
over a few thousand steps, plus its O(h^4) Hermite dense output between steps) and
1e-6 s on contact times (the crossings found by Brent's method on that interpolant).
"""

import bisect
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from motovert import road as iso8608
from motovert.models import get_model
from motovert.models.parameters import ParameterSet
from motovert.profiles import CosineBump
from motovert.simulate import RandomRoad, simulate_nonlinear

G = 9.80665

# An asymmetric, digressive damper and a progressive spring (dyno-like numbers).
DAMPER_V = [-2.0, -0.5, -0.1, 0.0, 0.1, 0.5, 2.0]
DAMPER_F = [-900.0, -500.0, -180.0, 0.0, 450.0, 1400.0, 2600.0]
SPRING_D = [-0.03, 0.0, 0.05, 0.08]
SPRING_F = [-600.0, 0.0, 1100.0, 2400.0]


def pl(xs, fs, v):
    """Piecewise-linear interpolation, extrapolated linearly (written out here)."""
    i = min(max(bisect.bisect_right(xs, v) - 1, 0), len(xs) - 2)
    return fs[i] + (fs[i + 1] - fs[i]) / (xs[i + 1] - xs[i]) * (v - xs[i])


def stop(d, clearance, k, ext=None, k_top=None):
    if d > clearance:
        return k * (d - clearance)
    if ext is not None and -d > ext:
        return -k_top * (-d - ext)
    return 0.0


QC_TOML = f"""
m_s = 118.0
m_u = 22.0
k_s = 24000.0
c_s = 1800.0
k_t = 190000.0
[curves.damper_rear]
velocity = {DAMPER_V}
force = {DAMPER_F}
[curves.spring_rear]
deflection = {SPRING_D}
force = {SPRING_F}
[bump_stops.rear]
clearance = 0.025
k = 300000.0
extension_clearance = 0.02
k_top = 200000.0
"""


def quarter_car_reference(road_h, t_end, t_eval):
    """Quarter car: m_s z_s'' = H - m_s g, m_u z_u'' = -H + F_t - m_u g (F_t >= 0)."""
    m_s, m_u, k_t = 118.0, 22.0, 190000.0
    F0_s, F0_t = m_s * G, (m_s + m_u) * G   # statics: each element carries what is above it

    def H(y):
        x, xd = y[0] - y[1], y[2] - y[3]      # extension of the suspension and its rate
        d = -x
        return (F0_s + pl(SPRING_D, SPRING_F, d) + stop(d, 0.025, 3e5, 0.02, 2e5)
                - pl(DAMPER_V, DAMPER_F, xd))

    def rhs(t, y):
        h = H(y)
        ft = max(F0_t - k_t * (y[1] - road_h(t)), 0.0)
        return [y[2], y[3], h / m_s - G, (-h + ft) / m_u - G]

    def bump_event(t, y):
        return -(y[0] - y[1]) - 0.025

    def top_event(t, y):
        return (y[0] - y[1]) - 0.02

    y0 = [0.0, road_h(0.0), 0.0, 0.0]   # static on the road height at t = 0
    y0[0] = y0[1]
    sol = solve_ivp(rhs, (0.0, t_end), y0, method="DOP853", rtol=1e-9, atol=1e-13,
                    t_eval=t_eval, events=[bump_event, top_event], max_step=1e-3)
    assert sol.status == 0
    return sol, H


def _contact_times(result, stop_kind):
    return sorted([(c["start"], c["end"]) for c in result.stop_contacts
                   if c["stop"] == stop_kind])


def _pairs(events, inside_at_start=False):
    """Alternating crossing times -> (start, end) intervals."""
    times = list(events)
    if inside_at_start:
        times.insert(0, 0.0)
    return [(times[i], times[i + 1]) for i in range(0, len(times) - 1, 2)]


def test_quarter_car_bump_with_curves_and_stops_matches_hand_written_equations():
    model = get_model("quarter_car")
    pset = ParameterSet.from_toml(model.schema, QC_TOML)
    h, L, x0, V = 0.07, 0.5, 0.5, 10.0

    def road_h(t):  # the (1 - cos) bump in closed form, at the wheel x = V t
        x = V * t - x0
        return h / 2 * (1 - np.cos(2 * np.pi * x / L)) if 0 <= x <= L else 0.0

    res = simulate_nonlinear(model, pset, road=CosineBump(h, L, x0=x0), speed=V,
                             duration=0.3, dt=1e-3, rtol=1e-8, atol=1e-12)
    sol, H = quarter_car_reference(road_h, 0.3, res.t)
    # the states: motovert's coordinates z_s, z_u against the reference
    scale = np.abs(sol.y[0]).max()
    # 1e-5 of the motion (see the module docstring)
    assert np.allclose(res.states["z_s"], sol.y[0], atol=1e-5 * scale)
    assert np.allclose(res.states["z_u"], sol.y[1], atol=1e-5 * scale)
    # the dynamic suspension force is the curve force minus the static preload
    force = np.array([H(y) for y in sol.y.T]) - 118.0 * G
    assert np.allclose(res["susp_force"], force, atol=1e-5 * np.abs(force).max())
    # stop contact timing: the reference's events against motovert's
    bump = _pairs(sol.t_events[0])
    assert bump, "the bump must reach the stop for this test to mean anything"
    got = _contact_times(res, "bump")
    assert len(got) == len(bump)
    # 1e-6 s (see the module docstring)
    assert np.allclose(got, bump, atol=1e-6)
    top = _pairs(sol.t_events[1])
    assert len(_contact_times(res, "top_out")) == len(top)
    if top:
        assert np.allclose(_contact_times(res, "top_out"), top, atol=1e-6)
    peak = max(c["peak_force"] for c in res.stop_contacts if c["stop"] == "bump")
    d_max = -min(sol.y[0] - sol.y[1])
    # the peak on the 1 ms grid, within the grid's miss of the true peak (< 3 %)
    assert peak == pytest.approx(3e5 * (d_max - 0.025), rel=0.03)


def test_quarter_car_random_road_with_curves_matches_hand_written_equations():
    model = get_model("quarter_car")
    pset = ParameterSet.from_toml(model.schema, QC_TOML)
    V = 15.0
    road = RandomRoad("D", seed=3, band=(0.05, 3.0), n_waves=40)
    # the same road written out: ISO 8608 harmonics with the documented phases
    n, amplitude = iso8608.harmonic_components(iso8608.gd_n0("D"), (0.05, 3.0), 40)
    phase = np.random.default_rng(3).uniform(0.0, 2 * np.pi, n.size)
    waves = list(zip((2 * np.pi * n * V).tolist(), amplitude.tolist(), phase.tolist(),
                     strict=True))

    def road_h(t):
        return sum(A * math.cos(w * t + p) for w, A, p in waves)

    x = np.linspace(0.0, V * 0.7, 7)
    assert np.allclose(road.height(x), [road_h(xi / V) for xi in x], atol=1e-12)
    # the default road evaluation (cubic Hermite table between the 2 ms samples: error
    # below (omega dt)^4 / 384 = 1e-5 of the road at its 45 Hz top, far less in the motion)
    res = simulate_nonlinear(model, pset, road=road, speed=V, duration=0.7, dt=2e-3,
                             rtol=1e-8, atol=1e-12)
    sol, _ = quarter_car_reference(road_h, float(res.t[-1]), res.t)
    scale = np.abs(sol.y[0] - sol.y[0, 0]).max()
    # as for the bump (see the module docstring), the dense output between 2 ms steps
    assert np.allclose(res.states["z_s"], sol.y[0], atol=2e-5 * scale)
    assert np.allclose(res.states["z_u"], sol.y[1], atol=2e-5 * scale)
    bump = _pairs(sol.t_events[0])
    got = _contact_times(res, "bump")
    assert len(got) == len(bump) and bump, "road D must hit the stop at least once"
    assert np.allclose(got, bump, atol=1e-6)


BIKE_TOML = f"""
m_s = 230.0
I_y = 55.0
m_uf = 16.0
m_ur = 22.0
a = 0.68
b = 0.72
k_sf = 20000.0
k_sr = 24000.0
c_sr = 1800.0
k_tf = 160000.0
k_tr = 190000.0
[curves.damper_front]
velocity = {DAMPER_V}
force = {DAMPER_F}
[curves.spring_front]
deflection = {SPRING_D}
force = {SPRING_F}
[bump_stops.front]
clearance = 0.03
k = 400000.0
[bump_stops.rear]
clearance = 0.035
k = 300000.0
"""


def test_motorcycle_bump_with_pitch_exact_matches_hand_written_equations():
    """The 4-DOF bike: pitch through sin/cos, front curves and stop, rear linear + stop."""
    model = get_model("motorcycle")
    pset = ParameterSet.from_toml(model.schema, BIKE_TOML)
    m_s, I_y, m_uf, m_ur, a, b = 230.0, 55.0, 16.0, 22.0, 0.68, 0.72
    k_sr, c_sr, k_tf, k_tr = 24000.0, 1800.0, 160000.0, 190000.0
    # statics (moments about the CG): the front carries b/(a+b) of the body
    F0_f, F0_r = m_s * G * b / (a + b), m_s * G * a / (a + b)
    T0_f, T0_r = F0_f + m_uf * G, F0_r + m_ur * G
    h, L, x0, V = 0.06, 0.4, 0.3, 12.0

    def bump(x):
        x = x - x0
        return h / 2 * (1 - np.cos(2 * np.pi * x / L)) if 0 <= x <= L else 0.0

    def forces(y):
        z, th, zf, zr, zd, thd, zfd, zrd = y
        x_f, x_r = z + a * np.sin(th) - zf, z - b * np.sin(th) - zr
        v_f, v_r = zd + a * np.cos(th) * thd - zfd, zd - b * np.cos(th) * thd - zrd
        H_f = (F0_f + pl(SPRING_D, SPRING_F, -x_f) + stop(-x_f, 0.03, 4e5)
               - pl(DAMPER_V, DAMPER_F, v_f))
        H_r = F0_r - k_sr * x_r + stop(-x_r, 0.035, 3e5) - c_sr * v_r
        return H_f, H_r, x_f, x_r

    def rhs(t, y):
        z, th, zf, zr, zd, thd, zfd, zrd = y
        H_f, H_r, _, _ = forces(y)
        T_f = max(T0_f - k_tf * (zf - bump(V * t)), 0.0)
        T_r = max(T0_r - k_tr * (zr - bump(V * t - (a + b))), 0.0)
        # virtual work: d x_f / d theta = a cos(theta), d x_r / d theta = -b cos(theta)
        return [zd, thd, zfd, zrd, (H_f + H_r) / m_s - G,
                (H_f * a - H_r * b) * np.cos(th) / I_y,
                (T_f - H_f) / m_uf - G, (T_r - H_r) / m_ur - G]

    def front_stop(t, y):
        return -forces(y)[2] - 0.03

    def rear_stop(t, y):
        return -forces(y)[3] - 0.035

    res = simulate_nonlinear(model, pset, road=CosineBump(h, L, x0=x0), speed=V,
                             duration=0.3, dt=1e-3, rtol=1e-8, atol=1e-12)
    sol = solve_ivp(rhs, (0.0, 0.3), np.zeros(8), method="DOP853", rtol=1e-9, atol=1e-13,
                    t_eval=res.t, events=[front_stop, rear_stop], max_step=1e-3)
    assert sol.status == 0
    for i, name in enumerate(["z_s", "theta", "z_uf", "z_ur"]):
        scale = np.abs(sol.y[i]).max()
        # as for the quarter car (see the module docstring)
        assert np.allclose(res.states[name], sol.y[i], atol=1e-5 * scale), name
    for k, corner in enumerate(["front", "rear"]):
        want = _pairs(sol.t_events[k])
        got = sorted((c["start"], c["end"]) for c in res.stop_contacts
                     if c["corner"] == corner)
        assert len(got) == len(want)
        if want:
            assert np.allclose(got, want, atol=1e-6)
    assert any(c["corner"] == "front" for c in res.stop_contacts)
    # the contacts are reported like lift-off, in the summary and the text
    assert res.to_dict()["stop_contacts"] == res.stop_contacts
    assert "bump stop contact: front" in res.table()


def test_solver_loop_path_locates_the_same_contacts():
    """solve_ivp's own RK45 stepping (solver_loop) takes the same event path."""
    model = get_model("quarter_car")
    pset = ParameterSet.from_toml(model.schema, QC_TOML)
    common = dict(road=CosineBump(0.07, 0.5, x0=0.5), speed=10.0, duration=0.15, dt=1e-3,
                  rtol=1e-8, atol=1e-12)
    fast = simulate_nonlinear(model, pset, **common)
    loop = simulate_nonlinear(model, pset, solver_loop=True, **common)
    # two codes of the same Dormand-Prince pair at rtol 1e-8: contact times to ~1e-7 s
    assert np.allclose([c["start"] for c in fast.stop_contacts],
                       [c["start"] for c in loop.stop_contacts], atol=1e-6)
    assert np.allclose(fast["travel"], loop["travel"], atol=1e-6 * np.abs(fast["travel"]).max())


SA_TOML = """
m_s = 118.0
m_u = 22.0
k_s = 24000.0
k_t = 190000.0
[curves.damper_rear]
velocity = [-1.5, -0.3, 0.0, 0.3, 1.5]
force = [-800.0, -450.0, 0.0, 1200.0, 2400.0]
[bump_stops.rear]
clearance = 0.02
k = 300000.0
"""
SA_V, SA_F = [-1.5, -0.3, 0.0, 0.3, 1.5], [-800.0, -450.0, 0.0, 1200.0, 2400.0]


def _controlled_reference(law, h, L, x0, V, t, rtol, method="DOP853"):
    """Quarter car with the damper curve, the stop and an actuator force ``law(v_b, v_rel)``
    pushing body and wheel apart, written out."""
    m_s, m_u, k_s, k_t = 118.0, 22.0, 24000.0, 190000.0

    def road(time):
        x = V * time - x0
        return h / 2 * (1 - np.cos(2 * np.pi * x / L)) if 0 <= x <= L else 0.0

    def rhs(time, y):
        zs, zu, vs, vu = y
        d = zu - zs
        H = m_s * G + k_s * d + stop(d, 0.02, 3e5) - pl(SA_V, SA_F, vs - vu)
        u = law(vs, vs - vu)
        ft = max((m_s + m_u) * G - k_t * (zu - road(time)), 0.0)
        return [vs, vu, (H + u) / m_s - G, (-H - u + ft) / m_u - G]

    sol = solve_ivp(rhs, (0.0, float(t[-1])), np.zeros(4), method=method, rtol=rtol,
                    atol=1e-10, t_eval=t, max_step=1e-3)
    assert sol.status == 0
    return sol


def test_state_feedback_forces_match_hand_written_equations():
    """A smooth law (ideal skyhook, -c v_body) through ``feedback``, tightly integrated."""
    model = get_model("quarter_car")
    pset = ParameterSet.from_toml(model.schema, SA_TOML)
    res = simulate_nonlinear(model, pset, road=CosineBump(0.05, 0.5, x0=0.5), speed=10.0,
                             duration=0.3, rtol=1e-8, atol=1e-12,
                             feedback=lambda t, q, qd: [-1500.0 * qd[0]])
    sol = _controlled_reference(lambda vb, vr: -1500.0 * vb, 0.05, 0.5, 0.5, 10.0, res.t,
                                1e-9)
    scale = np.abs(sol.y[0]).max()
    # as the other references (see the module docstring)
    assert np.allclose(res.states["z_s"], sol.y[0], atol=1e-5 * scale)
    assert np.allclose(res.inputs["force"], -1500.0 * sol.y[2],
                       atol=1e-5 * 1500.0 * np.abs(sol.y[2]).max())


def test_semi_active_comparison_uses_the_curves_and_stops():
    """``compare`` with the clipped skyhook on a set with hardware: the nonlinear
    simulation with the curve, the stop and the law, against the equations written out.

    compare runs the controlled vehicle at solve_ivp's default rtol 1e-3 (the clipped law
    switches discontinuously, as control.input_output_response runs it on the linear
    plant); the reference steps RK45 at rtol 1e-4 (a tight tolerance would grind through
    the switching): 1 % of the peak bounds both integrators' error."""
    from motovert.active import compare

    model = get_model("quarter_car")
    pset = ParameterSet.from_toml(model.schema, SA_TOML)
    result = compare(model, pset, "semi_active_skyhook", gain=2000.0, bump=(0.05, 0.5, 0.5),
                     speed=10.0)
    t = result.bump["t"]
    assert result.bump_spec["hardware"] is True

    def clipped(vb, vr):
        return -2000.0 * vb if vb * vr > 0 else 0.0

    active = _controlled_reference(clipped, 0.05, 0.5, 0.5, 10.0, t, 1e-4, "RK45")
    passive = _controlled_reference(lambda vb, vr: 0.0, 0.05, 0.5, 0.5, 10.0, t, 1e-4, "RK45")
    for run, ref in (("passive", passive), ("active", active)):
        z = result.bump[run]["z_s"]
        assert np.allclose(z, ref.y[0], atol=0.01 * np.abs(ref.y[0]).max()), run
    assert result.bump_peaks("active")["z_s"] < result.bump_peaks("passive")["z_s"]


def test_semi_active_hardware_bump_on_a_pitching_bike_equals_the_linear_comparison():
    """The motorcycle (geometry a, b in its outputs: the controller's measured velocities
    need the set's values, which a quarter car does not show) with a linear damper curve
    takes the hardware path (exact nonlinear equations); on a 5 mm bump nothing lifts off
    and pitch stays ~1e-3 rad, so it must equal the linear comparison without hardware:
    passive to 0.1 % of the peak (measured 2e-4: sin(theta) - theta and the integrators'
    rtol 1e-3), the clipped skyhook to 2 % (measured 5e-3: the law switches
    discontinuously and the two integrators place the switches apart by their step)."""
    from motovert.active import compare

    bike = get_model("motorcycle")
    sport = bike.params("sport")
    c = sport["c_sf"]
    curve = ParameterSet.from_toml(bike.schema, sport.to_toml() + (
        f"\n[curves.damper_front]\nvelocity = [-2.0, 0.0, 2.0]\nforce = [{-2 * c}, 0.0, "
        f"{2 * c}]\n"))
    runs = {}
    for name, pset in (("plain", sport), ("curve", curve)):
        runs[name] = compare(bike, pset, "semi_active_skyhook", gain=2000.0,
                             bump=(0.005, 0.5, 0.5), speed=10.0)
    assert runs["curve"].bump_spec["hardware"] is True
    for run, tol in (("passive", 1e-3), ("active", 2e-2)):
        for out in ("z_s", "theta"):
            a, b = (np.asarray(runs[k].bump[run][out]) for k in ("plain", "curve"))
            assert np.max(np.abs(a - b)) < tol * np.max(np.abs(a)), (run, out)
