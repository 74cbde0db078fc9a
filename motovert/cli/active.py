"""``motovert active``: a controller against the passive vehicle on an ISO road and a bump."""

from motovert.cli.common import add_json, add_model_options, save_figure

__all__ = ["register"]

#: Controllers the command offers (semi-active forms are nonlinear: Python API only).
CHOICES = ("skyhook", "groundhook", "lqr", "lqg", "hinf")
ROAD_CLASSES = tuple("ABCDEFGH")


def register(sub):
    p = sub.add_parser("active", help="design an active suspension and compare it with the "
                                      "passive one")
    add_model_options(p)
    p.add_argument("--controller", required=True, choices=CHOICES,
                   help="skyhook, groundhook (ideal), lqr (full state), lqg (Kalman estimate "
                        "from travel and IMU), hinf (H-infinity output feedback)")
    p.add_argument("--road-class", default="C", choices=ROAD_CLASSES,
                   help="ISO 8608 road class, geometric mean of the class (default C)")
    p.add_argument("--speed", type=float, default=20.0, help="speed V [m/s] (default 20)")
    p.add_argument("--gain", type=float, default=None, metavar="C",
                   help="skyhook/groundhook gain [N s/m] at every corner (default: see docs)")
    p.add_argument("--plot", default=None, metavar="FILE.png",
                   help="also save the comparison figure")
    add_json(p)
    p.set_defaults(run=run)


def run(args):
    from motovert.active import compare
    from motovert.cli import emit
    from motovert.errors import InputError, UnstableSystemError

    options = {}
    if args.gain is not None:
        if args.controller not in ("skyhook", "groundhook"):
            raise InputError(f"--gain applies to skyhook and groundhook, not {args.controller}")
        options["gain"] = args.gain
    result = compare(args.model, args.params, args.controller, road_class=args.road_class,
                     speed=args.speed, **options)
    payload = result.to_dict()
    payload.pop("transmissibility", None)  # large arrays: the Python API has them
    emit(args, payload, result.table())
    if args.plot and result.stable:
        import matplotlib

        matplotlib.use("Agg")
        fig = result.plot()
        save_figure(fig, args.plot, "--plot")
    if result.stable is False:
        raise UnstableSystemError(f"the {args.controller} closed loop is unstable; it was not "
                                  "analysed")
