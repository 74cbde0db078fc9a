"""Ride metrics on an ISO 8608 road and their analytic parameter gradients (Lyapunov).

The metrics are those of :func:`motovert.ride.ride_response`: the ISO 2631-1
Wk-weighted RMS acceleration at the model's comfort point, the RMS suspension travel
at each end and the dynamic tyre-load ratio ``sigma_F / F_static`` per wheel, for a
road of waviness 2 (ISO 8608) seen at the speed V.  They are computed as the ride's
Lyapunov method computes them: the road velocity is white noise of intensity
``W = 2 pi^2 n0^2 Gd(n0) V``, the rear wheel sees the front road through a Pade delay
of ``tau = wheelbase / V``, and for the velocity-driven system ``(A, B, C A^-1)``
(a relative output has static gain zero) ``A P + P A' + W B B' = 0`` gives
``E[y^2] = C A^-1 P A^-T C'``.  The comfort point's acceleration enters through the
Wk filter (strictly proper), so an acceleration that follows the road velocity
directly (springs on the road, no unsprung mass) still has a finite weighted RMS: the
filter state is shifted by ``Bw E r`` to absorb the direct term ``E r'``.

Gradients are exact for this formulation: the matrices' derivatives come from the
symbolic model (:mod:`motovert.analysis.derivatives`), the chain rule is carried by
:mod:`motovert.analysis.dual`, the Pade block is ``(A1 / tau, B1 / tau, C1, D1)`` so
that ``d/dtau`` is closed-form, and the Lyapunov equation is differentiated::

    A dP + dP A' = -(dA P + P dA' + W (dB B' + B dB'))

(one more Lyapunov solve per parameter).  The Pade order is held at the value the
ride's own rule picks (:func:`motovert.lti.pade_order_for`), at least
:data:`PADE_ORDER_MIN`: it is a discrete choice, not a function of the parameters.
At low speed the order is high (36 at 4 m/s on the motorcycle) and the Pade
coefficients lose digits: the metrics then agree with the exact delay of the spectral
ride to ~1e-4 instead of ~5e-7 at 20 m/s.
"""

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.linalg as sla

from motovert import road as iso8608
from motovert._validate import check_positive
from motovert.analysis import dual
from motovert.analysis.derivatives import (
    check_equilibrium_reference,
    model_derivatives,
    require_symbolic_outputs,
)
from motovert.analysis.ride_spectral import overflow_guard
from motovert.comfort import comfort_point_of, weighting_realisation
from motovert.errors import InputError, UnstableSystemError
from motovert.lti import pade_delay, pade_order_for

__all__ = ["RideGradient", "RideMetrics", "travel_outputs", "tyre_outputs"]

#: Lowest Pade order of the delay.  The ride's Lyapunov rule (order >= 10, and
#: ``omega_max tau + 1`` for the fastest pole) follows the vehicle's poles; a comfort
#: point that follows the road velocity directly (springs on the road) keeps the
#: delay's error up to the Wk filter's band, and order 20 matches the refined spectral
#: a_w to 5e-7 (half car and motorcycle at 20 and 40 m/s), where order 10 is 0.14 % off.
PADE_ORDER_MIN = 20

#: The suspension-travel outputs a ride metric is reported for (a one-wheel model: travel).
TRAVEL_OUTPUTS = ("travel_front", "travel_rear", "travel")


def travel_outputs(model):
    """The model's suspension-travel outputs among :data:`TRAVEL_OUTPUTS`."""
    return [o for o in TRAVEL_OUTPUTS if o in model.outputs]


def tyre_outputs(model):
    """``{wheel: output}`` of the tyre forces (``tire_force_front`` -> ``front``)."""
    return {(o[len("tire_force"):].lstrip("_") or "wheel"): o
            for o in model.output_names if o.startswith("tire_force")}


