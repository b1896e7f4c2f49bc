"""The rigorous method through the Processing algorithms, on a virtual
drone's real JPEGs, reference layers and DEM GeoTIFF."""

import json
import math
import os

import numpy as np
import pytest
from conftest import qgis_process_json, shared_path
from qgis.core import QgsVectorLayer
from virtualdrone import (
    Flight,
    control_points,
    make_flight,
    reference_polygons,
    write_dem,
    write_geojson,
)


@pytest.fixture(scope="module")
def nadir(tmp_path_factory):
    folder = tmp_path_factory.mktemp("nadir")
    flight = Flight(boresight_deg=(0.8, -0.5, 0.6), focal_error=0.05, angle_noise_deg=0.05,
                    gps_noise_m=0.02, seed=21)
    drone = make_flight(flight, height_agl=100.0, pitch=-90.0)
    drone.write_photos(folder)
    rng = np.random.default_rng(21)
    ref = [drone.shots[i] for i in (1, 8, 15, 22)]
    polygons = reference_polygons(drone, ref, folder / "ref.geojson", noise_m=0.2, rng=rng,
                                  start_vertex=1, reverse=True)
    return drone, folder, polygons


def layer_rows(path):
    layer = QgsVectorLayer(path, "l", "ogr")
    assert layer.isValid(), path
    return layer, {f["photo"]: f for f in layer.getFeatures()}


def footprint_errors(drone, rows):
    """Mean distance (m) between each photo's footprint corners and the true ones."""
    errors = []
    for shot in drone.shots:
        geom = rows[shot.name + ".JPG"].geometry()
        ring = geom.asPolygon()[0][:-1]
        corners = np.array([[p.x(), p.y()] for p in ring])[::8]  # TL, TR, BR, BL
        truth = drone.footprint_polygon(shot)[:, :2]
        errors.append(np.linalg.norm(corners - truth, axis=1).mean())
    return np.array(errors)


def test_calibrate_from_footprints_then_footprints(run_alg, nadir, tmp_path):
    drone, folder, polygons = nadir
    cal = str(tmp_path / "cal.json")
    report = str(tmp_path / "report.html")
    result = run_alg("calibrate", {"PHOTOS": str(folder), "REFERENCE": polygons,
                                   "OUTPUT": cal, "REPORT": report})
    assert result["PHOTOS_USED"] == 4
    assert 0 < result["RMSE_M"] < 1.0
    doc = json.load(open(cal))
    assert doc["method"] == "rigorous"
    assert doc["camera"]["model"] == "FC-VIRTUAL"
    assert {"boresight_x_rad", "focal_scale"} <= set(doc["free"])
    assert doc["parameters"]["focal_scale"] == pytest.approx(1 / 1.05, abs=0.005)
    assert all(len(p["residuals_m"]) == 4 for p in doc["photos"])
    html = open(report, encoding="utf-8").read()
    assert "<svg" in html and "leave-one-out" in html and "boresight_x_rad" in html

    _, calibrated = layer_rows(run_alg("footprints", {
        "PHOTOS": str(folder), "CALIBRATION": cal, "OUTPUT": str(tmp_path / "c.gpkg")})["OUTPUT"])
    _, plain = layer_rows(run_alg("footprints", {
        "PHOTOS": str(folder), "OUTPUT": str(tmp_path / "u.gpkg")})["OUTPUT"])
    err_cal, err_unc = footprint_errors(drone, calibrated), footprint_errors(drone, plain)
    assert np.median(err_cal) < 0.5
    assert np.median(err_unc) > 4 * np.median(err_cal)
    row = calibrated["DJI_0005.JPG"]
    assert row["method"] == "rigorous"
    assert row["gsd_cm"] == pytest.approx(100 * 100.0 / drone.flight.true_f_px, rel=0.02)
    assert row["area_m2"] > 10000


