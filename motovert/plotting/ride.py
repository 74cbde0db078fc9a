"""Figures of random-road ride results: output PSDs and sweep metrics (matplotlib)."""

import numpy as np

from motovert.errors import InputError
from motovert.plotting._axes import frequency_log_axes, log_label, panel_axes

__all__ = ["psd_plot", "sweep_plot"]


def psd_plot(result, outputs=None, *, band_hz=None, road=False, weighting=False,
             max_points=None, ax=None, fig=None):
    """One-sided PSDs of the outputs of a spectral :class:`motovert.ride.RideResult`.

    Outputs with the same unit share a log-log axes; each line is labelled
    ``"<output> (RMS <value> <unit>)"``.

    Parameters
    ----------
    result : RideResult
        From ``method="spectral"`` (the Lyapunov method gives no PSD).
    outputs : list of str, optional
        Outputs to draw (default all, plus ``weighted_acc_wk`` on the acceleration axes).
    band_hz : (float, float), optional
        Frequencies drawn [Hz] (default the whole grid; about (0.1, 100) is where ride
        matters).
    road : bool
        Overlay the road elevation PSD ``Gd(n) / V`` [m^2/Hz] on the axes in m.
    weighting : bool
        Overlay the ISO 2631-1 Wk magnitude [-] on a right-hand axis of the
        acceleration panel (m/s^2).
    max_points : int, optional
        Draw at most about this many frequencies per line (default all).
    ax : sequence of matplotlib.axes.Axes, optional
        Axes to draw into, one per unit of the outputs (their figure keeps its layout);
        a new Figure by default.
    fig : matplotlib.figure.Figure, optional
        Figure to draw into (cleared), instead of ``ax``.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> from motovert.ride import ride_response
    >>> from motovert.plotting.ride import psd_plot
    >>> fig = psd_plot(ride_response("quarter_car"), outputs=["acc_s", "travel"])
    >>> len(fig.axes)
    2
    """
    from motovert.comfort import weighting_magnitude
    from motovert.road import temporal_psd

    if not result.psd:
        raise InputError(f"no PSD to plot: the {result.method} method gives variances only; "
                         "use method='spectral'")
    names = list(result.psd) if outputs is None else (
        [outputs] if isinstance(outputs, str) else list(outputs))
    unknown = [n for n in names if n not in result.psd]
    if unknown:
        raise InputError(f"unknown output(s) {', '.join(map(repr, unknown))} to plot; valid: "
                         f"{', '.join(result.psd)}")
    groups = {}
    for o in names:
        unit = "m/s^2" if o == "weighted_acc_wk" else result.units.get(o, "")
        groups.setdefault(unit, []).append(o)
    height = 2.2 * len(groups) + 0.9
    own_layout = ax is None
    if fig is not None:  # the older way of giving the figure: it is cleared and laid out
        fig.clear()
        ax = fig.subplots(len(groups), 1, sharex=True, squeeze=False)[:, 0]
    fig, axes = panel_axes(ax, len(groups), (10, height), sharex=True)
    axes = axes[:len(groups)]
    if own_layout:
        fig.subplots_adjust(left=0.09, right=0.6 if weighting else 0.66,
                            top=1 - 0.45 / height, bottom=0.55 / height, hspace=0.12)
    f = result.freq_hz
    keep = np.ones(f.size, bool) if band_hz is None else (f >= band_hz[0]) & (f <= band_hz[1])
    sel = np.flatnonzero(keep)
    sel = sel[np.unique(np.linspace(0, sel.size - 1, max_points).round().astype(int))] \
        if max_points is not None and sel.size > max_points else sel
    fs = f[sel]
    for ax, (unit, outs) in zip(axes, groups.items(), strict=True):
        for o in outs:
            rms = result.weighted_acc_wk if o == "weighted_acc_wk" else result.rms[o]
            ax.plot(fs, result.psd[o][sel], label=f"{o} (RMS {rms:.3g} {unit})")
        if road and unit == "m":
            ax.plot(fs, temporal_psd(fs, result.speed, result.gd_n0, result.waviness),
                    color="k", ls=":", label=f"road ISO 8608 {result.road_class or ''}")
        frequency_log_axes(ax)
        squared = f"({unit})^2" if "/" in unit else f"{unit}^2"
        ax.set_ylabel(f"PSD [{squared}/Hz]" if unit else "PSD [1/Hz]")
        handles, labels = ax.get_legend_handles_labels()
        if weighting and unit == "m/s^2":
            twin = ax.twinx()
            twin.plot(fs, weighting_magnitude("Wk", fs), color="0.35", ls="--", lw=1.0,
                      label="ISO 2631 Wk weighting (right axis)")
            twin.set_ylabel("|Wk| [-]")
            twin.set_ylim(0.0, 1.25)
            h2, l2 = twin.get_legend_handles_labels()
            handles, labels = handles + h2, labels + l2
        ax.legend(handles, labels, fontsize="small", loc="upper left",
                  bbox_to_anchor=(1.12 if weighting else 1.01, 1.0), borderaxespad=0.0)
    if band_hz is not None:
        axes[-1].set_xlim(*band_hz)
    axes[-1].set_xlabel("frequency [Hz]")
    axes[0].set_title(f"{result.model}: ISO 8608 road {result.road_class or ''} "
                      f"(Gd(n0) = {result.gd_n0:.3g} m^3), V = {result.speed:g} m/s",
                      parse_math=False)
    return fig


