"""The hook: connect any python-control controller to the plant by signal names.

A controller is any python-control system whose inputs are named after plant
outputs (measurements: ``vel_front``, ``travel_rear``, ``acc_s`` ... see
:func:`motovert.active.active_plant`) and whose outputs are named after the
plant's actuator force inputs (``force_front``, ``force_rear``; ``force`` on the
quarter car).  :func:`close_loop` wires the two together with
:func:`control.interconnect` -- never ``feedback()``, which drops names -- into
a closed loop that keeps every plant output and adds the actuator forces as
outputs.  The loop is positive by construction: the controller's output *is* the
force (no sign is flipped on the way).
"""

import control
import numpy as np

from motovert.errors import InputError, UnstableSystemError

__all__ = ["close_loop", "closed_loop_poles", "is_stable", "check_stable", "as_controller"]

#: Largest real part [1/s] a pole may have to count as stable (scaled by max(1, |pole|)).
STABILITY_MARGIN = 1e-9


def as_controller(controller):
    """The python-control system inside ``controller`` (a system or a design result).

    Design results (:class:`~motovert.active.LQRDesign`, :class:`~motovert.active.HinfDesign`)
    carry their controller as ``.controller``.
    """
    system = getattr(controller, "controller", controller)
    if not isinstance(system, control.InputOutputSystem):
        raise InputError("a controller must be a python-control system (StateSpace, "
                         f"TransferFunction, nlsys) or a design result, got {controller!r}")
    if isinstance(system, control.TransferFunction):
        # interconnect needs a state-space realisation; ss() keeps the signal names.
        system = control.ss(system, inputs=system.input_labels, outputs=system.output_labels,
                            name=system.name)
    return system


def _check_names(plant, controller):
    plant_out, plant_in = plant.output_labels, plant.input_labels
    bad_in = [n for n in controller.input_labels if n not in plant_out]
    if bad_in:
        raise InputError(f"controller {controller.name!r} input(s) {', '.join(map(repr, bad_in))} "
                         f"are not plant outputs; name the controller inputs after measurements "
                         f"of plant {plant.name!r}: {', '.join(plant_out)}")
    bad_out = [n for n in controller.output_labels if n not in plant_in]
    if bad_out:
        raise InputError(f"controller {controller.name!r} output(s) "
                         f"{', '.join(map(repr, bad_out))} are not plant inputs; name them after "
                         f"the actuator forces of plant {plant.name!r}: {', '.join(plant_in)}")
    if len(set(controller.output_labels)) != len(controller.output_labels):
        raise InputError(f"controller {controller.name!r} drives a force twice: "
                         f"{controller.output_labels}")


def close_loop(plant, controller, params=None, *, inputs=None, outputs=None, name=None):
    """The named closed loop of a plant and any python-control controller.

    Parameters
    ----------
    plant : control.StateSpace, VehicleModel or str
        A named plant, or a model (then :func:`~motovert.active.active_plant` of
        ``model, params`` is used).
    controller : StateSpace, TransferFunction, nlsys or design result
        Inputs named after plant outputs, outputs named after plant force inputs.
    params : optional
        Parameter set, when ``plant`` is a model.
    inputs : list of str, optional
        Closed-loop inputs (default: the plant inputs the controller does not drive,
        i.e. the roads [m] and any undriven force [N]).
    outputs : list of str, optional
        Closed-loop outputs (default: every plant output, then the controller's
        force outputs [N]).
    name : str, optional

    Returns
    -------
    control.StateSpace or control.InterconnectedSystem
        Linear (a StateSpace) if the controller is linear, else a nonlinear
        interconnected system for time simulation.

    Raises
    ------
    InputError
        If a controller signal matches no plant signal.

    Examples
    --------
    >>> import control
    >>> from motovert.active import close_loop
    >>> K = control.ss([], [], [], [[-1500.0]], inputs=["vel_s"], outputs=["force"])
    >>> loop = close_loop("quarter_car", K)
    >>> loop.input_labels, loop.output_labels[-1]
    (['road'], 'force')
    """
    if not isinstance(plant, control.InputOutputSystem):
        from motovert.active.plant import active_plant

        plant = active_plant(plant, params)
    system = as_controller(controller)
    _check_names(plant, system)
    driven = system.output_labels
    if inputs is None:
        inputs = [n for n in plant.input_labels if n not in driven]
    if outputs is None:
        outputs = list(plant.output_labels) + list(driven)
    inputs, outputs = list(inputs), list(outputs)
    if system.name == plant.name:
        system = system.copy(name=f"{system.name}_controller")
    plant, system = _break_algebraic_loop(plant, system)
    # check_unused=False: measurements the controller ignores are expected.
    loop = control.interconnect([plant, system], inplist=inputs, outlist=outputs, inputs=inputs,
                                outputs=outputs, check_unused=False,
                                name=name or f"{plant.name}+{system.name}")
    return loop


