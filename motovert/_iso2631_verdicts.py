"""ISO 2631-1:1997 verdicts of weighted values: Annex C reactions, Annex B health zone, eVDV.

Numbers in, verdicts out (no filtering): public through :mod:`motovert.comfort`.
"""

import math
from types import MappingProxyType

from motovert._defaults import EXPOSURE_RANGE_S
from motovert._validate import check_nonnegative, check_positive
from motovert.errors import InputError

__all__ = ["MULTIPLYING_FACTORS", "COMFORT_BANDS", "HEALTH_CAUTION_8H", "DEFAULT_EXPOSURE_S",
           "comfort_reaction", "health_guidance", "estimated_vdv", "vector_sum",
           "spectral_comfort", "check_exposure", "EXPOSURE_RANGE_S"]

#: ISO 2631-1 Table 1 multiplying factors k for comfort, seated person, seat surface:
#: translations x, y, z [-] and rotations rx (roll), ry (pitch), rz (yaw) [m/rad].
MULTIPLYING_FACTORS = MappingProxyType({"x": 1.0, "y": 1.0, "z": 1.0, "rx": 0.63, "ry": 0.4,
                                        "rz": 0.2})

#: ISO 2631-1 Annex C comfort reactions as overlapping bands (lower [m/s^2], upper
#: [m/s^2], reaction); a value in two bands gets both reactions.
COMFORT_BANDS = (
    (0.0, 0.315, "not uncomfortable"),
    (0.315, 0.63, "a little uncomfortable"),
    (0.5, 1.0, "fairly uncomfortable"),
    (0.8, 1.6, "uncomfortable"),
    (1.25, 2.5, "very uncomfortable"),
    (2.0, math.inf, "extremely uncomfortable"),
)

#: ISO 2631-1 Annex B, Figure B.1: the health guidance caution zone at 8 h daily exposure,
#: (lower, upper) weighted RMS [m/s^2]; other durations follow eq. (B.1), a_w T^(1/2) const.
HEALTH_CAUTION_8H = (0.45, 0.9)
#: Figure B.1 spans daily exposures from 10 min to 24 h [s].
_HEALTH_SPAN_S = (600.0, 86400.0)
#: Default exposure duration [s] of the estimated VDV and the health guidance: one hour.
DEFAULT_EXPOSURE_S = 3600.0


def comfort_reaction(a_w):
    """ISO 2631-1 Annex C comfort reaction, with the overlap of its bands shown.

    Annex C gives overlapping bands on purpose (reactions vary between people):
    < 0.315 not uncomfortable; 0.315-0.63 a little; 0.5-1 fairly; 0.8-1.6
    uncomfortable; 1.25-2.5 very; > 2 m/s^2 extremely uncomfortable
    (:data:`COMFORT_BANDS`, each band [lower, upper)).  A value in two bands
    gets both reactions, joined by " / ".

    Parameters
    ----------
    a_w : float
        Frequency-weighted RMS acceleration (or vector sum) [m/s^2], >= 0.

    Returns
    -------
    str
        e.g. ``"fairly uncomfortable / uncomfortable"`` for 0.9 m/s^2.

    Examples
    --------
    >>> comfort_reaction(0.9)
    'fairly uncomfortable / uncomfortable'
    >>> comfort_reaction(0.2)
    'not uncomfortable'
    """
    a_w = check_nonnegative(a_w, "a_w", "m/s^2", label="weighted RMS acceleration",
                            error=InputError)
    return " / ".join(label for lo, hi, label in COMFORT_BANDS if lo <= a_w < hi)


def check_exposure(exposure_s):
    """The daily exposure duration T [s] as a float in :data:`EXPOSURE_RANGE_S`, or
    InputError naming it, its unit and the range."""
    exposure = check_positive(exposure_s, "exposure", "s", label="daily exposure duration",
                              error=InputError)
    low, high = EXPOSURE_RANGE_S
    if not low <= exposure <= high:
        raise InputError(f"daily exposure duration exposure must be between {low:g} and "
                         f"{high:g} [s] (1 s to 24 h), got {exposure:g}")
    return exposure


