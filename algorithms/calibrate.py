"""directgeo:calibrate — learn a camera's calibration from reference photos."""

from qgis.core import (
    QgsProcessing,
    QgsProcessingException,
    QgsProcessingOutputNumber,
    QgsProcessingParameterBoolean,
    QgsProcessingParameterEnum,
    QgsProcessingParameterFeatureSource,
    QgsProcessingParameterField,
    QgsProcessingParameterFile,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterRasterLayer,
    QgsProcessingParameterString,
)

from ..adapter import qgis_io, references
from ..core import calibration_run, paper
from ..core.codes import Method, ObservationKind
from ..core.errors import QT_TRANSLATE_NOOP, CalibrationError, PaperError
from ..core.io.calibration_file import calibration_text
from ..core.io.files import write_texts
from ..core.io.photos import index_by_key
from .base import CoreFeedback, DirectGeoAlgorithm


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

    METHOD_CODES = (Method.RIGOROUS, Method.PAPER)  # METHOD's values, in its options' order

    NAME = "calibrate"
    DISPLAY_NAME = QT_TRANSLATE_NOOP("CalibrateAlgorithm", "Calibrate camera from reference photos")
    GROUP = QT_TRANSLATE_NOOP("CalibrateAlgorithm", "Calibration")
    GROUP_ID = "calibration"
    ICON = "calibrate.svg"
    HELP = QT_TRANSLATE_NOOP(
        "CalibrateAlgorithm", "Learns what the metadata of a camera gets wrong from a few "
        "reference photos whose ground footprint (a polygon of the photo's 4 image corners) or "
        "ground control points (points with photo, col, row and optionally z) you know, and "
        "writes a calibration file for footprints, pixels to ground and the other algorithms. The "
        "rigorous method (default) fits boresight, focal scale, principal point, lens k1 and a "
        "camera position offset by robust least squares, after trying the 24 axis-aligned camera "
        "mountings and both yaw sources, and, when the references show them clearly, a level tilt "
        "of all cameras, the part of the aircraft's lean the gimbal follows and the delay between "
        "the position fix and the exposure; parameters the references cannot determine stay fixed "
        "and are reported, and a reference photo far out from the others is left out of the fit, "
        "with a warning. The paper method reproduces Richter & Chuklin (2024): a search over "
        "angle 'views' and the calibrated basis of formulas (5)–(9). The optional HTML report has "
        "every parameter with its uncertainty, the residuals per photo in metres and pixels, "
        "leave-one-out errors and a picture of them.")

    def initAlgorithm(self, config=None):
        self.add(QgsProcessingParameterFile(
            self.PHOTOS, self.tr("Photos folder"),
            behavior=QgsProcessingParameterFile.Behavior.Folder),
            self.tr("The folder holding the reference photos (more photos may be there)."))
        self.add(QgsProcessingParameterFeatureSource(
            self.REFERENCE, self.tr("Reference footprints or control points"),
            [QgsProcessing.SourceType.TypeVectorPolygon,
             QgsProcessing.SourceType.TypeVectorPoint]),
            self.tr("Polygons: one per reference photo, its 4 vertices the ground positions of "
                    "the photo's corners. Points: ground control points with fields col, row (the "
                    "pixel in the photo) and optionally z. Any CRS; the photo named in "
                    "PHOTO_FIELD."))
        self.add(QgsProcessingParameterField(
            self.PHOTO_FIELD, self.tr("Photo name field"), defaultValue="photo",
            parentLayerParameterName=self.REFERENCE, optional=True),
            self.tr("Field with the photo's file name (case-insensitive, with or without "
                    "extension), in the reference layer and the control points."))
        self.add(QgsProcessingParameterFeatureSource(
            self.CONTROL_POINTS, self.tr("More ground control points"),
            [QgsProcessing.SourceType.TypeVectorPoint], optional=True),
            self.tr("Rigorous method: ground control points (photo, col, row, optional z) used "
                    "together with the reference footprints."), advanced=True)
        self.add(QgsProcessingParameterEnum(
            self.CORNER_ORDER, self.tr("Corner order of the polygons"),
            options=[self.tr("Automatic (any start vertex, winding)"),
                     self.tr("TL, BL, BR, TR (the paper's)"), self.tr("TL, TR, BR, BL")],
            defaultValue=0),
            self.tr("How a polygon's vertices map to the image corners: found automatically per "
                    "polygon (the order that fits, any start vertex, either winding; the order "
                    "its corner_order field records, as the photo dock draws them), or given as "
                    "image corners: top-left TL, bottom-left BL, bottom-right BR, top-right TR."))
        self.add(QgsProcessingParameterEnum(
            self.METHOD, self.tr("Method"), options=[
                self.tr("Rigorous (pinhole + lens, least squares)"),
                self.tr("Paper (Richter & Chuklin 2024)")], defaultValue=0),
            self.tr("Rigorous (a real camera model; the default) or the paper's method."))
        self.add(QgsProcessingParameterRasterLayer(self.DEM, self.tr("DEM"), optional=True),
                 self.tr("Ground heights of the reference points (any CRS). Without it: a point's "
                         "z field or Z, else the photo's metadata ground plane."))
        self.add(QgsProcessingParameterFileDestination(
            self.OUTPUT, self.tr("Calibration file"), fileFilter="JSON (*.json)"),
            self.tr("Where to write the calibration (JSON, written atomically)."))
        self.add(QgsProcessingParameterFileDestination(
            self.REPORT, self.tr("Report"), fileFilter="HTML (*.html)", optional=True,
            createByDefault=False),
            self.tr("Optional HTML report: parameters ± σ, residuals, leave-one-out, picture."))
        self.add(QgsProcessingParameterString(
            self.PAPER_VIEW, self.tr("Paper method: force a view"), optional=True),
            self.tr("Paper method only: use this view instead of the best by formula (4), "
                    "written as d=(-π/2, -3π/2, -3π/2) s=(-1, -1, -1) c=(1, 0, 2) (the paper's "
                    "Table 6 view 4). It must survive the view search on the references."),
            advanced=True)
        self.add(QgsProcessingParameterBoolean(
            self.RECURSIVE, self.tr("Include sub-folders"), defaultValue=False),
            self.tr("Also look for the reference photos in sub-folders."), advanced=True)
        self.add_photo_pattern()
        self.addOutput(QgsProcessingOutputNumber(self.RMSE_M, self.tr("RMS residual (m)")))
        self.addOutput(QgsProcessingOutputNumber(self.PHOTOS_USED,
                                                 self.tr("Reference photos used")))

    def process(self, parameters, context, feedback):
        method = self.parameterAsEnum(parameters, self.METHOD, context)
        order = self.parameterAsEnum(parameters, self.CORNER_ORDER, context)
        out_path = self.parameterAsFileOutput(parameters, self.OUTPUT, context)
        report_path = self.parameterAsFileOutput(parameters, self.REPORT, context) \
            if parameters.get(self.REPORT) else ""
        folder = self.parameterAsFile(parameters, self.PHOTOS, context)
        source = self.parameterAsSource(parameters, self.REFERENCE, context)
        if source is None:
            raise QgsProcessingException(self.invalidSourceError(parameters, self.REFERENCE))
        field_name = self.parameterAsString(parameters, self.PHOTO_FIELD, context) or "photo"
        extra = self.parameterAsSource(parameters, self.CONTROL_POINTS, context) \
            if parameters.get(self.CONTROL_POINTS) else None
        paper_method = method == self.METHOD_CODES.index(Method.PAPER)
        if paper_method and (references.kind_of(source) != ObservationKind.CORNER
                             or extra is not None):
            raise QgsProcessingException(self.tr(
                "The paper method calibrates from footprint polygons, not control points."))
        index, duplicates = index_by_key(self.photo_paths(parameters, self.PHOTOS, context,
                                                          feedback))
        for dropped, kept in duplicates:
            feedback.pushWarning(self.tr("{0} has the same name as {1}; using the latter").format(
                dropped, kept))
        features = references.read_layers(((source, self.tr("reference")), (
            extra, self.tr("control point"))), field_name, index, folder, feedback)
        if features is None:
            raise QgsProcessingException(self.tr("Cancelled."))
        metas = list(self.read_photos(sorted({f.path for f in features}), feedback, 0.0, 10.0))
        if self.skipped:
            raise QgsProcessingException(self.tr(
                "{0} reference photo(s) cannot be read (see the log).").format(self.skipped))
        epsg = qgis_io.run_epsg(metas)
        to_utm = {id(layer): qgis_io.transform(layer.sourceCrs(), qgis_io.utm_crs(epsg), context)
                  for layer in (source, extra) if layer is not None}
        features = [f._replace(to_utm=to_utm[f.to_utm]) for f in features]
        features, order, notes = references.apply_recorded_orders(metas, features, order, epsg)
        for note in notes:
            feedback.pushWarning(note)
        dem_layer = self.parameterAsRasterLayer(parameters, self.DEM, context)
        dem = qgis_io.read_dem(dem_layer, epsg, feedback) if dem_layer is not None else None
        feedback.setProgress(15)
        if paper_method:
            text = self.parameterAsString(parameters, self.PAPER_VIEW, context)
            view = paper.parse_view(text) if text and text.strip() else None
            try:
                run = calibration_run.paper_run(
                    metas, references.paper_polygons(metas, features), epsg, order, view)
            except PaperError as err:
                raise PaperError(QT_TRANSLATE_NOOP("core", "Paper calibration failed: {0}"),
                                 err) from None
        else:
            observations = references.observations(metas, features, dem, order)
            try:
                run = calibration_run.rigorous_run(metas, observations, epsg, dem,
                                                   CoreFeedback(feedback, 15, 80))
            except CalibrationError as err:
                raise CalibrationError(QT_TRANSLATE_NOOP("core", "Calibration failed: {0}"),
                                       err) from None
        if feedback.isCanceled():
            raise QgsProcessingException(self.tr("Cancelled: no calibration written."))
        for push, lines in ((feedback.pushInfo, run.log), (feedback.pushWarning, run.warnings)):
            for line in lines:
                push(line)
        run.doc = calibration_run.finish_doc(run.doc, metas[0], "DirectGeo %s"
                                             % qgis_io.plugin_version())
        page = calibration_run.report_page(run, run.photos_used) if report_path else None
        write_texts([(out_path, calibration_text(out_path, run.doc))] + (
            [(report_path, page)] if report_path else []))
        feedback.pushInfo(self.tr("Calibration written to {0}: RMS residual {1:.3f} m on {2} "
                                  "reference photos{3}").format(
            out_path, run.doc["rmse_m"], run.photos_used,
            self.tr("; report: {0}").format(report_path) if report_path else ""))
        return {self.OUTPUT: out_path, self.REPORT: report_path or None,
                self.RMSE_M: run.doc["rmse_m"], self.PHOTOS_USED: run.photos_used}

