"""The scripted avatar in the cell: grasping and guiding the arm, and a body bump, with real contacts."""
from __future__ import annotations

import math

import numpy as np
import pybullet as p
import pytest

from demo.human.person import ScriptedHuman
from demo.script import Script
from demo.cell.world import World, WorldConfig

GUIDE_PATH = [(0.66, -0.45, 1.30), (0.70, -0.52, 1.27)]  # where the grasped point should go (m)


def _grasp_and_guide_script() -> Script:
    return (Script(seed=2)
            .at(0.0).stand_at((1.15, -0.45), yaw=math.pi).look_at("workpiece")
            .at(0.1).reach("right", "right_wrist", duration=1.0)
            .at(1.2).grasp("right")
            .at(1.4).guide("right", path=GUIDE_PATH, duration=2.5)
            .end_at(4.4))


def _distance_to_polyline(point: np.ndarray, polyline: np.ndarray) -> float:
    best = np.inf
    for a, b in zip(polyline[:-1], polyline[1:]):
        u = np.clip((point - a) @ (b - a) / ((b - a) @ (b - a)), 0.0, 1.0)
        best = min(best, float(np.linalg.norm(point - (a + u * (b - a)))))
    return best


def _run_grasp_and_guide(mode: str):
    world = World(WorldConfig(initial_mode=mode, recolour_pads=False))
    try:
        script = _grasp_and_guide_script()
        human = ScriptedHuman(world, script)
        world.step(int(1.35 / world.dt))
        grasp = human.grasps["right"]
        start = grasp.point_state()[0]
        points, forces, touched, truth = [], [], False, []
        while world.t < script.duration:
            world.step(20)
            points.append(grasp.point_state()[0])
            forces.append(float(np.linalg.norm(human.interaction_force())))
            touched |= bool(np.any(world.skin.values()[:23]))
            truth.append(human.intent(world.t))
        return start, np.array(points), np.array(forces), touched, truth, grasp.config
    finally:
        world.close()


def test_grasp_and_guide_moves_a_compliant_arm_along_the_path():
    start, points, forces, touched, truth, _ = _run_grasp_and_guide("compliant")
    path = np.vstack([start, GUIDE_PATH])
    assert max(_distance_to_polyline(x, path) for x in points) < 0.03
    assert np.linalg.norm(points[-1] - path[-1]) < 0.03
    assert np.linalg.norm(points[-1] - start) > 0.10          # it really moved
    assert touched                                             # the palm on the pad fires it
    assert all(truth)                                          # grasped while watching the work
    assert 0.0 < np.max(forces) < 30.0                         # a light hand guides a compliant arm


def test_a_stiff_arm_resists_the_hand_force_rises_to_its_limit():
    start, points, forces, _, _, spring = _run_grasp_and_guide("stiff")
    compliant_start, compliant_points, *_ = _run_grasp_and_guide("compliant")
    moved = np.max(np.linalg.norm(points - start, axis=1))
    moved_compliant = np.max(np.linalg.norm(compliant_points - compliant_start, axis=1))
    assert moved < moved_compliant / 3
    assert np.max(forces) > 0.9 * spring.saturation_n
    assert np.max(forces) < 1.5 * spring.saturation_n


def test_a_body_bump_presses_through_real_contact_and_fires_a_pad():
    world = World(WorldConfig(initial_mode="stiff", recolour_pads=False))
    try:
        script = (Script(seed=0).at(0.0).stand_at((1.0, -0.38), yaw=math.pi).look_at("screen")
                  .at(0.2).bump("torso", "right_wrist", duration=3.0, force_n=80.0).end_at(3.3))
        human = ScriptedHuman(world, script, build="female_p50")
        forces, touched = [], set()
        while world.t < script.duration:
            world.step(20)
            forces.append(float(np.linalg.norm(human.interaction_force())))
            touched |= set(np.flatnonzero(world.skin.values()).tolist())
            assert not human.intent(world.t)
        assert human.grasp_force() @ human.grasp_force() == 0.0  # only the body touched
        assert 20.0 < max(forces) < 1.5 * 80.0
        assert touched
        assert forces[-1] == 0.0                                 # stepped back
    finally:
        world.close()


def test_script_targets_unknown_to_the_world_are_reported_by_name():
    world = World(WorldConfig(recolour_pads=False))
    try:
        with pytest.raises(ValueError, match="left_elbow_typo"):
            ScriptedHuman(world, Script(0).reach("right", "left_elbow_typo"))
    finally:
        world.close()


def test_walking_arrives_without_overshoot_and_a_release_lets_go():
    world = World(WorldConfig(recolour_pads=False))
    try:
        goal = np.array([1.15, -0.45])
        script = (Script(seed=1).at(0.0).stand_at((1.4, -0.9), yaw=0.8 * math.pi).look_at("workpiece")
                  .walk_to(tuple(goal), yaw=math.pi, speed=0.8)
                  .at(1.6).reach("right", "right_wrist", duration=1.0)
                  .at(2.7).grasp("right")
                  .at(3.0).release("right", duration=0.6)
                  .end_at(3.8))
        human = ScriptedHuman(world, script)
        thigh = human.avatar.link_index("right_thigh")
        start = human.avatar.base_pose()[0][:2]
        swing, beyond = 0.0, -np.inf
        while world.t < 1.6:
            world.step(20)
            swing = max(swing, abs(p.getJointState(human.avatar.body_id, thigh, physicsClientId=world.client)[0]))
            position = human.avatar.base_pose()[0][:2]
            beyond = max(beyond, (position - goal) @ (goal - start) / np.linalg.norm(goal - start))
        position, rotation = human.avatar.base_pose()
        assert np.linalg.norm(position[:2] - goal) < 0.01
        assert abs(math.atan2(rotation[1, 0], rotation[0, 0])) > math.pi - math.radians(2)  # faces -x
        assert beyond < 0.01                     # no overshoot past the goal
        assert swing > 0.15                      # the legs swung while walking
        world.step(int(round((2.9 - world.t) / world.dt)))
        assert "right" in human.grasps and script.intent(world.t)
        world.step(int(round((3.8 - world.t) / world.dt)))
        assert not human.grasps and not script.intent(world.t)
        rest = human.avatar.rest_palm_position("right")
        assert np.linalg.norm(human.avatar.palm_position("right") - rest) < 0.03
    finally:
        world.close()
