"""Photo metadata: one JPEG in, one typed record out.

The record holds what a drone photo says about where the camera was and how
it looked, read from the EXIF block (checked by ``core.exif``, decoded by
exifread, ``details=False``), the DJI XMP packet of the header (with its
ExtendedXMP, and a later XMP segment where the first is cut short) and, for
photos without XMP angles, DJI's EXIF maker note; pixels are never decoded.
Units and conventions of the fields:

- ``lat``/``lon`` WGS 84 degrees; ``abs_alt`` metres as the drone wrote it
  (DJI: ellipsoidal for RTK fixes, barometric/GPS "above sea level" otherwise);
  ``rel_alt`` metres above the take-off point; ``exif_alt`` the EXIF GPS
  altitude as written (negative below sea level), also when it is not used.
- Angles in degrees as DJI defines them: gimbal ``yaw`` clockwise from true
  north, ``pitch`` up positive (-90 = nadir), ``roll`` about the optical axis;
  ``flight_*`` the aircraft body's.
- ``width``/``height``: the image size the metadata describes (EXIF, else the
  frame header); ``frame_width``/``frame_height``: the pixels in the file.
  A frame of the same shape is a resized copy (the intrinsics are scaled to
  it); an EXIF size of another shape is corrupt (the frame is used, with a
  warning); a frame whose axes are swapped against the metadata is a rotated
  copy, refused (which way it was turned cannot be known).
- ``orientation``: EXIF Orientation (1 = as stored; any other value adds a
  warning: pixel coordinates always refer to the stored frame).
- ``dewarp``: DJI ``DewarpData`` ``(fx, fy, cx, cy, k1, k2, p1, p2, k3)``, focal
  and centre in pixels, cx/cy as offsets from the image centre.
- ``calibrated_cx``/``calibrated_cy``: DJI ``CalibratedOpticalCenterX/Y``,
  pixels from the top-left corner.

A missing or unusable field is ``None`` and adds a line to ``warnings``;
every float of the record is finite or ``None``.  A file that is not a
readable JPEG raises ``PhotoError``, and so does a photo whose metadata
contradicts itself beyond repair (a rotated copy, an angle no drone can
report); nothing else is raised.
"""

import math
import os
import re
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Tuple

# PhotoError (core.errors) is also imported from here by read_photo's callers.
from ..errors import QT_TRANSLATE_NOOP, DirectGeoError, PhotoError
from ..geometry import geodesy
from .exif import DJI_LAYOUT_IFD, DJI_LAYOUT_RECORDS, ExifContents, read_exif
from .jpeg import JpegError, JpegHeader, read_header
from .xmp import XmpError, join_extended, parse_xmp


@dataclass(frozen=True)
class PhotoMetadata:
    """Metadata of one photo; see the module docstring for units and frames."""

    photo: str
    path: str
    time: Optional[str] = None
    lat: Optional[float] = None
    lon: Optional[float] = None
    abs_alt: Optional[float] = None
    rel_alt: Optional[float] = None
    yaw: Optional[float] = None
    pitch: Optional[float] = None
    roll: Optional[float] = None
    flight_yaw: Optional[float] = None
    flight_pitch: Optional[float] = None
    flight_roll: Optional[float] = None
    # DJI's FlightXSpeed, FlightYSpeed, FlightZSpeed: m/s north, east, down.
    speed_ned: Optional[Tuple[float, float, float]] = None
    focal_mm: Optional[float] = None
    focal35_mm: Optional[float] = None
    focal_plane_px_per_mm: Optional[float] = None
    width: Optional[int] = None
    height: Optional[int] = None
    frame_width: Optional[int] = None
    frame_height: Optional[int] = None
    make: Optional[str] = None
    model: Optional[str] = None
    calibrated_focal_px: Optional[float] = None
    calibrated_cx: Optional[float] = None
    calibrated_cy: Optional[float] = None
    dewarp: Optional[Tuple[float, ...]] = None
    dewarp_date: Optional[str] = None
    rtk_flag: Optional[int] = None
    rtk_std_lat: Optional[float] = None
    rtk_std_lon: Optional[float] = None
    rtk_std_hgt: Optional[float] = None
    utm_x: Optional[float] = None
    utm_y: Optional[float] = None
    utm_epsg: Optional[int] = None
    warnings: Tuple[str, ...] = field(default_factory=tuple)
    orientation: Optional[int] = None
    exif_alt: Optional[float] = None

    @property
    def ground_z(self) -> Optional[float]:
        """Height of the metadata ground plane: take-off height, abs − rel
        (None when either is missing or the difference overflows)."""
        if self.abs_alt is None or self.rel_alt is None:
            return None
        z = self.abs_alt - self.rel_alt
        return z if math.isfinite(z) else None

    @property
    def missing_altitudes(self) -> Tuple[str, ...]:
        """The altitudes the metadata ground plane (``ground_z``) lacks, by
        field name: ``()``, ``("rel_alt",)``, ``("abs_alt",)`` or both; for
        a message that says exactly what is missing.  When ``abs_alt`` is
        missing while ``exif_alt`` is not, the EXIF altitude was read and
        refused (see the warnings)."""
        return tuple(name for name in ("abs_alt", "rel_alt") if getattr(self, name) is None)


