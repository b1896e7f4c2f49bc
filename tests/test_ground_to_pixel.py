"""Ground to pixel, coverage and georeferenced photos (issue 6), on a virtual
drone's real JPEGs and DEM GeoTIFFs."""

import math

import numpy as np
import pytest
from conftest import qgis_process_json
from osgeo import gdal
from photofactory import PhotoSpec, write_photo
from qgis.core import QgsVectorLayer
from virtualdrone import Flight, make_flight, write_dem, write_geojson

from directgeo.core.geometry import terrain
from directgeo.core.io import metadata
from directgeo.core.rigorous import projection

DEWARP_LENS = (-0.18, 0.06, 0.0006, -0.0004, -0.01)  # k1, k2, p1, p2, k3


@pytest.fixture(scope="module")
def hills(tmp_path_factory):
    """An oblique flight with a lens over hills: photos, DEM GeoTIFF, drone."""
    folder = tmp_path_factory.mktemp("hills")
    flight = Flight(true_lens=DEWARP_LENS, dewarp=True, true_pp=(12.0, -8.0),
                    focal_error=0.0, seed=31)
    drone = make_flight(flight, height_agl=100.0, pitch=-50.0, lines=2, per_line=4,
                        spacing_m=80.0, hilly=True)
    photos = folder / "photos"
    photos.mkdir()
    drone.write_photos(photos)
    dem = write_dem(folder / "dem.tif", drone.ground, drone.epsg)
    return drone, photos, dem, folder


def pixel_grid(flight, n=12):
    col, row = np.meshgrid(np.linspace(1, flight.width - 1, n),
                           np.linspace(1, flight.height - 1, n))
    return col.ravel(), row.ravel()


@pytest.mark.qgis_process
@pytest.mark.parametrize("known", [0, 1])
def test_pixel_ground_pixel_round_trip_through_qgis_process(hills, tmp_path, known):
    drone, photos, dem, _ = hills
    col, row = pixel_grid(drone.flight)
    csv = tmp_path / "px.csv"
    lines = ["photo,col,row"]
    for shot in drone.shots[:3]:
        lines += ["%s,%.6f,%.6f" % (shot.name, c, r) for c, r in zip(col, row)]
    csv.write_text("\n".join(lines) + "\n")
    ground = str(tmp_path / "ground.gpkg")
    qgis_process_json("run", "directgeo:pixelstoground", "--", "PHOTOS=%s" % photos,
                      "PIXELS=%s" % csv, "KNOWN=%d" % known, "DEM=%s" % dem,
                      "OUTPUT=%s" % ground)
    back = str(tmp_path / "back.gpkg")
    # Heights come from the z field; the DEM (when the points lie on it) also
    # checks that nothing hides them.
    dem_arg = ["DEM=%s" % dem] if known == 1 else []
    qgis_process_json("run", "directgeo:groundtopixel", "--", "INPUT=%s" % ground,
                      "PHOTOS=%s" % photos, "PHOTO_FIELD=photo", "OUTPUT=%s" % back,
                      *dem_arg)
    rows = [f for f in QgsVectorLayer(back, "b", "ogr").getFeatures()]
    hit = [f for f in rows if f["flags"] is None or str(f["flags"]) == "NULL"]
    assert len(hit) > 0.9 * len(rows)
    # "col"/"row" of the input are replaced by groundtopixel's; the original
    # pixels are recovered from the photo name and order.
    err = []
    truth = {}
    for line in lines[1:]:
        name, c, r = line.split(",")
        truth.setdefault(name + ".JPG", []).append((float(c), float(r)))
    seen = {}
    for f in sorted(rows, key=lambda f: f.id()):
        k = seen.get(f["photo"], 0)
        seen[f["photo"]] = k + 1
        if f["visible"]:
            c, r = truth[f["photo"]][k]
            err.append(math.hypot(f["col"] - c, f["row"] - r))
    err = np.array(err)
    assert len(err) > 0.9 * len(rows)
    assert np.median(err) < 0.05
    assert err.max() < 0.5


