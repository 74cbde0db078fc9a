"""Tests of the ``motovert`` command: modes, equations, params, and its error contract.

The contract (motovert/cli/__init__.py): ``main(argv)`` returns the exit status; a bad
input gives exactly one line on stderr naming the culprit, a non-zero status (2) and no
traceback.  The results printed are the library's own (``modal_analysis(...).to_dict()``,
``ParameterSet.to_toml()``), so they are compared exactly.
"""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from motovert.cli import main
from motovert.modal import modal_analysis
from motovert.models import ParameterSet, get_model

MODE_KEYS = {"name", "undamped_frequency_hz", "natural_frequency_hz", "damped_frequency_hz",
             "damping_ratio", "shape", "energy", "mixed", "overdamped"}


def run(capsys, *argv):
    status = main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


def entry_point():
    """The installed ``motovert`` script: next to this interpreter first, then on PATH."""
    path = os.pathsep.join([str(Path(sys.executable).parent), os.environ.get("PATH", "")])
    found = shutil.which("motovert", path=path)
    assert found, "the motovert console script is not installed"
    return found


@pytest.fixture()
def negative_mass_file(tmp_path):
    text = get_model("motorcycle").params("sport").to_toml()
    path = tmp_path / "negative.toml"
    path.write_text(text.replace("m_s = 230.0", "m_s = -230.0"))
    return path


# ---------------------------------------------------------------------------------- modes


def test_modes_json_keys_and_values(capsys):
    status, out, err = run(capsys, "modes", "--json")
    assert (status, err) == (0, "")
    data = json.loads(out)
    assert set(data) == {"model", "params", "modes"}
    assert (data["model"], data["params"]) == ("motorcycle", "sport")
    for mode in data["modes"]:
        assert set(mode) == MODE_KEYS
    naturals = [m["natural_frequency_hz"] for m in data["modes"]]
    assert naturals == sorted(naturals)
    # exact: JSON floats round-trip, and the command prints the library's result
    assert data == modal_analysis("motorcycle", "sport").to_dict()


def test_modes_quarter_car(capsys):
    status, out, _ = run(capsys, "modes", "--model", "quarter_car", "--json")
    data = json.loads(out)
    assert status == 0
    assert data["model"] == "quarter_car"
    assert [m["name"] for m in data["modes"]] == ["bounce", "wheel hop"]
    assert set(data["modes"][0]["shape"]) == {"z_s", "z_u"}


def test_modes_with_a_parameter_file(capsys, tmp_path):
    model = get_model("motorcycle")
    values = {**model.params("sport").to_dict(), "k_sf": 26000.0}
    pset = ParameterSet(model.schema, values, name="stiff_fork")
    path = pset.save(tmp_path / "stiff_fork.toml")
    status, out, err = run(capsys, "modes", "--params", str(path), "--json")
    assert (status, err) == (0, "")
    data = json.loads(out)
    # A file is reported as that file, not as the set it was copied from (issue 11).
    assert data["params"] == "stiff_fork.toml"
    assert data == {**modal_analysis(model, pset).to_dict(), "params": "stiff_fork.toml"}
    assert data != modal_analysis(model, "sport").to_dict()


def test_modes_text_is_the_table(capsys):
    status, out, _ = run(capsys, "modes", "--params", "paper")
    assert status == 0
    assert out == modal_analysis("motorcycle", "paper").table() + "\n"


# ------------------------------------------------------------------------------- equations


def test_equations_contain_the_coordinates(capsys):
    status, out, _ = run(capsys, "equations")
    assert status == 0
    assert "coordinates z_s, theta, z_uf, z_ur" in out
    for name in ("z_s", "theta", "z_uf", "z_ur", "M = ", "K = ", "E_road = "):
        assert name in out


def test_equations_latex_contain_the_coordinates(capsys):
    status, out, _ = run(capsys, "equations", "--latex")
    assert status == 0
    for name in (r"\ddot{z}_{s}", r"\ddot{\theta}", r"\ddot{z}_{uf}", r"\ddot{z}_{ur}"):
        assert name in out


