"""Defects found by a fresh-eyes audit of the command line and the API (hostile inputs and
a new user following the README and the user guide).

Each test pins the exact message a user sees; on the CLI it is the one stderr line.
"""

import json

import pytest

from motovert.cli import main


def _strict_json(text):
    """``json.loads`` that refuses NaN and Infinity tokens (not JSON)."""
    def refuse(token):
        raise ValueError(f"{token} is not JSON")

    return json.loads(text, parse_constant=refuse)


def _one_line(capsys, argv, status=2):
    """Run ``argv``; assert one stderr line, no stdout, exit ``status``; return the line."""
    code = main(argv)
    out, err = capsys.readouterr()
    assert code == status, err
    assert out == "" and len(err.splitlines()) == 1 and "Traceback" not in err, err
    return err.strip()


# --------------------------------------------------------------- whole numbers read exactly


def test_a_printed_study_seed_redoes_the_same_run(capsys):
    # the seed printed by a run without --seed is a 128-bit integer; read through a float
    # it came back rounded (...2819433 -> ...6341888) and redid a different study
    argv = ["study", "--samples", "4", "--vary", "k_sf=normal:20000:1500", "--json"]
    assert main(argv) == 0
    first = _strict_json(capsys.readouterr().out)
    assert first["seed"] > 2**53  # beyond a float's exact integers
    assert main(argv + ["--seed", str(first["seed"])]) == 0
    again = _strict_json(capsys.readouterr().out)
    assert again["seed"] == first["seed"] and again["metrics"] == first["metrics"]


@pytest.mark.parametrize(("argv", "message"), [
    (["study", "--samples", "4", "--vary", "k_sf=normal:2e4:1e3", "--seed", str(2**128)],
     f"argument --seed: seed must be <= {2**128 - 1} [-], got {2**128}"),
    (["study", "--samples", "4", "--vary", "k_sf=normal:2e4:1e3", "--seed", "1e300"],
     f"seed must be <= {2**128 - 1} [-], got 1e300 (see"),  # not its 301 digits
    # the limit in full, not 4.29497e+09
    (["simulate", "--road", "iso", "--seed", "4294967296"],
     "random seed must be <= 4294967295 [-], got 4294967296"),
])
def test_whole_number_limits_are_printed_in_full(capsys, argv, message):
    assert message in _one_line(capsys, argv)


# ------------------------------------------------------ study distributions from the API


@pytest.mark.parametrize(("make", "message"), [
    # were accepted, then ran a study of negative spreads or crashed deep in NumPy
    (lambda d: d.Normal(2e4, -2), "normal distribution std must be > 0 [the parameter's "
                                  "unit], got -2.0"),
    (lambda d: d.Normal(float("nan"), 2), "normal distribution mean must be finite"),
    (lambda d: d.Normal("a", 2), "normal distribution mean must be a real number [the "
                                 "parameter's unit], got 'a'"),
    (lambda d: d.Uniform(2e4, 1e4), "uniform distribution lo must be < hi [the parameter's "
                                    "unit], got 20000 and 10000"),
    (lambda d: d.Uniform(1e4, float("inf")), "uniform distribution hi must be finite"),
    (lambda d: d.LogNormal(0, 1), "lognormal distribution median must be > 0"),
    (lambda d: d.LogNormal(2e4, -1), "lognormal distribution sigma_ln must be > 0"),
    (lambda d: d.Values([]), "values distribution values must hold one or more numbers"),
    (lambda d: d.Values("abc"), "values distribution values must be a list of numbers"),
    (lambda d: d.Values(None), "values distribution values must be a list of numbers"),
    (lambda d: d.Values([2e4, float("nan")]), "values distribution value 2 must be finite"),
    (lambda d: d.Values([True, 2e4]), "values distribution value 1 must be a real number"),
])
def test_distribution_objects_check_their_arguments(make, message):
    from motovert import study
    from motovert.errors import InputError

    with pytest.raises(InputError) as info:
        make(study)
    assert message in str(info.value)


def test_values_are_kept_as_a_tuple_of_floats():
    from motovert.study import Values

    assert Values([1, 2.5]).values == (1.0, 2.5)
    assert hash(Values(iter([1, 2]))) == hash(Values((1.0, 2.0)))  # frozen, hashable


