"""Explicit Runge-Kutta integration without per-step Python overhead.

``scipy.integrate.solve_ivp`` drives its ``RK45`` and ``DOP853`` steppers from Python: each
step costs tens of microseconds of bookkeeping around the right-hand side calls, which
dominates a simulation whose ``max_step`` is the 1 ms output step.  scipy ships the same
Dormand-Prince pairs as compiled code (Hairer's ``dopri5`` and ``dop853`` through
``scipy.integrate.ode``): the step loop, the error norm
``sqrt(mean((err / (atol + rtol max(|y|, |y_new|)))^2))`` and the step-size control run in
Fortran, and only the right-hand side is Python.  The accepted steps are reported back
(``solout``); the output times between them are filled by cubic Hermite interpolation of
the states and their derivatives at the step ends, whose error is below
``h^4 max|y''''| / 384`` for a step h, the order of the embedded error estimate.
"""

import numpy as np
from scipy.integrate import ode

from motovert.errors import ConvergenceError

__all__ = ["FAST_METHODS", "integrate"]

#: solve_ivp method names with a compiled equivalent: the same Dormand-Prince pair.
FAST_METHODS = {"RK45": "dopri5", "DOP853": "dop853"}


def integrate(rhs, t0, t1, y0, t_eval, *, method, rtol, atol, max_step):
    """Integrate y' = rhs(t, y) from t0 to t1 and return the states at ``t_eval``.

    Parameters
    ----------
    rhs : callable
        ``rhs(t, y) -> dy/dt`` (a sequence of floats).
    t0, t1 : float
        Start and end times [s], t1 > t0.
    y0 : numpy.ndarray
        Initial state.
    t_eval : numpy.ndarray
        Increasing output times in [t0, t1] [s].
    method : {"RK45", "DOP853"}
        The Dormand-Prince pair (5(4) or 8(5,3)), as in solve_ivp.
    rtol, atol : float
        Relative and absolute tolerances.
    max_step : float
        Largest step [s].

    Returns
    -------
    y : numpy.ndarray
        States at ``t_eval``, shape (len(y0), len(t_eval)).
    nfev : int
        Right-hand side evaluations.

    Raises
    ------
    ConvergenceError
        If the integrator stops before t1.
    """
    calls = [0]

    def f(t, y):
        calls[0] += 1
        return rhs(t, y)

    ts, ys = [], []

    def solout(t, y):
        ts.append(t)
        ys.append(y.copy())

    solver = run_compiled(f, solout, t0, t1, y0, method=method, rtol=rtol, atol=atol,
                          max_step=max_step)
    if not solver.successful() or not ts or ts[-1] < t1 - 1e-12 * max(1.0, abs(t1)):
        reached = ts[-1] if ts else t0
        raise stalled(method, solver, reached)
    T = np.array(ts)
    Y = np.array(ys).T
    keep = np.concatenate([np.diff(T) > 0, [True]])   # the initial point may repeat
    T, Y = T[keep], Y[:, keep]
    F = np.array([rhs(t, y) for t, y in zip(T, Y.T, strict=True)], dtype=float).T
    calls[0] += T.size
    return hermite(T, Y, F, t_eval), calls[0]


def run_compiled(f, solout, t0, t1, y0, *, method, rtol, atol, max_step):
    """Run the compiled Dormand-Prince pair of ``method`` on y' = f(t, y) from t0 towards t1.

    Every accepted step is reported to ``solout(t, y)`` (which may return -1 to stop).  The
    step budget is 20 times the steps of ``max_step`` plus 1000, so only a step size that
    collapses exhausts it.  Returns the solver (``successful()``, ``get_return_code()``).
    """
    # scipy calls f and solout from Fortran and prints, then drops, what they raise (a
    # Ctrl-C among it): keep the first exception, stop at the next step, raise it here.
    raised = []

    def guarded_f(t, y):
        try:
            return f(t, y)
        except BaseException as exc:  # noqa: B036 - re-raised below, after the solver
            if not np.all(np.isfinite(y)):  # math.sin(inf) and the like: a diverged state
                raised.append(ConvergenceError(
                    f"the {method} integrator diverged: the state left the floating-point "
                    f"range at t = {t:.6g} s; check the parameters and the road"))
            raised.append(exc)
            return np.zeros_like(y)

    def guarded_solout(t, y):
        if raised:
            return -1
        try:
            return solout(t, y)
        except BaseException as exc:  # noqa: B036 - re-raised below, after the solver
            raised.append(exc)
            return -1

    steps = int((t1 - t0) / max_step) + 1
    solver = ode(guarded_f).set_integrator(FAST_METHODS[method], rtol=rtol, atol=atol,
                                           max_step=max_step,
                                           nsteps=min(2**31 - 1, 20 * steps + 1000))
    solver.set_solout(guarded_solout)
    solver.set_initial_value(np.asarray(y0, dtype=float), t0)
    solver.integrate(t1)
    if raised:
        raise raised[0]
    return solver


def stalled(method, solver, reached):
    """The :class:`ConvergenceError` of a compiled run that stopped at ``reached`` [s]."""
    return ConvergenceError(f"the {method} integrator ({FAST_METHODS[method]}) failed at "
                            f"t = {reached:.6g} s (code {solver.get_return_code()}); "
                            "the step size fell too far: check the parameters and the road")


def hermite(T, Y, F, t):
    """Cubic Hermite interpolant of the samples (T, Y, Y' = F) at the times t.

    Exact at the sample times; between them the interpolant matches the values and
    derivatives at both ends.
    """
    t = np.asarray(t, dtype=float)
    i = np.clip(np.searchsorted(T, t, side="right") - 1, 0, max(T.size - 2, 0))
    if T.size == 1:
        return np.repeat(Y, t.size, axis=1)
    h = T[i + 1] - T[i]
    s = (t - T[i]) / h
    s2, s3 = s * s, s * s * s
    h00, h10, h01, h11 = 2 * s3 - 3 * s2 + 1, s3 - 2 * s2 + s, -2 * s3 + 3 * s2, s3 - s2
    return (h00 * Y[:, i] + h10 * h * F[:, i] + h01 * Y[:, i + 1] + h11 * h * F[:, i + 1])
