"""The paper's experiment through the Processing algorithms: its Tables 5–8
and the worked example, from the sample JPEGs of sample_data/paper."""

import json
import math
import os

import numpy as np
import pytest
from conftest import ROOT, qgis_process_json
from qgis.core import QgsVectorLayer

SAMPLE = os.path.join(ROOT, "sample_data", "paper")
VIEW_4 = "d=(-π/2, -3π/2, -3π/2) s=(-1, -1, -1) c=(1, 0, 2)"
TEST_PHOTO = "DJI_20221115144415_0107_V.JPG"

# Table 7: the training photos' calibrated bases under view 4.
TABLE7 = {
    "DJI_20221115144137_0005_V.JPG": dict(
        x0=1978.0, y0=2628.480534115393,
        angles=(6.283185307179586, 3.1328660073298216, 1.5707963267948966),
        A=[[1.8369935141198218e-16, -1.0, -5.343461882864711e-19],
           [-0.9999619230641713, -1.8368769371258616e-16, -0.008726535498373959],
           [0.008726535498373959, 2.1373847531458845e-18, -0.9999619230641713]]),
    "DJI_20221115144142_0008_V.JPG": dict(
        x0=1978.0, y0=2630.784511712388,
        angles=(6.283185307179586, 3.134611336581816, 1.5707963267948966),
        A=[[1.8369851206103478e-16, -1.0, -4.2747890389566373e-19],
           [-0.9999756307053947, -1.8369105111637583e-16, -0.006981260297961684],
           [0.006981260297961684, 1.7099156155826549e-18, -0.9999756307053947]]),
    "DJI_20221115144145_0010_V.JPG": dict(
        x0=1977.9774044399742, y0=2628.480551626346,
        angles=(6.281439977927592, -0.008726646259971771, 4.71238898038469),
        A=[[-0.0017453283658986289, 0.9999984769132877, -1.6030385648594314e-18],
           [-0.9999604000354535, -0.0017452619091424405, -0.008726535498374058],
           [-0.008726522207103796, -1.5230669941331968e-05, 0.9999619230641713]]),
}
# Table 8: the test photo's calibrated basis.
TABLE8 = dict(x0=1975.4108014024496, y0=2640.0000001910935,
              angles=(4.71238898038469, 3.139847324337799, 3.115412714809878),
              A=[[0.02617694830787324, 0.9996558024107687, 0.001744730285457878],
                 [0.9996573249755573, -0.0261769084381111, -4.5687370414385584e-05],
                 [-3.206116195137692e-19, 0.0017453283658983227, -0.9999984769132877]])
# Table 5: camera UTM positions.
TABLE5 = {"DJI_20221115144137_0005_V.JPG": (456371.22165586567, 3306514.7000242453),
          "DJI_20221115144142_0008_V.JPG": (456342.483470789, 3306514.3574492577),
          "DJI_20221115144145_0010_V.JPG": (456323.34222900425, 3306514.044904919),
          TEST_PHOTO: (456305.3992197406, 3306589.8785657454)}
POINT_A = (456302.853, 3306594.19, 29.8892025, 98.5474385)
POINT_B = (456292.643, 3306593.774, 29.8891983, 98.5473328)


def angle_close(a, b, tol=1e-6):
    d = (a - b) % (2 * math.pi)
    return min(d, 2 * math.pi - d) < tol


@pytest.fixture
def paper_calibration(run_alg, tmp_path):
    out = str(tmp_path / "paper.json")
    result = run_alg("calibrate", {
        "PHOTOS": SAMPLE, "REFERENCE": os.path.join(SAMPLE, "reference.geojson"),
        "METHOD": 1, "PAPER_VIEW": VIEW_4, "OUTPUT": out,
        "REPORT": str(tmp_path / "paper.html")})
    return result, json.load(open(out))


def features(path):
    layer = QgsVectorLayer(path, "out", "ogr")
    assert layer.isValid()
    return {f["photo"]: f for f in layer.getFeatures()}


