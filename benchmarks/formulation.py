"""Time motovert's graph formulation against sympy.physics.mechanics on the same systems.

Run from the repository root::

    python benchmarks/formulation.py                 # motorcycle, chains N = 2 ... 128
    python benchmarks/formulation.py 2 4 8           # only these chain sizes (and the motorcycle)
    python benchmarks/formulation.py --repeat 3 --mechanics-max 16 2 4 8 16 32

Every side does the whole job from a fresh description to the symbolic linear matrices
``M, C, K, E_road, E_road_vel, E_force`` about the static equilibrium, gravity included:

* **motovert**: build the linear graph, ``formulate``, ``solve_preloads`` (static balance),
  ``substitute``, ``linearize`` and read the six matrices (they are computed lazily);
* **Kane**: particles / a rigid body, points, forces and ``KanesMethod.kanes_equations``;
* **Lagrange**: the same with a potential and ``LagrangesMethod``;

both mechanics sides then solve the spring preloads for static balance and take the
Jacobians of the equations at the reference state.

Each timed run starts from a fresh description with sympy's cache cleared, so no side
profits from earlier work.  The *first* run of each side is reported apart (it pays
sympy's lazy imports and motovert's first-use set-up); *best* is the best of the
``--repeat`` (default 5) runs.  Ratios are motovert / mechanics (< 1: motovert faster);
the growth exponent is the log-log slope of motovert's best times between chain sizes.
Mechanics sides run up to ``--mechanics-max`` (default 32: Kane takes minutes beyond).
The sides' matrices are checked equal (outside the timing).  Times are the CPU time of
the process (``time.process_time``: every side is single-threaded sympy, and CPU time is
far steadier than wall time on a machine other jobs share).
"""

import argparse
import math
import time

import sympy as sp
from sympy.core.cache import clear_cache
from sympy.physics.mechanics import (
    KanesMethod,
    LagrangesMethod,
    Particle,
    Point,
    ReferenceFrame,
    RigidBody,
    dynamicsymbols,
    inertia,
)

from motovert.graph import (
    ForceDriver,
    LinearGraph,
    Mass,
    MotionDriver,
    SpringDamper,
    formulate,
    solve_preloads,
)
from motovert.models import motorcycle as motorcycle_module

__all__ = ["chain_graph", "motovert_linear", "motovert_chain", "motovert_motorcycle",
           "mechanics_chain", "mechanics_motorcycle", "kane_chain", "kane_motorcycle",
           "same_matrices", "best_time", "timings", "cases", "main"]

KEYS = ("M", "C", "K", "E_road", "E_road_vel", "E_force")
SIZES = (2, 4, 8, 16, 32, 64, 128)
G = sp.Symbol("g")
T = dynamicsymbols._t


# --------------------------------------------------------------------------------------------
# motovert
# --------------------------------------------------------------------------------------------


def chain_graph(n):
    """road r -(k_1, c_1)- m_1 -(k_2, c_2)- ... - m_n: weights, preloads F_i, force u_i up."""
    graph = LinearGraph("Q", nodes=["R", *(f"A{i}" for i in range(1, n + 1))])
    graph.add(MotionDriver("N", "Q", "R", input="r"))
    below, preloads = "R", []
    for i in range(1, n + 1):
        m, F = sp.Symbol(f"m_{i}"), sp.Symbol(f"F_{i}")
        graph.add(Mass(f"M{i}", "Q", f"A{i}", m=m, coordinate=f"z_{i}"))
        graph.add(SpringDamper(f"K{i}", below, f"A{i}", k=sp.Symbol(f"k_{i}"),
                               c=sp.Symbol(f"c_{i}"), preload=F))
        graph.add(ForceDriver(f"W{i}", "Q", f"A{i}", value=-m * G))
        graph.add(ForceDriver(f"U{i}", "Q", f"A{i}", input=f"u_{i}"))
        below = f"A{i}"
        preloads.append(F)
    return graph, preloads


