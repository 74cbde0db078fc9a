"""The analyses run to the end, and the numbers they print are the library's own.

* Every ``analyses/*.py`` script runs in a subprocess (``sys.executable``,
  ``MPLBACKEND=Agg``) with ``--out`` a temporary folder, writes its figures and JSON,
  and its key printed numbers equal what the test recomputes directly through
  :func:`motovert.simulate.simulate`, :func:`motovert.ride.ride_response`,
  :func:`motovert.modal.modal_analysis` and :func:`motovert.active.compare`.
* Every ``analyses/notebooks/*.py`` (jupytext percent format) is converted with
  jupytext and executed with nbclient on the ``python3`` kernel, which must resolve to
  this interpreter (ipykernel's own kernelspec; ``jupyter_client`` maps its ``python``
  to ``sys.executable``), in a temporary working directory.

Tolerances: numbers parsed from printed text are compared to the printed precision
(half a unit of the last printed digit); numbers from the JSON files (full float
precision, same computation) to 1e-9 relative.
"""

import json
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from motovert.models import get_model
from motovert.profiles import CosineBump, Step
from motovert.simulate import simulate

ANALYSES = Path(__file__).resolve().parents[1] / "analyses"
SCRIPTS = sorted(ANALYSES.glob("*.py"))
NOTEBOOKS = sorted((ANALYSES / "notebooks").glob("*.py"))

# The road inputs the Section 6 script states (its docstring and CANDIDATES): the paper
# set at 10 m/s for 6 s by 1 ms.
SECTION6 = dict(speed=10.0, duration=6.0, dt=1e-3)
INPUT_A = CosineBump(0.05, 1.0, x0=1.0)
INPUT_C = Step(0.025, x0=1.0, rise_length=0.1)

_NUMBER = r"([-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?)"


def _env():
    env = dict(os.environ)
    env["MPLBACKEND"] = "Agg"
    return env


def _run(script, out):
    proc = subprocess.run([sys.executable, str(script), "--out", str(out)], capture_output=True,
                          text=True, env=_env(), timeout=300, cwd=out)
    assert proc.returncode == 0, f"{script.name} failed:\n{proc.stdout[-3000:]}\n{proc.stderr}"
    assert "done in" in proc.stdout.splitlines()[-1]
    return proc.stdout


def _close_to_printed(printed, value):
    """``printed`` (text) equals ``value`` to half a unit of its last digit."""
    decimals = len(printed.split(".")[1]) if "." in printed else 0
    assert abs(float(printed) - value) <= 0.5 * 10.0 ** -decimals + 1e-12 * abs(value), (
        printed, value)


def _section6_reference(profile):
    res = simulate(get_model("motorcycle"), "paper", road=profile, **SECTION6)
    return {"susp_force_front": res.peak("susp_force_front"),
            "susp_force_rear": res.peak("susp_force_rear"),
            "pitch": math.degrees(res.peak("theta")),
            "z_front": 1e3 * res.max("z_front"), "z_rear": 1e3 * res.min("z_rear")}


def test_the_analyses_exist():
    assert {"paper_section6.py", "frequency_studies.py"} <= {p.name for p in SCRIPTS}
    assert {"paper_section6.py", "frequency_studies.py"} <= {p.name for p in NOTEBOOKS}


@pytest.mark.parametrize("script", SCRIPTS, ids=[p.stem for p in SCRIPTS])
def test_script_runs_and_prints_the_library_numbers(script, tmp_path):
    stdout = _run(script, tmp_path)
    check = SCRIPT_CHECKS.get(script.name)
    if check is not None:
        check(stdout, tmp_path)


