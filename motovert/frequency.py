"""Frequency response (the public path; the code lives in :mod:`motovert.analysis.frequency`).

The evaluation of a model or a state space is :class:`motovert.analysis.plant.Plant`;
the frequency band validator and range are in :mod:`motovert._validate`.  Every name is
the same object as in its home module.
"""

import motovert.analysis.frequency as _frequency
from motovert._validate import FREQ_RANGE_HZ, check_band  # noqa: F401
from motovert.analysis.frequency import *  # noqa: F403
from motovert.analysis.plant import Plant  # noqa: F401

#: Every name of the modules above, the same objects.
__all__ = [*_frequency.__all__, "Plant", "FREQ_RANGE_HZ", "check_band"]
