"""Simulated gaze estimation in the image plane (after Dias et al.): H and G, with noise.

H is the head centre and G a point along the head's true line of sight, both projected into the
image, with angular noise that grows as the face turns away from the camera; no estimate (NaN)
when the face is hidden or turned too far away.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pipeline.observation import NAN2


@dataclass(frozen=True)
class GazeEstimatorConfig:
    """Error model of the simulated gaze estimator (Dias et al.): degrees and pixels."""

    noise_deg_frontal: float = 3.0       # face toward the camera
    noise_deg_profile: float = 10.0      # face at 90 degrees (profile); grows as 1 - cos
    max_face_angle_deg: float = 125.0    # beyond this too little of the face is seen: no estimate
    gaze_length_px: float = 40.0         # |HG| as reported (only its direction matters)
    ray_length_m: float = 0.3            # G is projected from this far along the line of sight

    def noise_deg(self, face_angle_rad: float) -> float:
        """Standard deviation of the image-plane gaze angle for a face turned this far away."""
        return self.noise_deg_frontal + (self.noise_deg_profile - self.noise_deg_frontal) * (
            1.0 - math.cos(min(face_angle_rad, math.pi)))


class SimulatedGazeEstimator:
    """Gaze in the image plane: H (head centre) and G along the true line of sight, with noise."""

    def __init__(self, camera, config: GazeEstimatorConfig, rng: np.random.Generator):
        self.camera, self.config, self.rng = camera, config, rng

    def face_angle(self, head_centre: np.ndarray, gaze_direction: np.ndarray) -> float:
        """Angle (rad) between the line of sight and the direction from the head to the camera:
        0 = looking into the camera, pi/2 = profile, pi = back of the head."""
        to_camera = self.camera.T_world_camera[:3, 3] - head_centre
        cos = float(gaze_direction @ to_camera) / (np.linalg.norm(gaze_direction) * np.linalg.norm(to_camera))
        return math.acos(min(1.0, max(-1.0, cos)))

    def estimate(self, head_centre: np.ndarray, gaze_direction: np.ndarray, face_seen: bool) -> tuple[np.ndarray, np.ndarray]:
        """(H px, G px); both NaN when the face is not seen or is turned too far away."""
        c = self.config
        angle = self.face_angle(head_centre, gaze_direction)
        if not face_seen or angle > math.radians(c.max_face_angle_deg):
            return NAN2.copy(), NAN2.copy()
        ends, _ = self.camera.project(np.vstack([head_centre, head_centre + c.ray_length_m * gaze_direction]))
        head_px, ahead_px = ends
        direction = ahead_px - head_px
        length = float(np.linalg.norm(direction))
        if not np.all(np.isfinite(ends)) or length < 1e-6:  # looking straight along the optical axis
            return NAN2.copy(), NAN2.copy()
        noise = math.radians(self.rng.normal(0.0, c.noise_deg(angle)))
        cos, sin = math.cos(noise), math.sin(noise)
        direction = np.array([cos * direction[0] - sin * direction[1], sin * direction[0] + cos * direction[1]])
        return head_px, head_px + direction * (c.gaze_length_px / length)
