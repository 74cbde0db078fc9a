"""A full model from your own linear graph, in one call.

:func:`model_from_graph` turns any :class:`~motovert.graph.LinearGraph` into a
:class:`~motovert.models.VehicleModel` that every analysis, the report and the command
line accept, exactly like a built-in model:

* the **parameters** are found from the graph's symbols, each with the unit of the
  element field it sits in (a symbol ``k_s`` used as a spring's ``k`` is a stiffness in
  N/m; ``m_s`` as a mass's ``m`` is in kg; a rigid arm's offsets are lengths in m);
* the **preloads** (static forces that make the given geometry the static equilibrium)
  are the symbols that appear only in ``preload`` fields, unless you name them;
* **gravity** ``g`` is explicit, defaulted once (:data:`~motovert.models.STANDARD_GRAVITY`);
* the **outputs** are generated: ``acc_s`` and ``acc_theta`` of the sprung body and the
  tyre loads ``tire_force[_front|_rear]`` (the names the comfort, ride and active-suspension
  analyses look for), every coordinate ``q`` with
  ``q_dot`` and ``q_ddot``, every node's vertical displacement ``height_<node>`` [m],
  and every edge's across variable ``across_<edge>`` [m] and through variable
  ``through_<edge>`` [N]; extra outputs are given as expressions of those names and
  the parameters (parsed by the safe expression parser: text is data, never code);
* **parameter sets** are optional: without one, pass the values to each analysis.

:func:`load_model` does the same from a graph file (TOML or JSON); see the user guide's
"Your own vehicle" for the file format.  ``--model FILE.toml`` on the command line and
:func:`motovert.models.get_model` accept such a file.

Examples
--------
>>> from motovert.graph import LinearGraph, Mass, MotionDriver, SpringDamper, ForceDriver
>>> import sympy as sp
>>> m, k, c, kt = sp.symbols("m k c k_t")
>>> g = sp.Symbol("g")
>>> graph = LinearGraph("Q", nodes=["A", "W", "R"], name="one_wheel")
>>> _ = graph.add(MotionDriver("N", "Q", "R", input="road"))
>>> _ = graph.add(Mass("M", "Q", "A", m=m, coordinate="z"))
>>> _ = graph.add(SpringDamper("S", "W", "A", k=k, c=c, preload=sp.Symbol("F_s")))
>>> _ = graph.add(Mass("U", "Q", "W", m=sp.Symbol("m_w"), coordinate="z_w"))
>>> _ = graph.add(SpringDamper("T", "R", "W", k=kt, preload=sp.Symbol("F_t")))
>>> _ = graph.add(ForceDriver("W1", "Q", "A", value=-m * g))
>>> _ = graph.add(ForceDriver("W2", "Q", "W", value=-sp.Symbol("m_w") * g))
>>> model = model_from_graph(graph, sets={"base": {"m": 250, "k": 2e4, "c": 1500,
...                                                "m_w": 30, "k_t": 2e5}})
>>> list(model.schema)
['m', 'k', 'c', 'm_w', 'k_t']
>>> model.schema["k"].unit
'N/m'
>>> [o for o in model.output_names if o.startswith("across")]
['across_N', 'across_M', 'across_S', 'across_U', 'across_T', 'across_W1', 'across_W2']
"""

from collections.abc import Mapping
from pathlib import Path

import sympy as sp

from motovert.errors import GraphError, InputError, ParameterError
from motovert.graph import Body, LinearGraph, Mass, MotionDriver, RigidArm, Tire
from motovert.models.base import (
    STANDARD_GRAVITY,
    Output,
    VehicleModel,
    source_output,
)
from motovert.models.parameters import Schema, Spec

__all__ = ["model_from_graph", "load_model", "hardware_corners", "FIELD_UNITS"]

#: Element field -> (what it is, unit, valid range) for the parameters found in it.
FIELD_UNITS = {
    "m": ("mass", "kg", "positive"),
    "I": ("pitch inertia", "kg m^2", "positive"),
    "k": ("stiffness", "N/m", "positive"),
    "c": ("damping", "N s/m", "nonnegative"),
    "x0": ("forward offset", "m", "real"),
    "z0": ("upward offset", "m", "real"),
    "preload": ("preload", "N", "real"),
    "value": ("force", "N", "real"),
    "axis_x": ("axis component", "-", "real"),
    "axis_z": ("axis component", "-", "real"),
    "k_theta": ("torsional stiffness", "N m/rad", "positive"),
    "c_theta": ("torsional damping", "N m s/rad", "nonnegative"),
    "preload_theta": ("preload torque", "N m", "real"),
}

