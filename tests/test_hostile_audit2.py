"""Hostile-input audit, round 2: inputs that round 1 (tests/test_hostile_*.py) let through.

Each case is a value that used to end in an internal error, a generic "failed
numerically" line or a result holding inf; now it is bad input, refused in one line that
names the culprit, its unit and the valid range.
"""

import json
import math

import pytest

from motovert.cli import main
from motovert.errors import InputError


def _one_line(capsys, argv, status=2):
    """Run the command in-process: its status, nothing on stdout, one stderr line."""
    code = main(argv)
    out, err = capsys.readouterr()
    assert code == status, err
    assert out == "" and len(err.splitlines()) == 1 and "Traceback" not in err, err
    return err


# ------------------------------------------------------------------ daily exposure range


@pytest.mark.parametrize(("value", "fragment"), [
    ("1e-308", "daily exposure duration must be >= 1 [s], got 1e-308"),  # was inf in --json
    ("0.5", "daily exposure duration must be >= 1 [s], got 0.5"),
    ("86401", "daily exposure duration must be <= 86400 [s], got 86401.0"),
])
def test_cli_exposure_outside_a_day_is_refused(capsys, value, fragment):
    for command in (["ride"], ["ride", "--json"], ["report", "--model", "quarter_car"]):
        assert fragment in _one_line(capsys, command + ["--exposure", value])


def test_library_exposure_outside_a_day_is_refused():
    from motovert.comfort import estimated_vdv, health_guidance

    # eq. (B.1): the zone scales with sqrt(8 h / T), which overflowed for T = 1e-308 s
    for call in (lambda: health_guidance(1.0, 1e-308), lambda: estimated_vdv(1.0, 9e4)):
        with pytest.raises(InputError, match=r"daily exposure duration exposure must be "
                                             r"between 1 and 86400 \[s\]"):
            call()
    assert health_guidance(1.0, 86400.0)["within_figure"]  # a whole day is still accepted


def test_a_non_finite_json_value_is_a_numerical_error_not_an_internal_one(capsys, monkeypatch):
    import motovert.cli.modes as modes
    from motovert.cli import emit

    monkeypatch.setattr(modes, "run", lambda args: emit(args, {"a": {"b": [1.0, math.inf]}},
                                                        "text"))
    err = _one_line(capsys, ["modes", "--json"], status=1)
    assert "the result 'a.b.1' (inf) is not a finite number" in err
    assert "internal error" not in err


# --------------------------------------------------------------- road features on a scale


@pytest.mark.parametrize(("argv", "fragment"), [
    (["--road", "bump", "--height", "1e300"],
     "bump height h must be between -1e+06 and 1e+06 [m], got 1e+300"),
    (["--road", "bump", "--length", "1e-308"],
     "bump length L must be between 1e-06 and 1e+06 [m], got 1e-308"),
    (["--road", "bump", "--length", "1e308"],
     "bump length L must be between 1e-06 and 1e+06 [m], got 1e+308"),
    (["--road", "bump", "--x0", "1e308"],
     "bump start x0 must be between -1e+06 and 1e+06 [m], got 1e+308"),
    (["--road", "sweep", "--wavelength-start", "1e-308"],
     "sweep start wavelength lambda_start must be between 1e-06 and 1e+06 [m]"),
    (["--road", "step", "--length", "1e-308"],
     "step rise length L_r must be 0 or between 1e-06 and 1e+06 [m], got 1e-308"),
    (["--road", "sine", "--height", "1e7"],
     "sine amplitude A must be between 0 (excluded) and 1e+06 [m], got 1e+07"),
])
def test_road_features_beyond_double_precision_are_bad_input(capsys, argv, fragment):
    err = _one_line(capsys, ["simulate"] + argv + ["--json"])
    assert fragment in err and "failed numerically" not in err


def test_profiles_check_their_scale_in_the_library():
    from motovert.profiles import CosineBump, Step

    with pytest.raises(InputError, match=r"bump length L must be between 1e-06 and 1e\+06"):
        CosineBump(0.03, 1e-9)
    assert Step(0.05, rise_length=0.0).rise_length == 0.0  # a sharp step stays allowed
    assert CosineBump(1e6, 1e6, x0=-1e6).h == 1e6  # the limits themselves are accepted


