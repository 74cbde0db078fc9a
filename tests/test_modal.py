"""Tests of motovert.modal against independent computations.

References used (each test names its own):
* ``tests/references/lagrangian.py``: M, C, K derived by Lagrange's method with
  sympy.physics.mechanics, sharing no code with the linear-graph engine.  Numbers are
  substituted into them here and the generalised symmetric eigenproblem K phi = w^2 M phi
  is solved with ``scipy.linalg.eigh``.
* REFERENCES.md, "Quarter car (2 DOF) closed forms": the undamped frequency equation
  w^4 - w^2 [k_s/m_s + (k_s + k_t)/m_u] + k_s k_t/(m_s m_u) = 0, solved below as a quadratic
  in w^2.
* Damped eigenvalues: the poles of the first-order state space from ``motovert.lti``.
"""

import json
import math

import numpy as np
import pytest
import scipy.linalg
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from matplotlib.axes import Axes
from references.lagrangian import half_car_bounce_pitch, motorcycle, quarter_car

from motovert.lti import state_space
from motovert.modal import energy_shares, modal_analysis, mode_names
from motovert.models import get_model

KEYS = ("M", "C", "K", "E_road", "E_road_vel", "E_force")
MODE_KEYS = {"name", "undamped_frequency_hz", "natural_frequency_hz", "damped_frequency_hz",
             "damping_ratio", "shape", "energy", "mixed", "overdamped"}
TWO_PI = 2 * math.pi


def reference_numeric(ref, values):
    """The reference's symbolic matrices with numbers substituted (plain numpy arrays)."""
    subs = {sp.Symbol(k): float(v) for k, v in values.items()}
    return {k: np.array(ref[k].xreplace(subs), dtype=float) for k in KEYS}


def reference_frequencies_hz(ref, values):
    """Undamped natural frequencies [Hz] from the reference M, K (scipy.linalg.eigh)."""
    mats = reference_numeric(ref, values)
    w2 = scipy.linalg.eigh(mats["K"], mats["M"], eigvals_only=True)
    return np.sqrt(w2) / TWO_PI


def quarter_car_closed_form_hz(v):
    """REFERENCES.md frequency equation, a quadratic x^2 - B x + P = 0 in x = omega^2.

    The larger root is taken with the + sign, the smaller as P / x1 (Vieta), so neither
    root suffers cancellation.
    """
    B = v["k_s"] / v["m_s"] + (v["k_s"] + v["k_t"]) / v["m_u"]
    P = v["k_s"] * v["k_t"] / (v["m_s"] * v["m_u"])
    x1 = (B + math.sqrt(B * B - 4 * P)) / 2
    x2 = P / x1
    return np.sqrt([x2, x1]) / TWO_PI


def match_eigenvalues(a, b):
    """Max distance between two multisets of complex numbers after an optimal pairing."""
    from scipy.optimize import linear_sum_assignment

    a, b = np.asarray(a, complex), np.asarray(b, complex)
    assert a.shape == b.shape
    dist = np.abs(a[:, None] - b[None, :])
    rows, cols = linear_sum_assignment(dist)
    return dist[rows, cols].max()


def modal_eigenvalues(result):
    return [lam for m in result.modes for lam in m.eigenvalues]


# Plausible motorcycles (REFERENCES.md magnitudes, widened): damping from none to
# overdamped wheel hops, tyre damping from none to a few hundred N s/m.
MOTORCYCLE_SETS = st.fixed_dictionaries({
    "m_s": st.floats(100, 400), "I_y": st.floats(10, 100),
    "m_uf": st.floats(8, 40), "m_ur": st.floats(8, 40),
    "a": st.floats(0.4, 1.0), "b": st.floats(0.4, 1.0),
    "k_sf": st.floats(8e3, 6e4), "k_sr": st.floats(8e3, 6e4),
    "c_sf": st.floats(0, 4000), "c_sr": st.floats(0, 4000),
    "k_tf": st.floats(8e4, 3e5), "k_tr": st.floats(8e4, 3e5),
    "c_tf": st.floats(0, 300), "c_tr": st.floats(0, 300),
})

