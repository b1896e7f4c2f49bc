"""The photo drawn on the map canvas by the dock's "photo on the map"
switch: where the mapping puts it, redrawn when the ground changes, never
a layer of the project."""

import numpy as np
import pytest
import test_gui
from qgis.core import QgsProject
from qgis.PyQt.QtWidgets import QApplication
from test_gui import open_flight, show_flight_area, to_canvas

from directgeo.core.codes import Ground

pytestmark = pytest.mark.gui
canvas, dock, flight = test_gui.canvas, test_gui.dock, test_gui.flight


def test_the_photo_sits_where_the_mapping_puts_it_and_leaves_no_layer(dock, canvas, flight,
                                                                    tmp_path):
    drone, path = open_flight(dock, flight)
    show_flight_area(canvas, drone)
    item = dock.photo_on_map
    assert not item.isVisible()
    dock.bar.on_map_button.setChecked(True)
    QApplication.processEvents()
    assert item.isVisible()
    cell = canvas.mapUnitsPerPixel()
    # Its extent is the footprint's, within one screen pixel.
    ring, _ = dock.session.footprint(path)
    corners = [to_canvas(x, y, drone.epsg) for x, y in ring[:, :2]]
    rect = item.rect()
    assert rect.xMinimum() == pytest.approx(min(p.x() for p in corners), abs=cell)
    assert rect.xMaximum() == pytest.approx(max(p.x() for p in corners), abs=cell)
    assert rect.yMinimum() == pytest.approx(min(p.y() for p in corners), abs=cell)
    assert rect.yMaximum() == pytest.approx(max(p.y() for p in corners), abs=cell)
    # A pixel is drawn within one screen pixel of its ground point.
    mapper = dock.session.mapper(path)
    for col, row in ((100.0, 80.0), (1234.5, 777.7), (1990.0, 1490.0)):
        xyz, ok, _ = mapper.pixel_to_ground([col], [row])
        assert ok[0]
        drawn = item.image_to_item(col, row) + item.pos()
        truth = canvas.getCoordinateTransform().transform(
            to_canvas(xyz[0][0], xyz[0][1], drone.epsg))
        assert np.hypot(drawn.x() - truth.x(), drawn.y() - truth.y()) <= 1.0
    # Another ground: drawn again where the new ground puts it.
    before = item.rect()
    dock.set_ground(Ground.Z, z=drone.flight.ground_z + 20.0)   # 20 m nearer: smaller
    assert item.rect().width() < 0.8 * before.width()
    # Switched off: gone; the project never holds it.
    dock.bar.on_map_button.setChecked(False)
    assert not item.isVisible()
    dock.bar.on_map_button.setChecked(True)
    layers = set(QgsProject.instance().mapLayers())
    project_path = str(tmp_path / "project.qgs")
    assert QgsProject.instance().write(project_path)
    assert set(QgsProject.instance().mapLayers()) == layers
    with open(project_path, encoding="utf-8") as f:
        text = f.read()
    assert "DJI_0001" not in text
    QgsProject.instance().clear()
    assert QgsProject.instance().read(project_path)
    assert all(layer.isValid() for layer in QgsProject.instance().mapLayers().values())


def test_the_photo_on_the_map_with_the_papers_calibration(dock, canvas, run_alg, tmp_path):
    """The paper's method maps pixels too: its worked example's photo sits where
    its calibrated basis puts it (the paper's A and B within a screen pixel)."""
    import os

    sample = os.path.join(test_gui.ROOT, "sample_data", "paper")
    cal = str(tmp_path / "paper.json")
    run_alg("calibrate", {"PHOTOS": sample, "REFERENCE": os.path.join(sample, "reference.geojson"),
                          "METHOD": 1, "PAPER_VIEW": "d=(-π/2, -3π/2, -3π/2) s=(-1, -1, -1) "
                                                    "c=(1, 0, 2)", "OUTPUT": cal})
    assert dock.set_calibration_file(cal)
    path = os.path.join(sample, "DJI_20221115144415_0107_V.JPG")
    assert dock.open_photo(path)
    dock.bar.on_map_button.setChecked(True)
    item = dock.photo_on_map
    assert item.isVisible()
    mapper = dock.session.mapper(path)
    assert mapper.method == "paper"
    canvas.zoomToFeatureExtent(item.rect())
    for col, row in ((2142, 2216), (2222, 3113)):   # the paper's A and B (pixels.csv)
        xyz, ok, _ = mapper.pixel_to_ground([col], [row])
        drawn = item.image_to_item(col, row) + item.pos()
        truth = canvas.getCoordinateTransform().transform(
            to_canvas(xyz[0][0], xyz[0][1], mapper.epsg))
        assert np.hypot(drawn.x() - truth.x(), drawn.y() - truth.y()) <= 1.0
