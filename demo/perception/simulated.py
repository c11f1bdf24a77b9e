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
from demo.sensors.faults import GazeEstimate, PadValues, SceneCapture
from pipeline.observation import NAN2, Observation
from pipeline.perception_input import observation_for_user, select_user
from pipeline.skeleton import Skeleton

from .gaze import GazeEstimatorConfig, SimulatedGazeEstimator
from .pose import FACE_KEYPOINTS, KeypointTruth, PoseEstimatorConfig, SimulatedPoseEstimator


@dataclass(frozen=True)
class PerceptionConfig:
    pose: PoseEstimatorConfig = field(default_factory=PoseEstimatorConfig)
    gaze: GazeEstimatorConfig = field(default_factory=GazeEstimatorConfig)
    poi_names: tuple[str, ...] = ("tool_tip", "screen", "workpiece")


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


class Perception:
    """Perception on one avatar in a ``demo.cell.world.World``.

    ``perceive()`` captures the camera (or takes a frame already rendered) and returns a
    :class:`PerceptionFrame`; ``observe()`` adds the pads and returns the pipeline's
    :class:`Observation` next to it. ``sensors``: the sensor layer's chains (faults), none by
    default.
    """

    def __init__(self, world, avatar, config: PerceptionConfig | None = None,
                 rng: np.random.Generator | None = None, sensors: SensorSuite | None = None):
        self.world, self.avatar = world, avatar
        self.config = config or PerceptionConfig()
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self.sensors = sensors if sensors is not None else SensorSuite.build()
        camera = world.camera
        self.pose = SimulatedPoseEstimator(camera, avatar.body_id, self.config.pose, self.rng)
        self.gaze = SimulatedGazeEstimator(camera, self.config.gaze, self.rng)
        self._camera_seq = 0
        self._pad_seq = 0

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

    def perceive(self, frame=None) -> PerceptionFrame:
        t = self.world.t
        delivered = self.sensors.push("camera", self.capture(frame), t)
        if delivered is None:  # no frame: nobody seen, no gaze
            return PerceptionFrame(t, [], NAN2.copy(), NAN2.copy(), self.poi_pixels(), None)
        scene: SceneCapture = delivered.value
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
        return PerceptionFrame(t, skeletons, head_px, gaze_px, self.poi_pixels(), truth, scene.frame,
                               user=select_user(skeletons), camera_seq=delivered.seq,
                               capture_t=delivered.capture_t)

    def read_pads(self) -> Reading | None:
        """The pads' held values through the pad chain (None: the reading was lost)."""
        skin = self.world.skin
        self._pad_seq += 1
        reading = Reading("pads", self._pad_seq, self.world.t, PadValues(skin.values(), tuple(skin.sensor_names)))
        return self.sensors.push("pads", reading, self.world.t)

    def observe(self, frame=None) -> tuple[Observation, PerceptionFrame]:
        """This instant's pipeline observation (and what perception saw to make it; its
        ``user`` is the skeleton the observation's hands come from)."""
        seen = self.perceive(frame)
        skin = self.world.skin
        pads = self.read_pads()
        touch = pads.value.values if pads is not None else np.full(len(skin.sensor_names), np.nan)
        observation = observation_for_user(seen.t, touch, skin.sensor_positions(), seen.user,
                                           seen.head_px, seen.gaze_px, seen.poi_px)
        return observation, seen
