"""The "DirectGeo photo" dock: a photo beside the map, pixels to the ground
and back.

- Choose a photo from a folder list, a file dialog, or on the map (the pick
  tool); choose the calibration file (remembered per project) and the
  ground (metadata plane, a DEM layer of the project, or a fixed Z;
  remembered per folder).
- A click on the photo maps the pixel to the ground: a marker on the
  canvas, the coordinates in the panel; successive clicks measure segment
  lengths, their total and — once closed — the polygon's area
  (``gui.measure_flow``).
- A click on the map (the map → photo tool) shows where that ground point
  is in the open photo and lists the folder's photos that see it
  (``gui.map_target``).
- The open photo's footprint, camera and heading are drawn on the canvas.

The photo gets the room: one row of controls above it, a status line of a
fixed height, and below it tabs of a fixed, small height (points, photos
here, calibration and ground).  Pixels follow DirectGeo's convention
(``gui.photo_view``); ground points are in the folder's UTM grid
(``gui.session``).
"""

import os

from qgis.core import QgsProject
from qgis.PyQt.QtCore import Qt, pyqtSignal
from qgis.PyQt.QtWidgets import QDockWidget, QSplitter, QVBoxLayout, QWidget

from ..adapter.messages import user_message
from ..core import mapping
from ..core.codes import Ground
from ..core.errors import DirectGeoError
from ..core.io.calibration_file import camera_mismatch
from .canvas_items import CanvasOverlay
from .control_tab import ControlTab
from .footprint_tab import FootprintTab
from .ground_chooser import DemReader, ground_text, resolve_ground, show_choice
from .info_text import fixed_z_note, info_html
from .map_target import MapTarget
from .measure_flow import MeasureFlow
from .photo_bar import PhotoBar
from .photo_drawing import draw_photo
from .photo_on_map import PhotoOnMap
from .photo_view import PhotoView
from .project_entries import ProjectEntries
from .results_panel import ResultsPanel
from .session import PhotoSession
from .setup_panel import SetupPanel
from .status_line import StatusLine
from .wait import wait_cursor

