"""References a user got wrong, through ``directgeo:calibrate`` on a virtual
drone's real JPEGs: never a traceback but one line saying what is wrong and
what to check, every bad reference named at once; a reference photo that
stands far out from the others is left out, named, in the log as a warning,
the file's notes and the report; a calibration that learns nothing says so
as a warning, with the likely reason; a mounting the search chose is a
determined parameter."""

import json
import os
import re

import numpy as np
import pytest
import scenarios
from conftest import ROOT, RecordingFeedback
from qgis.core import QgsProcessingException
from scenarios import gcp_observations
from virtualdrone import (
    Flight,
    control_points,
    make_flight,
    reference_polygons,
    with_yaw_error,
    write_geojson,
)

from directgeo.core import calibration_run
from directgeo.core.rigorous import adjustment, calibration, projection

SAMPLE = os.path.join(ROOT, "sample_data", "paper")
REFERENCE_SHOTS = (1, 8, 15, 22)


@pytest.fixture(scope="module")
def nadir(tmp_path_factory):
    """An RTK nadir survey 100 m above flat ground (4 lines of 6 photos)."""
    folder = tmp_path_factory.mktemp("nadir")
    flight = Flight(boresight_deg=(0.8, -0.5, 0.6), focal_error=0.05, angle_noise_deg=0.05,
                    gps_noise_m=0.02, seed=21)
    drone = make_flight(flight, height_agl=100.0, pitch=-90.0)
    drone.write_photos(folder)
    return drone, folder


def refused(run_alg, tmp_path, **params) -> str:
    """The one line a calibration that must not run ends with; no file."""
    out = tmp_path / "refused.json"
    with pytest.raises(QgsProcessingException) as err:
        run_alg("calibrate", dict(params, OUTPUT=str(out)))
    message = str(err.value)
    assert "\n" not in message and "Traceback" not in message, message
    assert "internal error" not in message, message
    assert not out.exists()
    return message


def points_layer(drone, path, rows):
    """Control points (photo name, col, row, ground x, y, z) as a layer."""
    return write_geojson(path, [
        ({"type": "Point", "coordinates": [float(x), float(y)]},
         {"photo": name, "col": float(c), "row": float(r), "z": float(z)})
        for name, c, r, x, y, z in rows], drone.epsg)


def test_references_far_from_their_photos_are_refused_each_by_name(run_alg, nadir, tmp_path):
    # Digitised on a map in another datum: 190 m east of where they belong
    # (today a LinAlgError from the adjustment's marginals).
    drone, folder = nadir
    shots = [drone.shots[i] for i in REFERENCE_SHOTS]
    shifted = reference_polygons(drone, shots, tmp_path / "far.geojson", shift_m=(190.0, 0.0))
    message = refused(run_alg, tmp_path, PHOTOS=str(folder), REFERENCE=shifted)
    assert message.startswith("Calibration failed: ")
    for shot in shots:
        assert re.search(r"\(photo '%s\.JPG'\) lies 1\d\d m outside photo %s\.JPG's footprint "
                         r"\(its metadata can be off by \d+ m there\)"
                         % (shot.name, shot.name), message), message
    assert message.endswith(": more than the metadata can be off; check the layer's CRS and the "
                            "photo names (or the photos' positions and yaws)")
    # One polygon of four: that one, and only that one, is named.
    one = [reference_polygons(drone, [s], tmp_path / ("%d.geojson" % k),
                              shift_m=(190.0, 0.0) if k == 2 else (0.0, 0.0))
           for k, s in enumerate(shots)]
    merged = json.load(open(one[0]))
    for path in one[1:]:
        merged["features"] += json.load(open(path))["features"]
    (tmp_path / "one_far.geojson").write_text(json.dumps(merged))
    message = refused(run_alg, tmp_path, PHOTOS=str(folder),
                      REFERENCE=str(tmp_path / "one_far.geojson"))
    assert re.search(r"photo %s\.JPG's footprint" % shots[2].name, message), message
    assert not any(s.name in message for k, s in enumerate(shots) if k != 2), message


