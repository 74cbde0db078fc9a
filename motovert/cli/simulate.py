"""``motovert simulate``: ride a model over a bump, step, sine, sweep, random or measured road."""

from motovert._defaults import DEFAULT_BUMP, DEFAULT_SPEED_M_S
from motovert.cli.common import (
    add_comfort_options,
    add_json,
    add_limits,
    add_model_options,
    check_budget,
    check_output,
    check_params,
    number,
    refuse_inapplicable,
)

__all__ = ["register", "ROADS", "DEFAULTS", "USES", "OUT_TYPES", "BYTES_PER_SAMPLE",
           "SECONDS_PER_SAMPLE", "NONLINEAR_SECONDS_PER_SECOND",
           "NONLINEAR_SECONDS_PER_STEP", "LIFT_OFF_LINES"]

#: Road kinds of ``--road``.
ROADS = ("bump", "step", "ramp", "sine", "sweep", "iso", "file")

#: Default ``--height`` [m], ``--length`` [m] and ``--x0`` [m] per road kind (None: see
#: the help).
DEFAULTS = {"bump": tuple(DEFAULT_BUMP), "step": (0.05, 0.0, 0.0), "ramp": (0.05, 1.0, 0.0),
            "sine": (0.01, 2.0, 0.0), "sweep": (0.01, None, 0.0), "iso": (None, None, None),
            "file": (None, None, None)}

#: The road options each ``--road`` kind uses; any other one given is refused.
USES = {"bump": ("height", "length", "x0"), "step": ("height", "length", "x0"),
        "ramp": ("height", "length", "x0"), "sine": ("height", "length", "x0"),
        "sweep": ("height", "length", "x0", "wavelength_start", "wavelength_end"),
        "iso": ("road_class", "seed"), "file": ("file",)}
_OPTIONS = {"height": "--height", "length": "--length", "x0": "--x0",
            "wavelength_start": "--wavelength-start", "wavelength_end": "--wavelength-end",
            "road_class": "--road-class", "seed": "--seed", "file": "--file"}

#: Suffixes of ``--out``: a figure or the time series.
OUT_TYPES = ("png", "pdf", "svg", "csv")

#: Memory [B] per time sample (states, outputs, road signals and their copies; measured
#: ~450 B), time [s] per sample of the linear path and per simulated second of the
#: nonlinear one (adaptive steps; measured 1-2 s on a loaded 2-core machine).
BYTES_PER_SAMPLE, SECONDS_PER_SAMPLE, NONLINEAR_SECONDS_PER_SECOND = 600.0, 1e-5, 1.0
#: Time [s] per step of the nonlinear integrator, which steps at most dt (its max_step):
#: measured 7e-4 s on a loaded 2-core machine (2e4 steps in 15 s), so a small --dt is
#: estimated by its steps, not its simulated seconds (--dt 1e-6 was estimated at 22 s and
#: ran for many minutes).
NONLINEAR_SECONDS_PER_STEP = 5e-4

#: Lift-off intervals printed one by one; more become a summary (all are in --json).
LIFT_OFF_LINES = 6

_ROAD_HELP = f"""\
road profile: bump (1 - cos bump of --height H and --length L starting at --x0, default
{DEFAULT_BUMP.height_m:g} m, {DEFAULT_BUMP.length_m:g} m and {DEFAULT_BUMP.x0_m:g} m: the
shared default bump of simulate, report and active), step (--height, sharp or with a
half-cosine rise over --length), ramp (rising --height over --length), sine (amplitude
--height, wavelength --length, default 0.01 m and 2 m), sweep (amplitude --height from
--wavelength-start to --wavelength-end over --length, default the whole run V T), iso (ISO
8608 random road of --road-class and --seed) or file (--file PATH: two columns x [m], h
[m]). Options another kind uses are refused."""


