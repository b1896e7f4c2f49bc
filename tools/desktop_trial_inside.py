"""The inside half of ``tools/desktop_trial.py``: run by the real QGIS
desktop (``qgis --code``), it drives the DirectGeo photo dock as a user
would — toolbar and map clicks with xdotool, the dock's public methods for
what a file dialog would do — measures the layout, saves screenshots
(imagemagick ``import -window root``) and writes what it saw to a JSON file
the outer script reads.

Settings come from the environment (the outer script sets them):
DIRECTGEO_TRIAL_JSON (result file), DIRECTGEO_TRIAL_OUT (screenshots),
DIRECTGEO_TRIAL_TAG (e.g. ``1280x800``), DIRECTGEO_TRIAL_SAMPLE (the sample
photos), DIRECTGEO_TRIAL_SHARED (``../shared/data`` or ""),
DIRECTGEO_TRIAL_FULL ("1": also the Processing and message checks and the
control-point walkthrough), DIRECTGEO_TRIAL_ROOT (the repository: its
tests/sfm_truth.py gives the real frames' true ground points),
DIRECTGEO_TRIAL_ONLY ("walkthrough": that alone).

It relies only on object names (DirectGeoToolbar, DirectGeoPhotoDock,
ProcessingToolbox, ResultsViewer), the class name PhotoView, the buttons'
texts, and the dock's public methods and attributes: open_folder,
open_photo, set_ground, clear_points, show_map_point, save_points, points
(x, y, epsg, col, row of each), message, target.

Runs as a generator stepped by QTimer, so that QGIS's event loop keeps
running between steps (``yield ms`` waits that long)."""

import glob
import json
import os
import re
import subprocess
import time
import traceback

from qgis.core import (
    Qgis,
    QgsApplication,
    QgsBilinearRasterResampler,
    QgsCoordinateReferenceSystem,
    QgsCoordinateTransform,
    QgsHillshadeRenderer,
    QgsPointXY,
    QgsProcessingParameterFile,
    QgsProject,
    QgsRasterLayer,
    QgsRectangle,
    QgsSymbol,
    QgsVectorLayer,
    QgsWkbTypes,
)
from qgis.PyQt.QtCore import QPoint, QRect, Qt, QTimer
from qgis.PyQt.QtWidgets import (
    QAbstractButton,
    QApplication,
    QDockWidget,
    QScrollArea,
    QSplitter,
    QTextEdit,
    QToolBar,
    QToolButton,
    QWidget,
)
from qgis.utils import iface, plugins

ENV = os.environ
RESULT = ENV["DIRECTGEO_TRIAL_JSON"]
OUT = ENV["DIRECTGEO_TRIAL_OUT"]
TAG = ENV["DIRECTGEO_TRIAL_TAG"]
SAMPLE = ENV["DIRECTGEO_TRIAL_SAMPLE"]
SHARED = ENV.get("DIRECTGEO_TRIAL_SHARED", "")
FULL = ENV.get("DIRECTGEO_TRIAL_FULL") == "1"
ONLY_WALKTHROUGH = ENV.get("DIRECTGEO_TRIAL_ONLY") == "walkthrough"
ONLY_RUSSIAN = ENV.get("DIRECTGEO_TRIAL_ONLY") == "russian"   # QGIS in Russian: one screenshot
ROOT = ENV.get("DIRECTGEO_TRIAL_ROOT") or os.path.dirname(os.path.dirname(SAMPLE))
P4RTK = os.path.join(SHARED, "p4rtk-oblique") if SHARED else ""
P1 = os.path.join(SHARED, "p1-nadir") if SHARED else ""
FAR_Z_M = 25.31  # the P1 photo's fixed Z that the trial kept for a Taiwan frame
DOCK_BUTTONS = ("Copy", "Undo", "Clear", "Save points")

report = {"tag": TAG, "checks": [], "measures": {}, "screenshots": {}, "events": [],
          "qgis_log": [], "finished": False}


# -- helpers ------------------------------------------------------------------
def log(text):
    report["events"].append("%.1f s %s" % (time.monotonic() - T0, text))
    write_report()


def write_report():
    tmp = RESULT + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(report, f, indent=1, default=str)
    os.replace(tmp, RESULT)


def check(key, name, ok, saw):
    """A checklist line: ok True (PASS), False (FAIL) or None (SKIP)."""
    status = {True: "PASS", False: "FAIL", None: "SKIP"}[ok]
    report["checks"].append({"key": key, "name": name, "status": status, "saw": saw})
    log("%s %s: %s" % (status, key, saw))


def shot(name, rect=None):
    """A screenshot of the whole screen; ``rect`` (a global QRect) is kept
    with it so the outer script can crop the dock out of it."""
    QApplication.processEvents()
    path = os.path.join(OUT, "%s_%s.png" % (TAG, name))
    subprocess.run(["import", "-window", "root", path], check=False, timeout=60)
    report["screenshots"][name] = {"path": path, "crop": rect_list(rect) if rect else None}
    log("screenshot " + path)


def rect_list(r):
    return [r.x(), r.y(), r.width(), r.height()]


def screen_rect():
    return QApplication.primaryScreen().geometry()


def global_rect(widget):
    return QRect(widget.mapToGlobal(QPoint(0, 0)), widget.size())


def on_screen(widget) -> bool:
    """Shown, and its whole rectangle inside the screen."""
    return widget.isVisible() and screen_rect().contains(global_rect(widget))


def xclick(x, y):
    subprocess.run(["xdotool", "mousemove", "--sync", str(int(x)), str(int(y)), "click", "1"],
                   check=False, timeout=30)


def click_widget(widget, fx=0.5, fy=0.5):
    g = global_rect(widget)
    xclick(g.x() + g.width() * fx, g.y() + g.height() * fy)


def main_window():
    return iface.mainWindow()


def photo_view(dock):
    for w in dock.findChildren(QWidget):
        if type(w).__name__ == "PhotoView":
            return w
    return None


def dock_buttons(dock):
    found = {}
    for b in dock.findChildren(QAbstractButton):
        text = b.text().replace("&", "")
        if text in DOCK_BUTTONS and text not in found:
            found[text] = b
    return found


def toolbar_button(text):
    """The DirectGeo toolbar's button of the action ``text``."""
    bar = main_window().findChild(QToolBar, "DirectGeoToolbar")
    if bar is None:
        return None, None
    for action in bar.actions():
        if action.text().replace("&", "") == text:
            return action, bar.widgetForAction(action)
    return None, None


def use_toolbar(text):
    """Click the toolbar button (xdotool); trigger the action when the
    button is not on the screen (toolbar overflow)."""
    action, button = toolbar_button(text)
    if action is None:
        raise RuntimeError("no DirectGeoToolbar action %r" % text)
    if button is not None and on_screen(button):
        click_widget(button)
        return "clicked"
    action.trigger()
    return "triggered (button not on screen)"


def layout_measures(dock, label):
    """The numbers of the layout now: photo view on screen, main window,
    status bar, the dock's buttons."""
    QApplication.processEvents()
    main = main_window()
    view = photo_view(dock)
    screen = screen_rect()
    m = {"screen": [screen.width(), screen.height()],
         "frame": rect_list(main.frameGeometry()),
         "frame_height": main.frameGeometry().height(),
         "min_height": main.minimumSizeHint().height() + (main.frameGeometry().height()
                                                          - main.height()),
         "maximized": bool(main.windowState() & Qt.WindowState.WindowMaximized)}
    if view is not None:
        g = global_rect(view).intersected(screen)
        visible = view.visibleRegion().boundingRect()
        m["view_height"] = view.height()
        m["view_on_screen_height"] = min(g.height(), visible.height()) if view.isVisible() else 0
        m["view_width"] = view.width()
    bar = main.statusBar()
    m["status_bar"] = rect_list(global_rect(bar))
    m["status_bar_on_screen"] = on_screen(bar)
    # The measurement's buttons live on the Points tab: while another tab is
    # in front they are where that tab's page is, the dock's results widget.
    m["buttons_on_screen"] = {t: on_screen(b) if b.isVisible() else on_screen(dock.results)
                              for t, b in dock_buttons(dock).items()}
    m["dock"] = rect_list(global_rect(dock))
    results = main.findChild(QDockWidget, "ResultsViewer")
    m["results_viewer"] = rect_list(global_rect(results)) if results is not None else None
    m["message"] = dock.message
    report["measures"][label] = m
    log("measures %s: %s" % (label, m))
    return m


