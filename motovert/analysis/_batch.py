"""Many parameter sets of one model: the samples checked, chunked and evaluated row by row.

The batched analyses (:mod:`motovert.analysis.modal_batch`, :mod:`motovert.analysis.ride_batch`)
take ``samples``, a mapping of parameter keys to 1-D arrays of one length n; the other keys
come from a base parameter set.  A sample that is not physical (a negative mass drawn from a
wide normal distribution, a set too extreme for double precision) must not stop the other
n - 1: it is marked invalid with a failure code and its row is computed with the base set's
values, so that the batched linear algebra of the chunk never sees it, and reported as NaN.

The rules are the one-set rules: the parameter's own range (:class:`Spec` rule, finite), the
entry-magnitude bound :data:`~motovert.models.conditioning.MAX_ENTRY` and the rate-spread bound
:data:`~motovert.models.conditioning.MAX_RATE_SPREAD` of
:func:`~motovert.models.conditioning.check_well_posed` (which the one-set analyses raise on).
"""

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from motovert._validate import check_count
from motovert.errors import ConvergenceError, InputError, ParameterError
from motovert.models.conditioning import MAX_ENTRY, MAX_RATE_SPREAD

__all__ = ["FAILURES", "Samples", "check_samples", "chunk_bounds", "evaluate_chunk",
           "mark_rate_spread", "DEFAULT_CHUNK_SIZE"]

#: Failure codes of a row (index into this tuple); 0 is a valid row.
FAILURES = ("", "parameter out of its range", "too extreme for double precision",
            "no result (the computation did not converge)",
            "an unstable or undamped mode (no finite RMS)")

#: Rows evaluated together: 8192 sets of a four-coordinate model take ~8 MB of matrices
#: and eigenvectors, large enough that numpy's per-call overhead is negligible and small
#: enough to stay nearer the cache (the modes of 10^5 sets took 9 % less CPU than in
#: chunks of 20 000).
DEFAULT_CHUNK_SIZE = 8192


@dataclass(frozen=True)
class Samples:
    """Checked samples: the base set, the varied keys and their arrays (n,)."""

    pset: object
    base: dict
    arrays: dict
    n: int


def check_samples(model, params, samples):
    """Check ``samples`` against the model before any work: keys, shapes, numbers.

    Raises
    ------
    ParameterError
        An unknown key (the valid keys listed), or values that are not numbers.
    InputError
        Not a mapping, no keys, arrays not 1-D or of different lengths, or empty.
    """
    pset = model.params(params)
    if not isinstance(samples, Mapping) or not samples:
        raise InputError("samples must be a non-empty mapping {parameter key: 1-D array}, got "
                         f"{type(samples).__name__} {samples!r:.60}")
    arrays, n = {}, None
    for key, value in samples.items():
        spec, arr = model.parameter_array(key, value, kind="numbers", prefix="samples of ")
        if arr.ndim != 1 or (n is not None and arr.size != n):
            raise InputError(f"samples of {key} must be a 1-D array of the same length as the "
                             f"others ({n if n is not None else 'n'}), got shape {arr.shape}")
        n = arr.size
        arrays[key] = arr
    if n == 0:
        raise InputError("samples are empty: give at least one value per key")
    return Samples(pset, model.values(pset), arrays, n)


def chunk_bounds(n, chunk_size):
    """``[(start, stop), ...]`` covering range(n) in chunks of ``chunk_size`` rows."""
    size = check_count(DEFAULT_CHUNK_SIZE if chunk_size is None else chunk_size,
                       "chunk_size", 1)
    return [(start, min(start + size, n)) for start in range(0, n, size)]


def _in_range(model, key, arr):
    """Rows whose value of ``key`` is finite and inside its spec's rule."""
    rule = model.schema[key].rule
    with np.errstate(invalid="ignore"):
        inside = {"positive": arr > 0, "nonnegative": arr >= 0,
                  "real": np.ones(arr.shape, bool)}[rule]
    return np.isfinite(arr) & inside


def _entries_bounded(numeric):
    """Rows whose matrices, sag and static forces are finite and within MAX_ENTRY."""
    batch = numeric.M.shape[:-2]
    ok = np.ones(batch, bool)
    parts = [numeric.M, numeric.C, numeric.K, numeric.E_road, numeric.E_road_vel,
             numeric.E_force, np.asarray(numeric.q_eq)[..., None]]
    parts += [np.broadcast_to(np.asarray(f, float), batch)[..., None, None]
              for f in numeric.static_forces.values()]
    for X in parts:
        X = np.broadcast_to(np.asarray(X, float), batch + np.shape(X)[-2:])
        if X.shape[-1] * X.shape[-2]:
            with np.errstate(invalid="ignore"):
                ok &= np.all(np.abs(X) <= MAX_ENTRY, axis=(-2, -1))
    return ok


def _mark_whole_set_failures(model, base, chunk, code):
    """Code 1 for the valid rows the schema's whole-set check refuses (a geometry that
    makes no vehicle), as the one-set analyses refuse that set."""
    rows = np.flatnonzero(code == 0)
    if model.schema.check is None or not rows.size:
        return
    fixed = {k: v for k, v in base.items() if k not in chunk}
    for failed, _ in model.schema.failures(fixed, {k: a[rows] for k, a in chunk.items()}):
        code[rows[failed]] = 1


def _evaluate(model, values):
    with np.errstate(over="ignore", invalid="ignore"):  # overflow is caught per row below
        return model.linear.evaluate(values)


def evaluate_chunk(model, samples, start, stop):
    """Numeric model of rows ``start:stop`` and their failure codes (0 valid).

    Invalid rows carry the base set's matrices, so every row of the result can be handed to
    batched linear algebra.  Returns ``(numeric, code)``.
    """
    m = stop - start
    code = np.zeros(m, np.int8)
    chunk = {k: a[start:stop] for k, a in samples.arrays.items()}
    for key, arr in chunk.items():
        code[~_in_range(model, key, arr)] = 1
    _mark_whole_set_failures(model, samples.base, chunk, code)
    values = dict(samples.base)
    values.update({k: np.where(code == 0, a, samples.base[k]) for k, a in chunk.items()})
    try:
        numeric = _evaluate(model, values)
    except (ParameterError, ConvergenceError):
        # a derived check (a mass built of two keys) or the static equilibrium of an
        # unbalanced graph failed for some row: find the rows one by one, then retry
        for i in np.flatnonzero(code == 0):
            try:
                _evaluate(model, {k: (v[i] if np.ndim(v) else v) for k, v in values.items()})
            except ParameterError:
                code[i] = 1
            except ConvergenceError:
                code[i] = 3
        values.update({k: np.where(code == 0, chunk[k], samples.base[k]) for k in chunk})
        numeric = _evaluate(model, values)
    bounded = _entries_bounded(numeric)
    code[(code == 0) & ~bounded] = 2
    if not bounded.all():
        values.update({k: np.where(code == 0, chunk[k], samples.base[k]) for k in chunk})
        numeric = _evaluate(model, values)
    return numeric, code


def mark_rate_spread(code, rates):
    """Mark rows (code 2) whose rates |lambda| [rad/s] (m, 2n) spread beyond MAX_RATE_SPREAD."""
    with np.errstate(divide="ignore", invalid="ignore"):
        spread = rates.max(axis=-1) / rates.min(axis=-1)
    code[(code == 0) & ~(spread <= MAX_RATE_SPREAD)] = 2
    return code
