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

from qgis.core import (
    QgsCoordinateReferenceSystem,
    QgsCoordinateTransform,
    QgsCsException,
    QgsMapLayerProxyModel,
    QgsPointXY,
    QgsProject,
    QgsRectangle,
    QgsSettings,
)
from qgis.gui import QgsCollapsibleGroupBox, QgsMapLayerComboBox
from qgis.PyQt.QtCore import Qt, pyqtSignal
from qgis.PyQt.QtGui import QCursor, QGuiApplication
from qgis.PyQt.QtWidgets import (
    QApplication,
    QComboBox,
    QDockWidget,
    QDoubleSpinBox,
    QFileDialog,
    QFormLayout,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QListWidget,
    QListWidgetItem,
    QMenu,
    QPushButton,
    QSplitter,
    QTextBrowser,
    QToolButton,
    QVBoxLayout,
    QWidget,
)

from ..adapter import qgis_io
from ..adapter.compat import QAction
from ..adapter.messages import user_message
from ..core import mapping
from ..core.codes import Ground, PixelStatus
from ..core.errors import DirectGeoError
from ..core.geometry import geodesy, measure
from ..core.io.calibration_file import camera_mismatch
from .canvas_items import CanvasOverlay
from .photo_view import PhotoView
from .points_layer import GroundPoint, PointsWriter
from .session import PhotoSession

