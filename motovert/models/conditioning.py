"""When a parameter set is too extreme for double precision: the rule, and the culprit.

A parameter set can pass every range check (all masses and stiffnesses > 0,
finite) and still be physically absurd: a front fork of ``k_sf = 1e300`` N/m or
a wheel of ``m_uf = 1e-300`` kg.  Evaluated in double precision such a set gives
no error but garbage: 150-digit frequencies, damping ratios of -5e64, poles at
exactly zero.  :func:`check_well_posed` refuses those sets before any analysis
prints a number, by two rules applied to the numeric linear model
``M q'' + C q' + K q = ...``:

1. **Time-scale spread.**  The rates of the model are the moduli ``|lambda|``
   [rad/s] of the eigenvalues of its first-order state matrix
   ``[[0, I], [-M^-1 K, -M^-1 C]]`` (undamped: the natural frequencies; an
   overdamped pair: its fast and slow real roots).  Their spread
   ``rho = max|lambda| / min|lambda|`` must not exceed :data:`MAX_RATE_SPREAD`
   = 1e6.  Why 1e6: an eigenvalue solver is backward stable, so the squared
   rates ``omega^2`` of ``M^-1 K`` come with absolute errors of about
   ``eps * max(omega^2)`` (``eps`` = 2.2e-16); the slowest mode then has a
   relative error of about ``eps * rho^2`` = 2.2e-4 at ``rho`` = 1e6 (four
   significant digits left), and 100 % at ``rho`` = 1e8.  A vehicle spans two to
   three decades (bounce near 1 Hz, wheel hop near 10-20 Hz, a stiff tyre mode
   near 100 Hz), so the bound leaves three decades of room for parameter studies
   (a spring a thousand times stiffer than real) and still refuses what double
   precision cannot resolve.  A rate of (nearly) zero, a load carried by almost
   no stiffness, is the limit of this rule and is refused too.
2. **Magnitude.**  Every entry of ``M``, ``C``, ``K``, the input maps, the static
   sag and the static forces must be finite with ``|entry| <=`` :data:`MAX_ENTRY`
   = 1e150.  Random-road analyses
   square responses (PSDs, variances), so every quantity they square must have a
   representable square: ``(1e150)^2 = 1e300 < 1.8e308``, the largest float.

The culprit is named by the ratio of every parameter to the model's default set:
the parameter farthest from it in decades (``|log10(value / default)|``) is the
one reported, with its value, unit and meaning.
"""

import math

import numpy as np

from motovert.errors import ParameterError

__all__ = ["MAX_RATE_SPREAD", "MAX_ENTRY", "rate_spread", "check_well_posed",
           "most_extreme_parameter"]

#: Largest ratio of the fastest to the slowest rate ``|lambda|`` [rad/s] of a model (see above).
MAX_RATE_SPREAD = 1e6
#: Largest magnitude of an entry of M, C, K and the input maps (its square stays a float).
MAX_ENTRY = 1e150


def rate_spread(M, C, K):
    """Rates and their spread of ``M q'' + C q' + K q`` for one set or a batch.

    Parameters
    ----------
    M, C, K : ndarray, shape (..., n, n)
        Mass [kg, kg m^2], damping [N s/m] and stiffness [N/m] matrices.

    Returns
    -------
    (lo, hi) : ndarray, ndarray, shape (...)
        Smallest and largest rate ``|lambda|`` [rad/s]; NaN where the state matrix
        cannot be formed or decomposed (a singular or non-finite M).
    """
    M, C, K = np.broadcast_arrays(*(np.asarray(X, dtype=float) for X in (M, C, K)))
    n = M.shape[-1]
    batch = M.shape[:-2]
    if n == 0:
        return np.zeros(batch), np.zeros(batch)
    with np.errstate(all="ignore"):  # overflow becomes inf/nan, reported as NaN below
        ok = np.all(np.isfinite(M) & np.isfinite(C) & np.isfinite(K), axis=(-2, -1))
        eye = np.broadcast_to(np.eye(n), M.shape)
        # Items that cannot be formed are swapped for a harmless identity system first.
        M = np.where(ok[..., None, None], M, eye)
        C = np.where(ok[..., None, None], C, 0.0)
        K = np.where(ok[..., None, None], K, eye)
        try:
            rates = _rates(M, C, K)
        except np.linalg.LinAlgError:  # one singular item spoils the stack: go one by one
            rates = np.full(batch + (2 * n,), np.nan)
            for index in np.ndindex(batch):
                try:
                    rates[index] = _rates(M[index], C[index], K[index])
                except np.linalg.LinAlgError:
                    ok[index] = False
        lo, hi = rates.min(axis=-1), rates.max(axis=-1)
    lo, hi = np.where(ok, lo, np.nan), np.where(ok, hi, np.nan)
    return lo, hi


