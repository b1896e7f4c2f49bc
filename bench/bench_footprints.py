"""Benchmark: `directgeo:footprints` on 2000 and 10 000 DJI photos, metadata
reading included (the whole algorithm, in-process QGIS, GeoPackage output).

Targets (issue 7): 2000 photos ≤ 4 s, 10 000 photos ≤ 20 s on a 2-core
machine with a warm file cache.  Run: ``.venv/bin/python bench/bench_footprints.py``.
"""

import os
import sys
import tempfile
import time

import benchpath

sys.path.insert(0, os.path.join(benchpath.ROOT, "tools"))

from photofactory import PhotoSpec, write_photo  # noqa: E402
from qgis_app import start_qgis  # noqa: E402

DEWARP = (3657.02, 3650.62, -4.03, 23.1, -0.267098, 0.111977, 0.000924881, 0.0000882056,
          -0.0331614)
TARGETS_S = {2000: 4.0, 10000: 20.0}


def make_survey(folder, count):
    """``count`` Phantom 4 RTK style photos on a grid (full DJI XMP, EXIF GPS;
    small pixel frames, the metadata describing the full 5472 × 3648)."""
    side = int(count ** 0.5) + 1
    for i in range(count):
        r, c = divmod(i, side)
        spec = PhotoSpec(width=72, height=48, exif_width=5472, exif_height=3648,
                         lat=24.68 + r * 4e-4, lon=120.95 + c * 4e-4,
                         yaw=(0.0 if r % 2 else 180.0) + 0.3, pitch=-90.0, roll=0.0,
                         dewarp=DEWARP, calibrated_focal_px=3666.67,
                         calibrated_center=(2736.0, 1824.0), rtk_flag=50,
                         rtk_std=(0.01, 0.01, 0.02))
        write_photo(os.path.join(folder, "DJI_%05d.JPG" % i), spec)


def main():
    app, plugin = start_qgis()
    import processing
    from qgis.core import QgsProcessingFeedback
    ok = True
    for count, target in TARGETS_S.items():
        with tempfile.TemporaryDirectory() as tmp:
            folder = os.path.join(tmp, "photos")
            os.makedirs(folder)
            make_survey(folder, count)
            out = os.path.join(tmp, "fp.gpkg")
            processing.run("directgeo:footprints", {"PHOTOS": folder, "OUTPUT": out + ".warm"},
                           feedback=QgsProcessingFeedback())  # warm the file cache
            start = time.perf_counter()
            result = processing.run("directgeo:footprints", {"PHOTOS": folder, "OUTPUT": out},
                                    feedback=QgsProcessingFeedback())
            elapsed = time.perf_counter() - start
        status = "ok" if elapsed <= target else "OVER BUDGET"
        ok &= elapsed <= target
        print("footprints, %5d photos: %.2f s (%.0f photos/s), %d written; target %.0f s: %s"
              % (count, elapsed, count / elapsed, result["COUNT"], target, status))
    plugin.unload()
    app.exitQgis()
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
