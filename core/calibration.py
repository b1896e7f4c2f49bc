"""Rigorous calibration: what the metadata gets wrong, learnt from reference
photos.

Observations tie pixels to known ground points (UTM grid metres): the four
image corners of a reference footprint polygon, or ground control points
clicked in a photo.  The unknowns are shared by every photo of the camera
and flight:

- camera: boresight (a small rotation vector, camera frame, rad), focal
  scale, principal-point offset (px), a change of k1;
- flight: a camera position offset (east, north, up; a GPS or barometric
  altitude bias).

Before refining, the 24 axis-aligned camera mountings and both yaw sources
(gimbal, flight) are tried — the paper's "view" search done right — so a
reversed gimbal or another maker's axis convention is found automatically.
The fit is a robust Levenberg–Marquardt (soft-L1 loss, iteratively
reweighted) on reprojection residuals in pixels normalised by their expected
error.  Parameters are freed one at a time in order of physical importance
and kept only when the data determines them (σ below a meaningful bound,
normal matrix well conditioned); the others stay at zero and are reported.
Uncertainties come from the Jacobian; every photo also gets a
leave-one-photo-out ground error.
"""

from dataclasses import dataclass, field, replace
import math
from typing import Dict, List, Optional, Sequence

import numpy as np

from . import camera, projection, rotation, terrain
from .projection import Correction, ModelError

# Free parameters, in the order they are tried; with the scale used to
# normalise them (a typical size of the error) and the σ below which the data
# is said to determine them.
PARAMETERS = (
    # name,            scale,  determined when σ <
    ("boresight_x_rad", 0.02, 0.005),
    ("boresight_y_rad", 0.02, 0.005),
    ("boresight_z_rad", 0.02, 0.005),
    ("focal_scale", 0.05, 0.01),
    ("offset_up_m", 5.0, 1.0),
    ("offset_east_m", 5.0, 1.0),
    ("offset_north_m", 5.0, 1.0),
    ("principal_col_px", 20.0, 5.0),
    ("principal_row_px", 20.0, 5.0),
    ("k1_delta", 0.05, 0.01),
)
NAMES = tuple(p[0] for p in PARAMETERS)
SCALE = np.array([p[1] for p in PARAMETERS])
DETERMINED_SIGMA = np.array([p[2] for p in PARAMETERS])

# Expected errors of the observations.
CORNER_GROUND_SIGMA_M = 0.5   # a footprint corner digitised on a map
GCP_GROUND_SIGMA_M = 0.05     # a surveyed ground control point
GCP_PIXEL_SIGMA_PX = 1.0      # where it was clicked in the photo

# A mounting other than DJI's standard must fit clearly better to be chosen:
# rotating the camera 180° about its axis and the reference polygon's corner
# order together gives the same footprint.
MOUNTING_PREFERENCE = 0.5


class CalibrationError(ValueError):
    """The references cannot calibrate; the message says why."""


@dataclass
class Observation:
    """Pixels tied to ground points of one photo (arrays of equal length).

    ``ground`` (N, 3) grid metres; ``col``, ``row`` (N,); ``kind`` "corner" or
    "gcp"; ``feature`` the reference feature's id, for messages; for corner
    polygons with unknown vertex order, ``candidates`` (K, 4, 3) lists the
    possible orders of the ground vertices and the fit picks one.
    """

    photo_index: int
    col: np.ndarray
    row: np.ndarray
    ground: np.ndarray
    kind: str
    feature: str = ""
    candidates: Optional[np.ndarray] = None
    corner_order: Optional[int] = None  # index into candidates once chosen


@dataclass
class PhotoResult:
    photo: str
    kind: str
    residuals_px: List[float]
    residuals_m: List[float]
    uncalibrated_m: List[float]
    loo_m: List[float] = field(default_factory=list)
    corner_order: Optional[int] = None


