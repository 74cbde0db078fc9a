"""The paper's 4-DOF motorcycle (Figure 2), built as a linear graph.

::

          Fp (weight)        T12 (a ahead)
     Q ------------> E ===================> D   front suspension top
                     ||  M3: m_s, I_y       |
                     ||  (pitch theta)      | K4 (k_sf, c_sf)   Uf (force_front)
     T11 (b behind)  ||                     v
     A <=============++              B  front unsprung mass  M1 (m_uf)
     |                               |
     | K3 (k_sr, c_sr)  Ur           | K1 tyre (k_tf, c_tf)
     v                               v
     C  rear unsprung mass M2 (m_ur) Pf  front road  <-- N1 (road_front) -- Q
     |
     | K2 tyre (k_tr, c_tr)
     v
     Pr  rear road  <-- N2 (road_rear) -- Q

Nodes: Q ground; E body centre of mass; D, A the front and rear suspension
mounts on the body (rigid arms T12 = (a, 0) and T11 = (-b, 0)); B, C the front
and rear unsprung masses; Pf, Pr the road under the tyres.  Edges as in the
paper: M1, M2 unsprung masses (with their weights Wf, Wr), M3 the body (mass and
pitch inertia), T11, T12 rigid arms, K3, K4 rear and front suspension, K1, K2
front and rear tyre, N1, N2 road motion drivers (their through variables are the
ground reactions), Fp the body's weight; Uf, Ur actuator forces in parallel with
the suspensions (positive pushing body and wheel apart).

The springs and tyres are preloaded by the static loads, so the geometry given
(a, b) is the static ride geometry and q = [z_s, theta, z_uf, z_ur] = 0 the static
equilibrium.
"""

import sympy as sp

from motovert.graph import (
    Body,
    ForceDriver,
    LinearGraph,
    Mass,
    MotionDriver,
    RigidArm,
    SpringDamper,
    Tire,
)
from motovert.models.base import VehicleModel, output_table
from motovert.models.parameters import Schema, Spec

__all__ = ["SCHEMA", "SETS", "PRELOADS", "motorcycle_graph", "motorcycle_outputs", "build"]

SCHEMA = Schema("motorcycle", {
    "m_s": Spec("sprung mass", "kg"),
    "I_y": Spec("pitch inertia of the sprung mass", "kg m^2"),
    "m_uf": Spec("front unsprung mass", "kg"),
    "m_ur": Spec("rear unsprung mass", "kg"),
    "a": Spec("distance from the centre of mass to the front axle", "m"),
    "b": Spec("distance from the centre of mass to the rear axle", "m"),
    "k_sf": Spec("front suspension stiffness", "N/m"),
    "k_sr": Spec("rear suspension stiffness", "N/m"),
    "c_sf": Spec("front suspension damping", "N s/m", "nonnegative"),
    "c_sr": Spec("rear suspension damping", "N s/m", "nonnegative"),
    "k_tf": Spec("front tyre stiffness", "N/m"),
    "k_tr": Spec("rear tyre stiffness", "N/m"),
    "c_tf": Spec("front tyre damping", "N s/m", "nonnegative", 0.0),
    "c_tr": Spec("rear tyre damping", "N s/m", "nonnegative", 0.0),
}, corners={"front": ("k_sf", "c_sf"), "rear": ("k_sr", "c_sr")})

PAPER_NOTES = """\
Table A1 of the seed paper, exactly as printed: K3 rear suspension 55000, K4 front
suspension 110000, K1 front tyre 116000, K2 rear tyre 232000 N/m, C3 front suspension
damping 640, C4 (printed 'rear tire suspension coefficient', read as rear suspension
damping) 320 N s/m.  These are heavy-vehicle magnitudes (12.85 t sprung mass), not a
motorcycle's; they are kept to reproduce the paper.  The paper gives no tyre damping."""

SPORT_NOTES = """\
A realistic road sports motorcycle with a 75 kg rider (reasoning, not a measured bike):
wet bike about 195 kg, of which about 16 kg front and 22 kg rear unsprung (wheel, tyre,
brakes, fork sliders; swingarm share), so sprung mass 195 - 38 + 75 = 232 ~ 230 kg.
CG 0.68 m behind the front axle, wheelbase 1.40 m.  Pitch inertia of the sprung mass
55 kg m^2 (radius of gyration 0.49 m).  Wheel rates: fork 2 x 9.5 N/mm at 24 deg caster
gives 19000/cos^2(24 deg) ~ 22.8 kN/m; with stiction and sag we take 20 kN/m; rear
shock 95 N/mm through a linkage of ratio ~0.5 gives ~24 kN/m.  Tyre radial stiffness
160 kN/m front, 190 kN/m rear (order 1.5-2.5e5 N/m for road tyres).  Damping at wheel
1400 and 1800 N s/m (damping ratio about 0.4 in bounce).  Result: bounce 2.0 Hz, pitch
3.0 Hz, wheel hops 15.7 and 16.9 Hz (undamped).  Tyre damping taken as 0 (small)."""

