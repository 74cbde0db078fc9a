"""Analytic sensitivities against central finite differences of the public analyses.

The references are independent code paths: :func:`motovert.modal.modal_analysis` (its
own eigen-solvers and mode matching) and :func:`motovert.ride.ride_response` (its own
Lyapunov realisation through :mod:`motovert.lti`, or the spectral integral with the
exact delay), each re-run at ``p (1 +- h)``:
``e_FD = (ln y(p (1 + h)) - ln y(p (1 - h))) / (ln(1 + h) - ln(1 - h))``.
"""

import json

import numpy as np
import pytest

from motovert.analysis.ride_gradient import PADE_ORDER_MIN, RideGradient
from motovert.analysis.sensitivity import QUANTITIES, sensitivity
from motovert.cli import main
from motovert.errors import InputError
from motovert.modal import modal_analysis
from motovert.models import MODELS, get_model
from motovert.ride import ride_response

#: The vertical models: a planar model is refused (see the test below).
VERTICAL = [m for m in MODELS if "inplane" not in m]


@pytest.fixture(scope="module", params=VERTICAL)
def case(request):
    model = get_model(request.param)
    return model, model.params().to_dict(), sensitivity(model)


def _fd(f, values, p, h):
    up, down = f({**values, p: values[p] * (1 + h)}), f({**values, p: values[p] * (1 - h)})
    return {k: (np.log(up[k]) - np.log(down[k])) / (np.log1p(h) - np.log1p(-h)) for k in up}


def _modal_quantities(model):
    def f(values):
        modes = modal_analysis(model, values).modes
        return {(m.name, q): getattr(m, q) for m in modes for q in QUANTITIES}
    return f


def test_modal_elasticities_match_finite_differences(case):
    model, values, s = case
    # h = 1e-5: the truncation error h^2 y'''/y ~ 1e-10 and the eigen-solvers' round-off
    # ~1e-15 / h = 1e-10 are both far below the 1e-6 allowed (observed <= 1e-9)
    for p in s.parameters:
        fd = _fd(_modal_quantities(model), values, p, 1e-5)
        for (mode, q), e in fd.items():
            assert s.modes[mode][q][p] == pytest.approx(e, abs=1e-6), (model.name, mode, q, p)


def test_mode_names_and_values_are_those_of_modal_analysis(case):
    model, values, s = case
    modes = modal_analysis(model).modes
    assert list(s.modes) == [m.name for m in modes]
    for m in modes:
        assert set(s.modes[m.name]) == set(QUANTITIES)
        for q in QUANTITIES:
            assert s.values["modes"][m.name][q] == getattr(m, q)


def test_scaling_all_masses_springs_dampers_leaves_the_modes(case):
    # Euler's theorem: M, C, K -> lambda M, lambda C, lambda K leaves every eigenvalue,
    # so the elasticities to all masses, inertias, stiffnesses and dampings sum to 0
    # (lengths aside).  Independent of any finite difference.
    model, values, s = case
    scaled = [p for p in s.parameters if model.schema[p].unit in
              ("kg", "kg m^2", "N/m", "N s/m")]
    for mode, qs in s.modes.items():
        for q, e in qs.items():
            assert sum(e[p] for p in scaled) == pytest.approx(0.0, abs=1e-9), (mode, q)


def _ride_reference(model):
    """The ride metrics by ride_response's Lyapunov method (same Pade order as ours)."""
    def f(values):
        r = ride_response(model, values, road_class="C", speed=20.0, method="lyapunov",
                          pade_order=None if len(model.road_inputs) == 1 else PADE_ORDER_MIN)
        out = {k: r.rms[k] for k in ("travel_front", "travel_rear", "travel") if k in r.rms}
        if r.tire_load_ratio:
            out["tire_load_ratio"] = max(r.tire_load_ratio.values())
        if r.weighted_acc_wk is not None:
            out["weighted_acc_wk"] = r.weighted_acc_wk
        return out
    return f


