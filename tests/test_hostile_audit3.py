"""Hostile-input audit, round 3: inputs that rounds 1 and 2 (tests/test_hostile_*.py) let
through.

Each case used to end in a generic "failed numerically" line, an internal error, raw
control characters on the terminal or a user's file replaced; now it is bad input,
refused in one line that names the culprit, its unit and the valid range.
"""

import json

import pytest
from test_hostile_audit2 import GRAPH

from motovert.cli import main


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


# ------------------------------------------------- suspension curves beyond the float range


@pytest.mark.parametrize(("table", "message"), [
    # the slope (-1e308 - 0) / (-1e-308 - 0) overflows: it was "the computation failed
    # numerically (RuntimeWarning: overflow encountered in divide)"
    ("deflection = [-1e-308, 0, 1e-308]\nforce = [-1e308, 0, 1e308]\n",
     "curves.spring_front: the slope of segment 1 (deflection -1e-308 to 0 m, force -1e+308 "
     "to 0 N) must be finite [N per m]: it overflows double precision (1.8e308)"),
    # a 400-digit TOML integer: "failed numerically (OverflowError: int too large to
    # convert to float)"
    ("deflection = [-1, 0, 1]\nforce = [-1, 0, 1" + "0" * 400 + "]\n",
     "curves.spring_front.force must be finite [N]: value 3 is an integer beyond the float "
     "range (1.8e308)"),
    # slopes 1e308 and 1.7e308 are finite, their sum is not: the tangent k_sf was inf and
    # blamed on "k_sf must be finite [N/m], got inf"; now the stiffness guard names it
    ("deflection = [-1, 0, 1]\nforce = [-1e308, 0, 1.7e308]\n",
     "the most extreme value is k_sf = 1.35e+308 [N/m]"),
])
def test_a_curve_beyond_the_float_range_is_bad_input(tmp_path, capsys, table, message):
    path = tmp_path / "curve.toml"
    path.write_text(_sport_bike() + "[curves.spring_front]\n" + table)
    assert message in _one_line(capsys, ["modes", "--params", str(path)])


def test_a_steep_but_finite_curve_keeps_its_slopes():
    from motovert.suspension.curves import Curve

    # (1e300 - 0) / (1 - 0): large, finite, kept exactly (the stiffness guard judges it)
    c = Curve("damper", [-1.0, 0.0, 1.0], [-1.0, 0.0, 1e300])
    assert c.slopes == (1.0, 1e300) and c.tangent() == 0.5 + 0.5e300


# ---------------------------------------------------- a measured road beyond the float range


@pytest.mark.parametrize(("rows", "message"), [
    # a height of 1e300 m: "failed numerically (RuntimeWarning: overflow encountered in
    # square)"; the bump, step and sine were bounded to 1e6 m in round 2, a file was not
    ("0,0\n1,1e300\n2,0\n", "road profile file 'road.csv', line 3: h must be between -1e+06 "
                            "and 1e+06 [m], got 1e+300"),
    # 1e6 m over the smallest double: the grade (the road's slope) is inf
    ("0,0\n5e-324,1e6\n2,0\n", "road profile file 'road.csv': Samples grade between x[0] = "
                               "0.0 and x[1] = 5e-324 [m] overflows double precision"),
])
def test_a_road_file_beyond_the_float_range_is_bad_input(tmp_path, capsys, monkeypatch, rows,
                                                         message):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "road.csv").write_text("x,h\n" + rows)
    err = _one_line(capsys, ["simulate", "--road", "file", "--file", "road.csv", "--json"])
    assert message in err and "failed numerically" not in err


def test_samples_heights_are_bounded_in_the_library():
    from motovert.errors import InputError
    from motovert.profiles import Samples

    with pytest.raises(InputError, match=r"Samples height h\[1\] must be between -1e\+06 and "
                                         r"1e\+06 \[m\], got -1.5e\+06"):
        Samples([0.0, 1.0], [0.0, -1.5e6])
    assert Samples([0.0, 1.0], [0.0, -1e6]).h[1] == -1e6  # the limit itself is a road


