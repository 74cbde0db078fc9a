"""Tests of motovert.ride: random-road response against closed forms and between methods."""

import doctest
import json
import math

import numpy as np
import pytest
import sympy as sp
from references.lagrangian import quarter_car_closed_forms
from scipy import special

import motovert.analysis.ride as analysis_ride
import motovert.analysis.ride_spectral as analysis_ride_spectral
import motovert.plotting.ride as plotting_ride
from motovert import comfort, road
from motovert.errors import InputError, UnstableSystemError
from motovert.frequency import frequency_response
from motovert.lti import state_space
from motovert.models import get_model
from motovert.ride import ride_frequency_grid, ride_response, ride_sweep

SYMMETRIC = {"m_s": 230.0, "I_y": 55.0, "m_uf": 20.0, "m_ur": 20.0, "a": 0.7, "b": 0.7,
             "k_sf": 22000.0, "k_sr": 22000.0, "c_sf": 1600.0, "c_sr": 1600.0,
             "k_tf": 180000.0, "k_tr": 180000.0, "c_tf": 0.0, "c_tr": 0.0}
RELATIVE = ["theta", "acc_s", "acc_theta", "travel_front", "travel_rear", "susp_force_front",
            "susp_force_rear", "tire_force_front", "tire_force_rear"]


def _closed_forms(params, road_class, speed):
    """RMS of body acceleration, travel and tyre force from REFERENCES.md (white velocity)."""
    cf = quarter_car_closed_forms()
    sub = {sp.Symbol(k): v for k, v in get_model("quarter_car").params(params).items()}
    sub[cf["W"]] = road.white_velocity_intensity(road_class, speed)
    return {out: math.sqrt(float(cf[key].xreplace(sub))) for out, key in
            (("acc_s", "var_body_acc"), ("travel", "var_travel"),
             ("tire_force", "var_tyre_force"))}


# --------------------------------------------------------------------------- closed forms


@pytest.mark.parametrize("params", ["sport", "mathworks"])
@pytest.mark.parametrize("road_class, speed", [("A", 8.0), ("C", 20.0), ("E", 35.0)])
def test_quarter_car_matches_closed_forms_spectral(params, road_class, speed):
    # REFERENCES.md closed forms (white road velocity, Lyapunov-verified).  Spectral
    # quadrature on the default grid: trapezoid error ~1e-6 (1000 points/decade, peaks wider
    # than 30 steps), the analytic tails leave ~3e-5 of the tyre force (the (f_hop/f)^2
    # correction of its p = -2 tail at 500 Hz).  Tolerance 1e-3 as the issue asks.
    exact = _closed_forms(params, road_class, speed)
    r = ride_response("quarter_car", params, road_class=road_class, speed=speed)
    for out, value in exact.items():
        assert r.rms[out] == pytest.approx(value, rel=1e-3), out
    assert r.band_hz == (0.05, 500.0)


@pytest.mark.parametrize("params", ["sport", "mathworks"])
def test_quarter_car_matches_closed_forms_lyapunov(params):
    # Same closed forms; the Lyapunov solution is exact up to round-off (1e-9).
    exact = _closed_forms(params, "C", 20.0)
    r = ride_response("quarter_car", params, road_class="C", speed=20.0, method="lyapunov")
    for out, value in exact.items():
        assert r.rms[out] == pytest.approx(value, rel=1e-9), out
    assert r.omitted == ["z_s", "z_u"]  # absolute displacements: infinite variance


def test_tyre_force_tail_is_the_closed_form():
    # The integrand of the undamped tyre force tends to k_t^2 Gd(n0) n0^2 V / f^2, whose
    # tail beyond f_hi is k_t^2 Gd(n0) n0^2 V / f_hi; the wheel still moves (f_hop/f_hi)^2
    # ~ 1e-3 at 500 Hz, which the fitted exponent only partly captures: 1 % tolerance.
    r = ride_response("quarter_car", road_class="C", speed=20.0)
    tail = 190000.0**2 * road.gd_n0("C") * road.N0**2 * 20.0 / 500.0
    assert r.tail_fraction["tire_force"] * r.rms["tire_force"] ** 2 == pytest.approx(tail,
                                                                                   rel=1e-2)


