"""Road roughness after ISO 8608:2016 (public path; the code is in :mod:`motovert.excitation`).

The class table and the spectra are :mod:`motovert.excitation.iso8608`; random profiles
with those spectra (harmonic superposition, shaping filter, the two wheels) are
:mod:`motovert.excitation.synthesis`.  Every name is the same object as in its home
module, so ``from motovert.road import gd_n0`` keeps working.
"""

from motovert.excitation.iso8608 import (  # noqa: F401
    ISO8608_CLASSES,
    N0,
    RoadClass,
    acceleration_psd,
    band_variance,
    gd_n0,
    road_class,
    spatial_psd,
    temporal_psd,
    velocity_psd,
    velocity_psd_level,
    white_velocity_intensity,
)
from motovert.excitation.synthesis import (  # noqa: F401
    MAX_WAVES,
    front_rear_profiles,
    harmonic_components,
    harmonic_profile,
    harmonic_sum,
    shaping_filter_coefficients,
    shaping_filter_profile,
    shaping_filter_psd,
)

__all__ = [
    "RoadClass",
    "ISO8608_CLASSES",
    "N0",
    "road_class",
    "gd_n0",
    "spatial_psd",
    "temporal_psd",
    "velocity_psd",
    "acceleration_psd",
    "velocity_psd_level",
    "white_velocity_intensity",
    "band_variance",
    "MAX_WAVES",
    "harmonic_components",
    "harmonic_profile",
    "harmonic_sum",
    "shaping_filter_coefficients",
    "shaping_filter_psd",
    "shaping_filter_profile",
    "front_rear_profiles",
]
