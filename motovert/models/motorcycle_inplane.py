"""A real motorcycle in the vertical plane: inclined telescopic fork, swingarm, direct shock.

Built from the planar linear-graph elements (:mod:`motovert.graph.planar_elements`), in
ground axes (x forward from the rear-tyre contact point, z up, angles nose-up positive),
the geometry given in the static ride position::

                           A (x_A, z_A)                     Ft  fork axis at epsilon from
                            \\ K3 shock (k_sr, c_sr), Ur       \\  the vertical, top rearward
       P (x_P, z_P) o--------B  (d_B from P)     E (x_G, z_G)  \\  K4 fork (k_sf, c_sf), Uf
        swingarm  / Jr        frame M3 (m_s, I_y)                \\ Jf prismatic
     (m_sa, I_sa)/                                                o B front axle (p, R_f), M1
     C rear axle (0, R_r), M2 (m_ur)                              | K1 tyre (k_tf, c_tf)
     | K2 tyre (k_tr, c_tr)                                       Pf road_front
     Pr road_rear

The tree: the frame's floating joint J0 (heave z_s and pitch theta free; its forward
position held: constant speed, in axes moving with the bike), rigid arms from the frame's
centre of mass E to its points (Ff at the front axle's static position, Ft on the fork axis
one front radius above it, P the pivot, A the shock's frame eye, Cr at the rear axle's
static position), the fork slider Jf along the steering axis, the swingarm pin Jr and the
swingarm's arms (its centre of mass, the axle C, the shock eye B), and the road drivers.
The chords: the inertias, the weights, the fork and shock spring-dampers along their lines
and their actuators, and the two vertical tyres.

The coordinates are q = (z_s, theta, z_uf, z_ur): the slider and the pin each *measure* their
axle's vertical displacement, so z_uf and z_ur are the axle heights (exactly: the fork's
slide and the swingarm's rotation follow in closed form).  The four preloads (fork, shock,
tyres) are solved so that the given geometry is the static equilibrium.
"""

import math

import numpy as np
import sympy as sp

from motovert.errors import ParameterError
from motovert.graph import (
    FloatingJoint,
    LineForce,
    LineSpringDamper,
    PlanarArm,
    PlanarBody,
    PlanarForceDriver,
    PlanarGraph,
    PlanarMass,
    PlanarMotionDriver,
    PlanarTire,
    PrismaticJoint,
    RevoluteJoint,
)
from motovert.models.base import Output, VehicleModel
from motovert.models.parameters import Schema, Spec

__all__ = ["SCHEMA", "SETS", "PRELOADS", "motorcycle_inplane_graph", "inplane_outputs",
           "wheel_rates", "characteristics", "build"]

def _check_geometry(v):
    """Refuse geometry whose values are each in range but make no bike (see Schema.check)."""
    if v["epsilon"] >= math.pi / 2:  # the fork would lie flat or point forward
        raise ParameterError("caster: steering axis from the vertical epsilon must be < pi/2 "
                             f"[rad] (90 deg: a horizontal fork carries no load), got "
                             f"{v['epsilon']}")
    if not 0 < v["x_G"] < v["p"]:  # else a tyre carries a negative static load
        raise ParameterError("frame centre of mass x_G must lie between the axles, in (0, "
                             f"p) = (0, {v['p']:g}) [m], got {v['x_G']:g}")
    arm = np.array([-v["x_P"], v["R_r"] - v["z_P"]])  # pivot -> axle, as _rear_geometry
    if v["d_B"] > math.hypot(*arm):
        raise ParameterError("shock's swingarm eye d_B must lie on the swingarm, <= its "
                             f"length pivot to axle {math.hypot(*arm):.4g} [m], got "
                             f"{v['d_B']:g}")
    eye = math.hypot(*(np.array([v["x_P"], v["z_P"]]) + v["d_B"] / math.hypot(*arm) * arm
                       - np.array([v["x_A"], v["z_A"]])))
    # relative to the wheelbase: a shock far shorter than the bike is a zero length in
    # double precision (its line of action, the unit vector B - A, is then undefined)
    if eye <= 1e-9 * v["p"]:
        raise ParameterError("shock length, frame eye (x_A, z_A) to swingarm eye (d_B along "
                             f"the swingarm), must be > 0 [m], got {eye:.3g}")


