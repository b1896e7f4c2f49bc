"""Reference layers for ``calibrate``: footprint polygons (one per reference
photo, its 4 vertices the ground positions of the image corners) and ground
control points (fields col, row — right and down from the photo's top-left
corner — and optionally z), read from any QGIS source into the arrays
``core.calibration_run`` takes, in the UTM grid of the run."""

import math
import os
from typing import NamedTuple

import numpy as np
from qgis.core import QgsPointXY, QgsWkbTypes

from ..core.calibration_run import reference_heights
from ..core.codes import ObservationKind
from ..core.errors import QT_TRANSLATE_NOOP, CalibrationError, PaperError
from ..core.io.photos import photo_key
from ..core.rigorous import calibration
from .fields import number
from .messages import tr


class Reference(NamedTuple):
    """One reference feature, checked: its photo, geometry and attributes."""

    path: str
    geometry: object
    attrs: list
    fields: object
    label: str
    kind: ObservationKind
    to_utm: object  # QgsCoordinateTransform to the run's UTM zone


def kind_of(source):
    """CORNER for a polygon layer, GCP for a point layer, else None."""
    geometry_type = QgsWkbTypes.geometryType(source.wkbType())
    if geometry_type == QgsWkbTypes.GeometryType.PolygonGeometry:
        return ObservationKind.CORNER
    if geometry_type == QgsWkbTypes.GeometryType.PointGeometry:
        return ObservationKind.GCP
    return None


def read_features(source, kind_label, field_name, index, folder, feedback):
    """The checked features of a reference layer: a CRS, a known photo (by
    ``photo_key`` in ``index``), a geometry, 4 corners for a polygon.
    ``to_utm`` holds the layer's id until the run's UTM zone is known.
    None when cancelled; CalibrationError names a bad layer or feature."""
    if not source.sourceCrs().isValid():
        raise CalibrationError(QT_TRANSLATE_NOOP(
            "core", "The {0} layer has no CRS: set one so its coordinates can be used."),
            kind_label)
    field_index = source.fields().lookupField(field_name)
    if field_index < 0:
        raise CalibrationError(QT_TRANSLATE_NOOP("core", "The {0} layer has no field '{1}'."),
                               kind_label, field_name)
    kind = kind_of(source)
    if kind is None:
        raise CalibrationError(QT_TRANSLATE_NOOP(
            "core", "The {0} layer must hold polygons (footprints) or points (control "
            "points)."), kind_label)
    out = []
    fields = source.fields()
    for feature in source.getFeatures():
        if feedback.isCanceled():
            return None
        name = feature.attributes()[field_index]
        if name is None or (hasattr(name, "isNull") and name.isNull()) or not str(name):
            raise CalibrationError(QT_TRANSLATE_NOOP("core", "{0} feature {1} names no photo."),
                                   kind_label.capitalize(), feature.id())
        label = tr("{0} feature {1} (photo '{2}')").format(kind_label.capitalize(),
                                                           feature.id(), name)
        path = index.get(photo_key(str(name)))
        if path is None:
            raise CalibrationError(QT_TRANSLATE_NOOP("core", "{0}: no such photo in {1}."),
                                   label, folder)
        geometry = feature.geometry()
        if geometry is None or geometry.isEmpty():
            raise CalibrationError(QT_TRANSLATE_NOOP("core", "{0} has no geometry."), label)
        if kind == ObservationKind.CORNER and len(polygon_vertices(geometry)) != 4:
            raise CalibrationError(QT_TRANSLATE_NOOP(
                "core", "{0} has {1} corners; a footprint polygon needs exactly 4 (the image "
                "corners)."), label, len(polygon_vertices(geometry)))
        out.append(Reference(os.path.abspath(path), geometry, feature.attributes(), fields,
                             label, kind, id(source)))
    if not out:
        raise CalibrationError(QT_TRANSLATE_NOOP("core", "The {0} layer has no features."),
                               kind_label)
    return out


def paper_polygons(metas, references):
    """One footprint polygon (4, 2) per photo of ``metas`` for the paper
    method, in the UTM grid of the references' transforms."""
    by_path = {m.path: i for i, m in enumerate(metas)}
    polygons = [None] * len(metas)
    for ref in references:
        i = by_path[ref.path]
        if polygons[i] is not None:
            raise PaperError(QT_TRANSLATE_NOOP(
                "core", "{0}: the paper method takes one footprint per photo."), ref.label)
        polygons[i] = transformed(polygon_vertices(ref.geometry), ref.to_utm)[:, :2]
    return polygons


def observations(metas, references, dem, order: int):
    """The rigorous method's observations of ``references`` (of the photos
    ``metas``): a footprint's corners in ``order`` (a
    ``calibration.CORNER_ORDER_*``), control points with their heights."""
    by_path = {m.path: i for i, m in enumerate(metas)}
    out = []
    for ref in references:
        i = by_path[ref.path]
        meta = metas[i]
        if ref.kind == ObservationKind.CORNER:
            xy = transformed(polygon_vertices(ref.geometry), ref.to_utm)[:, :2]
            z = reference_heights(xy, None, dem, meta, ref.label)
            out.append(calibration.corner_observation(
                i, np.column_stack([xy, z]), meta.frame_width or meta.width,
                meta.frame_height or meta.height, order, feature=ref.label))
        else:
            out.append(_control_point(i, ref, dem, meta))
    return out


def _control_point(i, ref, dem, meta):
    values = {}
    for name in ("col", "row", "z"):
        idx = ref.fields.lookupField(name)
        values[name] = number(ref.attrs[idx]) if idx >= 0 else None
    if values["col"] is None or values["row"] is None:
        raise CalibrationError(QT_TRANSLATE_NOOP(
            "core", "{0}: a control point needs numeric col and row fields."), ref.label)
    point = ref.geometry.constGet()
    if ref.geometry.isMultipart():
        point = point.geometryN(0)
    xyz = transformed([(point.x(), point.y(), point.z() if point.is3D() else math.nan)],
                      ref.to_utm)
    z = values["z"]
    if z is None and point.is3D() and math.isfinite(point.z()):
        z = point.z()
    heights = reference_heights(xyz[:, :2], None if z is None else np.array([z]), dem, meta,
                                ref.label)
    return calibration.Observation(i, np.array([values["col"]]), np.array([values["row"]]),
                                   np.column_stack([xyz[:, :2], heights]), ObservationKind.GCP,
                                   ref.label)


def polygon_vertices(geometry):
    """The distinct vertices of a one-part polygon's outer ring, as
    [(x, y, z)] (z NaN for 2D), without the closing repeat."""
    if geometry.isMultipart():
        parts = geometry.constGet()
        if parts.numGeometries() != 1:
            return []
        ring = parts.geometryN(0).exteriorRing()
    else:
        ring = geometry.constGet().exteriorRing()
    points = [(p.x(), p.y(), p.z() if p.is3D() else math.nan) for p in ring.vertices()]
    out = []
    for p in points:
        if not out or (p[0], p[1]) != (out[-1][0], out[-1][1]):
            out.append(p)
    if len(out) > 1 and (out[0][0], out[0][1]) == (out[-1][0], out[-1][1]):
        out.pop()
    return out


def transformed(points, transform):
    """[(x, y, z)] through a QgsCoordinateTransform → (N, 3) array."""
    out = []
    for x, y, z in points:
        p = transform.transform(QgsPointXY(x, y))
        out.append((p.x(), p.y(), z))
    return np.array(out, dtype=float)
