"""Footprints of many photos at once: what ``footprints`` writes per photo —
the outline (``Mapper.footprint``), the GSD (``Mapper.gsd_m``) and the
outline's largest error bar (``mapping.footprint_error_max_m``) — as arrays
over the photos of one camera, for a survey of thousands of photos.

Photo by photo these are a few dozen rays each, so their cost is numpy's
per-call overhead, not arithmetic; here the rays of all photos of one camera
(one ``Intrinsics`` and ``Correction``) are cast together, each photo on its
own level plane.  Each result is the per-photo path's to rounding
(tests/test_footprints_batch.py).  Where that path does more than cast rays
onto a level plane — the paper method, a DEM — the photo's result is None
and the caller takes the per-photo path.
"""

import math
from dataclasses import dataclass
from typing import List, Optional

import numpy as np

from . import mapping
from .geometry import camera, terrain
from .rigorous import projection, uncertainty

# Photos cast at once: enough that numpy's per-call overhead is spread
# thin, few enough that the error propagation's Jacobians (32 pixels × 3 ×
# 23 columns × 8 bytes per photo, and their temporaries) stay in the CPU's
# cache — 64 photos took a quarter less time per photo than 256.
CHUNK_PHOTOS = 64


@dataclass(frozen=True)
class Footprint:
    """One photo's footprint: ``vertices`` (K, 3) clockwise from the image's
    top-left corner, ``clipped``, ``gsd_m`` (NaN: the centre ray misses) and
    ``error_max_m`` (NaN: a vertex without an error bar)."""

    vertices: np.ndarray
    clipped: bool
    gsd_m: float
    error_max_m: float


def footprints(mappers, doc: Optional[dict], ground: mapping.GroundSpec,
               settings: mapping.ErrorSettings,
               max_range_m: float = mapping.DEFAULT_FOOTPRINT_RANGE_M,
               per_edge: int = 8) -> List[Optional[Footprint]]:
    """Each mapper's ``Footprint`` as ``mapper.footprint(max_range_m,
    per_edge)``, ``mapper.gsd_m()`` and ``mapping.footprint_error_max_m``
    (``doc``, ``ground``, ``settings``) give it, or None where the photo
    needs the per-photo path (see the module docstring)."""
    results: List[Optional[Footprint]] = [None] * len(mappers)
    groups = {}
    for i, mapper in enumerate(mappers):
        if isinstance(mapper, mapping.RigorousMapper) and \
                isinstance(mapper.surface, terrain.Plane):
            key = (mapper.model.intrinsics, mapper.correction)
            groups.setdefault(key, []).append(i)
    for indices in groups.values():
        for start in range(0, len(indices), CHUNK_PHOTOS):
            chunk = indices[start:start + CHUNK_PHOTOS]
            for i, result in zip(chunk, _on_planes([mappers[i] for i in chunk], doc, ground,
                                                   settings, max_range_m, per_edge)):
                results[i] = result
    return results


def _on_planes(mappers, doc, ground, settings, max_range_m, per_edge):
    """The Footprints of rigorous photos of one camera, each on its level
    plane (None for a plane without a finite height: the per-photo path
    says what it makes of it)."""
    models = [m.model for m in mappers]
    ground_z = np.array([m.surface.z_m for m in mappers], dtype=float)
    vertices, clipped, gsd = outlines_on_planes(models, ground_z, per_edge, max_range_m)
    results = [None] * len(mappers)
    inside = np.nonzero(np.isfinite(ground_z))[0]
    if not inside.size:
        return results
    covs = np.stack([mapping.error_model(mappers[i], doc, ground, settings).input_cov()
                     for i in inside])
    cols, rows = projection.image_outline(models[0].intrinsics, per_edge)
    cov = uncertainty.propagate_on_level_planes(
        [models[i] for i in inside], mappers[0].correction, [mappers[i].meta for i in inside],
        covs, ground_z[inside], cols, rows, max_range_m)
    h95 = uncertainty.summarise(cov.reshape(-1, 3, 3)).h95_m.reshape(len(inside), -1)
    bounded = np.all(np.isfinite(h95), axis=1)
    error_max = np.where(bounded, np.max(np.where(bounded[:, None], h95, 0.0), axis=1),
                         math.nan)
    for k, i in enumerate(inside):
        results[i] = Footprint(vertices[i], bool(clipped[i]), float(gsd[i]),
                               float(error_max[k]))
    return results


