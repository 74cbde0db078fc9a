"""The architecture of docs/architecture.md, kept true: lower layers never import higher ones.

Every ``import`` and ``from ... import`` in every module of the package (at module level or
inside a function: a lazy import is still a dependency) is read with ``ast`` and each
motovert module it names must sit in the same or a lower layer.  One upward edge is
permitted, and only as a lazy import inside a function: an analysis result's ``plot()``
hands the result to ``motovert.plotting`` (python-control's ``response.plot()`` pattern), so
computing never loads matplotlib.  A module that is in no layer fails the test, so a new
module has to be placed on the map (and in the docs page).
"""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "motovert"
DOCS = Path(__file__).resolve().parents[1] / "docs" / "architecture.md"

#: Layers from the bottom up; a module belongs to the longest prefix listed.
LAYERS = [
    ("foundation", ["motovert.errors", "motovert._validate", "motovert._files",
                    "motovert._recursion",
                    "motovert._defaults"]),
    # motovert.road and motovert.profiles: public paths re-exporting motovert.excitation
    ("engine and standards", ["motovert.graph", "motovert.excitation",
                              "motovert._iso2631_time", "motovert._iso2631_verdicts",
                              "motovert.road", "motovert.profiles"]),
    ("models", ["motovert.models", "motovert.suspension"]),
    ("bridge", ["motovert.lti"]),
    # motovert.frequency, .ride, ._ride_results and .comfort: public paths re-exporting
    # motovert.analysis
    ("analyses", ["motovert.modal", "motovert.analysis", "motovert.simulate",
                  "motovert.active", "motovert.study", "motovert.frequency", "motovert.ride",
                  "motovert._ride_results", "motovert.comfort",
                  "motovert.suspension.equivalent"]),
    ("presentation", ["motovert.plotting", "motovert.report", "motovert.cli", "motovert",
                      "motovert.__main__"]),
]

#: The permitted upward edge: (from layer, to module prefix), as a lazy import only.
LAZY_PLOT = ("analyses", "motovert.plotting")


def _module_name(path):
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _layer(module):
    best = None
    for rank, (_, prefixes) in enumerate(LAYERS):
        for prefix in prefixes:
            # the bare package names only its __init__, not every module under it
            if module == prefix or (prefix != "motovert" and module.startswith(prefix + ".")):
                if best is None or len(prefix) > len(best[1]):
                    best = (rank, prefix)
    return None if best is None else best[0]


def _lazy_nodes(tree):
    """The import nodes that sit inside a function (run only when it is called)."""
    lazy = set()
    for fn in ast.walk(tree):
        if isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef)):
            lazy |= {id(n) for n in ast.walk(fn) if isinstance(n, (ast.Import, ast.ImportFrom))}
    return lazy


def _imports(path, module):
    """Yield ``(imported module, lazy)`` for every import of the file."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    lazy = _lazy_nodes(tree)
    for node in ast.walk(tree):
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            yield from ((name, id(node) in lazy) for name in _names(node, path, module))


def _names(node, path, module):
    """The motovert (or other) module names one import node brings in."""
    if isinstance(node, ast.Import):
        yield from (a.name for a in node.names)
        return
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    if node.level:  # a relative import, resolved against this module's package
        base = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
        name = f"{base}.{node.module}" if node.module else base
    else:
        name = node.module or ""
    if name == "motovert":  # `from motovert import road`: the submodules named
        yield from (f"motovert.{a.name}" for a in node.names)
    else:
        yield name


MODULES = sorted((_module_name(p), p) for p in PACKAGE.rglob("*.py"))


@pytest.mark.parametrize(("module", "path"), MODULES, ids=[m for m, _ in MODULES])
def test_module_imports_only_its_own_or_lower_layers(module, path):
    rank = _layer(module)
    assert rank is not None, f"{module} is on no layer: add it to LAYERS and the docs page"
    upward = []
    for name, lazy in _imports(path, module):
        if name != "motovert" and not name.startswith("motovert."):
            continue
        target = _layer(name)
        plot = LAYERS[rank][0] == LAZY_PLOT[0] and (
            name == LAZY_PLOT[1] or name.startswith(LAZY_PLOT[1] + "."))
        if target is not None and target > rank and not (lazy and plot):
            upward.append(f"{name} ({LAYERS[target][0]}{', lazy' if lazy else ''})")
    assert not upward, f"{module} ({LAYERS[rank][0]}) imports higher layers: {upward}"


def test_the_docs_page_names_every_layer():
    text = DOCS.read_text(encoding="utf-8")
    for name, prefixes in LAYERS:
        assert name in text, name
        for prefix in prefixes:
            assert f"`{prefix}" in text, prefix
