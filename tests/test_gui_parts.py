"""The photo dock's parts on their own: the project entries, the ground
chooser and the information text (the dock itself: test_gui.py)."""

from collections import namedtuple

import pytest
from qgis.core import QgsProject
from qgis.PyQt.QtWidgets import QToolButton

from directgeo.core.codes import Ground, PixelStatus
from directgeo.core.measurement import MeasurementModel
from directgeo.gui.calibration_chooser import CalibrationChooser
from directgeo.gui.ground_chooser import GroundChooser
from directgeo.gui.info_text import info_html
from directgeo.gui.photo_bar import PhotoBar
from directgeo.gui.project_entries import PROJECT_SCOPE, GroundChoice, ProjectEntries

pytestmark = pytest.mark.gui


@pytest.fixture
def project(qgis_new_project):
    QgsProject.instance().clear()
    yield QgsProject.instance()
    QgsProject.instance().clear()


def test_ground_is_remembered_per_folder_and_as_the_last_choice(project, tmp_path):
    entries = ProjectEntries()
    a, b, c = (str(tmp_path / name) for name in "abc")
    assert entries.ground(a) == GroundChoice()
    entries.set_ground(GroundChoice(Ground.Z, z=42.5), a)
    entries.set_ground(GroundChoice(Ground.DEM, dem_id="dem_1"), b)
    assert entries.ground(a) == GroundChoice(Ground.Z, z=42.5)
    assert entries.ground(b) == GroundChoice(Ground.DEM, dem_id="dem_1")
    assert entries.ground(c) == entries.ground(None) == GroundChoice(Ground.DEM, dem_id="dem_1")
    entries.set_ground(GroundChoice(Ground.PLANE), a + "/")  # the same folder
    assert entries.ground(a) == GroundChoice()
    assert len(project.subkeyList(PROJECT_SCOPE, "ground_by_folder")) == 2

    # Saved and read back, relative to the project.
    path = str(tmp_path / "p.qgs")
    assert project.write(path)
    project.clear()
    assert entries.ground(b) == GroundChoice()
    assert project.read(path)
    assert entries.ground(b) == GroundChoice(Ground.DEM, dem_id="dem_1")
    assert entries.ground(a) == GroundChoice()


def test_a_project_of_the_single_ground_entries_still_gives_its_ground(project, tmp_path):
    """Projects saved before the ground was kept per folder."""
    project.writeEntry(PROJECT_SCOPE, "ground_mode", int(Ground.Z))
    project.writeEntry(PROJECT_SCOPE, "ground_dem", "")
    project.writeEntryDouble(PROJECT_SCOPE, "ground_z", 12.25)
    assert ProjectEntries().ground(str(tmp_path)) == GroundChoice(Ground.Z, z=12.25)
    project.writeEntry(PROJECT_SCOPE, "ground_mode", 7)  # not a choice of the dock
    assert ProjectEntries().ground(str(tmp_path)) == GroundChoice()


def test_files_are_read_back_as_they_were_written(project, tmp_path):
    entries = ProjectEntries()
    assert entries.calibration() is None and entries.points_gpkg() is None
    entries.set_calibration(str(tmp_path / "cal.json"))
    entries.set_points_gpkg(str(tmp_path / "points.gpkg"))
    assert entries.calibration() == str(tmp_path / "cal.json")
    assert entries.points_gpkg() == str(tmp_path / "points.gpkg")
    entries.set_calibration(None)
    assert entries.calibration() is None


def test_ground_chooser_emits_on_user_changes_only_and_seeds_z(qgis_new_project):
    chooser = GroundChooser(default_z=lambda: 37.0)
    seen = []
    chooser.changed.connect(lambda: seen.append(chooser.choice()))
    assert chooser.choice() == GroundChoice()
    assert not chooser.dem_combo.isEnabled() and not chooser.z_spin.isEnabled()
    chooser.z_spin.setValue(5.0)  # not the chosen mode: no change
    assert seen == []
    chooser.mode_combo.setCurrentIndex(Ground.Z)  # first Fixed Z: the photo's height
    assert seen == [GroundChoice(Ground.Z, z=37.0)] and chooser.z_spin.isEnabled()
    chooser.z_spin.setValue(40.0)
    assert seen[-1] == GroundChoice(Ground.Z, z=40.0)
    chooser.set_choice(Ground.PLANE)
    chooser.set_choice(Ground.Z)  # keeps the Z it had
    assert len(seen) == 2 and chooser.choice() == GroundChoice(Ground.Z, z=40.0)
    chooser.set_choice(Ground.Z, z=-3.5)
    assert chooser.choice().z == -3.5
    assert chooser.layer() is None


Point = namedtuple("Point", "photo col row x y z epsg lat lon range_m method flags err_h95_m "
                   "err_z95_m", defaults=(None, 1.234, None))