@pytest.mark.parametrize("spec", ["normal:1e308:1e308", "lognormal:1000:1000",
                                  "uniform:-1.7e308:1.7e308"])
def test_draws_beyond_the_float_range_are_failed_samples(capsys, spec):
    # these stopped the study with "failed numerically (RuntimeWarning: overflow ...)";
    # a draw that is not a physical value is a failed sample, as the guide says
    argv = ["study", "--samples", "8", "--seed", "1", "--vary", f"k_sf={spec}", "--json"]
    assert main(argv) == 0
    result = _strict_json(capsys.readouterr().out)
    assert result["failed"] == 8 and sum(result["failures"].values()) == 8


# --------------------------------------------- suspension hardware too stiff for doubles


def _sport_bike():
    """The motorcycle's sport set as a parameter file's text (tables may be appended)."""
    from motovert.models import get_model

    return get_model("motorcycle").params("sport").to_toml()


@pytest.mark.parametrize(("table", "culprit", "rule"), [
    # a bump stop of 1e200 N/m: the tangent set is the plain bike, so it passed; then the
    # nonlinear run died of "internal error: ValueError: math domain error" (exit 70) and
    # the equivalent linearisation "failed numerically"
    ("[bump_stops.front]\nclearance = 0.0001\nk = 1e200\n", "k_sf = 1e+200",
     "exceeds 1e+150 in magnitude"),
    # 1e150 N/m: "internal error: RuntimeError: Failed to converge after 100 iterations"
    ("[bump_stops.front]\nclearance = 0.04\nk = 1e150\n", "k_sf = 1e+150",
     "more than the 1e+06 whose modes double precision resolves"),
    # a damper curve whose last segment is 1e307 N s/m (its tangent at 0 is 1000)
    ("[curves.damper_front]\nvelocity = [-1, 0, 1, 1.0000001]\nforce = [-1000, 0, 1000, "
     "1e300]\n", "c_sf = 1e+307", "exceeds 1e+150"),
])
@pytest.mark.parametrize("command", [
    ["simulate", "--road", "bump", "--nonlinear", "--duration", "0.5"],
    ["modes", "--linearise", "equivalent"],
])
def test_hardware_too_stiff_for_double_precision_is_bad_input(tmp_path, capsys, table,
                                                              culprit, rule, command):
    path = tmp_path / "stiff.toml"
    path.write_text(_sport_bike() + table)
    line = _one_line(capsys, command + ["--params", str(path)])
    assert ("motorcycle parameter set 'stiff.toml' at the stiffest state of its suspension "
            f"hardware ({culprit}: the steepest curve segments, bump stops in contact) is too "
            "extreme for double precision") in line
    assert rule in line


def test_the_stiffest_state_adds_the_stop_to_the_steepest_spring_segment():
    from motovert.models import get_model
    from motovert.models.parameters import ParameterSet

    bike = get_model("motorcycle")
    pset = ParameterSet.from_toml(bike.schema, _sport_bike() + (
        "[curves.spring_front]\ndeflection = [-0.03, 0.0, 0.04, 0.07]\n"
        "force = [-720, 0.0, 1000, 2500]\n"  # slopes 24000, 25000, 50000 N/m
        "[bump_stops.front]\nclearance = 0.05\nk = 4e5\nextension_clearance = 0.02\n"
        "k_top = 6e5\n"                       # the top-out spring is the stiffer stop
        "[curves.damper_rear]\nvelocity = [-1, 0, 0.3, 1]\nforce = [-500, 0, 900, 1600]\n"))
    stiff = pset.hardware.stiffest(pset.to_dict())
    # slopes by hand: 50000 + 600000 N/m; damper 900/0.3 = 3000 > 500 > 700/0.7 = 1000
    assert stiff == pytest.approx({"k_sf": 650000.0, "c_sr": 3000.0}, rel=1e-12)
    bike.numeric(pset)  # an ordinary bike at its stiffest is well posed


def test_a_diverged_integrator_state_is_a_convergence_error():
    import math

    import numpy as np

    from motovert.errors import ConvergenceError
    from motovert.simulate._integrate import run_compiled

    # math.sin(inf) raises ValueError, which reached the user as an internal error (70)
    with pytest.raises(ConvergenceError, match="the RK45 integrator diverged: the state left "
                                               "the floating-point range at t = 0 s"):
        run_compiled(lambda t, y: np.array([math.sin(y[0])]), lambda t, y: 0, 0.0, 1.0,
                     [np.inf], method="RK45", rtol=1e-6, atol=1e-9, max_step=0.5)