# EXIF and XMP GPS positions are the same fix written twice; EXIF rationals
# round it (DJI: 1e-4 arc seconds, the P1 only 5e-3").  Closer than this they
# agree and the XMP decimals, which keep more digits, are used.
GPS_AGREEMENT_DEG = 1e-5

# A ground speed above this (m/s) is a corrupt field, not a drone.
MAX_SPEED_MPS = 100.0

# Angles (degrees) beyond these bounds are no reading but a corrupt field,
# and refuse the photo.  DJI gimbals report pitch from about -120° to +30°
# (Zenmuse H20: -120…+30, Phantom 4: -90…+30, an upward gimbal up to +90),
# yet firmware and tools write attitudes in two conventions: yaw ±180° or
# 0…360°, pitch and roll ±180°.  So the bounds are the widest any
# convention reaches: an angle beyond them is not a direction in any of them.
MAX_YAW_DEG = 360.0
MAX_PITCH_DEG = 180.0
MAX_ROLL_DEG = 180.0

# The XMP packets read at most (a DJI photo has one).
MAX_XMP_PACKETS = 8
# DJI's 16:9 photos (aspect 1.778): their focal, when estimated from the
# 35 mm equivalent, is taken on the full sensor width (core.geometry.camera).
_WIDE_ASPECT = 16.0 / 9.0

_ORIENTATIONS = {2: "mirrored left to right", 3: "turned 180°", 4: "mirrored top to bottom",
                 5: "mirrored and turned 90°", 6: "turned 90° clockwise",
                 7: "mirrored and turned 90°", 8: "turned 90° counter-clockwise"}

# Image sides at or above this (pixels) are a corrupt size field.
MAX_IMAGE_SIDE_PX = 1_000_000
_INT32_MIN, _INT32_MAX = -2 ** 31, 2 ** 31 - 1

_EXIF_TIME = re.compile(r"^\s*(\d{4})[:-](\d\d)[:-](\d\d)[ T](\d\d):(\d\d):(\d\d)")
_FOCAL_PLANE_UNIT_MM = {2: 25.4, 3: 10.0, 4: 1.0, 5: 1e-3}


