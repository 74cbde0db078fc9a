"""The report's prose and numeric matrices as a reader sees them: no raw reST markup, no
floating-point round-off shown as a number, no two graph nodes drawn on top of each other."""

import itertools

import numpy as np
import pytest

from motovert.report.html import prose
from motovert.report.sections import ROUNDOFF, without_roundoff


@pytest.mark.parametrize("text, html", [
    ("elements (:mod:`motovert.graph.planar_elements`), in", "elements (<code>motovert.graph."
     "planar_elements</code>), in"),
    ("see :func:`~motovert.models.get_model`", "see <code>motovert.models.get_model</code>"),
    ("the slider *measures* z", "the slider <em>measures</em> z"),
    ("``road_front`` input", "<code>road_front</code> input"),
    # arithmetic and products are not emphasis; HTML is escaped first
    ("m * g and a<b, z_s*2", "m * g and a&lt;b, z_s*2"),
])
def test_prose_renders_inline_markup(text, html):
    assert prose(text) == html


def test_prose_of_every_model_sketch_leaves_no_markup():
    from motovert.models import BUILTIN_MODELS, get_model

    for name in BUILTIN_MODELS:
        out = prose(get_model(name).sketch)
        assert ":mod:" not in out and ":func:" not in out and "``" not in out, name


def test_roundoff_is_judged_in_mass_normalised_units():
    # A rotation row (I = 60 kg m^2) and a translation row (m = 20 kg): E[0, 1] = 2e-11 N m/m
    # is 2e-11 / sqrt(60) against 1.9e5 / sqrt(20) -- round-off; 1e-3 is not.
    inertia = [60.0, 20.0]
    E = np.array([[1e-3, -2.1e-11], [0.0, 1.9e5]])
    np.testing.assert_array_equal(without_roundoff(E, inertia, square=False),
                                  [[1e-3, 0.0], [0.0, 1.9e5]])
    # square matrices scale columns as rows: K_01 / sqrt(M_00 M_11)
    K = np.array([[2e4, 1e-13], [1e-13, 2e5]])
    assert without_roundoff(K, inertia, square=True)[0, 1] == 0.0
    K[0, 1] = K[1, 0] = 2e4 * ROUNDOFF * 100
    np.testing.assert_array_equal(without_roundoff(K, inertia, square=True), K)
    # an all-zero matrix stays as it is
    np.testing.assert_array_equal(without_roundoff(np.zeros((2, 2)), inertia, square=True), 0)


@pytest.mark.parametrize("name", ["motorcycle_inplane", "motorcycle_inplane_rider"])
def test_inplane_graph_figure_nodes_are_apart(name):
    # Node markers are drawn ~0.05 layout units wide at the report's size: 0.15 apart
    # leaves room for the labels beside them.
    from motovert.models import get_model

    model = get_model(name)
    assert set(model.layout) == set(model.graph.nodes)
    for (a, pa), (b, pb) in itertools.combinations(model.layout.items(), 2):
        assert np.hypot(pa[0] - pb[0], pa[1] - pb[1]) >= 0.15, (a, b)


@pytest.mark.parametrize("speed", [1e-9, 1e300])
def test_a_speed_the_bump_run_cannot_hold_is_refused_before_any_work(speed):
    from motovert.errors import InputError
    from motovert.models import get_model
    from motovert.report.sections import Context

    model = get_model("quarter_car")
    with pytest.raises(InputError, match=r"forward speed V = .* m/s is out of the report's "
                                         r"range: the bump run would not fit \(duration T"):
        Context(model, model.params(), speed=speed).check_bump_grid()


def test_a_section_whose_analysis_does_not_apply_says_so_and_the_report_stands(tmp_path,
                                                                               capsys):
    """An undamped quarter car (c_s = c_t = 0) has modes but no random-road RMS: the ride,
    active and tuning sections say why they are empty (the message of the analysis
    itself), the summary flags them, the other sections are computed, and the CLI writes
    the report (exit 0) naming the sections it could not compute."""
    from motovert.cli import main
    from motovert.models import get_model
    from motovert.report import build_report

    pset = get_model("quarter_car").params("sport").replace(c_s=0.0)
    html, data = build_report("quarter_car", pset)
    assert {"ride", "active"} <= set(data["not_computed"])
    assert data["not_computed"] == [a for a, d in data["sections"].items()
                                    if "not_computed" in d]
    reason = data["sections"]["ride"]["not_computed"]
    assert "undamped mode" in reason and "no finite RMS" in reason
    assert "modes" in data["sections"] and "not_computed" not in data["sections"]["modes"]
    assert "Not computed for this set: quarter_car has an undamped mode" in html
    flagged = {s["section"]: s["html"] for s in data["summary"]}
    assert flagged["ride"].startswith("<span class='warn'>not computed for this set:")
    assert "(\u03b6 0.00)" in flagged["modes"]  # round-off damping is 0.00, not -0.00
    path = tmp_path / "undamped.toml"
    path.write_text(pset.to_toml(), encoding="utf-8")
    assert main(["report", "--model", "quarter_car", "--params", str(path),
                 "--out", str(tmp_path / "out")]) == 0
    out = capsys.readouterr().out
    assert "section(s) not computed for this set: ride, active" in out
    assert (tmp_path / "out" / "report.html").is_file()
