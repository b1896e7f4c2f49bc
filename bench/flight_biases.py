"""How the rigorous calibration's flight-bias tests behave, on virtual
oblique RTK flights (``scenarios.lean_flight_drone``: the aircraft leans
σ 10° at 7 m/s, boresight (0.3, −0.4, 0.2)°) with and without the biases.

For each per-photo attitude noise, set of biases and number of reference
photos (12 GCPs each), over several flights and reference choices: how
often the attitude group (level tilt, gimbal follow) and the time offset
pass their Wald test, and the held-out photos' horizontal error (median,
p90) against the metadata's.  On flights without biases the admission rate
is the tests' real false-alarm rate: the photos' attitude σ is estimated
from few photos, so with two or three it runs above the nominal 5 %.

The a-priori σ of the photos' attitude counts as ``adjustment.PRIOR_DOF``
photos in their estimate; give other weights on the command line to see
what it does (``flight_biases.py 0 1 3``: 0 is the data alone), and
``--chi2`` to bound the tests by χ², as if that σ were known, instead of
by F with the degrees of freedom it has (``adjustment.scale_dof``).

Run: ``.venv/bin/python bench/flight_biases.py`` (or ``make bench``); about
two minutes per weight.
"""

import math
import sys
import tempfile
from pathlib import Path

import benchpath  # noqa: F401  (the plugin and the test helpers on the path)
import numpy as np
import scenarios  # noqa: E402

from directgeo.core.rigorous import adjustment, calibration  # noqa: E402

BIASES = {
    "none": {},
    "time offset 50 ms": {"time_offset_s": 0.05},
    "all three": {"level_tilt_deg": (-0.7, -0.4), "gimbal_follow": 0.04,
                  "time_offset_s": 0.05},
}
# Reference photos by count: lines alternate heading (0°, 180°), six a line.
REFERENCES = {2: [(0, 10), (3, 14)], 3: [(0, 7, 14), (3, 10, 20)],
              6: [(0, 3, 7, 10, 14, 20)]}
NOISES_DEG = (0.1, 0.4)
FLIGHTS = 4


def main():
    args = sys.argv[1:]
    chi2 = "--chi2" in args
    if chi2:
        calibration.scale_dof = lambda *_: math.inf  # the comparison: σ taken as known
    weights = [float(a) for a in args if a != "--chi2"] or [adjustment.PRIOR_DOF]
    for weight in weights:
        adjustment.PRIOR_DOF = weight  # read by each solve
        print("a-priori attitude σ worth %g photos, tests bounded by %s"
              % (weight, "χ²" if chi2 else "F"))
        table()


def table():
    print("%-5s %-18s %4s | %-9s %-9s | calibrated median / p90 | metadata median"
          % ("noise", "biases", "refs", "attitude", "time"))
    with tempfile.TemporaryDirectory() as tmp:
        for noise in NOISES_DEG:
            for label, biases in BIASES.items():
                runs = {n: [] for n in REFERENCES}
                for seed in range(FLIGHTS):
                    drone = scenarios.lean_flight_drone(angle_noise_deg=noise, seed=300 + seed,
                                                        **biases)
                    metas = scenarios.read_photos(drone, Path(tmp) / ("%g-%s-%d" % (
                        noise, label.replace(" ", "_"), seed)))
                    for n, sets in REFERENCES.items():
                        for ref in sets:
                            rng = np.random.default_rng(seed)
                            result = calibration.calibrate(
                                [metas[i] for i in ref],
                                scenarios.gcp_observations(drone, ref, rng, per_photo=12),
                                drone.epsg, ground=drone.ground, leave_one_out=False)
                            cal, unc = scenarios.held_out_errors(
                                drone, metas, ref, result.correction, drone.ground)
                            runs[n].append((result.free, cal, unc))
                for n, done in runs.items():
                    cal = np.concatenate([c for _, c, _ in done])
                    unc = np.concatenate([u for _, _, u in done])
                    attitude = sum("gimbal_follow" in f or "level_east_rad" in f
                                   for f, _, _ in done)
                    time = sum("time_offset_s" in f for f, _, _ in done)
                    print("%-5s %-18s %4d | %3d / %-3d %3d / %-3d | %6.2f m / %5.2f m       "
                          "| %6.2f m" % ("%g°" % noise, label, n, attitude, len(done), time,
                                         len(done), np.median(cal), np.percentile(cal, 90),
                                         np.median(unc)), flush=True)


if __name__ == "__main__":
    main()
