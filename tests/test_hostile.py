"""Hostile inputs (tests/hostile.py) through the real code paths: core
``read_photo``, the Processing algorithms in-process and ``qgis_process``;
and cancelled runs, which must leave no half-written output."""

import json
import math
import os
import sqlite3
import time

import pytest
from conftest import ROOT, RecordingFeedback, qgis_process_json
from hostile import GOOD, REFUSED_PATHS, cases, write_corpus, write_odd_paths
from photofactory import PhotoSpec, photo_bytes, write_photo
from qgis.core import QgsProcessingException, QgsVectorLayer

from directgeo.core.io.metadata import PhotoError, read_photo
from directgeo.core.io.photos import list_photos

# Reading one hostile file is a matter of milliseconds; this bound is for a
# loaded CI machine and catches anything that loops.
MAX_SECONDS_PER_FILE = 1.0
CASES = cases()
REFUSED = {c.file_name: c for c in CASES if c.refused}
READ = {c.file_name: c for c in CASES if not c.refused}


@pytest.fixture
def secret(tmp_path):
    """A file the external-entity packets point at: it must never be read."""
    path = tmp_path / "secret.txt"
    path.write_text("123.456")
    return str(path)


def float_fields(meta):
    fields = {k: v for k, v in vars(meta).items() if isinstance(v, float)}
    fields.update(("dewarp[%d]" % i, v) for i, v in enumerate(meta.dewarp or ()))
    fields["ground_z"] = meta.ground_z
    return fields


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_read_photo_on_hostile_file(tmp_path, case, secret):
    case = {c.name: c for c in cases(secret)}[case.name]
    path = tmp_path / case.file_name
    path.write_bytes(case.data)
    start = time.perf_counter()
    try:
        meta = read_photo(str(path))
    except PhotoError as err:
        assert case.refused, "refused a readable photo: %s" % err
        assert case.refused in err.reason
        assert str(err).startswith(case.file_name + ": ")
        return
    finally:
        assert time.perf_counter() - start < MAX_SECONDS_PER_FILE
    assert not case.refused, "read a photo that should be refused (%s)" % case.refused
    if case.warning:
        assert any(case.warning in w for w in meta.warnings), meta.warnings
    if case.clean:
        assert meta.warnings == ()
    for name in case.none:
        assert getattr(meta, name) is None, name
    for name in case.kept:
        assert getattr(meta, name) is not None, name
    for name, value in float_fields(meta).items():
        assert value is None or math.isfinite(value), name
    assert "123.456" not in repr(meta)  # the external entity was not loaded


def test_exif_defects_keep_what_the_rest_of_the_header_says(tmp_path):
    # EXIF broken beyond use: the XMP position is the record's (no disagreement
    # warning, nothing to compare with), the size comes from the frame header.
    case = READ["ifd0_offset_past_block.JPG"]
    path = tmp_path / case.file_name
    path.write_bytes(case.data)
    meta = read_photo(str(path))
    assert (meta.lat, meta.lon) == (GOOD.lat, GOOD.lon)
    assert (meta.width, meta.height) == (GOOD.width, GOOD.height)
    assert meta.make == "DJI"  # XMP tiff:Make
    assert not any("disagree" in w for w in meta.warnings)


@pytest.mark.parametrize("name", ["gps_offset_into_its_table", "gps_offset_into_tiff_header",
                                  "gps_degrees_4294967295", "gps_missing_latitude_ref"])
def test_corrupt_exif_gps_never_beats_the_xmp_position(tmp_path, name):
    # As exiftool flags a suspicious GPS offset: the valid XMP position is the
    # record's, exactly, with a warning saying EXIF's was not used.
    case = READ[name + ".JPG"]
    path = tmp_path / case.file_name
    path.write_bytes(case.data)
    meta = read_photo(str(path))
    assert (meta.lat, meta.lon) == (GOOD.lat, GOOD.lon)
    assert "EXIF GPS position is unusable; using the XMP position" in meta.warnings
    assert not any("disagree" in w for w in meta.warnings)


def test_loops_are_never_followed(tmp_path):
    # IFD chains and sub-IFD pointers that loop give the same record as the
    # good photo: DirectGeo reads IFD0, EXIF and GPS once each, nothing else.
    write_photo(tmp_path / "good.JPG", GOOD)
    good = read_photo(str(tmp_path / "good.JPG"))
    for name in ("ifd0_next_to_itself", "ifd_chain_loop", "sub_ifd_loops"):
        case = READ[name + ".JPG"]
        (tmp_path / case.file_name).write_bytes(case.data)
        meta = read_photo(str(tmp_path / case.file_name))
        assert vars(meta) | {"photo": "", "path": ""} == vars(good) | {"photo": "", "path": ""}


