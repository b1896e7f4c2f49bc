"""Map tools of the photo dock: a click on the canvas, handed on as a map
point in the canvas CRS (the dock knows what to do with it)."""

import math

from qgis.core import QgsPointXY
from qgis.gui import QgsMapTool
from qgis.PyQt.QtCore import Qt, pyqtSignal
from qgis.PyQt.QtGui import QCursor


class ClickTool(QgsMapTool):
    """Emits ``clicked(point)`` — canvas CRS — on each left click; the cursor
    says which tool is active."""

    clicked = pyqtSignal(QgsPointXY)

    def __init__(self, canvas, cursor_shape=Qt.CursorShape.CrossCursor):
        super().__init__(canvas)
        self.setCursor(QCursor(cursor_shape))

    def canvasReleaseEvent(self, event):
        if event.button() == Qt.MouseButton.LeftButton:
            self.clicked.emit(QgsPointXY(event.mapPoint()))


class SnapClickTool(QgsMapTool):
    """Emits ``clicked(point, z)`` — canvas CRS — on each left click, snapped
    as the project's snapping settings say (off: the clicked point); ``z`` is
    the snapped vertex's Z when it has one, else NaN."""

    clicked = pyqtSignal(QgsPointXY, float)

    def __init__(self, canvas):
        super().__init__(canvas)
        self.setCursor(QCursor(Qt.CursorShape.CrossCursor))

    def canvasReleaseEvent(self, event):
        if event.button() != Qt.MouseButton.LeftButton:
            return
        point = QgsPointXY(event.snapPoint())
        self.clicked.emit(point, snapped_z(event.mapPointMatch()))


def snapped_z(match) -> float:
    """The Z of the vertex a snapping ``match`` found (NaN: none, or 2D)."""
    if not match.isValid() or not match.hasVertex() or match.layer() is None:
        return math.nan
    feature = match.layer().getFeature(match.featureId())
    vertex = feature.geometry().vertexAt(match.vertexIndex()) if feature.hasGeometry() else None
    return vertex.z() if vertex is not None and vertex.is3D() else math.nan
