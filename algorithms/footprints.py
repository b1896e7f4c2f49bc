"""directgeo:footprints — each photo's ground outline."""

import math

import numpy as np
from qgis.core import (
    QgsFeature,
    QgsProcessing,
    QgsProcessingOutputNumber,
    QgsProcessingParameterFeatureSink,
)

from ..adapter import compat, qgis_io, styles
from ..adapter.fields import (
    FOOTPRINT_ERROR_FIELDS,
    FOOTPRINT_FIELDS,
    PAPER_BASIS_FIELDS,
    finite_or_none,
    make_fields,
    qdatetime,
)
from ..core import footprints, mapping
from ..core.codes import Method
from ..core.errors import QT_TRANSLATE_NOOP, ModelError
from .base import FeatureBatches, MappingAlgorithm

# Photos mapped at once (core.footprints), and features written at once.
CHUNK_PHOTOS = footprints.CHUNK_PHOTOS

class FootprintsAlgorithm(MappingAlgorithm):
    OUTPUT = "OUTPUT"
    COUNT = "COUNT"
    SKIPPED = "SKIPPED"

    NAME = "footprints"
    DISPLAY_NAME = QT_TRANSLATE_NOOP("FootprintsAlgorithm", "Photo footprints")
    GROUP = QT_TRANSLATE_NOOP("FootprintsAlgorithm", "Mapping")
    GROUP_ID = "mapping"
    ICON = "footprints.svg"
    HELP = QT_TRANSLATE_NOOP("FootprintsAlgorithm",
                             "The ground outline of every photo, on the metadata ground plane or a "
                             "DEM, with the calibration's method (rigorous by default; the paper's "
                             "method when the calibration file says so, which also writes each "
                             "photo's calibrated basis). Ground sample distance at the image "
                             "centre and area are in the output; an edge whose rays leave the DEM "
                             "(or meet no-data) goes on at the height where it left it, an oblique "
                             "photo's edge that sees the horizon is cut at the maximum range; both "
                             "are flagged 'clipped'. err_h95_max_m is the largest 95 % horizontal "
                             "error radius over the outline's vertices (README 'Error bars'; empty "
                             "when a vertex has none: clipped, grazing or at the horizon). Photos "
                             "whose metadata cannot give a camera model are named in the log and "
                             "skipped.")

    def initAlgorithm(self, config=None):
        self.add_photo_parameters()
        self.add_max_range(mapping.DEFAULT_FOOTPRINT_RANGE_M,
                           self.tr("Footprint edges whose rays reach farther (or above the "
                                   "horizon) are cut at this horizontal distance from the camera."))
        self.add_error_parameters()
        self.add(QgsProcessingParameterFeatureSink(
            self.OUTPUT, self.tr("Footprints"), QgsProcessing.SourceType.TypeVectorPolygon),
            self.tr("Polygon layer, one feature per photo."))
        self.addOutput(QgsProcessingOutputNumber(self.COUNT, self.tr("Footprints written")))
        self.addOutput(QgsProcessingOutputNumber(self.SKIPPED, self.tr("Photos skipped")))

    def process(self, parameters, context, feedback):
        setup = self.mapping_setup(parameters, context, feedback)
        max_range = self.parameterAsDouble(parameters, self.MAX_RANGE, context)
        paper = setup.method == Method.PAPER
        settings = self.error_settings(parameters, context)
        fields = make_fields(FOOTPRINT_FIELDS + FOOTPRINT_ERROR_FIELDS
                             + (PAPER_BASIS_FIELDS if paper else ()))
        sink, dest_id = self.output_sink(parameters, self.OUTPUT, context, fields,
                                         compat.WkbType.Polygon, setup.target_crs)
        to_target = qgis_io.transform(qgis_io.utm_crs(setup.epsg), setup.target_crs, context)
        written = []

        def feature(meta, mapper, batched):
            """The photo's feature, from its ``core.footprints.Footprint``
            or, where that is None, from the per-photo path."""
            if batched is None:
                vertices, clipped = mapper.footprint(max_range)
            else:
                vertices, clipped = batched.vertices, batched.clipped
            if not np.isfinite(vertices).all():
                raise ModelError(QT_TRANSLATE_NOOP("core", "its footprint misses the ground"))
            geometry = qgis_io.polygon(vertices)
            area = geometry.area()
            # Without a transform every vertex is the finite one just checked.
            if not (math.isfinite(area) and (to_target.isShortCircuited() or
                                             qgis_io.transform_geometry(geometry, to_target))):
                raise ModelError(QT_TRANSLATE_NOOP(
                    "core", "its footprint has no finite coordinates in the output CRS"))
            gsd = mapper.gsd_m() if batched is None else batched.gsd_m
            feature = QgsFeature(fields)
            feature.setGeometry(geometry)
            cam = mapper.position
            values = [meta.photo, qdatetime(meta.time), mapper.method,
                      gsd * 100.0 if math.isfinite(gsd) else None, area,
                      meta.abs_alt, meta.rel_alt, meta.yaw, meta.pitch, meta.roll,
                      "clipped" if clipped else None, float(cam[0]), float(cam[1]),
                      float(cam[2]), meta.path,
                      mapping.footprint_error_max_m(mapper, setup.doc, setup.ground, settings,
                                                    max_range_m=max_range)
                      if batched is None else batched.error_max_m]
            if paper:
                basis = mapper.attributes()
                values += [basis.get(name) for name, _ in PAPER_BASIS_FIELDS]
            feature.setAttributes([finite_or_none(v) for v in values])
            written.append(meta.photo)
            return feature

        batches = FeatureBatches(sink, CHUNK_PHOTOS)

        skipped = self.skipped + self.map_photos_batched(
            setup, feedback,
            lambda mappers: footprints.footprints(mappers, setup.doc, setup.ground, settings,
                                                  max_range),
            lambda meta, mapper, batched: batches.add(feature(meta, mapper, batched)),
            CHUNK_PHOTOS, on_cancel=lambda: self.cancelled(sink, dest_id))
        batches.flush()
        count = len(written)
        feedback.pushInfo(self.tr("{0} footprints, {1} photos skipped").format(count, skipped))
        styles.style_on_load(self, context, dest_id, "fill", styles.FOOTPRINT)
        return {self.OUTPUT: dest_id, self.COUNT: count, self.SKIPPED: skipped}
