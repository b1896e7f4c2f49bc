"""directgeo:groundtopixel — where ground points are in the photos."""

import math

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

from ..core.photos import photo_key
from ..core.projection import ModelError
from . import qgis_io, styles
from .base import MappingAlgorithm, make_fields

OWN_FIELDS = (("photo", "string"), ("col", "double"), ("row", "double"), ("range_m", "double"),
              ("visible", "bool"))


def input_points(source, epsg, context, feedback):
    """Features of a point source as (features, xy (N, 2) in the UTM grid
    ``epsg``, given heights (N,) — the ``z`` field, else the geometry's Z,
    else NaN)."""
    to_utm = qgis_io.transform(source.sourceCrs(), qgis_io.utm_crs(epsg), context)
    z_index = source.fields().lookupField("z")
    features, xy, z = [], [], []
    for feature in source.getFeatures():
        if feedback.isCanceled():
            raise QgsProcessingException("Cancelled.")
        geometry = feature.geometry()
        if geometry is None or geometry.isEmpty():
            feedback.pushWarning("Feature {0} has no geometry; skipped".format(feature.id()))
            continue
        point = geometry.constGet()
        if geometry.isMultipart():
            point = point.geometryN(0)
        p = to_utm.transform(point.x(), point.y())
        height = qgis_io.number(feature.attributes()[z_index]) if z_index >= 0 else None
        if height is None and point.is3D() and math.isfinite(point.z()):
            height = point.z()
        features.append(feature)
        xy.append((p.x(), p.y()))
        z.append(math.nan if height is None else height)
    return features, np.array(xy, dtype=float).reshape(-1, 2), np.array(z, dtype=float)


def ground_points(xy, given_z, surface):
    """(N, 3) points: the given heights, else the surface's (NaN off a DEM)."""
    z = np.where(np.isfinite(given_z), given_z, surface.height(xy[:, 0], xy[:, 1]))
    return np.column_stack([xy, z])


class GroundToPixelAlgorithm(MappingAlgorithm):
    INPUT = "INPUT"
    PHOTO_FIELD = "PHOTO_FIELD"
    OUTPUT = "OUTPUT"
    COUNT = "COUNT"
    SKIPPED = "SKIPPED"

    NAME = "groundtopixel"
    DISPLAY_NAME = "Ground to pixel"
    GROUP = "Mapping"
    GROUP_ID = "mapping"
    ICON = "groundtopixel.svg"
    HELP = ("Where ground points are in the photos: per point and photo the pixel (col to "
            "the right, row down from the photo's top-left corner, pixels of the full "
            "photo), the range and whether the photo sees the point (on the image, in front "
            "of the camera and, with a DEM, not hidden behind terrain). The point's height "
            "comes from a 'z' field, else the geometry's Z, else the DEM, else each photo's "
            "metadata ground plane. Without PHOTO_FIELD every photo that sees a point gets a "
            "row (a point no photo sees gets one row with an empty photo); with it, the "
            "named photo only. The exact inverse of 'Pixels to ground', lens included.")

    def initAlgorithm(self, config=None):  # noqa: N802
        self.add(QgsProcessingParameterFeatureSource(
            self.INPUT, self.tr("Ground points"), [QgsProcessing.SourceType.TypeVectorPoint]),
            "Points in any CRS; heights from a 'z' field, the geometry's Z, the DEM or the "
            "metadata ground plane.")
        self.add_photo_parameters(target_crs=False)
        self.add(QgsProcessingParameterField(
            self.PHOTO_FIELD, self.tr("Photo field"), parentLayerParameterName=self.INPUT,
            optional=True),
            "Optional field naming, per point, the one photo to look in.")
        self.add(QgsProcessingParameterFeatureSink(
            self.OUTPUT, self.tr("Pixels"), QgsProcessing.SourceType.TypeVectorPoint),
            "The input's fields with photo, col, row, range_m and visible (same-named input "
            "fields are replaced), one feature per point and photo, the input's geometry.")
        self.addOutput(QgsProcessingOutputNumber(self.COUNT, self.tr("Features written")))
        self.addOutput(QgsProcessingOutputNumber(self.SKIPPED, self.tr("Photos skipped")))

    def processAlgorithm(self, parameters, context, feedback):  # noqa: N802
        source = self.parameterAsSource(parameters, self.INPUT, context)
        if source is None:
            raise QgsProcessingException(self.invalidSourceError(parameters, self.INPUT))
        if not source.sourceCrs().isValid():
            raise QgsProcessingException(self.tr("The point layer has no CRS."))
        setup = self.mapping_setup(parameters, context, feedback)
        photo_field = self.parameterAsString(parameters, self.PHOTO_FIELD, context)
        features, xy, given_z = input_points(source, setup.epsg, context, feedback)

        own = make_fields(OWN_FIELDS)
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

        # rows[i] = list of (photo, col, row, range, visible) for feature i
        rows = [[] for _ in features]
        skipped = self.skipped
        n = len(setup.metas)
        for k, meta in enumerate(setup.metas):
            if feedback.isCanceled():
                raise QgsProcessingException(self.tr("Cancelled."))
            feedback.setProgress(10.0 + 85.0 * k / n)
            idx = np.arange(len(features)) if wanted is None else np.array(
                [i for i, key in enumerate(wanted) if key == photo_key(meta.photo)], dtype=int)
            if not idx.size:
                continue
            try:
                mapper = setup.mapper(meta)
                surface = setup.ground.surface(meta)
            except (ModelError, ValueError) as err:
                skipped += 1
                feedback.reportError(self.tr("Skipped {0}: {1}").format(meta.photo, err), False)
                continue
            points = ground_points(xy[idx], given_z[idx], surface)
            col, row, _, _, visible, rng = mapper.sees(points)
            for j, i in enumerate(idx):
                if wanted is not None or visible[j]:
                    rows[i].append((meta.photo, col[j], row[j], rng[j], bool(visible[j])))

        # The sink is made once everything is computed: a cancelled run
        # leaves no output at all.
        sink, dest_id = self.output_sink(parameters, self.OUTPUT, context, fields,
                                         source.wkbType(), source.sourceCrs())
        count = 0
        for feature, found in zip(features, rows):
            attrs = feature.attributes()
            base = [attrs[i] for i in kept]
            for photo, col, row, rng, visible in found or [(None, None, None, None, False)]:
                out = QgsFeature(fields)
                out.setGeometry(feature.geometry())
                out.setAttributes(base + [photo, _finite(col), _finite(row), _finite(rng),
                                          visible])
                sink.addFeature(out, QgsFeatureSink.Flag.FastInsert)
                count += 1
        styles.style_on_load(self, context, dest_id, "marker", styles.GROUND_POINT)
        return {self.OUTPUT: dest_id, self.COUNT: count, self.SKIPPED: skipped}


def _finite(value):
    """A float for a field, or None (NULL) for NaN and missing values."""
    if value is None:
        return None
    value = float(value)
    return value if math.isfinite(value) else None
