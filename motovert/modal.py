"""Modal analysis: undamped and damped modes, named after their dominant coordinate.

Undamped modes solve the generalised eigenproblem ``K phi = omega^2 M phi``.
Damped modes are the eigenvalues ``lambda`` of the first-order state matrix:
natural frequency ``|lambda| / 2 pi`` [Hz], damped frequency ``Im(lambda) / 2 pi``
[Hz], damping ratio ``-Re(lambda) / |lambda|``.  Each mode is named (bounce,
pitch, front hop, rear hop ...) after the coordinate holding most of its kinetic
energy (:func:`energy_shares`; a repeated name is counted, ``"pitch 2"``), and says
when that name alone misleads: ``mixed`` when no coordinate holds half the energy,
``overdamped`` when it does not oscillate.  Each undamped mode gets the damped
eigenvalues whose eigenvectors project most on it.
"""

from dataclasses import dataclass

import numpy as np

from motovert.analysis.modal_batch import ModalBatch, modal_batch
from motovert.errors import ConvergenceError
from motovert.graph import state_matrix

__all__ = ["Mode", "ModalResult", "modal_analysis", "energy_shares", "MODE_NAMES",
           "MIXED_SHARE", "modal_batch", "ModalBatch"]

#: Mode names by dominant coordinate; other coordinates name their mode after themselves.
MODE_NAMES = {"z_s": "bounce", "theta": "pitch", "z_uf": "front hop", "z_ur": "rear hop",
              "z_u": "wheel hop", "z_r": "rider"}


@dataclass(frozen=True)
class Mode:
    """One mode of vibration.

    Attributes
    ----------
    name : str
    undamped_frequency_hz : float
        ``sqrt(eig(K, M)) / 2 pi`` [Hz].
    natural_frequency_hz : float
        ``|lambda| / 2 pi`` of the damped eigenvalue [Hz].
    damped_frequency_hz : float
        ``Im(lambda) / 2 pi`` [Hz] (0 for an overdamped mode).
    damping_ratio : float
        ``-Re(lambda) / |lambda|`` [-] (for an overdamped pair from both real roots).
    shape : dict of str -> float
        Undamped mode shape in physical coordinates, largest component +1.
    eigenvalues : tuple of complex
        The two damped eigenvalues [rad/s] of this mode (a conjugate pair, or two real
        roots for an overdamped mode).
    energy : dict of str -> float
        Each coordinate's share of the mode's kinetic energy [-] (:func:`energy_shares`).
    """

    name: str
    undamped_frequency_hz: float
    natural_frequency_hz: float
    damped_frequency_hz: float
    damping_ratio: float
    shape: dict
    eigenvalues: tuple
    energy: dict = None

    @property
    def overdamped(self):
        """True if the mode does not oscillate: two real eigenvalues (damping ratio >= 1)."""
        return all(abs(complex(x).imag) == 0 for x in self.eigenvalues)

    @property
    def mixed(self):
        """True if no coordinate holds at least :data:`MIXED_SHARE` of the kinetic energy."""
        return bool(self.energy) and max(self.energy.values()) < MIXED_SHARE

    @property
    def character(self):
        """``"overdamped"``, ``"mixed"``, both, or ``""``: what the name alone does not say."""
        return ", ".join(w for w, flag in (("mixed", self.mixed),
                                            ("overdamped", self.overdamped)) if flag)

    def to_dict(self):
        return {"name": self.name, "undamped_frequency_hz": self.undamped_frequency_hz,
                "natural_frequency_hz": self.natural_frequency_hz,
                "damped_frequency_hz": self.damped_frequency_hz,
                "damping_ratio": self.damping_ratio, "shape": dict(self.shape),
                "energy": dict(self.energy or {}), "mixed": self.mixed,
                "overdamped": self.overdamped}


