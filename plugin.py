"""The QGIS plugin shell: registers the Processing provider and the GUI."""

from qgis.core import QgsApplication

from .algorithms.provider import DirectGeoProvider


class DirectGeoPlugin:
    """What QGIS loads.  ``iface`` is None under ``qgis_process``, which calls
    ``initProcessing`` only; the desktop calls ``initGui`` (which includes it)."""

    def __init__(self, iface):
        self.iface = iface
        self.provider = None

    def initProcessing(self):  # noqa: N802 (QGIS's name)
        """Register the provider once: adding a provider whose id is taken
        makes the registry delete the Python object."""
        if self.provider is not None:
            return
        registry = QgsApplication.processingRegistry()
        if registry.providerById(DirectGeoProvider.ID) is not None:
            return
        self.provider = DirectGeoProvider()
        registry.addProvider(self.provider)

    def initGui(self):  # noqa: N802
        self.initProcessing()

    def unload(self):
        if self.provider is not None:
            QgsApplication.processingRegistry().removeProvider(self.provider)
            self.provider = None