QUARTER_CAR_SETS = st.fixed_dictionaries({
    "m_s": st.floats(50, 500), "m_u": st.floats(8, 80),
    "k_s": st.floats(5e3, 1e5), "c_s": st.floats(0, 4000),
    "k_t": st.floats(5e4, 4e5), "c_t": st.floats(0, 300),
})


@pytest.fixture(scope="module")
def bike():
    return get_model("motorcycle")


@pytest.fixture(scope="module")
def qcar():
    return get_model("quarter_car")


@pytest.fixture(scope="module")
def ref_bike():
    return motorcycle()


@pytest.fixture(scope="module")
def ref_qcar():
    return quarter_car()


# ------------------------------------------------------------ eigenfrequencies (independent)


@pytest.mark.parametrize("set_name", ["sport", "paper"])
def test_motorcycle_undamped_frequencies_equal_lagrangian_eigh(bike, ref_bike, set_name):
    result = modal_analysis(bike, set_name)
    expected = reference_frequencies_hz(ref_bike, bike.params(set_name))
    got = sorted(m.undamped_frequency_hz for m in result.modes)
    # rtol 1e-10: both sides solve the same symmetric definite eigenproblem with a backward
    # stable method; the relative error of the smallest eigenvalue is about
    # eps * (w_max / w_min)^2 ~ 2e-16 * 1e2, far below 1e-10.
    np.testing.assert_allclose(got, expected, rtol=1e-10)


@settings(max_examples=30, deadline=None)
@given(values=MOTORCYCLE_SETS)
def test_motorcycle_random_sets_frequencies_equal_lagrangian_eigh(bike, ref_bike, values):
    result = modal_analysis(bike, values)
    expected = reference_frequencies_hz(ref_bike, values)
    got = sorted(m.undamped_frequency_hz for m in result.modes)
    # rtol 1e-9: eps * (w_max / w_min)^2 with w_max / w_min below ~50 for these ranges
    # gives < 1e-12; 1e-9 leaves room for the two different assemblies of K.
    np.testing.assert_allclose(got, expected, rtol=1e-9)
    assert {m.name for m in result.modes} == {"bounce", "pitch", "front hop", "rear hop"}
    naturals = [m.natural_frequency_hz for m in result.modes]
    assert naturals == sorted(naturals)
    # Poles of the state space = the modal analysis' damped eigenvalues.  Near critical
    # damping a double root is defective and moves by ~sqrt(eps) ~ 1.5e-8 relative under
    # round-off, hence 1e-6 of the largest |lambda| (still 1e-6 of ~100 rad/s).
    poles = state_space(bike, values).poles()
    scale = np.abs(poles).max()
    assert match_eigenvalues(poles, modal_eigenvalues(result)) <= 1e-6 * scale


@pytest.mark.parametrize("set_name", ["sport", "mathworks"])
def test_quarter_car_frequencies_equal_references_closed_form(qcar, ref_qcar, set_name):
    values = qcar.params(set_name)
    result = modal_analysis(qcar, set_name)
    got = [m.undamped_frequency_hz for m in sorted(result.modes,
                                                    key=lambda m: m.undamped_frequency_hz)]
    # rtol 1e-12: the closed form is evaluated without cancellation (see the helper) and
    # the 2x2 eigh is accurate to a few eps.
    np.testing.assert_allclose(got, quarter_car_closed_form_hz(values), rtol=1e-12)
    np.testing.assert_allclose(got, reference_frequencies_hz(ref_qcar, values), rtol=1e-12)


@settings(max_examples=30, deadline=None)
@given(values=QUARTER_CAR_SETS)
def test_quarter_car_random_sets_equal_references_closed_form(qcar, values):
    result = modal_analysis(qcar, values)
    got = sorted(m.undamped_frequency_hz for m in result.modes)
    # rtol 1e-11: eps * (w_max / w_min)^2 < 2e-16 * 1e4 for these ranges
    np.testing.assert_allclose(got, quarter_car_closed_form_hz(values), rtol=1e-11)
    assert [m.name for m in result.modes] in (["bounce", "wheel hop"], ["wheel hop", "bounce"])
    poles = state_space(qcar, values).poles()
    # 1e-6 of max |lambda|: see the motorcycle property test (defective double roots)
    assert match_eigenvalues(poles, modal_eigenvalues(result)) <= 1e-6 * np.abs(poles).max()


