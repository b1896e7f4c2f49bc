"""Real DJI-style JPEG files, written byte by byte for tests, the demo and
benchmarks.

``write_photo(path, PhotoSpec(...))`` writes a baseline JPEG that any decoder
opens (greyscale, one grey level per 8 × 8 block, so a 20 MP frame costs
about 80 kB), with a real EXIF block (TIFF IFD0, EXIF and GPS sub-IFDs, GPS as
degree/minute/second rationals with N/S/E/W refs) and a real DJI XMP packet
(``drone-dji`` properties as attributes, or as elements).  Fields left
``None`` are simply not written, so every fallback of the reader can be
exercised; ``tiff_block``, ``xmp_packet`` and ``patched`` (one entry of a
block rewritten) are public so hostile variants can be assembled from them.
``PhotoSpec(dji_full=True)`` writes the whole header a DJI camera writes
(the Phantom 4 Pro/RTK layout: some fifty EXIF tags with a maker note,
interoperability IFD and thumbnail, the full ``drone-dji`` XMP packet padded
to 8 kB, an MPF segment), for benchmarks and for tests that need a realistic
header.  DJI's two maker note layouts (``dji_maker_note_ifd``: the older
IFD of FLOATs, ``dji_maker_note_records``: the newer ``[name:value]``
records) go into ``PhotoSpec.maker_note``; ``extended_xmp_segments`` splits a
packet into ExtendedXMP segments, written with ``PhotoSpec.extra_segments``.
"""

import hashlib
import math
import struct
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

# TIFF field types
BYTE, ASCII, SHORT, LONG, RATIONAL, UNDEFINED, SRATIONAL = 1, 2, 3, 4, 5, 7, 10
_TYPE_SIZE = {BYTE: 1, ASCII: 1, SHORT: 2, LONG: 4, RATIONAL: 8, UNDEFINED: 1, SRATIONAL: 8}


@dataclass
class PhotoSpec:
    """What a synthetic photo says about itself.  ``None`` = not written."""

    width: int = 400
    height: int = 300
    exif_width: Optional[int] = None   # EXIF ExifImageWidth (default: width)
    exif_height: Optional[int] = None
    make: Optional[str] = "DJI"
    model: Optional[str] = "FC6310R"
    time: Optional[str] = "2019:04:11 11:01:21"
    lat: Optional[float] = 24.68027804
    lon: Optional[float] = 120.95170160
    exif_gps: bool = True               # write the EXIF GPS IFD
    xmp_gps: bool = True                # write GpsLatitude/GpsLongitude in XMP
    xmp_lon_name: str = "GpsLongitude"  # old firmware: "GpsLongtitude"
    gps_seconds_denominator: int = 10000
    abs_alt: Optional[float] = 186.57
    rel_alt: Optional[float] = 99.96
    yaw: Optional[float] = 92.9
    pitch: Optional[float] = -60.0
    roll: Optional[float] = 0.0
    flight_yaw: Optional[float] = 92.8
    flight_pitch: Optional[float] = 0.0
    flight_roll: Optional[float] = 2.3
    speed_ned: Optional[tuple] = None      # FlightX/Y/ZSpeed (m/s); dji_full writes DJI's sample
    focal_mm: Optional[float] = 8.8
    focal35_mm: Optional[int] = 24
    focal_plane_res: Optional[Tuple[float, int]] = None  # (resolution, EXIF unit)
    calibrated_focal_px: Optional[float] = None
    calibrated_center: Optional[Tuple[float, float]] = None
    dewarp: Optional[Sequence[float]] = None  # fx, fy, cx, cy, k1, k2, p1, p2, k3
    dewarp_date: str = "2018-09-07"
    rtk_flag: Optional[int] = None
    rtk_std: Optional[Tuple[float, float, float]] = None  # lat, lon, hgt
    xmp_as_elements: bool = False
    extra_xmp: Dict[str, str] = field(default_factory=dict)  # raw drone-dji values
    exif: bool = True
    xmp: bool = True
    grey: Optional[np.ndarray] = None   # grey level per 8 × 8 block (rows, cols)
    dji_full: bool = False              # everything else a DJI camera writes, too
    orientation: Optional[int] = 1      # EXIF Orientation
    maker_note: Optional[bytes] = None  # EXIF MakerNote (0x927C) bytes (dji_full: DJI's IFD)
    dji_namespace: str = "http://www.dji.com/drone-dji/1.0/"
    has_extended_xmp: Optional[str] = None  # xmpNote:HasExtendedXMP GUID in the packet
    extra_segments: Tuple[bytes, ...] = ()  # more segments after the XMP (ExtendedXMP, …)


