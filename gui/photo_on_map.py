"""The open photo drawn on the map canvas, semi-transparent, under the
markers: a quick look at how well it sits on an orthophoto before and after
calibrating.

A mesh of MESH × MESH image points is mapped to the ground by the photo's
mapper (the calibration and the ground in use) and each mesh cell of the
photo's downscaled preview is drawn through the projective transform of its
four corners (``QTransform.quadToQuad``): exact at the nodes, close between
them.  Cells whose corners miss the ground are left out.  It is a canvas
item, never a layer: a project saved with it shows nothing unavailable.

Pixels are DirectGeo's (col right, row down from the image's top-left
corner); the mesh's ground points are in the session's UTM grid, kept in
the canvas CRS for drawing."""

import numpy as np
from qgis.core import QgsCsException, QgsPointXY, QgsRectangle
from qgis.gui import QgsMapCanvasItem
from qgis.PyQt.QtCore import QPointF, QRectF
from qgis.PyQt.QtGui import QPainterPath, QPolygonF, QTransform

from ..adapter import qgis_io
from ..core.errors import DirectGeoError

MESH = 17          # nodes per side
OPACITY = 0.6


class PhotoOnMap(QgsMapCanvasItem):
    """``show(image, mapper, epsg)`` draws ``image`` (the photo's preview, of
    any size) where ``mapper`` puts the photo; ``hide_photo()`` removes it."""

    def __init__(self, canvas):
        super().__init__(canvas)
        self._canvas = canvas
        self.setZValue(-10)                 # under the dock's markers and bands
        self._image = None
        self._nodes_map = None              # (MESH, MESH, 2) canvas-CRS points, NaN: none
        self._size = (0, 0)                 # full image (width, height)
        canvas.destinationCrsChanged.connect(self._reproject)
        self._grid_nodes = None
        self._epsg = None
        self.hide()

    def show_photo(self, image, mapper, epsg: int, size) -> bool:
        """Map the mesh of the photo of full ``size`` (width, height) and draw
        ``image`` on it; False (nothing drawn) when no cell meets the ground."""
        width, height = size
        col, row = np.meshgrid(np.linspace(0.0, width, MESH), np.linspace(0.0, height, MESH))
        try:
            xyz, ok, _ = mapper.pixel_to_ground(col.ravel(), row.ravel())
        except DirectGeoError:
            self.hide_photo()
            return False
        grid = np.where(ok[:, None], np.asarray(xyz, dtype=float)[:, :2], np.nan)
        self._image, self._size, self._epsg = image, (width, height), epsg
        self._grid_nodes = grid.reshape(MESH, MESH, 2)
        self._reproject()
        return bool(np.isfinite(self._nodes_map).all(axis=2).any())

    def hide_photo(self):
        self._image = self._nodes_map = self._grid_nodes = None
        self.hide()

    def _reproject(self):
        if self._grid_nodes is None:
            return
        ct = qgis_io.transform(qgis_io.utm_crs(self._epsg),
                               self._canvas.mapSettings().destinationCrs(), None)
        nodes = np.full(self._grid_nodes.shape, np.nan)
        for (i, j), _ in np.ndenumerate(self._grid_nodes[:, :, 0]):
            x, y = self._grid_nodes[i, j]
            if np.isfinite(x) and np.isfinite(y):
                try:
                    p = ct.transform(QgsPointXY(float(x), float(y)))
                except QgsCsException:
                    continue
                nodes[i, j] = (p.x(), p.y())
        self._nodes_map = nodes
        good = nodes[np.isfinite(nodes).all(axis=2)]
        if not len(good):
            self.hide()
            return
        self.setRect(QgsRectangle(good[:, 0].min(), good[:, 1].min(), good[:, 0].max(),
                                  good[:, 1].max()))
        self.show()
        self.update()

    def cell_transform(self, i: int, j: int):
        """The transform of mesh cell (row i, column j) from preview pixels to
        item coordinates, and the cell's outline there; None off the ground."""
        quad = [self._nodes_map[a, b] for a, b in ((i, j), (i, j + 1), (i + 1, j + 1),
                                                   (i + 1, j))]
        if not all(np.isfinite(q).all() for q in quad):
            return None
        target = QPolygonF([self.toCanvasCoordinates(QgsPointXY(*q)) - self.pos()
                            for q in quad])
        sx = self._image.width() / self._size[0]
        sy = self._image.height() / self._size[1]
        xs = np.linspace(0.0, self._size[0], MESH) * sx
        ys = np.linspace(0.0, self._size[1], MESH) * sy
        source = QPolygonF([QPointF(xs[j], ys[i]), QPointF(xs[j + 1], ys[i]),
                            QPointF(xs[j + 1], ys[i + 1]), QPointF(xs[j], ys[i + 1])])
        transform = QTransform()
        if not QTransform.quadToQuad(source, target, transform):
            return None
        return transform, target, QRectF(xs[j], ys[i], xs[j + 1] - xs[j], ys[i + 1] - ys[i])

    def image_to_item(self, col: float, row: float):
        """Where the full-image pixel (col, row) is drawn, in item
        coordinates (None: its cell is off the ground) — what ``paint`` does."""
        step_c, step_r = self._size[0] / (MESH - 1), self._size[1] / (MESH - 1)
        j, i = min(int(col // step_c), MESH - 2), min(int(row // step_r), MESH - 2)
        cell = self.cell_transform(i, j)
        if cell is None:
            return None
        sx = self._image.width() / self._size[0]
        sy = self._image.height() / self._size[1]
        return cell[0].map(QPointF(col * sx, row * sy))

    def paint(self, painter, option=None, widget=None):
        if self._image is None or self._nodes_map is None:
            return
        painter.setOpacity(OPACITY)
        for i in range(MESH - 1):
            for j in range(MESH - 1):
                cell = self.cell_transform(i, j)
                if cell is None:
                    continue
                transform, outline, source = cell
                path = QPainterPath()
                path.addPolygon(outline)
                painter.save()
                painter.setClipPath(path)
                painter.setTransform(transform, True)
                painter.drawImage(source, self._image, source)
                painter.restore()

    def remove(self):
        self._canvas.destinationCrsChanged.disconnect(self._reproject)
        self._canvas.scene().removeItem(self)