# --------------------------------------------------------------------------- methods


@pytest.mark.parametrize("params, speed", [("sport", 20.0), ("sport", 40.0), ("paper", 20.0)])
def test_spectral_and_lyapunov_agree(params, speed):
    # Exact delay against a Pade(10) delay.  At V >= 20 m/s (tau <= 0.07 s) the Pade phase
    # error is < 1e-6 up to the wheel hops; the spectral quadrature and tails leave < 1e-4
    # (measured 3e-5, tyre forces).  The 'paper' set (damping ratios down to 0.0055) checks
    # the grid refinement around lightly damped poles.  Tolerance 1e-3.
    s = ride_response("motorcycle", params, speed=speed)
    ly = ride_response("motorcycle", params, speed=speed, method="lyapunov")
    assert sorted(ly.rms) == sorted(RELATIVE)
    for out in RELATIVE:
        assert ly.rms[out] == pytest.approx(s.rms[out], rel=1e-3), out
    assert ly.weighted_acc_wk == pytest.approx(s.weighted_acc_wk, rel=1e-3)
    assert ly.pade_order == 10 and ly.comfort == s.comfort


def test_low_speed_needs_a_higher_pade_order():
    # At V = 5 m/s, tau = 0.28 s and w tau ~ 28 at the wheel hops: Pade(6) is far off
    # (> 5 % in body acceleration), Pade(14) agrees with the exact delay to 1e-3.
    s = ride_response("motorcycle", speed=5.0)
    low = ride_response("motorcycle", speed=5.0, method="lyapunov", pade_order=6)
    high = ride_response("motorcycle", speed=5.0, method="lyapunov", pade_order=14)
    assert abs(low.rms["acc_s"] / s.rms["acc_s"] - 1) > 0.05
    for out in RELATIVE:
        assert high.rms[out] == pytest.approx(s.rms[out], rel=1e-3), out


def test_zero_delay_symmetric_bike_does_not_pitch():
    # Both wheels see the road at once (tau = 1.4e-9 s) on a symmetric bike: no pitch, and
    # front and rear travel are equal.  Pitch variance cancels to round-off.
    r = ride_response("motorcycle", SYMMETRIC, speed=1e9)
    assert r.rms["acc_theta"] < 1e-6 * r.rms["acc_s"]
    assert r.rms["travel_rear"] == pytest.approx(r.rms["travel_front"], rel=1e-6)


def test_long_delay_wheels_respond_independently():
    # A 1000 m wheelbase at 20 m/s (tau = 50 s): front and rear inputs decorrelate, so each
    # variance is the sum of the front-only and rear-only variances.  The cross term's
    # integral decays like exp(-2 pi gamma tau) (gamma the resonance half-widths, >= 0.2 Hz)
    # once the 0.02 Hz ripple is resolved (grid step 1e-3 Hz); the three runs share the
    # grid, so quadrature and tail errors cancel.  Tolerance 1e-4.
    outs = ["acc_s", "acc_theta", "travel_front", "travel_rear", "tire_force_front",
            "tire_force_rear"]
    f = np.linspace(0.05, 100.0, 100001)
    both = ride_response(state_space("motorcycle", inputs=["road_front", "road_rear"],
                                     outputs=outs), wheelbase=1000.0, speed=20.0, freq_hz=f)
    front = ride_response(state_space("motorcycle", inputs=["road_front"], outputs=outs),
                          speed=20.0, freq_hz=f)
    rear = ride_response(state_space("motorcycle", inputs=["road_rear"], outputs=outs),
                         speed=20.0, freq_hz=f)
    for out in outs:
        assert both.rms[out] ** 2 == pytest.approx(front.rms[out] ** 2 + rear.rms[out] ** 2,
                                                   rel=1e-4), out


# --------------------------------------------------------------------------- consistency


