"""Held-out ISO 8608 road synthesis: band variances, the harmonic components of other
wavinesses and spacings, and the shaping filter, against the closed-form integrals of
Gd(n) = Gd(n0) (n/n0)^-w written here (and, for the filter, a long record's statistics)."""

import math

import numpy as np
import pytest

from motovert.excitation.iso8608 import band_variance
from motovert.excitation.synthesis import (
    harmonic_components,
    shaping_filter_coefficients,
    shaping_filter_profile,
)

N0 = 0.1


def _integral(gd, lo, hi, w):
    """int_lo^hi Gd(n0) (n/n0)^-w dn, elementwise."""
    if w == 1.0:
        return gd * N0 * np.log(hi / lo)
    return gd * N0**w * (hi ** (1 - w) - lo ** (1 - w)) / (1 - w)


@pytest.mark.parametrize("w", [1.0, 1.7, 2.0, 2.5, 3.2])
def test_band_variance_and_harmonic_bins(w):
    gd, band = 3.3e-4, (0.02, 5.0)
    # closed forms in floating point: round-off only, 1e-12
    assert band_variance(gd, *band, waviness=w) == pytest.approx(_integral(gd, *band, w),
                                                                 rel=1e-12)
    for spacing, edges in (("log", np.geomspace(*band, 41)), ("linear", np.linspace(*band, 41))):
        n, amp = harmonic_components(gd, band=band, n_waves=40, waviness=w, spacing=spacing)
        exact = _integral(gd, edges[:-1], edges[1:], w)
        assert np.all((n > edges[:-1]) & (n < edges[1:])), spacing
        # each cosine carries its bin's exact variance: A^2/2 = Gd(n_i) dn = the integral
        assert np.allclose(amp**2 / 2, exact, rtol=1e-12), spacing
        assert np.allclose(gd * (n / N0) ** -w * np.diff(edges), exact, rtol=1e-12), spacing


def test_shaping_filter_variance():
    """z' = -a z + b w: the temporal PSD 2 b^2 / (a^2 + (2 pi f)^2) must be Gd(f/V)/V of
    Gd(n) = Gd(n0) n0^2 / (n^2 + n_c^2), so a = 2 pi n_c V, b^2 = 2 pi^2 Gd(n0) n0^2 V, and
    the stationary variance is b^2 / (2 a) = pi Gd(n0) n0^2 / (2 n_c)."""
    V, gd, nc = 20.0, 2.56e-4, 0.01
    a, b = shaping_filter_coefficients(V, gd, cutoff_n=nc)
    assert a == pytest.approx(2 * math.pi * nc * V, rel=1e-12)
    assert b**2 == pytest.approx(2 * math.pi**2 * gd * N0**2 * V, rel=1e-12)
    t = np.arange(0.0, 4000.0, 0.05)
    z = shaping_filter_profile(t, V, gd, cutoff_n=nc, seed=11)
    # 4000 s hold a T = 5000 correlation times 1/a: the sample variance's relative
    # standard deviation is sqrt(2 / (a T)) = 2 %; 10 % is five of them.
    assert np.var(z) == pytest.approx(math.pi * gd * N0**2 / (2 * nc), rel=0.1)
    # the lag-one correlation of the exact discretisation is exp(-a dt); its estimate's
    # standard deviation is ~(1 - rho^2)/sqrt(N) = 4e-4 here: 5e-3
    rho = np.corrcoef(z[:-1], z[1:])[0, 1]
    assert rho == pytest.approx(math.exp(-a * 0.05), abs=5e-3)
