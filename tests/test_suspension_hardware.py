"""Suspension hardware in parameter files: curves, stops, their checks and the CLI.

Every refusal is pinned with its message (the key and the reason); the curves' values
are checked against interpolation written out by hand, the tangents against the
one-sided slopes.
"""

import json

import pytest

from motovert.cli import main
from motovert.errors import ParameterError
from motovert.models import ParameterSet, get_model
from motovert.suspension import BumpStop, Curve

BIKE = """
m_s = 230.0
I_y = 55.0
m_uf = 16.0
m_ur = 22.0
a = 0.68
b = 0.72
k_sf = 20000.0
k_sr = 24000.0
c_sf = 1400.0
c_sr = 1800.0
k_tf = 160000.0
k_tr = 190000.0
"""
DAMPER = """
[curves.damper_front]
velocity = [-2.0, -0.5, -0.1, 0.0, 0.1, 0.5, 2.0]
force    = [-900, -500, -180, 0.0, 450, 1400, 2600]
"""


def load(extra, model="motorcycle", base=BIKE):
    return ParameterSet.from_toml(get_model(model).schema, base + extra)


# -- curves -------------------------------------------------------------------------------
def test_curve_interpolates_and_extrapolates_linearly():
    c = Curve("damper", [-1.0, 0.0, 0.5, 2.0], [-1000.0, 0.0, 1500.0, 2250.0])
    assert c(0.25) == 750.0                      # 3000 N s/m on [0, 0.5]
    assert c(1.0) == 1500.0 + 500.0 * 0.5        # 500 N s/m on [0.5, 2]
    assert c(3.0) == 2250.0 + 500.0              # the last slope, beyond the table
    assert c(-3.0) == -1000.0 - 2000.0           # the first slope, below it
    assert list(c.evaluate([0.25, 3.0, -3.0])) == [750.0, 2750.0, -3000.0]
    assert c.tangent() == (1000.0 + 3000.0) / 2  # a kink at 0: the mean one-sided slope
    smooth = Curve("spring", [-0.1, 0.1, 0.2], [-2000.0, 2000.0, 5000.0])
    assert smooth.tangent() == pytest.approx(20000.0)   # 0 inside a segment: its slope


def test_bump_stop_forces():
    stop = BumpStop(0.05, 1e5, extension_clearance=0.02, k_top=2e5)
    assert stop.force(0.04) == 0.0 and stop.force(-0.01) == 0.0
    assert stop.force(0.06) == pytest.approx(1e5 * 0.01)
    assert stop.force(-0.03) == pytest.approx(-2e5 * 0.01)


