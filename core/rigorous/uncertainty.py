"""Error bars of ground points: linear error propagation through the exact
rigorous model.

A pixel's ground point G is where the ray of the pixel, from the camera
centre C, meets the ground.  It depends on

- the shared parameters of a calibration (``adjustment.NAMES``: boresight,
  focal scale, position offset, principal point, k1, level tilt, gimbal
  follow, time offset), with the covariance the fit estimated — or, where a
  parameter was not fitted, its a-priori σ;
- the photo's own attitude and position errors (the adjustment's random
  effects: a small rotation in the grid frame about east, north and up,
  and a shift east, north, up), σ from the calibration or a-priori by
  metadata class (``metadata_sigma``);
- the pixel (col, row; σ ``pixel_sigma_px``);
- the ground's height (σ ``ground_sigma_m``) along the surface's normal.

With u = (x, y, 1) the undistorted normalised image point, w = R·u the ray
(grid frame, not unit) and n the ground's normal (−∂z/∂x, −∂z/∂y, 1) at G
(``(0, 0, 1)`` on a plane), G = C + t·w meets n·(G − G₀) = 0, and to first
order

    δG = (I − w·nᵀ / (n·w)) · (δC + t·δw) + w / (n·w) · δh,

δw = R·δu for the interior (δu from the undistortion's Jacobian), [δφ]×·w
for a small grid-frame rotation δφ on the left of R (level tilt, gimbal
follow times the body lean β, the photo's own rotation) and R·[δω]×·u for
the boresight on its right.  The projector is the slope term: as the ray
grazes the ground, n·w → 0 and the error grows; below ``GRAZING_MIN_DEG``,
or where the propagated error along the ray is no longer small against the
range (``MAX_RELATIVE_RANGE_ERROR``: a linear bar would lie), there is no
error bar (NaN, flagged).

Summaries (``summarise``): the 95 % horizontal radius from the full 2 × 2
covariance (the radius of the circle holding 95 % of the bivariate normal,
not 2.45 σ of one axis), the 95 % ellipse's semi-axes and the azimuth of its
major axis, and the 95 % vertical error (1.96 σ).
"""

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Optional

import numpy as np

from ..geometry import camera, terrain
from . import adjustment, projection, statistics
from .adjustment import NAMES

# Columns of the Jacobian: the shared parameters (NAMES), the photo's own
# errors, the pixel, the ground height.
PHOTO_NAMES = ("photo_east_rad", "photo_north_rad", "photo_up_rad",
               "photo_east_m", "photo_north_m", "photo_up_m")
COLUMNS = NAMES + PHOTO_NAMES + ("col_px", "row_px", "ground_m")
_P = len(NAMES)
_E = _P + len(PHOTO_NAMES)
_PIXEL = _E
_GROUND = _E + 2
_INDEX = {name: i for i, name in enumerate(COLUMNS)}
# Columns by how the ray or the camera moves (see ``ground_jacobian``).
_INTERIOR = [_INDEX[n] for n in ("focal_scale", "principal_col_px", "principal_row_px",
                                 "col_px", "row_px", "k1_delta")]
_BORESIGHT = [_INDEX[n] for n in ("boresight_x_rad", "boresight_y_rad", "boresight_z_rad")]
_GRID = [_INDEX[n] for n in ("level_east_rad", "level_north_rad", "gimbal_follow",
                             "photo_east_rad", "photo_north_rad", "photo_up_rad")]
_SHIFT = [_INDEX[n] for n in ("offset_east_m", "offset_north_m", "offset_up_m",
                              "time_offset_s", "photo_east_m", "photo_north_m", "photo_up_m")]


@lru_cache(maxsize=256)
def _motion(flight_yaw, flight_pitch, flight_roll, speed_ned, convergence_deg):
    """(body lean β, velocity) of a photo in the grid frame
    (``projection.body_tilts``, ``projection.velocities``), by its metadata
    values: a photo's footprint and its pixels ask for them again and again."""
    meta = _Motion(flight_yaw, flight_pitch, flight_roll, speed_ned)
    return (projection.body_tilts([meta], [convergence_deg])[0],
            projection.velocities([meta], [convergence_deg])[0])


@dataclass(frozen=True)
class _Motion:
    """The metadata ``_motion`` reads."""

    flight_yaw: Optional[float]
    flight_pitch: Optional[float]
    flight_roll: Optional[float]
    speed_ned: Optional[tuple]


def _skew(a) -> np.ndarray:
    """[a]×, the matrix of the cross product a × ·."""
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


_SKEW_AXES = np.stack([_skew(axis) for axis in np.eye(3)])

DEFAULT_PIXEL_SIGMA_PX = 0.5  # a pixel picked by eye on a sharp image
DEFAULT_DEM_SIGMA_M = 1.0     # see README "Error bars": set it to your DEM's accuracy

# No error bar where the ray meets the ground at less than this angle, or
# where its propagated range error exceeds this fraction of the range: a
# linear bar there is not a bar (the intersection is too curved).
GRAZING_MIN_DEG = 1.0
MAX_RELATIVE_RANGE_ERROR = 0.2

FLAG_GRAZING = "no error bar: the ray grazes the ground"
FLAG_NONLINEAR = "no error bar: error too large for the linear model (near the horizon)"
FLAG_SLOPE = "no error bar: the DEM's slope is unknown there"

LEVEL = statistics.LEVEL
CHI2_2_95 = statistics.CHI2_95[2]      # the 95 % ellipse: λ·χ²₂(0.95)
Z_95 = 1.959964                       # two-sided 95 % of a normal