@dataclass
class RigorousCalibration:
    correction: Correction
    free: List[str]
    fixed: List[str]
    values: Dict[str, float]
    sigma: Dict[str, float]
    photos: List[PhotoResult]
    rmse_px: float
    rmse_m: float
    uncalibrated_rmse_m: float
    loo_rmse_m: float
    loo_median_m: float
    notes: List[str]
    observations: List[Observation] = field(default_factory=list)  # corner orders chosen

    def to_doc(self) -> dict:
        """The method's part of the calibration file (core.calibration_file);
        the caller adds camera and software."""
        c = self.correction
        return {
            "method": "rigorous",
            "parameters": {
                "mounting": c.mounting,
                "mounting_matrix": rotation.mountings()[c.mounting].astype(int).tolist(),
                "yaw_source": c.yaw_source,
                "boresight_rad": list(c.boresight_rad),
                "focal_scale": c.focal_scale,
                "principal_offset_px": list(c.principal_offset_px),
                "k1_delta": c.k1_delta,
                "position_offset_m": list(c.position_offset_m),
                "reference_size": list(c.reference_size) if c.reference_size else None,
            },
            "free": self.free,
            "fixed": self.fixed,
            "sigma": self.sigma,
            "rmse_m": self.rmse_m,
            "rmse_px": self.rmse_px,
            "uncalibrated_rmse_m": self.uncalibrated_rmse_m,
            "loo_rmse_m": self.loo_rmse_m,
            "loo_median_m": self.loo_median_m,
            "notes": self.notes,
            "photos": [{"photo": p.photo, "kind": p.kind, "residuals_px": p.residuals_px,
                        "residuals_m": p.residuals_m, "uncalibrated_m": p.uncalibrated_m,
                        "loo_m": p.loo_m,
                        "rmse_m": _rms(p.residuals_m), "corner_order": p.corner_order}
                       for p in self.photos],
        }


def correction_from_doc(doc: dict) -> Correction:
    """The Correction stored in a rigorous calibration document."""
    p = doc["parameters"]
    try:
        mounting = int(p.get("mounting", 0))
        if not 0 <= mounting < 24:
            raise ValueError("mounting index %d" % mounting)
        yaw_source = p.get("yaw_source", "gimbal")
        if yaw_source not in projection.YAW_SOURCES:
            raise ValueError("yaw source %r" % (yaw_source,))
        ref = p.get("reference_size")
        values = dict(
            boresight_rad=tuple(float(v) for v in p.get("boresight_rad", (0, 0, 0))),
            focal_scale=float(p.get("focal_scale", 1.0)),
            principal_offset_px=tuple(float(v) for v in p.get("principal_offset_px", (0, 0))),
            k1_delta=float(p.get("k1_delta", 0.0)),
            position_offset_m=tuple(float(v) for v in p.get("position_offset_m", (0, 0, 0))),
        )
        if len(values["boresight_rad"]) != 3 or len(values["position_offset_m"]) != 3 \
                or len(values["principal_offset_px"]) != 2:
            raise ValueError("wrong vector length")
        if not all(math.isfinite(v) for v in _flatten(values.values())) \
                or values["focal_scale"] <= 0:
            raise ValueError("non-finite or impossible value")
        return Correction(mounting=mounting, yaw_source=yaw_source,
                          reference_size=tuple(int(v) for v in ref) if ref else None, **values)
    except (TypeError, ValueError) as err:
        raise CalibrationError("invalid rigorous parameters (%s)" % err)


def _flatten(values):
    for v in values:
        if isinstance(v, tuple):
            yield from v
        else:
            yield v


def correction_from_vector(p: np.ndarray, mounting: int, yaw_source: str,
                           reference_size) -> Correction:
    v = dict(zip(NAMES, p))
    return Correction(
        mounting=mounting, yaw_source=yaw_source,
        boresight_rad=(float(v["boresight_x_rad"]), float(v["boresight_y_rad"]),
                       float(v["boresight_z_rad"])),
        focal_scale=1.0 + float(v["focal_scale"]),
        principal_offset_px=(float(v["principal_col_px"]), float(v["principal_row_px"])),
        k1_delta=float(v["k1_delta"]),
        position_offset_m=(float(v["offset_east_m"]), float(v["offset_north_m"]),
                           float(v["offset_up_m"])),
        reference_size=reference_size)


