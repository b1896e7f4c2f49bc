"""The QGIS and Qt API across the versions DirectGeo runs on (QGIS 3.22 …
4.x): where a newer QGIS deprecates what 3.22 has, the newer name when it
exists, else the old one."""

from qgis.core import Qgis, QgsWkbTypes
from qgis.PyQt.QtCore import QVariant

# QAction and QShortcut moved from QtWidgets (Qt 5) to QtGui (Qt 6); the plugin
# takes them from here.
try:
    from qgis.PyQt.QtGui import QAction, QShortcut  # noqa: F401 (re-exported)
except ImportError:
    from qgis.PyQt.QtWidgets import QAction, QShortcut  # noqa: F401 (re-exported)

# Geometry and WKB types: Qgis.WkbType / Qgis.GeometryType from QGIS 3.30
# (QgsWkbTypes.Type / GeometryType are deprecated from then on).
if hasattr(Qgis, "WkbType"):
    WkbType = Qgis.WkbType
    POINT_GEOMETRY = Qgis.GeometryType.Point
    LINE_GEOMETRY = Qgis.GeometryType.Line
    POLYGON_GEOMETRY = Qgis.GeometryType.Polygon
else:
    WkbType = QgsWkbTypes.Type
    POINT_GEOMETRY = QgsWkbTypes.GeometryType.PointGeometry
    LINE_GEOMETRY = QgsWkbTypes.GeometryType.LineGeometry
    POLYGON_GEOMETRY = QgsWkbTypes.GeometryType.PolygonGeometry

# QgsField takes a QMetaType.Type from QGIS 3.38 on (QVariant.Type is
# deprecated there) and only that on Qt 6; 3.22 takes QVariant.Type only.
_META_TYPES = Qgis.versionInt() >= 33800 or not hasattr(QVariant, "Type")


def geometry_type(wkb_type):
    """The geometry type (POINT_GEOMETRY, LINE_GEOMETRY, POLYGON_GEOMETRY …)
    of a WKB type."""
    return QgsWkbTypes.geometryType(wkb_type)


def field_type(name: str):
    """The field type called ``name`` ("Double", "Int", "String", "DateTime",
    "Bool") as this QGIS's QgsField constructor takes it."""
    if _META_TYPES:
        from qgis.PyQt.QtCore import QMetaType
        # QMetaType spells Qt's own classes with their Q.
        return getattr(QMetaType.Type, {"String": "QString", "DateTime": "QDateTime"}.get(
            name, name))
    return getattr(QVariant.Type, name)  # Qt 5 only
