"""The hostile corpus through every algorithm: photos (tests/hostile.py),
reference layers, control points, DEMs, pixel tables and calibration files
(tests/hostile_inputs.py).  Whatever the input, a run either succeeds or
ends with one line; no traceback and no "internal error" reaches the
Processing log; no input file changes; no output holds a NaN.

In-process (``processing.run``) in ``make test``; one ``qgis_process`` run
per algorithm on the hostile photo folder; ``make fuzz`` (environment
``DIRECTGEO_HOSTILE_QGIS_PROCESS=1``) sends every case through
``qgis_process``."""

import hashlib
import math
import os
import shutil
import signal

import hostile
import hostile_inputs
import numpy as np
import pytest
import scenarios
from conftest import RecordingFeedback, qgis_process
from qgis.core import QgsProcessingException, QgsVectorLayer
from virtualdrone import reference_polygons

EVERY_CASE_THROUGH_QGIS_PROCESS = os.environ.get("DIRECTGEO_HOSTILE_QGIS_PROCESS") == "1"
SECONDS_PER_RUN = 60  # a run that hangs (a FIFO read) fails instead of stalling the suite
MAPPING = ("footprints", "pixelstoground", "groundtopixel", "coverage", "georeference")


@pytest.fixture(scope="module")
def world(tmp_path_factory):
    """Good inputs for every algorithm, and every hostile one."""
    root = tmp_path_factory.mktemp("hostile_runs")
    drone, _, dem, points = scenarios.small_rtk_survey(root, seed=43)
    photos = root / "photos"
    corpus = root / "corpus"
    hostile.write_corpus(corpus, secret_path=str(root / "secret.txt"))
    for name in os.listdir(photos)[:3]:
        shutil.copyfile(photos / name, corpus / name)
    photo = drone.shots[0].name + ".JPG"
    good = {
        "photos": str(photos), "corpus": str(corpus), "dem": dem,
        "reference": reference_polygons(drone, drone.shots[:4], root / "ref.geojson",
                                        noise_m=0.1, rng=np.random.default_rng(43)),
        "pixels": str(root / "pixels.csv"),
        "points": points,
    }
    with open(good["pixels"], "w") as fh:
        fh.write("photo,col,row\n%s,2000,1500\n%s,10,10\n" % (photo, photo))
    return {"root": root, "drone": drone, "good": good, "photo": photo,
            "references": hostile_inputs.references(root / "references", drone),
            "dems": hostile_inputs.dems(root / "dems", drone),
            "pixels": hostile_inputs.pixel_tables(root / "pixels", photo)}


@pytest.fixture(scope="module")
def calibration(world, qgis_processing):
    """A good calibration file, and the hostile ones made from it."""
    import processing
    from conftest import register_provider
    register_provider()
    path = str(world["root"] / "good.json")
    processing.run("directgeo:calibrate", {"PHOTOS": world["good"]["photos"],
                                           "REFERENCE": world["good"]["reference"],
                                           "OUTPUT": path})
    return path, hostile_inputs.calibration_files(world["root"] / "calibrations", path)


def mapping_params(world, name, **changes):
    good = world["good"]
    params = {"PHOTOS": good["photos"], "OUTPUT": "memory:"}
    if name == "pixelstoground":
        params["PIXELS"] = good["pixels"]
    if name in ("groundtopixel", "coverage"):
        params["INPUT"] = good["points"]
    if name == "georeference":
        params.update(GSD=5.0, OUTPUT=str(world["root"] / ("tifs_%d" % len(os.listdir(
            str(world["root"]))))))
    params.update(changes)
    return params


def runs(world, calibration):
    """(label, algorithm, parameters) of every hostile run."""
    good = world["good"]
    cal, bad_cals = calibration
    yield "corpus", "photometadata", {"INPUT": good["corpus"], "OUTPUT": "memory:"}
    for name in MAPPING:
        yield "corpus", name, mapping_params(world, name, PHOTOS=good["corpus"])
    yield "corpus", "calibrate", {"PHOTOS": good["corpus"], "REFERENCE": good["reference"],
                                  "OUTPUT": str(world["root"] / "c_corpus.json")}
    for key, path in world["references"].items():
        yield "reference " + key, "calibrate", {
            "PHOTOS": good["photos"], "REFERENCE": path,
            "OUTPUT": str(world["root"] / ("c_%s.json" % key))}
    for key, path in world["dems"].items():
        yield "dem " + key, "calibrate", {"PHOTOS": good["photos"], "DEM": path,
                                          "REFERENCE": good["reference"],
                                          "OUTPUT": str(world["root"] / ("d_%s.json" % key))}
        for name in MAPPING:
            extra = {"KNOWN": 1} if name == "pixelstoground" else {}
            yield "dem " + key, name, mapping_params(world, name, DEM=path, **extra)
    for key, path in world["pixels"].items():
        yield "pixels " + key, "pixelstoground", mapping_params(world, "pixelstoground",
                                                                 PIXELS=path)
    for key, path in bad_cals.items():
        for name in MAPPING:
            yield "calibration " + key, name, mapping_params(world, name, CALIBRATION=path)


