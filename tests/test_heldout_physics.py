"""Held-out physics: motovert's numbers on vehicles, parameter sets and roads of our own,
against references written here by hand.

Every reference below is independent of motovert's implementation: the mass, damping and
stiffness matrices come from a Lagrangian written out in the test (kinetic energy,
potential energy, Rayleigh dissipation), the frequency responses from a direct complex
stiffness solve ``(K - w^2 M + j w C) Z = F``, the random-road RMS from our own quadrature
of ``|H|^2`` times the ISO 8608 PSD, the ISO 2631-1 weighting from the standard's Annex A
filter definitions (checked here against the standard's Table 3 values), and the time
histories from ``scipy.integrate.solve_ivp`` on our own equations (with a unilateral tyre
for the lift-off).  The vehicles are deliberately unlike the built-in examples: a light
body on a heavy wheel with an overdamped suspension and a stiff damped tyre, a three-mass
seat-body-wheel chain, a half car with unequal axle distances, a motorcycle with a
changed set, and an in-plane motorcycle with a changed geometry.
"""

import functools
import json
import math

import numpy as np
import pytest
import scipy.linalg as sl
from scipy.integrate import solve_ivp

from motovert.cli import main
from motovert.frequency import frequency_response
from motovert.modal import modal_analysis
from motovert.models import get_model, load_model
from motovert.profiles import CosineBump, Step
from motovert.ride import ride_response
from motovert.simulate import simulate

G = 9.80665          # standard gravity [m/s^2]
N0 = 0.1             # ISO 8608 reference spatial frequency [cycles/m]


# --------------------------------------------------------------------------- references

def state_matrix(M, C, K):
    """First-order form of M q'' + C q' + K q = 0, x = [q, q']."""
    n = len(M)
    Minv = np.linalg.inv(M)
    return np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])


def undamped_hz(M, K):
    return np.sqrt(sl.eigh(K, M, eigvals_only=True)) / (2 * np.pi)


def complex_solve(M, C, K, F, w):
    """Z(w) = (K - w^2 M + j w C)^-1 F(w) for every w; F has shape (len(w), n)."""
    D = K[None] - (w**2)[:, None, None] * M[None] + 1j * w[:, None, None] * C[None]
    return np.linalg.solve(D, F[..., None])[..., 0]


def iso8608_psd(f, speed, gd_n0):
    """Temporal one-sided road PSD [m^2/Hz]: G(f) = Gd(f/V)/V, Gd(n) = Gd(n0)(n/n0)^-2."""
    n = f / speed
    return gd_n0 * (n / N0) ** -2 / speed


def wk_weighting(f, kind="Wk"):
    """|W(f)| of ISO 2631-1:1997 Annex A (band limiting included), written out here.

    Hh: 2nd-order Butterworth high-pass at f1; Hl: low-pass at f2; Ht: the a-v transition
    (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2); Hs: the upward step
    (1 + s/(Q5 w5) + s^2/w5^2) / (1 + s/(Q6 w6) + s^2/w6^2) (w5/w6)^2 (Wk only).
    """
    s = 2j * np.pi * f
    f1, f2 = 0.4, 100.0
    if kind == "Wk":
        f3, f4, q4, f5, q5, f6, q6 = 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91
    else:                                  # We, rotational (pitch) weighting
        f3, f4, q4 = 1.0, 1.0, 0.63
    w1, w2, w3, w4 = (2 * np.pi * x for x in (f1, f2, f3, f4))
    q = 1 / math.sqrt(2)
    hh = s**2 / (s**2 + s * w1 / q + w1**2)
    hl = w2**2 / (s**2 + s * w2 / q + w2**2)
    ht = (1 + s / w3) / (1 + s / (q4 * w4) + (s / w4) ** 2)
    h = hh * hl * ht
    if kind == "Wk":
        w5, w6 = 2 * np.pi * f5, 2 * np.pi * f6
        h = h * (1 + s / (q5 * w5) + (s / w5) ** 2) / (1 + s / (q6 * w6) + (s / w6) ** 2) \
            * (w5 / w6) ** 2
    return np.abs(h)


# A grid for the RMS integrals: log-spaced from far below to far above every mode and
# filter corner.  On it the trapezoid rule in ln f has a relative error ~ (d ln f)^2 / 12
# times the integrand's curvature; 40 000 points over 9 decades give d ln f = 5e-4, far
# below the tolerances used (the tails outside 1e-4..1e5 Hz carry < 1e-5 of each integral
# for outputs that vanish at least like f at 0 and fall at least like 1/f^0.5 beyond).
FGRID = np.logspace(-4, 5, 40_001)


def rms_from_psd(f, psd):
    return math.sqrt(np.trapezoid(psd * f, np.log(f)))


def test_weighting_reference_matches_iso2631_table():
    # ISO 2631-1:1997 Table 3, Wk (x1000) at the one-third-octave centres: our own filter
    # must reproduce the published table to its printing precision (3 digits) plus the
    # table's rounding of the band centres (nominal 1.25 Hz vs 10^0.1): 2 %.
    table = {0.5: 418, 1.0: 482, 2.0: 531, 4.0: 967, 8.0: 1036, 16.0: 768, 31.5: 405,
             63.0: 186}
    f = np.array(list(table))
    assert np.allclose(wk_weighting(f), np.array(list(table.values())) / 1000, rtol=0.02)


# ------------------------------------------------- 1. a light body on a heavy, stiff wheel

# A 42 kg body on a 61 kg wheel: the suspension damper (3000 N s/m) is far above critical
# for the body (2 sqrt(k_s m_s) = 1230 N s/m), so the bounce is overdamped; the tyre is
# stiff (900 kN/m) and damped.  Nothing like the built-in quarter cars.
QC_GRAPH = '''
name = "qc_odd"
ground = "Q"
nodes = ["S", "U", "P"]
body = "M_s"
edges = [
  {name = "N", type = "motion_driver", tail = "Q", head = "P", input = "road"},
  {name = "M_s", type = "mass", tail = "Q", head = "S", m = "m_s", coordinate = "z_s"},
  {name = "M_u", type = "mass", tail = "Q", head = "U", m = "m_u", coordinate = "z_u"},
  {name="K_s", type="spring_damper", tail="U", head="S", k="k_s", c="c_s", preload="F_s"},
  {name = "K_t", type = "tire", tail = "P", head = "U", k = "k_t", c = "c_t", preload = "F_t"},
  {name = "W_s", type = "force_driver", tail = "Q", head = "S", value = "-m_s*g"},
  {name = "W_u", type = "force_driver", tail = "Q", head = "U", value = "-m_u*g"},
]
[sets.light]
m_s = 42.0
m_u = 61.0
k_s = 9000.0
c_s = 3000.0
k_t = 900000.0
c_t = 150.0

[outputs.travel]
expr = "z_s - z_u"
unit = "m"
description = "suspension extension"
'''
QC = dict(m_s=42.0, m_u=61.0, k_s=9000.0, c_s=3000.0, k_t=900000.0, c_t=150.0)


def quarter_car_matrices(v):
    """Lagrangian of the quarter car: T = (m_s z_s'^2 + m_u z_u'^2)/2,
    V = k_s (z_s - z_u)^2/2 + k_t (z_u - r)^2/2, D = c_s (z_s' - z_u')^2/2 + c_t (z_u' - r')^2/2.
    Returns M, C, K and the road's force maps (k_t, c_t on z_u)."""
    M = np.diag([v["m_s"], v["m_u"]])
    K = np.array([[v["k_s"], -v["k_s"]], [-v["k_s"], v["k_s"] + v["k_t"]]])
    C = np.array([[v["c_s"], -v["c_s"]], [-v["c_s"], v["c_s"] + v["c_t"]]])
    return M, C, K, np.array([0.0, v["k_t"]]), np.array([0.0, v["c_t"]])


@pytest.fixture(scope="module")
def qc_model(tmp_path_factory):
    path = tmp_path_factory.mktemp("heldout") / "qc_odd.toml"
    path.write_text(QC_GRAPH, encoding="utf-8")
    return path, load_model(path)


def check_modes(result, M, C, K):
    """motovert's modes against our eig(K, M) and eig of our state matrix.

    Every eigenvalue of motovert's modes must be one of ours (and all of ours used), each
    complex mode's natural frequency |lambda|/2pi and damping ratio -Re/|lambda| follow from
    it, an overdamped mode's pair of real roots gives sqrt(l1 l2) and -(l1+l2)/(2 sqrt(l1 l2))
    (the roots of s^2 + 2 zeta w s + w^2).  Tolerance 1e-7 relative: two eigen-solvers on
    matrices with condition numbers < 1e6 agree to ~1e-10; 1e-7 leaves margin.
    """
    ours = np.linalg.eigvals(state_matrix(M, C, K))
    theirs = np.concatenate([np.atleast_1d(m.eigenvalues) for m in result.modes])
    assert len(theirs) == len(ours)
    for lam in theirs:
        assert np.min(np.abs(ours - lam)) < 1e-7 * abs(lam)
    assert np.allclose(sorted(m.undamped_frequency_hz for m in result.modes),
                       undamped_hz(M, K), rtol=1e-7)
    for mode in result.modes:
        lam = np.atleast_1d(mode.eigenvalues)
        if mode.overdamped:
            l1, l2 = np.sort(lam.real)[:2]
            wn = math.sqrt(l1 * l2)
            zeta = -(l1 + l2) / (2 * wn)
        else:
            lam = lam[np.argmax(lam.imag)]
            wn, zeta = abs(lam), -lam.real / abs(lam)
        assert mode.natural_frequency_hz == pytest.approx(wn / (2 * np.pi), rel=1e-7)
        assert mode.damping_ratio == pytest.approx(zeta, rel=1e-7)


