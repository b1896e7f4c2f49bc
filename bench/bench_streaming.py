"""Benchmark: `pixelstoground` streams (issue 20, part 4), end to end through
``qgis_process``, against the bare copy of the same rows through the same
kind of sink.

A CSV of ``photo,col,row`` rows over the four sample photos of
sample_data/paper (each row a random photo and pixel, seeded, so the photos
come interleaved as a real table's do) is written into a temporary folder at
1 M and 10 M rows.  Per size, alternating: ``native:createpointslayerfromtable``
(col, row as x, y: the same rows read from the same CSV and written as points
into a GeoPackage — the cost of the sink itself), then
``directgeo:pixelstoground`` (metadata plane, its error fields included, into
a GeoPackage).  Printed per run: wall time and peak RSS of the process; per
size the medians, the ratio and the targets; then how memory grows from the
smallest size to the largest.  With ``--groundtopixel`` also
``directgeo:groundtopixel`` on 1 M ground points (a GeoPackage of them made
by ``createpointslayerfromtable``) against the bare copy of those points
(``native:savefeatures``).

Targets: at every size the time of pixelstoground ≤ 1.5 × that of the bare
copy, peak RSS ≤ 1 GB; memory does not grow with the rows (peak RSS at the
largest size ≤ 1.25 × at the smallest, + 50 MB).
The machine's load (1-minute average) is printed before and after: it is
shared.  Run: ``.venv/bin/python bench/bench_streaming.py [--repeats N]
[--groundtopixel | --groundtopixel-only] [SIZES...]``.
"""

import argparse
import os
import sqlite3
import statistics
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SAMPLE = os.path.join(ROOT, "sample_data", "paper")
SIZES = (1_000_000, 10_000_000)
MAX_RATIO = 1.5  # pixelstoground's time / the bare copy's
MAX_RSS_MB = 1024.0
MAX_RSS_GROWTH = 1.25  # peak RSS at the largest size / at the smallest (+ 50 MB)
IMAGE_SIZE = (5280, 3956)  # the sample photos' pixels
GROUND_POINTS = 1_000_000

sys.path.insert(0, HERE)
from processes import qgis_env, qgis_process_binary, timed  # noqa: E402


def write_pixels(path, count, seed=20):
    """``count`` rows ``photo,col,row``: a random sample photo and pixel each."""
    names = sorted(os.path.splitext(f)[0] for f in os.listdir(SAMPLE)
                   if f.upper().endswith(".JPG"))
    rng = np.random.default_rng(seed)
    with open(path, "w", encoding="ascii") as out:
        out.write("photo,col,row\n")
        for start in range(0, count, 500_000):
            n = min(500_000, count - start)
            which = rng.integers(0, len(names), n)
            cols = rng.uniform(0, IMAGE_SIZE[0], n).round(1)
            rows = rng.uniform(0, IMAGE_SIZE[1], n).round(1)
            out.write("".join("%s,%s,%s\n" % (names[k], c, r)
                              for k, c, r in zip(which, cols.tolist(), rows.tolist())))


def run(exe, env, algorithm, params):
    """(seconds, peak RSS MB) of one qgis_process run."""
    command = [exe, "run", algorithm, "--"] + ["%s=%s" % kv for kv in params.items()]
    return timed(command, env)[:2]


def interleaved(exe, env, jobs, repeats):
    """Run the named jobs ``{name: (algorithm, params, output)}`` alternating,
    ``repeats`` times each; {name: [(seconds, MB), ...]}."""
    results = {name: [] for name in jobs}
    for _ in range(repeats):
        for name, (algorithm, params, output) in jobs.items():
            if os.path.exists(output):
                os.remove(output)
            results[name].append(run(exe, env, algorithm, params))
            print("  %-16s %7.2f s, peak RSS %5.0f MB" % ((name,) + results[name][-1]),
                  flush=True)
    return results


