"""The report's figures drawn to SVG on the machine's other cores while the report computes.

Drawing a figure (``savefig``: tick layout, text, rasterising) is most of the report's
time, and it needs nothing from the sections that follow.  Inside
:func:`parallel_figures` (which :func:`motovert.report.build_report` opens),
:func:`figure_base64` forks a child process that draws the figure into a temporary SVG
file and returns at once with a placeholder; the caller goes on with the next section,
and :meth:`FigureJobs.resolve` swaps each placeholder for its SVG (base64) at the end.

Fork copies the figure as it is (copy-on-write memory): nothing is pickled, any
Figure a section builds can be drawn this way, and the SVG is the same bytes as one
drawn in this process.  Where fork is missing (Windows), refused (process limits) or a
child fails or hangs, the figure is drawn in this process instead: the page is the
same either way, only slower.  A process running other threads (a notebook kernel)
is never forked.  ``MOTOVERT_FIGURE_JOBS=1`` (or 0) draws every figure in
this process; the default is one job per available core.

Whole sections can go to a child the same way (:meth:`FigureJobs.submit_sections`):
the report's active section (python-control and scipy.signal: their imports take about
as long as the section) and the bump and rider sections are computed there while this
process computes the others, and come back pickled; a worker that fails or hangs has
its sections computed here instead.
"""

import base64
import contextlib
import gc
import io
import os
import pickle
import shutil
import signal
import tempfile
import threading
import time

__all__ = ["figure_base64", "parallel_figures", "FigureJobs", "encode_figure", "REPORT_RC",
           "FIGURE_MIME"]

#: A child still drawing after this many seconds is stopped and the figure drawn here
#: (the largest report figure takes about 1 s of CPU; this only guards against a hang).
CHILD_TIMEOUT_S = 120.0

#: A section worker still computing after this many seconds is stopped and its sections
#: computed here (they take a few seconds of CPU; this only guards against a hang on a
#: heavily loaded machine).
SECTION_TIMEOUT_S = 600.0

_ACTIVE = None  # the FigureJobs of the innermost parallel_figures(), if any


#: matplotlib settings the report draws with.  ``axes.titley`` fixed at the top of the
#: axes skips matplotlib's search for a title position clear of top tick labels and
#: offset texts (a tight bounding box of every y axis per titled axes, each draw): the
#: report's figures have none there, so their SVGs are byte for byte the same, drawn
#: sooner.
REPORT_RC = {"axes.titley": 1.0}

#: The figures are SVG: vector (sharp at any zoom), about half the bytes of the PNGs they
#: replaced, and about a fifth less time to draw, because the text is written as text
#: (``svg.fonttype: none``, in the fonts matplotlib lays it out for and then the
#: browser's sans-serif) instead of rasterised glyph by glyph.  The hash salt and the
#: missing date make the same figure the same bytes in any process.
FIGURE_MIME = "image/svg+xml"
_SVG_RC = {"svg.fonttype": "none", "svg.hashsalt": "motovert"}


def _draw(fig, file, dpi):
    import matplotlib

    from motovert.plotting import plain_text

    plain_text(fig)  # a '$' in a name is a character, not mathtext
    with matplotlib.rc_context(_SVG_RC):
        fig.savefig(file, format="svg", dpi=dpi, metadata={"Date": None})


def _figure(fig):
    """``fig`` itself, or the Figure that ``fig()`` builds (a deferred figure)."""
    return fig() if callable(fig) else fig


def encode_figure(fig, dpi):
    """``fig`` (a Figure, or a callable building one) drawn as SVG, base64 text, here."""
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    drawn = _figure(fig)
    _draw(drawn, buf, dpi)
    if drawn is not fig:
        plt.close(drawn)
    return base64.b64encode(buf.getvalue()).decode("ascii")


