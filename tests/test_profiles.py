"""Tests of motovert.profiles: road profiles and the inputs under each wheel.

References are closed forms derived in the comments (no external data): the (1 - cos)
bump's peak and area, the sweep's quadratic phase, the wheelbase delay p / V, and the
Taylor bound of a central difference.  Every tolerance is derived next to its test;
eps = 2.2e-16 is the float64 machine epsilon.
"""

import dataclasses
import doctest
import math
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motovert import profiles
from motovert.errors import InputError, MotovertError
from motovert.excitation import random_road, samples, shapes, spec, wheels
from motovert.profiles import (
    PROFILE_KINDS,
    CosineBump,
    Profile,
    Ramp,
    Samples,
    Sine,
    Step,
    Sweep,
    WheelInputs,
    profile_from_spec,
    wheel_inputs,
)

EPS = np.finfo(float).eps


def _samples():
    rng = np.random.default_rng(7)
    x = np.cumsum(rng.uniform(0.1, 0.5, 12))
    return Samples(x, rng.uniform(-0.02, 0.02, 12))


# --------------------------------------------------------------------------- the bump
BUMP = CosineBump(0.05, length=0.5, x0=1.0)


def test_bump_peak_is_h_at_the_middle():
    # r(x0 + L/2) = h/2 (1 - cos(pi)) = h.  The argument 2 pi s / L is pi up to a few
    # ulp and 1 - cos is flat there (error ~ (few eps)^2), so only the rounding of the
    # product remains: rel 4 eps.
    assert BUMP.height(1.25) == pytest.approx(0.05, rel=4 * EPS)
    # and it is the maximum: on a grid through x0 + L/2 the argmax is that point
    x = np.linspace(0.5, 2.0, 1501)           # step 1e-3 m, x[750] = 1.25
    assert x[np.argmax(BUMP.height(x))] == pytest.approx(1.25, abs=1e-12)
    assert BUMP.slope(1.25) == pytest.approx(0.0, abs=1e-15)


def test_bump_area_is_h_L_over_2():
    # int_0^L h/2 (1 - cos(2 pi s / L)) ds = h L / 2.  The trapezoid rule with N points
    # over one period integrates cos(2 pi s / L) exactly (a trigonometric polynomial of
    # degree < N), so only rounding remains: N additions of terms <= h dx, rel ~ N eps.
    n = 1001
    x = np.linspace(BUMP.x0, BUMP.x_end, n)
    area = np.trapezoid(BUMP.height(x), x)
    assert area == pytest.approx(0.05 * 0.5 / 2, rel=n * EPS)


def test_bump_is_zero_outside_and_continuous_at_the_ends():
    x = np.array([-5.0, 0.0, 0.999999, 1.5, 1.500001, 30.0])
    assert np.array_equal(BUMP.height(x), np.zeros_like(x))
    assert np.array_equal(BUMP.slope(x), np.zeros_like(x))
    # just inside the ends the height is ~ h/2 (k ds)^2 and the slope ~ h/2 k^2 ds:
    # both continuous (ds = 1e-9 m, k = 2 pi / L)
    k = 2 * math.pi / 0.5
    for x_in in (1.0 + 1e-9, 1.5 - 1e-9):
        assert abs(BUMP.height(x_in)) < 0.05 * k**2 * 1e-18
        assert abs(BUMP.slope(x_in)) < 0.05 * k**2 * 1e-9


def test_pothole_is_the_negative_bump():
    pothole = CosineBump(-0.05, length=0.5, x0=1.0)
    x = np.linspace(0.0, 2.0, 201)
    assert np.array_equal(pothole.height(x), -BUMP.height(x))
    assert np.array_equal(pothole.slope(x), -BUMP.slope(x))


