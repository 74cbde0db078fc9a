"""Independent reference for ``motorcycle_inplane_rider`` (issue 15): the in-plane bike of
:mod:`references.inplane` plus a rider on the seat, by the same hand-written Lagrangian.

Written from the issue's text only (no motovert model code is read or imported).  The rider
is a point mass ``m_r`` [kg] that moves vertically only (its forward motion is the bike's,
removed in axes moving with it); coordinate ``z_r`` [m], its vertical displacement from the
static position.  The seat is a vertical spring-damper ``k_r`` [N/m], ``c_r`` [N s/m] from
the frame's seat point ``S``, ``l_r`` [m] behind the frame's centre of mass on its
horizontal line (``S = G + (0, z_s) + Rot(theta) (-l_r, 0)``), to the rider, extension
``e = z_r - (z_S - z_S0)``, compressive static preload ``P_seat`` [N].  Added to the bike's
energies:

* kinetic ``m_r z_r'^2 / 2``;
* potential ``m_r g z_r + k_r e^2 / 2 - P_seat e``;
* dissipation ``c_r e'^2 / 2``.

The frame's ``m_s``, ``I_y``, ``x_G``, ``z_G`` are the frame's without the rider.  The
coordinates are the bike's ``(z_s, theta, z_uf, z_ur)`` and ``z_r``.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import sympy as sp

from .inplane import PARAMS as BIKE_PARAMS
from .inplane import PRELOADS as BIKE_PRELOADS
from .inplane import _restore, hand_energies
from .planar import G_SYM, G_VALUE, linearise_energies

__all__ = ["PARAMS", "PRELOADS", "rider_numeric"]

#: The bike's keys and the rider's (SI).
PARAMS = (*BIKE_PARAMS, "m_r", "k_r", "c_r", "l_r")
#: Static compressive preloads [N]: the bike's four and the seat's.
PRELOADS = (*BIKE_PRELOADS, "P_seat")
_P = {k: sp.Symbol(k) for k in (*PARAMS, *PRELOADS)}


@lru_cache(maxsize=1)
def _linear() -> dict:
    P = _P
    q = sp.symbols("z_s theta s beta z_r")
    qd = sp.symbols("z_s_dot theta_dot s_dot beta_dot z_r_dot")
    road = sp.symbols("road_front road_rear")
    road_vel = sp.symbols("road_front_dot road_rear_dot")
    force = sp.symbols("force_front force_rear")
    zs, th, _, _, zr = q
    qm, qdm = sp.Matrix(q), sp.Matrix(qd)
    geo, kinetic, potential, dissipation, work = hand_energies(q, qd, road, road_vel, force)
    # the seat point's height change: G's height plus the rotated arm (-l_r, 0)'s z
    seat_rise = zs - P["l_r"] * sp.sin(th)
    ext = zr - seat_rise
    ext_rate = (sp.Matrix([ext]).jacobian(qm) * qdm)[0, 0]
    kinetic += P["m_r"] * qd[4] ** 2 / 2
    potential += G_SYM * P["m_r"] * zr + P["k_r"] * ext**2 / 2 - P["P_seat"] * ext
    dissipation += P["c_r"] * ext_rate**2 / 2
    lin = linearise_energies(kinetic, potential, dissipation, work, q, qd, road, road_vel,
                             force, [P[k] for k in PRELOADS])
    phi = sp.Matrix([zs, th, geo["front_axle"][1] - P["R_f"], geo["rear_axle"][1] - P["R_r"],
                     zr])
    lin["to_min"] = phi.jacobian(qm).xreplace(dict.fromkeys(q, 0)).inv()
    return _restore(lin)


@lru_cache(maxsize=1)
def _lambdified():
    lin = _linear()
    args = [_P[k] for k in (*PARAMS, *PRELOADS)] + [G_SYM]
    pieces = {k: lin[k] for k in ("M", "C", "K", "to_min")}
    pieces.update({"A": lin["static"][0], "b": lin["static"][1]})
    return {k: sp.lambdify(args, m, "numpy", cse=True) for k, m in pieces.items()}


def rider_numeric(values: dict, g: float = G_VALUE) -> dict:
    """``M``, ``C``, ``K`` [kg, N s/m, N/m and their lever-arm forms] in the coordinates
    ``(z_s, theta, z_uf, z_ur, z_r)`` and the static ``preloads`` [N] (name -> value) for one
    parameter dict holding every key of :data:`PARAMS` (SI); ``g`` [m/s^2]."""
    fns = _lambdified()
    base = [float(values[k]) for k in PARAMS]
    zeros = [0.0] * len(PRELOADS)
    a = np.asarray(fns["A"](*base, *zeros, float(g)), dtype=float)
    b = np.asarray(fns["b"](*base, *zeros, float(g)), dtype=float).ravel()
    pre = np.linalg.solve(a, b)
    full = [*base, *pre, float(g)]
    t = np.asarray(fns["to_min"](*full), dtype=float)
    out = {k: t.T @ np.asarray(fns[k](*full), dtype=float) @ t for k in ("M", "C", "K")}
    out["preloads"] = dict(zip(PRELOADS, (float(x) for x in pre), strict=True))
    return out

