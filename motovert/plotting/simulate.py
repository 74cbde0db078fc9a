"""Time-simulation figure: the paper's Figures 4-6 in one Figure of three panels."""

import numpy as np

from motovert.plotting._axes import panel_axes

__all__ = ["simulation_plot", "PANELS"]

#: The panels drawn, in order: (title, y label, scale, candidate output groups).  The
#: first group whose outputs the result holds is drawn; ``scale`` converts SI units.
PANELS = (
    ("suspension forces", "force [N]", 1.0,
     (("susp_force_front", "susp_force_rear"), ("susp_force",))),
    ("pitch angle", "pitch [deg]", 180.0 / np.pi,
     (("theta",), ("tire_force",))),
    ("displacements", "displacement [mm]", 1e3,
     (("z_front", "z_rear"), ("z_s", "z_u"))),
)

_LABELS = {"susp_force_front": "front", "susp_force_rear": "rear", "susp_force": "suspension",
           "theta": "pitch", "tire_force": "tyre load", "z_front": "front", "z_rear": "rear",
           "z_s": "body", "z_u": "wheel"}


def _shade(result, tyre):
    tyres = sorted({item["tire"] for item in result.lift_off})
    colours = ("tab:red", "tab:purple", "tab:brown", "tab:gray")
    return colours[tyres.index(tyre) % len(colours)]


def _group(result, groups):
    for names in groups:
        if all(n in result.outputs for n in names):
            return names
    return ()


def simulation_plot(result, fig=None, *, compare=None, ax=None):
    """Suspension forces [N], pitch angle [deg] and front/rear displacements [mm] vs time.

    What the paper's Figures 4-6 draw, for any model: a panel is skipped where the
    model has none of its outputs; a model without pitch (the quarter car) shows its
    tyre load in the middle panel, and its body and wheel in the last.  Intervals with
    a wheel off the ground (:attr:`SimulationResult.lift_off`) are shaded, and so are
    the bump-stop and top-out contacts (:attr:`SimulationResult.stop_contacts`).

    Parameters
    ----------
    result : SimulationResult
    fig : matplotlib.figure.Figure, optional
        Figure to draw into (cleared first, laid out here); a new one by default.
    compare : SimulationResult, optional
        A second run of the same model (e.g. the linear one beside a nonlinear
        ``result``) drawn dashed in the same colours, labelled ``"<name> (linear)"`` or
        ``"(nonlinear)"``; ``result``'s lines come first in each Axes.
    ax : sequence of matplotlib.axes.Axes, optional
        Axes to draw into, one per panel drawn (their figure keeps its layout and
        title), instead of ``fig``.

    Returns
    -------
    matplotlib.figure.Figure
        One Axes per panel; each line's y data is the output times the panel's scale
        (1 for N, 180/pi for rad -> deg, 1e3 for m -> mm).
    """
    panels = []
    for title, ylabel, scale, groups in PANELS:
        names = _group(result, groups)
        if names:
            if title == "pitch angle" and names != ("theta",):
                title, ylabel, scale = "tyre load", "force [N]", 1.0
            panels.append((title, ylabel, scale, names))
    count = max(len(panels), 1)
    own_layout = ax is None
    if fig is not None:
        fig.clear()
        ax = fig.subplots(count, 1, sharex=True, squeeze=False)[:, 0]
    fig, axes = panel_axes(ax, count, (8, 2.4 * count + 0.6), sharex=True)
    axes = axes[:count]
    kind = "nonlinear" if result.nonlinear else "linear"
    what = "absolute" if result.absolute else "deviation from static equilibrium"
    for ax, (title, ylabel, scale, names) in zip(axes, panels, strict=False):
        for k, name in enumerate(names):
            ax.plot(result.t, np.asarray(result.outputs[name]) * scale, color=f"C{k}",
                    label=_LABELS.get(name, name) + (f" ({kind})" if compare else ""))
        if compare is not None:
            other = "nonlinear" if compare.nonlinear else "linear"
            for k, name in enumerate(names):
                if name in compare.outputs:
                    ax.plot(compare.t, np.asarray(compare.outputs[name]) * scale,
                            color=f"C{k}", ls="--", lw=1.0,
                            label=f"{_LABELS.get(name, name)} ({other})")
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontsize="medium")
        ax.grid(True, lw=0.3)
        if len(names) > 1 or compare is not None:
            ax.legend(fontsize="small", loc="upper right")
        seen = set()
        for item in result.lift_off:
            tyre = item["tire"]
            first = tyre not in seen and ax is axes[0]
            seen.add(tyre)
            ax.axvspan(item["start"], item["end"], color=_shade(result, tyre), alpha=0.15,
                       lw=0, label=f"{tyre} lift-off" if first else None)
        for item in result.stop_contacts:  # bump stops and top-out springs in contact
            key = (item["corner"], item["stop"])
            first = key not in seen and ax is axes[0]
            seen.add(key)
            ax.axvspan(item["start"], item["end"], color="tab:orange", alpha=0.2, lw=0,
                       label=f"{item['corner']} {item['stop'].replace('_', '-')} stop"
                       if first else None)
    if result.lift_off or result.stop_contacts:
        axes[0].legend(fontsize="small", loc="upper right")
    axes[-1].set_xlabel("time [s]")
    road = result.road.get("kind", "")
    kinds = f"{kind} (solid) and {'nonlinear' if compare.nonlinear else 'linear'} (dashed)" \
        if compare is not None else kind
    title = (f"{result.model} ({result.params}): {kinds}, {road} road at "
             f"{result.speed:g} m/s ({what})")
    # the figure says what the text, the JSON and the report say: past a lift-off the
    # linear run is no result (its shading only said where a tyre lifted)
    for run in (r for r in (result, compare) if r is not None and not r.valid):
        title += (f"\nINVALID past t = {run.first_lift_off_time:.4f} s: a tyre lifts off, "
                  "which the linear model cannot represent")
    if not own_layout:
        axes[0].set_title(f"{title}\n{axes[0].get_title()}", fontsize="small", parse_math=False)
        return fig
    fig.suptitle(title, fontsize="medium", parse_math=False)
    height = fig.get_figheight()
    top = 0.55 + 0.2 * title.count("\n")  # [in] room for each line of the title
    fig.subplots_adjust(left=0.1, right=0.97, top=1 - top / height, bottom=0.5 / height,
                        hspace=0.3)
    return fig
