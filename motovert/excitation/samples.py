"""A measured road: a profile of samples, linear between them, read from and written to CSV."""

__all__ = ["Samples"]

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from motovert._files import ROAD_FILE_MAX_BYTES, read_text_file, write_text_file
from motovert.errors import InputError
from motovert.excitation.profile import Profile, on_road, set_fields


# --------------------------------------------------------------------------- samples
@dataclass(frozen=True, init=False, repr=False, eq=False)
class Samples(Profile):
    """A measured or user-given profile: linear interpolation between samples.

    Parameters
    ----------
    x : array_like
        Distances [m]: 1-D, finite, strictly increasing, at least 2 of them.
    h : array_like
        Road heights [m] at ``x``: finite, as many as ``x``.

    Notes
    -----
    Outside [x[0], x[-1]] the road **holds its end values** (h[0] before, h[-1] after),
    so the profile has no artificial jump at its ends; subtract h[0] if the bike is to
    start on a road at 0.  The slope is the exact slope of the interpolant: piecewise
    constant, (h[i+1] - h[i]) / (x[i+1] - x[i]) on [x[i], x[i+1]), 0 outside.  The
    arrays are stored read-only; two ``Samples`` are equal if their arrays are.

    Examples
    --------
    >>> road = Samples([0.0, 1.0, 3.0], [0.0, 0.02, 0.0])
    >>> road.height([-1.0, 0.5, 2.0, 9.0]), road.slope(2.0)
    (array([0.  , 0.01, 0.01, 0.  ]), -0.01)
    """

    kind: ClassVar[str] = "samples"
    x: np.ndarray
    h: np.ndarray

    def __init__(self, x, h):
        xs = self._column(x, "x", "distances")
        hs = self._column(h, "h", "heights")
        if xs.size != hs.size:
            raise InputError(f"Samples x and h must have the same length, got {xs.size} "
                             f"distances and {hs.size} heights")
        if xs.size < 2:
            raise InputError(f"Samples need at least 2 points (x [m], h [m]), got {xs.size}")
        steps = np.diff(xs)
        if np.any(steps <= 0):
            i = int(np.argmax(steps <= 0))
            raise InputError(f"Samples x must increase strictly [m]; x[{i + 1}] = "
                             f"{float(xs[i + 1])!r} follows x[{i}] = {float(xs[i])!r}")
        i = int(np.argmax(np.abs(hs)))
        on_road(float(hs[i]), f"h[{i}]", "m", "Samples height")
        with np.errstate(over="ignore"):  # refused just below, naming the two points
            grades = np.diff(hs) / steps
        if not np.all(np.isfinite(grades)):
            i = int(np.argmax(~np.isfinite(grades)))
            raise InputError(f"Samples grade between x[{i}] = {float(xs[i])!r} and x[{i + 1}] "
                             f"= {float(xs[i + 1])!r} [m] overflows double precision: the "
                             f"height changes by {float(hs[i + 1] - hs[i]):g} m over "
                             f"{float(steps[i]):g} m")
        xs.setflags(write=False)
        hs.setflags(write=False)
        set_fields(self, x=xs, h=hs, _grades=grades)

    @staticmethod
    def _column(values, name, what):
        try:
            arr = np.array(values, dtype=float)
        except (TypeError, ValueError) as exc:
            raise InputError(f"Samples {name} must be real {what} [m], got {values!r}") from exc
        if arr.ndim != 1:
            raise InputError(f"Samples {name} must be a 1-D array of {what} [m], "
                             f"got shape {arr.shape}")
        bad = ~np.isfinite(arr)
        if np.any(bad):
            i = int(np.argmax(bad))
            raise InputError(f"Samples {name} must be finite [m]; "
                             f"{name}[{i}] = {float(arr[i])!r}")
        return arr

    @classmethod
    def from_csv(cls, path):
        """Read a profile from a text file of two columns: x [m], h [m].

        Columns are separated by a comma (or, on lines without one, by white space).
        The first line may be a header (a line none of whose fields is a number); blank
        lines and lines starting with ``#`` are skipped.

        Parameters
        ----------
        path : str or os.PathLike
            The file.

        Returns
        -------
        Samples

        Raises
        ------
        InputError
            If the file cannot be read, is not a regular file, is larger than
            :data:`~motovert._files.ROAD_FILE_MAX_BYTES` (64 MiB) or is not UTF-8
            text, a line does not hold two numbers, a value is NaN or infinite, x
            does not increase strictly, or there are fewer than two points; the
            message names the file and the line.
        """
        text = read_text_file(path, what="road profile file", max_bytes=ROAD_FILE_MAX_BYTES)
        where = f"road profile file '{path}'"
        xs, hs, last = [], [], None
        for lineno, raw in enumerate(text.splitlines(), start=1):
            line = raw.strip()
            if not line or line.startswith("#"):
                continue
            fields = [f.strip() for f in line.split(",")] if "," in line else line.split()
            numbers = [parse_float(f) for f in fields]
            if last is None and not xs and all(v is None for v in numbers):
                last = lineno            # the header line
                continue
            at = f"{where}, line {lineno}"
            if len(fields) != 2:
                raise InputError(f"{at}: expected 2 columns (x [m], h [m]), "
                                 f"got {len(fields)}: {line!r:.80}")
            for name, field, value in zip(("x", "h"), fields, numbers, strict=True):
                if value is None:
                    raise InputError(f"{at}: {name} is not a number, got {field!r:.80}")
                if not math.isfinite(value):
                    raise InputError(f"{at}: {name} must be finite [m], got {field!r:.80}")
            on_road(numbers[1], "h", "m", f"{at}:")  # a height beyond 1000 km overflows
            if xs and numbers[0] <= xs[-1]:
                raise InputError(f"{at}: x must increase strictly [m], got x = "
                                 f"{numbers[0]!r} after x = {xs[-1]!r} (line {last})")
            xs.append(numbers[0])
            hs.append(numbers[1])
            last = lineno
        if len(xs) < 2:
            raise InputError(f"{where} must hold at least 2 points (x [m], h [m]), "
                             f"got {len(xs)}")
        try:
            return cls(xs, hs)
        except InputError as exc:  # a grade that overflows: say which file
            raise InputError(f"{where}: {exc}") from None

    def to_csv(self, path):
        """Write the samples as ``x [m],h [m]`` lines (with that header), exactly (repr)."""
        lines = ["x [m],h [m]"]
        lines += [f"{_fmt(x)},{_fmt(h)}" for x, h in zip(self.x, self.h, strict=True)]
        write_text_file(path, "\n".join(lines) + "\n", what="road profile file")

    @property
    def x_end(self):
        return float(self.x[-1])

    def to_dict(self):
        return {"kind": self.kind, "x": self.x.tolist(), "h": self.h.tolist()}

    def temporal_content(self, speed):
        """V / (2 dx), dx the median spacing of the points (the data's Nyquist frequency);
        0 for a flat profile."""
        if not np.any(self.h != self.h[0]):
            return 0.0, "a flat sampled profile"
        dx = float(np.median(np.diff(self.x)))
        return speed / (2 * dx), f"the sampled profile's point spacing ({dx:g} m)"

    def _height(self, x):
        return np.interp(x, self.x, self.h)

    def _slope(self, x):
        i = np.searchsorted(self.x, x, side="right") - 1
        inside = (i >= 0) & (i < self._grades.size)
        return np.where(inside, self._grades[np.clip(i, 0, self._grades.size - 1)], 0.0)

    def __eq__(self, other):
        if not isinstance(other, Samples):
            return NotImplemented
        return bool(np.array_equal(self.x, other.x) and np.array_equal(self.h, other.h))

    __hash__ = None

    def __repr__(self):
        return (f"Samples(<{self.x.size} points, x from {float(self.x[0])!r} "
                f"to {float(self.x[-1])!r} m>)")


def _fmt(value):
    return repr(float(value))


def parse_float(text):
    """``float(text)``, or None where the text is not a number (a header, a typo)."""
    try:
        return float(text)
    except ValueError:
        return None
