"""One evaluation interface for a vehicle model or a python-control system: :class:`Plant`.

A :class:`~motovert.models.VehicleModel` is evaluated straight from its second-order form
``M q'' + C q' + K q = E_r r + E_v r' + E_f u``, for all frequencies (and parameter sets)
in one batched :func:`numpy.linalg.solve`; a :class:`control.StateSpace` with named inputs
and outputs (e.g. a closed loop) through its resolvent ``C (j w I - A)^-1 B + D``,
vectorised over frequencies (by an eigendecomposition of A when it is well conditioned,
else by batched solves).  The frequency response (:mod:`motovert.analysis.frequency`) and
the random-road ride (:mod:`motovert.analysis.ride`) both evaluate systems through it.
"""

__all__ = ["Plant", "grows_with_road_velocity"]

import numpy as np
import sympy as sp

from motovert._validate import check_positive, name_list
from motovert.errors import InputError
from motovert.graph import numeric_function, state_matrix
from motovert.lti import grows_with_road_velocity

# Eigendecomposition of A is used for the state-space resolvent while cond(V) stays below
# this; the round-off of C V diag(1/(s - lambda)) V^-1 B is then ~cond(V) eps ~ 1e-10.
EIG_COND_LIMIT = 1e6
_SOLVE_CHUNK = 2048  # frequencies per batched solve of the state-space fallback

# --------------------------------------------------------------------------- systems

_KNOWN_UNITS = (("acc_theta", "rad/s^2"), ("acc", "m/s^2"), ("theta", "rad"), ("travel", "m"),
                ("force", "N"), ("z_", "m"))


def _guess_unit(name):
    """Unit of a state-space output by the naming convention of the model zoo ('' if unknown)."""
    return next((unit for prefix, unit in _KNOWN_UNITS if name.startswith(prefix)
                 or (prefix == "force" and "force" in name)), "")


def _input_unit(name):
    if name.startswith("road"):
        return "m/s" if name.endswith("_vel") else "m"
    return "N" if "force" in name else ""


def _road_layout(inputs):
    """(front, rear, combined name) for a road pair, (name, None, name) for one road, or None."""
    roads = [n for n in inputs if n.startswith("road")]
    for front, rear, single in (("road_front", "road_rear", "road"),
                                ("road_front_vel", "road_rear_vel", "road_vel")):
        if set(roads) == {front, rear}:
            return front, rear, single
    if len(roads) == 1:
        return roads[0], None, roads[0]
    return None


def _model_road_layout(roads):
    """(front, rear, combined name) of a model's road inputs: the first is the leading wheel.

    One road input is its own single road; two are the front and rear wheels of one road
    at a speed, the second trailing by the model's wheelbase (combined input ``road``).
    """
    if len(roads) == 1:
        return roads[0], None, roads[0]
    if len(roads) == 2:
        return roads[0], roads[1], "road"
    return None