GRAVITY = sp.Symbol("g")


def model_from_graph(graph, *, name=None, parameters=None, sets=None, default_set=None,
                     outputs=None, preloads=None, coordinate_order=None, wheelbase=None,
                     body=None, g=STANDARD_GRAVITY, sketch="", layout=None):
    """Build a full :class:`VehicleModel` from a linear graph.

    Parameters
    ----------
    graph : LinearGraph or mapping
        The system (a mapping is read by :meth:`LinearGraph.from_dict`).  The symbol
        ``g`` stands for gravity [m/s^2] wherever it appears (e.g. weights ``-m g``).
    name : str, optional
        The model's name (default: the graph's name, else ``"custom"``).
    parameters : mapping, optional
        Overrides or completes what is found: ``{key: {"unit", "description",
        "rule", "default"}}`` (any subset; ``rule`` one of ``"positive"``,
        ``"nonnegative"``, ``"real"``).  Needed only for a symbol that appears solely
        inside compound expressions, whose unit cannot be read off a field.
    sets : mapping, optional
        Built-in parameter sets, ``{set name: {key: value}}`` (values in SI units;
        a ``notes`` entry, a string, documents the set).  Without sets, every analysis
        needs its parameter values passed explicitly.
    default_set : str, optional
        The set used when none is given (default: the first).
    outputs : mapping, optional
        Extra outputs ``{name: expression}`` or ``{name: {"expr", "unit",
        "description"}}``; an expression uses the generated output names, the
        parameters, numbers, ``+ - * / **``, ``sqrt``, ``sin``, ``cos``, ``pi``...
    preloads : list of str, optional
        The static-force symbols to solve so that the given geometry is the static
        equilibrium (default: the symbols that appear only in ``preload`` fields).
    coordinate_order : list of str, optional
        The order of the generalised coordinates.
    wheelbase : str or sympy.Expr, optional
        Distance [m] from the first to the last road input, for analyses that drive
        several wheels with one road at a speed (an expression of the parameters).
    body : str, optional
        The edge (a mass or rigid body) whose centre's acceleration is the output
        ``acc_s`` (and pitch acceleration ``acc_theta``), the comfort point and the
        active controllers' weighted output (default: the first rigid body, else the
        first mass).
    g : float, optional
        Gravity [m/s^2] (default :data:`STANDARD_GRAVITY`).
    sketch, layout : optional
        A text sketch for the report, and node positions for drawing the graph.

    Returns
    -------
    VehicleModel

    Raises
    ------
    GraphError
        For a graph that cannot be formulated, a symbol whose unit is ambiguous or
        unknown, or an output expression that is not valid.
    ParameterError
        For a bad parameter set, default or gravity.
    """
    if isinstance(graph, Mapping):
        graph = LinearGraph.from_dict(graph)  # a PlanarGraph with ``planar = true``
    if not isinstance(graph, LinearGraph):
        raise GraphError(f"model_from_graph needs a LinearGraph or a mapping, got "
                         f"{type(graph).__name__}")
    name = _check_name(name if name is not None else graph.name or "custom")
    preload_names = _preload_names(graph, preloads)
    schema = _schema(name, graph, preload_names, parameters or {})
    built_sets, default_set = _sets(schema, sets or {}, default_set)
    extra = _extra_outputs(outputs or {})
    wheelbase_expr = None
    if wheelbase is not None:
        wheelbase_expr = _expression(wheelbase, set(schema), f"model {name!r}: wheelbase")
    model = VehicleModel(
        name, graph, [sp.Symbol(p) for p in preload_names], schema, built_sets, default_set,
        coordinate_order, lambda model: _generated(model, body) + _resolve(model, extra, body),
        wheelbase=wheelbase_expr, sketch=sketch, layout=layout, gravity=g)
    _ = model.outputs  # built now, so a bad output expression is refused at construction
    return model


def load_model(path):
    """Build a model from a graph file (TOML, or JSON by its ``.json`` suffix).

    The file holds the graph (``ground``, ``nodes``, ``[[edges]]``, optional ``name``,
    ``tree``) and optionally the other arguments of :func:`model_from_graph`:
    ``[parameters.KEY]``, ``[sets.NAME]``, ``default_set``, ``[outputs]``, ``preloads``,
    ``coordinate_order``, ``wheelbase``, ``body``, ``g``, ``sketch``.

    Raises
    ------
    InputError
        If the file cannot be read or parsed.
    GraphError, ParameterError
        As :func:`model_from_graph`.
    """
    spec = _read_spec(path)
    options = {key: spec.pop(key) for key in _FILE_OPTIONS if key in spec}
    options.setdefault("name", spec.get("name") or _stem(path))
    return model_from_graph(LinearGraph.from_dict(spec), **options)


