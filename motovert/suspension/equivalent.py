"""Statistical (Gaussian equivalent) linearisation of suspension hardware on a random road.

On an ISO 8608 road the suspension's extension rate v and compression d are, for the
linear vehicle, zero-mean Gaussian processes with RMS values sigma_v, sigma_d.  The
linear damper that dissipates the same mean power and best fits the curve F in the
mean-square sense is (Roberts & Spanos, *Random Vibration and Statistical
Linearization*, 1990, ch. 4)::

    c_eq = E[F(v) v] / E[v^2]        k_eq = E[(S(d) + B(d)) d] / E[d^2]

(S the spring curve or ``k d``, B the bump stop and top-out spring).  For a
piecewise-linear F with segments ``F = a_i + b_i v`` on ``[v_i, v_i+1]`` the
expectation is exact in closed form: with z = v / sigma, phi and Phi the standard
normal density and distribution and ``psi(z) = Phi(z) - z phi(z)``::

    c_eq = sum_i  a_i / sigma (phi(z_i) - phi(z_i+1)) + b_i (psi(z_i+1) - psi(z_i))

(the two extrapolated segments reach to -inf and +inf); a linear F = c v gives c.
sigma_v and sigma_d depend on c_eq and k_eq, so the two are iterated to a fixed
point: the RMS values of the linear model with the current coefficients come from the
spectral ride analysis (:func:`motovert.ride.ride_response` on the state space whose
outputs are each hardware corner's deflection and its rate), the coefficients are
updated, until the largest relative change is below ``tol``.

The mean is iterated too.  The extension rate of a stationary motion has zero mean, but
an asymmetric damper has a mean force ``E[D(v)]`` on the road (rebound stronger than
compression: > 0, pulling the ends together), which the spring and stops in parallel
carry: the suspension's mean force is its static one (each suspension of the zoo's models
is the only support in its load path), so the mean compression mu solves
``E[S(d) + B(d)] = E[D(v)]`` with d ~ N(mu, sigma_d^2), and the stiffness is the Gaussian
equivalent about that mean, ``k_eq = E[(S + B)(d) (d - mu)] / sigma_d^2`` (= E[S' + B']
by Stein's lemma; for the piecewise-linear S + B in closed form as above, in d - mu).
With a linear spring and no stops, mu = E[D(v)] / k and k_eq = k; with a progressive
spring or a bump stop the packed-down suspension is stiffer.  The linear model's
fluctuations are about the mean position; ``rms_from_static`` =
``sqrt(mu^2 + sigma_d^2)`` is the RMS compression from the static position.  The test
suite measures the accuracy against long nonlinear simulations on the quarter car (see
the user guide).
"""

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from motovert._validate import check_count, check_positive
from motovert.errors import ConvergenceError, InputError
from motovert.models import as_model
from motovert.models.parameters import ParameterSet
from motovert.suspension.curves import Curve
from motovert.suspension.hardware import corner_edges

__all__ = ["gaussian_equivalent", "gaussian_mean", "mean_compression",
           "equivalent_linearisation", "equivalent_sweep",
           "EquivalentResult", "linearised_params", "describe", "spring_curve",
           "LINEARISATIONS"]

#: The linearisations of hardware the linear analyses offer.
LINEARISATIONS = ("tangent", "equivalent")


def _phi(z):
    return 0.0 if math.isinf(z) else math.exp(-0.5 * z * z) / math.sqrt(2 * math.pi)


def _Phi(z):
    from scipy import special  # here: importing scipy.special would slow every CLI start

    return 0.5 * special.erfc(-z / math.sqrt(2))


def _psi(z):
    if math.isinf(z):
        return 1.0 if z > 0 else 0.0
    return _Phi(z) - z * _phi(z)


def _sigma(sigma):
    return check_positive(sigma, "sigma", "-", label="RMS of the curve's abscissa",
                          error=InputError)


