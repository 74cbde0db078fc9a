"""Physical properties of the built-in motorcycle for any positive parameters (hypothesis).

A passive mechanical system - positive masses and inertia, non-negative springs and dampers
assembled by the graph - has symmetric M, C, K with M and K positive definite (the tyres
ground it) and C positive semi-definite, and it is asymptotically stable as long as both
suspensions damp (every mode moves a suspension: a mode with both suspensions rigid would
leave the body unaccelerated, so z_s = theta = 0 and then z_uf = z_ur = 0).
"""

import mpmath
import numpy as np
import sympy as sp
from hypothesis import example, given, settings
from hypothesis import strategies as st

from motovert.models import STANDARD_GRAVITY, get_model

MODEL = get_model("motorcycle")
EPS = np.finfo(float).eps


def _floats(lo, hi):
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


PARAMETERS = st.fixed_dictionaries({
    "m_s": _floats(1.0, 1000.0), "m_uf": _floats(1.0, 1000.0), "m_ur": _floats(1.0, 1000.0),
    "I_y": _floats(1.0, 1000.0), "a": _floats(0.2, 2.0), "b": _floats(0.2, 2.0),
    "k_sf": _floats(1e3, 1e6), "k_sr": _floats(1e3, 1e6),
    "k_tf": _floats(1e3, 1e6), "k_tr": _floats(1e3, 1e6),
    "c_sf": _floats(1.0, 1e4), "c_sr": _floats(1.0, 1e4),
    "c_tf": _floats(0.0, 1e3), "c_tr": _floats(0.0, 1e3),
})

# The least damped corner of the box: a 1 kg body on 1e6 N/m suspensions with 1 N s/m
# dampers over 1000 kg wheels on 1e3 N/m undamped tyres.  Its slowest mode barely moves the
# suspensions and decays at Re(lambda) ~ -2e-17 1/s: in double precision the eigenvalues of
# the state matrix come out at +4e-14, so the stability check below works in 50 digits.
CORNER = {"m_s": 1.0, "m_uf": 1000.0, "m_ur": 1000.0, "I_y": 1.0, "a": 2.0, "b": 0.2,
          "k_sf": 1e6, "k_sr": 1e6, "k_tf": 1e3, "k_tr": 1e3, "c_sf": 1.0, "c_sr": 1.0,
          "c_tf": 0.0, "c_tr": 0.0}


def _exact(matrix, values):
    """The symbolic matrix at the values, in exact rationals (floats are binary fractions)."""
    return matrix.xreplace({sp.Symbol(k): sp.Rational(v) for k, v in values.items()})


def _max_real_eigenvalue(M, C, K, dps=50):
    """Largest real part of the eigenvalues of [[0, I], [-M^-1 K, -M^-1 C]], in ``dps`` digits.

    The state matrix is formed exactly from rational M, C, K; its norm is at most ~1e7 over
    the parameter box, so 50-digit eigenvalues are accurate to ~1e-40, far below the
    smallest decay rate in the box (~1e-17 at CORNER).
    """
    n = M.shape[0]
    Minv = M.inv()
    A = sp.zeros(2 * n)
    A[:n, n:] = sp.eye(n)
    A[n:, :n] = -Minv * K
    A[n:, n:] = -Minv * C
    with mpmath.workdps(dps):
        Am = mpmath.matrix([[mpmath.mpf(x.p) / x.q for x in A.row(i)] for i in range(2 * n)])
        eigenvalues = mpmath.eig(Am, left=False, right=False)
        return float(max(mpmath.re(e) for e in eigenvalues))


