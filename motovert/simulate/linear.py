"""Linear time simulation: the first-order-hold discretisation of python-control's
``forced_response``, run as a vectorised modal recursion (:func:`foh_response`).

The model is realised in the road-displacement form of :func:`motovert.lti.realisation`:
states ``x = [q, p]`` with ``p = q' - M^-1 E_v r``, so tyre damping (the road velocity
``r'`` in the tyre force) needs no differentiator: a sharp step in r makes q' jump by
``M^-1 E_v dr``, the tyre damper's impulse, by itself.  The first-order hold integrates
exactly for inputs linear between the samples.  Outputs that depend on the road velocity
directly (the load of a damped tyre) have no proper realisation; they are evaluated from
the states and the profile's exact road velocity ``V dr/dx`` instead, with the same
linearised output rows.  The road's jumps (a sharp step) are applied exactly at their
times, between the samples (:func:`foh_with_jumps`), not as ramps over a sample.
"""

from functools import lru_cache

import numpy as np
import scipy.linalg

from motovert._recursion import first_order
from motovert.errors import InputError
from motovert.lti import realisation
from motovert.simulate._common import build_result, prepare, static_offsets, tyre_edges
from motovert.simulate.result import lift_off_intervals

__all__ = ["simulate_linear", "foh_response", "foh_with_jumps"]

# Largest condition number of the eigenvector matrix of the discrete state matrix for
# which the modal recursion is used: its rounding is about cond * eps (1e-8 here).
_MODAL_COND = 1e8


def foh_response(A, B, t, U, x0):
    """States of x' = A x + B u for inputs linear between uniform samples (exact).

    The same discretisation as ``control.forced_response``: with
    ``expm([[A dt, B dt, 0], [0, 0, I], [0, 0, 0]]) = [[Ad, Bd0 + Bd1, Bd1], ...]``,
    ``x_{k+1} = Ad x_k + Bd0 u_k + Bd1 u_{k+1}``, exact when u is linear between the
    samples.  The recursion runs in the eigenvector basis of Ad, one first-order
    complex recursion per mode (:func:`motovert._recursion.first_order`, whole-array
    numpy) instead of a Python loop over the samples; when the eigenvectors are
    ill-conditioned (cond > 1e8: near-defective eigenvalues) it falls back to the plain
    loop.

    Parameters
    ----------
    A, B : numpy.ndarray
        State and input matrices (n x n, n x m).
    t : numpy.ndarray
        Uniform times [s], at least 2.
    U : numpy.ndarray
        Inputs at the times, shape (m, len(t)).
    x0 : numpy.ndarray
        Initial state.

    Returns
    -------
    numpy.ndarray
        States, shape (n, len(t)).
    """
    n, m = A.shape[0], B.shape[1]
    dt = float(t[1] - t[0])
    M = np.zeros((n + 2 * m, n + 2 * m))
    M[:n, :n], M[:n, n:n + m], M[n:n + m, n + m:] = A * dt, B * dt, np.eye(m)
    E = scipy.linalg.expm(M)
    Ad, Bd1 = E[:n, :n], E[:n, n + m:]
    Bd0 = E[:n, n:n + m] - Bd1
    W = Bd0 @ U[:, :-1] + Bd1 @ U[:, 1:]                         # (n, N - 1)
    X = np.empty((n, t.size))
    X[:, 0] = x0
    lam, V = np.linalg.eig(Ad)
    if np.linalg.cond(V) > _MODAL_COND:
        for k in range(1, t.size):
            X[:, k] = Ad @ X[:, k - 1] + W[:, k - 1]
        return X
    z0 = np.linalg.solve(V, x0.astype(complex))
    Z = np.linalg.solve(V, W.astype(complex))
    first_order(lam, Z, z0, out=Z)    # z_j[k] = lam_j z_j[k-1] + w_j[k-1]
    X[:, 1:] = (V @ Z).real
    return X