def read_photo(path: str) -> PhotoMetadata:
    """Read the metadata of the photo at ``path`` (header only).

    Raises ``PhotoError`` when the file cannot be opened or is not a JPEG with
    image data; every other defect becomes a warning on the record.
    """
    try:
        header = read_header(path)
    except JpegError as err:
        raise PhotoError(path, err) from None
    except OSError as err:
        reason = DirectGeoError(QT_TRANSLATE_NOOP("core", "cannot read the file ({0})"),
                                err.strerror or err)
        raise PhotoError(path, reason) from None

    warnings: List[str] = []
    if header.exif is None:
        warnings.append("no EXIF block")
        contents = ExifContents({})
    else:
        contents = read_exif(header.exif, warnings)
    exif = contents.tags
    xmp = _read_xmp(header, warnings)
    if not header.complete:
        warnings.append("the file ends inside its image data (an interrupted copy?)")

    rec = _Fields(exif, xmp, warnings)
    lat, lon = rec.position()
    exif_alt = rec.exif_altitude()
    abs_alt = rec.xmp_float("AbsoluteAltitude")
    if abs_alt is None and exif_alt is not None:
        if exif_alt < 0.0:
            # A camera "below sea level" without an XMP altitude is a corrupt
            # field, not a height: the Phantom 3 of ../shared/data writes
            # 5.777 m below sea level on the Florida coast, where the ground is
            # above it.  (Flights below sea level, by the Dead Sea, are rare,
            # and DJI writes XMP there.)
            warnings.append("EXIF GPS altitude %.3f m below sea level is not a camera height; "
                            "give the camera's height another way (its flying height above "
                            "the ground, or the take-off height)" % -exif_alt)
        else:
            abs_alt = exif_alt
    width, height = _image_size(rec, header, path)
    dewarp, dewarp_date = rec.dewarp()
    utm_x = utm_y = epsg = None
    if lat is not None:
        epsg = geodesy.utm_epsg(lon, lat)
        utm_x, utm_y = geodesy.lonlat_to_utm(lon, lat, epsg)
        if not (math.isfinite(utm_x) and math.isfinite(utm_y)):  # PROJ's answer to failure
            warnings.append("no UTM position for latitude %r, longitude %r" % (lat, lon))
            utm_x = utm_y = epsg = None
    gimbal, flight, speed = _attitude(rec, contents)

    values = dict(
        time=rec.time(),
        lat=lat, lon=lon, abs_alt=abs_alt, rel_alt=rec.xmp_float("RelativeAltitude"),
        yaw=gimbal[0], pitch=gimbal[1], roll=gimbal[2],
        flight_yaw=flight[0], flight_pitch=flight[1], flight_roll=flight[2],
        speed_ned=speed,
        focal_mm=rec.exif_float("EXIF FocalLength", positive=True),
        focal35_mm=rec.exif_float("EXIF FocalLengthIn35mmFilm", positive=True),
        focal_plane_px_per_mm=rec.focal_plane_resolution(),
        width=width, height=height,
        frame_width=header.width, frame_height=header.height,
        make=rec.exif_text("Image Make") or xmp.get("tiff:Make") or None,
        model=rec.exif_text("Image Model") or xmp.get("tiff:Model") or None,
        calibrated_focal_px=rec.xmp_float("CalibratedFocalLength", positive=True),
        calibrated_cx=rec.xmp_float("CalibratedOpticalCenterX"),
        calibrated_cy=rec.xmp_float("CalibratedOpticalCenterY"),
        dewarp=dewarp, dewarp_date=dewarp_date,
        rtk_flag=rec.xmp_int("RtkFlag"),
        rtk_std_lat=rec.xmp_float("RtkStdLat"),
        rtk_std_lon=rec.xmp_float("RtkStdLon"),
        rtk_std_hgt=rec.xmp_float("RtkStdHgt"),
        utm_x=utm_x, utm_y=utm_y, utm_epsg=epsg,
        orientation=rec.orientation(), exif_alt=exif_alt,
    )
    _check_angles(path, values)
    _warn_missing(values, warnings)
    _warn_focal35_estimate(values, warnings)
    return PhotoMetadata(photo=os.path.basename(path), path=os.path.abspath(path),
                         warnings=tuple(warnings), **values)


def _read_xmp(header: JpegHeader, warnings: List[str]) -> Dict[str, str]:
    """The properties of the XMP packets (the first that holds a property
    wins) and of the ExtendedXMP the main packet names; a packet that cannot
    be read is skipped with a warning, so a whole later packet stands in for
    one cut short."""
    packets = header.xmp_packets or ((header.xmp,) if header.xmp is not None else ())
    if len(packets) > MAX_XMP_PACKETS:
        warnings.append("%d XMP packets; only the first %d are read"
                        % (len(packets), MAX_XMP_PACKETS))
        packets = packets[:MAX_XMP_PACKETS]
    xmp: Dict[str, str] = {}
    for i, packet in enumerate(packets):
        try:
            props = parse_xmp(packet, warnings)
        except XmpError as err:
            if len(packets) == 1:
                warnings.append("XMP ignored: %s" % err)
            else:
                warnings.append("XMP packet %d of %d ignored: %s" % (i + 1, len(packets), err))
            continue
        for key, value in props.items():
            xmp.setdefault(key, value)
    if header.extended_xmp:
        extended = join_extended(header.extended_xmp, xmp.get("xmpNote:HasExtendedXMP"),
                                 warnings)
        if extended is not None:
            try:
                props = parse_xmp(extended, warnings)
            except XmpError as err:
                warnings.append("ExtendedXMP ignored: %s" % err)
                props = {}
            for key, value in props.items():
                xmp.setdefault(key, value)
    return xmp


