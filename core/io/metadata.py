"""Photo metadata: one JPEG in, one typed record out.

The record holds what a drone photo says about where the camera was and how
it looked, read from the EXIF block (checked by ``core.exif``, decoded by
exifread, ``details=False``) and the DJI XMP packet of the header; pixels are
never decoded.  Units and conventions of the fields:

- ``lat``/``lon`` WGS 84 degrees; ``abs_alt`` metres as the drone wrote it
  (DJI: ellipsoidal for RTK fixes, barometric/GPS "above sea level" otherwise);
  ``rel_alt`` metres above the take-off point.
- Angles in degrees as DJI defines them: gimbal ``yaw`` clockwise from true
  north, ``pitch`` up positive (-90 = nadir), ``roll`` about the optical axis;
  ``flight_*`` the aircraft body's.
- ``width``/``height``: the image size the metadata describes (EXIF, else the
  frame header); ``frame_width``/``frame_height``: the pixels in the file.
- ``dewarp``: DJI ``DewarpData`` ``(fx, fy, cx, cy, k1, k2, p1, p2, k3)``, focal
  and centre in pixels, cx/cy as offsets from the image centre.
- ``calibrated_cx``/``calibrated_cy``: DJI ``CalibratedOpticalCenterX/Y``,
  pixels from the top-left corner.

A missing or unusable field is ``None`` and adds a line to ``warnings``;
every float of the record is finite or ``None``.  A file that is not a
readable JPEG raises ``PhotoError``, and nothing else is raised.
"""

import math
import os
import re
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Tuple

# PhotoError (core.errors) is also imported from here by read_photo's callers.
from ..errors import QT_TRANSLATE_NOOP, DirectGeoError, PhotoError
from ..geometry import geodesy
from .exif import exif_tags
from .jpeg import JpegError, read_header
from .xmp import XmpError, parse_xmp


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

    @property
    def ground_z(self) -> Optional[float]:
        """Height of the metadata ground plane: take-off height, abs − rel
        (None when either is missing or the difference overflows)."""
        if self.abs_alt is None or self.rel_alt is None:
            return None
        z = self.abs_alt - self.rel_alt
        return z if math.isfinite(z) else None


# EXIF and XMP GPS positions are the same fix written twice; EXIF rationals
# round it (DJI: 1e-4 arc seconds, the P1 only 5e-3").  Closer than this they
# agree and the XMP decimals, which keep more digits, are used.
GPS_AGREEMENT_DEG = 1e-5

# A ground speed above this (m/s) is a corrupt field, not a drone.
MAX_SPEED_MPS = 100.0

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
        exif = {}
    else:
        exif = exif_tags(header.exif, warnings)
    xmp: Dict[str, str] = {}
    if header.xmp is not None:
        try:
            xmp = parse_xmp(header.xmp, warnings)
        except XmpError as err:
            warnings.append("XMP ignored: %s" % err)
    if not header.complete:
        warnings.append("the file ends inside its image data (an interrupted copy?)")

    rec = _Fields(exif, xmp, warnings)
    lat, lon = rec.position()
    abs_alt = rec.xmp_float("AbsoluteAltitude")
    if abs_alt is None:
        abs_alt = rec.exif_altitude()
    width = rec.exif_int("EXIF ExifImageWidth") or rec.exif_int("Image ImageWidth") \
        or header.width
    height = rec.exif_int("EXIF ExifImageLength") or rec.exif_int("Image ImageLength") \
        or header.height
    dewarp, dewarp_date = rec.dewarp()
    utm_x = utm_y = epsg = None
    if lat is not None:
        epsg = geodesy.utm_epsg(lon, lat)
        utm_x, utm_y = geodesy.lonlat_to_utm(lon, lat, epsg)
        if not (math.isfinite(utm_x) and math.isfinite(utm_y)):  # PROJ's answer to failure
            warnings.append("no UTM position for latitude %r, longitude %r" % (lat, lon))
            utm_x = utm_y = epsg = None

    values = dict(
        time=rec.time(),
        lat=lat, lon=lon, abs_alt=abs_alt, rel_alt=rec.xmp_float("RelativeAltitude"),
        yaw=rec.xmp_float("GimbalYawDegree"),
        pitch=rec.xmp_float("GimbalPitchDegree"),
        roll=rec.xmp_float("GimbalRollDegree"),
        flight_yaw=rec.xmp_float("FlightYawDegree"),
        flight_pitch=rec.xmp_float("FlightPitchDegree"),
        flight_roll=rec.xmp_float("FlightRollDegree"),
        speed_ned=_speed_ned(rec),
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
    )
    _warn_missing(values, warnings)
    return PhotoMetadata(photo=os.path.basename(path), path=os.path.abspath(path),
                         warnings=tuple(warnings), **values)


