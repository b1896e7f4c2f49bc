"""The least-squares adjustment behind the rigorous calibration.

Unknowns:

- shared parameters ``p`` (``NAMES``): boresight (rotation vector, camera
  frame, rad), focal scale − 1, position offset (east, north, up; m),
  principal-point offset (px), k1 change, level tilt (grid frame, about
  east and north; rad), gimbal follow (fraction of the body lean) and time
  offset (s, times the velocity) — the same for every photo; the last four
  with zero-mean priors;
- each photo's own errors ``e`` (n_photos × 6, random effects): a small
  rotation of its camera in the grid frame (east tilt, north tilt, heading;
  rad) and a shift of its position (east, north, up; m), with a prior σ.

The per-photo errors matter: the points of one photo share its attitude and
position errors, which no number of points averages away.  Left out, a
boresight learnt from three photos with their own 1° attitude errors looks
determined to a hundredth of a degree and the lens and focal absorb what the
attitudes got wrong.  Their σ are estimated from the data (variance
components, EM updates within bounds), except RTK positions, whose σ the
drone reports.

Observations are pixels tied to ground points; residuals are reprojection
errors in units of their expected error, with a soft-L1 loss (robust to
blunders, iteratively reweighted).  The solver is Levenberg–Marquardt with
the per-photo block eliminated (Schur complement): each photo's errors
touch only its own residuals, so the normal matrix is a 6 × 6 block per photo
bordered by the few shared parameters.
"""

import copy
import math
from dataclasses import dataclass, replace
from typing import Optional

import numpy as np

from ..codes import ObservationKind
from ..geometry import camera, rotation
from . import statistics

# Shared parameters in order of physical importance, with the scale used to
# normalise them (a typical size) and the σ below which the data are said to
# determine them.
PARAMETERS = (
    # name,             scale,  determined when σ <, prior σ (None: flat)
    ("boresight_x_rad", 0.02, 0.005, None),
    ("boresight_y_rad", 0.02, 0.005, None),
    ("boresight_z_rad", 0.02, 0.005, None),
    ("focal_scale", 0.05, 0.01, None),
    ("offset_up_m", 5.0, 1.0, None),
    ("offset_east_m", 5.0, 1.0, None),
    ("offset_north_m", 5.0, 1.0, None),
    ("principal_col_px", 20.0, 5.0, None),
    ("principal_row_px", 20.0, 5.0, None),
    ("k1_delta", 0.05, 0.01, None),
    # Flight biases (FLIGHT_BIASES) — attitude biases fixed in the grid or
    # following the aircraft, not the camera: small and often absent, so
    # estimated against a zero-mean prior (an attitude reference levelled to
    # 0.5°; a gimbal that follows up to about 5 % of the body's lean) and
    # kept only when significant; the prior, not the σ bound, holds them.
    ("level_east_rad", 0.02, 0.005, math.radians(0.5)),
    ("level_north_rad", 0.02, 0.005, math.radians(0.5)),
    ("gimbal_follow", 0.05, 0.02, 0.05),
    # A camera whose exposure lags its position's time stamp (σ 0.1 s).
    ("time_offset_s", 0.1, 0.05, 0.1),
)
NAMES = tuple(p[0] for p in PARAMETERS)
SCALE = np.array([p[1] for p in PARAMETERS])
DETERMINED_SIGMA = np.array([p[2] for p in PARAMETERS])
PRIOR_SIGMA = np.array([np.inf if p[3] is None else p[3] for p in PARAMETERS])
_COLUMN = {name: k for k, name in enumerate(NAMES)}  # index in p and the Jacobians
OFFSETS = ("offset_east_m", "offset_north_m", "offset_up_m")
INTERIOR = ("focal_scale", "principal_col_px", "principal_row_px", "k1_delta")
# Effects of some flights, not of most, each kept only when significant.
# Tested apart: a latency that is plain must not carry weak attitude biases in.
FLIGHT_BIASES = (("level_east_rad", "level_north_rad", "gimbal_follow"), ("time_offset_s",))

# Expected errors of the observations.
CORNER_GROUND_SIGMA_M = 0.5   # a footprint corner digitised on a map
GCP_GROUND_SIGMA_M = 0.05     # a surveyed ground control point
GCP_PIXEL_SIGMA_PX = 1.0      # where it was clicked in the photo

# Per-photo errors: a-priori σ, and the bounds of their estimates.
ATTITUDE_PRIOR_RAD = (math.radians(0.3), math.radians(0.3), math.radians(0.5))
ATTITUDE_BOUNDS_RAD = (math.radians(0.02), math.radians(3.0))
GPS_PRIOR_M = 1.0
GPS_BOUNDS_M = (0.05, 5.0)
# The a-priori σ counts as this many photos in the σ estimated from the
# references.  Two or three photos alone give a σ of one or two degrees of
# freedom: it can fall to nothing, and a test it scales lets noise in most
# of the time.  With many photos the data decide.  One photo's worth was the
# best of 0, 1 and 3 on the virtual flights of bench/flight_biases.py.
PRIOR_DOF = 1.0
RTK_FIXED = 50                # DJI RtkFlag of a fixed solution
RTK_MIN_SIGMA_M = 0.02

# Metadata that already know a parameter well are only overridden by an
# estimate this many σ from zero.
TRUSTED_SIGNIFICANCE = 3.0


@dataclass
class ArrayLens:
    """A ``camera.Lens`` whose coefficients are arrays, one value per
    observed point (its photo's lens), for ``camera.distort``."""

    k1: np.ndarray
    k2: np.ndarray
    k3: np.ndarray
    p1: np.ndarray
    p2: np.ndarray
    has_distortion: bool = True


