"""Setup tuning: the Pareto front of ride comfort against road holding within the travel.

Two objectives, both minimised, on an ISO 8608 road at a speed (the metrics of
:func:`motovert.ride.ride_response`, computed with their analytic gradients by
:class:`motovert.analysis.ride_gradient.RideGradient`):

* ``weighted_acc_wk``: the ISO 2631-1 Wk-weighted RMS acceleration at the model's
  comfort point (the rider on a rider model, else the body's centre of mass) [m/s^2];
* ``tire_load_ratio``: the larger over the wheels of the dynamic tyre-load RMS over
  the static load ``sigma_F / F_static`` [-] (grip: the lower, the steadier the load).

Constraint: three times the RMS suspension travel within the usable stroke at each end
(``3 sigma <= stroke``: a Gaussian travel stays inside 99.7 % of the time).  The default
strokes (:data:`DEFAULT_STROKES_M`) are the travel from the static sag to the bump stop
of a sport motorcycle: a 120 mm fork and 130 mm of rear wheel travel with a third of
each taken by the sag, 80 mm and 87 mm; a car's quarter, 80 mm of bump travel.

Method: an epsilon-constraint sweep.  In logarithmic variables ``x = ln p`` (the
bounds are boxes in x, the gradients are the elasticities), SLSQP minimises
``ln a_w`` subject to ``ln(sigma_F / F_static) <= eps`` at each wheel (smooth: one
constraint per wheel instead of the non-smooth maximum) and the travel constraints,
for ``eps`` evenly spaced between the two anchors: the comfort optimum and the grip
optimum (``min t`` s.t. every wheel's ``ln ratio <= t``, then the best comfort at that
grip).  One more point improves on the baseline in both objectives when the baseline
is feasible and inside the bounds (``min a_w`` s.t. every wheel's ratio at most the
baseline's, started from the baseline; should the solver find nothing better, the
baseline itself joins the front).  Points that violate a constraint or are dominated
are dropped (a solver that stops early still returns a feasible setup, which then
has to survive the dominance test).

Recommended setup (:data:`RULE`): among the front's points no worse than the baseline
on both objectives (all points when the baseline is infeasible), the one closest to
the ideal point in objectives scaled to the front's range: the knee of the trade-off.
"""

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from motovert._defaults import DEFAULT_SPEED_M_S
from motovert._validate import check_count, check_positive, check_real, name_list
from motovert.analysis.ride_gradient import PADE_ORDER_MIN, RideGradient
from motovert.errors import InputError, ParameterError
from motovert.lti import pade_order_for
from motovert.ride import LIFT_OFF_LOAD_RATIO

__all__ = ["TuneResult", "tune", "OBJECTIVES", "DEFAULT_VARY", "DEFAULT_STROKES_M",
           "DEFAULT_BOUND_FACTORS", "RULE", "parse_bounds"]

#: The objectives, both minimised.
OBJECTIVES = ("weighted_acc_wk", "tire_load_ratio")
#: Varied parameters by default: the suspension's springs and dampers.
DEFAULT_VARY = {"motorcycle": ("k_sf", "k_sr", "c_sf", "c_sr"),
                "motorcycle_rider": ("k_sf", "k_sr", "c_sf", "c_sr"),
                "quarter_car": ("k_s", "c_s")}
#: Usable stroke [m] (front, rear) by model: from the static sag to the bump stop.
DEFAULT_STROKES_M = {"motorcycle": (0.080, 0.087), "motorcycle_rider": (0.080, 0.087),
                     "quarter_car": (0.080, None)}
#: Stroke of a graph file's travel outputs [m] (front, rear).
GENERIC_STROKES_M = (0.080, 0.080)
#: Default bounds: the given value times these factors.
DEFAULT_BOUND_FACTORS = (0.5, 2.0)
#: Default number of epsilon levels between (and including) the anchors.
DEFAULT_POINTS = 7
#: Most epsilon levels: each is one constrained optimisation (about 0.1-1 s), so 1000 is
#: already minutes; a hostile 10**9 allocated gigabytes and ran for ever.
MAX_POINTS = 1000
#: Safety margin of the travel and epsilon constraints in ln units (a point the solver
#: returns then satisfies them strictly, not to its tolerance).
_MARGIN = 1e-7
# ftol on ln a_w: 1e-9 is a relative change of 1e-9 in a_w, far below the metrics' accuracy
_SLSQP = {"maxiter": 200, "ftol": 1e-9}

