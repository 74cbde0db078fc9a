"""Ride comfort after ISO 2631-1:1997: the comfort point, comfort reactions, time signals.

The frequency-weighted RMS acceleration a_w [m/s^2] (:mod:`motovert.analysis.weighting`)
feeds the comfort reactions of Annex C; the multiplying factors k of Table 1 (seated
comfort: 1 for the seat's x, y, z; 0.63, 0.4, 0.2 m/rad for its rotations rx, ry, rz)
combine the axes into the vector sum ``a_v = sqrt(sum (k_i a_wi)^2)`` (section 8.2).

The comfort point is the output judged: the rider (``acc_r``) on a rider
model, the frame's centre of mass (``acc_s``) otherwise
(:func:`comfort_point_of`).  Time signals get the section 6 evaluation
(:func:`time_comfort`: weighted RMS, running RMS with tau = 1 s and its
maximum MTVV, VDV, crest factor, and the rule for when RMS is not enough);
stationary random-road (spectral) results get :func:`spectral_comfort`:
the vector sum, the estimated VDV for an exposure, the Annex C reaction
with the bands' overlap shown (:func:`comfort_reaction`) and the Annex B
health guidance caution zone (:func:`health_guidance`).

References
----------
ISO 2631-1:1997, Mechanical vibration and shock -- Evaluation of human exposure
to whole-body vibration -- Part 1: General requirements.  Annex A (weighting
filters), Tables 3 and 4 (tabulated weightings), Table 1 (multiplying
factors), section 6 (evaluation methods), Annex B (health guidance caution
zone, Figure B.1), Annex C (comfort reactions).

ISO 8041-1:2017, Human response to vibration -- Measuring instrumentation.
"""

__all__ = [
    "COMFORT_CATEGORIES",
    "COMFORT_BANDS",
    "MULTIPLYING_FACTORS",
    "HEALTH_CAUTION_8H",
    "DEFAULT_EXPOSURE_S",
    "comfort_category",
    "comfort_reaction",
    "health_guidance",
    "estimated_vdv",
    "vector_sum",
    "comfort_point_of",
    "check_comfort_output",
    "spectral_comfort",
    "RMS_LIMITS",
    "TimeComfort",
    "time_comfort",
    "simulation_comfort",
    "running_rms",
    "mtvv",
    "vdv",
    "crest_factor",
]

import math
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from motovert import _iso2631_time as _t
from motovert._iso2631_time import crest_factor, mtvv, running_rms, vdv
from motovert._iso2631_verdicts import (
    COMFORT_BANDS,
    DEFAULT_EXPOSURE_S,
    HEALTH_CAUTION_8H,
    MULTIPLYING_FACTORS,
    comfort_reaction,
    estimated_vdv,
    health_guidance,
    spectral_comfort,
    vector_sum,
)
from motovert._validate import check_nonnegative, check_uniform_time
from motovert.analysis.weighting import weighted_time_history
from motovert.errors import InputError

#: ISO 2631-1 Annex C comfort reactions as (upper edge a_w [m/s^2], reaction), in order;
#: the edges are the upper ends of the overlapping Annex C bands (see comfort_category).
COMFORT_CATEGORIES = (
    (0.315, "not uncomfortable"),
    (0.63, "a little uncomfortable"),
    (1.0, "fairly uncomfortable"),
    (1.6, "uncomfortable"),
    (2.5, "very uncomfortable"),
    (math.inf, "extremely uncomfortable"),
)

# --------------------------------------------------------------------------- Annex C


def comfort_category(a_w):
    """ISO 2631-1 Annex C comfort reaction to a weighted RMS acceleration.

    Annex C gives overlapping bands (< 0.315 not uncomfortable; 0.315-0.63 a
    little; 0.5-1 fairly; 0.8-1.6 uncomfortable; 1.25-2.5 very; > 2 m/s^2
    extremely uncomfortable); :func:`comfort_reaction` shows the overlap and
    is what the analyses report.  Rule used here, one label per value: the *lowest* band whose upper
    end exceeds a_w, i.e. the non-overlapping edges 0.315, 0.63, 1.0, 1.6 and
    2.5 m/s^2 (each edge belongs to the band above it), see
    :data:`COMFORT_CATEGORIES`.

    Parameters
    ----------
    a_w : float
        Frequency-weighted RMS acceleration [m/s^2], finite and >= 0.

    Returns
    -------
    str
        One of "not uncomfortable", "a little uncomfortable", "fairly
        uncomfortable", "uncomfortable", "very uncomfortable", "extremely
        uncomfortable".

    Raises
    ------
    InputError
        a_w negative, NaN, infinite or not a number.

    Examples
    --------
    >>> comfort_category(0.7)
    'fairly uncomfortable'
    """
    a_w = check_nonnegative(a_w, "a_w", "m/s^2", label="weighted RMS acceleration",
                            error=InputError)
    return next(label for upper, label in COMFORT_CATEGORIES if a_w < upper)


