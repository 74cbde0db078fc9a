"""A hostile-input corpus for the ``motovert`` command (issue 10), run in-process.

One line per case: the argv, the exit status, a fragment of the one stderr line.  Every
case must give exactly one stderr line, no traceback, nothing on stdout and nothing
written (the temporary folder, which is also the working folder, is unchanged).
``{tmp}`` in an argv is that folder, where the fixture puts the hostile files.
"""

import json

import pytest

from motovert.cli import main
from motovert.models import get_model

SPORT = None  # the sport set as TOML text, filled in by the fixture


@pytest.fixture()
def hostile(tmp_path, monkeypatch):
    """A folder of hostile files; it is also the working folder."""
    sport = get_model("motorcycle").params("sport").to_toml()
    (tmp_path / "bad.toml").write_text("k_sf = = 3\n")
    (tmp_path / "neg.toml").write_text(sport.replace("m_s = 230.0", "m_s = -230.0"))
    (tmp_path / "nan.toml").write_text(sport.replace("k_sf = ", "k_sf = nan #"))
    (tmp_path / "text.toml").write_text(sport.replace("k_sf = ", "k_sf = 'stiff' #"))
    (tmp_path / "extra.toml").write_text(sport + "k_xyz = 1.0\n")
    (tmp_path / "quarter.toml").write_text(get_model("quarter_car").params("sport").to_toml())
    (tmp_path / "binary.toml").write_bytes(bytes(range(128, 256)) * 4)
    (tmp_path / "big.toml").write_bytes(b"# " + b"x" * (5 * 2**20) + b"\n")
    (tmp_path / "folder.toml").mkdir()
    (tmp_path / "bad.csv").write_text("x,h\n0,0\n1,abc\n")
    (tmp_path / "empty.csv").write_text("")
    (tmp_path / "plain.txt").write_text("not a folder")
    (tmp_path / "foreign").mkdir()
    (tmp_path / "foreign" / "thesis.tex").write_text("precious")
    (tmp_path / "theirs").mkdir()
    (tmp_path / "theirs" / "report.html").write_text("<p>my own report</p>")
    monkeypatch.chdir(tmp_path)
    return tmp_path


def _snapshot(folder):
    return {str(p.relative_to(folder)): (p.read_bytes() if p.is_file() else None)
            for p in sorted(folder.rglob("*"))}


B = ["bode"]
R = ["ride"]
S = ["simulate"]
SB = ["simulate", "--road", "bump"]
A = ["active", "--controller", "lqr"]
P = ["report", "--model", "quarter_car"]

