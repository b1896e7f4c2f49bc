"""The ground: a horizontal plane or a DEM, and rays cast onto it.

Coordinates are those of the photos' UTM grid: x east, y north, z up, metres.
A DEM is a north-up grid of heights given by its top-left corner and cell
size, heights at cell centres, NaN where there is no data; between centres it
is bilinear.  Ray casting is vectorised over many rays; a ray that misses —
above the horizon, beyond the maximum range, out of the DEM, through a no-data
cell, or from a camera below the ground — is flagged, never given a wrong
point.
"""

from dataclasses import dataclass
from functools import cached_property

import numpy as np

DEFAULT_MAX_RANGE_M = 5000.0
HEIGHT_MARGIN_M = 1e-3  # rays are marched from this above the DEM's top to this below its bottom
# Block sizes (cells) of the terrain's local height bounds a ray far above
# the ground skips ahead by (Dem.clearance_bound): a coarse one for long
# skips over open ground, a fine one to come close to it.
CLEARANCE_BLOCKS = (2, 16)


@dataclass(frozen=True)
class Plane:
    """The horizontal plane ``z = z_m``."""

    z_m: float

    def height(self, x, y):
        return np.full(np.broadcast(np.asarray(x), np.asarray(y)).shape, float(self.z_m))


@dataclass(frozen=True)
class VerticalPlane:
    """The vertical plane ``x = value_m`` (axis 0) or ``y = value_m`` (axis 1):
    the paper's formulas (7) and (8) know X or Y instead of Z."""

    axis: int
    value_m: float


