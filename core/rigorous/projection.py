"""The rigorous photo model: where a photo's camera was, how it looked, and
pixels ↔ ground through it.

A ``PhotoModel`` is the camera centre in a UTM grid (x east, y north, z up,
metres), the rotation ``R_enu_from_cam`` (``core.rotation``) and the interior
orientation (``core.camera``, pixel convention there).  It is built from a
photo's metadata and, optionally, the ``Correction`` a calibration fitted.
"""

import math
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Optional, Tuple

import numpy as np

# ModelError (core.errors) is also imported from here (``projection.ModelError``).
from ..errors import QT_TRANSLATE_NOOP, ModelError
from ..geometry import camera, geodesy, rotation, terrain

YAW_SOURCES = ("gimbal", "flight")


@dataclass(frozen=True)
class Correction:
    """What a rigorous calibration changes in the metadata's camera model.

    - ``mounting``: index into ``rotation.mountings()`` (0 = DJI's standard);
    - ``yaw_source``: ``"gimbal"`` (GimbalYawDegree) or ``"flight"``;
    - ``boresight_rad``: rotation vector (camera frame) of the camera relative
      to what the gimbal angles say: ``R = R_metadata · exp([ω]×)``;
    - ``focal_scale``: factor on fx and fy;
    - ``principal_offset_px``: (dcol, drow) added to the principal point, in
      pixels of the calibrated camera's size, scaled for resized copies;
    - ``k1_delta``: added to the metadata's k1;
    - ``position_offset_m``: (east, north, up) added to the camera position —
      a GPS or altitude bias;
    - ``level_tilt_rad``: (about east, about north) a tilt of every camera in
      the grid frame, whatever its heading — a bias of the attitude's level
      reference;
    - ``gimbal_follow``: the fraction of the aircraft body's lean
      (``body_tilts``) that the camera follows although the
      gimbal angles say it is stabilised;
    - ``time_offset_s``: how much later than its position's time stamp the
      photo was taken: the position moves by that times the velocity
      (``velocities``).  On a flight along its heading at one speed it is
      also what a forward lever arm would look like.

    With them ``R = exp([λ + φ·β]×) · R_metadata · exp([ω]×)``: λ the level
    tilt (its vertical component zero), φ the follow fraction, β the body
    lean, ω the boresight; and ``C = C_metadata + offset + τ·v``: τ the time
    offset, v the velocity.
    """

    mounting: int = 0
    yaw_source: str = "gimbal"
    boresight_rad: Tuple[float, float, float] = (0.0, 0.0, 0.0)
    focal_scale: float = 1.0
    principal_offset_px: Tuple[float, float] = (0.0, 0.0)
    k1_delta: float = 0.0
    position_offset_m: Tuple[float, float, float] = (0.0, 0.0, 0.0)
    level_tilt_rad: Tuple[float, float] = (0.0, 0.0)
    gimbal_follow: float = 0.0
    time_offset_s: float = 0.0
    reference_size: Optional[Tuple[int, int]] = None  # (width, height) of principal_offset_px


@dataclass(frozen=True, eq=False)
class PhotoModel:
    """A photo's camera: centre (3,) in ``epsg``, rotation, interior."""

    photo: str
    epsg: int
    position: np.ndarray
    R_enu_from_cam: np.ndarray
    intrinsics: camera.Intrinsics
    convergence_deg: float = 0.0
    flags: Tuple[str, ...] = field(default_factory=tuple)


def attitude_deg(meta, yaw_source: str = "gimbal"):
    """(yaw, pitch, roll) in degrees used for the model, or ModelError."""
    if yaw_source not in YAW_SOURCES:
        # programming error: the yaw source is one of YAW_SOURCES (a calibration file's is
        # checked on reading, ``calibration.correction_from_doc``)
        raise ValueError("yaw source must be one of %s" % (YAW_SOURCES,))
    yaw = meta.yaw if yaw_source == "gimbal" else meta.flight_yaw
    missing = [name for name, value in (("%s yaw" % yaw_source, yaw), ("gimbal pitch", meta.pitch),
                                        ("gimbal roll", meta.roll)) if value is None]
    if missing:
        raise ModelError(QT_TRANSLATE_NOOP("core", "no {0} in the metadata"), " / ".join(missing))
    return yaw, meta.pitch, meta.roll