def test_half_car_frequencies_equal_lagrangian_eigh():
    model = get_model("half_car")
    result = modal_analysis(model, "sport")
    expected = reference_frequencies_hz(half_car_bounce_pitch(), model.params("sport"))
    # rtol 1e-12: a well-conditioned 2x2 problem
    np.testing.assert_allclose(sorted(m.undamped_frequency_hz for m in result.modes),
                               expected, rtol=1e-12)
    assert [m.name for m in result.modes] == ["bounce", "pitch"]


@pytest.mark.parametrize(("model_name", "set_name"), [
    ("motorcycle", "sport"), ("motorcycle", "paper"), ("quarter_car", "sport"),
    ("quarter_car", "mathworks"), ("half_car", "sport")])
def test_state_space_poles_equal_modal_damped_eigenvalues(model_name, set_name):
    result = modal_analysis(model_name, set_name)
    poles = state_space(model_name, set_name).poles()
    # 1e-10 of max |lambda|: these sets are far from critical damping, so the eigenvalues
    # are well conditioned; numpy eig is backward stable (error ~ eps ||A|| / separation).
    assert match_eigenvalues(poles, modal_eigenvalues(result)) <= 1e-10 * np.abs(poles).max()


def test_damped_quantities_follow_from_the_eigenvalues():
    # Definitions in the module docstring: natural |lambda| / 2 pi, damped Im / 2 pi,
    # zeta = -Re / |lambda| (underdamped pairs); rtol 1e-12 for the arithmetic only.
    for mode in modal_analysis("motorcycle", "sport").modes:
        lam = mode.eigenvalues[0]
        assert mode.eigenvalues[1] == pytest.approx(np.conj(lam), rel=1e-12)
        assert mode.natural_frequency_hz == pytest.approx(abs(lam) / TWO_PI, rel=1e-12)
        assert mode.damped_frequency_hz == pytest.approx(abs(lam.imag) / TWO_PI, rel=1e-12)
        assert mode.damping_ratio == pytest.approx(-lam.real / abs(lam), rel=1e-12)
        assert 0 < mode.damping_ratio < 1


# ------------------------------------------------------------------------- names and shapes


@pytest.mark.parametrize("set_name", ["sport", "paper"])
def test_motorcycle_mode_names_follow_kinetic_energy(bike, ref_bike, set_name):
    # Naming rule of motovert.modal: the coordinate holding most of the kinetic energy
    # m_i phi_i^2 names the mode.
    result = modal_analysis(bike, set_name)
    assert sorted(m.name for m in result.modes) == ["bounce", "front hop", "pitch", "rear hop"]
    mass = np.diag(reference_numeric(ref_bike, bike.params(set_name))["M"])
    dominant = {"bounce": "z_s", "pitch": "theta", "front hop": "z_uf", "rear hop": "z_ur"}
    for mode in result.modes:
        phi = np.array([mode.shape[c] for c in result.coordinates])
        energy = mass * phi**2
        assert result.coordinates[int(np.argmax(energy))] == dominant[mode.name]


def test_sport_mode_order_bounce_pitch_then_hops():
    names = [m.name for m in modal_analysis("motorcycle", "sport").modes]
    assert names[:2] == ["bounce", "pitch"]
    assert set(names[2:]) == {"front hop", "rear hop"}


def test_quarter_car_mode_names():
    assert [m.name for m in modal_analysis("quarter_car", "sport").modes] == ["bounce",
                                                                               "wheel hop"]


@pytest.mark.parametrize(("model_name", "set_name"), [
    ("motorcycle", "sport"), ("motorcycle", "paper"), ("quarter_car", "mathworks")])
def test_modes_sorted_by_natural_frequency(model_name, set_name):
    naturals = [m.natural_frequency_hz for m in modal_analysis(model_name, set_name).modes]
    assert naturals == sorted(naturals)


@pytest.mark.parametrize("set_name", ["sport", "paper"])
def test_each_mode_shape_is_an_eigenvector_of_lagrangian_K_M(bike, ref_bike, set_name):
    # K phi = w^2 M phi with w from undamped_frequency_hz of the same mode: ties the name,
    # the frequency and the shape together.  Residual relative to ||K|| ||phi||: 1e-10
    # (eigh is backward stable, residual ~ eps ||K|| ||phi||).
    mats = reference_numeric(ref_bike, bike.params(set_name))
    K, M = mats["K"], mats["M"]
    result = modal_analysis(bike, set_name)
    for mode in result.modes:
        phi = np.array([mode.shape[c] for c in result.coordinates])
        w2 = (TWO_PI * mode.undamped_frequency_hz) ** 2
        residual = np.linalg.norm(K @ phi - w2 * M @ phi)
        assert residual <= 1e-10 * np.linalg.norm(K, 2) * np.linalg.norm(phi)


