"""Parameter distributions of a study, and their text form ``DIST:ARGS``.

Every distribution maps uniform numbers ``u`` in (0, 1) to values through its inverse
cumulative distribution (``ppf``), so the same distributions serve plain Monte Carlo (u
from a random stream) and the designs of experiments (u from a Latin hypercube or a Sobol'
sequence, :mod:`motovert.study.sampling`).

Text form (the ``--vary KEY=DIST:ARGS`` of ``motovert study``):

* ``normal:MEAN:STD``: mean and standard deviation (> 0);
* ``uniform:LO:HI``: LO < HI;
* ``lognormal:MEDIAN:SIGMA_LN``: median (> 0) and the standard deviation of ``ln x`` (> 0);
* ``values:V1,V2,...``: each value equally likely.

Values are in the parameter's SI unit.  A draw outside the parameter's range (a negative
mass from a wide normal) marks that sample as failed; a distribution that cannot produce a
single valid value (``uniform:-2:-1`` for a mass) is refused before any work.
"""

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from motovert._validate import check_positive, check_real
from motovert.errors import InputError, ParameterError

__all__ = ["Normal", "Uniform", "LogNormal", "Values", "parse_distribution", "parse_vary",
           "check_vary", "DISTRIBUTIONS"]


def _ndtri(u):
    from scipy.special import ndtri

    return ndtri(u)


#: The unit of a distribution's arguments, which it does not know: its parameter's.
_UNIT = "the parameter's unit"


def _real(value, name, dist):
    return check_real(value, name, _UNIT, label=f"{dist} distribution", error=InputError)


def _positive(value, name, dist):
    return check_positive(value, name, _UNIT, label=f"{dist} distribution", error=InputError)




@dataclass(frozen=True)
class Normal:
    """Normal distribution: ``mean`` and ``std`` (> 0) in the parameter's unit."""

    mean: float
    std: float

    def __post_init__(self):
        object.__setattr__(self, "mean", _real(self.mean, "mean", "normal"))
        object.__setattr__(self, "std", _positive(self.std, "std", "normal"))

    def ppf(self, u):
        with np.errstate(over="ignore"):  # a draw beyond the float range: inf, a failure
            return self.mean + self.std * _ndtri(u)

    def support(self):
        return (-math.inf, math.inf)

    def __str__(self):
        return f"normal:{self.mean:g}:{self.std:g}"


@dataclass(frozen=True)
class Uniform:
    """Uniform distribution on ``[lo, hi]``, lo < hi."""

    lo: float
    hi: float

    def __post_init__(self):
        lo, hi = _real(self.lo, "lo", "uniform"), _real(self.hi, "hi", "uniform")
        if not lo < hi:
            raise InputError(f"uniform distribution lo must be < hi [{_UNIT}], got {lo:g} and "
                             f"{hi:g}")
        object.__setattr__(self, "lo", lo)
        object.__setattr__(self, "hi", hi)

    def ppf(self, u):
        u = np.asarray(u)
        if math.isfinite(self.hi - self.lo):
            return self.lo + (self.hi - self.lo) * u
        return self.lo * (1 - u) + self.hi * u  # a range wider than the largest float

    def support(self):
        return (self.lo, self.hi)

    def __str__(self):
        return f"uniform:{self.lo:g}:{self.hi:g}"


@dataclass(frozen=True)
class LogNormal:
    """Log-normal distribution: ``median`` (> 0) and ``sigma_ln``, the std of ``ln x`` (> 0)."""

    median: float
    sigma_ln: float

    def __post_init__(self):
        object.__setattr__(self, "median", _positive(self.median, "median", "lognormal"))
        object.__setattr__(self, "sigma_ln", _positive(self.sigma_ln, "sigma_ln", "lognormal"))

    def ppf(self, u):
        with np.errstate(over="ignore"):  # a draw beyond the float range: inf, a failure
            return self.median * np.exp(self.sigma_ln * _ndtri(u))

    def support(self):
        return (0.0, math.inf)

    def __str__(self):
        return f"lognormal:{self.median:g}:{self.sigma_ln:g}"


@dataclass(frozen=True)
class Values:
    """A list of values, each equally likely (``u`` in [k/K, (k+1)/K) picks value k)."""

    values: tuple

    def __post_init__(self):
        values = self.values
        if isinstance(values, (str, bytes, Mapping)) or not hasattr(values, "__iter__"):
            raise InputError(f"values distribution values must be a list of numbers [{_UNIT}], "
                             f"got {values!r:.60}")
        values = tuple(_real(v, f"value {i + 1}", "values") for i, v in enumerate(values))
        if not values:
            raise InputError(f"values distribution values must hold one or more numbers "
                             f"[{_UNIT}], got none")
        object.__setattr__(self, "values", values)

    def ppf(self, u):
        k = np.minimum((np.asarray(u) * len(self.values)).astype(int), len(self.values) - 1)
        return np.asarray(self.values, float)[k]

    def support(self):
        return (min(self.values), max(self.values))

    def __str__(self):
        return "values:" + ",".join(f"{v:g}" for v in self.values)


