"""Random interaction episodes (issue 5): plans are seeded data, varied, and their scripts mean
what the paper's labels mean; the held kinds share one reach-grasp-push-release shape whose
numbers come from the configuration. No physics here except worlds to check the cell's points."""
from __future__ import annotations

import re
from collections import defaultdict

import numpy as np
import pytest

from demo.human.builds import BUILDS
from demo.dataset.generation import GenerationConfig, episode_specs
from demo.dataset.planner import (GRASP_LINKS, KINDS, TASK_POIS, Attention, BlindKind, EpisodeConfig, EpisodeMix,
                                  Holding, plan_episode, ready_points_m)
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
    only_bumps = EpisodeConfig(mix=EpisodeMix(**{k: float(k == "bump") for k in KINDS}))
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
                if isinstance(target, str) and (target in TASK_POIS or target in GRASP_LINKS):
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
                assert isinstance(reach, Reach) and reach.target in GRASP_LINKS
            if isinstance(action, Guide):
                assert action.velocity is not None  # relative pushes: stay near where the arm is
            if isinstance(action, LookAt) and isinstance(action.target, str):
                assert action.target in (*TASK_POIS, *GRASP_LINKS, "left_hand", "right_hand")


def test_bad_configuration_is_named():
    with pytest.raises(ValueError, match="builds"):
        EpisodeConfig(builds=("giant",))
    with pytest.raises(ValueError, match="EpisodeMix"):
        EpisodeConfig(mix=EpisodeMix(guide=-1.0))
    with pytest.raises(ValueError, match="EpisodeMix"):
        EpisodeConfig(mix=EpisodeMix(*[0] * len(KINDS)))
    with pytest.raises(ValueError, match="duration_s"):
        EpisodeConfig(duration_s=0.0)
    with pytest.raises(ValueError, match=r"EpisodeConfig\.blind\.hold_s"):
        EpisodeConfig(blind=BlindKind(hold_s=(4.0, 1.5)))
    with pytest.raises(ValueError, match=r"EpisodeConfig\.attention\.idle_task_share"):
        EpisodeConfig(attention=Attention(idle_task_share=1.5))
    with pytest.raises(ValueError, match="left_arm_share"):
        EpisodeConfig(left_arm_share=-0.1)


HELD_KINDS = ("guide", "distracted", "blind", "other_hand")
SLOW_HOLDING = Holding(grasp_after_reach_s=0.1, push_after_grasp_s=0.5, release_s=(1.0, 1.0), after_release_s=1.5)


@pytest.mark.parametrize("holding", [Holding(), SLOW_HOLDING], ids=["default", "slow"])
@pytest.mark.parametrize("kind", HELD_KINDS)
def test_held_kinds_reach_grasp_push_and_release_with_the_configured_timing(kind, holding):
    """Every held interaction: one hand reaches a link, grasps it when the reach is done,
    pushes only while holding (from the configured delay on), then lets go; the next action
    waits the configured pause. Checked on the segments the episode end does not cut."""
    mix = EpisodeMix(**{k: float(k == kind) for k in KINDS})
    config = EpisodeConfig(duration_s=60.0, mix=mix, holding=holding)
    checked = 0
    for plan in _plans(6, config):
        for segment in plan.segments:
            if segment.end_s >= plan.duration_s:
                continue
            calls = [c for c in plan.calls if segment.start_s - 1e-4 <= c.t < segment.end_s - 1e-4]
            (grasp,) = [c for c in calls if c.method == "grasp"]
            hand = grasp.args[0]
            reach = next(c for c in calls if c.method == "reach" and c.args[0] == hand)
            release = next(c for c in calls if c.method == "release" and c.args[0] == hand)
            pushes = [c for c in calls if c.method == "guide"]
            assert reach.args[1] in GRASP_LINKS and reach.t <= grasp.t < release.t
            reach_s = dict(reach.kwargs)["duration"]
            assert grasp.t == pytest.approx(reach.t + reach_s + holding.grasp_after_reach_s, abs=1e-3)
            assert pushes and all(c.args[0] == hand for c in pushes)
            assert pushes[0].t == pytest.approx(grasp.t + holding.push_after_grasp_s, abs=1e-3)
            assert all(c.t + dict(c.kwargs)["duration"] <= release.t + 1e-3 for c in pushes)
            assert segment.end_s - release.t == pytest.approx(holding.after_release_s, abs=1e-3)
            if holding is SLOW_HOLDING:
                assert dict(release.kwargs)["duration"] == 1.0
            checked += 1
    assert checked >= 10


