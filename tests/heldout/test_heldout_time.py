"""Held-out physics, time histories: bumps and steps, linear and with tyres that lift off:
motovert's numbers on vehicles of our own against references written by hand (see
:mod:`references.heldout`)."""

import math

import numpy as np
import pytest
from references.heldout import (
    BIKE,
    CHAIN,
    QC,
    QC_LIFT,
    G,
    bike_matrices,
    chain_matrices,
    integrate_piecewise,
    params_file,
    quarter_car_matrices,
    quarter_car_unilateral,
)
from scipy.integrate import solve_ivp

from motovert.profiles import CosineBump, Step
from motovert.simulate import simulate


@pytest.mark.parametrize("c_t", [0.0, 400.0])
def test_quarter_car_bump_with_lift_off(tmp_path_factory, c_t):
    v, V, T = dict(QC_LIFT, c_t=c_t), 14.0, 0.8
    path = params_file(tmp_path_factory, "quarter_car", "jumpy", v)
    bump = CosineBump(0.09, length=0.35, x0=0.7)
    rhs, tyre, contact = quarter_car_unilateral(v, bump, V)
    t_out = np.arange(0.0, T + 1e-12, 1e-3)
    breaks = [0.0, 0.7 / V, (0.7 + 0.35) / V, T]
    t, x = integrate_piecewise(rhs, [0, 0, 0, 0], breaks, t_out, events=[contact])
    ours_tyre = np.array([tyre(ti, xi) for ti, xi in zip(t, x, strict=True)])
    F0 = (v["m_s"] + v["m_u"]) * G
    assert ours_tyre.min() == pytest.approx(-F0)             # the wheel really flies
    ours = {"z_s": x[:, 0], "z_u": x[:, 1], "travel": x[:, 0] - x[:, 1],
            "tire_force": ours_tyre}
    # Two integrators of the same equations: at motovert's default tolerances (rtol 1e-6)
    # the global error through the flight and the landing reaches ~4e-5 of each signal's
    # range (measured: 2.3e-6 m on z_s); tightened to rtol 1e-9 it falls to ~5e-8, which
    # shows the equations are the same, not merely close (clipping only the spring part
    # of a damped tyre would differ by 7 % of the wheel's range).
    runs = [({"rtol": 1e-9, "atol": 1e-12}, 1e-6)] + ([({}, 1e-4)] if c_t == 0 else [])
    for options, tol in runs:
        res = simulate("quarter_car", str(path), road=bump, speed=V, duration=T,
                       dt=1e-3, nonlinear=True, **options)
        assert np.allclose(res.t, t, atol=1e-12)
        for name, ref in ours.items():
            assert np.max(np.abs(res[name] - ref)) < tol * np.ptp(ref), (name, options)
    # The flight: where the clipped force is zero, from our solution's events.
    off = np.flatnonzero(ours_tyre <= -F0 + 1e-9)
    assert len(res.lift_off) == 1
    flight = res.lift_off[0]
    # our output grid is 1 ms: the true start and end lie within one step of the first and
    # last zero-load samples
    assert t[off[0]] - 1e-3 <= flight["start"] <= t[off[0]] + 1e-9
    assert t[off[-1]] - 1e-9 <= flight["end"] <= t[off[-1]] + 1e-3
    assert flight["landed"]


