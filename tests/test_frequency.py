"""Tests of motovert.frequency: exact frequency responses, the wheelbase delay, Bode plots."""

import doctest
import json

import control
import numpy as np
import pytest
import sympy as sp

import motovert.analysis.frequency as analysis_frequency
import motovert.frequency as frequency
import motovert.plotting.frequency as plotting_frequency
from motovert.errors import InputError
from motovert.frequency import FrequencyResponse, frequency_response, transmissibility
from motovert.lti import single_road_state_space, state_space, symbolic_transfer_function
from motovert.models import get_model
from motovert.plotting.frequency import bode_plot

F = np.geomspace(0.1, 100.0, 400)

# A symmetric motorcycle: a = b and identical front and rear suspension, tyre and wheel.
SYMMETRIC = {"m_s": 230.0, "I_y": 55.0, "m_uf": 20.0, "m_ur": 20.0, "a": 0.7, "b": 0.7,
             "k_sf": 22000.0, "k_sr": 22000.0, "c_sf": 1600.0, "c_sr": 1600.0,
             "k_tf": 180000.0, "k_tr": 180000.0, "c_tf": 0.0, "c_tr": 0.0}


def _rel(a, b):
    """Largest error relative to each response's peak (gains span many decades)."""
    return float(np.max(np.abs(a - b) / np.abs(b).max(axis=-1, keepdims=True)))


# --------------------------------------------------------------------------- exactness


@pytest.mark.parametrize("name", ["motorcycle", "quarter_car", "half_car"])
def test_second_order_form_matches_python_control(name):
    # Two independent computations of the same rational functions: the batched solve of
    # (K - w^2 M + j w C) here, python-control's state-space evaluation of lti.state_space.
    # Both are backward stable; round-off with cond(K - w^2 M + j w C) <~ 1e4 on this grid
    # stays below 1e-10 of each gain's peak.
    fr = frequency_response(name, freq_hz=F)
    sys = state_space(name)
    ref = control.frequency_response(sys, 2 * np.pi * F).complex
    rows = [fr.output_labels.index(o) for o in sys.output_labels]
    assert fr.input_labels == sys.input_labels
    assert _rel(fr.complex[rows], ref) < 1e-9


def test_state_space_resolvent_matches_python_control():
    # The eigendecomposition path (cond(V) ~ 10 here): same 1e-9 round-off budget.
    sys = state_space("motorcycle")
    fr = frequency_response(sys, freq_hz=F)
    assert fr.output_labels == sys.output_labels and fr.params is None
    assert _rel(fr.complex, control.frequency_response(sys, 2 * np.pi * F).complex) < 1e-9


def test_defective_state_matrix_uses_batched_solves():
    # A Jordan block has no eigenvector basis (cond(V) = inf): the batched-solve fallback
    # must give C (sI - A)^-1 B = 1/(s + 1)^2 exactly (round-off only).
    sys = control.ss([[-1.0, 1.0], [0.0, -1.0]], [[0.0], [1.0]], [[1.0, 0.0]], [[0.0]],
                     inputs=["road"], outputs=["z_s"])
    fr = frequency_response(sys, freq_hz=F)
    s = 2j * np.pi * F
    np.testing.assert_allclose(fr.get("z_s", "road"), 1 / (s + 1) ** 2, rtol=1e-12)


def test_quarter_car_matches_symbolic_transfer_function():
    # lti.symbolic_transfer_function solves (M s^2 + C s + K) Q = E r with sympy; evaluated
    # at s = j w it must match the numeric solve to round-off (1e-10).
    model = get_model("quarter_car")
    values = {sp.Symbol(k): v for k, v in model.values("sport").items()}
    f = np.array([0.3, 1.9, 7.0, 15.0, 60.0])
    fr = frequency_response(model, "sport", freq_hz=f, inputs=["road"])
    for out in ("acc_s", "travel", "tire_force"):
        H = symbolic_transfer_function(model, output=out, input="road").xreplace(values)
        Hs = sp.lambdify(sp.Symbol("s"), H)(2j * np.pi * f)
        np.testing.assert_allclose(fr.get(out, "road"), Hs, rtol=1e-10)


