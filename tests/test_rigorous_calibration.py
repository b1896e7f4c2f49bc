"""The rigorous calibration against a virtual drone whose truth is known, and
against the real Phantom 4 RTK frames with their SfM reconstruction."""

import dataclasses
import math

import numpy as np
import pytest
import scenarios
from conftest import shared_path
from scenarios import gcp_observations
from virtualdrone import Flight, make_flight

from directgeo.core.geometry import terrain
from directgeo.core.io import calibration_file
from directgeo.core.rigorous import adjustment, calibration, projection
from directgeo.core.rigorous.adjustment import NAMES


def test_nadir_rtk_survey_with_four_reference_footprints(tmp_path):
    cal, unc, result = scenarios.nadir_rtk_footprints(tmp_path)
    assert all(scenarios.meets("nadir", cal, unc).values()), scenarios.meets("nadir", cal, unc)
    # RTK positions are trusted: no offset is fitted to absorb noise.
    assert not {"offset_east_m", "offset_north_m", "offset_up_m"} & set(result.free)
    assert result.correction.mounting == 0 and result.correction.yaw_source == "gimbal"
    # A good flight loses no reference photo, and nothing to warn about.
    assert not any(p.left_out for p in result.photos) and result.warnings == []


def test_oblique_flight_over_hills_with_control_points(tmp_path):
    cal, unc, result = scenarios.oblique_hills_gcps(tmp_path)
    assert all(scenarios.meets("hills", cal, unc).values()), scenarios.meets("hills", cal, unc)
    # The barometric bias (+3 m) is found.
    assert result.values["offset_up_m"] == pytest.approx(-3.0, abs=1.0)
    assert not any(p.left_out for p in result.photos) and result.warnings == []


def test_injected_parameters_are_recovered_within_their_sigma(tmp_path):
    flight = Flight(boresight_deg=(0.7, -0.4, 0.9), focal_error=0.05, alt_bias_m=2.0,
                    rtk=False, gps_noise_m=0.05, angle_noise_deg=0.02, seed=5)
    drone = make_flight(flight, height_agl=90.0, pitch=-55.0, hilly=True)
    metas = scenarios.read_photos(drone, tmp_path)
    rng = np.random.default_rng(5)
    ref = [0, 4, 8, 13, 17, 21]
    result = calibration.calibrate([metas[i] for i in ref], gcp_observations(drone, ref, rng),
                                   drone.epsg, ground=drone.ground)
    truth = {"boresight_x_rad": math.radians(0.7), "boresight_y_rad": math.radians(-0.4),
             "boresight_z_rad": math.radians(0.9), "focal_scale": 1 / 1.05 - 1,
             "offset_up_m": -2.0}
    for name, value in truth.items():
        assert name in result.free, name
        assert abs(result.values[name] - value) < 4 * result.sigma[name] + 1e-4, name
    assert result.sigma["boresight_z_rad"] < math.radians(0.1)


def test_reversed_camera_is_found_among_the_24_mountings(tmp_path):
    # A camera mounted upside down (turned 180° about its axis), with GCPs.
    flight = Flight(boresight_deg=(0.0, 0.0, 180.0), focal_error=0.0, angle_noise_deg=0.02,
                    seed=6)
    drone = make_flight(flight, height_agl=80.0, pitch=-70.0)
    metas = scenarios.read_photos(drone, tmp_path)
    rng = np.random.default_rng(6)
    ref = [0, 7, 12, 19]
    result = calibration.calibrate([metas[i] for i in ref], gcp_observations(drone, ref, rng),
                                   drone.epsg)
    assert result.correction.mounting != 0
    assert any("mounting" in n for n in result.notes)
    errors, _ = scenarios.held_out_errors(drone, metas, ref, result.correction,
                                          terrain.Plane(50.0))
    assert np.median(errors) < 0.3


def test_flight_yaw_is_chosen_when_the_gimbal_yaw_is_relative(tmp_path):
    # Some aircraft write the gimbal's yaw relative to the body: only the
    # flight yaw then says where the camera looks (a constant offset would
    # be a boresight, which the gimbal yaw plus calibration absorbs).
    flight = Flight(gimbal_yaw_relative=True, flight_yaw_offset_deg=-2.0, focal_error=0.0,
                    angle_noise_deg=0.02, seed=7)
    drone = make_flight(flight, height_agl=80.0, pitch=-60.0)
    metas = scenarios.read_photos(drone, tmp_path)
    rng = np.random.default_rng(7)
    ref = [1, 6, 13, 18]
    result = calibration.calibrate([metas[i] for i in ref], gcp_observations(drone, ref, rng),
                                   drone.epsg)
    assert result.correction.yaw_source == "flight"
    assert result.correction.mounting == 0


