"""Tests of motovert.road against ISO 8608:2016 and closed forms.

Closed forms used (derivations in the comments):
* Gd(n) = Gd(n0) (n/n0)^-w, G(f) = Gd(f/V)/V (ISO 8608:2016, sec. 5 and Annex C).
* Band variance integral_n1^n2 Gd dn = Gd(n0) n0^2 (1/n1 - 1/n2) for w = 2.
* Shaping filter z' = -a z + b w, a = 2 pi n_c V, b = pi n0 sqrt(2 Gd(n0) V), w of unit
  intensity: one-sided PSD 2 b^2 / (a^2 + (2 pi f)^2) = Gd(n0) n0^2 V / (f^2 + (n_c V)^2),
  stationary variance b^2 / (2 a) = pi Gd(n0) n0^2 / (2 n_c).
"""

import ast
import doctest
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import integrate, signal

from motovert import road
from motovert.errors import InputError
from motovert.excitation import iso8608, synthesis

# ISO 8608:2016 Table 1 (via REFERENCES.md), Gd(n0) at n0 = 0.1 cycles/m in [m^3]:
# (lower bound, geometric mean, upper bound)
ISO8608_TABLE = {
    "A": (None, 16e-6, 32e-6),
    "B": (32e-6, 64e-6, 128e-6),
    "C": (128e-6, 256e-6, 512e-6),
    "D": (512e-6, 1024e-6, 2048e-6),
    "E": (2048e-6, 4096e-6, 8192e-6),
    "F": (8192e-6, 16384e-6, 32768e-6),
    "G": (32768e-6, 65536e-6, 131072e-6),
    "H": (131072e-6, 262144e-6, None),
}


# --------------------------------------------------------------------------- class table


def test_iso8608_class_table_exact():
    # exact equality: the table is data, not a computation
    assert list(road.ISO8608_CLASSES) == list(ISO8608_TABLE)
    for name, (lower, mean, upper) in ISO8608_TABLE.items():
        cls = road.ISO8608_CLASSES[name]
        assert (cls.name, cls.lower, cls.mean, cls.upper) == (name, lower, mean, upper)


def test_class_table_is_read_only_and_frozen():
    with pytest.raises(TypeError):
        road.ISO8608_CLASSES["I"] = road.ISO8608_CLASSES["A"]
    with pytest.raises(AttributeError):
        road.ISO8608_CLASSES["A"].mean = 1.0


def test_class_means_are_geometric_means_of_bounds():
    # ISO 8608: the class value is the geometric mean of its bounds (a factor 2 each side);
    # rtol 1e-15: one rounding in the product and the square root
    for cls in road.ISO8608_CLASSES.values():
        if cls.lower is not None and cls.upper is not None:
            assert math.sqrt(cls.lower * cls.upper) == pytest.approx(cls.mean, rel=1e-15)


def test_road_class_is_case_insensitive():
    assert road.road_class("c") is road.ISO8608_CLASSES["C"]
    assert road.road_class(" h ") is road.ISO8608_CLASSES["H"]


@pytest.mark.parametrize("bound, index", [("lower", 0), ("mean", 1), ("upper", 2)])
def test_gd_n0_bounds(bound, index):
    for name, values in ISO8608_TABLE.items():
        if values[index] is not None:
            assert road.gd_n0(name, bound=bound) == values[index]


def test_gd_n0_default_is_geometric_mean_and_accepts_floats():
    assert road.gd_n0("D") == 1024e-6
    assert road.gd_n0(road.ISO8608_CLASSES["D"]) == 1024e-6
    assert road.gd_n0(3e-5) == 3e-5


def test_agostinacchio_form_gives_class_boundaries():
    # Agostinacchio et al. (2014), doi:10.1007/s12544-013-0127-8: amplitude
    # sqrt(dn) 2^k 1e-3 (n0/n_i) = sqrt(2 Gd(n_i) dn) gives Gd(n0) = 2^(2k-1) 1e-6, k = 3..9:
    # the upper bounds of A..G, not the means. Exact: powers of two times the same literal.
    for k, name in zip(range(3, 10), "ABCDEFG", strict=True):
        assert 2 ** (2 * k - 1) * 1e-6 == pytest.approx(road.gd_n0(name, "upper"), rel=1e-15)


# --------------------------------------------------------------------------- spectra