# Vertex orders of a reference polygon, as indices into its 4 vertices giving
# the image corners top-left, top-right, bottom-right, bottom-left.
CORNER_ORDER_AUTO = 0
CORNER_ORDER_TL_BL_BR_TR = 1  # the paper's
CORNER_ORDER_TL_TR_BR_BL = 2
_NAMED_ORDERS = {CORNER_ORDER_TL_BL_BR_TR: [0, 3, 2, 1], CORNER_ORDER_TL_TR_BR_BL: [0, 1, 2, 3]}


def corner_pixels(width: float, height: float):
    """(col, row) of the image corners TL, TR, BR, BL (the corners of the
    image itself, not pixel centres)."""
    return np.array([0.0, width, width, 0.0]), np.array([0.0, 0.0, height, height])


def corner_candidates(vertices) -> np.ndarray:
    """The 8 ways (4 start vertices × 2 windings) a 4-vertex polygon can list
    the corners TL, TR, BR, BL: (8, 4, 3)."""
    v = np.asarray(vertices, dtype=float)
    orders = []
    for start in range(4):
        orders.append([(start + k) % 4 for k in range(4)])
        orders.append([(start - k) % 4 for k in range(4)])
    return v[np.array(orders)]


def corner_observation(photo_index: int, vertices, width: int, height: int,
                       order: int = CORNER_ORDER_AUTO, feature: str = "") -> Observation:
    """The observation of a reference footprint: its 4 vertices (4, 3) are
    the ground points of the image corners, in the given ``order`` (or any
    order, found by the fit, with CORNER_ORDER_AUTO)."""
    col, row = corner_pixels(width, height)
    v = np.asarray(vertices, dtype=float)
    if v.shape != (4, 3):
        raise CalibrationError("%s: a reference footprint needs exactly 4 corners, not %d"
                               % (feature or "polygon", len(v)))
    if order == CORNER_ORDER_AUTO:
        return Observation(photo_index, col, row, v, "corner", feature,
                           candidates=corner_candidates(v))
    if order not in _NAMED_ORDERS:
        raise CalibrationError("unknown corner order %r" % (order,))
    return Observation(photo_index, col, row, v[_NAMED_ORDERS[order]], "corner", feature,
                       corner_order=order)


