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


#: Sets per chunk of the certificate: its ~100 element-wise operations then run on arrays
#: that stay in the processor's cache (a measured 1.5-2x over whole-batch arrays).
_CHUNK = 4096


def _certified(M, C, K):
    """Where the rate spread is provably <= MAX_RATE_SPREAD / 2, without eigenvalues.

    Proof.  Let ``(lambda, x)`` be an eigenpair of ``(lambda^2 M + lambda C + K) x = 0``
    (the eigenvalues of the state matrix are exactly these).  With M, C, K real symmetric
    (checked), ``m = x^H M x > 0``, ``c = x^H C x`` and ``k = x^H K x`` are real and
    ``m lambda^2 + c lambda + k = 0``.  Write ``L_M L_M^T = M`` and ``L_K L_K^T = K``
    (Cholesky; both must succeed, so M and K are positive definite, k > 0) and
    ``V = L_M^-1 L_K``, ``W = L_K^-1 L_M = V^-1``, ``Z = L_M^-1 C L_M^-T``.  The Rayleigh
    quotients obey ``|c| / m <= ||Z||_2 =: beta``, ``k / m <= ||V||_2^2 =: w_max^2`` and
    ``m / k <= ||W||_2^2 =: s^2`` (``L_M^-1 K L_M^-T = V V^T``, ``L_K^-1 M L_K^-T = W W^T``).

    * Upper: if ``|lambda| > |c|/m + sqrt(k/m)`` then ``m |lambda|^2 > |c| |lambda| + k``,
      contradicting ``m lambda^2 = -(c lambda + k)``; so ``|lambda| <= beta + w_max``.
    * Lower: ``k > 0`` gives ``lambda != 0``, and ``mu = 1 / lambda`` solves
      ``k mu^2 + c mu + m = 0``; the same argument gives ``|mu| <= |c|/k + sqrt(m/k)
      = (|c|/m)(m/k) + sqrt(m/k) <= beta s^2 + s``.

    Hence ``spread <= (beta + w_max)(beta s^2 + s)``, computed with the cheap upper bounds
    ``||X||_2 <= ||X||_F`` and ``||Z||_2 <= sqrt(||Z||_1 ||Z||_inf)``, which only enlarge
    it.  Rounding: Cholesky and triangular solves are backward stable (Higham, *Accuracy
    and Stability of Numerical Algorithms*, Thms 10.3 and 8.5), so the computed bound is
    that of matrices perturbed by a few ``n eps`` relative to the factors; the residual
    ``||W V - I||_max <= 1e-8`` is checked a posteriori (V and W are computed
    independently and must be inverses), and the factor 2 on the limit leaves room for
    the remaining rounding (the Frobenius norms alone already exceed the spectral norms
    they bound by up to sqrt(n)).  Where this does not certify a set, the eigenvalues
    decide.  Everything is a few hundred element-wise operations on contiguous arrays
    of the batch (the matrices laid out batch last), no LAPACK call per set: for 10^5
    sets of the 4-DOF motorcycle about 1/20 of numpy's ``eigvals`` of the state matrices.
    """
    n = M.shape[-1]
    batch = M.shape[:-2]
    if n == 0:
        return np.zeros(batch, dtype=bool)
    M, C, K = (np.asarray(X, dtype=float).reshape(-1, n, n) for X in (M, C, K))
    ok = np.empty(len(M), dtype=bool)
    for start in range(0, len(M), _CHUNK):
        part = slice(start, start + _CHUNK)
        ok[part] = _certified_chunk(M[part], C[part], K[part])
    return ok.reshape(batch)


