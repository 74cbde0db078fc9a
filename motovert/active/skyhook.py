"""Skyhook and groundhook: ideal (linear) and semi-active (clipped, nonlinear) forms.

Sign convention: the actuator force ``F`` of a corner pushes body and wheel apart
(positive up on the body, down on the wheel), in parallel with the passive
suspension.  With the body velocity above the axle ``v_b`` (``vel_front``), the
unsprung-mass velocity ``v_u`` (``vel_uf``) and the extension rate
``v_rel = v_b - v_u``:

ideal skyhook (Karnopp, Crosby & Harwood 1974)
    ``F = -c_sky v_b``: a damper from the body to the sky;
ideal groundhook
    ``F = +c_gnd v_u``: the force on the wheel, ``-F = -c_gnd v_u``, is a damper from
    the wheel to the ground;
semi-active (clipped)
    a controllable damper can only dissipate, ``F v_rel <= 0``.  It delivers the ideal
    force when that is dissipative (skyhook: ``v_b v_rel > 0``; groundhook:
    ``-v_u v_rel > 0``), limited to the damping range ``c_min <= -F / v_rel <= c_max``,
    and the minimum damping ``F = -c_min v_rel`` otherwise.

The ideal forms are static gains (:class:`control.StateSpace`), the semi-active ones
static nonlinear systems (:func:`control.nlsys`) for time simulation; all are
connected to the plant by signal names (:func:`~motovert.active.close_loop`).

Default gains (``gain=None``): skyhook ``c_sky`` equal to the passive damping of the
same suspension (``c_sf``, ``c_sr``), which raises the body modes' damping without
more than a few percent on the tyre load on the ``sport`` set; groundhook
``c_gnd = 2 * 0.2 * sqrt(k_t m_u)``, a fifth of the wheel's critical damping on the
tyre, capped at half the passive damping ``c_s`` (the reaction on the body is an
anti-damping: near ``c_s`` it cancels a light suspension's damping, beyond it
destabilises).  The ideal groundhook buys wheel-hop
damping with comfort: on the ``sport`` set it lowers the wheel-hop peak of the tyre
load transmissibility (-16 % front) and the bump's peak tyre load (-10 %), but not
the tyre load RMS on an ISO road, where the body modes and the high-frequency road
content dominate.

Reference: D. Karnopp, M. J. Crosby, R. A. Harwood, "Vibration control using
semi-active force generators", J. Eng. Ind. 96(2), 1974, doi:10.1115/1.3438373.
"""

import control
import numpy as np

from motovert._validate import check_nonnegative
from motovert.active.plant import corners
from motovert.errors import InputError
from motovert.models import as_model

__all__ = ["skyhook", "groundhook", "semi_active_skyhook", "semi_active_groundhook",
           "default_skyhook_gains", "default_groundhook_gains"]

#: Fraction of the wheel's critical damping on the tyre used by the default groundhook.
GROUNDHOOK_ZETA = 0.2


def default_skyhook_gains(model="motorcycle", params=None):
    """``{force: c_sky}`` [N s/m]: the passive damping of each suspension."""
    model = as_model(model)
    values = model.params(params)
    return {c.force: float(values[c.damping]) for c in corners(model)}


def default_groundhook_gains(model="motorcycle", params=None):
    """``{force: c_gnd}`` [N s/m]: ``min(2 * 0.2 * sqrt(k_t m_u), c_s / 2)`` per wheel.

    The cap at half the passive damping ``c_s`` matters for a lightly damped suspension
    (the ``paper`` set): the groundhook's reaction on the body is an anti-damping that,
    near the suspension's own damping, all but cancels it (and beyond destabilises).
    """
    model = as_model(model)
    values = model.params(params)
    cs = _wheeled(model, "groundhook")
    return {c.force: float(min(2 * GROUNDHOOK_ZETA * np.sqrt(values[c.tire_stiffness]
                                                            * values[c.unsprung_mass]),
                               0.5 * values[c.damping]))
            for c in cs}


def _wheeled(model, what):
    cs = corners(model)
    if any(c.wheel is None for c in cs):
        raise InputError(f"{what} needs unsprung masses; model {model.name!r} has none")
    return cs


def _gains(model, cs, gain, default, what):
    """Per-corner gains from a number, a {force or corner name: gain} dict or None."""
    if gain is None:
        gains = default
    elif isinstance(gain, dict):
        gains = dict(default)
        names = {c.force: c.force for c in cs} | {c.name: c.force for c in cs if c.name}
        for key, value in gain.items():
            if key not in names:
                raise InputError(f"unknown {what} corner {key!r}; valid: {', '.join(names)}")
            gains[names[key]] = value
    else:
        gains = {c.force: gain for c in cs}
    return {f: check_nonnegative(g, f"c ({f})", "N s/m", label=f"{what} gain", error=InputError)
            for f, g in gains.items()}


