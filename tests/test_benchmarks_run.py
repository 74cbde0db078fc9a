"""The formulation benchmark still runs (its N=2 case once; no timing is asserted)."""

import importlib.util
from pathlib import Path

import sympy as sp

SCRIPT = Path(__file__).resolve().parents[1] / "benchmarks" / "formulation.py"


def _load():
    spec = importlib.util.spec_from_file_location("benchmark_formulation", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_formulation_benchmark_chain_of_two_runs_and_agrees():
    bench = _load()
    seconds, ours = bench.best_time(lambda: bench.motovert_chain(2), 1)
    theirs = bench.mechanics_chain(2)
    assert seconds >= 0
    assert bench.same_matrices(ours, theirs)
    m_1, m_2 = sp.symbols("m_1 m_2")
    assert ours["M"] == sp.diag(m_1, m_2)
    assert [label for label, *_ in bench.cases((2,))] == ["motorcycle 4-DOF", "chain N=2"]
