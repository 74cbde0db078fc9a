"""A hostile-input corpus for the Python API: no code runs, no library internals escape.

Every case is one line: the call, the motovert exception it must raise and a fragment of
the message (issue 10).  The injection strings are fed to the expression parser
directly, through ``LinearGraph.from_dict`` and ``from_file``, and through a parameter
TOML file; a sentinel file that each of them would create if it ran is checked after
every test.
"""

import json
import math
import os
import re
import stat
import tempfile
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from motovert._files import read_text_file, write_text_file
from motovert.active import compare, lqr_design
from motovert.errors import GraphError, InputError, MotovertError, ParameterError
from motovert.frequency import frequency_response
from motovert.graph import LinearGraph, formulate, solve_preloads
from motovert.graph.expressions import MAX_DEPTH, MAX_LENGTH, parse_expression
from motovert.lti import state_space, symbolic_transfer_function
from motovert.modal import modal_analysis
from motovert.models import ParameterSet, get_model
from motovert.models.conditioning import MAX_RATE_SPREAD, check_well_posed, rate_spread
from motovert.profiles import Samples
from motovert.ride import ride_response

S = sp.Symbol
#: Created by every injection string below if it ever ran as Python.  Named by the user,
#: not the process, so that the test ids (which contain it) are the same in every
#: pytest-xdist worker.
SENTINEL = Path(tempfile.gettempdir()) / f"motovert-pwned-{os.getuid()}"
TOUCH = f"__import__('pathlib').Path('{SENTINEL}').touch()"


@pytest.fixture(autouse=True)
def _nothing_ran():
    SENTINEL.unlink(missing_ok=True)
    yield
    assert not SENTINEL.exists(), "an injection string ran as Python code"


# --------------------------------------------------------------------------------------------
# The injection corpus: (text, fragment of the parser's reason)
# --------------------------------------------------------------------------------------------
INJECTIONS = [
    (TOUCH, r"calling attribute access \(\.touch\)"),
    (f"__import__('os').system('touch {SENTINEL}')", r"calling attribute access \(\.system\)"),
    ("__import__('os')", "the function '__import__' is not allowed"),
    ("().__class__.__bases__[0].__subclasses__()", "calling attribute access"),
    ("().__class__", r"attribute access \(\.__class__\)"),
    ("lambda: 1", "it uses lambda"),
    ("(lambda: 1)()", "calling lambda"),
    ("[x for x in ()]", "it uses comprehensions"),
    ("{x for x in ()}", "it uses comprehensions"),
    ("(x for x in ())", "it uses comprehensions"),
    ("9**9**9", r"the power 9\*\*387420489 is beyond the range of a float"),
    ("10**10**10", r"the power 10\*\*10000000000 is beyond the range of a float"),
    ("2**1024", "beyond the range of a float"),
    ("(10**200)**2", "beyond the range of a float"),
    ("x**2000", r"the exponent 2000 of a symbolic base is too large"),
    ("(a + b + c + d)**1000", r"\(\|exponent\| <= 8\)"),
    ("a.b", r"attribute access \(\.b\)"),
    ('"abc"', "it uses strings"),
    ("'abc'", "it uses strings"),
    ("b'abc'", "it uses strings"),
    ("f'{1}'", "it uses strings"),
    ("f(1)", "the function 'f' is not allowed"),
    ("exec('1')", "the function 'exec' is not allowed"),
    ("eval", "the name 'eval' is a Python built-in"),
    ("open", "the name 'open' is a Python built-in"),
    ("eval('1')", "the function 'eval' is not allowed"),
    ("getattr(x, 'y')", "the function 'getattr' is not allowed"),
    ("x[0]", r"subscripts \(\[\.\.\.\]\)"),
    ("[1, 2]", "lists, tuples, sets and dicts"),
    ("{'a': 1}", "lists, tuples, sets and dicts"),
    ("1 if x else 2", "conditional expressions"),
    ("x < 1", "comparisons and boolean operators"),
    ("x and y", "comparisons and boolean operators"),
    ("not x", "the operator not is not allowed"),
    ("x ^ 2", r"the operator \^ \(use \*\* for powers\)"),
    ("x // 2", "the operator // is not allowed"),
    ("x % 2", "the operator % is not allowed"),
    ("~x", "the operator ~ is not allowed"),
    ("(y := 1)", "NamedExpr expressions"),
    ("sqrt(x=1)", "keyword arguments are not allowed"),
    ("sqrt(*x)", "starred arguments"),
    ("sqrt(1, 2)", r"sqrt takes 1 argument\(s\), got 2"),
    ("sqrt", "the function sqrt is used without arguments"),
    ("_x", "is not a parameter name"),
    ("1j", "complex values"),
    ("True", "bool values"),
    ("None", "NoneType values"),
    ("1e999", "beyond the range of a float"),
    ("9" * 400, "beyond the range of a float"),
    ("x = 1", "is not a valid expression"),
    ("import os", "is not a valid expression"),
    ("1; 2", "is not a valid expression"),
    ("x" * (MAX_LENGTH + 1), f"longer than {MAX_LENGTH} characters"),
    ("(" * 300 + "1" + ")" * 300, "is not a valid expression"),
    ("sqrt(" * (MAX_DEPTH + 5) + "x" + ")" * (MAX_DEPTH + 5), f"nested more than {MAX_DEPTH}"),
    ("-" * 200 + "1", f"nested more than {MAX_DEPTH}"),
    ("", "the expression is empty"),
    ("   ", "the expression is empty"),
    ("1/0", "must be a finite real number"),
    ("log(0)", "must be a finite real number"),
    ("sqrt(-1)", "must be a finite real number"),
    ("0**-1", "zero is raised to a negative power"),
]
TEXTS = [text for text, _ in INJECTIONS]