class Problem:
    """The observations as flat arrays, for one camera mounting: per point
    its photo's metadata rotation and position, interior, ground point,
    observed pixel and expected error."""

    def __init__(self, base_models, observations, mounting: int = 0, body_tilt=None,
                 velocity=None):
        models = [replace(m, R_enu_from_cam=m.R_enu_from_cam @ mounting_swap(mounting))
                  for m in base_models]
        self.n_photos = len(models)
        idx = np.concatenate([np.full(len(o.col), o.photo_index) for o in observations])
        self.obs_photo = idx
        self.res_photo = np.concatenate([idx, idx])  # residuals: all cols, then all rows
        self.col = np.concatenate([o.col for o in observations]).astype(float)
        self.row = np.concatenate([o.row for o in observations]).astype(float)
        self.ground = np.concatenate([o.ground for o in observations]).astype(float)
        is_gcp = np.concatenate([np.full(len(o.col), o.kind == ObservationKind.GCP)
                                 for o in observations])
        self.R = np.stack([models[i].R_enu_from_cam for i in idx])
        self.C = np.stack([models[i].position for i in idx])
        # Each point's aircraft body lean and velocity (projection.body_tilts,
        # projection.velocities), for the gimbal follow and the time offset.
        self.tilt = np.zeros((len(idx), 3)) if body_tilt is None \
            else np.asarray(body_tilt, dtype=float)[idx]
        self.vel = np.zeros((len(idx), 3)) if velocity is None \
            else np.asarray(velocity, dtype=float)[idx]
        intr = [models[i].intrinsics for i in idx]
        self.fx = np.array([k.fx for k in intr])
        self.fy = np.array([k.fy for k in intr])
        self.cx = np.array([k.cx for k in intr])
        self.cy = np.array([k.cy for k in intr])
        self.k = {name: np.array([getattr(k, name) for k in intr])
                  for name in ("k1", "k2", "k3", "p1", "p2")}
        self.width = np.array([k.width for k in intr], dtype=float)
        self.height = np.array([k.height for k in intr], dtype=float)
        self.ref_size = (models[0].intrinsics.width, models[0].intrinsics.height)
        self.is_gcp = is_gcp
        self._set_sigma()

    def _set_sigma(self):
        rng = np.linalg.norm(self.ground - self.C, axis=1)
        ground_sigma = np.where(self.is_gcp, GCP_GROUND_SIGMA_M, CORNER_GROUND_SIGMA_M)
        pixel_sigma = np.where(self.is_gcp, GCP_PIXEL_SIGMA_PX, 0.0)
        f = 0.5 * (self.fx + self.fy)
        self.sigma_px = np.sqrt(pixel_sigma ** 2 + (ground_sigma * f / np.maximum(rng, 1.0)) ** 2)

    @property
    def observed(self) -> np.ndarray:
        """Per photo, whether any observation is on it (n_photos,) bool."""
        return np.bincount(self.obs_photo, minlength=self.n_photos) > 0

    def variant(self, mounting: int = 0, ground=None) -> "Problem":
        """The same observations under another mounting (relative to this
        problem's) and optionally other ground points (N, 3): a cheap copy
        for trying the 24 mountings and polygon corner orders."""
        other = copy.copy(self)
        swap = mounting_swap(mounting)
        other.R = self.R @ swap
        if ground is not None:
            other.ground = np.asarray(ground, dtype=float)
            other._set_sigma()
        return other

    def _pose(self, p, e):
        """Per point: the camera's rotation as R_enu_from_cam = E·G·R·B —
        the metadata's R, the shared boresight B, the shared grid-frame
        attitude bias G (level tilt and gimbal follow; per point, as the body
        lean differs) and, with ``e``, each photo's own small rotation E (None
        without) — and its centre."""
        v = dict(zip(NAMES, p))
        bore = rotation.small_rotation(np.array([v["boresight_x_rad"], v["boresight_y_rad"],
                                                 v["boresight_z_rad"]]))
        r = self.R
        if v["level_east_rad"] or v["level_north_rad"] or v["gimbal_follow"]:
            r = rotation.small_rotation(
                np.array([v["level_east_rad"], v["level_north_rad"], 0.0])
                + v["gimbal_follow"] * self.tilt) @ r
        centre = self.C + np.array([v["offset_east_m"], v["offset_north_m"], v["offset_up_m"]])
        if v["time_offset_s"]:
            centre = centre + v["time_offset_s"] * self.vel
        own = None
        if e is not None:
            centre = centre + e[self.obs_photo, 3:]
            own = rotation.small_rotation(e[:, :3])[self.obs_photo]
        return v, bore, own, r, centre

    def _interior(self, v):
        s = 1.0 + v["focal_scale"]
        lens = ArrayLens(self.k["k1"] + v["k1_delta"], self.k["k2"], self.k["k3"],
                         self.k["p1"], self.k["p2"])
        cx = self.cx + v["principal_col_px"] * self.width / self.ref_size[0]
        cy = self.cy + v["principal_row_px"] * self.height / self.ref_size[1]
        return s * self.fx, s * self.fy, cx, cy, lens

    def project(self, p, e=None):
        """Pixels (col, row) of the ground points under shared parameters
        ``p`` and per-photo errors ``e`` (n_photos, 6; None: zero)."""
        v, bore, own, r, centre = self._pose(p, e)
        d = self.ground - centre
        if own is not None:
            d = np.einsum("nji,nj->ni", own, d)          # Eᵀ d
        cam = np.einsum("nji,nj->ni", r, d) @ bore         # Bᵀ (G R)ᵀ Eᵀ d, as rows
        z = cam[:, 2]
        front = z > 1e-9
        zs = np.where(front, z, 1e-9)
        fx, fy, cx, cy, lens = self._interior(v)
        xd, yd = camera.distort(lens, cam[:, 0] / zs, cam[:, 1] / zs)
        # Behind the camera: a large, finite residual keeps the fit away.
        col = np.where(front, cx + fx * xd, cx + 1e4)
        row = np.where(front, cy + fy * yd, cy + 1e4)
        return col, row

    def jacobians(self, p, e=None):
        """Analytic d residuals / d p (2N, len(NAMES)), per unit of each
        shared parameter, and d residuals / d e (2N, 6), per unit of each
        photo error component of the residual's own photo.

        With M = (E·G·R·B)ᵀ and d = X − centre the camera coordinates are
        c = M·d.  A shift s of the camera (a photo's own or the shared
        offset) gives ∂c/∂s = −M, so the time offset τ (a shift τ·v) gives
        ∂c/∂τ = −M·v; a small grid-frame rotation δ on the left of E gives
        ∂c/∂δ = M·[d]× (the level tilt and the gimbal follow are such
        rotations, δ = (1, 0, 0), (0, 1, 0) and the body lean β per unit; G
        is on the right of E, which moves them by O(|E|)); a small
        camera-frame rotation on the right of B gives ∂c/∂δ = [c]×.  The
        rotations are parameterised by rotation vectors, whose exponential
        map's Jacobian differs from the identity by O(|angle|) — a fraction of
        a per cent here, nothing for the steps or the covariance.  Then
        c → (x, y) = (c₀, c₁)/c₂ → Brown distortion → pixels."""
        v, bore, own, r, centre = self._pose(p, e)
        r = r if own is None else own @ r
        m = np.transpose(r @ bore, (0, 2, 1))              # M = (E·G·R·B)ᵀ, (N, 3, 3)
        d = self.ground - centre
        cam = np.einsum("nij,nj->ni", m, d)
        front = cam[:, 2] > 1e-9
        z = np.where(front, cam[:, 2], 1e-9)
        x, y = cam[:, 0] / z, cam[:, 1] / z
        fx, fy, _, _, lens = self._interior(v)
        k1, k2, k3, p1, p2 = lens.k1, lens.k2, lens.k3, lens.p1, lens.p2
        r2 = x * x + y * y
        radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3))
        dradial = k1 + r2 * (2.0 * k2 + 3.0 * k3 * r2)
        j11 = radial + 2.0 * x * x * dradial + 2.0 * p1 * y + 6.0 * p2 * x
        j12 = 2.0 * x * y * dradial + 2.0 * p1 * x + 2.0 * p2 * y
        j22 = radial + 2.0 * y * y * dradial + 6.0 * p1 * y + 2.0 * p2 * x
        n = len(x)
        dxy = np.zeros((n, 2, 3))                           # d(x, y)/dc
        dxy[:, 0, 0] = 1.0 / z
        dxy[:, 0, 2] = -x / z
        dxy[:, 1, 1] = 1.0 / z
        dxy[:, 1, 2] = -y / z
        dpix = np.empty_like(dxy)                           # d(col, row)/dc
        dpix[:, 0] = fx[:, None] * (j11[:, None] * dxy[:, 0] + j12[:, None] * dxy[:, 1])
        dpix[:, 1] = fy[:, None] * (j12[:, None] * dxy[:, 0] + j22[:, None] * dxy[:, 1])
        # A point behind the camera has the constant residual ``project``
        # gives it: no slope (1/z there would swamp the normal equations).
        dpix[~front] = 0.0

        def skew(a):
            out = np.zeros((n, 3, 3))
            out[:, 0, 1], out[:, 0, 2] = -a[:, 2], a[:, 1]
            out[:, 1, 0], out[:, 1, 2] = a[:, 2], -a[:, 0]
            out[:, 2, 0], out[:, 2, 1] = -a[:, 1], a[:, 0]
            return out

        turn = m @ skew(d)                                  # dc/dδ, grid frame
        photo = np.concatenate([turn, -m], axis=2)          # dc/de, (N, 3, 6)
        shared = np.zeros((n, 2, len(NAMES)))
        c = _COLUMN
        bore = dpix @ skew(cam)
        for k, name in enumerate(("boresight_x_rad", "boresight_y_rad", "boresight_z_rad")):
            shared[:, :, c[name]] = bore[:, :, k]
        for axis, name in enumerate(OFFSETS):               # east, north, up
            shared[:, :, c[name]] = -np.einsum("nij,nj->ni", dpix, m[:, :, axis])
        grid_turn = dpix @ turn
        shared[:, :, c["level_east_rad"]] = grid_turn[:, :, 0]
        shared[:, :, c["level_north_rad"]] = grid_turn[:, :, 1]
        shared[:, :, c["gimbal_follow"]] = np.einsum("nij,nj->ni", grid_turn, self.tilt)
        shared[:, :, c["time_offset_s"]] = -np.einsum("nij,nj->ni", dpix @ m, self.vel)
        xd, yd = camera.distort(lens, x, y)
        s = 1.0 + v["focal_scale"]
        shared[:, 0, c["focal_scale"]] = fx / s * xd
        shared[:, 1, c["focal_scale"]] = fy / s * yd
        shared[:, 0, c["principal_col_px"]] = self.width / self.ref_size[0]
        shared[:, 1, c["principal_row_px"]] = self.height / self.ref_size[1]
        shared[:, 0, c["k1_delta"]] = fx * x * r2
        shared[:, 1, c["k1_delta"]] = fy * y * r2
        shared[~front] = 0.0
        jac_e = dpix @ photo / self.sigma_px[:, None, None]
        jac_p = shared / self.sigma_px[:, None, None]
        return (np.concatenate([jac_p[:, 0], jac_p[:, 1]]),
                np.concatenate([jac_e[:, 0], jac_e[:, 1]]))

    def residuals(self, p, e=None):
        """Reprojection residuals in units of their expected error."""
        col, row = self.project(p, e)
        return np.concatenate([(col - self.col) / self.sigma_px,
                               (row - self.row) / self.sigma_px])


