"""Held-out physics, active suspensions on a motorcycle set of our own (damped rear tyre):
the ideal skyhook and groundhook closed loops (poles, responses, actuator forces) and the
full-state LQR (gain, Riccati cost, passive cost) against our own matrices, our own
Riccati and Lyapunov solutions (scipy) of the problem the module docstring states."""

import numpy as np
import pytest
import scipy.linalg as sl
from references.heldout import BIKE, bike_matrices, complex_solve, params_file, state_matrix

from motovert.active import close_loop, groundhook, lqr_design, skyhook
from motovert.frequency import frequency_response

V = dict(BIKE, c_tf=0.0)          # rear tyre damped, front not (see the tyre-force note)
A_, B_ = V["a"], V["b"]
D_F, D_R = np.array([1, A_, -1, 0.0]), np.array([1, -B_, 0, -1.0])   # extension gradients
GAINS = {"front": 2100.0, "rear": 3300.0}


@pytest.fixture(scope="module")
def bike_file(tmp_path_factory):
    return str(params_file(tmp_path_factory, "motorcycle", "hooked", V))


def _hook_damping(kind):
    """Closed-loop damping matrix: each actuator pushes body and wheel apart along its
    extension gradient d.  Skyhook F = -c v(body point above the axle): C + c d e_body^T;
    groundhook F = +c v(wheel): C - c d e_wheel^T."""
    _, C, _, _, _ = bike_matrices(V)
    cf, cr = GAINS["front"], GAINS["rear"]
    if kind == "skyhook":
        return C + cf * np.outer(D_F, [1, A_, 0, 0]) + cr * np.outer(D_R, [1, -B_, 0, 0])
    return C - cf * np.outer(D_F, [0, 0, 1, 0]) - cr * np.outer(D_R, [0, 0, 0, 1])


@pytest.mark.parametrize("kind, design", [("skyhook", skyhook), ("groundhook", groundhook)])
def test_hook_closed_loops(bike_file, kind, design):
    import control

    M, _, K, Er, Ev = bike_matrices(V)
    C = _hook_damping(kind)
    loop = close_loop("motorcycle", design("motorcycle", bike_file, gain=GAINS), bike_file)
    ours = np.sort_complex(np.linalg.eigvals(state_matrix(M, C, K)))
    theirs = np.sort_complex(control.poles(loop))
    # eigenvalues of two 8x8 realisations of the same loop: round-off, 1e-9 relative
    assert np.allclose(theirs, ours, rtol=1e-9)
    f = np.logspace(-1, 2, 120)
    w = 2 * np.pi * f
    for j, road in enumerate(["road_front", "road_rear"]):
        X = complex_solve(M, C, K, Er[None, :, j] + 1j * w[:, None] * Ev[None, :, j], w)
        body_f, body_r = X @ np.array([1, A_, 0, 0]), X @ np.array([1, -B_, 0, 0])
        if kind == "skyhook":
            forces = -GAINS["front"] * 1j * w * body_f, -GAINS["rear"] * 1j * w * body_r
        else:
            forces = GAINS["front"] * 1j * w * X[:, 2], GAINS["rear"] * 1j * w * X[:, 3]
        ours = {"acc_s": -(w**2) * X[:, 0], "acc_theta": -(w**2) * X[:, 1],
                "travel_front": X @ D_F, "travel_rear": X @ D_R,
                "force_front": forces[0], "force_rear": forces[1]}
        fr = frequency_response(loop, freq_hz=f, inputs=[road], outputs=list(ours))
        for name, h in ours.items():
            # a 4x4 solve against python-control's realisation: 1e-9 of the largest value
            assert np.allclose(fr.get(name, road), h, rtol=1e-9,
                               atol=1e-12 * np.abs(h).max()), (kind, road, name)


def test_lqr_gain_and_costs(bike_file):
    """The docstring's problem, by hand: xi = [e, q'], e = q - S r, S = K^-1 E_r;
    e' = q' - S w, q'' = M^-1(-K e - C q' + E_v w + E_f u), E_f = [d_f, d_r];
    z = [acc_s, acc_theta, travel_f, travel_r, tyre deflections, forces] with the default
    Bryson weights 1/(1 m/s^2)^2, 1/(4 rad/s^2)^2, 1/(20 mm)^2, 1/(2 mm)^2, 1/(300 N)^2."""
    M, C, K, Er, Ev = bike_matrices(V)
    Mi = np.linalg.inv(M)
    S = np.linalg.solve(K, Er)
    Ef = np.column_stack([D_F, D_R])
    Z, I4 = np.zeros((4, 4)), np.eye(4)
    A = np.block([[Z, I4], [-Mi @ K, -Mi @ C]])
    Bu = np.vstack([np.zeros((4, 2)), Mi @ Ef])
    Bw = np.vstack([-S, Mi @ Ev])
    acc = np.hstack([-Mi @ K, -Mi @ C])[:2]
    pos = lambda rows: np.hstack([rows, np.zeros((len(rows), 4))])   # noqa: E731
    Cz = np.vstack([acc, pos(np.vstack([D_F, D_R])), pos(np.eye(4)[2:]), np.zeros((2, 8))])
    Dz = np.vstack([(Mi @ Ef)[:2], np.zeros((4, 2)), np.eye(2)])
    Qz = np.diag([1.0, 1 / 16, 2500.0, 2500.0, 250000.0, 250000.0, 1 / 9e4, 1 / 9e4])
    Q, N, R = Cz.T @ Qz @ Cz, Cz.T @ Qz @ Dz, Dz.T @ Qz @ Dz
    P = sl.solve_continuous_are(A, Bu, Q, R, s=N)
    gain = np.linalg.solve(R, Bu.T @ P + N.T)
    P0 = sl.solve_continuous_lyapunov(A.T, -Q)
    design = lqr_design("motorcycle", bike_file)
    # Riccati and Lyapunov solutions of an 8-state problem with weights over 10 decades
    # (scipy's Schur solvers, ~1e-10 relative): 1e-7 relative on the gain's largest entry
    assert np.allclose(design.K, gain, rtol=1e-7, atol=1e-7 * np.abs(gain).max())
    assert design.cost(1.0) == pytest.approx(np.trace(Bw.T @ P @ Bw), rel=1e-7)
    assert design.passive_cost(1.0) == pytest.approx(np.trace(Bw.T @ P0 @ Bw), rel=1e-7)
    assert design.cost(2.5) == pytest.approx(2.5 * design.cost(1.0), rel=1e-12)