def write_photo(path, spec: PhotoSpec) -> str:
    """Write ``spec`` as a JPEG file at ``path``; returns the path."""
    data = photo_bytes(spec)
    with open(path, "wb") as fh:
        fh.write(data)
    return str(path)


def photo_bytes(spec: PhotoSpec, tiff: Optional[bytes] = None,
                xmp: Optional[bytes] = None) -> bytes:
    """The JPEG of ``spec``; ``tiff`` and ``xmp``, when given, are written as
    its EXIF block and XMP packet instead of the spec's (hostile variants)."""
    return jpeg(spec.width, spec.height, header_segments(spec, tiff, xmp), spec.grey)


def header_segments(spec: PhotoSpec, tiff: Optional[bytes] = None,
                    xmp: Optional[bytes] = None) -> List[bytes]:
    """The metadata segments (APP1 EXIF, APP1 XMP, APP2 MPF) that
    ``photo_bytes`` puts after SOI: many photos of one frame size can share
    the rest of the file (``jpeg(width, height)[2:]``)."""
    segments = []
    if spec.exif or tiff is not None:
        tiff = tiff_block(exif_ifds(spec)) if tiff is None else tiff
        segments.append(app1(b"Exif\x00\x00" + tiff))
    if spec.xmp or xmp is not None:
        xmp = xmp_packet(spec) if xmp is None else xmp
        segments.append(app1(b"http://ns.adobe.com/xap/1.0/\x00" + xmp))
    segments.extend(spec.extra_segments)
    if spec.dji_full:
        segments.append(segment(0xE2, _MPF_PAYLOAD))
    return segments


# An MPF (multi-picture) APP2 as DJI writes it ahead of its preview image; the
# preview itself is left out (its offset points past this small file's end).
_MPF_PAYLOAD = (b"MPF\x00II*\x00\x08\x00\x00\x00\x03\x00"
                b"\x00\xb0\x07\x00\x04\x00\x00\x000100"
                b"\x01\xb0\x04\x00\x01\x00\x00\x00\x02\x00\x00\x00"
                b"\x02\xb0\x07\x00\x20\x00\x00\x00\x32\x00\x00\x00"
                b"\x00\x00\x00\x00" + bytes(32))


# -- EXIF -------------------------------------------------------------------
Entry = Tuple[int, int, object]  # (tag, type, value): str, bytes, int, float or a list


def _dms(value: float, seconds_denominator: int):
    value = abs(value)
    deg = int(value)
    minutes_full = (value - deg) * 60.0
    minutes = int(minutes_full)
    seconds = (minutes_full - minutes) * 60.0
    return [(deg, 1), (minutes, 1), (int(round(seconds * seconds_denominator)),
                                     seconds_denominator)]


def _rational(value: float, denominator: int = 10000):
    return [(int(round(value * denominator)), denominator)]


