"""Benchmark the frequency response and the ride sweep against python-control and plain loops.

Run from the repository root::

    python benchmarks/ride.py            # baselines of the sweep timed on a subset
    python benchmarks/ride.py --full     # every baseline on the full grid (slow)

1. A 4-input x 12-output frequency response of the motorcycle on 10,000 frequencies:
   motovert from the second-order form (one batched solve) and from a named state space
   (vectorised resolvent), python-control's ``frequency_response`` on the same state space,
   and a plain Python loop over frequencies (one solve each).
2. A ride sweep, 100 speeds x 8 ISO 8608 classes: ``ride_sweep`` (one call) against a
   plain loop of ``ride_response`` calls and a python-control route (its
   ``frequency_response`` of the per-wheel system for each speed, exact delay, trapezoid
   per class).  Without ``--full`` the baselines run on every 10th speed and their time is
   scaled by 10 (they are linear in the number of speeds).

Times are the best of several runs for motovert (single runs for the slow baselines);
ratios > 1 mean motovert is faster.  The machine's load shows in the absolute numbers.
"""

import argparse
import time

import control
import numpy as np

from motovert import road
from motovert.frequency import frequency_response
from motovert.lti import state_space
from motovert.models import get_model
from motovert.ride import ride_frequency_grid, ride_response, ride_sweep

OUTPUTS = ["z_s", "theta", "z_uf", "z_ur", "acc_s", "acc_theta", "travel_front", "travel_rear",
           "susp_force_front", "susp_force_rear", "tire_force_front", "tire_force_rear"]


def best(fn, repeat=5):
    """(best wall time [s], last result) of ``repeat`` calls."""
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def plain_loop(model, freq_hz):
    """The second-order solve, one frequency at a time (n_out, n_in, n_freq)."""
    num = model.numeric()
    maps = model.output_maps(num)
    rows = [model.output_names.index(o) for o in OUTPUTS]
    Y = {k: v[rows] for k, v in maps.items()}
    E = np.hstack([num.E_road, num.E_force])
    direct = np.hstack([Y["road"], Y["force"]])
    out = np.empty((len(rows), E.shape[1], freq_hz.size), dtype=complex)
    for k, f in enumerate(freq_hz):
        s = 2j * np.pi * f
        Q = np.linalg.solve(num.K + s * num.C + s**2 * num.M, E)
        out[:, :, k] = (Y["q"] + s * Y["qd"] + s**2 * Y["qdd"]) @ Q + direct
    return out