def register(sub):
    p = sub.add_parser(
        "simulate", help="time simulation over a road, linear or nonlinear",
        description="Ride a model over a road at constant speed: the front wheel is at "
                    "x = 0 at t = 0, the rear wheel meets every point (a + b)/V later. "
                    "Prints max, min and RMS of every output (deviations from the static "
                    "equilibrium) and the lift-off intervals (a summary when there are "
                    f"more than {LIFT_OFF_LINES}; all of them in --json). Refused before the "
                    "run: a run estimated to need more than --max-memory or --max-time "
                    f"(about {BYTES_PER_SAMPLE:g} B and {SECONDS_PER_SAMPLE:g} s per time "
                    f"sample, and {NONLINEAR_SECONDS_PER_SECOND:g} s per simulated second "
                    f"or {NONLINEAR_SECONDS_PER_STEP:g} s per time step, the larger, with "
                    "--nonlinear).")
    add_model_options(p)
    p.add_argument("--road", required=True, choices=ROADS, help=_ROAD_HELP)
    p.add_argument("--height", type=number("feature height H", "m"), default=None,
                   metavar="H",
                   help="feature height or amplitude [m] (negative: a pothole or a step down)")
    p.add_argument("--length", type=number("feature length L", "m"), default=None,
                   metavar="L", help="feature length, rise length or wavelength [m]")
    p.add_argument("--x0", type=number("feature start x0", "m"), default=None, metavar="X0",
                   help="where the feature starts [m] (default 1 for bump, 0 for the others)")
    p.add_argument("--wavelength-start", type=number("start wavelength", "m"), default=None,
                   metavar="LAMBDA", help="sweep: wavelength at the start [m] (default 10)")
    p.add_argument("--wavelength-end", type=number("end wavelength", "m"), default=None,
                   metavar="LAMBDA", help="sweep: wavelength at the end [m] (default 0.5)")
    p.add_argument("--speed", type=number("forward speed V", "m/s", low=0, low_open=True),
                   default=DEFAULT_SPEED_M_S, metavar="V",
                   help=f"forward speed [m/s] (default {DEFAULT_SPEED_M_S:g})")
    p.add_argument("--duration", type=number("simulation duration T", "s", low=0,
                                             low_open=True),
                   default=2.0, metavar="T", help="simulated time [s] (default 2)")
    p.add_argument("--dt", type=number("time step dt", "s", low=0, low_open=True),
                   default=1e-3, metavar="DT",
                   help="time step [s] (default 0.001; at most 1/(10 f) of the fastest mode)")
    p.add_argument("--road-class", default=None, metavar="C",
                   help="iso: ISO 8608 class A..H (default C, the class's geometric mean)")
    p.add_argument("--seed", type=number("random seed", "-", kind=int, low=0, high=2**32 - 1),
                   default=None, metavar="S", help="iso: seed of the random phases (default 0)")
    p.add_argument("--file", default=None, metavar="PATH",
                   help="file: the road profile, two columns x [m], h [m]")
    p.add_argument("--nonlinear", action="store_true",
                   help="integrate the nonlinear equations with unilateral tyres (solve_ivp)")
    p.add_argument("--absolute", action="store_true",
                   help="report absolute values (static loads and sag included)")
    add_comfort_options(p, exposure=False)
    p.add_argument("--out", default=None, metavar="FILE.png|FILE.csv",
                   help="also write the figure (.png, .pdf, .svg) or the time series (.csv)")
    add_limits(p)
    add_json(p)
    p.set_defaults(run=run)


def _check_file(path):
    import os
    from pathlib import Path

    from motovert.errors import InputError

    p = Path(path)
    if not p.exists():
        raise InputError(f"cannot read road profile file {path!r}: it does not exist")
    if not p.is_file():
        raise InputError(f"cannot read road profile file {path!r}: not a regular file")
    if not os.access(p, os.R_OK):
        raise InputError(f"cannot read road profile file {path!r}: permission denied")


