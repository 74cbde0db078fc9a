"""Held-out physics, elasticities, batches of sets and the equivalent linearisation: motovert's
numbers on vehicles of our own against references written by hand (see
:mod:`references.heldout`)."""

import math

import numpy as np
import pytest
from references.heldout import (
    BATCH,
    BIKE,
    DGRID,
    G,
    batch_sets,
    bike_matrices,
    bike_response,
    iso8608_psd,
    params_file,
    quarter_car_response,
    rms_from_psd,
    state_matrix,
    undamped_hz,
    wk_weighting,
)

from motovert.modal import modal_analysis
from motovert.models import get_model

# ---------------------------------------- 7. elasticities against our own finite differences

def test_bike_elasticities_against_finite_differences(tmp_path_factory):
    """motovert differentiates analytically; we perturb ln p by +-h in our own model and
    take central differences: truncation ~ h^2 f''' ~ 1e-8 (h = 1e-4), round-off
    ~ eps / h ~ 1e-12 (eigenvalues) or the ride grid's smooth quadrature error."""
    from motovert.analysis.sensitivity import sensitivity

    v = dict(BIKE, c_tr=0.0)        # no tyre damping: every ride metric is finite
    path = params_file(tmp_path_factory, "motorcycle", "odd_bike_sens", v)
    V, gd = 15.0, 1024e-6
    result = sensitivity("motorcycle", str(path), road_class="D", speed=V)
    base_modes = modal_analysis("motorcycle", str(path)).modes
    h = 1e-4

    def modes_of(values):
        M, C, K, _, _ = bike_matrices(values)
        return undamped_hz(M, K), np.linalg.eigvals(state_matrix(M, C, K))

    f0, lam0 = modes_of(v)
    for key in result.parameters:
        (fp, lp), (fm, lm) = (modes_of(dict(v, **{key: v[key] * math.exp(s)}))
                              for s in (h, -h))
        for mode in base_modes:
            i = int(np.argmin(np.abs(f0 - mode.undamped_frequency_hz)))
            ours = (math.log(fp[i]) - math.log(fm[i])) / (2 * h)
            theirs = result.modes[mode.name]["undamped_frequency_hz"][key]
            assert theirs == pytest.approx(ours, abs=1e-6), (mode.name, key)
            # the mode's two damped roots (a conjugate pair, or two real roots of an
            # overdamped mode), followed to the perturbed sets by proximity:
            # wn = sqrt(l1 l2), zeta = -(l1 + l2) / (2 wn)
            roots = [lam0[np.argmin(np.abs(lam0 - r))] for r in np.atleast_1d(mode.eigenvalues)]
            pairs = [[lam[np.argmin(np.abs(lam - r))] for r in roots] for lam in (lp, lm)]
            wn = [math.sqrt((r1 * r2).real) for r1, r2 in pairs]
            zeta = [-(r1 + r2).real / (2 * w) for (r1, r2), w in zip(pairs, wn, strict=True)]
            for quantity, (yp, ym) in (("natural_frequency_hz", wn), ("damping_ratio", zeta)):
                ours = (math.log(yp) - math.log(ym)) / (2 * h)
                theirs = result.modes[mode.name][quantity][key]
                assert theirs == pytest.approx(ours, abs=1e-6), (mode.name, quantity, key)

    # Ride metrics on a grid of 0.005-2000 Hz (the tails beyond hold < 1e-3 of each
    # variance and change with the parameters as smoothly): elasticities to 3e-3.
    f = np.logspace(np.log10(0.005), np.log10(2000.0), 30_001)
    road = iso8608_psd(f, V, gd)
    wk2 = wk_weighting(f) ** 2
    statics = lambda w: (w["m_s"] * G * w["b"] / (w["a"] + w["b"]) + w["m_uf"] * G,  # noqa
                         w["m_s"] * G * w["a"] / (w["a"] + w["b"]) + w["m_ur"] * G)

    def metrics(values):
        H = bike_response(values, f, V)
        rms = {n: rms_from_psd(f, np.abs(H[n])**2 * road) for n in H}
        front, rear = statics(values)
        return {"weighted_acc_wk": rms_from_psd(f, wk2 * np.abs(H["acc_s"])**2 * road),
                "tire_load_ratio": max(rms["tire_force_front"] / front,
                                       rms["tire_force_rear"] / rear),
                "travel_front": rms["travel_front"], "travel_rear": rms["travel_rear"]}

    for key in ("m_s", "a", "k_sf", "c_sr", "k_tr"):
        hp, hm = (metrics(dict(v, **{key: v[key] * math.exp(s)})) for s in (1e-3, -1e-3))
        for name in hp:
            ours = (math.log(hp[name]) - math.log(hm[name])) / 2e-3
            assert result.ride[name][key] == pytest.approx(ours, abs=3e-3), (name, key)