#: How the recommended setup is chosen.
RULE = ("the knee of the front: among the Pareto points no worse than the baseline on "
        "both objectives (all points if the baseline breaks the travel constraint), the "
        "one nearest the ideal point (best a_w, best tyre-load ratio) with each objective "
        "scaled to the front's range")


@dataclass(frozen=True)
class TuneResult:
    """A Pareto front of comfort against road holding, its baseline and a recommendation.

    Attributes
    ----------
    model, params : str
    road_class : str
    speed : float
        [m/s]
    vary : list of str
    bounds : dict of str -> (float, float)
        [unit of each parameter]
    strokes : dict of str -> float
        Usable stroke per travel output [m].
    baseline, recommended : dict
        POINTs: ``params`` (every model key), ``weighted_acc_wk`` [m/s^2],
        ``tire_load_ratio`` [-], ``travel_3sigma_front``, ``travel_3sigma_rear`` [m]
        (None for an end the model does not have).
    pareto : list of dict
        The non-dominated POINTs, by increasing tyre-load ratio.
    baseline_feasible : bool
    rule : str
    """

    model: str
    params: str
    road_class: str
    speed: float
    vary: list
    bounds: dict
    strokes: dict
    baseline: dict
    recommended: dict
    pareto: list
    baseline_feasible: bool
    rule: str = RULE
    pade_order: int | None = field(default=None, repr=False)

    def to_dict(self):
        """JSON-ready dict (the ``motovert tune --json`` payload)."""
        return {"objectives": list(OBJECTIVES), "baseline": self.baseline,
                "recommended": self.recommended, "pareto": list(self.pareto),
                "model": self.model, "params": self.params, "road_class": self.road_class,
                "speed_m_s": self.speed, "vary": list(self.vary),
                "bounds": {k: list(v) for k, v in self.bounds.items()},
                "strokes_m": dict(self.strokes), "baseline_feasible": self.baseline_feasible,
                "rule": self.rule, "lift_off_likely": self.lift_off_likely}

    @property
    def lift_off_likely(self):
        """True if the recommendation's tyre-load ratio reaches 1/3 (the linear tyre would
        pull; see :data:`motovert.ride.LIFT_OFF_LOAD_RATIO`)."""
        return bool(self.recommended["tire_load_ratio"] >= LIFT_OFF_LOAD_RATIO)

    def table(self):
        """A readable text table of the front, the baseline and the recommendation."""
        cols = list(self.vary)
        head = (f"{'':<12}{'a_w [m/s2]':>11}{'F/F0 [-]':>10}{'3s front':>10}{'3s rear':>10}"
                + "".join(f"{c:>11}" for c in cols))

        def line(label, p):
            travel = [p["travel_3sigma_front"], p["travel_3sigma_rear"]]
            return (f"{label:<12}{p['weighted_acc_wk']:>11.4g}{p['tire_load_ratio']:>10.4g}"
                    + "".join("         -" if t is None else f"{t:>10.4g}" for t in travel)
                    + "".join(f"{p['params'][c]:>11.5g}" for c in cols))

        strokes = ", ".join(f"{k} {v * 1e3:g} mm" for k, v in self.strokes.items())
        lines = [f"tuning of {self.model} ({self.params}) on ISO 8608 road {self.road_class} at "
                 f"{self.speed:g} m/s: minimise a_w and max sigma_F/F_static, 3 sigma travel "
                 f"within the stroke ({strokes})", head, line("baseline", self.baseline)]
        if not self.baseline_feasible:
            lines.append("  (the baseline breaks the travel constraint)")
        lines += [line(f"pareto {i + 1}", p) for i, p in enumerate(self.pareto)]
        lines += [line("recommended", self.recommended), f"rule: {self.rule}"]
        if self.lift_off_likely:
            lines.append("WARNING: a tyre-load ratio >= 1/3 means the tyre lifts off now and "
                         "then; the linear ride does not hold there: check the setup with "
                         "motovert simulate --nonlinear")
        return "\n".join(lines)

    __str__ = table

    def plot(self, ax=None):
        """The front with the baseline and the recommendation (see
        :func:`motovert.plotting.tuning.pareto_plot`); returns the Figure."""
        from motovert.plotting.tuning import pareto_plot

        return pareto_plot(self, ax=ax)