class Plant:
    """A model (with its numeric matrices) or a state space, behind one evaluation interface.

    The frequency-domain analyses (:func:`frequency_response`, :func:`transmissibility`,
    :mod:`motovert.ride`) evaluate either kind of system through it.

    Parameters
    ----------
    system : VehicleModel, str or control.StateSpace (or TransferFunction)
        The system; a string names a built-in model or a graph file.
    params : optional
        The parameter set of a model.
    wheelbase : float, optional
        Distance [m] between the road inputs of a state space (a model has its own).
    param_arrays : dict, optional
        Arrays of parameter values of a model, for many sets in one call.

    Attributes
    ----------
    name, params : str
    outputs, inputs : list of str
    units, input_units : dict of str -> str
    roads : tuple or None
        ``(front, rear, combined)`` road input names (``rear`` None for one road).
    wheelbase : float or ndarray or None
        [m]
    """

    def __init__(self, system, params=None, *, wheelbase=None, param_arrays=None):
        from motovert.models import VehicleModel

        if isinstance(system, str):
            from motovert.models import get_model

            system = get_model(system)
        if not isinstance(system, VehicleModel):
            import control  # only for python-control systems: a model needs none of it

            if isinstance(system, control.TransferFunction):
                system = control.ss(system)
        self.model = self.ss = self.numeric = None
        if isinstance(system, VehicleModel):
            if wheelbase is not None:
                raise InputError(f"wheelbase is given by the {system.name} parameters (a + b); "
                                 "wheelbase= applies to a control.StateSpace only")
            pset = system.params(params)
            self.model, self.name, self.params = system, system.name, pset.name
            self.numeric = system.numeric(pset, **(param_arrays or {}))
            self.outputs = system.output_names
            self.units = {n: o.unit for n, o in system.outputs.items()}
            self.inputs = system.road_inputs + system.force_inputs
            self.wheelbase = self._model_wheelbase()
        elif isinstance(system, control.StateSpace):
            if params is not None or param_arrays:
                raise InputError("params and param_arrays apply to a VehicleModel, not to a "
                                 "control.StateSpace (its matrices are already numbers)")
            if not system.isctime():
                raise InputError("the frequency response needs a continuous-time system, got "
                                 f"a discrete-time one (dt = {system.dt})")
            self.ss, self.name, self.params = system, system.name, None
            self.outputs, self.inputs = list(system.output_labels), list(system.input_labels)
            self.units = {n: _guess_unit(n) for n in self.outputs}
            self.wheelbase = None if wheelbase is None else check_positive(
                wheelbase, "wheelbase", "m", error=InputError)
        else:
            raise InputError("expected a VehicleModel, a model name or a control.StateSpace, "
                             f"got {type(system).__name__}")
        self.input_units = {n: _input_unit(n) for n in self.inputs}
        if self.model is not None:  # a model knows its road inputs, whatever their names
            self.roads = _model_road_layout(self.model.road_inputs)
            self.input_units.update(dict.fromkeys(self.model.road_inputs, "m"))
        else:
            self.roads = _road_layout(self.inputs)

    @staticmethod
    def input_unit(name):
        """Unit of an input by its name: road heights [m], road velocities [m/s], forces [N]."""
        return _input_unit(name)

    def delay(self, speed):
        """Wheelbase delay tau = wheelbase / V [s] of a road pair (raises without wheelbase)."""
        if self.wheelbase is None:
            raise InputError(f"{self.name} has two road inputs ({self.roads[0]}, "
                             f"{self.roads[1]}): give its wheelbase= [m] for a single road at "
                             "speed V")
        return self.wheelbase / speed

    def require_roads(self):
        """Raise an InputError unless there is one road input or a front/rear pair."""
        if self.roads is not None:
            return
        if self.model is not None:
            roads = self.model.road_inputs
            raise InputError(f"{self.name} has {len(roads)} road inputs"
                             f"{' (' + ', '.join(roads) + ')' if roads else ''}; a road "
                             "analysis drives one road input, or two (front and rear wheel)")
        raise InputError(f"{self.name} has no road input (inputs named road, or road_front "
                         f"and road_rear); its inputs: {', '.join(self.inputs)}")

    def _model_wheelbase(self):
        expr = self.model.wheelbase
        if expr is None:
            return None
        expr = sp.sympify(expr)
        symbols = sorted(expr.free_symbols, key=lambda s: s.name)
        fn = numeric_function(symbols, [expr])
        value = fn(*[self.numeric.values[s.name] for s in symbols])[..., 0]
        return float(value) if value.ndim == 0 else value

    def check_names(self, names, valid, kind):
        if names is None:
            return list(valid)
        names = name_list(names, f"{self.name} {kind}")
        unknown = [n for n in names if n not in valid]
        if unknown or not names:
            raise InputError(f"unknown {self.name} {kind}(s) {', '.join(map(repr, unknown))}; "
                             f"valid: {', '.join(valid)}" if unknown else
                             f"no {kind}s selected; valid: {', '.join(valid)}")
        return names

    def poles(self):
        """Eigenvalues [rad/s] of the system (first parameter set of a batch)."""
        if self.ss is not None:
            return np.linalg.eigvals(self.ss.A) if self.ss.nstates else np.zeros(0)
        M, C, K = (np.reshape(x, (-1,) + x.shape[-2:])[0] for x in
                   (self.numeric.M, self.numeric.C, self.numeric.K))
        return np.linalg.eigvals(state_matrix(M, C, K))

    def improper(self, roads, outputs):
        """Per output (n_out,): does its response to any of the road inputs ``roads`` grow
        like s at high frequency (:func:`grows_with_road_velocity`, in any set of a batch)?
        A state space is proper: never."""
        if self.model is None:
            return np.zeros(len(outputs), dtype=bool)
        maps = self.model.output_maps(self.numeric)
        rows = [self.model.output_names.index(o) for o in outputs]
        cols = [self.model.road_inputs.index(r) for r in roads]
        grows = grows_with_road_velocity(
            self.numeric.M, self.numeric.E_road_vel[..., :, cols], maps["qdd"][..., rows, :],
            maps["road_vel"][..., rows, :][..., cols])
        return np.reshape(grows, (-1, len(outputs))).any(axis=0)

    def response(self, freq_hz, inputs, outputs):
        """Complex response, shape batch + (n_out, n_in, n_freq), for raw input names."""
        s = 2j * np.pi * np.asarray(freq_hz, dtype=float)
        if self.ss is not None:
            H = _state_space_response(self.ss, s, [self.inputs.index(i) for i in inputs],
                                      [self.outputs.index(o) for o in outputs])
        else:
            H = _second_order_response(self.model, self.numeric, s, inputs, outputs)
        if not np.all(np.isfinite(H)):
            ok = np.isfinite(H).all(axis=(-3, -2)).reshape(-1, s.size).all(axis=0)
            raise InputError(f"the response of {self.name} is infinite at f = "
                             f"{freq_hz[np.flatnonzero(~ok)[0]]:g} Hz: a pole on the imaginary "
                             "axis lies on the frequency grid")
        return H


