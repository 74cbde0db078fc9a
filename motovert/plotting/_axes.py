"""Shared axis styling of the frequency plots: light, readable, quick to draw."""

import math

__all__ = ["frequency_log_axes", "log_label", "plain_text"]

_SUPERSCRIPT = str.maketrans("-0123456789", "\u207b\u2070\u00b9\u00b2\u00b3\u2074\u2075"
                             "\u2076\u2077\u2078\u2079")


def plain_text(fig):
    """Draw every text of ``fig`` as plain text, never as mathtext; return ``fig``.

    motovert writes no mathtext (see :func:`log_label`), but its titles and labels hold
    the user's names: a parameter file ``a$x^$.toml`` (a legal file name) made matplotlib
    parse ``$x^$`` as maths and stop the drawing with a ValueError.  Called on a figure
    just before it is drawn.
    """
    from matplotlib.text import Text

    for text in fig.findobj(Text):
        text.set_parse_math(False)
    return fig


def log_label(value, _pos=None):
    """A decade of a log axis as plain text: ``0.01`` ... ``1000``, else ``10⁻⁵``, ``10⁶``.

    Plain text with Unicode superscripts, not mathtext (``$10^{-5}$``): laying out
    mathtext for every log tick label was about a quarter of a report figure's time.
    Values between decades get no label (they are minor ticks).
    """
    if not value > 0 or not math.isfinite(value):
        return ""
    exponent = math.log10(value)
    if abs(exponent - round(exponent)) > 1e-9:
        return ""
    exponent = round(exponent)
    if -2 <= exponent <= 3:
        return f"{10.0 ** exponent:g}"
    return "10" + str(exponent).translate(_SUPERSCRIPT)


#: Decades [Hz] the minor grid of :func:`frequency_log_axes` covers (clipped to the view).
MINOR_GRID_DECADES = range(-6, 7)


def frequency_log_axes(ax, log_y=True):
    """Log frequency axis labelled 0.1, 1, 10 ... [Hz], a light grid at 2 and 5 per decade.

    A log axis with all eight minor ticks per decade (and their labels on short
    ranges) is what made the report slow to draw.  Two grid lines per decade are enough
    to read a frequency; they are one line collection (from 1e-6 to 1e6 Hz, clipped to
    the view and left out of autoscaling), not minor ticks, each of which matplotlib
    draws as five artists.  The y axis keeps its decades only, labelled by
    :func:`log_label`.
    """
    import matplotlib.ticker as mt
    from matplotlib.collections import LineCollection

    ax.set_xscale("log")
    ax.xaxis.set_major_formatter(mt.FuncFormatter(log_label))
    ax.xaxis.set_minor_locator(mt.NullLocator())
    if log_y:
        ax.set_yscale("log")
        ax.yaxis.set_major_formatter(mt.FuncFormatter(log_label))
        ax.yaxis.set_minor_locator(mt.NullLocator())
    ax.grid(True, which="major", lw=0.4)
    minor = [m * 10.0 ** d for d in MINOR_GRID_DECADES for m in (2.0, 5.0)]
    grid = LineCollection([[(x, 0.0), (x, 1.0)] for x in minor], colors="0.85",
                          linewidths=0.2, transform=ax.get_xaxis_transform(), zorder=0.5)
    ax.add_collection(grid, autolim=False)


def panel_axes(ax, count, figsize, *, sharex=False, cols=1):
    """The Axes of a figure of ``count`` panels: new ones, or those the caller gives.

    Parameters
    ----------
    ax : matplotlib.axes.Axes, sequence of Axes or None
        None: a new Figure of ``figsize`` with ``count`` panels in ``cols`` columns
        (``sharex``: one shared x axis).  Otherwise at least ``count`` Axes to draw
        into (a single Axes when ``count`` is 1); their figure keeps its own layout.
    count : int
    figsize : (float, float)
        Inches, for a new Figure.

    Returns
    -------
    (matplotlib.figure.Figure, list of Axes)
        The figure and the Axes (``count`` of them first; any further given or grid
        Axes after).  The caller lays out a new figure (``ax`` None) itself.

    Raises
    ------
    InputError
        If fewer than ``count`` Axes are given, or they are on different figures.
    """
    import numpy as np

    from motovert.errors import InputError

    if ax is None:
        import matplotlib.pyplot as plt

        fig = plt.figure(figsize=figsize)
        rows = max(math.ceil(count / cols), 1)
        grid = fig.subplots(rows, cols, sharex=sharex, squeeze=False)
        return fig, list(np.ravel(grid))
    axes = [ax] if hasattr(ax, "figure") and not isinstance(ax, (list, tuple, np.ndarray)) \
        else list(np.ravel(np.asarray(ax, dtype=object)))
    if len(axes) < count:
        raise InputError(f"ax: this figure draws {count} panel(s) and needs that many Axes, "
                         f"got {len(axes)}")
    figures = {id(a.figure) for a in axes}
    if len(figures) != 1:
        raise InputError("ax: the Axes given must all belong to one Figure")
    return axes[0].figure, axes