def test_calibrate_from_control_points_with_a_dem(run_alg, tmp_path):
    flight = Flight(boresight_deg=(-0.5, 0.7, 0.3), focal_error=0.04, rtk=False,
                    gps_noise_m=0.3, alt_bias_m=4.0, angle_noise_deg=0.05, seed=22)
    drone = make_flight(flight, height_agl=100.0, pitch=-55.0, hilly=True)
    folder = tmp_path / "photos"
    folder.mkdir()
    drone.write_photos(folder)
    dem = write_dem(tmp_path / "dem.tif", drone.ground, drone.epsg)
    rng = np.random.default_rng(22)
    gcps = control_points(drone, [drone.shots[i] for i in (0, 6, 11, 17, 22)],
                          tmp_path / "gcp.geojson", 6, rng, pixel_noise=0.5, with_z=False)
    cal = str(tmp_path / "cal.json")
    result = run_alg("calibrate", {"PHOTOS": str(folder), "REFERENCE": gcps, "DEM": dem,
                                   "OUTPUT": cal})
    doc = json.load(open(cal))
    assert result["PHOTOS_USED"] == 5
    assert doc["parameters"]["position_offset_m"][2] == pytest.approx(-4.0, abs=1.0)
    assert all(p["kind"] == "gcp" for p in doc["photos"])

    # Pixels of a photo without control points, on the DEM, against the truth.
    shot = drone.shots[9]
    col, row = np.meshgrid(np.linspace(200, 3800, 5), np.linspace(300, 2700, 4))
    csv = tmp_path / "px.csv"
    csv.write_text("photo,col,row\n" + "".join("%s,%f,%f\n" % (shot.name, c, r)
                                               for c, r in zip(col.ravel(), row.ravel())))
    truth, ok, _ = drone.true_ground_points(shot, col.ravel(), row.ravel())
    errors = {}
    for label, params in (("cal", {"CALIBRATION": cal}), ("unc", {})):
        out = run_alg("pixelstoground", dict(PHOTOS=str(folder), PIXELS=str(csv), KNOWN=1,
                                             DEM=dem, OUTPUT=str(tmp_path / (label + ".gpkg")),
                                             **params))["OUTPUT"]
        feats = sorted(QgsVectorLayer(out, "p", "ogr").getFeatures(),
                       key=lambda f: (f["row"], f["col"]))
        got = np.array([[f["x"], f["y"]] for f in feats])
        errors[label] = np.hypot(*(got - truth[:, :2]).T)
        assert all(f["range_m"] > 50 for f in feats)
    assert np.median(errors["cal"]) < 1.5
    assert np.median(errors["unc"]) > 2.5 * np.median(errors["cal"])


def test_bad_references_are_refused_by_name(run_alg, nadir, tmp_path):
    from qgis.core import QgsProcessingException
    drone, folder, _ = nadir
    bad = tmp_path / "bad.geojson"
    ring = [[292400.0, 2730900.0], [292500.0, 2730900.0], [292500.0, 2731000.0],
            [292450.0, 2731050.0], [292400.0, 2731000.0]]
    bad.write_text(json.dumps({"type": "FeatureCollection", "crs": {
        "type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::32651"}}, "features": [
        {"type": "Feature", "properties": {"photo": "DJI_0002"},
         "geometry": {"type": "Polygon", "coordinates": [ring + ring[:1]]}}]}))
    with pytest.raises(QgsProcessingException, match="DJI_0002.*5 corners"):
        run_alg("calibrate", {"PHOTOS": str(folder), "REFERENCE": str(bad),
                              "OUTPUT": str(tmp_path / "x.json")})
    missing = tmp_path / "missing.geojson"
    missing.write_text(bad.read_text().replace("DJI_0002", "DJI_9999"))
    with pytest.raises(QgsProcessingException, match="DJI_9999.*no such photo"):
        run_alg("calibrate", {"PHOTOS": str(folder), "REFERENCE": str(missing),
                              "OUTPUT": str(tmp_path / "x.json")})
    assert not os.path.exists(tmp_path / "x.json")