def _second_order_response(model, numeric, s, inputs, outputs):
    """Exact response from the second-order form, batch + (n_out, n_in, nf)."""
    maps = model.output_maps(numeric)
    rows = [model.output_names.index(o) for o in outputs]
    Y = {k: v[..., rows, :] for k, v in maps.items()}
    M, C, K = numeric.M, numeric.C, numeric.K
    # input columns as E0 + s E1 (state side) and D0 + s D1 (direct terms), batch + (., n_in)
    e0, e1, d0, d1 = [], [], [], []
    for name in inputs:
        if name in model.road_inputs:
            j = model.road_inputs.index(name)
            e0.append(numeric.E_road[..., :, j])
            e1.append(numeric.E_road_vel[..., :, j])
            d0.append(Y["road"][..., :, j])
            d1.append(Y["road_vel"][..., :, j])
        else:
            j = model.force_inputs.index(name)
            e0.append(numeric.E_force[..., :, j])
            e1.append(np.zeros_like(e0[-1]))
            d0.append(Y["force"][..., :, j])
            d1.append(np.zeros_like(d0[-1]))
    E0, E1, D0, D1 = (np.stack(np.broadcast_arrays(*x), axis=-1) for x in (e0, e1, d0, d1))
    sm = s[:, None, None]
    Z = K[..., None, :, :] + sm * C[..., None, :, :] + sm**2 * M[..., None, :, :]
    R = E0[..., None, :, :] + sm * E1[..., None, :, :]
    try:
        Q = np.linalg.solve(Z, R)  # batch + (nf, n, n_in)
    except np.linalg.LinAlgError:
        raise InputError(f"the response of {model.name} is infinite on the frequency grid: an "
                         "undamped natural frequency lies on it") from None
    if M.ndim == 2:
        # One parameter set: y = [Yq Yqd Yqdd] [Q; s Q; s^2 Q] as one real product over all
        # inputs and frequencies (complex viewed as interleaved reals), then direct terms.
        n, nf, nin, nout = M.shape[0], s.size, len(inputs), len(rows)
        Qt = Q.transpose(1, 2, 0)  # (n, n_in, nf)
        Qs = np.empty((3, n, nin, nf), dtype=complex)
        Qs[0] = Qt
        np.multiply(Qt, s, out=Qs[1])
        np.multiply(Qs[1], s, out=Qs[2])
        Ycat = np.concatenate([Y["q"], Y["qd"], Y["qdd"]], axis=1)  # (n_out, 3 n)
        # einsum, not matmul: its one-thread loop is steadier than OpenBLAS's threaded dgemm
        # on a busy machine (a median 16 -> 11 ms for the motorcycle on the shared 2 cores)
        h = np.einsum("ok,kf->of", Ycat, Qs.reshape(3 * n, nin * nf).view(float)).view(complex)
        h = h.reshape(nout, nin, nf)
        h += D0[..., None]
        if np.any(D1):
            h += D1[..., None] * s
        return h
    Yeff = (Y["q"][..., None, :, :] + sm * Y["qd"][..., None, :, :]
            + sm**2 * Y["qdd"][..., None, :, :])
    H = Yeff @ Q + (D0[..., None, :, :] + sm * D1[..., None, :, :])
    return np.moveaxis(H, -3, -1)


def _state_space_response(sys, s, cols, rows):
    """Resolvent C (sI - A)^-1 B + D for all s at once, shape (n_out, n_in, nf)."""
    A, B, C, D = (np.asarray(x, dtype=float) for x in (sys.A, sys.B, sys.C, sys.D))
    B, C, D = B[:, cols], C[rows, :], D[np.ix_(rows, cols)]
    nout, nin, nx = D.shape[0], D.shape[1], A.shape[0]
    if nx == 0:
        return np.broadcast_to(D.astype(complex)[..., None], D.shape + (s.size,)).copy()
    lam, V = np.linalg.eig(A)
    if np.linalg.cond(V) < EIG_COND_LIMIT:
        # H[o, i, f] = sum_k (C V)[o, k] (V^-1 B)[k, i] / (s_f - lambda_k): one product
        CV, VB = C @ V, np.linalg.solve(V, B)
        W = (CV[:, None, :] * VB.T[None, :, :]).reshape(nout * nin, nx)
        with np.errstate(divide="ignore", invalid="ignore"):
            R = 1.0 / (s[None, :] - lam[:, None])
        H = (W @ R).reshape(nout, nin, s.size)
        H += D[..., None]
        return H
    out = np.empty((s.size, nout, nin), dtype=complex)
    eye = np.eye(nx)
    for start in range(0, s.size, _SOLVE_CHUNK):
        chunk = s[start:start + _SOLVE_CHUNK]
        X = np.linalg.solve(chunk[:, None, None] * eye - A, np.broadcast_to(
            B, (chunk.size,) + B.shape))
        out[start:start + chunk.size] = C @ X + D
    return np.moveaxis(out, 0, -1)
