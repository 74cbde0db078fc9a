"""Drawing a linear graph: nodes as dots, edges as labelled arrows (tail to head)."""

import math
from collections import defaultdict

from motovert.plotting._axes import panel_axes

__all__ = ["graph_plot", "circular_layout"]

_COLOURS = {"mass": "tab:blue", "body": "tab:blue", "rigid_arm": "tab:gray",
            "spring": "tab:green", "damper": "tab:olive", "spring_damper": "tab:green",
            "tire": "tab:brown", "force_driver": "tab:red", "motion_driver": "tab:purple"}


def circular_layout(graph):
    """Positions on a circle, the ground at the bottom: ``{node: (x, y)}``."""
    nodes = graph.nodes
    n = len(nodes)
    return {node: (math.sin(2 * math.pi * i / n), -math.cos(2 * math.pi * i / n))
            for i, node in enumerate(nodes)}


def graph_plot(graph, positions=None, tree=None, ax=None):
    """Draw ``graph`` with each edge labelled by its name; tree branches solid, chords dashed.

    Parameters
    ----------
    graph : LinearGraph
    positions : dict of str -> (float, float), optional
        Node positions (default :func:`circular_layout`).
    tree : Tree, optional
        Marks the branches (solid) and chords (dashed); default ``graph.tree()``.
    ax : matplotlib.axes.Axes, optional
        The Axes to draw into (default a new Figure's).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.lines import Line2D
    from matplotlib.patches import FancyArrowPatch

    fig, (ax, *_) = panel_axes(ax, 1, (8, 6))
    positions = positions or circular_layout(graph)
    tree = tree or graph.tree()
    branches = set(tree.branch_names)
    parallel = defaultdict(list)
    for e in graph.edges:
        parallel[frozenset((e.tail, e.head))].append(e)
    for group in parallel.values():
        for i, e in enumerate(group):
            rad = 0.0 if len(group) == 1 else 0.35 * (i - (len(group) - 1) / 2)
            if e.tail > e.head:
                rad = -rad  # the same bend for both orientations of a parallel pair
            (x0, y0), (x1, y1) = positions[e.tail], positions[e.head]
            colour = _COLOURS.get(e.kind, "k")
            ax.add_patch(FancyArrowPatch(
                (x0, y0), (x1, y1), connectionstyle=f"arc3,rad={rad}", arrowstyle="-|>",
                mutation_scale=14, color=colour, lw=1.6, shrinkA=9, shrinkB=9,
                linestyle="-" if e.name in branches else "--"))
            mx, my = (x0 + x1) / 2, (y0 + y1) / 2
            # Midpoint of a quadratic arc3 curve: offset by rad/2 along the normal.
            mx, my = mx + rad / 2 * (y1 - y0), my - rad / 2 * (x1 - x0)
            ax.annotate(e.name, (mx, my), color=colour, fontsize=9, ha="center", va="center",
                        bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none"})
    for node, (x, y) in positions.items():
        ground = node == graph.ground
        ax.plot([x], [y], "s" if ground else "o", ms=11, color="k" if ground else "white",
                mec="k", zorder=3)
        ax.annotate(node, (x, y), xytext=(8, 8), textcoords="offset points", fontsize=11,
                    fontweight="bold")
    kinds = sorted({e.kind for e in graph.edges})
    ax.legend(handles=[Line2D([], [], color=_COLOURS.get(k, "k"), label=k.replace("_", " "))
                       for k in kinds] + [Line2D([], [], color="k", label="tree branch"),
                                          Line2D([], [], color="k", ls="--", label="chord")],
              fontsize="small", loc="upper left", bbox_to_anchor=(1.0, 1.0))
    xs, ys = zip(*positions.values(), strict=True)
    ax.set_xlim(min(xs) - 0.5, max(xs) + 0.5)
    ax.set_ylim(min(ys) - 0.5, max(ys) + 0.5)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title(f"linear graph of {graph.name or 'the system'}", parse_math=False)
    return fig