def test_chain_step_linear_and_unilateral(chain_model):
    """A smoothed 6 cm step up at 12 m/s: linear, then with the unilateral tyre (a
    bilateral tyre would pull; the wheel is thrown up and flies)."""
    path, model = chain_model
    v, V, T = CHAIN, 12.0, 0.45
    M, C, K, er = chain_matrices(v)
    step = Step(0.06, x0=0.3, rise_length=0.08)
    road = lambda x: float(step.height(x))                           # noqa: E731
    F0 = (v["m_r"] + v["m_b"] + v["m_w"]) * G
    Minv = np.linalg.inv(M)
    for unilateral in (False, True):
        def rhs(t, x, unilateral=unilateral):
            q, qd = x[:3], x[3:]
            tyre = v["k_t"] * (road(V * t) - q[2])
            if unilateral:
                tyre = max(F0 + tyre, 0.0) - F0
            # the tyre's linear part k_t (r - z_w) is inside K q and er r: remove it
            f = -(K @ q) - C @ qd + er * road(V * t) + np.array([0, 0, 1.0]) * (
                tyre - v["k_t"] * (road(V * t) - q[2]))
            return np.concatenate([qd, Minv @ f])

        contact = lambda t, x: F0 + v["k_t"] * (road(V * t) - x[2])   # noqa: E731
        # linear: motovert samples the road at dt and holds it linearly in between (an
        # exact discretisation otherwise), an error ~ dt^2 on a 6.7 ms rise: measured
        # 3.3e-4 of the wheel's range at 1 ms, 3.4e-6 at 0.1 ms; at 0.2 ms we allow 5e-5.
        # nonlinear at rtol 1e-9: the integrators agree to 1e-6 of each range.
        dt, tol, options = ((1e-3, 1e-6, {"rtol": 1e-9, "atol": 1e-12}) if unilateral
                            else (2e-4, 5e-5, {}))
        res = simulate(model, "heavy_rider", road=step, speed=V, duration=T, dt=dt,
                       nonlinear=unilateral, **options)
        t, x = integrate_piecewise(rhs, np.zeros(6), [0.0, 0.3 / V, 0.38 / V, T], res.t,
                                   events=[contact] if unilateral else [])
        assert np.array_equal(t, res.t)
        for name, ref in (("z_r", x[:, 0]), ("z_b", x[:, 1]), ("z_w", x[:, 2])):
            assert np.max(np.abs(res[name] - ref)) < tol * np.ptp(ref), (name, unilateral)
        if unilateral:
            assert res.lift_off and res.lift_off[0]["landed"]


def test_bike_bump_linear_with_the_delayed_rear(bike_file):
    """Linear 4-DOF bike over a cosine bump: the rear wheel meets it (a + b)/V later."""
    v, V, T, x0, L = BIKE, 12.0, 1.2, 0.8, 0.6
    M, C, K, Er, Ev = bike_matrices(v)
    bump = CosineBump(0.04, length=L, x0=x0)
    delay = (v["a"] + v["b"]) / V
    Minv = np.linalg.inv(M)

    def rhs(t, x):
        r = np.array([bump.height(V * t), bump.height(V * (t - delay))], dtype=float)
        rd = V * np.array([bump.slope(V * t), bump.slope(V * (t - delay))], dtype=float)
        return np.concatenate([x[4:], Minv @ (Er @ r + Ev @ rd - K @ x[:4] - C @ x[4:])])

    res = simulate("motorcycle", str(bike_file), road=bump, speed=V, duration=T, dt=2e-4)
    breaks = sorted({0.0, x0 / V, (x0 + L) / V, x0 / V + delay, (x0 + L) / V + delay, T})
    t, x = integrate_piecewise(rhs, np.zeros(8), breaks, res.t)
    assert np.array_equal(t, res.t)
    ours = {"z_s": x[:, 0], "theta": x[:, 1], "z_uf": x[:, 2], "z_ur": x[:, 3],
            "travel_rear": x[:, 0] - v["b"] * x[:, 1] - x[:, 3]}
    # motovert holds the sampled road linearly between the samples (see the chain's step):
    # an error ~ dt^2, measured 4.5e-4 of the front wheel's range at 1 ms, 1.8e-5 at 0.2 ms
    # and 4.6e-6 at 0.1 ms (z_uf, the largest); at 0.2 ms we allow 5e-5
    for name, ref in ours.items():
        assert np.max(np.abs(res[name] - ref)) < 5e-5 * np.ptp(ref), name