@settings(max_examples=200, deadline=None)
@given(
    h=st.floats(1e-6, 10.0),
    length=st.floats(1e-3, 100.0),
    x0=st.floats(-100.0, 100.0),
    u=st.floats(-0.5, 1.5),
)
def test_bump_stays_within_zero_and_h(h, length, x0, u):
    # 0 <= 1 - cos <= 2 exactly in floating point, and 0.5 h * 2 = h exactly, so the
    # bound holds with no tolerance; u sweeps before, over and after the bump.
    x = np.array([x0 + u * length, x0, x0 + length / 2, x0 + length])
    r = CosineBump(h, length, x0).height(x)
    assert np.all((r >= 0) & (r <= h))
    assert np.all((-r >= -h) & (-r <= 0))            # the pothole -h likewise
    assert np.array_equal(CosineBump(-h, length, x0).height(x), -r)


# --------------------------------------------------------------------------- slope = dr/dx
def _sweep_m3(sweep):
    # r = A sin(phi), phi'' constant, phi''' = 0:
    # r''' = A (-3 phi' phi'' sin(phi) - phi'^3 cos(phi)) -> |r'''| <= A (3 w w2 + w^3)
    n_max = max(1 / sweep.wavelength_start, 1 / sweep.wavelength_end)
    w = 2 * math.pi * n_max
    w2 = 2 * math.pi * abs(1 / sweep.wavelength_end - 1 / sweep.wavelength_start) / sweep.length
    return sweep.amplitude * (3 * w * w2 + w**3)


SAMPLES = _samples()
SWEEP = Sweep(0.01, wavelength_start=10.0, wavelength_end=1.0, length=20.0, x0=1.0)

# (profile, bound M3 on |r'''| away from the breakpoints, breakpoints)
SMOOTH_CASES = {
    "bump": (BUMP, 0.05 / 2 * (2 * math.pi / 0.5) ** 3, [1.0, 1.5]),
    "pothole": (CosineBump(-0.03, 0.4, 0.2), 0.03 / 2 * (2 * math.pi / 0.4) ** 3, [0.2, 0.6]),
    "smoothed step": (Step(0.05, x0=1.0, rise_length=0.2), 0.05 / 2 * (math.pi / 0.2) ** 3,
                      [1.0, 1.2]),
    "sharp step": (Step(-0.04, x0=0.7), 0.0, [0.7]),
    "ramp": (Ramp(0.1, 2.0, x0=1.0), 0.0, [1.0, 3.0]),
    "sine": (Sine(0.01, 4.0, phase=0.3, x0=0.5), 0.01 * (2 * math.pi / 4.0) ** 3, [0.5]),
    "sweep": (SWEEP, _sweep_m3(SWEEP), [1.0, 21.0]),
    "samples": (SAMPLES, 0.0, list(SAMPLES.x)),
}


@pytest.mark.parametrize("name", list(SMOOTH_CASES))
def test_slope_is_the_central_difference_of_height(name):
    profile, m3, breaks = SMOOTH_CASES[name]
    d = 1e-5                                                  # difference step [m]
    x = np.linspace(-1.0, 23.0, 4801)
    x = x[np.min(np.abs(x[:, None] - np.array(breaks)[None, :]), axis=1) > 2 * d]
    fd = (profile.height(x + d) - profile.height(x - d)) / (2 * d)
    # Taylor: |fd - r'| <= d^2 / 6 max|r'''| (truncation).  Rounding: each height is
    # off by a few ulp of its size and of its argument's, |r| + |r'| |x| <= m0 + m1 * 23,
    # divided by 2 d: 8 eps (m0 + 23 m1) / d covers it.
    m0 = np.max(np.abs(profile.height(x)))
    m1 = np.max(np.abs(profile.slope(x)))
    tol = d**2 / 6 * m3 + 8 * EPS * (m0 + 23 * m1) / d
    assert np.max(np.abs(fd - profile.slope(x))) <= tol
    assert tol < 1e-3 * max(m1, 1e-3)                         # the test has teeth


def test_sharp_step_slope_is_zero_and_height_right_continuous():
    step = Step(0.05, x0=1.0)
    assert step.height([0.999, 1.0, 1.001]).tolist() == [0.0, 0.05, 0.05]
    assert np.array_equal(step.slope(np.linspace(-1, 3, 41)), np.zeros(41))
    assert step.x_end == 1.0


