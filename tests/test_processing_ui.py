"""The Processing side of the dialogs, batch and Modeler: PHOTO_PATTERN picks
one photo or a subset on every algorithm that reads a photo folder; the
folder parameters say what they are; every output layer gets its default
style when QGIS loads it; calibrate claims no HTML output it did not write;
the dialogs need no sideways scroll at their default size."""

import os

import pytest
from photofactory import PhotoSpec, write_photo
from qgis.core import (
    QgsGraduatedSymbolRenderer,
    QgsProcessingContext,
    QgsProcessingException,
    QgsProcessingFeedback,
    QgsProcessingParameterDefinition,
    QgsProcessingParameterEnum,
    QgsProcessingParameterFile,
    QgsProject,
    QgsProperty,
    QgsSingleSymbolRenderer,
    QgsSymbolLayer,
    QgsWkbTypes,
)
from virtualdrone import Flight, make_flight, reference_polygons, write_geojson

from directgeo.algorithms.base import matches_pattern

FOLDER_PARAMETERS = {"photometadata": "INPUT"}  # the rest: PHOTOS


@pytest.fixture(scope="module")
def drone_folder(tmp_path_factory):
    """A small nadir flight: 2 lines of 3 photos, a reference layer and points."""
    root = tmp_path_factory.mktemp("ui")
    drone = make_flight(Flight(seed=7), height_agl=100.0, pitch=-90.0, lines=2, per_line=3)
    photos = root / "photos"
    photos.mkdir()
    paths = drone.write_photos(photos)
    points = write_geojson(root / "points.geojson", [
        ({"type": "Point", "coordinates": [float(x), float(y)]}, {"name": "p"})
        for x, y in [s.position[:2] for s in drone.shots[:2]]], drone.epsg)
    return drone, photos, paths, points, root


_LAYER_TREE_VIEWS = []  # kept alive as long as the stand-in iface hands them out


def run_loaded(name, params):
    """Run ``directgeo:<name>`` as the Processing dialog does (project set,
    outputs loaded on completion, QGIS's post-processing); returns the
    results and the loaded layer of OUTPUT."""
    import processing
    from qgis import utils

    if utils.iface is not None and not hasattr(utils.iface, "layerTreeView"):
        # pytest-qgis's stand-in iface has none; QGIS ≥ 3.34's post-processing uses it.
        from qgis.core import QgsLayerTreeModel
        from qgis.gui import QgsLayerTreeView
        view = QgsLayerTreeView()
        view.setModel(QgsLayerTreeModel(QgsProject.instance().layerTreeRoot(), view))
        _LAYER_TREE_VIEWS.append(view)
        utils.iface.layerTreeView = lambda: view

    results = processing.runAndLoadResults("directgeo:" + name,
                                           dict(params, OUTPUT="TEMPORARY_OUTPUT"))
    layer = QgsProject.instance().mapLayer(results["OUTPUT"])
    assert layer is not None
    return results, layer


# -- PHOTO_PATTERN -------------------------------------------------------------
def test_every_photo_folder_parameter_is_a_folder_with_an_advanced_photo_pattern(provider):
    for alg in provider.algorithms():
        folder = alg.parameterDefinition(FOLDER_PARAMETERS.get(alg.name(), "PHOTOS"))
        assert isinstance(folder, QgsProcessingParameterFile), alg.name()
        assert folder.behavior() == QgsProcessingParameterFile.Behavior.Folder
        assert folder.description() == "Photos folder", alg.name()
        assert "one photo" not in folder.description()
        pattern = alg.parameterDefinition("PHOTO_PATTERN")
        assert pattern is not None, alg.name()
        assert pattern.flags() & QgsProcessingParameterDefinition.Flag.FlagOptional
        assert pattern.flags() & QgsProcessingParameterDefinition.Flag.FlagAdvanced
        assert pattern.help()
        assert "PHOTO_PATTERN" in alg.shortHelpString()


def test_a_pattern_is_a_case_insensitive_glob_or_a_name_with_or_without_extension():
    assert matches_pattern("/f/DJI_0012.JPG", "*_0012*")
    assert matches_pattern("/f/DJI_0012.JPG", "dji_001?.jpg")
    assert matches_pattern("/f/DJI_0012.JPG", "DJI_0012")
    assert matches_pattern("/f/DJI_0012.JPG", "dji_0012.jpeg")
    assert matches_pattern("/f/DJI_0012.JPG", "DJI_0012.JPG")
    assert not matches_pattern("/f/DJI_0012.JPG", "DJI_001")
    assert not matches_pattern("/f/DJI_0012.JPG", "*_0013*")
    assert not matches_pattern("/f/DJI_0012.JPG", "DJI_0012*.tif")


