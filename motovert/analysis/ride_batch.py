"""Ride metrics of many parameter sets at once: :func:`ride_batch`.

Row i is :func:`motovert.ride.ride_sweep` (and, at one road and speed,
:func:`motovert.ride.ride_response`) of set i by the same spectral method: the same
integration grid (the ride module's log grid, refined around a set's lightly damped poles),
the same exact second-order frequency response (evaluated from poles and residues, see
:func:`_residue_response`), the same ISO 2631-1 Wk/We weights and the same band integral with
analytic tails (the ride module's ``integrate_spectra``, fed all sets of a stack as extra columns
when they share a wheelbase delay).  What the batch saves is the per-set set-up of the model,
the grid, the weighting curves and the Python work around them, and the solve per grid
frequency: each set's response comes from its poles and residues in one product over the
whole grid (a set whose eigenvectors are nearly defective is solved per frequency instead).

On an ISO 8608 road of waviness 2 (``method="auto"``, the default) the outputs with a
finite RMS on the road are not integrated on the grid but taken in closed form
(:mod:`motovert.analysis.ride_analytic`: Lyapunov and Sylvester solutions in the
eigenbasis of each set's state matrix, ~100x faster than ``ride_response``): the exact
integral over all frequencies, which ``ride_sweep``'s number approximates to its
quadrature error (trapezoid ~4e-7 relative, power-law tails ~3e-5 for the tyre forces).
The absolute heights, which follow the road, get their band-limited number (the integral
from the band's lower edge) in closed form too.  Outputs with an improper response (no
finite RMS at high frequency), a waviness other than 2, a ``band_hz`` or
``points_per_decade``, and sets whose eigenvectors are nearly defective take the spectral
path above.

A set that is not physical (a parameter out of range, too extreme for double precision, an
unstable or undamped mode) is marked invalid and its metrics are NaN.
"""

from dataclasses import dataclass, replace

import numpy as np
import sympy as sp

from motovert._validate import check_choice
from motovert.analysis._batch import (
    FAILURES,
    check_samples,
    chunk_bounds,
    evaluate_chunk,
    mark_rate_spread,
)
from motovert.analysis.modal_batch import state_matrix_stack
from motovert.analysis.ride_analytic import analytic_variances, residues, weighting_poles
from motovert.analysis.ride_setup import check_speeds, road_values, setup_ride, wheel_key
from motovert.analysis.ride_spectral import (
    DEFAULT_BAND_HZ,
    DEFAULT_POINTS_PER_DECADE,
    Spectra,
    integrate_spectra,
    overflow_guard,
    ride_frequency_grid,
)
from motovert.errors import InputError

__all__ = ["RideBatch", "ride_batch"]

#: Sets whose frequency responses are solved together: on the default 4000-point grid a
#: stack of 32 four-coordinate sets with 14 outputs and two road inputs holds ~60 MB of
#: responses and ~30 MB of dynamic-stiffness matrices.
_STACK = 32
#: Failure code of a set with an unstable or undamped mode.
_UNSTABLE = FAILURES.index("an unstable or undamped mode (no finite RMS)")


@dataclass(frozen=True)
class RideBatch:
    """Ride metrics of n parameter sets over speeds x road classes.

    Attributes
    ----------
    model, params : str
    speeds : ndarray (n_v,)
        [m/s]
    road_classes : list of str or None
    gd_n0 : ndarray (n_r,)
        [m^3]
    rms : dict of str -> ndarray (n, n_v, n_r)
        RMS of each output [its unit] (band-limited outputs as :func:`ride_sweep`).
    units : dict of str -> str
    weighted_acc_wk : ndarray (n, n_v, n_r) or None
        ISO 2631-1 Wk-weighted RMS acceleration at the comfort point [m/s^2].
    weighted_acc_we : ndarray (n, n_v, n_r) or None
        We-weighted RMS pitch acceleration [rad/s^2] (with ``acc_theta`` among the outputs).
    tire_load_ratio : dict of str -> ndarray (n, n_v, n_r)
        Dynamic tyre-load ratio sigma_F / F_static [-] per wheel.
    static_tire_load : dict of str -> ndarray (n,)
        [N]
    comfort_point : str or None
    valid : ndarray of bool (n,)
    failure : ndarray of int8 (n,)
        Index into :data:`FAILURES` (0 valid).
    """

    model: str
    params: str
    speeds: np.ndarray
    road_classes: list
    gd_n0: np.ndarray
    rms: dict
    units: dict
    weighted_acc_wk: np.ndarray
    weighted_acc_we: np.ndarray
    tire_load_ratio: dict
    static_tire_load: dict
    comfort_point: str
    valid: np.ndarray
    failure: np.ndarray

    FAILURES = FAILURES

    def __len__(self):
        return int(self.valid.size)


