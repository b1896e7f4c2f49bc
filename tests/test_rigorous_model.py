"""The rigorous camera model: DJI's rotation convention, ground models and
ray casting, pixel ↔ ground round trips, footprints."""

import dataclasses
import math

import numpy as np
import pytest
from photofactory import PhotoSpec, write_photo

from directgeo.core.geometry import camera, geodesy, rotation, terrain
from directgeo.core.io import metadata
from directgeo.core.io.metadata import read_photo
from directgeo.core.rigorous import projection

DEWARP = (3657.02, 3650.62, -4.03, 23.1, -0.267098, 0.111977, 0.000924881, 0.0000882056,
          -0.0331614)


def axes(yaw, pitch, roll, gamma=0.0):
    """Camera x (image right), y (image down), z (view) in ENU."""
    r = rotation.enu_from_cam(yaw, pitch, roll, gamma)
    return r[:, 0], r[:, 1], r[:, 2]


def test_dji_convention_nadir_and_level():
    x, y, z = axes(0.0, -90.0, 0.0)
    assert np.allclose(z, [0, 0, -1])        # looks down
    assert np.allclose(x, [1, 0, 0])         # image right is east
    assert np.allclose(y, [0, -1, 0])        # image top is north
    x, y, z = axes(90.0, -90.0, 0.0)
    assert np.allclose(y, [-1, 0, 0])        # heading east: image top is east
    x, y, z = axes(0.0, 0.0, 0.0)
    assert np.allclose(z, [0, 1, 0])         # level, looking north
    assert np.allclose(y, [0, 0, -1])        # image down is down
    x, y, z = axes(30.0, -60.0, 0.0)
    assert z[2] == pytest.approx(-math.sin(math.radians(60)))
    assert math.degrees(math.atan2(z[0], z[1])) == pytest.approx(30.0)


def test_roll_turns_the_image_not_the_view():
    for yaw, pitch in ((0, -90), (45, -60), (-120, -30)):
        x0, y0, z0 = axes(yaw, pitch, 0.0)
        x1, y1, z1 = axes(yaw, pitch, 180.0)
        assert np.allclose(z0, z1)
        assert np.allclose(x0, -x1) and np.allclose(y0, -y1)
        _, _, z2 = axes(yaw, pitch, 10.0)
        assert np.allclose(z0, z2)  # roll is about the optical axis


def test_nadir_is_not_degenerate():
    # The rotation comes straight from the angles: continuous through
    # pitch −90° (no jump, unlike the paper's Euler search), and yaw still
    # turns the image there.
    for yaw in (0.0, 37.0, -120.0):
        at = rotation.enu_from_cam(yaw, -90.0, 0.0)
        near = rotation.enu_from_cam(yaw, -90.0 + 1e-4, 0.0)
        assert np.abs(at - near).max() < 1e-5
    x_a, _, _ = axes(0.0, -90.0, 0.0)
    x_b, _, _ = axes(90.0, -90.0, 0.0)
    assert np.allclose(x_b, [0, -1, 0]) and not np.allclose(x_a, x_b)


def test_convergence_turns_true_north_into_grid():
    _, y, _ = axes(0.0, -90.0, 0.0, gamma=1.5)
    # Image top points to true north, which is at grid azimuth −γ.
    assert math.degrees(math.atan2(-y[0], -y[1])) == pytest.approx(-1.5)


def test_mountings_are_the_24_rotations():
    m = rotation.mountings()
    assert m.shape == (24, 3, 3)
    assert np.allclose(m[0], rotation.R_GIMBAL_FROM_CAM)
    for r in m:
        assert np.allclose(r @ r.T, np.eye(3)) and np.linalg.det(r) == pytest.approx(1.0)
    assert len({tuple(r.ravel()) for r in m}) == 24


def test_small_rotation_matches_axis_rotations():
    assert np.allclose(rotation.small_rotation(np.array([0.0, 0.0, 0.3])), rotation.rot_z(0.3))
    assert np.allclose(rotation.small_rotation(np.array([0.2, 0.0, 0.0])), rotation.rot_x(0.2))
    assert np.allclose(rotation.small_rotation(np.zeros(3)), np.eye(3))


