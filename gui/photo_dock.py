"""The "DirectGeo photo" dock: a photo beside the map, pixels to the ground
and back.

- Choose a photo from a folder list, a file dialog, or on the map (the pick
  tool); choose the calibration file (remembered per project) and the
  ground (metadata plane, a DEM layer of the project, or a fixed Z).
- A click on the photo maps the pixel to the ground: a marker on the
  canvas, the coordinates in the panel; successive clicks measure segment
  lengths, their total and — once closed — the polygon's area.
- A click on the map (the map → photo tool) shows where that ground point
  is in the open photo and lists the folder's photos that see it.
- The open photo's footprint, camera and heading are drawn on the canvas.

Pixels follow DirectGeo's convention (``gui.photo_view``); ground points are
in the folder's UTM grid (``gui.session``); lengths and areas are those of
``core.measure`` (ellipsoidal, with the UTM grid's in brackets).
"""

import math
import os
from contextlib import contextmanager
from dataclasses import replace

from qgis.core import (
    QgsCsException,
    QgsPointXY,
    QgsProject,
    QgsRectangle,
    QgsSettings,
)
from qgis.gui import QgsCollapsibleGroupBox
from qgis.PyQt.QtCore import Qt, pyqtSignal
from qgis.PyQt.QtGui import QCursor
from qgis.PyQt.QtWidgets import (
    QApplication,
    QComboBox,
    QDockWidget,
    QFileDialog,
    QFormLayout,
    QHBoxLayout,
    QLineEdit,
    QPushButton,
    QSplitter,
    QToolButton,
    QVBoxLayout,
    QWidget,
)

from ..adapter.messages import user_message
from ..core import mapping
from ..core.codes import Ground, PixelStatus
from ..core.errors import DirectGeoError
from ..core.geometry import measure
from ..core.io.calibration_file import camera_mismatch
from ..core.measurement import MeasurementModel
from .canvas_items import CanvasOverlay
from .ground_chooser import DemReader, GroundChooser, ground_spec, layer_of
from .info_text import fixed_z_note, footprint_note, info_html
from .map_point import canvas_to_grid, regrid
from .photo_view import PhotoView
from .points_layer import PointsWriter
from .project_entries import ProjectEntries
from .results_panel import ResultsPanel
from .session import PhotoSession
from .status_line import StatusLine

SETTINGS_PREFIX = "DirectGeo/"
CLOSE_TOLERANCE_PX = 8.0   # a click this near the first point closes the polygon
PICK_TOLERANCE_PX = 10.0   # a map click this near a camera picks its photo


@contextmanager
def wait_cursor():
    QApplication.setOverrideCursor(QCursor(Qt.CursorShape.WaitCursor))
    try:
        yield
    finally:
        QApplication.restoreOverrideCursor()


