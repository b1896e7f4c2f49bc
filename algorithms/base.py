"""What every DirectGeo algorithm shares: naming, help, icons, the one
boundary between core's errors and the user, reading a folder of photos and
mapping them one by one with progress, cancel and one line per bad photo,
and output sinks that a cancelled run removes again."""

import fnmatch
import os
from collections import OrderedDict
from dataclasses import dataclass, replace
from typing import Optional

from osgeo import ogr
from qgis.core import (
    QgsCoordinateReferenceSystem,
    QgsFeatureSink,
    QgsProcessingAlgorithm,
    QgsProcessingException,
    QgsProcessingParameterBoolean,
    QgsProcessingParameterCrs,
    QgsProcessingParameterDefinition,
    QgsProcessingParameterEnum,
    QgsProcessingParameterFeatureSink,
    QgsProcessingParameterFeatureSource,
    QgsProcessingParameterFile,
    QgsProcessingParameterFileDestination,
    QgsProcessingParameterNumber,
    QgsProcessingParameterRasterLayer,
    QgsProcessingParameterString,
    QgsProcessingParameterVectorLayer,
    QgsVectorFileWriter,
)
from qgis.PyQt import sip
from qgis.PyQt.QtCore import QCoreApplication
from qgis.PyQt.QtGui import QIcon

from ..adapter import destinations, qgis_io
from ..adapter.messages import internal_error, processing_error, user_message
from ..core import mapping
from ..core.codes import Ground, Method
from ..core.errors import QT_TRANSLATE_NOOP, DirectGeoError, GroundError, PhotoError
from ..core.io import photos
from ..core.io.metadata import read_photo

ICON_DIR = os.path.join(os.path.dirname(os.path.dirname(__file__)), "icons")


def icon_path(name: str) -> str:
    return os.path.join(ICON_DIR, name)


def icon(name: str) -> QIcon:
    return QIcon(icon_path(name))


def matches_pattern(path: str, pattern: str) -> bool:
    """Whether a photo's file name matches PHOTO_PATTERN: a glob (``*``,
    ``?``, ``[…]``), case-insensitive, or a plain name, which also matches
    with or without the JPEG extension (``photo_key``)."""
    name = os.path.basename(path)
    if fnmatch.fnmatchcase(name.lower(), pattern.lower()):
        return True
    return not any(c in pattern for c in "*?[") and photos.photo_key(name) == \
        photos.photo_key(pattern)


class CoreFeedback:
    """The progress/cancel interface core's long computations take
    (``progress(fraction, text)``, ``canceled()``) over a QGIS feedback,
    mapped into ``start`` … ``start + span`` per cent."""

    def __init__(self, feedback, start: float, span: float):
        self.feedback, self.start, self.span = feedback, start, span

    def progress(self, fraction, text):
        self.feedback.setProgress(self.start + self.span * fraction)

    def canceled(self):
        return self.feedback.isCanceled()


