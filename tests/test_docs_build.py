"""The documentation builds with Sphinx without a single warning.

``sphinx-build -W --keep-going -b html docs <tmp>``: MyST Markdown pages, the API
reference from the numpydoc docstrings (so a malformed docstring in motovert fails
here too).  Sphinx, myst-parser and numpydoc are test dependencies; nothing is skipped.
No network is used (no intersphinx).
"""

import os
import subprocess
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1] / "docs"


def test_docs_build_without_warnings(tmp_path):
    out = tmp_path / "html"
    env = {**os.environ, "MPLBACKEND": "Agg"}
    result = subprocess.run(
        [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html",
         "-d", str(tmp_path / "doctrees"), str(DOCS), str(out)],
        capture_output=True, text=True, timeout=600, env=env, check=False)
    assert result.returncode == 0, (f"sphinx-build failed ({result.returncode}):\n"
                                    f"{result.stderr[-8000:]}\n{result.stdout[-2000:]}")
    for page in ("index", "theory", "user_guide", "nomenclature", "api"):
        assert (out / f"{page}.html").is_file(), f"{page}.html was not built"
