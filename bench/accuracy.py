"""Accuracy of the rigorous calibration against independent truth.

Three scenarios (tests/scenarios.py): a virtual RTK nadir survey with four
reference footprints, a virtual oblique non-RTK flight over hills with
ground control points on five photos and the DEM, and the real Phantom 4
RTK frames of ../shared/data (leave one frame out, control points from the
SfM truth on the other three, the DSM as ground).  Errors are horizontal
ground errors of pixels of photos *not* used for the calibration.

Run: ``.venv/bin/python bench/accuracy.py`` (or ``make bench``);
``--draws N`` also repeats each scenario with seeds 0 … N−1 — new virtual
flights (their noise, the digitising, the control points), new control
point draws on the real frames — and prints the range of the figures and
how many draws met the issue's targets.
"""

import os
import sys
import tempfile
from pathlib import Path

import benchpath
import numpy as np
import scenarios  # noqa: E402  (after benchpath)


def summary(name, cal, unc):
    return ("%-34s calibrated: median %.2f m, p90 %.2f m, p95 %.2f m | metadata only: median "
            "%.2f m | %.1f× better" % (name, np.median(cal), np.percentile(cal, 90),
                                      np.percentile(cal, 95), np.median(unc),
                                      np.median(unc) / np.median(cal)))


def draw_range(name, target, run, draws):
    """The figures of ``run(seed)`` → (calibrated, metadata errors) over
    seeds 0 … ``draws``−1: their ranges, and how many met ``target`` (a key
    of ``scenarios.TARGETS``)."""
    median, q, q_max, ratio_min = scenarios.TARGETS[target]
    figures, met = [], 0
    for seed in range(draws):
        cal, unc = run(seed)[:2]
        figures.append((np.median(cal), np.percentile(cal, q), np.median(unc) / np.median(cal)))
        met += all(scenarios.meets(target, cal, unc).values())
    f = np.array(figures)
    return ("%-34s over %d draws: median %.2f–%.2f m, p%d %.2f–%.2f m, %.1f–%.1f× | "
            "targets (≤ %.2f m, p%d ≤ %.1f m, ≥ %.0f×) met by %d of %d"
            % (name, draws, f[:, 0].min(), f[:, 0].max(), q, f[:, 1].min(), f[:, 1].max(),
               f[:, 2].min(), f[:, 2].max(), median, q, q_max, ratio_min, met, draws))


def main():
    draws = int(sys.argv[sys.argv.index("--draws") + 1]) if "--draws" in sys.argv else 0
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        virtual = (("RTK nadir, 4 footprints", "nadir", scenarios.nadir_rtk_footprints),
                   ("oblique hills, GCPs on 5, DEM", "hills", scenarios.oblique_hills_gcps))
        for name, key, scenario in virtual:
            cal, unc, _ = scenario(Path(tmp) / key)
            rows.append(summary(name, cal, unc))
            if draws:
                rows.append(draw_range(name, key, lambda seed, key=key, scenario=scenario: scenario(
                    Path(tmp) / ("%s-%d" % (key, seed)), seed=seed), draws))
    folder = os.path.join(benchpath.SHARED_DATA, "p4rtk-oblique")
    if os.path.isdir(folder):
        cal, unc, _ = scenarios.p4rtk_leave_one_out(folder)
        rows.append(summary("real P4RTK, leave one frame out", cal, unc))
        if draws:
            rows.append(draw_range("real P4RTK", "p4rtk", lambda seed:
                                   scenarios.p4rtk_leave_one_out(folder, seed=seed), draws))
    else:
        rows.append("real P4RTK: ../shared/data/p4rtk-oblique not present, skipped")
    print("\n".join(rows))


if __name__ == "__main__":
    main()