def _rates(M, C, K):
    """|eigenvalues| [rad/s] of the first-order state matrix, stacked over leading axes."""
    n = M.shape[-1]
    minv = np.linalg.inv(M)
    top = np.broadcast_to(np.concatenate([np.zeros((n, n)), np.eye(n)], axis=-1),
                          M.shape[:-2] + (n, 2 * n))
    bottom = np.concatenate([-minv @ K, -minv @ C], axis=-1)
    A = np.concatenate([top, bottom], axis=-2)
    A = np.where(np.isfinite(A), A, np.nan)
    if not np.all(np.isfinite(A)):
        bad = ~np.all(np.isfinite(A), axis=(-2, -1))
        A = np.where(bad[..., None, None], 0.0, A)
        rates = np.abs(np.linalg.eigvals(A))
        rates[bad] = np.nan
        return rates
    return np.abs(np.linalg.eigvals(A))


def _certified(M, C, K):
    """Where the rate spread is provably <= MAX_RATE_SPREAD / 2, without eigenvalues.

    Every eigenvalue of the state matrix ``A = [[0, I], [-M^-1 K, -M^-1 C]]`` has
    ``|lambda| <= ||A||`` and ``1 / |lambda| <= ||A^-1||`` in any induced norm, and
    ``A^-1 = [[-K^-1 C, -K^-1 M], [I, 0]]``; so the spread ``max|lambda| / min|lambda|``
    is at most ``||A||_inf ||A^-1||_inf``.  Where that bound is below half the limit
    (the factor 2 covers rounding in the inverses, which must also pass a residual
    check) the set is accepted as the eigenvalues would accept it; elsewhere the
    eigenvalues decide.  For 10^5 sets this is about 15 times cheaper than eigvals.
    """
    n = M.shape[-1]
    batch = M.shape[:-2]
    if n == 0:
        return np.zeros(batch, dtype=bool)
    with np.errstate(all="ignore"):
        finite = np.all(np.isfinite(M) & np.isfinite(C) & np.isfinite(K), axis=(-2, -1))
        eye = np.eye(n)
        safe = finite[..., None, None]
        M, C, K = np.where(safe, M, eye), np.where(safe, C, 0.0), np.where(safe, K, eye)
        try:
            minv, kinv = np.linalg.inv(M), np.linalg.inv(K)
        except np.linalg.LinAlgError:  # a singular item: let the eigenvalues decide all
            return np.zeros(batch, dtype=bool)

        def rows(X):
            return np.abs(X).sum(axis=-1)

        def exact(X, Xinv):
            return np.max(np.abs(X @ Xinv - eye), axis=(-2, -1)) <= 1e-8

        norm_a = np.maximum(1.0, np.max(rows(minv @ K) + rows(minv @ C), axis=-1))
        norm_ainv = np.maximum(1.0, np.max(rows(kinv @ C) + rows(kinv @ M), axis=-1))
        bound = norm_a * norm_ainv
        return finite & exact(M, minv) & exact(K, kinv) & (bound <= MAX_RATE_SPREAD / 2)


def _first_bad(mask):
    """Index (a tuple) of the first True in ``mask`` (shape ``()`` gives ``()``)."""
    return tuple(int(i) for i in np.unravel_index(int(np.argmax(mask)), mask.shape))


def most_extreme_parameter(values, reference, schema=None):
    """``"; the most extreme value is k_sf = 1e+300 [N/m] (...), 5e+295 times the default
    20000"`` for the parameter farthest in decades from ``reference``, or ``""``."""
    return _culprit(values, reference, schema, ())


