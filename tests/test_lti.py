"""Tests of motovert.lti: named state spaces, transfer functions and the wheelbase delay.

Independent references (each test names its own):
* ``tests/references/lagrangian.py``: M, C, K, E_road, E_road_vel, E_force derived with
  sympy.physics.mechanics; the frequency responses below are computed by hand from them,
  ``Q(jw) = (K - w^2 M + j w C)^-1 [E_r + j w E_v, E_f]``, and mapped to the outputs with the
  definitions of the output signals written out in the tests.
* Statics of a rigid body on two supports: raising the front contact by r moves the body
  rigidly, z_s = r b/(a + b), theta = r/(a + b), with no change of any spring force.
* Pade approximant of e^{-x}: error leading term (N!)^2 / ((2N)! (2N+1)!) x^(2N+1)
  (Baker & Graves-Morris, "Pade Approximants", 2nd ed., sec. 1.2).
"""

import math
import re

import control
import numpy as np
import pytest
import sympy as sp
from references.lagrangian import motorcycle, quarter_car

from motovert.errors import InputError
from motovert.lti import (
    realisation,
    single_road_state_space,
    state_space,
    symbolic_transfer_function,
    transfer_function,
)
from motovert.models import get_model

KEYS = ("M", "C", "K", "E_road", "E_road_vel", "E_force")
BIKE_OUTPUTS = ["z_s", "theta", "z_uf", "z_ur", "z_front", "z_rear", "acc_s", "acc_theta",
                "travel_front", "travel_rear", "susp_force_front", "susp_force_rear",
                "tire_force_front", "tire_force_rear"]
W = np.logspace(-1, 3, 60)  # [rad/s], 0.016 Hz to 160 Hz: below bounce to far above hop


def reference_numeric(ref, values):
    subs = {sp.Symbol(k): float(v) for k, v in values.items()}
    return {k: np.array(ref[k].xreplace(subs), dtype=float) for k in KEYS}


def freqresp(sys, w):
    """Frequency response array (n_out, n_in, n_w) of a state space at s = j w."""
    return np.asarray(sys(1j * np.asarray(w)), dtype=complex).reshape(
        sys.noutputs, sys.ninputs, len(w))


def hand_coordinate_response(mats, w):
    """Q (n_w, n_q, n_road + n_force) for road displacement and force inputs, by hand."""
    out = []
    for wk in w:
        dyn = mats["K"] - wk**2 * mats["M"] + 1j * wk * mats["C"]
        rhs = np.hstack([mats["E_road"] + 1j * wk * mats["E_road_vel"], mats["E_force"]])
        out.append(np.linalg.solve(dyn, rhs))
    return np.array(out)


def hand_bike_outputs(Q, w, v):
    """Output responses by their definitions (motorcycle docstring), from Q [z_s, theta,
    z_uf, z_ur] per unit input; jw is d/dt, tyre terms use the road columns."""
    jw = 1j * np.asarray(w)[:, None]
    zs, th, zf, zr = (Q[:, i, :] for i in range(4))
    travel_f = zs + v["a"] * th - zf
    travel_r = zs - v["b"] * th - zr
    unit_rf = np.array([1.0, 0, 0, 0])  # the road_front column moves the front road
    unit_rr = np.array([0, 1.0, 0, 0])
    return {
        "z_s": zs, "theta": th, "z_uf": zf, "z_ur": zr,
        "z_front": zs + v["a"] * th, "z_rear": zs - v["b"] * th,
        "acc_s": jw**2 * zs, "acc_theta": jw**2 * th,
        "travel_front": travel_f, "travel_rear": travel_r,
        "susp_force_front": -(v["k_sf"] + jw * v["c_sf"]) * travel_f,
        "susp_force_rear": -(v["k_sr"] + jw * v["c_sr"]) * travel_r,
        "tire_force_front": -(v["k_tf"] + jw * v["c_tf"]) * (zf - unit_rf),
        "tire_force_rear": -(v["k_tr"] + jw * v["c_tr"]) * (zr - unit_rr),
    }


