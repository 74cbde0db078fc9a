"""Reproducible samples of a study: Monte Carlo streams and designs of experiments.

A study draws ``u`` in (0, 1)^d, one row per sample and one column per varied parameter,
and maps each column through its distribution's ``ppf``.  Any chunk ``[start, stop)`` of
the n rows can be drawn on its own, on any worker, and gives the same numbers as the whole:

* ``"random"`` (Monte Carlo): the rows are cut into fixed blocks of :data:`BLOCK` samples;
  block b draws from its own stream, ``numpy.random.SeedSequence(seed, spawn_key=(b,))``
  (the b-th child of the seed's sequence: independent, reproducible streams).  A chunk
  draws the blocks it overlaps, so neither the chunk size nor the number of workers
  changes a sample.
* ``"sobol"``: a scrambled Sobol' sequence (:class:`scipy.stats.qmc.Sobol`, scrambled
  from the seed); a chunk fast-forwards to its first point.  Its balance properties hold
  for n a power of two.
* ``"lhs"``: a Latin hypercube (:class:`scipy.stats.qmc.LatinHypercube`) is a design of
  all n points at once (each column a permutation of n strata), so it is drawn whole
  (n x d numbers) and handed out in chunks.
"""

import warnings

import numpy as np

from motovert._validate import check_choice, check_count
from motovert.errors import InputError

__all__ = ["METHODS", "BLOCK", "check_seed", "new_seed", "uniform_design", "uniform_chunk"]

#: Sampling methods.
METHODS = ("random", "lhs", "sobol")
#: Samples per random stream: small enough that a chunk draws little beyond its rows.
BLOCK = 1024
# Seeds are non-negative integers below 2^128 (SeedSequence entropy of four 32-bit words).
_SEED_LIMIT = 2**128


def check_seed(seed):
    """``seed`` as an int in [0, 2^128), or InputError."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not (
            0 <= seed < _SEED_LIMIT):
        raise InputError(f"seed must be a whole number in [0, 2^128), got {seed!r:.60}")
    return int(seed)


def new_seed():
    """A fresh seed from the operating system's entropy (reported, so a run can be redone)."""
    return int(np.random.SeedSequence().entropy)


def _qmc_rng(seed):
    return np.random.default_rng(np.random.SeedSequence(seed))


def uniform_design(method, n, d, seed):
    """The whole ``u`` (n, d) of a Latin hypercube, or None for methods drawn by chunk."""
    method = check_choice(method, "sampling method", METHODS)
    check_count(n, "samples", 1)
    if method != "lhs":
        return None
    from scipy.stats import qmc

    return qmc.LatinHypercube(d, seed=_qmc_rng(seed)).random(n)


def uniform_chunk(method, d, seed, start, stop, design=None):
    """Rows ``start:stop`` of the study's ``u`` (stop - start, d), in (0, 1)."""
    if stop <= start:
        raise InputError(f"empty sample chunk [{start}, {stop})")
    if method == "lhs":
        if design is None:
            raise InputError("a Latin hypercube chunk needs the whole design (uniform_design)")
        return _open(np.asarray(design[start:stop]))
    if method == "sobol":
        from scipy.stats import qmc

        engine = qmc.Sobol(d, scramble=True, seed=_qmc_rng(seed))
        if start:  # (scipy refuses a fast-forward by 0)
            engine.fast_forward(start)
        with warnings.catch_warnings():
            # scipy warns when a draw is not a power of two from the start: a chunk of the
            # sequence is by design, and the whole study keeps the balance if n is one
            warnings.filterwarnings("ignore", message=".*balance properties.*")
            u = engine.random(stop - start)
        return _open(u)
    first, last = start // BLOCK, (stop - 1) // BLOCK
    blocks = [np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(b,))).random(
        (BLOCK, d)) for b in range(first, last + 1)]
    return _open(np.concatenate(blocks)[start - first * BLOCK: stop - first * BLOCK])


def _open(u):
    """``u`` inside the open interval (0, 1): a draw of exactly 0 (possible for all three
    methods) would become -inf through a normal's ppf."""
    return np.clip(u, np.finfo(float).tiny, 1 - np.finfo(float).epsneg)
