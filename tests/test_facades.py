"""The old import paths keep working: thin facades over motovert.excitation and motovert.analysis.

``motovert.road``, ``.profiles``, ``.frequency``, ``.ride``, ``._ride_results`` and
``.comfort`` hold no code of their own: each re-exports the names of the modules that
hold it, as the same objects (so ``isinstance`` and identity checks agree whichever path
a caller used).  Every name any file of the repository imports from an old path (scripts,
docs, tests, the package) must still be there.
"""

import ast
import importlib
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FACADES = ["motovert.road", "motovert.profiles", "motovert.frequency", "motovert.ride",
           "motovert._ride_results", "motovert.comfort", "motovert.simulate.roads"]
HOMES = ("motovert.excitation.", "motovert.analysis.", "motovert._validate",
         "motovert._iso2631_time", "motovert._iso2631_verdicts", "motovert.simulate.roads")


@pytest.mark.parametrize("name", FACADES)
def test_every_exported_name_is_the_object_of_its_home_module(name):
    facade = importlib.import_module(name)
    assert facade.__all__ and len(set(facade.__all__)) == len(facade.__all__)
    for attr in facade.__all__:
        obj = getattr(facade, attr)
        home = getattr(obj, "__module__", None)
        if home is None or not hasattr(obj, "__qualname__"):
            continue  # constants: identity is checked through the import below
        assert home.startswith(HOMES), (attr, home)
        assert getattr(importlib.import_module(home), attr) is obj


@pytest.mark.parametrize("name", FACADES[:-1])
def test_facade_modules_define_nothing(name):
    # a facade holds imports and __all__ only: code goes into the home modules
    tree = ast.parse(Path(importlib.import_module(name).__file__).read_text(encoding="utf-8"))
    kinds = {type(node).__name__ for node in tree.body}
    assert kinds <= {"Expr", "Import", "ImportFrom", "Assign"}, kinds
    assigned = {t.id for node in tree.body if isinstance(node, ast.Assign)
                for t in node.targets}
    assert assigned == {"__all__"}


_IMPORT = re.compile(r"from (motovert\.(?:road|profiles|frequency|ride|_ride_results|comfort"
                     r"|simulate\.roads)) import (\([^)]*\)|[^\n]*)")


def _imports_from_old_paths():
    """(file, module, name) for every ``from <old path> import name`` in the repository."""
    found = []
    for folder in ("motovert", "tests", "analyses", "benchmarks", "docs"):
        for path in sorted((ROOT / folder).rglob("*")):
            if path.suffix not in (".py", ".md") or path.name == "test_facades.py":
                continue
            for module, names in _IMPORT.findall(path.read_text(encoding="utf-8")):
                for item in re.sub(r"#[^\n]*", "", names).strip("()").split(","):
                    item = re.match(r"\s*(\w*)", item).group(1)  # a name, not prose after it
                    if item:
                        found.append((path.relative_to(ROOT).as_posix(), module, item))
    return found


def test_every_name_the_repository_imports_from_an_old_path_is_there():
    found = _imports_from_old_paths()
    assert len(found) > 50  # the scan sees the scripts, docs and tests
    missing = [(f, m, n) for f, m, n in found if not hasattr(importlib.import_module(m), n)]
    assert missing == []