def test_control_points_at_one_photos_corners_are_refused(run_alg, nadir, tmp_path):
    # GCPs on the four image corners of a single photo, as a footprint would
    # be: one photo's own attitude cannot be told from the camera's.
    drone, folder = nadir
    shot = drone.shots[3]
    col, row = np.array([0.0, 4000.0, 4000.0, 0.0]), np.array([0.0, 0.0, 3000.0, 3000.0])
    ground, ok, _ = drone.true_ground_points(shot, col, row)
    assert ok.all()
    gcps = points_layer(drone, tmp_path / "corners.geojson",
                        [(shot.name, c, r, *g) for c, r, g in zip(col, row, ground)])
    message = refused(run_alg, tmp_path, PHOTOS=str(folder), REFERENCE=gcps)
    assert "references on one photo only (%s.JPG)" % shot.name in message
    assert "add references on more photos" in message


def test_a_footprint_of_one_photo_only_is_refused(run_alg, nadir, tmp_path):
    drone, folder = nadir
    polygon = reference_polygons(drone, [drone.shots[8]], tmp_path / "one.geojson")
    message = refused(run_alg, tmp_path, PHOTOS=str(folder), REFERENCE=polygon)
    assert "references on one photo only (DJI_0009.JPG)" in message


def test_control_points_on_one_line_are_refused(run_alg, nadir, tmp_path):
    # Points surveyed along a road, seen by four photos.
    drone, folder = nadir
    rows = []
    y = drone.shots[8].position[1] + 3.0
    for i in REFERENCE_SHOTS:
        shot = drone.shots[i]
        ground = np.column_stack([shot.position[0] + np.linspace(-40.0, 40.0, 6),
                                  np.full(6, y), np.full(6, drone.flight.ground_z)])
        col, row, _, inside, _ = projection.ground_to_pixel(drone.true_model(shot), ground)
        rows += [(shot.name, c, r, *g) for c, r, g, k in zip(col, row, ground, inside) if k]
    assert len({r[0] for r in rows}) >= 2
    message = refused(run_alg, tmp_path, PHOTOS=str(folder),
                      REFERENCE=points_layer(drone, tmp_path / "line.geojson", rows))
    assert re.search(r"all \d+ reference points lie on one line \(0\.0 m wide over \d+ m\)",
                     message), message
    assert "add points off the line" in message


def test_inconsistent_control_points_are_refused_naming_each_photo(run_alg, nadir, tmp_path):
    # Coordinates that are not where the photos see them: tens of metres
    # off, point by point.
    drone, folder = nadir
    rng = np.random.default_rng(3)
    rows = []
    for i in REFERENCE_SHOTS:
        shot = drone.shots[i]
        for c, r, x, y, z in drone.gcps(shot, 8, rng):
            dx, dy = rng.uniform(-40.0, 40.0, 2)
            rows.append((shot.name, c, r, x + dx, y + dy, z))
    message = refused(run_alg, tmp_path, PHOTOS=str(folder),
                      REFERENCE=points_layer(drone, tmp_path / "bad.geojson", rows))
    for i in REFERENCE_SHOTS:
        assert re.search(r"the control points of photo %s\.JPG fit no camera: RMS \d+ px"
                         % drone.shots[i].name, message), message
    assert "(the worst, Reference feature" in message
    assert message.endswith("): check their col and row (pixels right and down from the "
                            "top-left corner) and their coordinates")


