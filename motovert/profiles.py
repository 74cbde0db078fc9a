"""Road profiles (the public path; the code lives in :mod:`motovert.excitation`).

The common interface is :mod:`motovert.excitation.profile`, the analytic shapes
:mod:`motovert.excitation.shapes`, measured roads :mod:`motovert.excitation.samples`,
what each wheel sees :mod:`motovert.excitation.wheels` and the factory from plain
descriptions :mod:`motovert.excitation.spec`.  Every name is the same object as in its
home module.
"""

from motovert.excitation.profile import (  # noqa: F401
    Profile,
)
from motovert.excitation.samples import (  # noqa: F401
    Samples,
)
from motovert.excitation.shapes import (  # noqa: F401
    CosineBump,
    Ramp,
    Sine,
    Step,
    Sweep,
)
from motovert.excitation.spec import (  # noqa: F401
    PROFILE_KINDS,
    profile_from_spec,
)
from motovert.excitation.wheels import (  # noqa: F401
    WheelInputs,
    wheel_inputs,
)

__all__ = [
    "Profile",
    "Step",
    "Ramp",
    "CosineBump",
    "Sine",
    "Sweep",
    "Samples",
    "WheelInputs",
    "wheel_inputs",
    "profile_from_spec",
    "PROFILE_KINDS",
]
