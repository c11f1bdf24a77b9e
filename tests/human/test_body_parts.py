"""Touches without a hand: elbows, forearms and the pelvis pressed into a link fire its pad, and are
unintentional whatever the gaze; an elbow rests on a link lightly."""
from __future__ import annotations

import math

import numpy as np
import pybullet as p
import pytest

from demo.cell.world import World, WorldConfig
from demo.human.avatar_ik import ArmGeometry, solve_palm
from demo.human.body_parts import BodyPart, arm_posture, body_part
from demo.human.builds import BodyDimensions
from demo.human.person import ScriptedHuman
from demo.script import Bump, Script

# A right arm brought down (s1, e1, w1 from the ready pose) puts a wrist pad at hip height.
LOW_WRIST = {"right_s1": 0.75, "right_e1": 0.65, "right_w1": -1.0}
BUMP_S = 5.0


def _press(part: str, xy, yaw_deg: float, build: str, pad: str, rest: bool = False, low_wrist: bool = False):
    """Press ``part`` into right_wrist while watching the workpiece (a hand grasping the whole time
    would not make it intentional either); returns what the pad, the contacts and the truth said."""
    script = Script(0).at(0.0).stand_at(xy, yaw=math.radians(yaw_deg)).look_at("workpiece").at(0.2)
    if rest:
        script.rest_elbow(part, "right_wrist", duration=BUMP_S)
    else:
        script.bump(part, "right_wrist", duration=BUMP_S, force_n=40.0)
    script.end_at(BUMP_S + 0.8)
    with World(WorldConfig(recolour_pads=False)) as world:
        if low_wrist:
            q = world.ready_q
            for name, value in LOW_WRIST.items():
                q[world.robot.actuated_joint_names.index(name)] = value
            world.robot.reset_q(q)
            world.controller.reset(q)
        human = ScriptedHuman(world, script, build=build)
        bump = script.actions[-1]
        link = body_part(bump.part, human.avatar.link_names).link
        pressed_until = bump.t + bump.pressing_s
        row = world.skin.sensor_names.index(pad)
        readings, pressing_links, forces = [], set(), []
        while world.t < script.duration:
            world.step(20)
            assert not script.intent(world.t) and script.attending(world.t)
            if pressed_until - 0.79 < world.t <= pressed_until:  # the press's last two pad readings
                readings.append(world.skin.values()[row])
                forces.append(float(np.linalg.norm(human.contact_force)))
                for c in p.getContactPoints(human.avatar.body_id, world.robot.body_id, physicsClientId=world.client):
                    pressing_links.add(human.avatar.link_names[c[3] + 1])
        touched_after = world.skin.sense_now([row])[0]
        return readings, link, pressing_links, forces, touched_after


@pytest.mark.parametrize("part, xy, yaw_deg, build, low_wrist", [
    ("right_elbow", (1.15, -0.38), -90.0, "female_p05", False),    # side-on, elbow raised to the pad
    ("left_elbow", (1.15, -0.38), 90.0, "male_p95", False),
    ("right_forearm", (1.2, -0.38), 180.0, "male_p95", False),     # facing the link, forearm across
    ("left_forearm", (1.2, -0.38), 180.0, "female_p05", False),
    ("pelvis", (0.95, -0.84), 180.0, "male_p50", True),            # the hips, against a lowered wrist
])
def test_a_part_pressed_into_a_link_fires_the_pad_under_it(part, xy, yaw_deg, build, low_wrist):
    pad = "right_wrist_16_sensor" if low_wrist else "right_wrist_19_sensor"
    readings, link, pressing, forces, after = _press(part, xy, yaw_deg, build, pad, low_wrist=low_wrist)
    assert readings and all(r == 1.0 for r in readings)
    assert link in pressing
    assert 20.0 < max(forces) < 60.0
    assert after == 0.0  # stepped back


def test_an_elbow_rests_on_a_link_lightly_and_steadily():
    readings, link, pressing, forces, after = _press("right", (1.15, -0.38), -90.0, "male_p50",
                                                     "right_wrist_19_sensor", rest=True)
    assert link == "right_upper_arm" and link in pressing
    assert all(r == 1.0 for r in readings)
    assert 10.0 < min(forces) and max(forces) < 20.0  # about its 15 N, without chattering
    assert after == 0.0


def test_rest_elbow_is_a_light_long_bump_and_unintentional_even_while_holding():
    script = (Script(0).at(0.0).look_at("workpiece").reach("right", "right_wrist").at(1.0).grasp("right")
              .at(2.0).rest_elbow("left", "right_upper_forearm", duration=5.0))
    rest = script.actions[-1]
    assert isinstance(rest, Bump) and rest.part == "left_elbow" and rest.force_n == 15.0
    assert rest.pressing_s == pytest.approx(4.2)                       # steps back over its last 0.8 s
    assert script.intent(1.5) and not script.intent(3.0) and script.bumping(6.9)
    assert script.intent(7.1)
    assert Bump(0.0, duration=2.0).pressing_s == pytest.approx(1.2)   # a plain bump: 60 % of it
    with pytest.raises(ValueError, match="hand"):
        Script(0).rest_elbow("middle", "right_wrist")


def test_body_parts_name_links_and_arm_places():
    names = ["pelvis", "torso", "right_upper_arm", "right_lower_arm", "left_upper_arm", "left_lower_arm"]
    assert body_part("torso", names).posture is None
    assert body_part("right_elbow", names).link == "right_upper_arm"
    assert body_part("left_forearm", names) == BodyPart("left_forearm", "left_lower_arm", "left", "forearm_across")
    with pytest.raises(ValueError, match="no body part 'knee'"):
        body_part("knee", names)


@pytest.mark.parametrize("name", ["right_elbow", "left_forearm"])
def test_an_arm_posture_puts_its_part_at_the_asked_height(name):
    d = BodyDimensions.from_build("male_p50")
    sign = -1.0 if name.startswith("right") else 1.0
    arm = ArmGeometry(np.array([0.0, sign * d.shoulder_half_width, d.shoulder_height - d.hip_height]),
                      d.upper_arm, d.forearm, 0.45 * d.hand, 2.5, 1.2)
    height = d.shoulder_height - d.hip_height - 0.1
    posture = arm_posture(body_part(name, []), arm, height, d.torso_half_depth + d.forearm_radius)
    solution = solve_palm(arm, posture.palm, posture.elbow_hint)
    elbow = arm.shoulder + solution.shoulder @ np.array([0.0, 0.0, -arm.upper])
    assert solution.residual < 1e-9
    assert elbow == pytest.approx(arm.shoulder + posture.elbow_hint)
    assert posture.part[2] == pytest.approx(height)
    if name.endswith("elbow"):
        assert sign * elbow[1] > sign * arm.shoulder[1] + 0.2    # out to the side
    else:
        assert posture.part[0] > d.torso_half_depth + d.forearm_radius  # in front of the chest