def test_header_size_is_bounded(tmp_path):
    # Fill bytes are legal before a marker, but not megabytes of them.
    path = tmp_path / "fill.JPG"
    path.write_bytes(b"\xff\xd8" + b"\xff" * (4 * 1024 * 1024 + 1) + photo_bytes(GOOD)[2:])
    start = time.perf_counter()
    with pytest.raises(PhotoError, match="header is larger than"):
        read_photo(str(path))
    assert time.perf_counter() - start < MAX_SECONDS_PER_FILE


def test_odd_paths(tmp_path):
    paths = write_odd_paths(tmp_path)
    listed = list_photos(str(tmp_path), recursive=True)
    assert os.path.join(str(tmp_path), "folder.JPG") not in listed  # a directory
    assert paths["duplicate_a"] in listed and paths["duplicate_b"] in listed
    assert read_photo(paths["non_ascii"]).photo == "Ç.JPG"
    refused = [role for role in REFUSED_PATHS if role in paths]
    # Listed, with or without sub-folders, so that reading them says why.
    assert set(paths[r] for r in refused) <= set(listed) & set(list_photos(str(tmp_path)))
    for role in refused:
        start = time.perf_counter()
        with pytest.raises(PhotoError, match=REFUSED_PATHS[role]):
            read_photo(paths[role])
        assert time.perf_counter() - start < MAX_SECONDS_PER_FILE
        assert list_photos(paths[role]) == [paths[role]]


# -- the algorithms ---------------------------------------------------------
GOOD_PHOTOS = ("DJI_0001.JPG", "DJI_0002.JPG", "DJI_0003.JPG")


@pytest.fixture
def messy_folder(tmp_path, secret):
    """Good photos, every hostile file and the odd paths in one folder tree.
    Returns (folder, {file name or path: expected: "good", "read" or "refused"})."""
    folder = tmp_path / "Flug 1"
    corpus = write_corpus(folder, secret)
    for i, name in enumerate(GOOD_PHOTOS):
        write_photo(folder / name, PhotoSpec(lat=GOOD.lat + 1e-4 * i, yaw=10.0 * i))
    odd = write_odd_paths(folder / "more")
    expected = {name: "good" for name in GOOD_PHOTOS}
    expected.update((name, "refused" if case.refused else "read")
                    for name, case in corpus.items())
    expected.update((os.path.relpath(path, str(folder)),
                     "refused" if role in REFUSED_PATHS else "good")
                    for role, path in odd.items())
    return folder, expected


def refused_names(expected):
    return [name for name, kind in expected.items() if kind == "refused"]


def lines_naming(errors, name):
    """The log lines that name the photo ``name`` (a file name or a path
    relative to the folder), followed by its reason."""
    return [e for e in errors if (" " + name + ":") in e or ("/" + name + ":") in e]


def assert_one_error_line_per_bad_photo(errors, names):
    for name in names:
        lines = lines_naming(errors, name)
        assert len(lines) == 1, (name, lines)
        assert lines[0].startswith("Skipped ") and len(lines[0]) > len(name) + 12


def assert_all_finite(path):
    """Every number of the layer, read back by plain SQLite (attributes) and
    by QGIS (geometries), is finite."""
    con = sqlite3.connect(path)
    table = con.execute("select table_name from gpkg_contents").fetchone()[0]
    columns = [row[1] for row in con.execute('pragma table_info("%s")' % table)]
    for column in columns:
        bad = con.execute('select count(*) from "%s" where typeof("%s") = \'real\' and '
                          '("%s" != "%s" or abs("%s") > 1.7976931348623157e308)'
                          % ((table,) + (column,) * 4)).fetchone()[0]
        assert bad == 0, column
    con.close()
    layer = QgsVectorLayer(path, "out", "ogr")
    assert layer.isValid()
    for feature in layer.getFeatures():
        for value in feature.attributes():
            assert not (isinstance(value, float) and not math.isfinite(value))
        for vertex in feature.geometry().vertices():
            coords = [vertex.x(), vertex.y()] + ([vertex.z()] if vertex.is3D() else [])
            assert all(math.isfinite(c) for c in coords), feature["photo"]
    return layer


