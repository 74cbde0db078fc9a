"""The in-plane bike's side-view geometry against hand computations (issue 14's drawing).

References, all written here from the issue's description of the mechanism (never from the
module's own output):

* static points read off the parameters, the shock's lower eye and the fork top by hand;
* rigid-body motions: a bounce translates every point, a pitch rotates the frame points
  about G by a rotation matrix written in the test, the fork extension moves the axle along
  ``(sin eps, -cos eps)`` only, a swingarm rotation keeps the arm and the eye distance;
* the exact q -> (s, beta) puts the axles at the asked heights, and its first order is the
  issue's closed form ``s = (z_s + (p - x_G) theta - z_uf) / cos eps``,
  ``beta = (z_s - x_G theta - z_ur) / x_P``;
* the rear motion ratio ``|dL/dz_axle|`` from finite differences of the drawn shock against
  a closed form derived below and against ``tests/references/inplane.py``.
"""

import math

import numpy as np
import pytest
from references.inplane import SPORT, inplane_numeric

from motovert.errors import InputError, ParameterError
from motovert.models.inplane_geometry import (
    FORK_LENGTH_PER_RADIUS,
    GEOMETRY_KEYS,
    POINTS,
    bike_geometry,
    coordinate_vector,
    has_bike_geometry,
)

FRAME_POINTS = ("G", "pivot", "shock_top", "fork_top", "head_bottom")
# Positions are a few products and sums of O(1 m) numbers: 1e-12 m is ~1e4 round-offs.
ATOL = 1e-12


def _rot(t):
    return np.array([[math.cos(t), -math.sin(t)], [math.sin(t), math.cos(t)]])


def _random_bike(seed):
    """A valid bike around the sport set, every geometry key moved (caster 15 to 35 deg)."""
    rng = np.random.default_rng(seed)
    bike = dict(SPORT)
    for key in ("p", "R_f", "R_r", "x_G", "z_G", "x_P", "z_P", "x_A", "z_A", "d_B"):
        bike[key] = SPORT[key] * rng.uniform(0.85, 1.15)
    bike["epsilon"] = math.radians(rng.uniform(15.0, 35.0))
    return bike


BIKES = [SPORT, _random_bike(1), _random_bike(2)]


@pytest.mark.parametrize("bike", BIKES)
def test_static_points_are_the_parameters(bike):
    geo = bike_geometry(bike)
    pts = geo.static().points
    assert set(pts) == set(POINTS)
    expected = {"G": (bike["x_G"], bike["z_G"]), "rear_axle": (0.0, bike["R_r"]),
                "front_axle": (bike["p"], bike["R_f"]), "pivot": (bike["x_P"], bike["z_P"]),
                "shock_top": (bike["x_A"], bike["z_A"])}
    # B: d_B from P towards the rear axle
    arm = np.array([-bike["x_P"], bike["R_r"] - bike["z_P"]])
    expected["shock_bottom"] = np.array([bike["x_P"], bike["z_P"]]) + bike["d_B"] * arm / (
        math.sqrt(arm @ arm))
    length = FORK_LENGTH_PER_RADIUS * bike["R_f"]
    expected["fork_top"] = (bike["p"] - length * math.sin(bike["epsilon"]),
                            bike["R_f"] + length * math.cos(bike["epsilon"]))
    for name, xy in expected.items():
        np.testing.assert_allclose(pts[name], xy, atol=ATOL, err_msg=name)
    assert geo.arm_length == pytest.approx(math.hypot(bike["x_P"], bike["R_r"] - bike["z_P"]),
                                           abs=ATOL)


@pytest.mark.parametrize("exact", [True, False])
def test_a_pure_bounce_lifts_every_point_by_z_s(exact):
    geo = bike_geometry(SPORT)
    h = 0.037
    z_s, theta, s, beta = geo.minimal_coordinates({"z_s": h, "z_uf": h, "z_ur": h}, exact=exact)
    assert (theta, s, beta) == pytest.approx((0.0, 0.0, 0.0), abs=ATOL)
    moved, rest = geo.displaced([h, 0, h, h], exact=exact), geo.static()
    for name in POINTS:
        np.testing.assert_allclose(moved[name] - rest[name], (0.0, h), atol=ATOL, err_msg=name)


@pytest.mark.parametrize("bike", BIKES)
def test_a_pitch_rotates_the_frame_points_about_g(bike):
    geo = bike_geometry(bike)
    t = 0.21  # large, so that a first-order slip would show
    rest, moved = geo.static(), geo.pose(theta=t)
    g = rest["G"]
    np.testing.assert_allclose(moved["G"], g, atol=ATOL)
    # s = beta = 0: the axles, the arm and B are carried rigidly too
    for name in POINTS:
        np.testing.assert_allclose(moved[name], g + _rot(t) @ (rest[name] - g), atol=ATOL,
                                   err_msg=name)
    front = moved["front_axle"] - g
    assert math.atan2(front[1], front[0]) - math.atan2(*(rest["front_axle"] - g)[::-1]) == (
        pytest.approx(t, abs=1e-12))


