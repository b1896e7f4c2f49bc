"""The flights and pixels behind the calibration-file fixtures in
tests/fixtures (written by tests/fixtures/make_calibration_fixtures.py,
checked by tests/test_calibration_fixtures.py)."""

import glob
import os

import numpy as np
from pluginpath import ROOT
from virtualdrone import Flight, make_flight

from directgeo.core import mapping
from directgeo.core.io import metadata

FIXTURES = {"rigorous_v1": "calibration_v1_rigorous.json",
            "rigorous_v2": "calibration_v2_rigorous.json",
            "paper_v1": "calibration_v1_paper.json"}
GOLDEN = "calibration_fixtures_mapped.json"
PAPER_PHOTOS = os.path.join(ROOT, "sample_data", "paper")


def rigorous_flights():
    """name → (virtual drone, reference photo indices): a nadir flight without
    flight biases (a version 1 file) and a leaning oblique one with a level
    tilt, gimbal follow and time offset (version 2)."""
    nadir = Flight(boresight_deg=(0.8, -0.5, 0.6), focal_error=0.05, angle_noise_deg=0.05,
                   gps_noise_m=0.02, seed=31)
    lean = Flight(boresight_deg=(0.3, -0.4, 0.2), focal_error=0.0, dewarp=True,
                  angle_noise_deg=0.05, gps_noise_m=0.02, body_lean_deg=10.0, speed_mps=7.0,
                  level_tilt_deg=(-0.8, 0.4), gimbal_follow=0.05, time_offset_s=0.08, seed=32)
    return {"rigorous_v1": (make_flight(nadir, height_agl=100.0, pitch=-90.0), (1, 8, 15, 22)),
            "rigorous_v2": (make_flight(lean, height_agl=100.0, pitch=-60.0),
                            (0, 3, 7, 10, 14, 20))}


def read_flight(drone, folder):
    os.makedirs(folder, exist_ok=True)
    from pathlib import Path
    return [metadata.read_photo(p) for p in drone.write_photos(Path(folder))]


def paper_photos():
    return [metadata.read_photo(p)
            for p in sorted(glob.glob(os.path.join(PAPER_PHOTOS, "*.JPG")))]


def pixels(width, height):
    """A 5 × 4 grid of pixels over the image, corners included."""
    col, row = np.meshgrid(np.linspace(0.0, width, 5), np.linspace(0.0, height, 4))
    return col.ravel(), row.ravel()


def mapped(doc, metas, epsg):
    """photo → [[col, row, x, y, z] …] of ``pixels`` on the metadata plane
    under the calibration ``doc`` (NaN as None: a pixel that misses)."""
    out = {}
    for meta in metas:
        mapper = mapping.mapper_for(meta, doc, mapping.GroundSpec(), epsg)
        width, height = mapper.image_size
        col, row = pixels(width, height)
        xyz, ok, _ = mapper.pixel_to_ground(col, row)
        out[meta.photo] = [[float(c), float(r)] + ([float(v) for v in p] if good else [None] * 3)
                           for c, r, p, good in zip(col, row, xyz, ok)]
    return out
