"""What the linear and the nonlinear simulation share: time grid, checks, inputs, statics."""

import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import sympy as sp

from motovert._validate import check_positive
from motovert.errors import InputError
from motovert.graph.elements import Tire
from motovert.simulate.result import SimulationResult
from motovert.simulate.roads import RoadSignals, road_frequency

__all__ = ["time_grid", "check_time_step", "fastest_mode", "road_time_step",
           "simulation_memory", "Setup", "prepare", "MAX_SAMPLES", "MAX_MEMORY",
           "SAMPLES_PER_PERIOD"]

#: Largest number of time samples a simulation accepts.
MAX_SAMPLES = 20_000_000

#: Largest memory estimate of one simulation [bytes] (:func:`simulation_memory`), 2 GiB;
#: the ``max_memory`` keyword of the simulation functions overrides it.
MAX_MEMORY = 2 * 1024**3

#: Required samples per period of the fastest mode, and of the road's fastest content:
#: dt <= 1 / (SAMPLES_PER_PERIOD f).  At 10 samples per period (omega dt = 0.63) a
#: harmonic taken as linear between samples, and a peak read off the samples, are off
#: by at most (omega dt)^2 / 8 = 5 % of its amplitude.
SAMPLES_PER_PERIOD = 10


def time_grid(duration, dt):
    """The output times ``0, dt, 2 dt, ... <= duration`` [s].

    Raises
    ------
    InputError
        If duration or dt is not a finite number > 0, dt > duration, or the grid would
        hold more than :data:`MAX_SAMPLES` samples.
    """
    duration = check_positive(duration, "T", "s", label="simulation duration", error=InputError)
    dt = check_positive(dt, "dt", "s", label="time step", error=InputError)
    if dt > duration:
        raise InputError(f"time step dt = {dt:g} s must not exceed the simulation duration "
                         f"T = {duration:g} s")
    steps = duration / dt
    if steps + 1 > MAX_SAMPLES:
        raise InputError(f"duration T = {duration:g} s at dt = {dt:g} s gives "
                         f"{_count(steps + 1)} samples, more than {MAX_SAMPLES}; "
                         "shorten T or enlarge dt")
    n = round(steps)
    if abs(n - steps) > 1e-9 * max(1.0, steps):
        n = math.floor(steps)
    return np.arange(n + 1) * dt


def _count(samples):
    """A sample count for a message: exact up to 10^9, then in three significant digits."""
    return f"{math.floor(samples)}" if samples < 1e9 else f"{samples:.3g}"


def fastest_mode(model, params=None):
    """The fastest mode of the linear model: ``(name, frequency [Hz])``.

    The frequency is the largest ``|lambda| / 2 pi`` of the damped eigenvalues
    (the natural frequency, or an overdamped mode's fastest real root).
    """
    from motovert.modal import modal_analysis

    best = ("none", 0.0)
    for mode in modal_analysis(model, params).modes:
        f = max(abs(lam) for lam in mode.eigenvalues) / (2 * math.pi)
        f = max(f, mode.undamped_frequency_hz)
        if f > best[1]:
            best = (mode.name, f)
    return best


def check_time_step(model, params, dt):
    """Raise unless ``dt <= 1 / (10 f_max)`` for the model's fastest mode f_max [Hz].

    Returns the largest allowed time step [s].
    """
    name, f = fastest_mode(model, params)
    if f <= 0:
        return math.inf
    limit = 1.0 / (SAMPLES_PER_PERIOD * f)
    if dt > limit * (1 + 1e-12):
        raise InputError(f"time step dt = {dt:g} s is too large for the fastest mode "
                         f"({name}, {f:.4g} Hz): it needs dt <= 1/({SAMPLES_PER_PERIOD} f) "
                         f"= {limit:.4g} s")
    return limit


