"""Suspension hardware in the nonlinear simulation: curve forces, stop events, contacts.

A suspension that carries hardware (:mod:`motovert.suspension`) is cut out of the graph
like a tyre and replaced by a force driver whose force ``H`` is an input of the
equations (see :func:`~motovert.simulate.nonlinear.nonlinear_system`).  Its total
force, pushing the ends apart, is computed here from its exact deflection ``x`` (the
edge's across variable, extension positive, through sin and cos of the pitch) and
rate ``x'``::

    H = F0 + S(-x) + B(-x) - D(x')

with ``F0`` the static preload, ``S`` the spring curve (or ``k d``), ``B`` the bump
stop and top-out spring, ``D`` the damper curve (or ``c x'``).  On a planar graph (the
in-plane bikes) ``x`` is the element's exact extension along its own line (the fork's
slide, the shock's eye-to-eye length change) and the cut element a line force along it.
Each stop side gives an event ``g = d - clearance`` (``-d - extension_clearance`` for a
top-out), positive in contact, and the contact intervals are read off the events' crossings.
"""

import numpy as np
import sympy as sp
from sympy.core.function import AppliedUndef

from motovert.graph.linear import lambdify_array
from motovert.suspension.hardware import corner_edges

__all__ = ["CornerForces", "contact_intervals"]


class CornerForces:
    """The total forces of a parameter set's hardware corners (see the module docstring).

    Parameters
    ----------
    model : VehicleModel
    hardware : Hardware
    values : dict
        The parameter values ``{name: value}`` (gravity included).
    """

    def __init__(self, model, hardware, values):
        edges = corner_edges(model, hardware)
        self.names = list(edges)
        self.edges = [edges[n].name for n in self.names]
        self.corners = [hardware.corners[n] for n in self.names]
        s = model.eom.signals
        q, qd, r, rd = list(s.q), list(s.qd), list(s.road), list(s.road_vel)
        across = [sp.sympify(model.eom.across[e]) for e in self.edges]
        rates = [_rate(model, edges[n], x, [*q, *r], [*qd, *rd])
                 for n, x in zip(self.names, across, strict=True)]
        subs = {sp.Symbol(k): v for k, v in values.items() if np.ndim(v) == 0}
        across = [x.xreplace(subs) for x in across]
        rates = [x.xreplace(subs) for x in rates]
        self._fn = sp.lambdify([q, qd, r, rd], [*across, *rates], modules="math", cse=True)
        self._array = lambdify_array([*q, *qd, *r, *rd], sp.Matrix([*across, *rates]))
        self._across = sp.lambdify([q, r], across, modules="math", cse=True)
        #: Whether each corner's deflection depends on the road (a half car's suspension).
        self.on_road = [bool(x.free_symbols & set(r)) for x in across]
        self.preloads = [float(sp.sympify(edges[n].preload).xreplace(model.preloads)
                               .xreplace(subs)) for n in self.names]
        self.k = [float(values[c.spring_key]) for c in self.corners]
        self.c = [float(values[c.damper_key]) for c in self.corners]
        self.n_q, self.n_road = len(q), len(r)
        m = len(self.names)
        self._scalar = [(j, m + j, self._corner_force(*args)) for j, args in enumerate(
            zip(self.corners, self.preloads, self.k, self.c, strict=True))]

    def __len__(self):
        return len(self.names)

    @property
    def n_events(self):
        """Number of stop events (one per bump stop, one per top-out spring)."""
        return sum(len(c.stop.thresholds()) for c in self.corners if c.stop is not None)

    def __call__(self, ql, qdl, rl, rdl):
        """The total forces [N] at one state (lists of floats in, list out)."""
        xs = self._fn(ql, qdl, rl, rdl)
        return [force(xs[j], xs[m]) for j, m, force in self._scalar]

    @staticmethod
    def _corner_force(corner, f0, k, c):
        """``H(x, x')`` of one corner as one closure (the integrator's hot path)."""
        spring = corner.spring if corner.spring is not None else (lambda d: k * d)
        damper = corner.damper if corner.damper is not None else (lambda v: c * v)
        if corner.stop is None:
            return lambda x, v: f0 + spring(-x) - damper(v)
        stop = corner.stop.force
        return lambda x, v: f0 + spring(-x) + stop(-x) - damper(v)

    def array(self, q, qd, r, rd):
        """The total forces [N] on a time grid: shape (corners, samples)."""
        xs = self._array(*q, *qd, *r, *rd)[..., 0].T
        m = len(self.names)
        return np.array([f0 + c.spring_force_array(-xs[j], k) - c.damper_force_array(xs[m + j], cc)
                         for j, (c, f0, k, cc) in enumerate(zip(self.corners, self.preloads,
                                                                self.k, self.c, strict=True))])

    def compressions(self, q, r):
        """Compression d = -x [m] of each corner on a time grid: shape (corners, samples)."""
        zeros = [np.zeros_like(q[0])] * self.n_q
        xs = self._array(*q, *zeros, *r, *([np.zeros_like(q[0])] * self.n_road))[..., 0].T
        return -xs[:len(self.names)]

    def events(self, road_at):
        """``[(corner index, side, g(t, y))]``: one event per stop side, g > 0 in contact."""
        out = []
        n = self.n_q
        flat = [0.0] * self.n_road
        for j, corner in enumerate(self.corners):
            if corner.stop is None:
                continue
            for side, d0 in corner.stop.thresholds():
                sign = 1.0 if side == "bump" else -1.0

                def g(t, y, j=j, d0=d0, sign=sign, road=self.on_road[j]):
                    rl = road_at(t)[0] if road else flat
                    d = -self._across(list(y[:n]), rl)[j]
                    return sign * (d - d0)

                out.append((j, side, g))
        return out