@pytest.fixture(scope="module")
def bike():
    return get_model("motorcycle")


@pytest.fixture(scope="module")
def ref_bike():
    return motorcycle()


@pytest.fixture(scope="module")
def damped_tyres(bike):
    """The sport set with tyre damping (a few per cent of critical in wheel hop)."""
    return bike.params("sport").replace(c_tf=150.0, c_tr=200.0)


# ----------------------------------------------------------------------------- static gains


@pytest.mark.parametrize("set_name", ["sport", "mathworks"])
def test_quarter_car_static_gains_follow_the_road(set_name):
    sys = state_space("quarter_car", set_name, inputs=["road"])
    gain = dict(zip(sys.output_labels, np.ravel(control.dcgain(sys)), strict=True))
    # dcgain solves A x = B: cond(A) ~ (w_hop / w_bounce)^2 ~ 1e2, so 1e-12 for the
    # dimensionless gains and 1e-12 k_t for the force gains [N/m].
    k_t = get_model("quarter_car").params(set_name)["k_t"]
    assert gain["z_s"] == pytest.approx(1.0, abs=1e-12)
    assert gain["z_u"] == pytest.approx(1.0, abs=1e-12)
    assert gain["travel"] == pytest.approx(0.0, abs=1e-12)
    assert gain["acc_s"] == pytest.approx(0.0, abs=1e-12)
    assert gain["tire_force"] == pytest.approx(0.0, abs=1e-12 * k_t)
    assert gain["susp_force"] == pytest.approx(0.0, abs=1e-12 * k_t)


@pytest.mark.parametrize(("model_name", "set_name"),
                         [("motorcycle", "sport"), ("motorcycle", "paper"), ("half_car", "sport")])
def test_rigid_body_statics_on_two_supports(model_name, set_name):
    model = get_model(model_name)
    v = model.params(set_name)
    a, b = v["a"], v["b"]
    sys = state_space(model, set_name, inputs=["road_front", "road_rear"])
    dc = np.asarray(control.dcgain(sys)).reshape(sys.noutputs, 2)
    front = dict(zip(sys.output_labels, dc[:, 0], strict=True))
    rear = dict(zip(sys.output_labels, dc[:, 1], strict=True))
    both = dict(zip(sys.output_labels, dc.sum(axis=1), strict=True))
    # cond(A) <= (w_max / w_min)^2 ~ 1e2 (sport), 1e2 (paper): 1e-11 absolute on
    # dimensionless gains [m/m, rad/m * m]; forces are compared to 1e-11 x the stiffest
    # spring of the model [N/m].
    tol = 1e-11
    force_tol = tol * max(v[k] for k in v if k.startswith("k_"))
    assert front["z_s"] == pytest.approx(b / (a + b), abs=tol)
    assert rear["z_s"] == pytest.approx(a / (a + b), abs=tol)
    assert both["z_s"] == pytest.approx(1.0, abs=tol)
    assert front["theta"] == pytest.approx(1 / (a + b), abs=tol)
    assert rear["theta"] == pytest.approx(-1 / (a + b), abs=tol)
    assert both["theta"] == pytest.approx(0.0, abs=tol)
    assert front["z_front"] == pytest.approx(1.0, abs=tol)
    assert front["z_rear"] == pytest.approx(0.0, abs=tol)
    for name in sys.output_labels:
        if name.startswith(("travel", "acc")):
            assert front[name] == pytest.approx(0.0, abs=tol), name
            assert rear[name] == pytest.approx(0.0, abs=tol), name
        if name.startswith(("tire_force", "susp_force")):
            assert front[name] == pytest.approx(0.0, abs=force_tol), name
            assert rear[name] == pytest.approx(0.0, abs=force_tol), name
    if model_name == "motorcycle":
        assert front["z_uf"] == pytest.approx(1.0, abs=tol)
        assert front["z_ur"] == pytest.approx(0.0, abs=tol)


# ---------------------------------------------------- named signals along a simulated response