def road_time_step(profile, speed):
    """The largest time step that resolves a road at the speed V: ``(dt_max [s], f [Hz], what)``.

    ``dt_max = 1 / (SAMPLES_PER_PERIOD f)`` with f the road's highest significant
    temporal frequency (:func:`~motovert.simulate.roads.road_frequency`); inf for a
    road with nothing to resolve (a sharp step, a flat profile) or of unknown content.
    """
    f, what = road_frequency(profile, speed)
    if not f or not math.isfinite(f):
        return math.inf, f, what
    return 1.0 / (SAMPLES_PER_PERIOD * f), f, what


def simulation_memory(model, n_samples):
    """Estimated peak memory of a simulation of ``n_samples`` time samples [bytes].

    The arrays a simulation holds at once, 8 bytes per value and sample: the road
    heights and velocities and the force inputs (with the copies handed to the
    integrator), the states and their rates (twice: the integrator's and the result's),
    the accelerations, the outputs (twice: raw and shifted) and the tyre loads, plus
    the time grids; the fixed size of the model and the road come on top and are small.

    Parameters
    ----------
    model : VehicleModel
    n_samples : int
        Number of time samples.
    """
    n = len(model.coordinates)
    values = (4 * len(model.road_inputs) + 2 * len(model.force_inputs) + 10 * n
              + 3 * len(model.output_names) + 2 * len(model.road_inputs) + 4)
    return 8 * int(n_samples) * values


@lru_cache(maxsize=32)
def tyre_edges(model):
    """The model's :class:`Tire` edges with a label each: ``[(edge, label, road index)]``.

    The label is the road input name without its ``road_`` prefix (``"front"``,
    ``"rear"``), or the edge name where that does not apply.
    """
    eom = model.eom
    road_of_node = {}
    for edge in model.graph.edges:
        if edge.kind == "motion_driver":
            road_of_node[edge.head] = edge.input
    out = []
    for edge in model.graph.edges:
        if not isinstance(edge, Tire):
            continue
        road = road_of_node.get(edge.tail)
        index = model.road_inputs.index(road) if road in model.road_inputs else None
        label = road[5:] if road and road.startswith("road_") else edge.name
        out.append((edge, label, index))
    labels = [lab for _, lab, _ in out]
    if len(set(labels)) != len(labels):
        out = [(e, e.name, i) for e, _, i in out]
    if any(e.name not in {c.name for c in eom.tree.chords} for e, _, _ in out):
        raise InputError("a tyre that is a tree branch cannot be simulated unilaterally")
    return out


@lru_cache(maxsize=32)
def _static_parts(model):
    """Lambdified pieces of the statics: the raw residual at rest and the preload values."""
    raw = model.raw_eom
    s = raw.signals
    rest = dict.fromkeys([*s.q, *s.qd, *s.qdd, *s.inputs], 0)
    residual = raw.residuals.xreplace(rest)
    preload_syms = list(model.preloads)
    others = [p for p in raw.parameters if p not in set(preload_syms)]
    fn = sp.lambdify([preload_syms, others], list(residual), modules="numpy")
    pre_fn = sp.lambdify([model.eom.parameters], [model.preloads[p] for p in preload_syms],
                         modules="numpy")
    return fn, pre_fn, others


def static_offsets(model, values, numeric):
    """Every output at the static equilibrium, measured from the unloaded state.

    The unloaded state has every spring and tyre at its free length and no gravity;
    the static equilibrium sits below it by the sag.  Returns ``{output: value}``:
    the static loads for forces [N], minus the static compression for travels [m],
    minus the sag for displacements [m], 0 for accelerations.
    """
    fn, pre_fn, others = _static_parts(model)
    pvals = [values[p.name] for p in model.eom.parameters]
    preloads = [float(v) for v in pre_fn(pvals)]
    weightless = [0.0 if p.name == "g" else values[p.name] for p in others]
    r0 = np.array([float(v) for v in fn(preloads, weightless)])
    q_unloaded = -np.linalg.solve(numeric.K, r0)
    rows = model.output_maps(numeric)["q"]
    static = -rows @ q_unloaded
    return dict(zip(model.output_names, (float(v) for v in static), strict=True))


