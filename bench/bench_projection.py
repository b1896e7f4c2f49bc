"""Benchmark: pixels to ground in DirectGeo's core, and side by side with
cameratransform (PyPI) on the same job.

1. Throughput of ``projection.pixel_to_ground`` with a DJI lens (Brown
   k1 k2 k3 p1 p2): 1 M pixels on the ground plane, 200 k on a hilly DEM.
   Targets (issue 7): ≥ 1 M points/s on the plane, ≥ 200 k points/s on a DEM.
2. The same camera (focal, principal point, radial k1 k2 k3), pose and
   pixels in cameratransform's ``Camera.spaceFromImage(points, Z=0)``; both
   results are compared (they must agree, or it is not the same job) and
   the ratio of times is printed.

cameratransform needs scipy, pandas and OpenCV, so this script runs in its
own venv, ``.venv-bench`` (``make bench`` creates it from
bench/requirements-bench.txt).  Run: ``.venv-bench/bin/python bench/bench_projection.py``.
"""

import sys
import time

import benchpath  # noqa: F401  (puts directgeo on the path)
import numpy as np

from directgeo.core.geometry import camera, rotation, terrain
from directgeo.core.rigorous import projection

WIDTH, HEIGHT = 5472, 3648
FOCAL_PX, CX, CY = 3657.0, 2731.97, 1847.1
K1, K2, K3, P1, P2 = -0.267098, 0.111977, -0.0331614, 0.000924881, 0.0000882056
ALTITUDE_M, TILT_DEG, HEADING_DEG = 100.0, 30.0, 40.0  # tilt from nadir


def best_of(repeats, fn):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - start)
    return min(times), result


def model(k1=K1, k2=K2, k3=K3, p1=P1, p2=P2):
    intr = camera.Intrinsics(WIDTH, HEIGHT, FOCAL_PX, FOCAL_PX, CX, CY, k1=k1, k2=k2, k3=k3,
                             p1=p1, p2=p2)
    r = rotation.enu_from_cam(HEADING_DEG, TILT_DEG - 90.0, 0.0)
    return projection.PhotoModel("bench", 32651, np.array([0.0, 0.0, ALTITUDE_M]), r, intr)


def throughput():
    rng = np.random.default_rng(0)
    m = model()
    n = 1_000_000
    col, row = rng.uniform(0, WIDTH, n), rng.uniform(0, HEIGHT, n)
    t_plane, (_, ok, _) = best_of(3, lambda: projection.pixel_to_ground(
        m, col, row, terrain.Plane(0.0)))
    xs = np.arange(1500) * 1.0
    gx, gy = np.meshgrid(xs - 200.0, 1300.0 - xs)
    dem = terrain.Dem(10.0 * np.sin(gx / 50.0) * np.cos(gy / 40.0), -200.5, 1300.5, 1.0, 1.0)
    k = 200_000
    t_dem, (_, ok_dem, _) = best_of(3, lambda: projection.pixel_to_ground(
        m, col[:k], row[:k], dem))
    plane_rate, dem_rate = n / t_plane, k / t_dem
    print("pixel → ground, plane: %.2f M points/s (target ≥ 1 M/s): %s"
          % (plane_rate / 1e6, "ok" if plane_rate >= 1e6 else "BELOW TARGET"))
    print("pixel → ground, DEM:   %.0f k points/s (target ≥ 200 k/s): %s; %.1f %% hit"
          % (dem_rate / 1e3, "ok" if dem_rate >= 2e5 else "BELOW TARGET", 100 * ok_dem.mean()))
    return plane_rate >= 1e6 and dem_rate >= 2e5


def versus_cameratransform():
    try:
        import cameratransform as ct
    except ImportError:
        print("cameratransform not installed (run in .venv-bench): comparison skipped")
        return True
    rng = np.random.default_rng(1)
    n = 200_000
    # Radial lens only: cameratransform's Brown model has no tangential terms.
    m = model(p1=0.0, p2=0.0)
    col, row = rng.uniform(0, WIDTH, n), rng.uniform(0, HEIGHT, n)
    cam = ct.Camera(
        ct.RectilinearProjection(focallength_px=FOCAL_PX, center=(CX, CY), image=(WIDTH, HEIGHT)),
        ct.SpatialOrientation(elevation_m=ALTITUDE_M, tilt_deg=TILT_DEG, heading_deg=HEADING_DEG,
                              roll_deg=0.0),
        ct.BrownLensDistortion(k1=K1, k2=K2, k3=K3))
    # cameratransform's pixels are array indices (0 at the first pixel's centre).
    points = np.column_stack([col - 0.5, row - 0.5])
    t_ct, theirs = best_of(3, lambda: cam.spaceFromImage(points, Z=0.0))
    t_dg, (ours, ok, _) = best_of(3, lambda: projection.pixel_to_ground(
        m, col, row, terrain.Plane(0.0)))
    good = ok & np.all(np.isfinite(theirs), axis=1)
    diff = np.hypot(*(ours[good, :2] - theirs[good, :2]).T)
    print("same job as cameratransform %s (%d pixels, radial lens, plane): ground points "
          "agree to %.3f m (median), %.3f m (max)"
          % (getattr(ct, "__version__", ""), n, np.median(diff), diff.max()))
    print("  cameratransform %.3f s, DirectGeo %.3f s: DirectGeo %.1f× %s"
          % (t_ct, t_dg, t_ct / t_dg, "faster" if t_dg <= t_ct else "SLOWER"))
    return t_dg <= t_ct and np.median(diff) < 0.05


def main():
    ok = throughput()
    ok &= versus_cameratransform()
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