# -- a-priori σ by metadata class ---------------------------------------------
# Where each figure comes from is written beside it (README "Error bars"
# repeats them).  None was fitted to DirectGeo's test data.
DEG = math.radians(1.0)
# The photo's own attitude (grid frame: tilt about east, about north,
# heading): the class of MEMS attitude and heading reference systems a
# drone carries — datasheets of VectorNav VN-100 and Xsens MTi-3 give
# 0.5° roll/pitch (dynamic) and 1–2° magnetic heading; DJI's fuse GNSS
# velocity into the heading, so the lower end, 1.0°.
PHOTO_ATTITUDE_SIGMA_RAD = (0.5 * DEG, 0.5 * DEG, 1.0 * DEG)
# The camera's misalignment to what the gimbal reports (boresight, per
# camera axis): no manufacturer states one; assumed 0.3° (a factory-levelled
# gimbal; the misalignments bundle adjustments report for DJI cameras are a
# few tenths of a degree).  Judgement, not a specification.
BORESIGHT_SIGMA_RAD = 0.3 * DEG
# Positions.  RTK fixed: the standard deviations the drone writes
# (RtkStdLon/Lat/Hgt), never below adjustment.RTK_MIN_SIGMA_M.  GNSS without
# RTK: u-blox NEO-M8 datasheet, 2.5 m CEP horizontal → σ = 2.5 / 1.1774 =
# 2.1 m per axis; vertical 1.7 times that (GPS SPS Performance Standard
# 2008: 9 m horizontal, 15 m vertical at 95 %) → 3.6 m.
GNSS_HORIZONTAL_SIGMA_M = 2.1
GNSS_VERTICAL_SIGMA_M = 3.6
# A GNSS position error's variances east, north, up.
GNSS_VARIANCES_M2 = np.square([GNSS_HORIZONTAL_SIGMA_M, GNSS_HORIZONTAL_SIGMA_M,
                               GNSS_VERTICAL_SIGMA_M])
# An RTK fix is centimetres from its base, but the flight is only as far
# from the ground's frame as its base is: a mobile base set up on an
# unsurveyed point takes its own single-point fix (DJI D-RTK 2
# specifications: 1.5 m RMS horizontal → 1.06 m per axis, 3.0 m RMS
# vertical), and a base or network in a plate-fixed national frame is off
# a global (ITRF/WGS 84) DEM by the plate's drift since the frame's epoch
# (ETRS89: 2.5 cm a year since 1989).  The metadata cannot say which: the
# base's specification is the flight's common position error (a calibration
# on references in the ground's frame measures it).
RTK_FRAME_HORIZONTAL_SIGMA_M = 1.5 / math.sqrt(2.0)
RTK_FRAME_VERTICAL_SIGMA_M = 3.0
# The camera's height above the take-off ground (the metadata plane's
# Z = absolute − relative altitude: a bias of the absolute altitude moves
# both and cancels): DJI's hovering accuracy, vertical ±0.5 m with GNSS
# positioning (Phantom 4 Pro / Mavic 2 specifications), taken as 1 σ.
RELATIVE_ALTITUDE_SIGMA_M = 0.5
# Interior orientation by its source (core.geometry.camera.SOURCE_*):
# (focal scale σ, principal point σ px, k1 σ).
#  dewarp: DJI's factory calibration (DewarpData); assumed 0.3 % focal,
#    5 px, 0.002 — the size of the refinements bundle adjustment software
#    makes to factory-calibrated cameras (judgement);
#  calibrated: CalibratedFocalLength / OpticalCenter without a lens: 0.5 %,
#    10 px, and k1 0.01 (a lens whose distortion is corrected in camera
#    leaves about that);
#  focal_plane: EXIF focal × focal-plane resolution: the focal is written
#    to 0.1 mm or rounded to the lens's nominal value: 1 %, 20 px, 0.01;
#  focal35: FocalLengthIn35mmFormat is an integer (±0.5 mm on 24 mm: a
#    uniform ±2.1 %, σ 1.2 %) and its frame convention (diagonal, crop) is
#    the maker's: 2.5 %, 20 px, 0.01.  The principal point of a camera
#    without calibration data is within about 0.5 % of the image
#    diagonal of its centre (20 px on 4000 × 3000).
INTERIOR_SIGMA = {
    camera.SOURCE_DEWARP: (0.003, 5.0, 0.002),
    camera.SOURCE_CALIBRATED: (0.005, 10.0, 0.01),
    camera.SOURCE_FOCAL_PLANE: (0.01, 20.0, 0.01),
    camera.SOURCE_FOCAL35: (0.025, 20.0, 0.01),
}
# The flight biases' priors are the adjustment's (PRIOR_SIGMA: the attitude
# reference levelled to 0.5°, the gimbal following up to 5 % of the lean,
# 0.1 s of latency).  Without a calibration the level tilt is part of the
# photo's attitude σ above (an attitude reference's error), not added twice.


@dataclass(frozen=True)
class ErrorModel:
    """The errors one photo's ground points are propagated from.

    ``parameter_cov`` (len(NAMES), len(NAMES)) in the parameters' physical
    units (rad, focal fraction, m, px, k1, fraction, s) — the shared
    parameters' covariance; ``photo_sigma`` (6,) the σ of the photo's own
    errors (rad about east, north, up; m east, north, up) and
    ``photo_dof`` (3,) the degrees of freedom each of their variance
    components — the tilt (east and north), the heading, the position — was
    estimated with (``math.inf``: known, e.g. a-priori σ), each component's
    variance widened by ``widening_factor`` of its own degrees of freedom
    (the tilt's and the heading's σ are estimated apart, from a few photos
    each: one pooled count would overstate what each is known to);
    ``pixel_sigma_px``;
    ``ground_sigma_m`` the σ of the ground's height; ``source`` says where
    the σ came from ("calibration" or "metadata")."""

    parameter_cov: np.ndarray
    photo_sigma: np.ndarray
    photo_dof: tuple = (math.inf, math.inf, math.inf)
    pixel_sigma_px: float = DEFAULT_PIXEL_SIGMA_PX
    ground_sigma_m: float = 0.0
    source: str = "metadata"

    def input_cov(self) -> np.ndarray:
        """The covariance of all Jacobian columns (COLUMNS), (K, K)."""
        k = len(COLUMNS)
        cov = np.zeros((k, k))
        cov[:_P, :_P] = self.parameter_cov
        tilt, heading, position = (widening_factor(v) for v in self.photo_dof)
        widening = np.array([tilt, tilt, heading, position, position, position])
        cov[_P:_E, _P:_E] = np.diag(np.square(self.photo_sigma) * widening)
        cov[_PIXEL, _PIXEL] = cov[_PIXEL + 1, _PIXEL + 1] = self.pixel_sigma_px ** 2
        cov[_GROUND, _GROUND] = self.ground_sigma_m ** 2
        return cov


