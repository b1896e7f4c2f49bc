"""The accuracy scenarios of the rigorous calibration, shared by the tests
(which assert the thresholds) and ``bench/accuracy.py`` (which prints them).

Each returns ``(calibrated_errors_m, uncalibrated_errors_m, result)``:
horizontal ground errors, against the truth, of pixels of photos that were
*not* used for the calibration.
"""

import glob
import os
from pathlib import Path

import numpy as np
from virtualdrone import Flight, make_flight, write_dem, write_geojson

from directgeo.core.geometry import terrain
from directgeo.core.io import metadata
from directgeo.core.rigorous import calibration, projection

# Issue 4's targets by scenario: (median ≤ m, percentile, that percentile ≤
# m, at least this many times better than the metadata's median).
TARGETS = {"nadir": (0.30, 95, 0.8, 4.0), "hills": (1.5, 95, 3.5, 3.0),
           "p4rtk": (1.5, 90, 3.0, 2.0)}


def meets(target, cal, unc):
    """Each of ``target``'s three conditions on calibrated and metadata-only
    errors, by name (for asserts that say which failed)."""
    median, q, q_max, ratio = TARGETS[target]
    return {"median": np.median(cal) <= median, "p%d" % q: np.percentile(cal, q) <= q_max,
            "ratio": np.median(unc) >= ratio * np.median(cal)}


def read_photos(drone, folder):
    """The drone's photos written as JPEGs into ``folder`` and read back."""
    os.makedirs(folder, exist_ok=True)
    return [metadata.read_photo(p) for p in drone.write_photos(folder)]


def nadir_rtk_footprints(folder, seed=11):
    """RTK nadir survey 100 m above flat ground; hidden boresight ≈ 1° and a
    35 mm focal 5 % off; four reference footprints digitised to 0.3 m."""
    rng = np.random.default_rng(seed)
    flight = Flight(boresight_deg=(0.6, -0.7, 0.4), focal_error=0.05, rtk=True,
                    gps_noise_m=0.02, alt_noise_m=0.03, angle_noise_deg=0.1, seed=seed)
    drone = make_flight(flight, height_agl=100.0, pitch=-90.0, lines=4, per_line=6,
                        spacing_m=60.0)
    metas = read_photos(drone, folder)
    ref = [1, 8, 15, 22]
    obs = []
    for k, i in enumerate(ref):
        corners = drone.footprint_polygon(drone.shots[i])
        corners[:, :2] += rng.normal(0.0, 0.3, (4, 2))
        obs.append(calibration.corner_observation(k, corners, flight.width, flight.height))
    result = calibration.calibrate([metas[i] for i in ref], obs, drone.epsg)
    ground = terrain.Plane(flight.ground_z)
    return held_out_errors(drone, metas, ref, result.correction, ground) + (result,)


def oblique_hills_gcps(folder, seed=12):
    """Oblique (−50°) non-RTK flight over hills: GPS noise 0.8 m per photo,
    barometric altitude 3 m off, boresight ≈ 1°, focal 5 % off, angle noise;
    ground control points on five photos; the DEM is given."""
    rng = np.random.default_rng(seed)
    flight = Flight(boresight_deg=(-0.5, 0.8, 0.3), focal_error=0.05, rtk=False,
                    gps_noise_m=0.8, alt_bias_m=3.0, alt_noise_m=0.3, angle_noise_deg=0.1,
                    seed=seed)
    drone = make_flight(flight, height_agl=100.0, pitch=-50.0, lines=4, per_line=6,
                        spacing_m=70.0, hilly=True)
    metas = read_photos(drone, folder)
    ref = [0, 5, 9, 14, 20]
    result = calibration.calibrate([metas[i] for i in ref],
                                   gcp_observations(drone, ref, rng, pixel_noise=1.0),
                                   drone.epsg, ground=drone.ground)
    return held_out_errors(drone, metas, ref, result.correction, drone.ground) + (result,)


def lean_flight_drone(angle_noise_deg=0.05, seed=23, **biases):
    """An oblique (−60°) RTK flight over hills at 7 m/s whose aircraft leans
    (σ 10°), DJI lens data, boresight (0.3, −0.4, 0.2)°; ``biases`` are
    Flight's level_tilt_deg, gimbal_follow, time_offset_s."""
    flight = Flight(boresight_deg=(0.3, -0.4, 0.2), focal_error=0.0, dewarp=True,
                    rtk=True, gps_noise_m=0.02, angle_noise_deg=angle_noise_deg,
                    body_lean_deg=10.0, speed_mps=7.0, seed=seed, **biases)
    return make_flight(flight, height_agl=100.0, pitch=-60.0, hilly=True)


