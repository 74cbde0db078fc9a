"""Setup tuning: the front re-evaluated through ``ride``, non-dominated, feasible; the
recommendation improves on a feasible baseline; hostile inputs refused (API and CLI)."""

import json

import numpy as np
import pytest

from motovert.analysis.tuning import OBJECTIVES, parse_bounds, tune
from motovert.cli import main
from motovert.errors import InputError
from motovert.models import get_model
from motovert.ride import ride_response


@pytest.fixture(scope="module")
def bike():
    return tune("motorcycle")


@pytest.fixture(scope="module")
def bound_travel():
    # road D with a 50 mm stroke: the travel constraint binds on the soft end of the front
    return tune("quarter_car", road_class="D", stroke_front=0.05, n_points=5)


def _ride(result, point, **kwargs):
    return ride_response(result.model, point["params"], road_class=result.road_class,
                         speed=result.speed, **kwargs)


def _metrics(ride):
    return {"weighted_acc_wk": ride.weighted_acc_wk,
            "tire_load_ratio": max(ride.tire_load_ratio.values()),
            "travel_3sigma_front": 3 * ride.rms.get("travel_front", ride.rms.get("travel")),
            "travel_3sigma_rear": 3 * ride.rms["travel_rear"] if "travel_rear" in ride.rms
            else None}


@pytest.mark.parametrize("which", ["bike", "bound_travel"])
def test_every_point_is_reproduced_by_ride(request, which):
    result = request.getfixturevalue(which)
    for point in [result.baseline, *result.pareto]:
        # the ride's default spectral method (exact delay): the tyre force's spectral
        # tail puts it 2e-5 from the Lyapunov value, the rest agree to ~5e-7; 1e-4
        spectral = _metrics(_ride(result, point))
        # the ride's Lyapunov method with the tuning's Pade order: round-off apart
        lyapunov = _metrics(_ride(result, point, method="lyapunov",
                                  pade_order=result.pade_order))
        for key, value in spectral.items():
            if value is None:
                assert point[key] is None
                continue
            assert point[key] == pytest.approx(value, rel=1e-4), key
            assert point[key] == pytest.approx(lyapunov[key], rel=1e-8), key


@pytest.mark.parametrize("which", ["bike", "bound_travel"])
def test_front_is_non_dominated_and_feasible(request, which):
    result = request.getfixturevalue(which)
    front = result.pareto
    assert len(front) >= 3
    for a in front:
        for b in front:
            if a is not b:
                assert not (all(a[k] <= b[k] for k in OBJECTIVES)
                            and any(a[k] < b[k] for k in OBJECTIVES))
        assert a["travel_3sigma_front"] <= result.strokes[
            "travel_front" if "travel_front" in result.strokes else "travel"]
        if a["travel_3sigma_rear"] is not None:
            assert a["travel_3sigma_rear"] <= result.strokes["travel_rear"]
        for k, (lo, hi) in result.bounds.items():
            assert lo * (1 - 1e-12) <= a["params"][k] <= hi * (1 + 1e-12)
    # a trade-off: comfort gets worse as the tyre-load ratio gets better
    assert np.all(np.diff([p["weighted_acc_wk"] for p in front]) < 0)


def test_constraint_binds_where_the_stroke_is_short(bound_travel):
    # the softest setups use the whole stroke: the constraint is active, not decorative
    assert max(p["travel_3sigma_front"] for p in bound_travel.pareto) == pytest.approx(
        0.05, rel=1e-5)


@pytest.mark.parametrize("which", ["bike", "bound_travel"])
def test_recommendation_is_feasible_and_no_worse_than_the_baseline(request, which):
    result = request.getfixturevalue(which)
    assert result.baseline_feasible
    rec = result.recommended
    assert rec in result.pareto
    for k in OBJECTIVES:
        assert rec[k] <= result.baseline[k]


