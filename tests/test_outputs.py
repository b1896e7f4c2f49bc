"""Nothing a run writes may be one of its inputs: every algorithm, every
input parameter, refused before anything is computed and with the input's
bytes untouched; a new layer beside the one read in a GeoPackage is fine;
two photos of one stem get two GeoTIFFs; a failed run leaves no output."""

import hashlib
import os
import shutil

import numpy as np
import pytest
import scenarios
from qgis.core import QgsProcessingException, QgsVectorLayer
from virtualdrone import (
    control_points,
    reference_polygons,
)


def digest(path):
    with open(path, "rb") as fh:
        return hashlib.sha256(fh.read()).hexdigest()


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    """A small RTK nadir flight with every kind of input file a run reads."""
    root = tmp_path_factory.mktemp("inputs")
    drone, paths, dem, points = scenarios.small_rtk_survey(root, seed=41)
    photos = root / "photos"
    rng = np.random.default_rng(41)
    files = {
        "photo": paths[0],
        "reference": reference_polygons(drone, drone.shots[:4], root / "ref.geojson",
                                        noise_m=0.1, rng=rng),
        "gcps": control_points(drone, drone.shots[:3], root / "gcps.geojson", 6, rng),
        "dem": dem,
        "pixels": str(root / "pixels.csv"),
        "points": points,
    }
    with open(files["pixels"], "w") as fh:
        fh.write("photo,col,row\n%s,2000,1500\n" % os.path.basename(paths[0]))
    return drone, photos, files


@pytest.fixture
def calibration(inputs, run_alg, tmp_path):
    _, photos, files = inputs
    out = str(tmp_path / "cal.json")
    run_alg("calibrate", {"PHOTOS": str(photos), "REFERENCE": files["reference"], "OUTPUT": out})
    return out


def cases(inputs, calibration):
    """(algorithm, parameters, output parameter, input file) for every
    output parameter of every algorithm pointed at every file input."""
    _, photos, files = inputs
    mapping_inputs = {"PHOTOS": str(photos), "CALIBRATION": calibration, "DEM": files["dem"]}
    runs = {
        "photometadata": ({"INPUT": str(photos)}, ["OUTPUT"]),
        "calibrate": ({"PHOTOS": str(photos), "REFERENCE": files["reference"],
                       "CONTROL_POINTS": files["gcps"], "DEM": files["dem"]},
                      ["OUTPUT", "REPORT"]),
        "footprints": (dict(mapping_inputs), ["OUTPUT"]),
        "pixelstoground": (dict(mapping_inputs, PIXELS=files["pixels"], KNOWN=1), ["OUTPUT"]),
        "groundtopixel": (dict(mapping_inputs, INPUT=files["points"]), ["OUTPUT"]),
        "coverage": (dict(mapping_inputs, INPUT=files["points"]), ["OUTPUT"]),
    }
    for name, (params, outputs) in runs.items():
        for output in outputs:
            for key, value in params.items():
                if not isinstance(value, str):
                    continue
                targets = [files["photo"]] if value == str(photos) else [value]
                for target in targets:
                    yield name, params, output, key, target


def test_an_output_that_is_an_input_is_refused_for_every_algorithm_and_input(
        run_alg, inputs, calibration, tmp_path):
    tried = 0
    for name, params, output, key, target in cases(inputs, calibration):
        before = digest(target)
        run = dict(params)
        if name == "calibrate" and output == "REPORT":
            run["OUTPUT"] = str(tmp_path / "c.json")
        run[output] = target
        with pytest.raises(QgsProcessingException, match="is also the input %s" % key):
            run_alg(name, run)
        assert digest(target) == before, (name, output, key)
        tried += 1
    assert tried == 24  # 6 algorithms × their outputs × their file inputs


