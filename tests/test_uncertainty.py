"""Error bars of ground points (core.rigorous.uncertainty): the Jacobians
against finite differences of the exact model, the propagated spread
against a Monte-Carlo of the exact model, the 95 % radius, the refusals
near grazing and the horizon, and the error model's sources."""

import dataclasses
import math
import os

import numpy as np
import pytest
from photofactory import PhotoSpec, write_photo
from virtualdrone import hilly_dem

from directgeo.core import mapping
from directgeo.core.codes import Ground
from directgeo.core.geometry import geodesy, rotation, terrain
from directgeo.core.io.metadata import read_photo
from directgeo.core.rigorous import adjustment, calibration, projection, uncertainty
from directgeo.core.rigorous.projection import Correction

DEWARP = (3657.02, 3650.62, -4.03, 23.1, -0.267098, 0.111977, 0.000924881, 0.0000882056,
          -0.0331614)
# A correction with every part in use, so that each Jacobian column is
# checked where it is not trivially zero.
CORRECTION = Correction(boresight_rad=(0.004, -0.006, 0.003), focal_scale=1.01,
                        principal_offset_px=(3.0, -2.0), k1_delta=0.002,
                        position_offset_m=(0.5, -0.3, 1.0), level_tilt_rad=(0.002, -0.001),
                        gimbal_follow=0.03, time_offset_s=0.05, reference_size=(5472, 3648))


def photo(tmp_path, **changes):
    spec = dict(width=5472, height=3648, dewarp=DEWARP, yaw=30.0, pitch=-60.0, roll=0.0,
                flight_pitch=-8.0, flight_roll=5.0, speed_ned=(6.0, 3.0, 0.5))
    spec.update(changes)
    return read_photo(write_photo(tmp_path / "p.jpg", PhotoSpec(**spec)))


def perturbed_ground(meta, correction, col, row, surface, delta):
    """The exact model's ground points with the inputs of
    ``uncertainty.COLUMNS`` moved by ``delta`` (K,): a new Correction, the
    photo's own rotation on the left and shift, the pixel, the ground's
    height."""
    p = dict(zip(adjustment.NAMES, delta[:len(adjustment.NAMES)]))
    c = correction
    moved = dataclasses.replace(
        c, boresight_rad=tuple(np.add(c.boresight_rad, [p["boresight_x_rad"],
                                                         p["boresight_y_rad"],
                                                         p["boresight_z_rad"]])),
        focal_scale=c.focal_scale + p["focal_scale"],
        principal_offset_px=tuple(np.add(c.principal_offset_px, [p["principal_col_px"],
                                                                 p["principal_row_px"]])),
        k1_delta=c.k1_delta + p["k1_delta"],
        position_offset_m=tuple(np.add(c.position_offset_m, [p["offset_east_m"],
                                                             p["offset_north_m"],
                                                             p["offset_up_m"]])),
        level_tilt_rad=tuple(np.add(c.level_tilt_rad, [p["level_east_rad"],
                                                       p["level_north_rad"]])),
        gimbal_follow=c.gimbal_follow + p["gimbal_follow"],
        time_offset_s=c.time_offset_s + p["time_offset_s"])
    model = projection.photo_model(meta, moved)
    k = len(adjustment.NAMES)
    model = dataclasses.replace(
        model, R_enu_from_cam=rotation.small_rotation(delta[k:k + 3]) @ model.R_enu_from_cam,
        position=model.position + delta[k + 3:k + 6])
    dh = delta[k + 8]
    if isinstance(surface, terrain.Plane):
        shifted = terrain.Plane(surface.z_m + dh)
    else:
        shifted = dataclasses.replace(surface, heights=surface.heights + dh)
    points, ok, _ = projection.pixel_to_ground(model, np.asarray(col) + delta[k + 6],
                                               np.asarray(row) + delta[k + 7], shifted)
    return points, ok


