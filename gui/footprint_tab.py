"""The photo dock's "Footprints" tab: reference footprints drawn on the map
for the paper's calibration (and the rigorous method's).

The dock marks the photo corner to place next — TL, TR, BR, BL, a square
at that corner of the photo — and the user clicks its ground point on the
map (snapping honoured; Backspace takes the last one back).  The fourth
click puts a polygon named after the photo into a reference layer whose
``corner_order`` field records the order it was drawn in ("TL,TR,BR,BL":
vertex 0 is the top-left corner …); ``calibrate`` uses that order when its
CORNER_ORDER is automatic.  One footprint per photo: drawing a photo again
replaces its polygon, in one edit command of the layer's buffer."""

import os

from qgis.core import (
    QgsFeature,
    QgsGeometry,
    QgsMapLayer,
    QgsMapLayerProxyModel,
    QgsPointXY,
)
from qgis.gui import QgsMapLayerComboBox, QgsRubberBand
from qgis.PyQt.QtCore import QObject, Qt, pyqtSignal
from qgis.PyQt.QtGui import QColor, QKeySequence
from qgis.PyQt.QtWidgets import QComboBox, QHBoxLayout, QLabel, QVBoxLayout, QWidget

from ..adapter import compat, qgis_io
from ..adapter.compat import QShortcut
from ..adapter.messages import translate, user_message
from ..adapter.references import CORNER_NAMES
from ..adapter.styles import style_footprints
from ..core.errors import DirectGeoError
from .calibrate_task import calibration_path, run_calibrate
from .control_points import create_layer, edit, new_layer_path
from .map_tools import SnapClickTool
from .tool_button import tool_button

FOOTPRINT_FIELDS = [("photo", "string"), ("corner_order", "string")]
DRAWN_ORDER = ",".join(CORNER_NAMES)


def corner_pixel(name: str, width: float, height: float):
    """(col, row) of an image corner (the corner of the image itself)."""
    return {"TL": (0.0, 0.0), "TR": (width, 0.0), "BR": (width, height),
            "BL": (0.0, height)}[name]


class FootprintPanel(QWidget):
    """The layer, New layer, Draw, the method and Calibrate; a summary line."""

    layer_chosen = pyqtSignal(QgsMapLayer)

    def __init__(self, parent=None):
        super().__init__(parent)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 2, 0, 0)
        row = QHBoxLayout()
        row.setSpacing(2)
        self.layer_combo = QgsMapLayerComboBox()
        self.layer_combo.setFilters(QgsMapLayerProxyModel.Filter.PolygonLayer)
        self.layer_combo.setAllowEmptyLayer(True)
        self.layer_combo.setToolTip(translate("PhotoDock", "The reference-footprint layer "
                                              "(fields photo, corner_order)"))
        self.layer_combo.layerChanged.connect(self.layer_chosen)
        self.new_button = tool_button(
            "mActionNewGeoPackageLayer.svg", translate("PhotoDock", "New layer"),
            translate("PhotoDock", "a new reference-footprint GeoPackage beside the photos"))
        self.draw_button = tool_button(
            "mActionCapturePolygon.svg", translate("PhotoDock", "Draw footprints"),
            translate("PhotoDock", "click the ground point of the marked photo corner on the "
                      "map, four times; Backspace takes the last one back"))
        self.draw_button.setCheckable(True)
        self.method_combo = QComboBox()
        self.method_combo.addItems([translate("PhotoDock", "Rigorous"),
                                    translate("PhotoDock", "Paper")])
        self.method_combo.setToolTip(translate("PhotoDock", "The calibration method"))
        self.calibrate_button = tool_button(os.path.join(os.path.dirname(os.path.dirname(
            os.path.abspath(__file__))), "icons", "calibrate.svg"),
            translate("PhotoDock", "Calibrate"),
            translate("PhotoDock", "calibrate the camera from these footprints"))
        row.addWidget(self.layer_combo, 1)
        for widget in (self.new_button, self.draw_button, self.method_combo,
                       self.calibrate_button):
            row.addWidget(widget)
        layout.addLayout(row)
        self.summary = QLabel()
        self.summary.setWordWrap(True)
        self.summary.setAlignment(Qt.AlignmentFlag.AlignTop)
        layout.addWidget(self.summary, 1)


