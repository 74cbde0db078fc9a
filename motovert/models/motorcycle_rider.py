"""The paper's 4-DOF motorcycle with a rider on a seat spring-damper (5 DOF).

::

                         R  rider M4 (m_r), coordinate z_r
                         ^
                         | K5 seat (k_r, c_r)           Fr (rider weight)
                         |
          S <============+ E ====================> D   (the motorcycle graph:
          seat point  T13 (l_r behind the CG)           T11, T12, K1..K4, M1..M3, N1, N2)

The graph is the ``motorcycle`` graph (:func:`motovert.models.motorcycle.motorcycle_graph`,
the paper's Figure 2) plus a rigid arm T13 = (-l_r, 0) from the body's centre of mass E to
the seat point S on the CG's line, a seat spring-damper K5 from S to the rider node R,
the rider's point mass M4 and the rider's weight Fr.  ``m_s`` and ``I_y`` are the bike's
sprung mass and pitch inertia *without* the rider; ``a`` and ``b`` are measured from the
bike's own sprung centre of mass.  Because the seat force acts at l_r behind the CG it
also pitches the frame: the stiffness matrix gets the coupling ``k_r l_r`` between theta
and z_r and ``k_r l_r^2`` on the pitch diagonal (and the same for c_r).

q = [z_s, theta, z_uf, z_ur, z_r] = 0 is the static equilibrium: the seat, the
suspensions and the tyres carry their static preloads.
"""

import math

import sympy as sp

from motovert.graph import ForceDriver, Mass, RigidArm, SpringDamper
from motovert.models import motorcycle
from motovert.models.base import Output, VehicleModel, acceleration_of, output_table
from motovert.models.parameters import Schema, Spec

__all__ = ["SCHEMA", "SETS", "motorcycle_rider_graph", "build", "rider_off_the_frame",
           "rider_split"]

SCHEMA = Schema("motorcycle_rider", {
    **{k: motorcycle.SCHEMA[k] for k in motorcycle.SCHEMA},
    "m_s": Spec("sprung mass of the bike without the rider", "kg"),
    "I_y": Spec("pitch inertia of the bike's sprung mass without the rider", "kg m^2"),
    "a": Spec("distance from the bike's sprung centre of mass to the front axle", "m"),
    "b": Spec("distance from the bike's sprung centre of mass to the rear axle", "m"),
    "m_r": Spec("rider mass on the seat", "kg"),
    "k_r": Spec("seat-rider vertical stiffness", "N/m"),
    "c_r": Spec("seat-rider vertical damping", "N s/m", "nonnegative"),
    "l_r": Spec("distance of the seat point behind the bike's sprung centre of mass", "m",
                "nonnegative"),
}, corners={**motorcycle.SCHEMA.corners, "seat": ("k_r", "c_r")})

#: Static preloads: the motorcycle's four and the seat's.
PRELOADS = [*motorcycle.PRELOADS, sp.Symbol("F_seat")]


def rider_split(m_s, I_y, m_r, d):
    """A rigid body of mass ``m_s`` [kg] and pitch inertia ``I_y`` [kg m^2] less a point mass
    ``m_r`` [kg] at ``d`` [m] behind its centre of mass on a horizontal line.

    Returns
    -------
    (m_b, x_b, I_b)
        The rest's mass [kg], its centre of mass ``x_b = m_r d / m_b`` [m] ahead of the
        combined one (moments about the combined CG) and its inertia [kg m^2] about its own
        centre, by the parallel-axis theorem ``I_y = I_b + m_b x_b^2 + m_r d^2``.
    """
    m_b = m_s - m_r
    x_b = m_r * d / m_b
    return m_b, x_b, I_y - m_b * x_b**2 - m_r * d**2


def rider_off_the_frame(values, m_r, d):
    """Take a rider (point mass) out of a rigid sprung mass: the bike-only values.

    The combined sprung mass ``m_s`` [kg] with pitch inertia ``I_y`` [kg m^2] about its
    centre of mass, ``a`` and ``b`` [m] from it to the axles, holds a rider of mass
    ``m_r`` [kg] whose centre of mass is ``d`` [m] behind the combined one on its line.
    The bike alone has ``m_b = m_s - m_r``, its centre of mass ``x_b = m_r d / m_b``
    ahead of the combined one (moments about the combined CG), and, by the parallel-axis
    theorem ``I_y = I_b + m_b x_b^2 + m_r d^2``, the inertia ``I_b``.  The seat point is
    ``l_r = d + x_b`` behind the bike's centre of mass.  With a rigid seat the result is
    exactly the combined rigid body again (same mass, centre, inertia and axle loads).

    Parameters
    ----------
    values : mapping
        A ``motorcycle`` parameter set (SI units).
    m_r : float
        Rider mass [kg], less than ``m_s``.
    d : float
        Distance of the rider's centre of mass behind the combined centre of mass [m].

    Returns
    -------
    dict
        ``motorcycle_rider`` values without the seat's ``k_r`` and ``c_r``.
    """
    m_b, x_b, inertia = rider_split(values["m_s"], values["I_y"], m_r, d)
    return {**values, "m_s": m_b, "I_y": inertia, "a": values["a"] - x_b,
            "b": values["b"] + x_b, "m_r": m_r, "l_r": d + x_b}