def test_table5_camera_positions(run_alg, tmp_path):
    out = str(tmp_path / "meta.gpkg")
    run_alg("photometadata", {"INPUT": SAMPLE, "OUTPUT": out})
    rows = features(out)
    for photo, (x, y) in TABLE5.items():
        assert rows[photo]["utm_x"] == pytest.approx(x, abs=0.002)
        assert rows[photo]["utm_y"] == pytest.approx(y, abs=0.002)
        assert rows[photo]["utm_epsg"] == 32647


def test_table7_calibrated_bases(paper_calibration):
    result, doc = paper_calibration
    assert result["PHOTOS_USED"] == 3
    assert doc["format"] == "directgeo-calibration" and doc["version"] == 1
    assert doc["method"] == "paper"
    assert doc["camera"] == {"make": "DJI", "model": "M3E", "width": 5280, "height": 3956}
    assert doc["view"]["s"] == [-1, -1, -1] and doc["view"]["c"] == [1, 0, 2]
    assert doc["view"]["d"] == pytest.approx([-math.pi / 2, -3 * math.pi / 2, -3 * math.pi / 2])
    assert doc["tx_rad"] == pytest.approx(0.4636476, abs=1e-7)
    assert doc["ty_rad"] == pytest.approx(0.6435011, abs=1e-7)
    photos = {p["photo"]: p for p in doc["photos"]}
    for name, table in TABLE7.items():
        basis = photos[name]
        assert basis["x0"] == pytest.approx(table["x0"], abs=1e-3)
        assert basis["y0"] == pytest.approx(table["y0"], abs=1e-3)
        for key, value in zip(("gamma_rad", "theta_rad", "psi_rad"), table["angles"]):
            assert angle_close(basis[key], value), (name, key)
        assert np.allclose(basis["A"], table["A"], atol=1e-6)
        assert len(basis["residuals_m"]) == 4
    assert doc["rmse_m"] == pytest.approx(result["RMSE_M"])
    assert os.path.getsize(result["REPORT"]) > 1000


def test_table8_and_the_worked_example(run_alg, paper_calibration, tmp_path):
    result, _ = paper_calibration
    cal = result["OUTPUT"]
    fp = features(run_alg("footprints", {"PHOTOS": SAMPLE, "CALIBRATION": cal,
                                         "OUTPUT": str(tmp_path / "fp.gpkg")})["OUTPUT"])
    test = fp[TEST_PHOTO]
    assert test["method"] == "paper"
    assert test["x0"] == pytest.approx(TABLE8["x0"], abs=1e-3)
    assert test["y0"] == pytest.approx(TABLE8["y0"], abs=1e-3)
    for key, value in zip(("gamma_rad", "theta_rad", "psi_rad"), TABLE8["angles"]):
        assert angle_close(test[key], value)
    a = [[test["a%d%d" % (i, j)] for j in (1, 2, 3)] for i in (1, 2, 3)]
    assert np.allclose(a, TABLE8["A"], atol=1e-6)
    assert (test["tx_rad"], test["ty_rad"]) == pytest.approx((0.4636476, 0.6435011), abs=1e-7)

    points = run_alg("pixelstoground", {
        "PHOTOS": SAMPLE, "CALIBRATION": cal, "PIXELS": os.path.join(SAMPLE, "pixels.csv"),
        "OUTPUT": str(tmp_path / "ab.gpkg")})
    layer = QgsVectorLayer(points["OUTPUT"], "ab", "ogr")
    got = {f["point"]: f for f in layer.getFeatures()}
    for label, (x, y, lat, lon) in (("A", POINT_A), ("B", POINT_B)):
        f = got[label]
        assert math.hypot(f["x"] - x, f["y"] - y) < 0.25
        assert f["z"] == pytest.approx(349.388, abs=1e-6)
        assert f["lat"] == pytest.approx(lat, abs=4e-6)
        assert f["lon"] == pytest.approx(lon, abs=4e-6)
        assert f["method"] == "paper"
    ab = math.hypot(got["A"]["x"] - got["B"]["x"], got["A"]["y"] - got["B"]["y"])
    assert ab == pytest.approx(10.22, abs=0.05)


