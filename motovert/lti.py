"""The bridge to python-control: named state-space and transfer-function models.

The linearised model ``M q'' + C q' + K q = E_r r + E_v r' + E_f u`` is realised
in one of two proper forms:

``road="displacement"`` (inputs: road displacements [m] and forces [N])
    states ``x = [q, p]`` with the shifted velocity ``p = q' - M^-1 E_v r``, so the
    road velocity that tyre damping brings never needs a differentiator.  Without
    tyre damping ``p = q'`` and the states are named ``<q>_dot``; with it they are
    named ``p_<q>``.  An output that depends on road velocity directly (the tyre
    force of a damped tyre) has no proper realisation here and is refused.

``road="velocity"`` (inputs: road velocities ``<road>_vel`` [m/s] and forces [N])
    states ``x = [q, q', r]``: the road heights are integrator states.  This is the
    form for white-noise road velocity (ISO 8608 with waviness 2).

A single road at speed V feeds the rear input through the wheelbase delay
``tau = (a + b) / V``, realised as a Pade approximation of a stated order.
"""

import numpy as np
import sympy as sp

from motovert._validate import check_choice, check_positive, check_speed, name_list
from motovert.errors import InputError
from motovert.graph import state_matrix
from motovert.models import as_model

__all__ = ["state_space", "single_road_state_space", "transfer_function",
           "symbolic_transfer_function", "realisation", "pade_delay", "pade_order_for",
           "append_rear_delay", "grows_with_road_velocity", "MAX_PADE_ORDER"]

ROAD_FORMS = ("displacement", "velocity")

# A road-velocity growth coefficient below this share of the sizes of its terms is zero:
# it comes from exactly cancelling products (round-off ~1e-16 of them).
_GROWTH_ZERO = 1e-9


def _output_matrices(model, numeric, names):
    maps = model.output_maps(numeric)
    rows = [model.output_names.index(n) for n in names]
    return {k: v[..., rows, :] for k, v in maps.items()}


def realisation(model, numeric, *, road="displacement", outputs=None):
    """State-space matrices ``(A, B, C, D)`` and names for a numeric model (single set).

    Parameters
    ----------
    model : VehicleModel
    numeric : NumericModel
        From ``model.numeric(params)`` (one parameter set, no batch dimension).
    road : {"displacement", "velocity"}
        Which road signal is the input (see the module docstring).
    outputs : list of str, optional
        Output names (default: all that the form can realise).

    Returns
    -------
    dict
        ``A, B, C, D`` arrays and ``states, inputs, outputs`` name lists.
    """
    check_choice(road, "road input form", ROAD_FORMS)
    M, Cd, K = numeric.M, numeric.C, numeric.K
    if M.ndim != 2:
        raise InputError("realisation needs one parameter set, got a batch of shape "
                         f"{M.shape[:-2]}")
    n = M.shape[0]
    Minv = np.linalg.inv(M)
    Er, Ev, Ef = numeric.E_road, numeric.E_road_vel, numeric.E_force
    default = outputs is None
    names = model.check_outputs(outputs)
    Y = _output_matrices(model, numeric, names)
    Yq = Y["q"] - Y["qdd"] @ Minv @ K
    Yv = Y["qd"] - Y["qdd"] @ Minv @ Cd
    nr, nf = Er.shape[1], Ef.shape[1]
    q = model.coordinates
    if road == "displacement":
        G = Minv @ Ev
        A = state_matrix(M, Cd, K, Minv)
        B = np.block([[G, np.zeros((n, nf))], [Minv @ (Er - Cd @ G), Minv @ Ef]])
        C = np.hstack([Yq, Yv])
        D_road = Y["qd"] @ G + Y["qdd"] @ Minv @ (Er - Cd @ G) + Y["road"]
        bad = grows_with_road_velocity(M, Ev, Y["qdd"], Y["road_vel"])
        if bad.any():
            culprits = [nm for nm, b in zip(names, bad, strict=True) if b]
            if not default:
                raise InputError(f"output(s) {', '.join(culprits)} depend directly on road "
                                 "velocity (tyre damping) and have no proper realisation with "
                                 "road displacement inputs; use road='velocity'")
            keep = ~bad
            names = [nm for nm, b in zip(names, keep, strict=True) if b]
            C, D_road = C[keep], D_road[keep]
            Y = {k: v[keep] for k, v in Y.items()}
        D = np.hstack([D_road, Y["qdd"] @ Minv @ Ef + Y["force"]])
        shifted = np.any(np.abs(G) > 0)
        states = q + [f"p_{c}" if shifted else f"{c}_dot" for c in q]
        inputs = model.road_inputs + model.force_inputs
    else:
        A = np.block([[np.zeros((n, n)), np.eye(n), np.zeros((n, nr))],
                      [-Minv @ K, -Minv @ Cd, Minv @ Er],
                      [np.zeros((nr, 2 * n + nr))]])
        B = np.block([[np.zeros((n, nr + nf))], [Minv @ Ev, Minv @ Ef],
                      [np.eye(nr), np.zeros((nr, nf))]])
        C = np.hstack([Yq, Yv, Y["road"] + Y["qdd"] @ Minv @ Er])
        D = np.hstack([Y["road_vel"] + Y["qdd"] @ Minv @ Ev, Y["force"] + Y["qdd"] @ Minv @ Ef])
        states = q + [f"{c}_dot" for c in q] + list(model.road_inputs)
        inputs = [f"{r}_vel" for r in model.road_inputs] + model.force_inputs
    return {"A": A, "B": B, "C": C, "D": D, "states": states, "inputs": inputs,
            "outputs": names}


