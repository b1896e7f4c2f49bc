"""core.paper against the numbers of Richter & Chuklin (2024), Tables 3–8 and
the worked example, from plain numbers (no photos, no QGIS)."""

import math

import numpy as np
import pytest

from directgeo.core import paper
from directgeo.core.geometry import geodesy
from directgeo.core.io.metadata import PhotoMetadata

PI = math.pi
UTM47 = 32647
WIDTH, HEIGHT = 5280, 3956  # s_y, s_x of every photo of the paper

# Table 4 (sample 1, GPS in degrees/minutes/seconds) and Table 5 (samples 2, 3,
# angles printed in radians: −89.6°, −90°, 180° and 90.5°, −89.9°, 0°).
SAMPLES = [
    dict(photo="DJI_20221115144137_0005_V", lat_deg=29 + 53 / 60 + 18.5551 / 3600,
         lon_deg=98 + 32 / 60 + 53.3392 / 3600, abs_alt_m=394.429, rel_alt_m=45.015,
         yaw_deg=-89.5, pitch_deg=-90.0, roll_deg=180.0),
    dict(photo="DJI_20221115144142_0008_V", lat_deg=29.888483416666666,
         lon_deg=98.54785216666666, abs_alt_m=394.434, rel_alt_m=45.023,
         yaw_deg=-89.6, pitch_deg=-90.0, roll_deg=180.0),
    dict(photo="DJI_20221115144145_0010_V", lat_deg=29.888479916666665,
         lon_deg=98.54765394444445, abs_alt_m=394.381, rel_alt_m=44.981,
         yaw_deg=90.5, pitch_deg=-89.9, roll_deg=0.0),
]
TEST_PHOTO = dict(photo="DJI_20221115144415_0107_V", lat_deg=29.88916363888889,
                  lon_deg=98.54746502777778, abs_alt_m=394.384, rel_alt_m=44.996,
                  yaw_deg=-89.9, pitch_deg=0.0, roll_deg=91.5)
CAMERA = dict(width_px=WIDTH, height_px=HEIGHT, focal_mm=12.29, focal35_mm=24.0)

# Table 3: reference polygons, j = 1..4 (latitudes, longitudes).
POLYGONS_LATLON = [
    ([29.88868967, 29.88828351, 29.88828546, 29.88869161],
     [98.54838399, 98.54838175, 98.54791568, 98.54791791]),
    ([29.88868595, 29.88827971, 29.88828095, 29.88868719],
     [98.54808601, 98.54808459, 98.54761843, 98.54761985]),
    ([29.88868208, 29.88827587, 29.88827817, 29.88868367],
     [98.54788869, 98.54788645, 98.54742073, 98.54742296]),
]

TABLE5_XYZ = [(456371.22165586567, 3306514.7000242453, 394.429),
              (456342.483470789, 3306514.3574492577, 394.434),
              (456323.34222900425, 3306514.044904919, 394.381)]
TABLE5_ANGLES = [(-1.562069680534925, -1.5707963267948966, 3.141592653589793),
                 (-1.5638150097869192, -1.5707963267948966, 3.141592653589793),
                 (1.5795229730548683, -1.5690509975429023, 0.0)]
TABLE5_A = [
    [[1.2192567064669045e-16, -6.229870079406139e-17, -1.0],
     [0.9999619230641713, -0.008726535498373897, 1.2246467991473532e-16],
     [-0.008726535498373897, -0.9999619230641713, 6.123233995736766e-17]],
    [[1.2203421663297608e-16, -6.20858055762272e-17, -1.0],
     [0.9999756307053947, -0.006981260297961624, 1.2246467991473532e-16],
     [-0.006981260297961624, -0.9999756307053947, 6.123233995736766e-17]],
    [[-1.523066994133026e-05, -0.0017452619091420732, 0.9999984769132877],
     [0.9999619230641713, -0.008726535498373997, 0.0],
     [0.008726522207103736, 0.9999604000354535, 0.0017453283658982615]],
]

# Table 6 (d in units of π/2, s, c zero-based).
TABLE6 = [((-3, -3, -3), (-1, -1, -1), (0, 1, 2)),
          ((-3, -3, -3), (-1, -1, -1), (1, 0, 2)),
          ((-3, -3, 0), (-1, -1, -1), (0, 2, 1)),
          ((-1, -3, -3), (-1, -1, -1), (1, 0, 2))]