def test_every_bad_reference_feature_is_named_in_one_run(run_alg, nadir, tmp_path):
    drone, folder = nadir
    good = json.load(open(reference_polygons(drone, [drone.shots[i] for i in REFERENCE_SHOTS],
                                             tmp_path / "good.geojson")))
    features = good["features"]
    ring = features[0]["geometry"]["coordinates"][0]
    features.append({"type": "Feature", "properties": {"photo": "DJI_0002"},
                     "geometry": {"type": "Polygon", "coordinates": [ring[:3] + ring[:1]]}})
    features.append({"type": "Feature", "properties": {"photo": "DJI_9999"},
                     "geometry": features[1]["geometry"]})
    features.append({"type": "Feature", "properties": {"photo": None},
                     "geometry": features[2]["geometry"]})
    features.append({"type": "Feature", "properties": {"photo": "DJI_0003"},
                     "geometry": {"type": "Polygon", "coordinates": [
                         [[1e12, 2.7e6], [1e12 + 10, 2.7e6], [1e12 + 10, 2.7e6 + 10],
                          [1e12, 2.7e6 + 10], [1e12, 2.7e6]]]}})
    path = tmp_path / "mixed.geojson"
    path.write_text(json.dumps(good))
    message = refused(run_alg, tmp_path, PHOTOS=str(folder), REFERENCE=str(path))
    assert message.startswith("4 reference features cannot be used: ")
    assert re.search(r"DJI_0002.*3 corners: a footprint polygon needs exactly 4", message)
    assert re.search(r"DJI_9999.*no such photo in", message)
    assert re.search(r"Reference feature \d+ names no photo", message)
    assert re.search(r"DJI_0003.*has vertices its layer's CRS cannot transform", message)
    assert message.count("; ") == 3


def test_vertices_outside_the_crs_are_refused_by_name(run_alg, nadir, tmp_path):
    # A layer whose CRS says degrees but whose numbers are not longitudes
    # and latitudes.
    drone, folder = nadir
    ring = [[120.95, 24.68], [120.96, 24.68], [120.96, 95.0], [120.95, 95.0], [120.95, 24.68]]
    path = write_geojson(tmp_path / "wgs84.geojson", [
        ({"type": "Polygon", "coordinates": [ring]}, {"photo": "DJI_0005.JPG"})], 4326)
    message = refused(run_alg, tmp_path, PHOTOS=str(folder), REFERENCE=path)
    assert re.search(r"Reference feature \d+ \(photo 'DJI_0005.JPG'\) has vertices its layer's "
                     r"CRS cannot transform", message), message


def test_normal_equations_without_information_give_an_infinite_variance():
    # Two parameters seen only as their sum, a third well: the sum's
    # direction is determined, the difference is not.
    normal = np.array([[4.0, 4.0, 0.0], [4.0, 4.0, 0.0], [0.0, 0.0, 9.0]])
    inverse, undetermined = adjustment.symmetric_inverse(normal)
    assert undetermined.tolist() == [True, True, False]
    assert inverse[2, 2] == pytest.approx(1 / 9.0)
    assert np.all(np.isfinite(inverse))
    regular = np.array([[2.0, 0.5], [0.5, 1.0]])
    inverse, undetermined = adjustment.symmetric_inverse(regular)
    assert not undetermined.any()
    assert inverse == pytest.approx(np.linalg.inv(regular))


def test_a_singular_system_left_over_is_one_clear_refusal(tmp_path, monkeypatch):
    # Should a singular system escape the checks, the user still reads one line.
    drone = make_flight(Flight(seed=4), height_agl=100.0, pitch=-90.0)
    metas = scenarios.read_photos(drone, tmp_path)
    ref = [1, 8, 15]
    obs = gcp_observations(drone, ref, np.random.default_rng(4))

    def singular(*args, **kwargs):
        raise np.linalg.LinAlgError("Singular matrix")

    monkeypatch.setattr(calibration, "solve", singular)
    with pytest.raises(calibration.CalibrationError, match="cannot be solved"):
        calibration.calibrate([metas[i] for i in ref], obs, drone.epsg)