def test_spatial_psd_at_n0_and_slope():
    gd = road.gd_n0("B")
    assert float(road.spatial_psd(0.1, "B")) == pytest.approx(gd, rel=1e-15)
    n = np.geomspace(0.01, 10.0, 50)
    slope = np.polyfit(np.log(n), np.log(road.spatial_psd(n, "B")), 1)[0]
    assert slope == pytest.approx(-2.0, abs=1e-12)  # exact power law, float round-off only
    slope = np.polyfit(np.log(n), np.log(road.spatial_psd(n, "B", waviness=2.5)), 1)[0]
    assert slope == pytest.approx(-2.5, abs=1e-12)


def test_temporal_psd_definition():
    f = np.array([0.5, 2.0, 17.0])
    v = 25.0
    expected = road.gd_n0("E") * (f / v / 0.1) ** -2 / v
    np.testing.assert_allclose(road.temporal_psd(f, v, "E"), expected, rtol=1e-14)


@pytest.mark.parametrize("speed", [5.0, 30.0])
def test_temporal_psd_integrates_to_band_variance(speed):
    # integral over f in [n1 V, n2 V] of Gd(f/V)/V df = integral over n of Gd dn (f = n V).
    # quad to rtol 1e-10, in log f for a well-conditioned integrand
    n1, n2 = 0.05, 5.0

    def integrand(log_f):
        f = math.exp(log_f)
        return float(road.temporal_psd(f, speed, "C")) * f

    value, _ = integrate.quad(integrand, math.log(n1 * speed), math.log(n2 * speed),
                              epsrel=1e-12)
    closed = road.gd_n0("C") * 0.1**2 * (1 / n1 - 1 / n2)
    assert road.band_variance("C", n1, n2) == pytest.approx(closed, rel=1e-13)
    assert value == pytest.approx(closed, rel=1e-10)


@settings(max_examples=40, deadline=None, database=None)
@given(
    gd=st.floats(1e-7, 1e-2),
    w=st.floats(0.5, 3.5),
    n1=st.floats(0.005, 1.0),
    ratio=st.floats(1.01, 1e3),
)
def test_band_variance_equals_psd_integral(gd, w, n1, ratio):
    # property: the closed form equals the quadrature of Gd(n) for any waviness (w = 1
    # included via exprel); quad in log n converges to ~1e-12, tolerance 1e-9
    n2 = n1 * ratio
    value, _ = integrate.quad(
        lambda u: gd * (math.exp(u) / 0.1) ** -w * math.exp(u), math.log(n1), math.log(n2),
        epsrel=1e-12,
    )
    assert road.band_variance(gd, n1, n2, waviness=w) == pytest.approx(value, rel=1e-9)


def test_band_variance_waviness_one_is_logarithmic():
    assert road.band_variance(1e-4, 0.01, 1.0, waviness=1.0) == pytest.approx(
        1e-4 * 0.1 * math.log(100.0), rel=1e-14)


def test_velocity_and_acceleration_psd():
    f = np.array([0.3, 1.0, 12.0])
    v = 15.0
    g = road.temporal_psd(f, v, "D")
    # rtol 1e-13: the same product, rearranged
    np.testing.assert_allclose(road.velocity_psd(f, v, "D"), (2 * np.pi * f) ** 2 * g,
                               rtol=1e-13)
    np.testing.assert_allclose(road.acceleration_psd(f, v, "D"), (2 * np.pi * f) ** 4 * g,
                               rtol=1e-13)
    # w = 2: the velocity PSD is white, level (2 pi n0)^2 Gd(n0) V, also at f = 0
    level = (2 * np.pi * 0.1) ** 2 * 1024e-6 * v
    assert road.velocity_psd_level("D", v) == pytest.approx(level, rel=1e-14)
    np.testing.assert_allclose(road.velocity_psd([0.0, 1.0, 50.0], v, "D"), level, rtol=1e-13)
    assert road.acceleration_psd([0.0], v, "D")[0] == 0.0


def test_white_velocity_intensity_is_half_the_one_sided_level():
    # E[w(t)w(s)] = W delta: two-sided PSD W, one-sided 2 W = G_v (REFERENCES.md)
    v = 20.0
    w = road.white_velocity_intensity("A", v)
    assert w == pytest.approx(2 * np.pi**2 * 0.1**2 * 16e-6 * v, rel=1e-14)
    assert 2 * w == pytest.approx(road.velocity_psd_level("A", v), rel=1e-14)