class DirectGeoAlgorithm(QgsProcessingAlgorithm):
    """Base of the algorithms: subclasses set NAME, DISPLAY_NAME, GROUP,
    GROUP_ID, ICON and HELP, and add parameters with ``add``."""

    RECURSIVE_PARAMETER = "RECURSIVE"  # whether a photo folder's sub-folders are read too
    PHOTO_PATTERN = "PHOTO_PATTERN"  # which photos of the folder are used (a name or glob)

    NAME = ""
    DISPLAY_NAME = ""
    GROUP = ""
    GROUP_ID = ""
    ICON = "directgeo.svg"
    HELP = ""

    def __init__(self):
        super().__init__()
        self._parameter_help = []
        self._sinks = []  # (sink, destination id) open in this run

    def tr(self, text):
        """``text`` in the user's language.  pylupdate5 files a string under
        the class it is written in (``self.tr("…")`` in a class body, or
        ``QT_TRANSLATE_NOOP("<that class>", "…")`` for a class constant), so
        each class of the algorithm's ancestry is a context to look in."""
        for cls in type(self).__mro__:
            if not issubclass(cls, DirectGeoAlgorithm):
                break
            translated = QCoreApplication.translate(cls.__name__, text)
            if translated != text:
                return translated
        return text

    def createInstance(self):
        return type(self)()

    def processAlgorithm(self, parameters, context, feedback):
        """The boundary: ``process`` runs the algorithm; a ``DirectGeoError``
        ends the run with its one line, anything else with "internal error:
        please report" (its traceback in QGIS's message log)."""
        try:
            destinations.refuse_overwriting(self.input_places(parameters, context),
                                            self.output_places(parameters, context))
            results = self.process(parameters, context, feedback)
            self._close_sinks()
            return results
        except QgsProcessingException:
            self._discard_open_sinks()
            raise
        except DirectGeoError as err:
            self._discard_open_sinks()
            raise processing_error(err) from None
        except Exception:  # a bug: the user gets one line, the log the traceback
            self._discard_open_sinks()
            raise QgsProcessingException("{0}: {1}".format(
                self.displayName(), internal_error(self.displayName()))) from None

    def hasHtmlOutputs(self):
        """False: QGIS's dialog would say "HTML output has been generated… Open the results
        dialog" after every run, also a failed one or one that wrote no report (calibrate's
        REPORT is optional); a written report is named in the log and listed in Results."""
        return False

    def process(self, parameters, context, feedback) -> dict:
        """The algorithm's work (subclasses): raises DirectGeoError for what
        the user must fix."""
        raise NotImplementedError  # programming error: every algorithm has one

    def input_places(self, parameters, context):
        """Every file the run reads, by parameter: layers, rasters, files and
        the photos of a photo folder."""
        places = []
        for definition in self.parameterDefinitions():
            name = definition.name()
            if definition.isDestination() or parameters.get(name) in (None, ""):
                continue
            if isinstance(definition, (QgsProcessingParameterFeatureSource,
                                       QgsProcessingParameterVectorLayer)):
                places.append(destinations.layer_place(
                    name, self.parameterAsVectorLayer(parameters, name, context)))
            elif isinstance(definition, QgsProcessingParameterRasterLayer):
                places.append(destinations.layer_place(
                    name, self.parameterAsRasterLayer(parameters, name, context)))
            elif isinstance(definition, QgsProcessingParameterFile):
                path = self.parameterAsFile(parameters, name, context)
                if os.path.isdir(path):
                    recursive = self.RECURSIVE_PARAMETER in parameters and self.parameterAsBoolean(
                        parameters, self.RECURSIVE_PARAMETER, context)
                    places += [destinations.Place(name, p, None)
                               for p in photos.list_photos(path, recursive)]
                elif os.path.exists(path):
                    places.append(destinations.Place(name, path, None))
        return [p for p in places if p is not None]

    def output_places(self, parameters, context):
        """Every file the run writes by its output parameters (the files of
        a folder output are the algorithm's to add)."""
        places = []
        for definition in self.destinationParameterDefinitions():
            name = definition.name()
            if parameters.get(name) in (None, ""):
                continue
            if isinstance(definition, QgsProcessingParameterFeatureSink):
                destination = self.parameterAsOutputLayer(parameters, name, context)
            elif isinstance(definition, QgsProcessingParameterFileDestination):
                destination = self.parameterAsFileOutput(parameters, name, context)
            else:
                continue
            places.append(destinations.destination_place(name, destination))
        return [p for p in places if p is not None]

    def name(self):
        return self.NAME

    def displayName(self):
        return self.tr(self.DISPLAY_NAME)

    def group(self):
        return self.tr(self.GROUP)

    def groupId(self):
        return self.GROUP_ID

    def icon(self):
        return icon(self.ICON)

    def svgIconPath(self):
        return icon_path(self.ICON)

    def shortHelpString(self):
        """The algorithm's help followed by every parameter's."""
        lines = [self.tr(self.HELP), "", "<b>%s</b>" % self.tr("Parameters")]
        for name, description, text in self._parameter_help:
            lines.append("<b>%s</b> (<code>%s</code>): %s" % (description, name, text))
        return "<br>".join(lines)

    def add(self, parameter, help_text: str, advanced: bool = False):
        """Add a parameter with its help (shown in the dialog and the help),
        both already translated: ``self.add(…, self.tr("…"))``."""
        parameter.setHelp(help_text)
        if advanced:
            parameter.setFlags(parameter.flags()
                               | QgsProcessingParameterDefinition.Flag.FlagAdvanced)
        self._parameter_help.append((parameter.name(), parameter.description(), help_text))
        self.addParameter(parameter)
        return parameter

    # -- photos --------------------------------------------------------------
    def add_photo_pattern(self):
        """The advanced PHOTO_PATTERN parameter: one photo or a subset of the
        photo folder (``list_photos`` applies it)."""
        self.add(QgsProcessingParameterString(
            self.PHOTO_PATTERN, self.tr("Photo name or pattern"), optional=True),
            self.tr("Use only the photos whose file name matches: one name (with or without "
                    "extension, e.g. DJI_0012) or a pattern with * and ? (e.g. *_0012* or "
                    "DJI_00[1-3]*.JPG), case-insensitive. Empty: every photo of the folder."),
            advanced=True)

    def photo_paths(self, parameters, name, context, feedback):
        """The photos of the folder parameter ``name``, with RECURSIVE and
        PHOTO_PATTERN (``list_photos``)."""
        recursive = self.parameterAsBoolean(parameters, self.RECURSIVE_PARAMETER, context)
        pattern = self.parameterAsString(parameters, self.PHOTO_PATTERN, context).strip() \
            if parameters.get(self.PHOTO_PATTERN) not in (None, "") else ""
        return self.list_photos(self.parameterAsFile(parameters, name, context), recursive,
                                feedback, pattern)

    def list_photos(self, path: str, recursive: bool = False, feedback=None, pattern: str = ""):
        """The photo paths of a folder (or one photo) whose file names match
        ``pattern`` (``matches_pattern``; empty: all), refused clearly when
        there are none; a sub-folder the walk leaves out gets one line."""
        if not path:
            raise QgsProcessingException(self.tr("No photo folder given."))
        skipped = []
        paths = photos.list_photos(path, recursive, skipped)
        for folder, reason in skipped:
            if feedback is not None:
                feedback.reportError(self.tr("Skipped {0}: {1}").format(
                    folder, user_message(reason)), False)
        if not paths:
            raise QgsProcessingException(
                self.tr("No JPEG photos (.jpg, .jpeg) in {0}{1}.").format(
                    path, "" if recursive else self.tr(" (sub-folders not searched)")))
        if pattern:
            paths = [p for p in paths if matches_pattern(p, pattern)]
            if not paths:
                raise QgsProcessingException(
                    self.tr("No photo named like '{0}' (PHOTO_PATTERN) in {1}{2}.").format(
                        pattern, path, "" if recursive else self.tr(" (sub-folders not searched)")))
            if feedback is not None:
                feedback.pushInfo(self.tr("{0} photos match '{1}'").format(len(paths), pattern))
        return paths

    def read_photos(self, paths, feedback, progress_start=0.0, progress_span=100.0):
        """Yield the metadata of each readable photo, in order.

        A photo that cannot be read is reported in one line naming the file
        (relative to the photos' common folder) and the reason, counted in
        ``self.skipped`` and its ``photo_key`` kept in ``self.unreadable``.
        Cancel raises ``QgsProcessingException``: a caller never goes on with
        a partial list.
        """
        self.skipped = 0
        self.unreadable = set()
        n = max(len(paths), 1)
        step = max(n // 200, 1)  # about 200 progress updates whatever the count
        root = photos.common_folder(paths)
        for i, path in enumerate(paths):
            if feedback.isCanceled():
                raise QgsProcessingException(self.tr("Cancelled."))
            if i % step == 0:
                feedback.setProgress(progress_start + progress_span * i / n)
            try:
                yield read_photo(path)
            except PhotoError as err:
                self.skipped += 1
                self.unreadable.add(photos.photo_key(path))
                feedback.reportError(self.tr("Skipped {0}: {1}").format(
                    os.path.relpath(path, root) if root else err.path, user_message(err.why)),
                    False)
        feedback.setProgress(progress_start + progress_span)

    # -- outputs -------------------------------------------------------------
    def output_sink(self, parameters, name, context, fields, wkb_type, crs, new_ids=False):
        """``parameterAsSink``, refused clearly when the sink cannot be
        created; (sink, destination id).  ``new_ids``: the sink numbers the
        features itself (a GeoPackage's ``fid``), for outputs with several
        features per input feature, whose input ``fid`` would repeat."""
        if new_ids:
            sink, dest_id = self.parameterAsSink(
                parameters, name, context, fields, wkb_type, crs,
                QgsFeatureSink.SinkFlags(QgsFeatureSink.SinkFlag.RegeneratePrimaryKey))
        else:
            sink, dest_id = self.parameterAsSink(parameters, name, context, fields, wkb_type,
                                                 crs)
        if sink is None:
            raise QgsProcessingException(self.invalidSinkError(parameters, name))
        self._sinks.append((sink, dest_id))
        return sink, dest_id

    def _close_sinks(self):
        """Close the run's outputs now: a file writer left open (the
        algorithm instance lives on in QGIS's dialog) keeps a GeoPackage
        from opening when QGIS loads the result."""
        for sink, _ in self._sinks:
            sip.delete(sink)
        self._sinks = []

    def _discard_open_sinks(self):
        """A failed run leaves no half-made output."""
        for sink, dest_id in list(self._sinks):
            self.discard_output(sink, dest_id)

    def discard_output(self, sink, dest_id):
        """Close ``sink`` and remove what it wrote.

        A file output given by path (QGIS replaces such a file whole) is
        deleted with its side files; a layer added to a file
        (``…|layername=``, e.g. a new table in an existing GeoPackage) is
        dropped from it, and the file deleted only when no layer is left.
        Memory layers and database tables are left to QGIS, which drops a
        failed run's."""
        self._sinks = [(s, d) for s, d in self._sinks if s is not sink]
        sip.delete(sink)  # closes the file writer (Windows cannot remove an open file)
        path, _, layer = dest_id.partition("|layername=")
        if not os.path.isfile(path):
            return
        if layer:
            dataset = ogr.Open(path, 1)
            if dataset is not None:
                names = [dataset.GetLayer(i).GetName() for i in range(dataset.GetLayerCount())]
                if layer in names:
                    dataset.DeleteLayer(names.index(layer))
                    names.remove(layer)
                dataset = None  # closes the file
                if names:
                    return
        if path.lower().endswith(".shp"):
            QgsVectorFileWriter.deleteShapeFile(path)
            return
        for file_name in (path, path + "-journal", path + "-wal", path + "-shm"):  # SQLite's
            if os.path.exists(file_name):
                os.remove(file_name)

    def cancelled(self, sink, dest_id) -> QgsProcessingException:
        """Discard the output of a cancelled run and return the exception to
        raise: ``raise self.cancelled(sink, dest_id)``."""
        self.discard_output(sink, dest_id)
        return QgsProcessingException(self.tr("Cancelled; the partial output was removed."))


@dataclass
class MappingSetup:
    """What the mapping algorithms share for one run."""

    metas: list
    doc: Optional[dict]
    epsg: int
    ground: mapping.GroundSpec
    takeoff_z: Optional[float]
    yaw_source: Optional[str]
    target_crs: QgsCoordinateReferenceSystem

    @property
    def method(self) -> str:
        return self.doc["method"] if self.doc else Method.RIGOROUS.value

    def mapper(self, meta) -> mapping.Mapper:
        """The photo's mapper; ModelError names what its metadata lacks."""
        return mapping.mapper_for(meta, self.doc, self.ground, self.epsg, self.takeoff_z,
                                  self.yaw_source)


class MappingAlgorithm(DirectGeoAlgorithm):
    """Base of the algorithms that map photos to the ground: the shared
    parameters PHOTOS, CALIBRATION, DEM, TARGET_CRS and the advanced ones."""

    PHOTOS = "PHOTOS"
    RECURSIVE = "RECURSIVE"
    MAX_RANGE = "MAX_RANGE"
    CALIBRATION = "CALIBRATION"
    DEM = "DEM"
    TARGET_CRS = "TARGET_CRS"
    ALTITUDE = "ALTITUDE"
    TAKEOFF_Z = "TAKEOFF_Z"
    FLYING_HEIGHT = "FLYING_HEIGHT"
    YAW_SOURCE = "YAW_SOURCE"
    PIXEL_SIGMA = "PIXEL_SIGMA"
    DEM_SIGMA = "DEM_SIGMA"

    ALTITUDE_OPTIONS = (
        QT_TRANSLATE_NOOP("MappingAlgorithm", "Absolute altitude (as recorded)"),
        QT_TRANSLATE_NOOP("MappingAlgorithm", "Take-off height + relative altitude"))
    YAW_OPTIONS = (QT_TRANSLATE_NOOP("MappingAlgorithm", "The calibration's (else gimbal yaw)"),
                   QT_TRANSLATE_NOOP("MappingAlgorithm", "Gimbal yaw"),
                   QT_TRANSLATE_NOOP("MappingAlgorithm", "Flight (aircraft) yaw"))

    def add_photo_parameters(self, calibration=True, dem=True, target_crs=True):
        self.add(QgsProcessingParameterFile(
            self.PHOTOS, self.tr("Photos folder"),
            behavior=QgsProcessingParameterFile.Behavior.Folder),
            self.tr("The folder of JPEG photos (a script may also give one photo's path). "
                    "PHOTO_PATTERN picks one photo or a subset."))
        if calibration:
            self.add(QgsProcessingParameterFile(
                self.CALIBRATION, self.tr("Calibration file"), extension="json",
                optional=True),
                self.tr("A calibration file from 'Calibrate camera from reference photos'. "
                        "Without it the rigorous model uses the metadata as it is."))
        if dem:
            self.add(QgsProcessingParameterRasterLayer(
                self.DEM, self.tr("DEM"), optional=True),
                self.tr("A terrain or surface model (any CRS; heights in the vertical reference "
                        "of the photos' altitudes). Without it the ground is the horizontal plane "
                        "at the take-off height of each photo (absolute − relative altitude)."))
        if target_crs:
            self.add(QgsProcessingParameterCrs(
                self.TARGET_CRS, self.tr("Output CRS"), optional=True),
                self.tr("CRS of the output layer. Default: the WGS 84 / UTM zone of the first "
                        "photo."))
        self.add(QgsProcessingParameterBoolean(
            self.RECURSIVE, self.tr("Include sub-folders"), defaultValue=False),
            self.tr("Also use the photos of every sub-folder."), advanced=True)
        self.add_photo_pattern()
        self.add(QgsProcessingParameterEnum(
            self.ALTITUDE, self.tr("Camera height"), options=[self.tr(o) for o in
                                                               self.ALTITUDE_OPTIONS],
            defaultValue=0),
            self.tr("Absolute altitude as the drone wrote it (AbsoluteAltitude, else the GPS "
                    "altitude), or the take-off ground height (TAKEOFF_Z; else the DEM under the "
                    "photo with the lowest relative altitude) plus the relative altitude, for a "
                    "DEM in another vertical reference."),
            advanced=True)
        self.add(QgsProcessingParameterNumber(
            self.TAKEOFF_Z, self.tr("Take-off ground height (m)"),
            type=QgsProcessingParameterNumber.Type.Double, optional=True),
            self.tr("Ground height at the take-off point, for the take-off + relative mode."),
            advanced=True)
        self.add(QgsProcessingParameterNumber(
            self.FLYING_HEIGHT, self.tr("Default flying height (m)"),
            type=QgsProcessingParameterNumber.Type.Double, minValue=0.0, optional=True),
            self.tr("The camera's height above the take-off ground, for photos "
                    "whose metadata has no relative altitude (older DJI cameras): "
                    "used as their relative altitude, with the take-off + relative "
                    "mode (ALTITUDE, TAKEOFF_Z or a DEM)."), advanced=True)
        self.add(QgsProcessingParameterEnum(
            self.YAW_SOURCE, self.tr("Yaw angle"), options=[self.tr(o) for o in
                                                             self.YAW_OPTIONS],
            defaultValue=0),
            self.tr("Which yaw the rigorous model uses: the calibration's choice "
                    "(the gimbal's without a calibration), the gimbal's "
                    "(GimbalYawDegree) or the aircraft's (FlightYawDegree)."), advanced=True)

    def add_error_parameters(self, pixel: bool = True):
        """The advanced PIXEL_SIGMA and DEM_SIGMA of the error bars
        (README "Error bars"; ``mapping.ErrorSettings``)."""
        if pixel:
            self.add(QgsProcessingParameterNumber(
                self.PIXEL_SIGMA, self.tr("Pixel σ for error bars (px)"),
                type=QgsProcessingParameterNumber.Type.Double, minValue=0.0,
                defaultValue=mapping.ErrorSettings().pixel_sigma_px),
                self.tr("How far a given pixel may be from the one meant (1 σ, "
                        "pixels); default 0.5 px, a point picked by eye on a sharp "
                        "photo."), advanced=True)
        self.add(QgsProcessingParameterNumber(
            self.DEM_SIGMA, self.tr("DEM height σ for error bars (m)"),
            type=QgsProcessingParameterNumber.Type.Double, minValue=0.0,
            defaultValue=mapping.ErrorSettings().dem_sigma_m),
            self.tr("The DEM's height error (1 σ, metres) in the error bars; "
                    "default 1 m. Use your DEM's stated accuracy (σ ≈ LE90 / "
                    "1.645): a drone survey's DSM 0.05–0.2 m, Copernicus GLO-30 "
                    "about 2.4 m, SRTM about 5–10 m."), advanced=True)

    def error_settings(self, parameters, context) -> mapping.ErrorSettings:
        """The run's PIXEL_SIGMA and DEM_SIGMA (the defaults where absent)."""
        default = mapping.ErrorSettings()
        pixel = self.parameterAsDouble(parameters, self.PIXEL_SIGMA, context) \
            if parameters.get(self.PIXEL_SIGMA) not in (None, "") else default.pixel_sigma_px
        dem = self.parameterAsDouble(parameters, self.DEM_SIGMA, context) \
            if parameters.get(self.DEM_SIGMA) not in (None, "") else default.dem_sigma_m
        return mapping.ErrorSettings(pixel_sigma_px=pixel, dem_sigma_m=dem)

    def add_max_range(self, default_m: float, help_text: str):
        """The advanced MAX_RANGE parameter (metres)."""
        self.add(QgsProcessingParameterNumber(
            self.MAX_RANGE, self.tr("Maximum range (m)"),
            type=QgsProcessingParameterNumber.Type.Double, minValue=1.0,
            defaultValue=default_m), help_text, advanced=True)

    def mapping_setup(self, parameters, context, feedback, known=None, value=None,
                      dem_required=False) -> MappingSetup:
        """Read the photos, the calibration and the DEM of a run."""
        paths = self.photo_paths(parameters, self.PHOTOS, context, feedback)
        metas = list(self.read_photos(paths, feedback, 0.0, 10.0))
        if feedback.isCanceled():
            raise QgsProcessingException(self.tr("Cancelled."))
        if not metas:
            raise QgsProcessingException(self.tr("None of the photos could be read."))
        if parameters.get(self.FLYING_HEIGHT) not in (None, ""):
            height = self.parameterAsDouble(parameters, self.FLYING_HEIGHT, context)
            lacking = [m for m in metas if m.rel_alt is None]
            metas = [replace(m, rel_alt=height) if m.rel_alt is None else m for m in metas]
            if lacking:
                feedback.pushInfo(self.tr("{0} photos without a relative altitude fly {1:.2f} m "
                                          "above the take-off ground (FLYING_HEIGHT)").format(
                    len(lacking), height))
        cal_path = self.parameterAsFile(parameters, self.CALIBRATION, context) \
            if self.CALIBRATION in parameters else ""
        doc = qgis_io.load_calibration(cal_path, metas, feedback)
        epsg = qgis_io.run_epsg(metas)
        dem_layer = self.parameterAsRasterLayer(parameters, self.DEM, context) \
            if parameters.get(self.DEM) else None
        if known is None:
            known = Ground.DEM if dem_layer is not None else Ground.PLANE
        if known == Ground.DEM and dem_layer is None:
            raise GroundError(QT_TRANSLATE_NOOP("core", "The DEM ground needs a DEM layer."))
        if dem_required and dem_layer is None:
            raise GroundError(QT_TRANSLATE_NOOP("core", "A DEM layer is required."))
        dem = qgis_io.read_dem(dem_layer, epsg, feedback) if dem_layer is not None else None
        ground = mapping.GroundSpec(known=known, value=value, dem=dem)
        takeoff_z = None
        if self.parameterAsEnum(parameters, self.ALTITUDE, context) == 1:
            takeoff_z = self.parameterAsDouble(parameters, self.TAKEOFF_Z, context) \
                if parameters.get(self.TAKEOFF_Z) not in (None, "") else None
            if takeoff_z is None:
                takeoff_z = mapping.estimate_takeoff_z(metas, dem, epsg)
            if takeoff_z is None:
                raise GroundError(QT_TRANSLATE_NOOP(
                    "core", "The take-off height is unknown: give TAKEOFF_Z or a DEM."))
            feedback.pushInfo(self.tr("Camera heights: take-off ground {0:.2f} m + relative "
                                      "altitude").format(takeoff_z))
        yaw = {1: "gimbal", 2: "flight"}.get(self.parameterAsEnum(parameters, self.YAW_SOURCE,
                                                                   context))
        crs = self.parameterAsCrs(parameters, self.TARGET_CRS, context) \
            if parameters.get(self.TARGET_CRS) else None
        if crs is None or not crs.isValid():
            crs = qgis_io.utm_crs(epsg)
        method = doc["method"] if doc else "rigorous (uncalibrated)"
        feedback.pushInfo(self.tr("{0} photos, method {1}, working in EPSG:{2}").format(
            len(metas), method, epsg))
        return MappingSetup(metas=metas, doc=doc, epsg=epsg, ground=ground,
                            takeoff_z=takeoff_z, yaw_source=yaw, target_crs=crs)


    def photo_skipped(self, meta, reason: str) -> str:
        """The one line of a photo skipped: "Skipped <photo>: <reason>"."""
        return self.tr("Skipped {0}: {1}").format(meta.photo, reason)

    def map_photos(self, setup: MappingSetup, feedback, work, metas=None, start=10.0,
                   span=90.0, on_cancel=None, skip_text=None) -> int:
        """The per-photo loop: ``work(meta, mapper)`` for each photo of
        ``metas`` (default: the run's), with progress from ``start`` over
        ``span`` per cent and cancel (``on_cancel()`` returns the exception to
        raise, default "Cancelled.").  A photo whose mapper or work raises a
        ``DirectGeoError`` is skipped with one line, ``skip_text(meta, reason)``
        (default "Skipped <photo>: <reason>"); an unexpected exception ends
        that photo with "internal error: please report" (traceback in the
        message log).  Returns how many photos were skipped."""
        metas = setup.metas if metas is None else metas
        skip_text = skip_text or self.photo_skipped
        skipped = 0
        n = max(len(metas), 1)

        def one(meta):
            work(meta, setup.mapper(meta))

        for k, meta in enumerate(metas):
            if feedback.isCanceled():
                raise on_cancel() if on_cancel else QgsProcessingException(self.tr("Cancelled."))
            feedback.setProgress(start + span * k / n)
            _, reason = guarded(meta, one, meta)
            if reason is not None:
                skipped += 1
                feedback.reportError(skip_text(meta, reason), False)
        return skipped

    def map_photos_batched(self, setup: MappingSetup, feedback, prepare, work,
                           chunk_size: int, start=10.0, span=90.0, on_cancel=None) -> int:
        """``map_photos`` for work that is cheaper for many photos at once:
        per chunk of ``chunk_size`` photos, their mappers, then
        ``prepare(mappers)`` once (one item per mapper), then ``work(meta,
        mapper, item)`` photo by photo.  Skips, cancel (asked once per
        photo, as there) and "Skipped <photo>: <reason>" lines (in the
        photos' order, whichever step refused the photo) are
        ``map_photos``'s; progress about 200 times in a run.  Returns how
        many photos were skipped."""
        metas = setup.metas
        n = max(len(metas), 1)
        step = max(n // 200, 1)
        skipped = 0
        for first in range(0, len(metas), chunk_size):
            chunk = metas[first:first + chunk_size]
            mappers, reasons = zip(*[guarded(meta, setup.mapper, meta) for meta in chunk])
            items = iter(prepare([m for m in mappers if m is not None]))
            for k, (meta, mapper, reason) in enumerate(zip(chunk, mappers, reasons), first):
                if feedback.isCanceled():
                    raise on_cancel() if on_cancel else QgsProcessingException(
                        self.tr("Cancelled."))
                if k % step == 0:
                    feedback.setProgress(start + span * k / n)
                if mapper is not None:
                    item = next(items)
                    _, reason = guarded(meta, work, meta, mapper, item)
                if reason is not None:
                    skipped += 1
                    feedback.reportError(self.photo_skipped(meta, reason), False)
        return skipped


class PhotoMappers:
    """The mappers of a run's photos for algorithms that stream rows in
    chunks: each photo's mapper is built once and kept (the ``size`` most
    recently used: a run over rows of thousands of photos keeps its memory
    flat), and ``run(meta, work)`` calls ``work(mapper)`` under the guard of
    ``MappingAlgorithm.map_photos``: a ``DirectGeoError`` (building the
    mapper or in the work) or a bug ("internal error: please report", the
    traceback in the message log, once) fails the photo for the rest of the
    run.  ``failed`` keeps each failed photo's (meta, reason) in the order
    they failed, for the caller's lines; ``on_failure(meta, reason)``, when
    given, is called once as a photo fails (its one line, at once)."""

    def __init__(self, setup: MappingSetup, size: int = 64, on_failure=None):
        self.setup, self.size, self.on_failure = setup, size, on_failure
        self._mappers = OrderedDict()  # path → mapper, the least recently used first
        self.failed = OrderedDict()  # path → (meta, reason)

    def run(self, meta, work) -> bool:
        """``work(mapper)`` of the photo ``meta``; False when the photo
        failed, now or before."""
        if meta.path in self.failed:
            return False
        _, reason = guarded(meta, lambda: work(self._mapper(meta)))
        if reason is None:
            return True
        self._mappers.pop(meta.path, None)
        self.failed[meta.path] = (meta, reason)
        if self.on_failure is not None:
            self.on_failure(meta, reason)
        return False

    def _mapper(self, meta):
        """The photo's mapper, built once, now the most recently used."""
        mapper = self._mappers.pop(meta.path, None)
        if mapper is None:
            mapper = self.setup.mapper(meta)
        self._mappers[meta.path] = mapper
        if len(self._mappers) > self.size:
            self._mappers.popitem(last=False)
        return mapper


class FeatureBatches:
    """Features handed to a sink ``size`` at a time: one call into QGIS per
    batch, and no more than a batch of them alive at once; ``flush`` hands
    over the rest, ``written`` counts those handed over."""

    def __init__(self, sink, size: int):
        self.sink, self.size = sink, size
        self.written = 0
        self._features = []

    def add(self, feature):
        self._features.append(feature)
        if len(self._features) >= self.size:
            self.flush()

    def flush(self):
        if self._features:
            self.sink.addFeatures(self._features, QgsFeatureSink.Flag.FastInsert)
            self.written += len(self._features)
            self._features = []


def guarded(meta, call, *args):
    """``call(*args)`` for the photo ``meta``, under the one guard of every
    per-photo loop: (its result, None), or (None, the reason) the photo
    fails for — a ``DirectGeoError``'s message, or for a bug "internal
    error: please report" (the traceback in the message log).  A
    ``QgsProcessingException`` (cancel) passes through."""
    try:
        return call(*args), None
    except DirectGeoError as err:
        return None, user_message(err)
    except QgsProcessingException:
        raise
    except Exception:  # a bug: this photo ends, the run goes on
        return None, internal_error(meta.photo)
