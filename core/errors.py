"""DirectGeo's one error family: every failure a user can cause (a bad
photo, calibration file, reference, ground or parameter) is a
``DirectGeoError``, and reaches the user as one line.

An error carries an English message *template* (``str.format`` fields
``{0}``, ``{1}`` …) and its arguments, so the QGIS layers can translate the
template before formatting it (``message(translate)``).  Templates are
marked with ``QT_TRANSLATE_NOOP(MESSAGE_CONTEXT, "…")`` — a plain function
here, found by name by ``pylupdate5`` — so core needs no Qt.  An argument
that is itself a ``DirectGeoError`` (a reason inside a photo's error) is
translated with it.

One subclass per boundary; most keep ``ValueError`` as a second base, as
callers of the earlier, separate classes relied on it.
"""

import os

# The translation context of every core message: pylupdate5 reads it from
# each QT_TRANSLATE_NOOP call, so it is written there as this literal.
MESSAGE_CONTEXT = "core"


def QT_TRANSLATE_NOOP(context: str, text: str) -> str:
    """Mark ``text`` for translation under ``context``; returns it unchanged."""
    return text


class DirectGeoError(Exception):
    """A failure to tell the user: ``str()`` is the English message,
    ``message(translate)`` the message in the user's language."""

    def __init__(self, template: str, *arguments):
        self.template = template
        self.arguments = arguments
        super().__init__(self.message())

    def message(self, translate=None) -> str:
        """The message; ``translate(context, text)`` (e.g. QGIS's
        ``QCoreApplication.translate``) translates the template first.  A
        translation whose fields do not fit the arguments falls back to the
        English template rather than failing.  A template without arguments
        is not formatted (its braces are literal)."""
        template = self.template if translate is None else translate(MESSAGE_CONTEXT,
                                                                     self.template)
        if not self.arguments:
            return template
        values = [a.message(translate) if isinstance(a, DirectGeoError) else a
                  for a in self.arguments]
        try:
            return template.format(*values)
        except (IndexError, KeyError, ValueError):
            return self.template.format(*values)

    def __str__(self):
        return self.message()


class PhotoError(DirectGeoError):
    """A photo that cannot be read at all: ``path`` is the file, ``why`` (a
    ``DirectGeoError``) says why and ``reason`` is its English text;
    ``str()`` names the file and the reason."""

    def __init__(self, path: str, why: DirectGeoError):
        self.path = path
        self.why = why
        self.reason = why.message()
        super().__init__(QT_TRANSLATE_NOOP("core", "{0}: {1}"), os.path.basename(path), why)


class PhotoFolderError(DirectGeoError, FileNotFoundError):
    """No photo or folder at the path given."""


class CalibrationFileError(DirectGeoError, ValueError):
    """A calibration file that cannot be read or written; the message names
    the file and the field."""


class CalibrationError(DirectGeoError, ValueError):
    """References that cannot calibrate (or a calibration's parameters that
    cannot be used): the message says what is wrong and what to check."""


class ModelError(DirectGeoError, ValueError):
    """A photo whose metadata cannot give a camera model; the message names
    what is missing."""


class GroundError(DirectGeoError, ValueError):
    """A ground the photos cannot be mapped onto (no DEM, no height, an
    output grid that cannot be made)."""


class PaperError(DirectGeoError, ValueError):
    """The paper method refuses its input (no view survives, a polygon
    without 4 corners, a view that cannot be read)."""


class OutputError(DirectGeoError, OSError):
    """An output that cannot be written; the message names it."""
