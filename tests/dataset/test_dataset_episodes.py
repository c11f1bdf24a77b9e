"""Random interaction episodes (issue 5): plans are seeded data, varied, and their scripts mean
what the paper's labels mean. No physics here except one world to check the pad table."""
from __future__ import annotations

import re
from collections import defaultdict

import numpy as np
import pytest

from demo.human.builds import BUILDS
from demo.dataset.generation import GenerationConfig, episode_specs
from demo.dataset.planner import (KINDS, READY_PAD_CENTRES_M, TASK_POIS, EpisodeConfig, EpisodeMix,
                                  plan_episode)
from demo.script import Grasp, Guide, LookAt, Reach


def _plans(n: int, config: EpisodeConfig | None = None):
    return [plan_episode(np.random.default_rng(seed), config) for seed in range(n)]


def test_same_generator_seed_same_plan_and_script():
    a, b = (plan_episode(np.random.default_rng(11)) for _ in range(2))
    assert a == b
    assert a.script(5).actions == b.script(5).actions
    assert a != plan_episode(np.random.default_rng(12))


def test_episode_i_does_not_depend_on_how_many_follow():
    short = episode_specs(GenerationConfig(episodes=2, seed=4))
    longer = episode_specs(GenerationConfig(episodes=6, seed=4))
    assert [(s.name, s.seed, s.plan) for s in short] == [(s.name, s.seed, s.plan) for s in longer[:2]]
    assert len({s.seed for s in longer}) == 6


def test_plans_cover_every_kind_build_and_both_arms():
    plans = _plans(40)
    kinds = {s.kind for p in plans for s in p.segments}
    assert kinds == set(KINDS)
    assert len({p.build for p in plans}) >= 4
    links = {c.args[1] for p in plans for c in p.calls if c.method == "reach" and isinstance(c.args[1], str)}
    assert any(l.startswith("left_") for l in links) and any(l.startswith("right_") for l in links)
    for plan in plans:
        assert plan.build in BUILDS
        assert all(0.0 <= c.t < plan.duration_s for c in plan.calls)
        assert plan.script(0).duration == plan.duration_s


def test_a_mix_with_one_kind_gives_only_that_kind():
    only_bumps = EpisodeConfig(mix=EpisodeMix(guide=0, distracted=0, blind=0, other_hand=0, brush=0, bump=1))
    assert {s.kind for p in _plans(5, only_bumps) for s in p.segments} == {"bump"}


def test_intent_follows_attention_on_the_task_and_the_grasping_hand():
    """Guiding while watching the held link is intentional; watching the other hand or a point
    off the task while holding is not."""
    seen = defaultdict(int)
    for plan in _plans(40):
        script = plan.script(0)
        for segment in plan.segments:
            times = np.arange(segment.start_s, segment.end_s, 0.05)
            holding = [t for t in times if any(script.hand_engaged(h, t) for h in ("left", "right"))]
            for t in holding:
                target = script.gaze_target(t)
                intent = script.intent(t)
                if isinstance(target, str) and (target in TASK_POIS or target in READY_PAD_CENTRES_M):
                    assert intent, (segment, t, target)
                    seen["attending"] += 1
                elif target in ("left_hand", "right_hand") or not isinstance(target, str):
                    assert not intent, (segment, t, target)
                    seen["not attending"] += 1
            if segment.kind in ("bump", "brush"):
                assert not any(script.intent(t) for t in times)
    assert seen["attending"] > 100 and seen["not attending"] > 100


def test_grasps_follow_a_reach_of_the_same_hand_onto_a_link():
    for plan in _plans(20):
        script = plan.script(0)
        for action in script.actions:
            if isinstance(action, Grasp):
                reach = script.action_at(action.hand, action.t - 1e-6)
                assert isinstance(reach, Reach) and reach.target in READY_PAD_CENTRES_M
            if isinstance(action, Guide):
                assert action.velocity is not None  # relative pushes: stay near where the arm is
            if isinstance(action, LookAt) and isinstance(action.target, str):
                assert action.target in (*TASK_POIS, *READY_PAD_CENTRES_M, "left_hand", "right_hand")


def test_bad_configuration_is_named():
    with pytest.raises(ValueError, match="builds"):
        EpisodeConfig(builds=("giant",))
    with pytest.raises(ValueError, match="EpisodeMix"):
        EpisodeConfig(mix=EpisodeMix(guide=-1.0))
    with pytest.raises(ValueError, match="EpisodeMix"):
        EpisodeConfig(mix=EpisodeMix(0, 0, 0, 0, 0, 0))
    with pytest.raises(ValueError, match="duration_s"):
        EpisodeConfig(duration_s=0.0)


def test_pad_table_matches_the_robot_in_its_ready_pose():
    from demo.cell.world import World, WorldConfig

    world = World(WorldConfig())
    try:
        pads = defaultdict(list)
        for name, position in zip(world.skin.sensor_names, world.skin.sensor_positions()):
            pads[re.sub(r"_\d+_sensor$", "", name)].append(position)
        for link, centre in READY_PAD_CENTRES_M.items():
            assert np.linalg.norm(np.mean(pads[link], axis=0) - centre) < 0.01, link
    finally:
        world.close()
