"""Interior orientation: the metadata priority chain, resized copies, lens."""

import math

import numpy as np
import pytest
from photofactory import PhotoSpec, write_photo

from directgeo.core.geometry import camera, terrain
from directgeo.core.io.metadata import read_photo

DEWARP = (3657.02, 3650.62, -4.03, 23.1, -0.267098, 0.111977, 0.000924881, 0.0000882056,
          -0.0331614)


def dewarp_lens():
    """The Phantom 4 RTK lens of DEWARP (strong barrel)."""
    return camera.Intrinsics(5472, 3648, *DEWARP[:2], 2736 - 4.03, 1824 + 23.1, k1=DEWARP[4],
                             k2=DEWARP[5], p1=DEWARP[6], p2=DEWARP[7], k3=DEWARP[8])


def intrinsics(tmp_path, **kw):
    meta = read_photo(write_photo(tmp_path / "p.jpg", PhotoSpec(**kw)))
    return camera.intrinsics_from_metadata(meta)


def test_dewarp_comes_first(tmp_path):
    intr = intrinsics(tmp_path, width=5472, height=3648, dewarp=DEWARP,
                      calibrated_focal_px=3666.67, calibrated_center=(2736, 1824))
    assert intr.source == camera.SOURCE_DEWARP
    assert (intr.fx, intr.fy) == (3657.02, 3650.62)
    # DewarpData's cx, cy are offsets from the image centre.
    assert (intr.cx, intr.cy) == pytest.approx((2736 - 4.03, 1824 + 23.1))
    assert (intr.k1, intr.k2, intr.p1, intr.p2, intr.k3) == DEWARP[4:]


def test_calibrated_focal_then_focal_plane_then_35mm(tmp_path):
    intr = intrinsics(tmp_path, width=5472, height=3648, calibrated_focal_px=3666.67,
                      calibrated_center=(2730.0, 1830.0), focal_plane_res=(400.0, 4))
    assert intr.source == camera.SOURCE_CALIBRATED
    assert (intr.fx, intr.cx, intr.cy) == (3666.67, 2730.0, 1830.0)
    assert not intr.has_distortion

    intr = intrinsics(tmp_path, width=5472, height=3648, focal_plane_res=(400.0, 4))
    assert intr.source == camera.SOURCE_FOCAL_PLANE
    assert intr.fx == pytest.approx(8.8 * 400.0)

    intr = intrinsics(tmp_path, width=5472, height=3648)
    assert intr.source == camera.SOURCE_FOCAL35
    assert intr.fx == pytest.approx(24 * math.hypot(5472, 3648) / 43.2666, rel=1e-4)
    assert (intr.cx, intr.cy) == (2736.0, 1824.0)


def test_no_focal_means_no_intrinsics(tmp_path):
    assert intrinsics(tmp_path, focal_mm=None, focal35_mm=None) is None


def test_resized_copy_scales_focal_and_centre(tmp_path):
    full = intrinsics(tmp_path, width=5472, height=3648, dewarp=DEWARP)
    quarter = intrinsics(tmp_path, width=1368, height=912, exif_width=5472, exif_height=3648,
                         dewarp=DEWARP)
    assert (quarter.width, quarter.height) == (1368, 912)
    assert quarter.fx == pytest.approx(full.fx / 4)
    assert quarter.cy == pytest.approx(full.cy / 4)
    assert quarter.k1 == full.k1
    # The same ray lands on the same relative image position.
    ray = camera.pixel_to_ray(full, 4000.0, 3000.0)
    col, row, _ = camera.ray_to_pixel(quarter, ray)
    assert (col, row) == pytest.approx((1000.0, 750.0), abs=1e-6)


def test_distortion_round_trip_over_the_whole_frame():
    intr = dewarp_lens()
    col, row = np.meshgrid(np.linspace(0, 5472, 41), np.linspace(0, 3648, 31))
    rays = camera.pixel_to_ray(intr, col, row)
    assert np.allclose(np.linalg.norm(rays, axis=-1), 1.0)
    back_col, back_row, in_front = camera.ray_to_pixel(intr, rays)
    assert in_front.all()
    assert np.abs(back_col - col).max() < 1e-6
    assert np.abs(back_row - row).max() < 1e-6
    # Barrel distortion: a corner pixel's ray is wider than the pinhole one.
    pinhole = intr.with_changes(k1=0, k2=0, k3=0, p1=0, p2=0)
    assert camera.pixel_to_ray(intr, 0.0, 0.0)[0] < camera.pixel_to_ray(pinhole, 0.0, 0.0)[0]



