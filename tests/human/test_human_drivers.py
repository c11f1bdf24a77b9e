"""The scripted person's parts: motion profiles, palm anchors on the pads, the gaze and hand drivers."""
from __future__ import annotations

import math

import numpy as np
import pybullet as p
import pytest

from demo.cell.robot import Robot
from demo.cell.workcell import ready_q
from demo.cell.world import World, WorldConfig
from demo.human.avatar import Avatar
from demo.human.avatar_ik import rotation_matrix
from demo.human.body_driver import starting_pose
from demo.human.palm_anchor import RobotSurface
from demo.human.person import HumanConfig, ScriptedHuman
from demo.human.profiles import along_polyline, min_jerk, trapezoid, wrap_angle
from demo.script import Script


def test_trapezoid_covers_the_distance_within_its_speed_and_acceleration():
    dt = 1e-3
    for distance, v_max in ((1.0, 0.8), (0.2, 0.8)):  # a trapezoid, then a triangle
        x = np.array([trapezoid(distance, v_max, 1.0, t) for t in np.arange(0.0, 4.0, dt)])
        speed = np.diff(x) / dt
        assert x[0] == 0.0 and x[-1] == pytest.approx(distance)
        assert np.all(speed >= -1e-9) and speed.max() <= v_max + 1e-6
        assert np.abs(np.diff(speed) / dt).max() <= 1.0 + 1e-3
    assert trapezoid(0.2, 0.8, 1.0, 10.0) == pytest.approx(0.2)


def test_min_jerk_polyline_and_angle_wrapping():
    assert (min_jerk(-1.0), min_jerk(0.5), min_jerk(2.0)) == (0.0, 0.5, 1.0)
    corner = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]])
    assert along_polyline(corner, 0.75) == pytest.approx([1.0, 0.5, 0.0])
    assert along_polyline(corner, 1.5) == pytest.approx(corner[-1])
    assert wrap_angle(3 * math.pi / 2) == pytest.approx(-math.pi / 2)
    assert -math.pi <= wrap_angle(math.pi) < math.pi


def test_the_person_starts_where_the_script_first_stands():
    placed = Script(0).at(0.0).stand_at((1.0, -0.4), yaw=3.0).at(1.0).stand_at((2.0, 0.0))
    assert starting_pose(placed, (5.0, 5.0), 0.0) == ((1.0, -0.4), 3.0)
    later = Script(0).at(0.5).stand_at((1.0, -0.4))
    assert starting_pose(later, (5.0, 5.0), 0.0) == ((5.0, 5.0), 0.0)


@pytest.fixture
def robot_and_avatar():
    client = p.connect(p.DIRECT)
    robot = Robot(client)
    robot.reset_q(ready_q(robot.actuated_joint_names))
    avatar = Avatar(client, xy=(1.15, -0.45), yaw=math.pi)
    yield robot, avatar
    p.disconnect(client)


def test_a_palm_anchor_lies_on_the_pad_facing_the_shoulder(robot_and_avatar):
    robot, avatar = robot_and_avatar
    surface = RobotSurface(robot, avatar, palm_gap_m=0.0)
    shoulder = avatar.shoulder_position("right")

    def facing(pad):
        pos, orn = robot.link_pose(pad.link_index)
        return float(rotation_matrix(orn)[:, 2] @ (shoulder - pos) / np.linalg.norm(shoulder - pos))

    pad = max(robot.pads_on("right_wrist"), key=facing)
    pad_pos, pad_orn = robot.link_pose(pad.link_index)
    normal = rotation_matrix(pad_orn)[:, 2]
    anchor = surface.facing_pad("right", "right_wrist", jitter=(0.0, 0.0, 0.0))
    point, anchor_normal = surface.world_pose(anchor)
    assert anchor.link == robot.link_index("right_wrist")
    assert anchor_normal == pytest.approx(normal)
    assert point == pytest.approx(pad_pos + normal * (avatar.dims.hand_radius + pad.thickness_m))
    # the grasp force acts on the pad's surface, under the palm
    surface_point = anchor.local_surface_point
    assert np.linalg.norm(anchor.local_point - surface_point) == pytest.approx(anchor.lift)
    jittered, _ = surface.world_pose(surface.facing_pad("right", "right_wrist", jitter=(0.004, -0.003, 0.005)))
    assert (jittered - point) @ normal == pytest.approx(0.0, abs=1e-6)  # slides along the surface only
    assert np.linalg.norm(jittered - point) > 0.003


def test_a_link_without_pads_gives_the_nearest_bare_surface(robot_and_avatar):
    robot, avatar = robot_and_avatar
    surface = RobotSurface(robot, avatar, palm_gap_m=0.0)
    link = robot.link_index("right_gripper_base")
    anchor = surface.facing_pad("right", "right_gripper_base", jitter=(0.0, 0.0, 0.0))
    assert anchor.link == link and anchor.lift == pytest.approx(avatar.dims.hand_radius)
    assert not robot.is_pad(anchor.link)


def test_look_away_turns_the_head_no_faster_than_its_speed_and_a_glance_hands_back():
    config = HumanConfig()
    with World(WorldConfig(recolour_pads=False)) as world:
        script = (Script(0).at(0.0).stand_at((1.15, -0.45), yaw=math.pi).look_at("workpiece")
                  .at(0.2).look_away(0.7).at(1.2).glance("screen", duration=0.4))
        human = ScriptedHuman(world, script, config=config)
        yaws = []
        while world.t < 2.4:
            world.step(20)
            yaws.append(human.avatar.head_angles()[0])
            if abs(world.t - 1.15) < 1e-6:
                assert yaws[-1] == pytest.approx(0.7, abs=0.01)
            if abs(world.t - 1.5) < 1e-6:
                assert abs(yaws[-1] - 0.7) > 0.2  # glancing at the screen
        assert yaws[-1] == pytest.approx(0.7, abs=0.01)  # the glance gave the gaze back
        # the neck command turns at head_speed; the joint's motor follows it with a little lag
        rates = np.abs(np.diff(yaws)) / (20 * world.dt)
        assert config.head_speed_rad_s * 0.8 < rates.max() <= 1.25 * config.head_speed_rad_s


def test_a_guide_without_a_grasp_is_ignored_with_a_warning():
    with World(WorldConfig(recolour_pads=False)) as world:
        script = (Script(0).at(0.0).stand_at((1.15, -0.45), yaw=math.pi)
                  .at(0.1).guide("right", velocity=(0.0, 0.0, 0.05), duration=0.5))
        human = ScriptedHuman(world, script)
        with pytest.warns(UserWarning, match="without a grasp"):
            world.step(int(round(0.8 / world.dt)))
        assert not human.grasps and not human.grasp_force().any()
        rest = human.avatar.rest_palm_position("right")
        assert np.linalg.norm(human.avatar.palm_position("right") - rest) < 0.03