def test_smoothed_step_closed_forms():
    step = Step(0.05, x0=1.0, rise_length=0.2)
    # half-cosine: h/2 at mid-rise, peak slope h pi / (2 L_r) there, flat h after
    assert step.height(1.1) == pytest.approx(0.025, rel=4 * EPS)
    assert step.slope(1.1) == pytest.approx(0.05 * math.pi / 0.4, rel=4 * EPS)
    assert step.height([0.9, 1.2, 5.0]).tolist() == [0.0, 0.05, 0.05]
    assert step.x_end == pytest.approx(1.2)


def test_ramp_closed_forms_and_from_slope():
    ramp = Ramp(0.1, 2.0, x0=1.0)
    assert ramp.height([0.0, 1.0, 2.0, 3.0, 9.0]).tolist() == [0.0, 0.0, 0.05, 0.1, 0.1]
    assert ramp.slope([0.5, 1.0, 2.0, 3.0]).tolist() == [0.0, 0.05, 0.05, 0.0]
    assert ramp.slope_value == 0.05
    assert Ramp.from_slope(0.05, 2.0, x0=1.0) == ramp
    assert Ramp(-0.1, 2.0).height(5.0) == -0.1                 # downhill


def test_sine_starts_at_x0():
    road = Sine(0.01, 4.0, phase=math.pi / 2, x0=1.0)
    assert road.height([0.999, 1.0, 3.0]) == pytest.approx([0.0, 0.01, -0.01], abs=1e-17)
    assert road.x_end == math.inf


# --------------------------------------------------------------------------- the sweep
def test_sweep_spatial_frequency_is_linear_and_the_phase_its_integral():
    n0, n1, length, x0 = 1 / 10.0, 1 / 1.0, 20.0, 1.0
    x = np.linspace(x0 + 0.01, x0 + length - 0.01, 999)
    n = SWEEP.spatial_frequency(x)
    # n(s) = n0 + (n1 - n0) s / L: a straight line (rounding: a few eps of n1 = 1)
    assert n == pytest.approx(n0 + (n1 - n0) * (x - x0) / length, abs=8 * EPS)
    assert SWEEP.spatial_frequency(x0) == n0
    assert SWEEP.spatial_frequency(x0 + length - 1e-12) == pytest.approx(n1, abs=1e-12)
    # n is the derivative of the analytic phase / 2 pi.  The phase is quadratic in x,
    # so the central difference is exact but for rounding: 4 eps |phi|max / (2 d).
    d = 1e-3
    phi_max = 2 * math.pi * SWEEP.cycles
    fd = (SWEEP.phase(x + d) - SWEEP.phase(x - d)) / (2 * d) / (2 * math.pi)
    assert np.max(np.abs(fd - n)) <= 4 * EPS * phi_max / (2 * d)
    # and the phase's second difference is the constant 2 pi (n1 - n0) / L dx^2
    xs = np.linspace(x0, x0 + length, 201)
    dx = xs[1] - xs[0]
    second = np.diff(SWEEP.phase(xs), 2) / dx**2
    assert second == pytest.approx(2 * math.pi * (n1 - n0) / length, abs=16 * EPS * phi_max / dx**2)
    # the road is A sin(phi) on the sweep
    assert SWEEP.height(x) == pytest.approx(0.01 * np.sin(SWEEP.phase(x)), abs=0.01 * 4 * EPS)


def test_sweep_phase_and_ends():
    # phi(L) = 2 pi L (n0 + n1) / 2 = 2 pi N; with N = 11 the sweep ends at height 0
    assert SWEEP.cycles == pytest.approx(11.0, rel=EPS)
    assert SWEEP.phase([-3.0, 1.0, 21.0, 50.0]) == pytest.approx(
        [0.0, 0.0, 22 * math.pi, 22 * math.pi], rel=4 * EPS)
    assert SWEEP.height([0.5, 21.0, 30.0]).tolist() == [0.0, 0.0, 0.0]
    assert SWEEP.spatial_frequency([0.5, 21.0]).tolist() == [0.0, 0.0]
    assert SWEEP.x_end == 21.0