# Finite-difference steps per column: small against each input's size.
STEPS = {"rad": 1e-6, "focal_scale": 1e-6, "_m": 1e-3, "_px": 1e-2, "k1_delta": 1e-6,
         "gimbal_follow": 1e-5, "time_offset_s": 1e-4}


def step_of(name):
    for key, value in STEPS.items():
        if key in name:
            return value
    return STEPS[name]


def grounds(meta):
    x, y = geodesy.lonlat_to_utm(meta.lon, meta.lat, meta.utm_epsg)
    return {"plane": terrain.Plane(meta.ground_z),
            "dem": hilly_dem((x, y + 80.0), base_z=meta.ground_z, relief_m=30.0)}


@pytest.mark.parametrize("ground_kind", ["plane", "dem"])
def test_jacobians_agree_with_finite_differences(tmp_path, ground_kind):
    meta = photo(tmp_path)
    surface = grounds(meta)[ground_kind]
    model = projection.photo_model(meta, CORRECTION)
    col = np.array([2736.0, 300.0, 5200.0, 2000.0])
    row = np.array([1824.0, 200.0, 3500.0, 900.0])
    points, ok, jac, _, _ = uncertainty.ground_jacobian(model, CORRECTION, meta, col, row,
                                                        surface)
    assert ok.all()
    base, _ = perturbed_ground(meta, CORRECTION, col, row, surface,
                               np.zeros(len(uncertainty.COLUMNS)))
    np.testing.assert_allclose(points, base, atol=1e-6)
    for k, name in enumerate(uncertainty.COLUMNS):
        h = step_of(name)
        delta = np.zeros(len(uncertainty.COLUMNS))
        delta[k] = h
        plus, ok_p = perturbed_ground(meta, CORRECTION, col, row, surface, delta)
        minus, ok_m = perturbed_ground(meta, CORRECTION, col, row, surface, -delta)
        assert ok_p.all() and ok_m.all()
        numeric = (plus - minus) / (2 * h)
        scale = max(np.abs(numeric).max(), 1e-3)
        # The rotation vectors' exponential map differs from the left/right
        # small rotations by O(|angle|) of the correction (a few mrad).
        np.testing.assert_allclose(jac[:, :, k], numeric, atol=0.01 * scale,
                                   err_msg="column %s on the %s" % (name, ground_kind))


def monte_carlo_cov(meta, errors, col, row, surface, n, rng):
    cov_in = errors.input_cov()
    values, vectors = np.linalg.eigh(cov_in)
    draws = rng.standard_normal((n, len(values))) * np.sqrt(np.clip(values, 0, None))
    samples = []
    for d in draws @ vectors.T:
        points, ok = perturbed_ground(meta, CORRECTION, [col], [row], surface, d)
        assert ok.all()
        samples.append(points[0])
    return np.cov(np.array(samples).T)