@dataclass(frozen=True)
class ModalResult:
    """Modes of one model and parameter set, sorted by natural frequency."""

    model: str
    params: str
    coordinates: list
    modes: list

    def to_dict(self):
        return {"model": self.model, "params": self.params,
                "modes": [m.to_dict() for m in self.modes]}

    def mode(self, name):
        """The mode called ``name``."""
        for m in self.modes:
            if m.name == name:
                return m
        raise KeyError(f"no mode {name!r}; modes: {[m.name for m in self.modes]}")

    def table(self):
        """A readable text table of the modes."""
        width = max([12, *(len(m.name) + 2 for m in self.modes)])
        head = (f"{'mode':<{width}}{'undamped [Hz]':>15}{'natural [Hz]':>14}"
                f"{'damped [Hz]':>13}{'zeta [-]':>10}  shape ({', '.join(self.coordinates)})")
        lines = [f"modes of {self.model} ({self.params})", head]
        for m in self.modes:
            shape = ", ".join(f"{m.shape[c]:+.3f}" for c in self.coordinates)
            note = f"  [{m.character}]" if m.character else ""
            lines.append(f"{m.name:<{width}}{m.undamped_frequency_hz:>15.3f}"
                         f"{m.natural_frequency_hz:>14.3f}{m.damped_frequency_hz:>13.3f}"
                         f"{m.damping_ratio:>10.3f}  {shape}{note}")
        return "\n".join(lines)

    __str__ = table

    def plot(self, ax=None):
        """Bar chart of the mode shapes; returns the matplotlib Figure (``ax``: draw there)."""
        from motovert.plotting import mode_shape_plot

        return mode_shape_plot(self, ax=ax)


def _normalise(vector):
    k = int(np.argmax(np.abs(vector)))
    return vector / vector[k]


def generalised_eigh(K, M):
    """``K phi = w2 M phi`` for symmetric K and positive definite M, M-orthonormal phi.

    The Cholesky reduction of LAPACK's ``sygv`` (what ``scipy.linalg.eigh(K, M)`` calls),
    in numpy: ``M = L L^T``, eigenvectors y of ``L^-1 K L^-T``, ``phi = L^-T y``.
    """
    L = np.linalg.cholesky(M)
    A = np.linalg.solve(L, np.linalg.solve(L, K).T).T
    w2, y = np.linalg.eigh((A + A.T) / 2)
    return w2, np.linalg.solve(L.T, y)


def _assignment(fractions):
    """Rows and columns of the assignment maximising the summed fractions.

    Exhaustive for up to 6 modes (at most 720 permutations: faster than importing
    scipy.optimize, which a cold ``motovert modes`` would otherwise wait for); the
    Hungarian method of :func:`scipy.optimize.linear_sum_assignment` beyond.
    """
    n_rows, n_cols = fractions.shape
    if n_rows == n_cols <= 6:
        from itertools import permutations

        best = max(permutations(range(n_cols)),
                   key=lambda p: sum(fractions[r, c] for r, c in enumerate(p)))
        return np.arange(n_rows), np.array(best)
    from scipy.optimize import linear_sum_assignment

    return linear_sum_assignment(-fractions)


def energy_shares(M, phi):
    """Kinetic-energy share of each coordinate in each mode: columns of ``phi`` are modes.

    The kinetic energy of a mode is ``T = w^2 phi^T M phi / 2``; coordinate i holds
    ``phi_i (M phi)_i / (phi^T M phi)`` of it (``m_i phi_i^2 / sum`` for a diagonal
    M).  The shares of a mode sum to 1; with inertial coupling a share can be slightly
    negative.  Returns an array (n_modes, n_coordinates).
    """
    with np.errstate(all="ignore"):  # non-finite shares are reported by the caller
        shares = (phi * (M @ phi)) / np.einsum("im,ij,jm->m", phi, M, phi)
    return shares.T


#: A mode is "mixed" when its dominant coordinate holds less than this share of its
#: kinetic energy: no one coordinate then describes it.
MIXED_SHARE = 0.5


def mode_names(coordinates, shares):
    """Each mode named after the coordinate holding most of its kinetic energy.

    Names need not be unique by physics (a rider on a seat can add a second
    pitch-dominated mode): a repeated name gets a count in frequency order,
    ``"pitch"``, ``"pitch 2"``.
    """
    names, seen = [], {}
    for row in shares:
        base = MODE_NAMES.get(coordinates[int(np.argmax(row))],
                              coordinates[int(np.argmax(row))])
        seen[base] = seen.get(base, 0) + 1
        names.append(base if seen[base] == 1 else f"{base} {seen[base]}")
    return names


