"""Closed-form inverse kinematics for the avatar's arms and head, and rotation helpers.

The avatar's arm is a ball-joint shoulder, a hinge elbow and a wrist held straight, so placing
the palm at a point has a closed-form solution (the law of cosines for the elbow, then a choice
of the swivel angle of the elbow about the shoulder-palm line). A closed form is exact, costs
microseconds and never lands in an odd local minimum, which a numerical solver on a redundant
chain can. Everything here is plain numpy, in the avatar's body frame (x forward, y left, z up).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def quaternion_to_matrix(q) -> np.ndarray:
    """Rotation matrix of a unit quaternion (x, y, z, w), or of an (N, 4) array of them."""
    q = np.asarray(q, dtype=float)
    x, y, z, w = np.moveaxis(q, -1, 0)
    m = np.stack([
        1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
        2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
        2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y),
    ], axis=-1)
    return m.reshape(q.shape[:-1] + (3, 3))


def matrix_to_quaternion(m) -> np.ndarray:
    """Unit quaternion (x, y, z, w) of a 3x3 rotation matrix (Shepperd's method, w >= 0)."""
    m = np.asarray(m, dtype=float)
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0:
        s = 2.0 * math.sqrt(trace + 1.0)
        q = [(m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, 0.25 * s]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = [0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] - m[1, 2]) / s]
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = [(m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s, (m[0, 2] - m[2, 0]) / s]
    else:
        s = 2.0 * math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = [(m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s, (m[1, 0] - m[0, 1]) / s]
    q = np.asarray(q)
    q /= np.linalg.norm(q)
    return q if q[3] >= 0 else -q


def rotation_matrix(quaternion) -> np.ndarray:
    """3x3 rotation matrix of one unit quaternion (x, y, z, w); the fast path for a single one."""
    x, y, z, w = (float(v) for v in quaternion)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def axis_angle_matrix(axis, angle: float) -> np.ndarray:
    """3x3 rotation of ``angle`` (rad) about the unit vector ``axis`` (Rodrigues)."""
    x, y, z = (float(v) for v in axis)
    c, s = math.cos(angle), math.sin(angle)
    t = 1.0 - c
    return np.array([
        [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
        [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
        [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
    ])


def cross(a, b) -> np.ndarray:
    """Cross product of two 3-vectors (numpy's general one costs ~10x more for 3-vectors)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _norm(v) -> float:
    return math.sqrt(float(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]))


def _unit(v: np.ndarray) -> np.ndarray:
    return v / _norm(v)


def _perpendicular_part(v: np.ndarray, axis_unit: np.ndarray) -> np.ndarray:
    return v - float(v @ axis_unit) * axis_unit


def solve_arm(
    shoulder: np.ndarray,
    target: np.ndarray,
    upper_length: float,
    lower_length: float,
    elbow_hint: np.ndarray,
    max_elbow_flexion: float = 2.5,
) -> tuple[np.ndarray, float]:
    """Shoulder rotation and elbow flexion that put the end of the arm at ``target``.

    Frames: at zero rotation the upper arm hangs along -z of the shoulder frame, and a positive
    elbow flexion (about the upper arm's -y) swings the lower arm toward the upper arm's +x.
    ``lower_length`` runs from the elbow to the point being placed (for the avatar: the palm,
    wrist straight). ``elbow_hint`` is the direction the elbow should point to (down and out
    for a relaxed arm): of all elbow positions on the circle about the shoulder-target line it
    picks the one closest to that direction. A target out of reach gets the arm stretched
    toward it; one too close gets the tightest fold allowed.

    Returns (R_shoulder 3x3, elbow flexion in rad), in the frame of ``shoulder``/``target``.
    """
    shoulder = np.asarray(shoulder, dtype=float)
    to_target = np.asarray(target, dtype=float) - shoulder
    a, b = float(upper_length), float(lower_length)
    min_reach = math.sqrt(a * a + b * b + 2 * a * b * math.cos(max_elbow_flexion))
    distance = _norm(to_target)
    if distance < 1e-9:
        to_target, distance = np.array([0.0, 0.0, -1.0]), min_reach
    axis = to_target / distance
    reach = min(max(distance, min_reach), a + b - 1e-6)

    # Elbow flexion from the law of cosines (0 = straight arm).
    cos_inner = (a * a + b * b - reach * reach) / (2 * a * b)
    flexion = math.pi - math.acos(min(1.0, max(-1.0, cos_inner)))
    # Angle between the upper arm and the shoulder-target line.
    cos_beta = (a * a + reach * reach - b * b) / (2 * a * reach)
    beta = math.acos(min(1.0, max(-1.0, cos_beta)))

    swivel = _perpendicular_part(np.asarray(elbow_hint, dtype=float), axis)
    if _norm(swivel) < 1e-6:  # the hint lies on the line: any perpendicular will do
        swivel = _perpendicular_part(np.array([0.0, 0.0, -1.0]), axis)
        if _norm(swivel) < 1e-6:
            swivel = _perpendicular_part(np.array([1.0, 0.0, 0.0]), axis)
    swivel = _unit(swivel)

    upper_dir = math.cos(beta) * axis + math.sin(beta) * swivel
    # The lower arm folds back toward the line, i.e. away from the swivel side; that side is the
    # upper arm's +x (defined even for a straight arm, where the fold direction is not).
    x_axis = _unit(_perpendicular_part(-swivel, upper_dir))
    z_axis = -upper_dir
    y_axis = cross(z_axis, x_axis)
    return np.column_stack([x_axis, y_axis, z_axis]), flexion


@dataclass(frozen=True)
class ArmGeometry:
    """One arm in the body frame: the shoulder joint (m), segment lengths (m; ``palm_reach`` from
    the wrist to the palm centre) and the joint limits (rad)."""

    shoulder: np.ndarray
    upper: float
    forearm: float
    palm_reach: float
    max_flexion: float
    max_wrist_bend: float


@dataclass(frozen=True)
class PalmSolution:
    """Joint targets that place the palm, and how far from the target it lands (``residual``, m)."""

    shoulder: np.ndarray      # 3x3 shoulder rotation
    flexion: float            # elbow (rad)
    wrist: np.ndarray         # quaternion (x, y, z, w)
    forearm_dir: np.ndarray   # unit, body frame: where the forearm points
    residual: float


def solve_palm(arm: ArmGeometry, target: np.ndarray, elbow_hint: np.ndarray, normal: np.ndarray | None = None,
               forearm_dir: np.ndarray | None = None) -> PalmSolution:
    """Arm joints that put the palm centre at ``target`` (body frame), with side effects on nothing.

    Without ``normal`` the wrist stays straight. With it (the outward normal of a surface the
    palm should lie on) the hand lies along the surface, pointing where ``forearm_dir`` (the
    forearm's last direction) points along it: fingers flat on the surface, not poking into it.
    """
    target = np.asarray(target, dtype=float)
    if normal is None:
        rot, flexion = solve_arm(arm.shoulder, target, arm.upper, arm.forearm + arm.palm_reach, elbow_hint,
                                 arm.max_flexion)
        wrist = np.array([0.0, 0.0, 0.0, 1.0])
        forearm_rot = rot @ axis_angle_matrix((0.0, -1.0, 0.0), flexion)
    else:
        normal = np.asarray(normal, dtype=float)
        normal = normal / np.linalg.norm(normal)
        forearm_dir = np.array([1.0, 0.0, 0.0]) if forearm_dir is None else forearm_dir
        along = forearm_dir - np.dot(forearm_dir, normal) * normal
        if np.linalg.norm(along) < 1e-3:
            along = cross(normal, (0.0, 0.0, 1.0)) if abs(normal[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
        along = along / np.linalg.norm(along)
        rot, flexion = solve_arm(arm.shoulder, target - arm.palm_reach * along, arm.upper, arm.forearm, elbow_hint,
                                 arm.max_flexion)
        forearm_rot = rot @ axis_angle_matrix((0.0, -1.0, 0.0), flexion)
        wrist = _rotation_between_z_and(forearm_rot.T @ -along, arm.max_wrist_bend)
    palm = (arm.shoulder + rot @ np.array([0.0, 0.0, -arm.upper])
            + forearm_rot @ (np.array([0.0, 0.0, -arm.forearm])
                             + rotation_matrix(wrist) @ np.array([0.0, 0.0, -arm.palm_reach])))
    return PalmSolution(rot, flexion, wrist, -forearm_rot[:, 2], float(np.linalg.norm(palm - target)))


def _rotation_between_z_and(direction: np.ndarray, max_angle: float) -> np.ndarray:
    """Quaternion of the smallest rotation taking +z onto ``direction`` (angle capped)."""
    direction = direction / np.linalg.norm(direction)
    axis = cross((0.0, 0.0, 1.0), direction)
    sin_angle = float(np.linalg.norm(axis))
    angle = min(math.atan2(sin_angle, float(direction[2])), max_angle)
    if sin_angle < 1e-9:
        return np.array([0.0, 0.0, 0.0, 1.0])
    axis /= sin_angle
    return np.array([*(axis * math.sin(angle / 2)), math.cos(angle / 2)])


def head_angles_to_look_at(
    target: np.ndarray,
    pitch_joint: np.ndarray,
    eye_offset: np.ndarray,
    yaw_limits: tuple[float, float],
    pitch_limits: tuple[float, float],
) -> tuple[float, float]:
    """Neck yaw and pitch that aim the head's +x axis (the line of sight) through ``target``.

    ``target`` and ``pitch_joint`` are in the frame of the neck's yaw axis (z up through the
    pitch joint); ``eye_offset`` is the eyes' midpoint in the head frame (x forward, z up).
    Positive pitch looks down. The eyes sit in front of the pitch axis, so the pitch is found by
    a few fixed-point steps; the yaw is exact because the eyes are on the neck's axis laterally.
    """
    rel = np.asarray(target, dtype=float) - np.asarray(pitch_joint, dtype=float)
    yaw = math.atan2(rel[1], rel[0])
    horizontal = math.hypot(rel[0], rel[1])
    ex, ez = float(eye_offset[0]), float(eye_offset[2])
    pitch = math.atan2(-rel[2], horizontal)
    for _ in range(4):
        eye_x = ex * math.cos(pitch) + ez * math.sin(pitch)
        eye_z = -ex * math.sin(pitch) + ez * math.cos(pitch)
        pitch = math.atan2(-(rel[2] - eye_z), horizontal - eye_x)
    yaw = min(max(yaw, yaw_limits[0]), yaw_limits[1])
    pitch = min(max(pitch, pitch_limits[0]), pitch_limits[1])
    return yaw, pitch
