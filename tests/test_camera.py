"""Interior orientation: the metadata priority chain, resized copies, lens."""

import math

import numpy as np
import pytest

from directgeo.core import camera
from directgeo.core.metadata import read_photo
from photofactory import PhotoSpec, write_photo

DEWARP = (3657.02, 3650.62, -4.03, 23.1, -0.267098, 0.111977, 0.000924881, 0.0000882056,
          -0.0331614)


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
    intr = camera.Intrinsics(5472, 3648, *DEWARP[:2], 2736 - 4.03, 1824 + 23.1,
                             k1=DEWARP[4], k2=DEWARP[5], p1=DEWARP[6], p2=DEWARP[7],
                             k3=DEWARP[8])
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


def test_rays_behind_the_camera_have_no_pixel():
    intr = camera.Intrinsics(100, 80, 50.0, 50.0, 50.0, 40.0)
    col, row, in_front = camera.ray_to_pixel(intr, np.array([[0.0, 0.0, 1.0], [0.1, 0.0, -1.0]]))
    assert in_front.tolist() == [True, False]
    assert (col[0], row[0]) == (50.0, 40.0)
    assert np.isnan(col[1]) and np.isnan(row[1])
