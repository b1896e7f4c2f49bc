"""Benchmark: the rigorous calibration with 100 reference photos.

A virtual RTK nadir survey of 10 lines × 10 photos, every photo a reference
footprint (corners digitised to 0.3 m): the whole ``calibration.calibrate``
— 24 mountings × 2 yaw sources, parameter selection with per-photo random
effects, leave-one-out.  Target (issue 7): ≤ 2 s on a 2-core machine.
Run: ``.venv/bin/python bench/bench_calibration.py``.
"""

import sys
import tempfile
import time
from pathlib import Path

import benchpath  # noqa: F401
import numpy as np
from virtualdrone import Flight, make_flight

from directgeo.core.io import metadata
from directgeo.core.rigorous import calibration

TARGET_S = 2.0


def main():
    flight = Flight(boresight_deg=(0.8, -0.6, 0.5), focal_error=0.05, angle_noise_deg=0.05,
                    seed=3)
    drone = make_flight(flight, height_agl=100.0, pitch=-90.0, lines=10, per_line=10,
                        spacing_m=50.0)
    rng = np.random.default_rng(1)
    with tempfile.TemporaryDirectory() as tmp:
        metas = [metadata.read_photo(p) for p in drone.write_photos(Path(tmp))]
    observations = []
    for k, shot in enumerate(drone.shots):
        corners = drone.footprint_polygon(shot)
        corners[:, :2] += rng.normal(0.0, 0.3, (4, 2))
        observations.append(calibration.corner_observation(k, corners, flight.width,
                                                           flight.height))
    times = []
    for _ in range(3):
        start = time.perf_counter()
        result = calibration.calibrate(metas, observations, drone.epsg)
        times.append(time.perf_counter() - start)
    best = min(times)
    print("rigorous calibration, %d reference photos: best %.2f s, median %.2f s; fitted %s; "
          "leave-one-out RMS %.3f m; target %.1f s: %s"
          % (len(metas), best, sorted(times)[1], ", ".join(result.free), result.loo_rmse_m,
             TARGET_S, "ok" if best <= TARGET_S else "OVER BUDGET"))
    sys.exit(0 if best <= TARGET_S else 1)


if __name__ == "__main__":
    main()
