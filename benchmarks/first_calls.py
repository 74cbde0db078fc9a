"""Time what users wait for first: the first frequency response, a cold CLI, many parameter sets.

Run from the repository root::

    python benchmarks/first_calls.py             # every row, best of 5
    python benchmarks/first_calls.py --repeat 3

Rows (ratio = motovert / baseline; the goal of each in brackets):

1. **first frequency response** (<= 0.5): in a fresh process the motorcycle model is built
   (not timed), then ``motovert.frequency.frequency_response`` is timed on its first call,
   which sets up the numeric matrices and the output maps.  Baseline: in another fresh
   process, the same model's ``state_space`` with the same outputs is built (not timed) and
   ``control.frequency_response`` is timed on its first call, on the same frequencies.  Each
   side's warm time (the best of the calls after the first) is reported too.
2. **cold start** (<= 1.5): wall time of ``python -m motovert.cli modes --json`` against
   ``python -c "import numpy, sympy"``, each a fresh interpreter.
3. **numeric() over 10^5 parameter sets** (<= 1.5): ``VehicleModel.numeric`` with an array
   of 10^5 front spring stiffnesses (validated, evaluated, then the double-precision rule
   of ``motovert.models.conditioning``) against ``LinearModel.evaluate`` on the same
   values; CPU time, the two sides interleaved.

Each timing is the best of ``--repeat`` runs (fresh processes for rows 1 and 2, the two
sides of every row interleaved so they see the same load).
"""

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
OUTPUTS = ["z_s", "theta", "z_uf", "z_ur", "acc_s", "acc_theta", "travel_front", "travel_rear",
           "susp_force_front", "susp_force_rear", "tire_force_front", "tire_force_rear"]
N_FREQ = 1000

__all__ = ["first_frequency_response", "cold_start", "numeric_many", "main"]

# Both sides of row 1 run as scripts in fresh interpreters and print JSON times.
_OURS = """
import json, time, numpy as np
from motovert.frequency import frequency_response
from motovert.models import get_model
model = get_model("motorcycle")
f = np.geomspace(0.1, 100.0, {n})
times = []
for _ in range(4):
    t0 = time.perf_counter(); frequency_response(model, freq_hz=f, outputs={outputs!r})
    times.append(time.perf_counter() - t0)
print(json.dumps(times))
"""
_THEIRS = """
import json, time, numpy as np, control
from motovert.lti import state_space
from motovert.models import get_model
model = get_model("motorcycle")
sys_ = state_space(model, outputs={outputs!r})
w = 2 * np.pi * np.geomspace(0.1, 100.0, {n})
times = []
for _ in range(4):
    t0 = time.perf_counter(); control.frequency_response(sys_, w)
    times.append(time.perf_counter() - t0)
print(json.dumps(times))
"""


def _env():
    return {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}


def _script_times(source):
    out = subprocess.run([sys.executable, "-c", source], capture_output=True, text=True,
                         check=True, env=_env(), cwd=ROOT)
    return json.loads(out.stdout)


def first_frequency_response(repeat=5, outputs=OUTPUTS, n_freq=N_FREQ):
    """Best first-call and warm times [s] of both sides: dict with ``ours``, ``theirs``."""
    runs = {"ours": [], "theirs": []}
    for _ in range(repeat):  # interleaved, so both sides see the same load
        for key, source in (("ours", _OURS), ("theirs", _THEIRS)):
            runs[key].append(_script_times(source.format(n=n_freq, outputs=list(outputs))))
    return {key: (min(r[0] for r in rs), min(min(r[1:]) for r in rs))
            for key, rs in runs.items()}


def _wall(command):
    start = time.perf_counter()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL, env=_env(), cwd=ROOT)
    return time.perf_counter() - start


def cold_start(repeat=5):
    """Best wall times [s] of ``motovert modes --json`` and of importing numpy and sympy,
    interleaved so both sides see the same load."""
    ours, theirs = [], []
    for _ in range(repeat):
        theirs.append(_wall([sys.executable, "-c", "import numpy, sympy"]))
        ours.append(_wall([sys.executable, "-m", "motovert.cli", "modes", "--json"]))
    return {"ours": min(ours), "theirs": min(theirs)}


def numeric_many(repeat=5, n_sets=100_000):
    """First and best times [s] of ``numeric(k_sf=array)`` and best of ``evaluate``."""
    from motovert.models import get_model

    model = get_model("motorcycle")
    k = np.linspace(1.0e4, 3.0e4, n_sets)
    values = {**model.values(), "k_sf": k}
    times, base = [], []
    for _ in range(repeat):  # interleaved; CPU time (numpy here runs one thread)
        t0 = time.process_time()
        model.numeric(k_sf=k)
        times.append(time.process_time() - t0)
        t0 = time.process_time()
        model.linear.evaluate(values)
        base.append(time.process_time() - t0)
    return {"ours": (times[0], min(times)), "theirs": min(base), "n_sets": n_sets}


def main(repeat=5):
    """Print the three rows; return them as a dict."""
    rows = {}
    fr = first_frequency_response(repeat)
    rows["frequency"] = fr
    (o_first, o_warm), (t_first, t_warm) = fr["ours"], fr["theirs"]
    print(f"first frequency response ({len(OUTPUTS)} outputs x 4 inputs x {N_FREQ} "
          f"frequencies), best of {repeat} fresh processes:")
    print(f"  motovert frequency_response   first {o_first * 1e3:8.1f} ms   warm "
          f"{o_warm * 1e3:8.1f} ms")
    print(f"  control.frequency_response    first {t_first * 1e3:8.1f} ms   warm "
          f"{t_warm * 1e3:8.1f} ms")
    print(f"  ratio first {o_first / t_first:.2f} (goal <= 0.5), warm {o_warm / t_warm:.2f}")
    cs = cold_start(repeat)
    rows["cold_start"] = cs
    print(f"cold start, best of {repeat}: motovert modes --json {cs['ours']:.3f} s, "
          f"python -c 'import numpy, sympy' {cs['theirs']:.3f} s, ratio "
          f"{cs['ours'] / cs['theirs']:.2f} (goal <= 1.5)")
    nm = numeric_many(repeat)
    rows["numeric"] = nm
    first, best = nm["ours"]
    print(f"numeric() over {nm['n_sets']:.0e} parameter sets, best of {repeat}: "
          f"{best * 1e3:.1f} ms (first {first * 1e3:.1f} ms), LinearModel.evaluate "
          f"{nm['theirs'] * 1e3:.1f} ms, ratio {best / nm['theirs']:.2f} (goal <= 1.5)")
    return rows


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    main(parser.parse_args().repeat)
