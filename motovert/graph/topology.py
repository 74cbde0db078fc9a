"""A linear graph's topology: nodes, edges, incidence, tree, cutsets and circuits.

A :class:`LinearGraph` has one ground (inertial) node and edges that are the
:mod:`~motovert.graph.elements`.  :meth:`LinearGraph.tree` splits the edges into
tree branches and cotree chords and returns a :class:`Tree` that holds the
fundamental circuit and cutset matrices:

* circuit equations ``x_chords = B x_branches`` (across variables), and
* cutset equations ``g_branches = -B^T g_chords`` (through variables),

so the standard forms are ``[-B, I] [x_b; x_c] = 0`` and ``[I, B^T] [g_b; g_c] = 0``.
"""

import dataclasses
import json
import os
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import sympy as sp

from motovert._files import GRAPH_FILE_MAX_BYTES, read_text_file
from motovert.errors import GraphError, InputError
from motovert.graph.elements import (
    ELEMENT_TYPES,
    NAME_RULE,
    Body,
    Element,
    ForceDriver,
    Mass,
    MotionDriver,
    RigidArm,
    is_name,
)

__all__ = ["LinearGraph", "Tree"]


#: Most edges a graph spec (a file or a mapping) may hold: the built-in motorcycles have
#: 16 to 32.  Formulating the graph in sympy grows faster than its size (a chain of 500
#: masses, 1001 edges, took a minute for its modes), so a 4 MiB file of 30 000 edges
#: would have run for hours.
MAX_SPEC_EDGES = 500


def _spec_list(spec, key, what):
    """``spec[key]`` as a list (missing: empty), or a GraphError if it is not a list."""
    value = spec.get(key, ())
    if not isinstance(value, (list, tuple)):
        raise GraphError(f"graph key {key!r} must be a list of {what}, got "
                         f"{type(value).__name__} {value!r:.60}")
    return list(value)


def _edge_from_mapping(raw, index, types=ELEMENT_TYPES):
    """One element from its mapping (``type``, ``name``, ``tail``, ``head``, parameters)."""
    if not isinstance(raw, Mapping):
        raise GraphError(f"edge #{index + 1} must be a mapping (a TOML or JSON table), got "
                         f"{type(raw).__name__} {raw!r:.60}")
    fields = dict(raw)
    label = fields.get("name", f"#{index + 1}")
    label = label if isinstance(label, str) else f"#{index + 1}"
    kind = fields.pop("type", None)
    if not isinstance(kind, str) or kind not in types:
        raise GraphError(f"edge {label!r}: unknown element type {kind!r:.60}; valid: "
                         f"{', '.join(sorted(types))}")
    element = types[kind]
    valid = [f.name for f in dataclasses.fields(element)]
    unknown = [str(k) for k in fields if k not in valid]
    if unknown:
        raise GraphError(f"edge {label!r} of type {kind!r}: unknown key(s) "
                         f"{', '.join(map(repr, unknown))}; valid: type, {', '.join(valid)}")
    missing = [f.name for f in dataclasses.fields(element) if f.name not in fields
               and f.default is dataclasses.MISSING]
    if missing:
        raise GraphError(f"edge {label!r} of type {kind!r}: missing key(s) "
                         f"{', '.join(map(repr, missing))}")
    return element(**fields)


class _DisjointSets:
    """Union-find over node names, for Kruskal's tree and cycle checks."""

    def __init__(self, items):
        self.parent = {item: item for item in items}

    def find(self, item):
        while self.parent[item] != item:
            self.parent[item] = self.parent[self.parent[item]]
            item = self.parent[item]
        return item

    def union(self, a, b):
        """Join the sets of ``a`` and ``b``; return False if they were already one set."""
        root_a, root_b = self.find(a), self.find(b)
        if root_a == root_b:
            return False
        self.parent[root_b] = root_a
        return True


