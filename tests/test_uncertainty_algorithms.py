"""The error-bar fields of pixelstoground, footprints and groundtopixel,
read back from real GeoPackages: numbers where there is a bar, NULL (never
NaN) with a flag where there is none, tighter with a calibration."""

import math
import os

import numpy as np
import pytest
import scenarios
from qgis.core import QgsVectorLayer
from virtualdrone import reference_polygons


@pytest.fixture(scope="module")
def survey(tmp_path_factory):
    root = tmp_path_factory.mktemp("errors")
    drone, paths, dem, points = scenarios.small_rtk_survey(root, seed=43)
    pixels = str(root / "pixels.csv")
    name = os.path.basename(paths[0])
    with open(pixels, "w") as fh:
        # the centre, a corner, and a pixel off the image
        fh.write("photo,col,row\n%s,2000,1500\n%s,10,10\n%s,-50,10\n" % (name, name, name))
    reference = reference_polygons(drone, drone.shots[:4], root / "ref.geojson", noise_m=0.1,
                                   rng=np.random.default_rng(43))
    return drone, root / "photos", dem, points, pixels, reference


def features(path):
    layer = QgsVectorLayer(path, "out", "ogr")
    assert layer.isValid()
    return [dict(zip(layer.fields().names(), f.attributes())) for f in layer.getFeatures()]


def number(value):
    """A field's value as a float, None for NULL (and never NaN)."""
    if value is None or (hasattr(value, "isNull") and value.isNull()):
        return None
    assert not math.isnan(float(value))
    return float(value)


def test_pixels_to_ground_error_fields(survey, run_alg, tmp_path):
    _, photos, dem, _, pixels, reference = survey
    out = {}
    for key, extra in (("plane", {}), ("dem", {"KNOWN": 1, "DEM": dem, "DEM_SIGMA": 0.5})):
        path = str(tmp_path / ("%s.gpkg" % key))
        run_alg("pixelstoground", dict(PHOTOS=str(photos), PIXELS=pixels, OUTPUT=path, **extra))
        out[key] = features(path)
    for key, rows in out.items():
        centre, corner, off = rows
        h95 = number(centre["err_h95_m"])
        assert 0.1 < h95 < 20.0
        assert number(centre["err_minor_m"]) <= number(centre["err_major_m"])
        assert 0.0 <= number(centre["err_azimuth_deg"]) < 180.0
        assert number(corner["err_h95_m"]) > h95  # farther, more oblique: a longer lever
        assert number(off["err_h95_m"]) is None and off["flags"] == "outside the image"
        z95 = number(centre["err_z95_m"])
        assert (z95 is None) == (key == "plane")
    cal = str(tmp_path / "cal.json")
    run_alg("calibrate", {"PHOTOS": str(photos), "REFERENCE": reference, "OUTPUT": cal})
    path = str(tmp_path / "calibrated.gpkg")
    run_alg("pixelstoground", dict(PHOTOS=str(photos), PIXELS=pixels, OUTPUT=path,
                                   CALIBRATION=cal))
    calibrated = features(path)
    assert number(calibrated[0]["err_h95_m"]) < number(out["plane"][0]["err_h95_m"])


def test_footprints_and_ground_to_pixel_error_fields(survey, run_alg, tmp_path):
    _, photos, dem, points, _, _ = survey
    path = str(tmp_path / "fp.gpkg")
    run_alg("footprints", {"PHOTOS": str(photos), "OUTPUT": path})
    rows = features(path)
    assert rows and all(number(r["err_h95_max_m"]) > 0.1 for r in rows)
    path = str(tmp_path / "px.gpkg")
    run_alg("groundtopixel", {"PHOTOS": str(photos), "INPUT": points, "DEM": dem,
                              "OUTPUT": path})
    rows = features(path)
    seen = [r for r in rows if r["visible"]]
    assert seen and all(number(r["err_px95"]) > 1.0 for r in seen)
