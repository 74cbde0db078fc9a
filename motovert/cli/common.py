"""Options shared by the subcommands."""

from motovert.models import MODELS

__all__ = ["add_model_options", "add_json"]


def add_model_options(parser, params=True):
    """``--model`` and (optionally) ``--params NAME|FILE.toml``."""
    parser.add_argument("--model", default="motorcycle", choices=MODELS,
                        help="built-in model (default: motorcycle)")
    if params:
        parser.add_argument("--params", default=None, metavar="NAME|FILE.toml",
                            help="built-in parameter set or a TOML file (default: the "
                                 "model's default set)")


def add_json(parser):
    """``--json``: print the result as JSON."""
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
