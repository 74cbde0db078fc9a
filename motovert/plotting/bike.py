"""The in-plane motorcycle in side view: the bike itself, and its mode shapes as the deformed bike.

Drawn from :mod:`motovert.models.inplane_geometry` (frame, fork axis, swingarm, shock,
wheels).  Each drawing is a handful of ``Line2D`` artists (one per part, tagged with a
``gid`` such as ``"frame"`` or ``"static swingarm"``), so the report stays quick to render.
"""

import math

import numpy as np

from motovert._validate import check_positive
from motovert.errors import InputError
from motovert.models.inplane_geometry import (
    COORDINATES,
    bike_geometry,
    coordinate_vector,
    has_bike_geometry,
)

__all__ = ["PARTS", "MODE_FRACTION", "bike_side_view_plot", "can_draw_bike",
           "deformed_bike_plot", "mode_shape_bike_plot"]

#: The drawn parts (the ``gid`` of their lines; a ghost's is ``"static " + part``).
PARTS = ("frame", "fork", "swingarm", "shock", "rear wheel", "front wheel", "joints", "CG")
#: Largest drawn point displacement of a mode, as a share of the wheelbase [-].
MODE_FRACTION = 0.08
_COLOURS = {"frame": "0.15", "fork": "C1", "swingarm": "C0", "shock": "C3",
            "rear wheel": "0.35", "front wheel": "0.35", "joints": "k", "CG": "C2"}
_GHOST = {"color": "0.72", "ls": "--", "lw": 1.0}


def can_draw_bike(result, params):
    """True if the modes of ``result`` can be drawn as the deformed bike of ``params``.

    The capability the report checks, rather than a model's name: the parameters hold the
    side-view geometry (:func:`~motovert.models.inplane_geometry.has_bike_geometry`) and
    the result has the coordinates ``z_s, theta, z_uf, z_ur``.
    """
    return has_bike_geometry(params) and all(c in result.coordinates for c in COORDINATES)


def _draw(ax, pose, ghost=False):
    """One pose as one line per part; returns the lines by part."""
    pts = pose.points

    def chain(*names):
        xy = np.array([pts[n] for n in names])
        return xy[:, 0], xy[:, 1]

    shapes = {
        "frame": chain("fork_top", "shock_top", "pivot", "head_bottom", "fork_top"),
        "fork": chain("fork_top", "front_axle"),
        "swingarm": chain("pivot", "rear_axle"),
        "shock": chain("shock_top", "shock_bottom"),
        "rear wheel": tuple(pose.wheel_outline("rear_axle").T),
        "front wheel": tuple(pose.wheel_outline("front_axle").T),
        "joints": chain("pivot", "shock_top", "shock_bottom", "rear_axle", "front_axle"),
        "CG": chain("G"),
    }
    widths = {"frame": 3.0, "fork": 2.5, "swingarm": 3.0, "shock": 2.0}
    lines = {}
    for part, (x, z) in shapes.items():
        marker = {"joints": "o", "CG": "o"}.get(part, "")
        style = dict(_GHOST) if ghost else {"color": _COLOURS[part],
                                             "lw": widths.get(part, 1.6)}
        if marker:
            style.update(ls="", marker=marker, ms=7 if part == "CG" else 4,
                         mfc="white" if part == "CG" else style["color"])
        (lines[part],) = ax.plot(x, z, gid=("static " if ghost else "") + part,
                                 solid_capstyle="round", **style)
    return lines


def _frame_axes(ax, poses, geometry):
    """Equal aspect, limits around every pose, the ground line, no ticks."""
    xy = np.vstack([np.vstack([*p.points.values(), p.wheel_outline("rear_axle"),
                               p.wheel_outline("front_axle")]) for p in poses])
    pad = 0.06 * geometry.values["p"]
    ax.axhline(0.0, color="k", lw=0.8, gid="ground")
    ax.set_xlim(xy[:, 0].min() - pad, xy[:, 0].max() + pad)
    ax.set_ylim(min(xy[:, 1].min(), 0.0) - pad, xy[:, 1].max() + 2 * pad)
    ax.set_aspect("equal")
    ax.set_axis_off()


def _new_axes(ax, size):
    import matplotlib.pyplot as plt

    if ax is not None:
        return ax
    fig = plt.figure(figsize=size)
    fig.subplots_adjust(left=0.02, right=0.98, top=0.9, bottom=0.03)
    return fig.add_subplot()


