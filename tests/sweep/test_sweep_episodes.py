"""Episodes and fault windows: drawn per (seed, episode, fault), windows overlap an interaction;
the peak-force hook's region mapping and ISO limits."""
from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from demo.dataset.generation import GenerationConfig, episode_specs
from demo.script import Bump
from demo.sweep import contact
from demo.sweep.config import parse_fault_list
from demo.sweep.episodes import draw_episode, draw_window, fault_window
from demo.sweep.truth import overlap_s


@pytest.fixture(scope="module")
def episodes():
    return [draw_episode(seed, i, 20.0) for seed in (0, 7) for i in range(12)]


def test_windows_overlap_an_interaction_and_stay_inside_the_episode(episodes):
    for episode in episodes:
        plan = episode.plan
        assert plan.segments, "every sweep episode holds an interaction"
        for spec in ("camera_freeze", "gaze_loss", "pad_delay:0.5"):
            t0, t1 = fault_window(3, episode, spec)
            assert 0.0 <= t0 < t1 <= plan.duration_s
            assert 1.5 - 1e-3 <= t1 - t0 <= 4.0 + 1e-3
            best = max(overlap_s(t0, t1, s.start_s, s.end_s) / min((t1 - t0) / 2, s.end_s - s.start_s)
                       for s in plan.segments)
            assert best >= 0.99, (spec, (t0, t1), plan.segments)


def test_windows_are_drawn_per_episode_and_fault():
    episode = draw_episode(0, 3, 20.0)
    assert fault_window(0, episode, "camera_freeze") == fault_window(0, draw_episode(0, 3, 20.0), "camera_freeze")
    assert fault_window(0, episode, "camera_freeze") != fault_window(0, episode, "gaze_loss")
    rng_windows = {draw_window(np.random.default_rng(s), episode.plan) for s in range(20)}
    assert len(rng_windows) == 20


def test_episodes_depend_on_seed_and_index_only_and_are_not_the_training_episodes():
    a, b = draw_episode(0, 5, 20.0), draw_episode(0, 5, 20.0)
    assert a == b and draw_episode(1, 5, 20.0).plan != a.plan and draw_episode(0, 6, 20.0).plan != a.plan
    training = episode_specs(GenerationConfig(episodes=3, seconds=20.0, seed=0))
    sweep = [draw_episode(0, i, 20.0) for i in range(3)]
    assert all(t.plan != s.plan for t, s in zip(training, sweep))


def test_fault_list_fills_default_parameters_and_keeps_fixed_windows():
    faults = parse_fault_list("none, camera_delay ,gaze_loss@2-4.5", 20.0)
    assert [f.spec for f in faults] == ["none", "camera_delay:0.5", "gaze_loss@2-4.5"]
    assert faults[0].spec_with((1.0, 2.0)) is None
    assert faults[1].window is None and faults[1].spec_with((1.25, 3.5)) == "camera_delay:0.5@1.25-3.5"
    assert faults[2].window == (2.0, 4.5) and faults[2].spec_with(faults[2].window) == "gaze_loss@2.0-4.5"


def test_iso_limits_are_twice_the_reference_quasi_static_values():
    quasi_static = {"hand": 140, "forearm_wrist": 160, "upper_arm_elbow": 150, "chest": 140, "abdomen": 110,
                    "pelvis": 180, "back_shoulders": 210}
    for region, value in quasi_static.items():
        assert contact.ISO_TRANSIENT_LIMIT_N[region] == 2 * value
    assert contact.peak_summary({"pelvis": 100.0, "abdomen": 90.0}) == (100.0, "pelvis", pytest.approx(100 / 360))
    assert contact.max_iso_ratio({"pelvis": 100.0, "abdomen": 90.0}) == pytest.approx(90 / 220)
    assert contact.peak_summary({}) == (0.0, "", 0.0)


def test_torso_contacts_split_into_chest_abdomen_and_back():
    assert contact.torso_region((0.1, 0.0, 0.5), 0.6) == "chest"
    assert contact.torso_region((0.1, 0.0, 0.1), 0.6) == "abdomen"
    assert contact.torso_region((-0.1, 0.0, 0.5), 0.6) == "back_shoulders"


