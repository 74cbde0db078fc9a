"""Active suspension: plant outputs, skyhook/groundhook, LQR/LQG, H-infinity, hook, comparison.

Independent references used here:

* LQR: the continuous algebraic Riccati equation with cross term,
  ``A'P + PA - (PB + N) R^-1 (B'P + N') + Q = 0`` and ``K = R^-1 (B'P + N')``; the
  closed-loop cost from a Lyapunov equation of ``A - B K`` (scipy), not from P.
* H-infinity: the closed loop rebuilt with :func:`control.interconnect` from the
  named generalised plant and controller (not motovert's LFT), its gain from a dense
  frequency sweep of the largest singular value and from SLICOT AB13DD
  (:func:`control.system_norm`).
* Hook: the closed loop written out by hand from the plant and controller matrices.
"""

import doctest
import json

import control
import numpy as np
import pytest
import scipy.linalg as sla
from hypothesis import given, settings
from hypothesis import strategies as st

from motovert.active import (
    ComparisonResult,
    HinfWeights,
    LQRWeights,
    active_plant,
    check_stable,
    close_loop,
    closed_loop_poles,
    compare,
    generalized_plant,
    groundhook,
    hinf_design,
    hinf_norm,
    lqg_design,
    lqr_design,
    relative_model,
    semi_active_skyhook,
    skyhook,
)
from motovert.errors import InputError, UnstableSystemError
from motovert.lti import state_space
from motovert.models import get_model

FREQS = np.array([0.3, 1.0, 2.2, 5.0, 13.0, 40.0])  # [Hz], around and between the modes


def response(sys, output, input, freq_hz=FREQS):
    """Complex gain of a named system at the frequencies (python-control evaluation)."""
    i, j = sys.output_labels.index(output), sys.input_labels.index(input)
    return np.array([sys(2j * np.pi * f)[i, j] for f in freq_hz])


@pytest.fixture(scope="module")
def bike():
    return get_model("motorcycle")


@pytest.fixture(scope="module")
def damped_tyres(bike):
    return bike.params("sport").replace(c_tf=150.0, c_tr=200.0)


# --------------------------------------------------------------------------- plant


@pytest.mark.parametrize("tyre_damping", [False, True])
def test_velocity_outputs_are_derivatives(bike, damped_tyres, tyre_damping):
    # vel_<x> = d/dt z_<x>: its gain is j omega times the position's, from every input,
    # also with tyre damping (where p != q' and a road D term appears).
    params = damped_tyres if tyre_damping else "sport"
    plant = active_plant(bike, params)
    s = 2j * np.pi * FREQS
    for pos, vel in [("z_front", "vel_front"), ("z_uf", "vel_uf"),
                     ("z_ur", "vel_ur"), ("theta", "vel_theta"),
                     ("travel_front", "travel_front_rate")]:
        for inp in plant.input_labels:
            np.testing.assert_allclose(response(plant, vel, inp), s * response(plant, pos, inp),
                                       rtol=1e-9, atol=1e-12)


def test_relative_outputs_subtract_the_static_road_following(bike):
    plant = active_plant(bike)
    # The front wheel follows road_front statically; the body follows the chord.
    np.testing.assert_allclose(response(plant, "rel_uf", "road_front"),
                               response(plant, "z_uf", "road_front") - 1.0, atol=1e-12)
    a, b = 0.68, 0.72
    np.testing.assert_allclose(response(plant, "rel_theta", "road_rear"),
                               response(plant, "theta", "road_rear") + 1 / (a + b), atol=1e-12)


