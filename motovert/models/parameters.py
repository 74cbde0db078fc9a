"""Parameter sets with units: validated at construction, read from and written to TOML.

A :class:`ParameterSet` is an immutable mapping ``key -> float`` (SI units) checked
against its model's :class:`Schema`: every key known, every required key given,
every value a finite number in its valid range.  Errors speak physics::

    ParameterError: front suspension stiffness k_sf must be > 0 [N/m], got -1.0
"""

import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from motovert._files import PARAMETER_FILE_MAX_BYTES, read_text_file, write_text_file
from motovert._validate import check_nonnegative, check_positive, check_real
from motovert.errors import ParameterError, UnknownParameterError

__all__ = ["Spec", "Schema", "ParameterSet"]


def _toml_string(text):
    """``text`` as a TOML basic string, every character TOML forbids raw escaped."""
    out = []
    for ch in str(text):
        if ch in '"\\':
            out.append("\\" + ch)
        elif (ord(ch) < 0x20 and ch != "\t") or ord(ch) == 0x7F:
            out.append(f"\\u{ord(ch):04X}")
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def _comment(text):
    """A TOML comment line: control characters (not allowed in comments) become '?'."""
    clean = "".join("?" if (ord(c) < 0x20 and c != "\t") or ord(c) == 0x7F else c for c in text)
    return f"# {clean}"


@dataclass(frozen=True)
class Spec:
    """One parameter: meaning, unit, range rule, default.

    ``rule`` is ``"positive"`` (> 0), ``"nonnegative"`` (>= 0) or ``"real"`` (any finite
    value, e.g. a signed offset).
    """

    description: str
    unit: str
    rule: str = "positive"
    default: float = None

    def check(self, key, value):
        check = {"positive": check_positive, "nonnegative": check_nonnegative,
                 "real": check_real}[self.rule]
        return check(value, key, self.unit, label=self.description)


class Schema(Mapping):
    """The ordered parameter specs of one model, ``key -> Spec``.

    ``corners`` maps each suspension that may carry hardware (damper and spring curves,
    bump stops: :mod:`motovert.suspension`) to the ``(spring key, damper key)`` it
    replaces, e.g. ``{"front": ("k_sf", "c_sf")}``.
    """

    def __init__(self, model, specs, corners=None, check=None):
        self.model = model
        self._specs = dict(specs)
        self.corners = dict(corners or {})
        #: Optional check of a whole set, ``check(values)``: raises ParameterError for
        #: values each in range that together make no vehicle (e.g. a shock of no length).
        self.check = check

    def __getitem__(self, key):
        return self._specs[key]

    def __iter__(self):
        return iter(self._specs)

    def __len__(self):
        return len(self._specs)

    def failures(self, fixed, varied):
        """The whole-set :attr:`check` of many sets at once, each distinct path run once.

        Parameters
        ----------
        fixed : mapping of str -> float
            The values every set shares.
        varied : mapping of str -> ndarray (n,)
            The values that differ from set to set.

        Returns
        -------
        list of (ndarray of int, ParameterError)
            The rows that fail, grouped by the error the check raises for them, each group
            in ascending order (empty if every set passes or there is no check).

        Notes
        -----
        The check is a function of the values it reads: the sets that agree with one set
        on the varied keys its check read go the same way through it, to the same result.
        So the check runs once per distinct combination of the keys it actually reads (once
        in all when it reads no varied key, e.g. a geometry check of a batch of
        stiffnesses), not once per set.
        """
        if self.check is None or not varied:
            return []
        keys = list(varied)
        columns = np.stack([np.asarray(varied[k], float) for k in keys], axis=-1)
        failed = []
        pending = [(np.arange(columns.shape[0]), frozenset())]  # rows, the keys they share
        while pending:
            rows, shared = pending.pop()
            error, read = self._check_one(fixed, keys, columns[rows[0]])
            if read <= shared:  # every row of the group goes the way of its first
                same, others = np.arange(rows.size), []
            else:  # split the group by the values of what the check read
                groups = _groups(columns[rows][:, sorted(read)])
                same = next(g for g in groups if g[0] == 0)
                others = [(rows[g], shared | read) for g in groups if g[0] != 0]
            if error is not None:
                failed.append((rows[same], error))
            pending += others
        return sorted(failed, key=lambda group: group[0][0])

    def _check_one(self, fixed, keys, row):
        """``(error or None, indices of the varied keys the check read)`` of one set."""
        one = _ReadRecorder({**fixed, **dict(zip(keys, map(float, row), strict=True))})
        try:
            self.check(one)
            error = None
        except ParameterError as exc:
            error = exc
        return error, frozenset(j for j, k in enumerate(keys) if one.was_read(k))


