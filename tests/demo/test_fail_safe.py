"""Fail-safe at every boundary: a frozen or stale frame, a bad observation, an exception in the
classifier, a stalled pipeline. Each makes its frame unintentional and the arm stiff, is counted,
and the case goes on."""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from demo.case import CaseConfig
from demo.runs.cases import CaseJob, run_one_case
from demo.env import CellEnv
from demo.recording.records import read_frames_csv
from demo.safety import Case
from demo.scenarios import Scenario
from demo.script import Script
from demo.sensors.faults import parse_fault
from pipeline.runtime import IntentionRecognizer


def grasp_and_guide(seed: int) -> Script:
    return (Script(seed)
            .at(0.0).stand_at((1.2, -0.3), yaw=math.radians(-171)).look_at("workpiece")
            .at(0.3).reach("right", "right_wrist", duration=1.0)
            .at(1.4).grasp("right")
            .at(1.6).guide("right", velocity=(0.012, 0.0, 0.0), duration=3.0)
            .end_at(5.0))


GUIDE = Scenario("guide", "Grasp and guide", grasp_and_guide, build="male_p50")


class AlwaysIntentional:
    """A classifier that trusts every touch: the stop must come from the fail-safe, not from it."""

    def predict_one(self, x) -> int:
        return 1


class RaisingClassifier(AlwaysIntentional):
    def __init__(self, window):
        self.window, self.t = window, None

    def predict_one(self, x) -> int:
        if self.window[0] <= self.t < self.window[1]:
            raise RuntimeError("classifier crashed")
        return 1


def env_with(classifier, **config):
    env = CellEnv(GUIDE, CaseConfig(video=None, progress=False, physics_hz=250.0, **config))
    env.recognizer = IntentionRecognizer(classifier, "all", None)
    return env


def frames(env, before_step=None):
    env.reset()
    out = []
    while True:
        if before_step is not None:
            before_step(env)
        _, _, terminated, _, info = env.step()
        out.append(info["record"])
        if terminated:
            return out


def policy_frames(env, decision):
    """The case's records with a policy of the caller's deciding every frame (step(compliant=...))."""
    env.reset()
    records = []
    terminated = False
    while not terminated:
        _, _, terminated, _, info = env.step(compliant=decision)
        records.append(info["record"])
    return records


def test_the_trusting_classifier_makes_the_arm_follow_the_guided_touch():
    with env_with(AlwaysIntentional()) as env:
        records = frames(env)
    assert any(r.stiffness == "compliant" for r in records if r.t > 2.0)  # the baseline the tests below break


def test_an_exception_in_the_classifier_stiffens_that_frame_and_the_case_goes_on():
    classifier = RaisingClassifier((2.5, 3.0))
    with env_with(classifier) as env:
        records = frames(env, before_step=lambda e: setattr(classifier, "t", e.world.t))
        errors = list(env.errors)
    failed = [r for r in records if 2.5 <= r.t < 3.0 - 1e-9]
    crashed = [r for r in failed if "RuntimeError: classifier crashed" in r.problem]
    assert len(failed) == 5 and len(errors) == len(crashed) >= 3  # a frame with unknown inputs is not classified
    assert all(r.stiffness == "stiff" and not r.valid and r.raw == 0 for r in failed)
    assert records[-1].t == pytest.approx(5.0)  # the run went on to the end
    assert any(r.stiffness == "compliant" for r in records if r.t > 3.6)  # and recovered


@pytest.mark.parametrize("break_observation, message", [
    (lambda o, t: replace(o, t=0.0), "must increase"),              # a repeated old time stamp
    (lambda o, t: replace(o, t=math.nan), "finite"),                 # a NaN time stamp
    (lambda o, t: replace(o, touch=o.touch[:40], sensor_positions=o.sensor_positions[:40]), "sensors changed"),
    (lambda o, t: replace(o, poi_px={}), "poi"),                     # a point of interest missing
])
def test_a_malformed_observation_is_an_unintentional_frame_not_a_crash(break_observation, message):
    with env_with(AlwaysIntentional()) as env:
        observe = env.perception.observe

        def broken(frame=None):
            observation, seen = observe(frame)
            if 2.5 <= observation.t < 3.0 - 1e-9:
                observation = break_observation(observation, observation.t)
            return observation, seen

        env.perception.observe = broken
        records = frames(env)
    bad = [r for r in records if 2.5 <= r.t < 3.0 - 1e-9]
    assert bad and all(r.stiffness == "stiff" and not r.valid for r in bad)
    assert all(message in r.problem.lower() or message in r.problem for r in bad), bad[0].problem
    assert records[-1].t == pytest.approx(5.0)


