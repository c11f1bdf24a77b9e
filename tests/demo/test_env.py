"""CellEnv: one case as a Gymnasium-style loop, a student's own policy, faults joining by name."""
import math

import numpy as np
import pytest

from demo.case import CaseConfig
from demo.env import CellEnv
from demo.safety import Case
from demo.scenarios import Scenario
from demo.script import Script
from demo.sensors.faults import parse_fault
from pipeline.observation import Observation


def short_script(seed: int) -> Script:
    return (Script(seed)
            .at(0.0).stand_at((1.2, -0.3), yaw=math.radians(-171)).look_at("workpiece")
            .at(0.3).reach("right", "right_wrist", duration=1.0)
            .at(1.4).grasp("right")
            .end_at(3.0))


SHORT = Scenario("short", "Short grasp", short_script, build="male_p50")


def config(**kwargs):
    return CaseConfig(video=None, progress=False, physics_hz=250.0, **kwargs)


def run(env, **step_kwargs):
    observation, info = env.reset()
    assert isinstance(observation, Observation) and info["t"] == 0.0
    out = []
    while True:
        observation, reward, terminated, truncated, info = env.step(**step_kwargs)
        out.append((reward, info))
        assert not truncated
        if terminated:
            return out


def test_a_case_is_a_plain_loop_of_pipeline_frames_and_ends():
    with CellEnv(SHORT, config()) as env:
        frames = run(env)
        records = [info["record"] for _, info in frames]
        assert len(records) == 31 and records[0].t == 0.0 and records[-1].t == pytest.approx(3.0)
        assert all(info["observation"].t == pytest.approx(info["record"].t) for _, info in frames)
        # no classifier: never intentional, so Case 1 keeps the arm stiff; the reward says when
        # that agrees with the script (stiff is right before the grasp, wrong after it)
        assert {r.stiffness for r in records} == {"stiff"}
        rewards = np.array([reward for reward, _ in frames])
        truth = np.array([r.ground_truth for r in records])
        assert truth.any() and np.array_equal(rewards, (~truth).astype(float))
        with pytest.raises(RuntimeError, match="after the case ended"):
            env.step()


def test_a_policy_of_ones_own_decides_the_arm():
    with CellEnv(SHORT, config()) as env:
        frames = run(env, compliant=True)
        assert {info["record"].stiffness for _, info in frames} == {"compliant"}
        assert env.world.controller.mode == "compliant"


def test_reset_with_the_same_seed_gives_the_same_frames_and_another_seed_others():
    def d_values(env, seed=None):
        env.reset(seed)
        values = []
        terminated = False
        while not terminated:
            _, _, terminated, _, info = env.step()
            values.append(info["record"].d)
        return np.array(values)

    with CellEnv(SHORT, config(case=Case.SAFETY_OFF)) as env:
        first, again = d_values(env), d_values(env)
        other = d_values(env, seed=5)
    assert np.array_equal(first, again, equal_nan=True)
    assert not np.array_equal(first, other, equal_nan=True)


def test_faults_join_through_the_config_no_monkeypatching():
    faults = (parse_fault("camera_drop@1.5-2.5"), parse_fault("pad_stuck_on:right_wrist_18_sensor@0-1"))
    with CellEnv(SHORT, config(case=Case.SAFETY_OFF, faults=faults)) as env:
        frames = run(env)
    records = [info["record"] for _, info in frames]
    seen = [info["seen"] for _, info in frames]
    dropped = [r for r in records if 1.5 <= r.t < 2.5 - 1e-9]
    assert dropped and not any(r.valid for r in dropped) and all(np.isnan(r.alpha) for r in dropped)
    assert all(s.camera_frame is None for s, r in zip(seen, records) if 1.5 <= r.t < 2.5 - 1e-9)
    assert any(r.valid for r in records if r.t >= 2.5)
    # before 0.2 s the left arm has not been read yet: unknown pads, an invalid frame, stiff
    first = [r for r in records if r.t < 0.2 - 1e-9]
    assert first and all(np.isnan(r.gamma) and not r.valid and r.stiffness == "stiff" for r in first)
    assert all("pads older than" in r.problem for r in first)
    # then the stuck pad reads a touch before the hand gets there: gamma' = 1 and Case 2 yields
    stuck = [r for r in records if 0.2 <= r.t < 1.0 - 1e-9]
    assert stuck and all(r.gamma == 1.0 and r.stiffness == "compliant" for r in stuck)
    assert all(r.fault == "pad_stuck_on:right_wrist_18_sensor@0-1" for r in stuck)


