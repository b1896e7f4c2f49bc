"""A virtual drone: true cameras over a true ground, and the metadata a real
drone would write about them — with realistic errors.

The truth: camera centres (UTM), attitudes, a lens (focal, principal point,
distortion) and a boresight misalignment between what the gimbal reports and
where the camera looks; a ground that is flat or hilly (a DEM).  The
metadata: GPS with noise and bias, barometric altitude bias, angle noise, a
35 mm focal equivalent a few per cent off, optionally DJI's DewarpData, and
optionally the aircraft's lean with a gimbal that follows some of it and a
grid-frame level tilt of every camera.
Photos are written as real JPEGs (photofactory); reference footprints and
ground control points come from the true cameras; ``evaluate`` measures
ground errors of any model against the truth on pixels of other photos.
"""

import math
from dataclasses import dataclass, field, replace
from typing import List, Optional, Sequence

import numpy as np
from photofactory import PhotoSpec, write_photo

from directgeo.core.geometry import camera, geodesy, rotation, terrain
from directgeo.core.rigorous import projection


@dataclass
class Flight:
    width: int = 4000
    height: int = 3000
    focal35_mm: int = 24                    # what EXIF says (an integer, as drones write it)
    true_pp: tuple = (0.0, 0.0)            # principal point offset from the centre, px
    true_lens: tuple = (0.0, 0.0, 0.0, 0.0, 0.0)   # k1, k2, p1, p2, k3
    dewarp: bool = False                    # write the true lens as DewarpData
    focal_error: float = 0.05               # the focal35 estimate is f·(1 + focal_error)
    boresight_deg: tuple = (0.0, 0.0, 0.0)  # hidden misalignment (camera frame)
    gps_noise_m: float = 0.0                # per photo, per horizontal axis
    gps_bias_m: tuple = (0.0, 0.0)
    alt_bias_m: float = 0.0                 # added to abs and rel altitude
    alt_noise_m: float = 0.0
    angle_noise_deg: float = 0.0            # per photo on yaw, pitch, roll
    gimbal_yaw_relative: bool = False       # GimbalYawDegree relative to the aircraft
    flight_yaw_offset_deg: float = 3.0      # FlightYawDegree written this far off
    rtk: bool = True
    body_lean_deg: float = 0.0              # σ of the aircraft's pitch and roll per photo
    level_tilt_deg: tuple = (0.0, 0.0)      # hidden grid-frame tilt (about east, north)
    gimbal_follow: float = 0.0              # hidden fraction of the body lean the camera takes
    speed_mps: float = 0.0                  # ground speed along the line, written as DJI's
    time_offset_s: float = 0.0              # hidden: exposure this late after the GPS fix
    origin_lonlat: tuple = (120.95, 24.68)
    ground_z: float = 50.0                  # take-off ground height (flat part)
    seed: int = 1

    @property
    def true_f_px(self) -> float:
        """The true focal length: the 35 mm estimate is ``focal_error`` off."""
        estimate = self.focal35_mm * math.hypot(self.width, self.height) \
            / camera.FULL_FRAME_DIAGONAL_MM
        return estimate / (1.0 + self.focal_error)


@dataclass
class Shot:
    name: str
    position: np.ndarray          # true camera centre, UTM
    yaw: float                    # true gimbal angles (deg, yaw from true north)
    pitch: float
    roll: float
    meta_spec: Optional[PhotoSpec] = None
    flight_pitch: float = 0.0     # the aircraft's true lean (deg), written as it is
    flight_roll: float = 0.0


