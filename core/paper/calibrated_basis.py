"""Step V of the paper method: the principal point of formula (5) and the
*calibrated basis* B' of a photo under a view and fields of view (also
step VI, for any other photo of the camera)."""

from dataclasses import dataclass
from typing import Tuple

import numpy as np

from .basis import PrimaryBasis, Station, rotation_matrix
from .views import View, view_angles


def ground_hits(camera, direction, ground_z):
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
    centre = ground_hits(camera, A[..., :, 2], ground_z)
    lateral = A[..., :, axis] * np.sin(t)
    axial = A[..., :, 2] * np.cos(t)
    d1 = np.linalg.norm(ground_hits(camera, axial - lateral, ground_z) - centre, axis=-1)
    d2 = np.linalg.norm(ground_hits(camera, axial + lateral, ground_z) - centre, axis=-1)
    return d1 / (d1 + d2)


def principal_point_arrays(A, camera, ground_z, s_x, s_y, t_x, t_y):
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
    return principal_point_arrays(A, basis.camera_utm, basis.ground_z_m, basis.s_x_px,
                                   basis.s_y_px, t_x_rad, t_y_rad)


@dataclass(frozen=True, eq=False)
class CalibratedBasis(Station):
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
    x_o, y_o = principal_point_arrays(A, basis.camera_utm, basis.ground_z_m, basis.s_x_px,
                                       basis.s_y_px, t_x_rad, t_y_rad)
    return CalibratedBasis(
        photo=basis.photo, view=view, x0_px=float(x_o), y0_px=float(y_o),
        s_x_px=basis.s_x_px, s_y_px=basis.s_y_px, lat_deg=basis.lat_deg,
        lon_deg=basis.lon_deg, x_utm=basis.x_utm, y_utm=basis.y_utm, z_m=basis.z_m,
        rel_alt_m=basis.rel_alt_m, focal_norm=1.0, angles_rad=angles, t_x_rad=float(t_x_rad),
        t_y_rad=float(t_y_rad), A=A, epsg=basis.epsg, zone=basis.zone)
