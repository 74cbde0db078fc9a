"""Run a study: sample, compute the metrics chunk by chunk (here or on Dask), summarise.

The samples of every chunk are drawn from the seed alone (:mod:`motovert.study.sampling`)
and every metric of a sample is computed row by row (:func:`motovert.modal.modal_batch`,
:func:`motovert.analysis.ride_batch.ride_batch`), so the result does not depend on the
chunk size, on the order chunks finish in, or on where they run.  Chunks are written into
their place in the result arrays; the summaries are taken from the full arrays.

Locally the chunks run in this process with plain numpy (Dask is not imported).  Given a
``dask.distributed.Client``, each chunk is one task: its arguments are a few numbers and
names (a Latin hypercube chunk also carries its rows of the design), its result the
chunk's arrays.
"""

import sys

import numpy as np

from motovert._validate import check_choice, check_count
from motovert.errors import InputError, ParameterError
from motovert.study.distributions import check_vary
from motovert.study.result import StudyResult
from motovert.study.sampling import METHODS, check_seed, new_seed, uniform_chunk, uniform_design

__all__ = ["run_study", "METRIC_GROUPS", "MODE_FIELDS"]

#: Metric groups: modal (frequencies and damping of every named mode) and ride (RMS of the
#: outputs, the Wk-weighted comfort and the tyre-load ratios at one road and speed).
METRIC_GROUPS = ("modes", "ride")
#: Mode fields reported per mode, ``bounce.undamped_frequency_hz`` ...
MODE_FIELDS = ("undamped_frequency_hz", "natural_frequency_hz", "damped_frequency_hz",
               "damping_ratio")
#: Default chunk sizes: the modes of 20 000 sets take ~0.5 s; a ride chunk is smaller, as
#: each set's response is evaluated on ~4000 frequencies (a chunk is also a Dask task).
_CHUNK = {"modes": 20_000, "ride": 1_000}
#: Most samples a study takes: it keeps every sample's metrics (about 200 B: 24 floats),
#: so ten million are about 2 GB, the command line's default --max-memory; 10**12 samples
#: were drawn until the operating system killed the process.
MAX_SAMPLES = 10_000_000


def run_study(model, params=None, *, vary, samples, metrics=("modes",), method="random",
              seed=None, road_class="C", speed=20.0, outputs=None, chunk_size=None,
              client=None, progress=False):
    """Monte Carlo or design-of-experiments study of a model over parameter distributions.

    Parameters
    ----------
    model : VehicleModel or str
        A built-in model's name or a graph file (what Dask workers load by themselves), or a
        model object (a built-in one goes to the workers by its name; on Dask, any other
        needs its graph file path instead).
    params : optional
        The base parameter set: the values of the keys not varied.
    vary : mapping of str -> distribution or str
        The varied keys: :class:`~motovert.study.distributions.Normal`, ``Uniform``,
        ``LogNormal``, ``Values`` or their text form ``"normal:MEAN:STD"`` ... (SI units).
    samples : int
        Number of samples n, >= 1.
    metrics : sequence of {"modes", "ride"}
    method : {"random", "lhs", "sobol"}
        Monte Carlo, Latin hypercube or scrambled Sobol' sampling.
    seed : int, optional
        Seed in [0, 2^128); by default a fresh one, reported in the result.
    road_class : str
        ISO 8608 class of the ride metrics (default "C").
    speed : float
        Forward speed V [m/s] of the ride metrics (default 20).
    outputs : list of str, optional
        Outputs of the ride metrics (default all).
    chunk_size : int, optional
        Samples per chunk (and per Dask task); the result does not depend on it.
    client : dask.distributed.Client, optional
        Run the chunks on this cluster instead of here.
    progress : bool
        Show a tqdm progress bar on stderr.

    Returns
    -------
    StudyResult

    Raises
    ------
    ParameterError, InputError
        An unknown key, a bad distribution, metric, method, seed, road or speed: all before
        any sample is computed.

    Examples
    --------
    >>> from motovert.study import run_study
    >>> r = run_study("quarter_car", vary={"k_s": "normal:25000:2000"}, samples=64, seed=1)
    >>> sorted(r.summary())[:2]
    ['bounce.damped_frequency_hz', 'bounce.damping_ratio']
    """
    from motovert.models import as_model

    job = _check(as_model(model), model, params, vary, samples, metrics, method, seed,
                 road_class, speed, outputs)
    if client is not None and not isinstance(job["model"], str):
        raise InputError(f"model {job['model_name']!r} is an object that cannot be sent to Dask "
                         "workers (its compiled functions do not pickle): give a built-in "
                         "model's name or the model's graph file path")
    size = check_count(chunk_size if chunk_size is not None else min(
        _CHUNK[g] for g in job["metrics"]), "chunk_size", 1)
    n = job["samples"]
    design = uniform_design(method, n, len(job["keys"]), job["seed"])
    chunks = [(start, min(start + size, n)) for start in range(0, n, size)]
    tasks = [dict(job, start=a, stop=b, design=None if design is None else design[a:b])
             for a, b in chunks]
    store = _Store(n, job["keys"])
    bar = _progress(n, progress)
    try:
        results = _local(tasks) if client is None else _on_dask(client, tasks)
        for start, stop, part in results:
            store.put(start, stop, part)
            bar.update(stop - start)
    finally:
        bar.close()
    return StudyResult(job["model_name"], job["params_name"], method, job["seed"],
                       job["vary"], store.inputs, store.metrics, store.failure,
                       {"metric_groups": list(job["metrics"]), "road_class": road_class,
                        "speed": float(speed)})


