"""Reference footprints drawn through the photo dock, corner by corner on
the map, into a layer that records the order they were drawn in — which
``calibrate`` uses when CORNER_ORDER is automatic, and checks."""

import numpy as np
import pytest
import test_control_points
import test_gui
from qgis.core import QgsGeometry, QgsPointXY, QgsRectangle
from test_gui import click_canvas, to_canvas

from directgeo.adapter.references import CORNER_NAMES

pytestmark = pytest.mark.gui
canvas, dock = test_gui.canvas, test_gui.dock   # the photo dock's fixtures
nadir_dock = test_control_points.nadir_dock      # … on the accuracy bench's nadir flight
REFERENCES = test_control_points.REFERENCES
CORNER_NOISE_M = 0.3


def draw_footprint(dock, canvas, drone, path, shot, rng):
    """The photo's four corners clicked on the map where the truth puts them
    (plus CORNER_NOISE_M), in the order the dock asks for."""
    assert dock.open_photo(path), dock.message
    truth = drone.footprint_polygon(shot)          # TL, TR, BR, BL
    for k, name in enumerate(CORNER_NAMES):
        marks, _ = dock.view.control_marks
        assert marks[0][2] == name                 # the corner asked for, marked in the photo
        x, y = truth[k, :2] + rng.normal(0.0, CORNER_NOISE_M, 2)
        a, b = to_canvas(x - 5.0, y - 5.0, drone.epsg), to_canvas(x + 5.0, y + 5.0, drone.epsg)
        canvas.setExtent(QgsRectangle(a, b))
        click_canvas(canvas, dock.footprints.tool, to_canvas(x, y, drone.epsg))


def test_footprints_drawn_in_the_dock_calibrate_with_the_recorded_order(
        nadir_dock, canvas, run_alg, feedback, tmp_path):
    dock, drone, paths = nadir_dock
    layer = dock.footprints.new_layer()
    assert layer is not None
    dock.footprints.set_drawing(True)
    assert canvas.mapTool() is dock.footprints.tool
    rng = np.random.default_rng(4)
    for i in REFERENCES:
        draw_footprint(dock, canvas, drone, paths[i], drone.shots[i], rng)
    features = list(layer.getFeatures())
    assert len(features) == 4
    assert {f["corner_order"] for f in features} == {"TL,TR,BR,BL"}
    # Backspace takes a corner back; drawing a photo again replaces its polygon.
    assert dock.open_photo(paths[REFERENCES[0]])
    click_canvas(canvas, dock.footprints.tool, canvas.extent().center())
    assert len(dock.footprints.corners) == 1
    dock.footprints.take_back()
    assert dock.footprints.corners == []
    draw_footprint(dock, canvas, drone, paths[REFERENCES[0]], drone.shots[REFERENCES[0]], rng)
    assert len(list(layer.getFeatures())) == 4
    # From the dock (CORNER_ORDER automatic: the recorded order), then with the
    # order given: both fit the footprints to the digitising noise.
    written = dock.footprints.calibrate()
    assert written is not None, dock.message
    auto = dict(dock.footprints.last_parameters, OUTPUT=str(tmp_path / "auto.json"))
    given = dict(auto, CORNER_ORDER=2, OUTPUT=str(tmp_path / "given.json"))
    for params in (auto, given):
        assert run_alg("calibrate", params)["RMSE_M"] <= 0.5
    # The paper's method takes the same layer in the recorded order.
    paper = run_alg("calibrate", dict(auto, METHOD=1, OUTPUT=str(tmp_path / "paper.json")))
    assert paper["PHOTOS_USED"] == 4
    # A polygon whose vertices are in another order than the one recorded.
    layer.startEditing()
    first = next(layer.getFeatures())
    ring = first.geometry().asPolygon()[0][:4]
    rotated = ring[1:] + ring[:1]
    layer.changeGeometry(first.id(), QgsGeometry.fromPolygonXY([[QgsPointXY(p) for p in
                                                                  rotated]]))
    run_alg("calibrate", dict(auto, OUTPUT=str(tmp_path / "flagged.json")), feedback)
    flagged = [w for w in feedback.warnings if "drawn as TL,TR,BR,BL" in w]
    assert len(flagged) == 1 and first["photo"] in flagged[0]
