"""Georeferenced photos: a photo resampled onto a north-up ground grid.

Every output cell is filled by inverse mapping: the cell centre (x, y) on the
ground (z from the plane or the DEM) is projected into the photo
(``project`` of a mapper, lens included) and the photo is sampled
there bilinearly.  Cells whose ground point the photo does not see (outside
the image, behind the camera, off the DEM) are no-data.  On a DEM, ground
hidden from the camera (behind a hill in an oblique photo) is no-data too
when a ``DepthMap`` is given: without it the cell would show what hides it,
a second copy of the hill.

Grids are north-up in the photo's UTM zone: the top-left corner ``(x0, y0)``
and the cell size ``gsd_m``; cell (r, c) has its centre at
``(x0 + (c + ½)·gsd, y0 − (r + ½)·gsd)``.  Image arrays are (bands, rows,
cols); pixel (col, row) follows core.camera: the centre of array element
[.., i, j] is at (j + ½, i + ½).
"""

import math
from dataclasses import dataclass
from typing import Optional

import numpy as np

from .errors import QT_TRANSLATE_NOOP, GroundError
from .geometry import terrain


@dataclass(frozen=True)
class Grid:
    """A north-up grid: top-left corner, cell size (m), size in cells."""

    x0: float
    y0: float
    gsd_m: float
    cols: int
    rows: int

    @property
    def geotransform(self):
        """GDAL's (x0, dx, 0, y0, 0, −dy)."""
        return (self.x0, self.gsd_m, 0.0, self.y0, 0.0, -self.gsd_m)

    def centres(self, row_start: int, row_end: int):
        """(x, y) arrays of the cell centres of rows [row_start, row_end)."""
        c = self.x0 + (np.arange(self.cols) + 0.5) * self.gsd_m
        r = self.y0 - (np.arange(row_start, row_end) + 0.5) * self.gsd_m
        return np.meshgrid(c, r)


MAX_CELLS = 400_000_000  # a grid larger than this is a mistake (a GSD far too small)


def grid_for(footprint_xy, gsd_m: float) -> Grid:
    """The grid covering a footprint (N, 2), its corners on multiples of the
    cell size (so photos of one flight share cell edges).  Raises
    ``GroundError`` when no such grid can be made."""
    if not (gsd_m > 0 and math.isfinite(gsd_m)):
        raise GroundError(QT_TRANSLATE_NOOP(
            "core", "the cell size must be a positive number of metres, not {0!r}"), gsd_m)
    xy = np.asarray(footprint_xy, dtype=float)
    if not np.isfinite(xy).all():
        raise GroundError(QT_TRANSLATE_NOOP("core", "the footprint is not finite"))
    x0 = math.floor(xy[:, 0].min() / gsd_m) * gsd_m
    x1 = math.ceil(xy[:, 0].max() / gsd_m) * gsd_m
    y0 = math.ceil(xy[:, 1].max() / gsd_m) * gsd_m
    y1 = math.floor(xy[:, 1].min() / gsd_m) * gsd_m
    cols = max(int(round((x1 - x0) / gsd_m)), 1)
    rows = max(int(round((y0 - y1) / gsd_m)), 1)
    if cols * rows > MAX_CELLS:
        raise GroundError(QT_TRANSLATE_NOOP(
            "core", "{0:d} × {1:d} cells of {2:.3g} m: the cell size is too small for this "
                    "footprint"), cols, rows, gsd_m)
    return Grid(x0=x0, y0=y0, gsd_m=gsd_m, cols=cols, rows=rows)


