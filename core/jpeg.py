"""JPEG header reading: the segments before the first scan, never the pixels.

A JPEG file is a sequence of marker segments (``FF xx`` + a big-endian 16-bit
length that counts itself) up to the first Start Of Scan (``FF DA``), after
which the entropy-coded pixels follow.  Everything a drone writes about a
photo (EXIF, XMP, the frame size) sits before that first scan, so we read
segment by segment and stop there: a 20 MP photo costs a few kilobytes of I/O.

Nothing read from the file is trusted: every length is checked against the
file's real size before it is used.
"""

from dataclasses import dataclass
import os
import struct
from typing import BinaryIO, Optional

EXIF_HEADER = b"Exif\x00\x00"
XMP_HEADER = b"http://ns.adobe.com/xap/1.0/\x00"

# Start Of Frame markers that carry the image size (all but DHT C4, JPG C8, DAC CC).
_SOF_MARKERS = frozenset((0xC0, 0xC1, 0xC2, 0xC3, 0xC5, 0xC6, 0xC7,
                          0xC9, 0xCA, 0xCB, 0xCD, 0xCE, 0xCF))
# Markers without a length field: TEM and the restart markers RST0..7.
_STANDALONE = frozenset((0x01,) + tuple(range(0xD0, 0xD8)))
_SOS, _EOI, _APP1 = 0xDA, 0xD9, 0xE1

# A header is small; a file that makes us read more than this before its first
# scan is not a photo we want to trust (64 KiB segments, a handful of them).
MAX_HEADER_BYTES = 4 * 1024 * 1024


class JpegError(ValueError):
    """The file is not a readable JPEG; the message says why."""


@dataclass(frozen=True)
class JpegHeader:
    """What the header segments of a JPEG hold that we use.

    ``exif`` is the TIFF structure of the first EXIF APP1 segment (from its
    byte-order mark on), ``xmp`` the first standard XMP packet, both ``None``
    when absent; ``width``/``height`` come from the frame header (SOFn).
    """

    exif: Optional[bytes]
    xmp: Optional[bytes]
    width: Optional[int]
    height: Optional[int]


def read_header(path: str) -> JpegHeader:
    """Read the header segments of the JPEG at ``path``.

    Raises ``JpegError`` naming the reason when the file is empty, is not a
    JPEG (PNG/TIFF/video renamed ``.JPG``), or is truncated or corrupt before
    its first scan; ``OSError`` when it cannot be opened.
    """
    with open(path, "rb") as fh:
        size = os.fstat(fh.fileno()).st_size
        return _read_header(fh, size)


def _read_header(fh: BinaryIO, size: int) -> JpegHeader:
    start = fh.read(2)
    if len(start) < 2:
        raise JpegError("empty file" if not start else "file is too short to be a JPEG")
    if start != b"\xff\xd8":
        raise JpegError("not a JPEG file (%s)" % _sniff(start + fh.read(10)))
    exif = xmp = None
    width = height = None
    pos = 2
    while True:
        marker = _next_marker(fh)
        if marker is None:
            raise JpegError("truncated JPEG: the file ends before the image data")
        if marker in _STANDALONE:
            continue
        if marker == _EOI:
            raise JpegError("JPEG has no image data (end of image before the first scan)")
        raw = fh.read(2)
        if len(raw) < 2:
            raise JpegError("truncated JPEG: the file ends inside a segment header")
        length = struct.unpack(">H", raw)[0]
        pos = fh.tell()
        if length < 2:
            raise JpegError("corrupt JPEG: segment FF%02X has an impossible length %d"
                            % (marker, length))
        if pos + length - 2 > size:
            raise JpegError("truncated JPEG: segment FF%02X of %d bytes runs past the end "
                            "of the file" % (marker, length))
        if pos > MAX_HEADER_BYTES:
            raise JpegError("JPEG header is larger than %d bytes" % MAX_HEADER_BYTES)
        if marker == _SOS:
            break
        if marker in _SOF_MARKERS:
            body = fh.read(length - 2)
            if len(body) < 5:
                raise JpegError("corrupt JPEG: frame header too short")
            height, width = struct.unpack(">HH", body[1:5])
        elif marker == _APP1 and (exif is None or xmp is None):
            body = fh.read(length - 2)
            if exif is None and body.startswith(EXIF_HEADER):
                exif = body[len(EXIF_HEADER):]
            elif xmp is None and body.startswith(XMP_HEADER):
                xmp = body[len(XMP_HEADER):]
        else:
            fh.seek(length - 2, os.SEEK_CUR)
    return JpegHeader(exif=exif, xmp=xmp, width=width or None, height=height or None)


def _next_marker(fh: BinaryIO) -> Optional[int]:
    """The next marker code, skipping fill bytes; None at end of file."""
    byte = fh.read(1)
    if not byte:
        return None
    if byte != b"\xff":
        raise JpegError("corrupt JPEG: expected a marker, found byte 0x%02X" % byte[0])
    while byte == b"\xff":  # any number of 0xFF fill bytes may precede a marker
        byte = fh.read(1)
    if not byte:
        return None
    return byte[0]


def _sniff(head: bytes) -> str:
    """A short name for what a non-JPEG file looks like, for error messages."""
    if head.startswith(b"\x89PNG"):
        return "looks like PNG"
    if head[:4] in (b"II*\x00", b"MM\x00*"):
        return "looks like TIFF"
    if head[4:8] == b"ftyp":
        return "looks like an ISO media file (video or HEIF)"
    if head.startswith(b"RIFF"):
        return "looks like RIFF (AVI/WebP)"
    if head.startswith(b"GIF8"):
        return "looks like GIF"
    return "starts with bytes %s" % head[:4].hex(" ")