def test_tyre_damping_is_exact():
    # With tyre damping the tyre force depends on road velocity (no proper displacement-input
    # realisation).  The velocity-input state space gives H_v = H / s exactly, so
    # j w H_v(j w) must equal the second-order response (1e-9, as above).
    params = {**get_model("motorcycle").params().to_dict(), "c_tf": 150.0, "c_tr": 200.0}
    fr = frequency_response("motorcycle", params, freq_hz=F,
                            inputs=["road_front", "road_rear"])
    sys = state_space("motorcycle", params, road="velocity",
                      inputs=["road_front_vel", "road_rear_vel"])
    ref = 2j * np.pi * F * control.frequency_response(sys, 2 * np.pi * F).complex
    rows = [fr.output_labels.index(o) for o in sys.output_labels]
    assert _rel(fr.complex[rows], ref) < 1e-9
    # far above wheel hop (16 Hz) the wheel stands still and the tyre force is the road
    # through k_t + j w c_t; at 100 Hz the wheel still moves ~(16/100)^2 = 3 %: 5 % tolerance
    tyre = np.abs(fr.get("tire_force_front", "road_front"))
    assert tyre[-1] == pytest.approx(abs(160000.0 + 2j * np.pi * F[-1] * 150.0), rel=0.05)


def test_hz_and_rad_s_grids_agree():
    a = frequency_response("quarter_car", freq_hz=F)
    b = frequency_response("quarter_car", omega=2 * np.pi * F)
    np.testing.assert_allclose(a.complex, b.complex, rtol=1e-14)
    np.testing.assert_allclose(b.freq_hz, F, rtol=1e-14)
    np.testing.assert_allclose(a.omega, 2 * np.pi * F, rtol=1e-15)


def test_parameter_batch_matches_single_sets():
    c = np.array([600.0, 1800.0, 3000.0])
    batch = frequency_response("motorcycle", freq_hz=F, param_arrays={"c_sr": c}, speed=15.0)
    assert batch.complex.shape == (3, 14, 3, F.size)
    base = get_model("motorcycle").params().to_dict()
    for k, value in enumerate(c):
        one = frequency_response("motorcycle", {**base, "c_sr": value}, freq_hz=F, speed=15.0)
        np.testing.assert_allclose(batch.complex[k], one.complex, rtol=1e-12, atol=1e-12)


# --------------------------------------------------------------------------- single road


def test_single_road_is_front_plus_delayed_rear():
    per_wheel = frequency_response("motorcycle", freq_hz=F, inputs=["road_front", "road_rear"])
    one = frequency_response("motorcycle", freq_hz=F, inputs=["road"], speed=14.0)
    tau = get_model("motorcycle").wheelbase_value() / 14.0
    assert one.delay_s == pytest.approx(tau, rel=1e-15)
    expected = (per_wheel.complex[:, 0] + per_wheel.complex[:, 1]
                * np.exp(-2j * np.pi * F * tau))
    np.testing.assert_allclose(one.complex[:, 0], expected, rtol=1e-13)


def test_exact_delay_matches_pade_state_space_where_pade_is_accurate():
    # Pade order 10 is accurate to ~1e-9 in phase for w tau < 4 (here tau = 0.07 s, so
    # f < 9 Hz); the state space then differs from the exact delay only by that error.
    f = np.geomspace(0.1, 9.0, 200)
    exact = frequency_response("motorcycle", freq_hz=f, inputs=["road"], speed=20.0)
    sys = single_road_state_space("motorcycle", speed=20.0, pade_order=10, forces=False)
    pade = control.frequency_response(sys, 2 * np.pi * f).complex
    rows = [exact.output_labels.index(o) for o in sys.output_labels]
    assert _rel(exact.complex[rows], pade) < 1e-6


def test_zero_delay_symmetric_bike_does_not_pitch():
    # a = b, identical ends, both wheels lifted at once (V -> infinity, tau = 1.4e-9 s):
    # the road moves the body in pure bounce.  The residual pitch is of order w tau / L of
    # the bounce (~1e-6 at 100 Hz), far below the bounce itself.
    fr = frequency_response("motorcycle", SYMMETRIC, freq_hz=F, speed=1e9, inputs=["road"])
    bounce = np.abs(fr.get("z_s", "road")).max()
    assert np.abs(fr.get("theta", "road")).max() < 1e-6 * bounce
    front = np.abs(fr.get("travel_front", "road"))
    np.testing.assert_allclose(np.abs(fr.get("travel_rear", "road")), front, rtol=1e-6)


