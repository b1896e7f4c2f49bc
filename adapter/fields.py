"""Fields and values of the layers DirectGeo writes: the field lists of
the outputs (public names: add, never rename), ``QgsFields`` from them, and
the values that go in (NULL, never NaN)."""

import math

import numpy as np
from qgis.core import QgsField, QgsFields
from qgis.PyQt.QtCore import QDateTime, Qt

from .compat import field_type

FIELD_TYPES = {
    "double": field_type("Double"),
    "int": field_type("Int"),
    "string": field_type("String"),
    "datetime": field_type("DateTime"),
    "bool": field_type("Bool"),
}

# photometadata: one point per photo at the camera.
PHOTO_FIELDS = (
    ("photo", "string"), ("path", "string"), ("time", "datetime"),
    ("lat", "double"), ("lon", "double"), ("abs_alt", "double"), ("rel_alt", "double"),
    ("yaw", "double"), ("pitch", "double"), ("roll", "double"),
    ("flight_yaw", "double"), ("flight_pitch", "double"), ("flight_roll", "double"),
    ("focal_mm", "double"), ("focal35_mm", "double"), ("width", "int"), ("height", "int"),
    ("make", "string"), ("model", "string"),
    ("utm_x", "double"), ("utm_y", "double"), ("utm_epsg", "int"),
    ("fx", "double"), ("fy", "double"), ("cx", "double"), ("cy", "double"),
    ("intrinsics", "string"),
    ("rtk", "int"), ("rtk_std_lat", "double"), ("rtk_std_lon", "double"),
    ("rtk_std_hgt", "double"),
    ("warnings", "string"),
)

# footprints: one polygon per photo; the paper method adds its calibrated basis.
FOOTPRINT_FIELDS = (
    ("photo", "string"), ("time", "datetime"), ("method", "string"), ("gsd_cm", "double"),
    ("area_m2", "double"), ("abs_alt", "double"), ("rel_alt", "double"), ("yaw", "double"),
    ("pitch", "double"), ("roll", "double"), ("flags", "string"),
    ("cam_x", "double"), ("cam_y", "double"), ("cam_z", "double"), ("path", "string"),
)
PAPER_BASIS_FIELDS = tuple((name, "double") for name in (
    "x0", "y0", "gamma_rad", "theta_rad", "psi_rad", "tx_rad", "ty_rad",
    "a11", "a12", "a13", "a21", "a22", "a23", "a31", "a32", "a33"))

# pixelstoground and the photo dock's saved points: one ground point per pixel.
GROUND_POINT_FIELDS = (
    ("photo", "string"), ("col", "double"), ("row", "double"), ("x", "double"),
    ("y", "double"), ("z", "double"), ("lat", "double"), ("lon", "double"),
    ("range_m", "double"), ("method", "string"), ("flags", "string"))

# Error bars (README "Error bars"), after the fields above in the outputs
# of pixelstoground, footprints and groundtopixel.
GROUND_POINT_ERROR_FIELDS = (
    ("err_h95_m", "double"), ("err_major_m", "double"), ("err_minor_m", "double"),
    ("err_azimuth_deg", "double"), ("err_z95_m", "double"))
FOOTPRINT_ERROR_FIELDS = (("err_h95_max_m", "double"),)
PIXEL_ERROR_FIELDS = (("err_px95", "double"),)

# groundtopixel: one row per ground point and photo.
PIXEL_FIELDS = (("photo", "string"), ("col", "double"), ("row", "double"),
                ("range_m", "double"), ("visible", "bool"))


def make_fields(spec) -> QgsFields:
    """QgsFields from ``[(name, "double"|"int"|"string"|"datetime"|"bool"), ...]``."""
    fields = QgsFields()
    for name, kind in spec:
        fields.append(QgsField(name, FIELD_TYPES[kind]))
    return fields


def find_field(fields, name: str) -> int:
    """Index of a field by case-insensitive name, or -1."""
    for i, f in enumerate(fields):
        if f.name().lower() == name:
            return i
    return -1


def finite_or_none(value):
    """``value``, or None (NULL) for a float that is NaN or infinite: no
    layer ever gets a number that is not one."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def finite_or_none_list(values) -> list:
    """``finite_or_none`` of an array's values at once, as a list for a
    layer's attributes: None (NULL) where a float is NaN or infinite (other
    dtypes, e.g. object arrays of texts, as they are)."""
    values = np.asarray(values)
    out = values.astype(object)
    if values.dtype.kind == "f":
        out[~np.isfinite(values)] = None
    return out.tolist()


def finite_geometry(geometry) -> bool:
    """Whether every coordinate of ``geometry`` is a finite number."""
    for vertex in geometry.vertices():
        if not (math.isfinite(vertex.x()) and math.isfinite(vertex.y())):
            return False
        if vertex.is3D() and not math.isfinite(vertex.z()):
            return False
    return True


def qdatetime(iso):
    """A QDateTime of an ISO 8601 text, or None (NULL) when absent or invalid."""
    if not iso:
        return None
    value = QDateTime.fromString(iso, Qt.DateFormat.ISODateWithMs)
    return value if value.isValid() else None


def number(value):
    """A finite float from an attribute value (number or text), else None."""
    if value is None:
        return None
    if hasattr(value, "isNull") and value.isNull():
        return None
    try:
        result = float(value.strip()) if isinstance(value, str) else float(value)
    except (TypeError, ValueError):  # user text
        return None
    return result if math.isfinite(result) else None