def test_sweep_temporal_frequency_is_linear_at_constant_speed():
    # at speed V the front wheel's phase is phi(V t): its frequency V n(V t) goes
    # linearly in time from V / lambda_start to V / lambda_end over L / V
    speed = 15.0
    t = np.linspace(1.0 / speed, 21.0 / speed, 401)[:-1]
    f = speed * SWEEP.spatial_frequency(speed * t)
    fit = np.polynomial.Polynomial.fit(t, f, 1).convert()
    assert fit.coef == pytest.approx([speed * (0.1 - 0.9 / 20.0), speed**2 * 0.9 / 20.0],
                                     rel=1e-12)
    assert f[0] == pytest.approx(speed / 10.0, rel=4 * EPS)


# --------------------------------------------------------------------------- samples
def test_samples_reproduce_a_linear_function_exactly():
    rng = np.random.default_rng(3)
    x = np.cumsum(rng.uniform(0.1, 1.0, 20))
    a, b = 0.013, -0.2
    road = Samples(x, a * x + b)
    q = rng.uniform(x[0], x[-1], 500)
    # interpolating a line gives the line; rounding: a few ulp of |b| + |a| x
    scale = abs(b) + abs(a) * x[-1]
    assert road.height(q) == pytest.approx(a * q + b, abs=8 * EPS * scale)
    # slope (h[i+1] - h[i]) / dx: rounding 2 ulp of h over the smallest step dh = a dx
    dh_min = a * np.min(np.diff(x))
    assert road.slope(q) == pytest.approx(a, rel=4 * EPS * scale / dh_min)


def test_samples_hold_their_ends_and_slope_is_piecewise_constant():
    road = Samples([0.0, 1.0, 3.0], [0.01, 0.03, 0.0])
    assert road.height([-2.0, 0.0, 3.0, 7.0]).tolist() == [0.01, 0.01, 0.0, 0.0]
    assert road.slope([-2.0, 0.0, 0.5, 1.0, 2.9, 3.0, 7.0]) == pytest.approx(
        [0.0, 0.02, 0.02, -0.015, -0.015, 0.0, 0.0], rel=4 * EPS)
    assert road.x_end == 3.0


def test_samples_are_immutable_copies():
    x, h = np.array([0.0, 1.0]), np.array([0.0, 0.1])
    road = Samples(x, h)
    x[1] = 5.0
    assert road.x[1] == 1.0
    with pytest.raises(ValueError, match="read-only"):
        road.h[0] = 1.0
    assert road == Samples([0.0, 1.0], [0.0, 0.1]) != Samples([0.0, 1.0], [0.0, 0.2])


def test_csv_round_trip_is_exact(tmp_path):
    path = tmp_path / "road.csv"
    SAMPLES.to_csv(path)
    assert path.read_text().splitlines()[0] == "x [m],h [m]"
    assert Samples.from_csv(path) == SAMPLES                   # repr floats: bit-exact


def test_csv_reader_accepts_header_comments_and_white_space(tmp_path):
    path = tmp_path / "road.txt"
    path.write_text("distance height\n# measured 2024\n\n0.0 0.0\n0.5   0.01\n1.0\t0.0\n")
    road = Samples.from_csv(path)
    assert road.x.tolist() == [0.0, 0.5, 1.0]
    assert road.h.tolist() == [0.0, 0.01, 0.0]
    assert profile_from_spec("file", path=str(path)) == road


