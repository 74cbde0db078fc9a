"""Presentation: matplotlib figures of the analyses' results.

Every function takes a result object and an optional Axes and returns what it drew
(a Figure or Axes); nothing here computes physics.
"""

from motovert.plotting.graph import circular_layout, graph_plot
from motovert.plotting.modal import mode_shape_plot

__all__ = ["circular_layout", "graph_plot", "mode_shape_plot"]