def _same_shape(width: int, height: int, ref_width: int, ref_height: int) -> bool:
    """Whether ``width`` × ``height`` is ``ref_width`` × ``ref_height``
    resized: rounding each side to whole pixels moves the cross product
    ``width·ref_height − height·ref_width`` by at most ``ref_width + ref_height``."""
    return abs(width * ref_height - height * ref_width) <= ref_width + ref_height


def _image_size(rec, header: JpegHeader, path: str) -> Tuple[Optional[int], Optional[int]]:
    """The size the metadata describes, reconciled with the frame (see the
    module docstring); raises ``PhotoError`` for a rotated copy."""
    exif_size = None
    for keys in (("EXIF ExifImageWidth", "EXIF ExifImageLength"),
                 ("Image ImageWidth", "Image ImageLength")):
        size = tuple(rec.exif_int(key) for key in keys)
        if None not in size:
            exif_size = size
            break
    frame = (header.width, header.height) if header.width and header.height else None
    if exif_size is None or frame is None:
        return exif_size or frame or (None, None)
    (ew, eh), (fw, fh) = exif_size, frame
    if exif_size == frame or _same_shape(fw, fh, ew, eh):
        return exif_size
    if _same_shape(fh, fw, ew, eh):
        raise PhotoError(path, DirectGeoError(QT_TRANSLATE_NOOP(
            "core", "the frame is {0} × {1} pixels but the metadata describes {2} × {3}: a "
                    "rotated copy (which way it was turned cannot be known); use the original "
                    "photo"), fw, fh, ew, eh))
    rec.warnings.append("EXIF image size %d × %d does not fit the frame of %d × %d pixels; "
                        "using the frame" % (ew, eh, fw, fh))
    return frame


# The maker note tags each trio of values comes from, by layout (for warnings).
_MAKER_NOTE_NAMES = {
    DJI_LAYOUT_IFD: {"gimbal": "CameraYaw/Pitch/Roll", "flight": "Yaw/Pitch/Roll",
                     "speed": "SpeedX/Y/Z"},
    DJI_LAYOUT_RECORDS: {"gimbal": "GimbalDegree", "flight": "FlightDegree"},
}


def _attitude(rec, contents: ExifContents):
    """(gimbal, flight, speed): the gimbal's and the aircraft's (yaw, pitch,
    roll) and the flight speed, from XMP; where XMP has none of a trio, from
    DJI's maker note, with a warning naming it."""
    gimbal = tuple(rec.xmp_float(name) for name in (
        "GimbalYawDegree", "GimbalPitchDegree", "GimbalRollDegree"))
    flight = tuple(rec.xmp_float(name) for name in (
        "FlightYawDegree", "FlightPitchDegree", "FlightRollDegree"))
    speed = _speed_ned(rec)
    no_xmp_speed = not any(rec.xmp_text("Flight%sSpeed" % axis) for axis in "XYZ")
    used = []
    dji = None
    if all(v is None for v in gimbal) or all(v is None for v in flight) or no_xmp_speed:
        dji = contents.dji(rec.warnings)
    if dji is not None:
        if all(v is None for v in gimbal) and dji.gimbal is not None:
            gimbal = dji.gimbal
            used.append(("gimbal angles", "gimbal"))
        if all(v is None for v in flight) and dji.flight is not None:
            flight = dji.flight
            used.append(("flight angles", "flight"))
        if no_xmp_speed and dji.speed is not None:
            speed = _plausible_speed(dji.speed, "DJI maker note", rec.warnings)
            if speed is not None:
                used.append(("flight speed", "speed"))
    if used:
        whats = [what for what, _ in used]
        rec.warnings.append("%s read from DJI's EXIF %s (%s): the XMP has none" % (
            " and ".join([", ".join(whats[:-1]), whats[-1]] if len(whats) > 1 else whats),
            dji.layout,
            ", ".join(_MAKER_NOTE_NAMES[dji.layout][key] for _, key in used)))
    return gimbal, flight, speed


_ANGLE_BOUNDS = (("yaw", MAX_YAW_DEG), ("pitch", MAX_PITCH_DEG), ("roll", MAX_ROLL_DEG),
                 ("flight_yaw", MAX_YAW_DEG), ("flight_pitch", MAX_PITCH_DEG),
                 ("flight_roll", MAX_ROLL_DEG))