# -- the observation model, vectorised over all observations ----------------
class _Problem:
    """Everything per observation as flat arrays, for one mounting and yaw
    source: metadata rotation and position of its photo, interior, ground
    point, observed pixel and expected error."""

    def __init__(self, base_models, observations, mounting):
        # R for another mounting: R_enu_from_cam = N·Rz·Ry·Rx·M, so swapping
        # M0 for Mm is a right factor M0ᵀ·Mm on the standard model's R.
        mounts = rotation.mountings()
        swap = mounts[0].T @ mounts[mounting]
        models = [replace(m, R_enu_from_cam=m.R_enu_from_cam @ swap) for m in base_models]
        self.models = models
        idx = np.concatenate([np.full(len(o.col), o.photo_index) for o in observations])
        self.obs_photo = idx
        self.col = np.concatenate([o.col for o in observations]).astype(float)
        self.row = np.concatenate([o.row for o in observations]).astype(float)
        self.ground = np.concatenate([o.ground for o in observations]).astype(float)
        self.is_gcp = np.concatenate([np.full(len(o.col), o.kind == "gcp")
                                      for o in observations])
        self.R = np.stack([models[i].R_enu_from_cam for i in idx])
        self.C = np.stack([models[i].position for i in idx])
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
        rng = np.linalg.norm(self.ground - self.C, axis=1)
        ground_sigma = np.where(self.is_gcp, GCP_GROUND_SIGMA_M, CORNER_GROUND_SIGMA_M)
        pixel_sigma = np.where(self.is_gcp, GCP_PIXEL_SIGMA_PX, 0.0)
        f = 0.5 * (self.fx + self.fy)
        self.sigma_px = np.sqrt(pixel_sigma ** 2 + (ground_sigma * f / np.maximum(rng, 1.0)) ** 2)

    def project(self, p, ground=None):
        """Pixels (col, row) of the ground points under parameters ``p``."""
        v = dict(zip(NAMES, p))
        ground = self.ground if ground is None else ground
        bore = rotation.small_rotation(np.array([v["boresight_x_rad"], v["boresight_y_rad"],
                                                 v["boresight_z_rad"]]))
        offset = np.array([v["offset_east_m"], v["offset_north_m"], v["offset_up_m"]])
        d = ground - (self.C + offset)
        # x_cam = (R_meta · B)ᵀ d = Bᵀ (R_metaᵀ d)
        cam = np.einsum("nji,nj->ni", self.R, d) @ bore
        z = cam[:, 2]
        front = z > 1e-9
        zs = np.where(front, z, 1e-9)
        x, y = cam[:, 0] / zs, cam[:, 1] / zs
        lens = _ArrayLens(self.k["k1"] + v["k1_delta"], self.k["k2"], self.k["k3"],
                          self.k["p1"], self.k["p2"])
        xd, yd = camera.distort(lens, x, y)
        s = 1.0 + v["focal_scale"]
        dcol = v["principal_col_px"] * self.width / self.ref_size[0]
        drow = v["principal_row_px"] * self.height / self.ref_size[1]
        col = self.cx + dcol + s * self.fx * xd
        row = self.cy + drow + s * self.fy * yd
        # Behind the camera: a large, finite residual keeps the fit away.
        col = np.where(front, col, self.cx + 1e4 * np.sign(x + 1e-12))
        row = np.where(front, row, self.cy + 1e4)
        return col, row

    def residuals(self, p, ground=None):
        col, row = self.project(p, ground)
        return np.concatenate([(col - self.col) / self.sigma_px,
                               (row - self.row) / self.sigma_px])


@dataclass
class _ArrayLens:
    """Distortion coefficients as arrays, for camera.distort."""

    k1: np.ndarray
    k2: np.ndarray
    k3: np.ndarray
    p1: np.ndarray
    p2: np.ndarray


# -- robust Levenberg–Marquardt ---------------------------------------------
def _soft_l1_weights(r):
    """IRLS weights of the soft-L1 loss ρ(s) = 2(√(1+s) − 1), s = r²."""
    return 1.0 / np.sqrt(1.0 + r * r)


def _soft_l1_cost(r):
    return float(np.sum(2.0 * (np.sqrt(1.0 + r * r) - 1.0)))


def levenberg_marquardt(fun, p0, free, max_iter=60, tol=1e-10):
    """Minimise the soft-L1 cost of ``fun(p)`` over the parameters ``free``
    (a boolean mask), in units of SCALE.  Returns (p, covariance of the free
    parameters in their own units, cost, residuals)."""
    p = np.array(p0, dtype=float)
    free_idx = np.nonzero(free)[0]
    r = fun(p)
    cost = _soft_l1_cost(r)
    lam = 1e-3
    jac = None
    for _ in range(max_iter):
        jac = _jacobian(fun, p, r, free_idx)
        w = _soft_l1_weights(r)
        a = jac.T @ (jac * w[:, None])
        g = jac.T @ (w * r)
        improved = False
        while lam < 1e12:
            damp = a + lam * np.diag(np.diag(a) + 1e-12)
            try:
                step = -np.linalg.solve(damp, g)
            except np.linalg.LinAlgError:
                lam *= 10.0
                continue
            trial = p.copy()
            trial[free_idx] += step * SCALE[free_idx]
            r_trial = fun(trial)
            cost_trial = _soft_l1_cost(r_trial)
            if cost_trial < cost:
                improved = True
                converged = cost - cost_trial < tol * (1.0 + cost) or np.max(np.abs(step)) < 1e-9
                p, r, cost = trial, r_trial, cost_trial
                lam = max(lam / 3.0, 1e-9)
                break
            lam *= 4.0
        if not improved or converged:
            break
    jac = _jacobian(fun, p, r, free_idx)
    w = _soft_l1_weights(r)
    a = jac.T @ (jac * w[:, None])
    dof = max(len(r) - len(free_idx), 1)
    # The a-posteriori variance factor, but never below the a-priori one: exact
    # synthetic references must not make every parameter look determined.
    s2 = max(float(np.sum(w * r * r)) / dof, 1.0)
    try:
        cov = np.linalg.inv(a + 1e-9 * np.eye(len(free_idx))) * s2
    except np.linalg.LinAlgError:
        cov = np.full((len(free_idx), len(free_idx)), np.inf)
    return p, cov, cost, r


