"""Ride comfort after ISO 2631-1:1997 (the public path; the code lives in :mod:`motovert.analysis`).

The frequency weightings and weighted RMS are :mod:`motovert.analysis.weighting`; the
comfort point, reactions and the time-signal evaluation :mod:`motovert.analysis.comfort`
(with the measures of :mod:`motovert._iso2631_time` and the verdicts of
:mod:`motovert._iso2631_verdicts`).  Every name is the same object as in its home module.
"""

from motovert.analysis.comfort import (  # noqa: F401
    COMFORT_BANDS,
    COMFORT_CATEGORIES,
    DEFAULT_EXPOSURE_S,
    HEALTH_CAUTION_8H,
    MULTIPLYING_FACTORS,
    RMS_LIMITS,
    TimeComfort,
    check_comfort_output,
    comfort_category,
    comfort_point_of,
    comfort_reaction,
    crest_factor,
    estimated_vdv,
    health_guidance,
    mtvv,
    running_rms,
    simulation_comfort,
    spectral_comfort,
    time_comfort,
    vdv,
    vector_sum,
)
from motovert.analysis.weighting import (  # noqa: F401
    ISO2631_WEIGHTINGS,
    WeightingParameters,
    weighted_rms_psd,
    weighted_rms_time,
    weighted_time_history,
    weighting_filter,
    weighting_magnitude,
)

__all__ = [
    "WeightingParameters",
    "ISO2631_WEIGHTINGS",
    "weighting_filter",
    "weighting_magnitude",
    "weighted_rms_psd",
    "weighted_time_history",
    "weighted_rms_time",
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
