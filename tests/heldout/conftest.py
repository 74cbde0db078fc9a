"""The held-out vehicles as files, shared by the held-out physics tests of this folder."""

import pytest
from references.heldout import BIKE, CHAIN_GRAPH, HALF, INPLANE, QC_GRAPH, params_file

from motovert.models import load_model


@pytest.fixture(scope="module")
def qc_model(tmp_path_factory):
    return _graph_model(tmp_path_factory, "qc_odd", QC_GRAPH)


@pytest.fixture(scope="module")
def bike_file(tmp_path_factory):
    return params_file(tmp_path_factory, "motorcycle", "odd_bike", BIKE)


@pytest.fixture(scope="module")
def half_file(tmp_path_factory):
    return params_file(tmp_path_factory, "half_car", "odd_half", HALF)


@pytest.fixture(scope="module")
def chain_model(tmp_path_factory):
    return _graph_model(tmp_path_factory, "seat_chain", CHAIN_GRAPH)


@pytest.fixture(scope="module")
def inplane_file(tmp_path_factory):
    return params_file(tmp_path_factory, "motorcycle_inplane", "raked", INPLANE)


def _graph_model(tmp_path_factory, name, text):
    """(path, model) of a graph file written from ``text``."""
    path = tmp_path_factory.mktemp("heldout") / f"{name}.toml"
    path.write_text(text, encoding="utf-8")
    return path, load_model(path)