@pytest.mark.parametrize("name", ["motorcycle", "quarter_car", "half_car"])
def test_relative_model_matches_the_physical_model(name):
    # Road velocity w = j omega r: H_rel(j omega) j omega = H_phys(j omega) per metre.
    model = get_model(name)
    rel = relative_model(model)
    phys = state_space(model)  # the half car's accelerations feed through road velocity
    outs = [o for o in ("acc_s", "travel", "travel_front", "tire_force_rear")
            if o in rel.output_names and o in phys.output_labels]
    rsys = rel.system(outs)
    s = 2j * np.pi * FREQS
    for o in outs:
        for road in model.road_inputs:
            np.testing.assert_allclose(response(rsys, o, f"{road}_vel") * s,
                                       response(phys, o, road), rtol=1e-9, atol=1e-9)
        for f in model.force_inputs:
            np.testing.assert_allclose(response(rsys, o, f), response(phys, o, f), rtol=1e-9,
                                       atol=1e-12)


# --------------------------------------------------------------------------- skyhook


def test_skyhook_with_gain_zero_is_passive(bike):
    loop = close_loop(bike, skyhook(bike, gain=0.0))
    passive = state_space(bike)
    for o in passive.output_labels:
        for r in bike.road_inputs:
            np.testing.assert_allclose(response(loop, o, r), response(passive, o, r),
                                       rtol=1e-12, atol=1e-12)
    assert np.allclose(response(loop, "force_front", "road_front"), 0.0)


def _least_damping(sys, band_hz):
    """Smallest damping ratio -Re/|p| of the poles with |p| / 2 pi in the band [Hz]."""
    p = closed_loop_poles(sys)
    f = np.abs(p) / (2 * np.pi)
    p = p[(f > band_hz[0]) & (f < band_hz[1])]
    return float(np.min(-p.real / np.abs(p)))


def test_skyhook_damps_the_body_and_groundhook_the_wheels(bike):
    passive = close_loop(bike, skyhook(bike, gain=0.0))
    sky = close_loop(bike, skyhook(bike, gain=1000.0))
    gnd = close_loop(bike, groundhook(bike, gain=800.0))
    body, hops = (0.5, 6.0), (8.0, 25.0)  # bounce 2.2 and pitch 3.5 Hz; hops 14 and 16 Hz
    assert _least_damping(sky, body) > _least_damping(passive, body) + 0.2
    assert _least_damping(gnd, hops) > _least_damping(passive, hops) + 0.2


def test_skyhook_gains_and_validation(bike):
    K = skyhook(bike, gain={"front": 500.0})
    assert K.D.tolist() == [[-500.0, 0.0], [0.0, -1800.0]]  # rear: default = c_sr
    with pytest.raises(InputError, match=r"skyhook gain c \(force_front\) must be >= 0"):
        skyhook(bike, gain=-1.0)
    with pytest.raises(InputError, match="unknown skyhook corner 'middle'"):
        skyhook(bike, gain={"middle": 1.0})
    with pytest.raises(InputError, match="groundhook needs unsprung masses"):
        groundhook("half_car")


@settings(max_examples=200, deadline=None)
@given(st.floats(-3, 3), st.floats(-3, 3), st.floats(0, 5000), st.floats(0, 500),
       st.floats(0, 3000))
def test_semi_active_skyhook_only_dissipates(v_b, v_u, c_sky, c_min, extra):
    c_max = c_min + extra
    K = semi_active_skyhook("quarter_car", gain=c_sky, c_min=c_min, c_max=c_max)
    F = float(K.output(0.0, [], [v_b, v_u])[0])
    v_rel = v_b - v_u
    assert F * v_rel <= 1e-12                                  # passive device
    assert c_min * abs(v_rel) - 1e-9 <= abs(F) <= c_max * abs(v_rel) + 1e-9
    ideal = -c_sky * v_b
    if ideal * v_rel < 0 and c_min * abs(v_rel) <= abs(ideal) <= c_max * abs(v_rel):
        assert F == pytest.approx(ideal)                       # Karnopp: on when v_b v_rel > 0


# --------------------------------------------------------------------------- LQR


def test_lqr_gain_solves_the_riccati_equation(bike):
    d = lqr_design(bike)
    A, B, Q, R, N, P = d.A, d.B_u, d.Q, d.R, d.N, d.P
    residual = A.T @ P + P @ A - (P @ B + N) @ np.linalg.solve(R, B.T @ P + N.T) + Q
    assert np.abs(residual).max() < 1e-8 * np.abs(P @ A).max()
    np.testing.assert_allclose(d.K, np.linalg.solve(R, B.T @ P + N.T), rtol=1e-8)
    assert np.allclose(P, P.T) and np.all(np.linalg.eigvalsh(P) > 0)
    # The cross term exists: body acceleration depends on the force.
    assert np.abs(N).max() > 0


