"""Benchmark the analytic ride gradients and the tuning run against finite differences.

Run from the repository root::

    python benchmarks/tuning.py              # motorcycle, the four suspension parameters
    python benchmarks/tuning.py --repeat 5

1. One gradient of the ride metrics (a_w, tyre-load ratios, travel) with respect to the
   ``k_sf, k_sr, c_sf, c_sr`` of the motorcycle: analytic
   (:class:`motovert.analysis.ride_gradient.RideGradient`, one evaluation with its
   differentiated Lyapunov equations) against central finite differences of the same
   metrics (1 + 2 x 4 evaluations of the values alone) and against central finite
   differences of :func:`motovert.ride.ride_response` (the spectral ride, 2 x 4 calls).
2. ``tune("motorcycle")``, the default run of ``motovert tune``, with the model built
   beforehand, wall and CPU time.

Times are the best of ``--repeat`` runs; ratios > 1 mean the analytic route is faster.
The machine is shared, so the CPU column is the cost of the code.
"""

import argparse
import time

from motovert.analysis.ride_gradient import RideGradient
from motovert.analysis.tuning import tune
from motovert.models import get_model
from motovert.ride import ride_response

VARY = ("k_sf", "k_sr", "c_sf", "c_sr")


def best(fn, repeat):
    """(best wall [s], best CPU [s], last result) of ``repeat`` calls."""
    walls, cpus, out = [], [], None
    for _ in range(repeat):
        w, c = time.perf_counter(), time.process_time()
        out = fn()
        walls.append(time.perf_counter() - w)
        cpus.append(time.process_time() - c)
    return min(walls), min(cpus), out


def gradient_benchmark(repeat=3, model_name="motorcycle", vary=VARY, h=1e-4):
    """Times [s] of the three gradient routes and the largest relative disagreement."""
    model = get_model(model_name)
    values = model.params().to_dict()
    gradient = RideGradient(model)
    gradient.evaluate(values, vary)  # compile once, as a tuning run does

    def own_fd():
        out = {}
        for p in vary:
            up = gradient.evaluate({**values, p: values[p] * (1 + h)}).value
            down = gradient.evaluate({**values, p: values[p] * (1 - h)}).value
            out[p] = (up["weighted_acc_wk"] - down["weighted_acc_wk"]) / (2 * h * values[p])
        gradient.evaluate(values)
        return out

    def ride_fd():
        out = {}
        for p in vary:
            up = ride_response(model, {**values, p: values[p] * (1 + h)})
            down = ride_response(model, {**values, p: values[p] * (1 - h)})
            out[p] = (up.weighted_acc_wk - down.weighted_acc_wk) / (2 * h * values[p])
        return out

    t_an, c_an, analytic = best(lambda: gradient.evaluate(values, vary), repeat)
    t_fd, c_fd, fd = best(own_fd, repeat)
    t_ride, c_ride, ride = best(ride_fd, max(1, repeat // 2))
    grad = dict(zip(vary, analytic.grad["weighted_acc_wk"], strict=True))
    error = max(abs(grad[p] - ref[p]) / abs(grad[p]) for ref in (fd, ride) for p in vary)
    return {"analytic": (t_an, c_an), "fd_metrics": (t_fd, c_fd), "fd_ride": (t_ride, c_ride),
            "max_rel_disagreement": float(error)}


def tune_benchmark(repeat=1, model_name="motorcycle", n_points=7):
    """Wall and CPU time [s] of a tuning run (model built first) and its front's size."""
    get_model(model_name)
    wall, cpu, result = best(lambda: tune(model_name, n_points=n_points), repeat)
    return {"wall": wall, "cpu": cpu, "points": len(result.pareto)}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    g = gradient_benchmark(args.repeat)
    print("gradient of the ride metrics wrt k_sf, k_sr, c_sf, c_sr (motorcycle, road C, "
          "20 m/s)")
    print(f"{'route':<34}{'wall [s]':>10}{'CPU [s]':>10}{'CPU ratio':>11}")
    for key, label in (("analytic", "analytic (differentiated Lyapunov)"),
                       ("fd_metrics", "central FD, same metrics"),
                       ("fd_ride", "central FD of ride_response")):
        wall, cpu = g[key]
        print(f"{label:<34}{wall:>10.4f}{cpu:>10.4f}{cpu / g['analytic'][1]:>11.1f}")
    print(f"largest relative disagreement of d a_w/dp: {g['max_rel_disagreement']:.2e}")
    t = tune_benchmark(1)
    print(f"tune('motorcycle'), default 7 levels: {t['wall']:.2f} s wall, {t['cpu']:.2f} s "
          f"CPU, {t['points']} Pareto points")


if __name__ == "__main__":
    main()
