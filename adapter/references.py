"""Reference layers for ``calibrate``: footprint polygons (one per reference
photo, its 4 vertices the ground positions of the image corners) and ground
control points (fields col, row — right and down from the photo's top-left
corner — and optionally z), read from any QGIS source into the arrays
``core.calibration_run`` takes, in the UTM grid of the run."""

import math
import os
from typing import NamedTuple

import numpy as np
from qgis.core import (
    QgsCoordinateReferenceSystem,
    QgsCsException,
    QgsGeometry,
    QgsPointXY,
    QgsWkbTypes,
)

from ..core import mapping
from ..core.calibration_run import reference_heights
from ..core.codes import ObservationKind
from ..core.errors import QT_TRANSLATE_NOOP, CalibrationError, DirectGeoError, PaperError
from ..core.io.photos import photo_key
from ..core.rigorous import calibration
from . import qgis_io
from .fields import number
from .messages import translate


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
    ``photo_key`` in ``index``), a geometry whose vertices have a longitude
    and latitude, 4 corners for a polygon, numeric col and row for a point.
    ``to_utm`` holds the layer's id until the run's UTM zone is known.
    None when cancelled; CalibrationError names a bad layer, or every bad
    feature of it at once (a user fixes them all in one go)."""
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
    out, problems = [], []
    fields = source.fields()
    to_lonlat = qgis_io.transform(source.sourceCrs(), QgsCoordinateReferenceSystem("EPSG:4326"),
                                  None)
    for feature in source.getFeatures():
        if feedback.isCanceled():
            return None
        try:
            path = _photo_of(feature, field_index, kind, kind_label, index, folder, to_lonlat)
        except CalibrationError as err:  # this feature's: named with the others
            problems.append(err)
            continue
        out.append(Reference(os.path.abspath(path), feature.geometry(), feature.attributes(),
                             fields, _label(feature, field_index, kind_label), kind,
                             id(source)))
    if problems:
        raise _all_of(problems, kind_label)
    if not out:
        raise CalibrationError(QT_TRANSLATE_NOOP("core", "The {0} layer has no features."),
                               kind_label)
    return out


def read_layers(layers, field_name, index, folder, feedback):
    """``read_features`` of each ``(layer, label)`` whose layer is not None,
    joined; None when cancelled."""
    out = []
    for layer, label in layers:
        if layer is not None:
            found = read_features(layer, label, field_name, index, folder, feedback)
            if found is None:
                return None
            out += found
    return out


def _label(feature, field_index, kind_label) -> str:
    return translate("messages", "{0} feature {1} (photo '{2}')").format(
        kind_label.capitalize(), feature.id(), feature.attributes()[field_index])


def _photo_of(feature, field_index, kind, kind_label, index, folder, to_lonlat) -> str:
    """The photo path of a reference feature, checked (``read_features``);
    CalibrationError says what is wrong with it."""
    name = feature.attributes()[field_index]
    if name is None or (hasattr(name, "isNull") and name.isNull()) or not str(name):
        raise CalibrationError(QT_TRANSLATE_NOOP("core", "{0} feature {1} names no photo"),
                               kind_label.capitalize(), feature.id())
    label = _label(feature, field_index, kind_label)
    path = index.get(photo_key(str(name)))
    if path is None:
        raise CalibrationError(QT_TRANSLATE_NOOP("core", "{0}: no such photo in {1}"), label,
                               folder)
    geometry = feature.geometry()
    if geometry is None or geometry.isEmpty():
        raise CalibrationError(QT_TRANSLATE_NOOP("core", "{0} has no geometry"), label)
    vertices = polygon_vertices(geometry) if kind == ObservationKind.CORNER \
        else [_point(geometry)]
    if kind == ObservationKind.CORNER and len(vertices) != 4:
        raise CalibrationError(QT_TRANSLATE_NOOP(
            "core", "{0} has {1} corners: a footprint polygon needs exactly 4 (the image "
                    "corners)"), label, len(vertices))
    if kind == ObservationKind.GCP and any(
            number(_attribute(feature, name)) is None for name in ("col", "row")):
        raise CalibrationError(QT_TRANSLATE_NOOP(
            "core", "{0}: a control point needs numeric col and row fields"), label)
    # Vertices outside the CRS's area have no longitude and latitude.
    lonlat = transformed(vertices, to_lonlat, label)
    if not (np.all(np.abs(lonlat[:, 0]) <= 180.0) and np.all(np.abs(lonlat[:, 1]) <= 90.0)):
        raise _untransformable(label)
    return path


def _attribute(feature, name):
    idx = feature.fields().lookupField(name)
    return feature.attributes()[idx] if idx >= 0 else None


def _point(geometry):
    """The (x, y, z) of a point geometry (its first part), z NaN for 2D."""
    point = geometry.constGet()
    if geometry.isMultipart():
        point = point.geometryN(0)
    return (point.x(), point.y(), point.z() if point.is3D() else math.nan)


def _untransformable(label):
    return CalibrationError(QT_TRANSLATE_NOOP(
        "core", "{0} has vertices its layer's CRS cannot transform (outside the CRS's "
                "area): check the layer's CRS"), label)


def _all_of(problems, kind_label):
    """One CalibrationError naming each of ``problems`` (DirectGeoErrors)."""
    if len(problems) == 1:
        return problems[0]
    return CalibrationError(QT_TRANSLATE_NOOP("core", "{0:d} {1} features cannot be used: {2}"),
                            len(problems), kind_label, calibration.joined_errors(problems))


def paper_polygons(metas, references):
    """One footprint polygon (4, 2) per photo of ``metas`` for the paper
    method, in the UTM grid of the references' transforms."""
    by_path = {m.path: i for i, m in enumerate(metas)}
    polygons = [None] * len(metas)
    problems = []
    for ref in references:
        i = by_path[ref.path]
        if polygons[i] is not None:
            problems.append(PaperError(QT_TRANSLATE_NOOP(
                "core", "{0}: the paper method takes one footprint per photo"), ref.label))
            continue
        try:
            polygons[i] = transformed(polygon_vertices(ref.geometry), ref.to_utm,
                                      ref.label)[:, :2]
        except CalibrationError as err:
            problems.append(err)
    if problems:
        raise _all_of(problems, translate("messages", "reference"))
    return polygons