def _break_algebraic_loop(plant, controller):
    """Remove a direct-feedthrough loop (e.g. acc_s reads the force and D_k != 0).

    python-control 0.10 cannot interconnect an algebraic loop; the same closed loop
    results if the controller reads ``y0 = y - D22 u`` (the measurement without the
    force feedthrough) and is rewritten as ``u = E (C_k x_k + D_k y0)`` with
    ``E = (I - D_k D22)^-1`` (loop shifting).  The plant gets the ``y0`` outputs under
    private names; its own outputs are untouched.
    """
    rows = [plant.output_labels.index(n) for n in controller.input_labels]
    cols = [plant.input_labels.index(n) for n in controller.output_labels]
    D22 = np.asarray(plant.D)[np.ix_(rows, cols)]
    if not np.any(D22):
        return plant, controller
    if not isinstance(controller, control.StateSpace):
        raise InputError(f"controller {controller.name!r} reads "
                         f"{', '.join(controller.input_labels)}, which depend directly on "
                         "the forces it sets: a nonlinear algebraic loop is not supported")
    Ak, Bk, Ck, Dk = (np.asarray(x, dtype=float) for x in
                      (controller.A, controller.B, controller.C, controller.D))
    if not np.any(Dk):
        return plant, controller
    M = np.eye(len(cols)) - Dk @ D22
    if np.linalg.cond(M) > 1e12:
        raise InputError(f"the loop of controller {controller.name!r} is ill-posed: "
                         "I - D_k D22 is singular (the force feeds back on itself)")
    E = np.linalg.inv(M)
    private = [f"{n}_without_force" for n in controller.input_labels]
    D0 = np.array(plant.D, dtype=float)[rows]
    D0[:, cols] = 0.0
    plant = control.ss(plant.A, plant.B, np.vstack([plant.C, np.asarray(plant.C)[rows]]),
                       np.vstack([plant.D, D0]), states=plant.state_labels,
                       inputs=plant.input_labels, outputs=plant.output_labels + private,
                       name=plant.name)
    controller = control.ss(Ak + Bk @ D22 @ E @ Ck, Bk + Bk @ D22 @ E @ Dk, E @ Ck, E @ Dk,
                            states=controller.state_labels, inputs=private,
                            outputs=controller.output_labels, name=controller.name)
    return plant, controller


def closed_loop_poles(system):
    """Poles [rad/s] of a linear closed loop, sorted by frequency then real part."""
    if not isinstance(system, control.StateSpace):
        raise InputError(f"closed-loop poles need a linear system, got {type(system).__name__} "
                         f"{system.name!r} (a nonlinear controller: simulate it in time)")
    poles = np.linalg.eigvals(system.A) if system.nstates else np.array([], dtype=complex)
    return poles[np.lexsort((poles.real, np.abs(poles)))]


def is_stable(system):
    """True if every pole of a linear system has real part < 0 (with a tiny margin)."""
    poles = closed_loop_poles(system)
    return bool(np.all(poles.real < -STABILITY_MARGIN * np.maximum(1.0, np.abs(poles))))


def check_stable(system, what="closed loop"):
    """Return the poles, or raise :class:`UnstableSystemError` naming the unstable ones."""
    poles = closed_loop_poles(system)
    if not is_stable(system):
        bad = poles[poles.real >= -STABILITY_MARGIN * np.maximum(1.0, np.abs(poles))]
        listed = ", ".join(f"{p.real:.4g}{p.imag:+.4g}j" for p in bad[:6])
        raise UnstableSystemError(f"the {what} {system.name!r} is unstable: pole(s) with real "
                                  f"part >= 0 [rad/s]: {listed}")
    return poles
