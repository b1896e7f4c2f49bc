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

The references are the user's own data, often wrong.  What cannot
calibrate is refused with a CalibrationError saying what is wrong and what
to check, every bad photo named at once: references on one photo only, on
one line or at one place, above the cameras out of their view, farther
from a photo's footprint than its metadata can be off, control points no
camera pose fits.  A reference photo whose residuals stand far out from the
others' (a yaw half a turn off, another photo's references) is left out of
the fit and named in the warnings, its residuals shown under the
calibration without it.  References that determine nothing are a warning,
with the likely reason; a mounting or yaw source the search chose is a
determined parameter, reported with its evidence.
"""

import math
from dataclasses import dataclass, field, replace
from typing import Dict, List, Optional, Sequence

import numpy as np

# CalibrationError (core.errors) is also imported from here by the callers.
from ..codes import Method, ObservationKind
from ..errors import QT_TRANSLATE_NOOP, CalibrationError
from ..geometry import rotation, terrain
from . import projection, uncertainty
from .adjustment import (
    ATTITUDE_PARAMETERS,
    ATTITUDE_PRIOR_RAD,
    FLIGHT_BIASES,
    NAMES,
    OFFSETS,
    POSITION_PARAMETERS,
    RTK_FIXED,
    SCALE,
    Problem,
    attitude_dof_split,
    bias_test,
    free_resection,
    held_sensitivity,
    leave_one_photo_out,
    mounting_swap,
    photo_misfit,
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
    left_out: bool = False  # left out of the fit (an outlier), its residuals under it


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
    notes: List[str]   # the warnings first
    observations: List[Observation] = field(default_factory=list)  # corner orders chosen
    warnings: List[str] = field(default_factory=list)  # the notes the user must see
    # A mounting or yaw source other than DJI's standard chosen: the RMS (px,
    # a boresight fitted) of the chosen and of the standard (None: not tried).
    search_rms_px: Optional[tuple] = None
    # What error propagation needs (core.rigorous.uncertainty.uncertainty_doc).
    uncertainty: Optional[dict] = None

    @property
    def determines_nothing(self) -> bool:
        """No parameter fitted and DJI's standard mounting and yaw kept: the
        metadata are used as they are."""
        return not self.free and self.search_rms_px is None

    def to_doc(self) -> dict:
        """The method's part of the calibration file (core.calibration_file);
        the caller adds camera and software."""
        c = self.correction
        biases = any(c.level_tilt_rad) or c.gimbal_follow or c.time_offset_s
        doc = {
            # Version 1 readers know no attitude biases: files with them are
            # 2; files with the fit's uncertainty (error bars) are 3.
            "version": 3 if self.uncertainty else 2 if biases else 1,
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
            "rmse_m": _finite_or_none(self.rmse_m),
            "rmse_px": _finite_or_none(self.rmse_px),
            "uncalibrated_rmse_m": _finite_or_none(self.uncalibrated_rmse_m),
            "loo_rmse_m": _finite_or_none(self.loo_rmse_m),
            "loo_median_m": _finite_or_none(self.loo_median_m),
            "notes": self.notes,
            "warnings": self.warnings,
            "photos": [{"photo": p.photo, "kind": p.kind, "residuals_px": p.residuals_px,
                        "residuals_m": p.residuals_m, "uncalibrated_m": p.uncalibrated_m,
                        "loo_m": p.loo_m, "rmse_m": _finite_or_none(_rms(p.residuals_m)),
                        "corner_order": p.corner_order, "left_out": p.left_out}
                       for p in self.photos],
        }
        if self.uncertainty:
            doc["uncertainty"] = self.uncertainty
        return doc


def _finite_or_none(value):
    """A number for the calibration file, which holds no NaN (None instead)."""
    return value if math.isfinite(value) else None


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

    References that cannot calibrate are refused with a CalibrationError
    saying what is wrong and what to check (``_check_spread``,
    ``_check_references``); a reference photo whose residuals stand far out
    from the others' is left out of the fit, named in the warnings
    (``_outlier``).
    """
    try:
        return _calibrate(metas, observations, epsg, ground, takeoff_z, mountings,
                          yaw_sources, leave_one_out, feedback)
    except np.linalg.LinAlgError as err:
        # The last resort: the checks of the references and the adjustment's
        # pseudo-inverses leave no singular system; should one be left, the
        # user reads what to check, not a traceback.
        raise CalibrationError(QT_TRANSLATE_NOOP(
            "core", "the references give equations that cannot be solved ({0}): check that "
                    "each lies on the photo it names and that they spread over the photos"),
            str(err)) from err


