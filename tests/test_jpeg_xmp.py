"""JPEG header segments and the XMP parser, on real bytes."""

import struct

import pytest
from photofactory import (
    PhotoSpec,
    app1,
    extended_xmp_guid,
    extended_xmp_segments,
    jpeg,
    photo_bytes,
    xmp_packet,
)

from directgeo.core.io.jpeg import EXTENDED_XMP_HEADER, JpegError, read_header
from directgeo.core.io.xmp import MAX_EXTENDED_BYTES, XmpError, join_extended, parse_xmp


def write(tmp_path, name, data):
    path = tmp_path / name
    path.write_bytes(data)
    return str(path)


def test_header_gives_frame_size_exif_and_xmp(tmp_path):
    path = write(tmp_path, "a.jpg", photo_bytes(PhotoSpec(width=1234, height=567)))
    header = read_header(path)
    assert (header.width, header.height) == (1234, 567)
    assert header.exif.startswith(b"II*\x00")
    assert b"drone-dji:GimbalYawDegree" in header.xmp


def test_reading_stops_at_first_scan(tmp_path):
    # Everything after the SOS header is pixels: garbage there must not matter,
    # and a second APP1 after the scan must not be read.
    data = photo_bytes(PhotoSpec())
    sos = data.index(b"\xff\xda")
    scan_start = sos + 2 + struct.unpack(">H", data[sos + 2:sos + 4])[0]
    tail = b"\x00\x01garbage" * 1000 + app1(b"Exif\x00\x00" + b"MM\x00*bogus")
    path = write(tmp_path, "b.jpg", data[:scan_start] + tail)
    header = read_header(path)
    assert header.exif.startswith(b"II*\x00")


@pytest.mark.parametrize("data, reason", [
    (b"", "empty file"),
    (b"\xff", "too short"),
    (b"\x89PNG\r\n\x1a\n" + b"\x00" * 20, "PNG"),
    (b"II*\x00\x08\x00\x00\x00" + b"\x00" * 20, "TIFF"),
    (b"\x00\x00\x00\x18ftypmp42" + b"\x00" * 20, "video"),
    (b"\xff\xd8\xff\xe1\x00", "truncated"),
    (b"\xff\xd8\xff\xe1\xff\xf0Exif\x00\x00", "runs past the end"),
    (b"\xff\xd8\xff\xe1\x00\x01", "impossible length"),
    (b"\xff\xd8\xff\xd9", "no image data"),
    (b"\xff\xd8\x12\x34", "expected a marker"),
])
def test_bad_files_are_refused_with_the_reason(tmp_path, data, reason):
    path = write(tmp_path, "bad.jpg", data)
    with pytest.raises(JpegError, match=reason):
        read_header(path)


def test_truncated_photo_is_refused(tmp_path):
    data = photo_bytes(PhotoSpec())
    path = write(tmp_path, "cut.jpg", data[: data.index(b"\xff\xdb") - 3])
    with pytest.raises(JpegError, match="truncated"):
        read_header(path)


def test_photo_without_metadata_still_has_a_size(tmp_path):
    path = write(tmp_path, "plain.jpg", jpeg(64, 48))
    header = read_header(path)
    assert (header.exif, header.xmp, header.width, header.height) == (None, None, 64, 48)


def test_xmp_attributes_and_elements_give_the_same_properties():
    spec = PhotoSpec(dewarp=[1, 2, 3, 4, 5, 6, 7, 8, 9])
    as_attrs = parse_xmp(xmp_packet(spec))
    spec.xmp_as_elements = True
    as_elements = parse_xmp(xmp_packet(spec))
    assert as_attrs["drone-dji:GimbalYawDegree"] == "+92.90"
    dji = {k: v for k, v in as_attrs.items() if k.startswith("drone-dji:")}
    assert dji == {k: v for k, v in as_elements.items() if k.startswith("drone-dji:")}
    assert as_attrs["tiff:Model"] == "FC6310R"


def test_xmp_keys_do_not_depend_on_the_prefix_a_writer_chose():
    packet = (b'<x:xmpmeta xmlns:x="adobe:ns:meta/"><rdf:RDF '
              b'xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#">'
              b'<rdf:Description xmlns:dj="http://www.dji.com/drone-dji/1.0/" '
              b'dj:GimbalPitchDegree="-90.0"/></rdf:RDF></x:xmpmeta>')
    assert parse_xmp(packet) == {"drone-dji:GimbalPitchDegree": "-90.0"}


BILLION_LAUGHS = (
    '<!DOCTYPE x:xmpmeta [<!ENTITY lol "lol">'
    + "".join('<!ENTITY lol%d "%s">' % (i, ("&lol%d;" % (i - 1) if i > 1 else "&lol;") * 10)
              for i in range(1, 10))
    + "]>\n")


def test_entity_expansion_is_refused():
    packet = xmp_packet(PhotoSpec(), {"GimbalYawDegree": "&lol9;"}, doctype=BILLION_LAUGHS)
    with pytest.raises(XmpError, match="document type"):
        parse_xmp(packet)


