"""What the photo dock draws on the map canvas.

Everything is given in the UTM grid of the dock's session (``epsg``) and
kept there; it is re-projected to the canvas CRS — the project CRS, whatever
it is — when drawn and again whenever the canvas CRS changes.
"""

import numpy as np
from qgis.core import (
    QgsCoordinateReferenceSystem,
    QgsCoordinateTransform,
    QgsCsException,
    QgsGeometry,
    QgsPointXY,
    QgsProject,
    QgsRectangle,
)
from qgis.gui import QgsRubberBand, QgsVertexMarker
from qgis.PyQt.QtGui import QColor

from ..adapter import compat

FOOTPRINT_COLOR = QColor(255, 140, 0)
CAMERA_COLOR = QColor(60, 111, 180)
POINT_COLOR = QColor(217, 65, 59)
MEASURE_COLOR = QColor(255, 210, 0)
TARGET_COLOR = QColor(0, 200, 230)


class CanvasOverlay:
    """The open photo's footprint, camera and heading; the clicked ground
    points with their measurement line or polygon; the last clicked point;
    the map point of the map → photo tool.  ``remove()`` takes every item
    off the canvas for good."""

    def __init__(self, canvas):
        self.canvas = canvas
        self._epsg = None
        self._photo = None       # (footprint ring, camera xy, heading polylines)
        self._points = []        # ground points [(x, y)]
        self._closed = False
        self._target = None      # map → photo point (x, y)
        self._ellipse = None     # the last point's 95 % ellipse (x, y, major, minor, azimuth)
        self.removed = False

        self.footprint = QgsRubberBand(canvas, compat.POLYGON_GEOMETRY)
        self.footprint.setStrokeColor(FOOTPRINT_COLOR)
        self.footprint.setFillColor(QColor(255, 140, 0, 40))
        self.footprint.setWidth(2)
        self.heading = QgsRubberBand(canvas, compat.LINE_GEOMETRY)
        self.heading.setColor(CAMERA_COLOR)
        self.heading.setWidth(2)
        self.camera = self._marker(QgsVertexMarker.IconType.ICON_CIRCLE, CAMERA_COLOR, 12)
        self.camera.setFillColor(QColor(220, 232, 247))
        self.measure_line = QgsRubberBand(canvas, compat.LINE_GEOMETRY)
        self.measure_line.setColor(MEASURE_COLOR)
        self.measure_line.setWidth(2)
        self.measure_area = QgsRubberBand(canvas, compat.POLYGON_GEOMETRY)
        self.measure_area.setStrokeColor(MEASURE_COLOR)
        self.measure_area.setFillColor(QColor(255, 210, 0, 60))
        self.measure_area.setWidth(2)
        self.points = QgsRubberBand(canvas, compat.POINT_GEOMETRY)
        self.points.setIcon(QgsRubberBand.IconType.ICON_CIRCLE)
        self.points.setIconSize(9)
        self.points.setColor(POINT_COLOR)
        self.points.setFillColor(POINT_COLOR)
        self.last_point = self._marker(QgsVertexMarker.IconType.ICON_CROSS, POINT_COLOR, 18)
        self.ellipse = QgsRubberBand(canvas, compat.POLYGON_GEOMETRY)
        self.ellipse.setStrokeColor(POINT_COLOR)
        self.ellipse.setFillColor(QColor(217, 65, 59, 30))
        self.ellipse.setWidth(1)
        self.target = self._marker(QgsVertexMarker.IconType.ICON_X, TARGET_COLOR, 16)
        canvas.destinationCrsChanged.connect(self.redraw)

    def _marker(self, icon, color, size):
        marker = QgsVertexMarker(self.canvas)
        marker.setIconType(icon)
        marker.setColor(color)
        marker.setIconSize(size)
        marker.setPenWidth(3)
        marker.hide()
        return marker

    def _bands(self):
        polygon, line = (compat.POLYGON_GEOMETRY,
                         compat.LINE_GEOMETRY)
        return ((self.footprint, polygon), (self.heading, line), (self.measure_line, line),
                (self.measure_area, polygon), (self.ellipse, polygon),
                (self.points, compat.POINT_GEOMETRY))

    def items(self):
        return [self.footprint, self.heading, self.camera, self.measure_line,
                self.measure_area, self.ellipse, self.points, self.last_point, self.target]

    # -- content --------------------------------------------------------------
    def set_epsg(self, epsg: int):
        """The grid of everything given from now on; what was drawn in another
        grid is cleared."""
        if epsg != self._epsg:
            self._epsg = epsg
            self._photo, self._points, self._target, self._ellipse = None, [], None, None
            self.redraw()

    def set_photo(self, footprint_xy, camera_xy, heading):
        """The open photo: footprint ring (K, 2+) or None, camera (x, y) and
        heading polylines (``core.measure.heading_arrow``) or None."""
        self._photo = (footprint_xy, camera_xy, heading)
        self.redraw()

    def clear_photo(self):
        self._photo = None
        self.redraw()

    def set_points(self, points_xy, closed: bool):
        """The clicked ground points, joined in order (a polygon when closed)."""
        self._points = [(float(p[0]), float(p[1])) for p in points_xy]
        self._closed = closed
        self.redraw()

    def set_ellipse(self, ellipse):
        """The last point's 95 % error ellipse ``(x, y, major_m, minor_m,
        azimuth_deg)`` — azimuth of the major axis clockwise from grid north —
        or None."""
        self._ellipse = ellipse
        self.redraw()

    def set_target(self, xy):
        """The map point of the map → photo tool, or None."""
        self._target = None if xy is None else (float(xy[0]), float(xy[1]))
        self.redraw()

    def clear(self):
        self._photo, self._points, self._target, self._ellipse = None, [], None, None
        self.redraw()

    def remove(self):
        """Take every item off the canvas for good; the overlay then draws
        nothing."""
        self.canvas.destinationCrsChanged.disconnect(self.redraw)
        scene = self.canvas.scene()
        for item in self.items():
            scene.removeItem(item)
        self.footprint = self.heading = self.camera = self.measure_line = None
        self.measure_area = self.points = self.last_point = self.target = None
        self.ellipse = None
        self.removed = True

    # -- drawing --------------------------------------------------------------
    def transform(self):
        """UTM grid → canvas CRS."""
        return QgsCoordinateTransform(QgsCoordinateReferenceSystem("EPSG:%d" % self._epsg),
                                      self.canvas.mapSettings().destinationCrs(),
                                      QgsProject.instance().transformContext())

    def to_canvas(self, x: float, y: float) -> QgsPointXY:
        """A grid point in canvas coordinates (raises QgsCsException)."""
        return self.transform().transform(QgsPointXY(x, y))

    def reveal(self, points_xy):
        """Pan the map to the grid points when none of them is in view (the
        scale stays: the user chose it)."""
        if self._epsg is None:
            return
        try:
            mapped = [self.to_canvas(float(x), float(y)) for x, y in points_xy]
        except QgsCsException:
            return
        extent = self.canvas.extent()
        if not mapped or any(extent.contains(p) for p in mapped):
            return
        box = QgsRectangle(mapped[0], mapped[0])
        for p in mapped[1:]:
            box.combineExtentWith(p.x(), p.y())
        self.canvas.setCenter(box.center())
        self.canvas.refresh()

    def redraw(self):
        if self.removed:
            return
        for band, kind in self._bands():
            band.reset(kind)
        for marker in (self.camera, self.last_point, self.target):
            marker.hide()
        if self._epsg is None:
            return
        ct = self.transform()
        try:
            self._draw_photo(ct)
            self._draw_points(ct)
            self._draw_ellipse(ct)
            if self._target is not None:
                self._show_marker(self.target, ct, self._target)
        except QgsCsException:
            pass  # outside the canvas CRS's area of use: nothing sensible to draw

    def _draw_photo(self, ct):
        if self._photo is None:
            return
        ring, camera, heading = self._photo
        if ring is not None:
            geometry = QgsGeometry.fromPolygonXY([[QgsPointXY(float(x), float(y))
                                                   for x, y in _closed_ring(ring)]])
            geometry.transform(ct)
            self.footprint.setToGeometry(geometry)
        if heading is not None:
            geometry = QgsGeometry.fromMultiPolylineXY(
                [[QgsPointXY(float(x), float(y)) for x, y in line] for line in heading])
            geometry.transform(ct)
            self.heading.setToGeometry(geometry)
        if camera is not None:
            self._show_marker(self.camera, ct, camera)

    def _draw_points(self, ct):
        if not self._points:
            return
        mapped = [ct.transform(QgsPointXY(x, y)) for x, y in self._points]
        for i, p in enumerate(mapped):
            self.points.addPoint(p, i == len(mapped) - 1)  # update (and show) once
        if self._closed and len(mapped) > 2:
            self.measure_area.setToGeometry(QgsGeometry.fromPolygonXY([mapped + mapped[:1]]))
        elif len(mapped) > 1:
            self.measure_line.setToGeometry(QgsGeometry.fromPolylineXY(mapped))
        self.last_point.setCenter(mapped[-1])
        self.last_point.show()

    def _draw_ellipse(self, ct):
        if self._ellipse is None:
            return
        x, y, major, minor, azimuth_deg = self._ellipse
        t = np.linspace(0.0, 2.0 * np.pi, 73)
        a = np.radians(azimuth_deg)
        # The major axis along (sin a, cos a) — clockwise from north —, the minor across.
        ex = x + major * np.cos(t) * np.sin(a) + minor * np.sin(t) * np.cos(a)
        ey = y + major * np.cos(t) * np.cos(a) - minor * np.sin(t) * np.sin(a)
        geometry = QgsGeometry.fromPolygonXY([[QgsPointXY(float(u), float(v))
                                               for u, v in zip(ex, ey)]])
        geometry.transform(ct)
        self.ellipse.setToGeometry(geometry)

    @staticmethod
    def _show_marker(marker, ct, xy):
        marker.setCenter(ct.transform(QgsPointXY(float(xy[0]), float(xy[1]))))
        marker.show()


def _closed_ring(ring):
    pts = [(p[0], p[1]) for p in ring]
    return pts + pts[:1] if pts and pts[0] != pts[-1] else pts
