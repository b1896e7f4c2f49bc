"""The shortcuts of georeference (issue 20) against the exact mapping, on a
stepped DEM made here (terraces, a wall, a no-data hole) under an oblique
DJI photo with a strong lens: every cell's source pixel within 0.05 px of
the exact inverse mapping (DEM height, then the lens), the same valid
cells, the hidden-ground mask as the exact pixels give it, the fixed-point
sampling against float bilinear, the overviews against GDAL's AVERAGE."""

import numpy as np
import pytest
from photofactory import PhotoSpec, write_photo

from directgeo.core import georeference, mapping
from directgeo.core.geometry import terrain
from directgeo.core.io import metadata
from directgeo.core.rigorous import projection

DEWARP = (3657.02, 3650.62, -4.03, 23.1, -0.267098, 0.111977, 0.000924881, 0.0000882056,
          -0.0331614)
WIDTH, HEIGHT = 1368, 912  # the metadata's 5472 × 3648 frame, a quarter each way
FOLD_PX = 1.0 / 2 ** (georeference.FRACTION_BITS + 1)  # the sampling's rounding


def bilinear(image, col, row):
    """Float bilinear samples (bands, N) of ``image`` (bands, H, W) at pixel
    positions on it (origin at the image's corner; half a pixel at the
    border is the edge pixel's value): the reference for the fixed point."""
    bands, height, width = image.shape
    f = np.clip(np.asarray(col, dtype=float) - 0.5, 0.0, width - 1.0)
    g = np.clip(np.asarray(row, dtype=float) - 0.5, 0.0, height - 1.0)
    j0 = np.minimum(f.astype(int), max(width - 2, 0))
    i0 = np.minimum(g.astype(int), max(height - 2, 0))
    j1, i1 = np.minimum(j0 + 1, width - 1), np.minimum(i0 + 1, height - 1)
    tj, ti = f - j0, g - i0
    image = image.astype(float)
    top = image[:, i0, j0] * (1 - tj) + image[:, i0, j1] * tj
    bottom = image[:, i1, j0] * (1 - tj) + image[:, i1, j1] * tj
    return top * (1 - ti) + bottom * ti


