"""The report's suspension-hardware section: which linearisation the linear analyses use.

A parameter set with hardware (damper and spring curves, bump stops:
:mod:`motovert.suspension`) is linearised before any section runs (:func:`linearise`):
by the tangents at the static position (``linearise="tangent"``, the default) or by the
Gaussian equivalent linearisation on the report's detailed road class at its speed
(``"equivalent"``, :func:`motovert.suspension.equivalent.equivalent_linearisation`).
The modes, transmissibilities, ride and active sections then analyse that set; the bump
section's nonlinear run keeps the curves and stops themselves.  :func:`hardware` shows
the coefficients used (with the tangents beside them), and for the equivalent one its
iterations and the corners' RMS and mean state.
"""

from motovert.report.html import Column, escape, figure, note, table

__all__ = ["linearise", "hardware"]


def linearise(ctx):
    """Replace ``ctx.params`` by the set the linear sections analyse; record how.

    Sets ``ctx.linearisation`` (the JSON description, empty without hardware) and, for
    the equivalent linearisation, ``ctx.equivalent`` (the
    :class:`~motovert.suspension.equivalent.EquivalentResult`).
    """
    from motovert.suspension.equivalent import equivalent_linearisation, linearised_params

    if ctx.params.hardware is None or ctx.linearise == "tangent":
        ctx.params, info = linearised_params(ctx.model, ctx.params, ctx.linearise)
        ctx.linearisation = info if info["linearisation"] else {}
        return
    ctx.equivalent = equivalent_linearisation(ctx.model, ctx.params,
                                              road_class=ctx.comfort_class, speed=ctx.speed)
    ctx.params = ctx.equivalent.params
    ctx.linearisation = ctx.equivalent.to_dict()


def _coefficient_rows(ctx, info):
    schema = ctx.params.schema
    tangent = info.get("tangent", info["coefficients"])
    return [(key, schema[key].description, tangent[key], value, schema[key].unit)
            for key, value in info["coefficients"].items()]


def hardware(ctx):
    from motovert.plotting.suspension import hardware_plot
    from motovert.suspension.equivalent import describe

    info = ctx.linearisation
    if not info:
        return note("Every suspension element of this parameter set is linear (no damper "
                    "or spring curves, no bump stops)."), {"linearisation": None}
    line = describe(info)
    html = f"<p>{escape(line[0].upper() + line[1:])}.</p>"
    html += table([Column("key"), Column("meaning"), Column("tangent"), Column("used"),
                   Column("unit")], _coefficient_rows(ctx, info),
                  caption="the linear coefficients that stand for the curves and stops "
                          "(each value in the unit of its row)", table_id="hardware-coefficients")
    if info["linearisation"] == "equivalent":
        eq = ctx.equivalent
        rows = [(corner, r["velocity"], r["deflection"], r["mean_damper_force"],
                 r["mean_compression"], r["rms_from_static"]) for corner, r in eq.rms.items()]
        html += table([Column("corner"), Column("RMS extension rate", "m/s"),
                       Column("deflection std", "m"), Column("mean damper force", "N"),
                       Column("mean compression", "m"), Column("RMS from static", "m")], rows,
                      caption=f"the corners on ISO road {eq.road_class} at {eq.speed:g} m/s "
                              "(mean compression: packing down)", table_id="hardware-corners")
        keys = list(eq.coefficients)
        units = {k: ctx.params.schema[k].unit for k in keys}
        rows = [(i, *(h[k] for k in keys), h["change"]) for i, h in enumerate(eq.history, 1)]
        html += table([Column("iteration", "-"), *(Column(k, units[k]) for k in keys),
                       Column("relative change", "-")], rows,
                      caption=f"fixed-point iterations (converged to {eq.tol:g})",
                      table_id="hardware-iterations")
    html += figure(lambda: hardware_plot(ctx.params, equivalent=ctx.equivalent),
                   "the curves used, with their tangent (and equivalent) lines",
                   alt="damper and spring curves of the suspension hardware")
    ctx.summarise("hardware", "Linearisation", line.removeprefix("linearisation: "))
    return html, {"linearisation": info}
