"""The calibration file: a self-describing, versioned JSON document.

Top level::

    {"format": "directgeo-calibration", "version": 1 | 2 | 3,
     "method": "rigorous" | "paper",
     "software": "DirectGeo x.y.z", "created": "<UTC ISO 8601>",
     "camera": {"make": ..., "model": ..., "width": px, "height": px},
     "rmse_m": <float>,
     "photos": [{"photo": <name>, "residuals_m": [...], ...}, ...],
     ... method-specific keys (see core.paper and core.calibration)}

Version 2 adds the rigorous method's flight biases
(``parameters.level_tilt_rad``, ``parameters.gimbal_follow``,
``parameters.time_offset_s``).  Version 3 adds what error propagation
needs (``uncertainty``: the fitted parameters' covariance, the σ of held
flight biases, how the fitted parameters move with the held ones, the
photos' own σ and their degrees of freedom; see
``core.rigorous.uncertainty``); a file without it (versions 1 and 2) maps
as before and gets error bars from its photos' metadata class.  A file is
written at the lowest version that can hold it, so an older DirectGeo reads
every file it can apply correctly and refuses, with a message, those it
cannot.

Files are written atomically (a temporary file in the same folder, then an
atomic rename), so a crash or a cancelled run never leaves half a file.  A
file may come from anyone: on reading it is untrusted bytes, like a photo —
only a regular file, bounded in size and nesting, every field the readers
use type- and range-checked — and refused with one line naming the file and
the field.
"""

import json
import math
import os
import re
import stat
import sys
from typing import Optional

import numpy as np

# CalibrationFileError (core.errors) is also imported from here by the readers.
from ..codes import Method
from ..errors import QT_TRANSLATE_NOOP, CalibrationFileError
from .files import write_texts
from .metadata import MAX_IMAGE_SIDE_PX

FORMAT = "directgeo-calibration"
VERSION = 3  # the newest this version reads
METHODS = tuple(m.value for m in Method)

# Keys each method must carry, checked on reading.
_REQUIRED = {
    Method.PAPER.value: ("view", "tx_rad", "ty_rad"),
    Method.RIGOROUS.value: ("parameters",),
}

# Mirrors core.rigorous.projection.YAW_SOURCES (io may not import rigorous;
# tests/test_calibration_file.py checks that they agree).
YAW_SOURCES = ("gimbal", "flight")
# Mirrors core.rigorous.adjustment.NAMES, the parameters a covariance may
# name (checked to agree in tests/test_calibration_file.py).
PARAMETER_NAMES = ("boresight_x_rad", "boresight_y_rad", "boresight_z_rad", "focal_scale",
                   "offset_up_m", "offset_east_m", "offset_north_m", "principal_col_px",
                   "principal_row_px", "k1_delta", "level_east_rad", "level_north_rad",
                   "gimbal_follow", "time_offset_s")
# Bounds of the uncertainty's σ (a fit's are far inside): attitude σ (rad),
# position σ (m), any held parameter's σ, and degrees of freedom.
_MAX_ATTITUDE_SIGMA_RAD = 0.5
_MAX_POSITION_SIGMA_M = 1e4
_MAX_SIGMA = 1e4
_MAX_DOF = 1e6
# How far a fitted parameter moves per unit of a held one (physical units:
# a boresight of rad per principal-point px is 1e-4, metres per rad 1e2 …).
_MAX_SENSITIVITY = 1e6
# A covariance is symmetric and positive semi-definite to rounding: this
# fraction of its largest eigenvalue.
_PSD_TOLERANCE = 1e-9

# A calibration file is a few hundred kilobytes and five levels deep; far
# beyond these it is not one, and reading on would only cost memory and time
# (or, nested deep enough, overflow the JSON parser's stack).
MAX_FILE_BYTES = 16 * 1024 * 1024
MAX_DEPTH = 32
# JSON integers with more digits than this are beyond the range of a float
# (and Python refuses to convert those over 4300 digits): they are read as
# an infinite float, refused with its field.
_MAX_INT_DIGITS = 309
_UTF8_BOM = b"\xef\xbb\xbf"

# The flags of os.open: binary on Windows, and non-blocking so that opening a
# FIFO returns at once (it is then refused as not a regular file).
_OPEN_FLAGS = os.O_RDONLY | getattr(os, "O_BINARY", 0) | getattr(os, "O_NONBLOCK", 0)

