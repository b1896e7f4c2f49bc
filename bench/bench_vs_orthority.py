"""Benchmark: DirectGeo side by side with orthority 0.7.0 (PyPI) on the real
P4RTK frame 100_0005_0018 of ../shared/data/p4rtk-oblique (issue 20).

1. Orthorectify the frame on ``dsm.tif`` at 0.0443 m cells, bilinear,
   DEFLATE, with overviews, whole process against whole process:
   ``qgis_process run directgeo:georeference`` against
   ``oty exif --dem … --res 0.0443 -i bilinear -cm deflate``.  The runs
   alternate (DirectGeo, orthority, DirectGeo, …) and the medians are
   compared; printed: wall times, CPU seconds (all threads: what a loaded
   machine shares out), peak RSS, time per output cell, the ratio,
   and how the two orthophotos agree (their offset on the ground in metres
   by phase correlation, their valid cells and the cells both cover).
   Both sides run with their own Python compiled, as installed (pip
   compiles orthority's venv; ``processes.compile_plugins`` the plugin,
   as QGIS does into a user's profile).  Targets: DirectGeo ≥ 1.25× faster (1.5×
   the stretch).
2. One million pixels of the frame → the horizontal plane 100 m below the
   camera, warm, in-process: ``projection.pixel_to_ground`` in the
   plugin's Python against orthority's ``FrameCamera.pixel_to_world_z`` in
   its venv, each a long-lived worker process; the two alternate, ≥ 7 timed
   runs each, medians compared.  Printed with how the ground points agree
   and how exact each inverse lens is (each ground point projected back to
   its pixel).  Target: DirectGeo at least as fast.

orthority needs its own venv, ``.venv-orthority`` (``make bench`` makes it
from bench/requirements-orthority.txt).  The machine's load (1-minute
average) is printed before and after: on a shared machine compare the two
sides of one run, not runs of different hours.  Skipped (exit 0) when
../shared/data or the venv is absent.
Run: ``.venv/bin/python bench/bench_vs_orthority.py [PAIRS]``.
"""

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

from processes import qgis_env, qgis_process_binary, timed

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SHARED = os.path.normpath(os.path.join(ROOT, "..", "shared", "data", "p4rtk-oblique"))
PHOTO = os.path.join(SHARED, "100_0005_0018.JPG")
DSM = os.path.join(SHARED, "dsm.tif")
ORTHORITY_VENV = os.path.join(ROOT, ".venv-orthority", "bin")
CELL_M = 0.0443
PAIRS = 3                 # georeference runs of each side
PIXEL_RUNS = 9            # timed pixel → plane runs of each side (≥ 7)
PIXELS = 1_000_000
PLANE_BELOW_M = 100.0     # the plane: this far below the camera
TARGET_RATIO, STRETCH_RATIO = 1.25, 1.5
TARGET_PIXEL_RATIO = 1.0


def load():
    return os.getloadavg()[0]


def orthority_env():
    """orthority's rasterio carries its own PROJ: Debian's PROJ_DATA breaks it."""
    env = {k: v for k, v in os.environ.items() if k not in ("PROJ_DATA", "PROJ_LIB")}
    env["PATH"] = ORTHORITY_VENV + os.pathsep + env.get("PATH", "")
    return env


# -- 1. orthorectification -------------------------------------------------

def georeference_race(tmp, pairs):
    exe = qgis_process_binary()
    env = qgis_env(os.path.join(ROOT, ".build", "plugins"))
    subprocess.run([exe, "plugins", "enable", "directgeo"], env=env, capture_output=True,
                   check=True)
    ours_dir, theirs_dir = os.path.join(tmp, "directgeo"), os.path.join(tmp, "orthority")
    ours_cmd = [exe, "run", "directgeo:georeference", "--", "PHOTOS=" + PHOTO, "DEM=" + DSM,
                "GSD=%g" % CELL_M, "OUTPUT=" + ours_dir]
    theirs_cmd = [os.path.join(ORTHORITY_VENV, "oty"), "exif", "--dem", DSM, "--res",
                  "%g" % CELL_M, "-i", "bilinear", "-cm", "deflate", "-od", theirs_dir, "-o",
                  PHOTO]
    os.makedirs(theirs_dir, exist_ok=True)
    # One untimed run each: the file cache warm for both.
    timed(ours_cmd, env)
    timed(theirs_cmd, orthority_env())
    ours, theirs = [], []
    for _ in range(pairs):
        ours.append(timed(ours_cmd, env))
        theirs.append(timed(theirs_cmd, orthority_env()))
    ours_tif = os.path.join(ours_dir, "100_0005_0018.tif")
    theirs_tif = os.path.join(theirs_dir, "100_0005_0018_ORTHO.tif")
    return ours, theirs, ours_tif, theirs_tif