# --------------------------------------------------------------------------- harmonic profile


@pytest.mark.parametrize("spacing", ["log", "linear"])
@pytest.mark.parametrize("waviness", [2.0, 1.0, 3.0])
def test_harmonic_components_carry_the_band_variance(spacing, waviness):
    band = (0.01, 10.0)
    n, amp = road.harmonic_components("C", band, 300, waviness=waviness, spacing=spacing)
    # sum of A_i^2 / 2 is exactly the band variance (each bin carries its own integral);
    # rtol 1e-12 for the summation of 300 terms
    assert np.sum(amp**2) / 2 == pytest.approx(
        road.band_variance("C", *band, waviness=waviness), rel=1e-12)
    edges = (np.geomspace if spacing == "log" else np.linspace)(*band, 301)
    assert np.all((n > edges[:-1]) & (n < edges[1:]))
    if waviness == 2.0:  # mean-value frequency of n^-2 on [a, b] is sqrt(a b)
        np.testing.assert_allclose(n, np.sqrt(edges[:-1] * edges[1:]), rtol=1e-12)


def test_harmonic_profile_ensemble_variance():
    # Ensemble of 250 seeds x 40 positions 500 m apart (>> the 1/n1 = 100 m correlation
    # length), each h(x) a sum of 1000 random-phase cosines none of which carries more than
    # 0.7 % of the variance, so the 10,000 samples are ~independent Gaussian: the sample
    # variance has relative std sqrt(2/10,000) = 1.4 %. Tolerance 5 % = 3.5 sigma.
    x = 500.0 * np.arange(40)
    samples = np.concatenate([road.harmonic_profile(x, "C", seed=s) for s in range(250)])
    expected = road.band_variance("C", 0.01, 10.0)
    assert np.mean(samples**2) == pytest.approx(expected, rel=0.05)


def test_harmonic_profile_welch_psd_matches_iso8608():
    # 3200 m sampled at 0.2 m (Nyquist 2.5 cycles/m), band 0.05-2 cycles/m, 2000 log-spaced
    # waves (>= 5 lines per Welch bin up to 2 cycles/m). Welch: Hann segments of 250 samples
    # (50 m, bin 0.02 cycles/m), 50 % overlap -> 127 segments, equivalent chi-square dof
    # nu = 2 * 127 / (1 + 2 * 0.167^2) ~ 240 (Hann 50 % overlap correlation 0.167,
    # Welch 1967), relative std sqrt(2/nu) = 9 % per bin for a Gaussian road (a harmonic
    # sum of fixed amplitudes spreads less). Per bin in 0.1-1 cycles/m: 30 % (> 3 sigma);
    # the median of the 46 ratios: 10 % (its std ~ 1.25 * 9 % / sqrt(23 independent) ~ 2.4 %).
    dx = 0.2
    x = np.arange(0.0, 3200.0, dx)
    h = road.harmonic_profile(x, "C", band=(0.05, 2.0), n_waves=2000, seed=7)
    n, psd = signal.welch(h, fs=1 / dx, nperseg=250)
    mid = (n >= 0.1) & (n <= 1.0)
    ratio = psd[mid] / road.spatial_psd(n[mid], "C")
    assert mid.sum() == 46
    np.testing.assert_allclose(ratio, 1.0, rtol=0.30)
    assert np.median(ratio) == pytest.approx(1.0, rel=0.10)


def test_harmonic_profile_reproducible_by_seed_and_chunked():
    x = np.linspace(0.0, 50.0, 3001)
    h1 = road.harmonic_profile(x, "B", seed=42)
    assert np.array_equal(h1, road.harmonic_profile(x, "B", seed=42))
    assert not np.allclose(h1, road.harmonic_profile(x, "B", seed=43))
    assert np.array_equal(h1, road.harmonic_profile(x, "B", seed=np.random.default_rng(42)))
    # chunking (2**22 // 1000 = 4194 rows of 1000 waves at a time) must not change values:
    # a longer x whose tail (samples 3000..6000) straddles a chunk edge gives the same
    # heights there; atol 1e-15 m allows a different BLAS summation order per block
    long_x = np.concatenate([np.zeros(3000), x])
    np.testing.assert_allclose(road.harmonic_profile(long_x, "B", seed=42)[3000:], h1,
                               rtol=0, atol=1e-15)
    grid = road.harmonic_profile(x[:3000].reshape(30, 100), "B", seed=42)
    assert grid.shape == (30, 100)
    np.testing.assert_allclose(grid.ravel(), h1[:3000], rtol=0, atol=1e-15)