# The fields the readers compute with, and the bounds that keep the mapping
# finite.  They are generous: DirectGeo's fits find small corrections (their
# typical sizes in core.rigorous.adjustment are 0.02 rad, 5 % of the focal
# length, 5 m, 20 px, 0.05 of k1, a gimbal following 5 % of the lean,
# 0.1 s); a file outside them was not written by a fit.  (A change of k1 by
# 1 already folds an ordinary lens's image corners: the mapping then flags
# them as misses, core.geometry.camera's fold radius.)
_RIGOROUS_VECTORS = (  # name, length, largest magnitude
    ("boresight_rad", 3, math.pi),
    ("position_offset_m", 3, 1e4),
    ("level_tilt_rad", 2, 0.5),
)
_RIGOROUS_NUMBERS = (  # name, lowest, highest
    ("focal_scale", 0.2, 5.0),
    ("k1_delta", -1.0, 1.0),
    ("gimbal_follow", -1.0, 1.0),
    ("time_offset_s", -10.0, 10.0),
)
# ``principal_offset_px`` (pixels of ``reference_size``, else of the camera)
# keeps the principal point within the image: at most half its width and
# height.  (Far beyond, the lens model's Newton iteration overflows.)
MOUNTINGS = 24  # the axis-aligned camera mountings (core.geometry.rotation.mountings)
# The paper's view angles are multiples of π/2 from −3π/2 to 3π/2 (Table 4);
# a file may hold any angle, within a few turns.
_PAPER_ANGLE_RAD = 10 * math.pi
# Its fields of view t_x, t_y are the angles of rays from the camera axis
# (core.paper.calibrated_basis): a lens's, from a long zoom's to nearly a
# right angle (at 0 formula (5) divides zero by zero).
_PAPER_FIELD_OF_VIEW_RAD = (1e-3, 1.57)


def calibration_text(path: str, doc: dict) -> str:
    """The file's text of ``doc``, validated as the reader would (the
    message names ``path``)."""
    doc = dict(doc)
    doc.setdefault("format", FORMAT)
    doc.setdefault("version", 1)  # the lowest; a document that needs more says so
    validate(doc, path)
    try:
        return json.dumps(doc, indent=1, allow_nan=False) + "\n"
    except ValueError as err:
        raise CalibrationFileError(QT_TRANSLATE_NOOP(
            "core", "{0}: refusing to write a non-finite number"), path) from err


def write_calibration(path: str, doc: dict) -> None:
    """Validate ``doc`` and write it to ``path`` atomically."""
    write_texts([(path, calibration_text(path, doc))])


def read_calibration(path: str) -> dict:
    """The validated document of the calibration file at ``path``.

    The file is untrusted bytes: only a regular file is read (a FIFO or a
    device is refused without waiting on it), at most ``MAX_FILE_BYTES`` of
    UTF-8 (a byte-order mark is allowed), JSON nested at most ``MAX_DEPTH``
    deep, then every field is checked (``validate``).  Any refusal is a
    CalibrationFileError naming the file and, where there is one, the field.
    """
    data = _read_bytes(path)
    if data.startswith(_UTF8_BOM):
        data = data[len(_UTF8_BOM):]
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as err:
        raise CalibrationFileError(QT_TRANSLATE_NOOP(
            "core", "{0}: not a calibration file (not UTF-8 text)"), path) from err
    if _nesting_depth(text) > MAX_DEPTH:
        raise CalibrationFileError(QT_TRANSLATE_NOOP(
            "core", "{0}: not a valid calibration file (nested deeper than {1:d} levels)"),
            path, MAX_DEPTH)

    try:
        # NaN, Infinity and integers beyond a float are read as floats, so
        # that ``validate`` refuses them naming their field.
        doc = json.loads(text, parse_constant=float, parse_int=_parse_int)
    except (ValueError, RecursionError, MemoryError) as err:
        raise CalibrationFileError(QT_TRANSLATE_NOOP(
            "core", "{0}: not a valid calibration file ({1})"), path,
            _shown(err, str)) from None
    validate(doc, path)
    return doc