def _segments(curve, sigma, mean=0.0):
    """Each linear piece of the curve in the centred variable y = v - mean,
    ``F = a + slope y``, with its ends in units of sigma: ``(a, slope, z_lower,
    z_upper)``, the outer pieces running to -inf and +inf."""
    x, f, b = curve.x, curve.force, curve.slopes
    edges = [-math.inf, *x[1:-1], math.inf]
    for i, slope in enumerate(b):
        yield (f[i] + slope * (mean - x[i]), slope, (edges[i] - mean) / sigma,
               (edges[i + 1] - mean) / sigma)


def gaussian_equivalent(curve, sigma, mean=0.0):
    """``E[F(v) (v - mu)] / sigma^2`` for v Gaussian of mean ``mu`` and standard deviation
    ``sigma`` (see the module; ``E[F(v) v] / E[v^2]`` for the zero mean).

    Parameters
    ----------
    curve : Curve
        A piecewise-linear curve (or any object with ``x``, ``force`` and ``slopes``).
    sigma : float
        Standard deviation of the abscissa [m/s or m], > 0.
    mean : float, optional
        Its mean mu [m/s or m] (default 0).

    Returns
    -------
    float
        The equivalent coefficient [N s/m or N/m]: by Stein's lemma the mean slope
        ``E[F'(v)]`` of the curve under that Gaussian.

    Examples
    --------
    >>> c = Curve("damper", [-1.0, 0.0, 1.0], [-1000.0, 0.0, 3000.0])
    >>> round(gaussian_equivalent(c, 0.3), 6)   # half-way between 1000 and 3000
    2000.0
    """
    sigma = _sigma(sigma)
    terms = []
    for a, slope, zl, zu in _segments(curve, sigma, mean):
        terms.append(a / sigma * (_phi(zl) - _phi(zu)))
        terms.append(slope * (_psi(zu) - _psi(zl)))
    return math.fsum(terms)


def gaussian_mean(curve, sigma, mean=0.0):
    """``E[F(v)]`` for v Gaussian of mean ``mu`` (default 0) and standard deviation
    ``sigma`` [N] (closed form per segment, in y = v - mu:
    ``a_i (Phi(z_i+1) - Phi(z_i)) + b_i sigma (phi(z_i) - phi(z_i+1))``).

    Zero for an odd curve about a zero mean; for an asymmetric damper the mean force that
    packs the suspension down (rebound stronger than compression: > 0).
    """
    sigma = _sigma(sigma)
    terms = []
    for a, slope, zl, zu in _segments(curve, sigma, mean):
        terms.append(a * (_Phi(zu) - _Phi(zl)))
        terms.append(slope * sigma * (_phi(zl) - _phi(zu)))
    return math.fsum(terms)


def spring_curve(corner, k):
    """The corner's spring and stops as one piecewise-linear :class:`Curve` (k [N/m] the
    linear stiffness, used where there is no spring curve)."""
    knots = {0.0, -1.0, 1.0}
    if corner.spring is not None:
        knots |= set(corner.spring.x)
    if corner.stop is not None:
        knots |= {d for _, d in corner.stop.thresholds()}
    lo, hi = min(knots), max(knots)
    knots |= {lo - 1.0, hi + 1.0}  # beyond every corner: the ends carry the outer slopes
    x = sorted(knots)
    force = [corner.spring_force(d, k) for d in x]
    return Curve("spring", x, force, where=f"{corner.name} spring and stops")