def test_the_fork_extends_along_its_axis_and_moves_nothing_else():
    geo = bike_geometry(SPORT)
    s = 0.06
    rest, moved = geo.static(), geo.pose(s=s)
    eps = SPORT["epsilon"]
    np.testing.assert_allclose(moved["front_axle"] - rest["front_axle"],
                               (s * math.sin(eps), -s * math.cos(eps)), atol=ATOL)
    for name in set(POINTS) - {"front_axle"}:
        np.testing.assert_allclose(moved[name], rest[name], atol=ATOL, err_msg=name)
    # with the frame pitched, the axis turns with it: the extension stays along the axis
    pitched, both = geo.pose(theta=0.1), geo.pose(theta=0.1, s=s)
    np.testing.assert_allclose(both["front_axle"] - pitched["front_axle"],
                               _rot(0.1) @ (s * np.array([math.sin(eps), -math.cos(eps)])),
                               atol=ATOL)


@pytest.mark.parametrize("bike", BIKES)
def test_the_swingarm_turns_about_the_pivot_keeping_its_lengths(bike):
    geo = bike_geometry(bike)
    beta = -0.17
    rest, moved = geo.static(), geo.pose(beta=beta)
    p = rest["pivot"]
    for name in FRAME_POINTS + ("front_axle",):
        np.testing.assert_allclose(moved[name], rest[name], atol=ATOL, err_msg=name)
    for name, length in (("rear_axle", geo.arm_length), ("shock_bottom", bike["d_B"])):
        r0, r1 = rest[name] - p, moved[name] - p
        assert math.hypot(*r1) == pytest.approx(length, abs=ATOL)
        turned = math.atan2(r0[0] * r1[1] - r0[1] * r1[0], r0 @ r1)  # signed angle r0 -> r1
        assert turned == pytest.approx(beta, abs=1e-12)


@pytest.mark.parametrize("bike", BIKES)
def test_exact_coordinates_put_the_axles_at_the_asked_heights(bike):
    geo = bike_geometry(bike)
    rng = np.random.default_rng(7)
    for _ in range(5):
        q = rng.uniform(-1, 1, 4) * (0.05, 0.08, 0.08, 0.08)
        pose = geo.displaced(q)
        assert pose["G"][1] - bike["z_G"] == pytest.approx(q[0], abs=ATOL)
        assert pose["front_axle"][1] - bike["R_f"] == pytest.approx(q[2], abs=ATOL)
        assert pose["rear_axle"][1] - bike["R_r"] == pytest.approx(q[3], abs=ATOL)
        # the frame turned by theta: the pivot-to-shock-top line turned by theta
        d0 = geo.static()["shock_top"] - geo.static()["pivot"]
        d1 = pose["shock_top"] - pose["pivot"]
        assert math.atan2(d1[1], d1[0]) - math.atan2(d0[1], d0[0]) == pytest.approx(q[1],
                                                                                     abs=1e-12)


@pytest.mark.parametrize("bike", BIKES)
def test_first_order_map_is_the_issues_closed_form_and_the_exact_maps_derivative(bike):
    geo = bike_geometry(bike)
    q = np.array([0.011, -0.023, 0.017, -0.009])
    z_s, th, z_uf, z_ur = q
    closed = ((z_s + (bike["p"] - bike["x_G"]) * th - z_uf) / math.cos(bike["epsilon"]),
              (z_s - bike["x_G"] * th - z_ur) / bike["x_P"])
    assert geo.minimal_coordinates(q, exact=False)[2:] == pytest.approx(closed, rel=1e-13)
    # the exact map's derivative at 0 by central differences: truncation ~h^2 |q|^3 terms
    # (~1e-8 relative at h = 1e-4) and round-off ~1e-16 / 1e-4: 1e-6 relative covers both
    h = 1e-4
    plus = np.array(geo.minimal_coordinates(h * q)[2:])
    minus = np.array(geo.minimal_coordinates(-h * q)[2:])
    np.testing.assert_allclose((plus - minus) / (2 * h), closed, rtol=1e-6)


def _shock_length(geo, q):
    pose = geo.displaced(q)
    return float(np.hypot(*(pose["shock_bottom"] - pose["shock_top"])))


