"""core.metadata.read_photo on JPEGs written byte by byte (photofactory)."""

import math
import struct

import pytest
from photofactory import (
    DJI_CAMERA_PITCH,
    DJI_NOTE_SAMPLE,
    RATIONAL,
    PhotoSpec,
    app1,
    dji_maker_note_ifd,
    dji_maker_note_records,
    exif_ifds,
    extended_xmp_guid,
    extended_xmp_segments,
    ifd_offset,
    jpeg,
    patched,
    photo_bytes,
    tiff_block,
    write_photo,
    xmp_packet,
)

from directgeo.core.geometry import camera
from directgeo.core.io.metadata import PhotoError, read_photo

DEWARP = (3657.02, 3650.62, -4.03, 23.1, -0.267098, 0.111977, 0.000924881, 0.0000882056,
          -0.0331614)


def photo(tmp_path, name="DJI_0001.JPG", **kw):
    return read_photo(write_photo(tmp_path / name, PhotoSpec(**kw)))


def test_every_field_is_read(tmp_path):
    # A resized copy (an eighth of each side): the metadata's size is kept.
    m = photo(tmp_path, width=684, height=456, exif_width=5472, exif_height=3648,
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
    assert (m.width, m.height, m.frame_width, m.frame_height) == (5472, 3648, 684, 456)
    assert (m.orientation, m.exif_alt) == (1, 186.57)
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
    assert m.missing_altitudes == ()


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


def read_bytes(tmp_path, data, name="DJI_0001.JPG"):
    path = tmp_path / name
    path.write_bytes(data)
    return read_photo(str(path))


# -- image size and orientation ---------------------------------------------
def test_an_exif_size_of_another_shape_than_the_frame_gives_way_to_the_frame(tmp_path):
    # EXIF 1 × 1 on a 5472 × 3648 frame would scale the intrinsics 5472 times.
    m = photo(tmp_path, width=5472, height=3648, exif_width=1, exif_height=1)
    assert (m.width, m.height) == (5472, 3648)
    assert any("EXIF image size 1 × 1 does not fit the frame of 5472 × 3648" in w
               for w in m.warnings)
    intr = camera.intrinsics_from_metadata(m)
    assert (intr.width, intr.height) == (5472, 3648)
    assert intr.fx == pytest.approx(24 * math.hypot(5472, 3648) / 43.2666, rel=1e-4)


@pytest.mark.parametrize("frame", [(3648, 5472), (456, 684)])
def test_a_rotated_copy_is_refused(tmp_path, frame):
    # Axes swapped against the metadata (also in a resized copy): which way
    # the photo was turned cannot be known, so no mapping with wrong axes.
    with pytest.raises(PhotoError, match="rotated copy") as err:
        photo(tmp_path, width=frame[0], height=frame[1], exif_width=5472, exif_height=3648)
    assert "the frame is %d × %d pixels but the metadata describes 5472 × 3648" % frame \
        in err.value.reason


def test_a_resized_copy_rounded_to_whole_pixels_keeps_the_metadata_size(tmp_path):
    m = photo(tmp_path, width=800, height=533, exif_width=5472, exif_height=3648)
    assert (m.width, m.height, m.frame_width, m.frame_height) == (5472, 3648, 800, 533)
    assert m.warnings == ()


def test_orientation_other_than_1_is_named_in_a_warning(tmp_path):
    m = photo(tmp_path, orientation=6)
    assert m.orientation == 6
    assert any("EXIF Orientation is 6" in w and "turned 90° clockwise" in w
               for w in m.warnings)
    assert photo(tmp_path, orientation=1).warnings == ()
    bad = photo(tmp_path, orientation=9)
    assert bad.orientation is None and any("Orientation 9" in w for w in bad.warnings)


# -- angles -----------------------------------------------------------------
@pytest.mark.parametrize("field, value, label", [
    ("pitch", 1000.0, "gimbal pitch 1000°"), ("roll", 1e6, "gimbal roll 1e+06°"),
    ("yaw", -361.0, "gimbal yaw -361°"), ("flight_yaw", 400.0, "flight yaw 400°"),
    ("flight_pitch", 180.5, "flight pitch 180.5°"), ("flight_roll", -200.0, "flight roll -200°"),
])
def test_an_angle_no_drone_can_report_refuses_the_photo(tmp_path, field, value, label):
    with pytest.raises(PhotoError) as err:
        photo(tmp_path, **{field: value})
    assert err.value.reason.startswith(label + " is outside what a drone can report")


def test_angles_within_every_convention_are_read(tmp_path):
    # Yaw in 0…360 (some firmware), an upward gimbal, the H20's -120° pitch.
    m = photo(tmp_path, yaw=359.9, pitch=-120.0, roll=-180.0, flight_yaw=-359.0,
              flight_pitch=90.0)
    assert (m.yaw, m.pitch, m.roll, m.flight_yaw, m.flight_pitch) == (359.9, -120.0, -180.0,
                                                                       -359.0, 90.0)


# -- GPS: corrupt EXIF never beats a valid XMP position ----------------------
def gps_tiff(changes):
    spec = PhotoSpec()
    ifds = exif_ifds(spec)
    ifds["gps"] = [(t, k, changes.get(t, v)) for t, k, v in ifds["gps"]
                   if changes.get(t, v) is not None]
    return tiff_block(ifds)


def test_a_gps_value_offset_into_the_ifd_table_is_dropped_and_xmp_used(tmp_path):
    tiff = tiff_block(exif_ifds(PhotoSpec()))
    tiff = patched(tiff, "gps", 0x0002, value=ifd_offset(tiff, "gps") + 2)
    m = read_bytes(tmp_path, photo_bytes(PhotoSpec(), tiff=tiff))
    assert (m.lat, m.lon) == (24.68027804, 120.9517016)
    assert any("GPSLatitude dropped: suspicious offset" in w for w in m.warnings)
    assert "EXIF GPS position is unusable; using the XMP position" in m.warnings
    assert not any("disagree" in w for w in m.warnings)


@pytest.mark.parametrize("changes, warning", [
    ({0x0002: [(4294967295, 1), (0, 1), (0, 1)]}, "GPSLatitude 4.29497e+09° is outside ±90°"),
    ({0x0004: [(120, 1), (75, 1), (0, 1)]}, "GPSLongitude is not degrees, minutes and seconds"),
    ({0x0001: None}, "GPSLatitudeRef is missing: the hemisphere is unknown"),
    ({0x0003: "X"}, "GPSLongitudeRef is 'X'"),
])
def test_corrupt_exif_gps_gives_way_to_a_valid_xmp_position(tmp_path, changes, warning):
    m = read_bytes(tmp_path, photo_bytes(PhotoSpec(), tiff=gps_tiff(changes)))
    assert (m.lat, m.lon) == (24.68027804, 120.9517016)
    assert any(warning in w for w in m.warnings), m.warnings
    assert "EXIF GPS position is unusable; using the XMP position" in m.warnings


def test_exif_gps_without_its_reference_and_no_xmp_gives_no_position(tmp_path):
    # A southern photo read as northern would be mapped 7000 km away.
    spec = PhotoSpec(xmp_gps=False, lat=-33.4, lon=-70.6)
    assert photo(tmp_path, **vars(spec)).lat == pytest.approx(-33.4)
    ifds = exif_ifds(spec)
    ifds["gps"] = [e for e in ifds["gps"] if e[0] != 0x0001]
    m = read_bytes(tmp_path, photo_bytes(spec, tiff=tiff_block(ifds)))
    assert (m.lat, m.lon) == (None, None)
    assert "missing GPS position" in m.warnings


# -- numbers in XMP: ASCII digits only ----------------------------------------
@pytest.mark.parametrize("text", ["\u0663\u0660", "\uff11\uff12", "1_0", "\u0969.5", "0x10",
                                  "+-1", "1e", ".", "-"])
def test_xmp_numbers_are_ascii_digits_only(tmp_path, text):
    m = photo(tmp_path, extra_xmp={"GimbalYawDegree": text, "RelativeAltitude": text})
    assert (m.yaw, m.rel_alt) == (None, None)
    assert any("GimbalYawDegree is not a usable number" in w for w in m.warnings)


def test_dewarp_data_numbers_are_ascii_digits_only(tmp_path):
    m = photo(tmp_path, dewarp=DEWARP)
    text = "2018-09-07;" + ",".join("%.12f" % v for v in DEWARP)
    m = photo(tmp_path, extra_xmp={"DewarpData": text.replace("3657", "\uff13657", 1)})
    assert m.dewarp is None and any("DewarpData" in w for w in m.warnings)
    assert photo(tmp_path, extra_xmp={"DewarpData": text}).dewarp == pytest.approx(DEWARP)


def test_plain_numbers_still_read(tmp_path):
    m = photo(tmp_path, extra_xmp={"GimbalYawDegree": "+092.", "GimbalPitchDegree": "-.5",
                                   "RelativeAltitude": "1.2E2"})
    assert (m.yaw, m.pitch, m.rel_alt) == (92.0, -0.5, 120.0)


# -- XMP as exiftool reads it --------------------------------------------------
def test_dji_namespace_without_its_trailing_slash(tmp_path):
    m = photo(tmp_path, dji_namespace="http://www.dji.com/drone-dji/1.0")
    assert (m.yaw, m.pitch, m.rel_alt) == (92.9, -60.0, 99.96)
    assert m.warnings == ()


def test_a_second_xmp_segment_stands_in_for_a_truncated_first(tmp_path):
    spec = PhotoSpec()
    whole = xmp_packet(spec)
    spec.extra_segments = (app1(b"http://ns.adobe.com/xap/1.0/\x00" + whole),)
    m = read_bytes(tmp_path, photo_bytes(spec, xmp=whole[:len(whole) // 2]))
    assert (m.yaw, m.pitch, m.rel_alt) == (92.9, -60.0, 99.96)
    assert any(w.startswith("XMP packet 1 of 2 ignored: malformed") for w in m.warnings)


def extended_photo(chunk=65000, guid=None, named=True, tamper=None):
    """A photo whose main XMP packet names an ExtendedXMP that holds the
    gimbal angles and the DewarpData (and 100 kB of other text: two pieces)."""
    big = PhotoSpec(abs_alt=None, rel_alt=None, lat=None, lon=None, flight_yaw=None,
                    flight_pitch=None, flight_roll=None, dewarp=DEWARP,
                    extra_xmp={"SelfData": "x" * 100_000})
    extended = xmp_packet(big)
    segments = extended_xmp_segments(extended, chunk, guid)
    if tamper:
        segments = tamper(segments)
    main = PhotoSpec(yaw=None, pitch=None, roll=None, extra_segments=tuple(segments),
                     has_extended_xmp=extended_xmp_guid(extended) if named else None)
    return photo_bytes(main)


def test_extended_xmp_is_read(tmp_path):
    m = read_bytes(tmp_path, extended_photo())
    assert (m.yaw, m.pitch, m.roll) == (92.9, -60.0, 0.0)
    assert m.dewarp == pytest.approx(DEWARP)
    assert (m.rel_alt, m.flight_yaw) == (99.96, 92.8)  # the main packet's
    assert m.warnings == ()


def test_extended_xmp_pieces_in_any_order_and_repeated(tmp_path):
    m = read_bytes(tmp_path, extended_photo(tamper=lambda s: [s[1], s[0], s[1]]))
    assert (m.yaw, m.pitch) == (92.9, -60.0) and m.warnings == ()


def test_extended_xmp_not_named_by_the_main_packet_is_read_with_a_warning(tmp_path):
    m = read_bytes(tmp_path, extended_photo(named=False))
    assert m.yaw == 92.9
    assert any("not named by the main XMP packet" in w for w in m.warnings)


def _lie(at, fmt, value):
    """A tamper: the ExtendedXMP field at ``at`` (in the payload after the
    APP1 header and signature) of the first piece set to ``value``."""
    def tamper(segments):
        first = bytearray(segments[0])
        struct.pack_into(fmt, first, 4 + 35 + at, value)
        return [bytes(first)] + segments[1:]
    return tamper


@pytest.mark.parametrize("tamper, warning", [
    (lambda s: s[:1], "incomplete"),
    (lambda s: s[1:], "do not fit together"),
    (_lie(32, ">I", 0xFFFFFFFF), "impossible length"),
    (_lie(36, ">I", 7), "do not fit together"),
    (_lie(0, "4s", b"zzzz"), "has no GUID"),
    (lambda s: [x.replace(b"http://ns.adobe.com/xmp/extension/\x00" + s[0][39:71],
                          b"http://ns.adobe.com/xmp/extension/\x00" + b"A" * 32) for x in s],
     "the ExtendedXMP the main XMP packet names is missing"),
])
def test_extended_xmp_that_does_not_add_up_is_ignored(tmp_path, tamper, warning):
    m = read_bytes(tmp_path, extended_photo(tamper=tamper))
    assert m.yaw is None and m.rel_alt == 99.96
    assert any(warning in w for w in m.warnings), m.warnings


# -- DJI's maker note, for photos without XMP angles -------------------------
def test_older_maker_note_gives_the_angles_when_there_is_no_xmp(tmp_path):
    # As the Phantom 3 writes it: a little-endian IFD in a big-endian EXIF block.
    spec = PhotoSpec(xmp=False, maker_note=dji_maker_note_ifd())
    m = read_bytes(tmp_path, photo_bytes(spec, tiff=tiff_block(exif_ifds(spec),
                                                               byte_order=">")))
    assert (m.yaw, m.pitch, m.roll) == (-111.3, -89.9, 0.0)
    assert (m.flight_yaw, m.flight_pitch, m.flight_roll) == (-104.6, 3.3, 10.7)
    assert m.speed_ned == (7.8, 0.0, 0.0)
    assert any("gimbal angles, flight angles and flight speed read from DJI's EXIF maker "
               "note IFD" in w for w in m.warnings), m.warnings


def test_newer_maker_note_gives_the_angles_when_the_xmp_has_none(tmp_path):
    m = photo(tmp_path, yaw=None, pitch=None, roll=None, flight_yaw=None, flight_pitch=None,
              flight_roll=None, maker_note=dji_maker_note_records(
                  records=[(b"af_dbg_info", b"bin][ary:data")]))
    assert (m.yaw, m.pitch, m.roll) == (-0.5, -89.9, 0.0)
    assert (m.flight_yaw, m.flight_pitch, m.flight_roll) == (-0.4, 2.8, 1.5)
    assert any("read from DJI's EXIF maker note records (GimbalDegree, FlightDegree)" in w
               for w in m.warnings)
    assert "missing gimbal yaw" not in m.warnings


def test_xmp_angles_come_before_the_maker_note(tmp_path):
    m = photo(tmp_path, maker_note=dji_maker_note_records())
    assert (m.yaw, m.pitch, m.flight_roll) == (92.9, -60.0, 2.3)
    assert m.warnings == ()


def test_maker_note_angles_are_bounded_like_the_xmp(tmp_path):
    with pytest.raises(PhotoError, match="gimbal pitch -899.9° is outside"):
        photo(tmp_path, xmp=False, maker_note=dji_maker_note_records(
            gimbal_tenths=(0, -8999, 0)))
    note = dji_maker_note_ifd({**DJI_NOTE_SAMPLE, DJI_CAMERA_PITCH: 1000.0})
    with pytest.raises(PhotoError, match="gimbal pitch 1000° is outside"):
        photo(tmp_path, xmp=False, maker_note=note)
    largest = struct.unpack("<f", b"\xff\xff\x7f\x7f")[0]  # the largest FLOAT
    note = dji_maker_note_ifd({**DJI_NOTE_SAMPLE, DJI_CAMERA_PITCH: largest})
    with pytest.raises(PhotoError, match=r"gimbal pitch 3.40282e\+38° is outside"):
        photo(tmp_path, xmp=False, maker_note=note)


def test_maker_note_defects_drop_what_they_touch(tmp_path):
    nan = dji_maker_note_ifd({**DJI_NOTE_SAMPLE, DJI_CAMERA_PITCH: math.nan})
    m = photo(tmp_path, xmp=False, maker_note=nan)
    assert (m.yaw, m.pitch, m.roll) == (None, None, None)
    assert m.flight_yaw == -104.6
    assert any("DJI maker note CameraPitch is not a number" in w for w in m.warnings)
    words = dji_maker_note_records(gimbal_tenths=None) + "[GimbalDegree(Y,P,R):\u0663,1,2]".encode()
    m = photo(tmp_path, xmp=False, maker_note=words)
    assert m.yaw is None and m.flight_pitch == 2.8
    assert any("GimbalDegree(Y,P,R) is malformed" in w for w in m.warnings)
    not_dji = photo(tmp_path, xmp=False, make="Parrot", maker_note=dji_maker_note_ifd())
    assert not_dji.yaw is None  # the IFD layout is DJI's only when Make says so


def test_maker_note_outside_the_block_is_dropped(tmp_path):
    spec = PhotoSpec(xmp=False, maker_note=dji_maker_note_ifd())
    tiff = patched(tiff_block(exif_ifds(spec)), "exif", 0x927C, count=0x7FFFFFFF)
    m = read_bytes(tmp_path, photo_bytes(spec, tiff=tiff))
    assert m.yaw is None and any("MakerNote dropped" in w for w in m.warnings)
    tiff = patched(tiff_block(exif_ifds(spec)), "exif", 0x927C, kind=RATIONAL)
    m = read_bytes(tmp_path, photo_bytes(spec, tiff=tiff))
    assert m.yaw is None and any("MakerNote dropped: field type 5" in w for w in m.warnings)


# -- altitudes ----------------------------------------------------------------
def test_an_exif_altitude_below_sea_level_is_not_a_camera_height(tmp_path):
    m = photo(tmp_path, xmp=False, abs_alt=-5.777)
    assert m.abs_alt is None and m.exif_alt == -5.777
    assert any("EXIF GPS altitude 5.777 m below sea level is not a camera height" in w
               for w in m.warnings)
    assert m.missing_altitudes == ("abs_alt", "rel_alt")
    above = photo(tmp_path, xmp=False, abs_alt=120.5)
    assert (above.abs_alt, above.exif_alt) == (120.5, 120.5)
    assert above.missing_altitudes == ("rel_alt",)


def test_missing_altitudes_say_which_one(tmp_path):
    assert photo(tmp_path, rel_alt=None).missing_altitudes == ("rel_alt",)
    assert photo(tmp_path, abs_alt=None).missing_altitudes == ("abs_alt",)
    assert photo(tmp_path, abs_alt=None, rel_alt=None).missing_altitudes == ("abs_alt",
                                                                             "rel_alt")


# -- the focal of a 16:9 photo -------------------------------------------------
def test_a_16_9_photo_says_its_focal_is_a_35mm_estimate(tmp_path):
    m = photo(tmp_path, width=4000, height=2250, model="FC300S", focal_mm=3.61, focal35_mm=20)
    assert any("estimated from the 35 mm equivalent (20 mm)" in w and "16:9" in w
               for w in m.warnings)
    assert photo(tmp_path, width=4000, height=3000, focal_mm=3.61,
                 focal35_mm=20).warnings == ()
    calibrated = photo(tmp_path, width=4000, height=2250, calibrated_focal_px=2300.0)
    assert calibrated.warnings == ()