def grows_with_road_velocity(M, E_road_vel, Y_qdd, Y_road_vel):
    """Whether each output's road response grows like ``s`` at high frequency, batch + (n_out,).

    With ``M q'' + C q' + K q = E_r r + E_v r'`` and ``y = Yq q + Yqd q' + Yqdd q'' + D0 r +
    D1 r'``, at high frequency ``q -> M^-1 E_v r / s``, so ``H(s) -> s P1 + O(1)`` with
    ``P1 = Yqdd M^-1 E_v + D1``: nonzero for an output that follows the road velocity
    through a damper straight to the road (a tyre force with tyre damping, an unsprung
    acceleration).  On an ISO 8608 road (flat velocity PSD for waviness 2) such an output
    has no finite RMS, however far beyond the band its crossover ``k/c`` lies.

    Parameters
    ----------
    M : ndarray (..., n, n)
    E_road_vel : ndarray (..., n, n_road)
        The road-velocity map, restricted to the roads of interest.
    Y_qdd, Y_road_vel : ndarray (..., n_out, n), (..., n_out, n_road)
        The outputs' rows on the accelerations and on the road velocities.
    """
    G = np.linalg.solve(M, E_road_vel)
    P1 = Y_qdd @ G + Y_road_vel
    size = np.abs(Y_qdd) @ np.abs(G) + np.abs(Y_road_vel)
    return (np.abs(P1) > _GROWTH_ZERO * size).any(axis=-1)


def _select_inputs(real, model, inputs, road):
    if inputs is None:
        return real
    wanted = name_list(inputs, "input")
    valid = real["inputs"]
    unknown = [w for w in wanted if w not in valid]
    if unknown:
        raise InputError(f"unknown input(s) {', '.join(map(repr, unknown))} for road='{road}'; "
                         f"valid: {', '.join(valid)}")
    cols = [valid.index(w) for w in wanted]
    return {**real, "B": real["B"][:, cols], "D": real["D"][:, cols], "inputs": wanted}