def _calibrate(metas, observations, epsg, ground, takeoff_z, mountings, yaw_sources,
               leave_one_out, feedback) -> RigorousCalibration:
    notes: List[str] = []
    warnings: List[str] = []
    if not observations:
        raise CalibrationError(QT_TRANSLATE_NOOP("core", "no reference observations"))
    used = sorted({o.photo_index for o in observations})
    if len(used) < 2:
        raise CalibrationError(QT_TRANSLATE_NOOP(
            "core", "references on one photo only ({0}): the camera's errors cannot be told "
                    "from that photo's own attitude and position errors; add references on "
                    "more photos (best several, on both flight directions)"),
            metas[used[0]].photo)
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
    metadata_models = base.get("gimbal") or next(iter(base.values()))
    _check_spread(metadata_models, observations)
    _check_heights(metas, metadata_models, observations)

    # 1. Mounting, yaw source and polygon corner orders, with zero correction.
    mounting, yaw_source, observations, search_rms_px = _search(base, observations, mountings)
    models = base[yaw_source]
    chosen = mounting != 0 or yaw_source != "gimbal"
    if chosen:
        evidence = "" if search_rms_px[1] is None else (
            ": with a boresight fitted, the references fit it with RMS %.1f px against "
            "%.1f px under DJI's standard (mounting 0, gimbal yaw)" % search_rms_px)
        notes.append("camera mounting %d with %s yaw chosen, fitting clearly better than DJI's "
                     "standard%s" % (mounting, yaw_source, evidence))
    _progress(feedback, 0.3, "mounting and yaw source chosen")
    _check_references(metas, models, observations, mounting)

    # 2. Which parameters to fit (``_fit``); a reference photo whose residuals
    # stand far out is left out and the fit redone without it (``_outlier``).
    convergence = [m.convergence_deg for m in models]
    motion = (projection.body_tilts(metas, convergence),
              projection.velocities(metas, convergence))
    prior_sigma = np.hstack([np.tile(ATTITUDE_PRIOR_RAD, (len(metas), 1)),
                             position_prior(metas)])
    kept = list(observations)
    left_out: List[int] = []
    while True:
        solution, free, fit_notes, held_sigma, position_basis = _fit(
            metas, models, kept, mounting, motion, feedback)
        outlier = _outlier(metas, Problem(models, kept, mounting, *motion), solution,
                           prior_sigma, len(used), len(left_out))
        if outlier is None:
            break
        left_out.append(outlier)
        kept = [o for o in kept if o.photo_index != outlier]
    notes += fit_notes
    p, cov = solution.p, solution.cov
    fixed = [n for n, f in zip(NAMES, free) if not f]
    error_bars = _uncertainty(metas, Problem(models, kept, mounting, *motion), solution, free,
                              held_sigma, position_basis)
    _progress(feedback, 0.6, "parameters fitted")

    sig_all = np.full(len(NAMES), np.nan)
    sig_all[free] = np.sqrt(np.clip(np.diag(cov), 0, None)) * SCALE[free]
    everything = Problem(models, observations, mounting, *motion)
    correction = correction_from_vector(p, mounting, yaw_source, everything.ref_size)
    uncalibrated = Correction()

    # 3. Residuals per photo, in pixels and on the ground; uncalibrated too;
    # the photos left out of the fit as well (under the calibration without them).
    col, row = everything.project(p)
    px = np.hypot(col - everything.col, row - everything.row)
    photos: Dict[int, PhotoResult] = {}
    start = 0
    for o in observations:
        n = len(o.col)
        meta = metas[o.photo_index]
        res = photos.setdefault(o.photo_index, PhotoResult(
            photo=meta.photo, kind=o.kind, residuals_px=[], residuals_m=[], uncalibrated_m=[],
            corner_order=o.corner_order, left_out=o.photo_index in left_out))
        res.residuals_px += [float(v) for v in px[start:start + n]]
        res.residuals_m += _ground_errors(meta, o, correction, epsg, ground, takeoff_z)
        res.uncalibrated_m += _ground_errors(meta, o, uncalibrated, epsg, ground, takeoff_z)
        start += n

    # 4. Leave one photo out: the fit without it, measured on it.  A photo
    # left out of the fit already is: its leave-one-out errors are its residuals.
    fitted = [i for i in used if i not in left_out]
    if leave_one_out:
        loo_p = leave_one_photo_out(Problem(models, kept, mounting, *motion), solution, free)
        for k, photo_index in enumerate(fitted):
            if _canceled(feedback):
                raise CalibrationError(QT_TRANSLATE_NOOP("core", "cancelled"))
            loo = correction_from_vector(loo_p[photo_index], mounting, yaw_source,
                                         correction.reference_size)
            photos[photo_index].loo_m = [
                e for o in observations if o.photo_index == photo_index
                for e in _ground_errors(metas[photo_index], o, loo, epsg, ground, takeoff_z)]
            _progress(feedback, 0.6 + 0.4 * (k + 1) / len(fitted), "leave-one-out")
        for photo_index in left_out:
            photos[photo_index].loo_m = list(photos[photo_index].residuals_m)

    results = [photos[i] for i in used]
    inside = [photos[i] for i in fitted]
    all_m = np.concatenate([r.residuals_m for r in inside])
    if not all_m.size:
        raise CalibrationError(QT_TRANSLATE_NOOP(
            "core", "under the calibration no reference point's pixel reaches the ground: "
                    "check that the DEM covers the references"))
    unc_m = np.concatenate([r.uncalibrated_m for r in inside])
    loo_m = np.concatenate([r.loo_m for r in inside]) if any(r.loo_m for r in inside) \
        else np.array([])
    rmse_px = _rms(np.concatenate([r.residuals_px for r in inside]))
    if left_out:
        misfit = photo_misfit(everything, p, solution.photo_sigma, prior_sigma)
        typical_m = float(np.median([_rms(r.residuals_m) for r in inside]))
    for i in left_out:
        warnings.append(
            "photo %s left out of the fit: its residuals stand far out from the other "
            "reference photos' (RMS %.1f m against a median of %.1f m; %.0f times what its own "
            "errors explain, the others %.1f times): its yaw, position or references are wrong "
            "(a yaw half a turn off looks so); the calibration is fitted without it, its "
            "residuals are shown under it" % (metas[i].photo, _rms(photos[i].residuals_m),
                                              typical_m, misfit[i],
                                              float(np.median(misfit[fitted]))))
    if not free.any():
        if chosen:
            notes.append("the references determine the camera mounting and yaw source, no "
                         "other parameter")
        else:
            warnings.append(
                "the references determine no parameter; the metadata is used as is (RMS "
                "%.1f m, %.0f px on the reference photos): %s" % (
                    _rms(all_m), rmse_px, _nothing_learnt_reason(
                        photo_misfit(everything, p, prior_sigma, prior_sigma)[fitted])))
    return RigorousCalibration(
        correction=correction, free=[n for n, f in zip(NAMES, free) if f], fixed=fixed,
        values=dict(zip(NAMES, map(float, p))),
        sigma={n: float(s) for n, s, f in zip(NAMES, sig_all, free) if f},
        photos=results, rmse_px=rmse_px, rmse_m=_rms(all_m),
        uncalibrated_rmse_m=_rms(unc_m),
        loo_rmse_m=_rms(loo_m) if loo_m.size else math.nan,
        loo_median_m=float(np.median(loo_m)) if loo_m.size else math.nan,
        notes=warnings + notes, observations=list(observations), warnings=warnings,
        search_rms_px=search_rms_px if chosen else None, uncertainty=error_bars)