def _read_bytes(path: str) -> bytes:
    """The bytes of the regular file at ``path``, at most MAX_FILE_BYTES."""
    try:
        fd = os.open(path, _OPEN_FLAGS)
    except OSError as err:
        raise CalibrationFileError(QT_TRANSLATE_NOOP(
            "core", "{0}: cannot read the calibration file ({1})"), path,
            err.strerror or err) from err
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise CalibrationFileError(QT_TRANSLATE_NOOP(
                "core", "{0}: not a calibration file (not a regular file)"), path)
        if info.st_size > MAX_FILE_BYTES:
            raise CalibrationFileError(QT_TRANSLATE_NOOP(
                "core", "{0}: too large to be a calibration file"), path)
        chunks, size = [], 0
        while size <= MAX_FILE_BYTES:  # one more byte than allowed tells a file that grew
            chunk = os.read(fd, MAX_FILE_BYTES + 1 - size)
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
    except OSError as err:
        raise CalibrationFileError(QT_TRANSLATE_NOOP(
            "core", "{0}: cannot read the calibration file ({1})"), path,
            err.strerror or err) from err
    finally:
        os.close(fd)
    if size > MAX_FILE_BYTES:
        raise CalibrationFileError(QT_TRANSLATE_NOOP(
            "core", "{0}: too large to be a calibration file"), path)
    return b"".join(chunks)


# For the nesting depth: escapes (inside strings in valid JSON; outside, the
# parser stops there anyway), then strings, then everything but brackets.
_ESCAPE = re.compile(r"\\.", re.DOTALL)
_STRING = re.compile(r'"[^"]*"')
_NOT_BRACKET = re.compile(r"[^\[\]{}]+")
_BRACKET_STEP = np.zeros(256, dtype=np.int8)
_BRACKET_STEP[[ord("["), ord("{")]] = 1
_BRACKET_STEP[[ord("]"), ord("}")]] = -1


def _nesting_depth(text: str) -> int:
    """How deep the arrays and objects of the JSON ``text`` nest, counted
    before parsing (Python's parser recurses: a deep enough file would
    exhaust its stack).  Brackets an invalid file leaves unclosed count."""
    brackets = _NOT_BRACKET.sub("", _STRING.sub("", _ESCAPE.sub("", text)))
    if not brackets:
        return 0
    steps = _BRACKET_STEP[np.frombuffer(brackets.encode("ascii"), dtype=np.uint8)]
    return int(np.cumsum(steps, dtype=np.int64).max())


def _parse_int(text: str):
    """A JSON integer; one too long for a float is infinite (refused with its field)."""
    if len(text.lstrip("-")) > _MAX_INT_DIGITS:
        return -math.inf if text.startswith("-") else math.inf
    return int(text)


def _shown(value, show=repr, limit: int = 60) -> str:
    """``show(value)`` cut to ``limit`` characters, for a message."""
    try:
        text = show(value)
    except ValueError:  # an integer too long for Python to write out
        text = "<%s>" % type(value).__name__
    return text if len(text) <= limit else text[:limit - 1] + "…"


def _field_name(key) -> str:
    """A key of the document, as a field path shows it."""
    return key if isinstance(key, str) and re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]{0,39}", key) \
        else _shown(str(key), json.dumps, 42)


def validate(doc, path: str = "calibration") -> None:
    """Raise CalibrationFileError unless ``doc`` is a usable calibration: the
    format, version, method and camera; every field a reader computes with,
    of its type and within bounds that keep the mapping finite; the
    informative fields (shown in reports) of their type when present; no
    number anywhere that is not finite, nothing nested deeper than
    MAX_DEPTH.  The message names ``path`` and the field."""
    _Check(path).document(doc)