def state_space(model, params=None, *, inputs=None, outputs=None, road="displacement"):
    """A named :class:`control.StateSpace` of a model for one parameter set.

    Parameters
    ----------
    model : VehicleModel or str
        A model or the name of a built-in one.
    params : str, path, mapping or ParameterSet, optional
        Parameter set (default: the model's default set).
    inputs, outputs : list of str, optional
        Subsets of the signal names (default: all).  Motorcycle inputs are
        ``road_front``, ``road_rear`` [m] (``road_front_vel``, ``road_rear_vel``
        [m/s] with ``road="velocity"``), ``force_front``, ``force_rear`` [N].
    road : {"displacement", "velocity"}
        Road input form (see the module docstring).

    Returns
    -------
    control.StateSpace
        With named states, inputs and outputs.

    Examples
    --------
    >>> from motovert.lti import state_space
    >>> sys = state_space("quarter_car", "sport", inputs=["road"], outputs=["acc_s", "travel"])
    >>> sys.input_labels, sys.output_labels
    (['road'], ['acc_s', 'travel'])
    """
    model = as_model(model)
    real = realisation(model, model.numeric(params), road=road, outputs=outputs)
    real = _select_inputs(real, model, inputs, road)
    return _named(real, f"{model.name}")


def _named(real, name):
    import control  # here: the arrays of realisation() and pade_delay() need none of it

    return control.ss(real["A"], real["B"], real["C"], real["D"], states=real["states"],
                      inputs=real["inputs"], outputs=real["outputs"], name=name)


#: Highest Pade order offered: beyond ~40 the coefficients span more than double
#: precision resolves (d_n / d_0 ~ n!^2 / (2n)! tau^n).
MAX_PADE_ORDER = 40


def pade_order_for(tau, omega_max, minimum=6):
    """The Pade order that keeps the delay accurate up to the fastest pole.

    A Pade approximant of order N follows ``exp(-j omega tau)`` to ``|error| < 1.1e-3``
    while ``omega tau <= N`` (order 6 at ``omega tau = 6``; the error falls fast with N
    at a fixed ratio), so ``N = max(minimum, ceil(omega_max tau) + 1)``.

    Parameters
    ----------
    tau : float
        Delay [s].
    omega_max : float
        Fastest dynamics to follow [rad/s], e.g. the largest pole magnitude.
    minimum : int

    Raises
    ------
    InputError
        If more than :data:`MAX_PADE_ORDER` would be needed (a long delay at low speed):
        use the exact delay of the frequency-domain methods instead.
    """
    with np.errstate(over="ignore"):  # tau = L / 1e-308 m/s: an infinite order, refused
        need = float(np.float64(omega_max) * tau)
    # the order as a float first: a delay of 1e300 s would otherwise print 300 digits
    order = max(int(minimum), int(np.ceil(need)) + 1) if need < 1e6 else need + 1
    if order > MAX_PADE_ORDER:
        raise InputError(f"the wheelbase delay tau = {tau:.3g} s is too long for a Pade state "
                         f"space up to {omega_max / (2 * np.pi):.3g} Hz (needs order "
                         f"{order:.3g} > {MAX_PADE_ORDER}); use a higher speed or the exact "
                         "delay of the spectral (frequency-domain) methods")
    return order


def pade_delay(tau, order):
    """Pade approximation of ``exp(-s tau)`` as ``(A, B, C, D)`` arrays (SISO).

    The [order/order] approximant ``D(-s) / D(s)`` (python-control's ``pade`` gives the
    same coefficients), realised in numpy in balanced controllable canonical form.

    Parameters
    ----------
    tau : float
        Delay [s], > 0.
    order : int
        1 ... :data:`MAX_PADE_ORDER`.
    """
    check_positive(order, "pade_order", "-", error=InputError)
    if int(order) != order or order > MAX_PADE_ORDER:
        raise InputError(f"pade_order must be a whole number from 1 to {MAX_PADE_ORDER}, "
                         f"got {order}")
    tau = check_positive(tau, "tau", "s", label="delay", error=InputError)
    den = _pade_denominator(tau, int(order))
    num = den * (-1.0) ** np.arange(den.size)  # N(s) = D(-s): an all-pass approximant
    return _balanced_companion(num[::-1] / den[-1], den[::-1] / den[-1])


def _pade_denominator(tau, n):
    """Coefficients d_0 ... d_n (ascending powers of s) of the [n/n] Pade denominator of
    ``exp(-s tau)``: ``d_k = (2n - k)! n! / ((2n)! k! (n - k)!) tau^k``, by their ratios
    (no factorial is formed, so no overflow before the order limit)."""
    d = np.ones(n + 1)
    for k in range(1, n + 1):
        d[k] = d[k - 1] * tau * (n - k + 1) / ((2 * n - k + 1) * k)
    return d