def _uncertainty(metas, problem, solution, free, held_sigma,
                 position_basis=None) -> Optional[dict]:
    """What propagation needs of the fit (``uncertainty.uncertainty_doc``):
    the fitted parameters' covariance in physical units, the held flight
    biases' σ, the photos' own σ and the degrees of freedom they were
    estimated with (``adjustment.scale_dof``: the F bound's) — the position
    σ from ``position_basis`` when ``_select_parameters`` gave one (a GNSS
    flight's offset held).  None when the covariance is not finite (a
    parameter left undetermined)."""
    cov = solution.cov * np.outer(SCALE[free], SCALE[free])
    if not np.all(np.isfinite(cov)):
        return None
    estimate_position = np.array([m.rtk_flag != RTK_FIXED for m in metas])
    attitude = np.isin(NAMES, ATTITUDE_PARAMETERS)
    position = np.isin(NAMES, POSITION_PARAMETERS)
    sensitivity = held_sensitivity(problem, solution, free)
    if not np.all(np.isfinite(sensitivity)):
        return None
    photo_sigma, position_free = solution.photo_sigma, free
    if position_basis is not None:
        photo_sigma = photo_sigma.copy()
        photo_sigma[:, 3:] = position_basis["photo_sigma"][:, 3:]
        position_free = position_basis["free"]
    return uncertainty.uncertainty_doc(
        cov, [n for n, f in zip(NAMES, free) if f], held_sigma, photo_sigma,
        estimate_position, problem.observed,
        scale_dof(problem, free, attitude, estimate_position),
        scale_dof(problem, position_free, position, estimate_position),
        [n for n, f in zip(NAMES, free) if not f], sensitivity,
        attitude_dof_split(problem, free))


