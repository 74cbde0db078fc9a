"""The cheap bound of check_well_posed never accepts what the eigenvalues would refuse.

Reference: the spread computed from the eigenvalues (``rate_spread``, numpy's eigvals of
the state matrix).  The bound (Rayleigh quotients of the quadratic eigenvalue problem
bounded through the Cholesky factors of M and K, proved in ``_certified``'s docstring) is
checked on the motorcycle's sets stretched over 12 decades of stiffness and mass, around
the limit on both sides, and on random dense symmetric sets (coupled masses, which the
zoo's diagonal mass matrices do not exercise).
"""

import numpy as np
import pytest

from motovert.errors import ParameterError
from motovert.models import get_model
from motovert.models.conditioning import MAX_RATE_SPREAD, _certified, check_well_posed, rate_spread


@pytest.fixture(scope="module")
def stretched():
    model = get_model("motorcycle")
    rng = np.random.default_rng(1)
    n = 400
    values = {**model.values(),
              "k_sf": 2e4 * 10.0 ** rng.uniform(-6, 6, n),
              "m_uf": 15.0 * 10.0 ** rng.uniform(-6, 6, n)}
    return model.linear.evaluate(values)


def test_certified_sets_have_the_spread_the_bound_promises(stretched):
    certified = _certified(stretched.M, stretched.C, stretched.K)
    lo, hi = rate_spread(stretched.M, stretched.C, stretched.K)
    spread = hi / lo
    assert certified.any() and (~certified).any()  # both sides of the limit are exercised
    # every certified set passes the exact rule, with the margin of the bound
    assert np.all(spread[certified] <= MAX_RATE_SPREAD / 2)


def test_the_decision_is_that_of_the_eigenvalues(stretched):
    """The batch is refused at the first set the eigenvalues refuse, with its numbers."""
    lo, hi = rate_spread(stretched.M, stretched.C, stretched.K)
    refused = ~(hi / lo <= MAX_RATE_SPREAD)
    first = int(np.argmax(refused))
    assert refused.any()
    with pytest.raises(ParameterError, match="too extreme for double precision") as info:
        check_well_posed(stretched)
    assert f"a ratio of {hi[first] / lo[first]:.3g}" in str(info.value)
    # the sets the eigenvalues accept are accepted as a batch too
    keep = ~refused
    M, C, K = stretched.M[keep], stretched.C[keep], stretched.K[keep]
    assert np.all(_certified(M, C, K) | (rate_spread(M, C, K)[1] / rate_spread(M, C, K)[0]
                                         <= MAX_RATE_SPREAD))


def _dense_sets(rng, count, n, decades):
    """Random symmetric positive definite M and K and semi-definite C, eigenvalues spread
    over ``decades`` (so the rate spreads straddle the limit)."""
    def spd(scale):
        Q, _ = np.linalg.qr(rng.standard_normal((count, n, n)))
        d = 10.0 ** rng.uniform(-scale, scale, (count, n))
        X = (Q * d[:, None, :]) @ np.swapaxes(Q, -1, -2)
        return (X + np.swapaxes(X, -1, -2)) / 2  # exactly symmetric, as the assembly's

    C = rng.standard_normal((count, n, n))
    C = C @ np.swapaxes(C, -1, -2) * 10.0 ** rng.uniform(-3, 3, (count, 1, 1))
    return spd(decades), (C + np.swapaxes(C, -1, -2)) / 2, spd(decades)


def test_certificate_on_dense_coupled_sets():
    rng = np.random.default_rng(7)
    M, C, K = _dense_sets(rng, 600, 5, 3.0)
    certified = _certified(M, C, K)
    lo, hi = rate_spread(M, C, K)
    spread = hi / lo
    assert certified.any() and (spread > MAX_RATE_SPREAD).any()
    # the bound is a theorem: a certified set's spread is below half the limit; the margin
    # 0.5 is the bound's own acceptance level (rounding in the spread itself is ~1e-10)
    assert np.all(spread[certified] <= MAX_RATE_SPREAD / 2)


def test_certificate_refuses_what_it_cannot_prove():
    """Indefinite stiffness (a statically unstable set), a non-symmetric matrix and a
    singular mass matrix are left to the eigenvalues, set by set."""
    model = get_model("motorcycle")
    numeric = model.linear.evaluate(model.values())
    M, C, K = (np.array(np.broadcast_to(X, (4,) + X.shape)) for X in
               (numeric.M, numeric.C, numeric.K))
    K[1] = -K[1]
    C[2, 0, 1] += 1.0
    M[3, 0, 0] = 0.0
    assert _certified(M, C, K).tolist() == [True, False, False, False]


def test_certificate_with_structural_zeros():
    """A symmetric bike (a = b, equal ends) decouples bounce from pitch: many entries of the
    factors are structurally zero, and the set is certified as the eigenvalues accept it."""
    model = get_model("motorcycle")
    values = {**model.values(), "b": model.values()["a"], "k_sr": model.values()["k_sf"],
              "c_sr": model.values()["c_sf"], "m_ur": model.values()["m_uf"],
              "k_tr": model.values()["k_tf"], "c_tr": model.values()["c_tf"]}
    numeric = model.linear.evaluate(values)
    lo, hi = rate_spread(numeric.M, numeric.C, numeric.K)
    assert hi / lo < MAX_RATE_SPREAD / 2
    assert _certified(numeric.M, numeric.C, numeric.K)


def test_certificate_with_a_zero_row_of_damping():
    """A coordinate without damping (a zero row and column of C) is still certified."""
    model = get_model("motorcycle")
    numeric = model.linear.evaluate(model.values())
    C = np.array(numeric.C)
    C[1, :] = C[:, 1] = 0.0
    lo, hi = rate_spread(numeric.M, C, numeric.K)
    assert hi / lo < MAX_RATE_SPREAD / 2 and _certified(numeric.M, C, numeric.K)