def motovert_linear(graph, preloads, coordinate_order=None):
    """Formulate, balance, linearise: the six symbolic matrices as a dict."""
    eom = formulate(graph, coordinate_order=coordinate_order)
    linear = eom.substitute(solve_preloads(eom, preloads)).linearize()
    return {key: getattr(linear, key) for key in KEYS}


def motovert_chain(n):
    """The chain of ``n`` masses, from a fresh graph."""
    return motovert_linear(*chain_graph(n))


def motovert_motorcycle():
    """The 4-DOF motorcycle from a fresh graph (the zoo's builder, not its cached model)."""
    return motovert_linear(motorcycle_module.motorcycle_graph(), list(motorcycle_module.PRELOADS),
                           coordinate_order=["z_s", "theta", "z_uf", "z_ur"])


# --------------------------------------------------------------------------------------------
# sympy.physics.mechanics
# --------------------------------------------------------------------------------------------


def _linearise(eom, groups, preloads):
    """The static preloads and the Jacobians of ``eom`` at the reference state.

    ``groups`` are (accelerations, velocities, road rates, coordinates, roads, forces),
    each replaced by a plain symbol (top-down, so derivatives go before their functions);
    the preloads solve the static equations; M, C, K and the input maps are the Jacobians
    at zero.
    """
    plain = [[sp.Dummy() for _ in g] for g in groups]
    rule = {f: s for g, p in zip(groups, plain, strict=True) for f, s in zip(g, p, strict=True)}
    expr = eom.xreplace(rule)
    rest = {s: 0 for p in plain for s in p}
    (solution,) = sp.linsolve(list(expr.xreplace(rest)), preloads)
    expr = expr.xreplace(dict(zip(preloads, solution, strict=True)))
    qdd, qd, rd, q0, r0, u0 = plain

    def jac(cols, sign):
        return (sign * expr.jacobian(cols)).xreplace(rest).applyfunc(sp.expand)

    return {"M": jac(qdd, 1), "C": jac(qd, 1), "K": jac(q0, 1), "E_road": jac(r0, -1),
            "E_road_vel": jac(rd, -1), "E_force": jac(u0, -1)}


class _Lagrangian:
    """Particles, a potential (gravity, preloaded springs) and applied forces on points."""

    def __init__(self):
        self.N = ReferenceFrame("N")
        self.O = Point("O")
        self.O.set_vel(self.N, 0)
        self.bodies, self.forces, self.preloads = [], [], []
        self.potential = sp.Integer(0)

    def point(self, name, z):
        p = self.O.locatenew(name, z * self.N.z)
        p.set_vel(self.N, z.diff(T) * self.N.z)
        return p

    def height(self, p):
        return p.pos_from(self.O).dot(self.N.z)

    def vz(self, p):
        return p.vel(self.N).dot(self.N.z)

    def particle(self, name, z, m):
        p = self.point(name, z)
        self.bodies.append(Particle(name, p, m))
        self.potential += m * G * z
        return p

    def spring_damper(self, top, bottom, k, c, *, bottom_moves=True):
        """Spring k with an unknown compressive preload and damper c between two points."""
        preload = sp.Symbol(f"P_{len(self.preloads)}")
        self.preloads.append(preload)
        delta = self.height(top) - self.height(bottom)
        self.potential += k * delta**2 / 2 - preload * delta
        tension = c * (self.vz(top) - self.vz(bottom))
        self.forces.append((top, -tension * self.N.z))
        if bottom_moves:
            self.forces.append((bottom, tension * self.N.z))

    def push(self, p, f):
        self.forces.append((p, f * self.N.z))

    def linear(self, q, road, force):
        """Lagrange's equations, static preloads, Jacobians at the reference state."""
        kinetic = sum(b.kinetic_energy(self.N) for b in self.bodies)
        lm = LagrangesMethod(kinetic - self.potential, q, forcelist=self.forces, frame=self.N)
        eom = lm.form_lagranges_equations()
        groups = [[f.diff(T, 2) for f in q], [f.diff(T) for f in q], [f.diff(T) for f in road],
                  list(q), list(road), list(force)]
        return _linearise(eom, groups, self.preloads)


