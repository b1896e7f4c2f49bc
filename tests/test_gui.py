"""The photo dock, its map tools and the plugin's GUI, headless: real JPEGs
(a virtual drone whose photos show a ground pattern), synthetic clicks on
the photo view and on the map canvas, results checked against core.

With ``DIRECTGEO_SCREENSHOTS=<folder>`` the tests also save screenshots of
the dock and the canvas there."""

import os
import shutil
import struct

import numpy as np
import pytest
from conftest import ROOT
from photofactory import PhotoSpec, photo_bytes, write_photo
from pyproj import Geod
from qgis.core import (
    QgsCoordinateReferenceSystem,
    QgsCoordinateTransform,
    QgsPointXY,
    QgsProject,
    QgsRasterLayer,
    QgsRectangle,
    QgsSettings,
    QgsVectorLayer,
)
from qgis.PyQt import sip
from qgis.PyQt.QtCore import (
    QCoreApplication,
    QEvent,
    QEventLoop,
    QPoint,
    QPointF,
    Qt,
    QThreadPool,
    QTimer,
)
from qgis.PyQt.QtGui import QMouseEvent, QWheelEvent
from qgis.PyQt.QtTest import QTest
from qgis.PyQt.QtWidgets import QAction, QApplication, QDockWidget, QMainWindow, QToolBar
from virtualdrone import Flight, make_flight, write_dem

import directgeo
from directgeo.adapter.fields import GROUND_POINT_ERROR_FIELDS, GROUND_POINT_FIELDS
from directgeo.core import mapping
from directgeo.core.codes import Ground
from directgeo.core.geometry import geodesy, measure, terrain
from directgeo.core.io.metadata import read_photo
from directgeo.gui.photo_dock import PhotoDock

pytestmark = pytest.mark.gui

OWN_FIELDS = GROUND_POINT_FIELDS + GROUND_POINT_ERROR_FIELDS   # pixelstoground's
CANVAS_CRS = QgsCoordinateReferenceSystem("EPSG:3857")  # not the photos' UTM zone
SCREENSHOTS = os.environ.get("DIRECTGEO_SCREENSHOTS")


# -- the virtual flight ----------------------------------------------------------
def ground_pattern(u, v):
    """Grey levels of the virtual ground at (u, v) metres from the flight's
    centre: a 10 m checkerboard, two dark roads and white rings every 60 m."""
    level = np.where((np.floor(u / 10.0) + np.floor(v / 10.0)) % 2 == 0, 110.0, 170.0)
    level = np.where(np.hypot(u, v) % 60.0 < 2.0, 250.0, level)
    return np.where((np.abs(u) < 2.5) | (np.abs(v - 20.0) < 2.5), 35.0, level)


