"""Figures of suspension hardware: the curves used, and their equivalent coefficients."""

import numpy as np

from motovert.plotting._axes import panel_axes

__all__ = ["hardware_plot", "equivalent_plot"]


def _span(points, extra):
    """Abscissae over the curve's own knots (and +-extra), padded by 15 %."""
    lo, hi = min(min(points), -extra), max(max(points), extra)
    pad = 0.15 * (hi - lo)
    return np.linspace(lo - pad, hi + pad, 400)


def hardware_plot(params, equivalent=None, ax=None, fig=None):
    """The damper and spring curves (with bump stops) of each corner of a parameter set.

    Each panel shows the curve used by the nonlinear simulation (knots marked), its
    tangent at the static position (dashed) and, with ``equivalent``, the equivalent
    linear coefficient (dotted) over +-2 RMS of the motion.

    Parameters
    ----------
    params : ParameterSet
        A set with :attr:`~motovert.models.ParameterSet.hardware`.
    equivalent : EquivalentResult, optional
        From :func:`motovert.suspension.equivalent.equivalent_linearisation`.
    ax : sequence of matplotlib.axes.Axes, optional
        Two Axes per corner (damper, spring), row by row, to draw into (their figure keeps
        its layout).
    fig : matplotlib.figure.Figure, optional
        The older way of giving the figure: it is cleared and laid out.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from motovert.errors import InputError
    from motovert.suspension.equivalent import spring_curve

    hardware = params.hardware
    if hardware is None:
        raise InputError(f"parameter set {params.name!r} has no suspension hardware to plot")
    corners = list(hardware.corners.values())
    own_layout = ax is None
    if fig is not None:
        fig.clear()
        ax = list(fig.subplots(len(corners), 2, squeeze=False).ravel())
    fig, flat = panel_axes(ax, 2 * len(corners), (9.0, 3.0 * len(corners)), cols=2)
    axes = [flat[2 * i:2 * i + 2] for i in range(len(corners))]
    for row, corner in zip(axes, corners, strict=True):
        rms = equivalent.rms.get(corner.name) if equivalent is not None else None
        panels = [("damper", corner.damper, corner.damper_key, "extension rate v [m/s]",
                   "velocity", None if corner.damper is None else corner.damper.x),
                  ("spring", None, corner.spring_key, "compression d [m]", "deflection", ())]
        if corner.spring is not None or corner.stop is not None:
            k = params[corner.spring_key] if corner.spring is None else 0.0
            if equivalent is not None and corner.spring is None:
                k = equivalent.tangent[corner.spring_key]
            knots = [0.0, *(() if corner.spring is None else corner.spring.x),
                     *(() if corner.stop is None else
                       [1.5 * d for _, d in corner.stop.thresholds()])]
            panels[1] = ("spring", spring_curve(corner, k), corner.spring_key,
                         "compression d [m]", "deflection", knots)
        for ax, (kind, curve, key, xlabel, what, knots) in zip(row, panels, strict=True):
            if curve is None:
                ax.text(0.5, 0.5, f"linear {kind}: {key} = {params[key]:.4g}",
                        ha="center", va="center", transform=ax.transAxes)
                ax.set_axis_off()
                continue
            sigma = None if rms is None else rms[what]
            x = _span(knots, 0.0 if sigma is None else 2 * sigma)
            force = curve.evaluate(x)
            ax.plot(x, force, lw=1.6, label=f"{kind} curve used")
            kx, kf = np.array(curve.x), np.array(curve.force)
            shown = (kx >= x[0]) & (kx <= x[-1])
            ax.plot(kx[shown], kf[shown], "o", ms=3, color="C0")
            near = np.abs(curve.tangent() * x) <= np.abs(force).max()
            ax.plot(x[near], curve.tangent() * x[near], "--", lw=1.0, color="C1",
                    label=f"tangent {curve.tangent():.4g}")
            if sigma is not None and key in equivalent.coefficients:
                xs = np.linspace(-2 * sigma, 2 * sigma, 50)
                c = equivalent.coefficients[key]
                ax.plot(xs, c * xs, ":", lw=2.0, color="C2",
                        label=f"equivalent {c:.4g} (+-2 RMS)")
            ax.axhline(0.0, lw=0.4, color="0.5")
            ax.axvline(0.0, lw=0.4, color="0.5")
            ax.set_xlabel(xlabel)
            ax.set_ylabel("force [N]")
            ax.set_title(f"{corner.name} {kind} ({key})")
            ax.grid(True, lw=0.3)
            ax.legend(fontsize=8)
    if own_layout:
        fig.tight_layout()
    return fig


def equivalent_plot(sweep, ax=None, fig=None):
    """Equivalent coefficients against speed, one line per road class (or against road
    class for one speed), with the tangent values for reference.

    Parameters
    ----------
    sweep : dict
        From :func:`motovert.suspension.equivalent.equivalent_sweep`.
    ax : matplotlib.axes.Axes or sequence of Axes, optional
        One Axes per coefficient to draw into (their figure keeps its layout).
    fig : matplotlib.figure.Figure, optional
        The older way of giving the figure: it is cleared and laid out.

    Returns
    -------
    matplotlib.figure.Figure
    """
    keys = list(sweep["coefficients"])
    own_layout = ax is None
    if fig is not None:
        fig.clear()
        ax = list(fig.subplots(1, len(keys), squeeze=False)[0])
    fig, axes = panel_axes(ax, len(keys), (5.0 * len(keys), 3.6), cols=len(keys))
    axes = axes[:len(keys)]
    classes, speeds = sweep["road_classes"], np.asarray(sweep["speeds"])
    for ax, key in zip(axes, keys, strict=True):
        values = np.asarray(sweep["coefficients"][key])
        if speeds.size > 1:
            for i, c in enumerate(classes):
                ax.plot(speeds, values[i], "o-", ms=3, label=f"road {c}")
            ax.set_xlabel("speed V [m/s]")
        else:
            ax.plot(range(len(classes)), values[:, 0], "o-", ms=4, label=f"V = {speeds[0]:g} m/s")
            ax.set_xticks(range(len(classes)), classes)
            ax.set_xlabel("ISO 8608 road class")
        ax.axhline(sweep["tangent"][key], ls="--", lw=1.0, color="0.4", label="tangent")
        unit = sweep.get("units", {}).get(key, "")
        ax.set_ylabel(f"{key} [{unit}]")
        ax.set_title(f"equivalent {key}")
        ax.grid(True, lw=0.3)
        ax.legend(fontsize=8)
    if own_layout:
        fig.tight_layout()
    return fig
