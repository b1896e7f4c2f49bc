"""directgeo:calibrate — learn a camera's calibration from reference photos."""

import math
import os
from typing import NamedTuple

import numpy as np
from qgis.core import (
    QgsPointXY,
    QgsProcessing,
    QgsProcessingException,
    QgsProcessingOutputFile,
    QgsProcessingOutputNumber,
    QgsProcessingParameterBoolean,
    QgsProcessingParameterEnum,
    QgsProcessingParameterFeatureSource,
    QgsProcessingParameterField,
    QgsProcessingParameterFile,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterRasterLayer,
    QgsProcessingParameterString,
    QgsWkbTypes,
)

from ..core import calibration, mapping, paper, report, terrain
from ..core.calibration_file import CalibrationFileError, camera_of, write_calibration
from ..core.photos import index_by_key, photo_key
from . import qgis_io
from .base import DirectGeoAlgorithm

SOFTWARE = "DirectGeo"


class Reference(NamedTuple):
    """One reference feature, checked: its photo, geometry and attributes."""

    path: str
    geometry: object
    attrs: list
    fields: object
    label: str
    kind: str       # "corner" (a footprint polygon) or "gcp"
    to_utm: object  # QgsCoordinateTransform to the run's UTM zone

_PAPER_CORNERS = {calibration.CORNER_ORDER_AUTO: paper.CORNERS_AUTO,
                  calibration.CORNER_ORDER_TL_BL_BR_TR: paper.CORNERS_TL_BL_BR_TR,
                  calibration.CORNER_ORDER_TL_TR_BR_BL: paper.CORNERS_TL_TR_BR_BL}


class _Feedback:
    """core.calibration's progress/cancel interface over a QGIS feedback."""

    def __init__(self, feedback, start, span):
        self.feedback, self.start, self.span = feedback, start, span

    def progress(self, fraction, text):
        self.feedback.setProgress(self.start + self.span * fraction)

    def canceled(self):
        return self.feedback.isCanceled()


