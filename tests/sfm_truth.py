"""Independent ground truth for the real Phantom 4 RTK frames of
``../shared/data/p4rtk-oblique``: the OpenSfM reconstruction of the frames
cast onto the ODM surface model.

OpenSfM conventions (the data's README): per shot a rotation vector and
translation with ``x_cam = R·X + t`` (world → camera; camera x right, y
down, z forward, as DirectGeo's), in a local east-north-up frame at
``reference_lla``; one Brown camera in units of max(width, height), pixel →
normalised ``(col − W/2)/max(W, H)``, ``(row − H/2)/max(W, H)`` with col, row
from the image corner, then principal point, focal and k1 k2 k3 p1 p2 as
OpenCV's.  None of DirectGeo's rotation or metadata code is used here.
"""

import json
import os

import numpy as np
from pyproj import Transformer

from directgeo.core.geometry import camera, terrain

UTM_EPSG = 32651


def rodrigues(rotvec):
    v = np.asarray(rotvec, dtype=float)
    theta = np.linalg.norm(v)
    if theta < 1e-15:
        return np.eye(3)
    k = v / theta
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(theta) * kx + (1 - np.cos(theta)) * kx @ kx


class SfmTruth:
    """Rays of the SfM cameras cast on the DSM, in UTM 51N."""

    def __init__(self, folder, width=5472, height=3648):
        with open(os.path.join(folder, "reconstruction.json")) as fh:
            rec = json.load(fh)[0]
        self.width, self.height = width, height
        cam = next(iter(rec["cameras"].values()))
        size = max(width, height)
        self.intrinsics = camera.Intrinsics(
            width, height, cam["focal_x"] * size, cam["focal_y"] * size,
            width / 2.0 + cam["c_x"] * size, height / 2.0 + cam["c_y"] * size,
            k1=cam["k1"], k2=cam["k2"], k3=cam["k3"], p1=cam["p1"], p2=cam["p2"], source="sfm")
        ref = rec["reference_lla"]
        self._lat0, self._lon0, self._h0 = ref["latitude"], ref["longitude"], ref["altitude"]
        self._to_ecef = Transformer.from_crs(4979, 4978, always_xy=True)
        self._to_geodetic = Transformer.from_crs(4978, 4979, always_xy=True)
        self._to_utm = Transformer.from_crs(4326, UTM_EPSG, always_xy=True)
        self.shots = {}
        for name, shot in rec["shots"].items():
            r = rodrigues(shot["rotation"])
            t = np.asarray(shot["translation"], dtype=float)
            self.shots[name] = (r, -r.T @ t)
        self.dsm = self._read_dsm(os.path.join(folder, "dsm.tif"))

    @staticmethod
    def _read_dsm(path):
        from osgeo import gdal
        ds = gdal.Open(path)
        x0, dx, _, y0, _, dy = ds.GetGeoTransform()
        band = ds.GetRasterBand(1)
        z = band.ReadAsArray().astype(float)
        nodata = band.GetNoDataValue()
        if nodata is not None and np.isfinite(nodata):
            z[z == nodata] = np.nan
        return terrain.Dem(heights=z, x0=x0, y0=y0, dx=dx, dy=-dy)

    def enu_to_utm(self, enu):
        """Local ENU (at reference_lla) → UTM 51N easting, northing, height."""
        enu = np.atleast_2d(enu)
        lat, lon = np.radians(self._lat0), np.radians(self._lon0)
        x0, y0, z0 = self._to_ecef.transform(self._lon0, self._lat0, self._h0)
        # ENU → ECEF rotation at the reference point.
        r = np.array([[-np.sin(lon), -np.sin(lat) * np.cos(lon), np.cos(lat) * np.cos(lon)],
                      [np.cos(lon), -np.sin(lat) * np.sin(lon), np.cos(lat) * np.sin(lon)],
                      [0.0, np.cos(lat), np.sin(lat)]])
        ecef = enu @ r.T + np.array([x0, y0, z0])
        glon, glat, h = self._to_geodetic.transform(ecef[:, 0], ecef[:, 1], ecef[:, 2])
        e, n = self._to_utm.transform(glon, glat)
        return np.column_stack([e, n, h])

    def centre_utm(self, shot):
        return self.enu_to_utm(self.shots[shot][1])[0]

    def grid_from_cam(self, shot, lever_m=1000.0):
        """The shot's camera axes (x right, y down, z forward) in the UTM grid
        frame as the columns of a rotation matrix: each axis carried
        ``lever_m`` from the centre through the map projection, so that the
        meridian convergence is in it."""
        r, centre = self.shots[shot]
        c_utm = self.enu_to_utm(centre)[0]
        axes = (self.enu_to_utm(centre + lever_m * r) - c_utm).T  # rows of r: axes in ENU
        u, _, vt = np.linalg.svd(axes)  # the nearest rotation (the projection's scale out)
        return u @ vt

    def evaluation_pixels(self):
        """The pixels errors are measured on (flat col, row arrays): a 9 × 7
        grid from 5 % to 95 % of the frame, col right and row down from the
        image corner."""
        col, row = np.meshgrid(np.linspace(0.05, 0.95, 9) * self.width,
                               np.linspace(0.05, 0.95, 7) * self.height)
        return col.ravel(), row.ravel()

    def control_points(self, shot, n, rng, margin_px=300.0):
        """``n`` random pixels of a shot at least ``margin_px`` from its edges
        with their truth ground points: (col, row, points (N, 3)), those whose
        ray misses the DSM left out."""
        col = rng.uniform(margin_px, self.width - margin_px, n)
        row = rng.uniform(margin_px, self.height - margin_px, n)
        points, ok = self.ground(shot, col, row)
        return col[ok], row[ok], points[ok]

    def ground(self, shot, col, row, max_range=1000.0):
        """Truth ground points (N, 3) of pixels of a shot and an ok mask."""
        r, centre = self.shots[shot]
        rays_cam = camera.pixel_to_ray(self.intrinsics, np.ravel(col), np.ravel(row))
        rays_enu = rays_cam @ r  # Rᵀ·d for each row vector d
        c_utm = self.enu_to_utm(centre)[0]
        far = self.enu_to_utm(centre + max_range * rays_enu)
        direction = far - c_utm
        direction /= np.linalg.norm(direction, axis=1, keepdims=True)
        points, ok, _ = terrain.intersect(self.dsm, c_utm, direction, max_range)
        return points, ok