@dataclass(frozen=True, eq=False)
class EquivalentResult:
    """Equivalent linearisation of one parameter set's hardware on one road at one speed.

    Attributes
    ----------
    params : ParameterSet
        The set with the equivalent coefficients (``linearisation == "equivalent"``).
    coefficients, tangent : dict of str -> float
        Equivalent and tangent value of every replaced parameter [N/m or N s/m].
    rms : dict of str -> dict
        Per corner the RMS extension rate ``velocity`` [m/s] and the standard deviation
        of the deflection ``deflection`` [m] of the converged linear model, the damper's
        mean force ``mean_damper_force`` [N], the mean compression it causes,
        ``mean_compression`` [m] (packing: an asymmetric damper lowers the mean ride
        position; see :func:`mean_compression`), and the RMS compression from the static
        position ``rms_from_static`` = sqrt(mean^2 + deflection^2) [m].
    iterations : int
        Fixed-point iterations to convergence.
    history : list of dict
        The coefficients after each iteration, the corners' ``mean_compression`` [m]
        and the relative ``change``.
    road_class : str or None
    gd_n0 : float
        Road roughness [m^3].
    speed : float
        Forward speed [m/s].
    tol : float
        Relative change at which the iteration stopped.
    """

    params: ParameterSet
    coefficients: dict
    tangent: dict
    rms: dict
    iterations: int
    history: list = field(repr=False)
    road_class: str | None
    gd_n0: float
    speed: float
    tol: float

    def to_dict(self):
        """Plain JSON types."""
        return {"linearisation": "equivalent", "coefficients": dict(self.coefficients),
                "tangent": dict(self.tangent), "rms": {k: dict(v) for k, v in self.rms.items()},
                "iterations": self.iterations, "history": [dict(h) for h in self.history],
                "road_class": self.road_class, "gd_n0": self.gd_n0, "speed_m_s": self.speed,
                "tol": self.tol, "params": self.params.name}

    def table(self):
        """A short text summary."""
        road = self.road_class or f"Gd(n0) = {self.gd_n0:.3g} m^3"
        lines = [f"equivalent (Gaussian statistical) linearisation on ISO road {road} at "
                 f"{self.speed:g} m/s: converged in {self.iterations} iterations"]
        for key, value in self.coefficients.items():
            lines.append(f"  {key:<8} {value:>12.6g}   (tangent {self.tangent[key]:.6g})")
        for corner, r in self.rms.items():
            lines.append(f"  {corner}: RMS extension rate {r['velocity']:.4g} m/s, RMS "
                         f"deflection {r['deflection'] * 1e3:.4g} mm, mean compression "
                         f"(packing) {r['mean_compression'] * 1e3:.4g} mm, RMS from static "
                         f"{r['rms_from_static'] * 1e3:.4g} mm")
        return "\n".join(lines)

    __str__ = table

    def plot(self, fig=None):
        """The curves with their tangent and equivalent lines
        (:func:`motovert.plotting.suspension.hardware_plot`)."""
        from motovert.plotting.suspension import hardware_plot

        return hardware_plot(self.params, equivalent=self, fig=fig)


def _corner_system(model, pset, edges):
    """A state space from the road inputs to every corner's deflection and its rate."""
    import control  # here, not at the top: the CLI's linear subcommands import this module

    from motovert.lti import realisation

    numeric = model.numeric(pset)
    real = realisation(model, numeric, road="displacement")
    maps = _deflection_rows(model, tuple(e.name for e in edges.values()))(numeric)
    n, nr = len(model.coordinates), len(model.road_inputs)
    A, B = real["A"], real["B"][:, :nr]
    C = np.hstack([maps["q"], np.zeros((len(edges), n))])
    D = np.asarray(maps["road"], dtype=float)
    names = list(edges)
    for k, name in enumerate(names):
        if np.any(np.abs(D[k]) > 0) and pset.hardware.corners[name].damper is not None:
            raise InputError(f"the {name} suspension of {model.name} acts on the road directly "
                             "(no unsprung mass): its extension rate has no finite RMS on an "
                             "ISO road, so its damper curve has no equivalent linearisation")
    Cv, Dv = C @ A, C @ B
    outputs = [f"{c}_deflection" for c in names] + [f"{c}_velocity" for c in names]
    return control.ss(A, B, np.vstack([C, Cv]), np.vstack([D, Dv]), inputs=model.road_inputs,
                      outputs=outputs, name=f"{model.name}_suspension")


@lru_cache(maxsize=32)
def _deflection_rows(model, edge_names):
    """The linearised rows of the edges' deflections (lambdified once per model)."""
    return model.linear.output_function([model.eom.across[e] for e in edge_names])


