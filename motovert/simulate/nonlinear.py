"""Nonlinear time simulation: the graph's exact equations with unilateral tyres, by solve_ivp.

The equations ``M(q) q'' = f(q, q', r, r', u)`` of :attr:`VehicleModel.eom` are exact in
the pitch (the rigid arms move through sin and cos) and carry the static preloads, so
q = 0 is the static equilibrium.  To let a tyre leave the ground they are formulated a
second time from a copy of the graph in which every :class:`~motovert.graph.Tire` is a
force driver with its force ``F_i`` as an input symbol: ``M(q) q'' = f*(q, q', r, r', u, F)``.
Each tyre's total force ``F_i = F0_i - k_i x_i - c_i x_i'`` (static preload included)
comes from its own terminal equation; with unilateral contact the integrator feeds
``max(F_i, 0)``: a tyre cannot pull, the wheel lifts off.  Everything is lambdified once
per model and cached; the parameters are arguments, bound at call time.

Road jumps (a sharp step) are stepped across exactly: the integration stops at the jump,
and a damped tyre gives the wheel its impulse ``c_t dr`` (only pushing, if unilateral).

Suspension hardware of the parameter set (damper and spring curves, bump stops and
top-out springs: :mod:`motovert.suspension`) is used exactly: each suspension that
carries some is cut out like a tyre, its force computed from its exact deflection
(:mod:`motovert.simulate._hardware`), and the integration stops at every stop contact
(:mod:`motovert.simulate._events`); the result lists the contacts (``stop_contacts``).
"""

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import sympy as sp
from scipy.integrate import solve_ivp

from motovert._validate import check_choice, check_positive
from motovert.errors import ConvergenceError, InputError
from motovert.graph import LineForce, LineSpringDamper, formulate
from motovert.graph.linear import lambdify_array
from motovert.simulate._common import (
    MAX_SAMPLES,
    build_result,
    prepare,
    static_offsets,
    tyre_edges,
)
from motovert.simulate._events import integrate_events
from motovert.simulate._hardware import CornerForces, contact_intervals
from motovert.simulate._integrate import FAST_METHODS, integrate
from motovert.simulate.result import lift_off_intervals
from motovert.simulate.roads import HermiteTable, RandomRoad

__all__ = ["simulate_nonlinear", "nonlinear_system", "NonlinearSystem", "METHODS"]

#: ``solve_ivp`` methods accepted.
METHODS = ("RK45", "DOP853", "LSODA", "Radau", "BDF")

#: How the integrator evaluates the road (see :func:`simulate_nonlinear`).
ROAD_EVALS = ("auto", "exact", "table")


@dataclass(frozen=True)
class NonlinearSystem:
    """The nonlinear equations of a model, lambdified once (see :func:`nonlinear_system`).

    Every function takes nested argument lists: ``forcing(q, qd, r, rd, u, F, p)``
    returns f* (length n), ``tyres(q, qd, r, rd, p)`` the total tyre forces F [N],
    ``mass(q, p)`` the mass matrix M(q); the ``*_array`` versions broadcast over time
    samples.  ``p`` is the list of parameter values in the order of ``parameters``.
    """

    parameters: list
    n: int
    n_road: int
    n_force: int
    tyre_names: list
    constant_mass: bool
    mass: object
    forcing: object
    tyres: object
    mass_array: object
    forcing_array: object
    tyres_array: object
    outputs_array: object
    jump_maps: object
    symbolic: dict
    n_tyres: int = 0
    corners: tuple = ()


def _tyre_graph(model, symbols):
    """A copy of the model's graph with each tyre (and hardware suspension) in ``symbols``
    replaced by a force driver."""
    g0 = model.graph
    graph = type(g0)(g0.ground, nodes=g0.nodes[1:], name=f"{g0.name}_tyres_as_forces")
    for edge in g0.edges:
        if isinstance(edge, LineSpringDamper) and edge.name in symbols:
            # a fork or shock of the planar engine: its force acts along its own line
            graph.add(LineForce(edge.name, edge.tail, edge.head, input=symbols[edge.name]))
        elif edge.name in symbols:  # the graph's own kind of force driver (vertical, planar)
            graph.add(g0.tyre_as_force(edge, symbols[edge.name]))
        else:
            graph.add(edge)
    return graph


