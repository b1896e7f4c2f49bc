"""Are DirectGeo's error bars honest?  Coverage, sharpness and cost of the
95 % horizontal radius (``err_h95_m``, core.rigorous.uncertainty).

Virtual flights (tests/virtualdrone.py), two geometries — an RTK nadir
survey 100 m over flat ground (4 reference footprints digitised to 0.3 m),
an oblique (−50°) GNSS-only flight 100 m over hills (control points on 5
photos, clicked to 1 px; the DEM) — each flown ``--flights`` times (200)
with its errors drawn afresh from the distributions below, which are the
a-priori σ of core.rigorous.uncertainty (their sources are written there
and in README "Error bars"):

- boresight N(0, 0.3°) per camera axis; 35 mm focal N(0, 2.5 %) off,
  principal point N(0, 20 px) per axis, k1 N(0, 0.01);
- each photo's own attitude N(0, (0.5°, 0.5°, 1.0°)) about east, north, up
  (grid frame);
- positions: RTK N(0, the σ the drone writes: 1, 1, 2 cm) and the flight's
  base N(0, 1.06 m) per horizontal axis (its vertical cancels on the
  metadata plane); GNSS a flight bias and a per-photo noise, each
  N(0, σ/√2), σ = 2.1 m horizontal and 3.6 m vertical;
- the DEM: the true one plus a constant N(0, 1 m) (DEM_SIGMA's default);
- the pixel: the one asked for N(0, 0.5 px) from where the point is.

On each flight every photo not used for calibration gets one pixel, the
same pixel (drawn once per photo) on every flight: uniform within the
image less a 5 % margin.  Each is mapped from the metadata alone and under
the calibration; its horizontal error against the truth is compared with
its predicted 95 % radius.

- *Coverage*: the fraction of errors inside their radius, with a 95 %
  Wilson interval (the photos of one flight share its errors, so the
  samples are nearly, not quite, independent: the interval with whole
  flights resampled is printed beside it).  Target: the Wilson interval
  holds 95 % and lies within [90 %, 98 %].
- *Sharpness*: per pixel, the median predicted radius over the flights
  against the 95th percentile of its errors over the flights; the median
  of that ratio over the pixels.  Target [0.8, 1.5].

The metadata-only cases draw their errors from the very distributions the
a-priori σ state, so they test the propagation (its linearisation, slope,
the 2 × 2 radius), not the sources; the calibrated cases test what the
calibration says of itself.  The real Phantom 4 RTK frames (leave one frame
out, 12 SfM control points on each of the other three, the DSM) are
reported beside: four frames cannot gate, but they are the one test of the
sources against the world.

Cost: pixel → ground with and without the error fields, interleaved.

Run: ``.venv/bin/python bench/uncertainty.py [--flights N] [--cases nadir,hills]``
(part of ``make bench``); exits non-zero when a virtual case misses its
targets.
"""

import math
import os
import sys
import tempfile
import time
from multiprocessing import Pool
from pathlib import Path

import benchpath
import numpy as np
import scenarios  # noqa: E402  (after benchpath)
from virtualdrone import Flight, VirtualDrone, make_flight

from directgeo.core import mapping
from directgeo.core.codes import Ground
from directgeo.core.geometry import rotation, terrain
from directgeo.core.io.calibration_file import FORMAT, camera_of, validate
from directgeo.core.rigorous import calibration, uncertainty

Z95 = 1.959964
MARGIN = 0.05
PIXEL_SIGMA_PX = 0.5


class PerturbedDrone(VirtualDrone):
    """A virtual drone whose true cameras are also turned by each photo's
    own small rotation ``own_rad[name]`` (grid frame, on the left), which
    the metadata do not know."""

    own_rad: dict = None

    def true_model(self, shot):
        model = super().true_model(shot)
        turn = rotation.small_rotation(self.own_rad[shot.name])
        return type(model)(photo=model.photo, epsg=model.epsg, position=model.position,
                           R_enu_from_cam=turn @ model.R_enu_from_cam,
                           intrinsics=model.intrinsics)


