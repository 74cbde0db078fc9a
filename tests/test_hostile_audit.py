"""Defects found by a fresh-eyes audit of the command line and the API (hostile inputs and
a new user following the README and the user guide).

Each test pins the exact message a user sees; on the CLI it is the one stderr line.
"""

import json

import pytest

from motovert.cli import main


def _strict_json(text):
    """``json.loads`` that refuses NaN and Infinity tokens (not JSON)."""
    def refuse(token):
        raise ValueError(f"{token} is not JSON")

    return json.loads(text, parse_constant=refuse)


def _one_line(capsys, argv, status=2):
    """Run ``argv``; assert one stderr line, no stdout, exit ``status``; return the line."""
    code = main(argv)
    out, err = capsys.readouterr()
    assert code == status, err
    assert out == "" and len(err.splitlines()) == 1 and "Traceback" not in err, err
    return err.strip()


# --------------------------------------------------------------- whole numbers read exactly


def test_a_printed_study_seed_redoes_the_same_run(capsys):
    # the seed printed by a run without --seed is a 128-bit integer; read through a float
    # it came back rounded (...2819433 -> ...6341888) and redid a different study
    argv = ["study", "--samples", "4", "--vary", "k_sf=normal:20000:1500", "--json"]
    assert main(argv) == 0
    first = _strict_json(capsys.readouterr().out)
    assert first["seed"] > 2**53  # beyond a float's exact integers
    assert main(argv + ["--seed", str(first["seed"])]) == 0
    again = _strict_json(capsys.readouterr().out)
    assert again["seed"] == first["seed"] and again["metrics"] == first["metrics"]


@pytest.mark.parametrize(("argv", "message"), [
    (["study", "--samples", "4", "--vary", "k_sf=normal:2e4:1e3", "--seed", str(2**128)],
     f"argument --seed: seed must be <= {2**128 - 1} [-], got {2**128}"),
    (["study", "--samples", "4", "--vary", "k_sf=normal:2e4:1e3", "--seed", "1e300"],
     f"seed must be <= {2**128 - 1} [-], got 1e300 (see"),  # not its 301 digits
    # the limit in full, not 4.29497e+09
    (["simulate", "--road", "iso", "--seed", "4294967296"],
     "random seed must be <= 4294967295 [-], got 4294967296"),
])
def test_whole_number_limits_are_printed_in_full(capsys, argv, message):
    assert message in _one_line(capsys, argv)