# --------------------------------------------------------------------------- shaping filter


def test_shaping_filter_coefficients_closed_form():
    a, b = road.shaping_filter_coefficients(20.0, "C", cutoff_n=0.01)
    assert a == pytest.approx(2 * np.pi * 0.01 * 20.0, rel=1e-15)
    assert b == pytest.approx(np.pi * 0.1 * np.sqrt(2 * 256e-6 * 20.0), rel=1e-15)
    # 2 b^2 / (a^2 + (2 pi f)^2) (unit intensity: one-sided input PSD 2) is shaping_filter_psd
    f = np.array([0.0, 0.1, 1.0, 30.0])
    np.testing.assert_allclose(road.shaping_filter_psd(f, 20.0, "C"),
                               2 * b**2 / (a**2 + (2 * np.pi * f) ** 2), rtol=1e-13)
    # well above the cut-off it is the ISO 8608 w = 2 spectrum: (n_c V / f)^2 = 1e-4 at 20 Hz
    assert road.shaping_filter_psd(20.0, 20.0, "C") == pytest.approx(
        road.temporal_psd(20.0, 20.0, "C")[()], rel=2e-4)


def _filter_record(seed=11):
    # n_c = 0.05 cycles/m at 20 m/s: a = 2 pi [1/s], correlation time 0.16 s; 2000 s at 5 ms
    speed, nc, dt = 20.0, 0.05, 0.005
    t = np.arange(400_000) * dt
    return t, speed, nc, road.shaping_filter_profile(t, speed, "C", cutoff_n=nc, seed=seed)


def test_shaping_filter_profile_stationary_variance():
    # closed form b^2/(2a) = pi Gd n0^2/(2 n_c). The sample variance of an OU record of
    # length T has relative std sqrt(2/(a T)) = sqrt(2/(2 pi 2000)) = 1.3 %; tolerance 5 %
    # = 4 sigma. Started from the stationary law, so no transient to skip.
    t, speed, nc, z = _filter_record()
    a, b = road.shaping_filter_coefficients(speed, "C", cutoff_n=nc)
    closed = np.pi * 256e-6 * 0.1**2 / (2 * nc)
    assert b**2 / (2 * a) == pytest.approx(closed, rel=1e-14)
    assert np.mean(z**2) == pytest.approx(closed, rel=0.05)


def test_shaping_filter_profile_welch_psd():
    # Welch, Hann segments of 2048 samples (0.098 Hz bins), 50 % overlap: 389 segments,
    # nu ~ 2 * 389 / 1.056 ~ 740 dof, relative std sqrt(2/nu) = 5.2 % per bin; tolerance
    # 20 % (3.8 sigma) on each of the bins in 0.5-10 Hz. Aliasing of the sampled process
    # (fs = 200 Hz) adds sum_k 2 (f/(k fs))^2 < 0.9 % at 10 Hz; the median of the ratios
    # to 4 %.
    t, speed, nc, z = _filter_record()
    f, psd = signal.welch(z, fs=1 / (t[1] - t[0]), nperseg=2048)
    band = (f >= 0.5) & (f <= 10.0)
    expected = 256e-6 * 0.1**2 * speed / (f[band] ** 2 + (nc * speed) ** 2)
    ratio = psd[band] / expected
    np.testing.assert_allclose(ratio, 1.0, rtol=0.20)
    assert np.median(ratio) == pytest.approx(1.0, rel=0.04)


def test_shaping_filter_profile_reproducible_by_seed():
    t = np.arange(0.0, 5.0, 0.01)
    z = road.shaping_filter_profile(t, 10.0, "B", seed=5)
    assert np.array_equal(z, road.shaping_filter_profile(t, 10.0, "B", seed=5))
    assert not np.allclose(z, road.shaping_filter_profile(t, 10.0, "B", seed=6))


# --------------------------------------------------------------------------- front and rear