def exif_ifds(spec: PhotoSpec) -> Dict[str, List[Entry]]:
    """The IFD0, EXIF and GPS entries of a spec (tags sorted as TIFF wants)."""
    ifd0: List[Entry] = []
    if spec.make is not None:
        ifd0.append((0x010F, ASCII, spec.make))
    if spec.model is not None:
        ifd0.append((0x0110, ASCII, spec.model))
    if spec.orientation is not None:
        ifd0.append((0x0112, SHORT, [spec.orientation]))
    if spec.time is not None:
        ifd0.append((0x0132, ASCII, spec.time))
    exif: List[Entry] = []
    if spec.time is not None:
        exif.append((0x9003, ASCII, spec.time))
    if spec.focal_mm is not None:
        exif.append((0x920A, RATIONAL, _rational(spec.focal_mm, 100)))
    width = spec.exif_width if spec.exif_width is not None else spec.width
    height = spec.exif_height if spec.exif_height is not None else spec.height
    exif.append((0xA002, LONG, [width]))
    exif.append((0xA003, LONG, [height]))
    if spec.focal_plane_res is not None:
        exif.append((0xA20E, RATIONAL, _rational(spec.focal_plane_res[0], 1000)))
        exif.append((0xA210, SHORT, [spec.focal_plane_res[1]]))
    if spec.focal35_mm is not None:
        exif.append((0xA405, SHORT, [int(spec.focal35_mm)]))
    ifds: Dict[str, object] = {"ifd0": ifd0, "exif": exif}
    if spec.dji_full:
        _add_dji_exif(spec, ifds)
    if spec.maker_note is not None:
        ifds["exif"] = [e for e in ifds["exif"] if e[0] != 0x927C] + [
            (0x927C, UNDEFINED, spec.maker_note)]
    gps: List[Entry] = []
    if spec.exif_gps and spec.lat is not None and spec.lon is not None:
        gps.append((0x0000, BYTE, [2, 3, 0, 0]))
        gps.append((0x0001, ASCII, "N" if spec.lat >= 0 else "S"))
        gps.append((0x0002, RATIONAL, _dms(spec.lat, spec.gps_seconds_denominator)))
        gps.append((0x0003, ASCII, "E" if spec.lon >= 0 else "W"))
        gps.append((0x0004, RATIONAL, _dms(spec.lon, spec.gps_seconds_denominator)))
        if spec.abs_alt is not None:
            gps.append((0x0005, BYTE, [0 if spec.abs_alt >= 0 else 1]))
            gps.append((0x0006, RATIONAL, _rational(abs(spec.abs_alt), 1000)))
    ifds["gps"] = gps
    return ifds


def _utf16(text: str) -> List[int]:
    return list(text.encode("utf-16-le") + b"\x00\x00")


# DJI's older maker note tags (exiftool's names): speeds m/s, angles degrees.
DJI_SPEED_X, DJI_SPEED_Y, DJI_SPEED_Z = 0x03, 0x04, 0x05
DJI_PITCH, DJI_YAW, DJI_ROLL = 0x06, 0x07, 0x08
DJI_CAMERA_PITCH, DJI_CAMERA_YAW, DJI_CAMERA_ROLL = 0x09, 0x0A, 0x0B
# The values of a Phantom 4 Pro photo.
DJI_NOTE_SAMPLE = {DJI_SPEED_X: 7.8, DJI_SPEED_Y: 0.0, DJI_SPEED_Z: 0.0, DJI_PITCH: 3.3,
                   DJI_YAW: -104.6, DJI_ROLL: 10.7, DJI_CAMERA_PITCH: -89.9,
                   DJI_CAMERA_YAW: -111.3, DJI_CAMERA_ROLL: 0.0}


def dji_maker_note_ifd(values: Optional[Dict[int, float]] = None, byte_order: str = "<",
                       padding: int = 132) -> bytes:
    """DJI's older maker note as the Phantom 3 writes it: an IFD without a
    header, "DJI" Make (0x01), the flag bytes of 0x02, then one FLOAT
    (type 11, in its entry) per tag of ``values`` (default: the sample);
    little-endian unless ``byte_order`` is ">", zero-padded behind."""
    values = DJI_NOTE_SAMPLE if values is None else values
    entries = [(0x0001, 2, 4, b"DJI\x00"), (0x0002, 1, 4, b"\x01\x00\x00\x00")] + [
        (tag, 11, 1, struct.pack(byte_order + "f", v)) for tag, v in sorted(values.items())]
    body = struct.pack(byte_order + "H", len(entries)) + b"".join(
        struct.pack(byte_order + "HHI", tag, kind, count) + raw
        for tag, kind, count, raw in entries)
    return body + struct.pack(byte_order + "I", 0) + bytes(padding)