@pytest.mark.parametrize("ground_kind, col, row, what", [
    ("plane", 2736.0, 1824.0, "central"),
    ("dem", 2736.0, 1824.0, "central"),
    # Near the top of a −35° photo: rays meeting the plane at 3° (2 km
    # away) and a hillside at 7°.
    ("plane", 2736.0, 30.0, "grazing"),
    ("dem", 500.0, 600.0, "grazing"),
])
def test_monte_carlo_agrees_with_the_propagated_spread(tmp_path, ground_kind, col, row, what):
    meta = photo(tmp_path, pitch=-35.0 if what == "grazing" else -60.0)
    surface = grounds(meta)[ground_kind]
    model = projection.photo_model(meta, CORRECTION)
    errors = uncertainty.metadata_error_model(meta, model.intrinsics.source, False, 0.5,
                                              1.0 if ground_kind == "dem" else 0.0)
    # A calibrated photo's size of errors (a fifth of the metadata's): with
    # the metadata's own, rays at 7° to a curved hillside meet it at other
    # hills, where no linear bar holds.
    errors = dataclasses.replace(errors, parameter_cov=errors.parameter_cov * 0.04,
                                 photo_sigma=errors.photo_sigma * 0.2, ground_sigma_m=0.2)
    prop = uncertainty.propagate(model, CORRECTION, meta, errors, [col], [row], surface)
    assert prop.flags[0] is None
    _, _, _, sin_incidence, _ = uncertainty.ground_jacobian(model, CORRECTION, meta, [col],
                                                            [row], surface)
    if what == "grazing":
        assert sin_incidence[0] < math.sin(math.radians(10.0))
    mc = monte_carlo_cov(meta, errors, col, row, surface, 1200, np.random.default_rng(5))
    predicted = prop.cov[0]
    # The spread along the two horizontal principal axes and vertically.
    values, vectors = np.linalg.eigh(predicted[:2, :2])
    for v, axis in zip(values, vectors.T):
        spread = axis @ mc[:2, :2] @ axis
        assert abs(math.sqrt(spread / v) - 1.0) < 0.10, (what, ground_kind, spread, v)
    if ground_kind == "dem":
        assert abs(math.sqrt(mc[2, 2] / predicted[2, 2]) - 1.0) < 0.10


def test_circular_quantile_is_the_bivariate_normal_s():
    # Circular: r95 = σ·√(−2 ln 0.05) = 2.4477 σ; one axis only: 1.96 σ.
    r = uncertainty.circular_quantile(np.array([1.0, 1.0, 4.0]), np.array([1.0, 0.0, 1.0]))
    assert r[0] == pytest.approx(math.sqrt(-2.0 * math.log(0.05)), rel=1e-4)
    assert r[1] == pytest.approx(1.959964, rel=1e-3)
    ratio = np.random.default_rng(1).uniform(0.0, 1.0, 500)
    np.testing.assert_allclose(uncertainty.circular_quantile(np.full(500, 2.0), 2.0 * ratio),
                               uncertainty.exact_circular_quantile(np.full(500, 2.0),
                                                                   2.0 * ratio), rtol=1e-6)
    rng = np.random.default_rng(2)
    draws = rng.standard_normal((400000, 2)) * [2.0, 1.0]
    assert np.mean(np.hypot(*draws.T) <= r[2]) == pytest.approx(0.95, abs=0.002)


def test_summary_ellipse_axes_and_azimuth():
    # Major axis along north-east (45°): variances 9 and 1.
    a = np.array([1.0, 1.0]) / math.sqrt(2.0)
    b = np.array([1.0, -1.0]) / math.sqrt(2.0)
    cov = np.zeros((1, 3, 3))
    cov[0, :2, :2] = 9.0 * np.outer(a, a) + np.outer(b, b)
    cov[0, 2, 2] = 4.0
    s = uncertainty.summarise(cov)
    assert s.azimuth_deg[0] == pytest.approx(45.0)
    assert s.major_m[0] == pytest.approx(3.0 * math.sqrt(5.991465), rel=1e-5)
    assert s.minor_m[0] == pytest.approx(math.sqrt(5.991465), rel=1e-5)
    assert s.z95_m[0] == pytest.approx(1.959964 * 2.0, rel=1e-5)
    assert 1.96 * 3.0 < s.h95_m[0] < 2.45 * 3.0


def test_no_error_bar_at_the_horizon_or_grazing(tmp_path):
    meta = photo(tmp_path, pitch=-5.0)
    model = projection.photo_model(meta, Correction())
    errors = uncertainty.metadata_error_model(meta, model.intrinsics.source, True)
    # Rows from the image's top (the sky) to its bottom (ground far away).
    rows = np.linspace(10.0, 3640.0, 40)
    prop = uncertainty.propagate(model, Correction(), meta, errors, np.full(40, 2736.0), rows,
                                 terrain.Plane(meta.ground_z))
    s = uncertainty.summarise(prop.cov)
    assert (~prop.ok).any() and prop.ok.any()
    no_bar = prop.ok & ~np.isfinite(s.h95_m)
    assert no_bar.any(), "rays just below the horizon get no linear error bar"
    assert {prop.flags[i] for i in np.nonzero(no_bar)[0]} <= {
        uncertainty.FLAG_GRAZING, uncertainty.FLAG_NONLINEAR}
    # Where there is a bar it grows toward the horizon.
    bar = np.isfinite(s.h95_m)
    assert np.all(np.diff(s.h95_m[bar][::-1]) > 0)