def _jacobian(fun, p, r, free_idx, h=1e-6):
    """Forward differences in normalised parameter units."""
    jac = np.empty((len(r), len(free_idx)))
    for j, i in enumerate(free_idx):
        q = p.copy()
        q[i] += h * SCALE[i]
        jac[:, j] = (fun(q) - r) / h
    return jac


# -- the calibration ----------------------------------------------------------
def calibrate(metas: Sequence, observations: Sequence[Observation], epsg: int,
              ground=None, takeoff_z: Optional[float] = None,
              mountings: Optional[Sequence[int]] = None,
              yaw_sources: Sequence[str] = projection.YAW_SOURCES,
              leave_one_out: bool = True, feedback=None) -> RigorousCalibration:
    """Fit the Correction of a camera from reference photos.

    ``metas`` are the reference photos' metadata; ``observations`` tie their
    pixels to ground points in the UTM grid ``epsg``; ``ground`` (Plane, Dem,
    or None: the horizontal plane through each reference point) is what
    ground errors are measured on.  ``feedback`` optionally gets
    ``progress(fraction, text)`` calls and is asked ``canceled()``.
    """
    notes: List[str] = []
    if not observations:
        raise CalibrationError("no reference observations")
    used = sorted({o.photo_index for o in observations})
    n_obs = sum(len(o.col) for o in observations)
    mountings = list(range(24)) if mountings is None else list(mountings)
    base = {}
    for yaw_source in yaw_sources:
        try:
            base[yaw_source] = [projection.photo_model(m, Correction(yaw_source=yaw_source),
                                                       epsg=epsg, takeoff_z=takeoff_z)
                                for m in metas]
        except ModelError as err:
            if yaw_source == "gimbal":
                bad = next(m for m in metas if _model_error(m, epsg, takeoff_z))
                raise CalibrationError("%s: %s" % (bad.photo, err))
    if not base:
        raise CalibrationError("no reference photo has the metadata a camera model needs")

    # 1. Mounting, yaw source and polygon corner orders, with zero correction.
    candidates = []
    for yaw_source, models in base.items():
        for mounting in mountings:
            obs = _choose_corner_orders(models, observations, mounting)
            problem = _Problem(models, obs, mounting)
            cost = _soft_l1_cost(problem.residuals(np.zeros(len(NAMES))))
            candidates.append((cost, mounting, yaw_source, obs, problem))
    candidates.sort(key=lambda c: c[0])
    # Refine the boresight of the few best before comparing: a small boresight
    # error can make the right mounting look worse than a wrong one.
    boresight = np.zeros(len(NAMES), dtype=bool)
    boresight[:3] = True
    refined = []
    for _, mounting, yaw_source, obs, problem in candidates[:6]:
        _, _, cost, _ = levenberg_marquardt(problem.residuals, np.zeros(len(NAMES)), boresight,
                                            max_iter=15)
        refined.append((cost, mounting, yaw_source, obs, problem))
    best = min(refined, key=lambda c: c[0])
    standard = [c for c in refined if c[1] == 0 and c[2] == "gimbal"]
    if standard and best[0] > MOUNTING_PREFERENCE * standard[0][0]:
        best = standard[0]
    _, mounting, yaw_source, observations, problem = best
    models = base[yaw_source]
    if mounting != 0 or yaw_source != "gimbal":
        notes.append("camera mounting %d with %s yaw fits clearly better than DJI's standard"
                     % (mounting, yaw_source))
    _progress(feedback, 0.3, "mounting and yaw source chosen")

    # 2. Fit everything the observations could hold, then hold fixed, one at
    # a time and least important first, what the data does not determine.
    free = np.ones(len(NAMES), dtype=bool)
    has_lens = any(m.dewarp is not None for m in metas)
    if not has_lens and n_obs < 20:
        free[NAMES.index("k1_delta")] = False  # learning a lens needs many points
    while 2 * n_obs < free.sum() + 1:
        drop = np.nonzero(free)[0][-1]
        free[drop] = False
        notes.append("too few observations (%d points) to fit %s" % (n_obs, NAMES[drop]))
    p = np.zeros(len(NAMES))
    while True:
        if _canceled(feedback):
            raise CalibrationError("cancelled")
        p, cov, _, _ = levenberg_marquardt(problem.residuals, p, free)
        if not free.any():
            break
        undetermined = _undetermined(cov, free)
        if not undetermined:
            break
        drop = undetermined[-1]  # the least important of them
        free[drop] = False
        p[drop] = 0.0
    fixed = [n for n, f in zip(NAMES, free) if not f]
    if not free.any():
        notes.append("the references determine no parameter; the metadata is used as is")
    _progress(feedback, 0.6, "parameters fitted")

    sig_all = np.full(len(NAMES), np.nan)
    sig_all[free] = np.sqrt(np.clip(np.diag(cov), 0, None)) * SCALE[free]
    correction = correction_from_vector(p, mounting, yaw_source, problem.ref_size)
    uncalibrated = Correction()

    # 3. Residuals per photo, in pixels and on the ground; uncalibrated too.
    col, row = problem.project(p)
    px = np.hypot(col - problem.col, row - problem.row)
    photos: Dict[int, PhotoResult] = {}
    start = 0
    for o in observations:
        n = len(o.col)
        meta = metas[o.photo_index]
        res = photos.setdefault(o.photo_index, PhotoResult(
            photo=meta.photo, kind=o.kind, residuals_px=[], residuals_m=[], uncalibrated_m=[],
            corner_order=o.corner_order))
        res.residuals_px += [float(v) for v in px[start:start + n]]
        res.residuals_m += _ground_errors(meta, o, correction, epsg, ground, takeoff_z)
        res.uncalibrated_m += _ground_errors(meta, o, uncalibrated, epsg, ground, takeoff_z)
        start += n

    # 4. Leave one photo out: refit without it, measure it.
    if leave_one_out and len(used) > 1:
        for k, photo_index in enumerate(used):
            if _canceled(feedback):
                raise CalibrationError("cancelled")
            rest = [o for o in observations if o.photo_index != photo_index]
            sub = _Problem(models, rest, mounting)
            p_loo, _, _, _ = levenberg_marquardt(sub.residuals, p, free, max_iter=20)
            loo = correction_from_vector(p_loo, mounting, yaw_source, problem.ref_size)
            photos[photo_index].loo_m = [
                e for o in observations if o.photo_index == photo_index
                for e in _ground_errors(metas[photo_index], o, loo, epsg, ground, takeoff_z)]
            _progress(feedback, 0.6 + 0.4 * (k + 1) / len(used), "leave-one-out")
    else:
        notes.append("the leave-one-photo-out error needs at least two reference photos")

    results = [photos[i] for i in used]
    all_m = np.concatenate([r.residuals_m for r in results])
    unc_m = np.concatenate([r.uncalibrated_m for r in results])
    loo_m = np.concatenate([r.loo_m for r in results]) if any(r.loo_m for r in results) \
        else np.array([])
    return RigorousCalibration(
        correction=correction, free=[n for n, f in zip(NAMES, free) if f], fixed=fixed,
        values=dict(zip(NAMES, map(float, p))),
        sigma={n: float(s) for n, s, f in zip(NAMES, sig_all, free) if f},
        photos=results, rmse_px=_rms(px), rmse_m=_rms(all_m),
        uncalibrated_rmse_m=_rms(unc_m),
        loo_rmse_m=_rms(loo_m) if loo_m.size else math.nan,
        loo_median_m=float(np.median(loo_m)) if loo_m.size else math.nan, notes=notes,
        observations=list(observations))