def phase_shift(a, b):
    """Shift (rows, cols) that moves image b onto a: phase correlation with a
    parabolic sub-cell peak."""
    import numpy as np
    window = np.outer(np.hanning(a.shape[0]), np.hanning(a.shape[1]))
    fa = np.fft.fft2((a - a.mean()) * window)
    fb = np.fft.fft2((b - b.mean()) * window)
    cross = fa * np.conj(fb)
    corr = np.real(np.fft.ifft2(cross / np.maximum(np.abs(cross), 1e-12)))
    peak = np.unravel_index(np.argmax(corr), corr.shape)
    shift = []
    for axis, n in enumerate(corr.shape):
        i = peak[axis]
        idx = [peak[0], peak[1]]
        values = []
        for d in (-1, 0, 1):
            idx[axis] = (i + d) % n
            values.append(corr[tuple(idx)])
        denom = values[0] - 2 * values[1] + values[2]
        frac = 0.5 * (values[0] - values[2]) / denom if denom else 0.0
        s = i + frac
        shift.append(s - n if s > n / 2 else s)
    return shift


def agreement(ours_tif, theirs_tif):
    """How the two orthophotos agree on DirectGeo's grid."""
    import numpy as np
    from osgeo import gdal
    ours, theirs = gdal.Open(ours_tif), gdal.Open(theirs_tif)
    gt, gt2 = ours.GetGeoTransform(), theirs.GetGeoTransform()
    alpha = ours.GetRasterBand(ours.RasterCount).ReadAsArray() > 0
    grey = ours.GetRasterBand(1).ReadAsArray().astype(float)
    other = theirs.GetRasterBand(1).ReadAsArray().astype(float)
    other_valid = theirs.GetRasterBand(1).GetMaskBand().ReadAsArray() > 0
    # Each of our cell centres in their grid (nearest cell).
    rows, cols = np.indices(alpha.shape)
    x = gt[0] + (cols + 0.5) * gt[1]
    y = gt[3] + (rows + 0.5) * gt[5]
    c2 = np.floor((x - gt2[0]) / gt2[1]).astype(int)
    r2 = np.floor((y - gt2[3]) / gt2[5]).astype(int)
    inside = (c2 >= 0) & (c2 < theirs.RasterXSize) & (r2 >= 0) & (r2 < theirs.RasterYSize)
    theirs_on_ours = np.zeros(alpha.shape, dtype=bool)
    theirs_on_ours[inside] = other_valid[r2[inside], c2[inside]]
    both = alpha & theirs_on_ours
    # Offset of the images on the ground: their band 1 resampled onto our
    # grid (nearest) against ours, on the largest square of common cells
    # around the middle of what both cover.
    resampled = np.zeros(alpha.shape)
    resampled[inside] = other[r2[inside], c2[inside]]
    rr, cc = np.nonzero(both)
    r_mid, c_mid = int(np.median(rr)), int(np.median(cc))
    half = 512
    while half > 32:
        box = (slice(r_mid - half, r_mid + half), slice(c_mid - half, c_mid + half))
        if r_mid - half >= 0 and c_mid - half >= 0 and both[box].all():
            break
        half //= 2
    box = (slice(r_mid - half, r_mid + half), slice(c_mid - half, c_mid + half))
    d_row, d_col = phase_shift(grey[box], resampled[box])
    # Their cells are nearest-resampled onto ours: a half-cell shift of
    # their grid against ours is part of the offset measured; take it out.
    frac_c = ((gt2[0] - gt[0]) / gt[1]) % 1.0
    frac_r = ((gt2[3] - gt[3]) / gt[5]) % 1.0
    nearest_c = frac_c - (1.0 if frac_c > 0.5 else 0.0)
    nearest_r = frac_r - (1.0 if frac_r > 0.5 else 0.0)
    offset_m = float(np.hypot((d_col + nearest_c) * gt[1], (d_row + nearest_r) * gt[5]))
    dn = np.abs(grey[both] - resampled[both])
    return {"ours_size": (ours.RasterXSize, ours.RasterYSize),
            "theirs_size": (theirs.RasterXSize, theirs.RasterYSize),
            "ours_valid": int(alpha.sum()), "theirs_valid": int(other_valid.sum()),
            "both": int(both.sum()), "offset_m": offset_m, "patch": 2 * half,
            "median_dn": float(np.median(dn))}


