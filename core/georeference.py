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
from functools import cached_property
from typing import Optional

import numpy as np

from .errors import QT_TRANSLATE_NOOP, GroundError
from .geometry import camera, terrain
from .rigorous import projection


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


def grid_for(footprint_xy, gsd_m: float, within=None) -> Grid:
    """The grid covering a footprint (N, 2), its corners on multiples of the
    cell size (so photos of one flight share cell edges).  ``within``
    (xmin, ymin, xmax, ymax), where the ground can be seen (``seen_extent``
    on a DEM), trims off the cells whose centres lie outside it, which
    could only be no-data.  Raises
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
    if within is not None:
        # Cells whose centre lies outside ``within`` have no height.
        wx0 = math.floor(within[0] / gsd_m - 0.5) * gsd_m
        wx1 = math.ceil(within[2] / gsd_m + 0.5) * gsd_m
        wy0 = math.ceil(within[3] / gsd_m + 0.5) * gsd_m
        wy1 = math.floor(within[1] / gsd_m - 0.5) * gsd_m
        if max(x0, wx0) < min(x1, wx1) and max(y1, wy1) < min(y0, wy0):
            x0, x1, y0, y1 = max(x0, wx0), min(x1, wx1), min(y0, wy0), max(y1, wy1)
    cols = max(int(round((x1 - x0) / gsd_m)), 1)
    rows = max(int(round((y0 - y1) / gsd_m)), 1)
    if cols * rows > MAX_CELLS:
        raise GroundError(QT_TRANSLATE_NOOP(
            "core", "{0:d} × {1:d} cells of {2:.3g} m: the cell size is too small for this "
                    "footprint"), cols, rows, gsd_m)
    return Grid(x0=x0, y0=y0, gsd_m=gsd_m, cols=cols, rows=rows)


def seen_extent(footprint_xy, dem: terrain.Dem):
    """Where a photo's cells can have ground on a DEM: (xmin, ymin, xmax,
    ymax) around the quads of data (between four cell centres with heights)
    whose centres lie inside the footprint polygon (N, 2), with a quad's
    margin; None when there are none.  Beyond it the footprint goes on over
    no-data or past the DEM (``projection.footprint``): cells there are
    no-data."""
    h = dem.heights
    if h.shape[0] < 2 or h.shape[1] < 2:
        return None
    finite = np.isfinite(h)
    complete = finite[:-1, :-1] & finite[:-1, 1:] & finite[1:, :-1] & finite[1:, 1:]
    r, c = np.nonzero(complete)
    x = dem.x0 + (c + 1.0) * dem.dx
    y = dem.y0 - (r + 1.0) * dem.dy
    inside = _in_polygon(x, y, np.asarray(footprint_xy, dtype=float))
    if not inside.any():
        return None
    x, y = x[inside], y[inside]
    # The polygon's edges are chords of the photo's curved (lens) border:
    # a margin of a quad and a hundredth of the footprint's size (give a
    # footprint of 32 points per edge or more).
    span = np.ptp(footprint_xy, axis=0)
    mx, my = 1.5 * dem.dx + 0.01 * span[0], 1.5 * dem.dy + 0.01 * span[1]
    return x.min() - mx, y.min() - my, x.max() + mx, y.max() + my


def _in_polygon(x, y, polygon):
    """Even-odd rule: True where (x, y) lies inside the polygon (N, 2)."""
    inside = np.zeros(x.shape, dtype=bool)
    for (xa, ya), (xb, yb) in zip(polygon, np.roll(polygon, -1, axis=0)):
        if ya == yb:
            continue
        spans = (ya > y) != (yb > y)
        cross = xa + (y - ya) * (xb - xa) / (yb - ya)
        inside ^= spans & (x < cross)
    return inside


def halved(cells: np.ndarray) -> np.ndarray:
    """An overview level: (bands, H, W) uint8 averaged over 2 × 2 cells
    (rounded to the nearest), (bands, ⌈H/2⌉, ⌈W/2⌉); at an odd edge the
    cells there are averaged — GDAL's AVERAGE."""
    bands, height, width = cells.shape
    h2, w2 = height // 2, width // 2
    out = np.empty((bands, (height + 1) // 2, (width + 1) // 2), dtype=np.uint8)
    total = cells[:, 0:2 * h2:2, 0:2 * w2:2].astype(np.uint16)
    total += cells[:, 0:2 * h2:2, 1:2 * w2:2]
    total += cells[:, 1:2 * h2:2, 0:2 * w2:2]
    total += cells[:, 1:2 * h2:2, 1:2 * w2:2]
    total += 2
    total >>= 2
    out[:, :h2, :w2] = total
    if width % 2:  # the last column: two cells each
        pair = cells[:, 0:2 * h2:2, -1].astype(np.uint16)
        pair += cells[:, 1:2 * h2:2, -1]
        out[:, :h2, -1] = (pair + 1) >> 1
    if height % 2:  # the last row
        pair = cells[:, -1, 0:2 * w2:2].astype(np.uint16)
        pair += cells[:, -1, 1:2 * w2:2]
        out[:, -1, :w2] = (pair + 1) >> 1
    if width % 2 and height % 2:
        out[:, -1, -1] = cells[:, -1, -1]
    return out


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

    @cached_property
    def _farthest_m(self):
        """Per cell of nodes (the four around it) the farthest range seen."""
        d = self.range_m
        rows, cols = d.shape
        i1, j1 = min(1, rows - 1), min(1, cols - 1)
        top, bottom = d[:max(rows - 1, 1)], d[i1:i1 + max(rows - 1, 1)]
        both = np.maximum(top, bottom)
        return np.maximum(both[:, :max(cols - 1, 1)], both[:, j1:j1 + max(cols - 1, 1)])

    def cannot_hide(self, col_lo, col_hi, row_lo, row_hi, range_lo, range_hi):
        """True where no point seen within the pixel box [col_lo, col_hi] ×
        [row_lo, row_hi] at a range within [range_lo, range_hi] can be
        hidden (arrays of one shape): the box spans at most three cells of
        nodes each way and the farthest range seen in each of them reaches
        beyond range_hi, less the tolerance at range_lo."""
        farthest = self._farthest_m
        rows, cols = farthest.shape
        j0 = _low_node(np.array(col_lo, dtype=float), self.step_col, cols)
        j1 = _low_node(np.array(col_hi, dtype=float), self.step_col, cols)
        i0 = _low_node(np.array(row_lo, dtype=float), self.step_row, rows)
        i1 = _low_node(np.array(row_hi, dtype=float), self.step_row, rows)
        nearest = np.full(np.shape(j0), np.inf)
        for di in (0, 1, 2):
            for dj in (0, 1, 2):
                np.minimum(nearest, farthest[np.minimum(i0 + di, i1), np.minimum(j0 + dj, j1)],
                           out=nearest)
        tol = np.maximum(self.tolerance_m, self.relative_tolerance * range_lo)
        with np.errstate(invalid="ignore"):
            return (j1 - j0 <= 2) & (i1 - i0 <= 2) & (range_hi <= nearest + tol)

    def hides(self, col, row, range_m):
        """True where ground at ``range_m`` seen at pixel (col, row) is hidden
        behind nearer ground (arrays of one shape; NaN pixels: False)."""
        col = np.asarray(col, dtype=float)
        row = np.asarray(row, dtype=float)
        farthest = self._farthest_m
        fine = np.isfinite(col) & np.isfinite(row)
        if not fine.all():
            col, row = np.where(fine, col, 0.0), np.where(fine, row, 0.0)
        j = _low_node(col, self.step_col, farthest.shape[1])
        i = _low_node(row, self.step_row, farthest.shape[0])
        i *= farthest.shape[1]
        i += j
        limit = farthest.ravel().take(i)  # a 1-D take: faster than farthest[i, j]
        limit += np.maximum(self.tolerance_m, self.relative_tolerance * range_m)
        with np.errstate(invalid="ignore"):
            return fine & (range_m > limit)


def _low_node(position, step, cells):
    """Index of the cell of nodes (``cells`` of them, ``step`` apart) that a
    position lies in, the last one for the far edge and beyond."""
    f = position * (1.0 / step)  # a new array: ``position`` stays
    np.maximum(f, 0.0, out=f)  # two ufuncs: np.clip is several times slower
    i = f.astype(np.intp)
    np.minimum(i, cells - 1, out=i)
    return i


def depth_map_for(mapper, surface, max_range_m: float) -> Optional[DepthMap]:
    """The ``DepthMap`` that hides ground behind terrain, or None where
    nothing can hide anything: a plane, or a model whose rays are not
    physical (the paper's line model meets the DEM by fixed-point
    iteration, not first along the ray)."""
    if not isinstance(surface, terrain.Dem) or not mapper.terrain_hides:
        return None
    return DepthMap(mapper, max_range_m)


# Cells map to the photo through a coarse grid of nodes: the exact mapping
# (DEM height, lens) at nodes, bilinear between.  On a DEM the ground is
# bilinear within each quad of four DEM cell centres and bends (a kink)
# across their edges, so nodes sit on the cells either side of every quad
# edge and no interpolation spans one; within a quad, and on a plane,
# nodes are ``NODE_STEP_CELLS`` apart.  The mapping is then smooth inside
# each block of cells between four nodes, and its bilinear interpolation
# errs most near the block's centre and edge midpoints: a block is
# interpolated only when the exact mapping there is within ``CHECK_PX`` of
# it (``CHECK_PX`` is well under ``SOURCE_TOLERANCE_PX`` less the
# sampling's rounding, ``FRACTION_BITS``).  Every other block — one that
# bends more (the horizon), leaves the photo, the DEM's data or the
# camera's front — is mapped cell by cell, exactly.
NODE_STEP_CELLS = 16
SOURCE_TOLERANCE_PX = 0.05
CHECK_PX = 0.02
BORDER_MARGIN_PX = 1.0
# A block's range between its samples: within this of theirs (the range is
# far smoother than the pixel position; the checks bound the latter).
RANGE_MARGIN_M = 0.05
# Positions in the photo are rounded to 1/64 pixel for sampling (at most
# 1/128 px off): bilinear weights of 6 bits per axis, so the three bands
# of a pixel are interpolated at once in 21-bit lanes of one 64-bit integer
# (255 · 64 · 64 < 2²¹).
FRACTION_BITS = 6
LANE_BITS = 21
# Cells sampled at once: the dozen arrays of a chunk stay in the CPU's
# cache (a pass over the cells of a whole block streams megabytes through
# memory and takes two to three times as long), and each array operation
# is long enough that the threads' turns at the GIL cost little (half as
# many cells took a fifth longer on the P4RTK frame, twice as many no less).
SAMPLE_CHUNK = 65536
GOOD, OUT, EXACT = 0, 1, 2  # how the cells of a block are mapped


def source_pixels(mapper, surface, grid: Grid, row_start: int, row_end: int,
                  footprint_xy=None, depth=None, step: int = NODE_STEP_CELLS):
    """Where the cells of grid rows [row_start, row_end) come from in the
    photo: (col, row, valid), arrays (rows, cols), pixel coordinates of the
    mapper's image (``core.camera``), each within ``SOURCE_TOLERANCE_PX``
    − 1/128 px of the exact ``mapper.project`` of the cell's ground point;
    valid where the cell's ground is on the DEM, in front of the camera, on
    the image and (with a ``depth`` map) not hidden.  With the photo's
    ``footprint_xy`` only the columns the footprint reaches in this block
    (plus a cell) are mapped; the others are invalid at once."""
    shape = (row_end - row_start, grid.cols)
    col = np.zeros(shape)
    row = np.zeros(shape)
    valid = np.zeros(shape, dtype=bool)
    index, c, r = _sources(mapper, surface, grid, row_start, row_end, footprint_xy, depth, step)
    col.ravel()[index], row.ravel()[index], valid.ravel()[index] = c, r, True
    return col, row, valid


def _sources(mapper, surface, grid, row_start, row_end, footprint_xy, depth, step):
    """``source_pixels`` of the valid cells only: (flat index in the block of
    rows, col, row)."""
    empty = np.zeros(0, dtype=np.intp), np.zeros(0), np.zeros(0)
    model = _pinhole(mapper)
    projective = model is not None and step >= 2
    # Through a pinhole the nodes bound which cells can reach the image
    # (``_projective``); else the footprint does, a polygon of the photo's
    # outline (on a surface model, ground seen between its vertices may lie
    # outside it, but the paper's model has no pinhole to bound it by).
    c0, c1 = (0, grid.cols) if projective else _reach(grid, row_start, row_end, footprint_xy)
    if c1 <= c0:
        return empty
    width, height = mapper.image_size
    rows = np.arange(row_start, row_end)
    cols = np.arange(c0, c1)
    quad_r = quad_c = None
    if isinstance(surface, terrain.Dem):
        # The DEM quad of each cell centre (terrain.Dem.height's indices).
        quad_c = np.floor((grid.x0 + (cols + 0.5) * grid.gsd_m - surface.x0) / surface.dx - 0.5)
        quad_r = np.floor((surface.y0 - grid.y0 + (rows + 0.5) * grid.gsd_m) / surface.dy - 0.5)
    node_r = _nodes(rows, step, quad_r)
    node_c = _nodes(cols, step, quad_c)
    if projective and len(node_r) >= 2 and len(node_c) >= 2:
        return _projective(mapper, model, surface, grid, rows, cols, node_r, node_c, depth)
    need_range = depth is not None
    if step < 2 or len(node_r) < 2 or len(node_c) < 2:
        exact = _exact(mapper, surface, grid, *np.meshgrid(rows, cols, indexing="ij"))
        c, r, ok, range_m = (a.reshape(len(rows), len(cols)) for a in exact)
        ok &= _on_image(c, r, width, height)
        may_hide = ok
    else:
        c, r, ok, range_m, may_hide = _interpolated(mapper, surface, grid, rows, cols, node_r,
                                                    node_c, width, height, depth)
    # Flat indices in the block of rows (all columns) of the valid cells:
    # those of ``ok`` placed in the block's full width (no division).
    k = np.flatnonzero(ok)
    c, r = c.ravel().take(k), r.ravel().take(k)
    if len(cols) == grid.cols:
        index = k
    else:
        wide = np.zeros((len(rows), grid.cols), dtype=bool)
        wide[:, c0:c1] = ok
        index = np.flatnonzero(wide)
    if need_range and index.size:
        test = np.flatnonzero(may_hide.ravel()[k])
        hidden = test[depth.hides(c[test], r[test], range_m.ravel()[k[test]])]
        if hidden.size:
            seen = np.ones(index.size, dtype=bool)
            seen[hidden] = False
            index, c, r = index[seen], c[seen], r[seen]
    return index, c, r


def _pinhole(mapper):
    """The rigorous ``PhotoModel`` whose pinhole and lens are ``mapper``'s
    ``project`` (``mapping.RigorousMapper``), else None (the paper's model)."""
    model = getattr(mapper, "model", None)
    return model if isinstance(model, projection.PhotoModel) else None


# Cells mapped at once by ``_projective``: its two dozen arrays stay in the
# CPU's cache (see ``SAMPLE_CHUNK``).
PROJECTIVE_CHUNK = 65536
# ``_projective`` works in single precision (pixels to 1/1000 px, half the
# memory traffic of double); a cell this close to the image's edge is
# mapped again exactly to tell whether it is on the image.
EDGE_PX = 0.01


def _projective(mapper, model, surface, grid, rows, cols, node_r, node_c, depth):
    """``_sources`` through a pinhole: each cell's camera-frame coordinates
    interpolated bilinearly from the nodes, then divided and put through
    the lens cell by cell.  Between nodes the ground is bilinear in the
    cell's column and row (a plane, or one quad of the DEM: ``_nodes``
    puts nodes on both sides of every quad edge), and so is its
    camera-frame position (the ground point less the camera centre, turned
    by a fixed rotation): the interpolation reproduces it, to rounding,
    wherever the mapping bends after the division and the lens.  In single
    precision each cell's pixel is the exact mapping's to about 1/1000 px.
    The validity is the exact one: ground under the cell (a finite height),
    in front of the camera within the lens model, on the image (cells
    within ``EDGE_PX`` of its edge mapped exactly) and (``depth``) not
    hidden.  Each chunk of rows maps only the columns between the first
    and the last cell of nodes that may reach the image (``_node_reach``)."""
    intr = model.intrinsics
    r_cam = model.R_enu_from_cam
    centre = model.position
    x_nodes = grid.x0 + (node_c + 0.5) * grid.gsd_m - centre[0]
    y_nodes = grid.y0 - (node_r + 0.5) * grid.gsd_m - centre[1]
    z_nodes = surface.height(*np.meshgrid(x_nodes + centre[0], y_nodes + centre[1]))
    z_nodes = z_nodes - centre[2]
    # cam = R_enu_from_camᵀ (X − C): component k = Σ_i (X − C)_i R[i, k].
    j_lo, j_hi, t_c = _between(node_c, cols)
    i_lo, i_hi, t_r = _between(node_r, rows)
    along = []  # per component, the node rows interpolated to every column
    at_nodes = []
    for k in range(3):
        v = x_nodes[None, :] * r_cam[0, k] + y_nodes[:, None] * r_cam[1, k]
        v = v + z_nodes * r_cam[2, k]
        at_nodes.append(v)
        lo = v[:, j_lo]
        along.append((lo + (v[:, j_hi] - lo) * t_c).astype(np.float32))
    first, last = _node_reach(intr, *at_nodes)
    interval = np.minimum(i_lo, len(node_r) - 2)  # each row's interval between node rows
    width, height = intr.width, intr.height
    per_chunk = max(PROJECTIVE_CHUNK // len(cols), 1)
    indices, col_parts, row_parts = [], [], []
    wide = np.zeros((min(per_chunk, len(rows)), grid.cols), dtype=bool)
    for a in range(0, len(rows), per_chunk):
        b = min(a + per_chunk, len(rows))
        j0 = first[interval[a]:interval[b - 1] + 1].min()
        j1 = last[interval[a]:interval[b - 1] + 1].max()
        if j1 < j0:
            continue
        c0, c1 = int(node_c[j0]), int(node_c[j1 + 1]) + 1
        n_cols = c1 - c0
        span = slice(c0 - int(cols[0]), c1 - int(cols[0]))
        t = t_r[a:b, None].astype(np.float32)
        cam = []
        for k in range(3):
            lo = along[k][i_lo[a:b], span]
            v = along[k][i_hi[a:b], span]
            v -= lo
            v *= t
            v += lo
            cam.append(v)
        # Off the lens's range (beside the camera) single precision may
        # overflow: those cells end off the image, invalid.
        with np.errstate(invalid="ignore", over="ignore"):
            col, row, ok = camera.components_to_pixel(intr, *cam)
            ok &= col >= -EDGE_PX
            ok &= col <= width + EDGE_PX
            ok &= row >= -EDGE_PX
            ok &= row <= height + EDGE_PX
        k = np.flatnonzero(ok)
        if not k.size:
            continue
        col, row = col.ravel().take(k), row.ravel().take(k)
        # Flat indices in the block of rows: ``ok`` placed in its full width.
        part = wide[:b - a]
        part[:] = False  # the last chunk's reach may have been wider
        part[:, c0:c0 + n_cols] = ok
        index = np.flatnonzero(part)
        index += (rows[a] - rows[0]) * grid.cols
        keep = _exact_at_the_edge(mapper, surface, grid, rows[a], c0, n_cols, k, col, row)
        if depth is not None:
            range_m = np.sqrt(sum(v.ravel().take(k) ** 2 for v in cam))
            seen = ~depth.hides(col, row, range_m)
            keep = seen if keep is None else keep & seen
        if keep is not None:
            index, col, row = index[keep], col[keep], row[keep]
        indices.append(index)
        col_parts.append(col)
        row_parts.append(row)
    if not indices:
        return np.zeros(0, dtype=np.intp), np.zeros(0), np.zeros(0)
    return np.concatenate(indices), np.concatenate(col_parts), np.concatenate(row_parts)


def _node_reach(intr, x_cam, y_cam, z_cam):
    """Per interval between two node rows, the first and the last interval
    between node columns (``first`` > ``last``: none) whose cells may reach
    the image, from the nodes' camera-frame points (node rows × node
    columns).  A cell's point is a convex combination of its four nodes'
    (the interpolation of ``_projective``; a cell on the edge between two
    nodes, of those two), so its ray lies within theirs: when the four are
    in front of the camera and beyond one side of the box that holds every
    ray meeting the image (``camera.undistorted_bounds``), no cell between
    them reaches the image.  A node without ground (NaN) gives NaN to every
    cell it weighs on: it may stand in for any side."""
    x_lo, x_hi, y_lo, y_hi = intr.undistorted_bounds
    with np.errstate(invalid="ignore", divide="ignore"):
        front = z_cam > 0.0
        no_ground = ~np.isfinite(z_cam)
        x = x_cam / np.where(front, z_cam, 1.0)
        y = y_cam / np.where(front, z_cam, 1.0)
        off = np.zeros((z_cam.shape[0] - 1, z_cam.shape[1] - 1), dtype=bool)
        for beyond in (x < x_lo, x > x_hi, y < y_lo, y > y_hi):
            beyond &= front
            beyond |= no_ground
            off |= beyond[:-1, :-1] & beyond[:-1, 1:] & beyond[1:, :-1] & beyond[1:, 1:]
    maybe = ~off
    n = maybe.shape[1]
    some = maybe.any(axis=1)
    first = np.where(some, np.argmax(maybe, axis=1), n)
    last = np.where(some, n - 1 - np.argmax(maybe[:, ::-1], axis=1), -1)
    return first, last


def _exact_at_the_edge(mapper, surface, grid, row0, col0, n_cols, k, col, row):
    """Cells ``k`` (flat in a chunk of ``n_cols`` columns from grid cell
    (row0, col0)) at pixels (col, row) in single precision: those within
    ``EDGE_PX`` of the image's edge mapped exactly (``col`` and ``row``
    updated); which stay on the image (None: all)."""
    width, height = mapper.image_size
    edge = np.minimum(col, row)
    np.minimum(edge, width - col, out=edge)
    np.minimum(edge, height - row, out=edge)
    doubt = np.flatnonzero(edge < EDGE_PX)
    if not doubt.size:
        return None
    r, c = np.divmod(k[doubt], n_cols)
    e_col, e_row, e_ok, _ = _exact(mapper, surface, grid, r + row0, c + col0)
    col[doubt], row[doubt] = e_col, e_row
    keep = np.ones(k.size, dtype=bool)
    keep[doubt] = e_ok & _on_image(e_col, e_row, width, height)
    return keep


def _between(nodes, cells):
    """For consecutive ``cells`` among sorted ``nodes`` (the first and the
    last cell are nodes): the nodes below and above each cell and its
    fraction of the way.  A cell on a node has that node for both (fraction
    0), so a missing value at the next node (no DEM data there) never
    reaches it."""
    lo = np.searchsorted(nodes, cells, side="right") - 1
    on_node = nodes[lo] == cells
    hi = np.where(on_node, lo, lo + 1)  # off a node, a node follows: the last cell is one
    t = (cells - nodes[lo]) / np.where(on_node, 1, nodes[hi] - nodes[lo])
    return lo, hi, t


def _on_image(col, row, width, height):
    with np.errstate(invalid="ignore"):
        return (col >= 0) & (col <= width) & (row >= 0) & (row <= height)


def _reach(grid, row_start, row_end, footprint_xy):
    """Columns [c0, c1) the footprint reaches in the rows (plus a cell)."""
    if footprint_xy is None:
        return 0, grid.cols
    y_hi = grid.y0 - row_start * grid.gsd_m
    y_lo = grid.y0 - row_end * grid.gsd_m
    reach = polygon_x_range(footprint_xy, y_lo, y_hi)
    if reach is None:
        return 0, 0
    c0 = max(int(math.floor((reach[0] - grid.x0) / grid.gsd_m)) - 1, 0)
    c1 = min(int(math.ceil((reach[1] - grid.x0) / grid.gsd_m)) + 1, grid.cols)
    return c0, c1


def _nodes(cells, step, quad=None):
    """Node indices among consecutive ``cells``: the first and the last, every
    ``step`` between, and where ``quad`` (per cell) changes the cells on
    both sides."""
    if quad is None:
        starts = cells[:1]
    else:
        starts = cells[np.r_[True, quad[1:] != quad[:-1]]]
    ends = np.r_[starts[1:] - 1, cells[-1]]
    parts = [np.arange(a, b + 1, max(step, 1)) for a, b in zip(starts, ends)]
    return np.unique(np.concatenate(parts + [ends]))


def _exact(mapper, surface, grid, r, c):
    """The exact mapping of cells (index arrays): (col, row, ok, range_m),
    flat; ok: ground on the surface and in front of the camera."""
    x = grid.x0 + (np.ravel(c) + 0.5) * grid.gsd_m
    y = grid.y0 - (np.ravel(r) + 0.5) * grid.gsd_m
    z = surface.height(x, y)
    points = np.column_stack([x, y, z])
    col, row, in_front = mapper.project(points)
    ok = in_front & np.isfinite(z)
    range_m = np.sqrt(((points - mapper.position) ** 2).sum(axis=1))
    return col, row, ok, range_m


def _interpolated(mapper, surface, grid, rows, cols, node_r, node_c, width, height,
                  depth=None):
    """(col, row, ok, range_m, may_hide) of the cells rows × cols, (rows,
    cols) arrays: bilinear from the nodes in blocks that pass the checks of
    NODE_STEP_CELLS; a block that fails is split in four, each checked the
    same way; the cells of a quarter that fails too are mapped exactly.
    With a ``depth`` map, ``may_hide`` is False in the interpolated blocks
    it shows cannot be hidden (range_m None without it)."""
    need_range = depth is not None
    mid_r = (node_r[:-1] + node_r[1:]) // 2
    mid_c = (node_c[:-1] + node_c[1:]) // 2

    def exact_on(r, c):
        rr, cc = np.meshgrid(r, c, indexing="ij")
        return np.stack([a.reshape(rr.shape) for a in _exact(mapper, surface, grid, rr, cc)])

    nodes = exact_on(node_r, node_c)             # (4, R, C): col, row, ok, range
    top = exact_on(node_r, mid_c)                # (4, R, C − 1)
    left = exact_on(mid_r, node_c)               # (4, R − 1, C)
    centre = exact_on(mid_r, mid_c)              # (4, R − 1, C − 1)
    # Each block's 3 × 3 samples: corners, edge midpoints, centre.
    samples = np.stack([
        np.stack([nodes[:, :-1, :-1], top[:, :-1], nodes[:, :-1, 1:]], axis=-1),
        np.stack([left[:, :, :-1], centre, left[:, :, 1:]], axis=-1),
        np.stack([nodes[:, 1:, :-1], top[:, 1:], nodes[:, 1:, 1:]], axis=-1)], axis=-2)
    kind = _kinds(samples, _fraction(mid_c, node_c[:-1], node_c[1:])[None, :],
                  _fraction(mid_r, node_r[:-1], node_r[1:])[:, None], width, height, surface,
                  grid, (node_r[:-1, None], node_r[1:, None], node_c[None, :-1], node_c[None, 1:]))
    values = [_bilinear_blocks(nodes[k], rows, cols, node_r, node_c)
              for k in ((0, 1, 3) if need_range else (0, 1))]
    block_r = np.clip(np.searchsorted(node_r, rows, side="right") - 1, 0, len(node_r) - 2)
    block_c = np.clip(np.searchsorted(node_c, cols, side="right") - 1, 0, len(node_c) - 2)
    # C order: cells are then written through flat views (``_refine``).
    cell_kind = np.ascontiguousarray(kind[block_r][:, block_c])
    ok_cells = cell_kind == GOOD
    may_hide = None
    if need_range:
        # Blocks not interpolated have NaN samples: 0 there, their verdict unused.
        near = np.nan_to_num(samples[3].reshape(kind.shape + (9,)))
        box = [np.nan_to_num(samples[k][..., ::2, ::2].reshape(kind.shape + (4,)))
               for k in (0, 1)]
        margin = SOURCE_TOLERANCE_PX
        safe = (kind == GOOD) & depth.cannot_hide(
            box[0].min(axis=-1) - margin, box[0].max(axis=-1) + margin,
            box[1].min(axis=-1) - margin, box[1].max(axis=-1) + margin,
            near.min(axis=-1) - RANGE_MARGIN_M, near.max(axis=-1) + RANGE_MARGIN_M)
        may_hide = np.ascontiguousarray(~safe[block_r][:, block_c])
    i, j = np.nonzero(cell_kind == EXACT)
    if i.size:
        _refine(mapper, surface, grid, rows, cols, node_r, node_c, block_r[i], block_c[j], i, j,
                values, ok_cells, width, height)
    return values[0], values[1], ok_cells, values[2] if need_range else None, may_hide


def _fraction(x, lo, hi):
    """(x − lo) / (hi − lo), 0 where hi = lo."""
    span = hi - lo
    return (x - lo) / np.where(span > 0, span, 1)


def _kinds(samples, tc, tr, width, height, surface, grid, bounds):
    """GOOD, OUT or EXACT per block from its 3 × 3 samples (4, …, 3, 3) of
    (col, row, ok, range): the middle sample of each axis at fraction
    ``tc`` (``tr``) of the block; ``bounds`` (r0, r1, c0, c1) its cells."""
    ok = samples[2].astype(bool)
    good = ok.all(axis=(-2, -1))
    on_image = np.ones(good.shape, dtype=bool)
    off_image = np.zeros(good.shape, dtype=bool)
    with np.errstate(invalid="ignore"):
        for k, limit in ((0, width), (1, height)):
            v = samples[k]
            c00, c02, c20, c22 = v[..., 0, 0], v[..., 0, 2], v[..., 2, 0], v[..., 2, 2]
            upper = c00 + (c02 - c00) * tc
            lower = c20 + (c22 - c20) * tc
            err = np.abs(upper - v[..., 0, 1])
            err = np.maximum(err, np.abs(lower - v[..., 2, 1]))
            err = np.maximum(err, np.abs(c00 + (c20 - c00) * tr - v[..., 1, 0]))
            err = np.maximum(err, np.abs(c02 + (c22 - c02) * tr - v[..., 1, 2]))
            err = np.maximum(err, np.abs(upper + (lower - upper) * tr - v[..., 1, 1]))
            good &= err <= CHECK_PX
            # Interpolated positions lie within the corners' range (± the
            # tolerance): corners a margin inside the image keep every cell
            # on it, corners a margin beyond one edge every cell off it.
            corners = np.stack([c00, c02, c20, c22])
            low, high = corners.min(axis=0), corners.max(axis=0)
            on_image &= (low >= BORDER_MARGIN_PX) & (high <= limit - BORDER_MARGIN_PX)
            off_image |= (high <= -BORDER_MARGIN_PX) | (low >= limit + BORDER_MARGIN_PX)
    out = good & off_image
    good &= on_image
    if isinstance(surface, terrain.Dem):
        r0, r1, c0, c1 = bounds
        everywhere, somewhere = surface.defined_in(
            grid.x0 + (c0 + 0.5) * grid.gsd_m, grid.y0 - (r1 + 0.5) * grid.gsd_m,
            grid.x0 + (c1 + 0.5) * grid.gsd_m, grid.y0 - (r0 + 0.5) * grid.gsd_m)
        out = (out & everywhere) | ~somewhere
        good &= everywhere
    return np.where(good, GOOD, np.where(out, OUT, EXACT)).astype(np.int8)


def _refine(mapper, surface, grid, rows, cols, node_r, node_c, cell_br, cell_bc, i, j, values,
            ok_cells, width, height):
    """The cells (i, j) of blocks that failed their checks (block indices
    ``cell_br``, ``cell_bc``): each block split in four on a 5 × 5 grid of
    exact samples, each quarter interpolated, left out or mapped exactly
    as ``_kinds`` says.  Writes into ``values`` and ``ok_cells``."""
    n_bc = len(node_c) - 1
    failed = np.zeros((len(node_r) - 1) * n_bc, dtype=bool)
    failed[cell_br * n_bc + cell_bc] = True
    keys = np.flatnonzero(failed)
    compact = np.zeros(failed.size, dtype=np.intp)
    compact[keys] = np.arange(keys.size)
    cell_block = compact[cell_br * n_bc + cell_bc]
    br, bc = np.divmod(keys, n_bc)
    r5 = _five(node_r[br], node_r[br + 1])           # (B, 5) sample rows of each block
    c5 = _five(node_c[bc], node_c[bc + 1])
    rr = np.broadcast_to(r5[:, :, None], (len(keys), 5, 5))
    cc = np.broadcast_to(c5[:, None, :], (len(keys), 5, 5))
    grid5 = np.stack([a.reshape(rr.shape) for a in _exact(mapper, surface, grid, rr, cc)])
    quarters = np.stack([np.stack([grid5[:, :, 2 * a:2 * a + 3, 2 * b:2 * b + 3]
                                   for b in (0, 1)], axis=2) for a in (0, 1)], axis=2)
    # quarters: (4, B, 2, 2, 3, 3); their bounds and mid fractions (B, 2, 2).
    qr = np.stack([r5[:, 0:3], r5[:, 2:5]], axis=1)  # (B, 2, 3)
    qc = np.stack([c5[:, 0:3], c5[:, 2:5]], axis=1)
    tr = _fraction(qr[:, :, 1], qr[:, :, 0], qr[:, :, 2])[:, :, None]
    tc = _fraction(qc[:, :, 1], qc[:, :, 0], qc[:, :, 2])[:, None, :]
    bounds = (qr[:, :, 0][:, :, None], qr[:, :, 2][:, :, None],
              qc[:, :, 0][:, None, :], qc[:, :, 2][:, None, :])
    kind = _kinds(quarters, tc, tr, width, height, surface, grid, bounds).ravel()
    # Per quarter (block, lower?, right?) flat: its first row and column and spans.
    r_lo = np.repeat(qr[:, :, 0], 2, axis=1).ravel()
    r_span = np.maximum(np.repeat(qr[:, :, 2] - qr[:, :, 0], 2, axis=1).ravel(), 1)
    c_lo = np.tile(qc[:, :, 0], 2).ravel()
    c_span = np.maximum(np.tile(qc[:, :, 2] - qc[:, :, 0], 2).ravel(), 1)
    r, c = rows[i], cols[j]
    which = cell_block * 4
    which += 2 * (r >= r5[:, 2][cell_block])          # lower half
    which += c >= c5[:, 2][cell_block]                # right half
    cell_kind = kind[which]
    flat = i * len(cols)
    flat += j
    good = np.nonzero(cell_kind == GOOD)[0]
    if good.size:
        w = which[good]
        u = (r[good] - r_lo[w]) / r_span[w]
        t = (c[good] - c_lo[w]) / c_span[w]
        cells = flat[good]
        for target, k in zip(values, (0, 1, 3)):  # zip: range only when wanted
            q = quarters[k].reshape(-1, 9)  # per quarter its 3 × 3 samples
            upper = q[:, 0][w]
            upper += (q[:, 2][w] - upper) * t
            lower = q[:, 6][w]
            lower += (q[:, 8][w] - lower) * t
            lower -= upper
            lower *= u
            upper += lower
            target.ravel()[cells] = upper
        ok_cells.ravel()[cells] = True
    exact = np.nonzero(cell_kind == EXACT)[0]
    if exact.size:
        col, row, ok, range_m = _exact(mapper, surface, grid, r[exact], c[exact])
        cells = flat[exact]
        for target, value in zip(values, (col, row, range_m)):
            target.ravel()[cells] = value
        ok_cells.ravel()[cells] = ok & _on_image(col, row, width, height)


def _five(lo, hi):
    """Five sample indices from lo to hi: the ends, the middle, the quarters."""
    mid = (lo + hi) // 2
    return np.stack([lo, (lo + mid) // 2, mid, (mid + hi) // 2, hi], axis=1)


def _bilinear_blocks(v, rows, cols, node_r, node_c):
    """Node values v (R, C) interpolated to every cell rows × cols:
    along each row of nodes first, then between the rows (bilinear,
    separable).  Single precision: pixel positions to 1/2000 px, ranges to
    0.1 mm, with half the memory traffic."""
    j = np.clip(np.searchsorted(node_c, cols, side="right") - 1, 0, len(node_c) - 2)
    tc = (cols - node_c[j]) / (node_c[j + 1] - node_c[j])
    along = (v[:, j] + (v[:, j + 1] - v[:, j]) * tc).astype(np.float32)    # (R, cols)
    i = np.clip(np.searchsorted(node_r, rows, side="right") - 1, 0, len(node_r) - 2)
    tr = ((rows - node_r[i]) / (node_r[i + 1] - node_r[i])).astype(np.float32)[:, None]
    upper = along[i]
    out = along[i + 1] - upper
    out *= tr
    out += upper
    return out


# The packed image is stored in tiles of TILE × TILE pixels, each with the
# next row and column of pixels (TILE + 1 square), so a pixel's 2 × 2
# bilinear neighbourhood lies in its tile and nearby cells read nearby
# memory: a grid's row of cells crosses the photo's rows at an angle, and
# in row-major order each of its samples would touch another row of the
# photo (a cache miss each).
TILE = 32


@dataclass(frozen=True)
class PackedBands:
    """Up to three bands of an image for ``sample``: per pixel one uint64,
    band b of the group in bits [21·b, 21·b + 8), in tiles (``TILE``);
    ``height`` × ``width`` the image's pixels."""

    tiles: np.ndarray  # flat: tile (i // TILE, j // TILE), then its (TILE + 1)² pixels
    count: int
    height: int
    width: int

    @property
    def tiles_across(self) -> int:
        return -(-self.width // TILE)


def packed(image: np.ndarray):
    """An image (bands, H, W) uint8 as a list of ``PackedBands``, one per
    three bands: the form ``sample`` reads."""
    _, height, width = image.shape
    down, across = -(-height // TILE), -(-width // TILE)
    side = TILE + 1
    groups = []
    for first in range(0, image.shape[0], 3):
        group = image[first:first + 3]
        tiles = np.empty((down, across, side, side), dtype=np.uint64)
        # A row of tiles at a time, in the cache: its pixels' lanes packed
        # into a strip with a margin of zeros, then copied out as
        # overlapping tiles.
        strip = np.zeros((side, across * TILE + 1), dtype=np.uint64)
        lane = np.empty((side, width), dtype=np.uint64)
        rs, cs = strip.strides
        view = np.lib.stride_tricks.as_strided(strip, (across, side, side), (TILE * cs, rs, cs),
                                               writeable=False)
        for r in range(down):
            r0 = r * TILE
            n = min(side, height - r0)
            if n < side:
                strip[n:] = 0
            target = strip[:n, :width]
            target[...] = group[0, r0:r0 + n]
            for b in range(1, group.shape[0]):
                np.left_shift(group[b, r0:r0 + n], np.uint64(LANE_BITS * b), out=lane[:n],
                              dtype=np.uint64, casting="unsafe")
                target |= lane[:n]
            tiles[r] = view
        groups.append(PackedBands(tiles.ravel(), group.shape[0], height, width))
    return groups


def _lanes(pixels: PackedBands, col, row):
    """The bilinear sums of ``sample``, rounded: per position a uint64 whose
    lane b (``LANE_BITS``) holds band b's value · 64 · 64."""
    one = 1 << FRACTION_BITS
    j0, tj = _fixed(col, pixels.width)
    i0, ti = _fixed(row, pixels.height)
    side = TILE + 1
    shift = TILE.bit_length() - 1
    # Flat index of (i0, j0) in the tiles: tile (i0 >> shift, j0 >> shift),
    # then (i0 mod TILE, j0 mod TILE) in it, as i0·side + j0 plus a jump per
    # tile passed down and across.
    k = i0 * side
    k += j0
    i0 >>= shift
    i0 *= pixels.tiles_across * side * side - TILE * side
    k += i0
    j0 >>= shift
    j0 *= side * side - TILE
    k += j0
    step_c = 1 if pixels.width > 1 else 0
    step_r = side if pixels.height > 1 else 0
    flat = pixels.tiles
    sj = np.uint64(one) - tj
    top = flat.take(k) * sj
    top += flat.take(k + step_c) * tj
    k += step_r
    bottom = flat.take(k) * sj
    bottom += flat.take(k + step_c) * tj
    top *= np.uint64(one) - ti
    bottom *= ti
    top += bottom
    # Round each lane (+ half of 64 · 64; no lane overflows into the next).
    half = one * one // 2
    top += np.uint64(sum(half << (LANE_BITS * b) for b in range(pixels.count)))
    return top


def _lane_shift(band: int):
    """The shift that brings band ``band``'s byte of ``_lanes`` down: the
    byte cast then drops the rest."""
    return np.uint64(LANE_BITS * band + 2 * FRACTION_BITS)


def sample(pixels: PackedBands, col, row):
    """Bilinear samples (bands, N) uint8 of a ``packed`` image at pixel
    coordinates of that image (flat arrays, on the image: 0 ≤ col ≤ W, 0 ≤
    row ≤ H), positions rounded to 1/64 px and values to the nearest
    integer; half a pixel at the border is the edge pixel's value."""
    top = _lanes(pixels, col, row)
    out = np.empty((pixels.count, top.size), dtype=np.uint8)
    for b in range(pixels.count):
        out[b] = top >> _lane_shift(b)
    return out


def _fixed(position, n):
    """Pixel positions (origin at the image's edge) → index (int64) of the
    sample centre below, and the fixed-point fraction to the next (0 … 64,
    uint64); clamped to the edge samples."""
    one = 1 << FRACTION_BITS
    f = np.multiply(position, np.float32(one), dtype=np.float32)  # to 1/500 of a 64th
    f -= np.float32(one // 2)
    np.maximum(f, np.float32(0.0), out=f)  # two ufuncs: np.clip is several times slower
    np.minimum(f, np.float32((n - 1.0) * one), out=f)
    q = np.rint(f, out=f).astype(np.int64)
    low = q >> FRACTION_BITS
    np.minimum(low, max(n - 2, 0), out=low)
    q -= low << FRACTION_BITS
    return low, q.view(np.uint64)


def valid_sources(mapper, surface, grid: Grid, row_start: int, row_end: int,
                  footprint_xy=None, depth=None):
    """Where the valid cells of grid rows [row_start, row_end) come from in
    the photo (``source_pixels``, the valid cells only): (flat index in the
    block of rows, col, row)."""
    return _sources(mapper, surface, grid, row_start, row_end, footprint_xy, depth,
                    NODE_STEP_CELLS)


def georeferenced_cells(sources, pixels, bands: int, image_size, rows: int, cols: int):
    """One block of grid rows of the georeferenced photo from its
    ``valid_sources``: (bands + 1, rows, cols) uint8, the photo's bands
    sampled bilinearly and an alpha band, 255 where valid, 0 elsewhere
    (bands 0 too).  ``pixels``: the decoded image ``packed`` (with
    ``bands`` bands), which may be a reduced copy of the photo (its
    mapper's ``image_size``, (width, height)): it is sampled at the scaled
    position."""
    index, col, row = sources
    cells = np.zeros((bands + 1, rows, cols), dtype=np.uint8)
    if index.size:
        width, height = image_size
        shape = (pixels[0].height, pixels[0].width)
        if shape != (height, width):
            col = col * (shape[1] / width)
            row = row * (shape[0] / height)
        flat = cells.reshape(bands + 1, -1)
        for start in range(0, index.size, SAMPLE_CHUNK):
            part = slice(start, start + SAMPLE_CHUNK)
            at = index[part]
            first = 0
            for group in pixels:
                top = _lanes(group, col[part], row[part])
                for b in range(group.count):  # 1-D scatters: a 2-D one is many times slower
                    flat[first + b][at] = top >> _lane_shift(b)
                first += group.count
        flat[bands][index] = 255
    return cells