# Table 7 (view 4): principal point (x_o, y_o), angles (γ', ϑ', ψ'), matrix A.
TABLE7_POINT = [(1978.0, 2628.480534115393), (1978.0, 2630.784511712388),
                (1977.9774044399742, 2628.480551626346)]
TABLE7_ANGLES = [(6.283185307179586, 3.1328660073298216, 1.5707963267948966),
                 (6.283185307179586, 3.134611336581816, 1.5707963267948966),
                 (6.281439977927592, -0.008726646259971771, 4.71238898038469)]
TABLE7_A = [
    [[1.8369935141198218e-16, -1.0, -5.343461882864711e-19],
     [-0.9999619230641713, -1.8368769371258616e-16, -0.008726535498373959],
     [0.008726535498373959, 2.1373847531458845e-18, -0.9999619230641713]],
    [[1.8369851206103478e-16, -1.0, -4.2747890389566373e-19],
     [-0.9999756307053947, -1.8369105111637583e-16, -0.006981260297961684],
     [0.006981260297961684, 1.7099156155826549e-18, -0.9999756307053947]],
    [[-0.0017453283658986289, 0.9999984769132877, -1.6030385648594314e-18],
     [-0.9999604000354535, -0.0017452619091424405, -0.008726535498374058],
     [-0.008726522207103796, -1.5230669941331968e-05, 0.9999619230641713]],
]

# Table 8: the test photo's calibrated basis.
TABLE8_POINT = (1975.4108014024496, 2640.0000001910935)
TABLE8_XY = (456305.3992197406, 3306589.8785657454)
TABLE8_ANGLES = (4.71238898038469, 3.139847324337799, 3.115412714809878)
TABLE8_A = [[0.02617694830787324, 0.9996558024107687, 0.001744730285457878],
            [0.9996573249755573, -0.0261769084381111, -4.5687370414385584e-05],
            [-3.206116195137692e-19, 0.0017453283658983227, -0.9999984769132877]]

TX, TY = 0.4636476090008061, 0.6435011087932844


def basis(values, **changes):
    return paper.PrimaryBasis.from_values(**{**CAMERA, **values, **changes})


@pytest.fixture(scope="module")
def bases():
    return [basis(s) for s in SAMPLES]


@pytest.fixture(scope="module")
def polygons():
    return [np.column_stack(geodesy.lonlat_to_utm(np.array(lon), np.array(lat), UTM47))
            for lat, lon in POLYGONS_LATLON]


def view_of(d_halfpi, s, c):
    return paper.View(tuple(k * PI / 2 for k in d_halfpi), tuple(s), tuple(c))


def angles_close(a, b, atol):
    """Angles equal modulo 2π."""
    diff = (np.asarray(a) - np.asarray(b) + PI) % (2 * PI) - PI
    return np.all(np.abs(diff) < atol)


# -- step II ---------------------------------------------------------------

def test_fields_of_view_as_table5():
    t_x, t_y = paper.fields_of_view_rad(24.0)
    assert t_x == pytest.approx(TX, abs=1e-15)
    assert t_y == pytest.approx(TY, abs=1e-15)
    assert paper.fields_of_view_rad(np.array([24.0, 48.0]))[0].shape == (2,)


def test_ty_from_tx_is_the_two_to_three_frame():
    t_x = np.radians(np.array([[1.0, 10.0], [30.0, 45.0]]))
    t_y = paper.ty_from_tx(t_x)
    assert t_y.shape == (2, 2)
    np.testing.assert_allclose(np.tan(t_y / 2) / np.tan(t_x / 2), 1.5)
    # Not the relation of the tabulated pair (documented in ty_from_tx).
    assert paper.ty_from_tx(TX) == pytest.approx(0.68065, abs=1e-5)


def test_rotation_matrix_is_a_rotation_and_vectorised():
    angles = np.random.default_rng(1).uniform(-7, 7, size=(5, 4, 3))
    A = paper.rotation_matrix(angles)
    assert A.shape == (5, 4, 3, 3)
    np.testing.assert_allclose(A @ np.swapaxes(A, -1, -2), np.broadcast_to(np.eye(3), A.shape),
                               atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(A), 1.0, atol=1e-12)
    np.testing.assert_allclose(paper.principal_direction(angles), A[..., :, 2], atol=1e-15)