def test_info_text_of_points_measurement_and_map_point(qgis_new_project):
    m = MeasurementModel()
    assert "Click the photo" in info_html(m, "metadata plane")
    for i, (x, y) in enumerate([(500000.0, 5e6), (500010.0, 5e6), (500010.0, 5e6 + 10)]):
        m.add(Point("a.jpg", 10.0 * i, 5.0, x, y, 100.0, 32632, 45.1, 9.0, 60.0, "metadata"))
    m.close()
    html = info_html(m, "fixed Z = 100.00 m", target=(1.0, 2.0), current="/f/a.jpg",
                     target_pixel=(3.0, 4.0, PixelStatus.INSIDE))
    assert "<b>Point 3</b> · a.jpg" in html and "fixed Z = 100.00 m" in html
    assert "Perimeter" in html and "Area: " in html and "3→1" in html
    assert "→ col 3.00, row 4.00 of a.jpg" in html
    html = info_html(m, "", target=(1.0, 2.0), current="/f/a.jpg",
                     target_pixel=(3.0, 4.0, PixelStatus.OUTSIDE))
    assert "not on a.jpg" in html
    # The last point's error bar, or why it has none.
    assert "± 1.23 m</b> (95 %, horizontal)" in html and "Z ±" not in html
    m.add(Point("a.jpg", 0.0, 0.0, 5e5, 5e6, 50.0, 32632, 45.1, 9.0, 60.0, "rigorous",
                "grazing ray", None, None))
    assert "no error bar (grazing ray)" in info_html(m, "DEM dem")
    m.add(Point("a.jpg", 0.0, 0.0, 5e5, 5e6, 50.0, 32632, 45.1, 9.0, 60.0, "rigorous",
                None, 0.5, 0.8))
    assert "± 0.50 m</b> (95 %, horizontal) · Z ± 0.80 m" in info_html(m, "DEM dem")


def test_canvas_points_reach_the_grid_from_any_valid_crs(qgis_new_project):
    from pyproj import Transformer
    from qgis.core import QgsCoordinateReferenceSystem, QgsPointXY

    from directgeo.gui.map_point import canvas_to_grid, regrid
    lon, lat = 9.19, 45.46  # Milan: UTM 32N
    x, y = Transformer.from_crs(4326, 32632, always_xy=True).transform(lon, lat)
    mx, my = Transformer.from_crs(4326, 3857, always_xy=True).transform(lon, lat)
    for crs, point in (("EPSG:4326", (lon, lat)), ("EPSG:3857", (mx, my)),
                       ("EPSG:32632", (x, y))):
        xy, reason = canvas_to_grid(QgsPointXY(*point), QgsCoordinateReferenceSystem(crs), 32632)
        assert reason == "" and xy == pytest.approx((x, y), abs=1e-3), crs
    # No CRS: QGIS would pass the numbers through as they are; refused.
    xy, reason = canvas_to_grid(QgsPointXY(x, y), QgsCoordinateReferenceSystem(), 32632)
    assert xy is None and "no coordinate reference system" in reason
    xy, reason = canvas_to_grid(QgsPointXY(x, y), QgsCoordinateReferenceSystem("EPSG:32632"),
                                None)
    assert xy is None and "GPS positions" in reason
    # Another zone: the same place on the ground.
    x33, y33 = Transformer.from_crs(4326, 32633, always_xy=True).transform(lon, lat)
    assert regrid((x, y), 32632, 32633) == pytest.approx((x33, y33), abs=1e-3)
    assert regrid((x, y), 32632, 32632) == (x, y)
    assert regrid((x, y), 32632, None) is None and regrid(None, 32632, 32633) is None


def test_footprint_and_fixed_z_notes(qgis_new_project):
    from directgeo.gui.info_text import fixed_z_note, footprint_note
    from directgeo.gui.session import FootprintMisses
    assert footprint_note("a.jpg", FootprintMisses(32, 0, 0), False, 1000.0) is None
    text, level = footprint_note("a.jpg", FootprintMisses(30, 0, 2), True, 1000.0)
    assert "sees the horizon; it is cut at 1000 m" in text and level == "info"
    text, _ = footprint_note("a.jpg", FootprintMisses(30, 2, 0), True, 1000.0)
    assert "partly off the DEM" in text and "horizon" not in text
    text, _ = footprint_note("a.jpg", FootprintMisses(28, 2, 2), True, 1000.0)
    assert "partly off the DEM and sees the horizon" in text
    text, level = footprint_note("a.jpg", FootprintMisses(0, 32, 0), True, 1000.0)
    assert "lies off the DEM: no footprint" in text and level == "warning"
    text, _ = footprint_note("a.jpg", FootprintMisses(0, 0, 32), True, 1000.0)
    assert "no footprint on this ground" in text and "DEM" not in text
    assert fixed_z_note("a.jpg", 100.0, 60.0) is None and fixed_z_note("a.jpg", 1.0, None) is None
    text, level = fixed_z_note("a.jpg", 300.0, 60.0)
    assert "240 m from this photo's metadata ground" in text and level == "warning"


def test_photo_bar_lists_photos_and_says_which_is_chosen(qgis_new_project, tmp_path):
    bar = PhotoBar()
    chosen = []
    bar.photo_chosen.connect(chosen.append)
    paths = [str(tmp_path / name) for name in ("a.jpg", "b.jpg")]
    bar.set_photos(paths)
    assert [bar.photo_combo.itemText(i) for i in range(2)] == ["a.jpg", "b.jpg"]
    bar.select(paths[1])
    assert bar.photo_combo.currentIndex() == 1 and chosen == []  # showing is not choosing
    bar.photo_combo.activated.emit(0)
    assert chosen == [paths[0]]
    bar.remember_folder(str(tmp_path))
    assert bar.last_folder() == str(tmp_path)


def test_calibration_chooser_shows_the_file_and_asks_for_none(qgis_new_project, tmp_path):
    chooser = CalibrationChooser()
    asked = []
    chooser.chosen.connect(asked.append)
    path = str(tmp_path / "cal.json")
    chooser.show_file(path)
    assert chooser.edit.text() == "cal.json" and chooser.edit.toolTip() == path
    clear = [b for b in chooser.findChildren(QToolButton) if b.text() == "×"][0]
    clear.click()
    assert asked == [""]
    chooser.show_file(None)
    assert chooser.edit.text() == "" and chooser.edit.placeholderText()