BAD_FILES = {
    "one column": ("0.0\n1.0\n", r"line 1: expected 2 columns \(x \[m\], h \[m\]\), got 1: '0.0'"),
    "three columns": ("x,h\n0,0,1\n", r"line 2: expected 2 columns \(x \[m\], h \[m\]\), got 3"),
    "not a number": ("x,h\n0,0\n1,abc\n", r"line 3: h is not a number, got 'abc'"),
    "NaN": ("0,0\nnan,0.1\n", r"line 2: x must be finite \[m\], got 'nan'"),
    "NaN height": ("0,0\n1,NaN\n", r"line 2: h must be finite \[m\], got 'NaN'"),
    "not increasing": ("0,0\n1,0\n\n1,0.1\n",
                       r"line 4: x must increase strictly \[m\], got x = 1.0 after x = 1.0 "
                       r"\(line 2\)"),
    "second header": ("x,h\nx,h\n", r"line 2: x is not a number, got 'x'"),
    "one point": ("x,h\n0,0\n", r"must hold at least 2 points \(x \[m\], h \[m\]\), got 1"),
    "empty": ("", r"must hold at least 2 points \(x \[m\], h \[m\]\), got 0"),
}


@pytest.mark.parametrize("name", list(BAD_FILES))
def test_bad_csv_names_file_and_line(tmp_path, name):
    text, message = BAD_FILES[name]
    path = tmp_path / "bad.csv"
    path.write_text(text)
    where = re.escape(f"road profile file '{path}'")
    with pytest.raises(InputError, match=where + ".*" + message):
        Samples.from_csv(path)


def test_missing_csv(tmp_path):
    path = tmp_path / "nowhere.csv"
    with pytest.raises(InputError, match=re.escape(f"cannot read road profile file '{path}'")):
        Samples.from_csv(path)


# --------------------------------------------------------------------------- wheel inputs
def test_rear_wheel_meets_the_bump_wheelbase_over_speed_later():
    speed, wheelbase = 10.0, 1.5
    t = np.linspace(0.0, 1.0, 1001)      # dt = 1 ms; both peaks fall on grid points
    out = wheel_inputs(BUMP, t, speed, wheelbase)
    assert isinstance(out, WheelInputs)
    # the front peak is at (x0 + L/2) / V = 0.125 s, the rear one p / V = 0.15 s later;
    # the neighbouring samples are lower by h/2 (k V dt)^2 / 2 ~ 4e-4 m >> rounding, so
    # argmax picks the grid points exactly (to the grid's rounding, 1e-15 s)
    t_front = t[np.argmax(out.road_front)]
    t_rear = t[np.argmax(out.road_rear)]
    assert t_front == pytest.approx(0.125, abs=1e-12)
    assert t_rear - t_front == pytest.approx(wheelbase / speed, abs=1e-12)
    assert out.delay == wheelbase / speed
    # the whole rear signal is the front one delayed by p / V: r(V t - p) vs
    # r(V (t - p/V)); the arguments differ by rounding (~eps * 10 m), times |r'| <= 0.32
    delayed = wheel_inputs(BUMP, t - wheelbase / speed, speed, wheelbase).road_front
    assert out.road_rear == pytest.approx(delayed, abs=0.32 * 16 * EPS * 10)


@pytest.mark.parametrize("name", list(SMOOTH_CASES))
def test_road_velocities_are_speed_times_slope(name):
    profile = SMOOTH_CASES[name][0]
    speed, wheelbase = 12.0, 1.4
    t = np.linspace(-0.5, 2.5, 301)
    out = wheel_inputs(profile, t, speed, wheelbase)
    assert np.array_equal(out.road_front, profile.height(speed * t))
    assert np.array_equal(out.road_rear, profile.height(speed * t - wheelbase))
    assert np.array_equal(out.road_front_vel, speed * profile.slope(speed * t))
    assert np.array_equal(out.road_rear_vel, speed * profile.slope(speed * t - wheelbase))
    assert (out.speed, out.wheelbase) == (speed, wheelbase)