def test_infeasible_baseline_is_reported_and_front_stays_feasible():
    # road E at 25 m/s: the baseline's 3 sigma travel exceeds both strokes
    result = tune("motorcycle", road_class="E", speed=25.0, n_points=3)
    assert not result.baseline_feasible
    assert result.baseline["travel_3sigma_front"] > 0.08
    for p in result.pareto:
        assert p["travel_3sigma_front"] <= 0.08 and p["travel_3sigma_rear"] <= 0.087


def test_points_carry_every_model_key(bike):
    keys = set(get_model("motorcycle").schema)
    for p in [bike.baseline, bike.recommended, *bike.pareto]:
        assert set(p["params"]) == keys
        assert set(p) == {"params", "weighted_acc_wk", "tire_load_ratio",
                          "travel_3sigma_front", "travel_3sigma_rear"}
    assert bike.baseline["params"] == get_model("motorcycle").params().to_dict()
    # what is not varied stays as given
    assert bike.recommended["params"]["m_s"] == bike.baseline["params"]["m_s"]
    assert bike.bounds == {"k_sf": (1e4, 4e4), "k_sr": (1.2e4, 4.8e4),
                           "c_sf": (700.0, 2800.0), "c_sr": (900.0, 3600.0)}


@pytest.mark.parametrize("kwargs, message", [
    ({"vary": ["k_sf", "k_xx"]}, r"unknown motorcycle parameter\(s\) to vary: 'k_xx'; "
                                 r"valid: m_s"),
    ({"vary": ["k_sf", "k_sf"]}, r"given twice"),
    ({"bounds": {"k_sf": (3e4, 2e4)}}, r"bounds of k_sf must have LO < HI \[N/m\], got "
                                       r"30000:20000"),
    ({"bounds": {"k_sf": (2e4, 2e4)}}, r"LO < HI"),
    ({"bounds": {"k_sf": (-1.0, 2e4)}}, r"bounds of k_sf must be > 0 \[N/m\]"),
    ({"bounds": {"k_sf": (float("nan"), 2e4)}}, r"lower bound of k_sf must be finite "
                                                r"\[N/m\], got nan"),
    ({"bounds": {"k_tf": (1e5, 2e5)}}, r"bounds given for k_tf, which is not varied"),
    ({"stroke_front": -0.1}, r"usable suspension stroke stroke_front must be > 0 \[m\]"),
    ({"stroke_rear": float("nan")}, r"stroke_rear must be finite \[m\], got nan"),
    ({"vary": ["c_tf"]}, r"c_tf is 0 \[N s/m\]: the default bounds scale it"),
    ({"n_points": 1}, r"n_points"),
    ({"vary": []}, r"give at least one motorcycle parameter to vary"),
    ({"bounds": [("k_sf", 1, 2)]}, r"bounds must be a mapping"),
    ({"bounds": {"k_sf": 5.0}}, r"bounds of k_sf must be a pair \(LO, HI\) \[N/m\]"),
])
def test_hostile_api(kwargs, message):
    with pytest.raises(InputError, match=message):
        tune("motorcycle", **kwargs)


def test_model_without_tyres_and_one_wheel_rear_stroke():
    with pytest.raises(InputError, match=r"half_car has no tyres .*tire_load_ratio"):
        tune("half_car")
    with pytest.raises(InputError, match=r"rear stroke .* does not apply to quarter_car"):
        tune("quarter_car", stroke_rear=0.1)


def test_parse_bounds_reads_numbers_only():
    assert parse_bounds(["k_sf=1e4:3e4", " c_sf = 500:900"]) == {"k_sf": (1e4, 3e4),
                                                                 "c_sf": (500.0, 900.0)}
    for bad, message in (("k_sf", "must read KEY=LO:HI"), ("k_sf=1e4", "must read"),
                         ("k_sf=a:b", "LO and HI must be numbers"),
                         ("k_sf=__import__('os'):1", "must be numbers")):
        with pytest.raises(InputError, match=message):
            parse_bounds([bad])
    with pytest.raises(InputError, match="gives k_sf twice"):
        parse_bounds(["k_sf=1:2", "k_sf=1:3"])


