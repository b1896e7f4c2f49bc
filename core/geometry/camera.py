"""Camera interior model: pinhole with square-ish pixels and Brown distortion.

Conventions (used everywhere in DirectGeo):

- Pixel coordinates ``(col, row)``: col to the right, row down, in pixels of
  the image as stored in the file, origin at the top-left *corner* of the
  image, so the centre of the top-left pixel is (0.5, 0.5) and the image
  centre is exactly (W/2, H/2).  Libraries that put the origin at the
  *centre* of the top-left pixel (OpenCV, orthority: the image centre at
  ((W − 1)/2, (H − 1)/2)) are 0.5 px off: their (u, v) is our
  (col − 0.5, row − 0.5), and their principal point is our cx − 0.5,
  cy − 0.5.  DJI's DewarpData centre offsets are taken from (W/2, H/2).
- Camera frame: x right, y down, z forward along the optical axis — the
  computer-vision (OpenCV) frame.  The photogrammetric frame of ω-φ-κ
  attitudes is another one: x right, y *up*, z *back* (the camera looks along
  −z), i.e. this frame turned 180° about x.
- Normalised image coordinates ``x = (col − cx)/fx``, ``y = (row − cy)/fy``
  of the *undistorted* ray (x, y, 1).
- Brown distortion as OpenCV and DJI's DewarpData define it, mapping
  undistorted normalised coordinates to distorted ones:
  ``xd = x·(1 + k1 r² + k2 r⁴ + k3 r⁶) + 2 p1 x y + p2 (r² + 2x²)``,
  ``yd = y·(1 + k1 r² + k2 r⁴ + k3 r⁶) + p1 (r² + 2y²) + 2 p2 x y``.
"""

import math
from dataclasses import dataclass, replace
from functools import cached_property, lru_cache
from typing import Optional, Protocol

import numpy as np

# Diagonal of the 36 × 24 mm "full frame" the 35 mm equivalent focal refers to.
FULL_FRAME_DIAGONAL_MM = math.hypot(36.0, 24.0)  # 43.27 mm

# The 35 mm equivalent focal on a cropped frame.  The equivalent (Exif
# FocalLengthIn35mmFilm) is the focal giving a 36 × 24 mm frame the same
# diagonal angle of view (CIPA DCG-001), and a camera states it for its
# sensor's full frame: DJI's Phantom 3 Professional camera (FC300S: 6.17 ×
# 4.55 mm 4:3 sensor, 3.61 mm lens) is "20 mm (35 mm format equivalent),
# FOV 94°", and 2·atan(43.27 / 2 / 20) = 94.5° is the diagonal of its 4:3
# frame, not of the 16:9 photos it also takes (4000 × 2250, 89°).  DJI's 16:9
# modes keep the sensor's width and crop its height, so the diagonal the
# equivalent belongs to is the native frame's, W·√(1 + 1/a²) for a sensor of
# aspect a: W·5/4 on a 4:3 sensor.  For that FC300S photo this gives
# f = 2311 px where the 16:9 diagonal gives 2121 px (the physics, 3.61 mm on
# 1.5425 µm pixels: 2340 px; an SfM of the flight: 2224 px).  No DJI sensor
# is 16:9, so a 16:9 frame is always such a crop; any other aspect is taken
# as the sensor's own (4:3 and 3:2 photos are full frames).
WIDE_ASPECT = 16.0 / 9.0
WIDE_ASPECT_TOLERANCE = 0.01
# A sensor's aspect from its crop factor (35 mm equivalent / focal): DJI's
# 1-inch type cameras (crop ≈ 2.7: Phantom 4 Pro/RTK FC6310, Mavic 2 Pro,
# Air 2S) and APS-C or full-frame ones (crop ≤ 1.6: Zenmuse X7, P1) are 3:2;
# all others (1/2.3" to 4/3", crop 2 and from 3.5 on) are 4:3, which is also
# taken when the focal in mm is not known.
ONE_INCH_CROP = (2.5, 2.95)
LARGE_SENSOR_MAX_CROP = 1.75

# Where the interior orientation came from, best first.
SOURCE_DEWARP = "dewarp"            # DJI DewarpData: focal, centre and lens
SOURCE_CALIBRATED = "calibrated"    # DJI CalibratedFocalLength/OpticalCenter
SOURCE_FOCAL_PLANE = "focal_plane"  # EXIF focal × focal-plane resolution
SOURCE_FOCAL35 = "focal35"          # 35 mm equivalent through the diagonal
SOURCE_PAPER = "paper"              # not a physical model; see core.paper