def test_quarter_car_file_matrices_modes_and_statics(qc_model):
    path, model = qc_model
    M, C, K, _, _ = quarter_car_matrices(QC)
    num = model.numeric("light")
    # Exact arithmetic on small integers: 1e-12 relative is round-off only.
    assert np.allclose(num.M, M, rtol=1e-12) and np.allclose(num.K, K, rtol=1e-12)
    assert np.allclose(num.C, C, rtol=1e-12)
    result = modal_analysis(model, "light")
    check_modes(result, M, C, K)
    assert [m.overdamped for m in result.modes] == [True, False]
    # Statics by hand: the suspension carries the body, the tyre both masses.
    statics = model.static_loads("light")
    assert statics["forces"]["K_s"] == pytest.approx(QC["m_s"] * G, rel=1e-12)
    assert statics["forces"]["K_t"] == pytest.approx((QC["m_s"] + QC["m_u"]) * G, rel=1e-12)
    assert statics["sag"]["K_s"] == pytest.approx(QC["m_s"] * G / QC["k_s"], rel=1e-12)
    assert statics["sag"]["K_t"] == pytest.approx((QC["m_s"] + QC["m_u"]) * G / QC["k_t"],
                                                  rel=1e-12)


def test_quarter_car_file_cli_modes_json(qc_model, capsys):
    path, _ = qc_model
    assert main(["modes", "--model", str(path), "--json"]) == 0
    modes = json.loads(capsys.readouterr().out)["modes"]
    M, C, K, _, _ = quarter_car_matrices(QC)
    # JSON prints floats with repr: the same 1e-7 as the API check.
    assert np.allclose(sorted(m["undamped_frequency_hz"] for m in modes), undamped_hz(M, K),
                       rtol=1e-7)


def quarter_car_response(v, f):
    """Complex z_s, z_u per unit road height: the road enters as (k_t + j w c_t) on z_u."""
    M, C, K, er, ev = quarter_car_matrices(v)
    w = 2 * np.pi * f
    Z = complex_solve(M, C, K, er[None] + 1j * w[:, None] * ev[None], w)
    zs, zu = Z[:, 0], Z[:, 1]
    return {"z_s": zs, "acc_s": -(w**2) * zs, "travel": zs - zu,
            "tire_force": (v["k_t"] + 1j * w * v["c_t"]) * (1 - zu)}


def test_quarter_car_file_frequency_response(qc_model):
    _, model = qc_model
    f = np.logspace(-1, 2.5, 300)
    ours = quarter_car_response(QC, f)
    fr = frequency_response(model, "light", freq_hz=f, inputs=["road"],
                            outputs=list(ours))
    for name, h in ours.items():
        # Complex values (gain and phase): 1e-9 relative, round-off of a 2x2 solve.
        assert np.allclose(fr.get(name, "road"), h, rtol=1e-9, atol=0), name


