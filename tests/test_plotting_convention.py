"""One convention for every plotting function: ``ax=`` to draw there, the Figure returned.

Every public ``*_plot`` function of :mod:`motovert.plotting` takes ``ax`` (an Axes, or a
sequence of Axes for a figure of several panels) and returns the Figure it drew on: a
new one by default, else the figure of the Axes given, with the data drawn into those
Axes (the lines checked against the results they come from).
"""

import inspect

import matplotlib.pyplot as plt
import numpy as np
import pytest

import motovert.plotting as mp
from motovert.errors import InputError

PLOTS = [name for name in mp.__all__ if name.endswith("_plot")]


def test_every_plotting_function_takes_ax():
    for name in PLOTS:
        assert "ax" in inspect.signature(getattr(mp, name)).parameters, name


@pytest.fixture(scope="module")
def results():
    from motovert.active import compare
    from motovert.frequency import transmissibility
    from motovert.modal import modal_analysis
    from motovert.models import get_model
    from motovert.profiles import CosineBump
    from motovert.ride import ride_response, ride_sweep
    from motovert.simulate import simulate

    model = get_model("quarter_car")
    f = np.geomspace(0.5, 30.0, 40)
    road = CosineBump(0.02, 0.5, x0=0.5)
    return {"model": model, "modes": modal_analysis(model),
            "tr": transmissibility(model, freq_hz=f),
            "ride": ride_response(model, road_class="C", speed=20.0),
            "sweep": ride_sweep(model, speeds=[10.0, 20.0], road_classes="AB"),
            "sim": simulate(model, road=road, speed=10.0, duration=0.6, dt=2e-3),
            "active": compare(model, controller="skyhook", road_class="C", speed=20.0),
            "hardware": _hardware_set(model)}


def _hardware_set(model):
    """The quarter car with an asymmetric damper curve (issue 16's table keys)."""
    from motovert.models import ParameterSet

    return ParameterSet.from_toml(model.schema, model.params().to_toml()
                                  + "[curves.damper_rear]\nvelocity = [-1.0, 0.0, 1.0]\n"
                                  "force = [-600.0, 0.0, 1800.0]\n")


def _calls(r):
    """(function name, call drawing on ``ax``, number of panels) of every plot."""
    geometry = mp.vehicle_geometry(r["model"])
    n_modes = len(r["modes"].modes)
    return {
        "bode_plot": (lambda ax: mp.bode_plot(r["tr"], ax=ax), None),  # see _panels
        "psd_plot": (lambda ax: mp.psd_plot(r["ride"], outputs=["acc_s", "travel"], ax=ax), 2),
        "sweep_plot": (lambda ax: mp.sweep_plot(r["sweep"], "acc_s", ax=ax), 1),
        "simulation_plot": (lambda ax: mp.simulation_plot(r["sim"], ax=ax), 3),
        "comparison_plot": (lambda ax: mp.comparison_plot(r["active"], ax=ax), 4),
        "transmissibility_plot": (lambda ax: mp.transmissibility_plot(r["active"], ax=ax), 1),
        "rms_plot": (lambda ax: mp.rms_plot(r["active"], ax=ax), 1),
        "bump_plot": (lambda ax: mp.bump_plot(r["active"], ax=ax), 1),
        "pole_plot": (lambda ax: mp.pole_plot(r["active"], ax=ax), 1),
        "graph_plot": (lambda ax: mp.graph_plot(r["model"].graph, ax=ax), 1),
        "mode_shape_plot": (lambda ax: mp.mode_shape_plot(r["modes"], ax=ax), 1),
        "mode_shape_vehicle_plot": (
            lambda ax: mp.mode_shape_vehicle_plot(r["modes"], geometry, ax=ax), n_modes),
        "pole_map_plot": (lambda ax: mp.pole_map_plot(r["modes"], ax=ax), 1),
        # one corner: damper and spring panels (a linear spring is a text panel)
        "hardware_plot": (lambda ax: mp.hardware_plot(r["hardware"], ax=ax), 2),
        "equivalent_plot": (lambda ax: mp.equivalent_plot(_sweep(r), ax=ax), 1),
    }


