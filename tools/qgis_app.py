"""Start a headless QGIS with Processing and the DirectGeo provider, for the
demo and benchmark scripts (the tests use pytest-qgis instead)."""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                "tests"))
from pluginpath import ROOT  # noqa: E402,F401  (the plugin on the path; ROOT for the demo)


def start_qgis():
    """The QgsApplication (kept alive by the caller) and the loaded plugin."""
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    sys.path.insert(0, "/usr/share/qgis/python/plugins")
    from qgis.core import QgsApplication

    app = QgsApplication([], False)
    app.initQgis()
    from processing.core.Processing import Processing
    Processing.initialize()
    import directgeo
    plugin = directgeo.classFactory(None)
    plugin.initProcessing()
    return app, plugin
