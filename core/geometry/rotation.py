"""Rotations in DJI's convention, from the camera frame to the map grid.

Frames:

- camera: x right, y down, z forward (optical axis) — see ``core.camera``;
- gimbal: x forward (optical axis), y right, z down, at zero angles level and
  pointing north;
- NED: north, east, down, at the camera;
- ENU: east, north, up — here the *grid* axes of the UTM output, so the
  north-based yaw is turned by the meridian convergence.

DJI defines the gimbal attitude in NED by yaw, pitch, roll applied in ZYX
order (yaw about down, then pitch about the new right axis, then roll about
the optical axis), degrees, yaw clockwise from north, pitch up positive
(−90° = nadir).  The full chain is

    R_enu_from_cam = N · Rz(yaw − convergence) · Ry(pitch) · Rx(roll) · M

with N the NED → ENU axis swap and M the camera → gimbal axis map.  Roll
±180° turns the image about the optical axis without moving the view.

The chain is degenerate at nadir (gimbal lock): at pitch −90° the optical axis
is the down axis, so yaw (about down) and roll (about the optical axis) turn
the camera about the same line and only their difference, yaw − roll, is
observable — a nadir photo's yaw and roll cannot be told apart, and a small
change of one near nadir can be a large one of both.  This is why the
calibration (``core.rigorous.adjustment``) corrects attitudes with small
rotation vectors in the camera frame (``small_rotation``, ``rotation_vector``),
which have no such singularity, and never fits yaw, pitch and roll themselves.
All functions are vectorised over leading axes: angles (...,) → (..., 3, 3).
"""

import itertools
import math
from functools import lru_cache

import numpy as np

# NED -> ENU: east = NED y, north = NED x, up = -NED z.
R_ENU_FROM_NED = np.array([[0.0, 1.0, 0.0],
                           [1.0, 0.0, 0.0],
                           [0.0, 0.0, -1.0]])

# Camera (x right, y down, z forward) -> gimbal (x forward, y right, z down):
# the columns are the camera axes seen in the gimbal frame.
R_GIMBAL_FROM_CAM = np.array([[0.0, 0.0, 1.0],
                              [1.0, 0.0, 0.0],
                              [0.0, 1.0, 0.0]])


def rot_x(angle_rad):
    """Active rotation about x by ``angle_rad`` (right-handed)."""
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    o, z = np.ones_like(c), np.zeros_like(c)
    return np.stack([np.stack([o, z, z], -1), np.stack([z, c, -s], -1),
                     np.stack([z, s, c], -1)], -2)


def rot_y(angle_rad):
    """Active rotation about y by ``angle_rad`` (right-handed)."""
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    o, z = np.ones_like(c), np.zeros_like(c)
    return np.stack([np.stack([c, z, s], -1), np.stack([z, o, z], -1),
                     np.stack([-s, z, c], -1)], -2)


def rot_z(angle_rad):
    """Active rotation about z by ``angle_rad`` (right-handed)."""
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    o, z = np.ones_like(c), np.zeros_like(c)
    return np.stack([np.stack([c, -s, z], -1), np.stack([s, c, z], -1),
                     np.stack([z, z, o], -1)], -2)


def ned_from_gimbal(yaw_deg, pitch_deg, roll_deg):
    """DJI's attitude: Rz(yaw) · Ry(pitch) · Rx(roll), gimbal → NED."""
    if np.ndim(yaw_deg) == np.ndim(pitch_deg) == np.ndim(roll_deg) == 0:
        return _ned_from_gimbal_scalar(math.radians(yaw_deg), math.radians(pitch_deg),
                                       math.radians(roll_deg))
    return (rot_z(np.radians(yaw_deg)) @ rot_y(np.radians(pitch_deg))
            @ rot_x(np.radians(roll_deg)))


def _ned_from_gimbal_scalar(yaw, pitch, roll):
    """Rz·Ry·Rx multiplied out, for one photo: a tenth of the cost of the
    array path, which a folder of photos calls once each."""
    cy, sy = math.cos(yaw), math.sin(yaw)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cr, sr = math.cos(roll), math.sin(roll)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def enu_from_cam(yaw_deg, pitch_deg, roll_deg, convergence_deg=0.0,
                 mounting=R_GIMBAL_FROM_CAM):
    """R_enu_from_cam of the module docstring.

    ``convergence_deg`` is the meridian convergence at the camera
    (``core.geodesy.meridian_convergence_deg``) so that ENU is the UTM grid;
    ``mounting`` replaces the standard camera → gimbal map M (see
    ``mountings``) for cameras mounted or labelled differently.
    """
    yaw_grid = np.asarray(yaw_deg, dtype=float) - convergence_deg
    return R_ENU_FROM_NED @ ned_from_gimbal(yaw_grid, pitch_deg, roll_deg) @ mounting


