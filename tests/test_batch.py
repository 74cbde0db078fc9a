"""Batched modes and ride: every row equals the one-set analysis of its set.

References: :func:`motovert.modal.modal_analysis` and :func:`motovert.ride.ride_response`
set by set (themselves tested against independent Lagrangians and closed forms), the
closed-form two-mass eigenfrequencies of the quarter car, and the Lyapunov method of the
ride module (an independent derivation of the same variances: a state-space covariance,
no frequency grid).
"""

import numpy as np
import pytest

from motovert.analysis.modal_batch import _undamped
from motovert.analysis.modal_roots import damped_roots
from motovert.analysis.ride_batch import ride_batch
from motovert.errors import InputError, ParameterError
from motovert.modal import generalised_eigh, modal_analysis, modal_batch
from motovert.models import get_model
from motovert.ride import ride_response

FIELDS = ("undamped_frequency_hz", "natural_frequency_hz", "damped_frequency_hz",
          "damping_ratio")


def _set(model, samples, i):
    return {**model.params().to_dict(), **{k: float(v[i]) for k, v in samples.items()}}


def _assert_rows_equal(model, samples, batch):
    for i in range(len(batch)):
        try:
            one = modal_analysis(model, _set(model, samples, i))
        except ParameterError:
            assert not batch.valid[i], f"row {i} should be invalid"
            continue
        assert batch.valid[i], f"row {i} should be valid"
        assert sorted(batch.names[i]) == sorted(m.name for m in one.modes)
        for j, name in enumerate(batch.names[i]):
            mode = one.mode(name)
            for f in FIELDS:
                # the same formulas on eigenvalues of the same matrix: round-off only
                # (eigvals and eig may differ in the last bits; 1e-9 leaves 1e6 of room)
                assert getattr(batch, f)[i, j] == pytest.approx(getattr(mode, f), rel=1e-9,
                                                                abs=1e-12), (i, name, f)
        # columns in ascending undamped frequency
        assert np.all(np.diff(batch.undamped_frequency_hz[i]) >= 0)


def _certified(model, samples):
    """Rows whose damped roots take the certified Newton path (the others: eigvals)."""
    numeric = model.linear.evaluate({**model.values(), **samples})
    _, phi = _undamped(numeric.M, numeric.K)
    pt = np.swapaxes(phi, -1, -2)
    return damped_roots(pt @ numeric.C @ phi, pt @ numeric.K @ phi)[1]


def test_modal_batch_rows_equal_modal_analysis_on_random_motorcycle_sets():
    model = get_model("motorcycle")
    rng = np.random.default_rng(11)
    base = model.values()
    n = 60
    samples = {k: base[k] * np.exp(0.3 * rng.standard_normal(n))
               for k in ("k_sf", "k_sr", "c_sf", "c_sr", "m_s", "I_y", "m_uf", "a")}
    samples["c_sf"][:8] *= 25  # one overdamped mode: the paired real roots
    samples["c_sr"][4:8] *= 25  # two overdamped modes: the one-set path
    # both root paths are compared below: the overdamped rows fall back to eigvals
    certified = _certified(model, samples)
    assert not certified[:8].any() and certified[8:].sum() >= 30
    samples["m_s"][10] = -5.0  # out of range: marked, not fatal
    samples["k_sf"][11] = 1e300  # too extreme for double precision
    samples["m_uf"][12] = np.nan
    batch = modal_batch(model, samples=samples)
    assert batch.valid.sum() == n - 3
    assert batch.failures() == {"parameter out of its range": 2,
                                "too extreme for double precision": 1}
    assert np.all(np.isnan(batch.undamped_frequency_hz[10])) and list(batch.names[10]) == [""] * 4
    _assert_rows_equal(model, samples, batch)


@pytest.mark.parametrize("name, keys", [("motorcycle_rider", ("k_r", "c_r", "m_r", "c_sf")),
                                        ("half_car", ("k_f", "c_r", "I_y")),
                                        # a coupled (non-diagonal) mass matrix
                                        ("motorcycle_inplane", ("k_sf", "c_sr", "m_s", "I_y"))])
def test_modal_batch_rows_equal_modal_analysis_on_other_models(name, keys):
    model = get_model(name)
    rng = np.random.default_rng(5)
    base = model.values()
    samples = {k: base[k] * np.exp(0.4 * rng.standard_normal(25)) for k in keys}
    assert _certified(model, samples).sum() >= 15  # mostly the Newton path
    _assert_rows_equal(model, samples, modal_batch(model, samples=samples))