def ride_batch(model, params=None, *, samples, road_classes="C", speeds=20.0, gd_n0=None,
               bound="mean", waviness=2.0, outputs=None, band_hz=None, points_per_decade=None,
               comfort_output=None, chunk_size=None, method="auto"):
    """Random-road ride metrics of many parameter sets: row i is ``ride_sweep`` of set i.

    Parameters
    ----------
    model : VehicleModel or str
    params : optional
        The base set: the values of the keys ``samples`` does not vary.
    samples : mapping of str -> array_like (n,)
        Values of the varied parameter keys [SI units].
    road_classes : str or sequence of str
        ISO 8608 classes (default "C").
    speeds : float or array_like
        Forward speeds V [m/s] (default 20).
    gd_n0, bound, waviness, outputs, band_hz, points_per_decade, comfort_output
        As :func:`motovert.ride.ride_sweep`.
    chunk_size : int, optional
        Sets evaluated together (the result does not depend on it).
    method : {"auto", "analytic", "spectral"}
        ``"analytic"``: the exact variances over all frequencies in closed form
        (:mod:`motovert.analysis.ride_analytic`; waviness 2, no ``band_hz`` or
        ``points_per_decade``), equal to ``ride_sweep``'s numbers to its quadrature error
        (below ~1e-4 relative; the absolute heights from the band's lower edge, as
        ``ride_sweep`` reports them); outputs with an improper response and nearly
        defective sets still go the spectral way.
        ``"spectral"``: ``ride_sweep``'s own integration on its grid.  ``"auto"`` (default):
        analytic where it applies, else spectral.

    Returns
    -------
    RideBatch

    Examples
    --------
    >>> import numpy as np
    >>> from motovert.analysis.ride_batch import ride_batch
    >>> b = ride_batch("quarter_car", samples={"c_s": np.array([1000.0, 1500.0])})
    >>> b.rms["acc_s"].shape, b.valid.tolist()
    ((2, 1, 1), [True, True])
    """
    from motovert.models import as_model

    model = as_model(model)
    checked = check_samples(model, params, samples)
    method = _method(method, waviness, band_hz, points_per_decade)
    band_hz = DEFAULT_BAND_HZ if band_hz is None else band_hz
    ppd = DEFAULT_POINTS_PER_DECADE if points_per_decade is None else points_per_decade
    setup = setup_ride(model, checked.pset, outputs, None, None, waviness, comfort_output)
    V = check_speeds(speeds)
    labels, gds = road_values(road_classes, gd_n0, check_choice(
        bound, "road class bound", ("mean", "lower", "upper")))
    base_grid = ride_frequency_grid(band_hz, ppd)
    columns = _columns(setup)
    n, shape = checked.n, (checked.n, V.size, gds.size)
    rms = {c: np.full(shape, np.nan) for c in columns}
    tyre_edges = _tyre_edges(model, setup)
    loads = {wheel_key(o): np.full(n, np.nan) for o in tyre_edges}
    failure = np.zeros(n, np.int8)
    with overflow_guard(V, gds, setup.waviness, band_hz, None):
        for start, stop in chunk_bounds(n, chunk_size):
            numeric, code = evaluate_chunk(model, checked, start, stop)
            A = state_matrix_stack(numeric.M, numeric.C, numeric.K)
            # the closed form needs the eigenvectors: one eig serves the checks as well
            eig = np.linalg.eig(A) if method == "analytic" else None
            lam = np.linalg.eigvals(A) if eig is None else eig[0]
            code = mark_rate_spread(code, np.abs(lam))
            code[(code == 0) & _unstable(lam)] = _UNSTABLE
            failure[start:stop] = code
            ok = np.flatnonzero(code == 0)
            for o, edge in tyre_edges.items():
                loads[wheel_key(o)][start + ok] = np.abs(numeric.static_forces[edge][ok])
            chunk = (model, numeric, model.output_maps(numeric), _wheelbase(model, numeric),
                     lam, start)
            spectral = [(setup, ok)]
            if method == "analytic":
                spectral = _analytic(setup, chunk, eig, ok, V, gds, columns, rms)
            for part_setup, rows in spectral:
                _spectral(part_setup, chunk, rows, (base_grid, band_hz, ppd), V, gds, rms)
    weighted = {c: rms.pop(c, None) for c in ("weighted_acc_wk", "weighted_acc_we")}
    ratio = {wheel_key(o): rms[o] / loads[wheel_key(o)][:, None, None]
             for o in tyre_edges}
    return RideBatch(model.name, checked.pset.name, V, labels, gds, rms,
                     {o: model.outputs[o].unit for o in rms}, weighted["weighted_acc_wk"],
                     weighted["weighted_acc_we"], ratio, loads,
                     None if weighted["weighted_acc_wk"] is None else setup.comfort_output,
                     failure == 0, failure)


