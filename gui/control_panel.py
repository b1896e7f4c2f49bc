"""The photo dock's "Control points" tab: the control-point layer, the
picking switch, Calibrate, the table of the points with their residuals and
the fit's summary.  It shows what the dock's ``ControlFlow`` gives it and
says what the user asks through its signals."""

import math
import os

from qgis.core import QgsMapLayer, QgsMapLayerProxyModel
from qgis.gui import QgsMapLayerComboBox
from qgis.PyQt.QtCore import Qt, pyqtSignal
from qgis.PyQt.QtWidgets import (
    QAbstractItemView,
    QHBoxLayout,
    QLabel,
    QSizePolicy,
    QTableWidget,
    QTableWidgetItem,
    QVBoxLayout,
    QWidget,
)

from ..core.errors import QT_TRANSLATE_NOOP
from .tool_button import tool_button

CALIBRATE_ICON = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                              "icons", "calibrate.svg")
COLUMNS = (QT_TRANSLATE_NOOP("ControlPanel", "ID"), QT_TRANSLATE_NOOP("ControlPanel", "Name"),
           QT_TRANSLATE_NOOP("ControlPanel", "Photo"), QT_TRANSLATE_NOOP("ControlPanel", "col"),
           QT_TRANSLATE_NOOP("ControlPanel", "row"), QT_TRANSLATE_NOOP("ControlPanel", "X"),
           QT_TRANSLATE_NOOP("ControlPanel", "Y"), QT_TRANSLATE_NOOP("ControlPanel", "Z"),
           QT_TRANSLATE_NOOP("ControlPanel", "res m"),
           QT_TRANSLATE_NOOP("ControlPanel", "res px"),
           QT_TRANSLATE_NOOP("ControlPanel", "LOO m"))


class ControlPanel(QWidget):
    """``layer_chosen(layer)``, ``new_clicked``, ``pick_toggled(on)``,
    ``calibrate_clicked``, ``delete_clicked``, ``row_selected(fid)``
    (None: none; the fids of rows not yet saved are negative)."""

    layer_chosen = pyqtSignal(QgsMapLayer)
    new_clicked = pyqtSignal()
    pick_toggled = pyqtSignal(bool)
    calibrate_clicked = pyqtSignal()
    delete_clicked = pyqtSignal()
    row_selected = pyqtSignal(object)

    def __init__(self, parent=None):
        super().__init__(parent)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 2, 0, 0)
        layout.setSpacing(2)
        row = QHBoxLayout()
        row.setSpacing(2)
        self.layer_combo = QgsMapLayerComboBox()
        self.layer_combo.setFilters(QgsMapLayerProxyModel.Filter.PointLayer)
        self.layer_combo.setAllowEmptyLayer(True)
        self.layer_combo.setToolTip(self.tr("The control-point layer (fields photo, col, row, z)"))
        self.layer_combo.layerChanged.connect(self.layer_chosen)
        self.new_button = tool_button("mActionNewGeoPackageLayer.svg", self.tr("New layer"),
                                      self.tr("a new control-point GeoPackage beside the photos"),
                                      self.new_clicked)
        self.pick_button = tool_button("mActionCapturePoint.svg", self.tr("Pick control points"),
                                       self.tr("click a pixel in the photo, then the same place "
                                               "on the map (or the other way round); Shift+click "
                                               "moves the selected point; Esc cancels"))
        self.pick_button.setCheckable(True)
        self.pick_button.toggled.connect(self.pick_toggled)
        self.delete_button = tool_button("mActionDeleteSelected.svg", self.tr("Delete"),
                                         self.tr("delete the selected control point (Delete)"),
                                         self.delete_clicked)
        self.calibrate_button = tool_button(CALIBRATE_ICON, self.tr("Calibrate"),
                                            self.tr("calibrate the camera from these points"),
                                            self.calibrate_clicked)
        self.calibrate_button.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextBesideIcon)
        row.addWidget(self.layer_combo, 1)
        for button in (self.new_button, self.pick_button, self.delete_button,
                       self.calibrate_button):
            row.addWidget(button)
        layout.addLayout(row)
        self.table = QTableWidget(0, len(COLUMNS))
        self.table.setHorizontalHeaderLabels([self.tr(c) for c in COLUMNS])
        self.table.setSelectionBehavior(QAbstractItemView.SelectionBehavior.SelectRows)
        self.table.setSelectionMode(QAbstractItemView.SelectionMode.SingleSelection)
        self.table.setEditTriggers(QAbstractItemView.EditTrigger.NoEditTriggers)
        self.table.verticalHeader().setVisible(False)
        self.table.itemSelectionChanged.connect(self._on_selection)
        # Small by default (the photo gets the room); the splitter gives it more.
        self.table.setMinimumHeight(3 * self.table.fontMetrics().lineSpacing())
        self.table.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Ignored)
        layout.addWidget(self.table, 1)
        self.summary = QLabel()
        self.summary.setWordWrap(True)
        self.summary.hide()
        layout.addWidget(self.summary)

    def show_rows(self, rows, residuals, loo_m, selected_fid=None):
        """The table of ``rows`` (``ControlPoint``) with ``residuals``
        {fid: (metres, pixels)} and leave-one-photo-out errors ``loo_m``
        {fid: metres}; the row of ``selected_fid`` selected."""
        blocked = self.table.blockSignals(True)
        self.table.clearSelection()  # only ``selected_fid``'s row stays selected
        self.table.setRowCount(len(rows))
        for i, r in enumerate(rows):
            res_m, res_px = residuals.get(r.fid, (math.nan, math.nan))
            values = (str(r.gcp_id), r.name, r.photo, "%.1f" % r.col, "%.1f" % r.row,
                      "%.3f" % r.x, "%.3f" % r.y, _text(r.z, "%.2f"), _text(res_m, "%.2f"),
                      _text(res_px, "%.1f"), _text(loo_m.get(r.fid), "%.2f"))
            for j, value in enumerate(values):
                item = QTableWidgetItem(value)
                item.setData(Qt.ItemDataRole.UserRole, r.fid)
                self.table.setItem(i, j, item)
            if r.fid == selected_fid:
                self.table.selectRow(i)
        self.table.resizeColumnsToContents()
        self.table.blockSignals(blocked)

    def show_summary(self, text: str):
        self.summary.setText(text)
        self.summary.setVisible(bool(text))

    def select_fid(self, fid):
        for i in range(self.table.rowCount()):
            if self.table.item(i, 0).data(Qt.ItemDataRole.UserRole) == fid:
                self.table.selectRow(i)
                return

    def selected_fid(self):
        rows = self.table.selectionModel().selectedRows()
        return self.table.item(rows[0].row(), 0).data(Qt.ItemDataRole.UserRole) if rows else None

    def _on_selection(self):
        fid = self.selected_fid()
        self.row_selected.emit(fid)


def _text(value, fmt):
    return fmt % value if value is not None and math.isfinite(value) else ""
