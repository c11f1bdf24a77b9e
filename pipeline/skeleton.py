"""Human skeletons as a pose estimator reports them (OpenPose BODY_25), and their validation."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .observation import unknown_if_implausible_m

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
    Undetected keypoints carry NaN in ``pixels`` and ``points`` and score 0; a non-finite score
    is stored as 0, not detected.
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
        # a score that is not a finite number is no detection (+inf is no certainty)
        object.__setattr__(self, "scores", np.where(np.isfinite(self.scores), self.scores, 0.0))
        # asked for a keypoint at a time, many times per frame by the limb check: once here
        object.__setattr__(self, "_detected", (self.scores > 0) & np.isfinite(self.points).all(axis=1))

    def point(self, name: str) -> np.ndarray:
        return self.points[KEYPOINT_INDEX[name]]

    def pixel(self, name: str) -> np.ndarray:
        return self.pixels[KEYPOINT_INDEX[name]]

    def detected(self, name: str) -> bool:
        """Scored above 0 with a finite 3D point."""
        return bool(self._detected[KEYPOINT_INDEX[name]])

    @property
    def detected_points(self) -> np.ndarray:
        """(n, 3) the detected keypoints' 3D points."""
        return self.points[self._detected]

    @property
    def n_detected(self) -> int:
        return int(self._detected.sum())

    @property
    def total_score(self) -> float:
        return float(np.sum(self.scores[self.scores > 0]))


# Limbs checked by the plausibility test: (name, keypoint a, keypoint b, min m, max m).
# Nominal adult lengths (5th-95th percentile, between joint centres) widened for keypoint noise
# and for keypoints that land on the body's surface rather than in the joint.
ADULT_LIMBS = (
    ("shoulder_width", "right_shoulder", "left_shoulder", 0.20, 0.60),
    ("right_upper_arm", "right_shoulder", "right_elbow", 0.18, 0.50),
    ("left_upper_arm", "left_shoulder", "left_elbow", 0.18, 0.50),
    ("right_forearm", "right_elbow", "right_wrist", 0.15, 0.45),
    ("left_forearm", "left_elbow", "left_wrist", 0.15, 0.45),
    ("torso", "neck", "mid_hip", 0.30, 0.80),
    ("hip_width", "right_hip", "left_hip", 0.10, 0.45),
    ("right_thigh", "right_hip", "right_knee", 0.28, 0.65),
    ("left_thigh", "left_hip", "left_knee", 0.28, 0.65),
    ("right_shank", "right_knee", "right_ankle", 0.25, 0.60),
    ("left_shank", "left_knee", "left_ankle", 0.25, 0.60),
)


@dataclass(frozen=True)
class SkeletonCheck:
    """The limb-length plausibility test (paper Sec. II-A.2).

    A skeleton passes when at least ``min_measured_limbs`` limbs have both keypoints detected and
    at least ``min_fraction_in_range`` of them are within their range. A fraction, not "all",
    because one occluded wrist lifted onto the robot's surface (the paper's 0.64 m jump) must not
    make the real user vanish; OpenPose's spurious small skeletons fail on nearly every limb.
    Half, not more: seen from above, a hand on the robot's arm often has its elbow's pixel on the
    upper arm in front of it, so the elbow is lifted and both limbs through it read wrong (at
    0.7, users guiding the arm vanished in 10 % of their intended frames in the random episodes).
    """

    limbs: tuple[tuple[str, str, str, float, float], ...] = ADULT_LIMBS
    min_measured_limbs: int = 3
    min_fraction_in_range: float = 0.5
    # Only limbs whose two keypoints the estimator is confident about are measured: a guessed
    # (occluded) keypoint lifted through the depth lands on whatever is in front of it (the
    # table, the robot), which says nothing about the person's size.
    min_score: float = 0.5
    # A skeleton none of whose keypoints comes this close to a touch sensor cannot be the
    # person touching the robot (in 300 random episodes the users' hands were within 0.91 m of
    # a pad in all but four frames). A spurious detection far off in the image, on the floor
    # 3.5 m away, passed the limb test there, was picked as the user and gave a "touch" from
    # 3.5 m that set the training data's distance scale (sim-to-real F1 43 % for that seed).
    max_distance_to_sensors_m: float = 1.2


def limb_lengths(skeleton: Skeleton, check: SkeletonCheck | None = None) -> dict[str, float]:
    """3D lengths (m) of the checked limbs whose two keypoints are detected.

    The limbs with both keypoints at ``check.min_score`` or more, when there are at least
    ``check.min_measured_limbs`` of them; otherwise every detected limb (a person pressed
    against the robot may show few confident limbs, and must not vanish for it).
    """
    check = check or SkeletonCheck()
    confident, detected = {}, {}
    for name, a, b, _, _ in check.limbs:
        if skeleton.detected(a) and skeleton.detected(b):
            length = float(np.linalg.norm(skeleton.point(a) - skeleton.point(b)))
            detected[name] = length
            if min(skeleton.scores[KEYPOINT_INDEX[a]], skeleton.scores[KEYPOINT_INDEX[b]]) >= check.min_score:
                confident[name] = length
    return confident if len(confident) >= check.min_measured_limbs else detected


def is_plausible(skeleton: Skeleton, check: SkeletonCheck | None = None) -> bool:
    """Whether the skeleton's limb lengths are those of an adult (see :class:`SkeletonCheck`)."""
    check = check or SkeletonCheck()
    ranges = {name: (lo, hi) for name, _, _, lo, hi in check.limbs}
    lengths = limb_lengths(skeleton, check)
    if len(lengths) < check.min_measured_limbs:
        return False
    in_range = sum(ranges[name][0] <= length <= ranges[name][1] for name, length in lengths.items())
    return in_range >= check.min_fraction_in_range * len(lengths)


def near_sensors(skeleton: Skeleton, sensor_positions, check: SkeletonCheck | None = None) -> bool:
    """Whether a detected keypoint lies within ``check.max_distance_to_sensors_m`` of a sensor
    (points and sensors in one frame). With no sensor position known, nothing rules it out."""
    check = check or SkeletonCheck()
    try:
        sensors = np.asarray(sensor_positions, dtype=float).reshape(-1, 3)
    except (TypeError, ValueError):  # not positions: the Observation built from them names the field
        return True
    sensors = unknown_if_implausible_m(sensors)  # as the Observation reads them
    sensors = sensors[np.isfinite(sensors).all(axis=1)]
    points = skeleton.detected_points
    if len(sensors) == 0:
        return True
    if len(points) == 0:
        return False
    gaps = np.linalg.norm(points[:, None, :] - sensors[None, :, :], axis=2)
    return bool(gaps.min() <= check.max_distance_to_sensors_m)
