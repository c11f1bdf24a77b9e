"""Simulated gaze and the observation record that perception hands to the pipeline."""
from __future__ import annotations

import math

import numpy as np
import pytest

from demo.human.person import ScriptedHuman
from demo.perception.gaze import GazeEstimatorConfig, SimulatedGazeEstimator
from demo.perception.simulated import Perception
from demo.script import Script
from demo.cell.world import World, WorldConfig
from pipeline.features import FeatureExtractor, FrameFeatures, gaze_angle_rad
from pipeline.observation import LEFT_HAND_POI, RIGHT_HAND_POI, Observation


@pytest.fixture(scope="module")
def watched_then_distracted():
    """A user holding the robot's wrist: eyes on the screen for 2 s, then looking away for 2 s.
    Yields the perception frames and observations, sampled at 10 Hz."""
    world = World(WorldConfig(recolour_pads=False, initial_mode="compliant"))
    script = (Script(seed=4).at(0.0).stand_at((1.15, -0.45), yaw=math.pi).look_at("screen")
              .at(0.1).reach("right", "right_wrist", duration=1.0)
              .at(1.2).grasp("right")
              .at(3.5).look_away("left")
              .end_at(5.5))
    human = ScriptedHuman(world, script)
    perception = Perception(world, human.avatar, rng=np.random.default_rng(5))
    world.step(1500)
    samples = []
    while world.t < script.duration - 1e-9:
        world.step(100)
        samples.append((script.attending(world.t), *perception.observe()))
    yield world, samples
    world.close()


def _angles_to(samples, poi, attending):
    """Gaze angles (deg) to ``poi`` in the frames where the script says ``attending``; NaN = no estimate."""
    return np.array([math.degrees(gaze_angle_rad(obs.head_px, obs.gaze_px, obs.poi_px[poi]))
                     for was_attending, obs, _ in samples if was_attending == attending])


def test_gaze_points_at_the_poi_being_watched_and_away_when_distracted(watched_then_distracted):
    _, samples = watched_then_distracted
    watching = _angles_to(samples, "screen", attending=True)
    distracted = _angles_to(samples, "screen", attending=False)
    assert watching.size >= 15 and distracted.size >= 15
    watching = watching[6:]  # from 0.6 s on: the head has turned
    assert np.all(np.isfinite(watching))
    assert np.median(watching) < 10.0
    # looking away: either a large angle or no estimate at all (the face turned from the camera)
    assert np.median(np.nan_to_num(distracted[5:], nan=180.0)) > 45.0


def test_gaze_noise_grows_as_the_face_turns_away_and_is_absent_from_behind():
    class FixedCamera:  # 200 px focal length, looking along world +x from the origin
        T_world_camera = np.array([[0, 0, 1, 0], [-1, 0, 0, 0], [0, -1, 0, 0], [0, 0, 0, 1]], dtype=float)

        def project(self, points):
            cam = (points - self.T_world_camera[:3, 3]) @ self.T_world_camera[:3, :3]
            return cam[:, :2] / cam[:, 2:3] * 200.0 + 160.0, cam[:, 2]

    config = GazeEstimatorConfig()
    head = np.array([3.0, 0.0, 0.0])
    errors = {}
    for face_angle_deg in (20.0, 80.0):
        a = math.radians(180.0 - face_angle_deg)      # gaze turned this far from the camera
        gaze = np.array([math.cos(a), math.sin(a), 0.0])
        estimator = SimulatedGazeEstimator(FixedCamera(), config, np.random.default_rng(0))
        truth_h, truth_g = estimator.camera.project(np.vstack([head, head + 0.3 * gaze]))[0]
        true_dir = truth_g - truth_h
        angles = []
        for _ in range(400):
            h, g = estimator.estimate(head, gaze, face_seen=True)
            d = g - h
            angles.append(math.degrees(math.atan2(true_dir[0] * d[1] - true_dir[1] * d[0], true_dir @ d)))
        errors[face_angle_deg] = np.std(angles)
    assert errors[20.0] < errors[80.0]
    assert errors[20.0] == pytest.approx(config.noise_deg(math.radians(20.0)), rel=0.2)
    behind = SimulatedGazeEstimator(FixedCamera(), config, np.random.default_rng(0))
    assert np.all(np.isnan(behind.estimate(head, np.array([1.0, 0.0, 0.0]), face_seen=True)[1]))
    assert np.all(np.isnan(behind.estimate(head, np.array([-1.0, 0.0, 0.0]), face_seen=False)[0]))


def test_the_observation_is_the_pipelines_own_record_and_feeds_its_features(watched_then_distracted):
    world, samples = watched_then_distracted
    extractor = FeatureExtractor()
    touched_frames = 0
    for _, obs, seen in samples:
        assert type(obs) is Observation
        assert obs.touch.shape == (46,) and obs.sensor_positions.shape == (46, 3)
        assert set(obs.poi_px) == {"tool_tip", "screen", "workpiece", LEFT_HAND_POI, RIGHT_HAND_POI}
        assert seen.camera_frame is not None and seen.truth.points.shape == (25, 3)
        features = extractor.update(obs)
        assert isinstance(features, FrameFeatures)
        touched_frames += bool(np.any(obs.touch))
    assert touched_frames >= len(samples) // 2   # the grasped wrist's pad fires