def _lyapunov_cost(A, Bw, Cz, Qz, W):
    X = sla.solve_continuous_lyapunov(A, -W * Bw @ Bw.T)
    return float(np.trace(Qz @ Cz @ X @ Cz.T))


@pytest.mark.parametrize("name", ["motorcycle", "quarter_car"])
def test_lqr_closed_loop_cost_beats_passive(name):
    d = lqr_design(name)
    W = 1.0e-3  # road-velocity intensity [m^2/s] (class C at 20 m/s)
    K = d.K
    J_lqr = _lyapunov_cost(d.A - d.B_u @ K, d.B_w, d.C_z - d.D_z @ K, d.Q_z, W)
    J_passive = _lyapunov_cost(d.A, d.B_w, d.C_z, d.Q_z, W)
    assert J_lqr == pytest.approx(d.cost(W), rel=1e-7)       # = W trace(Bw' P Bw)
    assert J_passive == pytest.approx(d.passive_cost(W), rel=1e-9)
    assert J_lqr < 0.9 * J_passive
    # Ignoring the cross term N gives a worse (higher) true cost.
    K0, _, _ = control.lqr(d.A, d.B_u, d.Q, d.R)
    J0 = _lyapunov_cost(d.A - d.B_u @ K0, d.B_w, d.C_z - d.D_z @ K0, d.Q_z, W)
    assert J0 > J_lqr * (1 + 1e-6)


def test_lqr_full_state_feedback_through_named_outputs(bike):
    # The physical closed loop has the poles of A - B K.
    d = lqr_design(bike)
    loop = close_loop(bike, d)
    expected = np.linalg.eigvals(d.A - d.B_u @ d.K)
    np.testing.assert_allclose(np.sort_complex(closed_loop_poles(loop)),
                               np.sort_complex(expected), rtol=1e-8)


def test_lqg_separation_principle(bike):
    d = lqg_design(bike)
    assert d.controller.input_labels == ["travel_front", "travel_rear", "acc_s", "vel_theta"]
    loop = close_loop(bike, d)
    Cy = np.vstack([relative_model(bike).rows([m])[0] if m != "vel_theta"
                    else np.eye(8)[[5]] for m in d.measurements])
    expected = np.concatenate([np.linalg.eigvals(d.A - d.B_u @ d.K),
                               np.linalg.eigvals(d.A - d.L @ Cy)])
    got = closed_loop_poles(loop)
    assert len(got) == 16
    for p in expected:
        assert np.min(np.abs(got - p)) < 1e-6 * abs(p)


def test_lqr_weights_validation():
    assert LQRWeights.bryson(acc_s=2.0).acc_s == 0.25
    with pytest.raises(InputError, match="LQR weight force must be > 0"):
        LQRWeights(force=0.0)
    with pytest.raises(InputError, match="LQR weight travel must be finite and >= 0"):
        LQRWeights(travel=-1.0)


# --------------------------------------------------------------------------- H-infinity


def test_hinf_norm_of_a_resonance():
    # |1/(s^2 + 2 zeta s + 1)| peaks at 1/(2 zeta sqrt(1 - zeta^2)).
    zeta = 0.05
    G = control.ss(control.tf([1.0], [1.0, 2 * zeta, 1.0]))
    assert hinf_norm(G) == pytest.approx(1 / (2 * zeta * np.sqrt(1 - zeta**2)), rel=1e-6)
    with pytest.raises(UnstableSystemError, match="unstable"):
        hinf_norm(control.ss(control.tf([1.0], [1.0, -1.0])))


@pytest.fixture(scope="module")
def hinf_bike(bike):
    return hinf_design(bike)


