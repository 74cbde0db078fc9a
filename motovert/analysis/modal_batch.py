"""Modes of many parameter sets at once: :func:`modal_batch`.

Row i is :func:`motovert.modal.modal_analysis` of set i, computed for a whole chunk of sets
with stacked numpy linear algebra instead of a Python loop:

1. The matrices of every set from the model's vectorised numeric evaluation
   (:meth:`motovert.graph.LinearModel.evaluate`, lambdified once).
2. The undamped modes ``K phi = w^2 M phi`` by the same Cholesky reduction (for a diagonal
   M, the Cholesky factor is ``sqrt(diag M)``: no factorisation needed), and each mode's
   name from the kinetic-energy shares, as :func:`motovert.modal.energy_shares` and the
   naming rule of ``modal_analysis``.
3. The damped eigenvalues of the first-order state matrix, as the roots of
   ``det(lambda^2 I + lambda phi^T C phi + phi^T K phi)`` found from each undamped mode by
   :func:`~motovert.analysis.modal_roots.damped_roots` (Aberth-Newton steps on the
   characteristic polynomial, products of whole arrays) wherever they are proven complete
   and accurate; ``numpy.linalg.eigvals`` (no eigenvectors) for every other row (an
   overdamped mode, nearly repeated roots).  ``modal_analysis`` assigns them to the
   undamped modes by the modal projection ``|eta_j|^2 / sum |eta|^2`` of each eigenvector,
   ``eta = phi^T M v``; in modal
   coordinates ``v = phi x`` that is ``x`` itself, the null vector of the complex
   symmetric ``Q = lambda^2 I + lambda phi^T C phi + phi^T K phi``, whose adjugate is
   ``c x x^T``: the shares ``|x_j|^2 / sum |x|^2`` are Q's principal cofactors over their
   sum, products of whole arrays with no eigenvector (one step of inverse iteration where
   the cofactors are too small to trust).
   The assignment maximising the summed projection is the same permutation search.

One overdamped mode (two real roots) is paired as ``modal_analysis`` pairs them.  A set where
the fast path could differ from ``modal_analysis`` (several overdamped modes; two assignments
within :data:`_MARGIN` of each other; more than six modes)
goes through ``modal_analysis``'s own one-set algorithm.  A set that is not physical is
marked (``valid``, ``failure``) and its row is NaN; it does not stop the batch.
"""

from dataclasses import dataclass
from itertools import permutations

import numpy as np

from motovert.analysis._batch import (
    FAILURES,
    check_samples,
    chunk_bounds,
    evaluate_chunk,
    mark_rate_spread,
)
from motovert.analysis.modal_roots import damped_roots

__all__ = ["ModalBatch", "modal_batch"]

#: Two candidate assignments whose summed projections are closer than this are decided by
#: the one-set algorithm: the inverse-iteration projections agree with the eigenvector ones
#: to ~1e-8 (the shift below over the eigenvalue gap), far inside this margin.
_MARGIN = 1e-6
#: Relative shift of the inverse iteration, so the solve never meets an exactly singular
#: matrix; it perturbs the null vector by ~shift / gap, negligible against _MARGIN.
_SHIFT = 1e-10
#: Principal cofactors summing to less than this times ``|Q|_F^(n-1)`` are not trusted:
#: their round-off is a few eps times that scale (a Laplace expansion of n - 1 <= 5
#: rows), so above it the projections carry errors below ~1e-9, far inside _MARGIN.
_COFACTOR_FLOOR = 1e-6
#: Sets per block of the cofactor null vectors: the ~100 intermediate (block, n) arrays
#: stay in the cache (at 20 000 sets they took 4x longer than the arithmetic).
_BLOCK = 1024
#: Beyond this many modes the permutation search (n! candidates) is left to the one-set path.
_MAX_PERMUTED = 6

_FIELDS = ("undamped_frequency_hz", "natural_frequency_hz", "damped_frequency_hz",
           "damping_ratio")