@pytest.mark.parametrize(("text", "reason"), INJECTIONS,
                         ids=[f"{i}:{t[:20]}" for i, (t, _) in enumerate(INJECTIONS)])
def test_parser_refuses(text, reason):
    with pytest.raises(ParameterError, match=r"^stiffness k of 'K'.*" + reason):
        parse_expression(text, where="stiffness k of 'K'")


def single_mass_spec(m=1.0, **edge):
    """The smallest valid graph mapping, the mass given by ``m`` (a number or a string)."""
    return {"ground": "Q", "nodes": ["P", "A"], "edges": [
        {"name": "N", "type": "motion_driver", "tail": "Q", "head": "P", "input": "r"},
        {"name": "K", "type": "spring_damper", "tail": "P", "head": "A", "k": 1e4, "c": 10.0},
        {"name": "M", "type": "mass", "tail": "Q", "head": "A", "m": m, **edge}]}


@pytest.mark.parametrize("text", TEXTS, ids=[f"{i}" for i in range(len(TEXTS))])
def test_graph_dict_refuses(text):
    with pytest.raises(ParameterError, match=r"^mass of 'M' m \[kg\]|^mass of 'M' m must be"):
        LinearGraph.from_dict(single_mass_spec(m=text))


@pytest.mark.parametrize("text", [TOUCH, "().__class__.__bases__[0].__subclasses__()",
                                  "lambda: 1", "9**9**9", "a.b", "exec('1')"])
def test_graph_file_refuses(tmp_path, text):
    path = tmp_path / "graph.json"
    path.write_text(json.dumps(single_mass_spec(m=text)), encoding="utf-8")
    with pytest.raises(ParameterError, match=r"^mass of 'M' m"):
        LinearGraph.from_file(path)


@pytest.mark.parametrize("text", [TOUCH, "__import__('os').system('true')", "lambda: 1",
                                  "9**9**9", "[x for x in ()]", "a.b", "exec('1')", "1e4"])
def test_parameter_file_refuses_strings(tmp_path, text):
    """Parameter files hold numbers, never expressions: every string is refused unread."""
    path = tmp_path / "p.toml"
    path.write_text(f"model = 'quarter_car'\nk_s = {json.dumps(text)}\n", encoding="utf-8")
    with pytest.raises(ParameterError, match=r"suspension stiffness k_s must be a real number "
                                             r"\[N/m\], got [\"']"):
        get_model("quarter_car").params(str(path))


def test_sympify_would_have_run_the_corpus(tmp_path):
    """The danger is real: sympy.sympify runs this text (so the tests above test something)."""
    target = tmp_path / "ran"
    sp.sympify(f"__import__('pathlib').Path('{target}').touch()")
    assert target.exists()


# --------------------------------------------------------------------------------------------
# The accepted grammar, against sympy objects built by hand
# --------------------------------------------------------------------------------------------
GRAMMAR = [
    ("m_s*g + 2*sqrt(k)", S("m_s") * S("g") + 2 * sp.sqrt(S("k"))),
    ("-m_s*g", -S("m_s") * S("g")),
    ("+x", S("x")),
    ("1.5e4", sp.Float(15000.0)),
    ("2.5E-3*k", sp.Float(0.0025) * S("k")),
    ("1/3", sp.Rational(1, 3)),
    ("k*(L0 - L)", S("k") * (S("L0") - S("L"))),
    ("a**2*k_sf + b**2*k_sr", S("a") ** 2 * S("k_sf") + S("b") ** 2 * S("k_sr")),
    ("x**-1", 1 / S("x")),
    ("(a + b)**8", (S("a") + S("b")) ** 8),
    ("2**-3**2", sp.Rational(1, 2**9)),
    ("a*cos(alpha) - b*sin(alpha)", S("a") * sp.cos(S("alpha")) - S("b") * sp.sin(S("alpha"))),
    ("tan(t) + asin(t) + acos(t) + atan(t)", sp.tan(S("t")) + sp.asin(S("t")) + sp.acos(S("t"))
     + sp.atan(S("t"))),
    ("atan2(y, x)", sp.atan2(S("y"), S("x"))),
    ("exp(-c/m) * log(k)", sp.exp(-S("c") / S("m")) * sp.log(S("k"))),
    ("abs(x)", sp.Abs(S("x"))),
    ("2*pi*f", 2 * sp.pi * S("f")),
    ("I + E", S("I") + S("E")),  # plain parameter names, not sympy's i and e
    ("10**308", sp.Integer(10) ** 308),
    (" ( k ) ", S("k")),
]


@pytest.mark.parametrize(("text", "expected"), GRAMMAR, ids=[t for t, _ in GRAMMAR])
def test_parser_accepts(text, expected):
    got = parse_expression(text)
    # Exact comparison: both sides are built from the same sympy constructors.
    assert sp.expand(got - expected) == 0
    assert got.free_symbols == expected.free_symbols


