"""Held-out physics, a heavy touring motorcycle with a heavy rider on a soft seat and damped
tyres (``motorcycle_rider``): modes with their shapes and energies, single-road responses of
every rider output, random roads of other wavinesses and speeds judged at the rider, all
against :mod:`references.heldout2` (hand-written Lagrangian, complex solve, our quadrature)."""

import math

import numpy as np
import pytest
from references.heldout import check_modes, params_file, rms_from_psd
from references.heldout2 import (
    TOUR,
    rider_matrices,
    rider_response,
    road_psd,
    undamped_modes,
    weighting_gain,
)

from motovert.frequency import frequency_response
from motovert.modal import modal_analysis
from motovert.ride import ride_response

# Log grid for the RMS integrals: the delayed rear makes every PSD ripple with period
# V/(a+b) = 5.7-22 Hz here; 40 000 points up to 3 kHz keep > 10 points per ripple.  Beyond
# 3 kHz every integrand used is below 1e-8 of its peak (the accelerations at the rider and
# the seat fall like f^-6 and f^-2 times G(f); the travels like G(f)).  The grid starts far
# below the lowest mode; with w = 1.6 the travels' integrand ~ f^(2 - w) at 0, converging.
GRID = np.logspace(-4, math.log10(3e3), 40_001)


@pytest.fixture(scope="module")
def tour_file(tmp_path_factory):
    return str(params_file(tmp_path_factory, "motorcycle_rider", "tour", TOUR))


def test_tour_modes_shapes_and_energies(tour_file):
    M, C, K, _, _ = rider_matrices(TOUR)
    result = modal_analysis("motorcycle_rider", tour_file)
    check_modes(result, M, C, K)
    hz, shapes, energy = undamped_modes(M, K)
    coords = ["z_s", "theta", "z_uf", "z_ur", "z_r"]
    for mode in result.modes:
        i = int(np.argmin(np.abs(hz - mode.undamped_frequency_hz)))
        # well separated frequencies (1.5-15 Hz, none within 5 %): the eigenvectors are
        # determined to ~1e-12; 1e-8 leaves margin for the two solvers' round-off.
        assert np.allclose([mode.shape[c] for c in coords], shapes[:, i], atol=1e-8), mode.name
        assert np.allclose([mode.energy[c] for c in coords], energy[:, i], atol=1e-8), mode.name
    # the rider's own mode holds most of its kinetic energy in z_r; the hops in the wheels
    names = {mode.name: mode for mode in result.modes}
    assert max(names["rider"].energy, key=names["rider"].energy.get) == "z_r"
    assert max(names["front hop"].energy, key=names["front hop"].energy.get) == "z_uf"
    assert max(names["rear hop"].energy, key=names["rear hop"].energy.get) == "z_ur"


def test_tour_single_road_response_of_every_rider_output(tour_file):
    V = 23.0
    f = np.logspace(-1, 2, 250)
    ours = rider_response(TOUR, f, V)
    fr = frequency_response("motorcycle_rider", tour_file, freq_hz=f, speed=V, inputs=["road"],
                            outputs=list(ours))
    for name, h in ours.items():
        # a 5x5 complex solve both ways: round-off, 1e-9 of the response's largest value
        assert np.allclose(fr.get(name, "road"), h, rtol=1e-9, atol=1e-12 * np.abs(h).max()), \
            name


@pytest.mark.parametrize("speed, waviness, gd", [(23.0, 2.6, 3.1e-4), (9.0, 1.6, 1.2e-4),
                                                  (35.0, 3.0, 5e-5)])
