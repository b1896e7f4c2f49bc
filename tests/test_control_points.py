"""The photo dock as the calibration workbench: control points clicked in
the photo and on the map (at 1:1 in the photo, ~1 cm per screen pixel on
the map), kept in a GeoPackage layer through its edit buffer, and a
calibration run from the dock that equals ``directgeo:calibrate`` on the
same layer and beats the metadata on the flight's other photos."""

import json
import math

import numpy as np
import pytest
import test_gui
from qgis.core import QgsProject, QgsRectangle
from qgis.PyQt.QtCore import Qt
from qgis.PyQt.QtTest import QTest
from qgis.PyQt.QtWidgets import QApplication
from test_gui import click_canvas, click_photo, render_shot, to_canvas
from virtualdrone import Flight, make_flight, write_dem

from directgeo.core import mapping
from directgeo.core.codes import Ground
from directgeo.core.geometry import geodesy
from directgeo.core.io.metadata import read_photo

pytestmark = pytest.mark.gui
canvas, dock = test_gui.canvas, test_gui.dock   # the photo dock's fixtures

REFERENCES = [1, 8, 15, 22]     # the photos the control points are clicked on
PIXEL_NOISE_PX, GROUND_NOISE_M = 0.5, 0.1


def nadir_flight(folder):
    """The accuracy bench's RTK nadir survey (tests/scenarios.py): boresight
    ≈ 1°, the 35 mm focal 5 % off, 100 m over flat ground at Z 50 m."""
    flight = Flight(boresight_deg=(0.6, -0.7, 0.4), focal_error=0.05, rtk=True,
                    gps_noise_m=0.02, alt_noise_m=0.03, angle_noise_deg=0.1, seed=11)
    return make_flight(flight, height_agl=100.0, pitch=-90.0, lines=4, per_line=6,
                       spacing_m=60.0)


def hills_flight(folder):
    """The oblique (−50°) non-RTK flight over hills of the accuracy bench."""
    flight = Flight(boresight_deg=(-0.5, 0.8, 0.3), focal_error=0.05, rtk=False,
                    gps_noise_m=0.8, alt_bias_m=3.0, alt_noise_m=0.3, angle_noise_deg=0.1,
                    seed=12)
    return make_flight(flight, height_agl=100.0, pitch=-50.0, lines=4, per_line=6,
                       spacing_m=70.0, hilly=True)


def write_flight(drone, folder):
    centre = geodesy.lonlat_to_utm(*drone.flight.origin_lonlat, drone.epsg)
    for shot in drone.shots:
        shot.meta_spec.grey = render_shot(drone, shot, centre)
    return [str(p) for p in drone.write_photos(folder)]


def pick(dock, canvas, drone, path, shot, rng, n=5):
    """Click ``n`` control points of ``shot`` through the dock: the photo at
    1:1, then the map at about 1 cm per screen pixel; returns the truth."""
    assert dock.open_photo(path), dock.message
    truth = drone.gcps(shot, n, rng)
    for col, row, x, y, _z in truth:
        col_n = col + rng.normal(0.0, PIXEL_NOISE_PX)
        row_n = row + rng.normal(0.0, PIXEL_NOISE_PX)
        dock.view.zoom_to(1.0, col_n, row_n)
        click_photo(dock, col_n, row_n)
        assert dock.control.flow.pending is not None and dock.control.flow.pending[0] == "photo"
        gx, gy = x + rng.normal(0.0, GROUND_NOISE_M), y + rng.normal(0.0, GROUND_NOISE_M)
        a, b = to_canvas(gx - 3.0, gy - 3.0, drone.epsg), to_canvas(gx + 3.0, gy + 3.0,
                                                                    drone.epsg)
        canvas.setExtent(QgsRectangle(a, b))
        click_canvas(canvas, dock.control.tool, to_canvas(gx, gy, drone.epsg))
        assert dock.control.flow.pending is None, dock.message
    return truth


