"""Step V of the paper method: the reference polygons' corner orders, the
fields of view by formula (4), and the calibration that picks the view."""

from dataclasses import dataclass
from typing import Optional, Sequence, Tuple

import numpy as np

from ..errors import QT_TRANSLATE_NOOP, PaperError
from .basis import PrimaryBasis, rotation_matrix, ty_from_tx
from .calibrated_basis import CalibratedBasis, calibrated_basis, ground_hits, principal_point_arrays
from .ground import corner_pixels, pixel_directions
from .views import D_VALUES_TABLE6, View, Views, basis_arrays, corrected_angles, search_views

# Step V: the grid of formula (4) when formula (1) cannot be used:
# t_x from 1° to 45° in steps of 0.1°.
T_X_GRID_RAD = np.radians(np.arange(10, 451) / 10.0)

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
        raise PaperError(QT_TRANSLATE_NOOP("core", "unknown corner convention {0!r}"), convention)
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


def _formula4_deviations(bases, polygons, views: Views, t_x, t_y, auto: bool):
    """Corner deviations (V, T, M, 4) and orders (V, T, M, 4) of every view
    (V), field-of-view pair (T) and sample (M), all at once."""
    angles, cameras, ground_z = basis_arrays(bases)
    s_x = np.array([b.s_x_px for b in bases], dtype=float)
    s_y = np.array([b.s_y_px for b in bases], dtype=float)
    A = rotation_matrix(corrected_angles(angles, views.d_rad, views.s, views.c))[:, None]
    t_x = np.asarray(t_x, dtype=float)[None, :, None]                    # (1, T, 1)
    t_y = np.asarray(t_y, dtype=float)[None, :, None]
    x_o, y_o = principal_point_arrays(A, cameras, ground_z, s_x, s_y, t_x, t_y)  # (V, T, M)
    cols, rows = corner_pixels(s_x, s_y)                                # (M, 4)
    direction = pixel_directions(A[..., None, :, :], x_o[..., None], y_o[..., None],
                                  s_x[:, None], s_y[:, None], cols, rows)  # (V, T, M, 4, 3)
    corners = ground_hits(cameras[:, None], direction, ground_z[:, None])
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
        raise PaperError(QT_TRANSLATE_NOOP("core", "a reference polygon needs exactly 4 vertices"))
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
        raise PaperError(QT_TRANSLATE_NOOP(
            "core", "view {0} does not survive the training samples (steps III–IV)"), view)
    return int(np.flatnonzero(same)[0])


def _common_fields_of_view(bases):
    """(t_x, t_y) of formula (1) shared by every basis, or None when a basis
    lacks them; one camera means one pair (step V), so differing pairs are an
    error."""
    pairs = [(b.t_x_rad, b.t_y_rad) for b in bases]
    if any(t_x is None for t_x, _ in pairs):
        return None
    if not np.allclose(pairs, pairs[0], rtol=0.0, atol=1e-9):
        raise PaperError(QT_TRANSLATE_NOOP(
            "core", "the training photos have different 35 mm focal lengths: "
                    "the paper method calibrates one camera at a time"))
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
    the other way round calibrates the same.  Raises ``PaperError`` when no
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
        raise PaperError(QT_TRANSLATE_NOOP(
            "core", "no view survives the training samples (steps III–IV)"))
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
