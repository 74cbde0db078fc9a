"""References for the held-out physics tests (tests/heldout/): vehicles,
parameter sets and roads of our own, with every reference written by hand.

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
import math

import numpy as np
import pytest
import scipy.linalg as sl
from scipy.integrate import solve_ivp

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


def quarter_car_response(v, f):
    """Complex z_s, z_u per unit road height: the road enters as (k_t + j w c_t) on z_u."""
    M, C, K, er, ev = quarter_car_matrices(v)
    w = 2 * np.pi * f
    Z = complex_solve(M, C, K, er[None] + 1j * w[:, None] * ev[None], w)
    zs, zu = Z[:, 0], Z[:, 1]
    return {"z_s": zs, "acc_s": -(w**2) * zs, "travel": zs - zu,
            "tire_force": (v["k_t"] + 1j * w * v["c_t"]) * (1 - zu)}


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


# The delayed rear wheel makes the PSD ripple with period V/(a+b) in f (1.5-20 Hz here):
# this grid keeps >= 4 points per ripple up to 3e3 Hz, beyond which every integrand here is
# below 1e-7 of its peak (the accelerations fall like f^-2 above the wheel hops, the tyre
# force without tyre damping like k_t^2 G ~ f^-2: its tail beyond 3e3 Hz is
# k_t^2 Gd n0^2 V / 3e3 ~ 1e-3 of its variance, 0.07 % of its RMS).
DGRID = np.logspace(-3, math.log10(3e3), 40_001)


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


def chain_matrices(v):
    """q = (z_r, z_b, z_w): V = k_c (z_r - z_b)^2/2 + k_s (z_b - z_w)^2/2 + k_t (z_w - r)^2/2,
    D = c_c (z_r' - z_b')^2/2 + c_s (z_b' - z_w')^2/2."""
    M = np.diag([v["m_r"], v["m_b"], v["m_w"]])
    K = np.array([[v["k_c"], -v["k_c"], 0], [-v["k_c"], v["k_c"] + v["k_s"], -v["k_s"]],
                  [0, -v["k_s"], v["k_s"] + v["k_t"]]])
    C = np.array([[v["c_c"], -v["c_c"], 0], [-v["c_c"], v["c_c"] + v["c_s"], -v["c_s"]],
                  [0, -v["c_s"], v["c_s"]]])
    return M, C, K, np.array([0, 0, v["k_t"]])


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


def complex_step_stiffness_damping(eqs, F, v):
    """K = -dQ/dx and C = -dQ/dxd (4 x 4) of the in-plane frame's generalised forces at the
    static pose, tyres included, by complex steps (h = 1e-30: exact to round-off), for the
    preloads F = (fork, shock, front tyre, rear tyre) [N]."""
    zero = np.zeros(4)
    kt, ct = np.array([v["k_tf"], v["k_tr"]]), np.array([v["c_tf"], v["c_tr"]])

    def forces(x, xd):
        _, Q, heights, grads, _, _ = eqs(x, xd, F[0], F[1])
        return Q + grads.T @ (F[2:] - kt * heights - ct * (grads @ xd))

    step = 1e-30
    K = -np.column_stack([forces(1j * step * e, zero).imag / step for e in np.eye(4)])
    C = -np.column_stack([forces(zero, 1j * step * e).imag / step for e in np.eye(4)])
    return K, C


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
    K, C = complex_step_stiffness_damping(eqs, F, v)
    T = np.array([[1, 0, 0, 0], [0, 1, 0, 0.0], gh[0], gh[1]])
    return Mx, C, K, dict(zip(["K4", "K3", "K1", "K2"], F, strict=True)), T, Jext


@functools.cache
def inplane_reference():
    return inplane_linear(INPLANE)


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


# ------------------------------------------------ 6. the bike with its rider on the seat

RIDER = dict(BIKE, m_s=205.0, I_y=61.0, m_r=96.0, k_r=38000.0, c_r=1150.0, l_r=0.27)


# ------------------------------------------------ 8. many sets at once (batches, studies)

# Four bikes at once, several keys varied together, one of them with an overdamped pitch.
BATCH = {"k_sf": [9000.0, 14500.0, 26000.0, 40000.0], "c_sr": [700.0, 3900.0, 1500.0, 6000.0],
         "m_s": [180.0, 310.0, 250.0, 420.0], "a": [0.75, 0.58, 0.66, 0.5]}


def batch_sets():
    return [dict(BIKE, c_tr=0.0, **{k: vals[i] for k, vals in BATCH.items()})
            for i in range(4)]