def _certified_chunk(M, C, K):
    """:func:`_certified` of a stack (N, n, n)."""
    n = M.shape[-1]
    with np.errstate(all="ignore"):  # overflow and NaN end as "not certified"
        entries = [_entries(X) for X in (M, C, K)]
        ok = _symmetric(entries[0]) & _symmetric(entries[1]) & _symmetric(entries[2])
        M, C, K = entries
        L_M, ok_m = _cholesky(M)
        L_K, ok_k = _cholesky(K)
        V = _solve_lower(L_M, L_K, triangular=True)
        W = _solve_lower(L_K, L_M, triangular=True)
        Z = _solve_lower(L_M, _transpose(_solve_lower(L_M, C)))
        residual = 0.0
        for i in range(n):
            for j in range(i + 1):  # W V is lower triangular
                entry = _dot([(W[i][k], V[k][j]) for k in range(j, i + 1)])
                entry = 0.0 if entry is None else entry
                residual = np.maximum(residual, np.abs(entry - (i == j)))
        row = [sum(np.abs(z) for z in Z[i] if z is not None) for i in range(n)]
        col = [sum(np.abs(Z[i][j]) for i in range(n) if Z[i][j] is not None) for j in range(n)]
        beta = np.sqrt(_max(row) * _max(col))
        w_max, s = (np.sqrt(sum(x * x for r in X for x in r if x is not None)) for X in (V, W))
        bound = (beta + w_max) * (beta * s * s + s)
        ok = ok & ok_m & ok_k & (residual <= 1e-8) & (bound <= MAX_RATE_SPREAD / 2)
    return ok


# The certificate's linear algebra on "entry lists": X[i][j] is the array of entry (i, j)
# over all sets (contiguous), or None where it is zero in every set, so the loops stream
# through memory and skip the structural zeros (a diagonal mass matrix costs n roots).


def _entries(X):
    """A stack (..., n, n) as entry lists (each non-zero entry gathered into one contiguous
    array: cheaper than transposing the whole stack)."""
    n = X.shape[-1]
    flat = np.asarray(X, dtype=float).reshape(-1, n, n)
    nonzero = np.any(flat != 0, axis=0)
    return [[np.ascontiguousarray(flat[:, i, j]) if nonzero[i, j] else None for j in range(n)]
            for i in range(n)]


def _symmetric(X):
    """Where the matrix of entry lists ``X`` is exactly symmetric (True, or per set)."""
    ok = True
    for i in range(len(X)):
        for j in range(i):
            a, b = X[i][j], X[j][i]
            if (a is None) != (b is None):
                ok = ok & ((0.0 if a is None else a) == (0.0 if b is None else b))
            elif a is not None and not np.array_equal(a, b):
                ok = ok & (a == b)
    return ok


def _transpose(X):
    return [list(r) for r in zip(*X, strict=True)]


def _dot(pairs):
    """``sum(a * b)`` over the pairs with neither factor None (None if no term remains)."""
    total = None
    for a, b in pairs:
        if a is not None and b is not None:
            total = a * b if total is None else total + a * b
    return total


def _max(arrays):
    """Element-wise maximum of arrays and zeros (a row of structural zeros sums to 0)."""
    out = 0.0
    for a in arrays:
        out = np.maximum(out, a)
    return out


def _cholesky(A):
    """Lower Cholesky factors of entry lists, and where every pivot was positive (False for
    an indefinite, singular or non-finite matrix)."""
    n = len(A)
    L = [[None] * n for _ in range(n)]
    ok = True
    for j in range(n):
        square = _dot([(L[j][k], L[j][k]) for k in range(j)])
        pivot = A[j][j] if square is None else (0.0 if A[j][j] is None else A[j][j]) - square
        if pivot is None:
            return L, False
        ok = ok & (pivot > 0)
        root = np.sqrt(np.where(pivot > 0, pivot, 1.0))
        L[j][j], reciprocal = root, 1.0 / root
        for i in range(j + 1, n):
            L[i][j] = _minus_over(A[i][j], _dot([(L[i][k], L[j][k]) for k in range(j)]),
                                  reciprocal)
    return L, ok


def _minus_over(b, subtract, reciprocal):
    """``(b - subtract) * reciprocal`` with None for a zero ``b`` or ``subtract``."""
    if subtract is None:
        return None if b is None else b * reciprocal
    return ((0.0 if b is None else b) - subtract) * reciprocal