def test_a_georeference_tif_that_is_an_input_is_refused(run_alg, inputs, calibration, tmp_path):
    _, photos, files = inputs
    folder = tmp_path / "out"
    folder.mkdir()
    dem = folder / (os.path.splitext(os.path.basename(files["photo"]))[0] + ".tif")
    shutil.copyfile(files["dem"], dem)
    before = digest(dem)
    with pytest.raises(QgsProcessingException, match="is also the input DEM"):
        run_alg("georeference", {"PHOTOS": str(photos), "DEM": str(dem), "GSD": 1.0,
                                 "OUTPUT": str(folder)})
    assert digest(dem) == before


def test_a_new_layer_in_an_input_geopackage_is_fine_the_read_one_is_not(run_alg, inputs,
                                                                      tmp_path):
    import processing
    _, photos, files = inputs
    gpkg = str(tmp_path / "work.gpkg")
    processing.run("native:savefeatures", {"INPUT": files["reference"], "OUTPUT": gpkg,
                                           "LAYER_NAME": "ref"})
    reference = gpkg + "|layername=ref"
    new_layer = "ogr:dbname='%s' table=\"footprints\" (geom)" % gpkg
    out = run_alg("footprints", {"PHOTOS": str(photos), "OUTPUT": new_layer})["OUTPUT"]
    assert QgsVectorLayer(out, "f", "ogr").featureCount() == 8
    run_alg("calibrate", {"PHOTOS": str(photos), "REFERENCE": reference,
                          "OUTPUT": str(tmp_path / "ok.json")})
    before = digest(gpkg)
    with pytest.raises(QgsProcessingException, match="is also the input INPUT"):
        run_alg("coverage", {"PHOTOS": str(photos), "INPUT": reference, "OUTPUT": gpkg})
    assert digest(gpkg) == before


def test_two_photos_of_one_stem_get_two_geotiffs(run_alg, inputs, tmp_path):
    _, photos, files = inputs
    folder = tmp_path / "same_stem"
    folder.mkdir()
    shutil.copyfile(files["photo"], folder / "X.JPG")
    shutil.copyfile(files["photo"], folder / "X.jpeg")
    out = tmp_path / "tifs"
    result = run_alg("georeference", {"PHOTOS": str(folder), "GSD": 2.0, "OUTPUT": str(out)})
    assert result["COUNT"] == 2
    assert sorted(os.listdir(out)) == ["X_JPG.tif", "X_jpeg.tif"]


def test_a_failed_run_leaves_no_output(run_alg, inputs, tmp_path, monkeypatch):
    from directgeo.adapter import styles
    _, photos, _ = inputs
    out = tmp_path / "half.gpkg"

    def fails(*args, **kwargs):  # the run fails after every point was written
        raise KeyError("planted")

    monkeypatch.setattr(styles, "style_on_load", fails)
    with pytest.raises(QgsProcessingException):
        run_alg("pixelstoground", {"PHOTOS": str(photos), "PIXELS": inputs[2]["pixels"],
                                   "OUTPUT": str(out)})
    assert not out.exists()


def test_a_file_output_opens_while_the_algorithm_lives_on(provider, inputs, tmp_path,
                                                         feedback):
    """QGIS's dialog keeps the algorithm instance after the run and then loads
    the output: its writer must be closed by then (a GeoPackage left open by
    a kept sink could not be opened)."""
    from qgis.core import QgsApplication, QgsProcessingContext

    algorithm = QgsApplication.processingRegistry().createAlgorithmById(
        "directgeo:photometadata")
    out = str(tmp_path / "cameras.gpkg")
    params, context = {"INPUT": str(inputs[1]), "OUTPUT": out}, QgsProcessingContext()
    # What QgsProcessingAlgRunnerTask does, keeping the instance until the
    # layers are loaded.
    assert algorithm.prepare(params, context, feedback)
    results = algorithm.runPrepared(params, context, feedback)
    assert results and not feedback.errors, feedback.errors
    layer = QgsVectorLayer(results["OUTPUT"], "cameras", "ogr")
    assert layer.isValid() and layer.featureCount() > 0
    assert algorithm is not None  # still alive, as in the dialog