def tilted_dem(a=0.1, b=-0.05, c=100.0, n=200, cell=1.0):
    """A DEM of the plane z = a·x + b·y + c (bilinear reproduces it exactly)."""
    xs = (np.arange(n) + 0.5) * cell
    ys = n * cell - (np.arange(n) + 0.5) * cell
    gx, gy = np.meshgrid(xs, ys)
    return terrain.Dem(heights=a * gx + b * gy + c, x0=0.0, y0=n * cell, dx=cell, dy=cell)


def test_dem_bilinear_and_outside():
    dem = tilted_dem()
    assert dem.height(50.3, 120.7) == pytest.approx(0.1 * 50.3 - 0.05 * 120.7 + 100.0)
    assert np.isnan(dem.height(-1.0, 50.0))
    assert np.isnan(dem.height(50.0, 250.0))


def test_rays_on_a_dem_hit_the_analytic_surface():
    dem = tilted_dem()
    origin = np.array([100.0, 100.0, 300.0])
    rng = np.random.default_rng(4)
    d = np.column_stack([rng.uniform(-0.4, 0.4, 500), rng.uniform(-0.4, 0.4, 500),
                         -np.ones(500)])
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    points, ok, t = terrain.intersect(dem, origin, d)
    assert ok.all()
    # exact: origin + t d on z = a x + b y + c
    a, b, c = 0.1, -0.05, 100.0
    t_true = (a * origin[0] + b * origin[1] + c - origin[2]) / (d[:, 2] - a * d[:, 0] - b * d[:, 1])
    assert np.abs(t - t_true).max() < 1e-3
    assert np.allclose(points, origin + t_true[:, None] * d, atol=1e-3)


def test_rays_meet_ground_at_the_dem_s_lowest_height():
    # A flat floor is the DEM's lowest height: marching that stopped there
    # lost rays to rounding (a ground point 120 m ahead had no pixel ray).
    flat = tilted_dem(a=0.0, b=0.0, c=50.0)
    walled = flat.heights.copy()
    walled[:, 150:] = 110.0  # a higher part, so the floor is not the top too
    for dem in (flat, terrain.Dem(walled, flat.x0, flat.y0, flat.dx, flat.dy)):
        origin = np.array([60.0, 100.0, 150.0])
        rng = np.random.default_rng(8)
        targets = np.column_stack([rng.uniform(1.0, 140.0, 4000), rng.uniform(1.0, 199.0, 4000),
                                   np.full(4000, 50.0)])
        d = targets - origin
        points, ok, _ = terrain.intersect(dem, origin, d / np.linalg.norm(d, axis=1)[:, None])
        assert ok.all()
        assert np.abs(points - targets).max() < 1e-3


def test_dem_misses_are_flagged_not_wrong():
    dem = tilted_dem()
    heights = dem.heights.copy()
    heights[90:110, 90:110] = np.nan
    holey = terrain.Dem(heights=heights, x0=dem.x0, y0=dem.y0, dx=dem.dx, dy=dem.dy)
    origin = np.array([100.0, 100.0, 300.0])
    rays = np.array([[0.0, 0.0, -1.0],          # straight into the no-data hole
                     [1.0, 0.0, 0.0],           # horizontal: leaves the DEM
                     [0.0, 0.0, 1.0],           # up
                     [0.3, 0.3, -1.0]])         # a good one
    rays /= np.linalg.norm(rays, axis=1, keepdims=True)
    points, ok, t = terrain.intersect(holey, origin, rays)
    assert ok.tolist() == [False, False, False, True]
    assert np.isnan(points[:3]).all() and np.isnan(t[:3]).all()
    # A camera under the ground gets nothing.
    _, ok, _ = terrain.intersect(dem, np.array([100.0, 100.0, 50.0]), rays[3:])
    assert not ok.any()


