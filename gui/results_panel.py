"""The photo dock's results, below the photo, as tabs of a fixed, small
height (the photo gets the room): "Points" — the measurement's buttons and
the information text — and "Photos here", the photos that see the map
point (the dock adds its calibration and ground tab).  It shows what the
dock gives it and says what the user asks through its buttons' signals; it
holds no state of its own."""

import os

from qgis.PyQt.QtCore import Qt, pyqtSignal
from qgis.PyQt.QtGui import QGuiApplication
from qgis.PyQt.QtWidgets import (
    QHBoxLayout,
    QLabel,
    QListWidget,
    QListWidgetItem,
    QMenu,
    QSizePolicy,
    QTabWidget,
    QTextBrowser,
    QToolButton,
    QVBoxLayout,
    QWidget,
)

from ..adapter.compat import QAction
from .tool_button import tool_button


class ResultsPanel(QTabWidget):
    """``close_clicked``, ``undo_clicked``, ``clear_clicked``: the measurement's
    buttons; ``save_clicked``: save to the last destination; ``save_memory``,
    ``save_geopackage``: the save menu; ``photo_chosen(path)``: a photo of the
    list clicked."""

    close_clicked = pyqtSignal()
    undo_clicked = pyqtSignal()
    clear_clicked = pyqtSignal()
    save_clicked = pyqtSignal()
    save_memory = pyqtSignal()
    save_geopackage = pyqtSignal()
    photo_chosen = pyqtSignal(str)

    def __init__(self, parent=None):
        super().__init__(parent)
        self.setDocumentMode(True)
        # Every tab in sight on a narrow dock: names elided (whole in the
        # tooltips), no scroll arrows.
        self.tabBar().setUsesScrollButtons(False)
        self.setElideMode(Qt.TextElideMode.ElideRight)
        points = QWidget()
        layout = QVBoxLayout(points)
        layout.setContentsMargins(0, 2, 0, 0)
        layout.setSpacing(2)
        self.copy_button = tool_button("mActionEditCopy.svg", self.tr("Copy"), self.tr(
            "copy the coordinates and the measurement"), self.copy)
        self.close_button = tool_button("mActionCapturePolygon.svg", self.tr("Close"), self.tr(
            "close the polygon and measure its area (or click the first point again)"),
            self.close_clicked)
        self.undo_button = tool_button("mActionUndo.svg", self.tr("Undo"),
                                       self.tr("remove the last point"), self.undo_clicked)
        self.clear_button = tool_button("mActionDeleteSelected.svg", self.tr("Clear"), self.tr(
            "forget the points and the map point"), self.clear_clicked)
        self.save_button = tool_button("mActionFileSave.svg", self.tr("Save points"), self.tr(
            "append the points to a layer with the fields of 'Pixels to ground'"),
            self.save_clicked)
        self.save_button.setPopupMode(QToolButton.ToolButtonPopupMode.MenuButtonPopup)
        save_menu = QMenu(self.save_button)
        self.save_memory_action = QAction(self.tr("Save points to a memory layer"), save_menu)
        self.save_memory_action.triggered.connect(self.save_memory)
        self.save_gpkg_action = QAction(self.tr("Save points to a GeoPackage…"), save_menu)
        self.save_gpkg_action.triggered.connect(self.save_geopackage)
        save_menu.addAction(self.save_memory_action)
        save_menu.addAction(self.save_gpkg_action)
        self.save_button.setMenu(save_menu)
        # The measurement's buttons: a row of small icons on the Points page only.
        buttons = QHBoxLayout()
        buttons.setContentsMargins(0, 0, 0, 0)
        buttons.setSpacing(0)
        for button in (self.copy_button, self.close_button, self.undo_button,
                       self.clear_button, self.save_button):
            buttons.addWidget(button)
        buttons.addStretch(1)
        layout.addLayout(buttons)
        self.info = QTextBrowser()
        self.info.setOpenLinks(False)
        self.info.setMinimumHeight(3 * self.info.fontMetrics().lineSpacing())
        self.info.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Ignored)
        layout.addWidget(self.info, 1)
        index = self.addTab(points, self.tr("Points"))
        self.setTabToolTip(index, self.tr("The clicked points and their measurement"))

        here = QWidget()
        layout = QVBoxLayout(here)
        layout.setContentsMargins(0, 2, 0, 0)
        layout.setSpacing(2)
        self.here_label = QLabel()
        self.here_label.setWordWrap(True)
        self.here_list = QListWidget()
        # Small minimums: the dock must fit a 1280 × 800 screen beside QGIS's docks.
        self.here_list.setMinimumHeight(2 * self.here_list.fontMetrics().lineSpacing() + 6)
        self.here_list.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Ignored)
        self.here_list.itemActivated.connect(self._on_item)
        self.here_list.itemClicked.connect(self._on_item)
        layout.addWidget(self.here_label)
        layout.addWidget(self.here_list, 1)
        self.here_index = self.addTab(here, "")
        self.setTabToolTip(self.here_index, self.tr("The photos that see the map point"))
        self.show_here([], has_target=False)

    def show_info(self, html: str, n_points: int, can_close: bool, has_target: bool):
        """The information text, and the buttons enabled for ``n_points``."""
        self.info.setHtml(html)
        self.copy_button.setEnabled(n_points > 0 or has_target)
        self.close_button.setEnabled(can_close)
        self.undo_button.setEnabled(n_points > 0)
        self.clear_button.setEnabled(n_points > 0 or has_target)
        self.save_button.setEnabled(n_points > 0)

    def show_here(self, found, has_target: bool):
        """The photos that see the map point: ``(path, col, row, distance)``,
        nearest camera first."""
        self.here_list.clear()
        for path, col, row, distance in found:
            item = QListWidgetItem(self.tr("{0} · {1:.0f} m · col {2:.0f}, row {3:.0f}").format(
                os.path.basename(path), distance, col, row))
            item.setToolTip(self.tr("Camera {0:.1f} m from the map point; the point is at col "
                                    "{1:.1f}, row {2:.1f}").format(distance, col, row))
            item.setData(Qt.ItemDataRole.UserRole, path)
            self.here_list.addItem(item)
        self.here_list.setVisible(bool(found))
        self.setTabText(self.here_index, self.tr("Photos here ({0})").format(len(found))
                        if has_target else self.tr("Photos here"))
        if not has_target:
            self.here_label.setText(self.tr(
                "Click the map with the map → photo tool: the photos that see that point."))
        elif not found:
            self.here_label.setText(self.tr("No photo of the folder sees the map point."))
        else:
            self.here_label.setText(self.tr("Nearest camera first; click to open:"))

    def copy(self):
        QGuiApplication.clipboard().setText(self.info.toPlainText())

    def _on_item(self, item):
        self.photo_chosen.emit(item.data(Qt.ItemDataRole.UserRole))