@pytest.mark.qgis_process
def test_rigorous_calibration_through_qgis_process(nadir, tmp_path):
    drone, folder, polygons = nadir
    cal = str(tmp_path / "cal.json")
    doc = qgis_process_json("run", "directgeo:calibrate", "--", "PHOTOS=%s" % folder,
                            "REFERENCE=%s" % polygons, "OUTPUT=%s" % cal)
    assert doc["results"]["PHOTOS_USED"] == 4
    assert math.isfinite(doc["results"]["RMSE_M"])
    out = str(tmp_path / "fp.gpkg")
    doc = qgis_process_json("run", "directgeo:footprints", "--", "PHOTOS=%s" % folder,
                            "CALIBRATION=%s" % cal, "TARGET_CRS=EPSG:4326", "OUTPUT=%s" % out)
    assert doc["results"]["COUNT"] == len(drone.shots)
    layer = QgsVectorLayer(out, "fp", "ogr")
    assert layer.crs().authid() == "EPSG:4326"


def test_footprints_and_control_points_together(run_alg, nadir, tmp_path):
    drone, folder, polygons = nadir
    rng = np.random.default_rng(23)
    gcps = control_points(drone, [drone.shots[i] for i in (3, 12)], tmp_path / "g.geojson", 5,
                          rng)
    cal = str(tmp_path / "both.json")
    result = run_alg("calibrate", {"PHOTOS": str(folder), "REFERENCE": polygons,
                                   "CONTROL_POINTS": gcps, "OUTPUT": cal})
    doc = json.load(open(cal))
    assert result["PHOTOS_USED"] == 6
    assert sorted({p["kind"] for p in doc["photos"]}) == ["corner", "gcp"]


def test_take_off_altitude_mode_with_a_dem_in_another_datum(run_alg, tmp_path):
    # The DEM's heights are 30 m above the drone's altitude reference (say
    # orthometric vs ellipsoidal): absolute altitudes put the camera 30 m too
    # low over it, take-off height + relative altitude does not.
    flight = Flight(seed=24, focal_error=0.0, ground_z=50.0)
    drone = make_flight(flight, height_agl=100.0, pitch=-60.0, lines=1, per_line=2)
    folder = tmp_path / "photos"
    folder.mkdir()
    drone.write_photos(folder)
    from directgeo.core.geometry import terrain
    flat = drone.ground
    n, cell = 300, 2.0
    x0 = drone.shots[0].position[0] - 300.0
    y0 = drone.shots[0].position[1] + 300.0
    dem = write_dem(tmp_path / "dem.tif", terrain.Dem(np.full((n, n), flat.z_m + 30.0), x0, y0,
                                                      cell, cell), drone.epsg)
    shot = drone.shots[0]
    csv = tmp_path / "px.csv"
    csv.write_text("photo,col,row\n%s,2000,1500\n" % shot.name)
    truth = drone.true_ground_points(shot, [2000.0], [1500.0])[0][0]
    got = {}
    for mode, extra in (("absolute", {}), ("takeoff", {"ALTITUDE": 1, "TAKEOFF_Z": 80.0})):
        out = run_alg("pixelstoground", dict(PHOTOS=str(folder), PIXELS=str(csv), KNOWN=1,
                                             DEM=dem, OUTPUT="memory:", **extra))["OUTPUT"]
        f = next(out.getFeatures())
        got[mode] = np.array([f["x"], f["y"]])
    # In the DEM's datum the ground is at 80 m and the camera at 80 + 100 m:
    # the same geometry as the truth, so the same horizontal point.
    assert np.hypot(*(got["takeoff"] - truth[:2])) < 0.05
    assert np.hypot(*(got["absolute"] - truth[:2])) == pytest.approx(
        30.0 / math.tan(math.radians(60)), rel=0.05)