def interior_sigma(source: str):
    """(focal scale σ, principal point σ px, k1 σ) of an interior source."""
    return INTERIOR_SIGMA.get(source, INTERIOR_SIGMA[camera.SOURCE_FOCAL35])


def prior_parameter_sigma(meta, interior_source: str, on_metadata_plane: bool,
                          level_tilt: bool) -> np.ndarray:
    """The a-priori σ (len(NAMES),) of the shared parameters for a photo of
    this metadata class: what a parameter no calibration determined may be
    off by.  The position offset is the flight's common GNSS error — for an
    RTK fix its base's (RTK_FRAME_*_SIGMA_M); without RTK half the GNSS's
    variance (a GNSS error is one error, split between the flight's common
    part and the photo's own: metadata_error_model); on the metadata plane
    its vertical part cancels (the plane moves with the camera)."""
    focal, principal, k1 = interior_sigma(interior_source)
    rtk = meta.rtk_flag == adjustment.RTK_FIXED
    common = 1.0 / math.sqrt(2.0)  # the common part's share of a GNSS σ
    horizontal = RTK_FRAME_HORIZONTAL_SIGMA_M if rtk else GNSS_HORIZONTAL_SIGMA_M * common
    vertical = 0.0 if on_metadata_plane else (
        RTK_FRAME_VERTICAL_SIGMA_M if rtk else GNSS_VERTICAL_SIGMA_M * common)
    values = {"boresight_x_rad": BORESIGHT_SIGMA_RAD, "boresight_y_rad": BORESIGHT_SIGMA_RAD,
              "boresight_z_rad": BORESIGHT_SIGMA_RAD, "focal_scale": focal,
              "offset_east_m": horizontal, "offset_north_m": horizontal,
              "offset_up_m": vertical, "principal_col_px": principal,
              "principal_row_px": principal, "k1_delta": k1}
    sigma = np.array([values.get(name, 0.0) for name in NAMES])
    prior = np.where(np.isfinite(adjustment.PRIOR_SIGMA), adjustment.PRIOR_SIGMA, 0.0)
    flight = np.isfinite(adjustment.PRIOR_SIGMA)
    if not level_tilt:
        prior[[NAMES.index("level_east_rad"), NAMES.index("level_north_rad")]] = 0.0
    return np.where(flight, prior, sigma)


def metadata_photo_sigma(meta, on_metadata_plane: bool) -> np.ndarray:
    """The a-priori σ (6,) of a photo's own attitude and position errors
    by its metadata class: an RTK fix's reported σ, else the GNSS's noise
    (the flight's common GNSS error is the position offset's, so half the
    variance each); on the metadata plane the vertical is the relative
    altitude's."""
    if meta.rtk_flag == adjustment.RTK_FIXED:
        position = adjustment.position_prior([meta])[0]
    else:
        position = np.array([GNSS_HORIZONTAL_SIGMA_M] * 2 + [GNSS_VERTICAL_SIGMA_M])
    if on_metadata_plane:
        position = np.array([position[0], position[1], RELATIVE_ALTITUDE_SIGMA_M])
    return np.concatenate([PHOTO_ATTITUDE_SIGMA_RAD, position])


def metadata_error_model(meta, interior_source: str, on_metadata_plane: bool,
                         pixel_sigma_px: float = DEFAULT_PIXEL_SIGMA_PX,
                         ground_sigma_m: float = 0.0) -> ErrorModel:
    """The error model of a photo mapped from its metadata alone."""
    sigma = prior_parameter_sigma(meta, interior_source, on_metadata_plane, level_tilt=False)
    photo = metadata_photo_sigma(meta, on_metadata_plane)
    if meta.rtk_flag != adjustment.RTK_FIXED:
        # GNSS errors are one error, split between the flight's common part
        # (the offset: prior_parameter_sigma) and the photo's own: half the
        # variance each.  (On the metadata plane the vertical is the
        # relative altitude's, the photo's own alone.)
        split = np.array([True, True, not on_metadata_plane])
        photo[3:] = np.where(split, photo[3:] / math.sqrt(2.0), photo[3:])
    return ErrorModel(np.diag(sigma ** 2), photo, (math.inf,) * 3, pixel_sigma_px,
                      ground_sigma_m, "metadata")


