"""Benchmark: the paper method's view search (steps III–IV) over 100
synthetic training samples.

The samples are made by the model itself: random nadir DJI metadata (yaw
anywhere, pitch −90…−88°, roll 0, 40–120 m above ground, a Mavic 3E frame)
and, as reference polygon, each photo's footprint under Table 6's view 1 (the
view under which a DJI nadir yaw turns the image about its axis), so views
survive.  Run from the repository root: ``.venv/bin/python bench/bench_paper.py``.
"""

import statistics
import sys
import time

import benchpath  # noqa: F401  (the plugin on the path)
import numpy as np

from directgeo.core import paper  # noqa: E402

BUDGET_S = 0.5


def synthetic_samples(rng, count):
    """``count`` primary bases and their footprints (UTM, (4, 2) each)."""
    view = paper.enumerate_views()[0]  # Table 6 no. 1, the first view enumerated
    bases, polygons = [], []
    for i in range(count):
        rel_alt_m = rng.uniform(40.0, 120.0)
        basis = paper.PrimaryBasis.from_values(
            lat_deg=29.8885 + rng.uniform(-0.01, 0.01), lon_deg=98.548 + rng.uniform(-0.01, 0.01),
            abs_alt_m=350.0 + rel_alt_m, rel_alt_m=rel_alt_m,
            yaw_deg=rng.uniform(-180.0, 180.0), pitch_deg=rng.uniform(-90.0, -88.0),
            roll_deg=0.0, width_px=5280, height_px=3956, focal_mm=12.29, focal35_mm=24.0,
            photo="synthetic_%03d" % i)
        cb = paper.calibrated_basis(basis, view, basis.t_x_rad, basis.t_y_rad)
        bases.append(basis)
        polygons.append(paper.footprint(cb)[:, :2])
    return bases, polygons


def time_call(func, repeats):
    """(best, median) wall time of ``repeats`` calls, and the last result."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = func()
        times.append(time.perf_counter() - start)
    return min(times), statistics.median(times), result


def main(count=100, repeats=7):
    bases, polygons = synthetic_samples(np.random.default_rng(2024), count)
    slow = False
    for label, d_values in (("7 d values", paper.D_VALUES_TABLE6),
                            ("9 d values", paper.D_VALUES_PAPER)):
        views = len(paper.enumerate_views(d_values))
        best, median, survivors = time_call(
            lambda d_values=d_values: paper.search_views(bases, polygons, d_values), repeats)
        slow |= median > BUDGET_S
        print("view search, %d samples, %d views (%s): best %.1f ms, median %.1f ms, "
              "%d survivors" % (count, views, label, best * 1e3, median * 1e3, len(survivors)))
    best, median, cal = time_call(lambda: paper.calibrate(bases, polygons), repeats)
    print("calibrate (search + formula (4), auto corner order): best %.1f ms, median %.1f ms, "
          "view %s, rmse %.2g m" % (best * 1e3, median * 1e3, cal.view, cal.rmse_m))
    print("budget %.1f s for the view search: %s" % (BUDGET_S, "exceeded" if slow else "ok"))
    return 1 if slow else 0


if __name__ == "__main__":
    sys.exit(main())