# ------------------------------------------------------------ a speed too slow for a Bode


def test_bode_refuses_a_speed_whose_wheelbase_phase_is_not_resolved(capsys):
    err = _one_line(capsys, ["bode", "--speed", "1e-308", "--json"])
    assert "forward speed V must be >= 8.8e-10 [m/s] on this frequency grid (up to 100 Hz), " \
           "got 1e-308" in err
    assert main(["bode", "--speed", "1e-6", "--json"]) == 0  # slow, but resolved
    json.loads(capsys.readouterr().out)


# ------------------------------------------------- speeds that overflow the Pade state space


@pytest.mark.parametrize(("argv", "fragment"), [
    (["sensitivity", "--speed", "1e-308"],
     "the wheelbase delay tau = 1.4e+308 s is too long for a Pade state space"),
    (["tune", "--speed", "1e-308"],
     "the wheelbase delay tau = 1.4e+308 s is too long for a Pade state space"),
    (["sensitivity", "--speed", "1e308"],
     "the random-road response overflows double precision: speed V = 1e+308 m/s"),
])
def test_gradient_paths_name_the_speed_that_overflows(capsys, argv, fragment):
    err = _one_line(capsys, argv + ["--json"])
    assert fragment in err and "failed numerically" not in err


def test_pade_order_for_an_overflowing_delay_is_refused():
    from motovert.lti import pade_order_for

    with pytest.raises(InputError, match=r"needs order inf > 40"):
        pade_order_for(1.4e308, 100.0)
    assert pade_order_for(0.1, 100.0) == 11  # omega tau = 10 (exact in binary): ceil + 1


# --------------------------------------------------------- a local cluster that eats memory


def test_study_refuses_more_worker_processes_than_memory(capsys, monkeypatch):
    import motovert.cli.study as study

    def no_cluster(self):
        raise AssertionError("a cluster was started before the workers were checked")

    monkeypatch.setattr(study._client, "__enter__", no_cluster)
    err = _one_line(capsys, ["study", "--samples", "5", "--vary", "k_sf=uniform:1e4:3e4",
                             "--workers", "100000", "--json"])
    # 100000 processes x 150 MiB each: it used to start them and hang the machine
    assert "a local Dask cluster of 100000 worker processes needs about 1.5e+07 MiB of " \
           "memory, more than --max-memory 2048 MiB; use fewer --workers" in err


# ------------------------------------------------- the culprit of a set too extreme for floats

GRAPH = '''name = "qc"
ground = "Q"
nodes = ["S", "U", "P"]
body = "M_s"
edges = [
  {name = "N", type = "motion_driver", tail = "Q", head = "P", input = "road"},
  {name = "M_s", type = "mass", tail = "Q", head = "S", m = "m_s", coordinate = "z_s"},
  {name = "M_u", type = "mass", tail = "Q", head = "U", m = "m_u", coordinate = "z_u"},
  {name = "K_s", type = "spring_damper", tail = "U", head = "S", k = "k_s", c = "c_s", \
preload = "F_s"},
  {name = "K_t", type = "tire", tail = "P", head = "U", k = "k_t", preload = "F_t"},
  {name = "W_s", type = "force_driver", tail = "Q", head = "S", value = "WEIGHT"},
  {name = "W_u", type = "force_driver", tail = "Q", head = "U", value = "-m_u*g"},
]
[sets.base]
m_s = MASS
m_u = 22.0
k_s = 24000.0
c_s = 1800.0
k_t = 190000.0
'''


@pytest.mark.parametrize(("head", "weight", "mass", "fragment", "wrong"), [
    # g = 1e308 used to be blamed on "m_s = 155 [kg] ..., 1 times the default 155"
    ("g = 1e308\n", "-m_s*g", "155.0", "the most extreme value is g = 1e+308", "m_s = 155"),
    ("", "-m_s*g*1e308*1e308", "155.0",
     "every parameter is within 3 decades of its default and 30 of 1 in SI units, so an "
     "expression of the model", "m_s = 155"),
    ("", "-m_s*g", "1e308", "the most extreme value is m_s = 1e+308 [kg]", "times the default"),
])
def test_an_extreme_graph_file_names_the_real_culprit(tmp_path, capsys, head, weight, mass,
                                                       fragment, wrong):
    path = tmp_path / "qc.toml"
    path.write_text(head + GRAPH.replace("WEIGHT", weight).replace("MASS", mass))
    err = _one_line(capsys, ["modes", "--model", str(path), "--json"])
    assert "too extreme for double precision" in err and fragment in err and wrong not in err


