"""Mapping photos to the ground with either method, behind one interface.

A *mapper* (``Mapper``) is one photo ready for use: ``pixel_to_ground``,
``footprint``, ``ground_to_pixel`` and ``gsd_m``, in the UTM grid of the run.
The rigorous method (``core.rigorous.projection``, default) and the paper's
(``core.paper``) both provide one; ``mapper_for`` picks by the calibration
document.

The ground is chosen by ``GroundSpec.known``, a ``codes.Ground`` (the
``KNOWN`` parameter of the algorithms, the dock's ground choice): the
metadata plane ``Z = abs_alt − rel_alt`` of each photo, a DEM, or a fixed Z,
X or Y (the paper's formulas (9), (7), (8)).
"""

import math
from dataclasses import dataclass, replace
from typing import Optional, Protocol, Tuple, runtime_checkable

import numpy as np

from . import paper
from .codes import Ground, Method
from .errors import QT_TRANSLATE_NOOP, CalibrationError, GroundError, ModelError
from .geometry import camera, geodesy, terrain
from .io.calibration_file import read_calibration
from .rigorous import calibration, projection, uncertainty
from .rigorous.projection import Correction

DEFAULT_FOOTPRINT_RANGE_M = 1000.0


@runtime_checkable
class Mapper(Protocol):
    """One photo under a method, in the UTM grid ``epsg`` of the run.

    Pixels are (col, row), col right and row down from the image's top-left
    *corner* (the top-left pixel's centre is (0.5, 0.5)); ground points are
    (N, 3) UTM X, Y and height Z in metres.  Arrays in, arrays out."""

    method: str            # a codes.Method value
    terrain_hides: bool    # whether a DEM can hide ground from the camera
    meta: object           # the photo's core.io.metadata.PhotoMetadata
    surface: object        # the ground: terrain.Plane, VerticalPlane or Dem
    epsg: int

    @property
    def position(self) -> np.ndarray:
        """The camera centre (3,)."""

    @property
    def image_size(self) -> Tuple[int, int]:
        """(width, height) in pixels of the photo's file."""

    def pixel_to_ground(self, col, row, max_range_m: float = terrain.DEFAULT_MAX_RANGE_M):
        """(points (N, 3), ok (N,), range_m (N,)); NaN where a ray misses."""

    def ground_to_pixel(self, points):
        """(col, row, in_front, inside, range_m) of ground points (N, 3)."""

    def project(self, points):
        """(col, row, valid) of many ground points: the lean path of resampling."""

    def sees(self, points):
        """``ground_to_pixel`` with ``visible`` before the range: on the image,
        in front and, where ``terrain_hides``, not hidden behind the DEM."""

    def footprint(self, max_range_m: float = DEFAULT_FOOTPRINT_RANGE_M, per_edge: int = 8):
        """(vertices (K, 3), clipped): the photo's outline on the ground."""

    def gsd_m(self) -> float:
        """Ground size of a pixel at the image centre (m); NaN without ground."""

    def attributes(self) -> dict:
        """Method-specific attributes for the footprint layer."""


@dataclass(frozen=True)
class GroundSpec:
    """Which ground pixels are mapped onto (see the module docstring)."""

    known: Ground = Ground.PLANE
    value: Optional[float] = None
    dem: Optional[terrain.Dem] = None

    def surface(self, meta, takeoff_z: Optional[float] = None):
        """The ground surface for one photo (a plane, vertical plane or DEM).
        The metadata plane is ``abs_alt − rel_alt``; without it, in the
        take-off + relative altitude mode, the take-off height ``takeoff_z``."""
        if self.known == Ground.PLANE:
            if meta.ground_z is not None:
                return terrain.Plane(meta.ground_z)
            if takeoff_z is not None and meta.rel_alt is not None:
                return terrain.Plane(float(takeoff_z))
            raise _no_ground_plane(meta)
        if self.known == Ground.DEM:
            if self.dem is None:
                raise GroundError(QT_TRANSLATE_NOOP("core", "KNOWN=DEM needs a DEM"))
            return self.dem
        if self.value is None or not math.isfinite(self.value):
            raise GroundError(QT_TRANSLATE_NOOP("core", "a fixed X, Y or Z needs a finite VALUE"))
        if self.known == Ground.Z:
            return terrain.Plane(float(self.value))
        if self.known in (Ground.X, Ground.Y):
            return terrain.VerticalPlane(self.known - Ground.X, float(self.value))
        # programming error: GroundSpec is made from a Ground member
        raise ValueError("unknown ground choice %r" % (self.known,))