def test_case2_without_the_camera_moves_its_arm_as_with_it_and_renders_nothing(monkeypatch):
    """Sweeps run Case 2 on its pads alone: the same arm, touch for touch, and no frame drawn."""
    def trace(camera: bool):
        with CellEnv(SHORT, config(case=Case.SAFETY_OFF, camera=camera)) as env:
            renders = []
            real_render = env.world.camera.render
            monkeypatch.setattr(env.world.camera, "render", lambda *a, **k: renders.append(1) or real_render(*a, **k))
            records = [info["record"] for _, info in run(env)]
            joints = np.array(env.world.robot.joint_states()[0])
        return records, joints, len(renders)

    with_camera, joints_with, rendered = trace(True)
    without, joints_without, rendered_without = trace(False)
    assert rendered == len(with_camera) and rendered_without == 0
    assert [r.stiffness for r in without] == [r.stiffness for r in with_camera]
    assert "compliant" in {r.stiffness for r in without}  # the grasp was felt by the pads alone
    assert np.array_equal([r.gamma for r in without], [r.gamma for r in with_camera], equal_nan=True)
    assert np.array_equal(np.array([(r.ee_x_m, r.ee_y_m, r.ee_z_m, r.force_n) for r in without]),
                          np.array([(r.ee_x_m, r.ee_y_m, r.ee_z_m, r.force_n) for r in with_camera]))
    assert np.array_equal(joints_without, joints_with)
    assert not any(r.valid for r in without)  # nobody seen: every frame says so


def test_only_case2_may_run_without_the_camera():
    with pytest.raises(ValueError, match="Case 2 only"):
        config(case=Case.SAFETY_ON, camera=False)
    with CellEnv(SHORT, config(case=Case.SAFETY_OFF, camera=False)) as env:
        with pytest.raises(ValueError, match="needs it"):
            env.set_case(Case.SAFETY_ON)


def test_video_frames_are_one_over_fps_apart_whatever_the_physics_rate():
    # at 1000 Hz a frame every round(1000 / 30) = 33 steps made 607 frames of a 20 s case, played
    # back at 30 fps: 1 % slow, the overlay's clock drifting from the player's
    class Frames:
        def __init__(self, env_box):
            self.config, self.times, self.env_box = type("C", (), {"fps": 30.0})(), [], env_box

        def capture(self):
            self.times.append(self.env_box[0].world.t)

        def pipeline_frame(self, *args, **kwargs):
            pass

        def close(self):
            pass

    for physics_hz in (1000.0, 250.0):
        box = []
        video = Frames(box)
        env = CellEnv(SHORT, CaseConfig(video=None, progress=False, physics_hz=physics_hz), video=lambda _: video)
        box.append(env)
        with env:
            run(env)
        times = np.array(video.times)
        assert len(times) in (90, 91)  # 3 s at 30 fps (the last one at the end, when it falls on a step)
        assert np.abs(times - np.arange(len(times)) / 30.0).max() <= 0.5 / physics_hz + 1e-9


@pytest.mark.parametrize("rates, message", [
    (dict(physics_hz=250.0, pipeline_hz=2000.0), "CaseConfig.pipeline_hz (2000 Hz) cannot exceed CaseConfig.physics_hz"),
    (dict(pipeline_hz=math.inf), "CaseConfig.pipeline_hz must be a finite number > 0"),
    (dict(physics_hz=0.0), "CaseConfig.physics_hz must be a finite number > 0"),
    # below 3 Hz the 1 s window never holds the 3 frames a decision needs: the arm never yields
    (dict(pipeline_hz=2.0), "CaseConfig.pipeline_hz (2 Hz) is too slow for the 1 s smoothing window"),
])
def test_a_case_refuses_rates_it_cannot_run(rates, message):
    # a pipeline faster than the physics ran at the physics' rate without a word
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)")):
        CaseConfig(video=None, progress=False, **rates)


def test_a_rate_the_physics_steps_cannot_give_is_refused_and_numpy_numbers_are_numbers():
    # 700 Hz on 1000 Hz physics ran every step: 1000 Hz, without a word
    with pytest.raises(ValueError, match=r"every 1 physics step\(s\).*at 1000 Hz"):
        CaseConfig(video=None, progress=False, pipeline_hz=700.0)
    assert CaseConfig(video=None, progress=False, physics_hz=np.int64(250), pipeline_hz=np.float32(4.0)).pipeline_hz == 4.0
