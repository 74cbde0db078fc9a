"""Studies: distributions, reproducible chunk-independent sampling, summaries, errors, CLI.

References: the distributions' own definitions (a normal's ppf at 0.975 is mean + 1.95996
std; a Latin hypercube has one point per stratum; a Sobol' chunk is a slice of the whole
sequence), numpy's percentile and corrcoef on the study's own arrays, and
:func:`motovert.modal.modal_batch` (itself checked row by row against ``modal_analysis``).
"""

import json
import sys

import numpy as np
import pytest

from motovert.cli import main
from motovert.errors import InputError, ParameterError
from motovert.modal import modal_batch
from motovert.study import LogNormal, Normal, Uniform, Values, parse_distribution, run_study
from motovert.study.sampling import BLOCK, uniform_chunk, uniform_design

VARY = {"k_sf": "normal:20000:1500", "c_sr": "lognormal:1800:0.2", "m_s": "values:200,230"}


def test_parse_distribution_and_ppf_against_the_definitions():
    assert parse_distribution("normal:2:0.5") == Normal(2.0, 0.5)
    assert parse_distribution("uniform:1:3") == Uniform(1.0, 3.0)
    assert parse_distribution("lognormal:100:0.1") == LogNormal(100.0, 0.1)
    assert parse_distribution("values:1,2.5,4") == Values((1.0, 2.5, 4.0))
    u = np.array([0.025, 0.5, 0.975])
    # the normal quantile z(0.975) = 1.959963985 (tables); exact inverses otherwise
    assert Normal(2.0, 0.5).ppf(u) == pytest.approx([2 - 0.5 * 1.959963985, 2,
                                                     2 + 0.5 * 1.959963985], rel=1e-9)
    assert LogNormal(100.0, 0.1).ppf(u)[1] == pytest.approx(100.0, rel=1e-15)
    assert Uniform(1.0, 3.0).ppf(u) == pytest.approx([1.05, 2.0, 2.95], rel=1e-15)
    assert Values((1.0, 2.5, 4.0)).ppf(np.array([0.0, 0.34, 0.999])).tolist() == [1.0, 2.5, 4.0]


@pytest.mark.parametrize("text, message", [
    ("normal:1", r"distribution 'normal:1' of k_sf \(form normal:MEAN:STD\): takes 2 numbers, "
                 r"got 1"),
    ("normal:1:-2", r"STD must be > 0, got -2"),
    ("uniform:3:1", r"LO must be < HI, got 3 and 1"),
    ("lognormal:0:1", r"MEDIAN and SIGMA_LN must be > 0, got 0 and 1"),
    ("values:", r"give one or more values separated by commas"),
    ("values:1,,2", r"give one or more values separated by commas"),
    ("normal:a:1", r"'a' is not a number"),
    ("normal:inf:1", r"'inf' is not finite"),
    ("gauss:1:2", r"unknown distribution 'gauss' for k_sf; valid: normal:MEAN:STD, "
                  r"uniform:LO:HI, lognormal:MEDIAN:SIGMA_LN, values:V1,V2,\.\.\."),
])
def test_bad_distribution_text_is_refused_with_its_form(text, message):
    with pytest.raises(InputError, match=message):
        parse_distribution(text, "k_sf")


def test_bad_key_or_support_is_refused_before_any_sample(monkeypatch):
    import motovert.study.run as run

    def never(task):  # any chunk computed before the checks would fail the test
        raise AssertionError("work started")

    monkeypatch.setattr(run, "run_chunk", never)
    with pytest.raises(ParameterError, match=r"unknown motorcycle parameter 'k_s' to vary; "
                                             r"valid: m_s, I_y"):
        run_study("motorcycle", vary={"k_s": "normal:1:1"}, samples=10)
    with pytest.raises(ParameterError, match=r"pitch inertia of the sprung mass I_y must be > 0 "
                                             r"\[kg m\^2\], but uniform:-2:-1 gives no such "
                                             r"value \(its largest is -1\)"):
        run_study("motorcycle", vary={"I_y": "uniform:-2:-1"}, samples=10)
    with pytest.raises(InputError, match=r"unknown metric group 'comfort'; valid: 'modes', "
                                         r"'ride'"):
        run_study("motorcycle", vary=VARY, samples=10, metrics=["comfort"])
    with pytest.raises(InputError, match=r"unknown sampling method 'halton'"):
        run_study("motorcycle", vary=VARY, samples=10, method="halton")
    with pytest.raises(InputError, match=r"seed must be a whole number in \[0, 2\^128\)"):
        run_study("motorcycle", vary=VARY, samples=10, seed=-1)
    with pytest.raises(InputError, match=r"samples must be a whole number >= 1, got 0"):
        run_study("motorcycle", vary=VARY, samples=0)
    with pytest.raises(InputError, match=r"unknown ISO 8608 road class"):
        run_study("motorcycle", vary=VARY, samples=10, metrics=["ride"], road_class="Z")