def test_modal_batch_nearly_repeated_modes_fall_back_and_equal_modal_analysis():
    # the half car decouples when k_f a = k_r b and c_f a = c_r b; bounce and pitch then
    # have the same roots when I_y = a b m_s: split by a relative 1e-7 ... 0.3
    model = get_model("half_car")
    p = model.values()
    split = np.array([1e-7, 1e-5, 1e-3, 0.3])
    samples = {"k_r": np.full(4, p["k_f"] * p["a"] / p["b"]),
               "c_r": np.full(4, p["c_f"] * p["a"] / p["b"]),
               "I_y": p["a"] * p["b"] * p["m_s"] * (1 + split)}
    # the two nearest splits cannot be proven apart: eigvals; the widest one is certified
    certified = _certified(model, samples)
    assert not certified[:2].any() and certified[-1]
    _assert_rows_equal(model, samples, modal_batch(model, samples=samples))


def test_modal_batch_quarter_car_against_the_two_mass_closed_form():
    # m_s m_u w^4 - (k_s m_u + (k_s + k_t) m_s) w^2 + k_s k_t = 0 (undamped two-mass system)
    model = get_model("quarter_car")
    k_s = np.linspace(1e4, 6e4, 7)
    batch = modal_batch(model, samples={"k_s": k_s})
    p = model.values()
    m_s, m_u, k_t = p["m_s"], p["m_u"], p["k_t"]
    b = k_s * m_u + (k_s + k_t) * m_s
    disc = np.sqrt(b**2 - 4 * m_s * m_u * k_s * k_t)
    w2 = np.stack([(b - disc), (b + disc)], axis=1) / (2 * m_s * m_u)
    # the quadratic formula loses ~cond digits to cancellation: 1e-10 is far above that
    assert batch.undamped_frequency_hz == pytest.approx(np.sqrt(w2) / (2 * np.pi), rel=1e-10)
    assert batch.names.tolist() == [["bounce", "wheel hop"]] * 7


def test_chunk_size_does_not_change_modal_batch():
    model = get_model("motorcycle")
    rng = np.random.default_rng(3)
    samples = {"c_sf": 1400 * np.exp(rng.standard_normal(200)), "k_sr": 2.4e4 + 0 * np.arange(200)}
    whole = modal_batch(model, samples=samples)
    parts = modal_batch(model, samples=samples, chunk_size=7)
    for f in FIELDS:
        assert np.array_equal(getattr(whole, f), getattr(parts, f), equal_nan=True)
    assert np.array_equal(whole.names, parts.names)


def test_cholesky_path_matches_modal_analysis_on_a_coupled_mass_matrix():
    # built-in models have a diagonal M; the general path on random SPD M and symmetric K
    rng = np.random.default_rng(0)
    A = rng.standard_normal((20, 3, 3))
    M = A @ np.swapaxes(A, -1, -2) + 3 * np.eye(3)
    B = rng.standard_normal((20, 3, 3))
    K = B @ np.swapaxes(B, -1, -2) + np.eye(3)
    w2, phi = _undamped(M, K)
    for i in range(20):
        ref_w2, ref_phi = generalised_eigh(K[i], M[i])
        assert w2[i] == pytest.approx(ref_w2, rel=1e-12)  # same factorisation: round-off
        assert np.abs(phi[i]) == pytest.approx(np.abs(ref_phi), rel=1e-9, abs=1e-12)


def test_modal_batch_refuses_bad_samples_before_any_work():
    with pytest.raises(ParameterError, match=r"unknown motorcycle parameter 'k_x'; valid: m_s"):
        modal_batch("motorcycle", samples={"k_x": [1.0]})
    with pytest.raises(InputError, match=r"samples of c_sf must be a 1-D array of the same "
                                         r"length as the others \(2\), got shape \(3,\)"):
        modal_batch("motorcycle", samples={"k_sf": [1e4, 2e4], "c_sf": [1.0, 2.0, 3.0]})
    with pytest.raises(ParameterError, match=r"samples of front suspension stiffness k_sf must "
                                             r"be numbers \[N/m\], got 'stiff'"):
        modal_batch("motorcycle", samples={"k_sf": "stiff"})
    with pytest.raises(InputError, match="samples must be a non-empty mapping"):
        modal_batch("motorcycle", samples={})


