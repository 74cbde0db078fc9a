"""``motovert bode``: frequency response (transmissibilities by default) and a Bode plot."""

from motovert.cli.common import add_json, add_model_options, save_figure

__all__ = ["register"]


def _names(values):
    """Names from ``--outputs a b`` or ``--outputs a,b`` (None if not given)."""
    if values is None:
        return None
    return [n for v in values for n in v.split(",") if n]


def number(text, name, unit, label, kind=float):
    """``text`` as a number, or an InputError naming the option (one line on stderr)."""
    from motovert.errors import InputError

    if text is None:
        return None
    try:
        return kind(text)
    except ValueError:
        what = "a whole number" if kind is int else "a number"
        raise InputError(f"{label} {name} must be {what} [{unit}], got {text!r}") from None


def register(sub):
    p = sub.add_parser("bode", help="frequency response of outputs to inputs, Bode plot",
                       description="Frequency response of a model (exact, from its "
                       "second-order form). Default: the road transmissibilities (bounce, "
                       "pitch, accelerations, travel, tyre load) per wheel, or for one road "
                       "at --speed with the exact wheelbase delay.")
    add_model_options(p)
    p.add_argument("--outputs", nargs="+", metavar="NAME", default=None,
                   help="outputs (default: the transmissibility outputs of the model)")
    p.add_argument("--inputs", nargs="+", metavar="NAME", default=None,
                   help="inputs (default: the road inputs; 'road' with --speed)")
    p.add_argument("--speed", default=None, metavar="V",
                   help="one road seen by both wheels at V [m/s] (rear delayed by wheelbase/V)")
    p.add_argument("--fmin", default="0.1", metavar="HZ", help="lowest frequency [Hz] (0.1)")
    p.add_argument("--fmax", default="100", metavar="HZ", help="highest frequency [Hz] (100)")
    p.add_argument("--points", default="1000", metavar="N",
                   help="number of log-spaced frequencies (1000)")
    p.add_argument("--db", action="store_true", help="magnitude in dB on the plot")
    p.add_argument("--out", default=None, metavar="FILE.png", help="write the Bode plot here")
    add_json(p)
    p.set_defaults(run=run)


def run(args):
    from motovert.cli import emit
    from motovert.frequency import frequency_response, log_frequency_grid, transmissibility
    from motovert.models import get_model

    model = get_model(args.model)
    f = log_frequency_grid(number(args.fmin, "fmin", "Hz", "lowest frequency"),
                           number(args.fmax, "fmax", "Hz", "highest frequency"),
                           number(args.points, "points", "-", "number of frequencies", int))
    speed = number(args.speed, "V", "m/s", "forward speed")
    inputs, outputs = _names(args.inputs), _names(args.outputs)
    if inputs is None:
        result = transmissibility(model, args.params, freq_hz=f, speed=speed, outputs=outputs)
    else:
        result = frequency_response(model, args.params, freq_hz=f, inputs=inputs,
                                    outputs=outputs, speed=speed)
    payload = result.to_dict()
    text = result.table()
    if args.out:
        fig = result.plot(db=args.db)
        save_figure(fig, args.out, "--out")
        payload["figure"] = args.out
        text += f"\nwrote {args.out}"
    emit(args, payload, text)
