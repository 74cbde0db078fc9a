"""A model from the user's own graph: one call (or one file) gives a model that works everywhere.

The graph file ``tests/data/bounce_pitch.toml`` is not a built-in model: it spells the
bounce-pitch body of ``references.lagrangian.half_car_bounce_pitch`` in the graph-file format,
so its linear equations are checked against that independent Lagrangian derivation, and then
it is run through every subcommand and the report as a user would.
"""

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from references.lagrangian import half_car_bounce_pitch, quarter_car

from motovert.cli import SUBCOMMANDS, main
from motovert.errors import GraphError, InputError, ParameterError
from motovert.graph import ForceDriver, LinearGraph, Mass, MotionDriver, SpringDamper, Tire
from motovert.models import STANDARD_GRAVITY, get_model, load_model, model_from_graph

FILE = Path(__file__).parent / "data" / "bounce_pitch.toml"
S = sp.Symbol


@pytest.fixture(scope="module")
def trailer():
    return get_model(str(FILE))


def _quarter_car_graph(**overrides):
    """The quarter car of the reference, built in Python (as a user of the API would)."""
    m_s, m_u, k_s, c_s, k_t, c_t, g = (S(n) for n in "m_s m_u k_s c_s k_t c_t g".split())
    graph = LinearGraph("Q", nodes=["B", "W", "R"], name=overrides.pop("name", "qc"))
    graph.add(MotionDriver("N", "Q", "R", input="r"))
    graph.add(Mass("MB", "Q", "B", m=m_s, coordinate="z_s"))
    graph.add(Mass("MW", "Q", "W", m=m_u, coordinate="z_u"))
    graph.add(SpringDamper("S", "W", "B", k=k_s, c=c_s, preload=S("F_s")))
    graph.add(Tire("T", "R", "W", k=k_t, c=c_t, preload=S("F_t")))
    graph.add(ForceDriver("GB", "Q", "B", value=-m_s * g))
    graph.add(ForceDriver("GW", "Q", "W", value=-m_u * g))
    graph.add(ForceDriver("U", "W", "B", input="u"))
    return graph


QC_SET = {"m_s": 300.0, "m_u": 40.0, "k_s": 2e4, "c_s": 1500.0, "k_t": 2e5, "c_t": 0.0}


def _assert_equal_to_reference(model, ref):
    # the entries are polynomials in the parameters, so expanding the difference decides it
    for key in ("M", "C", "K", "E_road", "E_road_vel", "E_force"):
        diff = (getattr(model.linear, key) - ref[key]).applyfunc(sp.expand)
        assert diff == sp.zeros(*diff.shape), key


# ------------------------------------------------------------------------------ the equations
def test_graph_file_equals_the_bounce_pitch_lagrangian(trailer):
    assert trailer.coordinates == ["z_s", "theta"]
    assert trailer.road_inputs == ["r_f", "r_r"]
    assert trailer.force_inputs == ["u_f", "u_r"]
    _assert_equal_to_reference(trailer, half_car_bounce_pitch())


def test_python_graph_equals_the_quarter_car_lagrangian():
    model = model_from_graph(_quarter_car_graph(), sets={"base": QC_SET})
    _assert_equal_to_reference(model, quarter_car())


# ------------------------------------------------------------------------ what is found
def test_parameters_are_found_with_the_units_of_their_fields(trailer):
    schema = trailer.schema
    assert list(schema) == ["m_s", "I_y", "a", "b", "k_f", "c_f", "k_r", "c_r"]
    units = {k: schema[k].unit for k in schema}
    assert units == {"m_s": "kg", "I_y": "kg m^2", "a": "m", "b": "m", "k_f": "N/m",
                     "c_f": "N s/m", "k_r": "N/m", "c_r": "N s/m"}
    assert schema["a"].description == "distance from the centre of mass to the front suspension"
    assert schema["c_f"].rule == "nonnegative" and schema["k_f"].rule == "positive"


def test_preloads_are_the_symbols_only_in_preload_fields(trailer):
    assert sorted(p.name for p in trailer.preloads) == ["F_f", "F_r"]
    # statics: the two suspensions carry the weight, split by the lever rule
    p = trailer.params().to_dict()
    weight = p["m_s"] * STANDARD_GRAVITY
    loads = trailer.static_loads()["forces"]
    assert loads["Sf"] == pytest.approx(weight * p["b"] / (p["a"] + p["b"]), rel=1e-12)
    assert loads["Sr"] == pytest.approx(weight * p["a"] / (p["a"] + p["b"]), rel=1e-12)