def draw_flight(case, seed):
    """A virtual flight of ``case`` ("nadir" or "hills") with errors drawn
    from the module's distributions."""
    rng = np.random.default_rng(seed)
    common = dict(boresight_deg=tuple(rng.normal(0.0, 0.3, 3)),
                  focal_error=float(rng.normal(0.0, uncertainty.INTERIOR_SIGMA["focal35"][0])),
                  true_pp=tuple(rng.normal(0.0, 20.0, 2)),
                  true_lens=(float(rng.normal(0.0, 0.01)), 0.0, 0.0, 0.0, 0.0), seed=seed)
    if case == "nadir":
        base = tuple(rng.normal(0.0, uncertainty.RTK_FRAME_HORIZONTAL_SIGMA_M, 2))
        flight = Flight(rtk=True, gps_noise_m=0.01, gps_bias_m=base, alt_noise_m=0.02,
                        **common)
        drone = make_flight(flight, height_agl=100.0, pitch=-90.0, lines=4, per_line=6,
                            spacing_m=60.0)
    else:
        h = uncertainty.GNSS_HORIZONTAL_SIGMA_M / math.sqrt(2.0)
        v = uncertainty.GNSS_VERTICAL_SIGMA_M / math.sqrt(2.0)
        flight = Flight(rtk=False, gps_noise_m=h, gps_bias_m=tuple(rng.normal(0.0, h, 2)),
                        alt_bias_m=float(rng.normal(0.0, v)), alt_noise_m=v, **common)
        drone = make_flight(flight, height_agl=100.0, pitch=-50.0, lines=4, per_line=6,
                            spacing_m=70.0, hilly=True)
    sigma = np.array(uncertainty.PHOTO_ATTITUDE_SIGMA_RAD)
    own = {s.name: rng.normal(0.0, 1.0, 3) * sigma for s in drone.shots}
    perturbed = PerturbedDrone(flight=drone.flight, ground=drone.ground, shots=drone.shots,
                               epsg=drone.epsg)
    perturbed.own_rad = own
    return perturbed, rng


def pixels_of(case, n_photos, width, height):
    """The one pixel per photo, the same on every flight."""
    rng = np.random.default_rng(1000 + len(case))
    col = rng.uniform(MARGIN * width, (1 - MARGIN) * width, n_photos)
    row = rng.uniform(MARGIN * height, (1 - MARGIN) * height, n_photos)
    return col, row


REFERENCES = {"nadir": [1, 8, 15, 22], "hills": [0, 5, 9, 14, 20]}


def calibrated_flight(case, seed, folder):
    """A flight of ``case`` drawn afresh (``draw_flight``) and calibrated on
    its references: (drone, rng — drawn on from here —, metas, reference
    indices, calibration result, the ground its pixels are mapped on, the
    calibration document)."""
    drone, rng = draw_flight(case, seed)
    metas = scenarios.read_photos(drone, Path(folder) / ("%s-%d" % (case, seed)))
    ref = REFERENCES[case]
    if case == "nadir":
        obs = []
        for k, i in enumerate(ref):
            corners = drone.footprint_polygon(drone.shots[i])
            corners[:, :2] += rng.normal(0.0, 0.3, (4, 2))
            obs.append(calibration.corner_observation(k, corners, drone.flight.width,
                                                      drone.flight.height))
        result = calibration.calibrate([metas[i] for i in ref], obs, drone.epsg,
                                       leave_one_out=False)
        ground = mapping.GroundSpec(Ground.PLANE)
    else:
        obs = scenarios.gcp_observations(drone, ref, rng, pixel_noise=1.0)
        result = calibration.calibrate([metas[i] for i in ref], obs, drone.epsg,
                                       ground=drone.ground, leave_one_out=False)
        dem = drone.ground
        offset = float(rng.normal(0.0, uncertainty.DEFAULT_DEM_SIGMA_M))
        ground = mapping.GroundSpec(Ground.DEM, dem=terrain.Dem(dem.heights + offset, dem.x0,
                                                                dem.y0, dem.dx, dem.dy))
    doc = dict(result.to_doc(), camera=camera_of(metas[0]), format=FORMAT)
    validate(doc)  # what a calibration file would hold
    return drone, rng, metas, ref, result, ground, doc