def mounting_swap(mounting: int) -> np.ndarray:
    """The right factor that turns the standard model's R into mounting
    ``mounting``'s: R_enu_from_cam = N·Rz·Ry·Rx·M, so swapping M0 for Mm is
    R·M0ᵀ·Mm."""
    mounts = rotation.mountings()
    return mounts[0].T @ mounts[mounting]


def position_prior(metas) -> np.ndarray:
    """(n_photos, 3) prior σ (m) of each photo's own position error: RTK's
    standard deviations for a fixed solution, else a GPS's (then estimated)."""
    sigma = np.full((len(metas), 3), GPS_PRIOR_M)
    for i, m in enumerate(metas):
        if m.rtk_flag == RTK_FIXED:
            std = (m.rtk_std_lon, m.rtk_std_lat, m.rtk_std_hgt)
            sigma[i] = [max(v, RTK_MIN_SIGMA_M) if v is not None else 0.05 for v in std]
    return sigma


def trusted_significance(metas) -> np.ndarray:
    """Per parameter, how many σ from zero an estimate must be to override
    metadata that already know it well (0: no such requirement).  An
    RTK-fixed flight knows its camera positions to centimetres, a camera with
    DJI's factory calibration (DewarpData, CalibratedFocalLength) its
    interior: corrections are only fitted when the references show them
    clearly (a datum shift, a damaged lens), not to absorb noise."""
    significance = np.zeros(len(NAMES))
    if metas and all(m.rtk_flag == RTK_FIXED for m in metas):
        significance[[NAMES.index(n) for n in OFFSETS]] = TRUSTED_SIGNIFICANCE
    if metas and all(m.dewarp is not None or m.calibrated_focal_px is not None
                     for m in metas):
        significance[[NAMES.index(n) for n in INTERIOR]] = TRUSTED_SIGNIFICANCE
    return significance


