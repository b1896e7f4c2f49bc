"""The photo dock's top row: a folder of photos, the list of its photos, a
photo file, and "fit" for the photo view.  It asks the user (file
dialogs, starting where the last folder was) and says what was chosen
through its signals; the dock opens what is chosen."""

import os

from qgis.core import QgsSettings
from qgis.PyQt.QtCore import pyqtSignal
from qgis.PyQt.QtWidgets import QComboBox, QFileDialog, QHBoxLayout, QWidget

from .tool_button import tool_button

LAST_FOLDER_KEY = "DirectGeo/last_folder"


class PhotoBar(QWidget):
    """``folder_chosen(path)``: a folder chosen in the dialog;
    ``photo_chosen(path)``: a photo chosen in the list or the dialog;
    ``fit_clicked``: show the whole photo; ``on_map_button``: the switch
    for the photo on the map."""

    folder_chosen = pyqtSignal(str)
    photo_chosen = pyqtSignal(str)
    fit_clicked = pyqtSignal()

    def __init__(self, parent=None):
        super().__init__(parent)
        row = QHBoxLayout(self)
        row.setContentsMargins(0, 0, 0, 0)
        row.setSpacing(2)
        self.folder_button = tool_button("mIconFolderOpen.svg", self.tr("Folder…"),
                                         self.tr("open a folder of photos"), self.choose_folder)
        self.file_button = tool_button("mActionAddRasterLayer.svg", self.tr("Photo…"), self.tr(
            "open a photo file (its folder becomes the list)"), self.choose_photo)
        self.photo_combo = QComboBox()
        self.photo_combo.setToolTip(self.tr("The photos of the folder"))
        self.photo_combo.setSizeAdjustPolicy(
            QComboBox.SizeAdjustPolicy.AdjustToMinimumContentsLengthWithIcon)
        self.photo_combo.setMinimumContentsLength(8)
        self.photo_combo.activated.connect(self._on_combo)
        self.fit_button = tool_button("mActionZoomFullExtent.svg", self.tr("Fit"), self.tr(
            "show the whole photo (wheel: zoom, drag: pan)"), self.fit_clicked)
        self.on_map_button = tool_button("mActionAddImage.svg", self.tr("Photo on the map"),
                                         self.tr("draw the photo on the map, where the "
                                                 "calibration and the ground put it"))
        self.on_map_button.setCheckable(True)
        for widget in (self.folder_button, self.file_button, self.photo_combo, self.fit_button,
                       self.on_map_button):
            row.addWidget(widget, 1 if widget is self.photo_combo else 0)

    @staticmethod
    def last_folder() -> str:
        return QgsSettings().value(LAST_FOLDER_KEY, "")

    @staticmethod
    def remember_folder(folder: str):
        QgsSettings().setValue(LAST_FOLDER_KEY, folder)

    def set_photos(self, paths):
        """List ``paths`` (by file name), none selected."""
        self.photo_combo.clear()
        for path in paths:
            self.photo_combo.addItem(os.path.basename(path), path)

    def select(self, path: str):
        index = self.photo_combo.findData(path)
        if index >= 0:
            self.photo_combo.setCurrentIndex(index)

    def choose_folder(self):
        folder = QFileDialog.getExistingDirectory(self, self.tr("Folder of photos"),
                                                  self.last_folder())
        if folder:
            self.folder_chosen.emit(folder)

    def choose_photo(self):
        path, _ = QFileDialog.getOpenFileName(
            self, self.tr("Photo"), self.last_folder(),
            self.tr("JPEG photos (*.jpg *.jpeg *.JPG *.JPEG);;All files (*)"))
        if path:
            self.photo_chosen.emit(path)

    def _on_combo(self, index: int):
        path = self.photo_combo.itemData(index)
        if path:
            self.photo_chosen.emit(path)
