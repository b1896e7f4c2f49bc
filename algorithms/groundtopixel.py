"""directgeo:groundtopixel — where ground points are in the photos."""

from functools import partial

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
from ..adapter.fields import (
    PIXEL_ERROR_FIELDS,
    PIXEL_FIELDS,
    finite_or_none_list,
    make_fields,
)
from ..core import mapping
from ..core.errors import QT_TRANSLATE_NOOP
from ..core.io.photos import photo_key
from .base import MappingAlgorithm, PhotoMappers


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

    # Points read, located and written at a time: memory stays flat whatever
    # the layer's size; the tests lower it.
    CHUNK_ROWS = 50_000

    def process(self, parameters, context, feedback):
        source = self.parameterAsSource(parameters, self.INPUT, context)
        if source is None:
            raise QgsProcessingException(self.invalidSourceError(parameters, self.INPUT))
        if not source.sourceCrs().isValid():
            raise QgsProcessingException(self.tr("The point layer has no CRS."))
        setup = self.mapping_setup(parameters, context, feedback)
        photo_field = self.parameterAsString(parameters, self.PHOTO_FIELD, context)
        settings = self.error_settings(parameters, context)
        own = make_fields(PIXEL_FIELDS + PIXEL_ERROR_FIELDS)
        names = {f.name().lower() for f in own}
        kept = [i for i, f in enumerate(source.fields()) if f.name().lower() not in names]
        fields = QgsFields()
        for i in kept:
            fields.append(source.fields()[i])
        for f in own:
            fields.append(f)
        photo_index = None
        if photo_field:
            photo_index = source.fields().lookupField(photo_field)
            if photo_index < 0:
                raise QgsProcessingException(self.tr("No field '{0}'.").format(photo_field))
        metas_by_key = {}
        for meta in setup.metas:
            metas_by_key.setdefault(photo_key(meta.photo), []).append(meta)
        # A point seen by several photos is several features: the sink
        # numbers them (an input GeoPackage's fid would repeat).
        sink, dest_id = self.output_sink(parameters, self.OUTPUT, context, fields,
                                         source.wkbType(), source.sourceCrs(), new_ids=True)
        mappers = PhotoMappers(setup, on_failure=lambda meta, reason: feedback.reportError(
            self.photo_skipped(meta, reason), False))
        count, read = 0, 0
        total = source.featureCount() or 1
        for chunk in qgis_io.point_chunks(source, setup.epsg, context, feedback,
                                          self.CHUNK_ROWS):
            if chunk is None:
                raise self.cancelled(sink, dest_id)
            features, xy, given_z = chunk
            # rows[i] = list of (photo, col, row, range, visible, err_px95) for feature i
            rows = [[] for _ in features]
            wanted = None if photo_index is None else [
                photo_key(str(f.attributes()[photo_index] or "")) for f in features]

            # Without PHOTO_FIELD every photo is tried on every point; with it
            # a photo no point asks for is not mapped (nor skipped for its
            # metadata).
            if wanted is None:
                asked = [(meta, np.arange(len(features))) for meta in setup.metas]
            else:
                keys = np.array(wanted, dtype=object)
                asked = [(meta, np.flatnonzero(keys == key)) for key in dict.fromkeys(wanted)
                         for meta in metas_by_key.get(key, ())]
            for meta, idx in asked:
                if feedback.isCanceled():
                    raise self.cancelled(sink, dest_id)
                mappers.run(meta, partial(_locate, meta=meta, idx=idx, xy=xy, given_z=given_z,
                                          by_field=wanted is not None, rows=rows, setup=setup,
                                          settings=settings))
            count += self._write(sink, fields, kept, features, rows)
            read += len(features)
            feedback.setProgress(10.0 + 90.0 * min(read / total, 1.0))
        styles.style_on_load(self, context, dest_id, "marker", styles.GROUND_POINT)
        return {self.OUTPUT: dest_id, self.COUNT: count,
                self.SKIPPED: self.skipped + len(mappers.failed)}

    @staticmethod
    def _write(sink, fields, kept, features, rows) -> int:
        """A chunk's features, in the input's order, each point's photos in
        the folder's order; a point no photo sees gets one row without a
        photo."""
        template, out_features = QgsFeature(fields), []
        unseen = [(None, None, None, None, False, None)]
        for feature, found in zip(features, rows):
            attrs = feature.attributes()
            base = [attrs[i] for i in kept]
            geometry = feature.geometry()
            for values in found or unseen:
                out = QgsFeature(template)
                out.setGeometry(geometry)
                out.setAttributes(base + list(values))
                out_features.append(out)
        sink.addFeatures(out_features, QgsFeatureSink.Flag.FastInsert)
        return len(out_features)


def _locate(mapper, meta, idx, xy, given_z, by_field, rows, setup, settings):
    """Append to ``rows[i]`` (photo, col, row, range, visible, err_px95) of
    each point ``i`` of ``idx`` the photo sees (``by_field``: each point,
    the photo named for it)."""
    points = mapping.ground_points(xy[idx], given_z[idx], mapper.surface)
    col, row, _, _, visible, rng = mapper.sees(points)
    shown = np.isfinite(col) if by_field else visible
    px95 = np.full(len(idx), np.nan)
    if shown.any():
        px95[shown] = mapping.pixel_errors_px95(
            mapper, setup.doc, setup.ground, points[shown],
            ~np.isfinite(given_z[idx][shown]), settings)
    taken = np.arange(len(idx)) if by_field else np.flatnonzero(visible)
    columns = [finite_or_none_list(a[taken]) for a in (col, row, rng)]
    columns += [visible[taken].tolist(), finite_or_none_list(px95[taken])]
    for i, values in zip(idx[taken].tolist(), zip(*columns)):
        rows[i].append((meta.photo,) + values)