def _rms(model, pset, edges, road, ride_options):
    from motovert.ride import ride_response

    system = _corner_system(model, pset, edges)
    result = ride_response(system, outputs=list(system.output_labels),
                           wheelbase=model.wheelbase_value(pset), **road, **ride_options)
    return {c: {"velocity": float(result.rms[f"{c}_velocity"]),
                "deflection": float(result.rms[f"{c}_deflection"])} for c in edges}, result


def mean_compression(curve, sigma, force):
    """The mean compression mu [m] at which the spring-and-stops ``curve`` carries the
    mean force ``force`` [N] under a Gaussian compression of standard deviation ``sigma``
    [m]: the root of ``E[S(d)] = force``, d ~ N(mu, sigma^2).

    ``E[S]`` rises with mu (its slope ``E[S']`` is the equivalent stiffness, > 0), so the
    root is bracketed by stepping out from 0 and found by Brent's method to 1e-15 m.
    """
    from scipy.optimize import brentq

    def excess(mu):
        return gaussian_mean(curve, sigma, mu) - force

    f0 = excess(0.0)
    if f0 == 0.0:
        return 0.0
    step = math.copysign(max(abs(f0) / max(curve.tangent(), 1e-300), sigma), -f0)
    lo, hi = 0.0, step
    for _ in range(200):
        if math.copysign(1.0, excess(hi)) != math.copysign(1.0, f0):
            break
        lo, hi = hi, 2.0 * hi
    else:
        raise ConvergenceError(f"no mean compression carries the mean force {force:.6g} N "
                               f"on {curve.where} (its force does not reach it)")
    return brentq(excess, min(lo, hi), max(lo, hi), xtol=1e-15, rtol=4 * np.finfo(float).eps)


def _update(pset, rms):
    """The coefficients and the mean state of every corner for the RMS values ``rms``
    (``pset``: the set as read, whose stiffness is the linear one where a corner has a
    stop but no spring curve).

    The extension rate has zero mean (the motion is stationary), so the damping is
    ``E[D(v) v] / sigma_v^2``; the damper's mean force ``E[D(v)]`` must be carried by the
    spring and stops in parallel (the body and the wheel are in mean equilibrium and each
    suspension of the zoo's models is the only support in its load path, so its mean
    force is its static one), which fixes the mean compression mu
    (:func:`mean_compression`); the stiffness is then ``E[S(d) (d - mu)] / sigma_d^2``
    about that mean.  Returns ``(coefficients, {corner: {"mean_damper_force",
    "mean_compression"}})``.
    """
    out, means = {}, {}
    for name, corner in pset.hardware.corners.items():
        r = rms[name]
        damper_mean = 0.0
        if corner.damper is not None:
            if r["velocity"] == 0.0:
                out[corner.damper_key] = corner.damper.tangent()
            else:
                out[corner.damper_key] = gaussian_equivalent(corner.damper, r["velocity"])
                damper_mean = gaussian_mean(corner.damper, r["velocity"])
        k = pset[corner.spring_key]
        total = spring_curve(corner, k if corner.spring is None else 0.0)
        mu = 0.0 if r["deflection"] == 0.0 else mean_compression(total, r["deflection"],
                                                                    damper_mean)
        if corner.spring is not None or corner.stop is not None:
            out[corner.spring_key] = (total.tangent() if r["deflection"] == 0.0
                                      else gaussian_equivalent(total, r["deflection"], mu))
        means[name] = {"mean_damper_force": damper_mean, "mean_compression": mu}
    return out, means


def _change(new, old, means, old_means, rms):
    """The largest relative change of a coefficient, or of a mean compression relative
    to its corner's RMS deflection."""
    changes = [abs(new[k] - old[k]) / max(abs(old[k]), 1e-300) for k in new]
    changes += [abs(m["mean_compression"] - old_means[c]["mean_compression"])
                / max(rms[c]["deflection"], 1e-300) for c, m in means.items()]
    return max(changes, default=0.0)