def _road_inputs(t, rng, n_roads):
    """Random-ish smooth roads: five sines each, 0.5-20 Hz, amplitudes a few mm [m]."""
    freqs = rng.uniform(0.5, 20, (n_roads, 5))
    amps = rng.uniform(1e-3, 5e-3, (n_roads, 5))
    phases = rng.uniform(0, 2 * np.pi, (n_roads, 5))
    arg = 2 * np.pi * freqs[..., None] * t + phases[..., None]
    u = (amps[..., None] * np.sin(arg)).sum(axis=1)
    du = (amps[..., None] * 2 * np.pi * freqs[..., None] * np.cos(arg)).sum(axis=1)
    return u, du


def test_named_signals_are_their_definitions_along_a_simulated_response(bike):
    v = bike.params("sport")
    sys = state_space(bike, "sport")
    assert sys.output_labels == BIKE_OUTPUTS
    rng = np.random.default_rng(20240603)
    t = np.linspace(0, 2, 2001)
    roads, _ = _road_inputs(t, rng, 2)
    forces = 200 * np.sin(2 * np.pi * np.outer(rng.uniform(0.5, 5, 2), t))  # [N]
    resp = control.forced_response(sys, t, np.vstack([roads, forces]), return_states=True)
    y = dict(zip(sys.output_labels, resp.outputs, strict=True))
    x = dict(zip(sys.state_labels, resp.states, strict=True))
    zs, th, zf, zr = x["z_s"], x["theta"], x["z_uf"], x["z_ur"]
    travel_f_dot = x["z_s_dot"] + v["a"] * x["theta_dot"] - x["z_uf_dot"]
    travel_r_dot = x["z_s_dot"] - v["b"] * x["theta_dot"] - x["z_ur_dot"]
    expected = {
        "z_s": zs, "theta": th, "z_uf": zf, "z_ur": zr,
        "z_front": zs + v["a"] * th, "z_rear": zs - v["b"] * th,
        "travel_front": zs + v["a"] * th - zf, "travel_rear": zs - v["b"] * th - zr,
        "tire_force_front": -v["k_tf"] * (zf - roads[0]),  # sport: c_tf = 0
        "tire_force_rear": -v["k_tr"] * (zr - roads[1]),
        "susp_force_front": -(v["k_sf"] * (zs + v["a"] * th - zf) + v["c_sf"] * travel_f_dot),
        "susp_force_rear": -(v["k_sr"] * (zs - v["b"] * th - zr) + v["c_sr"] * travel_r_dot),
    }
    for name, value in expected.items():
        # algebraic identities between outputs and states at the same instant: only the
        # round-off of a dot product of a few terms, 1e-12 of the signal's own scale
        scale = np.abs(value).max()
        assert scale > 0, name
        np.testing.assert_allclose(y[name], value, rtol=0, atol=1e-12 * scale, err_msg=name)


@pytest.mark.parametrize(("output", "coordinate"), [("acc_s", "z_s"), ("acc_theta", "theta")])
def test_accelerations_are_second_derivatives_along_a_simulated_response(bike, output,
                                                                          coordinate):
    # Roads only (no force inputs, c_t = 0): the output has no feedthrough, so
    # y = C x and the coordinate q is four times differentiable with
    # q'''' = y'' = C A (A x + B u) + C B u'.  The central difference
    # (q(t+h) - 2 q(t) + q(t-h)) / h^2 differs from q'' by h^2/12 q''''(xi), xi within one
    # step; forced_response interpolates u linearly, and u' below is the analytic slope,
    # which bounds the chord slopes.  Tolerance: 1.5 x h^2/12 max|q''''| (1.5 covers the
    # maximum between grid points) plus the round-off 8 eps max|q| / h^2 of the difference.
    sys = state_space(bike, "sport", inputs=["road_front", "road_rear"])
    rng = np.random.default_rng(7)
    h = 5e-4
    t = np.arange(0, 1.5 + h / 2, h)
    u, du = _road_inputs(t, rng, 2)
    resp = control.forced_response(sys, t, u, return_states=True)
    row = sys.output_labels.index(output)
    Cy, A, B = sys.C[[row]], sys.A, sys.B
    assert np.all(sys.D[row] == 0)
    q = resp.states[sys.state_labels.index(coordinate)]
    y = resp.outputs[row]
    fourth = (Cy @ A @ (A @ resp.states + B @ u) + Cy @ B @ du).ravel()
    fd = (q[2:] - 2 * q[1:-1] + q[:-2]) / h**2
    tol = 1.5 * h**2 / 12 * np.abs(fourth).max() + 8 * np.finfo(float).eps * np.abs(q).max() / h**2
    err = np.abs(fd - y[1:-1]).max()
    assert err <= tol
    # and the tolerance is a real test: far below the signal itself
    assert tol < 1e-2 * np.abs(y).max()


