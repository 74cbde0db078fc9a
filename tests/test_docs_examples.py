"""The documentation cannot rot: its examples run and its tables match the code.

* Every ```` ```{code-block} python ```` (and plain ```` ```python ````) block of
  ``docs/*.md`` is executed, the blocks of one page in order in one namespace, in a
  temporary working directory.  A failure points at the page and line.
* Every ``$ motovert ...`` line of a ```` ```{code-block} console ```` block of the user
  guide is run through :func:`motovert.cli.main` when its subcommand exists (the lines
  the page shows under it must appear in its output), and every existing subcommand has
  such an example.
* The generated tables and equations of ``docs/theory.md`` and ``docs/nomenclature.md``
  (between ``% BEGIN generated:NAME`` and ``% END generated:NAME``) equal what
  ``docs/_scripts/generate.py`` prints from the code today.
* ``docs/nomenclature.md`` names every output, parameter, coordinate and input of every
  built-in model, and the API pages cover every public module of motovert.
"""

import importlib.util
import pkgutil
import re
import shlex
import sys
from pathlib import Path

import pytest

import motovert
from motovert.cli import SUBCOMMANDS, main
from motovert.models import MODELS, get_model

DOCS = Path(__file__).resolve().parents[1] / "docs"
PAGES = sorted(DOCS.glob("*.md")) + sorted((DOCS / "api").glob("*.md"))

_OPEN = re.compile(r"^```(?:\{code-block\}\s*(?P<lang>\w+)|(?P<plain>python))\s*$")


def fenced_blocks(path, languages=("python",)):
    """``[(first_line_number, code)]`` of the fenced blocks of ``path`` in ``languages``.

    A MyST directive's option lines (``:caption: ...``) at the top of a block are dropped.
    """
    blocks, lines = [], path.read_text(encoding="utf-8").splitlines()
    i = 0
    while i < len(lines):
        match = _OPEN.match(lines[i])
        if not match:
            i += 1
            continue
        lang = match["lang"] or match["plain"]
        start, body = i + 1, []
        i += 1
        while i < len(lines) and lines[i].strip() != "```":
            body.append(lines[i])
            i += 1
        i += 1
        while body and re.match(r"^:\w[\w-]*:", body[0]):
            body.pop(0)
            start += 1
        if lang in languages:
            blocks.append((start + 1, "\n".join(body) + "\n"))
    return blocks


PYTHON_PAGES = [p for p in PAGES if fenced_blocks(p)]


