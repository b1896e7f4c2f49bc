"""The calibration file: a self-describing, versioned JSON document.

Top level::

    {"format": "directgeo-calibration", "version": 1 | 2,
     "method": "rigorous" | "paper",
     "software": "DirectGeo x.y.z", "created": "<UTC ISO 8601>",
     "camera": {"make": ..., "model": ..., "width": px, "height": px},
     "rmse_m": <float>,
     "photos": [{"photo": <name>, "residuals_m": [...], ...}, ...],
     ... method-specific keys (see core.paper and core.calibration)}

Version 2 adds the rigorous method's flight biases
(``parameters.level_tilt_rad``, ``parameters.gimbal_follow``,
``parameters.time_offset_s``).  A file is
written at the lowest version that can hold it, so an older DirectGeo reads
every file it can apply correctly and refuses, with a message, those it
cannot.

Files are written atomically (a temporary file in the same folder, then an
atomic rename), so a crash or a cancelled run never leaves half a file; on
reading, everything is validated and refused with a message naming the file
and the reason.
"""

import json
import math
import os
import tempfile
from typing import Optional

# CalibrationFileError (core.errors) is also imported from here by the readers.
from ..codes import Method
from ..errors import QT_TRANSLATE_NOOP, CalibrationFileError, OutputError

FORMAT = "directgeo-calibration"
VERSION = 2  # the newest this version reads
METHODS = tuple(m.value for m in Method)

# Keys each method must carry, checked on reading.
_REQUIRED = {
    Method.PAPER.value: ("view", "tx_rad", "ty_rad"),
    Method.RIGOROUS.value: ("parameters",),
}


def write_calibration(path: str, doc: dict) -> None:
    """Validate ``doc`` and write it to ``path`` atomically."""
    doc = dict(doc)
    doc.setdefault("format", FORMAT)
    doc.setdefault("version", 1)  # the lowest; a document that needs more says so
    validate(doc, path)
    try:
        text = json.dumps(doc, indent=1, allow_nan=False)
    except ValueError as err:
        raise CalibrationFileError(QT_TRANSLATE_NOOP(
            "core", "{0}: refusing to write a non-finite number"), path) from err
    folder = os.path.dirname(os.path.abspath(path))
    tmp = None
    try:
        fd, tmp = tempfile.mkstemp(prefix=".directgeo-", suffix=".json.tmp", dir=folder)
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text + "\n")
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except OSError as err:
        raise OutputError(QT_TRANSLATE_NOOP("core", "Cannot write the calibration: {0}"),
                          err) from None
    finally:
        if tmp is not None and os.path.exists(tmp):
            os.unlink(tmp)


def read_calibration(path: str) -> dict:
    """The validated document of the calibration file at ``path``."""
    try:
        with open(path, "r", encoding="utf-8") as fh:
            text = fh.read(16 * 1024 * 1024 + 1)
    except OSError as err:
        raise CalibrationFileError(QT_TRANSLATE_NOOP(
            "core", "{0}: cannot read the calibration file ({1})"), path,
            err.strerror or err) from err
    except UnicodeDecodeError as err:
        raise CalibrationFileError(QT_TRANSLATE_NOOP(
            "core", "{0}: not a calibration file (not UTF-8 text)"), path) from err
    if len(text) > 16 * 1024 * 1024:
        raise CalibrationFileError(QT_TRANSLATE_NOOP(
            "core", "{0}: too large to be a calibration file"), path)

    def refuse_constant(name):
        raise CalibrationFileError(QT_TRANSLATE_NOOP(
            "core", "{0}: not a valid calibration file (non-finite number {1})"), path, name)

    try:
        doc = json.loads(text, parse_constant=refuse_constant)
    except CalibrationFileError:
        raise
    except ValueError as err:
        raise CalibrationFileError(QT_TRANSLATE_NOOP(
            "core", "{0}: not a valid calibration file ({1})"), path, err) from err
    validate(doc, path)
    return doc


def validate(doc, path: str = "calibration") -> None:
    """Raise CalibrationFileError unless ``doc`` is a usable calibration."""
    def fail(template, *arguments):
        # ``template`` starts with "{0}: ", the path; its other fields are the arguments.
        raise CalibrationFileError(template, path, *arguments)

    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        fail(QT_TRANSLATE_NOOP("core", "{0}: not a DirectGeo calibration file "
                                       "(no \"format\": \"{1}\")"), FORMAT)
    version = doc.get("version")
    if not isinstance(version, int) or isinstance(version, bool) or version < 1:
        fail(QT_TRANSLATE_NOOP("core", "{0}: invalid version {1!r}"), version)
    if version > VERSION:
        fail(QT_TRANSLATE_NOOP("core", "{0}: written by a newer DirectGeo (file version {1:d}, "
                                       "this version reads up to {2:d}); update the plugin"),
             version, VERSION)
    method = doc.get("method")
    if method not in METHODS:
        fail(QT_TRANSLATE_NOOP("core", "{0}: unknown method {1!r} (expected one of {2})"),
             method, ", ".join(METHODS))
    cam = doc.get("camera")
    if not isinstance(cam, dict):
        fail(QT_TRANSLATE_NOOP("core", "{0}: no camera description"))
    for key in ("width", "height"):
        if not _positive_int(cam.get(key)):
            fail(QT_TRANSLATE_NOOP("core", "{0}: camera {1} must be a positive integer"), key)
    missing = [key for key in _REQUIRED[method] if key not in doc]
    if missing:
        fail(QT_TRANSLATE_NOOP("core", "{0}: the {1} calibration lacks {2}"),
             method, ", ".join(missing))
    if not isinstance(doc.get("photos", []), list):
        fail(QT_TRANSLATE_NOOP("core", "{0}: \"photos\" must be a list"))
    rmse = doc.get("rmse_m")
    if rmse is not None and not (_number(rmse) and math.isfinite(rmse)):
        fail(QT_TRANSLATE_NOOP("core", "{0}: rmse_m must be a finite number"))


def _positive_int(value) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and value > 0


def _number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def camera_of(meta) -> dict:
    """The camera description of a photo, as the file stores it."""
    return {"make": meta.make, "model": meta.model, "width": meta.width, "height": meta.height}


def camera_mismatch(doc: dict, meta) -> Optional[str]:
    """A warning text when a photo is from another camera model than the
    calibration's (it is still used: the user may know better), else None."""
    cam = doc["camera"]
    theirs = (cam.get("make"), cam.get("model"))
    mine = (meta.make, meta.model)
    if all(theirs) and all(mine) and tuple(s.lower() for s in theirs) != \
            tuple(s.lower() for s in mine):
        return ("%s is from a %s %s, the calibration from a %s %s"
                % (meta.photo, mine[0], mine[1], theirs[0], theirs[1]))
    if meta.width and meta.height and (meta.width, meta.height) != (cam["width"], cam["height"]) \
            and meta.width * cam["height"] != meta.height * cam["width"]:
        return ("%s is %d × %d, the calibration's camera %d × %d"
                % (meta.photo, meta.width, meta.height, cam["width"], cam["height"]))
    return None
