"""Letting go without striking the arm, and reaches that get to their pad for every build (or say so)."""
from __future__ import annotations

import math

import numpy as np
import pybullet as p
import pytest

from demo.case import CaseConfig
from demo.cell.world import World, WorldConfig
from demo.env import CellEnv
from demo.human.builds import BUILDS
from demo.human.person import ScriptedHuman
from demo.scenarios import Scenario, load
from demo.script import Grasp, Reach, Script, StandAt

RELEASE_AT, RELEASE_S = 3.0, 0.8


def _guide_and_release(seed: int) -> Script:
    # out and back: the compliant arm's own spring (toward where it was when it went compliant)
    # then has nothing to pull back, so any drift after the release is the release's doing
    return (Script(seed).at(0.0).stand_at((1.2, -0.3), yaw=math.radians(-171)).look_at("workpiece")
            .at(0.3).reach("right", "right_wrist", duration=1.0)
            .at(1.4).grasp("right")
            .at(1.6).guide("right", velocity=(0.03, 0.0, 0.0), duration=0.6)
            .at(2.2).guide("right", velocity=(-0.03, 0.0, 0.0), duration=0.6)
            .at(RELEASE_AT).release("right", duration=RELEASE_S)
            .end_at(RELEASE_AT + RELEASE_S + 1.2))


def test_a_release_lets_go_without_striking_the_compliant_arm():
    scenario = Scenario("release", "Guide a little, let go", _guide_and_release, build="male_p50")
    with CellEnv(scenario, CaseConfig(video=None, progress=False)) as env:
        env.reset()
        avatar, robot = env.human.avatar.body_id, env.world.robot.body_id
        log = []  # (t, hand-robot normal force (N), tool tip, grip) before every physics step

        def measure(world):
            contacts = p.getContactPoints(avatar, robot, physicsClientId=world.client)
            grasp = env.human.grasps.get("right")
            log.append((world.t, sum(c[9] for c in contacts), world.pois.position("tool_tip"),
                        grasp.grip if grasp else 0.0))

        env.world.add_pre_step_hook(measure)
        terminated = False
        while not terminated:
            _, _, terminated, _, _ = env.step(compliant=True)  # the arm yields all along
        assert not env.human.reach_misses
    t = np.array([row[0] for row in log])
    force = np.array([row[1] for row in log])
    tool = np.array([row[2] for row in log])
    grip = np.array([row[3] for row in log])
    releasing = (t >= RELEASE_AT) & (t <= RELEASE_AT + RELEASE_S)
    assert force[releasing].max() < 20.0
    end = np.searchsorted(t, RELEASE_AT + RELEASE_S)
    assert np.linalg.norm(tool[np.searchsorted(t, RELEASE_AT + RELEASE_S + 1.0)] - tool[end]) < 0.01
    assert np.abs(tool[releasing] - tool[releasing][0]).max() < 0.01
    # the grip loosens over the release's first half rather than vanishing at its start
    during = grip[releasing]
    assert during[0] == 1.0 and during[-1] == 0.0 and np.all(np.diff(during) <= 1e-12)
    assert 0.3 * RELEASE_S < (t[releasing][np.argmax(during == 0.0)] - RELEASE_AT) <= 0.6 * RELEASE_S


def _reach_and_grasp_of(scenario_name: str) -> Script:
    """The scenario's own stance, reach and grasp, and nothing else."""
    actions = load(scenario_name).script(0).actions
    stand = next(a for a in actions if isinstance(a, StandAt))
    reach = next(a for a in actions if isinstance(a, Reach))
    grasp = next(a for a in actions if isinstance(a, Grasp))
    return (Script(0).at(stand.t).stand_at(stand.xy, yaw=stand.yaw).look_at("tool_tip")
            .at(reach.t).reach(reach.hand, reach.target, duration=reach.duration)
            .at(grasp.t).grasp(grasp.hand).end_at(grasp.t + 0.4))


@pytest.mark.parametrize("build", list(BUILDS))
def test_every_build_reaches_the_scenario_pad(build):
    script = _reach_and_grasp_of("distracted_guidance")
    with World(WorldConfig(recolour_pads=False)) as world:
        human = ScriptedHuman(world, script, build=build)
        world.step(int(round(script.duration / world.dt)))
        assert human.reach_misses == []
        assert world.skin.values()[world.skin.sensor_names.index("right_wrist_19_sensor")] == 1.0


def test_a_reach_out_of_reach_is_recorded_and_warned_of():
    script = (Script(0).at(0.0).stand_at((1.9, -0.3), yaw=math.pi).look_at("tool_tip")
              .at(0.1).reach("right", "right_wrist", duration=0.8)
              .at(1.3).grasp("right").end_at(1.4))
    with World(WorldConfig(recolour_pads=False)) as world:
        human = ScriptedHuman(world, script, build="female_p05")
        with pytest.warns(UserWarning, match="mm from where it should lie on the pad"):
            world.step(int(round(script.duration / world.dt)))
        misses = human.reach_misses
    assert [m.kind for m in misses] == ["reach", "grasp"]
    reach = misses[0]
    assert reach.t == pytest.approx(1.1) and reach.hand == "right" and reach.robot_link == "right_wrist"
    assert reach.miss_m > 0.1  # the person stepped in as far as they would (0.4 m), still short
    assert reach.to_dict() == {"t": reach.t, "kind": "reach", "hand": "right", "robot_link": "right_wrist",
                               "miss_m": reach.miss_m}
    with pytest.raises(AttributeError):
        reach.miss_m = 0.0  # frozen: a record


