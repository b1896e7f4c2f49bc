"""The QGIS plugin shell: registers the Processing provider and the GUI."""

import os

from qgis.core import QgsApplication, QgsSettings
from qgis.PyQt.QtCore import QCoreApplication, QLocale, Qt, QTimer, QTranslator
from qgis.PyQt.QtGui import QIcon
from qgis.PyQt.QtWidgets import QDockWidget, QMainWindow

from .adapter.compat import QAction
from .algorithms.provider import DirectGeoProvider

PROCESSING_TOOLBOX = "ProcessingToolbox"  # the object name of QGIS's Processing Toolbox dock
RESULTS_VIEWER = "ResultsViewer"          # … and of its Results Viewer
ICON_DIR = os.path.join(os.path.dirname(__file__), "icons")
I18N_DIR = os.path.join(os.path.dirname(__file__), "i18n")


def translation_file(locale: str) -> str:
    """The compiled translation for a QGIS locale ("ru", "ru_RU"): its first
    two letters name the file, ``i18n/directgeo_<lang>.qm`` (built by
    ``make zip``)."""
    return os.path.join(I18N_DIR, "directgeo_%s.qm" % locale[:2].lower())


class DirectGeoPlugin:
    """What QGIS loads.  ``iface`` is None under ``qgis_process``, which calls
    ``initProcessing`` only; the desktop calls ``initGui`` (which includes it).

    The GUI: a toolbar and a *Plugins › DirectGeo* menu with the photo dock
    and its two map tools (pick a photo on the map; map → photo).  The dock
    and the tools are made when first used; ``unload`` removes them all."""

    def __init__(self, iface):
        self.iface = iface
        self.provider = None
        self.toolbar = None
        self.actions = []
        self.dock_action = self.pick_action = self.map_action = None
        self.dock = None
        self.tools = {}          # action → map tool, once the dock exists
        self.translator = None   # installed while the plugin is loaded, if a file exists

    def tr(self, text):
        return QCoreApplication.translate("DirectGeoPlugin", text)

    def _install_translator(self):
        """The translation for QGIS's language (its setting
        ``locale/userLocale``, else Qt's default locale, which QGIS sets),
        once; none when there is no file for it (English)."""
        if self.translator is not None:
            return
        locale = QgsSettings().value("locale/userLocale", "") or QLocale().name()
        path = translation_file(str(locale))
        if not os.path.isfile(path):
            return
        translator = QTranslator()
        if translator.load(path):
            QCoreApplication.installTranslator(translator)
            self.translator = translator

    def initProcessing(self):
        """Register the provider once: adding a provider whose id is taken
        makes the registry delete the Python object.  The translator comes
        first: ``qgis_process`` calls this alone."""
        self._install_translator()
        if self.provider is not None:
            return
        registry = QgsApplication.processingRegistry()
        if registry.providerById(DirectGeoProvider.ID) is not None:
            return
        self.provider = DirectGeoProvider()
        registry.addProvider(self.provider)

    def initGui(self):
        self.initProcessing()
        self.toolbar = self.iface.addToolBar(self.tr("DirectGeo"))
        self.toolbar.setObjectName("DirectGeoToolbar")
        self.dock_action = self._add_action(
            "photo.svg", self.tr("DirectGeo photo"),
            self.tr("Show a photo beside the map: click it to see and measure on the map"))
        self.dock_action.toggled.connect(self._toggle_dock)
        self.pick_action = self._add_action(
            "pickphoto.svg", self.tr("Pick a photo on the map"),
            self.tr("Click a camera or a footprint on the map to open that photo of the folder"))
        self.pick_action.triggered.connect(lambda: self._activate_tool(self.pick_action))
        self.map_action = self._add_action(
            "maptophoto.svg", self.tr("Map to photo"),
            self.tr("Click the map to see the point in the open photo and the photos that see "
                    "it"))
        self.map_action.triggered.connect(lambda: self._activate_tool(self.map_action))

    def _add_action(self, icon: str, text: str, tip: str) -> QAction:
        action = QAction(QIcon(os.path.join(ICON_DIR, icon)), text, self.iface.mainWindow())
        action.setCheckable(True)
        action.setToolTip(tip)
        action.setStatusTip(tip)
        self.toolbar.addAction(action)
        self.iface.addPluginToMenu(self.tr("&DirectGeo"), action)
        self.actions.append(action)
        return action

    def _ensure_dock(self):
        """The dock and its map tools, made on first use."""
        if self.dock is not None:
            return self.dock
        # Imported here: qgis_process loads this module without a GUI.
        from .gui.map_tools import ClickTool
        from .gui.photo_dock import PhotoDock

        self.dock = PhotoDock(self.iface, self.iface.mainWindow())
        self._place_dock(self.dock)
        self.dock.closed.connect(self._dock_closed)
        canvas = self.iface.mapCanvas()
        pick = ClickTool(canvas, Qt.CursorShape.PointingHandCursor)
        pick.clicked.connect(self.dock.pick_at)
        pick.setAction(self.pick_action)
        to_photo = ClickTool(canvas, Qt.CursorShape.CrossCursor)
        to_photo.clicked.connect(self.dock.show_map_point)
        to_photo.setAction(self.map_action)
        self.tools = {self.pick_action: pick, self.map_action: to_photo}
        return self.dock

    def _place_dock(self, dock):
        """On the right: as a tab beside the Processing Toolbox when that is
        docked there (QGIS ≥ 3.14 has ``addTabifiedDockWidget``), else alone."""
        right = Qt.DockWidgetArea.RightDockWidgetArea
        main = self.iface.mainWindow()
        toolbox = main.findChild(QDockWidget, PROCESSING_TOOLBOX) if main is not None else None
        if (toolbox is not None and hasattr(self.iface, "addTabifiedDockWidget")
                and isinstance(main, QMainWindow) and not toolbox.isFloating()
                and main.dockWidgetArea(toolbox) == right):
            self.iface.addTabifiedDockWidget(right, dock, [PROCESSING_TOOLBOX], True)
        else:
            self.iface.addDockWidget(right, dock)

    def _give_room(self, dock):
        """The photo gets the room: a Results Viewer docked under the dock on
        the right (which leaves the photo a strip on a laptop screen) joins
        the dock's tabs, once, when the dock first opens; the dock stays in
        front.  The user's later arrangement is left alone."""
        main = self.iface.mainWindow()
        if dock is None or not isinstance(main, QMainWindow):
            return
        viewer = main.findChild(QDockWidget, RESULTS_VIEWER)
        right = Qt.DockWidgetArea.RightDockWidgetArea
        if (viewer is None or viewer.isHidden() or viewer.isFloating() or dock.isFloating()
                or main.dockWidgetArea(viewer) != right or main.dockWidgetArea(dock) != right
                or viewer in main.tabifiedDockWidgets(dock)):
            return
        main.tabifyDockWidget(dock, viewer)
        dock.raise_()

    def _toggle_dock(self, checked: bool):
        if checked:
            first = self.dock is None
            self._ensure_dock().show()
            self.dock.raise_()
            if first:  # once laid out: the docks' heights are known then
                QTimer.singleShot(0, lambda: self._give_room(self.dock))
        elif self.dock is not None and not self.dock.isHidden():
            self.dock.close()

    def _activate_tool(self, action):
        self.dock_action.setChecked(True)  # the tools report in the dock
        self.iface.mapCanvas().setMapTool(self.tools[action])

    def _dock_closed(self):
        """Closing the dock ends its map tools too."""
        self.dock_action.setChecked(False)
        self._unset_tools()

    def _unset_tools(self):
        canvas = self.iface.mapCanvas()
        for tool in self.tools.values():
            if canvas.mapTool() is tool:
                canvas.unsetMapTool(tool)

    def unload(self):
        if self.dock is not None:
            self._unset_tools()
            self.dock.closed.disconnect(self._dock_closed)
            self.dock.shutdown()
            self.iface.removeDockWidget(self.dock)
            self.dock.deleteLater()
            self.dock = None
            self.tools = {}
        for action in self.actions:
            self.iface.removePluginMenu(self.tr("&DirectGeo"), action)
            action.deleteLater()
        self.actions = []
        if self.toolbar is not None:
            self.toolbar.deleteLater()
            self.toolbar = None
        if self.provider is not None:
            QgsApplication.processingRegistry().removeProvider(self.provider)
            self.provider = None
        if self.translator is not None:
            QCoreApplication.removeTranslator(self.translator)
            self.translator = None