def test_tour_ride_at_the_rider_on_other_wavinesses(tour_file, speed, waviness, gd):
    H = rider_response(TOUR, GRID, speed)
    road = road_psd(GRID, speed, gd, waviness)
    names = ["acc_r", "acc_seat", "travel_seat", "seat_force", "travel_front", "travel_rear"]
    ride = ride_response("motorcycle_rider", tour_file, gd_n0=gd, speed=speed,
                         waviness=waviness, outputs=names + ["acc_theta"], exposure_s=5400.0)
    assert ride.comfort_point == "acc_r" and not ride.band_limited
    # 0.2 %: motovert's band 0.05-500 Hz with power-law tails against our 1e-4-3e3 Hz
    # grid; measured agreement ~1e-6 (these outputs all converge at both ends).
    for name in names:
        ours = rms_from_psd(GRID, np.abs(H[name]) ** 2 * road)
        assert ride.rms[name] == pytest.approx(ours, rel=2e-3), name
    a_wk = rms_from_psd(GRID, (weighting_gain("Wk", GRID) * np.abs(H["acc_r"])) ** 2 * road)
    a_we = rms_from_psd(GRID, (weighting_gain("We", GRID) * np.abs(H["acc_theta"])) ** 2 * road)
    assert ride.weighted_acc_wk == pytest.approx(a_wk, rel=2e-3)
    assert ride.weighted_acc_we == pytest.approx(a_we, rel=2e-3)
    # ISO 2631-1 eq. (10) with k_ry = 0.4 m/rad; 6.3.2 eVDV = 1.4 a_w T^(1/4); Annex B eq.
    # (B.1): the caution zone 0.45-0.9 m/s^2 at 8 h scales as T^(-1/2).
    assert ride.weighted_acc_total == pytest.approx(math.hypot(a_wk, 0.4 * a_we), rel=2e-3)
    assert ride.vdv_estimated == pytest.approx(1.4 * a_wk * 5400.0**0.25, rel=2e-3)
    health = ride.comfort_detail["health"]
    scale = math.sqrt(8 * 3600.0 / 5400.0)
    assert (health["lower"], health["upper"]) == pytest.approx((0.45 * scale, 0.9 * scale),
                                                               rel=1e-12)


# Three riders at once: seat, rider position and the rear tyre's damping varied together.
RIDERS = {"k_r": [45000.0, 61000.0, 90000.0], "c_r": [900.0, 1900.0, 3100.0],
          "l_r": [0.05, 0.21, 0.33], "c_tr": [0.0, 260.0, 600.0]}


@pytest.mark.parametrize("waviness", [2.0, 2.4])
def test_tour_ride_batch_of_riders(tour_file, waviness):
    """ride_batch: the closed form (w = 2) and the spectral path (w = 2.4) row by row
    against our quadrature for each set, two speeds, two classes (Gd(n0) of B and E)."""
    from motovert.analysis.ride_batch import ride_batch

    names = ["acc_r", "acc_seat", "travel_seat", "seat_force", "travel_rear"]
    speeds, classes = [11.0, 29.0], {"B": 64e-6, "E": 4096e-6}
    batch = ride_batch("motorcycle_rider", tour_file, samples=RIDERS, road_classes="BE",
                       speeds=speeds, waviness=waviness, outputs=names)
    assert batch.valid.all()
    for i in range(3):
        v = dict(TOUR, **{k: vals[i] for k, vals in RIDERS.items()})
        for j, V in enumerate(speeds):
            H = rider_response(v, GRID, V)
            for k, gd in enumerate(classes.values()):
                road = road_psd(GRID, V, gd, waviness)
                # 2e-3 as for ride_response (closed form: exact; spectral: its grid)
                for name in names:
                    ours = rms_from_psd(GRID, np.abs(H[name]) ** 2 * road)
                    assert batch.rms[name][i, j, k] == pytest.approx(ours, rel=2e-3), \
                        (name, i, V, gd)
                a_wk = rms_from_psd(GRID, (weighting_gain("Wk", GRID)
                                           * np.abs(H["acc_r"])) ** 2 * road)
                assert batch.weighted_acc_wk[i, j, k] == pytest.approx(a_wk, rel=2e-3)


