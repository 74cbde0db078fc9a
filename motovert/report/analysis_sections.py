"""The report's analysis sections: random-road ride, bump, active suspension.

Each is a ``build(ctx) -> (html, data)`` registered in
:data:`motovert.report.sections.SECTIONS`.
"""

from motovert._defaults import DEFAULT_BUMP
from motovert.report.html import Column, escape, figure, note, probability, table

__all__ = ["ride", "bump", "active", "LIFT_OFF_RATIO"]

#: Tyre-load ratio sigma_F / F_static above which the summary warns of lift-off: the
#: dynamic load's 3-sigma excursion then reaches the static load (P about 1.3e-3 for a
#: Gaussian load).
LIFT_OFF_RATIO = 1.0 / 3.0

#: Band of the PSD figure [Hz]: below 0.1 Hz a road is slope, not ride; above 100 Hz
#: ISO 2631's Wk weighting has fallen off (band-limiting filter at 100 Hz).
PSD_BAND_HZ = (0.1, 100.0)


def _wheels(row):
    return [k[len("tire_load_ratio_"):] for k in row if k.startswith("tire_load_ratio_")]


def ride(ctx):
    from motovert.ride import ride_response, ride_sweep

    sweep = ride_sweep(ctx.model, ctx.params, speeds=[ctx.speed],
                       road_classes="".join(ctx.road_classes), comfort_output=ctx.comfort_output)
    rows = sweep.rows()
    detail = ride_response(ctx.model, ctx.params, road_class=ctx.comfort_class,
                           speed=ctx.speed, comfort_output=ctx.comfort_output,
                           exposure_s=ctx.exposure_s)
    limited = set(detail.band_limited)
    tyre_outputs = {o for o in detail.rms if o.startswith("tire_force")}
    metrics = [o for o in detail.rms if o not in limited and o not in tyre_outputs]
    units = detail.units
    head = f"at V = {ctx.speed:g} m/s on ISO 8608 roads (class geometric means)"
    html = table([Column("road class"), Column("Gd(n0)", "m^3"),
                  *(Column(f"RMS {o}", units.get(o, "")) for o in metrics)],
                 [(r["road_class"], r["gd_n0"], *(r[f"rms_{o}"] for o in metrics))
                  for r in rows], caption=f"ride metrics {head}", table_id="ride-metrics")
    if "weighted_acc_wk" in rows[0]:
        point = rows[0]["comfort_point"]
        html += table([Column("road class"), Column(f"a_w (Wk-weighted RMS {point})", "m/s^2"),
                       Column("a_v (vector sum with pitch, We)", "m/s^2"),
                       Column("ISO 2631-1 Annex C reaction")],
                      [(r["road_class"], r["weighted_acc_wk"], r["weighted_acc_total"],
                        r["comfort"]) for r in rows],
                      caption=f"comfort at {point} {head}", table_id="ride-comfort")
    wheels = _wheels(rows[0])
    if wheels:
        cols = [Column("road class")]
        for w in wheels:
            force = f"tire_force_{w}"
            if f"rms_{force}" in rows[0]:
                cols.append(Column(f"RMS {force}", "N"))
            cols += [Column(f"\u03c3F/F_static {w}", "-"),
                     Column(f"P(lift-off) {w}", "-", probability)]
        body = []
        for r in rows:
            cells = [r["road_class"]]
            for w in wheels:
                if f"rms_tire_force_{w}" in r:
                    cells.append(r[f"rms_tire_force_{w}"])
                cells += [r[f"tire_load_ratio_{w}"], r[f"lift_off_probability_{w}"]]
            body.append(cells)
        static = ", ".join(f"{w} {detail.static_tire_load[w]:.0f} N"
                           for w in wheels if w in detail.static_tire_load)
        html += table(cols, body, caption=f"tyre load {head}; static loads {static}",
                      table_id="ride-tyre-load")
    outs = [o for o in ("acc_s", "weighted_acc_wk", "travel_front", "travel_rear", "travel",
                        "z_s", "tire_force_front", "tire_force_rear", "tire_force")
            if o in detail.psd]
    html += figure(lambda: detail.plot(outputs=outs, band_hz=PSD_BAND_HZ, road=True,
                                       weighting=True, max_points=300),
                   f"output PSDs on a class {detail.road_class} road at {ctx.speed:g} m/s, "
                   "with the road PSD and the Wk weighting",
                   alt=f"power spectral densities on a class {detail.road_class} road")
    html += note(f"Integration band {detail.band_hz[0]:g}-{detail.band_hz[1]:g} Hz with "
                 "analytic tails; absolute displacements are band-limited (ISO roads have "
                 "unbounded displacement variance) and left out of the tables.")
    if detail.weighted_acc_wk is not None:
        ctx.summarise("ride", "Comfort", f"at {detail.comfort_point}: a_w = "
                      f"{detail.weighted_acc_wk:#.3g} m/s\u00b2 (vector sum with pitch "
                      f"{detail.weighted_acc_total:#.3g} m/s\u00b2) on a class "
                      f"{detail.road_class} road at {ctx.speed:g} m/s: {detail.comfort} "
                      f"(ISO 2631-1 Annex C); estimated VDV {detail.vdv_estimated:.3g} "
                      f"m/s\u00b9\u00b7\u2077\u2075 over {ctx.exposure_s:g} s")
    if wheels:
        worst = max(((r[f"tire_load_ratio_{w}"], r["road_class"], w, r) for r in rows
                     for w in wheels), key=lambda item: item[0])
        ratio, klass, wheel, r = worst
        text = (f"worst \u03c3F/F_static = {ratio:.3g} ({wheel} tyre, class {klass}), "
                f"P(lift-off) {probability(r[f'lift_off_probability_{wheel}'])}")
        risky = [r2["road_class"] for r2 in rows
                 if any(r2[f"tire_load_ratio_{w}"] > LIFT_OFF_RATIO for w in wheels)]
        if risky:
            text += (f"; LIFT-OFF WARNING on class {', '.join(risky)} (3\u03c3 of the dynamic "
                     "load exceeds the static load)")
        ctx.summarise("ride", "Tyre load", text, warn=bool(risky))
    travels = [o for o in ("travel_front", "travel_rear", "travel") if o in detail.rms]
    if travels:
        ctx.summarise("ride", "Travel used", ", ".join(
            f"{o} RMS {detail.rms[o] * 1e3:.3g} mm (3\u03c3 {3e3 * detail.rms[o]:.3g} mm)"
            for o in travels) + f" on class {detail.road_class}")
    return html, {"sweep": sweep.to_dict(), "detail": detail.to_dict()}