def one_flight(args):
    """(flight, photo index, predicted metadata r95, its error, predicted
    calibrated r95, its error) rows of one flight."""
    case, seed, folder = args
    drone, rng, metas, ref, _, ground, doc = calibrated_flight(case, seed, folder)
    col, row = pixels_of(case, len(metas), drone.flight.width, drone.flight.height)
    rows = []
    for i, meta in enumerate(metas):
        if i in ref:
            continue
        truth, ok_t, _ = drone.true_ground_points(drone.shots[i], [col[i]], [row[i]])
        asked = (col[i] + rng.normal(0.0, PIXEL_SIGMA_PX), row[i] + rng.normal(0.0, PIXEL_SIGMA_PX))
        row_out = [seed, i]
        for d in (None, doc):
            mapper = mapping.mapper_for(meta, d, ground, drone.epsg)
            point, ok, _ = mapper.pixel_to_ground([asked[0]], [asked[1]])
            e = mapping.ground_errors(mapper, d, ground, [asked[0]], [asked[1]])
            err = float(np.hypot(*(point[0, :2] - truth[0, :2]))) if ok[0] and ok_t[0] \
                else math.nan
            row_out += [float(e.h95_m[0]), err]
        rows.append(row_out)
    return rows


def wilson(k, n, z=Z95):
    """The 95 % Wilson score interval of a binomial proportion k / n."""
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return centre - half, centre + half


def flight_interval(flight, inside, draws=2000):
    """The 95 % interval of the coverage when whole flights are resampled
    (bootstrap): the photos of a flight share its errors, which the
    binomial interval does not know."""
    ids, index = np.unique(flight, return_inverse=True)
    hits = np.bincount(index, weights=inside.astype(float))
    counts = np.bincount(index)
    rng = np.random.default_rng(0)
    pick = rng.integers(0, len(ids), (draws, len(ids)))
    rates = hits[pick].sum(axis=1) / counts[pick].sum(axis=1)
    return np.percentile(rates, 2.5), np.percentile(rates, 97.5)


def figures(name, flight, photo, predicted, error):
    """Coverage, its interval and sharpness of one case; (text, met)."""
    good = np.isfinite(predicted) & np.isfinite(error)
    flight, photo, predicted = flight[good], photo[good], predicted[good]
    error = error[good]
    inside = int(np.sum(error <= predicted))
    n = len(error)
    lo, hi = wilson(inside, n)
    flo, fhi = flight_interval(flight, error <= predicted)
    ratios = []
    for i in np.unique(photo):
        sel = photo == i
        if sel.sum() >= 20:
            ratios.append(np.median(predicted[sel]) / np.percentile(error[sel], 95))
    sharp = float(np.median(ratios))
    met = lo <= 0.95 <= hi and lo >= 0.90 and hi <= 0.98 and 0.8 <= sharp <= 1.5
    text = ("%-28s coverage %.1f %% (95 %% CI %.1f–%.1f %%, %d pixels, %d without a bar; "
            "flights resampled %.1f–%.1f %%) | sharpness: median predicted / empirical r95 "
            "%.2f over %d pixels | median r95 %.2f m, median error %.2f m | %s"
            % (name, 100.0 * inside / n, 100 * lo, 100 * hi, n, int((~good).sum()),
               100 * flo, 100 * fhi, sharp,
               len(ratios), np.median(predicted), np.median(error),
               "targets met" if met else "TARGETS MISSED"))
    return text, met


def virtual(flights, workers, cases=("nadir", "hills")):
    lines, all_met = [], True
    with tempfile.TemporaryDirectory() as tmp:
        for case in cases:
            jobs = [(case, seed, tmp) for seed in range(flights)]
            with Pool(workers) as pool:
                rows = [r for flight in pool.map(one_flight, jobs, chunksize=4) for r in flight]
            a = np.array(rows, dtype=float)
            label = {"nadir": "RTK nadir, 4 footprints", "hills": "GNSS oblique hills, 5 GCP"}
            for column, kind in ((2, "metadata only"), (4, "calibrated")):
                text, met = figures("%s, %s" % (label[case], kind), a[:, 0], a[:, 1],
                                    a[:, column], a[:, column + 1])
                lines.append(text)
                all_met &= met
    return lines, all_met