def health_guidance(a_w, exposure_s=DEFAULT_EXPOSURE_S):
    """ISO 2631-1 Annex B health guidance caution zone for a daily exposure.

    The zone of Figure B.1 by eq. (B.1), ``a_w T^(1/2)`` constant: at 8 h it spans
    0.45-0.9 m/s^2 (:data:`HEALTH_CAUTION_8H`), at T it spans
    ``(0.45, 0.9) sqrt(8 h / T)``.  Below it health effects have not been clearly
    documented or objectively observed; in it, caution with respect to potential
    health risks; above it, health risks are likely.  Annex B weights the seat's
    vertical axis with Wk and k = 1 (rotations are not part of it), so give the
    vertical a_w here.  Figure B.1 covers 10 min to 24 h: outside that span the
    zone is extrapolated and ``within_figure`` is False.

    Parameters
    ----------
    a_w : float
        Wk-weighted RMS vertical acceleration on the seat [m/s^2], >= 0.
    exposure_s : float
        Daily exposure duration T [s], > 0 (default one hour).

    Returns
    -------
    dict
        ``zone`` ("below the caution zone", "in the caution zone", "above the
        caution zone"), ``lower``, ``upper`` [m/s^2], ``exposure_s``, ``equation``
        ("B.1") and ``within_figure`` (bool).

    Examples
    --------
    >>> health_guidance(0.6, 8 * 3600.0)["zone"]
    'in the caution zone'
    """
    a_w = check_nonnegative(a_w, "a_w", "m/s^2", label="weighted RMS acceleration",
                            error=InputError)
    exposure = check_exposure(exposure_s)
    scale = math.sqrt(8 * 3600.0 / exposure)
    lower, upper = (v * scale for v in HEALTH_CAUTION_8H)
    zone = ("below the caution zone" if a_w < lower else
            "in the caution zone" if a_w <= upper else "above the caution zone")
    return {"zone": zone, "lower": lower, "upper": upper, "exposure_s": exposure,
            "equation": "B.1", "within_figure":
            _HEALTH_SPAN_S[0] <= exposure <= _HEALTH_SPAN_S[1]}


def estimated_vdv(a_w, exposure_s=DEFAULT_EXPOSURE_S):
    """Estimated vibration dose value ``eVDV = 1.4 a_w T^(1/4)`` [m/s^1.75] (section 6.3.2).

    Valid for a stationary signal of crest factor below 6 (a random-road response is
    Gaussian: crest factor about 3-4 at 3 sigma): an *estimate*, not a measured VDV.

    Examples
    --------
    >>> round(estimated_vdv(1.0, 16.0), 6)
    2.8
    """
    a_w = check_nonnegative(a_w, "a_w", "m/s^2", label="weighted RMS acceleration",
                            error=InputError)
    return 1.4 * a_w * check_exposure(exposure_s) ** 0.25


def vector_sum(values):
    """Vibration total value ``a_v = sqrt(sum (k_i a_wi)^2)`` (ISO 2631-1 eq. 9-10).

    Parameters
    ----------
    values : mapping of str -> float
        Weighted RMS per axis ("x", "y", "z" [m/s^2]; "rx", "ry", "rz" [rad/s^2]); the
        comfort multiplying factors of :data:`MULTIPLYING_FACTORS` apply.

    Returns
    -------
    float
        a_v [m/s^2].

    Examples
    --------
    >>> vector_sum({"z": 0.3, "ry": 1.0})  # sqrt(0.3^2 + (0.4 x 1.0)^2)
    0.5
    """
    total = 0.0
    for axis, value in values.items():
        if axis not in MULTIPLYING_FACTORS:
            raise InputError(f"unknown ISO 2631-1 axis {axis!r}; valid: "
                             + ", ".join(MULTIPLYING_FACTORS))
        total += (MULTIPLYING_FACTORS[axis] * value) ** 2
    return math.sqrt(total)


def spectral_comfort(point, a_wk, a_we_pitch=None, exposure_s=DEFAULT_EXPOSURE_S):
    """The ISO 2631-1 verdict of a stationary (random-road, spectral) response.

    Parameters
    ----------
    point : str
        The output whose vertical acceleration was weighted (the comfort point).
    a_wk : float
        Wk-weighted RMS vertical acceleration at the point [m/s^2].
    a_we_pitch : float, optional
        We-weighted RMS pitch acceleration of the frame [rad/s^2].
    exposure_s : float
        Daily exposure duration [s] for the estimated VDV and the health guidance.

    Returns
    -------
    dict
        ``point``, ``weighted_acc_wk``, ``weighted_acc_we_pitch``,
        ``weighted_acc_total`` (vector sum with k_z = 1, k_ry = 0.4 m/rad; the vertical
        value alone without pitch), ``reaction`` (Annex C, on the vector sum),
        ``reaction_vertical`` (on a_wk alone), ``vdv_estimated`` (of a_wk, for the
        exposure), ``vdv_is_estimate`` (True), ``exposure_s`` and ``health`` (Annex B,
        of a_wk).
    """
    axes = {"z": a_wk} if a_we_pitch is None else {"z": a_wk, "ry": a_we_pitch}
    total = vector_sum(axes)
    exposure = check_exposure(exposure_s)
    return {"point": point, "weighted_acc_wk": float(a_wk),
            "weighted_acc_we_pitch": None if a_we_pitch is None else float(a_we_pitch),
            "multiplying_factors": {a: MULTIPLYING_FACTORS[a] for a in axes},
            "weighted_acc_total": total, "reaction": comfort_reaction(total),
            "reaction_vertical": comfort_reaction(a_wk),
            "vdv_estimated": estimated_vdv(a_wk, exposure), "vdv_is_estimate": True,
            "exposure_s": exposure, "health": health_guidance(a_wk, exposure)}
