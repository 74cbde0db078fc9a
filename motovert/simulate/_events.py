"""Integration that stops at events: a bump stop or top-out spring touching or letting go.

The force of a stop is continuous but its slope jumps at contact.  An integrator step
across the corner is only first-order accurate there and may step over a short hit
altogether, so the integration is stopped at every contact and restarted from it: the
corner then sits on a step boundary.  Each event is a function ``g(t, y)``, positive
in contact.  After every accepted step the signs are compared with the contact state;
on a change the crossing is located by Brent's method on the cubic Hermite interpolant
of the step (the same interpolant as the dense output, error ``O(h^4)``), the step is
integrated again from its start exactly to the crossing, and the integration goes on
from there with the contact state switched.

Both the compiled Dormand-Prince codes (``scipy.integrate.ode``, whose ``solout``
callback may interrupt the integration) and the step-by-step solvers behind
``scipy.integrate.solve_ivp`` (``RK45``, ``DOP853``, ``LSODA``, ``Radau``, ``BDF``) are
driven this way.
"""

import numpy as np
from scipy.integrate import ode, solve_ivp
from scipy.optimize import brentq

from motovert.errors import ConvergenceError
from motovert.simulate._integrate import FAST_METHODS, hermite, run_compiled, stalled

__all__ = ["integrate_events"]


def _state(events, t, y):
    return [g(t, y) > 0.0 for g in events]


def _fast_stretch(rhs, t0, t1, y0, events, contact, *, method, rtol, atol, max_step, calls):
    """Integrate from t0 towards t1 until an event changes sign.

    Returns the accepted (t, y) samples after t0, and the bracket ``(i, t_a, y_a, t_b, y_b)``
    of the first event i whose sign left ``contact`` (None if none did).
    """
    ts, ys, hit = [], [], []
    last = [t0, np.array(y0, dtype=float)]

    def solout(t, y):
        if t <= t0:
            return 0
        now = _state(events, t, y)
        changed = [i for i, (a, b) in enumerate(zip(now, contact, strict=True)) if a != b]
        if changed:
            hit.append((changed, last[0], last[1].copy(), t, y.copy()))
            return -1
        ts.append(t)
        ys.append(y.copy())
        last[0], last[1] = t, y.copy()
        return 0

    def f(t, y):
        calls[0] += 1
        return rhs(t, y)

    solver = run_compiled(f, solout, t0, t1, y0, method=method, rtol=rtol, atol=atol,
                          max_step=max_step)
    reached = ts[-1] if ts else t0
    if not solver.successful() or (not hit and reached < t1 - 1e-12 * max(1.0, abs(t1))):
        raise stalled(method, solver, reached)
    return ts, ys, (hit[0] if hit else None)


def _to(rhs, t0, y0, t1, *, method, rtol, atol, max_step, calls, fast):
    """The state at exactly t1 from (t0, y0) (a stretch shorter than one step)."""
    if fast and method in FAST_METHODS:
        solver = ode(lambda t, y: rhs(t, y)).set_integrator(
            FAST_METHODS[method], rtol=rtol, atol=atol, max_step=max_step)
        solver.set_initial_value(np.asarray(y0, dtype=float), t0)
        y = solver.integrate(t1)
        if not solver.successful():
            raise ConvergenceError(f"the {method} integrator failed at t = {t0:.6g} s")
        calls[0] += 12
        return np.array(y, dtype=float)
    sol = solve_ivp(rhs, (t0, t1), y0, method=method, rtol=rtol, atol=atol, max_step=max_step)
    if sol.status < 0:
        raise ConvergenceError(f"solve_ivp ({method}) failed at t = {sol.t[-1]:.6g} s: "
                               f"{sol.message}")
    calls[0] += sol.nfev
    return sol.y[:, -1]


def _crossing(rhs, events, i, ta, ya, tb, yb):
    """Time of the zero of event i in [ta, tb] on the step's cubic Hermite interpolant."""
    T = np.array([ta, tb])
    Y = np.column_stack([ya, yb])
    F = np.column_stack([rhs(ta, ya), rhs(tb, yb)])

    def g(t):
        return events[i](t, hermite(T, Y, F, [t])[:, 0])

    ga, gb = g(ta), g(tb)
    if ga == 0.0:
        return ta
    if ga * gb > 0.0:  # the sign change is within the interpolant's error: take the end
        return tb
    return brentq(g, ta, tb, xtol=1e-14 * max(1.0, abs(tb)), rtol=4 * np.finfo(float).eps)