def test_tour_elasticities_at_the_rider(tmp_path_factory):
    """Analytic elasticities of the ride metrics (comfort judged at the rider, acc_r)
    against central differences of our own quadrature, tyres undamped (sensitivity refuses
    a tyre force that follows the road velocity)."""
    from references.heldout import G

    from motovert.analysis.sensitivity import sensitivity

    v0 = dict(TOUR, c_tf=0.0, c_tr=0.0)
    path = str(params_file(tmp_path_factory, "motorcycle_rider", "tour_bare", v0))
    V, gd = 23.0, 1024e-6
    grid = np.logspace(-3, math.log10(3e3), 20_001)

    def metrics(v):
        H = rider_response(v, grid, V)
        road = road_psd(grid, V, gd, 2.0)
        rms = {n: rms_from_psd(grid, np.abs(H[n]) ** 2 * road)
               for n in ("travel_front", "travel_rear", "tire_force_front", "tire_force_rear")}
        wb = v["a"] + v["b"]
        front = G * (v["m_s"] * v["b"] + v["m_r"] * (v["b"] - v["l_r"])) / wb + v["m_uf"] * G
        rear = G * (v["m_s"] * v["a"] + v["m_r"] * (v["a"] + v["l_r"])) / wb + v["m_ur"] * G
        return {"weighted_acc_wk": rms_from_psd(
                    grid, (weighting_gain("Wk", grid) * np.abs(H["acc_r"])) ** 2 * road),
                "travel_front": rms["travel_front"], "travel_rear": rms["travel_rear"],
                # the worse wheel's sigma_F / F_static
                "tire_load_ratio": max(rms["tire_force_front"] / front,
                                       rms["tire_force_rear"] / rear)}

    s = sensitivity("motorcycle_rider", path, road_class="D", speed=V)
    base = metrics(v0)
    for name, value in base.items():
        assert s.values["ride"][name] == pytest.approx(value, rel=2e-3), name
    h = 1e-4
    for key in ("k_r", "c_r", "l_r", "m_r", "a"):
        up, down = metrics(dict(v0, **{key: v0[key] * (1 + h)})), \
            metrics(dict(v0, **{key: v0[key] * (1 - h)}))
        for name in base:
            ours = (math.log(up[name]) - math.log(down[name])) / (2 * h)
            # central differences: truncation ~h^2 = 1e-8, the quadrature's error cancels
            # between the two (same grid): measured < 3e-5; 2e-4 absolute on elasticities
            # of order 0.005-0.6
            assert s.ride[name][key] == pytest.approx(ours, abs=2e-4), (name, key)


def test_tour_ride_lyapunov_cross_check(tour_file):
    """method="lyapunov" (Pade delay, white road velocity) on the damped-tyre rider bike:
    the tyre forces follow the road velocity (infinite RMS) and the absolute heights
    drift, so they are omitted; the rest equal our quadrature."""
    V, gd = 23.0, 3.1e-4
    H = rider_response(TOUR, GRID, V)
    road = road_psd(GRID, V, gd, 2.0)
    ride = ride_response("motorcycle_rider", tour_file, gd_n0=gd, speed=V, method="lyapunov")
    assert {"tire_force_front", "tire_force_rear", "z_r", "z_s"} <= set(ride.omitted)
    for name in ("acc_r", "acc_s", "acc_seat", "travel_seat", "seat_force", "travel_front",
                 "travel_rear", "susp_force_rear"):
        # measured 1e-11 (travels, rider) to 1.6e-5 (frame accelerations, whose f^-2 tail
        # beyond our 3 kHz grid is what differs); 1e-4
        assert ride.rms[name] == pytest.approx(rms_from_psd(GRID, np.abs(H[name]) ** 2 * road),
                                               rel=1e-4), name
    a_wk = rms_from_psd(GRID, (weighting_gain("Wk", GRID) * np.abs(H["acc_r"])) ** 2 * road)
    assert ride.weighted_acc_wk == pytest.approx(a_wk, rel=1e-4)


def test_tour_cli_ride_at_the_seat(tour_file, capsys):
    """The CLI's options reach the numbers: the upper bound of class B (128e-6 m^3), the
    comfort point moved to the frame's seat point, a 30 min exposure."""
    import json

    from motovert.cli import main

    V = 17.0
    assert main(["ride", "--model", "motorcycle_rider", "--params", tour_file,
                 "--road-class", "B", "--bound", "upper", "--speed", str(V),
                 "--comfort-output", "acc_seat", "--exposure", "1800", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["gd_n0"] == pytest.approx(128e-6, rel=1e-12)
    H = rider_response(TOUR, GRID, V)
    road = road_psd(GRID, V, 128e-6, 2.0)
    a_wk = rms_from_psd(GRID, (weighting_gain("Wk", GRID) * np.abs(H["acc_seat"])) ** 2 * road)
    # 2e-3 as for ride_response; eVDV 1.4 a_w T^(1/4) with T = 1800 s
    assert data["weighted_acc_wk"] == pytest.approx(a_wk, rel=2e-3)
    assert data["vdv_estimated"] == pytest.approx(1.4 * a_wk * 1800.0**0.25, rel=2e-3)
    assert data["rms"]["acc_r"] == pytest.approx(
        rms_from_psd(GRID, np.abs(H["acc_r"]) ** 2 * road), rel=2e-3)
