"""The robot's simulated eyes and skin, as the pipeline sees them: one Observation per frame.

Per pipeline frame, the data flows through the sensor layer (:mod:`demo.sensors`):

    camera capture -> [camera faults] -> pose detection (demo.perception.pose) -> [pose faults]
                                      -> gaze estimate (demo.perception.gaze)  -> [gaze faults]
    touch pads                                                                 -> [pad faults]

and ends in the pipeline's :class:`~pipeline.observation.Observation`, so simulated and real data
enter ``pipeline/`` the same way. The points of interest are the world's POIs projected into
pixels; the hands' POIs are added by :func:`pipeline.perception_input.observation_for_user` from
the chosen skeleton's wrists. Everything random comes from the generators given here.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from demo.sensors import Reading, SensorSuite
from demo.sensors.payloads import GazeEstimate, PadValues, SceneCapture
from pipeline.freshness import FreshnessCheck
from pipeline.freshness import stale as older_than
from pipeline.observation import NAN2, Observation
from pipeline.perception_input import observation_for_user, select_user
from pipeline.skeleton import Skeleton

from .gaze import GazeEstimatorConfig, SimulatedGazeEstimator
from .pose import FACE_KEYPOINTS, KeypointTruth, PoseEstimatorConfig, SimulatedPoseEstimator


NO_CAMERA = "no camera (the pads alone)"
NO_FRAME = "no camera frame delivered"


@dataclass(frozen=True)
class PerceptionConfig:
    pose: PoseEstimatorConfig = field(default_factory=PoseEstimatorConfig)
    gaze: GazeEstimatorConfig = field(default_factory=GazeEstimatorConfig)
    poi_names: tuple[str, ...] = ("tool_tip", "screen", "workpiece")
    # Inputs older than this are refused (the frame then counts as unintentional): by default
    # 2 pipeline periods for a camera frame (set by the case) and 2 refresh periods for a pad.
    camera_max_age_s: float = 0.2
    pad_max_age_s: float | None = None  # None: 2 x the skin's refresh period
    # False: no camera at all, the pads alone (nobody seen, no gaze, nothing rendered). For a
    # robot whose decision never reads the camera: Case 2 in sweeps (demo.sweep.worker).
    camera: bool = True


@dataclass(frozen=True)
class PerceptionFrame:
    """Everything perception reports for one camera frame. ``camera_frame`` and ``truth`` are
    None when no camera frame was delivered; ``camera_seq`` / ``capture_t`` identify the frame
    the detections come from (-1 / NaN when none)."""

    t: float
    skeletons: list[Skeleton]
    head_px: np.ndarray
    gaze_px: np.ndarray
    poi_px: dict[str, np.ndarray]
    truth: KeypointTruth | None
    camera_frame: object = None  # demo.cell.camera.CameraFrame, for videos
    user: Skeleton | None = None  # the plausible skeleton picked as the user (select_user)
    camera_seq: int = -1
    capture_t: float = float("nan")
    refused: str = ""  # why no fresh camera frame was used ("" when one was)

    @property
    def input_failed(self) -> bool:
        """The camera's input was lost, seen before or too old (not: a robot run without a camera,
        whose decision never reads it)."""
        return bool(self.refused) and self.refused != NO_CAMERA


class Perception:
    """Perception on one avatar in a ``demo.cell.world.World``.

    ``perceive()`` captures the camera (or takes a frame already rendered) and returns a
    :class:`PerceptionFrame`; ``observe()`` adds the pads and returns the pipeline's
    :class:`Observation` next to it. ``sensors``: the sensor layer's chains (faults), none by
    default. The pose and the gaze estimators draw their noise from generators of their own
    (``rng`` and ``gaze_rng``), so a change in how often one draws leaves the other's noise alone.
    """

    def __init__(self, world, avatar, config: PerceptionConfig | None = None,
                 rng: np.random.Generator | None = None, sensors: SensorSuite | None = None,
                 gaze_rng: np.random.Generator | None = None):
        self.world, self.avatar = world, avatar
        self.config = config or PerceptionConfig()
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self.gaze_rng = gaze_rng if gaze_rng is not None else np.random.default_rng(1)
        self.sensors = sensors if sensors is not None else SensorSuite.build()
        camera = world.camera
        self.pose = SimulatedPoseEstimator(camera, avatar.body_id, self.config.pose, self.rng)
        self.gaze = SimulatedGazeEstimator(camera, self.config.gaze, self.gaze_rng)
        self._camera_seq = 0
        self._pad_seq = 0
        self.camera_check = FreshnessCheck("camera frame", self.config.camera_max_age_s)
        period = world.skin.config.period_s
        self.pad_max_age_s = self.config.pad_max_age_s if self.config.pad_max_age_s is not None else 2 * period
        self.pads_problem = ""  # why the last pad reading was (partly) not used

    def poi_pixels(self) -> dict[str, np.ndarray]:
        """The scene's points of interest (those registered in the world) in pixels."""
        names = [n for n in self.config.poi_names if n in self.world.pois]
        if not names:
            return {}
        pixels, _ = self.world.camera.project(np.array([self.world.pois.position(n) for n in names]))
        return {name: px for name, px in zip(names, pixels)}

    def capture(self, frame=None) -> Reading:
        """This instant's camera reading: the frame and the true pose the detectors work from."""
        t = self.world.t
        if frame is None:
            frame = self.world.camera.render(t)
        self._camera_seq += 1
        avatar = self.avatar
        return Reading("camera", self._camera_seq, t, SceneCapture(
            frame, avatar.keypoints_world(), avatar.head_centre(), avatar.gaze_direction()))

    def perceive(self, frame=None, sensor_positions=None) -> PerceptionFrame:
        """This instant's camera frame through the pose and gaze estimators; ``sensor_positions``
        (the pads', this step's; read from the skin when not given) rule out a skeleton far from
        the robot as the user."""
        t = self.world.t
        if not self.config.camera:
            return PerceptionFrame(t, [], NAN2.copy(), NAN2.copy(), self.poi_pixels(), None, refused=NO_CAMERA)
        delivered = self.sensors.push("camera", self.capture(frame), t)
        if delivered is None:  # no frame: nobody seen, no gaze
            return PerceptionFrame(t, [], NAN2.copy(), NAN2.copy(), self.poi_pixels(), None, refused=NO_FRAME)
        scene: SceneCapture = delivered.value
        refused = self.camera_check.refusal(delivered.seq, delivered.capture_t, t)
        if refused:  # a frame seen before or too old tells nothing about now: nobody, no gaze
            return PerceptionFrame(t, [], NAN2.copy(), NAN2.copy(), self.poi_pixels(), None, scene.frame,
                                   camera_seq=delivered.seq, capture_t=delivered.capture_t, refused=refused)
        self.camera_check.used(delivered.seq)
        truth = self.pose.truth(scene.frame, scene.keypoints_world)
        pose = self.sensors.push("pose", Reading("pose", delivered.seq, delivered.capture_t,
                                                 self.pose.detect(scene.frame, truth)), t)
        skeletons = pose.value if pose is not None else []
        face_seen = bool(np.any(truth.visible[list(FACE_KEYPOINTS)]))
        head_px, gaze_px = self.gaze.estimate(scene.head_centre, scene.gaze_direction, face_seen)
        gaze = self.sensors.push("gaze", Reading("gaze", delivered.seq, delivered.capture_t,
                                                 GazeEstimate(head_px, gaze_px)), t)
        if gaze is not None:
            head_px, gaze_px = gaze.value.head_px, gaze.value.gaze_px
        else:
            head_px, gaze_px = NAN2.copy(), NAN2.copy()
        if sensor_positions is None:
            sensor_positions = self.world.skin.sensor_positions()
        return PerceptionFrame(t, skeletons, head_px, gaze_px, self.poi_pixels(), truth, scene.frame,
                               user=select_user(skeletons, sensor_positions=sensor_positions),
                               camera_seq=delivered.seq, capture_t=delivered.capture_t)

    def read_pads(self) -> Reading | None:
        """The pads' held values through the pad chain (None: the reading was lost)."""
        skin = self.world.skin
        self._pad_seq += 1
        capture_t = np.array([skin.last_refresh_t[side] for side in skin.sensor_sides])
        reading = Reading("pads", self._pad_seq, self.world.t,
                          PadValues(skin.values(), tuple(skin.sensor_names), capture_t))
        return self.sensors.push("pads", reading, self.world.t)

    def touch_values(self) -> np.ndarray:
        """The pads as the pipeline gets them: NaN (unknown) for any pad whose reading was lost
        or is older than ``pad_max_age_s``; ``pads_problem`` says why."""
        pads = self.read_pads()
        n = len(self.world.skin.sensor_names)
        if pads is None:
            self.pads_problem = "no pad reading"
            return np.full(n, np.nan)
        stale = older_than(pads.value.capture_t, self.world.t, self.pad_max_age_s)
        self.pads_problem = f"{int(stale.sum())} pads older than {self.pad_max_age_s:.2f} s" if stale.any() else ""
        return np.where(stale, np.nan, pads.value.values)

    def observe(self, frame=None) -> tuple[Observation, PerceptionFrame]:
        """This instant's pipeline observation (and what perception saw to make it; its
        ``user`` is the skeleton the observation's hands come from)."""
        positions = self.world.skin.sensor_positions()  # once a frame: perception and the pipeline
        seen = self.perceive(frame, positions)
        touch = self.touch_values()
        camera = self.world.camera.config
        observation = observation_for_user(seen.t, touch, positions, seen.user,
                                           seen.head_px, seen.gaze_px, seen.poi_px,
                                           image_size_px=(camera.width_px, camera.height_px))
        return observation, seen
