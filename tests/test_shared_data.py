"""The real DJI photos of ../shared/data, checked against their own XMP text
(read here with a plain regular expression, independently of the reader)
and exiftool's dump."""

import glob
import json
import os
import re

import pytest
from conftest import shared_path

from directgeo.core.geometry.camera import intrinsics_from_metadata
from directgeo.core.io.metadata import read_photo

pytestmark = pytest.mark.shared_data


def xmp_values(path):
    head = open(path, "rb").read(256 * 1024)
    start, end = head.index(b"<x:xmpmeta"), head.index(b"</x:xmpmeta>")
    text = head[start:end].decode("utf-8")
    return dict(re.findall(r'drone-dji:(\w+)="([^"]*)"', text))


def p4rtk_photos():
    folder = shared_path("p4rtk-oblique")
    return sorted(glob.glob(os.path.join(folder, "*.JPG")))


def test_p4rtk_frame_0018_values():
    m = read_photo(shared_path("p4rtk-oblique", "100_0005_0018.JPG"))
    assert (m.lat, m.lon) == (24.68027804, 120.95170160)
    assert (m.abs_alt, m.rel_alt, m.yaw, m.pitch) == (186.57, 99.96, 92.9, -60.0)
    assert m.dewarp[0] == 3657.02
    assert (m.width, m.height) == (5472, 3648)
    assert m.utm_epsg == 32651
    assert (m.make, m.model) == ("DJI", "FC6310R")
    assert m.rtk_flag == 50
    assert m.warnings == ()


def test_p4rtk_frames_match_their_xmp_text():
    photos = p4rtk_photos()
    assert len(photos) == 4
    for path in photos:
        m = read_photo(path)
        x = xmp_values(path)
        assert m.lat == pytest.approx(float(x["GpsLatitude"]), abs=1e-7)
        assert m.lon == pytest.approx(float(x["GpsLongtitude"]), abs=1e-7)
        for field, tag in (("abs_alt", "AbsoluteAltitude"), ("rel_alt", "RelativeAltitude"),
                           ("yaw", "GimbalYawDegree"), ("pitch", "GimbalPitchDegree"),
                           ("roll", "GimbalRollDegree"), ("flight_yaw", "FlightYawDegree"),
                           ("flight_pitch", "FlightPitchDegree"),
                           ("flight_roll", "FlightRollDegree"),
                           ("calibrated_focal_px", "CalibratedFocalLength"),
                           ("rtk_std_hgt", "RtkStdHgt")):
            assert getattr(m, field) == float(x[tag]), (path, field)
        dewarp = [float(v) for v in x["DewarpData"].split(";")[1].split(",")]
        assert list(m.dewarp) == dewarp
        assert (m.width, m.height, m.utm_epsg) == (5472, 3648, 32651)
        intr = intrinsics_from_metadata(m)
        assert intr.source == "dewarp"
        assert intr.cx == pytest.approx(2736 + dewarp[2])


def test_p1_frame_matches_xmp_and_exiftool():
    path = shared_path("p1-nadir", "DJI_20240213141303_0001.JPG")
    m = read_photo(path)
    x = xmp_values(path)
    tool = json.load(open(shared_path("p1-nadir", "DJI_20240213141303_0001.exiftool.json")))
    tool = tool[0] if isinstance(tool, list) else tool
    assert m.lat == pytest.approx(float(x["GpsLatitude"]), abs=1e-7)
    assert m.lon == pytest.approx(float(x["GpsLongitude"]), abs=1e-7)
    assert (m.abs_alt, m.rel_alt) == (175.246, 149.938)
    assert (m.yaw, m.pitch, m.roll) == (-0.5, -89.9, 0.0)
    assert (m.width, m.height) == (tool["EXIF:ExifImageWidth"], tool["EXIF:ExifImageHeight"])
    assert (m.width, m.height) == (8192, 5460)
    assert m.focal_mm == tool["EXIF:FocalLength"]
    assert m.focal35_mm == tool["EXIF:FocalLengthIn35mmFormat"]
    assert m.model == tool["EXIF:Model"] == "ZenmuseP1"
    assert m.lat == pytest.approx(tool["EXIF:GPSLatitude"], abs=2e-7)
    assert m.utm_epsg == 32636
    assert m.dewarp is None
    assert intrinsics_from_metadata(m).source == "focal35"


def test_an_old_dji_photo_maps_once_its_flying_height_is_given(run_alg, feedback, tmp_path):
    """The Phantom 3 frame has its angles in the maker note and no usable
    altitude (EXIF: 5.777 m below sea level): refused with what to give;
    given a flying height of 40 m above a take-off ground at 0 m, its
    footprint lies where a camera 40 m up, looking 75.1° down to the east
    (yaw 90.5°), sees."""
    import math

    from qgis.core import QgsVectorLayer
    folder = os.path.dirname(shared_path("p3-makernote", "DJI_0120.JPG"))
    result = run_alg("footprints", {"PHOTOS": folder, "OUTPUT": "memory:"}, feedback)
    assert result["COUNT"] == 0 and "FLYING_HEIGHT" in feedback.errors[0]
    out = run_alg("footprints", {"PHOTOS": folder, "FLYING_HEIGHT": 40.0, "ALTITUDE": 1,
                                 "TAKEOFF_Z": 0.0, "TARGET_CRS": "EPSG:32617",
                                 "OUTPUT": str(tmp_path / "p3.gpkg")})["OUTPUT"]
    feature = next(QgsVectorLayer(out, "p3", "ogr").getFeatures())
    assert feature["cam_z"] == pytest.approx(40.0)
    centre = feature.geometry().centroid().asPoint()
    east, north = centre.x() - feature["cam_x"], centre.y() - feature["cam_y"]
    assert math.hypot(east, north) > 40.0 / math.tan(math.radians(75.1)) * 0.8
    assert east > 5 * abs(north)
