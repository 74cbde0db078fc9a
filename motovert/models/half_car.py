"""The 2-DOF bounce-pitch half car: a rigid body on two spring-dampers straight to the road.

::

     Q --Fp--> E  body M (m_s, I_y), coordinates z_s, theta
       T_r (-b, 0)  <==  E  ==>  T_f (a, 0)
     A rear mount                D front mount
     ^                           ^
     | K_r (k_r, c_r)   U_r      | K_f (k_f, c_f)   U_f
     |                           |
     Pr <-- N_r (road_rear) -- Q  --> N_f (road_front) --> Pf

``k_f``, ``k_r`` are the ride rates (suspension and tyre in series); the unsprung
masses are neglected.  Preloaded so that q = [z_s, theta] = 0 is the equilibrium.
"""

from functools import partial

import sympy as sp

from motovert.graph import Body, ForceDriver, LinearGraph, MotionDriver, RigidArm, SpringDamper
from motovert.models.base import VehicleModel, output_table
from motovert.models.parameters import Schema, Spec

__all__ = ["SCHEMA", "SETS", "half_car_graph", "build"]

SCHEMA = Schema("half_car", {
    "m_s": Spec("sprung mass", "kg"),
    "I_y": Spec("pitch inertia of the sprung mass", "kg m^2"),
    "a": Spec("distance from the centre of mass to the front axle", "m"),
    "b": Spec("distance from the centre of mass to the rear axle", "m"),
    "k_f": Spec("front ride rate", "N/m"),
    "k_r": Spec("rear ride rate", "N/m"),
    "c_f": Spec("front damping", "N s/m", "nonnegative"),
    "c_r": Spec("rear damping", "N s/m", "nonnegative"),
}, corners={"front": ("k_f", "c_f"), "rear": ("k_r", "c_r")})

SETS = {
    "sport": ({"m_s": 230.0, "I_y": 55.0, "a": 0.68, "b": 0.72, "k_f": 17778.0,
               "k_r": 21308.0, "c_f": 1400.0, "c_r": 1800.0},
              "The motorcycle 'sport' set reduced to ride rates: k_f = k_sf k_tf/(k_sf + k_tf)\n"
              "= 20000 x 160000/180000, k_r = 24000 x 190000/214000 (rounded to 1 N/m)."),
}

PRELOADS = sp.symbols("F_f F_r")


def half_car_graph():
    """The bounce-pitch half car's linear graph (see the module docstring)."""
    p = {k: sp.Symbol(k) for k in SCHEMA}
    g = sp.Symbol("g")
    F_f, F_r = PRELOADS
    graph = LinearGraph("Q", nodes=["E", "D", "A", "Pf", "Pr"], name="half_car")
    graph.add(MotionDriver("N_f", "Q", "Pf", input="road_front"))
    graph.add(MotionDriver("N_r", "Q", "Pr", input="road_rear"))
    graph.add(Body("M", "Q", "E", m=p["m_s"], I=p["I_y"], coordinate="z_s", angle="theta"))
    graph.add(RigidArm("T_f", "E", "D", body="M", r0=(p["a"], 0)))
    graph.add(RigidArm("T_r", "E", "A", body="M", r0=(-p["b"], 0)))
    graph.add(SpringDamper("K_f", "Pf", "D", k=p["k_f"], c=p["c_f"], preload=F_f))
    graph.add(SpringDamper("K_r", "Pr", "A", k=p["k_r"], c=p["c_r"], preload=F_r))
    graph.add(ForceDriver("Fp", "Q", "E", value=-p["m_s"] * g))
    graph.add(ForceDriver("U_f", "Pf", "D", input="force_front"))
    graph.add(ForceDriver("U_r", "Pr", "A", input="force_rear"))
    return graph


#: (name, where in the equations, key, unit, meaning) of each output.
_OUTPUTS = (
    ("z_s", "signal", "z_s", "m", "body vertical displacement at the centre of mass"),
    ("theta", "signal", "theta", "rad", "body pitch angle, positive nose-up"),
    ("z_front", "height", "D", "m", "body displacement above the front axle"),
    ("z_rear", "height", "A", "m", "body displacement above the rear axle"),
    ("acc_s", "signal", "z_s_ddot", "m/s^2", "body vertical acceleration"),
    ("acc_theta", "signal", "theta_ddot", "rad/s^2", "body pitch acceleration"),
    ("travel_front", "across", "K_f", "m", "front deflection (extension positive)"),
    ("travel_rear", "across", "K_r", "m", "rear deflection (extension positive)"),
    ("susp_force_front", "through", "K_f", "N", "dynamic front force (compression +)"),
    ("susp_force_rear", "through", "K_r", "N", "dynamic rear force (compression +)"),
)


def build():
    """Build the bounce-pitch half-car model."""
    return VehicleModel("half_car", half_car_graph(), list(PRELOADS), SCHEMA, SETS, "sport",
                        ["z_s", "theta"], partial(output_table, rows=_OUTPUTS),
                        wheelbase=sp.Symbol("a") + sp.Symbol("b"), sketch=__doc__,
        layout={"E": (0, 2), "D": (2, 2), "A": (-2, 2), "Pf": (2, 0), "Pr": (-2, 0), "Q": (0, -1)})