def file_digests(params):
    """sha256 of every input file a run is given (a folder's files too)."""
    out = {}
    for key, value in params.items():
        if key == "OUTPUT" or not isinstance(value, str) or not os.path.exists(value):
            continue
        paths = [value] if not os.path.isdir(value) else [
            os.path.join(value, n) for n in sorted(os.listdir(value))]
        for path in paths:
            if os.path.isfile(path):
                with open(path, "rb") as fh:
                    out[path] = hashlib.sha256(fh.read()).hexdigest()
    return out


def no_nan(layer_source):
    layer = QgsVectorLayer(layer_source, "out", "ogr")
    for feature in layer.getFeatures():
        for value in feature.attributes():
            if isinstance(value, float) and not math.isfinite(value):
                return False
        geometry = feature.geometry()
        if not geometry.isEmpty():
            for v in geometry.vertices():
                if not all(math.isfinite(c) for c in (v.x(), v.y())):
                    return False
    return True


def _timeout(*_):
    raise TimeoutError("the run did not end within %d s" % SECONDS_PER_RUN)


def check(label, name, params, run, problems):
    """Run once and add what is wrong with it to ``problems``."""
    before = file_digests(params)
    feedback = RecordingFeedback()
    old = signal.signal(signal.SIGALRM, _timeout)
    signal.alarm(SECONDS_PER_RUN)
    try:
        result = run(name, params, feedback)
        message = None
    except QgsProcessingException as err:
        result, message = None, str(err)
    except Exception as err:  # anything else reaching the caller is a failure
        result, message = None, None
        problems.append("%s / %s: %s: %s" % (label, name, type(err).__name__, err))
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
    lines = feedback.errors + feedback.warnings + feedback.infos + ([message] if message else [])
    for line in lines:
        if "Traceback" in line or "internal error" in line:
            problems.append("%s / %s: %s" % (label, name, line[:300]))
    if message is not None and len(message.strip().splitlines()) > 25:
        problems.append("%s / %s: a refusal of %d lines" % (label, name,
                                                            len(message.splitlines())))
    if file_digests(params) != before:
        problems.append("%s / %s: an input file changed" % (label, name))
    for value in (result or {}).values():
        if isinstance(value, str) and value.endswith(".gpkg") and not no_nan(value):
            problems.append("%s / %s: NaN in %s" % (label, name, value))


def test_every_hostile_input_through_every_algorithm(run_alg, world, calibration):
    problems = []
    count = 0
    for label, name, params in runs(world, calibration):
        check(label, name, params, run_alg, problems)
        count += 1
    assert count > 100
    assert problems == []


@pytest.mark.qgis_process
def test_the_hostile_photos_through_qgis_process(world, calibration, tmp_path):
    """One qgis_process run per algorithm on the hostile photo folder (every
    case with DIRECTGEO_HOSTILE_QGIS_PROCESS=1): exit 0 or one clear error,
    never a traceback."""
    problems = []
    selected = [r for r in runs(world, calibration)
                if EVERY_CASE_THROUGH_QGIS_PROCESS or r[0] == "corpus"]
    for label, name, params in selected:
        params = {k: (str(tmp_path / ("%s_%s.gpkg" % (name, label.replace(" ", "_"))))
                      if v == "memory:" else v) for k, v in params.items()}
        before = file_digests(params)
        proc = qgis_process("run", "directgeo:" + name, "--",
                            *["%s=%s" % (k, v) for k, v in params.items()],
                            timeout=SECONDS_PER_RUN * 2)
        text = proc.stdout + proc.stderr
        if "Traceback" in text or "internal error" in text:
            problems.append("%s / %s: %s" % (label, name, text[-500:]))
        if proc.returncode not in (0, 1):
            problems.append("%s / %s: exit %d" % (label, name, proc.returncode))
        if file_digests(params) != before:
            problems.append("%s / %s: an input file changed" % (label, name))
    assert len(selected) >= 7
    assert problems == []