def mechanics_chain(n):
    """The chain of ``n`` masses by Lagrange's method."""
    z = [dynamicsymbols(f"z_{i}") for i in range(1, n + 1)]
    u = [dynamicsymbols(f"u_{i}") for i in range(1, n + 1)]
    r = dynamicsymbols("r")
    s = _Lagrangian()
    below, moves = s.point("road", r), False
    for i in range(1, n + 1):
        p = s.particle(f"mass_{i}", z[i - 1], sp.Symbol(f"m_{i}"))
        s.spring_damper(p, below, sp.Symbol(f"k_{i}"), sp.Symbol(f"c_{i}"), bottom_moves=moves)
        s.push(p, u[i - 1])
        below, moves = p, True
    return s.linear(z, [r], u)


def mechanics_motorcycle():
    """The 4-DOF motorcycle by Lagrange's method (pitch nose-up about -N.y)."""
    p = {k: sp.Symbol(k) for k in motorcycle_module.SCHEMA}
    zs, theta, zuf, zur = q = dynamicsymbols("z_s theta z_uf z_ur")
    rf, rr, uf, ur = dynamicsymbols("road_front road_rear force_front force_rear")
    s = _Lagrangian()
    B = s.N.orientnew("B", "Axis", (theta, -s.N.y))
    cg = s.point("cg", zs)
    s.bodies.append(RigidBody("body", cg, B, p["m_s"], (inertia(B, 0, p["I_y"], 0), cg)))
    s.potential += p["m_s"] * G * zs
    front, rear = cg.locatenew("front", p["a"] * B.x), cg.locatenew("rear", -p["b"] * B.x)
    front.v2pt_theory(cg, s.N, B)
    rear.v2pt_theory(cg, s.N, B)
    wf, wr = s.particle("wf", zuf, p["m_uf"]), s.particle("wr", zur, p["m_ur"])
    road_f, road_r = s.point("road_f", rf), s.point("road_r", rr)
    s.spring_damper(front, wf, p["k_sf"], p["c_sf"])
    s.spring_damper(rear, wr, p["k_sr"], p["c_sr"])
    s.spring_damper(wf, road_f, p["k_tf"], p["c_tf"], bottom_moves=False)
    s.spring_damper(wr, road_r, p["k_tr"], p["c_tr"], bottom_moves=False)
    for top, bottom, f in ((front, wf, uf), (rear, wr, ur)):
        s.push(top, f)
        s.push(bottom, -f)
    return s.linear(list(q), [rf, rr], [uf, ur])


# --------------------------------------------------------------------------------------------
# sympy.physics.mechanics, Kane's method
# --------------------------------------------------------------------------------------------