# ------------------------------------------------------ the environment the report reads


@pytest.mark.parametrize("value", ["²", "abc", "-3", "2.5"])
def test_a_bad_figure_jobs_setting_is_refused(tmp_path, capsys, monkeypatch, value):
    # "²" passes str.isdigit() and failed int(): "internal error: ValueError" (exit 70);
    # the others were ignored silently and the report used every core
    monkeypatch.setenv("MOTOVERT_FIGURE_JOBS", value)
    err = _one_line(capsys, ["report", "--model", "quarter_car", "--out",
                             str(tmp_path / "out")])
    assert ("environment variable MOTOVERT_FIGURE_JOBS must be a whole number >= 0 "
            f"[processes] (0 or 1: draw every figure in this process), got {value!r}") in err
    assert not (tmp_path / "out").exists()


def test_figure_jobs_accepts_whole_numbers(monkeypatch):
    from motovert.report.rendering import _cores, _jobs_setting

    for text, jobs in ((" 3 ", 3), ("0", 0), ("", _cores())):
        monkeypatch.setenv("MOTOVERT_FIGURE_JOBS", text)
        assert _jobs_setting() == jobs


# ------------------------------------------------------------- figures written atomically


def test_a_figure_onto_a_fifo_is_refused_and_the_fifo_kept(tmp_path, capsys):
    import os
    import stat

    target = tmp_path / "bode.png"
    os.mkfifo(target)
    # the figure was drawn into a temporary file and renamed over the FIFO (or over a
    # link to /dev/null): the user's special file was gone, exit 0
    err = _one_line(capsys, ["bode", "--points", "20", "--out", str(target)])
    assert f"cannot write --out '{target}': it is a FIFO (named pipe), not a regular file" in err
    assert stat.S_ISFIFO(os.lstat(target).st_mode)
    assert [p.name for p in tmp_path.iterdir()] == ["bode.png"]  # no temporary left


def test_a_figure_never_deletes_a_file_named_like_its_temporary(tmp_path, capsys):
    import os

    # the temporary was always ".<stem>.<pid>.tmp.<suffix>", deleted after the rename
    mine = tmp_path / f".bode.{os.getpid()}.tmp.png"
    mine.write_text("the user's own file")
    assert main(["bode", "--points", "20", "--out", str(tmp_path / "bode.png")]) == 0
    capsys.readouterr()
    assert mine.read_text() == "the user's own file"
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([mine.name, "bode.png"])
    assert (tmp_path / "bode.png").read_bytes().startswith(b"\x89PNG")


# ------------------------------------------------ the planar bike refused before any work


def test_the_ride_gradient_refuses_a_planar_model_first():
    from types import SimpleNamespace

    from motovert.analysis.ride_gradient import RideGradient
    from motovert.errors import InputError

    # sensitivity --model motorcycle_inplane did 30 s of modal work (the gradient was
    # made before it, but asked for the derivatives only after it) and then refused;
    # a stand-in planar model shows the refusal comes before anything is read of it
    planar = SimpleNamespace(name="motorcycle_inplane", graph=SimpleNamespace(planar=True))
    with pytest.raises(InputError, match="parameter derivatives of outputs .* need the "
                                         "symbolic outputs of a vertical model; "
                                         "motorcycle_inplane is planar"):
        RideGradient(planar)


# ---------------------------------------------------------- names from a file are not markup


