"""QGIS layers and files to core's records: rasters to
``core.geometry.terrain.Dem``, coordinate transforms, calibration files,
point layers to arrays.  Failures are ``DirectGeoError``s."""

import configparser
import math
import os

import numpy as np
from osgeo import gdal, ogr
from qgis.core import (
    Qgis,
    QgsCoordinateReferenceSystem,
    QgsCoordinateTransform,
    QgsCsException,
    QgsFeatureRequest,
    QgsGeometry,
    QgsLineString,
    QgsProject,
    QgsProviderRegistry,
)

from ..core import mapping
from ..core.errors import QT_TRANSLATE_NOOP, GroundError, ModelError
from ..core.geometry import terrain
from ..core.io.calibration_file import camera_mismatch, read_calibration
from .fields import finite_geometry, number
from .messages import translate


def utm_crs(epsg: int) -> QgsCoordinateReferenceSystem:
    return QgsCoordinateReferenceSystem("EPSG:%d" % epsg)


def run_epsg(metas) -> int:
    """The UTM zone of the run: that of the first photo with a position."""
    for meta in metas:
        if meta.utm_epsg:
            return meta.utm_epsg
    raise ModelError(QT_TRANSLATE_NOOP("core", "None of the photos has a GPS position."))


def transform(src: QgsCoordinateReferenceSystem, dst: QgsCoordinateReferenceSystem, context):
    return QgsCoordinateTransform(src, dst, context.transformContext() if context
                                  else QgsProject.instance().transformContext())


def transform_geometry(geometry, ct) -> bool:
    """Transform ``geometry`` in place through ``ct``; False when it has no
    finite coordinates there (outside the target CRS's area of use)."""
    if ct.isShortCircuited():
        return finite_geometry(geometry)
    try:
        geometry.transform(ct)
    except QgsCsException:
        return False
    return finite_geometry(geometry)