@pytest.mark.parametrize(("model_name", "set_name"), [
    ("motorcycle", "sport"), ("motorcycle", "paper"), ("quarter_car", "sport")])
def test_shapes_normalised_to_largest_component_plus_one(model_name, set_name):
    for mode in modal_analysis(model_name, set_name).modes:
        values = list(mode.shape.values())
        # exact: the shape is divided by its own largest component
        assert max(abs(v) for v in values) == 1.0
        assert max(values) == 1.0


def test_undamped_quarter_car_has_zero_damping_ratio(qcar):
    values = {"m_s": 100.0, "m_u": 20.0, "k_s": 2e4, "c_s": 0.0, "k_t": 2e5, "c_t": 0.0}
    result = modal_analysis(qcar, values)
    for mode in result.modes:
        # |zeta| <= 1e-10: the real parts of the eigenvalues of an undamped A are round-off,
        # ~ eps ||A|| ~ 2e-16 * 1e4, divided by |lambda| >= 10 rad/s.
        assert abs(mode.damping_ratio) <= 1e-10
        # undamped, natural and damped frequencies coincide (rtol 1e-10, same argument)
        assert mode.natural_frequency_hz == pytest.approx(mode.undamped_frequency_hz, rel=1e-10)
        assert mode.damped_frequency_hz == pytest.approx(mode.undamped_frequency_hz, rel=1e-10)
    np.testing.assert_allclose([m.undamped_frequency_hz for m in result.modes],
                               quarter_car_closed_form_hz(values), rtol=1e-12)


# ---------------------------------------------------------------------- result presentation


def test_to_dict_keys_exactly():
    result = modal_analysis("motorcycle", "sport")
    data = result.to_dict()
    assert set(data) == {"model", "params", "modes"}
    assert (data["model"], data["params"]) == ("motorcycle", "sport")
    for mode in data["modes"]:
        assert set(mode) == MODE_KEYS
        assert set(mode["shape"]) == {"z_s", "theta", "z_uf", "z_ur"}
    assert json.loads(json.dumps(data, allow_nan=False)) == data


def test_table_lists_every_mode():
    result = modal_analysis("motorcycle", "sport")
    lines = result.table().splitlines()
    assert len(lines) == 2 + len(result.modes)
    for mode, line in zip(result.modes, lines[2:], strict=True):
        assert line.startswith(mode.name)
        assert f"{mode.natural_frequency_hz:.3f}" in line
    assert str(result) == result.table()


def test_mode_lookup_by_name():
    result = modal_analysis("motorcycle", "sport")
    assert result.mode("pitch").name == "pitch"
    with pytest.raises(KeyError, match="no mode 'yaw'"):
        result.mode("yaw")


def test_plot_returns_the_figure_whose_bars_are_the_shapes():
    result = modal_analysis("motorcycle", "sport")
    fig = result.plot()
    (ax,) = fig.axes
    assert isinstance(ax, Axes)
    assert len(ax.containers) == len(result.modes)
    for mode, bars in zip(result.modes, ax.containers, strict=True):
        heights = [rect.get_height() for rect in bars]
        # exact: the plotted bars are the shape values themselves
        assert heights == [mode.shape[c] for c in result.coordinates]
    assert [t.get_text() for t in ax.get_xticklabels()] == result.coordinates


def test_plot_draws_on_a_given_axes():
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    assert modal_analysis("quarter_car", "sport").plot(ax=ax) is fig
    assert len(ax.containers) == 2  # the quarter car's two modes drawn there


