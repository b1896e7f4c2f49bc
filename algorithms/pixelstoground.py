"""directgeo:pixelstoground — ground coordinates of photo pixels."""

import numpy as np
from qgis.core import (
    QgsFeature,
    QgsFields,
    QgsGeometry,
    QgsProcessing,
    QgsProcessingException,
    QgsProcessingFeatureSourceDefinition,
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
    finite_or_none_list,
    make_fields,
)
from ..core import mapping
from ..core.codes import Ground
from ..core.errors import QT_TRANSLATE_NOOP
from ..core.geometry import geodesy, terrain
from ..core.io.photos import index_by_key, photo_key
from .base import FeatureBatches, MappingAlgorithm, PhotoMappers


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
        index, duplicates = index_by_key(m.path for m in setup.metas)
        for dropped, kept_path in duplicates:
            feedback.pushWarning(self.tr("{0} has the same name as {1}; using the latter")
                                 .format(dropped, kept_path))
        metas = {m.path: m for m in setup.metas}
        run = _Run(setup, sink, fields, max_range, settings,
                   qgis_io.transform(qgis_io.utm_crs(setup.epsg), setup.target_crs, context))

        # Rows are read, mapped and written a chunk at a time, in the input's
        # order; a photo's mapper is built once (PhotoMappers).
        photos = {}  # the text in the photo field → its _Photo
        total, read = source.featureCount() or 1, 0
        for names, cols, rows, extras in self._batches(parameters, context, source, idx, kept,
                                                       feedback):
            if feedback.isCanceled():
                raise self.cancelled(sink, dest_id)
            run.chunk(self._photo_codes(names, photos, index, metas), cols, rows, extras,
                      lambda: self.cancelled(sink, dest_id), feedback)
            read += len(names)
            feedback.setProgress(10.0 + 90.0 * min(read / total, 1.0))
        if feedback.isCanceled():  # while reading a chunk
            raise self.cancelled(sink, dest_id)
        skipped = 0
        for photo in run.photos:
            if photo.meta is None and photo.key in self.unreadable:
                # Its one error line, with the reason, was written when it was read.
                feedback.pushInfo(self.tr("{0} pixel rows of {1} skipped with the photo")
                                  .format(photo.skipped, photo.name))
            elif photo.meta is None:
                feedback.reportError(self.tr("Skipped {0} pixel rows of {1}: no such photo in "
                                             "the folder (or it could not be read)")
                                     .format(photo.skipped, photo.name), False)
            skipped += photo.skipped
        for path, (meta, reason) in run.mappers.failed.items():
            feedback.reportError(self.tr("Skipped {0} pixel rows of {1}: {2}").format(
                run.failed_rows[path], meta.photo, reason), False)
            skipped += run.failed_rows[path]
        feedback.pushInfo(self.tr("{0} points written, {1} rows skipped").format(
            run.batches.written, skipped))
        styles.style_on_load(self, context, dest_id, "marker", styles.GROUND_POINT)
        return {self.OUTPUT: dest_id, self.COUNT: run.batches.written, self.SKIPPED: skipped}

    # Rows read, mapped and written at a time: memory stays flat whatever
    # the table's size (bench/bench_streaming.py); the tests lower it.
    CHUNK_ROWS = 100_000

    def _batches(self, parameters, context, source, idx, kept, feedback):
        """The pixel table in chunks of CHUNK_ROWS rows: (photo values, col
        values, row values, the kept fields' values per row).  A whole CSV
        or GeoPackage table is read as columns (``qgis_io.column_batches``),
        anything else feature by feature (no geometry)."""
        in_fields = source.fields()
        own = [in_fields[idx[name]].name() for name in ("photo", "col", "row")]
        extra = [in_fields[i].name() for i in kept]
        layer = None if isinstance(parameters.get(self.PIXELS),
                                   QgsProcessingFeatureSourceDefinition) else \
            self.parameterAsVectorLayer(parameters, self.PIXELS, context)
        batches = qgis_io.column_batches(layer, own + extra, self.CHUNK_ROWS)
        if batches is not None:
            for batch in batches:
                yield tuple(batch[name] for name in own) + (
                    [list(values) for values in zip(*(batch[name] for name in extra))],)
            return
        names, cols, rows, extras = [], [], [], []
        i_photo, i_col, i_row = idx["photo"], idx["col"], idx["row"]
        for n, feature in enumerate(source.getFeatures(qgis_io.no_geometry_request())):
            if n % 1000 == 0 and feedback.isCanceled():
                return  # the caller asks again, and removes the output
            attrs = feature.attributes()
            names.append(attrs[i_photo])
            cols.append(attrs[i_col])
            rows.append(attrs[i_row])
            if kept:
                extras.append([attrs[i] for i in kept])
            if len(names) == self.CHUNK_ROWS:
                yield names, cols, rows, extras
                names, cols, rows, extras = [], [], [], []
        if names:
            yield names, cols, rows, extras

    @staticmethod
    def _photo_codes(names, photos, index, metas):
        """The _Photo of each row's photo text (one per distinct text)."""
        codes = []
        for name in names:
            # A number, or NULL: as QGIS shows it (str(NULL) is "NULL" too).
            text = name if isinstance(name, str) else "NULL" if name is None else str(name)
            photo = photos.get(text)
            if photo is None:
                key = photo_key(text)
                photo = photos[text] = _Photo(text, key, metas.get(index.get(key)))
            codes.append(photo)
        return codes


class _Photo:
    """A photo as the pixel table names it: the first text naming it, its
    ``photo_key``, its metadata (None: not in the folder or unreadable) and
    how many of its rows were skipped."""

    def __init__(self, name, key, meta):
        self.name, self.key, self.meta = name, key, meta
        self.skipped = 0


