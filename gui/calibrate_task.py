"""Calibrating from the photo dock: ``directgeo:calibrate`` on the
control-point layer, with the dock's DEM, run in QGIS's own way (the
registry's algorithm, a processing context and feedback) under a progress
dialog that can cancel it.  The calibration goes to a new file beside the
layer — never over an existing one."""

import os

from qgis.core import (
    QgsApplication,
    QgsProcessingContext,
    QgsProcessingFeedback,
    QgsProject,
)
from qgis.PyQt.QtCore import Qt
from qgis.PyQt.QtWidgets import QApplication, QProgressDialog

from ..adapter.messages import translate

ALGORITHM_ID = "directgeo:calibrate"


def calibration_path(layer, folder: str) -> str:
    """A calibration file name that does not exist yet: beside the layer's
    file (``<layer file>_calibration.json``, then ``_2`` …), or in ``folder``
    for a layer without a file."""
    source = layer.source().split("|")[0]
    if os.path.isfile(source):
        base = os.path.splitext(source)[0] + "_calibration"
    else:
        base = os.path.join(folder, "calibration")
    path, k = base + ".json", 1
    while os.path.exists(path):
        k += 1
        path = "%s_%d.json" % (base, k)
    return path


def calibrate_parameters(folder: str, layer, dem_layer, out_path: str) -> dict:
    """The parameters the dock runs ``calibrate`` with (rigorous method; the
    photo named in the ``photo`` field)."""
    params = {"PHOTOS": folder, "REFERENCE": layer, "PHOTO_FIELD": "photo", "METHOD": 0,
              "OUTPUT": out_path}
    if dem_layer is not None:
        params["DEM"] = dem_layer
    return params


class _Feedback(QgsProcessingFeedback):
    """Keeps the error and warning lines to say them in the dock."""

    def __init__(self):
        super().__init__()
        self.errors = []
        self.warnings = []

    def reportError(self, error, fatalError=False):  # noqa: N802, N803 (QGIS's names)
        self.errors.append(error)
        super().reportError(error, fatalError)

    def pushWarning(self, warning):  # noqa: N802 (QGIS's name)
        self.warnings.append(warning)
        super().pushWarning(warning)


def run_calibrate(params: dict, parent=None):
    """Run ``calibrate`` with ``params``: ``(results, None)``, or ``(None,
    reason)`` when it failed or was cancelled."""
    algorithm = QgsApplication.processingRegistry().createAlgorithmById(ALGORITHM_ID)
    if algorithm is None:
        return None, translate("PhotoDock", "The DirectGeo Processing provider is not loaded.")
    feedback = _Feedback()
    dialog = QProgressDialog(translate("PhotoDock", "Calibrating the camera…"),
                             translate("PhotoDock", "Cancel"), 0, 100, parent)
    dialog.setWindowModality(Qt.WindowModality.WindowModal)
    dialog.setMinimumDuration(300)
    dialog.canceled.connect(feedback.cancel)

    def progress(value):
        dialog.setValue(int(value))
        QApplication.processEvents()

    feedback.progressChanged.connect(progress)
    context = QgsProcessingContext()
    context.setProject(QgsProject.instance())
    try:
        results, ok = algorithm.run(params, context, feedback)
    finally:
        dialog.canceled.disconnect(feedback.cancel)  # closing the dialog emits it too
        dialog.close()
        dialog.deleteLater()
    if feedback.isCanceled():
        return None, translate("PhotoDock", "Calibration cancelled: no file written.")
    if not ok:
        return None, " ".join(feedback.errors) or translate("PhotoDock", "The calibration failed.")
    return results, None