def test_primary_bases_reproduce_table5(bases):
    for b, xyz, angles, A in zip(bases, TABLE5_XYZ, TABLE5_ANGLES, TABLE5_A):
        assert (b.x0_px, b.y0_px, b.s_x_px, b.s_y_px) == (0.0, 0.0, 3956, 5280)
        assert (b.epsg, b.zone) == (UTM47, 47)
        assert abs(b.x_utm - xyz[0]) < 2e-3 and abs(b.y_utm - xyz[1]) < 2e-3
        assert b.z_m == xyz[2]
        assert b.focal_m == pytest.approx(0.01229)
        np.testing.assert_allclose(b.angles_rad, angles, atol=1e-12)
        assert (b.t_x_rad, b.t_y_rad) == pytest.approx((TX, TY), abs=1e-15)
        np.testing.assert_allclose(b.A, A, atol=1e-6)
    assert bases[0].lat_deg == pytest.approx(29.888487527777777, abs=1e-12)
    assert bases[0].lon_deg == pytest.approx(98.54814977777778, abs=1e-12)
    assert bases[0].x_utm == pytest.approx(456371.22165586567, abs=1e-6)
    assert bases[0].y_utm == pytest.approx(3306514.7000242453, abs=1e-6)


def test_primary_basis_from_metadata_and_missing_fields(bases):
    s = SAMPLES[0]
    meta = PhotoMetadata(photo=s["photo"], path="/x/" + s["photo"], lat=s["lat_deg"],
                         lon=s["lon_deg"], abs_alt=s["abs_alt_m"], rel_alt=s["rel_alt_m"],
                         yaw=s["yaw_deg"], pitch=s["pitch_deg"], roll=s["roll_deg"],
                         focal_mm=12.29, focal35_mm=24.0, width=WIDTH, height=HEIGHT)
    b = paper.primary_basis(meta)
    assert (b.x_utm, b.y_utm, b.s_x_px, b.s_y_px) == (bases[0].x_utm, bases[0].y_utm, 3956, 5280)
    np.testing.assert_array_equal(b.A, bases[0].A)
    assert b.ground_z_m == pytest.approx(394.429 - 45.015)

    no_focal35 = paper.primary_basis(PhotoMetadata(**{**meta.__dict__, "focal35_mm": None}))
    assert no_focal35.t_x_rad is None and no_focal35.t_y_rad is None
    with pytest.raises(ValueError, match="rel_alt"):
        paper.primary_basis(PhotoMetadata(**{**meta.__dict__, "rel_alt": None}))
    with pytest.raises(ValueError, match="roll"):
        paper.primary_basis(PhotoMetadata(**{**meta.__dict__, "roll": None}))


# -- step III–IV -------------------------------------------------------------

def test_views_are_enumerated_d_then_s_then_c():
    views = paper.enumerate_views()
    assert len(views) == 7 ** 3 * 8 * 6 == 16464
    assert len(paper.enumerate_views(paper.D_VALUES_PAPER)) == 9 ** 3 * 8 * 6
    assert views.d_rad.shape == views.s.shape == views.c.shape == (16464, 3)
    assert views[0] == view_of((-3, -3, -3), (-1, -1, -1), (0, 1, 2))
    assert views[1] == view_of((-3, -3, -3), (-1, -1, -1), (0, 2, 1))
    assert views[6] == view_of((-3, -3, -3), (-1, -1, 1), (0, 1, 2))
    assert views[48] == view_of((-3, -3, -2), (-1, -1, -1), (0, 1, 2))
    assert views[len(views) - 1] == view_of((3, 3, 3), (1, 1, 1), (2, 1, 0))


def test_corrected_angles_of_view_4_are_table7(bases):
    views = paper.Views.of([paper.PAPER_VIEW_4, paper.PAPER_VIEW_4])
    angles = np.array([b.angles_rad for b in bases])
    corrected = paper.corrected_angles(angles, views.d_rad, views.s, views.c)
    assert corrected.shape == (2, 3, 3)
    for got, want in zip(corrected[0], TABLE7_ANGLES):
        assert angles_close(got, want, 1e-6)


def test_view_search_keeps_table6(bases, polygons):
    survivors = paper.search_views(bases, polygons)
    found = [survivors[i] for i in range(len(survivors))]
    assert len(found) == 10
    table6 = [view_of(*v) for v in TABLE6]
    assert all(v in found for v in table6)
    assert [found.index(v) for v in table6] == sorted(found.index(v) for v in table6)