def calibration_error_model(meta, doc: dict, interior_source: str, on_metadata_plane: bool,
                            pixel_sigma_px: float = DEFAULT_PIXEL_SIGMA_PX,
                            ground_sigma_m: float = 0.0) -> ErrorModel:
    """The error model of a photo under a rigorous calibration document
    that carries its uncertainty (``uncertainty_doc``); a document without
    it (written before version 3) gives ``metadata_error_model``.

    Fitted parameters take the fit's covariance (correlations kept);
    parameters held fixed take the σ the fit gave them before it held them
    (``held_sigma``: a flight bias found not significant) or else their
    a-priori σ.  The photo's own σ are the fit's estimates for a photo of
    its kind (attitude σ; position σ of the photos whose GNSS was estimated,
    an RTK fix's reported σ), their variance widened by
    ``photo_widening``."""
    unc = doc.get("uncertainty")
    if not unc:
        return metadata_error_model(meta, interior_source, on_metadata_plane, pixel_sigma_px,
                                    ground_sigma_m)
    sigma = prior_parameter_sigma(meta, interior_source, on_metadata_plane, level_tilt=True)
    flat = ~np.isfinite(adjustment.PRIOR_SIGMA)
    for name, value in unc.get("held_sigma", {}).items():
        if name in NAMES:
            k = NAMES.index(name)
            # A flight bias's σ was fitted against its prior already; a
            # parameter without one in the fit (an offset, held because the
            # references showed none clearly or did not determine it)
            # combines what the data said with the a-priori σ (zero stays
            # zero: an error that cancels, the vertical on the metadata
            # plane).
            if not flat[k]:
                sigma[k] = float(value)
            elif sigma[k] > 0.0:
                sigma[k] = 1.0 / math.sqrt(1.0 / max(float(value), 1e-12) ** 2
                                           + 1.0 / sigma[k] ** 2)
    names = list(unc["covariance"]["names"])
    idx = [NAMES.index(n) for n in names]
    # A held parameter off by h leaves the fitted ones off by K·h (the fit
    # absorbed part of it: adjustment.held_sensitivity): its error is the
    # combination T·h, T = 1 on itself and −K on the fitted ones.
    transfer = np.diag(np.ones(len(NAMES)))
    held = unc.get("held_sensitivity")
    if held and held["names"] and idx:
        h_idx = [NAMES.index(n) for n in held["names"]]
        transfer[np.ix_(idx, h_idx)] = -np.asarray(held["matrix"], dtype=float).reshape(
            len(idx), len(h_idx))
    fitted = np.zeros(len(NAMES), dtype=bool)
    fitted[idx] = True
    sigma = np.where(fitted, 0.0, sigma)
    cov = transfer @ np.diag(sigma ** 2) @ transfer.T
    cov[np.ix_(idx, idx)] += np.asarray(unc["covariance"]["matrix"], dtype=float)
    photo = unc["photo_sigma"]
    attitude = np.asarray(photo["attitude_rad"], dtype=float)
    # The tilt is one variance component (the attitude reference's roll and
    # pitch errors are of one kind — the sources give one σ for both — and a
    # gimbal's heading turns them into east and north alike): the two axes'
    # estimates pooled, their degrees of freedom added.  Files without the
    # split (``tilt_dof``, ``heading_dof``) give the pooled ``attitude_dof``
    # to each.
    tilt = math.sqrt(0.5 * (attitude[0] ** 2 + attitude[1] ** 2))
    attitude = np.array([tilt, tilt, attitude[2]])
    pooled = _dof(photo.get("attitude_dof"))
    tilt_dof, heading_dof = (pooled if math.isinf(pooled) or photo.get(key) is None
                             else _dof(photo[key]) for key in ("tilt_dof", "heading_dof"))
    if meta.rtk_flag == adjustment.RTK_FIXED or photo.get("position_m") is None:
        position = metadata_photo_sigma(meta, False)[3:]
        position_dof = math.inf
    else:
        position = np.asarray(photo["position_m"], dtype=float)
        position_dof = _dof(photo.get("position_dof"))
    if on_metadata_plane:
        position = np.array([position[0], position[1], RELATIVE_ALTITUDE_SIGMA_M])
    return ErrorModel(cov, np.concatenate([attitude, position]),
                      (tilt_dof, heading_dof, position_dof), pixel_sigma_px, ground_sigma_m,
                      "calibration")


def _dof(value) -> float:
    return math.inf if value is None else float(value)


def widening_factor(dof: float) -> float:
    """The factor on the variance of errors whose σ was estimated with
    ``dof`` degrees of freedom, so that a 95 % region holds 95 %: the ratio
    of the F bound the calibration's tests use, 2·F(2, ν), to χ²₂ (1 for
    a known σ; the bound is infinite below one degree of freedom, where the
    factor is capped at that of one)."""
    if math.isinf(dof):
        return 1.0
    return statistics.wald_bound(2, max(dof, 1.0)) / CHI2_2_95


# -- the propagation -----------------------------------------------------------
def ground_normals(surface, points) -> np.ndarray:
    """The ground's upward normals (N, 3), (−∂z/∂x, −∂z/∂y, 1) on a height
    surface (a DEM's from central differences over one cell), the plane's
    axis on a vertical plane; NaN where a DEM's slope is unknown."""
    points = np.atleast_2d(points)
    n = np.zeros(points.shape)
    if isinstance(surface, terrain.VerticalPlane):
        n[:, surface.axis] = 1.0
        return n
    n[:, 2] = 1.0
    if isinstance(surface, terrain.Dem):
        x, y = points[:, 0], points[:, 1]
        hx, hy = 0.5 * surface.dx, 0.5 * surface.dy
        n[:, 0] = -(surface.height(x + hx, y) - surface.height(x - hx, y)) / (2 * hx)
        n[:, 1] = -(surface.height(x, y + hy) - surface.height(x, y - hy)) / (2 * hy)
    return n


@dataclass
class Propagation:
    """Ground points of pixels with their Jacobians and covariances.

    ``points`` (N, 3), ``ok`` (N,) the ray met the ground; ``jacobian`` (N,
    3, len(COLUMNS)) ∂G/∂(COLUMNS) (None unless asked for); ``cov`` (N, 3, 3) NaN where there is no
    error bar; ``flags`` (N,) object, None or the reason."""

    points: np.ndarray
    ok: np.ndarray
    jacobian: np.ndarray
    cov: np.ndarray
    flags: np.ndarray


def _interior_derivatives(intr, correction, x, y, xd, yd) -> np.ndarray:
    """∂(x, y)/∂(focal scale, principal col, principal row, col, row, k1)
    (N, 2, 6) of pixels whose distorted normalised coordinates are (xd, yd)
    and undistorted (x, y) (camera frame: x right, y down, z forward; the
    principal point's columns in pixels of ``correction.reference_size``):
    d(xd, yd) by each, with −(x, y)·r² by k1 (at fixed xd, yd), through the
    undistortion's Jacobian, the inverse of the distortion's at (x, y)."""
    r2 = x * x + y * y
    k1, k2, k3, p1, p2 = intr.k1, intr.k2, intr.k3, intr.p1, intr.p2
    radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3))
    dradial = k1 + r2 * (2.0 * k2 + 3.0 * k3 * r2)
    j11 = radial + 2.0 * x * x * dradial + 2.0 * p1 * y + 6.0 * p2 * x
    j12 = 2.0 * x * y * dradial + 2.0 * p1 * x + 2.0 * p2 * y
    j22 = radial + 2.0 * y * y * dradial + 6.0 * p1 * y + 2.0 * p2 * x
    det = j11 * j22 - j12 * j12
    n = len(r2)
    inv = np.empty((n, 2, 2))
    inv[:, 0, 0], inv[:, 0, 1], inv[:, 1, 0], inv[:, 1, 1] = j22, -j12, -j12, j11
    inv /= det[:, None, None]
    s1 = correction.focal_scale
    ref = correction.reference_size
    scale_col = intr.width / ref[0] if ref else 1.0
    scale_row = intr.height / ref[1] if ref else 1.0
    dd = np.zeros((n, 2, 6))
    dd[:, 0, 0], dd[:, 1, 0] = -xd / s1, -yd / s1
    dd[:, 0, 1] = -scale_col / intr.fx
    dd[:, 1, 2] = -scale_row / intr.fy
    dd[:, 0, 3] = 1.0 / intr.fx
    dd[:, 1, 4] = 1.0 / intr.fy
    dd[:, 0, 5], dd[:, 1, 5] = -x * r2, -y * r2
    return inv @ dd