def _balanced_companion(num, den):
    """``(A, B, C, D)`` of the biproper ``num / den`` (descending powers, den monic) in
    controllable canonical form, balanced by a diagonal similarity.

    The companion form's entries span many decades at a high order.  LAPACK's balancing
    (gebal) of the whole ``[[A, B], [C, D]]`` evens out A together with its input and
    output maps: the similarity ``diag(T, t)`` it finds, divided by the input/output's own
    ``t``, is a state scaling ``T / t`` of the same transfer function.  (Balancing A alone
    would push the spread into B and C, where a Lyapunov solve of a system driven
    through them would meet it.)
    """
    import scipy.linalg as sla

    n = den.size - 1
    whole = np.zeros((n + 1, n + 1))
    whole[0, :n] = -den[1:]
    whole[1:n, :n - 1] = np.eye(n - 1)
    whole[0, n] = 1.0
    whole[n, :n] = num[1:] - num[0] * den[1:]
    whole[n, n] = num[0]
    # LAPACK's gebal itself: scipy's matrix_balance(permute=False) casts an unset
    # permutation array (a RuntimeWarning, scipy 1.17)
    _, _, _, scale, info = sla.lapack.dgebal(whole, permute=0, scale=1)
    if info != 0:  # only an illegal argument, which would be a bug here
        raise RuntimeError(f"LAPACK dgebal failed (info {info})")
    T = scale[:n] / scale[n]
    A = whole[:n, :n] * T[None, :] / T[:, None]
    return A, whole[:n, [n]] / T[:, None], whole[[n], :n] * T[None, :], whole[[n], [n]][None]


def append_rear_delay(A, B, C, D, tau, order):
    """Feed the second input column through a Pade delay of the first: one road, two wheels.

    ``(A, B, C, D)`` has the front and rear road as its first two input columns (any
    further columns are kept); the result has the single road as its first column and
    the Pade states appended to the state vector.
    """
    Ap, Bp, Cp, Dp = pade_delay(tau, order)
    nx, npd = A.shape[0], Ap.shape[0]
    bf, br, bu = B[:, [0]], B[:, [1]], B[:, 2:]
    # rear input = Cp xp + Dp r: the delay block is driven by the single road input.
    A_all = np.block([[A, br @ Cp], [np.zeros((npd, nx)), Ap]])
    B_all = np.hstack([np.vstack([bf + br @ Dp, Bp]),
                       np.vstack([bu, np.zeros((npd, bu.shape[1]))])])
    C_all = np.hstack([C, D[:, [1]] @ Cp])
    D_all = np.hstack([D[:, [0]] + D[:, [1]] @ Dp, D[:, 2:]])
    return A_all, B_all, C_all, D_all


def single_road_state_space(model, params=None, *, speed, pade_order=None, outputs=None,
                            road="displacement", forces=True):
    """A named state space for one road seen by both wheels at speed V.

    The rear road input is the front one delayed by ``tau = wheelbase / V``,
    approximated by a Pade approximant of order ``pade_order`` (its states are
    named ``pade_<i>``).  Inputs: ``road`` [m] (or ``road_vel`` [m/s]) and, if
    ``forces``, the actuator forces.

    Parameters
    ----------
    speed : float
        Forward speed V [m/s], > 0.
    pade_order : int, optional
        Order of the Pade approximation of the delay; by default the lowest order
        (at least 6) that follows the delay up to the fastest pole, see
        :func:`pade_order_for`.
    """
    model = as_model(model)
    V = check_speed(speed)
    if len(model.road_inputs) != 2:
        raise InputError(f"model {model.name!r} has one road input: it needs no wheelbase delay")
    numeric = model.numeric(params)
    real = realisation(model, numeric, road=road, outputs=outputs)
    tau = model.wheelbase_value(params) / V
    A, B, C, D = real["A"], real["B"], real["C"], real["D"]
    if pade_order is None:
        pade_order = pade_order_for(tau, np.abs(np.linalg.eigvals(A)).max(initial=0.0))
    A_all, B_all, C_all, D_all = append_rear_delay(A, B, C, D, tau, pade_order)
    npd = A_all.shape[0] - A.shape[0]
    road_name = "road" if road == "displacement" else "road_vel"
    inputs = [road_name] + real["inputs"][2:]
    if not forces:
        B_all, D_all, inputs = B_all[:, :1], D_all[:, :1], [road_name]
    states = real["states"] + [f"pade_{i}" for i in range(npd)]
    import control

    return control.ss(A_all, B_all, C_all, D_all, states=states, inputs=inputs,
                      outputs=real["outputs"], name=f"{model.name}_V{V:g}")