class FootprintTab(QObject):
    """The footprints of ``dock`` (a PhotoDock)."""

    def __init__(self, dock):
        super().__init__(dock)
        self.dock = dock
        self.panel = FootprintPanel()
        self.layer = None
        self.corners = []          # ground points (grid x, y) clicked for the open photo
        self.tool = SnapClickTool(dock.canvas)
        self.tool.clicked.connect(self.map_click)
        self.band = QgsRubberBand(dock.canvas, compat.LINE_GEOMETRY)
        # Not the open photo's footprint orange: the two lie on each other.
        self.band.setColor(QColor(230, 30, 200))
        self.band.setWidth(3)
        self.last_parameters = None
        self.panel.layer_chosen.connect(self.set_layer)
        self.panel.new_button.clicked.connect(self.new_layer)
        self.panel.draw_button.toggled.connect(self.set_drawing)
        self.panel.calibrate_button.clicked.connect(self.calibrate)
        dock.canvas.mapToolSet.connect(self._on_map_tool)
        shortcut = QShortcut(QKeySequence(Qt.Key.Key_Backspace), dock)
        shortcut.setContext(Qt.ShortcutContext.WidgetWithChildrenShortcut)
        shortcut.activated.connect(self.take_back)

    @property
    def drawing(self) -> bool:
        return self.panel.draw_button.isChecked()

    def set_layer(self, layer):
        ok = layer is None or layer.fields().indexOf("photo") >= 0
        if not ok:
            self.dock.status.say(translate("PhotoDock", "{0} has no field 'photo'.").format(
                layer.name()), "error")
        self.layer = layer if ok else None
        self.restart()

    def new_layer(self):
        session = self.dock.session
        if session.folder is None or session.epsg is None:
            self.dock.status.say(translate("PhotoDock", "Open a folder of photos with GPS "
                                           "positions first."), "warning")
            return None
        path = new_layer_path(session.folder, "reference_footprints")
        try:
            layer = create_layer(path, session.epsg,
                                 translate("PhotoDock", "DirectGeo reference footprints"),
                                 FOOTPRINT_FIELDS, "Polygon", "reference_footprints",
                                 style_footprints)
        except DirectGeoError as err:
            self.dock.status.say(user_message(err), "error")
            return None
        self.panel.layer_combo.setLayer(layer)
        return layer

    def set_drawing(self, on: bool):
        if self.panel.draw_button.isChecked() != on:
            self.panel.draw_button.setChecked(on)
            return
        if on:
            self.dock.control.set_picking(False)
            self.dock.canvas.setMapTool(self.tool)
        elif self.dock.canvas.mapTool() is self.tool:
            self.dock.canvas.unsetMapTool(self.tool)
        self.restart()

    def _on_map_tool(self, tool, *_):
        if tool is not self.tool and self.drawing:
            self.panel.draw_button.setChecked(False)

    def restart(self):
        """Forget the corners clicked (a new photo, layer or mode)."""
        self.corners = []
        self._show()

    def take_back(self):
        if self.corners:
            self.corners.pop()
            self._show()

    def map_click(self, map_point, _z=None):
        if self.layer is None or self.dock.current is None:
            self.dock.status.say(translate("PhotoDock", "Choose a footprint layer (or a new one) "
                                           "and a photo first."), "warning")
            return
        xy = self.dock.map_target.to_grid(map_point)
        if xy is None:
            return
        self.corners.append(xy)
        if len(self.corners) == 4:
            self._add_polygon()
        self._show()

    def _add_polygon(self):
        photo = os.path.basename(self.dock.current)
        feature = QgsFeature(self.layer.fields())
        geometry = QgsGeometry.fromPolygonXY([[QgsPointXY(x, y) for x, y in self.corners]])
        geometry.transform(qgis_io.transform(qgis_io.utm_crs(self.dock.session.epsg),
                                             self.layer.crs(), None))
        feature.setGeometry(geometry)
        feature.setAttribute(self.layer.fields().indexOf("photo"), photo)
        index = self.layer.fields().indexOf("corner_order")
        if index >= 0:
            feature.setAttribute(index, DRAWN_ORDER)
        old = [f.id() for f in self.layer.getFeatures()
               if str(f.attribute("photo") or "").lower() == photo.lower()]
        ok = edit(self.layer, translate("PhotoDock", "DirectGeo: reference footprint"), lambda: (
            self.layer.deleteFeatures(old) if old else True) and self.layer.addFeature(feature))
        self.corners = []
        self.dock.status.say(
            translate("PhotoDock", "Footprint of {0} drawn.").format(photo) if ok else
            translate("PhotoDock", "{0} cannot be edited.").format(self.layer.name()),
            "info" if ok else "error")

    def _show(self):
        """The next corner marked in the photo, the corners so far on the map."""
        view, session = self.dock.view, self.dock.session
        if self.drawing and self.dock.current is not None:
            width, height = view.image_size()
            name = CORNER_NAMES[len(self.corners)]
            view.set_control_marks([(*corner_pixel(name, width, height), name)], 0)
            self.panel.summary.setText(translate("PhotoDock", "Click the ground point of the "
                                                 "photo's {0} corner on the map ({1} of 4).")
                                       .format(name, len(self.corners) + 1))
        elif not self.dock.control.picking:
            self.dock.control.flow.draw()
        self.band.reset(compat.LINE_GEOMETRY)
        if self.corners and session.epsg is not None:
            points = [self.dock.control.flow.items.to_canvas(session.epsg, x, y)
                      for x, y in self.corners]
            self.band.setToGeometry(QgsGeometry.fromPolylineXY([p for p in points if p]))

    def calibrate(self):
        """``calibrate`` on the footprints (the method chosen), loaded at once."""
        if self.layer is None:
            self.dock.status.say(translate("PhotoDock", "Choose a footprint layer first."),
                                 "warning")
            return None
        session = self.dock.session
        path = calibration_path(self.layer, session.folder)
        self.last_parameters = {"PHOTOS": session.folder, "REFERENCE": self.layer,
                                "PHOTO_FIELD": "photo", "CORNER_ORDER": 0, "OUTPUT": path,
                                "METHOD": self.panel.method_combo.currentIndex()}
        dem = self.dock.dem_layer_in_use()
        if dem is not None and self.last_parameters["METHOD"] == 0:
            self.last_parameters["DEM"] = dem
        results, reason = run_calibrate(self.last_parameters, self.dock)
        if results is None:
            self.dock.status.say(reason, "error")
            self.panel.summary.setText(reason)
            return None
        self.dock.set_calibration_file(path)
        self.panel.summary.setText(translate("PhotoDock", "{0}: RMS footprint residual {1:.2f} m "
                                             "on {2} photos.").format(os.path.basename(path),
                                                                      results["RMSE_M"],
                                                                      results["PHOTOS_USED"]))
        return path

    def shutdown(self):
        self.dock.canvas.mapToolSet.disconnect(self._on_map_tool)
        if self.dock.canvas.mapTool() is self.tool:
            self.dock.canvas.unsetMapTool(self.tool)
        self.dock.canvas.scene().removeItem(self.band)

