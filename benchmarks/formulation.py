"""Time motovert's graph formulation against sympy.physics.mechanics on the same systems.

Run from the repository root::

    python benchmarks/formulation.py            # the full table (about a minute)
    python benchmarks/formulation.py 2 4 8      # only these chain sizes (and the motorcycle)

Both sides do the whole job from a fresh description to the symbolic linear matrices
``M, C, K, E_road, E_road_vel, E_force`` about the static equilibrium, gravity included:

* **motovert**: build the linear graph, ``formulate``, ``solve_preloads`` (static balance),
  ``substitute``, ``linearize`` and read the six matrices (they are computed lazily);
* **mechanics**: build particles / a rigid body, points and forces, form Lagrange's equations
  (``LagrangesMethod``), solve the spring preloads for static balance, and take the Jacobians
  of the equations at the reference state.

Each timed run starts from a fresh description with sympy's cache cleared, so neither side
profits from earlier work.  The two sides' matrices are checked equal (outside the timing).
"""

import sys
import time

import sympy as sp
from sympy.core.cache import clear_cache
from sympy.physics.mechanics import (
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
           "mechanics_chain", "mechanics_motorcycle", "same_matrices", "best_time", "cases",
           "main"]

KEYS = ("M", "C", "K", "E_road", "E_road_vel", "E_force")
SIZES = (2, 4, 8, 16, 32)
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
        plain = [[sp.Dummy() for _ in g] for g in groups]
        rule = {f: s for g, p in zip(groups, plain, strict=True)
                for f, s in zip(g, p, strict=True)}
        expr = eom.xreplace(rule)  # top-down: derivatives go before their functions
        rest = {s: 0 for p in plain for s in p}
        static = list(expr.xreplace(rest))
        (solution,) = sp.linsolve(static, self.preloads)
        expr = expr.xreplace(dict(zip(self.preloads, solution, strict=True)))
        qdd, qd, rd, q0, r0, u0 = plain

        def jac(cols, sign):
            return (sign * expr.jacobian(cols)).xreplace(rest).applyfunc(sp.expand)

        return {"M": jac(qdd, 1), "C": jac(qd, 1), "K": jac(q0, 1), "E_road": jac(r0, -1),
                "E_road_vel": jac(rd, -1), "E_force": jac(u0, -1)}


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
# Timing
# --------------------------------------------------------------------------------------------


def same_matrices(a, b):
    """True if the two dicts of matrices are equal (the differences expand to zero)."""
    return all(a[k].shape == b[k].shape
               and (a[k] - b[k]).applyfunc(lambda e: sp.cancel(sp.expand(e))).is_zero_matrix
               for k in KEYS)


def best_time(fn, repeats):
    """Best wall time [s] of ``repeats`` calls of ``fn()``, sympy's cache cleared before each;
    returns (seconds, last result)."""
    best, result = float("inf"), None
    for _ in range(repeats):
        clear_cache()
        start = time.perf_counter()
        result = fn()
        best = min(best, time.perf_counter() - start)
    return best, result


def cases(sizes=SIZES):
    """(label, motovert function, mechanics function, repeats) for the benchmark table."""
    out = [("motorcycle 4-DOF", motovert_motorcycle, mechanics_motorcycle, 3)]
    for n in sizes:
        out.append((f"chain N={n}", lambda n=n: motovert_chain(n),
                    lambda n=n: mechanics_chain(n), 3 if n <= 16 else 1))
    return out


def main(sizes=SIZES):
    print(f"{'case':<18} {'motovert [s]':>13} {'mechanics [s]':>14} {'ratio':>7}  agree")
    for label, ours, theirs, repeats in cases(sizes):
        t_ours, a = best_time(ours, repeats)
        t_theirs, b = best_time(theirs, repeats)
        agree = "yes" if same_matrices(a, b) else "NO"
        print(f"{label:<18} {t_ours:>13.4f} {t_theirs:>14.4f} {t_theirs / t_ours:>7.2f}  {agree}",
              flush=True)
    print("ratio = mechanics / motovert (> 1: motovert faster); best of 3 runs, 1 for N > 16")


if __name__ == "__main__":
    main(tuple(int(a) for a in sys.argv[1:]) or SIZES)