def held_out_errors(drone, paths, doc, ground):
    """Median horizontal errors (m) on a 7 × 7 pixel grid of the photos not
    clicked: under ``doc`` and under the metadata alone."""
    f = drone.flight
    col, row = np.meshgrid(np.linspace(0.05, 0.95, 7) * f.width,
                           np.linspace(0.05, 0.95, 7) * f.height)
    errors = {True: [], False: []}
    for i, path in enumerate(paths):
        if i in REFERENCES:
            continue
        truth, ok_t, _ = drone.true_ground_points(drone.shots[i], col.ravel(), row.ravel())
        for calibrated in (True, False):
            mapper = mapping.mapper_for(read_photo(path), doc if calibrated else None, ground,
                                        drone.epsg)
            xyz, ok, _ = mapper.pixel_to_ground(col.ravel(), row.ravel())
            both = ok & ok_t
            errors[calibrated].append(np.hypot(*(xyz[both, :2] - truth[both, :2]).T))
    return np.median(np.concatenate(errors[True])), np.median(np.concatenate(errors[False]))


def same_numbers(a, b, path=""):
    """Where two calibration documents differ by more than 1e-9 (relative)."""
    if isinstance(a, dict):
        keys = set(a) | set(b)
        return [d for k in sorted(keys) for d in same_numbers(a.get(k), b.get(k), path + "/" + k)]
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        return [d for i, (x, y) in enumerate(zip(a, b)) for d in same_numbers(x, y, "%s[%d]"
                                                                             % (path, i))]
    if isinstance(a, float) and isinstance(b, float):
        return [] if math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-9) else [path]
    return [] if a == b else [path]


@pytest.mark.parametrize("case", ["nadir", "hills"])
def test_control_points_clicked_in_the_dock_calibrate_the_camera(
        case, dock, canvas, run_alg, tmp_path):
    folder = tmp_path / "photos"
    folder.mkdir()
    drone = (nadir_flight if case == "nadir" else hills_flight)(folder)
    paths = write_flight(drone, folder)
    assert dock.open_folder(str(folder), open_first=False)
    if case == "nadir":
        dock.set_ground(Ground.Z, z=drone.flight.ground_z)   # a known, typed height
        ground = mapping.GroundSpec(known=Ground.Z, value=drone.flight.ground_z)
    else:
        from qgis.core import QgsRasterLayer
        write_dem(tmp_path / "dem.tif", drone.ground, drone.epsg)
        dem_layer = QgsRasterLayer(str(tmp_path / "dem.tif"), "dem")
        QgsProject.instance().addMapLayer(dem_layer)
        dock.set_ground(Ground.DEM, layer=dem_layer)
        ground = mapping.GroundSpec(known=Ground.DEM, dem=dock.session.ground.dem)
    layer = dock.control.new_layer()
    assert layer is not None and layer.isValid()
    dock.control.set_picking(True)
    assert canvas.mapTool() is dock.control.tool
    rng = np.random.default_rng(7)
    for i in REFERENCES:
        pick(dock, canvas, drone, paths[i], drone.shots[i], rng)
    rows = dock.control.flow.points.rows()
    assert len(rows) == 20 and len({r.photo for r in rows}) == 4
    assert dock.control.panel.table.rowCount() == 20

    written = dock.control.calibrate()
    assert written is not None, dock.message
    assert dock.session.calibration_path == written   # loaded at once
    again = dict(dock.control.last_parameters, OUTPUT=str(tmp_path / "processing.json"))
    run_alg("calibrate", again)
    with open(written) as a, open(str(tmp_path / "processing.json")) as b:
        mine, theirs = json.load(a), json.load(b)
    assert same_numbers(mine["parameters"], theirs["parameters"]) == []
    assert same_numbers(mine["sigma"], theirs["sigma"]) == []
    # Residuals after the fit: what no shared parameter can take away — the
    # clicking noise, each photo's attitude noise (0.1° ≈ 0.17 m from 100 m)
    # and, without RTK, its 0.8 m GPS noise — well under the metadata's.
    before, after = dock.control.last_rms
    limit_m = 0.45 if case == "nadir" else 1.5
    assert after[2] == 20 and after[0] < limit_m and after[0] * 3.0 < before[0], (before, after)
    table = dock.control.panel.table
    assert all(table.item(i, 9).text() and table.item(i, 10).text() for i in range(20))
    assert dock.control.flow.items.vectors.numberOfVertices() > 0
    cal, unc = held_out_errors(drone, paths, mine, ground)
    assert unc >= 3.0 * cal, (cal, unc)
    # A second run never writes over the first.
    assert dock.control.calibrate() not in (None, written)


