"""JPEG header segments and the XMP parser, on real bytes."""

import struct

import pytest
from photofactory import PhotoSpec, app1, jpeg, photo_bytes, xmp_packet

from directgeo.core.io.jpeg import JpegError, read_header
from directgeo.core.io.xmp import XmpError, parse_xmp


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
