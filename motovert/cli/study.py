"""``motovert study``: Monte Carlo / design-of-experiments study over parameter distributions."""

import os

from motovert._defaults import DEFAULT_SPEED_M_S
from motovert.cli.common import (
    add_json,
    add_limits,
    add_model_options,
    add_out,
    check_budget,
    check_output,
    check_params,
    emit_with_figure,
    number,
    with_tangent_note,
)

__all__ = ["register", "SECONDS_PER_SAMPLE", "BYTES_PER_METRIC"]

#: Time [s] per sample and metric group on one core (modes: stacked eigenproblems; ride: a
#: response on ~4000 frequencies), for the --max-time estimate of a local run.
SECONDS_PER_SAMPLE = {"modes": 2e-4, "ride": 2e-2}
#: Memory [B] per sample of the stored results: ~20 metrics and inputs of 8 bytes.
BYTES_PER_METRIC = 8.0 * 24
#: Memory [B] of one --workers process: ~100 MiB measured for Python with numpy, scipy,
#: sympy, distributed and a built model, plus its compiled functions and Dask buffers.
BYTES_PER_WORKER = 150.0 * 2**20


def register(sub):
    p = sub.add_parser(
        "study", help="Monte Carlo / DOE study of modes and ride over parameter distributions",
        description="Sample the parameters given by --vary (normal:MEAN:STD, "
        "uniform:LO:HI, lognormal:MEDIAN:SIGMA_LN, values:V1,V2,...; SI units), compute the "
        "modes and/or the ride metrics of every sample, print the summaries (mean, std, "
        "5/50/95 % percentiles, min, max) and the correlation of each input with each "
        "metric. Reproducible from --seed whatever the chunking or workers.")
    add_model_options(p)
    p.add_argument("--samples", required=True, metavar="N",
                   type=number("number of samples", "-", kind=int, low=1),
                   help="number of samples")
    p.add_argument("--vary", action="append", required=True, metavar="KEY=DIST:ARGS",
                   help="a varied parameter and its distribution, e.g. "
                        "k_sf=normal:20000:1500 (repeat for more)")
    p.add_argument("--metrics", default="modes", metavar="modes,ride",
                   help="metric groups, comma separated (default modes)")
    p.add_argument("--method", default="random", metavar="random|lhs|sobol",
                   help="Monte Carlo (default), Latin hypercube or Sobol' sampling")
    p.add_argument("--road-class", default=None, metavar="A..H",
                   help="ISO 8608 road class of the ride metrics (default C)")
    p.add_argument("--speed", type=number("forward speed V", "m/s", low=0, low_open=True),
                   default=None, metavar="V",
                   help=f"forward speed of the ride metrics [m/s] (default "
                        f"{DEFAULT_SPEED_M_S:g})")
    p.add_argument("--seed", type=number("seed", "-", kind=int, low=0, high=2**128 - 1),
                   default=None,
                   metavar="S", help="seed of the samples (default: a fresh one, printed)")
    p.add_argument("--chunk-size", type=number("chunk size", "samples", kind=int, low=1),
                   default=None, metavar="N",
                   help="samples per chunk and per Dask task (does not change the result)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=number("number of workers", "-", kind=int, low=1),
                       default=None, metavar="N",
                       help="run on a local Dask cluster of N processes (motovert[distributed])")
    where.add_argument("--scheduler", default=None, metavar="ADDRESS",
                       help="run on the Dask cluster at ADDRESS (e.g. tcp://host:8786)")
    add_out(p, "the histograms of the metrics")
    add_limits(p)
    add_json(p)
    p.set_defaults(run=run)


