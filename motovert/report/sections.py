"""The report's sections, and the list that registers them.

A section is one function ``build(ctx) -> (html, data)`` registered in :data:`SECTIONS`
as ``(anchor, heading, build)``: it computes through the analyses, renders its tables
and figures, returns its numbers, and may add lines to the summary at the top of the
page with :meth:`Context.summarise`.  Adding a section (say, a rider-comfort one) is
appending one tuple to the list.
"""

import textwrap
from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from motovert._defaults import DEFAULT_BUMP, DEFAULT_SPEED_M_S
from motovert.report.html import (
    Column,
    escape,
    figure,
    math_block,
    note,
    prose,
    sketch,
    table,
)
from motovert.report.maths import equation_rows, matrix_equation, to_mathml

__all__ = ["Context", "SECTIONS", "edge_names"]


@dataclass
class Context:
    """What every section needs: the model, its parameter set, the report's settings.

    ``summary`` collects ``(anchor, label, html)`` lines for the summary at the top.
    """

    model: object
    params: object
    speed: float = DEFAULT_SPEED_M_S
    road_classes: tuple = ("A", "B", "C", "D", "E")
    bump_height: float = DEFAULT_BUMP.height_m
    bump_length: float = DEFAULT_BUMP.length_m
    controller: str = "lqr"
    comfort_output: str | None = None  # ISO 2631-1 comfort point (None: the model's)
    exposure_s: float = 3600.0  # daily exposure [s] of the estimated VDV and health zone
    linearise: str = "tangent"  # of suspension hardware (see report.hardware_section)
    linearisation: dict = field(default_factory=dict)
    equivalent: object = None
    summary: list = field(default_factory=list)

    def __post_init__(self):
        from motovert._iso2631_verdicts import check_exposure
        from motovert._validate import check_choice, check_positive, check_speed
        from motovert.errors import InputError
        from motovert.road import road_class

        check_choice(self.linearise, "linearise", ("tangent", "equivalent"))
        self.speed = check_speed(self.speed)
        self.bump_height = check_positive(self.bump_height, "h", "m", label="bump height",
                                          error=InputError)
        self.bump_length = check_positive(self.bump_length, "L", "m", label="bump length",
                                          error=InputError)
        self.road_classes = tuple(road_class(c).name for c in self.road_classes)
        self.exposure_s = check_exposure(self.exposure_s)
        if self.comfort_output is not None:
            from motovert.comfort import check_comfort_output

            check_comfort_output(self.model, self.comfort_output)

    def bump_run(self):
        """The bump section's road, duration [s] and output step [s]."""
        from motovert.profiles import CosineBump

        road = CosineBump(self.bump_height, self.bump_length, x0=DEFAULT_BUMP.x0_m)
        wheelbase = self.model.wheelbase_value(self.params) or 0.0
        duration = (DEFAULT_BUMP.x0_m + self.bump_length + wheelbase) / self.speed + 1.5
        return road, duration, 1e-3

    def check_bump_grid(self):
        """Refuse, before any work, a speed or bump whose run would not fit in memory."""
        from motovert.errors import InputError
        from motovert.simulate import road_time_step, time_grid

        road, duration, dt = self.bump_run()
        try:
            time_grid(duration, min(dt, road_time_step(road, self.speed)[0]))
        except InputError as exc:
            raise InputError(f"forward speed V = {self.speed:g} m/s is out of the report's "
                             f"range: the bump run would not fit ({exc})") from None

    @property
    def comfort_class(self):
        """The road class of the detailed ride, comfort and active analyses (C if listed)."""
        return self.road_classes[2] if len(self.road_classes) > 2 else self.road_classes[0]

    def summarise(self, anchor, label, text, *, warn=False):
        """Add a summary line ``label: text`` linking to section ``anchor`` (text escaped)."""
        body = f"<span class='warn'>{escape(text)}</span>" if warn else escape(text)
        self.summary.append((anchor, label, body))