def _nothing_learnt_reason(misfit) -> str:
    """Why references may determine no parameter, from how well the
    metadata fit them: ``misfit`` per reference photo
    (``adjustment.photo_misfit`` at the a-priori σ of the photos' own
    errors; 1: they explain it)."""
    typical = float(np.median(misfit))
    if typical > OUTLIER_MISFIT:
        return ("they disagree with the metadata %.0f times more than the photos' own errors "
                "are expected to, and no camera parameter explains it alike on every photo: "
                "they may follow another camera model, or belong to other photos" % typical)
    return ("the metadata fit them within what the photos' own errors are expected to be "
            "(%.1f times): references on more photos, or control points, are needed to see "
            "a camera error beneath those" % typical)


# -- checks of the references ---------------------------------------------------
# All the reference points in a band this narrow for its length (σ across /
# σ along): a rotation about that line is told from a shift across it only
# by the position priors, and the points say nothing across it.
LINE_WIDTH_FRACTION = 0.02
# Reference points spread less than this fraction of their distance from
# the cameras are one place: a direction, not a view.
ONE_PLACE_FRACTION = 0.01
# How far the metadata can put a photo's footprint from where it is: a
# position tens of metres off (a GPS without RTK, a barometric or geoid
# altitude error seen in an oblique view), and an attitude far beyond a
# gimbal's or compass's errors or a boresight (a degree or two).  A
# reference farther out is of another place or another photo (a layer in
# the wrong CRS, a wrong photo name).
MAX_POSITION_ERROR_M = 50.0
MAX_ATTITUDE_ERROR_RAD = math.radians(15.0)
# A photo's control points that no camera pose and focal length fit to
# better than this angle (rms residual over the focal length) are not of
# that photo, or not where they say: a free pose fits consistent points to
# the clicking error plus what an uncorrected lens leaves, a per cent or so
# of the focal length at the image's edge; coordinates tens of metres off at
# a range of 100 m are tens of degrees.
INCONSISTENT_RAD = math.radians(2.0)
MIN_RESECTION_POINTS = 5  # a free pose and focal (7 unknowns), 3 residuals to spare