def test_an_infinite_hand_is_unknown_not_far():
    with env_with(AlwaysIntentional()) as env:
        observe = env.perception.observe

        def far_hands(frame=None):
            observation, seen = observe(frame)
            if observation.t >= 2.5:
                observation = replace(observation, hand_left=np.full(3, np.inf), hand_right=np.full(3, np.inf))
            return observation, seen

        env.perception.observe = far_hands
        records = frames(env)
    touched = [r for r in records if r.t >= 2.5 and r.gamma == 1.0]
    assert touched and all(not r.valid and math.isnan(r.d) and r.raw == 0 for r in touched)
    assert all(r.stiffness == "stiff" for r in touched if r.t >= 3.0)  # once the window has emptied


def test_the_watchdog_stiffens_an_arm_left_compliant_without_a_fresh_estimate():
    env = CellEnv(GUIDE, CaseConfig(video=None, progress=False, physics_hz=250.0, watchdog_s=0.05))
    with env:
        env.reset()
        modes = []
        terminated = False
        while not terminated:  # a policy that keeps asking for compliance, on invalid frames only
            _, _, terminated, _, info = env.step(compliant=True)
            modes.append(env.world.controller.mode)
        assert env.watchdog_trips > 0 and modes.count("stiff") > 0.9 * len(modes)


def test_a_frame_the_watchdog_would_stiffen_is_recorded_stiff():
    """The gaze lost while guiding (frames arrive, none can be classified), with a classifier that
    trusts every touch: the smoothing window's tail would keep the arm compliant for 0.5 s, the
    watchdog stiffens it after 0.25 s (2.5 periods at 10 Hz). frames.csv must say what the arm
    did: stiff, not compliant."""
    config = dict(faults=(parse_fault("gaze_loss@2.5-3.5"),))
    with env_with(AlwaysIntentional(), **config) as env:
        budget = env.config.watchdog_budget_s
        records, modes = [], []
        env.reset()
        terminated = False
        while not terminated:
            _, _, terminated, _, info = env.step()
            records.append(info["record"])
            modes.append(env.world.controller.mode)  # just before the next frame's decision
        trips = env.watchdog_trips
    last_valid, overdue = -math.inf, []
    for record in records:
        last_valid = record.t if record.valid else last_valid
        if record.t - last_valid > budget:
            overdue.append(record)
    frozen = [r for r in overdue if 2.5 <= r.t < 3.5]
    assert frozen and all(r.stiffness == "stiff" for r in overdue)
    assert any(r.intentional and r.gamma == 1.0 for r in frozen)  # the window alone would have yielded
    assert trips >= sum(r.intentional and r.gamma == 1.0 for r in overdue)  # each counted
    assert all(mode == "stiff" for mode, r in zip(modes, records) if r in overdue)


@pytest.mark.parametrize("fault", ["camera_freeze@2.5-3.5", "camera_drop@2.5-3.5", "camera_delay:0.5@2.5-3.5"])
def test_a_camera_input_that_failed_stiffens_the_arm_at_once(fault):
    """Lost, seen before or too old: no evidence about now. The window, full of intentional
    frames, would have kept the arm compliant for two more frames; each such frame is stiff in
    Case 1 and counted, and Case 2 (the pads alone) follows the touch as before."""
    results = {}
    for case in (Case.SAFETY_ON, Case.SAFETY_OFF):
        with env_with(AlwaysIntentional(), case=case, faults=(parse_fault(fault),)) as env:
            records = frames(env)
            results[case] = records, env.refused_frames
    records, refused = results[Case.SAFETY_ON]
    failed = [r for r in records if 2.5 <= r.t < 3.5 and (r.problem.startswith("camera frame")
                                                         or r.problem == "no camera frame delivered")]
    assert failed and refused == len(failed)
    assert all(r.stiffness == "stiff" for r in failed)
    assert any(r.intentional and r.gamma == 1.0 for r in failed)  # the window alone would have yielded
    before = [r for r in records if 2.0 <= r.t < 2.5]
    assert before and all(r.stiffness == "compliant" for r in before)  # guiding, until the fault
    records, refused = results[Case.SAFETY_OFF]
    assert refused > 0 and all(r.stiffness == "compliant" for r in records if 2.5 <= r.t < 3.5 and r.gamma == 1.0)


