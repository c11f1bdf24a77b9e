"""The scripting API's timeline and its ground truth (pure Python, no simulation)."""
from __future__ import annotations

import math

import pytest

from demo.script import Glance, LookAt, Reach, Script


def storyboard(seed: int = 0) -> Script:
    """The paper's Case 1 storyboard, as a scenario would write it."""
    return (Script(seed)
            .at(0.0).stand_at((1.15, -0.5), yaw=math.pi).look_at("workpiece").mark("A")
            .at(1.0).reach("right", "right_wrist", duration=1.0)
            .at(2.0).grasp("right").mark("B")
            .at(2.5).guide("right", path=[(0.66, -0.45, 1.31)], duration=5.0).mark("C")
            .at(3.1).glance("screen", duration=0.4)
            .at(8.0).look_away("left").guide("right", toward="workpiece", speed=0.03).mark("D")
            .at(12.0).look_at("tool_tip").mark("E")
            .at(15.0).release("right")
            .end_at(16.0))


def test_intent_follows_the_storyboard():
    script = storyboard()
    expected = {
        0.5: False,   # A: standing, no touch
        1.5: False,   # reaching: no contact yet
        2.2: True,    # B: grasped while watching the workpiece
        3.2: True,    # a glance at the screen is still attention to the task
        5.0: True,    # C: guiding
        9.0: False,   # D: looks away but keeps pushing
        12.5: True,   # E: attention back on the tool
        15.5: False,  # released
    }
    assert {t: script.intent(t) for t in expected} == expected
    assert [label for _, label in script.events()] == ["A", "B", "C", "D", "E"]
    assert script.event_time("D") == 8.0 and script.duration == 16.0


def test_glance_ends_by_itself_and_hands_the_gaze_back():
    script = storyboard()
    assert isinstance(script.action_at("gaze", 3.3), Glance)
    assert script.gaze_target(3.3) == "screen"
    assert script.gaze_target(3.6) == "workpiece"
    assert script.gaze_target(9.0) is None and not script.attending(9.0)


def test_non_hand_contact_and_untracked_gaze_targets_are_unintentional():
    script = (Script(1).at(0.0).look_at("workpiece").reach("right", "right_wrist").at(1.0).grasp("right")
              .at(2.0).bump("torso", "right_upper_elbow", duration=1.0)
              .at(4.0).look_at((0.0, 0.0, 2.0)))
    assert script.intent(1.5)
    assert not script.intent(2.5) and script.bumping(2.5)  # a body bump while holding
    assert script.intent(3.5)                               # the bump is over
    assert not script.intent(4.5)                           # eyes on a point that is not a task POI
    custom = Script(1, task_pois=("screen",)).look_at("workpiece").grasp("left")
    assert not custom.intent(0.1)


def test_same_seed_same_script_different_seed_different_details():
    a, b, c = storyboard(7), storyboard(7), storyboard(8)
    assert a.actions == b.actions
    reach_a = next(x for x in a.actions if isinstance(x, Reach))
    reach_c = next(x for x in c.actions if isinstance(x, Reach))
    assert reach_a.jitter != reach_c.jitter
    assert [type(x) for x in a.actions] == [type(x) for x in c.actions]
    quiet = next(x for x in Script(7, variability=0.0).look_at("screen").actions if isinstance(x, LookAt))
    assert quiet.offset == (0.0, 0.0)


@pytest.mark.parametrize("build, message", [
    (lambda s: s.reach("middle", "right_wrist"), "hand"),
    (lambda s: s.guide("right", duration=2.0), "exactly one"),
    (lambda s: s.guide("right", path=[(0, 0, 1)], velocity=(0, 0, 1)), "exactly one"),
    (lambda s: s.look_away("sideways"), "look_away"),
    (lambda s: s.at(-1.0), "time"),
    (lambda s: s.reach("right", (1.0, 2.0)), "3D point"),
    (lambda s: s.glance("screen", duration=0.0), "glance duration"),
])
def test_bad_actions_fail_with_a_clear_message(build, message):
    with pytest.raises(ValueError, match=message):
        build(Script(0))