def _metric(result, metric):
    if metric == "weighted_acc_wk":
        if result.weighted_acc_wk is None:
            raise InputError("the sweep has no weighted_acc_wk (no body acceleration output)")
        return result.weighted_acc_wk, "a_w (Wk) [m/s^2]"
    if metric in result.rms:
        return result.rms[metric], f"RMS {metric} [{result.units.get(metric, '')}]"
    for prefix, table, unit in (("tire_load_ratio_", result.tire_load_ratio, "-"),
                                ("lift_off_probability_", result.lift_off_probability, "-")):
        if metric.startswith(prefix) and metric[len(prefix):] in table:
            return table[metric[len(prefix):]], f"{metric} [{unit}]"
    valid = (["weighted_acc_wk"] + list(result.rms)
             + [f"tire_load_ratio_{k}" for k in result.tire_load_ratio]
             + [f"lift_off_probability_{k}" for k in result.lift_off_probability])
    raise InputError(f"unknown sweep metric {metric!r}; valid: {', '.join(valid)}")


def sweep_plot(result, metric="weighted_acc_wk", *, ax=None):
    """A metric of a :class:`motovert.ride.SweepResult` against speed, one line per road.

    Parameters
    ----------
    result : SweepResult
    metric : str
        ``"weighted_acc_wk"``, an output name (its RMS), ``"tire_load_ratio_<wheel>"`` or
        ``"lift_off_probability_<wheel>"``.
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> from motovert.ride import ride_sweep
    >>> from motovert.plotting.ride import sweep_plot
    >>> fig = sweep_plot(ride_sweep("quarter_car", speeds=[10.0, 20.0], road_classes="AB"))
    >>> [line.get_label() for line in fig.axes[0].lines]
    ['class A', 'class B']
    """
    values, label = _metric(result, metric)
    fig, (ax, *_) = panel_axes(ax, 1, (7, 4))
    for j in range(result.gd_n0.size):
        name = result.road_classes[j]
        ax.plot(result.speeds, values[:, j],
                label=f"class {name}" if name else f"Gd(n0) {result.gd_n0[j]:.3g} m^3")
    if np.all(values > 0):
        import matplotlib.ticker as mt

        ax.set_yscale("log")
        ax.yaxis.set_major_formatter(mt.FuncFormatter(log_label))  # plain text, no mathtext
    ax.set_xlabel("speed V [m/s]")
    ax.set_ylabel(label)
    ax.set_title(f"{result.model}: {metric} over speed and road", parse_math=False)
    ax.grid(True, which="major", lw=0.4)
    ax.legend(fontsize="small")
    return fig
