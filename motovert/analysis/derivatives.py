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

__all__ = ["MatrixDerivatives", "model_derivatives", "check_equilibrium_reference",
           "require_symbolic_outputs"]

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



def require_symbolic_outputs(model):
    """Refuse a planar ``model``, whose outputs have no parameter derivatives (InputError).

    Called before any work by what needs them (:func:`model_derivatives`, the ride
    gradient of sensitivities and tune): the planar bike's modal work took half a minute
    before the refusal.
    """
    if getattr(getattr(model, "graph", None), "planar", False):
        # its outputs hold each joint's variable as an implemented (numeric) function of
        # the coordinates: their static values (q = 0 inside d/dq f(q)) cannot be taken
        # symbolically (sympy: "Can't calculate derivative wrt 0")
        raise InputError(f"parameter derivatives of outputs (ride sensitivities, tune) need "
                         f"the symbolic outputs of a vertical model; {model.name} is planar "
                         "(its joint functions are numeric): vary its parameters with "
                         "motovert study")


def model_derivatives(model, values, outputs, wrt=None):
    """Matrices, output rows, static output values and wheelbase with their derivatives.

    Parameters
    ----------
    model : VehicleModel
    values : mapping of str -> float
        Every schema parameter [SI] (gravity is the model's own).
    outputs : sequence of str
        Output names whose linearised rows are wanted.
    wrt : sequence of str, optional
        Parameters to differentiate by (default every schema key).

    Returns
    -------
    MatrixDerivatives
    """
    outputs = tuple(outputs)
    if outputs:
        require_symbolic_outputs(model)
    wrt = tuple(model.schema if wrt is None else wrt)
    unknown = [p for p in wrt if p not in model.schema]
    if unknown:
        raise InputError(f"unknown {model.name} parameter(s) {', '.join(map(repr, unknown))}; "
                         f"valid: {', '.join(model.schema)}")
    fn, keys, shapes, args = _compiled(model, outputs, wrt)
    given = {**values, **({"g": model.gravity} if "g" in args else {})}
    flat = fn(*[float(given[a]) for a in args])
    value, deriv, start = {}, {}, 0
    for key, shape in zip(keys, shapes, strict=True):
        size = int(np.prod(shape))
        block = flat[start:start + size * (1 + len(wrt))].reshape((1 + len(wrt),) + shape)
        value[key], deriv[key] = block[0], block[1:]
        start += size * (1 + len(wrt))
    return MatrixDerivatives(list(wrt), {p: float(values[p]) for p in wrt}, value, deriv,
                             list(outputs))


def _blocks(model, outputs):
    """The symbolic matrices, output rows, static output values and wheelbase."""
    lin = model.linear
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
    return blocks


@lru_cache(maxsize=32)
def _compiled(model, outputs, wrt):
    """One numpy function returning every entry and its derivatives (cached per model)."""
    symbols = list(model.linear.eom.parameters)
    args = [s.name for s in symbols]
    wrt = [sp.Symbol(p) for p in wrt]
    keys, shapes, entries = [], [], []
    for key, matrix in _blocks(model, outputs).items():
        keys.append(key)
        shapes.append(matrix.shape)
        flat = [sp.sympify(e) for e in matrix]
        entries += flat
        for p in wrt:  # entry by entry: most entries are constants or free of p
            entries += [e.diff(p) if p in e.free_symbols else sp.S.Zero for e in flat]
    numbers = np.array([float(e) if e.is_number else 0.0 for e in entries])
    where = [i for i, e in enumerate(entries) if not e.is_number]
    # one function with common subexpressions shared, for the symbolic entries only
    fn = sp.lambdify(symbols, [entries[i] for i in where], modules="numpy", cse=True)

    def evaluate(*vals):
        out = numbers.copy()
        if where:
            out[where] = fn(*vals)
        return out

    return evaluate, keys, shapes, args