@dataclass
class VirtualDrone:
    flight: Flight
    ground: object                # terrain.Plane or terrain.Dem (the truth)
    shots: List[Shot] = field(default_factory=list)
    epsg: int = 0

    # -- truth ---------------------------------------------------------------
    @property
    def true_intrinsics(self) -> camera.Intrinsics:
        f = self.flight
        k1, k2, p1, p2, k3 = f.true_lens
        return camera.Intrinsics(f.width, f.height, f.true_f_px, f.true_f_px,
                                 f.width / 2.0 + f.true_pp[0], f.height / 2.0 + f.true_pp[1],
                                 k1=k1, k2=k2, k3=k3, p1=p1, p2=p2, source="truth")

    def convergence_deg(self, xy) -> float:
        """The meridian convergence at a grid point (grid azimuth = true
        azimuth − convergence)."""
        lon, lat = geodesy.utm_to_lonlat(xy[0], xy[1], self.epsg)
        return float(geodesy.meridian_convergence_deg(lon, lat, self.epsg))

    def true_model(self, shot: Shot) -> projection.PhotoModel:
        gamma = self.convergence_deg(shot.position)
        f = self.flight
        r = rotation.enu_from_cam(shot.yaw, shot.pitch, shot.roll, gamma)
        r = r @ rotation.small_rotation(np.radians(f.boresight_deg))
        if f.gimbal_follow or any(f.level_tilt_deg):
            lean = rotation.body_tilt_rad(shot.yaw + f.flight_yaw_offset_deg, shot.flight_pitch,
                                          shot.flight_roll, gamma)
            tilt = np.radians([*f.level_tilt_deg, 0.0]) + f.gimbal_follow * lean
            r = rotation.small_rotation(tilt) @ r
        return projection.PhotoModel(photo=shot.name, epsg=self.epsg, position=shot.position,
                                     R_enu_from_cam=r, intrinsics=self.true_intrinsics)

    def true_ground_points(self, shot: Shot, col, row):
        return projection.pixel_to_ground(self.true_model(shot), col, row, self.ground)

    # -- products ------------------------------------------------------------
    def write_photos(self, folder) -> List[str]:
        return [write_photo(folder / (s.name + ".JPG"), s.meta_spec) for s in self.shots]

    def footprint_polygon(self, shot: Shot):
        """True ground positions of the four image corners, TL, TR, BR, BL."""
        f = self.flight
        col = np.array([0.0, f.width, f.width, 0.0])
        row = np.array([0.0, 0.0, f.height, f.height])
        pts, ok, _ = self.true_ground_points(shot, col, row)
        assert ok.all(), "a reference footprint corner misses the ground"
        return pts

    def gcps(self, shot: Shot, n: int, rng: np.random.Generator, margin=0.08):
        """``n`` ground control points seen by ``shot``: (col, row, x, y, z)."""
        f = self.flight
        col = rng.uniform(margin * f.width, (1 - margin) * f.width, n)
        row = rng.uniform(margin * f.height, (1 - margin) * f.height, n)
        pts, ok, _ = self.true_ground_points(shot, col, row)
        return np.column_stack([col, row, pts])[ok]

    def evaluate(self, models: Sequence[projection.PhotoModel], shots: Sequence[Shot],
                 ground, grid=7):
        """Horizontal errors (m) of ``models`` against the truth on a grid of
        pixels of each shot; pixels whose true or modelled ray misses are left
        out."""
        f = self.flight
        col, row = np.meshgrid(np.linspace(0.05, 0.95, grid) * f.width,
                               np.linspace(0.05, 0.95, grid) * f.height)
        errors = []
        for model, shot in zip(models, shots):
            truth, ok_t, _ = self.true_ground_points(shot, col.ravel(), row.ravel())
            pred, ok_p, _ = projection.pixel_to_ground(model, col.ravel(), row.ravel(), ground)
            ok = ok_t & ok_p
            errors.append(np.hypot(*(pred[ok, :2] - truth[ok, :2]).T))
        return np.concatenate(errors)


def hilly_dem(center_xy, size_m=1200.0, cell_m=2.0, relief_m=40.0, base_z=50.0, seed=3):
    """A smooth hilly DEM (sum of Gaussian hills) around ``center_xy``."""
    rng = np.random.default_rng(seed)
    n = int(size_m / cell_m)
    x0 = center_xy[0] - size_m / 2.0
    y0 = center_xy[1] + size_m / 2.0
    xs = x0 + (np.arange(n) + 0.5) * cell_m
    ys = y0 - (np.arange(n) + 0.5) * cell_m
    gx, gy = np.meshgrid(xs, ys)
    z = np.full(gx.shape, base_z)
    for _ in range(12):
        cx, cy = center_xy[0] + rng.uniform(-450, 450), center_xy[1] + rng.uniform(-450, 450)
        s = rng.uniform(60, 200)
        z += rng.uniform(0.3, 1.0) * relief_m * np.exp(-((gx - cx) ** 2 + (gy - cy) ** 2)
                                                      / (2 * s * s))
    return terrain.Dem(heights=z, x0=x0, y0=y0, dx=cell_m, dy=cell_m)


