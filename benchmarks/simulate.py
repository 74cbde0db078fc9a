"""Benchmark of motovert.simulate: 60 s of ISO 8608 random road at 1 kHz, linear and nonlinear.

Each motovert simulation is timed end to end (model checks, road sampling, integration,
every output, lift-off) against a plain ``scipy.integrate.solve_ivp`` of the same equations
written out by hand below (numpy, no motovert), in the same run, with the same solver
settings (RK45, rtol 1e-6, atol 1e-9, max_step = dt), the road pre-sampled at the output
times and linearly interpolated.  Printed: the times, their ratios motovert / plain, and
the largest difference of the results relative to their peak.

Run::

    python benchmarks/simulate.py [--duration 60] [--dt 0.001] [--speed 20] [--road-class B]
"""

import argparse
import math
import time

import numpy as np
from scipy.integrate import solve_ivp

from motovert.models import STANDARD_GRAVITY, get_model
from motovert.simulate import RandomRoad, RoadSignals, simulate_linear, simulate_nonlinear

RTOL, ATOL = 1e-6, 1e-9


def _plain_matrices(p):
    """M, C, K, E_road, E_road_vel of the 4-DOF motorcycle, by hand (q = z_s, theta, z_uf, z_ur)."""
    a, b = p["a"], p["b"]

    def mat(kf, kr, tf, tr):
        return np.array([[kf + kr, a * kf - b * kr, -kf, -kr],
                         [a * kf - b * kr, a * a * kf + b * b * kr, -a * kf, b * kr],
                         [-kf, -a * kf, kf + tf, 0.0],
                         [-kr, b * kr, 0.0, kr + tr]])

    M = np.diag([p["m_s"], p["I_y"], p["m_uf"], p["m_ur"]])
    K = mat(p["k_sf"], p["k_sr"], p["k_tf"], p["k_tr"])
    C = mat(p["c_sf"], p["c_sr"], p["c_tf"], p["c_tr"])
    Er = np.array([[0, 0], [0, 0], [p["k_tf"], 0], [0, p["k_tr"]]], dtype=float)
    Ev = np.array([[0, 0], [0, 0], [p["c_tf"], 0], [0, p["c_tr"]]], dtype=float)
    return M, C, K, Er, Ev


def plain_linear(p, t, r, rd):
    """solve_ivp of M q'' + C q' + K q = E_r r + E_v r' (road linearly interpolated)."""
    M, C, K, Er, Ev = _plain_matrices(p)
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((4, 4)), np.eye(4)], [-Minv @ K, -Minv @ C]])
    Br, Bv = np.vstack([np.zeros((4, 2)), Minv @ Er]), np.vstack([np.zeros((4, 2)), Minv @ Ev])

    def rhs(time_, y):
        rr = np.array([np.interp(time_, t, r[0]), np.interp(time_, t, r[1])])
        vv = np.array([np.interp(time_, t, rd[0]), np.interp(time_, t, rd[1])])
        return A @ y + Br @ rr + Bv @ vv

    q0 = np.linalg.solve(K, Er @ r[:, 0])
    sol = solve_ivp(rhs, (t[0], t[-1]), np.concatenate([q0, np.zeros(4)]), t_eval=t,
                    rtol=RTOL, atol=ATOL, max_step=t[1] - t[0])
    return sol.y