def _model_error(meta, epsg, takeoff_z) -> bool:
    try:
        projection.photo_model(meta, epsg=epsg, takeoff_z=takeoff_z)
        return False
    except ModelError:
        return True


def _undetermined(cov, free, max_correlation=0.995):
    """Indices (into NAMES, in order) of free parameters the data does not
    determine: σ above DETERMINED_SIGMA, or (almost) perfectly correlated
    with a more important one."""
    idx = np.nonzero(free)[0]
    sig = np.sqrt(np.clip(np.diag(cov), 0.0, None)) * SCALE[idx]
    bad = set(idx[~(np.isfinite(sig) & (sig < DETERMINED_SIGMA[idx]))])
    d = np.sqrt(np.clip(np.diag(cov), 1e-300, None))
    corr = cov / np.outer(d, d)
    for a in range(len(idx)):
        for b in range(a + 1, len(idx)):
            if not np.isfinite(corr[a, b]) or abs(corr[a, b]) > max_correlation:
                bad.add(idx[b])
    return sorted(bad)


def _progress(feedback, fraction, text):
    if feedback is not None:
        feedback.progress(fraction, text)


def _canceled(feedback) -> bool:
    return feedback is not None and feedback.canceled()


def _rms(values) -> float:
    values = np.asarray(values, dtype=float)
    return float(np.sqrt(np.mean(values * values))) if values.size else math.nan