_FILE_OPTIONS = ("parameters", "sets", "default_set", "outputs", "preloads", "coordinate_order",
                 "wheelbase", "body", "g", "sketch", "layout")


def _read_spec(path):
    """The mapping in a graph file: JSON by a ``.json`` suffix, else TOML."""
    import json
    import tomllib

    from motovert._files import GRAPH_FILE_MAX_BYTES, read_text_file

    text = read_text_file(path, what="graph file", max_bytes=GRAPH_FILE_MAX_BYTES)
    shown = str(path)
    try:
        if str(path).lower().endswith(".json"):
            spec = json.loads(text)
        else:
            spec = tomllib.loads(text)
    except (ValueError, RecursionError) as exc:  # TOMLDecodeError is a ValueError
        raise InputError(f"graph file {shown!r} cannot be parsed: {exc}") from None
    if not isinstance(spec, dict):
        raise InputError(f"graph file {shown!r} must hold a table at the top level, got "
                         f"{type(spec).__name__}")
    return spec


def _stem(path):
    return Path(path).stem


#: Longest model or set name [characters]: it heads every table, figure title and message.
MAX_NAME_CHARS = 200


def _fits_a_heading(name):
    """True for printable text of at most :data:`MAX_NAME_CHARS` characters: a newline or
    an escape sequence (ESC [31m) in a name that heads every table would rewrite the
    user's terminal."""
    return name.isprintable() and len(name) <= MAX_NAME_CHARS


def _check_name(name):
    from motovert.models import MODELS

    if not isinstance(name, str) or not name.strip():
        raise GraphError(f"a model name must be a non-empty string, got {name!r}")
    if not _fits_a_heading(name):
        raise GraphError(f"a model name must be printable text of at most {MAX_NAME_CHARS} "
                         f"characters (no newlines or control characters), got {name!r:.80}")
    if name in MODELS:
        raise GraphError(f"model name {name!r} is a built-in model's; choose another")
    return name


# -- parameters ------------------------------------------------------------------------------
def _field_symbols(graph):
    """Yield ``(edge, field, expression)`` for every parameter field of every edge."""
    for edge in graph.edges:
        for field, value in edge.parameters().items():
            yield edge, field, sp.sympify(value)


def _preload_names(graph, preloads):
    if preloads is not None:
        if isinstance(preloads, str) or not all(isinstance(p, str) for p in preloads):
            raise GraphError(f"preloads must be a list of symbol names, got {preloads!r}")
        return list(preloads)
    in_preload, elsewhere = [], set()
    for _, field, expr in _field_symbols(graph):
        names = [s.name for s in expr.free_symbols]
        if field == "preload":
            in_preload += [n for n in names if n not in in_preload]
        else:
            elsewhere |= set(names)
    return [n for n in in_preload if n not in elsewhere and n != GRAVITY.name]


def _schema(name, graph, preload_names, overrides):
    found, order = {}, []
    for edge, field, expr in _field_symbols(graph):
        for sym in sorted(expr.free_symbols, key=lambda s: s.name):
            key = sym.name
            if key == GRAVITY.name or key in preload_names:
                continue
            if key not in order:
                order.append(key)
            # the field is a sum of numeric multiples of it and others (``x_A - x_P``):
            # it has the field's unit
            if field in FIELD_UNITS and sp.diff(expr, sym).is_number:
                found.setdefault(key, []).append((edge.name, field))
    if not isinstance(overrides, Mapping):
        raise GraphError(f"model {name!r}: parameters must be a table of KEY = {{unit, "
                         f"description, rule, default}}, got {overrides!r}")
    unknown = sorted(set(overrides) - set(order))
    if unknown:
        raise GraphError(f"model {name!r}: parameter(s) {', '.join(unknown)} do not appear in "
                         f"the graph; its parameters: {', '.join(order) or 'none'}")
    specs = {}
    for key in order:
        specs[key] = _spec(name, key, found.get(key, []), overrides.get(key, {}))
    return Schema(name, specs, corners=hardware_corners(graph, specs))


