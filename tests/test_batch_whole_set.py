"""The whole-set check of a model (a geometry that makes no vehicle) in the batched paths.

A set the one-set analyses refuse (``modal_analysis`` raises ParameterError) must be a
marked, invalid row of a batch, not a row of numbers; and the check runs once per distinct
combination of the values it reads, so that a batch of stiffnesses pays for it once.  The
reference is the check itself, run on every set one by one.
"""

import numpy as np
import pytest

from motovert.analysis.ride_batch import ride_batch
from motovert.errors import ParameterError
from motovert.modal import modal_analysis, modal_batch
from motovert.models import get_model
from motovert.models.parameters import Schema, Spec


def _one_by_one(check, fixed, varied):
    """The message for each failing row (None where the set passes), set by set."""
    n = len(next(iter(varied.values())))
    out = []
    for i in range(n):
        try:
            check({**fixed, **{k: float(v[i]) for k, v in varied.items()}})
            out.append(None)
        except ParameterError as error:
            out.append(str(error))
    return out


def _from_groups(groups, n):
    out = [None] * n
    for rows, error in groups:
        assert np.all(np.diff(rows) > 0)  # each group ascending
        for i in rows:
            assert out[i] is None  # a row in one group only
            out[i] = str(error)
    return out


def _branching_check(v):
    """Reads b only when a > 0 and c only when b > 1: the path depends on the values."""
    v.get("unused")
    if v["a"] > 0 and v["b"] > 1 and v["c"] > v["b"]:
        raise ParameterError(f"c must not exceed b [m], got c = {v['c']:g} > b = {v['b']:g}")
    if v["a"] < -1:
        raise ParameterError(f"a must be >= -1 [m], got {v['a']:g}")


def _counting(check):
    calls = []

    def counted(v):
        calls.append(1)
        check(v)

    return counted, calls


def test_failures_equal_the_check_run_set_by_set_on_a_branching_check():
    rng = np.random.default_rng(3)
    n = 400
    varied = {"a": rng.choice([-2.0, -0.5, 0.5, 1.0], n), "b": rng.choice([0.5, 2.0, 3.0], n),
              "c": rng.uniform(0.0, 4.0, n)}
    schema = Schema("toy", {k: Spec(k, "m", "real") for k in "abcd"}, check=_branching_check)
    got = _from_groups(schema.failures({"d": 1.0}, varied), n)
    assert got == _one_by_one(_branching_check, {"d": 1.0}, varied)
    assert any(got) and not all(got)  # both outcomes met


def test_failures_run_the_check_once_when_it_reads_no_varied_key():
    check, calls = _counting(_branching_check)
    schema = Schema("toy", {k: Spec(k, "m", "real") for k in "abcd"}, check=check)
    varied = {"d": np.linspace(1.0, 2.0, 1000)}  # the check never reads d
    assert schema.failures({"a": -2.0, "b": 0.0, "c": 0.0}, varied)[0][0].size == 1000
    assert len(calls) == 1
    calls.clear()
    varied = {"a": np.tile([0.5, -3.0], 500), "d": np.linspace(1.0, 2.0, 1000)}
    groups = schema.failures({"b": 0.0, "c": 0.0}, varied)  # a read, b read (<= 1), c not
    assert len(calls) == 2  # one per distinct value of a: d is never read
    assert [g[0].tolist() for g in groups] == [list(range(1, 1000, 2))]


@pytest.fixture(scope="module")
def inplane():
    model = get_model("motorcycle_inplane")
    return model, model.params()


def test_modal_batch_marks_the_geometry_modal_analysis_refuses(inplane):
    model, p = inplane
    x_g = np.array([p["x_G"], 5.0, -0.3, 0.6])  # 5 m and -0.3 m: not between the axles
    b = modal_batch(model, samples={"x_G": x_g})
    assert b.valid.tolist() == [True, False, False, True]
    assert b.failures() == {"parameter out of its range": 2}
    assert np.all(np.isnan(b.undamped_frequency_hz[~b.valid]))
    for i in (1, 2):
        with pytest.raises(ParameterError, match="x_G must lie between the axles"):
            modal_analysis(model, p.replace(x_G=float(x_g[i])))
    one = modal_analysis(model, p.replace(x_G=0.6))
    assert np.allclose(b.undamped_frequency_hz[3], [m.undamped_frequency_hz for m in one.modes],
                       rtol=1e-9)  # the same eigenproblem by two routes: round-off only


def test_ride_batch_marks_the_geometry_the_one_set_path_refuses(inplane):
    model, p = inplane
    b = ride_batch(model, samples={"x_G": np.array([p["x_G"], 5.0])})
    assert b.valid.tolist() == [True, False]


def test_numeric_names_the_first_set_that_makes_no_bike(inplane):
    model, p = inplane
    with pytest.raises(ParameterError, match=r"x_G must lie between the axles.*got 5 "
                                             r"\(set \(2,\) of the parameter arrays\)"):
        model.numeric(p, x_G=np.array([0.7, 0.6, 5.0, -1.0]))


@pytest.mark.parametrize("read", [lambda v: dict(v)["a"] < 0,
                                  lambda v: v == {"a": -1.0, "b": 0.0}])
def test_failures_see_a_check_that_reads_the_whole_set(read):
    """A check may read its values whole (a copy, a comparison): those reads count too,
    so the sets are still told apart by them."""
    def whole(v):
        if read(v):
            raise ParameterError("this set makes no vehicle")

    schema = Schema("toy", {k: Spec(k, "m", "real") for k in "ab"}, check=whole)
    varied = {"a": np.array([1.0, -1.0, 2.0, -1.0])}
    got = _from_groups(schema.failures({"b": 0.0}, varied), 4)
    assert got == _one_by_one(whole, {"b": 0.0}, varied)
    assert [g is not None for g in got] == [False, True, False, True]
