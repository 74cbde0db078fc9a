"""The cheap bound of check_well_posed never accepts what the eigenvalues would refuse.

Reference: the spread computed from the eigenvalues (``rate_spread``, numpy's eigvals of
the state matrix).  The bound ``||A||_inf ||A^-1||_inf`` is a theorem (spectral radius
<= any induced norm, for A and its inverse); here it is checked on the motorcycle's sets
stretched over 12 decades of stiffness and mass, around the limit on both sides.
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