class _Run:
    """One pixelstoground run's writing: ``chunk`` maps a chunk of rows
    photo by photo and writes them in the input's order."""

    def __init__(self, setup, sink, fields, max_range, settings, to_target):
        self.setup, self.fields = setup, fields
        self.max_range, self.settings, self.to_target = max_range, settings, to_target
        self.mappers = PhotoMappers(setup)
        self.failed_rows = {}  # path of a photo whose mapping failed → its rows skipped
        self.photos = []  # every _Photo met, in the order met (for the closing lines)
        self._seen = set()
        self.batches = FeatureBatches(sink, _SINK_BATCH)

    def chunk(self, photos, col_values, row_values, extras, on_cancel, feedback):
        n = len(photos)
        cols = qgis_io.numbers(col_values)
        rws = qgis_io.numbers(row_values)
        numeric = np.isfinite(cols) & np.isfinite(rws)
        on_image = np.zeros(n, dtype=bool)
        points = np.full((n, 3), np.nan)
        ok = np.zeros(n, dtype=bool)
        rng = np.full(n, np.nan)
        bars = np.full((n, len(GROUND_POINT_ERROR_FIELDS)), np.nan)
        bar_flags = np.full(n, None, dtype=object)
        method = np.full(n, None, dtype=object)
        photo_names = np.full(n, None, dtype=object)
        write = np.zeros(n, dtype=bool)

        # Group the chunk's rows by photo: a stable sort of a code per photo.
        groups = {}
        for photo in photos:
            if photo not in groups:
                groups[photo] = len(groups)
        code = np.fromiter((groups[p] for p in photos), dtype=np.int64, count=n)
        order = np.argsort(code, kind="stable")
        bounds = np.flatnonzero(np.diff(code[order])) + 1
        for photo, rows_at in zip(groups, np.split(order, bounds)):
            if feedback.isCanceled():
                raise on_cancel()
            if photo not in self._seen:
                self._seen.add(photo)
                self.photos.append(photo)
            meta = photo.meta
            if meta is None:
                photo.skipped += len(rows_at)
                continue

            def work(mapper, at=rows_at):
                width, height = mapper.image_size
                c, r = cols[at], rws[at]
                inside = numeric[at] & (c >= 0) & (c <= width) & (r >= 0) & (r <= height)
                on_image[at] = inside
                on = at[inside]
                if len(on):
                    points[on], ok[on], rng[on] = mapper.pixel_to_ground(
                        cols[on], rws[on], self.max_range)
                hit = at[ok[at]]
                if len(hit):
                    e = mapping.ground_errors(mapper, self.setup.doc, self.setup.ground,
                                              cols[hit], rws[hit], self.settings,
                                              self.max_range)
                    bars[hit] = np.column_stack([e.h95_m, e.major_m, e.minor_m,
                                                 e.azimuth_deg, e.z95_m])
                    bar_flags[hit] = e.flags
                method[at] = mapper.method

            if self.mappers.run(meta, work):
                write[rows_at] = True
                photo_names[rows_at] = meta.photo
            else:
                ok[rows_at] = False
                self.failed_rows[meta.path] = self.failed_rows.get(meta.path, 0) + len(rows_at)

        # Everything per row, vectorised; then one loop that only builds features.
        lon = np.full(n, np.nan)
        lat = np.full(n, np.nan)
        if ok.any():
            lon[ok], lat[ok] = geodesy.utm_to_lonlat(points[ok, 0], points[ok, 1],
                                                     self.setup.epsg)
        x, y = qgis_io.transform_xy(self.to_target, points[:, 0], points[:, 1])
        placed = ok & np.isfinite(x) & np.isfinite(y) & np.isfinite(points[:, 2])
        flags = np.where(placed, bar_flags, None)
        flags[ok & ~placed] = "no finite coordinates in the output CRS"
        flags[~ok & on_image] = "no ground (above the horizon, beyond the range or off the DEM)"
        flags[~on_image] = "outside the image"
        flags[~numeric] = "col/row not numbers"
        z = points[:, 2]
        columns = [photo_names, cols, rws] + [
            np.where(placed, v, np.nan) for v in (x, y, z, lat, lon, rng)] + [method, flags] + [
            np.where(placed, bars[:, k], np.nan) for k in range(bars.shape[1])]
        at = np.flatnonzero(write)
        columns = [finite_or_none_list(c[at]) for c in columns]
        if extras:
            columns += [list(c) for c in zip(*[extras[i] for i in at.tolist()])]
        # Each placed point's geometry as WKB (little-endian Point Z), made
        # for the whole chunk at once: QgsGeometry.fromWkb of a slice is
        # twice as fast as building a QgsPoint per row.
        wkb = np.zeros(len(at), dtype=_POINT_Z_WKB)
        wkb["byte_order"], wkb["type"] = 1, 1001
        wkb["x"], wkb["y"], wkb["z"] = x[at], y[at], z[at]
        wkb = wkb.tobytes()
        size = _POINT_Z_WKB.itemsize
        template = QgsFeature(self.fields)
        for i, (values, put) in enumerate(zip(zip(*columns), placed[at].tolist())):
            if feedback.isCanceled():
                raise on_cancel()
            feature = QgsFeature(template)
            if put:
                geometry = QgsGeometry()
                geometry.fromWkb(wkb[i * size:(i + 1) * size])
                feature.setGeometry(geometry)
            feature.setAttributes(list(values))
            self.batches.add(feature)
        self.batches.flush()


# Features handed to the sink at a time: few enough that a chunk's
# QgsFeatures never all live at once.
_SINK_BATCH = 10_000
_POINT_Z_WKB = np.dtype([("byte_order", "u1"), ("type", "<u4"), ("x", "<f8"), ("y", "<f8"),
                         ("z", "<f8")])

