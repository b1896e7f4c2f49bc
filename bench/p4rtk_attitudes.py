"""How the real Phantom 4 RTK frames' metadata poses differ from their SfM
reconstruction (../shared/data/p4rtk-oblique): per frame, the rotation from
the metadata's camera to the SfM camera (rotation vector, degrees) in the
camera frame and in the grid frame, and the SfM centre minus the GPS centre.

What it shows is what bounds a calibration there: a part common to all
frames (learnable: in the grid frame about east, and the position shift) and
a part that changes frame to frame (not learnable from other frames).

Run: ``.venv/bin/python bench/p4rtk_attitudes.py``.
"""

import glob
import os
import sys

import numpy as np

import benchpath
from directgeo.core import metadata, projection  # noqa: E402  (after benchpath)
from sfm_truth import UTM_EPSG, SfmTruth  # noqa: E402


def rotation_vector_deg(r):
    """The rotation vector (degrees) of a rotation matrix (angle < 180°)."""
    angle = np.arccos(np.clip((np.trace(r) - 1.0) / 2.0, -1.0, 1.0))
    axis = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    scale = angle / (2.0 * np.sin(angle)) if angle > 1e-12 else 0.5
    return np.degrees(scale * axis)


def main():
    folder = os.path.join(benchpath.SHARED_DATA, "p4rtk-oblique")
    if not os.path.isdir(folder):
        print("%s not present: nothing to compare" % folder)
        return 0
    truth = SfmTruth(folder)
    in_grid, shifts = [], []
    print("frame              yaw     cam-frame x y z (°)     grid-frame E N U (°)"
          "    SfM − GPS centre E N U (m)")
    for path in sorted(glob.glob(os.path.join(folder, "*.JPG"))):
        meta = metadata.read_photo(path)
        model = projection.photo_model(meta, projection.Correction(), epsg=UTM_EPSG)
        r_sfm = truth.grid_from_cam(meta.photo[:-4])
        r_meta = model.R_enu_from_cam
        cam = rotation_vector_deg(r_meta.T @ r_sfm)
        grid = rotation_vector_deg(r_sfm @ r_meta.T)
        shift = truth.centre_utm(meta.photo[:-4]) - model.position
        in_grid.append(grid)
        shifts.append(shift)
        print("%-17s %6.1f   %6.2f %6.2f %6.2f    %6.2f %6.2f %6.2f    %6.2f %6.2f %6.2f"
              % (meta.photo, meta.yaw, *cam, *grid, *shift))
    in_grid, shifts = np.array(in_grid), np.array(shifts)
    print("grid-frame mean %s°, scatter (std) %s°"
          % (np.round(in_grid.mean(axis=0), 2), np.round(in_grid.std(axis=0, ddof=1), 2)))
    print("centre shift mean %s m, scatter (std) %s m"
          % (np.round(shifts.mean(axis=0), 2), np.round(shifts.std(axis=0, ddof=1), 2)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
