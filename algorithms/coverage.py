"""directgeo:coverage — which photos cover each feature."""

from functools import partial

from qgis.core import (
    QgsFeature,
    QgsFeatureSink,
    QgsFields,
    QgsGeometry,
    QgsProcessing,
    QgsProcessingException,
    QgsProcessingParameterEnum,
    QgsProcessingParameterFeatureSink,
    QgsProcessingParameterFeatureSource,
)

from ..adapter import compat, qgis_io, styles
from ..adapter.fields import make_fields
from ..core import mapping
from ..core.errors import QT_TRANSLATE_NOOP
from .base import MappingAlgorithm, PhotoMappers


class CoverageAlgorithm(MappingAlgorithm):
    INPUT = "INPUT"
    MODE = "MODE"
    OUTPUT = "OUTPUT"

    MODES = (QT_TRANSLATE_NOOP("CoverageAlgorithm", "Footprint contains the polygon"),
             QT_TRANSLATE_NOOP("CoverageAlgorithm", "Footprint overlaps the polygon"))

    NAME = "coverage"
    DISPLAY_NAME = QT_TRANSLATE_NOOP("CoverageAlgorithm", "Photos covering features")
    GROUP = QT_TRANSLATE_NOOP("CoverageAlgorithm", "Mapping")
    GROUP_ID = "mapping"
    ICON = "coverage.svg"
    HELP = QT_TRANSLATE_NOOP("CoverageAlgorithm",
                             "How many and which photos cover each feature. A point is covered by "
                             "a photo that sees it (on the image, in front of the camera, with a "
                             "DEM not hidden behind terrain; height from a 'z' field, the "
                             "geometry's Z, the DEM or the metadata ground plane). A polygon is "
                             "covered by a photo whose ground footprint contains it, or overlaps "
                             "it (MODE).")

    def initAlgorithm(self, config=None):
        self.add(QgsProcessingParameterFeatureSource(
            self.INPUT, self.tr("Points or polygons"),
            [QgsProcessing.SourceType.TypeVectorPoint,
             QgsProcessing.SourceType.TypeVectorPolygon]),
            self.tr("Features in any CRS."))
        self.add_photo_parameters(target_crs=False)
        self.add(QgsProcessingParameterEnum(
            self.MODE, self.tr("Polygons"), options=[self.tr(m) for m in self.MODES],
            defaultValue=0),
            self.tr("For polygons: count the photos whose footprint contains the whole polygon, "
                    "or those whose footprint overlaps it."))
        self.add(QgsProcessingParameterFeatureSink(
            self.OUTPUT, self.tr("Coverage"), QgsProcessing.SourceType.TypeVectorAnyGeometry),
            self.tr("The input with photo_count and photos (comma-separated names)."))

    # Features read, tested and written at a time: memory stays flat
    # whatever the layer's size; the tests lower it.
    CHUNK_ROWS = 50_000

    def process(self, parameters, context, feedback):
        source = self.parameterAsSource(parameters, self.INPUT, context)
        if source is None:
            raise QgsProcessingException(self.invalidSourceError(parameters, self.INPUT))
        if not source.sourceCrs().isValid():
            raise QgsProcessingException(self.tr("The layer has no CRS."))
        setup = self.mapping_setup(parameters, context, feedback)
        polygons = compat.geometry_type(source.wkbType()) == compat.POLYGON_GEOMETRY
        overlaps = self.parameterAsEnum(parameters, self.MODE, context) == 1

        fields = source.fields()
        out_fields = make_fields((("photo_count", "int"), ("photos", "string")))
        all_fields = QgsFields(fields)
        for f in out_fields:
            if all_fields.lookupField(f.name()) < 0:
                all_fields.append(f)
        count_at = all_fields.lookupField("photo_count")
        names_at = all_fields.lookupField("photos")

        footprints = []  # (photo, footprint geometry in the UTM grid) of each photo
        if polygons:
            def outline(meta, mapper):
                vertices, _ = mapper.footprint(mapping.DEFAULT_FOOTPRINT_RANGE_M)
                footprints.append((meta.photo, qgis_io.polygon(vertices).makeValid()))

            self.map_photos(setup, feedback, outline, span=10.0)
        sink, dest_id = self.output_sink(parameters, self.OUTPUT, context, all_fields,
                                         source.wkbType(), source.sourceCrs())
        if polygons:
            chunks = self._polygon_chunks(source, setup, context, feedback)
        else:
            chunks = qgis_io.point_chunks(source, setup.epsg, context, feedback,
                                          self.CHUNK_ROWS)
        mappers = PhotoMappers(setup, on_failure=lambda meta, reason: feedback.reportError(
            self.photo_skipped(meta, reason), False))
        read, total = 0, source.featureCount() or 1
        for chunk in chunks:
            if chunk is None:
                raise self.cancelled(sink, dest_id)
            seen_by = [[] for _ in chunk[0]]
            if polygons:
                features, shapes = chunk
                for photo, footprint in footprints:
                    if feedback.isCanceled():
                        raise self.cancelled(sink, dest_id)
                    for i, shape in enumerate(shapes):
                        if shape.isEmpty():
                            continue
                        if footprint.intersects(shape) if overlaps else footprint.contains(shape):
                            seen_by[i].append(photo)
            else:
                features, xy, given_z = chunk
                for meta in setup.metas:
                    if feedback.isCanceled():
                        raise self.cancelled(sink, dest_id)
                    mappers.run(meta, partial(_seen, meta=meta, xy=xy, given_z=given_z,
                                              seen_by=seen_by))
            out_features = []
            for feature, names in zip(features, seen_by):
                out = QgsFeature(all_fields)
                out.setGeometry(feature.geometry())
                attrs = list(feature.attributes()) + [None] * (len(all_fields) - len(fields))
                attrs[count_at] = len(names)
                attrs[names_at] = ",".join(sorted(names)) or None
                out.setAttributes(attrs)
                out_features.append(out)
            sink.addFeatures(out_features, QgsFeatureSink.Flag.FastInsert)
            read += len(features)
            feedback.setProgress(20.0 + 80.0 * min(read / total, 1.0))
        styles.style_on_load(self, context, dest_id, "coverage")
        return {self.OUTPUT: dest_id}

    def _polygon_chunks(self, source, setup, context, feedback):
        """The polygons in chunks of CHUNK_ROWS: (features, their geometries
        in the UTM grid); None when cancelled."""
        to_utm = qgis_io.transform(source.sourceCrs(), qgis_io.utm_crs(setup.epsg), context)
        features, shapes = [], []
        for feature in source.getFeatures():
            if feedback.isCanceled():
                yield None
                return
            shape = QgsGeometry(feature.geometry())
            shape.transform(to_utm)
            features.append(feature)
            shapes.append(shape)
            if len(features) == self.CHUNK_ROWS:
                yield features, shapes
                features, shapes = [], []
        if features:
            yield features, shapes


def _seen(mapper, meta, xy, given_z, seen_by):
    """Add the photo to ``seen_by[i]`` of each point ``i`` it sees."""
    points = mapping.ground_points(xy, given_z, mapper.surface)
    visible = mapper.sees(points)[4]
    for i in visible.nonzero()[0]:
        seen_by[i].append(meta.photo)
