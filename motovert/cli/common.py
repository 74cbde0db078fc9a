"""Options shared by the subcommands, checked before any model is built.

* :func:`number`: an argparse type for a number with a name, a unit and a range; a bad
  value is refused at parse time in physics language (``forward speed V must be > 0
  [m/s], got -5.0``).
* :func:`check_output` and :func:`check_params`: output paths (suffix, folder, writable)
  and parameter files (exists, a readable regular file) before any work.
* :func:`refuse_inapplicable`: options that do not apply to the chosen kind (a road, a
  method, a controller) are refused, not ignored; each kind declares what it uses.
* :func:`add_limits` and :func:`check_budget`: the memory and time a run would take,
  estimated from its sizes and refused above ``--max-memory`` / ``--max-time``.
"""

import argparse
import math
import os
from pathlib import Path

from motovert._defaults import BUILTIN_MODELS, EXPOSURE_RANGE_S, MODEL_FILE_SUFFIXES

__all__ = ["MODELS", "add_model_options", "add_json", "add_out", "add_frequency_options",
           "add_comfort_options",
           "add_limits", "number", "check_output", "check_params", "refuse_inapplicable",
           "check_budget", "save_figure", "figure_types", "FREQ_RANGE_HZ", "model_name",
           "add_linearise", "linearise", "with_linearisation", "emit_with_figure",
           "with_tangent_note"]

#: The built-in models (:data:`motovert.models.MODELS`), from the light module that spells
#: them once, so the parser needs no model import.
MODELS = BUILTIN_MODELS


def figure_types():
    """Figure suffixes matplotlib can write here (png, pdf, svg, ...), sorted."""
    from matplotlib.backend_bases import FigureCanvasBase

    return tuple(sorted(FigureCanvasBase.get_supported_filetypes()))


#: Frequencies [Hz] the frequency options accept: below or above, a vehicle's response
#: is 0 or 1 to machine precision and powers of omega overflow double precision.
FREQ_RANGE_HZ = (1e-6, 1e6)

#: Largest ``--params`` file [bytes] the command reads.
PARAMS_MAX_BYTES = 4 * 2**20

#: Default ``--max-memory`` [MiB] and ``--max-time`` [s].
MAX_MEMORY_MIB = 2048
MAX_TIME_S = 600.0


def number(label, unit, *, kind=float, low=None, high=None, low_open=False):
    """An argparse ``type``: ``text`` as a finite number in ``[low, high]``.

    Parameters
    ----------
    label : str
        Its name in messages, e.g. ``"forward speed V"``.
    unit : str
        Its unit, e.g. ``"m/s"``.
    kind : {float, int}
        ``int`` accepts whole numbers written either way (``1000``, ``1e3``).
    low, high : float, optional
        Range; ``low_open`` makes the lower bound strict (``> low``).
    """
    what = "a whole number" if kind is int else "a number"

    def parse(text):
        text = str(text).strip()
        # a whole number written as one is read exactly: through a float, a printed
        # 128-bit study seed would come back rounded and redo a different run
        exact = kind is int and text.lstrip("+-").isdigit() and len(text) < 4000
        try:
            value = int(text) if exact else float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{label} must be {what} [{unit}], got "
                                             f"{text!r:.60}") from None
        if not exact and not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{label} must be finite [{unit}], got {text:.60}")
        if kind is int and not exact:
            if not value.is_integer():
                raise argparse.ArgumentTypeError(f"{label} must be {what} [{unit}], got "
                                                 f"{text!r}")
            value = int(value)
        shown = text if kind is int and not exact else repr(value)  # 1e300, not 300 digits
        if low is not None and (value <= low if low_open else value < low):
            raise argparse.ArgumentTypeError(
                f"{label} must be {'>' if low_open else '>='} {_bound(low, kind)} [{unit}], "
                f"got {shown}")
        if high is not None and value > high:
            raise argparse.ArgumentTypeError(f"{label} must be <= {_bound(high, kind)} "
                                             f"[{unit}], got {shown}")
        return value

    parse.__name__ = label
    return parse


def _bound(limit, kind):
    """A range limit as the user types it: whole numbers in full (a seed's 4294967295, not
    4.29497e+09), others short."""
    if kind is int and float(limit).is_integer():
        return str(int(limit))
    return f"{limit:g}"


