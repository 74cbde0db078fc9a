"""``motovert report``: one self-contained HTML page that reads like an engineer's report.

:func:`build_report` computes every section through the analyses (compute first,
render second) and returns the HTML and the numbers; :func:`write_report` writes
``report.html`` and ``report.json`` into a folder safely (see
:func:`motovert.report.writer.write_outputs`).
"""

import datetime
import sys
from pathlib import Path

import motovert
from motovert.report.hardware_section import linearise
from motovert.report.html import escape, page
from motovert.report.rendering import REPORT_RC, parallel_figures
from motovert.report.sections import SECTIONS, Context
from motovert.report.writer import check_target, dumps, write_outputs

__all__ = ["build_report", "write_report", "render_summary", "Context", "WORKER_SECTIONS"]

#: Sections computed by a forked worker while this process computes the others (where
#: fork is available).  The active section needs python-control and scipy.signal, whose
#: imports take about as long as the section itself; the bump and rider sections go with
#: it so that the two processes' shares are about even (measured: moving the bump here
#: made the report no faster).  None needs anything of the other sections.
WORKER_SECTIONS = frozenset({"bump", "rider", "active"})

#: Imported before the worker is forked: this process's sections need them (the ride's
#: Lyapunov and special functions, the tuning's optimiser) and python-control imports
#: them in the worker too.  Imported once, before the fork, instead of once in each
#: process after it: about 1.5 s less CPU, and the worker's chain is no longer (its own
#: python-control import is that much shorter).
SHARED_IMPORTS = ("scipy.linalg", "scipy.special", "scipy.optimize")


def build_report(model="motorcycle", params=None, *, progress=None, **settings):
    """Compute the report.

    Parameters
    ----------
    model : str or VehicleModel
    params : str, path, mapping or ParameterSet, optional
    progress : callable, optional
        Called as ``progress(i, n, heading)`` before each section.
    **settings
        Fields of :class:`Context` (``speed`` [m/s], ``road_classes``, ...).

    Returns
    -------
    (str, dict)
        The HTML page, and its numbers: ``model``, ``params``, ``summary`` (the lines of
        the summary box) and ``sections`` (``{anchor: data}``).
    """
    from motovert.models import as_model

    model = as_model(model)
    ctx = Context(model=model, params=model.params(params), **settings)
    ctx.check_bump_grid()
    linearise(ctx)  # the set the linear sections analyse (suspension hardware)
    import importlib

    import matplotlib  # before any fork: every process needs it (python-control too)
    import matplotlib.pyplot  # noqa: F401

    for name in SHARED_IMPORTS:
        importlib.import_module(name)

    built = {}  # anchor -> (html, data, summary lines)
    with (matplotlib.rc_context(REPORT_RC),  # inherited by every child forked inside
          parallel_figures() as figures):  # figures drawn on the other cores meanwhile
        sections = [(a, h, _guarded(a, h, build)) for a, h, build in SECTIONS]
        handle = figures.submit_sections(
            [(a, build) for a, _, build in sections if a in WORKER_SECTIONS], ctx)
        for i, (anchor, heading, build) in enumerate(sections):
            if progress:
                progress(i + 1, len(SECTIONS), heading)
            if handle is None or anchor not in WORKER_SECTIONS:
                built[anchor] = _build(build, ctx)
        if handle is not None:
            done = figures.collect_sections(handle) or {}
            for anchor, _, build in sections:  # a worker that failed: computed here
                if anchor not in built:
                    built[anchor] = done[anchor] if anchor in done else _build(build, ctx)
        ctx.summary = [line for anchor, _, _ in SECTIONS for line in built[anchor][2]]
        rendered = [(a, h, built[a][0]) for a, h, _ in SECTIONS]
        data = {a: built[a][1] for a, _, _ in SECTIONS}
        summary = render_summary(ctx.summary)
        stamp = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC")
        meta = (f"model {model.name}, parameter set '{ctx.params.name}'; motovert "
                f"{motovert.__version__}, {stamp}")
        title = f"motovert report: {model.name} ({ctx.params.name})"
        whole = figures.resolve(page(title, rendered, meta, summary))
    items = [{"section": a, "label": label, "html": text} for a, label, text in ctx.summary]
    skipped = [a for a, _, _ in SECTIONS if "not_computed" in data[a]]
    return whole, {"model": model.name, "params": ctx.params.name, "summary": items,
                  "not_computed": skipped, "sections": data}


def _guarded(anchor, heading, build):
    """``build``, or for a set its analysis does not apply to (an undamped mode has no
    random-road RMS, a controller that cannot be designed for this plant) a section that
    says why: the rest of the report stands.  Only motovert's own errors are caught."""
    from motovert.errors import MotovertError

    def guarded(ctx):
        start = len(ctx.summary)
        try:
            return build(ctx)
        except MotovertError as error:
            del ctx.summary[start:]  # no lines from a section that did not finish
            reason = str(error)
            ctx.summarise(anchor, heading, f"not computed for this set: {reason}", warn=True)
            return (f"<p class='warn'>Not computed for this set: {escape(reason)}</p>",
                    {"not_computed": reason})

    return guarded


def _build(build, ctx):
    """``(html, data, summary lines)`` of one section computed here."""
    start = len(ctx.summary)
    html, data = build(ctx)
    return html, data, ctx.summary[start:]


def render_summary(items):
    """The summary box: one ``label: text`` line per item, each linking to its section."""
    if not items:
        return ""
    lines = "".join(f"<dt><a href='#{escape(a)}'>{escape(label)}</a></dt><dd>{text}</dd>"
                    for a, label, text in items)
    return f"<section id='summary'><h2>Summary</h2><dl class='summary'>{lines}</dl></section>"


def _stderr_progress(i, n, heading):
    print(f"[{i}/{n}] {heading}", file=sys.stderr, flush=True)


def write_report(out_dir="report", model="motorcycle", params=None, *, force=False,
                 progress=_stderr_progress, **settings):
    """Build the report and write ``out_dir/report.html`` and ``out_dir/report.json``.

    Returns the path of ``report.html``.
    """
    check_target(Path(out_dir), force)  # refuse before spending time computing
    # build_report checks the settings (and the bump run) before its first section
    html, data = build_report(model, params, progress=progress, **settings)
    paths = write_outputs(out_dir, {"report.html": html, "report.json": dumps(data)},
                          force=force)
    return paths[0]