def test_external_entity_is_refused(tmp_path):
    secret = tmp_path / "secret.txt"
    secret.write_text("42.0")
    doctype = '<!DOCTYPE x:xmpmeta [<!ENTITY ext SYSTEM "file://%s">]>\n' % secret
    packet = xmp_packet(PhotoSpec(), {"GimbalYawDegree": "&ext;"}, doctype=doctype)
    with pytest.raises(XmpError):
        parse_xmp(packet)


def test_undeclared_entity_is_a_malformed_packet():
    packet = xmp_packet(PhotoSpec(), {"GimbalYawDegree": "&nope;"})
    packet = packet.replace(b"&amp;nope;", b"&nope;")
    with pytest.raises(XmpError, match="malformed"):
        parse_xmp(packet)


def test_malformed_xmp_is_an_xmp_error():
    with pytest.raises(XmpError, match="malformed"):
        parse_xmp(b'<x:xmpmeta xmlns:x="adobe:ns:meta/"><rdf:RDF>')


def test_header_keeps_every_xmp_packet_and_the_extended_xmp_pieces(tmp_path):
    first, second = b"<x:xmpmeta>first", xmp_packet(PhotoSpec())
    extended = xmp_packet(PhotoSpec(yaw=1.0))
    pieces = extended_xmp_segments(extended, chunk=1000)
    spec = PhotoSpec(extra_segments=(app1(b"http://ns.adobe.com/xap/1.0/\x00" + second),
                                     *pieces))
    header = read_header(write(tmp_path, "x.jpg", photo_bytes(spec, xmp=first)))
    assert header.xmp == first and header.xmp_packets == (first, second)
    assert len(header.extended_xmp) == len(pieces) > 1
    assert header.extended_xmp[0][:32].decode() == extended_xmp_guid(extended)
    assert all(len(p) - 40 <= 1000 for p in header.extended_xmp)
    plain = read_header(write(tmp_path, "y.jpg", photo_bytes(PhotoSpec())))
    assert (len(plain.xmp_packets), plain.extended_xmp) == (1, ())


def payloads(packet, chunk=100, guid=None):
    return [s[4 + len(EXTENDED_XMP_HEADER):] for s in extended_xmp_segments(packet, chunk, guid)]


def test_join_extended_puts_the_pieces_back_in_order():
    packet = xmp_packet(PhotoSpec(yaw=12.5))
    parts = payloads(packet)
    guid = extended_xmp_guid(packet)
    warnings = []
    assert join_extended(parts[::-1] + parts[:2], guid.lower(), warnings) == packet
    assert warnings == []
    assert parse_xmp(join_extended(parts, guid, []))["drone-dji:GimbalYawDegree"] == "+12.50"


@pytest.mark.parametrize("mangle, warning", [
    (lambda p: p[:-1], "incomplete"),
    (lambda p: p[1:], "do not fit together"),
    (lambda p: [p[0][:32] + struct.pack(">II", MAX_EXTENDED_BYTES + 1, 0) + p[0][40:]] + p[1:],
     "impossible length"),
    (lambda p: [p[0][:36] + struct.pack(">I", 5) + p[0][40:]] + p[1:], "do not fit together"),
    (lambda p: [p[1][:40] + b"X" + p[1][41:]] + p, "do not fit together"),
])
def test_join_extended_refuses_pieces_that_do_not_add_up(mangle, warning):
    packet = xmp_packet(PhotoSpec())
    warnings = []
    assert join_extended(mangle(payloads(packet)), extended_xmp_guid(packet), warnings) is None
    assert any(warning in w for w in warnings), warnings


def test_join_extended_skips_a_segment_without_guid():
    packet = xmp_packet(PhotoSpec())
    warnings = []
    assert join_extended([b"short"] + payloads(packet), extended_xmp_guid(packet),
                         warnings) == packet
    assert warnings == ["an ExtendedXMP segment has no GUID; ignored"]


def test_join_extended_reads_only_the_packet_the_main_one_names():
    a, b = xmp_packet(PhotoSpec(yaw=1.0)), xmp_packet(PhotoSpec(yaw=2.0))
    both = payloads(a) + payloads(b)
    warnings = []
    assert join_extended(both, extended_xmp_guid(b), warnings) == b
    assert any("another packet" in w for w in warnings)
    warnings = []
    assert join_extended(both, None, warnings) is None
    assert any("none named" in w for w in warnings)
    assert join_extended(payloads(a), "0" * 32, []) is None


def test_dji_namespace_without_trailing_slash_is_drone_dji():
    packet = (b'<x:xmpmeta xmlns:x="adobe:ns:meta/"><rdf:RDF '
              b'xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#">'
              b'<rdf:Description xmlns:drone-dji="http://www.dji.com/drone-dji/1.0" '
              b'drone-dji:GimbalPitchDegree="-90.0"/></rdf:RDF></x:xmpmeta>')
    assert parse_xmp(packet) == {"drone-dji:GimbalPitchDegree": "-90.0"}