def test_view_search_keeps_table6_and_chooses_by_formula4(run_alg, tmp_path):
    out = str(tmp_path / "auto.json")
    run_alg("calibrate", {"PHOTOS": SAMPLE, "METHOD": 1, "OUTPUT": out,
                          "REFERENCE": os.path.join(SAMPLE, "reference.geojson")})
    doc = json.load(open(out))
    table6 = ["d=(-3π/2, -3π/2, -3π/2) s=(-1, -1, -1) c=(0, 1, 2)",
              "d=(-3π/2, -3π/2, -3π/2) s=(-1, -1, -1) c=(1, 0, 2)",
              "d=(-3π/2, -3π/2, 0) s=(-1, -1, -1) c=(0, 2, 1)", VIEW_4]
    assert len(doc["candidates"]) == 10
    assert all(v in doc["candidates"] for v in table6)
    # Without a forced view the smallest summed corner deviation (formula 4)
    # wins: Table 6's view 1, whose footprints are Table 3's polygons.
    assert doc["view_text"] == table6[0]
    assert doc["rmse_m"] < 0.1


def _rewrite_reference(tmp_path, reorder, crs_epsg=None):
    """Table 3's polygons with their vertices re-ordered, optionally
    transformed to another CRS."""
    from pyproj import Transformer
    doc = json.load(open(os.path.join(SAMPLE, "reference.geojson")))
    for feature in doc["features"]:
        ring = feature["geometry"]["coordinates"][0][:4]
        ring = [ring[i] for i in reorder]
        if crs_epsg:
            t = Transformer.from_crs(4326, crs_epsg, always_xy=True)
            ring = [list(t.transform(x, y)) for x, y in ring]
        feature["geometry"]["coordinates"] = [ring + ring[:1]]
    if crs_epsg:
        doc["crs"] = {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::%d"
                                                     % crs_epsg}}
    path = tmp_path / ("ref_%s_%s.geojson" % ("".join(map(str, reorder)), crs_epsg))
    path.write_text(json.dumps(doc))
    return str(path)


@pytest.mark.parametrize("reorder, crs", [((2, 3, 0, 1), None), ((3, 2, 1, 0), None),
                                          ((1, 0, 3, 2), 3857)])
def test_rotated_or_reversed_polygons_give_the_same_calibration(run_alg, tmp_path, reorder,
                                                                crs):
    base = str(tmp_path / "base.json")
    run_alg("calibrate", {"PHOTOS": SAMPLE, "METHOD": 1, "OUTPUT": base,
                          "REFERENCE": os.path.join(SAMPLE, "reference.geojson")})
    other = str(tmp_path / "other.json")
    run_alg("calibrate", {"PHOTOS": SAMPLE, "METHOD": 1, "OUTPUT": other,
                          "REFERENCE": _rewrite_reference(tmp_path, reorder, crs)})
    a, b = json.load(open(base)), json.load(open(other))
    assert a["view"] == b["view"]
    assert (a["tx_rad"], a["ty_rad"]) == (b["tx_rad"], b["ty_rad"])
    assert b["rmse_m"] == pytest.approx(a["rmse_m"], abs=1e-6)
    for pa, pb in zip(a["photos"], b["photos"]):
        assert pa["x0"] == pytest.approx(pb["x0"], abs=1e-9)
        assert sorted(pa["residuals_m"]) == pytest.approx(sorted(pb["residuals_m"]), abs=1e-6)


def test_auto_corner_order_under_view_4(paper_calibration):
    # Under the paper's view 4 the footprints match Table 3's polygons with
    # the second and fourth vertex swapped (TL, TR, BR, BL read from vertex
    # 3): auto finds it per polygon; Table 7's bases do not depend on it.
    _, doc = paper_calibration
    orders = [p["corner_order"] for p in doc["photos"]]
    assert orders[0] == orders[1] == [2, 1, 0, 3]
    assert all(max(p["residuals_m"]) < 0.7 for p in doc["photos"])