def test_modal_batch_against_our_eigenvalues(bike_file):
    from motovert.modal import modal_batch

    batch = modal_batch("motorcycle", str(bike_file), samples=BATCH)
    assert batch.valid.all()
    for i, v in enumerate(batch_sets()):
        M, C, K, _, _ = bike_matrices(dict(v, c_tr=BIKE["c_tr"]))   # the file's c_tr
        assert np.allclose(np.sort(batch.undamped_frequency_hz[i]), undamped_hz(M, K),
                           rtol=1e-7)
        lam = np.linalg.eigvals(state_matrix(M, C, K))
        # each mode's (natural frequency, damping ratio) is that of a pair of our roots:
        # the conjugate pairs and, for overdamped modes, two real roots (sqrt(l1 l2))
        for wn, zeta in zip(batch.natural_frequency_hz[i], batch.damping_ratio[i],
                            strict=True):
            w = 2 * np.pi * wn
            # roots of s^2 + 2 zeta w s + w^2
            roots = np.roots([1.0, 2 * zeta * w, w**2])
            for r in roots:
                assert np.min(np.abs(lam - r)) < 1e-6 * abs(r), (i, wn, zeta)


def test_ride_batch_closed_form_against_our_integrals(tmp_path_factory):
    from motovert.analysis.ride_batch import ride_batch

    path = params_file(tmp_path_factory, "motorcycle", "odd_bike_batch", dict(BIKE, c_tr=0.0))
    speeds, gd = [8.0, 26.0], 1024e-6
    batch = ride_batch("motorcycle", str(path), samples=BATCH, road_classes="D",
                       speeds=speeds, outputs=["acc_s", "travel_front", "tire_force_front",
                                                "tire_force_rear"])
    assert batch.valid.all()
    for i, v in enumerate(batch_sets()):
        front = v["m_s"] * G * v["b"] / (v["a"] + v["b"]) + v["m_uf"] * G
        rear = v["m_s"] * G * v["a"] / (v["a"] + v["b"]) + v["m_ur"] * G
        for j, V in enumerate(speeds):
            H = bike_response(v, DGRID, V)
            road = iso8608_psd(DGRID, V, gd)
            rms = {n: rms_from_psd(DGRID, np.abs(H[n])**2 * road) for n in H}
            # exact closed form against our quadrature: 0.5 % as for ride_response
            for name in ("acc_s", "travel_front", "tire_force_rear"):
                assert batch.rms[name][i, j, 0] == pytest.approx(rms[name], rel=5e-3)
            a_w = rms_from_psd(DGRID, wk_weighting(DGRID)**2 * np.abs(H["acc_s"])**2 * road)
            assert batch.weighted_acc_wk[i, j, 0] == pytest.approx(a_w, rel=5e-3)
            assert batch.tire_load_ratio["front"][i, j, 0] == pytest.approx(
                rms["tire_force_front"] / front, rel=5e-3)
            assert batch.tire_load_ratio["rear"][i, j, 0] == pytest.approx(
                rms["tire_force_rear"] / rear, rel=5e-3)


