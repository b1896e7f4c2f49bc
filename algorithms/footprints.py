"""directgeo:footprints — each photo's ground outline."""

import math

import numpy as np
from qgis.core import (
    QgsCsException,
    QgsFeature,
    QgsFeatureSink,
    QgsGeometry,
    QgsPointXY,
    QgsProcessing,
    QgsProcessingOutputNumber,
    QgsProcessingParameterFeatureSink,
    QgsWkbTypes,
)

from ..core import mapping
from ..core.projection import ModelError
from . import qgis_io, styles
from .base import MappingAlgorithm, make_fields
from .photometadata import finite_geometry, finite_or_none, qdatetime

BASE_FIELDS = (
    ("photo", "string"), ("time", "datetime"), ("method", "string"), ("gsd_cm", "double"),
    ("area_m2", "double"), ("abs_alt", "double"), ("rel_alt", "double"), ("yaw", "double"),
    ("pitch", "double"), ("roll", "double"), ("flags", "string"),
    ("cam_x", "double"), ("cam_y", "double"), ("cam_z", "double"), ("path", "string"),
)
PAPER_FIELDS = tuple((name, "double") for name in (
    "x0", "y0", "gamma_rad", "theta_rad", "psi_rad", "tx_rad", "ty_rad",
    "a11", "a12", "a13", "a21", "a22", "a23", "a31", "a32", "a33"))


class FootprintsAlgorithm(MappingAlgorithm):
    OUTPUT = "OUTPUT"
    COUNT = "COUNT"
    SKIPPED = "SKIPPED"

    NAME = "footprints"
    DISPLAY_NAME = "Photo footprints"
    GROUP = "Mapping"
    GROUP_ID = "mapping"
    ICON = "footprints.svg"
    HELP = ("The ground outline of every photo, on the metadata ground plane or a DEM, with "
            "the calibration's method (rigorous by default; the paper's method when the "
            "calibration file says so, which also writes each photo's calibrated basis). "
            "Ground sample distance at the image centre and area are in the output; an "
            "edge whose rays leave the DEM (or meet no-data) goes on to the level ground below "
            "the camera, an oblique photo's edge that sees the horizon is cut at the maximum "
            "range; both are flagged 'clipped'. Photos whose metadata cannot give a camera "
            "model are named in the log and skipped.")

    def initAlgorithm(self, config=None):  # noqa: N802
        self.add_photo_parameters()
        self.add_max_range(mapping.DEFAULT_FOOTPRINT_RANGE_M,
                           "Footprint edges whose rays reach farther (or above the horizon) "
                           "are cut at this horizontal distance from the camera.")
        self.add(QgsProcessingParameterFeatureSink(
            self.OUTPUT, self.tr("Footprints"), QgsProcessing.SourceType.TypeVectorPolygon),
            "Polygon layer, one feature per photo.")
        self.addOutput(QgsProcessingOutputNumber(self.COUNT, self.tr("Footprints written")))
        self.addOutput(QgsProcessingOutputNumber(self.SKIPPED, self.tr("Photos skipped")))

    def processAlgorithm(self, parameters, context, feedback):  # noqa: N802
        setup = self.mapping_setup(parameters, context, feedback)
        max_range = self.parameterAsDouble(parameters, self.MAX_RANGE, context)
        paper = setup.method == "paper"
        fields = make_fields(BASE_FIELDS + (PAPER_FIELDS if paper else ()))
        sink, dest_id = self.output_sink(parameters, self.OUTPUT, context, fields,
                                         QgsWkbTypes.Type.Polygon, setup.target_crs)
        to_target = qgis_io.transform(qgis_io.utm_crs(setup.epsg), setup.target_crs, context)
        skipped = self.skipped
        count = 0
        n = len(setup.metas)
        for i, meta in enumerate(setup.metas):
            if feedback.isCanceled():
                raise self.cancelled(sink, dest_id)
            feedback.setProgress(10.0 + 90.0 * i / n)
            try:
                mapper = setup.mapper(meta)
                vertices, clipped = mapper.footprint(max_range)
            except ModelError as err:
                skipped += 1
                feedback.reportError(self.tr("Skipped {0}: {1}").format(meta.photo, err), False)
                continue
            if not np.isfinite(vertices).all():
                skipped += 1
                feedback.reportError(self.tr("Skipped {0}: its footprint misses the ground")
                                     .format(meta.photo), False)
                continue
            ring = [QgsPointXY(x, y) for x, y in vertices[:, :2]]
            geometry = QgsGeometry.fromPolygonXY([ring + ring[:1]])
            area = geometry.area()
            usable = math.isfinite(area)
            if usable and not to_target.isShortCircuited():
                try:
                    geometry.transform(to_target)
                    usable = finite_geometry(geometry)
                except QgsCsException:
                    usable = False
            if not usable:
                skipped += 1
                feedback.reportError(self.tr("Skipped {0}: its footprint has no finite "
                                             "coordinates in the output CRS")
                                     .format(meta.photo), False)
                continue
            gsd = mapper.gsd_m()
            flags = ["clipped"] if clipped else []
            feature = QgsFeature(fields)
            feature.setGeometry(geometry)
            cam = mapper.position
            values = [meta.photo, qdatetime(meta.time), mapper.method,
                      gsd * 100.0 if math.isfinite(gsd) else None, area,
                      meta.abs_alt, meta.rel_alt, meta.yaw, meta.pitch, meta.roll,
                      ",".join(flags) or None, float(cam[0]), float(cam[1]), float(cam[2]),
                      meta.path]
            if paper:
                basis = mapper.attributes()
                values += [basis.get(name) for name, _ in PAPER_FIELDS]
            feature.setAttributes([finite_or_none(v) for v in values])
            sink.addFeature(feature, QgsFeatureSink.Flag.FastInsert)
            count += 1
        feedback.pushInfo(self.tr("{0} footprints, {1} photos skipped").format(count, skipped))
        styles.style_on_load(self, context, dest_id, "fill", styles.FOOTPRINT)
        return {self.OUTPUT: dest_id, self.COUNT: count, self.SKIPPED: skipped}