@lru_cache(maxsize=32)
def nonlinear_system(model, corners=()):
    """Lambdify the nonlinear equations of ``model`` once (cached per model).

    ``corners`` names the suspension edges that carry hardware (curves, stops: see
    :mod:`motovert.simulate._hardware`): each is cut out like a tyre, its force an
    input ``H`` that follows the tyre loads in ``F``.

    Returns
    -------
    NonlinearSystem
    """
    eom = model.eom
    s = eom.signals
    tyres = [e for e, _, _ in tyre_edges(model)]
    taken = {x.name for x in [*s.q, *s.inputs, *eom.parameters]}
    symbols = {}
    for e, suffix in [*((e, "load") for e in tyres), *((c, "force") for c in corners)]:
        key = getattr(e, "name", e)
        name = f"{key}__{suffix}"
        while name in taken:
            name += "_"
        symbols[key] = name
    if symbols:
        star = formulate(_tyre_graph(model, symbols), tree=eom.tree.branch_names,
                         coordinate_order=model.coordinates).substitute(model.preloads)
    else:
        star = eom
    F = [sp.Symbol(symbols[e.name]) for e in tyres] + [sp.Symbol(symbols[c]) for c in corners]
    u = list(s.force)
    p = list(eom.parameters)
    q, qd, r, rd = list(s.q), list(s.qd), list(s.road), list(s.road_vel)
    mass = star.mass_matrix
    forcing = star.forcing
    extra = (forcing.free_symbols | mass.free_symbols) - set([*q, *qd, *r, *rd, *u, *F, *p])
    if extra:
        raise InputError(f"the nonlinear equations of {model.name!r} hold unknown symbol(s) "
                         f"{', '.join(sorted(x.name for x in extra))}")
    loads = [eom.through[e.name] for e in tyres]
    through = loads + [eom.through[c] for c in corners]
    # Outputs: a tyre's load is its (clipped) force F_i, a hardware suspension's force its
    # H_j, everything else as the model says.
    out_exprs = []
    small = [sp.count_ops(load) < 400 for load in through]
    for o in model.outputs.values():
        expr = sp.sympify(o.expr)
        for load, f, small_load in zip(through, F, small, strict=True):
            # equal loads are equal trees; expand only small ones (expanding a planar
            # model's exact output through its closed-form joint variables explodes)
            if expr == load or (small_load and sp.count_ops(expr) < 400
                                and sp.expand(expr - load) == 0):
                expr = f
                break
        out_exprs.append(expr)
    qdd = list(s.qdd)
    fargs = [q, qd, r, rd, u, F, p]
    flat = [*q, *qd, *r, *rd, *u, *F, *p]
    jump = [forcing.jacobian(rd) if rd else None, forcing.jacobian(F) if F else None,
            sp.Matrix(through).jacobian(rd) if (F and rd) else None]
    return NonlinearSystem(
        parameters=[x.name for x in p], n=len(q), n_road=len(r), n_force=len(u),
        tyre_names=[e.name for e in tyres],
        constant_mass=not (mass.free_symbols & set(q)),
        mass=sp.lambdify([q, p], mass, modules="numpy", cse=True),
        forcing=sp.lambdify(fargs, list(forcing), modules="math", cse=True),
        tyres=sp.lambdify([q, qd, r, rd, p], loads, modules="math", cse=True),
        mass_array=lambdify_array([*q, *p], mass),
        forcing_array=lambdify_array(flat, forcing),
        tyres_array=lambdify_array([*q, *qd, *r, *rd, *p], loads) if loads else None,
        outputs_array=lambdify_array([*q, *qd, *qdd, *r, *rd, *u, *F, *p], out_exprs),
        jump_maps=[None if m is None else lambdify_array(flat, m) for m in jump],
        symbolic={"q": q, "qd": qd, "r": r, "rd": rd, "u": u, "F": F, "p": p,
                  "forcing": sp.ImmutableMatrix(forcing), "loads": tuple(loads)},
        n_tyres=len(tyres), corners=tuple(corners),
    )