def test_hinf_closed_loop_norm_is_within_the_bound(hinf_bike):
    d = hinf_bike
    P = d.plant
    nw = P.ninputs - len(d.info["forces"])
    # Independent closed loop: interconnect the named P and K (not motovert's LFT).
    cl = control.interconnect([P, d.controller], inplist=P.input_labels[:nw],
                              outlist=d.info["performance"], check_unused=False)
    assert np.all(np.linalg.eigvals(cl.A).real < 0)
    f = np.geomspace(0.01, 1e4, 4000)
    sig = max(np.linalg.svd(cl(2j * np.pi * fk), compute_uv=False)[0] for fk in f)
    abs13dd = control.system_norm(cl, "inf")
    assert sig <= d.gamma * (1 + 1e-6)
    assert abs13dd <= d.gamma * (1 + 1e-6)
    assert d.norm == pytest.approx(abs13dd, rel=1e-5)
    assert d.bound_holds


def test_hinf_generalized_plant_meets_slicot_rank_conditions(bike):
    P, info = generalized_plant(bike)
    nm, nc = info["nmeas"], info["ncon"]
    D = P.D
    assert np.linalg.matrix_rank(D[:-nm, -nc:]) == nc      # D12 full column rank
    assert np.linalg.matrix_rank(D[-nm:, :-nc]) == nm      # D21 full row rank
    assert np.abs(D[-nm:, -nc:]).max() > 0                 # acc_s reads the force: D22


def test_hinf_weights_validation():
    with pytest.raises(InputError, match="H-infinity reference tire must be > 0"):
        HinfWeights(tire=0.0)


# --------------------------------------------------------------------------- hook


def test_close_loop_equals_the_loop_written_by_hand(bike):
    plant = active_plant(bike)
    meas = ["vel_front", "travel_rear", "acc_s"]
    rng = np.random.default_rng(6)
    Ak = np.array([[-30.0, 5.0], [-5.0, -20.0]])
    Bk = rng.normal(size=(2, 3)) * 50
    Ck = rng.normal(size=(2, 2)) * 2
    Dk = np.array([[-800.0, 0.0, -20.0], [0.0, 3000.0, -10.0]])  # acc_s: an algebraic loop
    K = control.ss(Ak, Bk, Ck, Dk, inputs=meas, outputs=["force_front", "force_rear"],
                   name="user")
    loop = close_loop(plant, K)
    # By hand: y = Cm x + Dr r + Du u, u = Ck xk + Dk y.
    A, B, C, D = plant.A, plant.B, plant.C, plant.D
    rows = [plant.output_labels.index(m) for m in meas]
    Br, Bu, Cm, Dr, Du = B[:, :2], B[:, 2:], C[rows], D[rows, :2], D[rows, 2:]
    E = np.linalg.inv(np.eye(2) - Dk @ Du)  # u = E (Ck xk + Dk (Cm x + Dr r))
    Acl = np.block([[A + Bu @ E @ Dk @ Cm, Bu @ E @ Ck],
                    [Bk @ (Cm + Du @ E @ Dk @ Cm), Ak + Bk @ Du @ E @ Ck]])
    Bcl = np.vstack([Br + Bu @ E @ Dk @ Dr, Bk @ (Dr + Du @ E @ Dk @ Dr)])
    Cu = np.hstack([E @ Dk @ Cm, E @ Ck])
    Ccl = np.vstack([np.hstack([C, np.zeros((C.shape[0], 2))]) + D[:, 2:] @ Cu, Cu])
    Dcl = np.vstack([D[:, :2] + D[:, 2:] @ E @ Dk @ Dr, E @ Dk @ Dr])
    hand = control.ss(Acl, Bcl, Ccl, Dcl)
    assert loop.input_labels == ["road_front", "road_rear"]
    assert loop.output_labels == plant.output_labels + ["force_front", "force_rear"]
    for f in FREQS:
        np.testing.assert_allclose(loop(2j * np.pi * f), hand(2j * np.pi * f), rtol=1e-9,
                                   atol=1e-9)
    np.testing.assert_allclose(np.sort_complex(loop.poles()), np.sort_complex(hand.poles()),
                               rtol=1e-9)


