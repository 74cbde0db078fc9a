"""Passive against active on the same work: poles, transmissibility, ISO ride, bump.

:func:`compare` closes the loop of a controller (built in by name, or any
python-control system) around the plant and analyses the passive and the active
vehicle identically:

* closed-loop poles and modes (natural frequency, damping ratio, dominant coordinate);
* transmissibilities from the single road at the speed (exact wheelbase delay,
  :func:`motovert.frequency.transmissibility`);
* ride RMS on an ISO 8608 road (:func:`motovert.ride.ride_response`): body
  acceleration plain and Wk-weighted, pitch acceleration, travel, tyre load, and the
  actuator forces' RMS;
* the response to a cosine bump (:func:`control.forced_response`, or
  :func:`control.input_output_response` for a nonlinear controller; a nonlinear
  controller on a parameter set with suspension hardware runs the nonlinear simulation
  with the curves and stops themselves, :mod:`motovert.active._hardware`), with the peak
  actuator forces.

An unstable closed loop is never analysed: :func:`compare` raises
:class:`~motovert.errors.UnstableSystemError` with ``on_unstable="raise"``, or
returns a result with ``stable=False``, its poles, and no analyses.
"""

from dataclasses import dataclass, field

import control
import numpy as np

from motovert._defaults import DEFAULT_BUMP as _DEFAULT_BUMP
from motovert._validate import check_options, check_positive, check_real, check_speed
from motovert.active.hinf import hinf_design
from motovert.active.hook import (
    as_controller,
    check_stable,
    close_loop,
    closed_loop_poles,
    is_stable,
)
from motovert.active.lqr import lqg_design, lqr_design
from motovert.active.plant import active_plant, corners
from motovert.active.skyhook import (
    groundhook,
    semi_active_groundhook,
    semi_active_skyhook,
    skyhook,
)
from motovert.errors import InputError
from motovert.lti import state_space
from motovert.modal import MODE_NAMES
from motovert.models import as_model

__all__ = ["CONTROLLERS", "ComparisonResult", "compare", "make_controller", "DEFAULT_BUMP"]

#: Built-in controllers by name.
CONTROLLERS = ("skyhook", "groundhook", "lqr", "lqg", "hinf", "semi_active_skyhook",
               "semi_active_groundhook")

_HOOKS = {"skyhook": skyhook, "groundhook": groundhook, "semi_active_skyhook": semi_active_skyhook,
          "semi_active_groundhook": semi_active_groundhook}

#: Default bump: (height [m], length [m], start [m]) of a (1 - cos) bump, the one
#: shared with ``simulate`` and the report (``motovert._defaults.DEFAULT_BUMP``).
DEFAULT_BUMP = _DEFAULT_BUMP

#: Settling time [s] simulated after the rear wheel leaves the bump.
BUMP_SETTLE_S = 1.5

_SUMMARY = ("acc_s", "acc_theta", "travel", "travel_front", "travel_rear", "tire_force",
            "tire_force_front", "tire_force_rear")


def _conventional_roads(system):
    """``system`` with its road inputs named ``road`` or ``road_front``, ``road_rear``.

    The road analyses of a state space (ride, transmissibility) find its road inputs by
    these names; a user's model may call them anything (its first is the leading wheel).
    """
    names = list(system.input_labels)
    conventional = {1: ["road"], 2: ["road_front", "road_rear"]}.get(len(names))
    if conventional is None or names == conventional:
        return system
    renamed = system.copy(name=system.name)
    renamed.set_inputs(conventional)
    return renamed


def make_controller(name, model="motorcycle", params=None, *, road_class="C", speed=20.0,
                    gd_n0=None, **options):
    """A built-in controller by name: ``(system, design info dict)``.

    ``options`` go to the designer: ``gain`` (skyhook, groundhook and their
    semi-active forms, also ``c_min``, ``c_max``), ``weights`` (lqr, lqg, hinf),
    ``measurements``, ``sensor_noise`` (lqg, hinf).
    """
    model = as_model(model)
    if name not in CONTROLLERS:
        raise InputError(f"unknown controller {name!r}; valid: {', '.join(CONTROLLERS)}")
    designer = _HOOKS.get(name) or {"lqr": lqr_design, "lqg": lqg_design,
                                    "hinf": hinf_design}[name]
    # a misspelt option was "TypeError: lqr_design() got an unexpected keyword argument"
    check_options(options, designer, ("model", "params", "road_class", "speed", "gd_n0"),
                  ("option(s)", f"of controller {name!r}"))
    if name in _HOOKS:
        system = designer(model, params, **options)
        gains = (np.abs(np.diag(system.D)).tolist() if isinstance(system, control.StateSpace)
                 else None)
        return system, {"kind": name, "gain": options.get("gain"),
                        "gains_n_s_m": gains if gains is None else
                        dict(zip(system.output_labels, gains, strict=True))}
    # lqr weighs the states; lqg and hinf shape their noise by the road
    road = {} if name == "lqr" else {"road_class": road_class, "speed": speed, "gd_n0": gd_n0}
    design = designer(model, params, **road, **options)
    return design.controller, design.to_dict()


