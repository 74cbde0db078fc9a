"""What every model of the zoo shares: a graph, its equations, parameters and named outputs."""

import os
from collections.abc import Mapping
from functools import cached_property, partial
from pathlib import Path

import numpy as np
import sympy as sp

from motovert._validate import check_positive, name_list
from motovert.errors import InputError, ParameterError
from motovert.graph import formulate, solve_preloads
from motovert.graph.expressions import as_expression
from motovert.models.conditioning import check_well_posed
from motovert.models.parameters import ParameterSet

__all__ = ["Output", "VehicleModel", "STANDARD_GRAVITY", "acceleration_of", "output_table",
           "source_output"]

#: Standard acceleration of gravity [m/s^2] (CGPM 1901), used for the weights.
STANDARD_GRAVITY = 9.80665


class Output:
    """A named output signal: an expression of the plain signal symbols, its unit, its meaning.

    Parameters
    ----------
    name, unit, description : str
    expr : sympy.Expr, str or callable
        The exact expression (text goes through the whitelist parser), or a function of no
        arguments that builds it on first use of :attr:`expr`.
    source : (str, str), optional
        ``(kind, key)`` when the output is an across or through variable of an edge or the
        height of a node (``kind`` ``"across"``, ``"through"`` or ``"height"``): its linear
        rows are then assembled from the graph's structure, and the exact expression is
        never needed by the linear analyses.
    """

    __slots__ = ("name", "unit", "description", "source", "_expr", "_make")

    def __init__(self, name, expr, unit, description, *, source=None):
        for attr, value in (("name", name), ("unit", unit), ("description", description),
                            ("source", source), ("_expr", None), ("_make", None)):
            object.__setattr__(self, attr, value)
        if callable(expr) and not isinstance(expr, (sp.Basic, str)):
            object.__setattr__(self, "_make", expr)
        else:
            object.__setattr__(self, "_expr", self._parse(expr))

    def _parse(self, expr):
        # Text goes through the whitelist parser, never sympify (see motovert.graph.expressions).
        return as_expression(expr, where=f"output {self.name!r}", error=InputError)

    @property
    def expr(self):
        """The exact expression (sympy), built on first use when given as a function."""
        if self._expr is None:
            object.__setattr__(self, "_expr", self._parse(self._make()))
        return self._expr

    def __setattr__(self, name, value):
        raise AttributeError(f"Output is immutable (cannot set {name!r})")

    def __eq__(self, other):
        if not isinstance(other, Output):
            return NotImplemented
        return (self.name, self.unit, self.description, self.expr) == \
            (other.name, other.unit, other.description, other.expr)

    def __hash__(self):
        return hash((self.name, self.unit, self.description))

    def __repr__(self):
        return (f"Output(name={self.name!r}, expr={self.expr!r}, unit={self.unit!r}, "
                f"description={self.description!r})")

    def __reduce__(self):  # copies and pickles carry the built expression
        return _output, (self.name, self.expr, self.unit, self.description, self.source)


def _output(name, expr, unit, description, source):
    return Output(name, expr, unit, description, source=source)


def output_table(model, rows):
    """The :class:`Output` of each row ``(name, source, key, unit, description)`` of a table.

    ``source`` says where the expression stands in the model's equations: ``"signal"`` a
    coordinate or its acceleration (``key`` e.g. ``"z_s"`` or ``"z_s_ddot"``), ``"height"``
    a node's vertical displacement, ``"across"`` and ``"through"`` an element's deflection
    and force.  The exact expressions of the last three are built only when asked for
    (the linear rows come from the graph's structure).
    """
    eom = model.eom
    signals = {x.name: x for x in [*eom.signals.q, *eom.signals.qdd]}
    out = []
    for name, source, key, unit, description in rows:
        if source == "signal":
            out.append(Output(name, signals[key], unit, description))
        else:
            out.append(source_output(eom, name, source, key, unit, description))
    return out


def source_output(eom, name, kind, key, unit, description):
    """The :class:`Output` that is an edge's across or through variable (``kind``
    ``"across"``, ``"through"``) or a node's height (``"height"``): its linear rows come
    from the graph's structure and its exact expression is built only when asked for."""
    if key not in getattr(eom, _KEYS[kind]):
        raise KeyError(key)
    return Output(name, partial(_exact, eom, kind, key), unit, description, source=(kind, key))


#: Where output_table finds the names of each source (without building any expression).
_KEYS = {"height": "nodes", "across": "edge_names", "through": "edge_names"}


def _exact(eom, source, key):
    return getattr(eom, source)[key]


def _exists(path):
    """Whether ``path`` names an existing file; False for names the OS refuses (too long)."""
    try:
        return Path(path).exists()
    except OSError:
        return False


