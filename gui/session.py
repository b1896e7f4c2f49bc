"""The photo dock's working state, free of widgets: the open folder, the
calibration, the ground, and each photo's metadata, mapper and footprint
(cached until the calibration or the ground changes).

Ground coordinates are in the folder's UTM grid ``epsg``: the zone of its
first photo with a position, as the Processing algorithms choose it.
"""

import math
import os
from dataclasses import dataclass
from typing import Optional

import numpy as np

from ..adapter.messages import user_message
from ..core import mapping
from ..core.codes import Ground, Method, PixelStatus
from ..core.errors import QT_TRANSLATE_NOOP, DirectGeoError, ModelError
from ..core.geometry import geodesy, measure
from ..core.io import photos
from ..core.io.metadata import read_photo
from .points_layer import GroundPoint

FOOTPRINT_PER_EDGE = 8  # border rays per image edge, as the footprint casts them


@dataclass(frozen=True)
class FootprintMisses:
    """Border rays of a photo: on the ground (``hit``), off the DEM
    (``off_dem``: they meet the level plane below the camera) and seeing
    the horizon (``horizon``: they meet neither within the range)."""

    hit: int
    off_dem: int
    horizon: int


def _border_pixels(width: int, height: int, per_edge: int):
    """(col, row) arrays around the image border, ``per_edge`` per edge,
    corners included (pixel-corner coordinates: 0 … width, 0 … height)."""
    t = np.arange(per_edge) / per_edge
    col = np.concatenate([t * width, np.full(per_edge, float(width)),
                          (1 - t) * width, np.zeros(per_edge)])
    row = np.concatenate([np.zeros(per_edge), t * height, np.full(per_edge, float(height)),
                          (1 - t) * height])
    return col, row