def make_flight(flight: Flight, *, height_agl=100.0, pitch=-90.0, lines=4, per_line=6,
                spacing_m=60.0, hilly=False, prefix="DJI") -> VirtualDrone:
    """A lawn-mower survey: ``lines`` back-and-forth lines of ``per_line``
    shots, gimbal yaw along the line (alternating by 180°)."""
    rng = np.random.default_rng(flight.seed)
    epsg = geodesy.utm_epsg(*flight.origin_lonlat)
    cx, cy = geodesy.lonlat_to_utm(*flight.origin_lonlat, epsg)
    ground = hilly_dem((cx, cy), base_z=flight.ground_z) if hilly \
        else terrain.Plane(flight.ground_z)
    drone = VirtualDrone(flight=flight, ground=ground, epsg=epsg)
    takeoff = np.array([cx - 200.0, cy - 200.0])
    takeoff_z = float(ground.height(*takeoff))
    k = 0
    for line in range(lines):
        heading = 0.0 if line % 2 == 0 else 180.0
        for j in range(per_line):
            along = (j - (per_line - 1) / 2.0) * spacing_m
            if heading == 180.0:
                along = -along
            x = cx + (line - (lines - 1) / 2.0) * spacing_m
            y = cy + along
            # Oblique cameras look along the line; step back so they see it.
            if pitch > -89.0:
                back = height_agl / math.tan(math.radians(-pitch))
                y -= back if heading == 0.0 else -back
            z = takeoff_z + height_agl
            pos = np.array([x, y, z])
            # Metadata yaw is from true north; the grid heading is `heading`.
            yaw_true = heading + drone.convergence_deg(pos)
            shot = Shot(name="%s_%04d" % (prefix, k + 1), position=pos,
                        yaw=_wrap(yaw_true), pitch=pitch, roll=0.0)
            if flight.body_lean_deg:
                shot.flight_pitch, shot.flight_roll = (
                    float(v) for v in np.round(rng.normal(0.0, flight.body_lean_deg, 2), 1))
            shot.meta_spec = metadata_spec(drone, shot, rng, takeoff_z)
            drone.shots.append(shot)
            k += 1
    return drone


def _wrap(angle):
    return (angle + 180.0) % 360.0 - 180.0


def metadata_spec(drone: VirtualDrone, shot: Shot, rng, takeoff_z) -> PhotoSpec:
    """What the drone writes about a shot, errors included."""
    f = drone.flight
    e = np.array(f.gps_bias_m) + rng.normal(0.0, f.gps_noise_m, 2) if f.gps_noise_m \
        else np.array(f.gps_bias_m, dtype=float)
    speed_ned = None
    if f.speed_mps:
        # Along the line (grid heading 0 or 180°); the fix is where the
        # camera was time_offset_s before the exposure.
        heading = math.radians(shot.yaw - drone.convergence_deg(shot.position))
        north, east = f.speed_mps * math.cos(heading), f.speed_mps * math.sin(heading)
        speed_ned = (round(north, 2), round(east, 2), 0.0)
        e = e - f.time_offset_s * np.array([east, north])
    lon, lat = geodesy.utm_to_lonlat(shot.position[0] + e[0], shot.position[1] + e[1],
                                     drone.epsg)
    dz = f.alt_bias_m + (rng.normal(0.0, f.alt_noise_m) if f.alt_noise_m else 0.0)
    abs_alt = shot.position[2] + dz
    rel_alt = shot.position[2] - takeoff_z + dz
    noise = rng.normal(0.0, f.angle_noise_deg, 3) if f.angle_noise_deg else np.zeros(3)
    spec = PhotoSpec(width=f.width, height=f.height, model="FC-VIRTUAL", lat=lat, lon=lon,
                     gps_seconds_denominator=100000,
                     abs_alt=round(abs_alt, 3), rel_alt=round(rel_alt, 3),
                     yaw=round(_wrap((-f.flight_yaw_offset_deg if f.gimbal_yaw_relative
                                      else shot.yaw) + noise[0]), 2),
                     pitch=round(shot.pitch + noise[1], 2),
                     roll=round(shot.roll + noise[2], 2),
                     flight_yaw=round(_wrap(shot.yaw + f.flight_yaw_offset_deg + noise[0]), 2),
                     flight_pitch=shot.flight_pitch,
                     flight_roll=shot.flight_roll, focal_mm=None, focal35_mm=f.focal35_mm,
                     rtk_flag=50 if f.rtk else 16,
                     rtk_std=(0.01, 0.01, 0.02) if f.rtk else None, speed_ned=speed_ned,
                     time="2024:05:01 10:%02d:%02d" % divmod(int(shot.name[-4:]), 60))
    if f.dewarp:
        k1, k2, p1, p2, k3 = f.true_lens
        spec.dewarp = (f.true_f_px, f.true_f_px, f.true_pp[0], f.true_pp[1], k1, k2, p1, p2, k3)
    return spec