def _groups(text):
    from motovert._validate import check_choice
    from motovert.errors import InputError
    from motovert.study.run import METRIC_GROUPS

    groups = [g.strip() for g in text.split(",")]
    for i, g in enumerate(groups):
        if not g and len(groups) > 1:  # "modes,,ride" or "modes,": a typo, not a wish
            raise InputError(f"--metrics: item {i + 1} of {text!r} is empty; give a comma-"
                             f"separated list of {', '.join(METRIC_GROUPS)}")
        check_choice(g, "metric group (--metrics)", METRIC_GROUPS)
    twice = sorted({g for g in groups if groups.count(g) > 1})
    if twice:
        raise InputError(f"--metrics names {', '.join(twice)} more than once: {text!r}")
    return groups


def run(args):
    import sys

    from motovert._validate import check_choice
    from motovert.errors import InputError
    from motovert.road import road_class
    from motovert.study.distributions import parse_vary
    from motovert.study.sampling import METHODS

    # options first, before any model is built
    vary = parse_vary(args.vary)
    groups = _groups(args.metrics)
    check_choice(args.method, "sampling method (--method)", METHODS)
    cls = road_class(args.road_class or "C").name
    for flag, given in (("--road-class", args.road_class), ("--speed", args.speed)):
        if given is not None and "ride" not in groups:  # refused, as README says, not ignored
            raise InputError(f"{flag} does not apply to --metrics {','.join(groups)}; it is "
                             "for the ride metrics (--metrics ride or modes,ride)")
    check_output(args.out)
    check_params(args.params)
    if args.scheduler is not None and not args.scheduler.strip():
        # an empty address ran the study here, silently, instead of on the cluster
        raise InputError("--scheduler needs the Dask scheduler's address (e.g. "
                         "tcp://host:8786), got ''")
    n = args.samples
    seconds = 0.0 if args.workers or args.scheduler else n * sum(
        SECONDS_PER_SAMPLE[g] for g in groups)
    check_budget(args, f"a study of {n} samples ({', '.join(groups)})",
                 nbytes=n * BYTES_PER_METRIC, seconds=seconds,
                 advice="use fewer --samples (the time, not the memory, of a local run "
                        "shrinks with --workers or --scheduler)")
    if args.workers:  # each is a process of its own: 100000 of them ate the machine
        check_budget(args, f"a local Dask cluster of {args.workers} worker processes",
                     nbytes=args.workers * BYTES_PER_WORKER,
                     advice=f"use fewer --workers (this machine has {os.cpu_count()} CPUs)")

    from motovert.models import get_model
    from motovert.study import run_study

    get_model(args.model)  # a bad graph file is refused before a cluster starts
    with _client(args) as client:
        # by name (or path): a Dask worker loads the model itself
        result = run_study(args.model, args.params, vary=vary, samples=n, metrics=groups,
                           method=args.method, seed=args.seed, road_class=cls,
                           speed=args.speed or DEFAULT_SPEED_M_S,
                           chunk_size=args.chunk_size, client=client,
                           progress=not args.json and sys.stderr.isatty())
    payload, text = with_tangent_note(args.model, args.params, result.to_dict(),
                                      result.table())
    emit_with_figure(args, payload, text, result.plot)


class _client:
    """A Dask client for --workers (a local cluster, closed after) or --scheduler, else None."""

    def __init__(self, args):
        self.args, self.client, self.cluster = args, None, None

    def __enter__(self):
        if not (self.args.workers or self.args.scheduler):
            return None
        from motovert.errors import InputError

        try:
            from distributed import Client, LocalCluster
        except ImportError:
            raise InputError("--workers and --scheduler need dask.distributed: pip install "
                             "'motovert[distributed]'") from None
        if self.args.scheduler:
            try:
                self.client = Client(self.args.scheduler, timeout="10s")
            except (OSError, TimeoutError, ValueError) as exc:
                raise InputError(f"cannot reach the Dask scheduler --scheduler "
                                 f"{self.args.scheduler!r}: {exc}") from None
        else:
            self.cluster = LocalCluster(n_workers=self.args.workers, threads_per_worker=1,
                                        processes=True, dashboard_address=":0")
            self.client = Client(self.cluster)
        return self.client

    def __exit__(self, *exc):
        if self.client is not None:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()
        return False
