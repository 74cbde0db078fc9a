"""Figures of an active-suspension comparison (passive against active)."""

import numpy as np

from motovert.plotting._axes import frequency_log_axes, panel_axes

__all__ = ["comparison_plot", "transmissibility_plot", "rms_plot", "bump_plot", "pole_plot"]

_PASSIVE = {"color": "0.4", "ls": "--", "label": "passive"}
_ACTIVE = {"color": "C0", "ls": "-", "label": "active"}


def _axes(ax, figsize=(6, 3.5)):
    return panel_axes(ax, 1, figsize)[1][0]


def transmissibility_plot(result, output="acc_s", ax=None):
    """Gain ``abs(H)`` from the road to ``output``, passive and active (log axes).

    ``ax``: the Axes to draw into (default a new Figure's); returns its Figure.
    """
    ax = _axes(ax)
    if result.passive_tr is None:
        ax.set_title(f"{output}: not analysed")
        return ax.figure
    f = result.passive_tr.freq_hz
    inp = result.passive_tr.input_labels[0]
    ax.loglog(f, np.abs(result.passive_tr.get(output, inp)), **_PASSIVE)
    ax.loglog(f, np.abs(result.active_tr.get(output, inp)), **_ACTIVE)
    frequency_log_axes(ax)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel(f"|{output} / {inp}| [{result.passive_tr.unit(output, inp)}]")
    ax.set_title(f"transmissibility: {output}")
    ax.legend(fontsize="small")
    return ax.figure


def rms_plot(result, ax=None):
    """Ride RMS of the active vehicle relative to the passive one (bars, passive = 1).

    ``ax``: the Axes to draw into (default a new Figure's); returns its Figure.
    """
    ax = _axes(ax)
    p, a = result.rms("passive"), result.rms("active")
    if p is None or a is None:
        ax.set_title("ride RMS: not analysed")
        return ax.figure
    keys = [k for k in result.ride_outputs() if p[k] > 0]
    ratios = [a[k] / p[k] for k in keys]
    ax.bar(np.arange(len(keys)), ratios, color="C0")
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set_xticks(np.arange(len(keys)), keys, rotation=45, ha="right", fontsize="small")
    ax.set_ylabel("active / passive RMS [-]")
    ax.set_title(f"ride RMS on ISO class {result.road.get('road_class')}, "
                 f"{result.road.get('speed_m_s'):g} m/s")
    return ax.figure


def bump_plot(result, output="acc_s", ax=None):
    """Bump response of ``output``, passive and active, against time.

    ``ax``: the Axes to draw into (default a new Figure's); returns its Figure.
    """
    ax = _axes(ax)
    if result.bump is None:
        ax.set_title("bump: not simulated")
        return ax.figure
    t = result.bump["t"]
    ax.plot(t, result.bump["passive"][output], **_PASSIVE)
    ax.plot(t, result.bump["active"][output], **_ACTIVE)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(output)
    ax.set_title(f"cosine bump: {output}")
    ax.legend(fontsize="small")
    return ax.figure


def pole_plot(result, ax=None):
    """Closed-loop poles in the complex plane [rad/s].

    ``ax``: the Axes to draw into (default a new Figure's); returns its Figure.
    """
    ax = _axes(ax, (4, 4))
    from motovert.plotting.modal import s_plane_grid

    p = np.asarray(result.closed_loop_poles)
    if p.size and np.all(p.real < 0):
        s_plane_grid(ax, p)
    ax.plot(p.real, p.imag, "x", color="C3", label="closed loop")
    ax.axvline(0, color="k", lw=0.6)
    ax.set_xlabel("Re [rad/s]")
    ax.set_ylabel("Im [rad/s]")
    ax.set_title("closed-loop poles" + (" (UNSTABLE)" if result.stable is False else ""))
    return ax.figure


def _available(result, output):
    """``output`` if the comparison has it, else the first output it does have."""
    tr = result.passive_tr
    if tr is None or output in tr.output_labels:
        return output
    return tr.output_labels[0]


def comparison_plot(result, output="acc_s", fig=None, *, ax=None):
    """Four panels: transmissibility, RMS ratios, bump response, closed-loop poles.

    Parameters
    ----------
    result : ComparisonResult
    output : str
        Output shown in the transmissibility and bump panels (if the comparison lacks
    it, e.g. the half car's accelerations, its first output).
    fig : matplotlib.figure.Figure, optional
        Figure to draw into (laid out here); a new one by default.
    ax : sequence of 4 matplotlib.axes.Axes, optional
        Axes to draw the four panels into (their figure keeps its layout), instead
        of ``fig``.

    Returns
    -------
    matplotlib.figure.Figure
    """
    own_layout = ax is None
    if fig is not None:
        ax = fig.subplots(2, 2)
    fig, axes = panel_axes(ax, 4, (11, 7.5), cols=2)
    output = _available(result, output)
    transmissibility_plot(result, output, ax=axes[0])
    rms_plot(result, ax=axes[1])
    bump_plot(result, output, ax=axes[2])
    pole_plot(result, ax=axes[3])
    if not own_layout:
        return fig
    fig.suptitle(f"{result.controller} on {result.model} ({result.params})", parse_math=False)
    # Fixed margins: tight_layout would draw every log axis once more (slow, see the report).
    fig.subplots_adjust(left=0.08, right=0.97, top=0.92, bottom=0.14, wspace=0.28, hspace=0.5)
    return fig