def model_name(text):
    """An argparse type: a built-in model name or a graph file (``.toml``/``.json``)."""
    if text in MODELS or Path(text).suffix.lower() in MODEL_FILE_SUFFIXES:
        return text
    raise argparse.ArgumentTypeError(
        f"unknown model {text!r}; valid: {', '.join(MODELS)} or a graph file "
        f"({', '.join('FILE' + s for s in MODEL_FILE_SUFFIXES)})")


def add_model_options(parser, params=True):
    """``--model NAME|FILE.toml`` and (optionally) ``--params NAME|FILE.toml``."""
    parser.add_argument("--model", default="motorcycle", type=model_name,
                        metavar="NAME|FILE.toml",
                        help=f"built-in model ({', '.join(MODELS)}; default: motorcycle) "
                             "or your own graph file")
    if params:
        parser.add_argument("--params", default=None, metavar="NAME|FILE.toml",
                            help="built-in parameter set or a TOML file (default: the "
                                 "model's default set)")


def add_json(parser):
    """``--json``: print the result as JSON."""
    parser.add_argument("--json", action="store_true", help="print the result as JSON")


def add_comfort_options(parser, exposure=True):
    """``--comfort-output NAME`` (the ISO 2631-1 comfort point) and ``--exposure SECONDS``."""
    parser.add_argument("--comfort-output", default=None, metavar="NAME",
                        help="vertical acceleration output judged for comfort (ISO 2631-1; "
                             "default: the rider acc_r on a rider model, else acc_s)")
    if exposure:
        parser.add_argument("--exposure", default=3600.0, metavar="SECONDS",
                            type=number("daily exposure duration", "s", low=EXPOSURE_RANGE_S[0],
                                         high=EXPOSURE_RANGE_S[1]),
                            help="daily exposure for the estimated VDV and the health "
                                 "guidance [s] (default 3600; accepted 1 to 86400, a day)")


def add_out(parser, what="the figure", suffixes="FILE.png"):
    """``--out FILE``: where a figure goes (its suffix picks the format)."""
    parser.add_argument("--out", default=None, metavar=suffixes,
                        help=f"write {what} here (.png, .pdf, .svg, ...; checked before the "
                             "run)")


def add_frequency_options(parser, fmin, fmax, density, *, min_density=1, total=None):
    """``--fmin``, ``--fmax`` [Hz] and ``--points-per-decade``; ``--points`` if ``total``.

    The same on ``bode`` and ``ride``: ``fmin``, ``fmax`` [Hz] and ``density`` (points
    per decade) are the defaults; ``total`` (a number of points) offers ``--points`` as
    the default grid instead.
    """
    lo, hi = FREQ_RANGE_HZ
    parser.add_argument("--fmin", type=number("lowest frequency f_min", "Hz", low=lo, high=hi),
                        default=None, metavar="HZ", help=f"lowest frequency [Hz] (default "
                        f"{fmin:g}; accepted {lo:g}..{hi:g})")
    parser.add_argument("--fmax", type=number("highest frequency f_max", "Hz", low=lo, high=hi),
                        default=None, metavar="HZ", help=f"highest frequency [Hz] (default "
                        f"{fmax:g}; accepted {lo:g}..{hi:g})")
    grid = parser.add_mutually_exclusive_group()
    if total is not None:
        grid.add_argument("--points", type=number("number of frequencies", "-", kind=int,
                                                  low=2),
                          default=None, metavar="N",
                          help=f"number of log-spaced frequencies (default {total})")
    grid.add_argument("--points-per-decade",
                      type=number("log-grid density", "1/decade", kind=int, low=min_density),
                      default=None, metavar="N",
                      help="log-spaced frequencies per decade" + (
                          "" if total is not None else f" (default {density:g})"))


def frequency_band(args, fmin, fmax, what="frequency band"):
    """``(f_min, f_max)`` [Hz] of the frequency options (defaults filled in)."""
    from motovert._validate import check_band

    return check_band((fmin if args.fmin is None else args.fmin,
                       fmax if args.fmax is None else args.fmax), what)


def decades(lo, hi):
    """Decades between ``lo`` and ``hi`` [Hz]."""
    return math.log10(hi / lo)


def add_limits(parser):
    """``--max-memory MIB`` and ``--max-time S``: the resource caps of a run."""
    parser.add_argument("--max-memory", type=number("memory limit", "MiB", low=1),
                        default=MAX_MEMORY_MIB, metavar="MIB",
                        help=f"refuse a run estimated to need more memory [MiB] (default "
                             f"{MAX_MEMORY_MIB})")
    parser.add_argument("--max-time", type=number("time limit", "s", low=0, low_open=True),
                        default=MAX_TIME_S, metavar="S",
                        help=f"refuse a run estimated to take longer [s] (default "
                             f"{MAX_TIME_S:g})")