def bilinear(image: np.ndarray, col, row):
    """Sample ``image`` (bands, H, W) at pixel coordinates: (values (bands,
    N) float, valid (N,)).  Valid where the point lies on the image
    (0 ≤ col ≤ W, 0 ≤ row ≤ H); half a pixel at the border is the edge
    pixel's value."""
    bands, height, width = image.shape
    col = np.asarray(col, dtype=float).ravel()
    row = np.asarray(row, dtype=float).ravel()
    with np.errstate(invalid="ignore"):
        valid = (col >= 0) & (col <= width) & (row >= 0) & (row <= height)
    # Array coordinates of the pixel centres around each point.
    j0, j1, tj = _neighbours(np.clip(np.where(valid, col, 0.5) - 0.5, 0.0, width - 1.0), width)
    i0, i1, ti = _neighbours(np.clip(np.where(valid, row, 0.5) - 0.5, 0.0, height - 1.0),
                             height)
    # Flat indices of the four neighbours: one gather each per band.
    k00, k01 = i0 * width + j0, i0 * width + j1
    k10, k11 = i1 * width + j0, i1 * width + j1
    out = np.empty((bands, col.size), dtype=float)
    for b in range(bands):
        band = image[b].ravel()
        top = band[k00] + (band[k01] - band[k00].astype(float)) * tj
        bottom = band[k10] + (band[k11] - band[k10].astype(float)) * tj
        out[b] = top + (bottom - top) * ti
    return out, valid


def _neighbours(f, n):
    """For positions ``f`` in [0, n − 1] along n samples: the indices of the
    samples below and above each, and the fraction between them (one
    sample: both indices 0)."""
    low = np.minimum(f.astype(np.intp), max(n - 2, 0))
    return low, np.minimum(low + 1, n - 1), f - low


def polygon_x_range(polygon_xy, y_lo: float, y_hi: float):
    """The x extent of a polygon (N, 2) within the band y_lo ≤ y ≤ y_hi:
    (x_min, x_max), or None when it does not reach the band."""
    p = np.asarray(polygon_xy, dtype=float)
    q = np.roll(p, -1, axis=0)
    xs = list(p[(p[:, 1] >= y_lo) & (p[:, 1] <= y_hi), 0])
    for y in (y_lo, y_hi):
        crossing = (p[:, 1] - y) * (q[:, 1] - y) < 0
        t = (y - p[crossing, 1]) / (q[crossing, 1] - p[crossing, 1])
        xs.extend(p[crossing, 0] + t * (q[crossing, 0] - p[crossing, 0]))
    if not xs:
        return None
    return min(xs), max(xs)


class DepthMap:
    """What a photo sees first: the range (m) from the camera to the DEM
    along the rays of a grid of pixels, for telling hidden ground from seen
    ground (a z-buffer).

    The nodes are every ``width / nodes_across`` pixels (about as many down,
    the image's edges included: node (0, 0) is pixel position (0, 0), the
    image's top-left corner, not the centre of its top-left pixel), so
    ``nodes_across`` rays across bound the detail of the occlusion edges:
    a ground point is hidden when all four nodes around its pixel saw
    ground nearer than the point, by more than max(``tolerance_m``,
    ``relative_tolerance`` · range) — the tolerance of
    ``terrain.line_of_sight``.  Near an edge between a ridge and what lies
    behind it, some of the four nodes see the far side and the point counts
    as seen: the mask errs, within a node, on the side of showing the
    photo.  A node whose ray meets no ground (sky, off the DEM, beyond
    ``max_range_m``) hides nothing."""

    def __init__(self, mapper, max_range_m: float, nodes_across: int = 512,
                 tolerance_m: float = terrain.SIGHT_TOLERANCE_M,
                 relative_tolerance: float = terrain.SIGHT_RELATIVE_TOLERANCE):
        width, height = mapper.image_size
        across = max(int(nodes_across), 1)
        down = max(int(math.ceil(across * height / width)), 1)
        self.step_col = width / across
        self.step_row = height / down
        col, row = np.meshgrid(np.arange(across + 1) * self.step_col,
                               np.arange(down + 1) * self.step_row)
        _, ok, range_m = mapper.pixel_to_ground(col.ravel(), row.ravel(), max_range_m)
        self.range_m = np.where(ok, range_m, np.inf).reshape(col.shape)
        self.tolerance_m = tolerance_m
        self.relative_tolerance = relative_tolerance

    def hides(self, col, row, range_m):
        """True where ground at ``range_m`` seen at pixel (col, row) is hidden
        behind nearer ground (arrays of one shape; NaN pixels: False)."""
        col = np.asarray(col, dtype=float)
        row = np.asarray(row, dtype=float)
        rows, cols = self.range_m.shape
        fine = np.isfinite(col) & np.isfinite(row)
        j0, j1, _ = _neighbours(np.clip(np.where(fine, col, 0.0) / self.step_col, 0, cols - 1),
                                cols)
        i0, i1, _ = _neighbours(np.clip(np.where(fine, row, 0.0) / self.step_row, 0, rows - 1),
                                rows)
        d = self.range_m
        farthest_seen = np.maximum(np.maximum(d[i0, j0], d[i0, j1]),
                                   np.maximum(d[i1, j0], d[i1, j1]))
        tol = np.maximum(self.tolerance_m, self.relative_tolerance * range_m)
        with np.errstate(invalid="ignore"):
            return fine & (range_m > farthest_seen + tol)


