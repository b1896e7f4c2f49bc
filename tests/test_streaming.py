"""pixelstoground, groundtopixel and coverage read and write in chunks
(issue 20): a run in chunks of a few rows writes the same features, in the
input's order, as a run in one chunk; a photo that is not in the folder or
cannot be mapped is one line for the whole run, its rows counted over every
chunk.  (Speed and memory: bench/bench_streaming.py.)"""

import json

import pytest
from conftest import RecordingFeedback
from osgeo import ogr
from photofactory import PhotoSpec, write_photo
from qgis.core import QgsProcessingFeatureSourceDefinition, QgsVectorLayer

from directgeo.adapter import qgis_io
from directgeo.algorithms.coverage import CoverageAlgorithm
from directgeo.algorithms.groundtopixel import GroundToPixelAlgorithm
from directgeo.algorithms.pixelstoground import PixelsToGroundAlgorithm

GOOD = PhotoSpec()
PHOTOS = ["DJI_%04d" % i for i in range(3)]


@pytest.fixture
def flight(tmp_path):
    """Three mappable photos and one (DJI_0099) whose metadata give no
    ground plane (no relative altitude): it reads, but cannot be mapped."""
    folder = tmp_path / "flight"
    folder.mkdir()
    for i, name in enumerate(PHOTOS):
        write_photo(folder / (name + ".JPG"), PhotoSpec(lat=GOOD.lat + 2e-4 * i))
    write_photo(folder / "DJI_0099.JPG", PhotoSpec(rel_alt=None))
    return folder


def features(path):
    """(attributes without the fid, geometry WKT or None) of every feature
    of a layer, in order."""
    layer = QgsVectorLayer(path, "out", "ogr")
    assert layer.isValid(), path
    return [(f.attributes()[1:], None if f.geometry().isEmpty() else f.geometry().asWkt(3))
            for f in layer.getFeatures()]


def assert_same(rows, expected):
    """The same features: equal values, floats to 1e-12 (numpy's vector
    arithmetic may round the last bit differently for another batch size)."""
    assert len(rows) == len(expected)
    for (attrs, wkt), (want, want_wkt) in zip(rows, expected):
        assert wkt == want_wkt
        assert attrs == [pytest.approx(v, rel=1e-12) if isinstance(v, float) else v
                         for v in want]


def run_chunked(run_alg, algorithm, name, params, chunk, out, monkeypatch):
    """``name`` run with CHUNK_ROWS = ``chunk``: (results, feedback, features)."""
    monkeypatch.setattr(algorithm, "CHUNK_ROWS", chunk)
    feedback = RecordingFeedback()
    result = run_alg(name, dict(params, OUTPUT=out), feedback)
    return result, feedback, features(out)


def whole_and_in_chunks(run_alg, algorithm, name, params, chunk, tmp_path, monkeypatch):
    """``name`` run in one chunk and in chunks of ``chunk`` rows, whose
    features must be the same: ((results, feedback) of each run, the
    chunked run's features)."""
    one, one_feedback, one_rows = run_chunked(run_alg, algorithm, name, params, 1000,
                                              str(tmp_path / "one.gpkg"), monkeypatch)
    few, few_feedback, few_rows = run_chunked(run_alg, algorithm, name, params, chunk,
                                              str(tmp_path / "few.gpkg"), monkeypatch)
    assert_same(few_rows, one_rows)
    return ((one, one_feedback), (few, few_feedback)), few_rows