@dataclass(frozen=True, eq=False)
class ComparisonResult:
    """Passive and active analyses of one vehicle, road and controller.

    Attributes
    ----------
    stable : bool or None
        Closed-loop stability (None for a nonlinear controller: not decided by poles).
    closed_loop_poles : ndarray of complex
        [rad/s] (empty for a nonlinear controller).
    passive_ride, active_ride : ride result or None
        :func:`motovert.ride.ride_response` of each (None if unstable or nonlinear).
    passive_tr, active_tr : FrequencyResponse or None
        Road transmissibilities.
    bump : dict or None
        ``t`` [s], ``passive`` and ``active`` {output: array}.
    """

    model: str
    params: str
    controller: str
    linear: bool
    stable: bool | None
    closed_loop_poles: np.ndarray
    closed_loop_modes: list
    passive_modes: list
    design: dict
    road: dict
    outputs: list
    forces: list
    passive_ride: object = None
    active_ride: object = None
    passive_tr: object = None
    active_tr: object = None
    bump: dict | None = None
    bump_spec: dict = field(default_factory=dict)

    # -- derived numbers -------------------------------------------------------------------
    def rms(self, which):
        """``{output: RMS}`` of ``"passive"`` or ``"active"`` (None if not analysed)."""
        ride = self.passive_ride if which == "passive" else self.active_ride
        return None if ride is None else {k: float(v) for k, v in ride.rms.items()
                                          if k not in self.forces}

    @property
    def force_rms(self):
        """``{force: RMS [N]}`` on the ISO road."""
        if self.active_ride is None:
            return None
        return {f: float(self.active_ride.rms[f]) for f in self.forces}

    @property
    def force_peak(self):
        """``{force: max |F| [N]}`` over the bump response."""
        if self.bump is None:
            return None
        return {f: float(np.max(np.abs(self.bump["active"][f]))) for f in self.forces}

    def bump_peaks(self, which):
        """``{output: max |y|}`` over the bump response of ``"passive"`` or ``"active"``."""
        if self.bump is None:
            return None
        return {k: float(np.max(np.abs(v))) for k, v in self.bump[which].items()}

    def ride_outputs(self):
        """Outputs with a finite ride RMS in both (the band-limited displacements left out)."""
        p, a = self.rms("passive"), self.rms("active")
        if p is None or a is None:
            return []
        limited = set(self.passive_ride.band_limited) | set(self.active_ride.band_limited)
        return [k for k in p if k in a and k not in limited]

    def change_percent(self):
        """Relative change of each ride RMS, active against passive [%]."""
        p, a = self.rms("passive"), self.rms("active")
        if p is None or a is None:
            return None
        out = {k: (100.0 * (a[k] - p[k]) / p[k] if p[k] > 0 else None) for k in p if k in a}
        wp, wa = (self._ride_extra(r, "weighted_acc_wk") for r in (self.passive_ride,
                                                                     self.active_ride))
        if wp and wa:
            out["weighted_acc_wk"] = 100.0 * (wa - wp) / wp
        return out

    @staticmethod
    def _ride_extra(ride, key):
        if ride is None:
            return None
        value = ride.to_dict().get(key)
        return None if value is None else float(value)

    # -- output ------------------------------------------------------------------------------
    def _side(self, which):
        ride = self.passive_ride if which == "passive" else self.active_ride
        out = {"rms": self.rms(which)}
        if ride is not None:
            d = ride.to_dict()
            for key in ("comfort_point", "weighted_acc_wk", "comfort", "tire_load_ratio",
                        "lift_off_probability", "band_limited"):
                if key in d:
                    out[key] = d[key]
        out["bump_peak"] = self.bump_peaks(which)
        if which == "active":
            out["force_rms"] = self.force_rms
            out["force_peak"] = self.force_peak
            out["modes"] = self.closed_loop_modes
        else:
            out["modes"] = self.passive_modes
        return out

    def to_dict(self):
        """JSON-ready dict (see the ``motovert active --json`` schema)."""
        d = {"model": self.model, "params": self.params, "controller": self.controller,
             "linear": self.linear, "stable": self.stable,
             "closed_loop_poles": [[float(p.real), float(p.imag)] for p in
                                   self.closed_loop_poles],
             "road": dict(self.road), "design": _jsonable(self.design),
             "passive": self._side("passive"), "active": self._side("active"),
             "change_percent": self.change_percent(), "bump": dict(self.bump_spec)}
        if self.passive_tr is not None and self.active_tr is not None:
            d["transmissibility"] = {
                "freq_hz": self.passive_tr.freq_hz.tolist(),
                "input": self.passive_tr.input_labels[0],
                "passive": {o: np.abs(self.passive_tr.complex[i, 0]).tolist()
                            for i, o in enumerate(self.passive_tr.output_labels)},
                "active": {o: np.abs(self.active_tr.complex[i, 0]).tolist()
                           for i, o in enumerate(self.active_tr.output_labels)}}
        return d

    def table(self):
        """A readable text table: passive, active and change per ride RMS."""
        road = self.road
        lines = [f"active suspension: {self.controller} on {self.model} ({self.params}), ISO "
                 f"class {road.get('road_class')} at {road.get('speed_m_s'):g} m/s"]
        if self.stable is False:
            worst = max(self.closed_loop_poles, key=lambda p: p.real)
            lines.append(f"UNSTABLE closed loop: pole {worst.real:.4g}{worst.imag:+.4g}j rad/s; "
                         "not analysed")
            return "\n".join(lines)
        p, a, ch = self.rms("passive"), self.rms("active"), self.change_percent()
        if p is not None:
            units = getattr(self.passive_ride, "units", None) or {}
            lines.append(f"{'ride RMS':<22}{'passive':>12}{'active':>12}{'change':>10}  unit")
            for k in self.ride_outputs():
                c = ch.get(k)
                lines.append(f"{k:<22}{p[k]:>12.4g}{a[k]:>12.4g}"
                             + (f"{c:>9.1f}%" if c is not None else f"{'-':>10}")
                             + f"  {units.get(k, '')}")
            if "weighted_acc_wk" in ch:
                wp = self._ride_extra(self.passive_ride, "weighted_acc_wk")
                wa = self._ride_extra(self.active_ride, "weighted_acc_wk")
                label = f"{self.passive_ride.comfort_point or 'acc_s'} Wk-weighted"
                lines.append(f"{label:<22}{wp:>12.4g}{wa:>12.4g}"
                             f"{ch['weighted_acc_wk']:>9.1f}%  m/s^2")
        if self.force_rms is not None or self.force_peak is not None:
            lines.append(f"{'actuator force [N]':<22}{'RMS':>12}{'bump peak':>12}")
            for f in self.forces:
                r = (self.force_rms or {}).get(f)
                pk = (self.force_peak or {}).get(f)
                lines.append(f"{f:<22}{_fmt(r):>12}{_fmt(pk):>12}")
        if len(self.closed_loop_poles):
            lines.append("closed-loop modes: " + ", ".join(
                f"{m['name']} {m['natural_frequency_hz']:.2f} Hz zeta {m['damping_ratio']:.2f}"
                for m in self.closed_loop_modes))
        return "\n".join(lines)

    __str__ = table

    def plot(self, **kwargs):
        """Transmissibility, RMS, bump and pole figure (see
        :func:`motovert.plotting.active.comparison_plot`); returns the Figure."""
        from motovert.plotting.active import comparison_plot

        return comparison_plot(self, **kwargs)


