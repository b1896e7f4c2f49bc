"""directgeo:photometadata — one point per photo at the camera position."""

from qgis.core import (
    QgsCoordinateReferenceSystem,
    QgsFeature,
    QgsGeometry,
    QgsPointXY,
    QgsProcessing,
    QgsProcessingOutputNumber,
    QgsProcessingParameterBoolean,
    QgsProcessingParameterFeatureSink,
    QgsProcessingParameterFile,
)

from ..adapter import compat, styles
from ..adapter.fields import PHOTO_FIELDS, finite_or_none, make_fields, qdatetime
from ..core.errors import QT_TRANSLATE_NOOP
from ..core.geometry.camera import intrinsics_from_metadata
from .base import DirectGeoAlgorithm, FeatureBatches

BATCH = 256  # features added to the sink at once


def metadata_attributes(meta):
    """The attribute values of a photo's feature, in PHOTO_FIELDS order (None = NULL;
    derived numbers that overflow, e.g. a 35 mm focal of 1e308, too)."""
    intr = intrinsics_from_metadata(meta)
    return [finite_or_none(value) for value in [
        meta.photo, meta.path, qdatetime(meta.time),
        meta.lat, meta.lon, meta.abs_alt, meta.rel_alt,
        meta.yaw, meta.pitch, meta.roll,
        meta.flight_yaw, meta.flight_pitch, meta.flight_roll,
        meta.focal_mm, meta.focal35_mm, meta.width, meta.height,
        meta.make, meta.model,
        meta.utm_x, meta.utm_y, meta.utm_epsg,
        intr.fx if intr else None, intr.fy if intr else None,
        intr.cx if intr else None, intr.cy if intr else None,
        intr.source if intr else None,
        meta.rtk_flag, meta.rtk_std_lat, meta.rtk_std_lon, meta.rtk_std_hgt,
        "; ".join(meta.warnings) or None,
    ]]


class PhotoMetadataAlgorithm(DirectGeoAlgorithm):
    INPUT = "INPUT"
    RECURSIVE = "RECURSIVE"
    OUTPUT = "OUTPUT"
    COUNT = "COUNT"
    SKIPPED = "SKIPPED"

    NAME = "photometadata"
    DISPLAY_NAME = QT_TRANSLATE_NOOP("PhotoMetadataAlgorithm", "Read photo metadata")
    GROUP = QT_TRANSLATE_NOOP("PhotoMetadataAlgorithm", "Photos")
    GROUP_ID = "photos"
    ICON = "photometadata.svg"
    HELP = QT_TRANSLATE_NOOP("PhotoMetadataAlgorithm",
                             "Reads the EXIF and DJI XMP metadata of drone photos (the file "
                             "headers only, never the pixels) into a point layer at the camera "
                             "positions (EPSG:4326): position, absolute and relative altitude, "
                             "gimbal and flight angles (degrees, DJI's conventions), focal "
                             "lengths, image size, camera model, the camera's UTM position and the "
                             "interior orientation DirectGeo will use (fx, fy, cx, cy in pixels, "
                             "and its source). A photo that cannot be read is reported by name and "
                             "skipped; missing values are NULL and explained in the 'warnings' "
                             "field.")

    def initAlgorithm(self, config=None):
        self.add(QgsProcessingParameterFile(
            self.INPUT, self.tr("Photos folder"),
            behavior=QgsProcessingParameterFile.Behavior.Folder),
            self.tr("A folder of JPEG photos (a script may also give one photo's path). "
                    "PHOTO_PATTERN picks one photo or a subset."))
        self.add(QgsProcessingParameterBoolean(
            self.RECURSIVE, self.tr("Include sub-folders"), defaultValue=False),
            self.tr("Also read the photos of every sub-folder."))
        self.add_photo_pattern()
        self.add(QgsProcessingParameterFeatureSink(
            self.OUTPUT, self.tr("Photo metadata"), QgsProcessing.SourceType.TypeVectorPoint),
            self.tr("Point layer, one feature per readable photo (photos without a GPS position "
                    "get an empty geometry)."))
        self.addOutput(QgsProcessingOutputNumber(self.COUNT, self.tr("Photos read")))
        self.addOutput(QgsProcessingOutputNumber(self.SKIPPED, self.tr("Photos skipped")))

    def process(self, parameters, context, feedback):
        paths = self.photo_paths(parameters, self.INPUT, context, feedback)
        fields = make_fields(PHOTO_FIELDS)
        sink, dest_id = self.output_sink(
            parameters, self.OUTPUT, context, fields, compat.WkbType.Point,
            QgsCoordinateReferenceSystem("EPSG:4326"))
        feedback.pushInfo(self.tr("Reading {0} photos").format(len(paths)))
        count = 0
        batches = FeatureBatches(sink, BATCH)
        # Cancelled (or failed): the boundary discards the half-written layer.
        for meta in self.read_photos(paths, feedback):
            feature = QgsFeature(fields)
            if meta.lat is not None and meta.lon is not None:
                feature.setGeometry(QgsGeometry.fromPointXY(QgsPointXY(meta.lon, meta.lat)))
            feature.setAttributes(metadata_attributes(meta))
            batches.add(feature)
            count += 1
            if meta.warnings:
                feedback.pushWarning("{0}: {1}".format(meta.photo, "; ".join(meta.warnings)))
        batches.flush()
        feedback.pushInfo(self.tr("{0} photos read, {1} skipped").format(count, self.skipped))
        styles.style_on_load(self, context, dest_id, "camera", styles.CAMERA)
        return {self.OUTPUT: dest_id, self.COUNT: count, self.SKIPPED: self.skipped}