def test_error_bar_grows_on_a_slope_facing_away(tmp_path):
    meta = photo(tmp_path, pitch=-45.0, yaw=0.0)
    model = projection.photo_model(meta, Correction())
    errors = uncertainty.metadata_error_model(meta, model.intrinsics.source, False, 0.5, 1.0)
    x, y = geodesy.lonlat_to_utm(meta.lon, meta.lat, meta.utm_epsg)
    n = 200

    def ramp(slope):  # rising toward the north (where the camera looks) by ``slope``
        rows = np.arange(n)
        z = meta.ground_z + slope * (500.0 - rows[:, None] * 5.0) * np.ones((1, n))
        return terrain.Dem(z, x - 500.0, y + 500.0, 5.0, 5.0)

    def h95(surface):
        prop = uncertainty.propagate(model, Correction(), meta, errors, [2736.0], [1824.0],
                                     surface)
        return uncertainty.summarise(prop.cov).h95_m[0]

    # Falling away from the camera the ray meets it at a lower angle.
    assert h95(ramp(-0.5)) > h95(ramp(0.0)) > h95(ramp(0.5))


def test_metadata_classes_give_their_sources(tmp_path):
    rtk = photo(tmp_path, rtk_flag=50, rtk_std=(0.02, 0.03, 0.04))
    gps = dataclasses.replace(rtk, rtk_flag=16)
    on_dem = [uncertainty.metadata_error_model(m, "dewarp", False) for m in (rtk, gps)]
    # RTK: the drone's σ (lon, lat, hgt) for the photo, its base's for the
    # flight (horizontal; the vertical only off the metadata plane).
    np.testing.assert_allclose(on_dem[0].photo_sigma[3:], [0.03, 0.02, 0.04])
    offsets = [adjustment.NAMES.index(n) for n in adjustment.OFFSETS]   # east, north, up
    np.testing.assert_allclose(np.sqrt(np.diag(on_dem[0].parameter_cov)[offsets]),
                               [1.5 / math.sqrt(2.0), 1.5 / math.sqrt(2.0), 3.0])
    on_plane = uncertainty.metadata_error_model(rtk, "dewarp", True)
    assert on_plane.parameter_cov[offsets[2], offsets[2]] == 0.0
    # GNSS: the datasheet's σ in total, half the variance common, half the photo's.
    east = adjustment.NAMES.index("offset_east_m")
    total = on_dem[1].parameter_cov[east, east] + on_dem[1].photo_sigma[3] ** 2
    assert total == pytest.approx(uncertainty.GNSS_HORIZONTAL_SIGMA_M ** 2)
    focal = adjustment.NAMES.index("focal_scale")
    assert on_dem[0].parameter_cov[focal, focal] == pytest.approx(0.003 ** 2)
    f35 = uncertainty.metadata_error_model(gps, "focal35", True)
    assert f35.parameter_cov[focal, focal] == pytest.approx(0.025 ** 2)
    assert f35.photo_sigma[5] == uncertainty.RELATIVE_ALTITUDE_SIGMA_M


def test_widening_is_one_for_a_known_sigma_and_large_for_few_photos():
    assert uncertainty.widening_factor(math.inf) == 1.0
    assert uncertainty.widening_factor(1000.0) == pytest.approx(1.0, abs=0.01)
    assert uncertainty.widening_factor(6.0) > 1.5 > uncertainty.widening_factor(30.0) > 1.0