def test_pixels_in_chunks_are_the_one_chunk_run_in_input_order(run_alg, flight, tmp_path,
                                                              monkeypatch):
    # Rows interleaved over the photos, with rows of a photo not in the
    # folder, of the photo that cannot be mapped, and bad pixels among them.
    rows = []
    for i in range(40):
        name = (PHOTOS + ["NOT_THERE", "DJI_0099"])[i % 5]
        col, row = ("200", "150") if i % 7 else ("x", "9e9")
        if i % 11 == 3:
            col = "-5"  # outside the image
        rows.append("%s,%s,%s,%d" % (name, col if i % 13 else str(10 + i), row, i))
    csv = tmp_path / "pixels.csv"
    csv.write_text("photo,col,row,n\n" + "\n".join(rows) + "\n")
    params = {"PHOTOS": str(flight), "PIXELS": str(csv)}
    runs, few_rows = whole_and_in_chunks(run_alg, PixelsToGroundAlgorithm, "pixelstoground",
                                         params, 3, tmp_path, monkeypatch)
    # The input's order: the n field (kept from the input) rises.
    n_at = QgsVectorLayer(str(tmp_path / "few.gpkg"), "few", "ogr").fields().lookupField("n")
    order = [int(a[n_at - 1]) for a, _ in few_rows]
    assert order == sorted(order)
    assert {int(r.split(",")[3]) for r in rows if r.startswith("DJI_000")} == set(order)
    # 8 rows of NOT_THERE and 8 of DJI_0099, over several chunks: one line each.
    for result, feedback in runs:
        assert result["SKIPPED"] == 16 and result["COUNT"] == 24
        assert [e for e in feedback.errors if "NOT_THERE" in e] == [
            "Skipped 8 pixel rows of NOT_THERE: no such photo in the folder (or it could not "
            "be read)"]
        failed = [e for e in feedback.errors if "DJI_0099" in e]
        assert len(failed) == 1 and failed[0].startswith("Skipped 8 pixel rows of DJI_0099.JPG")
    placed = [a for a, wkt in few_rows if wkt is not None]
    assert placed and all(a[0] in [p + ".JPG" for p in PHOTOS] for a, _ in few_rows)
    flags = {a[10] for a, wkt in few_rows if wkt is None}
    assert {"col/row not numbers", "outside the image"} <= flags


def pixel_table(path, rows):
    """A GeoPackage attribute table of pixel rows (photo, col, row, n, note),
    typed: reals, an integer, texts and NULLs."""
    dataset = ogr.GetDriverByName("GPKG").CreateDataSource(str(path))
    table = dataset.CreateLayer("pixels", geom_type=ogr.wkbNone)
    for name, kind in (("photo", ogr.OFTString), ("col", ogr.OFTReal), ("row", ogr.OFTReal),
                       ("n", ogr.OFTInteger), ("note", ogr.OFTString)):
        table.CreateField(ogr.FieldDefn(name, kind))
    for values in rows:
        feature = ogr.Feature(table.GetLayerDefn())
        for name, value in zip(("photo", "col", "row", "n", "note"), values):
            if value is None:
                feature.SetFieldNull(name)
            else:
                feature.SetField(name, value)
        table.CreateFeature(feature)
    dataset = None
    return str(path)


@pytest.mark.parametrize("kind", ["csv", "gpkg"])
def test_pixels_read_as_columns_are_those_read_as_features(run_alg, flight, tmp_path, kind):
    # A whole CSV or GeoPackage table is read as columns (GDAL's Arrow
    # interface); through a source definition it is read feature by feature.
    rows = [(PHOTOS[i % 3] if i % 5 else "NOT_THERE", 13.0 * i % 400, 7.0 * i % 300, i,
             None if i % 4 else "é %d" % i) for i in range(30)]
    if kind == "csv":
        path = tmp_path / "pixels.csv"
        path.write_text("photo,col,row,n,note\n" + "".join(
            "%s,%s,%s,%d,%s\n" % (p, c, r, n, note or "") for p, c, r, n, note in rows),
            encoding="utf-8")
        path = str(path)
    else:
        path = pixel_table(tmp_path / "pixels.gpkg", rows)
    layer = QgsVectorLayer(path, "pixels", "ogr")
    assert qgis_io.column_batches(layer, ["photo", "col", "row", "n", "note"], 7) is not None
    as_columns = run_alg("pixelstoground", {"PHOTOS": str(flight), "PIXELS": path,
                                            "OUTPUT": str(tmp_path / "columns.gpkg")})
    as_features = run_alg("pixelstoground", {
        "PHOTOS": str(flight), "PIXELS": QgsProcessingFeatureSourceDefinition(path),
        "OUTPUT": str(tmp_path / "features.gpkg")})
    assert as_columns["COUNT"] == as_features["COUNT"] == 24
    written = features(str(tmp_path / "columns.gpkg"))
    assert_same(written, features(str(tmp_path / "features.gpkg")))
    # The kept fields as given: texts (UTF-8), integers, NULLs (a CSV's empty text).
    assert [(a[-2], a[-1]) for a, _ in written] == [
        (str(n) if kind == "csv" else n, note if note or kind == "gpkg" else "")
        for p, _, _, n, note in rows if p != "NOT_THERE"]


