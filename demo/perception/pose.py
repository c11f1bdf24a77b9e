"""Simulated OpenPose BODY_25: keypoints projected into the overhead image, seen or guessed.

A keypoint is *visible* when its pixel shows the avatar's own surface (not another body, and not
a part of the avatar far in front of it); an occluded one is still reported with a low score and
probability ``occluded_detection`` per limb that separates it from a visible keypoint (up to
two), as OpenPose guesses a hidden joint from its visible neighbours. Pixels get Gaussian noise;
the 3D point is read from the rendered depth (median of the pixel and its 4 neighbours) and
deprojected, so an occluded wrist lands on the surface in front of it (the paper's 0.64 m jump
onto the robot arm). Keypoints drop out at random; whole spurious small skeletons appear at a
configurable rate (their limbs are centimetres long: the pipeline's limb check discards them).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from demo.human.builds import DEFAULT_BUILD, BodyDimensions
from pipeline.skeleton import BODY_25, KEYPOINT_INDEX, Skeleton

FACE_KEYPOINTS = tuple(KEYPOINT_INDEX[k] for k in ("nose", "right_eye", "left_eye"))
# OpenPose BODY_25's limb connections (its part affinity fields): a hidden keypoint is only
# guessed from a visible neighbour along one of these.
BODY_25_LIMBS = tuple((KEYPOINT_INDEX[a], KEYPOINT_INDEX[b]) for a, b in (
    ("neck", "nose"), ("neck", "mid_hip"), ("nose", "right_eye"), ("right_eye", "right_ear"),
    ("nose", "left_eye"), ("left_eye", "left_ear"),
    ("neck", "right_shoulder"), ("right_shoulder", "right_elbow"), ("right_elbow", "right_wrist"),
    ("neck", "left_shoulder"), ("left_shoulder", "left_elbow"), ("left_elbow", "left_wrist"),
    ("mid_hip", "right_hip"), ("right_hip", "right_knee"), ("right_knee", "right_ankle"),
    ("mid_hip", "left_hip"), ("left_hip", "left_knee"), ("left_knee", "left_ankle"),
    ("right_ankle", "right_heel"), ("right_ankle", "right_big_toe"), ("right_big_toe", "right_small_toe"),
    ("left_ankle", "left_heel"), ("left_ankle", "left_big_toe"), ("left_big_toe", "left_small_toe"),
))


def limb_hops_to_visible(visible: np.ndarray) -> np.ndarray:
    """(25,) how many BODY_25 limbs separate each keypoint from the nearest visible one
    (0 = visible itself; a large number when the whole body is hidden)."""
    hops = np.where(visible, 0, 99)
    for _ in range(4):  # a few relaxation sweeps cover every chain that matters
        for a, b in BODY_25_LIMBS:
            hops[a] = min(hops[a], hops[b] + 1)
            hops[b] = min(hops[b], hops[a] + 1)
    return hops


@dataclass(frozen=True)
class PoseEstimatorConfig:
    """Error model of the simulated OpenPose (pixels, metres, probabilities per frame)."""

    pixel_noise_px: float = 1.5
    keypoint_dropout: float = 0.03          # a detectable keypoint missing from a frame
    person_dropout: float = 0.01            # the whole person missed in a frame
    occluded_detection: float = 0.85        # a hidden keypoint next to a visible one still reported
    self_occlusion_margin_m: float = 0.35   # own surface this much in front = hidden by own body
    visible_score: tuple[float, float] = (0.80, 0.08)   # mean, sd
    occluded_score: tuple[float, float] = (0.35, 0.10)
    spurious_rate: float = 0.05             # expected spurious skeletons per frame (Poisson)
    spurious_height_px: tuple[float, float] = (12.0, 40.0)
    spurious_keypoint_fraction: float = 0.6
    spurious_score: tuple[float, float] = (0.10, 0.50)  # uniform range

    def __post_init__(self) -> None:
        for name in ("keypoint_dropout", "person_dropout", "occluded_detection", "spurious_keypoint_fraction"):
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"PoseEstimatorConfig.{name} must be a probability in [0, 1], got {value}")
        if self.pixel_noise_px < 0 or self.spurious_rate < 0:
            raise ValueError("PoseEstimatorConfig.pixel_noise_px and spurious_rate must be >= 0")


@dataclass(frozen=True)
class KeypointTruth:
    """What the simulator knows about the user's keypoints in one frame (for tests and plots)."""

    points: np.ndarray    # (25, 3) world
    pixels: np.ndarray    # (25, 2) projected, NaN behind the camera
    in_image: np.ndarray  # (25,) bool
    visible: np.ndarray   # (25,) bool: in the image and not occluded