def test_bump_velocity_is_the_time_derivative_of_the_height():
    # an independent check in time: central difference of r(V t) with step dt.
    # Truncation (V dt)^2 / 6 * V max|r'''| with max|r'''| = h k^3 / 2; keep away from
    # the curvature jumps at the bump's ends (t = 0.1 and 0.15 s at V = 10 m/s).
    speed, dt = 10.0, 1e-6
    t = np.linspace(0.101, 0.149, 97)
    r = lambda tt: wheel_inputs(BUMP, tt, speed, 1.0).road_front  # noqa: E731
    fd = (r(t + dt) - r(t - dt)) / (2 * dt)
    m3 = 0.05 / 2 * (2 * math.pi / 0.5) ** 3
    tol = (speed * dt) ** 2 / 6 * speed * m3 + 8 * EPS * 0.05 / dt
    assert np.max(np.abs(fd - wheel_inputs(BUMP, t, speed, 1.0).road_front_vel)) <= tol


# --------------------------------------------------------------------------- the factory
def test_factory_builds_each_kind_and_to_dict_round_trips():
    built = {
        "step": profile_from_spec("step", height=0.05, rise_length=0.1),
        "ramp": profile_from_spec("ramp", height=0.1, length=2.0, x0=1.0),
        "bump": profile_from_spec("bump", height=0.05, length=0.5, x0=1.0),
        "sine": profile_from_spec("sine", amplitude=0.01, wavelength=4.0),
        "sweep": profile_from_spec("sweep", amplitude=0.01, wavelength_start=10.0,
                                   wavelength_end=1.0, length=20.0, x0=1.0),
    }
    assert built["bump"] == BUMP and built["sweep"] == SWEEP
    assert profile_from_spec("ramp", slope_value=0.05, length=2.0, x0=1.0) == built["ramp"]
    for kind, profile in built.items():
        assert profile.to_dict()["kind"] == kind
        assert profile_from_spec(**profile.to_dict()) == profile
        assert eval(repr(profile), vars(profiles)) == profile
    assert set(PROFILE_KINDS) == {"step", "ramp", "bump", "sine", "sweep", "file"}
    assert SAMPLES.to_dict() == {"kind": "samples", "x": SAMPLES.x.tolist(),
                                 "h": SAMPLES.h.tolist()}


def test_factory_reads_numbers_from_strings():
    assert profile_from_spec("bump", height="0.05", length=" 0.5 ", x0="1") == BUMP
    with pytest.raises(InputError, match=r"bump height h must be a real number \[m\], got 'abc'"):
        profile_from_spec("bump", height="abc", length=0.5)


FACTORY_ERRORS = [
    (("hill",), {}, r"unknown road profile kind 'hill'; valid: 'step', 'ramp', 'bump', "
                    r"'sine', 'sweep', 'file'"),
    (("bump",), {"height": 0.05},
     r"road profile 'bump' needs keyword 'length'; it takes: height, length, x0"),
    (("bump",), {"height": 0.05, "length": 0.5, "depth": 0.1},
     r"road profile 'bump' has no keyword 'depth'; it takes: height, length, x0"),
    (("file",), {}, r"road profile 'file' needs keyword 'path'"),
    (("ramp",), {"length": 2.0},
     r"road profile 'ramp' needs keyword 'height' or 'slope_value' \(one of them, not both\)"),
    (("ramp",), {"length": 2.0, "height": 0.1, "slope_value": 0.05},
     r"road profile 'ramp' needs keyword 'height' or 'slope_value' \(one of them, not both\)"),
]


@pytest.mark.parametrize(("args", "kwargs", "message"), FACTORY_ERRORS)
def test_factory_errors(args, kwargs, message):
    with pytest.raises(InputError, match=message):
        profile_from_spec(*args, **kwargs)