# The seated rider (Fairley & Griffin 1989, single-degree-of-freedom fit of the vertical
# apparent mass of 60 seated subjects): natural frequency 5 Hz, damping ratio 0.475.
_RIDER_MASS, _RIDER_BEHIND_CG = 75.0, 0.10
_SEAT_HZ, _SEAT_ZETA = 5.0, 0.475
_SEAT_K = _RIDER_MASS * (2 * math.pi * _SEAT_HZ) ** 2
_SEAT_C = 2 * _SEAT_ZETA * math.sqrt(_SEAT_K * _RIDER_MASS)

SPORT_NOTES = f"""\
The motorcycle 'sport' set (a road sports bike with a 75 kg rider: sprung mass 230 kg,
I_y 55 kg m^2 about the combined CG, a 0.68 m, b 0.72 m) with the rider taken off the
frame and put on the seat.  The rider's centre of mass is taken 0.10 m behind the
combined CG (a sport riding position: hips a little behind the middle of a 1.40 m
wheelbase; an assumption, not a measurement).  Taking the 75 kg point mass out
(rider_off_the_frame): bike sprung mass 155 kg, its CG 75 x 0.10 / 155 = 0.0484 m ahead of
the combined one (a 0.6316, b 0.7684 m), seat point l_r = 0.1484 m behind it, pitch
inertia by the parallel-axis theorem 55 - 155 x 0.0484^2 - 75 x 0.10^2 = 53.89 kg m^2
(the rider's own centroidal pitch inertia stays with the frame: hands, knees and feet
make the rider's trunk follow the frame's pitch).  With a rigid seat this is the
motorcycle set exactly: same total mass, CG, inertia and axle loads.
Seat: the seated human's vertical apparent mass has its principal resonance near 5 Hz
(Fairley & Griffin 1989, J. Biomech. 22, 81-94: a one-degree-of-freedom fit to 60
subjects gives f0 = 5 Hz and damping ratio 0.475; ISO 5982:2001 and Wei & Griffin 1998
give 4-6 Hz).  With the whole rider as the moving mass, k_r = m_r (2 pi 5 Hz)^2 =
{_SEAT_K:.0f} N/m and c_r = 2 x 0.475 sqrt(k_r m_r) = {_SEAT_C:.0f} N s/m (within the
3e4-1e5 N/m and 1e3-3e3 N s/m of the literature).  Simplification stated: on a motorcycle
part of the rider's weight goes through the pegs and the bars, and Fairley & Griffin add
a mass that does not move relative to the seat; here all 75 kg move on the seat, which
overstates the rider's dynamic coupling somewhat."""

SETS = {
    "sport": ({**rider_off_the_frame(motorcycle.SETS["sport"][0], _RIDER_MASS,
                                     _RIDER_BEHIND_CG),
               "k_r": round(_SEAT_K, 1), "c_r": round(_SEAT_C, 1)}, SPORT_NOTES),
}


def motorcycle_rider_graph():
    """The motorcycle graph plus the seat arm T13, the seat K5 and the rider M4 (see above)."""
    m_r, k_r, c_r, l_r = sp.symbols("m_r k_r c_r l_r")
    g = sp.Symbol("g")
    graph = motorcycle.motorcycle_graph(name="motorcycle_rider")
    graph.add_node("S").add_node("R")
    graph.add(RigidArm("T13", "E", "S", body="M3", r0=(-l_r, 0)))
    graph.add(SpringDamper("K5", "S", "R", k=k_r, c=c_r, preload=PRELOADS[-1]))
    graph.add(Mass("M4", "Q", "R", m=m_r, coordinate="z_r"))
    graph.add(ForceDriver("Fr", "Q", "R", value=-m_r * g))
    return graph


def _outputs(model):
    eom = model.eom
    return [
        *motorcycle.motorcycle_outputs(model),
        *output_table(model, [
            ("z_r", "signal", "z_r", "m", "rider vertical displacement"),
            ("acc_r", "signal", "z_r_ddot", "m/s^2", "rider vertical acceleration")]),
        Output("acc_seat", acceleration_of(eom.height["S"], eom.signals), "m/s^2",
               "frame vertical acceleration at the seat point, l_r behind the CG"),
        *output_table(model, [
            ("travel_seat", "across", "K5", "m",
             "seat deflection z_r - (z_s - l_r theta) (extension positive)"),
            ("seat_force", "through", "K5", "N",
             "dynamic seat load, positive in compression (pushing rider and frame apart)")]),
    ]


def build():
    """Build the rider model (formulated once; use :func:`motovert.models.get_model`)."""
    model = VehicleModel(
        "motorcycle_rider", motorcycle_rider_graph(), PRELOADS, SCHEMA, SETS, "sport",
        ["z_s", "theta", "z_uf", "z_ur", "z_r"], _outputs,
        wheelbase=sp.Symbol("a") + sp.Symbol("b"), sketch=__doc__,
        layout={"E": (0, 3), "D": (2, 3), "A": (-2, 3), "B": (2, 1.5), "C": (-2, 1.5),
                "Pf": (2, 0), "Pr": (-2, 0), "Q": (0, -1), "S": (-1, 3.6), "R": (-1, 4.8)})
    #: Output weighted for ride comfort (ISO 2631-1): the rider on the seat.
    model.comfort_point = "acc_r"
    return model
