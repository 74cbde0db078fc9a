"""Figures of a design study: histograms of the metrics, scatter of a metric against inputs."""

import math

import numpy as np

from motovert.errors import InputError

__all__ = ["study_histograms", "study_scatter"]

#: Largest number of points a scatter draws (a random, seeded subset beyond): a million
#: markers add nothing to the eye and take seconds to render.
MAX_SCATTER_POINTS = 20_000


def _reasons(result):
    return ", ".join(f"{k}: {n}" for k, n in result.failures().items()) or "none"


def _metric_names(result, metrics):
    names = sorted(result.metrics) if metrics is None else (
        [metrics] if isinstance(metrics, str) else list(metrics))
    unknown = [m for m in names if m not in result.metrics]
    if unknown or not names:
        raise InputError(f"unknown metric(s) {', '.join(map(repr, unknown))} to plot; valid: "
                         f"{', '.join(sorted(result.metrics))}" if unknown else
                         f"no metrics to plot: {result.failed} of the {result.samples} "
                         f"samples failed ({_reasons(result)})")
    return names


def study_histograms(result, metrics=None, *, bins=40, fig=None):
    """Histograms of a study's metrics, one panel each, with the 5/50/95 % percentiles.

    Parameters
    ----------
    result : StudyResult
    metrics : str or list of str, optional
        Metric names (default all).
    bins : int
    fig : matplotlib.figure.Figure, optional

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> from motovert.study import run_study
    >>> r = run_study("quarter_car", vary={"k_s": "normal:25000:2000"}, samples=64, seed=1)
    >>> len(study_histograms(r, ["bounce.undamped_frequency_hz"]).axes)
    1
    """
    import matplotlib.pyplot as plt

    names = _metric_names(result, metrics)
    cols = min(3, len(names))
    rows = math.ceil(len(names) / cols)
    # fixed margins: a constrained layout of many panels costs seconds to draw
    fig = fig or plt.figure(figsize=(4.0 * cols, 2.8 * rows))
    fig.subplots_adjust(left=0.08, right=0.98, bottom=0.08, top=1 - 0.35 / rows, hspace=0.5,
                        wspace=0.3)
    summary = result.summary()
    for k, name in enumerate(names):
        ax = fig.add_subplot(rows, cols, k + 1)
        v = result.metrics[name]
        v = v[np.isfinite(v)]
        if v.size:
            ax.hist(v, bins=bins, color="C0", alpha=0.8)
            for p, style in (("p05", ":"), ("p50", "-"), ("p95", ":")):
                ax.axvline(summary[name][p], color="k", lw=0.8, ls=style)
        ax.set_title(name, fontsize=9)
        ax.set_ylabel("samples")
    fig.suptitle(f"{result.model}: {result.samples} samples ({result.method}), "
                 f"{result.failed} failed", fontsize=10, parse_math=False)
    return fig


def study_scatter(result, metric, *, inputs=None, fig=None):
    """One metric against each varied input, with each input's correlation r in the title.

    Parameters
    ----------
    result : StudyResult
    metric : str
    inputs : list of str, optional
        Varied keys (default all).
    fig : matplotlib.figure.Figure, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    (metric,) = _metric_names(result, [metric])
    keys = list(result.inputs) if inputs is None else list(inputs)
    unknown = [k for k in keys if k not in result.inputs]
    if unknown or not keys:
        raise InputError(f"unknown input(s) {', '.join(map(repr, unknown))}; varied: "
                         f"{', '.join(result.inputs)}")
    y = result.metrics[metric]
    rows = np.flatnonzero(np.isfinite(y))
    if rows.size > MAX_SCATTER_POINTS:
        rows = np.sort(np.random.default_rng(0).choice(rows, MAX_SCATTER_POINTS, replace=False))
    corr = result.correlation()[metric]
    fig = fig or plt.figure(figsize=(3.6 * len(keys), 3.0), layout="constrained")
    for k, key in enumerate(keys):
        ax = fig.add_subplot(1, len(keys), k + 1)
        ax.plot(result.inputs[key][rows], y[rows], ".", ms=2, alpha=0.5)
        ax.set_xlabel(key)
        ax.set_title(f"r = {corr[key]:.3f}", fontsize=9)
        if k == 0:
            ax.set_ylabel(metric)
    return fig