def parse_bounds(items):
    """``["KEY=LO:HI", ...]`` as ``{KEY: (LO, HI)}`` (numbers parsed as such, never code).

    Raises
    ------
    InputError
        For text not of the form ``KEY=LO:HI`` or a repeated key.
    """
    out = {}
    for item in items or []:
        key, eq, rest = str(item).partition("=")
        lo, colon, hi = rest.partition(":")
        key = key.strip()
        if not (eq and colon and key):
            raise InputError(f"--bounds {item!r} must read KEY=LO:HI, e.g. k_sf=1e4:4e4")
        if key in out:
            raise InputError(f"--bounds gives {key} twice")
        try:
            out[key] = (float(lo), float(hi))
        except ValueError:
            raise InputError(f"--bounds {item!r}: LO and HI must be numbers") from None
    return out


def _check_vary(model, vary):
    if vary is None:
        vary = DEFAULT_VARY.get(model.name) or [k for k in DEFAULT_VARY["motorcycle"]
                                                 if k in model.schema]
        if not vary:
            raise InputError(f"give the parameters of {model.name} to vary (vary=..., "
                             f"--vary KEY,KEY); keys: {', '.join(model.schema)}")
    vary = name_list(vary, "varied parameter")
    if not vary:
        raise InputError(f"give at least one {model.name} parameter to vary; keys: "
                         f"{', '.join(model.schema)}")
    unknown = [k for k in vary if k not in model.schema]
    if unknown:
        raise InputError(f"unknown {model.name} parameter(s) to vary: "
                         f"{', '.join(map(repr, unknown))}; valid: {', '.join(model.schema)}")
    if len(set(vary)) != len(vary):
        raise InputError(f"a varied parameter is given twice: {', '.join(vary)}")
    return list(vary)


def _check_bounds(model, vary, values, bounds):
    if bounds is not None and not isinstance(bounds, Mapping):
        raise InputError(f"bounds must be a mapping {{KEY: (LO, HI)}}, got "
                         f"{type(bounds).__name__} {bounds!r:.60}")
    bounds = dict(bounds or {})
    extra = [k for k in bounds if k not in vary]
    if extra:
        raise InputError(f"bounds given for {', '.join(extra)}, which is not varied; varied: "
                         f"{', '.join(vary)}")
    out = {}
    for k in vary:
        spec = model.schema[k]
        if k in bounds:
            try:
                lo, hi = bounds[k]
            except (TypeError, ValueError):
                raise InputError(f"bounds of {k} must be a pair (LO, HI) [{spec.unit}], got "
                                 f"{bounds[k]!r}") from None
            lo = check_real(lo, f"lower bound of {k}", spec.unit, error=InputError)
            hi = check_real(hi, f"upper bound of {k}", spec.unit, error=InputError)
        else:
            if values[k] <= 0:
                raise InputError(f"{spec.description} {k} is {values[k]:g} [{spec.unit}]: the "
                                 f"default bounds scale it; give them as {k}=LO:HI")
            lo, hi = (f * values[k] for f in DEFAULT_BOUND_FACTORS)
        if lo <= 0:
            raise InputError(f"bounds of {k} must be > 0 [{spec.unit}] (tuning varies ln {k}), "
                             f"got {lo:g}:{hi:g}")
        if lo >= hi:
            raise InputError(f"bounds of {k} must have LO < HI [{spec.unit}], got {lo:g}:{hi:g}")
        out[k] = (float(lo), float(hi))
    return out