def skyhook(model="motorcycle", params=None, *, gain=None):
    """Ideal skyhook: ``F = -c_sky v_body`` at each actuated corner.

    Parameters
    ----------
    model : VehicleModel or str
    params : optional
        Parameter set (for the default gains).
    gain : float or dict, optional
        ``c_sky`` [N s/m] >= 0: one value for every corner, or ``{corner or force
        name: value}`` (others default).  Default :func:`default_skyhook_gains`.

    Returns
    -------
    control.StateSpace
        Static gain, inputs ``vel_<corner body point>`` (``vel_front``, ``vel_rear``;
        ``vel_s``), outputs the forces.

    Examples
    --------
    >>> from motovert.active import skyhook
    >>> K = skyhook("motorcycle", gain=1500.0)
    >>> K.input_labels, K.output_labels, K.D.tolist()
    (['vel_front', 'vel_rear'], ['force_front', 'force_rear'], [[-1500.0, 0.0], [0.0, -1500.0]])
    """
    model = as_model(model)
    cs = corners(model)
    gains = _gains(model, cs, gain, default_skyhook_gains(model, params), "skyhook")
    D = np.diag([-gains[c.force] for c in cs]) + 0.0  # + 0.0: no signed zeros
    return control.ss([], [], [], D, inputs=[c.body_vel for c in cs],
                      outputs=[c.force for c in cs], name="skyhook")


def groundhook(model="motorcycle", params=None, *, gain=None):
    """Ideal groundhook: ``F = +c_gnd v_wheel`` (a damper from each wheel to the ground).

    Parameters as :func:`skyhook`; default gains :func:`default_groundhook_gains`.

    Returns
    -------
    control.StateSpace
        Static gain, inputs ``vel_uf``, ``vel_ur`` (``vel_u``), outputs the forces.
    """
    model = as_model(model)
    cs = _wheeled(model, "groundhook")
    gains = _gains(model, cs, gain, default_groundhook_gains(model, params), "groundhook")
    D = np.diag([gains[c.force] for c in cs])
    return control.ss([], [], [], D, inputs=[c.wheel_vel for c in cs],
                      outputs=[c.force for c in cs], name="groundhook")


def _clipped(desired, v_rel, c_min, c_max):
    """Semi-active force: the desired force where dissipative, within the damping range."""
    v_rel = np.asarray(v_rel, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        c_wanted = np.where(v_rel != 0, -desired / np.where(v_rel != 0, v_rel, 1.0), 0.0)
    c = np.clip(c_wanted, c_min, c_max)  # c_wanted < 0 (not dissipative) -> c_min
    exact = (c == c_wanted) & (v_rel != 0)  # the ideal force itself (no round-off)
    return np.where(exact, desired, -c * v_rel) + 0.0


def _semi_active(model, params, gain, c_min, c_max, kind):
    model = as_model(model)
    cs = _wheeled(model, f"semi-active {kind}")
    if kind == "skyhook":
        gains = _gains(model, cs, gain, default_skyhook_gains(model, params), kind)
    else:
        gains = _gains(model, cs, gain, default_groundhook_gains(model, params), kind)
    c_min = check_nonnegative(c_min, "c_min", "N s/m", label="minimum damping", error=InputError)
    c_max = np.inf if c_max is None else check_nonnegative(c_max, "c_max", "N s/m",
                                                           label="maximum damping",
                                                           error=InputError)
    if c_max < c_min:
        raise InputError(f"maximum damping c_max = {c_max} must be >= c_min = {c_min} [N s/m]")
    c = np.array([gains[x.force] for x in cs])
    nc = len(cs)
    inputs = [x.body_vel for x in cs] + [x.wheel_vel for x in cs]

    def output(t, x, u, params):
        v_b, v_u = np.asarray(u[:nc]), np.asarray(u[nc:])
        desired = -c * v_b if kind == "skyhook" else c * v_u
        return _clipped(desired, v_b - v_u, c_min, c_max)

    return control.nlsys(None, output, inputs=inputs, outputs=[x.force for x in cs],
                         name=f"semi_active_{kind}")


def semi_active_skyhook(model="motorcycle", params=None, *, gain=None, c_min=0.0, c_max=None):
    """Clipped (semi-active) skyhook as a static :func:`control.nlsys`.

    Parameters
    ----------
    model, params, gain
        As :func:`skyhook`.
    c_min, c_max : float, optional
        Damping range of the controllable damper [N s/m] (``c_max=None``: unlimited).

    Returns
    -------
    control.NonlinearIOSystem
        Inputs ``vel_front, vel_rear, vel_uf, vel_ur`` (body then wheel velocities),
        outputs the forces.

    Examples
    --------
    >>> from motovert.active import semi_active_skyhook
    >>> K = semi_active_skyhook("quarter_car", gain=1000.0)
    >>> float(K.output(0, [], [0.2, -0.1])[0])  # v_b v_rel > 0: ideal force
    -200.0
    >>> float(K.output(0, [], [0.2, 0.5])[0])   # not dissipative: c_min = 0
    0.0
    """
    return _semi_active(model, params, gain, c_min, c_max, "skyhook")


def semi_active_groundhook(model="motorcycle", params=None, *, gain=None, c_min=0.0,
                           c_max=None):
    """Clipped (semi-active) groundhook as a static :func:`control.nlsys` (see
    :func:`semi_active_skyhook`)."""
    return _semi_active(model, params, gain, c_min, c_max, "groundhook")