# -- 2. pixel → plane workers ----------------------------------------------

def worker(side):
    """A long-lived timing process: each line ``run`` on stdin times one
    pixel → plane of PIXELS pixels and prints the seconds; the results go
    once to the .npy file given."""
    import numpy as np
    rng = np.random.default_rng(20)
    col = rng.uniform(0.0, 5472.0, PIXELS)  # DirectGeo's pixels: origin at the image corner
    row = rng.uniform(0.0, 3648.0, PIXELS)
    if side == "directgeo":
        sys.path.insert(0, HERE)
        import benchpath  # noqa: F401

        from directgeo.core.geometry import terrain
        from directgeo.core.io import metadata
        from directgeo.core.rigorous import projection
        model = projection.photo_model(metadata.read_photo(PHOTO))
        plane = terrain.Plane(model.position[2] - PLANE_BELOW_M)

        def job():
            return projection.pixel_to_ground(model, col, row, plane)[0]

        def back(points):
            c, r, _, _, _ = projection.ground_to_pixel(model, points)
            return c, r
    else:
        from orthority.factory import FrameCameras
        camera = FrameCameras.from_images([PHOTO]).get(PHOTO)
        ji = np.stack([col - 0.5, row - 0.5])  # orthority: 0 at the first pixel's centre
        z = camera.pos[2] - PLANE_BELOW_M

        def job():
            return camera.pixel_to_world_z(ji, z).T

        def back(points):
            j, i = camera.world_to_pixel(points.T)
            return j + 0.5, i + 0.5
    points = job()
    job()
    c, r = back(points)
    err = np.hypot(c - col, r - row)
    np.save(sys.argv[3], points)
    print(json.dumps({"roundtrip_px_max": float(np.nanmax(err)),
                      "roundtrip_px_p99": float(np.nanpercentile(err, 99))}), flush=True)
    for line in sys.stdin:
        if line.strip() != "run":
            break
        start = time.perf_counter()
        job()
        print(time.perf_counter() - start, flush=True)