def test_psd_is_transmissibility_times_road_psd():
    r = ride_response("motorcycle", road_class="B", speed=15.0)
    fr = frequency_response("motorcycle", freq_hz=r.freq_hz, inputs=["road"], speed=15.0,
                            outputs=["acc_s", "tire_force_rear"])
    G = road.temporal_psd(r.freq_hz, 15.0, "B")
    for out in ("acc_s", "tire_force_rear"):
        np.testing.assert_allclose(r.psd[out], np.abs(fr.get(out, "road")) ** 2 * G,
                                   rtol=1e-10)
        band = math.sqrt(np.trapezoid(r.psd[out], r.freq_hz))
        # the RMS adds the tails to the band integral; tail_fraction says how much
        assert band**2 == pytest.approx(r.rms[out] ** 2 * (1 - r.tail_fraction[out]),
                                        rel=1e-9)


def test_weighted_acceleration_and_comfort_follow_iso2631():
    r = ride_response("motorcycle", road_class="C", speed=20.0)
    aw = comfort.weighted_rms_psd(r.freq_hz, r.psd["acc_s"], "Wk")
    # tails of the Wk-weighted integrand are ~1e-11 of it (Wk falls off above 100 Hz)
    assert r.weighted_acc_wk == pytest.approx(aw, rel=1e-9)
    # the verdict is on the vector sum with the We-weighted pitch (k = 0.4 m/rad)
    awe = comfort.weighted_rms_psd(r.freq_hz, r.psd["acc_theta"], "We")
    assert r.weighted_acc_we == pytest.approx(awe, rel=1e-9)
    assert r.weighted_acc_total == pytest.approx(np.hypot(aw, 0.4 * awe), rel=1e-9)
    assert r.comfort_point == "acc_s"
    assert r.comfort == comfort.comfort_reaction(r.weighted_acc_total)
    np.testing.assert_allclose(r.psd["weighted_acc_wk"],
                               r.psd["acc_s"] * comfort.weighting_magnitude("Wk", r.freq_hz) ** 2)


def test_tyre_load_ratio_and_lift_off():
    r = ride_response("motorcycle", road_class="D", speed=25.0)
    static = get_model("motorcycle").static_loads()["forces"]
    for wheel, edge, out in (("front", "K1", "tire_force_front"),
                             ("rear", "K2", "tire_force_rear")):
        assert r.static_tire_load[wheel] == pytest.approx(static[edge], rel=1e-12)
        ratio = r.rms[out] / static[edge]
        assert r.tire_load_ratio[wheel] == pytest.approx(ratio, rel=1e-12)
        assert r.lift_off_probability[wheel] == pytest.approx(
            0.5 * special.erfc(1 / (math.sqrt(2) * ratio)), rel=1e-12)


def test_band_limited_outputs_are_flagged():
    r = ride_response("motorcycle", speed=20.0)
    # absolute displacements follow the road (integrand ~ f^-2 at low f): no finite RMS
    assert r.band_limited == ["z_s", "z_uf", "z_ur", "z_front", "z_rear"]
    damped = {**get_model("quarter_car").params().to_dict(), "c_t": 150.0}
    q = ride_response("quarter_car", damped)
    assert "tire_force" in q.band_limited  # integrand -> c_t^2 w^2 G(f) = const
    assert "tire_force" in ride_response("quarter_car", damped, method="lyapunov").omitted


def test_sweep_matches_single_calls_and_scales_with_roughness():
    speeds = np.array([5.0, 12.0, 30.0])
    sw = ride_sweep("motorcycle", speeds=speeds, road_classes="ACH")
    assert sw.shape == (3, 3) and sw.road_classes == ["A", "C", "H"]
    one = ride_response("motorcycle", road_class="C", speed=12.0)
    for out, value in one.rms.items():
        assert sw.rms[out][1, 1] == pytest.approx(value, rel=1e-12)
    assert sw.weighted_acc_wk[1, 1] == pytest.approx(one.weighted_acc_wk, rel=1e-12)
    assert sw.comfort[1, 1] == one.comfort
    assert sw.tire_load_ratio["rear"][1, 1] == pytest.approx(one.tire_load_ratio["rear"])
    # the PSD is proportional to Gd(n0): RMS scales as sqrt(Gd(n0)) exactly
    ratio = sw.rms["acc_s"][:, 2] / sw.rms["acc_s"][:, 0]
    np.testing.assert_allclose(ratio, math.sqrt(road.gd_n0("H") / road.gd_n0("A")), rtol=1e-12)
    rows = sw.rows()
    assert len(rows) == 9 and rows[4]["road_class"] == "C" and rows[4]["speed_m_s"] == 12.0
    assert json.dumps(sw.to_dict(), allow_nan=False)
    assert "a_w Wk" in sw.table()