SCHEMA = Schema("motorcycle_inplane", {
    "m_s": Spec("frame mass (chassis, engine, tank, rider held rigidly)", "kg"),
    "I_y": Spec("pitch inertia of the frame about its centre of mass", "kg m^2"),
    "x_G": Spec("frame centre of mass, ahead of the rear-tyre contact point", "m", "real"),
    "z_G": Spec("frame centre of mass height", "m"),
    "R_r": Spec("rear axle height (loaded rear tyre radius)", "m"),
    "R_f": Spec("front axle height (loaded front tyre radius)", "m"),
    "p": Spec("wheelbase (front axle ahead of the rear axle)", "m"),
    "epsilon": Spec("caster: steering axis from the vertical, top rearward", "rad",
                    "nonnegative"),
    "m_uf": Spec("front unsprung mass (wheel, brakes, fork sliders), sliding on the axis",
                 "kg"),
    "k_sf": Spec("fork spring stiffness along its axis (both legs)", "N/m"),
    "c_sf": Spec("fork damping along its axis", "N s/m", "nonnegative"),
    "x_P": Spec("swingarm pivot, ahead of the rear axle", "m"),
    "z_P": Spec("swingarm pivot height", "m"),
    "m_sa": Spec("swingarm mass (its centre of mass midway between pivot and axle)", "kg"),
    "I_sa": Spec("swingarm pitch inertia about its centre of mass", "kg m^2"),
    "m_ur": Spec("rear unsprung mass at the axle (wheel, tyre, brake, sprocket)", "kg"),
    "x_A": Spec("shock's frame eye, ahead of the rear-tyre contact point", "m", "real"),
    "z_A": Spec("shock's frame eye height", "m"),
    "d_B": Spec("shock's swingarm eye, from the pivot along pivot-to-axle", "m"),
    "k_sr": Spec("shock spring stiffness along its line", "N/m"),
    "c_sr": Spec("shock damping along its line", "N s/m", "nonnegative"),
    "k_tf": Spec("front tyre vertical stiffness", "N/m"),
    "c_tf": Spec("front tyre damping", "N s/m", "nonnegative", 0.0),
    "k_tr": Spec("rear tyre vertical stiffness", "N/m"),
    "c_tr": Spec("rear tyre damping", "N s/m", "nonnegative", 0.0),
}, corners={"front": ("k_sf", "c_sf"), "rear": ("k_sr", "c_sr")}, check=_check_geometry)
# the hardware of a corner acts along the element's own line: the fork's axis, the shock's
# eye-to-eye line (its curves in the extension rate and compression along that line)

SPORT_NOTES = """\
Geometry of a current 1000 cc sports bike in the static ride position with its rider
(reasoning from published dimensions, not one measured bike): wheelbase 1.405 m
(1.40-1.42 on current superbikes); caster 24 deg (23.5-24.5); loaded radii 0.295 m front
(120/70 ZR17, 0.30 m free, ~5 mm static deflection) and 0.310 m rear (190/55 ZR17); centre
of mass with rider 0.700 m ahead of the rear contact (0.705 m behind the front axle: ~50/50
sprung split), 0.620 m high (bike alone ~0.55, the rider raises it).  Swingarm 0.58 m, pivot
0.568 m ahead of the axle and 0.425 m high (the arm falls ~11.5 deg from pivot to axle).
Direct-mount shock, ~0.31 m eye to eye, nearly perpendicular to the arm, a little forward of
vertical: frame eye at (0.375, 0.680) m, swingarm eye 0.260 m from the pivot (motion ratio
0.4218).  Masses: frame + engine + tank + rider 230 kg (~150 kg sprung bike + 80 kg rider),
I_y 55 kg m^2; front unsprung 16 kg (wheel, tyre, discs, calipers, sliders, axle); swingarm
9 kg (aluminium), I_sa 0.30 kg m^2 (slender 0.58 m arm, m l^2/12 = 0.25, plus boxes); rear
unsprung 17.5 kg (with half the arm ~22 kg, the vertical model's value).
Springs and dampers are chosen so that the wheel rates land on the vertical model's sport
set: fork k_sf = 20 kN/m cos^2(24 deg) = 16.69 kN/m and c_sf = 1400 cos^2(24 deg) = 1170
N s/m along the axis (front wheel rate k_sf/cos^2(epsilon) = 20.0 kN/m); shock k_sr = 134
N/mm (a direct-mount spring), elastic rear rate k_sr MR^2 = 23.84 kN/m, plus the shock
preload's geometric term (+0.17 kN/m) = 24.0 kN/m; c_sr = 1800 / MR^2 = 10100 N s/m.  Tyres
160 and 190 kN/m radial, 100 and 120 N s/m (small)."""