def plain_nonlinear(p, t, r, rd, q0):
    """solve_ivp of the nonlinear motorcycle with unilateral tyres, written out by hand."""
    g = STANDARD_GRAVITY
    a, b = p["a"], p["b"]
    ms, iy, mf, mr = p["m_s"], p["I_y"], p["m_uf"], p["m_ur"]
    ksf, ksr, csf, csr = p["k_sf"], p["k_sr"], p["c_sf"], p["c_sr"]
    ktf, ktr, ctf, ctr = p["k_tf"], p["k_tr"], p["c_tf"], p["c_tr"]
    p_sf, p_sr = ms * g * b / (a + b), ms * g * a / (a + b)
    p_tf, p_tr = p_sf + mf * g, p_sr + mr * g
    r0, r1, v0, v1 = r[0], r[1], rd[0], rd[1]
    sin, cos, interp = math.sin, math.cos, np.interp

    def rhs(time_, y):
        zs, th, zf, zr, vs, vt, vf, vr = y
        s, c = sin(th), cos(th)
        f_sf = p_sf - ksf * (zs + a * s - zf) - csf * (vs + a * c * vt - vf)
        f_sr = p_sr - ksr * (zs - b * s - zr) - csr * (vs - b * c * vt - vr)
        f_tf = p_tf - ktf * (zf - interp(time_, t, r0)) - ctf * (vf - interp(time_, t, v0))
        f_tr = p_tr - ktr * (zr - interp(time_, t, r1)) - ctr * (vr - interp(time_, t, v1))
        f_tf, f_tr = max(f_tf, 0.0), max(f_tr, 0.0)
        return [vs, vt, vf, vr, (f_sf + f_sr) / ms - g, (a * f_sf - b * f_sr) * c / iy,
                (f_tf - f_sf) / mf - g, (f_tr - f_sr) / mr - g]

    sol = solve_ivp(rhs, (t[0], t[-1]), np.concatenate([q0, np.zeros(4)]), t_eval=t,
                    rtol=RTOL, atol=ATOL, max_step=t[1] - t[0])
    return sol.y


def _timed(fn, *args, **kwargs):
    start = time.perf_counter()
    out = fn(*args, **kwargs)
    return out, time.perf_counter() - start


def _diff(res, y):
    coords = ("z_s", "theta", "z_uf", "z_ur")
    return max(float(np.max(np.abs(res.states[c] - y[i])) / np.max(np.abs(y[i])))
               for i, c in enumerate(coords))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=60.0, help="[s] (default 60)")
    parser.add_argument("--dt", type=float, default=1e-3, help="[s] (default 0.001)")
    parser.add_argument("--speed", type=float, default=20.0, help="[m/s] (default 20)")
    parser.add_argument("--road-class", default="B", help="ISO 8608 class (default B)")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)

    model = get_model("motorcycle")
    p = model.params("sport").to_dict()
    road = RandomRoad(args.road_class, seed=args.seed)
    kw = dict(road=road, speed=args.speed, duration=args.duration, dt=args.dt)
    get_model("motorcycle").numeric()                         # warm the model caches
    simulate_nonlinear(model, road=road, speed=args.speed, duration=10 * args.dt, dt=args.dt)

    lin, t_lin = _timed(simulate_linear, model, **kw)
    nl, t_nl = _timed(simulate_nonlinear, model, **kw)
    t = lin.t
    signals = RoadSignals(road, args.speed, model.road_inputs, model.wheelbase_value())
    (r, rd), t_road = _timed(signals.sample, t)
    y_lin, tp_lin = _timed(plain_linear, p, t, r, rd)
    y_nl, tp_nl = _timed(plain_nonlinear, p, t, r, rd, np.array(
        [nl.states[c][0] for c in model.coordinates]))

    print(f"motovert.simulate benchmark: {args.duration:g} s of ISO 8608 class "
          f"{road.road_class} road (harmonic, {road.n_waves} waves) at {args.speed:g} m/s, "
          f"dt = {args.dt:g} s ({t.size} samples), motorcycle 'sport'")
    print(f"solver settings of both: RK45, rtol {RTOL:g}, atol {ATOL:g}, max_step = dt; "
          f"road sampling alone (both wheels, in motovert's times): {t_road:.2f} s")
    print(f"{'':<10}{'motovert [s]':>14}{'plain solve_ivp [s]':>21}{'ratio':>8}"
          f"{'max rel. diff':>15}")
    print(f"{'linear':<10}{t_lin:>14.2f}{tp_lin:>21.2f}{t_lin / tp_lin:>8.2f}"
          f"{_diff(lin, y_lin):>15.2e}")
    print(f"{'nonlinear':<10}{t_nl:>14.2f}{tp_nl:>21.2f}{t_nl / tp_nl:>8.2f}"
          f"{_diff(nl, y_nl):>15.2e}")
    print(f"lift-off intervals (nonlinear): {len(nl.lift_off)}; rhs evaluations: "
          f"{nl.info['nfev']}; linear via {lin.info['method']}")


if __name__ == "__main__":
    main()
