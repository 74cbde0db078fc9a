"""Held-out physics, the in-plane motorcycle and the rider models with changed geometry and
sets: motovert's numbers on vehicles of our own against references written by hand (see
:mod:`references.heldout`)."""


import numpy as np
import pytest
from references.heldout import (
    DGRID,
    INPLANE,
    RIDER,
    G,
    bike_matrices,
    check_modes,
    complex_step_stiffness_damping,
    inplane_equations,
    inplane_reference,
    inplane_response,
    integrate_piecewise,
    iso8608_psd,
    params_file,
    rms_from_psd,
    wk_weighting,
)

from motovert.frequency import frequency_response
from motovert.modal import modal_analysis
from motovert.models import get_model
from motovert.profiles import CosineBump
from motovert.ride import ride_response
from motovert.simulate import simulate


def test_inplane_statics_and_small_oscillations(inplane_file):
    model = get_model("motorcycle_inplane")
    M, C, K, preloads, T, _ = inplane_reference()
    num = model.numeric(str(inplane_file))
    # The preloads: the same four linear equations of the statics solved both ways, 1e-9.
    for edge, force in preloads.items():
        assert float(num.static_forces[edge]) == pytest.approx(force, rel=1e-9), edge
    # The vertical tyre loads sum to the total weight (a check of our own statics too).
    total = G * sum(INPLANE[k] for k in ("m_s", "m_uf", "m_sa", "m_ur"))
    assert preloads["K1"] + preloads["K2"] == pytest.approx(total, rel=1e-12)
    # Our matrices in motovert's coordinates: x = T^-1 q, so M_q = T^-T M T^-1 etc. (the
    # map's second-order terms meet a zero gradient at the equilibrium).  1e-8 relative to
    # each matrix's largest entry: sympy's exact derivatives against motovert's, both in
    # double precision.
    Ti = np.linalg.inv(T)
    for ours, theirs in ((M, num.M), (C, num.C), (K, num.K)):
        ours_q = Ti.T @ ours @ Ti
        assert np.allclose(theirs, ours_q, rtol=0, atol=1e-8 * np.abs(ours_q).max())
    # Coordinate-free: the undamped frequencies and the damped eigenvalues.
    check_modes(modal_analysis(model, str(inplane_file)), M, C, K)


def test_inplane_single_road_response_and_ride(inplane_file):
    V = 24.0
    f = np.logspace(-1, 2, 300)
    ours = inplane_response(INPLANE, f, V)
    fr = frequency_response("motorcycle_inplane", str(inplane_file), freq_hz=f,
                            inputs=["road"], speed=V,
                            outputs=["acc_s", "theta", "travel_front", "travel_rear"])
    for name in ("acc_s", "theta", "travel_front", "travel_rear"):
        # complex, exact delay; the matrices agree to 1e-8 (see above): 1e-7 here
        assert np.allclose(fr.get(name, "road"), ours[name], rtol=1e-7,
                           atol=1e-9 * np.abs(ours[name]).max()), name
    H = inplane_response(INPLANE, DGRID, V)
    road = iso8608_psd(DGRID, V, 256e-6)
    ride = ride_response("motorcycle_inplane", str(inplane_file), road_class="C", speed=V,
                         outputs=["acc_s", "travel_front", "travel_rear"])
    # 0.5 %: quadrature and tails, as for the vertical bike
    for name in ("acc_s", "travel_front", "travel_rear"):
        assert ride.rms[name] == pytest.approx(
            rms_from_psd(DGRID, np.abs(H[name])**2 * road), rel=5e-3), name
    assert ride.weighted_acc_wk == pytest.approx(
        rms_from_psd(DGRID, (wk_weighting(DGRID) * np.abs(H["acc_s"]))**2 * road), rel=5e-3)


def test_rider_bike_modes_and_statics(tmp_path_factory):
    """motorcycle_rider with a changed set: the seat point l_r behind the bike's CG on a
    pitching frame.  V adds k_r (z_r - z_s + l_r th)^2/2, D alike; q ends with z_r."""
    v = RIDER
    path = params_file(tmp_path_factory, "motorcycle_rider", "heavy_rider", v)
    M4, C4, K4, _, _ = bike_matrices(v)
    d = np.array([-1, v["l_r"], 0, 0, 1.0])       # seat extension z_r - (z_s - l_r th)
    pad = lambda A: np.pad(A, ((0, 1), (0, 1)))     # noqa: E731
    M = pad(M4)
    M[4, 4] = v["m_r"]
    K = pad(K4) + v["k_r"] * np.outer(d, d)
    C = pad(C4) + v["c_r"] * np.outer(d, d)
    model = get_model("motorcycle_rider")
    num = model.numeric(str(path))
    assert np.allclose(num.K, K, rtol=0, atol=1e-9 * np.abs(K).max())
    assert np.allclose(num.C, C, rtol=0, atol=1e-9 * np.abs(C).max())
    check_modes(modal_analysis(model, str(path)), M, C, K)
    # Statics: the rider's weight acts l_r behind the CG, so it loads the front by
    # (b - l_r)/(a + b) of itself and the rear by (a + l_r)/(a + b).
    wb = v["a"] + v["b"]
    front = G * (v["m_s"] * v["b"] + v["m_r"] * (v["b"] - v["l_r"])) / wb
    rear = G * (v["m_s"] * v["a"] + v["m_r"] * (v["a"] + v["l_r"])) / wb
    forces = model.static_loads(str(path))["forces"]
    assert forces["K4"] == pytest.approx(front, rel=1e-12)
    assert forces["K3"] == pytest.approx(rear, rel=1e-12)
    assert forces["K1"] == pytest.approx(front + v["m_uf"] * G, rel=1e-12)
    assert forces["K2"] == pytest.approx(rear + v["m_ur"] * G, rel=1e-12)


