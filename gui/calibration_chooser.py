"""The photo dock's calibration row: the file in use (its name; the path
in the tooltip), "…" to choose one, "×" for none.  It only asks: the dock
loads the file and shows what it accepted (``show``)."""

import os
from typing import Optional

from qgis.core import QgsSettings
from qgis.PyQt.QtCore import pyqtSignal
from qgis.PyQt.QtWidgets import QFileDialog, QHBoxLayout, QLineEdit, QToolButton, QWidget

LAST_FOLDER_KEY = "DirectGeo/last_calibration_folder"


class CalibrationChooser(QWidget):
    """``chosen(path)``: a file chosen in the dialog, or "" for none."""

    chosen = pyqtSignal(str)

    def __init__(self, parent=None):
        super().__init__(parent)
        row = QHBoxLayout(self)
        row.setContentsMargins(0, 0, 0, 0)
        row.setSpacing(2)
        self.edit = QLineEdit()
        self.edit.setReadOnly(True)
        self.edit.setPlaceholderText(self.tr("none: the metadata as they are"))
        choose = QToolButton()
        choose.setText("…")
        choose.setToolTip(self.tr("Choose a calibration file (remembered in the project)"))
        choose.clicked.connect(self.choose)
        clear = QToolButton()
        clear.setText("×")
        clear.setToolTip(self.tr("No calibration"))
        clear.clicked.connect(lambda: self.chosen.emit(""))
        row.addWidget(self.edit, 1)
        row.addWidget(choose)
        row.addWidget(clear)
        self._path = None

    def show_file(self, path: Optional[str]):
        """Show the file in use (None: none) and start the next dialog in its
        folder."""
        self._path = path
        self.edit.setText(os.path.basename(path) if path else "")
        self.edit.setToolTip(path or "")
        if path:
            QgsSettings().setValue(LAST_FOLDER_KEY, os.path.dirname(path))

    def choose(self):
        start = self._path or QgsSettings().value(LAST_FOLDER_KEY, "")
        path, _ = QFileDialog.getOpenFileName(
            self, self.tr("Calibration file"), start,
            self.tr("DirectGeo calibration (*.json);;All files (*)"))
        if path:
            self.chosen.emit(path)
