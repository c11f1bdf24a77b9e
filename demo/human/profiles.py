"""How the scripted person's motions unfold in time: speed profiles and paths (plain numpy)."""
from __future__ import annotations

import math

import numpy as np


def trapezoid(distance: float, v_max: float, a_max: float, elapsed: float) -> float:
    """Distance covered after ``elapsed`` s by a start-stop move with bounded speed and
    acceleration (a triangle when the distance is too short to reach ``v_max``)."""
    if distance <= 0.0 or elapsed <= 0.0:
        return 0.0
    ramp_t = v_max / a_max
    if distance < v_max * ramp_t:  # never reaches full speed
        ramp_t = math.sqrt(distance / a_max)
        v_max = a_max * ramp_t
    cruise_t = distance / v_max - ramp_t
    if elapsed < ramp_t:
        return 0.5 * a_max * elapsed ** 2
    if elapsed < ramp_t + cruise_t:
        return 0.5 * a_max * ramp_t ** 2 + v_max * (elapsed - ramp_t)
    left = max(2 * ramp_t + cruise_t - elapsed, 0.0)
    return distance - 0.5 * a_max * left ** 2


def min_jerk(tau: float) -> float:
    """Minimum-jerk time scaling: 0 -> 1 with zero speed and acceleration at both ends."""
    tau = min(max(tau, 0.0), 1.0)
    return tau ** 3 * (10 - 15 * tau + 6 * tau ** 2)


def wrap_angle(angle: float) -> float:
    """``angle`` (rad) brought into [-pi, pi)."""
    return (angle + math.pi) % (2 * math.pi) - math.pi


def along_polyline(points: np.ndarray, fraction: float) -> np.ndarray:
    """The point at ``fraction`` (0..1) of a polyline's length."""
    segments = np.linalg.norm(np.diff(points, axis=0), axis=1)
    total = float(segments.sum())
    if total < 1e-12:
        return points[-1].copy()
    distance = min(max(fraction, 0.0), 1.0) * total
    for k, length in enumerate(segments):
        if distance <= length or k == len(segments) - 1:
            u = 0.0 if length < 1e-12 else min(distance / length, 1.0)
            return points[k] + u * (points[k + 1] - points[k])
        distance -= length
    return points[-1].copy()
