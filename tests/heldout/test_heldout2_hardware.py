"""Held-out physics, suspension hardware in the nonlinear simulation: a quarter car of our own
with an asymmetric digressive damper curve, a progressive spring curve, a bump stop, a
top-out spring and a tyre that lifts off, thrown over a tall bump, against our own
``solve_ivp`` of the same hardware written from the user guide's definitions
(:mod:`references.heldout2`)."""

import numpy as np
import pytest
from references.heldout import G
from references.heldout2 import (
    QC_HW,
    STOP,
    hardware_quarter_car,
    hardware_suspension_force,
    hardware_toml,
)
from scipy.integrate import solve_ivp

from motovert.profiles import CosineBump
from motovert.simulate import simulate_nonlinear


def test_quarter_car_hardware_bump_stop_top_out_and_lift_off(tmp_path):
    path = tmp_path / "hardware.toml"
    path.write_text(hardware_toml(), encoding="utf-8")
    v, V, T = QC_HW, 9.0, 0.6
    bump = CosineBump(0.085, length=0.6, x0=0.5)
    rhs, tyre = hardware_quarter_car(v, bump, V)
    t_out = np.linspace(0.0, T, round(T / 1e-3) + 1)
    # Our integration: DOP853 at rtol 1e-10; the kinks (curve breakpoints, stop contacts,
    # the landing) are C0 in the force, which the step control resolves (against rtol
    # 1e-12 with steps <= 0.25 ms it differs by < 4e-9 of each range).
    sol = solve_ivp(rhs, (0.0, T), [0.0, 0.0, 0.0, 0.0], method="DOP853", rtol=1e-10,
                    atol=1e-13, t_eval=t_out)
    x = sol.y.T
    ours = {"z_s": x[:, 0], "z_u": x[:, 1], "travel": x[:, 0] - x[:, 1],
            "susp_force": np.array([hardware_suspension_force(xi) for xi in x]),
            "tire_force": np.array([tyre(ti, xi) for ti, xi in zip(t_out, x, strict=True)])}
    compression = x[:, 1] - x[:, 0]
    # the run exercises every piece: bump stop, top-out spring and a flight
    assert compression.max() > STOP["clearance"] + 0.02
    assert -compression.min() > STOP["extension_clearance"] + 0.01
    assert ours["tire_force"].min() == pytest.approx(-(v["m_s"] + v["m_u"]) * G)
    res = simulate_nonlinear("quarter_car", str(path), road=bump, speed=V, duration=T,
                             dt=1e-3, rtol=1e-9, atol=1e-12)
    assert np.allclose(res.t, t_out, atol=1e-12)
    for name, ref in ours.items():
        # two tight integrations of the same equations: measured ~1e-8 of each signal's
        # range; 1e-6 leaves room for motovert's rtol 1e-9 through the kinks.
        assert np.max(np.abs(res[name] - ref)) < 1e-6 * np.ptp(ref), name
    # The contacts: on our 1 ms grid each starts and ends within one sample of the first
    # and last sample beyond its clearance; the peak force is the stop's k (d - clearance)
    # at the largest excursion (to the grid's sampling of the peak, 1e-3 relative).
    contacts = {c["stop"]: c for c in res.stop_contacts}
    assert sorted(contacts) == ["bump", "top_out"]
    for stop, inside, k, excess in (
            ("bump", compression > STOP["clearance"], STOP["k"],
             compression - STOP["clearance"]),
            ("top_out", -compression > STOP["extension_clearance"], STOP["k_top"],
             -compression - STOP["extension_clearance"])):
        idx = np.flatnonzero(inside)
        assert t_out[idx[0]] - 1e-3 <= contacts[stop]["start"] <= t_out[idx[0]] + 1e-9, stop
        assert t_out[idx[-1]] - 1e-9 <= contacts[stop]["end"] <= t_out[idx[-1]] + 1e-3, stop
        assert contacts[stop]["peak_force"] == pytest.approx(k * excess.max(), rel=1e-3), stop


