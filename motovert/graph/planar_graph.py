"""A planar linear graph: frames as nodes, the kinematic tree as the tree.

:class:`PlanarGraph` keeps the topology of :class:`~motovert.graph.LinearGraph` (incidence,
tree, path, circuit and cutset matrices: ``graph.tree().circuit_matrix()`` and friends are
the same integer matrices) with the planar elements of
:mod:`motovert.graph.planar_elements`.  Its tree is fixed by the mechanism: the joints,
rigid arms and motion drivers are the branches and must span the graph from the ground
(an open kinematic tree: closed kinematic loops are not supported), every force element
and inertia is a chord.
"""

from motovert.errors import GraphError
from motovert.graph.planar_elements import (
    PLANAR_ELEMENT_TYPES,
    FloatingJoint,
    PlanarArm,
    PlanarMass,
    PlanarMotionDriver,
    PlanarTire,
    PrismaticJoint,
    RevoluteJoint,
    _Planar,
)
from motovert.graph.topology import LinearGraph, Tree, _DisjointSets

__all__ = ["PlanarGraph"]

_JOINTS = (FloatingJoint, RevoluteJoint, PrismaticJoint)


class PlanarGraph(LinearGraph):
    """A linear graph of a planar mechanism (see :mod:`motovert.graph.planar_elements`).

    Parameters are those of :class:`~motovert.graph.LinearGraph`; the edges must be planar
    elements.  :func:`motovert.graph.formulate` formulates it exactly (large rotations,
    turning lines of action) and its linearisation is about the Newton-solved static
    equilibrium.

    Examples
    --------
    A mass on a vertical slider above a moving road:

    >>> from motovert.graph import PlanarGraph, PrismaticJoint, PlanarMass, PlanarTire
    >>> from motovert.graph import PlanarMotionDriver, formulate
    >>> g = PlanarGraph("Q", nodes=["W", "R"])
    >>> _ = g.add(PrismaticJoint("J", "Q", "W", axis=(0, 1), coordinate="z"))
    >>> _ = g.add(PlanarMotionDriver("N", "Q", "R", input="r"))
    >>> _ = g.add(PlanarTire("T", "R", "W", k=1000.0, c=0.0))
    >>> _ = g.add(PlanarMass("M", "Q", "W", m=2.0))
    >>> formulate(g).linearize().K
    Matrix([[1000.0]])
    """

    planar = True
    element_types = PLANAR_ELEMENT_TYPES

    def add(self, edge):
        """Add a planar element; return ``self``."""
        if not isinstance(edge, _Planar):
            raise GraphError(f"edge {getattr(edge, 'name', edge)!r}: a planar graph takes "
                             f"planar elements ({', '.join(sorted(PLANAR_ELEMENT_TYPES))}), "
                             f"got {type(edge).__name__}")
        return super().add(edge)

    def tyre_as_force(self, tyre, input_name):
        """The vertical force driver that stands for ``tyre`` with its load as an input."""
        from motovert.graph.planar_elements import PlanarForceDriver

        return PlanarForceDriver(tyre.name, tyre.tail, tyre.head, input=input_name,
                                 direction="z")

    # -- checks -----------------------------------------------------------------------------
    def _check_elements(self):
        for e in self.edges:
            if isinstance(e, PlanarMass) and e.tail != self.ground:
                raise GraphError(f"mass {e.name!r} must have the ground {self.ground!r} as its "
                                 f"tail (inertia is measured in the inertial frame), got "
                                 f"{e.tail!r}")
            if isinstance(e, PlanarTire) and e.tail == e.head:
                raise GraphError(f"tyre {e.name!r} joins a node to itself")
        coords = [c for e in self.edges if isinstance(e, FloatingJoint)
                  for c in e.coordinates().values()]
        coords += [e.coordinate for e in self.edges if isinstance(e, (RevoluteJoint,
                                                                       PrismaticJoint))]
        dupes = sorted({c for c in coords if coords.count(c) > 1})
        if dupes:
            raise GraphError(f"coordinate name(s) {', '.join(map(repr, dupes))} used twice")

    def _check_force_driver_cutsets(self):
        """A planar graph's loads are balanced by the dynamics, not the topology: no check."""

    # -- tree -------------------------------------------------------------------------------
    def tree(self, branches=None):
        """The kinematic tree (joints, rigid arms, motion drivers) as a :class:`Tree`.

        ``branches``, if given, must name exactly those edges.
        """
        self.validate()
        chosen = [e.name for e in self.edges if e.placement == "tree"]
        if branches is not None and sorted(branches) != sorted(chosen):
            raise GraphError("the tree of a planar graph is its joints, rigid arms and motion "
                             f"drivers: {', '.join(chosen)}")
        sets = _DisjointSets(self._nodes)
        for name in chosen:
            e = self._edges[name]
            if not sets.union(e.tail, e.head):
                raise GraphError(f"{e.kind.replace('_', ' ')} {name!r} closes a kinematic loop; "
                                 "closed kinematic loops are not supported")
        loose = [n for n in self._nodes if sets.find(n) != sets.find(self.ground)]
        if loose:
            raise GraphError(f"node(s) {', '.join(map(repr, loose))} are not reached from the "
                             f"ground {self.ground!r} by joints, rigid arms or motion drivers: "
                             "give each body a joint")
        tree = Tree(self, chosen)
        self._check_orientation(tree)
        return tree

    def _check_orientation(self, tree):
        """Every branch must point away from the ground (its tail nearer the ground)."""
        depth = {self.ground: 0}
        pending = list(tree.branches)
        while pending:
            progressed = False
            for e in list(pending):
                if e.tail in depth:
                    depth[e.head] = depth[e.tail] + 1
                    pending.remove(e)
                    progressed = True
            if not progressed:
                raise GraphError(f"{pending[0].kind.replace('_', ' ')} {pending[0].name!r} "
                                 "points towards the ground: give joints, arms and motion "
                                 "drivers their tail on the ground side")

    def body_nodes(self, node):
        """The nodes rigidly attached to ``node`` (joined through rigid arms only)."""
        sets = _DisjointSets(self._nodes)
        for e in self.edges:
            if isinstance(e, PlanarArm):
                sets.union(e.tail, e.head)
        return [n for n in self._nodes if sets.find(n) == sets.find(node)]

    @property
    def motion_drivers(self):
        """The motion drivers, in edge order."""
        return [e for e in self.edges if isinstance(e, PlanarMotionDriver)]