@pytest.mark.parametrize("page", PYTHON_PAGES, ids=lambda p: str(p.relative_to(DOCS)))
def test_python_examples_run(page, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    namespace = {"__name__": f"docs_{page.stem}"}
    for line, code in fenced_blocks(page):
        # Pad so that tracebacks give the line numbers of the Markdown page.
        exec(compile("\n" * (line - 1) + code, str(page), "exec"), namespace)  # noqa: S102


def test_the_user_guide_and_theory_have_examples():
    names = {p.name for p in PYTHON_PAGES}
    assert {"user_guide.md", "theory.md"} <= names


# --------------------------------------------------------------------------- the CLI
def console_examples(path):
    """``[(line, argv, redirect, shown)]`` for every ``$ motovert ...`` line of ``path``.

    ``redirect`` is the file of a trailing ``> FILE`` (or None); ``shown`` the output
    lines the page prints under the command.
    """
    examples = []
    for line, code in fenced_blocks(path, languages=("console",)):
        for offset, text in enumerate(code.splitlines()):
            if text.startswith("$ "):
                words = shlex.split(text[2:])
                redirect = None
                if ">" in words:
                    words, redirect = words[:words.index(">")], words[words.index(">") + 1]
                examples.append([line + offset, words[1:], redirect, []])
            elif examples and text.strip():
                examples[-1][3].append(text.rstrip())
    return [tuple(e) for e in examples]


CLI_EXAMPLES = console_examples(DOCS / "user_guide.md")


def test_cli_examples_run_and_print_what_the_page_shows(tmp_path, monkeypatch, capsys):
    """Run the existing subcommands' examples in order, in one folder (a later example may
    read a file an earlier one wrote)."""
    monkeypatch.chdir(tmp_path)
    ran = 0
    for line, argv, redirect, shown in CLI_EXAMPLES:
        if not argv or argv[0] not in SUBCOMMANDS:
            continue  # documented from its interface; runs here once it exists
        status = main(argv)
        captured = capsys.readouterr()
        where = f"user_guide.md:{line}: motovert {' '.join(argv)}"
        assert status == 0, f"{where} failed: {captured.err}"
        assert captured.out.strip(), f"{where} printed nothing"
        if redirect:
            (tmp_path / redirect).write_text(captured.out, encoding="utf-8")
        printed = [text.rstrip() for text in captured.out.splitlines()]
        missing = [text for text in shown if text not in printed]
        assert not missing, f"{where}: the page shows lines the command no longer prints: " \
                            f"{missing}"
        ran += 1
    assert ran >= 4


def test_every_subcommand_has_an_example():
    shown = {argv[0] for _, argv, _, _ in CLI_EXAMPLES if argv}
    assert set(SUBCOMMANDS) <= shown, f"undocumented: {sorted(set(SUBCOMMANDS) - shown)}"


# --------------------------------------------------------------------------- generated
def _generator():
    """Import ``docs/_scripts/generate.py`` (without leaving a ``__pycache__`` in docs/)."""
    spec = importlib.util.spec_from_file_location("docs_generate", DOCS / "_scripts" /
                                                  "generate.py")
    module = importlib.util.module_from_spec(spec)
    saved, sys.dont_write_bytecode = sys.dont_write_bytecode, True
    try:
        spec.loader.exec_module(module)
    finally:
        sys.dont_write_bytecode = saved
    return module


GENERATE = _generator()


@pytest.mark.parametrize("page", sorted(GENERATE.PAGES))
def test_generated_fragments_match_the_code(page):
    text = (DOCS / page).read_text(encoding="utf-8")
    found = GENERATE.page_fragments(text)
    expected = GENERATE.fragments(page)
    assert sorted(found) == sorted(expected), "a generated fragment is missing or extra"
    stale = [name for name in expected if found[name] != expected[name]]
    assert not stale, (f"{page}: fragment(s) {stale} no longer match the code; run "
                       "python docs/_scripts/generate.py --write")


def test_theory_shows_the_tree_the_engine_picks():
    tree = get_model("motorcycle").eom.tree
    assert tree.branch_names == ["N1", "N2", "M3", "M1", "M2", "T12", "T11"]
    assert "`N1, N2, M3, M1, M2, T12, T11`" in (DOCS / "theory.md").read_text(encoding="utf-8")


# --------------------------------------------------------------------------- coverage
@pytest.mark.parametrize("name", MODELS)
def test_nomenclature_names_every_signal_and_parameter(name):
    text = (DOCS / "nomenclature.md").read_text(encoding="utf-8")
    model = get_model(name)
    names = [*model.output_names, *model.schema, *model.coordinates, *model.road_inputs,
             *(f"{r}_vel" for r in model.road_inputs), *model.force_inputs]
    missing = [n for n in names if f"`{n}`" not in text]
    assert not missing, f"{name}: not in nomenclature.md: {missing}"
    for output in model.outputs.values():
        assert f"| `{output.name}` | [{output.unit}] |" in text


def _public_packages():
    """``motovert.X`` for every public top-level module or package of motovert."""
    return sorted(f"motovert.{m.name}" for m in pkgutil.iter_modules(motovert.__path__)
                  if not m.name.startswith("_"))


def test_api_pages_cover_every_public_module():
    text = "\n".join(p.read_text(encoding="utf-8") for p in [DOCS / "api.md",
                                                            *(DOCS / "api").glob("*.md")])
    # an automodule, or an alias path declared on the page of the modules it re-exports
    documented = set(re.findall(r"\.\. (?:automodule|py:module):: (motovert[\w.]*)", text))
    missing = [m for m in _public_packages()
               if not any(d == m or d.startswith(m + ".") for d in documented)]
    assert not missing, f"modules without an API page: {missing}"