def _check_paper_section6(stdout, tmp_path):
    for name in ("figure4_suspension_forces.png", "figure5_pitch.png",
                 "figure6_displacements.png", "section6_input_A.png"):
        assert (tmp_path / name).stat().st_size > 10_000, name
    numbers = json.loads((tmp_path / "section6_numbers.json").read_text())

    # The stated input is the one recomputed here.
    assert numbers["primary"] == "A"
    assert numbers["candidates"]["A"]["road"] == INPUT_A.to_dict()
    assert numbers["candidates"]["C"]["road"] == INPUT_C.to_dict()
    assert numbers["candidates"]["B"]["front_only"] is True

    # The printed line of input A equals a direct simulate() call.
    ref = _section6_reference(INPUT_A)
    match = re.search(rf"input A: front suspension force peak {_NUMBER} N, rear {_NUMBER} N, "
                      rf"pitch {_NUMBER} deg, front displacement {_NUMBER} mm, rear {_NUMBER} mm",
                      stdout)
    assert match, stdout
    for printed, key in zip(match.groups(), ("susp_force_front", "susp_force_rear", "pitch",
                                             "z_front", "z_rear"), strict=True):
        _close_to_printed(printed, ref[key])
    # And so do the JSON numbers of inputs A and C (both wheels: simulate itself).
    for key, profile in (("A", INPUT_A), ("C", INPUT_C)):
        ref = _section6_reference(profile)
        got = numbers["candidates"][key]["peaks"]
        for k, v in ref.items():
            assert got[k] == pytest.approx(v, rel=1e-9), (key, k)
    # The first swing of input A: its first extremum, the largest value before 0.5 s.
    res = simulate(get_model("motorcycle"), "paper", road=INPUT_A, **SECTION6)
    first = numbers["candidates"]["A"]["first_extremum"]
    assert first["z_front"][1] == pytest.approx(1e3 * res["z_front"][res.t < 0.5].max(),
                                                rel=1e-9)
    assert first["z_rear"][1] == pytest.approx(1e3 * res["z_rear"][res.t < 0.5].min(), rel=1e-9)
    # The paper's numbers are printed beside ours, unchanged.
    assert numbers["paper"] == {"susp_force_front": 1900.0, "susp_force_rear": 1300.0,
                                "pitch": 0.75, "z_front": 21.0, "z_rear": -10.0}
    assert re.search(r"front suspension force peak\s+N\s+1900\s+1955", stdout)

    # The equations: the graph's matrices pass the Lagrangian check, the printed ones do not.
    assert numbers["lagrangian_check"] is True
    assert "graph-derived M, C, K equal the independent Lagrangian's: True" in stdout
    typos = {(t["matrix"], t["i"], t["j"]) for t in numbers["typos"]}
    assert {("K", 1, 1), ("K", 1, 3), ("K", 3, 3), ("C", 2, 2), ("C", 3, 3)} <= typos
    assert numbers["printed_model_max_real_pole"] > 1.0   # unstable as printed
    assert numbers["nonlinear_front_force_peak_N"] == pytest.approx(
        numbers["candidates"]["A"]["peaks"]["susp_force_front"], rel=1e-3)


