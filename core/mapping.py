"""Mapping photos to the ground with either method, behind one interface.

A *mapper* is one photo ready for use: ``pixel_to_ground``, ``footprint``,
``ground_to_pixel`` and ``gsd_m``, in the UTM grid of the run.  The rigorous
method (``core.projection``, default) and the paper's (``core.paper``) both
provide one; ``mapper_for`` picks by the calibration document.

The ground is chosen by ``GroundSpec.known`` (the ``KNOWN`` parameter of the
algorithms): the metadata plane ``Z = abs_alt − rel_alt`` of each photo, a
DEM, or a fixed Z, X or Y (the paper's formulas (9), (7), (8)).
"""

from dataclasses import dataclass
import math
from typing import Optional

import numpy as np

from . import calibration, geodesy, projection, terrain
from .projection import Correction, ModelError

KNOWN_PLANE, KNOWN_DEM, KNOWN_Z, KNOWN_X, KNOWN_Y = range(5)

DEFAULT_FOOTPRINT_RANGE_M = 1000.0


@dataclass(frozen=True)
class GroundSpec:
    """Which ground pixels are mapped onto (see the module docstring)."""

    known: int = KNOWN_PLANE
    value: Optional[float] = None
    dem: Optional[terrain.Dem] = None

    def surface(self, meta):
        """The ground surface for one photo (a plane, vertical plane or DEM)."""
        if self.known == KNOWN_PLANE:
            if meta.ground_z is None:
                raise ModelError("no absolute and relative altitude: the metadata ground "
                                 "plane is unknown")
            return terrain.Plane(meta.ground_z)
        if self.known == KNOWN_DEM:
            if self.dem is None:
                raise ValueError("KNOWN=DEM needs a DEM")
            return self.dem
        if self.value is None or not math.isfinite(self.value):
            raise ValueError("a fixed X, Y or Z needs a finite VALUE")
        if self.known == KNOWN_Z:
            return terrain.Plane(float(self.value))
        if self.known in (KNOWN_X, KNOWN_Y):
            return terrain.VerticalPlane(self.known - KNOWN_X, float(self.value))
        raise ValueError("unknown ground choice %r" % (self.known,))


class RigorousMapper:
    """A photo under the rigorous model, optionally calibrated."""

    method = "rigorous"

    def __init__(self, meta, surface, correction: Correction, epsg: int,
                 takeoff_z: Optional[float] = None):
        self.meta = meta
        self.surface = surface
        self.model = projection.photo_model(meta, correction, epsg=epsg, takeoff_z=takeoff_z)
        self.epsg = self.model.epsg

    @property
    def position(self):
        return self.model.position

    @property
    def image_size(self):
        """(width, height) in pixels of the photo's file."""
        return self.model.intrinsics.width, self.model.intrinsics.height

    def pixel_to_ground(self, col, row, max_range_m=terrain.DEFAULT_MAX_RANGE_M):
        return projection.pixel_to_ground(self.model, col, row, self.surface, max_range_m)

    def ground_to_pixel(self, points):
        return projection.ground_to_pixel(self.model, points)

    def footprint(self, max_range_m=DEFAULT_FOOTPRINT_RANGE_M, per_edge=8):
        return projection.footprint(self.model, self.surface, per_edge, max_range_m)

    def gsd_m(self) -> float:
        return projection.ground_sample_distance_m(self.model, self.surface)

    def attributes(self) -> dict:
        """Method-specific attributes for the footprint layer."""
        return {}


def mapper_for(meta, doc: Optional[dict], ground: GroundSpec, epsg: int,
               takeoff_z: Optional[float] = None, yaw_source: Optional[str] = None):
    """The mapper of a photo: the method of the calibration document ``doc``
    (None: the uncalibrated rigorous model).  ``yaw_source`` overrides the
    calibration's.  Raises ModelError when the photo's metadata cannot give
    a model, with the reason."""
    surface = ground.surface(meta)
    if doc is not None and doc["method"] == "paper":
        from .paper import PaperMapper  # the paper's model, kept apart
        return PaperMapper(meta, surface, doc, epsg)
    correction = Correction() if doc is None else calibration.correction_from_doc(doc)
    if yaw_source is not None:
        correction = Correction(**{**correction.__dict__, "yaw_source": yaw_source})
    return RigorousMapper(meta, surface, correction, epsg, takeoff_z)


def estimate_takeoff_z(metas, dem: Optional[terrain.Dem], epsg: int) -> Optional[float]:
    """Ground height at take-off for the "take-off + relative altitude" mode,
    taken under the photo with the lowest relative altitude (the nearest to
    take-off that the photos tell): from the DEM, or without one from that
    photo's metadata plane (which makes the mode equal to absolute altitude).
    None when unknown."""
    candidates = [m for m in metas if m.rel_alt is not None and m.lat is not None]
    if not candidates:
        return None
    first = min(candidates, key=lambda m: m.rel_alt)
    if dem is None:
        return first.ground_z
    x, y = geodesy.lonlat_to_utm(first.lon, first.lat, epsg)
    z = float(dem.height(x, y))
    return z if np.isfinite(z) else None
