"""Random-road ride response (the public path; the code lives in :mod:`motovert.analysis.ride`).

The entry points and the method are :mod:`motovert.analysis.ride`; the spectral core
:mod:`motovert.analysis.ride_spectral`, the Lyapunov cross-check
:mod:`motovert.analysis.ride_lyapunov`, the result objects
:mod:`motovert.analysis.ride_results`.  Every name is the same object as in its home
module.
"""

from motovert.analysis.ride import (  # noqa: F401
    ride_response,
    ride_sweep,
)
from motovert.analysis.ride_lyapunov import (  # noqa: F401
    DEFAULT_PADE_ORDER,
)
from motovert.analysis.ride_results import (  # noqa: F401
    RideResult,
    SweepResult,
)
from motovert.analysis.ride_setup import (  # noqa: F401
    LIFT_OFF_LOAD_RATIO,
)
from motovert.analysis.ride_spectral import (  # noqa: F401
    DEFAULT_BAND_HZ,
    DEFAULT_POINTS_PER_DECADE,
    ride_frequency_grid,
)

__all__ = [
    "ride_response",
    "ride_sweep",
    "LIFT_OFF_LOAD_RATIO",
    "DEFAULT_BAND_HZ",
    "DEFAULT_POINTS_PER_DECADE",
    "ride_frequency_grid",
    "DEFAULT_PADE_ORDER",
    "RideResult",
    "SweepResult",
]
