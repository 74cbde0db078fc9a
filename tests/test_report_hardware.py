"""The report's suspension-hardware section and ``motovert report --linearise``.

The numbers are checked as a reader sees them (the HTML parsed, each cell found by its
row label and column heading, as in tests/test_report.py) against the functions that
compute them: :func:`equivalent_linearisation` called here on the same set, road and
speed, and the set's own tangents.  To keep the suite fast the report is built with
three of its sections (parameters, hardware, modes: the modes show that the linear
sections analyse the linearised set); the other sections run on the same ``ctx.params``.
"""

import json

import pytest
from html_checks import Page, number, problems

import motovert.report as report
from motovert.cli import main
from motovert.modal import modal_analysis
from motovert.models import get_model
from motovert.models.parameters import ParameterSet
from motovert.suspension.equivalent import equivalent_linearisation

QC = """m_s = 118.0
m_u = 22.0
k_s = 24000.0
k_t = 190000.0
[curves.damper_rear]
velocity = [-1.5, -0.3, 0.0, 0.3, 1.5]
force = [-800.0, -450.0, 0.0, 1200.0, 2400.0]
[bump_stops.rear]
clearance = 0.01
k = 200000.0
"""


@pytest.fixture
def few_sections(monkeypatch):
    keep = ("parameters", "hardware", "modes")
    monkeypatch.setattr(report, "SECTIONS", [s for s in report.SECTIONS if s[0] in keep])


def _same(cell, value):
    """The cell holds ``value`` exactly and prints it to 4 significant digits."""
    assert float(cell["value"]) == pytest.approx(value, rel=1e-12, abs=1e-300)
    assert number(cell["text"]) == pytest.approx(value, rel=5e-4, abs=1e-12)


def _json(value):
    """As read back from the report's JSON (floats print back to themselves)."""
    return json.loads(json.dumps(value))


def _params(tmp_path):
    path = tmp_path / "qc.toml"
    path.write_text(QC, encoding="utf-8")
    return path


def test_cli_report_linearise_equivalent_shows_the_coefficients(tmp_path, capsys,
                                                                few_sections):
    path = _params(tmp_path)
    out = tmp_path / "r"
    status = main(["report", "--model", "quarter_car", "--params", str(path), "--out",
                   str(out), "--linearise", "equivalent", "--speed", "15", "--json"])
    assert status == 0, capsys.readouterr().err
    html = (out / "report.html").read_text(encoding="utf-8")
    data = json.loads((out / "report.json").read_text(encoding="utf-8"))
    assert problems(html) == []
    model = get_model("quarter_car")
    # the report's detailed road (class C) at its speed
    eq = equivalent_linearisation(model, ParameterSet.load(model.schema, path),
                                  road_class="C", speed=15.0)
    page = Page(html)
    for key, value in eq.coefficients.items():
        row = page.row("hardware-coefficients", key)
        _same(row["used"], value)
        _same(row["tangent"], eq.tangent[key])
        assert row["unit"]["text"] == model.schema[key].unit
    row = page.row("hardware-corners", "rear")
    r = eq.rms["rear"]
    for column, key in (("RMS extension rate", "velocity"), ("deflection std", "deflection"),
                        ("mean damper force", "mean_damper_force"),
                        ("mean compression", "mean_compression"),
                        ("RMS from static", "rms_from_static")):
        _same(row[column], r[key])
    names, units, rows = page.table("hardware-iterations")
    assert len(rows) == eq.iterations and units[names.index("k_s")] == "[N/m]"
    for cells, want in zip(rows, eq.history, strict=True):
        got = dict(zip(names, cells, strict=True))
        _same(got["c_s"], want["c_s"])
        _same(got["k_s"], want["k_s"])
    section = data["sections"]["hardware"]["linearisation"]
    assert section["coefficients"] == pytest.approx(eq.coefficients, rel=1e-12)
    assert section["iterations"] == eq.iterations and section["linearisation"] == "equivalent"
    assert section["rms"]["rear"] == pytest.approx(eq.rms["rear"], rel=1e-12)
    # the linear sections analyse the equivalent set, and the page says so
    assert data["sections"]["modes"] == _json(modal_analysis(model, eq.params).to_dict())
    assert "equivalent (Gaussian, ISO road C at 15 m/s" in html
    assert f"mean compression (packing) rear {r['mean_compression'] * 1e3:.3g} mm" in html
    summary = {s["section"]: s["html"] for s in data["summary"]}
    assert summary["hardware"].startswith("equivalent (Gaussian")
    # the parameters section's note names the values used, not only the tangents
    used = ", ".join(f"{k} = {v:.6g}" for k, v in eq.coefficients.items())
    assert f"then by their Gaussian equivalents on the road (iteration {eq.iterations}): " \
        f"{used}" in eq.params.notes
    assert used in html


def test_report_tangent_is_the_default_and_says_so(tmp_path, few_sections):
    model = get_model("quarter_car")
    pset = ParameterSet.load(model.schema, _params(tmp_path))
    html, data = report.build_report(model, pset, progress=None)
    row = Page(html).row("hardware-coefficients", "c_s")
    _same(row["used"], pset.hardware.tangents()["c_s"])
    assert "tangent at the static position" in html
    assert data["sections"]["hardware"]["linearisation"]["linearisation"] == "tangent"
    assert data["sections"]["modes"] == modal_analysis(model, pset).to_dict()


def test_report_without_hardware_and_refusals(tmp_path, capsys, few_sections):
    html, data = report.build_report("quarter_car", "mathworks", progress=None)
    assert data["sections"]["hardware"] == {"linearisation": None}
    assert "Every suspension element of this parameter set is linear" in html
    status = main(["report", "--model", "quarter_car", "--params", "mathworks", "--out",
                   str(tmp_path / "r"), "--linearise", "equivalent"])
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 2 and len(err) == 1
    assert "--linearise equivalent needs suspension hardware" in err[0]
    assert not (tmp_path / "r").exists()
    with pytest.raises(Exception, match="unknown linearise 'secant'"):
        report.build_report("quarter_car", "mathworks", linearise="secant")
