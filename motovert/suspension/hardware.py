"""The suspension hardware of a parameter set: which curve and stop sits at which corner.

A parameter TOML file may add, beside its numbers, the optional tables::

    [curves.damper_front]            # replaces c_sf in the nonlinear simulation
    velocity = [-2.0, -0.5, -0.1, 0.0, 0.1, 0.5, 2.0]   # [m/s] extension rate, rebound +
    force    = [-900, -500, -180, 0.0, 450, 1400, 2600] # [N] resisting force
    [curves.spring_front]            # replaces k_sf in the nonlinear simulation
    deflection = [-0.03, 0.0, 0.05, 0.08]   # [m] compression from the static position
    force      = [-600, 0.0, 1100, 2400]    # [N] change of spring force, pushing apart
    [curves.damper_rear]
    file = "rear_damper.csv"         # two columns, relative to the TOML file
    [bump_stops.front]
    clearance = 0.07                 # [m] compression before the stop touches
    k = 400000.0                     # [N/m]
    extension_clearance = 0.03       # [m] optional top-out spring ...
    k_top = 200000.0                 # [N/m] ... with its stiffness

The corners (``front``, ``rear``; ``seat`` on rider models) are the model's: its
:class:`~motovert.models.Schema` maps each to the spring and damper keys it replaces
(``front -> (k_sf, c_sf)``).  :func:`read_hardware` checks every key and value and
raises a :class:`~motovert.errors.ParameterError` naming the key and the reason.
"""

from dataclasses import dataclass, field
from pathlib import Path

from motovert._files import PARAMETER_FILE_MAX_BYTES, read_text_file
from motovert.errors import ParameterError
from motovert.suspension.curves import CURVE_COLUMNS, Curve
from motovert.suspension.stops import BumpStop

__all__ = ["Corner", "Hardware", "read_hardware", "read_curve_csv", "TABLES"]

#: The top-level TOML tables of suspension hardware.
TABLES = ("curves", "bump_stops")

_STOP_KEYS = ("clearance", "k", "extension_clearance", "k_top")


@dataclass(frozen=True)
class Corner:
    """The hardware of one suspension: spring and damper curves and a bump stop (each optional).

    ``spring_key`` and ``damper_key`` name the linear parameters they replace.
    """

    name: str
    spring_key: str
    damper_key: str
    damper: Curve = None
    spring: Curve = None
    stop: BumpStop = None

    def spring_force(self, compression, k):
        """Spring and stop force pushing apart [N] at compression d [m] (``k`` [N/m]
        the linear stiffness, used without a spring curve)."""
        f = k * compression if self.spring is None else self.spring(compression)
        return f if self.stop is None else f + self.stop.force(compression)

    def damper_force(self, velocity, c):
        """Damper force resisting an extension rate v [m/s] [N] (``c`` [N s/m] the linear
        damping, used without a damper curve)."""
        return c * velocity if self.damper is None else self.damper(velocity)

    def spring_force_array(self, compression, k):
        """:meth:`spring_force` over an array."""
        f = k * compression if self.spring is None else self.spring.evaluate(compression)
        return f if self.stop is None else f + self.stop.evaluate(compression)

    def damper_force_array(self, velocity, c):
        """:meth:`damper_force` over an array."""
        return c * velocity if self.damper is None else self.damper.evaluate(velocity)

    def tangents(self):
        """``{key: tangent}`` of the curves at the static position (stops do not touch there)."""
        out = {}
        if self.spring is not None:
            out[self.spring_key] = self.spring.tangent()
        if self.damper is not None:
            out[self.damper_key] = self.damper.tangent()
        return out

    def stiffest(self, k, c):
        """``{key: value}`` of the stiffest state the corner reaches: the steepest segments of
        its curves and its stops in contact (``k`` [N/m], ``c`` [N s/m] the linear values,
        used without a curve).  The nonlinear simulation passes through it, so the linear
        model there must be one double precision resolves too."""
        out = {}
        if self.spring is not None or self.stop is not None:
            spring = k if self.spring is None else max(self.spring.slopes)
            stops = [] if self.stop is None else [self.stop.k, self.stop.k_top or 0.0]
            out[self.spring_key] = spring + max(stops, default=0.0)
        if self.damper is not None:
            out[self.damper_key] = max(self.damper.slopes)
        return out