def _motion_ratio_closed_form(bike):
    """|dL/dz_axle| with the frame held, by hand: the arm turns by dbeta about P, so the eye
    B moves by dbeta * J (B - P) (J a quarter turn) and the axle drops by x_P dbeta;
    dL = n_AB . dB."""
    p, a = np.array([bike["x_P"], bike["z_P"]]), np.array([bike["x_A"], bike["z_A"]])
    arm = np.array([-bike["x_P"], bike["R_r"] - bike["z_P"]])
    b = p + bike["d_B"] * arm / np.hypot(*arm)
    n = (b - a) / np.hypot(*(b - a))
    db = np.array([-(b - p)[1], (b - p)[0]])
    return abs(n @ db) / bike["x_P"]


@pytest.mark.parametrize("bike", BIKES)
def test_shock_motion_ratio_by_finite_differences_matches_the_closed_form(bike):
    geo = bike_geometry(bike)
    h = 1e-5  # [m] of rear axle travel
    # central difference: truncation ~h^2 L''' ~ 1e-10, round-off ~1e-16 * 0.3 m / h ~ 3e-12
    mr = abs(_shock_length(geo, [0, 0, 0, h]) - _shock_length(geo, [0, 0, 0, -h])) / (2 * h)
    assert mr == pytest.approx(_motion_ratio_closed_form(bike), rel=1e-8)


def test_shock_length_and_motion_ratio_match_the_independent_reference():
    ref = inplane_numeric(SPORT)  # tests/references/inplane.py: the Lagrangian derivation
    geo = bike_geometry(SPORT)
    assert _shock_length(geo, [0, 0, 0, 0]) == pytest.approx(ref["shock_length"], rel=1e-12)
    h = 1e-5
    mr = abs(_shock_length(geo, [0, 0, 0, h]) - _shock_length(geo, [0, 0, 0, -h])) / (2 * h)
    assert mr == pytest.approx(ref["motion_ratio_rear"], rel=1e-8)  # as above
    assert mr == pytest.approx(0.4218, abs=5e-5)  # the sport set's note


@pytest.mark.parametrize("shape", [{"z_s": 1.0, "theta": 0.44, "z_uf": 0.14, "z_ur": 0.08},
                                   {"theta": 1.0}, {"z_ur": 1.0, "z_uf": -0.1}])
def test_amplitude_makes_the_farthest_point_move_the_asked_distance(shape):
    geo = bike_geometry(SPORT)
    target = 0.08 * SPORT["p"]
    a = geo.amplitude_for(shape, target)
    q = a * coordinate_vector(shape)
    rest, moved = geo.static(), geo.displaced(q)
    reach = max(math.hypot(*(moved[k] - rest[k])) for k in POINTS)
    assert reach == pytest.approx(target, rel=1e-8)  # the iteration stops at 1e-9


def test_capability_check():
    assert has_bike_geometry(SPORT)
    assert not has_bike_geometry({k: 1.0 for k in GEOMETRY_KEYS if k != "d_B"})
    assert not has_bike_geometry([1, 2])


@pytest.mark.parametrize(("change", "message"), [
    ({"p": -1.0}, "wheelbase p must be > 0 [m], got -1.0"),
    ({"d_B": 0.0}, "d_B must be > 0 [m], got 0.0"),
    ({"z_A": float("nan")}, "shock top mount height z_A must be finite [m]"),
    ({"epsilon": 1.6}, "epsilon must be in [0, pi/2) [rad], got 1.6"),
    ({"x_G": "0.7"}, "x_G must be a real number [m], got '0.7'"),
])
def test_bad_geometry_names_the_culprit(change, message):
    with pytest.raises(ParameterError) as info:
        bike_geometry({**SPORT, **change})
    assert message in str(info.value)


def test_missing_keys_and_bad_coordinates_are_named():
    with pytest.raises(ParameterError, match=r"geometry parameter\(s\) x_A, z_A \[m, rad\]"):
        bike_geometry({k: v for k, v in SPORT.items() if k not in ("x_A", "z_A")})
    with pytest.raises(ParameterError, match="drawn fork length fork_length must be > 0"):
        bike_geometry(SPORT, fork_length=0.0)
    geo = bike_geometry(SPORT)
    with pytest.raises(InputError, match=r"must have 4 entries \(z_s, theta, z_uf, z_ur\)"):
        geo.displaced([0.0, 0.0])
    with pytest.raises(InputError, match=r"coordinate theta must be finite \[rad\]"):
        geo.displaced({"theta": float("inf")})
    with pytest.raises(InputError, match="beyond the swingarm's reach"):
        geo.displaced({"z_ur": 1.0})
    with pytest.raises(InputError, match="fork axis .* past horizontal"):
        geo.displaced({"theta": 1.5})
    with pytest.raises(InputError, match="all zero"):
        geo.amplitude_for({}, 0.1)