def _initial(x0, model):
    """``x0`` as (q, q') arrays, or None for the static equilibrium on the initial road."""
    n = len(model.coordinates)
    if x0 is None:
        return None
    if isinstance(x0, dict):
        names = model.coordinates + [f"{c}_dot" for c in model.coordinates]
        unknown = [k for k in x0 if k not in names]
        if unknown:
            raise InputError(f"unknown initial state name(s) {', '.join(map(repr, unknown))}; "
                             f"valid: {', '.join(names)}")
        vec = np.array([float(x0.get(k, 0.0)) for k in names])
    else:
        try:
            vec = np.asarray(x0, dtype=float).ravel()
        except (TypeError, ValueError):
            raise InputError(f"initial state x0 must be numbers [q, q'], got {x0!r}") from None
        if vec.size != 2 * n:
            raise InputError(f"initial state x0 must hold {2 * n} values [q, q'] "
                             f"({', '.join(model.coordinates)} and their rates), got {vec.size}")
    if not np.all(np.isfinite(vec)):
        raise InputError("initial state x0 must be finite")
    return vec[:n].copy(), vec[n:].copy()


def _forces(forces, model, t):
    """Force inputs: dict name -> callable(t) [N]; returns (callables, samples (nf, N))."""
    names = model.force_inputs
    if forces is not None and not isinstance(forces, Mapping):
        raise InputError(f"forces must map force inputs ({', '.join(names) or 'none'}) to "
                         f"callables f(t) [N], got {type(forces).__name__} {forces!r:.60}")
    forces = {} if forces is None else dict(forces)
    unknown = [k for k in forces if k not in names]
    if unknown:
        raise InputError(f"unknown force input(s) {', '.join(map(repr, unknown))}; "
                         f"valid: {', '.join(names) or 'none'}")
    samples = np.zeros((len(names), t.size))
    funcs = []
    for i, name in enumerate(names):
        f = forces.get(name)
        if f is None:
            funcs.append(None)
            continue
        if not callable(f):
            raise InputError(f"force input {name!r} must be a function of time t [s] -> [N]")
        values = np.broadcast_to(np.asarray([f(tk) for tk in t], dtype=float), t.shape)
        if not np.all(np.isfinite(values)):
            raise InputError(f"force input {name!r} must be finite [N]")
        samples[i] = values
        funcs.append(f)
    return funcs, samples


@dataclass
class Setup:
    """The checked inputs of one simulation."""

    model: object
    pset: object
    values: dict
    numeric: object
    t: np.ndarray
    dt: float
    road: RoadSignals
    r: np.ndarray
    rd: np.ndarray
    force_funcs: list
    u: np.ndarray
    x0: tuple
    dt_limit: float
    notes: list
    dt_requested: float
    max_step: float