@pytest.mark.parametrize("extra, message", [
    ("[curves.damper_front]\nvelocity = [-1.0, 0.0, 1.0]\nforce = [-100.0, 0.0, -50.0]\n",
     "curves.damper_front.force must be monotonic (non-decreasing with velocity) [N]: it "
     "falls from 0 to -50 between velocity 0 and 1 m/s"),
    ("[curves.damper_front]\nvelocity = [-1.0, 0.5, 0.0, 1.0]\nforce = [-1, 0, 1, 2]\n",
     "curves.damper_front.velocity must be strictly increasing [m/s]: point 3 is 0 after "
     "0.5"),
    ("[curves.spring_front]\ndeflection = [-0.1, 0.0, 0.1]\nforce = [-100.0, 20.0, 300.0]\n",
     "curves.spring_front: the curve must pass through (0, 0) (no force at the static "
     "position), but force(deflection = 0) = 20 N"),
    ("[curves.spring_front]\ndeflection = [0.01, 0.1]\nforce = [0.0, 300.0]\n",
     "curves.spring_front: the curve must pass through (0, 0), but its deflection range "
     "[0.01, 0.1] m excludes 0"),
    ("[curves.damper_front]\nvelocity = [-1.0, 0.0, nan]\nforce = [-1.0, 0.0, 1.0]\n",
     "curves.damper_front.velocity must be finite [m/s]: value 3 is nan"),
    ("[curves.damper_front]\nvelocity = [-1.0, 0.0, 1.0]\nforce = [-1.0, 0.0, inf]\n",
     "curves.damper_front.force must be finite [N]: value 3 is inf"),
    ("[curves.damper_front]\nvelocity = [-1.0, 0.0, 1.0]\nforce = [-1.0, 0.0]\n",
     "curves.damper_front: velocity and force must have the same length, got 3 and 2 "
     "values"),
    ("[curves.damper_front]\nvelocity = [0.0]\nforce = [0.0]\n",
     "curves.damper_front: a curve needs at least 2 points (velocity [m/s], force [N]), "
     "got 1"),
    ("[curves.damper_front]\nvelocity = [-1.0, 0.0, true]\nforce = [-1.0, 0.0, 1.0]\n",
     "curves.damper_front.velocity must be a list of numbers [m/s]: value 3 is True"),
    ("[curves.damper_front]\nvelocity = \"fast\"\nforce = [-1.0, 0.0, 1.0]\n",
     "curves.damper_front.velocity must be a list of numbers [m/s], got 'fast'"),
    ("[curves.damper_front]\nvelocity = [-1.0, 0.0, 1.0]\n",
     "[curves.damper_front] is missing force (or give file)"),
    ("[curves.damper_front]\nvelocity = [-1.0, 0.0, 1.0]\nforce = [-1.0, 0.0, 1.0]\n"
     "deflection = [0.0]\n",
     "unknown key(s) deflection in [curves.damper_front]; valid: velocity, force (or file)"),
    ("[curves.damper_front]\nvelocty = [-1.0, 0.0, 1.0]\nforce = [-1.0, 0.0, 1.0]\n",
     "unknown key(s) velocty in [curves.damper_front]; valid: velocity, force (or file)"),
    ("[curves.damper_middle]\nvelocity = [-1.0, 1.0]\nforce = [-1.0, 1.0]\n",
     "unknown suspension corner 'middle' in [curves.damper_middle]: model motorcycle has "
     "the corners front, rear"),
    ("[curves.damper_seat]\nvelocity = [-1.0, 1.0]\nforce = [-1.0, 1.0]\n",
     "unknown suspension corner 'seat' in [curves.damper_seat]: model motorcycle has the "
     "corners front, rear"),
    ("[curves.shock_front]\nvelocity = [-1.0, 1.0]\nforce = [-1.0, 1.0]\n",
     "unknown curve table [curves.shock_front] in <string>; valid: curves.damper_front, "
     "curves.spring_front, curves.damper_rear, curves.spring_rear"),
    ("curves = 3\n", "curves must be a TOML table, got int 3"),
    ("[curves]\ndamper_front = [1.0, 2.0]\n",
     "curves.damper_front must be a TOML table, got list [1.0, 2.0]"),
    ("[curves.damper_front]\nfile = 7\n", "curves.damper_front.file must be a path string"),
    ("[curves.damper_front]\nfile = \"no_such.csv\"\n",
     "cannot read curves.damper_front file"),
    ("[curves.damper_front]\nfile = \"d.csv\"\nvelocity = [0.0, 1.0]\n",
     "[curves.damper_front] gives both file and velocity/force: give one"),
    ("[bump_stops.front]\nclearance = -0.01\nk = 1e5\n",
     "bump-stop clearance bump_stops.front.clearance must be > 0 [m], got -0.01"),
    ("[bump_stops.front]\nclearance = 0.0\nk = 1e5\n",
     "bump-stop clearance bump_stops.front.clearance must be > 0 [m], got 0.0"),
    ("[bump_stops.front]\nclearance = 0.05\nk = nan\n",
     "bump-stop stiffness bump_stops.front.k must be finite [N/m], got nan"),
    ("[bump_stops.front]\nclearance = 0.05\n", "[bump_stops.front] is missing k"),
    ("[bump_stops.front]\nclearance = 0.05\nk = 1e5\nk_top = 1e5\n",
     "bump_stops.front: a top-out spring needs both extension_clearance [m] and k_top "
     "[N/m] (or neither)"),
    ("[bump_stops.front]\nclearance = 0.05\nk = 1e5\nextension_clearance = -0.02\n"
     "k_top = 1e5\n",
     "top-out clearance bump_stops.front.extension_clearance must be > 0 [m], got -0.02"),
    ("[bump_stops.front]\nclearance = 0.05\nk = 1e5\nstiffness = 3.0\n",
     "unknown key(s) stiffness in [bump_stops.front]; valid: clearance, k, "
     "extension_clearance, k_top"),
    ("[bump_stops.middle]\nclearance = 0.05\nk = 1e5\n",
     "unknown suspension corner 'middle' in [bump_stops.middle]: model motorcycle has the "
     "corners front, rear"),
])
def test_bad_hardware_is_refused_with_the_key_and_the_reason(extra, message):
    with pytest.raises(ParameterError) as info:
        load(extra)
    assert message in str(info.value)


def test_quarter_car_names_its_one_suspension_once():
    qc = "m_s = 118.0\nm_u = 22.0\nk_s = 24000.0\nc_s = 1800.0\nk_t = 190000.0\n"
    one = load(DAMPER.replace("front", "rear"), "quarter_car", qc)
    assert one.hardware.tangents() == {"c_s": 3150.0}
    with pytest.raises(ParameterError, match="corners 'rear' and 'front' of model quarter_car "
                       r"are the same suspension \(k_s, c_s\): give its hardware once"):
        load(DAMPER.replace("front", "rear") + DAMPER, "quarter_car", qc)


