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
"""

from dataclasses import dataclass
import itertools
import math
import re
from typing import Optional, Sequence, Tuple

import numpy as np

from . import geodesy

# Half height and half width of the 36 × 24 mm full frame that the 35 mm
# equivalent focal length refers to (formula (1)).
FULL_FRAME_HALF_HEIGHT_MM = 12.0
FULL_FRAME_HALF_WIDTH_MM = 18.0

# Step III: the "right angle" offsets d_k.  The paper prints nine values,
# −2π … 2π; Table 6 only comes out with the seven values −3π/2 … 3π/2
# (see ``search_views``).
D_VALUES_PAPER = tuple(k * math.pi / 2.0 for k in range(-4, 5))
D_VALUES_TABLE6 = tuple(k * math.pi / 2.0 for k in range(-3, 4))

# Step V: the grid of formula (4) when formula (1) cannot be used:
# t_x from 1° to 45° in steps of 0.1°.
T_X_GRID_RAD = np.radians(np.arange(10, 451) / 10.0)

# Two ray directions are "the same" (step III de-duplication) when their
# unit-vector components agree to this: it absorbs the 1e-16 noise of
# different angle sums that are equal modulo 2π, and nothing else (counts are
# the same from 1e-12 to 1e-6).
DIRECTION_TOLERANCE = 1e-9

# Corner conventions of a reference polygon, all of the image as stored
# (DirectGeo pixels): "TL,BL,BR,TR" is the order of the paper's Fig. 2 and of
# ``footprint``; "TL,TR,BR,BL" the other winding; "auto" fits the order to the
# predicted footprint per polygon (``best_corner_order``).
CORNERS_TL_BL_BR_TR = "TL,BL,BR,TR"
CORNERS_TL_TR_BR_BL = "TL,TR,BR,BL"
CORNERS_AUTO = "auto"
_CONVENTION_TO_TL_BL_BR_TR = {
    CORNERS_TL_BL_BR_TR: (0, 1, 2, 3),
    CORNERS_TL_TR_BR_BL: (0, 3, 2, 1),
}


# --------------------------------------------------------------------------
# Step II: fields of view and the rotation matrix
# --------------------------------------------------------------------------

def fields_of_view_rad(focal35_mm):
    """Fields of view ``(t_x, t_y)`` (radians) as Table 5 tabulates them:
    ``t_x = atan(12 / f_m)``, ``t_y = atan(18 / f_m)``, f_m the 35 mm
    equivalent focal length in mm (0.4636476, 0.6435011 for 24 mm).

    Formula (1) as printed, ``t_x ≈ 2·atan(h'/(2f))``, ``t_y ≈ atan(w'/(2f))``
    with ``h' = h/f'``, ``f' = f/f_m``, does not give these numbers.  Reading
    f' as the crop factor ``f_m/f`` (as the text calls it) makes ``h'``, ``w'``
    the real sensor size and ``h'/(2f) = 12/f_m``, ``w'/(2f) = 18/f_m``; the
    table then holds ``atan`` of those for both angles, i.e. the printed t_y
    and the printed t_x *without* its factor 2: half the full vertical and
    horizontal angles, although Table 2 calls them full angles.  Formula (5)
    uses these values as the angle of its rays from the optical axis.
    Vectorised.
    """
    focal35 = np.asarray(focal35_mm, dtype=float)
    return (np.arctan(FULL_FRAME_HALF_HEIGHT_MM / focal35),
            np.arctan(FULL_FRAME_HALF_WIDTH_MM / focal35))


def ty_from_tx(tx_rad):
    """Step V: ``t_y = 2·atan(1.5·tan(t_x / 2))``, the paper's link between
    the two angles when they are searched (formula (4)): the 2 : 3 frame of
    full angles.  The pair Table 5 tabulates does not satisfy it (it has
    ``tan t_y = 1.5·tan t_x``; this formula maps 0.4636 to 0.6806, not
    0.6435); the grid search is the paper's and uses it as printed.
    Vectorised."""
    return 2.0 * np.arctan(1.5 * np.tan(0.5 * np.asarray(tx_rad, dtype=float)))


def _rot_z(angle_rad):
    """A1 and A3 of step II: ``[[c, −s, 0], [s, c, 0], [0, 0, 1]]``."""
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    zero, one = np.zeros_like(c), np.ones_like(c)
    return np.stack([np.stack([c, -s, zero], -1),
                     np.stack([s, c, zero], -1),
                     np.stack([zero, zero, one], -1)], -2)


def _rot_2(angle_rad):
    """A2 of step II: ``[[c, 0, −s], [0, 1, 0], [s, 0, c]]``."""
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    zero, one = np.zeros_like(c), np.ones_like(c)
    return np.stack([np.stack([c, zero, -s], -1),
                     np.stack([zero, one, zero], -1),
                     np.stack([s, zero, c], -1)], -2)


def rotation_matrix(angles_rad):
    """Step II, parameter 9: ``A(α) = A1(α1)·A2(α2)·A3(α3)`` with the paper's
    ``α = (ψ, ϑ, γ)``: a z–y–z sequence, roll ψ and yaw γ both about z.

    ``angles_rad`` is ordered (γ, ϑ, ψ) like every angle array of this module,
    so the result is ``A1(ψ)·A2(ϑ)·A3(γ)`` (reproduces Table 5 row 9 and,
    with corrected angles, Tables 7 and 8).  Vectorised over leading axes:
    (..., 3) → (..., 3, 3).  A maps camera-frame vectors to the ground frame.
    """
    angles = np.asarray(angles_rad, dtype=float)
    yaw, pitch, roll = angles[..., 0], angles[..., 1], angles[..., 2]
    return _rot_z(roll) @ _rot_2(pitch) @ _rot_z(yaw)


def principal_direction(angles_rad):
    """The principal ray ``A(α)·[0, 0, 1]ᵀ`` of formula (2) without building A:
    ``(−cos ψ·sin ϑ, −sin ψ·sin ϑ, cos ϑ)`` (A3 leaves the z axis alone).
    Angles (..., 3) ordered (γ, ϑ, ψ) → unit vectors (..., 3), ground frame."""
    angles = np.asarray(angles_rad, dtype=float)
    pitch, roll = angles[..., 1], angles[..., 2]
    sin_pitch = np.sin(pitch)
    return np.stack([-np.cos(roll) * sin_pitch, -np.sin(roll) * sin_pitch, np.cos(pitch)], -1)


# --------------------------------------------------------------------------
# Step II: the primary basis
# --------------------------------------------------------------------------

class _Station:
    """What a basis says of the camera station (Table 2, rows 4–5)."""

    @property
    def ground_z_m(self) -> float:
        """D = Z_S − Z'_S: the ground plane of step III and the default known
        Z of formula (9)."""
        return self.z_m - self.rel_alt_m

    @property
    def camera_utm(self) -> np.ndarray:
        """R_S = (X_S, Y_S, Z_S) of formula (2)."""
        return np.array([self.x_utm, self.y_utm, self.z_m])


@dataclass(frozen=True, eq=False)
class PrimaryBasis(_Station):
    """Primary basis B of one photo (step II, Table 2).

    ``x0_px, y0_px``: principal point, (0, 0) until step V.  ``s_x_px``:
    image height (rows), ``s_y_px``: width (columns).  ``lat_deg, lon_deg``:
    camera position, WGS 84.  ``x_utm, y_utm``: X_S, Y_S in ``epsg`` (UTM zone
    ``zone``); ``z_m``: Z_S, absolute altitude; ``rel_alt_m``: Z'_S.
    ``focal_m``: f (metres), informative only — the model normalises it to
    f' = 1.  ``angles_rad``: (γ, ϑ, ψ), metadata yaw, pitch, roll in radians.
    ``t_x_rad, t_y_rad``: fields of view of formula (1), None without a 35 mm
    equivalent focal length (then step V searches them).  ``A``: rotation
    matrix of the metadata angles.
    """

    photo: str
    x0_px: float
    y0_px: float
    s_x_px: int
    s_y_px: int
    lat_deg: float
    lon_deg: float
    x_utm: float
    y_utm: float
    z_m: float
    rel_alt_m: float
    focal_m: Optional[float]
    angles_rad: np.ndarray
    t_x_rad: Optional[float]
    t_y_rad: Optional[float]
    A: np.ndarray
    epsg: int
    zone: int

    @classmethod
    def from_values(cls, *, lat_deg, lon_deg, abs_alt_m, rel_alt_m, yaw_deg, pitch_deg,
                    roll_deg, width_px, height_px, focal_mm=None, focal35_mm=None,
                    epsg=None, photo=""):
        """A primary basis from plain numbers (angles in degrees, as DJI
        writes them).  ``epsg`` defaults to the UTM zone of the position;
        X_S, Y_S come from ``core.geodesy`` (they reproduce Table 5)."""
        if epsg is None:
            epsg = geodesy.utm_epsg(lon_deg, lat_deg)
        x_utm, y_utm = geodesy.lonlat_to_utm(lon_deg, lat_deg, epsg)
        angles = np.radians([yaw_deg, pitch_deg, roll_deg])
        t_x = t_y = None
        if focal35_mm is not None:
            t_x, t_y = (float(t) for t in fields_of_view_rad(focal35_mm))
        return cls(photo=photo, x0_px=0.0, y0_px=0.0, s_x_px=int(height_px),
                   s_y_px=int(width_px), lat_deg=float(lat_deg), lon_deg=float(lon_deg),
                   x_utm=float(x_utm), y_utm=float(y_utm), z_m=float(abs_alt_m),
                   rel_alt_m=float(rel_alt_m),
                   focal_m=None if focal_mm is None else focal_mm / 1000.0,
                   angles_rad=angles, t_x_rad=t_x, t_y_rad=t_y, A=rotation_matrix(angles),
                   epsg=int(epsg), zone=int(epsg) % 100)


def primary_basis(meta, epsg: Optional[int] = None) -> PrimaryBasis:
    """Steps I–II for one ``core.metadata.PhotoMetadata``: height → s_x,
    width → s_y, focal_mm → f, focal35_mm → t_x, t_y (formula (1)).

    ``epsg`` forces a UTM zone (default: the photo's own).  Raises
    ``ValueError`` naming the first missing field the model needs; a missing
    focal length only leaves f (or t_x, t_y) unset.
    """
    needed = ("lat", "lon", "abs_alt", "rel_alt", "yaw", "pitch", "roll", "width", "height")
    for name in needed:
        if getattr(meta, name) is None:
            raise ValueError("%s: missing %s (needed by the paper method)" % (meta.photo, name))
    return PrimaryBasis.from_values(
        lat_deg=meta.lat, lon_deg=meta.lon, abs_alt_m=meta.abs_alt, rel_alt_m=meta.rel_alt,
        yaw_deg=meta.yaw, pitch_deg=meta.pitch, roll_deg=meta.roll, width_px=meta.width,
        height_px=meta.height, focal_mm=meta.focal_mm, focal35_mm=meta.focal35_mm,
        epsg=epsg, photo=meta.photo)


# --------------------------------------------------------------------------
# Step III: views
# --------------------------------------------------------------------------

def _format_half_pi(value_rad: float) -> str:
    k = int(round(value_rad / (math.pi / 2.0)))
    if k == 0:
        return "0"
    num, den = (k // 2, "") if k % 2 == 0 else (k, "/2")
    return "%sπ%s" % ({1: "", -1: "-"}.get(num, str(num)), den)


@dataclass(frozen=True)
class View:
    """One view ``v = {d, s, c}`` (step III): offsets ``d_rad`` (multiples of
    π/2), signs ``s`` (±1), angle order ``c`` (a permutation of 0, 1, 2,
    zero-based as Table 6 prints it).  Indices refer to the angle array
    (γ, ϑ, ψ)."""

    d_rad: Tuple[float, float, float]
    s: Tuple[int, int, int]
    c: Tuple[int, int, int]

    def __str__(self):
        return "d=(%s) s=(%s) c=(%s)" % (", ".join(_format_half_pi(d) for d in self.d_rad),
                                         ", ".join("%d" % v for v in self.s),
                                         ", ".join("%d" % v for v in self.c))


# Table 6, view 4: the view the paper keeps for the camera of its data set.
PAPER_VIEW_4 = View(d_rad=(-math.pi / 2.0, -3 * math.pi / 2.0, -3 * math.pi / 2.0),
                    s=(-1, -1, -1), c=(1, 0, 2))


@dataclass(frozen=True, eq=False)
class Views:
    """N views as arrays: ``d_rad`` (N, 3) float, ``s`` (N, 3) int, ``c``
    (N, 3) int zero-based.  ``len(views)``; ``views[i]`` is a ``View``;
    ``views.take(index)`` a subset."""

    d_rad: np.ndarray
    s: np.ndarray
    c: np.ndarray

    def __len__(self):
        return len(self.d_rad)

    def __getitem__(self, i) -> View:
        return View(tuple(float(v) for v in self.d_rad[i]), tuple(int(v) for v in self.s[i]),
                    tuple(int(v) for v in self.c[i]))

    def take(self, index) -> "Views":
        return Views(self.d_rad[index], self.s[index], self.c[index])

    @classmethod
    def of(cls, views: Sequence[View]) -> "Views":
        return cls(np.array([v.d_rad for v in views], dtype=float).reshape(-1, 3),
                   np.array([v.s for v in views], dtype=int).reshape(-1, 3),
                   np.array([v.c for v in views], dtype=int).reshape(-1, 3))


def enumerate_views(d_values=D_VALUES_TABLE6) -> Views:
    """Every view of step III, in the order that reproduces Table 6: d outer
    (lexicographic over d_1, d_2, d_3 in the order of ``d_values``), then s
    (over −1, 1), then c inner (the six permutations, lexicographic).
    ``len(d_values)³ · 8 · 6`` views: 16464 for the seven values of Table 6,
    34992 for the paper's nine."""
    d_values = np.asarray(d_values, dtype=float)
    perms = np.array(list(itertools.permutations(range(3))))
    grid = np.indices((len(d_values),) * 3 + (2,) * 3 + (len(perms),)).reshape(7, -1).T
    return Views(d_values[grid[:, 0:3]], np.array([-1, 1])[grid[:, 3:6]], perms[grid[:, 6]])


def corrected_angles(angles_rad, d_rad, s, c):
    """Step III: ``α'_k = s_{c_k}·(α_{c_k} + d_{c_k})``, k = 1..3.

    ``angles_rad`` (M, 3) ordered (γ, ϑ, ψ); views ``d_rad``, ``s``, ``c``
    (N, 3) → (N, M, 3), again ordered (γ', ϑ', ψ').
    """
    angles = np.asarray(angles_rad, dtype=float)
    c = np.asarray(c)
    picked_d = np.take_along_axis(np.asarray(d_rad, dtype=float), c, 1)  # d_{c_k}
    picked_s = np.take_along_axis(np.asarray(s), c, 1)                  # s_{c_k}
    return picked_s[:, None, :] * (angles[:, c].transpose(1, 0, 2) + picked_d[:, None, :])


def view_angles(angles_rad, view: View) -> np.ndarray:
    """``corrected_angles`` for one basis and one view: (3,) → (3,)."""
    v = Views.of([view])
    return corrected_angles(np.asarray(angles_rad, dtype=float)[None], v.d_rad, v.s, v.c)[0, 0]


def principal_ground_points(angles_rad, camera_utm, ground_z_m):
    """Formula (2): the principal ray ``R_S + t·A(α')·[0, 0, 1]ᵀ`` meets the
    ground plane Z = D at O.  Broadcasting: angles (..., 3), camera (..., 3),
    ground Z (...) → O's X, Y (..., 2) and the ray parameter t (...).  t > 0
    means S→O has the ray's direction (the second half of condition (3));
    a horizontal ray gives non-finite values."""
    direction = principal_direction(angles_rad)
    camera = np.asarray(camera_utm, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (np.asarray(ground_z_m, dtype=float) - camera[..., 2]) / direction[..., 2]
    return camera[..., :2] + t[..., None] * direction[..., :2], t


def points_in_polygons(points_xy, polygons_xy):
    """Point in polygon (even–odd rule, any vertex order or winding).
    ``points_xy`` (..., M, 2) tested against ``polygons_xy`` (M, K, 2) →
    bool (..., M).  Non-finite points are outside."""
    x, y = points_xy[..., 0], points_xy[..., 1]
    polygons = np.asarray(polygons_xy, dtype=float)
    inside = np.zeros(x.shape, dtype=bool)
    for i in range(polygons.shape[1]):  # the edges; the points stay vectorised
        x1, y1 = polygons[:, i, 0], polygons[:, i, 1]
        x2, y2 = polygons[:, i - 1, 0], polygons[:, i - 1, 1]
        crosses = (y1 > y) != (y2 > y)
        # x left of the edge's crossing, written without dividing by y2 − y1.
        side = (x - x1) * (y2 - y1) - (x2 - x1) * (y - y1)
        inside ^= crosses & np.where(y2 > y1, side < 0.0, side > 0.0)
    return inside


def _basis_arrays(bases):
    """Angles (M, 3), cameras (M, 3) and ground heights (M,) of the bases."""
    return (np.array([b.angles_rad for b in bases], dtype=float),
            np.array([b.camera_utm for b in bases], dtype=float),
            np.array([b.ground_z_m for b in bases], dtype=float))


def _condition_3(angles_prime, cameras, ground_z, polygons, require_downward):
    """Condition (3) per view and sample: (..., M, 3) angles → bool (..., M),
    with the principal directions (..., M, 3) for the de-duplication."""
    points, t = principal_ground_points(angles_prime, cameras, ground_z)
    ok = points_in_polygons(points, polygons)
    if require_downward:
        ok &= t > 0.0
    return ok, principal_direction(angles_prime)


def search_views(bases: Sequence[PrimaryBasis], polygons_utm, d_values=D_VALUES_TABLE6,
                 require_downward: bool = False) -> Views:
    """Steps III–IV: the views that survive every training sample.

    Step III, on the first sample: for every view of ``enumerate_views``
    (all at once), the principal ray (formula (2)) meets the ground plane at
    O; the view is kept if O lies in the sample's reference polygon (point in
    polygon in UTM) — condition (3) — and if its ray direction has not been
    seen for an earlier view (directions equal to ``DIRECTION_TOLERANCE``; the
    first view in enumeration order represents them).  Step IV: the kept
    views are tested on every other sample (all views × samples at once) and
    dropped where condition (3) fails.  Returns the survivors in enumeration
    order.

    ``polygons_utm``: one (4, 2) array per basis, UTM X, Y in the basis' zone,
    any vertex order.  ``require_downward``: also demand the second half of
    condition (3), S→O along the ray (t > 0).

    Survivors on the paper's three training samples (Tables 3–5):

    - d over the seven values −3π/2 … 3π/2 (``D_VALUES_TABLE6``), without the
      downward condition: **10** views, among them the four of Table 6 in
      Table 6's order (``d`` in units of π/2, s, c):
      (−3/2, −3/2, −3/2) (−1, −1, −1) (0, 1, 2) [Table 6 no. 1];
      (−3/2, −3/2, −3/2) (−1, −1, −1) (1, 0, 2) [no. 2];
      (−3/2, −3/2, −3/2) (−1, −1, −1) (2, 0, 1);
      (−3/2, −3/2, −3/2) (−1, −1, 1) (1, 0, 2);
      (−3/2, −3/2, −3/2) (1, −1, −1) (2, 0, 1);
      (−3/2, −3/2, 0) (−1, −1, −1) (0, 2, 1) [no. 3];
      (−1/2, −3/2, −3/2) (−1, −1, −1) (1, 0, 2) [no. 4];
      (−1/2, −3/2, −3/2) (−1, −1, −1) (2, 0, 1);
      (−1/2, −3/2, −3/2) (−1, −1, 1) (1, 0, 2);
      (−1/2, −3/2, −3/2) (1, −1, −1) (2, 0, 1).
    - d over the paper's nine values −2π … 2π (``D_VALUES_PAPER``): also 10
      views, with the same ten ray directions on the first sample, but each
      represented by a view enumerated earlier (with −2π offsets), so none of
      Table 6's views is listed; e.g. Table 6 no. 4's direction is represented
      by d = (−1/2, −2, −2)·π, s = (−1, −1, −1), c = (2, 0, 1), whose ray on
      sample 3 differs from no. 4's by 1.5e-5.
    - With ``require_downward``: 0 views for either d set (under Table 6's
      views sample 3, yaw +90.5°, roll 0°, looks up: Table 7's B³ has
      a33 = +0.99996).
    - For comparison, de-duplicating by the directions of *all* samples
      together (not the paper's step III) would leave 50 views (12 with the
      downward condition), for either d set.

    Without the downward condition 8624 of the 16464 views pass condition (3)
    on each sample — every view whose ray is near vertical — so the samples
    barely discriminate; the de-duplication does the selecting.  It merges
    more than equivalent views: A3(γ') turns the camera about its own axis,
    so the principal ray ignores γ', and views whose footprints are rotated
    copies of each other collapse onto the first of them, as do views that
    agree on the first sample only.
    """
    if len(bases) == 0 or len(bases) != len(polygons_utm):
        raise ValueError("need one reference polygon per training sample (got %d and %d)"
                         % (len(bases), len(polygons_utm)))
    angles, cameras, ground_z = _basis_arrays(bases)
    polygons = np.array([np.asarray(p, dtype=float)[:, :2] for p in polygons_utm])
    views = enumerate_views(d_values)

    # Step III on the first sample, over every view at once.
    first = corrected_angles(angles[:1], views.d_rad, views.s, views.c)   # (N, 1, 3)
    ok, direction = _condition_3(first, cameras[:1], ground_z[:1], polygons[:1],
                                 require_downward)
    passed = np.flatnonzero(ok[:, 0])
    key = np.rint(direction[passed, 0] / DIRECTION_TOLERANCE).astype(np.int64)
    _, first_seen = np.unique(key, axis=0, return_index=True)
    kept = views.take(passed[np.sort(first_seen)])

    # Step IV on the other samples, over the kept views at once.
    if len(bases) > 1 and len(kept):
        rest = corrected_angles(angles[1:], kept.d_rad, kept.s, kept.c)   # (N', M−1, 3)
        ok, _ = _condition_3(rest, cameras[1:], ground_z[1:], polygons[1:], require_downward)
        kept = kept.take(np.flatnonzero(ok.all(axis=1)))
    return kept


# --------------------------------------------------------------------------
# Step V: principal point, calibrated basis
# --------------------------------------------------------------------------

def _ground_hits(camera, direction, ground_z):
    """X, Y (..., 2) where the line ``camera + t·direction`` meets Z = ground_z
    (a line, not a half-ray: points behind the camera count, as in the
    paper's formulas)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (ground_z - camera[..., 2]) / direction[..., 2]
    return camera[..., :2] + t[..., None] * direction[..., :2]


def _ratio_along(A, camera, ground_z, axis, t_rad):
    """Formula (5)'s ``d_1/(d_1 + d_2)`` for the rays ``∓sin t`` along camera
    ``axis`` (0 or 1) plus ``cos t`` along z; broadcasting over leading axes
    of A (..., 3, 3), camera (..., 3), ground_z (...) and t_rad (...)."""
    t = np.asarray(t_rad, dtype=float)[..., None]
    centre = _ground_hits(camera, A[..., :, 2], ground_z)
    lateral = A[..., :, axis] * np.sin(t)
    axial = A[..., :, 2] * np.cos(t)
    d1 = np.linalg.norm(_ground_hits(camera, axial - lateral, ground_z) - centre, axis=-1)
    d2 = np.linalg.norm(_ground_hits(camera, axial + lateral, ground_z) - centre, axis=-1)
    return d1 / (d1 + d2)


def _principal_point_arrays(A, camera, ground_z, s_x, s_y, t_x, t_y):
    """Formula (5), broadcasting; returns (x_o, y_o): see ``principal_point``."""
    x_o = s_x * _ratio_along(A, camera, ground_z, 1, t_y)
    y_o = s_y * _ratio_along(A, camera, ground_z, 0, t_x)
    return x_o, y_o


def principal_point(basis: PrimaryBasis, angles_prime_rad, t_x_rad, t_y_rad):
    """Formula (5): the principal point ``(x_o, y_o)`` for corrected angles
    α' (γ', ϑ', ψ').  ``x_o`` is along the rows (paper's x, size s_x = height),
    ``y_o`` along the columns (paper's y, size s_y = width): the DirectGeo
    pixel ``(col, row) = (y_o, x_o)``, from the top-left corner.

    ``x_o = s_x·d_1/(d_1 + d_2)`` with d_1, d_2 the ground distances from O
    (formula (2)) to the hits of the rays ``A(α')·[0, ∓sin t_y, cos t_y]ᵀ``,
    and ``y_o = s_y·d_1/(d_1 + d_2)`` with the rays
    ``A(α')·[∓sin t_x, 0, cos t_x]ᵀ``.  This reading — x_o from camera axis 1
    with t_y, y_o from camera axis 0 with t_x, the tabulated t as the full
    ray angle (not t/2 as the printed n-vectors say) — is the one that
    reproduces Tables 7 and 8 (to 1e-6 px); the printed pairing of n_x with
    x_o and of t/2 gives other numbers.  ``t_x_rad``, ``t_y_rad`` may be
    arrays (broadcast).
    """
    A = rotation_matrix(angles_prime_rad)
    return _principal_point_arrays(A, basis.camera_utm, basis.ground_z_m, basis.s_x_px,
                                   basis.s_y_px, t_x_rad, t_y_rad)


@dataclass(frozen=True, eq=False)
class CalibratedBasis(_Station):
    """Calibrated basis B' of one photo (step V; step VI for a test photo).

    What differs from the primary basis (Table 7): ``x0_px, y0_px`` the
    principal point ``(x_o, y_o)`` of formula (5) — x_o along rows, y_o along
    columns, so the DirectGeo pixel is ``(col, row) = (y0_px, x0_px)``;
    ``focal_norm`` f' = 1; ``angles_rad`` the corrected (γ', ϑ', ψ');
    ``t_x_rad, t_y_rad``; ``A`` = A(α').  The rest is the primary basis':
    sizes (``s_x_px`` height, ``s_y_px`` width), position, zone, and the
    ``view`` applied.
    """

    photo: str
    view: View
    x0_px: float
    y0_px: float
    s_x_px: int
    s_y_px: int
    lat_deg: float
    lon_deg: float
    x_utm: float
    y_utm: float
    z_m: float
    rel_alt_m: float
    focal_norm: float
    angles_rad: np.ndarray
    t_x_rad: float
    t_y_rad: float
    A: np.ndarray
    epsg: int
    zone: int

    @property
    def principal_point_colrow(self) -> Tuple[float, float]:
        return (self.y0_px, self.x0_px)


def calibrated_basis(basis: PrimaryBasis, view: View, t_x_rad: float,
                     t_y_rad: float) -> CalibratedBasis:
    """``B' = Υ(B, v)`` (step V; step VI for any other photo of the camera):
    corrected angles α' (step III), A(α'), principal point (formula (5)),
    f' = 1, the given fields of view."""
    angles = view_angles(basis.angles_rad, view)
    A = rotation_matrix(angles)
    x_o, y_o = _principal_point_arrays(A, basis.camera_utm, basis.ground_z_m, basis.s_x_px,
                                       basis.s_y_px, t_x_rad, t_y_rad)
    return CalibratedBasis(
        photo=basis.photo, view=view, x0_px=float(x_o), y0_px=float(y_o),
        s_x_px=basis.s_x_px, s_y_px=basis.s_y_px, lat_deg=basis.lat_deg,
        lon_deg=basis.lon_deg, x_utm=basis.x_utm, y_utm=basis.y_utm, z_m=basis.z_m,
        rel_alt_m=basis.rel_alt_m, focal_norm=1.0, angles_rad=angles, t_x_rad=float(t_x_rad),
        t_y_rad=float(t_y_rad), A=A, epsg=basis.epsg, zone=basis.zone)


# --------------------------------------------------------------------------
# Formulas (6)–(9): pixel → ground
# --------------------------------------------------------------------------

def _pixel_directions(A, x_o, y_o, s_x, s_y, col, row):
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
    direction = _pixel_directions(cb.A, cb.x0_px, cb.y0_px, cb.s_x_px, cb.s_y_px, col, row)
    axis = {"X": 0, "Y": 1, "Z": 2}.get(known)
    if axis is None:
        raise ValueError("known must be 'X', 'Y' or 'Z', not %r" % (known,))
    if value is None:
        if known != "Z":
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


# --------------------------------------------------------------------------
# Corner orders of the reference polygons
# --------------------------------------------------------------------------

def corner_orderings() -> np.ndarray:
    """The 8 orderings of a 4-vertex polygon: 4 cyclic rotations of the
    given winding, then 4 of the reversed one; (8, 4) indices, row 0 the
    identity."""
    forward = [[(start + k) % 4 for k in range(4)] for start in range(4)]
    backward = [[(start - k) % 4 for k in range(4)] for start in range(4)]
    return np.array(forward + backward)


def reference_order(polygon_utm, convention: str) -> np.ndarray:
    """A reference polygon given in a named corner ``convention`` rearranged
    to TL, BL, BR, TR (the order of ``footprint``): ``CORNERS_TL_BL_BR_TR``
    is kept, ``CORNERS_TL_TR_BR_BL`` swaps the 2nd and 4th vertex."""
    if convention not in _CONVENTION_TO_TL_BL_BR_TR:
        raise ValueError("unknown corner convention %r" % (convention,))
    return np.asarray(polygon_utm, dtype=float)[list(_CONVENTION_TO_TL_BL_BR_TR[convention])]


def _corner_deviations(predicted_xy, polygons_xy, auto: bool):
    """Formula (4)'s |R'_j − R_j| (metres), (..., M, 4), between predicted
    corners (..., M, 4, 2) and reference polygons (M, 4, 2), and the vertex
    order used, (..., M, 4).  With ``auto`` each polygon is reordered to the
    best of the 8 ``corner_orderings`` (smallest summed deviation) for its
    own prediction.  Both sit on the plane Z = D, so the Z terms vanish."""
    polygons = np.asarray(polygons_xy, dtype=float)
    orders = corner_orderings() if auto else corner_orderings()[:1]
    candidates = polygons[:, orders]                                     # (M, O, 4, 2)
    dev = np.linalg.norm(predicted_xy[..., None, :, :] - candidates, axis=-1)
    dev = np.where(np.isfinite(dev), dev, np.inf)                        # (..., M, O, 4)
    best = np.argmin(dev.sum(axis=-1), axis=-1)                          # (..., M)
    chosen = np.take_along_axis(dev, best[..., None, None], -2)[..., 0, :]
    return chosen, orders[best]


def best_corner_order(polygon_utm, predicted_corners):
    """The ordering of a reference polygon's 4 vertices (any start, either
    winding) that best matches a predicted footprint (4, 2+) in the order
    TL, BL, BR, TR: returns ``(order, deviation_m)``, ``polygon[order]``
    aligned with the prediction and its summed corner deviation (formula
    (4) for one sample)."""
    predicted = np.asarray(predicted_corners, dtype=float)[None, :, :2]
    dev, order = _corner_deviations(predicted, np.asarray(polygon_utm, dtype=float)[None, :, :2],
                                    auto=True)
    return order[0], float(dev[0].sum())


# --------------------------------------------------------------------------
# Step V: fields of view (formula (4)) and the calibration
# --------------------------------------------------------------------------

def _formula4_deviations(bases, polygons, views: Views, t_x, t_y, auto: bool):
    """Corner deviations (V, T, M, 4) and orders (V, T, M, 4) of every view
    (V), field-of-view pair (T) and sample (M), all at once."""
    angles, cameras, ground_z = _basis_arrays(bases)
    s_x = np.array([b.s_x_px for b in bases], dtype=float)
    s_y = np.array([b.s_y_px for b in bases], dtype=float)
    A = rotation_matrix(corrected_angles(angles, views.d_rad, views.s, views.c))[:, None]
    t_x = np.asarray(t_x, dtype=float)[None, :, None]                    # (1, T, 1)
    t_y = np.asarray(t_y, dtype=float)[None, :, None]
    x_o, y_o = _principal_point_arrays(A, cameras, ground_z, s_x, s_y, t_x, t_y)  # (V, T, M)
    cols, rows = corner_pixels(s_x, s_y)                                # (M, 4)
    direction = _pixel_directions(A[..., None, :, :], x_o[..., None], y_o[..., None],
                                  s_x[:, None], s_y[:, None], cols, rows)  # (V, T, M, 4, 3)
    corners = _ground_hits(cameras[:, None], direction, ground_z[:, None])
    return _corner_deviations(corners, polygons, auto)


def search_fields_of_view(bases, polygons_utm, view: View, corner_order: str = CORNERS_AUTO,
                          t_x_grid_rad=T_X_GRID_RAD):
    """Formula (4): ``t_x`` on the grid (default 1°…45°, step 0.1°) and
    ``t_y = ty_from_tx(t_x)`` minimising the summed corner deviations of all
    samples for one view, the whole grid at once.  Returns
    ``(t_x_rad, t_y_rad, summed_deviation_m)``; the first minimum wins.

    With f' = 1 the footprint's size does not depend on t; t only moves the
    principal point (formula (5)), so formula (4) constrains it weakly on
    near-nadir photos: on the paper's samples (Table 6 no. 1) the minimum is
    at the 45° end of the grid, 0.435 m against 0.49 m at Table 5's t."""
    polygons = _prepared_polygons(polygons_utm, corner_order)
    grid = np.asarray(t_x_grid_rad, dtype=float)
    dev, _ = _formula4_deviations(bases, polygons, Views.of([view]), grid, ty_from_tx(grid),
                                  corner_order == CORNERS_AUTO)
    cost = dev[0].sum(axis=(-1, -2))
    best = int(np.argmin(cost))
    return float(grid[best]), float(ty_from_tx(grid[best])), float(cost[best])


def _prepared_polygons(polygons_utm, corner_order):
    """(M, 4, 2) reference polygons in TL, BL, BR, TR order, or as given for
    ``CORNERS_AUTO`` (fitted later)."""
    polygons = [np.asarray(p, dtype=float)[:, :2] for p in polygons_utm]
    if any(p.shape != (4, 2) for p in polygons):
        raise ValueError("a reference polygon needs exactly 4 vertices")
    if corner_order != CORNERS_AUTO:
        polygons = [reference_order(p, corner_order) for p in polygons]
    return np.array(polygons)


@dataclass(frozen=True, eq=False)
class PaperCalibration:
    """Result of ``calibrate``: the chosen ``view``, fields of view
    ``t_x_rad, t_y_rad`` and where they came from (``fov_source``:
    "focal35" for formula (1), "search" for formula (4)); per sample its
    calibrated basis (``bases``), corner deviations ``deviations_m`` (M, 4)
    and the vertex order of its reference polygon ``corner_orders`` (M, 4),
    indices into the polygon as given, matched to TL, BL, BR, TR; ``rmse_m``
    of all corner deviations; the surviving views ``candidates`` (steps
    III–IV) and their summed deviations ``candidate_costs_m``."""

    view: View
    t_x_rad: float
    t_y_rad: float
    fov_source: str
    bases: Tuple[CalibratedBasis, ...]
    deviations_m: np.ndarray
    corner_orders: np.ndarray
    rmse_m: float
    candidates: Views
    candidate_costs_m: np.ndarray

    def basis_for(self, basis: PrimaryBasis) -> CalibratedBasis:
        """Step VI: the calibrated basis of any other photo of the camera."""
        return calibrated_basis(basis, self.view, self.t_x_rad, self.t_y_rad)


def _index_of(views: Views, view: View) -> int:
    """Position of ``view`` among ``views`` (offsets equal to 1e-9 rad)."""
    same = (np.all(np.abs(views.d_rad - np.asarray(view.d_rad)) < 1e-9, axis=1)
            & np.all(views.s == np.asarray(view.s), axis=1)
            & np.all(views.c == np.asarray(view.c), axis=1))
    if not same.any():
        raise ValueError("view %s does not survive the training samples (steps III–IV)"
                         % view)
    return int(np.flatnonzero(same)[0])


_VIEW_TEXT = re.compile(r"d\s*=\s*\(?([^)sc]*)\)?\s*s\s*=\s*\(?([^)c]*)\)?\s*c\s*=\s*\(?([^)]*)\)?")


def _half_pi_value(text: str) -> float:
    """A multiple of π/2 written as Table 6 prints it ("-3π/2", "-pi/2", "0",
    "π", "2pi") or plain radians."""
    t = text.strip().replace(" ", "").replace("pi", "π")
    if "π" not in t:
        return float(t)
    num, _, den = t.partition("/")
    num = num.replace("π", "")
    factor = {"": 1.0, "-": -1.0, "+": 1.0}.get(num)
    factor = float(num) if factor is None else factor
    return factor * math.pi / (float(den) if den else 1.0)


def parse_view(text: str) -> View:
    """A view from its printed form, ``d=(-π/2, -3π/2, -3π/2) s=(-1, -1, -1)
    c=(1, 0, 2)`` (``str(View)``; "pi" for π and plain radians work too; c
    zero-based as Table 6 prints it).  Raises ValueError."""
    match = _VIEW_TEXT.search(text or "")
    if not match:
        raise ValueError("cannot read the view %r (expected d=(…) s=(…) c=(…))" % (text,))
    try:
        d = tuple(_half_pi_value(v) for v in match.group(1).split(","))
        sg = tuple(int(v) for v in match.group(2).split(","))
        c = tuple(int(v) for v in match.group(3).split(","))
    except ValueError:
        raise ValueError("cannot read the view %r" % (text,))
    if len(d) != 3 or len(sg) != 3 or len(c) != 3 or sorted(c) != [0, 1, 2] \
            or any(v not in (-1, 1) for v in sg):
        raise ValueError("the view %r needs three offsets, three signs ±1 and an order "
                         "of 0, 1, 2" % (text,))
    return View(d_rad=d, s=sg, c=c)


def _common_fields_of_view(bases):
    """(t_x, t_y) of formula (1) shared by every basis, or None when a basis
    lacks them; one camera means one pair (step V), so differing pairs are an
    error."""
    pairs = [(b.t_x_rad, b.t_y_rad) for b in bases]
    if any(t_x is None for t_x, _ in pairs):
        return None
    if not np.allclose(pairs, pairs[0], rtol=0.0, atol=1e-9):
        raise ValueError("the training photos have different 35 mm focal lengths: "
                         "the paper method calibrates one camera at a time")
    return pairs[0]


def calibrate(bases: Sequence[PrimaryBasis], polygons_utm, corner_order: str = CORNERS_AUTO,
              d_values=D_VALUES_TABLE6, require_downward: bool = False,
              t_x_grid_rad=T_X_GRID_RAD, view: Optional[View] = None) -> PaperCalibration:
    """Steps III–V on the training samples: the surviving views
    (``search_views``), then for each its fields of view — formula (1) when
    every photo has a 35 mm focal length, else the grid search of formula (4)
    — and the summed corner deviations of formula (4).  The view with the
    smallest sum is chosen (ties: the first in enumeration order); the paper
    leaves the choice among several survivors open and this is its own
    criterion.  ``view`` forces one survivor instead — the paper settles on
    its view 4 with training samples it does not publish; a forced view that
    does not survive steps III–IV is refused.

    ``corner_order``: the convention of every reference polygon
    (``CORNERS_TL_BL_BR_TR``, ``CORNERS_TL_TR_BR_BL``) or ``CORNERS_AUTO``:
    for each view (and field of view) each polygon's order is fitted to that
    view's predicted footprint, so a polygon given from another vertex or
    the other way round calibrates the same.  Raises ``ValueError`` when no
    view survives.

    On the paper's three samples (Table 3 polygons, t from formula (1)) the
    ten survivors cost 0.49 m (Table 6 no. 1) to 5.5 m in auto mode, so
    **Table 6's view 1 is chosen, not the paper's view 4** (5.25 m; the paper
    says more samples eliminate views 1–3, but gives none).  Table 3's
    polygons are view 1's footprints to about one pixel on samples 1 and 2
    (corner deviations ≤ 0.014 m; ≤ 0.14 m on sample 3, rmse 0.064 m), each
    fitted in the vertex order (1, 2, 3, 0): the vertex Table 3 lists second
    is the image's top-left corner (0, 0), the first its top-right.  Under
    view 1 the principal ray of formula (2) points up on those samples
    (ϑ' = 2π), so the pixel rays ``A(α')·[x', y', −1]ᵀ`` point down through a
    left-handed camera frame: the footprint is mirrored, hence Table 3's
    clockwise winding.  Read in their printed order as
    TL, BL, BR, TR, Table 3's polygons fit no survivor (best: Table 6 no. 3,
    rmse 36.8 m); as TL, TR, BR, BL, rmse 26.0 m.
    """
    polygons = _prepared_polygons(polygons_utm, corner_order)
    candidates = search_views(bases, polygons, d_values, require_downward)
    if not len(candidates):
        raise ValueError("no view survives the training samples (steps III–IV)")
    auto = corner_order == CORNERS_AUTO
    fields = _common_fields_of_view(bases)
    if fields is None:
        fov_source = "search"
        t_x = np.asarray(t_x_grid_rad, dtype=float)
        t_y = ty_from_tx(t_x)
    else:
        fov_source = "focal35"
        t_x, t_y = np.array([fields[0]]), np.array([fields[1]])
    # One view at a time: each evaluates its whole t grid and all samples at
    # once, and memory stays at T × M × 8 corner sets rather than V times that.
    cost = np.array([_formula4_deviations(bases, polygons, candidates.take([i]), t_x, t_y,
                                          auto)[0][0].sum(axis=(-1, -2))
                     for i in range(len(candidates))])                   # (V, T)
    best_t = np.argmin(cost, axis=1)
    candidate_costs = cost[np.arange(len(candidates)), best_t]
    v = int(np.argmin(candidate_costs)) if view is None else _index_of(candidates, view)
    t = int(best_t[v])
    view = candidates[v]
    dev, orders = _formula4_deviations(bases, polygons, candidates.take([v]), t_x[t:t + 1],
                                       t_y[t:t + 1], auto)
    deviations = dev[0, 0]
    return PaperCalibration(
        view=view, t_x_rad=float(t_x[t]), t_y_rad=float(t_y[t]), fov_source=fov_source,
        bases=tuple(calibrated_basis(b, view, t_x[t], t_y[t]) for b in bases),
        deviations_m=deviations,
        corner_orders=orders[0, 0] if auto else np.tile(
            _CONVENTION_TO_TL_BL_BR_TR[corner_order], (len(bases), 1)),
        rmse_m=float(np.sqrt(np.mean(deviations ** 2))), candidates=candidates,
        candidate_costs_m=candidate_costs)
