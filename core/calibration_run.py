"""One calibration of either method from reference photos, as the
``calibrate`` algorithm runs it: the calibration document (the method's part
of the calibration file, ``core.io.calibration_file``), the report's tables
and pictures, and the notes for the log.

References arrive as arrays in the UTM grid of the run: a footprint polygon
as its 4 vertices (X, Y), ground control points as pixels (col, row: right
and down from the photo's top-left corner) with ground X, Y and an optional
height.  Heights come from the point, else the DEM, else the photo's
metadata ground plane (``reference_heights``).
"""

import math
from dataclasses import dataclass, field
from typing import List, Optional, Sequence

import numpy as np

from . import paper, report
from .codes import Ground, Method, ObservationKind
from .errors import QT_TRANSLATE_NOOP, GroundError, PaperError
from .geometry import terrain
from .io.calibration_file import camera_of
from .mapping import GroundSpec, RigorousMapper, ground_errors, view_to_doc
from .rigorous import calibration

# The algorithm's CORNER_ORDER values (calibration.CORNER_ORDER_*) in the
# paper method's names.
PAPER_CORNER_ORDERS = {calibration.CORNER_ORDER_AUTO: paper.CORNERS_AUTO,
                       calibration.CORNER_ORDER_TL_BL_BR_TR: paper.CORNERS_TL_BL_BR_TR,
                       calibration.CORNER_ORDER_TL_TR_BR_BL: paper.CORNERS_TL_TR_BR_BL}

REPORT_COLUMNS = ("photo", "kind", "calibrated (ground)", "calibrated (image)", "uncalibrated",
                  "leave-one-out", "predicted 95 % (leave-one-out inside)")


@dataclass
class CalibrationRun:
    """A finished calibration: ``doc`` (the calibration file's content but
    camera and software, see ``finish_doc``), the report's ``parameters``
    rows, per-photo ``rows`` and ``pictures``, ``notes`` for the report (the
    file has them too), ``log`` lines for the log as information and
    ``warnings`` for the log as warnings (among the notes as well)."""

    doc: dict
    parameters: List[list]
    rows: List[list]
    pictures: List[report.PhotoPicture]
    notes: List[str]
    log: List[str] = field(default_factory=list)
    warnings: List[str] = field(default_factory=list)

    @property
    def photos_used(self) -> int:
        """The reference photos the calibration was fitted to: those of the
        document less any left out of the fit as an outlier."""
        return sum(not p.get("left_out") for p in self.doc["photos"])


def reference_heights(xy, given, dem, meta, label: str) -> np.ndarray:
    """Ground heights of reference points (N, 2): ``given`` (N,) when not
    None, else the DEM, else the photo's metadata ground plane; GroundError
    names the reference ``label`` when none of them has one."""
    if given is not None:
        return given
    if dem is not None:
        z = dem.height(xy[:, 0], xy[:, 1])
        if not np.all(np.isfinite(z)):
            raise GroundError(QT_TRANSLATE_NOOP("core", "{0} lies (partly) outside the DEM or "
                                                "on no-data."), label)
        return z
    if meta.ground_z is None:
        raise GroundError(QT_TRANSLATE_NOOP("core", "{0}: no height — no DEM, no z, and the "
                                            "photo has no relative altitude."), label)
    return np.full(len(xy), meta.ground_z)