def test_quarter_car_rms_grows_as_sqrt_speed():
    # One road, w = 2: G(f) = Gd(n0) n0^2 V / f^2, so every RMS is proportional to sqrt(V).
    sw = ride_sweep("quarter_car", speeds=[4.0, 16.0], road_classes="B")
    for out in ("acc_s", "travel", "tire_force"):
        assert sw.rms[out][1, 0] == pytest.approx(2 * sw.rms[out][0, 0], rel=1e-12)


def test_state_space_input_matches_model():
    # e.g. a closed loop from another engineer: named road inputs, wheelbase given
    model = get_model("motorcycle")
    loads = model.static_loads()["forces"]
    sys = state_space(model, inputs=["road_front", "road_rear"])
    r = ride_response(sys, wheelbase=model.wheelbase_value(), road_class="C", speed=20.0,
                      static_loads={"front": loads["K1"], "rear": loads["K2"]})
    ref = ride_response(model, road_class="C", speed=20.0)
    for out, value in ref.rms.items():
        assert r.rms[out] == pytest.approx(value, rel=1e-9), out
    assert r.tire_load_ratio == pytest.approx(ref.tire_load_ratio, rel=1e-9)
    ly = ride_response(sys, wheelbase=1.4, method="lyapunov")
    assert ly.rms["acc_s"] == pytest.approx(ref.rms["acc_s"], rel=1e-3)
    # road-velocity inputs (white noise form) give the same relative outputs
    vel = state_space(model, road="velocity", inputs=["road_front_vel", "road_rear_vel"])
    v = ride_response(vel, wheelbase=1.4)
    for out in RELATIVE:
        assert v.rms[out] == pytest.approx(ref.rms[out], rel=1e-9), out


def test_to_dict_has_the_cli_payload():
    d = json.loads(json.dumps(ride_response("motorcycle").to_dict(), allow_nan=False))
    for key in ("road_class", "gd_n0", "speed_m_s", "band_hz", "rms", "weighted_acc_wk",
                "comfort", "tire_load_ratio", "lift_off_probability"):
        assert key in d
    assert set(d["rms"]) == set(get_model("motorcycle").output_names)
    assert d["road_class"] == "C" and d["gd_n0"] == 256e-6 and d["speed_m_s"] == 20.0
    assert set(d["tire_load_ratio"]) == {"front", "rear"}
    q = ride_response("quarter_car", gd_n0=1e-4)
    assert q.road_class is None and q.gd_n0 == 1e-4
    assert set(q.rms) == set(get_model("quarter_car").output_names)


def test_grid_refines_lightly_damped_poles():
    # zeta = 0.001 at 3 Hz: half-width 0.003 Hz, far below the 100/decade step (0.07 Hz)
    lam = 2 * np.pi * 3.0 * (-0.001 + 1j)
    plain, fine = ride_frequency_grid((0.1, 10.0), 100), ride_frequency_grid(
        (0.1, 10.0), 100, poles=[lam])
    near = np.abs(fine - 3.0) <= 0.003 * (1 + 1e-9)  # one half-width each side
    assert near.sum() == 9 and np.abs(plain - 3.0).min() > 0.003  # 4 per half-width


# --------------------------------------------------------------------------- errors


