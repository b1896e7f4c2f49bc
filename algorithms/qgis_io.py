"""QGIS-side input and output shared by the algorithms: rasters to
``core.terrain.Dem``, coordinate transforms, reading calibration files,
reading pixel tables."""

import math

import numpy as np
from osgeo import gdal
from qgis.core import (
    QgsCoordinateReferenceSystem,
    QgsCoordinateTransform,
    QgsProcessingException,
    QgsProject,
)

from ..core import mapping, terrain
from ..core.calibration import CalibrationError
from ..core.calibration_file import CalibrationFileError, camera_mismatch, read_calibration


def utm_crs(epsg: int) -> QgsCoordinateReferenceSystem:
    return QgsCoordinateReferenceSystem("EPSG:%d" % epsg)


def run_epsg(metas) -> int:
    """The UTM zone of the run: that of the first photo with a position."""
    for meta in metas:
        if meta.utm_epsg:
            return meta.utm_epsg
    raise QgsProcessingException("None of the photos has a GPS position.")


def transform(src: QgsCoordinateReferenceSystem, dst: QgsCoordinateReferenceSystem, context):
    return QgsCoordinateTransform(src, dst, context.transformContext() if context
                                  else QgsProject.instance().transformContext())


def read_dem(layer, epsg: int, feedback=None) -> terrain.Dem:
    """A raster layer's first band as a Dem in the UTM grid ``epsg``
    (warped with GDAL, bilinear, when the raster is in another CRS)."""
    if layer is None:
        raise QgsProcessingException("No DEM layer given.")
    source = layer.source()
    dataset = gdal.Open(source)
    if dataset is None:
        raise QgsProcessingException("Cannot open the DEM {0}.".format(source))
    target = utm_crs(epsg)
    if layer.crs().authid() != target.authid():
        if feedback:
            feedback.pushInfo("Warping the DEM to {0}".format(target.authid()))
        dataset = gdal.Warp("", dataset, format="MEM", dstSRS="EPSG:%d" % epsg,
                            resampleAlg="bilinear", dstNodata=float("nan"),
                            outputType=gdal.GDT_Float64)
        if dataset is None:
            raise QgsProcessingException("Cannot warp the DEM {0} to EPSG:{1}.".format(
                source, epsg))
    x0, dx, rx, y0, ry, dy = dataset.GetGeoTransform()
    if rx or ry or dy >= 0:
        raise QgsProcessingException("The DEM {0} is not north-up.".format(source))
    band = dataset.GetRasterBand(1)
    heights = band.ReadAsArray().astype(np.float64)
    nodata = band.GetNoDataValue()
    if nodata is not None and not math.isnan(nodata):
        heights[heights == nodata] = np.nan
    heights[~np.isfinite(heights)] = np.nan
    if not np.isfinite(heights).any():
        raise QgsProcessingException("The DEM {0} has no data.".format(source))
    return terrain.Dem(heights=heights, x0=x0, y0=y0, dx=dx, dy=-dy)


def load_calibration(path, metas, feedback):
    """The calibration document at ``path`` (None when no path), with a
    warning per photo from another camera."""
    if not path:
        return None
    try:
        doc = read_calibration(path)
        mapping.check_calibration(doc)
    except CalibrationFileError as err:
        raise QgsProcessingException(str(err))
    except CalibrationError as err:
        raise QgsProcessingException("{0}: {1}".format(path, err))
    mismatches = [w for w in (camera_mismatch(doc, m) for m in metas) if w]
    for warning in mismatches[:5]:
        feedback.pushWarning(warning)
    if len(mismatches) > 5:
        feedback.pushWarning("… and {0} more photos from another camera".format(
            len(mismatches) - 5))
    return doc


def number(value):
    """A finite float from an attribute value (number or text), else None."""
    if value is None:
        return None
    if hasattr(value, "isNull") and value.isNull():
        return None
    try:
        result = float(value.strip()) if isinstance(value, str) else float(value)
    except (TypeError, ValueError):
        return None
    return result if math.isfinite(result) else None
