"""Rigorous calibration: what the metadata gets wrong, learnt from reference
photos.

Observations tie pixels to known ground points (UTM grid metres): the four
image corners of a reference footprint polygon, or ground control points
clicked in a photo.  The unknowns are shared by every photo of the camera
and flight:

- camera: boresight (a small rotation vector, camera frame, rad), focal
  scale, principal-point offset (px), a change of k1;
- flight: a camera position offset (east, north, up; a GPS or barometric
  altitude bias);
- attitude biases that a camera-frame boresight cannot hold when the photos
  look in different directions: a level tilt of every camera in the grid
  frame (about east and north: the attitude reference's level is off) and
  the gimbal's follow of the aircraft body's lean (the camera leans a few
  per cent of what the aircraft leans to accelerate or hold against the
  wind, while the gimbal angles say level);
- a time offset between the exposure and its position's time stamp (the
  position moves by it times the velocity the drone reports).

Most flights show none of the last three, so they are fitted against
zero-mean priors and each kept only when a Wald test (95 %) finds it
significant.

Before refining, the 24 axis-aligned camera mountings and both yaw sources
(gimbal, flight) are tried — the paper's "view" search done right — so a
reversed gimbal or another maker's axis convention is found automatically.
The fit (``core.adjustment``) is a robust Levenberg–Marquardt (soft-L1
loss) on reprojection residuals normalised by their expected error, with
each photo's own attitude and position errors as random effects whose σ are
estimated from the data.  Parameters are fitted only when the data determine
them: all are fitted, then, worst first, those whose σ exceeds a meaningful
bound, that are almost perfectly correlated with a more important one, or
that would override trusted metadata (RTK positions, DJI's factory lens
calibration) without a clear (3σ) reason are held at zero, and reported.
Uncertainties come from the Jacobian; every photo also gets a
leave-one-photo-out ground error.
"""

import math
from dataclasses import dataclass, field, replace
from typing import Dict, List, Optional, Sequence

import numpy as np

# CalibrationError (core.errors) is also imported from here by the callers.
from ..codes import Method, ObservationKind
from ..errors import QT_TRANSLATE_NOOP, CalibrationError
from ..geometry import rotation, terrain
from . import projection
from .adjustment import (
    ATTITUDE_PRIOR_RAD,
    FLIGHT_BIASES,
    NAMES,
    RTK_FIXED,
    SCALE,
    Problem,
    bias_test,
    leave_one_photo_out,
    position_prior,
    scale_dof,
    soft_l1_cost,
    solve,
    trusted_significance,
    worst_determined,
)
from .projection import Correction, ModelError

# Below these photo-to-photo changes (rms) of the aircraft's lean and
# velocity, the gimbal follow and the time offset are not told apart from a
# level tilt and a position offset.
MIN_LEAN_SPREAD_RAD = math.radians(1.0)
MIN_VELOCITY_SPREAD_MPS = 1.0

# A mounting other than DJI's standard must fit clearly better to be chosen:
# rotating the camera 180° about its axis and the reference polygon's corner
# order together gives the same footprint.
MOUNTING_PREFERENCE = 0.5


