"""The photo dock's control-point workbench: the "Control points" tab
(``ControlPanel``), its logic (``ControlFlow``), its map tool (a click,
snapped as the project's snapping says) and calibrating from the points.

While picking is on, clicks on the photo and on the map make control points
instead of measuring; Esc cancels a half-made point, Delete removes the
selected one, Shift+click in the photo moves it."""

import math
import os

from qgis.core import QgsPointXY, QgsProject
from qgis.PyQt.QtCore import QObject, Qt
from qgis.PyQt.QtGui import QKeySequence

from ..adapter.compat import QShortcut
from ..adapter.messages import translate
from .calibrate_task import calibrate_parameters, calibration_path, run_calibrate
from .control_flow import ControlFlow
from .control_panel import ControlPanel
from .map_point import canvas_to_grid
from .map_tools import SnapClickTool

VECTOR_SCREEN_FRACTION = 0.15  # the largest residual vector drawn about this long on screen


class ControlTab(QObject):
    """The workbench of ``dock`` (a PhotoDock: its session, canvas, view,
    map point, messages and calibration)."""

    def __init__(self, dock):
        super().__init__(dock)
        self.dock = dock
        self.panel = ControlPanel()
        self.flow = ControlFlow(dock.session, dock.canvas, dock.view, dock.map_target,
                                lambda: dock.current, dock.status.say, self)
        self.tool = SnapClickTool(dock.canvas)
        self.tool.clicked.connect(self.flow.map_click)
        self.last_parameters = None   # of the last calibration run from the dock
        self.last_rms = None          # its points' (before, after) RMS: (m, px, n) each
        self.panel.layer_chosen.connect(self._on_layer)
        self.panel.new_clicked.connect(self.new_layer)
        self.panel.pick_toggled.connect(self.set_picking)
        self.panel.delete_clicked.connect(self.flow.delete_selected)
        self.panel.calibrate_clicked.connect(self.calibrate)
        self.panel.row_selected.connect(self.flow.select)
        self.flow.changed.connect(self._show)
        dock.view.pixelShiftClicked.connect(self._move)
        dock.canvas.mapToolSet.connect(self._on_map_tool)
        for key, slot in ((Qt.Key.Key_Escape, self.flow.cancel),
                          (Qt.Key.Key_Delete, self.flow.delete_selected)):
            shortcut = QShortcut(QKeySequence(key), dock)
            shortcut.setContext(Qt.ShortcutContext.WidgetWithChildrenShortcut)
            shortcut.activated.connect(slot)

    @property
    def picking(self) -> bool:
        return self.panel.pick_button.isChecked()

    def set_picking(self, on: bool):
        """Picking on: the map tool is the control-point click; off: it goes."""
        if self.panel.pick_button.isChecked() != on:
            self.panel.pick_button.setChecked(on)  # comes back here through the signal
            return
        if on:
            self.dock.footprints.set_drawing(False)
            self.dock.canvas.setMapTool(self.tool)
            if self.flow.layer is None:
                self.flow.say(translate("PhotoDock", "Choose a control-point layer or make a "
                                        "new one first."), "warning")
        else:
            self.flow.cancel()
            if self.dock.canvas.mapTool() is self.tool:
                self.dock.canvas.unsetMapTool(self.tool)

    def _on_map_tool(self, tool, *_):
        if tool is not self.tool and self.picking:
            self.panel.pick_button.setChecked(False)  # another tool took the map

    def new_layer(self):
        """A new control-point GeoPackage beside the photos, in use at once."""
        layer = self.flow.new_layer()
        if layer is not None:
            self.panel.layer_combo.setLayer(layer)
        return layer

    def _on_layer(self, layer):
        if self.flow.set_layer(layer) or layer is None:
            self.dock.entries.set_control_layer(layer.id() if layer is not None else "")

    def load_project(self):
        """The control-point layer the project remembers (if still there)."""
        layer_id = self.dock.entries.control_layer()
        layer = QgsProject.instance().mapLayer(layer_id) if layer_id else None
        blocked = self.panel.layer_combo.blockSignals(True)
        self.panel.layer_combo.setLayer(layer)
        self.panel.layer_combo.blockSignals(blocked)
        self.flow.set_layer(layer)

    def folder_changed(self):
        """A new folder (perhaps another grid): the rows are read again."""
        self.flow.set_layer(self.flow.layer)

    def _move(self, col, row):
        if self.picking and self.dock.current is not None:
            self.flow.move_selected(self.dock.current, col, row)

    def _show(self):
        self.panel.show_rows(self.flow.points.rows() if self.flow.points else [],
                             self.flow.residuals, self.flow.loo_m, self.flow.selected)

    # -- calibrating ---------------------------------------------------------------
    def calibrate(self):
        """Run ``calibrate`` on the layer (with the DEM in use), write the
        calibration beside it under a new name, load it, and show the points'
        residuals before and after."""
        layer, session = self.flow.layer, self.dock.session
        if layer is None:
            self.flow.say(translate("PhotoDock", "Choose a control-point layer or make a new "
                                    "one first."), "warning")
            return None
        before = self.flow.rms()
        path = calibration_path(layer, session.folder)
        self.last_parameters = calibrate_parameters(session.folder, layer,
                                                    self.dock.dem_layer_in_use(), path)
        results, reason = run_calibrate(self.last_parameters, self.dock)
        if results is None:
            self.flow.say(reason, "error")
            self.panel.show_summary(reason)
            return None
        self.dock.set_calibration_file(path)
        self.flow.set_leave_one_out(self.dock.session.doc)
        self.flow.refresh()
        after = self.flow.rms()
        self.last_rms = (before, after)
        exaggeration = self._exaggeration()
        self.flow.show_vectors(exaggeration)
        doc = session.doc or {}
        self.panel.show_summary(translate("PhotoDock", 
            "{0}: RMS {1} → {2} on {3} points; leave-one-photo-out RMS {4}. Residual vectors "
            "× {5:g} on the map.").format(
            os.path.basename(path), _rms_text(before), _rms_text(after), after[2],
            _metres(doc.get("loo_rmse_m")), exaggeration))
        return path

    def _exaggeration(self) -> float:
        """A round factor (1, 2 or 5 × a power of ten) that draws the largest
        residual 40–100 % of VECTOR_SCREEN_FRACTION of the canvas width long."""
        largest = max([m for m, _ in self.flow.residuals.values() if math.isfinite(m)],
                      default=0.0)
        if largest <= 0.0:
            return 1.0
        extent, crs = self.dock.canvas.extent(), self.dock.canvas.mapSettings().destinationCrs()
        ends = [canvas_to_grid(QgsPointXY(x, extent.center().y()), crs, self.dock.session.epsg)[0]
                for x in (extent.xMinimum(), extent.xMaximum())]
        if None in ends:
            return 1.0
        target = math.dist(*ends) * VECTOR_SCREEN_FRACTION
        raw = max(target / largest, 1.0)
        decade = 10 ** math.floor(math.log10(raw))
        return float(max(step * decade for step in (1, 2, 5) if step * decade <= raw))

    def shutdown(self):
        self.dock.canvas.mapToolSet.disconnect(self._on_map_tool)
        if self.dock.canvas.mapTool() is self.tool:
            self.dock.canvas.unsetMapTool(self.tool)
        self.flow.shutdown()


def _rms_text(rms) -> str:
    m, px, n = rms
    return translate("PhotoDock", "{0:.2f} m ({1:.1f} px)").format(m, px) if n else "–"


def _metres(value) -> str:
    return "%.2f m" % value if isinstance(value, (int, float)) and math.isfinite(value) else "–"
