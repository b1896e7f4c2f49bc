"""The calibration file: atomic writes, validation with clear errors."""

import json
import math
import os

import pytest
from photofactory import PhotoSpec, write_photo

from directgeo.core.io import calibration_file as cf
from directgeo.core.io.metadata import read_photo

GOOD = {"method": "paper", "camera": {"make": "DJI", "model": "M3E", "width": 5280,
                                      "height": 3956},
        "view": {"d": [0, 0, 0], "s": [1, 1, 1], "c": [0, 1, 2]}, "tx_rad": 0.46,
        "ty_rad": 0.64, "rmse_m": 0.5, "photos": []}


def test_round_trip_is_atomic_and_versioned(tmp_path):
    path = str(tmp_path / "cal.json")
    cf.write_calibration(path, GOOD)
    doc = cf.read_calibration(path)
    assert doc["format"] == "directgeo-calibration" and doc["version"] == 1
    assert doc["view"] == GOOD["view"]
    assert [p for p in os.listdir(tmp_path)] == ["cal.json"]  # no temporary left


def test_a_failed_write_keeps_the_old_file(tmp_path):
    path = str(tmp_path / "cal.json")
    cf.write_calibration(path, GOOD)
    bad = dict(GOOD, rmse_m=float("nan"))
    with pytest.raises(cf.CalibrationFileError, match="rmse_m|non-finite"):
        cf.write_calibration(path, bad)
    assert cf.read_calibration(path)["rmse_m"] == 0.5
    assert os.listdir(tmp_path) == ["cal.json"]


@pytest.mark.parametrize("text, reason", [
    ("", "not a valid calibration file"),
    ("{\"rmse_m\": NaN}", "not a valid calibration file"),
    ("[1, 2]", "not a DirectGeo calibration file"),
    (json.dumps({"format": "other"}), "not a DirectGeo calibration file"),
    (json.dumps(dict(GOOD, format="directgeo-calibration", version=4)), "newer DirectGeo"),
    (json.dumps(dict(GOOD, format="directgeo-calibration", version="1")), "invalid version"),
    (json.dumps(dict(GOOD, format="directgeo-calibration", version=1, method="magic")),
     "unknown method"),
    (json.dumps(dict(GOOD, format="directgeo-calibration", version=1,
                     camera={"width": 0, "height": 5})), "camera width"),
    (json.dumps({k: v for k, v in dict(GOOD, format="directgeo-calibration",
                                       version=1).items() if k != "view"}), "lacks view"),
])
def test_bad_files_are_refused_naming_file_and_reason(tmp_path, text, reason):
    path = tmp_path / "bad.json"
    path.write_text(text)
    with pytest.raises(cf.CalibrationFileError) as err:
        cf.read_calibration(str(path))
    assert str(err.value).startswith(str(path))
    assert reason in str(err.value)


def test_binary_and_missing_files(tmp_path):
    path = tmp_path / "photo.jpg"
    path.write_bytes(b"\xff\xd8\xff\xe1\x00\x10" + bytes(range(256)))
    with pytest.raises(cf.CalibrationFileError, match="not"):
        cf.read_calibration(str(path))
    with pytest.raises(cf.CalibrationFileError, match="cannot read"):
        cf.read_calibration(str(tmp_path / "none.json"))


def test_other_camera_is_a_warning(tmp_path):
    doc = dict(GOOD, format="directgeo-calibration", version=1)
    same = read_photo(write_photo(tmp_path / "a.jpg", PhotoSpec(model="M3E", width=5280,
                                                                 height=3956)))
    other = read_photo(write_photo(tmp_path / "b.jpg", PhotoSpec(model="FC6310R")))
    assert cf.camera_mismatch(doc, same) is None
    assert "FC6310R" in cf.camera_mismatch(doc, other)


def test_unusable_method_parameters_are_refused_by_the_algorithms(run_alg, tmp_path):
    from qgis.core import QgsProcessingException
    folder = tmp_path / "p"
    folder.mkdir()
    write_photo(folder / "a.jpg", PhotoSpec())
    for bad in (dict(GOOD, view={"d": [0, 0], "s": [1, 1, 1], "c": [0, 1, 2]}),
                dict(GOOD, tx_rad=-1.0),
                {"method": "rigorous", "camera": GOOD["camera"],
                 "parameters": {"mounting": 99}}):
        path = str(tmp_path / "cal.json")
        with pytest.raises(cf.CalibrationFileError, match="cal.json"):
            cf.write_calibration(path, bad)  # DirectGeo writes no such file ...
        with open(path, "w", encoding="utf-8") as fh:  # ... someone else may
            json.dump(dict(bad, format=cf.FORMAT, version=1), fh)
        with pytest.raises(QgsProcessingException, match="cal.json"):
            run_alg("footprints", {"PHOTOS": str(folder), "CALIBRATION": path,
                                   "OUTPUT": "memory:"})


