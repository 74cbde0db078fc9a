"""First-order linear recursions over long records, in numpy.

``z[k] = lam z[k-1] + w[k]`` is the one loop a linear simulation in modal coordinates
and a recursive (IIR) filter need.  :func:`first_order` runs it with whole-array numpy
operations, so a linear simulation or an ISO 2631-1 weighting in time needs neither a
Python loop over the samples nor ``scipy.signal`` (whose import, with the
``scipy.stats`` it pulls in, takes longer than the simulation it would serve).

Blocks of ``L`` samples are solved at once: inside a block
``z[i] = lam^i (c + sum_{j<=i} lam^-j w[j])`` is one cumulative sum, and the blocks are
chained by their last values (a recursion with ``lam^L``, one step per block).  ``L``
keeps ``|lam|^(+-L)`` within ``e^30``, so nothing overflows, and the rounding is that of
the plain loop: the partial sums are rounded relative to their largest term, which
``lam^i`` scales back to the size of the terms of ``z[i]`` itself, and the powers are
within a few roundings of exact, ``lam^L`` to twice double precision (an error in it
would repeat in every block: a drift of ``N/L`` of them).  Measured against the loop
in long double: within 4 times the double loop's own error for any pole, within
4e-15 of the record over 10^6 samples where scipy's ``lfilter`` is within 1e-13.  A
pole so fast that ``|lam|^8 < 1e-18`` (a decay of more than 5.2 nepers a sample) is a
short FIR of the ``w`` instead: its older terms are below double precision.
"""

import math

import numpy as np

__all__ = ["first_order", "zpk_cascade"]

#: Largest growth ``|lam|^(+-L)`` within a block, in nepers: e^30 ~ 1e13 keeps inputs up
#: to 1e295 finite and changes no rounding (see the module docstring).
_BLOCK_NEPERS = 30.0

#: A pole whose terms decay below double precision (2^-60) within this many samples is
#: an FIR of that many taps.
_FIR_TAPS = 8
_NEGLIGIBLE_NEPERS = 60 * math.log(2.0)


def first_order(lam, w, before=0.0, *, out=None):
    """``z[k] = lam z[k-1] + w[k]`` along each row of ``w``, from ``z[-1] = before``.

    Parameters
    ----------
    lam : complex or array_like, shape (r,)
        The pole of each row (any magnitude: decaying, marginal or growing).
    w : array_like, shape (N,) or (r, N)
        The inputs, real or complex.
    before : complex or array_like, shape (r,), optional
        The value before the first sample (default 0: from rest).
    out : ndarray, complex, the shape of ``w``, optional
        Where to write the values (it may be ``w`` itself: each row is read before it
        is written).

    Returns
    -------
    ndarray, complex, the shape of ``w``
        The recursion's values, the same numbers as ``scipy.signal.lfilter([1], [1,
        -lam], w, zi=[lam * before])`` to rounding.
    """
    w = np.asarray(w)
    rows = np.atleast_2d(w)
    lam = np.broadcast_to(np.asarray(lam, dtype=complex), rows.shape[:1])
    before = np.broadcast_to(np.asarray(before, dtype=complex), rows.shape[:1])
    result = np.empty(rows.shape, dtype=complex) if out is None else out.reshape(rows.shape)
    for i in range(rows.shape[0]):
        result[i] = _row(complex(lam[i]), rows[i], complex(before[i]))
    return result.reshape(w.shape)