def test_photometadata_on_a_messy_folder(run_alg, messy_folder, tmp_path):
    folder, expected = messy_folder
    feedback = RecordingFeedback()
    out = str(tmp_path / "meta.gpkg")
    result = run_alg("photometadata", {"INPUT": str(folder), "RECURSIVE": True,
                                       "OUTPUT": out}, feedback)
    refused = refused_names(expected)
    assert result["SKIPPED"] == len(refused)
    assert result["COUNT"] == len(expected) - len(refused)
    assert_one_error_line_per_bad_photo(feedback.errors, refused)
    assert len(feedback.errors) == len(refused)
    layer = assert_all_finite(out)
    paths = {os.path.relpath(f["path"], str(folder)) for f in layer.getFeatures()}
    assert paths == {name for name, kind in expected.items() if kind != "refused"}
    # Every good photo is whole, whatever its neighbours.
    rows = {f["path"]: f for f in layer.getFeatures()}
    overflow = rows[os.path.join(str(folder), "focal_overflow.JPG")]
    assert overflow["fx"] is None or overflow["fx"].isNull()  # 4e308 px: NULL, not inf
    for name in GOOD_PHOTOS:
        row = rows[os.path.join(str(folder), name)]
        assert row["yaw"] == 10.0 * GOOD_PHOTOS.index(name)
        assert row["warnings"] is None or row["warnings"].isNull()


def test_footprints_on_a_messy_folder(run_alg, messy_folder, tmp_path):
    folder, expected = messy_folder
    feedback = RecordingFeedback()
    out = str(tmp_path / "footprints.gpkg")
    result = run_alg("footprints", {"PHOTOS": str(folder), "RECURSIVE": True,
                                    "OUTPUT": out}, feedback)
    assert result["COUNT"] + result["SKIPPED"] == len(expected)
    assert_one_error_line_per_bad_photo(feedback.errors, refused_names(expected))
    layer = assert_all_finite(out)
    written = [f["photo"] for f in layer.getFeatures()]
    assert set(GOOD_PHOTOS) <= set(written)
    # Every photo without a footprint is named once, with a reason.
    for name in (os.path.basename(n) for n, kind in expected.items() if kind == "read"):
        if name not in written:
            assert len(lines_naming(feedback.errors, name)) == 1, name
    assert len(feedback.errors) == result["SKIPPED"]


def test_pixelstoground_on_a_messy_folder(run_alg, messy_folder, tmp_path):
    folder, expected = messy_folder
    csv = tmp_path / "pixels.csv"
    rows = ["photo,col,row,note"]
    for name in GOOD_PHOTOS + ("empty.JPG", "truncated_in_app1.JPG", "nan_angles.JPG",
                               "dji_mini_no_gimbal.JPG", "huge_altitudes.JPG"):
        rows += ["%s,200,150,centre" % name, "%s,inf,150,infinite" % name,
                 "%s,nan,nan,nan" % name]
    csv.write_text("\n".join(rows) + "\n")
    feedback = RecordingFeedback()
    out = str(tmp_path / "ground.gpkg")
    result = run_alg("pixelstoground", {"PHOTOS": str(folder), "PIXELS": str(csv),
                                        "OUTPUT": out}, feedback)
    # Unreadable photos: one line each (when read); their rows counted.
    assert_one_error_line_per_bad_photo(feedback.errors, ["empty.JPG", "truncated_in_app1.JPG"])
    assert result["SKIPPED"] >= 6
    assert result["COUNT"] + result["SKIPPED"] == len(rows) - 1
    layer = assert_all_finite(out)
    placed = {f["photo"] for f in layer.getFeatures() if not f.geometry().isEmpty()}
    assert set(GOOD_PHOTOS) <= placed
    for name in ("nan_angles.JPG", "dji_mini_no_gimbal.JPG"):
        assert len(lines_naming(feedback.errors, name)) == 1, name


@pytest.mark.qgis_process
def test_qgis_process_on_a_messy_folder(messy_folder, tmp_path):
    folder, expected = messy_folder
    out = tmp_path / "meta.gpkg"
    doc = qgis_process_json("run", "directgeo:photometadata", "--", "INPUT=%s" % folder,
                            "RECURSIVE=true", "OUTPUT=%s" % out, timeout=120)
    refused = refused_names(expected)
    assert doc["results"]["SKIPPED"] == len(refused)
    assert doc["results"]["COUNT"] == len(expected) - len(refused)
    assert_all_finite(str(out))


# -- cancel -----------------------------------------------------------------
class CancelAfter(RecordingFeedback):
    """A feedback whose ``isCanceled()`` turns True after ``n`` questions
    (the algorithms ask once per photo, feature or pixel group)."""

    def __init__(self, n):
        super().__init__()
        self.n = n
        self.asked = 0

    def isCanceled(self):
        self.asked += 1
        if self.asked > self.n:
            self.cancel()
        return super().isCanceled()


@pytest.fixture
def flight(tmp_path):
    folder = tmp_path / "flight"
    folder.mkdir()
    for i in range(12):
        write_photo(folder / ("DJI_%04d.JPG" % i), PhotoSpec(lat=GOOD.lat + 2e-4 * i))
    return folder


def leftovers(path):
    folder, name = os.path.split(path)
    return [f for f in os.listdir(folder) if f.startswith(name.split(".")[0])]