def _check_angles(path: str, values: dict) -> None:
    """Raise ``PhotoError`` naming the first angle beyond its bound."""
    for name, bound in _ANGLE_BOUNDS:
        value = values[name]
        if value is not None and abs(value) > bound:
            raise PhotoError(path, DirectGeoError(QT_TRANSLATE_NOOP(
                "core", "{0} {1:g}° is outside what a drone can report (±{2:g}°): a corrupt "
                        "field"), _angle_label(name), value, bound))


def _angle_label(name: str) -> DirectGeoError:
    """The user's name of an angle field, translated with the message."""
    labels = {"yaw": QT_TRANSLATE_NOOP("core", "gimbal yaw"),
              "pitch": QT_TRANSLATE_NOOP("core", "gimbal pitch"),
              "roll": QT_TRANSLATE_NOOP("core", "gimbal roll"),
              "flight_yaw": QT_TRANSLATE_NOOP("core", "flight yaw"),
              "flight_pitch": QT_TRANSLATE_NOOP("core", "flight pitch"),
              "flight_roll": QT_TRANSLATE_NOOP("core", "flight roll")}
    template = labels[name]
    return DirectGeoError(template)


def _speed_ned(rec) -> Optional[Tuple[float, float, float]]:
    """DJI's FlightXSpeed, FlightYSpeed, FlightZSpeed (m/s, north, east,
    down), when all three are there and plausible."""
    speed = tuple(rec.xmp_float("Flight%sSpeed" % axis) for axis in "XYZ")
    if any(v is None for v in speed):
        return None
    return _plausible_speed(speed, "XMP", rec.warnings)


def _plausible_speed(speed, source: str, warnings: list) -> Optional[Tuple[float, float, float]]:
    if math.hypot(*speed) > MAX_SPEED_MPS:
        warnings.append("%s flight speed %.0f m/s is implausible; ignored"
                        % (source, math.hypot(*speed)))
        return None
    return tuple(speed)


def _finite(value: float) -> Optional[float]:
    return value if math.isfinite(value) else None


def _xmp_number(text: str) -> Optional[float]:
    """A number written in XMP as a finite float, else None: ASCII digits
    only.  Python's float() also takes underscores ("1_0") and the digits of
    every script (Arabic-Indic, full-width), none of which a drone writes
    and all of which would pass a corrupt or crafted value as a number; its
    "nan" and "inf" are not finite."""
    if not text.isascii() or "_" in text:
        return None
    try:
        return _finite(float(text))
    except ValueError:
        return None


def _ratio(value) -> Optional[float]:
    """An exifread value (Ratio or int) as a finite float, else None."""
    try:
        return _finite(float(value))
    except (ZeroDivisionError, TypeError, ValueError, OverflowError):
        return None


