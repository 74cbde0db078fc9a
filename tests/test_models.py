"""Tests of the model zoo and its parameter sets.

Sources:
* Table A1 of the seed paper (REFERENCES.md): the ``paper`` set, exactly as printed.
* The issue's frequency ranges for a road motorcycle (REFERENCES.md, typical magnitudes):
  bounce and pitch 1-3.5 Hz, wheel hops 10-18 Hz.
* MathWorks, "Robust Control of an Active Suspension" (REFERENCES.md): the ``mathworks``
  quarter car.
* ``tests/references/lagrangian.py``: independent linear equations of motion.
"""

import math
import re

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from references.lagrangian import half_car_bounce_pitch, motorcycle, quarter_car

from motovert.errors import InputError, ParameterError
from motovert.modal import modal_analysis
from motovert.models import MODELS, ParameterSet, get_model

BIKE_KEYS = ["m_s", "I_y", "m_uf", "m_ur", "a", "b", "k_sf", "k_sr", "c_sf", "c_sr",
             "k_tf", "k_tr", "c_tf", "c_tr"]
BUILT_IN = [("motorcycle", "sport"), ("motorcycle", "paper"), ("quarter_car", "sport"),
            ("quarter_car", "mathworks"), ("half_car", "sport")]


@pytest.fixture(scope="module")
def bike():
    return get_model("motorcycle")


def full_message(text):
    """A regex matching exactly ``text``."""
    return f"^{re.escape(text)}$"


# ----------------------------------------------------------------------------- the zoo itself


def test_models_and_their_names():
    assert MODELS == ("motorcycle", "quarter_car", "half_car", "motorcycle_rider",
                      "motorcycle_inplane", "motorcycle_inplane_rider")
    bike = get_model("motorcycle")
    assert bike.coordinates == ["z_s", "theta", "z_uf", "z_ur"]
    assert bike.road_inputs == ["road_front", "road_rear"]
    assert bike.force_inputs == ["force_front", "force_rear"]
    assert get_model("quarter_car").coordinates == ["z_s", "z_u"]
    assert get_model("half_car").coordinates == ["z_s", "theta"]


def test_get_model_formulates_once_per_process():
    # get_model's docstring: "formulated once per process, then cached"; the default name
    # is the motorcycle, so every spelling must give the same object.
    bike = get_model("motorcycle")
    assert get_model() is bike
    assert get_model(name="motorcycle") is bike


def test_unknown_model_name_lists_the_valid_ones():
    msg = ("unknown model 'scooter'; valid: 'motorcycle', 'quarter_car', 'half_car', "
           "'motorcycle_rider', 'motorcycle_inplane', 'motorcycle_inplane_rider'")
    with pytest.raises(InputError, match=full_message(msg)):
        get_model("scooter")


@pytest.mark.parametrize(("model_name", "reference"), [
    ("motorcycle", motorcycle), ("quarter_car", quarter_car),
    ("half_car", half_car_bounce_pitch)])
def test_linear_equations_equal_the_lagrangian_reference(model_name, reference):
    # symbolic equality (pydy-style): the graph engine and Lagrange's method agree exactly;
    # the entries are polynomials in the parameters, so expanding the difference decides it
    lin, ref = get_model(model_name).linear, reference()
    for key in ("M", "C", "K", "E_road", "E_road_vel", "E_force"):
        diff = (getattr(lin, key) - ref[key]).applyfunc(sp.expand)
        assert diff == sp.zeros(*diff.shape), key


# ------------------------------------------------------------------------------- built-in sets


def test_paper_set_is_table_a1_exactly(bike):
    # Table A1 of the seed paper as printed (K3 rear suspension, K4 front suspension, K1 front
    # tyre, K2 rear tyre, C3 front damping, C4 read as rear damping); exact equality: data.
    table_a1 = {"m_s": 12850.0, "I_y": 3443.05, "m_uf": 1400.0, "m_ur": 700.0, "a": 1.716,
                "b": 1.271, "k_sr": 55000.0, "k_sf": 110000.0, "k_tf": 116000.0,
                "k_tr": 232000.0, "c_sf": 640.0, "c_sr": 320.0}
    paper = bike.params("paper")
    assert {k: paper[k] for k in table_a1} == table_a1
    # the paper gives no tyre damping
    assert (paper["c_tf"], paper["c_tr"]) == (0.0, 0.0)
    assert list(paper) == BIKE_KEYS


def test_mathworks_quarter_car_is_the_benchmark():
    # MathWorks example: m_b 300, m_w 60, b_s 1000, k_s 16000, k_t 190000 (exact: data)
    values = get_model("quarter_car").params("mathworks").to_dict()
    assert values == {"m_s": 300.0, "m_u": 60.0, "k_s": 16000.0, "c_s": 1000.0,
                      "k_t": 190000.0, "c_t": 0.0}