# -- untrusted files ----------------------------------------------------------
FIXTURES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "fixtures")


def fixture(name: str) -> dict:
    with open(os.path.join(FIXTURES, name), encoding="utf-8") as fh:
        return json.load(fh)


def refused(path, *field) -> str:
    """The message of reading ``path``, which must be refused naming the
    file and each of ``field``."""
    with pytest.raises(cf.CalibrationFileError) as err:
        cf.read_calibration(str(path))
    message = str(err.value)
    assert message.startswith(str(path) + ": "), message
    for name in field:
        assert name in message, message
    assert len(message) < len(str(path)) + 200, message  # one clear line
    return message


def test_the_yaw_sources_and_mountings_are_those_of_the_rigorous_model():
    from directgeo.core.geometry import rotation
    from directgeo.core.rigorous import projection
    assert cf.YAW_SOURCES == projection.YAW_SOURCES
    assert cf.MOUNTINGS == len(rotation.mountings())


@pytest.mark.parametrize("name", ["calibration_v1_paper.json", "calibration_v1_rigorous.json",
                                  "calibration_v2_rigorous.json"])
def test_every_file_directgeo_wrote_is_written_and_read_again_unchanged(name, tmp_path):
    doc = cf.read_calibration(os.path.join(FIXTURES, name))
    path = str(tmp_path / name)
    cf.write_calibration(path, doc)
    assert cf.read_calibration(path) == doc == fixture(name)


def test_a_fifo_is_refused_at_once(tmp_path):
    import threading
    path = str(tmp_path / "cal.json")
    os.mkfifo(path)
    outcome = []

    def read():
        try:
            cf.read_calibration(path)
            outcome.append("read")
        except cf.CalibrationFileError as err:
            outcome.append(str(err))

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    reader.join(timeout=10)
    if reader.is_alive():  # hangs opening the FIFO: a writer releases it, the test fails
        os.close(os.open(path, os.O_WRONLY | os.O_NONBLOCK))
        reader.join(timeout=10)
        pytest.fail("reading a FIFO waits for a writer")
    assert outcome == [path + ": not a calibration file (not a regular file)"]


def test_a_directory_is_refused(tmp_path):
    refused(tmp_path, "not a regular file")


def test_a_utf8_byte_order_mark_is_accepted(tmp_path):
    path = tmp_path / "bom.json"
    path.write_bytes(b"\xef\xbb\xbf" + json.dumps(dict(GOOD, format=cf.FORMAT, version=1)).encode())
    assert cf.read_calibration(str(path))["view"] == GOOD["view"]
    path.write_bytes(b"\xef\xbb\xbf\xef\xbb\xbf" + json.dumps(GOOD).encode())
    refused(path, "not a valid calibration file")


def test_a_file_over_the_size_bound_is_refused_before_it_is_read(tmp_path):
    path = tmp_path / "huge.json"
    with open(path, "wb") as fh:
        fh.truncate(cf.MAX_FILE_BYTES + 1)  # sparse: nothing is written
    refused(path, "too large")


def test_deep_nesting_is_refused_without_recursion(tmp_path):
    path = tmp_path / "deep.json"
    deep = "[" * 10000 + "]" * 10000
    path.write_text('{"format": "%s", "version": 1, "x": %s}' % (cf.FORMAT, deep))
    refused(path, "nested deeper than 32 levels")
    path.write_text("[" * 10000)  # unclosed
    refused(path, "nested deeper")
    path.write_text('{"a": "%s", "b": [[1]]}' % ("[" * 10000))  # brackets in a string: text
    refused(path, "not a DirectGeo calibration file")
    with pytest.raises(cf.CalibrationFileError, match="nested deeper"):
        nested = []
        nested.append(nested)  # a cycle, as a bug might make
        cf.write_calibration(str(tmp_path / "cycle.json"), dict(GOOD, notes=nested))


RIGOROUS = "calibration_v2_rigorous.json"
PAPER = "calibration_v1_paper.json"


