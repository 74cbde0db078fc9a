"""Presentation: matplotlib figures of the analyses' results.

Every function takes a result object and an optional Axes and returns what it drew
(a Figure or Axes); nothing here computes physics.
"""

from motovert.plotting._axes import plain_text
from motovert.plotting.active import (
    bump_plot,
    comparison_plot,
    pole_plot,
    rms_plot,
    transmissibility_plot,
)
from motovert.plotting.frequency import bode_plot, wrap_degrees
from motovert.plotting.graph import circular_layout, graph_plot
from motovert.plotting.modal import (
    mode_shape_plot,
    mode_shape_vehicle_plot,
    pole_map_plot,
    vehicle_geometry,
)
from motovert.plotting.ride import psd_plot, sweep_plot
from motovert.plotting.simulate import simulation_plot
from motovert.plotting.study import study_histograms, study_scatter
from motovert.plotting.suspension import equivalent_plot, hardware_plot

__all__ = ["bump_plot", "comparison_plot", "pole_plot", "rms_plot", "transmissibility_plot",
           "bode_plot", "circular_layout", "graph_plot", "mode_shape_plot", "psd_plot",
           "simulation_plot", "sweep_plot", "wrap_degrees", "mode_shape_vehicle_plot",
           "pole_map_plot", "vehicle_geometry", "hardware_plot", "equivalent_plot",
           "study_histograms", "study_scatter", "plain_text"]