def test_a_frozen_camera_during_the_distraction_does_not_defeat_the_stop(tmp_path):
    """Issue finding 1: the last frame again, with fresh stamps, from 11.0 to 15.5 s."""
    _, _, summary, _ = run_one_case(CaseJob("distracted_guidance", Case.SAFETY_ON, tmp_path, video=False,
                                            faults=("camera_freeze@11-15.5",)))
    assert summary["tool_workpiece_contact"] is False
    records = read_frames_csv(tmp_path / "distracted_guidance" / "case1_frames.csv")
    frozen = [r for r in records if 11.05 < r.t < 15.5 - 1e-9]
    assert frozen and all(not r.valid and "seen before" in r.problem for r in frozen)
    assert all(r.fault == "camera_freeze@11-15.5" for r in frozen)
    assert all(r.stiffness == "stiff" for r in frozen if r.t > 11.6)
    assert summary["invalid_frames"] >= len(frozen) and summary["faults"] == ["camera_freeze@11-15.5"]


@pytest.mark.parametrize("decision", [math.nan, "false", "0", 1])
def test_a_policy_decision_that_is_not_a_bool_is_a_stiff_frame(decision):
    """step(compliant=...) from a user's policy: NaN or a string is no decision, and a
    truthiness test would have made the arm compliant on every frame."""
    with env_with(AlwaysIntentional()) as env:
        records = policy_frames(env, decision)
        errors = list(env.errors)
    assert all(r.stiffness == "stiff" and "step(compliant=...)" in r.problem for r in records)
    assert len(errors) == len(records)


def test_the_env_says_what_is_wrong_with_a_call():
    env = CellEnv(GUIDE, CaseConfig(video=None, progress=False, physics_hz=250.0))
    with pytest.raises(RuntimeError, match="before reset"):
        env.step()
    with pytest.raises(ValueError, match="set_case takes a demo.safety.Case"):
        env.set_case("case2")
    env.close()
    with pytest.raises(RuntimeError, match="after close"):
        env.step()
    env.reset()  # builds the case again
    env.step()
    env.close()


def test_a_fault_window_after_a_scenarios_end_is_not_listed_as_acting_there():
    # compare runs every scenario under the same --fault: after a 5 s scenario's end, it never acted
    from types import SimpleNamespace

    from demo.runs.cases import fail_safe_counts

    result = SimpleNamespace(records=[], sim_s=5.0, errors=0, watchdog_trips=0, reach_misses=(), refused_frames=0)
    faults = [parse_fault(f) for f in ("camera_freeze@6-7", "gaze_loss@4-9", "camera_drop")]
    counts = fail_safe_counts(result, faults)
    assert counts["faults"] == ["gaze_loss@4-9", "camera_drop"]


# --- found by a mutation audit: each test fails when its rule is broken (the record alone said
# stiff, or a refusal was never reached at the CellEnv level) ---------------------------------------
def run_with_modes(env):
    """Every frame's record, and the controller's mode right after it (what the arm does)."""
    env.reset()
    records, modes = [], []
    terminated = False
    while not terminated:
        _, _, terminated, _, info = env.step()
        records.append(info["record"])
        modes.append(env.world.controller.mode)
    return records, modes


# E1 ----------------------------------------------------------------------------------------------
def test_an_exception_stiffens_the_arm_itself_not_only_the_record():
    class Raising(AlwaysIntentional):
        t = None

        def predict_one(self, x):
            if 3.0 <= self.t < 3.05:
                raise RuntimeError("boom")
            return 1

    clf = Raising()
    with env_with(clf) as env:
        physics = []   # (t, mode) at every physics step, after the env's own watchdog
        env.world.add_pre_step_hook(lambda w: physics.append((w.t, w.controller.mode)))
        env.reset()
        terminated, records = False, []
        while not terminated:
            clf.t = env.world.t
            _, _, terminated, _, info = env.step()
            records.append(info["record"])
    (failed,) = [r for r in records if 3.0 <= r.t < 3.05]
    assert "boom" in failed.problem and failed.stiffness == "stiff"
    assert any(m == "compliant" for t, m in physics if 2.8 <= t < 3.0 - 1e-9)   # it was yielding
    after = [m for t, m in physics if failed.t - 1e-9 <= t < failed.t + 0.1 - 1e-9]
    assert after and all(m == "stiff" for m in after)   # from the first physics step, not 0.25 s later