def test_bike_hardware_with_pitch_kinematics(tmp_path):
    """The held-out bike (rear tyre damping off) with a dyno damper curve at the front, a
    progressive spring at the rear, a front bump stop and a rear top-out spring, over a
    7 cm bump at 14 m/s.  Ours: the exact deflections z_s + a sin th - z_uf and
    z_s - b sin th - z_ur (compression d = -deflection), their rates with a cos th th',
    the forces' levers a cos th, b cos th; unilateral undamped tyres; the rear wheel
    (a + b)/V behind the front."""
    import math

    from references.heldout import BIKE
    from references.heldout2 import piecewise_linear

    v = dict(BIKE, c_tr=0.0)
    a, b, V, T = v["a"], v["b"], 14.0, 0.45
    damper = ([-1.5, -0.3, 0.0, 0.2, 1.5], [-900.0, -420.0, 0.0, 380.0, 1300.0])
    spring = ([-0.04, 0.0, 0.03, 0.05], [-1500.0, 0.0, 1300.0, 2600.0])
    stop = (0.03, 250000.0)                  # front bump stop: clearance [m], k [N/m]
    top = (0.012, 90000.0)                   # rear top-out spring
    body = "\n".join(f"{k} = {x!r}" for k, x in v.items())
    path = tmp_path / "dyno_bike.toml"
    path.write_text(f'model = "motorcycle"\nname = "dyno"\n{body}\n'
                    f"[curves.damper_front]\nvelocity = {damper[0]}\nforce = {damper[1]}\n"
                    f"[curves.spring_rear]\ndeflection = {spring[0]}\nforce = {spring[1]}\n"
                    f"[bump_stops.front]\nclearance = {stop[0]}\nk = {stop[1]}\n"
                    f"[bump_stops.rear]\nclearance = 0.2\nk = 1.0e5\n"
                    f"extension_clearance = {top[0]}\nk_top = {top[1]}\n", encoding="utf-8")
    wb = a + b
    Fsf, Fsr = v["m_s"] * G * b / wb, v["m_s"] * G * a / wb
    Ft0 = np.array([Fsf + v["m_uf"] * G, Fsr + v["m_ur"] * G])
    kt = np.array([v["k_tf"], v["k_tr"]])
    bump = CosineBump(0.07, length=0.4, x0=0.5)

    def rhs(t, x):
        zs, th, zuf, zur, vs, vth, vuf, vur = x
        r = np.array([bump.height(V * t), bump.height(V * (t - wb / V))], dtype=float)
        d_f = -(zs + a * math.sin(th) - zuf)               # compressions
        d_r = -(zs - b * math.sin(th) - zur)
        rate_f = vs + a * math.cos(th) * vth - vuf          # extension rates
        rate_r = vs - b * math.cos(th) * vth - vur
        ff = Fsf + v["k_sf"] * d_f - piecewise_linear(rate_f, *damper) \
            + stop[1] * max(d_f - stop[0], 0.0)
        fr = Fsr + piecewise_linear(d_r, *spring) - v["c_sr"] * rate_r \
            - top[1] * max(-d_r - top[0], 0.0)
        tyre = np.maximum(Ft0 + kt * (r - np.array([zuf, zur])), 0.0)
        return [vs, vth, vuf, vur, (ff + fr) / v["m_s"] - G,
                (a * math.cos(th) * ff - b * math.cos(th) * fr) / v["I_y"],
                (tyre[0] - ff) / v["m_uf"] - G, (tyre[1] - fr) / v["m_ur"] - G]

    t_out = np.linspace(0.0, T, round(T / 1e-3) + 1)
    sol = solve_ivp(rhs, (0.0, T), np.zeros(8), method="DOP853", rtol=1e-10, atol=1e-13,
                    t_eval=t_out)
    x = sol.y.T
    compression_f = -(x[:, 0] + a * np.sin(x[:, 1]) - x[:, 2])
    extension_r = x[:, 0] - b * np.sin(x[:, 1]) - x[:, 3]
    assert compression_f.max() > stop[0] + 0.005 and extension_r.max() > top[0] + 0.005
    res = simulate_nonlinear("motorcycle", str(path), road=bump, speed=V, duration=T,
                             dt=1e-3, rtol=1e-9, atol=1e-12)
    for k, name in enumerate(["z_s", "theta", "z_uf", "z_ur"]):
        # as for the quarter car: tight integrations of the same equations, 1e-6
        assert np.max(np.abs(res[name] - x[:, k])) < 1e-6 * np.ptp(x[:, k]), name
    assert {(c["corner"], c["stop"]) for c in res.stop_contacts} >= {("front", "bump"),
                                                                      ("rear", "top_out")}