@pytest.mark.parametrize("method", ["random", "sobol", "lhs"])
def test_samples_do_not_depend_on_the_chunks(method):
    n, d = 3000, 2
    design = uniform_design(method, n, d, 42)
    whole = uniform_chunk(method, d, 42, 0, n, design)
    cuts = [0, 1, 700, BLOCK, BLOCK + 3, 2999, 3000]
    parts = np.concatenate([uniform_chunk(method, d, 42, a, b, design)
                            for a, b in zip(cuts[:-1], cuts[1:], strict=True)])
    assert np.array_equal(whole, parts)
    assert whole.shape == (n, d) and np.all((whole > 0) & (whole < 1))
    if method == "lhs":  # one point in each of the n strata of every column
        assert all(np.array_equal(np.sort(np.floor(whole[:, j] * n)), np.arange(n))
                   for j in range(d))
    if method == "random":  # another seed, other numbers
        assert not np.array_equal(whole, uniform_chunk(method, d, 43, 0, n))


def test_study_metrics_equal_modal_batch_of_its_samples_and_chunking_changes_nothing():
    r = run_study("motorcycle", vary=VARY, samples=500, seed=9)
    again = run_study("motorcycle", vary=VARY, samples=500, seed=9, chunk_size=77)
    assert r.to_dict() == again.to_dict()
    for name in r.metrics:
        assert np.array_equal(r.metrics[name], again.metrics[name], equal_nan=True)
    batch = modal_batch("motorcycle", samples=r.inputs)
    assert np.array_equal(r.metrics["bounce.damping_ratio"],
                          batch.by_name("damping_ratio")["bounce"], equal_nan=True)
    assert set(np.unique(r.inputs["m_s"])) == {200.0, 230.0}
    # the sample moments of the normal input within 5 standard errors of its definition
    assert abs(r.inputs["k_sf"].mean() - 20000) < 5 * 1500 / np.sqrt(500)


def test_summary_and_correlation_against_numpy():
    r = run_study("quarter_car", vary={"k_s": "uniform:15000:35000", "c_s": "normal:1500:600"},
                  samples=400, seed=2)
    assert r.failed == int(np.count_nonzero(r.inputs["c_s"] < 0)) > 0  # negative dampers
    assert r.failures() == {"parameter out of its range": r.failed}
    v = r.metrics["bounce.undamped_frequency_hz"]
    ok = np.isfinite(v)
    s = r.summary()["bounce.undamped_frequency_hz"]
    p05, p50, p95 = np.percentile(v[ok], [5, 50, 95])
    assert s == {"mean": pytest.approx(v[ok].mean()), "std": pytest.approx(v[ok].std(ddof=1)),
                 "p05": p05, "p50": p50, "p95": p95, "min": v[ok].min(), "max": v[ok].max()}
    c = r.correlation()["bounce.undamped_frequency_hz"]
    assert c["k_s"] == pytest.approx(np.corrcoef(r.inputs["k_s"][ok], v[ok])[0, 1], rel=1e-12)
    assert c["k_s"] > 0.95  # bounce frequency ~ sqrt(k_s): nearly linear over the range
    d = r.to_dict()
    assert set(d) >= {"samples", "seed", "failed", "metrics"}
    assert set(d["metrics"]["bounce.damping_ratio"]) == {"mean", "std", "p05", "p50", "p95",
                                                         "min", "max"}
    json.dumps(d, allow_nan=False)
    assert len(r.plot(["bounce.damping_ratio", "wheel hop.damping_ratio"]).axes) == 2
    assert len(r.plot_scatter("bounce.undamped_frequency_hz").axes) == 2


def test_ride_metrics_of_a_study():
    r = run_study("motorcycle", vary={"c_sf": "lognormal:1400:0.3"}, samples=6, seed=1,
                  metrics="modes,ride", road_class="D", speed=25.0)
    assert {"rms.acc_s", "weighted_acc_wk", "tire_load_ratio.front",
            "bounce.undamped_frequency_hz"} <= set(r.metrics)
    assert r.options == {"metric_groups": ["modes", "ride"], "road_class": "D", "speed": 25.0}


def test_a_fresh_seed_is_reported_and_reproduces_the_run():
    r = run_study("quarter_car", vary={"k_s": "normal:24000:1000"}, samples=20)
    again = run_study("quarter_car", vary={"k_s": "normal:24000:1000"}, samples=20, seed=r.seed)
    assert np.array_equal(r.inputs["k_s"], again.inputs["k_s"])