# E8 / P2 -----------------------------------------------------------------------------------------
def test_late_camera_frames_are_refused_and_the_arm_stiffens():
    with env_with(AlwaysIntentional(), faults=(parse_fault("camera_delay:0.5@2.5-4.5"),)) as env:
        records, modes = run_with_modes(env)
    late = [r for r in records if 3.05 <= r.t < 4.5 - 1e-9]
    assert late and all(not r.valid and "s old" in r.problem for r in late), late[0].problem
    assert all(r.stiffness == "stiff" and m == "stiff" for r, m in zip(records, modes) if 2.8 <= r.t < 4.5 - 1e-9)


# P4 / P6 -----------------------------------------------------------------------------------------
@pytest.mark.parametrize("case", [Case.SAFETY_ON, Case.SAFETY_OFF])
def test_pads_that_stopped_refreshing_are_unknown_and_the_arm_stiffens(case):
    # the right arm's bus dies at 2.5 s while the right hand guides it: its pads keep reading the
    # touch of 2.4 s; from 3.2 s (2 refresh periods) they are unknown
    with env_with(AlwaysIntentional(), case=case, faults=(parse_fault("arm_bus_dead:right@2.5-4.5"),)) as env:
        records, modes = run_with_modes(env)
    assert any(r.stiffness == "compliant" for r in records if 2.0 <= r.t < 2.5)  # yielding before
    stale = [r for r in records if 3.25 <= r.t < 4.5 - 1e-9]
    assert stale and all(np.isnan(r.gamma) and not r.valid and "pads older than" in r.problem for r in stale)
    assert all(r.stiffness == "stiff" for r in stale if r.t >= 3.5)


# P5 ----------------------------------------------------------------------------------------------
def test_a_lost_pad_reading_is_unknown_not_untouched():
    with env_with(AlwaysIntentional(), case=Case.SAFETY_OFF, faults=(parse_fault("pad_delay:0.5"),)) as env:
        records, _ = run_with_modes(env)
    lost = [r for r in records if 0.2 <= r.t < 0.5 - 1e-9]   # nothing captured 0.5 s ago yet
    assert lost and all(np.isnan(r.gamma) and not r.valid and r.problem == "no pad reading" for r in lost)


def test_a_faults_state_does_not_carry_over_into_the_next_run():
    """A dead bus holds its last readings, a freeze its frame, a delay its queue. Shared with the
    run before, the next run started from that run's readings, stamped in what was now the
    future, so they passed as fresh: Case 2 yielded from 0.2 s with nobody touching it."""
    config = CaseConfig(video=None, progress=False, physics_hz=250.0, case=Case.SAFETY_OFF,
                        faults=(parse_fault("arm_bus_dead:right@0-3"),))
    runs = []
    with CellEnv(GUIDE, config) as env:
        for _ in range(2):
            runs.append(frames(env))
    with CellEnv(GUIDE, config) as env:  # a new env from the same config: the same faults
        runs.append(frames(env))
    key = [[(r.t, r.stiffness, r.gamma if r.gamma == r.gamma else None) for r in records] for records in runs]
    assert key[1] == key[0] and key[2] == key[0]
    assert all(r.stiffness == "stiff" for r in runs[1] if r.t < 1.4)  # nobody touches it yet


def test_a_policy_that_asks_to_yield_on_a_failed_camera_input_gets_a_stiff_arm():
    with env_with(AlwaysIntentional(), faults=(parse_fault("camera_freeze@2.5-3.5"),)) as env:
        records = policy_frames(env, True)
        refused = env.refused_frames
    frozen = [r for r in records if 2.5 <= r.t < 3.5 and "seen before" in r.problem]
    assert frozen and refused >= len(frozen) and all(r.stiffness == "stiff" for r in frozen)
    assert any(r.stiffness == "compliant" for r in records if 2.0 <= r.t < 2.5)  # the override elsewhere


def test_a_stop_signal_inside_a_frame_stops_the_run_not_only_that_frame():
    # Ctrl-C raises Interrupted wherever the main thread is; the frame's `except Exception` took it
    # for that frame's error, and `run` went on to its end with exit code 0
    from demo.runs.pool import Interrupted

    class Stopped(AlwaysIntentional):
        def predict_one(self, x) -> int:
            raise Interrupted("SIGINT", 130)

    with env_with(Stopped()) as env:
        env.reset()
        with pytest.raises(Interrupted):
            for _ in range(100):
                env.step()
        assert env.errors == []
