"""The "paper" method: Richter & Chuklin (2024), "Algorithm for calibration of
photogrammetric parameters for calculating three-dimensional coordinates of
image points", reproduced as published, formula by formula.

The method is not a physical camera model (non-square normalised pixels, roll
about the vertical, a principal point derived from the tilt); DirectGeo keeps
it because it reproduces the paper's numbers.  Where the printed text is
ambiguous or contradicts its own tables, the reading that reproduces the
tables is used and stated in the docstring of the function that applies it.

Steps (the paper's numbering):

- I, II  metadata → *primary basis* (Table 2): ``primary_basis``.
- III    *views* ``v = {d, s, c}`` re-interpret the metadata angles; keep those
  whose principal ray meets the ground inside the first reference polygon:
  ``enumerate_views``, ``corrected_angles``, ``search_views``.
- IV     keep the views that pass for every training sample: ``search_views``.
- V      *calibrated basis* per view: principal point (formula (5)), fields of
  view (formula (1), else the grid search of formula (4)):
  ``principal_point``, ``calibrated_basis``, ``search_fields_of_view``,
  ``calibrate``.
- VI     any other photo of the same camera: ``calibrated_basis`` with the
  chosen view, then ``pixel_to_ground`` (formulas (7)–(9)).

Conventions used throughout:

- Angle arrays are ordered **(γ, ϑ, ψ) = (yaw, pitch, roll)**, radians — the
  order the paper's tables print.  The paper's α = (ψ, ϑ, γ) of step II is only
  the order of the factors of A (``rotation_matrix``).
- Ground frame: UTM easting X, northing Y (metres) of the photo's zone, Z the
  height of the metadata (metres).  The ground is the plane
  ``Z = D = Z_S − Z'_S`` (absolute minus relative altitude).
- Pixels: DirectGeo's ``(col, row)``, col to the right, row down, continuous
  coordinates from the top-left *corner* of the image (see ``core.camera``).
  The paper's text names the row axis x (size ``s_x`` = image height) and the
  column axis y (size ``s_y`` = width); its principal point ``(x_o, y_o)``
  keeps those names here (``x_o`` along rows, ``y_o`` along columns), i.e. it
  is the pixel ``(col, row) = (y_o, x_o)``.
- Reference polygons: (4, 2) arrays of UTM X, Y of the image corners.

Modules, by step: ``basis`` (I–II), ``views`` (III–IV), ``calibrated_basis``
(V, formula (5); VI), ``ground`` (formulas (6)–(9), the footprint) and
``calibration`` (V: corner orders, formula (4), the choice of the view).
Their public names are gathered here.  The package uses ``core.geometry``
only.
"""

from .basis import (
    FULL_FRAME_HALF_HEIGHT_MM,
    FULL_FRAME_HALF_WIDTH_MM,
    PrimaryBasis,
    fields_of_view_rad,
    missing_field,
    primary_basis,
    principal_direction,
    rotation_matrix,
    ty_from_tx,
)
from .calibrated_basis import CalibratedBasis, calibrated_basis, principal_point
from .calibration import (
    CORNERS_AUTO,
    CORNERS_TL_BL_BR_TR,
    CORNERS_TL_TR_BR_BL,
    T_X_GRID_RAD,
    PaperCalibration,
    best_corner_order,
    calibrate,
    corner_orderings,
    reference_order,
    search_fields_of_view,
)
from .ground import corner_pixels, footprint, ground_to_lonlat, pixel_to_ground
from .views import (
    D_VALUES_PAPER,
    D_VALUES_TABLE6,
    DIRECTION_TOLERANCE,
    PAPER_VIEW_4,
    View,
    Views,
    corrected_angles,
    enumerate_views,
    parse_view,
    points_in_polygons,
    principal_ground_points,
    search_views,
    view_angles,
)

__all__ = [
    "CORNERS_AUTO", "CORNERS_TL_BL_BR_TR", "CORNERS_TL_TR_BR_BL", "CalibratedBasis",
    "DIRECTION_TOLERANCE", "D_VALUES_PAPER", "D_VALUES_TABLE6", "FULL_FRAME_HALF_HEIGHT_MM",
    "FULL_FRAME_HALF_WIDTH_MM", "PAPER_VIEW_4", "PaperCalibration", "PrimaryBasis", "T_X_GRID_RAD",
    "View", "Views", "best_corner_order", "calibrate", "calibrated_basis", "corner_orderings",
    "corner_pixels", "corrected_angles", "enumerate_views", "fields_of_view_rad", "footprint",
    "ground_to_lonlat", "missing_field", "parse_view", "pixel_to_ground", "points_in_polygons",
    "primary_basis", "principal_direction", "principal_ground_points", "principal_point",
    "reference_order", "rotation_matrix", "search_fields_of_view", "search_views", "ty_from_tx",
    "view_angles",
]
