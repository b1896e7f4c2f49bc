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
what it affects with a warning; nothing read from the block is trusted.
"""

import io
import struct
from typing import Dict, List, Optional, Tuple

import exifread

# TIFF field types and their value sizes in bytes (13 is IFD, an offset).
_BYTE, _ASCII, _SHORT, _LONG, _RATIONAL, _UNDEFINED, _IFD = 1, 2, 3, 4, 5, 7, 13
_TYPE_SIZE = (0, 1, 1, 2, 4, 8, 1, 1, 2, 4, 8, 4, 8, 4)
_TYPE_NAMES = {_BYTE: "BYTE", _ASCII: "ASCII", _SHORT: "SHORT", _LONG: "LONG",
               _RATIONAL: "RATIONAL", _UNDEFINED: "UNDEFINED"}

_EXIF_POINTER, _GPS_POINTER = 0x8769, 0x8825

# The entries read, per IFD: name (for warnings) and the field types EXIF
# allows for it.  An entry of another type is dropped, so exifread only ever
# decodes text, small integers and rationals.
_TEXT = (_ASCII,)
_INTEGER = (_SHORT, _LONG)
_RATIO = (_RATIONAL,)
_WANTED = {
    "IFD0": {0x0100: ("ImageWidth", _INTEGER), 0x0101: ("ImageLength", _INTEGER),
             0x010F: ("Make", _TEXT), 0x0110: ("Model", _TEXT),
             0x0132: ("DateTime", _TEXT)},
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


def exif_tags(block: bytes, warnings: List[str]) -> dict:
    """exifread's tags (``"Image Make"``, ``"EXIF FocalLength"``,
    ``"GPS GPSLatitude"``, …) of the entries DirectGeo reads from an EXIF TIFF
    block; ``{}`` when there is nothing usable.  Each defect of the block
    appends a line to ``warnings``."""
    compact = compact_block(block, warnings)
    if compact is None:
        return {}
    try:
        return exifread.process_file(io.BytesIO(compact), details=False)
    except Exception as err:  # a safety net: exifread versions differ, the block is checked
        warnings.append("EXIF block unreadable (%s)" % err.__class__.__name__)
        return {}


def compact_block(block: bytes, warnings: List[str]) -> Optional[bytes]:
    """A minimal TIFF block (same byte order) holding only the wanted, valid
    entries of IFD0, the EXIF IFD and the GPS IFD of ``block``; ``None`` with
    a warning when the block has no usable IFD0."""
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
    for tag, name in ((_EXIF_POINTER, "EXIF"), (_GPS_POINTER, "GPS")):
        offset = pointers.get(tag)
        if offset is None:
            continue
        if offset in visited:
            warnings.append("EXIF block: %s points back to %s; ignored"
                            % (_LABELS[name], _LABELS[visited[offset]]))
            continue
        visited[offset] = name
        entries, _ = _read_ifd(block, order, offset, name, warnings)
        if entries:
            subs[name] = entries
    return _write_block(order, ifd0, subs.get("EXIF", []), subs.get("GPS", []))


def _read_ifd(block: bytes, order: str, offset: int, name: str,
              warnings: List[str]) -> Tuple[Optional[List[_Entry]], Dict[int, int]]:
    """The wanted entries of the IFD at ``offset`` and, for IFD0, its
    sub-IFD pointers ``{tag: offset}``; (None, {}) with a warning when the
    IFD itself lies outside the block."""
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
    wanted = _WANTED[name]
    pointer_tags = _POINTER_NAMES if name == "IFD0" else {}
    # The tags alone first (one unpack for the whole table); then only the
    # few entries read are unpacked in full.
    tags = struct.unpack_from(order + "H10x" * count, block, table)
    entries: Dict[int, _Entry] = {}
    pointers: Dict[int, int] = {}
    for i, tag in enumerate(tags):
        if tag not in wanted and tag not in pointer_tags:
            continue
        kind, values, raw = struct.unpack_from(order + "HI4s", block, table + 12 * i + 2)
        if tag in pointer_tags:
            if kind in (_LONG, _IFD) and values == 1:
                pointers.setdefault(tag, struct.unpack(order + "I", raw)[0])
            else:
                warnings.append("EXIF %s pointer is malformed" % pointer_tags[tag])
        elif tag not in entries:
            label, kinds = wanted[tag]
            entry = _checked_entry(block, order, tag, kind, values, raw, kinds)
            if isinstance(entry, str):
                warnings.append("EXIF %s dropped: %s" % (label, entry))
            else:
                entries[tag] = entry
    return list(entries.values()), pointers


def _checked_entry(block: bytes, order: str, tag: int, kind: int, count: int, raw: bytes,
                   kinds: Tuple[int, ...]):
    """The entry with its value bytes, or the reason it cannot be used."""
    if kind not in kinds:
        expected = " or ".join(_TYPE_NAMES[k] for k in kinds)
        if 0 < kind < len(_TYPE_SIZE):
            return "field type %d instead of %s" % (kind, expected)
        return "unknown field type %d instead of %s" % (kind, expected)
    if count == 0:
        return "no value"
    if kind != _ASCII and count > MAX_NUMERIC_VALUES:
        return "%d values" % count
    size = count * _TYPE_SIZE[kind]
    if size <= 4:
        value = raw[:size]
    else:
        start = struct.unpack(order + "I", raw)[0]
        if start + size > len(block):
            return "its %d bytes at offset %d run past the %d-byte block" % (size, start,
                                                                             len(block))
        value = block[start:start + size]
    if kind == _ASCII:
        try:
            value.split(b"\x00", 1)[0].decode("utf-8")
        except UnicodeDecodeError:
            return "its text is not UTF-8"
    return (tag, kind, count, value)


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