def test_point_error_for_the_dock(tmp_path):
    meta = photo(tmp_path, pitch=-90.0)
    ground = mapping.GroundSpec(Ground.PLANE)
    mapper = mapping.mapper_for(meta, None, ground, meta.utm_epsg)
    e = mapping.point_error(mapper, None, ground, 2736.0, 1824.0)
    assert e.flag is None and e.z95_m is None
    assert 0.5 < e.h95_m < 20.0
    assert e.minor_m <= e.major_m and 0.0 <= e.azimuth_deg < 180.0
    sky = mapping.point_error(mapping.mapper_for(photo(tmp_path, pitch=0.0), None, ground,
                                                 meta.utm_epsg), None, ground, 2736.0, 10.0)
    assert sky.h95_m is None


def test_ground_to_pixel_error_matches_pixel_to_ground(tmp_path):
    """A ground point's pixel error, mapped back through the pixel's
    ground Jacobian, is the ground error of the camera's errors (the
    pixel's own σ left out)."""
    meta = photo(tmp_path, pitch=-70.0)
    ground = mapping.GroundSpec(Ground.PLANE)
    mapper = mapping.mapper_for(meta, None, ground, meta.utm_epsg)
    points, ok, _ = mapper.pixel_to_ground([1000.0, 2736.0], [800.0, 1824.0])
    px95 = mapping.pixel_errors_px95(mapper, None, ground, points, [False, False])
    settings = mapping.ErrorSettings(pixel_sigma_px=0.0)
    h95 = mapping.ground_errors(mapper, None, ground, [1000.0, 2736.0], [800.0, 1824.0],
                                settings).h95_m
    gsd = mapper.gsd_m()
    assert np.all(np.isfinite(px95))
    # The same error in pixels and in metres, a GSD apart (to the GSD's change over the image).
    np.testing.assert_allclose(px95[1] * gsd, h95[1], rtol=0.1)


def test_a_calibration_stores_its_uncertainty_and_old_files_propagate_metadata_sigma(tmp_path):
    import calibration_fixtures as fx
    import scenarios

    from directgeo.core.io import calibration_file as cf
    drone = fx.rigorous_flights()["rigorous_v1"][0]
    metas = fx.read_flight(drone, tmp_path / "photos")
    ref = [0, 5, 9, 14]
    obs = scenarios.gcp_observations(drone, ref, np.random.default_rng(3))
    result = calibration.calibrate([metas[i] for i in ref], obs, drone.epsg)
    path = str(tmp_path / "cal.json")
    cf.write_calibration(path, dict(result.to_doc(), camera=cf.camera_of(metas[0])))
    doc = cf.read_calibration(path)
    assert doc["version"] == 3
    unc = doc["uncertainty"]
    assert unc["covariance"]["names"] == result.free
    # The σ in the file are those the calibration reports.
    sigma = np.sqrt(np.diag(np.array(unc["covariance"]["matrix"])))
    np.testing.assert_allclose(sigma, [result.sigma[n] for n in result.free], rtol=1e-9)
    ground = mapping.GroundSpec(Ground.PLANE)
    mapper = mapping.mapper_for(metas[2], doc, ground, drone.epsg)
    calibrated = mapping.error_model(mapper, doc, ground)
    assert calibrated.source == "calibration"
    # The tilt and the heading σ each come from the four photos (and the
    # prior's one): their degrees of freedom split the pooled count, and
    # each is widened by its own.
    photo = doc["uncertainty"]["photo_sigma"]
    assert photo["tilt_dof"] + photo["heading_dof"] == pytest.approx(photo["attitude_dof"])
    assert calibrated.photo_dof[:2] == (photo["tilt_dof"], photo["heading_dof"])
    widened = np.diag(calibrated.input_cov())[len(uncertainty.NAMES):][:3]
    ratio = widened / np.square(calibrated.photo_sigma[:3])
    np.testing.assert_allclose(ratio, [uncertainty.widening_factor(photo["tilt_dof"])] * 2
                               + [uncertainty.widening_factor(photo["heading_dof"])])
    assert ratio[2] > ratio[0] > 1.0
    old = cf.read_calibration(os.path.join(os.path.dirname(__file__), "fixtures",
                                           fx.FIXTURES["rigorous_v2"]))
    assert mapping.error_model(mapping.mapper_for(metas[2], old, ground, drone.epsg), old,
                               ground).source == "metadata"
    # Calibrated error bars are tighter than the metadata's.
    col, row = [2000.0], [1500.0]
    with_cal = mapping.ground_errors(mapper, doc, ground, col, row).h95_m[0]
    without = mapping.ground_errors(mapping.mapper_for(metas[2], None, ground, drone.epsg),
                                    None, ground, col, row).h95_m[0]
    assert 0.0 < with_cal < without