def edge_names(model, params):
    """Plain names of the graph's edges, from the meanings of their parameters.

    ``K4`` with stiffness ``k_sf`` ("front suspension stiffness") is "front
    suspension"; a mass or body is named by its mass; a weight by the mass it
    weighs; drivers by their input.

    Returns
    -------
    dict of str -> str
    """
    meanings = {key: meaning for key, _, _, meaning in params.table()}

    def meaning(symbol):
        text = meanings.get(str(symbol), str(symbol))
        for suffix in (" radial stiffness", " stiffness", " damping"):
            if text.endswith(suffix):
                return text[: -len(suffix)]
        return text

    names = {}
    for e in model.graph.edges:
        if e.kind in ("spring", "damper", "spring_damper", "tire"):
            names[e.name] = meaning(getattr(e, "k", None) or getattr(e, "c", None))
        elif e.kind in ("mass", "body"):
            names[e.name] = meaning(e.m) + (" and its pitch inertia" if e.kind == "body" else "")
        elif e.kind == "rigid_arm":
            names[e.name] = f"rigid arm of the body, x = {e.r0[0]}"
        elif e.kind == "motion_driver":
            names[e.name] = f"road input {e.input}"
        elif e.kind == "force_driver" and e.input:
            names[e.name] = f"actuator force {e.input}"
        elif e.kind == "force_driver":
            masses = sorted(str(s) for s in sp.sympify(e.value).free_symbols if str(s) != "g")
            names[e.name] = "weight of the " + ", ".join(meaning(m) for m in masses)
        else:
            names[e.name] = e.kind.replace("_", " ")
    return names


# --------------------------------------------------------------------------- sections


def parameters(ctx):
    rows = [(key, meaning, value, unit) for key, value, unit, meaning in ctx.params.table()]
    html = table([Column("key"), Column("meaning"), Column("value"), Column("unit")], rows,
                 caption=f"parameter set '{ctx.params.name}' of {ctx.model.name} "
                         "(each value in the unit of its row)", table_id="parameters-table")
    if ctx.params.notes:
        html += note(ctx.params.notes)
    loads = ctx.model.static_loads(ctx.params)
    names = edge_names(ctx.model, ctx.params)
    load_rows = [(name, names.get(name, ""), force, loads["sag"][name])
                 for name, force in loads["forces"].items() if name in loads["sag"]]
    html += table([Column("element"), Column("what it is"), Column("static force", "N"),
                   Column("static compression", "m")], load_rows,
                  caption="static loads (the preloads that make q = 0 the equilibrium)",
                  table_id="static-loads")
    figures = ctx.model.characteristics(ctx.params)
    if figures:  # e.g. the in-plane bike's wheel rates and rear motion ratio
        html += table([Column("characteristic"), Column("value"), Column("unit"),
                       Column("meaning")], [(n, v, u, w) for n, v, u, w in figures],
                      caption="at the static position (frame held)",
                      table_id="characteristics")
    ctx.summarise("parameters", "Model", f"{ctx.model.name}, parameter set "
                  f"'{ctx.params.name}' ({len(rows)} parameters, coordinates "
                  f"{', '.join(ctx.model.coordinates)})")
    return html, {"values": ctx.params.to_dict(), "static_loads": loads,
                  "characteristics": {n: {"value": v, "unit": u} for n, v, u, _ in figures}}