class CalibrateAlgorithm(DirectGeoAlgorithm):
    PHOTOS = "PHOTOS"
    RECURSIVE = "RECURSIVE"
    REFERENCE = "REFERENCE"
    CONTROL_POINTS = "CONTROL_POINTS"
    PHOTO_FIELD = "PHOTO_FIELD"
    CORNER_ORDER = "CORNER_ORDER"
    METHOD = "METHOD"
    DEM = "DEM"
    PAPER_VIEW = "PAPER_VIEW"
    OUTPUT = "OUTPUT"
    REPORT = "REPORT"
    RMSE_M = "RMSE_M"
    PHOTOS_USED = "PHOTOS_USED"

    METHODS = ("Rigorous (pinhole + lens, least squares)", "Paper (Richter & Chuklin 2024)")
    CORNER_ORDERS = ("Automatic (the order that fits, any start vertex, either winding)",
                     "Top-left, bottom-left, bottom-right, top-right (the paper's)",
                     "Top-left, top-right, bottom-right, bottom-left")

    NAME = "calibrate"
    DISPLAY_NAME = "Calibrate camera from reference photos"
    GROUP = "Calibration"
    GROUP_ID = "calibration"
    ICON = "calibrate.svg"
    HELP = ("Learns what the metadata of a camera gets wrong from a few reference photos "
            "whose ground footprint (a polygon of the photo's 4 image corners) or ground "
            "control points (points with photo, col, row and optionally z) you know, and "
            "writes a calibration file for footprints, pixels to ground and the other "
            "algorithms. The rigorous method (default) fits boresight, focal scale, "
            "principal point, lens k1 and a camera position offset by robust least squares, "
            "after trying the 24 axis-aligned camera mountings and both yaw sources, and, "
            "when the references show them clearly, a level tilt of all cameras, the "
            "part of the aircraft's lean the gimbal follows and the delay between the "
            "position fix and the exposure; parameters the references "
            "cannot determine stay fixed and are reported. The "
            "paper method reproduces Richter & Chuklin (2024): a search over angle 'views' "
            "and the calibrated basis of formulas (5)–(9). The optional HTML report has "
            "every parameter with its uncertainty, the residuals per photo in metres and "
            "pixels, leave-one-photo-out errors and a picture of the residuals.")

    def initAlgorithm(self, config=None):  # noqa: N802
        self.add(QgsProcessingParameterFile(
            self.PHOTOS, self.tr("Photos folder"),
            behavior=QgsProcessingParameterFile.Behavior.Folder),
            "The folder holding the reference photos (more photos may be there).")
        self.add(QgsProcessingParameterFeatureSource(
            self.REFERENCE, self.tr("Reference footprints or ground control points"),
            [QgsProcessing.SourceType.TypeVectorPolygon,
             QgsProcessing.SourceType.TypeVectorPoint]),
            "Polygons: one per reference photo, its 4 vertices the ground positions of the "
            "photo's corners. Points: ground control points with fields col, row (the "
            "pixel in the photo) and optionally z. Any CRS; the photo named in PHOTO_FIELD.")
        self.add(QgsProcessingParameterField(
            self.PHOTO_FIELD, self.tr("Photo name field"), defaultValue="photo",
            parentLayerParameterName=self.REFERENCE, optional=True),
            "Field with the photo's file name (case-insensitive, with or without extension), "
            "in the reference layer and the control points.")
        self.add(QgsProcessingParameterFeatureSource(
            self.CONTROL_POINTS, self.tr("More ground control points"),
            [QgsProcessing.SourceType.TypeVectorPoint], optional=True),
            "Rigorous method: ground control points (photo, col, row, optional z) used "
            "together with the reference footprints.", advanced=True)
        self.add(QgsProcessingParameterEnum(
            self.CORNER_ORDER, self.tr("Corner order of the polygons"),
            options=[self.tr(o) for o in self.CORNER_ORDERS], defaultValue=0),
            "How a polygon's vertices map to the image corners: found automatically per "
            "polygon (any start vertex, either winding), or given.")
        self.add(QgsProcessingParameterEnum(
            self.METHOD, self.tr("Method"), options=[self.tr(o) for o in self.METHODS],
            defaultValue=0),
            "Rigorous (a real camera model; the default) or the paper's method.")
        self.add(QgsProcessingParameterRasterLayer(self.DEM, self.tr("DEM"), optional=True),
                 "Ground heights of the reference points (any CRS). Without it: a point's z "
                 "field or Z, else the photo's metadata ground plane.")
        self.add(QgsProcessingParameterFileDestination(
            self.OUTPUT, self.tr("Calibration file"), fileFilter="JSON (*.json)"),
            "Where to write the calibration (JSON, written atomically).")
        self.add(QgsProcessingParameterFileDestination(
            self.REPORT, self.tr("Report"), fileFilter="HTML (*.html)", optional=True,
            createByDefault=False),
            "Optional HTML report: parameters ± σ, residuals, leave-one-out, picture.")
        self.add(QgsProcessingParameterString(
            self.PAPER_VIEW, self.tr("Paper method: force a view"), optional=True),
            "Paper method only: use this view instead of the best by formula (4), written "
            "as d=(-π/2, -3π/2, -3π/2) s=(-1, -1, -1) c=(1, 0, 2) (the paper's Table 6 "
            "view 4). It must survive the view search on the references.", advanced=True)
        self.add(QgsProcessingParameterBoolean(
            self.RECURSIVE, self.tr("Include sub-folders"), defaultValue=False),
            "Also look for the reference photos in sub-folders.", advanced=True)
        self.addOutput(QgsProcessingOutputNumber(self.RMSE_M, self.tr("RMS residual (m)")))
        self.addOutput(QgsProcessingOutputNumber(self.PHOTOS_USED,
                                                 self.tr("Reference photos used")))
        self.addOutput(QgsProcessingOutputFile(self.REPORT, self.tr("Report")))

    # -- reading the references ------------------------------------------------
    def processAlgorithm(self, parameters, context, feedback):  # noqa: N802
        method = self.parameterAsEnum(parameters, self.METHOD, context)
        order = self.parameterAsEnum(parameters, self.CORNER_ORDER, context)
        out_path = self.parameterAsFileOutput(parameters, self.OUTPUT, context)
        report_path = self.parameterAsFileOutput(parameters, self.REPORT, context) \
            if parameters.get(self.REPORT) else ""
        folder = self.parameterAsFile(parameters, self.PHOTOS, context)
        recursive = self.parameterAsBoolean(parameters, self.RECURSIVE, context)
        source = self.parameterAsSource(parameters, self.REFERENCE, context)
        if source is None:
            raise QgsProcessingException(self.invalidSourceError(parameters, self.REFERENCE))
        field_name = self.parameterAsString(parameters, self.PHOTO_FIELD, context) or "photo"
        extra = self.parameterAsSource(parameters, self.CONTROL_POINTS, context) \
            if parameters.get(self.CONTROL_POINTS) else None
        polygons = QgsWkbTypes.geometryType(source.wkbType()) == \
            QgsWkbTypes.GeometryType.PolygonGeometry
        if method == 1 and (not polygons or extra is not None):
            raise QgsProcessingException(self.tr(
                "The paper method calibrates from footprint polygons, not control points."))

        paths = self.list_photos(folder, recursive)
        index, duplicates = index_by_key(paths)
        for dropped, kept in duplicates:
            feedback.pushWarning(self.tr("{0} has the same name as {1}; using the latter")
                                 .format(dropped, kept))
        features = []
        for layer, label in ((source, self.tr("reference")), (extra, self.tr("control point"))):
            if layer is not None:
                features += self._reference_features(layer, label, field_name, index, folder,
                                                     feedback)
        metas = self._read_reference_photos(features, feedback)
        epsg = qgis_io.run_epsg(metas)
        utm = qgis_io.utm_crs(epsg)
        transforms = {id(layer): qgis_io.transform(layer.sourceCrs(), utm, context)
                      for layer in (source, extra) if layer is not None}
        features = [f._replace(to_utm=transforms[f.to_utm]) for f in features]
        dem_layer = self.parameterAsRasterLayer(parameters, self.DEM, context) \
            if parameters.get(self.DEM) else None
        dem = qgis_io.read_dem(dem_layer, epsg, feedback) if dem_layer is not None else None
        feedback.setProgress(15)

        if method == 1:
            doc, pictures, rows, params, notes = self._paper(
                metas, features, epsg, order, parameters, context, feedback)
        else:
            doc, pictures, rows, params, notes = self._rigorous(
                metas, features, epsg, dem, order, feedback)
        if feedback.isCanceled():
            raise QgsProcessingException(self.tr("Cancelled: no calibration written."))
        doc["camera"] = camera_of(metas[0])
        doc["software"] = "%s %s" % (SOFTWARE, _version())
        try:
            write_calibration(out_path, doc)
        except (CalibrationFileError, OSError) as err:
            raise QgsProcessingException(self.tr("Cannot write the calibration: {0}")
                                         .format(err))
        feedback.pushInfo(self.tr("Calibration written to {0}: RMS residual {1:.3f} m on {2} "
                                  "reference photos").format(out_path, doc["rmse_m"],
                                                             len(metas)))
        if report_path:
            self._write_report(report_path, doc, pictures, rows, params, notes, metas)
        return {self.OUTPUT: out_path, self.REPORT: report_path or None,
                self.RMSE_M: doc["rmse_m"], self.PHOTOS_USED: len(metas)}

    def _reference_features(self, source, kind_label, field_name, index, folder, feedback):
        """The checked features of a reference layer: a CRS, a known photo, a
        geometry, 4 corners for a polygon.  ``to_utm`` holds the layer's id
        until the run's UTM zone is known."""
        if not source.sourceCrs().isValid():
            raise QgsProcessingException(self.tr(
                "The {0} layer has no CRS: set one so its coordinates can be used.").format(
                kind_label))
        field_index = source.fields().lookupField(field_name)
        if field_index < 0:
            raise QgsProcessingException(self.tr("The {0} layer has no field '{1}'.").format(
                kind_label, field_name))
        geometry_type = QgsWkbTypes.geometryType(source.wkbType())
        if geometry_type == QgsWkbTypes.GeometryType.PolygonGeometry:
            kind = "corner"
        elif geometry_type == QgsWkbTypes.GeometryType.PointGeometry:
            kind = "gcp"
        else:
            raise QgsProcessingException(self.tr("The {0} layer must hold polygons (footprints) "
                                                 "or points (control points).").format(kind_label))
        out = []
        fields = source.fields()
        for feature in source.getFeatures():
            if feedback.isCanceled():
                raise QgsProcessingException(self.tr("Cancelled."))
            name = feature.attributes()[field_index]
            label = self.tr("{0} feature {1} (photo '{2}')").format(
                kind_label.capitalize(), feature.id(), name)
            if name is None or (hasattr(name, "isNull") and name.isNull()) or not str(name):
                raise QgsProcessingException(self.tr("{0} feature {1} names no photo.").format(
                    kind_label.capitalize(), feature.id()))
            path = index.get(photo_key(str(name)))
            if path is None:
                raise QgsProcessingException(self.tr("{0}: no such photo in {1}.")
                                             .format(label, folder))
            geometry = feature.geometry()
            if geometry is None or geometry.isEmpty():
                raise QgsProcessingException(self.tr("{0} has no geometry.").format(label))
            if kind == "corner" and len(polygon_vertices(geometry)) != 4:
                raise QgsProcessingException(self.tr(
                    "{0} has {1} corners; a footprint polygon needs exactly 4 (the image "
                    "corners).").format(label, len(polygon_vertices(geometry))))
            out.append(Reference(os.path.abspath(path), geometry, feature.attributes(), fields,
                                 label, kind, id(source)))
        if not out:
            raise QgsProcessingException(self.tr("The {0} layer has no features.").format(
                kind_label))
        return out

    def _read_reference_photos(self, features, feedback):
        paths = sorted({f.path for f in features})
        metas = []
        for meta in self.read_photos(paths, feedback, 0.0, 10.0):
            metas.append(meta)
        if self.skipped:
            raise QgsProcessingException(self.tr(
                "{0} reference photo(s) cannot be read (see the log).").format(self.skipped))
        return metas

    # -- the paper's method --------------------------------------------------
    def _paper(self, metas, features, epsg, order, parameters, context, feedback):
        by_path = {m.path: i for i, m in enumerate(metas)}
        polygons = [None] * len(metas)
        for ref in features:
            i = by_path[ref.path]
            if polygons[i] is not None:
                raise QgsProcessingException(self.tr(
                    "{0}: the paper method takes one footprint per photo.").format(ref.label))
            polygons[i] = _transformed(polygon_vertices(ref.geometry), ref.to_utm)[:, :2]
        try:
            bases = [paper.primary_basis(m, epsg) for m in metas]
        except ValueError as err:
            raise QgsProcessingException(str(err))
        text = self.parameterAsString(parameters, self.PAPER_VIEW, context)
        try:
            view = paper.parse_view(text) if text and text.strip() else None
            result = paper.calibrate(bases, polygons, _PAPER_CORNERS[order], view=view)
        except ValueError as err:
            raise QgsProcessingException(self.tr("Paper calibration failed: {0}").format(err))
        feedback.pushInfo(self.tr("{0} views survive the search; using {1}").format(
            len(result.candidates), result.view))
        photos, pictures, rows = [], [], []
        for meta, cb, dev, orders, polygon in zip(metas, result.bases, result.deviations_m,
                                                  result.corner_orders, polygons):
            predicted = paper.footprint(cb)[:, :2]
            photos.append({"photo": meta.photo, "residuals_m": [float(v) for v in dev],
                           "rmse_m": float(np.sqrt(np.mean(dev ** 2))),
                           "corner_order": [int(v) for v in orders],
                           "x0": cb.x0_px, "y0": cb.y0_px,
                           "gamma_rad": float(cb.angles_rad[0]),
                           "theta_rad": float(cb.angles_rad[1]),
                           "psi_rad": float(cb.angles_rad[2]), "A": cb.A.tolist()})
            reference = polygon[orders]
            pictures.append(report.PhotoPicture(meta.photo, reference, predicted,
                                                reference_closed=True, outline=predicted,
                                                labels=["TL", "BL", "BR", "TR"]))
            rows.append([meta.photo, "footprint", report.stats_text(dev), "—", "—", "—"])
        doc = {"method": "paper", "view": mapping.view_to_doc(result.view),
               "view_text": str(result.view), "tx_rad": result.t_x_rad,
               "ty_rad": result.t_y_rad, "fov_source": result.fov_source,
               "rmse_m": result.rmse_m, "photos": photos,
               "candidates": [str(result.candidates[i]) for i in range(len(result.candidates))],
               "candidate_costs_m": [float(v) for v in result.candidate_costs_m]}
        params = [["view", str(result.view), "—", "chosen" if text else "best by formula (4)"],
                  ["t_x (rad)", result.t_x_rad, "—", result.fov_source],
                  ["t_y (rad)", result.t_y_rad, "—", result.fov_source]]
        notes = ["%d views survive steps III–IV" % len(result.candidates)]
        return doc, pictures, rows, params, notes

    # -- the rigorous method ---------------------------------------------------
    def _rigorous(self, metas, features, epsg, dem, order, feedback):
        by_path = {m.path: i for i, m in enumerate(metas)}
        observations = []
        for ref in features:
            i = by_path[ref.path]
            meta = metas[i]
            if ref.kind == "corner":
                xy = _transformed(polygon_vertices(ref.geometry), ref.to_utm)[:, :2]
                z = self._heights(xy, None, dem, meta, ref.label)
                observations.append(calibration.corner_observation(
                    i, np.column_stack([xy, z]), meta.frame_width or meta.width,
                    meta.frame_height or meta.height, order, feature=ref.label))
            else:
                observations.append(self._gcp(i, ref, dem, meta))
        try:
            result = calibration.calibrate(metas, observations, epsg, ground=dem,
                                           feedback=_Feedback(feedback, 15, 80))
        except calibration.CalibrationError as err:
            raise QgsProcessingException(self.tr("Calibration failed: {0}").format(err))
        for note in result.notes:
            feedback.pushInfo(note)
        feedback.pushInfo(self.tr("Fitted: {0}; held fixed: {1}").format(
            ", ".join(result.free) or "-", ", ".join(result.fixed) or "-"))
        doc = result.to_doc()
        pictures, rows = [], []
        for obs in result.observations:
            meta = metas[obs.photo_index]
            mapper = mapping.RigorousMapper(
                meta, dem if dem is not None else terrain.Plane(float(np.mean(obs.ground[:, 2]))),
                result.correction, epsg)
            predicted, ok, _ = mapper.pixel_to_ground(obs.col, obs.row)
            outline = mapper.footprint()[0][:, :2] if obs.kind == "corner" else None
            keep = ok
            pictures.append(report.PhotoPicture(
                meta.photo, obs.ground[keep, :2], predicted[keep, :2],
                reference_closed=obs.kind == "corner", outline=outline,
                labels=["TL", "TR", "BR", "BL"] if obs.kind == "corner" else []))
        for p in result.photos:
            px = np.asarray(p.residuals_px)
            rows.append([p.photo, p.kind, report.stats_text(p.residuals_m),
                         "rms %.2f px, max %.2f px" % (np.sqrt(np.mean(px ** 2)), px.max()),
                         report.stats_text(p.uncalibrated_m), report.stats_text(p.loo_m)])
        params = []
        for name in calibration.NAMES:
            if name in result.free:
                params.append([name, result.values[name], result.sigma[name], "fitted"])
            else:
                params.append([name, result.values[name], "—", "held fixed"])
        params.append(["mounting", str(result.correction.mounting), "—",
                       "searched (24 axis-aligned)"])
        params.append(["yaw source", result.correction.yaw_source, "—", "searched"])
        return doc, pictures, rows, params, result.notes

    def _heights(self, xy, given, dem, meta, label):
        """Ground heights of reference points: given, else the DEM, else the
        photo's metadata ground plane."""
        if given is not None:
            return given
        if dem is not None:
            z = dem.height(xy[:, 0], xy[:, 1])
            if not np.all(np.isfinite(z)):
                raise QgsProcessingException(self.tr(
                    "{0} lies (partly) outside the DEM or on no-data.").format(label))
            return z
        if meta.ground_z is None:
            raise QgsProcessingException(self.tr(
                "{0}: no height — no DEM, no z, and the photo has no relative altitude.")
                .format(label))
        return np.full(len(xy), meta.ground_z)

    def _gcp(self, i, ref, dem, meta):
        values = {}
        geometry, label, to_utm = ref.geometry, ref.label, ref.to_utm
        for name in ("col", "row", "z"):
            idx = ref.fields.lookupField(name)
            values[name] = qgis_io.number(ref.attrs[idx]) if idx >= 0 else None
        if values["col"] is None or values["row"] is None:
            raise QgsProcessingException(self.tr(
                "{0}: a control point needs numeric col and row fields.").format(label))
        point = geometry.constGet()
        if geometry.isMultipart():
            point = point.geometryN(0)
        xyz = _transformed([(point.x(), point.y(), point.z() if point.is3D() else math.nan)],
                           to_utm)
        z = values["z"]
        if z is None and point.is3D() and math.isfinite(point.z()):
            z = point.z()
        heights = self._heights(xyz[:, :2], None if z is None else np.array([z]), dem, meta,
                                label)
        return calibration.Observation(i, np.array([values["col"]]), np.array([values["row"]]),
                                       np.column_stack([xyz[:, :2], heights]), "gcp", label)

    def _write_report(self, path, doc, pictures, rows, params, notes, metas):
        summary = [["method", doc["method"]], ["camera", "%s %s, %d × %d" % (
            doc["camera"]["make"], doc["camera"]["model"], doc["camera"]["width"],
            doc["camera"]["height"])], ["reference photos", str(len(metas))],
            ["RMS residual", "%.3f m" % doc["rmse_m"]]]
        if doc["method"] == "rigorous":
            summary += [["uncalibrated RMS", "%.3f m" % doc["uncalibrated_rmse_m"]],
                        ["leave-one-photo-out RMS", "%.3f m" % doc["loo_rmse_m"]
                         if doc["loo_rmse_m"] is not None and math.isfinite(doc["loo_rmse_m"])
                         else "—"], ["RMS residual (pixels)", "%.2f px" % doc["rmse_px"]]]
        page = report.html_report(
            "DirectGeo calibration — %s method" % doc["method"], summary, params, rows,
            ("photo", "kind", "calibrated (ground)", "calibrated (image)", "uncalibrated",
             "leave-one-out"),
            report.residual_svg(pictures), notes)
        tmp = path + ".tmp"
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write(page)
        os.replace(tmp, path)