def _check_spread(models, observations):
    """Refuse references whose ground points (all photos together) lie on
    one line or at one place: they cannot determine a camera."""
    xy = np.concatenate([o.ground[:, :2] for o in observations])
    centred = xy - xy.mean(axis=0)
    _, spread, axes = np.linalg.svd(centred, full_matrices=False)
    # σ along the points' main direction and across it, and their extents.
    along = float(spread[0]) / math.sqrt(len(xy))
    across = float(spread[1]) / math.sqrt(len(xy)) if len(spread) > 1 else 0.0
    extent = np.ptp(centred @ np.vstack([axes, np.zeros((2 - len(axes), 2))]).T, axis=0)
    camera = np.array([models[o.photo_index].position for o in observations
                       for _ in range(len(o.col))])
    distance = float(np.median(np.linalg.norm(
        np.concatenate([o.ground for o in observations]) - camera, axis=1)))
    if along < ONE_PLACE_FRACTION * distance:
        raise CalibrationError(QT_TRANSLATE_NOOP(
            "core", "all {0:d} reference points lie within {1:.1f} m of one place, {2:.0f} m "
                    "from the cameras: they cannot determine a camera; spread them over the "
                    "photos"), len(xy), extent[0], distance)
    if across < LINE_WIDTH_FRACTION * along:
        raise CalibrationError(QT_TRANSLATE_NOOP(
            "core", "all {0:d} reference points lie on one line ({1:.1f} m wide over {2:.0f} "
                    "m): a rotation about it cannot be told from a shift across it; add "
                    "points off the line"), len(xy), extent[1], extent[0])


def _check_heights(metas, models, observations):
    """Refuse, naming every photo that has one, references above the camera
    and out of its view (``models``: the metadata's, DJI's standard
    mounting) by more than MAX_ATTITUDE_ERROR_RAD: their heights are wrong
    (a DEM in another vertical reference, a z in feet).  Checked before the
    mounting search, which would rather turn the camera to the sky."""
    problems = []
    for i, obs in _by_photo(observations).items():
        points = np.concatenate([o.ground for o in obs])
        above = points[:, 2] - models[i].position[2]
        unseen = (above > 0) & (_out_of_view_rad(models[i], points) > MAX_ATTITUDE_ERROR_RAD)
        if unseen.any():
            k = int(np.argmax(np.where(unseen, above, -np.inf)))
            problems.append(CalibrationError(QT_TRANSLATE_NOOP(
                "core", "{0} lies {1:.0f} m above photo {2}'s camera, out of its view"),
                _labels(obs)[k] or "the reference", above[k], metas[i].photo))
    if problems:
        raise CalibrationError(QT_TRANSLATE_NOOP(
            "core", "{0}: check the heights (the DEM's, or the points' z) and that they are "
                    "in the photos' vertical reference"), joined_errors(problems))


def _by_photo(observations) -> Dict[int, List[Observation]]:
    by_photo: Dict[int, List[Observation]] = {}
    for o in observations:
        by_photo.setdefault(o.photo_index, []).append(o)
    return by_photo


