"""Writing the report folder safely: never half-written, never someone else's files lost."""

import json
import os
import shutil
import tempfile
from pathlib import Path

from motovert.errors import InputError

__all__ = ["MARKER", "check_target", "write_outputs", "dumps"]

#: A file that marks a folder as one motovert wrote, so it may be refreshed without --force.
MARKER = ".motovert-report"


def check_target(out_dir, force):
    """Refuse, before any work, a target that is a file, unwritable or someone else's folder."""
    out_dir = Path(out_dir)
    parent = out_dir.resolve().parent
    existing = next((p for p in [parent, *parent.parents] if p.exists()), None)
    if existing is None or not existing.is_dir() or not os.access(existing, os.W_OK | os.X_OK):
        raise InputError(f"cannot write the report folder {str(out_dir)!r}: "
                         f"{str(existing or parent)!r} is not a writable folder")
    try:  # a real probe: permissions alone do not tell (root, read-only mounts, /proc)
        os.rmdir(tempfile.mkdtemp(prefix=".motovert-probe-", dir=existing))
    except OSError as exc:
        raise InputError(f"cannot write the report folder {str(out_dir)!r}: "
                         f"{exc.strerror}") from None
    if out_dir.exists() and not out_dir.is_dir():
        raise InputError(f"report folder {str(out_dir)!r} exists and is not a folder")
    if out_dir.is_dir() and any(out_dir.iterdir()) and not (out_dir / MARKER).exists() \
            and not force:
        raise InputError(f"report folder {str(out_dir)!r} holds files motovert did not write; "
                         "choose another --out or pass --force to add the report to it")


def write_outputs(out_dir, files, *, force=False):
    """Write ``files`` (name -> text) into ``out_dir`` atomically.

    Everything is first written to a temporary folder beside ``out_dir``; each
    file is then moved into place with :func:`os.replace`, so a reader sees the
    old or the new file, never a partial one.  Files in ``out_dir`` that are not
    in ``files`` are left alone.

    Raises
    ------
    InputError
        If ``out_dir`` holds files of someone else's and ``force`` is False.
    """
    out_dir = Path(out_dir)
    check_target(out_dir, force)
    parent = out_dir.resolve().parent
    parent.mkdir(parents=True, exist_ok=True)
    try:
        staging = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}-", dir=parent))
    except OSError as exc:
        raise InputError(f"cannot write the report folder {str(out_dir)!r}: "
                         f"{exc.strerror}") from None
    try:
        for name, text in {**files, MARKER: "written by motovert report\n"}.items():
            (staging / name).write_text(text, encoding="utf-8")
        out_dir.mkdir(exist_ok=True)
        for name in [*files, MARKER]:
            os.replace(staging / name, out_dir / name)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return [out_dir / name for name in files]


def dumps(data):
    """JSON text of the report's numbers (NaN refused)."""
    return json.dumps(data, indent=2, allow_nan=False)
