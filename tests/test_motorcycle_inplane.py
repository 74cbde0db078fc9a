"""motorcycle_inplane against the independent references of tests/references/inplane.py.

The reference derives the same mechanism twice without motovert (hand-written energies, and
Kane's method with force vectors); here the model built from planar graph elements must give
the same linear model: M, C, K, the input maps and every output row, at the sport set and at
random geometries (a steep shock, a laid-down shock, casters to 35 deg), and the closed forms
of the wheel rates.

Tolerances: both sides are double-precision evaluations of exact expressions of entries up
to ~1e5 (stiffnesses) built from sums of terms of similar size, so rounding leaves ~1e-15 of
the largest entry; 1e-10 relative to the matrix's largest entry is five orders above that and
far below any modelling slip (a missing term such as m_uf sin^2(eps) is ~1e-3 of its entry).
"""

import math

import numpy as np
import pytest
import sympy as sp
from references.inplane import OUTPUTS, PARAMS, SPORT, inplane_numeric, inplane_reference
from references.test_inplane_reference import _geometry

from motovert.errors import ParameterError
from motovert.models import get_model
from motovert.models.motorcycle_inplane import SETS, wheel_rates

RTOL = 1e-10  # see the module docstring
# a typical bike, a steep shock, a laid-down shock and a 35 deg caster (the reference's cases)
CASES = [("typical", 1), ("steep_shock", 3), ("laid_down_shock", 4), ("large_caster", 5)]
KEYS = ("M", "C", "K", "E_road", "E_road_vel", "E_force")


@pytest.fixture(scope="module")
def bike():
    return get_model("motorcycle_inplane")


def _close(a, b, rtol=RTOL):
    scale = max(np.max(np.abs(a)), np.max(np.abs(b)), 1e-300)
    assert np.max(np.abs(np.asarray(a) - np.asarray(b))) <= rtol * scale


def test_interface_is_the_issues(bike):
    assert bike.coordinates == ["z_s", "theta", "z_uf", "z_ur"]
    assert sorted(bike.schema) == sorted(PARAMS)
    assert bike.road_inputs == ["road_front", "road_rear"]
    assert bike.force_inputs == ["force_front", "force_rear"]
    # the issue's outputs, plus the vertical motorcycle's z_front and z_rear (the frame above
    # the axles, which the active-suspension sensors measure)
    assert sorted(bike.output_names) == sorted([*OUTPUTS, "z_front", "z_rear"])
    assert bike.default_set == "sport"
    # the sport set is the reference's SPORT geometry and reasoning, key for key
    assert SETS["sport"][0] == pytest.approx(SPORT, rel=1e-12)


def _compare(bike, values):
    ref = inplane_numeric(values, "hand")
    num = bike.numeric(values)
    for key in KEYS:
        _close(getattr(num, key), ref[key])
    # the static equilibrium is the given geometry (Newton from q = 0 moves by rounding only)
    assert np.max(np.abs(num.q_eq)) < 1e-12
    loads = num.static_forces
    for mine, theirs in (("K4", "P_sf"), ("K3", "P_sr"), ("K1", "P_tf"), ("K2", "P_tr")):
        assert loads[mine] == pytest.approx(ref["preloads"][theirs], rel=1e-10)
    rows = bike.output_maps(num)
    z_front, z_rear = (bike.output_names.index(n) for n in ("z_front", "z_rear"))
    wheel_front = ref["outputs"]["wheel_travel_front"]["q"][0] + [0, 0, 1, 0]
    wheel_rear = ref["outputs"]["wheel_travel_rear"]["q"][0] + [0, 0, 0, 1]
    assert np.allclose(rows["q"][z_front], wheel_front, atol=1e-12)
    assert np.allclose(rows["q"][z_rear], wheel_rear, atol=1e-12)
    for i, name in enumerate(bike.output_names):
        if name in ("z_front", "z_rear"):
            continue
        for key in ("q", "qd", "qdd", "road", "road_vel", "force"):
            theirs = ref["outputs"][name][key][0]
            # complex-step rows are exact to rounding; entries up to ~1e5 N/m
            scale = max(1.0, np.max(np.abs(theirs)))
            assert np.max(np.abs(rows[key][i] - theirs)) <= 1e-9 * scale, (name, key)


def test_sport_set_equals_the_reference(bike):
    _compare(bike, SPORT)


@pytest.mark.parametrize(("case", "seed"), CASES)
def test_random_geometries_equal_the_reference(bike, case, seed):
    _compare(bike, _geometry(case, seed))


def test_vectorised_over_parameter_sets(bike):
    """Many casters in one call equal one call each (the engine broadcasts)."""
    eps = np.deg2rad([18.0, 24.0, 31.0])
    batch = bike.numeric("sport", epsilon=eps)
    for i, e in enumerate(eps):
        one = inplane_numeric({**SPORT, "epsilon": float(e)}, "hand")
        _close(batch.K[i], one["K"])
        _close(batch.M[i], one["M"])


