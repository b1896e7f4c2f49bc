"""Property-based fuzzing of the metadata parsers: the JPEG header reader,
the EXIF block check, DJI's maker notes, the XMP parser, the ExtendedXMP
join and ``read_photo``.

Inputs are valid photos, EXIF blocks, XMP packets, DJI maker notes (both
layouts) and ExtendedXMP pieces from ``photofactory`` mutated byte by byte
(flips, interesting 16- and 32-bit values over lengths, offsets and counts,
truncations, inserted segments with lying lengths, deleted and duplicated
slices), random XMP text, DJI packets with spliced-in DTDs and entities or
with odd property values (NaN, 1e309, out of range, not numbers);
``read_photo`` also gets mutated EXIF blocks and packets inside a
well-formed JPEG, to reach their contents.

The properties: only the documented exceptions (``JpegError``, ``XmpError``,
``PhotoError``; the EXIF check, the maker note reader and the ExtendedXMP
join raise nothing), bounded time per input, and every float of a record
(and of a maker note) finite or None.

Deterministic (``derandomize``); ``DIRECTGEO_FUZZ_EXAMPLES`` inputs per test
(300 by default, ``make fuzz`` runs 20 000).  The number of inputs tried is
printed at the end of the session (``-s``).
"""

import collections
import math
import os
import struct
import time

import pytest
from hostile import BILLION_LAUGHS
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from photofactory import (
    PhotoSpec,
    app1,
    dji_maker_note_ifd,
    dji_maker_note_records,
    dji_properties,
    exif_ifds,
    extended_xmp_guid,
    extended_xmp_segments,
    jpeg,
    photo_bytes,
    tiff_block,
    xmp_packet,
)

from directgeo.core.io.exif import DjiMakerNote, dji_maker_note, exif_tags
from directgeo.core.io.jpeg import EXTENDED_XMP_HEADER, JpegError, read_header
from directgeo.core.io.metadata import PhotoError, PhotoMetadata, read_photo
from directgeo.core.io.xmp import XmpError, join_extended, parse_xmp

