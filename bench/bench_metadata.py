"""Benchmark: reading drone photo metadata (issue 7).

Writes 2000 DJI photos with photofactory's full DJI header (the Phantom 4
layout: fifty EXIF tags with maker note, interoperability IFD and a 10 kB
thumbnail, GPS; the full drone-dji XMP packet padded to 8 kB; an MPF
segment) and small pixel frames into a temporary folder, then times, in the
same run and with a warm file cache:

- ``core.metadata.read_photo`` over every photo (best of 3 passes);
- the ``directgeo:photometadata`` algorithm, in-process (QGIS started once,
  GeoPackage output) and end to end through ``qgis_process`` (its start-up
  included, as a batch user sees it);
- ``exiftool -fast2 -n -json <folder>`` (when installed), the reference;

and prints throughput and the ratio to exiftool.  It also checks that
photometadata's memory stays flat in the number of photos: the Python peak
(tracemalloc) for 500 and for 2000 photos may differ by the list of file
names only (``MAX_BYTES_PER_PHOTO``); features stream to the GeoPackage.

Targets: read_photo ≥ 1500 photos/s, photometadata ≤ 0.25 × exiftool's
time.  Run: ``.venv/bin/python bench/bench_metadata.py [COUNT]``.
"""

import os
import shutil
import subprocess
import sys
import tempfile
import time
import tracemalloc

import benchpath

sys.path.insert(0, os.path.join(benchpath.ROOT, "tools"))

from photofactory import PhotoSpec, header_segments, jpeg  # noqa: E402
from qgis_app import start_qgis  # noqa: E402

COUNT = 2000
TARGET_PHOTOS_PER_S = 1500.0
TARGET_RATIO_TO_EXIFTOOL = 0.25
MEMORY_SUBSET = 500
MAX_BYTES_PER_PHOTO = 512  # a path string and its list slot take about 150
DEWARP = (3657.02, 3650.62, -4.03, 23.1, -0.267098, 0.111977, 0.000924881, 0.0000882056,
          -0.0331614)
FRAME = (342, 228)  # pixels in the file (a resized copy of the 5472 × 3648 the metadata describe)