def wall_scene(tmp_path):
    """One photo 100 m above a flat DEM (z 50 m) looking 30° down, with a
    60 m wall across its view 200–215 m ahead: the drone, its shot, the
    horizontal look direction, the DEM GeoTIFF, the photo folder and the
    DEM itself (terrain.Dem).  The grazing ray over the wall's top
    meets the ground 537.5 m ahead: what lies between is hidden."""
    flight = Flight(seed=32, ground_z=50.0)
    drone = make_flight(flight, height_agl=100.0, pitch=-30.0, lines=1, per_line=1)
    shot = drone.shots[0]
    model = drone.true_model(shot)
    look = model.R_enu_from_cam[:, 2]
    horizontal = look[:2] / np.linalg.norm(look[:2])
    n, cell = 400, 2.0
    x0, y0 = shot.position[0] - 400.0, shot.position[1] + 400.0
    xs = x0 + (np.arange(n) + 0.5) * cell
    ys = y0 - (np.arange(n) + 0.5) * cell
    gx, gy = np.meshgrid(xs, ys)
    along = (gx - shot.position[0]) * horizontal[0] + (gy - shot.position[1]) * horizontal[1]
    z = np.where((along > 200.0) & (along < 215.0), 50.0 + 60.0, 50.0)
    wall = terrain.Dem(z, x0, y0, cell, cell)
    folder = tmp_path / "photos"
    folder.mkdir()
    drone.write_photos(folder)
    return drone, shot, horizontal, write_dem(tmp_path / "wall.tif", wall, drone.epsg), folder, \
        wall


def test_a_point_behind_a_hill_is_not_visible(run_alg, tmp_path):
    drone, shot, horizontal, dem, folder, wall = wall_scene(tmp_path)
    target = shot.position[:2] + 300.0 * horizontal
    points = write_geojson(tmp_path / "pts.geojson", [
        ({"type": "Point", "coordinates": [float(target[0]), float(target[1])]},
         {"name": "behind"}),
        ({"type": "Point", "coordinates": [float(shot.position[0] + 150 * horizontal[0]),
                                           float(shot.position[1] + 150 * horizontal[1])]},
         {"name": "before"})], drone.epsg)
    out = run_alg("groundtopixel", {"INPUT": points, "PHOTOS": str(folder), "DEM": dem,
                                    "PHOTO_FIELD": None, "OUTPUT": "memory:"})["OUTPUT"]
    got = {f["name"]: f for f in out.getFeatures()}
    assert got["before"]["visible"] and got["before"]["photo"] == shot.name + ".JPG"
    behind = got["behind"]
    assert not behind["visible"]
    assert behind["photo"] is None or (hasattr(behind["photo"], "isNull")
                                       and behind["photo"].isNull())
    # Without the wall the same point is seen.
    flat = write_dem(tmp_path / "flat.tif", terrain.Dem(np.full_like(wall.heights, 50.0), wall.x0,
                                                        wall.y0, wall.dx, wall.dy), drone.epsg)
    out = run_alg("groundtopixel", {"INPUT": points, "PHOTOS": str(folder), "DEM": flat,
                                    "OUTPUT": "memory:"})["OUTPUT"]
    assert {f["name"]: f["visible"] for f in out.getFeatures()}["behind"]


def test_coverage_of_a_point_lists_the_photos_that_see_it(run_alg, hills, tmp_path):
    drone, photos, dem, _ = hills
    metas = [metadata.read_photo(str(photos / (s.name + ".JPG"))) for s in drone.shots]
    target = drone.true_ground_points(drone.shots[2], [2000.0], [1500.0])[0][0]
    seeing = []
    dem_model = drone.ground
    for m in metas:
        model = projection.photo_model(m, epsg=drone.epsg)
        col, row, front, inside, _ = projection.ground_to_pixel(model, target[None])
        if inside[0] and terrain.line_of_sight(dem_model, model.position, target[None])[0]:
            seeing.append(m.photo)
    assert 1 < len(seeing) < len(metas)
    pts = write_geojson(tmp_path / "p.geojson", [
        ({"type": "Point", "coordinates": [float(target[0]), float(target[1])]}, {"id": 1})],
        drone.epsg)
    out = run_alg("coverage", {"INPUT": pts, "PHOTOS": str(photos), "DEM": dem,
                               "OUTPUT": "memory:"})["OUTPUT"]
    feature = next(out.getFeatures())
    assert feature["photo_count"] == len(seeing)
    assert feature["photos"].split(",") == sorted(seeing)


