"""The ``motovert`` command.

Each subcommand lives in its own module of this package with a ``register(subparsers)``
function.  Every subcommand has ``--json``.  A :class:`~motovert.errors.MotovertError`
(or an unreadable/unwritable file) becomes one line on stderr and exit status 2,
never a traceback.
"""

import argparse
import importlib
import json
import pkgutil
import sys

from motovert.errors import MotovertError

__all__ = ["main", "SUBCOMMANDS"]

#: The order ``motovert --help`` lists subcommands in; other modules of this
#: package that define ``register`` follow alphabetically.
ORDER = ["report", "modes", "equations", "params", "bode", "ride", "simulate", "active"]


def _subcommands():
    found = [m.name for m in pkgutil.iter_modules(__path__)
             if m.name not in ("common", "__main__")]
    return [n for n in ORDER if n in found] + sorted(n for n in found if n not in ORDER)


SUBCOMMANDS = _subcommands()


def build_parser():
    parser = argparse.ArgumentParser(
        prog="motovert", description="Vertical dynamics of motorcycles from linear graphs.")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in SUBCOMMANDS:
        importlib.import_module(f"motovert.cli.{name}").register(sub)
    return parser


def emit(args, payload, text):
    """Print ``payload`` as JSON if ``--json`` was given, else ``text``."""
    if getattr(args, "json", False):
        print(json.dumps(payload, indent=2, allow_nan=False))
    else:
        print(text)


def main(argv=None):
    """Run the command line; return the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        args.run(args)
    except MotovertError as exc:
        print(f"motovert {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # e.g. `motovert modes | head`: the reader left, not an error
        sys.stderr.close()
        return 0
    except OSError as exc:
        where = f" {exc.filename!r}" if exc.filename else ""
        print(f"motovert {args.command}: error: {exc.strerror or exc}{where}", file=sys.stderr)
        return 2
    return 0