def _method(method, waviness, band_hz, points_per_decade):
    """The method of a batch: ``"analytic"`` or ``"spectral"`` (see :func:`ride_batch`)."""
    method = check_choice(method, "ride batch method", ("auto", "analytic", "spectral"))
    if method == "spectral":
        return method
    reasons = [text for bad, text in (
        (waviness != 2.0, f"road waviness w = 2 [-] (got {waviness})"),
        (band_hz is not None, "no band_hz (it integrates over all frequencies)"),
        (points_per_decade is not None, "no points_per_decade (it has no grid)")) if bad]
    if reasons and method == "analytic":
        raise InputError("the analytic ride batch needs " + " and ".join(reasons)
                         + "; use method='spectral'")
    return "spectral" if reasons else "analytic"


def _output_rows(model, Y, outputs):
    """The model's output maps Y restricted to ``outputs``, in their order."""
    keep = [model.output_names.index(o) for o in outputs]
    return {k: v[:, keep] for k, v in Y.items()}


def _restricted(setup, columns):
    """The setup computing only ``columns`` (a weighted row keeps its weighted output)."""
    comfort = setup.comfort_output if "weighted_acc_wk" in columns else None
    pitch = setup.pitch_output if "weighted_acc_we" in columns else None
    outputs = [o for o in setup.outputs if o in columns or o in (comfort, pitch)]
    return replace(setup, outputs=outputs, comfort_output=comfort, pitch_output=pitch)


def _analytic(setup, chunk, eig, ok, V, gds, columns, rms):
    """Fill ``rms`` of the rows ``ok`` by the closed-form variances; returns the
    ``[(setup, rows)]`` left to the spectral path: nearly defective sets (all columns) and
    the columns with an improper response (no finite variance at high frequency)."""
    from motovert.analysis.plant import EIG_COND_LIMIT

    model, numeric, Y, wheelbase, _, start = chunk
    if ok.size == 0:
        return []
    front, rear, single = setup.plant.roads
    lam, vec = eig[0][ok], eig[1][ok]
    try:
        vi = np.linalg.inv(vec)
        # cond(V) bounded by |V|_F |V^-1|_F (at most 2n times the 2-norm one, which the
        # frequency module tests): no SVD per set, a few more sets to the solve at most
        cond = np.linalg.norm(vec, axis=(-2, -1)) * np.linalg.norm(vi, axis=(-2, -1))
    except np.linalg.LinAlgError:  # an exactly defective set spoils the stacked inverse
        vi, cond = None, np.linalg.cond(vec)
    good = cond < EIG_COND_LIMIT
    rows, lam, vec = ok[good], lam[good], vec[good]
    vi = np.linalg.inv(vec) if vi is None else vi[good]
    spectral = [(setup, ok[~good])] if not good.all() else []
    if rows.size == 0:
        return spectral
    R, P0, P1 = residues(model, numeric, _output_rows(model, Y, setup.outputs), lam, vec,
                         [front] if rear is None else [front, rear], rows, vi)
    taus = (np.zeros((rows.size, V.size)) if rear is None else
            wheelbase[rows][:, None] / V[None, :])
    weights = [(setup.outputs.index(o), weighting_poles(w))
               for o, w in ((setup.comfort_output, "Wk"), (setup.pitch_output, "We"))
               if o is not None]
    var, finite = analytic_variances(R, P0, P1, lam, taus, single.endswith("_vel"), weights,
                                     DEFAULT_BAND_HZ[0])
    # per unit Gd(n0): the white road velocity's intensity W = 2 pi^2 n0^2 Gd(n0) V
    var = np.clip(var, 0.0, None) * (2 * np.pi**2 * setup.n0**2 * V)
    for k, c in enumerate(columns):
        rms[c][start + rows] = np.sqrt(var[:, k, :, None] * gds)
    bad = [c for k, c in enumerate(columns) if not finite[:, k].all()]
    return spectral + ([(_restricted(setup, bad), rows)] if bad else [])