def _no_ground_plane(meta) -> ModelError:
    """What the metadata lacks for a ground plane, and what to give instead."""
    missing = meta.missing_altitudes
    if missing == ("rel_alt",):
        return ModelError(QT_TRANSLATE_NOOP(
            "core", "no relative altitude in the metadata (the absolute altitude was read): the "
            "take-off ground plane (absolute − relative altitude) is unknown; give a DEM or a "
            "fixed ground height (KNOWN=Z with VALUE)"))
    if missing == ("abs_alt",):
        return ModelError(QT_TRANSLATE_NOOP(
            "core", "no absolute altitude in the metadata (the relative altitude was read): "
            "give the take-off ground height (TAKEOFF_Z with ALTITUDE = take-off + relative "
            "altitude) or a DEM"))
    if getattr(meta, "exif_alt", None) is not None:
        return ModelError(QT_TRANSLATE_NOOP(
            "core", "no usable absolute altitude (the EXIF altitude {0} m is not a camera "
            "height) and no relative altitude: the camera height is unknown; give the flying "
            "height above the take-off ground (FLYING_HEIGHT) with the take-off height "
            "(TAKEOFF_Z and ALTITUDE = take-off + relative altitude) or a DEM"), meta.exif_alt)
    return ModelError(QT_TRANSLATE_NOOP(
        "core", "no absolute and no relative altitude in the metadata: the camera height is "
        "unknown; give the flying height above the take-off ground (FLYING_HEIGHT) with the "
        "take-off height (TAKEOFF_Z and ALTITUDE = take-off + relative altitude) or a DEM"))


def ground_points(xy, given_z, surface) -> np.ndarray:
    """(N, 3) points at ``xy`` (N, 2): the given heights (N,), else the
    surface's (NaN off a DEM)."""
    z = np.where(np.isfinite(given_z), given_z, surface.height(xy[:, 0], xy[:, 1]))
    return np.column_stack([xy, z])


class RigorousMapper:
    """A photo under the rigorous model, optionally calibrated."""

    method = Method.RIGOROUS.value
    terrain_hides = True  # rays are straight lines from the camera: a hill hides what is behind

    def __init__(self, meta, surface, correction: Correction, epsg: int,
                 takeoff_z: Optional[float] = None):
        self.meta = meta
        self.surface = surface
        self.correction = correction  # for error propagation (core.rigorous.uncertainty)
        self.model = projection.photo_model(meta, correction, epsg=epsg, takeoff_z=takeoff_z)
        self.epsg = self.model.epsg
        self._gsd = None

    @property
    def position(self):
        return self.model.position

    @property
    def image_size(self):
        """(width, height) in pixels of the photo's file."""
        return self.model.intrinsics.width, self.model.intrinsics.height

    def pixel_to_ground(self, col, row, max_range_m=terrain.DEFAULT_MAX_RANGE_M):
        return projection.pixel_to_ground(self.model, col, row, self.surface, max_range_m)

    def ground_to_pixel(self, points):
        return projection.ground_to_pixel(self.model, points)

    def project(self, points):
        """Pixels of many ground points (N, 3), the lean path for resampling:
        (col, row, valid) with NaN where the lens model does not hold."""
        points = np.asarray(points, dtype=float)
        cam = (points - self.model.position) @ self.model.R_enu_from_cam
        return camera.ray_to_pixel(self.model.intrinsics, cam)

    def sees(self, points):
        """``ground_to_pixel`` plus ``visible``: on the image, in front of
        the camera and not hidden behind the DEM."""
        col, row, in_front, inside, rng = self.ground_to_pixel(points)
        visible = inside.copy()
        if visible.any():
            idx = np.nonzero(visible)[0]
            points = np.atleast_2d(np.asarray(points, dtype=float))
            visible[idx] = terrain.line_of_sight(self.surface, self.position, points[idx])
        return col, row, in_front, inside, visible, rng

    def footprint(self, max_range_m=DEFAULT_FOOTPRINT_RANGE_M, per_edge=8):
        vertices, clipped, self._gsd = projection.footprint_and_gsd(
            self.model, self.surface, per_edge, max_range_m)
        return vertices, clipped

    def gsd_m(self) -> float:
        """Ground size of a pixel at the image centre (m): from the rays of the
        last ``footprint`` when there was one (the same rays)."""
        if self._gsd is None:
            self._gsd = projection.ground_sample_distance_m(self.model, self.surface)
        return self._gsd

    def attributes(self) -> dict:
        """Method-specific attributes for the footprint layer."""
        return {}


