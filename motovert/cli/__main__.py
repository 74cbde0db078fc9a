"""``python -m motovert.cli``: the same as the ``motovert`` command (see motovert/__main__)."""

import runpy

runpy.run_module("motovert", run_name="__main__")
