"""The in-plane motorcycle with a rider on a seat spring-damper (5 DOF).

::

                  R  rider M6 (m_r), coordinate z_r (vertical only)
                  |
                  | K5 seat (k_r, c_r), vertical       Fr (rider weight)
                  |
       St o=======+======= E (x_G, z_G) ===>  (the motorcycle_inplane graph: frame, fork,
       seat point Ts (l_r behind the CG,            swingarm, shock, tyres)
       on the CG's horizontal line)

The graph is the ``motorcycle_inplane`` graph
(:func:`motovert.models.motorcycle_inplane.motorcycle_inplane_graph`) plus a frame arm Ts =
(-l_r, 0) from the frame's centre of mass E to the seat point St, the rider node R above it
on a floating joint from the ground with only its height free (the rider moves vertically;
its forward motion is the bike's, removed in axes moving with it), a seat spring-damper K5
from St to R along their (vertical) line, the rider's point mass M6 and weight Fr.
``m_s``, ``I_y``, ``x_G`` and ``z_G`` are the frame's *without* the rider.  As on the vertical
``motorcycle_rider``, the seat force acts l_r behind the CG, so it pitches the frame: the
stiffness matrix gets ``k_r l_r`` between theta and z_r and ``k_r l_r^2`` on the pitch
diagonal (and the same for c_r).

The rider node sits ``SEAT_LINE_M`` above the seat point only to give the seat's line a
length; the linear model does not depend on it (the seat point's horizontal motion is of
second order in theta, so the line stays vertical to first order and the preload's
geometric stiffness vanishes).

q = [z_s, theta, z_uf, z_ur, z_r] = 0 is the static equilibrium: the seat, the
suspensions and the tyres carry their static preloads.
"""

import math

import sympy as sp

from motovert.graph import FloatingJoint, LineSpringDamper, PlanarArm, PlanarForceDriver, PlanarMass
from motovert.models import motorcycle_inplane as inplane
from motovert.models.base import Output, VehicleModel, acceleration_of
from motovert.models.motorcycle_rider import rider_split
from motovert.models.parameters import Schema, Spec

__all__ = ["SCHEMA", "SETS", "PRELOADS", "SEAT_LINE_M", "motorcycle_inplane_rider_graph",
           "rider_off_the_frame", "build"]

SCHEMA = Schema("motorcycle_inplane_rider", {
    **{k: inplane.SCHEMA[k] for k in inplane.SCHEMA},
    "m_s": Spec("frame mass without the rider (chassis, engine, tank)", "kg"),
    "I_y": Spec("pitch inertia of the frame without the rider about its centre of mass",
                "kg m^2"),
    "x_G": Spec("frame centre of mass without the rider, ahead of the rear-tyre contact point",
                "m", "real"),
    "z_G": Spec("frame centre of mass height without the rider", "m"),
    "m_r": Spec("rider mass on the seat", "kg"),
    "k_r": Spec("seat-rider vertical stiffness", "N/m"),
    "c_r": Spec("seat-rider vertical damping", "N s/m", "nonnegative"),
    "l_r": Spec("distance of the seat point behind the frame's centre of mass, on its "
                "horizontal line", "m", "nonnegative"),
}, corners={**inplane.SCHEMA.corners, "seat": ("k_r", "c_r")})

#: Static preloads [N]: fork, shock, front tyre, rear tyre and the seat (compression positive).
PRELOADS = [*inplane.PRELOADS, sp.Symbol("F_seat")]

#: Height [m] of the rider node above the seat point: the seat line's length only (the
#: linear model is independent of it, see the module docstring).
SEAT_LINE_M = 0.30


def rider_off_the_frame(values, m_r, d):
    """Take a rider (point mass) out of a rigid in-plane frame: the frame-only values.

    The combined frame of mass ``m_s`` [kg], pitch inertia ``I_y`` [kg m^2] about its centre
    of mass at ``(x_G, z_G)`` [m] holds a rider of mass ``m_r`` [kg] whose centre of mass is
    ``d`` [m] behind the combined one on its horizontal line.  The frame alone has
    ``m_b = m_s - m_r``, its centre of mass ``e = m_r d / m_b`` ahead of the combined one at the
    same height (moments about the combined CG), and, by the parallel-axis theorem
    ``I_y = I_b + m_b e^2 + m_r d^2``, the inertia ``I_b``.  The seat point is ``l_r = d + e``
    behind the frame's centre of mass.  With a rigid seat the result is exactly the combined
    rigid body again (same mass, centre, inertia, hence the same axle loads).

    Parameters
    ----------
    values : mapping
        A ``motorcycle_inplane`` parameter set (SI units).
    m_r : float
        Rider mass [kg], less than ``m_s``.
    d : float
        Distance of the rider's centre of mass behind the combined centre of mass [m].

    Returns
    -------
    dict
        ``motorcycle_inplane_rider`` values without the seat's ``k_r`` and ``c_r``.
    """
    m_b, e, inertia = rider_split(values["m_s"], values["I_y"], m_r, d)
    return {**values, "m_s": m_b, "I_y": inertia, "x_G": values["x_G"] + e,
            "z_G": values["z_G"], "m_r": m_r, "l_r": d + e}


# The seated rider as on the vertical motorcycle_rider (Fairley & Griffin 1989): 5 Hz,
# damping ratio 0.475, with this bike's 80 kg rider as the moving mass.
_RIDER_MASS, _RIDER_BEHIND_CG = 80.0, 0.10
_SEAT_HZ, _SEAT_ZETA = 5.0, 0.475
_SEAT_K = _RIDER_MASS * (2 * math.pi * _SEAT_HZ) ** 2
_SEAT_C = 2 * _SEAT_ZETA * math.sqrt(_SEAT_K * _RIDER_MASS)
_SPORT = rider_off_the_frame(inplane.SETS["sport"][0], _RIDER_MASS, _RIDER_BEHIND_CG)