@settings(max_examples=50, deadline=None)
@example(CORNER)
@given(PARAMETERS)
def test_motorcycle_is_symmetric_definite_and_stable(values):
    numeric = MODEL.linear.evaluate({**values, "g": STANDARD_GRAVITY})
    M, C, K = numeric.M, numeric.C, numeric.K
    for X in (M, C, K):
        np.testing.assert_array_equal(X, X.T)  # both triangles come from one expression
    # Rounded entries perturb eigenvalues by at most n eps max|X_ij| (Weyl) plus eigvalsh's
    # own backward error ~ n eps ||X||: 16 n eps ||X|| covers both with margin.
    for name, X, strict in (("M", M, True), ("K", K, True), ("C", C, False)):
        smallest = np.linalg.eigvalsh(X).min()
        slack = 16 * X.shape[0] * EPS * np.linalg.norm(X, 2)
        if strict:
            assert smallest > slack, f"{name} is not positive definite: {smallest}"
        else:
            assert smallest >= -slack, f"{name} is not positive semi-definite: {smallest}"

    Me, Ce, Ke = (_exact(X, values) for X in (MODEL.linear.M, MODEL.linear.C, MODEL.linear.K))
    for X, Xe in ((M, Me), (C, Ce), (K, Ke)):  # the numeric path evaluates the same matrices
        Xe = np.array(Xe, dtype=float)
        np.testing.assert_allclose(X, Xe, rtol=0, atol=8 * EPS * np.abs(Xe).max())
    assert _max_real_eigenvalue(Me, Ce, Ke) < 0


def test_vectorised_evaluate_equals_single_calls():
    """One call with arrays of 100 parameter sets equals 100 calls with scalars.

    Both run the same lambdified expressions element by element; numpy's SIMD loops may round
    differently from its scalar path in the last bit, hence rtol = 4 eps.
    """
    rng = np.random.default_rng(20240611)
    n = 100
    batch = {
        "m_s": rng.uniform(1, 1000, n), "m_uf": rng.uniform(1, 1000, n),
        "m_ur": rng.uniform(1, 1000, n), "I_y": rng.uniform(1, 1000, n),
        "a": rng.uniform(0.2, 2, n), "b": rng.uniform(0.2, 2, n),
        **{k: 10 ** rng.uniform(3, 6, n) for k in ("k_sf", "k_sr", "k_tf", "k_tr")},
        "c_sf": 10 ** rng.uniform(0, 4, n), "c_sr": 10 ** rng.uniform(0, 4, n),
        "c_tf": rng.uniform(0, 1e3, n), "c_tr": rng.uniform(0, 1e3, n),
        "g": STANDARD_GRAVITY,
    }
    many = MODEL.linear.evaluate(batch)
    assert many.M.shape == (n, 4, 4) and many.E_road.shape == (n, 4, 2)
    for i in range(n):
        one = MODEL.linear.evaluate({k: (v[i] if np.ndim(v) else v) for k, v in batch.items()})
        for key in ("M", "C", "K", "E_road", "E_road_vel", "E_force", "q_eq"):
            np.testing.assert_allclose(getattr(many, key)[i], getattr(one, key),
                                       rtol=4 * EPS, atol=0, err_msg=f"{key}[{i}]")
        # A static force that is zero (e.g. the body mass branch at equilibrium) is the
        # round-off of a sum of O(weight) terms: compare it on the scale of the loads.
        scale = max(abs(float(v)) for v in one.static_forces.values())
        for name, load in one.static_forces.items():
            np.testing.assert_allclose(many.static_forces[name][i], load, rtol=4 * EPS,
                                       atol=8 * EPS * scale, err_msg=name)


def test_state_matrix_eigenvalues_are_the_second_order_roots():
    """det(M s^2 + C s + K) = 0 at every eigenvalue of state_matrix (a single mass: closed form)."""
    from motovert.graph import state_matrix

    m, c, k = 2.0, 3.0, 50.0
    roots = np.roots([m, c, k])
    lam = np.linalg.eigvals(state_matrix(np.array([[m]]), np.array([[c]]), np.array([[k]])))
    np.testing.assert_allclose(np.sort_complex(lam), np.sort_complex(roots), rtol=1e-12)