# --------------------------------------------------------------------------- bad inputs
BUMP_AT = CosineBump(0.05, 0.5)
BAD_INPUTS = {
    "bump length": (lambda: CosineBump(0.05, -1.0), r"bump length L must be > 0 \[m\], got -1\.0"),
    "bump zero height": (lambda: CosineBump(0.0, 1.0),
                         r"bump height h must be nonzero \[m\] \(negative for a pothole\), "
                         r"got 0\.0"),
    "bump NaN height": (lambda: CosineBump(math.nan, 1.0),
                        r"bump height h must be finite \[m\], got nan"),
    "bump start": (lambda: CosineBump(0.05, 1.0, x0=math.inf),
                   r"bump start x0 must be finite \[m\], got inf"),
    "step height": (lambda: Step(0), r"step height h must be nonzero \[m\]"),
    "step rise": (lambda: Step(0.05, rise_length=-0.1),
                  r"step rise length L_r must be >= 0 \[m\], got -0\.1"),
    "ramp length": (lambda: Ramp(0.1, 0.0), r"ramp length L must be > 0 \[m\], got 0\.0"),
    "ramp slope": (lambda: Ramp.from_slope(0.0, 1.0),
                   r"ramp slope slope_value must be nonzero \[-\]"),
    "sine amplitude": (lambda: Sine(-0.01, 4.0), r"sine amplitude A must be > 0 \[m\], got -0\.01"),
    "sine wavelength": (lambda: Sine(0.01, 0.0),
                        r"sine wavelength lambda must be > 0 \[m\], got 0\.0"),
    "sine phase": (lambda: Sine(0.01, 1.0, phase="a"),
                   r"sine phase phi must be a real number \[rad\], got 'a'"),
    "sweep start wavelength": (lambda: Sweep(0.01, 0.0, 1.0, 10.0),
                               r"sweep start wavelength lambda_start must be > 0 \[m\], got 0\.0"),
    "sweep end wavelength": (lambda: Sweep(0.01, 1.0, -2.0, 10.0),
                             r"sweep end wavelength lambda_end must be > 0 \[m\], got -2\.0"),
    "sweep length": (lambda: Sweep(0.01, 1.0, 2.0, 0.0),
                     r"sweep length L must be > 0 \[m\], got 0\.0"),
    "samples lengths": (lambda: Samples([0, 1, 2], [0, 1]),
                        r"Samples x and h must have the same length, got 3 distances and 2"),
    "samples one point": (lambda: Samples([0.0], [0.0]), r"Samples need at least 2 points"),
    "samples increasing": (lambda: Samples([0, 1, 1], [0, 0, 0]),
                           r"Samples x must increase strictly \[m\]; x\[2\] = 1\.0 follows "
                           r"x\[1\] = 1\.0"),
    "samples NaN": (lambda: Samples([0, 1], [0, math.nan]),
                    r"Samples h must be finite \[m\]; h\[1\] = nan"),
    "samples 2-D": (lambda: Samples([[0, 1]], [[0, 1]]),
                    r"Samples x must be a 1-D array of distances \[m\], got shape \(1, 2\)"),
    "distance NaN": (lambda: BUMP_AT.height([0.0, math.nan]),
                     r"distance x must be finite \[m\], got NaN or inf"),
    "distance text": (lambda: BUMP_AT.slope("far"), r"distance x must be real numbers \[m\]"),
    "zero speed": (lambda: wheel_inputs(BUMP_AT, [0.0, 1.0], 0.0, 1.5),
                   r"forward speed V must be > 0 \[m/s\], got 0\.0: the road input of a "
                   r"standing bike is undefined"),
    "negative speed": (lambda: wheel_inputs(BUMP_AT, [0.0, 1.0], -3.0, 1.5),
                       r"forward speed V must be > 0 \[m/s\], got -3\.0: the bike rides forwards"),
    "wheelbase": (lambda: wheel_inputs(BUMP_AT, [0.0, 1.0], 10.0, 0.0),
                  r"wheelbase p must be > 0 \[m\], got 0\.0"),
    "time decreasing": (lambda: wheel_inputs(BUMP_AT, [0.0, 0.5, 0.4], 10.0, 1.5),
                        r"time t must be non-decreasing \[s\]; t\[2\] = 0\.4 < t\[1\] = 0\.5"),
    "time NaN": (lambda: wheel_inputs(BUMP_AT, [0.0, math.nan], 10.0, 1.5),
                 r"time t must be finite \[s\]; t\[1\] = nan"),
    "time scalar": (lambda: wheel_inputs(BUMP_AT, 0.5, 10.0, 1.5),
                    r"time t must be a non-empty 1-D array \[s\], got shape \(\)"),
    "not a profile": (lambda: wheel_inputs(lambda x: x, [0.0], 10.0, 1.5),
                      r"profile must be a road profile \(one of Step, Ramp, CosineBump, Sine, "
                      r"Sweep, Samples\)"),
}