def median_depth(depth_m: np.ndarray, pixels: np.ndarray) -> np.ndarray:
    """Depth (N,) at each pixel: median of the pixel and its 4 neighbours; NaN outside the image."""
    height, width = depth_m.shape
    uv = np.asarray(pixels, dtype=float).reshape(-1, 2)
    out = np.full(len(uv), np.nan)
    ok = np.all(np.isfinite(uv), axis=1)
    cols, rows = np.rint(uv[ok, 0]).astype(int), np.rint(uv[ok, 1]).astype(int)
    inside = (cols >= 0) & (cols < width) & (rows >= 0) & (rows < height)
    offsets = np.array([[0, 0], [1, 0], [-1, 0], [0, 1], [0, -1]])
    c = np.clip(cols[inside, None] + offsets[None, :, 0], 0, width - 1)
    r = np.clip(rows[inside, None] + offsets[None, :, 1], 0, height - 1)
    values = np.full(ok.sum(), np.nan)
    values[inside] = np.median(depth_m[r, c], axis=1)
    out[ok] = values
    return out


def _pixel_lookup(image: np.ndarray, pixels: np.ndarray, fill) -> np.ndarray:
    """image[row, col] at the nearest pixel of each (u, v); ``fill`` outside the image."""
    height, width = image.shape
    uv = np.asarray(pixels, dtype=float).reshape(-1, 2)
    out = np.full(len(uv), fill, dtype=image.dtype)
    ok = np.all(np.isfinite(uv), axis=1)
    cols, rows = np.rint(uv[ok, 0]).astype(int), np.rint(uv[ok, 1]).astype(int)
    inside = (cols >= 0) & (cols < width) & (rows >= 0) & (rows < height)
    values = np.full(ok.sum(), fill, dtype=image.dtype)
    values[inside] = image[rows[inside], cols[inside]]
    out[ok] = values
    return out


def _stick_figure() -> np.ndarray:
    """(25, 2) a standing person seen from the front, in units of stature: x right, y down from
    the top of the head (the image convention), with the median build's proportions."""
    d = BodyDimensions.from_build(DEFAULT_BUILD)

    def down(height_m: float) -> float:
        return 1.0 - height_m / d.stature

    elbow, wrist = d.shoulder_height - d.upper_arm, d.shoulder_height - d.upper_arm - d.forearm
    knee = d.hip_height - d.thigh
    r, head = d.head_radius / d.stature, down(d.head_centre_height)
    fig = {"nose": (0.0, head + 0.25 * r), "neck": (0.0, down(d.shoulder_height)), "mid_hip": (0.0, down(d.hip_height))}
    for side, sign in (("right", -1.0), ("left", 1.0)):  # the person's right is the image's left
        arm_x, leg_x = sign * d.shoulder_half_width / d.stature, sign * d.hip_half_width / d.stature
        fig.update({
            f"{side}_eye": (sign * 0.35 * r, head - 0.1 * r), f"{side}_ear": (sign * r, head),
            f"{side}_shoulder": (arm_x, down(d.shoulder_height)), f"{side}_elbow": (1.1 * arm_x, down(elbow)),
            f"{side}_wrist": (1.15 * arm_x, down(wrist)), f"{side}_hip": (leg_x, down(d.hip_height)),
            f"{side}_knee": (leg_x, down(knee)), f"{side}_ankle": (leg_x, down(d.ankle_height)),
            f"{side}_heel": (leg_x, 0.995), f"{side}_big_toe": (0.6 * leg_x, 1.0),
            f"{side}_small_toe": (1.4 * leg_x, 1.0),
        })
    return np.array([fig[k] for k in BODY_25], dtype=float)