def with_text(doc: dict, where: str, text: str) -> str:
    """``doc`` as JSON, with the value at the dotted path ``where`` (one
    index as ``name.3``) replaced by the raw JSON ``text``."""
    marker = "__directgeo_marker__"
    node = doc = json.loads(json.dumps(doc))
    *parents, last = where.split(".")
    for key in parents:
        node = node[int(key)] if isinstance(node, list) else node[key]
    node[int(last) if isinstance(node, list) else last] = marker
    return json.dumps(doc).replace('"%s"' % marker, text)


@pytest.mark.parametrize("base, where, text, field", [
    # numbers out of any range, as the JSON text says them
    (RIGOROUS, "parameters.focal_scale", "1e400", "parameters.focal_scale"),
    (RIGOROUS, "parameters.focal_scale", "-1e400", "parameters.focal_scale"),
    (RIGOROUS, "parameters.focal_scale", "9" * 400, "parameters.focal_scale"),
    (RIGOROUS, "parameters.focal_scale", "-" + "9" * 5000, "parameters.focal_scale"),
    (RIGOROUS, "parameters.time_offset_s", "Infinity", "parameters.time_offset_s"),
    (RIGOROUS, "parameters.boresight_rad.2", "NaN", "parameters.boresight_rad[2]"),
    (RIGOROUS, "photos.0.residuals_m.3", "1e999", "photos[0].residuals_m[3]"),
    (RIGOROUS, "sigma.gimbal_follow", "9" * 400, "sigma.gimbal_follow"),
    # values that would make the mapping infinite or NaN
    (RIGOROUS, "parameters.focal_scale", "1e-300", "parameters.focal_scale"),
    (RIGOROUS, "parameters.focal_scale", "0", "parameters.focal_scale"),
    (RIGOROUS, "parameters.boresight_rad.1", "1e300", "parameters.boresight_rad[1]"),
    (RIGOROUS, "parameters.position_offset_m.2", "-1e300", "parameters.position_offset_m[2]"),
    (RIGOROUS, "parameters.k1_delta", "1e20", "parameters.k1_delta"),
    (RIGOROUS, "parameters.level_tilt_rad.0", "3.2", "parameters.level_tilt_rad[0]"),
    (RIGOROUS, "parameters.gimbal_follow", "-7", "parameters.gimbal_follow"),
    (RIGOROUS, "parameters.time_offset_s", "86400", "parameters.time_offset_s"),
    (RIGOROUS, "parameters.principal_offset_px.0", "1e9", "parameters.principal_offset_px[0]"),
    # (off the image: reference_size is 4000 × 3000)
    (RIGOROUS, "parameters.principal_offset_px.1", "-1500.5", "parameters.principal_offset_px[1]"),
    (RIGOROUS, "parameters.reference_size", "[0, 0]", "parameters.reference_size"),
    (RIGOROUS, "parameters.reference_size", "[4000.5, 3000]", "parameters.reference_size"),
    (RIGOROUS, "parameters.mounting", "24", "parameters.mounting"),
    (RIGOROUS, "parameters.mounting", "-1", "parameters.mounting"),
    (RIGOROUS, "parameters.yaw_source", '"compass"', "parameters.yaw_source"),
    (RIGOROUS, "camera.width", "0", "camera width"),
    (RIGOROUS, "camera.height", "1000001", "camera height"),
    (PAPER, "tx_rad", "3.1416", "tx_rad"),
    (PAPER, "ty_rad", "0", "ty_rad"),
    (PAPER, "view.d.0", "1e300", "view.d[0]"),
    (PAPER, "view.s", "[1, 0, 1]", "view.s"),
    (PAPER, "view.c", "[0, 0, 1]", "view.c"),
    # wrong types: strings for numbers, booleans, lists where objects belong ...
    (RIGOROUS, "parameters.focal_scale", '"1.0"', "parameters.focal_scale"),
    (RIGOROUS, "parameters.mounting", "true", "parameters.mounting"),
    (RIGOROUS, "parameters.mounting", "0.0", "parameters.mounting"),
    (RIGOROUS, "parameters.boresight_rad", '"0 0 0"', "parameters.boresight_rad"),
    (RIGOROUS, "parameters.boresight_rad", "[0, 0]", "parameters.boresight_rad"),
    (RIGOROUS, "parameters.boresight_rad.0", "null", "parameters.boresight_rad[0]"),
    (RIGOROUS, "parameters.boresight_rad.0", "[0]", "parameters.boresight_rad[0]"),
    (RIGOROUS, "parameters", "[1, 2]", "parameters"),
    (RIGOROUS, "parameters", "null", "parameters"),
    (RIGOROUS, "camera", "[5280, 3956]", "camera"),
    (RIGOROUS, "camera.model", "7", "camera.model"),
    (RIGOROUS, "photos", '{"photo": "a"}', "photos"),
    (RIGOROUS, "photos.0", "[]", "photos"),
    (RIGOROUS, "photos.0.photo", "[]", "photos[0].photo"),
    (RIGOROUS, "notes", '"one note"', "notes"),
    (RIGOROUS, "sigma", "[1]", "sigma"),
    (RIGOROUS, "rmse_m", '"small"', "rmse_m"),
    (PAPER, "tx_rad", '"0.46"', "tx_rad"),
    (PAPER, "view", "[[0, 0, 0], [1, 1, 1], [0, 1, 2]]", "view"),
    (PAPER, "view.d", "{}", "view.d"),
    (PAPER, "photos.1.A", "3", "photos[1].A"),
])
def test_a_bad_field_is_refused_naming_the_file_and_the_field(tmp_path, base, where, text,
                                                              field):
    path = tmp_path / "bad.json"
    path.write_text(with_text(fixture(base), where, text))
    refused(path, field)