def _spectral(setup, chunk, rows, grid, V, gds, rms):
    """Fill ``rms`` of ``setup``'s columns for ``rows`` by the spectral integration."""
    model, numeric, Y, wheelbase, lam, start = chunk
    base_grid, band_hz, ppd = grid
    Y = _output_rows(model, Y, setup.outputs)
    columns = _columns(setup)
    for group, f in _grids(lam, rows, base_grid, band_hz, ppd):
        weights = _weights(setup, f)
        for i in range(0, group.size, _STACK):
            part = group[i:i + _STACK]
            out = _variances(setup, (model, numeric, Y, wheelbase, part, weights), f, V,
                             columns)
            for c in columns:
                rms[c][start + part] = np.sqrt(out[c][..., None] * gds)


def _columns(setup):
    """The spectra's rows: the outputs, then the Wk and We weighted accelerations."""
    extra = [c for o, c in ((setup.comfort_output, "weighted_acc_wk"),
                            (setup.pitch_output, "weighted_acc_we")) if o is not None]
    return list(setup.outputs) + extra


def _tyre_edges(model, setup):
    """The graph edge of each tyre-force output, whose static force is its static load."""
    edges = {}
    for o in setup.tyres:
        expr = model.outputs[o].expr
        edge = next((e for e, th in model.eom.through.items() if sp.sympify(th) == expr), None)
        if edge is not None:
            edges[o] = edge
    return edges


def _unstable(lam):
    """Rows with a pole that is unstable or undamped (the ride module's test)."""
    scale = np.abs(lam).max(axis=-1, keepdims=True)
    moving = np.abs(lam) > 1e-9 * scale
    return np.any(moving & (lam.real >= -1e-9 * np.abs(lam)), axis=-1)


def _grids(lam, rows, base_grid, band_hz, ppd):
    """``(rows, grid)`` groups: rows with no pole to refine share the plain log grid; each
    other row gets its own grid (``ride_frequency_grid`` with its poles)."""
    lo, hi = float(base_grid[0]), float(base_grid[-1])
    step = np.log(10.0) / ppd
    fd, gamma = np.abs(lam.imag) / (2 * np.pi), -lam.real / (2 * np.pi)
    refine = ((lam.imag > 0) & (gamma > 0) & (fd > lo) & (fd < hi)
              & ~(gamma > 4 * step * fd)).any(axis=-1)
    plain = rows[~refine[rows]]
    groups = [(plain, base_grid)] if plain.size else []
    groups += [(np.array([r]), ride_frequency_grid(band_hz, ppd, lam[r]))
               for r in rows[refine[rows]]]
    return groups


def _residue_response(model, numeric, Y, lam, V, f, inputs, rows):
    """Response (m, n_out, n_in, nf) of a stack of sets from its poles and residues
    (:func:`~motovert.analysis.ride_analytic.residues`): one product over all frequencies
    instead of a solve per frequency; the round-off is ~cond(V) eps (the sets with cond(V)
    above the frequency module's limit are solved).
    """
    residues_, P0, P1 = residues(model, numeric, Y, lam, V, inputs, rows)
    s = 2j * np.pi * f
    R = 1.0 / (s[None, None, :] - lam[:, :, None])  # (m, 2n, nf)
    m, n_out, n_in = residues_.shape[:3]
    H = _complex_matmul(residues_.reshape(m, n_out * n_in, lam.shape[-1]), R)
    H = H.reshape(m, n_out, n_in, f.size)
    H += P0[..., None]  # in place: these stacks are tens of MB
    if np.any(P1):
        H += P1[..., None] * s
    return H


def _complex_matmul(a, b):
    """``a @ b`` for complex stacks as one real product ``[[ar, -ai], [ai, ar]] [br; bi]``:
    OpenBLAS's complex kernel is ~40x slower than its real one on these thin shapes."""
    k = a.shape[-2]
    big = np.concatenate([np.concatenate([a.real, -a.imag], axis=-1),
                          np.concatenate([a.imag, a.real], axis=-1)], axis=-2)
    b = np.concatenate([b.real, b.imag], axis=-2)
    # one BLAS call per set: numpy's stacked matmul does not call BLAS for stacks
    H = np.empty(a.shape[:-1] + b.shape[-1:], complex)
    for x, y, h in zip(big, b, H, strict=True):
        out = x @ y
        h.real, h.imag = out[:k], out[k:]
    return H


def _power(h):
    """``|h|^2`` without the square root of ``np.abs``."""
    return h.real**2 + h.imag**2