def test_view_search_readings(bases, polygons):
    # The paper's nine d values: ten survivors again, each an earlier −2π
    # equivalent, so Table 6's views are not listed.
    nine = paper.search_views(bases, polygons, d_values=paper.D_VALUES_PAPER)
    assert len(nine) == 10
    assert not any(nine[i] == view_of(*v) for i in range(10) for v in TABLE6)
    # Condition (3) in full (ray towards the ground): sample 3 looks up.
    assert len(paper.search_views(bases, polygons, require_downward=True)) == 0


def test_view_search_ignores_polygon_vertex_order(bases, polygons):
    reordered = [polygons[0][::-1], np.roll(polygons[1], 1, axis=0), polygons[2][[2, 1, 0, 3]]]
    a = paper.search_views(bases, polygons)
    b = paper.search_views(bases, reordered)
    np.testing.assert_array_equal(a.d_rad, b.d_rad)
    np.testing.assert_array_equal(a.c, b.c)


# -- step V ------------------------------------------------------------------

def test_calibrated_bases_of_view_4_are_table7(bases):
    for b, point, angles, A in zip(bases, TABLE7_POINT, TABLE7_ANGLES, TABLE7_A):
        cb = paper.calibrated_basis(b, paper.PAPER_VIEW_4, TX, TY)
        assert (cb.x0_px, cb.y0_px) == pytest.approx(point, abs=1e-3)
        assert cb.principal_point_colrow == (cb.y0_px, cb.x0_px)
        assert angles_close(cb.angles_rad, angles, 1e-6)
        np.testing.assert_allclose(cb.A, A, atol=1e-6)
        assert (cb.t_x_rad, cb.t_y_rad, cb.focal_norm) == (TX, TY, 1.0)
        assert (cb.x_utm, cb.y_utm, cb.epsg) == (b.x_utm, b.y_utm, b.epsg)
        x_o, y_o = paper.principal_point(b, cb.angles_rad, TX, TY)
        assert (x_o, y_o) == pytest.approx(point, abs=1e-3)


def test_principal_point_vectorised_over_fields_of_view(bases):
    t_x = np.radians([10.0, 20.0, 26.565])
    x_o, y_o = paper.principal_point(bases[0], paper.view_angles(bases[0].angles_rad,
                                                                 paper.PAPER_VIEW_4),
                                     t_x, paper.ty_from_tx(t_x))
    assert x_o.shape == y_o.shape == (3,)


def test_test_photo_basis_is_table8():
    cb = paper.calibrated_basis(basis(TEST_PHOTO), paper.PAPER_VIEW_4, TX, TY)
    assert (cb.x0_px, cb.y0_px) == pytest.approx(TABLE8_POINT, abs=1e-6)
    assert (cb.x_utm, cb.y_utm) == pytest.approx(TABLE8_XY, abs=2e-3)
    assert angles_close(cb.angles_rad, TABLE8_ANGLES, 1e-6)
    np.testing.assert_allclose(cb.A, TABLE8_A, atol=1e-6)


def test_worked_example_points_a_and_b():
    cb = paper.calibrated_basis(basis(TEST_PHOTO), paper.PAPER_VIEW_4, TX, TY)
    # The paper's A (x=2142, y=2216) and B (x=2222, y=3113): its first
    # coordinate is the column, so in DirectGeo pixels (col, row) they are
    # (2142, 2216) and (2222, 3113), from the top-left corner, unshifted.
    col, row = np.array([2142.0, 2222.0]), np.array([2216.0, 3113.0])
    x, y, z = paper.pixel_to_ground(cb, col, row)
    np.testing.assert_allclose(z, 349.388, atol=1e-9)
    assert np.hypot(x[0] - 456302.853, y[0] - 3306594.19) < 0.25
    assert np.hypot(x[1] - 456292.643, y[1] - 3306593.774) < 0.25
    assert math.hypot(x[1] - x[0], y[1] - y[0]) == pytest.approx(10.22, abs=0.05)
    lon, lat = paper.ground_to_lonlat(cb, x, y)
    np.testing.assert_allclose(lat, [29.8892025, 29.8891983], atol=4e-6)
    np.testing.assert_allclose(lon, [98.5474385, 98.5473328], atol=4e-6)


