"""The report: every section present, its numbers those of the analyses, safe writing.

The numbers are checked as a reader sees them: the HTML is parsed (html.parser) and
each table cell is found by its row label and column heading, then compared with the
function that computes it (the exact value kept in the cell's ``data-value``, and the
printed text read back to its 4 significant digits).
"""

import json
import re

import numpy as np
import pytest
from html_checks import Page, number, problems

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
    assert "data:image/svg+xml;base64," in html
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
    assert problems(html) == []
    # the bump line names the travel once: "...: travel -24.7 to 5.4 mm (nonlinear)..."
    bump = next(s["html"] for s in data["summary"] if s["section"] == "bump")
    run = data["sections"]["bump"]["nonlinear"]
    low, high = run["min"]["travel"] * 1e3, run["max"]["travel"] * 1e3
    assert f"m/s: travel {low:.3g} to {high:.3g} mm (nonlinear)" in bump


def test_the_bike_report_bump_line_names_each_travel(bike_report):
    bump = next(s["html"] for s in bike_report[1]["summary"] if s["section"] == "bump")
    assert ": travel front " in bump and ", rear " in bump and "travel_" not in bump


def test_write_report_writes_html_and_json(tmp_path):
    steps = []
    path = write_report(tmp_path / "out", "half_car", progress=lambda i, n, h: steps.append(i))
    assert path.read_text().startswith("<!DOCTYPE html>")
    assert problems(path.read_text()) == []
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
    """A section that fails (not a motovert error, which the section would report as
    not computed: an internal failure) leaves no half-written report behind."""
    import motovert.report as report

    def broken(ctx):
        raise RuntimeError("boom")

    monkeypatch.setattr(report, "SECTIONS", [*SECTIONS[:1], ("x", "X", broken)])
    with pytest.raises(RuntimeError, match="boom"):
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


# --------------------------------------------------------------------------- numbers by label


@pytest.fixture(scope="module")
def page(bike_report):
    return Page(bike_report[0])


def _same(cell, value, digits=4):
    """The cell holds ``value`` exactly and prints it to ``digits`` significant digits."""
    assert float(cell["value"]) == pytest.approx(value, rel=1e-12, abs=1e-300)
    shown = number(cell["text"])
    # Printed with `digits` significant digits: half a unit in the last digit.
    assert shown == pytest.approx(value, rel=0.5 * 10.0 ** (1 - digits), abs=1e-12)


def test_peak_is_named_and_unpacks():
    from motovert.frequency import Peak, transmissibility

    tr = transmissibility("motorcycle", "sport")
    peak = tr.peak("z_s", "road_front")
    assert isinstance(peak, Peak)
    mag = np.abs(tr.get("z_s", "road_front"))
    k = int(np.argmax(mag))  # independent: the largest |H| on the grid and where it is
    assert peak.frequency_hz == tr.freq_hz[k] and peak.gain == mag[k]
    frequency_hz, gain = peak
    assert (frequency_hz, gain) == (peak.frequency_hz, peak.gain)


def test_peaks_table_by_label(page):
    """The regression of the swapped columns: gain under "peak gain", Hz under "peak at"."""
    from motovert.frequency import transmissibility

    per_wheel = transmissibility("motorcycle", "sport")
    single = transmissibility("motorcycle", "sport", speed=20.0)
    names, units, rows = page.table("peaks")
    assert units[names.index("peak at")] == "[Hz]"
    seen = 0
    for cells in rows:
        row = dict(zip(names, cells, strict=True))
        o, i = row["output"]["text"], row["input"]["text"]
        result, inp = (single, "road") if i.startswith("road at") else (per_wheel, i)
        peak = result.peak(o, inp)
        _same(row["peak at"], peak.frequency_hz)
        _same(row["peak gain |H|"], peak.gain)
        assert row["unit of |H|"]["text"] == result.unit(o, inp)
        seen += 1
    assert seen == len(per_wheel.output_labels) * 2 + len(single.output_labels)
    # The case of the issue: z_s from the front road peaks near 1 at about 1-2 Hz.
    row = [dict(zip(names, c, strict=True)) for c in rows
           if c[0]["text"] == "z_s" and c[2]["text"] == "road_front"][0]
    assert 0.5 < number(row["peak at"]["text"]) < 3.0
    assert 0.5 < number(row["peak gain |H|"]["text"]) < 1.5


