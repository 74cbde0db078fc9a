"""``motovert equations``: the generated equations of motion."""

from motovert.cli.common import add_json, add_model_options

__all__ = ["register"]


def register(sub):
    p = sub.add_parser("equations", help="print the equations of motion generated from the graph")
    add_model_options(p, params=False)
    p.add_argument("--latex", action="store_true", help="print LaTeX instead of text")
    add_json(p)
    p.set_defaults(run=run)


def run(args):
    from motovert.cli import emit
    from motovert.models import get_model

    model = get_model(args.model)
    lin = model.linear
    payload = {
        "model": model.name,
        "coordinates": model.coordinates,
        "tree": model.eom.tree.branch_names,
        "cotree": [c.name for c in model.eom.tree.chords],
        "circuit_matrix": model.eom.tree.circuit_matrix().tolist(),
        "terminal_equations": {k: str(v) for k, v in model.raw_eom.terminal_equations.items()},
        "nonlinear": [str(eq) for eq in model.raw_eom.equations()],
        "preloads": {str(k): str(v) for k, v in model.preloads.items()},
        "linear": {k: str(getattr(lin, k)) for k in
                   ("M", "C", "K", "E_road", "E_road_vel", "E_force")},
        "latex": {"nonlinear": model.raw_eom.latex(), "linear": lin.latex()},
    }
    figures = model.characteristics() if model.default_set else []
    if figures:
        payload["characteristics"] = {name: {"value": value, "unit": unit, "meaning": what}
                                      for name, value, unit, what in figures}
    lines = [f"  {name} = {value:.6g} {unit}  ({what})" for name, value, unit, what in figures]
    head = ([f"at the static position of set {model.default_set!r}:", *lines, ""]
            if lines else [])
    if args.latex:
        text = "\n".join(head) + model.raw_eom.summary_latex() + "\n\n" + lin.latex()
    else:
        preloads = [f"  {k} = {v}" for k, v in model.preloads.items()]
        text = "\n".join([*head, model.raw_eom.summary(),
                          "with the static preloads (q = 0 is the static equilibrium):",
                          *preloads, "", "linearised about the static equilibrium:",
                          *(f"{k} = {getattr(lin, k)}" for k in
                            ("M", "C", "K", "E_road", "E_road_vel", "E_force"))])
    emit(args, payload, text)
