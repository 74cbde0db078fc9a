"""Ride comfort after ISO 2631-1:1997 (the public path; the code lives in :mod:`motovert.analysis`).

The frequency weightings and weighted RMS are :mod:`motovert.analysis.weighting`; the
comfort point, reactions and the time-signal evaluation :mod:`motovert.analysis.comfort`
(with the measures of :mod:`motovert._iso2631_time` and the verdicts of
:mod:`motovert._iso2631_verdicts`).  Every name is the same object as in its home module.
"""

import motovert.analysis.comfort as _comfort
import motovert.analysis.weighting as _weighting
from motovert.analysis.comfort import *  # noqa: F403
from motovert.analysis.weighting import *  # noqa: F403

#: Every name of the modules above, the same objects.
__all__ = [*_weighting.__all__, *_comfort.__all__]