def bike_side_view_plot(params, ax=None):
    """The bike in its static ride position: frame, fork axis, swingarm, shock, wheels.

    Parameters
    ----------
    params : mapping
        The ``motorcycle_inplane`` parameters (at least the geometry keys of
        :data:`motovert.models.inplane_geometry.GEOMETRY_KEYS`, SI units).
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
        Lines tagged by :data:`PARTS`, the steering axis (``gid="steering axis"``, drawn to
        the ground: the trail is where it lands ahead of the front contact) and labels of
        the points; x forward from the rear contact point, z up [m], equal aspect.
    """
    geometry = bike_geometry(params)
    ax = _new_axes(ax, (7.5, 3.6))
    pose = geometry.static()
    _draw(ax, pose)
    v, pts = geometry.values, pose.points
    eps = v["epsilon"]
    down = np.array([math.sin(eps), -math.cos(eps)])
    top = pts["fork_top"] - 0.1 * geometry.fork_length * down
    ground = pts["front_axle"] + v["R_f"] / math.cos(eps) * down
    ax.plot([top[0], ground[0]], [top[1], ground[1]], color="C1", lw=0.8, ls="-.",
            gid="steering axis")
    labels = {"G": "G", "pivot": "P", "shock_top": "A", "shock_bottom": "B",
              "rear_axle": "rear axle", "front_axle": "front axle"}
    for name, text in labels.items():
        ax.annotate(text, pts[name], xytext=(5, 4), textcoords="offset points",
                    fontsize="small")
    ax.annotate(f"\N{GREEK SMALL LETTER EPSILON} = {math.degrees(eps):.1f}\N{DEGREE SIGN}",
                top, xytext=(6, 0), textcoords="offset points", fontsize="small", color="C1")
    _frame_axes(ax, [pose], geometry)
    ax.set_title(f"side view: wheelbase {v['p']:.3f} m, caster {math.degrees(eps):.1f}"
                 f"\N{DEGREE SIGN}, swingarm {geometry.arm_length:.3f} m, shock "
                 f"{float(np.hypot(*(pts['shock_bottom'] - pts['shock_top']))):.3f} m",
                 fontsize="medium")
    return ax.figure


def deformed_bike_plot(params, q, ax=None, *, fraction=MODE_FRACTION, exact=True):
    """The bike displaced by the coordinates ``q``, scaled, over its static drawing (ghosted).

    Parameters
    ----------
    params : mapping
        As for :func:`bike_side_view_plot`.
    q : mapping or sequence
        ``z_s`` [m], ``theta`` [rad], ``z_uf`` [m], ``z_ur`` [m] (e.g. a mode shape); only
        their proportions matter.
    ax : matplotlib.axes.Axes, optional
    fraction : float
        The drawing moves ``a q`` with ``a`` such that the farthest drawn point moves
        ``fraction`` times the wheelbase [-] (exact kinematics, see
        :meth:`~motovert.models.inplane_geometry.BikeGeometry.amplitude_for`).
    exact : bool
        Axle heights by the exact kinematics (default) or the first-order map.

    Returns
    -------
    matplotlib.figure.Figure
        Ghost lines ``"static <part>"`` and deformed lines ``"<part>"`` (:data:`PARTS`).
    """
    geometry = bike_geometry(params)
    fraction = check_positive(fraction, "fraction", "-", label="drawn displacement",
                              error=InputError)
    ax = _new_axes(ax, (7.5, 3.6))
    rest = geometry.static()
    _draw(ax, rest, ghost=True)
    a = geometry.amplitude_for(q, fraction * geometry.values["p"], exact=exact)
    moved = geometry.displaced(a * coordinate_vector(q), exact=exact)
    _draw(ax, moved)
    _frame_axes(ax, [rest, moved], geometry)
    return ax.figure


def mode_shape_bike_plot(result, params, ax=None, *, fraction=MODE_FRACTION):
    """Each mode of a modal result drawn as the deformed bike over the static one.

    Parameters
    ----------
    result : ModalResult
        Of a model with the coordinates ``z_s, theta, z_uf, z_ur`` (others, if any, are not
        drawn).
    params : mapping
        The parameter set the modes were computed with.
    ax : sequence of matplotlib.axes.Axes, optional
        One Axes per mode; by default a new figure with two columns.
    fraction : float
        Largest drawn point displacement of each mode over the wheelbase [-].

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    missing = [c for c in COORDINATES if c not in result.coordinates]
    if missing:
        raise InputError(f"the deformed-bike drawing needs the coordinates "
                         f"{', '.join(COORDINATES)}; {result.model} has no "
                         f"{', '.join(missing)}")
    n = len(result.modes)
    if ax is None:
        rows = math.ceil(n / 2)
        height = 2.4 * rows + 0.8  # [in]: 0.8 in on top for the suptitle and the titles
        fig = plt.figure(figsize=(9.5, height))
        fig.subplots_adjust(left=0.01, right=0.99, top=1 - 0.8 / height, bottom=0.02,
                            wspace=0.04, hspace=0.3)
        axes = list(fig.subplots(rows, min(n, 2), squeeze=False).ravel())
        fig.suptitle(f"mode shapes of {result.model} ({result.params}), front to the right; "
                     f"grey dashed: static; largest point displacement drawn "
                     f"{fraction:.0%} of the wheelbase", fontsize="medium", parse_math=False)
    else:
        axes = list(np.ravel(np.asarray(ax, dtype=object)))
        if len(axes) < n:
            raise InputError(f"ax must hold one Axes per mode ({n}), got {len(axes)}")
    for axis, mode in zip(axes, result.modes, strict=False):
        title = (f"{mode.name}: {mode.natural_frequency_hz:.2f} Hz, "
                 f"\N{GREEK SMALL LETTER ZETA} = {mode.damping_ratio:.2f}")
        if np.any(coordinate_vector(mode.shape)):
            deformed_bike_plot(params, mode.shape, ax=axis, fraction=fraction)
        else:  # a mode of coordinates not drawn (a rider, say): the bike stays put
            geometry = bike_geometry(params)
            _draw(axis, geometry.static(), ghost=True)
            _frame_axes(axis, [geometry.static()], geometry)
            title += " (the bike does not move)"
        axis.set_title(title, fontsize="medium")
    for axis in axes[n:]:
        axis.axis("off")
    return axes[0].figure
