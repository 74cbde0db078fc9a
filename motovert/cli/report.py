"""``motovert report``: write the HTML report of a model."""

import json

from motovert._defaults import DEFAULT_BUMP, DEFAULT_SPEED_M_S
from motovert.cli.common import (
    add_comfort_options,
    add_json,
    add_linearise,
    add_model_options,
    check_params,
    number,
)

__all__ = ["register"]


def register(sub):
    p = sub.add_parser("report", help="write a self-contained HTML report (the main job)",
                       description="Compute every section (modes, transmissibilities, ride, "
                       "the shared default bump of "
                       f"{DEFAULT_BUMP.height_m * 1e3:g} mm x {DEFAULT_BUMP.length_m:g} m, "
                       "active suspension) and write report.html and report.json into a "
                       "folder, atomically; progress goes to stderr.")
    add_model_options(p)
    p.add_argument("--out", default="report", metavar="DIR",
                   help="folder for report.html and report.json (default: ./report)")
    p.add_argument("--force", action="store_true",
                   help="write into a folder that holds other files (they are kept; a "
                        "report.html or report.json that motovert did not write, or that was "
                        "edited since, is never replaced)")
    p.add_argument("--speed", type=number("forward speed V", "m/s", low=0, low_open=True),
                   default=DEFAULT_SPEED_M_S, metavar="V",
                   help=f"speed V [m/s] (default {DEFAULT_SPEED_M_S:g})")
    add_comfort_options(p)
    add_linearise(p)  # --speed is the report's own: the equivalent one's road is class C
    add_json(p)
    p.set_defaults(run=run)


def _progress(i, n, heading):
    from motovert.cli import say

    say(f"[{i}/{n}] {heading}")  # a closed stderr is no reason to stop


def run(args):
    from motovert.cli import emit, say
    from motovert.models import get_model
    from motovert.report import write_report
    from motovert.report.writer import check_target

    check_target(args.out, args.force)  # before any model is built
    check_params(args.params)
    # a set too extreme for double precision (or its hardware at its stiffest) is bad
    # input, refused before the first progress line: the error is then the one stderr line
    get_model(args.model).numeric(args.params)
    path = write_report(args.out, args.model, args.params, force=args.force,
                        speed=args.speed, progress=_progress,
                        comfort_output=args.comfort_output, exposure_s=args.exposure,
                        linearise=args.linearise)
    skipped = json.loads((path.parent / "report.json").read_text(encoding="utf-8"))
    skipped = skipped["not_computed"]
    text = f"wrote {path}"
    if skipped:
        text += f" ({len(skipped)} section(s) not computed for this set: {', '.join(skipped)})"
    emit(args, {"report": str(path), "model": args.model, "not_computed": skipped}, text)
    if not args.json:
        say(f"open it in a browser: file://{path.resolve()}")