def _strokes(model, gradient, stroke_front, stroke_rear):
    """Usable stroke [m] per travel output (a one-wheel model's ``travel`` is its front)."""
    defaults = dict(zip(("front", "rear"), DEFAULT_STROKES_M.get(model.name, GENERIC_STROKES_M),
                        strict=True))
    given = {"front": stroke_front, "rear": stroke_rear}
    for end, value in given.items():
        if value is not None:
            check_positive(value, f"stroke_{end}", "m", label="usable suspension stroke",
                           error=InputError)
    if stroke_rear is not None and "travel_rear" not in gradient.travels:
        raise InputError(f"a rear stroke (stroke_rear, --stroke-rear) does not apply to "
                         f"{model.name}: it has one suspension (give the front stroke)")
    ends = {"travel_front": "front", "travel_rear": "rear", "travel": "front"}
    out = {}
    for o in gradient.travels:
        end = ends[o]
        value = given[end] if given[end] is not None else defaults[end]
        out[o] = float(value if value is not None else GENERIC_STROKES_M[0])
    return out


class _Problem:
    """The ride metrics in ln variables, memoised: values and gradients of every function."""

    def __init__(self, gradient, values, vary, strokes):
        self.gradient, self.values, self.vary, self.strokes = gradient, values, vary, strokes
        self.wheels = [f"tire_load_ratio_{w}" for w in gradient.tyres]
        self.x_base = np.log([values[k] for k in vary])
        self._cache = {}

    def params(self, x):
        """Every parameter at ``x`` (a baseline coordinate keeps its value exactly)."""
        return {**self.values, **{k: self.values[k] if xi == xb else float(np.exp(xi))
                                  for k, xi, xb in zip(self.vary, x, self.x_base, strict=True)}}

    def __call__(self, x):
        """{name: (ln value, d ln value / dx)} of a_w, each wheel's ratio and travel."""
        key = np.asarray(x, float).tobytes()
        if key not in self._cache:
            p = self.params(x)
            r = self.gradient.evaluate(p, self.vary)
            scale = np.exp(x)
            self._cache[key] = {k: (np.log(v), r.grad[k] * scale / v)
                                for k, v in r.value.items()}
        return self._cache[key]

    def point(self, x):
        """The POINT dict of a setup."""
        f = self(x)
        three = {o: 3 * float(np.exp(f[o][0])) for o in self.strokes}
        front = three.get("travel_front", three.get("travel"))
        return {"params": self.params(x), "weighted_acc_wk": float(np.exp(f["weighted_acc_wk"][0])),
                "tire_load_ratio": float(np.exp(f["tire_load_ratio"][0])),
                "travel_3sigma_front": front, "travel_3sigma_rear": three.get("travel_rear")}

    def feasible(self, x):
        f = self(x)
        return all(3 * np.exp(f[o][0]) <= s for o, s in self.strokes.items())

    def travel_constraints(self, n_extra=0):
        """SLSQP inequality constraints ``ln stroke - ln 3 sigma - margin >= 0``."""
        cons = []
        for o, s in self.strokes.items():
            c = np.log(s / 3) - _MARGIN
            cons.append({"type": "ineq",
                         "fun": lambda z, o=o, c=c: c - self(z[:len(self.vary)])[o][0],
                         "jac": lambda z, o=o: np.concatenate(
                             [-self(z[:len(self.vary)])[o][1], np.zeros(n_extra)])})
        return cons

    def ratio_constraints(self, eps):
        """Every wheel's ``ln ratio <= eps``."""
        return [{"type": "ineq", "fun": lambda x, w=w: eps - _MARGIN - self(x)[w][0],
                 "jac": lambda x, w=w: -self(x)[w][1]} for w in self.wheels]


def _minimise_comfort(problem, x0, box, cons):
    from scipy.optimize import minimize

    res = minimize(lambda x: problem(x)["weighted_acc_wk"][0], x0,
                   jac=lambda x: problem(x)["weighted_acc_wk"][1], method="SLSQP",
                   bounds=box, constraints=cons, options=_SLSQP)
    return np.clip(res.x, [b[0] for b in box], [b[1] for b in box])