def _sweep(r):
    from motovert.suspension.equivalent import equivalent_sweep

    if "sweep_eq" not in r:
        r["sweep_eq"] = equivalent_sweep(r["model"], r["hardware"], road_classes="B",
                                         speeds=[10.0, 20.0])
    return r["sweep_eq"]


def _panels(r, name):
    if name == "bode_plot":  # one magnitude panel per unit of gain, then the phase panel
        return len({r["tr"].unit(o, i) for o in r["tr"].output_labels
                    for i in r["tr"].input_labels}) + 1
    return _calls(r)[name][1]


def test_every_plot_is_covered(results):
    assert set(_calls(results)) == set(PLOTS)


@pytest.mark.parametrize("name", PLOTS)
def test_plot_returns_a_new_figure_or_the_one_of_the_axes_given(results, name):
    from matplotlib.figure import Figure

    call = _calls(results)[name][0]
    count = _panels(results, name)
    fresh = call(None)
    assert isinstance(fresh, Figure), name
    fig, axes = plt.subplots(count, 1, squeeze=False)
    given = list(axes[:, 0])
    assert call(given if count > 1 else given[0]) is fig
    # Everything drawn went into the given Axes, the same artists as on the new figure
    # (twin axes, e.g. the Wk weighting of the PSD plot, are added to the same figure).
    drawn = [len(ax.lines) + len(ax.patches) + len(ax.collections) + len(ax.texts)
             for ax in given]
    expected = [len(ax.lines) + len(ax.patches) + len(ax.collections) + len(ax.texts)
                for ax in fresh.axes[:count]]
    assert drawn == expected, name
    assert all(d > 0 for d in drawn), name
    plt.close(fig)
    plt.close(fresh)


def test_given_axes_hold_the_data(results):
    """The lines drawn into given Axes are the results' values (not a copy elsewhere)."""
    tr = results["tr"]
    fig, axes = plt.subplots(_panels(results, "bode_plot"), 1)
    mp.bode_plot(tr, ax=axes)
    lines = {ln.get_label(): ln for ax in axes[:-1] for ln in ax.lines}
    np.testing.assert_allclose(lines["acc_s / road"].get_ydata(), np.abs(tr.get("acc_s", "road")))
    np.testing.assert_allclose(lines["acc_s / road"].get_xdata(), tr.freq_hz)
    plt.close(fig)


def test_too_few_axes_is_an_input_error(results):
    fig, ax = plt.subplots()
    with pytest.raises(InputError, match=r"ax: this figure draws 4 panel\(s\) .* got 1"):
        mp.comparison_plot(results["active"], ax=ax)
    other, ax2 = plt.subplots()
    with pytest.raises(InputError, match="one Figure"):
        mp.psd_plot(results["ride"], outputs=["acc_s", "travel"], ax=[ax, ax2])
    plt.close(fig)
    plt.close(other)


def test_log_tick_labels_are_plain_text():
    """Decades as plain text (no mathtext ``$10^{-5}$``), nothing between decades."""
    from motovert.plotting._axes import log_label

    assert [log_label(v) for v in (1e-5, 1e-3, 0.01, 1.0, 1000.0, 1e4, 1e12)] == [
        "10\u207b\u2075", "10\u207b\u00b3", "0.01", "1", "1000", "10\u2074", "10\u00b9\u00b2"]
    assert [log_label(v) for v in (2.0, 0.0, -1.0, float("inf"))] == ["", "", "", ""]
    fig = mp.bode_plot(_bode_result())
    fig.canvas.draw()
    labels = [t.get_text() for ax in fig.axes for t in ax.get_yticklabels() + ax.get_xticklabels()]
    assert labels and not any("$" in t for t in labels)
    plt.close(fig)


def _bode_result():
    from motovert.frequency import frequency_response

    return frequency_response("quarter_car", freq_hz=np.geomspace(0.5, 50.0, 30),
                              outputs=["travel"], inputs=["road"])
