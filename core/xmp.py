"""XMP packet parsing, safe for untrusted photos.

DJI writes its flight and camera data into the XMP packet of APP1 as
properties of the ``drone-dji`` namespace, usually as attributes of
``rdf:Description`` and, in some firmware, as child elements.  Both forms are
read.  The packet comes from files of unknown origin, so the parser (expat)
refuses any document type declaration: no entity is ever declared, expanded
or loaded from outside ("billion laughs", external entities), and a packet
that tries is rejected as a whole.
"""

from typing import Dict
from xml.parsers import expat

DJI_NS = "http://www.dji.com/drone-dji/1.0/"
TIFF_NS = "http://ns.adobe.com/tiff/1.0/"
XMP_NS = "http://ns.adobe.com/xap/1.0/"
RDF_NS = "http://www.w3.org/1999/02/22-rdf-syntax-ns#"

# Namespace of a property -> prefix used for its key in the result.
_KEPT = {DJI_NS: "drone-dji", TIFF_NS: "tiff", XMP_NS: "xmp"}


class XmpError(ValueError):
    """The XMP packet is malformed or unsafe; the message says why."""


def parse_xmp(packet: bytes) -> Dict[str, str]:
    """Properties of an XMP packet as ``{"prefix:Name": "text"}``.

    Keys use fixed prefixes (``drone-dji``, ``tiff``, ``xmp``) whatever the
    packet declares, so ``drone-dji:GimbalYawDegree`` is found even when a
    writer bound the DJI namespace to another prefix.  Values are the raw
    strings, stripped of surrounding white space.  The first occurrence wins.
    """
    props: Dict[str, str] = {}
    stack = []  # per open element: [key or None, collected text parts]

    parser = expat.ParserCreate(namespace_separator=" ")
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)

    def refuse_dtd(*_args):
        raise XmpError("XMP packet declares a document type (entities are refused)")

    def refuse_external(*_args):
        raise XmpError("XMP packet refers to an external entity")

    def key_of(name: str):
        ns, _, local = name.rpartition(" ")
        prefix = _KEPT.get(ns)
        return "%s:%s" % (prefix, local) if prefix else None

    def start(name, attrs):
        for attr, value in attrs.items():
            key = key_of(attr)
            if key and key not in props:
                props[key] = value.strip()
        stack.append([key_of(name), []])

    def end(_name):
        key, parts = stack.pop()
        text = "".join(parts).strip()
        if key and text and key not in props:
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

    text = _packet_body(packet)
    try:
        parser.Parse(text, True)
    except expat.ExpatError as err:
        raise XmpError("malformed XMP packet: %s" % expat.errors.messages.get(err.code, err))
    except RecursionError:
        raise XmpError("XMP packet is nested too deeply")
    return props


def _packet_body(packet: bytes) -> bytes:
    """The packet from its first tag on, without the NUL or blank padding
    some writers leave around it (expat rejects a NUL)."""
    start = packet.find(b"<")
    return packet[max(start, 0):].rstrip(b"\x00 \r\n\t")