def test_modes_table_by_label(page):
    result = modal_analysis("motorcycle", "sport")
    names, units, _ = page.table("modes-table")
    assert units == ["", "[Hz]", "[Hz]", "[Hz]", "[-]"]
    for mode in result.modes:
        row = page.row("modes-table", mode.name)
        _same(row["undamped frequency"], mode.undamped_frequency_hz)
        _same(row["natural frequency"], mode.natural_frequency_hz)
        _same(row["damped frequency"], mode.damped_frequency_hz)
        _same(row["damping ratio"], mode.damping_ratio)
        shape = page.row("mode-shapes", mode.name)
        for c in result.coordinates:
            _same(shape[c], mode.shape[c])


def test_ride_tables_by_label(page):
    from motovert.ride import ride_sweep

    rows = {r["road_class"]: r for r in ride_sweep("motorcycle", "sport", speeds=[20.0],
                                                    road_classes="ABCDE").rows()}
    for klass, ref in rows.items():
        metrics = page.row("ride-metrics", klass)
        _same(metrics["Gd(n0)"], ref["gd_n0"])
        for name in ("acc_s", "acc_theta", "travel_front", "travel_rear"):
            _same(metrics[f"RMS {name}"], ref[f"rms_{name}"])
        comfort = page.row("ride-comfort", klass)
        _same(comfort["a_w (Wk-weighted RMS acc_s)"], ref["weighted_acc_wk"])
        assert comfort["ISO 2631-1 Annex C reaction"]["text"] == ref["comfort"]
        tyre = page.row("ride-tyre-load", klass)
        for w in ("front", "rear"):
            _same(tyre[f"RMS tire_force_{w}"], ref[f"rms_tire_force_{w}"])
            _same(tyre[f"\u03c3F/F_static {w}"], ref[f"tire_load_ratio_{w}"])
            p = ref[f"lift_off_probability_{w}"]
            cell = tyre[f"P(lift-off) {w}"]
            if p < 1e-6:
                assert cell["text"] == "< 10\u207b\u2076"
            else:
                _same(cell, p, digits=3)
    names, units, _ = page.table("ride-metrics")
    assert units[names.index("RMS acc_s")] == "[m/s^2]"


def test_summary_states_the_verdicts_and_links_them(bike_report, page):
    from motovert.ride import ride_response

    html, data = bike_report
    items = {item["label"]: item for item in data["summary"]}
    assert {"Model", "Modes", "Comfort", "Tyre load", "Travel used", "Bump",
            "Active against passive"} <= set(items)
    direct = ride_response("motorcycle", "sport", road_class="C", speed=20.0)
    assert direct.comfort in items["Comfort"]["html"]
    assert f"{direct.weighted_acc_wk:.3g}" in items["Comfort"]["html"]
    for m in modal_analysis("motorcycle", "sport").modes:
        assert f"{m.name} {m.natural_frequency_hz:.2f} Hz" in items["Modes"]["html"]
    worst = max(v for k, v in direct.tire_load_ratio.items())
    sweep_worst = max(max(r) for r in data["sections"]["ride"]["sweep"]["tire_load_ratio"]
                      ["rear"] + data["sections"]["ride"]["sweep"]["tire_load_ratio"]["front"])
    assert sweep_worst >= worst
    assert f"{sweep_worst:.3g}" in items["Tyre load"]["html"]
    for o in ("travel_front", "travel_rear"):
        assert f"{direct.rms[o] * 1e3:.3g} mm" in items["Travel used"]["html"]
    ids = {f"#{a}" for a, _, _ in SECTIONS}
    summary_links = re.findall(r"<dt><a href='(#[a-z]+)'>", html)
    assert summary_links and set(summary_links) <= ids


def test_active_tables_by_label(page):
    from motovert.active import compare

    r = compare("motorcycle", "sport", "lqr", road_class="C", speed=20.0)
    p, a, change = r.rms("passive"), r.rms("active"), r.change_percent()
    for k in r.ride_outputs():
        row = page.row("active-ride", k)
        _same(row["passive"], p[k])
        _same(row["active"], a[k])
        assert float(row["change"]["text"]) == pytest.approx(change[k], abs=0.05)
    row = page.row("active-ride", "a_w (Wk-weighted acc_s)")
    _same(row["passive"], r.passive_ride.weighted_acc_wk)
    for f in r.forces:
        _same(page.row("active-forces", f)["RMS on the road"], r.force_rms[f])