def test_long_delay_averages_to_independent_wheels():
    # With tau = 100 s the cross term 2 Re(H_f conj(H_r) e^{j w tau}) ripples with period
    # 0.01 Hz; over 20 whole periods (4.9-5.1 Hz) it averages out, leaving |H_f|^2 + |H_r|^2
    # (the residual comes from the slow change of H across the window: < 1e-3).
    f = np.linspace(4.9, 5.1, 20001)
    wheels = frequency_response("motorcycle", freq_hz=f, inputs=["road_front", "road_rear"])
    one = frequency_response("motorcycle", freq_hz=f, inputs=["road"], speed=0.014)
    assert one.delay_s == pytest.approx(100.0)
    independent = (np.abs(wheels.complex[:, 0]) ** 2 + np.abs(wheels.complex[:, 1]) ** 2)
    mean_one = np.trapezoid(np.abs(one.complex[:, 0]) ** 2, f, axis=-1)
    mean_ind = np.trapezoid(independent, f, axis=-1)
    np.testing.assert_allclose(mean_one, mean_ind, rtol=1e-3)


def test_state_space_single_road_needs_wheelbase():
    sys = state_space("motorcycle", inputs=["road_front", "road_rear"])
    with pytest.raises(InputError, match=r"give its wheelbase= \[m\]"):
        frequency_response(sys, freq_hz=F, speed=20.0)
    fr = frequency_response(sys, freq_hz=F, speed=20.0, wheelbase=1.4)
    ref = frequency_response("motorcycle", freq_hz=F, speed=20.0, inputs=["road"])
    rows = [ref.output_labels.index(o) for o in fr.output_labels]
    assert _rel(fr.complex, ref.complex[rows]) < 1e-9


# --------------------------------------------------------------------------- results


def test_transmissibility_defaults():
    tr = transmissibility("motorcycle", freq_hz=F)
    assert tr.input_labels == ["road_front", "road_rear"]
    assert tr.output_labels == ["z_s", "theta", "acc_s", "acc_theta", "travel_front",
                                "travel_rear", "tire_force_front", "tire_force_rear"]
    assert tr.unit("tire_force_front", "road_front") == "N / m"
    one = transmissibility("motorcycle", freq_hz=F, speed=20.0)
    assert one.input_labels == ["road"] and one.speed == 20.0
    q = transmissibility("quarter_car", freq_hz=F, speed=20.0)  # one road: speed is moot
    assert q.input_labels == ["road"] and q.delay_s is None
    # body bounce follows the road at low frequency: |z_s / r| -> 1
    assert np.abs(q.get("z_s", "road"))[0] == pytest.approx(1.0, abs=1e-2)


def test_to_frd_keeps_names_and_data():
    fr = frequency_response("quarter_car", freq_hz=F)
    frd = fr.to_frd()
    assert isinstance(frd, control.FrequencyResponseData)
    assert frd.input_labels == fr.input_labels and frd.output_labels == fr.output_labels
    np.testing.assert_allclose(frd.omega, 2 * np.pi * F)
    np.testing.assert_allclose(frd.complex, fr.complex)
    batch = frequency_response("quarter_car", freq_hz=F, param_arrays={"c_s": [1e3, 2e3]})
    with pytest.raises(InputError, match="single parameter set"):
        batch.to_frd()


def test_to_dict_is_json_and_holds_magnitude_and_phase():
    fr = frequency_response("motorcycle", freq_hz=F[:5], speed=20.0, outputs=["acc_s"])
    d = json.loads(json.dumps(fr.to_dict(), allow_nan=False))
    assert d["inputs"] == ["road", "force_front", "force_rear"] and d["outputs"] == ["acc_s"]
    np.testing.assert_allclose(d["magnitude"]["acc_s"]["road"], fr.magnitude[0, 0])
    np.testing.assert_allclose(d["phase_deg"]["acc_s"]["road"], np.degrees(fr.phase[0, 0]))
    assert d["speed_m_s"] == 20.0 and d["wheelbase_delay_s"] == pytest.approx(0.07)
    assert "peak |H|" in fr.table()


def test_phase_is_unwrapped():
    fr = frequency_response("motorcycle", freq_hz=F, speed=20.0, inputs=["road"])
    jumps = np.abs(np.diff(fr.phase, axis=-1))
    assert jumps.max() < np.pi


# --------------------------------------------------------------------------- errors


