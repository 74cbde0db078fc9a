"""The benchmark scripts still run (tiny sizes, once; no timing is asserted)."""

import importlib.util
import sys
from pathlib import Path

import numpy as np
import sympy as sp

BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"


def _load(name):
    spec = importlib.util.spec_from_file_location(f"benchmark_{name}", BENCHMARKS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


def test_formulation_benchmark_chain_of_two_runs_and_all_three_methods_agree():
    bench = _load("formulation")
    first, best, ours = bench.timings(lambda: bench.motovert_chain(2), 1)
    assert 0 <= best <= first
    assert bench.same_matrices(ours, bench.mechanics_chain(2))
    assert bench.same_matrices(ours, bench.kane_chain(2))
    m_1, m_2 = sp.symbols("m_1 m_2")
    assert ours["M"] == sp.diag(m_1, m_2)
    assert [label for label, *_ in bench.cases((2,))] == ["motorcycle 4-DOF", "chain N=2"]


def test_numeric_many_benchmark_runs_on_ten_sets():
    bench = _load("first_calls")
    row = bench.numeric_many(repeat=1, n_sets=10)
    assert row["n_sets"] == 10 and np.isfinite(row["theirs"])


def test_study_benchmark_runs_on_tiny_sizes():
    bench = _load("study")
    t_batch, t_eig, t_one = bench.modal_row(200, loop_n=2)
    assert t_batch > 0 and t_eig > 0 and t_one > 0


def test_report_benchmark_import_floor_runs_once():
    bench = _load("report")
    wall, cpu = bench.import_floor(1)
    assert wall > 0 and cpu > 0