# ------------------------------------------------------------------- input and output subsets


def test_input_output_subsets_by_name_are_sub_blocks(bike):
    full = state_space(bike, "sport")
    inputs, outputs = ["force_rear", "road_front"], ["travel_rear", "z_s", "tire_force_front"]
    sub = state_space(bike, "sport", inputs=inputs, outputs=outputs)
    assert sub.input_labels == inputs
    assert sub.output_labels == outputs
    rows = [full.output_labels.index(n) for n in outputs]
    cols = [full.input_labels.index(n) for n in inputs]
    # exact: the same realisation, rows and columns picked
    np.testing.assert_array_equal(sub.A, full.A)
    np.testing.assert_array_equal(sub.B, full.B[:, cols])
    np.testing.assert_array_equal(sub.C, full.C[rows])
    np.testing.assert_array_equal(sub.D, full.D[np.ix_(rows, cols)])
    single = state_space(bike, "sport", inputs="road_rear", outputs="theta")
    assert (single.input_labels, single.output_labels) == (["road_rear"], ["theta"])


def test_state_and_input_names(bike, damped_tyres):
    sys = state_space(bike, "sport")
    assert sys.input_labels == ["road_front", "road_rear", "force_front", "force_rear"]
    assert sys.state_labels == ["z_s", "theta", "z_uf", "z_ur",
                                "z_s_dot", "theta_dot", "z_uf_dot", "z_ur_dot"]
    shifted = state_space(bike, damped_tyres)
    assert shifted.state_labels[4:] == ["p_z_s", "p_theta", "p_z_uf", "p_z_ur"]
    vel = state_space(bike, "sport", road="velocity")
    assert vel.input_labels == ["road_front_vel", "road_rear_vel", "force_front", "force_rear"]
    assert vel.state_labels[-2:] == ["road_front", "road_rear"]


def test_unknown_output_name_lists_the_valid_ones(bike):
    msg = ("unknown motorcycle output(s) 'z_body'; valid: " + ", ".join(BIKE_OUTPUTS))
    with pytest.raises(InputError, match=f"^{re.escape(msg)}$"):
        state_space(bike, "sport", outputs=["z_s", "z_body"])


def test_unknown_input_name_lists_the_valid_ones(bike):
    msg = ("unknown input(s) 'road' for road='displacement'; valid: "
           "road_front, road_rear, force_front, force_rear")
    with pytest.raises(InputError, match=f"^{re.escape(msg)}$"):
        state_space(bike, "sport", inputs=["road"])
    msg = ("unknown input(s) 'road_front' for road='velocity'; valid: "
           "road_front_vel, road_rear_vel, force_front, force_rear")
    with pytest.raises(InputError, match=f"^{re.escape(msg)}$"):
        state_space(bike, "sport", inputs=["road_front"], road="velocity")


def test_unknown_road_form_lists_the_valid_ones(bike):
    msg = "unknown road input form 'height'; valid: 'displacement', 'velocity'"
    with pytest.raises(InputError, match=f"^{re.escape(msg)}$"):
        state_space(bike, "sport", road="height")


def test_realisation_refuses_a_batch(bike):
    numeric = bike.numeric("sport", k_sf=np.array([2e4, 3e4]))
    with pytest.raises(InputError, match="one parameter set"):
        realisation(bike, numeric)


# ----------------------------------------------------------------------------- tyre damping