def rough_surface_model(seed=3, needles=True):
    """A surface model as a DSM is: gentle ground, box buildings, needle
    trees one cell wide (``needles``), and no-data holes."""
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:160, 0:200]
    heights = 60.0 + 0.05 * x + 3.0 * np.sin(y / 9.0)
    for _ in range(25):
        r, c = rng.integers(0, 150), rng.integers(0, 190)
        heights[r:r + rng.integers(3, 10), c:c + rng.integers(3, 10)] += rng.uniform(5, 25)
    if needles:
        heights[rng.integers(0, 160, 300), rng.integers(0, 200, 300)] += rng.uniform(3, 30, 300)
    heights[rng.integers(0, 155, 20)[:, None] + np.arange(3), rng.integers(0, 195, 20)[:, None]
            + np.arange(3)] = np.nan
    return terrain.Dem(heights=heights, x0=0.0, y0=128.0, dx=0.8, dy=0.8)


def test_the_clearance_bound_holds_everywhere_near_its_block():
    dem = rough_surface_model()
    rows, cols = dem.heights.shape
    rng = np.random.default_rng(5)
    for b in terrain.CLEARANCE_BLOCKS:
        top = dem.clearance_bound(b)
        fc, fr = rng.uniform(0, cols - 1, 20000), rng.uniform(0, rows - 1, 20000)
        # A second point less than b cells away each way.
        gc = np.clip(fc + rng.uniform(-b, b, fc.size) * 0.999, 0, cols - 1)
        gr = np.clip(fr + rng.uniform(-b, b, fr.size) * 0.999, 0, rows - 1)
        x, y = dem.x0 + (gc + 0.5) * dem.dx, dem.y0 - (gr + 0.5) * dem.dy
        h = dem.height(x, y)
        bound = top[np.minimum((fr / b).astype(int), top.shape[0] - 1),
                    np.minimum((fc / b).astype(int), top.shape[1] - 1)]
        seen = np.isfinite(h)
        assert seen.sum() > 15000
        assert np.all(h[seen] <= bound[seen])


def test_skipping_over_clear_ground_meets_the_first_crossing(monkeypatch):
    # Rays from an oblique camera over a surface model with buildings and
    # no-data holes.  Where a ray's path stays over data up to a metre past
    # its first crossing (a march of 2 cm finds it: the truth), the skips
    # (terrain.CLEARANCE_BLOCKS) find that crossing, as plain sphere tracing
    # does.  (Over no-data, or a step's length past it, the march stops
    # where a step lands in it, with or without skips; ground thinner than
    # the half-cell step is not promised: see _intersect_dem.)
    dem = rough_surface_model(needles=False)
    origin = np.array([20.0, 20.0, 160.0])
    rng = np.random.default_rng(6)
    n = 1500
    azimuth, down = rng.uniform(0.2, 1.4, n), rng.uniform(0.25, 1.2, n)
    d = np.column_stack([np.cos(azimuth), np.sin(azimuth), -np.tan(down)])
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    _, ok, t = terrain.intersect(dem, origin, d)
    march = np.arange(0.0, 320.0, 0.02)
    truth = np.full(n, np.nan)
    clear = np.zeros(n, dtype=bool)
    for i in range(n):
        q = origin + march[:, None] * d[i]
        f = q[:, 2] - dem.height(q[:, 0], q[:, 1])
        stop = int(np.argmax((f <= 0) | ~np.isfinite(f)))
        if f[stop] <= 0 and np.isfinite(f[stop:stop + 50]).all():
            clear[i], truth[i] = True, march[stop]
    assert clear.sum() > 700
    assert ok[clear].all()
    assert np.abs(t[clear] - truth[clear]).max() < 0.021
    monkeypatch.setattr(terrain, "CLEARANCE_BLOCKS", ())
    _, plain_ok, plain_t = terrain.intersect(dem, origin, d)
    assert plain_ok[clear].all()
    assert np.abs(t[clear] - plain_t[clear]).max() < 1e-4