@pytest.mark.parametrize("kwargs, error, match", [
    ({"road_class": "Z"}, InputError, r"unknown ISO 8608 road class 'Z'; valid: A, B"),
    ({"speed": 0.0}, InputError, r"forward speed V must be > 0 \[m/s\], got 0.0"),
    ({"speed": float("nan")}, InputError, r"forward speed V must be finite \[m/s\]"),
    ({"speed": [10.0, 20.0]}, InputError, r"use ride_sweep"),
    ({"band_hz": (5.0, 5.0)}, InputError, r"band is empty"),
    ({"band_hz": (500.0, 0.05)}, InputError, r"band is inverted"),
    ({"band_hz": (0.0, 10.0)}, InputError, r"must be > 0 \[Hz\]"),
    ({"method": "monte carlo"}, InputError, r"unknown ride method"),
    ({"gd_n0": -1.0}, InputError, r"Gd\(n0\) must be > 0 \[m\^3\]"),
    ({"freq_hz": [1.0, 0.5]}, InputError, r"strictly increasing"),
    ({"waviness": 2.5, "method": "lyapunov"}, InputError, r"waviness w = 2"),
    ({"points_per_decade": 3}, InputError, r"points_per_decade must be a whole number >= 10"),
])
def test_bad_inputs_raise(kwargs, error, match):
    with pytest.raises(error, match=match):
        ride_response("motorcycle", **kwargs)


def test_undamped_or_unstable_systems_raise():
    undamped = {**get_model("quarter_car").params().to_dict(), "c_s": 0.0}
    with pytest.raises(UnstableSystemError, match=r"undamped mode at .* Hz"):
        ride_response("quarter_car", undamped)
    sys = state_space("motorcycle", inputs=["road_front", "road_rear"])
    with pytest.raises(InputError, match=r"give its wheelbase= \[m\]"):
        ride_response(sys)
    with pytest.raises(InputError, match="no road input"):
        ride_sweep(state_space("quarter_car", inputs=["force"]), speeds=[10.0])
    with pytest.raises(InputError, match=r"forward speed V must be > 0"):
        ride_sweep("quarter_car", speeds=[10.0, -1.0])


# --------------------------------------------------------------------------- plots


def test_psd_plot_draws_the_psds():
    r = ride_response("motorcycle")
    fig = r.plot(outputs=["acc_s", "weighted_acc_wk", "travel_front"])
    lines = {ln.get_label().split(" (")[0]: ln for ax in fig.axes for ln in ax.lines}
    for out in ("acc_s", "weighted_acc_wk", "travel_front"):
        np.testing.assert_allclose(lines[out].get_ydata(), r.psd[out])
    assert len(fig.axes) == 2  # m/s^2 and m
    with pytest.raises(InputError, match="variances only"):
        ride_response("motorcycle", method="lyapunov").plot()


def test_sweep_plot_draws_the_metric():
    sw = ride_sweep("quarter_car", speeds=[10.0, 20.0, 30.0], road_classes="BD")
    fig = sw.plot("tire_load_ratio_wheel")
    ax = fig.axes[0]
    np.testing.assert_allclose(ax.lines[1].get_ydata(), sw.tire_load_ratio["wheel"][:, 1])
    np.testing.assert_allclose(ax.lines[0].get_xdata(), sw.speeds)
    with pytest.raises(InputError, match="unknown sweep metric"):
        sw.plot("comfort")


# motovert.ride re-exports motovert.analysis.ride and ride_spectral, which hold the examples
@pytest.mark.parametrize("module", [analysis_ride, analysis_ride_spectral, plotting_ride])
def test_docstring_examples_run(module):
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0 and result.attempted > 0


def test_benchmark_script_runs_and_agrees():
    # benchmarks/ride.py on tiny sizes (no timing asserted): every route gives the same numbers
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "benchmarks" / "ride.py"
    spec = importlib.util.spec_from_file_location("benchmark_ride", path)
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    assert bench.frequency_benchmark(n_freq=50, repeat=1)["error"] < 1e-9
    sweep = bench.sweep_benchmark(n_speeds=2, every=2, repeat=1)
    assert sweep["error_loop"] < 1e-12 and sweep["error_control"] < 1e-4
