"""core.footprints maps many photos at once: each photo's footprint, GSD and
largest error bar are those of its own path (``Mapper.footprint``,
``Mapper.gsd_m``, ``mapping.footprint_error_max_m``) to 1e-9 m — over
virtual flights with a strong lens, leaning aircraft, speed, RTK and GNSS,
nadir and oblique photos clipped at the horizon, calibrated and not — and
the paper method and a DEM are left to the per-photo path."""

import math
import os

import numpy as np
import pytest
import scenarios
from pluginpath import ROOT
from virtualdrone import Flight, hilly_dem, make_flight

from directgeo.core import footprints, mapping, paper
from directgeo.core.codes import Ground
from directgeo.core.io.metadata import read_photo
from directgeo.core.rigorous import uncertainty

LENS = (-0.12, 0.05, 0.001, -0.0007, -0.01)  # k1, k2, p1, p2, k3: a strong barrel
MAX_RANGE_M = 1000.0


@pytest.fixture(scope="module")
def flights(tmp_path_factory):
    root = tmp_path_factory.mktemp("batch")
    leaning = Flight(boresight_deg=(0.3, -0.4, 0.2), dewarp=True, true_lens=LENS, rtk=True,
                     angle_noise_deg=0.5, body_lean_deg=10.0, speed_mps=7.0, seed=5)
    oblique = Flight(rtk=False, gps_noise_m=1.0, angle_noise_deg=2.0, seed=6)
    drone_a = make_flight(leaning, height_agl=100.0, pitch=-80.0)
    drone_b = make_flight(oblique, height_agl=80.0, pitch=-30.0, prefix="OBL")
    metas = (scenarios.read_photos(drone_a, root / "a")
             + scenarios.read_photos(drone_b, root / "b"))
    *_, result = scenarios.nadir_rtk_footprints(root / "cal")
    doc = result.to_doc()
    assert doc.get("uncertainty")  # the calibration's covariance is propagated
    return metas, drone_a, doc


def same(a, b, atol):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert np.array_equal(np.isnan(a), np.isnan(b))
    np.testing.assert_allclose(a, b, rtol=0.0, atol=atol, equal_nan=True)


def test_many_photos_at_once_are_each_photo_s_own(flights):
    metas, drone, doc = flights
    settings = mapping.ErrorSettings(pixel_sigma_px=1.5)
    runs = [(None, mapping.GroundSpec(), None), (doc, mapping.GroundSpec(), None),
            (None, mapping.GroundSpec(Ground.Z, value=35.0), "flight")]
    checked = clipped = unbounded = 0
    for cal, ground, yaw in runs:
        # Interleaved cameras, repeated past one chunk of photos.
        order = [m for pair in zip(metas[:24], metas[24:]) for m in pair] * 6
        mappers = [mapping.mapper_for(m, cal, ground, drone.epsg, yaw_source=yaw)
                   for m in order]
        assert len(mappers) > footprints.CHUNK_PHOTOS
        assert len({m.model.intrinsics for m in mappers}) == 2
        results = footprints.footprints(mappers, cal, ground, settings, MAX_RANGE_M)
        for mapper, result in zip(mappers, results):
            vertices, is_clipped = mapper.footprint(MAX_RANGE_M)
            error = mapping.footprint_error_max_m(mapper, cal, ground, settings,
                                                  max_range_m=MAX_RANGE_M)
            assert result is not None
            same(result.vertices, vertices, 1e-9)
            assert result.clipped == is_clipped
            same(result.gsd_m, mapper.gsd_m(), 1e-12)
            same(result.error_max_m, error, 1e-9)
            checked += 1
            clipped += is_clipped
            unbounded += math.isnan(error)
    assert checked and clipped and unbounded < checked  # both kinds of outline were compared
    assert any(not math.isnan(r.error_max_m) and r.error_max_m > 0.1 for r in results)


def test_propagation_on_level_planes_is_propagate_s(flights):
    metas, drone, doc = flights
    rng = np.random.default_rng(3)
    ground = mapping.GroundSpec()
    mappers = [mapping.mapper_for(m, doc, ground, drone.epsg) for m in metas[:24]]
    intr = mappers[0].model.intrinsics
    # On the image, off it, and beyond the lens model's fold.
    col = np.concatenate([rng.uniform(0, intr.width, 40), [-3000.0, intr.width * 3]])
    row = np.concatenate([rng.uniform(0, intr.height, 40), [100.0, -intr.height * 2]])
    errors = [mapping.error_model(m, doc, ground) for m in mappers]
    cov = uncertainty.propagate_on_level_planes(
        [m.model for m in mappers], mappers[0].correction, [m.meta for m in mappers],
        np.stack([e.input_cov() for e in errors]), [m.surface.z_m for m in mappers], col, row,
        MAX_RANGE_M)
    for k, (mapper, e) in enumerate(zip(mappers, errors)):
        prop = uncertainty.propagate(mapper.model, mapper.correction, mapper.meta, e, col, row,
                                     mapper.surface, MAX_RANGE_M, keep_jacobian=False)
        same(cov[k], prop.cov, 1e-9)
    assert np.isfinite(cov[:, :40]).all() and np.isnan(cov[:, 40:]).all()


def test_paper_method_and_dem_take_the_per_photo_path(flights):
    metas, drone, _ = flights
    dem = hilly_dem(drone.shots[0].position[:2])
    on_dem = [mapping.mapper_for(m, None, mapping.GroundSpec(Ground.DEM, dem=dem), drone.epsg)
              for m in metas[:4]]
    folder = os.path.join(ROOT, "sample_data", "paper")
    sample = [read_photo(os.path.join(folder, name)) for name in sorted(os.listdir(folder))
              if name.endswith(".JPG")]
    doc = {"method": "paper", "view": mapping.view_to_doc(paper.PAPER_VIEW_4),
           "tx_rad": 0.4636476, "ty_rad": 0.6435011}
    on_paper = [mapping.mapper_for(m, doc, mapping.GroundSpec(), sample[0].utm_epsg)
                for m in sample]
    mixed = on_dem + on_paper + [mapping.mapper_for(metas[0], None, mapping.GroundSpec(),
                                                    drone.epsg)]
    results = footprints.footprints(mixed, None, mapping.GroundSpec(), mapping.ErrorSettings(),
                                    MAX_RANGE_M)
    assert [r is None for r in results] == [True] * (len(mixed) - 1) + [False]