@lru_cache(maxsize=16)
def _bound_accelerations(model, pv, unilateral, corners=()):
    """q'' = M0^-1 f*(q, q', r, r', u, F(q, q', r, r'), H) of a constant-mass model, for one
    parameter set ``pv`` (a tuple in the order of ``parameters``): the parameter values,
    the (clipped) tyre loads and the inverse mass matrix folded into one lambdified
    function ``acc(q, qd, r, rd, u, H) -> list`` (cse, math module: a few microseconds a
    call); ``H`` are the forces of the hardware suspensions ``corners`` (empty without).
    """
    sys = nonlinear_system(model, corners)
    sym = sys.symbolic
    # 17 significant digits: every float prints back to itself.
    values = {x: sp.Float(v, 17) for x, v in zip(sym["p"], pv, strict=True)}
    loads = [load.xreplace(values) for load in sym["loads"]]
    used = [sp.Max(load, 0) if unilateral else load for load in loads]
    f = sym["forcing"].xreplace(values).xreplace(dict(zip(sym["F"], used, strict=False)))
    inv = np.linalg.inv(np.asarray(sys.mass([0.0] * sys.n, list(pv)), dtype=float))
    acc = [sp.Add(*[sp.Float(inv[i, j], 17) * f[j] for j in range(sys.n) if inv[i, j] != 0.0])
           for i in range(sys.n)]
    H = list(sym["F"][len(loads):])
    return sp.lambdify([sym["q"], sym["qd"], sym["r"], sym["rd"], sym["u"], H], acc,
                       modules="math", cse=True)


def _clip(loads, unilateral):
    return [f if f > 0.0 else 0.0 for f in loads] if unilateral else loads


def _load_function(sys, pv, unilateral, corner_forces=None):
    """``F(q, q', r, r')``: the (clipped) tyre loads, then the hardware forces (if any)."""
    tyres = sys.tyres
    if corner_forces is None:
        def loads(ql, qdl, rl, rdl):
            return _clip(tyres(ql, qdl, rl, rdl, pv), unilateral)
    else:
        def loads(ql, qdl, rl, rdl):
            return (_clip(tyres(ql, qdl, rl, rdl, pv), unilateral)
                    + corner_forces(ql, qdl, rl, rdl))
    return loads


def _equilibrium(sys, pv, r0, loads_at, K):
    """Static equilibrium on the constant road r0: q with f*(q, 0, r0, 0, 0, F(q)) = 0."""
    q = np.zeros(sys.n)
    zeros, rl = [0.0] * sys.n, list(map(float, r0))
    rdl, ul = [0.0] * sys.n_road, [0.0] * sys.n_force
    for _ in range(100):
        ql = q.tolist()
        F = loads_at(ql, zeros, rl, rdl)
        f = np.array(sys.forcing(ql, zeros, rl, rdl, ul, F, pv), dtype=float)
        step = np.linalg.solve(K, f)
        q = q + step
        if np.all(np.abs(step) <= 1e-14 * (1 + np.abs(q))):
            return q
    raise ConvergenceError("the static equilibrium on the initial road did not converge; "
                           "is the road height at t = 0 too large for the tyres?")


def _check_step_count(duration, max_step):
    """Refuse a ``max_step`` that forces more steps than a time grid may hold (1e-300 s
    integrated for ever)."""
    duration = check_positive(duration, "T", "s", label="simulation duration", error=InputError)
    if duration / max_step > MAX_SAMPLES:
        raise InputError(f"largest integration step max_step must be >= "
                         f"{duration / MAX_SAMPLES:.3g} [s] over T = {duration:g} s (at most "
                         f"{MAX_SAMPLES} steps), got {max_step:g}")