class PhotoDock(QDockWidget):
    """The photo dock (see the module docstring).  ``shutdown()`` before
    deleting it takes its items off the canvas and stops its threads."""

    closed = pyqtSignal()

    def __init__(self, iface, parent=None):
        super().__init__(parent)
        self.setWindowTitle(self.tr("DirectGeo photo"))
        self.setObjectName("DirectGeoPhotoDock")
        self.iface = iface
        self.canvas = iface.mapCanvas()
        self.session = PhotoSession()
        self.overlay = CanvasOverlay(self.canvas)
        self.writer = PointsWriter(self.tr("DirectGeo points"))
        self.current = None          # path of the open photo
        self.measuring = MeasurementModel()  # of GroundPoint, in click order
        self._saved = {}             # destination (GeoPackage path or None) → points saved
        self.target = None           # (x, y) in the grid: the last map → photo click
        self.gpkg_path = None        # GeoPackage the points go to (None: a memory layer)
        self.entries = ProjectEntries()
        self.dem_reader = DemReader()
        self._build_ui()
        self.toggleViewAction().triggered.connect(self._on_view_action)
        project = QgsProject.instance()
        project.readProject.connect(self._load_project_settings)
        project.cleared.connect(self._load_project_settings)
        self._load_project_settings()

    @property
    def points(self):
        """The measurement's ``GroundPoint``s, in click order."""
        return self.measuring.points

    @property
    def closed_polygon(self) -> bool:
        return self.measuring.closed

    # -- layout ---------------------------------------------------------------
    def _build_ui(self):
        root = QWidget(self)
        layout = QVBoxLayout(root)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.setSpacing(4)

        chooser = QHBoxLayout()
        self.folder_button = QPushButton(self.tr("Folder…"))
        self.folder_button.setToolTip(self.tr("Open a folder of photos"))
        self.folder_button.clicked.connect(self.choose_folder)
        self.photo_combo = QComboBox()
        self.photo_combo.setToolTip(self.tr("The photos of the folder"))
        self.photo_combo.setSizeAdjustPolicy(
            QComboBox.SizeAdjustPolicy.AdjustToMinimumContentsLengthWithIcon)
        self.photo_combo.setMinimumContentsLength(10)
        self.photo_combo.activated.connect(self._on_combo)
        self.file_button = QPushButton(self.tr("Photo…"))
        self.file_button.setToolTip(self.tr("Open a photo file (its folder becomes the list)"))
        self.file_button.clicked.connect(self.choose_photo)
        self.fit_button = QToolButton()
        self.fit_button.setText(self.tr("Fit"))
        self.fit_button.setToolTip(self.tr("Show the whole photo (wheel: zoom, drag: pan)"))
        self.fit_button.clicked.connect(lambda: self.view.fit())
        chooser.addWidget(self.folder_button)
        chooser.addWidget(self.photo_combo, 1)
        chooser.addWidget(self.file_button)
        chooser.addWidget(self.fit_button)
        layout.addLayout(chooser)

        setup = QgsCollapsibleGroupBox(self.tr("Calibration and ground"))
        form = QFormLayout(setup)
        form.setContentsMargins(4, 4, 4, 4)
        cal_row = QHBoxLayout()
        self.calibration_edit = QLineEdit()
        self.calibration_edit.setReadOnly(True)
        self.calibration_edit.setPlaceholderText(self.tr("none: the metadata as they are"))
        cal_choose = QToolButton()
        cal_choose.setText("…")
        cal_choose.setToolTip(self.tr("Choose a calibration file (remembered in the project)"))
        cal_choose.clicked.connect(self.choose_calibration)
        cal_clear = QToolButton()
        cal_clear.setText("×")
        cal_clear.setToolTip(self.tr("No calibration"))
        cal_clear.clicked.connect(lambda: self.set_calibration_file(None))
        cal_row.addWidget(self.calibration_edit, 1)
        cal_row.addWidget(cal_choose)
        cal_row.addWidget(cal_clear)
        form.addRow(self.tr("Calibration"), cal_row)
        self.ground_chooser = GroundChooser(self._photo_ground_z)
        self.ground_chooser.changed.connect(lambda: self._apply_ground(remember=True))
        self.ground_combo = self.ground_chooser.mode_combo
        self.dem_combo = self.ground_chooser.dem_combo
        self.z_spin = self.ground_chooser.z_spin
        form.addRow(self.tr("Ground"), self.ground_chooser)
        layout.addWidget(setup)

        self.status = StatusLine()
        layout.addWidget(self.status)

        splitter = QSplitter(Qt.Orientation.Vertical)
        self.view = PhotoView()
        self.view.set_placeholder(self.tr(
            "Open a folder or a photo, or pick a photo on the map.\n\nClick the photo to see "
            "the ground point on the map; successive clicks measure."))
        self.view.pixelClicked.connect(self.add_pixel)
        splitter.addWidget(self.view)

        self.results = ResultsPanel()
        self.results.close_clicked.connect(self.close_polygon)
        self.results.undo_clicked.connect(self.undo)
        self.results.clear_clicked.connect(self.clear_points)
        self.results.save_clicked.connect(lambda: self.save_points(self.gpkg_path))
        self.results.save_memory.connect(lambda: self.save_points(None))
        self.results.save_geopackage.connect(self.choose_gpkg_and_save)
        self.results.photo_chosen.connect(self._on_here_photo)
        for name in ("info", "copy_button", "close_button", "undo_button", "clear_button",
                     "save_button", "here_label", "here_list"):
            setattr(self, name, getattr(self.results, name))
        splitter.addWidget(self.results)
        splitter.setStretchFactor(0, 3)
        splitter.setStretchFactor(1, 2)
        splitter.setSizes([420, 280])
        layout.addWidget(splitter, 1)
        self.setWidget(root)
        self._update_info()

    # -- messages ---------------------------------------------------------------
    @property
    def message(self) -> str:
        """The message of the status line ("" when none)."""
        return self.status.message

    def _say(self, text: str, level: str = "info"):
        """Show a message in the status line (info, warning or error); "" empties it."""
        self.status.say(text, level)

    def _say_all(self, notes):
        """Show several ``(text, level)`` notes at the level of the worst."""
        self.status.say_all(notes)

    # -- project and settings -------------------------------------------------
    def _load_project_settings(self, *_):
        """The calibration file, GeoPackage and ground the project remembers."""
        self._show_ground_choice(self.entries.ground(self.session.folder))
        self._apply_ground(remember=False)
        self.gpkg_path = self.entries.points_gpkg()
        if not self.set_calibration_file(self.entries.calibration(), remember=False):
            refusal = self.message  # not the previous project's calibration instead
            self.set_calibration_file(None, remember=False)
            self._say(self.tr("{0} The project's calibration is not used.").format(refusal),
                      "error")

    @staticmethod
    def _setting(key: str, default=""):
        return QgsSettings().value(SETTINGS_PREFIX + key, default)

    @staticmethod
    def _set_setting(key: str, value):
        QgsSettings().setValue(SETTINGS_PREFIX + key, value)

    # -- choosing photos ------------------------------------------------------
    def choose_folder(self):
        folder = QFileDialog.getExistingDirectory(self, self.tr("Folder of photos"),
                                                  self._setting("last_folder"))
        if folder:
            self.open_folder(folder)

    def choose_photo(self):
        path, _ = QFileDialog.getOpenFileName(
            self, self.tr("Photo"), self._setting("last_folder"),
            self.tr("JPEG photos (*.jpg *.jpeg *.JPG *.JPEG);;All files (*)"))
        if path:
            self.open_photo(path)

    def open_folder(self, folder: str, open_first: bool = True) -> bool:
        """List the folder's photos in the combo (and open the first one)."""
        old_epsg = self.session.epsg
        try:
            paths = self.session.open_folder(folder)
        except DirectGeoError as err:  # missing, unreadable
            self._say(user_message(err), "error")
            return False
        self._set_setting("last_folder", self.session.folder)
        # The map point stays where it is on the ground, in the new grid.
        target = regrid(self.target, old_epsg, self.session.epsg)
        if self.points and self.points[0].epsg != self.session.epsg:
            self.clear_points()  # they are in another grid
        self.target = target
        self.overlay.set_epsg(self.session.epsg)
        self.overlay.set_target(target)
        if target is not None:
            self._list_photos_at_target()  # the photos of this folder
        else:
            self._show_here([])
        self.current = None
        self.view.clear()
        self.photo_combo.clear()
        for path in paths:
            self.photo_combo.addItem(os.path.basename(path), path)
        self._show_ground_choice(self.entries.ground(self.session.folder))
        self._apply_ground(remember=False)
        if not paths:
            self._say(self.tr("No JPEG photos (.jpg, .jpeg) in {0}.").format(folder), "warning")
        elif self.session.epsg is None:
            self._say(self.tr("None of the photos of {0} has a GPS position.").format(folder),
                      "warning")
        else:
            self._say("")
        if paths and open_first:
            self.open_photo(paths[0])
        return True

    def _on_combo(self, index: int):
        path = self.photo_combo.itemData(index)
        if path and path != self.current:
            self.open_photo(path)

    def open_photo(self, path: str) -> bool:
        """Show a photo (its folder becomes the list), its footprint on the
        map and, when there is a map point, where it is in the photo."""
        path = os.path.abspath(path)
        if not self.session.contains(path) and not self.open_folder(os.path.dirname(path),
                                                                    open_first=False):
            return False
        self.current = None
        self.overlay.clear_photo()
        index = self.photo_combo.findData(path)
        if index >= 0:
            self.photo_combo.setCurrentIndex(index)
        try:
            meta = self.session.meta(path)
        except DirectGeoError as err:
            self.view.clear()
            self._say(user_message(err), "error")
            self._update_info()
            return False
        error = self.view.load(path)
        if error:
            self._say(self.tr("{0}: cannot decode the image ({1})").format(meta.photo, error),
                      "error")
            self._update_info()
            return False
        self.current = path
        notes = [(w, "warning") for w in meta.warnings[:2]]
        if self.session.doc is not None:
            mismatch = camera_mismatch(self.session.doc, meta)
            if mismatch:
                notes.append((mismatch, "warning"))
        notes[:0] = [n for n in (self._draw_photo(centre=True), self._fixed_z_note()) if n]
        self._say_all(notes)
        self._refresh_marks()
        self._update_crosshair()
        self._update_info()
        return True

    def _draw_photo(self, centre: bool = False):
        """The open photo's footprint, camera and heading on the canvas;
        returns a note ``(text, level)`` when something is amiss, else None."""
        if self.current is None:
            return None
        name = os.path.basename(self.current)
        try:
            mapper = self.session.mapper(self.current)
            ring, clipped = self.session.footprint(self.current)
        except DirectGeoError as err:
            self.overlay.clear_photo()
            return self.tr("{0} cannot be mapped: {1}").format(name, user_message(err)), "error"
        note = None
        if ring is None or clipped:
            try:
                misses = self.session.footprint_misses(self.current)
            except DirectGeoError as err:
                misses = None
                note = (self.tr("{0} cannot be mapped: {1}").format(name, user_message(err)),
                        "error")
            if misses is not None:
                if ring is None:
                    misses = replace(misses, hit=0)
                elif misses.hit == 0:
                    ring = None  # not one border ray on the ground: nothing to draw
                note = footprint_note(name, misses, clipped, mapping.DEFAULT_FOOTPRINT_RANGE_M)
        heading = measure.heading_arrow(mapper)
        self.overlay.set_photo(None if ring is None else ring[:, :2], mapper.position[:2],
                               heading)
        if centre:
            self._centre_map_on(ring[:, :2] if ring is not None else [mapper.position[:2]])
        return note

    # -- calibration and ground -----------------------------------------------
    def choose_calibration(self):
        start = self.session.calibration_path or self._setting("last_calibration_folder")
        path, _ = QFileDialog.getOpenFileName(
            self, self.tr("Calibration file"), start,
            self.tr("DirectGeo calibration (*.json);;All files (*)"))
        if path:
            self.set_calibration_file(path)

    def set_calibration_file(self, path, remember: bool = True) -> bool:
        """Use the calibration file at ``path`` (None: no calibration) and,
        when ``remember``, store it in the project.  A file that cannot be
        used is refused with the reason; the calibration then stays."""
        doc = None
        if path:
            try:
                doc = mapping.load_calibration(path)
            except DirectGeoError as err:
                self._say(user_message(err), "error")
                return False
            self._set_setting("last_calibration_folder", os.path.dirname(path))
        self.session.set_calibration(doc, path)
        self.calibration_edit.setText(os.path.basename(path) if doc is not None else "")
        self.calibration_edit.setToolTip(path if doc is not None else "")
        if remember:
            self.entries.set_calibration(path if doc is not None else None)
        self._mapping_changed([] if doc is None else [(self.tr(
            "Calibration {0} ({1} method).").format(os.path.basename(path), doc["method"]),
            "info")])
        return True

    def set_ground(self, mode: Ground, layer=None, z=None):
        """Choose the ground: Ground.PLANE, Ground.DEM (``layer``, a raster
        layer) or Ground.Z (``z`` metres); the project remembers it."""
        self.ground_chooser.set_choice(mode, layer=layer, z=z)
        self._apply_ground(remember=True)

    def _photo_ground_z(self):
        """The open photo's metadata ground height (None: no photo or none)."""
        return self.session.meta(self.current).ground_z if self.current is not None else None

    def _show_ground_choice(self, choice):
        """Show a remembered choice (a DEM layer since removed: the plane)."""
        layer = layer_of(choice)
        mode = Ground.PLANE if choice.mode == Ground.DEM and layer is None else choice.mode
        self.ground_chooser.set_choice(mode, layer=layer, z=choice.z)

    def _apply_ground(self, remember: bool):
        """Map with the ground the chooser shows (and, when ``remember``,
        store it in the project for the open folder)."""
        spec, note = self._resolve_ground()
        if spec != self.session.ground:
            self.session.set_ground(spec)
            self._mapping_changed([note] if note else [])
        elif note:
            self._say(*note)
        if remember:
            self.entries.set_ground(self.ground_chooser.choice(), self.session.folder)

    def _resolve_ground(self):
        """(GroundSpec, note): the ground the chooser shows; the metadata
        plane, with the reason in the note ``(text, level)``, when the
        chosen DEM cannot be used (else the note is None)."""
        choice = self.ground_chooser.choice()
        if choice.mode != Ground.DEM or self.session.epsg is None:
            return ground_spec(choice, None), None
        layer = self.ground_chooser.layer()
        if layer is None:
            self.dem_reader.forget()
            return mapping.GroundSpec(), (self.tr(
                "No DEM layer in the project: the ground is the metadata plane."), "warning")
        try:
            with wait_cursor():
                dem = self.dem_reader.dem(layer, self.session.epsg)
        except DirectGeoError as err:
            return mapping.GroundSpec(), (self.tr("{0} The ground is the metadata plane.").format(
                user_message(err)), "error")
        return ground_spec(choice, dem), None

    def _ground_text(self) -> str:
        ground = self.session.ground
        if ground.known == Ground.DEM:
            layer = self.dem_combo.currentLayer()
            return self.tr("DEM {0}").format(layer.name() if layer else "")
        if ground.known == Ground.Z:
            return self.tr("fixed Z = {0:.2f} m").format(ground.value)
        return self.tr("metadata plane")

    def _mapping_changed(self, notes=()):
        """The calibration or the ground changed: map everything again, and
        say ``notes`` (``(text, level)``) with what that brings up."""
        notes = list(notes)
        note = self._draw_photo()
        kept = []
        for p in self.points:
            try:
                q = self._ground_point(p.path, p.col, p.row)
            except DirectGeoError:
                q = None
            if q is not None:
                kept.append(q)
        dropped = len(self.points) - len(kept)
        self.measuring.replace(kept)
        self._points_changed(centre=False)
        if self.target is not None:
            self._update_crosshair()
            self._list_photos_at_target()
        notes += [n for n in (note, self._fixed_z_note()) if n]
        if dropped:
            notes.append((self.tr("{0} point(s) dropped: their rays miss the new ground.")
                          .format(dropped), "warning"))
        if notes:
            self._say_all(notes)
        elif self.target is None:
            self._say("")  # nothing of the former ground's messages holds

    def _fixed_z_note(self):
        """A fixed Z far from the open photo's metadata ground: said."""
        ground = self.session.ground
        if ground.known != Ground.Z or self.current is None:
            return None
        return fixed_z_note(os.path.basename(self.current), ground.value,
                            self.session.meta(self.current).ground_z)

    # -- pixel → ground ---------------------------------------------------------
    def _ground_point(self, path, col, row):
        """The ground point of a pixel, or None when its ray misses."""
        return self.session.pixel_point(path, col, row)

    def add_pixel(self, col: float, row: float):
        """A click on the photo at (col, row): the ground point joins the
        measurement (a click on its first point closes the polygon; a click
        after closing starts a new measurement)."""
        if self.current is None:
            return
        if self._is_on_first_point(col, row):
            self.close_polygon()
            return
        try:
            point = self._ground_point(self.current, col, row)
        except DirectGeoError as err:
            self._say(self.tr("{0} cannot be mapped: {1}").format(
                os.path.basename(self.current), user_message(err)), "error")
            return
        if point is None:
            self._say(self.tr("No ground at col {0:.1f}, row {1:.1f}: the ray passes above the "
                              "horizon, beyond the range or off the DEM.").format(col, row),
                      "warning")
            return
        self.measuring.add(point)
        self._say("")
        self._points_changed(centre=True)

    def _is_on_first_point(self, col, row) -> bool:
        if len(self.points) < 3 or self.closed_polygon or self.points[0].path != self.current:
            return False
        first = self.view.image_to_view(self.points[0].col, self.points[0].row)
        here = self.view.image_to_view(col, row)
        return math.hypot(first.x() - here.x(), first.y() - here.y()) <= CLOSE_TOLERANCE_PX

    def close_polygon(self):
        if not self.measuring.close():
            self._say(self.tr("A polygon needs three points."), "warning")
            return
        self._points_changed(centre=False)

    def undo(self):
        self.measuring.undo()
        self._points_changed(centre=False)

    def clear_points(self):
        self.measuring.clear()
        self.target = None
        self._say("")
        self.overlay.set_target(None)
        self.view.set_crosshair(None)
        self._show_here([])
        self._points_changed(centre=False)

    def measurement(self):
        """The ``core.measure.Measurement`` of the points (None under two)."""
        return self.measuring.measure()

    def _points_changed(self, centre: bool):
        self.overlay.set_points([(p.x, p.y) for p in self.points], self.closed_polygon)
        self._refresh_marks()
        self._update_info()
        if centre and self.points:
            self._centre_map_on([(self.points[-1].x, self.points[-1].y)])

    def _refresh_marks(self):
        """The points of the open photo, numbered as in the measurement; joined
        when the whole measurement is on this photo."""
        marks = [(p.col, p.row, str(i + 1)) for i, p in enumerate(self.points)
                 if p.path == self.current]
        joined = len(marks) == len(self.points)
        self.view.set_marks(marks, closed=self.closed_polygon, joined=joined)

    # -- map → pixel ----------------------------------------------------------
    def _to_grid(self, map_point):
        """A canvas point in the session's grid, or None (with the reason said)."""
        xy, reason = canvas_to_grid(map_point, self.canvas.mapSettings().destinationCrs(),
                                    self.session.epsg)
        if xy is None:
            self._say(reason, "error" if self.session.epsg is not None else "warning")
        return xy

    def show_map_point(self, map_point):
        """The map → photo tool clicked ``map_point`` (canvas CRS): a
        crosshair where it is in the open photo and the list of the folder's
        photos that see it."""
        xy = self._to_grid(map_point)
        if xy is None:
            return
        self.target = xy
        self.overlay.set_target(xy)
        self._update_crosshair()
        self._list_photos_at_target()
        self._update_info()

    def _list_photos_at_target(self):
        with wait_cursor():
            found = self.session.photos_at(*self.target)
        self._show_here(found)

    def _show_here(self, found):
        self.results.show_here(found, self.target is not None)

    def _on_here_photo(self, path: str):
        if path != self.current:
            self.open_photo(path)

    def _target_pixel(self):
        """(col, row, status) of the map point in the open photo (status as
        ``PhotoSession.pixel_of``, or an error message)."""
        try:
            return self.session.pixel_of(self.current, *self.target)
        except DirectGeoError as err:
            return math.nan, math.nan, user_message(err)

    def _update_crosshair(self):
        if self.target is None or self.current is None:
            self.view.set_crosshair(None)
            return
        col, row, status = self._target_pixel()
        name = os.path.basename(self.current)
        if status == PixelStatus.INSIDE:
            self.view.set_crosshair((col, row))
            if not self.view.is_visible_pixel(col, row):
                self.view.center_on(col, row)
            self._say(self.tr("The map point is at col {0:.1f}, row {1:.1f} of {2}.")
                      .format(col, row, name))
            return
        self.view.set_crosshair(None)
        texts = {PixelStatus.OUTSIDE: self.tr("The map point is outside {0} (col {1:.0f}, "
                                              "row {2:.0f})."),
                 PixelStatus.BEHIND: self.tr("The map point is behind the camera of {0}."),
                 PixelStatus.NO_GROUND: self.tr("No ground height at the map point (off the "
                                                "DEM).")}
        if status in texts:
            self._say(texts[status].format(name, col, row), "warning")
        else:
            self._say(self.tr("{0} cannot be mapped: {1}").format(name, status), "error")

    # -- pick a photo on the map ----------------------------------------------
    def pick_at(self, map_point):
        """The pick tool clicked ``map_point`` (canvas CRS): open the photo
        whose camera is there, else the nearest-camera photo whose footprint
        contains it."""
        if not self.session.paths:
            self._say(self.tr("Open a folder of photos first."), "warning")
            return
        xy = self._to_grid(map_point)
        if xy is None:
            return
        with wait_cursor():
            path = self.session.pick(xy[0], xy[1], self._grid_tolerance_m(map_point, xy))
        if path is None:
            self._say(self.tr("No photo of the folder here (click a camera or a footprint)."),
                      "warning")
            return
        self.open_photo(path)

    def _grid_tolerance_m(self, map_point, xy) -> float:
        """PICK_TOLERANCE_PX screen pixels at the map point, in grid metres."""
        step = self.canvas.mapUnitsPerPixel() * PICK_TOLERANCE_PX
        other = self._to_grid(QgsPointXY(map_point.x() + step, map_point.y()))
        return math.hypot(other[0] - xy[0], other[1] - xy[1]) if other else 0.0

    # -- canvas ---------------------------------------------------------------
    def _centre_map_on(self, points_xy):
        """Pan the map to the points (grid) when none of them is in view."""
        try:
            mapped = [self.overlay.to_canvas(float(x), float(y)) for x, y in points_xy]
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

    # -- information ----------------------------------------------------------
    def _update_info(self):
        self.results.show_info(self._info_html(), len(self.points), self.measuring.can_close,
                               self.target is not None)

    def _info_html(self) -> str:
        target_pixel = None
        if self.target is not None and self.current is not None:
            target_pixel = self._target_pixel()
        return info_html(self.measuring, self._ground_text(), self.target, self.current,
                         target_pixel)

    def copy_info(self):
        self.results.copy()

    # -- saving ---------------------------------------------------------------
    def choose_gpkg_and_save(self):
        path, _ = QFileDialog.getSaveFileName(
            self, self.tr("GeoPackage for the points"),
            self.gpkg_path or self._setting("last_folder"), self.tr("GeoPackage (*.gpkg)"),
            options=QFileDialog.Option.DontConfirmOverwrite)  # points are appended
        if not path:
            return
        if not path.lower().endswith(".gpkg"):
            path += ".gpkg"
        self.save_points(path)

    def save_points(self, gpkg_path=None):
        """Append the points not yet saved there to the GeoPackage
        ``gpkg_path`` (remembered in the project for the next saves) or, when
        None, to a memory layer; returns the layer, or None (the reason said)."""
        if not self.points:
            return
        saved = self._saved.setdefault(gpkg_path, set())
        new = [p for p in self.points if p not in saved]
        if not new:
            self._say(self.tr("These points are saved already."))
            return
        try:
            layer = self.writer.append(new, gpkg_path)
        except DirectGeoError as err:
            self._say(user_message(err), "error")
            return
        if gpkg_path != self.gpkg_path:
            self.gpkg_path = gpkg_path
            self.entries.set_points_gpkg(gpkg_path)
        saved.update(new)
        self._say(self.tr("{0} point(s) appended to {1}.").format(len(new), layer.name()))
        return layer

    # -- dock life ------------------------------------------------------------
    def showEvent(self, event):
        super().showEvent(event)
        self.overlay.set_points([(p.x, p.y) for p in self.points], self.closed_polygon)
        self.overlay.set_target(self.target)
        self._draw_photo()

    def closeEvent(self, event):
        self.overlay.clear()
        self.closed.emit()
        super().closeEvent(event)

    def _on_view_action(self, checked):
        # The panel's own toggle (View › Panels) hides the dock without a
        # closeEvent: clear the canvas all the same.
        if not checked:
            self.overlay.clear()
            self.closed.emit()

    def shutdown(self):
        """Take everything off the canvas, stop the decoder and the project
        connections: the dock can then be deleted."""
        project = QgsProject.instance()
        project.readProject.disconnect(self._load_project_settings)
        project.cleared.disconnect(self._load_project_settings)
        self.view.shutdown()
        self.overlay.remove()