def transfer_function(model, params=None, *, output, input, road="displacement", tol=1e-9):
    """A numeric SISO :class:`control.TransferFunction` from ``input`` to ``output``.

    Computed from the state space (``ss2tf``), then cleaned: coefficients below
    ``tol`` times the largest of their polynomial are set to zero and cancelling
    pole-zero pairs removed (``minreal``), so no round-off junk remains.
    """
    import control

    sys = state_space(model, params, inputs=[input], outputs=[output], road=road)
    tf = control.ss2tf(sys)
    num, den = (np.atleast_1d(np.squeeze(x)) for x in (tf.num[0][0], tf.den[0][0]))
    # Judge each coefficient c_k s^k by its size at the system's typical frequency w0,
    # not by the raw coefficient: a denominator may span many decades.
    w0 = abs(den[-1] / den[0]) ** (1.0 / (len(den) - 1)) if len(den) > 1 and den[-1] else 1.0
    num, den = (_clean(c, w0, tol) for c in (num, den))
    tf = control.minreal(control.tf(num, den), tol=np.sqrt(tol), verbose=False)
    return control.tf(tf.num[0][0], tf.den[0][0], inputs=[input], outputs=[output],
                      name=f"{output}/{input}")


def _clean(coefficients, w0, tol):
    """Zero the coefficients (highest power first) whose term at ``w0`` is below ``tol``."""
    powers = np.arange(len(coefficients) - 1, -1, -1)
    size = np.abs(coefficients) * w0 ** powers
    kept = np.where(size > tol * size.max(initial=0), coefficients, 0.0)
    return np.trim_zeros(kept, "f") if np.any(kept) else np.array([0.0])


def symbolic_transfer_function(model, *, output, input, s=None):
    """The transfer function from ``input`` to ``output`` as a sympy expression in ``s``.

    Parameters stay symbols.  Solves ``(M s^2 + C s + K) Q = (E_r + E_v s) R + E_f U``
    symbolically, so it suits small models (the quarter car, the half car).

    Examples
    --------
    >>> from motovert.lti import symbolic_transfer_function
    >>> H = symbolic_transfer_function("quarter_car", output="z_s", input="road")
    >>> import sympy as sp
    >>> sp.limit(H, sp.Symbol("s"), 0)
    1
    """
    model = as_model(model)
    s = sp.Symbol("s") if s is None else s
    if not isinstance(s, sp.Symbol):
        raise InputError(f"the Laplace variable s must be a sympy Symbol, got "
                         f"{type(s).__name__} {s!r:.60}")
    model.check_outputs([output])
    lin = model.linear
    sig = model.eom.signals
    if input in model.road_inputs:
        j = model.road_inputs.index(input)
        rhs = lin.E_road[:, j] + s * lin.E_road_vel[:, j]
        direct = {"road": j, "road_vel": j}
    elif input in model.force_inputs:
        j = model.force_inputs.index(input)
        rhs = lin.E_force[:, j]
        direct = {"force": j}
    else:
        model.check_inputs([input])
    Q = (lin.M * s**2 + lin.C * s + lin.K).LUsolve(rhs)
    rows = lin.output(model.outputs[output].expr)
    y = (rows["q"] * Q + s * rows["qd"] * Q + s**2 * rows["qdd"] * Q)[0]
    for key, col in direct.items():
        if getattr(sig, key):
            y += rows[key][0, col] * (s if key == "road_vel" else 1)
    return sp.cancel(y)  # not factor: deterministic and fast