def test_known_x_y_z_agree_and_broadcast():
    cb = paper.calibrated_basis(basis(TEST_PHOTO), paper.PAPER_VIEW_4, TX, TY)
    col, row = np.meshgrid(np.linspace(0, WIDTH, 4), np.linspace(0, HEIGHT, 3))
    x, y, z = paper.pixel_to_ground(cb, col, row, known="Z", value=340.0)
    assert x.shape == y.shape == z.shape == (3, 4)
    x2, y2, z2 = paper.pixel_to_ground(cb, col, row, known="X", value=x)
    np.testing.assert_allclose(y2, y, atol=1e-6)
    np.testing.assert_allclose(z2, z, atol=1e-6)
    x3, y3, z3 = paper.pixel_to_ground(cb, col, row, known="Y", value=y)
    np.testing.assert_allclose(x3, x, atol=1e-6)
    np.testing.assert_allclose(z3, z, atol=1e-6)
    with pytest.raises(ValueError):
        paper.pixel_to_ground(cb, col, row, known="X")
    with pytest.raises(ValueError):
        paper.pixel_to_ground(cb, col, row, known="W", value=1.0)


def test_principal_point_pixel_lands_on_the_principal_ray(bases):
    for b in bases:
        cb = paper.calibrated_basis(b, paper.PAPER_VIEW_4, TX, TY)
        col, row = cb.principal_point_colrow
        x, y, _ = paper.pixel_to_ground(cb, col, row)
        o, _ = paper.principal_ground_points(cb.angles_rad, cb.camera_utm, cb.ground_z_m)
        np.testing.assert_allclose([x, y], o, atol=1e-9)


def test_footprint_is_the_image_corners_on_the_ground(bases):
    cb = paper.calibrated_basis(bases[0], paper.PAPER_VIEW_4, TX, TY)
    corners = paper.footprint(cb)
    assert corners.shape == (4, 3)
    x, y, _ = paper.pixel_to_ground(cb, [0, 0, WIDTH, WIDTH], [0, HEIGHT, HEIGHT, 0])
    np.testing.assert_allclose(corners[:, :2], np.column_stack([x, y]))
    np.testing.assert_allclose(corners[:, 2], cb.ground_z_m)
    # f' = 1 with x' = (col − y_o)/s_y, y' = (row − x_o)/s_x: a square of side
    # ≈ the relative height (45 m; the 0.5° tilt skews it by a few dm).
    sides = np.linalg.norm(corners[:, :2] - np.roll(corners[:, :2], 1, axis=0), axis=1)
    np.testing.assert_allclose(sides, cb.rel_alt_m, atol=0.3)


# -- corner orders -----------------------------------------------------------

def test_best_corner_order_recovers_any_rotation_and_winding():
    predicted = np.array([[0.0, 0.0], [0.0, -45.0], [44.0, -46.0], [45.0, 1.0]])
    for order in paper.corner_orderings():
        given = np.empty_like(predicted)
        given[order] = predicted  # given[order] is the prediction
        found, dev = paper.best_corner_order(given, predicted)
        np.testing.assert_array_equal(found, order)
        assert dev == pytest.approx(0.0, abs=1e-12)


def test_named_corner_conventions():
    tl_bl_br_tr = np.arange(8.0).reshape(4, 2)
    tl_tr_br_bl = tl_bl_br_tr[[0, 3, 2, 1]]
    np.testing.assert_array_equal(paper.reference_order(tl_tr_br_bl, paper.CORNERS_TL_TR_BR_BL),
                                  tl_bl_br_tr)
    np.testing.assert_array_equal(paper.reference_order(tl_bl_br_tr, paper.CORNERS_TL_BL_BR_TR),
                                  tl_bl_br_tr)
    with pytest.raises(ValueError):
        paper.reference_order(tl_bl_br_tr, "BL,TL")


# -- the calibration -----------------------------------------------------------

def test_calibration_on_table3_auto(bases, polygons):
    cal = paper.calibrate(bases, polygons, corner_order=paper.CORNERS_AUTO)
    assert len(cal.candidates) == 10 and cal.fov_source == "focal35"
    assert (cal.t_x_rad, cal.t_y_rad) == (TX, TY)
    # Formula (4) picks Table 6's view 1: Table 3's polygons are its
    # footprints to about a pixel for samples 1, 2 — each polygon fitted in
    # the order (1, 2, 3, 0): Table 3's j = 2 is the image's top-left corner.
    assert cal.view == view_of(*TABLE6[0])
    np.testing.assert_array_equal(cal.corner_orders, [[1, 2, 3, 0]] * 3)
    assert np.all(cal.deviations_m[:2] < 0.02)
    assert np.all(cal.deviations_m[2] < 0.15)
    assert cal.rmse_m < 0.07
    assert cal.candidate_costs_m.shape == (10,)
    assert cal.candidate_costs_m.min() == pytest.approx(cal.deviations_m.sum())
    assert len(cal.bases) == 3 and cal.bases[0].view == cal.view