def test_undetermined_parameters_are_held_fixed_and_reported(tmp_path):
    # Nadir over flat ground at one height: camera height and focal length
    # scale the footprint alike; only the focal (more important) is fitted.
    flight = Flight(focal_error=0.05, rtk=False, gps_noise_m=0.05, angle_noise_deg=0.02, seed=8)
    drone = make_flight(flight, height_agl=100.0, pitch=-90.0)
    metas = scenarios.read_photos(drone, tmp_path)
    ref = [0, 7, 14, 21]
    obs = [calibration.corner_observation(k, drone.footprint_polygon(drone.shots[i]),
                                          flight.width, flight.height)
           for k, i in enumerate(ref)]
    result = calibration.calibrate([metas[i] for i in ref], obs, drone.epsg)
    assert "focal_scale" in result.free
    assert "offset_up_m" in result.fixed
    assert set(result.free) | set(result.fixed) == set(NAMES)
    assert result.values["focal_scale"] == pytest.approx(1 / 1.05 - 1, abs=2e-3)


def test_too_few_observations_fit_fewer_parameters_and_say_so(tmp_path):
    flight = Flight(seed=9)
    drone = make_flight(flight, height_agl=100.0, pitch=-60.0)
    metas = scenarios.read_photos(drone, tmp_path)
    rng = np.random.default_rng(9)
    ref = [3, 14]
    obs = gcp_observations(drone, ref, rng, per_photo=2)
    result = calibration.calibrate([metas[i] for i in ref], obs, drone.epsg)
    assert len(result.free) <= 3
    assert any("too few observations" in n for n in result.notes)
    assert all(len(photo.loo_m) == 2 for photo in result.photos)
    # Not asked for, it is not computed.
    quiet = calibration.calibrate([metas[i] for i in ref], obs, drone.epsg, leave_one_out=False)
    assert math.isnan(quiet.loo_rmse_m) and quiet.to_doc()["loo_rmse_m"] is None


def test_leave_one_out_and_uncalibrated_errors_are_reported(tmp_path):
    cal, unc, result = scenarios.nadir_rtk_footprints(tmp_path, seed=13)
    assert len(result.photos) == 4
    for photo in result.photos:
        assert len(photo.residuals_m) == len(photo.uncalibrated_m) == len(photo.loo_m) == 4
        assert photo.kind == "corner"
    assert result.loo_rmse_m < result.uncalibrated_rmse_m / 3
    doc = result.to_doc()
    assert doc["method"] == "rigorous"
    assert calibration.correction_from_doc(doc) == result.correction


@pytest.mark.shared_data
def test_real_p4rtk_frames_leave_one_frame_out():
    """Independent truth (OpenSfM poses cast on the ODM DSM).  The metadata
    alone are off by 3.4 m (median) there; a convention error would be tens
    of metres.  The calibration must at least halve it; see the README for
    the figures and for what the frames' own attitude errors leave."""
    folder = shared_path("p4rtk-oblique")
    cal, unc, results = scenarios.p4rtk_leave_one_out(folder)
    assert 2.5 < np.median(unc) < 4.5
    # What the rigorous method promises there (README, bench/accuracy.py).
    assert all(scenarios.meets("p4rtk", cal, unc).values()), scenarios.meets("p4rtk", cal, unc)
    # The frames share a level tilt and lean with the aircraft, and the
    # exposure lags the RTK fix (about 80 ms at 7 m/s): every fold finds both.
    assert all("gimbal_follow" in r.free for r in results)
    assert all(0.03 < r.values["time_offset_s"] < 0.15 for r in results)
    assert not any(p.left_out for r in results for p in r.photos)
    for result in results:
        # The GPS-to-SfM shift (about 1.5 m south-west) is learnt every time.
        assert result.values["offset_east_m"] < -0.8
        assert result.values["offset_north_m"] < -0.8