def equivalent_linearisation(model, params=None, *, road_class="C", speed=20.0, gd_n0=None,
                             tol=1e-8, max_iter=100, **ride_options):
    """Gaussian equivalent linearisation of a parameter set's hardware (see the module).

    Parameters
    ----------
    model : VehicleModel or str
    params : str, path or ParameterSet
        A set with hardware (:attr:`ParameterSet.hardware`), e.g. a TOML file with
        ``[curves.damper_front]``.
    road_class : str, optional
        ISO 8608 class "A".."H" (default "C").
    speed : float, optional
        Forward speed V [m/s] (default 20).
    gd_n0 : float, optional
        Road roughness Gd(n0) [m^3] instead of a class.
    tol : float, optional
        Largest relative change of a coefficient at convergence (default 1e-8).
    max_iter : int, optional
        Most fixed-point iterations (default 100).
    **ride_options
        Passed to :func:`motovert.ride.ride_response` (``bound``, ``band_hz``, ...).

    Returns
    -------
    EquivalentResult

    Raises
    ------
    InputError
        For a set without hardware, or a damper curve on a suspension that acts on the
        road directly.
    ConvergenceError
        If the iteration has not converged after ``max_iter`` iterations.
    """
    _check_ride_options(ride_options)
    model = as_model(model)
    pset = model.params(params)
    if pset.hardware is None:
        raise InputError(f"parameter set {pset.name!r} of {model.name} has no suspension "
                         "hardware (curves or bump stops) to linearise")
    tol = check_positive(tol, "tol", "-", label="relative tolerance", error=InputError)
    max_iter = check_count(max_iter, "max_iter", 1)
    speed = check_positive(speed, "V", "m/s", label="forward speed", error=InputError)
    edges = corner_edges(model, pset.hardware)
    road = {"road_class": road_class, "speed": speed, "gd_n0": gd_n0}
    pset = ParameterSet(pset.schema, {**pset.to_dict(), **pset.hardware.tangents()},
                        name=pset.name, notes=pset.notes, hardware=pset.hardware)
    current = pset
    tangent, means = _update(pset, _zero_rms(edges))
    tangent = {k: pset[k] for k in tangent}
    coefficients = dict(tangent)
    history = []
    for iteration in range(1, max_iter + 1):
        rms, ride = _rms(model, current, edges, road, ride_options)
        new, new_means = _update(pset, rms)
        change = _change(new, coefficients, new_means, means, rms)
        coefficients, means = new, new_means
        history.append({**new, "mean_compression": {c: m["mean_compression"]
                                                    for c, m in means.items()},
                        "change": change})
        notes = (f"{pset.notes}; then by their Gaussian equivalents on the road (iteration "
                 f"{iteration}): " + ", ".join(f"{k} = {v:.6g}" for k, v in new.items()))
        current = ParameterSet(pset.schema, {**pset.to_dict(), **new},
                               name=f"{pset.name} (equivalent)", notes=notes,
                               hardware=pset.hardware, linearisation="equivalent")
        if change <= tol:
            rms, ride = _rms(model, current, edges, road, ride_options)
            for c, r in rms.items():  # the mean state of the converged coefficients
                r.update(means[c])
                r["rms_from_static"] = math.hypot(r["mean_compression"], r["deflection"])
            return EquivalentResult(current, dict(new), tangent, rms, iteration, history,
                                    ride.road_class, ride.gd_n0, speed, tol)
    raise ConvergenceError(f"the equivalent linearisation of {pset.name!r} did not converge in "
                           f"{max_iter} iterations (last relative change {change:.3g} > "
                           f"tol = {tol:g})")


#: Options of :func:`motovert.ride.ride_response` the linearisation sets itself.
_OWN_RIDE_OPTIONS = ("outputs", "wheelbase", "road_class", "speed", "gd_n0")


def _check_ride_options(options):
    """Refuse a ``**ride_options`` key that ride_response does not take, or that the
    linearisation sets itself (a TypeError deep in the first iteration otherwise)."""
    from motovert._validate import check_options
    from motovert.ride import ride_response

    check_options(options, ride_response, ("system_or_model", "params") + _OWN_RIDE_OPTIONS,
                  ("ride option(s)", "of the equivalent linearisation"))