def dji_maker_note_records(gimbal_tenths=(-5, -899, 0), flight_tenths=(-4, 28, 15),
                           records: Sequence[Tuple[bytes, bytes]] = ()) -> bytes:
    """DJI's newer maker note as the Zenmuse P1 writes it: ``[name:value]``
    records, binary debug blocks around ``GimbalDegree(Y,P,R)`` and
    ``FlightDegree(Y,P,R)`` (yaw, pitch, roll in tenths of a degree, NUL
    padded; ``None`` leaves one out); ``records`` are put in before them."""
    blob = bytes(range(256)) * 16  # a debug block: any byte, "[" and "]" too
    out = [(b"ae_dbg_info", blob), (b"awb_dbg_info", blob[:1024])] + list(records)
    for name, tenths in ((b"GimbalDegree(Y,P,R)", gimbal_tenths),
                         (b"FlightDegree(Y,P,R)", flight_tenths)):
        if tenths is not None:
            out.append((name, (",".join("%d" % t for t in tenths)).encode().ljust(21, b"\x00")))
    out += [(b"sensor_id", b"3XMDK7H0012P38".ljust(32, b"\x00")),
            (b"FlightSpeed(X,Y,Z)", b"1,0,0".ljust(20, b"\x00")),
            (b"hyperlapse_dbg_info", bytes(8))]
    return b"".join(b"[" + name + b":" + value + b"]" for name, value in out)


def _add_dji_exif(spec: PhotoSpec, ifds: Dict[str, object]) -> None:
    """The rest of what a DJI camera writes into EXIF (values of a Phantom 4
    Pro photo), including its 0/0 "undefined" rationals and a thumbnail."""
    ifds["ifd0"] += [
        (0x010E, ASCII, "default"), (0x011A, RATIONAL, [(72, 1)]),
        (0x011B, RATIONAL, [(72, 1)]), (0x0128, SHORT, [2]), (0x0131, ASCII, "v01.08.1719"),
        (0x0213, SHORT, [1]), (0x9C9C, BYTE, _utf16("Type=N, Mode=P, DE=None")),
        (0x9C9E, BYTE, _utf16("v01.08.1719;1.3.0;v1.0.0"))]
    ifds["exif"] += [
        (0x829A, RATIONAL, [(1, 200)]), (0x829D, RATIONAL, [(45, 10)]), (0x8822, SHORT, [2]),
        (0x8827, SHORT, [100]), (0x9000, UNDEFINED, b"0230"),
        (0x9004, ASCII, spec.time or "2019:04:11 11:01:21"),
        (0x9101, UNDEFINED, b"\x00\x03\x02\x01"),
        (0x9102, RATIONAL, [(3225411, 1000000)]), (0x9201, SRATIONAL, [(-7643, 1000)]),
        (0x9202, RATIONAL, [(448, 100)]), (0x9204, SRATIONAL, [(0, 10)]),
        (0x9205, RATIONAL, [(280, 100)]), (0x9206, RATIONAL, [(0, 1)]), (0x9207, SHORT, [2]),
        (0x9208, SHORT, [0]), (0x9209, SHORT, [32]),
        (0x927C, UNDEFINED, dji_maker_note_ifd(padding=0)),
        (0xA000, UNDEFINED, b"0010"), (0xA001, SHORT, [1]), (0xA215, RATIONAL, [(0, 0)]),
        (0xA300, UNDEFINED, b"\x03"), (0xA301, UNDEFINED, b"\x01"), (0xA401, SHORT, [0]),
        (0xA402, SHORT, [0]), (0xA403, SHORT, [0]), (0xA404, RATIONAL, [(0, 0)]),
        (0xA406, SHORT, [0]), (0xA407, SHORT, [0]), (0xA408, SHORT, [0]), (0xA409, SHORT, [0]),
        (0xA40A, SHORT, [0]), (0xA40C, SHORT, [0]), (0xA431, ASCII, "0000")]
    ifds["interop"] = [(0x0001, ASCII, "R98"), (0x0002, UNDEFINED, b"0100")]
    ifds["ifd1"] = [(0x0103, SHORT, [6]), (0x011A, RATIONAL, [(72, 1)]),
                    (0x011B, RATIONAL, [(72, 1)]), (0x0128, SHORT, [2])]
    # A 10 kB thumbnail, as DJI's: blocks of varied grey cost about 12 bits each.
    pattern = (np.arange(60 * 80).reshape(60, 80) * 37) % 256
    ifds["thumbnail"] = jpeg(640, 480, grey=pattern)


