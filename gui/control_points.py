"""The control-point layer the photo dock makes and edits: a GeoPackage
point layer whose fields are what ``calibrate``'s REFERENCE takes (photo,
col, row, z) with a ground-point id and a name — one ground point seen in
several photos is one ``gcp_id`` on several rows.

Pixels are DirectGeo's (col right, row down from the photo's top-left
corner, in pixels); the geometry is the ground point in the layer's CRS,
with its height as Z and in the ``z`` field.

Every change goes through the layer's edit buffer, as one edit command:
QGIS's undo and redo, the attribute table and the dock see one story, and
no second handle to the GeoPackage is ever opened (a second writer crashed
QGIS 3.40).  The layer stays in edit mode; saving is QGIS's (Save Layer
Edits, or on saving the project).
"""

import math
import os
from dataclasses import dataclass
from typing import List, Optional

from qgis.core import (
    QgsCsException,
    QgsFeature,
    QgsFeatureRequest,
    QgsGeometry,
    QgsPoint,
    QgsProject,
    QgsVectorFileWriter,
    QgsVectorLayer,
)

from ..adapter import compat, qgis_io
from ..adapter.fields import make_fields
from ..adapter.messages import translate
from ..adapter.styles import style_control_points
from ..core.errors import QT_TRANSLATE_NOOP, OutputError

CONTROL_POINT_FIELDS = [("gcp_id", "int"), ("name", "string"), ("photo", "string"),
                        ("col", "double"), ("row", "double"), ("z", "double")]
GPKG_LAYER = "control_points"


@dataclass(frozen=True)
class ControlPoint:
    """One row: the pixel (col, row) of ground point ``gcp_id`` in ``photo``;
    (x, y, z) the ground point in the grid the rows were asked in."""

    fid: int
    gcp_id: int
    name: str
    photo: str
    col: float
    row: float
    x: float
    y: float
    z: float


def is_control_layer(layer) -> bool:
    """A point layer with the fields ``calibrate`` needs of control points."""
    return (isinstance(layer, QgsVectorLayer) and layer.isValid()
            and layer.geometryType() == compat.POINT_GEOMETRY
            and all(layer.fields().indexOf(name) >= 0 for name in ("photo", "col", "row")))


def new_layer_path(folder: str, stem: str = "control_points") -> str:
    """A GeoPackage path in ``folder`` that does not exist yet."""
    path, k = os.path.join(folder, stem + ".gpkg"), 1
    while os.path.exists(path):
        k += 1
        path = os.path.join(folder, "%s_%d.gpkg" % (stem, k))
    return path


def create_layer(path: str, epsg: int, name: str, fields=CONTROL_POINT_FIELDS,
                 geometry: str = "PointZ", layer_name: str = GPKG_LAYER,
                 style=style_control_points) -> QgsVectorLayer:
    """A new, empty GeoPackage layer at ``path`` (which must not exist: no
    file is overwritten) with ``fields`` (``[(name, kind)]``) and
    ``geometry`` ("PointZ", "Polygon" …) in the grid ``epsg``, styled by
    ``style(layer)``, opened and added to the project."""
    if os.path.exists(path):
        raise OutputError(QT_TRANSLATE_NOOP("core", "{0} exists already: choose a new file."),
                          path)
    template = QgsVectorLayer("%s?crs=EPSG:%d" % (geometry, epsg), layer_name, "memory")
    template.dataProvider().addAttributes(make_fields(fields).toList())
    template.updateFields()
    options = QgsVectorFileWriter.SaveVectorOptions()
    options.driverName = "GPKG"
    options.layerName = layer_name
    # One call that opens and closes its own handle: no writer stays open.
    error, message = QgsVectorFileWriter.writeAsVectorFormatV3(
        template, path, QgsProject.instance().transformContext(), options)[:2]
    if error != QgsVectorFileWriter.WriterError.NoError:
        raise OutputError(QT_TRANSLATE_NOOP("core", "Cannot create {0}: {1}"), path, message)
    layer = QgsVectorLayer("%s|layername=%s" % (path, layer_name), name, "ogr")
    if not layer.isValid():
        raise OutputError(QT_TRANSLATE_NOOP("core", "Cannot open {0}."), path)
    style(layer)
    QgsProject.instance().addMapLayer(layer)
    return layer