@dataclass
class Observation:
    """Pixels tied to ground points of one photo (arrays of equal length).

    ``ground`` (N, 3) grid metres; ``col``, ``row`` (N,); ``kind`` an
    ``ObservationKind``; ``feature`` the reference feature's id, for messages; for corner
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
            # Version 1 readers know no attitude biases: files with them are 2.
            "version": 2 if any(c.level_tilt_rad) or c.gimbal_follow or c.time_offset_s else 1,
            "method": Method.RIGOROUS.value,
            "parameters": {
                "mounting": c.mounting,
                "mounting_matrix": rotation.mountings()[c.mounting].astype(int).tolist(),
                "yaw_source": c.yaw_source,
                "boresight_rad": list(c.boresight_rad),
                "focal_scale": c.focal_scale,
                "principal_offset_px": list(c.principal_offset_px),
                "k1_delta": c.k1_delta,
                "position_offset_m": list(c.position_offset_m),
                "level_tilt_rad": list(c.level_tilt_rad),
                "gimbal_follow": c.gimbal_follow,
                "time_offset_s": c.time_offset_s,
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
            raise CalibrationError(QT_TRANSLATE_NOOP(
                "core", "invalid rigorous parameters (mounting index {0:d})"), mounting)
        yaw_source = p.get("yaw_source", "gimbal")
        if yaw_source not in projection.YAW_SOURCES:
            raise CalibrationError(QT_TRANSLATE_NOOP(
                "core", "invalid rigorous parameters (yaw source {0!r})"), yaw_source)
        ref = p.get("reference_size")
        values = dict(
            boresight_rad=tuple(float(v) for v in p.get("boresight_rad", (0, 0, 0))),
            focal_scale=float(p.get("focal_scale", 1.0)),
            principal_offset_px=tuple(float(v) for v in p.get("principal_offset_px", (0, 0))),
            k1_delta=float(p.get("k1_delta", 0.0)),
            position_offset_m=tuple(float(v) for v in p.get("position_offset_m", (0, 0, 0))),
            level_tilt_rad=tuple(float(v) for v in p.get("level_tilt_rad", (0, 0))),
            gimbal_follow=float(p.get("gimbal_follow", 0.0)),
            time_offset_s=float(p.get("time_offset_s", 0.0)),
        )
        if len(values["boresight_rad"]) != 3 or len(values["position_offset_m"]) != 3 \
                or len(values["principal_offset_px"]) != 2 or len(values["level_tilt_rad"]) != 2:
            raise CalibrationError(QT_TRANSLATE_NOOP(
                "core", "invalid rigorous parameters (wrong vector length)"))
        if not all(math.isfinite(v) for v in _flatten(values.values())) \
                or values["focal_scale"] <= 0:
            raise CalibrationError(QT_TRANSLATE_NOOP(
                "core", "invalid rigorous parameters (non-finite or impossible value)"))
        return Correction(mounting=mounting, yaw_source=yaw_source,
                          reference_size=tuple(int(v) for v in ref) if ref else None, **values)
    except CalibrationError:
        raise
    except (TypeError, ValueError) as err:  # a value int() or float() cannot read
        raise CalibrationError(QT_TRANSLATE_NOOP("core", "invalid rigorous parameters ({0})"),
                               err) from err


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
        level_tilt_rad=(float(v["level_east_rad"]), float(v["level_north_rad"])),
        gimbal_follow=float(v["gimbal_follow"]),
        time_offset_s=float(v["time_offset_s"]),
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
        raise CalibrationError(QT_TRANSLATE_NOOP(
            "core", "{0}: a reference footprint needs exactly 4 corners, not {1:d}"),
            feature or "polygon", len(v))
    if order == CORNER_ORDER_AUTO:
        return Observation(photo_index, col, row, v, ObservationKind.CORNER, feature,
                           candidates=corner_candidates(v))
    if order not in _NAMED_ORDERS:
        raise CalibrationError(QT_TRANSLATE_NOOP("core", "unknown corner order {0!r}"), order)
    return Observation(photo_index, col, row, v[_NAMED_ORDERS[order]], ObservationKind.CORNER,
                       feature, corner_order=order)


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
        raise CalibrationError(QT_TRANSLATE_NOOP("core", "no reference observations"))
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
                raise CalibrationError(QT_TRANSLATE_NOOP("core", "{0}: {1}"), bad.photo,
                                       err) from err
    if not base:
        raise CalibrationError(QT_TRANSLATE_NOOP(
            "core", "no reference photo has the metadata a camera model needs"))

    # 1. Mounting, yaw source and polygon corner orders, with zero correction.
    candidates = []
    for yaw_source, models in base.items():
        standard = Problem(models, _first_orders(observations))
        corners = _CornerChoice(models, observations)
        for mounting in mountings:
            obs, points = corners.choose(mounting)
            problem = standard.variant(mounting, points)
            cost = soft_l1_cost(problem.residuals(np.zeros(len(NAMES))))
            candidates.append((cost, mounting, yaw_source, obs, problem))
    candidates.sort(key=lambda c: c[0])
    # Refine the boresight of the few best before comparing: a small boresight
    # error can make the right mounting look worse than a wrong one.
    boresight = np.zeros(len(NAMES), dtype=bool)
    boresight[:3] = True
    refined = []
    for _, mounting, yaw_source, obs, problem in candidates[:6]:
        cost = solve(problem, np.zeros(len(NAMES)), boresight, max_iter=15).cost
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

    # 2. Which parameters to fit: what the observations could hold, then what
    # the data determine (``_select_parameters``).
    allowed = np.ones(len(NAMES), dtype=bool)
    convergence = [m.convergence_deg for m in models]
    lean = projection.body_tilts(metas, convergence)
    velocity = projection.velocities(metas, convergence)
    # The gimbal follow and the time offset are told apart from a level tilt
    # and a position offset only by how the lean and the velocity change
    # from photo to photo; without flight attitudes or speeds, or when they
    # hardly change, they are not fitted.
    for name, values, bound, change_text, scale in (
            ("gimbal_follow", lean, MIN_LEAN_SPREAD_RAD, "lean changes by %.2g°",
             math.degrees(1.0)),
            ("time_offset_s", velocity, MIN_VELOCITY_SPREAD_MPS,
             "velocity changes by %.2g m/s", 1.0)):
        change = _rms_change(values[used])
        if change < bound:
            allowed[NAMES.index(name)] = False
            if values.any():
                notes.append("%s not fitted: the aircraft's %s (rms) between the reference "
                             "photos" % (name, change_text % (change * scale)))
    has_lens = any(m.dewarp is not None for m in metas)
    if not has_lens and n_obs < 20:
        allowed[NAMES.index("k1_delta")] = False  # learning a lens needs many points
    while 2 * n_obs < allowed.sum() + 1:
        drop = np.nonzero(allowed)[0][-1]
        allowed[drop] = False
        notes.append("too few observations (%d points) to fit %s" % (n_obs, NAMES[drop]))
    solution, free = _select_parameters(models, observations, mounting, allowed, metas,
                                        (lean, velocity), notes, feedback)
    p, cov = solution.p, solution.cov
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

    # 4. Leave one photo out: the fit without it, measured on it.
    if leave_one_out and len(used) > 1:
        loo_p = leave_one_photo_out(problem, solution, free)
        for k, photo_index in enumerate(used):
            if _canceled(feedback):
                raise CalibrationError(QT_TRANSLATE_NOOP("core", "cancelled"))
            loo = correction_from_vector(loo_p[photo_index], mounting, yaw_source,
                                         problem.ref_size)
            photos[photo_index].loo_m = [
                e for o in observations if o.photo_index == photo_index
                for e in _ground_errors(metas[photo_index], o, loo, epsg, ground, takeoff_z)]
            _progress(feedback, 0.6 + 0.4 * (k + 1) / len(used), "leave-one-out")
    elif leave_one_out:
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


def _select_parameters(models, observations, mounting, allowed, metas, motion, notes,
                       feedback):
    """Fit everything allowed, then hold fixed, one at a time and worst
    first (``adjustment.worst_determined``), what the data do not determine.
    The flight biases (``adjustment.FLIGHT_BIASES``: level tilt, gimbal
    follow, time offset — effects of some flights, not of most) are fitted
    against their priors and each kept only when a Wald test finds it
    significant; the fit is redone without those that are not, and with
    every other allowed parameter free again: one held because a rejected
    bias could have taken its part (a boresight against a level tilt) is
    determined without it.  ``motion``
    is (body lean, velocity) per photo; the tests' outcomes go to ``notes``.
    Returns the final Solution and its free mask."""
    problem = Problem(models, observations, mounting, *motion)
    photo_sigma = np.hstack([np.tile(ATTITUDE_PRIOR_RAD, (len(metas), 1)),
                             position_prior(metas)])
    estimate_position = np.array([m.rtk_flag != RTK_FIXED for m in metas])
    significance = trusted_significance(metas)
    free = allowed.copy()
    sol = _fit_determined(problem, free, np.zeros(len(NAMES)), photo_sigma, None, 3,
                          estimate_position, significance, feedback)
    drop = np.zeros(len(NAMES), dtype=bool)
    for group in FLIGHT_BIASES:
        biases = np.isin(NAMES, group) & free
        if not biases.any():
            continue
        nu = scale_dof(problem, free, biases, estimate_position)
        stat, dof, bound = bias_test(problem, sol, free, biases, nu)
        significant = stat > bound
        if dof:
            notes.append("%s: %s (Wald statistic %.1f, %s)" % (
                ", ".join(n for n, b in zip(NAMES, biases) if b),
                "significant, fitted" if significant else "not significant, held at zero",
                stat, _bound_text(bound, nu)))
        if not significant:
            drop |= biases
    if drop.any():
        free = allowed & ~drop
        sol = _fit_determined(problem, free, np.where(drop, 0.0, sol.p), sol.photo_sigma,
                              sol.e, 1, estimate_position, significance, feedback)
    return sol, free


def _fit_determined(problem, free, p, photo_sigma, e, rounds, estimate_position,
                    significance, feedback):
    """Solve, then hold fixed the worst determined parameter (``free`` is
    changed in place) and solve again, until all left are determined.  The
    first solve estimates the variance components in ``rounds``, the
    others refine them in one."""
    while True:
        if _canceled(feedback):
            raise CalibrationError(QT_TRANSLATE_NOOP("core", "cancelled"))
        sol = solve(problem, p, free, photo_sigma, estimate_position, rounds=rounds, e0=e)
        photo_sigma, e, rounds = sol.photo_sigma, sol.e, 1
        if not free.any():
            return sol
        drop = worst_determined(sol.cov, free, sol.p, significance)
        if drop is None:
            return sol
        free[drop] = False
        p = sol.p.copy()
        p[drop] = 0.0


def _bound_text(bound, nu) -> str:
    """The test's bound for the notes, with the degrees of freedom the
    photos' σ had."""
    if math.isinf(nu):
        return "95 %% bound %.1f" % bound
    if math.isinf(bound):
        return "untestable: the photos' own errors leave %g degrees of freedom" % nu
    return "95 %% bound %.1f with the photos' σ from %g degrees of freedom" % (bound, nu)


