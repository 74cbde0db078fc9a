"""Comfort where the rider sits: ride, simulate and report at the comfort point.

Independent checks: the weighted RMS from the ride PSDs by :func:`weighted_rms_psd`, the
time-domain weighted RMS of a simulated random road against the spectral one, the seat
transmissibility against the rider's one-degree-of-freedom closed form, the Gaussian
lift-off probability against erfc.
"""

import json
import math

import numpy as np
import pytest

from motovert import comfort
from motovert.cli import main
from motovert.errors import InputError
from motovert.models import get_model
from motovert.profiles import CosineBump
from motovert.ride import LIFT_OFF_LOAD_RATIO, ride_response, ride_sweep
from motovert.simulate import RandomRoad, simulate

V = 20.0


@pytest.fixture(scope="module")
def rider():
    return get_model("motorcycle_rider")


@pytest.fixture(scope="module")
def ride_c(rider):
    return ride_response(rider, road_class="C", speed=V)


def _json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


# --------------------------------------------------------------------------- ride


def test_ride_judges_comfort_at_the_rider(ride_c):
    r = ride_c
    assert r.comfort_point == "acc_r"
    # tails of the weighted integrands are ~1e-11 of them (Wk, We fall off above 100 Hz)
    aw = comfort.weighted_rms_psd(r.freq_hz, r.psd["acc_r"], "Wk")
    awe = comfort.weighted_rms_psd(r.freq_hz, r.psd["acc_theta"], "We")
    assert r.weighted_acc_wk == pytest.approx(aw, rel=1e-9)
    assert r.weighted_acc_we == pytest.approx(awe, rel=1e-9)
    assert r.weighted_acc_total == pytest.approx(math.hypot(aw, 0.4 * awe), rel=1e-9)
    assert r.vdv_estimated == pytest.approx(1.4 * r.weighted_acc_wk * 3600.0**0.25, rel=1e-12)
    assert r.comfort == comfort.comfort_reaction(r.weighted_acc_total)
    # the rider is not the frame: a different number than at the CG
    assert abs(aw / comfort.weighted_rms_psd(r.freq_hz, r.psd["acc_s"], "Wk") - 1) > 0.05


def test_lyapunov_comfort_agrees_with_spectral(rider, ride_c):
    # Pade(10) delay at tau = 0.07 s, as test_ride's comparison: tolerance 1e-3
    ly = ride_response(rider, road_class="C", speed=V, method="lyapunov")
    assert ly.comfort_point == "acc_r"
    assert ly.weighted_acc_wk == pytest.approx(ride_c.weighted_acc_wk, rel=1e-3)
    assert ly.weighted_acc_we == pytest.approx(ride_c.weighted_acc_we, rel=1e-3)


def test_spectral_and_time_domain_weighted_rms_agree_on_a_random_road(rider, ride_c):
    # The same ISO 8608 class C road: the harmonic road of 400 waves over 0.01-10 cycles/m
    # (0.2-200 Hz at 20 m/s) in the time domain, the spectral integral over that band.
    # Record: 65 s, the first 5 s left out (the 0.4 Hz high-pass and the start from rest
    # decay as exp(-1.78 t)), T = 60 s. For a Gaussian process the time-averaged mean
    # square has relative std 1/sqrt(B T), B = (int G)^2 / int G^2 the equivalent bandwidth
    # of the weighted PSD G (about 11 Hz for acc_r, 9 Hz for the pitch): 2 % on the RMS
    # (half of it). A random-phase harmonic road is less random than that (its amplitudes
    # are fixed), so 4 x that Gaussian std is a safe tolerance.
    res = simulate(rider, road=RandomRoad("C", seed=3, n_waves=400), speed=V, duration=65.0,
                   dt=2e-3)
    tc = comfort.time_comfort(res.t, res["acc_r"], "acc_r", res["acc_theta"],
                              settle_time=5.0)
    f = ride_c.freq_hz
    band = (f >= 0.01 * V) & (f <= 10.0 * V)
    weighted = {"weighted_acc_wk": ride_c.psd["weighted_acc_wk"],
                "weighted_acc_we": ride_c.psd["acc_theta"] * comfort.weighting_magnitude(
                    "We", f) ** 2}
    for key, measured in (("weighted_acc_wk", tc.weighted_rms),
                          ("weighted_acc_we", tc.pitch_weighted_rms)):
        G = weighted[key][band]
        var = np.trapezoid(G, f[band])
        bandwidth = var**2 / np.trapezoid(G**2, f[band])
        tol = 4 * 0.5 / math.sqrt(bandwidth * tc.duration)
        assert measured == pytest.approx(math.sqrt(var), rel=tol), key
        # the band holds the whole weighted variance (the road band covers Wk's)
        assert math.sqrt(var) == pytest.approx(getattr(ride_c, key), rel=2e-3)