CASES = [
    # the command itself
    ([], 2, "the following arguments are required: COMMAND"),
    (["frobnicate"], 2, "invalid choice: 'frobnicate'"),
    (["--bogus"], 2, "the following arguments are required"),
    (["modes", "--bogus"], 2, "unrecognized arguments: --bogus"),
    (["modes", "extra"], 2, "unrecognized arguments: extra"),
    (["modes", "--model", "bike"], 2,
     "unknown model 'bike'; valid: motorcycle, quarter_car, half_car, motorcycle_rider, "
     "motorcycle_inplane, motorcycle_inplane_rider or a graph file"),
    # parameter files and names
    (["modes", "--params", "nosuch"], 2, "unknown motorcycle parameter set 'nosuch'"),
    (["modes", "--params", "{tmp}/missing.toml"], 2, "missing.toml' does not exist"),
    (["modes", "--params", "{tmp}/folder.toml"], 2, "folder.toml' is a folder"),
    (["modes", "--params", "{tmp}/bad.toml"], 2, "bad.toml is not valid TOML"),
    (["modes", "--params", "{tmp}/neg.toml"], 2, "sprung mass m_s must be > 0 [kg], got -230.0"),
    (["modes", "--params", "{tmp}/nan.toml"], 2, "k_sf"),
    (["modes", "--params", "{tmp}/text.toml"], 2, "k_sf"),
    (["modes", "--params", "{tmp}/extra.toml"], 2, "k_xyz"),
    (["modes", "--params", "{tmp}/quarter.toml"], 2, "holds parameters of model 'quarter_car'"),
    (["modes", "--params", "{tmp}/binary.toml"], 2, "binary.toml' is not UTF-8 text"),
    (["modes", "--params", "{tmp}/big.toml"], 2, "more than the 4 MiB"),
    (["modes", "--params", "/dev/zero"], 2, "'/dev/zero' is not a regular file"),
    (["modes", "--model", "quarter_car", "--params", "paper"], 2,
     "unknown quarter_car parameter set 'paper'"),
    (["equations", "--model", "x"], 2, "unknown model 'x'; valid:"),
    (["equations", "--params", "sport"], 2, "unrecognized arguments: --params sport"),
    (["params", "nosuch"], 2, "unknown motorcycle parameter set 'nosuch'"),
    (["params", "{tmp}/missing.toml"], 2, "does not exist"),
    (["params", "a", "b"], 2, "unrecognized arguments: b"),
    (["params", "--model", "tank"], 2, "unknown model 'tank'; valid:"),
    # bode: numbers, ranges, grids, outputs, caps
    (B + ["--points", "abc"], 2, "number of frequencies must be a whole number [-], got 'abc'"),
    (B + ["--points", "1.5"], 2, "must be a whole number"),
    (B + ["--points", "1"], 2, "number of frequencies must be >= 2 [-], got 1"),
    (B + ["--points", "-5"], 2, "must be >= 2 [-], got -5"),
    (B + ["--points", "nan"], 2, "number of frequencies must be finite"),
    (B + ["--points", "1e9"], 2, "more than --max-memory 2048 MiB"),
    (B + ["--points", "300000", "--max-memory", "1"], 2, "more than --max-memory 1 MiB"),
    (B + ["--points", "300000", "--max-time", "0.01"], 2, "more than --max-time 0.01 s"),
    (B + ["--fmin", "0"], 2, "lowest frequency f_min must be >= 1e-06 [Hz], got 0.0"),
    (B + ["--fmin", "-1"], 2, "must be >= 1e-06 [Hz], got -1.0"),
    (B + ["--fmin", "nan"], 2, "lowest frequency f_min must be finite [Hz]"),
    (B + ["--fmax", "inf"], 2, "highest frequency f_max must be finite [Hz]"),
    (B + ["--fmax", "1e300"], 2, "highest frequency f_max must be <= 1e+06 [Hz]"),
    (B + ["--fmax", "-1e300"], 2, "must be >= 1e-06 [Hz], got -1e+300"),
    (B + ["--fmin", "10", "--fmax", "1"], 2, "frequency band is inverted"),
    (B + ["--fmin", "5", "--fmax", "5"], 2, "frequency band is empty"),
    (B + ["--points", "10", "--points-per-decade", "10"], 2, "not allowed with argument"),
    (B + ["--points-per-decade", "0"], 2, "log-grid density must be >= 1"),
    (B + ["--speed", "0"], 2, "forward speed V must be > 0 [m/s], got 0.0"),
    (B + ["--speed", "-20"], 2, "forward speed V must be > 0 [m/s], got -20.0"),
    (B + ["--speed", "nan"], 2, "forward speed V must be finite [m/s]"),
    (B + ["--speed", "-inf"], 2, "forward speed V must be finite [m/s]"),
    (B + ["--speed", "abc"], 2, "forward speed V must be a number [m/s], got 'abc'"),
    (B + ["--speed"], 2, "expected one argument"),
    (B + ["--out", "bode.txt"], 2, "unknown figure type '.txt'"),
    (B + ["--out", "bode"], 2, "unknown figure type '(none)'"),
    (B + ["--out", "{tmp}/folder.toml"], 2, "unknown figure type '.toml'"),
    (B + ["--out", "{tmp}/nodir/bode.png"], 2, "does not exist"),
    (B + ["--db"], 2, "--db applies to the Bode plot"),
    (B + ["--outputs", "nosuch"], 2, "nosuch"),
    (B + ["--inputs", "nosuch"], 2, "nosuch"),
    (B + ["--max-memory", "0"], 2, "memory limit must be >= 1 [MiB], got 0.0"),
    (B + ["--max-time", "-1"], 2, "time limit must be > 0 [s], got -1.0"),
    (B + ["--model", "quarter_car", "--params", "{tmp}/neg.toml"], 2,
     "holds parameters of model 'motorcycle'"),
    # ride: roads, methods, bands, caps
    (R + ["--speed", "abc"], 2, "forward speed V must be a number [m/s], got 'abc'"),
    (R + ["--speed", "0"], 2, "forward speed V must be > 0 [m/s], got 0.0"),
    (R + ["--speed", "-1e-6"], 2, "forward speed V must be > 0 [m/s], got -1e-06"),
    (R + ["--speed", "nan"], 2, "forward speed V must be finite"),
    (R + ["--road-class", "Z"], 2, "unknown ISO 8608 road class 'Z'"),
    (R + ["--road-class", "D", "--gd-n0", "1e-3"], 2,
     "--road-class does not apply to a road given by --gd-n0"),
    (R + ["--bound", "lower", "--gd-n0", "1e-5"], 2,
     "--bound does not apply to a road given by --gd-n0"),
    (R + ["--gd-n0", "-1e-6"], 2, "road roughness Gd(n0) must be > 0 [m^3], got -1e-06"),
    (R + ["--gd-n0", "0"], 2, "road roughness Gd(n0) must be > 0 [m^3], got 0.0"),
    (R + ["--gd-n0", "nan"], 2, "road roughness Gd(n0) must be finite [m^3]"),
    (R + ["--gd-n0", "abc"], 2, "road roughness Gd(n0) must be a number [m^3], got 'abc'"),
    (R + ["--bound", "middle"], 2, "invalid choice: 'middle'"),
    (R + ["--road-class", "H", "--bound", "upper"], 2, "class H has no upper bound"),
    (R + ["--method", "guess"], 2, "unknown ride method 'guess'"),
    (R + ["--method", "lyapunov", "--fmin", "1"], 2,
     "--fmin does not apply to --method lyapunov; it is for --method spectral"),
    (R + ["--method", "lyapunov", "--out", "psd.png"], 2, "--out does not apply to --method"),
    (R + ["--pade-order", "5"], 2, "--pade-order does not apply to --method spectral"),
    (R + ["--method", "lyapunov", "--pade-order", "0"], 2, "Pade order must be >= 1"),
    (R + ["--method", "lyapunov", "--pade-order", "1000"], 2, "Pade order must be <= 40"),
    (R + ["--band", "1e-300", "1e300"], 2, "ride frequency band edge must be >= 1e-06 [Hz]"),
    (R + ["--band", "5", "1"], 2, "ride frequency band is inverted"),
    (R + ["--band", "1"], 2, "expected 2 arguments"),
    (R + ["--band", "1", "10", "--fmin", "2"], 2, "--band is the old spelling of --fmin"),
    (R + ["--fmin", "1e-6", "--fmax", "1e6", "--points-per-decade", "100000"], 2,
     "more than --max-memory"),
    (R + ["--points-per-decade", "5"], 2, "log-grid density must be >= 10"),
    (R + ["--points", "100"], 2, "unrecognized arguments: --points 100"),
    (R + ["--out", "psd.doc"], 2, "unknown figure type '.doc'"),
    (R + ["--params", "{tmp}/neg.toml"], 2, "sprung mass m_s must be > 0 [kg]"),
    # simulate: roads and their options, numbers, files, caps
    (S, 2, "the following arguments are required: --road"),
    (S + ["--road", "moon"], 2, "invalid choice: 'moon'"),
    (S + ["--road", "iso", "--height", "5"], 2,
     "--height does not apply to --road iso; it is for --road bump"),
    (SB + ["--road-class", "H"], 2, "--road-class does not apply to --road bump"),
    (SB + ["--seed", "3"], 2, "--seed does not apply to --road bump; it is for --road iso"),
    (S + ["--road", "iso", "--file", "x.csv"], 2, "--file does not apply to --road iso"),
    (S + ["--road", "sine", "--wavelength-start", "3"], 2,
     "--wavelength-start does not apply to --road sine; it is for --road sweep"),
    (S + ["--road", "file", "--x0", "1"], 2, "--x0 does not apply to --road file"),
    (S + ["--road", "file"], 2, "--road file needs --file PATH"),
    (S + ["--road", "file", "--file", "{tmp}/missing.csv"], 2, "it does not exist"),
    (S + ["--road", "file", "--file", "{tmp}/folder.toml"], 2, "not a regular file"),
    (S + ["--road", "file", "--file", "/dev/zero"], 2, "not a regular file"),
    (S + ["--road", "file", "--file", "{tmp}/bad.csv"], 2, "h is not a number, got 'abc'"),
    (S + ["--road", "file", "--file", "{tmp}/empty.csv"], 2, "empty.csv"),
    (S + ["--road", "iso", "--road-class", "Q"], 2, "unknown ISO 8608 road class 'Q'"),
    (S + ["--road", "iso", "--seed", "-1"], 2, "random seed must be >= 0"),
    (S + ["--road", "iso", "--seed", "1.5"], 2, "random seed must be a whole number"),
    (SB + ["--height", "nan"], 2, "feature height H must be finite [m]"),
    (SB + ["--height", "inf"], 2, "feature height H must be finite [m]"),
    (SB + ["--length", "0"], 2, "must be > 0 [m]"),
    (SB + ["--length", "-1"], 2, "must be > 0 [m]"),
    (S + ["--road", "sweep", "--wavelength-start", "0"], 2, "must be > 0 [m]"),
    (SB + ["--duration", "0"], 2, "simulation duration T must be > 0 [s], got 0.0"),
    (SB + ["--duration", "-1"], 2, "simulation duration T must be > 0 [s], got -1.0"),
    (SB + ["--duration", "19999"], 2, "more than --max-memory 2048 MiB"),
    (SB + ["--dt", "0"], 2, "time step dt must be > 0 [s], got 0.0"),
    (SB + ["--dt", "10"], 2, "must not exceed the simulation duration"),
    (SB + ["--dt", "1e-9"], 2, "shorten --duration or enlarge --dt"),
    (SB + ["--dt", "0.05"], 2, "dt"),
    (SB + ["--speed", "0"], 2, "forward speed V must be > 0 [m/s], got 0.0"),
    (SB + ["--speed", "-10"], 2, "forward speed V must be > 0 [m/s], got -10.0"),
    (SB + ["--nonlinear", "--duration", "1000"], 2, "more than --max-time 600 s"),
    (SB + ["--max-time", "0"], 2, "time limit must be > 0 [s], got 0.0"),
    (SB + ["--out", "run.txt"], 2, "unknown file type '.txt'; valid: .png, .pdf, .svg, .csv"),
    (SB + ["--out", "{tmp}/nodir/run.csv"], 2, "does not exist"),
    (SB + ["--out", "run.jpg"], 2, "unknown file type '.jpg'"),
    (SB + ["--params", "{tmp}/nan.toml"], 2, "k_sf"),
    # active
    (["active"], 2, "the following arguments are required: --controller"),
    (["active", "--controller", "pid"], 2, "invalid choice: 'pid'"),
    (A + ["--gain", "100"], 2, "--gain does not apply to --controller lqr"),
    (["active", "--controller", "skyhook", "--gain", "-5"], 2, "must be >= 0 [N s/m]"),
    (["active", "--controller", "skyhook", "--gain", "nan"], 2, "hook gain C must be finite"),
    (A + ["--speed", "0"], 2, "forward speed V must be > 0 [m/s], got 0.0"),
    (A + ["--road-class", "Z"], 2, "invalid choice: 'Z'"),
    (A + ["--out", "cmp.txt"], 2, "unknown figure type '.txt'"),
    (A + ["--plot", "cmp.txt"], 2, "unknown figure type '.txt'"),
    (A + ["--out", "a.png", "--plot", "b.png"], 2, "--plot is the old spelling of --out"),
    (A + ["--params", "{tmp}/neg.toml"], 2, "sprung mass m_s must be > 0 [kg]"),
    (A + ["--params", "{tmp}/missing.toml"], 2, "does not exist"),
    # report
    (P + ["--out", "{tmp}/plain.txt"], 2, "exists and is not a folder"),
    (P + ["--out", "{tmp}/foreign"], 2, "holds files motovert did not write"),
    (P + ["--out", "{tmp}/theirs", "--force"], 2,
     "report.html was not written by motovert (or was changed since); it is kept"),
    (P + ["--out", "/proc/motovert-report"], 2, "cannot write the report folder"),
    (P + ["--speed", "0"], 2, "forward speed V must be > 0 [m/s], got 0.0"),
    (P + ["--speed", "abc"], 2, "forward speed V must be a number"),
    (P + ["--params", "{tmp}/missing.toml"], 2, "does not exist"),
    (P + ["--params", "nosuch"], 2, "unknown quarter_car parameter set 'nosuch'"),
    # study
    (["study"], 2, "the following arguments are required: --samples, --vary"),
    (["study", "--samples", "0", "--vary", "k_sf=normal:1:2"], 2,
     "number of samples must be >= 1 [-], got 0"),
    (["study", "--samples", "9", "--vary", "k_sf=normal:1:0"], 2,
     "distribution 'normal:1:0' of k_sf (form normal:MEAN:STD): STD must be > 0, got 0"),
    (["study", "--samples", "9", "--vary", "k_sf=normal:1:2", "--method", "halton"], 2,
     "unknown sampling method (--method) 'halton'; valid: 'random', 'lhs', 'sobol'"),
    (["study", "--samples", "9", "--vary", "k_sf=normal:1:2", "--road-class", "Z"], 2,
     "unknown ISO 8608 road class 'Z'"),
    (["study", "--samples", "9", "--vary", "k_sf=normal:1:2", "--seed", "-1"], 2,
     "seed must be >= 0 [-], got -1"),
    (["study", "--samples", "1e12", "--vary", "k_sf=normal:1:2"], 2,
     "more than --max-memory 2048 MiB"),
    (["study", "--samples", "9", "--vary", "m_s=uniform:-2:-1"], 2,
     "sprung mass m_s must be > 0 [kg], but uniform:-2:-1 gives no such value"),
    # sensitivity
    (["sensitivity", "--speed", "0"], 2, "forward speed V must be > 0 [m/s], got 0.0"),
    (["sensitivity", "--road-class", "Z"], 2, "unknown ISO 8608 road class 'Z'"),
    (["sensitivity", "--params", "{tmp}/nan.toml"], 2, "k_sf"),
    (["sensitivity", "--out", "s.txt"], 2, "unknown figure type '.txt'"),
    # tune
    (["tune", "--vary", "k_sf,k_xx"], 2, "unknown motorcycle parameter(s) to vary: 'k_xx'"),
    (["tune", "--bounds", "k_sf=3e4:2e4"], 2, "bounds of k_sf must have LO < HI [N/m]"),
    (["tune", "--bounds", "k_sf=nan:3e4"], 2, "lower bound of k_sf must be finite [N/m]"),
    (["tune", "--stroke-front", "-0.1"], 2, "usable front stroke must be > 0 [m], got -0.1"),
    (["tune", "--stroke-rear", "nan"], 2, "usable rear stroke must be finite [m], got nan"),
    (["tune", "--params", "{tmp}/neg.toml"], 2, "sprung mass m_s must be > 0 [kg]"),
    (["tune", "--model", "half_car"], 2, "half_car has no tyres"),
]