@dataclass(frozen=True)
class ModalBatch:
    """Modes of n parameter sets, columns in ascending undamped frequency.

    Attributes
    ----------
    model, params : str
        The model and the base parameter set.
    coordinates : list of str
    undamped_frequency_hz, natural_frequency_hz, damped_frequency_hz : ndarray (n, n_modes)
        [Hz], as :class:`motovert.modal.Mode` (NaN for an invalid row).
    damping_ratio : ndarray (n, n_modes)
        [-].
    names : ndarray of str (n, n_modes)
        Each entry's mode name, as ``modal_analysis`` names it ("" for an invalid row).
    valid : ndarray of bool (n,)
    failure : ndarray of int8 (n,)
        0 for a valid row, else an index into :data:`FAILURES` (why it has no modes).
    """

    model: str
    params: str
    coordinates: list
    undamped_frequency_hz: np.ndarray
    natural_frequency_hz: np.ndarray
    damped_frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    names: np.ndarray
    valid: np.ndarray
    failure: np.ndarray

    FAILURES = FAILURES

    def __len__(self):
        return int(self.valid.size)

    def by_name(self, field="undamped_frequency_hz"):
        """``{mode name: (n,) array}`` of one field, NaN where a row has no mode of that name."""
        values = getattr(self, field)
        out = {}
        for name in sorted(set(np.unique(self.names)) - {""}):
            mask = self.names == name
            column = np.full(len(self), np.nan)
            rows, cols = np.nonzero(mask)
            column[rows] = values[rows, cols]
            out[str(name)] = column
        return out

    def failures(self):
        """``{reason: count}`` of the invalid rows."""
        codes, counts = np.unique(self.failure[self.failure > 0], return_counts=True)
        return {FAILURES[c]: int(k) for c, k in zip(codes, counts, strict=True)}

    def to_dict(self):
        return {"model": self.model, "params": self.params, "samples": len(self),
                "coordinates": list(self.coordinates), "failed": int((~self.valid).sum()),
                "failures": self.failures(),
                **{f: getattr(self, f).tolist() for f in _FIELDS},
                "names": self.names.tolist(), "valid": self.valid.tolist()}


def modal_batch(model, params=None, *, samples, chunk_size=None):
    """Undamped and damped modes of many parameter sets: row i is ``modal_analysis`` of set i.

    Parameters
    ----------
    model : VehicleModel or str
    params : str, path, mapping or ParameterSet, optional
        The base set: the values of the keys ``samples`` does not vary.
    samples : mapping of str -> array_like (n,)
        Values of the varied parameter keys [SI units], one entry per set.
    chunk_size : int, optional
        Sets evaluated together (memory ~ 1 kB per set for a four-coordinate model; the
        result does not depend on it).

    Returns
    -------
    ModalBatch

    Raises
    ------
    ParameterError, InputError
        Unknown keys, values that are not numbers, arrays of different lengths: before any
        set is computed.  A set out of range is marked invalid instead.

    Examples
    --------
    >>> import numpy as np
    >>> from motovert.modal import modal_batch
    >>> b = modal_batch("quarter_car", samples={"k_s": np.array([2e4, 3e4])})
    >>> b.names[0].tolist(), b.valid.tolist()
    (['bounce', 'wheel hop'], [True, True])
    """
    from motovert.models import as_model

    model = as_model(model)
    checked = check_samples(model, params, samples)
    coords = model.coordinates
    n, k = checked.n, len(coords)
    out = {f: np.full((n, k), np.nan) for f in _FIELDS}
    names = np.full((n, k), "", dtype=f"<U{_name_width(coords)}")
    failure = np.zeros(n, np.int8)
    for start, stop in chunk_bounds(n, chunk_size):
        numeric, code = evaluate_chunk(model, checked, start, stop)
        values, chunk_names, code = _chunk_modes(numeric.M, numeric.C, numeric.K, coords, code)
        ok = code == 0
        for f in _FIELDS:
            out[f][start:stop][ok] = values[f][ok]
        names[start:stop][ok] = chunk_names[ok]
        failure[start:stop] = code
    return ModalBatch(model.name, checked.pset.name, coords, *(out[f] for f in _FIELDS),
                      names, failure == 0, failure)


def _name_width(coords):
    from motovert.modal import MODE_NAMES

    return max(len(MODE_NAMES.get(c, c)) for c in coords) + 1 + len(str(len(coords)))