def survey_spec(i: int, side: int) -> PhotoSpec:
    """Photo ``i`` of a Phantom 4 RTK lawnmower survey, 40 m line spacing."""
    r, c = divmod(i, side)
    return PhotoSpec(
        width=FRAME[0], height=FRAME[1], exif_width=5472, exif_height=3648, dji_full=True,
        time="2019:04:11 11:%02d:%02d" % (i // 60 % 60, i % 60),
        lat=24.68 + r * 3.6e-4, lon=120.95 + c * 4e-4, abs_alt=186.57 + 0.01 * (i % 7),
        yaw=(92.9 if r % 2 else -87.1) + 0.1 * (i % 5), pitch=-90.0, roll=0.0,
        flight_yaw=92.8 if r % 2 else -87.2, dewarp=DEWARP, calibrated_focal_px=3666.666504,
        calibrated_center=(2736.0, 1824.0), rtk_flag=50, rtk_std=(0.00935, 0.0097, 0.02382))


def make_survey(folder: str, count: int) -> list:
    """Write ``count`` photos; they share the pixel part of the file."""
    pixels = jpeg(*FRAME)[2:]
    side = int(count ** 0.5) + 1
    paths = []
    for i in range(count):
        path = os.path.join(folder, "DJI_%04d.JPG" % (i + 1))
        with open(path, "wb") as fh:
            fh.write(b"\xff\xd8" + b"".join(header_segments(survey_spec(i, side))) + pixels)
        paths.append(path)
    return paths


def time_read_photo(paths, repeats=3) -> float:
    from directgeo.core.io.metadata import read_photo
    for path in paths:  # warm the file cache and the module
        read_photo(path)
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        for path in paths:
            read_photo(path)
        best = min(best, time.perf_counter() - start)
    return best


def run_photometadata(folder: str, out: str) -> dict:
    import processing
    from qgis.core import QgsProcessingContext, QgsProcessingFeedback
    return processing.run("directgeo:photometadata", {"INPUT": folder, "OUTPUT": out},
                          context=QgsProcessingContext(), feedback=QgsProcessingFeedback())


def time_photometadata(folder: str, tmp: str, count: int, repeats=2) -> float:
    best = float("inf")
    for k in range(repeats):
        out = os.path.join(tmp, "meta%d.gpkg" % k)
        start = time.perf_counter()
        result = run_photometadata(folder, out)
        best = min(best, time.perf_counter() - start)
        assert result["COUNT"] == count, result
    return best


def python_memory_peak(folder: str, out: str) -> int:
    """tracemalloc's peak (bytes) during one photometadata run."""
    tracemalloc.start()
    try:
        run_photometadata(folder, out)
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def qgis_process_command():
    for name in ("qgis_process.bin", "qgis_process"):  # Debian 12's wrapper is broken
        exe = shutil.which(name) or ("/usr/bin/" + name if os.path.exists("/usr/bin/" + name)
                                     else None)
        if exe:
            return exe
    return None


def time_qgis_process(folder: str, tmp: str):
    """End-to-end seconds of ``qgis_process run directgeo:photometadata``
    (start-up included), or None without qgis_process."""
    exe = qgis_process_command()
    if exe is None:
        return None
    env = dict(os.environ, QGIS_PLUGINPATH=benchpath.PLUGINS, QT_QPA_PLATFORM="offscreen",
               PROJ_DATA="/usr/share/proj",
               QGIS_CUSTOM_CONFIG_PATH=tempfile.mkdtemp(dir=tmp, prefix="profile-"))
    subprocess.run([exe, "plugins", "enable", "directgeo"], env=env, check=True,
                   capture_output=True)
    start = time.perf_counter()
    subprocess.run([exe, "run", "directgeo:photometadata", "--", "INPUT=%s" % folder,
                    "OUTPUT=%s" % os.path.join(tmp, "qp.gpkg")], env=env, check=True,
                   capture_output=True)
    return time.perf_counter() - start


def time_exiftool(folder: str):
    exe = shutil.which("exiftool")
    if exe is None:
        return None
    start = time.perf_counter()
    subprocess.run([exe, "-fast2", "-n", "-json", folder], check=True, capture_output=True)
    return time.perf_counter() - start


def main():
    count = int(sys.argv[1]) if len(sys.argv) > 1 else COUNT
    app, plugin = start_qgis()
    ok = True
    with tempfile.TemporaryDirectory() as tmp:
        folder = os.path.join(tmp, "photos")
        os.makedirs(folder)
        paths = make_survey(folder, count)
        subset = os.path.join(tmp, "subset")
        os.makedirs(subset)
        for path in paths[:MEMORY_SUBSET]:
            os.symlink(path, os.path.join(subset, os.path.basename(path)))
        size_kb = sum(os.path.getsize(p) for p in paths) / count / 1024
        print("%d DJI photos, %.0f kB each (header %.0f kB)" % (
            count, size_kb, len(b"".join(header_segments(survey_spec(0, 1)))) / 1024))

        read_s = time_read_photo(paths)
        rate = count / read_s
        ok &= rate >= TARGET_PHOTOS_PER_S
        print("read_photo:            %.3f s, %.0f photos/s (%.0f µs each); target ≥ %.0f: %s"
              % (read_s, rate, 1e6 * read_s / count, TARGET_PHOTOS_PER_S,
                 "ok" if rate >= TARGET_PHOTOS_PER_S else "UNDER TARGET"))

        alg_s = time_photometadata(folder, tmp, count)
        print("photometadata:         %.3f s, %.0f photos/s (in-process, GeoPackage)"
              % (alg_s, count / alg_s))
        qp_s = time_qgis_process(folder, tmp)
        if qp_s is not None:
            print("photometadata:         %.3f s via qgis_process (start-up included)" % qp_s)
        et_s = time_exiftool(folder)
        if et_s is None:
            print("exiftool:              not installed, no ratio")
        else:
            ratio = alg_s / et_s
            ok &= ratio <= TARGET_RATIO_TO_EXIFTOOL
            print("exiftool -fast2 -n -json: %.3f s, %.0f photos/s" % (et_s, count / et_s))
            print("ratio photometadata / exiftool: %.3f in-process%s; target ≤ %.2f: %s" % (
                ratio, ", %.3f via qgis_process" % (qp_s / et_s) if qp_s else "",
                TARGET_RATIO_TO_EXIFTOOL,
                "ok" if ratio <= TARGET_RATIO_TO_EXIFTOOL else "OVER TARGET"))

        small = python_memory_peak(subset, os.path.join(tmp, "mem_small.gpkg"))
        large = python_memory_peak(folder, os.path.join(tmp, "mem_large.gpkg"))
        per_photo = (large - small) / max(count - MEMORY_SUBSET, 1)
        flat = per_photo <= MAX_BYTES_PER_PHOTO
        ok &= flat
        print("photometadata Python memory peak: %.0f kB for %d photos, %.0f kB for %d "
              "(%.0f bytes per photo, the file list); target ≤ %d: %s"
              % (small / 1024, MEMORY_SUBSET, large / 1024, count, per_photo,
                 MAX_BYTES_PER_PHOTO, "flat" if flat else "GROWS WITH THE PHOTOS"))
    plugin.unload()
    app.exitQgis()
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