def _id(case):
    return " ".join(case[0]) or "(nothing)"


def test_the_corpus_is_large_and_covers_every_subcommand():
    from motovert.cli import SUBCOMMANDS

    assert len(CASES) >= 90
    assert {c[0][0] for c in CASES if c[0] and c[0][0] in SUBCOMMANDS} == set(SUBCOMMANDS)


@pytest.mark.parametrize(("argv", "status", "fragment"), CASES, ids=[_id(c) for c in CASES])
def test_hostile_input_gives_one_line(hostile, capsys, argv, status, fragment):
    before = _snapshot(hostile)
    argv = [a.replace("{tmp}", str(hostile)) for a in argv]
    code = main(argv)
    out, err = capsys.readouterr()
    lines = err.splitlines()
    assert code == status, err
    assert len(lines) == 1, err
    assert "Traceback" not in err
    assert fragment.replace("{tmp}", str(hostile)) in lines[0]
    assert out == ""
    assert _snapshot(hostile) == before  # nothing written, nothing replaced


# ------------------------------------------------------- failures from deep numerical code


def _raising(exc):
    def run(args):
        raise exc

    return run


@pytest.mark.parametrize(("exc", "status", "fragment"), [
    (OverflowError("(34, 'Numerical result out of range')"), 1,
     "failed numerically (OverflowError"),
    (ZeroDivisionError("float division by zero"), 1, "failed numerically (ZeroDivisionError"),
    (FloatingPointError("overflow encountered in multiply"), 1, "FloatingPointError"),
    (RuntimeWarning("overflow encountered in square"), 1, "RuntimeWarning"),
    (MemoryError(), 1, "out of memory"),
    (RecursionError("maximum recursion depth exceeded"), 1, "RecursionError"),
    (KeyError("oops"), 70, "internal error: KeyError: 'oops' (please report)"),
    (ValueError("line 1\nline 2"), 70, "internal error: ValueError: line 1 line 2"),
])
def test_failures_from_deep_code_are_one_line(monkeypatch, capsys, exc, status, fragment):
    import motovert.cli.modes as modes

    monkeypatch.setattr(modes, "run", _raising(exc))
    code = main(["modes", "--params", "sport"])
    err = capsys.readouterr().err
    assert code == status and len(err.splitlines()) == 1 and fragment in err
    assert "Traceback" not in err
    if status == 1 and not isinstance(exc, MemoryError):
        assert "with --params sport" in err  # the inputs that made it fail are named


