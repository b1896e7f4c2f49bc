"""The photo dock's ground chooser: the metadata plane, a DEM layer of the
project or a fixed Z — what the user chose, not yet a ground (the dock
reads the DEM: ``DemReader``)."""

from typing import Callable, Optional

from qgis.core import QgsMapLayerProxyModel, QgsProject
from qgis.gui import QgsMapLayerComboBox
from qgis.PyQt.QtCore import pyqtSignal
from qgis.PyQt.QtWidgets import QComboBox, QDoubleSpinBox, QHBoxLayout, QWidget

from ..adapter import qgis_io
from ..adapter.messages import translate, user_message
from ..core import mapping
from ..core.codes import Ground
from ..core.errors import DirectGeoError
from .project_entries import GroundChoice


class GroundChooser(QWidget):
    """A mode combo (its index is the Ground value: PLANE, DEM, Z) and, beside
    it, the DEM layer combo or the fixed Z spin box of that mode.

    ``changed`` is emitted when the user changes the choice (the mode, or
    the widget of the chosen mode).  The first time Fixed Z is chosen
    without a Z, it starts from ``default_z()`` (the open photo's ground
    height) rather than 0."""

    changed = pyqtSignal()

    def __init__(self, default_z: Callable[[], Optional[float]] = lambda: None, parent=None):
        super().__init__(parent)
        self._default_z = default_z
        self._z_set = False
        row = QHBoxLayout(self)
        row.setContentsMargins(0, 0, 0, 0)
        self.mode_combo = QComboBox()
        self.mode_combo.addItems([self.tr("Metadata plane"), self.tr("DEM"), self.tr("Fixed Z")])
        self.mode_combo.setToolTip(self.tr(
            "Metadata plane: Z = absolute − relative altitude of each photo; DEM: a raster "
            "layer of the project (heights in the photos' vertical reference); Fixed Z: a "
            "known height in metres"))
        self.mode_combo.currentIndexChanged.connect(self._on_mode)
        self.dem_combo = QgsMapLayerComboBox()
        self.dem_combo.setFilters(QgsMapLayerProxyModel.Filter.RasterLayer)
        self.dem_combo.layerChanged.connect(lambda _: self._widget_changed(Ground.DEM))
        self.z_spin = QDoubleSpinBox()
        self.z_spin.setRange(-1000.0, 10000.0)
        self.z_spin.setDecimals(2)
        self.z_spin.setSuffix(" m")
        self.z_spin.setKeyboardTracking(False)
        self.z_spin.valueChanged.connect(lambda _: self._widget_changed(Ground.Z))
        row.addWidget(self.mode_combo)
        row.addWidget(self.dem_combo, 1)
        row.addWidget(self.z_spin, 1)
        self._enable()

    def mode(self) -> Ground:
        return Ground(self.mode_combo.currentIndex())

    def layer(self):
        """The DEM layer chosen (None in another mode or without one)."""
        return self.dem_combo.currentLayer() if self.mode() == Ground.DEM else None

    def choice(self) -> GroundChoice:
        mode, layer = self.mode(), self.dem_combo.currentLayer()
        return GroundChoice(mode, layer.id() if mode == Ground.DEM and layer else "",
                            float(self.z_spin.value()) if mode == Ground.Z else None)

    def set_choice(self, mode: Ground, layer=None, z: Optional[float] = None):
        """Show ``mode`` with the DEM ``layer`` and the fixed ``z`` (None:
        keep what the widgets show) without emitting ``changed``."""
        for widget in (self.mode_combo, self.dem_combo, self.z_spin):
            widget.blockSignals(True)
        try:
            if layer is not None:
                self.dem_combo.setLayer(layer)
            if z is not None:
                self._z_set = True
                self.z_spin.setValue(z)
            self.mode_combo.setCurrentIndex(int(mode))
            self._seed_z()
        finally:
            for widget in (self.mode_combo, self.dem_combo, self.z_spin):
                widget.blockSignals(False)
        self._enable()

    def _enable(self):
        # Only the chosen mode's widget is shown: the row stays narrow.
        mode = self.mode()
        for widget, its_mode in ((self.dem_combo, Ground.DEM), (self.z_spin, Ground.Z)):
            widget.setEnabled(mode == its_mode)
            widget.setVisible(mode == its_mode)

    def _seed_z(self):
        if self.mode() != Ground.Z or self._z_set:
            return
        self._z_set = True
        z = self._default_z()
        if z is not None:
            blocked = self.z_spin.blockSignals(True)
            self.z_spin.setValue(z)
            self.z_spin.blockSignals(blocked)

    def _on_mode(self, _index: int):
        self._enable()
        self._seed_z()
        self.changed.emit()

    def _widget_changed(self, mode: Ground):
        if self.mode() == mode:
            self.changed.emit()


