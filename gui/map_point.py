"""Canvas points in the photos' UTM grid, and the map point's grid when
the grid changes.

QGIS's coordinate transform passes points through unchanged when either
CRS is invalid (a project without a CRS): such a canvas is refused rather
than its numbers taken for UTM metres."""

import math
from typing import Optional, Tuple

from qgis.core import (
    QgsCoordinateReferenceSystem,
    QgsCoordinateTransform,
    QgsCsException,
    QgsPointXY,
    QgsProject,
)

from ..adapter.messages import translate
from ..core.geometry import geodesy


def canvas_to_grid(map_point, canvas_crs, epsg: Optional[int]
                   ) -> Tuple[Optional[Tuple[float, float]], str]:
    """``(x, y)`` of ``map_point`` (in ``canvas_crs``) in the UTM grid
    ``epsg``, and "" — or ``(None, reason)`` when it has none there."""
    if epsg is None:
        return None, translate("PhotoDock", "Open a folder of photos with GPS positions first.")
    if not canvas_crs.isValid():
        return None, translate("PhotoDock", "The map has no coordinate reference system: set the "
                               "project's CRS (Project › Properties › CRS) to use the map with "
                               "the photos.")
    ct = QgsCoordinateTransform(canvas_crs, QgsCoordinateReferenceSystem("EPSG:%d" % epsg),
                                QgsProject.instance().transformContext())
    try:
        p = ct.transform(QgsPointXY(map_point))
    except QgsCsException:
        p = None
    if p is None or not (math.isfinite(p.x()) and math.isfinite(p.y())):
        return None, translate("PhotoDock", "This map point has no coordinates in the photos' "
                               "UTM zone.")
    return (p.x(), p.y()), ""


def regrid(xy, old_epsg: Optional[int], new_epsg: Optional[int]):
    """The grid point ``xy`` of the grid ``old_epsg`` in the grid
    ``new_epsg`` (None when either is unknown)."""
    if xy is None or old_epsg is None or new_epsg is None:
        return None
    if old_epsg == new_epsg:
        return xy
    lon, lat = geodesy.utm_to_lonlat(xy[0], xy[1], old_epsg)
    x, y = geodesy.lonlat_to_utm(float(lon), float(lat), new_epsg)
    return float(x), float(y)