def test_library_exceptions_count_as_numerical(monkeypatch, capsys):
    import numpy as np
    import sympy

    import motovert.cli.modes as modes

    for exc in (np.linalg.LinAlgError("Singular matrix"),
                sympy.polys.polyerrors.PolynomialError("not a polynomial")):
        monkeypatch.setattr(modes, "run", _raising(exc))
        assert main(["modes"]) == 1
        err = capsys.readouterr().err
        assert len(err.splitlines()) == 1 and type(exc).__name__ in err


def test_a_numpy_overflow_warning_becomes_an_error(monkeypatch, capsys):
    import numpy as np

    import motovert.cli.modes as modes

    def run(args):
        np.exp(np.array([1000.0]))  # RuntimeWarning: overflow encountered in exp
        print("not reached")

    monkeypatch.setattr(modes, "run", run)
    assert main(["modes"]) == 1
    out, err = capsys.readouterr()
    assert out == "" and len(err.splitlines()) == 1 and "overflow encountered in exp" in err


def test_interrupt_in_process(monkeypatch, capsys):
    import motovert.cli.modes as modes

    monkeypatch.setattr(modes, "run", _raising(KeyboardInterrupt()))
    assert main(["modes"]) == 130
    assert capsys.readouterr().err == "motovert modes: interrupted\n"