def _rate(model, edge, x, positions, velocities):
    """The rate x' of an edge's extension x: by the chain rule in the coordinates and road
    heights; a planar graph's measured joint variables enter x as implemented functions of
    q (the closed form, whose derivative sympy cannot print), so there it is read off the
    edge's terminal equation ``through = F0 - k x - c x'`` (the factor of its ``c``)."""
    if not x.atoms(AppliedUndef):
        return sum(sp.diff(x, a) * b for a, b in zip(positions, velocities, strict=True))
    return -sp.diff(sp.sympify(model.eom.through[edge.name]), edge.c)


def contact_intervals(forces, events, crossings, start_state, t, stop_force):
    """The stop contacts of a run: one dict per interval, in time order.

    Parameters
    ----------
    forces : CornerForces
    events : list
        From :meth:`CornerForces.events`.
    crossings : list of (float, int, bool)
        Event crossings ``(time, event index, in contact after)``.
    start_state : list of bool
        Contact state of each event at t = 0.
    t : numpy.ndarray
        The output times [s].
    stop_force : list of numpy.ndarray
        The stop force of each event on the grid [N] (for the peak).

    Returns
    -------
    list of dict
        ``{"corner", "edge", "stop", "start", "end", "duration", "released",
        "peak_force"}`` (times [s], force [N]); ``released`` is False for a stop still in
        contact at the end (then ``end`` is the last time).
    """
    out = []
    for i, (j, side, _) in enumerate(events):
        times = [(tc, after) for tc, k, after in crossings if k == i]
        start = float(t[0]) if start_state[i] else None
        spans = []
        for tc, after in times:
            if after:
                start = tc
            elif start is not None:
                spans.append((start, tc, True))
                start = None
        if start is not None:
            spans.append((start, float(t[-1]), False))
        for a, b, released in spans:
            inside = (t >= a) & (t <= b)
            peak = float(np.max(np.abs(stop_force[i][inside]))) if inside.any() else 0.0
            out.append({"corner": forces.names[j], "edge": forces.edges[j],
                        "stop": side, "start": a, "end": b, "duration": b - a,
                        "released": released, "peak_force": peak})
    out.sort(key=lambda item: item["start"])
    return out