def simulate_nonlinear(model, params=None, *, road, speed, duration, dt=1e-3, x0=None,
                       forces=None, absolute=False, unilateral=True, method="RK45",
                       rtol=1e-6, atol=1e-9, max_step=None, road_eval="auto",
                       check_dt=True, refine=True, max_memory=None, solver_loop=False,
                       feedback=None):
    """Integrate the nonlinear model over a road profile with ``scipy.integrate.solve_ivp``.

    Parameters
    ----------
    model, params, road, speed, duration, dt, x0, forces, absolute, check_dt, refine, max_memory
        As for :func:`~motovert.simulate.simulate_linear`.  With ``x0=None`` the
        simulation starts from the (nonlinear) static equilibrium on the road heights
        just before t = 0.
    unilateral : bool, optional
        Tyres cannot pull (default True): the wheel lifts off where the total tyre force
        would go below zero.  False keeps the tyres bilateral (linear springs).
    method : {"RK45", "DOP853", "LSODA", "Radau", "BDF"}, optional
        ``solve_ivp`` method (default "RK45").  "RK45" and "DOP853" run as scipy's
        compiled Dormand-Prince codes (``dopri5``, ``dop853``: the same pairs, error
        norm and tolerances, no per-step Python overhead; see
        :mod:`motovert.simulate._integrate`) unless ``solver_loop``.
    rtol, atol : float, optional
        Relative and absolute tolerances of ``solve_ivp`` (defaults 1e-6 and 1e-9 [m,
        rad, m/s]).  These are per-step tolerances: the global error grows over a run,
        most through a lift-off and landing (measured on a quarter car flying off a
        bump: ~4e-5 of an output's range, ~5e-4 pointwise, at the defaults; ~5e-8 of
        the range at ``rtol=1e-9``).
    max_step : float, optional
        Largest integration step [s] (default dt, so no road feature is stepped over).
        Like dt it must resolve the road, max_step <= 1 / (10 f): a larger one is
        lowered to that (``refine=True``, stated in ``notes``) or refused.
    road_eval : {"auto", "exact", "table"}, optional
        How the integrator evaluates the road between the output times: "exact"
        evaluates the profile at every call; "table" interpolates its exact heights and
        velocities at the output times by cubic Hermite polynomials (fast; error below
        ``(omega dt)^4 / 384`` of a road component of angular frequency omega at the
        wheel, 6e-7 for a 0.5 m bump at 10 m/s and dt = 1 ms).  "auto" (default): "table"
        for a :class:`~motovert.simulate.RandomRoad` (a sum of many cosines), "exact"
        for every other profile.
    solver_loop : bool, optional
        Step with ``scipy.integrate.solve_ivp`` itself for every method (default False).
    feedback : callable, optional
        State feedback ``feedback(t, q, q') -> forces`` [N] (one per force input, in the
        order of ``model.force_inputs``; q and q' lists in the order of the
        coordinates), added to ``forces``: a (semi-)active suspension law.  The static
        equilibrium is found without it; the forces it gave are in ``inputs``.

    Returns
    -------
    SimulationResult
        With ``nonlinear=True``, the lift-off intervals of each tyre and, for a set
        with suspension hardware, the bump-stop and top-out contacts
        (``stop_contacts``); ``info["hardware"]`` describes the hardware used.

    Raises
    ------
    InputError
        For bad inputs (see :func:`~motovert.simulate.simulate_linear`).
    ConvergenceError
        If ``solve_ivp`` fails.

    Examples
    --------
    >>> from motovert.profiles import CosineBump
    >>> res = simulate_nonlinear("motorcycle", road=CosineBump(0.08, 0.3), speed=20.0,
    ...                          duration=0.5, dt=1e-3)
    >>> [item["tire"] for item in res.lift_off][:1]
    ['front']
    """
    check_choice(method, "solve_ivp method", METHODS)
    check_choice(road_eval, "road evaluation", ROAD_EVALS)
    rtol = check_positive(rtol, "rtol", "-", label="relative tolerance", error=InputError)
    atol = check_positive(atol, "atol", "m", label="absolute tolerance", error=InputError)
    if max_step is not None:
        max_step = check_positive(max_step, "max_step", "s", label="largest integration step",
                                  error=InputError)
        _check_step_count(duration, max_step)
    s = prepare(model, params, road, speed, duration, dt, x0, forces, check_dt,
                refine=refine, max_memory=max_memory, max_step=max_step)
    max_step = s.dt if s.max_step is None else s.max_step
    model, num = s.model, s.numeric
    hardware = s.pset.hardware
    cf = CornerForces(model, hardware, s.values) if hardware else None
    sys = nonlinear_system(model, () if cf is None else tuple(cf.edges))
    n = sys.n
    pv = [float(s.values[name]) for name in sys.parameters]
    loads_at = _load_function(sys, pv, unilateral, cf)
    curved = () if cf is None else tuple(c.damper is not None for c in cf.corners)
    M0 = np.asarray(sys.mass([0.0] * n, pv), dtype=float)
    Minv0 = np.linalg.inv(M0)
    funcs = s.force_funcs

    if all(f is None for f in funcs):
        zero = [0.0] * len(funcs)

        def open_loop(t):
            return zero
    else:
        def open_loop(t):
            return [0.0 if f is None else float(f(t)) for f in funcs]

    forces_at = _with_feedback(open_loop, feedback, len(funcs))

    # -- initial state at t = 0-
    r_before = s.road.before(0.0)
    if s.x0 is None:
        q0 = _equilibrium(sys, pv, r_before, loads_at, num.K)
        qd0 = np.zeros(n)
    else:
        q0, qd0 = s.x0
    y = np.concatenate([q0, qd0]).astype(float)

    t = s.t
    t_end = float(t[-1])
    jumps = {}
    for tj, i, dr in s.road.jumps(t_end):
        if tj < t_end:
            jumps.setdefault(tj, np.zeros(s.road.offsets.size))[i] += dr
    if 0.0 in jumps:  # a jump at t = 0 acts on the initial state
        y = _apply_jump(sys, y, jumps.pop(0.0), 0.0, s, pv, forces_at, unilateral, loads_at,
                        curved)
    bounds = [0.0, *sorted(jumps), t_end]
    Y = np.empty((2 * n, t.size))
    R, RD = s.r.copy(), s.rd.copy()
    calls = 0
    fast = method in FAST_METHODS and not solver_loop
    bound = _bound_accelerations(model, tuple(pv), bool(unilateral), sys.corners) if (
        fast and sys.constant_mass) else None
    eps = 1e-9 * s.dt
    n_events = 0 if cf is None else cf.n_events
    contact = [g(0.0, y) > 0.0 for _, _, g in cf.events(_exact(s.road))] if n_events else []
    start_contact, crossings = list(contact), []
    for k in range(len(bounds) - 1):
        ta, tb = bounds[k], bounds[k + 1]
        last = k == len(bounds) - 2
        sel = np.flatnonzero((t >= ta) & ((t <= tb) if last else (t < tb)))
        # The road inside the segment, clamped off its ends (jumps sit on the ends).
        lo, hi = ta + eps, max(ta + eps, tb - eps)
        outside = sel[(t[sel] < lo) | (t[sel] > hi)]
        if outside.size:
            R[:, outside], RD[:, outside] = s.road.sample(np.clip(t[outside], lo, hi))
        if tb > ta:
            tabulate = road_eval == "table" or (road_eval == "auto" and isinstance(
                s.road.profile, RandomRoad))
            if tabulate and hi > lo:
                inner = sel[(t[sel] > lo) & (t[sel] < hi)]
                (r_lo, r_hi), (rd_lo, rd_hi) = (np.moveaxis(a, -1, 0) for a in
                                                s.road.sample(np.array([lo, hi])))
                road_at = HermiteTable(np.concatenate([[lo], t[inner], [hi]]),
                                       np.column_stack([r_lo, R[:, inner], r_hi]),
                                       np.column_stack([rd_lo, RD[:, inner], rd_hi])).at
            else:
                road_at = _exact(s.road)
            rhs = _rhs(sys, pv, Minv0, road_at, forces_at, lo, hi, loads_at, bound, cf)
            t_eval = np.unique(np.concatenate([t[sel], [tb]]))
            if n_events:
                clamped = _clamped(road_at, lo, hi)
                y_eval, nfev, hits = integrate_events(
                    rhs, ta, tb, y, t_eval, [g for _, _, g in cf.events(clamped)], contact,
                    method=method, rtol=rtol, atol=atol, max_step=max_step, fast=fast)
                crossings += hits
            elif fast:
                y_eval, nfev = integrate(rhs, ta, tb, y, t_eval, method=method, rtol=rtol,
                                         atol=atol, max_step=max_step)
            else:
                sol = solve_ivp(rhs, (ta, tb), y, method=method, t_eval=t_eval, rtol=rtol,
                                atol=atol, max_step=max_step)
                if sol.status < 0:
                    raise ConvergenceError(f"solve_ivp ({method}) failed at t = "
                                           f"{sol.t[-1]:.6g} s: {sol.message}")
                y_eval, nfev = sol.y, sol.nfev
            calls += nfev
            keep = np.isin(t_eval, t[sel])
            Y[:, sel] = y_eval[:, keep]
            y = y_eval[:, -1].copy()
        else:
            Y[:, sel] = y[:, None]
        if not last:
            y = _apply_jump(sys, y, jumps[tb], tb, s, pv, forces_at, unilateral, loads_at,
                            curved)

    # -- outputs on the grid
    q, qd = Y[:n], Y[n:]
    if feedback is not None:  # the forces the feedback gave, sample by sample
        s.u = np.array([forces_at(tk, q[:, k].tolist(), qd[:, k].tolist())
                        for k, tk in enumerate(t)], dtype=float).T.reshape(s.u.shape)
    cols = [*q, *qd, *R, *RD, *s.u]
    pcols = [np.full(t.size, v) for v in pv]
    if sys.tyres_array is not None:
        loads = sys.tyres_array(*q, *qd, *R, *RD, *pcols)[..., 0].T
    else:
        loads = np.zeros((0, t.size))
    used = np.maximum(loads, 0.0) if unilateral else loads
    if cf is not None:
        used = np.concatenate([used, cf.array(q, qd, R, RD)])
    f = sys.forcing_array(*cols, *used, *pcols)[..., 0]
    if sys.constant_mass:
        qdd = Minv0 @ f.T
    else:
        qdd = np.linalg.solve(sys.mass_array(*q, *pcols), f[..., None])[..., 0].T
    y_out = sys.outputs_array(*q, *qd, *qdd, *R, *RD, *s.u, *used, *pcols)[..., 0].T
    y_rest = _rest_outputs(sys, pv, loads_at)
    outputs = {name: y_out[i] - y_rest[i] for i, name in enumerate(model.output_names)}

    lift = []
    for (edge, label, _), load in zip(tyre_edges(model), loads, strict=True):
        lift += lift_off_intervals(t, load, label, edge.name)
    lift.sort(key=lambda item: item["start"])
    static = static_offsets(model, s.values, num)
    if absolute:
        outputs = {k: v + static[k] for k, v in outputs.items()}
    contacts = [] if cf is None else _stop_contacts(cf, q, R, t, start_contact, crossings)
    return build_result(s, outputs, static, lift, q, qd, nonlinear=True, absolute=absolute,
                   info={"method": (f"scipy.integrate.ode ({FAST_METHODS[method]}, = {method})"
                                    if fast else f"scipy.integrate.solve_ivp ({method})"),
                         "nfev": calls,
                         "unilateral": unilateral, "dt_limit": s.dt_limit,
                         "hardware": None if cf is None else hardware.to_dict()},
                   stop_contacts=contacts)


