"""Hostile inputs found in the review of this session's interfaces (planar bike, Pade orders).

Each case is the exact message a user sees; the CLI prints it as its one stderr line.
"""

import math

import numpy as np
import pytest

from motovert.errors import InputError, ParameterError
from motovert.models.motorcycle_inplane import SCHEMA, SETS
from motovert.models.parameters import ParameterSet

SPORT = SETS["sport"][0]


def _shock_on_its_swingarm_eye(v):
    """The sport set with the shock's frame eye moved onto its swingarm eye (length 0)."""
    arm = math.hypot(v["x_P"], v["R_r"] - v["z_P"])
    frac = v["d_B"] / arm
    return dict(v, x_A=v["x_P"] - frac * v["x_P"], z_A=v["z_P"] + frac * (v["R_r"] - v["z_P"]))


@pytest.mark.parametrize(("change", "message"), [
    ({"epsilon": math.pi / 2},
     "caster: steering axis from the vertical epsilon must be < pi/2 [rad] (90 deg: a "
     "horizontal fork carries no load), got 1.5707963267948966"),
    ({"epsilon": 3.0}, "epsilon must be < pi/2 [rad]"),  # was accepted: a fork pointing down
    ("shock", "shock length, frame eye (x_A, z_A) to swingarm eye (d_B along the swingarm), "
              "must be > 0 [m], got"),
    ({"x_P": 0.0}, "swingarm pivot, ahead of the rear axle x_P must be > 0 [m], got 0.0"),
    ({"p": -1.405}, "wheelbase (front axle ahead of the rear axle) p must be > 0 [m], got "
                    "-1.405"),
    ({"x_G": float("nan")}, "x_G must be finite [m], got nan"),
    # were accepted: a centre of mass 100 m ahead (a negative rear tyre load) and a shock
    # eye 5 m along a 0.58 m swingarm
    ({"x_G": 100.0}, "frame centre of mass x_G must lie between the axles, in (0, p) = "
                     "(0, 1.405) [m], got 100"),
    ({"d_B": 5.0}, "shock's swingarm eye d_B must lie on the swingarm, <= its length pivot "
                   "to axle 0.5795 [m], got 5"),
])
def test_impossible_planar_geometry_is_bad_input(change, message):
    values = _shock_on_its_swingarm_eye(SPORT) if change == "shock" else dict(SPORT, **change)
    with pytest.raises(ParameterError) as info:
        ParameterSet(SCHEMA, values)
    assert message in str(info.value)


def test_the_default_planar_geometry_passes_the_set_check():
    assert ParameterSet(SCHEMA, SPORT)["epsilon"] == SPORT["epsilon"]


def test_a_huge_pade_order_is_printed_short():
    from motovert.lti import pade_order_for

    # sensitivity --speed 1e-300 gave a 300-digit order
    with pytest.raises(InputError) as info:
        pade_order_for(1e300, 100.0)
    assert "(needs order 1e+302 > 40)" in str(info.value)
    assert pade_order_for(0.07, 100.0) == 9  # ceil(7.0000001) + 1: real delays unchanged


def test_a_soft_front_tyre_keeps_its_tyre_deflection_row():
    """The planar bike's wheel follows a tilted road statically by S = 1.05 with an 8 kN/m
    front tyre: the old 5 % guard refused it ("does not follow road road_front")."""
    from motovert.active.plant import _static_follow, relative_model
    from motovert.models import get_model

    bike = get_model("motorcycle_inplane")
    soft = bike.params("sport").replace(k_tf=8000.0)
    S = _static_follow(bike.numeric(soft))
    j, k = bike.coordinates.index("z_uf"), bike.road_inputs.index("road_front")
    assert abs(S[j, k] - 1) > 0.05  # the case the old guard refused
    # independent: the static axle rise per unit road is K^-1 E_r (statics of the
    # linearised model), so -e_j is the deflection from the static value on that road
    num = bike.numeric(soft)
    assert np.allclose(np.linalg.solve(num.K, num.E_road)[j, k], S[j, k], rtol=1e-9)
    plant = relative_model(bike, soft)
    name = [n for n in plant.output_names if "front" in n and "def" in n]
    assert len(name) == 1, plant.output_names
    C, Dw, Du = plant.rows(name)
    assert np.array_equal(C[0], -np.eye(2 * len(bike.coordinates))[j])
    assert not Dw.any() and not Du.any()


def test_the_report_says_why_it_does_not_tune_the_planar_bike():
    """It has tyres: the old note said "has no tyres or no default tuning parameters"."""
    from motovert.models import get_model
    from motovert.report.sections import Context
    from motovert.report.tuning_section import tuning

    bike = get_model("motorcycle_inplane")
    html, data = tuning(Context(bike, bike.params()))
    assert not data["applicable"] and "no tyres" not in html
    assert ("motovert tune --model motorcycle_inplane --vary KEY,... --stroke-front M "
            "--stroke-rear M tunes motorcycle_inplane.") in html


def test_tune_refuses_the_planar_bike_in_one_line(capsys):
    """It was an internal error: "ValueError: Can't calculate derivative wrt 0." (as was
    sensitivity, which reaches the same check after its modal work: not repeated here)."""
    from motovert.cli import main

    assert main(["tune", "--model", "motorcycle_inplane"]) == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and "internal error" not in err
    assert ("parameter derivatives of outputs (ride sensitivities, tune) need the symbolic "
            "outputs of a vertical model; motorcycle_inplane is planar (its joint functions "
            "are numeric): vary its parameters with motovert study") in err