def grid_to_screen(x, y, epsg):
    """The global screen position of the grid point (x, y) on the canvas."""
    canvas = iface.mapCanvas()
    ct = QgsCoordinateTransform(QgsCoordinateReferenceSystem("EPSG:%d" % epsg),
                                canvas.mapSettings().destinationCrs(), QgsProject.instance())
    p = ct.transform(QgsPointXY(x, y))
    px = canvas.getCoordinateTransform().transform(p)
    return canvas.mapToGlobal(QPoint(int(round(px.x())), int(round(px.y())))), p


def map_pixel_in(message):
    """(col, row) from "The map point is at col C, row R of NAME.", else None."""
    m = re.search(r"col (-?[\d.]+), row (-?[\d.]+) of", message)
    return (float(m.group(1)), float(m.group(2))) if m else None


def ground_enum():
    from directgeo.core.codes import Ground  # the plugin's own enum for set_ground
    return Ground


def photos(folder):
    return sorted(p for p in glob.glob(os.path.join(folder, "*"))
                  if p.lower().endswith((".jpg", ".jpeg")))


def wait_dialog_log(dialog, seconds=120):
    """The text of an algorithm dialog's log once its run ends."""
    log_widget = None
    for w in dialog.findChildren(QTextEdit):
        if w.objectName() == "txtLog":
            log_widget = w
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        QApplication.processEvents()
        text = log_widget.toPlainText() if log_widget is not None else ""
        if "Execution completed" in text or "Execution failed" in text:
            for _ in range(20):  # the messages after the end of the run
                QApplication.processEvents()
                time.sleep(0.05)
            return log_widget.toPlainText()
        time.sleep(0.1)
    return log_widget.toPlainText() if log_widget is not None else "(no log widget)"


# -- the scenario ---------------------------------------------------------------
def russian(main):
    """The dock opened (its action's text is Russian here: triggered, not
    looked up) on the sample photos with a click, the Processing Toolbox's
    DirectGeo group in view: the screenshot README shows."""
    import qgis.utils

    qgis.utils.plugins["directgeo"].dock_action.trigger()
    yield 2500
    dock = main.findChild(QDockWidget, "DirectGeoPhotoDock")
    assert dock.open_folder(SAMPLE)
    yield 2500
    view = photo_view(dock)
    p = view.mapToGlobal(view.rect().center())
    xclick(p.x(), p.y())
    yield 2000
    shot("russian")
    toolbox = main.findChild(QDockWidget, "ProcessingToolbox")
    toolbox.raise_()
    from qgis.PyQt.QtWidgets import QTreeView

    for tree in toolbox.findChildren(QTreeView):   # the DirectGeo group opened, others shut
        model = tree.model()
        for row in range(model.rowCount()):
            index = model.index(row, 0)
            if model.data(index) == "DirectGeo":
                tree.collapseAll()
                tree.expandRecursively(index)
                tree.scrollTo(index)
    yield 1500
    shot("russian_toolbox")


def scenario():
    deadline = time.monotonic() + 90
    while not (plugins.get("directgeo") and plugins.get("processing")):
        if time.monotonic() > deadline:
            raise RuntimeError("the directgeo or processing plugin did not load: %s"
                               % sorted(plugins))
        yield 500
    yield 3000
    main = main_window()
    log("QGIS ready; main window %s, maximized %s" % (
        rect_list(main.frameGeometry()), bool(main.windowState() & Qt.WindowState.WindowMaximized)))
    # A fresh profile opens QGIS in a window smaller than the screen; one
    # works with it maximized (the trial: 975 px of 1000).
    main.showMaximized()
    yield 2000

    # Processing Toolbox and Results Viewer docked on the right.
    right = Qt.DockWidgetArea.RightDockWidgetArea
    toolbox = main.findChild(QDockWidget, "ProcessingToolbox")
    results = main.findChild(QDockWidget, "ResultsViewer")
    for dock in (toolbox, results):
        if dock is None:
            raise RuntimeError("no Processing Toolbox or Results Viewer dock")
        dock.setFloating(False)
        main.addDockWidget(right, dock)
        dock.show()
    yield 1500
    report["measures"]["before_dock_frame_height"] = main.frameGeometry().height()
    shot("00_start")
    if ONLY_RUSSIAN:
        yield from russian(main)
        return

    how = use_toolbar("DirectGeo photo")
    yield 2500
    dock = main.findChild(QDockWidget, "DirectGeoPhotoDock")
    if dock is None:
        raise RuntimeError("the toolbar's DirectGeo photo (%s) opened no DirectGeoPhotoDock"
                           % how)
    log("dock opened: " + how)
    tabbed = [d.objectName() for d in main.tabifiedDockWidgets(dock)]
    check("tabified", "Dock tabified with the Processing Toolbox", "ProcessingToolbox" in tabbed,
          "dock area %s, tabified with %s" % (int(main.dockWidgetArea(dock)), tabbed or "none"))
    layout_measures(dock, "dock_opened")
    if ONLY_WALKTHROUGH:
        yield from calibrate_walkthrough(dock)
        return

    # The sample photos: open, click three pixels on the photo.
    dock.open_folder(SAMPLE)
    yield 2500
    view = photo_view(dock)
    if view is None:
        raise RuntimeError("no PhotoView in the dock")
    shot("01_sample_open", global_rect(dock))
    for fx, fy in ((0.35, 0.40), (0.62, 0.45), (0.55, 0.72)):
        click_widget(view, fx, fy)
        yield 900
    n_points = len(dock.points)
    log("3 clicks on the photo: %d point(s); message %r" % (n_points, dock.message))
    report["measures"]["sample_points"] = n_points
    shot("02_sample_clicks", global_rect(dock))

    # The dock's points layer, saved to memory.
    if FULL:
        layer = dock.save_points(None) if dock.points else None
        check_points_style(layer)

    # Map → photo: the tool from the toolbar, a click on the canvas where the
    # last clicked pixel lies on the ground; it should come back to that pixel.
    if dock.points:
        yield from map_to_photo_round_trip(dock, "sample")
    shot("03_sample_map_to_photo", global_rect(dock))
    with_list = layout_measures(dock, "map_to_photo_list")

    if FULL:
        # The message line comes and goes: the photo keeps its size.
        with_message = with_list.get("view_height")
        buttons = dock_buttons(dock)
        if "Clear" in buttons and on_screen(buttons["Clear"]):
            click_widget(buttons["Clear"])
            how = "Clear clicked"
        else:
            dock.clear_points()
            how = "clear_points() (the Clear button is not on the screen)"
        yield 1200
        cleared = layout_measures(dock, "cleared")
        check("clear_message", "No old message after Clear", dock.message == "",
              "%s; message before %r, after %r" % (how, with_list["message"], dock.message))
        log("photo view %s px with the map point's list and message, %s px after Clear" % (
            with_message, cleared.get("view_height")))
        shot("04_sample_cleared", global_rect(dock))
        yield from no_project_crs(dock, cleared.get("view_height"))

    if P4RTK and os.path.isdir(P4RTK):
        yield from p4rtk(dock)
    else:
        for key, name in (("oblique_note", "Footprint note of an oblique frame on a small DSM"),
                          ("nadir_off_dem", "A nadir photo wholly off the DEM: no footprint"),
                          ("second_utm_zone", "Map → photo with a second folder in another "
                                              "UTM zone"),
                          ("ground_change_message", "No old message after a ground change")):
            if FULL:
                check(key, name, None, "../shared/data absent")

    if FULL:
        yield from fixed_z(dock)
        yield from processing_checks()

    # The layout at the end (with the map point's list), and the dock for README.
    dock.raise_()
    yield 1500
    layout_measures(dock, "final")
    shot("09_final", global_rect(dock))
    if FULL:
        yield from calibrate_walkthrough(dock)