def ground_jacobian(model: projection.PhotoModel, correction: projection.Correction, meta,
                    col, row, surface, max_range_m=terrain.DEFAULT_MAX_RANGE_M,
                    known_points=None):
    """(points, ok, jacobian (N, 3, K), sin_incidence (N,), range_m (N,))
    of pixels (col, row) of the photo ``model`` (made from ``meta`` and
    ``correction``) on ``surface``; see the module docstring.  With
    ``known_points`` (N, 3), the pixels' ground points already known (their
    pixels projected from them), the ground is the level plane through each.
    Rays that miss, pixels beyond the lens model and rays along the ground
    give NaN or infinite columns, quietly: the callers flag them."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        return _ground_jacobian(model, correction, meta, col, row, surface, max_range_m,
                                known_points)


def _ground_jacobian(model, correction, meta, col, row, surface, max_range_m, known_points):
    col = np.ravel(np.asarray(col, dtype=float))
    row = np.ravel(np.asarray(row, dtype=float))
    intr = model.intrinsics
    R = model.R_enu_from_cam
    if known_points is None:
        points, ok, rng = projection.pixel_to_ground(model, col, row, surface, max_range_m)
    else:
        points = np.atleast_2d(np.asarray(known_points, dtype=float))
        ok = np.all(np.isfinite(points), axis=1) & np.isfinite(col) & np.isfinite(row)
        rng = np.linalg.norm(points - model.position, axis=1)
        surface = terrain.Plane(0.0)  # level: only its normal is used
    n_pts = len(col)
    xd = (col - intr.cx) / intr.fx
    yd = (row - intr.cy) / intr.fy
    x, y = camera.undistort(intr, xd, yd)
    u = np.empty((n_pts, 3))
    u[:, 0], u[:, 1], u[:, 2] = x, y, 1.0
    w = u @ R.T
    normal = ground_normals(surface, np.where(ok[:, None], points, 0.0))
    nw = np.einsum("ni,ni->n", normal, w)
    t = np.einsum("ni,ni->n", points - model.position, w) / np.einsum("ni,ni->n", w, w)
    sin_incidence = np.abs(nw) / (np.linalg.norm(normal, axis=1) * np.linalg.norm(w, axis=1))
    # dw/d(column) before the projector: (N, 3, K) as a camera shift (dC,
    # the same for every pixel) and a ray change (dw).
    dw = np.zeros((n_pts, 3, len(COLUMNS)))
    dw[:, :, _INTERIOR] = np.einsum("ij,njk->nik", R[:, :2],
                                    _interior_derivatives(intr, correction, x, y, xd, yd))
    # The boresight (camera frame, right of R): R·[e_i]×·u; the grid-frame
    # rotations (left of R): [a]×·w with a an axis or the body lean β.
    beta, velocity = _motion(meta.flight_yaw, meta.flight_pitch, meta.flight_roll,
                             meta.speed_ned, model.convergence_deg)
    dw[:, :, _BORESIGHT] = np.einsum("kij,nj->nik", R @ _SKEW_AXES, u)
    grid = np.concatenate([_SKEW_AXES[:2], _skew(beta)[None], _SKEW_AXES])
    dw[:, :, _GRID] = np.einsum("kij,nj->nik", grid, w)
    shift = np.zeros((3, len(COLUMNS)))
    shift[:, _SHIFT] = np.column_stack([np.eye(3), velocity, np.eye(3)])
    dC = shift[None]
    # (I − w·nᵀ/(n·w))·v for every column v of dC + t·dw.
    jac = dC + t[:, None, None] * dw
    jac -= (w / nw[:, None])[:, :, None] * np.einsum("ni,nik->nk", normal, jac)[:, None, :]
    jac[:, :, _GROUND] = w / nw[:, None]
    return points, ok, jac, sin_incidence, rng


# Pixels propagated at once: the Jacobians of a chunk (K columns of 3 × 8
# bytes each) stay within a few tens of megabytes.
CHUNK = 16384


def propagate(model, correction, meta, errors: ErrorModel, col, row, surface,
              max_range_m=terrain.DEFAULT_MAX_RANGE_M, keep_jacobian: bool = True) -> Propagation:
    """Ground points of pixels and their covariances under ``errors``;
    where the ray misses, grazes the ground or the error is beyond the
    linear model, the covariance is NaN and ``flags`` says why.  The
    Jacobians are kept only with ``keep_jacobian`` (they are large)."""
    col = np.ravel(np.asarray(col, dtype=float))
    row = np.ravel(np.asarray(row, dtype=float))
    cov_in = errors.input_cov()
    parts = []
    for start in range(0, max(len(col), 1), CHUNK):
        part = slice(start, start + CHUNK)
        points, ok, jac, sin_incidence, rng = ground_jacobian(
            model, correction, meta, col[part], row[part], surface, max_range_m)
        jac = np.where(ok[:, None, None] & np.isfinite(jac), jac, 0.0)
        with np.errstate(over="ignore", invalid="ignore"):
            cov = (jac @ cov_in) @ np.swapaxes(jac, 1, 2)
        parts.append((points, ok, jac if keep_jacobian else None, sin_incidence, rng, cov))
    points, ok, jac, sin_incidence, rng, cov = parts[0] if len(parts) == 1 else (
        None if p[0] is None else np.concatenate(p) for p in zip(*parts))
    flags = np.full(len(ok), None, dtype=object)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        slope_unknown, grazing, nonlinear, overflow = _without_bars(
            ok, points - model.position, rng, sin_incidence, cov)
    flags[slope_unknown] = FLAG_SLOPE
    flags[grazing] = FLAG_GRAZING
    flags[nonlinear] = FLAG_NONLINEAR
    flags[overflow & (flags == None)] = FLAG_NONLINEAR  # noqa: E711  (elementwise)
    cov[~ok | slope_unknown | grazing | nonlinear | overflow] = np.nan
    return Propagation(points, ok, jac, cov, flags)


def _without_bars(ok, offset, rng, sin_incidence, cov):
    """Where a ray that met the ground (``ok``, (...)) gets no error bar,
    from its ground point's ``offset`` from the camera (..., 3), range,
    incidence and propagated covariance (..., 3, 3): (slope unknown,
    grazing, nonlinear — its range error beyond MAX_RELATIVE_RANGE_ERROR of
    the range —, overflow — a covariance not finite), masks of ``ok``'s
    shape."""
    unit = np.where(ok[..., None], offset / rng[..., None], 0.0)
    range_sigma = np.sqrt(np.einsum("...i,...ij,...j->...", unit, np.nan_to_num(cov), unit))
    slope_unknown = ok & ~np.isfinite(sin_incidence)
    grazing = ok & ~slope_unknown & (sin_incidence < math.sin(math.radians(GRAZING_MIN_DEG)))
    nonlinear = ok & ~slope_unknown & ~grazing & ~(range_sigma <= MAX_RELATIVE_RANGE_ERROR * rng)
    overflow = ok & ~np.all(np.isfinite(cov.reshape(ok.shape + (-1,))), axis=-1)
    return slope_unknown, grazing, nonlinear, overflow


def propagate_on_level_planes(models, correction, metas, input_covs, ground_z_m, col, row,
                              max_range_m=terrain.DEFAULT_MAX_RANGE_M) -> np.ndarray:
    """``propagate``'s covariances (N, P, 3, 3) of the same pixels (col,
    row) (P,) of N photos of one camera (``models`` sharing one
    ``Intrinsics`` and ``correction``, made from ``metas``), each on its own
    level plane z = ``ground_z_m`` (N,), under the input covariances
    ``input_covs`` (N, K, K) (``ErrorModel.input_cov``): NaN where
    ``propagate`` gives none.  The same arithmetic as ``_ground_jacobian``
    and ``propagate`` photo by photo, as arrays over the photos — the pixel's
    undistortion and its Jacobian once for all — so each photo's result is
    that of ``propagate`` to rounding (tests/test_footprints_batch.py); a
    footprint's outline of a thousand photos costs what a few photos did."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        return _propagate_on_level_planes(models, correction, metas, input_covs, ground_z_m,
                                          col, row, max_range_m)


