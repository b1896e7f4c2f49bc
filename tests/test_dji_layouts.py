"""DJI's two EXIF maker note layouts, read from the real photos of
../shared/data and compared with exiftool's dumps of them (skipped when the
data is absent):

- p3-makernote/DJI_0120.JPG, a Phantom 3 (FC300S) photo without XMP: the
  older layout, an IFD of FLOATs (CameraPitch/Yaw/Roll, Pitch/Yaw/Roll,
  SpeedX/Y/Z; exiftool's group ``DJI``), little-endian inside a big-endian
  EXIF block;
- p1-nadir/DJI_20240213141303_0001.JPG, a Zenmuse P1 photo: the newer
  layout, ``[name:value]`` records (``GimbalDegree``, ``FlightDegree`` in
  tenths of a degree; exiftool's group ``MakerNotes``) beside its XMP.
"""

import json

import numpy as np
import pytest
from conftest import shared_path

from directgeo.core.geometry.camera import intrinsics_from_metadata
from directgeo.core.io.exif import DJI_LAYOUT_IFD, DJI_LAYOUT_RECORDS, read_exif
from directgeo.core.io.jpeg import read_header
from directgeo.core.io.metadata import read_photo

pytestmark = pytest.mark.shared_data


def dump(*parts):
    tool = json.load(open(shared_path(*parts), encoding="utf-8"))
    return tool[0] if isinstance(tool, list) else tool


def same_float32(ours, theirs):
    """Equal as the 32-bit FLOATs the maker note stores (exiftool prints
    their binary expansion, -75.0999984741211; the reader the decimal, -75.1)."""
    return np.array_equal(np.float32(ours), np.float32(theirs))


def tenths(text):
    """exiftool's "-5,-899,0" (yaw, pitch, roll in tenths) as degrees."""
    return tuple(int(v) / 10.0 for v in text.split(","))


def test_phantom3_maker_note_ifd_matches_exiftool():
    path = shared_path("p3-makernote", "DJI_0120.JPG")
    tool = dump("p3-makernote", "DJI_0120.exiftool.json")
    header = read_header(path)
    assert header.xmp is None and header.exif.startswith(b"MM")  # no XMP, big-endian EXIF
    warnings = []
    note = read_exif(header.exif, warnings).dji(warnings)
    assert warnings == []
    assert note.layout == DJI_LAYOUT_IFD
    assert same_float32(note.gimbal, [tool["DJI:CameraYaw"], tool["DJI:CameraPitch"],
                                      tool["DJI:CameraRoll"]])
    assert same_float32(note.flight, [tool["DJI:Yaw"], tool["DJI:Pitch"], tool["DJI:Roll"]])
    assert same_float32(note.speed, [tool["DJI:SpeedX"], tool["DJI:SpeedY"],
                                     tool["DJI:SpeedZ"]])
    # The FLOATs as DJI meant them (-75.1), not their binary expansion.
    assert note.gimbal == (90.5, -75.1, 0.0) and note.flight == (92.3, 1.0, 3.2)

    m = read_photo(path)
    assert (m.yaw, m.pitch, m.roll) == note.gimbal
    assert (m.flight_yaw, m.flight_pitch, m.flight_roll) == note.flight
    assert m.speed_ned == note.speed
    assert any("read from DJI's EXIF maker note IFD" in w for w in m.warnings), m.warnings
    assert (m.make, m.model) == (tool["IFD0:Make"], tool["IFD0:Model"])
    assert m.lat == pytest.approx(tool["Composite:GPSLatitude"], abs=1e-9)
    assert m.lon == pytest.approx(tool["Composite:GPSLongitude"], abs=1e-9)
    assert (m.width, m.height) == (tool["ExifIFD:ExifImageWidth"],
                                   tool["ExifIFD:ExifImageHeight"])
    assert (m.focal_mm, m.focal35_mm) == (tool["ExifIFD:FocalLength"],
                                          tool["ExifIFD:FocalLengthIn35mmFormat"])


def test_phantom3_altitude_below_sea_level_is_not_a_camera_height():
    m = read_photo(shared_path("p3-makernote", "DJI_0120.JPG"))
    tool = dump("p3-makernote", "DJI_0120.exiftool.json")
    assert tool["GPS:GPSAltitudeRef"] == 1  # "below sea level"
    assert m.exif_alt == tool["Composite:GPSAltitude"] == -5.777
    assert m.abs_alt is None and m.rel_alt is None
    assert m.missing_altitudes == ("abs_alt", "rel_alt")
    assert any("5.777 m below sea level is not a camera height" in w for w in m.warnings)
    # Its lens is still known (4:3 frame: the 35 mm rule is unchanged).
    intr = intrinsics_from_metadata(m)
    assert intr.fx == pytest.approx(20 * 1000 / 43.2666, rel=1e-4)


def test_p1_maker_note_records_match_exiftool_and_the_xmp():
    path = shared_path("p1-nadir", "DJI_20240213141303_0001.JPG")
    tool = dump("p1-nadir", "DJI_20240213141303_0001.exiftool.json")
    warnings = []
    note = read_exif(read_header(path).exif, warnings).dji(warnings)
    assert warnings == []
    assert note.layout == DJI_LAYOUT_RECORDS
    assert note.gimbal == tenths(tool["MakerNotes:GimbalDegree"]) == (-0.5, -89.9, 0.0)
    assert note.flight == tenths(tool["MakerNotes:FlightDegree"]) == (-0.4, 2.8, 1.5)
    m = read_photo(path)
    assert m.warnings == ()  # the XMP comes first, and agrees
    assert (m.yaw, m.pitch, m.roll) == note.gimbal
    assert (m.flight_yaw, m.flight_pitch, m.flight_roll) == note.flight
    assert (m.yaw, m.pitch) == (tool["XMP:GimbalYawDegree"], tool["XMP:GimbalPitchDegree"])
    assert (m.abs_alt, m.rel_alt) == (float(tool["XMP:AbsoluteAltitude"]),
                                      float(tool["XMP:RelativeAltitude"]))
    assert m.exif_alt == tool["EXIF:GPSAltitude"]
    assert m.speed_ned == (tool["XMP:FlightXSpeed"], tool["XMP:FlightYSpeed"],
                           tool["XMP:FlightZSpeed"])


def test_p1_without_its_xmp_reads_the_angles_from_the_maker_note(tmp_path):
    # A copy re-saved by a tool that strips XMP: the same bytes without the
    # XMP segment.
    data = open(shared_path("p1-nadir", "DJI_20240213141303_0001.JPG"), "rb").read()
    start = data.index(b"\xff\xe1", data.index(b"http://ns.adobe.com/xap/1.0/\x00") - 4)
    length = int.from_bytes(data[start + 2:start + 4], "big")
    stripped = tmp_path / "stripped.JPG"
    stripped.write_bytes(data[:start] + data[start + 2 + length:])
    m = read_photo(str(stripped))
    assert read_header(str(stripped)).xmp is None
    assert (m.yaw, m.pitch, m.roll) == (-0.5, -89.9, 0.0)
    assert (m.flight_yaw, m.flight_pitch, m.flight_roll) == (-0.4, 2.8, 1.5)
    assert any("read from DJI's EXIF maker note records (GimbalDegree, FlightDegree)" in w
               for w in m.warnings)
    assert m.abs_alt == 175.246  # EXIF GPS altitude, above sea level