class _Fields:
    """Typed access to the raw tags, recording a warning for each defect."""

    def __init__(self, exif: dict, xmp: Dict[str, str], warnings: list):
        self.exif = exif
        self.xmp = xmp
        self.warnings = warnings

    # -- XMP -----------------------------------------------------------------
    def xmp_text(self, name: str) -> Optional[str]:
        return self.xmp.get("drone-dji:" + name)

    def xmp_float(self, name: str, positive: bool = False) -> Optional[float]:
        text = self.xmp_text(name)
        if text is None:
            return None
        value = _xmp_number(text)
        if value is None or (positive and value <= 0.0):
            self.warnings.append("XMP %s is not a usable number: %r" % (name, text[:40]))
            return None
        return value

    def xmp_int(self, name: str) -> Optional[int]:
        """An integer property; beyond a 32-bit field it is unusable."""
        value = self.xmp_float(name)
        if value is None:
            return None
        if not _INT32_MIN <= value <= _INT32_MAX:
            self.warnings.append("XMP %s is out of range: %r" % (name, value))
            return None
        return int(value)

    # -- EXIF ----------------------------------------------------------------
    def exif_values(self, key: str):
        tag = self.exif.get(key)
        return None if tag is None else tag.values

    def exif_text(self, key: str) -> Optional[str]:
        values = self.exif_values(key)
        if isinstance(values, str):
            return values.strip().strip("\x00") or None
        return None

    def exif_float(self, key: str, positive: bool = False) -> Optional[float]:
        values = self.exif_values(key)
        if not values or isinstance(values, (str, bytes)):
            return None
        value = _ratio(values[0])
        if value is None or (positive and value <= 0.0):
            self.warnings.append("EXIF %s is not a usable number" % key.split()[-1])
            return None
        return value

    def exif_int(self, key: str) -> Optional[int]:
        """A positive size in pixels (below a million)."""
        value = self.exif_float(key, positive=True)
        if value is None:
            return None
        if value >= MAX_IMAGE_SIDE_PX:
            self.warnings.append("EXIF %s is out of range: %r" % (key.split()[-1], value))
            return None
        return int(value)

    def exif_degrees(self, key: str, ref_key: str, refs: str, limit: float) -> Optional[float]:
        """A GPS coordinate from its degree/minute/second rationals and its
        reference (``refs``: the positive and negative letters, "NS" or
        "EW"); None with a warning when any part is unusable: a coordinate
        beyond ``limit``, minutes or seconds beyond 60, or no reference (the
        hemisphere would be a guess)."""
        values = self.exif_values(key)
        if values is None:
            return None
        label = key.split()[-1]
        if isinstance(values, (str, bytes)) or len(values) != 3:
            self.warnings.append("EXIF %s is malformed" % label)
            return None
        parts = [_ratio(v) for v in values]
        if any(p is None for p in parts):
            self.warnings.append("EXIF %s has an unusable rational" % label)
            return None
        deg = parts[0] + parts[1] / 60.0 + parts[2] / 3600.0
        if not deg <= limit:
            self.warnings.append("EXIF %s %.6g° is outside ±%g°" % (label, deg, limit))
            return None
        if not (parts[1] <= 60.0 and parts[2] <= 60.0):
            self.warnings.append("EXIF %s is not degrees, minutes and seconds: %r"
                                 % (label, [round(p, 6) for p in parts]))
            return None
        ref = (self.exif_text(ref_key) or "").upper()[:1]
        if not ref or ref not in refs:
            self.warnings.append("EXIF %s is %s: the hemisphere is unknown"
                                 % (ref_key.split()[-1], "missing" if not ref else repr(ref)))
            return None
        return -deg if ref == refs[1] else deg

    def orientation(self) -> Optional[int]:
        """EXIF Orientation (1–8); a value other than 1 adds a warning."""
        values = self.exif_values("Image Orientation")
        if not values or isinstance(values, (str, bytes)):
            return None
        value = values[0]
        if value == 1:
            return 1
        if value not in _ORIENTATIONS:
            self.warnings.append("EXIF Orientation %r is not a valid value; ignored" % value)
            return None
        self.warnings.append("EXIF Orientation is %d: viewers show this photo %s; its pixel "
                             "positions are those of the stored frame" % (value,
                                                                          _ORIENTATIONS[value]))
        return value

    def exif_altitude(self) -> Optional[float]:
        alt = self.exif_float("GPS GPSAltitude")
        if alt is None:
            return None
        ref = self.exif_values("GPS GPSAltitudeRef")
        below = bool(ref) and not isinstance(ref, str) and ref[0] == 1
        return -alt if below else alt

    def focal_plane_resolution(self) -> Optional[float]:
        """Pixels per millimetre on the sensor (EXIF FocalPlaneXResolution)."""
        res = self.exif_float("EXIF FocalPlaneXResolution", positive=True)
        if res is None:
            return None
        unit = self.exif_values("EXIF FocalPlaneResolutionUnit")
        unit = unit[0] if unit and not isinstance(unit, str) else 2  # EXIF default: inch
        mm = _FOCAL_PLANE_UNIT_MM.get(unit)
        return res / mm if mm else None

    # -- combined ------------------------------------------------------------
    def position(self):
        """(lat, lon): XMP decimals when they agree with EXIF, EXIF when they
        disagree (a geotagging tool rewrote it), and XMP when EXIF's is
        unusable (a dropped or corrupt value, a missing reference), as
        exiftool would flag it."""
        e_lat = self.exif_degrees("GPS GPSLatitude", "GPS GPSLatitudeRef", "NS", 90.0)
        e_lon = self.exif_degrees("GPS GPSLongitude", "GPS GPSLongitudeRef", "EW", 180.0)
        x_lat = self.xmp_float("GpsLatitude")
        if x_lat is None:
            x_lat = self.xmp_float("GPSLatitude")
        x_lon = None
        for name in ("GpsLongitude", "GpsLongtitude", "GPSLongitude"):  # old firmware misspells it
            x_lon = self.xmp_float(name)
            if x_lon is not None:
                break
        if x_lat is not None and not -90.0 <= x_lat <= 90.0:
            self.warnings.append("latitude %r is outside ±90°" % x_lat)
            x_lat = None
        if x_lon is not None and not -180.0 <= x_lon <= 180.0:
            self.warnings.append("longitude %r is outside ±180°" % x_lon)
            x_lon = None
        xmp_ok = x_lat is not None and x_lon is not None
        if e_lat is None or e_lon is None:
            exif_gps = any(key.startswith("GPS GPSL") for key in self.exif)
            if xmp_ok and exif_gps:
                self.warnings.append("EXIF GPS position is unusable; using the XMP position")
            return (x_lat, x_lon) if xmp_ok else (None, None)
        if xmp_ok and (abs(x_lat - e_lat) > GPS_AGREEMENT_DEG
                       or abs(x_lon - e_lon) > GPS_AGREEMENT_DEG):
            # A geotagging tool (PPK, exiftool -geotag) rewrites EXIF, rarely XMP.
            self.warnings.append(
                "EXIF and XMP positions disagree (%.7f, %.7f vs %.7f, %.7f); using EXIF"
                % (e_lat, e_lon, x_lat, x_lon))
            return e_lat, e_lon
        return (x_lat, x_lon) if xmp_ok else (e_lat, e_lon)

    def time(self) -> Optional[str]:
        """Capture time as ISO 8601 local time (EXIF has no time zone)."""
        for key in ("EXIF DateTimeOriginal", "Image DateTime"):
            text = self.exif_text(key)
            if text:
                match = _EXIF_TIME.match(text)
                if match:
                    iso = "%s-%s-%sT%s:%s:%s" % match.groups()
                    sub = self.exif_text("EXIF SubSecTimeOriginal")
                    if key == "EXIF DateTimeOriginal" and sub and sub.isdigit():
                        iso += "." + sub
                    return iso
                self.warnings.append("EXIF %s is not a date: %r" % (key.split()[-1], text[:40]))
        text = self.xmp.get("xmp:CreateDate")
        match = _EXIF_TIME.match(text or "")
        if match:
            return "%s-%s-%sT%s:%s:%s" % match.groups()
        return None

    def dewarp(self):
        """DJI DewarpData ``date;fx,fy,cx,cy,k1,k2,p1,p2,k3`` as (floats, date)."""
        text = self.xmp_text("DewarpData")
        if not text:
            return None, None
        date, _, numbers = text.strip().rpartition(";")
        parts = numbers.split(",", 9)
        values = tuple(_xmp_number(v.strip()) for v in parts) if len(parts) == 9 else ()
        if len(values) != 9 or any(v is None for v in values) \
                or values[0] <= 0 or values[1] <= 0:
            self.warnings.append("XMP DewarpData is malformed: %r" % text[:60])
            return None, None
        return values, date.strip() or None


