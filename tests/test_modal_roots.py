"""Certified damped roots without an eigensolver (motovert.analysis.modal_roots).

References: the determinant of ``lambda^2 I + lambda C + K`` expanded by sympy in exact
rational arithmetic, the closed-form roots ``-c/2 +- i sqrt(k - c^2/4)`` of decoupled modes,
and numpy's QR eigenvalues of the first-order state matrix ``[[0, I], [-K, -C]]`` (an
independent algorithm).  Rows the certificate cannot prove (an overdamped mode, repeated or
nearly repeated roots, NaN) must be refused, not guessed.
"""

import numpy as np
import pytest
import sympy as sp

from motovert.analysis.modal_roots import characteristic_polynomial, damped_roots


def _coupled(rng, m, n):
    """m random modal sets: Km = diag(w^2) (the undamped modes), Cm symmetric positive
    definite with off-diagonal coupling (non-proportional damping)."""
    w = np.sort(rng.uniform(5, 120, (m, n)), axis=-1)
    Km = np.einsum("mi,ij->mij", w**2, np.eye(n))
    B = rng.standard_normal((m, n, n)) * np.sqrt(w)[:, None, :]
    Cm = 0.15 * B @ np.swapaxes(B, -1, -2) / n + np.einsum("mi,ij->mij", 0.1 * w, np.eye(n))
    return Cm, Km


def _state_roots(Cm, Km):
    m, n = Cm.shape[:2]
    A = np.zeros((m, 2 * n, 2 * n))
    A[:, :n, n:] = np.eye(n)
    A[:, n:, :n], A[:, n:, n:] = -Km, -Cm
    return np.linalg.eigvals(A)


def test_characteristic_polynomial_is_the_exact_determinant():
    rng = np.random.default_rng(1)
    n = 3
    C, K = rng.standard_normal((2, n, n))
    C, K = C + C.T, K + K.T + 8 * np.eye(n)
    lam = sp.Symbol("lam")
    exact = [sp.Matrix(n, n, lambda i, j, X=X: sp.Rational(X[i, j])) for X in (C, K)]
    det = (lam**2 * sp.eye(n) + lam * exact[0] + exact[1]).det()
    want = [float(c) for c in reversed(sp.Poly(sp.expand(det), lam).all_coeffs())]
    got = characteristic_polynomial(C[None], K[None])[:, 0]
    # a few dozen rounded operations on O(10) entries: ~1e-14 of the coefficients' scale
    assert got == pytest.approx(want, rel=1e-12, abs=1e-12 * np.max(np.abs(want)))


def test_decoupled_modes_have_the_closed_form_roots():
    c = np.array([[2.0, 30.0, 1.0], [0.5, 12.0, 60.0]])  # [1/s]
    k = np.array([[100.0, 900.0, 4e4], [25.0, 1e4, 3e3]])  # [1/s^2]
    roots, certified = damped_roots(np.einsum("mi,ij->mij", c, np.eye(3)),
                                    np.einsum("mi,ij->mij", k, np.eye(3)))
    want = -c / 2 + 1j * np.sqrt(k - c**2 / 4)
    assert certified.all()
    # Horner's rule near a simple root: round-off of the coefficients, ~1e-15 relative
    for got, ref in zip(roots, want, strict=True):
        assert np.sort_complex(got) == pytest.approx(np.sort_complex(ref), rel=1e-12)


def test_certified_roots_are_the_state_matrix_eigenvalues():
    rng = np.random.default_rng(7)
    Cm, Km = _coupled(rng, 400, 4)
    roots, certified = damped_roots(Cm, Km)
    lam = _state_roots(Cm, Km)
    assert certified.mean() > 0.9  # nearly all of these well-separated sets
    for i in np.flatnonzero(certified):
        upper = lam[i][lam[i].imag > 0]
        assert upper.size == 4  # the certificate's claim: n complex pairs, no real root
        # one-to-one: every eigenvalue is some root's and the roots are distinct; the proven
        # radius is 1e-10 |z| (_ACCURACY), QR's own error ~1e-14 relative
        gap = np.abs(roots[i][:, None] - upper[None, :])
        assert sorted(np.argmin(gap, axis=1)) == [0, 1, 2, 3]
        assert np.all(gap.min(axis=1) <= 1e-10 * np.abs(roots[i]))
        assert np.all(roots[i].imag > 0)


def test_overdamped_repeated_and_nan_rows_are_not_certified():
    c = np.array([2.0, 30.0])
    k = np.array([100.0, 900.0])
    diag = np.einsum("mi,ij->mij", np.vstack([c] * 6), np.eye(2))
    Km = np.einsum("mi,ij->mij", np.vstack([k] * 6), np.eye(2))
    Cm = diag.copy()
    Cm[1, 1, 1] = 70.0  # c^2 > 4k: an overdamped mode (two real roots)
    Cm[2], Km[2] = 4 * np.eye(2), 400 * np.eye(2)  # every root double
    Cm[3], Km[3] = 4 * np.eye(2), np.diag([400.0, 400.0 * (1 + 1e-9)])  # nearly double
    Cm[4, 0, 0] = np.nan
    Cm[5], Km[5] = 4 * np.eye(2), np.diag([400.0, 400.0 * 1.2])  # apart: certified
    roots, certified = damped_roots(Cm, Km)
    assert certified.tolist() == [True, False, False, False, False, True]
    # the rows around a refused row are unaffected
    assert np.sort_complex(roots[0]) == pytest.approx(
        np.sort_complex(-c / 2 + 1j * np.sqrt(k - c**2 / 4)), rel=1e-12)
