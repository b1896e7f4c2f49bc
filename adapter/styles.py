"""Styles applied to output layers when QGIS loads them after a run."""

from qgis.core import (
    QgsFillSymbol,
    QgsGraduatedSymbolRenderer,
    QgsMarkerSymbol,
    QgsPalLayerSettings,
    QgsProcessingLayerPostProcessorInterface,
    QgsProperty,
    QgsRendererRange,
    QgsSingleSymbolRenderer,
    QgsTextBufferSettings,
    QgsTextFormat,
    QgsVectorLayerSimpleLabeling,
    QgsWkbTypes,
)

FOOTPRINT = {"color": "80,180,80,40", "outline_color": "30,110,30,255", "outline_width": "0.5"}
GROUND_POINT = {"name": "cross2", "color": "217,65,59,255", "size": "3.5",
                "outline_color": "217,65,59,255", "outline_width": "0.6"}
CAMERA = {"name": "triangle", "color": "60,111,180,255", "size": "3",
          "outline_color": "255,255,255,255", "angle": "0"}
CONTROL_POINT = {"name": "square", "color": "40,220,90,0", "size": "3.2",
                 "outline_color": "0,120,40,255", "outline_width": "0.6"}
CAMERA_ANGLE_FIELD = "yaw"  # the camera marker's rotation: degrees clockwise from north
COVERAGE_FIELD = "photo_count"
# (lowest, highest photo count, colour, label): none red, one orange, more greens.
COVERAGE_CLASSES = ((0, 0, "215,25,28", "0 photos"), (1, 1, "253,174,97", "1 photo"),
                    (2, 3, "166,217,106", "2–3 photos"),
                    (4, 2 ** 31 - 1, "26,150,65", "4 or more photos"))


def camera_renderer(properties: dict = CAMERA):
    """A marker rotated by the photo's yaw (NULL yaw: not rotated)."""
    symbol = QgsMarkerSymbol.createSimple(properties)
    symbol.setDataDefinedAngle(QgsProperty.fromField(CAMERA_ANGLE_FIELD))
    return QgsSingleSymbolRenderer(symbol)


def coverage_renderer(geometry_type):
    """Classes of ``photo_count`` (COVERAGE_CLASSES), marker or fill by
    ``geometry_type`` (a ``QgsWkbTypes.GeometryType``)."""
    ranges = []
    for low, high, colour, label in COVERAGE_CLASSES:
        if geometry_type == QgsWkbTypes.GeometryType.PolygonGeometry:
            symbol = QgsFillSymbol.createSimple({"color": colour + ",90",
                                                 "outline_color": colour + ",255",
                                                 "outline_width": "0.4"})
        else:
            symbol = QgsMarkerSymbol.createSimple({"name": "circle", "size": "2.6",
                                                   "color": colour + ",255",
                                                   "outline_color": "255,255,255,255"})
        ranges.append(QgsRendererRange(low - 0.5, high + 0.5, symbol, label))
    return QgsGraduatedSymbolRenderer(COVERAGE_FIELD, ranges)


def renderer_for(kind: str, properties: dict, layer):
    """The renderer of a style ``kind``: "fill" and "marker" (a single
    symbol of ``properties``), "camera" and "coverage"."""
    if kind == "fill":
        return QgsSingleSymbolRenderer(QgsFillSymbol.createSimple(properties))
    if kind == "camera":
        return camera_renderer(properties)
    if kind == "coverage":
        return coverage_renderer(layer.geometryType())
    return QgsSingleSymbolRenderer(QgsMarkerSymbol.createSimple(properties))


class StylePostProcessor(QgsProcessingLayerPostProcessorInterface):
    """Gives a loaded output layer its style (``renderer_for``)."""

    def __init__(self, kind: str, properties: dict):
        super().__init__()
        self.kind = kind
        self.properties = properties

    def postProcessLayer(self, layer, context, feedback):
        if layer is None or not layer.isValid():
            return
        layer.setRenderer(renderer_for(self.kind, self.properties, layer))
        layer.triggerRepaint()


def style_on_load(algorithm, context, dest_id, kind: str, properties: dict = None):
    """Style ``dest_id`` when it is loaded on completion.  QGIS keeps only a
    pointer to the post-processor, which must outlive the run; the algorithm
    instance may not (``processing.run`` and ``runAndLoadResults`` run a
    copy, gone before the layers are loaded), so the provider (alive as long
    as the plugin) keeps it: one small object per loaded output."""
    if not context.willLoadLayerOnCompletion(dest_id):
        return
    processor = StylePostProcessor(kind, properties or {})
    keeper = algorithm.provider() or algorithm
    keeper.post_processors = getattr(keeper, "post_processors", []) + [processor]
    context.layerToLoadOnCompletionDetails(dest_id).setPostProcessor(processor)


def style_control_points(layer, id_field: str = "gcp_id"):
    """Control points as open green squares labelled with their ground-point id."""
    layer.setRenderer(QgsSingleSymbolRenderer(QgsMarkerSymbol.createSimple(CONTROL_POINT)))
    _label_with(layer, id_field)


def style_footprints(layer, photo_field: str = "photo"):
    """Reference footprints as the footprints' fill, labelled with their photo."""
    layer.setRenderer(QgsSingleSymbolRenderer(QgsFillSymbol.createSimple(FOOTPRINT)))
    _label_with(layer, photo_field)


def _label_with(layer, field: str):
    settings = QgsPalLayerSettings()
    settings.fieldName = field
    text = QgsTextFormat()
    text.setSize(8)
    buffer = QgsTextBufferSettings()
    buffer.setEnabled(True)
    text.setBuffer(buffer)
    settings.setFormat(text)
    layer.setLabeling(QgsVectorLayerSimpleLabeling(settings))
    layer.setLabelsEnabled(True)
