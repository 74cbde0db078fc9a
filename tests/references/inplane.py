"""Independent reference for ``motorcycle_inplane`` (issue 14): two derivations of one mechanism.

Written from the issue's text only (no motovert code is read or imported).  The mechanism, in
ground axes (x forward from the rear-tyre contact point, z up, angles in rad, nose-up
positive), in its static ride position, which IS the static equilibrium::

                      A (x_A, z_A)          fork axis, epsilon from vertical,
                       \\  shock               top leaning rearward
        P (x_P, z_P) o--\\----.            G (x_G, z_G)      /
          swingarm  /    B (d_B from P)        frame     /
                   /                                    o front axle (p, R_f), m_uf
     rear axle o  (0, R_r), m_ur                        |  tyre k_tf, c_tf
               | tyre k_tr, c_tr                     road_front
           road_rear

* Frame: mass ``m_s``, pitch inertia ``I_y`` about its CG ``(x_G, z_G)``.  Its forward motion
  is prescribed (constant speed; a Galilean frame moving with the bike removes it, and the
  cross term ``m V x'`` of the kinetic energy is a total time derivative), so the frame has two
  coordinates: ``z_s`` = vertical displacement of the CG [m] and ``theta`` = pitch [rad],
  positive nose-up (a frame point ``X`` moves to ``G + (0, z_s) + Rot(theta) (X - G)``).
* Fork: the front unsprung mass ``m_uf`` is a point mass at the front axle, which slides on a
  frame-fixed axis through the axle's static position, direction (extension, down the axis)
  ``d = (sin epsilon, -cos epsilon)`` in the frame.  Coordinate ``s`` = fork extension [m]
  (= ``travel_front``).  Spring ``k_sf`` (compressive static preload ``P_sf``), damper
  ``c_sf`` and actuator ``force_front`` act along the axis, positive pushing the ends apart.
  (A slider's pitch inertia would add to the frame's: the issue gives none.)
* Swingarm: pinned to the frame at ``(x_P, z_P)``, reaching the rear axle; mass ``m_sa``, pitch
  inertia ``I_sa`` about its CG at the midpoint of pivot and axle.  Coordinate ``beta`` = its
  rotation relative to the frame [rad] (same sense as theta).  ``m_ur``: point mass at the axle.
* Shock: from the frame point ``A = (x_A, z_A)`` to the swingarm point ``B`` at ``d_B`` from the
  pivot along pivot->axle; force along the line A-B, exact length ``L``, extension
  ``L - L_0``; ``k_sr`` (preload ``P_sr``), ``c_sr``, actuator ``force_rear``.
* Tyres: vertical spring-dampers between the axle height and the road under the axle's static
  position (``road_front``, ``road_rear``): extension ``z_axle - R - road``, preloads ``P_tf``,
  ``P_tr`` (the static wheel loads); they carry no horizontal force.  Gravity ``g``.

Minimal coordinates ``q_min = (z_s, theta, s, beta)``.  Output coordinates (motovert's)
``q = (z_s, theta, z_uf, z_ur)`` with ``z_uf``, ``z_ur`` the vertical displacements of the
axles.  To first order, ``z_uf = z_s + (p - x_G) theta - cos(epsilon) s`` and
``z_ur = z_s - x_G theta - x_P beta``, so ``s = (z_s + (p - x_G) theta - z_uf) / cos(epsilon)``
and ``beta = (z_s - x_G theta - z_ur) / x_P`` (:func:`inplane_reference` derives this
Jacobian from the positions).  The horizontal excursions of the axles are not coordinates:
they are slaved to ``q`` (front ``dx = -(R_f - z_G) theta + sin(epsilon) s``, rear
``dx = -(R_r - z_G) theta - (R_r - z_P) beta``, to first order), so they add to the mass
matrix through the kinetic energy, and they neither move the road points nor load the tyres.

Derivation 1 (``method="hand"``): positions written by hand with explicit cos/sin, energies
``T, V, R`` and the actuator work by hand, linearised as in :mod:`references.planar`.
Derivation 2 (``method="kane"``): ``sympy.physics.mechanics`` reference frames, points,
``RigidBody``/``Particle`` and Kane's method, every element applied as a force *vector*
(no potential at all), linearised by Jacobians of ``Fr + Fr* = 0``.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import sympy as sp
from sympy.physics.mechanics import (
    KanesMethod,
    Particle,
    Point,
    ReferenceFrame,
    RigidBody,
    dynamicsymbols,
    inertia,
)

from .planar import (
    G_SYM,
    G_VALUE,
    LIN_KEYS,
    change_coordinates,
    linearise_energies,
    linearise_kane,
    rot,
)

__all__ = [
    "OUTPUTS",
    "PARAMS",
    "PRELOADS",
    "SPORT",
    "inplane_numeric",
    "inplane_reference",
]

#: The issue's parameter keys (SI: kg, kg m^2, m, rad, N/m, N s/m).
PARAMS = (
    "m_s", "I_y", "x_G", "z_G", "R_r", "R_f", "p", "epsilon", "m_uf", "k_sf", "c_sf",
    "x_P", "z_P", "m_sa", "I_sa", "m_ur", "x_A", "z_A", "d_B", "k_sr", "c_sr",
    "k_tf", "c_tf", "k_tr", "c_tr",
)  # fmt: skip
#: Static compressive preloads [N]: fork, shock, front tyre, rear tyre.
PRELOADS = ("P_sf", "P_sr", "P_tf", "P_tr")
Q_MIN = ("z_s", "theta", "s", "beta")
Q_OUT = ("z_s", "theta", "z_uf", "z_ur")
ROAD = ("road_front", "road_rear")
FORCE = ("force_front", "force_rear")
OUTPUTS = (
    "z_s", "theta", "z_uf", "z_ur", "acc_s", "acc_theta", "travel_front", "travel_rear",
    "wheel_travel_front", "wheel_travel_rear", "susp_force_front", "susp_force_rear",
    "tire_force_front", "tire_force_rear",
)  # fmt: skip

_P = {k: sp.Symbol(k) for k in (*PARAMS, *PRELOADS)}
# The swingarm length (pivot to axle) as a placeholder during the derivations: keeps the
# nested square roots out of the expression trees while differentiating.
_ARM_LEN = sp.Dummy("L_sa", positive=True)
_ARM_LEN_VALUE = sp.sqrt(_P["x_P"] ** 2 + (_P["R_r"] - _P["z_P"]) ** 2)


def _restore(lin: dict) -> dict:
    """Put the swingarm length back into every matrix of a derivation."""
    back = {_ARM_LEN: _ARM_LEN_VALUE}
    out = {}
    for key, val in lin.items():
        if isinstance(val, tuple):
            out[key] = tuple(v.xreplace(back) for v in val)
        else:
            out[key] = val.xreplace(back)
    return out


SPORT = {
    # Geometry of a current 1000 cc sports bike in the static ride position with rider.
    "p": 1.405,  # wheelbase [m] (1.40-1.42 on current superbikes)
    "epsilon": float(np.deg2rad(24.0)),  # caster (rake) [rad]: 23.5-24.5 deg
    "R_f": 0.295,  # front loaded radius [m]: 120/70 ZR17 (0.30 m free, ~5 mm static deflection)
    "R_r": 0.310,  # rear loaded radius [m]: 190/55 ZR17 (0.32 m free)
    "x_G": 0.700,  # CG with rider [m] behind the front axle by 0.705: ~50/50 sprung split
    "z_G": 0.620,  # CG height with rider [m] (bike alone ~0.55, the rider raises it)
    # Swingarm 0.58 m, pivot 0.425 m high: the arm falls ~11.5 deg from pivot to axle.
    "x_P": 0.568,
    "z_P": 0.425,
    # Direct-mount shock, ~0.31 m eye to eye, nearly perpendicular to the arm, a little
    # forward of vertical, its lower eye at 0.26 m from the pivot (motion ratio ~0.44).
    "d_B": 0.260,
    "x_A": 0.375,
    "z_A": 0.680,
    # Masses: frame + engine + tank + rider held rigid; unsprung parts.
    "m_s": 230.0,  # [kg] ~ 150 kg of sprung bike + 80 kg rider
    "I_y": 55.0,  # [kg m^2] about the sprung CG, with rider
    "m_uf": 16.0,  # [kg] front wheel, tyre, discs, calipers, fork sliders, axle
    "m_sa": 9.0,  # [kg] aluminium swingarm
    "I_sa": 0.30,  # [kg m^2] about its CG: slender 0.58 m arm, ~m l^2/12 = 0.25, plus boxes
    "m_ur": 17.5,  # [kg] rear wheel, tyre, disc, caliper, sprocket; with half the arm ~22
    # Suspension, tuned so that the wheel rates match the vertical model's sport set.
    "k_sf": 16690.0,  # [N/m] fork (both legs) = 20 kN/m * cos^2(24 deg) at the wheel
    "c_sf": 1170.0,  # [N s/m] fork = 1400 N s/m * cos^2(24 deg) at the wheel
    # MR = |dL/dz_axle| = 0.4218 here: k_sr MR^2 = 23.84 kN/m elastic, and the shock preload
    # (2.75 kN) adds its geometric term (+0.17 kN/m) for a full rear wheel rate of 24.0 kN/m.
    "k_sr": 134000.0,  # [N/m] shock spring (a ~134 N/mm direct-mount spring)
    "c_sr": 10100.0,  # [N s/m] shock: 1800 N s/m at the wheel / MR^2
    "k_tf": 160000.0,  # [N/m] front tyre radial stiffness
    "c_tf": 100.0,  # [N s/m] tyre damping (small)
    "k_tr": 190000.0,  # [N/m] rear tyre
    "c_tr": 120.0,  # [N s/m]
}  # fmt: skip


# --------------------------------------------------------------------------------------------
# Derivation 1: hand-written energies
# --------------------------------------------------------------------------------------------


def _hand_geometry(zs, th, s, be) -> dict:
    """Positions (2x1 matrices, ground axes) written by hand with explicit rotations."""
    P = _P
    g0 = sp.Matrix([P["x_G"], P["z_G"]])
    cg = sp.Matrix([P["x_G"], P["z_G"] + zs])

    def frame_point(x, z):
        return cg + rot(th) * (sp.Matrix([x, z]) - g0)

    eps = P["epsilon"]
    fork_down = sp.Matrix([sp.sin(eps), -sp.cos(eps)])
    front_static = frame_point(P["p"], P["R_f"])
    front_axle = front_static + s * rot(th) * fork_down
    pivot = frame_point(P["x_P"], P["z_P"])
    arm = sp.Matrix([-P["x_P"], P["R_r"] - P["z_P"]])  # pivot -> axle, static
    arm_len = _ARM_LEN  # stands for sqrt(x_P^2 + (R_r - z_P)^2), put back at the end
    arm_now = rot(th + be) * arm
    return {
        "cg": cg,
        "front_static": front_static,
        "rear_static": frame_point(0, P["R_r"]),
        "front_axle": front_axle,
        "rear_axle": pivot + arm_now,
        "arm_cg": pivot + arm_now / 2,
        "shock_top": frame_point(P["x_A"], P["z_A"]),
        "shock_bottom": pivot + arm_now * (P["d_B"] / arm_len),
    }


def hand_energies(q, qd, road, road_vel, force) -> tuple:
    """The bike's hand-written ``(geo, T, V, R, W)`` in the minimal coordinates ``q`` (the
    first four of ``q``; a model extending the bike, e.g. with a rider, passes more and adds
    its own terms)."""
    P = _P
    zs, th, s, be = q[:4]
    geo = _hand_geometry(zs, th, s, be)
    qm, qdm = sp.Matrix(q), sp.Matrix(qd)

    def vel(pos):
        return pos.jacobian(qm) * qdm

    def sq(v):
        return (v.T * v)[0, 0]

    kinetic = (
        P["m_s"] * sq(vel(geo["cg"])) / 2
        + P["I_y"] * qd[1] ** 2 / 2
        + P["m_uf"] * sq(vel(geo["front_axle"])) / 2
        + P["m_sa"] * sq(vel(geo["arm_cg"])) / 2
        + P["I_sa"] * (qd[1] + qd[3]) ** 2 / 2
        + P["m_ur"] * sq(vel(geo["rear_axle"])) / 2
    )
    zero_q = dict.fromkeys(q, 0)
    shock = geo["shock_bottom"] - geo["shock_top"]
    length = sp.sqrt(sq(shock))
    ext_rear = length - length.xreplace(zero_q)  # shock extension
    ext_tf = geo["front_axle"][1] - P["R_f"] - road[0]  # tyre extensions
    ext_tr = geo["rear_axle"][1] - P["R_r"] - road[1]
    ext_rate_rear = (sp.Matrix([ext_rear]).jacobian(qm) * qdm)[0, 0]
    tyre_rate_f = (sp.Matrix([ext_tf + road[0]]).jacobian(qm) * qdm)[0, 0] - road_vel[0]
    tyre_rate_r = (sp.Matrix([ext_tr + road[1]]).jacobian(qm) * qdm)[0, 0] - road_vel[1]

    def spring(k, pre, ext):
        return k * ext**2 / 2 - pre * ext

    potential = (
        G_SYM
        * (
            P["m_s"] * geo["cg"][1]
            + P["m_uf"] * geo["front_axle"][1]
            + P["m_sa"] * geo["arm_cg"][1]
            + P["m_ur"] * geo["rear_axle"][1]
        )
        + spring(P["k_sf"], P["P_sf"], s)
        + spring(P["k_sr"], P["P_sr"], ext_rear)
        + spring(P["k_tf"], P["P_tf"], ext_tf)
        + spring(P["k_tr"], P["P_tr"], ext_tr)
    )
    dissipation = (
        P["c_sf"] * qd[2] ** 2 + P["c_sr"] * ext_rate_rear**2
        + P["c_tf"] * tyre_rate_f**2 + P["c_tr"] * tyre_rate_r**2
    ) / 2  # fmt: skip
    work = force[0] * s + force[1] * ext_rear
    geo = {**geo, "shock_length": length, "shock_extension": ext_rear}
    return geo, kinetic, potential, dissipation, work


@lru_cache(maxsize=1)
def _hand() -> dict:
    P = _P
    q = sp.symbols("z_s theta s beta")
    qd = sp.symbols("z_s_dot theta_dot s_dot beta_dot")
    road = sp.symbols("road_front road_rear")
    road_vel = sp.symbols("road_front_dot road_rear_dot")
    force = sp.symbols("force_front force_rear")
    zs, th, s, be = q
    qm = sp.Matrix(q)
    zero_q = dict.fromkeys(q, 0)
    geo, kinetic, potential, dissipation, work = hand_energies(q, qd, road, road_vel, force)
    length, ext_rear = geo["shock_length"], geo["shock_extension"]
    lin = linearise_energies(
        kinetic, potential, dissipation, work, q, qd, road, road_vel, force,
        [P[k] for k in PRELOADS],
    )  # fmt: skip
    # Output coordinates: q_out = phi(q_min); first-order inverse.
    phi = sp.Matrix([zs, th, geo["front_axle"][1] - P["R_f"], geo["rear_axle"][1] - P["R_r"]])
    jac = phi.jacobian(qm).xreplace(zero_q)
    grad_len = sp.Matrix([ext_rear]).jacobian(qm).xreplace(zero_q)
    lin["to_min"] = jac.inv()
    lin["shock_gradient"] = grad_len  # dL/dq_min at the static position [m per unit]
    lin["frame_at_axles"] = (
        sp.Matrix([geo["front_static"][1], geo["rear_static"][1]]).jacobian(qm).xreplace(zero_q)
    )
    lin["shock_length"] = length.xreplace(zero_q)
    return _restore(lin)


# --------------------------------------------------------------------------------------------
# Derivation 2: sympy.physics.mechanics, Kane's method, force vectors
# --------------------------------------------------------------------------------------------


@lru_cache(maxsize=1)
def _kane() -> dict:
    P = _P
    q = dynamicsymbols("z_s theta s beta")
    u = dynamicsymbols("u_zs u_theta u_s u_beta")
    road = dynamicsymbols("road_front road_rear")
    force = dynamicsymbols("force_front force_rear")
    zs, th, s, be = q
    t = dynamicsymbols._t
    N = ReferenceFrame("N")  # ground (moving with the bike's constant forward speed)
    B = ReferenceFrame("B")  # frame
    S = ReferenceFrame("S")  # swingarm
    B.orient_axis(N, -N.y, th)  # y points left: about -y is nose-up
    S.orient_axis(B, -B.y, be)
    origin = Point("O")  # the rear-tyre contact point
    origin.set_vel(N, 0)

    def vec(frame, x, z):
        return x * frame.x + z * frame.z

    G = origin.locatenew("G", vec(N, P["x_G"], P["z_G"] + zs))
    G.set_vel(N, G.pos_from(origin).dt(N))

    def frame_point(name, x, z):
        pt = G.locatenew(name, vec(B, x - P["x_G"], z - P["z_G"]))
        pt.v2pt_theory(G, N, B)
        return pt

    fork_top = frame_point("F0", P["p"], P["R_f"])  # frame point on the fork axis
    down = sp.sin(P["epsilon"]) * B.x - sp.cos(P["epsilon"]) * B.z
    axle_f = fork_top.locatenew("axle_f", s * down)
    axle_f.set_vel(B, s.diff(t) * down)
    axle_f.v1pt_theory(fork_top, N, B)
    pivot = frame_point("P", P["x_P"], P["z_P"])
    arm = vec(S, -P["x_P"], P["R_r"] - P["z_P"])
    arm_len = _ARM_LEN  # |arm|, put back at the end
    axle_r = pivot.locatenew("axle_r", arm)
    arm_cg = pivot.locatenew("arm_cg", arm / 2)
    eye_b = pivot.locatenew("B", arm * (P["d_B"] / arm_len))
    for pt in (axle_r, arm_cg, eye_b):
        pt.v2pt_theory(pivot, N, S)
    eye_a = frame_point("A", P["x_A"], P["z_A"])

    bodies = [
        RigidBody("frame", G, B, P["m_s"], (inertia(B, 0, P["I_y"], 0), G)),
        Particle("front_unsprung", axle_f, P["m_uf"]),
        RigidBody("swingarm", arm_cg, S, P["m_sa"], (inertia(S, 0, P["I_sa"], 0), arm_cg)),
        Particle("rear_unsprung", axle_r, P["m_ur"]),
    ]
    loads = [(b.masscenter, -b.mass * G_SYM * N.z) for b in bodies]
    # fork: axial force pushing the axle down the axis and the frame the other way
    push_f = P["P_sf"] - P["k_sf"] * s - P["c_sf"] * s.diff(t) + force[0]
    loads += [(axle_f, push_f * down), (fork_top, -push_f * down)]
    # shock: along the current line A -> B
    ab = eye_b.pos_from(eye_a)
    length = ab.magnitude()
    zero_q = dict.fromkeys(q, 0)
    n_ab = ab / length
    rate = n_ab.dot(eye_b.vel(N) - eye_a.vel(N))
    push_r = P["P_sr"] - P["k_sr"] * (length - length.xreplace(zero_q)) - P["c_sr"] * rate
    push_r += force[1]
    loads += [(eye_b, push_r * n_ab), (eye_a, -push_r * n_ab)]
    # tyres: vertical, between the axle height and the road under it
    for axle, radius, r, k, c, pre in (
        (axle_f, P["R_f"], road[0], P["k_tf"], P["c_tf"], P["P_tf"]),
        (axle_r, P["R_r"], road[1], P["k_tr"], P["c_tr"], P["P_tr"]),
    ):
        height = axle.pos_from(origin).dot(N.z)
        defl_rate = axle.vel(N).dot(N.z) - r.diff(t)
        loads.append((axle, (pre - k * (height - radius - r) - c * defl_rate) * N.z))

    kd = [qi.diff(t) - ui for qi, ui in zip(q, u, strict=True)]
    km = KanesMethod(N, q_ind=q, u_ind=u, kd_eqs=kd)
    fr, frstar = km.kanes_equations(bodies, loads)
    to_u = {qi.diff(t): ui for qi, ui in zip(q, u, strict=True)}
    eom = (-(fr + frstar)).xreplace(to_u)
    lin = linearise_kane(eom, q, u, road, force, [P[k] for k in PRELOADS])
    heights = sp.Matrix([
        zs, th,
        axle_f.pos_from(origin).dot(N.z) - P["R_f"],
        axle_r.pos_from(origin).dot(N.z) - P["R_r"],
    ])  # fmt: skip
    jac = heights.jacobian(sp.Matrix(q)).xreplace(zero_q)
    lin["to_min"] = jac.inv()
    lin["shock_gradient"] = sp.Matrix([length]).jacobian(sp.Matrix(q)).xreplace(zero_q)
    lin["frame_at_axles"] = (
        sp.Matrix([fork_top.pos_from(origin).dot(N.z),
                   frame_point("rear_static", 0, P["R_r"]).pos_from(origin).dot(N.z)])
        .jacobian(sp.Matrix(q)).xreplace(zero_q)
    )  # fmt: skip
    lin["shock_length"] = length.xreplace(zero_q)
    return _restore(lin)


# --------------------------------------------------------------------------------------------
# Public interface
# --------------------------------------------------------------------------------------------


def _outputs(to_min, shock_gradient, frame_at_axles, par, eye, zeros, row_of) -> dict:
    """Linear output maps in q = (z_s, theta, z_uf, z_ur).

    Each output is ``y = q_row q + qd_row q' + qdd_row q'' + road_row r + road_vel_row r'
    + force_row u``.  Works on sympy matrices (``par`` gives symbols) and on numpy arrays
    (``par`` gives floats); ``row_of`` builds a 1x2 row.
    """
    a = to_min
    z4, z2 = zeros(1, 4), zeros(1, 2)
    e = eye(4)

    def row(q=z4, qd=z4, qdd=z4, road=z2, road_vel=z2, force=z2):
        return {"q": q, "qd": qd, "qdd": qdd, "road": road, "road_vel": road_vel, "force": force}

    travel_f = a[2:3, :]  # fork extension s
    travel_r = shock_gradient @ a  # shock extension dL
    frame = frame_at_axles @ a  # frame points at the axles' static positions, vertical
    out = {name: row(q=e[i : i + 1, :]) for i, name in enumerate(Q_OUT)}
    out["acc_s"] = row(qdd=e[0:1, :])
    out["acc_theta"] = row(qdd=e[1:2, :])
    out["travel_front"] = row(q=travel_f)
    out["travel_rear"] = row(q=travel_r)
    out["wheel_travel_front"] = row(q=frame[0:1, :] - e[2:3, :])
    out["wheel_travel_rear"] = row(q=frame[1:2, :] - e[3:4, :])
    # element forces pushing the ends apart, dynamic part (no preload, no actuator)
    out["susp_force_front"] = row(q=-par("k_sf") * travel_f, qd=-par("c_sf") * travel_f)
    out["susp_force_rear"] = row(q=-par("k_sr") * travel_r, qd=-par("c_sr") * travel_r)
    # tyre load added to the static one: -(k_t (z_u - r) + c_t (z_u' - r'))
    tyres = (("front", 2, "k_tf", "c_tf", (1, 0)), ("rear", 3, "k_tr", "c_tr", (0, 1)))
    for name, i, k, c, r in tyres:
        out[f"tire_force_{name}"] = row(
            q=-par(k) * e[i : i + 1, :], qd=-par(c) * e[i : i + 1, :],
            road=par(k) * row_of(r), road_vel=par(c) * row_of(r),
        )  # fmt: skip
    return out


def _preloads_closed_form(shock_gradient_beta) -> dict:
    """Static preloads [N] by free-body balances (independent of either route's statics).

    Whole bike: the tyres carry the weight, and moments about the rear contact point give the
    front load (the swingarm CG is at x_P / 2).  Fork slider: axial balance of tyre load and
    slider weight.  Swingarm + rear wheel, virtual rotation about the pivot (axle and arm CG
    drop by x_P and x_P / 2 per radian, the shock lengthens by dL/dbeta):
    ``-(P_tr - m_ur g) x_P + m_sa g x_P / 2 + P_sr dL/dbeta = 0``.
    """
    P, g = _P, G_SYM
    weight = g * (P["m_s"] + P["m_uf"] + P["m_sa"] + P["m_ur"])
    p_tf = g * (P["m_s"] * P["x_G"] + P["m_uf"] * P["p"] + P["m_sa"] * P["x_P"] / 2) / P["p"]
    p_tr = weight - p_tf
    p_sf = (p_tf - P["m_uf"] * g) * sp.cos(P["epsilon"])
    p_sr = P["x_P"] * (p_tr - P["m_ur"] * g - P["m_sa"] * g / 2) / shock_gradient_beta
    return {"P_sf": p_sf, "P_sr": p_sr, "P_tf": p_tf, "P_tr": p_tr}


def inplane_reference(method: str = "hand") -> dict:
    """Linearised ``motorcycle_inplane`` about its static equilibrium (see the module doc).

    Parameters
    ----------
    method : {"hand", "kane"}
        Hand-written energies, or sympy.physics.mechanics with Kane's method and force
        vectors.  The two share no derivation code.

    Returns
    -------
    dict
        ``"q"`` (``z_s, theta, z_uf, z_ur``), ``"road"``, ``"force"``; ``"M", "C", "K",
        "E_road", "E_road_vel", "E_force"`` in q for
        ``M q'' + C q' + K q = E_road r + E_road_vel r' + E_force u``; the same in the minimal
        coordinates ``"q_min"`` = ``(z_s, theta, s, beta)`` under ``"min"``; ``"to_min"``
        (``q_min = to_min q`` to first order); ``"static"`` ``(A, b)``: the static equations
        ``A P = b`` for the preloads ``P = (P_sf, P_sr, P_tf, P_tr)`` [N] (compressive static
        forces of fork, shock and tyres, linear in them; :func:`inplane_numeric` solves them);
        ``"preloads"`` (name -> closed form in the parameters and ``g`` by free-body
        balances; the tests check it solves ``"static"``);
        ``"outputs"`` (name -> coefficient rows ``q, qd, qdd, road, road_vel, force``);
        ``"shock_length"`` (static eye-to-eye L_0 [m]), ``"shock_gradient"`` (dL/dq_min at
        the static position) and ``"motion_ratio_rear"`` (|dL/dz_axle| with the frame held
        [-]).  Matrices hold the parameter symbols of :data:`PARAMS`, ``g`` and the preload
        symbols of :data:`PRELOADS`.
    """
    if method not in ("hand", "kane"):
        raise ValueError(f"method must be 'hand' or 'kane', got {method!r}")
    lin = _hand() if method == "hand" else _kane()
    # fresh copies: callers may mutate the matrices, the cache must stay intact
    lin = {k: tuple(m.copy() for m in v) if isinstance(v, tuple) else v.copy()
           for k, v in lin.items()}  # fmt: skip
    minimal = {k: lin[k] for k in LIN_KEYS}
    out = change_coordinates(minimal, lin["to_min"])
    out.update({
        "q": list(Q_OUT), "road": list(ROAD), "force": list(FORCE), "min": minimal,
        "q_min": list(Q_MIN), "to_min": lin["to_min"], "static": lin["static"],
        "outputs": _outputs(
            lin["to_min"], lin["shock_gradient"], lin["frame_at_axles"], _P.__getitem__,
            sp.eye, sp.zeros, lambda r: sp.Matrix([list(r)]),
        ),
        "preloads": _preloads_closed_form(lin["shock_gradient"][3]),
        "shock_length": lin["shock_length"],
        "shock_gradient": lin["shock_gradient"],
        # frame held: dz_axle = -x_P dbeta, so |dL/dz_axle| = |dL/dbeta| / x_P
        "motion_ratio_rear": sp.Abs(lin["shock_gradient"][3] / _P["x_P"]),
    })  # fmt: skip
    return out


@lru_cache(maxsize=2)
def _lambdified(method: str):
    """numpy functions of (params, g, preloads) for the minimal-coordinate pieces only."""
    lin = _hand() if method == "hand" else _kane()
    args = [_P[k] for k in (*PARAMS, *PRELOADS)] + [G_SYM]
    pieces = {k: lin[k] for k in LIN_KEYS}
    pieces.update({"A": lin["static"][0], "b": lin["static"][1]})
    for key in ("to_min", "shock_gradient", "frame_at_axles"):
        pieces[key] = lin[key]
    pieces["shock_length"] = sp.Matrix([lin["shock_length"]])
    return {k: sp.lambdify(args, m, "numpy", cse=True) for k, m in pieces.items()}


def inplane_numeric(values: dict, method: str = "hand", g: float = G_VALUE) -> dict:
    """Numeric version of :func:`inplane_reference` for one parameter dict.

    ``values`` maps every key of :data:`PARAMS` to a float (SI); ``g`` [m/s^2].  The preloads
    are solved from the static equations.  Returns numpy arrays under the keys of
    :func:`inplane_reference` (``"min"`` a dict of arrays, ``"outputs"`` name -> part ->
    1-row array), ``"preloads"`` (name -> [N]), and floats ``"motion_ratio_rear"`` [-],
    ``"shock_length"`` [m].
    """
    missing = [k for k in PARAMS if k not in values]
    if missing:
        raise KeyError(f"missing parameters: {missing}")
    fns = _lambdified(method)
    base = [float(values[k]) for k in PARAMS]
    nan4 = [0.0] * len(PRELOADS)
    a = np.asarray(fns["A"](*base, *nan4, float(g)), dtype=float)
    b = np.asarray(fns["b"](*base, *nan4, float(g)), dtype=float).ravel()
    pre = np.linalg.solve(a, b)
    full = [*base, *pre, float(g)]
    num = {k: np.atleast_2d(np.asarray(f(*full), dtype=float)) for k, f in fns.items()}
    minimal = {k: num[k] for k in LIN_KEYS}
    t = num["to_min"]
    out = {k: t.T @ minimal[k] @ t for k in ("M", "C", "K")}
    out.update({k: t.T @ minimal[k] for k in ("E_road", "E_road_vel", "E_force")})
    par = {**{k: float(values[k]) for k in PARAMS}}
    out.update({
        "q": list(Q_OUT), "road": list(ROAD), "force": list(FORCE), "q_min": list(Q_MIN),
        "min": minimal, "to_min": t,
        "preloads": dict(zip(PRELOADS, (float(x) for x in pre), strict=True)),
        "outputs": _outputs(
            t, num["shock_gradient"], num["frame_at_axles"], par.__getitem__,
            np.eye, lambda m, n: np.zeros((m, n)), lambda r: np.array([r], dtype=float),
        ),
        "shock_length": float(num["shock_length"][0, 0]),
        "shock_gradient": num["shock_gradient"],
        "motion_ratio_rear": abs(float(num["shock_gradient"][0, 3]) / par["x_P"]),
    })  # fmt: skip
    return out
