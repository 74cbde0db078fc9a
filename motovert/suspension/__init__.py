"""Real suspension hardware: damper and spring curves, bump stops, and their linearisation.

* :class:`Curve`: a damper's force-velocity or a spring's force-deflection table,
  monotonic through (0, 0), piecewise-linear, extrapolated linearly
  (:mod:`motovert.suspension.curves`);
* :class:`BumpStop`: a bump stop and top-out spring (:mod:`motovert.suspension.stops`);
* :class:`Hardware`, :func:`read_hardware`: the ``[curves.*]`` and ``[bump_stops.*]``
  tables of a parameter file, per corner of the model (:mod:`motovert.suspension.hardware`).

A parameter set with hardware (:attr:`motovert.models.ParameterSet.hardware`) is used
exactly by the nonlinear simulation; the linear analyses use its tangents at the static
position, or the Gaussian equivalent linearisation on a road
(:func:`motovert.suspension.equivalent.equivalent_linearisation`, an analysis: import it
from that module).
"""

from motovert.suspension.curves import CURVE_COLUMNS, Curve
from motovert.suspension.hardware import Corner, Hardware, corner_edges, read_hardware
from motovert.suspension.stops import BumpStop

__all__ = ["Curve", "CURVE_COLUMNS", "BumpStop", "Corner", "Hardware", "read_hardware",
           "corner_edges"]