def test_a_model_without_corners_refuses_hardware():
    from motovert.models import Schema, Spec

    schema = Schema("toy", {"m": Spec("mass", "kg")})
    with pytest.raises(ParameterError, match="model 'toy' has no suspension corners for "
                       r"hardware tables \(curves\)"):
        ParameterSet.from_toml(schema, "m = 1.0\n" + DAMPER)


# -- reading and linearising --------------------------------------------------------------
def test_curves_replace_the_linear_keys_by_their_tangents():
    pset = load(DAMPER + "[curves.spring_front]\ndeflection = [-0.03, 0.0, 0.05, 0.08]\n"
                "force = [-600, 0.0, 1100, 2400]\n")
    # one-sided slopes at 0: damper 180/0.1 = 1800 and 450/0.1 = 4500; spring 20000, 22000
    assert pset["c_sf"] == 3150.0 and pset["k_sf"] == 21000.0
    assert pset.linearisation == "tangent"
    assert "replacing the file's k_sf = 20000, c_sf = 1400" in pset.notes
    # a curve may stand for a key the file leaves out
    without = load(DAMPER, base=BIKE.replace("c_sf = 1400.0\n", ""))
    assert without["c_sf"] == 3150.0


def test_csv_curve_relative_to_the_toml_file(tmp_path):
    (tmp_path / "curves").mkdir()
    (tmp_path / "curves" / "rear.csv").write_text(
        "# dyno run 12\nvelocity [m/s], force [N]\n-1.0, -900\n0, 0\n0.2, 700\n1.5, 2000\n")
    toml = tmp_path / "bike.toml"
    toml.write_text(BIKE + '[curves.damper_rear]\nfile = "curves/rear.csv"\n')
    pset = get_model("motorcycle").params(str(toml))
    curve = pset.hardware.corners["rear"].damper
    assert curve.x == (-1.0, 0.0, 0.2, 1.5) and curve.force == (-900.0, 0.0, 700.0, 2000.0)
    assert pset["c_sr"] == (900.0 + 3500.0) / 2


@pytest.mark.parametrize("text, message", [
    ("-1.0, -900\n0.0\n1.0, 900\n", "line 2: needs 2 columns (velocity [m/s], force [N]), "
                                    "got 1"),
    ("-1.0, -900, 3\n0.0, 0.0\n", "line 1: needs 2 columns (velocity [m/s], force [N]), got 3"),
    ("-1.0, -900\n0.0, zero\n", "line 2: not numbers: '0.0, zero'"),
    ("-1.0, -900\n0.0, nan\n1.0, 900\n", "curves.damper_rear.force must be finite [N]: value "
                                          "2 is nan"),
    ("# nothing\n", "holds no data rows (velocity [m/s], force [N])"),
])
def test_bad_csv_curves_are_refused(tmp_path, text, message):
    (tmp_path / "rear.csv").write_text(text)
    toml = tmp_path / "bike.toml"
    toml.write_text(BIKE + '[curves.damper_rear]\nfile = "rear.csv"\n')
    with pytest.raises(ParameterError) as info:
        get_model("motorcycle").params(str(toml))
    assert message in str(info.value)


def test_hardware_survives_a_round_trip_through_toml():
    pset = load(DAMPER + "[bump_stops.rear]\nclearance = 0.04\nk = 3e5\n"
                "extension_clearance = 0.02\nk_top = 1e5\n")
    again = ParameterSet.from_toml(pset.schema, pset.to_toml())
    assert again.hardware.to_dict() == pset.hardware.to_dict()
    assert again.to_dict() == pset.to_dict()
    assert pset.replace(m_s=240.0).hardware is pset.hardware


# -- command line -------------------------------------------------------------------------
def run(capsys, *argv):
    status = main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


def test_cli_bad_curve_is_one_line_on_stderr(tmp_path, capsys):
    path = tmp_path / "bad.toml"
    path.write_text(BIKE + "[curves.damper_front]\nvelocity = [-1.0, 0.0, 1.0]\n"
                    "force = [-1.0, 5.0, 1.0]\n")
    status, out, err = run(capsys, "modes", "--params", str(path))
    assert status == 2 and out == ""
    assert err.count("\n") == 1 and "Traceback" not in err
    assert "curves.damper_front.force must be monotonic" in err


def test_cli_says_which_linearisation_it_used(tmp_path, capsys):
    path = tmp_path / "bike.toml"
    path.write_text(BIKE + DAMPER)
    status, out, _ = run(capsys, "modes", "--params", str(path))
    assert status == 0
    assert out.startswith("linearisation: tangent at the static position (c_sf = 3150)")
    status, out, _ = run(capsys, "ride", "--params", str(path), "--linearise", "equivalent",
                         "--road-class", "B", "--speed", "15", "--json")
    info = json.loads(out)["linearisation"]
    assert status == 0 and info["linearisation"] == "equivalent"
    assert set(info["coefficients"]) == {"c_sf"} and info["iterations"] >= 1
    assert info["road_class"] == "B" and info["speed_m_s"] == 15.0
    status, out, _ = run(capsys, "bode", "--params", str(path), "--json", "--points", "20")
    assert status == 0
    assert json.loads(out)["linearisation"] == {"linearisation": "tangent",
                                                "coefficients": {"c_sf": 3150.0}}