def test_parser_symbols_restrict_the_names():
    k = S("k", positive=True)
    assert parse_expression("2*k", symbols={"k": k}) == 2 * k
    with pytest.raises(ParameterError, match="the name 'm' is unknown; valid names: k"):
        parse_expression("k*m", symbols={"k": k})


def test_graph_with_expressions_matches_the_one_built_in_python():
    """from_dict with expression strings gives the same equations as sympy symbols."""
    spec = single_mass_spec(m="m")
    spec["edges"][1].update(k="k_s", c="2*zeta*sqrt(k_s*m)")
    eom = formulate(LinearGraph.from_dict(spec))
    m, k, zeta, z = S("m"), S("k_s"), S("zeta"), S("z_A")
    residual = eom.residuals[0].subs({S("z_A_dot"): 0, S("r"): 0, S("r_dot"): 0,
                                      S("z_A_ddot"): 0})
    assert sp.expand(residual - k * z) == 0
    assert sp.expand(eom.linearize().C[0, 0] - 2 * zeta * sp.sqrt(k * m)) == 0


# --------------------------------------------------------------------------------------------
# Hostile API calls: (call, exception, message fragment)
# --------------------------------------------------------------------------------------------
Q = "quarter_car"


def qset(**changes):
    return get_model(Q).params("sport").replace(**changes)


def edges(*items):
    return {"ground": "Q", "nodes": ["P", "A"], "edges": list(items)}