def test_front_rear_harmonic_is_the_same_road_delayed():
    speed, wheelbase, dt = 20.0, 1.4, 0.001  # delay 0.07 s = 70 samples
    t = np.arange(0.0, 3.0, dt)
    front, rear = road.front_rear_profiles(t, speed, wheelbase, "C", seed=3)
    assert np.array_equal(front, road.harmonic_profile(speed * t, "C", seed=3))
    assert np.array_equal(rear, road.harmonic_profile(speed * t - wheelbase, "C", seed=3))
    # positions V t_k - p and V t_{k-70} differ by float round-off (~1e-15 m); the slope of
    # a class C road is < 1 so the heights agree to ~1e-14 m
    np.testing.assert_allclose(rear[70:], front[:-70], rtol=0, atol=1e-12)


def test_front_rear_filter_integer_delay_is_exact():
    speed, wheelbase, dt = 20.0, 1.4, 0.001
    t = np.arange(0.0, 3.0, dt)
    front, rear = road.front_rear_profiles(t, speed, wheelbase, "C", method="filter", seed=3)
    assert front.shape == rear.shape == t.shape
    assert np.array_equal(rear[70:], front[:-70])
    again = road.front_rear_profiles(t, speed, wheelbase, "C", method="filter", seed=3)
    assert np.array_equal(again[0], front) and np.array_equal(again[1], rear)


def test_front_rear_filter_fractional_delay_interpolates():
    speed, wheelbase, dt = 20.0, 1.41, 0.001  # delay 70.5 samples
    t = np.arange(0.0, 3.0, dt)
    front, rear = road.front_rear_profiles(t, speed, wheelbase, "C", method="filter", seed=3)
    delay = wheelbase / speed
    inside = t - delay >= t[0]
    # the rear is the linear interpolation of the same record: rtol 1e-12 (two-point formula)
    np.testing.assert_allclose(rear[inside], np.interp(t[inside] - delay, t, front),
                               rtol=1e-12, atol=0)


# --------------------------------------------------------------------------- validation


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: road.temporal_psd(1.0, 0.0, "C"),
         r"forward speed V must be > 0 \[m/s\], got 0\.0"),
        (lambda: road.temporal_psd(1.0, float("nan"), "C"),
         r"forward speed V must be finite \[m/s\], got nan"),
        (lambda: road.white_velocity_intensity("C", -3.0),
         r"forward speed V must be > 0 \[m/s\], got -3\.0"),
        (lambda: road.spatial_psd(0.1, -1.0),
         r"road roughness Gd\(n0\) must be > 0 \[m\^3\], got -1\.0"),
        (lambda: road.spatial_psd(0.1, 0.0),
         r"road roughness Gd\(n0\) must be > 0 \[m\^3\], got 0\.0"),
        (lambda: road.gd_n0("I"),
         r"unknown ISO 8608 road class 'I'; valid: A, B, C, D, E, F, G, H"),
        (lambda: road.road_class(3),
         r"unknown ISO 8608 road class 3; valid: A, B, C, D, E, F, G, H"),
        (lambda: road.gd_n0("C", bound="max"),
         r"unknown road class bound 'max'; valid: 'lower', 'mean', 'upper'"),
        (lambda: road.gd_n0("A", bound="lower"),
         r"ISO 8608 road class A has no lower bound of Gd\(n0\) \[m\^3\]"),
        (lambda: road.gd_n0("H", bound="upper"),
         r"ISO 8608 road class H has no upper bound of Gd\(n0\) \[m\^3\]"),
        (lambda: road.band_variance("C", 1.0, 0.5),
         r"spatial frequency band must satisfy 0 < n1 < n2 \[cycles/m\], got n1=1\.0, n2=0\.5"),
        (lambda: road.band_variance("C", 0.5, 0.5),
         r"0 < n1 < n2 \[cycles/m\], got n1=0\.5, n2=0\.5"),
        (lambda: road.harmonic_profile([0.0], "C", band=(0.0, 1.0)),
         r"band lower spatial frequency n1 must be > 0 \[cycles/m\], got 0\.0"),
        (lambda: road.harmonic_profile([0.0], "C", band=(0.1,)),
         r"spatial frequency band must be a pair \(n1, n2\) \[cycles/m\]"),
        (lambda: road.harmonic_profile([0.0], "C", n_waves=0),
         r"number of waves n_waves must be an integer >= 1, got 0"),
        (lambda: road.harmonic_profile([], "C"), r"positions x must not be empty \[m\]"),
        (lambda: road.harmonic_profile([0.0], "C", spacing="cubic"),
         r"unknown spacing 'cubic'; valid: 'log', 'linear'"),
        (lambda: road.spatial_psd([0.0, 0.1], "C"),
         r"spatial frequency n must be > 0 \[cycles/m\], got min 0\.0"),
        (lambda: road.temporal_psd([-1.0], 10.0, "C"),
         r"frequency f must be > 0 \[Hz\], got min -1\.0"),
        (lambda: road.velocity_psd([0.0], 10.0, "C", waviness=3.0),
         r"frequency f must be > 0 \[Hz\] for the road velocity PSD with waviness w=3\.0"),
        (lambda: road.spatial_psd(0.1, "C", waviness=0.0),
         r"waviness w must be > 0 \[-\], got 0\.0"),
        (lambda: road.shaping_filter_coefficients(10.0, "C", cutoff_n=0.0),
         r"cut-off spatial frequency n_c must be > 0 \[cycles/m\], got 0\.0"),
        (lambda: road.shaping_filter_profile([0.0, 0.1, 0.3], 10.0, "C"),
         r"time grid t must be uniformly spaced \[s\]; steps range from 0\.1 to 0\.2"),
        (lambda: road.shaping_filter_profile([0.0], 10.0, "C"),
         r"time grid t must be 1-D with at least 2 samples \[s\], got shape \(1,\)"),
        (lambda: road.shaping_filter_profile([0.2, 0.1], 10.0, "C"),
         r"time grid t must be strictly increasing \[s\]"),
        (lambda: road.front_rear_profiles([0.0, 0.1], 10.0, -1.0, "C"),
         r"wheelbase p must be > 0 \[m\], got -1\.0"),
        (lambda: road.front_rear_profiles([0.0, 0.1], 10.0, 1.4, "C", method="fft"),
         r"unknown road profile method 'fft'; valid: 'harmonic', 'filter'"),
        (lambda: road.front_rear_profiles([np.nan], 10.0, 1.4, "C"),
         r"time t must be finite \[s\]"),
        (lambda: road.front_rear_profiles([0.0, 0.1, 0.3], 10.0, 1.4, "C", method="filter"),
         r"time grid t must be uniformly spaced"),
    ],
)
def test_bad_inputs_raise_input_error(call, match):
    with pytest.raises(InputError, match=match) as info:
        call()
    assert isinstance(info.value, ValueError)


