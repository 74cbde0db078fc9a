"""The closed-form ride variances of a batch (ISO 8608, w = 2) against independent integrals.

References: an adaptive-free numerical integral of the exact one-sided output PSD
``|H_f + H_r exp(-j 2 pi f tau)|^2 Gd n0^2 V / f^2`` (the frequency module's per-frequency
solve of the second-order equations, no poles or residues), Gauss-Legendre on log panels
from 1e-7 to 1e5 Hz; and :func:`motovert.ride.ride_response` of each set, whose number is
the same integral by the trapezoid rule on its grid plus power-law tails.
"""

import numpy as np
import pytest

from motovert.analysis.plant import Plant
from motovert.analysis.ride_batch import ride_batch
from motovert.analysis.weighting import weighting_magnitude
from motovert.errors import InputError
from motovert.excitation import iso8608
from motovert.models import get_model
from motovert.ride import ride_response

FINITE = ["theta", "acc_s", "acc_theta", "travel_front", "susp_force_rear", "tire_force_front",
          "tire_force_rear"]


def _quadrature_variance(model, params, outputs, speeds, gd, lo=1e-7, hi=1e5, low_tail=True):
    """Variances of ``outputs`` and of Wk-weighted acc_s: 12-point Gauss-Legendre on 150
    log panels per decade, and with a delay 3 Hz wide panels from 10 Hz to 20 kHz, where
    its ripple (period 1 / tau >= 5 Hz here) still matters (converged: 0.5 Hz panels only
    to 2 kHz left 3e-9 from the unresolved ripple above; 1 Hz and 3 Hz panels to 20 kHz
    agree to 1e-12, and 3 Hz ones still at 6 m/s, a 4.3 Hz period),
    plus the tails outside [lo, hi]: below, the flat PSD of a relative output
    (S(f) = S(lo) + O(f^2)) gives S(lo) lo; above, the f^-2 law of the tyre force gives
    S(hi) hi, to O((17 Hz / hi)^2) of a tail itself ~1e-4 of the variance (with the front
    and rear powers only: the cross term's ripple integrates to O(1 / (2 pi hi tau)) of
    them)."""
    plant = Plant(model, params)
    roads = model.road_inputs
    ripple = np.arange(10.0, 2e4, 3.0) if len(roads) == 2 else []
    edges = np.unique(np.concatenate([np.geomspace(lo, hi, 1801), ripple]))
    x, w = np.polynomial.legendre.leggauss(12)
    a, b = edges[:-1, None], edges[1:, None]
    f = np.concatenate([((a + b) / 2 + (b - a) / 2 * x).ravel(), [lo, hi]])
    weight = ((b - a) / 2 * w).ravel()
    H = plant.response(f, roads, outputs)
    power = np.abs(H) ** 2  # (out, in, f)
    wk = weighting_magnitude("Wk", f) ** 2
    out = []
    for speed in speeds:
        if len(roads) == 2:
            tau = model.wheelbase_value(params) / speed
            S = np.abs(H[:, 0] + H[:, 1] * np.exp(-2j * np.pi * f * tau)) ** 2
            S[:, -1] = power[:, :, -1].sum(axis=1)  # beyond hi the cross term averages out
        else:
            S = power[:, 0]
        S = S * gd * iso8608.N0**2 * speed / f**2
        S = np.vstack([S, S[outputs.index("acc_s")] * wk])
        out.append(S[:, :-2] @ weight + S[:, -2] * lo * low_tail + S[:, -1] * hi)
    return out


def _set(model, samples, i):
    return {**model.params().to_dict(), **{k: float(v[i]) for k, v in samples.items()}}


@pytest.mark.parametrize("name, samples, outputs", [
    ("motorcycle", {"k_sf": [23000.0, 15000.0], "c_sr": [1500.0, 2600.0], "a": [0.6, 0.75]},
     FINITE),
    ("quarter_car", {"c_s": [700.0, 2500.0]}, ["acc_s", "travel", "tire_force"]),
])
def test_analytic_rows_equal_a_quadrature_of_the_exact_psd(name, samples, outputs):
    model = get_model(name)
    speeds = np.array([8.0, 25.0])
    gd = iso8608.gd_n0("C")
    batch = ride_batch(model, samples=samples, speeds=speeds, outputs=outputs)
    for i in range(2):
        refs = _quadrature_variance(model, _set(model, samples, i), outputs, speeds, gd)
        for j, ref in enumerate(refs):
            got = [batch.rms[o][i, j, 0] ** 2 for o in outputs]
            got.append(batch.weighted_acc_wk[i, j, 0] ** 2)
            # both exact: the quadrature to ~1e-13, the closed form to ~cond(V) eps
            # (1e-12 seen); 1e-9 leaves room for other sets' conditioning
            np.testing.assert_allclose(got, ref, rtol=1e-9)


def test_heights_that_follow_the_road_equal_a_quadrature_from_the_band_edge():
    # no finite variance: the number is integral_{0.05 Hz}^inf S df, as the spectral
    # method's (no tail below its band); exact against the same quadrature from 0.05 Hz
    model = get_model("motorcycle")
    samples = {"k_sf": [23000.0], "c_sr": [1500.0]}
    heights = ["z_s", "z_uf", "z_front", "z_rear"]
    batch = ride_batch(model, samples=samples, speeds=[10.0, 25.0], outputs=heights)
    refs = _quadrature_variance(model, _set(model, samples, 0), heights + ["acc_s"],
                                [10.0, 25.0], iso8608.gd_n0("C"), lo=0.05, low_tail=False)
    for j, ref in enumerate(refs):
        got = [batch.rms[o][0, j, 0] ** 2 for o in heights]
        np.testing.assert_allclose(got, ref[:4], rtol=1e-9)  # as the test above


