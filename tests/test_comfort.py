"""Tests of motovert.comfort against ISO 2631-1:1997 (Annex A filters, Table 3, Annex C)."""

import doctest
import math

import control
import numpy as np
import pytest

from motovert import comfort
from motovert.analysis import comfort as analysis_comfort
from motovert.analysis import weighting as analysis_weighting
from motovert.errors import InputError

# ISO 2631-1:1997 Table 3, |Wk| at nominal third-octave frequencies (via REFERENCES.md).
WK_CHECK = {1.0: 0.482, 2.0: 0.531, 4.0: 0.967, 5.0: 1.039, 8.0: 1.036, 16.0: 0.768,
            80.0: 0.132}
# ISO 2631-1:1997 Table 3 values of Wd at nominal frequencies, as transcribed in public code
# (unverified against the standard's text; that transcription's 10 Hz entry, 0.212, is off
# the formula's 0.2017 and the f4/f asymptote by 5 %, so it is left out). Checked
# independently by test_wd_shape_from_its_formula.
WD_CHECK = {0.5: 0.853, 1.0: 1.011, 2.0: 0.890, 4.0: 0.512, 8.0: 0.253, 16.0: 0.125}


# --------------------------------------------------------------------------- weightings


@pytest.mark.parametrize("f, expected", sorted(WK_CHECK.items()))
def test_wk_matches_iso2631_table(f, expected):
    # The table is rounded to 3 significant digits (<= 0.5/132 = 0.38 % for these values) and
    # evaluated at the nominal frequencies (1, 2, 4, 16 ... Hz, not the exact 10^(k/10): at
    # 15.85 Hz |Wk| = 0.774, 0.8 % off, and up to 1.8 % elsewhere). The standard's own
    # values sit up to ~0.1 % beyond pure rounding (16 Hz: formula 0.7687, table 0.768).
    # Tolerance 0.5 % relative.
    assert comfort.weighting_magnitude("Wk", f) == pytest.approx(expected, rel=5e-3)


@pytest.mark.parametrize("f, expected", sorted(WD_CHECK.items()))
def test_wd_matches_table_values(f, expected):
    # same rounding argument as for Wk (0.5/125 = 0.4 % at 16 Hz)
    assert comfort.weighting_magnitude("Wd", f) == pytest.approx(expected, rel=5e-3)


def test_wd_shape_from_its_formula():
    # Independent of any table: Wd = Hh Hl Ht with f3 = f4 = 2 Hz. Between 0.5 and 2 Hz the
    # band-pass is ~1 (within 15 %: 0.853 at 0.5 Hz from the 0.4 Hz high-pass); for
    # f4 << f << f2 the transition tends to w4^2/(w3 p) = f4/f, so f |Wd| -> 2 Hz. At 16 Hz
    # the neglected terms are (f4/f)^2 terms of Ht (< 1 %) and (f/f2)^4/2 of Hl (3e-4).
    band = np.linspace(0.5, 2.0, 31)
    mag = comfort.weighting_magnitude("Wd", band)
    assert np.all((mag > 0.85) & (mag < 1.02))
    for f in (10.0, 16.0, 25.0):
        assert f * comfort.weighting_magnitude("Wd", f) == pytest.approx(2.0, rel=0.015)


@pytest.mark.parametrize("name", ["Wk", "Wd", "Wb"])
def test_transfer_function_matches_numpy_magnitude(name):
    # weighting_magnitude (factor formulas, numpy) and the assembled polynomial TF
    # (python-control) are computed independently: agreement to 1e-10 relative checks the
    # polynomial products (round-off of degree-8 polynomials at 0.01-1000 Hz)
    tf = comfort.weighting_filter(name)
    f = np.geomspace(0.01, 1000.0, 200)
    response = control.frequency_response(tf, 2 * np.pi * f)
    np.testing.assert_allclose(np.squeeze(response.magnitude),
                               comfort.weighting_magnitude(name, f), rtol=1e-10)