def _undamped(M, K):
    """``w2`` (m, n) and M-orthonormal ``phi`` (m, n, n) by the Cholesky reduction.

    Decided per set, so a set's result does not depend on the others in its chunk: for a
    diagonal M, the Cholesky factor is ``sqrt(diag M)`` and ``L^-1 K L^-T`` is K scaled by
    ``1 / sqrt(m_i m_j)``.
    """
    n = M.shape[-1]
    d = np.einsum("...ii->...i", M)
    diagonal = np.all((M == 0) | np.eye(n, dtype=bool), axis=(-2, -1))
    if diagonal.all():  # every built-in model but the in-plane ones: no copies
        s = 1.0 / np.sqrt(d)
        w2, y = np.linalg.eigh(K * s[..., :, None] * s[..., None, :])
        return w2, s[..., :, None] * y
    w2, phi = np.empty(M.shape[:-1]), np.empty(M.shape)
    rows = np.flatnonzero(diagonal)
    if rows.size:
        s = 1.0 / np.sqrt(d[rows])
        w2[rows], y = np.linalg.eigh(K[rows] * s[..., :, None] * s[..., None, :])
        phi[rows] = s[..., :, None] * y
    rows = np.flatnonzero(~diagonal)
    if rows.size:
        L = np.linalg.cholesky(M[rows])
        A = np.swapaxes(np.linalg.solve(L, np.swapaxes(np.linalg.solve(L, K[rows]), -1, -2)),
                        -1, -2)
        w2[rows], y = np.linalg.eigh((A + np.swapaxes(A, -1, -2)) / 2)
        phi[rows] = np.linalg.solve(np.swapaxes(L, -1, -2), y)
    return w2, phi


def _inverse(M):
    """``M^-1`` per set; a diagonal M (every built-in model) by its reciprocal diagonal."""
    n = M.shape[-1]
    diagonal = np.all((M == 0) | np.eye(n, dtype=bool), axis=(-2, -1))
    if not diagonal.all():
        return np.linalg.inv(M)
    return np.eye(n) / np.einsum("...ii->...i", M)[..., None, :]


def state_matrix_stack(M, C, K):
    """The state matrices ``[[0, I], [-M^-1 K, -M^-1 C]]`` (m, 2n, 2n) of a stack of sets."""
    m, n = M.shape[0], M.shape[-1]
    A = np.zeros((m, 2 * n, 2 * n))
    A[:, :n, n:] = np.eye(n)
    if np.all((M == 0) | np.eye(n, dtype=bool)):  # diagonal M: rows scaled, no products
        scale = -1.0 / np.einsum("...ii->...i", M)[..., :, None]
        np.multiply(K, scale, out=A[:, n:, :n])
        np.multiply(C, scale, out=A[:, n:, n:])
        return A
    Minv = _inverse(M)
    A[:, n:, :n] = -Minv @ K
    A[:, n:, n:] = -Minv @ C
    return A


def state_eigenvalues(M, C, K):
    """Eigenvalues (m, 2n) of ``[[0, I], [-M^-1 K, -M^-1 C]]`` for a stack of sets."""
    return np.linalg.eigvals(state_matrix_stack(M, C, K))


def _chunk_modes(M, C, K, coords, code):
    """Mode fields (m, n) in undamped order, names (m, n) and updated codes of one chunk."""
    m, n = M.shape[0], M.shape[-1]
    values = {f: np.full((m, n), np.nan) for f in _FIELDS}
    names = np.full((m, n), "", dtype=f"<U{_name_width(coords)}")
    with np.errstate(all="ignore"):  # invalid rows carry the base matrices; NaN is per row
        try:
            w2, phi = _undamped(M, K)
            pt = np.swapaxes(phi, -1, -2)
            Cm, Km = pt @ C @ phi, pt @ K @ phi
            first, second, real_pair, fast, rates = _pairs(M, C, K, w2, Cm, Km)
        except np.linalg.LinAlgError:  # one singular set spoils the stack: all one by one
            return _rows_one_by_one(M, C, K, coords, code, values, names, np.arange(m))
    code = mark_rate_spread(code, rates)
    shares = _shares(M, phi)
    good = np.all(np.isfinite(shares), axis=(-2, -1))
    code[(code == 0) & ~good] = 3
    fast &= (code == 0) & (n <= _MAX_PERMUTED)
    if fast.any():
        idx = np.flatnonzero(fast)
        sel = slice(None) if idx.size == m else idx  # no copies when every row is fast
        first, second = first[sel], second[sel]
        order, sure = _assign(first, second, real_pair[sel], Cm[sel], Km[sel])
        rows = np.arange(idx.size)[:, None]
        a, b = np.empty_like(first), np.empty_like(first)
        a[rows, order], b[rows, order] = first, second
        _fill(values, idx[sure], w2[idx[sure]], a[sure], b[sure])
        fast[idx[~sure]] = False
    named = good & (code == 0)
    names[named] = _name_rows(coords, shares[named])
    slow = np.flatnonzero((code == 0) & ~fast)
    return _rows_one_by_one(M, C, K, coords, code, values, names, slow)