def _zero_rms(edges):
    return {c: {"velocity": 0.0, "deflection": 0.0} for c in edges}


def equivalent_sweep(model, params=None, *, road_classes="ABCDE", speeds=(20.0,), **options):
    """:func:`equivalent_linearisation` over road classes and speeds.

    Returns
    -------
    dict
        ``road_classes``, ``speeds`` [m/s] and ``coefficients``: ``{key: array (classes,
        speeds)}`` [N/m or N s/m], with ``tangent`` ``{key: value}`` and ``units``
        ``{key: unit}``; plot it with :func:`motovert.plotting.suspension.equivalent_plot`.
    """
    from motovert.excitation.iso8608 import road_class

    if not isinstance(road_classes, (str, list, tuple)):
        raise InputError(f"road_classes must be ISO 8608 classes ('ABC' or a list), got "
                         f"{road_classes!r:.60}")
    classes = list(road_classes)
    for c in classes:
        road_class(c)  # an unknown class is refused before the first linearisation
    speeds = [check_positive(v, "V", "m/s", label="forward speed", error=InputError)
              for v in np.atleast_1d(speeds)]
    if not classes or not speeds:
        raise InputError(f"equivalent_sweep needs one or more road classes and speeds [m/s], "
                         f"got {len(classes)} and {len(speeds)}")
    results = [[equivalent_linearisation(model, params, road_class=c, speed=v, **options)
                for v in speeds] for c in classes]
    keys = list(results[0][0].coefficients)
    coefficients = {k: np.array([[r.coefficients[k] for r in row] for row in results])
                    for k in keys}
    schema = results[0][0].params.schema
    return {"road_classes": classes, "speeds": np.array(speeds), "coefficients": coefficients,
            "tangent": dict(results[0][0].tangent),
            "units": {k: schema[k].unit for k in keys}}


def linearised_params(model, params, linearisation="tangent", *, road_class="C", speed=20.0,
                      gd_n0=None):
    """The parameter set a linear analysis uses, and a description of its linearisation.

    Returns
    -------
    (ParameterSet, dict)
        The set (the tangent one, as read, or the equivalent one) and
        ``{"linearisation": "tangent" | "equivalent" | None, "coefficients": ...}`` (with
        ``iterations`` and more for the equivalent one); None when the set has no
        hardware (every element already linear).
    """
    from motovert._validate import check_choice

    check_choice(linearisation, "linearisation", LINEARISATIONS)
    model = as_model(model)
    pset = model.params(params)
    if pset.hardware is None:
        if linearisation == "equivalent":
            raise InputError(f"--linearise equivalent needs suspension hardware (curves or bump "
                             f"stops) in the parameter set; {pset.name!r} has none")
        return pset, {"linearisation": None, "coefficients": {}}
    if linearisation == "tangent":
        return pset, {"linearisation": "tangent", "coefficients": pset.hardware.tangents()}
    result = equivalent_linearisation(model, pset, road_class=road_class, speed=speed,
                                      gd_n0=gd_n0)
    return result.params, result.to_dict()


def describe(info):
    """One line saying which linearisation a linear analysis used (empty without hardware)."""
    if not info.get("linearisation"):
        return ""
    values = ", ".join(f"{k} = {v:.6g}" for k, v in info["coefficients"].items())
    values = values or "bump stops only, clear of the static position"
    if info["linearisation"] == "tangent":
        return f"linearisation: tangent at the static position ({values})"
    road = info["road_class"] or f"Gd(n0) = {info['gd_n0']:.3g} m^3"
    means = ", ".join(f"{c} {r['mean_compression'] * 1e3:.3g} mm"
                      for c, r in info.get("rms", {}).items())
    return (f"linearisation: equivalent (Gaussian, ISO road {road} at "
            f"{info['speed_m_s']:g} m/s, {info['iterations']} iterations): {values}"
            + (f"; mean compression (packing) {means}" if means else ""))