def test_the_paper_method_offers_the_radius_of_its_residuals():
    import calibration_fixtures as fx

    from directgeo.core.io import calibration_file as cf
    doc = cf.read_calibration(os.path.join(os.path.dirname(__file__), "fixtures",
                                           fx.FIXTURES["paper_v1"]))
    residuals = np.concatenate([p["residuals_m"] for p in doc["photos"]])
    radius = mapping.paper_radius_m(doc)
    # r95 of a circular normal with the residuals' rms: rms·√(ln 20).
    assert radius == pytest.approx(np.sqrt(np.mean(residuals ** 2)) * math.sqrt(math.log(20)))
    meta = fx.paper_photos()[0]
    ground = mapping.GroundSpec(Ground.PLANE)
    mapper = mapping.mapper_for(meta, doc, ground, meta.utm_epsg)
    e = mapping.ground_errors(mapper, doc, ground, [100.0, 200.0], [100.0, 150.0])
    np.testing.assert_allclose(e.h95_m, radius)
    assert np.isnan(e.major_m).all() and np.isnan(e.z95_m).all()
    assert np.isnan(mapping.pixel_errors_px95(mapper, doc, ground, [[0.0, 0.0, 0.0]], [True]))


def test_an_rtk_flights_held_offset_takes_what_the_references_said_of_it(tmp_path):
    # An RTK nadir survey: the references in the ground's frame show no
    # clear offset of the flight's base (adjustment.trusted_significance),
    # so the offset is held — with the σ its fit gave it, which together
    # with the base's a-priori σ bounds it tighter than the metadata alone.
    import scenarios

    result = scenarios.nadir_rtk_footprints(tmp_path)[-1]
    assert not set(adjustment.OFFSETS) & set(result.free)
    unc = result.to_doc()["uncertainty"]
    held = unc["held_sigma"]
    assert set(adjustment.OFFSETS) <= set(held)
    # Horizontally the four footprints bound it to decimetres; its height
    # trades with the focal over flat ground, and cancels on the metadata
    # plane.
    assert all(0.0 < held[n] < 0.5 for n in ("offset_east_m", "offset_north_m"))
    photo_sigma = unc["photo_sigma"]
    assert photo_sigma["tilt_dof"] + photo_sigma["heading_dof"] == pytest.approx(
        photo_sigma["attitude_dof"])
    # Nadir: the boresight about the optical axis is the heading's taker.
    assert photo_sigma["heading_dof"] == pytest.approx(len(result.photos) + 1 - 1, abs=0.01)

    meta = photo(tmp_path, rtk_flag=50, rtk_std=(0.01, 0.01, 0.02))
    calibrated = uncertainty.calibration_error_model(meta, result.to_doc(), "dewarp", False)
    prior = uncertainty.metadata_error_model(meta, "dewarp", False)
    east = adjustment.NAMES.index("offset_east_m")
    combined = 1.0 / math.sqrt(1.0 / held["offset_east_m"] ** 2
                               + 1.0 / uncertainty.RTK_FRAME_HORIZONTAL_SIGMA_M ** 2)
    # Only the offset's own variance is compared: the transfer through the
    # held sensitivity adds nothing to the held parameter's diagonal.
    assert calibrated.parameter_cov[east, east] == pytest.approx(combined ** 2, rel=1e-9)
    assert calibrated.parameter_cov[east, east] < prior.parameter_cov[east, east]
    on_plane = uncertainty.calibration_error_model(meta, result.to_doc(), "dewarp", True)
    up = adjustment.NAMES.index("offset_up_m")
    assert on_plane.parameter_cov[up, up] == 0.0


