"""Active-suspension controller design: skyhook, groundhook, LQR/LQG, H-infinity, and a hook.

Every controller is a python-control system whose inputs are named after plant
outputs (measurements) and whose outputs are the actuator forces (``force_front``,
``force_rear``; ``force`` on the quarter car), positive pushing body and wheel apart
in parallel with the suspension.  :func:`close_loop` connects any such system by
names; :func:`compare` analyses passive against active on the same road and bump.

>>> from motovert.active import compare, lqr_design, close_loop
>>> design = lqr_design("quarter_car")
>>> loop = close_loop("quarter_car", design)
>>> loop.input_labels
['road']

Modules: :mod:`~motovert.active.plant` (measurement outputs, road-relative design
model), :mod:`~motovert.active.hook`, :mod:`~motovert.active.skyhook`,
:mod:`~motovert.active.lqr`, :mod:`~motovert.active.hinf`,
:mod:`~motovert.active.compare`.
"""

from motovert.active.compare import CONTROLLERS, ComparisonResult, compare, make_controller
from motovert.active.hinf import HinfDesign, HinfWeights, generalized_plant, hinf_design, hinf_norm
from motovert.active.hook import check_stable, close_loop, closed_loop_poles, is_stable
from motovert.active.lqr import LQRDesign, LQRWeights, lqg_design, lqr_design
from motovert.active.plant import CORNERS, Corner, active_plant, corners, relative_model
from motovert.active.skyhook import (
    groundhook,
    semi_active_groundhook,
    semi_active_skyhook,
    skyhook,
)

__all__ = [
    "CONTROLLERS", "ComparisonResult", "compare", "make_controller",
    "HinfDesign", "HinfWeights", "generalized_plant", "hinf_design", "hinf_norm",
    "check_stable", "close_loop", "closed_loop_poles", "is_stable",
    "LQRDesign", "LQRWeights", "lqg_design", "lqr_design",
    "CORNERS", "Corner", "active_plant", "corners", "relative_model",
    "groundhook", "semi_active_groundhook", "semi_active_skyhook", "skyhook",
]
