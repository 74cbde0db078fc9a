"""Held-out design studies: the distributions' parameters (a lognormal by its median and
the standard deviation of ln x, a normal, a uniform, a list of values), every sample's
metrics against our own eigen-analysis and closed-form ride, and the summary statistics
against numpy on those numbers."""

import math

import numpy as np
import pytest
import scipy.linalg as sl
from references.heldout import quarter_car_matrices, state_matrix

from motovert.study import run_study

BASE = dict(m_s=240.0, m_u=38.0, k_s=23000.0, c_s=1700.0, k_t=205000.0, c_t=0.0)


def test_quarter_car_monte_carlo(tmp_path):
    n = 4000
    study = run_study("quarter_car", BASE,
                      vary={"k_s": "lognormal:21000:0.25", "c_s": "normal:1600:150",
                            "m_s": "uniform:180:300", "m_u": "values:30,38,52"},
                      samples=n, seed=5, metrics=("modes", "ride"), road_class="D", speed=24.0)
    assert study.failure.sum() == 0
    x = study.inputs
    # the laws, by their sample statistics (n = 4000: the relative standard errors of a
    # mean, a median and a standard deviation are ~1/sqrt(n) times the spread, ~1.5 %
    # of the spread; the tolerances are ~4 of them)
    assert np.median(x["k_s"]) == pytest.approx(21000.0, rel=0.02)
    assert np.std(np.log(x["k_s"])) == pytest.approx(0.25, rel=0.05)
    assert np.mean(x["c_s"]) == pytest.approx(1600.0, abs=10.0)
    assert np.std(x["c_s"]) == pytest.approx(150.0, rel=0.05)
    assert x["m_s"].min() >= 180.0 and x["m_s"].max() <= 300.0
    assert np.mean(x["m_s"]) == pytest.approx(240.0, abs=3.0)
    assert set(np.unique(x["m_u"])) == {30.0, 38.0, 52.0}
    assert np.mean(x["m_u"] == 52.0) == pytest.approx(1 / 3, abs=0.03)
    # every 40th sample's metrics against our own numbers
    for i in range(0, n, 40):
        v = dict(BASE, **{k: float(x[k][i]) for k in x})
        M, C, K, _, _ = quarter_car_matrices(v)
        hz = np.sqrt(sl.eigh(K, M, eigvals_only=True)) / (2 * np.pi)
        # 2x2 eigenproblems: round-off, 1e-9
        assert study.metrics["bounce.undamped_frequency_hz"][i] == pytest.approx(hz[0], rel=1e-9)
        assert study.metrics["wheel hop.undamped_frequency_hz"][i] == pytest.approx(hz[1],
                                                                                     rel=1e-9)
        lam = np.linalg.eigvals(state_matrix(M, C, K))
        hop = lam[np.argmax(np.abs(lam))]
        assert study.metrics["wheel hop.damping_ratio"][i] == pytest.approx(
            -hop.real / abs(hop), rel=1e-9)
        # on a white-velocity road (w = 2) an undamped-tyre quarter car's travel variance
        # is proportional to (m_s + m_u) / c_s whatever k_s and k_t (the classic closed
        # form): the RMS ratio of two samples is exact (1e-6: the closed form's round-off)
        ratio = study.metrics["rms.travel"][i] / study.metrics["rms.travel"][0]
        first = dict(BASE, **{k: float(x[k][0]) for k in x})
        assert ratio == pytest.approx(math.sqrt((v["m_s"] + v["m_u"]) / v["c_s"]
                                                / ((first["m_s"] + first["m_u"])
                                                   / first["c_s"])), rel=1e-6)
    summary = study.summary()
    name = "bounce.undamped_frequency_hz"
    y = study.metrics[name]
    # plain statistics of the same numbers: the mean to round-off; the standard deviation
    # to 1e-3 (ddof 0 or 1 differ by 1/(2n) = 1.3e-4); the percentiles to 2e-3 (the
    # interpolation rules between order statistics differ by ~1/n of the spread)
    assert summary[name]["mean"] == pytest.approx(np.mean(y), rel=1e-12)
    assert summary[name]["std"] == pytest.approx(np.std(y, ddof=1), rel=1e-3)
    for key, q in (("p05", 5), ("p50", 50), ("p95", 95)):
        assert summary[name][key] == pytest.approx(np.percentile(y, q), rel=2e-3), key
    corr = study.correlation()[name]
    for key in x:
        assert corr[key] == pytest.approx(np.corrcoef(x[key], y)[0, 1], abs=1e-9), key
