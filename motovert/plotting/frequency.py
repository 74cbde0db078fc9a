"""Bode plots of :class:`motovert.frequency.FrequencyResponse` results (matplotlib)."""

import numpy as np

from motovert.errors import InputError
from motovert.plotting._axes import frequency_log_axes, panel_axes

__all__ = ["bode_plot", "wrap_degrees"]


def _select(names, valid, kind):
    if names is None:
        return list(valid)
    names = [names] if isinstance(names, str) else list(names)
    unknown = [n for n in names if n not in valid]
    if unknown:
        raise InputError(f"unknown {kind}(s) {', '.join(map(repr, unknown))} to plot; valid: "
                         f"{', '.join(valid)}")
    return names


def _thin(n, max_points, keep=()):
    """Indices of at most about ``max_points`` of ``n`` samples, always keeping ``keep``."""
    if max_points is None or n <= max_points:
        return np.arange(n)
    idx = np.unique(np.r_[np.linspace(0, n - 1, max_points).round().astype(int), list(keep)])
    return idx


def wrap_degrees(phase_rad):
    """Phase [rad] as degrees wrapped into (-180, 180]."""
    deg = np.degrees(np.asarray(phase_rad, dtype=float))
    return -((-deg + 180.0) % 360.0 - 180.0)


def _break_wraps(f, deg):
    """Insert NaN where a wrapped phase jumps by more than 180 deg (no vertical lines)."""
    jumps = np.flatnonzero(np.abs(np.diff(deg)) > 180.0) + 1
    return np.insert(f, jumps, np.nan), np.insert(deg, jumps, np.nan)


def _legend(ax, handles, size):
    ax.legend(handles=handles, fontsize=size, loc="upper left", bbox_to_anchor=(1.01, 1.0),
              borderaxespad=0.0)


def bode_plot(result, outputs=None, inputs=None, *, phase=True, db=False, wrap_phase=True,
              max_points=None, ax=None, fig=None):
    """Bode plot of several outputs on one figure, frequency in Hz.

    Gains with the same unit (e.g. ``m / m`` for bounce and travel, ``N / m`` for tyre
    loads) share a magnitude axes; one phase axes [deg] follows at the bottom.  Each
    output has one colour and each input one line style, the same in every panel; each
    line is labelled ``"<output> / <input>"``.  Each name is keyed once: a magnitude
    panel's legend names its outputs (colours), the phase legend (or without phase the
    top panel's) the inputs (line styles).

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
    wrap_phase : bool
        Phase wrapped into (-180, 180] deg (default); else unwrapped along frequency.
    max_points : int, optional
        Draw at most about this many frequencies per line (evenly spaced on the grid,
        the peak of each gain always kept); default all.
    ax : sequence of matplotlib.axes.Axes, optional
        Axes to draw into, one per panel (the magnitude panels, one per unit of gain,
        then the phase panel); their figure keeps its layout.  A new Figure by default.
    fig : matplotlib.figure.Figure, optional
        Figure to draw into (cleared), instead of ``ax``.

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
    if result.complex.ndim != 3:
        raise InputError("bode_plot needs one parameter set, got a batch of shape "
                         f"{result.complex.shape[:-3]}")
    outputs = _select(outputs, result.output_labels, "output")
    inputs = _select(inputs, result.input_labels, "input")
    pairs_all = [(o, i) for o in outputs for i in inputs]
    # One colour per output, one line style per input: the same in every panel.
    styles = ("-", "--", ":", "-.")
    colour = {(o, i): f"C{k % 10}" for k, o in enumerate(outputs) for i in inputs}
    dash = {(o, i): styles[j % len(styles)] for o in outputs for j, i in enumerate(inputs)}
    groups = {}
    for o, i in pairs_all:
        groups.setdefault(result.unit(o, i), []).append((o, i))
    rows = len(groups) + (1 if phase else 0)
    height = 2.0 * rows + 0.9
    own_layout = ax is None
    if fig is not None:  # the older way of giving the figure: it is cleared and laid out
        fig.clear()
        ax = fig.subplots(rows, 1, sharex=True, squeeze=False)[:, 0]
    fig, axes = panel_axes(ax, rows, (9, height), sharex=True)
    axes = axes[:rows]
    if own_layout:
        fig.subplots_adjust(left=0.1, right=0.72, top=1 - 0.45 / height,
                            bottom=0.55 / height, hspace=0.12)
    from matplotlib.lines import Line2D

    input_key = [Line2D([], [], color="k", ls=dash[(outputs[0], i)], label=f"from {i}")
                 for i in inputs]
    f = result.freq_hz
    peaks = [int(np.argmax(np.abs(result.get(o, i)))) for o, i in pairs_all]
    idx = _thin(f.size, max_points, peaks)
    for ax, (unit, pairs) in zip(axes, groups.items(), strict=False):
        for o, i in pairs:
            mag = np.abs(result.get(o, i))[idx]
            ax.plot(f[idx], 20 * np.log10(np.maximum(mag, 1e-300)) if db else mag,
                    color=colour[(o, i)], ls=dash[(o, i)], label=f"{o} / {i}")
        frequency_log_axes(ax, log_y=not db)
        ax.set_ylabel(f"|H| [dB re 1 {unit}]" if db else f"|H| [{unit}]")
        # one entry per output (its colour), not per line: a legend entry costs about
        # as much to lay out as the rest of its panel's text
        handles = [Line2D([], [], color=colour[(o, inputs[0])], label=o)
                   for o in dict.fromkeys(o for o, _ in pairs)]
        if not phase and ax is axes[0]:
            handles += input_key
        _legend(ax, handles, "small")
    if phase:
        ax = axes[-1]
        for o, i in pairs_all:
            k, j = result.output_labels.index(o), result.input_labels.index(i)
            ph = result.phase[k, j][idx]
            x, y = (_break_wraps(f[idx], wrap_degrees(ph)) if wrap_phase
                    else (f[idx], np.degrees(ph)))
            ax.plot(x, y, color=colour[(o, i)], ls=dash[(o, i)], label=f"{o} / {i}")
        frequency_log_axes(ax, log_y=False)
        ax.set_ylabel("phase [deg]")
        if wrap_phase:
            ax.set_ylim(-185, 185)
            ax.set_yticks([-180, -90, 0, 90, 180])
        _legend(ax, input_key, "small")  # the outputs' colours are keyed above
    axes[-1].set_xlabel("frequency [Hz]")
    title = f"{result.model}" + (f" ({result.params})" if result.params else "")
    if result.speed is not None:
        title += f", single road at V = {result.speed:g} m/s"
    axes[0].set_title(title, parse_math=False)
    return fig