RESULTS_HEIGHT_LINES = 6   # the tabs under the photo: the tab bar and about four lines
TABLE_SHARE = 0.45         # of the dock's height for the control points' table, while open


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
        self.photo_on_map = PhotoOnMap(self.canvas)
        self.entries = ProjectEntries()
        self.dem_reader = DemReader()
        self.current = None          # path of the open photo
        self._build_ui()
        self.measure = MeasureFlow(self.session, self.view, self.overlay, self.entries, self._say,
                                   self)
        self.measure.changed.connect(self._points_changed)
        self.map_target = MapTarget(self.session, self.canvas, self.overlay, self.view,
                                    self.results, self._say)
        self.control = ControlTab(self)
        index = self.results.addTab(self.control.panel, self.tr("Control points"))
        self.results.setTabToolTip(index, self.tr(
            "Ground control points picked in the photo and on the map; calibrate from them"))
        self.footprints = FootprintTab(self)
        index = self.results.addTab(self.footprints.panel, self.tr("Footprints"))
        self.results.setTabToolTip(index, self.tr(
            "Reference footprints drawn on the map, corner by corner; calibrate from them"))
        self.results.currentChanged.connect(self._fit_results)
        self._update_info()
        self.toggleViewAction().triggered.connect(self._on_view_action)
        project = QgsProject.instance()
        project.readProject.connect(self._load_project_settings)
        project.cleared.connect(self._load_project_settings)
        self._load_project_settings()

    # -- what the dock holds ----------------------------------------------------
    @property
    def points(self):
        """The measurement's ``GroundPoint``s, in click order."""
        return self.measure.points

    @property
    def closed_polygon(self) -> bool:
        return self.measure.model.closed

    @property
    def target(self):
        """The map point (grid x, y) of the last map → photo click, or None."""
        return self.map_target.xy

    @property
    def gpkg_path(self):
        return self.measure.gpkg_path

    @property
    def message(self) -> str:
        """The message of the status line ("" when none)."""
        return self.status.message

    def measurement(self):
        """The ``core.measure.Measurement`` of the points (None under two)."""
        return self.measure.model.measure()

    # -- layout -------------------------------------------------------------------
    def _build_ui(self):
        root = QWidget(self)
        layout = QVBoxLayout(root)
        layout.setContentsMargins(2, 2, 2, 2)
        layout.setSpacing(2)
        self.bar = PhotoBar()
        self.bar.folder_chosen.connect(self.open_folder)
        self.bar.photo_chosen.connect(self._on_photo_chosen)
        self.bar.fit_clicked.connect(lambda: self.view.fit())
        self.bar.on_map_button.toggled.connect(lambda _: self._draw_photo())
        self.photo_combo = self.bar.photo_combo
        layout.addWidget(self.bar)
        self.status = StatusLine()
        layout.addWidget(self.status)

        self.view = PhotoView()
        self.view.set_placeholder(self.tr(
            "Open a folder or a photo, or pick a photo on the map.\n\nClick the photo to see "
            "the ground point on the map; successive clicks measure."))
        self.view.pixelClicked.connect(self.add_pixel)
        self.results = ResultsPanel()
        self.results.close_clicked.connect(self.close_polygon)
        self.results.undo_clicked.connect(self.undo)
        self.results.clear_clicked.connect(self.clear_points)
        self.results.save_clicked.connect(lambda: self.save_points(self.gpkg_path))
        self.results.save_memory.connect(lambda: self.save_points(None))
        self.results.save_geopackage.connect(
            lambda: self.measure.choose_gpkg_and_save(self, self.bar.last_folder()))
        self.results.photo_chosen.connect(self._on_photo_chosen)
        for name in ("info", "copy_button", "close_button", "undo_button", "clear_button",
                     "save_button", "here_label", "here_list"):
            setattr(self, name, getattr(self.results, name))

        setup = SetupPanel(self._photo_ground_z)
        self.calibration_chooser = setup.calibration
        self.calibration_chooser.chosen.connect(lambda path: self.set_calibration_file(path))
        self.calibration_edit = self.calibration_chooser.edit
        self.ground_chooser = setup.ground
        self.ground_chooser.changed.connect(lambda: self._apply_ground(remember=True))
        self.ground_combo = self.ground_chooser.mode_combo
        self.dem_combo = self.ground_chooser.dem_combo
        self.z_spin = self.ground_chooser.z_spin
        index = self.results.addTab(setup, self.tr("Setup"))
        self.results.setTabToolTip(index, self.tr("The calibration and the ground"))

        self.splitter = splitter = QSplitter(Qt.Orientation.Vertical)
        splitter.setChildrenCollapsible(False)
        splitter.addWidget(self.view)
        splitter.addWidget(self.results)
        splitter.setStretchFactor(0, 1)
        splitter.setStretchFactor(1, 0)
        lines = RESULTS_HEIGHT_LINES * self.fontMetrics().lineSpacing()
        splitter.setSizes([4 * lines, lines])
        layout.addWidget(splitter, 1)
        self.setWidget(root)

    def _fit_results(self, _index):
        """The control points' table gets TABLE_SHARE of the height while its
        tab is open; the other tabs their few lines (the photo the rest)."""
        total = sum(self.splitter.sizes())
        lines = RESULTS_HEIGHT_LINES * self.fontMetrics().lineSpacing()
        table = self.results.currentWidget() is self.control.panel
        results = max(int(total * TABLE_SHARE), lines) if table else lines
        self.splitter.setSizes([total - results, results])

    def _say(self, text: str, level: str = "info"):
        """Show a message in the status line (info, warning or error); "" empties it."""
        self.status.say(text, level)

    # -- project ------------------------------------------------------------------
    def _load_project_settings(self, *_):
        """The calibration file, GeoPackage and ground the project remembers."""
        show_choice(self.ground_chooser, self.entries.ground(self.session.folder))
        self._apply_ground(remember=False)
        self.measure.gpkg_path = self.entries.points_gpkg()
        self.control.load_project()
        if not self.set_calibration_file(self.entries.calibration(), remember=False):
            refusal = self.message  # not the previous project's calibration instead
            self.set_calibration_file(None, remember=False)
            self._say(self.tr("{0} The project's calibration is not used.").format(refusal),
                      "error")

    # -- photos -------------------------------------------------------------------
    def open_folder(self, folder: str, open_first: bool = True) -> bool:
        """List the folder's photos (and open the first one)."""
        old_epsg = self.session.epsg
        try:
            paths = self.session.open_folder(folder)
        except DirectGeoError as err:  # missing, unreadable
            self._say(user_message(err), "error")
            return False
        self.bar.remember_folder(self.session.folder)
        if self.points and self.points[0].epsg != self.session.epsg:
            self.measure.clear()  # they are in another grid
        self.overlay.set_epsg(self.session.epsg)
        self.map_target.regrid(old_epsg, self.session.epsg)
        self.map_target.list_photos()  # the photos of this folder
        self.current = None
        self.view.clear()
        self.bar.set_photos(paths)
        self.control.folder_changed()
        show_choice(self.ground_chooser, self.entries.ground(self.session.folder))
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

    def _on_photo_chosen(self, path: str):
        if os.path.abspath(path) != self.current:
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
        self.bar.select(path)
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
        self.status.say_all(notes)
        self.measure.mark(path)
        self.control.flow.draw()
        self.footprints.restart()
        self.map_target.update_crosshair(path)
        self._update_info()
        return True

    def _draw_photo(self, centre: bool = False):
        """The open photo on the canvas (``draw_photo``; the photo itself too
        when the switch is on); a note or None."""
        note = draw_photo(self.session, self.overlay, self.current, centre)
        if not self.bar.on_map_button.isChecked() or self.current is None or note and \
                note[1] == "error":
            self.photo_on_map.hide_photo()
        else:
            self.photo_on_map.show_photo(self.view.preview_image(),
                                         self.session.mapper(self.current), self.session.epsg,
                                         self.view.image_size())
        return note

    # -- calibration and ground -----------------------------------------------------
    def set_calibration_file(self, path, remember: bool = True) -> bool:
        """Use the calibration file at ``path`` (None or "": no calibration)
        and, when ``remember``, store it in the project.  A file that cannot
        be used is refused with the reason; the calibration then stays."""
        doc = None
        if path:
            try:
                doc = mapping.load_calibration(path)
            except DirectGeoError as err:
                self._say(user_message(err), "error")
                return False
        self.session.set_calibration(doc, path if doc is not None else None)
        self.calibration_chooser.show_file(path if doc is not None else None)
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

    def dem_layer_in_use(self):
        """The DEM layer the ground is read from (None: another ground)."""
        return self.dem_combo.currentLayer() if self.session.ground.known == Ground.DEM else None

    def _photo_ground_z(self):
        """The open photo's metadata ground height (None: no photo or none)."""
        return self.session.meta(self.current).ground_z if self.current is not None else None

    def _apply_ground(self, remember: bool):
        """Map with the ground the chooser shows (and, when ``remember``,
        store it in the project for the open folder)."""
        with wait_cursor():
            spec, note = resolve_ground(self.ground_chooser, self.dem_reader, self.session.epsg)
        if spec != self.session.ground:
            self.session.set_ground(spec)
            self._mapping_changed([note] if note else [])
        elif note:
            self._say(*note)
        if remember:
            self.entries.set_ground(self.ground_chooser.choice(), self.session.folder)

    def _mapping_changed(self, notes=()):
        """The calibration or the ground changed: map everything again, and
        say ``notes`` (``(text, level)``) with what that brings up."""
        notes = list(notes)
        note = self._draw_photo()
        dropped = self.measure.remap(self.current)
        self.control.flow.refresh()
        if self.target is not None:
            self.map_target.update_crosshair(self.current)
            self.map_target.list_photos()
        notes += [n for n in (note, self._fixed_z_note()) if n]
        if dropped:
            notes.append((self.tr("{0} point(s) dropped: their rays miss the new ground.")
                          .format(dropped), "warning"))
        if notes:
            self.status.say_all(notes)
        elif self.target is None:
            self._say("")  # nothing of the former ground's messages holds

    def _fixed_z_note(self):
        """A fixed Z far from the open photo's metadata ground: said."""
        ground = self.session.ground
        if ground.known != Ground.Z or self.current is None:
            return None
        return fixed_z_note(os.path.basename(self.current), ground.value,
                            self.session.meta(self.current).ground_z)

    # -- points and the map point ---------------------------------------------------
    def add_pixel(self, col: float, row: float):
        """A click on the photo at (col, row): a control point's pixel while
        picking them, else a measured point (``MeasureFlow.add_pixel``)."""
        if self.current is None:
            return
        if self.control.picking:
            self.control.flow.photo_click(self.current, col, row)
        elif self.footprints.drawing:
            self._say(self.tr("Drawing footprints: click the marked corner's ground point on "
                              "the map."), "warning")
        else:
            self.results.setCurrentIndex(0)
            self.measure.add_pixel(self.current, col, row)

    def close_polygon(self):
        self.measure.close(self.current)

    def undo(self):
        self.measure.undo(self.current)

    def clear_points(self):
        """Forget the points and the map point (and what was said of them)."""
        self.map_target.clear()
        self.measure.clear(self.current)
        self._say("")

    def save_points(self, gpkg_path=None):
        """See ``MeasureFlow.save``."""
        return self.measure.save(gpkg_path)

    def _points_changed(self, centre: bool):
        self._update_info()
        if centre and self.points:
            self.overlay.reveal([(self.points[-1].x, self.points[-1].y)])

    def show_map_point(self, map_point):
        """The map → photo tool clicked ``map_point`` (canvas CRS)."""
        if self.map_target.show(map_point, self.current):
            self.results.setCurrentIndex(self.results.here_index)
            self._update_info()

    def pick_at(self, map_point):
        """The pick tool clicked ``map_point`` (canvas CRS): open the photo
        it designates (``MapTarget.pick``)."""
        path = self.map_target.pick(map_point)
        if path is not None:
            self.open_photo(path)

    def _update_info(self):
        target_pixel = None
        if self.target is not None and self.current is not None:
            target_pixel = self.map_target.pixel(self.current)
        ground = ground_text(self.session.ground, self.dem_combo.currentLayer())
        html = info_html(self.measure.model, ground, self.target, self.current, target_pixel)
        self.results.show_info(html, len(self.points), self.measure.model.can_close,
                               self.target is not None)

    # -- dock life ------------------------------------------------------------------
    def showEvent(self, event):
        super().showEvent(event)
        self.overlay.set_points([(p.x, p.y) for p in self.points], self.closed_polygon)
        self.overlay.set_target(self.target)
        self._draw_photo()

    def closeEvent(self, event):
        self.photo_on_map.hide_photo()
        self.control.set_picking(False)
        self.footprints.set_drawing(False)
        self.overlay.clear()
        self.closed.emit()
        super().closeEvent(event)

    def _on_view_action(self, checked):
        # The panel's own toggle (View › Panels) hides the dock without a
        # closeEvent: clear the canvas all the same.
        if not checked:
            self.photo_on_map.hide_photo()
            self.control.set_picking(False)
            self.footprints.set_drawing(False)
            self.overlay.clear()
            self.closed.emit()

    def shutdown(self):
        """Take everything off the canvas, stop the decoder and the project
        connections: the dock can then be deleted."""
        project = QgsProject.instance()
        project.readProject.disconnect(self._load_project_settings)
        project.cleared.disconnect(self._load_project_settings)
        self.control.shutdown()
        self.footprints.shutdown()
        self.view.shutdown()
        self.photo_on_map.remove()
        self.overlay.remove()