class PhotoSession:
    """Photos of one folder mapped with one calibration on one ground.

    ``meta`` and ``mapper`` raise a ``DirectGeoError`` (a photo that cannot
    be read, metadata that give no model, a ground that needs what is
    missing), with a message fit for the user."""

    def __init__(self):
        self.folder: Optional[str] = None
        self.paths = []
        self.epsg: Optional[int] = None
        self.doc: Optional[dict] = None
        self.calibration_path: Optional[str] = None
        self.ground = mapping.GroundSpec()
        self._metas = {}
        self._mappers = {}
        self._footprints = {}
        self.skipped = []        # (path, reason) left out of the last folder_index

    # -- folder ----------------------------------------------------------------
    def open_folder(self, folder: str):
        """List the folder's photos and choose the grid; returns the paths.
        Raises PhotoFolderError (no such folder)."""
        folder = os.path.abspath(folder)
        paths = [os.path.abspath(p) for p in photos.list_photos(folder)]
        if folder != self.folder:
            self._metas.clear()
        self.folder = folder
        self.paths = paths
        self.epsg = self._first_zone(paths)
        self._forget_mappings()
        return paths

    def _first_zone(self, paths) -> Optional[int]:
        for path in paths:
            try:
                meta = self.meta(path)
            except DirectGeoError:
                continue
            if meta.utm_epsg:
                return meta.utm_epsg
        return None

    def contains(self, path: str) -> bool:
        return os.path.abspath(path) in self.paths

    def path_of(self, name: str) -> Optional[str]:
        """The folder's photo a reference names (``photos.photo_key``: any case,
        with or without extension), or None."""
        key = photos.photo_key(name)
        return next((p for p in self.paths if photos.photo_key(p) == key), None)

    # -- settings --------------------------------------------------------------
    def set_calibration(self, doc: Optional[dict], path: Optional[str]):
        """A validated calibration document (``mapping.check_calibration``), or
        None for the metadata as they are."""
        self.doc = doc
        self.calibration_path = path if doc is not None else None
        self._forget_mappings()

    def set_ground(self, ground: mapping.GroundSpec):
        self.ground = ground
        self._forget_mappings()

    def _forget_mappings(self):
        self._mappers.clear()
        self._footprints.clear()

    @property
    def method(self) -> str:
        return self.doc["method"] if self.doc else Method.RIGOROUS.value

    # -- photos ----------------------------------------------------------------
    def meta(self, path: str):
        path = os.path.abspath(path)
        if path not in self._metas:
            self._metas[path] = read_photo(path)
        return self._metas[path]

    def mapper(self, path: str):
        """The photo's mapper in the session's grid (cached)."""
        path = os.path.abspath(path)
        if path not in self._mappers:
            meta = self.meta(path)
            epsg = self.epsg or meta.utm_epsg
            if not epsg:
                raise ModelError(QT_TRANSLATE_NOOP("core", "no GPS position in the metadata"))
            self._mappers[path] = mapping.mapper_for(meta, self.doc, self.ground, epsg)
        return self._mappers[path]

    def pixel_point(self, path: str, col: float, row: float) -> Optional[GroundPoint]:
        """The ``GroundPoint`` of the photo's pixel (col, row), with its error
        bar (``mapping.point_error``), or None when its ray misses the ground."""
        mapper = self.mapper(path)
        xyz, ok, rng = mapper.pixel_to_ground([col], [row])
        if not ok[0]:
            return None
        x, y, z = (float(v) for v in xyz[0])
        lon, lat = geodesy.utm_to_lonlat(x, y, mapper.epsg)
        error = mapping.point_error(mapper, self.doc, self.ground, float(col), float(row))
        return GroundPoint(path=os.path.abspath(path), col=float(col), row=float(row), x=x, y=y,
                           z=z, lat=float(lat), lon=float(lon), range_m=float(rng[0]),
                           method=mapper.method, epsg=mapper.epsg, flags=error.flag,
                           err_h95_m=error.h95_m, err_major_m=error.major_m,
                           err_minor_m=error.minor_m, err_azimuth_deg=error.azimuth_deg,
                           err_z95_m=error.z95_m)

    def footprint(self, path: str):
        """``(vertices (K, 3), clipped)`` as the ``footprints`` algorithm
        computes them (same range, same vertices); vertices None when the
        footprint misses the ground."""
        path = os.path.abspath(path)
        if path not in self._footprints:
            vertices, clipped = self.mapper(path).footprint(mapping.DEFAULT_FOOTPRINT_RANGE_M)
            if not np.all(np.isfinite(vertices)):
                vertices = None
            self._footprints[path] = (vertices, clipped)
        return self._footprints[path]

    def footprint_misses(self, path: str) -> "FootprintMisses":
        """How the border rays of the photo (those of its footprint) meet the
        ground within the footprint's range: a missed ray that meets the
        level plane below the camera left the DEM; one that meets neither
        sees the horizon (or reaches beyond the range)."""
        mapper = self.mapper(path)
        width, height = mapper.image_size
        col, row = _border_pixels(width, height, FOOTPRINT_PER_EDGE)
        limit = mapping.DEFAULT_FOOTPRINT_RANGE_M
        _, ok, _ = mapper.pixel_to_ground(col, row, limit)
        missed = ~np.asarray(ok, dtype=bool)
        off_dem = 0
        if missed.any() and self.ground.known == Ground.DEM:
            level = self._level_mapper(path, mapper)
            if level is not None:
                _, on_level, _ = level.pixel_to_ground(col[missed], row[missed], limit)
                off_dem = int(np.count_nonzero(on_level))
        return FootprintMisses(hit=int(np.count_nonzero(~missed)), off_dem=off_dem,
                               horizon=int(np.count_nonzero(missed)) - off_dem)

    def _level_mapper(self, path, mapper):
        """The photo's mapper onto the level plane below its camera: at the
        DEM's height under the camera, else the metadata ground, else the
        DEM's lowest point (None when there is no such height)."""
        meta = self.meta(path)
        dem = self.ground.dem
        z = float(dem.height(mapper.position[0], mapper.position[1]))
        if not math.isfinite(z):
            z = meta.ground_z if meta.ground_z is not None else dem.z_min
        if not math.isfinite(z) or z >= mapper.position[2]:
            return None
        try:
            return mapping.mapper_for(meta, self.doc, mapping.GroundSpec(known=Ground.Z, value=z),
                                      mapper.epsg)
        except DirectGeoError:
            return None

    def folder_index(self):
        """``(paths, footprints, positions)`` of the folder's photos that can
        be mapped: footprint rings (or None) and camera positions (N, 3);
        the others are left out, with the reason, in ``skipped``."""
        kept, rings, positions = [], [], []
        self.skipped = []
        for path in self.paths:
            try:
                mapper = self.mapper(path)
                ring, _ = self.footprint(path)
            except DirectGeoError as err:
                self.skipped.append((path, user_message(err)))
                continue
            kept.append(path)
            rings.append(None if ring is None else ring[:, :2])
            positions.append(np.asarray(mapper.position, dtype=float))
        return kept, rings, np.array(positions).reshape(-1, 3)

    # -- places ----------------------------------------------------------------
    def ground_point(self, path: str, x: float, y: float):
        """The ground point (x, y, z) of the photo's ground at (x, y); z NaN
        where it is unknown (off the DEM)."""
        return np.array([x, y, float(self.mapper(path).surface.height(x, y))])

    def pixel_of(self, path: str, x: float, y: float):
        """Where the ground point at (x, y) is in the photo:
        ``(col, row, status)``, a ``PixelStatus``: INSIDE, OUTSIDE (of the
        image), BEHIND (the camera) or NO_GROUND (no height there)."""
        point = self.ground_point(path, x, y)
        if not math.isfinite(point[2]):
            return math.nan, math.nan, PixelStatus.NO_GROUND
        col, row, in_front, inside, _ = self.mapper(path).ground_to_pixel(point[None, :])
        status = PixelStatus.INSIDE if inside[0] else (
            PixelStatus.OUTSIDE if in_front[0] else PixelStatus.BEHIND)
        return float(col[0]), float(row[0]), status

    def photos_at(self, x: float, y: float):
        """``[(path, col, row, distance_m)]`` of the folder's photos whose
        footprint contains (x, y) and whose image shows it, nearest camera
        first (horizontal distance)."""
        paths, rings, positions = self.folder_index()
        found = []
        dist = measure.horizontal_distances_m(x, y, positions)
        for i in measure.photos_containing(x, y, rings, positions):
            col, row, status = self.pixel_of(paths[i], x, y)
            if status == PixelStatus.INSIDE:
                found.append((paths[i], col, row, float(dist[i])))
        return found

    def pick(self, x: float, y: float, tolerance_m: float) -> Optional[str]:
        """The folder's photo a map click at (x, y) designates
        (``core.measure.pick_photo``), or None."""
        paths, rings, positions = self.folder_index()
        index = measure.pick_photo(x, y, rings, positions, tolerance_m)
        return None if index is None else paths[index]