# -- robust Levenberg–Marquardt with the per-photo errors eliminated ----------
def soft_l1_weights(r):
    """IRLS weights of the soft-L1 loss ρ(s) = 2(√(1+s) − 1), s = r²."""
    return 1.0 / np.sqrt(1.0 + r * r)


def soft_l1_cost(r):
    return float(np.sum(2.0 * (np.sqrt(1.0 + r * r) - 1.0)))


@dataclass
class Solution:
    p: np.ndarray            # shared parameters (physical units)
    e: np.ndarray            # per-photo errors (n_photos, 6; zeros without them)
    cov: np.ndarray          # covariance of the free shared parameters, units of SCALE
    cost: float
    photo_sigma: np.ndarray  # per-photo error σ used (n_photos, 6)


def solve(problem: Problem, p0, free, photo_sigma: Optional[np.ndarray] = None,
          estimate_position: Optional[np.ndarray] = None, rounds: int = 2,
          max_iter: int = 40, tol: float = 1e-9, e0: Optional[np.ndarray] = None) -> Solution:
    """Fit the free shared parameters (boolean mask ``free``) and, when
    ``photo_sigma`` (n_photos, 6 prior σ) is given, every photo's own
    attitude and position errors.

    Each of ``rounds`` re-estimates the attitude σ (one per axis for all
    photos) and, for the photos in ``estimate_position``, the position σ,
    from the photos' errors the last fit implies, EM style: σ² = (ν₀σ₀² +
    Σ (e² + posterior variance of e)) / (ν₀ + n) over the n photos, σ₀ the
    a-priori σ (ATTITUDE_PRIOR_RAD, GPS_PRIOR_M) weighted as ν₀ = PRIOR_DOF
    photos, within ATTITUDE_BOUNDS_RAD and GPS_BOUNDS_M.  The posterior
    variance is the marginal one, with the shared parameters' uncertainty in
    it, so this is the restricted (REML) estimate: what the shared boresight
    and offset take of the photos' errors is already counted, and a Bessel
    factor on top would count it twice (σ² = SS/(n − 2) for one shared mean,
    never converging with two photos).  ``p0`` and ``e0`` start the fit (a
    warm start from a previous solution).
    """
    p = np.array(p0, dtype=float)
    e = np.zeros((problem.n_photos, 6)) if e0 is None else np.array(e0, dtype=float)
    if photo_sigma is None:
        p, e, cost = _levenberg_marquardt(problem, p, e, free, None, max_iter, tol)
        a_pp, a_pe, a_ee, _, _ = _normal_blocks(problem, p, e, free, None)
        cov, _ = _marginals(a_pp, a_pe, a_ee)
        return Solution(p=p, e=e, cov=cov * _variance_factor(problem, p, None, free),
                        cost=cost, photo_sigma=np.zeros((problem.n_photos, 6)))
    sigma = np.array(photo_sigma, dtype=float)
    used = problem.observed
    for _ in range(rounds):
        p, e, cost = _levenberg_marquardt(problem, p, e, free, sigma, max_iter, tol)
        a_pp, a_pe, a_ee, _, g_e = _normal_blocks(problem, p, e, free, sigma)
        cov, e_var = _marginals(a_pp, a_pe, a_ee)
        # The photos' errors their residuals imply (a Gauss–Newton step with
        # the shared parameters held), for the variance components.
        implied = e - np.einsum("nkl,nl->nk", np.linalg.inv(a_ee), g_e) * sigma
        second = implied ** 2 + e_var * sigma ** 2
        lo, hi = ATTITUDE_BOUNDS_RAD
        attitude = _with_prior(second[used, :3], ATTITUDE_PRIOR_RAD, PRIOR_DOF)
        sigma[:, :3] = np.sqrt(np.clip(attitude, lo * lo, hi * hi))
        if estimate_position is not None and (estimate_position & used).any():
            lo, hi = GPS_BOUNDS_M
            # One σ for all three axes: the prior counts as three components.
            pos = _with_prior(second[estimate_position & used, 3:].ravel(), GPS_PRIOR_M,
                              3 * PRIOR_DOF)
            sigma[estimate_position, 3:] = math.sqrt(min(max(pos, lo * lo), hi * hi))
    a_pp, a_pe, a_ee, _, _ = _normal_blocks(problem, p, e, free, sigma)
    cov, _ = _marginals(a_pp, a_pe, a_ee)
    return Solution(p=p, e=e, cov=cov * _variance_factor(problem, p, e, free), cost=cost,
                    photo_sigma=sigma)