def hardware_corners(graph, keys):
    """The suspensions of a graph that may carry hardware (damper and spring curves, bump
    stops: :mod:`motovert.suspension`), ``{corner: (spring key, damper key)}``.

    They are the suspensions the active-suspension analyses read off the graph: each
    spring-damper with an actuator in parallel (a force driver with an ``input`` on the
    same two nodes; on a planar graph a ``line_force``, so that the curves act along the
    element's own line), whose ``k`` and ``c`` are single parameters of ``keys``.  A
    corner is named by its actuator's input without a leading ``force_``
    (``force_front -> front``, ``force_seat -> seat``); the lone input ``force`` of a
    one-suspension model answers to ``front`` and ``rear``, as on the quarter car.  The
    curves' compression is minus the spring-damper's across variable (tail the wheel
    side, head the body side).
    """
    from motovert.graph import ForceDriver, LineForce, SpringDamper

    def single(value):
        return isinstance(sp.sympify(value), sp.Symbol) and str(value) in keys

    out = {}
    for driver in graph.edges:
        if not (isinstance(driver, ForceDriver) and driver.input) or (
                graph.planar and not isinstance(driver, LineForce)):
            continue
        ends = {driver.tail, driver.head}
        element = next((e for e in graph.edges if isinstance(e, SpringDamper)
                        and e.kind == "spring_damper" and {e.tail, e.head} == ends), None)
        if element is None or not (single(element.k) and single(element.c)):
            continue
        pair, name = (str(element.k), str(element.c)), driver.input
        names = (["front", "rear"] if name == "force"
                 else [name[len("force_"):] if name.startswith("force_") else name])
        out.update(dict.fromkeys(names, pair))
    return out


def _spec(model, key, uses, override):
    if not isinstance(override, Mapping):
        raise GraphError(f"model {model!r}: parameters.{key} must be a table (unit, "
                         f"description, rule, default), got {override!r}")
    bad = sorted(set(override) - {"unit", "description", "rule", "default"})
    if bad:
        raise GraphError(f"model {model!r}: parameters.{key} has unknown field(s) "
                         f"{', '.join(bad)}; valid: unit, description, rule, default")
    units = {FIELD_UNITS[field][1] for _, field in uses}
    if len(units) > 1 and "unit" not in override:
        where = ", ".join(f"{field} of {edge!r}" for edge, field in uses)
        raise GraphError(f"model {model!r}: parameter {key!r} is used with different units "
                         f"({where}); give parameters.{key}.unit")
    if not uses and "unit" not in override:
        raise GraphError(f"model {model!r}: parameter {key!r} appears only inside compound "
                         f"expressions, so its unit is unknown; give parameters.{key}.unit")
    if uses:
        edge, field = uses[0]
        what, unit, rule = FIELD_UNITS[field]
        description = f"{what} of {edge!r}"
    else:
        unit, rule, description = None, "real", key
    unit = override.get("unit", unit)
    rule = override.get("rule", rule)
    description = override.get("description", description)
    for label, value in (("unit", unit), ("description", description)):
        if not isinstance(value, str):
            raise GraphError(f"model {model!r}: parameters.{key}.{label} must be a string, "
                             f"got {value!r}")
    if rule not in ("positive", "nonnegative", "real"):
        raise GraphError(f"model {model!r}: parameters.{key}.rule must be 'positive', "
                         f"'nonnegative' or 'real', got {rule!r}")
    spec = Spec(description, unit, rule)
    default = override.get("default")
    if default is not None:
        spec = Spec(description, unit, rule, spec.check(key, default))
    return spec


def _sets(schema, sets, default_set):
    if not isinstance(sets, Mapping):
        raise ParameterError(f"model {schema.model!r}: sets must be a table of named "
                             f"parameter sets, got {sets!r}")
    built = {}
    for set_name, values in sets.items():
        if not _fits_a_heading(str(set_name)):
            raise ParameterError(f"model {schema.model!r}: a parameter set name must be "
                                 f"printable text of at most {MAX_NAME_CHARS} characters (no "
                                 f"newlines or control characters), got {set_name!r:.80}")
        if not isinstance(values, Mapping):
            raise ParameterError(f"model {schema.model!r}: parameter set {set_name!r} must "
                                 f"be a table of KEY = value, got {values!r}")
        values = dict(values)
        notes = values.pop("notes", f"parameter set {set_name!r} of {schema.model!r}")
        if not isinstance(notes, str):
            raise ParameterError(f"model {schema.model!r}: notes of set {set_name!r} must be "
                                 "text")
        from motovert.models.parameters import ParameterSet

        ParameterSet(schema, values, name=set_name)  # validate now, not at first use
        built[str(set_name)] = (values, notes)
    if default_set is None:
        default_set = next(iter(built), None)
    elif default_set not in built:
        raise ParameterError(f"model {schema.model!r}: default_set {default_set!r} is not "
                             f"one of its sets: {', '.join(built) or 'none'}")
    return built, default_set


