"""EXIF blocks: checked and cut down to the tags DirectGeo reads, then
decoded by exifread.

An EXIF block is a small TIFF file: a byte-order mark (``II`` little-endian,
``MM`` big-endian), then image file directories (IFDs) of 12-byte entries
(tag, type, value count, the value itself when it fits in 4 bytes, else its
offset) that point at their values and at each other.  exifread follows
those offsets as written: it walks IFD chains, recurses into sub-IFDs and
reads up to 999 values per entry with a seek and a read each, so a crafted
64 kB block keeps it busy for seconds, and a real DJI block (fifty tags, a
maker note, a thumbnail) costs it a millisecond.

So the block is walked here first: IFD0 and its EXIF and GPS sub-IFDs only,
without recursion, every offset and count checked against the block.  The
entries DirectGeo uses are copied, values and all, into a new compact TIFF
block in the same byte order, and exifread (``details=False``) decodes that:
a structure it cannot loop in, with twenty short entries.  A defect drops
what it affects with a warning; nothing read from the block is trusted.  A
value whose offset points into the TIFF header or into the table of its own
IFD is dropped as exiftool drops it ("Suspicious offset"): what it reads
there is the table, not a value.

DJI's maker note (EXIF tag 0x927C) is read here too, without exifread, for
the photos whose XMP packet is missing (older cameras, copies re-saved by a
tool that strips XMP).  Two layouts exist, as exiftool reads them
(``Image::ExifTool::DJI``):

- the older one (the Phantom 3 and other early DJI cameras): an IFD without a TIFF
  header, little-endian whatever the EXIF block's byte order (the Phantom 3
  photo of ``../shared/data/p3-makernote`` has a big-endian block), entries
  0x03–0x05 SpeedX/Y/Z (m/s) and 0x06–0x08 aircraft Pitch/Yaw/Roll,
  0x09–0x0B CameraPitch/Yaw/Roll (degrees), each one FLOAT (type 11) held in
  its entry;
- the newer one (the Zenmuse P1 and other recent cameras): ``[name:value]`` records
  one after the other, starting with ``[ae_dbg_info:``; the records
  ``GimbalDegree(Y,P,R)`` and ``FlightDegree(Y,P,R)`` hold yaw, pitch and
  roll in tenths of a degree as ASCII integers (``-5,-899,0``).
"""

import io
import math
import re
import struct
from dataclasses import dataclass
from typing import Dict, List, Optional, Tuple

import exifread

# TIFF field types and their value sizes in bytes (13 is IFD, an offset).
_BYTE, _ASCII, _SHORT, _LONG, _RATIONAL, _UNDEFINED, _FLOAT, _IFD = 1, 2, 3, 4, 5, 7, 11, 13
_TYPE_SIZE = (0, 1, 1, 2, 4, 8, 1, 1, 2, 4, 8, 4, 8, 4)
_TYPE_NAMES = {_BYTE: "BYTE", _ASCII: "ASCII", _SHORT: "SHORT", _LONG: "LONG",
               _RATIONAL: "RATIONAL", _UNDEFINED: "UNDEFINED"}

_EXIF_POINTER, _GPS_POINTER = 0x8769, 0x8825
_MAKER_NOTE = 0x927C

# The entries read, per IFD: name (for warnings) and the field types EXIF
# allows for it.  An entry of another type is dropped, so exifread only ever
# decodes text, small integers and rationals.
_TEXT = (_ASCII,)
_INTEGER = (_SHORT, _LONG)
_RATIO = (_RATIONAL,)
_WANTED = {
    "IFD0": {0x0100: ("ImageWidth", _INTEGER), 0x0101: ("ImageLength", _INTEGER),
             0x010F: ("Make", _TEXT), 0x0110: ("Model", _TEXT),
             0x0112: ("Orientation", (_SHORT,)), 0x0132: ("DateTime", _TEXT)},
    "EXIF": {0x9003: ("DateTimeOriginal", _TEXT), 0x9291: ("SubSecTimeOriginal", _TEXT),
             0x920A: ("FocalLength", _RATIO), 0xA002: ("ExifImageWidth", _INTEGER),
             0xA003: ("ExifImageLength", _INTEGER),
             0xA20E: ("FocalPlaneXResolution", _RATIO),
             0xA210: ("FocalPlaneResolutionUnit", (_SHORT,)),
             0xA405: ("FocalLengthIn35mmFilm", _INTEGER)},
    "GPS": {0x0001: ("GPSLatitudeRef", _TEXT), 0x0002: ("GPSLatitude", _RATIO),
            0x0003: ("GPSLongitudeRef", _TEXT), 0x0004: ("GPSLongitude", _RATIO),
            0x0005: ("GPSAltitudeRef", (_BYTE, _UNDEFINED)), 0x0006: ("GPSAltitude", _RATIO)},
}
_POINTER_NAMES = {_EXIF_POINTER: "ExifOffset", _GPS_POINTER: "GPSInfo"}
_LABELS = {"IFD0": "IFD0", "EXIF": "the EXIF IFD", "GPS": "the GPS IFD"}

