"""End to end through the qgis_process command line, as batch users run it."""

import sqlite3

import pytest
from conftest import qgis_process, qgis_process_json
from photofactory import PhotoSpec, write_photo

pytestmark = pytest.mark.qgis_process


def test_provider_is_listed():
    proc = qgis_process("list")
    assert proc.returncode == 0, proc.stderr
    assert "directgeo:photometadata" in proc.stdout


def test_photometadata_run_writes_a_geopackage(tmp_path):
    folder = tmp_path / "photos dir ü"  # spaces and non-ASCII in the path
    folder.mkdir()
    write_photo(folder / "DJI_0001.JPG", PhotoSpec(yaw=-45.25))
    write_photo(folder / "DJI_0002.JPG", PhotoSpec(lat=-33.5, lon=-70.25, yaw=12.0))
    (folder / "DJI_0003.JPG").write_bytes(b"\x89PNG\r\n\x1a\n" + bytes(40))
    out = tmp_path / "meta.gpkg"
    doc = qgis_process_json("run", "directgeo:photometadata", "--",
                            "INPUT=%s" % folder, "OUTPUT=%s" % out)
    results = doc["results"]
    assert results["COUNT"] == 2
    assert results["SKIPPED"] == 1
    assert results["OUTPUT"] == str(out)
    # Read the GeoPackage back with plain SQLite: what any other tool would see.
    con = sqlite3.connect(str(out))
    table = con.execute("select table_name from gpkg_contents").fetchone()[0]
    srs = con.execute("select srs_id from gpkg_geometry_columns").fetchone()[0]
    rows = con.execute('select photo, yaw, lat, lon, utm_epsg from "%s" order by photo'
                       % table).fetchall()
    con.close()
    assert srs == 4326
    assert rows == [("DJI_0001.JPG", -45.25, 24.68027804, 120.9517016, 32651),
                    ("DJI_0002.JPG", 12.0, -33.5, -70.25, 32719)]
