"""Ctrl-C on every subcommand (issue 10): exit status 130, one line, no traceback, no file.

Each subcommand runs as a real process (``python -m motovert.cli``) in an empty folder
that is also where its outputs would go.  SIGINT arrives once the command is at work:
as soon as numpy is loaded in the process (seen in ``/proc/PID/maps``: the subcommand
imports its modules, numpy then sympy), or 2 s later (it builds the model or
computes), or, for ``report``, after its first progress line.  The processes run side
by side, so the test takes about as long as the slowest one.  Every one must still be
running when the signal arrives: the commands of the later signals are chosen to take
far longer (the nonlinear simulation is minutes long).
"""

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

#: (argv after ``motovert``, when to interrupt: seconds after numpy is loaded, or
#: "progress").
RUNS = [
    (["modes"], 0.0),
    (["equations"], 0.0),
    (["params", "sport"], 0.0),
    (["bode", "--out", "bode.png"], 0.0),
    (["ride", "--out", "psd.png"], 0.0),
    (["simulate", "--road", "bump", "--out", "run.csv"], 0.0),
    (["active", "--controller", "hinf", "--out", "cmp.png"], 0.0),
    (["report", "--out", "r"], 0.0),
    (["study", "--samples", "100", "--vary", "k_sf=normal:20000:1500", "--out", "h.png"], 0.0),
    (["sensitivity", "--out", "s.png"], 0.0),
    (["tune", "--out", "t.png"], 0.0),
    (["bode", "--points", "20000", "--out", "bode.png"], 2.0),
    (["ride", "--points-per-decade", "20000", "--out", "psd.png"], 2.0),
    (["simulate", "--road", "iso", "--nonlinear", "--duration", "300", "--out", "run.csv"],
     2.0),
    (["active", "--controller", "hinf", "--out", "cmp.png"], 2.0),
    (["tune", "--out", "t.png"], 2.0),
    (["report", "--out", "r"], "progress"),
    (["study", "--samples", "2000000", "--vary", "k_sf=normal:20000:1500", "--out", "h.png"],
     2.0),
]

pytestmark = pytest.mark.skipif(not Path("/proc/self/maps").exists(),
                                reason="needs /proc/PID/maps (Linux)")


def _numpy_loaded(pid):
    try:
        return "numpy" in Path(f"/proc/{pid}/maps").read_text()
    except OSError:  # the process has ended
        return True


def _start(argv, folder):
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
    return subprocess.Popen([sys.executable, "-m", "motovert.cli", *argv], cwd=folder, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _interrupt(proc, when, sent):
    """Send SIGINT at ``when``; return the stderr lines read before it ("progress")."""
    early = []
    if when == "progress":
        line = proc.stderr.readline()  # "[1/N] ..." once the report computes
        early.append(line.rstrip("\n"))
    else:
        deadline = time.monotonic() + 120
        while not _numpy_loaded(proc.pid) and time.monotonic() < deadline:
            time.sleep(0.01)
        time.sleep(when)
    sent.append(proc.poll() is None)  # still running when interrupted
    proc.send_signal(signal.SIGINT)
    return early


def test_ctrl_c_on_every_subcommand(tmp_path):
    from motovert.cli import SUBCOMMANDS

    assert {argv[0] for argv, _ in RUNS} == set(SUBCOMMANDS)
    folders = [tmp_path / f"run{i}" for i in range(len(RUNS))]
    procs, threads, sent, early = [], [], [[] for _ in RUNS], [[] for _ in RUNS]
    for (argv, when), folder, s, e in zip(RUNS, folders, sent, early, strict=True):
        folder.mkdir()
        proc = _start(argv, folder)
        procs.append(proc)
        t = threading.Thread(target=lambda p=proc, w=when, s=s, e=e: e.extend(
            _interrupt(p, w, s)))
        t.start()
        threads.append(t)
    failures = []
    for (argv, when), proc, t, folder, s, e in zip(RUNS, procs, threads, folders, sent, early,
                                                   strict=True):
        t.join(timeout=300)
        try:
            out, err = proc.communicate(timeout=120)
        except subprocess.TimeoutExpired:
            proc.kill()
            out, err = proc.communicate()
            failures.append(f"{argv}: did not stop after SIGINT")
            continue
        lines = [ln for ln in e if ln] + err.splitlines()
        if when == "progress":
            assert lines[0].startswith("[1/"), lines  # it was computing
            lines = [ln for ln in lines if not ln.startswith("[")]
        what = f"{' '.join(argv)} at {when}: status {proc.returncode}, stderr {lines}"
        if s != [True]:
            failures.append(f"{what}: it had finished before the signal")
        elif proc.returncode != 130 or lines != [f"motovert {argv[0]}: interrupted"]:
            failures.append(what)
        written = [p.name for p in folder.rglob("*")]
        if written:
            failures.append(f"{what}: left {written}")
    assert not failures, "\n".join(failures)


@pytest.mark.parametrize("where", ["import", "console"])
def test_ctrl_c_before_main(where):
    """KeyboardInterrupt while ``python -m motovert.cli`` imports, or around ``main``."""
    code = {"import": "import builtins, runpy\n"
                      "real = builtins.__import__\n"
                      "def imp(name, *a, **k):\n"
                      "    if name == 'motovert.cli' and a[2:] and 'console' in a[2]:\n"
                      "        raise KeyboardInterrupt\n"
                      "    return real(name, *a, **k)\n"
                      "builtins.__import__ = imp\n"
                      "runpy.run_module('motovert.cli', run_name='__main__')\n",
            "console": "import motovert.cli as cli\n"
                       "def main():\n"
                       "    raise KeyboardInterrupt\n"
                       "cli.main = main\n"
                       "cli.console()\n"}[where]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env=env, timeout=120)
    assert proc.returncode == 130
    assert proc.stderr.splitlines() == ["motovert: interrupted"]


def test_report_through_head_still_writes_the_report(tmp_path):
    """``motovert report 2>&1 | head -1``: the reader leaves after the first progress
    line; the report is still written and the exit status is 0 (issue 10)."""
    env = {**os.environ, "PYTHONPATH": str(ROOT), "MPLBACKEND": "Agg"}
    proc = subprocess.Popen([sys.executable, "-m", "motovert.cli", "report", "--model",
                             "quarter_car", "--out", "r"], cwd=tmp_path, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    first = proc.stdout.readline()
    proc.stdout.close()  # what `head -1` does
    assert proc.wait(timeout=600) == 0
    assert first.startswith("[1/")
    html = (tmp_path / "r" / "report.html").read_text(encoding="utf-8")
    assert html.startswith("<!DOCTYPE html>") and "quarter_car" in html
    assert json.loads((tmp_path / "r" / "report.json").read_text())["model"] == "quarter_car"