def test_cli_json_and_figure(capsys, tmp_path):
    out = tmp_path / "front.png"
    assert main(["tune", "--model", "quarter_car", "--vary", "k_s,c_s", "--bounds",
                 "k_s=1.5e4:3e4", "c_s=1000:2500", "--stroke-front", "0.08", "--json",
                 "--out", str(out)]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["objectives"] == ["weighted_acc_wk", "tire_load_ratio"]
    assert {"baseline", "recommended", "pareto"} <= set(d)
    assert d["bounds"] == {"k_s": [1.5e4, 3e4], "c_s": [1000.0, 2500.0]}
    for p in d["pareto"]:
        assert 1.5e4 * (1 - 1e-12) <= p["params"]["k_s"] <= 3e4 * (1 + 1e-12)
        assert p["travel_3sigma_rear"] is None
    assert d["recommended"] in d["pareto"]
    assert d["lift_off_likely"] == (d["recommended"]["tire_load_ratio"] >= 1 / 3)
    assert out.stat().st_size > 0


@pytest.mark.parametrize("argv, message", [
    (["--vary", "k_sf,k_xx"], "unknown motorcycle parameter(s) to vary: 'k_xx'"),
    (["--bounds", "k_sf=3e4:2e4"], "bounds of k_sf must have LO < HI [N/m]"),
    (["--bounds", "k_sf=nan:2e4"], "lower bound of k_sf must be finite [N/m], got nan"),
    (["--bounds", "k_sf"], "--bounds 'k_sf' must read KEY=LO:HI"),
    (["--stroke-front", "-0.1"], "usable front stroke must be > 0 [m], got -0.1"),
    (["--stroke-rear", "nan"], "usable rear stroke must be finite [m], got nan"),
    (["--model", "half_car"], "half_car has no tyres"),
])
def test_cli_hostile(capsys, argv, message):
    assert main(["tune", *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and "Traceback" not in err


def test_report_section_shows_a_front_that_ride_reproduces():
    from html_checks import Page, number, problems

    from motovert.report.sections import SECTIONS, Context
    from motovert.report.tuning_section import REPORT_POINTS, tuning

    assert "tuning" in [anchor for anchor, _, _ in SECTIONS]
    model = get_model("quarter_car")
    ctx = Context(model, model.params())
    html, data = tuning(ctx)
    assert data["applicable"] and len(data["pareto"]) <= REPORT_POINTS + 1
    page = Page(f"<html><body>{html}</body></html>")
    names, units, _ = page.table("tuning")
    assert units[:3] == ["", "[m/s^2]", "[-]"]
    for label, point in [("baseline", data["baseline"]), ("recommended", data["recommended"])]:
        row = page.row("tuning", label)
        direct = ride_response("quarter_car", point["params"], road_class="C", speed=20.0)
        # the printed 4 significant digits of a_w and the ratio against the ride itself
        assert number(row["a_w Wk"]["text"]) == pytest.approx(direct.weighted_acc_wk,
                                                              rel=5e-4)
        assert number(row["max sigma_F/F_static"]["text"]) == pytest.approx(
            direct.tire_load_ratio["wheel"], rel=5e-4)
    assert not problems(f"<html lang='en'><head><title>t</title></head><body>{html}"
                        "</body></html>")
    assert any(item[0] == "tuning" for item in ctx.summary)
    html, data = tuning(Context(get_model("half_car"), get_model("half_car").params()))
    assert not data["applicable"] and "no tyres" in html


def test_tuning_benchmark_runs_and_its_routes_agree():
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "benchmarks" / "tuning.py"
    spec = importlib.util.spec_from_file_location("benchmark_tuning", path)
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    row = bench.gradient_benchmark(repeat=1, model_name="quarter_car", vary=("k_s", "c_s"))
    # analytic against central differences (h = 1e-4) of the Lyapunov metrics and of the
    # spectral ride: truncation ~1e-8, the spectral quadrature's smooth error ~1e-6
    assert row["max_rel_disagreement"] < 1e-4
    assert all(t[0] >= 0 for k, t in row.items() if k != "max_rel_disagreement")


def test_docstring_examples():
    import doctest

    from motovert.analysis import tuning as module

    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted >= 2 and result.failed == 0