def test_transfer_function_signals_and_structure():
    wk = comfort.weighting_filter("Wk")
    assert wk.input_labels == ["acc"] and wk.output_labels == ["acc_wk"]
    assert comfort.weighting_filter("Wb").output_labels == ["acc_wb"]
    # Wk, Wb: 8 poles (Hh, Hl, Ht, Hs); Wd: 6 (no Hs). All stable.
    assert len(wk.poles()) == 8 and len(comfort.weighting_filter("Wd").poles()) == 6
    assert np.all(wk.poles().real < 0)
    # band limits: zero gain at DC, and roll-off above f2 = 100 Hz
    assert comfort.weighting_magnitude("Wk", 0.0) == 0.0
    assert comfort.weighting_magnitude("Wk", 1000.0) < 0.01


def test_weighting_parameters_are_annex_a():
    # REFERENCES.md, ISO 2631-1 Table A.1: f1 f2 f3 f4 Q4 f5 Q5 f6 Q6 K
    rows = {
        "Wk": (0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1.0),
        "Wd": (0.4, 100.0, 2.0, 2.0, 0.63, None, None, None, None, 1.0),
        "Wb": (0.4, 100.0, 16.0, 16.0, 0.55, 2.5, 0.9, 4.0, 0.95, 1.024),
    }
    for name, row in rows.items():
        par = comfort.ISO2631_WEIGHTINGS[name]
        assert (par.f1, par.f2, par.f3, par.f4, par.q4, par.f5, par.q5, par.f6, par.q6,
                par.k) == row


@pytest.mark.parametrize("name", ["Wk", "Wb"])
def test_upward_step_plateaus(name):
    # Below the step (f << f5) and well above f1, |W| ~ K (f5/f6)^2 (Hs(0) of the Annex A
    # form); above it (f5, f6 << f << f3) |W| ~ K. At 1 Hz the neglected Hh (1.3 %) and Hs
    # shape (2.4 %) terms cost < 5 %; at 6 Hz the overshoot of the step (Q5, Q6 ~ 0.9) adds
    # 5.4-5.5 %, hence 8 %.
    par = comfort.ISO2631_WEIGHTINGS[name]
    low = par.k * (par.f5 / par.f6) ** 2
    assert comfort.weighting_magnitude(name, 1.0) == pytest.approx(low, rel=0.05)
    assert comfort.weighting_magnitude(name, 6.0) == pytest.approx(par.k, rel=0.08)


# --------------------------------------------------------------------------- weighted RMS


def test_weighted_rms_psd_unweighted_flat_psd():
    # trapezoid is exact for a constant: sqrt(G0 (f2 - f1)) to round-off
    f = np.linspace(0.5, 80.0, 400)
    g0 = 0.02
    assert comfort.weighted_rms_psd(f, np.full_like(f, g0), weighting=None) == pytest.approx(
        math.sqrt(g0 * (80.0 - 0.5)), rel=1e-13)


def test_weighted_rms_psd_narrow_band_picks_the_weight():
    # a PSD concentrated in 3.9-4.1 Hz: a_w / a ~ |Wk(4 Hz)| (|Wk| varies 1.5 % per 0.1 Hz
    # near 4 Hz; the mean of |Wk|^2 over the band differs from |Wk(4)|^2 by < 1e-3)
    f = np.linspace(3.9, 4.1, 201)
    g = np.full_like(f, 5.0)
    ratio = comfort.weighted_rms_psd(f, g) / comfort.weighted_rms_psd(f, g, weighting=None)
    assert ratio == pytest.approx(comfort.weighting_magnitude("Wk", 4.0), rel=1e-3)