class _Kane:
    """Points, particles, rigid bodies and loads for ``KanesMethod``; speeds u_i = q_i'."""

    def __init__(self):
        self.N = ReferenceFrame("N")
        self.O = Point("O")
        self.O.set_vel(self.N, 0)
        self.bodies, self.loads, self.preloads = [], [], []
        self.q, self.u = [], []

    def coordinate(self, name):
        q, u = dynamicsymbols(name), dynamicsymbols(f"{name}_u")
        self.q.append(q)
        self.u.append(u)
        return q, u

    def point(self, name, z, vz):
        p = self.O.locatenew(name, z * self.N.z)
        p.set_vel(self.N, vz * self.N.z)
        return p

    def particle(self, name, m):
        z, u = self.coordinate(f"z_{name}")
        p = self.point(name, z, u)
        self.bodies.append(Particle(name, p, m))
        self.loads.append((p, -m * G * self.N.z))
        return p

    def spring_damper(self, top, bottom, k, c, *, bottom_moves=True):
        """Spring k with an unknown compressive preload and damper c between two points."""
        preload = sp.Symbol(f"P_{len(self.preloads)}")
        self.preloads.append(preload)
        delta = (top.pos_from(self.O) - bottom.pos_from(self.O)).dot(self.N.z)
        rate = (top.vel(self.N) - bottom.vel(self.N)).dot(self.N.z)
        push = preload - k * delta - c * rate
        self.loads.append((top, push * self.N.z))
        if bottom_moves:
            self.loads.append((bottom, -push * self.N.z))

    def push(self, p, f):
        self.loads.append((p, f * self.N.z))

    def linear(self, road, force):
        """Kane's equations, static preloads, Jacobians at the reference state."""
        kane = KanesMethod(self.N, q_ind=self.q, u_ind=self.u,
                           kd_eqs=[u - q.diff(T) for q, u in zip(self.q, self.u, strict=True)])
        fr, frstar = kane.kanes_equations(self.bodies, self.loads)
        eom = -(fr + frstar)
        groups = [[u.diff(T) for u in self.u], list(self.u), [r.diff(T) for r in road],
                  list(self.q), list(road), list(force)]
        return _linearise(eom, groups, self.preloads)


def kane_chain(n):
    """The chain of ``n`` masses by Kane's method."""
    s = _Kane()
    u = [dynamicsymbols(f"u_{i}") for i in range(1, n + 1)]
    r = dynamicsymbols("r")
    below, moves = s.O.locatenew("road", r * s.N.z), False
    below.set_vel(s.N, r.diff(T) * s.N.z)
    for i in range(1, n + 1):
        p = s.particle(f"{i}", sp.Symbol(f"m_{i}"))
        s.spring_damper(p, below, sp.Symbol(f"k_{i}"), sp.Symbol(f"c_{i}"), bottom_moves=moves)
        s.push(p, u[i - 1])
        below, moves = p, True
    return s.linear([r], u)


def kane_motorcycle():
    """The 4-DOF motorcycle by Kane's method (pitch nose-up about -N.y)."""
    p = {k: sp.Symbol(k) for k in motorcycle_module.SCHEMA}
    rf, rr, uf, ur = dynamicsymbols("road_front road_rear force_front force_rear")
    s = _Kane()
    zs, ws = s.coordinate("z_s")
    theta, omega = s.coordinate("theta")
    B = s.N.orientnew("B", "Axis", (theta, -s.N.y))
    B.set_ang_vel(s.N, -omega * s.N.y)
    cg = s.point("cg", zs, ws)
    s.bodies.append(RigidBody("body", cg, B, p["m_s"], (inertia(B, 0, p["I_y"], 0), cg)))
    s.loads.append((cg, -p["m_s"] * G * s.N.z))
    front, rear = cg.locatenew("front", p["a"] * B.x), cg.locatenew("rear", -p["b"] * B.x)
    front.v2pt_theory(cg, s.N, B)
    rear.v2pt_theory(cg, s.N, B)
    wf, wr = s.particle("uf", p["m_uf"]), s.particle("ur", p["m_ur"])
    road_f = s.O.locatenew("road_f", rf * s.N.z)
    road_f.set_vel(s.N, rf.diff(T) * s.N.z)
    road_r = s.O.locatenew("road_r", rr * s.N.z)
    road_r.set_vel(s.N, rr.diff(T) * s.N.z)
    s.spring_damper(front, wf, p["k_sf"], p["c_sf"])
    s.spring_damper(rear, wr, p["k_sr"], p["c_sr"])
    s.spring_damper(wf, road_f, p["k_tf"], p["c_tf"], bottom_moves=False)
    s.spring_damper(wr, road_r, p["k_tr"], p["c_tr"], bottom_moves=False)
    for top, bottom, f in ((front, wf, uf), (rear, wr, ur)):
        s.push(top, f)
        s.push(bottom, -f)
    return s.linear([rf, rr], [uf, ur])



