"""The in-plane bike's figures: the side view, the deformed bike, the report's modes section.

The drawn line data are compared with hand computations from the parameters (wheel circles
of the loaded radii on the axles, a bounce lifting every line by the stated share of the
wheelbase) and the figure contract is checked (a Figure back, ``ax=`` honoured, equal
aspect, few artists).
"""

import math
from types import SimpleNamespace

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from references.inplane import SPORT  # noqa: E402

from motovert.errors import InputError  # noqa: E402
from motovert.modal import ModalResult, Mode  # noqa: E402
from motovert.plotting.bike import (  # noqa: E402
    MODE_FRACTION,
    PARTS,
    bike_side_view_plot,
    can_draw_bike,
    deformed_bike_plot,
    mode_shape_bike_plot,
)

COORDS = ["z_s", "theta", "z_uf", "z_ur"]
# Line data are the geometry's floats passed through matplotlib unchanged: 1e-12 m is
# ~1e4 round-offs of the O(1 m) sums that made them.
ATOL = 1e-12


def _lines(ax):
    return {ln.get_gid(): ln for ln in ax.lines}


def _xy(line):
    return np.column_stack([line.get_xdata(), line.get_ydata()]).astype(float)


def _mode(name, shape, hz=2.0):
    shape = {**dict.fromkeys(COORDS, 0.0), **shape}  # every coordinate, as modal gives them
    return Mode(name, hz, hz, hz, 0.2, shape, (complex(-2.5, 12.3), complex(-2.5, -12.3)))


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


def test_side_view_is_a_figure_with_every_part_in_equal_aspect():
    fig = bike_side_view_plot(SPORT)
    assert isinstance(fig, Figure)
    ax = fig.axes[0]
    lines = _lines(ax)
    assert set(PARTS) | {"steering axis", "ground"} <= set(lines)
    assert ax.get_aspect() == 1.0
    assert len(ax.lines) <= 12 and len(ax.texts) <= 10  # cheap to render
    # wheels: circles of the loaded radii on (0, R_r) and (p, R_f), touching the ground
    for part, centre, r in (("rear wheel", (0.0, SPORT["R_r"]), SPORT["R_r"]),
                            ("front wheel", (SPORT["p"], SPORT["R_f"]), SPORT["R_f"])):
        xy = _xy(lines[part])
        np.testing.assert_allclose(np.hypot(*(xy - centre).T), r, atol=ATOL)
        assert xy[:, 1].min() == pytest.approx(0.0, abs=1e-3 * r)  # 49-point polygon
    frame = {tuple(p) for p in _xy(lines["frame"]).round(12)}
    assert (SPORT["x_A"], SPORT["z_A"]) in frame and (SPORT["x_P"], SPORT["z_P"]) in frame
    # the steering axis: inclined epsilon from the vertical, top to the rear
    (x0, z0), (x1, z1) = _xy(lines["steering axis"])
    assert math.atan2(x1 - x0, z0 - z1) == pytest.approx(SPORT["epsilon"], abs=1e-12)
    assert z1 == pytest.approx(0.0, abs=ATOL)  # drawn down to the ground
    np.testing.assert_allclose(_xy(lines["swingarm"]),
                               [(SPORT["x_P"], SPORT["z_P"]), (0.0, SPORT["R_r"])], atol=ATOL)


def test_side_view_draws_on_the_given_axes():
    fig, (left, right) = plt.subplots(1, 2)
    assert bike_side_view_plot(SPORT, ax=right) is fig
    assert not left.lines and "shock" in _lines(right)


def test_a_bounce_lifts_every_line_by_the_stated_share_of_the_wheelbase():
    fig, ax = plt.subplots()
    assert deformed_bike_plot(SPORT, {"z_s": 1.0, "z_uf": 1.0, "z_ur": 1.0}, ax=ax) is fig
    lines = _lines(ax)
    lift = MODE_FRACTION * SPORT["p"]
    for part in PARTS:
        ghost, moved = _xy(lines["static " + part]), _xy(lines[part])
        np.testing.assert_allclose(moved - ghost, np.tile((0.0, lift), (len(ghost), 1)),
                                   atol=1e-9, err_msg=part)  # amplitude solved to 1e-9
    assert ax.get_aspect() == 1.0


@pytest.mark.parametrize("fraction", [0.05, 0.12])
def test_the_farthest_point_moves_the_stated_fraction(fraction):
    fig = deformed_bike_plot(SPORT, [0.3, 1.0, 0.05, -0.1], fraction=fraction)
    lines = _lines(fig.axes[0])
    reach = max(np.hypot(*(_xy(lines[p]) - _xy(lines["static " + p])).T).max()
                for p in ("frame", "fork", "swingarm", "shock", "joints", "CG"))
    assert reach == pytest.approx(fraction * SPORT["p"], rel=1e-8)  # amplitude to 1e-9


