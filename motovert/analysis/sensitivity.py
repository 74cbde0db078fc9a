"""Analytic sensitivities: elasticities of the modes and the ride metrics to every parameter.

An elasticity is ``d ln y / d ln p = (p / y) dy/dp`` [-]: the percentage change of y
per percent of p.  Everything is differentiated analytically; nothing is perturbed.

Modes (the modes of :func:`motovert.modal.modal_analysis`, by the same names)
    * undamped frequency ``f = sqrt(w2) / 2 pi`` of ``K phi = w2 M phi`` with
      M-normalised ``phi``: ``d w2 = phi' (dK - w2 dM) phi`` (Rayleigh), so
      ``d ln f = d w2 / (2 w2)``;
    * each damped eigenvalue of the state matrix ``A = [[0, I], [-M^-1 K, -M^-1 C]]``
      with right and left eigenvectors ``v, u``: ``d lambda = u^H dA v / (u^H v)``
      (``dA`` from the symbolic ``dM, dC, dK``); a mode's two roots give the natural
      frequency ``wn = sqrt(lambda_1 lambda_2)`` and the damping ratio
      ``zeta = -(lambda_1 + lambda_2) / (2 wn)`` (a conjugate pair or two real roots
      alike), differentiated by the product and quotient rules.

Ride (:mod:`motovert.analysis.ride_gradient`: the differentiated Lyapunov equation)
    ``weighted_acc_wk`` (ISO 2631-1 Wk at the comfort point), ``tire_load_ratio`` (the
    largest over the wheels of ``sigma_F / F_static``; its elasticity is that of the
    wheel that is largest), and the RMS suspension travel ``travel_front``,
    ``travel_rear`` (``travel`` on a one-wheel model).

A parameter whose value is zero (no tyre damping) has no logarithmic derivative: it
is left out and listed in ``zero_params``.  The eigenvalue derivative assumes simple
eigenvalues (distinct modes), which is what a physical vehicle has.
"""

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla

from motovert._defaults import DEFAULT_SPEED_M_S
from motovert.analysis import dual
from motovert.analysis.derivatives import check_equilibrium_reference, model_derivatives
from motovert.analysis.ride_gradient import RideGradient
from motovert.errors import ConvergenceError

__all__ = ["SensitivityResult", "sensitivity", "modal_sensitivity", "QUANTITIES", "METRICS"]

#: The modal quantities differentiated, by their :class:`motovert.modal.Mode` names.
QUANTITIES = ("undamped_frequency_hz", "natural_frequency_hz", "damping_ratio")
#: The ride metrics differentiated (``travel`` stands for the travel of a one-wheel model).
METRICS = ("weighted_acc_wk", "tire_load_ratio", "travel_front", "travel_rear", "travel")


@dataclass(frozen=True)
class SensitivityResult:
    """Elasticities ``d ln y / d ln p`` [-] of the modes and ride metrics of one setup.

    Attributes
    ----------
    model, params : str
    road_class : str
        ISO 8608 road class of the ride metrics.
    speed : float
        Forward speed [m/s].
    parameters : list of str
        The parameters differentiated by (the non-zero ones).
    modes : dict
        ``{mode: {quantity: {param: elasticity}}}``.
    ride : dict
        ``{metric: {param: elasticity}}``.
    values : dict
        ``{"modes": {mode: {quantity: value}}, "ride": {metric: value}}``.
    zero_params : list of str
        Parameters at zero, without an elasticity.
    """

    model: str
    params: str
    road_class: str
    speed: float
    parameters: list
    modes: dict
    ride: dict
    values: dict = field(repr=False)
    zero_params: list = field(default_factory=list)

    def to_dict(self):
        """JSON-ready dict (the ``motovert sensitivity --json`` payload)."""
        return {"model": self.model, "params": self.params, "road_class": self.road_class,
                "speed_m_s": self.speed, "parameters": list(self.parameters),
                "zero_params": list(self.zero_params),
                "modes": {m: {q: dict(e) for q, e in qs.items()} for m, qs in self.modes.items()},
                "ride": {k: dict(e) for k, e in self.ride.items()},
                "values": {"modes": {m: dict(q) for m, q in self.values["modes"].items()},
                           "ride": dict(self.values["ride"])}}

    def rows(self):
        """``[(label, {param: elasticity})]``: one row per mode quantity and ride metric."""
        short = {"undamped_frequency_hz": "f undamped", "natural_frequency_hz": "f natural",
                 "damping_ratio": "zeta"}
        out = [(f"{m}: {short[q]}", e) for m, qs in self.modes.items() for q, e in qs.items()]
        return out + [(f"ride: {k}", e) for k, e in self.ride.items()]

    def table(self):
        """A readable text table: rows are quantities, columns parameters."""
        rows = self.rows()
        width = max(len(label) for label, _ in rows) + 2
        cols = self.parameters
        cw = max(8, *(len(p) + 2 for p in cols))
        lines = [f"elasticities d ln y / d ln p of {self.model} ({self.params}); ride on ISO "
                 f"8608 road {self.road_class} at {self.speed:g} m/s",
                 f"{'':<{width}}" + "".join(f"{p:>{cw}}" for p in cols)]
        for label, e in rows:
            lines.append(f"{label:<{width}}" + "".join(f"{e[p]:>{cw}.3f}" for p in cols))
        if self.zero_params:
            lines.append(f"at zero, no elasticity: {', '.join(self.zero_params)}")
        return "\n".join(lines)

    __str__ = table

    def plot(self, ax=None):
        """Heat map of the elasticities (see :func:`motovert.plotting.tuning.sensitivity_plot`)."""
        from motovert.plotting.tuning import sensitivity_plot

        return sensitivity_plot(self, ax=ax)


