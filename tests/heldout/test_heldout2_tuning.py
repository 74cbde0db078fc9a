"""Held-out setup tuning: the Pareto front of comfort against road holding for a heavy
quarter car of our own whose baseline breaks its stroke, against our own closed-form 2x2
responses and quadrature: every point's numbers, feasibility and bounds, the front's
non-domination, and a brute-force grid over the same box that must not beat it."""

import math

import numpy as np
import pytest
from references.heldout import G
from references.heldout2 import road_psd, weighting_gain

from motovert.analysis.tuning import tune

QC = dict(m_s=310.0, m_u=47.0, k_s=21000.0, c_s=1350.0, k_t=240000.0, c_t=0.0)
V, GD, STROKE = 17.0, 1024e-6, 0.06            # class D (its geometric mean), 60 mm
# 0.005 Hz .. 3 kHz: a_w (band-limited by Wk) and the travel (~G(f), f^-2) converge inside
# it, the tyre load gets its analytic tail; 6000 log points resolve every mode.
F = np.logspace(math.log10(0.005), math.log10(3e3), 6001)
W = 2 * np.pi * F
ROAD = road_psd(F, V, GD, 2.0)
WK2 = weighting_gain("Wk", F) ** 2


def _metrics(k_s, c_s):
    """(a_w, sigma_F / F_static, 3 sigma travel) for arrays of k_s, c_s (broadcast):
    z_s = S k_t / det, z_u = A k_t / det with S = k_s + j w c_s, A = S - w^2 m_s,
    det = A (S + k_t - w^2 m_u) - S^2 (the quarter car's 2x2 solve by hand)."""
    k_s, c_s = np.asarray(k_s, float)[..., None], np.asarray(c_s, float)[..., None]
    kt, ms, mu = QC["k_t"], QC["m_s"], QC["m_u"]
    S = k_s + 1j * W * c_s
    A = S - W**2 * ms
    det = A * (S + kt - W**2 * mu) - S**2
    zs, zu = S * kt / det, A * kt / det

    def rms(h2, tail=0.0):
        return np.sqrt(np.trapezoid(h2 * ROAD * F, np.log(F), axis=-1) + tail)

    a_w = rms(WK2 * np.abs(W**2 * zs) ** 2)
    # beyond F[-1] the tyre load is k_t r (the wheel stands still): its tail
    # int k_t^2 Gd(n0) n0^2 V / f^2 df = k_t^2 Gd(n0) n0^2 V / F[-1], ~1e-3 of the variance
    tail = kt**2 * GD * 0.1**2 * V / F[-1]
    ratio = rms(np.abs(kt * (1 - zu)) ** 2, tail) / ((ms + mu) * G)
    return a_w, ratio, 3 * rms(np.abs(zs - zu) ** 2)


def test_quarter_car_pareto_front():
    result = tune("quarter_car", QC, road_class="D", speed=V, vary=["k_s", "c_s"],
                  stroke_front=STROKE)
    bounds = {k: (0.5 * QC[k], 2.0 * QC[k]) for k in ("k_s", "c_s")}
    for key, (lo, hi) in bounds.items():
        assert tuple(result.bounds[key]) == pytest.approx((lo, hi), rel=1e-12)
    points = [result.baseline, result.recommended, *result.pareto]
    for point in points:
        a_w, ratio, travel = _metrics(point["params"]["k_s"], point["params"]["c_s"])
        # our quadrature against motovert's closed form: measured < 2e-8; 1e-5
        assert point["weighted_acc_wk"] == pytest.approx(a_w, rel=1e-5)
        assert point["tire_load_ratio"] == pytest.approx(ratio, rel=1e-5)
        assert point["travel_3sigma_front"] == pytest.approx(travel, rel=1e-5)
    assert not result.baseline_feasible and result.baseline["travel_3sigma_front"] > STROKE
    front = result.pareto
    for point in front:
        for key, (lo, hi) in bounds.items():
            assert lo * (1 - 1e-9) <= point["params"][key] <= hi * (1 + 1e-9)
        assert point["travel_3sigma_front"] <= STROKE * (1 + 1e-6)
    # by increasing tyre-load ratio, so by decreasing a_w: none dominates another
    ratios = [p["tire_load_ratio"] for p in front]
    a_ws = [p["weighted_acc_wk"] for p in front]
    assert ratios == sorted(ratios) and a_ws == sorted(a_ws, reverse=True)
    assert result.recommended in front
    # Brute force: a 25 x 25 grid over the box (log-spaced), feasible points only.  At a
    # tyre-load ratio no worse than a front point's, no grid point may have an a_w more
    # than 0.1 % lower (measured: the grid's best is 0.18-2.2 % worse than the front).
    k, c = np.meshgrid(np.geomspace(*bounds["k_s"], 25), np.geomspace(*bounds["c_s"], 25))
    a_w, ratio, travel = (x.ravel() for x in _metrics(k, c))
    feasible = travel <= STROKE
    for point in front:
        better = (feasible & (a_w < point["weighted_acc_wk"] * 0.999)
                  & (ratio <= point["tire_load_ratio"]))
        assert not better.any(), (point["params"], k.ravel()[better][:3], c.ravel()[better][:3])