def gcp_observations(drone, indices, rng, per_photo=8, pixel_noise=0.5):
    """Ground control points on the photos ``indices`` of a virtual flight,
    clicked with ``pixel_noise`` px σ; observation k is on reference k."""
    obs = []
    for k, i in enumerate(indices):
        g = drone.gcps(drone.shots[i], per_photo, rng)
        col = g[:, 0] + rng.normal(0.0, pixel_noise, len(g))
        row = g[:, 1] + rng.normal(0.0, pixel_noise, len(g))
        obs.append(calibration.Observation(k, col, row, g[:, 2:], "gcp"))
    return obs


def held_out_errors(drone, metas, ref, correction, ground):
    """Ground errors (m, ``VirtualDrone.evaluate``) of the photos not in
    ``ref`` (indices into ``metas``, the calibration's references) under
    ``correction`` and under the metadata alone."""
    others = [i for i in range(len(metas)) if i not in ref]
    shots = [drone.shots[i] for i in others]
    cal = [projection.photo_model(metas[i], correction, epsg=drone.epsg) for i in others]
    unc = [projection.photo_model(metas[i], epsg=drone.epsg) for i in others]
    return drone.evaluate(cal, shots, ground), drone.evaluate(unc, shots, ground)


def p4rtk_leave_one_out(folder, seed=0, gcps_per_photo=12):
    """The real Phantom 4 RTK frames: for each frame in turn, ground control
    points (from the SfM truth) on the other three, the DSM as ground; the
    held-out frame's pixels against the truth."""
    from sfm_truth import SfmTruth

    truth = SfmTruth(folder)
    metas = [metadata.read_photo(p) for p in sorted(glob.glob(os.path.join(folder, "*.JPG")))]
    rng = np.random.default_rng(seed)
    col, row = truth.evaluation_pixels()
    cal_err, unc_err, results = [], [], []
    for held in metas:
        train = [m for m in metas if m is not held]
        obs = [calibration.Observation(
                   j, *truth.control_points(meta.photo[:-4], gcps_per_photo, rng), "gcp")
               for j, meta in enumerate(train)]
        result = calibration.calibrate(train, obs, 32651, ground=truth.dsm,
                                       leave_one_out=False)
        results.append(result)
        true_pts, ok_t = truth.ground(held.photo[:-4], col, row)
        for correction, sink in ((result.correction, cal_err),
                                 (projection.Correction(), unc_err)):
            model = projection.photo_model(held, correction, epsg=32651)
            pts, ok, _ = projection.pixel_to_ground(model, col, row, truth.dsm)
            good = ok & ok_t
            sink.append(np.hypot(*(pts[good, :2] - true_pts[good, :2]).T))
    return np.concatenate(cal_err), np.concatenate(unc_err), results


def small_rtk_survey(root, seed):
    """A small RTK nadir survey (2 lines of 4 photos, 100 m above flat
    ground) with the inputs every algorithm reads, for the tests of how runs
    treat their files: the photos in ``root/photos``, a flat DEM under them
    (``root/dem.tif``) and points at the first three cameras
    (``root/points.geojson``).  (drone, photo paths, DEM path, points path)."""
    flight = Flight(boresight_deg=(0.5, -0.4, 0.3), focal_error=0.03, seed=seed)
    drone = make_flight(flight, height_agl=100.0, pitch=-90.0, lines=2, per_line=4)
    os.makedirs(os.path.join(str(root), "photos"), exist_ok=True)
    paths = drone.write_photos(Path(root) / "photos")
    centre = np.mean([s.position[:2] for s in drone.shots], axis=0)
    dem = os.path.join(str(root), "dem.tif")
    write_dem(dem, terrain.Dem(np.full((300, 300), flight.ground_z), centre[0] - 300.0,
                               centre[1] + 300.0, 2.0, 2.0), drone.epsg)
    points = write_geojson(os.path.join(str(root), "points.geojson"), [
        ({"type": "Point", "coordinates": [float(x), float(y)]}, {"name": "p"})
        for x, y in [s.position[:2] for s in drone.shots[:3]]], drone.epsg)
    return drone, paths, dem, points