def check_budget(args, what, *, nbytes=0.0, seconds=0.0, advice):
    """Refuse a run whose estimated memory [bytes] or time [s] is above the limits.

    Raises
    ------
    InputError
        Naming the estimate, the limit, the sizes (``what``) and what to change.
    """
    from motovert.errors import InputError

    mib = nbytes / 2**20
    if mib > args.max_memory:
        raise InputError(f"{what} needs about {mib:.3g} MiB of memory, more than --max-memory "
                         f"{args.max_memory:g} MiB; {advice} (or raise --max-memory)")
    if seconds > args.max_time:
        raise InputError(f"{what} would take about {seconds:.3g} s, more than --max-time "
                         f"{args.max_time:g} s; {advice} (or raise --max-time)")


def refuse_inapplicable(args, selector, choice, table, options, labels=None):
    """Refuse options given that the chosen kind does not use.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options; an option counts as given when it is not None/False (the options
        in ``options`` default to None, their real defaults applied later).
    selector : str
        The option that chooses, e.g. ``"--road"``.
    choice : str
        What it chose, e.g. ``"iso"``: a key of ``table``.
    table : dict
        ``{choice: dest names it uses}``: every kind declares its options.
    options : dict
        ``{dest: flag}`` of every option that depends on the choice.
    labels : dict, optional
        ``{choice: words}`` for messages (default ``"<selector> <choice>"``).

    Raises
    ------
    InputError
        ``--height does not apply to --road iso; it is for --road bump, step, ...``.
    """
    from motovert.errors import InputError

    def words(kind):
        return (labels or {}).get(kind, f"{selector} {kind}")

    uses = set(table[choice])
    for dest, flag in options.items():
        if dest not in uses and getattr(args, dest, None) not in (None, False):
            kinds = [k for k, used in table.items() if dest in used]
            raise InputError(f"{flag} does not apply to {words(choice)}; it is for "
                             f"{' or '.join(words(k) for k in kinds)}")


def check_output(path, option="--out", kinds=None):
    """Refuse, before any work, an output ``path`` that cannot be written.

    Its suffix must be one of ``kinds`` (default :func:`figure_types`); it must not be
    a folder; its folder must exist and be writable.  Returns the path.
    """
    from motovert.errors import InputError

    if path is None:
        return None
    p = Path(path)
    suffix = p.suffix.lower().lstrip(".")
    what = "figure" if kinds is None else "file"
    kinds = figure_types() if kinds is None else kinds
    if suffix not in kinds:
        valid = ", ".join("." + k for k in kinds)
        raise InputError(f"{option} {str(path)!r}: unknown {what} type "
                         f"{p.suffix or '(none)'!r}; valid: {valid}")
    if p.is_dir():
        raise InputError(f"{option} {str(path)!r} is a folder; give a file name in it")
    folder = p.parent
    if not folder.is_dir():
        raise InputError(f"{option} {str(path)!r}: folder {str(folder)!r} does not exist")
    if not os.access(folder, os.W_OK | os.X_OK) or (p.exists() and not os.access(p, os.W_OK)):
        raise InputError(f"{option} {str(path)!r}: permission denied")
    return p


def check_params(value):
    """Refuse, before any work, a ``--params`` file that does not exist or cannot be read.

    Names that are not paths (no ``.toml`` suffix, no folder separator) are built-in set
    names, checked by the model.
    """
    from motovert.errors import ParameterError

    if value is None:
        return None
    text = str(value)
    if not (text.endswith(".toml") or os.sep in text or (os.altsep and os.altsep in text)):
        return value
    p = Path(text)
    if not p.exists():
        raise ParameterError(f"parameter file {text!r} does not exist")
    if p.is_dir():
        raise ParameterError(f"parameter file {text!r} is a folder, not a TOML file")
    if not p.is_file():
        raise ParameterError(f"parameter file {text!r} is not a regular file")
    if not os.access(p, os.R_OK):
        raise ParameterError(f"cannot read parameter file {text!r}: permission denied")
    size = p.stat().st_size
    if size > PARAMS_MAX_BYTES:
        raise ParameterError(f"parameter file {text!r} is {size} bytes, more than the "
                             f"{PARAMS_MAX_BYTES // 2**20} MiB a parameter file may have")
    try:
        p.read_bytes().decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ParameterError(f"parameter file {text!r} is not UTF-8 text (byte "
                             f"{exc.start})") from None
    return value