class Lens(Protocol):
    """Brown distortion coefficients (see the module docstring): floats for
    one camera (``Intrinsics``), or arrays broadcast against the points
    (``core.rigorous.adjustment.ArrayLens``: each point its photo's lens)."""

    k1: object
    k2: object
    k3: object
    p1: object
    p2: object

    @property
    def has_distortion(self) -> bool:
        """Whether any coefficient is non-zero (else distortion is skipped)."""


@dataclass(frozen=True)
class Intrinsics:
    """Interior orientation of one image size.

    ``width``/``height`` are the pixel dimensions these numbers apply to;
    ``fx``, ``fy`` focal lengths in pixels; ``cx``, ``cy`` the principal point
    in pixel coordinates (see the module docstring); k1, k2, k3 radial and
    p1, p2 tangential distortion; ``source`` one of the ``SOURCE_*`` names.
    """

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float
    k1: float = 0.0
    k2: float = 0.0
    k3: float = 0.0
    p1: float = 0.0
    p2: float = 0.0
    source: str = ""

    @property
    def has_distortion(self) -> bool:
        return any((self.k1, self.k2, self.k3, self.p1, self.p2))

    @cached_property
    def fold_radius(self) -> float:
        """See ``fold_radius``; computed once per lens."""
        return fold_radius(self)

    @cached_property
    def undistorted_bounds(self) -> tuple:
        """See ``undistorted_bounds``; computed once per lens."""
        return undistorted_bounds(self)

    @cached_property
    def undistortion_table(self) -> "UndistortionTable":
        """See ``UndistortionTable``; computed once per lens."""
        return UndistortionTable(self)

    def scaled(self, width: int, height: int) -> "Intrinsics":
        """The same lens for a resized copy of ``width`` × ``height`` pixels.

        Pixel coordinates measure from the image corner, so a resize scales
        focal and principal point by the same factor per axis; distortion is
        in normalised units and does not change.
        """
        if (width, height) == (self.width, self.height):
            return self
        sx = width / self.width
        sy = height / self.height
        return replace(self, width=width, height=height, fx=self.fx * sx, fy=self.fy * sy,
                       cx=self.cx * sx, cy=self.cy * sy)

    def with_changes(self, **changes) -> "Intrinsics":
        return replace(self, **changes)


def intrinsics_from_metadata(meta) -> Optional[Intrinsics]:
    """Interior orientation of a photo from its metadata, best source first:
    DewarpData > CalibratedFocalLength/OpticalCenter > EXIF focal with the
    focal-plane resolution > 35 mm equivalent (``f_px = f35 · diag_px / 43.27``,
    the diagonal of the sensor's full frame: see ``focal35_diagonal_px``).

    The numbers refer to the size the metadata describes (``width``/``height``)
    and are scaled to the file's pixels when a resized copy differs from it.
    ``None`` when nothing gives a usable (finite, positive) focal length or
    the size is unknown.
    """
    width, height = meta.width, meta.height
    if not width or not height:
        width, height = meta.frame_width, meta.frame_height
    if not width or not height:
        return None
    intr = _reference_intrinsics(meta, width, height)
    if intr is None:
        return None
    frame_w, frame_h = meta.frame_width or width, meta.frame_height or height
    intr = intr.scaled(frame_w, frame_h)
    values = (intr.fx, intr.fy, intr.cx, intr.cy, intr.k1, intr.k2, intr.k3, intr.p1, intr.p2)
    # Metadata from anywhere: a focal that overflows is no focal at all.
    if not all(math.isfinite(v) for v in values) or intr.fx <= 0 or intr.fy <= 0:
        return None
    return intr