# Every numeric tag read holds one value, or three (GPS degrees, minutes,
# seconds); more than this is a corrupt count, whatever the block holds.
# Text is bounded by the block (64 kB) and read by exifread in one piece.
MAX_NUMERIC_VALUES = 16

# (tag, type, count, value bytes in the block's byte order)
_Entry = Tuple[int, int, int, bytes]

# DJI's older maker note: tag -> exiftool's name (Image::ExifTool::DJI::Main).
_DJI_IFD_TAGS = {0x03: "SpeedX", 0x04: "SpeedY", 0x05: "SpeedZ", 0x06: "Pitch", 0x07: "Yaw",
                 0x08: "Roll", 0x09: "CameraPitch", 0x0A: "CameraYaw", 0x0B: "CameraRoll"}
# DJI writes eleven entries; more than this is not its maker note.
MAX_MAKER_NOTE_ENTRIES = 64
# The newer layout: a record is "[name:value]"; names DirectGeo reads, and
# how many records are walked at most (a P1 note has fifteen).
_DJI_RECORDS = {b"GimbalDegree(Y,P,R)": "gimbal", b"FlightDegree(Y,P,R)": "flight"}
MAX_MAKER_NOTE_RECORDS = 4096
# Three ASCII integers (tenths of a degree), then the record's NUL padding.
_TENTHS = re.compile(rb"([+-]?[0-9]{1,7}),([+-]?[0-9]{1,7}),([+-]?[0-9]{1,7})\x00*")

DJI_LAYOUT_IFD = "maker note IFD"          # the older layout (CameraPitch, …)
DJI_LAYOUT_RECORDS = "maker note records"  # the newer one (GimbalDegree, …)


@dataclass(frozen=True)
class DjiMakerNote:
    """What DJI's EXIF maker note says about the camera's attitude.

    ``gimbal`` and ``flight`` are (yaw, pitch, roll) in degrees as DJI
    defines them (the XMP ``Gimbal*Degree``/``Flight*Degree`` convention),
    ``speed`` (SpeedX, SpeedY, SpeedZ) in m/s, each ``None`` unless all three
    values are there and finite.  ``layout`` is ``DJI_LAYOUT_IFD`` or
    ``DJI_LAYOUT_RECORDS``.  The values are not range-checked here.
    """

    layout: str
    gimbal: Optional[Tuple[float, float, float]] = None
    flight: Optional[Tuple[float, float, float]] = None
    speed: Optional[Tuple[float, float, float]] = None


@dataclass(frozen=True)
class ExifContents:
    """An EXIF block as DirectGeo reads it: exifread's tags (see
    ``exif_tags``) and the bytes of its maker note (checked against the
    block, not yet read: most photos carry their angles in XMP)."""

    tags: dict
    maker_note: Optional[bytes] = None
    made_by_dji: bool = False

    def dji(self, warnings: List[str]) -> Optional[DjiMakerNote]:
        """DJI's maker note (``dji_maker_note``), ``None`` when there is none
        or it says nothing DirectGeo uses; its defects go to ``warnings``."""
        if self.maker_note is None:
            return None
        return dji_maker_note(self.maker_note, self.made_by_dji, warnings)


@dataclass(frozen=True)
class _Walk:
    order: str
    ifd0: List[_Entry]
    exif: List[_Entry]
    gps: List[_Entry]
    maker_note: Optional[bytes]


def exif_tags(block: bytes, warnings: List[str]) -> dict:
    """exifread's tags (``"Image Make"``, ``"EXIF FocalLength"``,
    ``"GPS GPSLatitude"``, …) of the entries DirectGeo reads from an EXIF TIFF
    block; ``{}`` when there is nothing usable.  Each defect of the block
    appends a line to ``warnings``."""
    return read_exif(block, warnings).tags