# ------------------------------------------------------------ a report folder that loops


def test_report_into_a_symlink_loop_is_bad_input(tmp_path, capsys, monkeypatch):
    (tmp_path / "a").symlink_to(tmp_path / "b")
    (tmp_path / "b").symlink_to(tmp_path / "a")
    monkeypatch.chdir(tmp_path)
    before = sorted(p.name for p in tmp_path.iterdir())
    for out in ("a", "a/sub"):  # was: internal error: RuntimeError: Symlink loop
        err = _one_line(capsys, ["report", "--model", "quarter_car", "--out", out, "--json"])
        assert f"cannot write the report folder '{out}': " in err and "internal" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == before  # nothing left behind


# ------------------------------------------------------------- hostile Python API arguments


def test_an_integer_beyond_the_float_range_is_a_parameter_error():
    from motovert.errors import ParameterError
    from motovert.modal import modal_analysis
    from motovert.models import get_model

    bike = get_model("motorcycle")
    values = bike.params("sport").to_dict()
    for huge in (10**400, 10**100000):  # was OverflowError from float(); str() may refuse it
        with pytest.raises(ParameterError, match=r"front suspension stiffness k_sf must be "
                                                 r"finite \[N/m\], got a int beyond the float"):
            modal_analysis(bike, {**values, "k_sf": huge})


def test_ride_static_loads_must_be_a_mapping_of_known_keys():
    from motovert.ride import ride_response

    with pytest.raises(InputError, match=r"static_loads must map tyre-force outputs"):
        ride_response("quarter_car", static_loads=[1.0])  # was AttributeError: no .get
    # a misspelt key was ignored silently and the load taken from the equilibrium
    with pytest.raises(InputError, match=r"unknown static_loads key\(s\) frnt; valid: "):
        ride_response("motorcycle", static_loads={"frnt": 1000.0})


def test_simulate_forces_must_be_a_mapping():
    from motovert.profiles import CosineBump
    from motovert.simulate import simulate

    with pytest.raises(InputError, match=r"forces must map force inputs \(force_front, "
                                         r"force_rear\) to callables f\(t\) \[N\], got int 5"):
        simulate("motorcycle", road=CosineBump(0.03, 0.5), speed=20.0, duration=0.1,
                 forces=5)  # was TypeError: 'int' object is not iterable


def test_nonlinear_max_step_that_never_ends_is_refused_up_front():
    from motovert.profiles import CosineBump
    from motovert.simulate import simulate_nonlinear

    # 1e-300 s steps over 1 s: the integrator ran for ever
    with pytest.raises(InputError, match=r"largest integration step max_step must be >= "
                                         r"5e-08 \[s\] over T = 1 s \(at most 20000000 steps\), "
                                         r"got 1e-300"):
        simulate_nonlinear("quarter_car", road=CosineBump(0.03, 0.5), speed=20.0, duration=1.0,
                           max_step=1e-300)


def test_cli_nonlinear_tiny_dt_is_estimated_by_its_steps(capsys):
    # max_step = dt: 2e6 steps at ~5e-4 s each; it was estimated at 22 s and ran for minutes
    err = _one_line(capsys, ["simulate", "--road", "bump", "--nonlinear", "--dt", "1e-6",
                             "--json"])
    assert "a nonlinear simulation of 2 s at dt = 1e-06 s (2e+06 samples) would take about " \
           "1.02e+03 s, more than --max-time 600 s" in err


@pytest.mark.parametrize("name", ["a\\nb\\u001b[31m", "x" * 201])
def test_a_graph_file_name_that_would_rewrite_the_terminal_is_refused(tmp_path, capsys, name):
    path = tmp_path / "qc.toml"
    path.write_text(GRAPH.replace("WEIGHT", "-m_s*g").replace("MASS", "155.0")
                    .replace('name = "qc"', f'name = "{name}"'))
    err = _one_line(capsys, ["modes", "--model", str(path)])
    assert "a model name must be printable text of at most 200 characters" in err
    assert "\x1b" not in err  # shown escaped, never sent to the terminal