def test_photometadata_reads_one_photo_or_a_subset(run_alg, tmp_path):
    folder = tmp_path / "f"
    folder.mkdir()
    for name in ("DJI_0011.JPG", "DJI_0012.JPG", "DJI_0021.jpg"):
        write_photo(folder / name, PhotoSpec())
    count = {}
    for pattern in ("DJI_0012", "dji_0012.jpg", "*_001*", "*", ""):
        count[pattern] = run_alg("photometadata", {"INPUT": str(folder), "PHOTO_PATTERN": pattern,
                                                   "OUTPUT": "TEMPORARY_OUTPUT"})["COUNT"]
    assert count == {"DJI_0012": 1, "dji_0012.jpg": 1, "*_001*": 2, "*": 3, "": 3}


@pytest.mark.parametrize("name", ["photometadata", "footprints"])
def test_a_pattern_that_matches_nothing_is_one_line_naming_it_and_the_folder(run_alg, name,
                                                                             drone_folder):
    _, photos, _, _, _ = drone_folder
    folder = FOLDER_PARAMETERS.get(name, "PHOTOS")
    with pytest.raises(QgsProcessingException) as err:
        run_alg(name, {folder: str(photos), "PHOTO_PATTERN": "*_9999*",
                       "OUTPUT": "TEMPORARY_OUTPUT"})
    message = str(err.value)
    assert "*_9999*" in message and str(photos) in message and "\n" not in message


def test_mapping_and_calibration_use_only_the_matching_photos(run_alg, drone_folder, tmp_path):
    drone, photos, paths, _, root = drone_folder
    one = os.path.basename(paths[1])
    result = run_alg("footprints", {"PHOTOS": str(photos), "PHOTO_PATTERN": one,
                                    "OUTPUT": "TEMPORARY_OUTPUT"})
    assert [f["photo"] for f in result["OUTPUT"].getFeatures()] == [one]
    # calibrate lists the photos for its references: those outside the pattern are missing
    reference = reference_polygons(drone, drone.shots[:4], root / "ref.geojson")
    out = str(tmp_path / "cal.json")
    everything = run_alg("calibrate", {"PHOTOS": str(photos), "REFERENCE": reference,
                                       "PHOTO_PATTERN": "*", "OUTPUT": out})
    assert everything["PHOTOS_USED"] == 4
    with pytest.raises(QgsProcessingException):
        run_alg("calibrate", {"PHOTOS": str(photos), "REFERENCE": reference,
                              "PHOTO_PATTERN": "*_9999*", "OUTPUT": out})


# -- default styles ------------------------------------------------------------
def test_photometadata_loads_as_cameras_rotated_by_yaw(provider, drone_folder):
    _, photos, _, _, _ = drone_folder
    _, layer = run_loaded("photometadata", {"INPUT": str(photos)})
    renderer = layer.renderer()
    assert isinstance(renderer, QgsSingleSymbolRenderer)
    marker = renderer.symbol().symbolLayer(0)
    assert marker.properties()["name"] == "triangle"
    angle = marker.dataDefinedProperties().property(QgsSymbolLayer.PropertyAngle)
    assert angle.isActive()
    assert angle.propertyType() == QgsProperty.FieldBasedProperty
    assert angle.field() == "yaw"


@pytest.mark.parametrize("name", ["footprints", "pixelstoground", "groundtopixel"])
def test_mapping_outputs_load_with_their_style(provider, drone_folder, tmp_path, name):
    _, photos, paths, points, _ = drone_folder
    params = {"PHOTOS": str(photos)}
    if name == "pixelstoground":
        csv = tmp_path / "pixels.csv"
        csv.write_text("photo,col,row\n%s,100,100\n" % os.path.basename(paths[0]))
        params["PIXELS"] = str(csv)
    if name == "groundtopixel":
        params["INPUT"] = points
    _, layer = run_loaded(name, params)
    renderer = layer.renderer()
    assert isinstance(renderer, QgsSingleSymbolRenderer)
    colour = renderer.symbol().color().name()
    assert colour in ("#50b450", "#d9413b")  # styles.FOOTPRINT, styles.GROUND_POINT