def test_cell_points_are_the_worlds_to_the_millimetre():
    """The planner's pad centres and task points are those of a full default world in the ready
    pose, rounded to whole millimetres."""
    from demo.cell.world import World, WorldConfig

    points = ready_points_m()
    assert tuple(points.pads_m) == GRASP_LINKS and tuple(points.task_m) == TASK_POIS
    world = World(WorldConfig())
    try:
        pads = defaultdict(list)
        for name, position in zip(world.skin.sensor_names, world.skin.sensor_positions()):
            pads[re.sub(r"_\d+_sensor$", "", name)].append(position)
        wanted = {**{link: np.mean(pads[link], axis=0) for link in GRASP_LINKS},
                  **{poi: world.pois.position(poi) for poi in TASK_POIS}}
        for name, point in {**points.pads_m, **points.task_m}.items():
            assert all(round(v, 3) == v for v in point), (name, point)
            assert np.abs(np.array(point) - wanted[name]).max() <= 0.0005 + 1e-9, name
    finally:
        world.close()


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_distractions_look_away_in_the_cameras_image_too(seed):
    """A look 25 degrees off every task point in the room can still run across the task in the
    overhead image, where the method measures its gaze angles; the draw refuses those."""
    from demo.dataset.timeline import Timeline

    def worst_image_angles(config):
        tl = Timeline(np.random.default_rng(seed), config)
        eyes = tl.eyes_m()
        angles = []
        for _ in range(60):
            method, args = tl.distraction()
            if method != "look_at":
                continue
            ahead = eyes + 0.3 * (np.array(args[0]) - eyes) / np.linalg.norm(np.array(args[0]) - eyes)
            angles.append(tl.image_angle_off_task(eyes, ahead))
        return np.array(angles)

    config = EpisodeConfig()
    drawn = worst_image_angles(config)
    assert drawn.size >= 30 and drawn.min() >= config.min_distraction_image_rad - 1e-9
    unconstrained = worst_image_angles(EpisodeConfig(min_distraction_image_rad=0.0))
    assert (unconstrained < config.min_distraction_image_rad).mean() > 0.05  # the check is not idle


@pytest.mark.parametrize("link", ["right_wrist", "left_upper_forearm"])
def test_distractions_while_holding_look_off_the_held_link_in_the_image(link):
    """The touching hand is a point of interest too: a look away while holding must not cross the
    held link in the camera's image, or alpha' stays small through the whole distraction."""
    from demo.dataset.timeline import Timeline, image_angle_rad

    config = EpisodeConfig()
    tl = Timeline(np.random.default_rng(3), config)
    eyes = tl.eyes_m()
    R_eye = tl._camera_pose
    pad = np.array(tl.points.pads_m[link])

    def off_held(held):
        angles = []
        for _ in range(60):
            method, args = tl.distraction(held=held)
            if method == "look_at":
                ahead = eyes + 0.3 * (np.array(args[0]) - eyes) / np.linalg.norm(np.array(args[0]) - eyes)
                angles.append(image_angle_rad(*R_eye, eyes, ahead, pad))
        return np.array(angles)

    held = off_held(link)
    assert held.size >= 30 and held.min() >= config.min_distraction_image_rad - 1e-9
    assert (off_held(None) < config.min_distraction_image_rad).any()  # the check is not idle


def test_other_hand_without_a_spot_off_the_task_looks_away_instead():
    """When no raise point lets the eyes on the free hand stay off the task in the image, the
    hand still comes up but the eyes go to a distraction: watching it would look like attention."""
    from dataclasses import replace
    from demo.dataset.planner import OtherHandKind

    toward_robot = replace(EpisodeConfig(), mix=EpisodeMix(**{k: float(k == "other_hand") for k in KINDS}),
                           other_hand=OtherHandKind(forward_m=(0.45, 0.45), lateral_m=(0.0, 0.0), tries=1))
    found = 0
    for plan in _plans(6, toward_robot):
        for segment in plan.segments:
            assert "watching the" not in segment.detail, segment.detail
            found += "no spot off the task" in segment.detail
        hand_looks = [c for c in plan.calls if c.method == "look_at" and str(c.args[0]).endswith("_hand")]
        assert not hand_looks, hand_looks
    assert found >= 3
    # with the default draw the free hand is watched
    default = replace(EpisodeConfig(), mix=EpisodeMix(**{k: float(k == "other_hand") for k in KINDS}))
    assert any("watching the" in s.detail for p in _plans(6, default) for s in p.segments)
