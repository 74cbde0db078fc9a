"""Mode-shape figure."""

import numpy as np

__all__ = ["mode_shape_plot"]


def mode_shape_plot(result, ax=None):
    """Grouped bars of each mode's shape (largest component +1).

    Parameters
    ----------
    result : ModalResult
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.axes.Axes
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(7, 3.5))
    coords = result.coordinates
    width = 0.8 / max(len(result.modes), 1)
    x = np.arange(len(coords))
    for i, mode in enumerate(result.modes):
        ax.bar(x + (i - (len(result.modes) - 1) / 2) * width, [mode.shape[c] for c in coords],
               width, label=f"{mode.name} {mode.natural_frequency_hz:.2f} Hz")
    ax.set_xticks(x, coords)
    ax.axhline(0, color="k", lw=0.5)
    ax.set_ylabel("normalised shape [-]")
    ax.set_title(f"mode shapes: {result.model} ({result.params})")
    ax.legend(fontsize="small")
    return ax
