"""Forward-mode derivatives of matrix expressions: a value and its parameter derivatives.

A :class:`Dual` carries a matrix ``v`` and its derivatives ``d`` (one slice per
parameter, leading axis).  Products, sums, inverses and block assembly follow the
exact rules of calculus (``d(XY) = dX Y + X dY``, ``d(X^-1) = -X^-1 dX X^-1``), so a
quantity built from the model's matrices carries its analytic derivative along.
"""

from dataclasses import dataclass

import numpy as np

__all__ = ["Dual", "constant", "inv", "block", "hstack", "vstack"]


@dataclass(frozen=True)
class Dual:
    """A value ``v`` (scalar or matrix) and its derivatives ``d`` (shape ``(n_p,) + v.shape``)."""

    v: np.ndarray
    d: np.ndarray

    # numpy arrays on the left defer to the Dual's reflected operators
    __array_ufunc__ = None

    def __matmul__(self, other):
        other = _lift(other, self.d.shape[0])
        return Dual(self.v @ other.v, self.d @ other.v + self.v @ other.d)

    def __rmatmul__(self, other):
        return _lift(other, self.d.shape[0]) @ self

    def __add__(self, other):
        other = _lift(other, self.d.shape[0])
        return Dual(self.v + other.v, self.d + other.d)

    __radd__ = __add__

    def __sub__(self, other):
        return self + (-_lift(other, self.d.shape[0]))

    def __rsub__(self, other):
        return _lift(other, self.d.shape[0]) - self

    def __neg__(self):
        return Dual(-self.v, -self.d)

    def __mul__(self, other):
        """Product with a scalar (a number or a scalar Dual)."""
        other = _lift(other, self.d.shape[0])
        extra = (slice(None),) + (None,) * np.ndim(self.v)
        return Dual(self.v * other.v, self.d * other.v + self.v * other.d[extra])

    __rmul__ = __mul__

    def __getitem__(self, index):
        index = index if isinstance(index, tuple) else (index,)
        return Dual(self.v[index], self.d[(slice(None),) + index])

    @property
    def T(self):
        return Dual(self.v.T, np.swapaxes(self.d, -1, -2))

    @property
    def shape(self):
        return np.shape(self.v)


def constant(value, n_params):
    """A Dual of ``value`` with zero derivatives."""
    value = np.asarray(value, dtype=float)
    return Dual(value, np.zeros((n_params,) + value.shape))


def _lift(x, n_params):
    return x if isinstance(x, Dual) else constant(x, n_params)


def inv(x):
    """Inverse of a square Dual matrix."""
    xi = np.linalg.inv(x.v)
    return Dual(xi, -xi @ x.d @ xi)


def _n(parts):
    return next(p.d.shape[0] for p in _flat(parts) if isinstance(p, Dual))


def _flat(parts):
    for p in parts:
        if isinstance(p, (list, tuple)):
            yield from _flat(p)
        else:
            yield p


def block(rows):
    """``np.block`` of a nested list (rows of blocks) of Duals and plain 2-D arrays."""
    n = _n(rows)
    rows = [[_lift(x, n) for x in row] for row in rows]
    heights = [row[0].v.shape[0] for row in rows]
    widths = [x.v.shape[1] for x in rows[0]]
    v = np.empty((sum(heights), sum(widths)))
    d = np.empty((n, sum(heights), sum(widths)))
    r = 0
    for row, h in zip(rows, heights, strict=True):
        c = 0
        for x, w in zip(row, widths, strict=True):
            v[r:r + h, c:c + w] = x.v
            d[:, r:r + h, c:c + w] = x.d
            c += w
        r += h
    return Dual(v, d)


def hstack(parts):
    """Horizontal concatenation of Duals and arrays."""
    return block([list(parts)])


def vstack(parts):
    """Vertical concatenation of Duals and arrays."""
    return block([[p] for p in parts])
