"""directgeo:groundtopixel — where ground points are in the photos."""

import numpy as np
from qgis.core import (
    QgsFeature,
    QgsFeatureSink,
    QgsFields,
    QgsProcessing,
    QgsProcessingException,
    QgsProcessingOutputNumber,
    QgsProcessingParameterFeatureSink,
    QgsProcessingParameterFeatureSource,
    QgsProcessingParameterField,
)

from ..adapter import qgis_io, styles
from ..adapter.fields import PIXEL_ERROR_FIELDS, PIXEL_FIELDS, finite_or_none, make_fields
from ..core import mapping
from ..core.errors import QT_TRANSLATE_NOOP
from ..core.io.photos import photo_key
from .base import MappingAlgorithm


class GroundToPixelAlgorithm(MappingAlgorithm):
    INPUT = "INPUT"
    PHOTO_FIELD = "PHOTO_FIELD"
    OUTPUT = "OUTPUT"
    COUNT = "COUNT"
    SKIPPED = "SKIPPED"

    NAME = "groundtopixel"
    DISPLAY_NAME = QT_TRANSLATE_NOOP("GroundToPixelAlgorithm", "Ground to pixel")
    GROUP = QT_TRANSLATE_NOOP("GroundToPixelAlgorithm", "Mapping")
    GROUP_ID = "mapping"
    ICON = "groundtopixel.svg"
    HELP = QT_TRANSLATE_NOOP("GroundToPixelAlgorithm",
                             "Where ground points are in the photos: per point and photo the pixel "
                             "(col to the right, row down from the photo's top-left corner, pixels "
                             "of the full photo), the range and whether the photo sees the point "
                             "(on the image, in front of the camera and, with a DEM, not hidden "
                             "behind terrain). The point's height comes from a 'z' field, else the "
                             "geometry's Z, else the DEM, else each photo's metadata ground plane. "
                             "Without PHOTO_FIELD every photo that sees a point gets a row (a "
                             "point no photo sees gets one row with an empty photo); with it, the "
                             "named photo only. The exact inverse of 'Pixels to ground', lens "
                             "included. err_px95 is the radius (pixels) holding 95 % of where the "
                             "point may really appear, from the calibration's uncertainty (or the "
                             "metadata's class) and, for a height taken from the DEM, DEM_SIGMA "
                             "(README 'Error bars'); empty under the paper method and where it "
                             "cannot be computed.")

    def initAlgorithm(self, config=None):
        self.add(QgsProcessingParameterFeatureSource(
            self.INPUT, self.tr("Ground points"), [QgsProcessing.SourceType.TypeVectorPoint]),
            self.tr("Points in any CRS; heights from a 'z' field, the geometry's Z, the DEM or "
                    "the metadata ground plane."))
        self.add_photo_parameters(target_crs=False)
        self.add(QgsProcessingParameterField(
            self.PHOTO_FIELD, self.tr("Photo field"), parentLayerParameterName=self.INPUT,
            optional=True),
            self.tr("Optional field naming, per point, the one photo to look in."))
        self.add_error_parameters(pixel=False)
        self.add(QgsProcessingParameterFeatureSink(
            self.OUTPUT, self.tr("Pixels"), QgsProcessing.SourceType.TypeVectorPoint),
            self.tr("The input's fields with photo, col, row, range_m, visible and err_px95 "
                    "(same-named input fields are replaced), one feature per point and photo, the "
                    "input's geometry."))
        self.addOutput(QgsProcessingOutputNumber(self.COUNT, self.tr("Features written")))
        self.addOutput(QgsProcessingOutputNumber(self.SKIPPED, self.tr("Photos skipped")))

    def process(self, parameters, context, feedback):
        source = self.parameterAsSource(parameters, self.INPUT, context)
        if source is None:
            raise QgsProcessingException(self.invalidSourceError(parameters, self.INPUT))
        if not source.sourceCrs().isValid():
            raise QgsProcessingException(self.tr("The point layer has no CRS."))
        setup = self.mapping_setup(parameters, context, feedback)
        photo_field = self.parameterAsString(parameters, self.PHOTO_FIELD, context)
        found = qgis_io.input_points(source, setup.epsg, context, feedback)
        if found is None:
            raise QgsProcessingException(self.tr("Cancelled."))
        features, xy, given_z = found

        settings = self.error_settings(parameters, context)
        own = make_fields(PIXEL_FIELDS + PIXEL_ERROR_FIELDS)
        names = {f.name().lower() for f in own}
        kept = [i for i, f in enumerate(source.fields()) if f.name().lower() not in names]
        fields = QgsFields()
        for i in kept:
            fields.append(source.fields()[i])
        for f in own:
            fields.append(f)
        wanted = None
        if photo_field:
            index = source.fields().lookupField(photo_field)
            if index < 0:
                raise QgsProcessingException(self.tr("No field '{0}'.").format(photo_field))
            wanted = [photo_key(str(f.attributes()[index] or "")) for f in features]

        # rows[i] = list of (photo, col, row, range, visible, err_px95) for feature i
        rows = [[] for _ in features]

        def locate(meta, mapper):
            idx = np.arange(len(features)) if wanted is None else np.array(
                [i for i, key in enumerate(wanted) if key == photo_key(meta.photo)], dtype=int)
            points = mapping.ground_points(xy[idx], given_z[idx], mapper.surface)
            col, row, _, _, visible, rng = mapper.sees(points)
            shown = visible if wanted is None else np.isfinite(col)
            px95 = np.full(len(idx), np.nan)
            if shown.any():
                px95[shown] = mapping.pixel_errors_px95(
                    mapper, setup.doc, setup.ground, points[shown],
                    ~np.isfinite(given_z[idx][shown]), settings)
            for j, i in enumerate(idx):
                if wanted is not None or visible[j]:
                    rows[i].append((meta.photo, col[j], row[j], rng[j], bool(visible[j]),
                                    px95[j]))

        # A photo no point asks for is not mapped (nor skipped for its metadata).
        metas = setup.metas if wanted is None else [
            m for m in setup.metas if photo_key(m.photo) in set(wanted)]
        skipped = self.skipped + self.map_photos(setup, feedback, locate, metas=metas,
                                                 span=85.0)

        # The sink is made once everything is computed: a cancelled run
        # leaves no output at all.
        sink, dest_id = self.output_sink(parameters, self.OUTPUT, context, fields,
                                         source.wkbType(), source.sourceCrs())
        count = 0
        for feature, found in zip(features, rows):
            attrs = feature.attributes()
            base = [attrs[i] for i in kept]
            for photo, col, row, rng, visible, px95 in found or [
                    (None, None, None, None, False, None)]:
                out = QgsFeature(fields)
                out.setGeometry(feature.geometry())
                numbers = [None if v is None else finite_or_none(float(v))
                           for v in (col, row, rng)]
                error = None if px95 is None else finite_or_none(float(px95))
                out.setAttributes(base + [photo] + numbers + [visible, error])
                sink.addFeature(out, QgsFeatureSink.Flag.FastInsert)
                count += 1
        styles.style_on_load(self, context, dest_id, "marker", styles.GROUND_POINT)
        return {self.OUTPUT: dest_id, self.COUNT: count, self.SKIPPED: skipped}

