"""``motovert modes``: the modal table of a model."""

from motovert.cli.common import (
    add_json,
    add_linearise,
    add_model_options,
    check_params,
    linearise,
    with_linearisation,
)

__all__ = ["register"]


def register(sub):
    p = sub.add_parser("modes", help="undamped and damped modes of a model")
    add_model_options(p)
    add_linearise(p, road=True, speed=True)
    add_json(p)
    p.set_defaults(run=run)


def run(args):
    check_params(args.params)  # before any model is built

    from motovert.cli import emit
    from motovert.modal import modal_analysis
    from motovert.models import get_model

    model = get_model(args.model)
    pset, info, line = linearise(args, model)
    result = modal_analysis(model, pset)
    emit(args, {**result.to_dict(), **with_linearisation(info)},
         "\n".join(x for x in (line, result.table()) if x))
