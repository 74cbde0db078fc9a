"""Figures of the setup analyses: the elasticity heat map and the Pareto front."""

import numpy as np

__all__ = ["sensitivity_plot", "pareto_plot"]


def _figure(ax, size):
    if ax is not None:
        return ax.figure, ax
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, layout="constrained")
    return fig, fig.add_subplot()


def sensitivity_plot(result, ax=None):
    """Heat map of the elasticities ``d ln y / d ln p``: quantities down, parameters across.

    The colour scale is symmetric about 0 (blue: y falls as p grows, red: y grows);
    each cell is labelled with its value.

    Parameters
    ----------
    result : SensitivityResult
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    rows = result.rows()
    cols = result.parameters
    data = np.array([[e[p] for p in cols] for _, e in rows])
    fig, ax = _figure(ax, (max(5.0, 2.5 + 0.55 * len(cols)), 1.2 + 0.3 * len(rows)))
    limit = max(float(np.abs(data).max(initial=0.0)), 1e-12)
    image = ax.imshow(data, cmap="RdBu_r", vmin=-limit, vmax=limit, aspect="auto")
    ax.set_xticks(range(len(cols)), cols, rotation=60, ha="right")
    ax.set_yticks(range(len(rows)), [label for label, _ in rows])
    for (i, j), v in np.ndenumerate(data):
        ax.text(j, i, f"{v:.2f}", ha="center", va="center", fontsize=6,
                color="white" if abs(v) > 0.6 * limit else "black")
    fig.colorbar(image, ax=ax, label="elasticity d ln y / d ln p [-]")
    ax.set_title(f"sensitivities of {result.model} ({result.params})\nride on ISO 8608 "
                 f"road {result.road_class} at {result.speed:g} m/s", fontsize="medium",
                 parse_math=False)
    return fig


def pareto_plot(result, ax=None):
    """The Pareto front of comfort against tyre-load ratio, baseline and recommendation.

    Parameters
    ----------
    result : TuneResult
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = _figure(ax, (6.0, 4.2))
    front = result.pareto
    ax.plot([p["tire_load_ratio"] for p in front], [p["weighted_acc_wk"] for p in front],
            "o-", color="C0", ms=4, label="Pareto front")
    base, rec = result.baseline, result.recommended
    ax.plot(base["tire_load_ratio"], base["weighted_acc_wk"], "s", color="C3", ms=8,
            label="baseline" + ("" if result.baseline_feasible else " (travel exceeded)"))
    ax.plot(rec["tire_load_ratio"], rec["weighted_acc_wk"], "*", color="C2", ms=14,
            label="recommended (knee)")
    ax.set_xlabel("tyre-load ratio max sigma_F / F_static [-]")
    ax.set_ylabel("ISO 2631 a_w (Wk) [m/s^2]")
    ax.set_title(f"setup of {result.model} ({', '.join(result.vary)}): road "
                 f"{result.road_class}, {result.speed:g} m/s", fontsize="medium", parse_math=False)
    ax.grid(True, lw=0.4)
    ax.legend(fontsize="small")
    return fig
