"""References of the second held-out batch (tests/heldout/test_heldout2_*.py), written by
hand from the physics and the standards, never from motovert's implementation.

* A heavy touring motorcycle with a heavy rider on a soft seat and damped tyres
  (``motorcycle_rider``): its Lagrangian (the 4-DOF bike of :mod:`references.heldout` plus
  ``k_r (z_r - z_s + l_r theta)^2 / 2`` and its damper), its single-road responses
  (rear delayed by (a + b)/V) and ISO 8608 roads of any waviness w:
  ``Gd(n) = Gd(n0) (n/n0)^-w``, ``G(f) = Gd(f/V)/V``.
* The ISO 2631-1 Annex A weightings (and ISO 2631-4's Wb) as analogue transfer functions
  built from the standard's factor definitions, for magnitudes and for continuous-time
  filtering of our own simulations.
* A quarter car with suspension hardware (an asymmetric, digressive damper curve, a
  progressive spring curve, a bump stop and a top-out spring) and a unilateral tyre.
"""

import math

import numpy as np
import scipy.linalg as sl
import scipy.signal as ss

from references.heldout import G, bike_matrices, complex_solve

N0 = 0.1             # ISO 8608 reference spatial frequency [cycles/m]

# ---------------------------------------------------------------- the touring rider bike

# A heavy touring bike (long wheelbase, heavy wheels, a soft fork and a hard shock), a
# 110 kg rider on a soft seat far behind the CG, damped tyres: nothing like `sport`.
TOUR = dict(m_s=290.0, I_y=88.0, m_uf=21.0, m_ur=31.0, a=0.74, b=0.83, k_sf=17000.0,
            k_sr=36000.0, c_sf=1700.0, c_sr=2600.0, k_tf=175000.0, k_tr=215000.0,
            c_tf=120.0, c_tr=260.0, m_r=110.0, k_r=61000.0, c_r=1900.0, l_r=0.21)


def rider_matrices(v):
    """q = (z_s, theta, z_uf, z_ur, z_r): the bike's Lagrangian plus the seat,
    V += k_r (z_r - z_s + l_r th)^2/2, D alike; T += m_r z_r'^2/2.  Road maps as the bike's."""
    M4, C4, K4, Er4, Ev4 = bike_matrices(v)
    d = np.array([-1, v["l_r"], 0, 0, 1.0])          # seat extension z_r - (z_s - l_r th)
    pad = np.pad
    M = pad(M4, ((0, 1), (0, 1)))
    M[4, 4] = v["m_r"]
    K = pad(K4, ((0, 1), (0, 1))) + v["k_r"] * np.outer(d, d)
    C = pad(C4, ((0, 1), (0, 1))) + v["c_r"] * np.outer(d, d)
    return M, C, K, pad(Er4, ((0, 1), (0, 0))), pad(Ev4, ((0, 1), (0, 0)))


def rider_response(v, f, speed):
    """Single-road responses per unit road height, the rear delayed by (a + b)/V."""
    M, C, K, Er, Ev = rider_matrices(v)
    w = 2 * np.pi * f
    delay = np.exp(-1j * w * (v["a"] + v["b"]) / speed)
    F = (Er[None, :, 0] + 1j * w[:, None] * Ev[None, :, 0]) \
        + (Er[None, :, 1] + 1j * w[:, None] * Ev[None, :, 1]) * delay[:, None]
    zs, th, zuf, zur, zr = complex_solve(M, C, K, F, w).T
    seat = zs - v["l_r"] * th
    return {"acc_r": -(w**2) * zr, "acc_s": -(w**2) * zs, "acc_theta": -(w**2) * th,
            "acc_seat": -(w**2) * seat, "travel_seat": zr - seat,
            "seat_force": -(v["k_r"] + 1j * w * v["c_r"]) * (zr - seat),
            "travel_front": zs + v["a"] * th - zuf, "travel_rear": zs - v["b"] * th - zur,
            "susp_force_front": -(v["k_sf"] + 1j * w * v["c_sf"]) * (zs + v["a"] * th - zuf),
            "susp_force_rear": -(v["k_sr"] + 1j * w * v["c_sr"]) * (zs - v["b"] * th - zur),
            "tire_force_front": (v["k_tf"] + 1j * w * v["c_tf"]) * (1 - zuf),
            "tire_force_rear": (v["k_tr"] + 1j * w * v["c_tr"]) * (delay - zur)}


def road_psd(f, speed, gd_n0, waviness):
    """ISO 8608 temporal PSD [m^2/Hz] of any waviness: G(f) = Gd(f/V)/V."""
    return gd_n0 * (f / speed / N0) ** -waviness / speed


def undamped_modes(M, K):
    """Undamped frequencies [Hz], shapes (largest component +1) and kinetic-energy shares
    m_i phi_i^2 / sum(m phi^2) (M diagonal here), from eigh(K, M)."""
    lam, phi = sl.eigh(K, M)
    shapes = phi / phi[np.argmax(np.abs(phi), axis=0), np.arange(len(lam))]
    energy = np.diag(M)[:, None] * phi**2
    return np.sqrt(lam) / (2 * np.pi), shapes, energy / energy.sum(axis=0)


# ------------------------------------------------------------- ISO 2631 weightings (Annex A)

