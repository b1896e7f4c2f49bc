"""The photo dock's working state, free of widgets: the open folder, the
calibration, the ground, and each photo's metadata, mapper and footprint
(cached until the calibration or the ground changes).

Ground coordinates are in the folder's UTM grid ``epsg``: the zone of its
first photo with a position, as the Processing algorithms choose it.
"""

import math
import os
from typing import Optional

import numpy as np

from ..adapter.messages import user_message
from ..core import mapping
from ..core.codes import Method, PixelStatus
from ..core.errors import QT_TRANSLATE_NOOP, DirectGeoError, ModelError
from ..core.geometry import measure
from ..core.io import photos
from ..core.io.metadata import read_photo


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