def _clamped(road_at, lo, hi):
    """The segment's road look-up for the stop events, clamped to the segment like the rhs."""
    def at(t):
        return road_at(lo if t < lo else (hi if t > hi else t))

    return at


def _stop_contacts(cf, q, R, t, start_contact, crossings):
    """The stop contact intervals of a run (see :func:`contact_intervals`)."""
    events = cf.events(None)
    d = cf.compressions(q, R)
    force = [cf.corners[j].stop.evaluate(d[j]) for j, _, _ in events]
    return contact_intervals(cf, events, crossings, start_contact, t, force)


def _with_feedback(open_loop, feedback, n_force):
    """``u(t, q, q')``: the open-loop forces plus the state feedback (if any) [N]."""
    if feedback is None:
        def forces(t, ql, qdl):
            return open_loop(t)

        return forces
    if not callable(feedback):
        raise InputError("feedback must be a function (t [s], q, q') -> forces [N], one per "
                         f"force input, got {type(feedback).__name__}")

    def forces(t, ql, qdl):
        given = feedback(t, ql, qdl)
        try:
            extra = [float(v) for v in given]
        except (TypeError, ValueError):  # "x", None, [[1, 2]]: not a list of numbers
            raise InputError(f"feedback must return {n_force} force(s) [N] as numbers, got "
                             f"{given!r:.80}") from None
        if len(extra) != n_force or not all(math.isfinite(v) for v in extra):
            raise InputError(f"feedback must return {n_force} finite force(s) [N], got "
                             f"{extra!r:.80}")
        return [a + b for a, b in zip(open_loop(t), extra, strict=True)]

    return forces


