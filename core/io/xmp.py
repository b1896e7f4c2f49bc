"""XMP packet parsing, safe for untrusted photos.

DJI writes its flight and camera data into the XMP packet of APP1 as
properties of the ``drone-dji`` namespace, usually as attributes of
``rdf:Description`` and, in some firmware, as child elements.  Both forms are
read.  The packet comes from files of unknown origin, so the parser (expat)
refuses any document type declaration: no entity is ever declared, expanded
or loaded from outside ("billion laughs", external entities), and a packet
that tries is rejected as a whole.

A packet too large for one APP1 segment continues in ExtendedXMP segments
(XMP Specification Part 3, 2016, 1.1.3.1): each carries the GUID the main
packet names in ``xmpNote:HasExtendedXMP``, the full length of the extended
packet and the offset of its piece.  ``join_extended`` puts the pieces back
together, every length and offset checked, and the result is parsed as a
packet of its own.

XMP in JPEG is UTF-8.  A packet with bytes that are not (a Latin-1 model
name) or with control characters XML forbids (stray NULs) is read a second
time with those bytes replaced or dropped, with a warning, so that one bad
byte in an unused property does not cost the photo its angles.
"""

import re
import struct
from typing import Dict, Iterable, List, Optional
from xml.parsers import expat

from ..errors import QT_TRANSLATE_NOOP, DirectGeoError

DJI_NS = "http://www.dji.com/drone-dji/1.0/"
# Some DJI firmware and tools write the namespace without its trailing slash;
# exiftool reads both as drone-dji.
DJI_NS_NO_SLASH = "http://www.dji.com/drone-dji/1.0"
TIFF_NS = "http://ns.adobe.com/tiff/1.0/"
XMP_NS = "http://ns.adobe.com/xap/1.0/"
XMP_NOTE_NS = "http://ns.adobe.com/xmp/note/"
RDF_NS = "http://www.w3.org/1999/02/22-rdf-syntax-ns#"

# Namespace of a property -> prefix used for its key in the result.
_KEPT = {DJI_NS: "drone-dji", DJI_NS_NO_SLASH: "drone-dji", TIFF_NS: "tiff", XMP_NS: "xmp",
         XMP_NOTE_NS: "xmpNote"}

# An extended packet larger than this is refused: it cannot be whole in a
# JPEG header core.jpeg accepts (core.jpeg.MAX_HEADER_BYTES).
MAX_EXTENDED_BYTES = 4 * 1024 * 1024
# GUID (32 hex digits: the MD5 of the extended packet), full length, offset.
_EXTENDED_PREFIX = 40
_GUID = re.compile(b"[0-9A-Fa-f]{32}")

# Characters XML 1.0 does not allow anywhere in a document.
_INVALID_XML_CHARS = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\ufffe\uffff]")
_ROOT_END = b"</x:xmpmeta>"


class XmpError(DirectGeoError, ValueError):
    """The XMP packet is malformed or unsafe; the message says why."""


def parse_xmp(packet: bytes, warnings: Optional[List[str]] = None) -> Dict[str, str]:
    """Properties of an XMP packet as ``{"prefix:Name": "text"}``.

    Keys use fixed prefixes (``drone-dji``, ``tiff``, ``xmp``, ``xmpNote``)
    whatever the packet declares, so ``drone-dji:GimbalYawDegree`` is found
    even when a writer bound the DJI namespace to another prefix (or wrote
    its URI without the trailing slash).  Values are the raw
    strings, stripped of surrounding white space.  The first occurrence wins.
    Raises ``XmpError``; a packet read only after repairing its text adds a
    line to ``warnings`` (when given).
    """
    body = _packet_body(packet)
    try:
        return _parse(body)
    except expat.ExpatError as err:
        text = body.decode("utf-8", "replace")
        repaired = _INVALID_XML_CHARS.sub("", text)
        if repaired == text and text.encode("utf-8") == body:
            raise XmpError(QT_TRANSLATE_NOOP("core", "malformed XMP packet: {0}"),
                           _message(err)) from None
    try:
        props = _parse(repaired)
    except expat.ExpatError as err:
        raise XmpError(QT_TRANSLATE_NOOP("core", "malformed XMP packet: {0}"),
                       _message(err)) from None
    if warnings is not None:
        warnings.append("XMP packet is not clean UTF-8 text; bad bytes were replaced")
    return props