def test_a_ray_meets_the_dem_where_it_does_alone():
    # The crossings are refined together after the march, each ray until
    # its own bracket is small: a ray's point does not depend on the rays
    # cast with it (a photo's pixels, cast in chunks on threads, give the
    # same points as one by one).
    dem = rough_surface_model()
    origin = np.array([20.0, 20.0, 160.0])
    rng = np.random.default_rng(9)
    azimuth, down = rng.uniform(0.2, 1.4, 300), rng.uniform(0.25, 1.2, 300)
    d = np.column_stack([np.cos(azimuth), np.sin(azimuth), -np.tan(down)])
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    points, ok, t = terrain.intersect(dem, origin, d)
    assert ok.sum() > 150
    for i in range(0, 300, 7):
        p1, ok1, t1 = terrain.intersect(dem, origin, d[i:i + 1])
        assert ok1[0] == ok[i]
        if ok[i]:
            assert t1[0] == t[i] and np.array_equal(p1[0], points[i])


def model_for(tmp_path, **kw):
    spec = dict(width=5472, height=3648, dewarp=DEWARP, yaw=30.0, pitch=-70.0, roll=0.0)
    spec.update(kw)
    meta = read_photo(write_photo(tmp_path / "p.jpg", PhotoSpec(**spec)))
    return meta, projection.photo_model(meta)


@pytest.mark.parametrize("ground_kind", ["plane", "dem"])
def test_pixel_ground_pixel_round_trip(tmp_path, ground_kind):
    meta, model = model_for(tmp_path)
    if ground_kind == "plane":
        ground = terrain.Plane(meta.ground_z)
    else:
        x0, y0 = model.position[0] - 500.0, model.position[1] + 500.0
        n = 500
        xs = x0 + (np.arange(n) + 0.5) * 2.0
        ys = y0 - (np.arange(n) + 0.5) * 2.0
        gx, gy = np.meshgrid(xs, ys)
        z = meta.ground_z + 8.0 * np.sin(gx / 60.0) * np.cos(gy / 45.0)
        ground = terrain.Dem(heights=z, x0=x0, y0=y0, dx=2.0, dy=2.0)
    col, row = np.meshgrid(np.linspace(0, 5472, 25), np.linspace(0, 3648, 19))
    points, ok, _ = projection.pixel_to_ground(model, col.ravel(), row.ravel(), ground)
    assert ok.all()
    back_col, back_row, in_front, inside, _ = projection.ground_to_pixel(model, points)
    assert in_front.all() and inside.all()
    assert np.abs(back_col - col.ravel()).max() < 0.01
    assert np.abs(back_row - row.ravel()).max() < 0.01


def test_points_behind_or_outside_have_no_pixel(tmp_path):
    meta, model = model_for(tmp_path)
    behind = model.position - 100.0 * model.R_enu_from_cam[:, 2]
    far_side = model.position + np.array([0.0, 0.0, -100.0]) + 500.0 * np.array([
        -model.R_enu_from_cam[0, 2], -model.R_enu_from_cam[1, 2], 0.0])
    col, row, in_front, inside, _ = projection.ground_to_pixel(model, np.array([behind, far_side]))
    assert not in_front[0] and np.isnan(col[0])
    assert not inside[1]


def test_footprint_of_an_oblique_photo_is_clipped_at_the_horizon(tmp_path):
    meta, model = model_for(tmp_path, pitch=-10.0)
    ground = terrain.Plane(meta.ground_z)
    verts, clipped = projection.footprint(model, ground, per_edge=8, max_range_m=800.0)
    assert clipped
    assert np.isfinite(verts).all()
    horizontal = np.hypot(verts[:, 0] - model.position[0], verts[:, 1] - model.position[1])
    assert horizontal.max() <= 800.0 + 1e-6
    nadir_meta, nadir = model_for(tmp_path, pitch=-90.0)
    verts, clipped = projection.footprint(nadir, terrain.Plane(nadir_meta.ground_z))
    assert not clipped



def test_footprint_edge_off_the_dem_goes_on_to_the_level_ground(tmp_path):
    """An oblique photo on a DEM that covers only the ground near the
    camera: the far edge's rays leave the DEM and go on to the level ground
    below the camera (not to the range limit), flagged clipped."""
    meta, model = model_for(tmp_path, pitch=-50.0)
    x, y, _ = model.position
    cells = np.full((121, 121), float(meta.ground_z))  # 120 m square, 1 m cells
    dem = terrain.Dem(cells, x - 60.5, y + 60.5, 1.0, 1.0)
    plane = terrain.Plane(meta.ground_z)
    on_plane, clipped_plane = projection.footprint(model, plane, per_edge=8)
    on_dem, clipped_dem = projection.footprint(model, dem, per_edge=8)
    assert not clipped_plane and clipped_dem
    assert np.abs(on_dem - on_plane).max() < 1e-6
    far = np.hypot(on_plane[:, 0] - x, on_plane[:, 1] - y) > 60.0
    assert far.any() and not far.all()  # some rays did leave the DEM


