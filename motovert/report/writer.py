"""Writing the report folder safely: never half-written, never someone else's files lost.

The folder gets a marker file, :data:`MARKER`, that lists what motovert wrote there
(``sha256 <digest> <bytes> <name>`` per file).  A file motovert is about to write is
replaced only if it is absent or is exactly what motovert wrote last time; anything else
(a user's own ``report.html``, or motovert's report edited since) is kept and the write
is refused, with or without ``force``.
"""

import contextlib
import hashlib
import json
import os
import shutil
import tempfile
from pathlib import Path

from motovert.errors import InputError

__all__ = ["MARKER", "check_target", "write_outputs", "dumps"]

#: A file that marks a folder as one motovert wrote, so it may be refreshed without --force.
MARKER = ".motovert-report"

_HEADER = "written by motovert report\n"


def _digest(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _manifest(out_dir):
    """``{name: (digest, size)}`` from the marker file (None: no marker or an old one)."""
    try:
        text = (out_dir / MARKER).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return None
    entries = {}
    for line in text.splitlines():
        parts = line.split(" ", 3)
        if len(parts) == 4 and parts[0] == "sha256" and parts[2].isdigit():
            entries[parts[3]] = (parts[1], int(parts[2]))
    return entries or None


def _foreign(out_dir, names):
    """The names among ``names`` in ``out_dir`` that motovert did not write as they are."""
    manifest = _manifest(out_dir)
    legacy = manifest is None and (out_dir / MARKER).exists()  # a marker of motovert 0.1
    found = []
    for name in names:
        path = out_dir / name
        if not path.exists() and not path.is_symlink():
            continue
        if legacy and path.is_file():
            continue
        entry = (manifest or {}).get(name)
        ours = (entry is not None and path.is_file() and not path.is_symlink()
                and path.stat().st_size == entry[1] and _digest(path) == entry[0])
        if not ours:
            found.append(name)
    return found


def _resolved_parent(out_dir):
    """The real folder ``out_dir`` goes in; a loop of symbolic links is bad input."""
    try:
        return out_dir.resolve().parent
    except (OSError, RuntimeError) as exc:  # RuntimeError: a loop, Python < 3.13
        reason = getattr(exc, "strerror", None) or "a loop of symbolic links"
        raise InputError(f"cannot write the report folder {str(out_dir)!r}: {reason}") \
            from None


def check_target(out_dir, force, names=("report.html", "report.json")):
    """Refuse, before any work, a target that is a file, unwritable or someone else's folder.

    ``names`` are the files the report will write: one that exists and that motovert did
    not write (or that was changed since) is never replaced, even with ``force``.
    """
    out_dir = Path(out_dir)
    parent = _resolved_parent(out_dir)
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
    if not out_dir.is_dir():
        return
    if not os.access(out_dir, os.W_OK | os.X_OK):
        raise InputError(f"cannot write the report folder {str(out_dir)!r}: permission denied")
    if any(out_dir.iterdir()) and not (out_dir / MARKER).exists() and not force:
        raise InputError(f"report folder {str(out_dir)!r} holds files motovert did not write; "
                         "choose another --out or pass --force to add the report to it")
    foreign = _foreign(out_dir, names)
    if foreign:
        raise InputError(f"report folder {str(out_dir)!r}: {', '.join(foreign)} was not written "
                         "by motovert (or was changed since); it is kept and not replaced, "
                         "even with --force: move it away or choose another --out")


@contextlib.contextmanager
def _interrupts_deferred():
    """Hold Ctrl-C while the files move into place; raise it afterwards."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: caught.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if caught:
        raise KeyboardInterrupt


def write_outputs(out_dir, files, *, force=False):
    """Write ``files`` (name -> text) into ``out_dir`` atomically.

    Everything is first written to a temporary folder beside ``out_dir``; the files are
    then moved into place with :func:`os.replace` (Ctrl-C held meanwhile), so a reader
    sees the old or the new files, never a partial one.  Files in ``out_dir`` that are
    not in ``files`` are left alone; a file in ``files`` that exists and that motovert did
    not write is never replaced.

    Raises
    ------
    InputError
        If ``out_dir`` holds files of someone else's and ``force`` is False, or holds one
        of ``files`` that motovert did not write; if it cannot be written (the message
        names ``out_dir``, never a temporary name).
    """
    out_dir = Path(out_dir)
    check_target(out_dir, force, names=tuple(files))
    parent = _resolved_parent(out_dir)
    try:
        parent.mkdir(parents=True, exist_ok=True)
        staging = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}-", dir=parent))
    except OSError as exc:
        raise InputError(f"cannot write the report folder {str(out_dir)!r}: "
                         f"{exc.strerror}") from None
    try:
        lines = [_HEADER]
        for name, text in files.items():
            data = text.encode("utf-8")
            (staging / name).write_bytes(data)
            lines.append(f"sha256 {hashlib.sha256(data).hexdigest()} {len(data)} {name}\n")
        (staging / MARKER).write_text("".join(lines), encoding="utf-8")
        with _interrupts_deferred():
            out_dir.mkdir(exist_ok=True)
            for name in [*files, MARKER]:
                os.replace(staging / name, out_dir / name)
    except OSError as exc:
        raise InputError(f"cannot write the report folder {str(out_dir)!r}: "
                         f"{exc.strerror or exc}") from None
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return [out_dir / name for name in files]


def dumps(data):
    """JSON text of the report's numbers (NaN refused)."""
    return json.dumps(data, indent=2, allow_nan=False)