def _with_prior(second, prior_sigma, prior_count):
    """A variance estimated from second moments (along axis 0) with the
    a-priori σ counted as ``prior_count`` more of them:
    (prior_count·σ₀² + Σ second) / (prior_count + n)."""
    return ((prior_count * np.square(prior_sigma) + second.sum(axis=0))
            / (prior_count + len(second)))


def _variance_factor(problem, p, e, free) -> float:
    """The a-posteriori variance factor, never below the a-priori one: exact
    synthetic references must not make every parameter look determined."""
    r = problem.residuals(p, e)
    w = soft_l1_weights(r)
    return max(float(np.sum(w * r * r)) / max(len(r) - int(free.sum()), 1), 1.0)


def _levenberg_marquardt(problem, p, e, free, sigma, max_iter, tol):
    """Minimise soft-L1(reprojection) + Σ (e/σ)² over the free shared
    parameters (steps in units of SCALE) and, with ``sigma``, the photo
    errors (steps in units of σ)."""
    free_idx = np.nonzero(free)[0]
    random_effects = sigma is not None

    def cost_of(p, e):
        r = problem.residuals(p, e if random_effects else None)
        prior = float(np.sum((e / sigma) ** 2)) if random_effects else 0.0
        return soft_l1_cost(r) + prior + float(np.sum(_prior_terms(p, free)[1] ** 2))

    cost = cost_of(p, e)
    lam = 1e-3
    for _ in range(max_iter):
        a_pp, a_pe, a_ee, g_p, g_e = _normal_blocks(problem, p, e, free, sigma)
        improved = converged = False
        while lam < 1e12:
            dp, de = _damped_step(a_pp, a_pe, a_ee, g_p, g_e, lam)
            p_try = p.copy()
            p_try[free_idx] += dp * SCALE[free_idx]
            e_try = e + de * sigma if random_effects else e
            cost_try = cost_of(p_try, e_try)
            if cost_try < cost:
                improved = True
                step = max(np.max(np.abs(dp)) if dp.size else 0.0,
                           np.max(np.abs(de)) if de.size else 0.0)
                converged = cost - cost_try < tol * (1.0 + cost) or step < 1e-9
                p, e, cost = p_try, e_try, cost_try
                lam = max(lam / 3.0, 1e-9)
                break
            lam *= 4.0
        if not improved or converged:
            break
    return p, e, cost


def _jacobians(problem, p, e, free, sigma):
    """Residuals, their IRLS weights and Jacobians (``Problem.jacobians``):
    by the free shared parameters in units of SCALE and, with ``sigma``, by
    each residual's own photo's errors in units of σ."""
    free_idx = np.nonzero(free)[0]
    ee = e if sigma is not None else None
    r = problem.residuals(p, ee)
    jac_p, jac_e = problem.jacobians(p, ee)
    j_p = jac_p[:, free_idx] * SCALE[free_idx]
    j_e = jac_e * sigma[problem.res_photo] if sigma is not None else None
    return r, soft_l1_weights(r), j_p, j_e


def _prior_terms(p, free):
    """The zero-mean priors of the free shared parameters (PRIOR_SIGMA) as
    extra residuals p/σ: their Jacobians by the steps (units of SCALE) and
    their values, both (n_free,), zero where the prior is flat."""
    idx = np.nonzero(free)[0]
    jac = SCALE[idx] / PRIOR_SIGMA[idx]
    return jac, p[idx] / PRIOR_SIGMA[idx]


def _per_photo(photo, n, values):
    """Sums of ``values`` (N,) per photo (n,)."""
    return np.bincount(photo, weights=values, minlength=n)


def _normal_blocks(problem, p, e, free, sigma):
    """Blocks of the (IRLS-weighted) normal equations: shared × shared (m,
    m), shared × photo (m, n, 6), photo blocks (n, 6, 6), gradients (m,)
    and (n, 6); photo errors in units of their σ; the priors (the photos'
    errors', the shared parameters') added."""
    r, w, j_p, j_e = _jacobians(problem, p, e, free, sigma)
    prior_jac, prior_r = _prior_terms(p, free)
    a_pp = j_p.T @ (j_p * w[:, None]) + np.diag(prior_jac ** 2)
    g_p = j_p.T @ (w * r) + prior_jac * prior_r
    n = problem.n_photos
    if sigma is None:
        return a_pp, np.zeros((j_p.shape[1], n, 6)), None, g_p, None
    photo = problem.res_photo
    wj = w[:, None] * j_e
    a_ee = np.empty((n, 6, 6))
    for k in range(6):
        for m in range(k, 6):
            a_ee[:, k, m] = a_ee[:, m, k] = _per_photo(photo, n, wj[:, k] * j_e[:, m])
    a_ee += np.eye(6)  # the prior Σ (e/σ)², in σ units
    a_pe = np.empty((j_p.shape[1], n, 6))
    for j in range(j_p.shape[1]):
        for k in range(6):
            a_pe[j, :, k] = _per_photo(photo, n, wj[:, k] * j_p[:, j])
    g_e = np.column_stack([_per_photo(photo, n, wj[:, k] * r) for k in range(6)])
    g_e += e / sigma
    return a_pp, a_pe, a_ee, g_p, g_e