def render_shot(drone, shot, centre):
    """The ground pattern as the shot's true camera sees it, one grey level
    per 8 × 8 block (what photofactory writes)."""
    f = drone.flight
    cols, rows = np.meshgrid((np.arange(f.width // 8) + 0.5) * 8.0,
                             (np.arange(f.height // 8) + 0.5) * 8.0)
    pts, ok, _ = drone.true_ground_points(shot, cols.ravel(), rows.ravel())
    grey = np.where(ok, ground_pattern(pts[:, 0] - centre[0], pts[:, 1] - centre[1]), 0.0)
    return grey.reshape(cols.shape)


@pytest.fixture(scope="module")
def flight(tmp_path_factory):
    """(drone, folder, paths, orthophoto path): six nadir photos 60 m above
    flat ground, 40 m apart, with the metadata telling the truth."""
    folder = tmp_path_factory.mktemp("flight")
    drone = make_flight(Flight(width=2000, height=1500, focal_error=0.0, seed=5),
                        height_agl=60.0, lines=2, per_line=3, spacing_m=40.0)
    centre = geodesy.lonlat_to_utm(*drone.flight.origin_lonlat, drone.epsg)
    for shot in drone.shots:
        shot.meta_spec.grey = render_shot(drone, shot, centre)
    paths = drone.write_photos(folder)
    ortho = folder.parent / (folder.name + "_ortho.tif")
    n, cell = 600, 0.5
    u = (np.arange(n) + 0.5) * cell - n * cell / 2
    grid_u, grid_v = np.meshgrid(u, -u)
    write_dem(ortho, terrain.Dem(heights=ground_pattern(grid_u, grid_v),
                                 x0=centre[0] - n * cell / 2, y0=centre[1] + n * cell / 2,
                                 dx=cell, dy=cell), drone.epsg)
    return drone, str(folder), [str(p) for p in paths], str(ortho)


# -- helpers ------------------------------------------------------------------
def flush_deletes():
    """Run the pending deleteLater()s."""
    QCoreApplication.sendPostedEvents(None, QEvent.Type.DeferredDelete)
    QApplication.processEvents()


def to_canvas(x, y, epsg):
    ct = QgsCoordinateTransform(QgsCoordinateReferenceSystem("EPSG:%d" % epsg), CANVAS_CRS,
                                QgsProject.instance())
    return ct.transform(QgsPointXY(x, y))


def to_grid(point, epsg):
    ct = QgsCoordinateTransform(CANVAS_CRS, QgsCoordinateReferenceSystem("EPSG:%d" % epsg),
                                QgsProject.instance())
    p = ct.transform(point)
    return p.x(), p.y()


def click_photo(dock, col, row):
    """Click the photo view where (col, row) is shown; returns the pixel
    the view reports for the clicked (whole) view position."""
    p = dock.view.image_to_view(col, row)
    pos = QPoint(round(p.x()), round(p.y()))
    QTest.mouseClick(dock.view, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, pos)
    return dock.view.view_to_image(QPointF(pos))


def click_canvas(canvas, tool, map_point):
    """A left click on the canvas at ``map_point`` (canvas CRS) with ``tool``
    as its map tool; returns the map point of the clicked screen pixel."""
    if canvas.mapTool() is not tool:
        canvas.setMapTool(tool)
    pixel = canvas.getCoordinateTransform().transform(map_point)
    pos = QPoint(round(pixel.x()), round(pixel.y()))
    QTest.mouseClick(canvas.viewport(), Qt.MouseButton.LeftButton,
                     Qt.KeyboardModifier.NoModifier, pos)
    return canvas.getCoordinateTransform().toMapCoordinates(pos)


def meta_mapper(path, epsg, ground=None):
    """Core's uncalibrated mapper of a photo, as the dock should use it."""
    return mapping.mapper_for(read_photo(path), None, ground or mapping.GroundSpec(), epsg)


def render(canvas):
    """Render the canvas now (a grab shows the last finished render)."""
    loop = QEventLoop()
    canvas.mapCanvasRefreshed.connect(loop.quit)
    QTimer.singleShot(20000, loop.quit)
    canvas.refresh()
    loop.exec()
    canvas.mapCanvasRefreshed.disconnect(loop.quit)


def polygon_ring(geometry):
    """The outer ring of a (rubber band's multi-)polygon."""
    if geometry.isMultipart():
        return geometry.asMultiPolygon()[0][0]
    return geometry.asPolygon()[0]


def screenshot(widget, name):
    if SCREENSHOTS:
        os.makedirs(SCREENSHOTS, exist_ok=True)
        QApplication.processEvents()
        assert widget.grab().save(os.path.join(SCREENSHOTS, name))


@pytest.fixture
def canvas(qgis_canvas, qgis_parent, qgis_new_project):
    """The canvas in Web Mercator, on an empty project (no entries either),
    shown (offscreen) so that it renders at its real size."""
    qgis_parent.show()
    QApplication.processEvents()
    QgsProject.instance().clear()
    QgsProject.instance().setCrs(CANVAS_CRS)
    qgis_canvas.setDestinationCrs(CANVAS_CRS)
    yield qgis_canvas
    if qgis_canvas.mapTool() is not None:
        qgis_canvas.unsetMapTool(qgis_canvas.mapTool())
    # The next project deletes the layers: no render job may still read them, not
    # even one cancelled by a later refresh (cancelling does not wait).
    qgis_canvas.setLayers([])
    qgis_canvas.stopRendering()
    QThreadPool.globalInstance().waitForDone()
    qgis_parent.hide()


def show_flight_area(canvas, drone, half_m=120.0):
    cx, cy = geodesy.lonlat_to_utm(*drone.flight.origin_lonlat, drone.epsg)
    a, b = to_canvas(cx - half_m, cy - half_m, drone.epsg), to_canvas(cx + half_m, cy + half_m,
                                                                        drone.epsg)
    canvas.setExtent(QgsRectangle(a, b))
    canvas.refresh()


@pytest.fixture
def dock(qgis_iface, canvas):
    d = PhotoDock(qgis_iface)
    d.resize(440, 820)
    d.show()
    QApplication.processEvents()
    yield d
    d.shutdown()
    d.deleteLater()
    flush_deletes()


def open_flight(dock, flight, index=0):
    drone, folder, paths, _ = flight
    assert dock.open_folder(folder, open_first=False)
    assert dock.open_photo(paths[index])
    QApplication.processEvents()
    return drone, paths[index]


# -- tests ------------------------------------------------------------------------
def test_click_on_photo_puts_the_marker_at_cores_ground_point(dock, canvas, flight):
    drone, path = open_flight(dock, flight, 1)
    show_flight_area(canvas, drone)
    col, row = click_photo(dock, 700.0, 400.0)
    assert abs(col - 700.0) < 1.0 / dock.view.scale and abs(row - 400.0) < 1.0 / dock.view.scale
    assert len(dock.points) == 1
    point = dock.points[0]
    assert (point.col, point.row) == pytest.approx((col, row))
    xyz, ok, rng = meta_mapper(path, drone.epsg).pixel_to_ground([col], [row])
    assert ok[0]
    assert (point.x, point.y, point.z) == pytest.approx(tuple(xyz[0]), abs=1e-6)
    expected = to_canvas(xyz[0, 0], xyz[0, 1], drone.epsg)
    marker = dock.overlay.last_point.center()
    assert marker.x() == pytest.approx(expected.x(), abs=1e-6)
    assert marker.y() == pytest.approx(expected.y(), abs=1e-6)
    assert dock.overlay.last_point.isVisible() and dock.overlay.points.isVisible()
    assert dock.overlay.points.numberOfVertices() == 1
    lon, lat = geodesy.utm_to_lonlat(xyz[0, 0], xyz[0, 1], drone.epsg)
    text = dock.info.toPlainText()
    assert "%.3f" % xyz[0, 0] in text and "%.3f" % xyz[0, 1] in text
    assert "%.7f" % lat in text and "%.7f" % lon in text
    assert "col %.2f, row %.2f" % (col, row) in text
    assert "EPSG:%d" % drone.epsg in text
    # Its error bar beside it, and its 95 % ellipse on the map around it.
    point = dock.points[-1]
    assert point.err_h95_m is not None and "± %.2f m" % point.err_h95_m in text
    assert dock.overlay.ellipse.numberOfVertices() > 60
    # The 95 % circle lies between the 95 % ellipse's semi-axes.
    assert point.err_minor_m - 1e-9 <= point.err_h95_m <= point.err_major_m + 1e-9
    # The metadata tell the truth here: the point is where the true camera sees it.
    truth, _, _ = drone.true_ground_points(drone.shots[1], [col], [row])
    assert np.hypot(*(truth[0, :2] - xyz[0, :2])) < 0.05
    # A point off the map's view: the map pans to it.
    far = to_canvas(xyz[0, 0] + 3000.0, xyz[0, 1], drone.epsg)
    canvas.setExtent(QgsRectangle(far.x() - 100, far.y() - 100, far.x() + 100, far.y() + 100))
    click_photo(dock, 300.0, 1200.0)
    assert canvas.extent().contains(dock.overlay.last_point.center())


def test_a_measurement_may_span_photos(dock, canvas, flight):
    drone, first = open_flight(dock, flight, 0)
    click_photo(dock, 1000.0, 700.0)
    second = flight[2][1]
    assert dock.open_photo(second)
    click_photo(dock, 1000.0, 700.0)
    a, b = dock.points
    assert (a.photo, b.photo) == (os.path.basename(first), os.path.basename(second))
    # Two photos 40 m apart along the line, the same pixel: 40 m on the ground.
    assert dock.measurement().total_grid_m == pytest.approx(
        np.hypot(*(drone.shots[1].position[:2] - drone.shots[0].position[:2])), abs=0.01)
    # This photo shows its own point, numbered as in the measurement, not joined.
    assert dock.view.marks == ([(b.col, b.row, "2")], False, False)


def test_two_clicks_measure_their_distance_and_a_closed_polygon_its_area(dock, canvas, flight):
    drone, path = open_flight(dock, flight, 0)
    show_flight_area(canvas, drone)
    pixels = [click_photo(dock, c, r) for c, r in ((400.0, 300.0), (1500.0, 1100.0))]
    mapper = meta_mapper(path, drone.epsg)
    xyz, _, _ = mapper.pixel_to_ground([p[0] for p in pixels], [p[1] for p in pixels])
    lon, lat = geodesy.utm_to_lonlat(xyz[:, 0], xyz[:, 1], drone.epsg)
    _, _, geodesic = Geod(ellps="WGS84").inv(lon[0], lat[0], lon[1], lat[1])
    m = dock.measurement()
    assert m.total_m == pytest.approx(geodesic, abs=1e-6)
    assert m.total_grid_m == pytest.approx(np.hypot(*(xyz[1, :2] - xyz[0, :2])), abs=1e-9)
    assert "Total: %.2f m" % geodesic in dock.info.toPlainText()
    line = dock.overlay.measure_line.asGeometry()
    assert line.length() > 0 and len(line.asPolyline()) == 2
    screenshot(dock, "dock_measured_segment.png")

    click_photo(dock, 1500.0, 300.0)
    assert dock.close_button.isEnabled()
    click_photo(dock, *pixels[0])  # the first point again closes the polygon
    assert dock.closed_polygon and len(dock.points) == 3
    m = dock.measurement()
    ring = [(p.x, p.y) for p in dock.points]
    assert m.area_grid_m2 == pytest.approx(measure.polygon_area_grid_m2(ring))
    assert m.area_m2 == pytest.approx(measure.measure(ring, drone.epsg, True).area_m2)
    assert len(m.segments_m) == 3
    assert "Area: %.2f m²" % m.area_m2 in dock.info.toPlainText()
    assert dock.overlay.measure_area.asGeometry().area() > 0
    screenshot(dock, "dock_measured_polygon.png")
    dock.undo()
    assert not dock.closed_polygon and len(dock.points) == 3
    dock.undo()
    assert len(dock.points) == 2


def test_map_click_shows_the_crosshair_at_cores_pixel_and_lists_photos(dock, canvas, flight):
    drone, path = open_flight(dock, flight, 1)
    show_flight_area(canvas, drone)
    cam = drone.shots[1].position
    target = to_canvas(cam[0] + 12.0, cam[1] - 7.0, drone.epsg)
    clicked = click_canvas(canvas, dock_tool(dock), target)
    x, y = to_grid(clicked, drone.epsg)
    mapper = meta_mapper(path, drone.epsg)
    col, row, in_front, inside, _ = mapper.ground_to_pixel([[x, y, mapper.surface.z_m]])
    assert inside[0]
    assert dock.view.crosshair == pytest.approx((col[0], row[0]), abs=1e-6)
    assert dock.target == pytest.approx((x, y), abs=1e-6)
    listed = [dock.here_list.item(i).data(Qt.ItemDataRole.UserRole)
              for i in range(dock.here_list.count())]
    # Exactly the photos whose image shows the point, nearest camera first.
    expected = []
    for p in flight[2]:
        m = meta_mapper(p, drone.epsg)
        c, r, _, ins, _ = m.ground_to_pixel([[x, y, m.surface.z_m]])
        if ins[0]:
            expected.append((np.hypot(m.position[0] - x, m.position[1] - y), p))
    assert listed == [p for _, p in sorted(expected)]
    assert listed[0] == path and len(listed) >= 2
    screenshot(dock, "dock_map_to_photo.png")
    # Picking another one opens it with the crosshair at its own pixel.
    item = dock.here_list.item(1)
    dock.here_list.itemClicked.emit(item)
    other = listed[1]
    assert dock.current == other
    m = meta_mapper(other, drone.epsg)
    c, r, _, _, _ = m.ground_to_pixel([[x, y, m.surface.z_m]])
    assert dock.view.crosshair == pytest.approx((c[0], r[0]), abs=1e-6)
    assert dock.overlay.target.isVisible()


def dock_tool(dock):
    from directgeo.gui.map_tools import ClickTool
    tool = ClickTool(dock.canvas)
    tool.clicked.connect(dock.show_map_point)
    dock._test_tool = tool  # kept alive with the dock
    return tool


def test_footprint_rubber_band_is_the_footprints_algorithms_polygon(dock, canvas, flight,
                                                                       run_alg):
    drone, folder, paths, ortho = flight
    open_flight(dock, flight, 2)
    layer = run_alg("footprints", {"PHOTOS": folder, "OUTPUT": "memory:"})["OUTPUT"]
    rows = {f["photo"]: f for f in layer.getFeatures()}
    geometry = rows[os.path.basename(paths[2])].geometry()
    geometry.transform(QgsCoordinateTransform(layer.crs(), CANVAS_CRS, QgsProject.instance()))
    expected = geometry.asPolygon()[0]
    band = polygon_ring(dock.overlay.footprint.asGeometry())
    assert len(band) == len(expected) == 33
    for a, b in zip(band, expected):
        assert a.x() == pytest.approx(b.x(), abs=1e-6) and a.y() == pytest.approx(b.y(), abs=1e-6)
    # The camera and the heading arrow (the photo's "up", grid north for this line).
    cam = to_canvas(*meta_mapper(paths[2], drone.epsg).position[:2], drone.epsg)
    assert dock.overlay.camera.center().x() == pytest.approx(cam.x(), abs=1e-6)
    assert dock.overlay.camera.center().y() == pytest.approx(cam.y(), abs=1e-6)
    shaft = dock.overlay.heading.asGeometry().asMultiPolyline()[0]
    assert shaft[0].x() == pytest.approx(cam.x(), abs=1e-6)
    assert shaft[1].y() > shaft[0].y()

    # With the ortho and the footprints on the map, marker and footprint on it.
    QgsProject.instance().addMapLayer(QgsRasterLayer(ortho, "ortho"))
    layer.setName("footprints")
    QgsProject.instance().addMapLayer(layer)
    show_flight_area(canvas, drone, half_m=90.0)
    click_photo(dock, 1000.0, 560.0)
    click_photo(dock, 1380.0, 1020.0)
    if SCREENSHOTS:
        render(canvas)
    screenshot(canvas, "canvas_marker_footprint.png")
    screenshot(dock, "dock_with_canvas.png")


def test_closing_the_dock_clears_the_canvas_and_reopening_redraws(dock, canvas, flight):
    open_flight(dock, flight, 0)
    click_photo(dock, 500.0, 500.0)
    assert not dock.overlay.footprint.asGeometry().isEmpty()
    dock.close()
    for band in (dock.overlay.footprint, dock.overlay.points, dock.overlay.heading):
        assert band.asGeometry().isEmpty()
    assert not dock.overlay.camera.isVisible() and not dock.overlay.last_point.isVisible()
    dock.show()
    assert not dock.overlay.footprint.asGeometry().isEmpty()
    assert dock.overlay.last_point.isVisible()


def test_pick_tool_opens_the_photo_of_a_camera_or_footprint(dock, canvas, flight):
    drone, folder, paths, _ = flight
    assert dock.open_folder(folder)
    assert QgsSettings().value("DirectGeo/last_folder") == os.path.abspath(folder)
    assert [dock.photo_combo.itemData(i) for i in range(dock.photo_combo.count())] == paths
    show_flight_area(canvas, drone)
    from directgeo.gui.map_tools import ClickTool
    tool = ClickTool(canvas)
    tool.clicked.connect(dock.pick_at)
    for k in (4, 1):
        cam = drone.shots[k].position
        click_canvas(canvas, tool, to_canvas(cam[0] + 1.0, cam[1] - 1.0, drone.epsg))
        assert dock.current == paths[k]
    # Between cameras (beyond the click tolerance): the nearest camera's footprint.
    a, b = drone.shots[0].position, drone.shots[1].position
    x, y = a[0] + 0.3 * (b[0] - a[0]), a[1] + 0.3 * (b[1] - a[1])
    click_canvas(canvas, tool, to_canvas(x, y, drone.epsg))
    assert dock.current == paths[0]
    far = to_canvas(a[0] + 5000.0, a[1], drone.epsg)
    canvas.setCenter(far)
    click_canvas(canvas, tool, far)
    assert dock.current == paths[0]
    assert "No photo of the folder here" in dock.message


def test_map_point_outside_the_image_or_behind_the_camera(dock, canvas, tmp_path, flight):
    drone = flight[0]
    cam = drone.shots[0].position
    lon, lat = geodesy.utm_to_lonlat(cam[0], cam[1], drone.epsg)
    path = write_photo(tmp_path / "oblique.jpg", PhotoSpec(
        width=800, height=600, lat=lat, lon=lon, abs_alt=110.0, rel_alt=60.0, yaw=0.0,
        pitch=-20.0, roll=0.0))
    assert dock.open_photo(path)
    show_flight_area(canvas, drone, half_m=400.0)
    tool = dock_tool(dock)
    mapper = meta_mapper(path, drone.epsg)
    # 150 m ahead: in the photo (on its lower half, the camera looks 20° down).
    clicked = click_canvas(canvas, tool, to_canvas(cam[0], cam[1] + 150.0, drone.epsg))
    x, y = to_grid(clicked, drone.epsg)
    col, row, _, inside, _ = mapper.ground_to_pixel([[x, y, 50.0]])
    assert inside[0] and dock.view.crosshair == pytest.approx((col[0], row[0]), abs=1e-6)
    click_canvas(canvas, tool, to_canvas(cam[0], cam[1] - 150.0, drone.epsg))
    assert dock.view.crosshair is None and "behind the camera" in dock.message
    click_canvas(canvas, tool, to_canvas(cam[0] + 300.0, cam[1] + 40.0, drone.epsg))
    assert dock.view.crosshair is None and "outside oblique.jpg" in dock.message
    # Above the horizon there is no ground point to click.
    dock.add_pixel(400.0, 10.0)
    assert not dock.points and "No ground" in dock.message


def test_untrusted_photos_and_calibrations_give_messages(dock, canvas, tmp_path):
    bad = tmp_path / "bad.jpg"
    bad.write_bytes(b"\xff\xd8\xff\xe1\xff\xff not a jpeg")
    assert not dock.open_photo(str(bad))
    assert "bad.jpg" in dock.message and dock.current is None
    nogps = write_photo(tmp_path / "nogps.jpg", PhotoSpec(lat=None, lon=None))
    assert dock.open_photo(nogps)
    assert "nogps.jpg cannot be mapped: no GPS position" in dock.message
    dock.add_pixel(100.0, 100.0)
    assert not dock.points and "cannot be mapped" in dock.message
    # A header claiming 60000 × 60000 pixels is refused before decoding.
    data = bytearray(photo_bytes(PhotoSpec()))
    sof = data.index(b"\xff\xc0")
    data[sof + 5:sof + 9] = struct.pack(">HH", 60000, 60000)
    (tmp_path / "bomb").mkdir()
    (tmp_path / "bomb" / "bomb.jpg").write_bytes(bytes(data))
    assert not dock.open_photo(str(tmp_path / "bomb" / "bomb.jpg"))
    assert "too large to show" in dock.message and dock.view.image_size() == (0, 0)
    assert dock.open_folder(str(tmp_path))  # the folder without a GPS position
    garbage = tmp_path / "cal.json"
    garbage.write_text('{"format": "directgeo-calibration", "version": 99}')
    assert not dock.set_calibration_file(str(garbage))
    assert "newer DirectGeo" in dock.message and dock.session.doc is None
    dock.show_map_point(QgsPointXY(0.0, 0.0))
    assert "GPS positions" in dock.message


def test_zoom_about_the_cursor_pan_and_lazy_full_resolution(dock, tmp_path):
    rng = np.random.default_rng(1)
    path = write_photo(tmp_path / "big.jpg", PhotoSpec(
        width=5472, height=3648, grey=rng.integers(40, 220, (456, 684))))
    assert dock.open_photo(path)
    view = dock.view
    assert view.image_size() == (5472, 3648)
    assert view.shown_resolution() == (1368, 912)   # the 1/4 preview
    assert not view.has_full_resolution()
    pos = QPointF(view.width() * 0.3, view.height() * 0.6)
    under = view.view_to_image(pos)
    for _ in range(6):
        wheel = QWheelEvent(pos, QPointF(view.mapToGlobal(pos.toPoint())), QPoint(0, 0),
                            QPoint(0, 120), Qt.MouseButton.NoButton,
                            Qt.KeyboardModifier.NoModifier, Qt.ScrollPhase.NoScrollPhase, False)
        QApplication.sendEvent(view, wheel)
    assert view.view_to_image(pos) == pytest.approx(under, abs=1e-6)
    assert view.scale == pytest.approx(8 * min(view.width() / 5472, view.height() / 3648))
    assert view.wait_for_full_resolution()
    assert view.shown_resolution() == (5472, 3648)
    # A drag pans and adds no point.
    before = view.view_to_image(QPointF(50.0, 50.0))
    QTest.mousePress(view, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier,
                     QPoint(100, 100))
    QApplication.sendEvent(view, QMouseEvent(QEvent.Type.MouseMove, QPointF(140, 130),
                                             Qt.MouseButton.NoButton, Qt.MouseButton.LeftButton,
                                             Qt.KeyboardModifier.NoModifier))
    assert view.cursor().shape() == Qt.CursorShape.ClosedHandCursor
    QTest.mouseRelease(view, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier,
                       QPoint(160, 140))
    after = view.view_to_image(QPointF(50.0, 50.0))
    assert (before[0] - after[0]) * view.scale == pytest.approx(60.0)
    assert (before[1] - after[1]) * view.scale == pytest.approx(40.0)
    assert not dock.points
    view.fit()
    assert view.shown_resolution() == (1368, 912)


@pytest.fixture
def paper_calibration(run_alg, tmp_path):
    sample = os.path.join(ROOT, "sample_data", "paper")
    out = str(tmp_path / "paper.json")
    run_alg("calibrate", {"PHOTOS": sample, "REFERENCE": os.path.join(sample, "reference.geojson"),
                          "METHOD": 1, "PAPER_VIEW": "d=(-π/2, -3π/2, -3π/2) s=(-1, -1, -1) "
                                                    "c=(1, 0, 2)", "OUTPUT": out})
    return sample, out


def test_paper_worked_example_and_calibration_remembered_per_project(
        dock, canvas, qgis_iface, paper_calibration, tmp_path):
    sample, cal = paper_calibration
    assert dock.set_calibration_file(cal)
    entry, _ = QgsProject.instance().readEntry("DirectGeo", "calibration", "")
    assert QgsProject.instance().readPath(entry) == cal
    assert dock.open_photo(os.path.join(sample, "DJI_20221115144415_0107_V.JPG"))
    dock.view.zoom_to(1.0, 2182.0, 2660.0)
    for col, row in ((2142, 2216), (2222, 3113)):   # the paper's A and B (pixels.csv)
        got = click_photo(dock, col, row)
        assert got == pytest.approx((col, row), abs=0.5)
    m = dock.measurement()
    assert dock.points[0].method == "paper"
    assert m.total_grid_m == pytest.approx(10.22, abs=0.05)
    # Near zone 47's central meridian the grid's scale factor is about 0.9996.
    assert m.total_m == pytest.approx(m.total_grid_m / 0.9996, abs=0.002)
    assert dock.points[0].z == pytest.approx(349.388, abs=1e-6)
    dock.view.fit()
    screenshot(dock, "dock_paper_ab.png")

    project_file = str(tmp_path / "project.qgs")
    assert QgsProject.instance().write(project_file)
    QgsProject.instance().clear()
    assert dock.session.doc is None and dock.calibration_edit.text() == ""
    assert QgsProject.instance().read(project_file)
    assert dock.session.calibration_path == cal and dock.session.doc["method"] == "paper"
    other = PhotoDock(qgis_iface)  # a new dock reads it from the project too
    assert other.session.calibration_path == cal
    other.shutdown()
    other.deleteLater()


def test_dem_and_fixed_z_grounds(dock, canvas, flight, tmp_path):
    from virtualdrone import hilly_dem

    from directgeo.adapter.qgis_io import read_dem
    drone, folder, paths, _ = flight
    centre = geodesy.lonlat_to_utm(*drone.flight.origin_lonlat, drone.epsg)
    dem_path = write_dem(tmp_path / "dem.tif", hilly_dem(centre, size_m=600.0, relief_m=15.0,
                                                         base_z=45.0), drone.epsg)
    layer = QgsRasterLayer(dem_path, "dem")
    QgsProject.instance().addMapLayer(layer)
    open_flight(dock, flight, 3)
    click_photo(dock, 600.0, 600.0)
    plane_z = dock.points[0].z
    dock.set_ground(Ground.DEM, layer=layer)
    ground = mapping.GroundSpec(known=Ground.DEM, dem=read_dem(layer, drone.epsg))
    mapper = meta_mapper(paths[3], drone.epsg, ground)
    p = dock.points[0]  # the point is mapped again on the new ground
    xyz, ok, _ = mapper.pixel_to_ground([p.col], [p.row])
    assert ok[0] and (p.x, p.y, p.z) == pytest.approx(tuple(xyz[0]), abs=1e-6)
    assert p.z != pytest.approx(plane_z, abs=0.1)
    assert "DEM dem" in dock.info.toPlainText()
    clicked = click_canvas(canvas, dock_tool(dock), to_canvas(p.x + 3.0, p.y, drone.epsg))
    x, y = to_grid(clicked, drone.epsg)
    col, row, _, _, _ = mapper.ground_to_pixel([[x, y, float(ground.dem.height(x, y))]])
    assert dock.view.crosshair == pytest.approx((col[0], row[0]), abs=1e-6)
    dock.set_ground(Ground.Z, z=42.5)
    assert dock.points[0].z == pytest.approx(42.5)
    assert "fixed Z = 42.50 m" in dock.info.toPlainText()

    # The project remembers the ground, as it does the calibration.
    project = QgsProject.instance()
    project_file = str(tmp_path / "grounds.qgs")
    assert project.write(project_file)
    canvas.stopRendering()
    project.clear()
    assert dock.ground_combo.currentIndex() == Ground.PLANE
    assert project.read(project_file)
    assert dock.ground_combo.currentIndex() == Ground.Z
    assert dock.z_spin.value() == pytest.approx(42.5)
    dock.set_ground(Ground.DEM, layer=project.mapLayersByName("dem")[0])
    assert project.write(project_file)
    canvas.stopRendering()
    project.clear()
    assert project.read(project_file)
    assert dock.ground_combo.currentIndex() == Ground.DEM
    assert dock.dem_combo.currentLayer().name() == "dem"


def test_the_ground_is_remembered_per_folder(dock, canvas, flight, tmp_path):
    drone, folder, paths, _ = flight
    other = tmp_path / "other"
    other.mkdir()
    shutil.copy(paths[0], other)
    open_flight(dock, flight)
    dock.set_ground(Ground.Z, z=42.5)
    assert dock.open_folder(str(other))
    assert dock.ground_combo.currentIndex() == Ground.Z  # none of its own: the last one
    dock.set_ground(Ground.PLANE)
    assert dock.open_folder(folder)
    assert dock.ground_combo.currentIndex() == Ground.Z
    assert dock.session.ground == mapping.GroundSpec(known=Ground.Z, value=42.5)
    assert dock.open_folder(str(other))
    assert dock.session.ground == mapping.GroundSpec()

    # A project saved before the ground was kept per folder: its single entries.
    project = QgsProject.instance()
    canvas.stopRendering()
    project.clear()
    project.writeEntry("DirectGeo", "ground_mode", int(Ground.Z))
    project.writeEntryDouble("DirectGeo", "ground_z", 12.25)
    project_file = str(tmp_path / "old.qgs")
    assert project.write(project_file)
    project.clear()
    assert project.read(project_file)
    assert dock.ground_combo.currentIndex() == Ground.Z
    assert dock.session.ground == mapping.GroundSpec(known=Ground.Z, value=12.25)


def test_map_clicks_in_a_geographic_crs_or_none_and_a_folder_in_another_zone(
        dock, canvas, flight, tmp_path):
    drone, path = open_flight(dock, flight, 0)
    x, y = geodesy.lonlat_to_utm(*drone.flight.origin_lonlat, drone.epsg)
    lon, lat = drone.flight.origin_lonlat
    canvas.setDestinationCrs(QgsCoordinateReferenceSystem("EPSG:4326"))
    dock.show_map_point(QgsPointXY(lon, lat))
    assert dock.target == pytest.approx((x, y), abs=1e-3)

    # A project without a CRS: its numbers are not UTM metres; refused.
    canvas.setDestinationCrs(QgsCoordinateReferenceSystem())
    dock.show_map_point(QgsPointXY(x + 10.0, y))
    assert dock.target == pytest.approx((x, y), abs=1e-3)  # unchanged
    assert "no coordinate reference system" in dock.message
    dock.pick_at(QgsPointXY(x, y))
    assert "no coordinate reference system" in dock.message and dock.current == path
    canvas.setDestinationCrs(CANVAS_CRS)

    # A folder in the next UTM zone: the map point is the same place there.
    click_photo(dock, 600.0, 600.0)
    other = tmp_path / "east"
    other.mkdir()
    write_photo(other / "east.jpg", PhotoSpec(lat=lat, lon=lon + 6.0))
    assert dock.open_folder(str(other))
    assert dock.session.epsg == drone.epsg + 1
    want = geodesy.lonlat_to_utm(lon, lat, drone.epsg + 1)
    assert dock.target == pytest.approx(tuple(float(v) for v in want), abs=1e-3)
    assert not dock.points  # the points of the other grid are gone


def test_messages_tell_off_the_dem_from_the_horizon_and_clear(dock, canvas, flight, tmp_path):
    from virtualdrone import hilly_dem
    drone = flight[0]
    cam = drone.shots[0].position
    lon, lat = geodesy.utm_to_lonlat(cam[0], cam[1], drone.epsg)
    spec = dict(width=800, height=600, lat=lat, lon=lon, abs_alt=110.0, rel_alt=60.0, yaw=0.0,
                roll=0.0)
    oblique = write_photo(tmp_path / "oblique.jpg", PhotoSpec(pitch=-60.0, **spec))
    nadir = write_photo(tmp_path / "nadir.jpg", PhotoSpec(pitch=-90.0, **spec))
    skyward = write_photo(tmp_path / "skyward.jpg", PhotoSpec(pitch=-10.0, **spec))
    small = QgsRasterLayer(write_dem(tmp_path / "small.tif", hilly_dem(
        cam[:2], size_m=100.0, relief_m=1.0, base_z=50.0), drone.epsg), "small")
    away = QgsRasterLayer(write_dem(tmp_path / "away.tif", hilly_dem(
        (cam[0] + 3000.0, cam[1]), size_m=200.0, relief_m=1.0, base_z=50.0), drone.epsg), "away")
    QgsProject.instance().addMapLayers([small, away])

    def footprint_drawn():
        return not dock.overlay.footprint.asGeometry().isEmpty()

    assert dock.open_photo(skyward)  # on the metadata plane: rays above the horizon
    assert "sees the horizon" in dock.message and "DEM" not in dock.message
    dock.set_ground(Ground.DEM, layer=small)
    assert dock.open_photo(oblique)  # its upper rays leave the small DEM: no horizon
    assert "partly off the DEM" in dock.message and "horizon" not in dock.message
    assert footprint_drawn()
    dock.set_ground(Ground.DEM, layer=away)  # the nadir photo lies wholly off it
    assert dock.open_photo(nadir)
    assert "lies off the DEM: no footprint" in dock.message and not footprint_drawn()

    # Old messages go with the ground that brought them, and with Clear.
    dock.set_ground(Ground.PLANE)
    assert dock.message == "" and footprint_drawn()
    assert dock.open_photo(skyward)
    dock.add_pixel(400.0, 10.0)  # above the horizon
    assert "No ground" in dock.message
    dock.clear_points()
    assert dock.message == ""

    # A fixed Z far from the photo's metadata ground (50 m) is flagged.
    assert dock.open_photo(nadir)
    dock.set_ground(Ground.Z, z=60.0)
    assert dock.message == ""
    dock.set_ground(Ground.Z, z=300.0)
    assert "fixed Z (300.00 m) is 250 m from this photo's metadata ground" in dock.message
    # The status line keeps its height whatever it says: the photo does not move.
    height = dock.view.height()
    dock.set_ground(Ground.Z, z=60.0)
    QApplication.processEvents()
    assert dock.message == "" and dock.view.height() == height


def test_save_points_to_a_memory_layer_and_a_geopackage(dock, canvas, flight, tmp_path):
    drone, path = open_flight(dock, flight, 0)
    for col, row in ((300.0, 300.0), (900.0, 700.0)):
        click_photo(dock, col, row)
    layer = dock.save_points(None)
    assert layer.providerType() == "memory" and layer.crs().authid() == "EPSG:%d" % drone.epsg
    symbol = layer.renderer().symbol()   # the ground points' style, not QGIS's random one
    assert symbol.symbolLayer(0).shape() == symbol.symbolLayer(0).decodeShape("cross2")[0]
    assert [f.name() for f in layer.fields()] == [name for name, _ in OWN_FIELDS]
    # The error bar of each point, as core propagates it for that pixel.
    features = list(layer.getFeatures())
    assert len(features) == 2
    for f, p in zip(features, dock.points):
        assert f["photo"] == os.path.basename(path) and f["method"] == "rigorous"
        assert (f["col"], f["row"], f["x"], f["y"], f["z"]) == pytest.approx(
            (p.col, p.row, p.x, p.y, p.z))
        assert (f["lat"], f["lon"], f["range_m"]) == pytest.approx((p.lat, p.lon, p.range_m))
        error = mapping.point_error(dock.session.mapper(path), None, dock.session.ground,
                                    p.col, p.row)
        assert error.h95_m is not None and f["err_h95_m"] == pytest.approx(error.h95_m)
        assert (f["err_major_m"], f["err_minor_m"]) == pytest.approx((error.major_m,
                                                                      error.minor_m))
        g = f.geometry().constGet()
        assert (g.x(), g.y(), g.z()) == pytest.approx((p.x, p.y, p.z))
    # Saving again appends only the points not saved there yet.
    assert dock.save_points(None) is None and layer.featureCount() == 2
    assert "saved already" in dock.message
    click_photo(dock, 1200.0, 900.0)
    assert dock.save_points(None) is layer and layer.featureCount() == 3

    gpkg = str(tmp_path / "points.gpkg")
    saved = dock.save_points(gpkg)
    assert saved.providerType() == "ogr" and saved.featureCount() == 3
    click_photo(dock, 500.0, 400.0)
    dock.save_button.click()  # the GeoPackage chosen once stays the target
    entry, _ = QgsProject.instance().readEntry("DirectGeo", "points_gpkg", "")
    assert QgsProject.instance().readPath(entry) == gpkg
    reread = QgsVectorLayer(gpkg + "|layername=directgeo_points", "r", "ogr")
    assert reread.featureCount() == 4
    assert {name for name, _ in OWN_FIELDS} <= {f.name() for f in reread.fields()}
    assert dock.save_points(str(tmp_path / "no" / "such" / "folder.gpkg")) is None
    assert dock.message.startswith("Cannot create") and "folder.gpkg" in dock.message
    assert dock.gpkg_path == gpkg  # a failed save does not change the target


def test_plugin_gui_and_unload_leave_nothing_behind(qgis_iface, canvas, flight, monkeypatch):
    """The plugin's actions, menu, toolbar, dock and map tools; unload takes
    them all away, canvas items included.  (pytest-qgis's iface lacks the
    remove* methods: they are recorded here.)"""
    menus, removed, docks = [], [], []
    monkeypatch.setattr(qgis_iface, "addPluginToMenu", lambda m, a: menus.append((m, a)),
                        raising=False)
    monkeypatch.setattr(qgis_iface, "removePluginMenu", lambda m, a: removed.append((m, a)),
                        raising=False)
    monkeypatch.setattr(qgis_iface, "removeDockWidget", docks.append, raising=False)
    drone, folder, paths, _ = flight
    scene_items = len(canvas.scene().items())
    main = qgis_iface.mainWindow()
    own_actions = len(main.findChildren(QAction))

    plugin = directgeo.classFactory(qgis_iface)
    plugin.initGui()
    assert len(plugin.actions) == 3 and len(menus) == 3
    assert all(not a.icon().isNull() for a in plugin.actions)
    assert plugin.toolbar.actions() == plugin.actions
    plugin.dock_action.trigger()
    dock = plugin.dock
    assert not dock.isHidden() and plugin.dock_action.isChecked()
    assert dock.open_folder(folder)
    show_flight_area(canvas, drone)
    plugin.map_action.trigger()
    tool = canvas.mapTool()
    assert tool is plugin.tools[plugin.map_action] and plugin.map_action.isChecked()
    cam = drone.shots[0].position
    click_canvas(canvas, tool, to_canvas(cam[0] + 5.0, cam[1] + 5.0, drone.epsg))
    assert dock.view.crosshair is not None
    click_photo(dock, 800.0, 800.0)
    plugin.pick_action.trigger()
    assert canvas.mapTool() is plugin.tools[plugin.pick_action]
    assert not plugin.map_action.isChecked()
    cam = drone.shots[3].position
    click_canvas(canvas, canvas.mapTool(), to_canvas(cam[0], cam[1], drone.epsg))
    assert dock.current == paths[3]
    assert len(canvas.scene().items()) > scene_items

    dock.close()  # closing the dock ends its tools and unchecks its action
    assert canvas.mapTool() is None and not plugin.dock_action.isChecked()
    plugin.dock_action.trigger()
    assert not dock.isHidden()

    toolbar, actions = plugin.toolbar, list(plugin.actions)
    plugin.unload()
    flush_deletes()
    assert len(canvas.scene().items()) == scene_items
    assert len(docks) == 1 and docks[0] is dock and sip.isdeleted(dock)
    assert sip.isdeleted(toolbar) and all(sip.isdeleted(a) for a in actions)
    assert removed == menus
    assert len(main.findChildren(QAction)) == own_actions
    assert not [d for d in main.findChildren(QDockWidget)
                if d.objectName() == "DirectGeoPhotoDock"]
    assert not [t for t in main.findChildren(QToolBar) if t.objectName() == "DirectGeoToolbar"]
    assert canvas.mapTool() is None
    plugin.unload()  # twice is harmless


def test_the_dock_is_a_tab_beside_a_right_processing_toolbox_and_fits_a_screen(
        qgis_iface, canvas, monkeypatch):
    main = qgis_iface.mainWindow()
    if not isinstance(main, QMainWindow):
        pytest.skip("pytest-qgis's main window is no QMainWindow")
    toolbox = QDockWidget("Processing Toolbox", main)
    toolbox.setObjectName("ProcessingToolbox")
    main.addDockWidget(Qt.DockWidgetArea.RightDockWidgetArea, toolbox)
    tabified, added = [], []
    monkeypatch.setattr(qgis_iface, "addTabifiedDockWidget",
                        lambda *a: tabified.append(a), raising=False)
    monkeypatch.setattr(qgis_iface, "addDockWidget", lambda *a: added.append(a), raising=False)
    for name in ("removeDockWidget", "addPluginToMenu", "removePluginMenu"):
        monkeypatch.setattr(qgis_iface, name, lambda *a: None, raising=False)
    plugin = directgeo.classFactory(qgis_iface)
    plugin.initGui()
    try:
        dock = plugin._ensure_dock()
        assert tabified and tabified[0][1] is dock and tabified[0][2] == ["ProcessingToolbox"]
        assert not added
        # All sections shown, the dock still fits a small screen's height.
        dock.here_label.show()
        dock.here_list.show()
        assert dock.minimumSizeHint().height() <= 500
        # A Results Viewer docked under it joins its tabs when it first opens.
        viewer = QDockWidget("Results Viewer", main)
        viewer.setObjectName("ResultsViewer")
        main.addDockWidget(Qt.DockWidgetArea.RightDockWidgetArea, viewer)
        main.addDockWidget(Qt.DockWidgetArea.RightDockWidgetArea, dock)  # as QGIS would
        main.tabifyDockWidget(toolbox, dock)
        main.show()
        QApplication.processEvents()
        plugin._give_room(dock)
        assert viewer in main.tabifiedDockWidgets(dock)
        main.hide()
        viewer.deleteLater()
        # A floating toolbox: the dock goes alone on the right.
        plugin.dock = None
        toolbox.setFloating(True)
        other = plugin._ensure_dock()
        assert added and added[0][1] is other and len(tabified) == 1
        plugin.dock = dock
        other.shutdown()
        other.deleteLater()
    finally:
        plugin.unload()
        toolbox.deleteLater()
        flush_deletes()


def test_the_photo_gets_the_room_and_the_tabs_follow_the_last_action(dock, canvas, flight):
    # A right dock of a 1280 x 800 QGIS window (toolbox tabified, two
    # toolbar rows) is about 340 x 600 px.
    drone, path = open_flight(dock, flight)
    dock.resize(340, 600)
    QApplication.processEvents()
    assert dock.view.height() >= 380
    hint = dock.minimumSizeHint()
    assert hint.height() <= 360 and hint.width() <= 330   # every tab in sight, elided
    click_photo(dock, 1000, 800)
    assert dock.results.currentIndex() == 0 and dock.points
    show_flight_area(canvas, drone)
    centre = to_canvas(dock.points[0].x, dock.points[0].y, drone.epsg)
    dock.show_map_point(centre)
    assert dock.results.currentIndex() == dock.results.here_index
    assert dock.results.tabText(dock.results.here_index) == \
        "Photos here (%d)" % dock.here_list.count() and dock.here_list.count() >= 1
    height = dock.view.height()
    dock.clear_points()  # the message line empties, the photo keeps its size
    QApplication.processEvents()
    assert dock.message == "" and dock.view.height() == height
    assert dock.results.tabText(dock.results.here_index) == "Photos here"
    # The control points' table gets room while its tab is open, then gives it back.
    dock.results.setCurrentWidget(dock.control.panel)
    assert dock.results.height() >= 0.4 * (dock.results.height() + dock.view.height())
    dock.results.setCurrentIndex(0)
    assert dock.view.height() >= 380
    # A message longer than the status line's two lines is cut there, whole
    # in the tooltip and in ``message``.
    long = " ".join(["a long message"] * 40)
    dock.status.say(long, "warning")
    assert dock.status.text().endswith("…") and len(dock.status.text()) < len(long)
    assert dock.message == long and dock.status.toolTip() == long
    # The ground row shows only the chosen mode's widget.
    row = dock.ground_chooser
    dock.set_ground(Ground.Z, z=12.0)
    assert dock.z_spin.isVisibleTo(row) and not dock.dem_combo.isVisibleTo(row)
    dock.set_ground(Ground.PLANE)
    assert not dock.z_spin.isVisibleTo(row) and not dock.dem_combo.isVisibleTo(row)


def test_class_factory_without_iface_still_registers_processing(qgis_processing):
    plugin = directgeo.classFactory(None)
    plugin.initProcessing()
    plugin.unload()
