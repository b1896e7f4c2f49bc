"""Steps III–IV of the paper method: the *views* ``v = {d, s, c}`` that
re-interpret the metadata angles, and the search for those whose principal
ray meets every training sample's reference polygon (condition (3))."""

import itertools
import math
import re
from dataclasses import dataclass
from typing import Sequence, Tuple

import numpy as np

from ..errors import QT_TRANSLATE_NOOP, PaperError
from .basis import PrimaryBasis, principal_direction

# Step III: the "right angle" offsets d_k.  The paper prints nine values,
# −2π … 2π; Table 6 only comes out with the seven values −3π/2 … 3π/2
# (see ``search_views``).
D_VALUES_PAPER = tuple(k * math.pi / 2.0 for k in range(-4, 5))
D_VALUES_TABLE6 = tuple(k * math.pi / 2.0 for k in range(-3, 4))

# Two ray directions are "the same" (step III de-duplication) when their
# unit-vector components agree to this: it absorbs the 1e-16 noise of
# different angle sums that are equal modulo 2π, and nothing else (counts are
# the same from 1e-12 to 1e-6).
DIRECTION_TOLERANCE = 1e-9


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


def basis_arrays(bases):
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
        raise PaperError(QT_TRANSLATE_NOOP(
            "core", "need one reference polygon per training sample (got {0:d} and {1:d})"),
            len(bases), len(polygons_utm))
    angles, cameras, ground_z = basis_arrays(bases)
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
    zero-based as Table 6 prints it).  Raises PaperError."""
    match = _VIEW_TEXT.search(text or "")
    if not match:
        raise PaperError(QT_TRANSLATE_NOOP(
            "core", "cannot read the view {0!r} (expected d=(…) s=(…) c=(…))"), text)
    try:
        d = tuple(_half_pi_value(v) for v in match.group(1).split(","))
        sg = tuple(int(v) for v in match.group(2).split(","))
        c = tuple(int(v) for v in match.group(3).split(","))
    except (ValueError, ZeroDivisionError, OverflowError) as err:  # user text
        raise PaperError(QT_TRANSLATE_NOOP("core", "cannot read the view {0!r}"), text) from err
    if len(d) != 3 or len(sg) != 3 or len(c) != 3 or sorted(c) != [0, 1, 2] \
            or any(v not in (-1, 1) for v in sg):
        raise PaperError(QT_TRANSLATE_NOOP(
            "core", "the view {0!r} needs three offsets, three signs ±1 and an order "
                    "of 0, 1, 2"), text)
    return View(d_rad=d, s=sg, c=c)