def _pairs(M, C, K, w2, Cm, Km):
    """Each row's root pairs, as :func:`_groups`, and its largest and smallest rate
    ``|lambda|`` (m, 2).

    The certified Newton roots of :func:`~motovert.analysis.modal_roots.damped_roots`
    (n complex pairs, proven complete) where it succeeds; ``numpy.linalg.eigvals`` of the
    state matrix for the other rows (an overdamped mode, nearly repeated roots, no
    convergence) and for models beyond :data:`_MAX_PERMUTED` modes.
    """
    m, n = w2.shape
    first = np.zeros((m, n), complex)
    certified = np.zeros(m, bool)
    if n <= _MAX_PERMUTED:
        first, certified = damped_roots(Cm, Km)
    second, real_pair, fast = np.conj(first), np.zeros((m, n), bool), certified.copy()
    rates = _extremes(np.abs(first))  # a conjugate pair's two rates are one
    rest = np.flatnonzero(~certified)
    if rest.size:
        lam = state_eigenvalues(M[rest], C[rest], K[rest])
        first[rest], second[rest], real_pair[rest], fast[rest] = _groups(lam, n)
        rates[rest] = _extremes(np.abs(lam))
    return first, second, real_pair, fast, rates


def _extremes(rates):
    """The largest and smallest rate (m, 2) of each row: all that the spread check reads."""
    return np.stack([rates.max(axis=-1), rates.min(axis=-1)], axis=-1)


def _groups(lam, n):
    """Each row's n root pairs as ``modal_analysis`` forms them, where that is direct.

    A row of n complex-conjugate pairs gives (lambda, conj lambda) per pair; a row of n - 1
    pairs and two real roots (one overdamped mode) gives the real pair, most negative root
    first, last (as ``modal_analysis``'s pairing of real roots does for two of them).  Other
    rows (several overdamped modes) are left to the one-set path (``fast`` False).
    Returns first roots (m, n), second roots (m, n), whether each pair is real (m, n), fast.
    """
    m = lam.shape[0]
    scale = np.abs(lam).max(axis=-1, keepdims=True)
    upper = lam.imag > 1e-9 * scale  # modal_analysis's tests for complex and real roots
    real = np.abs(lam.imag) <= 1e-9 * scale
    n_up, n_real = upper.sum(axis=-1), real.sum(axis=-1)
    complex_rows = (n_up == n) & (n_real == 0)
    one_real = (n_up == n - 1) & (n_real == 2)
    first = np.zeros((m, n), complex)
    second = np.zeros((m, n), complex)
    real_pair = np.zeros((m, n), bool)
    rows = np.flatnonzero(complex_rows)
    first[rows] = lam[rows][upper[rows]].reshape(rows.size, n)  # eig's order
    rows = np.flatnonzero(one_real)
    if rows.size:
        first[rows, :-1] = lam[rows][upper[rows]].reshape(rows.size, n - 1)
        pair = np.sort(lam[rows][real[rows]].real.reshape(rows.size, 2), axis=-1)
        first[rows, -1], second[rows, -1] = pair[:, 0], pair[:, 1]
        real_pair[rows, -1] = True
    second = np.where(real_pair, second, np.conj(first))
    return first, second, real_pair, complex_rows | one_real