SETS = {
    "sport": ({
        "m_s": 230.0, "I_y": 55.0, "x_G": 0.700, "z_G": 0.620, "R_r": 0.310, "R_f": 0.295,
        "p": 1.405, "epsilon": math.radians(24.0), "m_uf": 16.0, "k_sf": 16690.0,
        "c_sf": 1170.0, "x_P": 0.568, "z_P": 0.425, "m_sa": 9.0, "I_sa": 0.30, "m_ur": 17.5,
        "x_A": 0.375, "z_A": 0.680, "d_B": 0.260, "k_sr": 134000.0, "c_sr": 10100.0,
        "k_tf": 160000.0, "c_tf": 100.0, "k_tr": 190000.0, "c_tr": 120.0,
    }, SPORT_NOTES),
}

#: Static preloads [N]: fork, shock, front tyre, rear tyre (compression positive).
PRELOADS = sp.symbols("F_sf F_sr F_tf F_tr")


def motorcycle_inplane_graph(name="motorcycle_inplane"):
    """The planar graph of the module docstring (parameters as the schema's symbols)."""
    P = {k: sp.Symbol(k) for k in SCHEMA}
    g = sp.Symbol("g")
    F_sf, F_sr, F_tf, F_tr = PRELOADS
    eps = P["epsilon"]
    down = (sp.sin(eps), -sp.cos(eps))  # fork extension direction
    arm = (-P["x_P"], P["R_r"] - P["z_P"])  # pivot -> axle
    arm_length = sp.sqrt(arm[0] ** 2 + arm[1] ** 2)

    def from_cg(x, z):
        return (x - P["x_G"], z - P["z_G"])

    graph = PlanarGraph("Q", nodes=["E", "Ff", "Ft", "P", "A", "Cr", "B", "S", "SG", "C",
                                    "SB", "Pf", "Pr"], name=name)
    graph.add(FloatingJoint("J0", "Q", "E", r0=(P["x_G"], P["z_G"]), z="z_s", theta="theta"))
    graph.add(PlanarArm("Tf", "E", "Ff", r0=from_cg(P["p"], P["R_f"])))
    graph.add(PlanarArm("Tt", "E", "Ft", r0=from_cg(P["p"] - P["R_f"] * down[0],
                                                     P["R_f"] - P["R_f"] * down[1])))
    graph.add(PlanarArm("Tp", "E", "P", r0=from_cg(P["x_P"], P["z_P"])))
    graph.add(PlanarArm("Ta", "E", "A", r0=from_cg(P["x_A"], P["z_A"])))
    graph.add(PlanarArm("Tr", "E", "Cr", r0=from_cg(0, P["R_r"])))
    graph.add(PrismaticJoint("Jf", "Ff", "B", axis=down, coordinate="z_uf", measure="B"))
    graph.add(RevoluteJoint("Jr", "P", "S", coordinate="z_ur", measure="C"))
    graph.add(PlanarArm("Tsg", "S", "SG", r0=(arm[0] / 2, arm[1] / 2)))
    graph.add(PlanarArm("Tc", "S", "C", r0=arm))
    graph.add(PlanarArm("Tb", "S", "SB", r0=(P["d_B"] * arm[0] / arm_length,
                                              P["d_B"] * arm[1] / arm_length)))
    graph.add(PlanarMotionDriver("N1", "Q", "Pf", input="road_front", r0=(P["p"], 0)))
    graph.add(PlanarMotionDriver("N2", "Q", "Pr", input="road_rear"))
    graph.add(PlanarBody("M3", "Q", "E", m=P["m_s"], I=P["I_y"]))
    graph.add(PlanarMass("M1", "Q", "B", m=P["m_uf"]))
    graph.add(PlanarBody("M5", "Q", "SG", m=P["m_sa"], I=P["I_sa"]))
    graph.add(PlanarMass("M2", "Q", "C", m=P["m_ur"]))
    graph.add(LineSpringDamper("K4", "B", "Ft", k=P["k_sf"], c=P["c_sf"], preload=F_sf))
    graph.add(LineSpringDamper("K3", "SB", "A", k=P["k_sr"], c=P["c_sr"], preload=F_sr))
    graph.add(PlanarTire("K1", "Pf", "B", k=P["k_tf"], c=P["c_tf"], preload=F_tf))
    graph.add(PlanarTire("K2", "Pr", "C", k=P["k_tr"], c=P["c_tr"], preload=F_tr))
    for name_, node, mass in (("Fp", "E", "m_s"), ("Wf", "B", "m_uf"), ("Wa", "SG", "m_sa"),
                              ("Wr", "C", "m_ur")):
        graph.add(PlanarForceDriver(name_, "Q", node, value=-P[mass] * g, direction="z"))
    graph.add(LineForce("Uf", "B", "Ft", input="force_front"))
    graph.add(LineForce("Ur", "SB", "A", input="force_rear"))
    return graph


