"""Mode-shape figures (bars, and the deformed vehicle in side view) and the pole map."""

import math

import numpy as np

from motovert.plotting._axes import panel_axes

__all__ = ["mode_shape_plot", "vehicle_geometry", "mode_shape_vehicle_plot", "pole_map_plot",
           "s_plane_grid"]

# Drawing units of the side view [m]: wheel radius and body height above the ground.
_WHEEL_R, _BODY_Y = 0.3, 0.95
# Largest drawn displacement of a mode [m of the drawing].
_AMPLITUDE = 0.18


def mode_shape_plot(result, ax=None):
    """Grouped bars of each mode's shape (largest component +1).

    Parameters
    ----------
    result : ModalResult
    ax : matplotlib.axes.Axes, optional
        The Axes to draw into (default a new Figure's).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (ax, *_) = panel_axes(ax, 1, (7, 3.5))
    coords = result.coordinates
    width = 0.8 / max(len(result.modes), 1)
    x = np.arange(len(coords))
    for i, mode in enumerate(result.modes):
        ax.bar(x + (i - (len(result.modes) - 1) / 2) * width, [mode.shape[c] for c in coords],
               width, label=f"{mode.name} {mode.natural_frequency_hz:.2f} Hz")
    ax.set_xticks(x, coords)
    ax.axhline(0, color="k", lw=0.5)
    ax.set_ylabel("normalised shape [-]")
    ax.set_title(f"mode shapes: {result.model} ({result.params})", parse_math=False)
    ax.legend(fontsize="small")
    return fig


def vehicle_geometry(model, params=None):
    """Where each coordinate acts along the vehicle, read from its linear graph.

    The body (a ``body`` edge, or a mass on no tyre) sits at x = 0; its rigid arms
    give the suspension points x = r0[0]; each wheel (a mass on a tyre) sits under
    the suspension point its spring connects it to.

    Parameters
    ----------
    model : VehicleModel
    params : str, mapping or ParameterSet, optional

    Returns
    -------
    dict
        ``body`` (vertical coordinate or None), ``pitch`` (angle coordinate or None) and
        ``wheels``: a list of ``(x [m], coordinate or None)`` (None: the wheel is the road
        itself, as in the half car).
    """
    import sympy as sp

    values = {sp.Symbol(k): float(v) for k, v in model.params(params).to_dict().items()
              if isinstance(v, (int, float))}
    if model.graph.planar:
        return _planar_geometry(model, values)
    edges = model.graph.edges
    x_of, body, pitch = {}, None, None
    for e in edges:
        if e.kind == "body":
            x_of[e.head], body, pitch = 0.0, e.coordinate, e.angle
    for e in edges:
        if e.kind == "rigid_arm" and e.tail in x_of:
            x_of[e.head] = float(sp.sympify(e.r0[0]).subs(values))
    tyre_nodes = {n for e in edges if e.kind == "tire" for n in (e.tail, e.head)}
    masses = {e.head: e.coordinate for e in edges if e.kind == "mass"}
    if body is None:  # e.g. the quarter car: the body is the mass on no tyre
        for node, coord in masses.items():
            if node not in tyre_nodes:
                x_of[node], body = 0.0, coord
    road = {e.head for e in edges if e.kind == "motion_driver"}
    wheels = []
    for e in edges:
        if e.kind not in ("spring", "damper", "spring_damper"):
            continue
        for near, far in ((e.tail, e.head), (e.head, e.tail)):
            if far in x_of and near not in x_of:
                if near in masses and near in tyre_nodes:
                    wheels.append((x_of[far], masses[near]))
                elif near in road:
                    wheels.append((x_of[far], None))
    wheels = sorted(set(wheels), key=lambda w: w[0])
    return {"body": body, "pitch": pitch, "wheels": wheels}


def _planar_geometry(model, values):
    """The same for a planar graph: the first floating joint's heave and pitch at its node,
    the wheels at the tyres' wheel centres (their reference x relative to that node), each
    with the coordinate of the joint that measures its height (None: not a coordinate)."""
    import sympy as sp

    edges = model.graph.edges
    joint = next((e for e in edges if e.kind == "floating_joint"), None)
    rest = {x: 0 for x in [*model.eom.signals.q, *model.eom.signals.road]}

    def x_of(node):  # lambdify: a measured joint's variable is an implemented function
        expr = sp.sympify(model.eom.position[node][0]).xreplace(rest)
        return float(sp.lambdify(list(values), expr, modules="numpy")(*values.values()))

    origin = x_of(joint.head) if joint is not None else 0.0
    measured = {e.measure: e.coordinate for e in edges if getattr(e, "measure", None)}
    wheels = sorted((x_of(e.head) - origin, measured.get(e.head)) for e in edges
                    if e.kind == "tire")
    return {"body": joint.z if joint is not None else None,
            "pitch": joint.theta if joint is not None else None, "wheels": wheels}


def _draw_vehicle(ax, geometry, shape, scale, **style):
    wheels = geometry["wheels"] or [(0.0, None)]
    xs = [x for x, _ in wheels]
    lo, hi = (min(xs) - 0.25, max(xs) + 0.25) if max(xs) > min(xs) else (-0.4, 0.4)

    def body_z(x):
        z = shape.get(geometry["body"], 0.0)
        if geometry["pitch"]:
            z += x * shape.get(geometry["pitch"], 0.0)
        return scale * z

    ax.plot([lo, hi], [_BODY_Y + body_z(lo), _BODY_Y + body_z(hi)], lw=4, solid_capstyle="round",
            **style)
    t = np.linspace(0, 2 * np.pi, 40)
    for x, coord in wheels:
        zw = scale * shape.get(coord, 0.0) if coord else 0.0
        ax.plot(x + _WHEEL_R * np.cos(t), _WHEEL_R + zw + _WHEEL_R * np.sin(t), lw=1.6, **style)
        ax.plot([x, x], [_WHEEL_R + zw, _BODY_Y + body_z(x)], lw=1.2, **style)
    return lo, hi


def mode_shape_vehicle_plot(result, geometry, fig=None, *, ax=None):
    """Each mode drawn on the vehicle in side view: undeformed (grey) and deformed.

    Parameters
    ----------
    result : ModalResult
    geometry : dict
        From :func:`vehicle_geometry`.
    fig : matplotlib.figure.Figure, optional
        Figure to draw into (cleared, laid out here); a new one by default.
    ax : sequence of matplotlib.axes.Axes, optional
        Axes to draw into, one per mode (their figure keeps its layout), instead of
        ``fig``.

    Returns
    -------
    matplotlib.figure.Figure
        One Axes per mode; the deformed body line's y data are the body height plus the
        scaled displacement ``z + x theta`` at its two ends.
    """
    n = len(result.modes)
    cols = max(min(n, 2), 1)
    rows = max(math.ceil(n / cols), 1)
    own_layout = ax is None
    if fig is not None:
        fig.clear()
        ax = fig.subplots(rows, cols, squeeze=False)
    fig, axes = panel_axes(ax, n, (9, 2.3 * rows + 0.5), cols=cols)
    if own_layout:
        fig.subplots_adjust(left=0.02, right=0.98, top=1 - 0.5 / (2.3 * rows + 0.5),
                            bottom=0.03, wspace=0.05, hspace=0.35)
    for ax, mode in zip(axes, result.modes, strict=False):
        shape = mode.shape
        reach = [abs(shape.get(c, 0.0)) for _, c in geometry["wheels"] if c]
        for x, _ in geometry["wheels"] or [(0.0, None)]:
            z = shape.get(geometry["body"], 0.0)
            if geometry["pitch"]:
                z += x * shape.get(geometry["pitch"], 0.0)
            reach.append(abs(z))
        scale = _AMPLITUDE / max(max(reach, default=0.0), 1e-12)
        lo, hi = _draw_vehicle(ax, geometry, {}, 0.0, color="0.75", ls="--")
        _draw_vehicle(ax, geometry, shape, scale, color="C0")
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_xlim(lo - 0.45, hi + 0.45)
        ax.set_ylim(-0.1, _BODY_Y + 0.35)
        ax.set_aspect("equal")
        ax.axis("off")
        ax.set_title(f"{mode.name}: {mode.natural_frequency_hz:.2f} Hz, "
                     f"\N{GREEK SMALL LETTER ZETA} = {mode.damping_ratio:.2f}", fontsize="medium")
    for spare in axes[n:]:
        spare.axis("off")
    if not own_layout:
        return fig
    fig.suptitle(f"mode shapes of {result.model} ({result.params}), side view, front to the "
                 "right; grey dashed: static", fontsize="medium", parse_math=False)
    return fig


def s_plane_grid(ax, poles):
    """Lines of constant damping ratio and circles of constant natural frequency [Hz].

    Returns the radius [rad/s] drawn (a little beyond the largest pole).
    """
    poles = np.asarray(poles, dtype=complex)
    radius = max(float(np.abs(poles).max(initial=0.0)) * 1.15, 1.0)
    for zeta in (0.1, 0.2, 0.3, 0.5, 0.7, 0.9):
        angle = math.acos(zeta)
        ax.plot([0, -radius * zeta], [0, radius * math.sin(angle)], color="0.8", lw=0.7)
        ax.plot([0, -radius * zeta], [0, -radius * math.sin(angle)], color="0.8", lw=0.7)
        ax.annotate(f"\N{GREEK SMALL LETTER ZETA} {zeta:g}",
                    (-0.96 * radius * zeta, 0.96 * radius * math.sin(angle)),
                    fontsize="x-small", color="0.45", ha="center")
    t = np.linspace(np.pi / 2, 3 * np.pi / 2, 60)
    for f_hz in (0.5, 1, 2, 5, 10, 20, 50, 100, 200, 500):
        w = 2 * np.pi * f_hz
        if 0.08 * radius < w < radius:  # circles too close to the origin would crowd it
            ax.plot(w * np.cos(t), w * np.sin(t), color="0.85", lw=0.7)
            ax.annotate(f"{f_hz:g} Hz", (-w, 0), fontsize="x-small", color="0.45",
                        ha="right", va="bottom")
    ax.set_xlim(-radius, 0.05 * radius)
    ax.set_ylim(-radius, radius)
    return radius


def pole_map_plot(result, ax=None):
    """The modes' poles in the s-plane with lines of constant damping ratio and frequency.

    Parameters
    ----------
    result : ModalResult
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
        Each mode's poles are one line of markers labelled by the mode, x the real and y
        the imaginary part [rad/s].
    """
    own_layout = ax is None
    fig, (ax, *_) = panel_axes(ax, 1, (8, 4.6))
    if own_layout:
        fig.subplots_adjust(left=0.1, right=0.58, top=0.92, bottom=0.12)
    poles = [np.asarray(m.eigenvalues, dtype=complex) for m in result.modes]
    s_plane_grid(ax, np.concatenate(poles))
    for k, (mode, p) in enumerate(zip(result.modes, poles, strict=True)):
        ax.plot(p.real, p.imag, "x", ms=8, mew=2, color=f"C{k}",
                label=f"{mode.name} ({mode.natural_frequency_hz:.2f} Hz, "
                      f"\N{GREEK SMALL LETTER ZETA} {mode.damping_ratio:.2f})")
    ax.axvline(0, color="k", lw=0.6)
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xlabel("real part [rad/s]")
    ax.set_ylabel("imaginary part [rad/s]")
    ax.set_title(f"poles of {result.model} ({result.params})", parse_math=False)
    ax.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.02, 1.0),
              borderaxespad=0.0)
    return fig