def test_lift_off_likely_marks_the_linear_ride_result():
    for road_class, likely in (("A", False), ("C", True)):
        r = ride_response("motorcycle", road_class=road_class, speed=V)
        for wheel, flag in r.lift_off_likely.items():
            ratio = r.tire_load_ratio[wheel]
            assert flag["load_ratio"] == ratio
            assert flag["probability"] == pytest.approx(
                0.5 * math.erfc(1 / (math.sqrt(2) * ratio)), rel=1e-12)
            assert flag["likely"] == (ratio >= LIFT_OFF_LOAD_RATIO) == likely, road_class
        assert r.valid is not likely and r.to_dict()["valid"] is not likely
        assert ("WARNING" in r.table()) is likely
    sw = ride_sweep("motorcycle", speeds=[V], road_classes="AC")
    assert sw.lift_off_likely["front"].tolist() == [[False, True]]
    assert sw.rows()[1]["lift_off_likely_rear"] is True


def test_ride_cli_json_and_options(capsys, ride_c):
    d = _json(capsys, ["ride", "--model", "motorcycle_rider", "--json"])
    assert d["comfort_point"] == "acc_r"
    assert d["weighted_acc_wk"] == pytest.approx(ride_c.weighted_acc_wk, rel=1e-12)
    assert d["weighted_acc_total"] == pytest.approx(ride_c.weighted_acc_total, rel=1e-12)
    assert d["vdv_estimated"] == pytest.approx(ride_c.vdv_estimated, rel=1e-12)
    assert d["comfort_iso2631"]["vdv_is_estimate"] is True
    assert d["lift_off_likely"]["front"]["likely"] is True
    d = _json(capsys, ["ride", "--model", "motorcycle_rider", "--comfort-output", "acc_seat",
                       "--exposure", "28800", "--json"])
    assert d["comfort_point"] == "acc_seat" and d["exposure_s"] == 28800.0
    assert d["vdv_estimated"] == pytest.approx(1.4 * d["weighted_acc_wk"] * 28800.0**0.25)
    assert d["comfort_iso2631"]["health"]["lower"] == pytest.approx(0.45)
    text = capsys.readouterr().out if main(["ride", "--model", "motorcycle_rider"]) == 0 else ""
    assert "comfort at acc_r" in text and "eVDV" in text and "WARNING" in text


def test_ride_psd_figure_of_the_rider_model(tmp_path):
    out = tmp_path / "psd.png"
    assert main(["ride", "--model", "motorcycle_rider", "--out", str(out)]) == 0
    assert out.stat().st_size > 1000


@pytest.mark.parametrize(("argv", "message"), [
    (["ride", "--comfort-output", "theta"], "comfort_output 'theta' must be a vertical "
     "acceleration [m/s^2], it is in [rad]"),
    (["ride", "--comfort-output", "acc_r"], "unknown comfort_output 'acc_r'"),
    (["ride", "--exposure", "abc"], "daily exposure duration must be a number [s]"),
    (["ride", "--exposure", "-1"], "daily exposure duration must be >= 1 [s]"),
    (["simulate", "--road", "bump", "--comfort-output", "theta"],
     "comfort output 'theta' must be a vertical acceleration [m/s^2], it is in [rad]"),
    (["report", "--comfort-output", "nope"], "unknown comfort output 'nope'"),
])
def test_cli_refuses_bad_comfort_options(capsys, tmp_path, argv, message):
    if argv[0] == "report":
        argv = [*argv, "--out", str(tmp_path / "r")]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err
    assert not (tmp_path / "r").exists()


def test_comfort_output_must_be_an_acceleration_in_the_api():
    with pytest.raises(InputError, match=r"comfort_output 'travel' must be a vertical"):
        ride_response("quarter_car", comfort_output="travel")