EXAMPLES = int(os.environ.get("DIRECTGEO_FUZZ_EXAMPLES", "300"))
FUZZ = settings(max_examples=EXAMPLES, derandomize=True, deadline=None, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
# Any input is a matter of milliseconds; this catches loops, not slowness.
MAX_SECONDS = 1.0

DEWARP = (3657.02, 3650.62, -4.03, 23.1, -0.267098, 0.111977, 0.000924881, 0.0000882056,
          -0.0331614)
NOTES = [dji_maker_note_ifd(), dji_maker_note_ifd(byte_order=">"), dji_maker_note_records()]
SPECS = [
    PhotoSpec(),
    PhotoSpec(dji_full=True, width=342, height=228, exif_width=5472, exif_height=3648,
              dewarp=DEWARP, calibrated_focal_px=3666.67, calibrated_center=(2736, 1824),
              rtk_flag=50, rtk_std=(0.01, 0.01, 0.02)),
    PhotoSpec(xmp_as_elements=True, lat=-33.4, lon=-70.6, focal_plane_res=(2898.5, 3)),
    PhotoSpec(xmp_gps=False, yaw=None, pitch=None, roll=None),
    # DJI's two maker note layouts, read where the XMP has no angles.
    PhotoSpec(xmp=False, model="FC300S", width=400, height=225, maker_note=NOTES[0]),
    PhotoSpec(yaw=None, pitch=None, roll=None, flight_yaw=None, maker_note=NOTES[2],
              dji_namespace="http://www.dji.com/drone-dji/1.0", orientation=6),
]
EXTENDED = xmp_packet(PhotoSpec(dewarp=DEWARP, extra_xmp={"SelfData": "x" * 3000}))
EXTENDED_PIECES = [s[4 + len(EXTENDED_XMP_HEADER):]
                   for s in extended_xmp_segments(EXTENDED, chunk=1000)]
PHOTOS = [photo_bytes(spec) for spec in SPECS] + [
    photo_bytes(PhotoSpec(), tiff=tiff_block(exif_ifds(PhotoSpec()), byte_order=">")),
    photo_bytes(SPECS[4], tiff=tiff_block(exif_ifds(SPECS[4]), byte_order=">")),
    # ExtendedXMP named by the main packet; a second whole packet after a cut one.
    photo_bytes(PhotoSpec(has_extended_xmp=extended_xmp_guid(EXTENDED),
                          extra_segments=tuple(extended_xmp_segments(EXTENDED, chunk=1000)))),
    photo_bytes(PhotoSpec(extra_segments=(app1(b"http://ns.adobe.com/xap/1.0/\x00"
                                               + xmp_packet(PhotoSpec())),)),
                xmp=xmp_packet(PhotoSpec())[:900]),
    jpeg(64, 48),
]
TIFFS = [tiff_block(exif_ifds(spec)) for spec in SPECS] + [
    tiff_block(exif_ifds(PhotoSpec()), byte_order=">"),
    tiff_block(exif_ifds(SPECS[4]), byte_order=">")]
PACKETS = [xmp_packet(spec) for spec in SPECS]
# Named, so that hypothesis reports a failing input without the bases' bytes.
BASES = {"photos": PHOTOS, "tiffs": TIFFS, "packets": PACKETS, "notes": NOTES,
         "pieces": EXTENDED_PIECES}

INTERESTING_16 = (0, 1, 2, 3, 4, 0x7F, 0xFF, 0x100, 0x7FFF, 0x8000, 0xFFFE, 0xFFFF)
INTERESTING_32 = (0, 1, 2, 4, 7, 8, 9, 0xFF, 0xFFFF, 0x10000, 0x7FFFFFFF, 0x80000000,
                  0xFFFFFFF8, 0xFFFFFFFE, 0xFFFFFFFF,
                  0x7F7FFFFF, 0xFF7FFFFF, 0x7F800000, 0x00000001)  # FLOATs: max, -max, inf, tiny
XML_PIECES = (
    BILLION_LAUGHS, '<!DOCTYPE x [<!ENTITY e SYSTEM "file:///etc/passwd">]>', "&e;", "&lol9;",
    "&#0;", "&#x110000;", "&amp;", "<![CDATA[", "]]>", "<!--", "-->", "<?xml version='1.0' "
    "encoding='utf-16'?>", "\x00", "\ufffe", "<", ">", '"', "'", "=", "/>", "</a>", "<a>",
    'drone-dji:GimbalYawDegree="nan"', 'drone-dji:AbsoluteAltitude="1e308"',
    'drone-dji:GpsLatitude="-91"', 'drone-dji:DewarpData="x;1,2,3,4,5,6,7,8,inf"',
    'xmlns:drone-dji="http://www.dji.com/drone-dji/1.0/"', "<rdf:li>", " " * 100)


def scan_start(data: bytes) -> int:
    """Where the pixels begin: mutations aim at the header before it."""
    sos = data.find(b"\xff\xda")
    if sos < 0 or sos + 4 > len(data):
        return len(data)
    return sos + 2 + struct.unpack(">H", data[sos + 2:sos + 4])[0]


@st.composite
def mutated(draw, bases):
    """A valid input from ``BASES[bases]`` with 1 to 8 random mutations."""
    data = bytearray(draw(st.sampled_from(BASES[bases])))
    for _ in range(draw(st.integers(1, 8))):
        end = max(min(scan_start(bytes(data)) + 16, len(data)), 1)
        op = draw(st.sampled_from(("flip", "byte", "int16", "int32", "truncate", "insert",
                                   "delete", "duplicate")))
        at = draw(st.integers(0, end - 1))
        if op == "flip" and data:
            data[at % len(data)] ^= 1 << draw(st.integers(0, 7))
        elif op == "byte" and data:
            data[at % len(data)] = draw(st.integers(0, 255))
        elif op == "int16":
            value = draw(st.sampled_from(INTERESTING_16) | st.integers(0, 0xFFFF))
            data[at:at + 2] = struct.pack(draw(st.sampled_from(("<H", ">H"))), value)
        elif op == "int32":
            value = draw(st.sampled_from(INTERESTING_32) | st.integers(0, 0xFFFFFFFF))
            data[at:at + 4] = struct.pack(draw(st.sampled_from(("<I", ">I"))), value)
        elif op == "truncate":
            del data[draw(st.integers(0, len(data))):]
        elif op == "insert":
            # A segment whose length field may lie about its payload.
            marker = draw(st.sampled_from((0xE1, 0xE2, 0xC0, 0xDA, 0xD9, 0xDB, 0xFF))
                          | st.integers(0, 255))
            payload = draw(st.sampled_from((b"Exif\x00\x00II*\x00", b"Exif\x00\x00MM\x00*",
                                            b"http://ns.adobe.com/xap/1.0/\x00", b""))) \
                + draw(st.binary(max_size=64))
            length = draw(st.sampled_from((len(payload) + 2,)) | st.integers(0, 0xFFFF))
            data[at:at] = bytes((0xFF, marker)) + struct.pack(">H", length) + payload
        elif op == "delete":
            del data[at:at + draw(st.integers(1, 64))]
        elif op == "duplicate":
            piece = bytes(data[at:at + draw(st.integers(1, 256))])
            spot = draw(st.integers(0, len(data)))
            data[spot:spot] = piece
    return bytes(data)


# Property values as they go wrong: not numbers, not finite, out of range.
ODD_VALUES = ("nan", "NaN", "inf", "-inf", "1e309", "-1e309", "1e308", "-1e308", "", " ", "+",
              "0x10", "1_000", "\u0663", "+-1", "1e-400", "95", "-181", "4e9", "2147483648",
              "2018;1,2,3,4,5,6,7,8,9", "2018;1,2,3,4,5,6,7,8,nan", ";;;", "9" * 400)


@st.composite
def odd_packets(draw):
    """A DJI packet (attributes or elements) with some values replaced."""
    spec = draw(st.sampled_from(SPECS))
    props = dji_properties(spec)
    for name in draw(st.lists(st.sampled_from(sorted(props) + ["GpsLongtitude", "GPSLatitude"]),
                              min_size=1, max_size=6)):
        props[name] = draw(st.sampled_from(ODD_VALUES) | st.text(max_size=30)
                           | st.floats().map(repr))
    return xmp_packet(spec, props)


xmp_inputs = st.one_of(
    mutated("packets"),
    odd_packets(),
    st.binary(max_size=2048),
    st.text(max_size=2048).map(lambda s: s.encode("utf-8", "surrogatepass")),
    st.tuples(st.sampled_from(PACKETS), st.lists(
        st.tuples(st.integers(0, 10 ** 6), st.sampled_from(XML_PIECES) | st.text(max_size=20)),
        min_size=1, max_size=6)).map(lambda pair: splice(*pair)),
)


def splice(packet: bytes, pieces) -> bytes:
    """``packet`` with text pieces inserted at the given places."""
    out = packet
    for at, piece in pieces:
        at %= len(out) + 1
        out = out[:at] + piece.encode("utf-8", "surrogatepass") + out[at:]
    return out


def assembled(pair) -> bytes:
    """A structurally valid JPEG around a (possibly broken) EXIF block and XMP
    packet, so that read_photo gets past the header to their contents."""
    tiff, packet = pair
    return photo_bytes(SPECS[0], tiff=tiff[:60000], xmp=packet[:5000])


photo_inputs = st.one_of(mutated("photos"),
                         st.tuples(mutated("tiffs"), xmp_inputs).map(assembled))


@pytest.fixture(scope="session")
def tried():
    """Inputs tried per parser, printed when the session ends."""
    counts = collections.Counter()
    yield counts
    total = sum(n for name, n in counts.items() if "(" not in name)
    if total:
        print("\nfuzz: %d inputs tried (%s)" % (
            total, ", ".join("%s %d" % kv for kv in sorted(counts.items()))))


@pytest.fixture(scope="module")
def scratch(tmp_path_factory):
    """One file, rewritten for each input."""
    return str(tmp_path_factory.mktemp("fuzz") / "DJI_0001.JPG")


def timed(call, *args):
    start = time.perf_counter()
    try:
        return call(*args)
    finally:
        assert time.perf_counter() - start < MAX_SECONDS


def assert_finite(meta: PhotoMetadata):
    for name, value in vars(meta).items():
        if isinstance(value, float):
            assert math.isfinite(value), name
    assert all(math.isfinite(v) for v in meta.dewarp or ())
    assert meta.ground_z is None or math.isfinite(meta.ground_z)
    assert all(isinstance(w, str) for w in meta.warnings)


@FUZZ
@given(data=mutated("photos"))
def test_jpeg_header_reader(data, scratch, tried):
    tried["jpeg"] += 1
    with open(scratch, "wb") as fh:
        fh.write(data)
    try:
        header = timed(read_header, scratch)
    except JpegError:
        tried["jpeg (refused)"] += 1
        return
    assert header.exif is None or isinstance(header.exif, bytes)
    assert header.xmp is None or isinstance(header.xmp, bytes)
    assert header.width is None or 0 < header.width <= 0xFFFF
    assert header.height is None or 0 < header.height <= 0xFFFF


@FUZZ
@given(block=mutated("tiffs"))
def test_exif_block_check(block, tried):
    tried["exif"] += 1
    warnings = []
    tags = timed(exif_tags, block, warnings)
    assert isinstance(tags, dict)
    assert all(isinstance(w, str) for w in warnings)


@FUZZ
@given(note=st.one_of(mutated("notes"), st.binary(max_size=512).map(lambda b: b"[" + b)),
       made_by_dji=st.booleans())
def test_dji_maker_note(note, made_by_dji, tried):
    tried["maker note"] += 1
    warnings = []
    found = timed(dji_maker_note, note, made_by_dji, warnings)
    assert all(isinstance(w, str) for w in warnings)
    if found is None:
        return
    assert isinstance(found, DjiMakerNote)
    for trio in (found.gimbal, found.flight, found.speed):
        assert trio is None or (len(trio) == 3 and all(math.isfinite(v) for v in trio))


@FUZZ
@given(pieces=st.lists(st.sampled_from(EXTENDED_PIECES) | mutated("pieces"), max_size=8),
       named=st.booleans())
def test_extended_xmp_join(pieces, named, tried):
    tried["extended xmp"] += 1
    warnings = []
    joined = timed(join_extended, pieces, extended_xmp_guid(EXTENDED) if named else None,
                   warnings)
    assert joined is None or (isinstance(joined, bytes) and len(joined) <= len(b"".join(pieces)))
    assert all(isinstance(w, str) for w in warnings)


@FUZZ
@given(packet=xmp_inputs)
def test_xmp_parser(packet, tried):
    tried["xmp"] += 1
    warnings = []
    try:
        props = timed(parse_xmp, packet, warnings)
    except XmpError:
        tried["xmp (refused)"] += 1
        return
    assert all(isinstance(k, str) and isinstance(v, str) for k, v in props.items())


@FUZZ
@given(data=photo_inputs)
def test_read_photo(data, scratch, tried):
    tried["read_photo"] += 1
    with open(scratch, "wb") as fh:
        fh.write(data)
    try:
        meta = timed(read_photo, scratch)
    except PhotoError as err:
        assert str(err).startswith("DJI_0001.JPG: ")
        tried["read_photo (refused)"] += 1
        return
    assert_finite(meta)