def _encode_value(kind: int, value, byte_order: str = "<") -> Tuple[bytes, int]:
    """(bytes, count) of a TIFF value in ``byte_order`` ("<" or ">")."""
    if kind == ASCII:
        raw = value.encode("utf-8") + b"\x00"
        return raw, len(raw)
    if kind == UNDEFINED:
        return bytes(value), len(value)
    fmt = {BYTE: "B", SHORT: "H", LONG: "I"}.get(kind)
    if fmt:
        return struct.pack("%s%d%s" % (byte_order, len(value), fmt), *value), len(value)
    if kind in (RATIONAL, SRATIONAL):
        fmt = byte_order + ("2I" if kind == RATIONAL else "2i")
        return b"".join(struct.pack(fmt, num, den) for num, den in value), len(value)
    raise ValueError("unsupported TIFF type %d" % kind)


# Where each sub-IFD hangs: (parent IFD, pointer tag, sub-IFD), in layout order.
_SUB_IFDS = (("ifd0", 0x8769, "exif"), ("ifd0", 0x8825, "gps"), ("exif", 0xA005, "interop"))
_IFD_ORDER = ("ifd0", "exif", "gps", "interop", "ifd1")


def tiff_block(ifds: Dict[str, object], byte_order: str = "<") -> bytes:
    """A TIFF structure (little-endian unless ``byte_order`` is ">"): IFD0
    with pointers to the EXIF and GPS sub-IFDs when they have entries, the
    EXIF IFD with one to the interoperability IFD (``"interop"``), and when
    ``"ifd1"`` has entries, IFD1 chained after IFD0 with ``ifds["thumbnail"]``
    (JPEG bytes, optional) as its JPEGInterchangeFormat data.  Each IFD is
    followed by its out-of-line values.  Offsets are from the TIFF header, as
    EXIF requires."""
    tables = {name: list(ifds.get(name) or []) for name in _IFD_ORDER}
    tables["ifd0"] = list(ifds["ifd0"])
    present = {name for name, entries in tables.items() if entries or name == "ifd0"}
    for parent, tag, child in _SUB_IFDS:
        if child in present and parent in present:
            tables[parent].append((tag, LONG, [0]))  # patched below
    thumbnail = ifds.get("thumbnail") if "ifd1" in present else None
    if thumbnail is not None:
        tables["ifd1"] += [(0x0201, LONG, [0]), (0x0202, LONG, [len(thumbnail)])]
    order = [(name, sorted(tables[name], key=lambda e: e[0]))
             for name in _IFD_ORDER if name in present]

    sizes = []
    for _, entries in order:
        extra = 0
        for _tag, kind, value in entries:
            raw, _ = _encode_value(kind, value, byte_order)
            if len(raw) > 4:
                extra += len(raw) + (len(raw) & 1)
        sizes.append(2 + 12 * len(entries) + 4 + extra)
    offsets = {}
    pos = 8
    for (name, _), size in zip(order, sizes):
        offsets[name] = pos
        pos += size
    patch = {(parent, tag): offsets[child] for parent, tag, child in _SUB_IFDS
             if child in offsets and parent in offsets}
    if thumbnail is not None:
        patch[("ifd1", 0x0201)] = pos

    magic = b"II*\x00" if byte_order == "<" else b"MM\x00*"
    out = bytearray(magic + struct.pack(byte_order + "I", 8))
    for name, entries in order:
        data_pos = offsets[name] + 2 + 12 * len(entries) + 4
        table = bytearray(struct.pack(byte_order + "H", len(entries)))
        data = bytearray()
        for tag, kind, value in entries:
            if (name, tag) in patch:
                value = [patch[(name, tag)]]
            raw, count = _encode_value(kind, value, byte_order)
            if len(raw) <= 4:
                field_bytes = raw.ljust(4, b"\x00")
            else:
                field_bytes = struct.pack(byte_order + "I", data_pos + len(data))
                data += raw + (b"\x00" if len(raw) & 1 else b"")
            table += struct.pack(byte_order + "HHI", tag, kind, count) + field_bytes
        next_ifd = offsets.get("ifd1", 0) if name == "ifd0" else 0
        table += struct.pack(byte_order + "I", next_ifd)
        out += table + data
    if thumbnail is not None:
        out += thumbnail
    return bytes(out)


