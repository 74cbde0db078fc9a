"""Held-out time histories: roads that jump where they start (a sine with a phase), seen
through dampers that pass the road's velocity on (the half car's dampers sit on the road;
the quarter car's tyre is damped), against our own ``solve_ivp`` with the road velocity's
Dirac impulse applied by hand as the velocity jump M^-1 E_v h (see the Step docstring)."""

import math

import numpy as np
from references.heldout import HALF, half_matrices, params_file, quarter_car_matrices
from scipy.integrate import solve_ivp

from motovert.profiles import Sine, Sweep
from motovert.simulate import simulate


def _linear_run(M, C, K, Er, Ev, road, speed, delays, t, jumps, kick=True):
    """q'' = M^-1(-K q - C q' + E_r r + E_v r') from rest, r_j(t) = road(V (t - delay_j));
    where road j jumps by h (``jumps``: positions x [m]), q' jumps by M^-1 E_v[:, j] h."""
    Mi = np.linalg.inv(M)
    n = len(M)

    def rhs(t, x):
        r = np.array([road.height(speed * (t - d)) for d in delays], float)
        rd = speed * np.array([road.slope(speed * (t - d)) for d in delays], float)
        return np.concatenate([x[n:], Mi @ (-K @ x[:n] - C @ x[n:] + Er @ r + Ev @ rd)])

    kicks = {}
    for xj in jumps:
        h = float(road.height(xj + 1e-12)) - float(road.height(xj - 1e-12))
        for j, d in enumerate(delays):
            kicks.setdefault(xj / speed + d, []).append((j, h))
    breaks = sorted(set([0.0, *kicks, t[-1]]))
    x, out = np.zeros(2 * n), []
    for t0, t1 in zip(breaks[:-1], breaks[1:], strict=True):
        for j, h in kicks.get(t0, []) if kick else []:
            x[n:] += Mi @ Ev[:, j] * h
        sol = solve_ivp(rhs, (t0, t1), x, method="DOP853", rtol=1e-10, atol=1e-14,
                        dense_output=True)
        inside = t[(t >= t0) & ((t < t1) | (t1 == breaks[-1]))]
        out.append(sol.sol(inside).T)
        x = sol.y[:, -1].copy()
    return np.concatenate(out)


def test_half_car_on_a_sine_that_starts_with_a_jump(tmp_path_factory):
    path = str(params_file(tmp_path_factory, "half_car", "odd_half", HALF))
    V, v = 15.0, HALF
    road = Sine(0.012, wavelength=3.1, phase=math.pi / 2, x0=0.6)     # jumps 12 mm at x0
    M, C, K, Er, Ev = half_matrices(v)
    res = simulate("half_car", path, road=road, speed=V, duration=1.0, dt=5e-4)
    X = _linear_run(M, C, K, Er, Ev, road, V, [0.0, (v["a"] + v["b"]) / V], res.t,
                     [road.x0])
    ours = {"z_s": X[:, 0], "theta": X[:, 1], "z_front": X[:, 0] + v["a"] * X[:, 1],
            "travel_rear": X[:, 0] - v["b"] * X[:, 1]
            - np.array(road.height(V * res.t - (v["a"] + v["b"])))}
    for name, ref in ours.items():
        # motovert's first-order hold against our DOP853: measured 1e-5 of the range (the
        # hold's error falls as dt^2); 1e-4.  Our run without the kick (the road
        # velocity's Dirac dropped) differs from this one by 36 % of the range.
        assert np.max(np.abs(res[name] - ref)) < 1e-4 * np.ptp(ref), name


def test_damped_tyre_quarter_car_on_a_sine_with_a_phase(tmp_path_factory):
    v = dict(m_s=175.0, m_u=41.0, k_s=26000.0, c_s=1500.0, k_t=185000.0, c_t=650.0)
    path = str(params_file(tmp_path_factory, "quarter_car", "damped_tyre", v))
    V = 11.0
    road = Sine(0.01, wavelength=1.3, phase=-math.pi / 3, x0=0.4)      # jumps -8.7 mm
    M, C, K, er, ev = quarter_car_matrices(v)
    res = simulate("quarter_car", path, road=road, speed=V, duration=1.2, dt=2.5e-4)
    X = _linear_run(M, C, K, er[:, None], ev[:, None], road, V, [0.0], res.t, [road.x0])
    r = np.array(road.height(V * res.t))
    ours = {"z_s": X[:, 0], "z_u": X[:, 1], "travel": X[:, 0] - X[:, 1],
            "tire_force": v["k_t"] * (r - X[:, 1])
            + v["c_t"] * (V * np.array(road.slope(V * res.t)) - X[:, 3])}
    assert ours["z_u"].min() < -0.8 * 0.01 * math.sin(math.pi / 3)
    for name, ref in ours.items():
        # as above: measured 7e-6 of the range; 1e-4 (without the kick: 5 %)
        assert np.max(np.abs(res[name] - ref)) < 1e-4 * np.ptp(ref), name


def test_half_car_on_a_sweep_that_ends_with_a_jump(tmp_path_factory):
    """A sweep of 3.41 cycles (not whole): the road drops back to 0 at its end."""
    path = str(params_file(tmp_path_factory, "half_car", "odd_half", HALF))
    V, v = 12.0, HALF
    road = Sweep(0.008, wavelength_start=4.0, wavelength_end=1.2, length=6.3, x0=0.5)
    end = road.x0 + 6.3
    assert abs(float(road.height(end - 1e-9))) > 0.4 * 0.008
    M, C, K, Er, Ev = half_matrices(v)
    res = simulate("half_car", path, road=road, speed=V, duration=1.2, dt=5e-4)
    X = _linear_run(M, C, K, Er, Ev, road, V, [0.0, (v["a"] + v["b"]) / V], res.t, [end])
    for i, name in enumerate(["z_s", "theta"]):
        # as for the sine: the first-order hold's error, measured 1e-5 of the range
        assert np.max(np.abs(res[name] - X[:, i])) < 1e-4 * np.ptp(X[:, i]), name