# ------------------------------------------------------------------ naming by kinetic energy
def test_energy_shares_are_doubly_stochastic_for_a_diagonal_mass_matrix():
    # mass-normalised modes make M^(1/2) Phi orthogonal, so its squared entries (the shares)
    # sum to 1 along each mode AND along each coordinate: a conservation law, exact to
    # rounding (1e-12 covers eigh's orthogonality error on these O(1e5) stiffness ratios)
    numeric = get_model("motorcycle").numeric("sport")
    _, phi = scipy.linalg.eigh(numeric.K, numeric.M)
    shares = energy_shares(numeric.M, phi)
    np.testing.assert_allclose(shares.sum(axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(shares.sum(axis=0), 1.0, atol=1e-12)
    m = np.diag(numeric.M)
    expected = (m[:, None] * phi**2 / (m[:, None] * phi**2).sum(axis=0)).T
    np.testing.assert_allclose(shares, expected, atol=1e-14)


def test_energy_shares_with_inertial_coupling_sum_to_one():
    # a coupled M (e.g. a rigid arm to an offset mass): shares still partition T exactly
    M = np.array([[2.0, 0.3], [0.3, 1.0]])
    K = np.array([[5.0, -1.0], [-1.0, 3.0]])
    _, phi = scipy.linalg.eigh(K, M)
    shares = energy_shares(M, phi)
    np.testing.assert_allclose(shares.sum(axis=1), 1.0, atol=1e-14)
    T = np.einsum("im,ij,jm->m", phi, M, phi)
    np.testing.assert_allclose((shares.T * T).sum(axis=0), T, rtol=1e-14)


def test_repeated_dominant_coordinates_are_counted_not_renamed():
    # two modes both dominated by theta (as a rider on a seat gives): both are pitch modes
    shares = np.array([[0.45, 0.30, 0.25], [0.30, 0.45, 0.25], [0.25, 0.25, 0.50]])
    assert mode_names(["z_s", "theta", "z_r"], shares[[0, 1, 1]]) == ["bounce", "pitch", "pitch 2"]
    assert mode_names(["z_s", "theta", "z_r"], shares) == ["bounce", "pitch", "rider"]


def test_mixed_and_overdamped_modes_say_so():
    # quarter car with a huge suspension damper: the body mode is overdamped, two real roots
    # whose product is the undamped w^2 of ... (no closed form needed: just real roots)
    values = dict(get_model("quarter_car").params("sport"))
    values["c_s"] = 40000.0
    result = modal_analysis("quarter_car", values)
    slow = result.modes[0]
    assert slow.overdamped and slow.damped_frequency_hz == 0.0 and slow.damping_ratio >= 1
    assert "overdamped" in slow.character and "[overdamped" in result.table()
    assert all(isinstance(complex(x).imag, float) for x in slow.eigenvalues)
    sport = modal_analysis("motorcycle", "sport")
    assert not any(m.mixed or m.overdamped for m in sport.modes)
    assert all(max(m.energy.values()) > 0.5 for m in sport.modes)
    assert sport.modes[0].to_dict()["mixed"] is False


def test_single_mass_overdamped_roots_equal_the_closed_form():
    # m x'' + c x' + k x = 0: roots -zeta w +- w sqrt(zeta^2 - 1), zeta = c / (2 sqrt(k m))
    from motovert.graph import LinearGraph, Mass, MotionDriver, SpringDamper
    from motovert.models import model_from_graph

    graph = LinearGraph("Q", nodes=["A", "R"], name="one_mass")
    graph.add(MotionDriver("N", "Q", "R", input="road"))
    graph.add(SpringDamper("S", "R", "A", k=sp.Symbol("k"), c=sp.Symbol("c")))
    graph.add(Mass("M", "Q", "A", m=sp.Symbol("m"), coordinate="z"))
    model = model_from_graph(graph)
    m, k, c = 10.0, 1000.0, 500.0  # zeta = 500 / (2 * 100) = 2.5
    mode = modal_analysis(model, {"m": m, "k": k, "c": c}).modes[0]
    w, zeta = math.sqrt(k / m), c / (2 * math.sqrt(k * m))
    roots = sorted([-zeta * w + w * math.sqrt(zeta**2 - 1), -zeta * w - w * math.sqrt(zeta**2 - 1)])
    np.testing.assert_allclose(sorted(complex(x).real for x in mode.eigenvalues), roots,
                               rtol=1e-12)
    assert mode.overdamped and mode.damping_ratio == pytest.approx(zeta, rel=1e-12)
    assert mode.name == "z"
