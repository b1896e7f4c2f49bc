"""The calibration file: atomic writes, validation with clear errors."""

import json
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
    (json.dumps(dict(GOOD, format="directgeo-calibration", version=3)), "newer DirectGeo"),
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
        cf.write_calibration(path, bad)
        with pytest.raises(QgsProcessingException, match="cal.json"):
            run_alg("footprints", {"PHOTOS": str(folder), "CALIBRATION": path,
                                   "OUTPUT": "memory:"})
