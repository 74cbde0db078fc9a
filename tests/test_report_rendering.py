"""The report's figures drawn by child processes: the same SVG, every fallback, no leftovers.

The reference for each SVG is the same figure drawn in this process by
``matplotlib.figure.Figure.savefig`` (``encode_figure``): a figure drawn by a forked child
must be byte for byte that SVG, whichever way it was produced.
"""

import base64
import os

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.artist import Artist

from motovert.report import rendering
from motovert.report.html import figure
from motovert.report.rendering import FigureJobs, encode_figure, figure_base64, parallel_figures


def _figure(seed):
    fig, ax = plt.subplots(figsize=(3, 2))
    ax.plot(np.random.default_rng(seed).standard_normal(50))
    ax.set_yscale("symlog")
    return fig


def test_children_draw_the_same_svg_as_this_process():
    expected = [encode_figure(_figure(k), 60) for k in range(3)]
    with parallel_figures(jobs=2) as jobs:
        tokens = [figure_base64(_figure(k), 60) for k in range(3)]
        assert all(t.startswith("\x00motovert-figure-") for t in tokens)
        assert len(jobs.pending) <= 2  # never more children than jobs at once
        page = jobs.resolve("|".join(tokens))
    assert page.split("|") == expected
    svg = base64.b64decode(expected[0])
    assert svg.startswith(b"<?xml") and svg.rstrip().endswith(b"</svg>")
    assert b"<text" in svg  # text kept as text (svg.fonttype none), not glyph paths


def test_html_figure_inside_and_outside_the_block_is_the_same_page():
    outside = figure(_figure(1), "c")
    with parallel_figures(jobs=2) as jobs:
        inside = jobs.resolve(figure(_figure(1), "c"))
    assert inside == outside


class _FailsInChild(Artist):
    """Draws nothing in the test process, raises in any other (a child)."""

    def __init__(self, parent=None):
        super().__init__()
        self.parent = os.getpid() if parent is None else parent

    def draw(self, renderer):
        if os.getpid() != self.parent:
            raise RuntimeError("drawing failed in the child")


def test_a_child_that_fails_is_redrawn_here():
    fig = _figure(2)
    fig.add_artist(_FailsInChild())
    with parallel_figures(jobs=2) as jobs:
        token = figure_base64(fig, 60)
        assert token in jobs.pending
        data = jobs.resolve(token)
    fig2 = _figure(2)
    fig2.add_artist(_FailsInChild())
    assert data == encode_figure(fig2, 60)


def test_no_fork_or_one_job_draws_here(monkeypatch):
    expected = encode_figure(_figure(3), 60)
    with parallel_figures(jobs=1):
        assert figure_base64(_figure(3), 60) == expected
    monkeypatch.setenv("MOTOVERT_FIGURE_JOBS", "1")
    with parallel_figures() as jobs:
        assert jobs.jobs == 1 and figure_base64(_figure(3), 60) == expected
    monkeypatch.delenv("MOTOVERT_FIGURE_JOBS")

    def refuse():
        raise OSError("fork refused")

    monkeypatch.setattr(rendering.os, "fork", refuse)
    with parallel_figures(jobs=2):
        assert figure_base64(_figure(3), 60) == expected
    assert figure_base64(_figure(3), 60) == expected  # outside any block: drawn here


def test_leaving_early_stops_the_children_and_removes_the_files():
    with pytest.raises(KeyboardInterrupt), parallel_figures(jobs=2) as jobs:
        figure_base64(_figure(4), 60)
        pids = [pid for pid, *_ in jobs.pending.values()]
        folder = jobs._folder
        raise KeyboardInterrupt
    assert not os.path.exists(folder)
    for pid in pids:  # reaped: no zombie left behind
        with pytest.raises(ChildProcessError):
            os.waitpid(pid, os.WNOHANG)
    assert rendering._ACTIVE is None


def test_a_hung_child_is_stopped_and_the_figure_drawn_here(monkeypatch):
    monkeypatch.setattr(rendering, "CHILD_TIMEOUT_S", 0.0)
    jobs = FigureJobs(2)
    token = jobs.submit(_figure(5), 60)
    try:
        assert jobs.resolve(token) == encode_figure(_figure(5), 60)
    finally:
        jobs.close()


def test_a_process_with_other_threads_is_not_forked():
    import threading

    release = threading.Event()
    other = threading.Thread(target=release.wait)
    other.start()
    try:
        with parallel_figures(jobs=2) as jobs:
            assert figure_base64(_figure(6), 60) == encode_figure(_figure(6), 60)
            assert not jobs.pending
    finally:
        release.set()
        other.join()