def test_footprint_edge_off_a_sloping_dem_goes_on_at_the_height_it_left(tmp_path):
    """A photo looking north over ground that rises northwards, on a DEM
    that ends 60 m north of the camera: the far edge's rays leave the DEM
    at the height of its northern border and go on at that height, so the
    outline continues the terrain (no jump down to the ground below the
    camera), flagged clipped.  (The DEM is 2 km wide: no ray leaves it
    sideways.)"""
    meta, model = model_for(tmp_path, pitch=-40.0, yaw=0.0)
    x, y, _ = model.position
    rows = np.arange(241)  # 0.5 m rows from 60 m north to 60 m south of the camera
    y_cells = (y + 60.25) - (rows + 0.5) * 0.5
    slope = 0.2
    cells = np.repeat((meta.ground_z + slope * (y_cells - y))[:, None], 401, axis=1)
    dem = terrain.Dem(cells, x - 1002.5, y + 60.25, 5.0, 0.5)
    on_dem, clipped = projection.footprint(model, dem, per_edge=8)
    assert clipped
    north_edge_z = dem.height(x, dem.y0 - 0.25 - 1e-9)  # the last data to the north
    beyond = on_dem[:, 1] > dem.y0
    assert beyond.any()
    np.testing.assert_allclose(on_dem[beyond, 2], north_edge_z, atol=0.05)
    # Each such vertex lies on its ray: the camera, the vertex and the ray agree.
    col, row = projection.image_outline(model.intrinsics, 8)
    rays = projection.pixel_rays(model, col, row)
    along = (on_dem[beyond] - model.position) / np.linalg.norm(
        on_dem[beyond] - model.position, axis=1)[:, None]
    np.testing.assert_allclose(along, rays[beyond], atol=1e-9)


def test_nadir_footprint_size_and_gsd(tmp_path):
    meta, model = model_for(tmp_path, pitch=-90.0, yaw=0.0, dewarp=None,
                            calibrated_focal_px=3666.0, calibrated_center=(2736.0, 1824.0))
    ground = terrain.Plane(meta.ground_z)
    verts, _ = projection.footprint(model, ground, per_edge=1)  # TL, TR, BR, BL
    width = np.linalg.norm(verts[1] - verts[0])
    height = np.linalg.norm(verts[2] - verts[1])
    assert width == pytest.approx(meta.rel_alt * 5472 / 3666.0, rel=1e-6)
    assert height == pytest.approx(meta.rel_alt * 3648 / 3666.0, rel=1e-6)
    assert projection.ground_sample_distance_m(model, ground) == pytest.approx(
        meta.rel_alt / 3666.0, rel=1e-6)


def test_other_utm_zone_and_southern_hemisphere(tmp_path):
    # A photo 0.01° west of a zone border mapped in the zone to the east.
    meta, _ = model_for(tmp_path, lat=-33.9, lon=17.99, pitch=-90.0)
    assert meta.utm_epsg == 32733
    model = projection.photo_model(meta, epsg=32734)
    ground = terrain.Plane(meta.ground_z)
    pts, ok, _ = projection.pixel_to_ground(model, [2736.0 - 4.03], [1824.0 + 23.1], ground)
    lon, lat = geodesy.utm_to_lonlat(pts[0, 0], pts[0, 1], 32734)
    assert ok[0]
    assert (lon, lat) == pytest.approx((17.99, -33.9), abs=2e-6)


def test_missing_metadata_gives_a_model_error(tmp_path):
    meta = read_photo(write_photo(tmp_path / "m.jpg", PhotoSpec(yaw=None, pitch=None)))
    with pytest.raises(projection.ModelError, match="gimbal"):
        projection.photo_model(meta)
    meta = read_photo(write_photo(tmp_path / "n.jpg", PhotoSpec(lat=None, lon=None)))
    with pytest.raises(projection.ModelError, match="GPS"):
        projection.photo_model(meta)