MASS = {"name": "M", "type": "mass", "tail": "Q", "head": "A", "m": 1.0}
API = [
    # -- LinearGraph.from_dict: structure
    (lambda: LinearGraph.from_dict([]), GraphError, "a graph spec must be a mapping"),
    (lambda: LinearGraph.from_dict("oops"), GraphError, "got str"),
    (lambda: LinearGraph.from_dict(None), GraphError, "got NoneType"),
    (lambda: LinearGraph.from_dict({"ground": "Q", "edges": "oops"}), GraphError,
     "graph key 'edges' must be a list of edge tables, got str 'oops'"),
    (lambda: LinearGraph.from_dict({"ground": "Q", "edges": {"a": 1}}), GraphError,
     "must be a list of edge tables, got dict"),
    (lambda: LinearGraph.from_dict({"ground": "Q", "edges": [5]}), GraphError,
     r"edge #1 must be a mapping \(a TOML or JSON table\), got int 5"),
    (lambda: LinearGraph.from_dict({"ground": "Q", "edges": ["M"]}), GraphError,
     "edge #1 must be a mapping"),
    (lambda: LinearGraph.from_dict({"ground": "Q", "nodes": "PA"}), GraphError,
     "graph key 'nodes' must be a list of node names, got str"),
    (lambda: LinearGraph.from_dict({"ground": "Q", "nodes": [1]}), GraphError,
     "a node needs a non-empty name, got 1"),
    (lambda: LinearGraph.from_dict({"ground": 5}), GraphError,
     "the ground node must be a non-empty name, got 5"),
    (lambda: LinearGraph.from_dict({"ground": "Q", "name": 5}), GraphError,
     "the graph's name must be a string"),
    (lambda: LinearGraph.from_dict({"ground": "Q", "layout": 1}), GraphError,
     "unknown graph key.* 'layout'; valid: name, ground, nodes, edges"),
    (lambda: LinearGraph.from_dict({1: 2}), GraphError, "unknown graph key"),
    (lambda: LinearGraph.from_dict(edges({**MASS, "name": 5})), GraphError,
     "an element needs a non-empty name, got 5"),
    (lambda: LinearGraph.from_dict(edges({**MASS, "name": None})), GraphError,
     "an element needs a non-empty name, got None"),
    (lambda: LinearGraph.from_dict(edges({**MASS, "tail": [1]})), GraphError,
     "tail node must be a non-empty string"),
    (lambda: LinearGraph.from_dict(edges({**MASS, "type": ["mass"]})), GraphError,
     r"unknown element type \['mass'\]"),
    (lambda: LinearGraph.from_dict(edges({**MASS, "type": None})), GraphError,
     "unknown element type None"),
    (lambda: LinearGraph.from_dict(edges({**MASS, "colour": "red"})), GraphError,
     "edge 'M' of type 'mass': unknown key.* 'colour'; valid: type, name, tail, head, m"),
    (lambda: LinearGraph.from_dict(edges({"type": "mass"})), GraphError,
     "missing key.* 'name', 'tail', 'head'"),
    (lambda: LinearGraph.from_dict(edges({**MASS, "m": [1]})), ParameterError,
     r"mass of 'M' m must be a number or a sympy expression \[kg\], got \[1\]"),
    (lambda: LinearGraph.from_dict(edges({**MASS, "m": {"a": 1}})), ParameterError,
     "must be a number or a sympy expression"),
    (lambda: LinearGraph.from_dict(edges({**MASS, "m": True})), ParameterError,
     "got True"),
    (lambda: LinearGraph.from_dict(edges({**MASS, "m": None})), ParameterError, "got None"),
    (lambda: LinearGraph.from_dict(edges({**MASS, "m": float("nan")})), ParameterError,
     "must be a finite real number"),
    (lambda: LinearGraph.from_dict(edges({**MASS, "m": 1e400})), ParameterError,
     "must be a finite real number"),
    (lambda: LinearGraph.from_dict(edges({**MASS, "m": -1.0})), ParameterError,
     r"must be > 0 \[kg\], got -1.0"),
    (lambda: LinearGraph.from_dict(edges({**MASS, "m": 1 + 2j})), ParameterError,
     "must be a finite real number"),
    (lambda: LinearGraph.from_dict(edges({**MASS, "m": 10**400})), ParameterError,
     r"mass of 'M' m must be a finite real number \[kg\], got 1000"),
    (lambda: LinearGraph.from_dict(edges({**MASS, "coordinate": 5})), GraphError,
     "coordinate must be a name, got 5"),
    (lambda: LinearGraph.from_dict(edges({"name": "B", "type": "body", "tail": "Q",
                                          "head": "A", "m": 1, "I": 1, "angle": 4})),
     GraphError, "angle must be a name, got 4"),
    (lambda: LinearGraph.from_dict(edges({"name": "T", "type": "rigid_arm", "tail": "Q",
                                          "head": "A", "body": "B", "r0": 5})),
     GraphError, r"r0 must be \(x0, z0\) \[m\], got 5"),
    (lambda: LinearGraph.from_dict(edges({"name": "T", "type": "rigid_arm", "tail": "Q",
                                          "head": "A", "body": "B", "r0": ["a.b", 0]})),
     ParameterError, r"rigid arm 'T' r0\[0\] \[m\]: 'a.b' is not allowed"),
    (lambda: LinearGraph.from_dict(edges({"name": "F", "type": "force_driver", "tail": "Q",
                                          "head": "A", "input": 5})),
     GraphError, "input must be a name, got 5"),
    # -- solve_preloads
    (lambda: solve_preloads(formulate(LinearGraph.from_dict(single_mass_spec())), None),
     GraphError, "preloads must be an iterable of sympy symbols"),
    (lambda: solve_preloads(formulate(LinearGraph.from_dict(single_mass_spec())), ["F"]),
     GraphError, "preloads must be sympy symbols"),
    (lambda: solve_preloads(formulate(LinearGraph.from_dict(single_mass_spec())),
                            [S("F"), S("F")]), GraphError, "preload symbol.* F given twice"),
    (lambda: solve_preloads(formulate(LinearGraph.from_dict(
        {**single_mass_spec(), "edges": [*single_mass_spec()["edges"][:1],
                                         {**single_mass_spec()["edges"][1], "preload": "F**2"},
                                         single_mass_spec()["edges"][2],
                                         {"name": "W", "type": "force_driver", "tail": "Q",
                                          "head": "A", "value": "-9.81"}]})), [S("F")]),
     GraphError, "the static equations are not linear in the preloads F"),
    # -- ParameterSet and models
    (lambda: ParameterSet(get_model(Q).schema, [1, 2]), ParameterError,
     "quarter_car parameter values must be a mapping"),
    (lambda: ParameterSet(get_model(Q).schema, None), ParameterError, "got NoneType"),
    (lambda: ParameterSet(get_model(Q).schema, {1: 2, "m_s": 1}), ParameterError,
     "unknown quarter_car parameter.*: 1"),
    (lambda: ParameterSet({}, {}), ParameterError, "a parameter set needs a Schema"),
    (lambda: qset(k_s="1e4"), ParameterError, r"k_s must be a real number \[N/m\], got '1e4'"),
    (lambda: qset(k_s=None), ParameterError, "must be a real number"),
    (lambda: qset(k_s=[1.0]), ParameterError, "must be a real number"),
    (lambda: qset(k_s=True), ParameterError, "got True"),
    (lambda: qset(k_s=1j), ParameterError, "got 1j"),
    (lambda: qset(k_s=float("nan")), ParameterError, r"must be finite \[N/m\], got nan"),
    (lambda: qset(k_s=float("inf")), ParameterError, "must be finite"),
    (lambda: qset(k_s=0.0), ParameterError, r"must be > 0 \[N/m\], got 0.0"),
    (lambda: qset(c_s=-1.0), ParameterError, r"must be >= 0 \[N s/m\]"),
    (lambda: qset(k_x=1.0), ParameterError, "unknown quarter_car parameter.*k_x"),
    (lambda: get_model(Q).params({"m_s": 1.0}), ParameterError, "missing quarter_car param"),
    (lambda: get_model(Q).numeric(k_s={}), ParameterError,
     r"suspension stiffness k_s must be a number or an array of numbers \[N/m\]"),
    (lambda: get_model(Q).numeric(k_s="1e4"), ParameterError, "must be a number or an array"),
    (lambda: get_model(Q).numeric(k_s=[1e4, -1.0]), ParameterError, "must be > 0"),
    (lambda: get_model(Q).numeric(k_x=1.0), ParameterError, "unknown quarter_car parameter"),
    (lambda: get_model(Q).linear.evaluate(5), ParameterError,
     "parameter values must be a mapping"),
    (lambda: get_model(Q).linear.evaluate({**qset().to_dict(), "g": 9.8, 1: 2}), ParameterError,
     "unknown parameter.*: 1"),
    (lambda: get_model(Q).linear.evaluate({**qset().to_dict(), "g": 9.8, "k_s": "1e4"}),
     ParameterError, "parameter k_s must be a number, got '1e4'"),
    (lambda: get_model(Q).linear.evaluate({**qset().to_dict(), "g": 9.8, "k_s": True}),
     ParameterError, "parameter k_s must be a number, got True"),
    (lambda: get_model([]), InputError, "unknown model"),
    (lambda: get_model(None), InputError, "unknown model"),
    (lambda: get_model(Q).params(5), ParameterError,
     "a quarter_car parameter set is a name, a .toml path, a mapping or a ParameterSet, got int"),
    (lambda: get_model(Q).params("x" * 5000), ParameterError, "unknown quarter_car parameter set"),
    (lambda: get_model(Q).params("a\x00b"), ParameterError, "unknown quarter_car parameter set"),
    (lambda: get_model(Q).params("x" * 5000 + ".toml"), ParameterError,
     "cannot read parameter file .*File name too long"),
    (lambda: symbolic_transfer_function(Q, output="z_s", input="road", s="s"), InputError,
     "the Laplace variable s must be a sympy Symbol, got str"),
    # -- state space, frequency response: names, grids
    (lambda: state_space(Q, outputs=1.0), InputError, "output names must be a name or a list"),
    (lambda: state_space(Q, outputs=[["acc_s"]]), InputError, "names must be strings"),
    (lambda: state_space(Q, outputs={"acc_s": 1}), InputError, "got dict"),
    (lambda: state_space(Q, inputs=True), InputError, "input names must be a name or a list"),
    (lambda: state_space(Q, inputs=[None]), InputError, "names must be strings, got NoneType"),
    (lambda: state_space(Q, outputs=["nope"]), InputError, "unknown quarter_car output"),
    (lambda: state_space(object()), InputError, "expected a VehicleModel, a model name"),
    (lambda: frequency_response(Q, outputs=0.0, freq_hz=[1.0]), InputError,
     "output names must be a name or a list"),
    (lambda: frequency_response(Q, freq_hz=[1e300]), InputError,
     "frequency grid freq_hz must be <= 1e.09 Hz"),
    (lambda: frequency_response(Q, omega=[1e300]), InputError, "frequency grid omega must be <="),
    (lambda: frequency_response(Q, freq_hz=[float("nan")]), InputError, "must be finite"),
    (lambda: frequency_response(Q, freq_hz="abc"), InputError, "must be numbers"),
    # -- ride
    (lambda: ride_response(Q, band_hz=(1e-300, 1e300)), InputError,
     r"ride frequency band \(1e-300, 1e\+300\) \[Hz\] leaves the range 1e-09 to 1e\+09 Hz"),
    (lambda: ride_response(Q, band_hz=(1.0, 1e10)), InputError, "leaves the range"),
    (lambda: ride_response(Q, freq_hz=[1e-20, 1.0]), InputError,
     "ride frequency grid freq_hz .* leaves the range"),
    (lambda: ride_response(Q, gd_n0=1e300), InputError,
     r"overflows double precision: Gd\(n0\) = 1e\+300 m\^3 .* makes the problem ill-posed"),
    (lambda: ride_response(Q, speed=None), InputError, "forward speeds V must be numbers .*None"),
    (lambda: ride_response(Q, waviness="2"), InputError, "road waviness w must be a real"),
    (lambda: ride_response(Q, outputs=3), InputError, "output names must be a name or a list"),
    # -- active
    (lambda: compare(Q, speed=None), InputError, r"forward speed V must be a real number"),
    (lambda: compare(Q, speed="20"), InputError, "forward speed V must be a real number"),
    (lambda: compare(Q, speed=[20.0]), InputError, "forward speed V must be a real number"),
    (lambda: compare(Q, speed=1j), InputError, "forward speed V must be a real number"),
    (lambda: compare(Q, speed=-1.0), InputError, r"forward speed V must be > 0 \[m/s\]"),
    (lambda: compare(Q, speed=1e-300), InputError,
     "forward speed V = 1e-300 m/s is too slow for the bump comparison"),
    (lambda: compare(Q, bump="abc"), InputError, r"bump must be None or \(height"),
    (lambda: compare(Q, bump=(0.05, -1.0, 0.0)), InputError, "bump length must be > 0"),
    (lambda: compare(Q, bump=(float("nan"), 1.0, 0.0)), InputError, "bump height must be fin"),
    (lambda: lqr_design(Q, qset(k_s=1e300)), ParameterError,
     "too extreme for double precision.*k_s = 1e\\+300"),
    # accepted by the rate rule (spread 1.5e5) but the Riccati solver loses its accuracy
    (lambda: lqr_design(Q, qset(k_t=1e15)), ParameterError,
     "the LQR design for quarter_car parameter set 'sport\\*' fails in double precision.*"
     "k_t = 1e\\+15"),
    # -- files
    (lambda: LinearGraph.from_file("graph.yaml"), InputError,
     "graph file 'graph.yaml' must end in .toml or .json"),
    (lambda: LinearGraph.from_file(5), InputError, "must end in .toml or .json"),
    (lambda: LinearGraph.from_file("/nonexistent/g.toml"), InputError,
     "cannot read graph file '/nonexistent/g.toml': No such file or directory"),
    (lambda: read_text_file(None, what="graph file", max_bytes=10), InputError,
     r"graph file must be a path \(str or os.PathLike\), got NoneType"),
    (lambda: read_text_file("a\x00b", what="graph file", max_bytes=10), InputError,
     "without NUL characters"),
    (lambda: get_model(Q).params("/nonexistent.toml"), ParameterError,
     "cannot read parameter file '/nonexistent.toml': No such file or directory"),
    (lambda: Samples.from_csv("/nonexistent.csv"), InputError,
     "cannot read road profile file '/nonexistent.csv'"),
    (lambda: get_model(Q).params("sport").save("/"), InputError,
     "cannot write parameter file '/': it is a directory, not a regular file"),
]