def read_exif(block: bytes, warnings: List[str]) -> ExifContents:
    """The tags DirectGeo reads from an EXIF TIFF block and its maker note;
    each defect of the block appends a line to ``warnings``."""
    walk = _walk(block, warnings)
    if walk is None:
        return ExifContents({})
    try:
        tags = exifread.process_file(io.BytesIO(_write_block(walk.order, walk.ifd0, walk.exif,
                                                             walk.gps)), details=False)
    except Exception as err:  # a safety net: exifread versions differ, the block is checked
        warnings.append("EXIF block unreadable (%s)" % err.__class__.__name__)
        tags = {}
    make = next((value for tag, _, _, value in walk.ifd0 if tag == 0x010F), b"")
    return ExifContents(tags, walk.maker_note, make.split(b"\x00", 1)[0].strip() == b"DJI")


def compact_block(block: bytes, warnings: List[str]) -> Optional[bytes]:
    """A minimal TIFF block (same byte order) holding only the wanted, valid
    entries of IFD0, the EXIF IFD and the GPS IFD of ``block``; ``None`` with
    a warning when the block has no usable IFD0."""
    walk = _walk(block, warnings)
    return None if walk is None else _write_block(walk.order, walk.ifd0, walk.exif, walk.gps)


def _walk(block: bytes, warnings: List[str]) -> Optional[_Walk]:
    """The wanted, valid entries of IFD0, the EXIF and GPS IFDs and the
    maker note's bytes; ``None`` with a warning when there is no usable IFD0."""
    n = len(block)
    if n < 8 or block[:4] not in (b"II*\x00", b"MM\x00*"):
        warnings.append("EXIF block is not a TIFF structure")
        return None
    order = "<" if block[0] == 0x49 else ">"
    ifd0_offset = struct.unpack_from(order + "I", block, 4)[0]
    ifd0, pointers = _read_ifd(block, order, ifd0_offset, "IFD0", warnings)
    if ifd0 is None:
        return None
    visited = {ifd0_offset: "IFD0"}
    subs = {}
    maker_note = None
    for tag, name in ((_EXIF_POINTER, "EXIF"), (_GPS_POINTER, "GPS")):
        offset = pointers.get(tag)
        if offset is None:
            continue
        if offset in visited:
            warnings.append("EXIF block: %s points back to %s; ignored"
                            % (_LABELS[name], _LABELS[visited[offset]]))
            continue
        visited[offset] = name
        entries, found = _read_ifd(block, order, offset, name, warnings)
        if entries:
            subs[name] = entries
        if name == "EXIF":
            maker_note = found.get(_MAKER_NOTE)
    return _Walk(order, ifd0, subs.get("EXIF", []), subs.get("GPS", []), maker_note)


def _read_ifd(block: bytes, order: str, offset: int, name: str,
              warnings: List[str]) -> Tuple[Optional[List[_Entry]], dict]:
    """The wanted entries of the IFD at ``offset`` and what it points at:
    for IFD0 its sub-IFD pointers ``{tag: offset}``, for the EXIF IFD the
    maker note's bytes ``{0x927C: bytes}``; (None, {}) with a warning when
    the IFD itself lies outside the block."""
    n = len(block)
    if offset < 8 or offset + 2 > n:
        warnings.append("EXIF block: %s at offset %d is outside its %d bytes"
                        % (_LABELS[name], offset, n))
        return None, {}
    count = struct.unpack_from(order + "H", block, offset)[0]
    table = offset + 2
    if table + 12 * count > n:
        warnings.append("EXIF block: %s claims %d entries, more than the block holds"
                        % (_LABELS[name], count))
        return None, {}
    # The table as exiftool bounds it for "Suspicious offset": the count and
    # the entries, not the next-IFD offset (which some writers leave out: the
    # values of the Phantom 4 RTK's GPS IFD start right after its entries).
    own = (offset, table + 12 * count, _LABELS[name])
    wanted = _WANTED[name]
    pointer_tags = _POINTER_NAMES if name == "IFD0" else {}
    maker_note_tag = _MAKER_NOTE if name == "EXIF" else None
    # The tags alone first (one unpack for the whole table); then only the
    # few entries read are unpacked in full.
    tags = struct.unpack_from(order + "H10x" * count, block, table)
    entries: Dict[int, _Entry] = {}
    found: dict = {}
    for i, tag in enumerate(tags):
        if tag not in wanted and tag not in pointer_tags and tag != maker_note_tag:
            continue
        kind, values, raw = struct.unpack_from(order + "HI4s", block, table + 12 * i + 2)
        if tag in pointer_tags:
            if kind in (_LONG, _IFD) and values == 1:
                found.setdefault(tag, struct.unpack(order + "I", raw)[0])
            else:
                warnings.append("EXIF %s pointer is malformed" % pointer_tags[tag])
        elif tag == maker_note_tag:
            if tag not in found:
                note = _value_bytes(block, order, kind, values, raw, (_UNDEFINED, _BYTE), own)
                if isinstance(note, str):
                    warnings.append("EXIF MakerNote dropped: %s" % note)
                else:
                    found[tag] = note
        elif tag not in entries:
            label, kinds = wanted[tag]
            entry = _checked_entry(block, order, tag, kind, values, raw, kinds, own)
            if isinstance(entry, str):
                warnings.append("EXIF %s dropped: %s" % (label, entry))
            else:
                entries[tag] = entry
    return list(entries.values()), found