def _row(lam, w, before):
    n = w.size
    magnitude = abs(lam)
    if not math.isfinite(magnitude):
        return np.full(n, complex(math.nan, math.nan))
    nepers = -math.log(magnitude) if magnitude > 0 else math.inf  # decay per sample
    if nepers * _FIR_TAPS > _NEGLIGIBLE_NEPERS:
        return _fir(lam, w, before, nepers)
    size = max(64, math.isqrt(n))  # blocks of a slow pole: ~sqrt(N) of them
    if nepers != 0:
        size = min(size, max(1, int(_BLOCK_NEPERS / abs(nepers))))
    size = min(size, n) if n else 1
    blocks = -(-n // size)
    z = np.zeros(blocks * size, dtype=complex)
    z[:n] = w
    powers = _powers(lam, size)                 # lam^0 .. lam^(L-1)
    local = z.reshape(blocks, size)             # in place: one record's worth of memory
    local *= 1.0 / powers                       # lam^0 .. lam^-(L-1)
    np.cumsum(local, axis=1, out=local)
    local *= powers                             # each block from zero before it
    carries = np.empty(blocks, dtype=complex)   # z just before each block
    # lam^L to twice double precision: a step rounded once would err the same way in
    # every block, a drift of N/L roundings over the record
    (step, step_rest), value = _power(lam, size), before
    for b, end in enumerate(local[:, -1].tolist()):
        carries[b] = value
        value = step * value + (step_rest * value + end)
    local += (lam * powers) * carries[:, None]
    return z[:n]


def _powers(lam, count):
    """``lam^0 .. lam^(count-1)``, each within a few ulps of the exact power.

    ``lam ** arange`` is not: numpy's power rounds ``lam^i`` to ~``i`` ulps in phase,
    and the blocks, chained by ``lam^L``, would turn that one error into a drift of
    ``N/L`` times it over the record (the plain loop multiplies by ``lam`` itself).
    Here the powers are built by doubling, ``lam^(m + i) = lam^m lam^i``, from the
    powers ``lam^m``, ``m = 2^b``, each rounded once (squared in :func:`_times`): the
    error of ``lam^i`` is at most two roundings per bit of ``i``.
    """
    powers = np.ones(count, dtype=complex)
    square, m = _exact(lam), 1
    while m < count:
        powers[m:2 * m] = _rounded(square)[0] * powers[:min(m, count - m)]
        square, m = _times(square, square), 2 * m
    return powers


def _power(lam, n):
    """``lam^n`` (n >= 1) to twice double precision, as ``hi + lo`` (two complex)."""
    square, power = _exact(lam), (1, 0, 0)
    while True:
        if n & 1:
            power = _times(power, square)
        n >>= 1
        if not n:
            return _rounded(power)
        square = _times(square, square)


#: Bits of the integers :func:`_times` keeps, twice double precision and some: each
#: product is exact to 2^-119 of its size, so the 2 log2(n) products of :func:`_power`
#: leave the exact power far below double precision.
_POWER_BITS = 120


def _exact(lam):
    """``lam`` as integers ``(x, y, e)``, ``lam = (x + i y) 2^e``, to 120 bits (exactly
    unless its parts differ in size by more than 2^67)."""
    (a, a_den), (b, b_den) = lam.real.as_integer_ratio(), lam.imag.as_integer_ratio()
    k = max(a_den, b_den).bit_length() - 1                  # the denominators are 2^k
    return _cut(a * ((1 << k) // a_den), b * ((1 << k) // b_den), -k)


def _times(p, q):
    """The product of two :func:`_exact` numbers, cut back to 120 bits."""
    return _cut(p[0] * q[0] - p[1] * q[1], p[0] * q[1] + p[1] * q[0], p[2] + q[2])


def _cut(x, y, e):
    """``(x + i y) 2^e`` with the larger of ``x, y`` cut down to 120 bits."""
    shift = max(abs(x).bit_length(), abs(y).bit_length()) - _POWER_BITS
    return (x >> shift, y >> shift, e + shift) if shift > 0 else (x, y, e)


def _rounded(p):
    """An :func:`_exact` number as ``hi + lo``: ``hi`` it rounded once, ``lo`` the rest."""
    x, y, e = p
    hi_x, hi_y = float(x), float(y)                         # whole numbers: exact rests
    return (complex(math.ldexp(hi_x, e), math.ldexp(hi_y, e)),
            complex(math.ldexp(float(x - int(hi_x)), e), math.ldexp(float(y - int(hi_y)), e)))


def _fir(lam, w, before, nepers):
    """The recursion of a fast pole as the FIR of its terms above double precision."""
    taps = max(1, math.ceil(_NEGLIGIBLE_NEPERS / nepers)) if nepers != math.inf else 1
    z = w.astype(complex)
    term = 1.0 + 0j
    for m in range(1, taps):
        term *= lam
        z[m:] += term * w[:-m]
    # the value before the start, lam^(k+1) before, is above rounding only at the start
    start = min(taps, w.size)
    z[:start] += lam ** np.arange(1, start + 1) * before
    return z


def zpk_cascade(sections, x):
    """Filter a real record through digital sections in series, from rest.

    Parameters
    ----------
    sections : list of (zeros, poles, gain)
        Each section ``H(q) = gain prod(1 - z_i q) / prod(1 - p_j q)`` in the delay
        ``q = 1/z`` (its zeros and poles in the z plane, as many zeros as poles and
        both closed under conjugation, so the section maps real records to real).
    x : array_like, shape (N,)
        The record.

    Returns
    -------
    ndarray, float, shape (N,)
        The filtered record, the same numbers as ``scipy.signal.sosfilt`` of the same
        sections to rounding.
    """
    y = np.asarray(x, dtype=float)
    for zeros, poles, gain in sections:
        v = gain * y.astype(complex)
        for zero in zeros:       # the numerator: taps of 1 - z_i q, one zero at a time
            v[1:] -= zero * v[:-1].copy()
        for pole in poles:
            first_order(pole, v, out=v)
        y = v.real
    return y
