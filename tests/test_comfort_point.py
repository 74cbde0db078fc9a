"""The comfort point is a model attribute, recorded with each simulation.

``VehicleModel.comfort_point`` (default the body's ``acc_s``; the rider model sets
``acc_r``) travels with a :class:`~motovert.simulate.SimulationResult`, so the ISO 2631-1
evaluation of a run finds it without looking the model up by name: a user's model that
names another point is judged there.
"""

from pathlib import Path

from motovert.comfort import time_comfort
from motovert.models import get_model, load_model
from motovert.profiles import CosineBump
from motovert.simulate import simulate_linear

FILE = Path(__file__).parent / "data" / "bounce_pitch.toml"
BUMP = CosineBump(0.01, 0.5, x0=0.5)


def test_built_in_models_carry_their_comfort_point():
    assert get_model("quarter_car").comfort_point == "acc_s"
    assert get_model("motorcycle_rider").comfort_point == "acc_r"


def test_a_users_model_is_judged_at_the_point_it_names():
    model = load_model(FILE)  # a fresh instance: nothing cached is changed
    assert model.comfort_point == "acc_s"
    model.comfort_point = "z_s_ddot"
    res = simulate_linear(model, road=BUMP, speed=10.0, duration=1.0, dt=2e-3)
    assert res.comfort_point == "z_s_ddot"
    verdict = res.comfort()
    assert verdict.point == "z_s_ddot"
    # the same record through the plain time-signal evaluation (no model involved)
    out = res.deviations()
    direct = time_comfort(res.t, out["z_s_ddot"], "z_s_ddot", out.get("acc_theta"))
    assert verdict.weighted_rms == direct.weighted_rms > 0
