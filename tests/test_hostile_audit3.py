"""Hostile-input audit, round 3: inputs that rounds 1 and 2 (tests/test_hostile_*.py) let
through.

Each case used to end in a generic "failed numerically" line, an internal error, raw
control characters on the terminal or a user's file replaced; now it is bad input,
refused in one line that names the culprit, its unit and the valid range.
"""

import pytest

from motovert.cli import main
from motovert.errors import InputError, ParameterError


def _one_line(capsys, argv, status=2):
    """Run the command in-process: its status, nothing on stdout, one stderr line."""
    code = main(argv)
    out, err = capsys.readouterr()
    assert code == status, err
    assert out == "" and len(err.splitlines()) == 1 and "Traceback" not in err, err
    return err


def _sport_bike():
    """The motorcycle's sport set as a parameter file's text (tables may be appended)."""
    from motovert.models import get_model

    return get_model("motorcycle").params("sport").to_toml()


# ------------------------------------------------- control characters never reach stderr


@pytest.mark.parametrize(("extra", "shown"), [
    # an unknown key and a hardware table whose names hold ESC [31m (red) and ESC [2J
    # (clear the screen): printed raw, they recoloured or wiped the user's terminal
    ('"k\\u001b[31m" = 1\n', "unknown motorcycle parameter(s): k\\x1b[31m; valid:"),
    ('[curves]\n"damper_front\\u001b[2J" = 5\n', "in [curves.damper_front\\x1b[2J]"),
])
def test_control_characters_in_an_error_are_shown_escaped(tmp_path, capsys, extra, shown):
    path = tmp_path / "esc.toml"
    path.write_text(_sport_bike() + extra)
    err = _one_line(capsys, ["modes", "--params", str(path)])
    assert shown in err and "\x1b" not in err


def test_control_characters_in_an_argument_are_shown_escaped(capsys):
    err = _one_line(capsys, ["tune", "--bounds", "k\x1b[31m=1:2"])
    assert "bounds given for k\\x1b[31m, which is not varied" in err and "\x1b" not in err