def _exact(signals):
    """Road look-up by evaluating the profile itself (exact, slower)."""

    def at(t):
        r, rd = signals.at(t)
        return r.tolist(), rd.tolist()

    return at


def _rhs(sys, pv, Minv0, road_at, forces_at, lo, hi, loads_at, fast=None, corner_forces=None):
    """The first-order right-hand side y' = [q', M(q)^-1 f*(q, q', r, r', u, F)].

    Pure Python floats on the hot path (a few microseconds a call): for a constant
    mass matrix its inverse is applied as a list of rows (only the diagonal if it is
    diagonal); a state-dependent one is solved by numpy at each call.
    """
    n = sys.n
    forcing, mass = sys.forcing, sys.mass
    inv_rows = Minv0.tolist()
    diagonal = bool(np.all(Minv0 == np.diag(np.diag(Minv0))))
    inv_diag = np.diag(Minv0).tolist()

    if not sys.constant_mass:
        def accelerations(ql, f):
            return np.linalg.solve(np.asarray(mass(ql, pv), dtype=float), f).tolist()
    elif diagonal:
        def accelerations(ql, f):
            return [fi * mi for fi, mi in zip(f, inv_diag, strict=True)]
    else:
        def accelerations(ql, f):
            return [sum(a * b for a, b in zip(row, f, strict=True)) for row in inv_rows]

    if fast is not None:
        corner = corner_forces if corner_forces is not None else (lambda *args: [])

        def rhs(t, yv):
            te = lo if t < lo else (hi if t > hi else t)
            rl, rdl = road_at(te)
            yl = yv.tolist()
            ql, qdl = yl[:n], yl[n:]
            return qdl + fast(ql, qdl, rl, rdl, forces_at(t, ql, qdl),
                              corner(ql, qdl, rl, rdl))

        return rhs

    def rhs(t, yv):
        te = lo if t < lo else (hi if t > hi else t)
        rl, rdl = road_at(te)
        yl = yv.tolist()
        ql, qdl = yl[:n], yl[n:]
        loads = loads_at(ql, qdl, rl, rdl)
        return qdl + accelerations(ql, forcing(ql, qdl, rl, rdl, forces_at(t, ql, qdl), loads,
                                               pv))

    return rhs


