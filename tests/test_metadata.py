"""core.metadata.read_photo on JPEGs written byte by byte (photofactory)."""

import math

import pytest
from photofactory import PhotoSpec, jpeg, write_photo

from directgeo.core.io.metadata import PhotoError, read_photo

DEWARP = (3657.02, 3650.62, -4.03, 23.1, -0.267098, 0.111977, 0.000924881, 0.0000882056,
          -0.0331614)


def photo(tmp_path, name="DJI_0001.JPG", **kw):
    return read_photo(write_photo(tmp_path / name, PhotoSpec(**kw)))


def test_every_field_is_read(tmp_path):
    m = photo(tmp_path, width=640, height=480, exif_width=5472, exif_height=3648,
              dewarp=DEWARP, calibrated_focal_px=3666.666504,
              calibrated_center=(2736.0, 1824.0), rtk_flag=50,
              rtk_std=(0.00935, 0.0097, 0.02382))
    assert m.photo == "DJI_0001.JPG"
    assert m.time == "2019-04-11T11:01:21"
    assert (m.lat, m.lon) == (24.68027804, 120.9517016)  # XMP decimals
    assert (m.abs_alt, m.rel_alt) == (186.57, 99.96)
    assert (m.yaw, m.pitch, m.roll) == (92.9, -60.0, 0.0)
    assert (m.flight_yaw, m.flight_pitch, m.flight_roll) == (92.8, 0.0, 2.3)
    assert (m.focal_mm, m.focal35_mm) == (8.8, 24.0)
    assert (m.width, m.height, m.frame_width, m.frame_height) == (5472, 3648, 640, 480)
    assert (m.make, m.model) == ("DJI", "FC6310R")
    assert m.calibrated_focal_px == 3666.666504
    assert (m.calibrated_cx, m.calibrated_cy) == (2736.0, 1824.0)
    assert m.dewarp == pytest.approx(DEWARP, abs=1e-12)
    assert m.dewarp_date == "2018-09-07"
    assert (m.rtk_flag, m.rtk_std_lat, m.rtk_std_lon, m.rtk_std_hgt) == (50, 0.00935, 0.0097,
                                                                          0.02382)
    assert m.utm_epsg == 32651
    assert m.utm_x == pytest.approx(292746.1896, abs=1e-3)
    assert m.warnings == ()
    assert m.ground_z == pytest.approx(186.57 - 99.96)


def test_exif_gps_is_used_when_xmp_has_none(tmp_path):
    m = photo(tmp_path, xmp_gps=False)
    # EXIF seconds with 1e-4" resolution: 3 mm.
    assert m.lat == pytest.approx(24.68027804, abs=3e-8)
    assert m.lon == pytest.approx(120.9517016, abs=3e-8)
    assert m.warnings == ()


def test_xmp_gps_is_used_when_exif_has_none(tmp_path):
    m = photo(tmp_path, exif_gps=False)
    assert (m.lat, m.lon) == (24.68027804, 120.9517016)
    # Without EXIF GPS the absolute altitude still comes from XMP.
    assert m.abs_alt == 186.57


def test_old_firmware_spelling_of_longitude(tmp_path):
    m = photo(tmp_path, exif_gps=False, xmp_lon_name="GpsLongtitude")
    assert m.lon == 120.9517016


def test_southern_and_western_hemispheres(tmp_path):
    m = photo(tmp_path, lat=-33.4489, lon=-70.6693, xmp_gps=False)
    assert m.lat == pytest.approx(-33.4489, abs=1e-7)
    assert m.lon == pytest.approx(-70.6693, abs=1e-7)
    assert m.utm_epsg == 32719


def test_disagreeing_positions_prefer_exif_and_warn(tmp_path):
    spec = PhotoSpec()
    path = write_photo(tmp_path / "a.jpg", spec)
    # Rewrite only the XMP latitude, as a geotagger that edits one block would.
    data = open(path, "rb").read().replace(b"24.680278040", b"24.690278040")
    open(path, "wb").write(data)
    m = read_photo(path)
    assert m.lat == pytest.approx(24.68027804, abs=3e-8)
    assert any("disagree" in w for w in m.warnings)