def test_a_coordinate_name_is_text_in_the_report_maths():
    import sympy as sp

    from motovert.report.maths import equation_rows, to_mathml

    # a graph file's coordinate (or its default "z_<node>") became raw markup in the
    # report's MathML, so a node named "U<img src=x onerror=alert(1)>" ran script
    name = "z_U<img src=x onerror=alert(1)>"
    t = sp.Symbol("t")
    z = sp.Function(name)(t)
    html = equation_rows([sp.Eq(sp.Symbol("m") * z.diff(t, 2), -sp.Symbol("k") * z)], t)
    html += to_mathml(sp.Matrix([sp.Symbol(name), sp.Symbol("a&b")]))
    assert "<img" not in html and "a&b" not in html
    # the name is still split into its base and subscript, now as text
    assert "<mi>z</mi><mi>U&lt;img src=x onerror=alert(1)&gt;</mi>" in html
    assert "<mi>a&amp;b</mi>" in html
    assert to_mathml(sp.Symbol("z_s")) == "<msub><mi>z</mi><mi>s</mi></msub>"  # unchanged


def _one_mass_graph(node="A", coordinate="z"):
    return {"ground": "Q", "nodes": ["P", node], "edges": [
        {"name": "N", "type": "motion_driver", "tail": "Q", "head": "P", "input": "road"},
        {"name": "M", "type": "mass", "tail": "Q", "head": node, "m": 1.0,
         "coordinate": coordinate},
        {"name": "K", "type": "spring", "tail": "P", "head": node, "k": 1.0}]}


@pytest.mark.parametrize(("spec", "message"), [
    # printed raw in every table of modes, bode, ride ... (ESC [31m turned the terminal red)
    (_one_mass_graph(node="A\x1b[31m"), "a node needs a non-empty name, got 'A\\x1b[31m' "),
    # a '$' pair is mathtext in every figure label: "internal error: ValueError: ... "
    # ParseSyntaxException" from bode --out
    (_one_mass_graph(coordinate="z$x^$"), "mass 'M': coordinate must be a name, got 'z$x^$' "),
])
def test_graph_names_are_printable_text_without_dollars(spec, message):
    from motovert.errors import GraphError
    from motovert.graph import LinearGraph

    with pytest.raises(GraphError) as info:
        LinearGraph.from_dict(spec)
    assert message in str(info.value)
    assert str(info.value).endswith("(a name is printable text without '$': a newline or an "
                                    "escape sequence would rewrite the terminal, a '$' "
                                    "starts mathtext in a figure label)")
    LinearGraph.from_dict(_one_mass_graph(node="A é", coordinate="z_é"))  # unicode is fine


def test_a_dollar_in_a_file_name_is_a_character_in_the_figures(tmp_path, capsys):
    # a legal file name: its "$x^$" was parsed as mathtext in the figure's title and
    # "internal error: ValueError: ... ParseSyntaxException" stopped bode, simulate,
    # active, sensitivity --out and the report
    params = tmp_path / "a$x^$.toml"
    params.write_text(_sport_bike())
    out = tmp_path / "bode.png"
    assert main(["bode", "--params", str(params), "--points", "20", "--out", str(out)]) == 0
    capsys.readouterr()
    assert out.read_bytes().startswith(b"\x89PNG")


def test_the_report_draws_a_dollar_as_text():
    import base64

    from matplotlib.figure import Figure

    from motovert.report.rendering import encode_figure

    fig = Figure()
    fig.add_subplot().set_title("modes of a$x^$.toml")
    svg = base64.b64decode(encode_figure(fig, 72)).decode()
    assert "modes of a$x^$.toml" in svg  # the text as written (svg.fonttype none)


# ------------------------------------------------------------ a simulation CSV stays a table

#: Round 2's quarter-car graph file, its weight and body mass filled in.
QUARTER_CAR = GRAPH.replace("WEIGHT", "-m_s*g").replace("MASS", "155.0")


