"""Human skeletons as a pose estimator reports them (OpenPose BODY_25), and their validation."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# OpenPose BODY_25 keypoint order.
BODY_25 = (
    "nose", "neck", "right_shoulder", "right_elbow", "right_wrist",
    "left_shoulder", "left_elbow", "left_wrist", "mid_hip", "right_hip",
    "right_knee", "right_ankle", "left_hip", "left_knee", "left_ankle",
    "right_eye", "left_eye", "right_ear", "left_ear", "left_big_toe",
    "left_small_toe", "left_heel", "right_big_toe", "right_small_toe", "right_heel",
)
KEYPOINT_INDEX = {name: i for i, name in enumerate(BODY_25)}


@dataclass(frozen=True)
class Skeleton:
    """One detected person.

    ``pixels`` (25 x 2, image pixels, x right / y down), ``points`` (25 x 3, metres, in the
    robot/world frame, lifted through the depth image) and ``scores`` (25, 0 = not detected).
    Undetected keypoints carry NaN in ``pixels`` and ``points`` and score 0.
    """

    pixels: np.ndarray
    points: np.ndarray
    scores: np.ndarray

    def __post_init__(self) -> None:
        for name, shape in (("pixels", (25, 2)), ("points", (25, 3)), ("scores", (25,))):
            value = np.asarray(getattr(self, name), dtype=float)
            if value.shape != shape:
                raise ValueError(f"Skeleton.{name} must have shape {shape}, got {value.shape}")
            object.__setattr__(self, name, value)

    def point(self, name: str) -> np.ndarray:
        return self.points[KEYPOINT_INDEX[name]]

    def pixel(self, name: str) -> np.ndarray:
        return self.pixels[KEYPOINT_INDEX[name]]

    def detected(self, name: str) -> bool:
        i = KEYPOINT_INDEX[name]
        return bool(self.scores[i] > 0 and np.all(np.isfinite(self.points[i])))