def inplane_outputs(model):
    """The named outputs of a model built on :func:`motorcycle_inplane_graph`: the issue's
    fourteen and, as in the vertical motorcycle, ``z_front`` and ``z_rear`` (the frame above
    the axles: what the skyhook and the active-suspension sensors measure)."""
    eom = model.eom
    s = {x.name: x for x in [*eom.signals.q, *eom.signals.qdd]}
    return [
        Output("z_s", s["z_s"], "m", "frame vertical displacement at its centre of mass"),
        Output("theta", s["theta"], "rad", "frame pitch angle, positive nose-up"),
        Output("z_uf", s["z_uf"], "m", "front axle vertical displacement"),
        Output("z_ur", s["z_ur"], "m", "rear axle vertical displacement"),
        Output("z_front", eom.height["Ff"], "m",
               "frame vertical displacement at the front axle's static position"),
        Output("z_rear", eom.height["Cr"], "m",
               "frame vertical displacement at the rear axle's static position"),
        Output("acc_s", s["z_s_ddot"], "m/s^2", "frame vertical acceleration at its centre of "
               "mass"),
        Output("acc_theta", s["theta_ddot"], "rad/s^2", "frame pitch acceleration"),
        Output("travel_front", eom.across["K4"], "m",
               "fork extension along its axis (extension positive)"),
        Output("travel_rear", eom.across["K3"], "m",
               "shock extension eye to eye (extension positive)"),
        Output("susp_force_front", eom.through["K4"], "N",
               "dynamic fork force along its axis, positive in compression (pushing apart)"),
        Output("susp_force_rear", eom.through["K3"], "N",
               "dynamic shock force, positive in compression (pushing apart)"),
        Output("tire_force_front", eom.through["K1"], "N",
               "dynamic front tyre load, positive adding to the static load"),
        Output("tire_force_rear", eom.through["K2"], "N",
               "dynamic rear tyre load, positive adding to the static load"),
        Output("wheel_travel_front", eom.height["Ff"] - s["z_uf"], "m",
               "frame point at the front axle's static position minus the axle, vertical "
               "(extension positive)"),
        Output("wheel_travel_rear", eom.height["Cr"] - s["z_ur"], "m",
               "frame point at the rear axle's static position minus the axle, vertical "
               "(extension positive)"),
    ]


