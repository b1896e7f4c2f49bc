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

import numpy as np

DEFAULT_MAX_RANGE_M = 5000.0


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

    @property
    def z_min(self) -> float:
        return float(np.nanmin(self.heights))

    @property
    def z_max(self) -> float:
        return float(np.nanmax(self.heights))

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
        fc = np.where(inside, fc, 0.0)
        fr = np.where(inside, fr, 0.0)
        c0 = np.minimum(fc.astype(np.intp), max(cols - 2, 0))
        r0 = np.minimum(fr.astype(np.intp), max(rows - 2, 0))
        c1 = np.minimum(c0 + 1, cols - 1)
        r1 = np.minimum(r0 + 1, rows - 1)
        tc = fc - c0
        tr = fr - r0
        h = self.heights
        top = h[r0, c0] * (1.0 - tc) + h[r0, c1] * tc
        bottom = h[r1, c0] * (1.0 - tc) + h[r1, c1] * tc
        z = top * (1.0 - tr) + bottom * tr
        return np.where(inside, z, np.nan)


def intersect(ground, origin, direction, max_range_m=DEFAULT_MAX_RANGE_M):
    """Cast rays onto the ground.

    ``origin`` (3,) or (N, 3) and ``direction`` (N, 3) unit vectors in the
    grid frame.  Returns ``(points (N, 3), ok (N,), range_m (N,))``; where
    ``ok`` is False the point and range are NaN.
    """
    direction = np.atleast_2d(np.asarray(direction, dtype=float))
    origin = np.broadcast_to(np.asarray(origin, dtype=float), direction.shape)
    if isinstance(ground, Plane):
        t, ok = _intersect_plane(ground.z_m, origin, direction, max_range_m)
    elif isinstance(ground, VerticalPlane):
        t, ok = _intersect_vertical(ground, origin, direction, max_range_m)
    else:
        t, ok = _intersect_dem(ground, origin, direction, max_range_m)
    t = np.where(ok, t, np.nan)
    points = origin + t[:, None] * direction
    return points, ok, t


def line_of_sight(ground, origin, points, tolerance_m=1.0, relative_tolerance=0.005):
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


def _intersect_dem(dem, origin, direction, max_range_m, chunk_steps=32):
    """Ray marching from where the ray enters the DEM's height range, then
    bisection on the first sign change of ``ray z − terrain z``."""
    n = direction.shape[0]
    step = 0.5 * min(dem.dx, dem.dy)
    z_min, z_max = dem.z_min, dem.z_max
    oz, dz = origin[:, 2], direction[:, 2]
    # Skip the air above the highest point: nothing can be hit there.
    with np.errstate(divide="ignore", invalid="ignore"):
        t_top = np.where(dz < 0.0, (z_max - oz) / dz, 0.0)
        t_bottom = np.where(dz < 0.0, (z_min - oz) / dz, np.inf)
    t_start = np.clip(t_top, 0.0, None)
    t_end = np.minimum(t_bottom, max_range_m)
    t_end = np.minimum(t_end, _exit_distance(dem, origin, direction))

    t_hit = np.full(n, np.nan)
    ok = np.zeros(n, dtype=bool)
    t_prev = t_start.copy()
    f_prev = _height_above(dem, origin, direction, t_prev)
    below_at_start = f_prev < 0.0  # camera under the terrain: no valid intersection
    active = np.isfinite(f_prev) & ~below_at_start & (t_start <= t_end)
    k = np.arange(1, chunk_steps + 1, dtype=float)
    while active.any():
        idx = np.nonzero(active)[0]
        ts = t_prev[idx, None] + step * k[None, :]
        ts = np.minimum(ts, t_end[idx, None])
        f = _height_above(dem, origin[idx, None, :], direction[idx, None, :], ts)
        hit = f <= 0.0
        bad = ~np.isfinite(f)
        first_hit = np.where(hit.any(1), hit.argmax(1), chunk_steps)
        first_bad = np.where(bad.any(1), bad.argmax(1), chunk_steps)
        found = first_hit < first_bad
        # Bracket [t_before, t_after] of the crossing for the rays that found one.
        j = first_hit[found]
        rows = np.arange(len(idx))[found]
        t_after = ts[rows, j]
        t_before = np.where(j > 0, ts[rows, np.maximum(j - 1, 0)], t_prev[idx[found]])
        t_hit[idx[found]] = _bisect(dem, origin[idx[found]], direction[idx[found]],
                                    t_before, t_after)
        ok[idx[found]] = True
        # Rays that crossed no-data, left the DEM or reached their end stop here.
        reached_end = ts[:, -1] >= t_end[idx]
        stop = found | (first_bad < chunk_steps) | reached_end
        active[idx[stop]] = False
        t_prev[idx] = ts[:, -1]
    return t_hit, ok


def _height_above(dem, origin, direction, t):
    """Ray height above the terrain at parameter t (NaN off the DEM)."""
    p = origin + np.asarray(t)[..., None] * direction
    return p[..., 2] - dem.height(p[..., 0], p[..., 1])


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


def _bisect(dem, origin, direction, t_lo, t_hi, tol_m=1e-4, max_iter=40):
    """Bisection of ``ray z − terrain z`` on [t_lo, t_hi] (positive at t_lo)."""
    for _ in range(max_iter):
        if np.all(t_hi - t_lo < tol_m):
            break
        t_mid = 0.5 * (t_lo + t_hi)
        f = _height_above(dem, origin, direction, t_mid)
        above = f > 0.0
        t_lo = np.where(above, t_mid, t_lo)
        t_hi = np.where(above, t_hi, t_mid)
    return 0.5 * (t_lo + t_hi)
