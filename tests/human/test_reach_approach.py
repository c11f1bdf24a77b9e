"""A reach onto the robot comes in along the surface's normal: a straight line from the hand's
start swept the forearm across the other arm's gripper on a reach across the body, and the palm
stalled there, 18 cm short of its pad (sweep episode 1 of seed 0, at the sweep's 250 Hz)."""
from __future__ import annotations

import warnings

from demo.case import CaseConfig
from demo.env import CellEnv
from demo.safety import Case
from demo.sweep.episodes import draw_episode


def test_a_reach_across_the_body_lands_on_its_pad_at_250_hz():
    episode = draw_episode(0, 1, 20.0)
    config = CaseConfig(case=Case.SAFETY_OFF, seed=episode.seed, physics_hz=250.0, pipeline_hz=4.0, video=None,
                        progress=False)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        with CellEnv(episode.plan.scenario("reach_across"), config) as env:
            env.reset()
            touched = False
            while env.world.t < 4.0:
                _, _, _, _, info = env.step()
                touched |= 2.9 < info["record"].t and info["record"].gamma == 1.0
            misses = [m for m in env.human.reach_misses if m.robot_link == "left_upper_forearm"]
    assert "right hand on left_upper_forearm" in episode.plan.segments[0].detail  # across the body
    assert all(m.miss_m < 0.05 for m in misses), misses
    assert touched  # the pad under the palm reads the grasp
