"""``python -m motovert.cli``: the same as the ``motovert`` command."""

import sys

from motovert.cli import main

sys.exit(main())