def prepare(model, params, road, speed, duration, dt, x0, forces, check_dt=True, *,
            refine=True, max_memory=None, max_step=None):
    """Check every input of a simulation and sample the road on the time grid.

    The time step must resolve the road (:func:`road_time_step`): a coarser ``dt`` is
    refined to ``dt / m`` (the smallest whole m that does; stated in ``Setup.notes``)
    with ``refine=True``, and refused with the step it needs otherwise.  The same holds
    for the nonlinear integrator's ``max_step``.  Then the memory estimate
    (:func:`simulation_memory`) must stay within ``max_memory`` [bytes] (default
    :data:`MAX_MEMORY`).
    """
    from motovert.models import as_model

    model = as_model(model)
    pset = model.params(params)
    time_grid(duration, dt)                       # checks duration and dt, caps samples
    dt = float(dt)
    if not model.road_inputs:
        raise InputError(f"model {model.name!r} has no road input to ride over a profile")
    wheelbase = model.wheelbase_value(pset) if len(model.road_inputs) == 2 else None
    signals = RoadSignals(road, speed, model.road_inputs, wheelbase)
    limit = check_time_step(model, pset, dt) if check_dt else math.inf
    road_dt, f_road, what = road_time_step(road, signals.speed)
    notes = []
    need = (f"{what} at V = {signals.speed:g} m/s has content up to {f_road:.4g} Hz, which "
            f"needs a step <= 1/({SAMPLES_PER_PERIOD} f) = {road_dt:.4g} s")
    dt_used = dt
    if dt > road_dt * (1 + 1e-9):
        if not refine:
            raise InputError(f"time step dt = {dt:g} s would alias the road: {need}; "
                             f"use dt <= {road_dt:.4g} s (or refine=True)")
        m = math.ceil(dt / road_dt * (1 - 1e-12))
        dt_used = dt / m
        notes.append(f"time step refined from dt = {dt:g} s to {dt_used:.4g} s (dt/{m}): "
                     f"{need}")
    if max_step is not None and max_step > road_dt * (1 + 1e-9):
        if not refine:
            raise InputError(f"largest integration step max_step = {max_step:g} s would step "
                             f"over the road: {need}; use max_step <= {road_dt:.4g} s "
                             "(or refine=True)")
        notes.append(f"largest integration step lowered from max_step = {max_step:g} s to "
                     f"{road_dt:.4g} s: {need}")
        max_step = road_dt
    try:
        t = time_grid(duration, dt_used)
    except InputError as exc:
        raise InputError(f"{exc} (the road needs dt <= {road_dt:.4g} s: {need})") from None
    cap = MAX_MEMORY if max_memory is None else check_positive(
        max_memory, "max_memory", "bytes", label="memory cap", error=InputError)
    need_bytes = simulation_memory(model, t.size)
    if need_bytes > cap:
        raise InputError(f"the simulation would need about {need_bytes / 2**20:.0f} MiB "
                         f"({t.size} samples of T = {duration:g} s at dt = {dt_used:g} s), more "
                         f"than the cap max_memory = {cap / 2**20:.0f} MiB; shorten T, enlarge "
                         "dt or raise max_memory")
    r, rd = signals.sample(t)
    funcs, u = _forces(forces, model, t)
    values = model.values(pset)
    numeric = model.numeric(pset)
    return Setup(model, pset, values, numeric, t, dt_used, signals, r, rd, funcs, u,
                 _initial(x0, model), limit, notes, dt, max_step)


def road_summary(profile):
    """``profile.to_dict()``, with a sampled profile's points replaced by their count."""
    spec = profile.to_dict()
    if "x" in spec and "h" in spec:
        return {"kind": spec["kind"], "points": len(spec["x"]), "x_start": spec["x"][0],
                "x_end": spec["x"][-1]}
    return spec


def build_result(s, outputs, static, lift, q, qd, *, nonlinear, absolute, info,
                 stop_contacts=()):
    """The :class:`SimulationResult` of a linear or nonlinear run set up as ``s``."""
    model = s.model
    inputs = {name: s.r[i] for i, name in enumerate(model.road_inputs)}
    inputs.update({f"{name}_vel": s.rd[i] for i, name in enumerate(model.road_inputs)})
    inputs.update({name: s.u[i] for i, name in enumerate(model.force_inputs)})
    states = {c: q[i] for i, c in enumerate(model.coordinates)}
    states.update({f"{c}_dot": qd[i] for i, c in enumerate(model.coordinates)})
    return SimulationResult(
        t=s.t, outputs=outputs, units={k: o.unit for k, o in model.outputs.items()},
        static=static, nonlinear=nonlinear, lift_off=lift, absolute=absolute,
        model=model.name, params=s.pset.name, road=road_summary(s.road.profile),
        speed=s.road.speed, inputs=inputs, states=states, notes=list(s.notes),
        comfort_point=model.comfort_point,
        info={**info, "dt_requested": s.dt_requested,
              "tires": [label for _, label, _ in tyre_edges(model)]},
        stop_contacts=list(stop_contacts))
