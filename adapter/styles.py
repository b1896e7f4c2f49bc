"""Styles applied to output layers when QGIS loads them after a run."""

from qgis.core import (
    QgsFillSymbol,
    QgsMarkerSymbol,
    QgsProcessingLayerPostProcessorInterface,
    QgsSingleSymbolRenderer,
)

FOOTPRINT = {"color": "80,180,80,40", "outline_color": "30,110,30,255", "outline_width": "0.5"}
GROUND_POINT = {"name": "cross2", "color": "217,65,59,255", "size": "3.5",
                "outline_color": "217,65,59,255", "outline_width": "0.6"}
CAMERA = {"name": "triangle", "color": "60,111,180,255", "size": "3",
          "outline_color": "255,255,255,255", "angle": "0"}


class StylePostProcessor(QgsProcessingLayerPostProcessorInterface):
    """Gives a loaded output layer a single-symbol style."""

    def __init__(self, kind: str, properties: dict):
        super().__init__()
        self.kind = kind
        self.properties = properties

    def postProcessLayer(self, layer, context, feedback):
        if layer is None or not layer.isValid():
            return
        if self.kind == "fill":
            symbol = QgsFillSymbol.createSimple(self.properties)
        else:
            symbol = QgsMarkerSymbol.createSimple(self.properties)
        layer.setRenderer(QgsSingleSymbolRenderer(symbol))
        layer.triggerRepaint()


def style_on_load(algorithm, context, dest_id, kind: str, properties: dict):
    """Style ``dest_id`` when it is loaded on completion.  The post-processor
    must outlive the run, so the algorithm instance keeps it."""
    if not context.willLoadLayerOnCompletion(dest_id):
        return
    processor = StylePostProcessor(kind, properties)
    algorithm.post_processors = getattr(algorithm, "post_processors", []) + [processor]
    context.layerToLoadOnCompletionDetails(dest_id).setPostProcessor(processor)