def version_3(cov=None, **photo):
    """The version 2 fixture with an uncertainty block (version 3) for its
    fitted parameters: a diagonal covariance unless ``cov`` is given."""
    doc = fixture(RIGOROUS)
    n = len(doc["free"])
    sigma = {"attitude_rad": [0.003, 0.004, 0.006], "attitude_dof": 9.0,
             "position_m": None, "position_dof": None}
    sigma.update(photo)
    return dict(doc, version=3, uncertainty={
        "covariance": {"names": list(doc["free"]),
                       "matrix": cov if cov is not None else
                       [[1e-6 if i == j else 0.0 for j in range(n)] for i in range(n)]},
        "held_sigma": {"level_east_rad": 0.001}, "photo_sigma": sigma,
        "held_sensitivity": {"names": ["focal_scale", "k1_delta"],
                             "matrix": [[0.1, -0.2] for _ in range(n)]}})


def test_a_version_3_file_with_its_uncertainty_is_read(tmp_path):
    path = str(tmp_path / "v3.json")
    cf.write_calibration(path, version_3())
    doc = cf.read_calibration(path)
    assert doc["version"] == 3 and doc["uncertainty"]["covariance"]["names"] == doc["free"]
    assert cf.PARAMETER_NAMES == __import__(
        "directgeo.core.rigorous.adjustment", fromlist=["NAMES"]).NAMES


@pytest.mark.parametrize("change, field", [
    (lambda d: d["uncertainty"]["covariance"]["matrix"][0].__setitem__(1, 1e-3),
     "symmetric"),
    (lambda d: d["uncertainty"]["covariance"]["matrix"][0].__setitem__(0, -1e-6),
     "positive semi-definite"),
    (lambda d: d["uncertainty"]["covariance"]["matrix"].pop(), "one per fitted parameter"),
    (lambda d: d["uncertainty"]["covariance"]["names"].reverse(), "fitted parameters"),
    (lambda d: d["uncertainty"]["covariance"]["names"].__setitem__(0, "magic"),
     "uncertainty.covariance.names"),
    (lambda d: d["uncertainty"]["held_sigma"].__setitem__("level_east_rad", -1.0),
     "uncertainty.held_sigma.level_east_rad"),
    (lambda d: d["uncertainty"]["held_sigma"].__setitem__("nothing", 1.0),
     "uncertainty.held_sigma"),
    (lambda d: d["uncertainty"]["photo_sigma"].__setitem__("attitude_rad", [0.1, 0.1]),
     "uncertainty.photo_sigma.attitude_rad"),
    (lambda d: d["uncertainty"]["photo_sigma"].__setitem__("position_m", [1.0, -1.0, 1.0]),
     "uncertainty.photo_sigma.position_m[1]"),
    (lambda d: d["uncertainty"]["photo_sigma"].__setitem__("attitude_dof", -2),
     "uncertainty.photo_sigma.attitude_dof"),
    (lambda d: d["uncertainty"]["photo_sigma"].__setitem__("tilt_dof", math.nan),
     "uncertainty.photo_sigma.tilt_dof"),
    (lambda d: d["uncertainty"]["photo_sigma"].__setitem__("heading_dof", "five"),
     "uncertainty.photo_sigma.heading_dof"),
    (lambda d: d["uncertainty"].__setitem__("covariance", [1]), "uncertainty.covariance"),
    (lambda d: d.__setitem__("uncertainty", "none"), "uncertainty"),
    (lambda d: d["uncertainty"]["held_sensitivity"]["names"].__setitem__(0, "boresight_x_rad"),
     "uncertainty.held_sensitivity.names"),
    (lambda d: d["uncertainty"]["held_sensitivity"]["matrix"][0].pop(),
     "uncertainty.held_sensitivity.matrix"),
    (lambda d: d["uncertainty"]["held_sensitivity"]["matrix"][1].__setitem__(0, 1e300),
     "uncertainty.held_sensitivity.matrix[1][0]"),
])
def test_a_bad_uncertainty_is_refused_naming_its_field(tmp_path, change, field):
    doc = version_3()
    n = len(doc["free"])
    assert n >= 2
    change(doc)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(doc))
    refused(path, field)


