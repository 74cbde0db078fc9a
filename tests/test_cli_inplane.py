"""Every subcommand with ``--model motorcycle_inplane`` (a cheap smoke test, in-process so
the model is formulated once), and the numbers the CLI states against closed forms."""

import json
import math

import pytest

from motovert.cli import main
from motovert.models import get_model

MODEL = ("--model", "motorcycle_inplane")


def run(capsys, *argv):
    status = main(list(argv))
    out, err = capsys.readouterr()
    assert status == 0, err
    return out


def test_modes(capsys):
    modes = json.loads(run(capsys, "modes", *MODEL, "--json"))["modes"]
    assert len(modes) == 4


def test_equations_state_the_wheel_rates_and_motion_ratio(capsys):
    payload = json.loads(run(capsys, "equations", *MODEL, "--json"))
    figures = payload["characteristics"]
    values = get_model("motorcycle_inplane").params().to_dict()
    # the closed form k_sf / cos^2(epsilon) (the sport set is tuned to 20 kN/m at the wheel)
    front = values["k_sf"] / math.cos(values["epsilon"]) ** 2
    assert figures["front wheel rate"]["value"] == pytest.approx(front, rel=1e-12)
    assert figures["rear motion ratio"]["value"] == pytest.approx(0.4218, abs=1e-4)
    assert payload["coordinates"] == ["z_s", "theta", "z_uf", "z_ur"]


def test_params_lists_every_key(capsys):
    out = run(capsys, "params", "motorcycle_inplane")
    for key, spec in get_model("motorcycle_inplane").schema.items():
        assert f"{key}" in out and f"[{spec.unit}]" in out


@pytest.mark.parametrize("argv", [
    ("bode", "--json"),
    ("ride", "--json"),
    ("simulate", "--road", "bump", "--duration", "0.5", "--json"),
    ("simulate", "--road", "bump", "--height", "0.08", "--duration", "0.5", "--nonlinear",
     "--json"),
    ("active", "--controller", "skyhook", "--json"),
])
def test_analyses_run(capsys, argv):
    payload = json.loads(run(capsys, argv[0], *MODEL, *argv[1:]))
    assert payload["model"] == "motorcycle_inplane"


def test_report(capsys, tmp_path):
    out = tmp_path / "inplane"
    run(capsys, "report", *MODEL, "--out", str(out))
    html = "".join(p.read_text(encoding="utf-8") for p in out.glob("*.html"))
    assert "front wheel rate" in html and "rear motion ratio" in html


def test_nonlinear_equations_agree_with_the_linear_model_on_a_small_bump():
    """On a 1 mm bump the exact equations stay within the linear regime: every output's
    peak agrees with the linear simulation's to 2 % of its range (the nonlinear terms are
    of the order amplitude / geometry ~ 1e-3 relative; RK45 at rtol 1e-6 adds far less)."""
    import numpy as np

    from motovert.profiles import CosineBump
    from motovert.simulate import simulate

    bike = get_model("motorcycle_inplane")
    road = CosineBump(0.001, 0.5)
    runs = [simulate(bike, road=road, speed=10.0, duration=0.8, nonlinear=flag)
            for flag in (False, True)]
    for name in ("z_s", "theta", "z_uf", "z_ur", "travel_rear", "tire_force_front"):
        lin, non = (np.asarray(r.outputs[name]) for r in runs)
        scale = np.ptp(lin)
        assert np.max(np.abs(non - lin)) < 0.02 * scale, name