@dataclass(frozen=True)
class RideMetrics:
    """Ride metrics and their gradients for one parameter set.

    Attributes
    ----------
    value : dict of str -> float
        ``weighted_acc_wk`` [m/s^2], each travel output's RMS [m],
        ``tire_load_ratio_<wheel>`` [-] and ``tire_load_ratio`` (the largest) [-].
    grad : dict of str -> ndarray
        ``d value / d p`` for p in ``wrt`` [unit of the value / unit of p].
    wrt : list of str
    pade_order : int or None
    """

    value: dict
    grad: dict
    wrt: list
    pade_order: int | None


@lru_cache(maxsize=4)
def _wk():
    Aw, Bw, Cw, Dw = weighting_realisation("Wk")
    assert not Dw.any(), "the Wk filter is strictly proper"
    return Aw, Bw, Cw


@lru_cache(maxsize=64)
def _unit_pade(order):
    """The Pade delay of tau = 1 s; ``(A1 / tau, B1 / tau, C1, D1)`` realises any tau."""
    return pade_delay(1.0, order)


def _lyapunov_solver(A):
    """(``Q -> X`` with ``A X + X A' + Q = 0``, eigenvalues of A): one real Schur form
    ``A = U T U'`` serves every right side (LAPACK trsyl on ``T Y + Y T' = -U' Q U``)."""
    T, U = sla.schur(A, output="real")
    trsyl = sla.get_lapack_funcs("trsyl", (T,))

    def solve(Q):
        Y, scale, info = trsyl(T, T, -(U.T @ Q @ U), tranb="T")
        if info < 0:
            raise np.linalg.LinAlgError(f"trsyl argument {-info} is illegal")
        X = U @ (Y * scale) @ U.T  # info 1: perturbed eigenvalues, still the best solution
        return (X + X.T) / 2

    return solve, _quasi_triangular_eigenvalues(T)


def _quasi_triangular_eigenvalues(T):
    """Eigenvalues of a real Schur form: its 1 x 1 and 2 x 2 diagonal blocks."""
    lam, i, n = [], 0, T.shape[0]
    while i < n:
        if i + 1 < n and T[i + 1, i] != 0:
            a, b, c, d = T[i, i], T[i, i + 1], T[i + 1, i], T[i + 1, i + 1]
            root = np.sqrt(complex(((a - d) / 2) ** 2 + b * c))
            lam += [(a + d) / 2 + root, (a + d) / 2 - root]
            i += 2
        else:
            lam.append(complex(T[i, i]))
            i += 1
    return np.array(lam)


