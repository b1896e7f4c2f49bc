"""core.measure: ground lengths and areas, point in footprint, photos at a
place, the heading arrow."""

import math

import numpy as np
import pytest
from pyproj import Geod

from directgeo.core import mapping
from directgeo.core.geometry import geodesy, measure
from directgeo.core.io.metadata import PhotoMetadata

EPSG = 32651  # WGS 84 / UTM 51N
X0, Y0 = 300000.0, 2730000.0  # 200 km west of the central meridian: scale factor ≈ 1.0001


def lonlat(x, y):
    return geodesy.utm_to_lonlat(np.asarray(x, dtype=float), np.asarray(y, dtype=float), EPSG)


def test_segments_total_and_grid_against_pyproj():
    pts = [(X0, Y0), (X0 + 300.0, Y0 + 400.0), (X0 + 300.0, Y0 - 100.0)]
    m = measure.measure(pts, EPSG)
    assert m.segments_grid_m == pytest.approx((500.0, 500.0), abs=1e-9)
    lon, lat = lonlat(*np.array(pts).T)
    _, _, expected = Geod(ellps="WGS84").inv(lon[:-1], lat[:-1], lon[1:], lat[1:])
    assert m.segments_m == pytest.approx(tuple(expected), abs=1e-6)
    assert m.total_m == pytest.approx(sum(expected))
    assert m.total_grid_m == pytest.approx(1000.0)
    # The grid stretches distances this far from the central meridian.
    assert 1.00005 < m.total_grid_m / m.total_m < 1.00015
    assert not m.closed and m.area_m2 is None and m.area_grid_m2 is None


def test_closed_square_area_and_closing_segment():
    square = [(X0, Y0), (X0 + 100.0, Y0), (X0 + 100.0, Y0 + 100.0), (X0, Y0 + 100.0)]
    m = measure.measure(square, EPSG, closed=True)
    assert m.closed
    assert len(m.segments_m) == 4
    assert m.segments_grid_m == pytest.approx((100.0,) * 4)
    assert m.area_grid_m2 == pytest.approx(10000.0)
    k = m.total_grid_m / m.total_m  # the scale factor, squared for areas
    assert m.area_m2 == pytest.approx(10000.0 / k ** 2, rel=1e-5)
    # Either orientation gives a positive area.
    assert measure.measure(square[::-1], EPSG, closed=True).area_m2 == pytest.approx(m.area_m2)


def test_degenerate_measurements():
    assert measure.measure([], EPSG).segments_m == ()
    assert measure.measure([(X0, Y0, 10.0)], EPSG).total_m == 0.0
    two = measure.measure([(X0, Y0), (X0 + 10.0, Y0)], EPSG, closed=True)
    assert not two.closed and two.area_m2 is None and len(two.segments_m) == 1


def test_polygon_area_grid_ignores_a_repeated_first_vertex():
    tri = [(0.0, 0.0), (4.0, 0.0), (0.0, 3.0)]
    assert measure.polygon_area_grid_m2(tri) == pytest.approx(6.0)
    assert measure.polygon_area_grid_m2(tri + tri[:1]) == pytest.approx(6.0)


@pytest.mark.parametrize("point, inside", [
    ((1.0, 1.0), True), ((3.0, 3.0), False),   # in the notch of the L
    ((3.5, 0.5), True), ((-0.1, 1.0), False), ((1.0, 4.1), False), ((0.5, 3.5), True)])
def test_point_in_a_concave_polygon(point, inside):
    ell = [(0, 0), (4, 0), (4, 2), (2, 2), (2, 4), (0, 4)]
    assert measure.point_in_polygon(*point, ell) is inside
    assert measure.point_in_polygon(*point, ell + ell[:1]) is inside


def test_point_in_polygon_refuses_degenerate_rings():
    assert not measure.point_in_polygon(0.5, 0.5, [(0, 0), (1, 1)])
    assert not measure.point_in_polygon(0.5, 0.5, [(0, 0), (1, 0), (np.nan, 1)])


def square(cx, cy, half):
    return [(cx - half, cy - half), (cx + half, cy - half), (cx + half, cy + half),
            (cx - half, cy + half)]


def test_photos_containing_nearest_camera_first():
    footprints = [square(0, 0, 50), square(60, 0, 50), None, square(500, 0, 50),
                  square(30, 0, 50)]
    positions = [(0, 0), (60, 0), (30, 0), (500, 0), (np.nan, np.nan)]
    order = measure.photos_containing(40.0, 0.0, footprints, positions)
    # Cameras 1 (20 m) then 0 (40 m); photo 4 has no position; photo 2 no footprint.
    assert order == [1, 0, 4]
    assert measure.photos_containing(1000.0, 0.0, footprints, positions) == []
    assert measure.photos_containing(0.0, 0.0, [], []) == []


def test_pick_photo_by_camera_then_footprint():
    footprints = [square(0, 0, 50), square(60, 0, 50)]
    positions = [(0, 0), (60, 0)]
    assert measure.pick_photo(57.0, 1.0, footprints, positions, tolerance_m=5.0) == 1
    # Nearer camera 0 but outside the tolerance: the footprints decide, nearest camera.
    assert measure.pick_photo(25.0, 0.0, footprints, positions, tolerance_m=5.0) == 0
    assert measure.pick_photo(35.0, 0.0, footprints, positions, tolerance_m=5.0) == 1
    assert measure.pick_photo(300.0, 0.0, footprints, positions, tolerance_m=5.0) is None
    assert measure.pick_photo(0.0, 0.0, [], [], tolerance_m=5.0) is None


def nadir_mapper(yaw_deg, pitch_deg=-90.0):
    meta = PhotoMetadata(photo="p.jpg", path="/p.jpg", lat=24.68, lon=120.95, abs_alt=150.0,
                         rel_alt=100.0, yaw=yaw_deg, pitch=pitch_deg, roll=0.0,
                         focal35_mm=24.0, width=4000, height=3000, frame_width=4000,
                         frame_height=3000)
    return mapping.mapper_for(meta, None, mapping.GroundSpec(), geodesy.utm_epsg(120.95, 24.68))


@pytest.mark.parametrize("yaw", [0.0, 90.0, -135.0])
def test_heading_arrow_points_along_the_yaw(yaw):
    mapper = nadir_mapper(yaw)
    shaft, head = measure.heading_arrow(mapper)
    assert shaft[0] == pytest.approx(mapper.position[:2])
    dx, dy = shaft[1] - shaft[0]
    gamma = geodesy.meridian_convergence_deg(120.95, 24.68, mapper.epsg)
    azimuth = math.degrees(math.atan2(dx, dy))
    assert ((azimuth - (yaw - gamma) + 180.0) % 360.0 - 180.0) == pytest.approx(0.0, abs=1e-6)
    # A quarter of the image height up from the centre: 100 m · (H/4) / f.
    f = 24.0 * math.hypot(4000, 3000) / math.hypot(36.0, 24.0)
    assert math.hypot(dx, dy) == pytest.approx(100.0 * 750.0 / f, rel=1e-6)
    assert head.shape == (3, 2) and head[1] == pytest.approx(shaft[1])


def test_heading_arrow_of_a_camera_that_sees_no_ground():
    assert measure.heading_arrow(nadir_mapper(0.0, pitch_deg=30.0)) is None