def _intervals(lift):
    """Summary of lift-off intervals: count, total and longest duration [s]."""
    if not lift:
        return "none"
    total = sum(e["end"] - e["start"] for e in lift)
    longest = max(lift, key=lambda e: e["end"] - e["start"])
    return (f"{len(lift)} interval(s), {total * 1e3:.0f} ms in total, longest "
            f"{(longest['end'] - longest['start']) * 1e3:.0f} ms ({longest['tire']} tyre "
            f"from {longest['start']:.3f} s)")


def bump(ctx):
    from motovert.simulate import simulate

    road, duration, dt = ctx.bump_run()
    # The nonlinear run's accuracy is RK45's error control (rtol 1e-6); its largest step
    # is a tenth of the bump's passage time L/V (2.5 ms at the default 0.5 m, 20 m/s), so
    # the solver cannot step over the bump, instead of the output step dt (1 ms), which
    # made it 4x slower for the same peaks to 1e-6 (tests/test_report.py checks this).
    max_step = min(0.1 * ctx.bump_length / ctx.speed, 5e-3)
    runs = {"linear": simulate(ctx.model, ctx.params, road=road, speed=ctx.speed,
                               duration=duration, dt=dt),
            "nonlinear": simulate(ctx.model, ctx.params, road=road, speed=ctx.speed,
                                  duration=duration, dt=dt, nonlinear=True,
                                  max_step=max_step)}
    html = (f"<p>Cosine bump h = {ctx.bump_height * 1e3:g} mm, L = {ctx.bump_length:g} m, "
            f"starting {DEFAULT_BUMP.x0_m:g} m ahead of the front wheel, at V = "
            f"{ctx.speed:g} m/s; deviations from the static equilibrium.</p>")
    from motovert.plotting.simulate import simulation_plot

    lin, nonlin = runs["linear"], runs["nonlinear"]
    html += figure(lambda: simulation_plot(nonlin, compare=lin),
                   "bump response, nonlinear (solid; tyres can lift off, shaded) and linear "
                   "(dashed), as the paper's Figures 4-6",
                   alt="bump response: suspension forces, pitch and displacements, nonlinear "
                       "and linear")
    names = [n for n in ("susp_force_front", "susp_force_rear", "tire_force_front",
                         "tire_force_rear", "theta", "z_front", "z_rear", "travel_front",
                         "travel_rear", "susp_force", "tire_force", "z_s", "travel")
             if n in lin.outputs]
    outputs = ctx.model.outputs
    rows = [(n, outputs[n].description if n in outputs else "", lin.units[n], lin.max(n),
             lin.min(n), nonlin.max(n), nonlin.min(n)) for n in names]
    html += table([Column("output"), Column("meaning"), Column("unit"),
                   Column("linear max"), Column("linear min"), Column("nonlinear max"),
                   Column("nonlinear min")], rows,
                  caption="bump response extremes (each in the unit of its row)",
                  table_id="bump-peaks")
    lift = nonlin.lift_off
    html += f"<p>Tyre lift-off (nonlinear, unilateral contact): {escape(_intervals(lift))}.</p>"
    if lift:
        html += table([Column("tyre"), Column("from", "s"), Column("to", "s"),
                       Column("duration", "ms")],
                      [(e["tire"], e["start"], e["end"], (e["end"] - e["start"]) * 1e3)
                       for e in lift], caption="lift-off intervals (nonlinear)",
                      table_id="lift-off")
    travel = [n for n in ("travel_front", "travel_rear", "travel") if n in nonlin.outputs]
    if travel:
        # "travel front -24.7 to 5.4 mm, rear ..." (a one-suspension model: "travel -24.7 ...")
        used = ", ".join(f"{n.removeprefix('travel').lstrip('_')} {nonlin.min(n) * 1e3:.3g} to "
                         f"{nonlin.max(n) * 1e3:.3g} mm".lstrip() for n in travel)
        ctx.summarise("bump", "Bump", f"{ctx.bump_height * 1e3:g} mm bump at {ctx.speed:g} "
                      f"m/s: travel {used} (nonlinear); lift-off {_intervals(lift)}",
                      warn=bool(lift))
    return html, {k: r.to_dict() for k, r in runs.items()}