@dataclass(frozen=True)
class Hardware:
    """The corners of one parameter set that carry hardware, ``{corner name: Corner}``."""

    corners: dict = field(default_factory=dict)
    source: str = "<string>"

    def __bool__(self):
        return bool(self.corners)

    def tangents(self):
        """``{parameter key: tangent value}`` of every curve (see :meth:`Curve.tangent`)."""
        out = {}
        for corner in self.corners.values():
            out.update(corner.tangents())
        return out

    def stiffest(self, values):
        """``{key: value}`` of every corner at its stiffest (:meth:`Corner.stiffest`);
        ``values`` are the set's linear values."""
        out = {}
        for corner in self.corners.values():
            out.update(corner.stiffest(values[corner.spring_key], values[corner.damper_key]))
        return out

    def to_toml(self):
        """The hardware as TOML tables (points written out, even those read from a file)."""
        lines = []
        for name, corner in self.corners.items():
            for kind in ("damper", "spring"):
                curve = getattr(corner, kind)
                if curve is None:
                    continue
                lines.append(f"\n[curves.{kind}_{name}]")
                lines += [f"{k} = [{', '.join(repr(v) for v in vals)}]"
                          for k, vals in curve.to_dict().items()]
            if corner.stop is not None:
                lines.append(f"\n[bump_stops.{name}]")
                lines += [f"{k} = {v!r}" for k, v in corner.stop.to_dict().items()]
        return "\n".join(lines) + ("\n" if lines else "")

    def to_dict(self):
        """Plain JSON types: per corner its curves' points and its stop."""
        out = {}
        for name, corner in self.corners.items():
            out[name] = {kind: None if getattr(corner, kind) is None
                         else getattr(corner, kind).to_dict() for kind in ("damper", "spring")}
            out[name]["bump_stop"] = None if corner.stop is None else corner.stop.to_dict()
            out[name]["replaces"] = [k for k in corner.tangents()]
        return out


def _table(value, where):
    if not isinstance(value, dict):
        raise ParameterError(f"{where} must be a TOML table, got {type(value).__name__} "
                             f"{value!r:.40}")
    return value


def _corner_name(name, corners, where, model):
    if name not in corners:
        valid = ", ".join(corners) or "none"
        raise ParameterError(f"unknown suspension corner {name!r:.40} in [{where}]: model "
                             f"{model} has the corners {valid}")
    return name


def read_curve_csv(path, kind, where):
    """The two columns of a curve CSV: ``(x, force)`` lists.

    Blank lines and lines starting with ``#`` are skipped; a first line that is not two
    numbers is a header.  Values are separated by commas (or whitespace).
    """
    text = read_text_file(path, what=f"{where} file", max_bytes=PARAMETER_FILE_MAX_BYTES,
                          error=ParameterError)
    (xname, xunit), (fname, funit) = CURVE_COLUMNS[kind]
    x, f, header_allowed = [], [], True
    for number, line in enumerate(text.splitlines(), start=1):
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        cells = [c.strip() for c in (line.split(",") if "," in line else line.split())]
        try:
            values = [float(c) for c in cells]
        except ValueError:
            if header_allowed:
                header_allowed = False
                continue
            raise ParameterError(f"{where} file {str(path)!r} line {number}: not numbers: "
                                 f"{line!r:.60}") from None
        header_allowed = False
        if len(values) != 2:
            raise ParameterError(f"{where} file {str(path)!r} line {number}: needs 2 columns "
                                 f"({xname} [{xunit}], {fname} [{funit}]), got {len(values)}")
        x.append(values[0])
        f.append(values[1])
    if not x:
        raise ParameterError(f"{where} file {str(path)!r} holds no data rows ({xname} [{xunit}], "
                             f"{fname} [{funit}])")
    return x, f