def _shares(M, phi):
    """Kinetic-energy shares (m, n_modes, n_coords), :func:`motovert.modal.energy_shares`."""
    weighted = phi * (M @ phi)
    return np.swapaxes(weighted / weighted.sum(axis=-2, keepdims=True), -1, -2)


def _projection(roots, Cm, Km):
    """Modal projection ``|x_j|^2 / sum |x|^2`` (m, n roots, n modes) of each root's
    eigenvector: the null vector x of ``Q = lambda^2 I + lambda Cm + Km``.

    Q is complex symmetric and of rank n - 1, so its adjugate is ``c x x^T``: the principal
    cofactors are ``c x_j^2`` and the projections ``|cof_j| / sum |cof|``, with no
    eigenvector and no LAPACK call per root (a stacked solve costs ~1 us per root; these
    are a few dozen products of whole arrays).  Where the cofactors are not clear of their
    round-off (``sum |cof| <= `` :data:`_COFACTOR_FLOOR` ``|Q|^(n-1)``: a nearly double
    root) the null vector is found by one step of inverse iteration instead.
    """
    m, r = roots.shape
    if Cm.shape[-1] == 1:  # one mode: all of every root
        return np.ones((m, r, 1))
    power = np.empty((m, r, Cm.shape[-1]))
    for start in range(0, m, _BLOCK):  # blocks small enough for the cache
        part = slice(start, start + _BLOCK)
        power[part] = _block_power(roots[part], Cm[part], Km[part])
    return power / power.sum(axis=-1, keepdims=True)


def _block_power(lam, Cm, Km):
    """``|x|^2`` (m, r, n), up to a factor per root, of one block (see :func:`_projection`)."""
    n = Cm.shape[-1]
    Cm, Km = np.moveaxis(Cm, 0, -1)[..., None], np.moveaxis(Km, 0, -1)[..., None]
    # Q[a][b]: (m, r) arrays; Q is symmetric, each off-diagonal entry computed once
    Q = [[None] * n for _ in range(n)]
    for a in range(n):
        Q[a][a] = lam * (lam + Cm[a, a]) + Km[a, a]
        for b in range(a + 1, n):
            Q[a][b] = Q[b][a] = lam * Cm[a, b] + Km[a, b]
    power = np.abs(np.stack(_principal_cofactors(Q), axis=-1))
    # |Q|_F <= |lambda|^2 sqrt(n) + |lambda| |Cm|_F + |Km|_F: a bound, so the floor only
    # grows (more roots to the inverse iteration, none trusted wrongly)
    r = np.abs(lam)
    norm = (r**2 * np.sqrt(n) + r * np.sqrt((Cm**2).sum(axis=(0, 1)))
            + np.sqrt((Km**2).sum(axis=(0, 1))))
    size = norm ** (n - 1)
    redo = ~(power.sum(axis=-1) > _COFACTOR_FLOOR * size)
    if redo.any():  # inverse iteration, shifted off the exactly singular matrix
        rows, cols = np.nonzero(redo)
        Qs = np.moveaxis(np.array([[Q[a][b][rows, cols] for b in range(n)]
                                   for a in range(n)]), -1, 0)
        Qs += (_SHIFT * lam[rows, cols] ** 2)[:, None, None] * np.eye(n)
        v = np.linalg.solve(Qs, np.ones((rows.size, n, 1), complex))[..., 0]
        power[rows, cols] = v.real**2 + v.imag**2
    return power


def _principal_cofactors(Q):
    """``det(Q without row and column j)`` for each j, Q given as nested lists of
    equal-shaped arrays: Laplace expansion along the first remaining row, every minor
    computed once (n <= :data:`_MAX_PERMUTED`)."""
    n = len(Q)
    memo = {}

    def det(rows, cols):
        if len(rows) == 1:
            return Q[rows[0]][cols[0]]
        if (rows, cols) not in memo:
            total = None
            for k, c in enumerate(cols):
                term = Q[rows[0]][c] * det(rows[1:], cols[:k] + cols[k + 1:])
                total = term if total is None else total + term if k % 2 == 0 else total - term
            memo[rows, cols] = total
        return memo[rows, cols]

    every = tuple(range(n))
    return [det(every[:j] + every[j + 1:], every[:j] + every[j + 1:]) for j in range(n)]