@pytest.mark.qgis_process
def test_flight_biases_are_learnt_and_applied_through_qgis_process(tmp_path):
    # A leaning aircraft at 7 m/s whose gimbal follows 5 % of the lean, with
    # a level tilt and an 80 ms lag between the RTK fix and the exposure.
    flight = Flight(boresight_deg=(0.3, -0.4, 0.2), focal_error=0.0, dewarp=True,
                    angle_noise_deg=0.05, gps_noise_m=0.02, body_lean_deg=10.0, speed_mps=7.0,
                    level_tilt_deg=(-0.8, 0.4), gimbal_follow=0.05, time_offset_s=0.08,
                    seed=25)
    drone = make_flight(flight, height_agl=100.0, pitch=-60.0)
    folder = tmp_path / "photos"
    folder.mkdir()
    drone.write_photos(folder)
    gcps = control_points(drone, [drone.shots[i] for i in (0, 3, 7, 10, 14, 20)],
                          tmp_path / "gcps.geojson", 8, np.random.default_rng(25),
                          pixel_noise=0.5)
    cal = str(tmp_path / "cal.json")
    qgis_process_json("run", "directgeo:calibrate", "--", "PHOTOS=%s" % folder,
                      "REFERENCE=%s" % gcps, "OUTPUT=%s" % cal)
    doc = json.load(open(cal))
    assert doc["version"] == 3  # flight biases (2) and the fit's uncertainty (3)
    assert {"level_east_rad", "level_north_rad", "gimbal_follow",
            "time_offset_s"} <= set(doc["free"])
    assert doc["parameters"]["time_offset_s"] == pytest.approx(0.08, abs=0.03)
    errors = {}
    for label, extra in (("calibrated", ["CALIBRATION=%s" % cal]), ("metadata", [])):
        out = str(tmp_path / ("%s.gpkg" % label))
        qgis_process_json("run", "directgeo:footprints", "--", "PHOTOS=%s" % folder,
                          "TARGET_CRS=EPSG:%d" % drone.epsg, "OUTPUT=%s" % out, *extra)
        errors[label] = footprint_errors(drone, layer_rows(out)[1])
    assert np.median(errors["calibrated"]) < 0.2 * np.median(errors["metadata"])


@pytest.mark.qgis_process
@pytest.mark.shared_data
def test_real_p4rtk_frames_through_qgis_process(tmp_path):
    """As a user would: control points on three of the real frames, the DSM,
    calibrate; then pixels of the fourth frame to ground, against the SfM
    truth (OpenSfM poses cast on the DSM)."""
    from sfm_truth import SfmTruth
    folder = shared_path("p4rtk-oblique")
    dsm = os.path.join(folder, "dsm.tif")
    truth = SfmTruth(folder)
    held = "100_0005_0142"
    rng = np.random.default_rng(0)
    features = []
    for shot in ("100_0005_0018", "100_0005_0136", "100_0005_0140"):
        features += [({"type": "Point", "coordinates": [float(p[0]), float(p[1])]},
                      {"photo": shot + ".JPG", "col": float(c), "row": float(r), "z": float(p[2])})
                     for c, r, p in zip(*truth.control_points(shot, 12, rng))]
    gcps = write_geojson(tmp_path / "gcps.geojson", features, 32651)
    cal = str(tmp_path / "cal.json")
    qgis_process_json("run", "directgeo:calibrate", "--", "PHOTOS=%s" % folder,
                      "REFERENCE=%s" % gcps, "DEM=%s" % dsm, "OUTPUT=%s" % cal)
    doc = json.load(open(cal))
    assert doc["version"] == 3 and "time_offset_s" in doc["free"]
    pixels = tmp_path / "pixels.csv"
    pixels.write_text("photo,col,row\n" + "".join(
        "%s.JPG,%.2f,%.2f\n" % (held, c, r) for c, r in zip(*truth.evaluation_pixels())))
    errors = {}
    for label, extra in (("calibrated", ["CALIBRATION=%s" % cal]), ("metadata", [])):
        out = str(tmp_path / ("%s.gpkg" % label))
        qgis_process_json("run", "directgeo:pixelstoground", "--", "PHOTOS=%s" % folder,
                          "PIXELS=%s" % pixels, "KNOWN=1", "DEM=%s" % dsm,
                          "TARGET_CRS=EPSG:32651", "OUTPUT=%s" % out, *extra)
        layer, _ = layer_rows(out)
        got = [(f["col"], f["row"], f["x"], f["y"]) for f in layer.getFeatures()
               if isinstance(f["x"], float)]  # a pixel that misses the DSM has NULL
        c, r, x, y = np.array(got, dtype=float).T
        true_pts, ok = truth.ground(held, c, r)
        errors[label] = np.hypot(x[ok] - true_pts[ok, 0], y[ok] - true_pts[ok, 1])
        assert ok.sum() >= 50
    assert np.median(errors["calibrated"]) < 0.5 * np.median(errors["metadata"])
    assert np.percentile(errors["calibrated"], 90) < 0.5 * np.percentile(errors["metadata"], 90)