@pytest.mark.qgis_process
def test_paper_method_through_qgis_process(tmp_path):
    cal = str(tmp_path / "cal.json")
    doc = qgis_process_json("run", "directgeo:calibrate", "--", "PHOTOS=%s" % SAMPLE,
                            "REFERENCE=%s" % os.path.join(SAMPLE, "reference.geojson"),
                            "METHOD=1", "PAPER_VIEW=%s" % VIEW_4, "OUTPUT=%s" % cal)
    assert doc["results"]["PHOTOS_USED"] == 3
    assert doc["results"]["RMSE_M"] == pytest.approx(json.load(open(cal))["rmse_m"])
    out = str(tmp_path / "ab.gpkg")
    doc = qgis_process_json("run", "directgeo:pixelstoground", "--", "PHOTOS=%s" % SAMPLE,
                            "CALIBRATION=%s" % cal,
                            "PIXELS=%s" % os.path.join(SAMPLE, "pixels.csv"), "OUTPUT=%s" % out)
    assert doc["results"]["COUNT"] == 2
    got = {f["point"]: f for f in QgsVectorLayer(out, "ab", "ogr").getFeatures()}
    assert math.hypot(got["A"]["x"] - POINT_A[0], got["A"]["y"] - POINT_A[1]) < 0.25


def test_paper_footprint_corners_off_the_dem_fall_back_to_the_plane(paper_calibration):
    """A DEM covering only part of the test photo's footprint: the corners
    off it are on the metadata plane (formula (9)), flagged clipped — never
    NaN."""
    from directgeo.core import mapping
    from directgeo.core.codes import Ground
    from directgeo.core.geometry import terrain
    from directgeo.core.io.metadata import read_photo

    _, doc = paper_calibration
    meta = read_photo(os.path.join(SAMPLE, TEST_PHOTO))
    epsg = meta.utm_epsg
    on_plane, clipped = mapping.mapper_for(meta, doc, mapping.GroundSpec(), epsg).footprint()
    assert not clipped
    x, y = on_plane[0, :2]  # a DEM of 20 m around the first corner only, at the plane's height
    dem = terrain.Dem(np.full((21, 21), on_plane[0, 2]), x - 10.5, y + 10.5, 1.0, 1.0)
    spec = mapping.GroundSpec(known=Ground.DEM, dem=dem)
    on_dem, clipped = mapping.mapper_for(meta, doc, spec, epsg).footprint()
    assert clipped and np.isfinite(on_dem).all()
    assert np.abs(on_dem - on_plane).max() < 1e-3


def test_only_straight_rays_get_a_depth_map(paper_calibration):
    """Hidden ground is masked for the rigorous model on a DEM only: the
    paper's model meets a DEM along lines by iteration (formula (9) with Z
    from the DEM), not first along a ray, and a plane hides nothing."""
    from directgeo.core import georeference, mapping
    from directgeo.core.codes import Ground
    from directgeo.core.geometry import terrain
    from directgeo.core.io.metadata import read_photo

    _, doc = paper_calibration
    meta = read_photo(os.path.join(SAMPLE, TEST_PHOTO))
    epsg = meta.utm_epsg
    on_plane, _ = mapping.mapper_for(meta, doc, mapping.GroundSpec(), epsg).footprint()
    x0, y0 = on_plane[:, 0].min() - 50.0, on_plane[:, 1].max() + 50.0
    dem = terrain.Dem(np.full((800, 800), on_plane[0, 2]), x0, y0, 2.0, 2.0)
    spec = mapping.GroundSpec(known=Ground.DEM, dem=dem)
    for calibration, expect in ((doc, False), (None, True)):
        on_dem = mapping.mapper_for(meta, calibration, spec, epsg)
        depth = georeference.depth_map_for(on_dem, dem, 1000.0)
        assert (depth is not None) == expect
        flat = mapping.mapper_for(meta, calibration, mapping.GroundSpec(), epsg)
        assert georeference.depth_map_for(flat, flat.surface, 1000.0) is None