def _speed_ned(rec) -> Optional[Tuple[float, float, float]]:
    """DJI's FlightXSpeed, FlightYSpeed, FlightZSpeed (m/s, north, east,
    down), when all three are there and plausible."""
    speed = tuple(rec.xmp_float("Flight%sSpeed" % axis) for axis in "XYZ")
    if any(v is None for v in speed):
        return None
    if math.hypot(*speed) > MAX_SPEED_MPS:
        rec.warnings.append("XMP flight speed %.0f m/s is implausible; ignored"
                            % math.hypot(*speed))
        return None
    return speed


def _finite(value: float) -> Optional[float]:
    return value if math.isfinite(value) else None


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
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not math.isfinite(value) or (positive and value <= 0.0):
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

    def exif_degrees(self, key: str, ref_key: str, negative_ref: str) -> Optional[float]:
        """A GPS coordinate from its degree/minute/second rationals and N/S/E/W."""
        values = self.exif_values(key)
        if values is None:
            return None
        if isinstance(values, (str, bytes)) or len(values) != 3:
            self.warnings.append("EXIF %s is malformed" % key.split()[-1])
            return None
        parts = [_ratio(v) for v in values]
        if any(p is None for p in parts):
            self.warnings.append("EXIF %s has an unusable rational" % key.split()[-1])
            return None
        deg = parts[0] + parts[1] / 60.0 + parts[2] / 3600.0
        ref = (self.exif_text(ref_key) or "").upper()[:1]
        return -deg if ref == negative_ref else deg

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
        """(lat, lon): XMP decimals when they agree with EXIF, else EXIF."""
        e_lat = self.exif_degrees("GPS GPSLatitude", "GPS GPSLatitudeRef", "S")
        e_lon = self.exif_degrees("GPS GPSLongitude", "GPS GPSLongitudeRef", "W")
        x_lat = self.xmp_float("GpsLatitude")
        if x_lat is None:
            x_lat = self.xmp_float("GPSLatitude")
        x_lon = None
        for name in ("GpsLongitude", "GpsLongtitude", "GPSLongitude"):  # old firmware misspells it
            x_lon = self.xmp_float(name)
            if x_lon is not None:
                break
        lat, lon = x_lat, x_lon
        if e_lat is not None and e_lon is not None:
            if lat is None or lon is None:
                lat, lon = e_lat, e_lon
            elif abs(lat - e_lat) > GPS_AGREEMENT_DEG or abs(lon - e_lon) > GPS_AGREEMENT_DEG:
                # A geotagging tool (PPK, exiftool -geotag) rewrites EXIF, rarely XMP.
                self.warnings.append(
                    "EXIF and XMP positions disagree (%.7f, %.7f vs %.7f, %.7f); using EXIF"
                    % (e_lat, e_lon, lat, lon))
                lat, lon = e_lat, e_lon
        if lat is not None and not -90.0 <= lat <= 90.0:
            self.warnings.append("latitude %r is outside ±90°" % lat)
            lat = None
        if lon is not None and not -180.0 <= lon <= 180.0:
            self.warnings.append("longitude %r is outside ±180°" % lon)
            lon = None
        if lat is None or lon is None:
            return None, None
        return lat, lon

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
        try:
            values = tuple(float(v) for v in parts) if len(parts) == 9 else ()
        except ValueError:
            values = ()
        if len(values) != 9 or not all(math.isfinite(v) for v in values) \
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