def test_generated_and_extra_outputs(trailer):
    names = trailer.output_names
    for q in ("z_s", "theta"):
        assert {q, f"{q}_dot", f"{q}_ddot"} <= set(names)
    for edge in ("Sf", "Sr", "Nf", "B", "Af"):
        assert {f"across_{edge}", f"through_{edge}"} <= set(names)
    out = trailer.outputs
    assert out["pitch_deg"].unit == "deg"
    assert sp.expand(out["pitch_deg"].expr - S("theta") * 180 / sp.pi) == 0
    assert out["front_load"].expr == trailer.eom.through["Sf"]
    assert out["theta_dot"].unit == "rad/s" and out["z_s_ddot"].unit == "m/s^2"
    assert out["across_Sf"].unit == "m" and out["through_Sf"].unit == "N"


def test_a_users_quarter_car_rides_as_the_closed_forms_say():
    # REFERENCES.md "Quarter car closed forms", white road velocity of intensity W, no tyre
    # damping; Lyapunov (exact for the white input), so the only error is rounding: 1e-9
    from motovert.ride import ride_response

    model = model_from_graph(_quarter_car_graph(), sets={"base": QC_SET})
    v = QC_SET
    r = ride_response(model, road_class="C", speed=20.0, method="lyapunov")
    W = 2 * math.pi**2 * 0.1**2 * 256e-6 * 20.0
    ms, mu, ks, cs, kt = v["m_s"], v["m_u"], v["k_s"], v["c_s"], v["k_t"]
    acc2 = W / 2 * (kt * cs / ms**2 + ks**2 * (ms + mu) / (cs * ms**2))
    travel2 = W / 2 * (ms + mu) / cs
    assert r.rms["acc_s"] == pytest.approx(math.sqrt(acc2), rel=1e-9)
    assert r.rms["across_S"] == pytest.approx(math.sqrt(travel2), rel=1e-9)
    # the tyre load ratio divides by the static tyre load (m_s + m_u) g
    static = (ms + mu) * STANDARD_GRAVITY
    assert r.static_tire_load["wheel"] == pytest.approx(static, rel=1e-12)
    assert r.tire_load_ratio["wheel"] == pytest.approx(r.rms["tire_force"] / static, rel=1e-12)


def test_gravity_is_explicit():
    light = model_from_graph(_quarter_car_graph(), sets={"base": QC_SET}, g=1.62)
    assert light.values()["g"] == 1.62
    tyre_static = light.static_loads()["forces"]["T"]
    assert tyre_static == pytest.approx((QC_SET["m_s"] + QC_SET["m_u"]) * 1.62, rel=1e-12)
    with pytest.raises(ParameterError, match=r"gravity g must be > 0 \[m/s\^2\], got -9.8"):
        model_from_graph(_quarter_car_graph(), g=-9.8)


def test_a_model_without_sets_takes_values_per_call():
    model = model_from_graph(_quarter_car_graph())
    with pytest.raises(ParameterError, match="has no built-in parameter set"):
        model.params()
    assert model.params(QC_SET)["k_s"] == 2e4


def test_wheelbase_expression_is_evaluated(trailer):
    assert trailer.wheelbase_value() == pytest.approx(2.0, rel=1e-15)


# ---------------------------------------------------------------------------- bad input
@pytest.mark.parametrize(("kwargs", "error", "message"), [
    ({"parameters": {"nope": {"unit": "m"}}}, GraphError,
     "parameter(s) nope do not appear in the graph"),
    ({"parameters": {"k_s": {"rule": "odd"}}}, GraphError,
     "parameters.k_s.rule must be 'positive', 'nonnegative' or 'real', got 'odd'"),
    ({"parameters": {"k_s": {"colour": "red"}}}, GraphError,
     "parameters.k_s has unknown field(s) colour"),
    ({"parameters": {"k_s": {"default": -1.0}}}, ParameterError,
     "stiffness of 'S' k_s must be > 0 [N/m], got -1.0"),
    ({"sets": {"base": {**QC_SET, "k_s": -5.0}}}, ParameterError, "k_s must be > 0 [N/m]"),
    ({"sets": {"base": {"m_s": 1.0}}}, ParameterError, "missing qc parameter(s)"),
    ({"sets": {"base": QC_SET}, "default_set": "other"}, ParameterError,
     "default_set 'other' is not one of its sets: base"),
    ({"outputs": {"z_s": "2*z_s"}}, GraphError, "output 'z_s' already exists"),
    ({"outputs": {"x": {"unit": "m"}}}, GraphError, "output 'x' must be an expression"),
    ({"preloads": "F_s"}, GraphError, "preloads must be a list of symbol names"),
    ({"name": ""}, GraphError, "a model name must be a non-empty string"),
])
def test_bad_model_options_are_refused(kwargs, error, message):
    with pytest.raises(error, match=re.escape(message)):
        model_from_graph(_quarter_car_graph(), **kwargs)


