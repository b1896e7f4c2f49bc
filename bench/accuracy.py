"""Accuracy of the rigorous calibration against independent truth.

Three scenarios (tests/scenarios.py): a virtual RTK nadir survey with four
reference footprints, a virtual oblique non-RTK flight over hills with
ground control points on five photos and the DEM, and the real Phantom 4
RTK frames of ../shared/data (leave one frame out, control points from the
SfM truth on the other three, the DSM as ground).  Errors are horizontal
ground errors of pixels of photos *not* used for the calibration.

Run: ``.venv/bin/python bench/accuracy.py`` (or ``make bench``);
``--draws N`` also repeats the real frames with N draws of control points
(seeds 0 … N−1) and prints the range of their figures.
"""

import os
import sys
import tempfile
from pathlib import Path

import numpy as np

import benchpath

import scenarios  # noqa: E402  (after benchpath)


def summary(name, cal, unc):
    return ("%-34s calibrated: median %.2f m, p90 %.2f m, p95 %.2f m | metadata only: median "
            "%.2f m | %.1f× better" % (name, np.median(cal), np.percentile(cal, 90),
                                      np.percentile(cal, 95), np.median(unc),
                                      np.median(unc) / np.median(cal)))


def draw_range(folder, draws):
    """The real frames' median, p90 and p95 over ``draws`` control-point draws."""
    figures = []
    for seed in range(draws):
        cal, _, _ = scenarios.p4rtk_leave_one_out(folder, seed=seed)
        figures.append((np.median(cal), np.percentile(cal, 90), np.percentile(cal, 95)))
    lo, hi = np.min(figures, axis=0), np.max(figures, axis=0)
    return ("%-34s over %d control-point draws: median %.2f–%.2f m, p90 %.2f–%.2f m, "
            "p95 %.2f–%.2f m" % ("real P4RTK", draws, lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]))


def main():
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        cal, unc, _ = scenarios.nadir_rtk_footprints(Path(tmp) / "a")
        rows.append(summary("RTK nadir, 4 footprints", cal, unc))
        cal, unc, _ = scenarios.oblique_hills_gcps(Path(tmp) / "b")
        rows.append(summary("oblique hills, GCPs on 5, DEM", cal, unc))
    folder = os.path.join(benchpath.SHARED_DATA, "p4rtk-oblique")
    if os.path.isdir(folder):
        cal, unc, _ = scenarios.p4rtk_leave_one_out(folder)
        rows.append(summary("real P4RTK, leave one frame out", cal, unc))
        draws = int(sys.argv[sys.argv.index("--draws") + 1]) if "--draws" in sys.argv else 0
        if draws:
            rows.append(draw_range(folder, draws))
    else:
        rows.append("real P4RTK: ../shared/data/p4rtk-oblique not present, skipped")
    print("\n".join(rows))


if __name__ == "__main__":
    main()
