"""``python -m motovert``: the same as the ``motovert`` command."""

import sys

try:
    from motovert.cli import console
except KeyboardInterrupt:  # Ctrl-C while the package itself is imported
    print("motovert: interrupted", file=sys.stderr)
    sys.exit(130)

console()