def test_ride_elasticities_match_finite_differences_of_ride(case):
    model, values, s = case
    reference = _ride_reference(model)
    ref = reference(values)
    for k, v in ref.items():  # the same metric: Lyapunov, same Pade order, round-off apart
        assert s.values["ride"][k] == pytest.approx(v, rel=1e-8)
    # h = 1e-4: truncation h^2 ~ 1e-8; the Lyapunov round-off (~1e-11 relative with a
    # Pade block of order 20) over h is ~1e-7; 2e-5 leaves a margin of 100
    for p in s.parameters:
        fd = _fd(reference, values, p, 1e-4)
        for k, e in fd.items():
            assert s.ride[k][p] == pytest.approx(e, abs=2e-5), (model.name, k, p)


def test_half_car_comfort_against_the_spectral_ride():
    # springs on the road: acc_s follows the road velocity, ride's Lyapunov method has no
    # a_w for it, the spectral method does (exact delay).  The values agree to 1e-6 (Pade
    # order 20 against the exact delay, the spectral quadrature and tails); h = 1e-3 keeps
    # the quadrature's error over h small, and 1e-3 on the elasticity bounds both.
    model = get_model("half_car")
    values = model.params().to_dict()
    s = sensitivity(model)

    def f(v):
        return {"weighted_acc_wk": ride_response(model, v).weighted_acc_wk}

    assert s.values["ride"]["weighted_acc_wk"] == pytest.approx(f(values)["weighted_acc_wk"],
                                                                rel=1e-5)
    assert "tire_load_ratio" not in s.ride  # no tyres
    for p in s.parameters:
        e = _fd(f, values, p, 1e-3)["weighted_acc_wk"]
        assert s.ride["weighted_acc_wk"][p] == pytest.approx(e, abs=1e-3), p


def test_zero_parameters_are_listed_not_differentiated():
    s = sensitivity("motorcycle")
    assert s.zero_params == ["c_tf", "c_tr"]
    assert "c_tf" not in s.parameters
    assert set(s.ride) == {"weighted_acc_wk", "tire_load_ratio", "travel_front", "travel_rear"}


def test_tyre_damping_is_refused_with_a_clear_message():
    values = {**get_model("motorcycle").params().to_dict(), "c_tf": 50.0}
    with pytest.raises(InputError, match=r"tire_force_front follows the road velocity "
                                         r"directly \(tyre damping\).*infinite"):
        sensitivity("motorcycle", values)


@pytest.mark.parametrize("kwargs, message", [
    ({"road_class": "Z"}, r"unknown ISO 8608 road class 'Z'; valid: A, B"),
    ({"speed": -1.0}, r"forward speed V must be > 0 \[m/s\], got -1"),
    ({"speed": float("nan")}, r"forward speed V must be finite \[m/s\], got nan"),
])
def test_hostile_road_and_speed(kwargs, message):
    with pytest.raises(InputError, match=message):
        sensitivity("quarter_car", **kwargs)


def test_unknown_parameter_to_differentiate():
    with pytest.raises(InputError, match=r"unknown quarter_car parameter\(s\) 'k_x'"):
        RideGradient(get_model("quarter_car")).evaluate(
            get_model("quarter_car").params().to_dict(), ["k_x"])


def test_cli_json_names_the_modes_of_motovert_modes(capsys, tmp_path):
    assert main(["modes", "--model", "quarter_car", "--json"]) == 0
    names = [m["name"] for m in json.loads(capsys.readouterr().out)["modes"]]
    out = tmp_path / "s.png"
    assert main(["sensitivity", "--model", "quarter_car", "--road-class", "D", "--speed",
                 "15", "--json", "--out", str(out)]) == 0
    d = json.loads(capsys.readouterr().out)
    assert list(d["modes"]) == names
    assert all(set(q) == set(QUANTITIES) for q in d["modes"].values())
    assert set(d["ride"]) == {"weighted_acc_wk", "tire_load_ratio", "travel"}
    ref = sensitivity("quarter_car", road_class="D", speed=15.0)
    assert d["ride"]["weighted_acc_wk"]["k_s"] == pytest.approx(
        ref.ride["weighted_acc_wk"]["k_s"], rel=1e-12)
    assert out.stat().st_size > 0 and d["figure"] == str(out)


