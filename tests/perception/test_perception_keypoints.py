"""Simulated OpenPose: depth lookup, occlusion onto the robot's surface, spurious skeletons."""
from __future__ import annotations

import math

import numpy as np
import pybullet as p
import pytest

from demo.human.person import ScriptedHuman
from demo.perception.pose import PoseEstimatorConfig, limb_hops_to_visible, median_depth
from demo.perception.simulated import Perception, PerceptionConfig
from demo.script import Script
from demo.cell.world import World, WorldConfig
from pipeline.perception_input import build_observation, select_user
from pipeline.skeleton import KEYPOINT_INDEX, is_plausible

WRIST = KEYPOINT_INDEX["right_wrist"]


def test_median_depth_takes_the_pixel_and_its_four_neighbours():
    depth = np.full((5, 6), 2.0, dtype=np.float32)
    depth[2, 3] = 9.0                      # one outlier under the pixel itself
    depth[1, 3] = depth[3, 3] = 1.0        # two of its neighbours nearer
    got = median_depth(depth, np.array([[3.0, 2.0], [0.2, 0.1], [np.nan, 1.0], [10.0, 1.0]]))
    assert got[0] == pytest.approx(2.0)    # median of 9, 1, 1, 2, 2
    assert got[1] == pytest.approx(2.0)    # at the border the neighbours are clamped inside
    assert np.isnan(got[2]) and np.isnan(got[3])


def test_hidden_keypoints_are_counted_in_limbs_from_the_visible_ones():
    visible = np.zeros(25, dtype=bool)
    visible[KEYPOINT_INDEX["right_shoulder"]] = True
    hops = limb_hops_to_visible(visible)
    assert hops[KEYPOINT_INDEX["right_elbow"]] == 1 and hops[WRIST] == 2
    assert hops[KEYPOINT_INDEX["right_ankle"]] > 2


def _world_with_hand_under_the_arm():
    """The right palm placed below the robot's upper forearm, on the camera's line of sight
    through that link, so the link hides the wrist from the camera."""
    world = World(WorldConfig(recolour_pads=False))
    camera_position = world.camera.T_world_camera[:3, 3]
    top_of_link = world.robot.link_position("right_upper_forearm_11_sensor")
    ray = (top_of_link - camera_position) / np.linalg.norm(top_of_link - camera_position)
    hidden_point = top_of_link + 0.22 * ray
    script = (Script(0, variability=0.0).at(0.0).stand_at((1.1, -0.45), yaw=math.pi).look_at("workpiece")
              .at(0.1).reach("right", tuple(hidden_point), duration=1.0).end_at(1.5))
    human = ScriptedHuman(world, script)
    world.step(1400)
    return world, human


def test_an_occluded_wrist_jumps_onto_the_robot_surface():
    world, human = _world_with_hand_under_the_arm()
    try:
        certain = PoseEstimatorConfig(occluded_detection=1.0, keypoint_dropout=0.0, person_dropout=0.0,
                                      spurious_rate=0.0)
        perception = Perception(world, human.avatar, PerceptionConfig(pose=certain), np.random.default_rng(1))
        seen = perception.perceive()
        truth = seen.truth
        assert not truth.visible[WRIST]
        u, v = np.rint(truth.pixels[WRIST]).astype(int)
        assert seen.camera_frame.seg_body[v, u] == world.robot.body_id   # hidden by the robot
        reported = seen.skeletons[0].points[WRIST]
        jump = reported - truth.points[WRIST]
        assert np.linalg.norm(jump) > 0.15 and jump[2] > 0.1            # lifted up onto the arm
        probe = p.createCollisionShape(p.GEOM_SPHERE, radius=1e-3, physicsClientId=world.client)
        closest = p.getClosestPoints(world.robot.body_id, -1, 0.5, collisionShapeB=probe,
                                     collisionShapePositionB=reported.tolist(), physicsClientId=world.client)
        assert min(c[8] for c in closest) < 0.02                         # on the robot's surface
        # the pipeline takes it as the hand, as the real robot would
        obs = build_observation(world.t, world.skin.values(), world.skin.sensor_positions(), seen.skeletons)
        assert np.allclose(obs.hand_right, reported)
    finally:
        world.close()


def test_spurious_skeletons_are_small_and_dropped_by_the_pipeline():
    world, human = _world_with_hand_under_the_arm()
    try:
        ghosts = PoseEstimatorConfig(spurious_rate=3.0, person_dropout=0.0)
        perception = Perception(world, human.avatar, PerceptionConfig(pose=ghosts), np.random.default_rng(2))
        n_spurious = 0
        for _ in range(8):
            world.step(50)
            seen = perception.perceive()
            user, *spurious = seen.skeletons
            n_spurious += len(spurious)
            assert is_plausible(user)
            assert not any(is_plausible(s) for s in spurious)
            assert select_user(seen.skeletons) is user
        assert n_spurious >= 10
    finally:
        world.close()
