"""The photo dock's "Calibration & ground" tab: the calibration file row
and the ground chooser, one above the other."""

from qgis.PyQt.QtWidgets import QFormLayout, QWidget

from .calibration_chooser import CalibrationChooser
from .ground_chooser import GroundChooser


class SetupPanel(QWidget):
    """``calibration`` (a ``CalibrationChooser``) and ``ground`` (a
    ``GroundChooser`` whose fixed Z starts from ``default_z()``)."""

    def __init__(self, default_z, parent=None):
        super().__init__(parent)
        form = QFormLayout(self)
        form.setContentsMargins(2, 2, 2, 2)
        self.calibration = CalibrationChooser()
        form.addRow(self.tr("Calibration"), self.calibration)
        self.ground = GroundChooser(default_z)
        form.addRow(self.tr("Ground"), self.ground)