# ------------------------------------------------------ API arguments that crashed or hung


def _hardware_set(tmp_path):
    path = tmp_path / "damper.toml"
    path.write_text(_sport_bike() + "[curves.damper_front]\nvelocity = [-1, 0, 1]\n"
                                 "force = [-500, 0, 1500]\n")
    return str(path)


@pytest.mark.parametrize(("call", "message"), [
    # TypeError: ride_response() got an unexpected keyword argument 'bogus'
    (lambda eq, p: eq.equivalent_linearisation("motorcycle", p, bogus=1),
     "unknown ride option(s) 'bogus' of the equivalent linearisation; valid: bound, "),
    # IndexError: list index out of range
    (lambda eq, p: eq.equivalent_sweep("motorcycle", p, road_classes=""),
     "equivalent_sweep needs one or more road classes and speeds [m/s], got 0 and 1"),
    (lambda eq, p: eq.equivalent_sweep("motorcycle", p, speeds=[]),
     "needs one or more road classes and speeds [m/s], got 5 and 0"),
    # TypeError: 'NoneType' object is not iterable
    (lambda eq, p: eq.equivalent_sweep("motorcycle", p, road_classes=None),
     "road_classes must be ISO 8608 classes ('ABC' or a list), got None"),
    (lambda eq, p: eq.equivalent_sweep("motorcycle", p, road_classes="AZ"),
     "unknown ISO 8608 road class 'Z'"),
])
def test_equivalent_linearisation_arguments(tmp_path, call, message):
    from motovert.errors import InputError
    from motovert.suspension import equivalent

    with pytest.raises(InputError) as info:
        call(equivalent, _hardware_set(tmp_path))
    assert message in str(info.value)


def test_tune_refuses_a_sweep_it_cannot_finish():
    from motovert.analysis.tuning import tune
    from motovert.errors import InputError

    # n_points = 10**9 allocated gigabytes and ran for ever
    with pytest.raises(InputError, match=r"number of epsilon levels n_points must be <= 1000 "
                                         r"\[-\] \(each is one constrained optimisation\), "
                                         r"got 1000000000"):
        tune("quarter_car", n_points=10**9)


# ------------------------------------------- the user guide's own vehicle, actively damped


def test_lqr_on_a_graph_model_weighs_its_tyre_deflection():
    import numpy as np

    from motovert.active import lqr_design, relative_model
    from motovert.models.custom import model_from_graph
    from motovert.models.quarter_car import SETS, quarter_car_graph

    # the built-in quarter car's graph as a user model: its corner is read off the graph,
    # and the LQR failed ("output(s) 'tire_defl_force' are not available") because the
    # tyre-deflection rows were made for the built-in models' corners only
    mine = model_from_graph(quarter_car_graph(), name="my_qc", sets={"sport": SETS["sport"][0]})
    rel = relative_model(mine)
    # independent: the tyre's own across variable z_u - road (a graph output), negated
    C, Dw, Du = rel.rows(["tire_defl_force"])
    C_t, Dw_t, Du_t = rel.rows(["across_K_t"])
    assert np.array_equal(C, -C_t) and not Dw.any() and not Du.any()
    # the same design as the hand-named built-in corner (same matrices, same weights)
    assert np.array_equal(lqr_design(mine).K, lqr_design("quarter_car").K)


def test_the_user_guide_rider_quarter_car_takes_every_controller(tmp_path, capsys):
    import re
    from pathlib import Path

    guide = (Path(__file__).parents[1] / "docs" / "user_guide.md").read_text(encoding="utf-8")
    graph = re.search(r'Path\("rider_qc.toml"\).write_text\(\'\'\'(.*?)\'\'\'', guide, re.S)
    path = tmp_path / "rider_qc.toml"
    path.write_text(graph.group(1), encoding="utf-8")
    assert main(["active", "--model", str(path), "--controller", "lqr", "--json"]) == 0
    result = _strict_json(capsys.readouterr().out)
    assert result["controller"] == "lqr"