PROJECT_SCOPE = "DirectGeo"
SETTINGS_PREFIX = "DirectGeo/"
# The ground combo's entries, in order: its index is the Ground value.
GROUND_CHOICES = (Ground.PLANE, Ground.DEM, Ground.Z)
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
        self.points = []             # GroundPoint, in click order
        self._saved = {}             # destination (GeoPackage path or None) → points saved
        self.closed_polygon = False
        self.target = None           # (x, y) in the grid: the last map → photo click
        self.gpkg_path = None        # GeoPackage the points go to (None: a memory layer)
        self.message = ""
        self._dem = None             # ((layer id, epsg), Dem): the DEM last read
        self._fixed_z_set = False
        self._loading_ground = False  # the project's ground is being applied
        self._build_ui()
        self.toggleViewAction().triggered.connect(self._on_view_action)
        project = QgsProject.instance()
        project.readProject.connect(self._load_project_settings)
        project.cleared.connect(self._load_project_settings)
        self._load_project_settings()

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
        ground_row = QHBoxLayout()
        self.ground_combo = QComboBox()
        self.ground_combo.addItems([self.tr("Metadata plane"), self.tr("DEM"),
                                    self.tr("Fixed Z")])
        self.ground_combo.setToolTip(self.tr(
            "Metadata plane: Z = absolute − relative altitude of each photo; DEM: a raster "
            "layer of the project (heights in the photos' vertical reference); Fixed Z: a "
            "known height in metres"))
        self.ground_combo.currentIndexChanged.connect(self._on_ground_mode)
        self.dem_combo = QgsMapLayerComboBox()
        self.dem_combo.setFilters(QgsMapLayerProxyModel.Filter.RasterLayer)
        self.dem_combo.layerChanged.connect(lambda _: self._ground_widget_changed(Ground.DEM))
        self.z_spin = QDoubleSpinBox()
        self.z_spin.setRange(-1000.0, 10000.0)
        self.z_spin.setDecimals(2)
        self.z_spin.setSuffix(" m")
        self.z_spin.setKeyboardTracking(False)
        self.z_spin.valueChanged.connect(lambda _: self._ground_widget_changed(Ground.Z))
        ground_row.addWidget(self.ground_combo)
        ground_row.addWidget(self.dem_combo, 1)
        ground_row.addWidget(self.z_spin)
        form.addRow(self.tr("Ground"), ground_row)
        layout.addWidget(setup)
        self._enable_ground_widgets()

        self.message_label = QLabel()
        self.message_label.setWordWrap(True)
        self.message_label.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.message_label.hide()
        layout.addWidget(self.message_label)

        splitter = QSplitter(Qt.Orientation.Vertical)
        self.view = PhotoView()
        self.view.set_placeholder(self.tr(
            "Open a folder or a photo, or pick a photo on the map.\n\nClick the photo to see "
            "the ground point on the map; successive clicks measure."))
        self.view.pixelClicked.connect(self.add_pixel)
        splitter.addWidget(self.view)

        panel = QWidget()
        panel_layout = QVBoxLayout(panel)
        panel_layout.setContentsMargins(0, 0, 0, 0)
        panel_layout.setSpacing(4)
        self.info = QTextBrowser()
        self.info.setOpenLinks(False)
        self.info.setMinimumHeight(110)
        panel_layout.addWidget(self.info, 1)
        buttons = QHBoxLayout()
        self.copy_button = QPushButton(self.tr("Copy"))
        self.copy_button.setToolTip(self.tr("Copy the coordinates and the measurement"))
        self.copy_button.clicked.connect(self.copy_info)
        self.close_button = QPushButton(self.tr("Close"))
        self.close_button.setToolTip(self.tr(
            "Close the polygon and measure its area (or click the first point again)"))
        self.close_button.clicked.connect(self.close_polygon)
        self.undo_button = QPushButton(self.tr("Undo"))
        self.undo_button.setToolTip(self.tr("Remove the last point"))
        self.undo_button.clicked.connect(self.undo)
        self.clear_button = QPushButton(self.tr("Clear"))
        self.clear_button.setToolTip(self.tr("Forget the points and the map point"))
        self.clear_button.clicked.connect(self.clear_points)
        self.save_button = QToolButton()
        self.save_button.setPopupMode(QToolButton.ToolButtonPopupMode.MenuButtonPopup)
        self.save_button.setToolTip(self.tr(
            "Append the points to a layer with the fields of 'Pixels to ground'"))
        save_menu = QMenu(self.save_button)
        self.save_memory_action = QAction(self.tr("Save points to a memory layer"), save_menu)
        self.save_memory_action.triggered.connect(lambda: self.save_points(None))
        self.save_gpkg_action = QAction(self.tr("Save points to a GeoPackage…"), save_menu)
        self.save_gpkg_action.triggered.connect(self.choose_gpkg_and_save)
        save_menu.addAction(self.save_memory_action)
        save_menu.addAction(self.save_gpkg_action)
        self.save_button.setMenu(save_menu)
        self.save_button.setText(self.tr("Save points"))
        self.save_button.clicked.connect(lambda: self.save_points(self.gpkg_path))
        for button in (self.copy_button, self.close_button, self.undo_button,
                       self.clear_button, self.save_button):
            buttons.addWidget(button)
        panel_layout.addLayout(buttons)
        self.here_label = QLabel()
        self.here_label.setWordWrap(True)
        self.here_list = QListWidget()
        self.here_list.setMaximumHeight(110)
        self.here_list.itemActivated.connect(self._on_here_item)
        self.here_list.itemClicked.connect(self._on_here_item)
        panel_layout.addWidget(self.here_label)
        panel_layout.addWidget(self.here_list)
        splitter.addWidget(panel)
        splitter.setStretchFactor(0, 3)
        splitter.setStretchFactor(1, 2)
        splitter.setSizes([420, 280])
        layout.addWidget(splitter, 1)
        self.setWidget(root)
        self._show_here([])
        self._update_info()

    # -- messages ---------------------------------------------------------------
    def _say(self, text: str, level: str = "info"):
        """Show a message above the photo (info, warning or error); "" hides it."""
        self.message = text
        color = {"info": "#2e6b2a", "warning": "#a05a00", "error": "#b02020"}[level]
        self.message_label.setStyleSheet("color: %s;" % color)
        self.message_label.setText(text)
        self.message_label.setVisible(bool(text))

    def _say_all(self, notes):
        """Show several ``(text, level)`` notes at the level of the worst."""
        order = ("info", "warning", "error")
        level = max((lv for _, lv in notes), key=order.index, default="info")
        self._say(" ".join(text for text, _ in notes), level)

    # -- project and settings -------------------------------------------------
    def _load_project_settings(self, *_):
        """The calibration file, GeoPackage and ground the project remembers."""
        project = QgsProject.instance()
        mode, _ = project.readNumEntry(PROJECT_SCOPE, "ground_mode", Ground.PLANE)
        dem_id, _ = project.readEntry(PROJECT_SCOPE, "ground_dem", "")
        z, has_z = project.readDoubleEntry(PROJECT_SCOPE, "ground_z", 0.0)
        layer = project.mapLayer(dem_id) if dem_id else None
        if mode not in GROUND_CHOICES or (mode == Ground.DEM and layer is None):
            mode = Ground.PLANE  # a DEM layer since removed: the metadata plane
        self._loading_ground = True
        try:
            self.set_ground(mode, layer=layer, z=z if has_z and mode == Ground.Z else None)
        finally:
            self._loading_ground = False
        calibration, _ = project.readEntry(PROJECT_SCOPE, "calibration", "")
        gpkg, _ = project.readEntry(PROJECT_SCOPE, "points_gpkg", "")
        self.gpkg_path = project.readPath(gpkg) if gpkg else None
        path = project.readPath(calibration) if calibration else None
        if not self.set_calibration_file(path, remember=False):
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
        try:
            paths = self.session.open_folder(folder)
        except DirectGeoError as err:  # missing, unreadable
            self._say(user_message(err), "error")
            return False
        self._set_setting("last_folder", self.session.folder)
        if self.points and self.points[0].epsg != self.session.epsg:
            self.clear_points()  # they are in another grid
        self.overlay.set_epsg(self.session.epsg)
        self.current = None
        self.view.clear()
        self.photo_combo.clear()
        for path in paths:
            self.photo_combo.addItem(os.path.basename(path), path)
        self._apply_ground()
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
        drawn = self._draw_photo(centre=True)
        if drawn is not None:
            notes.insert(0, drawn)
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
        heading = measure.heading_arrow(mapper)
        self.overlay.set_photo(None if ring is None else ring[:, :2], mapper.position[:2],
                               heading)
        if centre:
            self._centre_map_on(ring[:, :2] if ring is not None else [mapper.position[:2]])
        if ring is None:
            return self.tr("{0}: the footprint misses the ground.").format(name), "warning"
        if clipped:
            return (self.tr("{0}: the footprint sees the horizon; it is cut at {1:.0f} m.")
                    .format(name, mapping.DEFAULT_FOOTPRINT_RANGE_M), "info")
        return None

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
            project = QgsProject.instance()
            project.writeEntry(PROJECT_SCOPE, "calibration",
                               project.writePath(path) if doc is not None else "")
        self._mapping_changed([] if doc is None else [(self.tr(
            "Calibration {0} ({1} method).").format(os.path.basename(path), doc["method"]),
            "info")])
        return True

    def set_ground(self, mode: Ground, layer=None, z=None):
        """Choose the ground: Ground.PLANE, Ground.DEM (``layer``, a raster
        layer) or Ground.Z (``z`` metres)."""
        if layer is not None:
            self.dem_combo.setLayer(layer)
        if z is not None:
            self._fixed_z_set = True
            self.z_spin.blockSignals(True)
            self.z_spin.setValue(z)
            self.z_spin.blockSignals(False)
        if self.ground_combo.currentIndex() == mode:
            self._apply_ground()
        else:
            self.ground_combo.setCurrentIndex(mode)  # applies it

    def _enable_ground_widgets(self):
        mode = self.ground_combo.currentIndex()
        self.dem_combo.setEnabled(mode == Ground.DEM)
        self.z_spin.setEnabled(mode == Ground.Z)

    def _on_ground_mode(self, mode: int):
        self._enable_ground_widgets()
        if mode == Ground.Z and not self._fixed_z_set and self.current is not None:
            # Start from the photo's own ground height rather than 0.
            ground_z = self.session.meta(self.current).ground_z
            if ground_z is not None:
                self.z_spin.blockSignals(True)
                self.z_spin.setValue(ground_z)
                self.z_spin.blockSignals(False)
        self._fixed_z_set = self._fixed_z_set or mode == Ground.Z
        self._apply_ground()

    def _ground_widget_changed(self, mode: int):
        if self.ground_combo.currentIndex() == mode:
            self._apply_ground()

    def _apply_ground(self):
        spec = self._ground_spec()
        if spec != self.session.ground:
            self.session.set_ground(spec)
            self._mapping_changed()
        if not self._loading_ground:
            self._remember_ground()

    def _remember_ground(self):
        """The ground choice goes into the project, like the calibration."""
        project = QgsProject.instance()
        mode = self.ground_combo.currentIndex()
        layer = self.dem_combo.currentLayer()
        project.writeEntry(PROJECT_SCOPE, "ground_mode", mode)
        project.writeEntry(PROJECT_SCOPE, "ground_dem",
                           layer.id() if mode == Ground.DEM and layer is not None else "")
        if mode == Ground.Z:
            project.writeEntryDouble(PROJECT_SCOPE, "ground_z", float(self.z_spin.value()))
        else:
            project.removeEntry(PROJECT_SCOPE, "ground_z")

    def _ground_spec(self) -> mapping.GroundSpec:
        """The ground the widgets choose; the metadata plane (with the reason
        said) when the chosen DEM cannot be used."""
        mode = self.ground_combo.currentIndex()
        if mode == Ground.Z:
            return mapping.GroundSpec(known=Ground.Z, value=float(self.z_spin.value()))
        if mode != Ground.DEM or self.session.epsg is None:
            return mapping.GroundSpec()
        layer = self.dem_combo.currentLayer()
        if layer is None:
            self._dem = None
            self._say(self.tr("No DEM layer in the project: the ground is the metadata plane."),
                      "warning")
            return mapping.GroundSpec()
        key = (layer.id(), self.session.epsg)
        if self._dem is None or self._dem[0] != key:
            try:
                with wait_cursor():
                    self._dem = (key, qgis_io.read_dem(layer, self.session.epsg))
            except DirectGeoError as err:
                self._say(self.tr("{0} The ground is the metadata plane.").format(
                    user_message(err)), "error")
                return mapping.GroundSpec()
        return mapping.GroundSpec(known=Ground.DEM, dem=self._dem[1])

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
        self.points = kept
        self.closed_polygon = self.closed_polygon and len(kept) >= 3
        self._points_changed(centre=False)
        if self.target is not None:
            self._update_crosshair()
            self._list_photos_at_target()
        if note:
            notes.append(note)
        if dropped:
            notes.append((self.tr("{0} point(s) dropped: their rays miss the new ground.")
                          .format(dropped), "warning"))
        if notes:
            self._say_all(notes)

    # -- pixel → ground ---------------------------------------------------------
    def _ground_point(self, path, col, row):
        """The ground point of a pixel, or None when its ray misses."""
        mapper = self.session.mapper(path)
        xyz, ok, rng = mapper.pixel_to_ground([col], [row])
        if not ok[0]:
            return None
        x, y, z = (float(v) for v in xyz[0])
        lon, lat = geodesy.utm_to_lonlat(x, y, mapper.epsg)
        return GroundPoint(path=path, col=float(col), row=float(row), x=x, y=y, z=z,
                           lat=float(lat), lon=float(lon), range_m=float(rng[0]),
                           method=mapper.method, epsg=mapper.epsg)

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
        if self.closed_polygon:
            self.points, self.closed_polygon = [], False
        self.points.append(point)
        self._say("")
        self._points_changed(centre=True)

    def _is_on_first_point(self, col, row) -> bool:
        if len(self.points) < 3 or self.closed_polygon or self.points[0].path != self.current:
            return False
        first = self.view.image_to_view(self.points[0].col, self.points[0].row)
        here = self.view.image_to_view(col, row)
        return math.hypot(first.x() - here.x(), first.y() - here.y()) <= CLOSE_TOLERANCE_PX

    def close_polygon(self):
        if len(self.points) < 3:
            self._say(self.tr("A polygon needs three points."), "warning")
            return
        self.closed_polygon = True
        self._points_changed(centre=False)

    def undo(self):
        if self.closed_polygon:
            self.closed_polygon = False
        elif self.points:
            self.points.pop()
        self._points_changed(centre=False)

    def clear_points(self):
        self.points, self.closed_polygon, self.target = [], False, None
        self.overlay.set_target(None)
        self.view.set_crosshair(None)
        self._show_here([])
        self._points_changed(centre=False)

    def measurement(self):
        """The ``core.measure.Measurement`` of the points (None under two)."""
        if len(self.points) < 2:
            return None
        return measure.measure([(p.x, p.y) for p in self.points], self.points[0].epsg,
                               self.closed_polygon)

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
        if self.session.epsg is None:
            self._say(self.tr("Open a folder of photos with GPS positions first."), "warning")
            return None
        ct = QgsCoordinateTransform(self.canvas.mapSettings().destinationCrs(),
                                    QgsCoordinateReferenceSystem("EPSG:%d" % self.session.epsg),
                                    QgsProject.instance().transformContext())
        try:
            p = ct.transform(QgsPointXY(map_point))
        except QgsCsException:
            self._say(self.tr("This map point has no coordinates in the photos' UTM zone."),
                      "error")
            return None
        return p.x(), p.y()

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
        self.here_list.clear()
        for path, col, row, distance in found:
            item = QListWidgetItem(self.tr("{0} · {1:.0f} m · col {2:.0f}, row {3:.0f}").format(
                os.path.basename(path), distance, col, row))
            item.setToolTip(self.tr("Camera {0:.1f} m from the map point; the point is at col "
                                    "{1:.1f}, row {2:.1f}").format(distance, col, row))
            item.setData(Qt.ItemDataRole.UserRole, path)
            self.here_list.addItem(item)
        self.here_list.setVisible(bool(found))
        self.here_label.setVisible(self.target is not None)
        if self.target is not None and not found:
            self.here_label.setText(self.tr("No photo of the folder sees the map point."))
        else:
            self.here_label.setText(self.tr(
                "Photos that see the map point (nearest camera first; click to open):"))

    def _on_here_item(self, item):
        path = item.data(Qt.ItemDataRole.UserRole)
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
        self.info.setHtml(self._info_html())
        n = len(self.points)
        self.copy_button.setEnabled(n > 0 or self.target is not None)
        self.close_button.setEnabled(n >= 3 and not self.closed_polygon)
        self.undo_button.setEnabled(n > 0)
        self.clear_button.setEnabled(n > 0 or self.target is not None)
        self.save_button.setEnabled(n > 0)

    def _info_html(self) -> str:
        parts = []
        if self.points:
            p = self.points[-1]
            parts.append("<br>".join([
                self.tr("<b>Point {0}</b> · {1} · col {2:.2f}, row {3:.2f}").format(
                    len(self.points), p.photo, p.col, p.row),
                self.tr("X {0:.3f}, Y {1:.3f}, Z {2:.3f} m · EPSG:{3}").format(
                    p.x, p.y, p.z, p.epsg),
                self.tr("lat {0:.7f}°, lon {1:.7f}°").format(p.lat, p.lon),
                self.tr("range {0:.1f} m · {1} · {2}").format(p.range_m, p.method,
                                                              self._ground_text())]))
        m = self.measurement()
        if m is not None:
            n = len(self.points)
            total = self.tr("Perimeter") if m.closed else self.tr("Total")
            lines = [self.tr("<b>{0}: {1:.2f} m</b> (grid {2:.2f} m)").format(
                total, m.total_m, m.total_grid_m)]
            if m.area_m2 is not None:
                lines.append(self.tr("<b>Area: {0:.2f} m²</b> (grid {1:.2f} m²)").format(
                    m.area_m2, m.area_grid_m2))
            lines += [self.tr("{0}→{1}: {2:.2f} m (grid {3:.2f} m)").format(
                i + 1, (i + 1) % n + 1, d, g)
                for i, (d, g) in enumerate(zip(m.segments_m, m.segments_grid_m))]
            lines.append(self.tr("<i>Horizontal, on the WGS 84 ellipsoid; grid: in the UTM "
                                 "plane.</i>"))
            parts.append("<br>".join(lines))
        if self.target is not None:
            text = self.tr("<b>Map point</b> X {0:.3f}, Y {1:.3f}").format(*self.target)
            if self.current is not None:
                col, row, status = self._target_pixel()
                if status == PixelStatus.INSIDE:
                    text += self.tr(" → col {0:.2f}, row {1:.2f} of {2}").format(
                        col, row, os.path.basename(self.current))
                else:
                    text += " → " + self.tr("not on {0}").format(os.path.basename(self.current))
            parts.append(text)
        if not parts:
            return self.tr("Click the photo: the ground point appears on the map. Click again "
                           "to measure; click the first point again (or Close) for an area. "
                           "The map → photo tool shows a map point in the photos.")
        return "<br><br>".join(parts)

    def copy_info(self):
        QGuiApplication.clipboard().setText(self.info.toPlainText())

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
            project = QgsProject.instance()
            project.writeEntry(PROJECT_SCOPE, "points_gpkg",
                               project.writePath(gpkg_path) if gpkg_path else "")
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