def test_a_deferred_figure_is_built_and_drawn_by_the_child():
    """``figure(callable)``: the child builds the figure; the page is the one built here."""
    built_here = []

    def make():
        built_here.append(os.getpid())
        return _figure(7)

    outside = figure(make, "c")
    assert built_here == [os.getpid()]
    with parallel_figures(jobs=2) as jobs:
        token_page = figure(make, "c")
        inside = jobs.resolve(token_page)
    assert built_here == [os.getpid()]  # not built again in this process
    assert inside == outside


def test_a_deferred_figure_whose_child_fails_is_built_here():
    here, built = os.getpid(), []

    def make():
        built.append(os.getpid())
        fig = _figure(8)
        fig.add_artist(_FailsInChild(parent=here))  # built in the child, fails there
        return fig

    with parallel_figures(jobs=2) as jobs:
        token = figure_base64(make, 60)
        assert token in jobs.pending
        data = jobs.resolve(token)
    assert built == [here]  # the child's attempt failed; built again here, once
    assert data == encode_figure(make, 60)


class _Ctx:
    """The part of the report's Context a section worker touches: the summary lines."""

    def __init__(self):
        self.summary = [("earlier", "Earlier", "a line from before the fork")]


def _section(seed):
    def build(ctx):
        ctx.summary.append((f"s{seed}", "Line", f"section {seed}"))
        return f"<p>{seed}</p>" + figure(lambda: _figure(seed), "c"), {"seed": seed}

    return build


def test_a_section_worker_returns_what_this_process_computes():
    sections = [("a", _section(10)), ("b", _section(11))]
    expected = {}
    for anchor, build in sections:
        ctx = _Ctx()
        html, data = build(ctx)
        expected[anchor] = (html, data, ctx.summary[1:])
    ctx = _Ctx()
    with parallel_figures(jobs=2) as jobs:
        handle = jobs.submit_sections(sections, ctx)
        assert handle is not None and jobs.workers == [handle[0]]
        got = jobs.collect_sections(handle)
        assert not jobs.workers
    assert got == expected  # figures included: the worker's children drew the same SVGs
    assert len(ctx.summary) == 1  # the worker added its lines to its own copy only


def test_a_failing_worker_gives_none_and_one_job_starts_none(monkeypatch):
    here = os.getpid()

    def fails_in_child(ctx):
        if os.getpid() != here:
            raise RuntimeError("computing failed in the worker")
        return "", {}

    with parallel_figures(jobs=2) as jobs:
        handle = jobs.submit_sections([("a", fails_in_child)], _Ctx())
        assert handle is not None
        assert jobs.collect_sections(handle) is None
    with parallel_figures(jobs=1) as jobs:
        assert jobs.submit_sections([("a", _section(12))], _Ctx()) is None
    monkeypatch.setattr(rendering, "SECTION_TIMEOUT_S", 0.0)  # a hung worker is stopped
    with parallel_figures(jobs=2) as jobs:
        handle = jobs.submit_sections([("a", _section(13))], _Ctx())
        assert jobs.collect_sections(handle) is None
        with pytest.raises(ChildProcessError):
            os.waitpid(handle[0], os.WNOHANG)


def _page(monkeypatch, jobs, *, only=None, fail_worker=False):
    """The report of the quarter car (its time stamp cut), sections ``only`` (default all)."""
    import re

    from motovert import report

    monkeypatch.setenv("MOTOVERT_FIGURE_JOBS", str(jobs))
    here = os.getpid()
    sections = []
    for anchor, heading, build in report.SECTIONS:
        if only is not None and anchor not in only:
            continue
        if fail_worker:  # raises in the worker: the section is then computed here
            def guarded(ctx, build=build):
                if os.getpid() != here:
                    raise RuntimeError("worker failed")
                return build(ctx)
            sections.append((anchor, heading, guarded))
        else:
            sections.append((anchor, heading, build))
    monkeypatch.setattr(report, "SECTIONS", sections)
    html, data = report.build_report("quarter_car")
    return re.sub(r"\d{4}-\d\d-\d\d \d\d:\d\d UTC", "", html), data


def test_the_report_is_the_same_computed_here_or_partly_by_a_worker(monkeypatch):
    # Sections of both kinds, with figures, summary lines and tables; the whole report
    # (worker by default) is checked number by number in tests/test_report.py.
    only = ("parameters", "modes", "ride", "active")
    assert _page(monkeypatch, 2, only=only) == _page(monkeypatch, 1, only=only)


def test_the_sections_of_a_failed_worker_are_computed_here(monkeypatch):
    only = ("parameters", "ride")  # ride: a worker's section
    assert _page(monkeypatch, 2, only=only, fail_worker=True) == _page(monkeypatch, 1, only=only)