def foh_with_jumps(A, B, t, U, x0, jumps):
    """:func:`foh_response` for inputs that jump between (or at) the samples, exactly.

    A jump ``dr`` of input i at ``t_j`` is not a ramp over the sample interval that holds
    it (what the first-order hold of the samples alone makes of it: the jump shifted by up
    to a sample, an error of order ``dt`` of the response).  By superposition, the
    samples less the jump (continuous there) take the first-order hold, and the jump
    adds the exact response to the step ``dr`` from ``t_j``: at the first sample
    ``t_k >= t_j`` the state ``Gamma(t_k - t_j) B dr``, ``Gamma(tau) = integral_0^tau
    e^(A s) ds`` (the top right block of ``expm([[A tau, B tau], [0, 0]])``), then the
    hold of the constant input ``dr`` (exact).

    Parameters
    ----------
    A, B, t, U, x0
        As :func:`foh_response`; ``U`` holds the sampled inputs, jumps included.
    jumps : list of (float, int, float)
        ``(t_j [s], input index, dr)`` (:meth:`~motovert.simulate.roads.RoadSignals.jumps`).

    Returns
    -------
    numpy.ndarray
        States, shape (n, len(t)).
    """
    U = np.array(U, dtype=float)
    n, m = A.shape[0], B.shape[1]
    extra = np.zeros((n, t.size))
    dt = float(t[1] - t[0])
    for tj, i, dr in jumps:
        k = int(np.searchsorted(t, tj - 1e-9 * dt))
        if k >= t.size:
            continue
        if 0 < k < t.size - 1 and abs(U[i, k + 1] - U[i, k] - dr) < abs(U[i, k] - U[i, k - 1]
                                                                          - dr):
            k += 1  # t_j within rounding of t_k, whose sample lacks the jump
        U[i, k:] -= dr
        tau = max(float(t[k]) - tj, 0.0)
        G = np.zeros((n + 1, n + 1))
        G[:n, :n], G[:n, n] = A * tau, B[:, i] * tau
        xk = scipy.linalg.expm(G)[:n, n] * dr
        if t.size - k < 2:
            extra[:, k] += xk
            continue
        step = np.zeros((m, t.size - k))
        step[i] = dr
        extra[:, k:] += foh_response(A, B, t[k:], step, xk)
    return foh_response(A, B, t, U, x0) + extra


@lru_cache(maxsize=32)
def _tyre_function(model):
    """Linearised rows of every tyre's dynamic force (lambdified once per model)."""
    tyres = tyre_edges(model)
    if not tyres:
        return None
    return model.linear.output_function([model.eom.through[e.name] for e, _, _ in tyres])


def _rows_apply(rows, q, qd, qdd, r, rd, u):
    """Evaluate linearised output rows on signal histories (each shaped (n, N))."""
    y = rows["q"] @ q + rows["qd"] @ qd + rows["qdd"] @ qdd
    if r.size:
        y = y + rows["road"] @ r + rows["road_vel"] @ rd
    if u.size:
        y = y + rows["force"] @ u
    return y


