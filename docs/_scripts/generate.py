"""Generate the tables and equations of the documentation pages from the code.

Every table or equation that ``docs/theory.md`` or ``docs/nomenclature.md`` shows
between a pair of markers::

    % BEGIN generated:NAME
    ...
    % END generated:NAME

is printed here from the engine and the model zoo (``get_model(...)``), never typed by
hand.  ``tests/test_docs_examples.py`` regenerates the fragments and fails if a page
drifted from the code.  To refresh the pages after a change in the code::

    python docs/_scripts/generate.py --write
"""

import argparse
import re
import sys
from pathlib import Path

import sympy as sp

DOCS = Path(__file__).resolve().parents[1]
MARKER = re.compile(r"^% BEGIN generated:(?P<name>[\w-]+)\n(?P<body>.*?)"
                    r"^% END generated:(?P=name)\n", re.S | re.M)

#: What each edge of Figure 2 stands for (the paper's Table 2, in the engine's words).
ROLES = {
    "N1": "front road: prescribed road height (its through variable is the ground reaction)",
    "N2": "rear road: prescribed road height",
    "M3": "main frame: sprung mass and pitch inertia",
    "M1": "front unsprung mass (wheel, brake, fork sliders)",
    "M2": "rear unsprung mass (wheel, swingarm share)",
    "T12": "rigid arm from the centre of mass to the front suspension mount, a ahead",
    "T11": "rigid arm from the centre of mass to the rear suspension mount, b behind",
    "K4": "front suspension (spring and damper in parallel)",
    "K3": "rear suspension",
    "K1": "front tyre",
    "K2": "rear tyre",
    "Fp": "weight of the main frame",
    "Wf": "weight of the front unsprung mass (not drawn in the paper)",
    "Wr": "weight of the rear unsprung mass (not drawn in the paper)",
    "Uf": "front actuator force, in parallel with K4 (not in the paper)",
    "Ur": "rear actuator force, in parallel with K3 (not in the paper)",
}


def _model():
    from motovert.models import get_model

    return get_model("motorcycle")


def _table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def _matrix_table(matrix, row_names, col_names, corner=""):
    rows = [[f"**{r}**", *(str(int(v)) for v in row)] for r, row in zip(row_names, matrix,
                                                                         strict=True)]
    return _table([corner, *col_names], rows)


def _dotted_names(expr):
    """LaTeX names of the plain rate symbols (``z_s_dot`` -> ``\\dot{z}_{s}``), for sp.latex.

    sympy reads ``z_s_ddot`` as a symbol ``z`` with subscript ``s \\dot{d}``: the
    terminal equations name rates that way, so they are given their names here.
    """
    names = {}
    for sym in sp.sympify(expr).free_symbols:
        for suffix, accent in (("_ddot", "ddot"), ("_dot", "dot")):
            if sym.name.endswith(suffix):
                base = sym.name[: -len(suffix)]
                head, _, sub = base.partition("_")
                head = sp.latex(sp.Symbol(head))
                names[sym] = (f"\\{accent}{{{head}}}" + (f"_{{{sub.replace('_', ' ')}}}"
                                                         if sub else ""))
                break
    return names


def _params(edge):
    from motovert.graph import ForceDriver, MotionDriver, RigidArm

    if isinstance(edge, RigidArm):
        return f"`r0 = ({', '.join(str(c) for c in edge.r0)})`"
    if isinstance(edge, MotionDriver):
        return f"`{edge.input}`"
    if isinstance(edge, ForceDriver) and edge.input:
        return f"`{edge.input}`"
    values = [sp.sympify(v) for v in edge.parameters().values()]
    shown = [v for v in values if v != 0]
    return ", ".join(f"`{v}`" for v in shown) if shown else "-"


