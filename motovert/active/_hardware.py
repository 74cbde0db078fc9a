"""The bump comparison of a nonlinear controller on a vehicle with suspension hardware.

A semi-active law (clipped skyhook or groundhook) is nonlinear, so its comparison is a
time simulation; with damper and spring curves or bump stops in the parameter set the
vehicle is simulated by :func:`motovert.simulate.simulate_nonlinear` with the hardware
itself (exact curves, stop events, exact pitch, unilateral tyres), passive and with the
controller as state feedback.  The controller's inputs are the absolute velocities of
the body above each axle and of each unsprung mass, ``sum_i d(height)/dq_i q'_i`` of the
model's own position outputs, exact.
"""

import numpy as np
import sympy as sp

from motovert.active.plant import corners
from motovert.errors import InputError

__all__ = ["hardware_bump"]


def _measurements(model, params, names):
    """``f(q, q') -> [velocity of each named controller input]`` [m/s], exact, with the
    set's values in place of the geometry (``a``, ``b``, the wheel radii...)."""
    exprs = []
    for name in names:
        for c in corners(model):
            if name == c.body_vel:
                exprs.append(model.outputs[c.body].expr)
                break
            if c.wheel is not None and name == c.wheel_vel:
                exprs.append(model.outputs[c.wheel].expr)
                break
        else:
            raise InputError(f"controller input {name!r} is not a body or wheel velocity of "
                             f"{model.name}: a nonlinear controller on suspension hardware can "
                             "read those only")
    s = model.eom.signals
    q, qd = list(s.q), list(s.qd)
    values = {sp.Symbol(k): v for k, v in model.values(params).items()}
    rates = [sum(sp.diff(sp.sympify(e), a) * b for a, b in zip(q, qd, strict=True))
             .xreplace(values) for e in exprs]
    return sp.lambdify([q, qd], rates, modules="math")


def hardware_bump(model, params, system, profile, speed, t):
    """Passive and controlled nonlinear bump responses: ``{"passive": {...}, "active": {...}}``.

    Parameters
    ----------
    model : VehicleModel
    params : ParameterSet
        With :attr:`~motovert.models.ParameterSet.hardware`.
    system : control.NonlinearIOSystem
        A static controller from body/wheel velocities to the actuator forces.
    profile : Profile
        The bump.
    speed : float
        Forward speed [m/s].
    t : numpy.ndarray
        Uniform output times from 0 [s].

    Returns
    -------
    dict
        Per run ``{output: array}`` (deviations from static equilibrium); the active
        run also has the actuator forces [N].
    """
    from motovert.simulate import simulate_nonlinear

    measure = _measurements(model, params, list(system.input_labels))
    order = [list(system.output_labels).index(f) if f in system.output_labels else None
             for f in model.force_inputs]

    def feedback(time, ql, qdl):
        u = np.asarray(system.output(time, [], np.array(measure(ql, qdl))), dtype=float)
        return [0.0 if i is None else float(u[i]) for i in order]

    # solve_ivp's default tolerances, as control.input_output_response runs the linear
    # plant's comparison: a clipped law switches discontinuously (and slides where the
    # relative velocity changes sign), which a tight tolerance resolves only by tiny steps
    common = dict(road=profile, speed=speed, duration=float(t[-1]), dt=float(t[1] - t[0]),
                  rtol=1e-3, atol=1e-6)
    passive = simulate_nonlinear(model, params, **common)
    active = simulate_nonlinear(model, params, feedback=feedback, **common)
    out = {"passive": dict(passive.outputs), "active": dict(active.outputs)}
    out["active"].update({f: active.inputs[f] for f in system.output_labels})
    return out