def _culprit(values, reference, schema, index):
    """``"k_sf = 1e+300 [N/m] (front suspension stiffness), 1e+295 times ..."`` or ''."""
    best, best_key, best_value = -1.0, None, None
    for key, value in values.items():
        ref = reference.get(key)
        arr = np.asarray(value, dtype=float)
        v = float(arr[index] if arr.ndim else arr)
        if ref is None or ref <= 0 or v <= 0 or not math.isfinite(v):
            continue
        decades = abs(math.log10(v) - math.log10(ref))
        if decades > best:
            best, best_key, best_value = decades, key, v
    if best_key is None:
        return ""
    spec = schema.get(best_key) if schema is not None else None
    unit = f" [{spec.unit}]" if spec is not None else ""
    meaning = f" ({spec.description})" if spec is not None else ""
    return (f"; the most extreme value is {best_key} = {best_value:.6g}{unit}{meaning}, "
            f"{best_value / reference[best_key]:.3g} times the default "
            f"{reference[best_key]:.6g}")


def check_well_posed(numeric, *, what="the parameter set", values=None, reference=None,
                     schema=None):
    """Raise :class:`ParameterError` if a numeric model breaks the rules of this module.

    Parameters
    ----------
    numeric : NumericModel
        From :meth:`motovert.graph.LinearModel.evaluate` (one set or a batch).
    what : str, optional
        The set's name for messages, e.g. ``"motorcycle parameter set 'sport'"``.
    values : mapping of str -> float or ndarray, optional
        The parameter values used, to name the culprit.
    reference : mapping of str -> float, optional
        The model's default values, to which ``values`` are compared.
    schema : mapping of str -> Spec, optional
        Units and meanings of the parameters, for the message.

    Raises
    ------
    ParameterError
        Naming the rule broken, the numbers and (given ``values`` and
        ``reference``) the parameter farthest from its default.
    """
    values, reference = values or {}, reference or {}
    batch = np.shape(numeric.M)[:-2]
    arrays = [numeric.M, numeric.C, numeric.K, numeric.E_road, numeric.E_road_vel,
              numeric.E_force, np.asarray(numeric.q_eq)[..., None]]
    arrays += [np.broadcast_to(np.asarray(f, dtype=float), batch)[..., None, None]
               for f in numeric.static_forces.values()]
    too_big = np.zeros(batch, dtype=bool)
    for X in arrays:
        X = np.asarray(X, dtype=float)
        if X.size:
            with np.errstate(invalid="ignore"):
                worst = np.max(np.abs(np.nan_to_num(X, nan=np.inf)), axis=(-2, -1))
            too_big |= np.broadcast_to(~(worst <= MAX_ENTRY), batch)
    if np.any(too_big):
        index = _first_bad(too_big)
        raise ParameterError(
            f"{what} is too extreme for double precision: an entry of the mass, damping, "
            f"stiffness or input matrices or a static force exceeds {MAX_ENTRY:.0e} in "
            "magnitude (or overflows), so squared responses would overflow"
            + _culprit(values, reference, schema, index))
    M, C, K = np.broadcast_arrays(*(np.asarray(X, dtype=float)
                                    for X in (numeric.M, numeric.C, numeric.K)))
    todo = ~_certified(M, C, K)  # the eigenvalues only where the bound cannot decide
    lo, hi = np.full(batch, np.nan), np.full(batch, np.nan)
    if np.any(todo):
        lo[todo], hi[todo] = rate_spread(M[todo], C[todo], K[todo])
    with np.errstate(divide="ignore", invalid="ignore"):
        spread = hi / lo
    bad = todo & ~(spread <= MAX_RATE_SPREAD)
    if np.any(bad):
        index = _first_bad(bad)
        low, high = float(lo[index]), float(hi[index])
        if not (math.isfinite(low) and math.isfinite(high)):
            detail = "its state matrix [[0, I], [-M^-1 K, -M^-1 C]] overflows"
        elif low == 0:
            detail = (f"its rates |lambda| span 0 to {high:.3g} rad/s (a rate that is zero in "
                      "double precision)")
        else:
            detail = (f"its rates |lambda| span {low:.3g} to {high:.3g} rad/s, a ratio of "
                      f"{high / low:.3g}")
        raise ParameterError(
            f"{what} is too extreme for double precision: {detail}, more than the "
            f"{MAX_RATE_SPREAD:.0e} whose modes double precision resolves (see "
            "motovert.models.conditioning)" + _culprit(values, reference, schema, index))
