"""Batched modes and ride, study memory and Dask scaling (issue 17), as ratios in one run.

Rows (each against a baseline measured in the same run):

* ``modal_batch`` of N sets (default 10^5), the numeric matrices built from the parameter
  arrays included, against ``numpy.linalg.eigvals`` alone on the prebuilt first-order state
  matrices of the same sets (goal <= 1.5x); a loop of ``modal_analysis`` on a subset for
  scale.
* ``ride_batch`` of N sets (default 10^4) against a loop of ``ride_response`` (goal >= 100x
  faster), both on the same outputs: those with a finite RMS on the road (the closed-form
  path), then all outputs (the absolute heights' band-limited numbers keep the spectral
  path).  The loop runs on ``--ride-loop`` sets (default 50) and its time per set is
  multiplied by N (``--full``: the whole loop).  Modes and ride: best of ``--repeat``
  (default 3), CPU time printed beside the wall time.
* Peak memory of ``run_study`` (modes) in fresh processes for a few sizes, from the kernel's
  peak resident set (``ru_maxrss`` of the child), and the bytes per sample of the line
  through them, extrapolated to 10^7 samples (``--full``: 10^7 measured).
* Dask: the same study of ``--dask-n`` samples (default 10^6) on a local cluster of 1 and 2
  worker processes, wall time and speed-up, and the overhead per task (a study of tiny
  chunks, its time less the compute of the same samples, per task).

OpenBLAS threads are set to 1 (unless OPENBLAS_NUM_THREADS is given): on the shared 2-core
machine its threads fight each other and the other jobs, and a small dgemm took 30x longer.
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402 - the thread count must be set before numpy loads
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
VARY = {"k_sf": "normal:20000:1500", "c_sr": "lognormal:1800:0.2", "m_s": "uniform:200:260"}


def _samples(model, n, seed=0, keys=("k_sf", "k_sr", "c_sf", "c_sr", "m_s", "I_y")):
    """Log-normal 10 % spreads of the keys the model has (all six on the motorcycle)."""
    rng = np.random.default_rng(seed)
    base = model.values()
    return {k: base[k] * np.exp(0.1 * rng.standard_normal(n)) for k in keys if k in base}


#: CPU seconds of every _timed call, in order (the machine is shared: wall time varies with
#: the other jobs' load, CPU time is the cost of the code; both are printed).
CPU = []


def _timed(fn):
    t, c = time.perf_counter(), time.process_time()
    out = fn()
    CPU.append(time.process_time() - c)
    return time.perf_counter() - t, out


def modal_row(n, repeat=1, loop_n=200, model_name="motorcycle"):
    """(batch s, eigvals s, loop-per-set s, batch CPU s, eigvals CPU s): best of ``repeat``,
    the batch and the baseline interleaved (the load of the shared machine changes)."""
    from motovert.modal import modal_analysis, modal_batch
    from motovert.models import get_model

    model = get_model(model_name)
    samples = _samples(model, n)
    modal_batch(model, samples={k: v[:100] for k, v in samples.items()})  # compile once
    numeric = model.linear.evaluate({**model.values(), **samples})
    M, C, K = numeric.M, numeric.C, numeric.K
    q = M.shape[-1]
    Minv = np.linalg.inv(M)
    A = np.zeros((n, 2 * q, 2 * q))
    A[:, :q, q:] = np.eye(q)
    A[:, q:, :q], A[:, q:, q:] = -Minv @ K, -Minv @ C
    t_eig, t_batch, c_eig, c_batch = [], [], [], []
    for _ in range(repeat):
        t_eig.append(_timed(lambda: np.linalg.eigvals(A))[0])
        c_eig.append(CPU[-1])
        t_batch.append(_timed(lambda: modal_batch(model, samples=samples))[0])
        c_batch.append(CPU[-1])
    base = model.params().to_dict()
    sets = [{**base, **{k: float(v[i]) for k, v in samples.items()}} for i in range(loop_n)]
    t_loop, _ = _timed(lambda: [modal_analysis(model, s) for s in sets])
    print(f"  CPU (best of {repeat}): modal_batch {min(c_batch):.2f} s, eigvals "
          f"{min(c_eig):.2f} s, ratio {min(c_batch) / min(c_eig):.2f}x; modal_analysis "
          f"{CPU[-1] / loop_n * 1e3:.2f} ms/set")
    return min(t_batch), min(t_eig), t_loop / loop_n


#: The motorcycle's outputs with a finite RMS on an ISO road (the rest, absolute heights,
#: are band-limited numbers that keep the spectral path).
FINITE = ["theta", "acc_s", "acc_theta", "travel_front", "travel_rear", "susp_force_front",
          "susp_force_rear", "tire_force_front", "tire_force_rear"]


def ride_row(n, loop_n, repeat, outputs):
    """(batch s, loop-per-set s) for ``outputs`` on both sides, best of ``repeat``; the CPU
    times printed."""
    from motovert.analysis.ride_batch import ride_batch
    from motovert.models import get_model
    from motovert.ride import ride_response

    model = get_model("motorcycle")
    samples = _samples(model, n, keys=("k_sf", "c_sf", "c_sr", "m_s"))
    ride_batch(model, samples={k: v[:4] for k, v in samples.items()}, outputs=outputs)
    ride_response(model, outputs=outputs)
    base = model.params().to_dict()
    sets = [{**base, **{k: float(v[i]) for k, v in samples.items()}} for i in range(loop_n)]
    t_batch, t_loop, c_batch, c_loop = [], [], [], []
    for _ in range(repeat):
        t_batch.append(_timed(lambda: ride_batch(model, samples=samples, outputs=outputs))[0])
        c_batch.append(CPU[-1] / n)
        t_loop.append(_timed(lambda: [ride_response(model, s, outputs=outputs)
                                      for s in sets])[0] / loop_n)
        c_loop.append(CPU[-1] / loop_n)
    cb, cl = min(c_batch), min(c_loop)
    print(f"  CPU (best of {repeat}): ride_batch {cb * 1e3:.3f} ms/set, ride_response "
          f"{cl * 1e3:.2f} ms/set, speed-up {cl / cb:.1f}x")
    return min(t_batch), min(t_loop)


_MEMORY_CHILD = """
import resource, sys, time
from motovert.study import run_study
t = time.perf_counter()
r = run_study("motorcycle", vary={vary!r}, samples={n}, seed=1)
r.summary(); r.correlation()
print(time.perf_counter() - t, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024)
"""


def memory_rows(sizes):
    """[(n, seconds, peak bytes)] of fresh processes."""
    rows = []
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    for n in sizes:
        out = subprocess.run([sys.executable, "-c", _MEMORY_CHILD.format(vary=VARY, n=n)],
                             capture_output=True, text=True, env=env, check=True)
        seconds, peak = out.stdout.split()
        rows.append((n, float(seconds), float(peak)))
    return rows


def dask_rows(n, overhead_tasks=400):
    """{workers: seconds} for the study of n samples, and the per-task overhead [s]."""
    from distributed import Client, LocalCluster

    from motovert.study import run_study

    out = {}
    for workers in (1, 2):
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                          dashboard_address=":0") as cluster, Client(cluster) as client:
            run_study("motorcycle", vary=VARY, samples=workers * 100, seed=1,
                      chunk_size=100, client=client)  # each worker builds its model once
            out[workers], _ = _timed(lambda c=client: run_study(
                "motorcycle", vary=VARY, samples=n, seed=1, client=c))
            if workers == 1:
                # tiny tasks: what a task costs beyond its compute
                t_tiny, _ = _timed(lambda c=client: run_study(
                    "motorcycle", vary=VARY, samples=overhead_tasks, seed=1, chunk_size=1,
                    client=c))
                t_local, _ = _timed(lambda: [run_study("motorcycle", vary=VARY, samples=1,
                                                       seed=1) for _ in range(overhead_tasks)])
                out["overhead"] = (t_tiny - t_local) / overhead_tasks
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--modal-n", type=int, default=100_000)
    p.add_argument("--modal-model", default="motorcycle",
                   help="the model of the modal row (e.g. motorcycle_inplane: a coupled M)")
    p.add_argument("--ride-n", type=int, default=10_000)
    p.add_argument("--ride-loop", type=int, default=50)
    p.add_argument("--memory-sizes", type=int, nargs="+", default=[100_000, 1_000_000])
    p.add_argument("--dask-n", type=int, default=1_000_000)
    p.add_argument("--repeat", type=int, default=3, help="best of N for modes and ride")
    p.add_argument("--skip", nargs="*", default=[], choices=["modal", "ride", "memory", "dask"])
    p.add_argument("--full", action="store_true",
                   help="the whole ride loop and a measured 10^7-sample study")
    a = p.parse_args(argv)
    print(f"OPENBLAS_NUM_THREADS={os.environ['OPENBLAS_NUM_THREADS']}, load average "
          f"{os.getloadavg()[0]:.1f}")
    try:
        return _rows(a)
    finally:
        print(f"load average at the end {os.getloadavg()[0]:.1f}")


def _rows(a):
    if "modal" not in a.skip:
        t_batch, t_eig, t_one = modal_row(a.modal_n, a.repeat, model_name=a.modal_model)
        print(f"modal_batch of {a.modal_n} {a.modal_model} sets (matrices built): "
              f"{t_batch:.2f} s; numpy "
              f"eigvals on prebuilt state matrices: {t_eig:.2f} s; ratio {t_batch / t_eig:.2f}x "
              f"(goal <= 1.5x); loop of modal_analysis {t_one * 1e3:.2f} ms/set "
              f"({t_one * a.modal_n / t_batch:.0f}x the batch)")
    if "ride" not in a.skip:
        loop = a.ride_n if a.full else a.ride_loop
        for label, outputs in (("outputs with a finite RMS", FINITE), ("all outputs", None)):
            t_batch, t_one = ride_row(a.ride_n, loop, a.repeat, outputs)
            print(f"ride_batch of {a.ride_n} sets, {label}: {t_batch:.2f} s "
                  f"({t_batch / a.ride_n * 1e3:.3f} ms/set); loop of ride_response "
                  f"{t_one * 1e3:.1f} ms/set (over {loop} sets); speed-up "
                  f"{t_one * a.ride_n / t_batch:.1f}x (goal >= 100x)")
    if "memory" not in a.skip:
        sizes = sorted(set(a.memory_sizes + ([10_000_000] if a.full else [])))
        rows = memory_rows(sizes)
        for n, seconds, peak in rows:
            print(f"run_study (modes) of {n} samples: {seconds:.1f} s, peak RSS "
                  f"{peak / 2**20:.0f} MiB")
        if len(rows) >= 2:
            (n0, _, p0), (n1, _, p1) = rows[0], rows[-1]
            per = (p1 - p0) / (n1 - n0)
            at = (p0 + per * (1e7 - n0)) / 2**30
            print(f"  {per:.0f} B per sample; at 10^7 samples {at:.2f} GiB (goal < 2 GB)")
    if "dask" not in a.skip:
        out = dask_rows(a.dask_n)
        print(f"Dask, {a.dask_n} samples: 1 worker {out[1]:.1f} s, 2 workers {out[2]:.1f} s, "
              f"speed-up {out[1] / out[2]:.2f}x; overhead per task {out['overhead'] * 1e3:.1f} "
              "ms")
    return 0


if __name__ == "__main__":
    sys.exit(main())