def _check_frequency_studies(stdout, tmp_path):
    from motovert.active import compare
    from motovert.modal import modal_analysis
    from motovert.ride import ride_response

    for name in ("speed_sweep.png", "active_vs_passive.png", "sweep_k_sf.png", "sweep_k_sr.png",
                 "sweep_c_sf.png", "sweep_c_sr.png", "sweep_mass_ratio.png"):
        assert (tmp_path / name).stat().st_size > 10_000, name
    numbers = json.loads((tmp_path / "frequency_studies.json").read_text())
    bike = get_model("motorcycle")
    ride = ride_response(bike, "sport", road_class="C", speed=20.0)

    # The printed check line: the speed sweep at class C and 20 m/s is ride_response's a_w.
    match = re.search(rf"ride_sweep a_w\(C, 20 m/s\) = {_NUMBER}, ride_response {_NUMBER}",
                      stdout)
    assert match, stdout
    _close_to_printed(match.group(1), ride.weighted_acc_wk)
    _close_to_printed(match.group(2), ride.weighted_acc_wk)
    speed = numbers["speed"]
    i, j = speed["speeds_m_s"].index(20.0), speed["classes"].index("C")
    assert speed["weighted_acc_wk"][i][j] == pytest.approx(ride.weighted_acc_wk, rel=1e-9)
    # ISO 8608: the variance is proportional to Gd(n0), which quadruples per class.
    aw = np.array(speed["weighted_acc_wk"])
    assert np.allclose(aw[:, 1:] / aw[:, :-1], 2.0, rtol=1e-9)

    # The batched parameter study reproduces ride_response and modal_analysis at nominal:
    # same integrand, different grid and tail model, so 1e-4 (observed ~1e-5).
    check = numbers["parameters"]["check"]
    assert check["weighted_acc_wk_batched"] == pytest.approx(ride.weighted_acc_wk, rel=1e-4)
    assert check["max_rel_rms"] < 1e-4
    assert check["max_rel_frequency"] < 1e-9
    c_sr = numbers["parameters"]["c_sr"]
    k = int(np.argmin(np.abs(np.array(c_sr["x"]) - bike.params("sport")["c_sr"])))
    assert c_sr["weighted_acc_wk"][k] == pytest.approx(ride.weighted_acc_wk, rel=1e-4)
    modes = modal_analysis(bike, "sport")
    k_sf = numbers["parameters"]["k_sf"]
    k = int(np.argmin(np.abs(np.array(k_sf["x"]) - bike.params("sport")["k_sf"])))
    for m in modes.modes:
        assert k_sf["frequency_hz"][m.name][k] == pytest.approx(m.undamped_frequency_hz,
                                                                rel=1e-9)
    # The modal tables are modal_analysis's.
    assert numbers["modes"]["paper"] == json.loads(json.dumps(modal_analysis(bike, "paper")
                                                              .to_dict()))

    # Passive against active: the LQR row is compare()'s.
    lqr = compare(bike, "sport", "lqr", road_class="C", speed=20.0)
    assert numbers["active"]["lqr"]["weighted_acc_wk"] == pytest.approx(
        lqr.active_ride.weighted_acc_wk, rel=1e-9)
    assert numbers["active"]["passive"]["weighted_acc_wk"] == pytest.approx(
        ride.weighted_acc_wk, rel=1e-9)
    assert re.search(rf"lqr\s+{lqr.active_ride.weighted_acc_wk:.3f}\s", stdout)


SCRIPT_CHECKS = {"paper_section6.py": _check_paper_section6,
                 "frequency_studies.py": _check_frequency_studies}


# --------------------------------------------------------------------------- notebooks
def _execute_notebook(path, tmp_path):
    import ipykernel  # noqa: F401 - the kernel the notebooks run on
    import jupyter_client
    import jupytext
    import nbclient

    # The python3 kernel must be this interpreter (ipykernel's kernelspec says "python",
    # which jupyter_client replaces by sys.executable).
    cmd = jupyter_client.KernelManager(kernel_name="python3").format_kernel_cmd()
    assert os.path.samefile(cmd[0], sys.executable), (cmd, sys.executable)
    nb = jupytext.read(path)
    client = nbclient.NotebookClient(nb, kernel_name="python3", timeout=300,
                                     resources={"metadata": {"path": str(tmp_path)}})
    client.execute(env=_env())
    text = []
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        for output in cell.get("outputs", []):
            assert output.get("output_type") != "error", output
            if output.get("name") == "stdout":
                text.append(output["text"])
    return "".join(text)


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_runs_and_prints_the_library_numbers(notebook, tmp_path):
    stdout = _execute_notebook(notebook, tmp_path)
    check = NOTEBOOK_CHECKS.get(notebook.name)
    if check is not None:
        check(stdout)


def _check_notebook_paper_section6(stdout):
    match = re.search(rf"front suspension force peak \(input A\): {_NUMBER} N", stdout)
    assert match, stdout
    _close_to_printed(match.group(1), _section6_reference(INPUT_A)["susp_force_front"])
    assert "largest real part of the printed model's eigenvalues: +5." in stdout


def _check_notebook_frequency_studies(stdout):
    from motovert.ride import ride_response

    match = re.search(rf"a_w class C at 20 m/s: {_NUMBER} m/s\^2", stdout)
    assert match, stdout
    ride = ride_response("motorcycle", "sport", road_class="C", speed=20.0)
    _close_to_printed(match.group(1), ride.weighted_acc_wk)
    match = re.search(rf"batched a_w at the nominal damper: {_NUMBER} m/s\^2", stdout)
    assert match, stdout
    assert float(match.group(1)) == pytest.approx(ride.weighted_acc_wk, abs=1e-4)


NOTEBOOK_CHECKS = {"paper_section6.py": _check_notebook_paper_section6,
                   "frequency_studies.py": _check_notebook_frequency_studies}