@pytest.mark.parametrize("geometry", ["points", "polygons"])
def test_coverage_loads_graduated_by_photo_count(provider, drone_folder, geometry):
    drone, photos, _, points, root = drone_folder
    source = points if geometry == "points" else reference_polygons(
        drone, drone.shots[:2], root / "cover.geojson")
    _, layer = run_loaded("coverage", {"PHOTOS": str(photos), "INPUT": source})
    renderer = layer.renderer()
    assert isinstance(renderer, QgsGraduatedSymbolRenderer)
    assert renderer.classAttribute() == "photo_count"
    expected = (QgsWkbTypes.GeometryType.PointGeometry if geometry == "points"
                else QgsWkbTypes.GeometryType.PolygonGeometry)
    assert layer.geometryType() == expected
    symbol_type = {"points": 0, "polygons": 2}[geometry]  # QgsSymbol.Marker / Fill
    ranges = renderer.ranges()
    assert len(ranges) >= 3
    assert all(int(r.symbol().type()) == symbol_type for r in ranges)
    for feature in layer.getFeatures():  # every count falls in a class
        count = feature["photo_count"]
        assert sum(r.lowerValue() <= count <= r.upperValue() for r in ranges) == 1, count


# -- calibrate's report message --------------------------------------------------
def dialog(qgis_iface, monkeypatch, name):
    monkeypatch.setattr(qgis_iface, "browserModel", lambda: None, raising=False)
    from processing.gui.AlgorithmDialog import AlgorithmDialog
    from qgis.core import QgsApplication

    alg = QgsApplication.processingRegistry().createAlgorithmById("directgeo:" + name)
    return AlgorithmDialog(alg)


def test_calibrate_keeps_report_but_claims_no_html_output(provider, qgis_iface, monkeypatch):
    d = dialog(qgis_iface, monkeypatch, "calibrate")
    alg = d.algorithm()
    assert alg.outputDefinition("REPORT") is not None  # the public output stays
    assert not alg.hasHtmlOutputs()  # what AlgorithmDialog.finish asks
    context = QgsProcessingContext()
    context.setProject(QgsProject.instance())
    shown = []
    monkeypatch.setattr(d, "setInfo", lambda text, *args, **kwargs: shown.append(text))
    d.iterateParam = None  # as runAlgorithm leaves it for a single run
    d.finish(False, {}, context, QgsProcessingFeedback())  # a failed run, no report asked
    assert shown and not any("HTML output" in text for text in shown)
    d.close()


def test_calibrate_names_the_report_it_wrote_in_the_log(run_alg, drone_folder, tmp_path,
                                                          feedback):
    drone, photos, _, _, root = drone_folder
    reference = reference_polygons(drone, drone.shots[:4], root / "ref4.geojson")
    report = str(tmp_path / "report.html")
    run_alg("calibrate", {"PHOTOS": str(photos), "REFERENCE": reference,
                          "OUTPUT": str(tmp_path / "cal.json"), "REPORT": report}, feedback)
    assert os.path.isfile(report)
    assert any(report in line for line in feedback.infos)


# -- dialog width ----------------------------------------------------------------
def test_labels_are_short_enough_for_the_dialog(provider):
    """The dialog's default width holds about 44 characters of a label
    (" [optional]" included) and 40 of a drop-down option."""
    for alg in provider.algorithms():
        for parameter in alg.parameterDefinitions():
            optional = parameter.flags() & QgsProcessingParameterDefinition.Flag.FlagOptional
            label = parameter.description() + (" [optional]" if optional else "")
            assert len(label) <= 44, (alg.name(), label)
            if isinstance(parameter, QgsProcessingParameterEnum):
                for option in parameter.options():
                    assert len(option) <= 40, (alg.name(), option)


@pytest.mark.parametrize("name", ["photometadata", "calibrate", "footprints", "pixelstoground",
                                  "groundtopixel", "coverage", "georeference"])
def test_the_dialog_needs_no_sideways_scroll(provider, qgis_iface, monkeypatch, name):
    from qgis.core import QgsApplication
    from qgis.gui import QgsCollapsibleGroupBox
    from qgis.PyQt.QtWidgets import QScrollArea

    d = dialog(qgis_iface, monkeypatch, name)
    d.show()
    QgsApplication.processEvents()
    for expanded in (False, True):  # the advanced parameters collapsed (default), then shown
        if expanded:
            for box in d.findChildren(QgsCollapsibleGroupBox):
                box.setCollapsed(False)
            QgsApplication.processEvents()
        for area in d.findChildren(QScrollArea):
            assert area.horizontalScrollBar().maximum() == 0, (name, expanded, area.widget())
    d.close()
