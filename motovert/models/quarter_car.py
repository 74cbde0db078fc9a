"""The quarter car (2 DOF): a sprung mass on a suspension over an unsprung mass on a tyre.

::

     Q --W_s--> S  sprung mass M_s (m_s), coordinate z_s
                ^
                | K_s suspension (k_s, c_s)      U_a actuator (force)
                |
     Q --W_u--> U  unsprung mass M_u (m_u), coordinate z_u
                ^
                | K_t tyre (k_t, c_t)
                |
     Q --N----> P  road, motion driver (road)

The suspension and tyre are preloaded by the static loads, so q = [z_s, z_u] = 0 is
the static equilibrium.
"""

from functools import partial

import sympy as sp

from motovert.graph import ForceDriver, LinearGraph, Mass, MotionDriver, SpringDamper, Tire
from motovert.models.base import VehicleModel, output_table
from motovert.models.parameters import Schema, Spec

__all__ = ["SCHEMA", "SETS", "quarter_car_graph", "build"]

SCHEMA = Schema("quarter_car", {
    "m_s": Spec("sprung mass", "kg"),
    "m_u": Spec("unsprung mass", "kg"),
    "k_s": Spec("suspension stiffness", "N/m"),
    "c_s": Spec("suspension damping", "N s/m", "nonnegative"),
    "k_t": Spec("tyre stiffness", "N/m"),
    "c_t": Spec("tyre damping", "N s/m", "nonnegative", 0.0),
}, corners={"front": ("k_s", "c_s"), "rear": ("k_s", "c_s")})  # one suspension: either name

SETS = {
    "sport": ({"m_s": 118.0, "m_u": 22.0, "k_s": 24000.0, "c_s": 1800.0, "k_t": 190000.0,
               "c_t": 0.0},
              "The rear corner of the motorcycle 'sport' set: the sprung mass share over the\n"
              "rear axle m_s a/(a+b) = 230 x 0.68/1.40 ~ 112 kg (118 kg with the rider's\n"
              "rearward position), rear unsprung mass, wheel rate and tyre."),
    "mathworks": ({"m_s": 300.0, "m_u": 60.0, "k_s": 16000.0, "c_s": 1000.0, "k_t": 190000.0,
                   "c_t": 0.0},
                  "The quarter car of MathWorks' 'Robust Control of an Active Suspension'\n"
                  "example (m_b 300, m_w 60, b_s 1000, k_s 16000, k_t 190000)."),
}

PRELOADS = sp.symbols("F_s F_t")


def quarter_car_graph():
    """The quarter car's linear graph (see the module docstring)."""
    p = {k: sp.Symbol(k) for k in SCHEMA}
    g = sp.Symbol("g")
    F_s, F_t = PRELOADS
    graph = LinearGraph("Q", nodes=["S", "U", "P"], name="quarter_car")
    graph.add(MotionDriver("N", "Q", "P", input="road"))
    graph.add(Mass("M_s", "Q", "S", m=p["m_s"], coordinate="z_s"))
    graph.add(Mass("M_u", "Q", "U", m=p["m_u"], coordinate="z_u"))
    graph.add(SpringDamper("K_s", "U", "S", k=p["k_s"], c=p["c_s"], preload=F_s))
    graph.add(Tire("K_t", "P", "U", k=p["k_t"], c=p["c_t"], preload=F_t))
    graph.add(ForceDriver("W_s", "Q", "S", value=-p["m_s"] * g))
    graph.add(ForceDriver("W_u", "Q", "U", value=-p["m_u"] * g))
    graph.add(ForceDriver("U_a", "U", "S", input="force"))
    return graph


#: (name, where in the equations, key, unit, meaning) of each output.
_OUTPUTS = (
    ("z_s", "signal", "z_s", "m", "sprung mass displacement"),
    ("z_u", "signal", "z_u", "m", "unsprung mass displacement"),
    ("acc_s", "signal", "z_s_ddot", "m/s^2", "sprung mass acceleration"),
    ("travel", "across", "K_s", "m", "suspension deflection z_s - z_u"),
    ("susp_force", "through", "K_s", "N", "dynamic suspension force, positive in compression"),
    ("tire_force", "through", "K_t", "N", "dynamic tyre load"),
)


def build():
    """Build the quarter-car model."""
    return VehicleModel("quarter_car", quarter_car_graph(), list(PRELOADS), SCHEMA, SETS,
                        "sport", ["z_s", "z_u"], partial(output_table, rows=_OUTPUTS),
                        sketch=__doc__,
        layout={"S": (0, 3), "U": (0, 1.5), "P": (0, 0), "Q": (-1.5, 0.5)})