def test_analytic_jacobians_match_finite_differences(tmp_path):
    flight = Flight(boresight_deg=(0.5, -0.3, 0.2), true_lens=(-0.1, 0.05, 0.001, 0.0005, 0.0),
                    dewarp=True, body_lean_deg=12.0, speed_mps=7.0, rtk=False, gps_noise_m=0.5,
                    seed=22)
    drone = make_flight(flight, height_agl=90.0, pitch=-60.0, lines=2, per_line=3, hilly=True)
    metas = scenarios.read_photos(drone, tmp_path)
    models = [projection.photo_model(m, epsg=drone.epsg) for m in metas]
    convergence = [m.convergence_deg for m in models]
    lean = projection.body_tilts(metas, convergence)
    velocity = projection.velocities(metas, convergence)
    assert (np.linalg.norm(lean, axis=1) > math.radians(2)).all()
    assert np.linalg.norm(velocity, axis=1) == pytest.approx(7.0, abs=0.01)
    problem = adjustment.Problem(models, gcp_observations(drone, range(len(metas)),
                                                          np.random.default_rng(22)),
                                 body_tilt=lean, velocity=velocity)
    rng = np.random.default_rng(1)
    p = rng.normal(0.0, 0.2, len(NAMES)) * adjustment.SCALE
    e = np.column_stack([rng.normal(0.0, 0.005, (len(metas), 3)),
                         rng.normal(0.0, 0.5, (len(metas), 3))])
    jac_p, jac_e = problem.jacobians(p, e)
    for k, name in enumerate(NAMES):
        h = 1e-6 * adjustment.SCALE[k]
        dp = np.zeros(len(NAMES))
        dp[k] = h
        numeric = (problem.residuals(p + dp, e) - problem.residuals(p - dp, e)) / (2 * h)
        # Small rotations compose to first order only: O(|angle|) relative.
        assert np.allclose(jac_p[:, k], numeric, rtol=0.02, atol=0.02 * np.abs(numeric).max()), name
    for k in range(6):
        h = 1e-7 if k < 3 else 1e-5
        de = np.zeros_like(e)
        de[:, k] = h
        numeric = (problem.residuals(p, e + de) - problem.residuals(p, e - de)) / (2 * h)
        assert np.allclose(jac_e[:, k], numeric, rtol=0.02, atol=0.02 * np.abs(numeric).max()), k


def lean_flight(tmp_path, ref=(0, 3, 7, 10, 14, 20), **biases):
    """``scenarios.lean_flight_drone`` with GCPs on the photos ``ref``
    (default: six of both headings); the calibration and the held-out
    errors."""
    drone = scenarios.lean_flight_drone(**biases)
    metas = scenarios.read_photos(drone, tmp_path)
    rng = np.random.default_rng(23)
    result = calibration.calibrate([metas[i] for i in ref], gcp_observations(drone, ref, rng),
                                   drone.epsg, ground=drone.ground)
    calibrated, uncalibrated = scenarios.held_out_errors(drone, metas, ref, result.correction,
                                                         drone.ground)
    return result, {"calibrated": calibrated, "metadata": uncalibrated}


def test_level_tilt_gimbal_follow_and_time_offset_are_learnt_when_present(tmp_path):
    truth = {"level_east_rad": math.radians(-0.8), "level_north_rad": math.radians(0.4),
             "gimbal_follow": 0.05, "time_offset_s": 0.08}
    result, errors = lean_flight(tmp_path, level_tilt_deg=(-0.8, 0.4), gimbal_follow=0.05,
                                 time_offset_s=0.08)
    for name, value in truth.items():
        assert name in result.free, name
        assert abs(result.values[name] - value) < 4 * result.sigma[name], name
    assert math.degrees(result.values["boresight_x_rad"]) == pytest.approx(0.3, abs=0.15)
    assert np.median(errors["calibrated"]) < 0.25 * np.median(errors["metadata"])
    # Older readers know no attitude biases: such a file is version 2 —
    # 3 with the fit's uncertainty (error bars), which every new file has.
    path = str(tmp_path / "cal.json")
    camera = {"make": "DJI", "model": "FC-VIRTUAL", "width": 4000, "height": 3000}
    calibration_file.write_calibration(path, dict(result.to_doc(), camera=camera))
    doc = calibration_file.read_calibration(path)
    assert doc["version"] == 3
    assert dataclasses.replace(result, uncertainty=None).to_doc()["version"] == 2
    assert calibration.correction_from_doc(doc) == result.correction


def test_a_time_offset_is_learnt_alone_when_the_flight_has_only_that(tmp_path):
    result, errors = lean_flight(tmp_path, time_offset_s=0.08)
    assert "time_offset_s" in result.free
    assert abs(result.values["time_offset_s"] - 0.08) < 4 * result.sigma["time_offset_s"]
    # Tested on their own, the attitude biases do not ride in on it.
    assert {"level_east_rad", "level_north_rad", "gimbal_follow"} <= set(result.fixed)
    assert np.median(errors["calibrated"]) < 0.15 * np.median(errors["metadata"])