def test_weighted_rms_time_of_a_sine():
    # steady state of a sine through W: amplitude |W(4 Hz)| A, RMS |W| A / sqrt(2).
    # The slowest transient (0.4 Hz Butterworth high-pass, decay rate 2 pi 0.4/sqrt(2) =
    # 1.78 /s) has decayed by exp(-1.78 * 5) = 1.4e-4 after the 5 s settle time; 60 whole
    # periods remain; the bilinear warping at 4 Hz with fs = 500 Hz is (pi f/fs)^2/3 = 2e-5.
    # Tolerance 1e-3.
    t = np.arange(0.0, 20.0, 0.002)
    amplitude = 1.7
    acc = amplitude * np.sin(2 * np.pi * 4.0 * t)
    expected = comfort.weighting_magnitude("Wk", 4.0) * amplitude / math.sqrt(2)
    assert comfort.weighted_rms_time(t, acc, settle_time=5.0) == pytest.approx(expected,
                                                                                 rel=1e-3)
    # the table value: 0.967 A / sqrt(2), to its rounding
    assert comfort.weighted_rms_time(t, acc, settle_time=5.0) * math.sqrt(2) / amplitude == (
        pytest.approx(0.967, abs=6e-4))
    # unweighted: the plain RMS of the whole record (whole periods: exactly A/sqrt(2))
    assert comfort.weighted_rms_time(t, acc, weighting=None) == pytest.approx(
        amplitude / math.sqrt(2), rel=1e-9)


def test_weighted_rms_time_agrees_with_psd_for_white_noise():
    # Gaussian white noise of variance s^2 sampled at fs has the one-sided PSD 2 s^2/fs on
    # [0, fs/2]. a_w^2 = integral |Wk|^2 G df. The weighted signal has an equivalent
    # bandwidth B = (integral |Wk|^2)^2 / integral |Wk|^4 ~ 20 Hz, so the mean square of
    # T = 200 s has relative std ~ 1/sqrt(B T) = 1.6 % (0.8 % on the RMS); bilinear
    # warping only matters above 50 Hz where |Wk|^2 < 0.06. Tolerance 4 % on the RMS.
    fs, duration, sigma = 1000.0, 200.0, 0.8
    t = np.arange(int(fs * duration)) / fs
    acc = np.random.default_rng(2631).normal(0.0, sigma, t.size)
    f = np.linspace(0.0, fs / 2, 50_001)
    from_psd = comfort.weighted_rms_psd(f, np.full_like(f, 2 * sigma**2 / fs))
    assert comfort.weighted_rms_time(t, acc, settle_time=5.0) == pytest.approx(from_psd,
                                                                                 rel=0.04)


# --------------------------------------------------------------------------- Annex C


@pytest.mark.parametrize(
    "a_w, reaction",
    [
        (0.0, "not uncomfortable"),
        (0.3149, "not uncomfortable"),
        (0.315, "a little uncomfortable"),
        (0.6299, "a little uncomfortable"),
        (0.63, "fairly uncomfortable"),
        (0.9999, "fairly uncomfortable"),
        (1.0, "uncomfortable"),
        (1.5999, "uncomfortable"),
        (1.6, "very uncomfortable"),
        (2.4999, "very uncomfortable"),
        (2.5, "extremely uncomfortable"),
        (40.0, "extremely uncomfortable"),
    ],
)
def test_comfort_category_boundaries(a_w, reaction):
    assert comfort.comfort_category(a_w) == reaction


def test_comfort_categories_are_the_annex_c_upper_edges():
    edges = [upper for upper, _ in comfort.COMFORT_CATEGORIES]
    assert edges == [0.315, 0.63, 1.0, 1.6, 2.5, math.inf]