def paper_run(metas: Sequence, polygons: Sequence, epsg: int, corner_order: int,
              view: Optional[paper.View] = None) -> CalibrationRun:
    """The paper method on one footprint polygon (4, 2) per photo of
    ``metas``; ``view`` forces a view (else the best by formula (4))."""
    bases = [paper.primary_basis(m, epsg) for m in metas]
    result = paper.calibrate(bases, polygons, PAPER_CORNER_ORDERS[corner_order], view=view)
    photos, pictures, rows = [], [], []
    for meta, cb, dev, orders, polygon in zip(metas, result.bases, result.deviations_m,
                                              result.corner_orders, polygons):
        predicted = paper.footprint(cb)[:, :2]
        photos.append({"photo": meta.photo, "residuals_m": [float(v) for v in dev],
                       "rmse_m": float(np.sqrt(np.mean(dev ** 2))),
                       "corner_order": [int(v) for v in orders],
                       "x0": cb.x0_px, "y0": cb.y0_px,
                       "gamma_rad": float(cb.angles_rad[0]),
                       "theta_rad": float(cb.angles_rad[1]),
                       "psi_rad": float(cb.angles_rad[2]), "A": cb.A.tolist()})
        reference = np.asarray(polygon, dtype=float)[orders]
        pictures.append(report.PhotoPicture(meta.photo, reference, predicted,
                                            reference_closed=True, outline=predicted,
                                            labels=["TL", "BL", "BR", "TR"]))
        rows.append([meta.photo, "footprint", report.stats_text(dev), "—", "—", "—", "—"])
    doc = {"method": Method.PAPER.value, "view": view_to_doc(result.view),
           "view_text": str(result.view), "tx_rad": result.t_x_rad,
           "ty_rad": result.t_y_rad, "fov_source": result.fov_source,
           "rmse_m": result.rmse_m, "photos": photos,
           "candidates": [str(result.candidates[i]) for i in range(len(result.candidates))],
           "candidate_costs_m": [float(v) for v in result.candidate_costs_m]}
    parameters = [["view", str(result.view), "—",
                   "chosen" if view is not None else "best by formula (4)"],
                  ["t_x (rad)", result.t_x_rad, "—", result.fov_source],
                  ["t_y (rad)", result.t_y_rad, "—", result.fov_source]]
    notes = ["%d views survive steps III–IV" % len(result.candidates)]
    log = ["{0} views survive the search; using {1}".format(len(result.candidates),
                                                             result.view)]
    return CalibrationRun(doc, parameters, rows, pictures, notes, log)


def rigorous_run(metas: Sequence, observations: Sequence[calibration.Observation], epsg: int,
                 dem=None, feedback=None) -> CalibrationRun:
    """The rigorous method on ``observations`` of the photos ``metas``,
    ground errors on ``dem`` (else the plane through each photo's reference
    points); ``feedback`` as ``calibration.calibrate`` takes it."""
    result = calibration.calibrate(metas, observations, epsg, ground=dem, feedback=feedback)
    warnings = list(result.warnings)
    if result.determines_nothing:
        comparison = _paper_comparison(metas, observations, epsg, result.rmse_m)
        if comparison:
            warnings.append(comparison)
    notes = warnings + [n for n in result.notes if n not in result.warnings]
    doc = dict(result.to_doc(), notes=notes, warnings=warnings)
    pictures, rows, predicted = [], [], {}
    for obs in result.observations:
        meta = metas[obs.photo_index]
        ground = dem if dem is not None else terrain.Plane(float(np.mean(obs.ground[:, 2])))
        mapper = RigorousMapper(meta, ground, result.correction, epsg)
        mapped, ok, _ = mapper.pixel_to_ground(obs.col, obs.row)
        spec = GroundSpec(Ground.DEM, dem=dem) if dem is not None else GroundSpec(
            Ground.Z, value=ground.z_m)
        predicted.setdefault(meta.photo, []).extend(
            ground_errors(mapper, doc, spec, obs.col[ok], obs.row[ok]).h95_m)
        corner = obs.kind == ObservationKind.CORNER
        outline = mapper.footprint()[0][:, :2] if corner else None
        pictures.append(report.PhotoPicture(
            meta.photo, obs.ground[ok, :2], mapped[ok, :2], reference_closed=corner,
            outline=outline, labels=["TL", "TR", "BR", "BL"] if corner else []))
    for p in result.photos:
        px = np.asarray(p.residuals_px)
        kind = p.kind + (" (left out of the fit)" if p.left_out else "")
        rows.append([p.photo, kind, report.stats_text(p.residuals_m),
                     "rms %.2f px, max %.2f px" % (np.sqrt(np.mean(px ** 2)), px.max()),
                     report.stats_text(p.uncalibrated_m), report.stats_text(p.loo_m),
                     predicted_text(predicted.get(p.photo, []), p.loo_m)])
    parameters = []
    for name in calibration.NAMES:
        if name in result.free:
            parameters.append([name, result.values[name], result.sigma[name], "fitted"])
        else:
            parameters.append([name, result.values[name], "—", "held fixed"])
    searched = "searched (24 axis-aligned)"
    chosen = ""
    if result.search_rms_px is not None:
        evidence = "chosen by the search: RMS %.1f px" % result.search_rms_px[0]
        if result.search_rms_px[1] is not None:
            evidence += " against %.1f px with DJI's standard" % result.search_rms_px[1]
        searched = evidence + " (24 axis-aligned tried)"
        chosen = "Determined by the search: camera mounting {0}, {1} yaw; ".format(
            result.correction.mounting, result.correction.yaw_source)
    parameters.append(["mounting", str(result.correction.mounting), "—", searched])
    parameters.append(["yaw source", result.correction.yaw_source, "—",
                       searched if chosen else "searched"])
    log = [n for n in notes if n not in warnings] + [
        "{0}{1}: {2}; held fixed: {3}".format(chosen, "fitted" if chosen else "Fitted",
                                              ", ".join(result.free) or "-",
                                              ", ".join(result.fixed) or "-")]
    return CalibrationRun(doc, parameters, rows, pictures, notes, log, warnings)


