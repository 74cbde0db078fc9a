"""Held-out ISO 2631 evaluations in the time domain: the four weightings on pure tones, and
the touring rider bike's bump response judged at the rider (weighted RMS, MTVV, VDV, crest
factor, the pitch's vector sum) against our own continuous-time simulation of the bike and
of the Annex A filters (:mod:`references.heldout2`), and our own ISO 2631-1 eqs. (1), (4)-(6)."""

import math

import numpy as np
import pytest
from references.heldout import params_file
from references.heldout2 import TOUR, rider_matrices, weighting_gain, weighting_ss
from scipy.integrate import solve_ivp

from motovert.comfort import simulation_comfort, weighted_rms_time
from motovert.profiles import CosineBump
from motovert.simulate import simulate


@pytest.mark.parametrize("kind", ["Wk", "Wd", "We", "Wb"])
def test_weighted_rms_of_pure_tones(kind):
    # After 10 s the 0.4 Hz high-pass transient has decayed to exp(-1.78 x 10) ~ 2e-8;
    # the last 15 s hold whole periods of each tone, so the RMS is A |W(f)| / sqrt(2).
    # At 4 kHz the bilinear transform's frequency warping, (pi f / fs)^2 / 3, is < 1e-4
    # up to 20 Hz: 1e-3 relative covers it and the slopes of |W|.
    t = np.arange(0.0, 25.0, 2.5e-4)
    for f in (0.8, 3.0, 7.0, 20.0):
        rms = weighted_rms_time(t, 2.0 * np.sin(2 * np.pi * f * t), kind, settle_time=10.0)
        assert rms == pytest.approx(2.0 * weighting_gain(kind, f) / math.sqrt(2), rel=1e-3), \
            (kind, f)


def _rider_bump_reference(v, bump, speed, t):
    """Our linear rider bike over the bump (front wheel at x = 0 at t = 0, the rear
    (a + b)/V later), with the Wk filter on z_r'' and the We filter on theta'' integrated
    alongside, all from rest: returns (acc_r, a_wk, a_we) on t."""
    M, C, K, Er, Ev = rider_matrices(v)
    Mi = np.linalg.inv(M)
    tau = (v["a"] + v["b"]) / speed
    Ak, Bk, Ck, _ = weighting_ss("Wk")
    Ae, Be, Ce, _ = weighting_ss("We")
    nk = len(Ak)

    def accelerations(t, x):
        """q'' for one time (x of shape (n,)) or many (t (m,), x (m, n))."""
        q, qd = x[..., :5], x[..., 5:10]
        pos = speed * np.stack([t, np.subtract(t, tau)], axis=-1)
        r, rd = np.asarray(bump.height(pos), float), speed * np.asarray(bump.slope(pos), float)
        return (-q @ K.T - qd @ C.T + r @ Er.T + rd @ Ev.T) @ Mi.T

    def rhs(t, x):
        qdd = accelerations(t, x)
        xk, xe = x[10:10 + nk], x[10 + nk:]
        return np.concatenate([x[5:10], qdd, Ak @ xk + Bk[:, 0] * qdd[4],
                               Ae @ xe + Be[:, 0] * qdd[1]])

    x0, L = bump.x0, bump.length
    breaks = sorted({0.0, x0 / speed, (x0 + L) / speed, x0 / speed + tau,
                     (x0 + L) / speed + tau, t[-1]})
    xs, x = [], np.zeros(10 + nk + len(Ae))
    for t0, t1 in zip(breaks[:-1], breaks[1:], strict=True):
        sol = solve_ivp(rhs, (t0, t1), x, method="DOP853", rtol=1e-9, atol=1e-13,
                        dense_output=True)
        inside = t[(t >= t0) & ((t < t1) | (t1 == breaks[-1]))]
        xs.append(sol.sol(inside).T)
        x = sol.y[:, -1]
    X = np.concatenate(xs)
    acc_r = accelerations(t, X)[:, 4]
    return acc_r, X[:, 10:10 + nk] @ Ck[0], X[:, 10 + nk:] @ Ce[0]


def test_rider_bump_judged_at_the_rider(tmp_path_factory):
    path = str(params_file(tmp_path_factory, "motorcycle_rider", "tour", TOUR))
    bump, V, dt = CosineBump(0.03, length=0.5, x0=1.0), 12.0, 2e-4
    res = simulate("motorcycle_rider", path, road=bump, speed=V, duration=1.5, dt=dt)
    acc_r, a_wk, a_we = _rider_bump_reference(TOUR, bump, V, res.t)
    # the simulation itself: our DOP853 at rtol 1e-9 against motovert's linear run, a
    # first-order hold of the sampled road (its error falls as dt^2: measured 5.7e-5 of
    # the range at 0.4 ms, 1.4e-5 at 0.2 ms, at the rear tyre's damped bump exit)
    assert np.max(np.abs(res["acc_r"] - acc_r)) < 5e-5 * np.ptp(acc_r)
    comfort = simulation_comfort(res)
    assert comfort.point == "acc_r"
    T = res.t[-1] - res.t[0] + dt                       # N samples of dt each
    rms = math.sqrt(np.sum(a_wk**2) * dt / T)
    # ISO 2631-1 eq. (4): running RMS over the last tau = 1 s (zero before the record)
    n = round(1.0 / dt)
    cum = np.concatenate([[0.0], np.cumsum(a_wk**2)])
    running = np.sqrt((cum[1:] - cum[np.maximum(np.arange(1, len(cum)) - n, 0)]) * dt / 1.0)
    vdv = (np.sum(a_wk**4) * dt) ** 0.25                # eq. (6)
    we = math.sqrt(np.sum(a_we**2) * dt / T)
    # motovert filters the sampled record by the bilinear transform, we integrate the
    # analogue filters: at 5 kHz sampling the warping is < 3e-4 in frequency over the
    # 0.5-50 Hz that carry the weighted signal, and the sum rules differ by a sample
    # (1.3e-4 of 1.5 s): measured < 7e-5 on every measure; 5e-4 relative.
    assert comfort.weighted_rms == pytest.approx(rms, rel=5e-4)
    assert comfort.mtvv == pytest.approx(running.max(), rel=5e-4)
    assert comfort.vdv == pytest.approx(vdv, rel=5e-4)
    assert comfort.crest_factor == pytest.approx(np.abs(a_wk).max() / rms, rel=5e-4)
    assert comfort.pitch_weighted_rms == pytest.approx(we, rel=5e-4)
    assert comfort.weighted_rms_total == pytest.approx(math.hypot(rms, 0.4 * we), rel=5e-4)
    assert comfort.vdv_ratio == pytest.approx(vdv / (rms * T**0.25), rel=5e-4)
    assert comfort.rms_sufficient == (comfort.crest_factor <= 9 and comfort.mtvv_ratio <= 1.5
                                      and comfort.vdv_ratio <= 1.75)