def polygon_vertices(geometry):
    """The distinct vertices of a one-part polygon's outer ring, as
    [(x, y, z)] (z NaN for 2D), without the closing repeat."""
    if geometry.isMultipart():
        parts = geometry.constGet()
        if parts.numGeometries() != 1:
            return []
        ring = parts.geometryN(0).exteriorRing()
    else:
        ring = geometry.constGet().exteriorRing()
    points = [(p.x(), p.y(), p.z() if p.is3D() else math.nan) for p in ring.vertices()]
    out = []
    for p in points:
        if not out or (p[0], p[1]) != (out[-1][0], out[-1][1]):
            out.append(p)
    if len(out) > 1 and (out[0][0], out[0][1]) == (out[-1][0], out[-1][1]):
        out.pop()
    return out


def _transformed(points, transform):
    """[(x, y, z)] through a QgsCoordinateTransform → (N, 3) array."""
    out = []
    for x, y, z in points:
        p = transform.transform(QgsPointXY(x, y))
        out.append((p.x(), p.y(), z))
    return np.array(out, dtype=float)


def _version():
    import configparser
    meta = configparser.ConfigParser()
    meta.read(os.path.join(os.path.dirname(os.path.dirname(__file__)), "metadata.txt"))
    return meta["general"].get("version", "?")