# --------------------------------------------------------------------------- validation


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: comfort.weighting_filter("Wz"),
         r"unknown ISO 2631-1 frequency weighting 'Wz'; valid: 'Wk', 'Wd', 'Wb'"),
        (lambda: comfort.weighting_magnitude("wk", 1.0),
         r"unknown ISO 2631-1 frequency weighting 'wk'; valid: 'Wk', 'Wd', 'Wb'"),
        (lambda: comfort.weighting_magnitude("Wk", [-1.0, 1.0]),
         r"frequency f must be >= 0 \[Hz\], got min -1\.0"),
        (lambda: comfort.weighting_magnitude("Wk", [np.nan]),
         r"frequency f must be finite \[Hz\]"),
        (lambda: comfort.weighted_rms_psd([1.0, 2.0], [1.0]),
         r"acceleration PSD G_a must be 1-D with one value per sample \(2\)"),
        (lambda: comfort.weighted_rms_psd([1.0, 2.0], [1.0, -1.0]),
         r"acceleration PSD G_a must be >= 0 \[\(m/s\^2\)\^2/Hz\], got min -1\.0"),
        (lambda: comfort.weighted_rms_psd([2.0, 1.0], [1.0, 1.0]),
         r"frequency f must be strictly increasing \[Hz\]"),
        (lambda: comfort.weighted_rms_psd([1.0], [1.0]),
         r"frequency f must be 1-D with at least 2 values \[Hz\], got shape \(1,\)"),
        (lambda: comfort.weighted_rms_time([0.0, 0.1, 0.3], [0.0, 1.0, 0.0]),
         r"time grid t must be uniformly spaced \[s\]; steps range from 0\.1 to 0\.2"),
        (lambda: comfort.weighted_rms_time([0.0, 0.1, 0.2], [0.0, 1.0]),
         r"acceleration a must be 1-D with one value per sample \(3\) \[m/s\^2\]"),
        (lambda: comfort.weighted_rms_time([0.0, 0.1, 0.2], [0.0, 1.0, 0.0],
                                           settle_time=1.0),
         r"settling time settle_time must be shorter than the record of 0\.2 \[s\], got 1\.0"),
        (lambda: comfort.weighted_rms_time([0.0, 0.1], [0.0, 1.0], settle_time=-1.0),
         r"settling time settle_time must be >= 0 \[s\], got -1\.0"),
        (lambda: comfort.comfort_category(-0.1),
         r"weighted RMS acceleration a_w must be >= 0 \[m/s\^2\], got -0\.1"),
        (lambda: comfort.comfort_category(float("nan")),
         r"weighted RMS acceleration a_w must be finite \[m/s\^2\], got nan"),
        (lambda: comfort.comfort_category("high"),
         r"weighted RMS acceleration a_w must be a real number \[m/s\^2\], got 'high'"),
    ],
)
def test_bad_inputs_raise_input_error(call, match):
    with pytest.raises(InputError, match=match) as info:
        call()
    assert isinstance(info.value, ValueError)


def test_docstring_examples_run():
    # motovert.comfort re-exports the two modules that hold the code and its examples
    results = [doctest.testmod(m, optionflags=doctest.NORMALIZE_WHITESPACE)
               for m in (analysis_weighting, analysis_comfort)]
    assert sum(r.attempted for r in results) > 5 and all(r.failed == 0 for r in results)


@pytest.mark.parametrize("name", ["Wk", "Wd", "Wb", "We"])
def test_weighting_realisation_is_the_annex_a_filter(name):
    """The numpy state space of each weighting has Annex A's transfer function.

    Reference: the Annex A formulas in python-control's transfer function (its own
    polynomial evaluation), 0.01 Hz to 1 kHz.  1e-11 relative: the expanded polynomials
    span ~1e40 in their coefficients, the sections only ~1e6, so round-off of the
    reference dominates (measured 1.6e-13 at most).  Wk and We are strictly proper (the
    Lyapunov ride needs D = 0); Wb too.
    """
    from motovert.analysis.weighting import weighting_filter, weighting_realisation

    A, B, C, D = weighting_realisation(name)
    n = A.shape[0]
    f = np.logspace(-2, 3, 120)
    s = 2j * np.pi * f
    got = np.array([(C @ np.linalg.solve(x * np.eye(n) - A, B) + D)[0, 0] for x in s])
    np.testing.assert_allclose(got, weighting_filter(name)(s), rtol=1e-11, atol=0)
    assert D[0, 0] == 0.0
