"""QGIS layers and files to core's records: rasters to
``core.geometry.terrain.Dem``, coordinate transforms, calibration files,
point layers to arrays.  Failures are ``DirectGeoError``s."""

import configparser
import math
import os

import numpy as np
from osgeo import gdal
from qgis.core import (
    QgsCoordinateReferenceSystem,
    QgsCoordinateTransform,
    QgsCsException,
    QgsProject,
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


def input_points(source, epsg, context, feedback):
    """Features of a point source as (features, xy (N, 2) in the UTM grid
    ``epsg``, given heights (N,) — the ``z`` field, else the geometry's Z,
    else NaN).  None when cancelled."""
    to_utm = transform(source.sourceCrs(), utm_crs(epsg), context)
    z_index = source.fields().lookupField("z")
    features, xy, z = [], [], []
    for feature in source.getFeatures():
        if feedback.isCanceled():
            return None
        geometry = feature.geometry()
        if geometry is None or geometry.isEmpty():
            feedback.pushWarning(translate("messages", "Feature {0} has no geometry; skipped")
                                 .format(feature.id()))
            continue
        point = geometry.constGet()
        if geometry.isMultipart():
            point = point.geometryN(0)
        p = to_utm.transform(point.x(), point.y())
        height = number(feature.attributes()[z_index]) if z_index >= 0 else None
        if height is None and point.is3D() and math.isfinite(point.z()):
            height = point.z()
        features.append(feature)
        xy.append((p.x(), p.y()))
        z.append(math.nan if height is None else height)
    return features, np.array(xy, dtype=float).reshape(-1, 2), np.array(z, dtype=float)


def plugin_version() -> str:
    """The plugin's version, from its metadata.txt ("?" when unknown)."""
    meta = configparser.ConfigParser()
    meta.read(os.path.join(os.path.dirname(os.path.dirname(__file__)), "metadata.txt"))
    return meta["general"].get("version", "?") if meta.has_section("general") else "?"