def test_bike_bump_nonlinear_with_lift_off(tmp_path_factory):
    """The changed bike (tyres undamped) thrown by a 6 cm bump at 18 m/s, our own exact
    equations: the suspension points a sin(th), -b sin(th) from the CG move the springs,
    whose forces act on the pitch through the levers a cos(th), b cos(th) (virtual work of
    the heights z_s + a sin th, z_s - b sin th); the tyres F_t0 + k_t (r - z_u) >= 0."""
    v = dict(BIKE, c_tr=0.0)
    path = params_file(tmp_path_factory, "motorcycle", "odd_bike_hard", v)
    a, b, V, T, x0, L = v["a"], v["b"], 18.0, 0.8, 0.6, 0.35
    wb = a + b
    Fsf, Fsr = v["m_s"] * G * b / wb, v["m_s"] * G * a / wb
    Ft0 = np.array([Fsf + v["m_uf"] * G, Fsr + v["m_ur"] * G])
    kt = np.array([v["k_tf"], v["k_tr"]])
    bump = CosineBump(0.06, length=L, x0=x0)
    delay = wb / V

    def rhs(t, x):
        zs, th, zuf, zur, vs, vth, vuf, vur = x
        r = np.array([bump.height(V * t), bump.height(V * (t - delay))], dtype=float)
        # suspension forces pushing apart (compression positive), preload included
        ff = Fsf - v["k_sf"] * (zs + a * math.sin(th) - zuf) \
            - v["c_sf"] * (vs + a * math.cos(th) * vth - vuf)
        fr = Fsr - v["k_sr"] * (zs - b * math.sin(th) - zur) \
            - v["c_sr"] * (vs - b * math.cos(th) * vth - vur)
        tyre = np.maximum(Ft0 + kt * (r - np.array([zuf, zur])), 0.0)
        return [vs, vth, vuf, vur, (ff + fr) / v["m_s"] - G,
                (a * math.cos(th) * ff - b * math.cos(th) * fr) / v["I_y"],
                (tyre[0] - ff) / v["m_uf"] - G, (tyre[1] - fr) / v["m_ur"] - G]

    def contact(i):
        return lambda t, x: Ft0[i] + kt[i] * (
            float(bump.height(V * (t - i * delay))) - x[2 + i])

    res = simulate("motorcycle", str(path), road=bump, speed=V, duration=T, dt=1e-3,
                   nonlinear=True, rtol=1e-9, atol=1e-12)
    breaks = sorted({0.0, x0 / V, (x0 + L) / V, x0 / V + delay, (x0 + L) / V + delay, T})
    t, x = integrate_piecewise(rhs, np.zeros(8), breaks, res.t,
                               events=[contact(0), contact(1)])
    assert np.array_equal(t, res.t)
    # both at tight tolerances, contacts as events: 1e-6 of each signal's range
    for k, name in enumerate(["z_s", "theta", "z_uf", "z_ur"]):
        assert np.max(np.abs(res[name] - x[:, k])) < 1e-6 * np.ptp(x[:, k]), name
    assert {flight["tire"] for flight in res.lift_off} == {"front", "rear"}


def test_sharp_step_is_applied_at_its_time(qc_model):
    """A sharp 2 cm step (no rise) on the damped-tyre quarter car, between two samples and
    on one.  Exact response: nothing before t0 = x0/V; at t0 the wheel's velocity jumps by
    c_t h / m_u (the tyre damper's impulse) and the road stays at h.  motovert's linear
    simulation used to ramp the jump over the sample interval that held it (an error of
    ~2 % of the wheel's range at dt = 1 ms, falling only like dt); it must be exact (to
    the discretisation's round-off, 1e-9 of the range)."""
    _, model = qc_model
    v, V, h, T = QC, 10.0, 0.02, 0.5
    M, C, K, er, ev = quarter_car_matrices(v)
    Minv = np.linalg.inv(M)
    for x0 in (1.0, 1.00037):
        t0 = x0 / V
        res = simulate(model, "light", road=Step(h, x0=x0), speed=V, duration=T, dt=1e-3)
        sol = solve_ivp(lambda t, x: np.concatenate([x[2:], Minv @ (er * h - K @ x[:2]
                                                                    - C @ x[2:])]),
                        (t0, T), np.concatenate([[0.0, 0.0], Minv @ ev * h]),
                        method="DOP853", rtol=1e-12, atol=1e-15, dense_output=True)
        after = res.t >= t0
        x = np.zeros((res.t.size, 4))
        x[after] = sol.sol(res.t[after]).T
        for k, name in enumerate(["z_s", "z_u"]):
            assert np.max(np.abs(res[name] - x[:, k])) < 1e-9 * np.ptp(x[:, k]), (name, x0)