SPORT_NOTES = f"""\
The motorcycle_inplane 'sport' set (a 1000 cc sports bike in its static ride position:
frame + engine + tank + rider 230 kg, I_y 55 kg m^2 about the combined CG at x_G 0.700 m,
z_G 0.620 m; its notes give ~150 kg bike + 80 kg rider) with the 80 kg rider taken off the
frame and put on the seat.  The rider's centre of mass is taken 0.10 m behind the combined
CG on its horizontal line (the vertical motorcycle_rider's sport riding position; an
assumption, not a measurement; a seat point on the CG's line is the issue's geometry).
Taking the 80 kg point mass out (rider_off_the_frame): frame mass 150 kg; its CG
80 x 0.10 / 150 = {_SPORT['x_G'] - 0.700:.4f} m ahead of the combined one, x_G =
{_SPORT['x_G']:.4f} m, z_G unchanged 0.620 m (the rider is on the combined CG's height, so
the vertical moment balance moves nothing); seat point l_r = {_SPORT['l_r']:.4f} m behind the
frame's CG; pitch inertia by the parallel-axis theorem 55 - 150 x
{_SPORT['x_G'] - 0.700:.4f}^2 - 80 x 0.10^2 = {_SPORT['I_y']:.2f} kg m^2 (the rider's own
centroidal pitch inertia, and the part from the rider's centre being higher than the seat,
stay with the frame: hands, knees and feet make the rider's trunk follow the frame's
pitch).  The axle loads are unchanged.  With a rigid seat this is the motorcycle_inplane
set exactly: same total mass, CG, inertia and axle loads.
Seat: as motorcycle_rider (Fairley & Griffin 1989, J. Biomech. 22, 81-94: a
one-degree-of-freedom fit to the vertical apparent mass of 60 seated subjects, f0 = 5 Hz,
damping ratio 0.475; ISO 5982:2001 and Wei & Griffin 1998 give 4-6 Hz).  With the whole
80 kg rider as the moving mass, k_r = m_r (2 pi 5 Hz)^2 = {_SEAT_K:.0f} N/m and
c_r = 2 x 0.475 sqrt(k_r m_r) = {_SEAT_C:.0f} N s/m.  Simplification stated: part of the
rider's weight goes through the pegs and the bars; here all 80 kg move on the seat, which
overstates the rider's dynamic coupling somewhat."""

SETS = {"sport": ({**_SPORT, "k_r": round(_SEAT_K, 1), "c_r": round(_SEAT_C, 1)},
                  SPORT_NOTES)}


def motorcycle_inplane_rider_graph():
    """The in-plane graph plus the seat arm Ts, the rider joint Jrd, the seat K5, the rider
    M6 and its weight Fr (see the module docstring)."""
    m_r, k_r, c_r, l_r, x_G, z_G = sp.symbols("m_r k_r c_r l_r x_G z_G")
    graph = inplane.motorcycle_inplane_graph(name="motorcycle_inplane_rider")
    graph.add_node("St").add_node("R")
    graph.add(PlanarArm("Ts", "E", "St", r0=(-l_r, 0)))
    # exact (rational) so the solved seat preload prints as g m_r, not 1.0 g m_r
    line = sp.nsimplify(SEAT_LINE_M)
    graph.add(FloatingJoint("Jrd", "Q", "R", r0=(x_G - l_r, z_G + line), z="z_r"))
    graph.add(PlanarMass("M6", "Q", "R", m=m_r))
    graph.add(LineSpringDamper("K5", "St", "R", k=k_r, c=c_r, preload=PRELOADS[-1]))
    graph.add(PlanarForceDriver("Fr", "Q", "R", value=-m_r * sp.Symbol("g"), direction="z"))
    return graph


def _outputs(model):
    eom = model.eom
    s = {x.name: x for x in [*eom.signals.q, *eom.signals.qdd]}
    return [
        *inplane.inplane_outputs(model),
        Output("z_r", s["z_r"], "m", "rider vertical displacement"),
        Output("acc_r", s["z_r_ddot"], "m/s^2", "rider vertical acceleration"),
        Output("acc_seat", acceleration_of(eom.height["St"], eom.signals), "m/s^2",
               "frame vertical acceleration at the seat point, l_r behind the CG"),
        Output("travel_seat", eom.across["K5"], "m",
               "seat deflection z_r - (z_s - l_r theta) (extension positive)"),
        Output("seat_force", eom.through["K5"], "N",
               "dynamic seat load, positive in compression (pushing rider and frame apart)"),
    ]


def build():
    """Build the in-plane rider model (formulated once; use :func:`motovert.models.get_model`)."""
    model = VehicleModel(
        "motorcycle_inplane_rider", motorcycle_inplane_rider_graph(), PRELOADS, SCHEMA, SETS,
        "sport", ["z_s", "theta", "z_uf", "z_ur", "z_r"], _outputs,
        wheelbase=sp.Symbol("p"), sketch=__doc__, characteristics=inplane.characteristics,
        layout={**inplane.LAYOUT, "St": (1.35, 1.3), "R": (1.5, 1.6)})
    #: Output weighted for ride comfort (ISO 2631-1): the rider on the seat.
    model.comfort_point = "acc_r"
    return model
