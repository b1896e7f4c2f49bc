"""JPEG header reading: the segments before the first scan, never the pixels.

A JPEG file is a sequence of marker segments (``FF xx`` + a big-endian 16-bit
length that counts itself) up to the first Start Of Scan (``FF DA``), after
which the entropy-coded pixels follow.  Everything a drone writes about a
photo (EXIF, XMP, the frame size) sits before that first scan, so we read
the file's first bytes in one go (more only for a larger header), walk the
segments and stop there: a 20 MP photo costs a few tens of kilobytes of I/O,
plus the last bytes of the file to see whether it was copied whole.

Nothing read from the file is trusted: every length is checked against the
file's real size before it is used, and only regular files are opened for
reading (a named pipe called ``DJI_0001.JPG`` would block forever).
"""

import os
import re
import stat
from dataclasses import dataclass
from typing import Optional, Tuple

from ..errors import QT_TRANSLATE_NOOP, DirectGeoError

EXIF_HEADER = b"Exif\x00\x00"
XMP_HEADER = b"http://ns.adobe.com/xap/1.0/\x00"
# XMP part 3 (2016), 1.1.3.1: a packet too large for one APP1 continues in
# segments of this signature (then GUID, full length, offset: see core.xmp).
EXTENDED_XMP_HEADER = b"http://ns.adobe.com/xmp/extension/\x00"

# Start Of Frame markers that carry the image size (all but DHT C4, JPG C8, DAC CC).
_SOF_MARKERS = frozenset((0xC0, 0xC1, 0xC2, 0xC3, 0xC5, 0xC6, 0xC7,
                          0xC9, 0xCA, 0xCB, 0xCD, 0xCE, 0xCF))
# Markers without a length field: TEM and the restart markers RST0..7.
_STANDALONE = frozenset((0x01,) + tuple(range(0xD0, 0xD8)))
_SOS, _EOI, _APP1 = 0xDA, 0xD9, 0xE1

# A header is small; a file that makes us read more than this before its first
# scan, or walk more segments, is not a photo we want to trust (cameras write
# a few dozen segments of up to 64 KiB).
MAX_HEADER_BYTES = 4 * 1024 * 1024
MAX_SEGMENTS = 1000
# The first read: the whole header of every drone photo seen so far (DJI's
# EXIF with its thumbnail, XMP and MPF segments stay under 64 KiB).
_FIRST_READ = 64 * 1024
# End-of-image is looked for in this many bytes at the end of the file, after
# the zero padding some writers leave behind it.
_TAIL_BYTES = 64

_NOT_FILL = re.compile(b"[^\xff]")

# The flags of os.open: binary on Windows, and non-blocking so that opening a
# FIFO returns at once (it is then refused as not a regular file).
_OPEN_FLAGS = os.O_RDONLY | getattr(os, "O_BINARY", 0) | getattr(os, "O_NONBLOCK", 0)


class JpegError(DirectGeoError, ValueError):
    """The file is not a readable JPEG; the message says why."""


@dataclass(frozen=True)
class JpegHeader:
    """What the header segments of a JPEG hold that we use.

    ``exif`` is the TIFF structure of the first EXIF APP1 segment (from its
    byte-order mark on), ``xmp`` the first standard XMP packet, both ``None``
    when absent; ``width``/``height`` come from the frame header (SOFn).
    ``complete`` says whether the file ends with an end-of-image marker
    (``FF D9``, optionally followed by zero padding): ``False`` for a copy cut
    short inside its pixels, whose header is still whole.
    ``xmp_packets`` holds every standard XMP packet in file order (``xmp`` is
    the first: a later one may be whole where the first is cut short), and
    ``extended_xmp`` the payloads of the ExtendedXMP segments after their
    signature, unchecked (``core.xmp.join_extended`` checks and joins them).
    """

    exif: Optional[bytes]
    xmp: Optional[bytes]
    width: Optional[int]
    height: Optional[int]
    complete: bool = True
    xmp_packets: Tuple[bytes, ...] = ()
    extended_xmp: Tuple[bytes, ...] = ()


def read_header(path: str) -> JpegHeader:
    """Read the header segments of the JPEG at ``path``.

    Raises ``JpegError`` naming the reason when the file is not a regular
    file, is empty, is not a JPEG (PNG/TIFF/video renamed ``.JPG``), or is
    truncated or corrupt before its image data; ``OSError`` when it cannot be
    opened or read.
    """
    fd = os.open(path, _OPEN_FLAGS)
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise JpegError(QT_TRANSLATE_NOOP("core", "not a regular file"))
        return _parse(_FilePrefix(fd, info.st_size))
    finally:
        os.close(fd)


class _FilePrefix:
    """The first bytes of an open file, read on demand in large chunks."""

    def __init__(self, fd: int, size: int):
        self.fd = fd
        self.size = size
        self.data = b""

    def need(self, end: int) -> bool:
        """Make ``data`` hold at least the first ``end`` bytes; False when the
        file is shorter."""
        if end <= len(self.data):
            return True
        want = min(max(end, len(self.data) + _FIRST_READ), self.size)
        parts = [self.data]
        have = len(self.data)
        while have < want:
            chunk = os.read(self.fd, want - have)
            if not chunk:
                break
            parts.append(chunk)
            have += len(chunk)
        self.data = b"".join(parts)
        return have >= end

    def tail(self, n: int) -> bytes:
        """The last ``n`` bytes of the file (fewer when it is shorter)."""
        start = max(self.size - n, 0)
        if self.size <= len(self.data):
            return self.data[start:self.size]
        os.lseek(self.fd, start, os.SEEK_SET)
        return os.read(self.fd, self.size - start)


