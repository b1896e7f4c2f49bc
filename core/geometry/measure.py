"""Measuring on the ground and finding the photos of a place.

Points are ground points in a WGS 84 / UTM grid (x east, y north, metres,
``epsg``), as the mappers of ``core.mapping`` give them.  Lengths and areas
come in two flavours, both horizontal (heights are ignored):

- **ellipsoidal**: geodesics and the geodesic polygon area on the WGS 84
  ellipsoid, between the points' longitudes and latitudes — the true
  horizontal distance, whatever the projection;
- **grid**: straight lines and the shoelace area in the UTM grid — what QGIS
  measures in a UTM layer and what the ``footprints`` algorithm's ``area_m2``
  is.  It differs from the ellipsoidal value by the grid's scale factor
  (0.9996 on the central meridian, up to about 1.001 at a zone's edge).

Photos are found by their camera position (UTM x, y; NaN when unknown) and
footprint (a ring of UTM x, y vertices, or None).
"""

import math
from dataclasses import dataclass
from typing import Optional, Sequence, Tuple

import numpy as np
from pyproj import Geod

from . import geodesy


def _xy(points) -> np.ndarray:
    """(N, 2) float x, y of (N, 2+) points; (0, 2) for none."""
    a = np.asarray(points, dtype=float)
    return np.atleast_2d(a)[:, :2] if a.size else np.zeros((0, 2))


@dataclass(frozen=True)
class Measurement:
    """Segment lengths (m) of a polyline — of a polygon when ``closed``,
    whose last segment then goes back to the first point — with their total
    and, for a closed polygon of three or more points, its area (m²).
    ``*_grid`` are the UTM-grid values; see the module docstring."""

    segments_m: Tuple[float, ...]
    segments_grid_m: Tuple[float, ...]
    closed: bool
    area_m2: Optional[float] = None
    area_grid_m2: Optional[float] = None

    @property
    def total_m(self) -> float:
        return float(sum(self.segments_m))

    @property
    def total_grid_m(self) -> float:
        return float(sum(self.segments_grid_m))


def measure(points_xy, epsg: int, closed: bool = False) -> Measurement:
    """Lengths and area of the ground points ``points_xy`` (N, 2+) in the UTM
    grid ``epsg``, in order; ``closed`` adds the segment back to the first
    point and, with three or more points, the area (of a simple polygon)."""
    xy = _xy(points_xy)
    n = len(xy)
    closed = closed and n >= 3
    if n < 2:
        return Measurement((), (), closed)
    ring = np.vstack([xy, xy[:1]]) if closed else xy
    lon, lat = geodesy.utm_to_lonlat(ring[:, 0], ring[:, 1], epsg)
    lon, lat = np.asarray(lon, dtype=float), np.asarray(lat, dtype=float)
    geod = Geod(ellps="WGS84")
    if n == 2 and not closed:
        # One segment as plain floats: pyproj 3.7 turns 1-element arrays into
        # scalars itself, a conversion NumPy ≥ 1.25 deprecates.
        geodesic = geod.inv(float(lon[0]), float(lat[0]), float(lon[1]), float(lat[1]))[2]
    else:
        _, _, geodesic = geod.inv(lon[:-1], lat[:-1], lon[1:], lat[1:])
    grid = np.hypot(*np.diff(ring, axis=0).T)
    area = area_grid = None
    if closed:
        area = abs(float(geod.polygon_area_perimeter(lon[:-1], lat[:-1])[0]))
        area_grid = polygon_area_grid_m2(xy)
    return Measurement(tuple(float(d) for d in np.atleast_1d(geodesic)),
                       tuple(float(d) for d in grid), closed, area, area_grid)


def polygon_area_grid_m2(ring_xy) -> float:
    """Area of a simple polygon in its grid (shoelace formula); the ring may
    or may not repeat its first vertex."""
    xy = _xy(ring_xy)
    x, y = xy[:, 0] - xy[0, 0], xy[:, 1] - xy[0, 1]  # small numbers: no cancellation
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


def point_in_polygon(x: float, y: float, ring_xy) -> bool:
    """True when (x, y) lies inside the ring (even-odd rule; the ring may or
    may not repeat its first vertex; a point exactly on an edge may fall
    either way)."""
    ring = _xy(ring_xy)
    if len(ring) < 3 or not np.all(np.isfinite(ring)):
        return False
    xa, ya = ring[:, 0], ring[:, 1]
    xb, yb = np.roll(xa, -1), np.roll(ya, -1)
    straddles = (ya > y) != (yb > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_cross = xa + (y - ya) * (xb - xa) / (yb - ya)
    return bool(np.count_nonzero(straddles & (x < x_cross)) % 2)


def horizontal_distances_m(x: float, y: float, positions_xy) -> np.ndarray:
    """Grid distance (m) from (x, y) to each camera position (N, 2+); NaN
    where the position is unknown."""
    pos = _xy(positions_xy)
    return np.hypot(pos[:, 0] - x, pos[:, 1] - y)


def photos_containing(x: float, y: float, footprints: Sequence, positions_xy) -> list:
    """Indices of the photos whose footprint contains (x, y), nearest camera
    first (horizontal grid distance from the camera position to the point;
    photos without a known position last).  ``footprints[i]`` is a ring or
    None."""
    if not len(footprints):
        return []
    dist = horizontal_distances_m(x, y, positions_xy)
    inside = [i for i, ring in enumerate(footprints)
              if ring is not None and point_in_polygon(x, y, ring)]
    return sorted(inside, key=lambda i: (not math.isfinite(dist[i]), dist[i], i))


def pick_photo(x: float, y: float, footprints: Sequence, positions_xy,
               tolerance_m: float) -> Optional[int]:
    """The photo a click at (x, y) designates: the nearest camera position
    within ``tolerance_m``, else the nearest-camera photo whose footprint
    contains the point, else None."""
    if not len(footprints):
        return None
    dist = horizontal_distances_m(x, y, positions_xy)
    near = np.nonzero(np.isfinite(dist) & (dist <= tolerance_m))[0]
    if near.size:
        return int(near[np.argmin(dist[near])])
    inside = photos_containing(x, y, footprints, positions_xy)
    return inside[0] if inside else None


def heading_arrow(mapper, head_fraction: float = 0.25, head_angle_deg: float = 25.0):
    """Where the top of a photo points, as polylines to draw in the grid:
    ``[shaft, head]`` (each (K, 2) UTM x, y), or None when no ray of the
    image's upper middle meets the ground.

    The shaft goes from the camera's nadir to the ground point a quarter of
    the image height above the image centre (the centre when that one
    misses): for a nadir photo it shows the image's "up", for an oblique one
    where the camera looks.  ``mapper`` is a ``core.mapping`` mapper."""
    width, height = mapper.image_size
    start = np.asarray(mapper.position, dtype=float)[:2]
    for row in (height / 4.0, height / 2.0):
        xyz, ok, _ = mapper.pixel_to_ground([width / 2.0], [row])
        if ok[0]:
            break
    else:
        return None
    end = xyz[0, :2]
    shaft = end - start
    length = float(np.hypot(*shaft))
    if not length > 0.0:
        return None
    back = -shaft * head_fraction
    a = math.radians(head_angle_deg)
    rot = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    head = np.array([end + rot @ back, end, end + rot.T @ back])
    return [np.array([start, end]), head]