def _choose_corner_orders(models, observations, mounting):
    """Observations with each polygon's vertex order fixed: the order whose
    vertices project nearest to the image corners under the metadata model
    with this mounting."""
    swap = rotation.mountings()[0].T @ rotation.mountings()[mounting]
    chosen = []
    for o in observations:
        if o.candidates is None:
            chosen.append(o)
            continue
        base = models[o.photo_index]
        model = replace(base, R_enu_from_cam=base.R_enu_from_cam @ swap)
        verts = o.candidates.reshape(-1, 3)
        col, row, front, _, _ = projection.ground_to_pixel(model, verts)
        k = len(o.candidates)
        col, row, front = col.reshape(k, -1), row.reshape(k, -1), front.reshape(k, -1)
        cost = np.where(front.all(1),
                        np.nansum((col - o.col) ** 2 + (row - o.row) ** 2, axis=1), np.inf)
        best = int(np.argmin(cost))
        chosen.append(replace(o, ground=o.candidates[best], candidates=None, corner_order=best))
    return chosen


def _ground_errors(meta, obs: Observation, correction, epsg, ground, takeoff_z) -> List[float]:
    """Horizontal distances (m) between where each observed pixel's ray meets
    the ground and its reference ground point.  Without a ground model the
    ray is cut by the horizontal plane through the reference point itself, so
    the error is the camera model's alone.  Rays that miss are left out."""
    model = projection.photo_model(meta, correction, epsg=epsg, takeoff_z=takeoff_z)
    rays = projection.pixel_rays(model, obs.col, obs.row)
    if ground is None:
        dz = rays[:, 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (obs.ground[:, 2] - model.position[2]) / dz
        ok = (dz < 0) & (t > 0)
        points = model.position + np.where(ok, t, 0.0)[:, None] * rays
    else:
        points, ok, _ = terrain.intersect(ground, model.position, rays)
    err = np.hypot(points[:, 0] - obs.ground[:, 0], points[:, 1] - obs.ground[:, 1])
    return [float(e) for e in err[ok]]