def theory_fragments():
    """All generated fragments of ``theory.md``, ``{name: markdown}``."""
    model = _model()
    graph, eom, raw, lin = model.graph, model.eom, model.raw_eom, model.linear
    tree = eom.tree
    branches, chords = tree.branch_names, [c.name for c in tree.chords]
    out = {}

    out["edges"] = _table(
        ["edge", "element", "tail → head", "parameters", "stands for"],
        [[f"`{e.name}`", f"`{type(e).__name__}`", f"{e.tail} → {e.head}", _params(e),
          ROLES[e.name]] for e in graph.edges])

    out["tree"] = (f"tree branches: `{', '.join(branches)}`\n\n"
                   f"cotree chords: `{', '.join(chords)}`\n")

    out["path"] = _matrix_table(tree.path_matrix(), graph.nodes, branches, "node \\ branch")
    out["circuit"] = _matrix_table(tree.circuit_matrix(), chords, branches, "chord \\ branch")
    out["cutset"] = _matrix_table(tree.cutset_matrix(), branches, branches + chords,
                                  "branch \\ edge")

    rows = []
    for name, eq in raw.terminal_equations.items():
        edge = name.split(":")[0]
        kind = type(graph.edge(edge)).__name__ + (" (rotation)" if ":" in name else "")
        rows.append([f"`{name}`", f"`{kind}`",
                     f"${sp.latex(eq, symbol_names=_dotted_names(eq))}$"])
    out["terminal"] = _table(["edge", "element", "terminal equation"], rows)

    lines = [f"$$\n{line.strip()}\n$$\n" for line in raw.latex().split("\\\\\n")]
    out["eom"] = "\n".join(lines)

    out["preloads"] = "\n".join(f"$$\n{sp.latex(sp.Eq(k, v))}\n$$\n"
                                for k, v in model.preloads.items())

    q = sp.Matrix(eom.signals.q)
    parts = [f"$$\nq = {sp.latex(q)}\n$$\n"]
    for name in ("M", "C", "K", "E_road", "E_road_vel", "E_force"):
        symbol = name.replace("E_road_vel", "E_{v}").replace("E_road", "E_{r}").replace(
            "E_force", "E_{f}")
        parts.append(f"$$\n{symbol} = {sp.latex(getattr(lin, name))}\n$$\n")
    out["linear"] = "\n".join(parts)
    return out


RULES = {"positive": "> 0", "nonnegative": ">= 0", "real": "finite"}


def _preload(key, value):
    """A preload as ``key = $latex$``, or just its name where the closed form is long (the
    in-plane bike's, through its geometry: ``motovert equations`` prints it)."""
    if sp.count_ops(value) > 40:
        return f"`{key}` (solved from the statics)"
    return f"`{key}` = ${sp.latex(value)}$"


def nomenclature_fragments():
    """All generated fragments of ``nomenclature.md``, ``{name: markdown}``."""
    from motovert.models import MODELS, get_model

    out = {}
    rows = []
    for name in MODELS:
        model = get_model(name)
        out[f"params-{name}"] = _table(
            ["key", "meaning", "unit", "valid", "default"],
            [[f"`{key}`", spec.description, f"[{spec.unit}]", RULES[spec.rule],
              "-" if spec.default is None else f"{spec.default:g}"]
             for key, spec in model.schema.items()])
        out[f"outputs-{name}"] = _table(
            ["output", "unit", "meaning"],
            [[f"`{o.name}`", f"[{o.unit}]", o.description] for o in model.outputs.values()])
        rows.append([f"`{name}`", ", ".join(f"`{c}`" for c in model.coordinates),
                     ", ".join(f"`{r}`" for r in model.road_inputs),
                     ", ".join(f"`{f}`" for f in model.force_inputs),
                     ", ".join(_preload(k, v) for k, v in model.preloads.items())])
    out["signals"] = _table(["model", "coordinates q", "road inputs [m]", "force inputs [N]",
                             "static preloads [N]"], rows)

    from motovert.active import active_plant

    rows = []
    for name in MODELS:
        model = get_model(name)
        extra = [n for n in active_plant(model).output_labels if n not in model.outputs]
        rows.append([f"`{name}`", ", ".join(f"`{n}`" for n in extra)])
    out["active"] = _table(["model", "measurement outputs of the active plant"], rows)
    return out


#: The pages with generated fragments and the functions that print them.
PAGES = {"theory.md": theory_fragments, "nomenclature.md": nomenclature_fragments}


def fragments(page="theory.md"):
    """The generated fragments of ``page`` (a file name in ``docs/``), ``{name: markdown}``."""
    return PAGES[page]()


def page_fragments(text):
    """The generated fragments found in a page's text, ``{name: markdown}``."""
    return {m["name"]: m["body"] for m in MARKER.finditer(text)}


def rewrite(text, new):
    """``text`` with every marked fragment replaced by ``new[name]``."""
    def replace(match):
        name = match["name"]
        return f"% BEGIN generated:{name}\n{new[name]}% END generated:{name}\n"

    return MARKER.sub(replace, text)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write", action="store_true", help="update the pages in place")
    args = parser.parse_args(argv)
    for page in PAGES:
        new = fragments(page)
        path = DOCS / page
        if args.write:
            path.write_text(rewrite(path.read_text(encoding="utf-8"), new), encoding="utf-8")
        else:
            print(f"# {page}\n")
            for name, body in new.items():
                print(f"% BEGIN generated:{name}\n{body}% END generated:{name}\n")
    return 0


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
    sys.exit(main())
