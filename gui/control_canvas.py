"""What the control points add on the map canvas (the points themselves
are the layer's): where the mapping predicts a half-made point, the selected
point, and the residual vectors after a calibration.  Given in a UTM grid
``epsg``, drawn in the canvas CRS."""

from qgis.core import QgsCsException, QgsGeometry, QgsPointXY
from qgis.gui import QgsRubberBand, QgsVertexMarker
from qgis.PyQt.QtGui import QColor

from ..adapter import compat, qgis_io

PREDICTED_COLOR = QColor(0, 200, 230)
SELECTED_COLOR = QColor(255, 230, 0)
VECTOR_COLOR = QColor(230, 30, 200)


class ControlCanvas:
    def __init__(self, canvas):
        self.canvas = canvas
        self.predicted = self._marker(QgsVertexMarker.IconType.ICON_CROSS, PREDICTED_COLOR)
        self.selected = self._marker(QgsVertexMarker.IconType.ICON_BOX, SELECTED_COLOR)
        self.vectors = QgsRubberBand(canvas, compat.LINE_GEOMETRY)
        self.vectors.setColor(VECTOR_COLOR)
        self.vectors.setWidth(2)

    def _marker(self, icon, color):
        marker = QgsVertexMarker(self.canvas)
        marker.setIconType(icon)
        marker.setColor(color)
        marker.setIconSize(18)
        marker.setPenWidth(3)
        marker.hide()
        return marker

    def to_canvas(self, epsg, x, y):
        """A grid point in canvas coordinates, or None outside the canvas
        CRS's reach."""
        ct = qgis_io.transform(qgis_io.utm_crs(epsg), self.canvas.mapSettings().destinationCrs(),
                               None)
        try:
            return ct.transform(QgsPointXY(float(x), float(y)))
        except QgsCsException:
            return None

    def _place(self, marker, epsg, xy):
        p = None if epsg is None or xy is None else self.to_canvas(epsg, *xy)
        if p is None:
            marker.hide()
        else:
            marker.setCenter(p)
            marker.show()

    def set_predicted(self, epsg, xy):
        self._place(self.predicted, epsg, xy)

    def set_selected(self, epsg, xy):
        self._place(self.selected, epsg, xy)

    def set_vectors(self, epsg, lines):
        """Lines ``[((x0, y0), (x1, y1))]`` in the grid ``epsg``."""
        self.vectors.reset(compat.LINE_GEOMETRY)
        mapped = []
        for a, b in lines:
            pa, pb = self.to_canvas(epsg, *a), self.to_canvas(epsg, *b)
            if pa is not None and pb is not None:
                mapped.append([pa, pb])
        if mapped:
            self.vectors.setToGeometry(QgsGeometry.fromMultiPolylineXY(mapped))

    def remove(self):
        scene = self.canvas.scene()
        for item in (self.predicted, self.selected, self.vectors):
            scene.removeItem(item)