def test_broken_stdout_does_not_stop_the_work(monkeypatch, capsys):
    import motovert.cli.modes as modes

    done = []

    def run(args):
        from motovert.cli import emit

        emit(args, {}, "first")  # the reader has gone
        done.append(True)  # ... and the work goes on

    def broken(*args, **kwargs):
        raise BrokenPipeError(32, "Broken pipe")

    monkeypatch.setattr(modes, "run", run)
    monkeypatch.setattr("builtins.print", broken)
    assert main(["modes"]) == 0
    assert done == [True]


# --------------------------------------------------------------------------- one CLI style


def test_version(capsys):
    import motovert

    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"motovert {motovert.__version__}"


def test_cli_model_names_are_the_library_s():
    from motovert.cli.common import MODELS
    from motovert.models import MODELS as LIBRARY

    assert MODELS == LIBRARY


def test_one_default_speed_and_bump(capsys):
    from motovert._defaults import DEFAULT_BUMP, DEFAULT_SPEED_M_S
    from motovert.active.compare import DEFAULT_BUMP as ACTIVE_BUMP
    from motovert.cli.simulate import DEFAULTS
    from motovert.report.sections import Context

    assert tuple(ACTIVE_BUMP) == tuple(DEFAULT_BUMP) == DEFAULTS["bump"]
    ctx = Context(model=None, params=None)
    assert (ctx.speed, ctx.bump_height, ctx.bump_length) == (
        DEFAULT_SPEED_M_S, DEFAULT_BUMP.height_m, DEFAULT_BUMP.length_m)
    for command in ("ride", "simulate", "report", "active"):
        assert main([command, "--help"]) == 0
        text = " ".join(capsys.readouterr().out.split())
        assert f"(default {DEFAULT_SPEED_M_S:g})" in text, command
    for command in ("bode", "ride"):  # the same frequency options
        assert main([command, "--help"]) == 0
        text = capsys.readouterr().out
        assert all(o in text for o in ("--fmin", "--fmax", "--points-per-decade")), command


