"""Benchmark: how `photometadata` and `footprints` grow with the number of
photos (issue 20), end to end through ``qgis_process`` (its start-up
included, as a batch user sees it).

The photos are hard links of the four real DJI photos of
sample_data/paper, repeated under new names into a temporary folder of
1 000, 10 000 and 20 000 photos (a hard link is the same bytes: the file
cache holds four photos' worth, so this measures a *warm* cache).  Per size
one untimed run warms the start-up, then the timed run; printed: wall
time, peak RSS of the process, the time and memory per photo, and the
growth from the first size to the last (1.0 = linear).  Memory per photo
is the slope of peak RSS between the smallest and the largest size, in KB.
Beside the wall time, the CPU time of the process (user + system): on a
machine shared with other work the wall time follows the others' load, the
CPU time much less so — the growth is also given in CPU time.

``--against FOLDER`` times another build of the plugin too (a folder
holding a ``directgeo`` plugin folder, e.g. an older commit's
``git archive``), alternating with this one run by run, so a change is
measured before and after under the same load.

Targets: 20 000 photos in ≤ 12 s (photometadata) and ≤ 15 s (footprints);
growth close to linear (the time of one more photo between 10 000 and
20 000 ≤ 1.25 × between 1 000 and 10 000).
The machine's load (1-minute average) is printed: it is shared.
Run: ``.venv/bin/python bench/bench_scaling.py [--against FOLDER] [SIZES...]``.
"""

import os
import shutil
import subprocess
import sys
import tempfile

from processes import qgis_env, qgis_process_binary, timed

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SAMPLE = os.path.join(ROOT, "sample_data", "paper")
SIZES = (1000, 10000, 20000)
TARGETS_S = {"photometadata": 12.0, "footprints": 15.0}  # at the largest size
MAX_GROWTH = 1.25  # time of one more photo at the top of the range / at the bottom


def linked_folder(folder, count):
    """``count`` hard links of the sample photos, named as a survey's."""
    os.makedirs(folder)
    photos = sorted(f for f in os.listdir(SAMPLE) if f.upper().endswith(".JPG"))
    for i in range(count):
        os.link(os.path.join(SAMPLE, photos[i % len(photos)]),
                os.path.join(folder, "DJI_%05d.JPG" % i))


def run(exe, env, algorithm, folder, out):
    """(seconds, peak RSS MB, CPU seconds) of one qgis_process run."""
    photos = "INPUT" if algorithm == "photometadata" else "PHOTOS"  # the parameters' names
    command = [exe, "run", "directgeo:" + algorithm, "--", "%s=%s" % (photos, folder),
               "OUTPUT=" + out]
    return timed(command, env)


def growth(t, sizes):
    """The cost of one more photo (start-up taken out) at the top of the
    range against the bottom: 1.0 is linear growth."""
    low, mid, last = sorted(sizes)[0], sorted(sizes)[1], max(sizes)
    return ((t[last] - t[mid]) / (last - mid)) / ((t[mid] - t[low]) / (mid - low))


def report(label, results, sizes):
    """Print one build's figures; True when it meets the targets."""
    ok = True
    for name, target in TARGETS_S.items():
        for count, (seconds, rss, cpu) in sorted(results[name].items()):
            print("%s%-13s %6d photos: %6.2f s (%.3f ms per photo; CPU %.2f s), peak RSS %5.0f MB"
                  % (label, name, count, seconds, 1e3 * seconds / count, cpu, rss))
        first, last = min(sizes), max(sizes)
        kb_per_photo = 1024.0 * (results[name][last][1] - results[name][first][1]) / (last - first)
        print("%s%-13s memory per photo %.1f KB (slope of peak RSS from %d to %d photos)"
              % (label, name, kb_per_photo, first, last))
        if len(sizes) >= 3:
            low, mid = sorted(sizes)[:2]
            wall = growth({k: v[0] for k, v in results[name].items()}, sizes)
            cpu = growth({k: v[2] for k, v in results[name].items()}, sizes)
            print("%s%-13s time per extra photo, %d→%d against %d→%d: %.2f in wall time, %.2f in "
                  "CPU time (1.0 = linear; target ≤ %.2f): %s"
                  % (label, name, mid, last, low, mid, wall, cpu, MAX_GROWTH,
                     "ok" if wall <= MAX_GROWTH else "GROWS FASTER"))
            ok &= wall <= MAX_GROWTH
        if last == SIZES[-1]:
            seconds = results[name][last][0]
            print("%s%-13s %d photos: %.2f s; target ≤ %.0f s: %s"
                  % (label, name, last, seconds, target, "ok" if seconds <= target else "TOO SLOW"))
            ok &= seconds <= target
    return ok


def main():
    exe = qgis_process_binary()
    if exe is None:
        print("qgis_process is not installed: skipped")
        return
    args = sys.argv[1:]
    builds = {"": os.path.join(ROOT, ".build", "plugins")}
    if args[:1] == ["--against"]:
        builds["against: "] = os.path.abspath(args[1])
        args = args[2:]
    sizes = tuple(int(a) for a in args) or SIZES
    envs = {label: qgis_env(plugins) for label, plugins in builds.items()}
    for env in envs.values():
        subprocess.run([exe, "plugins", "enable", "directgeo"], env=env, capture_output=True,
                       check=True)
    print("machine load before: %.2f (1-minute average, %d cores); photos: hard links of the "
          "%s samples, warm file cache" % (os.getloadavg()[0], os.cpu_count(), SAMPLE))
    results = {label: {name: {} for name in TARGETS_S} for label in builds}
    with tempfile.TemporaryDirectory() as tmp:
        for count in sizes:
            folder = os.path.join(tmp, "photos%d" % count)
            linked_folder(folder, count)
            for name in TARGETS_S:
                for label, env in envs.items():  # alternating, under the same load
                    run(exe, env, name, folder, os.path.join(tmp, "warm.gpkg"))
                    results[label][name][count] = run(
                        exe, env, name, folder, os.path.join(tmp, "%s%d.gpkg" % (name, count)))
            shutil.rmtree(folder)
    ok = True
    for label in builds:
        met = report(label, results[label], sizes)
        if not label:  # the other build's misses are its own
            ok = met
    print("machine load after: %.2f" % os.getloadavg()[0])
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
