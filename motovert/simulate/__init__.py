"""Time simulation: bumps, steps, sine sweeps and random roads, linear and nonlinear.

The road is a function of distance (:mod:`motovert.profiles`, or :class:`RandomRoad` for
an ISO 8608 random road) sampled at the speed V under each wheel: the front wheel is at
x = 0 at t = 0 and the rear wheel meets every point (a + b) / V later.

* :func:`simulate_linear`: the linearised model, discretised exactly for inputs linear
  between the samples as python-control's ``forced_response`` does (tyre damping realised
  properly, see :mod:`motovert.simulate.linear`);
* :func:`simulate_nonlinear`: the exact equations (pitch through sin/cos of the rigid
  arms) with unilateral tyres, through ``scipy.integrate.solve_ivp``;
* :func:`simulate`: either, by a flag.

Both return a :class:`SimulationResult`: every named output of the model against time,
deviations from the static equilibrium by default, with ``max``/``min``/``peak``/``rms``
summaries, the lift-off intervals, ``to_dict()``, ``to_csv()`` and ``plot()``.  A linear
result in which a tyre would pull says so: ``valid`` is False past ``first_lift_off_time``.

No silent aliasing: the time step (and the nonlinear integrator's largest step) must
resolve the road, dt <= 1 / (10 f) for the road's highest significant temporal frequency
f at the speed V (:func:`road_frequency`); a coarser step is refined and the result's
``notes`` say so (or, with ``refine=False``, refused with the dt needed).  Resource
guard: :func:`simulation_memory` estimates the memory from the samples and the model's
sizes, and a simulation above ``max_memory`` (default :data:`MAX_MEMORY`, 2 GiB) is
refused before it starts.

Examples
--------
>>> from motovert.profiles import CosineBump
>>> from motovert.simulate import simulate
>>> res = simulate("motorcycle", road=CosineBump(0.02, 0.5), speed=10.0, duration=1.0)
>>> res.valid, round(res.first_lift_off_time, 3)   # the linear front tyre would pull
(False, 0.036)
>>> sorted(res.to_dict())[:5]
['absolute', 'comfort', 'dt', 'dt_requested', 'first_lift_off_time']
"""

from motovert.simulate._common import (
    MAX_MEMORY,
    MAX_SAMPLES,
    check_time_step,
    fastest_mode,
    road_time_step,
    simulation_memory,
    time_grid,
)
from motovert.simulate.result import SimulationResult, lift_off_intervals
from motovert.simulate.roads import (
    ROAD_KINDS,
    RandomRoad,
    RoadSignals,
    road_frequency,
    road_from_spec,
)

__all__ = [
    "simulate",
    "simulate_linear",
    "simulate_nonlinear",
    "SimulationResult",
    "RandomRoad",
    "RoadSignals",
    "road_from_spec",
    "ROAD_KINDS",
    "time_grid",
    "check_time_step",
    "fastest_mode",
    "road_frequency",
    "road_time_step",
    "simulation_memory",
    "MAX_MEMORY",
    "MAX_SAMPLES",
    "lift_off_intervals",
    "nonlinear_system",
    "NonlinearSystem",
    "METHODS",
]


#: The integrators, imported on first use: the nonlinear one loads scipy.integrate, which
#: the checks and the road tools above do not need (the report's main process refuses a
#: bad bump run with them before any analysis).
_LAZY = {"simulate_linear": "motovert.simulate.linear",
         "simulate_nonlinear": "motovert.simulate.nonlinear",
         "nonlinear_system": "motovert.simulate.nonlinear",
         "NonlinearSystem": "motovert.simulate.nonlinear",
         "METHODS": "motovert.simulate.nonlinear"}


def __getattr__(name):
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_LAZY))


def simulate(model, params=None, *, road, speed, duration, dt=1e-3, nonlinear=False,
             x0=None, forces=None, absolute=False, **options):
    """Simulate a model over a road: :func:`simulate_linear`, or with ``nonlinear=True``
    :func:`simulate_nonlinear` (``options`` go to it: unilateral, method, rtol, atol,
    max_step, solver_loop).

    Parameters
    ----------
    model : VehicleModel or str
    params : str, path, mapping or ParameterSet, optional
    road : Profile
        The road profile (the front wheel at x = 0 at t = 0).
    speed : float
        Forward speed V > 0 [m/s].
    duration : float
        Simulated time T > 0 [s].
    dt : float, optional
        Output time step [s] (default 1 ms), at most 1/(10 f_max).
    nonlinear : bool, optional
        Integrate the nonlinear equations with unilateral tyres (default False).
    x0, forces, absolute, refine, max_memory
        See :func:`simulate_linear` (``refine`` and ``max_memory`` go to either).

    Returns
    -------
    SimulationResult
    """
    common = dict(road=road, speed=speed, duration=duration, dt=dt, x0=x0, forces=forces,
                  absolute=absolute)
    from motovert._validate import check_options

    if nonlinear:
        from motovert.simulate.nonlinear import simulate_nonlinear as run
    else:
        from motovert.simulate.linear import simulate_linear as run
    # rtol without nonlinear=True was "TypeError: simulate_linear() got an unexpected
    # keyword argument 'rtol'"
    check_options(options, run, ("model", "params", *common),
                  ("option(s)", f"of the {'non' if nonlinear else ''}linear simulation"))
    return run(model, params, **common, **options)
