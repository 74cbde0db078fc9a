"""The model zoo: vehicles built from linear graphs, with parameter sets.

>>> from motovert.models import get_model
>>> bike = get_model("motorcycle")
>>> bike.coordinates
['z_s', 'theta', 'z_uf', 'z_ur']
"""

from functools import cache
from pathlib import Path

from motovert._validate import check_choice
from motovert.models import (
    half_car,
    motorcycle,
    motorcycle_inplane,
    motorcycle_rider,
    quarter_car,
)
from motovert.models.base import STANDARD_GRAVITY, Output, VehicleModel
from motovert.models.custom import load_model, model_from_graph
from motovert.models.parameters import ParameterSet, Schema, Spec

__all__ = ["MODELS", "get_model", "as_model", "model_from_graph", "load_model",
           "is_model_file", "STANDARD_GRAVITY", "Output", "VehicleModel", "ParameterSet",
           "Schema", "Spec"]

_BUILDERS = {"motorcycle": motorcycle.build, "quarter_car": quarter_car.build,
             "half_car": half_car.build, "motorcycle_rider": motorcycle_rider.build,
             "motorcycle_inplane": motorcycle_inplane.build}

#: Names of the built-in models.
MODELS = tuple(_BUILDERS)


#: Suffixes of graph files that :func:`get_model` reads with :func:`load_model`.
MODEL_FILE_SUFFIXES = (".toml", ".json")


def is_model_file(name):
    """True if ``name`` names a graph file (by its suffix) rather than a built-in model."""
    return isinstance(name, (str, Path)) and Path(name).suffix.lower() in MODEL_FILE_SUFFIXES


def get_model(name="motorcycle"):
    """The built-in model called ``name``, or the model of a graph file.

    Built-in models are formulated once per process, then cached; a graph file
    (``.toml`` or ``.json``, see :func:`load_model`) is read again when it changes.

    Parameters
    ----------
    name : str or path
        One of :data:`MODELS`, or the path of a graph file.

    Returns
    -------
    VehicleModel

    Raises
    ------
    InputError
        For an unknown model name or an unreadable graph file.
    GraphError, ParameterError
        For a graph file that does not describe a valid model.
    """
    if is_model_file(name):
        path = Path(name).resolve()
        try:
            stat = path.stat()
        except OSError:
            stat = None  # load_model reports it with the user's path
        if stat is None:
            return load_model(name)
        return _load(path, stat.st_mtime_ns, stat.st_size, str(name))
    check_choice(name, "model", MODELS)
    return _build(name)


@cache
def _load(path, mtime_ns, size, given):
    # keyed by the file's identity (a changed file is read again); messages name the path
    # as the user gave it, not the resolved one
    return load_model(given)


def as_model(model):
    """``model`` itself if it is a :class:`VehicleModel`, else the built-in model it names.

    Raises
    ------
    InputError
        For an unknown name or an object that is not a model.
    """
    if isinstance(model, VehicleModel):
        return model
    if isinstance(model, str):
        return get_model(model)
    from motovert.errors import InputError

    if isinstance(model, Path):
        return get_model(model)
    raise InputError(f"expected a VehicleModel, a model name ({', '.join(MODELS)}) or a "
                     f"graph file, got {type(model).__name__}")


@cache
def _build(name):
    return _BUILDERS[name]()