def test_bump_table_by_label(page):
    from motovert.profiles import CosineBump
    from motovert.simulate import simulate

    lin = simulate("motorcycle", "sport", road=CosineBump(0.03, 0.5, x0=1.0), speed=20.0,
                   duration=(1.0 + 0.5 + 1.4) / 20.0 + 1.5, dt=1e-3)
    # The report's nonlinear run lets the error control take steps up to L/(10 V) = 2.5 ms
    # (its own setting, recomputed here): the table must print exactly that run's peaks.
    duration = (1.0 + 0.5 + 1.4) / 20.0 + 1.5
    report_run = simulate("motorcycle", "sport", road=CosineBump(0.03, 0.5, x0=1.0),
                          speed=20.0, duration=duration, dt=1e-3, nonlinear=True,
                          max_step=min(0.1 * 0.5 / 20.0, 5e-3))
    # And that run is accurate: against the engine's default step limit (max_step = dt =
    # 1 ms) the peaks differ only by the dense-output interpolation between the longer
    # steps (4th order in the step; 2e-4 relative seen on the rear travel), so 1e-3.
    fine = simulate("motorcycle", "sport", road=CosineBump(0.03, 0.5, x0=1.0), speed=20.0,
                    duration=duration, dt=1e-3, nonlinear=True)
    for name in ("susp_force_front", "theta", "travel_rear"):
        row = page.row("bump-peaks", name)
        assert row["unit"]["text"] == lin.units[name]
        _same(row["linear max"], lin.max(name))
        _same(row["linear min"], lin.min(name))
        for key, stat in (("nonlinear max", "max"), ("nonlinear min", "min")):
            _same(row[key], getattr(report_run, stat)(name))
            assert getattr(report_run, stat)(name) == pytest.approx(
                getattr(fine, stat)(name), rel=1e-3, abs=1e-9)


def test_page_is_offline_accessible_and_typeset(bike_report, page):
    html, _ = bike_report
    assert problems(html) == []
    assert html.count("<math") >= 8  # EOM, preloads, form, vectors, M, C, K, E_r, E_v, E_f
    assert "Derivative(" not in html and "::" not in "".join(page.text)
    assert any(img["tag"] == "pre" for img in page.images)  # the sketch is a figure


@pytest.mark.parametrize(("value", "text"), [
    (1400.0, "1400"), (20000.0, "20000"), (0.9027123, "0.9027"), (1.95612, "1.956"),
    (0.5, "0.5"), (2.585e-23, "25.85\u00d710\u207b\u00b2\u2074"), (-0.0076, "-0.0076"),
    (1.23456e6, "1.235\u00d710\u2076"), (0.0, "0"), (3, "3")])
def test_engineering_notation(value, text):
    from motovert.report.html import eng

    assert eng(value) == text
    assert number(text) == pytest.approx(value, rel=5e-4)


def test_edge_names_come_from_the_parameters():
    from motovert.models import get_model
    from motovert.report.sections import edge_names

    bike = get_model("motorcycle")
    names = edge_names(bike, bike.params("sport"))
    assert names["K4"] == "front suspension" and names["K3"] == "rear suspension"
    assert names["K1"] == "front tyre" and names["M1"] == "front unsprung mass"
    assert names["Uf"] == "actuator force force_front"
    assert set(names) == {e.name for e in bike.graph.edges}


def test_vehicle_geometry_and_drawn_mode_shapes():
    """Wheels sit under the arms' ends (x = a, -b); the drawn body line is z + x theta."""
    from motovert.models import get_model
    from motovert.plotting.modal import (
        mode_shape_vehicle_plot,
        pole_map_plot,
        vehicle_geometry,
    )

    bike = get_model("motorcycle")
    geometry = vehicle_geometry(bike, "sport")
    assert geometry == {"body": "z_s", "pitch": "theta",
                        "wheels": [(-0.72, "z_ur"), (0.68, "z_uf")]}
    assert vehicle_geometry(get_model("quarter_car"))["wheels"] == [(0.0, "z_u")]
    result = modal_analysis(bike, "sport")
    fig = mode_shape_vehicle_plot(result, geometry)
    pitch = result.mode("pitch")
    # The deformed body is the one thick line in colour C0 (the static one is grey).
    lines = [ln for ln in fig.axes[1].lines if ln.get_linewidth() == 4 and ln.get_color() == "C0"]
    assert len(lines) == 1
    (x0, x1), (y0, y1) = lines[0].get_xdata(), lines[0].get_ydata()
    slope = (y1 - y0) / (x1 - x0)
    # Scaled by one factor s: y = 0.95 + s (z_s + x theta), so slope / offset = theta / z_s.
    offset = (y0 - 0.95) - slope * x0
    assert slope / offset == pytest.approx(pitch.shape["theta"] / pitch.shape["z_s"], rel=1e-9)
    poles = pole_map_plot(result)
    marks = [ln for ln in poles.axes[0].lines if ln.get_marker() == "x"]
    for mode, ln in zip(result.modes, marks, strict=True):
        np.testing.assert_allclose(ln.get_xdata() + 1j * ln.get_ydata(), mode.eigenvalues)
