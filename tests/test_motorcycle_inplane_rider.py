"""``motorcycle_inplane_rider`` (issue 15): the in-plane bike with a rider on the seat.

M, C, K and the static loads are checked against the independent hand-written Lagrangian of
:mod:`references.inplane_rider` (the bike's energies plus the rider's) at the sport set and
at a random geometry; RTOL 1e-10: both sides are exact linearisations evaluated in double
precision, so they differ by rounding only (entries up to ~2e5 N/m, sums of a few dozen
terms).  The stiff-seat limit is checked against ``motorcycle_inplane`` with the rider
merged into the frame.
"""

import json

import numpy as np
import pytest
import scipy.linalg
from references.inplane_rider import rider_numeric
from references.test_inplane_reference import _geometry

from motovert.cli import main
from motovert.models import get_model
from motovert.models.motorcycle_inplane import SETS as BIKE_SETS
from motovert.models.motorcycle_inplane_rider import SETS, rider_off_the_frame

RTOL = 1e-10  # see the module docstring
MODEL = ("--model", "motorcycle_inplane_rider")


@pytest.fixture(scope="module")
def rider():
    return get_model("motorcycle_inplane_rider")


def _close(a, b, rtol=RTOL):
    scale = max(np.max(np.abs(a)), np.max(np.abs(b)))
    assert np.max(np.abs(np.asarray(a) - np.asarray(b))) <= rtol * scale


def _compare(model, values):
    ref = rider_numeric(values)
    num = model.numeric(values)
    for key in ("M", "C", "K"):
        _close(getattr(num, key), ref[key])
    assert np.max(np.abs(num.q_eq)) < 1e-12  # the given geometry is the equilibrium
    loads = num.static_forces
    for mine, theirs in (("K4", "P_sf"), ("K3", "P_sr"), ("K1", "P_tf"), ("K2", "P_tr"),
                         ("K5", "P_seat")):
        assert loads[mine] == pytest.approx(ref["preloads"][theirs], rel=1e-10)


def test_interface(rider):
    bike = get_model("motorcycle_inplane")
    assert rider.coordinates == [*bike.coordinates, "z_r"]
    assert rider.output_names == [*bike.output_names, "z_r", "acc_r", "acc_seat",
                                  "travel_seat", "seat_force"]
    assert sorted(rider.schema) == sorted([*bike.schema, "m_r", "k_r", "c_r", "l_r"])
    assert rider.comfort_point == "acc_r"


def test_sport_set_equals_the_reference(rider):
    values = SETS["sport"][0]
    _compare(rider, values)
    # the seat carries the rider's weight; the seat point's pitch coupling is k_r l_r
    num = rider.numeric(values)
    assert num.static_forces["K5"] == pytest.approx(values["m_r"] * 9.80665, rel=1e-12)
    assert num.K[1, 4] == pytest.approx(values["k_r"] * values["l_r"], rel=1e-12)


def test_random_geometry_equals_the_reference(rider):
    rng = np.random.default_rng(7)
    values = {**_geometry("typical", 2), "m_r": rng.uniform(50, 110),
              "k_r": rng.uniform(3e4, 1e5), "c_r": rng.uniform(1e3, 3e3),
              "l_r": rng.uniform(0.0, 0.3)}
    _compare(rider, values)


def test_sport_set_merges_back_into_the_inplane_sport_bike():
    """The rider taken off and put back rigidly is the motorcycle_inplane set (closed form:
    total mass, moment balance and the parallel-axis theorem)."""
    bike, mine = BIKE_SETS["sport"][0], SETS["sport"][0]
    assert mine == {**rider_off_the_frame(bike, 80.0, 0.10), "k_r": mine["k_r"],
                    "c_r": mine["c_r"]}
    m = mine["m_s"] + mine["m_r"]
    x_rider = mine["x_G"] - mine["l_r"]
    x_cg = (mine["m_s"] * mine["x_G"] + mine["m_r"] * x_rider) / m
    inertia = (mine["I_y"] + mine["m_s"] * (mine["x_G"] - x_cg) ** 2
               + mine["m_r"] * (x_rider - x_cg) ** 2)
    assert (m, x_cg, mine["z_G"], inertia) == pytest.approx(
        (bike["m_s"], bike["x_G"], bike["z_G"], bike["I_y"]), rel=1e-12)


def _frequencies(num):
    return np.sqrt(scipy.linalg.eigh(num.K, num.M, eigvals_only=True))


def test_stiff_seat_approaches_the_merged_bike(rider):
    """k_r -> 1e9 N/m: the seat mode goes to ~560 Hz and the other four approach the
    motorcycle_inplane sport bike's (the rider merged into the frame).  A stiff constraint
    perturbs a mode at w by ~(w / w_seat)^2 relative: with the wheel hop near 15 Hz that is
    (15 / 560)^2 ~ 7e-4, so rel 2e-3."""
    stiff = rider.numeric({**SETS["sport"][0], "k_r": 1e9, "c_r": 0.0})
    bike = get_model("motorcycle_inplane").numeric("sport")
    mine, merged = _frequencies(stiff), _frequencies(bike)
    assert mine[-1] / (2 * np.pi) > 500
    assert mine[:4] == pytest.approx(merged, rel=2e-3)


def _run(capsys, *argv):
    status = main(list(argv))
    out, err = capsys.readouterr()
    assert status == 0, err
    return json.loads(out)


def test_cli_modes(capsys):
    payload = _run(capsys, "modes", *MODEL, "--json")
    assert len(payload["modes"]) == 5


def test_cli_ride_weights_the_rider(capsys):
    payload = _run(capsys, "ride", *MODEL, "--json")
    assert payload["model"] == "motorcycle_inplane_rider"
    assert payload["comfort_point"] == "acc_r"


def test_rider_outputs_are_the_seat_kinematics(rider):
    """Closed forms of the rider outputs (first order, q = z_s, theta, z_uf, z_ur, z_r): the
    seat point is at z_s - l_r theta, so travel_seat = z_r - z_s + l_r theta, acc_seat its
    frame part's second derivative, seat_force = -(k_r travel + c_r travel') (compression
    positive, as motorcycle_rider).  Rows are exact derivatives: 1e-12 of the largest."""
    values = SETS["sport"][0]
    num = rider.numeric(values)
    rows = rider.output_maps(num)
    k, c, l_r = values["k_r"], values["c_r"], values["l_r"]
    travel = np.array([-1.0, l_r, 0.0, 0.0, 1.0])
    zero, e5 = np.zeros(5), np.eye(5)[4]
    expected = {
        "z_r": {"q": e5, "qd": zero, "qdd": zero},
        "acc_r": {"q": zero, "qd": zero, "qdd": e5},
        "acc_seat": {"q": zero, "qd": zero, "qdd": np.array([1.0, -l_r, 0.0, 0.0, 0.0])},
        "travel_seat": {"q": travel, "qd": zero, "qdd": zero},
        "seat_force": {"q": -k * travel, "qd": -c * travel, "qdd": zero},
    }
    for name, parts in expected.items():
        i = rider.output_names.index(name)
        for key, row in parts.items():
            scale = max(1.0, np.max(np.abs(row)))
            assert np.max(np.abs(rows[key][i] - row)) <= 1e-12 * scale, (name, key)
        for key in ("road", "road_vel", "force"):
            assert np.max(np.abs(rows[key][i])) <= 1e-12, (name, key)