def ifd_offset(tiff: bytes, name: str) -> int:
    """Offset of IFD ``name`` ("ifd0", "exif", "gps", "interop", "ifd1") in a
    little-endian block as ``tiff_block`` writes it (a KeyError when absent)."""
    if name == "ifd0":
        return struct.unpack_from("<I", tiff, 4)[0]
    if name == "ifd1":
        ifd0 = ifd_offset(tiff, "ifd0")
        count = struct.unpack_from("<H", tiff, ifd0)[0]
        return struct.unpack_from("<I", tiff, ifd0 + 2 + 12 * count)[0]
    parent, tag = {child: (parent, tag) for parent, tag, child in _SUB_IFDS}[name]
    return struct.unpack_from("<I", tiff, entry_offset(tiff, parent, tag) + 8)[0]


def entry_offset(tiff: bytes, name: str, tag: int) -> int:
    """Offset of the 12-byte entry of ``tag`` in IFD ``name`` (see ``ifd_offset``)."""
    start = ifd_offset(tiff, name)
    for i in range(struct.unpack_from("<H", tiff, start)[0]):
        at = start + 2 + 12 * i
        if struct.unpack_from("<H", tiff, at)[0] == tag:
            return at
    raise KeyError("no tag 0x%04X in %s" % (tag, name))


def patched(tiff: bytes, name: str, tag: int, kind: Optional[int] = None,
            count: Optional[int] = None, value: Optional[int] = None) -> bytes:
    """A copy of a little-endian ``tiff`` block with the type, count and/or
    4-byte value field (an offset for values that do not fit) of one entry
    replaced by the given raw numbers: corrupt blocks for hostile tests."""
    out = bytearray(tiff)
    at = entry_offset(tiff, name, tag)
    for field_at, fmt, new in ((2, "<H", kind), (4, "<I", count), (8, "<I", value)):
        if new is not None:
            struct.pack_into(fmt, out, at + field_at, new)
    return bytes(out)


# -- XMP --------------------------------------------------------------------
def _signed(value: float, digits: int = 2) -> str:
    return ("%+." + str(digits) + "f") % value


def dji_properties(spec: PhotoSpec) -> Dict[str, str]:
    """The drone-dji properties of a spec, as DJI formats them."""
    props: Dict[str, str] = {"Version": "7.0", "GpsStatus": "RTK", "AltitudeType": "RtkAlt"} \
        if spec.dji_full else {}
    if spec.abs_alt is not None:
        props["AbsoluteAltitude"] = _signed(spec.abs_alt, 3)
    if spec.rel_alt is not None:
        props["RelativeAltitude"] = _signed(spec.rel_alt, 3)
    if spec.xmp_gps and spec.lat is not None:
        props["GpsLatitude"] = "%.9f" % spec.lat
    if spec.xmp_gps and spec.lon is not None:
        props[spec.xmp_lon_name] = "%.9f" % spec.lon
    for name, value in (("GimbalRollDegree", spec.roll), ("GimbalYawDegree", spec.yaw),
                        ("GimbalPitchDegree", spec.pitch), ("FlightRollDegree", spec.flight_roll),
                        ("FlightYawDegree", spec.flight_yaw),
                        ("FlightPitchDegree", spec.flight_pitch)):
        if value is not None:
            props[name] = _signed(value)
    if spec.dji_full:
        props.update(FlightXSpeed="-0.30", FlightYSpeed="+7.00", FlightZSpeed="+0.00",
                     CamReverse="0", GimbalReverse="0", SelfData="Undefined")
    if spec.speed_ned is not None:
        props.update(zip(("FlightXSpeed", "FlightYSpeed", "FlightZSpeed"),
                         (_signed(v) for v in spec.speed_ned)))
    if spec.calibrated_focal_px is not None:
        props["CalibratedFocalLength"] = "%.6f" % spec.calibrated_focal_px
    if spec.calibrated_center is not None:
        props["CalibratedOpticalCenterX"] = "%.6f" % spec.calibrated_center[0]
        props["CalibratedOpticalCenterY"] = "%.6f" % spec.calibrated_center[1]
    if spec.rtk_flag is not None:
        props["RtkFlag"] = str(spec.rtk_flag)
    if spec.rtk_std is not None:
        props["RtkStdLat"], props["RtkStdLon"], props["RtkStdHgt"] = (
            "%.5f" % v for v in spec.rtk_std)
    if spec.dewarp is not None:
        props["DewarpData"] = "%s;%s" % (spec.dewarp_date,
                                         ",".join("%.12f" % v for v in spec.dewarp))
        if spec.dji_full:
            props["DewarpFlag"] = "0"
    props.update(spec.extra_xmp)
    return props