def test_tyre_damping_displacement_form_equals_second_order_response(bike, ref_bike,
                                                                     damped_tyres):
    sys = state_space(bike, damped_tyres)
    # proper: every output realisable without a differentiator; D finite
    assert sys.output_labels == BIKE_OUTPUTS[:-2]
    assert np.all(np.isfinite(sys.D))
    mats = reference_numeric(ref_bike, damped_tyres)
    hand = hand_bike_outputs(hand_coordinate_response(mats, W), W, damped_tyres)
    got = freqresp(sys, W)
    for i, name in enumerate(sys.output_labels):
        expected = np.moveaxis(hand[name], 0, -1)  # (n_in, n_w)
        # rtol 1e-9 of each output's largest response: both sides solve well-conditioned
        # complex 4x4 (hand) or 8x8 (resolvent) systems; cond <= 1e4 over this band.
        scale = np.abs(expected).max()
        np.testing.assert_allclose(got[i], expected, rtol=0, atol=1e-9 * scale, err_msg=name)


def test_tyre_force_with_tyre_damping_needs_velocity_form(bike, damped_tyres):
    msg = ("output(s) tire_force_front depend directly on road velocity (tyre damping) and "
           "have no proper realisation with road displacement inputs; use road='velocity'")
    with pytest.raises(InputError, match=f"^{re.escape(msg)}$"):
        state_space(bike, damped_tyres, outputs=["z_s", "tire_force_front"])


def test_velocity_form_is_displacement_form_over_jw(bike, ref_bike, damped_tyres):
    disp = state_space(bike, damped_tyres)
    vel = state_space(bike, damped_tyres, road="velocity")
    assert vel.output_labels == BIKE_OUTPUTS
    hd, hv = freqresp(disp, W), freqresp(vel, W)
    jw = 1j * W
    for i, name in enumerate(disp.output_labels):
        k = vel.output_labels.index(name)
        # road velocity columns: H_v = H_d / (j w); force columns unchanged.
        # rtol 1e-9 of each output's scale (see the displacement-form test)
        expected = np.vstack([hd[i, :2] / jw, hd[i, 2:]])
        scale = np.abs(expected).max()
        np.testing.assert_allclose(hv[k], expected, rtol=0, atol=1e-9 * scale, err_msg=name)
    # the tyre forces, only available here, against their definition by hand
    mats = reference_numeric(ref_bike, damped_tyres)
    hand = hand_bike_outputs(hand_coordinate_response(mats, W), W, damped_tyres)
    for name in ("tire_force_front", "tire_force_rear"):
        expected = np.moveaxis(hand[name], 0, -1)
        expected = np.vstack([expected[:2] / jw, expected[2:]])
        scale = np.abs(expected).max()
        np.testing.assert_allclose(hv[vel.output_labels.index(name)], expected, rtol=0,
                                   atol=1e-9 * scale, err_msg=name)


# --------------------------------------------------------------------- single road, Pade delay


@pytest.mark.parametrize("order", [2, 4, 6])
def test_single_road_pade_equals_exact_delayed_sum_at_low_frequency(bike, order):
    V = 20.0  # [m/s]
    v = bike.params("sport")
    tau = (v["a"] + v["b"]) / V
    x = np.linspace(0.05, 1.0, 40)  # w tau
    w = x / tau
    outputs = ["z_s", "theta", "acc_s", "travel_front", "travel_rear", "tire_force_rear"]
    sys = single_road_state_space(bike, "sport", speed=V, pade_order=order, outputs=outputs,
                                  forces=False)
    assert sys.input_labels == ["road"]
    assert sys.output_labels == outputs
    assert sys.state_labels[8:] == [f"pade_{i}" for i in range(order)]
    parts = freqresp(state_space(bike, "sport", inputs=["road_front", "road_rear"],
                                 outputs=outputs), w)
    hf, hr = parts[:, 0], parts[:, 1]
    exact = hf + hr * np.exp(-1j * w * tau)
    got = freqresp(sys, w)[:, 0]
    # The [N/N] Pade approximant R of e^{-s tau} is all-pass, and for x = w tau <= 1.5
    # |R(jx) - e^{-jx}| <= (N!)^2 / ((2N)! (2N+1)!) x^(2N+1) (leading term of an alternating,
    # decreasing series), so |H - H_exact| <= |H_r| times that bound; 1e-10 (|H_f| + |H_r|)
    # is the floor of round-off in the two resolvents and the Pade coefficients.
    lead = math.factorial(order) ** 2 / (math.factorial(2 * order)
                                         * math.factorial(2 * order + 1))
    tol = np.abs(hr) * lead * x ** (2 * order + 1) + 1e-10 * (np.abs(hf) + np.abs(hr))
    assert np.all(np.abs(got - exact) <= tol)
    # and the delay matters at these frequencies: without it the sum is far off
    far = x > 0.5
    assert np.all(np.abs(hf + hr - exact)[:, far] > 1e2 * tol[:, far])