def _propagate_on_level_planes(models, correction, metas, input_covs, ground_z_m, col, row,
                               max_range_m):
    col = np.ravel(np.asarray(col, dtype=float))
    row = np.ravel(np.asarray(row, dtype=float))
    intr = models[0].intrinsics
    n_photos, n_pts = len(models), len(col)
    R = np.stack([m.R_enu_from_cam for m in models])              # (N, 3, 3)
    position = np.stack([m.position for m in models])             # (N, 3)
    z_m = np.asarray(ground_z_m, dtype=float)
    # The pixels' undistorted image points: as projection._cast_on_plane and
    # _ground_jacobian make them (the same call, so the same numbers).
    xd = (col - intr.cx) / intr.fx
    yd = (row - intr.cy) / intr.fy
    x, y = camera.undistort(intr, xd, yd, use_table=False)
    u = np.column_stack([x, y, np.ones(n_pts)])                   # (P, 3)
    # The ground points (projection._cast_on_plane): unit rays, plane hit.
    inv_norm = 1.0 / np.sqrt(x * x + y * y + 1.0)
    unit_rays = np.einsum("nkj,pj->npk", R, u) * inv_norm[None, :, None]
    dz = unit_rays[..., 2]
    rng = (z_m[:, None] - position[:, None, 2]) / dz
    ok = (dz < -1e-12) & (rng >= 0.0) & (rng <= max_range_m)
    rng = np.where(ok, rng, np.nan)
    points = position[:, None, :] + unit_rays * rng[..., None]   # (N, P, 3)
    # _ground_jacobian on a level plane: the normal is (0, 0, 1).
    w = np.einsum("nkj,pj->npk", R, u)                            # R·u, (N, P, 3)
    nw = w[..., 2]
    offset = points - position[:, None, :]
    t = np.einsum("npi,npi->np", offset, w) / np.einsum("npi,npi->np", w, w)
    sin_incidence = np.abs(nw) / np.linalg.norm(w, axis=-1)
    k = len(COLUMNS)
    dw = np.zeros((n_photos, n_pts, 3, k))
    dw[..., _INTERIOR] = R[:, None, :, :2] @ _interior_derivatives(
        intr, correction, x, y, xd, yd)[None]
    dw[..., _BORESIGHT] = R[:, None] @ np.einsum("kij,pj->pik", _SKEW_AXES, u)[None]
    motion = [_motion(m.flight_yaw, m.flight_pitch, m.flight_roll, m.speed_ned,
                      model.convergence_deg) for m, model in zip(metas, models)]
    # [a]×·w for the grid-frame axes a (east, north, the body lean β, east,
    # north, up), written out as cross products.
    beta = np.array([b for b, _ in motion])[:, None, :]
    w0, w1, w2 = w[..., 0], w[..., 1], w[..., 2]
    zero = np.zeros_like(w0)
    lean = np.stack([beta[..., 1] * w2 - beta[..., 2] * w1, beta[..., 2] * w0 - beta[..., 0] * w2,
                     beta[..., 0] * w1 - beta[..., 1] * w0], -1)
    east = np.stack([zero, -w2, w1], -1)
    north = np.stack([w2, zero, -w0], -1)
    dw[..., _GRID] = np.stack([east, north, lean, east, north, np.stack([-w1, w0, zero], -1)],
                              -1)
    shift = np.zeros((n_photos, 3, k))
    shift[:, :, _SHIFT] = np.eye(3)[None, :, [0, 1, 2, 0, 0, 1, 2]]
    shift[:, :, _SHIFT[3]] = [velocity for _, velocity in motion]
    # (I − w·nᵀ/(n·w))·v for every column v of dC + t·dw (n = (0, 0, 1)).
    jac = shift[:, None] + t[..., None, None] * dw
    jac -= (w / nw[..., None])[..., None] * jac[..., 2, None, :]
    jac[..., _GROUND] = w / nw[..., None]
    # propagate: the covariance, then no bar where the linear one would lie.
    jac = np.where(ok[..., None, None] & np.isfinite(jac), jac, 0.0)
    cov = (jac @ np.asarray(input_covs, dtype=float)[:, None]) @ np.swapaxes(jac, -1, -2)
    slope_unknown, grazing, nonlinear, overflow = _without_bars(ok, offset, rng, sin_incidence,
                                                                cov)
    cov[~ok | slope_unknown | grazing | nonlinear | overflow] = np.nan
    return cov