class DemReader:
    """The DEM layer read in a UTM grid, kept until the layer or the grid
    changes (reading and warping a DEM takes a while)."""

    def __init__(self):
        self._key = None
        self._dem = None

    def dem(self, layer, epsg: int):
        """The Dem of ``layer`` in the grid ``epsg``; raises the
        ``DirectGeoError`` of ``qgis_io.read_dem``."""
        key = (layer.id(), epsg)
        if self._key != key:
            self._key, self._dem = None, None
            self._dem = qgis_io.read_dem(layer, epsg)
            self._key = key
        return self._dem

    def forget(self):
        self._key, self._dem = None, None


def layer_of(choice: GroundChoice):
    """The project's layer of a DEM choice (None: none, or since removed)."""
    return QgsProject.instance().mapLayer(choice.dem_id) if choice.dem_id else None


def ground_spec(choice: GroundChoice, dem) -> mapping.GroundSpec:
    """The core ground of ``choice`` with its DEM ``dem`` read (DEM mode)."""
    if choice.mode == Ground.Z:
        return mapping.GroundSpec(known=Ground.Z, value=float(choice.z))
    if choice.mode == Ground.DEM and dem is not None:
        return mapping.GroundSpec(known=Ground.DEM, dem=dem)
    return mapping.GroundSpec()


def show_choice(chooser: GroundChooser, choice: GroundChoice):
    """Show a remembered choice in ``chooser`` (a DEM layer since removed:
    the metadata plane)."""
    layer = layer_of(choice)
    mode = Ground.PLANE if choice.mode == Ground.DEM and layer is None else choice.mode
    chooser.set_choice(mode, layer=layer, z=choice.z)


def resolve_ground(chooser: GroundChooser, reader: DemReader, epsg: Optional[int]):
    """``(GroundSpec, note)``: the ground ``chooser`` shows, its DEM read by
    ``reader`` in the grid ``epsg``; the metadata plane, with the reason in
    the note ``(text, level)``, when the chosen DEM cannot be used (else the
    note is None)."""
    choice = chooser.choice()
    if choice.mode != Ground.DEM or epsg is None:
        return ground_spec(choice, None), None
    layer = chooser.layer()
    if layer is None:
        reader.forget()
        return mapping.GroundSpec(), (translate("PhotoDock", 
            "No DEM layer in the project: the ground is the metadata plane."), "warning")
    try:
        dem = reader.dem(layer, epsg)
    except DirectGeoError as err:
        return mapping.GroundSpec(), (translate(
            "PhotoDock", "{0} The ground is the metadata plane.").format(user_message(err)),
            "error")
    return ground_spec(choice, dem), None


def ground_text(ground: mapping.GroundSpec, dem_layer) -> str:
    """How the info panel names the ground in use."""
    if ground.known == Ground.DEM:
        return translate("PhotoDock", "DEM {0}").format(dem_layer.name() if dem_layer else "")
    if ground.known == Ground.Z:
        return translate("PhotoDock", "fixed Z = {0:.2f} m").format(ground.value)
    return translate("PhotoDock", "metadata plane")