def test_sport_frequencies_within_the_issue_ranges():
    result = modal_analysis("motorcycle", "sport")
    ranges = {"bounce": (1.0, 3.5), "pitch": (1.0, 3.5), "front hop": (10.0, 18.0),
              "rear hop": (10.0, 18.0)}
    assert {m.name for m in result.modes} == set(ranges)
    for mode in result.modes:
        low, high = ranges[mode.name]
        assert low <= mode.undamped_frequency_hz <= high, mode
        assert low <= mode.natural_frequency_hz <= high, mode


@pytest.mark.parametrize(("model_name", "set_name"), BUILT_IN)
def test_built_in_sets_are_valid_and_documented(model_name, set_name):
    model = get_model(model_name)
    pset = model.params(set_name)
    assert isinstance(pset, ParameterSet)
    assert pset.name == set_name
    assert pset.notes.strip()
    assert list(pset) == list(model.schema)


def test_default_set_and_gravity(bike):
    assert bike.params().name == "sport"
    assert bike.values()["g"] == 9.80665  # standard gravity, CGPM 1901 (exact)


def test_parameter_set_is_immutable_and_replace_validates(bike):
    sport = bike.params("sport")
    with pytest.raises(TypeError):
        sport["k_sf"] = 1.0
    stiffer = sport.replace(k_sf=30000.0)
    assert (stiffer["k_sf"], sport["k_sf"]) == (30000.0, 20000.0)
    with pytest.raises(ParameterError, match="k_sf must be > 0"):
        sport.replace(k_sf=-3.0)


def test_parameter_set_is_a_well_behaved_mapping():
    # collections.abc.Mapping derives ``in`` and ``get`` from __getitem__ raising KeyError;
    # an unknown key must give False / the default, and indexing it names the valid keys.
    pset = get_model("quarter_car").params("sport")
    assert "k_s" in pset
    assert "k_x" not in pset
    assert pset.get("k_x", 1.5) == 1.5
    assert pset.get("k_s") == 24000.0
    with pytest.raises(ParameterError, match="unknown quarter_car parameter 'k_x'; valid: m_s"):
        pset["k_x"]


def test_set_of_another_model_is_refused(bike):
    qset = get_model("quarter_car").params("sport")
    msg = "parameter set 'sport' is for model 'quarter_car', not 'motorcycle'"
    with pytest.raises(ParameterError, match=full_message(msg)):
        bike.params(qset)


# --------------------------------------------------------------------------------------- TOML


@pytest.mark.parametrize(("model_name", "set_name"), BUILT_IN)
def test_toml_round_trip_save_load_equal(tmp_path, model_name, set_name):
    model = get_model(model_name)
    pset = model.params(set_name)
    path = pset.save(tmp_path / f"{set_name}.toml")
    loaded = ParameterSet.load(model.schema, path)
    # exact: repr(float) round-trips through TOML
    assert loaded.to_dict() == pset.to_dict()
    # a file is reported as that file, with the set it was copied from in its notes
    assert loaded.name == f"{set_name}.toml"
    assert f"a copy of set {set_name!r}" in loaded.notes
    # the model accepts the file path too
    assert model.params(str(path)).to_dict() == pset.to_dict()
    assert ParameterSet.from_toml(model.schema, pset.to_toml()).to_dict() == pset.to_dict()


@settings(max_examples=30, deadline=None)
@given(values=st.fixed_dictionaries(
    {k: st.floats(min_value=1e-300, max_value=1e300, allow_nan=False) for k in BIKE_KEYS}))
def test_toml_round_trip_of_any_positive_values(bike, values):
    pset = ParameterSet(bike.schema, values, name="random")
    back = ParameterSet.from_toml(bike.schema, pset.to_toml())
    assert back.to_dict() == pset.to_dict()  # exact, whatever the magnitude
    assert back.name == "random"


def test_toml_comments_carry_units(bike):
    text = bike.params("paper").to_toml()
    assert "k_sf = 110000.0  # [N/m] front suspension stiffness" in text.splitlines()
    assert 'model = "motorcycle"' in text


# --------------------------------------------------------------------------------- validation


def test_unknown_keys_are_listed(bike):
    values = {**bike.params("sport").to_dict(), "k_fork": 1.0, "c_air": 2.0}
    msg = ("unknown motorcycle parameter(s): c_air, k_fork; valid: " + ", ".join(BIKE_KEYS))
    with pytest.raises(ParameterError, match=full_message(msg)):
        ParameterSet(bike.schema, values)


def test_missing_keys_are_listed(bike):
    values = bike.params("sport").to_dict()
    for key in ("I_y", "k_tr", "c_tf"):  # c_tf has a default: not missing
        del values[key]
    msg = "missing motorcycle parameter(s): I_y, k_tr"
    with pytest.raises(ParameterError, match=full_message(msg)):
        ParameterSet(bike.schema, values)