# (f1, f2, f3, f4, Q4, f5, Q5, f6, Q6, K) of ISO 2631-1:1997 Table A.2 (Wk, Wd, We) and
# ISO 2631-4:2001 / BS 6841 (Wb), typed from the standards.
ANNEX_A = {"Wk": (0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1.0),
           "Wd": (0.4, 100.0, 2.0, 2.0, 0.63, None, None, None, None, 1.0),
           "We": (0.4, 100.0, 1.0, 1.0, 0.63, None, None, None, None, 1.0),
           "Wb": (0.4, 100.0, 16.0, 16.0, 0.55, 2.5, 0.9, 4.0, 0.95, 1.024)}


def weighting_tf(kind):
    """(num, den) in s of W = K Hh Hl Ht Hs: Hh = s^2/(s^2 + sqrt2 w1 s + w1^2),
    Hl = w2^2/(s^2 + sqrt2 w2 s + w2^2), Ht = (1 + s/w3)/(1 + s/(Q4 w4) + s^2/w4^2),
    Hs = (1 + s/(Q5 w5) + s^2/w5^2)/(1 + s/(Q6 w6) + s^2/w6^2) (w5/w6)^2."""
    f1, f2, f3, f4, q4, f5, q5, f6, q6, gain = ANNEX_A[kind]
    w1, w2, w3, w4 = (2 * math.pi * x for x in (f1, f2, f3, f4))
    r2 = math.sqrt(2.0)
    num = np.polymul([1.0, 0, 0], [w2**2])
    den = np.polymul([1.0, r2 * w1, w1**2], [1.0, r2 * w2, w2**2])
    num = np.polymul(num, [1 / w3, 1.0])
    den = np.polymul(den, [1 / w4**2, 1 / (q4 * w4), 1.0])
    if f5 is not None:
        w5, w6 = 2 * math.pi * f5, 2 * math.pi * f6
        num = np.polymul(num, np.array([1 / w5**2, 1 / (q5 * w5), 1.0]) * (w5 / w6) ** 2)
        den = np.polymul(den, [1 / w6**2, 1 / (q6 * w6), 1.0])
    return gain * num, den


def weighting_gain(kind, f):
    num, den = weighting_tf(kind)
    s = 2j * np.pi * np.asarray(f, float)
    return np.abs(np.polyval(num, s) / np.polyval(den, s))


def weighting_ss(kind):
    """A state-space realisation (A, B, C, D) of the weighting (strictly proper: D = 0)."""
    return ss.tf2ss(*weighting_tf(kind))


# --------------------------------------------- a quarter car with suspension hardware

QC_HW = dict(m_s=205.0, m_u=36.0, k_s=28000.0, c_s=2000.0, k_t=210000.0, c_t=0.0)
DAMPER = ([-1.2, -0.25, 0.0, 0.15, 0.6, 1.8], [-1400.0, -700.0, 0.0, 900.0, 2100.0, 3300.0])
SPRING = ([-0.05, 0.0, 0.03, 0.06], [-1100.0, 0.0, 950.0, 2600.0])
STOP = dict(clearance=0.045, k=350000.0, extension_clearance=0.035, k_top=120000.0)


def hardware_toml(v=QC_HW):
    lines = ['model = "quarter_car"', 'name = "hardware"']
    lines += [f"{k} = {x!r}" for k, x in v.items()]
    lines += ["[curves.damper_rear]", f"velocity = {DAMPER[0]}", f"force = {DAMPER[1]}",
              "[curves.spring_rear]", f"deflection = {SPRING[0]}", f"force = {SPRING[1]}",
              "[bump_stops.rear]"] + [f"{k} = {x!r}" for k, x in STOP.items()]
    return "\n".join(lines) + "\n"


def piecewise_linear(x, xs, ys):
    """Interpolation inside, linear extrapolation with the end slopes outside."""
    if x <= xs[0]:
        return ys[0] + (ys[1] - ys[0]) / (xs[1] - xs[0]) * (x - xs[0])
    if x >= xs[-1]:
        return ys[-1] + (ys[-1] - ys[-2]) / (xs[-1] - xs[-2]) * (x - xs[-1])
    return float(np.interp(x, xs, ys))


def hardware_suspension_force(x):
    """Force pushing body and wheel apart, beyond the static preload [N], for the state
    x = (z_s, z_u, z_s', z_u') (deviations from the static equilibrium): the spring curve
    at the compression d = z_u - z_s, minus the damper curve at the extension rate (the
    resisting force has the rate's sign), plus the bump stop beyond its clearance of
    compression, minus the top-out spring beyond its clearance of extension."""
    d = x[1] - x[0]
    force = piecewise_linear(d, *SPRING) - piecewise_linear(x[2] - x[3], *DAMPER)
    if d > STOP["clearance"]:
        force += STOP["k"] * (d - STOP["clearance"])
    if -d > STOP["extension_clearance"]:
        force -= STOP["k_top"] * (-d - STOP["extension_clearance"])
    return force


def hardware_quarter_car(v, road, speed):
    """rhs(t, x) and the dynamic tyre load (the total k_t (r - z_u) + F_t0 clipped at 0)."""
    F0 = (v["m_s"] + v["m_u"]) * G

    def tyre(t, x):
        return max(F0 + v["k_t"] * (float(road.height(speed * t)) - x[1]), 0.0) - F0

    def rhs(t, x):
        fs = hardware_suspension_force(x)
        return [x[2], x[3], fs / v["m_s"], (tyre(t, x) - fs) / v["m_u"]]

    return rhs, tyre