def depth_map_for(mapper, surface, max_range_m: float) -> Optional[DepthMap]:
    """The ``DepthMap`` that hides ground behind terrain, or None where
    nothing can hide anything: a plane, or a model whose rays are not
    physical (the paper's line model meets the DEM by fixed-point
    iteration, not first along the ray)."""
    if not isinstance(surface, terrain.Dem) or not mapper.terrain_hides:
        return None
    return DepthMap(mapper, max_range_m)


def resample_rows(mapper, surface, image: np.ndarray, grid: Grid, row_start: int,
                  row_end: int, image_size, footprint_xy=None, depth=None):
    """One block of grid rows of the georeferenced photo: (values (bands,
    rows, cols) float, valid (rows, cols)).  ``image_size`` is the photo's
    (width, height) in the mapper's pixels; the decoded ``image`` may be a
    reduced copy and is sampled at the scaled position.  With the photo's
    ``footprint_xy`` only the columns the footprint reaches in this block
    (plus a cell) are mapped; the others are invalid at once.  With a
    ``depth`` map (``DepthMap``) ground it hides is invalid."""
    values = np.zeros((image.shape[0], row_end - row_start, grid.cols))
    valid = np.zeros((row_end - row_start, grid.cols), dtype=bool)
    c0, c1 = 0, grid.cols
    if footprint_xy is not None:
        y_hi = grid.y0 - row_start * grid.gsd_m
        y_lo = grid.y0 - row_end * grid.gsd_m
        reach = polygon_x_range(footprint_xy, y_lo, y_hi)
        if reach is None:
            return values, valid
        c0 = max(int(math.floor((reach[0] - grid.x0) / grid.gsd_m)) - 1, 0)
        c1 = min(int(math.ceil((reach[1] - grid.x0) / grid.gsd_m)) + 1, grid.cols)
        if c1 <= c0:
            return values, valid
    x, y = grid.centres(row_start, row_end)
    x, y = x[:, c0:c1], y[:, c0:c1]
    z = surface.height(x, y)
    points = np.column_stack([x.ravel(), y.ravel(), z.ravel()])
    col, row, in_front = mapper.project(points)
    scale_c = image.shape[2] / image_size[0]
    scale_r = image.shape[1] / image_size[1]
    sampled, on_image = bilinear(image, col * scale_c, row * scale_r)
    ok = in_front & on_image & np.isfinite(points[:, 2])
    if depth is not None and ok.any():
        range_m = np.linalg.norm(points - mapper.position, axis=1)
        ok &= ~depth.hides(col, row, range_m)
    values[:, :, c0:c1] = sampled.reshape((image.shape[0],) + x.shape)
    valid[:, c0:c1] = ok.reshape(x.shape)
    return values, valid