@pytest.mark.parametrize("argv, message", [
    (["modes", "--linearise", "equivalent"],
     "--linearise equivalent needs suspension hardware (curves or bump stops) in the "
     "parameter set; 'sport' has none"),
    (["modes", "--speed", "10"],
     "--speed does not apply to --linearise tangent; it is for --linearise equivalent"),
    (["modes", "--linearise", "secant"], "invalid choice: 'secant'"),
])
def test_cli_linearise_refusals(capsys, argv, message):
    status, out, err = run(capsys, *argv)
    assert status == 2 and message in err and err.count("\n") == 1


# -- models whose suspension sits on the road, rider seat, figures ------------------------
HALF = """m_s = 230.0
I_y = 55.0
a = 0.68
b = 0.72
k_f = 17778.0
k_r = 21308.0
c_f = 1400.0
c_r = 1800.0
[curves.damper_front]
velocity = [-1.0, 0.0, 1.0]
force = [-800.0, 0.0, 2000.0]
"""


def test_a_damper_curve_on_the_road_has_no_step_impulse_and_no_equivalent():
    from motovert.errors import InputError
    from motovert.profiles import Step
    from motovert.simulate import simulate_nonlinear
    from motovert.suspension.equivalent import equivalent_linearisation

    pset = load("", "half_car", HALF)
    with pytest.raises(InputError, match="the road jump at t = 0.1 s acts on the damper curve "
                       "of 'K_f' directly: a curve has no impulse at an infinite rate"):
        simulate_nonlinear("half_car", pset, road=Step(0.02, x0=1.0), speed=10.0,
                           duration=0.3)
    with pytest.raises(InputError, match="the front suspension of half_car acts on the road "
                       "directly \\(no unsprung mass\\): its extension rate has no finite RMS"):
        equivalent_linearisation("half_car", pset)


def test_rider_seat_curves_and_figures():
    import matplotlib

    from motovert.plotting import equivalent_plot, hardware_plot
    from motovert.suspension.equivalent import equivalent_linearisation, equivalent_sweep

    rider = get_model("motorcycle_rider")
    pset = ParameterSet.from_toml(rider.schema, rider.params().to_toml()
                                  + "[curves.damper_seat]\nvelocity = [-1.0, 0.0, 1.0]\n"
                                  "force = [-600.0, 0.0, 900.0]\n")
    assert pset["c_r"] == 750.0
    eq = equivalent_linearisation(rider, pset, road_class="C", speed=20.0)
    # two segments meeting at 0: the Gaussian equivalent is their mean whatever sigma
    assert eq.coefficients["c_r"] == pytest.approx(750.0, rel=1e-13)
    # packing E[F(v)]/k = (900 - 600)/2 E|v| / k_r with E|v| = sigma sqrt(2/pi)
    sigma = eq.rms["seat"]["velocity"]
    assert eq.rms["seat"]["mean_compression"] == pytest.approx(
        150.0 * sigma * (2 / 3.141592653589793) ** 0.5 / pset["k_r"], rel=1e-12)
    fig = hardware_plot(pset, eq)
    assert isinstance(fig, matplotlib.figure.Figure) and len(fig.axes) == 2
    sweep = equivalent_sweep("quarter_car", load(DAMPER.replace("front", "rear"),
                                                 "quarter_car",
                                                 "m_s = 118.0\nm_u = 22.0\nk_s = 24000.0\n"
                                                 "k_t = 190000.0\n"),
                             road_classes="B", speeds=[10.0, 20.0])
    fig = equivalent_plot(sweep)
    assert isinstance(fig, matplotlib.figure.Figure)
    assert fig.axes[0].get_ylabel() == "c_s [N s/m]"
    matplotlib.pyplot.close("all")


def test_simulation_figure_shades_the_stop_contacts():
    import matplotlib

    from motovert.profiles import CosineBump
    from motovert.simulate import simulate_nonlinear

    pset = load(DAMPER + "[bump_stops.front]\nclearance = 0.02\nk = 4e5\n")
    res = simulate_nonlinear("motorcycle", pset, road=CosineBump(0.06, 0.4), speed=10.0,
                             duration=0.15, dt=2e-3)
    assert res.stop_contacts
    fig = res.plot()
    labels = fig.axes[0].get_legend_handles_labels()[1]
    assert "front bump stop" in labels
    matplotlib.pyplot.close(fig)