def _check_references(metas, models, observations, mounting):
    """Refuse, naming every photo that has one, references the metadata
    (under the chosen mounting and yaw source) cannot be that wrong about:
    farther from the photo's footprint than MAX_POSITION_ERROR_M plus the
    range times tan(MAX_ATTITUDE_ERROR_RAD); then control points no camera
    pose fits (``adjustment.free_resection``)."""
    swap = mounting_swap(mounting)
    by_photo = _by_photo(observations)
    problems = []
    for i, obs in by_photo.items():
        model = replace(models[i], R_enu_from_cam=models[i].R_enu_from_cam @ swap)
        points = np.concatenate([o.ground for o in obs])
        outline, _ = projection.footprint(model, terrain.Plane(float(np.mean(points[:, 2]))))
        outside, nearest = _outside(outline[:, :2], points[:, :2])
        # The attitude's part at the footprint's edge nearest each point.
        edge = np.column_stack([nearest, points[:, 2]])
        reach = np.linalg.norm(edge - model.position, axis=1)
        allowed = MAX_POSITION_ERROR_M + reach * math.tan(MAX_ATTITUDE_ERROR_RAD)
        k = int(np.argmax(outside - allowed))
        if outside[k] > allowed[k]:
            problems.append(CalibrationError(QT_TRANSLATE_NOOP(
                "core", "{0} lies {1:.0f} m outside photo {2}'s footprint (its metadata can be "
                        "off by {3:.0f} m there)"),
                _labels(obs)[k] or "the reference", outside[k], metas[i].photo, allowed[k]))
    if problems:
        raise CalibrationError(QT_TRANSLATE_NOOP(
            "core", "{0}: more than the metadata can be off; check the layer's CRS and the "
                    "photo names (or the photos' positions and yaws)"), joined_errors(problems))
    for i, obs in by_photo.items():
        gcps = [replace(o, photo_index=0) for o in obs if o.kind == ObservationKind.GCP]
        if sum(len(o.col) for o in gcps) < MIN_RESECTION_POINTS:
            continue
        problem = Problem([models[i]], gcps, mounting)
        px = free_resection(problem)
        focal = float(np.mean(0.5 * (problem.fx + problem.fy)))
        if _rms(px) > focal * math.tan(INCONSISTENT_RAD):
            k = int(np.argmax(px))
            problems.append(CalibrationError(QT_TRANSLATE_NOOP(
                "core", "the control points of photo {0} fit no camera: RMS {1:.0f} px with "
                        "its position, attitude and focal length free (the worst, {2}, "
                        "{3:.0f} px)"),
                metas[i].photo, _rms(px), _labels(gcps)[k] or "point %d" % (k + 1), px[k]))
    if problems:
        raise CalibrationError(QT_TRANSLATE_NOOP(
            "core", "{0}: check their col and row (pixels right and down from the top-left "
                    "corner) and their coordinates"), joined_errors(problems))


def _out_of_view_rad(model, points) -> np.ndarray:
    """How far (rad) the direction from the camera to each point (N, 3)
    lies outside the image's field of view, across and along it (0 inside;
    beyond a right angle behind the camera)."""
    cam = (points - model.position) @ model.R_enu_from_cam
    intr = model.intrinsics
    half = (math.atan2(0.5 * intr.width, intr.fx), math.atan2(0.5 * intr.height, intr.fy))
    across = np.abs(np.arctan2(cam[:, 0], cam[:, 2])) - half[0]
    along = np.abs(np.arctan2(cam[:, 1], cam[:, 2])) - half[1]
    return np.maximum(np.maximum(across, along), 0.0)


def joined_errors(errors: Sequence[CalibrationError]) -> CalibrationError:
    """One CalibrationError listing ``errors`` (not empty) separated by
    "; ", each translated with it (joined in halves: the nesting stays
    shallow however many there are)."""
    if len(errors) == 1:
        return errors[0]
    half = len(errors) // 2
    return CalibrationError(QT_TRANSLATE_NOOP("core", "{0}; {1}"), joined_errors(errors[:half]),
                            joined_errors(errors[half:]))


def _labels(observations) -> List[str]:
    """The feature label of every point of ``observations``, in order."""
    return [o.feature for o in observations for _ in range(len(o.col))]