def _reference_intrinsics(meta, width: int, height: int) -> Optional[Intrinsics]:
    if meta.dewarp is not None:
        fx, fy, dcx, dcy, k1, k2, p1, p2, k3 = meta.dewarp
        return Intrinsics(width, height, fx, fy, width / 2.0 + dcx, height / 2.0 + dcy,
                          k1=k1, k2=k2, k3=k3, p1=p1, p2=p2, source=SOURCE_DEWARP)
    if meta.calibrated_focal_px is not None:
        cx = meta.calibrated_cx if meta.calibrated_cx is not None else width / 2.0
        cy = meta.calibrated_cy if meta.calibrated_cy is not None else height / 2.0
        f = meta.calibrated_focal_px
        return Intrinsics(width, height, f, f, cx, cy, source=SOURCE_CALIBRATED)
    if meta.focal_mm is not None and meta.focal_plane_px_per_mm is not None:
        f = meta.focal_mm * meta.focal_plane_px_per_mm
        return Intrinsics(width, height, f, f, width / 2.0, height / 2.0,
                          source=SOURCE_FOCAL_PLANE)
    if meta.focal35_mm is not None:
        f = meta.focal35_mm * focal35_diagonal_px(width, height, meta.focal_mm,
                                                  meta.focal35_mm) / FULL_FRAME_DIAGONAL_MM
        return Intrinsics(width, height, f, f, width / 2.0, height / 2.0, source=SOURCE_FOCAL35)
    return None


def focal35_diagonal_px(width: int, height: int, focal_mm: Optional[float],
                        focal35_mm: float) -> float:
    """The diagonal (pixels) of the frame a 35 mm equivalent focal refers
    to: the image's own, except for a 16:9 photo, a crop of a 4:3 or 3:2
    sensor that kept its width (see ``WIDE_ASPECT``): then the native frame's."""
    if width < height or abs(width / height - WIDE_ASPECT) >= WIDE_ASPECT_TOLERANCE:
        return math.hypot(width, height)
    aspect = 4.0 / 3.0
    if focal_mm is not None and focal_mm > 0.0:
        crop = focal35_mm / focal_mm
        if ONE_INCH_CROP[0] <= crop <= ONE_INCH_CROP[1] or crop <= LARGE_SENSOR_MAX_CROP:
            aspect = 3.0 / 2.0
    return width * math.hypot(1.0, 1.0 / aspect)