class VehicleModel:
    """A vehicle built from a linear graph, with parameter sets and named outputs.

    Parameters
    ----------
    name : str
        Model name (``"motorcycle"``, ``"quarter_car"``, ...).
    graph : LinearGraph
        The system; its springs and tyres carry the ``preloads`` as symbols.
    preloads : list of sympy.Symbol
        Static forces solved so that the reference configuration is the static
        equilibrium (see :func:`motovert.graph.solve_preloads`).
    schema : Schema
        Parameter specs; the keys are the graph's parameter symbols (``g`` aside).
    sets : dict of str -> (dict, str)
        Built-in parameter sets: values and notes.
    default_set : str
    coordinate_order : list of str
    outputs : callable
        ``outputs(model) -> list of Output``, built once the equations exist.
    wheelbase : sympy.Expr, optional
        Distance between the road inputs [m], for a single road at speed V.
    sketch : str, optional
        A text sketch of the vehicle for the report.
    layout : dict, optional
        Node positions ``{node: (x, y)}`` for drawing the graph.
    gravity : float, optional
        The value of the graph's symbol ``g`` [m/s^2] (default :data:`STANDARD_GRAVITY`).
    characteristics : callable, optional
        ``characteristics(model, parameter_set) -> [(name, value, unit, description)]``:
        static figures the report and ``motovert equations`` state (wheel rates ...).
    """

    #: The output ISO 2631-1 ride comfort is judged at, the comfort point: the body's centre
    #: of mass by default; a rider model sets the rider (``acc_r``) on its instance.
    comfort_point = "acc_s"

    def __init__(self, name, graph, preloads, schema, sets, default_set, coordinate_order,
                 outputs, wheelbase=None, sketch="", layout=None, gravity=STANDARD_GRAVITY,
                 characteristics=None):
        self.name, self.graph, self.schema = name, graph, schema
        #: Acceleration of gravity [m/s^2]: the value of the symbol ``g`` in the graph.
        self.gravity = check_positive(gravity, "g", "m/s^2", label="gravity")
        #: Node positions for drawing the graph (``{node: (x, y)}``), or None.
        self.layout = layout
        self.sets, self.default_set, self.sketch = sets, default_set, sketch
        raw = formulate(graph, coordinate_order=coordinate_order)
        #: The equations with the static preloads kept as symbols (clearer to read).
        self.raw_eom = raw
        self.preloads = solve_preloads(raw, preloads)
        self.eom = raw.substitute(self.preloads)
        self.linear = self.eom.linearize()
        self.wheelbase = None if wheelbase is None else as_expression(
            wheelbase, where=f"wheelbase of model {name!r} [m]", error=InputError)
        self._make_outputs = outputs
        self._characteristics = characteristics

    @cached_property
    def outputs(self):
        """The named outputs, ``{name: Output}`` (built on first use: they need the exact
        across and through variables, which the linear matrices do not)."""
        return {o.name: o for o in self._make_outputs(self)}

    # -- names --------------------------------------------------------------------------------
    @property
    def coordinates(self):
        """Generalised coordinates q, in order."""
        return list(self.eom.coordinates)

    @property
    def road_inputs(self):
        """Names of the road displacement inputs [m]."""
        return [s.name for s in self.eom.signals.road]

    @property
    def force_inputs(self):
        """Names of the actuator force inputs [N]."""
        return [s.name for s in self.eom.signals.force]

    @property
    def output_names(self):
        """Names of all outputs, in order."""
        return list(self.outputs)

    def symbol(self, name):
        """The sympy symbol of a parameter or signal called ``name``."""
        return sp.Symbol(name)

    # -- parameters ---------------------------------------------------------------------------
    def params(self, which=None):
        """A :class:`ParameterSet`: a built-in set by name, a TOML file, a mapping, or a set.

        ``None`` gives the default set.
        """
        if which is None:
            if self.default_set is None:
                raise ParameterError(f"model {self.name!r} has no built-in parameter set: "
                                     "give the parameter values (a mapping or a TOML file)")
            which = self.default_set
        if isinstance(which, ParameterSet):
            if which.schema is not self.schema:
                raise ParameterError(f"parameter set {which.name!r} is for model "
                                     f"{which.schema.model!r}, not {self.name!r}")
            return which
        if isinstance(which, Mapping):
            return ParameterSet(self.schema, which)
        if not isinstance(which, (str, os.PathLike)) or isinstance(which, bool):
            raise ParameterError(f"a {self.name} parameter set is a name, a .toml path, a "
                                 f"mapping or a ParameterSet, got {type(which).__name__} "
                                 f"{which!r:.60}")
        which = os.fspath(which)
        if not isinstance(which, str) or "\x00" in which:
            raise ParameterError(f"unknown {self.name} parameter set {which!r:.60}")
        if which in self.sets:
            values, notes = self.sets[which]
            return ParameterSet(self.schema, values, name=which, notes=notes)
        if which.endswith(".toml") or _exists(which):
            return ParameterSet.load(self.schema, which)
        raise ParameterError(f"unknown {self.name} parameter set {which!r}; built-in sets: "
                             f"{', '.join(self.sets)} (or give a .toml file)")

    def values(self, params=None):
        """Parameter values for the engine, gravity included: ``{name: value}``."""
        values = self.params(params).to_dict()
        if self._uses_gravity:  # a graph without weights has no g to give
            values["g"] = self.gravity
        return values

    @cached_property
    def _uses_gravity(self):
        return any(s.name == "g" for s in self.raw_eom.parameters)

    def parameter_array(self, key, value, *, kind="a number or an array of numbers",
                        prefix=""):
        """A parameter's values as a float array, its key checked against the schema.

        Parameters
        ----------
        key : str
            A schema key.
        value : float or array_like
            The value(s) [the key's unit].
        kind, prefix : str
            Words of the message for values that are not numbers:
            ``"{prefix}{description} {key} must be {kind} [{unit}]"``.

        Returns
        -------
        (Spec, numpy.ndarray)

        Raises
        ------
        ParameterError
            An unknown key (the valid keys listed) or values that are not numbers; the
            range is the caller's to check (one vectorised test).
        """
        if key not in self.schema:
            raise ParameterError(f"unknown {self.name} parameter {key!r}; valid: "
                                 f"{', '.join(self.schema)}")
        spec = self.schema[key]
        try:
            if value is None or isinstance(value, (str, bytes, Mapping)):
                raise TypeError
            arr = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            raise ParameterError(f"{prefix}{spec.description} {key} must be {kind} "
                                 f"[{spec.unit}], got {value!r:.60}") from None
        return spec, arr

    def numeric(self, params=None, **arrays):
        """The numeric linear model (see :meth:`LinearModel.evaluate`).

        Keyword arrays override single parameters to evaluate many sets at once,
        e.g. ``numeric("sport", k_sf=np.linspace(1e4, 3e4, 50))``.

        Raises
        ------
        ParameterError
            For a bad value, or a set too extreme for double precision (rates
            spanning more than six decades, or matrix entries beyond 1e150: the
            rule of :func:`motovert.models.conditioning.check_well_posed`), naming the
            parameter farthest from the default set.
        """
        pset = self.params(params)
        values = self.values(pset)
        for key, value in arrays.items():
            spec, arr = self.parameter_array(key, value)
            # one vectorised test; the first offending value gets the spec's own message
            flat = arr.ravel()
            out_of_range = {"positive": flat <= 0, "nonnegative": flat < 0,
                            "real": np.zeros(flat.shape, bool)}[spec.rule]
            bad = ~np.isfinite(flat) | out_of_range
            if bad.any():
                spec.check(key, float(flat[np.argmax(bad)]))
            values[key] = arr
        if arrays and self.schema.check is not None:
            self._check_sets(values, list(arrays))
        with np.errstate(over="ignore", invalid="ignore"):  # inf/nan refused just below
            numeric = self.linear.evaluate(values)
        check_well_posed(numeric, what=f"{self.name} parameter set {pset.name!r}",
                         values=values, reference=self.default_values, schema=self.schema)
        if pset.hardware and not arrays:
            self._check_stiffest(pset, values)
        return numeric

    def _check_stiffest(self, pset, values):
        """The rules of :func:`check_well_posed` at the stiffest state of the set's hardware
        (steepest curve segments, stops in contact), which the nonlinear simulation
        reaches: a bump stop of 1e200 N/m passes the tangent check, then the integrator
        diverges and the equivalent linearisation overflows."""
        stiff = {k: v for k, v in pset.hardware.stiffest(values).items() if v != values[k]}
        if not stiff:
            return
        values = {**values, **stiff}
        with np.errstate(over="ignore", invalid="ignore"):
            numeric = self.linear.evaluate(values)
        at = ", ".join(f"{k} = {v:.6g}" for k, v in stiff.items())
        check_well_posed(numeric, what=f"{self.name} parameter set {pset.name!r} at the "
                         f"stiffest state of its suspension hardware ({at}: the steepest "
                         "curve segments, bump stops in contact)", values=values,
                         reference=self.default_values, schema=self.schema)

    def _check_sets(self, values, keys):
        """The schema's whole-set check (e.g. a geometry that makes no bike) on every set of
        the override arrays, as :class:`ParameterSet` runs it on one set: the first set
        that fails raises its message, with the set's index."""
        try:
            shape = np.broadcast_shapes(*(np.shape(values[k]) for k in keys))
        except ValueError:  # evaluate names the shapes that do not broadcast
            return
        varied = {k: np.broadcast_to(values[k], shape).ravel() for k in keys}
        fixed = {k: values[k] for k in self.schema if k not in varied}
        failed = self.schema.failures(fixed, varied)
        if failed:
            rows, error = failed[0]
            index = tuple(int(j) for j in np.unravel_index(rows[0], shape))
            where = f" (set {index} of the parameter arrays)" if shape else ""
            raise ParameterError(f"{error}{where}") from None

    @cached_property
    def default_values(self):
        """The default set's values ``{key: value}`` (empty for a model without sets): what
        :func:`~motovert.models.conditioning.check_well_posed` compares a set with."""
        if self.default_set is None:
            return {}
        return self.params(self.default_set).to_dict()

    def characteristics(self, params=None):
        """Named static characteristics of the model at a parameter set (e.g. wheel rates):
        a list of ``(name, value, unit, description)``, empty for models without any."""
        if self._characteristics is None:
            return []
        return list(self._characteristics(self, self.params(params)))

    # -- outputs ------------------------------------------------------------------------------
    def check_outputs(self, names):
        """Return ``names`` (all outputs if None) after checking each is known."""
        if names is None:
            return self.output_names
        names = name_list(names, f"{self.name} output")
        unknown = [n for n in names if n not in self.outputs]
        if unknown:
            raise InputError(f"unknown {self.name} output(s) {', '.join(map(repr, unknown))}; "
                             f"valid: {', '.join(self.outputs)}")
        return names

    def check_inputs(self, names):
        """Return ``names`` (all inputs if None) after checking each is known."""
        valid = self.road_inputs + self.force_inputs
        if names is None:
            return valid
        names = name_list(names, f"{self.name} input")
        unknown = [n for n in names if n not in valid]
        if unknown:
            raise InputError(f"unknown {self.name} input(s) {', '.join(map(repr, unknown))}; "
                             f"valid: {', '.join(valid)}")
        return names

    @cached_property
    def _output_function(self):
        outputs = list(self.outputs.values())
        if getattr(self.linear, "output_sources", False):  # rows of sources from the structure
            return self.linear.output_function(
                [None if o.source else o.expr for o in outputs],
                sources=[o.source for o in outputs])
        return self.linear.output_function([o.expr for o in outputs])

    def output_maps(self, numeric):
        """Linearised output rows for a numeric model: dict of arrays (..., n_out, n_signal).

        Keys ``q, qd, qdd, road, road_vel, force``; rows follow :attr:`output_names`.
        """
        return self._output_function(numeric)

    def wheelbase_value(self, params=None):
        """Distance between the front and rear road inputs [m] (None for one road)."""
        if self.wheelbase is None:
            return None
        values = self.values(params)
        return float(sp.sympify(self.wheelbase).xreplace(
            {sp.Symbol(k): v for k, v in values.items()}))

    def static_loads(self, params=None):
        """Static forces [N] of every element (tyre loads, spring forces) and the sags [m].

        Returns a dict: ``forces`` (edge name -> force on its head at equilibrium [N])
        and ``sag`` (edge name -> static compression preload/k [m] of each spring).
        """
        numeric = self.numeric(params)
        values = self.values(params)
        sub = {sp.Symbol(k): v for k, v in values.items()}
        sag = {}
        for edge in self.graph.edges:
            k = getattr(edge, "k", None)
            preload = getattr(edge, "preload", None)
            if k is None or preload is None:
                continue
            kv = float(sp.sympify(k).xreplace(sub))
            fv = float(sp.sympify(preload).xreplace(self.preloads).xreplace(sub))
            sag[edge.name] = fv / kv if kv > 0 else float("inf")
        return {"forces": {k: float(v) for k, v in numeric.static_forces.items()}, "sag": sag}

    def __repr__(self):
        return (f"<{type(self).__name__} {self.name}: q = [{', '.join(self.coordinates)}], "
                f"inputs {self.road_inputs + self.force_inputs}>")


def acceleration_of(expr, signals):
    """The exact second time derivative of an expression of the coordinates.

    ``sum_i e_{q_i} q_i'' + sum_ij e_{q_i q_j} q_i' q_j'`` in the plain signal symbols of
    :attr:`motovert.graph.EquationsOfMotion.signals` (a point's height gives its vertical
    acceleration [m/s^2], an angle its angular acceleration [rad/s^2]).
    """
    q, qd, qdd = signals.q, signals.qd, signals.qdd
    grad = [sp.diff(expr, x) for x in q]
    return sp.Add(*[g * a for g, a in zip(grad, qdd, strict=True)],
                  *[sp.diff(grad[i], q[j]) * qd[i] * qd[j]
                    for i in range(len(q)) for j in range(len(q))])
