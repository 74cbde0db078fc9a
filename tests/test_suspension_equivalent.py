"""Gaussian equivalent linearisation of suspension hardware, against independent references.

* the closed-form Gaussian expectations against adaptive quadrature (scipy ``quad``);
* a linear curve gives its own slope (the expectation telescopes);
* the converged damping is the fixed point ``E[F(v) v] / sigma_v^2`` with sigma_v from
  the quarter car's transfer function written out here and integrated on its own grid;
* the equivalent-linear ride RMS against the RMS of long nonlinear random-road
  simulations of the same quarter car with the curve itself.
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from motovert import road as iso8608
from motovert.models import get_model
from motovert.models.parameters import ParameterSet
from motovert.ride import ride_response
from motovert.simulate import RandomRoad, simulate_linear, simulate_nonlinear
from motovert.suspension.curves import Curve
from motovert.suspension.equivalent import (
    equivalent_linearisation,
    equivalent_sweep,
    gaussian_equivalent,
    gaussian_mean,
    mean_compression,
    spring_curve,
)

# rebound 4000 N s/m, compression 1500 N s/m up to a knee at 0.3 m/s, then digressive
ASYM_V = [-1.5, -0.3, 0.0, 0.3, 1.5]
ASYM_F = [-800.0, -450.0, 0.0, 1200.0, 2400.0]
QC = """
m_s = 118.0
m_u = 22.0
k_s = 24000.0
k_t = 190000.0
"""


def _qc(extra):
    return ParameterSet.from_toml(get_model("quarter_car").schema, QC + extra)


def _damper(v, f):
    return f"[curves.damper_rear]\nvelocity = {v}\nforce = {f}\n"


@pytest.mark.parametrize("sigma", [0.01, 0.2, 3.0])
def test_closed_form_expectations_match_quadrature(sigma):
    curve = Curve("damper", ASYM_V, ASYM_F)

    def pdf(v):
        return math.exp(-0.5 * (v / sigma) ** 2) / (sigma * math.sqrt(2 * math.pi))

    # quad on each segment (the integrand's kinks as break points), to 1e-12
    points = [-np.inf, *ASYM_V, np.inf]
    power = sum(quad(lambda v: curve(v) * v * pdf(v), a, b, epsabs=0, epsrel=1e-12)[0]
                for a, b in zip(points[:-1], points[1:], strict=True))
    mean = sum(quad(lambda v: curve(v) * pdf(v), a, b, epsabs=0, epsrel=1e-12)[0]
               for a, b in zip(points[:-1], points[1:], strict=True))
    # 1e-9: quad's tolerance on each piece plus the erfc round-off
    assert gaussian_equivalent(curve, sigma) == pytest.approx(power / sigma**2, rel=1e-9)
    assert gaussian_mean(curve, sigma) == pytest.approx(mean, rel=1e-9, abs=1e-9)


@pytest.mark.parametrize("x", [[-1.0, 1.0], [-2.0, -0.3, 0.0, 0.05, 0.7], [0.0, 0.4],
                               [-0.4, -0.1, 0.0]])
@pytest.mark.parametrize("sigma", [1e-3, 0.25, 40.0])
def test_a_linear_curve_is_its_own_equivalent(x, sigma):
    c = 1234.5
    curve = Curve("damper", x, [c * v for v in x])
    # the segment terms telescope to c; fsum leaves a few ulps of erfc's round-off
    assert gaussian_equivalent(curve, sigma) == pytest.approx(c, rel=1e-14)
    assert gaussian_mean(curve, sigma) == pytest.approx(0.0, abs=1e-12 * c * sigma)


def test_linear_hardware_returns_the_linear_coefficients():
    pset = _qc(_damper([-1.0, 0.0, 2.0], [-1800.0, 0.0, 3600.0])
               + "[curves.spring_rear]\ndeflection = [-0.1, 0.1]\nforce = [-2400.0, 2400.0]\n")
    result = equivalent_linearisation("quarter_car", pset, road_class="D", speed=25.0)
    assert result.coefficients["c_s"] == pytest.approx(1800.0, rel=1e-13)
    assert result.coefficients["k_s"] == pytest.approx(24000.0, rel=1e-13)
    assert result.iterations == 1
    assert result.rms["rear"]["mean_compression"] == pytest.approx(0.0, abs=1e-15)


def _travel_velocity_rms(m_s, m_u, k, c, k_t, gd, V):
    """sigma_v of the quarter car's suspension rate on an ISO road (w = 2), written out:
    m_s s^2 Zs = -(c s + k)(Zs - Zu), m_u s^2 Zu = (c s + k)(Zs - Zu) - k_t (Zu - R),
    road PSD G(f) = Gd(n0) n0^2 V / f^2, integrated on a fine log grid."""
    f = np.geomspace(1e-3, 1e4, 400_001)
    s = 2j * np.pi * f
    z = c * s + k
    a11, a12 = m_s * s**2 + z, -z
    a21, a22 = -z, m_u * s**2 + z + k_t
    det = a11 * a22 - a12 * a21
    Zs, Zu = -a12 * k_t / det, a11 * k_t / det       # per unit road displacement
    H = s * (Zs - Zu)
    G = gd * iso8608.N0**2 * V / f**2
    return math.sqrt(np.trapezoid(np.abs(H) ** 2 * G, f))


def test_converged_damping_is_the_fixed_point_of_the_gaussian_rule():
    pset = _qc(_damper(ASYM_V, ASYM_F))
    V = 15.0
    result = equivalent_linearisation("quarter_car", pset, road_class="C", speed=V)
    c = result.coefficients["c_s"]
    sigma = _travel_velocity_rms(118.0, 22.0, 24000.0, c, 190000.0, iso8608.gd_n0("C"), V)
    # the fine grid's trapezoid rule: 1e-5
    assert result.rms["rear"]["velocity"] == pytest.approx(sigma, rel=1e-5)
    curve = pset.hardware.corners["rear"].damper
    # converged to tol 1e-8, and sigma known to 1e-5 moves c_eq by less than 1e-5
    assert c == pytest.approx(gaussian_equivalent(curve, sigma), rel=1e-5)
    assert c < curve.tangent()  # the digressive knee at 1.8 sigma softens it
    assert len(result.history) == result.iterations > 1
    assert result.history[-1]["change"] <= 1e-8


def test_equivalent_ride_rms_agrees_with_long_nonlinear_simulations():
    """Quarter car with an asymmetric digressive damper (rebound 2.7 x compression) on
    ISO road C at 15 m/s: 3 seeds x 16 s of nonlinear simulation (the first second of
    each dropped as transient), 45 s of motion in all.

    The road is synthesised over 0.01-3 cycles/m (0.15-45 Hz at the wheel) so that a
    2 ms step resolves it; the spectral reference is integrated over the same band from
    the equivalent-linear model's PSDs.  The sampling error of 60 s of motion is measured
    by simulating the equivalent *linear* model on the same roads: it must match the
    spectral RMS within 2.5 %.  What remains is the Gaussian closure's own error, which
    the tolerances bound: the body acceleration (what comfort depends on) within 3 %,
    the tyre load within 4 %, the damper velocity within 10 % (the true velocity is not
    Gaussian: skewed by the asymmetric damper, which the closure ignores) and the
    travel's standard deviation within 20 %.  The mean state: the packing-down mu (the
    spring's mean force balancing E[D(v)], here mu = E[D(v)]/k) within 10 % and the RMS
    travel from the static position sqrt(mu^2 + sigma^2) within 10 % (measured: acc_s
    2.3 %, tyre load 0.1 %, damper velocity 4.8 %, travel sigma 10 %, mu 4.7 %, travel
    from static 6.6 %; sigma alone, without the mean, would miss the latter by 48 %).
    The mean of 45 s of travel carries a sampling error of a few per cent of mu (sigma
    over the root of the ~500 independent samples a 1-2 Hz travel gives): 10 % leaves
    that and the closure's 5 %.
    """
    model = get_model("quarter_car")
    pset = _qc(_damper(ASYM_V, ASYM_F))
    V, cls, band = 15.0, "C", (0.01, 3.0)
    eq = equivalent_linearisation(model, pset, road_class=cls, speed=V)
    ride = ride_response(model, eq.params, road_class=cls, speed=V)
    f = ride.freq_hz
    inside = (f >= band[0] * V) & (f <= band[1] * V)

    def band_rms(psd):
        return math.sqrt(np.trapezoid(psd[inside], f[inside]))

    want = {"acc_s": band_rms(ride.psd["acc_s"]), "travel": band_rms(ride.psd["travel"]),
            "tire_force": band_rms(ride.psd["tire_force"]),
            "velocity": band_rms((2 * np.pi * f) ** 2 * ride.psd["travel"])}
    nonlinear, linear, packing = [], [], []
    for seed in range(3):
        road = RandomRoad(cls, seed=seed, band=band)
        runs = [simulate_nonlinear(model, pset, road=road, speed=V, duration=16.0, dt=2e-3,
                                   unilateral=False),
                simulate_linear(model, eq.params, road=road, speed=V, duration=16.0, dt=2e-3)]
        for res, store in zip(runs, (nonlinear, linear), strict=True):
            keep = res.t >= 1.0
            vel = res.states["z_s_dot"] - res.states["z_u_dot"]
            store.append({"acc_s": np.std(res["acc_s"][keep]),
                          "travel": np.std(res["travel"][keep]),
                          "tire_force": np.std(res["tire_force"][keep]),
                          "velocity": np.std(vel[keep])})
        travel = runs[0]["travel"][runs[0].t >= 1.0]
        packing.append((-np.mean(travel), np.mean(travel ** 2)))

    def mean(rows, key):
        return math.sqrt(np.mean([r[key] ** 2 for r in rows]))

    for key in want:
        assert mean(linear, key) == pytest.approx(want[key], rel=0.025), key
    tolerance = {"acc_s": 0.03, "tire_force": 0.04, "velocity": 0.10, "travel": 0.20}
    for key, tol in tolerance.items():
        assert mean(nonlinear, key) == pytest.approx(want[key], rel=tol), key
    rear = eq.rms["rear"]
    assert np.mean([p[0] for p in packing]) == pytest.approx(rear["mean_compression"], rel=0.1)
    assert rear["rms_from_static"] == pytest.approx(
        math.hypot(rear["mean_compression"], rear["deflection"]), rel=1e-15)
    assert math.sqrt(np.mean([p[1] for p in packing])) == pytest.approx(
        rear["rms_from_static"], rel=0.1)


# a progressive spring (24 kN/m, rising to 50 kN/m past 8 mm) and a bump stop at 15 mm
PROGRESSIVE = ("[curves.spring_rear]\ndeflection = [-0.05, 0.0, 0.008, 0.05]\n"
               "force = [-1000.0, 0.0, 192.0, 2292.0]\n"
               "[bump_stops.rear]\nclearance = 0.015\nk = 200000.0\n")


def _quad_gaussian(fn, mean, sigma, points):
    """E[fn(x)] for x ~ N(mean, sigma^2) by quad on each piece between the kinks."""
    def pdf(x):
        return math.exp(-0.5 * ((x - mean) / sigma) ** 2) / (sigma * math.sqrt(2 * math.pi))

    edges = [-np.inf, *points, np.inf]
    return sum(quad(lambda x: fn(x) * pdf(x), a, b, epsabs=0, epsrel=1e-12)[0]
               for a, b in zip(edges[:-1], edges[1:], strict=True))


@pytest.mark.parametrize("mean, sigma", [(0.004, 0.003), (-0.02, 0.01), (0.03, 0.002)])
def test_expectations_about_a_mean_match_quadrature(mean, sigma):
    corner = _qc("c_s = 1800.0\n" + PROGRESSIVE).hardware.corners["rear"]
    total = spring_curve(corner, 0.0)
    points = [-0.05, 0.0, 0.008, 0.015, 0.05]

    def force(d):
        return corner.spring(d) + corner.stop.force(d)

    k_eq = _quad_gaussian(lambda d: force(d) * (d - mean), mean, sigma, points) / sigma**2
    slope = _quad_gaussian(lambda d: (force(d + 1e-7) - force(d - 1e-7)) / 2e-7, mean,
                           sigma, points)
    # 1e-9: quad's tolerance on each piece plus erfc's round-off
    assert gaussian_equivalent(total, sigma, mean) == pytest.approx(k_eq, rel=1e-9)
    # Stein's lemma: the equivalent stiffness about the mean is the mean slope (the
    # central difference is exact on the pieces; 1e-6 for the kinks it straddles)
    assert gaussian_equivalent(total, sigma, mean) == pytest.approx(slope, rel=1e-6)
    assert gaussian_mean(total, sigma, mean) == pytest.approx(
        _quad_gaussian(force, mean, sigma, points), rel=1e-9)


def test_mean_compression_carries_the_damper_mean_force():
    corner = _qc("c_s = 1800.0\n" + PROGRESSIVE).hardware.corners["rear"]
    total = spring_curve(corner, 0.0)
    sigma, target = 0.0045, 161.76
    mu = mean_compression(total, sigma, target)
    # the balance, by quadrature of the spring and stop as read (1e-9 of the force)
    mean_force = _quad_gaussian(lambda d: corner.spring(d) + corner.stop.force(d), mu, sigma,
                                [-0.05, 0.0, 0.008, 0.015, 0.05])
    assert mean_force == pytest.approx(target, rel=1e-9)
    # a linear spring: mu = E[D] / k exactly
    assert mean_compression(Curve("spring", [-1.0, 0.0, 1.0], [-24000.0, 0.0, 24000.0]),
                            sigma, target) == pytest.approx(target / 24000.0, rel=1e-12)
    assert mean_compression(total, sigma, 0.0) < 0.0  # stiffer in compression: it rises


def test_packing_on_a_progressive_spring_and_stop_agrees_with_long_simulations():
    """The damper of the test above with a progressive spring and a bump stop: the
    packed-down suspension works where the spring is stiffer, so the mean iteration
    raises k_eq from 23.1 kN/m (the zero-mean Gaussian about the static position) to
    34.8 kN/m.  Same road, speed, seeds and durations as above (3 x 16 s).  Measured
    against the nonlinear runs: acc_s 0.8 % (zero-mean closure: 2.6 %), tyre load 0.7 %
    (1.1 %), the mean compression 2.7 % (E[D]/k_eq of the zero-mean closure: 23 %), the
    RMS travel from static 4.4 % (11 %).  Tolerances: 3 % (acc_s, tyre load: the 2.5 %
    sampling error measured above plus margin) and 10 % (the means, as above).
    """
    model = get_model("quarter_car")
    pset = _qc(_damper(ASYM_V, ASYM_F) + PROGRESSIVE)
    V, cls, band = 15.0, "C", (0.01, 3.0)
    eq = equivalent_linearisation(model, pset, road_class=cls, speed=V)
    rear = eq.rms["rear"]
    total = spring_curve(pset.hardware.corners["rear"], 0.0)
    # the fixed point: the stiffness about the mean the damper's mean force sets
    assert eq.coefficients["k_s"] == pytest.approx(gaussian_equivalent(
        total, rear["deflection"], rear["mean_compression"]), rel=1e-6)
    assert gaussian_mean(total, rear["deflection"], rear["mean_compression"]) == pytest.approx(
        rear["mean_damper_force"], rel=1e-9)
    assert eq.coefficients["k_s"] > 1.4 * gaussian_equivalent(total, rear["deflection"])
    ride = ride_response(model, eq.params, road_class=cls, speed=V)
    f = ride.freq_hz
    inside = (f >= band[0] * V) & (f <= band[1] * V)
    want = {k: math.sqrt(np.trapezoid(ride.psd[k][inside], f[inside]))
            for k in ("acc_s", "tire_force")}
    got = {"acc_s": [], "tire_force": [], "mean": [], "square": []}
    for seed in range(3):
        res = simulate_nonlinear(model, pset, road=RandomRoad(cls, seed=seed, band=band),
                                 speed=V, duration=16.0, dt=2e-3, unilateral=False)
        keep = res.t >= 1.0
        for key in ("acc_s", "tire_force"):
            got[key].append(np.var(res[key][keep]))
        got["mean"].append(-np.mean(res["travel"][keep]))
        got["square"].append(np.mean(res["travel"][keep] ** 2))
    for key in ("acc_s", "tire_force"):
        assert math.sqrt(np.mean(got[key])) == pytest.approx(want[key], rel=0.03), key
    assert np.mean(got["mean"]) == pytest.approx(rear["mean_compression"], rel=0.1)
    assert math.sqrt(np.mean(got["square"])) == pytest.approx(rear["rms_from_static"],
                                                               rel=0.1)


def test_equivalent_sweep_over_road_classes_and_speeds():
    pset = _qc(_damper(ASYM_V, ASYM_F))
    sweep = equivalent_sweep("quarter_car", pset, road_classes="AC", speeds=[10.0, 20.0])
    c = sweep["coefficients"]["c_s"]
    assert c.shape == (2, 2)
    # rougher road and higher speed: larger velocities, further past the knee, softer
    assert c[1, 1] < c[1, 0] < c[0, 0] <= sweep["tangent"]["c_s"] == 2750.0
    assert sweep["units"] == {"c_s": "N s/m"}


def test_equivalent_needs_hardware():
    from motovert.errors import InputError

    with pytest.raises(InputError, match="has no suspension hardware"):
        equivalent_linearisation("quarter_car", "sport")


@pytest.mark.parametrize("kwargs, message", [
    ({"tol": -1.0}, "relative tolerance tol must be > 0 [-], got -1.0"),
    ({"speed": 0.0}, "forward speed V must be > 0 [m/s], got 0.0"),
    ({"max_iter": 0}, "max_iter"),
    ({"road_class": "Z"}, "road class"),
])
def test_equivalent_linearisation_refuses_bad_options(kwargs, message):
    from motovert.errors import InputError

    with pytest.raises(InputError) as info:
        equivalent_linearisation("quarter_car", _qc(_damper(ASYM_V, ASYM_F)), **kwargs)
    assert message in str(info.value)


def test_gaussian_expectations_need_a_positive_rms():
    from motovert.errors import InputError

    with pytest.raises(InputError, match="RMS of the curve's abscissa sigma must be > 0"):
        gaussian_equivalent(Curve("damper", ASYM_V, ASYM_F), 0.0)


def test_docstring_examples_run():
    import doctest

    import motovert.suspension.curves as curves
    import motovert.suspension.equivalent as equivalent
    import motovert.suspension.stops as stops

    for module in (curves, stops, equivalent):
        assert doctest.testmod(module).failed == 0, module.__name__
