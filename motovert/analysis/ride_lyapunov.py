"""The Lyapunov cross-check of the ride: covariance of the road-displacement state space.

See :mod:`motovert.analysis.ride` for the method (white road velocity for w = 2, the rear
delay as a Pade approximant, the relative outputs through the velocity-driven system).
"""

import numpy as np
import scipy.linalg as sla

from motovert.analysis.ride_results import RideResult
from motovert.analysis.ride_setup import (
    check_poles,
    comfort_fields,
    delays,
    lift_off_verdicts,
    tyre_metrics,
)
from motovert.analysis.weighting import weighting_realisation
from motovert.errors import InputError
from motovert.excitation import iso8608
from motovert.lti import append_rear_delay, pade_order_for, realisation

#: Default order of the Pade delay of the Lyapunov method.
DEFAULT_PADE_ORDER = 10

# --------------------------------------------------------------------------- Lyapunov


def _displacement_system(setup):
    """(A, B, C, D, output names) of the road-displacement form, road columns only."""
    plant = setup.plant
    front, rear, _ = plant.roads
    if front.endswith("_vel"):
        raise InputError(f"the Lyapunov method needs road displacement inputs; {plant.name} "
                         f"has road velocity inputs ({front}); use method='spectral'")
    roads = [front] + ([] if rear is None else [rear])
    if plant.model is not None:
        real = realisation(plant.model, plant.numeric, road="displacement")
        keep = [o for o in setup.outputs if o in real["outputs"]]
        rows = [real["outputs"].index(o) for o in keep]
        cols = [real["inputs"].index(r) for r in roads]
        A, B, C, D = real["A"], real["B"][:, cols], real["C"][rows], real["D"][np.ix_(rows,
                                                                                     cols)]
        return A, B, C, D, keep
    ss = plant.ss
    rows = [plant.outputs.index(o) for o in setup.outputs]
    cols = [plant.inputs.index(r) for r in roads]
    return (np.asarray(ss.A, float), np.asarray(ss.B, float)[:, cols],
            np.asarray(ss.C, float)[rows], np.asarray(ss.D, float)[np.ix_(rows, cols)],
            list(setup.outputs))


def lyapunov_response(setup, common, pade_order, exposure_s):
    """The :class:`RideResult` of the Lyapunov method (w = 2, the rear delay as a Pade
    approximant).
    """
    if setup.waviness != 2.0:
        raise InputError("the Lyapunov method needs white road velocity, waviness w = 2 [-], "
                         f"got {setup.waviness}; use method='spectral'")
    plant = setup.plant
    A, B, C, D, names = _displacement_system(setup)
    V = common["speed"]
    tau = None
    if B.shape[1] == 2:
        tau = float(delays(plant, np.array([V]))[0])
        if pade_order is None:
            pade_order = pade_order_for(tau, np.abs(np.linalg.eigvals(A)).max(initial=0.0),
                                        minimum=DEFAULT_PADE_ORDER)
        A, B, C, D = append_rear_delay(A, B, C, D, tau, pade_order)
    check_poles(plant, np.linalg.eigvals(A))
    Ai = np.linalg.inv(A)
    Cv = C @ Ai  # velocity-driven output map of the relative outputs
    # static gain H(0) = D - C A^-1 B, against the size of the terms that cancel in it
    dc = D - Cv @ B
    scale = np.abs(D) + np.abs(C) @ np.abs(Ai) @ np.abs(B)
    relative = (np.abs(dc) <= 1e-8 * scale)[:, 0]
    keep = [k for k, r in enumerate(relative) if r]
    relative_names = [names[k] for k in keep]
    comfort = setup.comfort_output if setup.comfort_output in relative_names else None
    weighted = [] if comfort is None else [(comfort, "Wk")]
    if comfort is not None and setup.pitch_output in relative_names:
        weighted.append((setup.pitch_output, "We"))
    Cy = Cv[keep]
    for output, name in weighted:  # append each weighting filter, driven by its output
        Aw, Bw, Cw, _ = weighting_realisation(name)  # strictly proper: D = 0
        ca = np.hstack([Cv[[names.index(output)]], np.zeros((1, A.shape[0] - Cv.shape[1]))])
        nx, nw = A.shape[0], Aw.shape[0]
        A = np.block([[A, np.zeros((nx, nw))], [Bw @ ca, Aw]])
        B = np.vstack([B, np.zeros((nw, 1))])
        Cy = np.vstack([np.hstack([Cy, np.zeros((Cy.shape[0], nw))]),
                        np.hstack([np.zeros((1, nx)), Cw])])
    W = iso8608.white_velocity_intensity(common["gd_n0"], V)
    P = sla.solve_continuous_lyapunov(A, -W * (B @ B.T))
    var = np.einsum("ij,jk,ik->i", Cy, P, Cy)
    var = np.clip(var, 0.0, None)
    rms = {names[k]: float(np.sqrt(var[i])) for i, k in enumerate(keep)}
    extra = {name: float(np.sqrt(v)) for (_, name), v in
             zip(weighted, var[len(keep):], strict=True)}
    aw, awe = extra.get("Wk"), extra.get("We")
    loads, ratio, lift = tyre_metrics(setup, {o: rms.get(o, np.inf) for o in setup.tyres})
    loads = {k: v for k, v in loads.items() if np.isfinite(ratio[k])}
    ratio, lift = {k: float(ratio[k]) for k in loads}, {k: float(lift[k]) for k in loads}
    return RideResult(
        **common, delay_s=tau, band_hz=None, rms=rms,
        units={o: plant.units.get(o, "") for o in rms}, weighted_acc_wk=aw,
        static_tire_load=loads, tire_load_ratio=ratio, lift_off_probability=lift,
        band_limited=[], omitted=[o for o in setup.outputs if o not in rms],
        tail_fraction={}, pade_order=int(pade_order) if tau is not None else None,
        lift_off_likely=lift_off_verdicts(ratio, lift),
        **comfort_fields(setup, aw, awe, exposure_s))
