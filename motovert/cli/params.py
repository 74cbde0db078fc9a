"""``motovert params``: list the built-in parameter sets, or print one as TOML."""

from motovert.cli.common import add_json, add_model_options

__all__ = ["register"]


def register(sub):
    p = sub.add_parser("params", help="list built-in parameter sets or print one as TOML")
    p.add_argument("name", nargs="?", default=None,
                   help="a set to print (e.g. sport, paper), or a built-in model whose sets and "
                        "parameter keys (units, meanings) to list")
    add_model_options(p, params=False)
    add_json(p)
    p.set_defaults(run=run)


def run(args):
    from motovert.cli import emit
    from motovert.cli.common import check_params
    from motovert.models import MODELS, get_model

    model = get_model(args.model)
    if args.name in MODELS and args.name not in model.sets:
        # ``motovert params MODEL``: its sets and every parameter key with unit and meaning
        _document(args, get_model(args.name), emit)
        return
    if args.name is None:
        sets = {name: notes.splitlines()[0] for name, (_, notes) in model.sets.items()}
        text = "\n".join([f"parameter sets of {model.name} (default {model.default_set}):"]
                         + [f"  {n:<10} {first}" for n, first in sets.items()])
        if not sets:  # a graph file without [sets.*]: not an empty list under a heading
            text = (f"model {model.name} has no built-in parameter sets: give the values in "
                    "a TOML file (--params FILE.toml)")
        emit(args, {"model": model.name, "default": model.default_set, "sets": list(sets)}, text)
        return
    pset = model.params(check_params(args.name))
    emit(args, {"model": model.name, "name": pset.name, "values": pset.to_dict(),
                "units": {k: s.unit for k, s in model.schema.items()}}, pset.to_toml())


def _document(args, model, emit):
    """Print a model's parameter sets and every key of its schema (unit, range, meaning)."""
    sets = {name: notes.splitlines()[0] for name, (_, notes) in model.sets.items()}
    rule = {"positive": "> 0", "nonnegative": ">= 0", "real": "any"}
    width = max(len(k) for k in model.schema)
    lines = [f"parameter sets of {model.name} (default {model.default_set}):"]
    lines += [f"  {n:<10} {first}" for n, first in sets.items()]
    lines += ["", f"parameters of {model.name}:"]
    lines += [f"  {k:<{width}}  [{spec.unit}] {rule[spec.rule]:>4}  {spec.description}"
              for k, spec in model.schema.items()]
    emit(args, {"model": model.name, "default": model.default_set, "sets": list(sets),
                "parameters": {k: {"unit": s.unit, "rule": s.rule, "description": s.description}
                               for k, s in model.schema.items()}}, "\n".join(lines))