def with_flight(drone: VirtualDrone, **changes) -> VirtualDrone:
    return replace(drone, flight=replace(drone.flight, **changes))


def with_yaw_error(drone: VirtualDrone, indices, error_deg: float) -> VirtualDrone:
    """The drone with the metadata of shots ``indices`` written with both
    yaws (gimbal and flight) ``error_deg`` off — a grossly wrong photo, as
    a compass or an XMP writer can make one (the truth is unchanged)."""
    for i in indices:
        shot = drone.shots[i]
        spec = shot.meta_spec
        shot.meta_spec = replace(spec, yaw=round(_wrap(spec.yaw + error_deg), 2),
                                 flight_yaw=round(_wrap(spec.flight_yaw + error_deg), 2))
    return drone


def write_geojson(path, features, epsg: int):
    """A GeoJSON FeatureCollection in EPSG ``epsg`` (named CRS member, which
    GDAL reads): ``features`` are (geometry dict, properties dict)."""
    import json
    doc = {"type": "FeatureCollection",
           "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::%d" % epsg}},
           "features": [{"type": "Feature", "geometry": g, "properties": p}
                        for g, p in features]}
    with open(path, "w") as fh:
        json.dump(doc, fh)
    return str(path)


def reference_polygons(drone: VirtualDrone, shots: Sequence[Shot], path, noise_m=0.0,
                       rng=None, start_vertex=0, reverse=False, shift_m=(0.0, 0.0)):
    """The true footprints of ``shots`` as polygons (TL, TR, BR, BL from
    ``start_vertex``, optionally reversed), with digitising noise, moved by
    ``shift_m`` (east, north) as if digitised on a map in another datum."""
    feats = []
    for shot in shots:
        corners = drone.footprint_polygon(shot)[:, :2] + np.asarray(shift_m, dtype=float)
        if noise_m:
            corners = corners + rng.normal(0.0, noise_m, corners.shape)
        order = [(start_vertex + k) % 4 for k in range(4)]
        if reverse:
            order = order[::-1]
        ring = [list(map(float, corners[i])) for i in order]
        feats.append(({"type": "Polygon", "coordinates": [ring + ring[:1]]},
                      {"photo": shot.name + ".JPG"}))
    return write_geojson(path, feats, drone.epsg)


def control_points(drone: VirtualDrone, shots: Sequence[Shot], path, per_photo, rng,
                   pixel_noise=0.0, with_z=True):
    """Ground control points seen by ``shots``: points with photo, col, row, z."""
    feats = []
    for shot in shots:
        for col, row, x, y, z in drone.gcps(shot, per_photo, rng):
            props = {"photo": shot.name, "col": float(col + rng.normal(0, pixel_noise)),
                     "row": float(row + rng.normal(0, pixel_noise))}
            if with_z:
                props["z"] = float(z)
            feats.append(({"type": "Point", "coordinates": [float(x), float(y)]}, props))
    return write_geojson(path, feats, drone.epsg)


def write_dem(path, dem: terrain.Dem, epsg: int):
    """The DEM as a GeoTIFF (float32, NaN no-data)."""
    from osgeo import gdal, osr
    rows, cols = dem.heights.shape
    ds = gdal.GetDriverByName("GTiff").Create(str(path), cols, rows, 1, gdal.GDT_Float32,
                                              ["COMPRESS=DEFLATE"])
    ds.SetGeoTransform((dem.x0, dem.dx, 0.0, dem.y0, 0.0, -dem.dy))
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(epsg)
    ds.SetProjection(srs.ExportToWkt())
    band = ds.GetRasterBand(1)
    band.SetNoDataValue(float("nan"))
    band.WriteArray(dem.heights.astype(np.float32))
    ds.FlushCache()
    ds = None
    return str(path)
