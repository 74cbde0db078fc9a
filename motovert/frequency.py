"""Frequency response (the public path; the code lives in :mod:`motovert.analysis.frequency`).

The evaluation of a model or a state space is :class:`motovert.analysis.plant.Plant`;
the frequency band validator and range are in :mod:`motovert._validate`.  Every name is
the same object as in its home module.
"""

from motovert._validate import (  # noqa: F401
    FREQ_RANGE_HZ,
    check_band,
)
from motovert.analysis.frequency import (  # noqa: F401
    DEFAULT_FREQ_HZ,
    TRANSMISSIBILITY_OUTPUTS,
    FrequencyResponse,
    Peak,
    frequency_response,
    log_frequency_grid,
    transmissibility,
)
from motovert.analysis.plant import (  # noqa: F401
    Plant,
)

__all__ = [
    "Plant",
    "FREQ_RANGE_HZ",
    "check_band",
    "DEFAULT_FREQ_HZ",
    "TRANSMISSIBILITY_OUTPUTS",
    "FrequencyResponse",
    "Peak",
    "frequency_response",
    "log_frequency_grid",
    "transmissibility",
]
