"""Road roughness after ISO 8608:2016 (public path; the code is in :mod:`motovert.excitation`).

The class table and the spectra are :mod:`motovert.excitation.iso8608`; random profiles
with those spectra (harmonic superposition, shaping filter, the two wheels) are
:mod:`motovert.excitation.synthesis`.  Every name is the same object as in its home
module, so ``from motovert.road import gd_n0`` keeps working.
"""

import motovert.excitation.iso8608 as _iso8608
import motovert.excitation.synthesis as _synthesis
from motovert.excitation.iso8608 import *  # noqa: F403
from motovert.excitation.synthesis import *  # noqa: F403

#: Every name of the modules above, the same objects.
__all__ = [*_iso8608.__all__, *_synthesis.__all__]