def _stepper_stretch(rhs, t0, t1, y0, events, contact, *, method, rtol, atol, max_step,
                     calls):
    """As :func:`_fast_stretch`, stepping scipy's ``solve_ivp`` solver class ``method``."""
    import scipy.integrate

    solver = getattr(scipy.integrate, method)(rhs, t0, np.asarray(y0, dtype=float), t1,
                                              rtol=rtol, atol=atol, max_step=max_step)
    ts, ys = [], []
    ta, ya = t0, np.array(y0, dtype=float)
    while solver.status == "running":
        message = solver.step()
        if solver.status == "failed":
            raise ConvergenceError(f"solve_ivp ({method}) failed at t = {solver.t:.6g} s: "
                                   f"{message}")
        t, y = solver.t, solver.y.copy()
        now = _state(events, t, y)
        changed = [i for i, (a, b) in enumerate(zip(now, contact, strict=True)) if a != b]
        if changed:
            calls[0] += solver.nfev
            return ts, ys, (changed, ta, ya, t, y)
        ts.append(t)
        ys.append(y)
        ta, ya = t, y
    calls[0] += solver.nfev
    return ts, ys, None


def integrate_events(rhs, t0, t1, y0, t_eval, events, contact, *, method, rtol, atol,
                     max_step, fast=True):
    """Integrate y' = rhs(t, y) from t0 to t1, stopping at every event.

    Parameters
    ----------
    rhs : callable
        ``rhs(t, y) -> dy/dt``.
    t0, t1 : float
        Start and end times [s].
    y0 : numpy.ndarray
        Initial state.
    t_eval : numpy.ndarray
        Increasing output times in [t0, t1] [s].
    events : list of callable
        ``g(t, y)``, positive in contact.
    contact : list of bool
        The contact state of each event at t0 (switched in place at each crossing).
    method : str
        A ``solve_ivp`` method; "RK45" and "DOP853" run compiled with ``fast``.
    rtol, atol, max_step : float
        As for ``solve_ivp``.
    fast : bool, optional
        Use the compiled Dormand-Prince codes (default True).

    Returns
    -------
    y : numpy.ndarray
        States at ``t_eval``, shape (len(y0), len(t_eval)).
    nfev : int
        Right-hand side evaluations (approximately, for the short restarts).
    crossings : list of (float, int, bool)
        ``(time [s], event index, in contact after it)`` in time order.
    """
    calls = [0]
    opts = dict(method=method, rtol=rtol, atol=atol, max_step=max_step, calls=calls)
    T, Ys, crossings = [t0], [np.array(y0, dtype=float)], []
    tc, yc = t0, np.array(y0, dtype=float)
    stretch = _fast_stretch if fast and method in FAST_METHODS else _stepper_stretch
    while tc < t1:
        ts, ys, hit = stretch(rhs, tc, t1, yc, events, contact, **opts)
        T += ts
        Ys += ys
        if hit is None:
            break
        changed, ta, ya, tb, yb = hit
        times = [_crossing(rhs, events, i, ta, ya, tb, yb) for i in changed]
        te = min(times)
        changed = [i for i, t in zip(changed, times, strict=True) if t <= te]
        ye = ya if te == ta else _to(rhs, ta, ya, te, fast=fast, **opts)
        for i in changed:
            contact[i] = not contact[i]
            crossings.append((float(te), i, contact[i]))
        if te > T[-1]:
            T.append(te)
            Ys.append(np.array(ye, dtype=float))
        tc, yc = te, np.array(ye, dtype=float)
    T = np.array(T)
    Y = np.array(Ys).T
    keep = np.concatenate([np.diff(T) > 0, [True]])
    T, Y = T[keep], Y[:, keep]
    F = np.array([rhs(t, y) for t, y in zip(T, Y.T, strict=True)], dtype=float).T
    calls[0] += T.size
    return hermite(T, Y, F, t_eval), calls[0], crossings