def test_xmp_elements_form(tmp_path):
    m = photo(tmp_path, xmp_as_elements=True)
    assert (m.yaw, m.pitch, m.roll, m.rel_alt) == (92.9, -60.0, 0.0, 99.96)


def test_missing_gimbal_angles_are_none_with_warnings(tmp_path):
    # DJI Mini photos carry no gimbal angles.
    m = photo(tmp_path, yaw=None, pitch=None, roll=None)
    assert (m.yaw, m.pitch, m.roll) == (None, None, None)
    assert {"missing gimbal yaw", "missing gimbal pitch", "missing gimbal roll"} <= set(m.warnings)
    assert m.flight_yaw == 92.8


def test_missing_gps_and_altitude(tmp_path):
    m = photo(tmp_path, lat=None, lon=None, abs_alt=None, rel_alt=None)
    assert (m.lat, m.lon, m.utm_x, m.utm_epsg, m.abs_alt, m.ground_z) == (None,) * 6
    assert "missing GPS position" in m.warnings
    assert "missing relative altitude" in m.warnings


@pytest.mark.parametrize("text", ["nan", "inf", "-inf", "1e400", "abc", ""])
def test_non_numeric_angles_are_rejected(tmp_path, text):
    m = photo(tmp_path, extra_xmp={"GimbalYawDegree": text})
    assert m.yaw is None
    assert any("GimbalYawDegree" in w or "gimbal yaw" in w for w in m.warnings)


def test_latitude_outside_range_is_rejected(tmp_path):
    m = photo(tmp_path, exif_gps=False, extra_xmp={"GpsLatitude": "95.0"})
    assert (m.lat, m.lon) == (None, None)
    assert any("outside ±90" in w for w in m.warnings)


def test_size_falls_back_to_frame_header(tmp_path):
    path = tmp_path / "noexif.jpg"
    path.write_bytes(jpeg(320, 200))
    m = read_photo(str(path))
    assert (m.width, m.height) == (320, 200)
    assert "no EXIF block" in m.warnings
    assert m.lat is None


def test_malformed_dewarp_is_ignored_with_a_warning(tmp_path):
    m = photo(tmp_path, extra_xmp={"DewarpData": "2018-09-07;1,2,3"})
    assert m.dewarp is None
    assert any("DewarpData" in w for w in m.warnings)


def test_focal_plane_resolution_units(tmp_path):
    # 3.45 µm pixels written as pixels per centimetre (unit 3).
    m = photo(tmp_path, focal_plane_res=(10000 / 3.45 * 1.0, 3))
    assert m.focal_plane_px_per_mm == pytest.approx(1000 / 3.45 / 1.0, rel=1e-4)


def test_unreadable_file_raises_photo_error_naming_it(tmp_path):
    path = tmp_path / "clip.JPG"
    path.write_bytes(b"\x00\x00\x00\x18ftypqt  ")
    with pytest.raises(PhotoError) as err:
        read_photo(str(path))
    assert str(err.value).startswith("clip.JPG: not a JPEG")


def test_missing_file_raises_photo_error(tmp_path):
    with pytest.raises(PhotoError, match="cannot read"):
        read_photo(str(tmp_path / "gone.jpg"))


def test_no_field_is_nan(tmp_path):
    m = photo(tmp_path, extra_xmp={"AbsoluteAltitude": "nan", "RelativeAltitude": "inf"})
    for value in vars(m).values():
        if isinstance(value, float):
            assert math.isfinite(value)


def test_flight_speeds_are_read_and_implausible_ones_refused(tmp_path):
    good = read_photo(write_photo(tmp_path / "a.jpg", PhotoSpec(speed_ned=(-6.8, -0.3, 0.1))))
    assert good.speed_ned == (-6.8, -0.3, 0.1)
    wild = read_photo(write_photo(tmp_path / "b.jpg", PhotoSpec(speed_ned=(900.0, 0.0, 0.0))))
    assert wild.speed_ned is None
    assert any("implausible" in w for w in wild.warnings)
    none = read_photo(write_photo(tmp_path / "c.jpg", PhotoSpec()))
    assert none.speed_ned is None