@pytest.mark.parametrize("after", [0, 5, 11])
def test_cancelled_photometadata_leaves_no_file(run_alg, flight, tmp_path, after):
    out = str(tmp_path / "meta.gpkg")
    with pytest.raises(QgsProcessingException):
        run_alg("photometadata", {"INPUT": str(flight), "OUTPUT": out}, CancelAfter(after))
    assert leftovers(out) == []


def test_cancelled_run_removes_the_file_it_overwrote(run_alg, flight, tmp_path):
    # QGIS replaces an existing GeoPackage given by path; a cancelled run must
    # not leave its half of the new one.
    out = str(tmp_path / "meta.gpkg")
    run_alg("photometadata", {"INPUT": str(flight), "OUTPUT": out})
    with pytest.raises(QgsProcessingException):
        run_alg("photometadata", {"INPUT": str(flight), "OUTPUT": out}, CancelAfter(6))
    assert leftovers(out) == []


def test_cancelled_run_removes_only_its_layer_from_an_existing_geopackage(
        run_alg, flight, tmp_path):
    out = str(tmp_path / "both.gpkg")
    run_alg("photometadata", {"INPUT": str(flight),
                              "OUTPUT": "ogr:dbname='%s' table=\"first\" (geom)" % out})
    with pytest.raises(QgsProcessingException):
        run_alg("photometadata", {"INPUT": str(flight),
                                  "OUTPUT": "ogr:dbname='%s' table=\"second\" (geom)" % out},
                CancelAfter(6))
    con = sqlite3.connect(out)
    tables = [row[0] for row in con.execute("select table_name from gpkg_contents")]
    count = con.execute('select count(*) from "first"').fetchone()[0]
    con.close()
    assert tables == ["first"] and count == 12


@pytest.mark.parametrize("after", [3, 14, 18])
def test_cancelled_footprints_leave_no_file(run_alg, flight, tmp_path, after):
    # 12 questions while reading the photos, then one per footprint.
    out = str(tmp_path / "footprints.gpkg")
    with pytest.raises(QgsProcessingException):
        run_alg("footprints", {"PHOTOS": str(flight), "OUTPUT": out}, CancelAfter(after))
    assert leftovers(out) == []


@pytest.mark.parametrize("after", [3, 13, 27])
def test_cancelled_pixelstoground_leaves_no_file(run_alg, flight, tmp_path, after):
    csv = tmp_path / "pixels.csv"
    csv.write_text("photo,col,row\n" + "".join("DJI_%04d,200,150\n" % i for i in range(12)))
    out = str(tmp_path / "ground.gpkg")
    with pytest.raises(QgsProcessingException):
        run_alg("pixelstoground", {"PHOTOS": str(flight), "PIXELS": str(csv),
                                   "OUTPUT": out}, CancelAfter(after))
    assert leftovers(out) == []


SAMPLE = os.path.join(ROOT, "sample_data", "paper")


@pytest.mark.parametrize("after", [1, 4])
def test_cancelled_calibrate_leaves_no_file(run_alg, tmp_path, after):
    # 3 questions for the reference features, then one per reference photo.
    out = str(tmp_path / "calibration.json")
    with pytest.raises(QgsProcessingException):
        run_alg("calibrate", {"PHOTOS": SAMPLE, "METHOD": 1, "OUTPUT": out,
                              "REFERENCE": os.path.join(SAMPLE, "reference.geojson")},
                CancelAfter(after))
    assert os.listdir(str(tmp_path)) == []


@pytest.mark.parametrize("after", [3, 14, 20])
def test_cancelled_groundtopixel_and_coverage_leave_no_file(run_alg, flight, tmp_path, after):
    points = tmp_path / "points.geojson"
    points.write_text(json.dumps({"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {"id": i},
         "geometry": {"type": "Point", "coordinates": [GOOD.lon + 5e-4, GOOD.lat + 2e-4 * i]}}
        for i in range(12)]}))
    for name in ("groundtopixel", "coverage"):
        out = str(tmp_path / (name + ".gpkg"))
        with pytest.raises(QgsProcessingException):
            run_alg(name, {"INPUT": str(points), "PHOTOS": str(flight), "OUTPUT": out},
                    CancelAfter(after))
        assert leftovers(out) == []


def test_cancelled_georeference_leaves_no_partial_geotiff(run_alg, flight, tmp_path):
    out = tmp_path / "tifs"
    with pytest.raises(QgsProcessingException):
        run_alg("georeference", {"PHOTOS": str(flight), "GSD": 0.5, "OUTPUT": str(out)},
                CancelAfter(14))
    assert not [f for f in os.listdir(out) if f.endswith(".part")]