@pytest.mark.parametrize(("call", "error", "fragment"), API,
                         ids=[f"api{i}" for i in range(len(API))])
def test_api_refuses(call, error, fragment):
    with pytest.raises(error, match=fragment) as info:
        call()
    assert isinstance(info.value, MotovertError)


def test_corpus_is_large_enough():
    """Issue 10 asks for at least 90 API cases; count the one-line cases of this file."""
    assert len(INJECTIONS) * 2 + len(API) >= 90


# --------------------------------------------------------------------------------------------
# File caps: non-regular files, oversized files, bytes that are not UTF-8
# --------------------------------------------------------------------------------------------
READERS = {
    "parameter": (lambda p: get_model(Q).params(str(p)), ParameterError, "parameter file",
                  ".toml", 4 * 2**20),
    "graph": (LinearGraph.from_file, InputError, "graph file", ".toml", 4 * 2**20),
    "road": (Samples.from_csv, InputError, "road profile file", ".csv", 64 * 2**20),
}


@pytest.mark.parametrize("kind", list(READERS))
def test_dev_zero_is_refused_unread(tmp_path, kind):
    """/dev/zero never ends: reading it would eat all memory.  Reached through a link with
    the reader's suffix, and directly where no suffix is needed."""
    read, error, what, suffix, _ = READERS[kind]
    link = tmp_path / f"zero{suffix}"
    link.symlink_to("/dev/zero")
    with pytest.raises(error, match=f"cannot read {what} .*: it is a device, not a regular file"):
        read(link)
    if kind != "graph":
        with pytest.raises(error, match=f"cannot read {what} '/dev/zero': it is a device"):
            read("/dev/zero")