class RideGradient:
    """Ride metrics of one model on one road at one speed, with analytic gradients.

    Parameters
    ----------
    model : VehicleModel
    road_class : str
        ISO 8608 class "A".."H" (its geometric-mean Gd(n0)).
    speed : float
        Forward speed V [m/s], > 0.
    pade_order : int, optional
        Order of the Pade delay (default the ride's rule, see the module docstring).
    """

    def __init__(self, model, road_class="C", speed=20.0, pade_order=None):
        require_symbolic_outputs(model)  # before the modal work that precedes the ride's
        self.pade_order = pade_order
        self.model = model
        self.road_class = iso8608.road_class(road_class).name
        self.speed = check_positive(speed, "V", "m/s", label="forward speed", error=InputError)
        self.gd_n0 = float(iso8608.gd_n0(self.road_class, "mean"))
        self.intensity = float(iso8608.white_velocity_intensity(self.gd_n0, self.speed))
        self.comfort = comfort_point_of(model)
        if self.comfort not in model.outputs:
            raise InputError(f"{model.name} has no output {self.comfort!r} (the comfort "
                             "point, a vertical acceleration [m/s^2]) for weighted_acc_wk")
        self.travels = travel_outputs(model)
        self.tyres = tyre_outputs(model)
        self.plain = self.travels + list(self.tyres.values())
        self.outputs = self.plain + [self.comfort]
        roads = model.road_inputs
        if len(roads) not in (1, 2):
            raise InputError(f"{model.name} has road inputs {roads}: the ride metrics need one "
                             "road or a front and a rear road")
        self.rear = None if len(roads) == 1 else next(
            (i for i, r in enumerate(roads) if "rear" in r), 1)

    def check(self, values):
        """Validate a parameter set through the model (ranges, well-posedness, reference)."""
        check_equilibrium_reference(self.model, self.model.numeric(dict(values)))

    def evaluate(self, values, wrt=()):
        """Metrics and their gradients with respect to the parameters ``wrt``.

        Parameters
        ----------
        values : mapping of str -> float
            Every parameter of the model [SI].
        wrt : sequence of str
            Parameters to differentiate by.

        Returns
        -------
        RideMetrics
        """
        # a speed far outside a road's (1e308 m/s) overflows the Pade blocks: bad input
        with overflow_guard(self.speed, self.gd_n0, 2.0, None, None):
            return self._evaluate(values, list(wrt))

    def _evaluate(self, values, wrt):
        md = model_derivatives(self.model, values, self.outputs, wrt)

        def d(key):
            return dual.Dual(md.value[key], md.deriv[key])

        M, Cm, K, Er, Ev = (d(k) for k in ("M", "C", "K", "E_road", "E_road_vel"))
        n = M.shape[0]
        Minv = dual.inv(M)
        G = Minv @ Ev
        A = dual.block([[np.zeros((n, n)), np.eye(n)], [-(Minv @ K), -(Minv @ Cm)]])
        B = dual.vstack([G, Minv @ (Er - Cm @ G)])
        rows = {o: self._rows(d, o, Minv, K, Cm, G, Er) for o in self.outputs}
        for o in self.plain:
            self._check_direct(o, rows[o][2], values, wrt)
        A, B, C, D = self._weighted(A, B, rows)
        order = None
        if self.rear is not None:
            wb = d("wheelbase")[0, 0]
            tau = float(wb.v) / self.speed
            order = self.pade_order or pade_order_for(
                tau, np.abs(np.linalg.eigvals(A.v[:2 * n, :2 * n])).max(),
                minimum=PADE_ORDER_MIN)
            A, B, C, D = self._delay(A, B, C, D, wb, order)
        var = self._variances(A, B, C, D)
        return self._metrics(var, d("static"), wrt, order)

    # -- the state space -----------------------------------------------------------------
    @staticmethod
    def _rows(d, o, Minv, K, Cm, G, Er):
        """(C row, D row, E row) of output ``o`` in the road-displacement form."""
        Yq, Yqd, Yqdd, Yr, Yrv = (d(f"{o}:{k}") for k in ("q", "qd", "qdd", "road",
                                                           "road_vel"))
        C = dual.hstack([Yq - Yqdd @ Minv @ K, Yqd - Yqdd @ Minv @ Cm])
        D = Yqd @ G + Yqdd @ Minv @ (Er - Cm @ G) + Yr
        E = Yqdd @ G + Yrv  # the coefficient of the road velocity: improper part
        return C, D, E

    def _check_direct(self, output, E, values, wrt):
        scale = 1.0 + np.abs(E.v).max(initial=0.0)
        if np.any(np.abs(E.v) > 1e-12 * scale):
            raise InputError(f"{self.model.name} output {output} follows the road velocity "
                             "directly (tyre damping): its RMS on an ISO 8608 road is "
                             "infinite; set the tyre damping to 0")
        moved = [p for k, p in enumerate(wrt) if np.any(E.d[k] != 0)]
        if moved:
            raise InputError(f"{self.model.name} output {output} gets an infinite RMS on an "
                             f"ISO 8608 road once {', '.join(moved)} > 0 (tyre damping): "
                             f"it has no derivative with respect to {', '.join(moved)}")

    def _weighted(self, A, B, rows):
        """Append the Wk filter driven by the comfort point; rows: plain outputs, then a_w."""
        Aw, Bw, Cw = _wk()
        Cc, Dc, Ec = rows[self.comfort]
        nx, nw = A.shape[0], Aw.shape[0]
        A = dual.block([[A, np.zeros((nx, nw))], [Bw @ Cc, Aw]])
        # filter state shifted by Bw Ec r: the direct road-velocity term stays proper
        B = dual.vstack([B, Aw @ Bw @ Ec + Bw @ Dc])
        C = dual.vstack([dual.hstack([rows[o][0], np.zeros((1, nw))]) for o in self.plain]
                        + [dual.constant(np.hstack([np.zeros((1, nx)), Cw]), A.d.shape[0])])
        D = dual.vstack([rows[o][1] for o in self.plain] + [Cw @ Bw @ Ec])
        return A, B, C, D

    def _delay(self, A, B, C, D, wheelbase, order):
        """One road: the rear column through the Pade delay ``(A1/tau, B1/tau, C1, D1)``."""
        A1, B1, C1, D1 = _unit_pade(order)
        inv_tau = dual.Dual(self.speed / wheelbase.v,
                            -self.speed * wheelbase.d / wheelbase.v ** 2)
        Ap, Bp = dual.constant(A1, inv_tau.d.shape[0]) * inv_tau, dual.constant(
            B1, inv_tau.d.shape[0]) * inv_tau
        front = 1 - self.rear
        bf, br = B[:, [front]], B[:, [self.rear]]
        nx, npd = A.shape[0], A1.shape[0]
        A = dual.block([[A, br @ C1], [np.zeros((npd, nx)), Ap]])
        B = dual.vstack([bf + br @ D1, Bp])
        C = dual.hstack([C, D[:, [self.rear]] @ C1])
        D = D[:, [front]] + D[:, [self.rear]] @ D1
        return A, B, C, D

    def _variances(self, A, B, C, D):
        """Variances of the velocity-driven outputs and their derivatives, (n_out,)."""
        solve, poles = _lyapunov_solver(A.v)
        if np.any(poles.real >= -1e-9 * np.abs(poles)):
            lam = poles[np.argmax(poles.real)]
            raise UnstableSystemError(f"{self.model.name} has an unstable or undamped mode "
                                      f"(pole {lam:.4g} rad/s): no finite ride RMS")
        Ai = dual.inv(A)
        Cv = C @ Ai
        gain = D.v - Cv.v @ B.v
        scale = np.abs(D.v) + np.abs(C.v) @ np.abs(Ai.v) @ np.abs(B.v)
        # the last row, a_w, is relative by construction: Wk(0) = 0 (a high-pass)
        bad = np.flatnonzero(np.abs(gain[:-1, 0]) > 1e-8 * scale[:-1, 0])
        if bad.size:
            raise InputError(f"{self.model.name}: output {self.plain[bad[0]]} follows the "
                             "road at low frequency (static gain not zero): no finite RMS")
        W = self.intensity
        P = solve(W * (B.v @ B.v.T))
        var = np.einsum("ij,jk,ik->i", Cv.v, P, Cv.v)
        dvar = np.empty((A.d.shape[0], var.size))
        for k in range(A.d.shape[0]):
            dA, dB = A.d[k], B.d[k]
            dP = solve(dA @ P + P @ dA.T + W * (dB @ B.v.T + B.v @ dB.T))
            dvar[k] = (2 * np.einsum("ij,jk,ik->i", Cv.d[k], P, Cv.v)
                       + np.einsum("ij,jk,ik->i", Cv.v, dP, Cv.v))
        return var, dvar

    def _metrics(self, var, static, wrt, order):
        v, dv = var
        rms = np.sqrt(np.clip(v, 0.0, None))
        drms = dv / (2 * rms)
        value, grad = {}, {}
        names = self.plain + ["weighted_acc_wk"]
        for i, name in enumerate(names):
            value[name], grad[name] = float(rms[i]), drms[:, i]
        for k, (wheel, o) in enumerate(self.tyres.items()):
            i = self.plain.index(o)
            F = static.v[len(self.travels) + k, 0]
            dF = static.d[:, len(self.travels) + k, 0] * np.sign(F)
            F = abs(F)
            key = f"tire_load_ratio_{wheel}"
            value[key] = rms[i] / F
            grad[key] = (drms[:, i] * F - rms[i] * dF) / F ** 2
        for o in self.tyres.values():
            value.pop(o), grad.pop(o)
        if self.tyres:
            worst = max((f"tire_load_ratio_{w}" for w in self.tyres), key=value.get)
            value["tire_load_ratio"], grad["tire_load_ratio"] = value[worst], grad[worst]
        return RideMetrics({k: float(x) for k, x in value.items()}, grad, list(wrt), order)