def test_a_simulation_csv_quotes_a_name_with_a_comma(tmp_path, capsys):
    import csv

    model = tmp_path / "qc.toml"
    model.write_text(QUARTER_CAR.replace('coordinate = "z_u"', 'coordinate = \'z,u"q\''))
    out = tmp_path / "run.csv"
    # the coordinate z,u"q split its header cell in two: 27 header cells over 26 columns
    assert main(["simulate", "--model", str(model), "--road", "bump", "--duration", "0.1",
                 "--out", str(out)]) == 0
    capsys.readouterr()
    header, first = list(csv.reader(out.read_text(encoding="utf-8").splitlines()))[:2]
    assert len(header) == len(first)
    assert header[4:6] == ['z,u"q [m]', 'z,u"q_dot [m/s]']


# ----------------------------------------------------------- a study the machine cannot hold


def test_a_library_study_refuses_more_samples_than_memory():
    from motovert import study
    from motovert.errors import InputError

    # the command line estimates its memory (--max-memory); the library drew 10**12
    # samples until the operating system killed the process
    with pytest.raises(InputError, match=r"number of samples must be <= 10000000 \[-\] \(each "
                                         r"keeps its metrics in memory, about 200 B\), got "
                                         r"1000000000000"):
        study.run_study("quarter_car", vary={"k_s": study.Normal(2e4, 1e3)}, samples=10**12)


# ------------------------------------------------------ keyword options a designer never takes


@pytest.mark.parametrize(("options", "message"), [
    # "TypeError: lqr_design() got an unexpected keyword argument 'controllers'"
    ({"controllers": ["lqr"]}, "unknown option(s) 'controllers' of controller 'lqr'; valid: "
                               "weights"),
    ({"controller": "skyhook", "weights": {}}, "unknown option(s) 'weights' of controller "
                                               "'skyhook'; valid: gain"),
])
def test_compare_names_an_option_its_controller_does_not_take(options, message):
    from motovert.active import compare
    from motovert.errors import InputError

    with pytest.raises(InputError) as info:
        compare("quarter_car", **options)
    assert str(info.value) == message


def test_simulate_names_an_option_of_the_other_integration():
    from motovert.errors import InputError
    from motovert.profiles import CosineBump
    from motovert.simulate import simulate

    # "TypeError: simulate_linear() got an unexpected keyword argument 'rtol'"
    with pytest.raises(InputError, match=r"^unknown option\(s\) 'rtol' of the linear "
                                         r"simulation; valid: substeps, check_dt, refine, "
                                         r"max_memory$"):
        simulate("quarter_car", road=CosineBump(0.03, 0.5), speed=10.0, duration=0.1,
                 rtol=1e-3)


def test_a_study_with_no_metric_says_why_it_has_no_histogram(tmp_path, capsys):
    # every draw beyond the float range fails; the error was "no metrics to plot"
    err = _one_line(capsys, ["study", "--samples", "4", "--seed", "1", "--vary",
                             "k_sf=normal:1e308:1e308", "--out", str(tmp_path / "h.png")])
    assert err.strip().endswith("no metrics to plot: 4 of the 4 samples failed (too extreme "
                                "for double precision: 4)")


# ------------------------------------------------------------- main() called with a NUL byte


@pytest.mark.parametrize("argv", [["modes", "--model", "a\x00b.toml"],
                                  ["report", "--out", "a\x00b"]])
def test_an_argument_with_a_nul_is_bad_input(capsys, argv):
    # no shell can pass one, main([...]) can: "internal error: ValueError: embedded null
    # byte" (exit 70)
    err = _one_line(capsys, argv)
    assert f"argument 3 ({argv[2]!r}) holds a NUL character" in err and "\x00" not in err


# ------------------------------------------------------------- a graph too large to formulate


@pytest.mark.parametrize(("spec", "message"), [
    # 300 000 declared nodes: declared in quadratic time, it never finished
    ({"ground": "Q", "nodes": [f"n{i}" for i in range(300_000)]},
     "a graph spec holds at most 500 nodes besides the ground [-] (its symbolic formulation "
     "grows faster than the graph: 1000 edges take a minute), got 300000"),
    # a chain of 500 masses (1001 edges) took a minute for its modes; a 4 MiB file hours
    ({"ground": "Q", "edges": [{}] * 1001}, "a graph spec holds at most 500 edges [-]"),
])
def test_a_graph_spec_too_large_to_formulate_is_refused(spec, message):
    from motovert.errors import GraphError
    from motovert.graph import LinearGraph

    with pytest.raises(GraphError) as info:
        LinearGraph.from_dict(spec)
    assert message in str(info.value)


