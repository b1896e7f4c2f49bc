"""Rebuild ``sample_data/paper``: the experiment of Richter & Chuklin (2024).

The paper's photos (Terrain Creator dataset, DJI Mavic 3E) are not shipped;
their metadata is.  This writes the three training photos and the test photo
as real JPEGs whose EXIF and DJI XMP carry exactly the values of the paper's
Tables 4, 5 and 8 (full-size 5280 × 3956 frames, flat grey with a light grid
so that they stay small), the reference polygons of Table 3 as GeoJSON, and
the pixels A and B of the worked example as CSV.

Run from the repository root: ``.venv/bin/python tools/make_sample_data.py``.
"""

import csv
import json
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests"))
from photofactory import PhotoSpec, write_photo  # noqa: E402

OUT = os.path.join(ROOT, "sample_data", "paper")

# Mavic 3E wide camera as the paper's Table 4 gives it.
CAMERA = dict(width=5280, height=3956, make="DJI", model="M3E", focal_mm=12.29, focal35_mm=24)

# (name, time, lat, lon, abs, rel, yaw, pitch, roll): Table 4 (sample 1), Table 5
# (samples 2, 3: lat/lon decimals and angles, here back in degrees) and Table 8
# with paper-notes (the test photo: its angles inverted through view 4).
PHOTOS = [
    ("DJI_20221115144137_0005_V", "2022:11:15 14:41:37", 29.888487527777777,
     98.54814977777778, 394.429, 45.015, -89.5, -90.0, 180.0),
    ("DJI_20221115144142_0008_V", "2022:11:15 14:41:42", 29.888483416666666,
     98.54785216666666, 394.434, 45.023, -89.6, -90.0, 180.0),
    ("DJI_20221115144145_0010_V", "2022:11:15 14:41:45", 29.888479916666665,
     98.54765394444445, 394.381, 44.981, 90.5, -89.9, 0.0),
    ("DJI_20221115144415_0107_V", "2022:11:15 14:44:15", 29.88916363888889,
     98.54746502777778, 394.384, 44.996, -89.9, 0.0, 91.5),
]
TRAINING = PHOTOS[:3]
TEST_PHOTO = PHOTOS[3][0]

# Table 3: corner latitudes and longitudes, j = 1..4 = TL, BL, BR, TR.
REFERENCE = {
    "DJI_20221115144137_0005_V": ([29.88868967, 29.88828351, 29.88828546, 29.88869161],
                                  [98.54838399, 98.54838175, 98.54791568, 98.54791791]),
    "DJI_20221115144142_0008_V": ([29.88868595, 29.88827971, 29.88828095, 29.88868719],
                                  [98.54808601, 98.54808459, 98.54761843, 98.54761985]),
    "DJI_20221115144145_0010_V": ([29.88868208, 29.88827587, 29.88827817, 29.88868367],
                                  [98.54788869, 98.54788645, 98.54742073, 98.54742296]),
}

# The worked example: the building side AB, pixels in the paper's (x, y) which
# reproduce its numbers when read as (column, row); see docs in core/paper.py.
PIXELS = [("A", 2142, 2216), ("B", 2222, 3113)]


def grid_image(width: int, height: int, spacing_px: int = 496) -> np.ndarray:
    """Grey level per 8 × 8 block: mid grey with lighter lines every
    ``spacing_px`` pixels, a scale to look at in the photo viewer."""
    bw, bh = -(-width // 8), -(-height // 8)
    grey = np.full((bh, bw), 118, dtype=np.int64)
    step = spacing_px // 8
    grey[::step, :] = 170
    grey[:, ::step] = 170
    return grey


def main():
    os.makedirs(OUT, exist_ok=True)
    grey = grid_image(CAMERA["width"], CAMERA["height"])
    for name, time, lat, lon, abs_alt, rel_alt, yaw, pitch, roll in PHOTOS:
        spec = PhotoSpec(time=time, lat=lat, lon=lon, abs_alt=abs_alt, rel_alt=rel_alt,
                         yaw=yaw, pitch=pitch, roll=roll, flight_yaw=yaw, flight_pitch=0.0,
                         flight_roll=0.0, grey=grey, **CAMERA)
        write_photo(os.path.join(OUT, name + ".JPG"), spec)
    features = []
    for name, (lats, lons) in REFERENCE.items():
        ring = [[lon, lat] for lat, lon in zip(lats, lons)]
        features.append({"type": "Feature", "properties": {"photo": name},
                         "geometry": {"type": "Polygon", "coordinates": [ring + ring[:1]]}})
    with open(os.path.join(OUT, "reference.geojson"), "w") as fh:
        json.dump({"type": "FeatureCollection", "name": "reference",
                   "crs": {"type": "name",
                           "properties": {"name": "urn:ogc:def:crs:OGC:1.3:CRS84"}},
                   "features": features}, fh, indent=1)
        fh.write("\n")
    with open(os.path.join(OUT, "pixels.csv"), "w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(["photo", "col", "row", "point"])
        for label, col, row in PIXELS:
            writer.writerow([TEST_PHOTO, col, row, label])
    print(OUT)


if __name__ == "__main__":
    main()