def _value_bytes(block: bytes, order: str, kind: int, count: int, raw: bytes,
                 kinds: Tuple[int, ...], own: Tuple[int, int, str]):
    """The value bytes of an entry (any count, bounded by the block), or the
    reason they cannot be used.  ``own`` is (start, end, label) of the IFD
    table the entry is in."""
    if kind not in kinds:
        expected = " or ".join(_TYPE_NAMES[k] for k in kinds)
        if 0 < kind < len(_TYPE_SIZE):
            return "field type %d instead of %s" % (kind, expected)
        return "unknown field type %d instead of %s" % (kind, expected)
    if count == 0:
        return "no value"
    size = count * _TYPE_SIZE[kind]
    if size <= 4:
        return raw[:size]
    start = struct.unpack(order + "I", raw)[0]
    if start + size > len(block):
        return "its %d bytes at offset %d run past the %d-byte block" % (size, start,
                                                                         len(block))
    if start < 8:
        return "suspicious offset %d, inside the TIFF header" % start
    if start < own[1] and start + size > own[0]:
        return "suspicious offset %d, inside the table of %s" % (start, own[2])
    return block[start:start + size]


def _checked_entry(block: bytes, order: str, tag: int, kind: int, count: int, raw: bytes,
                   kinds: Tuple[int, ...], own: Tuple[int, int, str]):
    """The entry with its value bytes, or the reason it cannot be used."""
    if kind in kinds and kind != _ASCII and count > MAX_NUMERIC_VALUES:
        return "%d values" % count
    value = _value_bytes(block, order, kind, count, raw, kinds, own)
    if isinstance(value, str):
        return value
    if kind == _ASCII:
        try:
            value.split(b"\x00", 1)[0].decode("utf-8")
        except UnicodeDecodeError:
            return "its text is not UTF-8"
    return (tag, kind, count, value)


def dji_maker_note(note: bytes, made_by_dji: bool,
                   warnings: List[str]) -> Optional[DjiMakerNote]:
    """DJI's maker note (see the module docstring) from the bytes of EXIF tag
    0x927C; ``None`` when it is in neither layout or holds nothing usable.
    The IFD layout is read only when IFD0's Make is DJI (``made_by_dji``), as
    exiftool does; the record layout is recognised by its first bytes.  Each
    defect appends a line to ``warnings``."""
    if note.startswith(b"["):
        return _dji_records(note, warnings)
    # exiftool's condition for the IFD layout: DJI's Make, and not one of the
    # other maker notes DJI cameras write ("DJI…", "…@AMBA"), unread here.
    if made_by_dji and not (note.startswith(b"DJI") or note[3:8] == b"@AMBA"):
        return _dji_ifd(note, warnings)
    return None