# --------------------------------------------------------------------------- module hygiene


def test_docstring_examples_run():
    # motovert.road re-exports the two modules that hold the code (and its examples)
    results = [doctest.testmod(m, optionflags=doctest.NORMALIZE_WHITESPACE)
               for m in (iso8608, synthesis)]
    assert sum(r.attempted for r in results) > 10 and all(r.failed == 0 for r in results)


@pytest.mark.parametrize("module", [road, iso8608, synthesis], ids=lambda m: m.__name__)
def test_road_imports_neither_control_nor_matplotlib(module):
    # the road is the data layer: static check of its imports (robust to what other
    # motovert modules import)
    tree = ast.parse(Path(module.__file__).read_text())
    names = {alias.name.split(".")[0] for node in ast.walk(tree)
             if isinstance(node, ast.Import) for alias in node.names}
    names |= {node.module.split(".")[0] for node in ast.walk(tree)
              if isinstance(node, ast.ImportFrom) and node.module}
    assert not names & {"control", "matplotlib"}
    assert set(module.__all__) <= set(dir(module))


def test_exprel_against_50_digit_reference():
    # the band integral's (e^x - 1) / x, near 0 (where e^x - 1 cancels) and far from it,
    # against mpmath at 50 digits; 4 ulp: one expm1 and one division, each rounded
    import mpmath

    from motovert.excitation.iso8608 import _exprel

    mpmath.mp.dps = 50
    x = np.r_[0.0, 1e-300, -1e-20, 1e-12, -1e-8, 1e-3, 0.5, -3.0, 20.0, 700.0, -700.0,
              np.logspace(-17, 2, 60), -np.logspace(-17, 2, 60)]
    exact = [1.0 if v == 0 else float(mpmath.expm1(mpmath.mpf(v)) / mpmath.mpf(v)) for v in x]
    np.testing.assert_allclose(_exprel(x), exact, rtol=4 * np.finfo(float).eps, atol=0)