def test_single_road_keeps_the_force_inputs(bike):
    sys = single_road_state_space(bike, "sport", speed=15.0, pade_order=3)
    assert sys.input_labels == ["road", "force_front", "force_rear"]
    vel = single_road_state_space(bike, "sport", speed=15.0, road="velocity")
    assert vel.input_labels[0] == "road_vel"


def test_single_road_bad_inputs_are_named(bike):
    with pytest.raises(InputError, match=re.escape("speed V must be > 0 [m/s], got 0.0")):
        single_road_state_space(bike, "sport", speed=0.0)
    with pytest.raises(InputError, match="pade_order must be a whole number from 1 to 40, "
                                         "got 2.5"):
        single_road_state_space(bike, "sport", speed=10.0, pade_order=2.5)
    with pytest.raises(InputError, match="model 'quarter_car' has one road input"):
        single_road_state_space("quarter_car", "sport", speed=10.0)


# -------------------------------------------------------------------------- transfer functions


def _coefficients(tf):
    return (np.atleast_1d(np.squeeze(tf.num[0][0])), np.atleast_1d(np.squeeze(tf.den[0][0])))


def test_quarter_car_transfer_function_is_the_closed_form():
    # z_s/r = (c_s s + k_s) k_t / det(M s^2 + C s + K) for c_t = 0, with
    # det = m_s m_u s^4 + (m_s + m_u) c_s s^3 + (k_s (m_s + m_u) + k_t m_s) s^2
    #       + c_s k_t s + k_s k_t   (expanding the reference's 2x2 determinant by hand).
    v = get_model("quarter_car").params("sport")
    ms, mu, ks, cs, kt = v["m_s"], v["m_u"], v["k_s"], v["c_s"], v["k_t"]
    den = np.array([ms * mu, (ms + mu) * cs, ks * (ms + mu) + kt * ms, cs * kt, ks * kt])
    num = np.array([cs * kt, ks * kt])
    tf = transfer_function("quarter_car", "sport", output="z_s", input="road")
    got_num, got_den = _coefficients(tf)
    # no junk: exactly the degrees of the closed form, every coefficient significant
    assert (len(got_num), len(got_den)) == (2, 5)
    # rtol 1e-9: ss2tf on a 4-state system with coefficients spanning 6 decades
    np.testing.assert_allclose(got_num, num / den[0], rtol=1e-9)
    np.testing.assert_allclose(got_den, den / den[0], rtol=1e-9)
    assert (tf.input_labels, tf.output_labels) == (["road"], ["z_s"])