CORNER_NAMES = ("TL", "TR", "BR", "BL")
ORDER_FIELD = "corner_order"   # how a footprint was drawn: "TL,TR,BR,BL" — vertex 0 is TL …


def recorded_order(ref):
    """The vertex index of each image corner TL, TR, BR, BL as the
    reference's ``corner_order`` field records it, or None (no field, or not
    a permutation of the four names)."""
    index = ref.fields.lookupField(ORDER_FIELD)
    if index < 0:
        return None
    names = [n.strip().upper() for n in str(ref.attrs[index] or "").split(",")]
    if sorted(names) != sorted(CORNER_NAMES):
        return None
    return [names.index(c) for c in CORNER_NAMES]


def apply_recorded_orders(metas, references, order: int, epsg: int):
    """With CORNER_ORDER automatic and every footprint's order recorded (the
    photo dock records it): ``(references, order, warnings)`` with the
    footprints' vertices put in TL, TR, BR, BL and that order for the run —
    and a warning for a footprint whose vertices sit nearer the photo's
    metadata footprint in another order (drawn otherwise than recorded).
    Else the references and order unchanged, no warnings."""
    corners = [r for r in references if r.kind == ObservationKind.CORNER]
    recorded = [recorded_order(r) for r in corners]
    if order != calibration.CORNER_ORDER_AUTO or not corners or None in recorded:
        return references, order, []
    by_path = {m.path: m for m in metas}
    out, warnings = [], []
    for ref in references:
        vertices = polygon_vertices(ref.geometry) if ref.kind == ObservationKind.CORNER else []
        if len(vertices) != 4:
            out.append(ref)  # a control point; or a bad polygon, which observations() names
            continue
        ordered = [vertices[i] for i in recorded_order(ref)]
        geometry = QgsGeometry.fromPolygonXY([[QgsPointXY(v[0], v[1]) for v in ordered]])
        out.append(ref._replace(geometry=geometry))
        if _fits_another_order(by_path[ref.path], transformed(ordered, ref.to_utm, ref.label),
                               epsg):
            warnings.append(translate("messages", "{0}: drawn as {1}, but its vertices fit the "
                                      "photo's metadata footprint better in another order; "
                                      "check the polygon.").format(
                ref.label, ",".join(CORNER_NAMES)))
    return out, calibration.CORNER_ORDER_TL_TR_BR_BL, warnings


