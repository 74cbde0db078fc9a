"""Held-out physics, matrices, modes, statics, frequency responses and random-road ride:
motovert's numbers on vehicles of our own against references written by hand (see
:mod:`references.heldout`)."""

import json
import math

import numpy as np
import pytest
from references.heldout import (
    BIKE,
    CHAIN,
    DGRID,
    FGRID,
    HALF,
    QC,
    G,
    bike_matrices,
    bike_response,
    chain_matrices,
    check_modes,
    complex_solve,
    half_matrices,
    half_response,
    iso8608_psd,
    quarter_car_matrices,
    quarter_car_response,
    rms_from_psd,
    undamped_hz,
    wk_weighting,
)

from motovert.cli import main
from motovert.frequency import frequency_response
from motovert.modal import modal_analysis
from motovert.models import get_model
from motovert.profiles import CosineBump
from motovert.ride import ride_response
from motovert.simulate import simulate


def test_weighting_reference_matches_iso2631_table():
    # ISO 2631-1:1997 Table 3, Wk (x1000) at the one-third-octave centres: our own filter
    # must reproduce the published table to its printing precision (3 digits) plus the
    # table's rounding of the band centres (nominal 1.25 Hz vs 10^0.1): 2 %.
    table = {0.5: 418, 1.0: 482, 2.0: 531, 4.0: 967, 8.0: 1036, 16.0: 768, 31.5: 405,
             63.0: 186}
    f = np.array(list(table))
    assert np.allclose(wk_weighting(f), np.array(list(table.values())) / 1000, rtol=0.02)


def test_quarter_car_file_matrices_modes_and_statics(qc_model):
    path, model = qc_model
    M, C, K, _, _ = quarter_car_matrices(QC)
    num = model.numeric("light")
    # Exact arithmetic on small integers: 1e-12 relative is round-off only.
    assert np.allclose(num.M, M, rtol=1e-12) and np.allclose(num.K, K, rtol=1e-12)
    assert np.allclose(num.C, C, rtol=1e-12)
    result = modal_analysis(model, "light")
    check_modes(result, M, C, K)
    assert [m.overdamped for m in result.modes] == [True, False]
    # Statics by hand: the suspension carries the body, the tyre both masses.
    statics = model.static_loads("light")
    assert statics["forces"]["K_s"] == pytest.approx(QC["m_s"] * G, rel=1e-12)
    assert statics["forces"]["K_t"] == pytest.approx((QC["m_s"] + QC["m_u"]) * G, rel=1e-12)
    assert statics["sag"]["K_s"] == pytest.approx(QC["m_s"] * G / QC["k_s"], rel=1e-12)
    assert statics["sag"]["K_t"] == pytest.approx((QC["m_s"] + QC["m_u"]) * G / QC["k_t"],
                                                  rel=1e-12)


def test_quarter_car_file_cli_modes_json(qc_model, capsys):
    path, _ = qc_model
    assert main(["modes", "--model", str(path), "--json"]) == 0
    modes = json.loads(capsys.readouterr().out)["modes"]
    M, C, K, _, _ = quarter_car_matrices(QC)
    # JSON prints floats with repr: the same 1e-7 as the API check.
    assert np.allclose(sorted(m["undamped_frequency_hz"] for m in modes), undamped_hz(M, K),
                       rtol=1e-7)


def test_quarter_car_file_frequency_response(qc_model):
    _, model = qc_model
    f = np.logspace(-1, 2.5, 300)
    ours = quarter_car_response(QC, f)
    fr = frequency_response(model, "light", freq_hz=f, inputs=["road"],
                            outputs=list(ours))
    for name, h in ours.items():
        # Complex values (gain and phase): 1e-9 relative, round-off of a 2x2 solve.
        assert np.allclose(fr.get(name, "road"), h, rtol=1e-9, atol=0), name