@pytest.fixture
def nadir_dock(dock, canvas, tmp_path):
    folder = tmp_path / "photos"
    folder.mkdir()
    drone = nadir_flight(folder)
    paths = write_flight(drone, folder)
    assert dock.open_folder(str(folder), open_first=False)
    dock.set_ground(Ground.Z, z=drone.flight.ground_z)
    return dock, drone, paths


def test_undo_redo_attribute_table_delete_escape_and_reopening(nadir_dock, canvas, tmp_path):
    dock, drone, paths = nadir_dock
    layer = dock.control.new_layer()
    dock.control.set_picking(True)
    rng = np.random.default_rng(3)
    pick(dock, canvas, drone, paths[1], drone.shots[1], rng, n=3)
    flow, table = dock.control.flow, dock.control.panel.table
    assert len(flow.points.rows()) == 3 and table.rowCount() == 3
    # QGIS's undo and redo (Edit menu, the layer's undo stack) reach the dock.
    layer.undoStack().undo()
    assert len(flow.points.rows()) == 2 and table.rowCount() == 2
    layer.undoStack().redo()
    assert len(flow.points.rows()) == 3 and table.rowCount() == 3
    # An edit in the attribute table (an edit command on the layer) too.
    first = flow.points.rows()[0]
    layer.beginEditCommand("attribute table")
    layer.changeAttributeValue(first.fid, layer.fields().indexOf("col"), 123.5)
    layer.endEditCommand()
    assert table.item(0, 3).text() == "123.5"
    layer.undoStack().undo()
    assert flow.points.rows()[0].col == pytest.approx(first.col)
    # Select → marked in the photo; Shift+click moves it; Delete removes it.
    dock.control.panel.select_fid(first.fid)
    assert flow.selected == first.fid and dock.view.control_marks[1] is not None
    p = dock.view.image_to_view(first.col + 20, first.row)
    QTest.mouseClick(dock.view, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.ShiftModifier,
                     p.toPoint())
    moved = [r for r in flow.points.rows() if r.fid == first.fid][0]
    assert moved.col == pytest.approx(first.col + 20, abs=1.0)
    dock.control.panel.table.setFocus()
    QTest.keyClick(dock.control.panel.table, Qt.Key.Key_Delete)
    assert len(flow.points.rows()) == 2
    # Esc cancels a half-made point.
    click_photo(dock, 500.0, 500.0)
    assert flow.pending is not None
    QTest.keyClick(dock.control.panel.table, Qt.Key.Key_Escape)
    assert flow.pending is None
    # An existing point's marker on the map: its ground point, seen in another photo.
    keep = flow.points.rows()[0]
    click_canvas(canvas, dock.control.tool, to_canvas(keep.x, keep.y, drone.epsg))
    assert flow.pending[0] == "map" and flow.pending[2] == keep.gcp_id
    assert dock.view.crosshair is not None   # predicted in the open photo
    col, row, _ = dock.session.pixel_of(dock.current, keep.x, keep.y)
    click_photo(dock, col, row)
    assert len([r for r in flow.points.rows() if r.gcp_id == keep.gcp_id]) == 2
    # Saved with the project, reopened: the loop goes on from the same layer.
    assert layer.commitChanges()
    layer_id = layer.id()
    project_path = str(tmp_path / "project.qgz")
    assert QgsProject.instance().write(project_path)
    QgsProject.instance().clear()
    assert dock.control.flow.layer is None
    assert QgsProject.instance().read(project_path)
    QApplication.processEvents()
    reopened = dock.control.flow.layer
    assert reopened is not None and reopened.id() == layer_id
    dock.open_folder(str(tmp_path / "photos"), open_first=False)
    assert len(dock.control.flow.points.rows()) == 3