def predicted_text(radii, loo_m) -> str:
    """A reference photo's predicted 95 % radii (its reference points' error
    bars under the calibration, ``mapping.ground_errors``) against its
    leave-one-out errors: the median radius and how many of the errors lie
    inside their own point's radius (the lists align point by point, both
    the rays that reach the ground).  The calibration's σ include the photo
    itself, so this is the bar a new photo gets, not a held-out test."""
    radii = np.asarray(radii, dtype=float)
    loo = np.asarray(loo_m, dtype=float)
    if not radii.size or not np.isfinite(radii).any():
        return "—"
    text = "median %.2f m" % float(np.nanmedian(radii))
    if loo.size == radii.size:
        good = np.isfinite(radii)
        text += ", %d of %d inside" % (int(np.sum(loo[good] <= radii[good])), int(good.sum()))
    return text


# The paper method is compared with a rigorous calibration that learnt
# nothing when it fits the same footprints this much better (RMS ratio).
PAPER_CLEARLY_BETTER = 0.5


def _paper_comparison(metas, observations, epsg, rigorous_rmse_m) -> Optional[str]:
    """When the references are footprints, one per photo, what the paper
    method makes of them — a likely reason why the rigorous model learnt
    nothing — as a warning; None when it does not apply, fails, or fits
    no clearly better."""
    if not all(o.kind == ObservationKind.CORNER for o in observations):
        return None
    indices = [o.photo_index for o in observations]
    if len(set(indices)) != len(indices):
        return None
    auto = all(o.candidates is not None for o in observations)
    # A named order's ground points are already TL, TR, BR, BL.
    order = calibration.CORNER_ORDER_AUTO if auto else calibration.CORNER_ORDER_TL_TR_BR_BL
    try:
        run = paper_run([metas[i] for i in indices], [o.ground[:, :2] for o in observations],
                        epsg, order)
    except PaperError:
        return None
    paper_m = run.doc["rmse_m"]
    if not paper_m < PAPER_CLEARLY_BETTER * rigorous_rmse_m:
        return None
    return ("the paper method fits these references with RMS %.2f m against %.1f m: they "
            "follow its model far better than a camera's — calibrate them with the paper "
            "method" % (paper_m, rigorous_rmse_m))


def finish_doc(doc: dict, meta, software: str) -> dict:
    """The calibration file's content: ``doc`` with the camera of the
    reference photo ``meta`` and the ``software`` that made it."""
    return dict(doc, camera=camera_of(meta), software=software)


def report_page(run: CalibrationRun, photo_count: int) -> str:
    """The HTML report of a finished run (its doc finished by ``finish_doc``)."""
    doc = run.doc
    summary = [["method", doc["method"]], ["camera", "%s %s, %d × %d" % (
        doc["camera"]["make"], doc["camera"]["model"], doc["camera"]["width"],
        doc["camera"]["height"])], ["reference photos", str(photo_count)],
        ["RMS residual", _shown(doc["rmse_m"], "%.3f m")]]
    if doc["method"] == Method.RIGOROUS:
        summary += [["uncalibrated RMS", _shown(doc["uncalibrated_rmse_m"], "%.3f m")],
                    ["leave-one-photo-out RMS", _shown(doc["loo_rmse_m"], "%.3f m")],
                    ["RMS residual (pixels)", _shown(doc["rmse_px"], "%.2f px")]]
    return report.html_report(
        "DirectGeo calibration — %s method" % doc["method"], summary, run.parameters,
        run.rows, REPORT_COLUMNS, report.residual_svg(run.pictures), run.notes)


def _shown(value, text: str) -> str:
    """A figure of the document in ``text`` ("—" when there is none: the
    file holds None for a figure without data)."""
    return text % value if value is not None and math.isfinite(value) else "—"