def comfort_point_of(model):
    """The output a model's comfort is judged at: its ``comfort_point``.

    :attr:`motovert.models.VehicleModel.comfort_point`: rider models name the rider
    (``acc_r``); the others the body's centre of mass (``acc_s``).
    """
    return model.comfort_point


def check_comfort_output(model, name):
    """``name`` if it is a vertical acceleration output [m/s^2] of ``model``, else InputError.

    Examples
    --------
    >>> from motovert.models import get_model
    >>> check_comfort_output(get_model("quarter_car"), "acc_s")
    'acc_s'
    """
    if name not in model.outputs:
        raise InputError(f"unknown comfort output {name!r} (the vertical acceleration to "
                         f"weight with Wk [m/s^2]); {model.name} outputs: "
                         f"{', '.join(model.outputs)}")
    unit = model.outputs[name].unit
    if unit != "m/s^2":
        raise InputError(f"comfort output {name!r} must be a vertical acceleration [m/s^2], "
                         f"it is in [{unit}]")
    return name


# --------------------------------------------------------------------------- time signals

#: Section 6.3.1: the basic (RMS) method is not enough beyond these ratios.
RMS_LIMITS = MappingProxyType({"crest_factor": 9.0, "mtvv_ratio": 1.5, "vdv_ratio": 1.75})


@dataclass(frozen=True)
class TimeComfort:
    """ISO 2631-1 section 6 evaluation of a time signal at the comfort point.

    Attributes
    ----------
    point : str
        The output evaluated (vertical acceleration [m/s^2]).
    weighting : str
        "Wk".
    duration : float
        Record length T [s].
    weighted_rms : float
        a_w [m/s^2] over the record.
    mtvv : float
        Maximum running RMS, tau = 1 s, linear integration (eq. 4-5) [m/s^2].
    vdv : float
        Vibration dose value of the record (eq. 6) [m/s^1.75].
    crest_factor : float or None
        Peak ``abs(a_w)`` over a_w [-] (None for a record without vibration).
    mtvv_ratio, vdv_ratio : float or None
        MTVV / a_w and VDV / (a_w T^(1/4)) [-].
    rms_sufficient : bool
        False when the basic method is not enough (crest factor > 9, MTVV / a_w > 1.5 or
        VDV / (a_w T^(1/4)) > 1.75): then judge by MTVV and VDV.
    reasons : list of str
        Which of the three limits are exceeded.
    pitch_weighted_rms : float or None
        We-weighted RMS pitch acceleration [rad/s^2].
    weighted_rms_total : float
        Vector sum with k_ry = 0.4 m/rad [m/s^2].
    reaction : str
        Annex C reaction to the vector sum (bands' overlap shown).
    """

    point: str
    weighting: str
    duration: float
    weighted_rms: float
    mtvv: float
    vdv: float
    crest_factor: float | None
    mtvv_ratio: float | None
    vdv_ratio: float | None
    rms_sufficient: bool
    reasons: list
    pitch_weighted_rms: float | None
    weighted_rms_total: float
    reaction: str

    def to_dict(self):
        """JSON-ready dict (the ``"comfort"`` block of ``motovert simulate --json``)."""
        return {"point": self.point, "weighting": self.weighting, "duration_s": self.duration,
                "weighted_rms": self.weighted_rms, "mtvv": self.mtvv, "vdv": self.vdv,
                "crest_factor": self.crest_factor, "mtvv_ratio": self.mtvv_ratio,
                "vdv_ratio": self.vdv_ratio, "rms_sufficient": self.rms_sufficient,
                "rms_limits": dict(RMS_LIMITS), "reasons": list(self.reasons),
                "pitch_weighted_rms_we": self.pitch_weighted_rms,
                "weighted_rms_total": self.weighted_rms_total, "reaction": self.reaction}

    def text(self):
        """Readable lines of the evaluation."""
        lines = [f"comfort at {self.point} (ISO 2631-1, {self.weighting}, T = "
                 f"{self.duration:g} s): a_w = {self.weighted_rms:.4g} m/s^2, MTVV = "
                 f"{self.mtvv:.4g} m/s^2, VDV = {self.vdv:.4g} m/s^1.75, crest factor "
                 + ("undefined (no vibration)" if self.crest_factor is None
                    else f"{self.crest_factor:.3g}")]
        if self.pitch_weighted_rms is not None:
            lines.append(f"  pitch a_w (We) = {self.pitch_weighted_rms:.4g} rad/s^2, vector "
                         f"sum (k_ry = 0.4 m/rad) = {self.weighted_rms_total:.4g} m/s^2")
        lines.append(f"  reaction (Annex C): {self.reaction}")
        if self.rms_sufficient:
            lines.append("  the RMS method is sufficient (crest factor <= 9, MTVV/a_w <= 1.5, "
                         "VDV/(a_w T^1/4) <= 1.75)")
        else:
            lines.append("  the RMS method is NOT sufficient (" + "; ".join(self.reasons)
                         + "): judge by MTVV and VDV")
        return "\n".join(lines)