def outlines_on_planes(models, ground_z_m, per_edge: int = 8,
                       max_range_m: float = mapping.DEFAULT_FOOTPRINT_RANGE_M):
    """``projection.footprint_and_gsd`` of photos of one camera (``models``
    sharing one ``Intrinsics``), each on its level plane z = ``ground_z_m``
    (N,): (vertices (N, 4·per_edge, 3), clipped (N,), gsd_m (N,)).  As
    there, a border ray that misses its plane within ``max_range_m`` stands
    in by the point at that range horizontally in its direction, on the
    plane (on a plane ``terrain.exit_heights`` is nowhere: the level is the
    plane's), and makes the footprint clipped; ``gsd_m`` is
    ``projection._gsd``'s of the image centre's ray (NaN where it misses)."""
    intr = models[0].intrinsics
    col, row = projection.image_outline(intr, per_edge)
    col = np.append(col, intr.width / 2.0)
    row = np.append(row, intr.height / 2.0)
    rays_cam = camera.pixel_to_ray(intr, col, row)             # (P, 3), unit
    R = np.stack([m.R_enu_from_cam for m in models])           # (N, 3, 3)
    position = np.stack([m.position for m in models])          # (N, 3)
    level = np.broadcast_to(np.asarray(ground_z_m, dtype=float)[:, None], (len(models),
                                                                            len(col)))
    rays = np.einsum("nkj,pj->npk", R, rays_cam)               # (N, P, 3)
    origin = position[:, None, :]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        # terrain.intersect on a plane: rays going down that meet it within
        # range; a pixel beyond the lens model has a NaN ray and no point.
        defined = np.isfinite(rays).all(axis=-1)
        dz = np.where(defined, rays[..., 2], -1.0)
        going_down = dz < -1e-12
        t = np.where(going_down, (level - origin[..., 2]) / np.where(going_down, dz, -1.0),
                     np.nan)
        ok = going_down & (t >= 0.0) & (t <= max_range_m) & defined
        t = np.where(ok, t, np.nan)
        points = origin + t[..., None] * rays
        centre, range_m = points[:, -1], t[:, -1]
        cos_incidence = np.maximum(np.abs(centre[:, 2] - position[:, 2]) / range_m, 1e-6)
        gsd = np.where(ok[:, -1], range_m / (0.5 * (intr.fx + intr.fy)) / np.sqrt(cos_incidence),
                       math.nan)
        rays, points, ok, level = rays[:, :-1], points[:, :-1], ok[:, :-1], level[:, :-1]
        clipped = ~ok.all(axis=1)
        # footprint_and_gsd's missed rays: to the level within range, else
        # the range limit in the ray's horizontal direction.
        t = (level - origin[..., 2]) / rays[..., 2]
        meets = np.isfinite(t) & (t > 0.0) & (t <= max_range_m)
        on_level = origin + np.where(meets, t, 0.0)[..., None] * rays
        horizontal = rays[..., :2]
        norm = np.linalg.norm(horizontal, axis=-1)
        norm = np.where(norm > 1e-12, norm, 1.0)
        far = np.concatenate([origin[..., :2] + max_range_m * horizontal / norm[..., None],
                              level[..., None]], axis=-1)
        on_level[..., 2] = level
        points = np.where(ok[..., None], points, np.where(meets[..., None], on_level, far))
    return points, clipped, gsd