@pytest.mark.parametrize("name", list(BAD_INPUTS))
def test_bad_input_raises_a_physics_message(name):
    call, message = BAD_INPUTS[name]
    with pytest.raises(InputError, match=message) as info:
        call()
    assert isinstance(info.value, (MotovertError, ValueError))


# --------------------------------------------------------------------------- interface
def test_height_and_slope_are_vectorised_and_scalar_in_scalar_out():
    x = np.linspace(0.0, 2.0, 12).reshape(3, 4)
    for profile, _, _ in SMOOTH_CASES.values():
        assert isinstance(profile, Profile)
        assert profile.height(x).shape == profile.slope(x).shape == (3, 4)
        assert isinstance(profile.height(1.2), float)
        assert isinstance(profile.slope(np.float64(1.2)), float)


def test_profiles_are_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        BUMP.h = 1.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        SWEEP.length = 1.0


@pytest.mark.parametrize("module", [shapes, samples, wheels, spec, random_road],
                         ids=lambda m: m.__name__)
def test_docstring_examples_run(module):
    # motovert.profiles re-exports these modules, which hold the code and its examples
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0 and result.failed == 0


# --------------------------------------------------------------------------- temporal content
V_TEST = 12.5  # [m/s]: every expected value below is a closed form in V


@pytest.mark.parametrize(("road", "expected", "feature"), [
    (Sine(0.01, wavelength=4.0), V_TEST / 4.0, "wavelength 4 m"),
    (Sweep(0.01, wavelength_start=8.0, wavelength_end=2.0, length=50.0), V_TEST / 2.0,
     "shortest wavelength 2 m"),
    (CosineBump(0.05, length=0.5), V_TEST / 0.5, "bump of length 0.5 m"),
    (Step(0.05, rise_length=0.2), V_TEST / 0.4, "rise over 0.2 m"),
    (Step(0.05), 0.0, "sharp step"),
    (Ramp(0.1, length=2.0), V_TEST / 2.0, "ramp of length 2 m"),
    (Samples([0.0, 0.1, 0.3, 0.4], [0.0, 0.01, 0.0, 0.02]), V_TEST / 0.2,
     "point spacing (0.1 m)"),  # median spacing 0.1 m: the data's Nyquist V / (2 dx)
    (Samples([0.0, 1.0], [0.02, 0.02]), 0.0, "flat"),
])
def test_each_profile_names_its_fastest_content(road, expected, feature):
    from motovert.simulate import road_frequency

    f, what = road.temporal_content(V_TEST)
    assert f == pytest.approx(expected, rel=1e-15) and feature in what
    assert road.max_temporal_frequency(V_TEST) == f
    assert road_frequency(road, V_TEST) == (f, what)


def test_random_road_content_is_its_fastest_wave_and_own_kinds_keep_working():
    from motovert.simulate import RandomRoad, road_frequency

    road = RandomRoad("C", seed=1, band=(0.01, 4.0), n_waves=50)
    n_max = float(np.max(road.spatial_frequencies))
    assert n_max < 4.0  # the bin's frequency, inside the band
    assert road.max_temporal_frequency(V_TEST) == pytest.approx(n_max * V_TEST, rel=1e-15)

    class Washboard(Step):  # a road of its own kind that gives only the frequency [Hz]
        def max_temporal_frequency(self, speed):
            return speed / 0.05

    assert road_frequency(Washboard(0.01), V_TEST) == (V_TEST / 0.05, "the Washboard road")