@pytest.mark.parametrize("kwargs, match", [
    ({"freq_hz": []}, r"non-empty"),
    ({"freq_hz": [1.0, np.nan]}, r"must be finite \[Hz\]"),
    ({"freq_hz": [-1.0, 1.0]}, r"must be >= 0 \[Hz\]"),
    ({"omega": [np.inf]}, r"must be finite \[rad/s\]"),
    ({"freq_hz": [1.0], "omega": [1.0]}, r"not both"),
    ({"speed": 0.0}, r"forward speed V must be > 0 \[m/s\], got 0.0"),
    ({"speed": -5.0}, r"must be > 0 \[m/s\]"),
    ({"speed": float("nan")}, r"forward speed V must be finite \[m/s\]"),
    ({"outputs": ["acc_z"]}, r"unknown motorcycle output\(s\) 'acc_z'; valid: z_s"),
    ({"inputs": ["road"]}, r"unknown motorcycle input\(s\) 'road'"),
    ({"inputs": ["road_front"], "speed": 20.0}, r"valid: road, force_front, force_rear"),
])
def test_bad_inputs_raise_input_error(kwargs, match):
    with pytest.raises(InputError, match=match):
        frequency_response("motorcycle", **kwargs)


@pytest.mark.parametrize("band, match", [((1.0, 1.0), "is empty"), ((10.0, 1.0), "is inverted"),
                                         ((0.0, 1.0), "must be > 0"), ((1.0, np.nan), "finite")])
def test_bad_band_raises(band, match):
    with pytest.raises(InputError, match=match):
        frequency.log_frequency_grid(*band)


def test_wrong_system_arguments():
    sys = state_space("quarter_car")
    with pytest.raises(InputError, match="params and param_arrays apply to a VehicleModel"):
        frequency_response(sys, "sport")
    with pytest.raises(InputError, match="wheelbase= applies to a control.StateSpace"):
        frequency_response("motorcycle", wheelbase=1.4)
    with pytest.raises(InputError, match="expected a VehicleModel"):
        frequency_response(42)
    with pytest.raises(InputError, match="continuous-time"):
        frequency_response(control.c2d(sys, 0.01))
    with pytest.raises(InputError, match="no road input"):
        transmissibility(control.ss(-1.0, 1.0, 1.0, 0.0, inputs="u", outputs="y"))


# --------------------------------------------------------------------------- plots


def test_bode_plot_draws_the_magnitudes_and_phases():
    fr = transmissibility("motorcycle", freq_hz=F, speed=20.0)
    fig = fr.plot()
    lines = {ln.get_label(): ln for ax in fig.axes[:-1] for ln in ax.lines}
    assert set(lines) == {f"{o} / road" for o in fr.output_labels}
    for o in fr.output_labels:
        np.testing.assert_allclose(lines[f"{o} / road"].get_ydata(), np.abs(fr.get(o, "road")))
        np.testing.assert_allclose(lines[f"{o} / road"].get_xdata(), F)
    # gains sharing a unit share an axes: m/m, rad/m, m/s^2/m, rad/s^2/m, N/m + phase
    assert len(fig.axes) == 6
    assert fig.axes[-1].get_xlabel() == "frequency [Hz]"
    phase = {ln.get_label(): ln for ln in fig.axes[-1].lines}
    # the phase panel is wrapped into (-180, 180] deg: numpy's angle of the complex gain
    # (a NaN breaks the line at each wrap, so no vertical line is drawn there)
    y = np.asarray(phase["acc_s / road"].get_ydata(), dtype=float)
    np.testing.assert_allclose(y[~np.isnan(y)],
                               np.degrees(np.angle(fr.get("acc_s", "road"))), atol=1e-9)
    assert phase["acc_s / road"].get_color() == lines["acc_s / road"].get_color()
    assert fig.axes[-1].get_legend() is not None


def test_bode_plot_options():
    fr = frequency_response("quarter_car", freq_hz=F, outputs=["travel"], inputs=["road"])
    fig = bode_plot(fr, phase=False, db=True)
    assert len(fig.axes) == 1
    np.testing.assert_allclose(fig.axes[0].lines[0].get_ydata(),
                               20 * np.log10(np.abs(fr.get("travel", "road"))))
    with pytest.raises(InputError, match="unknown output"):
        bode_plot(fr, outputs=["acc_s"])
    batch = frequency_response("quarter_car", freq_hz=F, param_arrays={"c_s": [1e3, 2e3]})
    with pytest.raises(InputError, match="one parameter set"):
        batch.plot()


def test_result_is_frozen():
    fr = frequency_response("quarter_car", freq_hz=F)
    assert isinstance(fr, FrequencyResponse)
    with pytest.raises(AttributeError):
        fr.speed = 3.0


# motovert.frequency re-exports motovert.analysis.frequency (and plant), which hold the examples
@pytest.mark.parametrize("module", [analysis_frequency, plotting_frequency])
def test_docstring_examples_run(module):
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0 and result.attempted > 0
