"""Figures of random-road ride results: output PSDs and sweep metrics (matplotlib)."""

import numpy as np

from motovert.errors import InputError

__all__ = ["psd_plot", "sweep_plot"]


def psd_plot(result, outputs=None, *, fig=None):
    """One-sided PSDs of the outputs of a spectral :class:`motovert.ride.RideResult`.

    Outputs with the same unit share a log-log axes; each line is labelled
    ``"<output> (RMS <value> <unit>)"``.

    Parameters
    ----------
    result : RideResult
        From ``method="spectral"`` (the Lyapunov method gives no PSD).
    outputs : list of str, optional
        Outputs to draw (default all, plus ``weighted_acc_wk`` on the acceleration axes).
    fig : matplotlib.figure.Figure, optional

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
    import matplotlib.pyplot as plt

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
    if fig is None:
        fig = plt.figure(figsize=(8, 2.4 * len(groups) + 0.8))
    else:
        fig.clear()
    axes = fig.subplots(len(groups), 1, sharex=True, squeeze=False)[:, 0]
    for ax, (unit, outs) in zip(axes, groups.items(), strict=True):
        for o in outs:
            rms = result.weighted_acc_wk if o == "weighted_acc_wk" else result.rms[o]
            ax.plot(result.freq_hz, result.psd[o], label=f"{o} (RMS {rms:.3g} {unit})")
        ax.set_xscale("log")
        ax.set_yscale("log")
        squared = f"({unit})^2" if "/" in unit else f"{unit}^2"
        ax.set_ylabel(f"PSD [{squared}/Hz]" if unit else "PSD [1/Hz]")
        ax.grid(True, which="both", lw=0.3)
        ax.legend(fontsize="small", loc="best")
    axes[-1].set_xlabel("frequency [Hz]")
    axes[0].set_title(f"{result.model}: ISO 8608 road {result.road_class or ''} "
                      f"(Gd(n0) = {result.gd_n0:.3g} m^3), V = {result.speed:g} m/s")
    fig.tight_layout()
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
    import matplotlib.pyplot as plt

    values, label = _metric(result, metric)
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 4))
    for j in range(result.gd_n0.size):
        name = result.road_classes[j]
        ax.plot(result.speeds, values[:, j],
                label=f"class {name}" if name else f"Gd(n0) {result.gd_n0[j]:.3g} m^3")
    ax.set_yscale("log" if np.all(values > 0) else "linear")
    ax.set_xlabel("speed V [m/s]")
    ax.set_ylabel(label)
    ax.set_title(f"{result.model}: {metric} over speed and road")
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize="small")
    return ax.figure
