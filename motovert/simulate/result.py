"""The result of a time simulation: every named output against time, with summaries."""

import csv
import io
import math
from dataclasses import dataclass, field

import numpy as np

from motovert.errors import ConvergenceError

__all__ = ["SimulationResult", "lift_off_intervals"]


def lift_off_intervals(t, load, label, edge):
    """Intervals where a tyre's total load is not positive (the wheel is off the ground).

    Parameters
    ----------
    t : numpy.ndarray
        Times [s].
    load : numpy.ndarray
        The tyre's total load, static plus dynamic, as the unclipped spring-damper
        force ``F0 - k x - c x'`` [N]: negative where the tyre would have to pull.
    label, edge : str
        The tyre's label (``"front"``) and its graph edge name (``"K1"``).

    Returns
    -------
    list of dict
        ``{"tire", "edge", "start", "end", "duration", "landed"}`` per interval, times
        [s] found by linear interpolation of the load between samples; ``landed`` is
        False for a wheel still in the air at the end of the record (then ``end`` is
        the last time).
    """
    off = load < 0
    if not off.any():
        return []
    edges = np.flatnonzero(np.diff(off.astype(np.int8)))
    starts = list(edges[~off[edges]] + 1)
    ends = list(edges[off[edges]] + 1)
    if off[0]:
        starts.insert(0, 0)
    out = []
    for k, i in enumerate(starts):
        t0 = float(t[0]) if i == 0 else _crossing(t, load, i - 1)
        if k < len(ends):
            j = ends[k]
            t1, landed = _crossing(t, load, j - 1), True
        else:
            t1, landed = float(t[-1]), False
        out.append({"tire": label, "edge": edge, "start": t0, "end": t1,
                    "duration": t1 - t0, "landed": landed})
    return out


def _crossing(t, y, i):
    """Time of the zero of y between samples i and i + 1 (linear interpolation)."""
    y0, y1 = float(y[i]), float(y[i + 1])
    if y1 == y0:
        return float(t[i + 1])
    return float(t[i] + (t[i + 1] - t[i]) * y0 / (y0 - y1))