@pytest.mark.parametrize("kind", list(READERS))
def test_fifo_is_refused_without_blocking(tmp_path, kind):
    read, error, what, suffix, _ = READERS[kind]
    fifo = tmp_path / f"pipe{suffix}"
    os.mkfifo(fifo)
    # No writer ever opens the FIFO: a blocking open would hang until the test timeout.
    with pytest.raises(error, match=f"{what} .*: it is a FIFO"):
        read(fifo)


@pytest.mark.parametrize("kind", list(READERS))
def test_directory_is_refused(tmp_path, kind):
    read, error, what, suffix, _ = READERS[kind]
    folder = tmp_path / f"folder{suffix}"
    folder.mkdir()
    with pytest.raises(error, match=f"{what} .*(it is a directory|Is a directory)"):
        read(folder)


@pytest.mark.parametrize("kind", list(READERS))
def test_oversized_file_is_refused_before_reading(tmp_path, kind):
    read, error, what, suffix, cap = READERS[kind]
    big = tmp_path / f"big{suffix}"
    with open(big, "wb") as handle:  # a sparse file: cap + 1 bytes on disk cost nothing
        handle.truncate(cap + 1)
    with pytest.raises(error, match=f"it has {cap + 1} bytes, more than the limit of {cap} "
                                    f"bytes for a {what}"):
        read(big)


def test_file_at_the_cap_is_read(tmp_path):
    path = tmp_path / "exact.txt"
    path.write_bytes(b"a" * 100)
    assert read_text_file(path, what="file", max_bytes=100) == "a" * 100
    with pytest.raises(InputError, match="more than the limit of 99 bytes"):
        read_text_file(path, what="file", max_bytes=99)


@pytest.mark.parametrize("kind", list(READERS))
def test_random_bytes_are_not_utf8(tmp_path, kind):
    read, error, what, suffix, _ = READERS[kind]
    path = tmp_path / f"noise{suffix}"
    rng = np.random.default_rng(10)
    # 0xff never occurs in UTF-8, so the noise after a valid first line is always refused.
    path.write_bytes(b"# header\n" + b"\xff" + rng.bytes(4000))
    with pytest.raises(error, match=f"cannot read {what} .*: it is not UTF-8 text "
                                    r"\(byte 9, line 2: b'\\xff'\)"):
        read(path)


def test_utf8_byte_order_mark_is_accepted(tmp_path):
    path = tmp_path / "bom.toml"
    text = get_model(Q).params("sport").replace(k_s=25000.0).to_toml()
    path.write_bytes(("\ufeff" + text).encode())
    assert get_model(Q).params(str(path))["k_s"] == 25000.0


def test_graph_file_round_trip_toml_and_json(tmp_path):
    spec = single_mass_spec(m="m")
    (tmp_path / "g.json").write_text(json.dumps(spec), encoding="utf-8")
    lines = ['ground = "Q"', 'nodes = ["P", "A"]']
    for e in spec["edges"]:
        fields = ", ".join(f"{k} = {json.dumps(v)}" for k, v in e.items())
        lines.append(f"[[edges]]\n{fields.replace(', ', chr(10))}")
    (tmp_path / "g.toml").write_text("\n".join(lines) + "\n", encoding="utf-8")
    a = formulate(LinearGraph.from_file(tmp_path / "g.json"))
    b = formulate(LinearGraph.from_file(tmp_path / "g.toml"))
    assert a.coordinates == b.coordinates == ["z_A"]
    assert sp.expand(a.residuals[0] - b.residuals[0]) == 0
    assert S("m") in a.linearize().M.free_symbols