def pixel_race(tmp, runs):
    import numpy as np
    script = os.path.abspath(__file__)
    sides = {}
    for side, python, env in (("directgeo", sys.executable, dict(os.environ)),
                              ("orthority", os.path.join(ORTHORITY_VENV, "python"),
                               orthority_env())):
        out = os.path.join(tmp, side + ".npy")
        proc = subprocess.Popen([python, script, "--worker", side, out], env=env, text=True,
                                stdin=subprocess.PIPE, stdout=subprocess.PIPE)
        info = json.loads(proc.stdout.readline())
        sides[side] = (proc, info, out, [])
    for _ in range(runs):
        for side in ("directgeo", "orthority"):
            proc, _, _, times = sides[side]
            proc.stdin.write("run\n")
            proc.stdin.flush()
            times.append(float(proc.stdout.readline()))
    for proc, _, _, _ in sides.values():
        proc.stdin.close()
        proc.wait()
    ours, theirs = np.load(sides["directgeo"][2]), np.load(sides["orthority"][2])
    good = np.isfinite(ours).all(axis=1) & np.isfinite(theirs).all(axis=1)
    diff = np.hypot(*(ours[good, :2] - theirs[good, :2]).T)
    return ({side: (statistics.median(v[3]), min(v[3]), max(v[3]), v[1])
             for side, v in sides.items()}, diff)


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--worker":
        worker(sys.argv[2])
        return
    if not os.path.exists(PHOTO) or not os.path.exists(DSM):
        print("../shared/data/p4rtk-oblique is absent: comparison with orthority skipped")
        return
    if not os.path.exists(os.path.join(ORTHORITY_VENV, "oty")):
        print("orthority is not installed (.venv-orthority, made by `make bench`): skipped")
        return
    if qgis_process_binary() is None:
        print("qgis_process is not installed: comparison with orthority skipped")
        return
    pairs = int(sys.argv[1]) if len(sys.argv) > 1 else PAIRS
    ok = True
    print("machine load before: %.2f (1-minute average, %d cores)" % (load(), os.cpu_count()))
    with tempfile.TemporaryDirectory() as tmp:
        ours, theirs, ours_tif, theirs_tif = georeference_race(tmp, pairs)
        a = agreement(ours_tif, theirs_tif)
        t_ours = statistics.median(t for t, _, _ in ours)
        t_theirs = statistics.median(t for t, _, _ in theirs)
        ratio = t_theirs / t_ours
        ours_cells = a["ours_size"][0] * a["ours_size"][1]
        theirs_cells = a["theirs_size"][0] * a["theirs_size"][1]
        print("orthorectify 100_0005_0018 on dsm.tif, %.4f m cells, bilinear, DEFLATE, "
              "overviews; whole processes, %d alternating runs each, medians:" % (CELL_M, pairs))
        # CPU seconds (all threads): what a loaded machine shares out.
        print("  DirectGeo (qgis_process georeference): %.2f s (%s), CPU %.2f s, peak RSS %.0f MB, "
              "%d × %d cells, %.0f ns per cell"
              % (t_ours, ", ".join("%.2f" % t for t, _, _ in ours),
                 statistics.median(c for _, _, c in ours), max(m for _, m, _ in ours),
                 *a["ours_size"], 1e9 * t_ours / ours_cells))
        print("  orthority 0.7.0 (oty exif):            %.2f s (%s), CPU %.2f s, peak RSS %.0f MB, "
              "%d × %d cells, %.0f ns per cell"
              % (t_theirs, ", ".join("%.2f" % t for t, _, _ in theirs),
                 statistics.median(c for _, _, c in theirs), max(m for _, m, _ in theirs),
                 *a["theirs_size"], 1e9 * t_theirs / theirs_cells))
        status = ("ok, stretch met" if ratio >= STRETCH_RATIO else "ok" if ratio >= TARGET_RATIO
                  else "BELOW TARGET")
        print("  DirectGeo %.2f× faster than orthority; target ≥ %.2f× (stretch %.1f×): %s"
              % (ratio, TARGET_RATIO, STRETCH_RATIO, status))
        print("  agreement: the orthophotos lie %.3f m apart on the ground (phase correlation, "
              "%d × %d common cells), median |Δ| %.0f DN; valid cells DirectGeo %.1f M, "
              "orthority %.1f M, both %.1f M"
              % (a["offset_m"], a["patch"], a["patch"], a["median_dn"], a["ours_valid"] / 1e6,
                 a["theirs_valid"] / 1e6, a["both"] / 1e6))
        ok &= ratio >= TARGET_RATIO
        times, diff = pixel_race(tmp, PIXEL_RUNS)
    (t_dg, lo_dg, hi_dg, info_dg), (t_oty, lo_oty, hi_oty, info_oty) = (
        times["directgeo"], times["orthority"])
    pixel_ratio = t_oty / t_dg
    print("1 M pixels → plane %.0f m below the camera, warm, in-process, %d alternating runs "
          "each, medians:" % (PLANE_BELOW_M, PIXEL_RUNS))
    print("  DirectGeo %.3f s (%.3f–%.3f), orthority %.3f s (%.3f–%.3f): DirectGeo %.2f× as "
          "fast; target ≥ %.1f×: %s"
          % (t_dg, lo_dg, hi_dg, t_oty, lo_oty, hi_oty, pixel_ratio, TARGET_PIXEL_RATIO,
             "ok" if pixel_ratio >= TARGET_PIXEL_RATIO else "SLOWER"))
    print("  ground points agree to %.4f m (median), %.3f m (99th percentile), %.3f m (max); "
          "projected back to their pixels: DirectGeo within %.1e px (max), orthority "
          "%.3f px (99th percentile), %.2f px (max)"
          % (float(__import__("numpy").median(diff)),
             float(__import__("numpy").percentile(diff, 99)), float(diff.max()),
             info_dg["roundtrip_px_max"], info_oty["roundtrip_px_p99"],
             info_oty["roundtrip_px_max"]))
    ok &= pixel_ratio >= TARGET_PIXEL_RATIO
    print("machine load after: %.2f" % load())
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