def leave_one_photo_out(problem: Problem, solution: Solution, free) -> dict:
    """The shared parameters refitted without each photo, ``{photo index:
    p}``, by one Newton step from the full solution on the reduced normal
    equations (each photo's own errors eliminated): the photos' reduced
    contributions S_i, b_i add up, so leaving photo i out moves the
    estimate by (S − S_i)⁻¹ b_i.  Exact for a linear problem and as good as a
    refit near the optimum, at the cost of one Jacobian."""
    free_idx = np.nonzero(free)[0]
    n, m = problem.n_photos, len(free_idx)
    if not m:  # nothing fitted: every photo's refit is the metadata as is
        return {int(i): solution.p.copy() for i in np.unique(problem.obs_photo)}
    random_effects = solution.photo_sigma.any()
    sigma = solution.photo_sigma if random_effects else None
    r, w, j_p, j_e = _jacobians(problem, solution.p, solution.e, free, sigma)
    photo = problem.res_photo
    s_i = np.zeros((n, m, m))
    b_i = np.zeros((n, m))
    for a in range(m):
        b_i[:, a] = _per_photo(photo, n, w * j_p[:, a] * r)
        for b in range(a, m):
            s_i[:, a, b] = s_i[:, b, a] = _per_photo(photo, n, w * j_p[:, a] * j_p[:, b])
    if random_effects:
        wj = w[:, None] * j_e
        a_ee = np.empty((n, 6, 6))
        for k in range(6):
            for q in range(k, 6):
                a_ee[:, k, q] = a_ee[:, q, k] = _per_photo(photo, n, wj[:, k] * j_e[:, q])
        a_ee += np.eye(6)
        a_pe = np.stack([np.column_stack([_per_photo(photo, n, wj[:, k] * j_p[:, a])
                                          for k in range(6)]) for a in range(m)], axis=1)
        g_e = np.column_stack([_per_photo(photo, n, wj[:, k] * r) for k in range(6)])
        g_e += solution.e / sigma
        inv_ee = np.linalg.inv(a_ee)
        t = np.einsum("nak,nkl->nal", a_pe, inv_ee)                    # (n, m, 6)
        s_i -= np.einsum("nal,nbl->nab", t, a_pe)
        b_i -= np.einsum("nal,nl->na", t, g_e)
    total = s_i.sum(axis=0) + np.diag(_prior_terms(solution.p, free)[0] ** 2)
    out = {}
    for i in np.unique(problem.obs_photo):
        # A parameter only photo i determined does not move without it.
        step = symmetric_inverse(total - s_i[i] + 1e-9 * np.eye(m))[0] @ b_i[i]
        p = solution.p.copy()
        p[free_idx] += step * SCALE[free_idx]
        out[int(i)] = p
    return out


def photo_misfit(problem: Problem, p, photo_sigma, floor_sigma) -> np.ndarray:
    """Per photo (n_photos,; NaN without observations), its reprojection
    residuals under the shared parameters ``p`` alone — its own errors not
    fitted — in units of what they are expected to be: the observation's
    error, and the photo's own attitude and position errors of σ
    ``photo_sigma`` (n_photos, 6; the fit's variance components, never
    below ``floor_sigma``) — an attitude error δ moves a pixel by about f·δ,
    a position error s by f·s/range.  The rms over the photo's residuals:
    about 1 for a photo the model explains, however far from the camera and
    whatever its kind of reference."""
    col, row = problem.project(p)
    sigma = np.maximum(np.asarray(photo_sigma, dtype=float), floor_sigma)
    attitude = sigma[:, :3].max(axis=1)[problem.obs_photo]
    position = sigma[:, 3:].max(axis=1)[problem.obs_photo]
    f = 0.5 * (problem.fx + problem.fy)
    rng = np.maximum(np.linalg.norm(problem.ground - problem.C, axis=1), 1.0)
    expected = problem.sigma_px ** 2 + (f * attitude) ** 2 + (f * position / rng) ** 2
    squares = ((col - problem.col) ** 2 + (row - problem.row) ** 2) / expected
    n = problem.n_photos
    count = 2 * np.bincount(problem.obs_photo, minlength=n)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.sqrt(_per_photo(problem.obs_photo, n, squares) / count)


def free_resection(problem: Problem, max_iter: int = 60) -> np.ndarray:
    """The pixel residuals (N,) of the observations when each photo's
    position and attitude are free (its own errors without a prior) and the
    focal length too: how well *any* camera pose fits a photo's references,
    whatever its metadata say.  Each photo's heading is started at the
    metadata's and at a quarter, half and three quarters of a turn from it,
    and the best is kept, so a yaw written half a turn off still finds its
    pose."""
    n = problem.n_photos
    free = np.zeros(len(NAMES), dtype=bool)
    free[_COLUMN["focal_scale"]] = True
    # σ far above any pose change: the photo errors' prior does not hold them.
    sigma = np.tile([1.0, 1.0, 1.0, 1000.0, 1000.0, 1000.0], (n, 1))
    best, best_cost = None, np.inf
    for quarter in range(4):
        trial = copy.copy(problem)
        trial.R = rotation.rot_z(quarter * math.pi / 2.0) @ problem.R
        p, e, cost = _levenberg_marquardt(trial, np.zeros(len(NAMES)), np.zeros((n, 6)), free,
                                          sigma, max_iter, 1e-9)
        if cost < best_cost:
            best, best_cost = (trial, p, e), cost
    trial, p, e = best
    col, row = trial.project(p, e)
    return np.hypot(col - problem.col, row - problem.row)


def _damped_step(a_pp, a_pe, a_ee, g_p, g_e, lam):
    """The Levenberg–Marquardt step (shared, photo) by the Schur complement
    of the block-diagonal photo part."""
    m = len(a_pp)
    damp_pp = a_pp + lam * np.diag(np.diag(a_pp) + 1e-12)
    if a_ee is None:
        dp = -np.linalg.solve(damp_pp + 1e-12 * np.eye(m), g_p) if m else np.zeros(0)
        return dp, np.zeros(0)
    diag = np.einsum("nii->ni", a_ee)
    damp_ee = a_ee + lam * np.einsum("ni,ij->nij", diag + 1e-12, np.eye(6))
    inv_ee = np.linalg.inv(damp_ee)                                  # (n, 6, 6)
    # S = A_pp − A_pe A_ee⁻¹ A_ep,  b = g_p − A_pe A_ee⁻¹ g_e
    t = np.einsum("mnk,nkl->mnl", a_pe, inv_ee)                      # (m, n, 6)
    s = damp_pp - np.einsum("mnl,qnl->mq", t, a_pe)
    b = g_p - np.einsum("mnl,nl->m", t, g_e)
    dp = -np.linalg.solve(s + 1e-12 * np.eye(m), b) if m else np.zeros(0)
    rhs = g_e + np.einsum("mnk,m->nk", a_pe, dp)
    de = -np.einsum("nkl,nl->nk", inv_ee, rhs)
    return dp, de