def test_a_symbol_with_no_readable_unit_must_be_given_one():
    graph = _quarter_car_graph()
    graph.add(ForceDriver("P", "Q", "B", value=S("p_a") * S("area")))
    with pytest.raises(GraphError, match=re.escape(
            "parameter 'area' appears only inside compound expressions, so its unit is "
            "unknown; give parameters.area.unit")):
        model_from_graph(graph)
    model = model_from_graph(graph, parameters={"area": {"unit": "m^2"}, "p_a": {"unit": "Pa"}})
    assert model.schema["area"].unit == "m^2" and model.schema["area"].rule == "real"


def test_a_symbol_used_with_two_units_is_refused():
    graph = _quarter_car_graph()
    graph.add(SpringDamper("X", "W", "B", k=S("m_s"), c=0))
    with pytest.raises(GraphError, match=re.escape("parameter 'm_s' is used with different "
                                                   "units")):
        model_from_graph(graph)


def test_output_expressions_are_parsed_safely_not_run(tmp_path):
    sentinel = tmp_path / "pwned"
    evil = f"__import__('os').system('touch {sentinel}')"
    with pytest.raises((GraphError, ParameterError)):
        model_from_graph(_quarter_car_graph(), outputs={"x": evil})
    assert not sentinel.exists()


@pytest.mark.parametrize("kind", ["folder", "device"])
def test_an_unreadable_graph_file_is_named_as_the_user_gave_it(tmp_path, monkeypatch, kind):
    monkeypatch.chdir(tmp_path)
    if kind == "folder":
        Path("garage.toml").mkdir()
    else:
        Path("garage.toml").symlink_to("/dev/zero")  # never read: refused by its kind
    with pytest.raises(InputError, match=r"cannot read graph file 'garage\.toml'"):
        get_model("garage.toml")


def test_a_missing_graph_file_names_its_path(tmp_path):
    missing = tmp_path / "nothere.toml"
    with pytest.raises(InputError, match=re.escape(str(missing))):
        load_model(missing)


# ------------------------------------------------------------------ everywhere a model goes
ARGS = {
    "modes": [], "equations": [], "params": [], "bode": ["--points", "60"],
    "ride": ["--road-class", "C", "--speed", "20"],
    "simulate": ["--road", "bump", "--duration", "1.0"],
    "active": ["--controller", "skyhook"],
    "study": ["--samples", "8", "--vary", "m_s=normal:230:10", "--metrics", "modes,ride"],
    "sensitivity": [],
}


@pytest.mark.parametrize("command", [c for c in SUBCOMMANDS if c not in ("report", "tune")])
def test_every_subcommand_takes_the_graph_file(command, capsys):
    assert command in ARGS, f"add the new subcommand {command!r} to this test"
    status = main([command, "--model", str(FILE), *ARGS[command], "--json"])
    captured = capsys.readouterr()
    assert status == 0, captured.err
    json.loads(captured.out)  # valid JSON: the model ran through


def test_tune_refuses_a_graph_file_without_tyres(capsys):
    # the trailer stands on springs, not tyres: tune's tire_load_ratio is undefined for it
    assert main(["tune", "--model", str(FILE), "--json"]) == 2
    assert "bounce_pitch_trailer has no tyres" in capsys.readouterr().err


def test_the_report_of_a_graph_file(tmp_path, capsys):
    out = tmp_path / "report"
    assert main(["report", "--model", str(FILE), "--out", str(out)]) == 0, capsys.readouterr()
    html = (out / "report.html").read_text(encoding="utf-8")
    assert "bounce_pitch_trailer" in html


def test_graph_file_outputs_are_linearised_from_the_structure():
    """A graph file's generated outputs and an output that only renames one (front_load =
    through_Sf) take their rows from the structure: a frequency response builds no exact
    expression, and the lazy expressions equal the formulation's when asked for."""
    from motovert.frequency import frequency_response

    model = load_model(FILE)
    frequency_response(model, freq_hz=np.geomspace(0.1, 100.0, 50))
    assert "_kinematics" not in vars(model.eom)
    assert model.outputs["front_load"].source == ("through", "Sf")
    assert model.outputs["front_load"].expr == model.eom.through["Sf"]