def test_a_short_person_steps_in_for_a_far_pad_and_back_after_letting_go():
    script = (Script(0).at(0.0).stand_at((1.2, -0.3), yaw=math.radians(-171)).look_at("tool_tip")
              .at(0.3).reach("right", "right_wrist", duration=1.0)
              .at(1.4).grasp("right").at(1.6).release("right", duration=0.6).end_at(3.0))
    with World(WorldConfig(recolour_pads=False)) as world:
        human = ScriptedHuman(world, script, build="female_p05")
        world.step(int(round(1.4 / world.dt)))
        stepped = np.linalg.norm(human.avatar.base_pose()[0][:2] - np.array([1.2, -0.3]))
        world.step(int(round((script.duration - world.t) / world.dt)))
        assert human.reach_misses == []
        assert 0.02 < stepped < 0.1
        assert np.linalg.norm(human.avatar.base_pose()[0][:2] - np.array([1.2, -0.3])) < 0.005


def test_a_bump_that_never_touches_the_robot_is_recorded_and_warned_of():
    # a student's bump from a standing spot 1.9 m away: 0 N throughout, and numbers_valid said true
    far = (Script(0).at(0.0).stand_at((1.9, -0.3), yaw=math.pi).look_at("tool_tip")
           .at(0.1).bump("torso", "right_wrist", duration=1.5).end_at(2.0))
    near = load("body_collision").script(0)  # its bump presses on the arm
    with World(WorldConfig(physics_hz=250.0, recolour_pads=False)) as world:
        human = ScriptedHuman(world, far, build="male_p50")
        with pytest.warns(UserWarning, match="never touched the robot"):
            world.step(int(round(far.duration / world.dt)))
        (miss,) = human.reach_misses
    assert (miss.kind, miss.hand, miss.robot_link) == ("bump", "torso", "right_wrist") and miss.miss_m > 0.3
    with World(WorldConfig(physics_hz=250.0, recolour_pads=False)) as world:
        human = ScriptedHuman(world, near, build="male_p50")
        world.step(int(round(near.duration / world.dt)))
        assert [m for m in human.reach_misses if m.kind == "bump"] == []


def test_a_bump_that_presses_another_link_than_its_own_is_recorded():
    # the largest build's torso meets the lower forearm first: 60 N, no pad of the wrist reads
    # it, and the case's numbers said valid (Case 2 "never yielded" because nothing was felt)
    script = load("body_collision").script(0)
    with World(WorldConfig(physics_hz=250.0, recolour_pads=False)) as world:
        human = ScriptedHuman(world, script, build="male_p95")
        with pytest.warns(UserWarning, match="no pad of 'right_wrist' felt it"):
            world.step(int(round(script.duration / world.dt)))
        (miss,) = [m for m in human.reach_misses if m.kind == "bump"]
    assert miss.robot_link == "right_wrist" and miss.miss_m > 0.005


def test_a_guide_without_a_grasp_is_no_intent_and_a_link_target_must_be_a_link():
    script = (Script(0).at(0.0).stand_at((1.2, -0.3), yaw=math.pi).look_at("tool_tip")
              .at(0.5).reach("right", "right_wrist", duration=1.2)
              .at(2.5).guide("right", velocity=(0.0, 0.0, 0.02), duration=3.0).end_at(6.0))
    assert not script.intent(3.0)  # the hand ignores such a guide: nothing is held
    held = (Script(0).at(0.0).stand_at((1.2, -0.3), yaw=math.pi).look_at("tool_tip")
            .at(0.5).reach("right", "right_wrist", duration=1.2).at(1.8).grasp("right")
            .at(2.5).guide("right", velocity=(0.0, 0.0, 0.02), duration=3.0).end_at(6.0))
    assert held.intent(3.0) and held.intent(2.0)
    for bad in (Script(0).at(0.0).stand_at((1.0, -0.38), yaw=math.pi).bump("torso", "workpiece").end_at(3.0),
                Script(0).at(0.0).stand_at((1.2, -0.3)).reach("right", "right_wrist")
                .at(1.2).grasp("right", "workpiece").end_at(3.0)):
        with World(WorldConfig(physics_hz=250.0, recolour_pads=False)) as world:
            with pytest.raises(ValueError, match="'workpiece' is not a robot link"):
                ScriptedHuman(world, bad, build="male_p50")
    with pytest.raises(ValueError, match="rest_elbow hand must be"):
        Script(0).rest_elbow("middle", "right_wrist")
    with pytest.raises(ValueError, match="Script.after: dt"):
        Script(0).after("x")