def damped_groups(M, C, K, phi):
    """The damped eigenvalues, two per undamped mode, matched by modal projection.

    Each eigenvector's displacement part ``v`` is projected on the mass-normalised
    undamped modes, ``eta = phi^T M v``; ``|eta_j|^2 / sum |eta|^2`` is how much of
    it is undamped mode j.  Complex roots come in conjugate pairs (one underdamped
    mode each); real roots (overdamped modes) are paired by their dominant undamped
    mode.  The groups are then assigned to the undamped modes maximising the total
    projection.  Returns, per undamped mode in ``phi``'s order, its two roots.
    """
    n = M.shape[0]
    lam, vec = np.linalg.eig(state_matrix(M, C, K, np.linalg.inv(M)))
    scale = np.abs(lam).max(initial=1.0)
    with np.errstate(all="ignore"):
        eta = np.abs(phi.T @ M @ vec[:n, :]) ** 2
        projection = (eta / eta.sum(axis=0)).T  # (2n roots, n modes)
    if not np.all(np.isfinite(projection)):
        raise np.linalg.LinAlgError("non-finite modal projection")
    groups = [((lam[i], np.conj(lam[i])), projection[i])
              for i in np.flatnonzero(lam.imag > 1e-9 * scale)]
    real = np.flatnonzero(np.abs(lam.imag) <= 1e-9 * scale)
    real = list(real[np.argsort(lam[real].real)])
    by_mode = {}
    for i in real:
        by_mode.setdefault(int(np.argmax(projection[i])), []).append(i)
    leftovers = []
    for idx in by_mode.values():
        while len(idx) >= 2:
            i, j = idx.pop(0), idx.pop(-1)
            groups.append(((lam[i], lam[j]), projection[i] + projection[j]))
        leftovers += idx
    leftovers.sort(key=lambda i: lam[i].real)
    while len(leftovers) >= 2:
        i, j = leftovers.pop(0), leftovers.pop(0)
        groups.append(((lam[i], lam[j]), projection[i] + projection[j]))
    if len(groups) != n:
        raise np.linalg.LinAlgError("the eigenvalues do not form one pair per mode")
    rows, cols = _assignment(np.array([p for _, p in groups]))
    matched = [None] * n
    for r, c in zip(rows, cols, strict=True):
        matched[c] = groups[r][0]
    return matched


def modal_analysis(model, params=None):
    """Undamped and damped modes of a model for one parameter set.

    Parameters
    ----------
    model : VehicleModel or str
    params : str, path, mapping or ParameterSet, optional

    Returns
    -------
    ModalResult

    Examples
    --------
    >>> from motovert.modal import modal_analysis
    >>> result = modal_analysis("quarter_car", "sport")
    >>> [m.name for m in result.modes]
    ['bounce', 'wheel hop']
    """
    from motovert.models import as_model

    model = as_model(model)
    pset = model.params(params)
    numeric = model.numeric(pset)
    M, C, K = numeric.M, numeric.C, numeric.K
    coords = model.coordinates
    extreme = ConvergenceError(f"the modes of {model.name} ({pset.name}) cannot be computed: "
                               "the parameters are too extreme for double precision "
                               "(check masses, inertia and stiffnesses)")
    try:
        w2, phi = generalised_eigh(K, M)
        groups = damped_groups(M, C, K, phi)
    except (np.linalg.LinAlgError, ValueError):
        raise extreme from None
    undamped = np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi)
    shares = energy_shares(M, phi)
    if not np.all(np.isfinite(shares)):
        raise extreme
    names = mode_names(coords, shares)
    modes = []
    for i, name in enumerate(names):
        l1, l2 = groups[i]
        wn = float(np.sqrt(abs(l1 * l2)))
        zeta = float(-(l1 + l2).real / (2 * wn)) if wn > 0 else 1.0
        wd = float(abs(l1.imag))
        shape = _normalise(phi[:, i])
        modes.append(Mode(name, float(undamped[i]), wn / (2 * np.pi), wd / (2 * np.pi), zeta,
                          {c: float(v) for c, v in zip(coords, shape, strict=True)},
                          tuple(complex(x) for x in (l1, l2)),
                          {c: float(e) for c, e in zip(coords, shares[i], strict=True)}))
    modes.sort(key=lambda m: m.natural_frequency_hz)
    return ModalResult(model.name, pset.name, coords, modes)