def time_comfort(t, acc, point, pitch_acc=None, settle_time=0.0):
    """ISO 2631-1 evaluation of an acceleration time history at a comfort point.

    ``acc`` is weighted with Wk (and ``pitch_acc`` with We) by
    :func:`weighted_time_history` from rest, the samples from t[0] + settle_time on
    are evaluated: weighted RMS, running RMS (tau = 1 s) and MTVV, VDV, crest factor,
    and the section 6.3.1 rule for when the RMS is not enough.

    Parameters
    ----------
    t : array_like
        Uniformly spaced, increasing times [s].
    acc : array_like
        Vertical acceleration at the comfort point [m/s^2].
    point : str
        Its name (reported).
    pitch_acc : array_like, optional
        Pitch acceleration of the frame [rad/s^2].
    settle_time : float
        Initial time left out [s] (0 for a record that starts at rest).

    Returns
    -------
    TimeComfort
    """
    t, _ = check_uniform_time(t)
    settle = check_nonnegative(settle_time, "settle_time", "s", label="settling time",
                               error=InputError)
    keep = t >= t[0] + settle
    if np.count_nonzero(keep) < 2:
        raise InputError(f"settling time settle_time must leave at least 2 samples of the "
                         f"record of {t[-1] - t[0]:.6g} [s], got {settle}")
    tk = t[keep]
    aw = weighted_time_history(t, acc, "Wk")[keep]
    rms = _t.overall_rms(tk, aw)
    duration = float(tk[-1] - tk[0])
    value_mtvv, value_vdv = _t.mtvv(tk, aw), _t.vdv(tk, aw)
    if rms == 0.0:  # no vibration at all: nothing exceeds, the ratios are undefined
        ratios = dict.fromkeys(("crest_factor", "mtvv_ratio", "vdv_ratio"), None)
    else:
        ratios = {"crest_factor": _t.crest_factor(tk, aw), "mtvv_ratio": value_mtvv / rms,
                  "vdv_ratio": value_vdv / (rms * duration**0.25)}
    words = {"crest_factor": "crest factor", "mtvv_ratio": "MTVV/a_w",
             "vdv_ratio": "VDV/(a_w T^1/4)"}
    reasons = [f"{words[k]} = {v:.3g} > {RMS_LIMITS[k]:g}" for k, v in ratios.items()
               if v is not None and v > RMS_LIMITS[k]]
    pitch = None
    if pitch_acc is not None:
        pitch = _t.overall_rms(tk, weighted_time_history(t, pitch_acc, "We")[keep])
    total = vector_sum({"z": rms} if pitch is None else {"z": rms, "ry": pitch})
    return TimeComfort(point, "Wk", duration, rms, value_mtvv, value_vdv, ratios["crest_factor"],
                       ratios["mtvv_ratio"], ratios["vdv_ratio"], not reasons, reasons, pitch,
                       total, comfort_reaction(total))


def simulation_comfort(result, point=None):
    """:func:`time_comfort` of a simulation result at its model's comfort point.

    Parameters
    ----------
    result : SimulationResult
        A time simulation (its outputs are deviations from the static equilibrium,
        which is where the accelerations start from).
    point : str, optional
        The vertical acceleration output to judge (default the model's comfort point,
        recorded in ``result.comfort_point``).

    Returns
    -------
    TimeComfort or None
        None when ``point`` is not given and the model has no comfort point output.

    Raises
    ------
    InputError
        An explicit ``point`` that is not an acceleration output [m/s^2].
    """
    outputs = result.deviations()
    if point is None:
        point = result.comfort_point  # the model's, recorded when it ran
        if point not in outputs:
            return None
    if point not in outputs:
        raise InputError(f"unknown comfort output {point!r} (the vertical acceleration to "
                         f"weight with Wk [m/s^2]); outputs: {', '.join(outputs)}")
    if not str(result.units.get(point, "")) == "m/s^2":
        raise InputError(f"comfort output {point!r} must be an acceleration [m/s^2], it is in "
                         f"[{result.units.get(point, '')}]")
    return time_comfort(result.t, outputs[point], point, outputs.get("acc_theta"))