def _fits_another_order(meta, vertices_utm, epsg: int) -> bool:
    """Whether another of the 8 vertex orders lies at least twice nearer the
    metadata footprint's corners than TL, TR, BR, BL (metadata errors are
    metres; a footprint drawn in another order is off by its size)."""
    try:
        mapper = mapping.mapper_for(meta, None, mapping.GroundSpec(), epsg)
        col, row = calibration.corner_pixels(meta.frame_width or meta.width,
                                             meta.frame_height or meta.height)
        predicted, ok, _ = mapper.pixel_to_ground(col, row)
    except DirectGeoError:
        return False
    if not np.all(ok):
        return False
    candidates = calibration.corner_candidates(vertices_utm)
    distance = np.hypot(*(candidates[:, :, :2] - predicted[None, :, :2]).transpose(2, 0, 1)).sum(1)
    return bool(distance.min() < 0.5 * distance[0])


def observations(metas, references, dem, order: int):
    """The rigorous method's observations of ``references`` (of the photos
    ``metas``): a footprint's corners in ``order`` (a
    ``calibration.CORNER_ORDER_*``), control points with their heights;
    CalibrationError names every reference that cannot be used."""
    by_path = {m.path: i for i, m in enumerate(metas)}
    out, problems = [], []
    for ref in references:
        i = by_path[ref.path]
        meta = metas[i]
        try:
            if ref.kind == ObservationKind.CORNER:
                xy = transformed(polygon_vertices(ref.geometry), ref.to_utm, ref.label)[:, :2]
                z = reference_heights(xy, None, dem, meta, ref.label)
                out.append(calibration.corner_observation(
                    i, np.column_stack([xy, z]), meta.frame_width or meta.width,
                    meta.frame_height or meta.height, order, feature=ref.label))
            else:
                out.append(_control_point(i, ref, dem, meta))
        except DirectGeoError as err:  # a feature's: named with the others
            problems.append(err)
    if problems:
        raise _all_of(problems, translate("messages", "reference"))
    return out


def _control_point(i, ref, dem, meta):
    values = {}
    for name in ("col", "row", "z"):
        idx = ref.fields.lookupField(name)
        values[name] = number(ref.attrs[idx]) if idx >= 0 else None
    x, y, z_point = _point(ref.geometry)
    xyz = transformed([(x, y, z_point)], ref.to_utm, ref.label)
    z = values["z"]
    if z is None and math.isfinite(z_point):
        z = z_point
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


def transformed(points, transform, label):
    """[(x, y, z)] through a QgsCoordinateTransform → (N, 3) array; a
    CalibrationError names the reference ``label`` when a vertex cannot be
    transformed (outside the CRS's area: an exception, or no finite
    coordinates)."""
    out = []
    for x, y, z in points:
        try:
            p = transform.transform(QgsPointXY(x, y))
        except QgsCsException:
            raise _untransformable(label) from None
        out.append((p.x(), p.y(), z))
    xy = np.array(out, dtype=float).reshape(-1, 3)
    if not np.all(np.isfinite(xy[:, :2])):
        raise _untransformable(label)
    return xy
