"""Reading and writing the user's files safely: size caps, UTF-8, no half-written results.

Every text file motovert reads (parameter sets, graph files, road profiles) goes
through :func:`read_text_file`.  It opens the path without blocking, refuses what
is not a regular file (a directory, a FIFO, ``/dev/zero``), refuses a file larger
than its cap *before* reading it and never reads more than ``cap + 1`` bytes (a
file that grows while it is read is caught too), and decodes strict UTF-8.  Every
failure is one error naming the path and the reason.

:func:`write_text_file` (and :func:`write_file`, for figures) writes through a new
temporary file in the same folder and renames it over the target, so a target is
never half-written, a folder or a special file is never overwritten, and the temporary
file is removed whatever happens.
"""

import contextlib
import os
import stat
import tempfile
from pathlib import Path

from motovert.errors import InputError

__all__ = ["read_text_file", "write_text_file", "write_file", "PARAMETER_FILE_MAX_BYTES",
           "GRAPH_FILE_MAX_BYTES", "ROAD_FILE_MAX_BYTES"]

#: Largest parameter-set file read [bytes] (4 MiB; a set is a few hundred bytes).
PARAMETER_FILE_MAX_BYTES = 4 * 2**20
#: Largest graph file read [bytes] (4 MiB; the motorcycle's graph is about 2 kB).
GRAPH_FILE_MAX_BYTES = 4 * 2**20
#: Largest road-profile CSV read [bytes] (64 MiB: about 2 million (x, h) rows, i.e. 2000 km
#: at 1 m spacing or 20 km at 1 cm, more than any measured profile a time simulation uses).
ROAD_FILE_MAX_BYTES = 64 * 2**20


def _kind(mode):
    """A word for a file that is not a regular file."""
    if stat.S_ISDIR(mode):
        return "a directory"
    if stat.S_ISFIFO(mode):
        return "a FIFO (named pipe)"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def _as_path(path, what, error):
    if isinstance(path, bool) or not isinstance(path, (str, os.PathLike)):
        raise error(f"{what} must be a path (str or os.PathLike), got {type(path).__name__} "
                    f"{path!r:.60}")
    try:
        path = Path(path)
    except TypeError as exc:  # an os.PathLike whose __fspath__ returns no str
        raise error(f"{what} must be a path, got {path!r:.60}: {exc}") from None
    if not str(path) or "\x00" in str(path):
        raise error(f"{what} must be a non-empty path without NUL characters, got "
                    f"{str(path)!r:.60}")
    return path


def read_text_file(path, *, what, max_bytes, error=InputError):
    """The text of a regular UTF-8 file of at most ``max_bytes`` bytes.

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    what : str
        What it is, for messages, e.g. ``"parameter file"``.
    max_bytes : int
        The cap [bytes]; a larger file is refused before it is read.
    error : type, optional
        The exception class raised (default :class:`~motovert.errors.InputError`).

    Returns
    -------
    str
        The decoded text (a leading UTF-8 byte-order mark removed).

    Raises
    ------
    InputError (or ``error``)
        Naming the path: it does not exist or cannot be opened, is not a regular
        file, is larger than ``max_bytes``, or is not valid UTF-8.
    """
    path = _as_path(path, what, error)
    where = f"{what} {str(path)!r}"
    try:
        # O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below.
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except OSError as exc:
        raise error(f"cannot read {where}: {exc.strerror or exc}") from None
    try:
        with os.fdopen(fd, "rb") as handle:
            info = os.fstat(handle.fileno())
            if not stat.S_ISREG(info.st_mode):
                raise error(f"cannot read {where}: it is {_kind(info.st_mode)}, not a "
                            "regular file")
            if info.st_size > max_bytes:
                raise error(f"cannot read {where}: it has {info.st_size} bytes, more than the "
                            f"limit of {max_bytes} bytes for a {what}")
            data = handle.read(max_bytes + 1)
    except OSError as exc:
        raise error(f"cannot read {where}: {exc.strerror or exc}") from None
    if len(data) > max_bytes:
        raise error(f"cannot read {where}: it holds more than the limit of {max_bytes} bytes "
                    f"for a {what}")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise error(f"cannot read {where}: it is not UTF-8 text (byte {exc.start}, line "
                    f"{line}: {data[exc.start:exc.start + 1]!r})") from None
    return text.removeprefix("\ufeff")


def write_text_file(path, text, *, what, error=InputError):
    """Write ``text`` as UTF-8 to ``path`` atomically; return the path.

    The text goes to a temporary file in the target's folder, which is then
    renamed over the target: readers see the old file or the new one, never half
    of one.  A target that is a folder (or another non-regular file) is refused,
    and the temporary file is removed on any failure (see :func:`write_file`).

    Raises
    ------
    InputError (or ``error``)
        Naming the path, if it is a folder or cannot be written.
    """
    def write(tmp):
        with open(tmp, "w", encoding="utf-8") as handle:
            handle.write(text)

    return write_file(path, write, what=what, error=error)


def write_file(path, write, *, what, error=InputError):
    """Make ``path`` atomically with ``write(tmp)``, which writes a temporary file; return it.

    The temporary file is new (never the name of an existing file), lies in the
    target's folder and ends in the target's suffix (a figure's format follows it);
    it is renamed over the target, which keeps its permissions.  A target that is a
    folder, a device, a FIFO or a link to one is refused, never replaced.

    Raises
    ------
    InputError (or ``error``)
        Naming the path, if it is not a regular file or cannot be written.
    """
    path = _as_path(path, what, error)
    where = f"{what} {str(path)!r}"
    try:
        info = os.stat(path)
    except FileNotFoundError:
        info = None
    except OSError as exc:
        raise error(f"cannot write {where}: {exc.strerror or exc}") from None
    if info is not None and not stat.S_ISREG(info.st_mode):
        raise error(f"cannot write {where}: it is {_kind(info.st_mode)}, not a regular file")
    # The new file keeps the old one's permissions; a new file gets rw-r--r--.
    mode = stat.S_IMODE(info.st_mode) if info is not None else 0o644
    tmp = None
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.",
                                   suffix=f".tmp{path.suffix}")
        os.close(fd)
        write(tmp)
        os.chmod(tmp, mode)
        os.replace(tmp, path)
        tmp = None
    except UnicodeEncodeError as exc:
        raise error(f"cannot write {where}: the text is not encodable as UTF-8 "
                    f"({exc.reason})") from None
    except OSError as exc:
        raise error(f"cannot write {where}: {exc.strerror or exc}") from None
    finally:
        if tmp is not None:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
    return path