def distort(intr: Lens, x, y):
    """Undistorted normalised (x, y) → distorted normalised (xd, yd)."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    r2 = x * x + y * y
    radial = 1.0 + r2 * (intr.k1 + r2 * (intr.k2 + r2 * intr.k3))
    xd = x * radial + 2.0 * intr.p1 * x * y + intr.p2 * (r2 + 2.0 * x * x)
    yd = y * radial + intr.p1 * (r2 + 2.0 * y * y) + 2.0 * intr.p2 * x * y
    return xd, yd


# From this many points on, undistortion starts from a table of the inverse
# map (computed once per lens) and needs two Newton steps instead of six.
TABLE_MIN_POINTS = 100_000
TABLE_NODES = (289, 217)
# Newton's last step (normalised units, |dx| + |dy|) below which a point has
# converged: 4e-5 px on a 4000 px focal, far below any pixel measurement.
UNDISTORT_CONVERGED = 1e-8


def undistort(intr: Intrinsics, xd, yd, iterations: int = 20, tol: float = 1e-9,
              use_table: Optional[bool] = None):
    """Distorted normalised (xd, yd) → undistorted (x, y) by Newton's method.

    Newton on the 2 × 2 Jacobian of ``distort`` converges in a few steps over
    the whole frame even for the strong barrel of small drone lenses, where
    the usual fixed-point iteration is slow at the corners.  It stops when
    every step is below ``tol``: convergence is quadratic, so after a step
    of 1e-9 the error is far below double precision's.  Many points at
    once start from ``Intrinsics.undistortion_table`` (bilinear in the
    inverse map, a small fraction of a pixel off but near the corners), where
    one step reaches 1e-9 (4e-6 px) and the rare larger steps get more.

    A distorted radius beyond what the lens polynomial reaches before it
    folds back (off the image, past the corners) has no inverse: there x and
    y are NaN, never the point Newton happened to stop at.

    ``use_table`` forces the choice (None: by the number of points), so a
    large job cast in chunks gets each point exactly as in one call.
    """
    xd = np.asarray(xd, dtype=float)
    yd = np.asarray(yd, dtype=float)
    if not intr.has_distortion:
        return xd.copy(), yd.copy()
    if use_table is None:
        use_table = xd.size >= TABLE_MIN_POINTS
    if use_table:
        x, y, covered = intr.undistortion_table.start(xd, yd)
        x, y, step = _newton(intr, xd, yd, x, y, 1, 0.0)
        # Newton converges quadratically: after a step of 3e-5 (0.1 px) the
        # error is about 1e-9 (4e-6 px).  The rest — near the lens's fold,
        # where the table is poorest, and off the table (outside the image)
        # — take the full iteration from the radial start, exactly as fewer
        # points would: near the fold, Newton from a poor start finds the
        # wrong root.
        again = (step > 3e-5) | ~covered
        step[~again] = 0.0
        if again.any():
            x[again], y[again], step[again] = _newton(
                intr, xd[again], yd[again], *_radial_start(intr, xd[again], yd[again]),
                iterations, tol)
    else:
        x, y, step = _newton(intr, xd, yd, *_radial_start(intr, xd, yd), iterations, tol)
    r_fold = intr.fold_radius
    no_inverse = ~(step < UNDISTORT_CONVERGED) | (x * x + y * y > r_fold * r_fold)
    if no_inverse.any():
        x = np.where(no_inverse, np.nan, x)
        y = np.where(no_inverse, np.nan, y)
    return x, y


# Newton steps on the radial polynomial alone (1-D, a sixth of a 2-D step's
# cost) before the 2-D Newton, which then has only the small tangential part
# and the last digits left.
RADIAL_STEPS = 3


def _radial_start(intr, xd, yd):
    """A start for the 2-D Newton: the inverse of the radial part alone at
    the distorted radius, by a few 1-D Newton steps from ``rd / f(rd)``.
    Where the 1-D slope vanishes (at the lens's fold) its steps are bounded;
    whatever root the 2-D Newton then finds beyond the fold is refused by
    ``undistort``."""
    k1, k2, k3 = intr.k1, intr.k2, intr.k3
    rd = np.sqrt(xd * xd + yd * yd)
    rd2 = rd * rd
    f = 1.0 + rd2 * (k1 + rd2 * (k2 + rd2 * k3))
    r = rd / np.where(f > 0.2, f, 1.0)
    for _ in range(RADIAL_STEPS):
        r2 = r * r
        g = r * (1.0 + r2 * (k1 + r2 * (k2 + r2 * k3))) - rd
        slope = 1.0 + r2 * (3.0 * k1 + r2 * (5.0 * k2 + r2 * 7.0 * k3))
        r = np.maximum(r - g / np.maximum(slope, 0.2), 0.0)
    scale = r / np.where(rd > 0.0, rd, 1.0)
    return xd * scale, yd * scale


def _newton(intr, xd, yd, x, y, iterations, tol):
    """Newton iterations of ``distort(x, y) = (xd, yd)`` from (x, y); stops
    early when every step is below ``tol``.  Returns (x, y, size of each
    point's last step, |dx| + |dy|)."""
    k1, k2, k3, p1, p2 = intr.k1, intr.k2, intr.k3, intr.p1, intr.p2
    # Updated in place: the callers' starts are arrays of their own.
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    # Far outside the lens model's range the iteration diverges and may
    # overflow: such points end as no inverse (``undistort``'s checks).
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        return _newton_steps(x, y, xd, yd, k1, k2, k3, p1, p2, iterations, tol)


def _newton_steps(x, y, xd, yd, k1, k2, k3, p1, p2, iterations, tol):
    # In-place arithmetic: a step is about fifty passes over the points,
    # each a new array otherwise.
    step = np.zeros_like(x)
    for _ in range(iterations):
        xx, yy, xy = x * x, y * y, x * y
        r2 = xx + yy
        radial = r2 * k3
        radial += k2
        radial *= r2
        radial += k1
        dradial = r2 * (6.0 * k3)  # 2 · d radial / d r²
        dradial += 4.0 * k2
        dradial *= r2
        dradial += 2.0 * k1
        radial *= r2
        radial += 1.0
        fx = x * radial
        fx += (2.0 * p1) * xy
        fx += p2 * (r2 + 2.0 * xx)
        fx -= xd
        fy = y * radial
        fy += (2.0 * p2) * xy
        fy += p1 * (r2 + 2.0 * yy)
        fy -= yd
        j12 = xy * dradial
        j12 += (2.0 * p1) * x
        j12 += (2.0 * p2) * y
        j11 = xx * dradial
        j11 += radial
        j11 += (2.0 * p1) * y
        j11 += (6.0 * p2) * x
        j22 = yy * dradial
        j22 += radial
        j22 += (6.0 * p1) * y
        j22 += (2.0 * p2) * x
        det = j11 * j22
        det -= j12 * j12
        dx = fx * j22
        dx -= fy * j12
        dx /= det
        dy = fy * j11
        dy -= fx * j12
        dy /= det
        x -= dx
        y -= dy
        step = np.abs(dx) + np.abs(dy)
        if tol and np.all(step < tol):
            break
    return x, y, step


class UndistortionTable:
    """The inverse lens map sampled on a grid of distorted normalised
    coordinates covering the image (and a margin), for starting Newton."""

    def __init__(self, intr: Intrinsics, nodes=TABLE_NODES):
        margin = 0.05
        x_lo, x_hi = (-intr.cx / intr.fx, (intr.width - intr.cx) / intr.fx)
        y_lo, y_hi = (-intr.cy / intr.fy, (intr.height - intr.cy) / intr.fy)
        pad_x, pad_y = margin * (x_hi - x_lo), margin * (y_hi - y_lo)
        self.xs = np.linspace(x_lo - pad_x, x_hi + pad_x, nodes[0])
        self.ys = np.linspace(y_lo - pad_y, y_hi + pad_y, nodes[1])
        gx, gy = np.meshgrid(self.xs, self.ys)
        ux, uy, _ = _newton(intr, gx, gy, *_radial_start(intr, gx, gy), 10, 1e-13)
        # Per cell the bilinear coefficients of x and y, interleaved
        # (a_x, a_y, b_x, b_y, c_x, c_y, d_x, d_y) with value
        # a + b·tx + c·ty + d·tx·ty: a lookup is one gather of 8 rows and a
        # few multiplications on contiguous arrays.
        rows = []
        for a in (ux, uy):
            c00, c10, c01, c11 = a[:-1, :-1], a[:-1, 1:], a[1:, :-1], a[1:, 1:]
            rows.append((c00, c10 - c00, c01 - c00, c11 - c10 - c01 + c00))
        self.coefficients = np.array([term.ravel() for pair in zip(*rows) for term in pair])
        self.step = (self.xs[1] - self.xs[0], self.ys[1] - self.ys[0])

    def start(self, xd, yd):
        """Bilinear (x, y) from the table, and where the table covers (off
        it the values are extrapolated from the nearest cell)."""
        fx = (xd - self.xs[0]) * (1.0 / self.step[0])
        fy = (yd - self.ys[0]) * (1.0 / self.step[1])
        nx, ny = len(self.xs) - 1, len(self.ys) - 1
        covered = (fx >= 0) & (fx <= nx) & (fy >= 0) & (fy <= ny)
        # Two ufuncs each: np.clip is several times slower.
        i = np.minimum(np.maximum(fx, 0), nx - 1).astype(np.intp)
        j = np.minimum(np.maximum(fy, 0), ny - 1).astype(np.intp)
        tx = fx - i
        ty = fy - j
        g = np.take(self.coefficients, j * nx + i, axis=1)
        x = g[0] + g[2] * tx + (g[4] + g[6] * tx) * ty
        y = g[1] + g[3] * tx + (g[5] + g[7] * tx) * ty
        return x, y, covered


def pixel_to_ray(intr: Intrinsics, col, row, use_table: Optional[bool] = None):
    """Pixels → unit ray directions in the camera frame, shape (..., 3)
    (``use_table``: see ``undistort``)."""
    xd = (np.asarray(col, dtype=float) - intr.cx) / intr.fx
    yd = (np.asarray(row, dtype=float) - intr.cy) / intr.fy
    x, y = undistort(intr, xd, yd, use_table=use_table)
    inv_norm = 1.0 / np.sqrt(x * x + y * y + 1.0)
    ray = np.empty(x.shape + (3,))
    np.multiply(x, inv_norm, out=ray[..., 0])
    np.multiply(y, inv_norm, out=ray[..., 1])
    ray[..., 2] = inv_norm
    return ray


def fold_radius(intr: Intrinsics) -> float:
    """Largest undistorted radius (normalised) up to which the radial model is
    monotonic.  Beyond it a polynomial lens model folds back and would put a
    direction far outside the field of view onto the image, so such
    directions have no pixel.  Infinite for a lens without radial terms."""
    return _fold_radius(float(intr.k1), float(intr.k2), float(intr.k3))


@lru_cache(maxsize=64)
def _fold_radius(k1: float, k2: float, k3: float) -> float:
    # By coefficients, not per Intrinsics: a folder of photos from one
    # camera makes as many equal Intrinsics as photos.
    if not (k1 or k2 or k3):
        return math.inf
    r = np.linspace(0.0, 4.0, 4001)[1:]
    r2 = r * r
    slope = 1.0 + r2 * (3.0 * k1 + r2 * (5.0 * k2 + r2 * 7.0 * k3))
    bad = np.nonzero(slope <= 0.0)[0]
    return float(r[bad[0] - 1]) if bad.size else math.inf


def ray_to_pixel(intr: Intrinsics, ray):
    """Camera-frame directions (..., 3) → (col, row, valid).

    ``valid`` is False for directions at or behind the image plane and beyond
    the lens model's fold radius; their pixel coordinates are NaN (never a
    mirrored or folded point).
    """
    ray = np.asarray(ray, dtype=float)
    return components_to_pixel(intr, ray[..., 0], ray[..., 1], ray[..., 2])


def undistorted_bounds(intr: Intrinsics, per_edge: int = 256) -> tuple:
    """(x_lo, x_hi, y_lo, y_hi): a box in undistorted normalised coordinates
    (x/z, y/z of a camera-frame ray) holding every ray that meets the image,
    0 ≤ col ≤ width and 0 ≤ row ≤ height.  The lens maps the rays within
    its fold radius one to one onto its pixels, so the rays that meet the
    image fill a region bounded by the image's border undistorted — and by
    the fold circle where the border lies beyond it (no inverse there).
    The border is sampled ``per_edge`` times an edge; the margin, a
    thousandth of the box, is far more than a smooth border's sag between
    samples."""
    t = np.linspace(0.0, 1.0, per_edge + 1)
    w, h = float(intr.width), float(intr.height)
    col = np.concatenate([t * w, np.full_like(t, w), t * w, np.zeros_like(t)])
    row = np.concatenate([np.zeros_like(t), t * h, np.full_like(t, h), t * h])
    x, y = undistort(intr, (col - intr.cx) / intr.fx, (row - intr.cy) / intr.fy,
                     use_table=False)
    inverse = np.isfinite(x) & np.isfinite(y)
    if inverse.any():
        x_lo, x_hi = x[inverse].min(), x[inverse].max()
        y_lo, y_hi = y[inverse].min(), y[inverse].max()
    else:
        x_lo = y_lo = math.inf
        x_hi = y_hi = -math.inf
    if not inverse.all():
        r = intr.fold_radius
        x_lo, x_hi, y_lo, y_hi = min(x_lo, -r), max(x_hi, r), min(y_lo, -r), max(y_hi, r)
    margin = 1e-3 * max(x_hi - x_lo, y_hi - y_lo)
    return x_lo - margin, x_hi + margin, y_lo - margin, y_hi + margin


def components_to_pixel(intr: Intrinsics, x_cam, y_cam, z_cam):
    """``ray_to_pixel`` of directions given as their three camera-frame
    components (arrays of one shape)."""
    z = z_cam
    valid = z > 1e-12
    safe_z = np.where(valid, z, 1.0)
    x = x_cam / safe_z
    y = y_cam / safe_z
    # ``distort`` in place, its operations in its order (the same bits):
    # a resampled photo puts every cell through here.
    xx = x * x
    r2 = y * y
    r2 += xx
    r_fold = intr.fold_radius
    if math.isfinite(r_fold):
        valid &= r2 < r_fold * r_fold
    radial = r2 * intr.k3
    radial += intr.k2
    radial *= r2
    radial += intr.k1
    radial *= r2
    radial += 1.0
    xd = x * radial
    term = x * (2.0 * intr.p1)
    term *= y
    xd += term
    term = xx * 2.0
    term += r2
    term *= intr.p2
    xd += term
    yd = y * radial
    term = y * y
    term *= 2.0
    term += r2
    term *= intr.p1
    yd += term
    term = x * (2.0 * intr.p2)
    term *= y
    yd += term
    xd *= intr.fx
    xd += intr.cx
    yd *= intr.fy
    yd += intr.cy
    col = np.where(valid, xd, np.nan)
    row = np.where(valid, yd, np.nan)
    return col, row, valid


def inside_image(intr: Intrinsics, col, row, tol_px: float = 1e-6):
    """True where a pixel coordinate lies on the image, edges included (with
    a rounding tolerance: a corner ray cast and projected back lands within
    1e-9 px of the corner, on either side)."""
    col = np.asarray(col, dtype=float)
    row = np.asarray(row, dtype=float)
    return ((col >= -tol_px) & (col <= intr.width + tol_px)
            & (row >= -tol_px) & (row <= intr.height + tol_px))