@dataclass(frozen=True, eq=False)
class Dem:
    """Heights on a north-up grid.

    ``heights[r, c]`` is the height at the centre of the cell whose top-left
    corner is ``(x0 + c·dx, y0 − r·dy)``; no-data cells are NaN.
    """

    heights: np.ndarray
    x0: float
    y0: float
    dx: float
    dy: float

    @cached_property
    def z_min(self) -> float:
        return float(np.nanmin(self.heights))

    @cached_property
    def z_max(self) -> float:
        return float(np.nanmax(self.heights))

    @cached_property
    def max_slope(self) -> float:
        """An upper bound of the bilinear surface's gradient (rise per run):
        the steepest neighbour difference in each axis, combined."""
        with np.errstate(invalid="ignore"):
            sx = np.nanmax(np.abs(np.diff(self.heights, axis=1)), initial=0.0) / self.dx
            sy = np.nanmax(np.abs(np.diff(self.heights, axis=0)), initial=0.0) / self.dy
        return float(np.hypot(sx, sy))

    @cached_property
    def _incomplete_quads(self):
        """Summed-area table of the quads (between four cell centres) with a
        no-data corner: entry [r, c] counts those above and left of it."""
        finite = np.isfinite(self.heights)
        bad = ~(finite[:-1, :-1] & finite[:-1, 1:] & finite[1:, :-1] & finite[1:, 1:])
        table = np.zeros((bad.shape[0] + 1, bad.shape[1] + 1), dtype=np.int64)
        table[1:, 1:] = bad.cumsum(axis=0).cumsum(axis=1)
        return table

    def clearance_bound(self, block_cells: int) -> np.ndarray:
        """The highest the terrain gets near each block of ``block_cells`` ×
        ``block_cells`` cells: per block (rows, cols of blocks), the highest
        height of the nodes its own and its eight neighbours' points are
        interpolated from (+inf where one is no-data).  Any point less than
        ``block_cells`` cells (each axis) from a point of the block is no
        higher — what lets a ray far above it skip ahead
        (``_intersect_dem``)."""
        return self._clearance_bounds[block_cells]

    @cached_property
    def _clearance_bounds(self) -> dict:
        rows, cols = self.heights.shape
        bounds = {}
        for b in CLEARANCE_BLOCKS:
            nbr, nbc = -(-max(rows - 1, 1) // b), -(-max(cols - 1, 1) // b)
            # Block (i, j) interpolates from nodes [i·b, i·b + b] × [j·b, j·b + b].
            padded = np.full((nbr * b + 1, nbc * b + 1), -np.inf)
            padded[:rows, :cols] = np.where(np.isfinite(self.heights), self.heights, np.inf)
            top = np.full((nbr, nbc), -np.inf)
            for di in range(b + 1):
                for dj in range(b + 1):
                    np.maximum(top, padded[di:di + nbr * b:b, dj:dj + nbc * b:b], out=top)
            # The eight neighbours (beyond the grid: nothing, the ray stops there).
            near = np.pad(top, 1, constant_values=-np.inf)
            out = top.copy()
            for di in (0, 1, 2):
                for dj in (0, 1, 2):
                    np.maximum(out, near[di:di + nbr, dj:dj + nbc], out=out)
            bounds[b] = out
        return bounds

    def defined_in(self, x_lo, y_lo, x_hi, y_hi):
        """For boxes x_lo ≤ x ≤ x_hi, y_lo ≤ y ≤ y_hi (arrays broadcast
        together): (everywhere, somewhere) — True where ``height`` is
        defined (not NaN) everywhere in the box (inside the cell centres'
        extent and no quad it touches next to no-data), and False where it
        is defined nowhere in it (every quad it touches next to no-data)."""
        rows, cols = self.heights.shape
        if rows < 2 or cols < 2:
            shape = np.broadcast(x_lo, y_lo, x_hi, y_hi).shape
            return np.zeros(shape, dtype=bool), np.ones(shape, dtype=bool)
        fc_lo = (np.asarray(x_lo, dtype=float) - self.x0) / self.dx - 0.5
        fc_hi = (np.asarray(x_hi, dtype=float) - self.x0) / self.dx - 0.5
        fr_lo = (self.y0 - np.asarray(y_hi, dtype=float)) / self.dy - 0.5
        fr_hi = (self.y0 - np.asarray(y_lo, dtype=float)) / self.dy - 0.5
        inside = (fc_lo >= 0.0) & (fc_hi <= cols - 1) & (fr_lo >= 0.0) & (fr_hi <= rows - 1)
        # The quads ``height`` uses: index floor(f), the last one for f = n − 1.
        c0 = np.clip(np.floor(fc_lo), 0, cols - 2).astype(np.intp)
        c1 = np.clip(np.floor(fc_hi), 0, cols - 2).astype(np.intp) + 1
        r0 = np.clip(np.floor(fr_lo), 0, rows - 2).astype(np.intp)
        r1 = np.clip(np.floor(fr_hi), 0, rows - 2).astype(np.intp) + 1
        t = self._incomplete_quads
        count = t[r1, c1] - t[r0, c1] - t[r1, c0] + t[r0, c0]
        return inside & (count == 0), count < (r1 - r0) * (c1 - c0)

    @property
    def extent(self):
        """(xmin, ymin, xmax, ymax) of the cell centres, where heights are defined."""
        rows, cols = self.heights.shape
        return (self.x0 + 0.5 * self.dx, self.y0 - (rows - 0.5) * self.dy,
                self.x0 + (cols - 0.5) * self.dx, self.y0 - 0.5 * self.dy)

    def height(self, x, y):
        """Bilinear height at (x, y); NaN outside the grid or next to no-data."""
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        rows, cols = self.heights.shape
        fc = (x - self.x0) / self.dx - 0.5
        fr = (self.y0 - y) / self.dy - 0.5
        inside = (fc >= 0.0) & (fc <= cols - 1) & (fr >= 0.0) & (fr <= rows - 1)
        every = inside.all()
        if not every:
            fc = np.where(inside, fc, 0.0)
            fr = np.where(inside, fr, 0.0)
        c0 = np.minimum(fc.astype(np.intp), max(cols - 2, 0))
        r0 = np.minimum(fr.astype(np.intp), max(rows - 2, 0))
        tc = fc - c0
        tr = fr - r0
        # Flat indices of the four neighbours (1-D gathers are the fast ones).
        k00 = r0 * cols
        k00 += c0
        k01 = k00 + (1 if cols > 1 else 0)
        down = cols if rows > 1 else 0
        h = self.heights.ravel()
        top = h[k00] * (1.0 - tc) + h[k01] * tc
        bottom = h[k00 + down] * (1.0 - tc) + h[k01 + down] * tc
        z = top * (1.0 - tr) + bottom * tr
        return z if every else np.where(inside, z, np.nan)


def intersect(ground, origin, direction, max_range_m=DEFAULT_MAX_RANGE_M):
    """Cast rays onto the ground.

    ``origin`` (3,) or (N, 3) and ``direction`` (N, 3) unit vectors in the
    grid frame.  Returns ``(points (N, 3), ok (N,), range_m (N,))``; where
    ``ok`` is False the point and range are NaN.
    """
    direction = np.atleast_2d(np.asarray(direction, dtype=float))
    origin = np.broadcast_to(np.asarray(origin, dtype=float), direction.shape)
    # A pixel without a ray (beyond the lens model) comes as a NaN direction:
    # no point, and no NaN inside the marching.
    defined = np.isfinite(direction).all(axis=1)
    if not defined.all():
        direction = np.where(defined[:, None], direction, (0.0, 0.0, -1.0))
    if isinstance(ground, Plane):
        t, ok = _intersect_plane(ground.z_m, origin, direction, max_range_m)
    elif isinstance(ground, VerticalPlane):
        t, ok = _intersect_vertical(ground, origin, direction, max_range_m)
    else:
        t, ok = _intersect_dem(ground, origin, direction, max_range_m)
    ok &= defined
    t = np.where(ok, t, np.nan)
    points = origin + t[:, None] * direction
    return points, ok, t


# How much nearer than a point the ground along its line of sight must be to
# hide it: max(absolute, relative · distance), for DEM cells and rounding.
SIGHT_TOLERANCE_M = 1.0
SIGHT_RELATIVE_TOLERANCE = 0.005


def line_of_sight(ground, origin, points, tolerance_m=SIGHT_TOLERANCE_M,
                  relative_tolerance=SIGHT_RELATIVE_TOLERANCE):
    """True where the straight line from ``origin`` (3,) to each point (N, 3)
    meets the ground no earlier than the point itself (within
    max(``tolerance_m``, ``relative_tolerance``·distance)): the point is not
    hidden behind terrain.  Only a DEM can hide anything; on a plane every
    point is in sight."""
    points = np.atleast_2d(np.asarray(points, dtype=float))
    if not isinstance(ground, Dem) or not len(points):
        return np.ones(len(points), dtype=bool)
    offset = points - np.asarray(origin, dtype=float)
    dist = np.linalg.norm(offset, axis=1)
    safe = np.where(dist > 0, dist, 1.0)
    tol = np.maximum(tolerance_m, relative_tolerance * dist)
    _, ok, t = intersect(ground, origin, offset / safe[:, None], float(dist.max()) + 1.0)
    return ~(ok & (t < dist - tol))


def _intersect_plane(z_m, origin, direction, max_range_m):
    dz = direction[:, 2]
    going_down = dz < -1e-12
    t = np.where(going_down, (z_m - origin[:, 2]) / np.where(going_down, dz, -1.0), np.nan)
    ok = going_down & (t >= 0.0) & (t <= max_range_m)
    return t, ok


def _intersect_vertical(plane, origin, direction, max_range_m):
    d = direction[:, plane.axis]
    moving = np.abs(d) > 1e-12
    t = np.where(moving, (plane.value_m - origin[:, plane.axis]) / np.where(moving, d, 1.0),
                 np.nan)
    ok = moving & (t >= 0.0) & (t <= max_range_m)
    return t, ok


def _intersect_dem(dem, origin, direction, max_range_m):
    """The first crossing of the ray below the terrain.

    Sphere tracing: where the ray is f metres above the terrain, the
    surface's slope bound S (``Dem.max_slope``) means nothing can be hit
    within f / (|d_z| + S·|d_xy|) along the ray, so that step is safe; steps
    are at least half a cell (what plain marching would take, so the worst
    case — cliffs, buildings — is no slower).  A ray above the terrain's
    local bound (``Dem.clearance_bound``: the highest ground within b cells
    each way) steps on as far as it stays above it and within those cells —
    on a surface model, whose buildings make S useless, that is what moves
    a ray across open ground.  Marching starts where the ray enters the
    DEM's height range; the crossing found is refined by false position
    (Illinois) on its bracket."""
    n = direction.shape[0]
    min_step = 0.5 * min(dem.dx, dem.dy)
    oz, dz = origin[:, 2], direction[:, 2]
    horizontal = np.hypot(direction[:, 0], direction[:, 1])
    speed = np.abs(dz) + dem.max_slope * horizontal  # how fast f can shrink per metre
    with np.errstate(divide="ignore", invalid="ignore"):
        # Marching starts a little above the highest terrain and ends a
        # little below the lowest, so a ray that meets ground at exactly
        # either height (a flat floor, a plateau) is seen crossing it, not
        # lost to rounding at the surface.
        t_top = np.where(dz < 0.0, (dem.z_max + HEIGHT_MARGIN_M - oz) / dz, 0.0)
        t_bottom = np.where(dz < 0.0, (dem.z_min - HEIGHT_MARGIN_M - oz) / dz, np.inf)
    t = np.clip(t_top, 0.0, None)
    t_end = np.minimum(np.minimum(t_bottom, max_range_m), _exit_distance(dem, origin, direction))
    f = _height_above(dem, origin, direction, t)
    t_hit = np.full(n, np.nan)
    ok = np.zeros(n, dtype=bool)
    # A camera under the terrain, or starting off the DEM, gets nothing.
    active = np.nonzero(np.isfinite(f) & (f >= 0.0) & (t <= t_end))[0]
    # The active rays' values, compacted as rays finish (one gather of
    # each 1-D array per step, not of (N, 3) rows).
    t_a, f_a = t[active], f[active]
    speed_a = np.maximum(speed[active], 1e-12)
    end_a = t_end[active]
    o_a = [origin[active, k] for k in range(3)]
    d_a = [direction[active, k] for k in range(3)]
    rows, cols = dem.heights.shape
    bounds = [(b, dem.clearance_bound(b)) for b in CLEARANCE_BLOCKS]
    cell = min(dem.dx, dem.dy)
    # How fast a ray crosses cells (the larger axis) and sinks, per metre.
    across_a = np.maximum(np.maximum(np.abs(d_a[0]), np.abs(d_a[1])), 1e-12)
    sink_a = np.maximum(-d_a[2], 1e-12)
    brackets = []  # (rays, t above, t below, f above, f below) where rays crossed
    while active.size:
        step = np.maximum(f_a / speed_a, min_step)
        x = o_a[0] + t_a * d_a[0]
        y = o_a[1] + t_a * d_a[1]
        z = o_a[2] + t_a * d_a[2]
        fc = np.clip((x - dem.x0) / dem.dx - 0.5, 0.0, cols - 1)
        fr = np.clip((dem.y0 - y) / dem.dy - 0.5, 0.0, rows - 1)
        for b, top in bounds:
            i = np.minimum((fr * (1.0 / b)).astype(np.intp), top.shape[0] - 1)
            j = np.minimum((fc * (1.0 / b)).astype(np.intp), top.shape[1] - 1)
            clear = z - top.ravel().take(i * top.shape[1] + j)
            # Within 0.999 b cells and above the bound: no ground to meet.
            skip = np.minimum(0.999 * b * cell / across_a, clear / sink_a)
            np.maximum(step, np.where(clear > 0.0, skip, 0.0), out=step)
        t_next = np.minimum(t_a + step, end_a)
        f_next = (o_a[2] + t_next * d_a[2]) - dem.height(o_a[0] + t_next * d_a[0],
                                                          o_a[1] + t_next * d_a[1])
        crossed = f_next <= 0.0
        if crossed.any():
            brackets.append((active[crossed], t_a[crossed], t_next[crossed], f_a[crossed],
                             f_next[crossed]))
        # No-data or off the DEM before any crossing, or the end reached: stop.
        going = ~crossed & np.isfinite(f_next) & (t_next < end_a)
        if not going.all():
            keep = np.nonzero(going)[0]
            active, t_next, f_next = active[keep], t_next[keep], f_next[keep]
            speed_a, end_a = speed_a[keep], end_a[keep]
            across_a, sink_a = across_a[keep], sink_a[keep]
            o_a = [a[keep] for a in o_a]
            d_a = [a[keep] for a in d_a]
        t_a, f_a = t_next, f_next
    if brackets:
        # All brackets refined at once: one pass of a few dozen array
        # operations over every crossing, not one per step of the march.
        rays, t_lo, t_hi, f_lo, f_hi = (np.concatenate(b) for b in zip(*brackets))
        t_hit[rays] = _false_position(dem, origin[rays], direction[rays], t_lo, t_hi, f_lo, f_hi)
        ok[rays] = True
    return t_hit, ok


def _false_position(dem, origin, direction, t_lo, t_hi, f_lo, f_hi, tol_m=1e-5,
                    max_iter=40):
    """Root of f = ``ray z − terrain z`` on brackets with f(t_lo) > 0 ≥
    f(t_hi), by the Illinois variant of false position (superlinear, never
    leaves the bracket).  Returns, per ray, the iterate with the smallest |f|.
    A ray stops once its bracket is within ``tol_m`` (or f vanishes) and
    leaves the arrays: its root does not depend on the other rays, and
    the last iterations run on the few slow ones only."""
    best_t = np.where(np.abs(f_lo) < np.abs(f_hi), t_lo, t_hi)
    best_f = np.minimum(np.abs(f_lo), np.abs(f_hi))
    rays = np.flatnonzero((t_hi - t_lo > tol_m) & (best_f > 1e-9))
    t_lo, t_hi = t_lo[rays], t_hi[rays]
    g_lo, g_hi = f_lo[rays], f_hi[rays]  # end values, Illinois-weighted
    o, d = origin[rays], direction[rays]
    b_t, b_f = best_t[rays], best_f[rays]
    last = np.zeros(rays.size, dtype=np.int8)  # which end moved last: 1 low, -1 high
    for _ in range(max_iter):
        if not rays.size:
            break
        denom = g_lo - g_hi  # > 0 on a bracket
        t_new = np.where(denom > 0, t_hi + g_hi * (t_hi - t_lo) / np.where(denom > 0, denom, 1.0),
                         0.5 * (t_lo + t_hi))
        t_new = np.clip(t_new, t_lo, t_hi)
        f_new = _height_above(dem, o, d, t_new)
        f_new = np.where(np.isfinite(f_new), f_new, 0.0)
        better = np.abs(f_new) < b_f
        b_t = np.where(better, t_new, b_t)
        b_f = np.where(better, np.abs(f_new), b_f)
        above = f_new > 0.0
        # Illinois: an end kept twice in a row has its weight halved.
        g_hi = np.where(above & (last == 1), 0.5 * g_hi, g_hi)
        g_lo = np.where(~above & (last == -1), 0.5 * g_lo, g_lo)
        t_lo = np.where(above, t_new, t_lo)
        g_lo = np.where(above, f_new, g_lo)
        t_hi = np.where(above, t_hi, t_new)
        g_hi = np.where(above, g_hi, f_new)
        last = np.where(above, 1, -1).astype(np.int8)
        going = (t_hi - t_lo > tol_m) & (b_f > 1e-9)
        if not going.all():
            done = ~going
            best_t[rays[done]] = b_t[done]
            rays, t_lo, t_hi, g_lo, g_hi = (a[going] for a in (rays, t_lo, t_hi, g_lo, g_hi))
            o, d, b_t, b_f, last = (a[going] for a in (o, d, b_t, b_f, last))
    best_t[rays] = b_t  # those still going after max_iter
    return best_t


def _height_above(dem, origin, direction, t):
    """Ray height above the terrain at parameter t (NaN off the DEM)."""
    p = origin + np.asarray(t)[..., None] * direction
    return p[..., 2] - dem.height(p[..., 0], p[..., 1])


def exit_heights(ground, origin, direction, max_range_m, samples: int = 256,
                 refinements: int = 30):
    """The DEM's height where each ray last passes over data within
    ``max_range_m``: the height at which a ray that met no ground *left* the
    DEM (its extent, or data before no-data).  (N,) heights, NaN where a ray
    never passes over data; always NaN for planes (nothing to leave).

    The ray is sampled at ``samples`` distances up to where it leaves the
    grid's extent, and the step from the last sample over data to the next
    one without is bisected ``refinements`` times (to 1e-9 of the step)."""
    direction = np.atleast_2d(np.asarray(direction, dtype=float))
    out = np.full(len(direction), np.nan)
    if not isinstance(ground, Dem) or not len(direction):
        return out
    origin = np.broadcast_to(np.asarray(origin, dtype=float), direction.shape)
    t_end = np.minimum(_exit_distance(ground, origin, direction), max_range_m)
    t = t_end[:, None] * np.linspace(0.0, 1.0, samples)[None, :]         # (N, S)
    xy = origin[:, None, :2] + t[..., None] * direction[:, None, :2]
    valid = np.isfinite(ground.height(xy[..., 0], xy[..., 1]))
    seen = valid.any(axis=1)
    if not seen.any():
        return out
    rays = np.nonzero(seen)[0]
    last = samples - 1 - np.argmax(valid[rays, ::-1], axis=1)             # last sample over data
    lo = t[rays, last]
    hi = np.where(last < samples - 1, t[rays, np.minimum(last + 1, samples - 1)], lo)
    o, d = origin[rays], direction[rays]
    for _ in range(refinements):
        mid = 0.5 * (lo + hi)
        p = o[:, :2] + mid[:, None] * d[:, :2]
        over = np.isfinite(ground.height(p[:, 0], p[:, 1]))
        lo, hi = np.where(over, mid, lo), np.where(over, hi, mid)
    p = o[:, :2] + lo[:, None] * d[:, :2]
    out[rays] = ground.height(p[:, 0], p[:, 1])
    return out


def _exit_distance(dem, origin, direction):
    """Distance along each ray to where it leaves the DEM's extent (slab test
    on x and y); 0 when the ray starts outside."""
    xmin, ymin, xmax, ymax = dem.extent
    t_exit = np.full(direction.shape[0], np.inf)
    for axis, lo, hi in ((0, xmin, xmax), (1, ymin, ymax)):
        o, d = origin[:, axis], direction[:, axis]
        with np.errstate(divide="ignore", invalid="ignore"):
            t_far = np.where(d > 0, (hi - o) / d, np.where(d < 0, (lo - o) / d, np.inf))
        outside = (o < lo) | (o > hi)
        t_exit = np.minimum(t_exit, np.where(outside, 0.0, t_far))
    return t_exit
