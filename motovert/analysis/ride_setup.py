"""What a random-road ride computation needs before any spectrum: the checked inputs.

The plant and its outputs, the tyre-force outputs and their static loads, the comfort
point (and the frame's pitch acceleration for the vector sum), the speeds and the road
roughness values; and the metrics both methods derive alike from the RMS values: the
dynamic tyre-load ratios, lift-off probabilities and the ISO 2631-1 verdict.
"""

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import sympy as sp
from scipy import special

from motovert._iso2631_verdicts import spectral_comfort
from motovert._validate import check_positive, check_speed
from motovert.analysis.comfort import comfort_point_of
from motovert.analysis.plant import Plant
from motovert.errors import InputError, UnstableSystemError
from motovert.excitation import iso8608


def check_poles(plant, poles):
    """Raise :class:`UnstableSystemError` for an unstable or undamped mode among
    ``poles`` [rad/s] (road-height integrators aside).
    """
    if poles.size == 0:
        return
    scale = np.abs(poles).max()
    moving = np.abs(poles) > 1e-9 * scale  # integrators (road heights) are not modes
    bad = moving & (poles.real >= -1e-9 * np.abs(poles))
    if np.any(bad):
        lam = poles[bad][0]
        what = "unstable" if lam.real > 1e-9 * abs(lam) else "undamped"
        raise UnstableSystemError(
            f"{plant.name} has an {what} mode at {abs(lam.imag) / (2 * np.pi):.4g} Hz "
            f"(pole {lam:.4g} rad/s): its random-road response has no finite RMS")

# --------------------------------------------------------------------------- setup


def check_speeds(speeds):
    """Forward speeds V [m/s] as a non-empty 1-D float array, each > 0, or InputError."""
    arr = _float_array(speeds, "forward speeds V", "m/s")
    if arr.ndim != 1 or arr.size == 0:
        raise InputError("forward speeds V must be a non-empty 1-D array [m/s]")
    for v in arr:
        check_speed(v)
    return arr


def _float_array(values, what, unit):
    """``values`` as an at-least-1-D float array, or an InputError naming them."""
    if values is None:
        raise InputError(f"{what} must be numbers [{unit}], got None")
    try:
        return np.atleast_1d(np.asarray(values, dtype=float))
    except (TypeError, ValueError):
        raise InputError(f"{what} must be numbers [{unit}], got {values!r}") from None


def road_values(road_classes, gd_n0, bound):
    """(class labels or None, Gd(n0) values [m^3])."""
    if gd_n0 is not None:
        values = _float_array(gd_n0, "road roughness Gd(n0)", "m^3")
        if values.ndim != 1:
            raise InputError(f"road roughness Gd(n0) must be a number or a 1-D array [m^3], "
                             f"got shape {values.shape}")
        return [None] * values.size, np.array([iso8608.gd_n0(float(v)) for v in values])
    if isinstance(road_classes, str) and len(road_classes.strip()) == 1:
        classes = [road_classes]
    elif isinstance(road_classes, (str, list, tuple)):
        classes = list(road_classes)
    else:
        classes = [road_classes]  # one class object, or a bad value named by road_class()
    labels = [iso8608.road_class(c).name for c in classes]
    if not labels:
        raise InputError("no road classes given; valid: " + ", ".join(iso8608.ISO8608_CLASSES))
    return labels, np.array([iso8608.gd_n0(c, bound) for c in labels])


def wheel_key(name):
    """Wheel key of a tyre-force output: ``tire_force_front`` -> ``front``, else ``wheel``."""
    suffix = name[len("tire_force"):].lstrip("_")
    return suffix or "wheel"


def _static_tire_loads(plant, tyres, static_loads):
    """Static tyre load [N] per tyre-force output (model: from its static equilibrium)."""
    if static_loads is not None:
        if not isinstance(static_loads, Mapping):
            raise InputError(f"static_loads must map tyre-force outputs ({', '.join(tyres)}) "
                             f"or wheels to loads [N], got {type(static_loads).__name__} "
                             f"{static_loads!r:.60}")
        known = set(tyres) | {wheel_key(o) for o in tyres}
        unknown = sorted(str(k) for k in static_loads if k not in known)
        if unknown:  # a misspelt key was ignored: the load came from the equilibrium
            raise InputError(f"unknown static_loads key(s) {', '.join(unknown)}; valid: "
                             f"{', '.join(sorted(known))}")
        loads = {}
        for o in tyres:
            value = static_loads.get(o, static_loads.get(wheel_key(o)))
            if value is not None:
                loads[o] = check_positive(value, f"static load of {o}", "N", error=InputError)
        return loads
    if plant.model is None:
        return {}
    model, loads = plant.model, {}
    for o in tyres:
        expr = model.outputs[o].expr
        edge = next((e for e, th in model.eom.through.items() if sp.sympify(th) == expr), None)
        if edge is not None:
            loads[o] = abs(float(plant.numeric.static_forces[edge]))
    return loads