def test_quarter_car_file_cli_bode_json(qc_model, capsys):
    path, _ = qc_model
    assert main(["bode", "--model", str(path), "--outputs", "acc_s", "tire_force",
                 "--fmin", "0.5", "--fmax", "80", "--points", "40", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    f = np.array(data["freq_hz"])
    ours = quarter_car_response(QC, f)
    for name in ("acc_s", "tire_force"):
        assert np.allclose(data["magnitude"][name]["road"], np.abs(ours[name]), rtol=1e-9)
        phase = np.array(data["phase_deg"][name]["road"])
        # Phases may be unwrapped: compare modulo 360 degrees.
        diff = (phase - np.degrees(np.angle(ours[name])) + 180) % 360 - 180
        assert np.allclose(diff, 0, atol=1e-6)


def test_quarter_car_file_ride_on_iso_road(qc_model):
    _, model = qc_model
    V, gd = 17.0, 3.7e-5                   # a speed and a roughness of no class
    H = quarter_car_response(QC, FGRID)
    road = iso8608_psd(FGRID, V, gd)
    ride = ride_response(model, "light", gd_n0=gd, speed=V, outputs=["acc_s", "travel"])
    # motovert integrates 0.05-500 Hz on a grid with power-law tails added; ours is over
    # 1e-4-1e6 Hz.  Both outputs converge at both ends (acc_s ~ f^2 at 0, ~ 1/f beyond
    # the wheel hop through the tyre damper); the tail beyond 500 Hz holds < 1e-3 of the
    # variance, and a 0.5 % tolerance covers any reasonable tail model.  (The tyre force
    # is left out here: with tyre damping it follows c_t r' at high frequency, whose RMS
    # on an ISO road diverges; see the report.)
    for name in ("acc_s", "travel"):
        ours = rms_from_psd(FGRID, np.abs(H[name])**2 * road)
        assert ride.rms[name] == pytest.approx(ours, rel=5e-3), name
    a_w = rms_from_psd(FGRID, (wk_weighting(FGRID) * np.abs(H["acc_s"]))**2 * road)
    assert ride.weighted_acc_wk == pytest.approx(a_w, rel=5e-3)


def test_damped_tyre_force_has_no_finite_rms(qc_model):
    """With tyre damping the tyre force tends to c_t r' at high frequency: |H|^2 G(f) tends
    to the constant c_t^2 (2 pi)^2 Gd(n0) n0^2 V, so its RMS on an ISO road diverges.  Here
    the crossover k_t/c_t = 955 Hz lies above the 500 Hz band, where the slope of the
    integrand still looks convergent (-1.57): motovert used to extrapolate that slope into a
    finite tail (1364 N, not flagged).  It must flag the output and report the band only,
    in ride_response and in ride_batch alike."""
    from motovert.analysis.ride_batch import ride_batch

    _, model = qc_model
    V, gd = 17.0, 3.7e-5
    band = (FGRID >= 0.05) & (FGRID <= 500.0)
    H = quarter_car_response(QC, FGRID[band])
    ours = rms_from_psd(FGRID[band], np.abs(H["tire_force"])**2
                        * iso8608_psd(FGRID[band], V, gd))
    ride = ride_response(model, "light", gd_n0=gd, speed=V, outputs=["acc_s", "tire_force"])
    assert "tire_force" in ride.band_limited and "acc_s" not in ride.band_limited
    # the band's quadrature alone: 0.2 % (motovert's grid is 1000 points per decade)
    assert ride.rms["tire_force"] == pytest.approx(ours, rel=2e-3)
    assert ride.tire_load_ratio["wheel"] == pytest.approx(
        ours / ((QC["m_s"] + QC["m_u"]) * G), rel=2e-3)
    batch = ride_batch(model, "light", samples={"c_t": [QC["c_t"]]}, gd_n0=gd, speeds=[V],
                       outputs=["acc_s", "tire_force"])
    assert batch.rms["tire_force"].ravel()[0] == pytest.approx(ride.rms["tire_force"],
                                                               rel=1e-9)


@pytest.mark.parametrize("model, values, matrices", [
    ("motorcycle", BIKE, bike_matrices), ("half_car", HALF, half_matrices)])
def test_two_axle_modes_and_matrices(model, values, matrices, bike_file, half_file):
    path = bike_file if model == "motorcycle" else half_file
    M, C, K, Er, Ev = matrices(values)
    num = get_model(model).numeric(str(path))
    for ours, theirs in ((M, num.M), (C, num.C), (K, num.K), (Er, num.E_road),
                         (Ev, num.E_road_vel)):
        # sums of products of the given decimals: round-off only
        assert np.allclose(theirs, ours, rtol=1e-12, atol=1e-9 * np.abs(ours).max())
    check_modes(modal_analysis(model, str(path)), M, C, K)


def test_two_axle_statics(bike_file, half_file):
    v = BIKE
    wb = v["a"] + v["b"]
    # Moments about each axle: the body's weight splits b : a; the wheels add their own.
    ours = {"K4": v["m_s"] * G * v["b"] / wb, "K3": v["m_s"] * G * v["a"] / wb}
    ours.update(K1=ours["K4"] + v["m_uf"] * G, K2=ours["K3"] + v["m_ur"] * G)
    statics = get_model("motorcycle").static_loads(str(bike_file))
    for edge, force in ours.items():
        assert statics["forces"][edge] == pytest.approx(force, rel=1e-12)
    sag = {"K4": ours["K4"] / v["k_sf"], "K3": ours["K3"] / v["k_sr"],
           "K1": ours["K1"] / v["k_tf"], "K2": ours["K2"] / v["k_tr"]}
    for edge, s in sag.items():
        assert statics["sag"][edge] == pytest.approx(s, rel=1e-12)
    h = HALF
    half = get_model("half_car").static_loads(str(half_file))["forces"]
    assert half["K_f"] == pytest.approx(h["m_s"] * G * h["b"] / (h["a"] + h["b"]), rel=1e-12)
    assert half["K_r"] == pytest.approx(h["m_s"] * G * h["a"] / (h["a"] + h["b"]), rel=1e-12)


def test_bike_single_road_frequency_response(bike_file):
    V = 13.0
    f = np.logspace(-1, 2, 400)
    ours = bike_response(BIKE, f, V)
    fr = frequency_response("motorcycle", str(bike_file), freq_hz=f, inputs=["road"],
                            speed=V, outputs=list(ours))
    for name, h in ours.items():
        # complex values, exact delay: 1e-9 relative (a 4x4 solve's round-off, with
        # atol for the pitch's exact zeros of the front+rear sum)
        assert np.allclose(fr.get(name, "road"), h, rtol=1e-9,
                           atol=1e-12 * np.abs(h).max()), name


def test_half_car_cli_bode_with_speed(half_file, capsys):
    V = 9.0
    assert main(["bode", "--model", "half_car", "--params", str(half_file), "--speed",
                 str(V), "--outputs", "acc_s", "theta", "travel_rear", "--fmin", "0.2",
                 "--fmax", "30", "--points", "60", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["wheelbase_delay_s"] == pytest.approx((HALF["a"] + HALF["b"]) / V, rel=1e-12)
    ours = half_response(HALF, np.array(data["freq_hz"]), V)
    for name in ("acc_s", "theta", "travel_rear"):
        assert np.allclose(data["magnitude"][name]["road"], np.abs(ours[name]), rtol=1e-9,
                           atol=1e-12 * np.abs(ours[name]).max()), name


@pytest.mark.parametrize("road_class, gd, speed", [("D", 1024e-6, 27.0), ("B", 64e-6, 6.0)])
def test_bike_ride_on_iso_road(bike_file, road_class, gd, speed):
    v = BIKE
    H = bike_response(v, DGRID, speed)
    road = iso8608_psd(DGRID, speed, gd)
    outputs = ["acc_s", "acc_theta", "travel_front", "travel_rear", "tire_force_front"]
    ride = ride_response("motorcycle", str(bike_file), road_class=road_class, speed=speed,
                         outputs=outputs)
    assert ride.gd_n0 == pytest.approx(gd, rel=1e-12)   # the class's geometric mean
    # 0.5 %: the grid's quadrature and motovert's tail model (< 1 % of the tyre load's
    # variance lies beyond 500 Hz: 0.25 % of its RMS even if that tail were ignored).
    for name in outputs:
        ours = rms_from_psd(DGRID, np.abs(H[name])**2 * road)
        assert ride.rms[name] == pytest.approx(ours, rel=5e-3), name
    a_wk = rms_from_psd(DGRID, (wk_weighting(DGRID) * np.abs(H["acc_s"]))**2 * road)
    a_we = rms_from_psd(DGRID, (wk_weighting(DGRID, "We") * np.abs(H["acc_theta"]))**2 * road)
    assert ride.weighted_acc_wk == pytest.approx(a_wk, rel=5e-3)
    assert ride.weighted_acc_we == pytest.approx(a_we, rel=5e-3)
    # ISO 2631-1 8.2.3 / Table 1: pitch on the seat counts with k_ry = 0.4 m/rad
    assert ride.weighted_acc_total == pytest.approx(math.hypot(a_wk, 0.4 * a_we), rel=5e-3)
    static_front = v["m_s"] * G * v["b"] / (v["a"] + v["b"]) + v["m_uf"] * G
    sigma = rms_from_psd(DGRID, np.abs(H["tire_force_front"])**2 * road)
    assert ride.tire_load_ratio["front"] == pytest.approx(sigma / static_front, rel=5e-3)
    assert ride.lift_off_probability["front"] == pytest.approx(
        0.5 * math.erfc(static_front / (math.sqrt(2) * sigma)), rel=5e-2)


def test_half_car_ride_cli_json(half_file, capsys):
    V, gd = 31.0, 2.2e-4
    assert main(["ride", "--model", "half_car", "--params", str(half_file), "--gd-n0",
                 str(gd), "--speed", str(V), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    H = half_response(HALF, DGRID, V)
    road = iso8608_psd(DGRID, V, gd)
    for name in ("travel_front", "travel_rear"):
        # the travels converge (the body stands still above its modes: travel -> -r)
        ours = rms_from_psd(DGRID, np.abs(H[name])**2 * road)
        assert data["rms"][name] == pytest.approx(ours, rel=5e-3), name
    # No unsprung masses: the dampers pass the road velocity to the body, whose
    # accelerations then tend to (c/m) s r: |H|^2 G -> constant, no finite RMS.  motovert
    # must say so and report the band 0.05-500 Hz only.
    band = (DGRID >= 0.05) & (DGRID <= 500.0)
    for name in ("acc_s", "acc_theta"):
        assert name in data["band_limited"]
        ours = rms_from_psd(DGRID[band], (np.abs(H[name])**2 * road)[band])
        assert data["rms"][name] == pytest.approx(ours, rel=5e-3), name


def test_chain_modes_statics_and_response(chain_model):
    _, model = chain_model
    v = CHAIN
    M, C, K, er = chain_matrices(v)
    assert model.coordinates == ["z_r", "z_b", "z_w"]
    num = model.numeric("heavy_rider")
    assert np.allclose(num.K, K, rtol=1e-12) and np.allclose(num.C, C, rtol=1e-12)
    check_modes(modal_analysis(model, "heavy_rider"), M, C, K)
    # Statics: each spring carries everything above it.
    forces = model.static_loads("heavy_rider")["forces"]
    assert forces["K_c"] == pytest.approx(v["m_r"] * G, rel=1e-12)
    assert forces["K_s"] == pytest.approx((v["m_r"] + v["m_b"]) * G, rel=1e-12)
    assert forces["K_t"] == pytest.approx((v["m_r"] + v["m_b"] + v["m_w"]) * G, rel=1e-12)
    assert abs(forces["C_c"]) < 1e-9 and abs(forces["C_s"]) < 1e-9   # dampers: no preload
    f = np.logspace(-1, 2, 200)
    w = 2 * np.pi * f
    Z = complex_solve(M, C, K, np.broadcast_to(er, (f.size, 3)).astype(complex), w)
    fr = frequency_response(model, "heavy_rider", freq_hz=f, inputs=["road"],
                            outputs=["acc_r", "acc_s", "tire_force"])
    assert np.allclose(fr.get("acc_r", "road"), -(w**2) * Z[:, 0], rtol=1e-9)
    assert np.allclose(fr.get("acc_s", "road"), -(w**2) * Z[:, 1], rtol=1e-9)
    assert np.allclose(fr.get("tire_force", "road"), v["k_t"] * (1 - Z[:, 2]), rtol=1e-9)


def test_chain_ride_at_the_rider(chain_model, capsys):
    path, _ = chain_model
    v, V = CHAIN, 22.0
    M, C, K, er = chain_matrices(v)
    w = 2 * np.pi * FGRID
    Z = complex_solve(M, C, K, np.broadcast_to(er, (FGRID.size, 3)).astype(complex), w)
    road = iso8608_psd(FGRID, V, 4096e-6)                 # class E, its geometric mean
    assert main(["ride", "--model", str(path), "--road-class", "E", "--speed", str(V),
                 "--comfort-output", "acc_r", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    acc_r = np.abs(w**2 * Z[:, 0])**2 * road
    tyre = np.abs(v["k_t"] * (1 - Z[:, 2]))**2 * road
    # 0.5 %: quadrature and tails, as for the quarter car (every output converges here)
    assert data["rms"]["acc_r"] == pytest.approx(rms_from_psd(FGRID, acc_r), rel=5e-3)
    assert data["rms"]["tire_force"] == pytest.approx(rms_from_psd(FGRID, tyre), rel=5e-3)
    a_w = rms_from_psd(FGRID, wk_weighting(FGRID)**2 * acc_r)
    assert data["weighted_acc_wk"] == pytest.approx(a_w, rel=5e-3)
    # ISO 2631-1 6.3.2: the estimated VDV 1.4 a_w T^(1/4), T the exposure (3600 s)
    assert data["vdv_estimated"] == pytest.approx(1.4 * a_w * 3600.0**0.25, rel=5e-3)
    static = (v["m_r"] + v["m_b"] + v["m_w"]) * G
    ratio = next(iter(data["tire_load_ratio"].values()))
    assert ratio == pytest.approx(rms_from_psd(FGRID, tyre) / static, rel=5e-3)


def test_iso8608_class_values():
    # ISO 8608 Table: Gd(n0) [1e-6 m^3] of the classes, geometric means 16 x 4^k, bounds a
    # factor 2 either side.  Exact decimal arithmetic: 1e-12.
    from motovert.road import gd_n0

    for k, cls in enumerate("ABCDEFGH"):
        assert gd_n0(cls) == pytest.approx(16e-6 * 4**k, rel=1e-12)
        if cls != "A":
            assert gd_n0(cls, bound="lower") == pytest.approx(8e-6 * 4**k, rel=1e-12)
        if cls != "H":
            assert gd_n0(cls, bound="upper") == pytest.approx(32e-6 * 4**k, rel=1e-12)


def test_bike_absolute_outputs_are_the_static_pose(bike_file):
    """simulate(absolute=True) adds the static values: every load its preload, every
    height its sag below the unloaded reference.  By hand: the axle loads split b : a, each
    corner sinks by its spring's and its tyre's sag, the body's CG and pitch follow
    linearly from the two corners (the linear model's small pitch)."""
    v = BIKE
    wb = v["a"] + v["b"]
    bump = CosineBump(0.01, length=0.5, x0=0.5)
    common = dict(road=bump, speed=10.0, duration=0.2)
    absolute = simulate("motorcycle", str(bike_file), absolute=True, **common)
    dynamic = simulate("motorcycle", str(bike_file), **common)
    Fsf, Fsr = v["m_s"] * G * v["b"] / wb, v["m_s"] * G * v["a"] / wb
    Ftf, Ftr = Fsf + v["m_uf"] * G, Fsr + v["m_ur"] * G
    z_uf, z_ur = -Ftf / v["k_tf"], -Ftr / v["k_tr"]
    z_front, z_rear = z_uf - Fsf / v["k_sf"], z_ur - Fsr / v["k_sr"]
    ours = {"susp_force_front": Fsf, "susp_force_rear": Fsr, "tire_force_front": Ftf,
            "tire_force_rear": Ftr, "z_uf": z_uf, "z_ur": z_ur, "z_front": z_front,
            "z_rear": z_rear, "z_s": (v["b"] * z_front + v["a"] * z_rear) / wb,
            "theta": (z_front - z_rear) / wb, "travel_front": -Fsf / v["k_sf"],
            "travel_rear": -Fsr / v["k_sr"], "acc_s": 0.0}
    for name, value in ours.items():
        offset = absolute[name] - dynamic[name]
        # sums of a few products: round-off, 1e-12 of the largest static value
        assert np.allclose(offset, value, rtol=1e-10, atol=1e-12), name


def test_bike_cli_bode_per_wheel(bike_file, capsys):
    """Without --speed: each wheel's road on its own (inputs road_front, road_rear)."""
    assert main(["bode", "--params", str(bike_file), "--outputs", "theta", "travel_rear",
                 "tire_force_rear", "--fmin", "0.3", "--fmax", "60", "--points", "50",
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    f = np.array(data["freq_hz"])
    w = 2 * np.pi * f
    v = BIKE
    M, C, K, Er, Ev = bike_matrices(v)
    for j, wheel in enumerate(["road_front", "road_rear"]):
        X = complex_solve(M, C, K, Er[None, :, j] + 1j * w[:, None] * Ev[None, :, j], w)
        rear_road = 1.0 if wheel == "road_rear" else 0.0
        ours = {"theta": X[:, 1], "travel_rear": X[:, 0] - v["b"] * X[:, 1] - X[:, 3],
                "tire_force_rear": (v["k_tr"] + 1j * w * v["c_tr"]) * (rear_road - X[:, 3])}
        for name, h in ours.items():
            # 1e-9 relative (a 4x4 solve), the JSON's floats printed with repr
            assert np.allclose(data["magnitude"][name][wheel], np.abs(h), rtol=1e-9,
                               atol=1e-12 * np.abs(h).max()), (name, wheel)