def graph(ctx):
    from motovert.plotting.graph import graph_plot

    model = ctx.model
    tree = model.eom.tree
    def drawing():
        fig = graph_plot(model.graph, model.layout, tree=tree)
        fig.subplots_adjust(left=0.02, right=0.78, top=0.94, bottom=0.02)
        return fig

    html = figure(drawing, "the linear graph: solid edges are tree branches, dashed chords",
                  alt=f"linear graph of {model.name} with {len(model.graph.edges)} edges")
    text = model.sketch
    art = text.split("::", 1)[1] if "::" in text else text
    drawing, _, rest = art.strip("\n").partition("\n\n")
    drawing = textwrap.dedent(drawing)
    intro = text.split("::", 1)[0].strip() if "::" in text else ""
    if intro:
        html += f"<p>{prose(intro)}</p>"
    html += sketch(drawing, f"sketch of {model.name}: edges, nodes and parameters")
    if rest.strip():
        html += "".join(f"<p>{prose(p.strip())}</p>" for p in rest.split("\n\n") if p.strip())
    names = edge_names(model, ctx.params)
    branches = set(tree.branch_names)
    rows = [(e.name, names[e.name], e.kind.replace("_", " "), f"{e.tail} \u2192 {e.head}",
             "branch" if e.name in branches else "chord") for e in model.graph.edges]
    html += table([Column("edge"), Column("what it is"), Column("element"),
                   Column("tail \u2192 head"), Column("tree")], rows,
                  caption="edges of the graph", table_id="edges")
    B = tree.circuit_matrix()
    rows = [[f"{c.name} ({names[c.name]})", *map(int, row)]
            for c, row in zip(tree.chords, B, strict=True)]
    html += table([Column("chord \\ branch"), *(Column(b, "-") for b in tree.branch_names)],
                  rows, caption="circuit matrix B: x_chords = B x_branches; cutsets "
                                "g_branches = -B\u1d40 g_chords", table_id="circuit-matrix")
    return html, {"tree": tree.branch_names, "cotree": [c.name for c in tree.chords],
                  "circuit_matrix": B.tolist(), "edge_names": names}


def equations(ctx):
    m = ctx.model
    lin = m.linear
    q = ", ".join(m.coordinates)
    html = (f"<p>Equations of motion of {escape(m.name)} in the coordinates "
            f"q = ({escape(q)}), as derived from the graph (dots: time derivatives):</p>")
    html += math_block(equation_rows(m.raw_eom.equations()), "equations of motion")
    t = sp.Symbol("t")
    planar = m.graph.planar
    if planar:  # closed forms through the whole geometry: the numbers of this set instead
        html += ("<p>The measures m_k of the chords (lengths along the lines of action, "
                 "heights) are exact functions of the joint variables; each g_k is its "
                 "terminal equation (see motovert equations).  Static preloads and the "
                 f"linear matrices below are evaluated for the set '{escape(ctx.params.name)}'"
                 ".</p>")
        num = m.numeric(ctx.params)
        values = {sp.Symbol(k): v for k, v in m.values(ctx.params).items()}
        rows = [sp.Eq(k, sp.Float(float(sp.sympify(v).xreplace(values)), 6))
                for k, v in m.preloads.items()]
    else:
        rows = [sp.Eq(k, v) for k, v in m.preloads.items()]
    html += "<p>Static preloads (the spring and tyre forces at the static equilibrium):</p>"
    html += math_block(equation_rows(rows, t), "static preloads")
    html += ("<p>Linearised about the static equilibrium "
             "(r: road inputs, u: actuator forces):</p>")
    form = ("<mi>M</mi><mover accent='true'><mi>q</mi><mo>\u00a8</mo></mover><mo>+</mo>"
            "<mi>C</mi><mover accent='true'><mi>q</mi><mo>\u02d9</mo></mover><mo>+</mo>"
            "<mi>K</mi><mi>q</mi><mo>=</mo><msub><mi>E</mi><mi>r</mi></msub><mi>r</mi>"
            "<mo>+</mo><msub><mi>E</mi><mi>v</mi></msub><mover accent='true'><mi>r</mi>"
            "<mo>\u02d9</mo></mover><mo>+</mo><msub><mi>E</mi><mi>f</mi></msub><mi>u</mi>")
    html += math_block(form, "linear form")
    vectors = {"q": m.coordinates, "r": list(m.road_inputs),
               "u": list(getattr(m, "force_inputs", []) or [])}
    parts = [f"<mi>{k}</mi><mo>=</mo>" + to_mathml(sp.Matrix([sp.Symbol(n) for n in v]))
             for k, v in vectors.items() if v]
    html += math_block("<mo>,</mo><mspace width='1em'/>".join(parts), "vectors")
    for key, sym in (("M", "M"), ("C", "C"), ("K", "K"), ("E_road", "E_r"),
                     ("E_road_vel", "E_v"), ("E_force", "E_f")):
        mat = getattr(lin, key)
        if mat.shape[1] == 0:
            continue
        if planar:
            values = without_roundoff(getattr(num, key), np.diag(num.M),
                                      square=key in ("M", "C", "K"))
            mat = sp.Matrix(values).applyfunc(lambda x: sp.Float(x, 6))
        name = (f"<msub><mi>{sym[0]}</mi><mi>{sym[2:]}</mi></msub>" if "_" in sym
                else f"<mi>{sym}</mi>")
        html += math_block(matrix_equation(name, mat), f"matrix {key}")
    html += note("The LaTeX source of these equations: motovert equations --latex.")
    return html, {"coordinates": m.coordinates,
                  "M": str(lin.M), "C": str(lin.C), "K": str(lin.K)}