def _check(model, given, params, vary, samples, metrics, method, seed, road_class, speed,
           outputs):
    """Everything checked before any work; the job description a chunk needs."""
    from motovert import road
    from motovert.models import MODELS

    vary = check_vary(model, vary)
    n = check_count(samples, "samples", 1)
    if n > MAX_SAMPLES:
        raise InputError(f"number of samples must be <= {MAX_SAMPLES} [-] (each keeps its "
                         f"metrics in memory, about 200 B), got {n}")
    metrics = _metric_groups(metrics)
    check_choice(method, "sampling method", METHODS)
    seed = new_seed() if seed is None else check_seed(seed)
    pset = model.params(params)
    _check_hardware(model, pset, vary)
    if "ride" in metrics:
        road.road_class(road_class)
        from motovert._validate import check_positive

        check_positive(speed, "V", "m/s", label="forward speed", error=InputError)
        from motovert.frequency import Plant

        # the road inputs and outputs are checked once, on the base set
        Plant(model, pset).require_roads()
        model.check_outputs(outputs)
    # a worker loads a built-in model (or a graph file) by name; other objects stay here
    ref = given if isinstance(given, str) else (model.name if model.name in MODELS
                                                and model is _builtin(model.name) else model)
    return {"model": ref, "model_name": model.name, "params": pset.to_dict(),
            "params_name": pset.name, "vary": vary, "keys": list(vary), "samples": n,
            "metrics": metrics, "method": method, "seed": seed, "road_class": road_class,
            "speed": float(speed), "outputs": outputs}


def _check_hardware(model, pset, vary):
    """Refuse to vary a key the set's hardware gives (a damper curve's c_sf): its samples
    replaced the curve's tangent, silently, so the study was not of the hardware."""
    replaced = pset.hardware.tangents() if pset.hardware else {}
    for key in vary:
        if key in replaced:
            spec = model.schema[key]
            raise ParameterError(
                f"{spec.description} {key} of {pset.name!r} is its suspension hardware's "
                f"tangent ({replaced[key]:.6g} [{spec.unit}], from its curves): varying it "
                "would replace the curve; vary it in a set without that curve")


def _builtin(name):
    from motovert.models import get_model

    return get_model(name)


def _metric_groups(metrics):
    if isinstance(metrics, str):
        metrics = [m.strip() for m in metrics.split(",")]
    try:
        metrics = list(metrics)
    except TypeError:
        raise InputError(f"metrics must be a list of {', '.join(METRIC_GROUPS)}, got "
                         f"{metrics!r:.60}") from None
    if not metrics:
        raise InputError(f"no metrics selected; valid: {', '.join(METRIC_GROUPS)}")
    for m in metrics:
        check_choice(m, "metric group", METRIC_GROUPS)
    return list(dict.fromkeys(metrics))


def run_chunk(task):
    """Samples and metrics of one chunk: ``(start, stop, (inputs, metrics, failure))``.

    A pure function of ``task`` (the job and the chunk's bounds): what a Dask worker runs.
    """
    from motovert.models import as_model

    model = as_model(task["model"])
    start, stop, keys = task["start"], task["stop"], task["keys"]
    if task["method"] == "lhs":  # the task carries its own rows of the design
        u = uniform_chunk("lhs", len(keys), task["seed"], 0, stop - start, task["design"])
    else:
        u = uniform_chunk(task["method"], len(keys), task["seed"], start, stop)
    inputs = {k: task["vary"][k].ppf(u[:, j]) for j, k in enumerate(keys)}
    out, failure = {}, np.zeros(stop - start, np.int8)
    if "modes" in task["metrics"]:
        from motovert.analysis.modal_batch import modal_batch

        b = modal_batch(model, task["params"], samples=inputs)  # its own cache-sized chunks
        for field in MODE_FIELDS:
            out.update({f"{name}.{field}": v for name, v in b.by_name(field).items()})
        failure = np.where(failure == 0, b.failure, failure)
    if "ride" in task["metrics"]:
        from motovert.analysis.ride_batch import ride_batch

        r = ride_batch(model, task["params"], samples=inputs, road_classes=task["road_class"],
                       speeds=task["speed"], outputs=task["outputs"], chunk_size=stop - start)
        out.update({f"rms.{o}": v[:, 0, 0] for o, v in r.rms.items()})
        for name in ("weighted_acc_wk", "weighted_acc_we"):
            if getattr(r, name) is not None:
                out[name] = getattr(r, name)[:, 0, 0]
        out.update({f"tire_load_ratio.{w}": v[:, 0, 0] for w, v in r.tire_load_ratio.items()})
        failure = np.where(failure == 0, r.failure, failure)
    return start, stop, (inputs, out, failure)


def _local(tasks):
    for task in tasks:
        yield run_chunk(task)


def _on_dask(client, tasks):
    """Each chunk as one task on ``client``; results as they complete (put in place)."""
    from distributed import as_completed

    futures = client.map(run_chunk, tasks, pure=False)
    for future in as_completed(futures):
        yield future.result()


class _Store:
    """The result arrays, filled chunk by chunk (a metric first seen late is NaN before)."""

    def __init__(self, n, keys):
        self.n = n
        self.inputs = {k: np.full(n, np.nan) for k in keys}
        self.metrics = {}
        self.failure = np.zeros(n, np.int8)

    def put(self, start, stop, part):
        inputs, metrics, failure = part
        for k, v in inputs.items():
            self.inputs[k][start:stop] = v
        for name, v in metrics.items():
            if name not in self.metrics:
                self.metrics[name] = np.full(self.n, np.nan)
            self.metrics[name][start:stop] = v
        self.failure[start:stop] = failure


class _NoBar:
    def update(self, k):
        pass

    def close(self):
        pass


def _progress(n, show):
    if not show:
        return _NoBar()
    from tqdm import tqdm

    return tqdm(total=n, unit="sample", file=sys.stderr, desc="study", dynamic_ncols=True)