def points_file(tmp_path, count):
    """``count`` ground points around the flight, named in order (``id``)."""
    path = tmp_path / "points.geojson"
    path.write_text(json.dumps({"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {"id": i, "photo": PHOTOS[i % 3]},
         "geometry": {"type": "Point",
                      "coordinates": [GOOD.lon + 1e-3 + 2e-4 * (i % 4),
                                      GOOD.lat - 3e-4 + 1e-4 * (i % 6)]}}
        for i in range(count)]}))
    return str(path)


@pytest.mark.parametrize("photo_field", ["", "photo"])
def test_ground_to_pixel_in_chunks_is_the_one_chunk_run(run_alg, flight, tmp_path,
                                                        monkeypatch, photo_field):
    params = {"PHOTOS": str(flight), "INPUT": points_file(tmp_path, 23),
              "PHOTO_FIELD": photo_field}
    runs, few_rows = whole_and_in_chunks(run_alg, GroundToPixelAlgorithm, "groundtopixel",
                                         params, 4, tmp_path, monkeypatch)
    ids = [a[0] for a, _ in few_rows]
    assert ids == sorted(ids) and set(ids) == set(range(23))
    seen = [a for a, _ in few_rows if a[2] is not None and a[6]]
    assert seen, "some photo sees some point"
    # The photo that cannot be mapped: one line, and one photo skipped.
    for result, feedback in runs:
        if photo_field:  # no point asks for it
            assert not [e for e in feedback.errors if "DJI_0099" in e]
        else:
            assert len([e for e in feedback.errors if "DJI_0099" in e]) == 1
            assert result["SKIPPED"] == 1


def test_coverage_in_chunks_is_the_one_chunk_run(run_alg, flight, tmp_path, monkeypatch):
    params = {"PHOTOS": str(flight), "INPUT": points_file(tmp_path, 23)}
    (_, (_, few_feedback)), few_rows = whole_and_in_chunks(
        run_alg, CoverageAlgorithm, "coverage", params, 5, tmp_path, monkeypatch)
    assert [a[0] for a, _ in few_rows] == list(range(23))
    assert any(a[2] for a, _ in few_rows), "some point is covered"
    assert len([e for e in few_feedback.errors if "DJI_0099" in e]) == 1


def test_ground_to_pixel_of_a_geopackage_writes_every_photo_of_a_point(run_alg, flight,
                                                                        tmp_path):
    # A point seen by several photos is several features: the input
    # GeoPackage's fid must not repeat in the output (the sink numbers them).
    import processing  # QGIS's, importable once the run_alg fixture set Processing up
    points = str(tmp_path / "points.gpkg")
    processing.run("native:savefeatures", {"INPUT": points_file(tmp_path, 12),
                                           "OUTPUT": points})
    assert QgsVectorLayer(points, "points", "ogr").fields().lookupField("fid") == 0
    out = str(tmp_path / "pixels.gpkg")
    feedback = RecordingFeedback()
    result = run_alg("groundtopixel", {"PHOTOS": str(flight), "INPUT": points, "OUTPUT": out},
                     feedback)
    written = features(out)
    assert len(written) == result["COUNT"] > 12
    assert feedback.errors == [e for e in feedback.errors if "DJI_0099" in e]