def check_points_style(layer):
    name = "The dock's \"DirectGeo points\" layer styled"
    if layer is None:
        check("points_style", name, False, "save_points(None) returned no layer")
        return
    renderer = layer.renderer()
    symbol = renderer.symbol() if hasattr(renderer, "symbol") else None
    props = symbol.symbolLayer(0).properties() if symbol is not None else {}
    default = QgsSymbol.defaultSymbol(QgsWkbTypes.GeometryType.PointGeometry)
    default_props = default.symbolLayer(0).properties()
    same = all(props.get(k) == default_props.get(k) for k in ("name", "size", "outline_color"))
    try:
        from directgeo.adapter.styles import GROUND_POINT
        like_tool = all(props.get(k) == v for k, v in GROUND_POINT.items()
                        if k in ("name", "size", "color"))
    except ImportError:
        like_tool = None
    check("points_style", name, not same,
          "layer %r: %s, marker %s size %s colour %s (QGIS's default: %s size %s); same "
          "marker as pixelstoground's output: %s" % (
              layer.name(), renderer.type(), props.get("name"), props.get("size"),
              props.get("color"), default_props.get("name"), default_props.get("size"),
              like_tool))


def map_to_photo_round_trip(dock, label, key=None):
    """Click the last measured point on the canvas with the map → photo tool
    (checked as ``key`` = (key, name) when given); returns what was seen."""
    p = dock.points[-1]
    how = use_toolbar("Map to photo")
    yield 800
    pos, map_xy = grid_to_screen(p.x, p.y, p.epsg)
    canvas = iface.mapCanvas()
    if not global_rect(canvas).contains(pos):
        canvas.setCenter(map_xy)
        canvas.refresh()
        yield 1500
        pos, map_xy = grid_to_screen(p.x, p.y, p.epsg)
    xclick(pos.x(), pos.y())
    yield 2000
    pixel = map_pixel_in(dock.message)
    # One screen pixel on the canvas is some decimetres on the ground: a
    # few photo pixels back.
    delta = (None if pixel is None
             else ((pixel[0] - p.col) ** 2 + (pixel[1] - p.row) ** 2) ** 0.5)
    saw = ("tool %s; clicked the canvas at (%d, %d) on point %d (col %.1f, row %.1f of %s); "
           "message %r; back %.1f px from it" % (
               how, pos.x(), pos.y(), len(dock.points), p.col, p.row, p.photo, dock.message,
               delta if delta is not None else float("nan")))
    log("map → photo %s: %s" % (label, saw))
    report["measures"]["map_to_photo_" + label] = {"message": dock.message, "delta_px": delta,
                                                  "target": getattr(dock, "target", None)}
    if key:
        check(key[0], key[1], delta is not None and delta < 25.0, saw)
    return saw


def no_project_crs(dock, quiet_height):
    """A map → photo click while the project has no CRS: refused with a
    reason, not read as UTM metres.  The refusal is a message and nothing
    else: the photo view should keep the height it had without one
    (``quiet_height``)."""
    project = QgsProject.instance()
    old = project.crs()
    before = getattr(dock, "target", None)
    project.setCrs(QgsCoordinateReferenceSystem())
    yield 1000
    canvas_crs = iface.mapCanvas().mapSettings().destinationCrs()
    lon, lat = 98.5480, 29.8885  # the sample photos' site, in the numbers a lon/lat map has
    dock.show_map_point(QgsPointXY(lon, lat))
    yield 1000
    message, after = dock.message, getattr(dock, "target", None)
    loud_height = photo_view(dock).height()
    check("message_resize", "The photo keeps its size as the message line comes and goes",
          quiet_height == loud_height,
          "photo view %s px tall with no message, %s px with %r (nothing else changed)" % (
              quiet_height, loud_height, message[:70]))
    shot("04b_no_project_crs", global_rect(dock))
    ok = bool(message) and "off the DEM" not in message and after == before
    check("no_project_crs", "Map → photo with no project CRS", ok,
          "canvas CRS valid: %s; show_map_point(%.4f, %.4f): message %r; map point %s → %s" % (
              canvas_crs.isValid(), lon, lat, message, before, after))
    project.setCrs(old)
    yield 1000