def test_the_local_study_does_not_import_dask(monkeypatch):
    # a None entry in sys.modules makes any import of that name raise ImportError
    for name in ("dask", "distributed", "dask.distributed"):
        monkeypatch.setitem(sys.modules, name, None)
    r = run_study("quarter_car", vary={"k_s": "normal:24000:1000"}, samples=50, seed=1)
    assert r.samples == 50 and r.failed == 0


# ---------------------------------------------------------------------------------- CLI


def run(capsys, *argv):
    status = main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


def test_cli_study_json(capsys):
    status, out, err = run(capsys, "study", "--model", "quarter_car", "--samples", "64",
                           "--vary", "k_s=normal:24000:2000", "--vary", "c_s=values:1500,2000",
                           "--seed", "5", "--json")
    assert status == 0, err
    d = json.loads(out)
    assert (d["samples"], d["seed"], d["failed"]) == (64, 5, 0)
    ref = run_study("quarter_car", vary={"k_s": "normal:24000:2000", "c_s": "values:1500,2000"},
                    samples=64, seed=5)
    assert d["metrics"] == ref.to_dict()["metrics"]
    assert set(d["metrics"]) == {f"{m}.{f}" for m in ("bounce", "wheel hop") for f in (
        "undamped_frequency_hz", "natural_frequency_hz", "damped_frequency_hz",
        "damping_ratio")}


@pytest.mark.parametrize("argv, message", [
    (["--vary", "k_sf=normal:1"], "motovert study: error: distribution 'normal:1' of k_sf "
                                  "(form normal:MEAN:STD): takes 2 numbers, got 1"),
    (["--vary", "k_zz=normal:1:2"], "motovert study: error: unknown motorcycle parameter "
                                    "'k_zz' to vary; valid: m_s, I_y"),
    (["--vary", "k_sf"], "motovert study: error: --vary takes KEY=DIST:ARGS (e.g. "
                         "k_sf=normal:20000:1500), got 'k_sf'"),
    (["--vary", "k_sf=normal:1:2", "--vary", "k_sf=normal:1:3"],
     "motovert study: error: parameter k_sf is varied twice"),
    (["--vary", "k_sf=normal:1:2", "--metrics", "modes,noise"],
     "motovert study: error: unknown metric group (--metrics) 'noise'; valid: 'modes', 'ride'"),
    (["--vary", "k_sf=normal:1:2", "--workers", "2", "--scheduler", "tcp://x:1"],
     "not allowed with argument"),
])
def test_cli_study_refuses_bad_options_in_one_line(capsys, argv, message):
    status, out, err = run(capsys, "study", "--samples", "10", *argv)
    assert status == 2 and out == ""
    assert message in err and len(err.strip().splitlines()) == 1


def test_cli_study_text_and_figure(capsys, tmp_path):
    path = tmp_path / "hist.png"
    status, out, err = run(capsys, "study", "--model", "quarter_car", "--samples", "32",
                           "--vary", "k_s=uniform:20000:30000", "--seed", "1", "--method",
                           "lhs", "--out", str(path))
    assert status == 0, err
    assert "32 samples (lhs, seed 1), 0 failed" in out and path.stat().st_size > 0


def test_docstring_examples():
    import doctest

    import motovert.analysis.modal_batch
    import motovert.analysis.ride_batch
    import motovert.plotting.study
    import motovert.study
    import motovert.study.run

    for module in (motovert.analysis.modal_batch, motovert.analysis.ride_batch,
                   motovert.plotting.study, motovert.study, motovert.study.run):
        result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
        assert result.failed == 0 and result.attempted > 0, module.__name__


def test_a_model_object_that_cannot_travel_is_refused_before_dask_is_used():
    from pathlib import Path

    from motovert.models import load_model

    model = load_model(Path(__file__).parent / "data" / "bounce_pitch.toml")
    with pytest.raises(InputError, match=r"model 'bounce_pitch_trailer' is an object that "
                                         r"cannot be sent to Dask workers"):
        run_study(model, vary={"m_s": "normal:230:10"}, samples=4, client=object())
    # locally the object itself is used
    assert run_study(model, vary={"m_s": "normal:230:10"}, samples=4, seed=1).failed == 0


def test_summaries_over_several_blocks_equal_numpy():
    # the centred sums run block by block (bounded temporaries at 10^7 samples): over three
    # blocks and a NaN they equal numpy's one-shot std and corrcoef to round-off (1e-12)
    from motovert.study.result import _BLOCK, _pearson, _summary

    rng = np.random.default_rng(1)
    x = rng.normal(3.0, 2.0, 3 * _BLOCK + 17)
    y = 0.3 * x + rng.normal(0.0, 1.0, x.size)
    y[5] = np.nan
    ok = np.isfinite(y)
    assert _summary(y)["std"] == pytest.approx(np.std(y[ok], ddof=1), rel=1e-12)
    assert _pearson(x, y, ok) == pytest.approx(np.corrcoef(x[ok], y[ok])[0, 1], rel=1e-12)