def test_a_parameter_file_is_reported_as_that_file(hostile, capsys):
    path = hostile / "stiff.toml"
    path.write_text(get_model("motorcycle").params("sport").to_toml()
                    .replace("k_sf = 20000.0", "k_sf = 26000.0"))
    assert main(["modes", "--params", str(path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["params"] == "stiff.toml"
    assert main(["modes", "--params", str(path)]) == 0
    assert "(stiff.toml)" in capsys.readouterr().out


@pytest.mark.parametrize("argv", [
    ["ride", "--speed", "abc"], ["ride", "--gd-n0", "-1e-6"], ["ride", "--out", "psd.doc"],
    ["ride", "--road-class", "D", "--gd-n0", "1e-3"], ["ride", "--band", "1e-300", "1e300"],
    ["simulate", "--road", "iso", "--height", "5"], ["simulate", "--road", "bump", "--out",
                                                     "run.txt"],
    ["simulate", "--road", "bump", "--duration", "19999"],
    ["simulate", "--road", "bump", "--nonlinear", "--duration", "1000"],
    ["bode", "--points", "1e9"], ["bode", "--out", "bode.txt"], ["bode", "--db"],
    ["active", "--controller", "lqr", "--out", "x.txt"],
    ["active", "--controller", "lqr", "--gain", "3"],
    ["report", "--speed", "0"], ["report", "--out", "{tmp}/foreign"],
    ["modes", "--params", "{tmp}/missing.toml"],
])
def test_options_are_refused_before_any_model_is_built(hostile, capsys, monkeypatch, argv):
    import motovert.models

    def no_model(*args, **kwargs):
        raise AssertionError("a model was built before the options were checked")

    monkeypatch.setattr(motovert.models, "get_model", no_model)
    monkeypatch.setattr(motovert.models, "as_model", no_model)
    code = main([a.replace("{tmp}", str(hostile)) for a in argv])
    err = capsys.readouterr().err
    assert code == 2 and len(err.splitlines()) == 1 and "internal error" not in err, err
