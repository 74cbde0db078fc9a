"""Bode plots of :class:`motovert.frequency.FrequencyResponse` results (matplotlib)."""

import numpy as np

from motovert.errors import InputError

__all__ = ["bode_plot"]


def _select(names, valid, kind):
    if names is None:
        return list(valid)
    names = [names] if isinstance(names, str) else list(names)
    unknown = [n for n in names if n not in valid]
    if unknown:
        raise InputError(f"unknown {kind}(s) {', '.join(map(repr, unknown))} to plot; valid: "
                         f"{', '.join(valid)}")
    return names


def bode_plot(result, outputs=None, inputs=None, *, phase=True, db=False, fig=None):
    """Bode plot of several outputs on one figure, frequency in Hz.

    Gains with the same unit (e.g. ``m / m`` for bounce and travel, ``N / m`` for tyre
    loads) share a magnitude axes; one phase axes [deg] follows at the bottom.  Each line
    is labelled ``"<output> / <input>"``.

    Parameters
    ----------
    result : FrequencyResponse
        One parameter set (no batch dimensions).
    outputs, inputs : list of str, optional
        What to draw (default: everything in ``result``).
    phase : bool
        Draw the phase axes (default True).
    db : bool
        Magnitude in dB (``20 log10 abs(H)``) instead of a log-scaled ``abs(H)``.
    fig : matplotlib.figure.Figure, optional
        Figure to draw into (cleared); a new one by default.

    Returns
    -------
    matplotlib.figure.Figure
        Its axes: the magnitude axes (top to bottom), then the phase axes.

    Examples
    --------
    >>> from motovert.frequency import transmissibility
    >>> from motovert.plotting.frequency import bode_plot
    >>> fig = bode_plot(transmissibility("quarter_car", freq_hz=[1.0, 2.0, 4.0]))
    >>> [ax.get_ylabel() for ax in fig.axes][-1]
    'phase [deg]'
    """
    import matplotlib.pyplot as plt

    if result.complex.ndim != 3:
        raise InputError("bode_plot needs one parameter set, got a batch of shape "
                         f"{result.complex.shape[:-3]}")
    outputs = _select(outputs, result.output_labels, "output")
    inputs = _select(inputs, result.input_labels, "input")
    groups = {}
    for o in outputs:
        for i in inputs:
            groups.setdefault(result.unit(o, i), []).append((o, i))
    rows = len(groups) + (1 if phase else 0)
    if fig is None:
        fig = plt.figure(figsize=(8, 2.2 * rows + 0.8))
    else:
        fig.clear()
    axes = fig.subplots(rows, 1, sharex=True, squeeze=False)[:, 0]
    f = result.freq_hz
    for ax, (unit, pairs) in zip(axes, groups.items(), strict=False):
        for o, i in pairs:
            mag = np.abs(result.get(o, i))
            ax.plot(f, 20 * np.log10(np.maximum(mag, 1e-300)) if db else mag,
                    label=f"{o} / {i}")
        ax.set_xscale("log")
        if not db:
            ax.set_yscale("log")
        ax.set_ylabel(f"|H| [dB re 1 {unit}]" if db else f"|H| [{unit}]")
        ax.grid(True, which="both", lw=0.3)
        ax.legend(fontsize="small", loc="best")
    if phase:
        ax = axes[-1]
        for o in outputs:
            for i in inputs:
                k, j = result.output_labels.index(o), result.input_labels.index(i)
                ax.plot(f, np.degrees(result.phase[k, j]), label=f"{o} / {i}")
        ax.set_xscale("log")
        ax.set_ylabel("phase [deg]")
        ax.grid(True, which="both", lw=0.3)
    axes[-1].set_xlabel("frequency [Hz]")
    title = f"{result.model}" + (f" ({result.params})" if result.params else "")
    if result.speed is not None:
        title += f", single road at V = {result.speed:g} m/s"
    axes[0].set_title(title)
    fig.tight_layout()
    return fig
