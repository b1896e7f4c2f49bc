"""The one way an error reaches the user.

A ``DirectGeoError`` becomes one line in the user's language: a
``QgsProcessingException`` that ends a run, or a skip line that ends one
photo.  Anything else is a bug: the user reads one line naming what it ended
and "internal error: please report", and the traceback goes to QGIS's
message log (panel "DirectGeo"), never into the Processing log.
"""

import traceback

from qgis.core import Qgis, QgsMessageLog, QgsProcessingException
from qgis.PyQt.QtCore import QCoreApplication

from ..core.errors import DirectGeoError

LOG_TAG = "DirectGeo"


def translate(context: str, text: str) -> str:
    """``text`` in the user's language, from the translations of ``context``.
    Called with both literal (``translate("PhotoDock", "…")``), pylupdate5
    extracts it; core's messages are looked up under "core"."""
    return QCoreApplication.translate(context, text)


def user_message(err: DirectGeoError) -> str:
    """The error's message, translated."""
    return err.message(translate)


def processing_error(err: DirectGeoError) -> QgsProcessingException:
    """The exception that ends a Processing run with the error's message:
    ``raise processing_error(err) from None``."""
    return QgsProcessingException(user_message(err))


def internal_error(what: str) -> str:
    """Log the exception being handled, with its traceback and ``what`` it
    ended (a photo's name, an algorithm's), in QGIS's message log, and
    return the user's reason for it: "internal error: please report".  Call
    inside ``except``."""
    QgsMessageLog.logMessage("%s\n%s" % (what, traceback.format_exc()), LOG_TAG,
                             Qgis.MessageLevel.Critical)
    return translate("messages", "internal error: please report (details in the DirectGeo "
                     "message log)")
