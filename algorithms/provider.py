"""The DirectGeo Processing provider."""

from qgis.core import QgsProcessingProvider
from qgis.PyQt.QtCore import QCoreApplication

from .base import icon, icon_path
from .calibrate import CalibrateAlgorithm
from .coverage import CoverageAlgorithm
from .footprints import FootprintsAlgorithm
from .georeference import GeoreferenceAlgorithm
from .groundtopixel import GroundToPixelAlgorithm
from .photometadata import PhotoMetadataAlgorithm
from .pixelstoground import PixelsToGroundAlgorithm


class DirectGeoProvider(QgsProcessingProvider):
    """Provider ``directgeo``: algorithms are ``directgeo:<name>``."""

    ID = "directgeo"
    ALGORITHMS = (PhotoMetadataAlgorithm, CalibrateAlgorithm, FootprintsAlgorithm,
                  PixelsToGroundAlgorithm, GroundToPixelAlgorithm, CoverageAlgorithm,
                  GeoreferenceAlgorithm)

    def id(self):
        return self.ID

    def name(self):
        return "DirectGeo"

    def longName(self):
        return QCoreApplication.translate(
            "DirectGeo", "DirectGeo — drone photos to ground coordinates")

    def icon(self):
        return icon("directgeo.svg")

    def svgIconPath(self):
        return icon_path("directgeo.svg")

    def loadAlgorithms(self):
        for cls in self.ALGORITHMS:
            self.addAlgorithm(cls())