@pytest.mark.parametrize("argv, message", [
    (["--road-class", "Z"], "unknown ISO 8608 road class 'Z'"),
    (["--speed", "nan"], "forward speed V must be finite [m/s], got nan"),
    (["--out", "x.nope"], "unknown figure type '.nope'"),
])
def test_cli_hostile(capsys, argv, message):
    assert main(["sensitivity", *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and "Traceback" not in err


def test_quarter_car_ride_against_the_closed_form_lyapunov_solution():
    # An independent derivation: the quarter car written by hand in relative coordinates
    # (travel, tyre deflection, the two velocities) on white road velocity of intensity
    # W, its Lyapunov equation solved by sympy.  The travel variance is the classical
    # W (m_s + m_u) / (2 c_s) (Gobbi & Mastinu, J. Sound Vib. 245, 2001): elasticities
    # m_s / (2 (m_s + m_u)), m_u / (2 (m_s + m_u)), -1/2, and 0 for both springs.
    import sympy as sp

    from motovert.road import gd_n0, white_velocity_intensity

    ms, mu, ks, cs, kt, W = sp.symbols("m_s m_u k_s c_s k_t W", positive=True)
    A = sp.Matrix([[0, 0, 1, -1], [0, 0, 0, 1], [-ks / ms, 0, -cs / ms, cs / ms],
                   [ks / mu, -kt / mu, cs / mu, -cs / mu]])
    B = sp.Matrix([0, -1, 0, 0])
    P = sp.Matrix(4, 4, lambda i, j: sp.Symbol(f"p{min(i, j)}{max(i, j)}"))
    sol = sp.solve(list(A * P + P * A.T + W * B * B.T), sorted(P.free_symbols, key=str),
                   dict=True)[0]
    travel_var, deflection_var = sol[sp.Symbol("p00")], sol[sp.Symbol("p11")]
    assert sp.cancel(travel_var - W * (ms + mu) / (2 * cs)) == 0
    model = get_model("quarter_car")
    values = model.params().to_dict()
    g = model.gravity
    metrics = {"travel": sp.sqrt(travel_var),
               "tire_load_ratio": kt * sp.sqrt(deflection_var) / ((ms + mu) * g)}
    symbols = {"m_s": ms, "m_u": mu, "k_s": ks, "c_s": cs, "k_t": kt}
    point = {x: values[k] for k, x in symbols.items()}
    point[W] = white_velocity_intensity(gd_n0("C"), 20.0)
    s = sensitivity(model)
    for name, expr in metrics.items():
        # exact on both sides: only round-off separates them
        assert s.values["ride"][name] == pytest.approx(float(expr.subs(point)), rel=1e-10)
        for p, x in symbols.items():
            closed = float((sp.diff(expr, x) * x / expr).subs(point))
            assert s.ride[name][p] == pytest.approx(closed, rel=1e-9, abs=1e-12), (name, p)


def test_nan_parameter_and_missing_comfort_point_are_refused():
    from motovert.errors import ParameterError

    values = {**get_model("quarter_car").params().to_dict(), "k_s": float("nan")}
    with pytest.raises(ParameterError, match=r"k_s must be finite \[N/m\], got nan"):
        sensitivity("quarter_car", values)
    from types import SimpleNamespace

    # a model naming a comfort point it does not have
    stub = SimpleNamespace(name="stub", outputs={"acc_s": None}, comfort_point="acc_r")
    with pytest.raises(InputError, match=r"stub has no output 'acc_r' \(the comfort point"):
        RideGradient(stub)


def test_docstring_examples():
    import doctest

    from motovert.analysis import sensitivity as module

    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted >= 3 and result.failed == 0


@pytest.mark.parametrize("name", [m for m in MODELS if m not in VERTICAL])
def test_a_planar_model_is_refused_by_name(name):
    with pytest.raises(InputError, match=rf"{name} is planar \(its joint functions are "
                                         "numeric\\): vary its parameters with motovert study"):
        sensitivity(get_model(name))