def test_a_graph_file_without_sets_says_so(tmp_path, capsys):
    path = tmp_path / "bare.toml"
    path.write_text('name = "bare"\nground = "Q"\nnodes = ["S", "P"]\nedges = [\n'
                    '  {name = "N", type = "motion_driver", tail = "Q", head = "P", '
                    'input = "road"},\n'
                    '  {name = "M", type = "mass", tail = "Q", head = "S", m = "m", '
                    'coordinate = "z"},\n'
                    '  {name = "K", type = "spring_damper", tail = "P", head = "S", k = "k", '
                    'c = "c"},\n]\n')
    # it printed "parameter sets of bare (default None):" over an empty list
    assert main(["params", "--model", str(path)]) == 0
    assert capsys.readouterr().out.strip() == (
        "model bare has no built-in parameter sets: give the values in a TOML file "
        "(--params FILE.toml)")


def test_report_refuses_an_extreme_set_before_its_first_progress_line(tmp_path, capsys):
    from motovert.models import get_model

    path = tmp_path / "absurd.toml"
    path.write_text(get_model("quarter_car").params("sport").to_toml()
                    .replace("k_s = 24000.0", "k_s = 1e300"))
    # stderr was "[1/11] Parameters" and then the error: two lines
    line = _one_line(capsys, ["report", "--model", "quarter_car", "--params", str(path),
                              "--out", str(tmp_path / "out")])
    assert line.startswith("motovert report: error: quarter_car parameter set 'absurd.toml' "
                           "is too extreme for double precision")
    assert not (tmp_path / "out").exists()


# ------------------------------------------------------- warnings around a failed run


def _warn_then(outcome):
    def run(args):
        import warnings

        warnings.simplefilter("always", UserWarning)  # as outside pytest (no -W error)
        warnings.warn("dopri5: step size becomes too small", UserWarning, stacklevel=1)
        if outcome is not None:
            raise outcome
        print("done")

    return run


def test_a_failed_run_prints_its_error_alone(monkeypatch, capsys):
    import motovert.cli.modes as modes
    from motovert.errors import ConvergenceError

    # "simulate --road file --file h_1e300.csv --nonlinear" printed scipy's warning and then
    # the error: two stderr lines
    monkeypatch.setattr(modes, "run", _warn_then(ConvergenceError("the step size fell")))
    assert _one_line(capsys, ["modes"]) == "motovert modes: error: the step size fell"


def test_a_run_that_succeeds_still_shows_its_warnings(monkeypatch, capsys):
    import motovert.cli.modes as modes

    monkeypatch.setattr(modes, "run", _warn_then(None))
    assert main(["modes"]) == 0
    out, err = capsys.readouterr()
    assert out == "done\n"
    assert err == "motovert modes: warning: dopri5: step size becomes too small\n"


def test_study_refuses_an_empty_scheduler_address(capsys):
    # it ran the study here instead, silently
    assert _one_line(capsys, ["study", "--samples", "4", "--vary", "k_sf=normal:2e4:1e3",
                              "--scheduler", ""]) == (
        "motovert study: error: --scheduler needs the Dask scheduler's address (e.g. "
        "tcp://host:8786), got ''")


@pytest.mark.parametrize("returned", ["x", None, [[1.0, 2.0]], [1.0, "a"], 3.0])
def test_feedback_that_returns_no_numbers_is_named(returned):
    from motovert.errors import InputError
    from motovert.profiles import CosineBump
    from motovert.simulate import simulate_nonlinear

    # ValueError: could not convert string to float: 'x' (TypeError for None or 3.0)
    with pytest.raises(InputError) as info:
        simulate_nonlinear("quarter_car", road=CosineBump(0.03, 0.5), speed=10.0,
                           duration=0.05, feedback=lambda t, q, qd: returned)
    assert str(info.value) == f"feedback must return 1 force(s) [N] as numbers, got {returned!r}"


def test_an_empty_curve_file_name_is_named(tmp_path, capsys):
    path = tmp_path / "empty_name.toml"
    path.write_text(_sport_bike() + '[curves.damper_front]\nfile = ""\n')
    # it said: cannot read curves.damper_front file '.': Is a directory
    assert _one_line(capsys, ["modes", "--params", str(path)]) == (
        "motovert modes: error: curves.damper_front.file must be a path string, got ''")


