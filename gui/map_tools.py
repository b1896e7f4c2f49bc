"""Map tools of the photo dock: a click on the canvas, handed on as a map
point in the canvas CRS (the dock knows what to do with it)."""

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
