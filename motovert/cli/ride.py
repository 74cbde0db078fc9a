"""``motovert ride``: random-road ride response on an ISO 8608 road at a speed."""

from motovert._defaults import DEFAULT_SPEED_M_S
from motovert.cli.common import (
    FREQ_RANGE_HZ,
    add_comfort_options,
    add_frequency_options,
    add_json,
    add_limits,
    add_linearise,
    add_model_options,
    add_out,
    check_budget,
    check_output,
    check_params,
    decades,
    emit_with_figure,
    frequency_band,
    linearise,
    number,
    refuse_inapplicable,
    with_linearisation,
)

__all__ = ["register", "METHOD_USES", "ROAD_USES", "BYTES_PER_POINT", "SECONDS_PER_POINT"]

#: Default spectral band [Hz] and log-grid density [1/decade] (motovert.ride's defaults).
FMIN_HZ, FMAX_HZ, POINTS_PER_DECADE = 0.05, 500.0, 1000

#: Memory [B] and time [s] per frequency of the spectral integration (complex responses
#: of ~20 outputs at two wheels, PSDs, the Wk weighting).
BYTES_PER_POINT, SECONDS_PER_POINT = 4000.0, 3e-5

#: Options each --method uses (any other given is refused).
METHOD_USES = {"spectral": ("fmin", "fmax", "points_per_decade", "band", "out"),
               "lyapunov": ("pade_order",)}
_METHOD_OPTIONS = {"fmin": "--fmin", "fmax": "--fmax", "points_per_decade": "--points-per-decade",
                   "band": "--band", "out": "--out", "pade_order": "--pade-order"}

#: Options each way of giving the road uses.
ROAD_USES = {"class": ("road_class", "bound"), "gd_n0": ("gd_n0",)}
_ROAD_OPTIONS = {"road_class": "--road-class", "bound": "--bound", "gd_n0": "--gd-n0"}


def register(sub):
    lo, hi = FREQ_RANGE_HZ
    p = sub.add_parser("ride", help="random-road RMS response and ride comfort (ISO 8608/2631)",
                       description="PSD and RMS of every output on an ISO 8608 road at a "
                       "speed (one road, rear wheel delayed by wheelbase/V), the ISO 2631 "
                       "Wk-weighted body acceleration and comfort, tyre load ratios and "
                       "lift-off probabilities. Refused before the run: a grid estimated to "
                       "need more than --max-memory or --max-time (about "
                       f"{BYTES_PER_POINT:g} B and {SECONDS_PER_POINT:g} s per frequency).")
    add_model_options(p)
    p.add_argument("--road-class", default=None, metavar="A..H",
                   help="ISO 8608 road class (default C, its geometric-mean Gd(n0))")
    p.add_argument("--gd-n0", type=number("road roughness Gd(n0)", "m^3"), default=None,
                   metavar="M3", help="road roughness Gd(n0) [m^3] instead of a class")
    p.add_argument("--bound", default=None, choices=("mean", "lower", "upper"),
                   help="class value: geometric mean (default) or a class bound")
    p.add_argument("--speed", type=number("forward speed V", "m/s", low=0, low_open=True),
                   default=DEFAULT_SPEED_M_S, metavar="V",
                   help=f"forward speed [m/s] (default {DEFAULT_SPEED_M_S:g})")
    p.add_argument("--method", default="spectral", metavar="spectral|lyapunov",
                   help="spectral integration with the exact delay (default) or the "
                        "Lyapunov cross-check with a Pade delay")
    add_frequency_options(p, FMIN_HZ, FMAX_HZ, POINTS_PER_DECADE, min_density=10)
    p.add_argument("--band", nargs=2, default=None, metavar=("LO", "HI"),
                   type=number("ride frequency band edge", "Hz", low=lo, high=hi),
                   help="deprecated spelling of --fmin LO --fmax HI [Hz]")
    p.add_argument("--pade-order", type=number("Pade order", "-", kind=int, low=1, high=40),
                   default=None, metavar="N",
                   help="Pade order of the delay for --method lyapunov (default: automatic, "
                        ">= 10)")
    add_linearise(p)
    add_out(p, "the PSD plot")
    add_limits(p)
    add_comfort_options(p)
    add_json(p)
    p.set_defaults(run=run)


def run(args):
    from motovert._validate import check_choice, check_positive
    from motovert.errors import InputError
    from motovert.road import road_class

    # options first, before any model is built
    check_choice(args.method, "ride method", tuple(METHOD_USES))
    refuse_inapplicable(args, "--method", args.method, METHOD_USES, _METHOD_OPTIONS)
    road = "gd_n0" if args.gd_n0 is not None else "class"
    refuse_inapplicable(args, "--road-class", road, ROAD_USES, _ROAD_OPTIONS,
                        labels={"class": "a road given by its class",
                                "gd_n0": "a road given by --gd-n0"})
    if args.band is not None and (args.fmin is not None or args.fmax is not None):
        raise InputError("--band is the old spelling of --fmin/--fmax: give one or the other")
    if args.band is not None:
        args.fmin, args.fmax = args.band
    gd_n0 = None if args.gd_n0 is None else check_positive(
        args.gd_n0, "Gd(n0)", "m^3", label="road roughness", error=InputError)
    cls = road_class("C" if args.road_class is None else args.road_class).name
    check_output(args.out)
    check_params(args.params)
    lo, hi = frequency_band(args, FMIN_HZ, FMAX_HZ, "ride frequency band")
    ppd = POINTS_PER_DECADE if args.points_per_decade is None else args.points_per_decade
    if args.method == "spectral":
        n = ppd * decades(lo, hi) + 1
        check_budget(args, f"a spectral ride integration over {n:.0f} frequencies",
                     nbytes=n * BYTES_PER_POINT, seconds=n * SECONDS_PER_POINT,
                     advice="use a lower --points-per-decade or a narrower band")

    from motovert.models import get_model
    from motovert.ride import ride_response

    model = get_model(args.model)
    args.road_class = cls
    pset, info, line = linearise(args, model, gd_n0=gd_n0)
    result = ride_response(
        model, pset, road_class=cls, gd_n0=gd_n0,
        bound=args.bound or "mean", speed=args.speed, method=args.method, band_hz=(lo, hi),
        points_per_decade=ppd, pade_order=args.pade_order,
        comfort_output=args.comfort_output, exposure_s=args.exposure)
    payload = {**result.to_dict(), **with_linearisation(info)}
    text = "\n".join(x for x in (line, result.table()) if x)
    emit_with_figure(args, payload, text, result.plot)