def small_rotation(omega_rad):
    """The rotation exp([ω]×) of a rotation vector ω (..., 3), by Rodrigues'
    formula ``cos θ·I + sin θ·[k]× + (1 − cos θ)·k kᵀ`` (k = ω/θ); used for
    the boresight and per-photo attitude errors."""
    omega = np.asarray(omega_rad, dtype=float)
    theta = np.sqrt(np.sum(omega * omega, axis=-1))
    safe = np.where(theta > 1e-12, theta, 1.0)
    kx, ky, kz = (omega[..., i] / safe for i in range(3))
    c = np.cos(theta)
    s = np.sin(theta)
    v = 1.0 - c
    out = np.empty(omega.shape[:-1] + (3, 3))
    out[..., 0, 0] = c + v * kx * kx
    out[..., 0, 1] = v * kx * ky - s * kz
    out[..., 0, 2] = v * kx * kz + s * ky
    out[..., 1, 0] = v * kx * ky + s * kz
    out[..., 1, 1] = c + v * ky * ky
    out[..., 1, 2] = v * ky * kz - s * kx
    out[..., 2, 0] = v * kx * kz - s * ky
    out[..., 2, 1] = v * ky * kz + s * kx
    out[..., 2, 2] = c + v * kz * kz
    return out


def rotation_vector(r):
    """The rotation vector ω (..., 3) of rotations (..., 3, 3) with angles
    below 180°: the inverse of ``small_rotation``."""
    r = np.asarray(r, dtype=float)
    cos_theta = np.clip((np.trace(r, axis1=-2, axis2=-1) - 1.0) / 2.0, -1.0, 1.0)
    theta = np.arccos(cos_theta)
    axis = np.stack([r[..., 2, 1] - r[..., 1, 2], r[..., 0, 2] - r[..., 2, 0],
                     r[..., 1, 0] - r[..., 0, 1]], axis=-1)
    sin_theta = np.sin(theta)
    scale = np.where(sin_theta > 1e-12, theta / (2.0 * np.where(sin_theta > 1e-12, sin_theta,
                                                                   1.0)), 0.5)
    return scale[..., None] * axis


def body_tilt_rad(yaw_deg, pitch_deg, roll_deg, convergence_deg=0.0):
    """How far the aircraft's body leans: the rotation vector (grid frame,
    east-north-up, rad) from the level frame of its heading to the body
    attitude (flight yaw, pitch, roll; DJI's ZYX in NED).  A multirotor leans
    to accelerate and against the wind, and a gimbal follows a little of
    that lean (``Correction.gimbal_follow``)."""
    yaw_grid = np.asarray(yaw_deg, dtype=float) - convergence_deg
    heading = R_ENU_FROM_NED @ rot_z(np.radians(yaw_grid))
    lean = rot_y(np.radians(pitch_deg)) @ rot_x(np.radians(roll_deg))
    return rotation_vector(heading @ lean @ np.swapaxes(heading, -1, -2))


@lru_cache(maxsize=1)
def _mountings():
    found = [R_GIMBAL_FROM_CAM]
    for perm in itertools.permutations(range(3)):
        for signs in itertools.product((1.0, -1.0), repeat=3):
            m = np.zeros((3, 3))
            m[perm, range(3)] = signs
            if np.linalg.det(m) > 0 and not any(np.array_equal(m, f) for f in found):
                found.append(m)
    result = np.array(found)
    result.setflags(write=False)
    return result


def mountings():
    """The 24 axis-aligned rotations (signed permutation matrices with
    determinant +1), the standard camera → gimbal map ``R_GIMBAL_FROM_CAM``
    first.  Trying each finds cameras mounted reversed or rotated, and makers
    whose angle conventions differ from DJI's by axis swaps.  (Read-only,
    computed once.)"""
    return _mountings()
