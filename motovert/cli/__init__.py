"""The ``motovert`` command.

Each subcommand lives in its own module of this package with a ``register(subparsers)``
function.  Every subcommand has ``--json``.  The contract of :func:`main`:

* exit status 0: the work is done (a reader that leaves early, ``motovert ... | head``,
  does not stop it);
* exit status 2: a bad input (an option, a parameter file, an output path), one line on
  stderr naming the culprit, before any model is built where the option alone tells;
* exit status 1: a computation that failed numerically (an overflow, a singular matrix,
  a symbolic failure, no memory) for the inputs given, one line naming those inputs;
* exit status 130: interrupted (Ctrl-C), one line, nothing half-written;
* exit status 70: an internal error (a bug: please report it), one line.

Never a traceback.  Numeric warnings (``RuntimeWarning``: overflow, invalid value) are
errors on the command line; other warnings are printed as one line each.
"""

import contextlib
import os
import sys

__all__ = ["main", "SUBCOMMANDS", "emit", "say"]

#: The order ``motovert --help`` lists subcommands in; other modules of this
#: package that define ``register`` follow alphabetically.
ORDER = ["report", "modes", "equations", "params", "bode", "ride", "simulate", "active"]

#: Exit statuses (see the module docstring).
EXIT_INPUT, EXIT_NUMERIC, EXIT_INTERNAL, EXIT_INTERRUPTED = 2, 1, 70, 130

#: Packages whose own exceptions mean "the numerics failed for these inputs".
_NUMERIC_PACKAGES = ("numpy", "scipy", "sympy", "mpmath", "control", "slycot")


def _subcommands():
    import pkgutil

    found = [m.name for m in pkgutil.iter_modules(__path__)
             if m.name not in ("common", "options", "__main__")]
    return [n for n in ORDER if n in found] + sorted(n for n in found if n not in ORDER)


SUBCOMMANDS = _subcommands()


class UsageError(Exception):
    """A command line argparse refused (its one-line message)."""


def _parser_class():
    import argparse

    class Parser(argparse.ArgumentParser):
        """argparse with one-line errors (no usage block) raised, not printed, and no
        abbreviated options (``--points`` is not ``--points-per-decade``)."""

        def __init__(self, *args, **kwargs):
            kwargs.setdefault("allow_abbrev", False)
            super().__init__(*args, **kwargs)

        def error(self, message):
            raise UsageError(f"{self.prog}: error: {message} (see {self.prog} --help)")

    return Parser


def build_parser():
    """The ``motovert`` argument parser with every subcommand."""
    import importlib

    import motovert

    parser = _parser_class()(
        prog="motovert", description="Vertical dynamics of motorcycles from linear graphs.")
    parser.add_argument("--version", action="version",
                        version=f"motovert {motovert.__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in SUBCOMMANDS:
        importlib.import_module(f"motovert.cli.{name}").register(sub)
    return parser


def say(line):
    """Print one line on stderr; if stderr is gone, go on quietly."""
    try:
        print(line, file=sys.stderr, flush=True)
    except (OSError, ValueError):  # closed pipe or closed file: nobody is listening
        pass


def _silence_stdout():
    """Point stdout at the null device after a broken pipe (no error at exit)."""
    import os

    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError, AttributeError):
        pass  # an in-process stdout without a file descriptor (tests): nothing to redirect


def emit(args, payload, text):
    """Print ``payload`` as JSON if ``--json`` was given, else ``text``.

    A reader that has left (a broken pipe) is not an error: the rest is dropped.
    """
    import json

    try:
        out = json.dumps(payload, indent=2, allow_nan=False) if getattr(args, "json", False) \
            else text
    except ValueError:  # inf/nan are not JSON: a numerical failure, never invalid output
        raise FloatingPointError(f"the result {_non_finite(payload)} is not a finite "
                                 "number") from None
    try:
        print(out, flush=True)
    except BrokenPipeError:
        _silence_stdout()