def _xml_attr(text: str) -> str:
    return (text.replace("&", "&amp;").replace("<", "&lt;").replace('"', "&quot;"))


def xmp_packet(spec: PhotoSpec, props: Optional[Dict[str, str]] = None,
               doctype: str = "") -> bytes:
    """A DJI XMP packet (with the xpacket wrapper and padding).  ``doctype``
    is put before ``x:xmpmeta`` for hostile variants."""
    props = dji_properties(spec) if props is None else props
    tiff = []
    if spec.make is not None:
        tiff.append('   tiff:Make="%s"\n' % _xml_attr(spec.make))
    if spec.model is not None:
        tiff.append('   tiff:Model="%s"\n' % _xml_attr(spec.model))
    namespaces = head = tail = ""
    if spec.has_extended_xmp is not None:
        namespaces = '    xmlns:xmpNote="http://ns.adobe.com/xmp/note/"\n'
        head = '   xmpNote:HasExtendedXMP="%s"\n' % spec.has_extended_xmp
    padding = " " * 200
    if spec.dji_full:
        namespaces += ('    xmlns:exif="http://ns.adobe.com/exif/1.0/"\n'
                       '    xmlns:xmpMM="http://ns.adobe.com/xap/1.0/mm/"\n'
                       '    xmlns:dc="http://purl.org/dc/elements/1.1/"\n'
                       '    xmlns:crs="http://ns.adobe.com/camera-raw-settings/1.0/"\n')
        date = (spec.time or "2019:04:11")[:10].replace(":", "-")
        head += '   xmp:ModifyDate="%s"\n   xmp:CreateDate="%s"\n' % (date, date)
        tail = ('   crs:Version="7.0"\n   crs:HasSettings="False"\n   crs:HasCrop="False"\n'
                '   crs:AlreadyApplied="False"\n')
        padding = "\n".join([" " * 100] * 60)  # DJI pads its packet to about 8 kB
    if spec.xmp_as_elements:
        attrs = ""
        body = "".join("   <drone-dji:%s>%s</drone-dji:%s>\n" % (k, _xml_attr(v), k)
                       for k, v in props.items())
    else:
        attrs = "".join('   drone-dji:%s="%s"\n' % (k, _xml_attr(v)) for k, v in props.items())
        body = ""
    xml = (
        '<?xpacket begin="\ufeff" id="W5M0MpCehiHzreSzNTczkc9d"?>\n' + doctype +
        '<x:xmpmeta xmlns:x="adobe:ns:meta/">\n'
        ' <rdf:RDF xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#">\n'
        '  <rdf:Description rdf:about="DJI Meta Data"\n'
        '    xmlns:tiff="http://ns.adobe.com/tiff/1.0/"\n'
        '    xmlns:xmp="http://ns.adobe.com/xap/1.0/"\n' + namespaces +
        '    xmlns:drone-dji="%s"\n' % spec.dji_namespace
        + head + "".join(tiff) + attrs + tail + "   >\n" + body +
        '  </rdf:Description>\n </rdf:RDF>\n</x:xmpmeta>\n' + padding +
        '\n<?xpacket end="w"?>')
    return xml.encode("utf-8")


EXTENDED_XMP_HEADER = b"http://ns.adobe.com/xmp/extension/\x00"


def extended_xmp_guid(packet: bytes) -> str:
    """The GUID of an extended packet: its MD5 as 32 upper-case hex digits
    (XMP Specification Part 3, 1.1.3.1)."""
    return hashlib.md5(packet).hexdigest().upper()