@pytest.mark.parametrize(("model_name", "set_name", "output", "input", "n_num", "n_zero"), [
    # acc_s/r = s^2 z_s/r: numerator degree 7 of 8 with an exact double zero at s = 0
    ("motorcycle", "sport", "acc_s", "road_front", 8, 2),
    # body from the rear road: through tyre, damper-spring: relative degree 3
    ("motorcycle", "sport", "z_s", "road_rear", 6, 0),
    ("motorcycle", "paper", "theta", "road_front", 6, 0),
    ("motorcycle", "sport", "travel_front", "force_front", 7, 0),
    ("quarter_car", "sport", "acc_s", "road", 4, 2),
    ("half_car", "sport", "z_s", "road_front", 4, 0),
])
def test_transfer_function_has_no_junk_and_equals_state_space(model_name, set_name, output,
                                                               input, n_num, n_zero):
    n_states = 2 * len(get_model(model_name).coordinates)
    tf = transfer_function(model_name, set_name, output=output, input=input)
    num, den = _coefficients(tf)
    # generic parameters: no pole-zero cancellation, so the full order survives
    assert len(den) == n_states + 1
    assert den[0] == 1.0
    assert len(num) == n_num
    # the structural zeros at s = 0 are exactly zero, every other coefficient significant
    assert np.all(num[len(num) - n_zero:] == 0.0)
    assert np.all(num[:len(num) - n_zero] != 0.0)
    ss = state_space(model_name, set_name, inputs=[input], outputs=[output])
    w = np.logspace(-1, 3, 200)
    expected = freqresp(ss, w)[0, 0]
    # rtol 1e-8: evaluating polynomials whose coefficients span up to 12 decades loses
    # ~cond digits; control.ss2tf itself reproduces the state space to ~2e-10 here.
    np.testing.assert_allclose(tf(1j * w), expected, rtol=1e-8)


def test_symbolic_quarter_car_body_transmissibility_is_the_closed_form():
    s = sp.Symbol("s")
    ref = quarter_car()
    dyn = ref["M"] * s**2 + ref["C"] * s + ref["K"]
    rhs = ref["E_road"] + s * ref["E_road_vel"]
    Q = dyn.LUsolve(rhs)
    ks, cs, kt, ct = sp.symbols("k_s c_s k_t c_t")
    closed = (cs * s + ks) * (ct * s + kt) / dyn.det()
    # All comparisons are of rational functions in s and the parameters: sp.cancel brings a
    # difference to the canonical p/q form, which is 0 exactly when the two are equal.
    # The closed form is what the reference gives (hand derivation checked by sympy):
    assert sp.cancel(Q[0] - closed) == 0
    H = symbolic_transfer_function("quarter_car", output="z_s", input="road", s=s)
    assert sp.cancel(H - closed) == 0
    assert sp.limit(H, s, 0) == 1
    # and the other signals by their definitions
    travel = symbolic_transfer_function("quarter_car", output="travel", input="road", s=s)
    assert sp.cancel(travel - (Q[0] - Q[1])) == 0
    tyre = symbolic_transfer_function("quarter_car", output="tire_force", input="road", s=s)
    assert sp.cancel(tyre + (kt + ct * s) * (Q[1] - 1)) == 0
    acc = symbolic_transfer_function("quarter_car", output="acc_s", input="force", s=s)
    Qf = dyn.LUsolve(ref["E_force"])
    assert sp.cancel(acc - s**2 * Qf[0]) == 0


def test_symbolic_transfer_function_equals_numeric_state_space():
    model = get_model("quarter_car")
    v = model.params("mathworks")
    s = sp.Symbol("s")
    H = symbolic_transfer_function(model, output="susp_force", input="road", s=s)
    f = sp.lambdify(s, H.xreplace({sp.Symbol(k): x for k, x in v.items()}), "numpy")
    w = np.logspace(-1, 3, 50)
    expected = freqresp(state_space(model, v, inputs=["road"], outputs=["susp_force"]), w)[0, 0]
    # rtol 1e-10: rational function evaluated directly vs a resolvent of a 4x4 A
    np.testing.assert_allclose(f(1j * w), expected, rtol=1e-10)


def test_symbolic_transfer_function_unknown_names():
    with pytest.raises(InputError, match="unknown quarter_car input"):
        symbolic_transfer_function("quarter_car", output="z_s", input="road_front")
    with pytest.raises(InputError, match="unknown quarter_car output"):
        symbolic_transfer_function("quarter_car", output="z_body", input="road")