def test_points_that_cannot_calibrate_say_why_and_write_nothing(nadir_dock, canvas, tmp_path):
    dock, drone, paths = nadir_dock
    layer = dock.control.new_layer()
    dock.control.set_picking(True)
    pick(dock, canvas, drone, paths[1], drone.shots[1], np.random.default_rng(5), n=2)
    before = sorted(p.name for p in (tmp_path / "photos").iterdir())
    assert dock.control.calibrate() is None
    assert dock.message and dock.status.level == "error"
    assert dock.control.panel.summary.text() == dock.message
    assert sorted(p.name for p in (tmp_path / "photos").iterdir()) == before
    assert dock.session.calibration_path is None
    # Another map tool chosen: picking stops.
    from qgis.gui import QgsMapToolPan
    pan = QgsMapToolPan(canvas)
    canvas.setMapTool(pan)
    assert not dock.control.picking
    canvas.unsetMapTool(pan)
    assert layer.renderer() is not None and layer.labelsEnabled()


def test_a_hostile_control_point_layer_keeps_its_good_rows(nadir_dock, canvas):
    """A point layer from anyone: text where numbers belong, NULLs, NaN,
    empty and multi-part geometries — its usable rows are read, the rest
    skipped, and calibrating says why it cannot, in one line."""
    from qgis.core import QgsFeature, QgsGeometry, QgsVectorLayer

    dock, drone, paths = nadir_dock
    layer = QgsVectorLayer("MultiPoint?crs=EPSG:%d&field=photo:string&field=col:string"
                           "&field=row:double&field=z:string&field=gcp_id:string" % drone.epsg,
                           "hostile", "memory")
    x, y = drone.shots[1].position[:2]
    rows = [("DJI_0002.JPG", "1000", 800.0, "50", "7", "MultiPoint((%f %f))" % (x, y)),
            (None, "1000", 800.0, "50", "1", "MultiPoint((%f %f))" % (x, y)),
            ("DJI_0002.JPG", "abc", 800.0, "50", "2", "MultiPoint((%f %f))" % (x, y)),
            ("DJI_0002.JPG", "nan", 800.0, "x", "3", "MultiPoint((%f %f))" % (x, y)),
            ("DJI_0002.JPG", "10", 20.0, None, None, "MultiPoint EMPTY"),
            ("DJI_0003.JPG", "1e3", 5.0, "inf", "zz", "MultiPoint((%f %f), (0 0))" % (x, y))]
    features = []
    for photo, col, row, z, gcp, wkt in rows:
        f = QgsFeature(layer.fields())
        f.setAttributes([photo, col, row, z, gcp])
        f.setGeometry(QgsGeometry.fromWkt(wkt))
        features.append(f)
    layer.dataProvider().addFeatures(features)
    QgsProject.instance().addMapLayer(layer)
    assert dock.control.flow.set_layer(layer)
    good = dock.control.flow.points.rows()
    assert sorted((r.photo, r.col, r.row) for r in good) == [("DJI_0002.JPG", 1000.0, 800.0),
                                                             ("DJI_0003.JPG", 1000.0, 5.0)]
    assert all(math.isfinite(r.x) and math.isfinite(r.y) for r in good)
    assert dock.control.panel.table.rowCount() == 2
    assert dock.control.calibrate() is None
    assert dock.message and "\n" not in dock.message and "Traceback" not in dock.message