def _outside(polygon, points):
    """How far (m) each point (N, 2) lies outside a polygon (K, 2) — 0
    inside (even–odd rule), else the distance to its nearest edge — and the
    nearest point of its outline (N, 2)."""
    a = np.asarray(polygon, dtype=float)
    edge = np.roll(a, -1, axis=0) - a                                   # (K, 2)
    rel = points[:, None, :] - a[None, :, :]                            # (N, K, 2)
    length2 = np.maximum(np.sum(edge * edge, axis=1), 1e-12)
    t = np.clip(np.sum(rel * edge, axis=2) / length2, 0.0, 1.0)
    gap = np.linalg.norm(rel - t[..., None] * edge, axis=2)            # (N, K)
    k = np.argmin(gap, axis=1)
    rows = np.arange(len(points))
    nearest = a[k] + t[rows, k][:, None] * edge[k]
    y = points[:, 1:2]
    straddles = (a[:, 1] > y) != (a[:, 1] + edge[:, 1] > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_cross = a[:, 0] + (y - a[:, 1]) * edge[:, 0] / edge[:, 1]
    inside = np.sum(straddles & (points[:, 0:1] < x_cross), axis=1) % 2 == 1
    return np.where(inside, 0.0, gap[rows, k]), nearest


# -- leaving a reference photo out ---------------------------------------------
# A reference photo is left out of the fit when, under the calibration, its
# residuals are more than OUTLIER_MISFIT times what its own errors explain
# (``adjustment.photo_misfit``: the observations' errors and the photo's own
# attitude and position errors at the σ the fit estimated, never below the
# a-priori σ, so a very precise flight does not make ordinary photos stand
# out) and more than OUTLIER_RATIO times the median of the other photos'.
# A photo the model explains has a misfit about 1 (its own errors are a σ or
# two, rarely three), so 5 is beyond chance on any number of photos, while a
# yaw half a turn off (about f·π px at the image's edge) or the references of
# another photo give tens to hundreds.  The ratio keeps every photo in when
# the model misses them all alike (references of another camera model): no
# photo stands out there, and the warning on what the references determine
# says so.  Fewer than half the photos are ever left out — the majority
# decides — so two photos that disagree are refused, not split.  With two or
# three photos the other photos' median is one or two values and the
# absolute bound (what the photos' error model allows) carries the rule.
OUTLIER_MISFIT = 5.0
OUTLIER_RATIO = 3.0


def _outlier(metas, problem, solution, prior_sigma, n_photos, n_left_out) -> Optional[int]:
    """The photo to leave out of the fit ``solution`` of ``problem`` (its
    photos' observations), or None; a CalibrationError names it when too
    few photos would be left to outvote it."""
    misfit = photo_misfit(problem, solution.p, solution.photo_sigma, prior_sigma)
    photos = np.nonzero(problem.observed)[0]
    worst = int(photos[np.argmax(misfit[photos])])
    typical = float(np.median(misfit[photos[photos != worst]]))
    if not (misfit[worst] > OUTLIER_MISFIT and misfit[worst] > OUTLIER_RATIO * typical):
        return None
    if n_left_out + 1 > (n_photos - 1) // 2:
        raise CalibrationError(QT_TRANSLATE_NOOP(
            "core", "the references of photo {0} disagree with the other photos' far more than "
                    "the photos' own errors allow ({1:.0f} times what they explain, the others "
                    "{2:.1f} times), and too few reference photos are left to tell which are "
                    "wrong: check its yaw, position and references, or add reference photos"),
            metas[worst].photo, misfit[worst], typical)
    return worst


def _search(base, observations, mountings):
    """The camera mounting and yaw source that fit the references best (with
    each polygon's corner order): ``(mounting, yaw source, observations with
    the orders chosen, (RMS px of the chosen, RMS px of DJI's standard or
    None))``, each RMS with a boresight fitted."""
    candidates = []
    for yaw_source, models in base.items():
        first = Problem(models, _first_orders(observations))
        corners = _CornerChoice(models, observations)
        for mounting in mountings:
            obs, points = corners.choose(mounting)
            problem = first.variant(mounting, points)
            cost = soft_l1_cost(problem.residuals(np.zeros(len(NAMES))))
            candidates.append((cost, mounting, yaw_source, obs, problem))
    candidates.sort(key=lambda c: c[0])
    # Refine the boresight of the few best, and DJI's standard, before
    # comparing: a small boresight error can make the right mounting look
    # worse than a wrong one.
    boresight = np.zeros(len(NAMES), dtype=bool)
    boresight[:3] = True
    tried = candidates[:6] + [c for c in candidates[6:] if c[1] == 0 and c[2] == "gimbal"]
    refined = []
    for _, mounting, yaw_source, obs, problem in tried:
        solution = solve(problem, np.zeros(len(NAMES)), boresight, max_iter=15)
        col, row = problem.project(solution.p)
        rms_px = float(np.sqrt(np.mean((col - problem.col) ** 2 + (row - problem.row) ** 2)))
        refined.append((solution.cost, mounting, yaw_source, obs, rms_px))
    best = min(refined, key=lambda c: c[0])
    standard = [c for c in refined if c[1] == 0 and c[2] == "gimbal"]
    if standard and best[0] > MOUNTING_PREFERENCE * standard[0][0]:
        best = standard[0]
    _, mounting, yaw_source, obs, rms_px = best
    return mounting, yaw_source, obs, (rms_px, standard[0][4] if standard else None)


def _fit(metas, models, observations, mounting, motion, feedback):
    """The parameters the ``observations`` could hold, then those they
    determine (``_select_parameters``): ``(Solution, free mask, notes,
    held σ)``."""
    notes: List[str] = []
    used = sorted({o.photo_index for o in observations})
    n_obs = sum(len(o.col) for o in observations)
    allowed = np.ones(len(NAMES), dtype=bool)
    lean, velocity = motion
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
    solution, free, held_sigma, position_basis = _select_parameters(
        models, observations, mounting, allowed, metas, motion, notes, feedback)
    return solution, free, notes, held_sigma, position_basis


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
    Returns the final Solution, its free mask, the σ (physical units) the
    fit with them gave the flight biases then held at zero, and the fit
    before holding them the offsets held for want of clear evidence (an RTK
    flight's) or of determination (their error bars,
    ``core.rigorous.uncertainty``: the data bound them tighter than their
    priors), and — a GNSS flight's offset held — the photos' σ and the free
    mask of the fit that held it (else None), whose position σ the error
    bars take."""
    problem = Problem(models, observations, mounting, *motion)
    photo_sigma = np.hstack([np.tile(ATTITUDE_PRIOR_RAD, (len(metas), 1)),
                             position_prior(metas)])
    estimate_position = np.array([m.rtk_flag != RTK_FIXED for m in metas])
    significance = trusted_significance(metas)
    free = allowed.copy()
    dropped_sigma = np.full(len(NAMES), np.nan)
    before_offsets = {}
    sol = _fit_determined(problem, free, np.zeros(len(NAMES)), photo_sigma, None, 3,
                          estimate_position, significance, feedback, dropped_sigma,
                          before_offsets)
    drop = np.zeros(len(NAMES), dtype=bool)
    tested_sigma = np.full(len(NAMES), np.nan)
    tested_sigma[free] = np.sqrt(np.clip(np.diag(sol.cov), 0.0, None)) * SCALE[free]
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
                              sol.e, 1, estimate_position, significance, feedback,
                              dropped_sigma, before_offsets)
    held = {NAMES[k]: float(tested_sigma[k]) for k in np.nonzero(drop)[0]
            if np.isfinite(tested_sigma[k])}
    # An offset held because the references did not show it clearly
    # (adjustment.trusted_significance: an RTK flight's) or did not
    # determine it: the σ they gave it.  With GNSS positions, the photos'
    # own position σ is the fit's that still had the offset: held at zero,
    # the offset's part of their errors (the flight's common GNSS error)
    # goes into each photo's, which would count it twice beside its σ.
    gnss = bool(np.any(estimate_position & problem.observed))
    offsets_held = False
    for k in (NAMES.index(n) for n in OFFSETS):
        if not free[k] and allowed[k] and (significance[k] > 0 or gnss) \
                and np.isfinite(dropped_sigma[k]):
            held[NAMES[k]] = float(dropped_sigma[k])
            offsets_held = True
    return sol, free, held, (before_offsets if gnss and offsets_held and before_offsets
                             else None)


def _fit_determined(problem, free, p, photo_sigma, e, rounds, estimate_position,
                    significance, feedback, dropped_sigma, before_offsets=None):
    """Solve, then hold fixed the worst determined parameter (``free`` is
    changed in place) and solve again, until all left are determined.  The
    first solve estimates the variance components in ``rounds``, the
    others refine them in one.  ``dropped_sigma`` (len(NAMES), physical
    units) gets the σ each parameter had in the fit that held it;
    ``before_offsets`` (a dict) the photos' σ and free mask of the fit that
    held the first position offset (key "photo_sigma", "free")."""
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
        column = int(np.sum(free[:drop]))
        dropped_sigma[drop] = math.sqrt(max(float(sol.cov[column, column]), 0.0)) * SCALE[drop]
        if before_offsets is not None and NAMES[drop] in OFFSETS and not before_offsets:
            before_offsets.update(photo_sigma=sol.photo_sigma.copy(), free=free.copy())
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