def _parse(src: _FilePrefix) -> JpegHeader:
    if not src.need(2):
        if not src.data:
            raise JpegError(QT_TRANSLATE_NOOP("core", "empty file"))
        raise JpegError(QT_TRANSLATE_NOOP("core", "file is too short to be a JPEG"))
    if src.data[:2] != b"\xff\xd8":
        src.need(12)
        raise JpegError(QT_TRANSLATE_NOOP("core", "not a JPEG file ({0})"), _sniff(src.data[:12]))
    exif = None
    packets, extended = [], []
    width = height = None
    pos = 2
    for _ in range(MAX_SEGMENTS):
        if not src.need(pos + 1):
            raise JpegError(QT_TRANSLATE_NOOP(
                "core", "truncated JPEG: the file ends before the image data"))
        if src.data[pos] != 0xFF:
            raise JpegError(QT_TRANSLATE_NOOP(
                "core", "corrupt JPEG: expected a marker, found byte 0x{0:02X}"), src.data[pos])
        pos = _skip_fill(src, pos + 1)
        marker = src.data[pos]
        pos += 1
        if marker in _STANDALONE:
            continue
        if marker == _EOI:
            raise JpegError(QT_TRANSLATE_NOOP(
                "core", "JPEG has no image data (end of image before the first scan)"))
        if not src.need(pos + 2):
            raise JpegError(QT_TRANSLATE_NOOP(
                "core", "truncated JPEG: the file ends inside a segment header"))
        length = (src.data[pos] << 8) | src.data[pos + 1]
        if length < 2:
            raise JpegError(QT_TRANSLATE_NOOP(
                "core", "corrupt JPEG: segment FF{0:02X} has an impossible length {1:d}"),
                marker, length)
        end = pos + length
        if end > src.size:
            raise JpegError(QT_TRANSLATE_NOOP(
                "core", "truncated JPEG: segment FF{0:02X} of {1:d} bytes runs past the end "
                        "of the file"), marker, length)
        if end > MAX_HEADER_BYTES:
            raise JpegError(QT_TRANSLATE_NOOP(
                "core", "JPEG header is larger than {0:d} bytes"), MAX_HEADER_BYTES)
        if marker == _SOS:
            if end >= src.size:
                raise JpegError(QT_TRANSLATE_NOOP(
                    "core", "truncated JPEG: the file ends before the image data"))
            break
        if marker in _SOF_MARKERS or marker == _APP1:
            if not src.need(end):
                raise JpegError(QT_TRANSLATE_NOOP(
                    "core", "truncated JPEG: the file ends inside segment FF{0:02X}"), marker)
            body = src.data[pos + 2:end]
            if marker in _SOF_MARKERS:
                if len(body) < 5:
                    raise JpegError(QT_TRANSLATE_NOOP("core",
                                                      "corrupt JPEG: frame header too short"))
                height = (body[1] << 8) | body[2]
                width = (body[3] << 8) | body[4]
            elif body.startswith(EXIF_HEADER):
                if exif is None:
                    exif = body[len(EXIF_HEADER):]
            elif body.startswith(XMP_HEADER):
                packets.append(body[len(XMP_HEADER):])
            elif body.startswith(EXTENDED_XMP_HEADER):
                extended.append(body[len(EXTENDED_XMP_HEADER):])
        pos = end
    else:
        raise JpegError(QT_TRANSLATE_NOOP(
            "core", "corrupt JPEG: more than {0:d} segments before the image data"), MAX_SEGMENTS)
    complete = src.tail(_TAIL_BYTES).rstrip(b"\x00").endswith(b"\xff\xd9")
    return JpegHeader(exif=exif, xmp=packets[0] if packets else None, width=width or None,
                      height=height or None, complete=complete, xmp_packets=tuple(packets),
                      extended_xmp=tuple(extended))


def _skip_fill(src: _FilePrefix, pos: int) -> int:
    """Where the marker code is: the first byte from ``pos`` on that is not
    one of the 0xFF fill bytes any number of which may precede it."""
    while True:
        found = _NOT_FILL.search(src.data, pos)
        if found:
            return found.start()
        pos = len(src.data)
        if pos > MAX_HEADER_BYTES:
            raise JpegError(QT_TRANSLATE_NOOP(
                "core", "JPEG header is larger than {0:d} bytes"), MAX_HEADER_BYTES)
        if not src.need(pos + 1):
            raise JpegError(QT_TRANSLATE_NOOP(
                "core", "truncated JPEG: the file ends before the image data"))


def _sniff(head: bytes) -> DirectGeoError:
    """A short name for what a non-JPEG file looks like, for error messages
    (an error's text, so that it is translated with the message)."""
    if head.startswith(b"\x89PNG"):
        return DirectGeoError(QT_TRANSLATE_NOOP("core", "looks like PNG"))
    if head[:4] in (b"II*\x00", b"MM\x00*"):
        return DirectGeoError(QT_TRANSLATE_NOOP("core", "looks like TIFF"))
    if head[4:8] == b"ftyp":
        return DirectGeoError(QT_TRANSLATE_NOOP("core",
                                                "looks like an ISO media file (video or HEIF)"))
    if head.startswith(b"RIFF"):
        return DirectGeoError(QT_TRANSLATE_NOOP("core", "looks like RIFF (AVI/WebP)"))
    if head.startswith(b"GIF8"):
        return DirectGeoError(QT_TRANSLATE_NOOP("core", "looks like GIF"))
    return DirectGeoError(QT_TRANSLATE_NOOP("core", "starts with bytes {0}"), head[:4].hex(" "))
