"""The report: every section present, its numbers those of the analyses, safe writing."""

import json
import re

import pytest

from motovert.cli import main
from motovert.errors import InputError
from motovert.modal import modal_analysis
from motovert.report import build_report, write_report
from motovert.report.sections import SECTIONS
from motovert.report.writer import MARKER, write_outputs
from motovert.ride import ride_response


@pytest.fixture(scope="module")
def bike_report():
    return build_report("motorcycle", "sport")


def test_report_holds_every_section(bike_report):
    html, data = bike_report
    for anchor, heading, _ in SECTIONS:
        assert f'id="{anchor}"' in html
        assert heading in html
        assert anchor in data["sections"]
    # Self-contained: figures embedded, nothing fetched from the network.
    assert "data:image/png;base64," in html
    assert not re.search(r"""(src|href)=["']https?:""", html)


def test_report_modes_equal_modal_analysis(bike_report):
    _, data = bike_report
    assert data["sections"]["modes"] == modal_analysis("motorcycle", "sport").to_dict()


def test_report_ride_equals_ride_response(bike_report):
    """The class C row of the report's sweep equals a direct ride_response at the same speed.

    Both are spectral integrations on the same grid; the sweep combines the front/rear
    cross term for all speeds in one product, so agreement is to round-off (1e-9).
    """
    _, data = bike_report
    sweep = data["sections"]["ride"]["sweep"]
    j = sweep["road_classes"].index("C")
    direct = ride_response("motorcycle", "sport", road_class="C", speed=20.0)
    for name, value in direct.rms.items():
        assert sweep["rms"][name][0][j] == pytest.approx(value, rel=1e-9), name
    assert data["sections"]["ride"]["detail"]["rms"] == pytest.approx(direct.rms, rel=1e-12)


def test_report_active_equals_compare(bike_report):
    from motovert.active import compare

    _, data = bike_report
    direct = compare("motorcycle", "sport", "lqr", road_class="C", speed=20.0).to_dict()
    assert data["sections"]["active"]["active"]["rms"] == pytest.approx(direct["active"]["rms"],
                                                                        rel=1e-9)
    assert data["sections"]["active"]["stable"] is True


def test_report_parameters_are_the_set(bike_report):
    from motovert.models import get_model

    _, data = bike_report
    assert data["sections"]["parameters"]["values"] == get_model().params("sport").to_dict()


def test_quarter_car_report_builds():
    html, data = build_report("quarter_car", "mathworks")
    assert "quarter_car" in html and data["params"] == "mathworks"


def test_write_report_writes_html_and_json(tmp_path):
    steps = []
    path = write_report(tmp_path / "out", "half_car", progress=lambda i, n, h: steps.append(i))
    assert path.read_text().startswith("<!DOCTYPE html>")
    data = json.loads((tmp_path / "out" / "report.json").read_text())
    assert data["model"] == "half_car"
    assert steps == list(range(1, len(SECTIONS) + 1))
    assert (tmp_path / "out" / MARKER).exists()


def test_refuses_a_foreign_folder_and_keeps_its_files(tmp_path):
    folder = tmp_path / "mine"
    folder.mkdir()
    (folder / "thesis.tex").write_text("precious")
    with pytest.raises(InputError, match="holds files motovert did not write.*--force"):
        write_outputs(folder, {"report.html": "x"})
    assert sorted(p.name for p in folder.iterdir()) == ["thesis.tex"]
    write_outputs(folder, {"report.html": "x"}, force=True)
    assert (folder / "thesis.tex").read_text() == "precious"
    assert (folder / "report.html").read_text() == "x"


def test_refreshes_its_own_folder_without_force(tmp_path):
    write_outputs(tmp_path / "r", {"report.html": "old"})
    write_outputs(tmp_path / "r", {"report.html": "new"})
    assert (tmp_path / "r" / "report.html").read_text() == "new"
    # No staging folder is left behind beside it.
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r"]


def test_a_file_in_place_of_the_folder_is_refused(tmp_path):
    target = tmp_path / "report"
    target.write_text("not a folder")
    with pytest.raises(InputError, match="exists and is not a folder"):
        write_outputs(target, {"report.html": "x"})


def test_failed_build_leaves_nothing(tmp_path, monkeypatch):
    """A section that fails leaves no half-written report behind."""
    import motovert.report as report

    def broken(ctx):
        raise InputError("boom")

    monkeypatch.setattr(report, "SECTIONS", [*SECTIONS[:1], ("x", "X", broken)])
    with pytest.raises(InputError, match="boom"):
        write_report(tmp_path / "out", "quarter_car", progress=None)
    assert not (tmp_path / "out").exists()
    assert list(tmp_path.iterdir()) == []


def test_cli_report_refuses_foreign_folder(tmp_path, capsys):
    (tmp_path / "notes.txt").write_text("mine")
    status = main(["report", "--model", "quarter_car", "--out", str(tmp_path)])
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 2
    assert len(err) == 1 and "--force" in err[0] and "Traceback" not in err[0]


def test_cli_report_json(tmp_path, capsys):
    status = main(["report", "--model", "quarter_car", "--out", str(tmp_path / "r"), "--json"])
    out = json.loads(capsys.readouterr().out)
    assert status == 0 and out["report"].endswith("report.html")


def test_cli_report_bad_params(tmp_path, capsys):
    status = main(["report", "--params", "nope", "--out", str(tmp_path / "r")])
    err = capsys.readouterr().err
    assert status == 2 and "unknown motorcycle parameter set 'nope'" in err
    assert not (tmp_path / "r").exists()


def test_unwritable_target_is_refused_before_computing(tmp_path):
    steps = []
    with pytest.raises(InputError, match="cannot write the report folder '/proc/x'"):
        write_report("/proc/x", "quarter_car", progress=lambda i, n, h: steps.append(i))
    assert steps == []


def test_bad_settings_are_refused_before_computing(tmp_path):
    steps = []
    with pytest.raises(InputError, match=r"forward speed V must be > 0 \[m/s\], got 0.0"):
        write_report(tmp_path / "r", "quarter_car", speed=0.0,
                     progress=lambda i, n, h: steps.append(i))
    with pytest.raises(InputError, match="road class"):
        write_report(tmp_path / "r", "quarter_car", road_classes=("Z",))
    assert steps == [] and not (tmp_path / "r").exists()