@pytest.mark.parametrize(("option", "value"), [("--road-class", "D"), ("--speed", "30")])
def test_study_refuses_ride_options_without_the_ride_metrics(capsys, option, value):
    # the default metrics are the modes: the road and the speed were ignored, silently
    assert _one_line(capsys, ["study", "--samples", "4", "--vary", "k_sf=normal:2e4:1e3",
                              option, value]) == (
        f"motovert study: error: {option} does not apply to --metrics modes; it is for the "
        "ride metrics (--metrics ride or modes,ride)")


@pytest.mark.parametrize(("argv", "message"), [
    (["--outputs", "acc_s", "acc_s"], "--outputs names 'acc_s' more than once"),
    (["--inputs", "road_front", "road_front,road_rear"],
     "--inputs names 'road_front' more than once"),
])
def test_bode_refuses_a_signal_given_twice(capsys, argv, message):
    # each pair was printed (and put in the JSON) twice
    assert _one_line(capsys, ["bode", "--points", "10"] + argv) == (
        f"motovert bode: error: {message}")


# ------------------------------------------- study, tune, sensitivity on a set with hardware


def test_study_does_not_vary_a_key_its_curve_gives(tmp_path, capsys):
    path = _hardware_set(tmp_path)  # c_sf from [curves.damper_front], tangent 1000 N s/m
    # the samples of c_sf replaced the curve, silently
    assert _one_line(capsys, ["study", "--params", path, "--samples", "4", "--vary",
                              "c_sf=normal:1400:100"]) == (
        "motovert study: error: front suspension damping c_sf of 'damper.toml' is its "
        "suspension hardware's tangent (1000 [N s/m], from its curves): varying it would "
        "replace the curve; vary it in a set without that curve")


@pytest.mark.parametrize("argv", [
    ["study", "--samples", "4", "--seed", "1", "--vary", "k_sr=normal:24000:100"],
    ["sensitivity"],
])
def test_analyses_without_linearise_name_the_tangent_they_use(tmp_path, capsys, argv):
    # modes, bode and ride say which linearisation they used; these said nothing
    path = _hardware_set(tmp_path)
    assert main(argv + ["--params", path]) == 0
    assert capsys.readouterr().out.startswith(
        "linearisation: tangent at the static position (c_sf = 1000)\n")
    assert main(argv + ["--params", path, "--json"]) == 0
    info = _strict_json(capsys.readouterr().out)["linearisation"]
    assert info == {"linearisation": "tangent", "coefficients": {"c_sf": 1000.0}}


# ------------------------------------------------ study --metrics: a list, each name once


@pytest.mark.parametrize("metrics, message", [
    ("modes,,ride", "--metrics: item 2 of 'modes,,ride' is empty; give a comma-separated "
                    "list of modes, ride"),
    ("modes,", "--metrics: item 2 of 'modes,' is empty"),
    ("modes,modes", "--metrics names modes more than once: 'modes,modes'"),
])
def test_study_metrics_refuses_empty_and_repeated_items(capsys, metrics, message):
    line = _one_line(capsys, ["study", "--samples", "4", "--vary", "k_sf=normal:20000:1000",
                              "--metrics", metrics])
    assert line.startswith(f"motovert study: error: {message}")


def test_simulation_csv_goes_through_the_shared_atomic_writer(tmp_path):
    from motovert.errors import InputError
    from motovert.profiles import CosineBump
    from motovert.simulate import simulate

    res = simulate("quarter_car", "sport", road=CosineBump(0.01, 0.5), speed=10.0,
                   duration=0.2)
    with pytest.raises(InputError, match="cannot write simulation CSV .*: it is a directory"):
        res.to_csv(tmp_path)  # a folder is never written over
    path = res.to_csv(tmp_path / "run.csv")
    assert path.read_text(encoding="utf-8").splitlines()[0].startswith("t [s],")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.csv"]  # no temporary left


def test_tune_names_the_bound_that_cannot_be_analysed(capsys):
    line = _one_line(capsys, ["tune", "--vary", "k_sf", "--bounds", "k_sf=1e4:1e300"])
    assert line.startswith("motovert tune: error: the tuning box's upper corner "
                           "(k_sf = 1e+300) cannot be analysed: motorcycle parameter set")
    assert "too extreme for double precision" in line