SETS = {
    "sport": ({"m_s": 230.0, "I_y": 55.0, "m_uf": 16.0, "m_ur": 22.0, "a": 0.68, "b": 0.72,
               "k_sf": 20000.0, "k_sr": 24000.0, "c_sf": 1400.0, "c_sr": 1800.0,
               "k_tf": 160000.0, "k_tr": 190000.0, "c_tf": 0.0, "c_tr": 0.0}, SPORT_NOTES),
    "paper": ({"m_s": 12850.0, "I_y": 3443.05, "m_uf": 1400.0, "m_ur": 700.0, "a": 1.716,
               "b": 1.271, "k_sf": 110000.0, "k_sr": 55000.0, "c_sf": 640.0, "c_sr": 320.0,
               "k_tf": 116000.0, "k_tr": 232000.0, "c_tf": 0.0, "c_tr": 0.0}, PAPER_NOTES),
}

PRELOADS = sp.symbols("F_sf F_sr F_tf F_tr")


def motorcycle_graph(name="motorcycle"):
    """The linear graph of the paper's Figure 2 (see the module docstring).

    Other models extend it (``name`` names the graph), e.g. the rider model adds a seat.
    """
    p = {k: sp.Symbol(k) for k in SCHEMA}
    g = sp.Symbol("g")
    F_sf, F_sr, F_tf, F_tr = PRELOADS
    graph = LinearGraph("Q", nodes=["E", "D", "A", "B", "C", "Pf", "Pr"], name=name)
    graph.add(MotionDriver("N1", "Q", "Pf", input="road_front"))
    graph.add(MotionDriver("N2", "Q", "Pr", input="road_rear"))
    graph.add(Body("M3", "Q", "E", m=p["m_s"], I=p["I_y"], coordinate="z_s", angle="theta"))
    graph.add(Mass("M1", "Q", "B", m=p["m_uf"], coordinate="z_uf"))
    graph.add(Mass("M2", "Q", "C", m=p["m_ur"], coordinate="z_ur"))
    graph.add(RigidArm("T12", "E", "D", body="M3", r0=(p["a"], 0)))
    graph.add(RigidArm("T11", "E", "A", body="M3", r0=(-p["b"], 0)))
    graph.add(SpringDamper("K4", "B", "D", k=p["k_sf"], c=p["c_sf"], preload=F_sf))
    graph.add(SpringDamper("K3", "C", "A", k=p["k_sr"], c=p["c_sr"], preload=F_sr))
    graph.add(Tire("K1", "Pf", "B", k=p["k_tf"], c=p["c_tf"], preload=F_tf))
    graph.add(Tire("K2", "Pr", "C", k=p["k_tr"], c=p["c_tr"], preload=F_tr))
    graph.add(ForceDriver("Fp", "Q", "E", value=-p["m_s"] * g))
    graph.add(ForceDriver("Wf", "Q", "B", value=-p["m_uf"] * g))
    graph.add(ForceDriver("Wr", "Q", "C", value=-p["m_ur"] * g))
    graph.add(ForceDriver("Uf", "B", "D", input="force_front"))
    graph.add(ForceDriver("Ur", "C", "A", input="force_rear"))
    return graph


#: The motorcycle's outputs: (name, where in the equations, key, unit, meaning).
OUTPUTS = (
    ("z_s", "signal", "z_s", "m", "body vertical displacement at the centre of mass"),
    ("theta", "signal", "theta", "rad", "body pitch angle, positive nose-up"),
    ("z_uf", "signal", "z_uf", "m", "front unsprung mass displacement"),
    ("z_ur", "signal", "z_ur", "m", "rear unsprung mass displacement"),
    ("z_front", "height", "D", "m", "body displacement above the front axle"),
    ("z_rear", "height", "A", "m", "body displacement above the rear axle"),
    ("acc_s", "signal", "z_s_ddot", "m/s^2", "body vertical acceleration at the centre of mass"),
    ("acc_theta", "signal", "theta_ddot", "rad/s^2", "body pitch acceleration"),
    ("travel_front", "across", "K4", "m",
     "front suspension deflection z_s + a theta - z_uf (extension positive)"),
    ("travel_rear", "across", "K3", "m",
     "rear suspension deflection z_s - b theta - z_ur (extension positive)"),
    ("susp_force_front", "through", "K4", "N",
     "dynamic front suspension force, positive in compression (pushing apart)"),
    ("susp_force_rear", "through", "K3", "N",
     "dynamic rear suspension force, positive in compression (pushing apart)"),
    ("tire_force_front", "through", "K1", "N",
     "dynamic front tyre load, positive adding to the static load"),
    ("tire_force_rear", "through", "K2", "N",
     "dynamic rear tyre load, positive adding to the static load"),
)


def motorcycle_outputs(model):
    """The motorcycle's named outputs of a model built on :func:`motorcycle_graph`."""
    return output_table(model, OUTPUTS)


def build():
    """Build the motorcycle model (formulated once; use :func:`motovert.models.get_model`)."""
    return VehicleModel(
        "motorcycle", motorcycle_graph(), list(PRELOADS), SCHEMA, SETS, "sport",
        ["z_s", "theta", "z_uf", "z_ur"], motorcycle_outputs,
        wheelbase=sp.Symbol("a") + sp.Symbol("b"), sketch=__doc__,
        layout={"E": (0, 3), "D": (2, 3), "A": (-2, 3), "B": (2, 1.5), "C": (-2, 1.5),
                "Pf": (2, 0), "Pr": (-2, 0), "Q": (0, -1)})
