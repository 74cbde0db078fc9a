"""The report's figures drawn to PNG on the machine's other cores while the report computes.

Drawing a figure (``savefig``: tick layout, text, rasterising) is most of the report's
time, and it needs nothing from the sections that follow.  Inside
:func:`parallel_figures` (which :func:`motovert.report.build_report` opens),
:func:`png_base64` forks a child process that draws the figure into a temporary PNG
file and returns at once with a placeholder; the caller goes on with the next section,
and :meth:`FigureJobs.resolve` swaps each placeholder for its PNG (base64) at the end.

Fork copies the figure as it is (copy-on-write memory): nothing is pickled, any
Figure a section builds can be drawn this way, and the PNG is the same bytes as one
drawn in this process.  Where fork is missing (Windows), refused (process limits) or a
child fails or hangs, the figure is drawn in this process instead: the page is the
same either way, only slower.  A process running other threads (a notebook kernel)
is never forked.  ``MOTOVERT_FIGURE_JOBS=1`` (or 0) draws every figure in
this process; the default is one job per available core.
"""

import base64
import contextlib
import gc
import io
import os
import shutil
import signal
import tempfile
import threading
import time

__all__ = ["png_base64", "parallel_figures", "FigureJobs", "encode_png"]

#: A child still drawing after this many seconds is stopped and the figure drawn here
#: (the largest report figure takes about 1 s of CPU; this only guards against a hang).
CHILD_TIMEOUT_S = 120.0

_ACTIVE = None  # the FigureJobs of the innermost parallel_figures(), if any


#: zlib level of the PNGs: 3 compresses a report figure in half the time of the default
#: 6, for files about 5 % larger.
PNG_COMPRESS_LEVEL = 3


def _draw(fig, file, dpi):
    fig.savefig(file, format="png", dpi=dpi, pil_kwargs={"compress_level": PNG_COMPRESS_LEVEL})


def _figure(fig):
    """``fig`` itself, or the Figure that ``fig()`` builds (a deferred figure)."""
    return fig() if callable(fig) else fig


def encode_png(fig, dpi):
    """``fig`` (a Figure, or a callable building one) drawn as PNG, base64 text, here."""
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
    text = os.environ.get("MOTOVERT_FIGURE_JOBS", "").strip()
    if text.isdigit():
        return int(text)
    return _cores()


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
        self.done = {}  # placeholder -> PNG (base64) of the figures drawn
        self._folder = None
        self._count = 0

    def submit(self, fig, dpi):
        """A placeholder for ``fig``'s PNG drawn by a child, or the PNG itself (base64).

        ``fig``: a Figure, or a callable building one (then built in the child).
        """
        if self.jobs < 2 or threading.active_count() > 1:
            # Fork only a single-threaded process: another thread (a notebook kernel's)
            # may hold a lock the child would then wait on for ever.
            return encode_png(fig, dpi)
        while len(self.pending) >= self.jobs:
            self._finish(next(iter(self.pending)))
        if self._folder is None:
            self._folder = tempfile.mkdtemp(prefix="motovert-figures-")
        self._count += 1
        token = f"\x00motovert-figure-{os.getpid()}-{self._count}\x00"
        path = os.path.join(self._folder, f"{self._count}.png")
        try:
            pid = os.fork()
        except OSError:
            return encode_png(fig, dpi)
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

    def _wait(self, pid):
        """True if child ``pid`` exited cleanly within :data:`CHILD_TIMEOUT_S`."""
        deadline = time.monotonic() + CHILD_TIMEOUT_S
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
                if data.startswith(b"\x89PNG"):
                    self.done[token] = base64.b64encode(data).decode("ascii")
                    return
            except OSError:
                pass
        self.done[token] = encode_png(fig, dpi)

    def resolve(self, text):
        """``text`` with every placeholder replaced by its PNG (waits for the children)."""
        for token in list(self.pending):
            self._finish(token)
        for token, data in self.done.items():
            text = text.replace(token, data)
        return text

    def close(self):
        """Stop children still drawing and remove the temporary files."""
        for pid, *_ in self.pending.values():
            self._stop(pid)
        self.pending.clear()
        if self._folder is not None:
            shutil.rmtree(self._folder, ignore_errors=True)
            self._folder = None


@contextlib.contextmanager
def parallel_figures(jobs=None):
    """Draw the figures :func:`png_base64` is given meanwhile in child processes.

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


def png_base64(fig, dpi):
    """``fig`` as base64 PNG text, or a placeholder for it inside :func:`parallel_figures`.

    ``fig`` is a matplotlib Figure, or a callable without arguments that builds one: a
    child then builds it as well as drawing it, so this process spends no time on it.
    """
    if _ACTIVE is None:
        return encode_png(fig, dpi)
    return _ACTIVE.submit(fig, dpi)