def test_tyre_damping_defaults_to_zero(bike):
    values = bike.params("sport").to_dict()
    del values["c_tf"], values["c_tr"]
    pset = ParameterSet(bike.schema, values)
    assert (pset["c_tf"], pset["c_tr"]) == (0.0, 0.0)


@pytest.mark.parametrize(("key", "value", "message"), [
    ("k_sf", -1.0, "front suspension stiffness k_sf must be > 0 [N/m], got -1.0"),
    ("m_s", 0.0, "sprung mass m_s must be > 0 [kg], got 0.0"),
    ("I_y", -2, "pitch inertia of the sprung mass I_y must be > 0 [kg m^2], got -2.0"),
    ("k_tf", math.nan, "front tyre stiffness k_tf must be finite [N/m], got nan"),
    ("b", math.inf,
     "distance from the centre of mass to the rear axle b must be finite [m], got inf"),
    ("c_sr", -5.0, "rear suspension damping c_sr must be >= 0 [N s/m], got -5.0"),
    ("c_tr", -0.5, "rear tyre damping c_tr must be >= 0 [N s/m], got -0.5"),
    ("m_uf", "heavy", "front unsprung mass m_uf must be a real number [kg], got 'heavy'"),
    ("k_sr", True, "rear suspension stiffness k_sr must be a real number [N/m], got True"),
])
def test_bad_values_name_parameter_unit_and_range(bike, key, value, message):
    values = {**bike.params("sport").to_dict(), key: value}
    with pytest.raises(ParameterError, match=full_message(message)):
        ParameterSet(bike.schema, values)


def test_zero_damping_is_allowed(bike):
    assert bike.params("sport").replace(c_sf=0.0)["c_sf"] == 0.0


def test_numeric_overrides_are_validated(bike):
    with pytest.raises(ParameterError, match=re.escape("k_sf must be > 0 [N/m], got -1.0")):
        bike.numeric("sport", k_sf=np.array([2e4, -1.0]))
    with pytest.raises(ParameterError, match="unknown motorcycle parameter 'k_x'"):
        bike.numeric("sport", k_x=1.0)


def test_bad_values_in_a_toml_file_are_named(tmp_path, bike):
    text = bike.params("sport").to_toml()
    path = tmp_path / "bad.toml"
    path.write_text(text.replace("m_s = 230.0", "m_s = -230.0"))
    with pytest.raises(ParameterError, match=full_message(
            "sprung mass m_s must be > 0 [kg], got -230.0")):
        ParameterSet.load(bike.schema, path)
    path.write_text(text.replace("k_tf = 160000.0", "k_tf = nan"))
    with pytest.raises(ParameterError, match=full_message(
            "front tyre stiffness k_tf must be finite [N/m], got nan")):
        bike.params(str(path))
    path.write_text(text.replace("k_tf = 160000.0", 'k_tf = "stiff"'))
    with pytest.raises(ParameterError, match=full_message(
            "front tyre stiffness k_tf must be a real number [N/m], got 'stiff'")):
        bike.params(str(path))


def test_bad_toml_syntax_names_the_file(tmp_path, bike):
    path = tmp_path / "broken.toml"
    path.write_text("m_s = = 230\n")
    with pytest.raises(ParameterError, match=f"^{re.escape(str(path))} is not valid TOML: "):
        bike.params(str(path))


def test_wrong_model_in_file(tmp_path, bike):
    path = get_model("quarter_car").params("sport").save(tmp_path / "qcar.toml")
    msg = f"{path} holds parameters of model 'quarter_car', not 'motorcycle'"
    with pytest.raises(ParameterError, match=full_message(msg)):
        bike.params(str(path))


def test_unknown_set_name_lists_the_built_in_sets(bike):
    msg = ("unknown motorcycle parameter set 'race'; built-in sets: sport, paper "
           "(or give a .toml file)")
    with pytest.raises(ParameterError, match=full_message(msg)):
        bike.params("race")


def test_missing_file_is_named(tmp_path, bike):
    path = tmp_path / "absent.toml"
    msg = f"cannot read parameter file {str(path)!r}: No such file or directory"
    with pytest.raises(ParameterError, match=full_message(msg)):
        bike.params(str(path))


def test_linear_outputs_build_no_exact_expressions():
    """Outputs named by their source (an edge's force or deflection, a node's height) give
    their linear rows from the graph's structure: the exact nonlinear expressions are built
    only when asked for, and then equal the formulation's."""
    import copy

    from motovert.models import quarter_car

    model = quarter_car.build()
    maps = model.output_maps(model.numeric())
    assert maps["q"].shape[0] == len(model.outputs)
    assert "_kinematics" not in vars(model.eom)
    tyre = model.outputs["tire_force"]
    assert tyre.source == ("through", "K_t")
    assert tyre.expr == model.eom.through["K_t"]
    assert copy.copy(tyre) == tyre
    with pytest.raises(AttributeError, match="immutable"):
        tyre.unit = "kN"