def _rest_outputs(sys, pv, loads_at):
    """The outputs at rest in the static equilibrium (q = 0, no input)."""
    n, nr, nf = sys.n, sys.n_road, sys.n_force
    zq, zr = [0.0] * n, [0.0] * nr
    loads = loads_at(zq, zq, zr, zr)
    args = [*zq, *zq, *zq, *zr, *zr, *([0.0] * nf), *loads, *pv]
    return sys.outputs_array(*args)[..., 0].ravel()


def _apply_jump(sys, y, dr, t, s, pv, forces_at, unilateral, loads_at, curved=()):
    """Cross a road jump dr [m] at time t: the dampers on the road give impulses.

    ``curved`` flags the hardware suspensions whose damper is a curve: one on the road
    (a half car's) has no defined impulse at an infinite rate and is refused.
    """
    n = sys.n
    rv = s.road.before(t) if t > 0 else s.road.before(0.0)
    rd = np.zeros(sys.n_road)
    loads = loads_at(y[:n].tolist(), y[n:].tolist(), list(rv), list(rd))
    args = [*y, *rv, *rd, *forces_at(t, y[:n].tolist(), y[n:].tolist()), *loads, *pv]
    shapes = ((n, sys.n_road), (n, len(loads)), (len(loads), sys.n_road))
    direct, per_tyre, damping = (np.zeros(shape) if m is None else
                                 np.asarray(m(*args), dtype=float).reshape(shape)
                                 for m, shape in zip(sys.jump_maps, shapes, strict=True))
    impulse = direct @ dr
    if len(loads):
        tyre = damping @ dr
        nt = sys.n_tyres
        if unilateral:
            tyre[:nt] = np.maximum(tyre[:nt], 0.0)
        for j, curve in enumerate(curved):
            if curve and tyre[nt + j] != 0.0:
                raise InputError(f"the road jump at t = {t:g} s acts on the damper curve of "
                                 f"{sys.corners[j]!r} directly: a curve has no impulse at an "
                                 "infinite rate; give the road a ramp instead of a step")
        impulse = impulse + per_tyre @ tyre
    if not np.any(impulse):
        return y
    M = np.asarray(sys.mass(y[:n].tolist(), pv), dtype=float)
    out = y.copy()
    out[n:] += np.linalg.solve(M, impulse)
    if not all(math.isfinite(v) for v in out):
        raise ConvergenceError(f"the road jump at t = {t:g} s gave a non-finite state")
    return out
