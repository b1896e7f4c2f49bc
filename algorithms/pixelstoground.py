"""directgeo:pixelstoground — ground coordinates of photo pixels."""

from collections import OrderedDict

import numpy as np
from qgis.core import (
    QgsFeature,
    QgsFeatureSink,
    QgsFields,
    QgsGeometry,
    QgsPoint,
    QgsProcessing,
    QgsProcessingException,
    QgsProcessingOutputNumber,
    QgsProcessingParameterEnum,
    QgsProcessingParameterFeatureSink,
    QgsProcessingParameterFeatureSource,
    QgsProcessingParameterNumber,
    QgsProcessingParameterRasterLayer,
)

from ..adapter import compat, qgis_io, styles
from ..adapter.fields import (
    GROUND_POINT_ERROR_FIELDS,
    GROUND_POINT_FIELDS,
    find_field,
    finite_or_none,
    make_fields,
    number,
)
from ..core import mapping
from ..core.codes import Ground
from ..core.errors import QT_TRANSLATE_NOOP
from ..core.geometry import geodesy, terrain
from ..core.io.photos import index_by_key, photo_key
from .base import MappingAlgorithm


class PixelsToGroundAlgorithm(MappingAlgorithm):
    PIXELS = "PIXELS"
    KNOWN = "KNOWN"
    VALUE = "VALUE"
    OUTPUT = "OUTPUT"
    COUNT = "COUNT"
    SKIPPED = "SKIPPED"

    KNOWN_OPTIONS = (QT_TRANSLATE_NOOP("PixelsToGroundAlgorithm", "Metadata ground plane"),
                     QT_TRANSLATE_NOOP("PixelsToGroundAlgorithm", "DEM"),
                     QT_TRANSLATE_NOOP("PixelsToGroundAlgorithm", "Fixed Z (formula 9)"),
                     QT_TRANSLATE_NOOP("PixelsToGroundAlgorithm", "Fixed X (formula 7)"),
                     QT_TRANSLATE_NOOP("PixelsToGroundAlgorithm", "Fixed Y (formula 8)"))

    NAME = "pixelstoground"
    DISPLAY_NAME = QT_TRANSLATE_NOOP("PixelsToGroundAlgorithm", "Pixels to ground")
    GROUP = QT_TRANSLATE_NOOP("PixelsToGroundAlgorithm", "Mapping")
    GROUP_ID = "mapping"
    ICON = "pixelstoground.svg"
    HELP = QT_TRANSLATE_NOOP("PixelsToGroundAlgorithm",
                             "Ground coordinates (x, y in the output CRS — the UTM zone of the "
                             "photos unless TARGET_CRS is given —, z and lat/lon) of pixels given "
                             "as rows 'photo, col, row' of a table, a layer or a CSV file. col "
                             "goes right and row down from the photo's top-left corner (the centre "
                             "of the top-left pixel is 0.5, 0.5). The ground is the metadata "
                             "plane, a DEM, or a known Z, X or Y (the paper's formulas 9, 7, 8; X "
                             "and Y in the photos' UTM zone). A pixel outside the image or whose "
                             "ray misses the ground (above the horizon, off the DEM) is kept with "
                             "an empty geometry and a 'flags' text; rows naming a photo that is "
                             "not in the folder are skipped and counted. Every point gets an error "
                             "bar (README 'Error bars'): err_h95_m, the radius holding 95 % of its "
                             "horizontal error, the 95 % ellipse (err_major_m, err_minor_m, "
                             "err_azimuth_deg clockwise from the UTM grid's north) and on a DEM "
                             "err_z95_m, propagated from the calibration's uncertainty (or the "
                             "metadata's class without one), the pixel's σ (PIXEL_SIGMA) and the "
                             "DEM's (DEM_SIGMA); empty, with a flag, where the ray grazes the "
                             "ground or nears the horizon.")

    def initAlgorithm(self, config=None):
        self.add_photo_parameters(dem=False)
        self.add(QgsProcessingParameterFeatureSource(
            self.PIXELS, self.tr("Pixels"), [QgsProcessing.SourceType.TypeVector]),
            self.tr("Table, layer or CSV file with the fields photo (file name, with or without "
                    "extension), col and row (pixels of the full-size photo)."))
        self.add(QgsProcessingParameterEnum(
            self.KNOWN, self.tr("Known ground"), options=[self.tr(o) for o in
                                                          self.KNOWN_OPTIONS],
            defaultValue=0),
            self.tr("What is known of the ground point: the metadata ground plane (Z = absolute − "
                    "relative altitude, the take-off height), a DEM, or one coordinate (Z, X or "
                    "Y) given in VALUE."))
        self.add(QgsProcessingParameterNumber(
            self.VALUE, self.tr("Known coordinate value (m)"),
            type=QgsProcessingParameterNumber.Type.Double, optional=True),
            self.tr("The known Z (height), X (easting) or Y (northing), in metres in the photos' "
                    "UTM zone, for KNOWN 2, 3 or 4."))
        self.add(QgsProcessingParameterRasterLayer(self.DEM, self.tr("DEM"), optional=True),
                 self.tr("Terrain or surface model for KNOWN 1 (any CRS; heights in the vertical "
                         "reference of the photos' altitudes)."))
        self.add_max_range(terrain.DEFAULT_MAX_RANGE_M,
                           self.tr("Rays that do not meet the ground within this distance are "
                                   "flagged."))
        self.add_error_parameters()
        self.add(QgsProcessingParameterFeatureSink(
            self.OUTPUT, self.tr("Ground points"), QgsProcessing.SourceType.TypeVectorPoint),
            self.tr("Point layer: photo, col, row, x, y, z, lat, lon, range_m, method, flags, "
                    "err_h95_m, err_major_m, err_minor_m, err_azimuth_deg, err_z95_m and the "
                    "input's other fields."))
        self.addOutput(QgsProcessingOutputNumber(self.COUNT, self.tr("Points written")))
        self.addOutput(QgsProcessingOutputNumber(self.SKIPPED, self.tr("Rows skipped")))

    def process(self, parameters, context, feedback):
        known = self.parameterAsEnum(parameters, self.KNOWN, context)
        value = self.parameterAsDouble(parameters, self.VALUE, context) \
            if parameters.get(self.VALUE) not in (None, "") else None
        if known in (Ground.Z, Ground.X, Ground.Y) and value is None:
            raise QgsProcessingException(self.tr("KNOWN {0} needs a VALUE.").format(known))
        source = self.parameterAsSource(parameters, self.PIXELS, context)
        if source is None:
            raise QgsProcessingException(self.invalidSourceError(parameters, self.PIXELS))
        in_fields = source.fields()
        idx = {name: find_field(in_fields, name) for name in ("photo", "col", "row")}
        missing = [name for name, i in idx.items() if i < 0]
        if missing:
            raise QgsProcessingException(self.tr("The pixel table lacks the field(s) {0}.")
                                         .format(", ".join(missing)))
        setup = self.mapping_setup(parameters, context, feedback, known=known, value=value)
        max_range = self.parameterAsDouble(parameters, self.MAX_RANGE, context)
        settings = self.error_settings(parameters, context)

        own = make_fields(GROUND_POINT_FIELDS + GROUND_POINT_ERROR_FIELDS)
        own_names = {f.name().lower() for f in own}
        kept = [i for i, f in enumerate(in_fields) if f.name().lower() not in own_names]
        fields = QgsFields(own)
        for i in kept:
            fields.append(in_fields[i])
        sink, dest_id = self.output_sink(parameters, self.OUTPUT, context, fields,
                                         compat.WkbType.PointZ, setup.target_crs)
        to_target = qgis_io.transform(qgis_io.utm_crs(setup.epsg), setup.target_crs, context)

        # Rows grouped by photo, so each photo's pixels are mapped in one call.
        by_photo = OrderedDict()
        skipped = 0
        total = source.featureCount() or 1
        for n, feature in enumerate(source.getFeatures()):
            if feedback.isCanceled():
                raise self.cancelled(sink, dest_id)
            attrs = feature.attributes()
            col = number(attrs[idx["col"]])
            row = number(attrs[idx["row"]])
            name = attrs[idx["photo"]]
            by_photo.setdefault(photo_key(str(name)), []).append(
                (str(name), col, row, [attrs[i] for i in kept]))
            if n % 1000 == 0:
                feedback.setProgress(10.0 + 20.0 * n / total)
        index, duplicates = index_by_key(m.path for m in setup.metas)
        for dropped, kept_path in duplicates:
            feedback.pushWarning(self.tr("{0} has the same name as {1}; using the latter")
                                 .format(dropped, kept_path))
        metas = {m.path: m for m in setup.metas}
        rows_of, mapped = {}, []
        for key, rows in by_photo.items():
            meta = metas.get(index.get(key))
            if meta is None and key in self.unreadable:
                # Its one error line, with the reason, was written when it was read.
                skipped += len(rows)
                feedback.pushInfo(self.tr("{0} pixel rows of {1} skipped with the photo")
                                  .format(len(rows), rows[0][0]))
            elif meta is None:
                skipped += len(rows)
                feedback.reportError(self.tr("Skipped {0} pixel rows of {1}: no such photo in "
                                             "the folder (or it could not be read)")
                                     .format(len(rows), rows[0][0]), False)
            else:
                rows_of[meta.path] = rows
                mapped.append(meta)
        written = []

        def write(meta, mapper):
            written.append(self._write_photo_points(sink, fields, mapper, meta,
                                                    rows_of[meta.path], setup, max_range,
                                                    to_target, settings))

        def skip_text(meta, reason):
            nonlocal skipped
            skipped += len(rows_of[meta.path])
            return self.tr("Skipped {0} pixel rows of {1}: {2}").format(
                len(rows_of[meta.path]), meta.photo, reason)

        self.map_photos(setup, feedback, write, metas=mapped, start=30.0, span=70.0,
                        on_cancel=lambda: self.cancelled(sink, dest_id), skip_text=skip_text)
        count = sum(written)
        feedback.pushInfo(self.tr("{0} points written, {1} rows skipped").format(count, skipped))
        styles.style_on_load(self, context, dest_id, "marker", styles.GROUND_POINT)
        return {self.OUTPUT: dest_id, self.COUNT: count, self.SKIPPED: skipped}

    def _write_photo_points(self, sink, fields, mapper, meta, rows, setup, max_range,
                            to_target, settings):
        cols = np.array([r[1] if r[1] is not None else np.nan for r in rows], dtype=float)
        rws = np.array([r[2] if r[2] is not None else np.nan for r in rows], dtype=float)
        numeric = np.isfinite(cols) & np.isfinite(rws)
        width, height = mapper.image_size
        on_image = numeric & (cols >= 0) & (cols <= width) & (rws >= 0) & (rws <= height)
        points = np.full((len(rows), 3), np.nan)
        ok = np.zeros(len(rows), dtype=bool)
        rng = np.full(len(rows), np.nan)
        if on_image.any():
            p, o, r = mapper.pixel_to_ground(cols[on_image], rws[on_image], max_range)
            points[on_image], ok[on_image], rng[on_image] = p, o, r
        bars = np.full((len(rows), len(GROUND_POINT_ERROR_FIELDS)), np.nan)
        bar_flags = np.full(len(rows), None, dtype=object)
        if ok.any():
            e = mapping.ground_errors(mapper, setup.doc, setup.ground, cols[ok], rws[ok],
                                      settings, max_range)
            bars[ok] = np.column_stack([e.h95_m, e.major_m, e.minor_m, e.azimuth_deg,
                                        e.z95_m])
            bar_flags[ok] = e.flags
        lon = np.full(len(rows), np.nan)
        lat = np.full(len(rows), np.nan)
        if ok.any():
            lon[ok], lat[ok] = geodesy.utm_to_lonlat(points[ok, 0], points[ok, 1], setup.epsg)
        written = 0
        for i, (_, col, row, extra) in enumerate(rows):
            feature = QgsFeature(fields)
            xyz = [None, None, None]
            placed = False
            if ok[i]:
                geometry = QgsGeometry(QgsPoint(*points[i]))
                placed = qgis_io.transform_geometry(geometry, to_target)
            if placed:
                feature.setGeometry(geometry)
                at = geometry.constGet()
                xyz = [at.x(), at.y(), float(points[i, 2])]
                flag = bar_flags[i]
            elif ok[i]:
                flag = "no finite coordinates in the output CRS"
            elif not numeric[i]:
                flag = "col/row not numbers"
            elif not on_image[i]:
                flag = "outside the image"
            else:
                flag = "no ground (above the horizon, beyond the range or off the DEM)"
            values = [meta.photo, col, row] + xyz + [
                float(lat[i]) if placed else None, float(lon[i]) if placed else None,
                float(rng[i]) if placed else None, mapper.method, flag] + [
                float(v) if placed else None for v in bars[i]] + extra
            feature.setAttributes([finite_or_none(v) for v in values])
            sink.addFeature(feature, QgsFeatureSink.Flag.FastInsert)
            written += 1
        return written
