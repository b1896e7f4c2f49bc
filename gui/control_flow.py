"""The photo dock's control points: made by a click in the photo and one on
the map (either first), edited through the layer's edit buffer
(``gui.control_points``), shown in the photo, on the map and in the
``ControlPanel`` table with their residuals, and used to calibrate the
camera (``directgeo:calibrate``, run by ``gui.calibrate_task``).

Predicted positions make picking confirming: a map click first puts a
crosshair where that ground point should be in the open photo; a photo
click first marks where it should be on the map — both with the mapping in
use (the calibration loaded, or the metadata alone).

Pixels are DirectGeo's (col right, row down from the photo's top-left
corner); ground points are in the session's UTM grid."""

import math
import os

from qgis.PyQt import sip
from qgis.PyQt.QtCore import QObject, pyqtSignal

from ..adapter.messages import translate, user_message
from ..core.codes import PixelStatus
from ..core.errors import DirectGeoError
from ..core.io.photos import photo_key
from .control_canvas import ControlCanvas
from .control_points import ControlPoints, create_layer, is_control_layer, new_layer_path

EXISTING_POINT_PX = 10.0   # a map click this near a control point takes its ground point


class ControlFlow(QObject):
    """Control points of the photos of ``session`` (see the module
    docstring).  ``current()`` is the open photo's path (or None);
    messages go through ``say``; ``changed`` after every change of the rows,
    the selection or the half-made point."""

    changed = pyqtSignal()

    def __init__(self, session, canvas, view, map_target, current, say, parent=None):
        super().__init__(parent)
        self.session, self.canvas, self.view = session, canvas, view
        self.map_target, self.current, self.say = map_target, current, say
        self.items = ControlCanvas(canvas)
        self._layer = None        # the chosen layer
        self.points = None        # its ControlPoints, once the session has a grid
        self.pending = None       # ("photo", path, col, row) or ("map", xyz, gcp_id)
        self.selected = None      # fid
        self.residuals = {}       # fid → (metres, pixels) under the mapping in use
        self.loo_m = {}           # fid → leave-one-photo-out error of the last calibration
        self.summary = ""

    # -- the layer ---------------------------------------------------------------
    @property
    def layer(self):
        return self._layer

    def set_layer(self, layer) -> bool:
        """Use ``layer`` (None: none); a layer without the fields is refused.
        Its rows are read once the session has a grid."""
        self._disconnect()
        self.points, self.pending, self.selected, self.loo_m = None, None, None, {}
        if layer is not None and not is_control_layer(layer):
            self.say(translate("PhotoDock", "{0} is not a control-point layer (fields photo, "
                               "col, row).").format(layer.name()), "error")
            layer = None
        self._layer = layer
        if layer is not None:
            layer.layerModified.connect(self.refresh)
            if self.session.epsg is not None:
                self.points = ControlPoints(layer, self.session.epsg)
        self.refresh()
        return layer is not None

    def _disconnect(self):
        if self._layer is not None and not sip.isdeleted(self._layer):
            self._layer.layerModified.disconnect(self.refresh)
        self._layer = None

    def new_layer(self):
        """A new control-point GeoPackage in the photos' folder, in use at once."""
        if self.session.folder is None or self.session.epsg is None:
            self.say(translate("PhotoDock", "Open a folder of photos with GPS positions first."),
                     "warning")
            return None
        path = new_layer_path(self.session.folder)
        try:
            layer = create_layer(path, self.session.epsg,
                                 translate("PhotoDock", "DirectGeo control points"))
        except DirectGeoError as err:
            self.say(user_message(err), "error")
            return None
        self.set_layer(layer)
        self.say(translate("PhotoDock", "New control-point layer {0}.").format(path))
        return layer

    # -- making a point ------------------------------------------------------------
    def photo_click(self, path: str, col: float, row: float):
        """A pixel of the photo ``path``: completes a point begun on the map,
        else begins one (its predicted ground point marked on the map)."""
        if not self._ready():
            return
        if self.pending is not None and self.pending[0] == "map":
            _, xyz, gcp_id = self.pending
            self._add(path, col, row, xyz, gcp_id)
            return
        self.pending = ("photo", path, col, row)
        try:
            point = self.session.pixel_point(path, col, row)
            predicted = None if point is None else (point.x, point.y)
        except DirectGeoError:
            predicted = None
        self.items.set_predicted(self.session.epsg, predicted)
        self.say(translate("PhotoDock", "Now click the same place on the map (the cross: where "
                           "the mapping puts it). Esc cancels."))
        self.changed.emit()

    def map_click(self, map_point, z_snapped: float = math.nan):
        """A map click (canvas CRS; ``z_snapped`` the snapped vertex's Z):
        completes a point begun in the photo, else begins one — on an existing
        control point's marker, with its ground point and id."""
        if not self._ready():
            return
        xy = self.map_target.to_grid(map_point)
        if xy is None:
            return
        existing = self._existing_near(map_point)
        if existing is not None:
            xyz, gcp_id = (existing.x, existing.y, existing.z), existing.gcp_id
        else:
            gcp_id = self.points.next_id()
            xyz = (xy[0], xy[1], z_snapped)
        if self.pending is not None and self.pending[0] == "photo":
            _, path, col, row = self.pending
            self._add(path, col, row, xyz, gcp_id)
            return
        self.pending = ("map", xyz, gcp_id)
        path = self.current()
        pixel = None
        if path is not None:
            try:
                col, row, status = self.session.pixel_of(path, xyz[0], xyz[1])
            except DirectGeoError:
                status = None
            if status == PixelStatus.INSIDE:
                pixel = (col, row)
                if not self.view.is_visible_pixel(col, row):
                    self.view.center_on(col, row)
        self.view.set_crosshair(pixel)
        self.items.set_predicted(self.session.epsg, xyz[:2])
        self.say(translate("PhotoDock", "Ground point {0}: now click it in the photo (the "
                           "crosshair: where the mapping puts it). Esc cancels.").format(gcp_id))
        self.changed.emit()

    def _ready(self) -> bool:
        if self._layer is not None and self.points is None:
            self.say(translate("PhotoDock", "Open a folder of photos with GPS positions first."),
                     "warning")
            return False
        if self.points is None:
            self.say(translate("PhotoDock", "Choose a control-point layer or make a new one "
                               "first."), "warning")
            return False
        return True

    def _existing_near(self, map_point):
        """The control point whose marker is within EXISTING_POINT_PX of the
        map click, or None."""
        tolerance = self.canvas.mapUnitsPerPixel() * EXISTING_POINT_PX
        best, best_d = None, tolerance
        for r in self.points.rows():
            p = self.items.to_canvas(self.session.epsg, r.x, r.y)
            if p is None:
                continue
            d = math.hypot(p.x() - map_point.x(), p.y() - map_point.y())
            if d <= best_d:
                best, best_d = r, d
        return best

    def _add(self, path, col, row, xyz, gcp_id):
        x, y, z = xyz
        if not math.isfinite(z):
            try:
                z = float(self.session.ground_point(path, x, y)[2])
            except DirectGeoError as err:
                self.say(user_message(err), "error")
                return
        if not math.isfinite(z):
            self.say(translate("PhotoDock", "No ground height at that map point (off the DEM): "
                               "choose another ground or a fixed Z."), "warning")
            return
        self.cancel()
        name = translate("PhotoDock", "GCP {0}").format(gcp_id)
        if self.points.add(os.path.basename(path), col, row, (x, y, z), gcp_id, name):
            self.say(translate("PhotoDock", "{0} added in {1} (col {2:.1f}, row {3:.1f}, "
                               "Z {4:.2f} m).").format(name, os.path.basename(path), col, row, z))
        else:
            self.say(translate("PhotoDock", "{0} cannot be edited.").format(self.layer.name()),
                     "error")

    def cancel(self):
        """Forget the half-made point."""
        self.pending = None
        self.items.set_predicted(None, None)
        self.view.set_crosshair(None)
        self.changed.emit()

    # -- editing ---------------------------------------------------------------------
    def select(self, fid):
        self.selected = fid
        self.draw()
        row = self._row(self.selected)
        if row is not None and row.photo == os.path.basename(self.current() or ""):
            if not self.view.is_visible_pixel(row.col, row.row):
                self.view.center_on(row.col, row.row)

    def move_selected(self, path, col, row):
        """Shift+click: the selected point of this photo moves to (col, row)."""
        r = self._row(self.selected)
        if r is None or r.photo != os.path.basename(path):
            self.say(translate("PhotoDock", "Select a control point of this photo to move it."),
                     "warning")
            return
        self.points.move(r.fid, col, row)

    def delete_selected(self):
        if self.points is not None and self.selected is not None:
            self.points.delete([self.selected])
            self.selected = None

    def _row(self, fid):
        if self.points is None or fid is None:
            return None
        return next((r for r in self.points.rows() if r.fid == fid), None)

    # -- showing -------------------------------------------------------------------
    def refresh(self):
        """The layer changed (here, in its attribute table, by undo or redo), or
        the mapping did: residuals and marks again."""
        rows = self.points.rows() if self.points is not None else []
        if self.selected is not None and all(r.fid != self.selected for r in rows):
            self.selected = None
        self.residuals = {r.fid: self._residual(r) for r in rows}
        self.draw(rows)
        self.changed.emit()

    def _residual(self, r):
        """(metres, pixels) of a row under the mapping in use: the pixel's ray
        on the ground against the point, the point in the photo against the
        pixel; NaN where one cannot be had."""
        path = self.session.path_of(r.photo)
        if path is None:
            return math.nan, math.nan
        try:
            mapper = self.session.mapper(path)
            col, row, in_front, _, _ = mapper.ground_to_pixel([[r.x, r.y, r.z]])
            xyz, ok, _ = mapper.pixel_to_ground([r.col], [r.row])
        except DirectGeoError:
            return math.nan, math.nan
        px = math.hypot(col[0] - r.col, row[0] - r.row) if in_front[0] else math.nan
        m = math.hypot(xyz[0][0] - r.x, xyz[0][1] - r.y) if ok[0] else math.nan
        return m, px

    def draw(self, rows=None):
        rows = self.points.rows() if rows is None and self.points is not None else rows or []
        name = os.path.basename(self.current() or "")
        mine = [r for r in rows if r.photo == name]
        selected = next((i for i, r in enumerate(mine) if r.fid == self.selected), None)
        self.view.set_control_marks([(r.col, r.row, str(r.gcp_id)) for r in mine], selected)
        chosen = self._row(self.selected) if self.selected is not None else None
        self.items.set_selected(self.session.epsg, None if chosen is None else
                                (chosen.x, chosen.y))

    def set_leave_one_out(self, doc):
        """Each row's leave-one-photo-out error (m) from the calibration
        document ``doc``: its photos list the errors of their points in the
        order ``calibrate`` read them — the layer's feature order."""
        self.loo_m = {}
        if self._layer is None or not doc:
            return
        by_photo = {photo_key(p.get("photo", "")): p.get("loo_m") or [] for p in
                    doc.get("photos", []) if isinstance(p, dict)}
        seen = {}
        for feature in self._layer.getFeatures():
            key = photo_key(str(feature.attribute("photo") or ""))
            k = seen.get(key, 0)
            seen[key] = k + 1
            errors = by_photo.get(key, [])
            if k < len(errors) and isinstance(errors[k], (int, float)):
                self.loo_m[feature.id()] = float(errors[k])

    def rms(self):
        """(metres, pixels, n) RMS of the residuals that could be had."""
        values = [v for v in self.residuals.values() if all(map(math.isfinite, v))]
        if not values:
            return math.nan, math.nan, 0
        n = len(values)
        return (math.sqrt(sum(m * m for m, _ in values) / n),
                math.sqrt(sum(p * p for _, p in values) / n), n)

    def show_vectors(self, exaggeration: float):
        """Residual vectors on the map: from each point to where its pixel's
        ray meets the ground, ``exaggeration`` times longer."""
        lines = []
        for r in (self.points.rows() if self.points is not None else []):
            path = self.session.path_of(r.photo)
            if path is None:
                continue
            try:
                xyz, ok, _ = self.session.mapper(path).pixel_to_ground([r.col], [r.row])
            except DirectGeoError:
                continue
            if ok[0]:
                dx, dy = xyz[0][0] - r.x, xyz[0][1] - r.y
                lines.append(((r.x, r.y), (r.x + exaggeration * dx, r.y + exaggeration * dy)))
        self.items.set_vectors(self.session.epsg, lines)

    def shutdown(self):
        self._disconnect()
        self.items.remove()