class SimulatedPoseEstimator:
    """OpenPose BODY_25 as the overhead camera would give it, from the avatar's true keypoints."""

    def __init__(self, camera, avatar_body_id: int, config: PoseEstimatorConfig, rng: np.random.Generator):
        self.camera, self.avatar_body_id = camera, int(avatar_body_id)
        self.config, self.rng = config, rng
        self._template = _stick_figure()
        self._far_m = float(camera.config.far_m)

    def truth(self, frame, points_world: np.ndarray) -> KeypointTruth:
        """Projection and visibility of the true keypoints in ``frame`` (a CameraFrame)."""
        pixels, z = self.camera.project(points_world)
        w, h = self.camera.width_px, self.camera.height_px
        in_image = (np.all(np.isfinite(pixels), axis=1) & (pixels[:, 0] > -0.5) & (pixels[:, 0] < w - 0.5)
                    & (pixels[:, 1] > -0.5) & (pixels[:, 1] < h - 0.5) & (z > self.camera.config.near_m))
        body = _pixel_lookup(frame.seg_body, pixels, -1)
        depth = _pixel_lookup(frame.depth_m, pixels, np.float32(np.nan)).astype(float)
        own_surface = (body == self.avatar_body_id) & (depth > z - self.config.self_occlusion_margin_m)
        return KeypointTruth(points_world.copy(), pixels, in_image, in_image & own_surface)

    def detect(self, frame, truth: KeypointTruth) -> list[Skeleton]:
        """The skeletons of one frame: the user's (unless dropped out) and any spurious ones."""
        c, rng = self.config, self.rng
        skeletons = []
        if rng.random() >= c.person_dropout:
            # a hidden keypoint is guessed from visible ones along the limbs: p per limb away
            hops = limb_hops_to_visible(truth.visible)
            guess_probability = np.where(hops <= 2, c.occluded_detection ** hops.astype(float), 0.0)
            occluded = truth.in_image & ~truth.visible
            kept = rng.random(25) >= c.keypoint_dropout
            guessed = rng.random(25) < guess_probability
            detected = kept & (truth.visible | (occluded & guessed))
            scores = np.where(truth.visible, rng.normal(*c.visible_score, 25), rng.normal(*c.occluded_score, 25))
            scores = np.clip(scores, 0.05, 0.99)
            skeletons.append(self._lift(frame, truth.pixels, detected, scores))
        for _ in range(rng.poisson(c.spurious_rate)):
            skeletons.append(self._spurious(frame))
        return [s for s in skeletons if s.n_detected > 0]

    def _lift(self, frame, true_pixels: np.ndarray, detected: np.ndarray, scores: np.ndarray) -> Skeleton:
        """Noisy pixels, depth read at them, deprojected: one reported skeleton."""
        pixels = true_pixels + self.rng.normal(0.0, self.config.pixel_noise_px, (25, 2))
        depth = median_depth(frame.depth_m, pixels)
        # nothing rendered there (far plane): no 3D point, hence no detection
        detected = detected & np.isfinite(depth) & (depth < 0.999 * self._far_m)
        points = np.full((25, 3), np.nan)
        if np.any(detected):
            points[detected] = self.camera.deproject(pixels[detected], depth[detected])
        pixels = np.where(detected[:, None], pixels, np.nan)
        return Skeleton(pixels, points, np.where(detected, scores, 0.0))

    def _spurious(self, frame) -> Skeleton:
        """A small ghost person somewhere in the image (OpenPose's false positives)."""
        c, rng = self.config, self.rng
        height_px = rng.uniform(*c.spurious_height_px)
        top_left = np.array([rng.uniform(0, self.camera.width_px), rng.uniform(0, self.camera.height_px)])
        pixels = top_left + self._template * height_px
        detected = rng.random(25) < c.spurious_keypoint_fraction
        scores = rng.uniform(*c.spurious_score, 25)
        return self._lift(frame, pixels, detected, scores)
