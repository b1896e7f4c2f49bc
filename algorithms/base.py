"""What every DirectGeo algorithm shares: naming, help, icons, fields, and
reading a folder of photos with progress, cancel and one line per bad file."""

import os

from qgis.core import (
    QgsField,
    QgsFields,
    QgsProcessingAlgorithm,
    QgsProcessingException,
    QgsProcessingParameterDefinition,
)
from qgis.PyQt.QtCore import QCoreApplication, QVariant
from qgis.PyQt.QtGui import QIcon

from ..core import photos
from ..core.metadata import PhotoError, read_photo

ICON_DIR = os.path.join(os.path.dirname(os.path.dirname(__file__)), "icons")


def icon_path(name: str) -> str:
    return os.path.join(ICON_DIR, name)


def icon(name: str) -> QIcon:
    return QIcon(icon_path(name))


def _variant_type(name: str):
    """A field type that QgsField accepts on Qt5 (QVariant.Type) and Qt6 (QMetaType)."""
    if hasattr(QVariant, "Type"):
        return getattr(QVariant.Type, name)
    from qgis.PyQt.QtCore import QMetaType
    return getattr(QMetaType.Type, name)


FIELD_TYPES = {
    "double": _variant_type("Double"),
    "int": _variant_type("Int"),
    "string": _variant_type("String"),
    "datetime": _variant_type("DateTime"),
    "bool": _variant_type("Bool"),
}


def make_fields(spec) -> QgsFields:
    """QgsFields from ``[(name, "double"|"int"|"string"|"datetime"|"bool"), ...]``."""
    fields = QgsFields()
    for name, kind in spec:
        fields.append(QgsField(name, FIELD_TYPES[kind]))
    return fields


class DirectGeoAlgorithm(QgsProcessingAlgorithm):
    """Base of the algorithms: subclasses set NAME, DISPLAY_NAME, GROUP,
    GROUP_ID, ICON and HELP, and add parameters with ``add``."""

    NAME = ""
    DISPLAY_NAME = ""
    GROUP = ""
    GROUP_ID = ""
    ICON = "directgeo.svg"
    HELP = ""

    def __init__(self):
        super().__init__()
        self._parameter_help = []

    def tr(self, text):
        return QCoreApplication.translate(type(self).__name__, text)

    def createInstance(self):  # noqa: N802 (QGIS's name)
        return type(self)()

    def name(self):
        return self.NAME

    def displayName(self):  # noqa: N802
        return self.tr(self.DISPLAY_NAME)

    def group(self):
        return self.tr(self.GROUP)

    def groupId(self):  # noqa: N802
        return self.GROUP_ID

    def icon(self):
        return icon(self.ICON)

    def svgIconPath(self):  # noqa: N802
        return icon_path(self.ICON)

    def shortHelpString(self):  # noqa: N802
        """The algorithm's help followed by every parameter's."""
        lines = [self.tr(self.HELP), "", "<b>%s</b>" % self.tr("Parameters")]
        for name, description, text in self._parameter_help:
            lines.append("<b>%s</b> (<code>%s</code>): %s" % (description, name, text))
        return "<br>".join(lines)

    def add(self, parameter, help_text: str, advanced: bool = False):
        """Add a parameter with its help (shown in the dialog and the help)."""
        help_text = self.tr(help_text)
        parameter.setHelp(help_text)
        if advanced:
            parameter.setFlags(parameter.flags()
                               | QgsProcessingParameterDefinition.Flag.FlagAdvanced)
        self._parameter_help.append((parameter.name(), parameter.description(), help_text))
        self.addParameter(parameter)
        return parameter

    # -- photos --------------------------------------------------------------
    def list_photos(self, path: str, recursive: bool = False):
        """The photo paths of a folder (or one photo), refused clearly when
        there are none."""
        if not path:
            raise QgsProcessingException(self.tr("No photo folder given."))
        try:
            paths = photos.list_photos(path, recursive)
        except FileNotFoundError as err:
            raise QgsProcessingException(str(err))
        if not paths:
            raise QgsProcessingException(
                self.tr("No JPEG photos (.jpg, .jpeg) in {0}{1}.").format(
                    path, "" if recursive else self.tr(" (sub-folders not searched)")))
        return paths

    def read_photos(self, paths, feedback, progress_start=0.0, progress_span=100.0):
        """Yield the metadata of each readable photo, in order.

        A photo that cannot be read is reported in one line naming the file
        and the reason and counted in ``self.skipped``; cancel stops the loop.
        """
        self.skipped = 0
        n = max(len(paths), 1)
        step = max(n // 200, 1)  # about 200 progress updates whatever the count
        for i, path in enumerate(paths):
            if feedback.isCanceled():
                return
            if i % step == 0:
                feedback.setProgress(progress_start + progress_span * i / n)
            try:
                yield read_photo(path)
            except PhotoError as err:
                self.skipped += 1
                feedback.reportError(self.tr("Skipped {0}").format(err), False)
        feedback.setProgress(progress_start + progress_span)
