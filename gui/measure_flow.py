"""The photo dock's measurement: clicks on the photo become ground points
(``PhotoSession.pixel_point``), drawn on the photo and the map, measured
(``core.measurement``) and saved to a point layer (``PointsWriter``).

Its messages go through ``say(text, level)``; ``changed(centre)`` tells
the dock to show the new state (``centre``: reveal the last point on the
map)."""

import math
import os

from qgis.PyQt.QtCore import QObject, pyqtSignal
from qgis.PyQt.QtWidgets import QFileDialog

from ..adapter.messages import translate, user_message
from ..core.errors import DirectGeoError
from ..core.measurement import MeasurementModel
from .points_layer import PointsWriter

CLOSE_TOLERANCE_PX = 8.0   # a click this near the first point closes the polygon


class MeasureFlow(QObject):
    """Points clicked in the photos of ``session``, marked in ``view`` and on
    ``overlay``; saved where ``entries`` (the project) remembers."""

    changed = pyqtSignal(bool)

    def __init__(self, session, view, overlay, entries, say, parent=None):
        super().__init__(parent)
        self.session, self.view, self.overlay, self.entries = session, view, overlay, entries
        self.say = say
        self.model = MeasurementModel()   # of GroundPoint, in click order
        self.writer = PointsWriter(translate("PhotoDock", "DirectGeo points"))
        self._saved = {}                  # destination (GeoPackage path or None) → points saved
        self.gpkg_path = None             # GeoPackage the points go to (None: a memory layer)

    @property
    def points(self):
        return self.model.points

    # -- clicks ------------------------------------------------------------------
    def add_pixel(self, path: str, col: float, row: float):
        """A click at (col, row) of the photo ``path``: its ground point joins
        the measurement (a click on its first point closes the polygon; one
        after closing starts a new measurement)."""
        if self._is_on_first_point(path, col, row):
            self.close()
            return
        try:
            point = self.session.pixel_point(path, col, row)
        except DirectGeoError as err:
            self.say(translate("PhotoDock", "{0} cannot be mapped: {1}").format(
                os.path.basename(path), user_message(err)), "error")
            return
        if point is None:
            self.say(translate("PhotoDock", "No ground at col {0:.1f}, row {1:.1f}: the ray passes "
                               "above the horizon, beyond the range or off the DEM.").format(
                col, row), "warning")
            return
        self.model.add(point)
        self.say("")
        self._show(path, centre=True)

    def _is_on_first_point(self, path, col, row) -> bool:
        points = self.points
        if len(points) < 3 or self.model.closed or points[0].path != path:
            return False
        first = self.view.image_to_view(points[0].col, points[0].row)
        here = self.view.image_to_view(col, row)
        return math.hypot(first.x() - here.x(), first.y() - here.y()) <= CLOSE_TOLERANCE_PX

    def close(self, path=None):
        if not self.model.close():
            self.say(translate("PhotoDock", "A polygon needs three points."), "warning")
            return
        self._show(path, centre=False)

    def undo(self, path=None):
        self.model.undo()
        self._show(path, centre=False)

    def clear(self, path=None):
        self.model.clear()
        self._show(path, centre=False)

    def remap(self, path) -> int:
        """Map the points again (the calibration or the ground changed);
        returns how many were dropped because their rays miss now."""
        kept = []
        for p in self.points:
            try:
                q = self.session.pixel_point(p.path, p.col, p.row)
            except DirectGeoError:
                q = None
            if q is not None:
                kept.append(q)
        dropped = len(self.points) - len(kept)
        self.model.replace(kept)
        self._show(path, centre=False)
        return dropped

    # -- drawing -----------------------------------------------------------------
    def _show(self, path, centre: bool):
        self.overlay.set_points([(p.x, p.y) for p in self.points], self.model.closed)
        last = self.points[-1] if self.points else None
        self.overlay.set_ellipse(None if last is None or last.err_major_m is None else (
            last.x, last.y, last.err_major_m, last.err_minor_m, last.err_azimuth_deg))
        self.mark(path)
        self.changed.emit(centre)

    def mark(self, path):
        """The points of the photo ``path`` in the view, numbered as in the
        measurement; joined when the whole measurement is on this photo."""
        marks = [(p.col, p.row, str(i + 1)) for i, p in enumerate(self.points)
                 if p.path == path]
        self.view.set_marks(marks, closed=self.model.closed, joined=len(marks) == len(self.points))

    # -- saving ------------------------------------------------------------------
    def choose_gpkg_and_save(self, parent, start_folder: str):
        path, _ = QFileDialog.getSaveFileName(
            parent, translate("PhotoDock", "GeoPackage for the points"),
            self.gpkg_path or start_folder,
            translate("PhotoDock", "GeoPackage (*.gpkg)"),
            options=QFileDialog.Option.DontConfirmOverwrite)  # points are appended
        if not path:
            return None
        if not path.lower().endswith(".gpkg"):
            path += ".gpkg"
        return self.save(path)

    def save(self, gpkg_path=None):
        """Append the points not yet saved there to the GeoPackage
        ``gpkg_path`` (remembered in the project for the next saves) or, when
        None, to a memory layer; returns the layer, or None (the reason said)."""
        if not self.points:
            return None
        saved = self._saved.setdefault(gpkg_path, set())
        new = [p for p in self.points if p not in saved]
        if not new:
            self.say(translate("PhotoDock", "These points are saved already."))
            return None
        try:
            layer = self.writer.append(new, gpkg_path)
        except DirectGeoError as err:
            self.say(user_message(err), "error")
            return None
        if gpkg_path != self.gpkg_path:
            self.gpkg_path = gpkg_path
            self.entries.set_points_gpkg(gpkg_path)
        saved.update(new)
        self.say(translate("PhotoDock", "{0} point(s) appended to {1}.").format(
            len(new), layer.name()))
        return layer