def _profile(args):
    from motovert.errors import InputError
    from motovert.road import road_class
    from motovert.simulate import road_from_spec

    kind = args.road
    refuse_inapplicable(args, "--road", kind, USES, _OPTIONS)
    if kind == "file":
        if args.file is None:
            raise InputError("--road file needs --file PATH (two columns x [m], h [m])")
        _check_file(args.file)
        return road_from_spec("file", path=args.file)
    if kind == "iso":
        cls = road_class("C" if args.road_class is None else args.road_class).name
        return road_from_spec("iso", road_class=cls, seed=args.seed or 0)
    h_default, l_default, x0_default = DEFAULTS[kind]
    height = h_default if args.height is None else args.height
    length = l_default if args.length is None else args.length
    x0 = x0_default if args.x0 is None else args.x0
    if kind == "bump":
        return road_from_spec("bump", height=height, length=length, x0=x0)
    if kind == "step":
        return road_from_spec("step", height=height, rise_length=length, x0=x0)
    if kind == "ramp":
        return road_from_spec("ramp", height=height, length=length, x0=x0)
    if kind == "sine":
        return road_from_spec("sine", amplitude=height, wavelength=length, x0=x0)
    if length is None:
        length = args.speed * args.duration
    return road_from_spec("sweep", amplitude=height,
                          wavelength_start=10.0 if args.wavelength_start is None
                          else args.wavelength_start,
                          wavelength_end=0.5 if args.wavelength_end is None
                          else args.wavelength_end, length=length, x0=x0)


def _write(result, out):
    from pathlib import Path

    from motovert.cli.common import save_figure
    from motovert.errors import InputError

    if Path(out).suffix.lower() == ".csv":
        try:
            result.to_csv(out)
        except OSError as exc:
            raise InputError(f"cannot write --out {out!r}: {exc.strerror or exc}") from None
    else:
        from matplotlib.figure import Figure  # no pyplot: no GUI backend, nothing to close

        save_figure(result.plot(fig=Figure(figsize=(8, 7.8))), out)


def lift_off_summary(result):
    """The text table with many lift-off intervals summarised (per tyre: count, total,
    longest) instead of one line each."""
    lines = result.table(advice="rerun with --nonlinear").splitlines()
    if len(result.lift_off) <= LIFT_OFF_LINES:
        return "\n".join(lines)
    kept = [ln for ln in lines if not ln.startswith(("lift-off:", "linear tyre would pull"))]
    what = "lift-off" if result.nonlinear else "linear tyre would pull (lift-off)"
    for tyre in dict.fromkeys(item["tire"] for item in result.lift_off):
        items = [i for i in result.lift_off if i["tire"] == tyre]
        longest = max(items, key=lambda i: i["duration"])
        total = sum(i["duration"] for i in items)
        kept.append(f"{what}: {tyre} tyre {len(items)} times, {total:.4f} s in all, longest "
                    f"{longest['duration'] * 1e3:.1f} ms from {longest['start']:.4f} s "
                    "(every interval in --json)")
    return "\n".join(kept)


def run(args):
    from motovert.cli import emit
    from motovert.errors import InputError
    from motovert.simulate import simulate

    # options first, before any model is built
    profile = _profile(args)
    check_output(args.out, kinds=OUT_TYPES)
    check_params(args.params)
    if args.dt > args.duration:
        raise InputError(f"time step dt = {args.dt:g} s must not exceed the simulation "
                         f"duration T = {args.duration:g} s")
    samples = args.duration / args.dt + 1
    seconds = samples * SECONDS_PER_SAMPLE + (
        max(args.duration * NONLINEAR_SECONDS_PER_SECOND, samples * NONLINEAR_SECONDS_PER_STEP)
        if args.nonlinear else 0.0)
    check_budget(args, f"a {'nonlinear' if args.nonlinear else 'linear'} simulation of "
                 f"{args.duration:g} s at dt = {args.dt:g} s ({samples:.3g} samples)",
                 nbytes=samples * BYTES_PER_SAMPLE, seconds=seconds,
                 advice="shorten --duration or enlarge --dt")

    from motovert.models import get_model

    model = get_model(args.model)
    if args.comfort_output is not None:  # refuse before computing
        from motovert.comfort import check_comfort_output

        check_comfort_output(model, args.comfort_output)
    result = simulate(model, args.params, road=profile, speed=args.speed,
                      duration=args.duration, dt=args.dt, nonlinear=args.nonlinear,
                      absolute=args.absolute)
    text = lift_off_summary(result)
    payload = result.to_dict(comfort_output=args.comfort_output)
    comfort = result.comfort(args.comfort_output)
    if comfort is not None:
        text += "\n" + comfort.text()
    if args.out is not None:
        _write(result, args.out)
        text += f"\nwrote {args.out}"
        payload["csv" if args.out.lower().endswith(".csv") else "figure"] = args.out
    emit(args, payload, text)
