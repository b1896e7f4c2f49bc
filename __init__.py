"""DirectGeo: drone photos to ground coordinates in QGIS.

The repository root is the plugin folder ``directgeo``; QGIS imports this
module and calls ``classFactory``.
"""

import os
import sys


def _use_bundled_libraries():
    """Fall back to the pure-Python libraries the plugin ZIP bundles in
    ``ext-libs`` (exifread), but only when the system does not provide them."""
    try:
        import exifread  # noqa: F401
    except ImportError:
        bundled = os.path.join(os.path.dirname(__file__), "ext-libs")
        if os.path.isdir(bundled) and bundled not in sys.path:
            sys.path.append(bundled)


_use_bundled_libraries()


def classFactory(iface):
    """QGIS plugin entry point; ``iface`` is None under qgis_process."""
    from .plugin import DirectGeoPlugin
    return DirectGeoPlugin(iface)