def test_coverage_of_polygons_contains_or_overlaps(run_alg, hills, tmp_path):
    drone, photos, dem, _ = hills
    centre = drone.true_ground_points(drone.shots[1], [2000.0], [1500.0])[0][0]
    small = [[centre[0] + dx, centre[1] + dy] for dx, dy in ((-3, -3), (3, -3), (3, 3),
                                                              (-3, 3), (-3, -3))]
    huge = [[centre[0] + dx, centre[1] + dy] for dx, dy in ((-900, -900), (900, -900),
                                                             (900, 900), (-900, 900),
                                                             (-900, -900))]
    polys = write_geojson(tmp_path / "poly.geojson", [
        ({"type": "Polygon", "coordinates": [small]}, {"name": "small"}),
        ({"type": "Polygon", "coordinates": [huge]}, {"name": "huge"})], drone.epsg)
    contain = {f["name"]: f["photo_count"] for f in run_alg("coverage", {
        "INPUT": polys, "PHOTOS": str(photos), "DEM": dem, "MODE": 0,
        "OUTPUT": "memory:"})["OUTPUT"].getFeatures()}
    overlap = {f["name"]: f["photo_count"] for f in run_alg("coverage", {
        "INPUT": polys, "PHOTOS": str(photos), "DEM": dem, "MODE": 1,
        "OUTPUT": "memory:"})["OUTPUT"].getFeatures()}
    assert contain["small"] >= 1 and contain["huge"] == 0
    assert overlap["huge"] == len(drone.shots) and overlap["small"] >= contain["small"]


def test_georeferenced_photo_matches_its_footprint_and_pixels(run_alg, tmp_path):
    # A nadir photo with a pattern: each 8 × 8 block a grey level.
    rng = np.random.default_rng(3)
    grey = rng.integers(20, 235, (60, 80))
    folder = tmp_path / "photos"
    folder.mkdir()
    path = write_photo(folder / "ortho.JPG", PhotoSpec(
        width=640, height=480, exif_width=640, exif_height=480, grey=grey, pitch=-90.0,
        yaw=30.0, roll=0.0, calibrated_focal_px=500.0, calibrated_center=(320.0, 240.0),
        rel_alt=80.0, abs_alt=130.0))
    out = run_alg("georeference", {"PHOTOS": str(folder), "GSD": 0.25,
                                   "OUTPUT": str(tmp_path / "tif")})
    assert out["COUNT"] == 1
    tif = gdal.Open(str(tmp_path / "tif" / "ortho.tif"))
    assert tif.RasterCount == 2  # grey + alpha
    assert tif.GetRasterBand(1).GetOverviewCount() >= 1
    assert "EPSG\",\"32651" in tif.GetProjection().replace(" ", "")
    structure = tif.GetMetadata("IMAGE_STRUCTURE")
    assert structure.get("COMPRESSION") == "DEFLATE"
    x0, dx, _, y0, _, dy = tif.GetGeoTransform()
    assert dx == 0.25 and dy == -0.25
    alpha = tif.GetRasterBand(2).ReadAsArray()
    value = tif.GetRasterBand(1).ReadAsArray()
    # The valid cells against the footprint polygon, within two cells.
    meta = metadata.read_photo(path)
    model = projection.photo_model(meta)
    verts, _ = projection.footprint(model, terrain.Plane(meta.ground_z), per_edge=16)
    rows, cols = np.nonzero(alpha)
    valid_x = x0 + (cols + 0.5) * dx
    valid_y = y0 + (rows + 0.5) * dy
    assert valid_x.min() == pytest.approx(verts[:, 0].min(), abs=2 * dx)
    assert valid_x.max() == pytest.approx(verts[:, 0].max(), abs=2 * dx)
    assert valid_y.min() == pytest.approx(verts[:, 1].min(), abs=2 * dx)
    assert valid_y.max() == pytest.approx(verts[:, 1].max(), abs=2 * dx)
    from qgis.core import QgsGeometry, QgsPointXY
    poly = QgsGeometry.fromPolygonXY([[QgsPointXY(x, y) for x, y in verts[:, :2]]])
    assert alpha.sum() / 255 * dx * dx == pytest.approx(poly.area(), rel=0.02)
    # Cells sample the photo where the model says: compare at block centres.
    image = gdal.Open(path).ReadAsArray().astype(float)
    picks = rng.choice(len(rows), 300, replace=False)
    pts = np.column_stack([valid_x[picks], valid_y[picks], np.full(300, meta.ground_z)])
    col, row, _, inside, _ = projection.ground_to_pixel(model, pts)
    centre = (np.abs((col % 8) - 4) < 2) & (np.abs((row % 8) - 4) < 2) & inside
    expect = image[(row[centre] - 0.5).astype(int), (col[centre] - 0.5).astype(int)]
    got = value[rows[picks][centre], cols[picks][centre]]
    assert np.abs(got - expect).max() <= 2