def _finite(value):
    value = float(value)
    if not math.isfinite(value):
        raise ConvergenceError(f"the simulation diverged: a summary value is {value}; check "
                               "the parameters, or lower dt")
    return value


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """Every named output of a model against time.

    Attributes
    ----------
    t : numpy.ndarray
        Times [s], uniformly spaced by ``dt``.
    outputs : dict of str -> numpy.ndarray
        The model's outputs (:attr:`VehicleModel.outputs`), as deviations from the
        static equilibrium unless ``absolute``.
    units : dict of str -> str
        Unit of each output.
    static : dict of str -> float
        Each output at the static equilibrium measured from the unloaded state
        (static loads [N], minus the sag [m]): ``absolute = deviation + static``.
    nonlinear : bool
        True for the nonlinear integration (pitch through sin/cos, unilateral tyres).
    lift_off : list of dict
        Intervals with a wheel off the ground (see :func:`lift_off_intervals`); for a
        linear simulation, where the linear tyre would pull (the linear model is then
        invalid there).
    absolute : bool
        Whether ``outputs`` include the static values.
    model, params : str
        Model name and parameter set name.
    road : dict
        The road profile (``Profile.to_dict()``).
    speed : float
        Forward speed V [m/s].
    inputs : dict of str -> numpy.ndarray
        The road inputs [m] (and road velocities ``<road>_vel`` [m/s]) and forces [N].
    states : dict of str -> numpy.ndarray
        Coordinates q and their rates ``<q>_dot``.
    notes : list of str
        What the simulation changed on its own, e.g. a time step refined to resolve the
        road (empty if nothing).
    valid : bool
        False for a linear simulation in which a tyre would pull (total load < 0,
        lift-off): the linear model does not hold past :attr:`first_lift_off_time`;
        simulate nonlinearly there.  Always True for a nonlinear simulation, which
        models lift-off.
    first_lift_off_time : float or None
        Start of the first lift-off interval [s], None without lift-off.
    comfort_point : str
        The model's comfort point (:attr:`motovert.models.VehicleModel.comfort_point`), the
        output :meth:`comfort` judges by default.
    stop_contacts : list of dict
        Intervals with a bump stop or top-out spring in contact (a nonlinear run with
        suspension hardware): ``corner``, ``edge``, ``stop`` (``"bump"`` or ``"top_out"``),
        ``start``, ``end``, ``duration`` [s] (located by the integrator's events),
        ``released`` and ``peak_force`` [N] (on the output grid).
    """

    t: np.ndarray
    outputs: dict
    units: dict
    static: dict
    nonlinear: bool
    lift_off: list
    absolute: bool = False
    model: str = ""
    params: str = ""
    road: dict = field(default_factory=dict)
    speed: float = float("nan")
    inputs: dict = field(default_factory=dict, repr=False)
    states: dict = field(default_factory=dict, repr=False)
    info: dict = field(default_factory=dict, repr=False)
    notes: list = field(default_factory=list)
    comfort_point: str = "acc_s"
    stop_contacts: list = field(default_factory=list)

    @property
    def valid(self):
        """False when a linear simulation's tyre would pull (see the class notes)."""
        return bool(self.nonlinear or not self.lift_off)

    @property
    def first_lift_off_time(self):
        """Start of the first lift-off [s], or None."""
        if not self.lift_off:
            return None
        return float(min(item["start"] for item in self.lift_off))

    def validity_line(self, advice="simulate nonlinearly (nonlinear=True)"):
        """One line saying the linear result is invalid past the first lift-off, or None."""
        if self.valid:
            return None
        return (f"INVALID past t = {self.first_lift_off_time:.4f} s: a tyre would pull "
                f"(total tyre load < 0, lift-off), which the linear model cannot represent; "
                f"{advice}")

    @property
    def dt(self):
        """Time step [s]."""
        return float(self.t[1] - self.t[0]) if self.t.size > 1 else 0.0

    @property
    def t_end(self):
        """Last time [s]."""
        return float(self.t[-1])

    @property
    def output_names(self):
        return list(self.outputs)

    def __getitem__(self, name):
        return self.outputs[name]

    # -- conversions ----------------------------------------------------------------------
    def deviations(self):
        """The outputs as deviations from the static equilibrium (dict of arrays)."""
        if not self.absolute:
            return dict(self.outputs)
        return {k: v - self.static[k] for k, v in self.outputs.items()}

    def absolute_values(self):
        """The outputs including the static values (dict of arrays)."""
        if self.absolute:
            return dict(self.outputs)
        return {k: v + self.static[k] for k, v in self.outputs.items()}

    # -- summaries ------------------------------------------------------------------------
    def _pick(self, name):
        if name is None:
            return self.outputs
        if name not in self.outputs:
            raise KeyError(f"no output {name!r}; outputs: {', '.join(self.outputs)}")
        return {name: self.outputs[name]}

    def max(self, name=None):
        """Largest value of each output (or of ``name``)."""
        out = {k: float(np.max(v)) for k, v in self._pick(name).items()}
        return out[name] if name else out

    def min(self, name=None):
        """Smallest value of each output (or of ``name``)."""
        out = {k: float(np.min(v)) for k, v in self._pick(name).items()}
        return out[name] if name else out

    def peak(self, name=None):
        """Largest absolute value of each output (or of ``name``)."""
        out = {k: float(np.max(np.abs(v))) for k, v in self._pick(name).items()}
        return out[name] if name else out

    def peak_time(self, name):
        """Time [s] of the largest absolute value of output ``name``."""
        y = self._pick(name)[name]
        return float(self.t[int(np.argmax(np.abs(y)))])

    def rms(self, name=None):
        """Root mean square of each output over the whole record (or of ``name``)."""
        out = {k: float(np.sqrt(np.mean(np.square(v)))) for k, v in self._pick(name).items()}
        return out[name] if name else out

    def comfort(self, point=None):
        """ISO 2631-1 evaluation at the comfort point (:func:`motovert.comfort.simulation_comfort`).

        ``point`` defaults to the model's comfort point (the rider on a rider model, else
        ``acc_s``); None is returned for a model without that output.
        """
        from motovert.comfort import simulation_comfort

        return simulation_comfort(self, point)

    def to_dict(self, comfort_output=None):
        """Summary as plain JSON types: ``t_end, dt, max, min, rms, lift_off``, ``valid``,
        ``first_lift_off_time``, ``notes``, ``comfort`` and metadata.

        ``max``, ``min`` and ``rms`` are over every output (deviations from the static
        equilibrium unless the result is ``absolute``), in the units of :attr:`units`.
        ``valid`` is False for a linear result invalid past ``first_lift_off_time`` [s]
        (None without lift-off); ``dt_requested`` is the step asked for when the
        simulation refined it (see ``notes``); ``comfort`` is the ISO 2631-1 evaluation at
        ``comfort_output`` (default the model's comfort point; None without one), see
        :meth:`comfort`.
        """
        comfort = self.comfort(comfort_output)
        return {
            "t_end": self.t_end,
            "dt": self.dt,
            "dt_requested": float(self.info.get("dt_requested", self.dt)),
            "valid": self.valid,
            "first_lift_off_time": self.first_lift_off_time,
            "notes": list(self.notes),
            "max": {k: _finite(v) for k, v in self.max().items()},
            "min": {k: _finite(v) for k, v in self.min().items()},
            "rms": {k: _finite(v) for k, v in self.rms().items()},
            "lift_off": [dict(item) for item in self.lift_off],
            "stop_contacts": [dict(item) for item in self.stop_contacts],
            "model": self.model,
            "params": self.params,
            "nonlinear": self.nonlinear,
            "absolute": self.absolute,
            "speed_m_s": float(self.speed),
            "road": _plain(self.road),
            "units": dict(self.units),
            "comfort": None if comfort is None else comfort.to_dict(),
        }

    def table(self, advice="simulate nonlinearly (nonlinear=True)"):
        """A readable text summary: validity, notes, max, min and RMS of every output,
        and lift-off.  ``advice`` ends the line of an invalid linear result."""
        kind = "nonlinear" if self.nonlinear else "linear"
        values = "absolute values" if self.absolute else "deviations from static equilibrium"
        lines = [f"{kind} simulation of {self.model} ({self.params}), {self.road.get('kind', '')}"
                 f" road at {self.speed:g} m/s, t = 0..{self.t_end:g} s, dt = {self.dt:g} s "
                 f"({values})",
                 f"{'output':<18}{'unit':<9}{'max':>13}{'min':>13}{'rms':>13}"]
        invalid = self.validity_line(advice)
        if invalid:
            lines.insert(0, invalid)
        lines[1:1] = [f"note: {note}" for note in self.notes]
        mx, mn, rms = self.max(), self.min(), self.rms()
        for k in self.outputs:
            lines.append(f"{k:<18}{self.units[k]:<9}{mx[k]:>13.5g}{mn[k]:>13.5g}{rms[k]:>13.5g}")
        if self.lift_off:
            what = "lift-off" if self.nonlinear else "linear tyre would pull (lift-off)"
            for item in self.lift_off:
                tail = "" if item["landed"] else " (still in the air at the end)"
                lines.append(f"{what}: {item['tire']} tyre from {item['start']:.4f} s to "
                             f"{item['end']:.4f} s ({item['duration'] * 1e3:.1f} ms){tail}")
        else:
            lines.append("no lift-off: every tyre stays on the ground")
        for item in self.stop_contacts:
            what = "bump stop" if item["stop"] == "bump" else "top-out spring"
            tail = "" if item["released"] else " (still in contact at the end)"
            lines.append(f"{what} contact: {item['corner']} from {item['start']:.4f} s to "
                         f"{item['end']:.4f} s ({item['duration'] * 1e3:.1f} ms, peak "
                         f"{item['peak_force']:.4g} N){tail}")
        return "\n".join(lines)

    __str__ = table

    def to_csv(self, path):
        """Write ``t`` and every output (one column each, unit in the header) to a CSV file.

        Written as every motovert file is (:func:`motovert._files.write_text_file`):
        through a temporary file beside it, moved into place, so it is never left
        half-written, and never over a folder.  Returns the path.
        """
        from motovert._files import write_text_file

        names = list(self.outputs)
        # csv quotes a cell holding a comma or a quote (a graph file's coordinate "z,u"
        # split its column in two, and every later header was one column off)
        cells = io.StringIO()
        csv.writer(cells, lineterminator="").writerow(
            ["t [s]"] + [f"{k} [{self.units[k]}]" for k in names])
        header = cells.getvalue()
        data = np.column_stack([self.t] + [self.outputs[k] for k in names])
        text = io.StringIO()
        np.savetxt(text, data, delimiter=",", header=header, comments="", fmt="%.10g")
        return write_text_file(path, text.getvalue(), what="simulation CSV")

    def plot(self, fig=None):
        """The paper's figures: suspension forces, pitch [deg], displacements [mm].

        Returns the matplotlib Figure (see :func:`motovert.plotting.simulate.simulation_plot`).
        """
        from motovert.plotting.simulate import simulation_plot

        return simulation_plot(self, fig=fig)


def _plain(value):
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value