def transform_xy(ct, x, y):
    """Arrays of coordinates ``x, y`` through ``ct`` at once (a line string
    transformed in C++, read back from its WKB): (x, y), NaN where a point
    has no finite coordinates in the target CRS (outside its area of use) or
    had none to begin with."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    finite = np.isfinite(x) & np.isfinite(y)
    out_x, out_y = np.where(finite, x, np.nan), np.where(finite, y, np.nan)
    if ct.isShortCircuited() or not finite.any():
        return out_x, out_y
    line = QgsLineString(x[finite].tolist(), y[finite].tolist())
    try:
        line.transform(ct)
    except QgsCsException:  # PROJ refused the batch: point by point, NaN where one fails
        return _transform_points(ct, out_x, out_y)
    wkb = bytes(line.asWkb())  # byte order (1 = little-endian), type, count, then x y pairs
    xy = np.frombuffer(wkb, dtype="<f8" if wkb[0] == 1 else ">f8", offset=9).reshape(-1, 2)
    out_x[finite], out_y[finite] = xy[:, 0], xy[:, 1]
    bad = ~(np.isfinite(out_x) & np.isfinite(out_y))
    out_x[bad] = out_y[bad] = np.nan
    return out_x, out_y


def _transform_points(ct, x, y):
    out_x, out_y = np.full(len(x), np.nan), np.full(len(x), np.nan)
    for i in np.nonzero(np.isfinite(x) & np.isfinite(y))[0]:
        try:
            p = ct.transform(float(x[i]), float(y[i]))
        except QgsCsException:  # outside the target CRS's area of use: NaN
            continue
        if math.isfinite(p.x()) and math.isfinite(p.y()):
            out_x[i], out_y[i] = p.x(), p.y()
    return out_x, out_y


# Well-known binary of a 2-D polygon with one ring: byte order (little
# endian), type 3, one ring, its point count, then x, y per point.
_WKB_POLYGON = np.array([1], dtype="u1").tobytes() + np.array([3, 1], dtype="<u4").tobytes()


def polygon(vertices) -> QgsGeometry:
    """The closed ring through ``vertices`` (K, 2+; x, y in the columns
    0 and 1) as a polygon, built from its WKB (one call instead of a
    QgsPointXY per vertex)."""
    ring = np.empty((len(vertices) + 1, 2), dtype="<f8")
    ring[:-1] = np.asarray(vertices)[:, :2]
    ring[-1] = ring[0]
    geometry = QgsGeometry()
    geometry.fromWkb(_WKB_POLYGON + np.array([len(ring)], dtype="<u4").tobytes()
                     + ring.tobytes())
    return geometry


def no_geometry_request() -> QgsFeatureRequest:
    """A feature request that leaves the geometries out (reading attributes
    only is faster); ``Qgis.FeatureRequestFlag`` from QGIS 3.36 on."""
    flags = Qgis.FeatureRequestFlag if hasattr(Qgis, "FeatureRequestFlag") \
        else QgsFeatureRequest.Flag
    return QgsFeatureRequest().setFlags(flags.NoGeometry)


# The OGR field types whose values GDAL's Arrow interface gives as QGIS's
# OGR provider does (texts, integers, reals); other types are read feature
# by feature.
_ARROW_TYPES = (ogr.OFTString, ogr.OFTInteger, ogr.OFTInteger64, ogr.OFTReal)


def column_batches(layer, names, size: int):
    """The values of the fields ``names`` of ``layer`` in batches of up to
    ``size`` rows, read as columns through GDAL's Arrow interface (GDAL ≥ 3.6):
    per batch {name: list of str / int / float / None}, in the order QGIS
    reads the features.  About four times faster than reading features
    through QGIS (0.4 s against 1.7 s for 200 000 CSV rows).  None when the layer is not a whole CSV
    or GeoPackage table (a subset string, another provider or format) or a
    field has another type, or the layer is opened with GDAL options: the
    caller then reads features."""
    if layer is None or layer.providerType() != "ogr" or layer.subsetString() \
            or not hasattr(ogr.Layer, "GetArrowStreamAsNumPy"):
        return None
    uri = QgsProviderRegistry.instance().decodeUri("ogr", layer.source())
    if uri.get("openOptions"):  # GDAL would read other types than QGIS's layer has
        return None
    dataset = gdal_call(ogr.Open, uri.get("path") or "")
    if dataset is None or dataset.GetDriver().GetName() not in ("CSV", "GPKG"):
        return None
    name, index = uri.get("layerName"), uri.get("layerId")
    table = dataset.GetLayerByName(name) if isinstance(name, str) and name else \
        dataset.GetLayer(index if isinstance(index, int) else 0)
    if table is None:
        return None
    definition = table.GetLayerDefn()
    for field_name in names:
        if field_name == table.GetFIDColumn():
            continue
        i = definition.GetFieldIndex(field_name)
        if i < 0 or definition.GetFieldDefn(i).GetType() not in _ARROW_TYPES \
                or definition.GetFieldDefn(i).GetSubType() != ogr.OFSTNone:
            return None
    return _column_batches(dataset, table, list(names), size)


def _column_batches(dataset, table, names, size):
    options = ["MAX_FEATURES_IN_BATCH=%d" % size, "INCLUDE_FID=YES"]
    table.SetIgnoredFields([definition.GetName() for definition in (
        table.GetLayerDefn().GetFieldDefn(i) for i in range(table.GetLayerDefn().GetFieldCount()))
        if definition.GetName() not in names] + ["OGR_GEOMETRY"])
    for batch in table.GetArrowStreamAsNumPy(options=options):
        yield {name: _column_values(batch[name]) for name in names}
    del dataset  # kept open until the last batch


def _column_values(column):
    """A numpy column of GDAL's Arrow batch as a list: texts decoded
    (UTF-8), None where the value is NULL."""
    values = np.ma.getdata(column)
    if values.dtype.kind == "S":
        result = [v.decode("utf-8", "replace") for v in values.tolist()]
    else:
        result = values.tolist()
    mask = np.ma.getmaskarray(column)
    if mask.any():
        for i in np.flatnonzero(mask).tolist():
            result[i] = None
    return result


def numbers(values) -> np.ndarray:
    """Attribute values (numbers, texts, NULLs) as a float array, NaN for
    what is not a finite number (``fields.number``)."""
    try:
        result = np.array(values, dtype=float)
    except (TypeError, ValueError):  # user text: a value that is no number, or a NULL
        result = np.array([np.nan if v is None else v for v in map(number, values)],
                          dtype=float)
    result[~np.isfinite(result)] = np.nan
    return result


def gdal_call(call, *args, **kwargs):
    """``call(*args, **kwargs)`` of a GDAL function or method, None where it
    fails: GDAL returns None, or raises RuntimeError where its exceptions are
    on (newer QGIS's Python turns them on), on a file it cannot read."""
    try:
        return call(*args, **kwargs)
    except RuntimeError:  # user file: GDAL's failure on it is the None the callers check
        return None


def read_image(path):
    """A photo's pixels as (bands, rows, cols) uint8, decoded by GDAL."""
    dataset = gdal_call(gdal.Open, path)
    data = gdal_call(dataset.ReadAsArray) if dataset is not None else None
    if data is None:
        raise ModelError(QT_TRANSLATE_NOOP("core", "GDAL cannot decode the image"))
    return data[None] if data.ndim == 2 else data


def read_dem(layer, epsg: int, feedback=None) -> terrain.Dem:
    """A raster layer's first band as a Dem in the UTM grid ``epsg``
    (warped with GDAL, bilinear, when the raster is in another CRS)."""
    if layer is None:
        raise GroundError(QT_TRANSLATE_NOOP("core", "No DEM layer given."))
    source = layer.source()
    dataset = gdal_call(gdal.Open, source)
    if dataset is None:
        raise GroundError(QT_TRANSLATE_NOOP("core", "Cannot open the DEM {0}."), source)
    target = utm_crs(epsg)
    if layer.crs().authid() != target.authid():
        if feedback:
            feedback.pushInfo(translate("messages", "Warping the DEM to {0}").format(
                target.authid()))
        dataset = gdal_call(gdal.Warp, "", dataset, format="MEM", dstSRS="EPSG:%d" % epsg,
                            resampleAlg="bilinear", dstNodata=float("nan"),
                            outputType=gdal.GDT_Float64)
        if dataset is None:
            raise GroundError(QT_TRANSLATE_NOOP("core", "Cannot warp the DEM {0} to EPSG:{1}."),
                              source, epsg)
    x0, dx, rx, y0, ry, dy = dataset.GetGeoTransform()
    if rx or ry or dy >= 0:
        raise GroundError(QT_TRANSLATE_NOOP("core", "The DEM {0} is not north-up."), source)
    band = dataset.GetRasterBand(1)
    heights = gdal_call(band.ReadAsArray)
    if heights is None:
        raise GroundError(QT_TRANSLATE_NOOP("core", "Cannot read the DEM {0}."), source)
    heights = heights.astype(np.float64)
    nodata = band.GetNoDataValue()
    if nodata is not None and not math.isnan(nodata):
        heights[heights == nodata] = np.nan
    heights[~np.isfinite(heights)] = np.nan
    if not np.isfinite(heights).any():
        raise GroundError(QT_TRANSLATE_NOOP("core", "The DEM {0} has no data."), source)
    return terrain.Dem(heights=heights, x0=x0, y0=y0, dx=dx, dy=-dy)


def load_calibration(path, metas, feedback):
    """The calibration document at ``path`` (None when no path), checked for
    use (``mapping.check_calibration``), with a warning per photo from
    another camera.  Raises CalibrationFileError / CalibrationError."""
    if not path:
        return None
    doc = read_calibration(path)
    mapping.check_calibration(doc, path)
    mismatches = [w for w in (camera_mismatch(doc, m) for m in metas) if w]
    for warning in mismatches[:5]:
        feedback.pushWarning(warning)
    if len(mismatches) > 5:
        feedback.pushWarning(translate("messages", "… and {0} more photos from another camera")
                             .format(len(mismatches) - 5))
    return doc


def point_chunks(source, epsg, context, feedback, size: int):
    """The features of a point source in chunks of up to ``size``, in the
    source's order: per chunk (features, xy (N, 2) in the UTM grid ``epsg``
    (NaN where a point has no coordinates there), given heights (N,) — the
    ``z`` field, else the geometry's Z, else NaN).  A feature without
    geometry is left out with a warning.  Yields None and stops when
    cancelled (asked once per feature)."""
    to_utm = transform(source.sourceCrs(), utm_crs(epsg), context)
    z_index = source.fields().lookupField("z")
    features, x, y, z = [], [], [], []
    for feature in source.getFeatures():
        if feedback.isCanceled():
            yield None
            return
        geometry = feature.geometry()
        if geometry is None or geometry.isEmpty():
            feedback.pushWarning(translate("messages", "Feature {0} has no geometry; skipped")
                                 .format(feature.id()))
            continue
        point = geometry.constGet()
        if geometry.isMultipart():
            point = point.geometryN(0)
        height = number(feature.attributes()[z_index]) if z_index >= 0 else None
        if height is None and point.is3D() and math.isfinite(point.z()):
            height = point.z()
        features.append(feature)
        x.append(point.x())
        y.append(point.y())
        z.append(math.nan if height is None else height)
        if len(features) == size:
            yield _point_chunk(to_utm, features, x, y, z)
            features, x, y, z = [], [], [], []
    if features:
        yield _point_chunk(to_utm, features, x, y, z)


def _point_chunk(to_utm, features, x, y, z):
    utm_x, utm_y = transform_xy(to_utm, x, y)
    return features, np.column_stack([utm_x, utm_y]), np.array(z, dtype=float)


def plugin_version() -> str:
    """The plugin's version, from its metadata.txt ("?" when unknown)."""
    meta = configparser.ConfigParser()
    meta.read(os.path.join(os.path.dirname(os.path.dirname(__file__)), "metadata.txt"))
    return meta["general"].get("version", "?") if meta.has_section("general") else "?"