@pytest.mark.parametrize(("text", "fragment"), [
    ("[" * 100000, "is not valid JSON"),
    ('{"ground": ', "is not valid JSON"),
    ("[1, 2]", "a graph spec must be a mapping"),
])
def test_bad_json_graph_files(tmp_path, text, fragment):
    path = tmp_path / "g.json"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(MotovertError, match=fragment):
        LinearGraph.from_file(path)


def test_bad_toml_graph_file(tmp_path):
    path = tmp_path / "g.toml"
    path.write_text("ground = \n", encoding="utf-8")
    with pytest.raises(InputError, match=re.escape(f"graph file '{path}' is not valid TOML")):
        LinearGraph.from_file(path)


def test_deeply_nested_parameter_toml(tmp_path):
    path = tmp_path / "deep.toml"
    path.write_text("k_s = " + "[" * 100000 + "\n", encoding="utf-8")
    with pytest.raises(ParameterError, match="is not valid TOML"):
        get_model(Q).params(str(path))


# --------------------------------------------------------------------------------------------
# Atomic saves
# --------------------------------------------------------------------------------------------
def test_save_onto_a_folder_is_refused_and_leaves_nothing(tmp_path):
    folder = tmp_path / "sets"
    folder.mkdir()
    with pytest.raises(InputError, match=re.escape(f"cannot write parameter file '{folder}': "
                                                   "it is a directory")):
        get_model(Q).params("sport").save(folder)
    assert list(tmp_path.iterdir()) == [folder] and list(folder.iterdir()) == []


def test_save_into_a_missing_folder(tmp_path):
    target = tmp_path / "nowhere" / "p.toml"
    with pytest.raises(InputError, match="cannot write parameter file .*No such file"):
        get_model(Q).params("sport").save(target)
    assert list(tmp_path.iterdir()) == []


def test_failed_replace_keeps_the_old_file_and_no_temp(tmp_path, monkeypatch):
    target = tmp_path / "p.toml"
    target.write_text("old\n", encoding="utf-8")
    os.chmod(target, 0o640)

    def broken(src, dst):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(os, "replace", broken)
    with pytest.raises(InputError, match="cannot write parameter file .*Permission denied"):
        get_model(Q).params("sport").save(target)
    monkeypatch.undo()
    assert target.read_text(encoding="utf-8") == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["p.toml"]


def test_save_replaces_keeps_permissions_and_round_trips(tmp_path):
    target = tmp_path / "p.toml"
    target.write_text("old\n", encoding="utf-8")
    os.chmod(target, 0o640)
    pset = get_model(Q).params("sport").replace(k_s=31000.0)
    assert pset.save(target) == target
    assert stat.S_IMODE(os.stat(target).st_mode) == 0o640
    assert [p.name for p in tmp_path.iterdir()] == ["p.toml"]
    back = get_model(Q).params(str(target))
    assert back.to_dict() == pset.to_dict()


def test_unencodable_text_is_refused_and_leaves_nothing(tmp_path):
    with pytest.raises(InputError, match="not encodable as UTF-8"):
        write_text_file(tmp_path / "x.txt", "\ud800", what="file")
    assert list(tmp_path.iterdir()) == []


def test_awkward_set_names_survive_a_save(tmp_path):
    schema = get_model(Q).schema
    name = 'a "quoted"\\ name\nwith a newline\x7f and \u00e9'
    pset = ParameterSet(schema, get_model(Q).params("sport").to_dict(), name=name,
                        notes="line one\nline\x01two")
    back = ParameterSet.load(schema, pset.save(tmp_path / "odd.toml"))
    # a set read from a file is that file (issue 11); the name it was saved under survives
    # the round trip in its notes, quotes, newline and all
    assert back.name == "odd.toml" and back.to_dict() == pset.to_dict()
    assert f"(a copy of set {name!r})" in back.notes


# --------------------------------------------------------------------------------------------
# The rule for parameter sets too extreme for double precision (motovert.models.conditioning)
# --------------------------------------------------------------------------------------------
def test_rates_of_one_oscillator_in_closed_form():
    """m x'' + c x' + k x: an underdamped pair has |lambda| = sqrt(k/m) (the product of the
    roots is k/m); an overdamped one has the real roots (-c -+ sqrt(c^2 - 4 k m)) / (2 m)."""
    m, k = 2.0, 800.0
    lo, hi = rate_spread(np.array([[m]]), np.array([[4.0]]), np.array([[k]]))
    # rtol 1e-12: a 2x2 eigenproblem of O(1) condition is accurate to a few eps.
    assert lo == pytest.approx(math.sqrt(k / m), rel=1e-12)
    assert hi == pytest.approx(math.sqrt(k / m), rel=1e-12)
    c = 4000.0
    disc = math.sqrt(c**2 - 4 * k * m)
    slow, fast = (c - disc) / (2 * m), (c + disc) / (2 * m)
    lo, hi = rate_spread(np.array([[[m]], [[m]]]), np.array([[[c]], [[4.0]]]),
                         np.array([[[k]], [[k]]]))
    # the slow root suffers cancellation c - disc: rel 1e-9 covers eps * (fast/slow) ~ 1e-10
    assert lo[0] == pytest.approx(slow, rel=1e-9) and hi[0] == pytest.approx(fast, rel=1e-12)
    assert lo[1] == pytest.approx(math.sqrt(k / m), rel=1e-12)


