"""directgeo:photometadata, in-process, written to a real GeoPackage and read back."""

from photofactory import PhotoSpec, write_photo
from qgis.core import QgsVectorLayer, QgsWkbTypes


def is_null(value):
    return value is None or (hasattr(value, "isNull") and value.isNull())


def make_folder(tmp_path):
    folder = tmp_path / "flight"
    folder.mkdir()
    write_photo(folder / "DJI_0001.JPG", PhotoSpec(yaw=10.5, rtk_flag=50))
    write_photo(folder / "DJI_0002.JPG", PhotoSpec(lat=24.69, lon=120.96, yaw=-170.0))
    write_photo(folder / "DJI_0003.JPG", PhotoSpec(lat=None, lon=None, yaw=None))
    (folder / "DJI_0004.JPG").write_bytes(b"")  # half-copied card
    (folder / "sub").mkdir()
    write_photo(folder / "sub" / "DJI_0005.JPG", PhotoSpec())
    return folder


def test_photometadata_to_geopackage(run_alg, tmp_path, feedback):
    folder = make_folder(tmp_path)
    out = str(tmp_path / "meta.gpkg")
    result = run_alg("photometadata", {"INPUT": str(folder), "OUTPUT": out}, feedback)
    assert (result["COUNT"], result["SKIPPED"]) == (3, 1)
    assert any("DJI_0004.JPG" in e and "empty file" in e for e in feedback.errors)
    layer = QgsVectorLayer(result["OUTPUT"], "meta", "ogr")
    assert layer.isValid()
    assert layer.crs().authid() == "EPSG:4326"
    assert QgsWkbTypes.geometryType(layer.wkbType()) == QgsWkbTypes.GeometryType.PointGeometry
    names = [f.name() for f in layer.fields()]
    for expected in ("photo", "path", "time", "lat", "lon", "abs_alt", "rel_alt", "yaw",
                     "pitch", "roll", "flight_yaw", "flight_pitch", "flight_roll", "focal_mm",
                     "focal35_mm", "width", "height", "make", "model", "utm_x", "utm_y",
                     "utm_epsg", "fx", "fy", "cx", "cy", "rtk", "warnings"):
        assert expected in names
    features = {f["photo"]: f for f in layer.getFeatures()}
    assert sorted(features) == ["DJI_0001.JPG", "DJI_0002.JPG", "DJI_0003.JPG"]
    one = features["DJI_0001.JPG"]
    assert one.geometry().asPoint().x() == 120.9517016
    assert one.geometry().asPoint().y() == 24.68027804
    assert (one["yaw"], one["rtk"], one["utm_epsg"]) == (10.5, 50, 32651)
    assert one["time"].toString("yyyy-MM-ddTHH:mm:ss") == "2019-04-11T11:01:21"
    assert is_null(one["warnings"])
    three = features["DJI_0003.JPG"]
    assert three.geometry().isNull() or three.geometry().isEmpty()
    assert "missing GPS position" in three["warnings"]
    assert is_null(three["yaw"]) and is_null(three["lat"])


def test_recursive_and_single_photo(run_alg, tmp_path):
    folder = make_folder(tmp_path)
    result = run_alg("photometadata", {"INPUT": str(folder), "RECURSIVE": True,
                                       "OUTPUT": "memory:"})
    assert (result["COUNT"], result["SKIPPED"]) == (4, 1)
    result = run_alg("photometadata", {"INPUT": str(folder / "DJI_0002.JPG"),
                                       "OUTPUT": "memory:"})
    assert result["COUNT"] == 1