def photo_model(meta, correction: Correction = Correction(), epsg: Optional[int] = None,
                takeoff_z: Optional[float] = None) -> PhotoModel:
    """The rigorous model of a photo.

    ``epsg`` is the UTM grid to work in (default: the photo's own zone; a
    neighbouring zone works too).  The camera height is the absolute altitude,
    or ``takeoff_z + rel_alt`` when ``takeoff_z`` (the ground height at the
    take-off point, in the vertical reference wanted) is given.
    Raises ``ModelError`` when the metadata lacks what the model needs.
    """
    if meta.lat is None or meta.lon is None:
        raise ModelError(QT_TRANSLATE_NOOP("core", "no GPS position in the metadata"))
    if takeoff_z is None:
        if meta.abs_alt is None:
            raise ModelError(QT_TRANSLATE_NOOP("core", "no absolute altitude in the metadata"))
        z = meta.abs_alt
    else:
        if meta.rel_alt is None:
            raise ModelError(QT_TRANSLATE_NOOP("core", "no relative altitude in the metadata"))
        z = takeoff_z + meta.rel_alt
    yaw, pitch, roll = attitude_deg(meta, correction.yaw_source)
    intr = camera.intrinsics_from_metadata(meta)
    if intr is None:
        raise ModelError(QT_TRANSLATE_NOOP("core",
                                           "no focal length or image size in the metadata"))
    epsg = epsg or meta.utm_epsg or geodesy.utm_epsg(meta.lon, meta.lat)
    x, y, gamma = geodesy.utm_and_convergence(meta.lon, meta.lat, epsg)
    position = np.array([x, y, z], dtype=float) + np.asarray(correction.position_offset_m)
    if correction.time_offset_s:
        position = position + correction.time_offset_s * velocities([meta], [gamma])[0]
    mount = rotation.mountings()[correction.mounting]
    r = rotation.enu_from_cam(yaw, pitch, roll, gamma, mount)
    if any(correction.boresight_rad):
        r = r @ rotation.small_rotation(np.asarray(correction.boresight_rad))
    grid = np.array([*correction.level_tilt_rad, 0.0])
    if correction.gimbal_follow:
        grid = grid + correction.gimbal_follow * body_tilts([meta], [gamma])[0]
    if grid.any():
        r = rotation.small_rotation(grid) @ r
    return PhotoModel(photo=meta.photo, epsg=int(epsg), position=position, R_enu_from_cam=r,
                      intrinsics=corrected_intrinsics(intr, correction),
                      convergence_deg=gamma)


def velocities(metas, convergence_deg) -> np.ndarray:
    """Each photo's velocity (n, 3) in the grid (east, north, up; m/s) from
    DJI's FlightXSpeed, FlightYSpeed, FlightZSpeed — north, east, down (on
    the P4RTK frames the horizontal speeds point along each heading) — zero
    where the metadata lack them."""
    ned = np.array([m.speed_ned if m.speed_ned is not None else (0.0, 0.0, 0.0)
                    for m in metas], dtype=float).reshape(-1, 3)
    enu = ned @ rotation.R_ENU_FROM_NED.T
    # A true-north azimuth α is the grid azimuth α − γ: turn by +γ about up.
    turn = rotation.rot_z(np.radians(np.asarray(convergence_deg, dtype=float)))
    return np.einsum("nij,nj->ni", turn.reshape(-1, 3, 3), enu)


def body_tilts(metas, convergence_deg) -> np.ndarray:
    """The aircraft body's lean (``rotation.body_tilt_rad``; grid frame, rad)
    of each photo (n, 3) from its flight attitude, zero where the metadata
    lack it."""
    angles = np.array([(m.flight_yaw, m.flight_pitch, m.flight_roll) for m in metas],
                      dtype=float).reshape(-1, 3)
    known = np.isfinite(angles).all(axis=1)
    angles = np.where(known[:, None], angles, 0.0)
    tilt = rotation.body_tilt_rad(angles[:, 0], angles[:, 1], angles[:, 2],
                                  np.asarray(convergence_deg, dtype=float))
    return np.where(known[:, None], tilt, 0.0)


def corrected_intrinsics(intr: camera.Intrinsics, correction: Correction) -> camera.Intrinsics:
    """The metadata's interior orientation with a calibration's changes."""
    dcol, drow = correction.principal_offset_px
    if correction.reference_size is not None:
        dcol *= intr.width / correction.reference_size[0]
        drow *= intr.height / correction.reference_size[1]
    return intr.with_changes(fx=intr.fx * correction.focal_scale,
                             fy=intr.fy * correction.focal_scale,
                             cx=intr.cx + dcol, cy=intr.cy + drow,
                             k1=intr.k1 + correction.k1_delta)


def pixel_rays(model: PhotoModel, col, row, use_table: Optional[bool] = None):
    """Unit ray directions (N, 3) in the grid frame through pixels
    (``use_table``: see ``camera.undistort``)."""
    rays_cam = camera.pixel_to_ray(model.intrinsics, np.ravel(col), np.ravel(row), use_table)
    return rays_cam @ model.R_enu_from_cam.T