_REQUIRED = (
    ("lat", "GPS position"), ("abs_alt", "absolute altitude"),
    ("rel_alt", "relative altitude"), ("yaw", "gimbal yaw"), ("pitch", "gimbal pitch"),
    ("roll", "gimbal roll"), ("width", "image size"),
)


def _warn_missing(values: dict, warnings: list) -> None:
    """One warning per missing field that the geometry needs."""
    for name, label in _REQUIRED:
        if values[name] is None:
            warnings.append("missing %s" % label)
    if all(values[name] is None for name in ("focal_mm", "focal35_mm", "calibrated_focal_px",
                                              "dewarp")):
        warnings.append("missing focal length")


def _warn_focal35_estimate(values: dict, warnings: list) -> None:
    """Say so when the focal of a 16:9 photo will be estimated from the 35 mm
    equivalent (core.geometry.camera takes it on the sensor's full width,
    the 16:9 frame being a crop of it)."""
    width, height = values["width"], values["height"]
    if values["focal35_mm"] is None or not width or not height or values["dewarp"] is not None \
            or values["calibrated_focal_px"] is not None \
            or (values["focal_mm"] is not None and values["focal_plane_px_per_mm"] is not None):
        return
    if abs(width / height - _WIDE_ASPECT) < 0.01:
        warnings.append("focal length estimated from the 35 mm equivalent (%g mm) on the full "
                        "sensor this 16:9 photo is cropped from: an estimate; calibrate the "
                        "camera for accurate mapping" % values["focal35_mm"])