def _assign(first, second, real_pair, Cm, Km):
    """Pairs (m, n) assigned to the undamped modes by maximal summed modal projection.

    A complex pair projects as its upper root, a real pair as the sum of its two roots
    (``modal_analysis``'s weights).  Returns, per row, the mode of each pair (m, n), and
    whether the best assignment beats the second best by :data:`_MARGIN`.
    """
    m, n = first.shape
    projection = _projection(first, Cm, Km)
    rows = np.flatnonzero(real_pair[:, -1])
    if rows.size:
        projection[rows, -1] += _projection(second[rows, -1:], Cm[rows], Km[rows])[:, 0]
    # where each pair's own best mode is a different one, that is the best assignment, and
    # any other loses at least the smallest gap of a pair to its second-best mode
    ranked = np.sort(projection, axis=-1)
    direct = np.argmax(projection, axis=-1)
    order = direct.copy()
    gap = ranked[..., -1] - ranked[..., -2] if n > 1 else np.isfinite(ranked[..., 0]) * np.inf
    sure = (np.all(np.sort(direct, axis=-1) == np.arange(n), axis=-1)
            & np.all(gap > _MARGIN, axis=-1))
    rest = np.flatnonzero(~sure)
    if rest.size:  # the search modal_analysis makes, in its order
        perms = np.array(list(permutations(range(n))))
        scores = projection[rest][:, np.arange(n), perms].sum(axis=-1)  # (r, n!)
        top = np.sort(scores, axis=-1)
        order[rest] = perms[np.argmax(scores, axis=-1)]
        ok = np.isfinite(top[:, -1])
        if perms.shape[0] > 1:
            ok &= top[:, -1] - top[:, -2] > _MARGIN
        sure[rest] = ok
    return order, sure


def _fill(values, rows, w2, a, b):
    """Mode fields from each row's undamped w^2 and its matched root pairs (a, b), by
    ``modal_analysis``'s formulas."""
    wn = np.sqrt(np.abs(a * b))
    values["undamped_frequency_hz"][rows] = np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi)
    values["natural_frequency_hz"][rows] = wn / (2 * np.pi)
    values["damped_frequency_hz"][rows] = np.abs(a.imag) / (2 * np.pi)
    with np.errstate(divide="ignore", invalid="ignore"):
        values["damping_ratio"][rows] = np.where(wn > 0, -(a + b).real / (2 * wn), 1.0)


def _name_rows(coords, shares):
    """Names (m, n) by ``modal_analysis``'s rule, one call of it per distinct pattern."""
    from motovert.modal import mode_names

    dominant = np.argmax(shares, axis=-1)  # (m, n modes)
    out = np.empty(dominant.shape, dtype=f"<U{_name_width(coords)}")
    code = dominant @ (len(coords) ** np.arange(dominant.shape[-1]))  # one int per pattern
    keys, first, inverse = np.unique(code, return_index=True, return_inverse=True)
    for p in range(keys.size):
        onehot = np.eye(len(coords))[dominant[first[p]]]
        out[inverse.ravel() == p] = mode_names(coords, onehot)
    return out


def _rows_one_by_one(M, C, K, coords, code, values, names, rows):
    """``modal_analysis``'s one-set algorithm for the given rows (code 3 where it fails)."""
    from motovert.modal import damped_groups, energy_shares, generalised_eigh, mode_names

    for i in rows:
        try:
            with np.errstate(all="ignore"):
                w2, phi = generalised_eigh(K[i], M[i])
                groups = damped_groups(M[i], C[i], K[i], phi)
                shares = energy_shares(M[i], phi)
            lam = np.abs(np.array(groups, complex)).ravel()
            if code[i] == 0:
                mark_rate_spread(code[i:i + 1], lam[None, :])
        except (np.linalg.LinAlgError, ValueError):
            code[i] = 3
            continue
        if code[i] != 0:
            continue
        if not np.all(np.isfinite(shares)):
            code[i] = 3
            continue
        pairs = np.array(groups, complex)  # (n, 2)
        _fill(values, [i], w2[None], pairs[None, :, 0], pairs[None, :, 1])
        names[i] = mode_names(coords, shares)
    return values, names, code