def save_figure(fig, path, option="--out"):
    """Save ``fig`` to ``path`` atomically (temporary file, then rename).

    Errors name ``path``, never the temporary file.

    Raises
    ------
    InputError
        If the file type (suffix) is not one matplotlib can write, or the file cannot be
        written.
    """
    from motovert._files import write_file
    from motovert.plotting import plain_text

    plain_text(fig)  # a '$' in a name is a character, not mathtext
    # a new temporary name (a fixed one was deleted if the user had such a file) and a
    # target that is a link to a device or a FIFO refused (it was replaced by the figure)
    return write_file(check_output(path, option), lambda tmp: fig.savefig(tmp, dpi=120),
                      what=option)


def emit_with_figure(args, payload, text, plot):
    """Emit ``payload`` and ``text`` (:func:`motovert.cli.emit`); with ``--out``, first save
    the Figure ``plot()`` there and name the file in both (``figure`` key, ``wrote`` line).

    ``plot`` is called only when a figure is asked for (drawing costs time).
    """
    from motovert.cli import emit

    if args.out:
        save_figure(plot(), args.out, "--out")
        payload["figure"] = args.out
        text += f"\nwrote {args.out}"
    emit(args, payload, text)


def add_linearise(parser, *, road=False, speed=False):
    """``--linearise tangent|equivalent``: how a linear analysis linearises the hardware.

    ``road`` and ``speed`` add ``--road-class`` and ``--speed`` for a subcommand that has
    none: they then only apply to ``--linearise equivalent``.
    """
    from motovert._defaults import DEFAULT_SPEED_M_S

    parser.add_argument("--linearise", default="tangent", choices=("tangent", "equivalent"),
                        help="how the suspension hardware of --params (damper and spring "
                             "curves, bump stops) is linearised: its tangent at the static "
                             "position (default) or the Gaussian equivalent linearisation on "
                             "the ISO road at the speed")
    own = []
    if road:
        parser.add_argument("--road-class", default=None, metavar="A..H",
                            help="ISO 8608 road class of --linearise equivalent (default C)")
        own.append("road_class")
    if speed:
        parser.add_argument("--speed", default=None, metavar="V",
                            type=number("forward speed V", "m/s", low=0, low_open=True),
                            help="speed of --linearise equivalent [m/s] (default "
                                 f"{DEFAULT_SPEED_M_S:g})")
        own.append("speed")
    parser.set_defaults(linearise_options=tuple(own))


def linearise(args, model, *, gd_n0=None):
    """The parameter set a linear subcommand analyses: ``(set, JSON info, text line)``.

    Raises
    ------
    InputError
        ``--road-class``/``--speed`` given for the tangent (where they only serve the
        equivalent linearisation), or ``--linearise equivalent`` without hardware.
    """
    from motovert._defaults import DEFAULT_SPEED_M_S
    from motovert.errors import InputError
    from motovert.suspension.equivalent import describe, linearised_params

    if args.linearise == "tangent":
        for dest in args.linearise_options:
            if getattr(args, dest, None) is not None:
                flag = "--" + dest.replace("_", "-")
                raise InputError(f"{flag} does not apply to --linearise tangent; it is for "
                                 "--linearise equivalent")
    road_class = getattr(args, "road_class", None) or "C"
    speed = getattr(args, "speed", None) or DEFAULT_SPEED_M_S
    pset, info = linearised_params(model, args.params, args.linearise, road_class=road_class,
                                   speed=speed, gd_n0=gd_n0)
    return pset, info, describe(info)


def with_linearisation(info):
    """``{"linearisation": info}`` for a set with hardware, ``{}`` for a linear one (the
    JSON of a plain set stays the analysis's own ``to_dict()``)."""
    return {"linearisation": info} if info.get("linearisation") else {}


def with_tangent_note(model, params, payload, text):
    """``(payload, text)`` with the tangent linearisation named, as modes, bode and ride
    name it, for a subcommand without ``--linearise`` (study, tune, sensitivity): their
    results on a set with hardware are those of its tangents, which they did not say."""
    from motovert.suspension.equivalent import describe, linearised_params

    _, info = linearised_params(model, params, "tangent")
    line = describe(info)
    return {**payload, **with_linearisation(info)}, (f"{line}\n{text}" if line else text)
