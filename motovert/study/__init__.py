"""Design studies: Monte Carlo and designs of experiments over parameter distributions.

>>> from motovert.study import run_study
>>> r = run_study("motorcycle", vary={"k_sf": "normal:20000:1500"}, samples=256, seed=7)
>>> r.samples, r.failed
(256, 0)
"""

from motovert.study.distributions import (
    LogNormal,
    Normal,
    Uniform,
    Values,
    parse_distribution,
    parse_vary,
)
from motovert.study.result import StudyResult
from motovert.study.run import METRIC_GROUPS, run_study

__all__ = ["run_study", "StudyResult", "Normal", "Uniform", "LogNormal", "Values",
           "parse_distribution", "parse_vary", "METRIC_GROUPS"]
