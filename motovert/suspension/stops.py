"""Bump stops and top-out springs: stiff springs that only act past a clearance.

A bump stop of stiffness ``k`` [N/m] touches after ``clearance`` [m] of compression from
the static ride position and then pushes the ends apart with ``k (d - clearance)``; a
top-out spring of stiffness ``k_top`` touches after ``extension_clearance`` [m] of
extension and pulls them together with ``k_top (-d - extension_clearance)`` (d is the
compression).  Both clearances are > 0, so the static position is free of either and
its tangent is the spring's own.  The force is continuous, its slope jumps at contact:
the nonlinear simulation stops its integrator there (events, see
:mod:`motovert.simulate.nonlinear`) so that no step straddles the corner.
"""

from dataclasses import dataclass

import numpy as np

from motovert._validate import check_positive
from motovert.errors import ParameterError

__all__ = ["BumpStop"]


@dataclass(frozen=True)
class BumpStop:
    """A bump stop in compression, optionally a top-out spring in extension.

    Parameters
    ----------
    clearance : float
        Compression travel from the static position before the stop touches [m], > 0.
    k : float
        Stop stiffness [N/m], > 0.
    extension_clearance : float, optional
        Extension travel from the static position before the top-out spring touches
        [m], > 0 (with ``k_top``).
    k_top : float, optional
        Top-out stiffness [N/m], > 0 (with ``extension_clearance``).
    where : str, optional
        The table it came from (``"bump_stops.front"``), for messages.

    Examples
    --------
    >>> stop = BumpStop(0.05, 1e5, extension_clearance=0.02, k_top=2e5)
    >>> round(stop.force(0.06), 6), stop.force(0.0), round(stop.force(-0.03), 6)
    (1000.0, 0.0, -2000.0)
    """

    clearance: float
    k: float
    extension_clearance: float = None
    k_top: float = None
    where: str = "bump stop"

    def __post_init__(self):
        w = self.where
        set_ = object.__setattr__
        set_(self, "clearance", check_positive(self.clearance, f"{w}.clearance", "m",
                                               label="bump-stop clearance"))
        set_(self, "k", check_positive(self.k, f"{w}.k", "N/m", label="bump-stop stiffness"))
        if (self.extension_clearance is None) != (self.k_top is None):
            raise ParameterError(f"{w}: a top-out spring needs both extension_clearance [m] and "
                                 "k_top [N/m] (or neither)")
        if self.k_top is not None:
            set_(self, "extension_clearance", check_positive(
                self.extension_clearance, f"{w}.extension_clearance", "m",
                label="top-out clearance"))
            set_(self, "k_top", check_positive(self.k_top, f"{w}.k_top", "N/m",
                                               label="top-out stiffness"))

    def force(self, compression):
        """Force pushing the ends apart [N] at a compression d [m] from static."""
        if compression > self.clearance:
            return self.k * (compression - self.clearance)
        if self.k_top is not None and -compression > self.extension_clearance:
            return -self.k_top * (-compression - self.extension_clearance)
        return 0.0

    def evaluate(self, compression):
        """:meth:`force` over an array of compressions [m]."""
        d = np.asarray(compression, dtype=float)
        out = self.k * np.maximum(d - self.clearance, 0.0)
        if self.k_top is not None:
            out = out - self.k_top * np.maximum(-d - self.extension_clearance, 0.0)
        return out

    def thresholds(self):
        """``[(side, compression at contact [m])]``: ``("bump", c)`` and ``("top_out", -e)``."""
        out = [("bump", self.clearance)]
        if self.k_top is not None:
            out.append(("top_out", -self.extension_clearance))
        return out

    def to_dict(self):
        """The TOML table's keys."""
        out = {"clearance": self.clearance, "k": self.k}
        if self.k_top is not None:
            out.update(extension_clearance=self.extension_clearance, k_top=self.k_top)
        return out