def _progress(feedback, fraction, text):
    if feedback is not None:
        feedback.progress(fraction, text)


def _canceled(feedback) -> bool:
    return feedback is not None and feedback.canceled()


def _rms_change(vectors) -> float:
    """The rms distance of vectors (n, 3) from their mean."""
    change = vectors - vectors.mean(axis=0)
    return float(np.sqrt(np.mean(np.sum(change * change, axis=1))))


def _rms(values) -> float:
    values = np.asarray(values, dtype=float)
    return float(np.sqrt(np.mean(values * values))) if values.size else math.nan


def _first_orders(observations):
    """Observations with every polygon's first candidate order (a start)."""
    return [o if o.candidates is None else replace(o, ground=o.candidates[0])
            for o in observations]


class _CornerChoice:
    """Each polygon's vertex order under a mounting: the order whose vertices
    project nearest to the image corners under the metadata model.  All
    candidate vertices of all polygons are projected at once."""

    def __init__(self, models, observations):
        self.observations = list(observations)
        self.polygons = [i for i, o in enumerate(observations) if o.candidates is not None]
        pseudo = [Observation(o.photo_index, np.tile(o.col, len(o.candidates)),
                              np.tile(o.row, len(o.candidates)),
                              o.candidates.reshape(-1, 3), o.kind)
                  for o in (observations[i] for i in self.polygons)]
        self.problem = Problem(models, pseudo) if pseudo else None

    def choose(self, mounting):
        """(observations with orders fixed, their ground points stacked)."""
        chosen = list(self.observations)
        if self.problem is not None:
            col, row = self.problem.variant(mounting).project(np.zeros(len(NAMES)))
            start = 0
            for i in self.polygons:
                o = self.observations[i]
                k, m = o.candidates.shape[:2]
                c = col[start:start + k * m].reshape(k, m)
                r = row[start:start + k * m].reshape(k, m)
                start += k * m
                cost = np.sum((c - o.col) ** 2 + (r - o.row) ** 2, axis=1)
                best = int(np.argmin(cost))
                chosen[i] = replace(o, ground=o.candidates[best], candidates=None,
                                    corner_order=best)
        return chosen, np.concatenate([o.ground for o in chosen])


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