def _result(modes, coordinates=COORDS):
    # A stand-in modal result (real motovert.modal dataclasses, shapes made up by hand): the
    # drawing depends only on the shapes, not on where they came from.
    return ModalResult("motorcycle_inplane", "sport", list(coordinates), modes)


def test_each_mode_is_drawn_as_the_deformed_bike():
    modes = [_mode("bounce", {"z_s": 1.0, "theta": 0.4, "z_uf": 0.1, "z_ur": 0.1}, 2.0),
             _mode("pitch", {"z_s": -0.1, "theta": 1.0, "z_uf": 0.05, "z_ur": -0.1}, 2.8),
             _mode("front hop", {"z_uf": 1.0, "theta": 0.05}, 15.5)]
    fig = mode_shape_bike_plot(_result(modes), SPORT)
    assert isinstance(fig, Figure)
    drawn = [ax for ax in fig.axes if ax.lines]
    assert len(drawn) == 3 and len(fig.axes) == 4  # a 2 x 2 grid, the last one blank
    for ax, mode in zip(drawn, modes, strict=True):
        assert ax.get_title().startswith(f"{mode.name}: {mode.natural_frequency_hz:.2f} Hz")
        assert {"static frame", "frame", "static front wheel", "front wheel"} <= set(_lines(ax))
        assert ax.get_aspect() == 1.0
        assert len(ax.lines) <= 2 * len(PARTS) + 1
    hop = _lines(drawn[2])
    centre = _xy(hop["front wheel"]).mean(axis=0) - _xy(hop["static front wheel"]).mean(axis=0)
    assert centre[1] > 0.9 * MODE_FRACTION * SPORT["p"]  # the front wheel moves most


def test_mode_shapes_on_given_axes_and_bad_calls():
    modes = [_mode("bounce", {"z_s": 1.0}), _mode("pitch", {"theta": 1.0})]
    fig, axes = plt.subplots(1, 2)
    assert mode_shape_bike_plot(_result(modes), SPORT, ax=axes) is fig
    assert all(_lines(ax) for ax in axes)
    with pytest.raises(InputError, match=r"one Axes per mode \(2\), got 1"):
        mode_shape_bike_plot(_result(modes), SPORT, ax=[axes[0]])
    with pytest.raises(InputError, match="needs the coordinates .* has no z_uf, z_ur"):
        mode_shape_bike_plot(_result(modes, ["z_s", "theta"]), SPORT)
    with pytest.raises(InputError, match=r"drawn displacement fraction must be > 0 \[-\]"):
        deformed_bike_plot(SPORT, [1, 0, 0, 0], fraction=0.0)


def test_a_mode_of_other_coordinates_leaves_the_bike_still():
    modes = [_mode("rider", {"z_r": 1.0, "z_s": 0.0})]
    fig = mode_shape_bike_plot(_result(modes, [*COORDS, "z_r"]), SPORT)
    ax = fig.axes[0]
    assert "does not move" in ax.get_title()
    assert all(g.startswith("static ") or g == "ground" for g in _lines(ax))


def test_capability_check_is_by_geometry_not_by_name():
    result = _result([_mode("bounce", {"z_s": 1.0})])
    assert can_draw_bike(result, SPORT)
    assert not can_draw_bike(result, {"a": 0.7, "b": 0.7})
    assert not can_draw_bike(_result([], ["z_s", "theta"]), SPORT)


def test_the_report_modes_section_draws_the_bike(monkeypatch):
    # A stand-in model until motorcycle_inplane is on this branch: modal_analysis is
    # replaced by the hand-made result above, the model by a name and no outputs.
    import motovert.modal
    from motovert.report.sections import Context, modes

    result = _result([_mode("bounce", {"z_s": 1.0, "theta": 0.4}),
                      _mode("pitch", {"theta": 1.0, "z_s": 0.1})])
    monkeypatch.setattr(motovert.modal, "modal_analysis", lambda model, params: result)
    stand_in = SimpleNamespace(name="motorcycle_inplane", outputs={})
    html, data = modes(Context(stand_in, SPORT))
    assert 'alt="side view of motorcycle_inplane"' in html
    assert 'alt="the bike deformed in each mode"' in html
    assert "side views of the vehicle" not in html
    assert data == result.to_dict()


def test_the_report_keeps_the_vertical_drawing_for_other_models():
    from motovert.models import get_model
    from motovert.report.sections import Context, modes

    model = get_model("quarter_car")
    html, _ = modes(Context(model, model.params()))
    assert "side views of the vehicle deformed in each mode" in html
    assert "side view of quarter_car" not in html