def test_quarter_car_file_cli_bode_json(qc_model, capsys):
    path, _ = qc_model
    assert main(["bode", "--model", str(path), "--outputs", "acc_s", "tire_force",
                 "--fmin", "0.5", "--fmax", "80", "--points", "40", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    f = np.array(data["freq_hz"])
    ours = quarter_car_response(QC, f)
    for name in ("acc_s", "tire_force"):
        assert np.allclose(data["magnitude"][name]["road"], np.abs(ours[name]), rtol=1e-9)
        phase = np.array(data["phase_deg"][name]["road"])
        # Phases may be unwrapped: compare modulo 360 degrees.
        diff = (phase - np.degrees(np.angle(ours[name])) + 180) % 360 - 180
        assert np.allclose(diff, 0, atol=1e-6)


def test_quarter_car_file_ride_on_iso_road(qc_model):
    _, model = qc_model
    V, gd = 17.0, 3.7e-5                   # a speed and a roughness of no class
    H = quarter_car_response(QC, FGRID)
    road = iso8608_psd(FGRID, V, gd)
    ride = ride_response(model, "light", gd_n0=gd, speed=V, outputs=["acc_s", "travel"])
    # motovert integrates 0.05-500 Hz on a grid with power-law tails added; ours is over
    # 1e-4-1e6 Hz.  Both outputs converge at both ends (acc_s ~ f^2 at 0, ~ 1/f beyond
    # the wheel hop through the tyre damper); the tail beyond 500 Hz holds < 1e-3 of the
    # variance, and a 0.5 % tolerance covers any reasonable tail model.  (The tyre force
    # is left out here: with tyre damping it follows c_t r' at high frequency, whose RMS
    # on an ISO road diverges; see the report.)
    for name in ("acc_s", "travel"):
        ours = rms_from_psd(FGRID, np.abs(H[name])**2 * road)
        assert ride.rms[name] == pytest.approx(ours, rel=5e-3), name
    a_w = rms_from_psd(FGRID, (wk_weighting(FGRID) * np.abs(H["acc_s"]))**2 * road)
    assert ride.weighted_acc_wk == pytest.approx(a_w, rel=5e-3)


def test_damped_tyre_force_has_no_finite_rms(qc_model):
    """With tyre damping the tyre force tends to c_t r' at high frequency: |H|^2 G(f) tends
    to the constant c_t^2 (2 pi)^2 Gd(n0) n0^2 V, so its RMS on an ISO road diverges.  Here
    the crossover k_t/c_t = 955 Hz lies above the 500 Hz band, where the slope of the
    integrand still looks convergent (-1.57): motovert used to extrapolate that slope into a
    finite tail (1364 N, not flagged).  It must flag the output and report the band only,
    in ride_response and in ride_batch alike."""
    from motovert.analysis.ride_batch import ride_batch

    _, model = qc_model
    V, gd = 17.0, 3.7e-5
    band = (FGRID >= 0.05) & (FGRID <= 500.0)
    H = quarter_car_response(QC, FGRID[band])
    ours = rms_from_psd(FGRID[band], np.abs(H["tire_force"])**2
                        * iso8608_psd(FGRID[band], V, gd))
    ride = ride_response(model, "light", gd_n0=gd, speed=V, outputs=["acc_s", "tire_force"])
    assert "tire_force" in ride.band_limited and "acc_s" not in ride.band_limited
    # the band's quadrature alone: 0.2 % (motovert's grid is 1000 points per decade)
    assert ride.rms["tire_force"] == pytest.approx(ours, rel=2e-3)
    assert ride.tire_load_ratio["wheel"] == pytest.approx(
        ours / ((QC["m_s"] + QC["m_u"]) * G), rel=2e-3)
    batch = ride_batch(model, "light", samples={"c_t": [QC["c_t"]]}, gd_n0=gd, speeds=[V],
                       outputs=["acc_s", "tire_force"])
    assert batch.rms["tire_force"].ravel()[0] == pytest.approx(ride.rms["tire_force"],
                                                               rel=1e-9)


# ------------------------------------- 2. two-wheel vehicles with a delayed rear wheel

# A motorcycle set unlike `sport` and `paper`: a long rear (b > a), a light front wheel,
# a soft fork, a hard rear, unequal tyres, and tyre damping at the rear only.
BIKE = dict(m_s=310.0, I_y=92.0, m_uf=11.0, m_ur=27.0, a=0.58, b=0.91, k_sf=14500.0,
            k_sr=41000.0, c_sf=650.0, c_sr=3900.0, k_tf=120000.0, k_tr=260000.0, c_tf=0.0,
            c_tr=210.0)
# A half car with a long front (a > b), a stiff rear and light damping.
HALF = dict(m_s=1450.0, I_y=2350.0, a=1.62, b=1.08, k_f=36000.0, k_r=52000.0, c_f=1900.0,
            c_r=1300.0)


def params_file(tmp_path_factory, model, name, values):
    path = tmp_path_factory.mktemp("heldout") / f"{name}.toml"
    body = "\n".join(f"{k} = {v!r}" for k, v in values.items())
    path.write_text(f'model = "{model}"\nname = "{name}"\n{body}\n', encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def bike_file(tmp_path_factory):
    return params_file(tmp_path_factory, "motorcycle", "odd_bike", BIKE)


@pytest.fixture(scope="module")
def half_file(tmp_path_factory):
    return params_file(tmp_path_factory, "half_car", "odd_half", HALF)


def bike_matrices(v):
    """Lagrangian of the 4-DOF bike, q = (z_s, theta, z_uf, z_ur), small pitch:
    V = k_sf (z_s + a th - z_uf)^2/2 + k_sr (z_s - b th - z_ur)^2/2
        + k_tf (z_uf - r_f)^2/2 + k_tr (z_ur - r_r)^2/2, D alike with the c's.
    K = sum k d d^T over the deflection gradients d; road maps k_t, c_t on the wheels."""
    a, b = v["a"], v["b"]
    grads = [np.array([1, a, -1, 0.0]), np.array([1, -b, 0, -1.0]),
             np.array([0, 0, 1, 0.0]), np.array([0, 0, 0, 1.0])]
    ks = [v["k_sf"], v["k_sr"], v["k_tf"], v["k_tr"]]
    cs = [v["c_sf"], v["c_sr"], v["c_tf"], v["c_tr"]]
    K = sum(k * np.outer(d, d) for k, d in zip(ks, grads, strict=True))
    C = sum(c * np.outer(d, d) for c, d in zip(cs, grads, strict=True))
    M = np.diag([v["m_s"], v["I_y"], v["m_uf"], v["m_ur"]])
    Er = np.array([[0, 0], [0, 0], [v["k_tf"], 0], [0, v["k_tr"]]])
    Ev = np.array([[0, 0], [0, 0], [v["c_tf"], 0], [0, v["c_tr"]]])
    return M, C, K, Er, Ev


def half_matrices(v):
    """Bounce-pitch body straight on its ride rates: V = k_f (z_s + a th - r_f)^2/2
    + k_r (z_s - b th - r_r)^2/2, D alike."""
    a, b = v["a"], v["b"]
    df, dr = np.array([1, a]), np.array([1, -b])
    K = v["k_f"] * np.outer(df, df) + v["k_r"] * np.outer(dr, dr)
    C = v["c_f"] * np.outer(df, df) + v["c_r"] * np.outer(dr, dr)
    M = np.diag([v["m_s"], v["I_y"]])
    Er = np.column_stack([v["k_f"] * df, v["k_r"] * dr])
    Ev = np.column_stack([v["c_f"] * df, v["c_r"] * dr])
    return M, C, K, Er, Ev


def bike_response(v, f, speed):
    """Single-road responses: the rear input is the front one delayed by (a + b)/V."""
    M, C, K, Er, Ev = bike_matrices(v)
    w = 2 * np.pi * f
    delay = np.exp(-1j * w * (v["a"] + v["b"]) / speed)
    Z = complex_solve(M, C, K, (Er[None, :, 0] + 1j * w[:, None] * Ev[None, :, 0])
                      + (Er[None, :, 1] + 1j * w[:, None] * Ev[None, :, 1]) * delay[:, None], w)
    zs, th, zuf, zur = Z.T
    return {"acc_s": -(w**2) * zs, "theta": th, "acc_theta": -(w**2) * th,
            "travel_front": zs + v["a"] * th - zuf, "travel_rear": zs - v["b"] * th - zur,
            "tire_force_front": v["k_tf"] * (1 - zuf),
            "tire_force_rear": (v["k_tr"] + 1j * w * v["c_tr"]) * (delay - zur)}


def half_response(v, f, speed):
    M, C, K, Er, Ev = half_matrices(v)
    w = 2 * np.pi * f
    delay = np.exp(-1j * w * (v["a"] + v["b"]) / speed)
    F = (Er[None, :, 0] + 1j * w[:, None] * Ev[None, :, 0]) \
        + (Er[None, :, 1] + 1j * w[:, None] * Ev[None, :, 1]) * delay[:, None]
    zs, th = complex_solve(M, C, K, F, w).T
    return {"acc_s": -(w**2) * zs, "theta": th, "acc_theta": -(w**2) * th,
            "travel_front": zs + v["a"] * th - 1, "travel_rear": zs - v["b"] * th - delay}


@pytest.mark.parametrize("model, values, matrices", [
    ("motorcycle", BIKE, bike_matrices), ("half_car", HALF, half_matrices)])
def test_two_axle_modes_and_matrices(model, values, matrices, bike_file, half_file):
    path = bike_file if model == "motorcycle" else half_file
    M, C, K, Er, Ev = matrices(values)
    num = get_model(model).numeric(str(path))
    for ours, theirs in ((M, num.M), (C, num.C), (K, num.K), (Er, num.E_road),
                         (Ev, num.E_road_vel)):
        # sums of products of the given decimals: round-off only
        assert np.allclose(theirs, ours, rtol=1e-12, atol=1e-9 * np.abs(ours).max())
    check_modes(modal_analysis(model, str(path)), M, C, K)


def test_two_axle_statics(bike_file, half_file):
    v = BIKE
    wb = v["a"] + v["b"]
    # Moments about each axle: the body's weight splits b : a; the wheels add their own.
    ours = {"K4": v["m_s"] * G * v["b"] / wb, "K3": v["m_s"] * G * v["a"] / wb}
    ours.update(K1=ours["K4"] + v["m_uf"] * G, K2=ours["K3"] + v["m_ur"] * G)
    statics = get_model("motorcycle").static_loads(str(bike_file))
    for edge, force in ours.items():
        assert statics["forces"][edge] == pytest.approx(force, rel=1e-12)
    sag = {"K4": ours["K4"] / v["k_sf"], "K3": ours["K3"] / v["k_sr"],
           "K1": ours["K1"] / v["k_tf"], "K2": ours["K2"] / v["k_tr"]}
    for edge, s in sag.items():
        assert statics["sag"][edge] == pytest.approx(s, rel=1e-12)
    h = HALF
    half = get_model("half_car").static_loads(str(half_file))["forces"]
    assert half["K_f"] == pytest.approx(h["m_s"] * G * h["b"] / (h["a"] + h["b"]), rel=1e-12)
    assert half["K_r"] == pytest.approx(h["m_s"] * G * h["a"] / (h["a"] + h["b"]), rel=1e-12)


def test_bike_single_road_frequency_response(bike_file):
    V = 13.0
    f = np.logspace(-1, 2, 400)
    ours = bike_response(BIKE, f, V)
    fr = frequency_response("motorcycle", str(bike_file), freq_hz=f, inputs=["road"],
                            speed=V, outputs=list(ours))
    for name, h in ours.items():
        # complex values, exact delay: 1e-9 relative (a 4x4 solve's round-off, with
        # atol for the pitch's exact zeros of the front+rear sum)
        assert np.allclose(fr.get(name, "road"), h, rtol=1e-9,
                           atol=1e-12 * np.abs(h).max()), name


def test_half_car_cli_bode_with_speed(half_file, capsys):
    V = 9.0
    assert main(["bode", "--model", "half_car", "--params", str(half_file), "--speed",
                 str(V), "--outputs", "acc_s", "theta", "travel_rear", "--fmin", "0.2",
                 "--fmax", "30", "--points", "60", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["wheelbase_delay_s"] == pytest.approx((HALF["a"] + HALF["b"]) / V, rel=1e-12)
    ours = half_response(HALF, np.array(data["freq_hz"]), V)
    for name in ("acc_s", "theta", "travel_rear"):
        assert np.allclose(data["magnitude"][name]["road"], np.abs(ours[name]), rtol=1e-9,
                           atol=1e-12 * np.abs(ours[name]).max()), name


# The delayed rear wheel makes the PSD ripple with period V/(a+b) in f (1.5-20 Hz here):
# this grid keeps >= 4 points per ripple up to 3e3 Hz, beyond which every integrand here is
# below 1e-7 of its peak (the accelerations fall like f^-2 above the wheel hops, the tyre
# force without tyre damping like k_t^2 G ~ f^-2: its tail beyond 3e3 Hz is
# k_t^2 Gd n0^2 V / 3e3 ~ 1e-3 of its variance, 0.07 % of its RMS).
DGRID = np.logspace(-3, math.log10(3e3), 40_001)


@pytest.mark.parametrize("road_class, gd, speed", [("D", 1024e-6, 27.0), ("B", 64e-6, 6.0)])
def test_bike_ride_on_iso_road(bike_file, road_class, gd, speed):
    v = BIKE
    H = bike_response(v, DGRID, speed)
    road = iso8608_psd(DGRID, speed, gd)
    outputs = ["acc_s", "acc_theta", "travel_front", "travel_rear", "tire_force_front"]
    ride = ride_response("motorcycle", str(bike_file), road_class=road_class, speed=speed,
                         outputs=outputs)
    assert ride.gd_n0 == pytest.approx(gd, rel=1e-12)   # the class's geometric mean
    # 0.5 %: the grid's quadrature and motovert's tail model (< 1 % of the tyre load's
    # variance lies beyond 500 Hz: 0.25 % of its RMS even if that tail were ignored).
    for name in outputs:
        ours = rms_from_psd(DGRID, np.abs(H[name])**2 * road)
        assert ride.rms[name] == pytest.approx(ours, rel=5e-3), name
    a_wk = rms_from_psd(DGRID, (wk_weighting(DGRID) * np.abs(H["acc_s"]))**2 * road)
    a_we = rms_from_psd(DGRID, (wk_weighting(DGRID, "We") * np.abs(H["acc_theta"]))**2 * road)
    assert ride.weighted_acc_wk == pytest.approx(a_wk, rel=5e-3)
    assert ride.weighted_acc_we == pytest.approx(a_we, rel=5e-3)
    # ISO 2631-1 8.2.3 / Table 1: pitch on the seat counts with k_ry = 0.4 m/rad
    assert ride.weighted_acc_total == pytest.approx(math.hypot(a_wk, 0.4 * a_we), rel=5e-3)
    static_front = v["m_s"] * G * v["b"] / (v["a"] + v["b"]) + v["m_uf"] * G
    sigma = rms_from_psd(DGRID, np.abs(H["tire_force_front"])**2 * road)
    assert ride.tire_load_ratio["front"] == pytest.approx(sigma / static_front, rel=5e-3)
    assert ride.lift_off_probability["front"] == pytest.approx(
        0.5 * math.erfc(static_front / (math.sqrt(2) * sigma)), rel=5e-2)


def test_half_car_ride_cli_json(half_file, capsys):
    V, gd = 31.0, 2.2e-4
    assert main(["ride", "--model", "half_car", "--params", str(half_file), "--gd-n0",
                 str(gd), "--speed", str(V), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    H = half_response(HALF, DGRID, V)
    road = iso8608_psd(DGRID, V, gd)
    for name in ("travel_front", "travel_rear"):
        # the travels converge (the body stands still above its modes: travel -> -r)
        ours = rms_from_psd(DGRID, np.abs(H[name])**2 * road)
        assert data["rms"][name] == pytest.approx(ours, rel=5e-3), name
    # No unsprung masses: the dampers pass the road velocity to the body, whose
    # accelerations then tend to (c/m) s r: |H|^2 G -> constant, no finite RMS.  motovert
    # must say so and report the band 0.05-500 Hz only.
    band = (DGRID >= 0.05) & (DGRID <= 500.0)
    for name in ("acc_s", "acc_theta"):
        assert name in data["band_limited"]
        ours = rms_from_psd(DGRID[band], (np.abs(H[name])**2 * road)[band])
        assert data["rms"][name] == pytest.approx(ours, rel=5e-3), name


# ------------------------------------------ 3. time histories, with a tyre that lifts off

def integrate_piecewise(rhs, x0, breaks, t_out, events=(), rtol=1e-11):
    """solve_ivp from one break (a road kink, a contact change) to the next, so no step
    straddles a discontinuity of the right-hand side's derivative; tight tolerances."""
    t0, x, ts, xs = breaks[0], np.asarray(x0, float), [], []
    for t1 in breaks[1:]:
        while t0 < t1:
            sol = solve_ivp(rhs, (t0, t1), x, method="DOP853", rtol=rtol, atol=rtol * 1e-2,
                            dense_output=True, events=list(events))
            last = sol.t[-1] + (1e-12 if sol.t[-1] == breaks[-1] else 0.0)
            inside = t_out[(t_out >= t0) & (t_out <= last)]
            ts.append(inside)
            xs.append(sol.sol(inside).T if inside.size else np.zeros((0, len(x))))
            t0, x = sol.t[-1], sol.y[:, -1]
            if sol.status == 1:           # a contact event: restart just past it
                t0 = np.nextafter(t0, np.inf)
    t, idx = np.unique(np.concatenate(ts), return_index=True)
    return t, np.concatenate(xs)[idx]


# A heavy-wheeled quarter car (built-in model, changed set) thrown off a tall short bump.
QC_LIFT = dict(m_s=165.0, m_u=48.0, k_s=31000.0, c_s=900.0, k_t=140000.0, c_t=0.0)


def quarter_car_unilateral(v, bump, speed):
    """Deviations from the static equilibrium; the total tyre force
    F_t0 + k_t (r - z_u) + c_t (r' - z_u') is clipped at 0 (the tyre cannot pull, its
    damper neither), F_t0 = (m_s + m_u) g."""
    F0 = (v["m_s"] + v["m_u"]) * G

    def total(t, x):
        r, rd = float(bump.height(speed * t)), speed * float(bump.slope(speed * t))
        return F0 + v["k_t"] * (r - x[1]) + v["c_t"] * (rd - x[3])

    def tyre(t, x):
        return max(total(t, x), 0.0) - F0

    def rhs(t, x):
        zs, zu, vs, vu = x
        fs = v["k_s"] * (zs - zu) + v["c_s"] * (vs - vu)
        return [vs, vu, -fs / v["m_s"], (fs + tyre(t, x)) / v["m_u"]]

    return rhs, tyre, total


@pytest.mark.parametrize("c_t", [0.0, 400.0])
def test_quarter_car_bump_with_lift_off(tmp_path_factory, c_t):
    v, V, T = dict(QC_LIFT, c_t=c_t), 14.0, 0.8
    path = params_file(tmp_path_factory, "quarter_car", "jumpy", v)
    bump = CosineBump(0.09, length=0.35, x0=0.7)
    rhs, tyre, contact = quarter_car_unilateral(v, bump, V)
    t_out = np.arange(0.0, T + 1e-12, 1e-3)
    breaks = [0.0, 0.7 / V, (0.7 + 0.35) / V, T]
    t, x = integrate_piecewise(rhs, [0, 0, 0, 0], breaks, t_out, events=[contact])
    ours_tyre = np.array([tyre(ti, xi) for ti, xi in zip(t, x, strict=True)])
    F0 = (v["m_s"] + v["m_u"]) * G
    assert ours_tyre.min() == pytest.approx(-F0)             # the wheel really flies
    ours = {"z_s": x[:, 0], "z_u": x[:, 1], "travel": x[:, 0] - x[:, 1],
            "tire_force": ours_tyre}
    # Two integrators of the same equations: at motovert's default tolerances (rtol 1e-6)
    # the global error through the flight and the landing reaches ~4e-5 of each signal's
    # range (measured: 2.3e-6 m on z_s); tightened to rtol 1e-9 it falls to ~5e-8, which
    # shows the equations are the same, not merely close (clipping only the spring part
    # of a damped tyre would differ by 7 % of the wheel's range).
    runs = [({"rtol": 1e-9, "atol": 1e-12}, 1e-6)] + ([({}, 1e-4)] if c_t == 0 else [])
    for options, tol in runs:
        res = simulate("quarter_car", str(path), road=bump, speed=V, duration=T,
                       dt=1e-3, nonlinear=True, **options)
        assert np.allclose(res.t, t, atol=1e-12)
        for name, ref in ours.items():
            assert np.max(np.abs(res[name] - ref)) < tol * np.ptp(ref), (name, options)
    # The flight: where the clipped force is zero, from our solution's events.
    off = np.flatnonzero(ours_tyre <= -F0 + 1e-9)
    assert len(res.lift_off) == 1
    flight = res.lift_off[0]
    # our output grid is 1 ms: the true start and end lie within one step of the first and
    # last zero-load samples
    assert t[off[0]] - 1e-3 <= flight["start"] <= t[off[0]] + 1e-9
    assert t[off[-1]] - 1e-9 <= flight["end"] <= t[off[-1]] + 1e-3
    assert flight["landed"]


# -------------------------------------------- 4. a three-mass chain: seat, body, wheel

# The seat and the suspension are separate spring and damper edges here (not one
# spring_damper), the rider is heavy against the body, the tyre undamped.
CHAIN_GRAPH = '''
name = "seat_chain"
ground = "Q"
nodes = ["R", "B", "W", "P"]
body = "M_b"
edges = [
  {name = "N", type = "motion_driver", tail = "Q", head = "P", input = "road"},
  {name = "M_r", type = "mass", tail = "Q", head = "R", m = "m_r", coordinate = "z_r"},
  {name = "M_b", type = "mass", tail = "Q", head = "B", m = "m_b", coordinate = "z_b"},
  {name = "M_w", type = "mass", tail = "Q", head = "W", m = "m_w", coordinate = "z_w"},
  {name = "K_c", type = "spring", tail = "B", head = "R", k = "k_c", preload = "F_c"},
  {name = "C_c", type = "damper", tail = "B", head = "R", c = "c_c"},
  {name = "K_s", type = "spring", tail = "W", head = "B", k = "k_s", preload = "F_s"},
  {name = "C_s", type = "damper", tail = "W", head = "B", c = "c_s"},
  {name = "K_t", type = "tire", tail = "P", head = "W", k = "k_t", preload = "F_t"},
  {name = "G_r", type = "force_driver", tail = "Q", head = "R", value = "-m_r*g"},
  {name = "G_b", type = "force_driver", tail = "Q", head = "B", value = "-m_b*g"},
  {name = "G_w", type = "force_driver", tail = "Q", head = "W", value = "-m_w*g"},
]
coordinate_order = ["z_r", "z_b", "z_w"]

[sets.heavy_rider]
m_r = 105.0
m_b = 88.0
m_w = 31.0
k_c = 52000.0
c_c = 700.0
k_s = 27000.0
c_s = 2300.0
k_t = 215000.0

[outputs.acc_r]
expr = "z_r_ddot"
unit = "m/s^2"
description = "rider vertical acceleration"
'''
CHAIN = dict(m_r=105.0, m_b=88.0, m_w=31.0, k_c=52000.0, c_c=700.0, k_s=27000.0, c_s=2300.0,
             k_t=215000.0)


@pytest.fixture(scope="module")
def chain_model(tmp_path_factory):
    path = tmp_path_factory.mktemp("heldout") / "seat_chain.toml"
    path.write_text(CHAIN_GRAPH, encoding="utf-8")
    return path, load_model(path)


def chain_matrices(v):
    """q = (z_r, z_b, z_w): V = k_c (z_r - z_b)^2/2 + k_s (z_b - z_w)^2/2 + k_t (z_w - r)^2/2,
    D = c_c (z_r' - z_b')^2/2 + c_s (z_b' - z_w')^2/2."""
    M = np.diag([v["m_r"], v["m_b"], v["m_w"]])
    K = np.array([[v["k_c"], -v["k_c"], 0], [-v["k_c"], v["k_c"] + v["k_s"], -v["k_s"]],
                  [0, -v["k_s"], v["k_s"] + v["k_t"]]])
    C = np.array([[v["c_c"], -v["c_c"], 0], [-v["c_c"], v["c_c"] + v["c_s"], -v["c_s"]],
                  [0, -v["c_s"], v["c_s"]]])
    return M, C, K, np.array([0, 0, v["k_t"]])


def test_chain_modes_statics_and_response(chain_model):
    _, model = chain_model
    v = CHAIN
    M, C, K, er = chain_matrices(v)
    assert model.coordinates == ["z_r", "z_b", "z_w"]
    num = model.numeric("heavy_rider")
    assert np.allclose(num.K, K, rtol=1e-12) and np.allclose(num.C, C, rtol=1e-12)
    check_modes(modal_analysis(model, "heavy_rider"), M, C, K)
    # Statics: each spring carries everything above it.
    forces = model.static_loads("heavy_rider")["forces"]
    assert forces["K_c"] == pytest.approx(v["m_r"] * G, rel=1e-12)
    assert forces["K_s"] == pytest.approx((v["m_r"] + v["m_b"]) * G, rel=1e-12)
    assert forces["K_t"] == pytest.approx((v["m_r"] + v["m_b"] + v["m_w"]) * G, rel=1e-12)
    assert abs(forces["C_c"]) < 1e-9 and abs(forces["C_s"]) < 1e-9   # dampers: no preload
    f = np.logspace(-1, 2, 200)
    w = 2 * np.pi * f
    Z = complex_solve(M, C, K, np.broadcast_to(er, (f.size, 3)).astype(complex), w)
    fr = frequency_response(model, "heavy_rider", freq_hz=f, inputs=["road"],
                            outputs=["acc_r", "acc_s", "tire_force"])
    assert np.allclose(fr.get("acc_r", "road"), -(w**2) * Z[:, 0], rtol=1e-9)
    assert np.allclose(fr.get("acc_s", "road"), -(w**2) * Z[:, 1], rtol=1e-9)
    assert np.allclose(fr.get("tire_force", "road"), v["k_t"] * (1 - Z[:, 2]), rtol=1e-9)


def test_chain_ride_at_the_rider(chain_model, capsys):
    path, _ = chain_model
    v, V = CHAIN, 22.0
    M, C, K, er = chain_matrices(v)
    w = 2 * np.pi * FGRID
    Z = complex_solve(M, C, K, np.broadcast_to(er, (FGRID.size, 3)).astype(complex), w)
    road = iso8608_psd(FGRID, V, 4096e-6)                 # class E, its geometric mean
    assert main(["ride", "--model", str(path), "--road-class", "E", "--speed", str(V),
                 "--comfort-output", "acc_r", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    acc_r = np.abs(w**2 * Z[:, 0])**2 * road
    tyre = np.abs(v["k_t"] * (1 - Z[:, 2]))**2 * road
    # 0.5 %: quadrature and tails, as for the quarter car (every output converges here)
    assert data["rms"]["acc_r"] == pytest.approx(rms_from_psd(FGRID, acc_r), rel=5e-3)
    assert data["rms"]["tire_force"] == pytest.approx(rms_from_psd(FGRID, tyre), rel=5e-3)
    a_w = rms_from_psd(FGRID, wk_weighting(FGRID)**2 * acc_r)
    assert data["weighted_acc_wk"] == pytest.approx(a_w, rel=5e-3)
    # ISO 2631-1 6.3.2: the estimated VDV 1.4 a_w T^(1/4), T the exposure (3600 s)
    assert data["vdv_estimated"] == pytest.approx(1.4 * a_w * 3600.0**0.25, rel=5e-3)
    static = (v["m_r"] + v["m_b"] + v["m_w"]) * G
    ratio = next(iter(data["tire_load_ratio"].values()))
    assert ratio == pytest.approx(rms_from_psd(FGRID, tyre) / static, rel=5e-3)


def test_chain_step_linear_and_unilateral(chain_model):
    """A smoothed 6 cm step up at 12 m/s: linear, then with the unilateral tyre (a
    bilateral tyre would pull; the wheel is thrown up and flies)."""
    path, model = chain_model
    v, V, T = CHAIN, 12.0, 0.45
    M, C, K, er = chain_matrices(v)
    step = Step(0.06, x0=0.3, rise_length=0.08)
    road = lambda x: float(step.height(x))                           # noqa: E731
    F0 = (v["m_r"] + v["m_b"] + v["m_w"]) * G
    Minv = np.linalg.inv(M)
    for unilateral in (False, True):
        def rhs(t, x, unilateral=unilateral):
            q, qd = x[:3], x[3:]
            tyre = v["k_t"] * (road(V * t) - q[2])
            if unilateral:
                tyre = max(F0 + tyre, 0.0) - F0
            # the tyre's linear part k_t (r - z_w) is inside K q and er r: remove it
            f = -(K @ q) - C @ qd + er * road(V * t) + np.array([0, 0, 1.0]) * (
                tyre - v["k_t"] * (road(V * t) - q[2]))
            return np.concatenate([qd, Minv @ f])

        contact = lambda t, x: F0 + v["k_t"] * (road(V * t) - x[2])   # noqa: E731
        # linear: motovert samples the road at dt and holds it linearly in between (an
        # exact discretisation otherwise), an error ~ dt^2 on a 6.7 ms rise: measured
        # 3.3e-4 of the wheel's range at 1 ms, 3.4e-6 at 0.1 ms; at 0.2 ms we allow 5e-5.
        # nonlinear at rtol 1e-9: the integrators agree to 1e-6 of each range.
        dt, tol, options = ((1e-3, 1e-6, {"rtol": 1e-9, "atol": 1e-12}) if unilateral
                            else (2e-4, 5e-5, {}))
        res = simulate(model, "heavy_rider", road=step, speed=V, duration=T, dt=dt,
                       nonlinear=unilateral, **options)
        t, x = integrate_piecewise(rhs, np.zeros(6), [0.0, 0.3 / V, 0.38 / V, T], res.t,
                                   events=[contact] if unilateral else [])
        assert np.array_equal(t, res.t)
        for name, ref in (("z_r", x[:, 0]), ("z_b", x[:, 1]), ("z_w", x[:, 2])):
            assert np.max(np.abs(res[name] - ref)) < tol * np.ptp(ref), (name, unilateral)
        if unilateral:
            assert res.lift_off and res.lift_off[0]["landed"]


# ------------------------------------ 5. the in-plane motorcycle with a changed geometry

# Every length and mass changed from `sport`: a longer, steeper-raked bike with a higher
# pivot, a shock eye closer to the pivot (a larger motion-ratio lever), heavier wheels.
INPLANE = dict(m_s=262.0, I_y=71.0, x_G=0.655, z_G=0.585, R_r=0.322, R_f=0.308, p=1.482,
               epsilon=math.radians(27.5), m_uf=19.5, k_sf=21500.0, c_sf=1450.0, x_P=0.515,
               z_P=0.452, m_sa=11.0, I_sa=0.42, m_ur=21.0, x_A=0.335, z_A=0.705, d_B=0.215,
               k_sr=96000.0, c_sr=8200.0, k_tf=176000.0, c_tf=60.0, k_tr=207000.0, c_tr=95.0)


def inplane_kinematics(v):
    """Our own side-view kinematics in minimal coordinates x = (z, th, s, be): frame heave
    and pitch about its CG (its forward position held), fork extension s down the
    frame-fixed axis d = (sin eps, -cos eps) through the axle, swingarm rotation be
    relative to the frame about the pivot.  Returns the symbols, the point masses
    ``[(m, position)]``, the element extensions from the static pose (fork along its axis,
    shock eye to eye, the tyres' axle heights) and the weights' potential."""
    import sympy as sp

    z, th, s, be = xs = sp.symbols("z th s be")
    c_, s_ = sp.cos, sp.sin

    def rot(a, r):
        return sp.Matrix([c_(a) * r[0] - s_(a) * r[1], s_(a) * r[0] + c_(a) * r[1]])

    G0 = sp.Matrix([v["x_G"], v["z_G"]])
    cg = G0 + sp.Matrix([0, z])

    def frame_point(x0, z0):
        return cg + rot(th, sp.Matrix([x0, z0]) - G0)

    eps = v["epsilon"]
    d = sp.Matrix([math.sin(eps), -math.cos(eps)])
    axle_f = cg + rot(th, sp.Matrix([v["p"], v["R_f"]]) - G0 + s * d)
    pivot = frame_point(v["x_P"], v["z_P"])
    arm = sp.Matrix([-v["x_P"], v["R_r"] - v["z_P"]])        # pivot -> rear axle, static
    axle_r = pivot + rot(th + be, arm)
    arm_cg = pivot + rot(th + be, arm / 2)
    eye_b = pivot + rot(th + be, arm * (v["d_B"] / math.hypot(*arm)))
    eye_a = frame_point(v["x_A"], v["z_A"])
    shock = sp.sqrt(((eye_a - eye_b).T * (eye_a - eye_b))[0])
    shock0 = float(shock.subs({x: 0 for x in xs}))
    ext = [s, shock - shock0, axle_f[1] - v["R_f"], axle_r[1] - v["R_r"]]
    points = [(v["m_s"], cg), (v["m_uf"], axle_f), (v["m_sa"], arm_cg), (v["m_ur"], axle_r)]
    weights = G * sum(m * point[1] for m, point in points)
    return xs, points, ext, weights


@functools.cache
def inplane_equations():
    """Our exact (nonlinear) equations of INPLANE's bike in x = (z, th, s, be), derived once
    with sympy and lambdified: M(x) x'' = Q(x, x') + (tyre forces), with every position's
    Jacobian J and its convective term J' x' = d(J x')/dx x', the fork and shock forces
    F0 - k e - c e' along their extensions, the weights and both rotational inertias.  The
    preloads F0 are arguments; the tyres are left to the caller (vertical, at the axles).
    Returns (x, x', F_fork, F_shock) -> (M, Q, axle heights above static, their
    gradients, the fork's and the shock's extension gradients)."""
    import sympy as sp

    v = INPLANE
    xs, points, ext, weights = inplane_kinematics(v)
    xd = sp.symbols("zd thd sd bed")
    F_fork, F_shock = sp.symbols("F_fork F_shock")
    xdv = sp.Matrix(xd)
    Mx = sp.zeros(4, 4)
    h = sp.zeros(4, 1)
    for m, point in points:
        J = point.jacobian(xs)
        Mx += m * J.T * J
        h += m * J.T * ((J * xdv).jacobian(xs) * xdv)
    spin_th, spin_arm = sp.Matrix([0, 1, 0, 0]), sp.Matrix([0, 1, 0, 1])
    Mx += v["I_y"] * spin_th * spin_th.T + v["I_sa"] * spin_arm * spin_arm.T
    Q = -sp.Matrix([weights]).jacobian(xs).T - h
    grads = []
    for e, k, c, F0 in ((ext[0], v["k_sf"], v["c_sf"], F_fork),
                        (ext[1], v["k_sr"], v["c_sr"], F_shock)):
        grad = sp.Matrix([e]).jacobian(xs)
        Q += (F0 - k * e - c * (grad * xdv)[0]) * grad.T
        grads.append(grad)
    axles = sp.Matrix([ext[2], ext[3]])
    fn = sp.lambdify([xs, xd, F_fork, F_shock],
                     [Mx, Q, axles, axles.jacobian(xs), grads[0], grads[1]], "numpy")

    def numeric(x, xd, F_fork, F_shock):
        return [np.asarray(a, dtype=np.result_type(x, xd, float)).reshape(shape) for a, shape
                in zip(fn(x, xd, F_fork, F_shock), [(4, 4), (4,), (2,), (2, 4), (4,), (4,)],
                       strict=True)]
    return numeric


def inplane_linear(v):
    """Our Lagrangian of a set with INPLANE's geometry, masses, fork and shock, linearised
    about the static pose: the preloads from the statics (at x = 0 the weights' gradient
    balances the four elements' forces along their extensions' gradients), then M = M(0)
    and K, C as the complex-step derivatives (exact to round-off) of the generalised
    forces, tyres included.  Also the map T from (z, th, s, be) to motovert's
    (z_s, theta, z_uf, z_ur) to first order, and the extensions' gradients."""
    eqs = inplane_equations()
    zero = np.zeros(4)
    Mx, Q0, _, gh, gs, gl = eqs(zero, zero, 0.0, 0.0)        # Q0 = -grad(weights)
    Jext = np.vstack([gs, gl, gh])
    F = np.linalg.solve(Jext.T, -Q0)
    kt, ct = np.array([v["k_tf"], v["k_tr"]]), np.array([v["c_tf"], v["c_tr"]])

    def forces(x, xd):
        _, Q, heights, grads, _, _ = eqs(x, xd, F[0], F[1])
        return Q + grads.T @ (F[2:] - kt * heights - ct * (grads @ xd))

    step = 1e-30
    K = -np.column_stack([forces(1j * step * e, zero).imag / step for e in np.eye(4)])
    C = -np.column_stack([forces(zero, 1j * step * e).imag / step for e in np.eye(4)])
    T = np.array([[1, 0, 0, 0], [0, 1, 0, 0.0], gh[0], gh[1]])
    return Mx, C, K, dict(zip(["K4", "K3", "K1", "K2"], F, strict=True)), T, Jext


@functools.cache
def inplane_reference():
    return inplane_linear(INPLANE)


@pytest.fixture(scope="module")
def inplane_file(tmp_path_factory):
    return params_file(tmp_path_factory, "motorcycle_inplane", "raked", INPLANE)


def test_inplane_statics_and_small_oscillations(inplane_file):
    model = get_model("motorcycle_inplane")
    M, C, K, preloads, T, _ = inplane_reference()
    num = model.numeric(str(inplane_file))
    # The preloads: the same four linear equations of the statics solved both ways, 1e-9.
    for edge, force in preloads.items():
        assert float(num.static_forces[edge]) == pytest.approx(force, rel=1e-9), edge
    # The vertical tyre loads sum to the total weight (a check of our own statics too).
    total = G * sum(INPLANE[k] for k in ("m_s", "m_uf", "m_sa", "m_ur"))
    assert preloads["K1"] + preloads["K2"] == pytest.approx(total, rel=1e-12)
    # Our matrices in motovert's coordinates: x = T^-1 q, so M_q = T^-T M T^-1 etc. (the
    # map's second-order terms meet a zero gradient at the equilibrium).  1e-8 relative to
    # each matrix's largest entry: sympy's exact derivatives against motovert's, both in
    # double precision.
    Ti = np.linalg.inv(T)
    for ours, theirs in ((M, num.M), (C, num.C), (K, num.K)):
        ours_q = Ti.T @ ours @ Ti
        assert np.allclose(theirs, ours_q, rtol=0, atol=1e-8 * np.abs(ours_q).max())
    # Coordinate-free: the undamped frequencies and the damped eigenvalues.
    check_modes(modal_analysis(model, str(inplane_file)), M, C, K)


def inplane_response(v, f, speed):
    """Single-road responses of our in-plane Lagrangian: each vertical tyre pushes with
    (k_t + j w c_t)(r - axle height) along its extension's gradient; rear delayed by p/V."""
    M, C, K, _, _, Jext = inplane_reference()
    w = 2 * np.pi * f
    delay = np.exp(-1j * w * v["p"] / speed)
    tf = v["k_tf"] + 1j * w * v["c_tf"]
    tr = (v["k_tr"] + 1j * w * v["c_tr"]) * delay
    F = tf[:, None] * Jext[2][None] + tr[:, None] * Jext[3][None]
    X = complex_solve(M, C, K, F, w)
    return {"acc_s": -(w**2) * X[:, 0], "theta": X[:, 1], "travel_front": X[:, 2],
            "travel_rear": X @ Jext[1], "tire_force_front": v["k_tf"] * (1 - X @ Jext[2]),
            "tire_force_rear": v["k_tr"] * (delay - X @ Jext[3])}


def test_inplane_single_road_response_and_ride(inplane_file):
    V = 24.0
    f = np.logspace(-1, 2, 300)
    ours = inplane_response(INPLANE, f, V)
    fr = frequency_response("motorcycle_inplane", str(inplane_file), freq_hz=f,
                            inputs=["road"], speed=V,
                            outputs=["acc_s", "theta", "travel_front", "travel_rear"])
    for name in ("acc_s", "theta", "travel_front", "travel_rear"):
        # complex, exact delay; the matrices agree to 1e-8 (see above): 1e-7 here
        assert np.allclose(fr.get(name, "road"), ours[name], rtol=1e-7,
                           atol=1e-9 * np.abs(ours[name]).max()), name
    H = inplane_response(INPLANE, DGRID, V)
    road = iso8608_psd(DGRID, V, 256e-6)
    ride = ride_response("motorcycle_inplane", str(inplane_file), road_class="C", speed=V,
                         outputs=["acc_s", "travel_front", "travel_rear"])
    # 0.5 %: quadrature and tails, as for the vertical bike
    for name in ("acc_s", "travel_front", "travel_rear"):
        assert ride.rms[name] == pytest.approx(
            rms_from_psd(DGRID, np.abs(H[name])**2 * road), rel=5e-3), name
    assert ride.weighted_acc_wk == pytest.approx(
        rms_from_psd(DGRID, (wk_weighting(DGRID) * np.abs(H["acc_s"]))**2 * road), rel=5e-3)


# ------------------------------------------------ 6. the bike with its rider on the seat

RIDER = dict(BIKE, m_s=205.0, I_y=61.0, m_r=96.0, k_r=38000.0, c_r=1150.0, l_r=0.27)


def test_rider_bike_modes_and_statics(tmp_path_factory):
    """motorcycle_rider with a changed set: the seat point l_r behind the bike's CG on a
    pitching frame.  V adds k_r (z_r - z_s + l_r th)^2/2, D alike; q ends with z_r."""
    v = RIDER
    path = params_file(tmp_path_factory, "motorcycle_rider", "heavy_rider", v)
    M4, C4, K4, _, _ = bike_matrices(v)
    d = np.array([-1, v["l_r"], 0, 0, 1.0])       # seat extension z_r - (z_s - l_r th)
    pad = lambda A: np.pad(A, ((0, 1), (0, 1)))     # noqa: E731
    M = pad(M4)
    M[4, 4] = v["m_r"]
    K = pad(K4) + v["k_r"] * np.outer(d, d)
    C = pad(C4) + v["c_r"] * np.outer(d, d)
    model = get_model("motorcycle_rider")
    num = model.numeric(str(path))
    assert np.allclose(num.K, K, rtol=0, atol=1e-9 * np.abs(K).max())
    assert np.allclose(num.C, C, rtol=0, atol=1e-9 * np.abs(C).max())
    check_modes(modal_analysis(model, str(path)), M, C, K)
    # Statics: the rider's weight acts l_r behind the CG, so it loads the front by
    # (b - l_r)/(a + b) of itself and the rear by (a + l_r)/(a + b).
    wb = v["a"] + v["b"]
    front = G * (v["m_s"] * v["b"] + v["m_r"] * (v["b"] - v["l_r"])) / wb
    rear = G * (v["m_s"] * v["a"] + v["m_r"] * (v["a"] + v["l_r"])) / wb
    forces = model.static_loads(str(path))["forces"]
    assert forces["K4"] == pytest.approx(front, rel=1e-12)
    assert forces["K3"] == pytest.approx(rear, rel=1e-12)
    assert forces["K1"] == pytest.approx(front + v["m_uf"] * G, rel=1e-12)
    assert forces["K2"] == pytest.approx(rear + v["m_ur"] * G, rel=1e-12)


def test_inplane_bump_with_lift_off(tmp_path_factory):
    """The raked bike (tyres undamped here: how a damped tyre's force is clipped is a
    modelling choice) over a 7 cm bump at 16 m/s: both wheels leave the road.  motovert's
    exact equations against ours, in motovert's coordinates (the axle heights are exact
    functions of x)."""
    v = dict(INPLANE, c_tf=0.0, c_tr=0.0)
    path = params_file(tmp_path_factory, "motorcycle_inplane", "raked_bump", v)
    _, _, _, preloads, _, _ = inplane_reference()     # the preloads: no k or c in them
    eqs = inplane_equations()
    V, T, x0, L = 16.0, 0.4, 0.5, 0.4     # both wheels land by 0.28 s
    bump = CosineBump(0.07, length=L, x0=x0)
    road = lambda x: float(bump.height(x))                          # noqa: E731
    delay = v["p"] / V
    kt = np.array([v["k_tf"], v["k_tr"]])
    F0 = np.array([preloads["K1"], preloads["K2"]])

    def tyres(t, x):
        r = np.array([road(V * t), road(V * (t - delay))])
        Mx, Q, heights, grads, _, _ = eqs(x[:4], x[4:], preloads["K4"], preloads["K3"])
        return Mx, Q, heights, grads, r

    def rhs(t, x):
        Mx, Q, heights, grads, r = tyres(t, x)
        load = np.maximum(F0 - kt * (heights - r), 0.0)       # vertical, cannot pull
        return np.concatenate([x[4:], np.linalg.solve(Mx, Q + grads.T @ load)])

    def contact(i):
        def event(t, x):
            _, _, heights, _, r = tyres(t, x)
            return F0[i] - kt[i] * (heights[i] - r[i])
        return event

    res = simulate("motorcycle_inplane", str(path), road=bump, speed=V, duration=T,
                   dt=1e-3, nonlinear=True, rtol=1e-9, atol=1e-12)
    breaks = sorted({0.0, x0 / V, (x0 + L) / V, x0 / V + delay, (x0 + L) / V + delay, T})
    t, x = integrate_piecewise(rhs, np.zeros(8), breaks, res.t,
                               events=[contact(0), contact(1)], rtol=1e-10)
    assert np.array_equal(t, res.t)
    heights = np.array([eqs(xi[:4], xi[4:], 0.0, 0.0)[2] for xi in x])
    ours = {"z_s": x[:, 0], "theta": x[:, 1], "z_uf": heights[:, 0], "z_ur": heights[:, 1]}
    # both integrators at rtol 1e-9 (ours 1e-10), the contact changes as events in both:
    # 1e-6 of each signal's range
    for name, ref in ours.items():
        assert np.max(np.abs(res[name] - ref)) < 1e-6 * np.ptp(ref), name
    assert {flight["tire"] for flight in res.lift_off} == {"front", "rear"}


def test_iso8608_class_values():
    # ISO 8608 Table: Gd(n0) [1e-6 m^3] of the classes, geometric means 16 x 4^k, bounds a
    # factor 2 either side.  Exact decimal arithmetic: 1e-12.
    from motovert.road import gd_n0

    for k, cls in enumerate("ABCDEFGH"):
        assert gd_n0(cls) == pytest.approx(16e-6 * 4**k, rel=1e-12)
        if cls != "A":
            assert gd_n0(cls, bound="lower") == pytest.approx(8e-6 * 4**k, rel=1e-12)
        if cls != "H":
            assert gd_n0(cls, bound="upper") == pytest.approx(32e-6 * 4**k, rel=1e-12)


def test_bike_bump_linear_with_the_delayed_rear(bike_file):
    """Linear 4-DOF bike over a cosine bump: the rear wheel meets it (a + b)/V later."""
    v, V, T, x0, L = BIKE, 12.0, 1.2, 0.8, 0.6
    M, C, K, Er, Ev = bike_matrices(v)
    bump = CosineBump(0.04, length=L, x0=x0)
    delay = (v["a"] + v["b"]) / V
    Minv = np.linalg.inv(M)

    def rhs(t, x):
        r = np.array([bump.height(V * t), bump.height(V * (t - delay))], dtype=float)
        rd = V * np.array([bump.slope(V * t), bump.slope(V * (t - delay))], dtype=float)
        return np.concatenate([x[4:], Minv @ (Er @ r + Ev @ rd - K @ x[:4] - C @ x[4:])])

    res = simulate("motorcycle", str(bike_file), road=bump, speed=V, duration=T, dt=2e-4)
    breaks = sorted({0.0, x0 / V, (x0 + L) / V, x0 / V + delay, (x0 + L) / V + delay, T})
    t, x = integrate_piecewise(rhs, np.zeros(8), breaks, res.t)
    assert np.array_equal(t, res.t)
    ours = {"z_s": x[:, 0], "theta": x[:, 1], "z_uf": x[:, 2], "z_ur": x[:, 3],
            "travel_rear": x[:, 0] - v["b"] * x[:, 1] - x[:, 3]}
    # motovert holds the sampled road linearly between the samples (see the chain's step):
    # an error ~ dt^2, measured 4.5e-4 of the front wheel's range at 1 ms, 1.8e-5 at 0.2 ms
    # and 4.6e-6 at 0.1 ms (z_uf, the largest); at 0.2 ms we allow 5e-5
    for name, ref in ours.items():
        assert np.max(np.abs(res[name] - ref)) < 5e-5 * np.ptp(ref), name


def test_bike_bump_nonlinear_with_lift_off(tmp_path_factory):
    """The changed bike (tyres undamped) thrown by a 6 cm bump at 18 m/s, our own exact
    equations: the suspension points a sin(th), -b sin(th) from the CG move the springs,
    whose forces act on the pitch through the levers a cos(th), b cos(th) (virtual work of
    the heights z_s + a sin th, z_s - b sin th); the tyres F_t0 + k_t (r - z_u) >= 0."""
    v = dict(BIKE, c_tr=0.0)
    path = params_file(tmp_path_factory, "motorcycle", "odd_bike_hard", v)
    a, b, V, T, x0, L = v["a"], v["b"], 18.0, 0.8, 0.6, 0.35
    wb = a + b
    Fsf, Fsr = v["m_s"] * G * b / wb, v["m_s"] * G * a / wb
    Ft0 = np.array([Fsf + v["m_uf"] * G, Fsr + v["m_ur"] * G])
    kt = np.array([v["k_tf"], v["k_tr"]])
    bump = CosineBump(0.06, length=L, x0=x0)
    delay = wb / V

    def rhs(t, x):
        zs, th, zuf, zur, vs, vth, vuf, vur = x
        r = np.array([bump.height(V * t), bump.height(V * (t - delay))], dtype=float)
        # suspension forces pushing apart (compression positive), preload included
        ff = Fsf - v["k_sf"] * (zs + a * math.sin(th) - zuf) \
            - v["c_sf"] * (vs + a * math.cos(th) * vth - vuf)
        fr = Fsr - v["k_sr"] * (zs - b * math.sin(th) - zur) \
            - v["c_sr"] * (vs - b * math.cos(th) * vth - vur)
        tyre = np.maximum(Ft0 + kt * (r - np.array([zuf, zur])), 0.0)
        return [vs, vth, vuf, vur, (ff + fr) / v["m_s"] - G,
                (a * math.cos(th) * ff - b * math.cos(th) * fr) / v["I_y"],
                (tyre[0] - ff) / v["m_uf"] - G, (tyre[1] - fr) / v["m_ur"] - G]

    def contact(i):
        return lambda t, x: Ft0[i] + kt[i] * (
            float(bump.height(V * (t - i * delay))) - x[2 + i])

    res = simulate("motorcycle", str(path), road=bump, speed=V, duration=T, dt=1e-3,
                   nonlinear=True, rtol=1e-9, atol=1e-12)
    breaks = sorted({0.0, x0 / V, (x0 + L) / V, x0 / V + delay, (x0 + L) / V + delay, T})
    t, x = integrate_piecewise(rhs, np.zeros(8), breaks, res.t,
                               events=[contact(0), contact(1)])
    assert np.array_equal(t, res.t)
    # both at tight tolerances, contacts as events: 1e-6 of each signal's range
    for k, name in enumerate(["z_s", "theta", "z_uf", "z_ur"]):
        assert np.max(np.abs(res[name] - x[:, k])) < 1e-6 * np.ptp(x[:, k]), name
    assert {flight["tire"] for flight in res.lift_off} == {"front", "rear"}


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


# ------------------------------------------------ 8. many sets at once (batches, studies)

# Four bikes at once, several keys varied together, one of them with an overdamped pitch.
BATCH = {"k_sf": [9000.0, 14500.0, 26000.0, 40000.0], "c_sr": [700.0, 3900.0, 1500.0, 6000.0],
         "m_s": [180.0, 310.0, 250.0, 420.0], "a": [0.75, 0.58, 0.66, 0.5]}


def batch_sets():
    return [dict(BIKE, c_tr=0.0, **{k: vals[i] for k, vals in BATCH.items()})
            for i in range(4)]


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

    from motovert.models import get_model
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


def test_sharp_step_is_applied_at_its_time(qc_model):
    """A sharp 2 cm step (no rise) on the damped-tyre quarter car, between two samples and
    on one.  Exact response: nothing before t0 = x0/V; at t0 the wheel's velocity jumps by
    c_t h / m_u (the tyre damper's impulse) and the road stays at h.  motovert's linear
    simulation used to ramp the jump over the sample interval that held it (an error of
    ~2 % of the wheel's range at dt = 1 ms, falling only like dt); it must be exact (to
    the discretisation's round-off, 1e-9 of the range)."""
    _, model = qc_model
    v, V, h, T = QC, 10.0, 0.02, 0.5
    M, C, K, er, ev = quarter_car_matrices(v)
    Minv = np.linalg.inv(M)
    for x0 in (1.0, 1.00037):
        t0 = x0 / V
        res = simulate(model, "light", road=Step(h, x0=x0), speed=V, duration=T, dt=1e-3)
        sol = solve_ivp(lambda t, x: np.concatenate([x[2:], Minv @ (er * h - K @ x[:2]
                                                                    - C @ x[2:])]),
                        (t0, T), np.concatenate([[0.0, 0.0], Minv @ ev * h]),
                        method="DOP853", rtol=1e-12, atol=1e-15, dense_output=True)
        after = res.t >= t0
        x = np.zeros((res.t.size, 4))
        x[after] = sol.sol(res.t[after]).T
        for k, name in enumerate(["z_s", "z_u"]):
            assert np.max(np.abs(res[name] - x[:, k])) < 1e-9 * np.ptp(x[:, k]), (name, x0)


def test_inplane_rider_statics_and_modes(tmp_path_factory):
    """motorcycle_inplane_rider on INPLANE's frame with a 92 kg rider on a seat l_r behind
    the frame's CG: our Lagrangian adds the rider's vertical coordinate z_r and the seat
    spring-damper's extension z_r - z_seat, z_seat = z - l_r sin(th) (the frame point
    (x_G - l_r, z_G)); its second derivative vanishes at th = 0, so the seat preload adds
    no geometric stiffness, but the rider's weight on the seat changes every other preload
    (and so the fork's, shock's and weights' geometric terms)."""
    rider = dict(m_r=92.0, k_r=61000.0, c_r=1900.0, l_r=0.21)
    v = dict(INPLANE, **rider)
    path = params_file(tmp_path_factory, "motorcycle_inplane_rider", "raked_rider", v)
    eqs = inplane_equations()
    zero = np.zeros(4)
    Mx, Q0, _, gh, gs, gl = eqs(zero, zero, 0.0, 0.0)
    seat = np.array([1.0, -v["l_r"], 0, 0])                 # grad z_seat at the static pose
    F_seat = v["m_r"] * G
    F = np.linalg.solve(np.vstack([gs, gl, gh]).T, -Q0 + F_seat * seat)
    kt, ct = np.array([v["k_tf"], v["k_tr"]]), np.array([v["c_tf"], v["c_tr"]])

    def forces(x, xd):
        _, Q, heights, grads, _, _ = eqs(x, xd, F[0], F[1])
        return Q + grads.T @ (F[2:] - kt * heights - ct * (grads @ xd))

    step = 1e-30
    K4 = -np.column_stack([forces(1j * step * e, zero).imag / step for e in np.eye(4)])
    C4 = -np.column_stack([forces(zero, 1j * step * e).imag / step for e in np.eye(4)])
    d = np.append(-seat, 1.0)                                # seat extension gradient
    M = np.pad(Mx, ((0, 1), (0, 1)))
    M[4, 4] = v["m_r"]
    K = np.pad(K4, ((0, 1), (0, 1))) + v["k_r"] * np.outer(d, d)
    C = np.pad(C4, ((0, 1), (0, 1))) + v["c_r"] * np.outer(d, d)
    model = get_model("motorcycle_inplane_rider")
    num = model.numeric(str(path))
    # the statics: 1e-9 (four linear equations both ways)
    for edge, force in zip(["K4", "K3", "K1", "K2"], F, strict=True):
        assert float(num.static_forces[edge]) == pytest.approx(force, rel=1e-9), edge
    assert float(num.static_forces["K5"]) == pytest.approx(F_seat, rel=1e-9)
    # our matrices in motovert's (z_s, theta, z_uf, z_ur, z_r): 1e-8 of the largest entry
    T = np.eye(5)
    T[2, :4], T[3, :4] = gh[0], gh[1]
    Ti = np.linalg.inv(T)
    for ours, theirs in ((M, num.M), (C, num.C), (K, num.K)):
        ours_q = Ti.T @ ours @ Ti
        assert np.allclose(theirs, ours_q, rtol=0, atol=1e-8 * np.abs(ours_q).max())
    check_modes(modal_analysis(model, str(path)), M, C, K)


def test_bike_absolute_outputs_are_the_static_pose(bike_file):
    """simulate(absolute=True) adds the static values: every load its preload, every
    height its sag below the unloaded reference.  By hand: the axle loads split b : a, each
    corner sinks by its spring's and its tyre's sag, the body's CG and pitch follow
    linearly from the two corners (the linear model's small pitch)."""
    v = BIKE
    wb = v["a"] + v["b"]
    bump = CosineBump(0.01, length=0.5, x0=0.5)
    common = dict(road=bump, speed=10.0, duration=0.2)
    absolute = simulate("motorcycle", str(bike_file), absolute=True, **common)
    dynamic = simulate("motorcycle", str(bike_file), **common)
    Fsf, Fsr = v["m_s"] * G * v["b"] / wb, v["m_s"] * G * v["a"] / wb
    Ftf, Ftr = Fsf + v["m_uf"] * G, Fsr + v["m_ur"] * G
    z_uf, z_ur = -Ftf / v["k_tf"], -Ftr / v["k_tr"]
    z_front, z_rear = z_uf - Fsf / v["k_sf"], z_ur - Fsr / v["k_sr"]
    ours = {"susp_force_front": Fsf, "susp_force_rear": Fsr, "tire_force_front": Ftf,
            "tire_force_rear": Ftr, "z_uf": z_uf, "z_ur": z_ur, "z_front": z_front,
            "z_rear": z_rear, "z_s": (v["b"] * z_front + v["a"] * z_rear) / wb,
            "theta": (z_front - z_rear) / wb, "travel_front": -Fsf / v["k_sf"],
            "travel_rear": -Fsr / v["k_sr"], "acc_s": 0.0}
    for name, value in ours.items():
        offset = absolute[name] - dynamic[name]
        # sums of a few products: round-off, 1e-12 of the largest static value
        assert np.allclose(offset, value, rtol=1e-10, atol=1e-12), name


def test_bike_cli_bode_per_wheel(bike_file, capsys):
    """Without --speed: each wheel's road on its own (inputs road_front, road_rear)."""
    assert main(["bode", "--params", str(bike_file), "--outputs", "theta", "travel_rear",
                 "tire_force_rear", "--fmin", "0.3", "--fmax", "60", "--points", "50",
                 "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    f = np.array(data["freq_hz"])
    w = 2 * np.pi * f
    v = BIKE
    M, C, K, Er, Ev = bike_matrices(v)
    for j, wheel in enumerate(["road_front", "road_rear"]):
        X = complex_solve(M, C, K, Er[None, :, j] + 1j * w[:, None] * Ev[None, :, j], w)
        rear_road = 1.0 if wheel == "road_rear" else 0.0
        ours = {"theta": X[:, 1], "travel_rear": X[:, 0] - v["b"] * X[:, 1] - X[:, 3],
                "tire_force_rear": (v["k_tr"] + 1j * w * v["c_tr"]) * (rear_road - X[:, 3])}
        for name, h in ours.items():
            # 1e-9 relative (a 4x4 solve), the JSON's floats printed with repr
            assert np.allclose(data["magnitude"][name][wheel], np.abs(h), rtol=1e-9,
                               atol=1e-12 * np.abs(h).max()), (name, wheel)
