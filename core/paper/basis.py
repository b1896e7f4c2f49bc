"""Steps I–II of the paper method: the photo's metadata as its *primary
basis* (Table 2), the fields of view of formula (1) and the rotation matrix
A of step II (see ``core.paper`` for the conventions)."""

from dataclasses import dataclass
from typing import Optional

import numpy as np

from ..errors import QT_TRANSLATE_NOOP, PaperError
from ..geometry import geodesy

# Half height and half width of the 36 × 24 mm full frame that the 35 mm
# equivalent focal length refers to (formula (1)).
FULL_FRAME_HALF_HEIGHT_MM = 12.0
FULL_FRAME_HALF_WIDTH_MM = 18.0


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


class Station:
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
class PrimaryBasis(Station):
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


# The metadata the paper's model cannot do without.
NEEDED_FIELDS = ("lat", "lon", "abs_alt", "rel_alt", "yaw", "pitch", "roll", "width", "height")


def missing_field(meta) -> Optional[str]:
    """The first of ``NEEDED_FIELDS`` the photo's metadata lacks, or None."""
    return next((name for name in NEEDED_FIELDS if getattr(meta, name) is None), None)


def primary_basis(meta, epsg: Optional[int] = None) -> PrimaryBasis:
    """Steps I–II for one ``core.metadata.PhotoMetadata``: height → s_x,
    width → s_y, focal_mm → f, focal35_mm → t_x, t_y (formula (1)).

    ``epsg`` forces a UTM zone (default: the photo's own).  Raises
    ``PaperError`` naming the first missing field the model needs; a missing
    focal length only leaves f (or t_x, t_y) unset.
    """
    missing = missing_field(meta)
    if missing is not None:
        raise PaperError(QT_TRANSLATE_NOOP(
            "core", "{0}: missing {1} (needed by the paper method)"), meta.photo, missing)
    return PrimaryBasis.from_values(
        lat_deg=meta.lat, lon_deg=meta.lon, abs_alt_m=meta.abs_alt, rel_alt_m=meta.rel_alt,
        yaw_deg=meta.yaw, pitch_deg=meta.pitch, roll_deg=meta.roll, width_px=meta.width,
        height_px=meta.height, focal_mm=meta.focal_mm, focal35_mm=meta.focal35_mm,
        epsg=epsg, photo=meta.photo)