# --------------------------------------------------------------------------------------------
# Timing
# --------------------------------------------------------------------------------------------


def same_matrices(a, b):
    """True if the two dicts of matrices are equal (the differences expand to zero)."""
    return all(a[k].shape == b[k].shape
               and (a[k] - b[k]).applyfunc(lambda e: sp.cancel(sp.expand(e))).is_zero_matrix
               for k in KEYS)


def timings(fn, repeats):
    """(first [s], best [s], last result) of ``repeats`` calls of ``fn()``, sympy's cache
    cleared before each; ``first`` is the first call's CPU time (included in ``best``)."""
    times, result = [], None
    for _ in range(repeats):
        clear_cache()
        start = time.process_time()  # CPU: steadier than wall time on a shared machine
        result = fn()
        times.append(time.process_time() - start)
    return times[0], min(times), result


def best_time(fn, repeats):
    """Best CPU time [s] of ``repeats`` calls of ``fn()`` (cache cleared before each) and the
    last result."""
    _, best, result = timings(fn, repeats)
    return best, result


def cases(sizes=SIZES):
    """(label, N, motovert function, Kane function, Lagrange function) of the table."""
    out = [("motorcycle 4-DOF", None, motovert_motorcycle, kane_motorcycle,
            mechanics_motorcycle)]
    for n in sizes:
        out.append((f"chain N={n}", n, lambda n=n: motovert_chain(n), lambda n=n: kane_chain(n),
                    lambda n=n: mechanics_chain(n)))
    return out


def _cell(row, key):
    if key not in row:
        return f"{'-':>17}"
    return f"{row[key][1]:>8.4f} ({row[key][0]:>6.3f})"


def _ratio(row, key):
    if key not in row:
        return f"{'-':>12}"
    (first, best), (t_first, t_best) = row["motovert"], row[key]
    return f"{best / t_best:>5.3f} ({first / t_first:.3f})"


def main(sizes=SIZES, repeats=5, mechanics_max=32):
    """Print the table; return its rows as dicts (for other benchmark scripts)."""
    print(f"formulate + linearise, best of {repeats} (first call in brackets) [s]; ratio = "
          "motovert / mechanics (goal <= 0.1 against Kane)")
    print(f"{'case':<17} {'motovert':>17} {'Kane':>17} {'Lagrange':>17} {'/Kane':>12} "
          f"{'/Lagrange':>12} {'growth':>6} agree")
    rows, previous = [], None
    for label, n, ours, kane, lagrange in cases(sizes):
        first, best, mine = timings(ours, repeats)
        row = {"case": label, "n": n, "motovert": (first, best)}
        agree = []
        for key, fn in (("kane", kane), ("lagrange", lagrange)):
            if n is None or n <= mechanics_max:
                t_first, t_best, theirs = timings(fn, repeats)
                row[key] = (t_first, t_best)
                agree.append(same_matrices(mine, theirs))
        growth = ""
        if n is not None and previous is not None:
            row["growth"] = math.log(best / previous[1]) / math.log(n / previous[0])
            growth = f"{row['growth']:.2f}"
        if n is not None:
            previous = (n, best)

        print(f"{label:<17} {_cell(row, 'motovert')} {_cell(row, 'kane')} "
              f"{_cell(row, 'lagrange')} {_ratio(row, 'kane')} {_ratio(row, 'lagrange')} "
              f"{growth:>6} "
              f"{'yes' if all(agree) else 'NO' if agree else '-'}", flush=True)
        rows.append(row)
    return rows


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sizes", nargs="*", type=int, default=list(SIZES))
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--mechanics-max", type=int, default=32)
    args = parser.parse_args()
    main(tuple(args.sizes), args.repeat, args.mechanics_max)
