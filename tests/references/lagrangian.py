"""Independent reference equations of motion, derived with ``sympy.physics.mechanics``.

These are a test oracle for the linear-graph engine and deliberately share no code with it.
Every model is derived by Lagrange's method (``LagrangesMethod``): kinetic energy from
``Particle``/``RigidBody`` objects, a potential made of gravity and preloaded springs, and the
dampers, actuators (and, for the unilateral tyre, the tyre) as applied forces on ``Point``
objects.  The linear matrices are then read off as Jacobians of the Lagrange equations at the
reference configuration; nothing below types a final matrix by hand.

Conventions (shared with the engine)
-------------------------------------
* z is up; every coordinate is measured from the static equilibrium.
* A spring-damper with extension ``delta`` carries the tension ``k delta + c delta' - P`` where
  ``P`` is its static compressive preload: positive forces resist extension.
* A suspension element acts between a body point (top) and an unsprung mass (bottom), so its
  extension is ``z_point - z_u``; a tyre acts between the unsprung mass and the road
  displacement ``r``, extension ``z_u - r``, so the tyre damper force is ``c_t (z_u' - r')``.
* An actuator force ``u`` acts in parallel with a suspension and is positive when it pushes the
  two ends apart (up on the body, down on the wheel).

Every returned linear model is a dict::

    {"q": [coordinate names], "road": [road input names], "force": [force input names],
     "M", "C", "K", "E_road", "E_road_vel", "E_force"}

for ``M q'' + C q' + K q = E_road r + E_road_vel r' + E_force u``.  All parameters are plain
``sympy.Symbol(name)`` without assumptions, so they are identical to the engine's symbols.

Why gravity drops out of the linear terms
------------------------------------------
Each spring gets an unknown preload, and the preloads are solved from the static equations at
``q = 0``; gravity is therefore balanced exactly in the reference configuration and only the
constant (zeroth-order) terms of the Lagrange equations contain ``g``.  For the translating
masses gravity and a preload are constant forces, whose potential is linear in the coordinates,
so they add nothing to the Jacobians.  For the pitching body, the work of the constant
preload ``P`` of a spring attached at the body-fixed vector ``(x_p, h_p)`` (forward, up) goes
through the height ``z_s + x_p sin(theta) + h_p cos(theta)``; its second derivative in theta at
``theta = 0`` is ``-h_p``, so it would add ``-P h_p`` (a "geometric stiffness") to
``K[theta, theta]``.  Every attachment point here lies on the body's horizontal line through the
CG (``h_p = 0``: ``(a, 0)`` and ``(-b, 0)``), so that term vanishes, and the gravity force acts at
the CG itself; hence ``g`` and the preloads appear nowhere in M, C, K or the E matrices.  Each
derivation asserts this.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import lru_cache

import numpy as np
import sympy as sp
from sympy.physics.mechanics import (
    LagrangesMethod,
    Particle,
    Point,
    ReferenceFrame,
    RigidBody,
    dynamicsymbols,
    inertia,
    kinetic_energy,
)

__all__ = [
    "MOTORCYCLE_PARAMS",
    "half_car_bounce_pitch",
    "mass_chain",
    "motorcycle",
    "motorcycle_nonlinear_rhs",
    "quarter_car",
    "quarter_car_closed_forms",
    "single_mass",
]

T = dynamicsymbols._t
G_SYM = sp.Symbol("g")

MOTORCYCLE_PARAMS = (
    "m_s", "I_y", "m_uf", "m_ur", "a", "b",
    "k_sf", "k_sr", "c_sf", "c_sr", "k_tf", "k_tr", "c_tf", "c_tr",
)  # fmt: skip


def _S(name: str) -> sp.Symbol:
    """A plain symbol, no assumptions (identical to the engine's ``Symbol(name)``)."""
    return sp.Symbol(name)


# --------------------------------------------------------------------------------------------
# Mechanics scaffolding
# --------------------------------------------------------------------------------------------


class _System:
    """Collects bodies, potential energy and applied forces for one Lagrangian derivation."""

    def __init__(self) -> None:
        self.N = ReferenceFrame("N")
        self.O = Point("O")
        self.O.set_vel(self.N, 0)
        self.bodies: list = []
        self.potential = sp.Integer(0)
        self.forces: list[tuple[Point, object]] = []
        self.preloads: dict[str, sp.Symbol] = {}

    # geometry ------------------------------------------------------------------------------
    def vertical_point(self, name: str, z) -> Point:
        """A point that moves on the vertical through O at height ``z`` (coordinate or input)."""
        p = self.O.locatenew(name, z * self.N.z)
        p.set_vel(self.N, p.pos_from(self.O).dt(self.N))
        return p

    def height(self, p: Point):
        return p.pos_from(self.O).dot(self.N.z)

    def vz(self, p: Point):
        return p.vel(self.N).dot(self.N.z)

    # elements ------------------------------------------------------------------------------
    def particle(self, name: str, z, m) -> Point:
        p = self.vertical_point(name, z)
        self.bodies.append(Particle(name, p, m))
        self.potential += m * G_SYM * self.height(p)
        return p

    def spring(self, tag: str, top: Point, bottom: Point, k) -> None:
        """Vertical spring ``k`` with an unknown static compressive preload ``P_<tag>``."""
        preload = sp.Dummy(f"P_{tag}")
        self.preloads[tag] = preload
        delta = self.height(top) - self.height(bottom)
        self.potential += k * delta**2 / 2 - preload * delta

    def damper(self, top: Point, bottom: Point, c) -> None:
        tension = c * (self.vz(top) - self.vz(bottom))
        self.forces.append((top, -tension * self.N.z))
        self.forces.append((bottom, tension * self.N.z))

    def actuator(self, top: Point, bottom: Point, u) -> None:
        """Force ``u`` pushing ``top`` up and ``bottom`` down."""
        self.forces.append((top, u * self.N.z))
        self.forces.append((bottom, -u * self.N.z))

    def push_up(self, p: Point, f) -> None:
        self.forces.append((p, f * self.N.z))

    # derivation ----------------------------------------------------------------------------
    def lagrange(self, q: Sequence) -> LagrangesMethod:
        lagrangian = kinetic_energy(self.N, *self.bodies) - self.potential
        lm = LagrangesMethod(lagrangian, list(q), forcelist=self.forces, frame=self.N)
        lm.form_lagranges_equations()
        return lm


def _placeholders(funcs: Sequence, order: int, tag: str) -> dict:
    """Map ``f(t)`` (order 0) or its ``order``-th derivative to fresh dummies."""
    return {f.diff(T, order) if order else f: sp.Dummy(f"{tag}{i}") for i, f in enumerate(funcs)}


def _static_preloads(system: _System, eom: sp.Matrix, q, road, force) -> dict:
    """Solve the preloads that make q = 0 (with zero inputs) the static equilibrium."""
    zero = {}
    for funcs in (q, road):
        for order in (2, 1):
            zero.update({f.diff(T, order): 0 for f in funcs})
    zero.update({f: 0 for f in (*q, *road, *force)})
    static = eom.xreplace(zero)
    unknowns = list(system.preloads.values())
    sol = sp.solve(list(static), unknowns, dict=True)
    if len(sol) != 1 or set(sol[0]) != set(unknowns):
        raise RuntimeError("static preloads are not uniquely determined")
    # cancel, not factor/simplify: multivariate factorisation (Wang's algorithm) draws
    # random evaluation points and can, rarely, take many minutes.
    return {p: sp.cancel(v) for p, v in sol[0].items()}


def _linearise(eom: sp.Matrix, q, road, force) -> dict:
    """Jacobians of ``eom = 0`` (Lagrange form: M q'' + ... - Q) at the reference state."""
    maps = [
        _placeholders(q, 2, "qdd"),
        _placeholders(q, 1, "qd"),
        _placeholders(road, 1, "rd"),
        _placeholders(q, 0, "q"),
        _placeholders(road, 0, "r"),
        _placeholders(force, 0, "u"),
    ]
    rule = {k: v for m in maps for k, v in m.items()}
    expr = eom.xreplace(rule)  # top-down: derivatives are replaced before their functions
    if expr.atoms(sp.Derivative) or any(a.has(T) for a in expr.atoms(sp.Function)):
        raise RuntimeError("unreplaced time functions remain")
    at_zero = {v: 0 for v in rule.values()}
    residual = expr.xreplace(at_zero).applyfunc(lambda e: sp.cancel(sp.expand(e)))
    if residual != sp.zeros(*residual.shape):
        raise RuntimeError(f"q = 0 is not an equilibrium: {residual}")

    def jac(m: dict, sign: int) -> sp.Matrix:
        cols = list(m.values())
        if not cols:
            return sp.zeros(len(q), 0)
        return (sign * expr.jacobian(cols)).xreplace(at_zero).applyfunc(sp.expand)

    qdd, qd, rd, q0, r0, u0 = maps
    out = {
        "M": jac(qdd, 1),
        "C": jac(qd, 1),
        "K": jac(q0, 1),
        "E_road": jac(r0, -1),
        "E_road_vel": jac(rd, -1),
        "E_force": jac(u0, -1),
    }
    for key, mat in out.items():
        if G_SYM in mat.free_symbols or any(isinstance(s, sp.Dummy) for s in mat.free_symbols):
            raise RuntimeError(f"gravity or a preload leaked into {key}")
    return out


def _finish(system: _System, q, road, force) -> dict:
    lm = system.lagrange(q)
    eom = lm.eom
    preloads = _static_preloads(system, eom, q, road, force)
    eom = eom.xreplace(preloads)
    out = {
        "q": [str(f.func) for f in q],
        "road": [str(f.func) for f in road],
        "force": [str(f.func) for f in force],
    }
    out.update(_linearise(eom, q, road, force))
    return out


# --------------------------------------------------------------------------------------------
# Linear references
# --------------------------------------------------------------------------------------------


def single_mass() -> dict:
    """Mass ``m`` on spring ``k`` and damper ``c`` to a moving base ``r``; force ``u`` up on it.

    q = [z]; road = [r]; force = [u].  Expect M = [m], C = [c], K = [k], E_road = [k],
    E_road_vel = [c], E_force = [1].
    """
    z, r, u = dynamicsymbols("z r u")
    s = _System()
    mass = s.particle("mass", z, _S("m"))
    base = s.vertical_point("base", r)
    s.spring("k", mass, base, _S("k"))
    s.damper(mass, base, _S("c"))
    s.push_up(mass, u)
    return _finish(s, [z], [r], [u])


def quarter_car() -> dict:
    """Two-DOF quarter car: body ``m_s`` on (k_s, c_s) over wheel ``m_u`` on tyre (k_t, c_t).

    q = [z_s, z_u]; road = [r]; force = [u] (actuator between body and wheel, pushing apart).
    Symbols m_s, m_u, k_s, c_s, k_t, c_t.
    """
    zs, zu, r, u = dynamicsymbols("z_s z_u r u")
    s = _System()
    body = s.particle("body", zs, _S("m_s"))
    wheel = s.particle("wheel", zu, _S("m_u"))
    road = s.vertical_point("road", r)
    s.spring("s", body, wheel, _S("k_s"))
    s.damper(body, wheel, _S("c_s"))
    s.actuator(body, wheel, u)
    s.spring("t", wheel, road, _S("k_t"))
    s.damper(wheel, road, _S("c_t"))
    return _finish(s, [zs, zu], [r], [u])


def mass_chain(n: int) -> dict:
    """Vertical chain road(r) -(k_1,c_1)- m_1 -(k_2,c_2)- m_2 - ... - m_n (top free).

    q = [z_1..z_n]; road = [r]; force = [u_1..u_n] (force u_i up on mass i).
    Symbols m_i, k_i, c_i for i = 1..n.
    """
    if n < 1:
        raise ValueError("n must be >= 1")
    z = [dynamicsymbols(f"z_{i}") for i in range(1, n + 1)]
    u = [dynamicsymbols(f"u_{i}") for i in range(1, n + 1)]
    r = dynamicsymbols("r")
    s = _System()
    below = s.vertical_point("road", r)
    for i in range(1, n + 1):
        p = s.particle(f"mass_{i}", z[i - 1], _S(f"m_{i}"))
        s.spring(str(i), p, below, _S(f"k_{i}"))
        s.damper(p, below, _S(f"c_{i}"))
        s.push_up(p, u[i - 1])
        below = p
    return _finish(s, z, [r], u)


def _pitching_body(s: _System, zs, theta, m, inertia_y, a, b):
    """Rigid body with CG on the vertical through O; returns (front point, rear point).

    The body frame B is rotated by ``theta`` about the *right*-pointing axis (-N.y, with x
    forward, z up, y left), so positive theta is nose-up.  The attachment points are the
    body-fixed vectors (a, 0) and (-b, 0) (forward, up) from the CG.
    """
    B = ReferenceFrame("B")
    B.orient_axis(s.N, -s.N.y, theta)
    cg = s.vertical_point("cg", zs)
    body = RigidBody("body", cg, B, m, (inertia(B, 0, inertia_y, 0), cg))
    s.bodies.append(body)
    s.potential += m * G_SYM * s.height(cg)
    front = cg.locatenew("front", a * B.x)
    rear = cg.locatenew("rear", -b * B.x)
    front.v2pt_theory(cg, s.N, B)
    rear.v2pt_theory(cg, s.N, B)
    return front, rear


def _motorcycle_system(tyre_forces: tuple | None = None):
    """Build the 4-DOF bounce-pitch model.

    With ``tyre_forces=None`` the tyres are preloaded springs plus dampers.  Otherwise it is a
    pair of expressions (front, rear) for the *total* upward force of each tyre on its wheel,
    applied as a force (used for the unilateral tyre).
    """
    zs, theta, zuf, zur = dynamicsymbols("z_s theta z_uf z_ur")
    rf, rr, uf, ur = dynamicsymbols("r_f r_r u_f u_r")
    p = {name: _S(name) for name in MOTORCYCLE_PARAMS}
    s = _System()
    front, rear = _pitching_body(s, zs, theta, p["m_s"], p["I_y"], p["a"], p["b"])
    wf = s.particle("wheel_front", zuf, p["m_uf"])
    wr = s.particle("wheel_rear", zur, p["m_ur"])
    road_f = s.vertical_point("road_front", rf)
    road_r = s.vertical_point("road_rear", rr)
    s.spring("sf", front, wf, p["k_sf"])
    s.damper(front, wf, p["c_sf"])
    s.actuator(front, wf, uf)
    s.spring("sr", rear, wr, p["k_sr"])
    s.damper(rear, wr, p["c_sr"])
    s.actuator(rear, wr, ur)
    if tyre_forces is None:
        s.spring("tf", wf, road_f, p["k_tf"])
        s.damper(wf, road_f, p["c_tf"])
        s.spring("tr", wr, road_r, p["k_tr"])
        s.damper(wr, road_r, p["c_tr"])
    else:
        s.push_up(wf, tyre_forces[0])
        s.push_up(wr, tyre_forces[1])
    q, road, force = [zs, theta, zuf, zur], [rf, rr], [uf, ur]
    heights = {"front": s.height(front), "rear": s.height(rear)}
    return s, q, road, force, heights


@lru_cache(maxsize=1)
def _motorcycle_symbolic():
    s, q, road, force, heights = _motorcycle_system()
    lm = s.lagrange(q)
    preloads = _static_preloads(s, lm.eom, q, road, force)
    named = {tag: preloads[d] for tag, d in s.preloads.items()}
    lin = _linearise(lm.eom.xreplace(preloads), q, road, force)
    nonlinear = {
        "q": q,
        "road": road,
        "force": force,
        "g": G_SYM,
        "mass_matrix": lm.mass_matrix.xreplace(preloads),
        "forcing": lm.forcing.xreplace(preloads).applyfunc(lambda e: sp.cancel(sp.expand(e))),
        "eom": lm.eom.xreplace(preloads),
        "preloads": named,
        "heights": heights,
    }
    return q, road, force, lin, nonlinear


def motorcycle() -> dict:
    """4-DOF motorcycle bounce-pitch model.

    q = [z_s, theta, z_uf, z_ur] (theta nose-up); road = [r_f, r_r]; force = [u_f, u_r]
    (actuators in parallel with the front and rear suspensions, pushing body and wheel apart).
    Symbols m_s, I_y, m_uf, m_ur, a, b, k_sf, k_sr, c_sf, c_sr, k_tf, k_tr, c_tf, c_tr.

    The front/rear attachment heights come from rotating the body-fixed vectors (a, 0) and
    (-b, 0): ``z_s + a sin(theta)`` and ``z_s - b sin(theta)``; the springs and dampers act
    vertically on the vertical (z) separations.  The linear matrices are the Jacobians at
    theta = 0 (see the module docstring for why g drops out).

    ``"nonlinear"`` holds the full equations ``mass_matrix(q) q'' = forcing(q, q', r, r', u)``
    with gravity ``g`` and the static preloads that make q = 0 the equilibrium:
    ``"q"``, ``"road"``, ``"force"`` (dynamicsymbols), ``"g"``, ``"mass_matrix"``,
    ``"forcing"``, ``"eom"`` (= mass_matrix q'' - forcing), ``"preloads"`` (compressive static
    forces, keys "sf", "sr", "tf", "tr") and ``"heights"`` (attachment point heights, keys
    "front", "rear").  The preloads are P_sf = m_s g b/(a+b), P_sr = m_s g a/(a+b),
    P_tf = P_sf + m_uf g, P_tr = P_sr + m_ur g.  See ``motorcycle_nonlinear_rhs`` for a numpy
    right-hand side.
    """
    q, road, force, lin, nonlinear = _motorcycle_symbolic()
    out = {
        "q": [str(f.func) for f in q],
        "road": [str(f.func) for f in road],
        "force": [str(f.func) for f in force],
    }
    out.update({k: v.copy() for k, v in lin.items()})
    out["nonlinear"] = dict(nonlinear)
    return out


def half_car_bounce_pitch() -> dict:
    """2-DOF bounce-pitch: body m_s, I_y on (k_f, c_f) at a ahead and (k_r, c_r) at b behind.

    The spring-dampers go straight from the body points to the road inputs.
    q = [z_s, theta] (theta nose-up); road = [r_f, r_r]; force = [u_f, u_r], where u_f, u_r
    are forces in parallel with the front/rear spring-dampers, pushing the body point up (the
    reaction goes into the road and does no work).  Symbols m_s, I_y, a, b, k_f, k_r, c_f, c_r.
    """
    zs, theta = dynamicsymbols("z_s theta")
    rf, rr, uf, ur = dynamicsymbols("r_f r_r u_f u_r")
    s = _System()
    front, rear = _pitching_body(s, zs, theta, _S("m_s"), _S("I_y"), _S("a"), _S("b"))
    road_f = s.vertical_point("road_front", rf)
    road_r = s.vertical_point("road_rear", rr)
    s.spring("f", front, road_f, _S("k_f"))
    s.damper(front, road_f, _S("c_f"))
    s.push_up(front, uf)
    s.spring("r", rear, road_r, _S("k_r"))
    s.damper(rear, road_r, _S("c_r"))
    s.push_up(rear, ur)
    return _finish(s, [zs, theta], [rf, rr], [uf, ur])


# --------------------------------------------------------------------------------------------
# Nonlinear motorcycle right-hand side
# --------------------------------------------------------------------------------------------


@lru_cache(maxsize=1)
def _motorcycle_force_driven():
    """Motorcycle EOM with the total tyre forces as free symbols F_tf, F_tr (up on wheels)."""
    ftf, ftr = sp.Dummy("F_tf"), sp.Dummy("F_tr")
    s, q, road, force, _ = _motorcycle_system(tyre_forces=(ftf, ftr))
    lm = s.lagrange(q)
    # Suspension preloads: same statics as the spring-tyre model (the tyres carry everything).
    _, _, _, _, nonlinear = _motorcycle_symbolic()
    pre = nonlinear["preloads"]
    subs = {s.preloads["sf"]: pre["sf"], s.preloads["sr"]: pre["sr"]}
    return q, force, (ftf, ftr), lm.mass_matrix.xreplace(subs), lm.forcing.xreplace(subs), pre


def motorcycle_nonlinear_rhs(params: dict, unilateral: bool = False) -> Callable:
    """Numpy right-hand side of the full nonlinear motorcycle model (see ``motorcycle``).

    ``params`` maps the symbol names (m_s, I_y, m_uf, m_ur, a, b, k_sf, k_sr, c_sf, c_sr,
    k_tf, k_tr, c_tf, c_tr; optional g, default 9.81) to numbers.  Returns
    ``f(t, y, r_f, r_f_dot, r_r, r_r_dot, u_f=0.0, u_r=0.0) -> dy/dt`` with
    ``y = [z_s, theta, z_uf, z_ur, z_s', theta', z_uf', z_ur']``, all deviations from the static
    equilibrium (as are the road displacements).  Gravity and the static preloads are included,
    so ``f(t, 0, 0, 0, 0, 0) == 0``.

    The total upward tyre force is ``P_t - k_t (z_u - r) - c_t (z_u' - r')`` with the static
    load ``P_t``; with ``unilateral=True`` it is ``max(that, 0)`` (a tyre cannot pull).
    """
    missing = [k for k in MOTORCYCLE_PARAMS if k not in params]
    if missing:
        raise KeyError(f"missing parameters: {missing}")
    values = {_S(k): float(params[k]) for k in MOTORCYCLE_PARAMS}
    values[G_SYM] = float(params.get("g", 9.81))

    q, force, ftyre, mass, forcing, pre = _motorcycle_force_driven()
    qs = [sp.Dummy(f"q{i}") for i in range(4)]
    qds = [sp.Dummy(f"qd{i}") for i in range(4)]
    rule = {f.diff(T): d for f, d in zip(q, qds, strict=True)}
    rule.update({f: d for f, d in zip(q, qs, strict=True)})
    us = [sp.Dummy("uf"), sp.Dummy("ur")]
    rule.update({f: d for f, d in zip(force, us, strict=True)})
    args = (*qs, *qds, *ftyre, *us)
    mass_fn = sp.lambdify(args, mass.xreplace(rule).xreplace(values), "numpy")
    forcing_fn = sp.lambdify(args, forcing.xreplace(rule).xreplace(values), "numpy")

    p_tf = float(pre["tf"].xreplace(values))
    p_tr = float(pre["tr"].xreplace(values))
    k_tf, k_tr = values[_S("k_tf")], values[_S("k_tr")]
    c_tf, c_tr = values[_S("c_tf")], values[_S("c_tr")]

    def rhs(t, y, r_f, r_f_dot, r_r, r_r_dot, u_f=0.0, u_r=0.0):
        y = np.asarray(y, dtype=float)
        pos, vel = y[:4], y[4:]
        f_tf = p_tf - k_tf * (pos[2] - r_f) - c_tf * (vel[2] - r_f_dot)
        f_tr = p_tr - k_tr * (pos[3] - r_r) - c_tr * (vel[3] - r_r_dot)
        if unilateral:
            f_tf, f_tr = max(f_tf, 0.0), max(f_tr, 0.0)
        a = (*pos, *vel, f_tf, f_tr, u_f, u_r)
        mass_num = np.asarray(mass_fn(*a), dtype=float)
        acc = np.linalg.solve(mass_num, np.asarray(forcing_fn(*a), dtype=float).ravel())
        return np.concatenate([vel, acc])

    return rhs


# --------------------------------------------------------------------------------------------
# Quarter-car closed forms
# --------------------------------------------------------------------------------------------


def quarter_car_closed_forms() -> dict:
    """Closed forms for the 2-DOF quarter car (REFERENCES.md), checked in the tests.

    Symbols m_s, m_u, k_s, c_s, k_t, omega, W.  The variances assume no tyre damping
    (c_t = 0) and a road *velocity* r' that is white noise with E[w(t) w(s)] = W delta(t - s)
    (so W is half the one-sided PSD of r').  ``F_t`` is the dynamic tyre force k_t (z_u - r).

    Keys: ``"frequency_equation"`` (expression in omega equal to zero at the undamped natural
    frequencies), ``"var_body_acc"`` E[z_s''^2], ``"var_travel"`` E[(z_s - z_u)^2],
    ``"var_tyre_force"`` E[F_t^2], and the symbols ``"omega"``, ``"W"``.
    """
    ms, mu, ks, cs, kt = (_S(n) for n in ("m_s", "m_u", "k_s", "c_s", "k_t"))
    omega, w = _S("omega"), _S("W")
    freq = omega**4 - omega**2 * (ks / ms + (ks + kt) / mu) + ks * kt / (ms * mu)
    var_acc = (w / 2) * (kt * cs / ms**2 + ks**2 * (ms + mu) / (cs * ms**2))
    var_travel = (w / 2) * (ms + mu) / cs
    var_tyre = (w / 2) * (
        cs * kt * (ms + mu) ** 2 / ms**2
        + (ks**2 * (ms + mu) ** 3 - 2 * ks * kt * ms * mu * (ms + mu) + kt**2 * ms**2 * mu)
        / (cs * ms**2)
    )
    return {
        "frequency_equation": freq,
        "var_body_acc": var_acc,
        "var_travel": var_travel,
        "var_tyre_force": var_tyre,
        "omega": omega,
        "W": w,
    }