def stepped_dem(centre_xy, z0):
    """1 m cells: terraces stepping 4 m every 15 m, a 12 m wall (hides what
    is behind it), steps of random height every cell in one band, a hole."""
    rows, cols = 420, 520
    r, c = np.indices((rows, cols))
    rng = np.random.default_rng(7)
    heights = z0 + 4.0 * (c // 15 % 4) + 0.5 * (r // 40)
    heights[150:170, 260:266] += 12.0                       # the wall
    band = (r >= 300) & (r < 340)
    heights[band] += rng.uniform(0.0, 3.0, (rows, cols))[band]
    heights[60:80, 100:130] = np.nan                        # no data
    return terrain.Dem(heights, centre_xy[0] - 260.0, centre_xy[1] + 210.0, 1.0, 1.0)


@pytest.fixture(scope="module")
def scene(tmp_path_factory):
    folder = tmp_path_factory.mktemp("exact")
    path = write_photo(folder / "DJI_0001.JPG", PhotoSpec(
        width=WIDTH, height=HEIGHT, exif_width=5472, exif_height=3648, dewarp=DEWARP,
        pitch=-55.0, yaw=30.0, roll=0.0))
    meta = metadata.read_photo(path)
    model = projection.photo_model(meta)
    # The ground 100 m below the camera, the DEM centred 60 m ahead of it.
    ahead = model.position[:2] + 60.0 * np.array([np.sin(np.radians(30.0)),
                                                  np.cos(np.radians(30.0))])
    dem = stepped_dem(ahead, model.position[2] - 100.0)
    mapper = mapping.RigorousMapper(meta, dem, projection.Correction(), model.epsg)
    vertices, _ = mapper.footprint(1000.0)
    outline, _ = mapper.footprint(1000.0, per_edge=32)
    grid = georeference.grid_for(vertices[:, :2], 0.1,
                                 georeference.seen_extent(outline[:, :2], dem))
    return mapper, dem, grid


class WithoutPinhole:
    """A rigorous mapper seen through the ``Mapper`` protocol alone (no
    ``model``): georeference maps it as it maps the paper's model, by the
    checked interpolation of ``project``."""

    def __init__(self, mapper):
        self._mapper = mapper
        self.surface = mapper.surface
        self.terrain_hides = mapper.terrain_hides
        self.position = mapper.position
        self.image_size = mapper.image_size

    def project(self, points):
        return self._mapper.project(points)

    def pixel_to_ground(self, col, row, max_range_m):
        return self._mapper.pixel_to_ground(col, row, max_range_m)


# Through the pinhole each cell is mapped exactly (to single precision:
# 1/1000 px); through
# ``project`` alone, within the tolerance of the checked interpolation.
PATHS = {"pinhole": 0.005, "checked": georeference.SOURCE_TOLERANCE_PX - FOLD_PX}


def test_the_grid_trimmed_to_the_seen_ground_keeps_every_valid_cell(scene):
    mapper, dem, grid = scene
    vertices, _ = mapper.footprint(1000.0)
    full = georeference.grid_for(vertices[:, :2], 0.1)
    assert full.cols * full.rows > 1.2 * grid.cols * grid.rows  # it trims
    _, _, valid, _ = exact(mapper, dem, full, 0, full.rows)
    rows, cols = np.nonzero(valid)
    x = full.x0 + (cols + 0.5) * full.gsd_m
    y = full.y0 - (rows + 0.5) * full.gsd_m
    assert valid.sum() > 300_000
    assert x.min() > grid.x0 and x.max() < grid.x0 + grid.cols * grid.gsd_m
    assert y.max() < grid.y0 and y.min() > grid.y0 - grid.rows * grid.gsd_m


def exact(mapper, dem, grid, r0, r1):
    """Every cell of rows [r0, r1) mapped the slow way: (col, row, valid, range)."""
    r, c = np.meshgrid(np.arange(r0, r1), np.arange(grid.cols), indexing="ij")
    x = grid.x0 + (c + 0.5) * grid.gsd_m
    y = grid.y0 - (r + 0.5) * grid.gsd_m
    points = np.stack([x, y, dem.height(x, y)], axis=-1).reshape(-1, 3)
    col, row, in_front = mapper.project(points)
    width, height = mapper.image_size
    with np.errstate(invalid="ignore"):
        valid = (in_front & np.isfinite(points[:, 2]) & (col >= 0) & (col <= width)
                 & (row >= 0) & (row <= height))
    range_m = np.linalg.norm(points - mapper.position, axis=1)
    return [a.reshape(r.shape) for a in (col, row, valid, range_m)]


@pytest.mark.parametrize("path", sorted(PATHS))
def test_each_cell_samples_within_a_twentieth_of_a_pixel_of_the_exact_mapping(scene, path):
    exact_mapper, dem, grid = scene
    mapper = exact_mapper if path == "pinhole" else WithoutPinhole(exact_mapper)
    assert grid.cols * grid.rows > 1_000_000  # blocks of every kind, many DEM steps
    worst, cells, interpolated = 0.0, 0, 0
    for r0 in range(0, grid.rows, georeference.NODE_STEP_CELLS * 16):
        r1 = min(r0 + georeference.NODE_STEP_CELLS * 16, grid.rows)
        col, row, valid = georeference.source_pixels(mapper, dem, grid, r0, r1)
        e_col, e_row, e_valid, _ = exact(exact_mapper, dem, grid, r0, r1)
        np.testing.assert_array_equal(valid, e_valid)
        err = np.hypot(col - e_col, row - e_row)[valid]
        if err.size:
            worst = max(worst, float(err.max()))
            interpolated += int((err > 0).sum())
        cells += int(valid.sum())
    assert cells > 300_000
    if path == "checked":
        assert interpolated > 0.5 * cells  # interpolated, not only mapped cell by cell
    assert worst <= PATHS[path]


@pytest.mark.parametrize("path", sorted(PATHS))
def test_hidden_ground_is_masked_as_the_exact_pixels_say(scene, path):
    exact_mapper, dem, grid = scene
    mapper = exact_mapper if path == "pinhole" else WithoutPinhole(exact_mapper)
    depth = georeference.DepthMap(mapper, 1000.0)
    hidden_cells, differ = 0, 0
    for r0 in range(0, grid.rows, 256):
        r1 = min(r0 + 256, grid.rows)
        _, _, valid = georeference.source_pixels(mapper, dem, grid, r0, r1, depth=depth)
        e_col, e_row, e_valid, e_range = exact(exact_mapper, dem, grid, r0, r1)
        hides = depth.hides(np.where(e_valid, e_col, np.nan), np.where(e_valid, e_row, np.nan),
                            e_range)
        expect = e_valid & ~hides
        hidden_cells += int((e_valid & hides).sum())
        wrong = valid != expect
        differ += int(wrong.sum())
        # A cell may differ only where the exact decision flips within the
        # tolerances: its pixel next to a line of depth-map nodes, or its
        # range at the threshold (to a centimetre: interpolated ranges).
        tol = georeference.SOURCE_TOLERANCE_PX
        if wrong.any():
            moved = np.zeros(int(wrong.sum()), dtype=bool)
            for dc in (-tol, 0.0, tol):
                for dr in (-tol, 0.0, tol):
                    for dm in (-0.01, 0.0, 0.01):
                        moved |= depth.hides(e_col[wrong] + dc, e_row[wrong] + dr,
                                             e_range[wrong] + dm) != hides[wrong]
            assert moved.all()
    assert hidden_cells > 10_000  # the wall and the terraces hide ground
    assert differ <= 1e-3 * hidden_cells


def test_fixed_point_sampling_matches_float_bilinear():
    # A smooth image (at most ``slope`` grey levels per pixel): rounding the
    # position to 1/64 px moves a value by at most slope / 128.
    r, c = np.indices((40, 50))
    image = np.stack([120 + 100 * np.sin(c / 7.0) * np.cos(r / 5.0), 2.5 * c + 3.0 * r,
                      255 - 4.0 * r]).round().astype(np.uint8)
    slope = max(np.abs(np.diff(image.astype(float), axis=a)).max() for a in (1, 2))
    pixels, = georeference.packed(image)
    rng = np.random.default_rng(1)
    col = np.concatenate([rng.uniform(0.0, 50.0, 20000), [0.0, 50.0, 0.5, 49.5, 0.25]])
    row = np.concatenate([rng.uniform(0.0, 40.0, 20000), [0.0, 40.0, 0.5, 39.5, 39.9]])
    got = georeference.sample(pixels, col, row).astype(float)
    want = bilinear(image, col, row)
    assert np.abs(got - want).max() <= 0.5 + slope / 2 ** (georeference.FRACTION_BITS + 1)
    assert np.abs(got - want).mean() < 0.3  # rounded, not truncated


def test_four_bands_sample_in_two_groups():
    rng = np.random.default_rng(2)
    image = rng.integers(0, 256, (4, 9, 11)).astype(np.uint8)
    groups = georeference.packed(image)
    assert [group.count for group in groups] == [3, 1]
    col, row = rng.uniform(0, 11, 200), rng.uniform(0, 9, 200)
    got = np.concatenate([georeference.sample(group, col, row) for group in groups])
    want = bilinear(image, col, row)
    # Random grey levels: up to 255 per pixel, 2 per 1/128 px of rounding.
    assert np.abs(got - want).max() <= 0.5 + 255 / 2 ** (georeference.FRACTION_BITS + 1)


def test_overviews_average_like_gdal():
    from osgeo import gdal
    rng = np.random.default_rng(3)
    cells = rng.integers(0, 256, (4, 36, 50)).astype(np.uint8)
    memory = gdal.GetDriverByName("MEM").Create("", 50, 36, 4, gdal.GDT_Byte)
    for b in range(4):
        memory.GetRasterBand(b + 1).WriteArray(cells[b])
    memory.BuildOverviews("AVERAGE", [2])
    gdal_level = np.stack([memory.GetRasterBand(b + 1).GetOverview(0).ReadAsArray()
                           for b in range(4)])
    memory = None
    ours = georeference.halved(cells)
    assert ours.shape == gdal_level.shape == (4, 18, 25)
    assert np.abs(ours.astype(int) - gdal_level).max() <= 1
    # An odd edge: its cells averaged over the ones there are.
    odd = georeference.halved(cells[:, :35, :49])
    assert odd.shape == (4, 18, 25)
    assert np.array_equal(odd[:, :17, :24], ours[:, :17, :24])
    edge = cells[:, 34, 48].astype(int)
    assert np.array_equal(odd[:, 17, 24], edge)
    assert np.abs(odd[:, 17, :24].astype(int)
                  - cells[:, 34, 0:48].reshape(4, 24, 2).mean(axis=2)).max() <= 0.5


def test_defined_in_tells_boxes_with_and_without_heights():
    rng = np.random.default_rng(4)
    heights = rng.uniform(0, 10, (30, 40))
    heights[10:14, 20:25] = np.nan
    dem = terrain.Dem(heights, 100.0, 500.0, 2.0, 2.0)
    x_lo = rng.uniform(95.0, 185.0, 400)
    y_lo = rng.uniform(435.0, 505.0, 400)
    x_hi = x_lo + rng.uniform(0.0, 8.0, 400)
    y_hi = y_lo + rng.uniform(0.0, 8.0, 400)
    everywhere, somewhere = dem.defined_in(x_lo, y_lo, x_hi, y_hi)
    for k in range(400):
        xs, ys = np.meshgrid(np.linspace(x_lo[k], x_hi[k], 41), np.linspace(y_lo[k], y_hi[k], 41))
        defined = np.isfinite(dem.height(xs, ys))
        if everywhere[k]:
            assert defined.all()
        if not somewhere[k]:
            assert not defined.any()
    assert everywhere.any() and (~somewhere).any() and (somewhere & ~everywhere).any()


def test_ground_seen_outside_the_footprint_s_outline_is_kept(scene):
    # The footprint is a polygon through points of the photo's outline on
    # the DEM: where the outline's rays meet a wall or a terrace edge, the
    # ground seen between two of its points can lie outside the polygon.
    # Through the pinhole the cells are bounded by the nodes' rays instead,
    # and none of them is lost.
    mapper, dem, grid = scene
    vertices, _ = mapper.footprint(1000.0)
    outside = kept = 0
    for r0 in range(0, grid.rows, 512):
        r1 = min(r0 + 512, grid.rows)
        _, _, valid = georeference.source_pixels(mapper, dem, grid, r0, r1, vertices[:, :2])
        _, _, e_valid, _ = exact(mapper, dem, grid, r0, r1)
        np.testing.assert_array_equal(valid, e_valid)
        rows, cols = np.nonzero(e_valid)
        x = grid.x0 + (cols + 0.5) * grid.gsd_m
        y = grid.y0 - (rows + r0 + 0.5) * grid.gsd_m
        outside += int((~georeference._in_polygon(x, y, vertices[:, :2])).sum())
        kept += int(e_valid.sum())
    assert kept > 300_000
    assert outside > 1000  # the polygon alone would have lost these
