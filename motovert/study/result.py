"""The result of a study: the samples, the metrics, their summaries and correlations."""

from dataclasses import dataclass

import numpy as np

from motovert.analysis._batch import FAILURES

__all__ = ["StudyResult", "SUMMARY_KEYS"]

#: Keys of each metric's summary (``p05`` is the 5th percentile, linear interpolation).
SUMMARY_KEYS = ("mean", "std", "p05", "p50", "p95", "min", "max")


@dataclass(frozen=True, eq=False)
class StudyResult:
    """Samples and metrics of a study.

    Attributes
    ----------
    model, params : str
        The model and the base parameter set.
    method : str
        ``"random"``, ``"lhs"`` or ``"sobol"``.
    seed : int
        The seed the samples were drawn from (a rerun with it gives the same result).
    vary : dict of str -> distribution
    inputs : dict of str -> ndarray (n,)
        The sampled values of each varied key [SI units].
    metrics : dict of str -> ndarray (n,)
        Each metric per sample (NaN for a failed sample, or one without that mode).
    failure : ndarray of int8 (n,)
        0 for a computed sample, else an index into :data:`FAILURES`.
    options : dict
        The metric groups, road class and speed.
    """

    model: str
    params: str
    method: str
    seed: int
    vary: dict
    inputs: dict
    metrics: dict
    failure: np.ndarray
    options: dict

    FAILURES = FAILURES

    @property
    def samples(self):
        """Number of samples n."""
        return int(self.failure.size)

    @property
    def failed(self):
        """Number of samples that could not be computed."""
        return int(np.count_nonzero(self.failure))

    def failures(self):
        """``{reason: count}`` of the failed samples."""
        codes, counts = np.unique(self.failure[self.failure > 0], return_counts=True)
        return {FAILURES[c]: int(k) for c, k in zip(codes, counts, strict=True)}

    def summary(self):
        """``{metric: {"mean", "std", "p05", "p50", "p95", "min", "max"}}`` over the finite
        values of each metric (``std`` with ddof = 1; NaN for a metric with no value)."""
        return {name: _summary(self.metrics[name]) for name in sorted(self.metrics)}

    def correlation(self):
        """Pearson correlation ``{metric: {input: r}}`` of each metric with each varied input,
        over the samples where the metric is finite (NaN if either is constant there)."""
        out = {}
        for name in sorted(self.metrics):
            y = self.metrics[name]
            ok = np.isfinite(y)
            out[name] = {k: _pearson(x, y, ok) for k, x in self.inputs.items()}
        return out

    def to_dict(self):
        """The JSON of ``motovert study --json``: samples, seed, failed and the summaries."""
        return {"samples": self.samples, "seed": self.seed, "failed": self.failed,
                "model": self.model, "params": self.params, "method": self.method,
                "vary": {k: str(d) for k, d in self.vary.items()},
                "failures": self.failures(), "metrics": _finite(self.summary()),
                "correlation": _finite(self.correlation()), **self.options}

    def table(self):
        """A readable text table of the summaries."""
        summary = self.summary()
        width = max([8, *(len(n) + 2 for n in summary)])
        head = f"{'metric':<{width}}" + "".join(f"{k:>12}" for k in SUMMARY_KEYS)
        lines = [f"study of {self.model} ({self.params}): {self.samples} samples "
                 f"({self.method}, seed {self.seed}), {self.failed} failed", head]
        for name, row in summary.items():
            lines.append(f"{name:<{width}}" + "".join(f"{row[k]:>12.5g}" for k in SUMMARY_KEYS))
        return "\n".join(lines)

    __str__ = table

    def plot(self, metrics=None, **kwargs):
        """Histograms of the metrics (a matplotlib Figure, :func:`study_histograms`)."""
        from motovert.plotting import study_histograms

        return study_histograms(self, metrics, **kwargs)

    def plot_scatter(self, metric, **kwargs):
        """One metric against each varied input (a Figure, :func:`study_scatter`)."""
        from motovert.plotting import study_scatter

        return study_scatter(self, metric, **kwargs)


def _finite(table):
    """Nested ``{name: {key: float}}`` with NaN as None (JSON has no NaN)."""
    return {name: {k: (v if np.isfinite(v) else None) for k, v in row.items()}
            for name, row in table.items()}


#: Samples per block of the centred sums: the summaries of a 10^7-sample study then hold a
#: few MB of temporaries besides one copy for the percentiles, not several 80 MB arrays.
_BLOCK = 1 << 18


def _finite_values(values):
    """``values`` without its NaN entries (itself, not a copy, when all are finite)."""
    ok = np.isfinite(values)
    return values if ok.all() else values[ok]


def _centred_dot(x, mx, y, my):
    """``sum((x - mx) (y - my))`` block by block (two-pass: means first, so no cancellation)."""
    total = 0.0
    for a in range(0, x.size, _BLOCK):
        total += float(np.dot(x[a:a + _BLOCK] - mx, y[a:a + _BLOCK] - my))
    return total


def _summary(values):
    v = _finite_values(values)
    if v.size == 0:
        return dict.fromkeys(SUMMARY_KEYS, float("nan"))
    p05, p50, p95 = np.percentile(v, [5, 50, 95])
    mean = float(v.mean())
    std = float(np.sqrt(_centred_dot(v, mean, v, mean) / (v.size - 1))) if v.size > 1 else 0.0
    return {"mean": mean, "std": std, "p05": float(p05), "p50": float(p50),
            "p95": float(p95), "min": float(v.min()), "max": float(v.max())}


def _pearson(x, y, ok):
    """Pearson r of ``x`` and ``y`` over the mask ``ok`` (views, no copies, when all is ok)."""
    if not ok.all():
        x, y = x[ok], y[ok]
    if x.size < 2:
        return float("nan")
    mx, my = float(x.mean()), float(y.mean())
    den = np.sqrt(_centred_dot(x, mx, x, mx) * _centred_dot(y, my, y, my))
    return float(_centred_dot(x, mx, y, my) / den) if den > 0 else float("nan")