def test_calibration_ignores_the_start_vertex_and_winding(bases, polygons):
    ref = paper.calibrate(bases, polygons)
    for change in (lambda p: p[::-1], lambda p: np.roll(p, 1, axis=0),
                   lambda p: np.roll(p[::-1], 3, axis=0)):
        given = [change(p) for p in polygons]
        cal = paper.calibrate(bases, given)
        assert cal.view == ref.view
        assert (cal.t_x_rad, cal.t_y_rad) == (ref.t_x_rad, ref.t_y_rad)
        np.testing.assert_allclose(cal.deviations_m, ref.deviations_m, atol=1e-9)
        for p, q, op, oq in zip(given, polygons, cal.corner_orders, ref.corner_orders):
            np.testing.assert_array_equal(p[op], q[oq])  # the same vertices matched


def test_calibration_with_a_named_convention(bases, polygons):
    as_given = paper.calibrate(bases, polygons, corner_order=paper.CORNERS_TL_BL_BR_TR)
    other = [p[[0, 3, 2, 1]] for p in polygons]
    converted = paper.calibrate(bases, other, corner_order=paper.CORNERS_TL_TR_BR_BL)
    assert converted.view == as_given.view
    np.testing.assert_allclose(converted.deviations_m, as_given.deviations_m)
    np.testing.assert_array_equal(as_given.corner_orders, [[0, 1, 2, 3]] * 3)
    np.testing.assert_array_equal(converted.corner_orders, [[0, 3, 2, 1]] * 3)
    # Table 3 read in the paper's printed order fits no view well.
    assert as_given.rmse_m > 10.0


def test_step_vi_uses_the_chosen_view(bases, polygons):
    cal = paper.calibrate(bases, polygons)
    test_basis = basis(TEST_PHOTO)
    cb = cal.basis_for(test_basis)
    direct = paper.calibrated_basis(test_basis, cal.view, cal.t_x_rad, cal.t_y_rad)
    np.testing.assert_array_equal(cb.A, direct.A)
    assert (cb.x0_px, cb.y0_px) == (direct.x0_px, direct.y0_px)


def test_no_surviving_view_is_an_error(bases, polygons):
    far = [p + 1000.0 for p in polygons]
    with pytest.raises(ValueError, match="no view"):
        paper.calibrate(bases, far)


def tilted_samples(view, t_x, rng, n=4):
    """Training samples made by the model itself: tilted (pitch −60…−75°)
    so that the fields of view move the principal point."""
    bases, polygons = [], []
    for _ in range(n):
        b = basis(dict(lat_deg=29.8885 + rng.uniform(-1e-3, 1e-3),
                       lon_deg=98.548 + rng.uniform(-1e-3, 1e-3), abs_alt_m=400.0,
                       rel_alt_m=rng.uniform(40.0, 100.0), yaw_deg=rng.uniform(-180, 180),
                       pitch_deg=rng.uniform(-75.0, -60.0), roll_deg=0.0),
                  focal35_mm=None)
        cb = paper.calibrated_basis(b, view, t_x, paper.ty_from_tx(t_x))
        bases.append(b)
        polygons.append(paper.footprint(cb)[:, :2])
    return bases, polygons


def test_formula4_search_recovers_the_fields_of_view():
    # Table 6's view 1 (the first view enumerated, so the step III
    # de-duplication keeps it): ϑ' = 3π/2 − ϑ, a DJI pitch of −90° becomes
    # vertical and the yaw turns the image about its axis.
    view = view_of(*TABLE6[0])
    t_x = paper.T_X_GRID_RAD[250]  # 26.0°
    bases, polygons = tilted_samples(view, t_x, np.random.default_rng(7))
    assert bases[0].t_x_rad is None
    found = paper.search_fields_of_view(bases, polygons, view)
    assert found[0] == pytest.approx(t_x, abs=1e-12)
    assert found[1] == pytest.approx(paper.ty_from_tx(t_x), abs=1e-12)
    assert found[2] < 1e-6
    cal = paper.calibrate(bases, [p[::-1] for p in polygons])
    assert cal.fov_source == "search"
    assert cal.view == view
    assert cal.t_x_rad == pytest.approx(t_x, abs=1e-12)
    assert cal.rmse_m < 1e-6