#: Relative size below which an evaluated matrix entry is floating-point round-off.
ROUNDOFF = 1e-12


def without_roundoff(values, inertia, *, square):
    """A numerically evaluated matrix with its round-off entries set to 0.

    The in-plane matrices are evaluated through the trigonometry of the geometry, so an
    entry that is exactly 0 (the rear tyre's road input on the pitch row) comes out as
    ~1e-16 of the matrix's scale.  Entries are compared in mass-normalised form,
    A_ij / sqrt(M_ii M_jj) for M, C and K and E_ij / sqrt(M_ii) for the input maps (whose
    columns share one unit), which has one unit across the matrix whatever mixes of
    translations and rotations the coordinates are; an entry below :data:`ROUNDOFF` of the
    largest such value is set to 0.  Why 1e-12: the evaluation sums a few tens of terms,
    so its round-off is below ~1e-14 of the scale, and a true entry of 1e-12 of the
    largest coupling changes none of the six digits shown of any response.

    Parameters
    ----------
    values : (n, m) array_like
    inertia : (n,) array_like
        The diagonal of the mass matrix [kg or kg m^2], all > 0.
    square : bool
        ``values`` is M, C or K (columns scaled like rows), not an input map.
    """
    values = np.array(values, dtype=float)
    scale = 1.0 / np.sqrt(np.asarray(inertia, dtype=float))
    size = np.abs(values) * scale[:, None]
    if square:
        size = size * scale[None, :]
    if size.size and size.max() > 0:
        values[size < ROUNDOFF * size.max()] = 0.0
    return values


def modes(ctx):
    from motovert.modal import modal_analysis
    from motovert.plotting.bike import bike_side_view_plot, can_draw_bike, mode_shape_bike_plot
    from motovert.plotting.modal import mode_shape_vehicle_plot, pole_map_plot, vehicle_geometry

    result = modal_analysis(ctx.model, ctx.params)
    rows = [(m.name, m.undamped_frequency_hz, m.natural_frequency_hz, m.damped_frequency_hz,
             m.damping_ratio) for m in result.modes]
    html = table([Column("mode"), Column("undamped frequency", "Hz"),
                  Column("natural frequency", "Hz"), Column("damped frequency", "Hz"),
                  Column("damping ratio", "-")], rows,
                 caption="modes, sorted by natural frequency", table_id="modes-table")
    units = {c: ctx.model.outputs[c].unit if c in ctx.model.outputs else "-"
             for c in result.coordinates}
    shape_rows = [(m.name, *(m.shape[c] for c in result.coordinates)) for m in result.modes]
    html += table([Column("mode"), *(Column(c, units[c]) for c in result.coordinates)],
                  shape_rows, caption="undamped mode shapes (largest component +1)",
                  table_id="mode-shapes")
    if can_draw_bike(result, ctx.params):  # a bike with a frame, fork and swingarm geometry
        html += figure(lambda: bike_side_view_plot(ctx.params), "the bike in side view in its "
                       "static ride position: frame, fork axis, swingarm, shock and wheels",
                       alt=f"side view of {ctx.model.name}")
        html += figure(lambda: mode_shape_bike_plot(result, ctx.params), "mode shapes drawn as "
                       "the deformed bike over its static drawing (deformation scaled)",
                       alt="the bike deformed in each mode")
    else:
        geometry = vehicle_geometry(ctx.model, ctx.params)
        html += figure(lambda: mode_shape_vehicle_plot(result, geometry),
                       "mode shapes drawn on the vehicle (side view, deformation scaled)",
                       alt="side views of the vehicle deformed in each mode")
    html += figure(lambda: pole_map_plot(result), "poles in the s-plane with lines of constant "
                   "damping ratio and natural frequency",
                   alt="pole map of the passive vehicle")
    ctx.summarise("modes", "Modes", "; ".join(
        # + 0.0 after rounding: a round-off ratio (-4e-17) reads 0.00, not -0.00
        f"{m.name} {m.natural_frequency_hz:.2f} Hz (\u03b6 {round(m.damping_ratio, 2) + 0.0:.2f})"
        for m in result.modes))
    return html, result.to_dict()


