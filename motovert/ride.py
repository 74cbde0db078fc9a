"""Random-road ride response (the public path; the code lives in :mod:`motovert.analysis.ride`).

The entry points and the method are :mod:`motovert.analysis.ride`; the spectral core
:mod:`motovert.analysis.ride_spectral`, the Lyapunov cross-check
:mod:`motovert.analysis.ride_lyapunov`, the result objects
:mod:`motovert.analysis.ride_results`.  Every name is the same object as in its home
module.
"""

import motovert.analysis.ride as _ride
from motovert.analysis.ride import *  # noqa: F403
from motovert.analysis.ride_lyapunov import DEFAULT_PADE_ORDER  # noqa: F401

#: Every name of the modules above, the same objects.
__all__ = [*_ride.__all__, "DEFAULT_PADE_ORDER"]