def _marginals(a_pp, a_pe, a_ee):
    """Covariance of the shared parameters (units of SCALE) and posterior
    variances of the photo errors (n, 6; in units of their σ²).

    A parameter the equations leave undetermined (it takes part in a
    direction without information: references that cannot tell it from
    others) gets an infinite variance, so ``worst_determined`` holds it
    first; the photo errors' variances leave such directions out, as if
    they were held."""
    m = len(a_pp)
    if a_ee is None:
        return _with_infinite(*symmetric_inverse(a_pp + 1e-9 * np.eye(m))), None
    inv_ee = np.linalg.inv(a_ee)  # regular: A_ee ≥ I, the photo errors' prior
    t = np.einsum("mnk,nkl->mnl", a_pe, inv_ee)
    s = a_pp - np.einsum("mnl,qnl->mq", t, a_pe)
    inverse, undetermined = symmetric_inverse(s + 1e-9 * np.eye(m))
    # Var(e) = A_ee⁻¹ + A_ee⁻¹ A_ep S⁻¹ A_pe A_ee⁻¹ (diagonal), in σ units.
    var = np.einsum("nkk->nk", inv_ee)
    if m:
        var = var + np.einsum("mnk,mq,qnk->nk", t, inverse, t)
    return _with_infinite(inverse, undetermined), var


def held_sensitivity(problem: Problem, solution: Solution, free) -> np.ndarray:
    """How the fitted parameters move with the held ones (len(free) true,
    held; physical units): had a held parameter been off by h, the fit —
    which holds it at zero — would have put the free ones off by K·h, K =
    S_ff⁻¹·S_fh from the reduced normal equations (the photos' own errors
    eliminated, weights and priors as in the fit).  Error propagation uses
    it: a held parameter's error is partly absorbed by those fitted (a
    principal point by a boresight), and adding its σ alone would count
    what they already absorb."""
    everything = np.ones(len(NAMES), dtype=bool)
    random_effects = solution.photo_sigma.any()
    sigma = solution.photo_sigma if random_effects else None
    a_pp, a_pe, a_ee, _, _ = _normal_blocks(problem, solution.p,
                                            solution.e if random_effects else None,
                                            everything, sigma)
    if a_ee is not None:
        t = np.einsum("mnk,nkl->mnl", a_pe, np.linalg.inv(a_ee))
        a_pp = a_pp - np.einsum("mnl,qnl->mq", t, a_pe)
    f = np.asarray(free, dtype=bool)
    k = symmetric_inverse(a_pp[np.ix_(f, f)] + 1e-9 * np.eye(int(f.sum())))[0] \
        @ a_pp[np.ix_(f, ~f)]
    return k * SCALE[f][:, None] / SCALE[~f][None, :]


def _with_infinite(inverse, undetermined):
    cov = inverse.copy()
    cov[undetermined, undetermined] = np.inf
    return cov


# Below this eigenvalue of a normal matrix scaled to a unit diagonal (whose
# largest eigenvalue is at least 1) a direction carries rounding, not data.
RANK_TOLERANCE = 1e-12


def symmetric_inverse(normal):
    """The inverse of a symmetric positive semi-definite normal matrix (m,
    m) on the directions it determines (a pseudo-inverse, taken on the
    matrix scaled to a unit diagonal so that parameters of any unit
    compare), and which parameters take part in a direction it leaves
    undetermined ((m,) bool).  A regular matrix gets its inverse and none."""
    m = len(normal)
    if not m:
        return np.zeros((0, 0)), np.zeros(0, dtype=bool)
    if not np.all(np.isfinite(normal)):
        # Only a residual that is not finite (a bug upstream) gets here.
        raise np.linalg.LinAlgError("normal equations that are not finite")
    diag = np.diag(normal)
    scale = np.where(diag > 0, 1.0 / np.sqrt(np.where(diag > 0, diag, 1.0)), 0.0)
    scaled = normal * np.outer(scale, scale)
    values, vectors = np.linalg.eigh(0.5 * (scaled + scaled.T))
    kept = values > RANK_TOLERANCE * max(float(values.max()), 1.0)
    inverse = (vectors[:, kept] / values[kept]) @ vectors[:, kept].T
    undetermined = (diag <= 0) | (np.sum(vectors[:, ~kept] ** 2, axis=1) > 1e-6)
    return inverse * np.outer(scale, scale), undetermined


NO_INFORMATION = 1e-9  # a parameter's data precision below this: the data say nothing

# The shared parameters that take a part of the photos' own attitude errors,
# and of their position errors (scale_dof).
BORESIGHTS = ("boresight_x_rad", "boresight_y_rad", "boresight_z_rad")
ATTITUDE_PARAMETERS = BORESIGHTS + ("level_east_rad", "level_north_rad", "gimbal_follow")
POSITION_PARAMETERS = OFFSETS + ("time_offset_s",)


