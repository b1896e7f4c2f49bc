"""How the real Phantom 4 RTK frames' metadata poses differ from their SfM
reconstruction (../shared/data/p4rtk-oblique): per frame, the rotation from
the metadata's camera to the SfM camera (rotation vector, degrees) in the
camera frame and in the grid frame, and the SfM centre minus the GPS centre.

What it shows is what bounds a calibration there: a part common to all
frames (learnable: in the grid frame about east, and the position shift), a
part that follows the flight (the aircraft's lean, the velocity) and a part
that changes frame to frame at random (not learnable from other frames).  Then
the bound on any calibration that carries what it learns from three frames
to the fourth: each frame corrected by the *true* mean grid-frame rotation
and centre shift of the other three, its pixels' ground errors against the
truth (the same pixel grid and DSM as bench/accuracy.py).  And the same
with the rotation modelled as the calibration's grid-frame biases do — a
constant plus a fraction of the aircraft body's lean (gimbal follow),
fitted to the other three frames' true rotations — which shows how much of
the frame-to-frame part the body lean explains.

Run: ``.venv/bin/python bench/p4rtk_attitudes.py``.
"""

import dataclasses
import glob
import os
import sys

import benchpath
import numpy as np
from sfm_truth import UTM_EPSG, SfmTruth  # noqa: E402

from directgeo.core.geometry import rotation
from directgeo.core.io import metadata
from directgeo.core.rigorous import projection  # noqa: E402  (after benchpath)


def main():
    folder = os.path.join(benchpath.SHARED_DATA, "p4rtk-oblique")
    if not os.path.isdir(folder):
        print("%s not present: nothing to compare" % folder)
        return 0
    truth = SfmTruth(folder)
    metas = [metadata.read_photo(p) for p in sorted(glob.glob(os.path.join(folder, "*.JPG")))]
    models = [projection.photo_model(m, projection.Correction(), epsg=UTM_EPSG) for m in metas]
    shots = [m.photo[:-4] for m in metas]
    in_grid, shifts = [], []
    print("frame              yaw     cam-frame x y z (°)     grid-frame E N U (°)"
          "    SfM − GPS centre E N U (m)")
    for meta, model, shot in zip(metas, models, shots):
        r_sfm = truth.grid_from_cam(shot)
        r_meta = model.R_enu_from_cam
        cam = np.degrees(rotation.rotation_vector(r_meta.T @ r_sfm))
        grid = np.degrees(rotation.rotation_vector(r_sfm @ r_meta.T))
        shift = truth.centre_utm(shot) - model.position
        in_grid.append(grid)
        shifts.append(shift)
        print("%-17s %6.1f   %6.2f %6.2f %6.2f    %6.2f %6.2f %6.2f    %6.2f %6.2f %6.2f"
              % (meta.photo, meta.yaw, *cam, *grid, *shift))
    in_grid, shifts = np.array(in_grid), np.array(shifts)
    print("grid-frame mean %s°, scatter (std) %s°"
          % (np.round(in_grid.mean(axis=0), 2), np.round(in_grid.std(axis=0, ddof=1), 2)))
    print("centre shift mean %s m, scatter (std) %s m"
          % (np.round(shifts.mean(axis=0), 2), np.round(shifts.std(axis=0, ddof=1), 2)))

    convergence = [m.convergence_deg for m in models]
    velocity = projection.velocities(metas, convergence)
    # What is left of the shift beyond its mean, against the velocity: the
    # exposure's lag behind the position fix (least squares, horizontal).
    v = (velocity - velocity.mean(axis=0))[:, :2].ravel()
    rest = (shifts - shifts.mean(axis=0))[:, :2].ravel()
    lag = float(v @ rest / (v @ v))
    print("centre shift beyond its mean = %.3f s × velocity (7 m/s), residual %.2f m rms"
          % (lag, np.sqrt(np.mean((rest - lag * v) ** 2))))
    lean = np.degrees(projection.body_tilts(metas, convergence))
    print("body lean (grid frame E N U, °): %s" % "; ".join(
        "%s %s" % (shot[-4:], np.round(v, 1)) for shot, v in zip(shots, lean)))

    def mean_rotation(others, k):
        return in_grid[others].mean(axis=0)

    def lean_model(others, k):
        # in_grid[j] = constant + follow · lean[j], least squares over the
        # three components of the other frames.
        a = np.zeros((3 * len(others), 4))
        for n, j in enumerate(others):
            a[3 * n:3 * n + 3, :3] = np.eye(3)
            a[3 * n:3 * n + 3, 3] = lean[j]
        x = np.linalg.lstsq(a, in_grid[others].ravel(), rcond=None)[0]
        return x[:3] + x[3] * lean[k]

    col, row = truth.evaluation_pixels()
    for label, predict in (("the other three frames' true mean rotation and shift",
                            mean_rotation),
                           ("a constant + gimbal follow fitted to their true rotations, "
                            "their mean shift", lean_model)):
        errors = []
        for k, (model, shot) in enumerate(zip(models, shots)):
            others = [i for i in range(len(models)) if i != k]
            tilt = rotation.small_rotation(np.radians(predict(others, k)))
            corrected = dataclasses.replace(
                model, R_enu_from_cam=tilt @ model.R_enu_from_cam,
                position=model.position + shifts[others].mean(axis=0))
            true_pts, ok_t = truth.ground(shot, col, row)
            pts, ok, _ = projection.pixel_to_ground(corrected, col, row, truth.dsm)
            good = ok & ok_t
            errors.append(np.hypot(*(pts[good, :2] - true_pts[good, :2]).T))
        errors = np.concatenate(errors)
        print("bound, %s: median %.2f m, p90 %.2f m, p95 %.2f m"
              % (label, np.median(errors), np.percentile(errors, 90),
                 np.percentile(errors, 95)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