def edit(layer, description: str, change) -> bool:
    """``change()`` as one command of ``layer``'s edit buffer (editing
    starts if it has not): QGIS's undo and redo see it whole."""
    if not layer.isEditable() and not layer.startEditing():
        return False
    layer.beginEditCommand(description)
    if change():
        layer.endEditCommand()
        layer.triggerRepaint()
        return True
    layer.destroyEditCommand()
    return False


class ControlPoints:
    """The rows of a control-point ``layer`` in the UTM grid ``epsg``, and
    the edits the dock makes to them."""

    def __init__(self, layer: QgsVectorLayer, epsg: int):
        self.layer = layer
        self.epsg = epsg
        self._to_layer = qgis_io.transform(qgis_io.utm_crs(epsg), layer.crs(), None)
        self._to_grid = qgis_io.transform(layer.crs(), qgis_io.utm_crs(epsg), None)

    # -- reading -------------------------------------------------------------------
    def rows(self) -> List[ControlPoint]:
        """Every row with a photo, a finite pixel and a point (the edit buffer
        included), by ground-point id then photo."""
        out = []
        for feature in self.layer.getFeatures(QgsFeatureRequest()):
            row = self._row(feature)
            if row is not None:
                out.append(row)
        return sorted(out, key=lambda r: (r.gcp_id, r.photo.lower(), r.fid))

    def _row(self, feature) -> Optional[ControlPoint]:
        """A feature as a row; None when it has no photo, no finite pixel or
        no point that reaches the grid (a layer from anyone: skipped, not fatal)."""
        values = {name: _value(feature, name) for name, _ in CONTROL_POINT_FIELDS}
        col, row = _number(values["col"]), _number(values["row"])
        geometry = QgsGeometry(feature.geometry())
        if geometry.isEmpty() or not values["photo"] or col is None or row is None:
            return None
        try:
            geometry.transform(self._to_grid)
        except QgsCsException:
            return None
        point = geometry.constGet()
        if geometry.isMultipart():
            point = point.geometryN(0) if point.numGeometries() else None
        if point is None or not (math.isfinite(point.x()) and math.isfinite(point.y())):
            return None
        z = _number(values["z"])
        if z is None and point.is3D():
            z = _number(point.z())
        gcp_id = _number(values["gcp_id"])
        return ControlPoint(
            fid=feature.id(), gcp_id=int(gcp_id) if gcp_id is not None else -feature.id(),
            name=str(values["name"] or ""), photo=str(values["photo"]), col=col, row=row,
            x=point.x(), y=point.y(), z=math.nan if z is None else z)

    def next_id(self) -> int:
        return max([r.gcp_id for r in self.rows()] + [0]) + 1

    # -- editing ---------------------------------------------------------------------
    def add(self, photo: str, col: float, row: float, xyz, gcp_id: int, name: str) -> bool:
        """A row: the pixel (col, row) of ``photo`` sees the ground point
        ``xyz`` (grid) of id ``gcp_id``."""
        feature = QgsFeature(self.layer.fields())
        geometry = QgsGeometry(QgsPoint(float(xyz[0]), float(xyz[1]), float(xyz[2])))
        geometry.transform(self._to_layer)
        feature.setGeometry(geometry)
        for key, value in (("gcp_id", int(gcp_id)), ("name", name), ("photo", photo),
                           ("col", float(col)), ("row", float(row)), ("z", float(xyz[2]))):
            index = self.layer.fields().indexOf(key)
            if index >= 0:
                feature.setAttribute(index, value)
        return edit(self.layer, translate("PhotoDock", "DirectGeo: add control point"),
                    lambda: self.layer.addFeature(feature))

    def move(self, fid: int, col: float, row: float) -> bool:
        """The row ``fid`` at the pixel (col, row)."""
        fields = self.layer.fields()
        return edit(self.layer, translate("PhotoDock", "DirectGeo: move control point"),
                    lambda: all(self.layer.changeAttributeValue(fid, fields.indexOf(key),
                                                                float(value))
                                for key, value in (("col", col), ("row", row))))

    def delete(self, fids) -> bool:
        return edit(self.layer, translate("PhotoDock", "DirectGeo: delete control point"),
                    lambda: self.layer.deleteFeatures(list(fids)))

def _value(feature, name):
    index = feature.fields().indexOf(name)
    if index < 0:
        return None
    value = feature.attribute(index)
    return None if value is None or (hasattr(value, "isNull") and value.isNull()) else value


def _number(value) -> Optional[float]:
    try:
        number = float(value)
    except (TypeError, ValueError):  # user text
        return None
    return number if math.isfinite(number) else None
