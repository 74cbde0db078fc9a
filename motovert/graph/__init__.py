"""The linear-graph engine: elements, topology, formulation, linearisation.

Pure sympy and numpy: importing it never imports python-control or matplotlib.
"""

from motovert.graph.elements import (
    ELEMENT_TYPES,
    Body,
    Damper,
    Element,
    ForceDriver,
    Mass,
    MotionDriver,
    RigidArm,
    Spring,
    SpringDamper,
    Tire,
)
from motovert.graph.formulation import EquationsOfMotion, Signals, formulate
from motovert.graph.linear import (
    LinearModel,
    NumericModel,
    lambdify_array,
    numeric_function,
    state_matrix,
)
from motovert.graph.planar_elements import (
    PLANAR_ELEMENT_TYPES,
    FloatingJoint,
    LineDamper,
    LineForce,
    LineSpring,
    LineSpringDamper,
    PlanarArm,
    PlanarBody,
    PlanarForceDriver,
    PlanarMass,
    PlanarMotionDriver,
    PlanarTire,
    PrismaticJoint,
    RevoluteJoint,
    RotationalSpringDamper,
)
from motovert.graph.planar_graph import PlanarGraph
from motovert.graph.statics import solve_preloads
from motovert.graph.topology import LinearGraph, Tree

__all__ = [
    "ELEMENT_TYPES", "Body", "Damper", "Element", "ForceDriver", "Mass", "MotionDriver",
    "RigidArm", "Spring", "SpringDamper", "Tire", "EquationsOfMotion", "Signals", "formulate",
    "LinearModel", "NumericModel", "lambdify_array", "numeric_function", "state_matrix",
    "solve_preloads",
    "LinearGraph", "Tree",
    "PLANAR_ELEMENT_TYPES", "FloatingJoint", "LineDamper", "LineForce", "LineSpring",
    "LineSpringDamper", "PlanarArm", "PlanarBody", "PlanarForceDriver", "PlanarMass",
    "PlanarMotionDriver", "PlanarTire", "PrismaticJoint", "RevoluteJoint",
    "RotationalSpringDamper", "PlanarGraph",
]