@pytest.mark.parametrize("mask", [True, False])
def test_georeferenced_photo_leaves_out_ground_hidden_behind_the_dem(run_alg, tmp_path, mask):
    drone, shot, horizontal, dem, folder, ground = wall_scene(tmp_path)
    out = run_alg("georeference", {"PHOTOS": str(folder), "DEM": dem, "GSD": 2.0,
                                   "MASK_HIDDEN": mask, "OUTPUT": str(tmp_path / "tif")})
    assert out["COUNT"] == 1
    tif = gdal.Open(str(tmp_path / "tif" / (shot.name + ".tif")))
    alpha = tif.GetRasterBand(tif.RasterCount).ReadAsArray() > 0
    x0, dx, _, y0, _, dy = tif.GetGeoTransform()
    x, y = np.meshgrid(x0 + (np.arange(tif.RasterXSize) + 0.5) * dx,
                       y0 + (np.arange(tif.RasterYSize) + 0.5) * dy)
    rel = np.stack([x - shot.position[0], y - shot.position[1]])
    along = rel[0] * horizontal[0] + rel[1] * horizontal[1]
    across = np.abs(rel[0] * horizontal[1] - rel[1] * horizontal[0])
    near = across < 20.0
    before = near & (along > 120.0) & (along < 195.0)
    on_top = near & (along > 203.0) & (along < 212.0)
    shadow = near & (along > 225.0) & (along < 380.0)  # hidden: to 537.5 m, the DEM ends ~400
    assert before.sum() > 50 and on_top.sum() > 20 and shadow.sum() > 200
    assert alpha[before].all() and alpha[on_top].all()
    if mask:
        assert not alpha[shadow].any()
    else:
        assert alpha[shadow].all()
    # The rays of the cells kept meet the ground where the cells are: each
    # cell, cast back from its pixel, lands on itself (within a DEM cell).
    # Cells at the wall's far edge are left out: a ray grazing the edge
    # dips under it for less than the marching's half-cell step.
    model = projection.photo_model(metadata.read_photo(str(folder / (shot.name + ".JPG"))),
                                   epsg=drone.epsg)
    kept = alpha & (before | on_top | shadow)
    pts = np.column_stack([x[kept], y[kept], ground.height(x[kept], y[kept])])
    col, row, _, inside, _ = projection.ground_to_pixel(model, pts)
    back, ok, _ = projection.pixel_to_ground(model, col[inside], row[inside], ground)
    miss = np.hypot(*(back[:, :2] - pts[inside, :2]).T)
    if mask:
        assert ok.all() and np.max(miss) < 4.0
    else:
        assert np.max(miss) > 100.0  # the shadow's cells show the wall


def test_a_survey_across_the_antimeridian(run_alg, tmp_path):
    # Photos either side of 180° (Fiji, Taveuni): one UTM zone for the run
    # (that of the first photo), compact footprints, longitudes wrapped.
    folder = tmp_path / "photos"
    folder.mkdir()
    for i, lon in enumerate((179.9999, -179.9993)):
        write_photo(folder / ("DJI_%04d.JPG" % i), PhotoSpec(
            lat=-16.8, lon=lon, pitch=-90.0, yaw=0.0, abs_alt=150.0, rel_alt=100.0,
            width=4000, height=3000, calibrated_focal_px=3000.0,
            calibrated_center=(2000.0, 1500.0)))
    out = run_alg("footprints", {"PHOTOS": str(folder), "OUTPUT": "memory:"})["OUTPUT"]
    assert out.crs().authid() == "EPSG:32760"
    for f in out.getFeatures():
        box = f.geometry().boundingBox()  # turned by the convergence, 0.9° here
        assert 133.0 < box.width() < 136.0 and 99.0 < box.height() < 103.0
        assert f["area_m2"] == pytest.approx(4000 / 3000 * 100 * 100, rel=0.01)
    csv = tmp_path / "px.csv"
    csv.write_text("photo,col,row\nDJI_0001,2000,1500\nDJI_0000,4000,1500\n")
    pts = run_alg("pixelstoground", {"PHOTOS": str(folder), "PIXELS": str(csv),
                                     "OUTPUT": "memory:"})["OUTPUT"]
    got = sorted(pts.getFeatures(), key=lambda f: f["photo"])
    # The right edge of the photo 11 m west of 180° lies 56 m east of it.
    assert got[0]["lon"] == pytest.approx(179.9999 + 66.7 / 106.5e3 - 360.0, abs=2e-5)
    assert got[1]["lon"] == pytest.approx(-179.9993, abs=1e-6)
    assert all(-180.0 <= f["lon"] <= 180.0 for f in got)