def _cores():
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def _jobs_setting():
    """``MOTOVERT_FIGURE_JOBS`` as a whole number >= 0, or one per core if it is unset."""
    from motovert.errors import InputError

    text = os.environ.get("MOTOVERT_FIGURE_JOBS", "").strip()
    if not text:
        return _cores()
    try:
        jobs = int(text)  # "²" passes str.isdigit() but not int(): it was an internal error
    except ValueError:
        jobs = -1
    if jobs < 0:  # a typo was ignored silently: say so rather than use every core
        raise InputError(f"environment variable MOTOVERT_FIGURE_JOBS must be a whole number "
                         f">= 0 [processes] (0 or 1: draw every figure in this process), got "
                         f"{text!r:.40}")
    return jobs


class FigureJobs:
    """Figures being drawn by child processes: placeholder -> (pid, file, figure, dpi).

    Parameters
    ----------
    jobs : int
        Children drawing at the same time (at most); below 2 every figure is drawn in
        this process.
    """

    def __init__(self, jobs):
        self.jobs = jobs if hasattr(os, "fork") else 0
        self.pending = {}
        self.done = {}  # placeholder -> SVG (base64) of the figures drawn
        self.workers = []  # pids of section workers still to collect
        self._parent = os.getpid()
        self._folder = None
        self._count = 0

    def submit(self, fig, dpi):
        """A placeholder for ``fig``'s SVG drawn by a child, or the SVG itself (base64).

        ``fig``: a Figure, or a callable building one (then built in the child).
        """
        if not self._may_fork():
            return encode_figure(fig, dpi)
        while len(self.pending) >= self.jobs:
            self._finish(next(iter(self.pending)))
        token, path = self._slot("svg")
        try:
            pid = os.fork()
        except OSError:
            return encode_figure(fig, dpi)
        if pid == 0:  # the child: draw, write, leave without running the parent's exit code
            code = 1
            try:
                gc.disable()  # a collection would touch (and so copy) every page of the heap
                drawn = _figure(fig)
                with open(path, "wb") as f:
                    _draw(drawn, f, dpi)
                code = 0
            except BaseException:  # noqa: BLE001 - any failure: the parent draws it itself
                pass
            finally:
                os._exit(code)
        self.pending[token] = (pid, path, fig, dpi)
        return token

    def _may_fork(self):
        # Fork only a single-threaded process: another thread (a notebook kernel's)
        # may hold a lock the child would then wait on for ever.
        return self.jobs >= 2 and threading.active_count() == 1

    def _slot(self, suffix):
        """A new placeholder token and the temporary file its child writes."""
        if self._folder is None:
            self._folder = tempfile.mkdtemp(prefix="motovert-figures-")
        self._count += 1
        token = f"\x00motovert-figure-{os.getpid()}-{self._count}\x00"
        return token, os.path.join(self._folder, f"{self._count}.{suffix}")

    def submit_sections(self, sections, ctx):
        """Compute ``sections`` (``(anchor, build)`` pairs) in a forked worker meanwhile.

        The worker runs each ``build(ctx)`` in turn on its copy of ``ctx``, its figures
        drawn by children of its own, and pickles ``{anchor: (html, data, summary)}``
        (``summary``: the lines the section added to ``ctx.summary``).  Returns a handle
        for :meth:`collect_sections`, or None if no worker was started (then compute the
        sections here).
        """
        if not sections or not self._may_fork():
            return None
        _, path = self._slot("pickle")
        # Everything allocated so far is the worker's too: frozen, the worker's garbage
        # collections skip it instead of touching (and so copying) every page of it.
        gc.freeze()
        try:
            pid = os.fork()
        except OSError:
            return None
        finally:
            if os.getpid() == self._parent:
                gc.unfreeze()
        if pid == 0:  # the worker: compute, write, leave without the parent's exit code
            code = 1
            try:
                _work(sections, ctx, path, self.jobs)
                code = 0
            except BaseException:  # noqa: BLE001 - any failure: the parent computes them
                pass
            finally:
                os._exit(code)
        self.workers.append(pid)
        return pid, path

    def collect_sections(self, handle):
        """``{anchor: (html, data, summary)}`` of a worker, or None if it failed or hung."""
        if handle is None:
            return None
        pid, path = handle
        ok = self._wait(pid, SECTION_TIMEOUT_S)
        self.workers.remove(pid)
        if not ok:
            return None
        try:
            with open(path, "rb") as f:
                return pickle.load(f)  # noqa: S301 - our own child's file, in our own folder
        except (OSError, EOFError, pickle.UnpicklingError):
            return None

    def _wait(self, pid, timeout=None):
        """True if child ``pid`` exited cleanly within ``timeout`` [s] (default
        :data:`CHILD_TIMEOUT_S`); a child still running then is stopped."""
        timeout = CHILD_TIMEOUT_S if timeout is None else timeout
        deadline = time.monotonic() + timeout
        delay = 0.002
        while True:
            done, status = os.waitpid(pid, os.WNOHANG)
            if done:
                return os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0
            if time.monotonic() > deadline:
                self._stop(pid)
                return False
            time.sleep(delay)
            delay = min(2 * delay, 0.02)

    @staticmethod
    def _stop(pid):
        with contextlib.suppress(OSError):
            os.kill(pid, signal.SIGKILL)
        with contextlib.suppress(OSError):
            os.waitpid(pid, 0)

    def _finish(self, token):
        pid, path, fig, dpi = self.pending.pop(token)
        if self._wait(pid):
            try:
                with open(path, "rb") as f:
                    data = f.read()
                if data.startswith(b"<?xml") and data.rstrip().endswith(b"</svg>"):
                    self.done[token] = base64.b64encode(data).decode("ascii")
                    return
            except OSError:
                pass
        self.done[token] = encode_figure(fig, dpi)

    def resolve(self, text):
        """``text`` with every placeholder replaced by its SVG (waits for the children)."""
        for token in list(self.pending):
            self._finish(token)
        for token, data in self.done.items():
            text = text.replace(token, data)
        return text

    def close(self):
        """Stop children still drawing and remove the temporary files."""
        for pid, *_ in self.pending.values():
            self._stop(pid)
        for pid in self.workers:
            self._stop(pid)
        self.pending.clear()
        self.workers.clear()
        if self._folder is not None:
            shutil.rmtree(self._folder, ignore_errors=True)
            self._folder = None