def _parse(data) -> Dict[str, str]:
    """One expat pass over ``data`` (bytes as UTF-8, or str)."""
    props: Dict[str, str] = {}
    stack = []  # per open element: [key or None, collected text parts]

    parser = expat.ParserCreate(namespace_separator=" ")
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    parser.buffer_text = True

    def refuse_dtd(*_args):
        raise XmpError(QT_TRANSLATE_NOOP(
            "core", "XMP packet declares a document type (entities are refused)"))

    def refuse_external(*_args):
        raise XmpError(QT_TRANSLATE_NOOP("core", "XMP packet refers to an external entity"))

    def key_of(name: str):
        ns, _, local = name.rpartition(" ")
        prefix = _KEPT.get(ns)
        return prefix + ":" + local if prefix else None

    def start(name, attrs):
        for attr, value in attrs.items():
            ns, _, local = attr.rpartition(" ")  # key_of, inlined: DJI writes ~40 attributes
            prefix = _KEPT.get(ns)
            if prefix:
                key = prefix + ":" + local
                if key not in props:
                    props[key] = value.strip()
        stack.append([key_of(name), []])

    def end(_name):
        key, parts = stack.pop()
        if key and key not in props:
            text = "".join(parts).strip()
            if text:
                props[key] = text

    def chars(data):
        if stack:
            stack[-1][1].append(data)

    parser.StartDoctypeDeclHandler = refuse_dtd
    parser.EntityDeclHandler = refuse_dtd
    parser.ExternalEntityRefHandler = refuse_external
    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.CharacterDataHandler = chars
    parser.Parse(data, True)
    return props


def _message(err: expat.ExpatError) -> str:
    return expat.errors.messages.get(err.code, str(err))


def _packet_body(packet: bytes) -> bytes:
    """The packet from its first tag to the end of its ``x:xmpmeta`` root
    (after it come only padding and the closing processing instruction), or
    to its end without the NUL or blank padding some writers leave."""
    start = packet.find(b"<")
    end = packet.rfind(_ROOT_END)
    if end > start >= 0:
        return packet[start:end + len(_ROOT_END)]
    return packet[max(start, 0):].rstrip(b"\x00 \r\n\t")


def join_extended(payloads: Iterable[bytes], guid: Optional[str],
                  warnings: List[str]) -> Optional[bytes]:
    """The extended XMP packet put together from the ExtendedXMP segment
    payloads (after their signature, ``core.jpeg.JpegHeader.extended_xmp``)
    of the GUID ``guid`` that the main packet names (``xmpNote:HasExtendedXMP``;
    ``None`` when it names none: then the pieces of a single GUID are read,
    with a warning).  ``None`` with a warning when the pieces are missing,
    do not fit together or claim more than ``MAX_EXTENDED_BYTES``."""
    pieces: Dict[str, list] = {}
    for payload in payloads:
        if len(payload) < _EXTENDED_PREFIX or not _GUID.fullmatch(payload[:32]):
            warnings.append("an ExtendedXMP segment has no GUID; ignored")
            continue
        total, offset = struct.unpack_from(">II", payload, 32)
        pieces.setdefault(payload[:32].decode("ascii").upper(), []).append(
            (offset, total, payload[_EXTENDED_PREFIX:]))
    if not pieces:
        return None
    if guid is None:
        if len(pieces) > 1:
            warnings.append("ExtendedXMP of %d packets, none named by the main XMP packet; "
                            "ignored" % len(pieces))
            return None
        guid = next(iter(pieces))
        warnings.append("ExtendedXMP not named by the main XMP packet (HasExtendedXMP); "
                        "read anyway")
    guid = guid.strip().upper()
    if set(pieces) - {guid}:
        warnings.append("ExtendedXMP of another packet than the main one names; ignored")
    if guid not in pieces:
        if len(guid) == 32:
            warnings.append("the ExtendedXMP the main XMP packet names is missing")
        return None
    parts = sorted(pieces[guid], key=lambda part: part[0])
    total = parts[0][1]
    if total > MAX_EXTENDED_BYTES or any(t != total for _, t, _ in parts):
        warnings.append("ExtendedXMP pieces claim an impossible length; ignored")
        return None
    joined = bytearray()
    for offset, _, data in parts:
        if offset == len(joined) and offset + len(data) <= total:
            joined += data
        elif not (offset + len(data) <= len(joined)
                  and joined[offset:offset + len(data)] == data):  # else a repeated piece
            warnings.append("ExtendedXMP pieces do not fit together; ignored")
            return None
    if len(joined) != total:
        warnings.append("ExtendedXMP is incomplete (%d of %d bytes); ignored"
                        % (len(joined), total))
        return None
    return bytes(joined)