def extended_xmp_segments(packet: bytes, chunk: int = 65000,
                          guid: Optional[str] = None) -> List[bytes]:
    """``packet`` as ExtendedXMP APP1 segments of at most ``chunk`` bytes of
    it each: signature, GUID, full length and offset (big-endian), piece."""
    guid = extended_xmp_guid(packet) if guid is None else guid
    return [app1(EXTENDED_XMP_HEADER + guid.encode("ascii")
                 + struct.pack(">II", len(packet), at) + packet[at:at + chunk])
            for at in range(0, len(packet), chunk)]


# -- JPEG -------------------------------------------------------------------
def app1(payload: bytes) -> bytes:
    if len(payload) + 2 > 0xFFFF:
        raise ValueError("APP1 payload too large")
    return b"\xff\xe1" + struct.pack(">H", len(payload) + 2) + payload


def segment(marker: int, payload: bytes) -> bytes:
    return bytes((0xFF, marker)) + struct.pack(">H", len(payload) + 2) + payload


def _dc_category(diff: np.ndarray) -> np.ndarray:
    mag = np.abs(diff)
    cat = np.zeros(diff.shape, dtype=np.int64)
    nz = mag > 0
    cat[nz] = np.floor(np.log2(mag[nz])).astype(np.int64) + 1
    return cat


def jpeg(width: int, height: int, segments: Sequence[bytes] = (),
         grey: Optional[np.ndarray] = None) -> bytes:
    """A baseline greyscale JPEG of ``width`` × ``height`` with the given
    header segments after SOI.

    Each 8 × 8 block is flat: its grey level is ``grey[block_row, block_col]``
    (resampled to the block grid; default mid-grey).  With quantisation 1 the
    DC coefficient of a flat block is ``8·(level − 128)``; all AC
    coefficients are zero and end at once with EOB.  The DC table gives
    category 0 the 1-bit code ``0`` (categories 1–11 get 5-bit codes) and the
    AC table has only EOB, also ``0``, so unchanged blocks cost 2 bits.
    """
    bw, bh = math.ceil(width / 8), math.ceil(height / 8)
    if grey is None:
        levels = np.full((bh, bw), 128, dtype=np.int64)
    else:
        g = np.asarray(grey)
        rows = (np.arange(bh) * g.shape[0] // bh).clip(0, g.shape[0] - 1)
        cols = (np.arange(bw) * g.shape[1] // bw).clip(0, g.shape[1] - 1)
        levels = np.clip(g[np.ix_(rows, cols)], 0, 255).astype(np.int64)
    dc = 8 * (levels.ravel() - 128)
    diff = np.diff(dc, prepend=0)
    cat = _dc_category(diff)
    # Canonical DC codes: category 0 -> '0' (length 1); 1..11 -> 5-bit codes 10000.. in order.
    code = np.where(cat == 0, 0, 0b10000 + cat - 1)
    code_len = np.where(cat == 0, 1, 5)
    value = np.where(diff >= 0, diff, diff + (1 << cat) - 1)  # JPEG's one's-complement negatives
    # Per block: DC code, then `cat` value bits, then the 1-bit EOB code '0'.
    word = ((code << cat) | value) << 1
    nbits = code_len + cat + 1
    total = int(nbits.sum())
    starts = np.cumsum(nbits) - nbits
    bits = np.zeros(total + 7, dtype=np.uint8)
    for k in range(int(nbits.max())):  # at most 17 passes, vectorised over blocks
        has = nbits > k
        bits[starts[has] + k] = (word[has] >> (nbits[has] - 1 - k)) & 1
    bits[total:] = 1  # pad the last byte with 1-bits
    scan = np.packbits(bits[: (total + 7) // 8 * 8]).tobytes().replace(b"\xff", b"\xff\x00")

    dqt = segment(0xDB, b"\x00" + bytes([1] * 64))
    sof = segment(0xC0, struct.pack(">BHHB", 8, height, width, 1) + b"\x01\x11\x00")
    dc_counts = [1, 0, 0, 0, 11] + [0] * 11
    dht_dc = segment(0xC4, b"\x00" + bytes(dc_counts) + bytes(range(12)))
    dht_ac = segment(0xC4, b"\x10" + bytes([1] + [0] * 15) + b"\x00")
    sos = segment(0xDA, b"\x01\x01\x00\x00\x3f\x00")
    return (b"\xff\xd8" + b"".join(segments) + dqt + sof + dht_dc + dht_ac + sos + scan
            + b"\xff\xd9")