def simulate_linear(model, params=None, *, road, speed, duration, dt=1e-3, x0=None,
                    forces=None, absolute=False, substeps=1, check_dt=True, refine=True,
                    max_memory=None):
    """Simulate the linearised model riding over a road profile at constant speed.

    Parameters
    ----------
    model : VehicleModel or str
        A model or the name of a built-in one.
    params : str, path, mapping or ParameterSet, optional
        Parameter set (default: the model's default set).
    road : Profile
        The road (:mod:`motovert.profiles` or :class:`~motovert.simulate.RandomRoad`).
        The front wheel is at x = 0 at t = 0; the rear wheel meets every point of the
        road (a + b) / V later.
    speed : float
        Forward speed V > 0 [m/s].
    duration : float
        Simulated time T > 0 [s].
    dt : float, optional
        Output time step [s] (default 1 ms); at most 1 / (10 f_max) with f_max the
        fastest mode [Hz].
    x0 : array_like or dict, optional
        Initial state ``[q, q']`` (deviations from the static equilibrium [m, rad] and
        their rates), before any road jump at t = 0; or a dict ``{"z_s": .., "z_s_dot":
        ..}`` (missing entries 0).  Default: the static equilibrium on the road heights
        just before t = 0 (rest on a flat road at height 0).
    forces : dict of str -> callable, optional
        Actuator forces ``name -> f(t)`` [N] (default none).
    absolute : bool, optional
        Include the static values (static loads, sag) in the outputs (default False:
        deviations from the static equilibrium).
    substeps : int, optional
        Integrate on the finer step dt / substeps and keep every
        ``substeps``-th sample (default 1).  The first-order hold takes the inputs as
        linear between its samples; for a road component of angular frequency omega
        at the wheel that costs a relative error up to ``(omega dt)^2 / 8`` (2e-3 for a
        0.5 m bump at 10 m/s and dt = 1 ms), divided by ``substeps**2``.
    check_dt : bool, optional
        Check dt against the fastest mode (default True).
    refine : bool, optional
        The time step must also resolve the road: dt <= 1 / (10 f) for the road's
        highest significant temporal frequency f at the speed V
        (:func:`~motovert.simulate.roads.road_frequency`; e.g. V / L for a bump of
        length L).  With ``refine=True`` (default) a coarser dt is divided by the
        smallest whole number that resolves the road, the outputs come on that finer
        grid and ``notes`` says so; with False such a dt raises an InputError naming
        the dt needed.
    max_memory : float, optional
        Cap on the memory estimate :func:`~motovert.simulate.simulation_memory` [bytes]
        (default :data:`~motovert.simulate.MAX_MEMORY`, 2 GiB).

    Returns
    -------
    SimulationResult
        ``valid`` is False (and ``first_lift_off_time`` the first time [s]) when a
        tyre's total load would go below zero: the linear tyre pulls there, which a
        real tyre cannot, and the result does not hold past that time; use
        :func:`~motovert.simulate.simulate_nonlinear`.

    Raises
    ------
    InputError
        For a bad duration, time step, speed, road, initial state or force input, a
        dt that aliases the road (``refine=False``) or a simulation over the memory cap.

    Examples
    --------
    >>> from motovert.profiles import CosineBump
    >>> res = simulate_linear("quarter_car", road=CosineBump(0.01, 0.5), speed=10.0,
    ...                       duration=1.0, dt=1e-3)
    >>> round(res.max("z_s") * 1e3, 2)   # the body rises by [mm]
    4.09
    """
    s = prepare(model, params, road, speed, duration, dt, x0, forces, check_dt,
                refine=refine, max_memory=max_memory)
    if s.pset.hardware is not None:  # say how the curves and stops were linearised
        values = ", ".join(f"{k} = {s.values[k]:.6g}" for k in s.pset.hardware.tangents())
        s.notes.append(f"suspension hardware linearised ({s.pset.linearisation}): "
                       f"{values or 'stops only, not touched in the linear model'}; "
                       "simulate nonlinearly for the curves and stops themselves")
    model, num = s.model, s.numeric
    n = len(model.coordinates)
    Minv = np.linalg.inv(num.M)
    G = Minv @ num.E_road_vel
    r_before = s.road.before(0.0)
    if s.x0 is None:
        q0 = np.linalg.solve(num.K, num.E_road @ r_before)
        qd0 = np.zeros(n)
    else:
        q0, qd0 = s.x0
    p0 = qd0 - G @ r_before
    if isinstance(substeps, bool) or not isinstance(substeps, (int, np.integer)) \
            or substeps < 1:
        raise InputError(f"substeps must be a whole number >= 1, got {substeps!r}")
    if substeps == 1:
        t_run, r, u = s.t, s.r, s.u
    else:
        t_run = np.arange((s.t.size - 1) * substeps + 1) * (s.dt / substeps)
        r = s.road.sample(t_run)[0]
        u = np.array([np.zeros(t_run.size) if f is None else [f(x) for x in t_run]
                      for f in s.force_funcs], dtype=float).reshape(-1, t_run.size)
    real = realisation(model, num, road="displacement")  # arrays: no python-control
    U = np.vstack([r, u])
    X = foh_with_jumps(real["A"], real["B"], t_run, U,
                       np.concatenate([q0, p0]), s.road.jumps(float(t_run[-1])))
    keep = slice(None, None, substeps)
    states = X[:, keep]
    q, qd = states[:n], states[n:] + G @ s.r
    qdd = Minv @ (-num.K @ q - num.C @ qd + num.E_road @ s.r + num.E_road_vel @ s.rd
                  + num.E_force @ s.u)
    y_sys = (real["C"] @ states + real["D"] @ U[:, keep])
    maps = model.output_maps(num)
    missing = [k for k in model.output_names if k not in real["outputs"]]
    outputs = {}
    if missing:
        idx = [model.output_names.index(k) for k in missing]
        rows = {k: v[idx] for k, v in maps.items()}
        extra = dict(zip(missing, _rows_apply(rows, q, qd, qdd, s.r, s.rd, s.u), strict=True))
    for name in model.output_names:
        if name in real["outputs"]:
            outputs[name] = y_sys[real["outputs"].index(name)].copy()
        else:
            outputs[name] = extra[name]

    lift = []
    tyre_fn = _tyre_function(model)
    if tyre_fn is not None:
        dyn = _rows_apply(tyre_fn(num), q, qd, qdd, s.r, s.rd, s.u)
        for (edge, label, _), f in zip(tyre_edges(model), dyn, strict=True):
            load = float(num.static_forces[edge.name]) + f
            lift += lift_off_intervals(s.t, load, label, edge.name)
    lift.sort(key=lambda item: item["start"])
    static = static_offsets(model, s.values, num)
    if absolute:
        outputs = {k: v + static[k] for k, v in outputs.items()}
    return build_result(s, outputs, static, lift, q, qd, nonlinear=False, absolute=absolute,
                   info={"method": "first-order hold (as control.forced_response), modal "
                                   "recursion", "substeps": substeps,
                         "dt_limit": s.dt_limit})
