"""Parameter derivatives of a model's linear matrices, from its symbolic linearisation.

The built-in models (and any graph whose springs carry balancing preloads) are
linearised about a reference configuration that *is* the static equilibrium for every
parameter set.  Their matrices ``M, C, K, E_road, E_road_vel``, the linearised rows of
their outputs, the static value of each output (the static tyre loads) and the wheelbase
are then closed-form expressions of the parameters, and so are their derivatives
``d/dp``: sympy differentiates them once per model, and one compiled numpy function
(``sympy.lambdify`` with shared subexpressions, cached) returns the values and the derivatives
for a parameter set.  No finite differences anywhere.

A graph without balancing preloads is linearised about a numerically solved
equilibrium whose derivative is not in closed form; :func:`model_derivatives` refuses it.
"""

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import sympy as sp

from motovert.errors import InputError

__all__ = ["MatrixDerivatives", "model_derivatives", "check_equilibrium_reference"]

_MATRICES = ("M", "C", "K", "E_road", "E_road_vel")
_ROWS = ("q", "qd", "qdd", "road", "road_vel")


@dataclass(frozen=True)
class MatrixDerivatives:
    """Values and parameter derivatives of a model's linear matrices for one parameter set.

    Attributes
    ----------
    params : list of str
        The parameters differentiated by, in order (the model's schema keys).
    values : dict of str -> float
        The parameter values [SI].
    value : dict of str -> ndarray
        ``M, C, K, E_road, E_road_vel`` [SI] and, per output, its rows
        ``(output, key)`` for key in q, qd, qdd, road, road_vel; ``static`` (n_out,)
        the outputs' static values (a tyre force: its static load [N]); ``wheelbase``
        [m] (NaN for one road).
    deriv : dict of str -> ndarray
        The same entries differentiated, with a leading axis over ``params``.
    outputs : list of str
    """

    params: list
    values: dict
    value: dict
    deriv: dict
    outputs: list


def check_equilibrium_reference(model, numeric):
    """Refuse a model whose reference configuration is not its static equilibrium.

    Raises
    ------
    InputError
        Naming the model and the sag [m, rad] found, when ``numeric.q_eq`` is not zero.
    """
    sag = float(np.max(np.abs(numeric.q_eq), initial=0.0))
    if sag > 1e-12:
        raise InputError(f"analytic sensitivities need a model linearised about its static "
                         f"equilibrium (springs with balancing preloads); {model.name} sags "
                         f"by {sag:.3g} m or rad from its reference configuration")


def model_derivatives(model, values, outputs):
    """Matrices, output rows, static output values and wheelbase with their derivatives.

    Parameters
    ----------
    model : VehicleModel
    values : mapping of str -> float
        Every schema parameter [SI] (gravity is the model's own).
    outputs : sequence of str
        Output names whose linearised rows are wanted.

    Returns
    -------
    MatrixDerivatives
    """
    outputs = tuple(outputs)
    fn, keys, shapes, args, params = _compiled(model, outputs)
    given = {**values, **({"g": model.gravity} if "g" in args else {})}
    flat = fn(*[float(given[a]) for a in args])
    value, deriv, start = {}, {}, 0
    for key, shape in zip(keys, shapes, strict=True):
        size = int(np.prod(shape))
        block = flat[start:start + size * (1 + len(params))].reshape((1 + len(params),) + shape)
        value[key], deriv[key] = block[0], block[1:]
        start += size * (1 + len(params))
    return MatrixDerivatives(list(params), {p: float(values[p]) for p in params}, value, deriv,
                             list(outputs))


@lru_cache(maxsize=32)
def _compiled(model, outputs):
    """One numpy function returning every entry and its derivatives (cached per model)."""
    lin = model.linear
    symbols = list(lin.eom.parameters)
    args = [s.name for s in symbols]
    params = [k for k in model.schema if k in args]
    wrt = [sp.Symbol(p) for p in params]
    blocks = {name: sp.Matrix(getattr(lin, name)) for name in _MATRICES}
    signals = lin.eom.signals
    at_rest = {x: 0 for key in ("q", "qd", "qdd", "road", "road_vel", "force")
               for x in getattr(signals, key)}
    static = []
    for o in outputs:
        expr = model.outputs[o].expr
        rows = lin.output(expr)
        for key in _ROWS:
            blocks[f"{o}:{key}"] = sp.Matrix(rows[key]) if rows[key].shape[1] else sp.zeros(1, 0)
        static.append(sp.sympify(expr).xreplace(at_rest))
    blocks["static"] = sp.Matrix(static) if static else sp.zeros(0, 1)
    wb = model.wheelbase
    blocks["wheelbase"] = sp.Matrix([[sp.nan if wb is None else sp.sympify(wb)]])
    keys, shapes, entries = [], [], []
    for key, matrix in blocks.items():
        keys.append(key)
        shapes.append(matrix.shape)
        entries += list(matrix)
        for p in wrt:
            entries += list(matrix.diff(p))
    # one flat list with common subexpressions shared: a parameter set is one call
    fn = sp.lambdify(symbols, [sp.sympify(e) for e in entries], modules="numpy", cse=True)

    def evaluate(*vals):
        return np.asarray(fn(*vals), dtype=float).ravel()

    return evaluate, keys, shapes, args, params
