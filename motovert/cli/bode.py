"""``motovert bode``: frequency response (transmissibilities by default) and a Bode plot."""

from motovert.cli.common import (
    add_frequency_options,
    add_json,
    add_limits,
    add_linearise,
    add_model_options,
    add_out,
    check_budget,
    check_output,
    check_params,
    decades,
    emit_with_figure,
    frequency_band,
    linearise,
    number,
    with_linearisation,
)

__all__ = ["register", "FMIN_HZ", "FMAX_HZ", "POINTS", "BYTES_PER_VALUE", "SECONDS_PER_VALUE"]

#: Default band [Hz] and number of frequencies.
FMIN_HZ, FMAX_HZ, POINTS = 0.1, 100.0, 1000

#: Memory [B] and time [s] per frequency and output/input pair: the complex response,
#: magnitude and phase arrays, their JSON lists and text (measured: ~150 B, 1 us).
BYTES_PER_VALUE, SECONDS_PER_VALUE = 250.0, 2e-6


def _names(values, flag):
    """Names from ``--outputs a b`` or ``--outputs a,b`` (None if not given); a name given
    twice is refused (its rows were printed twice)."""
    if values is None:
        return None
    names = [n.strip() for v in values for n in v.split(",") if n.strip()]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        from motovert.errors import InputError

        raise InputError(f"{flag} names {', '.join(map(repr, twice))} more than once")
    return names


def register(sub):
    p = sub.add_parser("bode", help="frequency response of outputs to inputs, Bode plot",
                       description="Frequency response of a model (exact, from its "
                       "second-order form). Default: the road transmissibilities (bounce, "
                       "pitch, accelerations, travel, tyre load) per wheel, or for one road "
                       "at --speed with the exact wheelbase delay. Refused before the run: a "
                       "grid estimated to need more than --max-memory or --max-time "
                       f"(about {BYTES_PER_VALUE:g} B and {SECONDS_PER_VALUE:g} s per "
                       "frequency and output/input pair).")
    add_model_options(p)
    p.add_argument("--outputs", nargs="+", metavar="NAME", default=None,
                   help="outputs (default: the transmissibility outputs of the model)")
    p.add_argument("--inputs", nargs="+", metavar="NAME", default=None,
                   help="inputs (default: the road inputs; 'road' with --speed)")
    p.add_argument("--speed", type=number("forward speed V", "m/s", low=0, low_open=True),
                   default=None, metavar="V",
                   help="one road seen by both wheels at V [m/s] (rear delayed by "
                        "wheelbase/V); default: each wheel's road on its own")
    add_frequency_options(p, FMIN_HZ, FMAX_HZ, None, total=POINTS)
    p.add_argument("--db", action="store_true", help="magnitude in dB on the plot (with --out)")
    add_linearise(p, road=True)
    add_out(p, "the Bode plot")
    add_limits(p)
    add_json(p)
    p.set_defaults(run=run)


def _channels(model, inputs, outputs):
    n_out = len(outputs) if outputs is not None else len(model.output_names)
    n_in = len(inputs) if inputs is not None else max(1, len(model.road_inputs))
    return n_out * n_in


def run(args):
    import numpy as np

    from motovert.errors import InputError

    # options first, before any model is built
    if args.db and args.out is None:
        raise InputError("--db applies to the Bode plot: give --out FILE.png too")
    check_output(args.out)
    check_params(args.params)
    lo, hi = frequency_band(args, FMIN_HZ, FMAX_HZ)
    n = args.points if args.points is not None else (
        POINTS if args.points_per_decade is None
        else max(2, int(np.ceil(args.points_per_decade * decades(lo, hi))) + 1))
    inputs, outputs = _names(args.inputs, "--inputs"), _names(args.outputs, "--outputs")
    advice = "use fewer --points or a narrower band"
    check_budget(args, f"a frequency response at {n} frequencies", nbytes=n * BYTES_PER_VALUE,
                 seconds=n * SECONDS_PER_VALUE, advice=advice)

    from motovert.frequency import frequency_response, transmissibility
    from motovert.models import get_model

    model = get_model(args.model)
    pairs = _channels(model, inputs, outputs)
    check_budget(args, f"a frequency response at {n} frequencies x {pairs} output/input pairs",
                 nbytes=n * pairs * BYTES_PER_VALUE, seconds=n * pairs * SECONDS_PER_VALUE,
                 advice=advice)
    f = np.geomspace(lo, hi, n)
    pset, info, line = linearise(args, model)
    if inputs is None:
        result = transmissibility(model, pset, freq_hz=f, speed=args.speed,
                                  outputs=outputs)
    else:
        result = frequency_response(model, pset, freq_hz=f, inputs=inputs,
                                    outputs=outputs, speed=args.speed)
    payload = {**result.to_dict(), **with_linearisation(info)}
    text = "\n".join(x for x in (line, result.table()) if x)
    emit_with_figure(args, payload, text, lambda: result.plot(db=args.db))