# -- a grossly wrong reference photo --------------------------------------------
def flipped_flight(tmp_path, flipped, pitch=-70.0, seed=12):
    """The oblique hills flight of ``scenarios.oblique_hills_gcps`` at
    ``pitch``, control points on five photos, photo ``flipped`` (an index
    into them, or None) with both its yaws half a turn off; the calibration
    with it, the one without it, and the held-out errors of both."""
    rng = np.random.default_rng(seed)
    flight = Flight(boresight_deg=(-0.5, 0.8, 0.3), focal_error=0.05, rtk=False,
                    gps_noise_m=0.8, alt_bias_m=3.0, alt_noise_m=0.3, angle_noise_deg=0.1,
                    seed=seed)
    drone = make_flight(flight, height_agl=100.0, pitch=pitch, lines=4, per_line=6,
                        spacing_m=70.0, hilly=True)
    ref = [0, 5, 9, 14, 20]
    with_yaw_error(drone, [ref[flipped]], 180.0)
    metas = scenarios.read_photos(drone, tmp_path)
    obs = gcp_observations(drone, ref, rng, pixel_noise=1.0)
    result = calibration.calibrate([metas[i] for i in ref], obs, drone.epsg, ground=drone.ground)
    kept = [i for k, i in enumerate(ref) if k != flipped]
    without = calibration.calibrate(
        [metas[i] for i in kept],
        [calibration.Observation(kept.index(ref[o.photo_index]), o.col, o.row, o.ground, o.kind)
         for o in obs if o.photo_index != flipped], drone.epsg, ground=drone.ground)
    errors = {label: scenarios.held_out_errors(drone, metas, ref, r.correction, drone.ground)[0]
              for label, r in (("with", result), ("without", without))}
    return drone, metas[ref[flipped]].photo, result, without, errors


@pytest.mark.parametrize("flipped, pitch", [(1, -70.0), (3, -90.0)])
def test_a_reference_photo_with_its_yaw_half_a_turn_off_is_left_out(tmp_path, flipped, pitch):
    drone, name, result, without, errors = flipped_flight(tmp_path, flipped, pitch)
    assert [p.photo for p in result.photos if p.left_out] == [name]
    warning = next(w for w in result.warnings if name in w)
    assert "left out of the fit" in warning and "yaw" in warning
    assert warning in result.notes
    # Its residuals under the final calibration are still shown, and large.
    photo = next(p for p in result.photos if p.photo == name)
    assert photo.residuals_m and np.sqrt(np.mean(np.square(photo.residuals_m))) > 10.0
    assert next(p for p in result.to_doc()["photos"] if p["photo"] == name)["left_out"]
    # It does not bend the shared parameters: the calibration is the one
    # without it, within 10 % on the photos held out of both.
    for q in (50, 90):
        assert np.percentile(errors["with"], q) <= 1.1 * np.percentile(errors["without"], q)
    assert result.free == without.free
    assert result.rmse_m == pytest.approx(without.rmse_m, rel=0.1)


def test_two_reference_photos_that_disagree_are_refused_naming_the_wrong_one(tmp_path):
    drone = make_flight(Flight(focal_error=0.03, angle_noise_deg=0.1, seed=14),
                        height_agl=100.0, pitch=-90.0)
    ref = [2, 15]
    with_yaw_error(drone, [15], 180.0)
    metas = scenarios.read_photos(drone, tmp_path)
    obs = gcp_observations(drone, ref, np.random.default_rng(14))
    with pytest.raises(calibration.CalibrationError,
                       match="the references of photo DJI_0016.JPG disagree with the other "
                             "photos'.*check its yaw"):
        calibration.calibrate([metas[i] for i in ref], obs, drone.epsg)