def test_equations_json_and_quarter_car(capsys):
    status, out, _ = run(capsys, "equations", "--model", "quarter_car", "--json")
    assert status == 0
    data = json.loads(out)
    assert data["model"] == "quarter_car"
    assert data["coordinates"] == ["z_s", "z_u"]
    assert set(data["linear"]) == {"M", "C", "K", "E_road", "E_road_vel", "E_force"}


# ---------------------------------------------------------------------------------- params


def test_params_lists_the_sets(capsys):
    status, out, _ = run(capsys, "params")
    assert status == 0
    names = [line.split()[0] for line in out.splitlines()[1:]]
    assert names == ["sport", "paper"]
    status, out, _ = run(capsys, "params", "--model", "quarter_car", "--json")
    assert json.loads(out)["sets"] == ["sport", "mathworks"]


@pytest.mark.parametrize(("model_name", "set_name"),
                         [("motorcycle", "paper"), ("motorcycle", "sport"),
                          ("quarter_car", "mathworks")])
def test_params_prints_toml_that_loads_back(capsys, model_name, set_name):
    status, out, _ = run(capsys, "params", set_name, "--model", model_name)
    assert status == 0
    model = get_model(model_name)
    back = ParameterSet.from_toml(model.schema, out)
    # exact: repr(float) in TOML round-trips
    assert back.to_dict() == model.params(set_name).to_dict()
    assert back.name == set_name


# ------------------------------------------------------------------------------ bad inputs


def _assert_one_line_error(status, out, err, culprit):
    assert status != 0
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert culprit in lines[0]
    assert "Traceback" not in err


def test_bad_toml_file_is_one_line(capsys, tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text("m_s = = 230\n")
    status, out, err = run(capsys, "modes", "--params", str(path))
    _assert_one_line_error(status, out, err, f"{path} is not valid TOML")


def test_unknown_set_is_one_line(capsys):
    status, out, err = run(capsys, "modes", "--params", "race")
    _assert_one_line_error(status, out, err, "unknown motorcycle parameter set 'race'")
    status, out, err = run(capsys, "params", "race")
    _assert_one_line_error(status, out, err, "'race'")


def test_negative_mass_in_a_file_is_one_line(capsys, negative_mass_file):
    status, out, err = run(capsys, "modes", "--params", str(negative_mass_file))
    _assert_one_line_error(status, out, err, "sprung mass m_s must be > 0 [kg], got -230.0")
    assert status == 2


def test_missing_file_is_one_line(capsys, tmp_path):
    path = tmp_path / "absent.toml"
    status, out, err = run(capsys, "modes", "--params", str(path))
    _assert_one_line_error(status, out, err, str(path))


def test_installed_entry_point_reports_one_line(tmp_path):
    # the quarter car keeps the subprocess quick (its graph formulates in a fraction of a s)
    text = get_model("quarter_car").params("sport").to_toml()
    path = tmp_path / "negative.toml"
    path.write_text(text.replace("m_s = 118.0", "m_s = -118.0"))
    proc = subprocess.run([entry_point(), "modes", "--model", "quarter_car", "--params",
                           str(path)], capture_output=True, text=True, timeout=120)
    _assert_one_line_error(proc.returncode, proc.stdout, proc.stderr,
                           "sprung mass m_s must be > 0 [kg], got -118.0")
    assert proc.returncode == 2


def test_python_dash_m_motovert_cli_runs():
    # motovert/cli/__init__.py ends in ``if __name__ == "__main__": sys.exit(main())``:
    # ``python -m motovert.cli`` is meant to work (it needs motovert/cli/__main__.py).
    proc = subprocess.run([sys.executable, "-m", "motovert.cli", "params", "paper",
                           "--model", "quarter_car"], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode != 0  # quarter_car has no 'paper' set
    assert proc.stderr.splitlines() == [
        "motovert params: error: unknown quarter_car parameter set 'paper'; built-in sets: "
        "sport, mathworks (or give a .toml file)"]


def test_python_dash_m_motovert_is_the_command():
    import subprocess
    import sys

    for module in ("motovert", "motovert.cli"):
        run = subprocess.run([sys.executable, "-m", module, "params"], capture_output=True,
                             text=True, timeout=300)
        assert run.returncode == 0, run.stderr
        assert "sport" in run.stdout
