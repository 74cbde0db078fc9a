"""Result objects of the ride analysis (the old path of :mod:`motovert.analysis.ride_results`).
"""

import motovert.analysis.ride_results as _ride_results
from motovert.analysis.ride_results import *  # noqa: F403

#: Every name of the modules above, the same objects.
__all__ = [*_ride_results.__all__]