def test_a_missing_version_2_field_is_its_default_and_unknown_fields_are_kept(tmp_path):
    doc = fixture("calibration_v1_rigorous.json")
    for name in ("level_tilt_rad", "gimbal_follow", "time_offset_s", "mounting_matrix"):
        del doc["parameters"][name]
    doc["added_by_a_newer_directgeo"] = {"anything": [1, "two", None, True]}
    path = tmp_path / "v1.json"
    path.write_text(json.dumps(doc))
    assert cf.read_calibration(str(path)) == doc
    doc["added_by_a_newer_directgeo"]["anything"].append(1e400)
    path.write_text(json.dumps(doc))  # as Infinity
    refused(path, "added_by_a_newer_directgeo.anything[4]", "not a finite number")


def test_the_principal_point_may_move_to_the_edge_of_the_image_it_refers_to(tmp_path):
    doc = fixture(RIGOROUS)
    doc["parameters"]["principal_offset_px"] = [2000, -1500]  # reference_size 4000 × 3000
    path = tmp_path / "edge.json"
    path.write_text(json.dumps(doc))
    assert cf.read_calibration(str(path)) == doc
    doc["parameters"]["reference_size"] = None  # then the camera's pixels: 4000 × 3000 too
    doc["camera"] = dict(doc["camera"], width=400, height=300)
    path.write_text(json.dumps(doc))
    refused(path, "parameters.principal_offset_px[0]", "between -200 and 200")


def test_odd_keys_are_named_shortly(tmp_path):
    path = tmp_path / "odd.json"
    path.write_text(json.dumps({"k" * 10000: {"a b": [1e400]}}).replace("Infinity", "1e999"))
    message = refused(path, "not a finite number")
    assert '"a b"[0]' in message and "…" in message
    path.write_text(json.dumps(dict(GOOD, format=cf.FORMAT, version="9" * 100000)))
    refused(path, "invalid version")


def test_not_utf8_is_refused(tmp_path):
    path = tmp_path / "latin1.json"
    path.write_bytes(json.dumps(dict(GOOD, format=cf.FORMAT, notes=["Zürich"]),
                                ensure_ascii=False).encode("latin-1"))
    refused(path, "not UTF-8")


def test_a_run_s_files_land_together_or_not_at_all(tmp_path):
    """The calibration and its report: when one cannot be written, neither
    replaces what was there, and no temporary file is left."""
    from directgeo.core.errors import OutputError
    from directgeo.core.io.files import write_texts
    good, report = tmp_path / "cal.json", tmp_path / "report.html"
    good.write_text("old calibration")
    blocked = tmp_path / "no_such_folder" / "report.html"
    with pytest.raises(OutputError, match="no_such_folder"):
        write_texts([(str(good), "new calibration"), (str(blocked), "<html>")])
    assert good.read_text() == "old calibration"
    assert sorted(os.listdir(tmp_path)) == ["cal.json"]
    write_texts([(str(good), "new calibration"), (str(report), "<html>")])
    assert good.read_text() == "new calibration" and report.read_text() == "<html>"
    assert sorted(os.listdir(tmp_path)) == ["cal.json", "report.html"]


def test_a_written_calibration_is_readable_as_a_new_file_would_be(tmp_path):
    from directgeo.core.io.files import write_texts
    target = tmp_path / "cal.json"
    mask = os.umask(0o022)
    try:
        write_texts([(str(target), "{}")])
    finally:
        os.umask(mask)
    assert oct(target.stat().st_mode & 0o777) == oct(0o666 & ~0o022)