class PaperMapper:
    """A photo under the paper's model (``core.paper``) with the view and
    fields of view of a paper calibration: its calibrated basis (step VI)
    and formulas (7)–(9).  The model's rays are lines, not half-lines (its
    pixel rays may point away from the ground, as under the paper's view 4),
    so any finite intersection within range counts."""

    method = Method.PAPER.value
    terrain_hides = False  # lines met by the DEM by iteration: nothing hides (see sees)

    def __init__(self, meta, surface, doc: dict, epsg: int):
        missing = paper.missing_field(meta)
        if missing is not None:  # the caller names the photo
            raise ModelError(QT_TRANSLATE_NOOP("core", "missing {0} (needed by the paper method)"),
                             missing)
        basis = paper.primary_basis(meta, epsg)
        self.meta = meta
        self.surface = surface
        self.epsg = epsg
        self.basis = paper.calibrated_basis(basis, view_from_doc(doc), doc["tx_rad"],
                                            doc["ty_rad"])

    @property
    def position(self):
        return self.basis.camera_utm

    @property
    def image_size(self):
        return self.basis.s_y_px, self.basis.s_x_px

    def pixel_to_ground(self, col, row, max_range_m=terrain.DEFAULT_MAX_RANGE_M):
        col = np.ravel(np.asarray(col, dtype=float))
        row = np.ravel(np.asarray(row, dtype=float))
        surface = self.surface
        if isinstance(surface, terrain.Plane):
            xyz = np.stack(paper.pixel_to_ground(self.basis, col, row, "Z", surface.z_m), -1)
        elif isinstance(surface, terrain.VerticalPlane):
            known = "XY"[surface.axis]
            xyz = np.stack(paper.pixel_to_ground(self.basis, col, row, known, surface.value_m),
                           -1)
        else:
            xyz = self._on_dem(col, row, surface)
        rng = np.linalg.norm(xyz - self.position, axis=-1)
        ok = np.all(np.isfinite(xyz), axis=-1) & (rng <= max_range_m)
        xyz[~ok] = np.nan
        return xyz, ok, np.where(ok, rng, np.nan)

    def _on_dem(self, col, row, dem, iterations=30):
        """Formula (9) with Z from the DEM at the point: fixed-point
        iteration from the metadata plane (the paper gives Z as known)."""
        z = np.full(col.shape, self.basis.ground_z_m)
        for _ in range(iterations):
            x, y, _ = paper.pixel_to_ground(self.basis, col, row, "Z", z)
            z_new = dem.height(x, y)
            if np.all(np.abs(np.nan_to_num(z_new - z, nan=0.0)) < 1e-4):
                z = z_new
                break
            z = z_new
        x, y, _ = paper.pixel_to_ground(self.basis, col, row, "Z", z)
        return np.stack([x, y, z], -1)

    def ground_to_pixel(self, points):
        """Inverse of formula (6): ``Aᵀ(P − S) = t·[x', y', −1]``.  As the
        model's rays are lines, either sign of t is "in front" (under the
        paper's view 4 the rays of ground points have t < 0)."""
        points = np.atleast_2d(np.asarray(points, dtype=float))
        b = self.basis
        local = (points - self.position) @ b.A
        t = -local[:, 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            col = local[:, 0] / t * b.s_y_px + b.y0_px
            row = local[:, 1] / t * b.s_x_px + b.x0_px
        in_front = np.isfinite(col) & np.isfinite(row) & (t != 0)
        inside = in_front & (col >= 0) & (col <= b.s_y_px) & (row >= 0) & (row <= b.s_x_px)
        return col, row, in_front, inside, np.linalg.norm(points - self.position, axis=1)

    def project(self, points):
        """(col, row, valid) of ground points, for resampling."""
        col, row, in_front, _, _ = self.ground_to_pixel(points)
        return col, row, in_front

    def sees(self, points):
        """``ground_to_pixel`` plus ``visible`` (= on the image: the paper's
        line model has no notion of terrain hiding anything)."""
        col, row, in_front, inside, rng = self.ground_to_pixel(points)
        return col, row, in_front, inside, inside.copy(), rng

    def footprint(self, max_range_m=DEFAULT_FOOTPRINT_RANGE_M, per_edge=1):
        """The calibrated polygon P' (step V): the four image corners TL, BL,
        BR, TR of ``paper.footprint`` on this ground.  A corner off the DEM
        is taken on the metadata plane (formula (9) with its Z), a corner
        farther than ``max_range_m`` horizontally is pulled in to it; either
        makes the footprint clipped."""
        b = self.basis
        cols, rows = paper.corner_pixels(b.s_x_px, b.s_y_px)
        xyz, ok, _ = self.pixel_to_ground(cols, rows, math.inf)
        if not ok.all():
            on_plane = np.stack(paper.pixel_to_ground(b, cols, rows, "Z", b.ground_z_m), -1)
            xyz = np.where(ok[:, None], xyz, on_plane)
        d = xyz[:, :2] - self.position[:2]
        norm = np.linalg.norm(d, axis=1)
        # A corner whose line meets no plane (inf or NaN) is at the limit
        # along the image centre's direction rather than nowhere.
        defined = np.isfinite(norm)
        if not defined.all():
            centre = np.ravel(paper.pixel_to_ground(b, [b.y0_px], [b.x0_px], "Z", b.ground_z_m))
            toward = centre[:2] - self.position[:2]
            toward = toward if np.all(np.isfinite(toward)) and np.any(toward) else (1.0, 0.0)
            d[~defined] = toward
            norm = np.where(defined, norm, math.inf)
            xyz[~defined, 2] = b.ground_z_m
        far = norm > max_range_m
        clipped = bool(not ok.all() or far.any())
        if far.any():
            unit = d[far] / np.linalg.norm(d[far], axis=1)[:, None]
            xyz[far, :2] = self.position[:2] + max_range_m * unit
            xyz[far, 2] = b.ground_z_m
        return xyz, clipped

    def gsd_m(self) -> float:
        """Ground distance between the centre pixel and its neighbours."""
        c, r = self.basis.s_y_px / 2.0, self.basis.s_x_px / 2.0
        xyz, ok, _ = self.pixel_to_ground([c, c + 1.0, c], [r, r, r + 1.0])
        if not ok.all():
            return math.nan
        return float(math.sqrt(np.linalg.norm(xyz[1] - xyz[0]) * np.linalg.norm(xyz[2] - xyz[0])))

    def attributes(self) -> dict:
        """The calibrated basis for the footprint layer (Table 8's rows)."""
        b = self.basis
        values = {"x0": b.x0_px, "y0": b.y0_px, "gamma_rad": float(b.angles_rad[0]),
                  "theta_rad": float(b.angles_rad[1]), "psi_rad": float(b.angles_rad[2]),
                  "tx_rad": b.t_x_rad, "ty_rad": b.t_y_rad}
        for i in range(3):
            for j in range(3):
                values["a%d%d" % (i + 1, j + 1)] = float(b.A[i, j])
        return values


def view_from_doc(doc: dict) -> paper.View:
    """The paper view stored in a calibration document."""
    v = doc["view"]
    try:
        view = paper.View(d_rad=tuple(float(x) for x in v["d"]), s=tuple(int(x) for x in v["s"]),
                          c=tuple(int(x) for x in v["c"]))
    except (KeyError, TypeError, ValueError):  # the document's values
        raise CalibrationError(QT_TRANSLATE_NOOP("core", "invalid paper view {0!r}"), v) from None
    if len(view.d_rad) != 3 or len(view.s) != 3 or sorted(view.c) != [0, 1, 2]:
        raise CalibrationError(QT_TRANSLATE_NOOP("core", "invalid paper view {0!r}"), v)
    return view


def check_calibration(doc: dict, path: Optional[str] = None) -> None:
    """Raise CalibrationError when a calibration document's method
    parameters are unusable (the file format itself is checked on reading);
    the message starts with ``path`` when given."""
    try:
        if doc["method"] == Method.PAPER:
            view_from_doc(doc)
            for key in ("tx_rad", "ty_rad"):
                value = doc[key]
                if not isinstance(value, (int, float)) or not 0.0 < value < math.pi:
                    raise CalibrationError(QT_TRANSLATE_NOOP(
                        "core", "invalid field of view {0}={1!r}"), key, value)
        else:
            calibration.correction_from_doc(doc)
    except CalibrationError as err:
        if path is None:
            raise
        raise CalibrationError(QT_TRANSLATE_NOOP("core", "{0}: {1}"), path, err) from None


def load_calibration(path: str) -> dict:
    """The calibration document of the file at ``path``, read and checked
    for use; CalibrationFileError or CalibrationError name the file."""
    doc = read_calibration(path)
    check_calibration(doc, path)
    return doc


def view_to_doc(view: paper.View) -> dict:
    return {"d": list(view.d_rad), "s": list(view.s), "c": list(view.c)}


def mapper_for(meta, doc: Optional[dict], ground: GroundSpec, epsg: int,
               takeoff_z: Optional[float] = None, yaw_source: Optional[str] = None) -> Mapper:
    """The mapper of a photo: the method of the calibration document ``doc``
    (None: the uncalibrated rigorous model).  ``yaw_source`` overrides the
    calibration's.  Raises ModelError when the photo's metadata cannot give
    a model, with the reason."""
    surface = ground.surface(meta, takeoff_z)
    if doc is not None and doc["method"] == Method.PAPER:
        return PaperMapper(meta, surface, doc, epsg)
    correction = Correction() if doc is None else calibration.correction_from_doc(doc)
    if yaw_source is not None:
        correction = replace(correction, yaw_source=yaw_source)
    return RigorousMapper(meta, surface, correction, epsg, takeoff_z)


def estimate_takeoff_z(metas, dem: Optional[terrain.Dem], epsg: int) -> Optional[float]:
    """Ground height at take-off for the "take-off + relative altitude" mode,
    taken under the photo with the lowest relative altitude (the nearest to
    take-off that the photos tell): from the DEM, or without one from that
    photo's metadata plane (which makes the mode equal to absolute altitude).
    None when unknown."""
    candidates = [m for m in metas if m.rel_alt is not None and m.lat is not None]
    if not candidates:
        return None
    first = min(candidates, key=lambda m: m.rel_alt)
    if dem is None:
        return first.ground_z
    x, y = geodesy.lonlat_to_utm(first.lon, first.lat, epsg)
    z = float(dem.height(x, y))
    return z if np.isfinite(z) else None


# -- error bars (core.rigorous.uncertainty; README "Error bars") ----------------
@dataclass(frozen=True)
class ErrorSettings:
    """What the user says of the errors propagation cannot know: the σ of a
    picked pixel and of the DEM's heights (the algorithms' PIXEL_SIGMA and
    DEM_SIGMA)."""

    pixel_sigma_px: float = uncertainty.DEFAULT_PIXEL_SIGMA_PX
    dem_sigma_m: float = uncertainty.DEFAULT_DEM_SIGMA_M


def error_model(mapper: "RigorousMapper", doc: Optional[dict], ground: GroundSpec,
                settings: ErrorSettings = ErrorSettings()) -> uncertainty.ErrorModel:
    """The errors a rigorous photo's ground points are propagated from: the
    calibration's (``doc`` of version 3), else its metadata class's; the
    ground's σ: DEM_SIGMA on a DEM, the relative altitude's on the metadata
    plane (in the photo's vertical σ), none for a fixed Z, X or Y (given)."""
    on_plane = ground.known == Ground.PLANE
    ground_sigma = settings.dem_sigma_m if ground.known == Ground.DEM else 0.0
    source = mapper.model.intrinsics.source
    if doc is not None:
        return uncertainty.calibration_error_model(mapper.meta, doc, source, on_plane,
                                                   settings.pixel_sigma_px, ground_sigma)
    return uncertainty.metadata_error_model(mapper.meta, source, on_plane,
                                            settings.pixel_sigma_px, ground_sigma)


def paper_radius_m(doc: dict) -> float:
    """The one error bar the paper method can give: the 95 % radius of its
    own reference residuals (the calibration's corner deviations, formula
    (4)), as if they were a circular normal error — r95 = rms·√(ln 20).
    The model has no parameters with a covariance to propagate; NaN
    without residuals."""
    residuals = np.array([v for p in doc.get("photos", []) for v in p.get("residuals_m", [])],
                         dtype=float)
    if not residuals.size:
        return math.nan
    return float(np.sqrt(np.mean(residuals ** 2)) * math.sqrt(math.log(1.0 / (1.0 - 0.95))))


@dataclass
class GroundErrors:
    """Error bars of pixels' ground points (arrays (N,), NaN where there is
    none; ``core.rigorous.uncertainty.ErrorSummary``'s meanings) and
    ``flags`` (N,) why not (None where there is one)."""

    h95_m: np.ndarray
    major_m: np.ndarray
    minor_m: np.ndarray
    azimuth_deg: np.ndarray
    z95_m: np.ndarray
    flags: np.ndarray


def ground_errors(mapper: Mapper, doc: Optional[dict], ground: GroundSpec, col, row,
                  settings: ErrorSettings = ErrorSettings(),
                  max_range_m: float = terrain.DEFAULT_MAX_RANGE_M) -> GroundErrors:
    """The error bars of the ground points of pixels (col, row) of a photo:
    the rigorous model's propagated (``core.rigorous.uncertainty``), the
    paper method's radius of its residuals (``paper_radius_m``: h95 only).
    ``z95_m`` only on a DEM."""
    col = np.ravel(np.asarray(col, dtype=float))
    n = len(col)
    nan = np.full(n, np.nan)
    if mapper.method == Method.PAPER:
        _, ok, _ = mapper.pixel_to_ground(col, row, max_range_m)
        flags = np.full(n, None, dtype=object)
        return GroundErrors(np.where(ok, paper_radius_m(doc), np.nan), nan, nan.copy(),
                            nan.copy(), nan.copy(), flags)
    errors = error_model(mapper, doc, ground, settings)
    prop = uncertainty.propagate(mapper.model, mapper.correction, mapper.meta, errors, col, row,
                                 mapper.surface, max_range_m, keep_jacobian=False)
    s = uncertainty.summarise(prop.cov)
    z95 = s.z95_m if ground.known == Ground.DEM else nan
    return GroundErrors(s.h95_m, s.major_m, s.minor_m, s.azimuth_deg, z95, prop.flags)


@dataclass(frozen=True)
class PointError:
    """One pixel's error bar, for the photo dock: None where there is none
    (``flag`` says why)."""

    h95_m: Optional[float]
    major_m: Optional[float]
    minor_m: Optional[float]
    azimuth_deg: Optional[float]
    z95_m: Optional[float]
    flag: Optional[str]


def point_error(mapper: Mapper, doc: Optional[dict], ground: GroundSpec, col: float,
                row: float, settings: ErrorSettings = ErrorSettings()) -> PointError:
    """The error bar of one pixel (col, row) of a photo: the photo dock's
    "± 1.3 m (95 %)" (``h95_m``) and its ellipse (semi-axes, azimuth of the
    major axis clockwise from grid north)."""
    e = ground_errors(mapper, doc, ground, [col], [row], settings)

    def shown(values):
        return float(values[0]) if np.isfinite(values[0]) else None

    return PointError(shown(e.h95_m), shown(e.major_m), shown(e.minor_m),
                      shown(e.azimuth_deg), shown(e.z95_m), e.flags[0])


def footprint_error_max_m(mapper: Mapper, doc: Optional[dict], ground: GroundSpec,
                          settings: ErrorSettings = ErrorSettings(), per_edge: int = 8,
                          max_range_m: float = DEFAULT_FOOTPRINT_RANGE_M) -> float:
    """The largest 95 % horizontal radius over a footprint's vertices (the
    image border's pixels, ``projection.image_outline``); NaN when any
    vertex has none (a ray that misses, grazes or sees the horizon: the
    outline is then not an error-bounded one)."""
    if mapper.method == Method.PAPER:
        cols, rows = paper.corner_pixels(mapper.basis.s_x_px, mapper.basis.s_y_px)
    else:
        cols, rows = projection.image_outline(mapper.model.intrinsics, per_edge)
    h95 = ground_errors(mapper, doc, ground, cols, rows, settings, max_range_m).h95_m
    return float(np.max(h95)) if np.all(np.isfinite(h95)) else math.nan


def pixel_errors_px95(mapper: Mapper, doc: Optional[dict], ground: GroundSpec, points,
                      height_from_ground, settings: ErrorSettings = ErrorSettings()):
    """The 95 % radius (px, (N,)) of where fixed ground points (N, 3) appear
    in a photo, from the camera's errors and, where ``height_from_ground``
    (N,) bool says the point's height came from the DEM, the DEM's height
    σ (on the metadata plane the camera's height above it is already in
    the photo's vertical σ).  NaN under the paper method (no
    propagation) and where the point is not in front of the camera."""
    points = np.atleast_2d(np.asarray(points, dtype=float))
    n = len(points)
    if mapper.method == Method.PAPER:
        return np.full(n, np.nan)
    col, row, in_front, _, _ = mapper.ground_to_pixel(points)
    errors = error_model(mapper, doc, ground, settings)
    height_sigma = np.where(np.asarray(height_from_ground, dtype=bool),
                            errors.ground_sigma_m, 0.0)
    cov = uncertainty.pixel_cov_of_ground_points(
        mapper.model, mapper.correction, mapper.meta, errors, np.where(in_front, col, np.nan),
        np.where(in_front, row, np.nan), points, height_sigma)
    return uncertainty.summarise(cov).h95_m