def p4rtk(folder):
    """Leave one frame out on the real P4RTK frames: coverage of the held-out
    frame's evaluation pixels, calibrated and metadata only."""
    import glob

    from sfm_truth import SfmTruth

    from directgeo.core.io import metadata
    truth = SfmTruth(folder)
    metas = [metadata.read_photo(p) for p in sorted(glob.glob(os.path.join(folder, "*.JPG")))]
    rng = np.random.default_rng(0)
    col, row = truth.evaluation_pixels()
    ground = mapping.GroundSpec(Ground.DEM, dem=truth.dsm)
    out = {"metadata only": ([], []), "calibrated": ([], [])}
    for held in metas:
        train = [m for m in metas if m is not held]
        obs = [calibration.Observation(j, *truth.control_points(m.photo[:-4], 12, rng), "gcp")
               for j, m in enumerate(train)]
        result = calibration.calibrate(train, obs, 32651, ground=truth.dsm, leave_one_out=False)
        doc = dict(result.to_doc(), camera=camera_of(held))
        true_pts, ok_t = truth.ground(held.photo[:-4], col, row)
        for kind, d in (("metadata only", None), ("calibrated", doc)):
            mapper = mapping.mapper_for(held, d, ground, 32651)
            pts, ok, _ = mapper.pixel_to_ground(col, row)
            e = mapping.ground_errors(mapper, d, ground, col, row)
            good = ok & ok_t & np.isfinite(e.h95_m)
            out[kind][0].append(e.h95_m[good])
            out[kind][1].append(np.hypot(*(pts[good, :2] - true_pts[good, :2]).T))
    lines = []
    for kind, (pred, err) in out.items():
        pred, err = np.concatenate(pred), np.concatenate(err)
        frac = float(np.mean(err <= pred))
        lines.append("%-28s inside the predicted 95 %% radius: %.1f %% of %d pixels (median r95 "
                     "%.2f m, median error %.2f m, p95 error %.2f m; 4 frames: not a gate)"
                     % ("real P4RTK, " + kind, 100 * frac, len(err), np.median(pred),
                        np.median(err), np.percentile(err, 95)))
    return lines


def cost(n=200_000, repeats=5):
    """pixel → ground of ``n`` pixels with and without the error fields,
    interleaved, best of ``repeats`` (ground plane and hilly DEM)."""
    with tempfile.TemporaryDirectory() as tmp:
        drone, _ = draw_flight("hills", 0)
        meta = scenarios.read_photos(drone, Path(tmp))[3]
    rng = np.random.default_rng(0)
    col = rng.uniform(0, drone.flight.width, n)
    row = rng.uniform(0.3 * drone.flight.height, drone.flight.height, n)
    lines = []
    for name, ground in (("ground plane", mapping.GroundSpec(Ground.PLANE)),
                         ("hilly DEM", mapping.GroundSpec(Ground.DEM, dem=drone.ground))):
        mapper = mapping.mapper_for(meta, None, ground, drone.epsg)
        plain, full = [], []
        for _ in range(repeats):
            t = time.perf_counter()
            mapper.pixel_to_ground(col, row)
            plain.append(time.perf_counter() - t)
            t = time.perf_counter()
            mapper.pixel_to_ground(col, row)
            mapping.ground_errors(mapper, None, ground, col, row)
            full.append(time.perf_counter() - t)
        lines.append("cost, %-12s %d pixels: %.2f s without error fields, %.2f s with "
                     "(%.1f×; %.0f k points/s with)" % (name, n, min(plain), min(full),
                                                        min(full) / min(plain),
                                                        n / min(full) / 1e3))
    return lines


def main():
    flights = int(sys.argv[sys.argv.index("--flights") + 1]) if "--flights" in sys.argv \
        else 200
    cases = tuple(sys.argv[sys.argv.index("--cases") + 1].split(",")) if "--cases" in sys.argv \
        else ("nadir", "hills")
    workers = 2
    start = time.time()
    lines, met = virtual(flights, workers, cases)
    folder = os.path.join(benchpath.SHARED_DATA, "p4rtk-oblique")
    if os.path.isdir(folder):
        lines += p4rtk(folder)
    else:
        lines.append("real P4RTK: ../shared/data/p4rtk-oblique not present, skipped")
    lines += cost()
    lines.append("(%d virtual flights per geometry, %.0f s)" % (flights, time.time() - start))
    print("\n".join(lines))
    if not met:
        sys.exit(1)


if __name__ == "__main__":
    main()