def bode(ctx):
    from motovert.frequency import transmissibility
    from motovert.plotting.frequency import bode_plot

    per_wheel = transmissibility(ctx.model, ctx.params)
    html = figure(lambda: bode_plot(per_wheel, max_points=300),
                  "transmissibilities from each road input, magnitude and phase",
                  alt="Bode plot of the transmissibilities from each road input")
    data = {"per_wheel": per_wheel.to_dict()}
    outputs = ctx.model.outputs

    def row(result, o, i, label):
        peak = result.peak(o, i)
        return (o, outputs[o].description if o in outputs else "", label, peak.frequency_hz,
                peak.gain, result.unit(o, i))

    rows = [row(per_wheel, o, i, i) for o in per_wheel.output_labels
            for i in per_wheel.input_labels]
    if len(ctx.model.road_inputs) == 2:
        single = transmissibility(ctx.model, ctx.params, speed=ctx.speed)
        html += figure(lambda: bode_plot(single, phase=False, max_points=300),
                       f"one road seen by both wheels at V = {ctx.speed:g} m/s (exact "
                       f"wheelbase delay {single.delay_s * 1e3:.1f} ms; magnitude only: "
                       "the delay winds the phase round many times)",
                       alt="Bode plot of the transmissibilities from one road")
        rows += [row(single, o, "road", f"road at {ctx.speed:g} m/s")
                 for o in single.output_labels]
        data["single_road"] = single.to_dict()
    html += table([Column("output"), Column("meaning"), Column("input"),
                   Column("peak at", "Hz"), Column("peak gain |H|"), Column("unit of |H|")],
                  rows, caption=f"peaks of the transmissibilities: the largest gain on the "
                                f"grid of {per_wheel.freq_hz.size} log-spaced frequencies "
                                f"{per_wheel.freq_hz[0]:g}-{per_wheel.freq_hz[-1]:g} Hz "
                                "(a lightly damped peak between two grid points is a little "
                                "higher), in the unit of its row", table_id="peaks")
    data["peaks"] = [{"output": r[0], "input": r[2], "frequency_hz": r[3], "gain": r[4],
                      "unit": r[5]} for r in rows]
    return html, data


def _registry():
    from motovert.report import analysis_sections as more
    from motovert.report.hardware_section import hardware
    from motovert.report.rider_section import rider
    from motovert.report.tuning_section import tuning

    return [
        ("parameters", "Parameters", parameters),
        ("hardware", "Suspension hardware and its linearisation", hardware),
        ("graph", "Linear graph", graph),
        ("equations", "Equations of motion", equations),
        ("modes", "Modal analysis", modes),
        ("bode", "Frequency response", bode),
        ("ride", "Ride on ISO 8608 roads", more.ride),
        ("bump", "Bump response", more.bump),
        ("rider", "The rider: seat against centre of mass", rider),
        ("active", "Passive against active suspension", more.active),
        ("tuning", "Setup tuning: comfort against road holding", tuning),
    ]


#: (anchor, heading, builder) in report order; append a tuple to add a section.
SECTIONS = _registry()
