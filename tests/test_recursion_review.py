"""A second look at motovert._recursion and its users, against independent references.

References: the recursion's definition run as a plain loop in extended precision
(numpy's long double: 64-bit mantissa on x86, else double, when the bounds below still
hold as they are those of a double loop), exact integer arithmetic, scipy.signal's
``bilinear_zpk``/``zpk2sos``/``sosfilt`` of the Annex A poles and zeros, the closed-form
frequency map of the bilinear transform, and ``control.forced_response``.
"""

import math

import control
import mpmath
import numpy as np
import pytest
import scipy.linalg
from scipy import signal

from motovert._recursion import (
    _FIR_TAPS,
    _NEGLIGIBLE_NEPERS,
    _power,
    _powers,
    first_order,
    zpk_cascade,
)
from motovert.analysis.weighting import (
    ISO2631_WEIGHTINGS,
    _digital_sections,
    _sections,
    weighted_time_history,
    weighting_magnitude,
)
from motovert.excitation.random_road import RandomRoad
from motovert.lti import state_space
from motovert.profiles import CosineBump
from motovert.simulate import simulate

EPS = np.finfo(float).eps


def exact_loop(lam, w, before=0.0):
    """The definition, one sample at a time, in long double."""
    lam, value = np.clongdouble(complex(lam)), np.clongdouble(complex(before))
    w = np.asarray(w).astype(np.clongdouble)
    z = np.empty(w.size, dtype=np.clongdouble)
    for k in range(w.size):
        value = lam * value + w[k]
        z[k] = value
    return z.astype(complex)


# --------------------------------------------------------------------------- first_order
@pytest.mark.parametrize("lam", [complex(-1.0), 1j, complex(1.0)])
def test_a_marginal_pole_does_not_drift_over_a_million_samples(lam):
    # Integers times powers of -1, j or 1 are exact in double: the plain loop makes no
    # rounding at all, and the exact z is an integer cumulative sum.  Before the powers
    # lam^L were rounded once (numpy's complex power errs ~L ulps in phase), the block
    # chaining drifted by N/L times that: 1.1e-10 of the record for lam = -1 + 0j.
    n = 1_000_000
    w = np.random.default_rng(0).integers(-1000, 1001, n)
    k = np.arange(n)
    turns = np.array([1, 1j, -1, -1j])                   # lam^k, exact, by k mod 4
    if lam == 1:
        exact = np.cumsum(w).astype(complex)
    else:
        quarter = {complex(-1.0): 2, 1j: 1}[lam]
        exact = turns[(quarter * k) % 4] * np.cumsum(turns[(-quarter * k) % 4] * w)
    got = first_order(lam, w)
    # Every partial sum is an integer below 2^53, so the blocked sums are exact too; one
    # rounding of the largest value is the most left (there is none here, measured).
    assert np.max(np.abs(got - exact)) <= EPS * np.max(np.abs(exact))


@pytest.mark.parametrize("lam", [np.exp(1j * (math.pi - 1e-3)), np.exp(0.3j),
                                 0.99999 * np.exp(3j), 1.00001 * np.exp(2j)])
def test_a_slow_pole_of_any_phase_rounds_like_the_loop_over_a_long_record(lam):
    n = 200_000
    rng = np.random.default_rng(1)
    w = rng.standard_normal(n) + 1j * rng.standard_normal(n)
    ref = exact_loop(lam, w, 0.5 - 0.5j)
    got = first_order(lam, w, 0.5 - 0.5j)
    # The plain double loop rounds once per step and its errors add like a random
    # walk: ~sqrt(N) eps of the record (measured: 2e-15 here, scipy's lfilter 5e-14
    # over 10^6 samples of the same poles).  The
    # old single-rounded lam^L drifted instead: 8e-12 for the first pole, N/L = 450
    # times one power's error.  4 sqrt(N) eps = 4e-13.
    assert np.max(np.abs(got - ref)) <= 4 * math.sqrt(n) * EPS * np.max(np.abs(ref))