def test_automatic_pade_order_follows_the_fastest_pole():
    """pade_order_for: N = max(minimum, ceil(omega_max tau) + 1), capped at 40; and the
    rule's premise, |Pade_N(j x) - exp(-j x)| < 1.1e-3 for x <= N, checked directly."""
    from motovert.lti import MAX_PADE_ORDER, pade_order_for

    assert pade_order_for(0.04, 100.0) == 6            # omega tau = 4 -> 5, minimum 6
    assert pade_order_for(0.3, 100.0) == 31            # omega tau = 30 -> 31
    assert pade_order_for(0.3, 100.0, minimum=35) == 35
    with pytest.raises(InputError, match="too long for a Pade state space.*order 51 > 40"):
        pade_order_for(0.5, 100.0)
    for order in (6, 10, 20, 40):
        num, den = control.pade(1.0, order)
        x = np.linspace(0.0, order, 400)
        err = np.abs(np.polyval(num, 1j * x) / np.polyval(den, 1j * x) - np.exp(-1j * x))
        assert err.max() < 1.1e-3, order
    with pytest.raises(InputError, match="from 1 to 40, got 100"):
        single_road_state_space("motorcycle", "sport", speed=10.0, pade_order=100)
    assert MAX_PADE_ORDER == 40


def test_automatic_pade_single_road_is_accurate_at_low_speed(bike):
    """At 4 m/s (tau = 0.35 s) the automatic order follows the exact delayed sum.

    With omega tau <= N up to the fastest pole the delay error is below 1.1e-3 (previous
    test), so the single-road response differs from the exact sum by at most 1.1e-3 of
    the rear term, checked with 2e-3 of it from 0.1 Hz up to the fastest pole.
    """
    V = 4.0
    sys = single_road_state_space(bike, "sport", speed=V, outputs=["acc_s", "travel_front"],
                                  forces=False)
    per_wheel = state_space(bike, "sport", inputs=["road_front", "road_rear"],
                            outputs=["acc_s", "travel_front"])
    w_max = np.abs(per_wheel_poles := state_space(bike, "sport").poles()).max()
    assert per_wheel_poles.size == 8
    w = np.logspace(np.log10(2 * np.pi * 0.1), np.log10(w_max), 200)
    tau = 1.4 / V
    hw = per_wheel.frequency_response(w).complex  # (out, in, f)
    exact = hw[:, 0, :] + hw[:, 1, :] * np.exp(-1j * w * tau)
    got = sys.frequency_response(w).complex[:, 0, :]
    assert np.all(np.abs(got - exact) <= 2e-3 * np.abs(hw[:, 1, :]) + 1e-12)


@pytest.mark.parametrize("order", [1, 2, 6, 13, 20, 30, 40])
@pytest.mark.parametrize("tau", [1.0, 0.075, 0.35])
def test_pade_delay_realises_the_pade_approximant(order, tau):
    """pade_delay(tau, N) realises the [N/N] Pade approximant of exp(-s tau).

    Reference: python-control's ``pade`` coefficients, whose ratio is evaluated here as
    polynomials (Horner), whose own round-off grows with the order (its coefficients span
    ~1e48 at order 40): measured 1.7e-13 at order 20 and 4e-10 at order 40, so 1e-12 up
    to order 20 and 1e-9 beyond.  Also: an all-pass (|H| = 1 on the j-axis, 1e-9), and
    ``|H - exp(-j w tau)| < 1.1e-3`` while ``w tau <= N`` (the rule of pade_order_for;
    checked from order 6, where that rule starts).
    """
    from motovert.lti import pade_delay

    A, B, C, D = pade_delay(tau, order)
    assert A.shape == (order, order) and B.shape == (order, 1) and C.shape == (1, order)
    num, den = control.pade(tau, order)
    w = np.logspace(-2, np.log10(order / tau), 80)
    got = np.array([(C @ np.linalg.solve(1j * x * np.eye(order) - A, B) + D)[0, 0] for x in w])
    reference = np.polyval(num, 1j * w) / np.polyval(den, 1j * w)
    np.testing.assert_allclose(got, reference, rtol=0, atol=1e-12 if order <= 20 else 1e-9)
    np.testing.assert_allclose(np.abs(got), 1.0, rtol=0, atol=1e-9)
    if order >= 6:
        assert np.abs(got - np.exp(-1j * w * tau)).max() < 1.1e-3