# -- outputs ---------------------------------------------------------------------------------
def _default_outputs(model):
    eom, signals = model.eom, model.eom.signals
    angles = {b.angle for b in model.graph.edges if isinstance(b, Body)}
    out = []
    for q, qd, qdd in zip(signals.q, signals.qd, signals.qdd, strict=True):
        unit = "rad" if q.name in angles else "m"
        kind = "angle" if unit == "rad" else "displacement"
        out += [Output(q.name, q, unit, f"coordinate {q.name} ({kind})"),
                Output(qd.name, qd, f"{unit}/s", f"velocity of {q.name}"),
                Output(qdd.name, qdd, f"{unit}/s^2", f"acceleration of {q.name}")]
    # the linear rows of heights, deflections and forces come from the graph's structure:
    # the exact expressions are built only when asked for (source_output)
    for node in model.graph.nodes[1:]:
        out.append(source_output(eom, f"height_{node}", "height", node, "m",
                                 f"vertical displacement of node {node!r} from static"))
    for edge in model.graph.edges:
        if model.graph.planar:
            out += _planar_edge_outputs(eom, edge)
            continue
        across = "height of the head above the tail" if not isinstance(edge, MotionDriver) \
            else "prescribed displacement"
        if isinstance(edge, RigidArm):
            across = "height of the arm's point relative to the body centre"
        out += [source_output(eom, f"across_{edge.name}", "across", edge.name, "m",
                              f"across variable of edge {edge.name!r} ({across}), from "
                              "static"),
                source_output(eom, f"through_{edge.name}", "through", edge.name, "N",
                              f"through variable of edge {edge.name!r} (force on its head)")]
    return out


_RAD = ("revolute_joint", "rotational_spring_damper")


def _planar_edge_outputs(eom, edge):
    """A planar edge's across variable (a length change, a height difference, a joint's
    slide or rotation) and, for the force elements and drivers, its through variable."""
    unit = "rad" if edge.kind in _RAD else "m"
    out = [Output(f"across_{edge.name}", eom.across[edge.name], unit,
                  f"across variable of {edge.kind.replace('_', ' ')} {edge.name!r}, from static")]
    if edge.name in eom.through:
        out.append(Output(f"through_{edge.name}", eom.through[edge.name],
                          "N m" if unit == "rad" else "N",
                          f"through variable of edge {edge.name!r} (its force)"))
    return out



def _planar_body_outputs(model, chosen):
    """``acc_s`` and (for a rigid body) ``acc_theta`` of a planar body's centre node."""
    from motovert.graph.planar_equations import node_accelerations

    eom = model.eom
    # by the implicit-function rule: a body on a pin or slider moves through the closed forms
    # of its joint variables, which sympy cannot differentiate (nor print their derivatives)
    acc_z, acc_theta = node_accelerations(eom.structure, eom.signals, chosen.head)
    out = [Output("acc_s", acc_z, "m/s^2",
                  f"vertical acceleration of the body {chosen.name!r} at its centre")]
    if getattr(chosen, "I", None) is not None:
        out.append(Output("acc_theta", acc_theta, "rad/s^2",
                          f"pitch acceleration of the body {chosen.name!r}"))
    return out


def _body_outputs(model, body):
    """The conventional outputs the analyses look for: ``acc_s`` and ``acc_theta``.

    ``acc_s`` [m/s^2] is the vertical acceleration of the sprung body's centre (the
    ISO 2631 comfort point of a model without a rider, the LQR's weighted output) and
    ``acc_theta`` [rad/s^2] its pitch acceleration; the body is the edge named ``body``,
    by default the first rigid body, else the first mass.
    """
    edges = model.graph.edges
    if body is None:
        chosen = next((e for e in edges if isinstance(e, Body) or getattr(e, "KIND", "")
                       == "body"), None) or next((e for e in edges if isinstance(e, Mass)),
                                                 None)
    else:
        chosen = next((e for e in edges if e.name == body and isinstance(e, Mass)), None)
        if chosen is None:
            masses = [e.name for e in edges if isinstance(e, Mass)]
            raise GraphError(f"model {model.name!r}: body {body!r} is not a mass or rigid "
                             f"body edge; valid: {', '.join(masses)}")
    if chosen is None:
        return []
    if model.graph.planar:
        return _planar_body_outputs(model, chosen)
    signals = model.eom.signals
    qdd = dict(zip((q.name for q in signals.q), signals.qdd, strict=True))
    coordinate = chosen.coordinate or f"z_{chosen.head}"
    out = [Output("acc_s", qdd[coordinate], "m/s^2",
                  f"vertical acceleration of the body {chosen.name!r} at its centre")]
    if isinstance(chosen, Body):
        out.append(Output("acc_theta", qdd[chosen.angle], "rad/s^2",
                          f"pitch acceleration of the body {chosen.name!r}"))
    return out