def _minimise_grip(problem, x0, box):
    """min t s.t. every wheel's ln ratio <= t (the epigraph of the largest ratio)."""
    from scipy.optimize import minimize

    n = len(problem.vary)
    cons = problem.travel_constraints(1) + [
        {"type": "ineq", "fun": lambda z, w=w: z[n] - problem(z[:n])[w][0],
         "jac": lambda z, w=w: np.concatenate([-problem(z[:n])[w][1], [1.0]])}
        for w in problem.wheels]
    t0 = problem(x0)["tire_load_ratio"][0]
    res = minimize(lambda z: z[n], np.append(x0, t0), jac=lambda z: np.eye(n + 1)[n],
                   method="SLSQP", bounds=list(box) + [(None, None)], constraints=cons,
                   options=_SLSQP)
    return np.clip(res.x[:n], [b[0] for b in box], [b[1] for b in box])


def _dominates(a, b):
    return all(a[k] <= b[k] for k in OBJECTIVES) and any(a[k] < b[k] for k in OBJECTIVES)


def _front(points):
    """The non-dominated points without repeats, by increasing tyre-load ratio."""
    kept = [p for p in points if not any(_dominates(q, p) for q in points)]
    kept.sort(key=lambda p: (p["tire_load_ratio"], p["weighted_acc_wk"]))
    out = []
    for p in kept:
        if not out or any(abs(p[k] - out[-1][k]) > 1e-9 * abs(p[k]) for k in OBJECTIVES):
            out.append(p)
    return out


def _recommend(front, baseline, baseline_feasible):
    better = [p for p in front if all(p[k] <= baseline[k] for k in OBJECTIVES)]
    candidates = better if baseline_feasible and better else front
    lo = {k: min(p[k] for p in front) for k in OBJECTIVES}
    span = {k: max(p[k] for p in front) - lo[k] or 1.0 for k in OBJECTIVES}
    return min(candidates, key=lambda p: sum(((p[k] - lo[k]) / span[k]) ** 2
                                             for k in OBJECTIVES))