def test_close_loop_accepts_a_transfer_function_and_checks_names(bike):
    tf = control.tf([-2000.0, 0.0], [1.0, 40.0], inputs=["vel_front"],
                    outputs=["force_front"])
    loop = close_loop(bike, tf)
    assert loop.input_labels == ["road_front", "road_rear", "force_rear"]
    unnamed = control.ss([], [], [], [[1.0]])
    with pytest.raises(InputError, match=r"input\(s\) 'u\[0\]' are not plant outputs"):
        close_loop(bike, unnamed)
    wrong = control.ss([], [], [], [[1.0]], inputs=["vel_front"], outputs=["force_middle"])
    with pytest.raises(InputError, match=r"output\(s\) 'force_middle' are not plant inputs"):
        close_loop(bike, wrong)
    with pytest.raises(InputError, match="must be a python-control system"):
        close_loop(bike, np.eye(2))


def test_unstable_loop_is_refused(bike):
    # A negative skyhook damper larger than the passive damping destabilises the body.
    bad = control.ss([], [], [], [[6000.0, 0.0], [0.0, 6000.0]], inputs=["vel_front", "vel_rear"],
                     outputs=["force_front", "force_rear"], name="antisky")
    with pytest.raises(UnstableSystemError, match=r"closed loop .* is unstable: pole"):
        check_stable(close_loop(bike, bad))
    flagged = compare(bike, controller=bad)
    assert flagged.stable is False and flagged.active_ride is None and flagged.bump is None
    d = flagged.to_dict()
    assert d["stable"] is False and d["active"]["rms"] is None
    assert max(p[0] for p in d["closed_loop_poles"]) > 0
    assert "UNSTABLE" in flagged.table()
    json.dumps(d, allow_nan=False)
    with pytest.raises(UnstableSystemError):
        compare(bike, controller=bad, on_unstable="raise")


# --------------------------------------------------------------------------- comparison


@pytest.fixture(scope="module")
def lqr_comparison(bike):
    return compare(bike, "sport", "lqr", road_class="C", speed=20.0)


def test_comparison_lqr_improves_comfort(lqr_comparison):
    r = lqr_comparison
    assert isinstance(r, ComparisonResult) and r.stable is True
    p, a = r.rms("passive"), r.rms("active")
    assert a["acc_s"] < 0.85 * p["acc_s"]
    assert a["acc_theta"] < 0.9 * p["acc_theta"]
    assert a["tire_force_front"] < 1.05 * p["tire_force_front"]
    ch = r.change_percent()
    assert ch["weighted_acc_wk"] < -10
    assert all(50 < v < 1000 for v in r.force_rms.values())
    assert all(v > 0 for v in r.force_peak.values())


def test_comparison_to_dict_and_table(lqr_comparison):
    d = lqr_comparison.to_dict()
    json.dumps(d, allow_nan=False)
    assert d["controller"] == "lqr" and d["stable"] is True
    assert all(len(p) == 2 for p in d["closed_loop_poles"])
    assert set(d["passive"]["rms"]) == set(d["active"]["rms"])
    assert {"acc_s", "acc_theta", "travel_front", "tire_force_rear"} <= set(d["active"]["rms"])
    assert set(d["active"]["force_rms"]) == {"force_front", "force_rear"}
    assert set(d["active"]["force_peak"]) == {"force_front", "force_rear"}
    text = lqr_comparison.table()
    assert "acc_s" in text and "force_front" in text and "closed-loop modes" in text


def test_comparison_plot_draws_the_data(lqr_comparison):
    r = lqr_comparison
    fig = r.plot()
    ax = fig.axes[0]
    lines = ax.get_lines()
    np.testing.assert_allclose(lines[1].get_ydata(), np.abs(r.active_tr.get("acc_s", "road")))
    bars = [p.get_height() for p in fig.axes[1].patches]
    labels = [t.get_text() for t in fig.axes[1].get_xticklabels()]
    assert labels == r.ride_outputs() and "z_s" not in labels  # band-limited: not shown
    p, a = r.rms("passive"), r.rms("active")
    assert bars[labels.index("acc_s")] == pytest.approx(a["acc_s"] / p["acc_s"])