# -- summaries -----------------------------------------------------------------
@dataclass
class ErrorSummary:
    """95 % figures of ground covariances (N,), NaN where there is none:
    ``h95_m`` the radius of the circle holding 95 % of the horizontal
    error, ``major_m``/``minor_m`` the semi-axes of the 95 % error ellipse
    (√(χ²₂(0.95)·λ)), ``azimuth_deg`` its major axis clockwise from grid
    north in [0, 180), ``z95_m`` the 95 % vertical error (1.96 σ)."""

    h95_m: np.ndarray
    major_m: np.ndarray
    minor_m: np.ndarray
    azimuth_deg: np.ndarray
    z95_m: np.ndarray


def circular_quantile(var_major, var_minor):
    """The radius r with P(|X| ≤ r) = 95 % for X ~ N(0, diag(var_major,
    var_minor)) (arrays, var_major ≥ var_minor ≥ 0): √var_major times a
    function of the ratio var_minor/var_major, interpolated in a table of
    ``exact_circular_quantile`` (to 1e-6 relative)."""
    lam1 = np.maximum(np.asarray(var_major, dtype=float), 0.0)
    lam2 = np.maximum(np.asarray(var_minor, dtype=float), 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.minimum(np.where(lam1 > 0, lam2 / lam1, 1.0), 1.0)
    nodes, values = _quantile_table()
    return np.sqrt(lam1) * np.interp(np.sqrt(ratio), nodes, values)


@lru_cache(maxsize=1)
def _quantile_table(count: int = 1025):
    """r95 / √λ₁ at √(λ₂/λ₁) = 0 … 1 (a smooth function of it)."""
    nodes = np.linspace(0.0, 1.0, count)
    return nodes, exact_circular_quantile(np.ones(count), nodes ** 2)


def exact_circular_quantile(var_major, var_minor, p: float = LEVEL, nodes: int = 48):
    """The radius r with P(|X| ≤ r) = ``p`` for X ~ N(0, diag(var_major,
    var_minor)) (arrays).  In polar form P = mean over θ of
    1 − exp(−r² / (2·a(θ))), a(θ) = λ₁cos²θ + λ₂sin²θ (|X|²/a(θ) is χ²₂ along
    a direction), averaged by the midpoint rule on a quarter turn (periodic
    and smooth: exponentially accurate), solved for r by bisection between
    the one-axis bound 1.96 √λ₁ and the circular 2.45 √λ₁."""
    lam1 = np.asarray(var_major, dtype=float)
    lam2 = np.asarray(var_minor, dtype=float)
    theta = (np.arange(nodes) + 0.5) * (0.5 * math.pi / nodes)
    a = lam1[..., None] * np.cos(theta) ** 2 + lam2[..., None] * np.sin(theta) ** 2
    a = np.maximum(a, 1e-300)
    lo = Z_95 * np.sqrt(lam1) * 0.999
    hi = math.sqrt(CHI2_2_95) * np.sqrt(lam1) * 1.001
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        prob = np.mean(1.0 - np.exp(-(mid * mid)[..., None] / (2.0 * a)), axis=-1)
        below = prob < p
        lo = np.where(below, mid, lo)
        hi = np.where(below, hi, mid)
    return 0.5 * (lo + hi)


def summarise(cov) -> ErrorSummary:
    """The 95 % figures of covariances (N, 3, 3) or horizontal (N, 2, 2)."""
    cov = np.asarray(cov, dtype=float)
    good = np.all(np.isfinite(cov.reshape(len(cov), -1)), axis=1)
    # The 2 × 2 eigenvalues in closed form; the major axis at
    # φ = ½·atan2(2·c_en, c_ee − c_nn) from east, so at 90° − φ from north.
    a = np.where(good, cov[:, 0, 0], 0.0)
    b = np.where(good, cov[:, 0, 1], 0.0)
    c = np.where(good, cov[:, 1, 1], 0.0)
    mean = 0.5 * (a + c)
    half = np.hypot(0.5 * (a - c), b)
    lam1, lam2 = np.maximum(mean + half, 0.0), np.maximum(mean - half, 0.0)
    azimuth = (90.0 - 0.5 * np.degrees(np.arctan2(2.0 * b, a - c))) % 180.0
    nan = np.where(good, 1.0, np.nan)
    z95 = Z_95 * np.sqrt(np.maximum(np.where(good, cov[:, 2, 2], 0.0), 0.0)) \
        if cov.shape[1] == 3 else np.full(len(cov), np.nan)
    return ErrorSummary(h95_m=circular_quantile(lam1, lam2) * nan,
                        major_m=np.sqrt(CHI2_2_95 * lam1) * nan,
                        minor_m=np.sqrt(CHI2_2_95 * lam2) * nan,
                        azimuth_deg=azimuth * nan, z95_m=z95 * nan)


def pixel_cov_of_ground_points(model, correction, meta, errors: ErrorModel, col, row, points,
                               height_sigma_m: Optional[np.ndarray] = None):
    """Covariances (N, 2, 2; px²) of the pixels (col, row) where fixed
    ground points are seen: a point's pixel moves with the camera's errors
    so that its ray still meets the point, δpix = −A⁻¹·B·δθ with A the
    ground's horizontal change by pixel and B by the other errors; the
    point's own height error (σ ``height_sigma_m`` (N,), e.g. the DEM's
    when its height came from it; None: exact) enters as the ground's.
    NaN where the pixel's ray has no error bar."""
    _, ok, jac, sin_incidence, _ = ground_jacobian(model, correction, meta, col, row, None,
                                                   known_points=points)
    cov_in = errors.input_cov()
    cov_in[_PIXEL:, :] = 0.0  # the pixel is what is sought; the point's height is its own
    cov_in[:, _PIXEL:] = 0.0
    n = len(ok)
    ground = np.zeros(n) if height_sigma_m is None else np.broadcast_to(
        np.asarray(height_sigma_m, dtype=float), (n,))
    a = jac[:, :2, _PIXEL:_PIXEL + 2]
    b = jac[:, :2, :]
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        det = a[:, 0, 0] * a[:, 1, 1] - a[:, 0, 1] * a[:, 1, 0]
        a_inv = np.stack([np.stack([a[:, 1, 1], -a[:, 0, 1]], -1),
                          np.stack([-a[:, 1, 0], a[:, 0, 0]], -1)], -2) / det[:, None, None]
        m = -np.einsum("nij,njk->nik", a_inv, b)
        cov = np.einsum("nik,kl,njl->nij", m, cov_in, m)
        cov += (ground ** 2)[:, None, None] * m[:, :, _GROUND, None] * m[:, None, :, _GROUND]
    bad = ~ok | ~(sin_incidence >= math.sin(math.radians(GRAZING_MIN_DEG))) \
        | ~np.all(np.isfinite(cov.reshape(n, -1)), axis=1)
    cov[bad] = np.nan
    return cov


def uncertainty_doc(solution_cov_phys: np.ndarray, free_names, held_sigma: dict,
                    photo_sigma: np.ndarray, estimate_position: np.ndarray, used: np.ndarray,
                    attitude_dof: float, position_dof: float, held_names=(),
                    sensitivity: Optional[np.ndarray] = None,
                    attitude_split=(math.inf, math.inf)) -> dict:
    """What the calibration file stores for propagation (version 3):
    ``covariance`` of the fitted parameters (``names`` as ``free``, matrix in
    physical units), ``held_sigma`` (σ of held flight biases the fit
    informed), ``held_sensitivity`` (``adjustment.held_sensitivity``: rows
    the fitted parameters, columns ``names`` the held ones), ``photo_sigma``
    (the photos' own attitude σ, rad; the estimated GNSS position σ, m, or
    None when every photo had an RTK fix; the degrees of freedom of each,
    None for known, and the attitude's split into the tilt's and the
    heading's, ``attitude_split`` = adjustment.attitude_dof_split).

    The photos' σ are the calibration's REML estimates with the a-priori σ
    counted as adjustment.PRIOR_DOF photos — the adjustment's own a-priori
    (0.3°, 0.3°, 0.5°; 1 m), which keep its tests' power; for the error bars
    that one photo's worth is this module's sourced a-priori instead
    (PHOTO_ATTITUDE_SIGMA_RAD, the GNSS's own part): σ² + ν₀·(σ₁² − σ₀²) /
    (ν₀ + n), n the photos (components) the estimate came from."""
    estimated = estimate_position & used
    n_used = int(used.sum())
    attitude = photo_sigma[used][0, :3] ** 2 + adjustment.PRIOR_DOF * (
        np.square(PHOTO_ATTITUDE_SIGMA_RAD) - np.square(adjustment.ATTITUDE_PRIOR_RAD)) \
        / (adjustment.PRIOR_DOF + n_used)
    position = None
    if estimated.any():
        own = GNSS_VARIANCES_M2.mean() / 2.0
        prior = 3 * adjustment.PRIOR_DOF
        position = photo_sigma[estimated][0, 3:] ** 2 + prior * (
            own - adjustment.GPS_PRIOR_M ** 2) / (prior + 3 * int(estimated.sum()))
        # The fit has one σ for the three axes; GNSS errs more in height
        # than across (the sources' ratio, GNSS_VERTICAL / GNSS_HORIZONTAL):
        # the same mean variance, shared out in that ratio.
        position = position * (GNSS_VARIANCES_M2 / GNSS_VARIANCES_M2.mean())
        position = np.sqrt(np.maximum(position, adjustment.GPS_BOUNDS_M[0] ** 2))
    attitude = np.sqrt(np.maximum(attitude, adjustment.ATTITUDE_BOUNDS_RAD[0] ** 2))
    held_names = list(held_names)
    k = np.zeros((len(free_names), len(held_names))) if sensitivity is None else sensitivity
    return {
        "covariance": {"names": list(free_names),
                       "matrix": (0.5 * (solution_cov_phys + solution_cov_phys.T)).tolist()},
        "held_sigma": {k: float(v) for k, v in held_sigma.items()},
        "held_sensitivity": {"names": held_names, "matrix": np.asarray(k).tolist()},
        "photo_sigma": {
            "attitude_rad": [float(v) for v in attitude],
            "attitude_dof": None if math.isinf(attitude_dof) else float(attitude_dof),
            "tilt_dof": None if math.isinf(attitude_split[0]) else float(attitude_split[0]),
            "heading_dof": None if math.isinf(attitude_split[1]) else float(attitude_split[1]),
            "position_m": None if position is None else [float(v) for v in position],
            "position_dof": None if position is None or math.isinf(position_dof)
            else float(position_dof)},
    }