@dataclass
class RideSetup:
    """The checked inputs of one ride computation (see :func:`setup_ride`)."""

    plant: Plant
    outputs: list
    tyres: list
    loads: dict
    comfort_output: str | None
    waviness: float
    pitch_output: str | None = None
    n0: float = iso8608.N0


def setup_ride(system_or_model, params, outputs, wheelbase, static_loads, waviness, comfort_output):
    """Check the system, outputs, waviness and comfort point of a ride computation: a
    :class:`RideSetup`.
    """
    plant = Plant(system_or_model, params, wheelbase=wheelbase)
    plant.require_roads()
    outputs = plant.check_names(outputs, plant.outputs, "output")
    w = check_positive(waviness, "w", "-", label="road waviness", error=InputError)
    tyres = [o for o in outputs if o.startswith("tire_force")]
    if comfort_output is None:  # the model's comfort point: the rider, else the CG
        comfort_output = "acc_s" if plant.model is None else comfort_point_of(plant.model)
    elif comfort_output != "acc_s" and comfort_output not in plant.outputs:
        raise InputError(f"unknown comfort_output {comfort_output!r} (the body acceleration "
                         f"to weight with Wk [m/s^2]); outputs: {', '.join(plant.outputs)}")
    if comfort_output in plant.outputs and plant.units.get(comfort_output) not in (None, "",
                                                                                   "m/s^2"):
        raise InputError(f"comfort_output {comfort_output!r} must be a vertical acceleration "
                         f"[m/s^2], it is in [{plant.units[comfort_output]}]")
    comfort = comfort_output if comfort_output in outputs else None
    # the frame's pitch acceleration joins the vector sum (We, k = 0.4 m/rad)
    pitch = "acc_theta" if comfort is not None and "acc_theta" in outputs else None
    return RideSetup(plant, outputs, tyres, _static_tire_loads(plant, tyres, static_loads),
                  comfort, w, pitch)

def delays(plant, speeds):
    """Wheelbase delays tau = p / V [s] per speed (zeros for one road input)."""
    if plant.roads[1] is None:
        return np.zeros_like(speeds)
    return plant.delay(speeds)


def tyre_metrics(setup, rms):
    """Static loads, ratios and lift-off probabilities per wheel (arrays like rms values)."""
    loads, ratio, lift = {}, {}, {}
    for o in setup.tyres:
        if o not in setup.loads:
            continue
        key, load = wheel_key(o), setup.loads[o]
        loads[key] = load
        ratio[key] = rms[o] / load
        lift[key] = 0.5 * special.erfc(load / (math.sqrt(2.0) * np.maximum(rms[o], 1e-300)))
    return loads, ratio, lift


#: A linear ride result is marked ``lift_off_likely`` for a wheel whose dynamic tyre-load
#: ratio sigma_F / F_static reaches 1/3: the static load is then within three standard
#: deviations of the (Gaussian) dynamic load, the tyre would pull more than 0.13 % of the
#: time, and the linear (bilateral) tyre misstates the response; use the nonlinear
#: simulation with unilateral contact.
LIFT_OFF_LOAD_RATIO = 1.0 / 3.0


def lift_off_verdicts(ratio, lift):
    """Per wheel: ``likely`` (ratio >= :data:`LIFT_OFF_LOAD_RATIO`), the probability and
    the ratio.
    """
    return {k: {"likely": bool(ratio[k] >= LIFT_OFF_LOAD_RATIO),
                "probability": float(lift[k]), "load_ratio": float(ratio[k]),
                "threshold_ratio": LIFT_OFF_LOAD_RATIO} for k in ratio}


def comfort_fields(setup, aw, awe, exposure_s):
    """RideResult keywords of the ISO 2631-1 verdict (spectral_comfort) at the point."""
    if aw is None:
        return {"comfort": None, "comfort_point": None, "exposure_s": exposure_s}
    verdict = spectral_comfort(setup.comfort_output, aw, awe, exposure_s)
    return {"comfort": verdict["reaction"], "comfort_point": setup.comfort_output,
            "weighted_acc_we": verdict["weighted_acc_we_pitch"],
            "weighted_acc_total": verdict["weighted_acc_total"],
            "vdv_estimated": verdict["vdv_estimated"], "exposure_s": exposure_s,
            "comfort_detail": verdict}