# Many pixels are cast in chunks: a chunk's arrays stay in the CPU's cache
# (one numpy pass over a million doubles streams 8 MB through memory, and
# the lens inverse takes about a hundred passes), and chunks go to threads,
# since numpy releases the GIL.  A DEM's ray marching loops until its
# slowest ray is done, so there each thread gets one chunk.
CHUNK_PIXELS = 65536
THREADS = max(min(os.cpu_count() or 1, 4), 1)


def _threads() -> int:
    """Threads for casting on a plane: ``THREADS`` while a core is idle
    beside this one, else one.  On a busy machine a second thread finds no
    core of its own and only adds its overhead (bench/bench_vs_orthority.py
    at a load of 8 on 2 cores: 0.26 s on two threads, 0.21 s on one)."""
    load = getattr(os, "getloadavg", None)  # Unix only
    try:
        busy = load is not None and load()[0] > (os.cpu_count() or 1) - 1
    except OSError:  # no load average on this system
        busy = False
    return 1 if busy else THREADS


def pixel_to_ground(model: PhotoModel, col, row, ground,
                    max_range_m: float = terrain.DEFAULT_MAX_RANGE_M):
    """Ground points of pixels: ``(points (N, 3), ok (N,), range_m (N,))``.

    ``ok`` is False (and the point NaN) for pixels whose ray misses the
    ground within ``max_range_m`` — above the horizon, off the DEM, no-data.
    Each pixel's result is the same whatever else is cast with it.
    """
    col = np.ravel(np.asarray(col, dtype=float))
    row = np.ravel(np.asarray(row, dtype=float))
    n = col.size
    use_table = n >= camera.TABLE_MIN_POINTS
    plane = isinstance(ground, terrain.Plane)
    threads = _threads() if plane else THREADS
    if n <= CHUNK_PIXELS or (threads == 1 and not plane):
        return _cast(model, col, row, ground, max_range_m, use_table)
    chunk = CHUNK_PIXELS if plane else -(-n // THREADS)
    points, ok, range_m = np.empty((n, 3)), np.empty(n, dtype=bool), np.empty(n)
    intr = model.intrinsics
    if intr.has_distortion:  # built once, before the threads share them
        _ = intr.fold_radius, (intr.undistortion_table if use_table else None)

    def cast(start):
        part = slice(start, start + chunk)
        points[part], ok[part], range_m[part] = _cast(model, col[part], row[part], ground,
                                                      max_range_m, use_table)

    if threads == 1:  # still in chunks: they stay in the cache
        for start in range(0, n, chunk):
            cast(start)
    else:
        with ThreadPoolExecutor(threads) as pool:
            list(pool.map(cast, range(0, n, chunk)))
    return points, ok, range_m


def _cast(model, col, row, ground, max_range_m, use_table):
    """``pixel_to_ground`` of one chunk."""
    if isinstance(ground, terrain.Plane):
        return _cast_on_plane(model, col, row, ground.z_m, max_range_m, use_table)
    return terrain.intersect(ground, model.position, pixel_rays(model, col, row, use_table),
                             max_range_m)


def _cast_on_plane(model, col, row, z_m, max_range_m, use_table):
    """``terrain.intersect`` of the pixels' rays with the plane z = z_m, the
    rays never made as (N, 3) arrays: the same points, ok and ranges (to
    rounding) in a third of the passes over memory."""
    intr = model.intrinsics
    x, y = camera.undistort(intr, (col - intr.cx) / intr.fx, (row - intr.cy) / intr.fy,
                            use_table=use_table)
    inv_norm = x * x
    inv_norm += y * y
    inv_norm += 1.0
    np.sqrt(inv_norm, out=inv_norm)
    np.divide(1.0, inv_norm, out=inv_norm)
    r = model.R_enu_from_cam
    c = model.position

    def grid_axis(k):  # component k of the unit ray in the grid frame
        d = x * r[k, 0]
        d += y * r[k, 1]
        d += r[k, 2]
        d *= inv_norm
        return d

    dz = grid_axis(2)
    with np.errstate(invalid="ignore", divide="ignore"):
        range_m = (z_m - c[2]) / dz
        ok = (dz < -1e-12) & (range_m >= 0.0) & (range_m <= max_range_m)  # NaN rays: False
    range_m[~ok] = np.nan
    points = np.empty((x.size, 3))
    for k in (0, 1):
        d = grid_axis(k)
        d *= range_m
        d += c[k]
        points[:, k] = d
    dz *= range_m
    dz += c[2]
    points[:, 2] = dz
    return points, ok, range_m


def ground_to_pixel(model: PhotoModel, points):
    """Pixels of ground points (N, 3): ``(col, row, in_front, inside, range_m)``.

    ``in_front``: the point is in front of the camera where the lens model
    holds; ``inside``: and it falls on the image.
    """
    points = np.atleast_2d(np.asarray(points, dtype=float))
    offset = points - model.position
    rays_cam = offset @ model.R_enu_from_cam
    col, row, in_front = camera.ray_to_pixel(model.intrinsics, rays_cam)
    inside = in_front & camera.inside_image(model.intrinsics, col, row)
    return col, row, in_front, inside, np.linalg.norm(offset, axis=1)


def image_outline(intr: camera.Intrinsics, per_edge: int = 8):
    """Pixel coordinates around the image border, clockwise on the image from
    the top-left corner: top edge, right edge, bottom edge, left edge;
    ``4·per_edge`` points, each corner once."""
    w, h = float(intr.width), float(intr.height)
    s = np.linspace(0.0, 1.0, per_edge, endpoint=False)
    col = np.concatenate([s * w, np.full(per_edge, w), w - s * w, np.zeros(per_edge)])
    row = np.concatenate([np.zeros(per_edge), s * h, np.full(per_edge, h), h - s * h])
    return col, row


def footprint(model: PhotoModel, ground, per_edge: int = 8,
              max_range_m: float = terrain.DEFAULT_MAX_RANGE_M):
    """The ground outline of the photo: ``(vertices (K, 3), clipped)``.

    Border rays that miss the ground within ``max_range_m`` go on: a ray
    that leaves a DEM (its extent, or data before no-data) to the level
    ground at the height where it left it (``terrain.exit_heights``), so the
    outline continues the terrain it crossed instead of jumping between the
    DEM and a plane at another height; a ray that never passed over data
    (or sees the horizon over a plane) to the level of the ground below the
    camera.  Where a ray misses that level too (the horizon), the point at
    ``max_range_m`` horizontally in its direction at that height stands in;
    any of these makes ``clipped`` True: a footprint is bounded, never a
    sliver to infinity.  Vertices follow the image border
    clockwise from the top-left corner (``image_outline``); a camera looking
    down sees the ground unmirrored, so they run clockwise on the map too.
    """
    vertices, clipped, _ = footprint_and_gsd(model, ground, per_edge, max_range_m)
    return vertices, clipped


def footprint_and_gsd(model: PhotoModel, ground, per_edge: int = 8,
                      max_range_m: float = terrain.DEFAULT_MAX_RANGE_M):
    """``footprint`` and ``ground_sample_distance_m`` from one batch of
    rays (the border and the image centre): (vertices, clipped, gsd_m)."""
    intr = model.intrinsics
    col, row = image_outline(intr, per_edge)
    col = np.append(col, intr.width / 2.0)
    row = np.append(row, intr.height / 2.0)
    rays = pixel_rays(model, col, row)
    points, ok, rng = terrain.intersect(ground, model.position, rays, max_range_m)
    gsd = _gsd(model, points[-1], ok[-1], rng[-1])
    rays, points, ok = rays[:-1], points[:-1], ok[:-1]
    clipped = not ok.all()
    if clipped:
        base_z = ground.height(model.position[0], model.position[1])
        if not np.isfinite(base_z):
            base_z = np.nanmin(points[:, 2]) if ok.any() else model.position[2]
        level = terrain.exit_heights(ground, model.position, rays, max_range_m)
        level = np.where(np.isfinite(level), level, float(base_z))
        # Each missed ray goes on to its level: the ray–plane intersection
        # in front of the camera within range, else the range limit.
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (level - model.position[2]) / rays[:, 2]
        meets = np.isfinite(t) & (t > 0.0) & (t <= max_range_m)
        on_level = model.position + np.where(meets, t, 0.0)[:, None] * rays
        horizontal = rays[:, :2]
        norm = np.linalg.norm(horizontal, axis=1)
        norm = np.where(norm > 1e-12, norm, 1.0)
        far_xy = model.position[:2] + max_range_m * horizontal / norm[:, None]
        far = np.column_stack([far_xy, level])
        on_level[:, 2] = level
        points = np.where(ok[:, None], points, np.where(meets[:, None], on_level, far))
    return points, clipped, gsd


def ground_sample_distance_m(model: PhotoModel, ground) -> float:
    """Ground size of one pixel at the image centre (m), NaN when the centre
    ray misses the ground: see ``_gsd``."""
    intr = model.intrinsics
    points, ok, rng = pixel_to_ground(model, [intr.width / 2.0], [intr.height / 2.0], ground)
    return _gsd(model, points[0], ok[0], rng[0])


def _gsd(model: PhotoModel, point, ok: bool, range_m: float) -> float:
    """range / focal, divided by the square root of the cosine of the
    incidence on a level ground (the geometric mean of the across- and
    along-look sizes of a pixel); NaN when the ray missed."""
    if not ok:
        return math.nan
    cos_incidence = max(abs(point[2] - model.position[2]) / range_m, 1e-6)
    intr = model.intrinsics
    return float(range_m / (0.5 * (intr.fx + intr.fy)) / math.sqrt(cos_incidence))
