"""Road profiles (the public path; the code lives in :mod:`motovert.excitation`).

The common interface is :mod:`motovert.excitation.profile`, the analytic shapes
:mod:`motovert.excitation.shapes`, measured roads :mod:`motovert.excitation.samples`,
what each wheel sees :mod:`motovert.excitation.wheels` and the factory from plain
descriptions :mod:`motovert.excitation.spec`.  Every name is the same object as in its
home module.
"""

import motovert.excitation.profile as _profile
import motovert.excitation.samples as _samples
import motovert.excitation.shapes as _shapes
import motovert.excitation.spec as _spec
import motovert.excitation.wheels as _wheels
from motovert.excitation.profile import *  # noqa: F403
from motovert.excitation.samples import *  # noqa: F403
from motovert.excitation.shapes import *  # noqa: F403
from motovert.excitation.spec import *  # noqa: F403
from motovert.excitation.wheels import *  # noqa: F403

#: Every name of the modules above, the same objects.
__all__ = [*_profile.__all__, *_shapes.__all__, *_samples.__all__, *_wheels.__all__, *_spec.__all__]
