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
    t_out = np.arange(0.0, T + 1e-12, 1e-3)
    # Our integration: DOP853 at rtol 1e-10 with steps <= 0.5 ms; the kinks (curve
    # breakpoints, stop contacts, the landing) are C0 in the force, which the step control
    # resolves (halving max_step at rtol 1e-11 changes it by < 1e-9 of its range).
    sol = solve_ivp(rhs, (0.0, T), [0.0, 0.0, 0.0, 0.0], method="DOP853", rtol=1e-10,
                    atol=1e-13, t_eval=t_out, max_step=5e-4)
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
