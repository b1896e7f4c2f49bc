"""Formulas (6)–(9) of the paper method: pixel → ground given one known
ground coordinate, and the calibrated footprint P' of step V."""

import numpy as np

from ..geometry import geodesy
from .calibrated_basis import CalibratedBasis


def pixel_directions(A, x_o, y_o, s_x, s_y, col, row):
    """The ray of pixel (col, row): ``A(α')·[x', y', −f']ᵀ`` with
    ``x' = (col − y_o)/s_y``, ``y' = (row − x_o)/s_x``, f' = 1 (formulas
    (6)–(9)); broadcasting → (..., 3)."""
    x_n = (np.asarray(col, dtype=float) - y_o) / s_y
    y_n = (np.asarray(row, dtype=float) - x_o) / s_x
    return A[..., :, 0] * x_n[..., None] + A[..., :, 1] * y_n[..., None] - A[..., :, 2]


def pixel_to_ground(cb: CalibratedBasis, col, row, known: str = "Z", value=None):
    """Ground X, Y, Z (UTM metres, arrays of the broadcast shape of col, row)
    of pixels given one known ground coordinate: ``known`` "Z" (formula (9);
    ``value`` defaults to the ground plane Z = Z_S − Z'_S), "X" (formula (7))
    or "Y" (formula (8)).  ``value`` may be an array (broadcast).

    Pixels are DirectGeo's (col, row) from the top-left corner.  The paper
    writes ``x' = (x − x_o)/s_x``, ``y' = (y − y_o)/s_y`` with x the row; its
    worked example (points A, B of the test photo) reproduces only when the
    first coordinate is the **column**, normalised by the principal-point
    coordinate and size of that axis: ``x' = (col − y_o)/s_y``,
    ``y' = (row − x_o)/s_x``.  So the paper's pixel (x, y) is (col, row) = (x, y),
    used as is (no half-pixel shift: the paper subtracts x_o, a corner-origin
    coordinate, from it directly).

    The ray is ``v = A(α')·[x', y', −f']ᵀ``; the point is ``R_S + t·v`` with t
    fixed by the known coordinate, e.g. ``X = X_S + (Z − Z_S)·v_X/v_Z``.  The
    printed (7)–(9) subtract the second term (``X = X_S − (Z − Z_S)·…``); that
    sign reflects the result through the camera's nadir point and puts A, B
    10 m from the printed answers, while the ray form reproduces them to 1 mm
    and agrees with formula (6) read with Z_S as the height above the ground.
    """
    direction = pixel_directions(cb.A, cb.x0_px, cb.y0_px, cb.s_x_px, cb.s_y_px, col, row)
    axis = {"X": 0, "Y": 1, "Z": 2}.get(known)
    if axis is None:
        # programming error: callers pass "X", "Y" or "Z" (core.mapping maps KNOWN to them)
        raise ValueError("known must be 'X', 'Y' or 'Z', not %r" % (known,))
    if value is None:
        if known != "Z":
            # programming error: core.mapping refuses a known X or Y without a finite value
            raise ValueError("a known %s needs its value" % known)
        value = cb.ground_z_m
    camera = cb.camera_utm
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (np.asarray(value, dtype=float) - camera[axis]) / direction[..., axis]
    point = camera + t[..., None] * direction
    return point[..., 0], point[..., 1], point[..., 2]


def ground_to_lonlat(cb: CalibratedBasis, x_utm, y_utm):
    """``(φ, λ) = K⁻¹(X, Y, n_z)``: UTM of the basis' zone to WGS 84
    (lon_deg, lat_deg), through ``core.geodesy``."""
    return geodesy.utm_to_lonlat(x_utm, y_utm, cb.epsg)


def corner_pixels(s_x, s_y):
    """(col, row) of the image's outer corners in the order TL, BL, BR, TR,
    broadcasting over sizes: (..., 4) each."""
    s_x, s_y = np.asarray(s_x, dtype=float), np.asarray(s_y, dtype=float)
    zero = np.zeros_like(s_x)
    cols = np.stack([zero, zero, s_y, s_y], -1)
    rows = np.stack([zero, s_x, s_x, zero], -1)
    return cols, rows


def footprint(cb: CalibratedBasis) -> np.ndarray:
    """The calibrated polygon P' (step V): the image corners on the ground
    plane Z = D by formula (9), (4, 3) X, Y, Z, in the order TL, BL, BR, TR of
    the image as stored (the labels of the paper's Fig. 2; Table 3 lists its
    polygons in another order, see ``calibrate``).

    The corners projected are the outer pixel corners, (col, row) = (0, 0),
    (0, s_x), (s_y, s_x), (s_y, 0).  The paper's matrix coordinates
    (1, 1), (s_x, 1), (s_x, s_y), (1, s_y) are 1-based indices in (row, col)
    order; read with the first coordinate as the column (the reading that
    reproduces the worked example) they would not be corners at all, so the
    labels are kept and the coordinates are those of the corners they name.
    Formula (4) compares corner j of this polygon with vertex j of the
    reference polygon (after ``reference_order`` / ``best_corner_order``).
    """
    cols, rows = corner_pixels(cb.s_x_px, cb.s_y_px)
    return np.stack(pixel_to_ground(cb, cols, rows), -1)