def test_many_points_through_the_table_match_the_full_iteration():
    """From TABLE_MIN_POINTS pixels on, undistortion starts from a table;
    the rays must be the same as one pixel at a time would give, on the
    image and off it (pixels beyond the table take the full iteration)."""
    intr = dewarp_lens()
    rng = np.random.default_rng(3)
    n = camera.TABLE_MIN_POINTS
    col = rng.uniform(-600, 5472 + 600, n)
    row = rng.uniform(-400, 3648 + 400, n)
    col[:4], row[:4] = [0, 5472, 0, 5472], [0, 0, 3648, 3648]  # the corners
    many = camera.pixel_to_ray(intr, col, row)
    few = np.concatenate([camera.pixel_to_ray(intr, c, r) for c, r in
                          zip(np.array_split(col, 50), np.array_split(row, 50))])
    defined = np.isfinite(many).all(axis=1)
    assert np.array_equal(defined, np.isfinite(few).all(axis=1))
    assert np.abs(many[defined] - few[defined]).max() < 1e-8
    on_image = (col >= 0) & (col <= 5472) & (row >= 0) & (row <= 3648)
    assert defined[on_image].all()
    back_col, back_row, _ = camera.ray_to_pixel(intr, many[defined])
    assert np.abs(back_col - col[defined]).max() < 1e-5
    assert np.abs(back_row - row[defined]).max() < 1e-5


def test_pixels_beyond_the_lens_model_have_no_ray():
    """This barrel lens's polynomial reaches a distorted radius of 0.924 and
    folds back: a pixel farther out (off the image, past the corners) has no
    ray — NaN, and no ground point — not whatever Newton stopped at."""
    intr = dewarp_lens()
    far_col = intr.cx + 0.95 * intr.fx  # distorted radius 0.95 along the row
    rays = camera.pixel_to_ray(intr, np.array([intr.cx, far_col]), np.array([intr.cy] * 2))
    assert np.isfinite(rays[0]).all() and np.isnan(rays[1]).all()
    points, ok, _ = terrain.intersect(terrain.Plane(0.0), (0.0, 0.0, 100.0), rays @ np.diag(
        [1.0, -1.0, -1.0]))
    assert ok.tolist() == [True, False] and np.isnan(points[1]).all()

def test_rays_behind_the_camera_have_no_pixel():
    intr = camera.Intrinsics(100, 80, 50.0, 50.0, 50.0, 40.0)
    col, row, in_front = camera.ray_to_pixel(intr, np.array([[0.0, 0.0, 1.0], [0.1, 0.0, -1.0]]))
    assert in_front.tolist() == [True, False]
    assert (col[0], row[0]) == (50.0, 40.0)
    assert np.isnan(col[1]) and np.isnan(row[1])


def test_focal_from_the_35mm_equivalent_of_a_16_9_photo_uses_the_sensor_frame(tmp_path):
    """The rule of ``camera.WIDE_ASPECT``: the 35 mm equivalent (Exif
    FocalLengthIn35mmFilm; the focal of equal diagonal angle of view, CIPA
    DCG-001) describes the sensor's full frame.  DJI states the Phantom 3
    Professional camera (FC300S, 6.17 × 4.55 mm 4:3 sensor, 3.61 mm lens) as
    "20 mm equivalent, FOV 94°": 94° is the diagonal of the 4:3 frame
    (2·atan(43.27 / 40) = 94.5°), not of its 16:9 photos (88.9°), which keep
    the sensor's width and crop its height.  So the diagonal is W·5/4."""
    intr = intrinsics(tmp_path, width=4000, height=2250, model="FC300S", focal_mm=3.61,
                      focal35_mm=20)
    assert intr.source == camera.SOURCE_FOCAL35
    assert intr.fx == pytest.approx(20 * 4000 * 5 / 4 / 43.2666, rel=1e-4)
    assert round(intr.fx) == 2311  # the 16:9 diagonal gave 2121 px
    physics = 3.61 / (6.17 / 4000)  # 2340 px; an SfM of that flight: 2224 px
    assert abs(intr.fx / physics - 1) < 0.015
    assert abs(20 * math.hypot(4000, 2250) / 43.2666 / physics - 1) > 0.09
    # The same camera without its focal in mm: the sensor is taken as 4:3.
    assert intrinsics(tmp_path, width=4000, height=2250, focal_mm=None,
                      focal35_mm=20).fx == pytest.approx(intr.fx)


def test_a_16_9_photo_of_a_3_2_sensor_uses_the_3_2_frame(tmp_path):
    # Phantom 4 Pro (FC6310, 1-inch 13.2 × 8.8 mm, 8.8 mm lens, 24 mm
    # equivalent: crop 2.73) in 16:9, 5472 × 3078: the physics gives 3648 px.
    intr = intrinsics(tmp_path, width=5472, height=3078, focal_mm=8.8, focal35_mm=24)
    assert intr.fx == pytest.approx(8.8 / (13.2 / 5472), rel=2e-3)


@pytest.mark.parametrize("width, height, focal_mm, focal35", [
    (4000, 3000, 3.61, 20), (5472, 3648, 8.8, 24), (8192, 5460, 35.0, 35),
    (5280, 3956, 12.29, 24), (3000, 4000, 3.61, 20), (1000, 1000, 4.0, 24)])
def test_full_frames_keep_their_own_diagonal(tmp_path, width, height, focal_mm, focal35):
    intr = intrinsics(tmp_path, width=width, height=height, focal_mm=focal_mm,
                      focal35_mm=focal35)
    assert intr.fx == pytest.approx(focal35 * math.hypot(width, height) / 43.2666, rel=1e-4)