def _rear_geometry(v, beta):
    """Rear axle height, shock length and their first two derivatives in the swingarm
    rotation ``beta`` [rad], frame held (plain numpy)."""
    arm = np.array([-v["x_P"], v["R_r"] - v["z_P"]])
    frac = v["d_B"] / math.hypot(*arm)
    c, s = math.cos(beta), math.sin(beta)
    rot, drot, ddrot = (np.array([[c, -s], [s, c]]), np.array([[-s, -c], [c, -s]]),
                        np.array([[-c, s], [-s, -c]]))
    d = np.array([v["x_P"], v["z_P"]]) + frac * rot @ arm - np.array([v["x_A"], v["z_A"]])
    d1, d2 = frac * drot @ arm, frac * ddrot @ arm
    length = math.hypot(*d)
    l1 = d @ d1 / length
    l2 = (d1 @ d1 + d @ d2) / length - l1**2 / length
    return (drot @ arm)[1], (ddrot @ arm)[1], length, l1, l2


def wheel_rates(values, shock_preload):
    """Wheel rates and the rear motion ratio at the static position, frame held.

    Parameters
    ----------
    values : mapping
        A ``motorcycle_inplane`` parameter set (SI units).
    shock_preload : float
        The shock's static compression force [N] (``model.static_loads()`` gives it).

    Returns
    -------
    dict
        ``front`` = k_sf / cos^2(epsilon) [N/m] (the axle slides along the fork, the tyre
        carries no horizontal force), ``motion_ratio_rear`` MR = |dL_shock/dz_axle| [-],
        ``rear_elastic`` = k_sr MR^2 [N/m] and ``rear`` = k_sr MR^2 - F_sr d2L/dz^2 [N/m]
        (the preload's geometric term added).
    """
    z1, z2, _, l1, l2 = _rear_geometry(values, 0.0)
    mr = abs(l1 / z1)
    d2l = (l2 * z1 - l1 * z2) / z1**3  # d2L/dz2 by the chain rule through beta
    elastic = values["k_sr"] * mr**2
    return {"front": values["k_sf"] / math.cos(values["epsilon"]) ** 2,
            "motion_ratio_rear": mr, "rear_elastic": elastic,
            "rear": elastic - shock_preload * d2l}


def characteristics(model, pset):
    """Both wheel rates and the rear motion ratio at the static position (see
    :func:`wheel_rates`), for the report and ``motovert equations``."""
    values = pset.to_dict()
    rates = wheel_rates(values, model.static_loads(pset)["forces"]["K3"])
    return [
        ("front wheel rate", rates["front"], "N/m", "k_sf / cos^2(epsilon), frame held"),
        ("rear motion ratio", rates["motion_ratio_rear"], "-",
         "|dL_shock / dz_axle|, frame held"),
        ("rear wheel rate, elastic", rates["rear_elastic"], "N/m", "k_sr MR^2"),
        ("rear wheel rate", rates["rear"], "N/m",
         "k_sr MR^2 - F_sr d2L/dz^2 (the shock preload's geometric term added)"),
    ]


#: Where the graph figure draws each node: a schematic of the bike (rear left, front right,
#: ground below, frame points on top), spread so that no two nodes or labels overlap, not
#: the true geometry (the shock's eyes, the pivot and the axles' frame points lie within
#: centimetres of each other there).
LAYOUT = {"Q": (1.0, -0.4), "Pr": (0.0, -0.05), "Pf": (2.0, -0.05), "C": (0.0, 0.3),
          "B": (2.0, 0.3), "Cr": (0.0, 0.8), "Ff": (2.0, 0.7), "SG": (0.4, 0.15),
          "S": (0.7, 0.4), "SB": (0.3, 0.55), "P": (0.85, 0.68), "A": (0.5, 1.0),
          "E": (1.1, 1.0), "Ft": (1.7, 1.0)}


def build():
    """Build the in-plane motorcycle (formulated once; use :func:`motovert.models.get_model`)."""
    return VehicleModel(
        "motorcycle_inplane", motorcycle_inplane_graph(), list(PRELOADS), SCHEMA, SETS,
        "sport", ["z_s", "theta", "z_uf", "z_ur"], inplane_outputs,
        wheelbase=sp.Symbol("p"), sketch=__doc__, characteristics=characteristics,
        layout=LAYOUT)