def tune(model, params=None, *, road_class="C", speed=DEFAULT_SPEED_M_S, vary=None,
         bounds=None, stroke_front=None, stroke_rear=None, n_points=DEFAULT_POINTS):
    """The Pareto front of comfort against tyre-load ratio, and a recommended setup.

    Parameters
    ----------
    model : VehicleModel or str
        A model with tyres (``tire_force_*`` outputs) and suspension travel outputs.
    params : optional
        The baseline parameter set.
    road_class : str
        ISO 8608 class (default "C").
    speed : float
        Forward speed V [m/s] (default 20).
    vary : sequence of str, optional
        Parameters to tune (default :data:`DEFAULT_VARY`: the springs and dampers).
    bounds : mapping of str -> (float, float), optional
        Range of each varied parameter [its unit], LO < HI, LO > 0 (default the given
        value times :data:`DEFAULT_BOUND_FACTORS`, 0.5 to 2).
    stroke_front, stroke_rear : float, optional
        Usable stroke [m] (default :data:`DEFAULT_STROKES_M`); a one-wheel model's
        suspension is its front.
    n_points : int
        Epsilon levels of the sweep, anchors included (2 to :data:`MAX_POINTS` = 1000,
        default 7).

    Returns
    -------
    TuneResult

    Raises
    ------
    InputError
        An unknown or repeated varied key, bounds with LO >= HI, LO <= 0 or NaN, a
        stroke <= 0 or NaN, a model without tyres, a bad road class or speed.

    Examples
    --------
    >>> from motovert.analysis.tuning import tune
    >>> t = tune("quarter_car", n_points=3)
    >>> t.recommended["weighted_acc_wk"] <= t.baseline["weighted_acc_wk"]
    True
    """
    from motovert.models import as_model

    model = as_model(model)
    pset = model.params(params)
    values = pset.to_dict()
    gradient = RideGradient(model, road_class, speed)
    if not gradient.tyres:
        raise InputError(f"{model.name} has no tyres (no tire_force outputs): the objective "
                         "tire_load_ratio is not defined for it")
    vary = _check_vary(model, vary)
    box_p = _check_bounds(model, vary, values, bounds)
    n_points = check_count(n_points, "n_points", 2)
    if n_points > MAX_POINTS:
        raise InputError(f"number of epsilon levels n_points must be <= {MAX_POINTS} [-] (each "
                         f"is one constrained optimisation), got {n_points}")
    strokes = _strokes(model, gradient, stroke_front, stroke_rear)
    gradient.check(values)
    for end, corner in (("lower", {k: lo for k, (lo, _) in box_p.items()}),
                        ("upper", {k: hi for k, (_, hi) in box_p.items()})):
        try:
            gradient.check({**values, **corner})
        except ParameterError as error:  # say it is the box, not the user's set
            box = ", ".join(f"{k} = {v:g}" for k, v in corner.items())
            raise InputError(f"the tuning box's {end} corner ({box}) cannot be analysed: "
                             f"{error}; narrow the bounds (--bounds KEY=LO:HI)") from None
    gradient = RideGradient(model, road_class, speed,
                            pade_order=_pade_order(model, gradient, values, box_p))
    problem = _Problem(gradient, values, vary, strokes)
    box = [tuple(np.log(box_p[k])) for k in vary]
    x_base = problem.x_base
    x0 = np.clip(x_base, [b[0] for b in box], [b[1] for b in box])
    baseline = problem.point(x_base)
    baseline_feasible = problem.feasible(x_base)
    travel = problem.travel_constraints()

    comfort = _minimise_comfort(problem, x0, box, travel)
    grip = _minimise_grip(problem, x0, box)
    t_grip = problem(grip)["tire_load_ratio"][0]
    grip = _minimise_comfort(problem, grip, box, travel + problem.ratio_constraints(
        t_grip + 1e-6))
    solutions = [comfort, grip]
    eps = np.linspace(problem(grip)["tire_load_ratio"][0],
                      problem(comfort)["tire_load_ratio"][0], n_points)[1:-1]
    start = grip
    for e in eps:
        start = _minimise_comfort(problem, start, box, travel + problem.ratio_constraints(e))
        solutions.append(start)
    inside = bool(np.all(x_base == x0))
    if baseline_feasible and inside:
        solutions.append(_minimise_comfort(
            problem, x_base, box, travel + problem.ratio_constraints(
                np.log(baseline["tire_load_ratio"]))))
    points = [problem.point(x) for x in solutions if problem.feasible(x)]
    if baseline_feasible and inside and not any(
            all(p[k] <= baseline[k] for k in OBJECTIVES) for p in points):
        points.append(baseline)  # nothing better found: the baseline is the recommendation
    if not points:
        raise InputError(f"no setup of {', '.join(vary)} within the bounds keeps 3 sigma of "
                         f"the travel within the stroke ({_stroke_text(strokes)}) on road "
                         f"{gradient.road_class} at {gradient.speed:g} m/s; widen the bounds "
                         "or give a longer stroke")
    front = _front(points)
    return TuneResult(model.name, pset.name, gradient.road_class, gradient.speed, vary, box_p,
                      strokes, baseline, _recommend(front, baseline, baseline_feasible), front,
                      baseline_feasible, pade_order=gradient.pade_order)


def _stroke_text(strokes):
    return ", ".join(f"{o} {s * 1e3:g} mm" for o, s in strokes.items())


def _pade_order(model, gradient, values, box):
    """One Pade order for the whole sweep (a fixed order keeps the objectives smooth):
    the ride's rule at the stiffest corner of the box, at least :data:`PADE_ORDER_MIN`."""
    if gradient.rear is None:
        return None
    stiff = {**values, **{k: hi for k, (_, hi) in box.items()}}
    numeric = model.numeric(stiff)
    from motovert.graph import state_matrix

    omega = np.abs(np.linalg.eigvals(state_matrix(numeric.M, numeric.C, numeric.K))).max()
    return pade_order_for(model.wheelbase_value(stiff) / gradient.speed, omega,
                          minimum=PADE_ORDER_MIN)