def test_symbolic_matrices_equal_the_reference(bike):
    """The symbolic M and input maps equal the reference's exactly (sympy), and K and C
    at exact rational geometry points (exact arithmetic, no rounding at all)."""
    ref = inplane_reference("hand")
    mine = bike.linear
    sub = {sp.Symbol(k): v for k, v in zip(("P_sf", "P_sr", "P_tf", "P_tr"),
                                           (sp.Symbol("F_sf"), sp.Symbol("F_sr"),
                                            sp.Symbol("F_tf"), sp.Symbol("F_tr")),
                                           strict=True)}
    raw = bike.raw_eom.linearize()
    # the schema's positive lengths (sqrt(R_f^2) = R_f needs to know R_f > 0)
    positive = {sp.Symbol(k): sp.Symbol(k, positive=True) for k, spec in bike.schema.items()
                if spec.rule == "positive"}
    for key in ("M", "E_force"):
        diff = (getattr(raw, key) - ref[key].xreplace(sub)).xreplace(positive).applyfunc(
            lambda e: sp.simplify(sp.cancel(e)))
        assert diff == sp.zeros(*diff.shape), key
    # K and C at an exact rational geometry, with the reference's closed-form preloads in
    # both: exact arithmetic, evaluated at 50 digits (any slip shows at ~1e-3 relative)
    rng = np.random.default_rng(7)
    point = {sp.Symbol(k): sp.Rational(int(rng.integers(20, 90)), 100) for k in PARAMS}
    point[sp.Symbol("epsilon")] = sp.Rational(2, 5)
    point[sp.Symbol("g")] = sp.Rational(980665, 100000)
    preloads = {sp.Symbol(k): ref["preloads"][k].xreplace(point) for k in ref["preloads"]}
    ours_pre = {sub[k]: v for k, v in preloads.items()}
    for key in ("K", "C"):
        theirs = ref[key].xreplace(point).xreplace(preloads).evalf(50)
        ours = getattr(raw, key).xreplace(point).xreplace(ours_pre).evalf(50)
        assert (ours - theirs).norm() < 1e-40 * theirs.norm()
    assert mine.K.shape == (4, 4)


def test_front_wheel_rate_is_k_over_cos_squared(bike):
    """Frame held, no horizontal tyre force: K[z_uf, z_uf] - k_tf = k_sf / cos^2(epsilon)."""
    for case, seed in CASES:
        v = _geometry(case, seed)
        num = bike.numeric(v)
        rate = v["k_sf"] / math.cos(v["epsilon"]) ** 2
        assert num.K[2, 2] - v["k_tf"] == pytest.approx(rate, rel=1e-10)
        assert num.C[2, 2] - v["c_tf"] == pytest.approx(v["c_sf"] / math.cos(v["epsilon"]) ** 2,
                                                       rel=1e-10)
        assert wheel_rates(v, num.static_forces["K3"])["front"] == pytest.approx(rate, rel=1e-12)


def test_rear_wheel_rate_closed_form(bike):
    """MR = |dL/dz| from the reference; elastic k_sr MR^2; full rate adds -F_sr d2L/dz2 and
    equals the model's K[z_ur, z_ur] - k_tr (the geometric stiffness)."""
    for case, seed in CASES:
        v = _geometry(case, seed)
        ref = inplane_numeric(v, "hand")
        num = bike.numeric(v)
        rates = wheel_rates(v, num.static_forces["K3"])
        assert rates["motion_ratio_rear"] == pytest.approx(ref["motion_ratio_rear"], rel=1e-10)
        assert rates["rear_elastic"] == pytest.approx(v["k_sr"] * ref["motion_ratio_rear"] ** 2,
                                                      rel=1e-10)
        assert rates["rear"] == pytest.approx(num.K[3, 3] - v["k_tr"], rel=1e-9)
        # the elastic rate is the model's K with the shock preload's geometric term removed
        assert abs(rates["rear"] - rates["rear_elastic"]) > 1e-5 * rates["rear"]


def test_sport_wheel_rates_land_on_the_vertical_model(bike):
    values = bike.params("sport").to_dict()
    num = bike.numeric()
    rates = wheel_rates(values, num.static_forces["K3"])
    vertical = get_model("motorcycle").params("sport")
    assert rates["front"] == pytest.approx(vertical["k_sf"], rel=0.01)
    assert rates["rear"] == pytest.approx(vertical["k_sr"], rel=0.01)


def test_params_documents_every_key(bike):
    for key, spec in bike.schema.items():
        assert spec.unit and spec.description, key
    assert bike.schema["epsilon"].unit == "rad"


def test_numeric_arrays_run_the_whole_set_geometry_check():
    """numeric(**arrays) refuses a set the one-set path refuses, with the same message and
    the set's index; the valid sets of the arrays evaluate as before."""
    model = get_model("motorcycle_inplane")
    with pytest.raises(ParameterError) as one:
        model.params({**model.params().to_dict(), "x_G": 1.6})
    with pytest.raises(ParameterError) as batch:
        model.numeric(x_G=np.array([0.5, 0.6, 1.6, 2.0]))
    assert str(batch.value) == f"{one.value} (set (2,) of the parameter arrays)"
    with pytest.raises(ParameterError) as scalar:
        model.numeric(x_G=1.6)
    assert str(scalar.value) == str(one.value)
    # two keys checked together: a swingarm eye beyond the arm only at the second set
    with pytest.raises(ParameterError, match=r"d_B must lie on the swingarm.*set \(1, 0\)"):
        model.numeric(d_B=np.array([[0.26], [0.9]]), x_G=np.array([0.7, 0.71]))
    numeric = model.numeric(x_G=np.array([0.6, 0.7]))
    assert numeric.M.shape[:1] == (2,)