def _ride_rows_equal(model, samples, batch, **kw):
    for i in range(len(batch)):
        one = ride_response(model, _set(model, samples, i), **kw)
        # the same grid, response and quadrature: round-off of the pole-residue response
        # against the per-frequency solve (~cond(V) eps, 1e-10 leaves a margin of 1e3)
        for o, v in one.rms.items():
            assert batch.rms[o][i, 0, 0] == pytest.approx(v, rel=1e-10), (i, o)
        assert batch.weighted_acc_wk[i, 0, 0] == pytest.approx(one.weighted_acc_wk, rel=1e-10)
        for w, r in one.tire_load_ratio.items():
            assert batch.tire_load_ratio[w][i, 0, 0] == pytest.approx(r, rel=1e-10)


def test_ride_batch_rows_equal_ride_response_on_random_motorcycle_sets():
    model = get_model("motorcycle")
    rng = np.random.default_rng(8)
    base = model.values()
    samples = {k: base[k] * np.exp(0.2 * rng.standard_normal(4))
               for k in ("k_sf", "c_sr", "m_s", "a", "c_tf")}
    samples["c_sf"] = np.array([1400.0, 1400.0, -1.0, 30.0])  # 30: lightly damped, refined grid
    batch = ride_batch(model, samples=samples, road_classes="D", speeds=15.0,
                       method="spectral")
    assert batch.valid.tolist() == [True, True, False, True]
    assert np.isnan(batch.rms["acc_s"][2]).all()
    valid = {k: v[batch.valid] for k, v in samples.items()}
    _ride_rows_equal(model, valid, ride_batch(model, samples=valid, road_classes="D",
                                              speeds=15.0, method="spectral"),
                     road_class="D", speed=15.0)


def test_ride_batch_quarter_car_against_the_lyapunov_variances():
    # one road, w = 2: the Lyapunov method is exact (no delay); the spectral one carries
    # the trapezoid error of 1000 points per decade (~1e-6) and, for the tyre force, whose
    # integrand tends to k_t^2 G(f) and keeps a share of its variance beyond 500 Hz, the
    # power-law tail estimated at the band edge (2.3e-5 here): 1e-4 bounds both
    model = get_model("quarter_car")
    c_s = np.array([900.0, 3000.0])
    batch = ride_batch(model, samples={"c_s": c_s}, road_classes=["B", "C"],
                       speeds=[10.0, 30.0])
    assert batch.rms["acc_s"].shape == (2, 2, 2)
    for i, c in enumerate(c_s):
        for j, v in enumerate([10.0, 30.0]):
            for k, cls in ((j, "BC"[j]),):  # one class per speed: Gd(n0) is a plain factor
                ref = ride_response(model, {**model.params().to_dict(), "c_s": c},
                                    method="lyapunov", road_class=cls, speed=v)
                for o in ("acc_s", "travel", "tire_force"):
                    assert batch.rms[o][i, j, k] == pytest.approx(ref.rms[o], rel=1e-4)
                assert batch.weighted_acc_wk[i, j, k] == pytest.approx(ref.weighted_acc_wk,
                                                                       rel=1e-4)


def test_modal_batch_marks_the_sets_whose_rates_spread_too_far():
    # the undamped quarter car's closed-form spread crosses MAX_RATE_SPREAD (1e6) between
    # k_t = 4e15 and 5e15 (tests/test_hostile_api.py); modal_analysis refuses exactly those
    model = get_model("quarter_car")
    k_t = np.array([1e14, 4e15, 5e15, 1e16, 1e17])
    samples = {"m_s": np.full(5, 118.0), "m_u": np.full(5, 22.0), "k_s": np.full(5, 2.4e4),
               "c_s": np.zeros(5), "c_t": np.zeros(5), "k_t": k_t}
    # the two accepted sets take the certified roots, the others eigvals: both mark
    assert _certified(model, samples).tolist() == [True, True, False, False, False]
    batch = modal_batch(model, samples=samples)
    refused = []
    for i in range(5):
        try:
            modal_analysis(model, _set(model, samples, i))
            refused.append(False)
        except ParameterError:
            refused.append(True)
    assert refused == [False, False, True, True, True]
    assert (~batch.valid).tolist() == refused
    assert batch.failures() == {"too extreme for double precision": 3}
