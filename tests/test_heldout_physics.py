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
# times the integrand's curvature; 60 000 points over 10 decades give d ln f = 4e-4, far
# below the tolerances used (the tails outside 1e-4..1e6 Hz carry < 1e-6 of each integral
# for outputs that vanish at least like f at 0 and fall at least like 1/f^0.5 beyond).
FGRID = np.logspace(-4, 6, 60_001)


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
  {name = "K_s", type = "spring_damper", tail = "U", head = "S", k = "k_s", c = "c_s", preload = "F_s"},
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
    K = sum(k * np.outer(d, d) for k, d in zip(ks, grads))
    C = sum(c * np.outer(d, d) for c, d in zip(cs, grads))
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
# this grid keeps >= 8 points per ripple up to 1e4 Hz, beyond which every integrand here is
# below 1e-8 of its peak (the accelerations fall like f^-2 above the wheel hops, the tyre
# force without tyre damping like k_t^2 G ~ f^-2: its tail beyond 1e4 Hz is
# k_t^2 Gd n0^2 V / 1e4 ~ 1e-6 of its variance).
DGRID = np.logspace(-4, 4, 100_001)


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