#: Distribution names of the text form and their argument names.
DISTRIBUTIONS = {"normal": ("MEAN", "STD"), "uniform": ("LO", "HI"),
                 "lognormal": ("MEDIAN", "SIGMA_LN"), "values": ("V1,V2,...",)}


def _numbers(texts, what):
    out = []
    for text in texts:
        try:
            value = float(text)
        except ValueError:
            raise InputError(f"{what}: {text.strip()!r} is not a number") from None
        if not math.isfinite(value):
            raise InputError(f"{what}: {text.strip()!r} is not finite")
        out.append(value)
    return out


def parse_distribution(text, key="parameter"):
    """A distribution from its text form, e.g. ``"normal:20000:1500"``.

    Raises
    ------
    InputError
        An unknown distribution, the wrong number of arguments, a non-number or a bad
        value (``std <= 0``, ``lo >= hi``...), naming ``key`` and the expected form.
    """
    if not isinstance(text, str):
        raise InputError(f"distribution of {key} must be text DIST:ARGS, got {text!r:.60}")
    name, _, rest = text.strip().partition(":")
    name = name.strip().lower()
    if name not in DISTRIBUTIONS:
        raise InputError(f"unknown distribution {name!r} for {key}; valid: "
                         + ", ".join(f"{d}:{':'.join(a)}" for d, a in DISTRIBUTIONS.items()))
    form = f"{name}:{':'.join(DISTRIBUTIONS[name])}"
    what = f"distribution {text.strip()!r} of {key} (form {form})"
    if name == "values":
        items = [t for t in rest.split(",")]
        if not rest.strip() or any(not t.strip() for t in items):
            raise InputError(f"{what}: give one or more values separated by commas")
        return Values(tuple(_numbers(items, what)))
    args = rest.split(":") if rest else []
    if len(args) != 2:
        raise InputError(f"{what}: takes 2 numbers, got {len(args)}")
    a, b = _numbers(args, what)
    if name == "normal":
        if b <= 0:
            raise InputError(f"{what}: STD must be > 0, got {b:g}")
        return Normal(a, b)
    if name == "uniform":
        if not a < b:
            raise InputError(f"{what}: LO must be < HI, got {a:g} and {b:g}")
        return Uniform(a, b)
    if a <= 0 or b <= 0:
        raise InputError(f"{what}: MEDIAN and SIGMA_LN must be > 0, got {a:g} and {b:g}")
    return LogNormal(a, b)


def parse_vary(items):
    """``["k_sf=normal:2e4:1e3", ...]`` as ``{key: distribution}`` (keys not yet checked)."""
    out = {}
    for item in items:
        key, sep, spec = str(item).partition("=")
        key = key.strip()
        if not sep or not key:
            raise InputError(f"--vary takes KEY=DIST:ARGS (e.g. k_sf=normal:20000:1500), got "
                             f"{item!r}")
        if key in out:
            raise InputError(f"parameter {key} is varied twice (--vary {key}=...)")
        out[key] = parse_distribution(spec, key)
    return out


def check_vary(model, vary):
    """``vary`` (key -> distribution or text) checked against ``model``'s parameters.

    Raises
    ------
    ParameterError
        An unknown key (the valid keys listed), or a distribution none of whose values is
        inside the parameter's range.
    InputError
        Not a mapping, empty, or a bad distribution.
    """
    if not isinstance(vary, Mapping) or not vary:
        raise InputError("vary must be a non-empty mapping {parameter key: distribution}, got "
                         f"{vary!r:.60}")
    out = {}
    for key, dist in vary.items():
        if key not in model.schema:
            raise ParameterError(f"unknown {model.name} parameter {key!r} to vary; valid: "
                                 f"{', '.join(model.schema)}")
        if isinstance(dist, str):
            dist = parse_distribution(dist, key)
        if not isinstance(dist, (Normal, Uniform, LogNormal, Values)):
            raise InputError(f"distribution of {key} must be Normal, Uniform, LogNormal, "
                             f"Values or text DIST:ARGS, got {dist!r:.60}")
        spec = model.schema[key]
        lo, hi = dist.support()
        if (spec.rule == "positive" and hi <= 0) or (spec.rule == "nonnegative" and hi < 0):
            bound = "> 0" if spec.rule == "positive" else ">= 0"
            raise ParameterError(f"{spec.description} {key} must be {bound} [{spec.unit}], but "
                                 f"{dist} gives no such value (its largest is {hi:g})")
        out[key] = dist
    return out