def medians(runs):
    return statistics.median(r[0] for r in runs), statistics.median(r[1] for r in runs)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("sizes", nargs="*", type=int, default=list(SIZES))
    parser.add_argument("--repeats", type=int, default=0,
                        help="runs of each per size (default 2 up to 2 M rows, else 1)")
    parser.add_argument("--groundtopixel", action="store_true",
                        help="also groundtopixel on %d points" % GROUND_POINTS)
    parser.add_argument("--groundtopixel-only", action="store_true",
                        help="groundtopixel only")
    args = parser.parse_args()
    exe = qgis_process_binary()
    if exe is None:
        print("qgis_process is not installed: skipped")
        return
    env = qgis_env(os.path.join(ROOT, ".build", "plugins"))
    subprocess.run([exe, "plugins", "enable", "directgeo"], env=env, capture_output=True,
                   check=True)
    print("machine load before: %.2f (1-minute average, %d cores); CSV rows over the %s "
          "photos, warm file cache" % (os.getloadavg()[0], os.cpu_count(), SAMPLE), flush=True)
    ok = True
    peaks = {}
    with tempfile.TemporaryDirectory(prefix="directgeo-bench-stream-") as tmp:
        for count in [] if args.groundtopixel_only else args.sizes:
            csv = os.path.join(tmp, "pixels%d.csv" % count)
            write_pixels(csv, count)
            bare = os.path.join(tmp, "bare.gpkg")
            ground = os.path.join(tmp, "ground.gpkg")
            jobs = {
                "bare copy": ("native:createpointslayerfromtable",
                              {"INPUT": csv, "XFIELD": "col", "YFIELD": "row",
                               "TARGET_CRS": "EPSG:32647", "OUTPUT": bare}, bare),
                "pixelstoground": ("directgeo:pixelstoground",
                                   {"PHOTOS": SAMPLE, "PIXELS": csv, "KNOWN": 0,
                                    "OUTPUT": ground}, ground),
            }
            repeats = args.repeats or (2 if count <= 2_000_000 else 1)
            print("%d rows (%d alternating runs each):" % (count, repeats), flush=True)
            results = interleaved(exe, env, jobs, repeats)
            os.remove(csv)
            (t_bare, m_bare), (t_ours, m_ours) = (medians(results[n]) for n in jobs)
            peaks[count] = m_ours
            ratio = t_ours / t_bare
            print("%9d rows: pixelstoground %.2f s (%.1f s per million, peak RSS %.0f MB), bare "
                  "copy %.2f s (%.0f MB): %.2f× the bare copy; targets ≤ %.1f×, ≤ %.0f MB: %s"
                  % (count, t_ours, 1e6 * t_ours / count, m_ours, t_bare, m_bare, ratio,
                     MAX_RATIO, MAX_RSS_MB,
                     "ok" if ratio <= MAX_RATIO and m_ours <= MAX_RSS_MB else "MISSED"),
                  flush=True)
            ok &= ratio <= MAX_RATIO and m_ours <= MAX_RSS_MB
        if len(peaks) > 1:
            low, high = min(peaks), max(peaks)
            grows = peaks[high] > MAX_RSS_GROWTH * peaks[low] + 50.0
            print("peak RSS %.0f MB at %d rows, %.0f MB at %d rows (%.1f bytes per extra row); "
                  "target: flat (≤ %.2f× + 50 MB): %s"
                  % (peaks[low], low, peaks[high], high,
                     1048576.0 * (peaks[high] - peaks[low]) / (high - low), MAX_RSS_GROWTH,
                     "GROWS" if grows else "ok"))
            ok &= not grows
        if args.groundtopixel or args.groundtopixel_only:
            ok &= bench_groundtopixel(exe, env, tmp, args.repeats or 2)
    print("machine load after: %.2f" % os.getloadavg()[0])
    sys.exit(0 if ok else 1)


def bench_groundtopixel(exe, env, tmp, repeats):
    """groundtopixel on GROUND_POINTS points scattered over the sample photos'
    ground (each seen by about one photo), against ``native:savefeatures`` of
    the same points into a GeoPackage."""
    sys.path.insert(0, os.path.join(ROOT, "tests"))
    import pluginpath  # noqa: F401  (imports the plugin as directgeo)

    from directgeo.core.io.metadata import read_photo

    metas = [read_photo(os.path.join(SAMPLE, f)) for f in sorted(os.listdir(SAMPLE))
             if f.upper().endswith(".JPG")]
    lon = np.array([m.lon for m in metas])
    lat = np.array([m.lat for m in metas])
    rng = np.random.default_rng(6)
    k = rng.integers(0, len(metas), GROUND_POINTS)
    csv = os.path.join(tmp, "ground.csv")
    with open(csv, "w", encoding="ascii") as out:
        out.write("id,lon,lat\n")
        dlon = rng.uniform(-8e-4, 8e-4, GROUND_POINTS) + lon[k]
        dlat = rng.uniform(-6e-4, 6e-4, GROUND_POINTS) + lat[k]
        out.write("".join("%d,%.7f,%.7f\n" % (i, x, y)
                          for i, (x, y) in enumerate(zip(dlon.tolist(), dlat.tolist()))))
    points = os.path.join(tmp, "points.gpkg")
    run(exe, env, "native:createpointslayerfromtable",
        {"INPUT": csv, "XFIELD": "lon", "YFIELD": "lat", "TARGET_CRS": "EPSG:4326",
         "OUTPUT": points})
    bare = os.path.join(tmp, "points_copy.gpkg")
    pixels = os.path.join(tmp, "pixels.gpkg")
    jobs = {"bare copy": ("native:savefeatures", {"INPUT": points, "OUTPUT": bare}, bare),
            "groundtopixel": ("directgeo:groundtopixel",
                              {"INPUT": points, "PHOTOS": SAMPLE, "OUTPUT": pixels}, pixels)}
    print("groundtopixel, %d ground points (%d alternating runs each):"
          % (GROUND_POINTS, repeats), flush=True)
    results = interleaved(exe, env, jobs, repeats)
    (t_bare, m_bare), (t_ours, m_ours) = (medians(results[n]) for n in jobs)
    ratio = t_ours / t_bare
    con = sqlite3.connect(pixels)
    rows = con.execute("select count(*) from pixels").fetchone()[0]  # the layer of pixels.gpkg
    con.close()
    met = ratio <= MAX_RATIO and m_ours <= MAX_RSS_MB
    print("%9d points: groundtopixel %.2f s (%d rows written, peak RSS %.0f MB), bare copy "
          "%.2f s (%.0f MB): %.2f× the bare copy; targets ≤ %.1f×, ≤ %.0f MB: %s"
          % (GROUND_POINTS, t_ours, rows, m_ours, t_bare, m_bare, ratio, MAX_RATIO, MAX_RSS_MB,
             "ok" if met else "MISSED"), flush=True)
    return met


if __name__ == "__main__":
    main()
