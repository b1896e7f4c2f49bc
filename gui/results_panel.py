"""The photo dock's results panel, below the photo: the information text,
the measurement's buttons and the list of the photos that see the map
point.  It shows what the dock gives it and says what the user asks
through its buttons' signals; it holds no state of its own."""

import os

from qgis.PyQt.QtCore import Qt, pyqtSignal
from qgis.PyQt.QtGui import QGuiApplication
from qgis.PyQt.QtWidgets import (
    QHBoxLayout,
    QLabel,
    QListWidget,
    QListWidgetItem,
    QMenu,
    QPushButton,
    QTextBrowser,
    QToolButton,
    QVBoxLayout,
    QWidget,
)

from ..adapter.compat import QAction


class ResultsPanel(QWidget):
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
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(4)
        self.info = QTextBrowser()
        self.info.setOpenLinks(False)
        self.info.setMinimumHeight(80)  # the dock must fit a small screen
        layout.addWidget(self.info, 1)
        self.copy_button = QPushButton(self.tr("Copy"))
        self.copy_button.setToolTip(self.tr("Copy the coordinates and the measurement"))
        self.copy_button.clicked.connect(self.copy)
        self.close_button = QPushButton(self.tr("Close"))
        self.close_button.setToolTip(self.tr(
            "Close the polygon and measure its area (or click the first point again)"))
        self.close_button.clicked.connect(self.close_clicked)
        self.undo_button = QPushButton(self.tr("Undo"))
        self.undo_button.setToolTip(self.tr("Remove the last point"))
        self.undo_button.clicked.connect(self.undo_clicked)
        self.clear_button = QPushButton(self.tr("Clear"))
        self.clear_button.setToolTip(self.tr("Forget the points and the map point"))
        self.clear_button.clicked.connect(self.clear_clicked)
        self.save_button = QToolButton()
        self.save_button.setPopupMode(QToolButton.ToolButtonPopupMode.MenuButtonPopup)
        self.save_button.setToolTip(self.tr(
            "Append the points to a layer with the fields of 'Pixels to ground'"))
        save_menu = QMenu(self.save_button)
        self.save_memory_action = QAction(self.tr("Save points to a memory layer"), save_menu)
        self.save_memory_action.triggered.connect(self.save_memory)
        self.save_gpkg_action = QAction(self.tr("Save points to a GeoPackage…"), save_menu)
        self.save_gpkg_action.triggered.connect(self.save_geopackage)
        save_menu.addAction(self.save_memory_action)
        save_menu.addAction(self.save_gpkg_action)
        self.save_button.setMenu(save_menu)
        self.save_button.setText(self.tr("Save points"))
        self.save_button.clicked.connect(self.save_clicked)
        buttons = QHBoxLayout()
        for button in (self.copy_button, self.close_button, self.undo_button,
                       self.clear_button, self.save_button):
            buttons.addWidget(button)
        layout.addLayout(buttons)
        self.here_label = QLabel()
        self.here_label.setWordWrap(True)
        self.here_list = QListWidget()
        self.here_list.setMaximumHeight(110)
        self.here_list.itemActivated.connect(self._on_item)
        self.here_list.itemClicked.connect(self._on_item)
        layout.addWidget(self.here_label)
        layout.addWidget(self.here_list)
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
        self.here_label.setVisible(has_target)
        if has_target and not found:
            self.here_label.setText(self.tr("No photo of the folder sees the map point."))
        else:
            self.here_label.setText(self.tr(
                "Photos that see the map point (nearest camera first; click to open):"))

    def copy(self):
        QGuiApplication.clipboard().setText(self.info.toPlainText())

    def _on_item(self, item):
        self.photo_chosen.emit(item.data(Qt.ItemDataRole.UserRole))