@pytest.mark.parametrize("lam", [np.exp(0.3j), -1 + 0j, 0.5 - 0.25j, 1 + 1e-300j,
                                 -1 + 5e-324j, 3e-3 + 4e-3j, 1.00001 * np.exp(2j)])
def test_the_powers_of_a_pole_are_those_of_300_bit_arithmetic(lam):
    exact = mpmath.mpc(lam.real, lam.imag)
    with mpmath.workprec(300):
        for n in (1, 2, 3, 64, 1000, 4097):
            if abs(n * math.log(abs(lam))) > 600:              # beyond double's range
                continue
            hi, lo = _power(lam, n)
            power = exact ** n
            # 120-bit products, 2 log2(n) of them: 2^-100 of the power, far below the
            # double rounding of hi (half an ulp of each part)
            assert abs(mpmath.mpc(hi.real, hi.imag) + mpmath.mpc(lo.real, lo.imag) - power) \
                <= 2.0 ** -100 * abs(power)
            assert abs(mpmath.mpc(hi.real, hi.imag) - power) <= (EPS / 2 + 2.0 ** -100) * abs(power)
        count = 1000 if abs(1000 * math.log(abs(lam))) < 600 else 64
        powers = _powers(lam, count)
        for i in (1, 2, 3, count // 2 - 1, count - 1):
            # two roundings (the power of two, the product) per bit of i
            bound = 2 * bin(i).count("1") * EPS * abs(exact ** i)
            assert abs(mpmath.mpc(powers[i].real, powers[i].imag) - exact ** i) <= bound


MAGNITUDES = [1e-2, 0.5, 0.99, 0.99999, 1 - 1e-12, 1.0, 1 + 1e-9, 1.001]
PHASES = [0.0, 1e-6, 0.1, 2.0, math.pi - 1e-6, math.pi]


def test_poles_of_every_magnitude_and_phase_round_like_the_loop():
    rng = np.random.default_rng(2)
    n = 3000
    for magnitude in MAGNITUDES:
        for phase in PHASES:
            lam = magnitude * np.exp(1j * phase)
            w = rng.standard_normal(n) + 1j * rng.standard_normal(n)
            ref = exact_loop(lam, w, 1 + 1j)
            got = first_order(lam, w, 1 + 1j)
            # as above: sqrt(N) roundings of the record at most (measured on this grid
            # over 20 000 samples: within 4x of the double loop's own error, 4e-15 at
            # worst, where the old powers gave up to 3.5e-13 here)
            assert np.max(np.abs(got - ref)) <= 4 * math.sqrt(n) * EPS * np.max(np.abs(ref)), lam


THRESHOLD = math.exp(-_NEGLIGIBLE_NEPERS / _FIR_TAPS)      # |lam| where the FIR path starts


@pytest.mark.parametrize("lam", [
    THRESHOLD, np.nextafter(THRESHOLD, 0.0), np.nextafter(THRESHOLD, 1.0), -THRESHOLD,
    THRESHOLD * np.exp(2j), 1e-3 * np.exp(-1j), 1e-300, 5e-324, 5e-324j, -2.5e-320, 0.0,
    1e10, -3e5 + 4e5j,
])
@pytest.mark.parametrize("n", [0, 1, 2, 7, 8, 9, 200])
def test_fast_tiny_denormal_and_growing_poles_are_the_loop(lam, n):
    rng = np.random.default_rng(n)
    w = rng.standard_normal(n) + 1j * rng.standard_normal(n)
    with np.errstate(over="ignore", invalid="ignore"):
        got = first_order(lam, w, 0.25 + 2j)
        ref = exact_loop(lam, w, 0.25 + 2j)
    assert got.shape == (n,)
    finite = np.isfinite(ref)
    assert np.array_equal(np.isfinite(got), finite)
    if finite.any():
        # a handful of roundings (the FIR drops terms below 2^-60 of the inputs)
        scale = np.max(np.abs(ref[finite]))
        assert np.max(np.abs(got[finite] - ref[finite])) <= 16 * EPS * scale


def test_input_types_and_layouts():
    rng = np.random.default_rng(3)
    w = rng.standard_normal((3, 101))
    lam = np.array([0.9 * np.exp(0.2j), -0.5, 1e-4])
    before = np.array([1.0, -2.0 + 1j, 3.0])
    ref = np.array([exact_loop(p, row, b) for p, row, b in zip(lam, w, before, strict=True)])
    # every layout and type gives the same numbers: rounding of a short record (10 eps)
    def close(z):
        return z.shape == ref.shape and np.max(np.abs(z - ref)) <= 10 * EPS * np.max(np.abs(ref))

    assert close(first_order(lam, w, before))
    assert close(first_order(lam, np.asfortranarray(w), before))
    wide = np.zeros((3, 202))
    wide[:, ::2] = w
    assert close(first_order(lam, wide[:, ::2], before))            # non-contiguous
    assert close(first_order(lam, w.tolist(), before.tolist()))     # lists
    # out= the input itself, a strided view of it: each row read before it is written
    out = np.zeros((3, 202), dtype=complex)
    out[:, ::2] = w
    first_order(lam, out[:, ::2], before, out=out[:, ::2])
    assert close(out[:, ::2]) and np.all(out[:, 1::2] == 0)
    # integers and float32 exactly (small integers, a power-of-two pole: no rounding)
    ints = np.arange(-5, 6)
    assert np.array_equal(first_order(0.5, ints), exact_loop(0.5, ints))
    f32 = np.linspace(-1, 1, 11, dtype=np.float32)
    assert np.array_equal(first_order(np.float32(0.5), f32), exact_loop(0.5, f32))
    assert first_order(0.5, np.zeros((0, 4))).shape == (0, 4)
    assert first_order(0.5, np.zeros((2, 0))).shape == (2, 0)


# --------------------------------------------------------------------------- zpk_cascade
def test_zpk_cascade_of_short_and_integer_records():
    sections = [(np.array([1.0]), np.array([0.5]), 2.0)]     # 2 (1 - q) / (1 - q/2)
    assert zpk_cascade(sections, []).shape == (0,)
    assert np.array_equal(zpk_cascade(sections, [3]), [6.0])
    x = np.array([3, 4, 5])
    # y0 = 6, y1 = 0.5 * 6 + 2 (4 - 3) = 5, y2 = 0.5 * 5 + 2 (5 - 4) = 4.5, exact
    assert np.array_equal(zpk_cascade(sections, x), [6.0, 5.0, 4.5])
    assert np.array_equal(x, [3, 4, 5])                           # the input is kept


def _scipy_weighting(par, fs, x):
    """scipy's own discretisation of the Annex A poles and zeros, run as its sections."""
    zeros = np.concatenate([np.roots(num) for num, _ in _sections(par)])
    poles = np.concatenate([np.roots(den) for _, den in _sections(par)])
    gain = par.k * math.prod(num[0] / den[0] for num, den in _sections(par))
    z, p, k = signal.bilinear_zpk(zeros, poles, gain, fs)
    return signal.sosfilt(signal.zpk2sos(z, p, k), x)


@pytest.mark.parametrize("weighting", sorted(ISO2631_WEIGHTINGS))
@pytest.mark.parametrize("fs", [50.0, 200.0, 1000.0, 5000.0, 20000.0])
def test_weighted_time_history_is_scipys_bilinear_sosfilt(weighting, fs):
    n = 20_001
    t = np.arange(n) / fs
    rng = np.random.default_rng(int(fs))
    acc = rng.standard_normal(n) + 2.0 + 3.0 * np.sin(2 * np.pi * 1.3 * t)
    got = weighted_time_history(t, acc, weighting)
    ref = _scipy_weighting(ISO2631_WEIGHTINGS[weighting], fs, acc)
    # Both round the high-pass double pole at ~2 pi f1 / fs from z = 1, whose sum of
    # rounded inputs is amplified up to (fs / (2 pi f1))^2 (the sections differ: scipy
    # pairs the poles its own way): 4 eps that of the record, 3.5e-13 at 50 Hz and
    # 6e-8 at 20 kHz (measured: 3e-14 and 5e-10, also over 10^6 samples; this code is
    # as close as scipy's, or closer, to a long-double run of the same sections).
    bound = 4 * EPS * (fs / (2 * math.pi * ISO2631_WEIGHTINGS[weighting].f1)) ** 2
    assert np.max(np.abs(got - ref)) <= bound * np.max(np.abs(ref))


@pytest.mark.parametrize("weighting", sorted(ISO2631_WEIGHTINGS))
@pytest.mark.parametrize("fs", [50.0, 1000.0, 20000.0])
def test_digital_sections_are_the_analogue_weighting_at_the_warped_frequency(weighting, fs):
    # The bilinear transform maps the analogue frequency (fs/pi) tan(pi f/fs) to f:
    # |H(e^(j 2 pi f/fs))| is |W| there exactly, a closed form independent of scipy.
    par = ISO2631_WEIGHTINGS[weighting]
    f = np.geomspace(0.05, 0.45 * fs, 200)
    q = np.exp(-2j * np.pi * f / fs)
    h = np.ones_like(q)
    for zeros, poles, gain in _digital_sections(par, fs):
        h *= gain * np.prod(1 - np.multiply.outer(zeros, q), axis=0) \
            / np.prod(1 - np.multiply.outer(poles, q), axis=0)
    analogue = weighting_magnitude(weighting, fs / np.pi * np.tan(np.pi * f / fs))
    # a dozen factors, each near a pole or zero of distance >= 2 pi 0.05 / fs from
    # it: cancellation there costs fs / (2 pi 0.05) ulps at most (6e4 at 20 kHz)
    tol = 16 * EPS * fs / (2 * np.pi * 0.05)
    assert np.max(np.abs(np.abs(h) / analogue - 1)) <= tol


# --------------------------------------------------------------------------- simulation
CASES = [
    ("quarter_car", CosineBump(0.02, 0.4, x0=0.5), 15.0, 1e-4, 1.0),
    ("quarter_car", RandomRoad("C", seed=3), 5.0, 1e-3, 3.0),
    ("motorcycle", RandomRoad("C", seed=4), 15.0, 1e-4, 1.0),
    ("motorcycle", CosineBump(0.02, 0.4, x0=0.5), 15.0, 1e-3, 3.0),
    ("motorcycle", CosineBump(0.02, 6.0, x0=0.5), 5.0, 1e-2, 20.0),
]


@pytest.mark.parametrize(("model", "road", "speed", "dt", "duration"), CASES)
def test_the_linear_simulation_is_control_forced_response(model, road, speed, dt, duration):
    res = simulate(model, road=road, speed=speed, duration=duration, dt=dt, check_dt=False,
                   refine=False)
    sys = state_space(model, road="displacement")
    U = np.array([res.inputs[name] for name in sys.input_labels])
    x0 = -np.linalg.solve(sys.A, sys.B @ U[:, 0])          # at rest on the first sample
    ref = control.forced_response(sys, res.t, U, initial_state=x0, squeeze=False).outputs
    # Same discretisation, so they differ by rounding: eig(Ad) rounds each pole by
    # ~cond(V) eps (Bauer-Fike), a phase error that grows over the slowest mode's
    # memory, 1 / (dt rate) samples, plus the modal basis' cond(V) eps: 10 times
    # that bound (measured: 1.7e-11 against 4e-10 at dt = 1e-4; the recursion alone is
    # within 1e-14 of a long-double loop, so the rest is eig's)
    A = np.asarray(sys.A)
    cond = np.linalg.cond(np.linalg.eig(scipy.linalg.expm(A * dt))[1])
    memory = 1.0 / (dt * np.min(-np.linalg.eigvals(A).real))
    tol = 10 * EPS * cond * (1 + memory)
    for i, name in enumerate(sys.output_labels):
        assert np.max(np.abs(res[name] - ref[i])) <= tol * np.max(np.abs(ref[i])), name
