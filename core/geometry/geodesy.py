"""Geodesy: UTM zones, WGS 84 <-> UTM, meridian convergence.

All functions take and return numpy arrays (or scalars) in degrees and metres,
longitude before latitude (x, y order, as pyproj's ``always_xy``).  Ground
work happens in the WGS 84 / UTM zone of the photos (EPSG 326zz north,
327zz south): a conformal grid in metres where "north" means grid north.
"""

import math
from functools import lru_cache

import numpy as np
from pyproj import CRS, Transformer

WGS84_EPSG = 4326


def _zone_of(lon: float, lat: float) -> int:
    """``utm_zone`` for one position, in plain Python (per photo, numpy's
    call overhead would cost more than the arithmetic)."""
    lon = (lon + 180.0) % 360.0 - 180.0
    if 56.0 <= lat < 64.0 and 3.0 <= lon < 12.0:
        return 32
    if 72.0 <= lat <= 84.0:
        for lo, hi, z in ((0.0, 9.0, 31), (9.0, 21.0, 33), (21.0, 33.0, 35), (33.0, 42.0, 37)):
            if lo <= lon < hi:
                return z
    return int(math.floor((lon + 180.0) / 6.0)) % 60 + 1


def utm_zone(lon_deg, lat_deg):
    """UTM zone number (1..60) of a position, with the Norway and Svalbard
    exceptions of the zone grid.  Vectorised; returns an int array (or int)."""
    if isinstance(lon_deg, (int, float)) and isinstance(lat_deg, (int, float)):
        return _zone_of(float(lon_deg), float(lat_deg))
    lon = np.asarray(lon_deg, dtype=float)
    lat = np.asarray(lat_deg, dtype=float)
    lon = (lon + 180.0) % 360.0 - 180.0  # the antimeridian belongs to zone 1
    zone = (np.floor((lon + 180.0) / 6.0).astype(int) % 60) + 1
    norway = (lat >= 56.0) & (lat < 64.0) & (lon >= 3.0) & (lon < 12.0)
    zone = np.where(norway, 32, zone)
    svalbard = (lat >= 72.0) & (lat <= 84.0)
    for lo, hi, z in ((0.0, 9.0, 31), (9.0, 21.0, 33), (21.0, 33.0, 35), (33.0, 42.0, 37)):
        zone = np.where(svalbard & (lon >= lo) & (lon < hi), z, zone)
    return zone if zone.ndim else int(zone)


def utm_epsg(lon_deg, lat_deg):
    """EPSG code of the WGS 84 / UTM zone of a position (326zz north of the
    equator, 327zz south).  Vectorised like ``utm_zone``."""
    if isinstance(lon_deg, (int, float)) and isinstance(lat_deg, (int, float)):
        return (32700 if lat_deg < 0.0 else 32600) + _zone_of(float(lon_deg), float(lat_deg))
    zone = np.asarray(utm_zone(lon_deg, lat_deg))
    south = np.asarray(lat_deg, dtype=float) < 0.0
    epsg = np.where(south, 32700, 32600) + zone
    return epsg if epsg.ndim else int(epsg)


@lru_cache(maxsize=64)
def transformer(src_epsg: int, dst_epsg: int) -> Transformer:
    """A cached x/y-ordered pyproj transformer (building one costs milliseconds,
    using one costs microseconds)."""
    return Transformer.from_crs(CRS.from_epsg(src_epsg), CRS.from_epsg(dst_epsg), always_xy=True)


def lonlat_to_utm(lon_deg, lat_deg, epsg: int):
    """WGS 84 longitude/latitude (degrees) to easting/northing (m) in ``epsg``."""
    return _transform(transformer(WGS84_EPSG, epsg), lon_deg, lat_deg)


def utm_to_lonlat(x_m, y_m, epsg: int):
    """Easting/northing (m) in ``epsg`` to WGS 84 longitude/latitude (degrees)."""
    return _transform(transformer(epsg, WGS84_EPSG), x_m, y_m)


def _transform(t: Transformer, a, b):
    """``t.transform(a, b)``, but a pair of 1-element arrays goes through as
    floats and comes back as arrays of their shape: pyproj ≥ 3.7 converts
    such arrays to scalars itself, which NumPy ≥ 1.25 deprecates."""
    if isinstance(a, np.ndarray) and a.ndim and a.size == 1 and np.size(b) == 1:
        x, y = t.transform(float(a.reshape(-1)[0]), float(np.reshape(b, -1)[0]))
        return np.full(a.shape, x), np.full(np.shape(b), y)
    return t.transform(a, b)


def utm_and_convergence(lon_deg: float, lat_deg: float, epsg: int):
    """(x, y, convergence in degrees) of one position, with one projection
    call for both (see ``meridian_convergence_deg``)."""
    step = 1e-4 if lat_deg <= 0.0 else -1e-4
    x, y = transformer(WGS84_EPSG, epsg).transform([lon_deg, lon_deg], [lat_deg, lat_deg + step])
    dx, dy = (x[1] - x[0]) * np.sign(step), (y[1] - y[0]) * np.sign(step)
    return float(x[0]), float(y[0]), -math.degrees(math.atan2(dx, dy))


def meridian_convergence_deg(lon_deg, lat_deg, epsg: int):
    """Meridian convergence (degrees): the grid azimuth of *true* north is
    ``-convergence``, so a true azimuth A has grid azimuth ``A - convergence``.

    Positive east of the central meridian in the northern hemisphere (there
    the meridians lean toward the pole, west of grid north).  Computed from
    the projection itself by a short step north, so it holds in any zone and
    either hemisphere without a series formula.
    """
    lon = np.asarray(lon_deg, dtype=float)
    lat = np.asarray(lat_deg, dtype=float)
    step = 1e-4
    # Step away from the pole so the second point stays on the globe.
    sign = np.where(lat > 0.0, -1.0, 1.0)
    x0, y0 = lonlat_to_utm(lon, lat, epsg)
    x1, y1 = lonlat_to_utm(lon, lat + sign * step, epsg)
    dx = (np.asarray(x1) - np.asarray(x0)) * sign
    dy = (np.asarray(y1) - np.asarray(y0)) * sign
    return -np.degrees(np.arctan2(dx, dy))
