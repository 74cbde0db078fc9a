"""The report's tuning section: a small Pareto front of comfort against tyre load.

Kept cheap for the report: :data:`REPORT_POINTS` epsilon levels (the two anchors and
the levels between), on the report's detailed road class at its speed, the default
varied parameters, bounds and strokes of :func:`motovert.analysis.tuning.tune`.  A model
without tyres or without default tuning parameters gets a one-line note.
"""

from motovert.report.html import Column, escape, figure, note, table

__all__ = ["tuning", "REPORT_POINTS"]

#: Epsilon levels of the report's front (``motovert tune`` uses 7).
REPORT_POINTS = 4


def _row(label, point, vary):
    rear = point["travel_3sigma_rear"]
    return [label, point["weighted_acc_wk"], point["tire_load_ratio"],
            point["travel_3sigma_front"] * 1e3, None if rear is None else rear * 1e3,
            *(point["params"][k] for k in vary)]


def tuning(ctx):
    """The report section: ``(html, data)``."""
    from motovert.analysis.tuning import DEFAULT_VARY, tune

    model = ctx.model
    if not any(o.startswith("tire_force") for o in model.outputs):
        return (note(f"{model.name} has no tyres: the setup tuning trades comfort against "
                     "tyre load."), {"applicable": False})
    if model.name not in DEFAULT_VARY:  # e.g. motorcycle_inplane: a shock's stroke differs
        return (note(f"the report tunes only models with default tuning parameters and "
                     f"strokes ({', '.join(DEFAULT_VARY)}); motovert tune --model "
                     f"{model.name} --vary KEY,... --stroke-front M --stroke-rear M tunes "
                     f"{model.name}."), {"applicable": False})
    result = tune(model, ctx.params, road_class=ctx.comfort_class, speed=ctx.speed,
                  n_points=REPORT_POINTS)
    vary = result.vary
    units = {k: model.schema[k].unit for k in vary}
    header = [Column("setup"), Column("a_w Wk", "m/s^2"), Column("max sigma_F/F_static", "-"),
              Column("3 sigma travel front", "mm"), Column("3 sigma travel rear", "mm"),
              *(Column(k, units[k]) for k in vary)]
    rows = [_row("baseline", result.baseline, vary)]
    rows += [_row(f"Pareto {i + 1}", p, vary) for i, p in enumerate(result.pareto)]
    rows.append(_row("recommended", result.recommended, vary))
    strokes = ", ".join(f"{o} {s * 1e3:g} mm" for o, s in result.strokes.items())
    html = (f"<p>Springs and dampers ({escape(', '.join(vary))}) traded between ISO 2631 "
            f"comfort (Wk-weighted a_w at the comfort point) and road holding (the larger "
            f"dynamic tyre-load ratio) on ISO 8608 road {escape(result.road_class)} at "
            f"{result.speed:g} m/s, with three standard deviations of the suspension travel "
            f"within the usable stroke ({escape(strokes)}); each parameter between half and "
            f"twice its given value. Epsilon-constraint sweep (SLSQP, analytic gradients); "
            f"a small front of {REPORT_POINTS} levels here, <code>motovert tune</code> "
            f"draws more.</p>")
    html += figure(result.plot(), "Pareto front of comfort against tyre-load ratio, with "
                   "the baseline and the recommended setup",
                   alt="Pareto front: a_w against the tyre-load ratio")
    html += table(header, rows, caption=f"the front, the baseline and the recommendation "
                  f"(each parameter in its unit); rule: {result.rule}", table_id="tuning")
    if not result.baseline_feasible:
        html += note("The baseline's travel exceeds the stroke on this road: the "
                     "recommendation is the knee of the whole front.")
    if result.lift_off_likely:
        html += note("The recommended setup's tyre-load ratio reaches 1/3: the tyre would "
                     "lift off now and then and this linear ride no longer holds there; "
                     "check it with motovert simulate --nonlinear.")
    rec = result.recommended
    ctx.summarise("tuning", "Setup",
                  f"a_w {rec['weighted_acc_wk']:.3g} m/s^2 (baseline "
                  f"{result.baseline['weighted_acc_wk']:.3g}), tyre-load ratio "
                  f"{rec['tire_load_ratio']:.3g} (baseline "
                  f"{result.baseline['tire_load_ratio']:.3g}) on road {result.road_class}")
    return html, {"applicable": True, **result.to_dict()}