def _tire_outputs(model):
    """``tire_force...`` [N] for every tyre: the dynamic tyre loads the ride analysis reads.

    One tyre gives ``tire_force``; two tyres standing on the two road inputs give
    ``tire_force_front`` (on the first, leading road input) and ``tire_force_rear``; any
    other tyre ``tire_force_<edge>``.  Each is the tyre's through variable (positive
    adding to the static load, as in the built-in models).
    """
    edges = model.graph.edges
    road_of = {e.head: e.input for e in edges if isinstance(e, MotionDriver)}
    tyres = [e for e in edges if isinstance(e, Tire)]
    order = model.road_inputs
    if len(tyres) == 1:
        names = ["tire_force"]
    elif len(tyres) == 2 == len(order) and {road_of.get(t.tail) for t in tyres} == set(order):
        names = ["tire_force_front" if road_of[t.tail] == order[0] else "tire_force_rear"
                 for t in tyres]
    else:
        names = [f"tire_force_{t.name}" for t in tyres]
    return [source_output(model.eom, name, "through", t.name, "N",
                          f"dynamic load of tyre {t.name!r}, positive adding to the static "
                          "load") for name, t in zip(names, tyres, strict=True)]


def _extra_outputs(outputs):
    if not isinstance(outputs, Mapping):
        raise GraphError(f"outputs must be a table of NAME = expression, got {outputs!r}")
    extra = []
    for out_name, spec in outputs.items():
        if isinstance(spec, str):
            spec = {"expr": spec}
        if not isinstance(spec, Mapping) or "expr" not in spec:
            raise GraphError(f"output {out_name!r} must be an expression or a table with "
                             f"'expr' (and optional 'unit', 'description'), got {spec!r}")
        bad = sorted(set(spec) - {"expr", "unit", "description"})
        if bad:
            raise GraphError(f"output {out_name!r} has unknown field(s) {', '.join(bad)}; "
                             "valid: expr, unit, description")
        extra.append((str(out_name), spec["expr"], str(spec.get("unit", "-")),
                      str(spec.get("description", f"user output {spec['expr']}"))))
    return extra


def _generated(model, body):
    out = _default_outputs(model)
    names = {o.name for o in out}
    conventional = _body_outputs(model, body) + _tire_outputs(model)
    return out + [o for o in conventional if o.name not in names]


def _resolve(model, extra, body):
    known = {o.name: o for o in _generated(model, body)}
    names = set(known) | set(model.schema)
    resolved = []
    for out_name, text, unit, description in extra:
        if out_name in known:
            raise GraphError(f"output {out_name!r} already exists (a generated output); "
                             "choose another name")
        expr = _expression(text, names, f"output {out_name!r}")
        alias = known.get(expr.name) if isinstance(expr, sp.Symbol) else None
        if alias is not None and alias.source is not None:  # another name for a structural one
            resolved.append(source_output(model.eom, out_name, *alias.source, unit,
                                          description))
            continue
        used = {s.name for s in expr.free_symbols} & set(known)  # only these are built
        resolved.append(Output(out_name, expr.xreplace(
            {sp.Symbol(n): known[n].expr for n in used}), unit, description))
    return resolved


def _expression(text, names, where):
    """Parse ``text`` safely into a sympy expression of the given names."""
    if isinstance(text, sp.Expr):
        unknown = sorted(s.name for s in text.free_symbols if s.name not in names)
        if unknown:
            raise GraphError(f"{where}: unknown name(s) {', '.join(unknown)}")
        return text
    from motovert.graph.expressions import parse_expression

    return parse_expression(text, symbols={n: sp.Symbol(n) for n in names}, where=where,
                            error=GraphError)