class LinearGraph:
    """A linear graph of a mechanical system in the vertical plane.

    Parameters
    ----------
    ground : str
        Name of the ground (inertial reference) node, e.g. ``"Q"``.
    nodes : iterable of str, optional
        The other nodes (physical connection points).
    edges : iterable of Element, optional
        The edges; more can be added with :meth:`add`.
    name : str, optional
        A name for the system.

    Examples
    --------
    A mass on a spring-damper standing on a moving base:

    >>> from motovert.graph import LinearGraph, Mass, SpringDamper, MotionDriver
    >>> g = LinearGraph("Q", nodes=["A", "R"])
    >>> _ = g.add(MotionDriver("N", "Q", "R", input="r"))
    >>> _ = g.add(SpringDamper("K", "R", "A", k=1000.0, c=10.0))
    >>> _ = g.add(Mass("M", "Q", "A", m=1.0, coordinate="z"))
    >>> [e.name for e in g.tree().branches]
    ['N', 'M']
    """

    def __init__(self, ground, nodes=(), edges=(), name=""):
        if not is_name(ground):
            raise GraphError(f"the ground node must be a non-empty name, got {ground!r:.60} "
                             f"{NAME_RULE}")
        self.ground = ground
        self.name = name
        self._nodes = [ground]
        self._edges = {}
        for node in nodes:
            self.add_node(node)
        for edge in edges:
            self.add(edge)

    # -- building ---------------------------------------------------------------------------
    def add_node(self, node):
        """Declare a node; return ``self`` so calls chain."""
        if not is_name(node):
            raise GraphError(f"a node needs a non-empty name, got {node!r:.60} {NAME_RULE}")
        if node in self._nodes:
            raise GraphError(f"node {node!r} is declared twice")
        self._nodes.append(node)
        return self

    #: Element classes a graph file may name (see :meth:`from_dict`).
    element_types = ELEMENT_TYPES
    #: True for a planar graph (:class:`~motovert.graph.planar_graph.PlanarGraph`).
    planar = False

    def add(self, edge):
        """Add an edge (an :class:`~motovert.graph.elements.Element`); return ``self``."""
        if not isinstance(edge, Element):
            raise GraphError(f"unknown element type {type(edge).__name__!r}; valid: "
                             + ", ".join(sorted(ELEMENT_TYPES)))
        if getattr(edge, "planar", False) != self.planar:
            raise GraphError(f"edge {edge.name!r}: a {type(edge).__name__} belongs in a "
                             f"{'vertical LinearGraph' if self.planar else 'PlanarGraph'}")
        if edge.name in self._edges:
            raise GraphError(f"edge name {edge.name!r} is used twice")
        for end in (edge.tail, edge.head):
            if end not in self._nodes:
                raise GraphError(f"edge {edge.name!r} connects to unknown node {end!r}; "
                                 f"known nodes: {', '.join(self._nodes)}")
        self._edges[edge.name] = edge
        return self

    def tyre_as_force(self, tyre, input_name):
        """The force driver that stands for ``tyre`` (or a hardware suspension edge) with its
        force as the input ``input_name`` (the nonlinear simulation's unilateral contact)."""
        return ForceDriver(tyre.name, tyre.tail, tyre.head, input=input_name)

    #: The keys a graph mapping may hold.
    SPEC_KEYS = ("name", "ground", "nodes", "edges", "planar")

    @classmethod
    def from_dict(cls, spec):
        """Build a graph from a plain mapping (as read from TOML or JSON).

        ``spec`` holds ``ground`` (one node name), ``nodes`` (list of names) and
        ``edges`` (list of mappings with ``name``, ``type`` - one of
        :data:`~motovert.graph.elements.ELEMENT_TYPES` - ``tail``, ``head`` and the
        element's parameters), and optionally a ``name``.  With ``planar = true`` the
        graph is a :class:`~motovert.graph.planar_graph.PlanarGraph` and the types are
        those of :data:`~motovert.graph.planar_elements.PLANAR_ELEMENT_TYPES` (pairs such
        as ``r0`` or ``axis`` are two-element lists).  Parameter values are
        numbers or expression strings such as ``"-m_s*g"``, read by the whitelist
        parser :func:`~motovert.graph.expressions.parse_expression` (never run as
        Python).

        Raises
        ------
        GraphError
            If ``spec`` or an edge is not a mapping, a key is unknown, a list is
            not a list, a name is not a string, or the topology is wrong.
        ParameterError
            For a parameter value that is not a number or an allowed expression.
        """
        if not isinstance(spec, Mapping):
            raise GraphError(f"a graph spec must be a mapping (a TOML or JSON table) with keys "
                             f"{', '.join(cls.SPEC_KEYS)}, got {type(spec).__name__}")
        unknown = [str(k) for k in spec if k not in cls.SPEC_KEYS]
        if unknown:
            raise GraphError(f"unknown graph key(s) {', '.join(map(repr, unknown))}; valid: "
                             f"{', '.join(cls.SPEC_KEYS)}")
        ground = spec.get("ground")
        if ground is None or (isinstance(ground, (list, tuple, str)) and len(ground) == 0):
            raise GraphError("the graph has no ground node: give exactly one 'ground'")
        if isinstance(ground, (list, tuple)):
            if len(ground) != 1:
                raise GraphError(f"the graph has more than one ground node: {list(ground)}; "
                                 "give exactly one")
            ground = ground[0]
        planar = spec.get("planar", False)
        if not isinstance(planar, bool):
            raise GraphError(f"graph key 'planar' must be true or false, got {planar!r:.60}")
        if planar and not cls.planar:
            from motovert.graph.planar_graph import PlanarGraph

            cls = PlanarGraph
        name = spec.get("name", "")
        if not isinstance(name, str):
            raise GraphError(f"the graph's name must be a string, got {name!r:.60}")
        nodes = _spec_list(spec, "nodes", "node names")
        edges = _spec_list(spec, "edges", "edge tables")
        # a connected graph of n edges has at most n + 1 nodes (with the ground); the
        # nodes were also declared in quadratic time (300 000 of them never finished)
        for count, most, what in ((len(edges), MAX_SPEC_EDGES, "edges"),
                                  (len(nodes), MAX_SPEC_EDGES, "nodes besides the ground")):
            if count > most:
                raise GraphError(f"a graph spec holds at most {most} {what} [-] (its symbolic "
                                 "formulation grows faster than the graph: 1000 edges take a "
                                 f"minute), got {count}")
        graph = cls(ground, nodes=nodes, name=name)
        for i, raw in enumerate(edges):
            graph.add(_edge_from_mapping(raw, i, cls.element_types))
        return graph

    @classmethod
    def from_file(cls, path):
        """Read a graph from a TOML (``.toml``) or JSON (``.json``) file; see :meth:`from_dict`.

        The file must be a regular UTF-8 file of at most
        :data:`~motovert._files.GRAPH_FILE_MAX_BYTES` bytes (4 MiB).

        Raises
        ------
        InputError
            Naming the path, if it has another suffix, cannot be read, is not a
            regular file, is too large, is not UTF-8, or is not valid TOML/JSON.
        GraphError, ParameterError
            For the graph it holds, as :meth:`from_dict`.
        """
        suffix = Path(path).suffix.lower() if isinstance(path, (str, os.PathLike)) else ""
        if suffix not in (".toml", ".json"):
            raise InputError(f"graph file {str(path)!r:.200} must end in .toml or .json")
        text = read_text_file(path, what="graph file", max_bytes=GRAPH_FILE_MAX_BYTES)
        try:
            spec = tomllib.loads(text) if suffix == ".toml" else json.loads(text)
        except (tomllib.TOMLDecodeError, json.JSONDecodeError) as exc:
            raise InputError(f"graph file {str(path)!r} is not valid "
                             f"{suffix[1:].upper()}: {exc}") from None
        except (RecursionError, ValueError) as exc:  # too deep; an integer too long
            raise InputError(f"graph file {str(path)!r} is not valid {suffix[1:].upper()}: "
                             f"{'nested too deeply' if isinstance(exc, RecursionError) else exc}"
                             ) from None
        return cls.from_dict(spec)

    # -- inspection -------------------------------------------------------------------------
    @property
    def nodes(self):
        """All node names, the ground first."""
        return list(self._nodes)

    @property
    def edges(self):
        """All edges in the order they were added."""
        return list(self._edges.values())

    def edge(self, name):
        """The edge called ``name``."""
        try:
            return self._edges[name]
        except KeyError:
            raise GraphError(f"no edge named {name!r}; edges: {', '.join(self._edges)}") from None

    @property
    def bodies(self):
        """The rigid bodies (edges of type :class:`Body`), by name."""
        return {e.name: e for e in self.edges if isinstance(e, Body)}

    def body_of(self, arm):
        """The :class:`Body` a rigid arm belongs to: ``arm.body`` names the Body edge or,
        equally, the body's centre node (its head); None if there is no such body."""
        for body in self.bodies.values():
            if arm.body == body.name:
                return body
        return next((b for b in self.bodies.values() if arm.body == b.head), None)

    def incidence_matrix(self):
        """Reduced incidence matrix (ground row dropped) as an integer array.

        Row ``i`` is node ``nodes[i + 1]``, column ``j`` is ``edges[j]``; the
        entry is +1 where the edge enters the node (head), -1 where it leaves (tail).
        """
        index = {node: i for i, node in enumerate(self._nodes)}
        full = np.zeros((len(self._nodes), len(self._edges)), dtype=int)
        for j, edge in enumerate(self.edges):
            full[index[edge.head], j] += 1
            full[index[edge.tail], j] -= 1
        return full[1:]

    # -- checks -----------------------------------------------------------------------------
    def validate(self):
        """Check the graph can be formulated; raise :class:`GraphError` naming the culprit."""
        if not self._edges:
            raise GraphError("the graph has no edges")
        self._check_reached()
        self._check_connected()
        self._check_elements()
        self._check_motion_driver_loops()
        self._check_force_driver_cutsets()

    def _check_reached(self):
        touched = {n for e in self.edges for n in (e.tail, e.head)}
        lonely = [n for n in self._nodes if n not in touched]
        if lonely:
            raise GraphError(f"node(s) {', '.join(map(repr, lonely))} are reached by no edge")

    def _components(self, edges):
        sets = _DisjointSets(self._nodes)
        for e in edges:
            sets.union(e.tail, e.head)
        return sets

    def _check_connected(self):
        sets = self._components(self.edges)
        apart = [n for n in self._nodes if sets.find(n) != sets.find(self.ground)]
        if apart:
            raise GraphError("the graph is disconnected: node(s) "
                             f"{', '.join(map(repr, apart))} have no path to ground "
                             f"{self.ground!r}")

    def _check_elements(self):
        bodies = self.bodies
        for e in self.edges:
            if isinstance(e, Mass) and e.tail != self.ground:
                raise GraphError(f"mass {e.name!r} must have the ground {self.ground!r} as its "
                                 f"tail (inertia is measured in the inertial frame), got "
                                 f"{e.tail!r}")
            if isinstance(e, RigidArm):
                body = self.body_of(e)
                if body is None:
                    known = ", ".join(f"{b.name} (node {b.head})" for b in bodies.values())
                    raise GraphError(f"rigid arm {e.name!r} names unknown body {e.body!r}; "
                                     f"give a body edge or its centre node: {known or 'none'}")
                if e.tail != body.head:
                    raise GraphError(f"rigid arm {e.name!r} must start (tail) at the centre "
                                     f"{body.head!r} of body {body.name!r}, got {e.tail!r}")
        coords = [e.coordinate for e in self.edges if isinstance(e, Mass) and e.coordinate]
        coords += [b.angle for b in bodies.values()]
        dupes = sorted({c for c in coords if coords.count(c) > 1})
        if dupes:
            raise GraphError(f"coordinate name(s) {', '.join(map(repr, dupes))} used twice")

    def _check_motion_driver_loops(self):
        sets = _DisjointSets(self._nodes)
        loop = []
        for e in self.edges:
            if isinstance(e, MotionDriver):
                loop.append(e.name)
                if not sets.union(e.tail, e.head):
                    raise GraphError("a loop is made only of motion drivers "
                                     f"({', '.join(map(repr, loop))}): their prescribed "
                                     "motions would contradict each other")

    def _check_force_driver_cutsets(self):
        sets = self._components(e for e in self.edges if not isinstance(e, ForceDriver))
        ground = sets.find(self.ground)
        cut_off = [n for n in self._nodes if sets.find(n) != ground]
        if cut_off:
            drivers = [e.name for e in self.edges if isinstance(e, ForceDriver)
                       and (e.tail in cut_off) != (e.head in cut_off)]
            raise GraphError("a cutset is made only of force drivers "
                             f"({', '.join(map(repr, drivers))}): node(s) "
                             f"{', '.join(map(repr, cut_off))} hang on prescribed forces alone, "
                             "so their balance cannot hold")

    # -- tree -------------------------------------------------------------------------------
    def tree(self, branches=None):
        """Choose a normal tree and return the :class:`Tree`.

        Parameters
        ----------
        branches : iterable of str, optional
            Edge names to use as the tree.  By default the tree is chosen by
            Kruskal's rule in the order: motion drivers, masses, rigid arms, then
            springs, dampers and tyres, each group in the order the edges were
            added; force drivers are always chords.
        """
        self.validate()
        if branches is None:
            chosen = self._auto_tree()
        else:
            chosen = self._user_tree(list(branches))
        return Tree(self, chosen)

    def _auto_tree(self):
        order = sorted((e for e in self.edges if e.tree_priority is not None),
                       key=lambda e: e.tree_priority)
        sets = _DisjointSets(self._nodes)
        chosen = []
        for e in order:
            if sets.union(e.tail, e.head):
                chosen.append(e.name)
            elif e.placement == "tree":
                raise GraphError(f"rigid arm {e.name!r} closes a kinematic loop with other "
                                 "tree edges; closed kinematic loops are not supported")
        return chosen

    def _user_tree(self, names):
        for name in names:
            self.edge(name)
        sets = _DisjointSets(self._nodes)
        for name in names:
            e = self._edges[name]
            if e.placement == "cotree":
                raise GraphError(f"force driver {name!r} cannot be a tree branch")
            if not sets.union(e.tail, e.head):
                raise GraphError(f"the given tree has a loop through edge {name!r}")
        if len(names) != len(self._nodes) - 1:
            raise GraphError(f"a tree of this graph has {len(self._nodes) - 1} branches, "
                             f"got {len(names)}")
        for e in self.edges:
            if e.placement == "tree" and e.name not in names:
                raise GraphError(f"{e.kind.replace('_', ' ')} {e.name!r} must be a tree branch")
        return names