def test_a_gnss_flights_position_sigma_keeps_the_sources_height_to_width_ratio(tmp_path):
    # The calibration fits one σ for the three axes of the photos' GNSS
    # errors; the error bars share its variance out as the sources do
    # (height 3.6 m against 2.1 m across).
    import scenarios

    result = scenarios.oblique_hills_gcps(tmp_path)[-1]
    photo = result.to_doc()["uncertainty"]["photo_sigma"]
    east, north, up = photo["position_m"]
    assert east == pytest.approx(north)
    assert up / east == pytest.approx(uncertainty.GNSS_VERTICAL_SIGMA_M
                                      / uncertainty.GNSS_HORIZONTAL_SIGMA_M)


def test_a_gnss_flights_held_offset_leaves_the_photos_their_own_position_sigma(
        tmp_path, monkeypatch):
    # The offset of a GNSS flight the references do not determine is held
    # at zero; refitted so, each photo's position error takes the flight's
    # common part (here a 3 m barometric bias), and its σ beside the held
    # offset's would count that part twice.  The error bars take the
    # photos' σ of the fit that still had the offset, and the offset the σ
    # that fit gave it with the GNSS's common part as its prior.  (The
    # offset is made undetermined by its threshold: these references do
    # determine it.)
    import scenarios

    free_fit = scenarios.oblique_hills_gcps(tmp_path / "free")[-1]
    assert set(adjustment.OFFSETS) <= set(free_fit.free)
    threshold = adjustment.DETERMINED_SIGMA.copy()
    threshold[[adjustment.NAMES.index(n) for n in adjustment.OFFSETS]] = 1e-6
    monkeypatch.setattr(adjustment, "DETERMINED_SIGMA", threshold)
    result = scenarios.oblique_hills_gcps(tmp_path / "held")[-1]
    assert not set(adjustment.OFFSETS) & set(result.free)
    unc = result.to_doc()["uncertainty"]
    held = unc["held_sigma"]
    assert all(0.0 < held[n] < 2.0 for n in adjustment.OFFSETS)
    position = np.array(unc["photo_sigma"]["position_m"])
    free_position = np.array(free_fit.to_doc()["uncertainty"]["photo_sigma"]["position_m"])
    np.testing.assert_allclose(position, free_position, rtol=0.05)
    assert position[2] < 2.0  # not the 3 m bias's
    # Estimated with the offsets free: the three of them took three of the
    # photos' position components.
    assert unc["photo_sigma"]["position_dof"] == pytest.approx(
        3 * (len(result.photos) + adjustment.PRIOR_DOF) - 3)

    meta = photo(tmp_path, rtk_flag=0)
    calibrated = uncertainty.calibration_error_model(meta, result.to_doc(), "dewarp", False)
    east = adjustment.NAMES.index("offset_east_m")
    common = uncertainty.GNSS_HORIZONTAL_SIGMA_M / math.sqrt(2.0)
    combined = 1.0 / math.sqrt(1.0 / held["offset_east_m"] ** 2 + 1.0 / common ** 2)
    assert calibrated.parameter_cov[east, east] == pytest.approx(combined ** 2, rel=1e-9)