def _solve_lower(L, B, *, triangular=False):
    """``L^-1 B`` by forward substitution on entry lists; ``triangular`` for a lower
    triangular ``B`` (the result is lower triangular too: its zeros are skipped)."""
    n = len(L)
    reciprocal = [1.0 / L[i][i] for i in range(n)]
    Y = [[None] * len(B[0]) for _ in range(n)]
    for col in range(len(B[0])):
        start = col if triangular else 0
        for i in range(start, n):
            Y[i][col] = _minus_over(B[i][col], _dot([(L[i][k], Y[k][col])
                                                     for k in range(start, i)]), reciprocal[i])
    return Y


def _first_bad(mask):
    """Index (a tuple) of the first True in ``mask`` (shape ``()`` gives ``()``)."""
    return tuple(int(i) for i in np.unravel_index(int(np.argmax(mask)), mask.shape))


#: Decades from its default beyond which a parameter is named as the likely culprit; a set
#: whose parameters all lie nearer (e.g. the defaults themselves with g = 1e308) is extreme
#: through an expression of the model, and naming ``m_s = 155`` would mislead.
CULPRIT_DECADES = 3
#: Decades from 1 (in SI units) of a value no vehicle has (1e30 kg, 1e-30 N/m): named even
#: when it is its own default (a graph file's only set).
ABSURD_DECADES = 30


def most_extreme_parameter(values, reference, schema=None):
    """``"; the most extreme value is k_sf = 1e+300 [N/m] (...), 5e+295 times the default
    20000"`` for the parameter farthest in decades from ``reference``, or ``""``."""
    return _culprit(values, reference, schema, ())


def _culprit(values, reference, schema, index):
    """``"k_sf = 1e+300 [N/m] (front suspension stiffness), 1e+295 times ..."`` or ''."""
    def from_default(key, v):
        ref = reference.get(key)
        if ref is None or ref <= 0 or v <= 0:
            return None
        return abs(math.log10(v) - math.log10(ref))

    best, best_key, best_value = _farthest(values, index, from_default)
    if best_key is None:
        return ""
    if best < CULPRIT_DECADES:  # near the defaults (or the defaults themselves)
        return _absurd_in_si(values, schema, index)
    return (f"; the most extreme value is {_named(best_key, best_value, schema)}, "
            f"{best_value / reference[best_key]:.3g} times the default "
            f"{reference[best_key]:.6g}")


def _farthest(values, index, decades):
    """``(decades, key, value)`` of the finite value (at ``index`` of a batch) that
    ``decades(key, value)`` puts farthest; ``(-1.0, None, None)`` if it skips them all
    (returns None)."""
    best = (-1.0, None, None)
    for key, value in values.items():
        arr = np.asarray(value, dtype=float)
        v = float(arr[index] if arr.ndim else arr)
        d = decades(key, v) if math.isfinite(v) else None
        if d is not None and d > best[0]:
            best = (d, key, v)
    return best


def _named(key, value, schema):
    spec = schema.get(key) if schema is not None else None
    unit = f" [{spec.unit}]" if spec is not None else ""
    meaning = f" ({spec.description})" if spec is not None else ""
    return f"{key} = {value:.6g}{unit}{meaning}"


def _absurd_in_si(values, schema, index):
    """The parameter farthest from 1 in SI if beyond ABSURD_DECADES (a default set that is
    itself extreme), else the model's expressions: a parameter near its default is no
    culprit (g = 1e308 made ``m_s = 155`` the "most extreme value")."""
    far, key, far_value = _farthest(
        values, index, lambda _, v: abs(math.log10(abs(v))) if v != 0 else None)
    if key is not None and far > ABSURD_DECADES:
        return f"; the most extreme value is {_named(key, far_value, schema)}"
    return (f"; every parameter is within {CULPRIT_DECADES} decades of its default and "
            f"{ABSURD_DECADES} of 1 in SI units, so an expression of the model (g, a force "
            "driver's value, a preload) makes it extreme")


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
        # the whole array first (two reductions, NaN propagates into them): only an array
        # with an offending entry is searched set by set
        if X.size and not (-MAX_ENTRY <= X.min() and X.max() <= MAX_ENTRY):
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