class _Check:
    """The checks of one document; ``fail`` raises naming the file."""

    def __init__(self, path: str):
        self.path = path

    def fail(self, template, *arguments):
        # ``template`` starts with "{0}: ", the path; its other fields are the arguments.
        raise CalibrationFileError(template, self.path, *arguments)

    def document(self, doc) -> None:
        self.everywhere(doc, [], 0)
        if not isinstance(doc, dict) or doc.get("format") != FORMAT:
            self.fail(QT_TRANSLATE_NOOP("core", "{0}: not a DirectGeo calibration file "
                                                "(no \"format\": \"{1}\")"), FORMAT)
        version = doc.get("version")
        if not _is_int(version) or version < 1:
            self.fail(QT_TRANSLATE_NOOP("core", "{0}: invalid version {1}"), _shown(version))
        if version > VERSION:
            self.fail(QT_TRANSLATE_NOOP(
                "core", "{0}: written by a newer DirectGeo (file version {1}, this version "
                        "reads up to {2:d}); update the plugin"), _shown(version, str), VERSION)
        method = doc.get("method")
        if method not in METHODS:
            self.fail(QT_TRANSLATE_NOOP("core", "{0}: unknown method {1} (expected one of {2})"),
                      _shown(method), ", ".join(METHODS))
        self.camera(doc.get("camera"))
        missing = [key for key in _REQUIRED[method] if key not in doc]
        if missing:
            self.fail(QT_TRANSLATE_NOOP("core", "{0}: the {1} calibration lacks {2}"),
                      method, ", ".join(missing))
        if method == Method.PAPER.value:
            self.paper(doc)
        else:
            self.rigorous(doc["parameters"], doc["camera"])
            if "uncertainty" in doc:
                self.uncertainty(doc["uncertainty"], doc.get("free"))
        self.informative(doc, _INFORMATIVE, "")
        photos = doc.get("photos", [])
        if not isinstance(photos, list) or not all(isinstance(p, dict) for p in photos):
            self.fail(QT_TRANSLATE_NOOP("core", "{0}: {1} must be a list of objects"), "photos")
        for i, photo in enumerate(photos):
            self.informative(photo, _PHOTO_INFORMATIVE, "photos[%d]." % i)

    def everywhere(self, value, trail: list, depth: int) -> None:
        """No number that is not finite (NaN, ±inf, an integer beyond a
        float's range) and no nesting beyond MAX_DEPTH, anywhere, fields no
        reader knows included: a document must be one JSON can write back."""
        if isinstance(value, dict):
            items = value.items()
        elif isinstance(value, (list, tuple)):
            items = enumerate(value)
        else:
            if _is_number(value) and not _finite(value):
                self.fail(QT_TRANSLATE_NOOP(
                    "core", "{0}: not a valid calibration file ({1} is not a finite number)"),
                    _trail_text(trail))
            return
        if depth >= MAX_DEPTH:
            self.fail(QT_TRANSLATE_NOOP(
                "core", "{0}: not a valid calibration file (nested deeper than {1:d} levels)"),
                MAX_DEPTH)
        for key, item in items:
            # Strings and finite floats, most of a file, are passed over here.
            if not isinstance(item, str) and not (type(item) is float and math.isfinite(item)):
                trail.append(key)
                self.everywhere(item, trail, depth + 1)
                trail.pop()

    def camera(self, cam) -> None:
        if not isinstance(cam, dict):
            self.fail(QT_TRANSLATE_NOOP("core", "{0}: no camera description"))
        for key in ("width", "height"):
            value = cam.get(key)
            if not _is_int(value) or not 0 < value <= MAX_IMAGE_SIDE_PX:
                self.fail(QT_TRANSLATE_NOOP(
                    "core", "{0}: camera {1} must be a positive integer (at most {2:d})"),
                    key, MAX_IMAGE_SIDE_PX)
        for key in ("make", "model"):
            if not isinstance(cam.get(key), (str, type(None))):
                self.fail(QT_TRANSLATE_NOOP("core", "{0}: {1} must be a string or null"),
                          "camera." + key)

    def paper(self, doc) -> None:
        view = doc["view"]
        if not isinstance(view, dict):
            self.fail(QT_TRANSLATE_NOOP("core", "{0}: {1} must be an object"), "view")
        self.vector(view.get("d"), "view.d", [_PAPER_ANGLE_RAD] * 3)
        signs = view.get("s")
        if not isinstance(signs, list) or len(signs) != 3 \
                or not all(_is_int(v) and v in (-1, 1) for v in signs):
            self.fail(QT_TRANSLATE_NOOP("core", "{0}: {1} must be a list of three 1 or -1"),
                      "view.s")
        order = view.get("c")
        if not isinstance(order, list) or not all(_is_int(v) for v in order) \
                or sorted(order) != [0, 1, 2]:
            self.fail(QT_TRANSLATE_NOOP("core", "{0}: {1} must be a permutation of 0, 1, 2"),
                      "view.c")
        for key in ("tx_rad", "ty_rad"):
            self.number(doc[key], key, *_PAPER_FIELD_OF_VIEW_RAD)

    def rigorous(self, p, cam) -> None:
        """The Correction's fields (core.rigorous.calibration.correction_from_doc):
        a missing one is its default (version 1 files have no flight biases);
        ``cam`` is the checked camera."""
        if not isinstance(p, dict):
            self.fail(QT_TRANSLATE_NOOP("core", "{0}: {1} must be an object"), "parameters")
        if "mounting" in p:
            mounting = p["mounting"]
            if not _is_int(mounting) or not 0 <= mounting < MOUNTINGS:
                self.fail(QT_TRANSLATE_NOOP(
                    "core", "{0}: {1} must be an integer from 0 to {2:d}, not {3}"),
                    "parameters.mounting", MOUNTINGS - 1, _shown(mounting))
        if "yaw_source" in p and p["yaw_source"] not in YAW_SOURCES:
            self.fail(QT_TRANSLATE_NOOP("core", "{0}: {1} must be one of {2}, not {3}"),
                      "parameters.yaw_source", ", ".join(YAW_SOURCES), _shown(p["yaw_source"]))
        for name, length, largest in _RIGOROUS_VECTORS:
            if name in p:
                self.vector(p[name], "parameters." + name, [largest] * length)
        for name, lowest, highest in _RIGOROUS_NUMBERS:
            if name in p:
                self.number(p[name], "parameters." + name, lowest, highest)
        size = p.get("reference_size")
        if size is not None and not (isinstance(size, list) and len(size) == 2 and all(
                _is_int(v) and 0 < v <= MAX_IMAGE_SIDE_PX for v in size)):
            self.fail(QT_TRANSLATE_NOOP(
                "core", "{0}: {1} must be null or two positive integers (at most {2:d})"),
                "parameters.reference_size", MAX_IMAGE_SIDE_PX)
        if "principal_offset_px" in p:
            self.vector(p["principal_offset_px"], "parameters.principal_offset_px",
                        [side / 2.0 for side in size or (cam["width"], cam["height"])])
        self.informative(p, _PARAMETERS_INFORMATIVE, "parameters.")

    def uncertainty(self, unc, free) -> None:
        """The rigorous fit's uncertainty (version 3): ``covariance`` of
        the fitted parameters (``names``: the parameters ``free`` lists, in
        its order; ``matrix``: as many rows of as many finite numbers,
        symmetric and positive semi-definite), ``held_sigma`` (σ ≥ 0 of
        known parameters), ``photo_sigma`` (attitude σ of three axes,
        position σ of three or null, degrees of freedom ≥ 0 or null)."""
        if not isinstance(unc, dict):
            self.fail(QT_TRANSLATE_NOOP("core", "{0}: {1} must be an object"), "uncertainty")
        cov = unc.get("covariance")
        if not isinstance(cov, dict):
            self.fail(QT_TRANSLATE_NOOP("core", "{0}: {1} must be an object"),
                      "uncertainty.covariance")
        names = cov.get("names")
        if not isinstance(names, list) or not all(n in PARAMETER_NAMES for n in names) \
                or len(set(names)) != len(names):
            self.fail(QT_TRANSLATE_NOOP(
                "core", "{0}: {1} must be a list of distinct parameter names"),
                "uncertainty.covariance.names")
        if isinstance(free, list) and names != free:
            self.fail(QT_TRANSLATE_NOOP(
                "core", "{0}: {1} must name the fitted parameters (free) in their order"),
                "uncertainty.covariance.names")
        matrix = cov.get("matrix")
        n = len(names)
        if not isinstance(matrix, list) or len(matrix) != n or not all(
                isinstance(r, list) and len(r) == n and all(_is_number(x) for x in r)
                for r in matrix):
            self.fail(QT_TRANSLATE_NOOP(
                "core", "{0}: {1} must be {2:d} rows of {2:d} numbers (one per fitted "
                        "parameter)"), "uncertainty.covariance.matrix", n)
        if n:
            a = np.array(matrix, dtype=float)
            largest = float(np.max(np.abs(a)))
            if not np.all(np.isfinite(a)) or np.any(np.abs(a - a.T) > _PSD_TOLERANCE * largest):
                self.fail(QT_TRANSLATE_NOOP("core", "{0}: {1} must be symmetric"),
                          "uncertainty.covariance.matrix")
            values = np.linalg.eigvalsh(a)
            if values[0] < -_PSD_TOLERANCE * max(float(values[-1]), 0.0) or values[-1] < 0:
                self.fail(QT_TRANSLATE_NOOP("core", "{0}: {1} must be positive semi-definite "
                                                    "(a covariance)"),
                          "uncertainty.covariance.matrix")
        if "held_sensitivity" in unc:
            self.sensitivity(unc["held_sensitivity"], names)
        held = unc.get("held_sigma", {})
        if not isinstance(held, dict) or not all(k in PARAMETER_NAMES for k in held):
            self.fail(QT_TRANSLATE_NOOP("core", "{0}: {1} must be an object of parameter "
                                                "names"), "uncertainty.held_sigma")
        for name, value in held.items():
            self.number(value, "uncertainty.held_sigma." + name, 0.0, _MAX_SIGMA)
        photo = unc.get("photo_sigma")
        if not isinstance(photo, dict):
            self.fail(QT_TRANSLATE_NOOP("core", "{0}: {1} must be an object"),
                      "uncertainty.photo_sigma")
        self.vector(photo.get("attitude_rad"), "uncertainty.photo_sigma.attitude_rad",
                    [_MAX_ATTITUDE_SIGMA_RAD] * 3, lowest=0.0)
        if photo.get("position_m") is not None:
            self.vector(photo["position_m"], "uncertainty.photo_sigma.position_m",
                        [_MAX_POSITION_SIGMA_M] * 3, lowest=0.0)
        for key in ("attitude_dof", "tilt_dof", "heading_dof", "position_dof"):
            if photo.get(key) is not None:
                self.number(photo[key], "uncertainty.photo_sigma." + key, 0.0, _MAX_DOF)

    def sensitivity(self, sens, fitted) -> None:
        """``held_sensitivity``: ``names`` distinct parameters not among the
        ``fitted``, ``matrix`` one row per fitted parameter of one finite
        number per held one, each within ±_MAX_SENSITIVITY."""
        field = "uncertainty.held_sensitivity"
        if not isinstance(sens, dict):
            self.fail(QT_TRANSLATE_NOOP("core", "{0}: {1} must be an object"), field)
        names = sens.get("names")
        if not isinstance(names, list) or not all(n in PARAMETER_NAMES for n in names) \
                or len(set(names)) != len(names) or set(names) & set(fitted):
            self.fail(QT_TRANSLATE_NOOP(
                "core", "{0}: {1} must be a list of distinct parameter names, none fitted"),
                field + ".names")
        matrix = sens.get("matrix")
        if not isinstance(matrix, list) or len(matrix) != len(fitted) or not all(
                isinstance(r, list) and len(r) == len(names) for r in matrix):
            self.fail(QT_TRANSLATE_NOOP(
                "core", "{0}: {1} must be {2:d} rows (one per fitted parameter) of {3:d} "
                        "numbers (one per held parameter)"),
                field + ".matrix", len(fitted), len(names))
        for i, r in enumerate(matrix):
            for j, v in enumerate(r):
                self.number(v, "%s.matrix[%d][%d]" % (field, i, j), -_MAX_SENSITIVITY,
                            _MAX_SENSITIVITY)

    def number(self, value, field: str, lowest: float = -math.inf,
               highest: float = math.inf) -> float:
        if not _is_number(value) or not _finite(value):
            self.fail(QT_TRANSLATE_NOOP("core", "{0}: {1} must be a finite number, not {2}"),
                      field, _shown(value))
        if not lowest <= value <= highest:
            self.fail(QT_TRANSLATE_NOOP(
                "core", "{0}: {1} must be between {2:g} and {3:g}, not {4}"),
                field, lowest, highest, _shown(value))
        return value

    def vector(self, value, field: str, largest, lowest: Optional[float] = None) -> None:
        """``value`` is a list of numbers, as many as ``largest`` holds
        their largest magnitudes (and none below ``lowest`` when given)."""
        if not isinstance(value, (list, tuple)) or len(value) != len(largest):
            self.fail(QT_TRANSLATE_NOOP("core", "{0}: {1} must be a list of {2:d} numbers"),
                      field, len(largest))
        for i, (v, bound) in enumerate(zip(value, largest)):
            self.number(v, "%s[%d]" % (field, i), -bound if lowest is None else lowest, bound)

    def informative(self, values: dict, kinds: dict, prefix: str) -> None:
        """The fields of ``values`` named in ``kinds`` (name → kind) are of
        their kind when present; others are not looked at."""
        for name, kind in kinds.items():
            if name in values and not _KIND_TEST[kind](values[name]):
                self.fail(_KIND_MESSAGE[kind], prefix + name)


