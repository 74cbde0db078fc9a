"""``motovert sensitivity``: analytic elasticities of the modes and the ride metrics."""

from motovert._defaults import DEFAULT_SPEED_M_S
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

__all__ = ["register", "add_road_options"]


def add_road_options(parser):
    """``--road-class`` and ``--speed``: the ISO 8608 road the ride metrics are taken on."""
    parser.add_argument("--road-class", default="C", metavar="A..H",
                        help="ISO 8608 road class of the ride metrics (default C, its "
                             "geometric-mean Gd(n0))")
    parser.add_argument("--speed", type=number("forward speed V", "m/s", low=0, low_open=True),
                        default=DEFAULT_SPEED_M_S, metavar="V",
                        help=f"forward speed [m/s] (default {DEFAULT_SPEED_M_S:g})")


def register(sub):
    p = sub.add_parser(
        "sensitivity", help="elasticities d ln y / d ln p of the modes and ride metrics",
        description="Analytic elasticities (eigenvalue derivatives from the left and right "
        "eigenvectors, the differentiated Lyapunov equation of the ride) of every mode's "
        "undamped and natural frequency and damping ratio, and of the ride metrics "
        "(weighted_acc_wk, tire_load_ratio, travel_front, travel_rear) to every non-zero "
        "parameter.")
    add_model_options(p)
    add_road_options(p)
    add_out(p, "the heat map")
    add_json(p)
    p.set_defaults(run=run)


def run(args):
    from motovert.road import road_class

    cls = road_class(args.road_class).name  # options first, before any model is built
    check_output(args.out)
    check_params(args.params)

    from motovert.analysis.sensitivity import sensitivity
    from motovert.models import get_model

    result = sensitivity(get_model(args.model), args.params, road_class=cls, speed=args.speed)
    payload, text = with_tangent_note(args.model, args.params, result.to_dict(),
                                      result.table())
    emit_with_figure(args, payload, text, result.plot)