def _fmt(x):
    return "-" if x is None else f"{x:.4g}"


def _jsonable(obj):
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    if hasattr(obj, "to_dict"):
        return _jsonable(obj.to_dict())
    if isinstance(obj, float) and not np.isfinite(obj):
        return None
    return obj


def _modes(system, n_plant, coordinates):
    """Closed-loop modes, one per complex pair or real pole, named by dominant coordinate.

    Named by participation factors ``|v_k w_k|`` (right and left eigenvectors; they do
    not depend on how the controller's states are scaled): the plant coordinate whose
    position and velocity states participate most, or ``"controller"`` when the
    controller's states dominate, state for state: when the mean participation of a
    controller state exceeds that of a plant state.  (A plain majority would let a large
    controller, e.g. an H-infinity one with twice the plant's states, claim the body
    modes: bounce at 49 % plant participation would be called "controller".)
    """
    lam, V = np.linalg.eig(system.A)
    part = np.abs(V * np.linalg.inv(V).T)  # participation of state k in mode i: [k, i]
    part = part / part.sum(axis=0, keepdims=True)
    n = len(coordinates)
    modes = []
    for i in np.argsort(np.abs(lam)):
        p = lam[i]
        if p.imag < 0:
            continue
        share = float(part[:n_plant, i].sum())
        per_coordinate = part[:n, i] + part[n:2 * n, i]
        dominant = coordinates[int(np.argmax(per_coordinate))]
        n_ctrl = system.A.shape[0] - n_plant
        plant_dominates = n_ctrl == 0 or share / n_plant >= (1.0 - share) / n_ctrl
        name = MODE_NAMES.get(dominant, dominant) if plant_dominates else "controller"
        wn = float(np.abs(p))
        modes.append({"name": name, "natural_frequency_hz": wn / (2 * np.pi),
                      "damping_ratio": float(-p.real / wn) if wn > 0 else 1.0,
                      "pole": [float(p.real), float(p.imag)], "plant_participation": share})
    return modes