def _trail_text(trail) -> str:
    """A field path (``parameters.boresight_rad[1]``) of keys and indices."""
    text = ""
    for key in trail:
        text += "[%d]" % key if isinstance(key, int) else ("." if text else "") + _field_name(key)
    return text or "the document"


def _is_int(value) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _finite(value) -> bool:
    """A finite float, or an integer a float can hold."""
    return math.isfinite(value) if isinstance(value, float) else abs(value) <= sys.float_info.max


# The informative fields: shown in reports, never computed with, so only of
# the right kind when present.
_TEXT, _TEXTS, _NUMBER, _NUMBERS, _NAMED_NUMBERS, _MATRIX, _ORDER = range(7)
_KIND_TEST = {
    _TEXT: lambda v: isinstance(v, str),
    _TEXTS: lambda v: isinstance(v, list) and all(isinstance(x, str) for x in v),
    _NUMBER: lambda v: v is None or _is_number(v),
    _NUMBERS: lambda v: isinstance(v, list) and all(_is_number(x) for x in v),
    _NAMED_NUMBERS: lambda v: isinstance(v, dict) and all(_is_number(x) for x in v.values()),
    _MATRIX: lambda v: isinstance(v, list) and all(
        isinstance(r, list) and all(_is_number(x) for x in r) for r in v),
    # a corner order: null or an index (rigorous), a list of indices (paper)
    _ORDER: lambda v: v is None or _is_int(v) or (isinstance(v, list)
                                                  and all(_is_int(x) for x in v)),
}
_KIND_MESSAGE = {
    _TEXT: QT_TRANSLATE_NOOP("core", "{0}: {1} must be a string"),
    _TEXTS: QT_TRANSLATE_NOOP("core", "{0}: {1} must be a list of strings"),
    _NUMBER: QT_TRANSLATE_NOOP("core", "{0}: {1} must be a number or null"),
    _NUMBERS: QT_TRANSLATE_NOOP("core", "{0}: {1} must be a list of numbers"),
    _NAMED_NUMBERS: QT_TRANSLATE_NOOP("core", "{0}: {1} must be an object of numbers"),
    _MATRIX: QT_TRANSLATE_NOOP("core", "{0}: {1} must be a list of lists of numbers"),
    _ORDER: QT_TRANSLATE_NOOP("core", "{0}: {1} must be null, an integer or a list of "
                                      "integers"),
}
_INFORMATIVE = {
    "software": _TEXT, "created": _TEXT, "view_text": _TEXT, "fov_source": _TEXT,
    "notes": _TEXTS, "free": _TEXTS, "fixed": _TEXTS, "candidates": _TEXTS,
    "rmse_m": _NUMBER, "rmse_px": _NUMBER, "uncalibrated_rmse_m": _NUMBER,
    "loo_rmse_m": _NUMBER, "loo_median_m": _NUMBER, "candidate_costs_m": _NUMBERS,
    "sigma": _NAMED_NUMBERS,
}
_PARAMETERS_INFORMATIVE = {"mounting_matrix": _MATRIX}
_PHOTO_INFORMATIVE = {
    "photo": _TEXT, "kind": _TEXT, "residuals_px": _NUMBERS, "residuals_m": _NUMBERS,
    "uncalibrated_m": _NUMBERS, "loo_m": _NUMBERS, "rmse_m": _NUMBER, "corner_order": _ORDER,
    "x0": _NUMBER, "y0": _NUMBER, "gamma_rad": _NUMBER, "theta_rad": _NUMBER,
    "psi_rad": _NUMBER, "A": _MATRIX,
}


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
