"""directgeo:coverage — which photos cover each feature."""

from qgis.core import (
    QgsFeature,
    QgsFeatureSink,
    QgsFields,
    QgsGeometry,
    QgsPointXY,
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
from .base import MappingAlgorithm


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

    def process(self, parameters, context, feedback):
        source = self.parameterAsSource(parameters, self.INPUT, context)
        if source is None:
            raise QgsProcessingException(self.invalidSourceError(parameters, self.INPUT))
        if not source.sourceCrs().isValid():
            raise QgsProcessingException(self.tr("The layer has no CRS."))
        setup = self.mapping_setup(parameters, context, feedback)
        polygons = compat.geometry_type(source.wkbType()) == compat.POLYGON_GEOMETRY
        overlaps = self.parameterAsEnum(parameters, self.MODE, context) == 1

        if polygons:
            to_utm = qgis_io.transform(source.sourceCrs(), qgis_io.utm_crs(setup.epsg), context)
            features = list(source.getFeatures())
            shapes = []
            for f in features:
                g = QgsGeometry(f.geometry())
                g.transform(to_utm)
                shapes.append(g)
        else:
            found = qgis_io.input_points(source, setup.epsg, context, feedback)
            if found is None:
                raise QgsProcessingException(self.tr("Cancelled."))
            features, xy, given_z = found
        seen_by = [[] for _ in features]

        def cover(meta, mapper):
            if polygons:
                vertices, _ = mapper.footprint(mapping.DEFAULT_FOOTPRINT_RANGE_M)
                ring = [QgsPointXY(x, y) for x, y in vertices[:, :2]]
                footprint = QgsGeometry.fromPolygonXY([ring + ring[:1]]).makeValid()
                for i, shape in enumerate(shapes):
                    if shape.isEmpty():
                        continue
                    hit = footprint.intersects(shape) if overlaps else footprint.contains(shape)
                    if hit:
                        seen_by[i].append(meta.photo)
            else:
                points = mapping.ground_points(xy, given_z, mapper.surface)
                visible = mapper.sees(points)[4]
                for i in visible.nonzero()[0]:
                    seen_by[i].append(meta.photo)

        self.map_photos(setup, feedback, cover, span=85.0)

        fields = source.fields()
        out_fields = make_fields((("photo_count", "int"), ("photos", "string")))
        all_fields = QgsFields(fields)
        for f in out_fields:
            if all_fields.lookupField(f.name()) < 0:
                all_fields.append(f)
        count_at = all_fields.lookupField("photo_count")
        names_at = all_fields.lookupField("photos")
        # Made once everything is computed: a cancelled run leaves no output.
        sink, dest_id = self.output_sink(parameters, self.OUTPUT, context, all_fields,
                                         source.wkbType(), source.sourceCrs())
        for feature, names in zip(features, seen_by):
            out = QgsFeature(all_fields)
            out.setGeometry(feature.geometry())
            attrs = list(feature.attributes()) + [None] * (len(all_fields) - len(fields))
            attrs[count_at] = len(names)
            attrs[names_at] = ",".join(sorted(names)) or None
            out.setAttributes(attrs)
            sink.addFeature(out, QgsFeatureSink.Flag.FastInsert)
        styles.style_on_load(self, context, dest_id, "coverage")
        return {self.OUTPUT: dest_id}