def test_a_mounting_the_search_chose_is_a_determined_parameter(tmp_path):
    # References only from a flight line whose yaws are all half a turn
    # off: at nadir the search finds a mounting turned about the camera's
    # axis — it changes the mapping by tens of metres and is reported as
    # determined, with its evidence, never as "nothing determined".
    flight = Flight(boresight_deg=(0.5, -0.4, 0.3), focal_error=0.03, rtk=False,
                    gps_noise_m=0.5, angle_noise_deg=0.1, seed=31)
    drone = make_flight(flight, height_agl=100.0, pitch=-90.0, spacing_m=70.0)
    with_yaw_error(drone, range(6, 12), 180.0)
    metas = scenarios.read_photos(drone, tmp_path)
    ref = [6, 8, 10, 11]
    obs = gcp_observations(drone, ref, np.random.default_rng(3))
    result = calibration.calibrate([metas[i] for i in ref], obs, drone.epsg)
    assert result.correction.mounting != 0
    assert not result.determines_nothing
    chosen, standard = result.search_rms_px
    assert standard > 10 * chosen
    assert any("camera mounting %d" % result.correction.mounting in n
               and "RMS %.1f px against %.1f px" % (chosen, standard) in n for n in result.notes)
    assert not any("determine no parameter" in n for n in result.notes)
    run = calibration_run.rigorous_run([metas[i] for i in ref], obs, drone.epsg)
    assert run.log[-1].startswith("Determined by the search: camera mounting %d"
                                  % result.correction.mounting)
    assert not run.warnings
    row = next(r for r in run.parameters if r[0] == "mounting")
    assert "chosen by the search" in row[3]


# -- through the algorithm ------------------------------------------------------
def test_a_wrong_reference_photo_is_left_out_with_a_warning(run_alg, nadir, tmp_path):
    drone, _ = nadir
    folder = tmp_path / "photos"
    folder.mkdir()
    with_yaw_error(drone, [15], 180.0)
    try:
        drone.write_photos(folder)
    finally:
        with_yaw_error(drone, [15], 180.0)  # the module's flight as it was
    shots = [drone.shots[i] for i in (1, 8, 15, 22, 10)]
    gcps = control_points(drone, shots, tmp_path / "gcps.geojson", 8,
                          np.random.default_rng(5), pixel_noise=0.5)
    feedback = RecordingFeedback()
    cal, page = str(tmp_path / "cal.json"), str(tmp_path / "report.html")
    result = run_alg("calibrate", {"PHOTOS": str(folder), "REFERENCE": gcps, "OUTPUT": cal,
                                   "REPORT": page}, feedback)
    assert result["PHOTOS_USED"] == 4  # the fit's: the photo left out is not used
    warned = [w for w in feedback.warnings if "DJI_0016.JPG left out of the fit" in w]
    assert len(warned) == 1
    assert not any("DJI_0016.JPG left out" in line for line in feedback.infos)
    doc = json.load(open(cal))
    assert warned[0] in doc["notes"] and warned[0] in doc["warnings"]
    assert [p["photo"] for p in doc["photos"] if p["left_out"]] == ["DJI_0016.JPG"]
    html = open(page, encoding="utf-8").read()
    assert "DJI_0016.JPG left out of the fit" in html and "(left out of the fit)" in html
    assert result["RMSE_M"] < 1.0


def test_a_calibration_that_learns_nothing_warns_with_the_likely_reason(run_alg, tmp_path):
    # The paper's sample footprints under the default (rigorous) method.
    feedback = RecordingFeedback()
    cal, page = str(tmp_path / "cal.json"), str(tmp_path / "report.html")
    result = run_alg("calibrate", {"PHOTOS": SAMPLE, "OUTPUT": cal, "REPORT": page,
                                   "REFERENCE": os.path.join(SAMPLE, "reference.geojson")},
                     feedback)
    nothing = [w for w in feedback.warnings if "the references determine no parameter" in w]
    assert len(nothing) == 1
    assert re.search(r"RMS 10\.\d m, \d+ px", nothing[0]), nothing[0]
    assert "another camera model" in nothing[0]
    paper = [w for w in feedback.warnings if w.startswith("the paper method fits these "
                                                           "references with RMS")]
    assert len(paper) == 1
    got = re.search(r"RMS ([\d.]+) m against ([\d.]+) m", paper[0])
    assert float(got.group(1)) < 0.2 and float(got.group(2)) == pytest.approx(
        result["RMSE_M"], abs=0.05)
    assert not any("determine no parameter" in line for line in feedback.infos)
    doc = json.load(open(cal))
    assert nothing[0] in doc["notes"] and paper[0] in doc["notes"]
    html = open(page, encoding="utf-8").read()
    assert "the references determine no parameter" in html and "the paper method fits" in html
