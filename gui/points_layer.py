"""Saving the dock's clicked ground points to a point layer with the fields
of the ``pixelstoground`` algorithm: a memory layer, or a GeoPackage layer
appended to from one save to the next."""

import os
from dataclasses import dataclass
from typing import Optional

from qgis.core import (
    QgsCoordinateReferenceSystem,
    QgsCoordinateTransform,
    QgsFeature,
    QgsGeometry,
    QgsMarkerSymbol,
    QgsPoint,
    QgsProject,
    QgsSingleSymbolRenderer,
    QgsVectorFileWriter,
    QgsVectorLayer,
)

from ..adapter import styles
from ..adapter.fields import (
    GROUND_POINT_ERROR_FIELDS,
    GROUND_POINT_FIELDS,
    finite_or_none,
    make_fields,
)
from ..core.errors import QT_TRANSLATE_NOOP, OutputError

GPKG_LAYER = "directgeo_points"
SAVED_FIELDS = GROUND_POINT_FIELDS + GROUND_POINT_ERROR_FIELDS   # pixelstoground's, in order


@dataclass(frozen=True)
class GroundPoint:
    """A clicked pixel and its ground point: ``(x, y, z)`` in the UTM grid
    ``epsg``, lat/lon WGS 84 degrees, range from the camera in metres."""

    path: str
    col: float
    row: float
    x: float
    y: float
    z: float
    lat: float
    lon: float
    range_m: float
    method: str
    epsg: int
    flags: Optional[str] = None
    # The error bar (README "Error bars"; None where there is none): 95 %
    # horizontal radius, the 95 % ellipse's semi-axes and azimuth (degrees
    # clockwise from grid north), 95 % vertical error on a DEM.
    err_h95_m: Optional[float] = None
    err_major_m: Optional[float] = None
    err_minor_m: Optional[float] = None
    err_azimuth_deg: Optional[float] = None
    err_z95_m: Optional[float] = None

    @property
    def photo(self) -> str:
        return os.path.basename(self.path)


class PointsWriter:
    """Appends ground points to the layer last written to (re-created when it
    left the project).  x, y are written in the layer's CRS, as
    ``pixelstoground`` writes them in its output CRS."""

    def __init__(self, name: str):
        self.name = name
        self._layer_id = None

    def append(self, points, gpkg_path: Optional[str] = None) -> QgsVectorLayer:
        """Write ``points`` (GroundPoint, one grid) to the memory layer of
        their grid, or to the GeoPackage ``gpkg_path``; returns the layer."""
        if not points:
            raise OutputError(QT_TRANSLATE_NOOP("core", "No points to save."))
        epsg = points[0].epsg
        layer = self._gpkg_layer(gpkg_path, epsg) if gpkg_path else self._memory_layer(epsg)
        missing = [name for name, _ in GROUND_POINT_FIELDS if layer.fields().indexOf(name) < 0]
        if missing:
            raise OutputError(QT_TRANSLATE_NOOP("core", "{0} lacks the field(s) {1}."),
                              layer.name(), ", ".join(missing))
        ct = QgsCoordinateTransform(QgsCoordinateReferenceSystem("EPSG:%d" % epsg), layer.crs(),
                                    QgsProject.instance().transformContext())
        features = []
        for p in points:
            geometry = QgsGeometry(QgsPoint(p.x, p.y, p.z))
            geometry.transform(ct)
            at = geometry.constGet()
            feature = QgsFeature(layer.fields())
            feature.setGeometry(geometry)
            for name, value in (("photo", p.photo), ("col", p.col), ("row", p.row),
                                ("x", at.x()), ("y", at.y()), ("z", p.z), ("lat", p.lat),
                                ("lon", p.lon), ("range_m", p.range_m), ("method", p.method),
                                ("flags", p.flags)):
                feature.setAttribute(name, value)
            for name, _ in GROUND_POINT_ERROR_FIELDS:  # when the layer has them
                if layer.fields().indexOf(name) >= 0:
                    feature.setAttribute(name, finite_or_none(getattr(p, name)))
            features.append(feature)
        ok, _ = layer.dataProvider().addFeatures(features)
        if not ok:
            raise OutputError(QT_TRANSLATE_NOOP("core", "Cannot write to {0}: {1}"), layer.name(),
                              "; ".join(layer.dataProvider().errors()) or "unknown error")
        layer.updateExtents()
        layer.triggerRepaint()
        return layer

    def _known_layer(self, match):
        """The layer written to last, when it is still in the project and
        ``match`` accepts it."""
        layer = QgsProject.instance().mapLayer(self._layer_id) if self._layer_id else None
        return layer if layer is not None and match(layer) else None

    def _memory_layer(self, epsg: int) -> QgsVectorLayer:
        crs = QgsCoordinateReferenceSystem("EPSG:%d" % epsg)
        layer = self._known_layer(lambda lyr: lyr.providerType() == "memory"
                                  and lyr.crs() == crs)
        if layer is None:
            layer = QgsVectorLayer("PointZ?crs=EPSG:%d" % epsg, self.name, "memory")
            layer.dataProvider().addAttributes(make_fields(SAVED_FIELDS).toList())
            layer.updateFields()
            self._adopt(layer)
        return layer

    def _gpkg_layer(self, path: str, epsg: int) -> QgsVectorLayer:
        source = "%s|layername=%s" % (path, GPKG_LAYER)
        for layer in QgsProject.instance().mapLayers().values():
            if layer.providerType() == "ogr" and layer.source() == source:
                self._layer_id = layer.id()  # already in the project: no second copy
                return layer
        layer = QgsVectorLayer(source, self.name, "ogr")
        if not layer.isValid():
            self._create_gpkg_layer(path, epsg)
            layer = QgsVectorLayer(source, self.name, "ogr")
            if not layer.isValid():
                raise OutputError(QT_TRANSLATE_NOOP("core", "Cannot open {0}."), source)
        self._adopt(layer)
        return layer

    @staticmethod
    def _create_gpkg_layer(path: str, epsg: int):
        """An empty points layer in the GeoPackage, written in one call that
        opens and closes its own file handle: no writer is left open when the
        layer is opened to be filled (a dangling writer crashed QGIS 3.40)."""
        template = QgsVectorLayer("PointZ?crs=EPSG:%d" % epsg, GPKG_LAYER, "memory")
        template.dataProvider().addAttributes(make_fields(SAVED_FIELDS).toList())
        template.updateFields()
        options = QgsVectorFileWriter.SaveVectorOptions()
        options.driverName = "GPKG"
        options.layerName = GPKG_LAYER
        action = QgsVectorFileWriter.ActionOnExistingFile
        # A new layer in an existing GeoPackage keeps the file's other layers.
        options.actionOnExistingFile = (action.CreateOrOverwriteLayer if os.path.exists(path)
                                        else action.CreateOrOverwriteFile)
        error, message = QgsVectorFileWriter.writeAsVectorFormatV3(
            template, path, QgsProject.instance().transformContext(), options)[:2]
        if error != QgsVectorFileWriter.WriterError.NoError:
            raise OutputError(QT_TRANSLATE_NOOP("core", "Cannot create {0}: {1}"), path, message)

    def _adopt(self, layer):
        """Put the layer in the project (if it is not: then with the ground
        points' style) and write there next time."""
        if QgsProject.instance().mapLayer(layer.id()) is None:
            layer.setRenderer(QgsSingleSymbolRenderer(QgsMarkerSymbol.createSimple(
                styles.GROUND_POINT)))
            QgsProject.instance().addMapLayer(layer)
        self._layer_id = layer.id()