def _dji_ifd(note: bytes, warnings: List[str]) -> Optional[DjiMakerNote]:
    # exiftool reads this IFD with ByteOrder 'Unknown', i.e. the order in
    # which its entry count fits: DJI writes it little-endian, also inside a
    # big-endian block (the Phantom 3's).
    for order in ("<", ">"):
        count = struct.unpack_from(order + "H", note, 0)[0] if len(note) >= 2 else 0
        if 0 < count <= MAX_MAKER_NOTE_ENTRIES and 2 + 12 * count <= len(note):
            break
    else:
        warnings.append("DJI maker note is not a readable IFD; ignored")
        return None
    values: Dict[str, float] = {}
    for i in range(count):
        tag, kind, n, raw = struct.unpack_from(order + "HHI4s", note, 2 + 12 * i)
        name = _DJI_IFD_TAGS.get(tag)
        if name is None or name in values:
            continue
        if kind != _FLOAT or n != 1:
            warnings.append("DJI maker note %s dropped: field type %d, %d values instead of "
                            "one FLOAT" % (name, kind, n))
            continue
        value = _float32(struct.unpack(order + "f", raw)[0])
        if value is None:
            warnings.append("DJI maker note %s is not a number; dropped" % name)
            continue
        values[name] = value

    def three(*names):
        present = [values.get(name) for name in names]
        return tuple(present) if all(v is not None for v in present) else None

    found = DjiMakerNote(DJI_LAYOUT_IFD, gimbal=three("CameraYaw", "CameraPitch", "CameraRoll"),
                         flight=three("Yaw", "Pitch", "Roll"),
                         speed=three("SpeedX", "SpeedY", "SpeedZ"))
    return found if (found.gimbal or found.flight or found.speed) else None


def _float32(value: float) -> Optional[float]:
    """A FLOAT as the decimal its writer meant: the shortest decimal that is
    the same 32-bit float (-75.1, not -75.0999984741211), None if not finite."""
    if not math.isfinite(value):
        return None
    packed = struct.pack("<f", value)
    for digits in range(1, 10):
        short = float("%.*g" % (digits, value))
        try:
            if struct.pack("<f", short) == packed:
                return short
        except OverflowError:  # rounded up past the largest FLOAT
            continue
    return value


def _dji_records(note: bytes, warnings: List[str]) -> Optional[DjiMakerNote]:
    # As exiftool's ProcessDJIInfo: "[name:value]" records one after the
    # other; a record ends where "][" starts the next one (or at the last
    # "]").  Binary values may hold those bytes too: then a record is cut
    # short, and the walk goes on from there, reading only the names it knows.
    found: Dict[str, Tuple[float, float, float]] = {}
    pos, end_of_note = 0, note.rfind(b"]")
    for _ in range(MAX_MAKER_NOTE_RECORDS):
        if pos >= end_of_note or note[pos:pos + 1] != b"[":
            break
        end = note.find(b"][", pos + 1, end_of_note + 1)
        if end < 0:
            end = end_of_note
        name, colon, value = note[pos + 1:end].partition(b":")
        key = _DJI_RECORDS.get(name) if colon else None
        if key is not None and key not in found:
            match = _TENTHS.fullmatch(value)
            if match:
                found[key] = tuple(int(v) / 10.0 for v in match.groups())
            else:
                warnings.append("DJI maker note %s is malformed: %r"
                                % (name.decode("ascii"), value[:40]))
        pos = end + 1
    if not found:
        return None
    return DjiMakerNote(DJI_LAYOUT_RECORDS, gimbal=found.get("gimbal"),
                        flight=found.get("flight"))


def _write_block(order: str, ifd0: List[_Entry], exif: List[_Entry],
                 gps: List[_Entry]) -> bytes:
    """A TIFF block: header, IFD0 (with pointers to the non-empty EXIF and
    GPS IFDs), the EXIF IFD, the GPS IFD, then the values that do not fit in
    their entries."""
    subs = [(tag, entries) for tag, entries in ((_EXIF_POINTER, exif), (_GPS_POINTER, gps))
            if entries]
    tables = [list(ifd0)] + [entries for _, entries in subs]
    pos = 8 + 2 + 12 * (len(ifd0) + len(subs)) + 4
    for tag, entries in subs:
        tables[0].append((tag, _LONG, 1, struct.pack(order + "I", pos)))
        pos += 2 + 12 * len(entries) + 4
    entry_format = order + "HHI4s"
    out = [b"II*\x00\x08\x00\x00\x00" if order == "<" else b"MM\x00*\x00\x00\x00\x08"]
    data = []
    for entries in tables:
        out.append(struct.pack(order + "H", len(entries)))
        for tag, kind, count, value in entries:
            if len(value) > 4:
                data.append(value + b"\x00" * (len(value) & 1))  # values start on a word
                value = struct.pack(order + "I", pos)
                pos += len(data[-1])
            out.append(struct.pack(entry_format, tag, kind, count, value))
        out.append(b"\x00\x00\x00\x00")  # no next IFD
    return b"".join(out + data)