def test_a_graph_file_set_name_that_would_rewrite_the_terminal_is_refused(tmp_path, capsys):
    path = tmp_path / "qc.toml"
    path.write_text(QUARTER_CAR.replace("[sets.base]", '[sets."b\\u001b[31m"]'))
    # "modes of qc (b<ESC>[31m)" headed the table and turned the terminal red
    err = _one_line(capsys, ["modes", "--model", str(path)])
    assert ("model 'qc': a parameter set name must be printable text of at most 200 "
            "characters (no newlines or control characters), got 'b\\x1b[31m'") in err


# ------------------------------------------------- an invalid result says so in its figure


def test_the_figure_of_an_invalid_linear_run_says_so():
    from motovert.profiles import CosineBump
    from motovert.simulate import simulate

    # the text, the JSON and the report said INVALID; --out FILE.png only shaded the
    # lift-off, a figure that looked like a result
    run = simulate("motorcycle", road=CosineBump(0.03, 0.5, x0=1.0), speed=20.0,
                   duration=0.3)
    assert not run.valid
    title = run.plot().get_suptitle()
    assert title.endswith(f"\nINVALID past t = {run.first_lift_off_time:.4f} s: a tyre lifts "
                          "off, which the linear model cannot represent")
    valid = simulate("motorcycle", road=CosineBump(0.001, 0.5, x0=1.0), speed=20.0,
                     duration=0.3)
    assert valid.valid and "INVALID" not in valid.plot().get_suptitle()


def test_control_characters_in_a_name_are_escaped_on_standard_output(tmp_path, capsys):
    # the set is named after its file: a stem holding ESC [2J (clear the screen) went raw
    # into the table headings on the terminal
    path = tmp_path / "set\x1b[2J.toml"
    path.write_text(_sport_bike())
    assert main(["modes", "--params", str(path)]) == 0
    out = capsys.readouterr().out
    assert "set\\x1b[2J" in out and "\x1b" not in out
    assert main(["modes", "--params", str(path), "--json"]) == 0
    text = capsys.readouterr().out
    assert "\x1b" not in text  # JSON writes it \u001b, and it reads back as itself
    assert json.loads(text)["params"] == "set\x1b[2J.toml"


def test_a_dollar_in_a_set_name_draws_as_text_in_a_library_users_figure(tmp_path):
    # the CLI and the report draw every text plain; a user who saves a result's figure
    # themselves met mathtext in the titles that name the set: "a$x^$" stopped savefig
    import io

    from motovert.frequency import transmissibility
    from motovert.modal import modal_analysis
    from motovert.models import get_model
    from motovert.plotting import mode_shape_vehicle_plot, pole_map_plot, vehicle_geometry
    from motovert.profiles import CosineBump
    from motovert.ride import ride_response
    from motovert.simulate import simulate

    path = tmp_path / "a$x^$.toml"
    path.write_text(_sport_bike())
    modes = modal_analysis("motorcycle", str(path))
    figures = [modes.plot(), pole_map_plot(modes),
               mode_shape_vehicle_plot(modes, vehicle_geometry(get_model("motorcycle"),
                                                               str(path))),
               transmissibility("motorcycle", str(path)).plot(),
               ride_response("motorcycle", str(path)).plot(),
               simulate("motorcycle", str(path), road=CosineBump(0.01, 0.5), speed=10.0,
                        duration=0.5).plot()]
    for fig in figures:
        fig.savefig(io.BytesIO(), format="png")  # was: ValueError from the mathtext parser
