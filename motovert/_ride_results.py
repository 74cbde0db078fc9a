"""Result objects of the ride analysis (the old path of :mod:`motovert.analysis.ride_results`).
"""

from motovert.analysis.ride_results import (  # noqa: F401
    RideResult,
    SweepResult,
)

__all__ = [
    "RideResult",
    "SweepResult",
]
