"""Benchmark: `directgeo:georeference` of one 20 MP photo at its own ground
sample distance (a textured 5472 × 3648 JPEG with a DewarpData lens on the
ground plane), nadir and oblique (−60°, whose far edge makes the grid five
times the photo), and the oblique photo on a hilly DEM (40 m relief), where
every cell's ground comes from the DEM and hidden ground is masked (the
depth map of 512 rays across).  Target (issue 6): seconds, not minutes.
Run: ``.venv/bin/python bench/bench_georeference.py``.
"""

import os
import sys
import tempfile
import time

import benchpath
import numpy as np

sys.path.insert(0, os.path.join(benchpath.ROOT, "tools"))

from photofactory import PhotoSpec, write_photo  # noqa: E402
from qgis_app import start_qgis  # noqa: E402
from virtualdrone import hilly_dem, write_dem  # noqa: E402

DEWARP = (3657.02, 3650.62, -4.03, 23.1, -0.267098, 0.111977, 0.000924881, 0.0000882056,
          -0.0331614)
TARGET_S = 20.0


def main():
    app, plugin = start_qgis()
    import processing
    from osgeo import gdal
    worst = 0.0
    from directgeo.core.io import metadata
    from directgeo.core.rigorous import projection
    for label, pitch, hills in (("nadir", -90.0, False), ("oblique −60°", -60.0, False),
                                ("oblique −60° on a hilly DEM", -60.0, True)):
        with tempfile.TemporaryDirectory() as tmp:
            folder = os.path.join(tmp, "photos")
            os.makedirs(folder)
            rng = np.random.default_rng(0)
            grey = rng.integers(0, 256, (456, 684))  # one level per 8 × 8 block
            path = write_photo(os.path.join(folder, "DJI_0001.JPG"), PhotoSpec(
                width=5472, height=3648, grey=grey, dewarp=DEWARP, pitch=pitch, yaw=30.0))
            parameters = {"PHOTOS": folder, "GSD": 0, "OUTPUT": os.path.join(tmp, "tif")}
            if hills:
                model = projection.photo_model(metadata.read_photo(path))
                dem = hilly_dem(model.position[:2], size_m=2400.0,
                                base_z=model.position[2] - 100.0)
                parameters["DEM"] = write_dem(os.path.join(tmp, "dem.tif"), dem, model.epsg)
            start = time.perf_counter()
            result = processing.run("directgeo:georeference", parameters)
            elapsed = time.perf_counter() - start
            worst = max(worst, elapsed)
            tif = gdal.Open(os.path.join(tmp, "tif", "DJI_0001.tif"))
            cells = tif.RasterXSize * tif.RasterYSize
            print("georeference, 20 MP photo, %s, at its own GSD (%.1f cm): %.1f s for %d × %d "
                  "cells (%.1f M cells/s); target %.0f s: %s"
                  % (label, 100 * tif.GetGeoTransform()[1], elapsed, tif.RasterXSize,
                     tif.RasterYSize, cells / elapsed / 1e6, TARGET_S,
                     "ok" if elapsed <= TARGET_S else "TOO SLOW"))
            tif = None
            assert result["COUNT"] == 1
    plugin.unload()
    app.exitQgis()
    sys.exit(0 if worst <= TARGET_S else 1)


if __name__ == "__main__":
    main()
