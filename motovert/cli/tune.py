"""``motovert tune``: the Pareto front of ride comfort against tyre load, and a setup."""

from motovert.cli.common import (
    add_json,
    add_model_options,
    add_out,
    check_output,
    check_params,
    emit_with_figure,
    number,
    with_tangent_note,
)
from motovert.cli.sensitivity import add_road_options

__all__ = ["register"]


def register(sub):
    p = sub.add_parser(
        "tune", help="Pareto front of comfort against tyre load, and a recommended setup",
        description="Minimise the ISO 2631 weighted_acc_wk at the comfort point and the "
        "tire_load_ratio (the larger over the wheels of sigma_F / F_static) with 3 x RMS "
        "suspension travel within the usable stroke at each end (default 80 mm front, 87 mm "
        "rear on the motorcycles, 80 mm on the quarter car), by an epsilon-constraint sweep "
        "(SLSQP with analytic gradients). Default bounds: the given value x 0.5 to x 2. The "
        "recommended setup is the knee of the front among the points no worse than the "
        "baseline on both objectives.")
    add_model_options(p)
    add_road_options(p)
    p.add_argument("--vary", default=None, metavar="KEY,KEY,...",
                   help="parameters to tune, comma-separated (default k_sf,k_sr,c_sf,c_sr; "
                        "k_s,c_s on the quarter car)")
    p.add_argument("--bounds", nargs="+", action="extend", default=None, metavar="KEY=LO:HI",
                   help="range of a varied parameter in its unit, LO < HI, LO > 0 (default "
                        "the given value x 0.5 to x 2)")
    for end in ("front", "rear"):
        p.add_argument(f"--stroke-{end}", type=number(f"usable {end} stroke", "m", low=0,
                                                       low_open=True),
                       default=None, metavar="M",
                       help=f"usable {end} suspension stroke, sag to bump stop [m]")
    add_out(p, "the Pareto front")
    add_json(p)
    p.set_defaults(run=run)


def run(args):
    from motovert._validate import name_list
    from motovert.analysis.tuning import parse_bounds
    from motovert.road import road_class

    cls = road_class(args.road_class).name  # options first, before any model is built
    vary = None if args.vary is None else name_list(
        [k.strip() for k in args.vary.split(",")], "--vary parameter")
    bounds = parse_bounds(args.bounds)
    check_output(args.out)
    check_params(args.params)

    from motovert.analysis.tuning import tune
    from motovert.models import get_model

    result = tune(get_model(args.model), args.params, road_class=cls, speed=args.speed,
                  vary=vary, bounds=bounds, stroke_front=args.stroke_front,
                  stroke_rear=args.stroke_rear)
    payload, text = with_tangent_note(args.model, args.params, result.to_dict(),
                                      result.table())
    emit_with_figure(args, payload, text, result.plot)