def test_flight_yaw_option(tmp_path):
    meta = read_photo(write_photo(tmp_path / "f.jpg", PhotoSpec(yaw=10.0, flight_yaw=40.0,
                                                                pitch=-45.0)))
    a = projection.photo_model(meta, projection.Correction(yaw_source="flight"))
    b = projection.photo_model(read_photo(write_photo(
        tmp_path / "g.jpg", PhotoSpec(yaw=40.0, flight_yaw=40.0, pitch=-45.0))))
    assert np.allclose(a.R_enu_from_cam, b.R_enu_from_cam)


def test_camera_fold_radius_guards_ground_to_pixel():
    intr = camera.Intrinsics(5472, 3648, 3657.0, 3650.0, 2736.0, 1824.0, k1=-0.267, k2=0.112,
                             k3=-0.033)
    r = camera.fold_radius(intr)
    assert 1.0 < r < 2.0
    col, row, ok = camera.ray_to_pixel(intr, np.array([[0.0, 0.0, 1.0], [2.0 * r, 0.0, 1.0]]))
    assert ok.tolist() == [True, False]


def test_body_lean_is_the_aircraft_tilt_in_the_grid_frame():
    # Nose up while heading north turns the body about east; right wing down
    # about north; heading east, nose up turns it about south.
    assert np.degrees(rotation.body_tilt_rad(0.0, 10.0, 0.0)) == pytest.approx([10, 0, 0],
                                                                                abs=1e-9)
    assert np.degrees(rotation.body_tilt_rad(0.0, 0.0, 10.0)) == pytest.approx([0, 10, 0],
                                                                                abs=1e-9)
    assert np.degrees(rotation.body_tilt_rad(90.0, 10.0, 0.0)) == pytest.approx([0, -10, 0],
                                                                                 abs=1e-9)
    # Grid north is true north turned by the convergence.
    assert np.degrees(rotation.body_tilt_rad(2.0, 10.0, 0.0, 2.0)) == pytest.approx(
        [10, 0, 0], abs=1e-9)
    omega = np.array([[0.3, -0.2, 0.1], [0.0, 0.0, 0.0], [1e-7, 0.0, 0.0]])
    assert rotation.rotation_vector(rotation.small_rotation(omega)) == pytest.approx(omega)


def test_lean_is_zero_without_flight_attitudes_and_follow_turns_the_camera():
    meta = metadata.PhotoMetadata(path="a.jpg", photo="a.jpg", lat=24.68, lon=120.95,
                                  abs_alt=150.0, rel_alt=100.0, yaw=0.0, pitch=-60.0, roll=0.0,
                                  flight_yaw=0.0, flight_pitch=-20.0, flight_roll=None,
                                  width=4000, height=3000, focal35_mm=24.0)
    assert not projection.body_tilts([meta], [0.0]).any()
    leaning = dataclasses.replace(meta, flight_roll=0.0)
    plain = projection.photo_model(leaning, epsg=32651)
    follow = projection.photo_model(leaning, projection.Correction(gimbal_follow=0.05),
                                    epsg=32651)
    # 5 % of a 20° nose-down lean heading (grid) north: the camera turns 1° about east.
    turn = rotation.rotation_vector(follow.R_enu_from_cam @ plain.R_enu_from_cam.T)
    assert np.degrees(turn) == pytest.approx([-1.0, 0.0, 0.0], abs=0.02)


def test_one_photo_rotation_equals_the_array_path():
    rng = np.random.default_rng(3)
    angles = rng.uniform(-180.0, 180.0, (50, 3))
    batch = rotation.ned_from_gimbal(angles[:, 0], angles[:, 1], angles[:, 2])
    for a, r in zip(angles, batch):
        assert rotation.ned_from_gimbal(*a) == pytest.approx(r, abs=1e-14)
        assert rotation.ned_from_gimbal(*map(float, a)) == pytest.approx(r, abs=1e-14)