def test_analytic_rows_equal_ride_response_to_its_quadrature_error():
    model = get_model("motorcycle")
    rng = np.random.default_rng(3)
    base = model.values()
    samples = {k: base[k] * np.exp(0.2 * rng.standard_normal(3))
               for k in ("k_sf", "c_sr", "m_s", "I_y")}
    batch = ride_batch(model, samples=samples, road_classes="B", speeds=12.0)
    for i in range(3):
        one = ride_response(model, _set(model, samples, i), road_class="B", speed=12.0)
        assert set(one.band_limited) == {"z_s", "z_uf", "z_ur", "z_front", "z_rear"}
        for o, v in one.rms.items():
            # ride_response = this exact integral (from 0.05 Hz for the band-limited
            # heights) + its trapezoid error on the log grid (relative (ln 10 / 1000)^2 / 12
            # = 4.4e-7; 1.3e-6 for the heights' f^-2 integrand at the band edge) + the
            # error of its power-law tails (a tail of ~1 % for the tyre forces, exact to
            # O((f_hop / 500 Hz)^2) ~ 1e-3 of it; the rigid pitch's flat low tail to
            # O((2 pi f tau)^2)): 3e-5 seen; 1e-4
            assert batch.rms[o][i, 0, 0] == pytest.approx(v, rel=1e-4), o
        assert batch.weighted_acc_wk[i, 0, 0] == pytest.approx(one.weighted_acc_wk, rel=1e-4)
        for w, r in one.tire_load_ratio.items():
            assert batch.tire_load_ratio[w][i, 0, 0] == pytest.approx(r, rel=1e-4)


def test_outputs_without_a_finite_variance_and_other_roads_take_the_spectral_path():
    # the half car has no tyres: its accelerations follow the road at high frequency (no
    # finite RMS, an improper response); w = 3 has no white road velocity: both go the
    # spectral way, exactly
    model = get_model("half_car")
    samples = {"k_f": [18000.0, 24000.0]}
    auto = ride_batch(model, samples=samples)
    spectral = ride_batch(model, samples=samples, method="spectral")
    for o in ("acc_s", "susp_force_front"):
        np.testing.assert_array_equal(auto.rms[o], spectral.rms[o])
    for o in ("travel_front", "z_s"):  # closed form: the quadrature error apart
        assert not np.array_equal(auto.rms[o], spectral.rms[o])
        np.testing.assert_allclose(auto.rms[o], spectral.rms[o], rtol=1e-4)
    moto = get_model("motorcycle")
    w3 = ride_batch(moto, samples={"k_sf": [2e4]}, waviness=3.0)
    ref = ride_batch(moto, samples={"k_sf": [2e4]}, waviness=3.0, method="spectral")
    np.testing.assert_array_equal(w3.rms["acc_s"], ref.rms["acc_s"])


def test_nearly_defective_sets_fall_back_to_the_spectral_path(monkeypatch):
    import motovert.analysis.plant as plant

    model = get_model("motorcycle")
    samples = {"k_sf": [18000.0, 26000.0]}
    monkeypatch.setattr(plant, "EIG_COND_LIMIT", 0.0)  # every eigenbasis "defective"
    fallback = ride_batch(model, samples=samples, outputs=FINITE)
    spectral = ride_batch(model, samples=samples, outputs=FINITE, method="spectral")
    for o in FINITE:
        np.testing.assert_array_equal(fallback.rms[o], spectral.rms[o])


def test_unstable_and_invalid_sets_are_marked_and_nan():
    model = get_model("quarter_car")
    batch = ride_batch(model, samples={"c_s": [1500.0, 0.0, -3.0]})
    assert batch.valid.tolist() == [True, False, False]
    assert [batch.FAILURES[c] for c in batch.failure[1:]] == [
        "an unstable or undamped mode (no finite RMS)", "parameter out of its range"]
    assert np.isnan(batch.rms["acc_s"][1:]).all()
    assert np.isfinite(batch.rms["acc_s"][0]).all()


def test_the_analytic_method_refuses_what_it_cannot_do():
    with pytest.raises(InputError, match=r"the analytic ride batch needs road waviness w = 2 "
                                         r"\[-\] \(got 2.5\); use method='spectral'"):
        ride_batch("quarter_car", samples={"c_s": [1e3]}, waviness=2.5, method="analytic")
    with pytest.raises(InputError, match=r"needs no band_hz \(it integrates over all "
                                         r"frequencies\)"):
        ride_batch("quarter_car", samples={"c_s": [1e3]}, band_hz=(0.1, 100.0),
                   method="analytic")
    with pytest.raises(InputError, match=r"unknown ride batch method 'lyap'"):
        ride_batch("quarter_car", samples={"c_s": [1e3]}, method="lyap")


def test_analytic_speeds_and_classes_equal_ride_sweep_to_its_quadrature_error():
    # speed enters the intensity and the delay, the class only the intensity
    from motovert.ride import ride_sweep

    model = get_model("motorcycle")
    params = {**model.params().to_dict(), "c_sf": 1100.0}
    batch = ride_batch(model, samples={"c_sf": [1100.0]}, speeds=[6.0, 30.0],
                       road_classes="BD", outputs=FINITE)
    sweep = ride_sweep(model, params, speeds=[6.0, 30.0], road_classes="BD", outputs=FINITE)
    for o in FINITE:  # the tolerance of the ride_response test above
        np.testing.assert_allclose(batch.rms[o][0], sweep.rms[o], rtol=1e-4)
    np.testing.assert_allclose(batch.weighted_acc_wk[0], sweep.weighted_acc_wk, rtol=1e-4)