@dataclass(frozen=True, eq=False)
class Tree:
    """A tree of a :class:`LinearGraph` with its fundamental circuits and cutsets.

    Attributes
    ----------
    graph : LinearGraph
    branch_names : list of str
        Tree branches, in the graph's edge order.
    """

    graph: LinearGraph
    branch_names: list

    def __post_init__(self):
        ordered = [e.name for e in self.graph.edges if e.name in set(self.branch_names)]
        object.__setattr__(self, "branch_names", ordered)

    @property
    def branches(self):
        """The tree branches (edges)."""
        return [self.graph.edge(n) for n in self.branch_names]

    @property
    def chords(self):
        """The cotree chords (edges), in the graph's edge order."""
        inside = set(self.branch_names)
        return [e for e in self.graph.edges if e.name not in inside]

    def path_matrix(self):
        """Node-to-branch path matrix ``P``: ``z_node = P x_branches``.

        Row ``i`` is node ``graph.nodes[i]`` (the ground first, an all-zero row);
        the entry is +1 for a branch on the tree path from the ground that points
        away from the ground, -1 for one that points towards it.
        """
        nodes = self.graph.nodes
        col = {name: j for j, name in enumerate(self.branch_names)}
        paths = {self.graph.ground: np.zeros(len(col), dtype=int)}
        frontier = [self.graph.ground]
        branches = self.branches
        while frontier:
            node = frontier.pop()
            for e in branches:
                if e.tail == node and e.head not in paths:
                    nxt, sign = e.head, 1
                elif e.head == node and e.tail not in paths:
                    nxt, sign = e.tail, -1
                else:
                    continue
                paths[nxt] = paths[node].copy()
                paths[nxt][col[e.name]] = sign
                frontier.append(nxt)
        return np.array([paths[n] for n in nodes])

    def circuit_matrix(self):
        """``B`` with ``x_chords = B x_branches`` (rows chords, columns branches), integers."""
        index = {n: i for i, n in enumerate(self.graph.nodes)}
        paths = self.path_matrix()
        return np.array([paths[index[c.head]] - paths[index[c.tail]] for c in self.chords],
                        dtype=int).reshape(len(self.chords), len(self.branch_names))

    def cutset_matrix(self):
        """Fundamental cutset matrix ``[I, B^T]`` (rows branches, columns branches then chords).

        Row ``b`` is the cutset equation of branch ``b``: ``g_b + sum_c B[c, b] g_c = 0``.
        """
        circuit = self.circuit_matrix()
        return np.hstack([np.eye(len(self.branch_names), dtype=int), circuit.T])

    def fundamental_circuits(self):
        """Standard circuit matrix ``[-B, I]`` (rows chords, columns branches then chords)."""
        circuit = self.circuit_matrix()
        return np.hstack([-circuit, np.eye(len(self.chords), dtype=int)])

    def to_latex(self):
        """The cutset and circuit equations as LaTeX (sympy matrices of edge symbols)."""
        xb = sp.Matrix([sp.Symbol(f"x_{{{n}}}") for n in self.branch_names])
        xc = sp.Matrix([sp.Symbol(f"x_{{{c.name}}}") for c in self.chords])
        gb = sp.Matrix([sp.Symbol(f"g_{{{n}}}") for n in self.branch_names])
        gc = sp.Matrix([sp.Symbol(f"g_{{{c.name}}}") for c in self.chords])
        B = sp.Matrix(self.circuit_matrix())
        circuits = sp.latex(sp.Eq(xc, sp.MatMul(B, xb), evaluate=False))
        cutsets = sp.latex(sp.Eq(gb, sp.MatMul(-B.T, gc), evaluate=False))
        return circuits + "\n\n" + cutsets

    def __str__(self):
        lines = [f"tree:   {', '.join(self.branch_names)}",
                 f"cotree: {', '.join(c.name for c in self.chords)}"]
        return "\n".join(lines)