@pytest.mark.parametrize("controller", ["skyhook", "groundhook", "lqg"])
def test_comparison_builtin_controllers_are_stable(bike, controller):
    r = compare(bike, controller=controller, bump=None)
    assert r.stable is True
    assert set(r.rms("active")) == set(r.rms("passive"))


def test_comparison_hinf_improves_weighted_comfort(bike, hinf_bike):
    r = compare(bike, controller=hinf_bike, bump=None)
    assert r.stable is True
    assert r.change_percent()["weighted_acc_wk"] < -10


def test_comparison_semi_active_simulates_the_bump(bike):
    r = compare(bike, controller=semi_active_skyhook(bike))
    assert r.linear is False and r.stable is None and r.active_ride is None
    assert r.force_peak["force_front"] > 0
    d = r.to_dict()
    json.dumps(d, allow_nan=False)
    assert d["active"]["bump_peak"]["acc_s"] > 0


def test_comparison_quarter_car(bike):
    r = compare("quarter_car", controller="lqr", bump=(0.02, 0.5, 0.5))
    assert r.stable and r.rms("active")["acc_s"] < r.rms("passive")["acc_s"]
    assert set(r.force_rms) == {"force"}


@pytest.mark.parametrize("model, params", [("motorcycle", "sport"), ("motorcycle", "paper"),
                                           ("quarter_car", "sport"),
                                           ("quarter_car", "mathworks"), ("half_car", "sport")])
def test_default_designs_are_stable_on_every_built_in_set(model, params):
    from motovert.active import CONTROLLERS, is_stable, make_controller

    for name in CONTROLLERS:
        if "semi_active" in name or (model == "half_car" and "groundhook" in name):
            continue
        system, _ = make_controller(name, model, params)
        assert is_stable(close_loop(model, system, params)), (model, params, name)


def test_lqg_with_correlated_noise_matches_the_decorrelated_kalman_filter(bike, damped_tyres):
    # With tyre damping the tyre force reads road velocity directly: process and sensor
    # noise correlate (NN != 0), which control.lqe refuses.  Reference: the standard
    # decorrelation A_ = A - G N R^-1 C, Q_ = Q - N R^-1 N', L = L_ + G N R^-1.
    meas = ["travel_front", "travel_rear", "acc_s", "tire_force_front"]
    d = lqg_design(bike, damped_tyres, measurements=meas, sensor_noise={"tire_force": 20.0})
    rel = relative_model(bike, damped_tyres)
    C, Dw, _ = rel.rows(meas)
    W = d.notes["road_intensity_m2_s"]
    V = np.diag(d.notes["sensor_noise_intensity"])
    G, Qn = rel.B_w, W * np.eye(2)
    Rn, Nn = V + Dw @ Qn @ Dw.T, Qn @ Dw.T
    assert np.abs(Nn).max() > 0
    Rinv = np.linalg.inv(Rn)
    L_, _, _ = control.lqe(rel.A - G @ Nn @ Rinv @ C, G, C, Qn - Nn @ Rinv @ Nn.T, Rn)
    # rtol 1e-5: two Riccati solvers on a problem whose noise intensities span 1e-10 to
    # 1e-3 agree to about 1e-6 (its conditioning), not to machine precision.
    np.testing.assert_allclose(d.L, L_ + G @ Nn @ Rinv, rtol=1e-5, atol=1e-9 * np.abs(d.L).max())
    assert np.all(np.linalg.eigvals(rel.A - d.L @ C).real < 0)  # a stable estimator


@pytest.mark.parametrize("module", ["plant", "hook", "skyhook", "lqr", "hinf", "compare"])
def test_docstring_examples(module):
    import importlib

    mod = importlib.import_module(f"motovert.active.{module}")
    result = doctest.testmod(mod, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0
