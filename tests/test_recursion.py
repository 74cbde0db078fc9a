"""The first-order recursion and the filter cascade that replace scipy.signal's.

References: the recursion written as the plain loop it defines, and scipy.signal's
``lfilter``/``sosfilt`` of the same poles and sections (compiled, independent code).
"""

import math
import subprocess
import sys

import numpy as np
import pytest
from scipy import signal

from motovert._recursion import first_order, zpk_cascade


def loop(lam, w, before):
    """The definition itself, one sample at a time."""
    z, value = np.empty(len(w), dtype=complex), complex(before)
    for k, wk in enumerate(w):
        value = lam * value + wk
        z[k] = value
    return z


POLES = [
    0.999 + 0.03j,                     # a lightly damped mode at a fine step
    np.exp((-0.1 + 2j) * 1e-3),
    0.5, -0.7, 0.2, 0.05 + 0.05j,      # well damped, real and complex
    1.0, np.exp(0.3j),                 # marginal: an integrator, an undamped rotation
    math.exp(-5.0), math.exp(-5.3),    # either side of the FIR threshold (5.2 nepers)
    1e-3, 0.0,                         # a pole far faster than the step; a pure gain
    1.001, 1.05 * np.exp(0.2j),        # growing (an unstable mode)
]


@pytest.mark.parametrize("lam", POLES)
@pytest.mark.parametrize("n", [0, 1, 2, 5, 63, 64, 65, 1000, 4097])
def test_first_order_is_the_loop(lam, n):
    rng = np.random.default_rng(n)
    w = rng.standard_normal(n) + 1j * rng.standard_normal(n)
    before = 0.7 - 0.4j
    ref = loop(lam, w, before)
    got = first_order(lam, w, before)
    assert got.shape == (n,)
    if n:
        # Both round; the loop's own rounding grows like k eps on a marginal pole
        # (4097 samples: ~1e-12), so 1e-12 of the record's size bounds the difference.
        assert np.max(np.abs(got - ref)) <= 1e-12 * np.max(np.abs(ref))


def test_first_order_matches_lfilter_on_many_rows_in_place():
    rng = np.random.default_rng(1)
    n = 60_000
    lam = np.exp((-rng.uniform(0.1, 60, 8) + 1j * rng.uniform(0, 300, 8)) * 1e-3)
    w = rng.standard_normal((8, n)) + 1j * rng.standard_normal((8, n))
    before = rng.standard_normal(8) + 0j
    ref = np.array([signal.lfilter([1.0], [1.0, -p], row, zi=[p * b])[0]
                    for p, row, b in zip(lam, w, before, strict=True)])
    out = w.copy()
    got = first_order(lam, out, before, out=out)
    assert got is not None and np.shares_memory(got, out)
    # two compiled/vectorised roundings of 60 000 steps of a lightly damped pole
    assert np.max(np.abs(out - ref)) <= 1e-12 * np.max(np.abs(ref))


def test_first_order_of_a_real_record_from_rest():
    w = np.ones(200)
    z = first_order(0.5, w)
    assert np.allclose(z.real, 2 - 0.5 ** np.arange(200), rtol=0, atol=1e-15)
    assert np.all(z.imag == 0)


def test_first_order_nan_pole_gives_nan_not_an_error():
    assert np.all(np.isnan(first_order(complex(math.nan, 0), np.ones(10))))


def test_first_order_growth_overflows_as_the_loop_does():
    with np.errstate(all="ignore"):
        got = first_order(3.0, np.ones(4000))
        ref = loop(3.0, np.ones(4000), 0)
    finite = np.isfinite(ref)
    assert np.array_equal(np.isfinite(got), finite)
    assert np.allclose(got[finite], ref[finite], rtol=1e-12)


def _sections_to_sos(sections):
    sos = []
    for zeros, poles, gain in sections:
        b = gain * np.real(np.poly(zeros)) if len(zeros) else np.array([gain])
        a = np.real(np.poly(poles))
        b = np.concatenate([b, np.zeros(3 - b.size)])
        a = np.concatenate([a, np.zeros(3 - a.size)])
        sos.append(np.concatenate([b, a]))
    return np.array(sos)


def test_zpk_cascade_is_sosfilt_of_the_same_sections():
    rng = np.random.default_rng(2)
    p1 = 0.995 * np.exp(0.02j)
    sections = [
        (np.array([1.0, 1.0]), np.array([p1, np.conj(p1)]), 2.5),     # a band pass
        (np.array([-1.0, -1.0]), np.array([0.6 + 0.3j, 0.6 - 0.3j]), 0.1),  # a low pass
        (np.array([0.3]), np.array([0.8]), 1.0),                         # first order
    ]
    x = rng.standard_normal(20_000) + 1.0
    ref = signal.sosfilt(_sections_to_sos(sections), x)
    got = zpk_cascade(sections, x)
    assert got.dtype == float
    assert np.max(np.abs(got - ref)) <= 1e-11 * np.max(np.abs(ref))


def test_the_linear_simulation_and_the_weightings_import_no_scipy_signal():
    code = ("import sys, numpy as np\n"
            "from motovert.simulate import simulate\n"
            "from motovert.profiles import CosineBump\n"
            "from motovert.analysis.weighting import weighted_time_history\n"
            "r = simulate('quarter_car', road=CosineBump(0.01, 0.5), speed=10.0, duration=1.0)\n"
            "weighted_time_history(r.t, r['acc_s'])\n"
            "print(sorted(m for m in ('scipy.signal', 'control', 'scipy.stats') "
            "if m in sys.modules))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip() == "[]"
