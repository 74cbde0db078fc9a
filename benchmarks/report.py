"""How long ``motovert report`` makes its user wait, against baselines of the same run.

Prints, best of ``--repeat`` (default 3), wall and CPU seconds of:

* ``motovert report`` as a user runs it (a fresh interpreter: import, compute, render,
  write), the number issue 12 asks to be <= 4 s wall on the 2-core development machine,
  with its figures drawn by forked children and the sections that need python-control
  computed by a forked worker (the default) and, as the baseline of the same run, all
  in one process (``MOTOVERT_FIGURE_JOBS=1``).  CPU is split into the report process's
  own and its children's (the worker, the figures drawn meanwhile); on 2 idle cores the
  wall time is at least half their sum;
* ``build_report`` in this process (imports done), figures drawn in this process;
* the analyses alone (the same calls the sections make, no rendering): the floor
  the report cannot go below without faster analyses;
* the report's figures drawn the new way (fixed layout, major grids, <= 300 points,
  plain tick labels, SVG with the text as text) and the old way (``tight_layout``,
  ``savefig(bbox_inches="tight")``, minor grids on every log axis, every point, PNG),
  from the same results;
* the imports the report's own process needs before its first section (numpy, sympy,
  matplotlib, scipy's linalg, special and optimize), in a fresh interpreter: they run
  one after another, so the report cannot finish sooner than they take plus half of
  the rest of its CPU on 2 cores.

CPU time is reported beside wall time because the machine is shared: wall time
under load says little, CPU time is what the code costs.  The load average is printed
before and after.  ``PYTHONDONTWRITEBYTECODE`` is dropped for the fresh processes (a
user's installed motovert has its bytecode compiled; without it every run compiles
~100 modules again, ~0.5 s).

Run from the repository root: ``python benchmarks/report.py [--repeat N]``.
"""

import argparse
import io
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def best(fn, repeat):
    """(wall, cpu) seconds, the best of ``repeat`` runs of ``fn()``."""
    walls, cpus = [], []
    for _ in range(repeat):
        w, c = time.perf_counter(), time.process_time()
        fn()
        walls.append(time.perf_counter() - w)
        cpus.append(time.process_time() - c)
    return min(walls), min(cpus)


_FRESH = """
import os, resource, sys
from motovert.cli import main, _nothing_left_running
status = main(["report", "--out", sys.argv[1], "--force", "--json"])
me = resource.getrusage(resource.RUSAGE_SELF)
kids = resource.getrusage(resource.RUSAGE_CHILDREN)
print("RUSAGE", me.ru_utime + me.ru_stime, kids.ru_utime + kids.ru_stime, flush=True)
if status == 0 and _nothing_left_running():  # as the console script leaves
    os._exit(0)
sys.exit(status)
"""


def cli_run(out, jobs=None):
    """``motovert report`` in a fresh process: wall [s], its own CPU [s], its children's CPU.

    The command line's own ``main`` and exit (the console script's), so wall is what a
    user waits for: interpreter start to process end.  The CPU figures are measured
    inside it (``getrusage`` of itself and of the children it drew figures in).
    """
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    if jobs is not None:
        env["MOTOVERT_FIGURE_JOBS"] = str(jobs)
    w = time.perf_counter()
    done = subprocess.run([sys.executable, "-c", _FRESH, out], check=True, env=env, cwd=ROOT,
                          capture_output=True, text=True)
    wall = time.perf_counter() - w
    line = next(t for t in done.stdout.splitlines() if t.startswith("RUSAGE"))
    _, own, children = line.split()
    return wall, float(own), float(children)


def best_cli(tmp, repeat):
    """Best of ``repeat`` of both ways, interleaved so both see the same load."""
    runs = {"parallel": [], "serial": []}
    for i in range(repeat):
        runs["parallel"].append(cli_run(str(Path(tmp) / f"p{i}")))
        runs["serial"].append(cli_run(str(Path(tmp) / f"s{i}"), jobs=1))
    return {k: tuple(min(r[j] for r in v) for j in range(3)) for k, v in runs.items()}


#: What the report's own process cannot start its sections without: the numbers (numpy,
#: scipy's linear algebra, special functions and optimiser), the equations (sympy), the
#: figures (matplotlib).  Imported one after another before any worker can share them.
_IMPORTS = ("import numpy, sympy, matplotlib.pyplot, scipy.linalg, scipy.special, "
            "scipy.optimize")


def import_floor(repeat):
    """(wall, cpu) of a fresh interpreter importing :data:`_IMPORTS`, best of ``repeat``."""
    walls, cpus = [], []
    env = {**os.environ}
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    for _ in range(repeat):
        w = time.perf_counter()
        done = subprocess.run(
            [sys.executable, "-c", _IMPORTS + "\nimport resource\nr = resource.getrusage("
             "resource.RUSAGE_SELF)\nprint(r.ru_utime + r.ru_stime)"],
            check=True, env=env, capture_output=True, text=True)
        walls.append(time.perf_counter() - w)
        cpus.append(float(done.stdout.split()[-1]))
    return min(walls), min(cpus)


