"""A study on Dask gives exactly the local result for the same seed.

One in-process cluster (threads) and one cluster of two worker processes, each started
once for the module; small studies of six chunks each, so tasks land on both workers.
"""

import numpy as np
import pytest

from motovert.study import run_study

distributed = pytest.importorskip("distributed")  # installed with the test extra

VARY = {"k_s": "normal:24000:1500", "c_s": "uniform:900:2000"}


def _same(a, b):
    assert a.to_dict() == b.to_dict()
    assert set(a.metrics) == set(b.metrics)
    for name in a.metrics:
        assert np.array_equal(a.metrics[name], b.metrics[name], equal_nan=True), name
    for key in a.inputs:
        assert np.array_equal(a.inputs[key], b.inputs[key])


@pytest.fixture(scope="module")
def local():
    return {method: run_study("quarter_car", vary=VARY, samples=120, seed=21, method=method)
            for method in ("random", "lhs")}


@pytest.fixture(scope="module")
def threads_client():
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  dashboard_address=":0") as cluster, \
            distributed.Client(cluster) as client:
        yield client


@pytest.fixture(scope="module")
def processes_client():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=":0") as cluster, \
            distributed.Client(cluster) as client:
        yield client


@pytest.mark.parametrize("method", ["random", "lhs"])
def test_in_process_cluster_equals_the_local_run(local, threads_client, method):
    remote = run_study("quarter_car", vary=VARY, samples=120, seed=21, method=method,
                       chunk_size=20, client=threads_client)
    _same(local[method], remote)


def test_two_process_cluster_equals_the_local_run(local, processes_client):
    remote = run_study("quarter_car", vary=VARY, samples=120, seed=21, chunk_size=20,
                       client=processes_client)
    _same(local["random"], remote)
    assert len(processes_client.scheduler_info()["workers"]) == 2


def test_the_cli_with_two_workers_equals_the_local_run():
    # from the command line in a fresh process, as a user runs it: a local cluster of two
    # worker processes started and closed by `motovert study --workers 2`
    import json
    import os
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(root), *filter(None, [os.environ.get("PYTHONPATH")])])}
    argv = [sys.executable, "-m", "motovert", "study", "--model", "quarter_car", "--samples",
            "48", "--vary", "k_s=normal:24000:1500", "--vary", "c_s=uniform:900:2000",
            "--seed", "8", "--workers", "2", "--json"]
    done = subprocess.run(argv, capture_output=True, text=True, env=env, timeout=120)
    assert done.returncode == 0, done.stderr
    ref = run_study("quarter_car", vary=VARY, samples=48, seed=8)
    assert json.loads(done.stdout) == json.loads(json.dumps(ref.to_dict()))