def _curve(kind, table, where, base):
    (xname, _), (fname, _) = CURVE_COLUMNS[kind]
    table = _table(table, where)
    allowed = {xname, fname, "file"}
    unknown = sorted(str(k) for k in table if k not in allowed)
    if unknown:
        raise ParameterError(f"unknown key(s) {', '.join(unknown)} in [{where}]; valid: "
                             f"{xname}, {fname} (or file)")
    if "file" in table:
        if len(table) > 1:
            raise ParameterError(f"[{where}] gives both file and {xname}/{fname}: give one")
        name = table["file"]
        if not isinstance(name, str) or not name.strip():  # "" read the TOML's folder
            raise ParameterError(f"{where}.file must be a path string, got {name!r:.40}")
        x, f = read_curve_csv(Path(base) / name, kind, where)
        return Curve(kind, x, f, where)
    missing = [k for k in (xname, fname) if k not in table]
    if missing:
        raise ParameterError(f"[{where}] is missing {', '.join(missing)} (or give file)")
    return Curve(kind, table[xname], table[fname], where)


def _stop(table, where):
    table = _table(table, where)
    unknown = sorted(str(k) for k in table if k not in _STOP_KEYS)
    if unknown:
        raise ParameterError(f"unknown key(s) {', '.join(unknown)} in [{where}]; valid: "
                             f"{', '.join(_STOP_KEYS)}")
    missing = [k for k in ("clearance", "k") if k not in table]
    if missing:
        raise ParameterError(f"[{where}] is missing {', '.join(missing)}")
    return BumpStop(table["clearance"], table["k"], table.get("extension_clearance"),
                    table.get("k_top"), where=where)


def read_hardware(tables, *, corners, model, source="<string>", base="."):
    """Parse the ``curves`` and ``bump_stops`` tables of a parameter file.

    Parameters
    ----------
    tables : dict
        ``{"curves": {...}, "bump_stops": {...}}`` as TOML read them (either optional).
    corners : mapping
        The model's corners, ``{name: (spring key, damper key)}``.
    model : str
        The model's name, for messages.
    source : str, optional
        The file read, for messages.
    base : path, optional
        Folder that ``file = "..."`` paths are relative to (the TOML file's).

    Returns
    -------
    Hardware

    Raises
    ------
    ParameterError
        Naming the key and the reason: an unknown table, corner or key, a bad curve
        (see :class:`Curve`), a bad stop, or two corners of the model that are one
        suspension both given.
    """
    unknown = sorted(str(k) for k in tables if k not in TABLES)
    if unknown:
        raise ParameterError(f"{source}: unknown hardware table(s) {', '.join(unknown)}; "
                             f"valid: {', '.join(TABLES)}")
    found = {}
    curves = _table(tables.get("curves", {}), "curves")
    for key, table in curves.items():
        kind, _, name = str(key).partition("_")
        if kind not in CURVE_COLUMNS or not name:
            raise ParameterError(f"unknown curve table [curves.{key!s:.40}] in {source}; valid: "
                                 + ", ".join(f"curves.{k}_{c}" for c in corners
                                             for k in CURVE_COLUMNS))
        _corner_name(name, corners, f"curves.{key}", model)
        found.setdefault(name, {})[kind] = _curve(kind, table, f"curves.{key}", base)
    stops = _table(tables.get("bump_stops", {}), "bump_stops")
    for name, table in stops.items():
        _corner_name(name, corners, f"bump_stops.{name}", model)
        found.setdefault(name, {})["stop"] = _stop(table, f"bump_stops.{name}")
    by_keys = {}
    for name in found:
        other = by_keys.setdefault(tuple(corners[name]), name)
        if other != name:
            raise ParameterError(f"{source}: corners {other!r} and {name!r} of model {model} "
                                 f"are the same suspension ({', '.join(corners[name])}): give "
                                 "its hardware once")
    return Hardware({name: Corner(name, *corners[name], **parts)
                     for name, parts in found.items()}, source=source)


def corner_edges(model, hardware):
    """``{corner name: edge}``: the model's spring-damper edge of each hardware corner.

    The edge is the one whose stiffness and damping are the corner's parameter symbols
    (``front -> K4`` with k = k_sf, c = c_sf on the motorcycle).

    Raises
    ------
    ParameterError
        If the model has no such edge (a corner map that does not fit the graph).
    """
    out = {}
    for name, corner in hardware.corners.items():
        match = [e for e in model.graph.edges if e.kind == "spring_damper"
                 and str(e.k) == corner.spring_key and str(e.c) == corner.damper_key]
        if len(match) != 1:
            raise ParameterError(f"model {model.name!r} has no single spring-damper with "
                                 f"k = {corner.spring_key} and c = {corner.damper_key} for the "
                                 f"{name} hardware")
        out[name] = match[0]
    return out