def analyses():
    """The computations of the report's sections, without rendering."""
    from motovert.active import compare
    from motovert.frequency import transmissibility
    from motovert.modal import modal_analysis
    from motovert.profiles import CosineBump
    from motovert.ride import ride_response, ride_sweep
    from motovert.simulate import simulate

    model, params, v = "motorcycle", "sport", 20.0
    out = {"modes": modal_analysis(model, params),
           "per_wheel": transmissibility(model, params),
           "single": transmissibility(model, params, speed=v),
           "sweep": ride_sweep(model, params, speeds=[v], road_classes="ABCDE"),
           "ride": ride_response(model, params, road_class="C", speed=v)}
    road = CosineBump(0.03, 0.5, x0=1.0)
    duration = (1.0 + 0.5 + 1.4) / v + 1.5
    for kind in ("linear", "nonlinear"):
        out[kind] = simulate(model, params, road=road, speed=v, duration=duration, dt=1e-3,
                             nonlinear=kind == "nonlinear")
    out["active"] = compare(model, params, "lqr", road_class="C", speed=v)
    return out


def figures(results, old):
    """Draw and encode the report's result figures, the new way or the old way."""
    import matplotlib.pyplot as plt
    from matplotlib.ticker import LogFormatterSciNotation

    from motovert.models import get_model
    from motovert.plotting.frequency import bode_plot
    from motovert.plotting.modal import (
        mode_shape_vehicle_plot,
        pole_map_plot,
        vehicle_geometry,
    )
    from motovert.report.rendering import encode_figure

    bike = get_model("motorcycle")
    points = None if old else 300
    outs = ["acc_s", "weighted_acc_wk", "travel_front", "travel_rear", "z_s",
            "tire_force_front", "tire_force_rear"]
    figs = [bode_plot(results["per_wheel"], max_points=points),
            bode_plot(results["single"], phase=old, max_points=points),
            results["ride"].plot(outputs=outs, band_hz=None if old else (0.1, 100.0),
                                 road=True, weighting=True, max_points=points),
            results["linear"].plot(), results["nonlinear"].plot(), results["active"].plot(),
            mode_shape_vehicle_plot(results["modes"], vehicle_geometry(bike, "sport")),
            pole_map_plot(results["modes"])]
    for fig in figs:
        buf = io.BytesIO()
        if old:  # what the report did before: minor grids, tight layout, tight bbox
            for ax in fig.axes:
                if ax.get_yscale() == "log":  # mathtext labels 10^k, as before
                    ax.yaxis.set_major_formatter(LogFormatterSciNotation())
                if ax.get_xscale() == "log" or ax.get_yscale() == "log":
                    ax.minorticks_on()
                    ax.grid(True, which="both", lw=0.3)
            fig.tight_layout()
            fig.savefig(buf, format="png", dpi=100, bbox_inches="tight")
        else:  # as the report draws them (SVG, text as text)
            encode_figure(fig, 96)
        plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args(argv)
    n = max(args.repeat, 1)

    load_before = os.getloadavg()
    with tempfile.TemporaryDirectory() as tmp:
        cli_run(str(Path(tmp) / "warm"))  # compiles the bytecode once, as an install does
        cli = best_cli(tmp, n)
    imports = import_floor(n)
    from motovert.report import build_report

    previous = os.environ.get("MOTOVERT_FIGURE_JOBS")
    os.environ["MOTOVERT_FIGURE_JOBS"] = "1"  # in-process below: CPU of this process only
    try:
        build_report("motorcycle", "sport")  # warm: imports, lambdified models, font cache
        report = best(lambda: build_report("motorcycle", "sport"), n)
    finally:
        if previous is None:
            del os.environ["MOTOVERT_FIGURE_JOBS"]
        else:
            os.environ["MOTOVERT_FIGURE_JOBS"] = previous
    store = {}
    compute = best(lambda: store.update(analyses()), n)
    new = best(lambda: figures(store, old=False), n)
    old = best(lambda: figures(store, old=True), n)

    par, ser = cli["parallel"], cli["serial"]
    print(f"motovert report, motorcycle (sport), best of {n}; wall / CPU [s]")
    print(f"  motovert report, fresh process, worker + figure children  {par[0]:6.2f} / "
          f"{par[1]:5.2f} own + {par[2]:5.2f} children   goal <= 4 s wall")
    print(f"  baseline: the same, all in the process                    {ser[0]:6.2f} / "
          f"{ser[1]:5.2f} own   ratio wall {par[0] / ser[0]:.2f}, total CPU "
          f"{(par[1] + par[2]) / ser[1]:.2f}, floor on 2 idle cores "
          f"{(par[1] + par[2]) / 2:.1f} s")
    spare = par[1] + par[2] - imports[1]
    print(f"  the imports before any section (numpy, sympy, matplotlib, scipy), one after "
          f"another  {imports[0]:5.2f} / {imports[1]:5.2f}: the floor on 2 idle cores, these "
          f"then the rest of the CPU halved, is {imports[1] + spare / 2:.1f} s")
    print(f"  build_report (warm process)           {report[0]:7.2f} / {report[1]:6.2f}")
    print(f"  baseline: the analyses alone          {compute[0]:7.2f} / {compute[1]:6.2f}   "
          f"report / analyses = {report[1] / compute[1]:.2f}x CPU")
    print(f"  figures, new way                      {new[0]:7.2f} / {new[1]:6.2f}")
    print(f"  baseline: figures, old way            {old[0]:7.2f} / {old[1]:6.2f}   "
          f"new / old = {new[1] / old[1]:.2f}x CPU")
    print(f"  load average before: {', '.join(f'{x:.1f}' for x in load_before)}, now: "
          f"{', '.join(f'{x:.1f}' for x in os.getloadavg())} on {os.cpu_count()} CPUs")


if __name__ == "__main__":
    main()
