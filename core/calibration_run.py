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
from .codes import Method, ObservationKind
from .errors import QT_TRANSLATE_NOOP, GroundError
from .geometry import terrain
from .io.calibration_file import camera_of
from .mapping import RigorousMapper, view_to_doc
from .rigorous import calibration

# The algorithm's CORNER_ORDER values (calibration.CORNER_ORDER_*) in the
# paper method's names.
PAPER_CORNER_ORDERS = {calibration.CORNER_ORDER_AUTO: paper.CORNERS_AUTO,
                       calibration.CORNER_ORDER_TL_BL_BR_TR: paper.CORNERS_TL_BL_BR_TR,
                       calibration.CORNER_ORDER_TL_TR_BR_BL: paper.CORNERS_TL_TR_BR_BL}

REPORT_COLUMNS = ("photo", "kind", "calibrated (ground)", "calibrated (image)", "uncalibrated",
                  "leave-one-out")


@dataclass
class CalibrationRun:
    """A finished calibration: ``doc`` (the calibration file's content but
    camera and software, see ``finish_doc``), the report's ``parameters``
    rows, per-photo ``rows`` and ``pictures``, ``notes`` for report and log,
    and ``log`` lines for the log only."""

    doc: dict
    parameters: List[list]
    rows: List[list]
    pictures: List[report.PhotoPicture]
    notes: List[str]
    log: List[str] = field(default_factory=list)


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
        rows.append([meta.photo, "footprint", report.stats_text(dev), "—", "—", "—"])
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
    pictures, rows = [], []
    for obs in result.observations:
        meta = metas[obs.photo_index]
        ground = dem if dem is not None else terrain.Plane(float(np.mean(obs.ground[:, 2])))
        mapper = RigorousMapper(meta, ground, result.correction, epsg)
        predicted, ok, _ = mapper.pixel_to_ground(obs.col, obs.row)
        corner = obs.kind == ObservationKind.CORNER
        outline = mapper.footprint()[0][:, :2] if corner else None
        pictures.append(report.PhotoPicture(
            meta.photo, obs.ground[ok, :2], predicted[ok, :2], reference_closed=corner,
            outline=outline, labels=["TL", "TR", "BR", "BL"] if corner else []))
    for p in result.photos:
        px = np.asarray(p.residuals_px)
        rows.append([p.photo, p.kind, report.stats_text(p.residuals_m),
                     "rms %.2f px, max %.2f px" % (np.sqrt(np.mean(px ** 2)), px.max()),
                     report.stats_text(p.uncalibrated_m), report.stats_text(p.loo_m)])
    parameters = []
    for name in calibration.NAMES:
        if name in result.free:
            parameters.append([name, result.values[name], result.sigma[name], "fitted"])
        else:
            parameters.append([name, result.values[name], "—", "held fixed"])
    parameters.append(["mounting", str(result.correction.mounting), "—",
                       "searched (24 axis-aligned)"])
    parameters.append(["yaw source", result.correction.yaw_source, "—", "searched"])
    log = list(result.notes) + ["Fitted: {0}; held fixed: {1}".format(
        ", ".join(result.free) or "-", ", ".join(result.fixed) or "-")]
    return CalibrationRun(result.to_doc(), parameters, rows, pictures, result.notes, log)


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
        ["RMS residual", "%.3f m" % doc["rmse_m"]]]
    if doc["method"] == Method.RIGOROUS:
        loo = doc["loo_rmse_m"]
        summary += [["uncalibrated RMS", "%.3f m" % doc["uncalibrated_rmse_m"]],
                    ["leave-one-photo-out RMS", "%.3f m" % loo
                     if loo is not None and math.isfinite(loo) else "—"],
                    ["RMS residual (pixels)", "%.2f px" % doc["rmse_px"]]]
    return report.html_report(
        "DirectGeo calibration — %s method" % doc["method"], summary, run.parameters,
        run.rows, REPORT_COLUMNS, report.residual_svg(run.pictures), run.notes)