def scale_dof(problem: Problem, free, group, estimate_position) -> float:
    """The degrees of freedom of the photos' error σ that scale the test of
    ``group`` (mask): the error components they are estimated from — three
    attitude angles per reference photo and per PRIOR_DOF; for a position
    bias, three position components per photo whose position σ is estimated
    and per PRIOR_DOF (``math.inf`` when every photo's is known: RTK fixed)
    — less the free shared parameters that take a part of those errors.
    With two or three photos this is a handful, and the test must say so
    (``statistics.wald_bound``)."""
    used = problem.observed
    if any(group[_COLUMN[name]] for name in ATTITUDE_PARAMETERS):
        photos, takers = int(used.sum()), ATTITUDE_PARAMETERS
    else:
        photos = int((used & np.asarray(estimate_position, dtype=bool)).sum())
        if not photos:
            return math.inf
        takers = POSITION_PARAMETERS
    return 3 * (photos + PRIOR_DOF) - sum(bool(free[_COLUMN[name]]) for name in takers)


def attitude_dof_split(problem: Problem, free) -> tuple:
    """``scale_dof`` of the attitude split into its two variance components
    as error propagation sees them (core.rigorous.uncertainty): the tilt —
    two angles per reference photo and per PRIOR_DOF — and the heading —
    one angle per photo and per PRIOR_DOF —, each less the free shared
    parameters that take a part of it.  A level tilt or the gimbal follow
    takes a tilt; a boresight turns the camera about one of its own axes,
    a unit vector a in east-north-up whose rotation is a_e·(about east) +
    a_n·(about north) + a_u·(about up): it takes a_u² of a heading and the
    rest of a tilt (boresight_z_rad all of the heading on a nadir camera;
    sin² of the depression of an oblique one's; a_u averaged over the
    observations).  (tilt, heading); their sum is ``scale_dof``'s."""
    photos = int(problem.observed.sum()) + PRIOR_DOF
    up_share = np.mean(np.square(problem.R[:, 2, :]), axis=0)   # per camera axis x, y, z
    heading = tilt = 0.0
    for name in ATTITUDE_PARAMETERS:
        if not free[_COLUMN[name]]:
            continue
        axis = BORESIGHTS.index(name) if name in BORESIGHTS else None
        share = 0.0 if axis is None else float(up_share[axis])
        heading += share
        tilt += 1.0 - share
    return 2 * photos - tilt, photos - heading


def bias_test(problem: Problem, solution: Solution, free, group, nu=math.inf) -> tuple:
    """Whether the parameters ``group`` (mask, within ``free``), fitted
    against their priors in ``solution``, differ from zero more than chance:
    a Wald test on the estimates the data alone give, as ``(statistic,
    degrees of freedom, 95 % bound)``; significant when the statistic
    exceeds the bound.

    With the priors' precision P (diagonal, on the group only), the group's
    posterior precision is Q = S + P, S the data's, and its posterior mean
    m = Q⁻¹ S p̂ — so the data's estimate p̂ and W = p̂ᵀ S p̂ = (Qm)ᵀ S⁻¹ (Qm)
    follow from the fit with priors without a second one.  The variance
    components (the photos' own attitude σ) are those of the fit with the
    group: fitted without it, they swallow what it explains and the test
    loses its power.  They are estimated, with ``nu`` degrees of freedom
    (``scale_dof``), so the bound is dof·F(dof, nu), not χ²: with a few
    reference photos a χ² bound lets noise through most of the time
    (``bench/flight_biases.py``).  Parameters the data say nothing about (a
    gimbal follow without flight attitudes) are not counted."""
    idx = np.nonzero(free)[0]
    in_group = group[idx]
    factor = _variance_factor(problem, solution.p, solution.e if solution.photo_sigma.any()
                              else None, free)
    # The group's posterior precision (SCALE units, before the variance factor).
    q = symmetric_inverse((solution.cov / factor)[np.ix_(in_group, in_group)])[0]
    prior = np.diag(_prior_terms(solution.p, free)[0][in_group] ** 2)
    data = q - prior
    informed = np.diag(data) > NO_INFORMATION * np.diag(q)
    dof = int(informed.sum())
    if dof == 0:
        return 0.0, 0, math.inf
    m = solution.p[idx[in_group]] / SCALE[idx[in_group]]
    qm = (q @ m)[informed]
    stat = float(qm @ symmetric_inverse(data[np.ix_(informed, informed)])[0] @ qm) / factor
    return stat, dof, statistics.wald_bound(dof, nu)


def worst_determined(cov, free, p=None, significance=None, max_correlation=0.995):
    """The free parameter (index into NAMES) the data determine worst, or
    None when all are determined.  Parameters with a prior (PRIOR_SIGMA)
    are never the worst: the prior holds them.  A parameter is undetermined
    when its σ exceeds DETERMINED_SIGMA, when it is (almost) perfectly correlated with
    a more important one, or — where ``significance`` asks for it — when the
    estimate ``p`` is not that many σ from zero.  The worst is one (almost)
    perfectly correlated, else the largest σ / DETERMINED_SIGMA (not the
    least important: a flight's position offset must not give way to a
    boresight the photos disagree on); among equals the least important."""
    idx = np.nonzero(free)[0]
    sig = np.sqrt(np.clip(np.diag(cov), 0.0, None)) * SCALE[idx]
    ratio = np.where(np.isfinite(sig), sig / DETERMINED_SIGMA[idx], np.inf)
    with np.errstate(invalid="ignore"):  # an undetermined parameter's infinite σ
        if p is not None and significance is not None:
            weak = (significance[idx] > 0) & (np.abs(p[idx]) < significance[idx] * sig)
            ratio = np.where(weak, np.maximum(ratio, 1.0), ratio)
        d = np.sqrt(np.clip(np.diag(cov), 1e-300, None))
        corr = cov / np.outer(d, d)
    flat = ~np.isfinite(PRIOR_SIGMA[idx])
    for a in range(len(idx)):
        for b in range(a + 1, len(idx)):
            if flat[a] and flat[b] and (not np.isfinite(corr[a, b])
                                        or abs(corr[a, b]) > max_correlation):
                ratio[b] = np.inf
    ratio = np.where(flat, ratio, 0.0)
    worst = ratio.max() if len(ratio) else 0.0
    if worst < 1.0:
        return None
    return int(idx[np.nonzero(ratio == worst)[0][-1]])