def frequency_benchmark(n_freq=10_000, repeat=5):
    """Time the four routes; returns a dict of times [s] and the largest deviation [-]."""
    model = get_model("motorcycle")
    f = np.geomspace(0.05, 500.0, n_freq)
    sys = state_space(model, outputs=OUTPUTS)
    frequency_response(model, freq_hz=f[:10], outputs=OUTPUTS)  # warm the lambdified maps
    t_model, ours = best(lambda: frequency_response(model, freq_hz=f, outputs=OUTPUTS), repeat)
    t_ss, ours_ss = best(lambda: frequency_response(sys, freq_hz=f), repeat)
    t_ct, ref = best(lambda: control.frequency_response(sys, 2 * np.pi * f), max(1, repeat // 2))
    t_loop, loop = best(lambda: plain_loop(model, f), 1)
    scale = np.abs(ref.complex).max(axis=-1, keepdims=True)
    error = max(np.max(np.abs(x - ref.complex) / scale) for x in
                (ours.complex, ours_ss.complex, loop))
    return {"n_in": len(sys.input_labels), "n_out": len(OUTPUTS), "n_freq": n_freq,
            "model": t_model, "state_space": t_ss, "control": t_ct, "loop": t_loop,
            "error": float(error)}


def print_frequency(r):
    print(f"frequency response: {r['n_in']} inputs x {r['n_out']} outputs x {r['n_freq']} "
          f"frequencies (max deviation from python-control {r['error']:.1e})")
    print(f"  motovert, second-order form  {r['model'] * 1e3:9.1f} ms")
    print(f"  motovert, state space        {r['state_space'] * 1e3:9.1f} ms")
    print(f"  python-control               {r['control'] * 1e3:9.1f} ms   ratio to motovert "
          f"{r['control'] / r['model']:6.1f} (second order), "
          f"{r['control'] / r['state_space']:6.1f} (state space)")
    print(f"  plain loop over frequencies  {r['loop'] * 1e3:9.1f} ms   ratio to motovert "
          f"{r['loop'] / r['model']:6.1f}")


def control_route(model, speeds, classes):
    """A python-control user's sweep: FR per speed, exact delay, trapezoid per class."""
    sys = state_space(model, inputs=["road_front", "road_rear"], outputs=OUTPUTS)
    f = ride_frequency_grid()
    L = model.wheelbase_value()
    out = np.empty((speeds.size, len(classes), len(OUTPUTS)))
    for i, V in enumerate(speeds):
        H = control.frequency_response(sys, 2 * np.pi * f).complex
        Hs = H[:, 0] + H[:, 1] * np.exp(-2j * np.pi * f * L / V)
        for j, c in enumerate(classes):
            G = road.temporal_psd(f, V, c)
            out[i, j] = np.sqrt(np.trapezoid(np.abs(Hs) ** 2 * G, f, axis=-1))
    return out


def sweep_benchmark(n_speeds=100, every=10, repeat=5):
    """Time the sweep and its baselines (on every ``every``-th speed, scaled up)."""
    model = get_model("motorcycle")
    speeds = np.linspace(5.0, 50.0, n_speeds)
    classes = list("ABCDEFGH")
    ride_sweep(model, speeds=speeds[:2], road_classes="A")  # warm up
    t_sweep, sweep = best(lambda: ride_sweep(model, speeds=speeds, road_classes=classes),
                          repeat)
    sub = speeds[::every]
    factor = speeds.size / sub.size

    def loop():
        return [[ride_response(model, road_class=c, speed=V) for c in classes] for V in sub]

    t_loop, rides = best(loop, 1)
    t_ct, ct = best(lambda: control_route(model, sub, classes), 1)
    finite = [o for o in OUTPUTS if o not in sweep.band_limited]
    dev_loop = max(abs(rides[k][j].rms[o] / sweep.rms[o][k * every, j] - 1)
                   for k in range(sub.size) for j in range(len(classes)) for o in finite)
    # the python-control route integrates the band only (no tails): compare the band
    # integral, i.e. the outputs whose tails are negligible (accelerations, travel, springs)
    relative = [OUTPUTS.index(o) for o in finite if o.startswith(("acc", "travel", "susp"))]
    dev_ct = max(abs(ct[k, j, i] / sweep.rms[OUTPUTS[i]][k * every, j] - 1)
                 for k in range(sub.size) for j in range(len(classes)) for i in relative)
    return {"n_speeds": n_speeds, "n_classes": len(classes), "n_outputs": len(sweep.rms),
            "sweep": t_sweep, "loop": t_loop * factor, "control": t_ct * factor,
            "factor": factor, "error_loop": float(dev_loop), "error_control": float(dev_ct)}


def print_sweep(r):
    print(f"ride sweep: {r['n_speeds']} speeds x {r['n_classes']} classes, {r['n_outputs']} "
          f"outputs (deviation: loop {r['error_loop']:.1e}, python-control route "
          f"{r['error_control']:.1e})")
    note = "" if r["factor"] == 1 else f"   (timed on 1/{r['factor']:g} of the speeds)"
    print(f"  motovert ride_sweep          {r['sweep'] * 1e3:9.1f} ms")
    print(f"  plain loop of ride_response  {r['loop'] * 1e3:9.1f} ms   ratio "
          f"{r['loop'] / r['sweep']:6.1f}{note}")
    print(f"  python-control per speed     {r['control'] * 1e3:9.1f} ms   ratio "
          f"{r['control'] / r['sweep']:6.1f}{note}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--full", action="store_true", help="run every baseline in full")
    args = parser.parse_args()
    freq = frequency_benchmark()
    print_frequency(freq)
    print()
    sweep = sweep_benchmark(every=1 if args.full else 10)
    print_sweep(sweep)
    print()
    fast = freq["model"] <= freq["control"] and freq["state_space"] <= freq["control"]
    print(f"target 'no slower than python-control': {'met' if fast else 'MISSED'}")
    print(f"target 'sweep under a second':          {'met' if sweep['sweep'] < 1 else 'MISSED'}")


if __name__ == "__main__":
    main()