# -------------------------------------- 9. the Gaussian equivalent linearisation of a damper

def test_equivalent_damping_of_an_asymmetric_damper(tmp_path_factory):
    """Our own fixed point: for a damping c, the extension rate's RMS sigma on the ISO road
    (our integral of |j w H_travel|^2 G); then c = E[F(v) v] / sigma^2 with v ~ N(0, sigma^2)
    and F the piecewise-linear curve (extrapolated with its end slopes), by quadrature.
    With a linear spring the mean packing E[F(v)] / k_s does not change the coefficient."""
    from scipy.integrate import quad

    from motovert.suspension.equivalent import equivalent_linearisation

    v = dict(m_s=240.0, m_u=35.0, k_s=26000.0, c_s=1800.0, k_t=180000.0, c_t=0.0)
    vel = np.array([-1.5, -0.25, 0.0, 0.3, 1.5])
    force = np.array([-900.0, -450.0, 0.0, 1500.0, 3300.0])
    path = tmp_path_factory.mktemp("heldout") / "dyno.toml"
    path.write_text('model = "quarter_car"\nname = "dyno"\n'
                    + "\n".join(f"{k} = {x!r}" for k, x in v.items() if k != "c_t")
                    + f"\n[curves.damper_front]\nvelocity = {vel.tolist()}\n"
                    f"force = {force.tolist()}\n", encoding="utf-8")
    V, gd = 18.0, 1024e-6
    f = np.logspace(-3, 4, 40_001)                  # the rate converges: ~1/f above hop
    road = iso8608_psd(f, V, gd)

    def curve(x):
        slope = (force[-1] - force[-2]) / (vel[-1] - vel[-2]) if x > vel[-1] else (
            (force[1] - force[0]) / (vel[1] - vel[0]) if x < vel[0] else None)
        if slope is None:
            return float(np.interp(x, vel, force))
        end = (vel[-1], force[-1]) if x > vel[-1] else (vel[0], force[0])
        return end[1] + slope * (x - end[0])

    def sigma_of(c):
        H = quarter_car_response(dict(v, c_s=c), f)
        return rms_from_psd(f, np.abs(2j * np.pi * f * H["travel"])**2 * road)

    def gaussian_mean(g, s):
        """E[g(v)] for v ~ N(0, s^2), by quadrature between the curve's kinks."""
        def integrand(x):
            return g(x) * math.exp(-x * x / (2 * s * s)) / (s * math.sqrt(2 * math.pi))
        edges = [-12 * s, *[x for x in vel if abs(x) < 12 * s], 12 * s]
        return sum(quad(integrand, lo, hi, limit=200)[0]
                   for lo, hi in zip(edges[:-1], edges[1:], strict=True))

    c = 3400.0
    for _ in range(60):
        s = sigma_of(c)
        c_new = gaussian_mean(lambda x: curve(x) * x, s) / s**2
        if abs(c_new - c) < 1e-10 * c:
            break
        c = c_new
    mean_force = gaussian_mean(curve, s)
    eq = equivalent_linearisation(get_model("quarter_car"), str(path), road_class="D",
                                  speed=V)
    # the spectral RMS behind both: ~1e-4 apart (grids and tails); the coefficient
    # follows it through a smooth fixed point: 1e-3
    assert eq.coefficients["c_s"] == pytest.approx(c, rel=1e-3)
    assert eq.rms["front"]["velocity"] == pytest.approx(s, rel=1e-3)
    assert eq.rms["front"]["mean_damper_force"] == pytest.approx(mean_force, rel=1e-3)
    assert eq.rms["front"]["mean_compression"] == pytest.approx(mean_force / v["k_s"],
                                                                rel=1e-3)
    # the tangent at the kink: the mean of the one-sided slopes 450/0.25 and 1500/0.3
    assert eq.tangent["c_s"] == pytest.approx((1800.0 + 5000.0) / 2, rel=1e-12)