def _non_finite(value, where="result"):
    """The JSON path and value of the first inf/nan in ``value``, e.g. ``'health.lower' (inf)``."""
    import math

    items = (value.items() if isinstance(value, dict) else
             enumerate(value) if isinstance(value, (list, tuple)) else ())
    for key, item in items:
        found = _non_finite(item, f"{where}.{key}" if where != "result" else str(key))
        if found:
            return found
    if isinstance(value, float) and not math.isfinite(value):
        return f"{where!r} ({value})"
    return None


def _protect_negative_numbers(argv):
    """Let argparse read ``-1e-6``, ``-inf`` ... as values, not options.

    argparse takes a token that starts with ``-`` for an option unless it is a plain
    ``-5`` or ``-0.5``; a leading space makes any number a value (the option types strip
    it), for every numeric option at once.
    """
    protected = []
    for token in argv:
        if token.startswith("-") and token not in ("-", "--"):
            try:
                float(token)
            except ValueError:
                pass
            else:
                token = " " + token
        protected.append(token)
    return protected


def _command(argv):
    """The subcommand named in ``argv`` (for messages before parsing), else None."""
    return next((t for t in argv if t in SUBCOMMANDS), None)


def _one_line(text, limit=400):
    text = " ".join(str(text).split())
    # a control character from a file or an argument (an ESC sequence that recolours or
    # clears the terminal) is shown escaped, never sent to the terminal
    text = "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)
    return text if len(text) <= limit else text[:limit - 3] + "..."


#: C0 controls but newline and tab, DEL and the C1 controls, escaped on standard output:
#: a name from a file (a parameter file's stem, a table heading) holding an ESC sequence
#: would recolour or clear the terminal.  JSON escapes them already.
_CONTROLS = {c: repr(chr(c))[1:-1] for c in (*range(0x20), 0x7F, *range(0x80, 0xA0))
             if c not in (0x09, 0x0A)}


class _EscapingStream:
    """``stream`` with :data:`_CONTROLS` written escaped (everything else passed on)."""

    def __init__(self, stream):
        self._stream = stream

    def write(self, text):
        return self._stream.write(text.translate(_CONTROLS))

    def __getattr__(self, name):
        return getattr(self._stream, name)


def _given(argv):
    """The options the user gave with their values, for a numeric failure's message."""
    shown = [t.strip() for t in argv if t not in SUBCOMMANDS and t != "--json"]
    return " ".join(shown) if shown else "the defaults"


def _is_numeric_failure(exc):
    if isinstance(exc, (ArithmeticError, RuntimeWarning, MemoryError, RecursionError)):
        return True
    return type(exc).__module__.split(".")[0] in _NUMERIC_PACKAGES