#: Longest bump response simulated [samples at 1 ms]: 1e6 samples, i.e. 1000 s of travel.
MAX_BUMP_SAMPLES = 10**6


def _check_bump(bump):
    """``None`` or ``(height [m], length [m], start [m])`` as floats, else an InputError."""
    if bump is None:
        return None
    if isinstance(bump, (str, bytes, dict)) or not hasattr(bump, "__len__") or len(bump) != 3:
        raise InputError(f"bump must be None or (height [m], length [m], start [m]), got "
                         f"{bump!r:.60}")
    height, length, x0 = bump
    return (check_real(height, "height", "m", label="bump", error=InputError),
            check_positive(length, "length", "m", label="bump", error=InputError),
            check_real(x0, "start", "m", label="bump", error=InputError))


def _bump_duration(bump, wheelbase, speed):
    """Simulated time [s] of the bump comparison, or an InputError if it is too long."""
    height, length, x0 = bump
    t_end = (abs(x0) + length + wheelbase) / speed + BUMP_SETTLE_S
    if not t_end * 1e3 <= MAX_BUMP_SAMPLES:
        raise InputError(f"forward speed V = {speed:g} m/s is too slow for the bump comparison: "
                         f"crossing the bump takes {t_end:.3g} s, more than the "
                         f"{MAX_BUMP_SAMPLES / 1e3:g} s (1 ms steps) it simulates; give a "
                         "higher speed or bump=None")
    return (x0 + length + wheelbase) / speed + BUMP_SETTLE_S


def _bump_response(passive, active, model, params, speed, bump, linear,
                   active_controller=None):
    """The bump responses; a nonlinear controller on a set with suspension hardware is
    simulated with the hardware itself (:mod:`motovert.active._hardware`)."""
    from motovert.profiles import CosineBump, wheel_inputs

    height, length, x0 = bump
    profile = CosineBump(height, length, x0=x0)
    wb = model.wheelbase_value(params) or 0.0
    t_end = _bump_duration(bump, wb, speed)
    t = np.linspace(0.0, t_end, int(round(t_end / 1e-3)) + 1)
    roads = model.road_inputs
    if len(roads) == 2:
        wi = wheel_inputs(profile, t, speed, wb)
        U = np.vstack([wi.road_front, wi.road_rear])
    else:
        wi = wheel_inputs(profile, t, speed, 1.0)
        U = wi.road_front[None, :]
    if not linear and getattr(params, "hardware", None) is not None:
        from motovert.active._hardware import hardware_bump

        out = hardware_bump(model, params, active_controller, profile, speed, t)
        return {"t": t, **out}, {"height_m": height, "length_m": length, "x0_m": x0,
                                 "duration_s": float(t_end), "hardware": True}
    out = {}
    for key, sys in (("passive", passive), ("active", active)):
        if key == "active" and not linear:
            res = control.input_output_response(sys, t, U, solve_ivp_method="RK45",
                                                solve_ivp_kwargs={"max_step": 1e-3})
        else:
            res = control.forced_response(sys, t, U)
        y = np.atleast_2d(res.outputs)
        out[key] = {name: y[j] for j, name in enumerate(sys.output_labels)}
    return {"t": t, **out}, {"height_m": height, "length_m": length, "x0_m": x0,
                             "duration_s": float(t_end)}


