"""Defaults shared by every analysis and the command line: one value, one place.

>>> from motovert._defaults import DEFAULT_BUMP, DEFAULT_SPEED_M_S
>>> DEFAULT_SPEED_M_S
20.0
>>> DEFAULT_BUMP.height_m, DEFAULT_BUMP.length_m, DEFAULT_BUMP.x0_m
(0.03, 0.5, 1.0)
"""

from typing import NamedTuple

__all__ = ["DEFAULT_SPEED_M_S", "DEFAULT_BUMP", "Bump", "BUILTIN_MODELS", "MODEL_FILE_SUFFIXES",
           "EXPOSURE_RANGE_S"]

#: Names of the built-in models, each the module ``motovert.models.<name>`` with its
#: ``build()``: spelled once, here, so the command line can list them without building any.
BUILTIN_MODELS = ("motorcycle", "quarter_car", "half_car", "motorcycle_rider",
                  "motorcycle_inplane", "motorcycle_inplane_rider")

#: Suffixes of graph files that a model name may be instead (:func:`motovert.models.load_model`).
MODEL_FILE_SUFFIXES = (".toml", ".json")

#: Daily exposures T [s] of the ISO 2631-1 verdicts (eVDV, Annex B health zone): from 1 s,
#: the integration time of the running RMS (section 6.3.1; a weighted RMS over less is not
#: defined, and sqrt(8 h / T) of eq. (B.1) overflows double precision towards T = 0), to
#: 24 h, a whole day.
EXPOSURE_RANGE_S = (1.0, 86400.0)

#: Forward speed V [m/s] of ``ride``, ``simulate``, ``report`` and ``active`` (72 km/h).
DEFAULT_SPEED_M_S = 20.0


class Bump(NamedTuple):
    """A (1 - cos) bump: height [m], length [m] and start x0 [m] ahead of the front wheel."""

    height_m: float
    length_m: float
    x0_m: float


#: The bump of ``simulate --road bump``, the report's bump section and ``active``:
#: 30 mm high, 0.5 m long, starting 1 m ahead of the front wheel (the bike starts on
#: flat road).
DEFAULT_BUMP = Bump(0.03, 0.5, 1.0)