def test_inplane_bump_with_lift_off(tmp_path_factory):
    """The raked bike (tyres undamped here: how a damped tyre's force is clipped is a
    modelling choice) over a 7 cm bump at 16 m/s: both wheels leave the road.  motovert's
    exact equations against ours, in motovert's coordinates (the axle heights are exact
    functions of x)."""
    v = dict(INPLANE, c_tf=0.0, c_tr=0.0)
    path = params_file(tmp_path_factory, "motorcycle_inplane", "raked_bump", v)
    _, _, _, preloads, _, _ = inplane_reference()     # the preloads: no k or c in them
    eqs = inplane_equations()
    V, T, x0, L = 16.0, 0.4, 0.5, 0.4     # both wheels land by 0.28 s
    bump = CosineBump(0.07, length=L, x0=x0)
    road = lambda x: float(bump.height(x))                          # noqa: E731
    delay = v["p"] / V
    kt = np.array([v["k_tf"], v["k_tr"]])
    F0 = np.array([preloads["K1"], preloads["K2"]])

    def tyres(t, x):
        r = np.array([road(V * t), road(V * (t - delay))])
        Mx, Q, heights, grads, _, _ = eqs(x[:4], x[4:], preloads["K4"], preloads["K3"])
        return Mx, Q, heights, grads, r

    def rhs(t, x):
        Mx, Q, heights, grads, r = tyres(t, x)
        load = np.maximum(F0 - kt * (heights - r), 0.0)       # vertical, cannot pull
        return np.concatenate([x[4:], np.linalg.solve(Mx, Q + grads.T @ load)])

    def contact(i):
        def event(t, x):
            _, _, heights, _, r = tyres(t, x)
            return F0[i] - kt[i] * (heights[i] - r[i])
        return event

    res = simulate("motorcycle_inplane", str(path), road=bump, speed=V, duration=T,
                   dt=1e-3, nonlinear=True, rtol=1e-9, atol=1e-12)
    breaks = sorted({0.0, x0 / V, (x0 + L) / V, x0 / V + delay, (x0 + L) / V + delay, T})
    t, x = integrate_piecewise(rhs, np.zeros(8), breaks, res.t,
                               events=[contact(0), contact(1)], rtol=1e-10)
    assert np.array_equal(t, res.t)
    heights = np.array([eqs(xi[:4], xi[4:], 0.0, 0.0)[2] for xi in x])
    ours = {"z_s": x[:, 0], "theta": x[:, 1], "z_uf": heights[:, 0], "z_ur": heights[:, 1]}
    # both integrators at rtol 1e-9 (ours 1e-10), the contact changes as events in both:
    # 1e-6 of each signal's range
    for name, ref in ours.items():
        assert np.max(np.abs(res[name] - ref)) < 1e-6 * np.ptp(ref), name
    assert {flight["tire"] for flight in res.lift_off} == {"front", "rear"}


def test_inplane_rider_statics_and_modes(tmp_path_factory):
    """motorcycle_inplane_rider on INPLANE's frame with a 92 kg rider on a seat l_r behind
    the frame's CG: our Lagrangian adds the rider's vertical coordinate z_r and the seat
    spring-damper's extension z_r - z_seat, z_seat = z - l_r sin(th) (the frame point
    (x_G - l_r, z_G)); its second derivative vanishes at th = 0, so the seat preload adds
    no geometric stiffness, but the rider's weight on the seat changes every other preload
    (and so the fork's, shock's and weights' geometric terms)."""
    rider = dict(m_r=92.0, k_r=61000.0, c_r=1900.0, l_r=0.21)
    v = dict(INPLANE, **rider)
    path = params_file(tmp_path_factory, "motorcycle_inplane_rider", "raked_rider", v)
    eqs = inplane_equations()
    zero = np.zeros(4)
    Mx, Q0, _, gh, gs, gl = eqs(zero, zero, 0.0, 0.0)
    seat = np.array([1.0, -v["l_r"], 0, 0])                 # grad z_seat at the static pose
    F_seat = v["m_r"] * G
    F = np.linalg.solve(np.vstack([gs, gl, gh]).T, -Q0 + F_seat * seat)
    K4, C4 = complex_step_stiffness_damping(eqs, F, v)
    d = np.append(-seat, 1.0)                                # seat extension gradient
    M = np.pad(Mx, ((0, 1), (0, 1)))
    M[4, 4] = v["m_r"]
    K = np.pad(K4, ((0, 1), (0, 1))) + v["k_r"] * np.outer(d, d)
    C = np.pad(C4, ((0, 1), (0, 1))) + v["c_r"] * np.outer(d, d)
    model = get_model("motorcycle_inplane_rider")
    num = model.numeric(str(path))
    # the statics: 1e-9 (four linear equations both ways)
    for edge, force in zip(["K4", "K3", "K1", "K2"], F, strict=True):
        assert float(num.static_forces[edge]) == pytest.approx(force, rel=1e-9), edge
    assert float(num.static_forces["K5"]) == pytest.approx(F_seat, rel=1e-9)
    # our matrices in motovert's (z_s, theta, z_uf, z_ur, z_r): 1e-8 of the largest entry
    T = np.eye(5)
    T[2, :4], T[3, :4] = gh[0], gh[1]
    Ti = np.linalg.inv(T)
    for ours, theirs in ((M, num.M), (C, num.C), (K, num.K)):
        ours_q = Ti.T @ ours @ Ti
        assert np.allclose(theirs, ours_q, rtol=0, atol=1e-8 * np.abs(ours_q).max())
    check_modes(modal_analysis(model, str(path)), M, C, K)