class _ReadRecorder(Mapping):
    """A set of values that records which keys a check reads.

    A read-only mapping, not a dict: every way of reading it (``v[k]``, ``get``, ``in``,
    ``dict(v)``, ``{**v}``, ``v == w``, iteration) goes through ``__getitem__`` or
    ``__iter__``, so no read escapes the record (a dict subclass is compared, and read by
    ``json`` or ``copy``, in C, past any method it overrides).
    """

    def __init__(self, values):
        self._values = dict(values)
        self._read = set()
        self._all = False

    def __getitem__(self, key):
        self._read.add(key)
        return self._values[key]

    def __iter__(self):
        self._all = True  # whoever walks the keys may read any of them
        return iter(self._values)

    def __len__(self):
        return len(self._values)

    def was_read(self, key):
        return self._all or key in self._read


def _groups(columns):
    """Row indices (ascending) of each distinct row of ``columns`` (m, k), NaN equal to NaN."""
    _, inverse = np.unique(columns, axis=0, return_inverse=True)
    inverse = inverse.ravel()
    order = np.argsort(inverse, kind="stable")
    return np.split(order, np.flatnonzero(np.diff(inverse[order])) + 1)


class ParameterSet(Mapping):
    """Validated parameter values of one model (SI units).

    Parameters
    ----------
    schema : Schema
        The model's parameter specs.
    values : mapping of str -> float
        A value for every key without a default; unknown keys are an error.
    name : str, optional
        A label, e.g. ``"sport"``.
    notes : str, optional
        Where the values come from.
    hardware : Hardware, optional
        Damper and spring curves and bump stops (:mod:`motovert.suspension`); the
        values then hold the linearisation of the keys they replace.
    linearisation : str, optional
        How those values linearise the hardware: ``"tangent"`` (default with hardware)
        or ``"equivalent"`` (see :func:`motovert.suspension.equivalent_linearisation`).

    Raises
    ------
    ParameterError
        Listing unknown or missing keys, or naming an out-of-range value.
    """

    def __init__(self, schema, values, name="custom", notes="", hardware=None,
                 linearisation=None):
        if not isinstance(schema, Schema):
            raise ParameterError(f"a parameter set needs a Schema, got {type(schema).__name__}")
        if not isinstance(values, Mapping):
            raise ParameterError(f"{schema.model} parameter values must be a mapping "
                                 f"{{key: value}}, got {type(values).__name__}")
        values = dict(values)
        unknown = sorted(str(k) for k in values if not isinstance(k, str) or k not in schema)
        if unknown:
            raise ParameterError(f"unknown {schema.model} parameter(s): {', '.join(unknown)}; "
                                 f"valid: {', '.join(schema)}")
        missing = [k for k, s in schema.items() if k not in values and s.default is None]
        if missing:
            raise ParameterError(f"missing {schema.model} parameter(s): {', '.join(missing)}")
        self.schema, self.name, self.notes = schema, name, notes
        #: Suspension hardware (:class:`motovert.suspension.Hardware`), or None.
        self.hardware = hardware or None
        #: ``"tangent"`` or ``"equivalent"`` with hardware, else None.
        self.linearisation = (linearisation or "tangent") if self.hardware else None
        self._values = {k: s.check(k, values.get(k, s.default)) for k, s in schema.items()}
        if schema.check is not None:
            schema.check(self._values)

    def __getitem__(self, key):
        try:
            return self._values[key]
        except KeyError:
            raise UnknownParameterError(f"unknown {self.schema.model} parameter {key!r}; valid: "
                                 f"{', '.join(self.schema)}") from None

    def __iter__(self):
        return iter(self._values)

    def __len__(self):
        return len(self._values)

    def __repr__(self):
        inner = ", ".join(f"{k}={v:g}" for k, v in self._values.items())
        return f"ParameterSet({self.schema.model}:{self.name}, {inner})"

    def replace(self, **changes):
        """A new set with some values changed (validated again)."""
        return ParameterSet(self.schema, {**self._values, **changes}, name=f"{self.name}*",
                            notes=self.notes, hardware=self.hardware,
                            linearisation=self.linearisation)

    def to_dict(self):
        """Plain ``{key: value}`` in SI units."""
        return dict(self._values)

    def table(self):
        """Rows ``(key, value, unit, description)`` for printing."""
        return [(k, v, self.schema[k].unit, self.schema[k].description)
                for k, v in self._values.items()]

    # -- TOML ---------------------------------------------------------------------------------
    def to_toml(self):
        """The set as TOML text, one ``key = value  # [unit] description`` line per parameter."""
        lines = [_comment(f"motovert parameter set {self.name!r} for model "
                          f"{self.schema.model!r}")]
        lines += [_comment(line) for line in str(self.notes).splitlines() if line.strip()]
        lines.append(f"model = {_toml_string(self.schema.model)}")
        lines.append(f"name = {_toml_string(self.name)}")
        for key, value, unit, desc in self.table():
            lines.append(f"{key} = {value!r}  # [{unit}] {desc}")
        text = "\n".join(lines) + "\n"
        return text if self.hardware is None else text + self.hardware.to_toml()

    def save(self, path):
        """Write :meth:`to_toml` to ``path`` atomically; return the path.

        The text goes to a temporary file beside ``path`` that is renamed over it,
        so the file is never half-written and no temporary file is left behind.

        Raises
        ------
        InputError
            Naming the path, if it is a folder or cannot be written.
        """
        return write_text_file(path, self.to_toml(), what="parameter file")

    @classmethod
    def from_toml(cls, schema, text, *, source="<string>"):
        """Parse TOML text (as written by :meth:`to_toml`) into a validated set."""
        if not isinstance(text, str):
            raise ParameterError(f"{source}: TOML text must be a str, got {type(text).__name__}")
        try:
            data = tomllib.loads(text)
        except RecursionError:
            raise ParameterError(f"{source} is not valid TOML: nested too deeply") from None
        except tomllib.TOMLDecodeError as exc:
            raise ParameterError(f"{source} is not valid TOML: {exc}") from None
        model = data.pop("model", schema.model)
        if model != schema.model:
            raise ParameterError(f"{source} holds parameters of model {model!r:.60}, "
                                 f"not {schema.model!r}")
        origin = data.pop("name", None)  # the set it was copied from, if any
        if origin is not None and not isinstance(origin, str):
            raise ParameterError(f"{source}: the set's name must be a string, got "
                                 f"{origin!r:.60}")
        if source == "<string>":
            name, notes = str(origin if origin is not None else source), "read from a string"
        else:  # an edited file is that file, not the set it was copied from
            name = Path(source).name
            notes = f"read from {source}" + ("" if origin is None else
                                             f" (a copy of set {origin!r})")
        hardware = _hardware(schema, data, source)
        bad = [k for k, v in data.items() if isinstance(v, bool)
               or not isinstance(v, (int, float)) or not math.isfinite(v)]
        for key in bad:
            if key in schema:
                schema[key].check(key, data[key])
        if hardware:
            tangents = hardware.tangents()
            given = [f"{k} = {data[k]:g}" for k in tangents if isinstance(data.get(k), (int, float))
                     and not isinstance(data.get(k), bool)]
            data.update(tangents)
            notes += ("; hardware curves linearised by their tangents at the static position: "
                      + ", ".join(f"{k} = {v:.6g}" for k, v in tangents.items())
                      + (f" (replacing the file's {', '.join(given)})" if given else ""))
        return cls(schema, data, name=name, notes=notes, hardware=hardware)

    @classmethod
    def load(cls, schema, path):
        """Read a TOML file into a validated set.

        The file must be a regular UTF-8 file of at most
        :data:`~motovert._files.PARAMETER_FILE_MAX_BYTES` bytes (4 MiB).

        Raises
        ------
        ParameterError
            Naming the path, if it cannot be read, is not a regular file, is too
            large, is not UTF-8 or not TOML, or holds a bad value.
        """
        text = read_text_file(path, what="parameter file", max_bytes=PARAMETER_FILE_MAX_BYTES,
                              error=ParameterError)
        return cls.from_toml(schema, text, source=str(path))


def _hardware(schema, data, source):
    """Pop the hardware tables (``curves``, ``bump_stops``) from ``data`` and parse them."""
    from motovert.suspension.hardware import TABLES, read_hardware

    tables = {k: data.pop(k) for k in TABLES if k in data}
    if not tables:
        return None
    if not schema.corners:
        raise ParameterError(f"{source}: model {schema.model!r} has no suspension corners for "
                             f"hardware tables ({', '.join(tables)}); a graph file's corners "
                             "are its spring-dampers with an actuator (a force driver with an "
                             "input) on the same two nodes")
    base = Path.cwd() if source == "<string>" else Path(source).parent
    return read_hardware(tables, corners=schema.corners, model=schema.model, source=source,
                         base=base)