def _run(argv, prog):
    import warnings

    from motovert.errors import MotovertError

    nul = next((i for i, a in enumerate(argv, start=1) if "\x00" in a), None)
    if nul is not None:  # only main([...]) can pass one; os.stat() then raised ValueError
        say(_one_line(f"{prog}: error: argument {nul} ({argv[nul - 1]!r:.60}) holds a NUL "
                      "character, which no value or file name can hold"))
        return EXIT_INPUT
    try:
        parser = build_parser()
        args = parser.parse_args(_protect_negative_numbers(argv))
    except UsageError as exc:
        say(_one_line(exc))
        return EXIT_INPUT
    except SystemExit as exc:  # --help, --version: printed, done
        return exc.code if isinstance(exc.code, int) else 0
    prog = f"motovert {args.command}"
    pending = []  # said after a run that succeeds: a failed one's error is its one line

    def show(message, category, filename, lineno, file=None, line=None):
        text = _one_line(f"{prog}: warning: {message}")
        if text not in pending:
            pending.append(text)

    try:
        with warnings.catch_warnings(), \
                contextlib.redirect_stdout(_EscapingStream(sys.stdout)):
            warnings.simplefilter("error", RuntimeWarning)
            warnings.showwarning = show
            args.run(args)
    except MotovertError as exc:
        say(_one_line(f"{prog}: error: {exc}"))
        return EXIT_INPUT
    except BrokenPipeError:  # e.g. `motovert modes | head`: the reader left, not an error
        _silence_stdout()
        return 0
    except MemoryError:
        say(_one_line(f"{prog}: error: out of memory for {_given(argv)}; make the problem "
                      "smaller (fewer points, a shorter duration, a larger time step)"))
        return EXIT_NUMERIC
    except OSError as exc:
        where = f" {exc.filename!r}" if exc.filename else ""
        say(_one_line(f"{prog}: error: {exc.strerror or exc}{where}"))
        return EXIT_INPUT
    except Exception as exc:  # noqa: BLE001 - the last resort: one line, never a traceback
        name = type(exc).__name__
        if _interrupted(exc):  # Ctrl-C inside an import: numpy re-raises it as ImportError
            raise KeyboardInterrupt from None
        if _is_numeric_failure(exc):
            say(_one_line(f"{prog}: error: the computation failed numerically ({name}: "
                          f"{exc}) with {_given(argv)}; these values make the problem "
                          "ill-posed or too large for floating point"))
            return EXIT_NUMERIC
        say(_one_line(f"{prog}: internal error: {name}: {exc} (please report)"))
        return EXIT_INTERNAL
    for text in pending:
        say(text)
    return 0


#: Set when Ctrl-C (SIGINT) arrives: an import it interrupts may turn the
#: KeyboardInterrupt into another error (numpy raises ImportError), which is still Ctrl-C.
_SIGINT_SEEN = []


def _on_sigint(signum, frame):
    _SIGINT_SEEN.append(signum)
    raise KeyboardInterrupt


def _interrupted(exc):
    """True if Ctrl-C was pressed, or a KeyboardInterrupt lies in the chain of ``exc``."""
    if _SIGINT_SEEN:
        return True
    seen = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, KeyboardInterrupt):
            return True
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__
    return False


def main(argv=None):
    """Run the command line; return the exit status (see the module docstring)."""
    argv = sys.argv[1:] if argv is None else [str(a) for a in argv]
    command = _command(argv)
    prog = f"motovert {command}" if command else "motovert"
    _SIGINT_SEEN.clear()
    import signal
    import threading

    main_thread = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, _on_sigint) if main_thread else None
    try:
        return _run(argv, prog)
    except KeyboardInterrupt:
        say(f"{prog}: interrupted")
        return EXIT_INTERRUPTED
    finally:
        if main_thread and previous is not None:
            signal.signal(signal.SIGINT, previous)


def console():
    """The ``motovert`` console script: :func:`main`, then exit with its status."""
    try:
        status = main()
    except KeyboardInterrupt:  # between the import and main's own handler
        say("motovert: interrupted")
        status = EXIT_INTERRUPTED
    if status == EXIT_INTERRUPTED or _nothing_left_running():
        # Ctrl-C means stop now: the interpreter's finalisation (a half-imported module's
        # clean-up, a library's exit hook) can meet the interrupt again and end the process
        # by the signal instead of with 130.  After a finished command the finalisation
        # only frees memory: about 0.6 s after a report (sympy's and matplotlib's objects
        # freed one by one) for nothing.  Nothing is left to write (outputs are atomic).
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except (OSError, ValueError):
                pass
        os._exit(status)
    sys.exit(status)


def _nothing_left_running():
    """True if no other thread and no multiprocessing child runs: an exit hook that would
    stop or join one (a Dask cluster's, multiprocessing's) then has nothing to do."""
    import threading

    if threading.active_count() > 1:
        return False
    multiprocessing = sys.modules.get("multiprocessing")
    return multiprocessing is None or not multiprocessing.active_children()
