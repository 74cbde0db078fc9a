"""``motovert active``: a controller against the passive vehicle on an ISO road and a bump."""

import argparse

from motovert._defaults import DEFAULT_BUMP, DEFAULT_SPEED_M_S
from motovert.cli.common import (
    add_json,
    add_linearise,
    add_model_options,
    add_out,
    check_output,
    check_params,
    emit_with_figure,
    linearise,
    number,
    refuse_inapplicable,
    with_linearisation,
)

__all__ = ["register", "CHOICES", "USES"]

#: Controllers the command offers (semi-active forms are nonlinear: Python API only).
CHOICES = ("skyhook", "groundhook", "lqr", "lqg", "hinf")
ROAD_CLASSES = tuple("ABCDEFGH")

#: Options each controller uses (any other given is refused).
USES = {"skyhook": ("gain",), "groundhook": ("gain",), "lqr": (), "lqg": (), "hinf": ()}
_OPTIONS = {"gain": "--gain"}


def register(sub):
    p = sub.add_parser("active", help="design an active suspension and compare it with the "
                                      "passive one",
                       description="Design a controller and compare the closed loop with the "
                       "passive vehicle: poles, transmissibilities, ISO 8608 ride at --speed "
                       f"and the shared default bump ({DEFAULT_BUMP.height_m * 1e3:g} mm high, "
                       f"{DEFAULT_BUMP.length_m:g} m long, {DEFAULT_BUMP.x0_m:g} m ahead).")
    add_model_options(p)
    p.add_argument("--controller", required=True, choices=CHOICES,
                   help="skyhook, groundhook (ideal), lqr (full state), lqg (Kalman estimate "
                        "from travel and IMU), hinf (H-infinity output feedback)")
    p.add_argument("--road-class", default="C", choices=ROAD_CLASSES,
                   help="ISO 8608 road class, geometric mean of the class (default C)")
    p.add_argument("--speed", type=number("forward speed V", "m/s", low=0, low_open=True),
                   default=DEFAULT_SPEED_M_S, metavar="V",
                   help=f"speed V [m/s] (default {DEFAULT_SPEED_M_S:g})")
    p.add_argument("--gain", type=number("hook gain C", "N s/m"), default=None,
                   metavar="C",
                   help="skyhook/groundhook gain [N s/m] at every corner (default: see docs)")
    add_linearise(p)
    add_out(p, "the comparison figure")
    p.add_argument("--plot", default=None, metavar="FILE.png", help=argparse.SUPPRESS)
    add_json(p)
    p.set_defaults(run=run)


def run(args):
    from motovert.cli import say
    from motovert.errors import InputError, UnstableSystemError

    # options first, before any model is built
    refuse_inapplicable(args, "--controller", args.controller, USES, _OPTIONS)
    if args.plot is not None:
        if args.out is not None:
            raise InputError("--plot is the old spelling of --out: give one of them")
        args.out = args.plot
    check_output(args.out)
    check_params(args.params)
    if args.plot is not None:
        say("motovert active: warning: --plot is deprecated; use --out")

    from motovert.active import compare
    from motovert.models import get_model

    model = get_model(args.model)
    pset, info, line = linearise(args, model)
    options = {} if args.gain is None else {"gain": args.gain}
    result = compare(model, pset, args.controller, road_class=args.road_class,
                     speed=args.speed, **options)
    if result.stable is False:
        raise UnstableSystemError(f"the {args.controller} closed loop is unstable; it was not "
                                  "analysed" + (" and no figure was written" if args.out
                                                else ""))
    payload = {**result.to_dict(), **with_linearisation(info)}
    payload.pop("transmissibility", None)  # large arrays: the Python API has them
    text = "\n".join(x for x in (line, result.table()) if x)
    emit_with_figure(args, payload, text, lambda: _plot(result))


def _plot(result):
    """The comparison Figure, drawn on the non-interactive backend (no display needed)."""
    import matplotlib

    matplotlib.use("Agg")
    return result.plot()