# --------------------------------------------------------------------------- simulate


def test_simulate_json_has_the_comfort_block(capsys):
    d = _json(capsys, ["simulate", "--road", "bump", "--model", "motorcycle_rider",
                       "--duration", "3", "--json"])
    from motovert._defaults import DEFAULT_BUMP, DEFAULT_SPEED_M_S

    bump = CosineBump(DEFAULT_BUMP.height_m, DEFAULT_BUMP.length_m, x0=DEFAULT_BUMP.x0_m)
    res = simulate("motorcycle_rider", road=bump, speed=DEFAULT_SPEED_M_S, duration=3.0)
    ref = comfort.time_comfort(res.t, res["acc_r"], "acc_r", res["acc_theta"])
    block = d["comfort"]
    assert {"point", "weighted_rms", "mtvv", "vdv", "crest_factor"} <= set(block)
    assert block["point"] == "acc_r"
    for key in ("weighted_rms", "mtvv", "vdv", "crest_factor"):
        assert block[key] == pytest.approx(getattr(ref, key), rel=1e-12), key
    assert block["rms_sufficient"] == ref.rms_sufficient
    d = _json(capsys, ["simulate", "--road", "bump", "--comfort-output", "acc_s", "--json"])
    assert d["comfort"]["point"] == "acc_s"


# --------------------------------------------------------------------------- report


def test_report_rider_section(rider):
    from motovert.report.rider_section import rider_data

    params = rider.params()
    f = np.geomspace(0.5, 30.0, 40)
    data = rider_data(rider, params, speed=V, road_classes=("B", "C"), freq_hz=f)
    # seat transmissibility: the rider's own equation m z_r'' = -k (z_r - z_S) - c (...)
    # gives (c s + k) / (m s^2 + c s + k) whatever the frame does; round-off of the
    # 10-state frequency response: 1e-9
    s = 2j * np.pi * f
    m, k, c = params["m_r"], params["k_r"], params["c_r"]
    closed = np.abs((c * s + k) / (m * s**2 + c * s + k))
    np.testing.assert_allclose(data["transmissibility"]["magnitude"], closed, rtol=1e-9)
    # seat vs CG: the numbers are the ride analysis' at each point
    for point in ("acc_s", "acc_seat", "acc_r"):
        sweep = ride_sweep(rider, params, speeds=[V], road_classes="BC", comfort_output=point)
        np.testing.assert_allclose(data["ride"][point]["weighted_acc_total"],
                                   sweep.weighted_acc_total[0], rtol=1e-12)
        assert data["bump"]["points"][point]["point"] == point


def test_report_section_of_the_rider_renders_with_units(rider):
    # the section as the report builds it (a full `motovert report --model motorcycle_rider`
    # once failed here): every table has a units row, every number its source's value
    from html_checks import Page, problems

    from motovert.report.rider_section import rider as rider_section
    from motovert.report.sections import Context

    html, data = rider_section(Context(model=rider, params=rider.params(),
                                       road_classes=("B", "C")))
    assert data["applicable"] and problems(html) == []
    page = Page(html)
    row = page.row("rider-bump", "acc_r")
    assert float(row["a_w"]["value"]) == pytest.approx(
        data["bump"]["points"]["acc_r"]["weighted_rms"], rel=1e-12)


def test_report_section_without_a_rider():
    from motovert.report.rider_section import rider
    from motovert.report.sections import Context

    model = get_model("quarter_car")
    html, data = rider(Context(model=model, params=model.params()))
    assert data == {"applicable": False} and "no rider" in html


def test_active_comparison_judges_both_sides_at_the_rider(rider):
    # the closed loop is a state space (no model): the comparison must weight the same
    # point on both sides, or the comfort change would compare the rider with the frame
    from motovert.active import compare

    r = compare(rider, controller="skyhook", bump=None, freq_hz=np.geomspace(0.5, 20.0, 20))
    assert r.passive_ride.comfort_point == r.active_ride.comfort_point == "acc_r"
    aw = comfort.weighted_rms_psd(r.active_ride.freq_hz, r.active_ride.psd["acc_r"], "Wk")
    assert r.active_ride.weighted_acc_wk == pytest.approx(aw, rel=1e-9)
    assert "acc_r Wk-weighted" in r.table()
