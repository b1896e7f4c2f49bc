"""Real DJI-style JPEG files, written byte by byte for tests, the demo and
benchmarks.

``write_photo(path, PhotoSpec(...))`` writes a baseline JPEG that any decoder
opens (greyscale, one grey level per 8 × 8 block, so a 20 MP frame costs
about 80 kB), with a real EXIF block (TIFF IFD0, EXIF and GPS sub-IFDs, GPS as
degree/minute/second rationals with N/S/E/W refs) and a real DJI XMP packet
(``drone-dji`` properties as attributes, or as elements).  Fields left
``None`` are simply not written, so every fallback of the reader can be
exercised; ``tiff_block`` and ``xmp_packet`` are public so hostile variants
can be assembled from them.
"""

from dataclasses import dataclass, field
import math
import struct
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


def write_photo(path, spec: PhotoSpec) -> str:
    """Write ``spec`` as a JPEG file at ``path``; returns the path."""
    data = photo_bytes(spec)
    with open(path, "wb") as fh:
        fh.write(data)
    return str(path)


def photo_bytes(spec: PhotoSpec) -> bytes:
    segments = []
    if spec.exif:
        segments.append(app1(b"Exif\x00\x00" + tiff_block(exif_ifds(spec))))
    if spec.xmp:
        segments.append(app1(b"http://ns.adobe.com/xap/1.0/\x00" + xmp_packet(spec)))
    return jpeg(spec.width, spec.height, segments, spec.grey)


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
    ifd0.append((0x0112, SHORT, [1]))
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
    return {"ifd0": ifd0, "exif": exif, "gps": gps}


def _encode_value(kind: int, value) -> Tuple[bytes, int]:
    """(bytes, count) of a TIFF value, little-endian."""
    if kind == ASCII:
        raw = value.encode("utf-8") + b"\x00"
        return raw, len(raw)
    if kind == UNDEFINED:
        return bytes(value), len(value)
    fmt = {BYTE: "B", SHORT: "H", LONG: "I"}.get(kind)
    if fmt:
        return struct.pack("<%d%s" % (len(value), fmt), *value), len(value)
    if kind in (RATIONAL, SRATIONAL):
        fmt = "<2I" if kind == RATIONAL else "<2i"
        return b"".join(struct.pack(fmt, num, den) for num, den in value), len(value)
    raise ValueError("unsupported TIFF type %d" % kind)


def tiff_block(ifds: Dict[str, List[Entry]]) -> bytes:
    """A little-endian TIFF structure: IFD0 with pointers to the EXIF and GPS
    sub-IFDs when they have entries.  Offsets are from the TIFF header, as
    EXIF requires."""
    ifd0 = list(ifds["ifd0"])
    subs = [(0x8769, ifds.get("exif") or []), (0x8825, ifds.get("gps") or [])]
    subs = [(tag, entries) for tag, entries in subs if entries]
    ifd0 += [(tag, LONG, [0]) for tag, _ in subs]  # patched below
    ifd0.sort(key=lambda e: e[0])
    order = [("ifd0", ifd0)] + [(tag, sorted(e, key=lambda x: x[0])) for tag, e in subs]

    # Layout: header (8), then each IFD followed by its out-of-line values.
    sizes = []
    for _, entries in order:
        extra = 0
        for kind_tag, kind, value in entries:
            raw, _ = _encode_value(kind, value)
            if len(raw) > 4:
                extra += len(raw) + (len(raw) & 1)
        sizes.append(2 + 12 * len(entries) + 4 + extra)
    offsets = []
    pos = 8
    for size in sizes:
        offsets.append(pos)
        pos += size
    sub_offset = {tag: offsets[i + 1] for i, (tag, _) in enumerate(subs)}

    out = bytearray(b"II*\x00" + struct.pack("<I", 8))
    for (name, entries), start in zip(order, offsets):
        data_pos = start + 2 + 12 * len(entries) + 4
        table = bytearray(struct.pack("<H", len(entries)))
        data = bytearray()
        for tag, kind, value in entries:
            if name == "ifd0" and tag in sub_offset:
                value = [sub_offset[tag]]
            raw, count = _encode_value(kind, value)
            if len(raw) <= 4:
                field_bytes = raw.ljust(4, b"\x00")
            else:
                field_bytes = struct.pack("<I", data_pos + len(data))
                data += raw + (b"\x00" if len(raw) & 1 else b"")
            table += struct.pack("<HHI", tag, kind, count) + field_bytes
        table += struct.pack("<I", 0)  # no next IFD
        out += table + data
    return bytes(out)


# -- XMP --------------------------------------------------------------------
def _signed(value: float, digits: int = 2) -> str:
    return ("%+." + str(digits) + "f") % value


def dji_properties(spec: PhotoSpec) -> Dict[str, str]:
    """The drone-dji properties of a spec, as DJI formats them."""
    props: Dict[str, str] = {}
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
        '    xmlns:xmp="http://ns.adobe.com/xap/1.0/"\n'
        '    xmlns:drone-dji="http://www.dji.com/drone-dji/1.0/"\n'
        + "".join(tiff) + attrs + "   >\n" + body +
        '  </rdf:Description>\n </rdf:RDF>\n</x:xmpmeta>\n' + " " * 200 +
        '\n<?xpacket end="w"?>')
    return xml.encode("utf-8")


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
