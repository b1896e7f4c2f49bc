"""Accuracy of the rigorous calibration against independent truth.

Three scenarios (tests/scenarios.py): a virtual RTK nadir survey with four
reference footprints, a virtual oblique non-RTK flight over hills with
ground control points on five photos and the DEM, and the real Phantom 4
RTK frames of ../shared/data (leave one frame out, control points from the
SfM truth on the other three, the DSM as ground).  Errors are horizontal
ground errors of pixels of photos *not* used for the calibration.

Run: ``.venv/bin/python bench/accuracy.py`` (or ``make bench``).
"""

import os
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
    else:
        rows.append("real P4RTK: ../shared/data/p4rtk-oblique not present, skipped")
    print("\n".join(rows))


if __name__ == "__main__":
    main()