def quarter_car_spread(m_s, m_u, k_s, k_t):
    """Closed form of the undamped quarter car: omega^2 solves
    m_s m_u w^4 - (k_s m_u + (k_s + k_t) m_s) w^2 + k_s k_t = 0; spread = w_hi / w_lo."""
    b = k_s * m_u + (k_s + k_t) * m_s
    disc = math.sqrt(b * b - 4 * m_s * m_u * k_s * k_t)
    w2_hi = (b + disc) / (2 * m_s * m_u)
    w2_lo = 2 * k_s * k_t / (b + disc)  # the small root without cancellation
    return math.sqrt(w2_hi / w2_lo)


@pytest.mark.parametrize("k_t", [1e14, 1e15, 4e15, 5e15, 1e16, 1e17])
def test_quarter_car_rule_matches_the_closed_form_spread(k_t):
    """Undamped quarter car: the check accepts exactly the sets whose closed-form spread of
    natural frequencies is <= 1e6 (the values straddle the threshold)."""
    values = {"m_s": 118.0, "m_u": 22.0, "k_s": 24000.0, "c_s": 0.0, "k_t": k_t, "c_t": 0.0}
    model = get_model(Q)
    expected = quarter_car_spread(values["m_s"], values["m_u"], values["k_s"], k_t)
    numeric = model.linear.evaluate({**values, "g": 9.80665})
    lo, hi = rate_spread(numeric.M, numeric.C, numeric.K)
    # rel 1e-6: the computed slow rate carries the eps * spread^2 error the rule bounds
    assert hi / lo == pytest.approx(expected, rel=1e-6)
    if expected <= MAX_RATE_SPREAD:
        model.numeric(values)
    else:
        with pytest.raises(ParameterError, match=r"rates \|lambda\| span .* more than the 1e\+06"
                                                 r".* k_t = "):
            model.numeric(values)


def test_accepted_extreme_set_keeps_four_digits():
    """The justification of 1e6: at a spread just under it the slowest natural frequency
    still agrees with the closed form to the eps * spread^2 = 2.2e-4 the module promises."""
    k_t = 4e15
    values = {"m_s": 118.0, "m_u": 22.0, "k_s": 24000.0, "c_s": 0.0, "k_t": k_t, "c_t": 0.0}
    spread = quarter_car_spread(118.0, 22.0, 24000.0, k_t)
    assert 9e5 < spread <= MAX_RATE_SPREAD
    modes = modal_analysis(Q, values).modes
    b = 24000.0 * 22.0 + (24000.0 + k_t) * 118.0
    w2_lo = 2 * 24000.0 * k_t / (b + math.sqrt(b * b - 4 * 118.0 * 22.0 * 24000.0 * k_t))
    f_lo = math.sqrt(w2_lo) / (2 * math.pi)
    assert modes[0].natural_frequency_hz == pytest.approx(f_lo, rel=2.2e-16 * spread**2)


@pytest.mark.parametrize(("key", "value", "first"), [
    ("k_sf", 1e300, "exceeds 1e\\+150"),
    ("c_sf", 1e300, "exceeds 1e\\+150"),
    ("m_uf", 1e-300, "rates \\|lambda\\| span"),
    ("k_tf", 1e-300, "rates \\|lambda\\| span"),
    ("I_y", 1e-300, "rates \\|lambda\\| span"),
    ("a", 1e200, "exceeds 1e\\+150"),
    ("c_sr", 1e12, "rates \\|lambda\\| span"),
])
def test_absurd_motorcycle_sets_name_the_culprit(key, value, first):
    """The issue's sets (k_sf = 1e300, m_uf = 1e-300) and their kin: refused, culprit named."""
    bike = get_model("motorcycle")
    pset = bike.params("sport").replace(**{key: value})
    culprit = re.escape(f"the most extreme value is {key} = {value:.6g} "
                        f"[{bike.schema[key].unit}]")
    with pytest.raises(ParameterError, match=f"too extreme for double precision: .*{first}.*"
                                             + culprit):
        modal_analysis(bike, pset)


def test_default_sets_and_batches_pass_and_a_bad_batch_member_is_named():
    bike = get_model("motorcycle")
    for name in bike.sets:
        bike.numeric(name)
    bike.numeric("sport", k_sf=np.linspace(1e4, 3e4, 5))
    with pytest.raises(ParameterError, match="the most extreme value is k_sf = 1e\\+300"):
        bike.numeric("sport", k_sf=[2e4, 1e300])


def test_check_well_posed_without_names_still_refuses():
    numeric = get_model(Q).linear.evaluate({"m_s": 118.0, "m_u": 1e-300, "k_s": 2.4e4,
                                            "c_s": 1.8e3, "k_t": 1.9e5, "c_t": 0.0,
                                            "g": 9.80665})
    with pytest.raises(ParameterError, match="^the parameter set is too extreme"):
        check_well_posed(numeric)