def p4rtk(dock):
    """The real oblique frames with their DSM as the dock's ground."""
    Ground = ground_enum()
    frames = photos(P4RTK)
    dsm = QgsRasterLayer(os.path.join(P4RTK, "dsm.tif"), "dsm")
    QgsProject.instance().addMapLayer(dsm)
    dock.open_folder(P4RTK)
    yield 1500
    dock.set_ground(Ground.DEM, layer=dsm)
    yield 2500
    notes = {}
    for frame in frames:
        dock.open_photo(frame)
        yield 1500
        notes[os.path.basename(frame)] = dock.message
    if FULL:
        lying = [n for n, t in notes.items() if "horizon" in t]
        check("oblique_note", "Footprint note of an oblique frame (−60°) on a small DSM: off the "
              "DEM, not the horizon", not lying and any("off the DEM" in t for t in
                                                      notes.values()),
              "; ".join("%s: %r" % kv for kv in notes.items()))
    partly = next((f for f in frames if "off the DEM" in notes[os.path.basename(f)]), frames[0])
    dock.open_photo(partly)
    yield 2000
    if FULL:
        before = dock.message
        dock.set_ground(Ground.PLANE)
        yield 1500
        after = dock.message
        check("ground_change_message", "No old message after a ground change",
              "off the DEM" in before and "off the DEM" not in after,
              "%s on the DSM: %r; after set_ground(PLANE): %r" % (
                  os.path.basename(partly), before, after))
        dock.set_ground(Ground.DEM, layer=dsm)
        yield 2500
    view = photo_view(dock)
    for fx, fy in ((0.40, 0.55), (0.60, 0.60)):
        click_widget(view, fx, fy)
        yield 1000
    shot("05_p4rtk_dsm", global_rect(dock))
    if not dock.points:
        if FULL:
            check("second_utm_zone", "Map → photo with a second folder in another UTM zone",
                  False, "no ground point from two clicks on %s" % os.path.basename(partly))
        return
    yield from map_to_photo_round_trip(
        dock, "p4rtk", ("map_to_photo_dsm", "Map → photo on the DSM lands on the clicked pixel")
        if FULL else None)
    # The whole site in view for the screenshot (README's).
    canvas = iface.mapCanvas()
    ct = QgsCoordinateTransform(dsm.crs(), canvas.mapSettings().destinationCrs(),
                                QgsProject.instance())
    extent = ct.transformBoundingBox(dsm.extent())
    extent.scale(1.3)
    canvas.setExtent(extent)
    canvas.refresh()
    yield 2500
    shot("06_p4rtk_map_to_photo", global_rect(dock))
    layout_measures(dock, "p4rtk_map_to_photo")
    if not FULL:
        return
    first = dock.message
    target = getattr(dock, "target", None)
    dock.open_folder(SAMPLE)   # UTM 47N
    yield 2500
    in_sample = dock.message
    target_sample = getattr(dock, "target", None)
    dock.open_folder(P4RTK)    # UTM 51N again
    yield 2500
    dock.open_photo(partly)
    yield 2500
    again = dock.message
    a, b = map_pixel_in(first), map_pixel_in(again)
    delta = None if a is None or b is None else ((a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2) ** 0.5
    check("second_utm_zone", "Map → photo with a second folder in another UTM zone "
          "(51N → 47N → 51N)", delta is not None and delta < 1.0,
          "first %r; map point %s; in the sample folder (47N): %s, %r; back in p4rtk-oblique: "
          "%r (%s px from the first)" % (first, target, target_sample,
                                     in_sample, again, "%.2f" % delta if delta is not None
                                     else "no pixel"))
    dock.clear_points()
    yield 500

    # A nadir photo wholly off the DEM (the P1 frame, far from Taiwan's DSM).
    if P1 and os.path.isdir(P1):
        dock.open_folder(P1)
        yield 2000
        dock.set_ground(Ground.DEM, layer=dsm)
        yield 2500
        msg = dock.message
        check("nadir_off_dem", "A nadir photo wholly off the DEM says no footprint",
              "no footprint" in msg.lower(), "P1 nadir frame on the Taiwan DSM: %r" % msg)
        shot("07_p1_off_dem", global_rect(dock))
    else:
        check("nadir_off_dem", "A nadir photo wholly off the DEM says no footprint", None,
              "../shared/data/p1-nadir absent")


def fixed_z(dock):
    """A fixed Z of another site (the P1's 25.31 m) on a Taiwan frame (or on
    the sample photos, high in the mountains, without the shared data)."""
    Ground = ground_enum()
    folder = P4RTK if P4RTK and os.path.isdir(P4RTK) else SAMPLE
    dock.open_folder(folder)
    yield 2000
    dock.set_ground(Ground.Z, z=FAR_Z_M)
    yield 1500
    msg = dock.message
    check("fixed_z_far", "A fixed Z carried over to a far site is flagged",
          "fixed Z" in msg, "%s with fixed Z %.2f m: %r" % (
              os.path.basename(photos(folder)[0]), FAR_Z_M, msg))
    shot("08_fixed_z", global_rect(dock))
    dock.set_ground(Ground.PLANE)
    yield 1000


def processing_checks():
    import processing
    registry = QgsApplication.processingRegistry()
    provider = registry.providerById("directgeo")
    with_photos, lacking, labels, choosers = [], [], {}, set()
    for alg in provider.algorithms():
        photos_def = photo_folder_parameter(alg)
        if photos_def is None:
            continue
        with_photos.append(alg.name())
        labels[alg.name()] = photos_def.description()
        choosers.add("folder-only" if photos_def.behavior()
                     == QgsProcessingParameterFile.Behavior.Folder else "file")
        if alg.parameterDefinition("PHOTO_PATTERN") is None:
            lacking.append(alg.name())

    # photometadata in its dialog, one photo chosen by PHOTO_PATTERN: to
    # the dialog's default (a temporary layer), then to a GeoPackage file.
    one = os.path.basename(photos(SAMPLE)[0])
    out = os.path.join(OUT, "%s_photometadata.gpkg" % TAG)
    if os.path.exists(out):
        os.remove(out)
    loaded = {}
    for destination in ("TEMPORARY_OUTPUT", out):
        before = set(QgsProject.instance().mapLayers())
        dialog = processing.createAlgorithmDialog("directgeo:photometadata", {
            "INPUT": SAMPLE, "PHOTO_PATTERN": one, "OUTPUT": destination})
        dialog.show()
        yield 1000
        dialog.runAlgorithm()
        text = wait_dialog_log(dialog)
        yield 1500
        new = [QgsProject.instance().mapLayer(i)
               for i in set(QgsProject.instance().mapLayers()) - before]
        loaded[destination] = ([lyr for lyr in new if lyr is not None
                                and lyr.type() == lyr.VectorLayer], text)
        dialog.close()
        yield 500
    new, text = loaded["TEMPORARY_OUTPUT"]
    counts = {lyr.name(): lyr.featureCount() for lyr in new}
    check("photo_pattern", "One photo chosen in the dialogs (PHOTOS labelled a folder; "
          "PHOTO_PATTERN)", not lacking and bool(with_photos) and list(counts.values()) == [1],
          "a photo folder parameter on %d algorithms, labelled %s, its \"…\" %s; PHOTO_PATTERN "
          "missing on %s; photometadata dialog with PHOTO_PATTERN=%s loaded %s" % (
              len(with_photos), sorted(set(labels.values())), "/".join(sorted(choosers)),
              lacking or "none", one, counts))
    styled = []
    for lyr in new:
        renderer = lyr.renderer()
        symbol = renderer.symbol() if hasattr(renderer, "symbol") else None
        angle = symbol.dataDefinedAngle() if symbol is not None else None
        styled.append("%s: %s, angle %s" % (
            lyr.name(), renderer.type(),
            angle.asExpression() if angle is not None and angle.isActive() else "fixed"))
    check("metadata_style", "photometadata output styled (cameras rotated by yaw)",
          bool(new) and all("yaw" in s for s in styled), "; ".join(styled) or
          "no layer loaded; log: %r" % text[-300:])
    gpkg_layers, text = loaded[out]
    check("dialog_gpkg", "photometadata from its dialog to a GeoPackage file is loaded",
          [lyr.featureCount() for lyr in gpkg_layers] == [1],
          "%s: loaded %s; end of the log: %r" % (
              os.path.basename(out), {lyr.name(): lyr.featureCount() for lyr in gpkg_layers},
              " ".join(text.split())[-260:]))

    # calibrate: its dialog at its default size, then a run without a report
    # and a failed one.
    calibration = os.path.join(OUT, "%s_calibration.json" % TAG)
    if os.path.exists(calibration):
        os.remove(calibration)
    dialog = processing.createAlgorithmDialog("directgeo:calibrate", {
        "PHOTOS": SAMPLE, "REFERENCE": os.path.join(SAMPLE, "reference.geojson"),
        "OUTPUT": calibration})
    dialog.show()
    yield 2000
    sideways = []
    for area in dialog.findChildren(QScrollArea):
        if area.isVisible():
            bar = area.horizontalScrollBar()
            sideways.append((area.width(), bar.isVisible(), bar.maximum()))
    check("calibrate_hscroll", "No sideways scroll in the calibrate dialog at its default size",
          bool(sideways) and not any(visible or maximum > 0 for _, visible, maximum in sideways),
          "dialog %d × %d; scroll areas (width, horizontal bar shown, its range): %s" % (
              dialog.width(), dialog.height(), sideways))
    shot("10_calibrate_dialog", QRect(dialog.frameGeometry()))
    dialog.runAlgorithm()
    ok_text = wait_dialog_log(dialog, 300)
    dialog.close()
    yield 500
    dialog = processing.createAlgorithmDialog("directgeo:calibrate", {
        "PHOTOS": SAMPLE, "REFERENCE": os.path.join(SAMPLE, "reference.geojson"),
        "PHOTO_PATTERN": "no_such_photo_*", "OUTPUT": calibration + ".failed.json"})
    dialog.show()
    yield 1000
    dialog.runAlgorithm()
    fail_text = wait_dialog_log(dialog, 120)
    yield 500
    dialog.close()
    html_ok, html_fail = "HTML output" in ok_text, "HTML output" in fail_text
    check("no_html_message", "No \"HTML output\" message when no report was written",
          not html_ok and not html_fail and "Execution completed" in ok_text,
          "run without REPORT: %s, \"HTML output\" said: %s; failed run (PHOTO_PATTERN matches "
          "nothing): %r, \"HTML output\" said: %s" % (
              "completed" if "Execution completed" in ok_text else "did not complete: %r"
              % ok_text[-200:], html_ok, last_error(fail_text), html_fail))
    yield 500


def photo_folder_parameter(alg):
    """The algorithm's photos parameter (PHOTOS; photometadata's INPUT): a
    file parameter whose name or label says photos."""
    for d in alg.parameterDefinitions():
        if (isinstance(d, QgsProcessingParameterFile)
                and ("PHOTOS" in d.name() or "photo" in d.description().lower())):
            return d
    return None


def last_error(text):
    lines = [ln for ln in text.splitlines() if ln.strip()]
    errors = [ln for ln in lines if "rror" in ln or "No photo" in ln]
    return (errors or lines or [""])[-1][:200]


# -- the calibration walkthrough (issues 16 and 17) --------------------------------
# Frames of ../shared/data/p4rtk-oblique picked on (two pixels each, as
# fractions of the frame: the lower part, whose rays meet the small DSM) and
# the one held out, whose pixel → ground error is measured before and after.
PICK_FRAMES = ("100_0005_0018", "100_0005_0136", "100_0005_0140")
HELD_OUT = "100_0005_0142"
PICK_FRACTIONS = ((0.30, 0.72), (0.68, 0.80), (0.55, 0.62), (0.22, 0.88), (0.75, 0.66),
                  (0.45, 0.85))
PICKS_PER_FRAME = 2
WHEEL_NOTCHES = 6          # each zooms the photo by √2: 8× the fitted view
MAP_SCALE = 1500           # 1:1500 while clicking a control point on the map
WIDER_DOCK_PX = 560        # the dock dragged this wide for the table's columns
TABLE_ROOM_PX = 150        # and the photo / tabs splitter dragged this far up


def xdrag(x0, y0, x1, y1, steps=8):
    """A left-button drag from (x0, y0) to (x1, y1), in steps (Qt sees moves)."""
    args = ["xdotool", "mousemove", "--sync", str(int(x0)), str(int(y0)), "mousedown", "1"]
    for k in range(1, steps + 1):
        args += ["mousemove", "--sync", str(int(x0 + (x1 - x0) * k / steps)),
                 str(int(y0 + (y1 - y0) * k / steps)), "sleep", "0.05"]
    subprocess.run(args + ["mouseup", "1"], check=False, timeout=30)


def table_measures(panel, label):
    """How much of the Control points table and its summary is seen."""
    QApplication.processEvents()
    table, summary = panel.table, panel.summary
    row_h = table.rowHeight(0) if table.rowCount() else table.verticalHeader().defaultSectionSize()
    m = {"table": [table.width(), table.height()], "viewport_height": table.viewport().height(),
         "rows": table.rowCount(), "rows_seen": table.viewport().height() / max(1, row_h),
         "columns_seen": [table.horizontalHeaderItem(c).text() for c in range(table.columnCount())
                          if 0 <= table.columnViewportPosition(c) and
                          table.columnViewportPosition(c) + table.columnWidth(c)
                          <= table.viewport().width()],
         "summary_height": summary.height(),
         "summary_needs": summary.heightForWidth(summary.width()) if summary.isVisible() else 0}
    report["measures"]["cp_table_" + label] = m
    log("control-point table %s: %s" % (label, m))
    return m


def make_room(dock, room):
    """Widen the dock (the main window's separator) and give the tabs more
    of its height (the photo / tabs splitter), with drags as a user does;
    what was done is appended to ``room``."""
    main, canvas = main_window(), iface.mapCanvas()
    d, c = global_rect(dock), global_rect(canvas)
    x, y = (c.right() + d.left()) / 2.0, d.center().y()
    xdrag(x, y, x - (WIDER_DOCK_PX - d.width()), y)
    yield 1000
    how = ["dock %d → %d px wide by a drag" % (d.width(), dock.width())]
    if dock.width() < WIDER_DOCK_PX - 40:
        main.resizeDocks([dock], [WIDER_DOCK_PX], Qt.Orientation.Horizontal)
        yield 1000
        how.append("then resizeDocks (the drag did not take): %d px" % dock.width())
    view = photo_view(dock)
    splitter = next(s for s in dock.findChildren(QSplitter) if s.indexOf(view) == 0)
    handle = global_rect(splitter.handle(1))
    before = splitter.sizes()
    xdrag(handle.center().x(), handle.center().y(), handle.center().x(),
          handle.center().y() - TABLE_ROOM_PX)
    yield 1000
    how.append("photo / tabs %s → %s px by a drag" % (before, splitter.sizes()))
    if splitter.sizes()[1] < before[1] + TABLE_ROOM_PX // 2:
        splitter.setSizes([before[0] - TABLE_ROOM_PX, before[1] + TABLE_ROOM_PX])
        yield 1000
        how.append("then setSizes (the drag did not take): %s" % splitter.sizes())
    log("; ".join(how))
    room.append("; ".join(how))


def scroll_table_right(table):
    """Clicks in the table's horizontal scroll bar, right of its handle,
    until the last columns (the residuals) are in view."""
    bar = table.horizontalScrollBar()
    clicks = 0
    while bar.isVisible() and bar.value() < bar.maximum() and clicks < 8:
        g = global_rect(bar)
        xclick(g.right() - 20, g.center().y())
        clicks += 1
        yield 400
    if bar.value() < bar.maximum():
        bar.setValue(bar.maximum())
        yield 300
        log("table scrolled by setValue after %d clicks" % clicks)
    log("table scrolled right by %d clicks: %d of %d" % (clicks, bar.value(), bar.maximum()))


def union_rect(*widgets):
    r = QRect()
    for w in widgets:
        r = r.united(global_rect(w))
    return r.intersected(screen_rect())


def use_button(button, fallback):
    """Click ``button`` (xdotool) when it is on the screen, else ``fallback()``."""
    if button.isVisible() and on_screen(button) and button.isEnabled():
        click_widget(button)
        return "clicked"
    fallback()
    return "called (button %s)" % ("disabled" if not button.isEnabled() else "not on screen")


def use_tab(tabs, text):
    """Bring the tab whose text starts with ``text`` forward with clicks: its
    label, after the tab bar's scroll arrows when it is scrolled away."""
    index = next((i for i in range(tabs.count()) if tabs.tabText(i).startswith(text)), -1)
    if index < 0:
        raise RuntimeError("no %r tab in the dock" % text)
    bar = tabs.tabBar()
    arrows = [b for b in bar.findChildren(QToolButton) if b.isVisible()]
    room = bar.width() - sum(b.width() for b in arrows)
    scrolled = 0
    for _ in range(tabs.count()):
        rect = bar.tabRect(index)
        if rect.left() >= 0 and rect.right() <= room:
            break
        arrow = next((b for b in arrows if b.arrowType() == (
            Qt.ArrowType.RightArrow if rect.left() >= 0 else Qt.ArrowType.LeftArrow)), None)
        if arrow is None or not arrow.isEnabled():
            break
        click_widget(arrow)
        QApplication.processEvents()
        scrolled += 1
    rect = bar.tabRect(index)
    if rect.left() >= 0 and rect.right() <= room:
        centre = bar.mapToGlobal(rect.center())
        xclick(centre.x(), centre.y())
        QApplication.processEvents()
    if tabs.currentIndex() != index:
        tabs.setCurrentIndex(index)
        return "setCurrentIndex (the tab could not be clicked; %d arrow clicks)" % scrolled
    return "clicked%s" % (" after %d arrow click(s)" % scrolled if scrolled else "")


def zoom_photo_at(view, col, row, notches=WHEEL_NOTCHES):
    """Wheel-zoom the photo about the pixel (col, row), as a user does."""
    p = view.mapToGlobal(view.image_to_view(col, row).toPoint())
    subprocess.run(["xdotool", "mousemove", "--sync", str(p.x()), str(p.y()), "click",
                    "--repeat", str(notches), "--delay", "60", "4"], check=False, timeout=30)


def click_pixel(view, col, row):
    """A click on the pixel (col, row) where the view shows it now."""
    p = view.mapToGlobal(view.image_to_view(col, row).toPoint())
    xclick(p.x(), p.y())


def centre_map(x, y, epsg, scale=MAP_SCALE):
    """The canvas centred on the grid point (x, y) at 1:``scale``."""
    canvas = iface.mapCanvas()
    _, map_xy = grid_to_screen(x, y, epsg)
    canvas.setCenter(map_xy)
    canvas.zoomScale(scale)
    canvas.refresh()


def show_grid_rect(rect, epsg):
    """The canvas on ``rect`` of the grid ``epsg`` (whatever the canvas CRS)."""
    canvas = iface.mapCanvas()
    ct = QgsCoordinateTransform(QgsCoordinateReferenceSystem("EPSG:%d" % epsg),
                                canvas.mapSettings().destinationCrs(), QgsProject.instance())
    canvas.setExtent(ct.transformBoundingBox(rect))
    canvas.refresh()


def click_map(x, y, epsg):
    pos, _ = grid_to_screen(x, y, epsg)
    xclick(pos.x(), pos.y())
    return pos


class SfmGround:
    """The P4RTK frames' truth: the SfM cameras' rays on the DSM
    (tests/sfm_truth.py); the image corners' on a level plane at the DSM's
    median height (the top corners of a −60° frame fall beyond the DSM)."""

    def __init__(self, folder):
        import sys
        tests = os.path.join(ROOT, "tests")
        if tests not in sys.path:
            sys.path.insert(0, tests)
        from sfm_truth import UTM_EPSG, SfmTruth
        self.sfm, self.epsg = SfmTruth(folder), UTM_EPSG

    def size(self, shot):
        return self.sfm.width, self.sfm.height

    def ground(self, shot, col, row):
        """Grid points (N, 3) of pixels of ``shot`` and an ok mask."""
        return self.sfm.ground(shot, col, row)

    def corners(self, shot):
        """{TL, TR, BR, BL: grid (x, y) or None} of the image's corners."""
        import numpy as np

        from directgeo.core.geometry import camera
        t = self.sfm
        r, centre = t.shots[shot]
        c_utm = t.enu_to_utm(centre)[0]
        z0 = float(np.nanmedian(t.dsm.heights))
        w, h = self.size(shot)
        pixels = {"TL": (0.0, 0.0), "TR": (w, 0.0), "BR": (w, h), "BL": (0.0, h)}
        rays = camera.pixel_to_ray(t.intrinsics, np.array([c for c, _ in pixels.values()]),
                                   np.array([rr for _, rr in pixels.values()]))
        out = {}
        for name, far in zip(pixels, t.enu_to_utm(centre + 1000.0 * (rays @ r))):
            d = far - c_utm
            k = (z0 - c_utm[2]) / d[2]
            out[name] = tuple((c_utm + k * d)[:2]) if k > 0 else None
        return out


class FootprintGround:
    """The sample photos' truth without ../shared/data: each photo's
    reference footprint (sample_data/paper/reference.geojson, the paper's
    surveyed footprints) as the projective map of its image corners — what a
    nadir photo of level ground is.  The polygon's vertex order is taken as
    the one nearest the dock's metadata footprint."""

    def __init__(self, dock, reference):
        import numpy as np

        self.epsg = dock.session.epsg
        layer = QgsVectorLayer(reference, "reference", "ogr")
        ct = QgsCoordinateTransform(layer.crs(), QgsCoordinateReferenceSystem(
            "EPSG:%d" % self.epsg), QgsProject.instance())
        self.h, self.sizes = {}, {}
        for feature in layer.getFeatures():
            path = dock.session.path_of(str(feature["photo"]))
            geometry = feature.geometry()
            if path is None or geometry.isEmpty():
                continue
            ring = (geometry.asMultiPolygon()[0][0] if geometry.isMultipart()
                    else geometry.asPolygon()[0])[:4]
            ground = np.array([[q.x(), q.y()] for q in (ct.transform(p) for p in ring)])
            meta = dock.session.meta(path)
            w, h = float(meta.width), float(meta.height)
            image = np.array([[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]])
            seen = [dock.session.pixel_point(path, c, rr) for c, rr in image]
            seen = np.array([[p.x, p.y] if p is not None else [np.nan, np.nan] for p in seen])
            orders = [np.roll(ground, k, axis=0) for k in range(4)]
            orders += [np.roll(ground[::-1], k, axis=0) for k in range(4)]
            best = min(orders, key=lambda g: np.nansum(np.hypot(*(g - seen).T)))
            shot = os.path.splitext(os.path.basename(path))[0]
            self.h[shot], self.sizes[shot] = homography(image, best), (w, h)

    def size(self, shot):
        return self.sizes[shot]

    def ground(self, shot, col, row):
        import numpy as np
        q = np.column_stack([np.ravel(col), np.ravel(row), np.ones(np.size(col))]) @ self.h[shot].T
        xy = q[:, :2] / q[:, 2:]
        return np.column_stack([xy, np.full(len(xy), np.nan)]), np.isfinite(xy).all(axis=1)

    def corners(self, shot):
        w, h = self.size(shot)
        names = ("TL", "TR", "BR", "BL")
        g, _ = self.ground(shot, [0.0, w, w, 0.0], [0.0, 0.0, h, h])
        return {n: tuple(p[:2]) for n, p in zip(names, g)}


def homography(src, dst):
    """The 3 × 3 projective map of four points ``src`` onto ``dst`` (DLT)."""
    import numpy as np
    a, b = [], []
    for (x, y), (u, v) in zip(src, dst):
        a += [[x, y, 1, 0, 0, 0, -u * x, -u * y], [0, 0, 0, x, y, 1, -v * x, -v * y]]
        b += [u, v]
    return np.append(np.linalg.solve(np.array(a), np.array(b)), 1.0).reshape(3, 3)


def link_folder(source, names):
    """A folder of symbolic links to ``names`` of ``source``: the dock writes
    its control-point layer and calibration beside the photos, and neither
    ../shared/data nor sample_data may get them."""
    folder = os.path.join(OUT, "%s_walkthrough" % TAG)
    if os.path.isdir(folder):
        for name in os.listdir(folder):
            os.remove(os.path.join(folder, name))
    else:
        os.makedirs(folder)
    for name in names:
        os.symlink(os.path.join(source, name), os.path.join(folder, name))
    return folder


def held_out_error(dock, truth, path):
    """Median pixel → ground error (m) of the held-out frame against the
    truth, under the dock's mapping now (None when nothing could be had)."""
    import numpy as np
    shot = os.path.splitext(os.path.basename(path))[0]
    w, h = truth.size(shot)
    col, row = (g.ravel() for g in np.meshgrid(np.linspace(0.05, 0.95, 9) * w,
                                               np.linspace(0.05, 0.95, 7) * h))
    true_pts, ok_t = truth.ground(shot, col, row)
    xyz, ok, _ = dock.session.mapper(path).pixel_to_ground(col, row)
    good = np.asarray(ok) & ok_t
    if not good.any():
        return None, 0
    err = np.hypot(*(np.asarray(xyz)[good, :2] - true_pts[good, :2]).T)
    return float(np.median(err)), int(good.sum())


def calibrate_walkthrough(dock):
    """Issue 16's loop in the desktop: a control-point layer made in the
    dock, points picked with clicks in the zoomed photo and on the map (the
    true ground of each pixel: the SfM truth of the P4RTK frames on their
    DSM, else the sample photos' reference footprints), Calibrate, the photo
    on the map, a footprint half drawn; screenshots for README's "Calibrate
    your camera in QGIS"."""
    Ground = ground_enum()
    project = QgsProject.instance()
    dock.clear_points()
    real = bool(P4RTK and os.path.isdir(P4RTK))
    source = P4RTK if real else SAMPLE
    folder = link_folder(source, [os.path.basename(p) for p in photos(source)]
                         + (["dsm.tif"] if real else ["reference.geojson"]))
    dock.open_folder(folder)
    yield 1500
    dock.set_calibration_file(None)
    if real:
        truth = SfmGround(P4RTK)
        backdrop = QgsRasterLayer(os.path.join(folder, "dsm.tif"), "dsm (hillshade)")
        # Drawn as a hillshade (Layer Properties › Symbology): shapes to click on.
        backdrop.setRenderer(QgsHillshadeRenderer(backdrop.dataProvider(), 1, 315.0, 45.0))
        backdrop.resampleFilter().setZoomedInResampler(QgsBilinearRasterResampler())
        project.addMapLayer(backdrop)
        dock.set_ground(Ground.DEM, layer=backdrop)
        frames, held_out = PICK_FRAMES, HELD_OUT
    else:
        dock.set_ground(Ground.PLANE)
        yield 1000
        reference = os.path.join(folder, "reference.geojson")
        truth = FootprintGround(dock, reference)
        backdrop = QgsVectorLayer(reference, "reference footprints", "ogr")
        project.addMapLayer(backdrop)
        shots = sorted(truth.sizes)
        frames, held_out = shots[:3], shots[-1]
    epsg = truth.epsg
    grid = QgsCoordinateReferenceSystem("EPSG:%d" % epsg)
    project.setCrs(grid)  # the photos' grid: north up
    yield 2000
    if project.crs() != grid:  # QGIS gave an empty project its first layer's CRS since
        project.setCrs(grid)
        yield 1000
    log("walkthrough in %s: project CRS %s, canvas CRS %s" % (
        folder, project.crs().authid(), iface.mapCanvas().mapSettings().destinationCrs().authid()))
    dock.raise_()
    view, panel, canvas = photo_view(dock), dock.control.panel, iface.mapCanvas()
    how_tab = use_tab(dock.results, "Control points")
    yield 800
    how_new = use_button(panel.new_button, dock.control.new_layer)
    yield 1500
    layer = dock.control.flow.layer
    layer_path = layer.source().split("|")[0] if layer is not None else None
    check("cp_layer", "A control-point layer made through the dock (New layer)",
          layer is not None and os.path.dirname(layer_path) == folder
          and os.path.isfile(layer_path),
          "tab %s; New layer %s: %s; message %r" % (
              how_tab, how_new, layer_path and os.path.basename(layer_path), dock.message))
    if layer is None:
        return
    how_pick = use_button(panel.pick_button, lambda: dock.control.set_picking(True))
    yield 600
    picking = dock.control.picking and canvas.mapTool() is dock.control.tool
    log("pick %s: picking %s" % (how_pick, picking))

    paths = {os.path.splitext(os.path.basename(p))[0]: p for p in dock.session.paths}
    held = paths[held_out]
    before_held = held_out_error(dock, truth, held)
    picks, seen, prediction = [], [], {}
    default, room = None, []
    for k, shot_name in enumerate(frames):
        path = paths[shot_name]
        dock.open_photo(path)
        yield 1800
        order = PICK_FRACTIONS[2 * k:] + PICK_FRACTIONS[:2 * k]
        width, height = truth.size(shot_name)
        fractions = [(fx * width, fy * height) for fx, fy in order]
        cols, rows = zip(*fractions)
        ground, ok = truth.ground(shot_name, cols, rows)
        chosen = [(c, r, g) for c, r, g, o in zip(cols, rows, ground, ok) if o][:PICKS_PER_FRAME]
        for j, (col, row, g) in enumerate(chosen):
            n_before = len(dock.control.flow.points.rows())
            map_first = k == len(frames) - 1 and j == len(chosen) - 1
            if map_first:
                # The table seen as it opens; then the room a user makes for it.
                default = table_measures(panel, "default")
                yield from make_room(dock, room)
                yield 500
                # The map first: the crosshair in the photo says where the
                # mapping in use puts it; then the photo, zoomed in.
                centre_map(g[0], g[1], epsg)
                yield 1500
                click_map(g[0], g[1], epsg)
                yield 1200
                prediction["crosshair"] = view.crosshair
                view.fit()
                yield 300
                zoom_photo_at(view, col, row)
                yield 2500
                shot("11_cp_picking", union_rect(canvas, dock))
                click_pixel(view, col, row)
                yield 1200
            else:
                view.fit()
                yield 300
                zoom_photo_at(view, col, row)
                yield 2000
                click_pixel(view, col, row)
                yield 1000
                prediction.setdefault("cross", dock.control.flow.items.predicted.isVisible())
                centre_map(g[0], g[1], epsg)
                yield 1500
                click_map(g[0], g[1], epsg)
                yield 1200
            rows_now = dock.control.flow.points.rows()
            made = len(rows_now) == n_before + 1
            picks.append(made)
            seen.append("%s (%.0f, %.0f) %s: %s" % (
                shot_name[-4:], col, row, "map first" if map_first else "photo first",
                "row made" if made else "no row (%r)" % dock.message))
            log("control point %d: %s" % (len(picks), seen[-1]))
    rows_now = dock.control.flow.points.rows()
    pixel_err = []
    for r in rows_now:
        shot_name = os.path.splitext(r.photo)[0]
        g, ok = truth.ground(shot_name, [r.col], [r.row])
        if ok[0]:
            pixel_err.append(((g[0][0] - r.x) ** 2 + (g[0][1] - r.y) ** 2) ** 0.5)
    check("cp_rows", "Control points picked with clicks in the zoomed photo and on the map",
          len(rows_now) == len(picks) >= 4 and all(picks),
          "%d rows in %s from %d picks on %d frames: %s; each row's ground point %.2f m at "
          "most from the truth of its pixel" % (
              len(rows_now), os.path.basename(layer_path), len(picks), len(frames),
              "; ".join(seen), max(pixel_err) if pixel_err else float("nan")))
    check("cp_prediction", "The prediction shown while picking (a cross on the map after a "
          "photo click, a crosshair in the photo after a map click)",
          bool(prediction.get("cross")) and prediction.get("crosshair") is not None,
          "cross on the map after the first photo click: %s; crosshair after the map click: "
          "%s" % (prediction.get("cross"), prediction.get("crosshair")))

    # Calibrate: the dock's button; the points in view (the dock scales the
    # residual vectors to the canvas).
    xs, ys = [r.x for r in rows_now], [r.y for r in rows_now]
    show_grid_rect(QgsRectangle(min(xs), min(ys), max(xs), max(ys)).buffered(25.0), epsg)
    canvas.refresh()
    dock.control.set_picking(False)
    view.fit()
    yield 1500
    rms_before = dock.control.flow.rms()
    how_cal = use_button(panel.calibrate_button, dock.control.calibrate)
    deadline = time.monotonic() + 180
    while dock.control.last_rms is None and time.monotonic() < deadline \
            and not panel.summary.isVisible():
        yield 500
    yield 2000
    doc = dock.session.doc
    written = [f for f in os.listdir(folder) if f.endswith(".json")]
    check("cp_calibrated", "Calibrate through the dock writes a calibration and loads it",
          bool(written) and doc is not None and dock.calibration_edit.text() != "",
          "Calibrate %s; written %s; loaded: %s (%s method); summary %r" % (
              how_cal, written, doc is not None, (doc or {}).get("method"),
              panel.summary.text()))
    rms = dock.control.last_rms
    # The sample's reference footprints are the paper's rectangles, not a
    # pixel truth: what calibrating from them gives is told, not judged.
    check("cp_rms", "The points' RMS before → after calibrating (after smaller)",
          (rms is not None and rms[1][2] > 0 and rms[1][0] < rms[0][0]) if real else None,
          "before %s, after %s (m, px, n); before the click %s" % (
              rms and ["%.2f" % v for v in rms[0]], rms and ["%.2f" % v for v in rms[1]],
              ["%.2f" % v for v in rms_before]))
    after_held = held_out_error(dock, truth, held)
    check("cp_held_out", "The frame held out (%s) maps closer to the truth after it" % held_out,
          (None not in (before_held[0], after_held[0]) and after_held[0] < before_held[0])
          if real else None,
          "median pixel → ground error of a 9 × 7 pixel grid against %s: %.2f m before, "
          "%.2f m after (%d pixels)" % (
              "the SfM truth on the DSM" if real else "its reference footprint (the sample: "
              "no pixel truth, not judged)", before_held[0] or float("nan"),
              after_held[0] or float("nan"), after_held[1]))
    yield from scroll_table_right(panel.table)
    wide = table_measures(panel, "calibrated")
    default = default or wide
    narrow_needs = panel.summary.heightForWidth(default["table"][0])
    vectors = dock.control.flow.items.vectors.asGeometry()
    lengths_px = sorted(part.length() / canvas.mapUnitsPerPixel()
                        for part in vectors.asGeometryCollection()) if not vectors.isEmpty() \
        else []
    report["measures"]["cp_vectors_px"] = lengths_px
    check("cp_table_default", "The Control points table shows its rows as the dock opens "
          "(2 at least)", default["rows_seen"] >= min(default["rows"], 2),
          "table %s px (viewport %d px tall): %.1f of its %d rows and the columns %s seen; "
          "the summary needs %d px at that width" % (
              default["table"], default["viewport_height"], default["rows_seen"],
              default["rows"], "/".join(default["columns_seen"]), narrow_needs))
    residual_columns = {"res m", "res px", "LOO m"}
    check("cp_table", "After Calibrate the points' residuals and the whole summary can be seen "
          "(the dock widened, the splitter and the table's scroll bar dragged)",
          wide["rows_seen"] >= min(wide["rows"], 4)
          and residual_columns <= set(wide["columns_seen"])
          and wide["summary_height"] >= wide["summary_needs"],
          "%s; table %s px: %.1f of %d rows, columns %s; summary %d px of the %d it needs; "
          "residual vectors on the map %s px long" % (
              "; ".join(room), wide["table"], wide["rows_seen"], wide["rows"],
              "/".join(wide["columns_seen"]), wide["summary_height"], wide["summary_needs"],
              ", ".join("%.0f" % v for v in lengths_px) or "none"))
    shot("12_cp_calibrated", union_rect(canvas, dock))

    # The photo on the map, over the DSM: a frame picked on, calibrated.
    extent = QgsCoordinateTransform(backdrop.crs(), canvas.mapSettings().destinationCrs(),
                                    project).transformBoundingBox(backdrop.extent())
    canvas.setExtent(extent)
    canvas.refresh()
    dock.open_photo(paths[frames[0]])
    yield 1500
    how_on = use_button(dock.bar.on_map_button, lambda: dock.bar.on_map_button.setChecked(True))
    yield 2500
    item = dock.photo_on_map
    visible = item.isVisible() and canvas.extent().intersects(item.rect())
    check("photo_on_map", "The photo on the map over the DSM (the switch in the dock's top row)",
          dock.bar.on_map_button.isChecked() and visible,
          "switch %s, checked %s; canvas item shown %s, its extent %s inside the canvas's" % (
              how_on, dock.bar.on_map_button.isChecked(), item.isVisible(),
              item.rect().toString(1)))
    shot("13_photo_on_map", union_rect(canvas, dock))
    use_button(dock.bar.on_map_button, lambda: dock.bar.on_map_button.setChecked(False))
    yield 1000
    yield from footprint_drawing(dock, paths[frames[1]], truth, epsg)


def footprint_drawing(dock, path, truth, epsg):
    """The Footprints tab: a new layer, Draw on, two of the four corners
    clicked on the map (where ``truth.corners`` puts them)."""

    panel, canvas = dock.footprints.panel, iface.mapCanvas()
    dock.open_photo(path)
    yield 1200
    how_tab = use_tab(dock.results, "Footprints")
    yield 800
    use_button(panel.new_button, dock.footprints.new_layer)
    yield 1500
    use_button(panel.draw_button, lambda: dock.footprints.set_drawing(True))
    yield 800
    ground = truth.corners(os.path.splitext(os.path.basename(path))[0])
    xs = [g[0] for g in ground.values() if g is not None]
    ys = [g[1] for g in ground.values() if g is not None]
    show_grid_rect(QgsRectangle(min(xs), min(ys), max(xs), max(ys)).buffered(15.0), epsg)
    canvas.refresh()
    yield 1500
    clicked = []
    for name in ("TL", "TR"):
        if ground[name] is None:
            break
        click_map(ground[name][0], ground[name][1], epsg)
        clicked.append(name)
        yield 1000
    view = photo_view(dock)
    centre = view.mapToGlobal(view.rect().center())
    subprocess.run(["xdotool", "mousemove", "--sync", str(centre.x()), str(centre.y()), "click",
                    "5"], check=False, timeout=30)  # a notch out: the corner's marker inside
    yield 800
    marks, _ = view.control_marks
    corner = view.image_to_view(*marks[0][:2]) if marks else None
    report["measures"]["fp_marker_in_view"] = None if corner is None else [
        corner.x(), corner.y(), view.width(), view.height()]
    check("fp_drawing", "Footprint drawing: the next corner marked in the photo, the clicked "
          "ones on the map",
          len(dock.footprints.corners) == len(clicked) == 2 and bool(marks)
          and marks[0][2] == "BR",
          "tab %s; corners clicked %s, the dock holds %d; marked in the photo %s; summary %r"
          % (how_tab, clicked, len(dock.footprints.corners), marks,
             panel.summary.text()))
    shot("14_footprint_drawing", union_rect(canvas, dock))
    dock.footprints.set_drawing(False)
    yield 500


# -- the driver -------------------------------------------------------------------
T0 = time.monotonic()
STEPS = scenario()


def step():
    try:
        delay = next(STEPS)
    except StopIteration:
        report["finished"] = True
        log("finished")
        return
    except Exception:  # the trial's own error: reported, and the trial ends
        report["error"] = traceback.format_exc()
        report["finished"] = True
        log("trial error")
        return
    QTimer.singleShot(int(delay), step)


def keep_message(message, tag, level):
    """QGIS's warnings and errors (a Python traceback, a layer not loaded)."""
    if level >= Qgis.MessageLevel.Warning and len(report["qgis_log"]) < 50:
        report["qgis_log"].append("[%s] %s" % (tag, message[-1500:]))


os.makedirs(OUT, exist_ok=True)
QgsApplication.messageLog().messageReceived.connect(keep_message)
write_report()
QTimer.singleShot(1000, step)