def active(ctx):
    from motovert.active import compare

    result = compare(ctx.model, ctx.params, ctx.controller, road_class=ctx.comfort_class,
                     speed=ctx.speed)
    html = (f"<p>Controller <b>{escape(ctx.controller)}</b> on the actuators in parallel with "
            f"the suspensions, against the passive {escape(ctx.model.name)}, on a class "
            f"{escape(ctx.comfort_class)} road at {ctx.speed:g} m/s.</p>")
    if not result.stable:
        html += "<p class='warn'>The closed loop is unstable: no analysis is shown.</p>"
        ctx.summarise("active", "Active", f"{ctx.controller}: closed loop UNSTABLE", warn=True)
        return html, result.to_dict()
    p, a, change = result.rms("passive"), result.rms("active"), result.change_percent()
    units = result.passive_ride.units if result.passive_ride is not None else {}
    rows = [(k, units.get(k, ""), p[k], a[k], change.get(k)) for k in result.ride_outputs()]
    wp = result.passive_ride.weighted_acc_wk if result.passive_ride is not None else None
    wa = result.active_ride.weighted_acc_wk if result.active_ride is not None else None
    if wp is not None and wa is not None:
        rows.insert(0, ("a_w (Wk-weighted acc_s)", "m/s^2", wp, wa, change["weighted_acc_wk"]))
    html += table([Column("ride RMS"), Column("unit"), Column("passive"), Column("active"),
                   Column("change", "%", lambda v: f"{v:+.1f}")], rows,
                  caption="random-road ride, passive against active (each in the unit of "
                          "its row)", table_id="active-ride")
    if result.forces:
        html += table([Column("actuator"), Column("RMS on the road", "N"),
                       Column("bump peak", "N")],
                      [(f, (result.force_rms or {}).get(f), (result.force_peak or {}).get(f))
                       for f in result.forces], caption="actuator forces",
                      table_id="active-forces")
    html += table([Column("closed-loop mode"), Column("natural frequency", "Hz"),
                   Column("damping ratio", "-")],
                  [(m["name"], m["natural_frequency_hz"], m["damping_ratio"])
                   for m in result.closed_loop_modes], caption="closed-loop modes",
                  table_id="active-modes")
    html += figure(result.plot, "passive (dashed) against active: transmissibility, ride "
                   "RMS ratios, bump response, closed-loop poles",
                   alt="comparison of the passive and active suspension")
    if "weighted_acc_wk" in change:
        text = f"{ctx.controller}: a_w {change['weighted_acc_wk']:+.1f} %"
        tyres = [k for k in change if k.startswith("tire_force") and change[k] is not None]
        text += "".join(f", RMS {k} {change[k]:+.1f} %" for k in tyres)
        ctx.summarise("active", "Active against passive", text + " (class "
                      f"{ctx.comfort_class}, {ctx.speed:g} m/s)")
    return html, result.to_dict()