def _elasticities(grad, value, values, wrt):
    return {p: float(values[p] * g / value) if value != 0 else 0.0
            for p, g in zip(wrt, grad, strict=True)}


def modal_sensitivity(model, params=None, wrt=None):
    """Elasticities of every mode's frequencies and damping ratio.

    Parameters
    ----------
    model : VehicleModel or str
    params : optional
        Parameter set.
    wrt : list of str, optional
        Parameters (default every non-zero one).

    Returns
    -------
    (modes, values) : dict, dict
        ``{mode: {quantity: {param: elasticity}}}`` and ``{mode: {quantity: value}}``.
    """
    from motovert.modal import modal_analysis
    from motovert.models import as_model

    model = as_model(model)
    pset = model.params(params)
    numeric = model.numeric(pset)
    check_equilibrium_reference(model, numeric)
    values = pset.to_dict()
    wrt = [p for p in values if values[p] != 0] if wrt is None else list(wrt)
    md = model_derivatives(model, values, [], wrt)
    M, C, K = (dual.Dual(md.value[k], md.deriv[k]) for k in ("M", "C", "K"))
    modal = modal_analysis(model, pset)
    undamped = _undamped_derivatives(M, K)
    damped = _eigenvalue_derivatives(M, C, K)
    modes, out_values = {}, {}
    for mode in modal.modes:
        w2, dw2 = min(undamped, key=lambda u: abs(np.sqrt(max(u[0], 0)) / (2 * np.pi)
                                                   - mode.undamped_frequency_hz))
        (l1, d1), (l2, d2) = _roots(damped, mode.eigenvalues)
        wn = np.sqrt((l1 * l2).real)
        dwn = (d1 * l2 + l1 * d2).real / (2 * wn)
        zeta = -(l1 + l2).real / (2 * wn)
        dzeta = -(d1 + d2).real / (2 * wn) - zeta * dwn / wn
        grads = {"undamped_frequency_hz": (np.sqrt(w2), dw2 / (2 * np.sqrt(w2))),
                 "natural_frequency_hz": (wn, dwn), "damping_ratio": (zeta, dzeta)}
        modes[mode.name] = {q: _elasticities(g, v, values, wrt) for q, (v, g) in grads.items()}
        out_values[mode.name] = {q: float(getattr(mode, q)) for q in QUANTITIES}
    return modes, out_values


def _undamped_derivatives(M, K):
    """``[(w2, d w2)]`` of ``K phi = w2 M phi`` (Rayleigh quotient, M-normalised phi)."""
    w2, phi = sla.eigh(K.v, M.v)
    out = []
    for i in range(w2.size):
        p = phi[:, i]
        out.append((float(w2[i]), np.einsum("i,kij,j->k", p, K.d - w2[i] * M.d, p)))
    return out


def _eigenvalue_derivatives(M, C, K):
    """``[(lambda, d lambda)]`` of the state matrix from its left and right eigenvectors."""
    n = M.shape[0]
    Minv = dual.inv(M)
    A = dual.block([[np.zeros((n, n)), np.eye(n)], [-(Minv @ K), -(Minv @ C)]])
    lam, left, right = sla.eig(A.v, left=True, right=True)
    out = []
    for i in range(lam.size):
        u, v = left[:, i], right[:, i]
        out.append((lam[i], np.einsum("i,kij,j->k", u.conj(), A.d, v) / (u.conj() @ v)))
    return out


def _roots(damped, eigenvalues):
    """The two (lambda, d lambda) of a mode, matched to its eigenvalues (distinct roots)."""
    used, picked = set(), []
    for target in eigenvalues:
        order = sorted(range(len(damped)), key=lambda i: abs(damped[i][0] - target))
        i = next(i for i in order if i not in used)
        if abs(damped[i][0] - target) > 1e-6 * max(abs(target), 1.0):
            raise ConvergenceError(f"eigenvalue {target:.6g} rad/s of the modal analysis not "
                                   "found again for its derivative")
        used.add(i)
        picked.append(damped[i])
    return picked


def sensitivity(model, params=None, *, road_class="C", speed=DEFAULT_SPEED_M_S):
    """Elasticities of the modes and ride metrics to every non-zero parameter.

    Parameters
    ----------
    model : VehicleModel or str
    params : str, path, mapping or ParameterSet, optional
    road_class : str
        ISO 8608 class of the ride metrics (default "C").
    speed : float
        Forward speed V [m/s] (default 20).

    Returns
    -------
    SensitivityResult

    Raises
    ------
    InputError
        Unknown road class, speed <= 0 or NaN, a model not linearised about its
        static equilibrium, a ride output with infinite RMS (tyre damping).

    Examples
    --------
    >>> from motovert.analysis.sensitivity import sensitivity
    >>> s = sensitivity("quarter_car")
    >>> round(s.modes["bounce"]["undamped_frequency_hz"]["k_s"], 2)
    0.44
    >>> round(s.ride["travel"]["c_s"], 9)  # the travel variance is W (m_s + m_u) / (2 c_s)
    -0.5
    """
    from motovert.models import as_model

    model = as_model(model)
    pset = model.params(params)
    values = pset.to_dict()
    wrt = [p for p in values if values[p] != 0]
    gradient = RideGradient(model, road_class, speed)
    modes, mode_values = modal_sensitivity(model, pset, wrt)
    ride = gradient.evaluate(values, wrt)
    keys = [k for k in METRICS if k in ride.value]
    return SensitivityResult(
        model.name, pset.name, gradient.road_class, gradient.speed, wrt, modes,
        {k: _elasticities(ride.grad[k], ride.value[k], values, wrt) for k in keys},
        {"modes": mode_values, "ride": {k: ride.value[k] for k in keys}},
        [p for p in values if values[p] == 0])