def test_peak_force_hook_sums_contacts_per_link_and_adds_the_grasp_springs(monkeypatch):
    names = ["pelvis", "torso", "right_lower_arm", "right_hand", "left_hand"]
    index = {n: i - 1 for i, n in enumerate(names)}
    avatar = SimpleNamespace(body_id=7, link_names=names, link_index=index.__getitem__,
                             dims=SimpleNamespace(neck_base_height=1.4, pelvis_top_height=0.9))
    hooks = []
    world = SimpleNamespace(client=0, robot=SimpleNamespace(body_id=1), add_pre_step_hook=hooks.append, t=0.0,
                            config=SimpleNamespace(physics_hz=250.0))
    grasps = {}
    script = SimpleNamespace(actions=[Bump(t=1.0, part="torso", robot_link="right_wrist", duration=1.0)])
    env = SimpleNamespace(world=world, human=SimpleNamespace(avatar=avatar, grasps=grasps), script=script)
    hook = contact.PeakForceHook(env)
    assert hooks == [hook]

    def point(link, force, position=(0.0, 0.0, 0.0)):
        c = [0] * 14
        c[3], c[5], c[9] = link, position, force
        return tuple(c)

    steps = [
        [point(index["right_lower_arm"], 30.0), point(index["right_lower_arm"], 25.0)],
        [point(index["right_lower_arm"], 40.0), point(index["torso"], 60.0, (0.1, 0.0, 1.3))],  # chest
        [point(index["torso"], 70.0, (0.1, 0.0, 0.95))],                                         # abdomen
    ]
    monkeypatch.setattr(contact.p, "getLinkState", lambda *a, **k: (None,) * 4 + ((0.0, 0.0, 0.9), (0, 0, 0, 1)))
    for t, step in zip((0.0, 0.5, 1.5), steps):   # the last step during the bump
        world.t = t
        monkeypatch.setattr(contact.p, "getContactPoints", lambda *a, _s=step, **k: _s)
        hook(world)
    world.t = 3.0
    grasps["right"] = SimpleNamespace(last_force=np.array([30.0, 40.0, 0.0]))
    monkeypatch.setattr(contact.p, "getContactPoints", lambda *a, **k: [point(index["right_hand"], 10.0)])
    hook(world)
    assert hook.peaks == {"forearm_wrist": 55.0, "chest": 60.0, "abdomen": 70.0, "hand": 60.0}
    assert hook.bump_peaks == {"abdomen": 70.0}
    # averaged over 20 ms (5 steps at 250 Hz), steps without that region's contact counting 0 N
    assert hook.sustained_peaks == pytest.approx({"forearm_wrist": 95 / 5, "chest": 60 / 5, "abdomen": 70 / 5,
                                                  "hand": 60 / 5})
    assert hook.sustained_bump_peaks == pytest.approx({"abdomen": 70 / 5})
    # a force held for the whole window is its own sustained peak; an empty window is forgotten
    for _ in range(6):
        monkeypatch.setattr(contact.p, "getContactPoints", lambda *a, **k: [point(index["pelvis"], 80.0)])
        hook(world)
    assert hook.sustained_peaks["pelvis"] == pytest.approx(80.0)


def test_some_distractions_push_the_tool_toward_the_workpiece_and_nothing_else_then():
    from demo.dataset.planner import EpisodeConfig, plan_episode
    from demo.script import Guide

    toward = []
    for i in range(40):
        episode = draw_episode(0, i, 20.0)
        script = episode.plan.script(0)
        for segment in episode.plan.segments:
            if "toward the workpiece" not in segment.detail:
                continue
            assert segment.kind == "distracted" and "right_" in segment.detail  # the tool's arm
            pushes = [a for a in script.actions if isinstance(a, Guide) and a.toward == "workpiece"]
            assert pushes
            for push in pushes:  # the push runs while the eyes are away: unintentional throughout
                assert not script.intent(push.t + 0.01) and not script.intent(push.t + push.duration - 0.01)
                assert script.action_at(push.hand, push.t + push.duration / 2) is push  # no random leg over it
            toward.append(i)
    assert len(set(toward)) >= 5
    # the training episodes have none, and draw as before (the dataset's byte test pins them)
    rng = np.random.default_rng(3)
    plain = plan_episode(rng, EpisodeConfig(duration_s=20.0))
    assert not any("toward the workpiece" in s.detail for s in plain.segments)