def _wheelbase(model, numeric):
    """Wheelbase [m] of every set of a chunk (None for one road input)."""
    if model.wheelbase is None:
        return None
    from motovert.graph.linear import numeric_function

    expr = sp.sympify(model.wheelbase)
    symbols = sorted(expr.free_symbols, key=lambda x: x.name)
    value = numeric_function(symbols, [expr])(*[numeric.values[x.name] for x in symbols])
    return np.broadcast_to(value[..., 0], numeric.M.shape[:-2])


def _stack_response(model, numeric, Y, setup, f, inputs, rows):
    """Response (m, n_out, n_in, nf) of the chunk's ``rows`` on the grid ``f``."""
    from motovert.analysis.plant import EIG_COND_LIMIT, Plant

    lam, V = np.linalg.eig(state_matrix_stack(numeric.M[rows], numeric.C[rows],
                                              numeric.K[rows]))
    H = _residue_response(model, numeric, Y, lam, V, f, inputs, rows)
    bad = np.flatnonzero(~(np.linalg.cond(V) < EIG_COND_LIMIT))
    for j in bad:  # a nearly defective set: the frequency module's solve per frequency
        one = {k: float(v[rows[j]] if np.ndim(v) else v) for k, v in numeric.values.items()}
        plant = Plant(model, {k: one[k] for k in model.schema})
        H[j] = plant.response(f, inputs, setup.outputs)
    return H


def _weights(setup, f):
    """``[(output row, |W(f)|^2)]`` of the ISO 2631-1 weighted columns (Wk, then We)."""
    from motovert.comfort import weighting_magnitude

    return [(setup.outputs.index(o), weighting_magnitude(w, f) ** 2)
            for o, w in ((setup.comfort_output, "Wk"), (setup.pitch_output, "We"))
            if o is not None]


def _improper(model, numeric, Y, rows, roads):
    """(m, n_out): the outputs of the sets ``rows`` whose response grows like s (no finite
    variance above the band; :func:`~motovert.lti.grows_with_road_velocity`)."""
    from motovert.lti import grows_with_road_velocity

    cols = [model.road_inputs.index(r) for r in roads]
    M = numeric.M[rows]

    def stacked(x):
        x = np.asarray(x)
        return x[rows] if x.ndim == 3 else np.broadcast_to(x, (len(rows),) + x.shape)

    return grows_with_road_velocity(M, stacked(numeric.E_road_vel)[..., cols],
                                    stacked(Y["qdd"]), stacked(Y["road_vel"])[..., cols])


def _variances(setup, stack, f, V, columns):
    """Variance per unit Gd(n0) (m, n_v) of every column for a stack of sets on grid f."""
    model, numeric, Y, wheelbase, rows, weights = stack
    front, rear, single = setup.plant.roads
    H = _stack_response(model, numeric, Y, setup, f,
                        [front] if rear is None else [front, rear], rows)
    m, n_out = H.shape[:2]
    # the spectra's rows filled in place: outputs, then the weighted accelerations
    A = np.empty((m, len(columns), f.size))
    A[:, :n_out] = _power(H[:, :, 0])
    if rear is not None:
        A[:, :n_out] += _power(H[:, :, 1])
        X = np.empty((m, len(columns), f.size), complex)
        np.multiply(H[:, :, 0], np.conj(H[:, :, 1]), out=X[:, :n_out])
    else:
        X = None
    for j, (k, w2) in enumerate(weights):
        A[:, n_out + j] = w2 * A[:, k]
        if X is not None:
            X[:, n_out + j] = w2 * X[:, k]
    g = setup.n0**setup.waviness * f ** (-setup.waviness)
    if single.endswith("_vel"):
        g = g * (2 * np.pi * f) ** 2
    improper = np.zeros((m, len(columns)), dtype=bool)  # weighted rows: never
    improper[:, :n_out] = _improper(model, numeric, Y, rows, [front] if rear is None
                                    else [front, rear])
    taus = (np.zeros((V.size, m)) if rear is None else
            wheelbase[rows][None, :] / V[:, None])  # (n_v, m)
    out = np.empty((m, V.size, len(columns)))
    # sets with one delay share one call: their columns are stacked
    for tau in np.unique(taus, axis=1).T:
        same = np.flatnonzero(np.all(taus == tau[:, None], axis=0))
        a, x = (A, X) if same.size == m else (A[same], None if X is None else X[same])
        spectra = Spectra(f, a.reshape(-1, f.size),
                                None if x is None else x.reshape(-1, f.size), g, columns,
                                improper=improper[same].reshape(-1))
        total, _, _ = integrate_spectra(spectra, V, tau, setup.waviness)
        out[same] = np.moveaxis(total.reshape(V.size, same.size, len(columns)), 1, 0)
    return {c: out[..., k] for k, c in enumerate(columns)}