def _work(sections, ctx, path, jobs):
    """The body of a section worker (a forked child): compute, resolve, pickle to ``path``."""
    global _ACTIVE
    _ACTIVE = own = FigureJobs(jobs)  # the parent's pending children are not ours to wait on
    try:
        results = {}
        for anchor, build in sections:
            start = len(ctx.summary)
            html, data = build(ctx)
            results[anchor] = (html, data, ctx.summary[start:])
        results = {a: (own.resolve(h), d, s) for a, (h, d, s) in results.items()}
    finally:
        own.close()
    partial = path + ".part"
    with open(partial, "wb") as f:
        pickle.dump(results, f, protocol=pickle.HIGHEST_PROTOCOL)
    os.replace(partial, path)  # the parent never reads a half-written file


@contextlib.contextmanager
def parallel_figures(jobs=None):
    """Draw the figures :func:`figure_base64` is given meanwhile in child processes.

    Yields the :class:`FigureJobs`; call its ``resolve(text)`` on the finished page
    before leaving the block.  Leaving (normally, by an error or Ctrl-C) stops any child
    still drawing and removes the temporary files.

    Parameters
    ----------
    jobs : int, optional
        Children at the same time (default ``MOTOVERT_FIGURE_JOBS`` or one per core).
    """
    global _ACTIVE
    outer, pool = _ACTIVE, FigureJobs(_jobs_setting() if jobs is None else jobs)
    _ACTIVE = pool
    try:
        yield pool
    finally:
        _ACTIVE = outer
        pool.close()


def figure_base64(fig, dpi):
    """``fig`` as base64 SVG text, or a placeholder for it inside :func:`parallel_figures`.

    ``fig`` is a matplotlib Figure, or a callable without arguments that builds one: a
    child then builds it as well as drawing it, so this process spends no time on it.
    """
    if _ACTIVE is None:
        return encode_figure(fig, dpi)
    return _ACTIVE.submit(fig, dpi)
