"""The ISO 8608 random road as a road profile, with its exact slope, for time simulation."""

__all__ = ["RandomRoad"]

import math
import secrets
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from motovert.errors import InputError
from motovert.excitation.iso8608 import gd_n0
from motovert.excitation.profile import Profile
from motovert.excitation.synthesis import harmonic_components, harmonic_sum


@dataclass(frozen=True, init=False, repr=False, eq=False)
class RandomRoad(Profile):
    """An ISO 8608 random road by harmonic superposition, with its exact slope.

    ``r(x) = sum_i A_i cos(2 pi n_i x + phi_i)`` with the spatial frequencies n_i and
    amplitudes ``A_i = sqrt(2 Gd(n_i) dn_i)`` of
    :func:`~motovert.excitation.synthesis.harmonic_components`
    and phases phi_i uniform on [0, 2 pi) from ``numpy.random.default_rng(seed)``: the
    same road as :func:`motovert.excitation.synthesis.harmonic_profile` with the same arguments.

    Parameters
    ----------
    road_class : str or float, optional
        ISO 8608 class "A".."H" (default "C") or a value of Gd(n0) [m^3].
    seed : int, optional
        Seed of the phases.  ``None`` draws one at random and stores it, so
        :meth:`to_dict` always rebuilds the same road.
    band : (float, float), optional
        Spatial frequency band (n1, n2) [cycles/m] (default 0.01 to 10).
    n_waves : int, optional
        Number of cosines (default 1000, log-spaced).
    bound : {"mean", "lower", "upper"}, optional
        Which Gd(n0) of the class (default its geometric mean; see
        :func:`motovert.excitation.iso8608.gd_n0`).

    Notes
    -----
    The road is continuous with a continuous slope everywhere, is not zero at x = 0,
    and never ends (``x_end`` is inf).  Its ensemble variance is
    :func:`motovert.excitation.iso8608.band_variance` of the band.

    Examples
    --------
    >>> road = RandomRoad("C", seed=1, n_waves=200)
    >>> x = np.linspace(0.0, 50.0, 11)
    >>> from motovert.road import harmonic_profile
    >>> bool(np.allclose(road.height(x), harmonic_profile(x, "C", seed=1, n_waves=200)))
    True
    """

    kind: ClassVar[str] = "iso"
    road_class: object
    seed: int
    band: tuple
    n_waves: int
    bound: str

    def __init__(self, road_class="C", seed=0, band=(0.01, 10.0), n_waves=1000, bound="mean"):
        gd = gd_n0(road_class, bound)
        n, amplitude = harmonic_components(gd, band, n_waves)
        if seed is None:
            seed = secrets.randbits(32)
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise InputError(f"random road seed must be an integer >= 0, got {seed!r}")
        phase = np.random.default_rng(int(seed)).uniform(0.0, 2 * np.pi, n.size)
        label = road_class.strip().upper() if isinstance(road_class, str) else float(road_class)
        values = {"road_class": label, "seed": int(seed),
                  "band": (float(band[0]), float(band[1])), "n_waves": int(n_waves),
                  "bound": bound, "gd_n0": float(gd), "_n": n,
                  "_amplitude": amplitude, "_phase": phase}
        for name, value in values.items():
            object.__setattr__(self, name, value)

    @property
    def x_end(self):
        return math.inf

    @property
    def spatial_frequencies(self):
        """The n_i of the cosines [cycles/m]."""
        return self._n.copy()

    def to_dict(self):
        return {"kind": self.kind, "road_class": self.road_class, "seed": self.seed,
                "band": list(self.band), "n_waves": self.n_waves, "bound": self.bound}

    def temporal_content(self, speed):
        """n_max V: the frequency of the fastest wave at the wheel."""
        n_max = float(np.max(self._n))
        return n_max * speed, f"the ISO 8608 road's fastest wave ({n_max:.4g} cycles/m)"

    def height_and_slope(self, x):
        """Height r [m] and slope dr/dx [-] at the distances x [m], from one set of angles.

        :func:`motovert.excitation.synthesis.harmonic_sum`: rows (the last axis) of evenly spaced
        distances take its fast path of one complex matrix product per block of samples.
        """
        return harmonic_sum(x, self._n, self._amplitude, self._phase, slope=True)

    def _height(self, x):
        return self.height_and_slope(x)[0]

    def _slope(self, x):
        return self.height_and_slope(x)[1]

    def __repr__(self):
        return (f"RandomRoad(road_class={self.road_class!r}, seed={self.seed}, "
                f"band={self.band}, n_waves={self.n_waves}, bound={self.bound!r})")