def test_no_time_offset_is_fitted_from_photos_at_one_velocity(tmp_path):
    # One flight line: one velocity, so a time offset would be a position offset.
    result, _ = lean_flight(tmp_path, ref=range(6), time_offset_s=0.08)
    assert "time_offset_s" in result.fixed
    assert any("time_offset_s not fitted" in n and "velocity" in n for n in result.notes)


def test_flight_biases_stay_out_when_the_flight_has_none(tmp_path):
    result, errors = lean_flight(tmp_path)
    assert {"level_east_rad", "level_north_rad", "gimbal_follow",
            "time_offset_s"} <= set(result.fixed)
    assert result.correction.level_tilt_rad == (0.0, 0.0)
    assert result.correction.gimbal_follow == 0.0
    assert result.correction.time_offset_s == 0.0
    assert any("not significant, held at zero" in n for n in result.notes)
    assert dataclasses.replace(result, uncertainty=None).to_doc()["version"] == 1
    assert np.median(errors["calibrated"]) < 0.25 * np.median(errors["metadata"])


def test_two_reference_photos_determine_the_boresight(tmp_path):
    # Two photos, one per heading: the photos' own attitude σ comes from one
    # difference per axis.  Its restricted (REML) estimate must converge
    # there, and a boresight axis held while a level tilt could take its
    # part must be fitted again once the tilt is rejected.
    result, errors = lean_flight(tmp_path, ref=(0, 10))
    # Six attitude errors, five shared angles: the photos' σ leans on the
    # a-priori one, and the level tilt's test is bounded by F with the few
    # degrees of freedom left, not by χ².
    assert {"level_east_rad", "level_north_rad", "gimbal_follow"} <= set(result.fixed)
    assert any("degrees of freedom" in n for n in result.notes)
    for name, truth_deg in zip(("boresight_x_rad", "boresight_y_rad", "boresight_z_rad"),
                               (0.3, -0.4, 0.2)):
        assert name in result.free, name
        assert math.degrees(result.values[name]) == pytest.approx(truth_deg, abs=0.1), name
    assert all(len(photo.loo_m) == 8 for photo in result.photos)
    assert np.median(errors["calibrated"]) < 0.25 * np.median(errors["metadata"])


def test_references_that_determine_nothing_keep_the_metadata(tmp_path):
    # Attitude noise of 2° per photo: two photos cannot tell a boresight from
    # it, RTK positions and DJI's lens are trusted.  Nothing is fitted, and
    # the leave-one-out error is then the metadata's own.
    flight = Flight(focal_error=0.0, dewarp=True, rtk=True, gps_noise_m=0.02,
                    angle_noise_deg=2.0, seed=5)
    drone = make_flight(flight, height_agl=100.0, pitch=-60.0)
    metas = scenarios.read_photos(drone, tmp_path)
    ref = (0, 10)
    result = calibration.calibrate([metas[i] for i in ref],
                                   gcp_observations(drone, ref, np.random.default_rng(5)),
                                   drone.epsg)
    assert result.free == []
    assert not any(result.values.values())
    # Not a silent success: a warning, with the likely reason.
    warning = next(w for w in result.warnings if "determine no parameter" in w)
    assert warning in result.notes and "within what the photos' own errors" in warning
    assert result.loo_rmse_m == pytest.approx(result.uncalibrated_rmse_m)


@pytest.mark.parametrize("change, reason", [
    ({"level_tilt_rad": [0.01, 0.0, 0.0]}, "wrong vector length"),
    ({"gimbal_follow": float("nan")}, "non-finite"),
    ({"time_offset_s": "soon"}, "could not convert|invalid"),
    ({"boresight_rad": [0.0, 0.0]}, "wrong vector length"),
])
def test_bad_rigorous_parameters_are_refused_with_the_reason(change, reason):
    doc = {"method": "rigorous", "parameters": dict({"mounting": 0}, **change)}
    with pytest.raises(calibration.CalibrationError, match=reason):
        calibration.correction_from_doc(doc)
    older = {"method": "rigorous", "parameters": {"mounting": 0, "focal_scale": 1.01}}
    correction = calibration.correction_from_doc(older)  # version 1: no flight biases
    assert correction.level_tilt_rad == (0.0, 0.0) and correction.time_offset_s == 0.0