def compare(model="motorcycle", params=None, controller="lqr", *, road_class="C", speed=20.0,
            gd_n0=None, bump=DEFAULT_BUMP, freq_hz=None, on_unstable="flag",
            **controller_options):
    """Compare the passive vehicle with an actively controlled one on the same work.

    Parameters
    ----------
    model : VehicleModel or str
    params : optional
        Parameter set.
    controller : str, python-control system or design result
        A name of :data:`CONTROLLERS` (designed for this model, params and road), or
        any controller whose signals are named after the plant's
        (:func:`~motovert.active.close_loop`).
    road_class : str
        ISO 8608 class (its geometric mean Gd(n0)), unless ``gd_n0`` [m^3] is given.
    speed : float
        Forward speed V [m/s].
    bump : tuple or None
        ``(height [m], length [m], start [m])`` of the cosine bump (None: no bump).
    freq_hz : array_like, optional
        Grid of the transmissibilities [Hz] (default 200 points, 0.1-50 Hz).
    on_unstable : {"flag", "raise"}
        An unstable closed loop gives a result with ``stable=False`` and no analyses,
        or raises :class:`~motovert.errors.UnstableSystemError`.
    **controller_options
        Passed to the designer of a named controller (see :func:`make_controller`).

    Returns
    -------
    ComparisonResult
    """
    from motovert.frequency import transmissibility
    from motovert.modal import modal_analysis
    from motovert.ride import ride_response

    if on_unstable not in ("flag", "raise"):
        raise InputError(f"on_unstable must be 'flag' or 'raise', got {on_unstable!r}")
    speed = check_speed(speed)
    bump = _check_bump(bump)
    model = as_model(model)
    pset = model.params(params)
    if bump is not None:
        _bump_duration(bump, model.wheelbase_value(pset) or 0.0, speed)
    cs = corners(model)
    if isinstance(controller, str):
        system, design = make_controller(controller, model, pset, road_class=road_class,
                                         speed=speed, gd_n0=gd_n0, **controller_options)
        label = controller
    else:
        if controller_options:
            raise InputError("controller options apply to a named controller only, got "
                             f"{', '.join(controller_options)}")
        system = as_controller(controller)
        design = controller.to_dict() if hasattr(controller, "to_dict") else {"kind": "user"}
        label = system.name
    plant = active_plant(model, pset)
    passive = _conventional_roads(state_space(model, pset, inputs=model.road_inputs))
    outputs = list(passive.output_labels)
    forces = [c.force for c in cs if c.force in system.output_labels]
    active = _conventional_roads(close_loop(plant, system, inputs=model.road_inputs,
                                            outputs=outputs + forces))
    linear = isinstance(active, control.StateSpace)
    wb = model.wheelbase_value(pset)
    road = {"road_class": road_class if gd_n0 is None else None, "speed_m_s": float(speed),
            "gd_n0": None if gd_n0 is None else float(gd_n0)}
    common = dict(model=model.name, params=pset.name, controller=label, linear=linear,
                  design=design, road=road, outputs=outputs, forces=forces,
                  passive_modes=[m.to_dict() for m in modal_analysis(model, pset).modes])
    if linear:
        poles = closed_loop_poles(active)
        stable = is_stable(active)
        if not stable:
            if on_unstable == "raise":
                check_stable(active)
            return ComparisonResult(stable=False, closed_loop_poles=poles, closed_loop_modes=[],
                                    **common)
        modes = _modes(active, plant.nstates, model.coordinates)
    else:
        poles, stable, modes = np.zeros(0, dtype=complex), None, []
    result = dict(stable=stable, closed_loop_poles=poles, closed_loop_modes=modes, **common)
    if linear:
        grid = np.geomspace(0.1, 50.0, 200) if freq_hz is None else freq_hz
        ride_kw = dict(road_class=road_class, speed=speed, gd_n0=gd_n0)
        passive_ride = ride_response(model, pset, **ride_kw, outputs=outputs)
        result["passive_ride"] = passive_ride
        result["active_ride"] = ride_response(active, **ride_kw, outputs=outputs + forces,
                                              wheelbase=wb,
                                              static_loads=passive_ride.static_tire_load,
                                              comfort_output=passive_ride.comfort_point)
        road.update({k: v for k, v in passive_ride.to_dict().items()
                     if k in ("road_class", "gd_n0", "speed_m_s", "band_hz",
                              "wheelbase_delay_s")})
        # the conventional summary signals, and every corner's travel (a user's model)
        tr_out = list(dict.fromkeys(o for o in (*_SUMMARY, *(c.travel for c in cs))
                                    if o in outputs))
        result["passive_tr"] = transmissibility(passive, freq_hz=grid, speed=speed,
                                                wheelbase=wb, outputs=tr_out)
        result["active_tr"] = transmissibility(active, freq_hz=grid, speed=speed, wheelbase=wb,
                                               outputs=tr_out + forces)
    if bump is not None:
        result["bump"], result["bump_spec"] = _bump_response(passive, active, model, pset,
                                                             speed, bump, linear, system)
    return ComparisonResult(**result)
