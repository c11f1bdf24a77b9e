"""One case of a scenario as a small Gymnasium-style environment: one step, one pipeline frame.

    env = CellEnv(scenario, CaseConfig(case=Case.SAFETY_ON), model)
    observation, info = env.reset()
    while True:
        observation, reward, terminated, truncated, info = env.step()   # the robot's own policy
        if terminated or truncated:
            break
    env.close()

``step()`` decides on the current observation (the robot's recognizer and :func:`demo.safety.
arm_compliant`, unless ``compliant=`` is given: a student's own policy), sets the arm compliant or
stiff, records the frame, then runs the physics (and the video, when one is attached) up to the
next pipeline frame and perceives it. ``observation`` is the pipeline's
:class:`~pipeline.observation.Observation`, what a real robot's perception would hand the method;
``info`` carries the frame's :class:`~demo.recording.records.FrameRecord` (``"record"``), the
recognizer's estimate (``"estimate"``) and what perception saw (``"seen"``). ``reward`` is 1.0
when the arm's compliance agrees with the script's ground truth (compliant exactly while the
touch is intentional), else 0.0. The demo, the dataset generator and the GUI are plain loops
over this.
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from demo.case import CaseConfig, build_record, case_seeds
from demo.safety import Case, arm_compliant
from pipeline.runtime import IntentionEstimate, IntentionRecognizer
from pipeline.smoothing import MovingWindowSmoother


class CellEnv:
    """The cell, the scripted person and the robot's pipeline for one case of ``scenario``.

    ``model``: the robot's trained model (:class:`pipeline.model_io.TrainedModel`); None runs
    without a classifier (data generation: every raw output is 0). ``full_classifier``: the
    full-feature classifier recorded beside it (plots). ``video``: a
    :class:`demo.recording.case_video.CaseVideo`-like sink, or a factory ``f(env)`` returning
    one, called at its own rate.
    """

    def __init__(self, scenario, config: CaseConfig | None = None, model=None, full_classifier=None,
                 video=None, sensors=None):
        self.scenario = scenario
        self.config = config or CaseConfig()
        self.model, self.full = model, full_classifier
        self._video_factory, self._sensors = video, sensors
        self.world = None
        self._started = False
        self._build()

    # ------------------------------------------------------------------------------------------
    def _build(self) -> None:
        from demo.cell.world import WorldConfig
        from demo.human.person import ScriptedHuman
        from demo.perception.simulated import Perception
        from demo.recording.case_video import open_world
        from demo.sensors import SensorSuite

        cfg = self.config
        seeds = case_seeds(cfg.seed)
        self.script = self.scenario.script(seeds["script"])
        self.events = {label: t for t, label in self.script.events()}
        self.world = open_world(WorldConfig(physics_hz=cfg.physics_hz, camera_width=cfg.camera_width_px,
                                            camera_height=cfg.camera_height_px,
                                            connection_mode=cfg.connection_mode), cfg.video)
        self.human = ScriptedHuman(self.world, self.script, build=self.scenario.build)
        sensors = self._sensors if self._sensors is not None else SensorSuite.build(cfg.faults, seeds["faults"])
        self.sensors = sensors
        self.perception = Perception(self.world, self.human.avatar, rng=np.random.default_rng(seeds["perception"]),
                                     sensors=sensors)
        self.recognizer = (IntentionRecognizer.from_model(self.model, compute_full=self.full is not None)
                           if self.model is not None else IntentionRecognizer(_NeverIntentional(), "all", None))
        self.full_smoother = MovingWindowSmoother(self.full.smoothing) if self.full is not None else None
        factory = self._video_factory
        self.video = factory(self) if callable(factory) else factory
        self.case = cfg.case
        self.pipeline_every = max(1, int(round(cfg.physics_hz / cfg.pipeline_hz)))
        self.video_every = self.video.every_steps(cfg.physics_hz) if self.video is not None else None
        self.n_steps = int(math.ceil(self.script.duration * cfg.physics_hz))

    def reset(self, seed: int | None = None):
        """Back to t = 0; a new ``seed`` rebuilds the case with it (script, noise, faults)."""
        if self._started or (seed is not None and seed != self.config.seed):
            if seed is not None:
                self.config = replace(self.config, seed=int(seed))
            self.close()
            self._build()
        self._started = True
        self._step_index = 0
        self._previous_ee = None
        self._observation, self._seen = self.perception.observe()
        return self._observation, {"seen": self._seen, "t": self.world.t}

    def set_case(self, case: Case) -> None:
        """Switch the safety stop from the next step on (the GUI's toggle)."""
        self.case = case

    # ------------------------------------------------------------------------------------------
    def step(self, compliant: bool | None = None):
        if not self._started or self._observation is None:
            raise RuntimeError("CellEnv.step() after the case ended; call reset()")
        record, estimate = self._decide(compliant)
        info = {"record": record, "estimate": estimate, "seen": self._seen, "observation": self._observation}
        reward = 1.0 if (record.stiffness == "compliant") == record.ground_truth else 0.0
        terminated = self._advance()
        if terminated:
            self._observation = None
            return info["observation"], reward, True, False, info
        self._observation, self._seen = self.perception.observe()
        return self._observation, reward, False, False, info

    def _decide(self, compliant: bool | None):
        estimate: IntentionEstimate = self.recognizer.update(self._observation)
        touched = estimate.features.reduced[0] == 1.0  # gamma': a pad reads a touch (NaN: unknown)
        if compliant is None:
            compliant = arm_compliant(self.case, estimate.intentional, bool(touched))
        self.world.controller.set_mode("compliant" if compliant else "stiff")
        raw_full, intentional_full = self._full_output(estimate)
        ee = self.world.pois.position("tool_tip")
        dt = self.pipeline_every / self.config.physics_hz
        speed = float(np.linalg.norm(ee - self._previous_ee) / dt) if self._previous_ee is not None else 0.0
        self._previous_ee = ee
        t = self.world.t
        record = build_record(t, estimate, raw_full, intentional_full, compliant, self.case,
                              ground_truth=bool(self.human.intent(t)), ee=ee, ee_speed=speed,
                              force_n=float(np.linalg.norm(self.human.interaction_force())), events=self.events)
        if self.video is not None:
            self.video.pipeline_frame(self._seen, estimate.intentional)
        return record, estimate

    def _advance(self) -> bool:
        """Physics (and video frames) up to the next pipeline frame; True when the case is over."""
        step, every, video_every = self._step_index, self.pipeline_every, self.video_every
        while True:
            if video_every is not None and step % video_every == 0:
                self.video.capture()
            next_stop = min(_next_multiple(step, every),
                            _next_multiple(step, video_every) if video_every else self.n_steps + 1)
            if next_stop > self.n_steps:
                self._step_index = step
                return True
            self.world.step(next_stop - step)
            step = next_stop
            if step % every == 0:
                self._step_index = step
                return False

    def _full_output(self, estimate: IntentionEstimate):
        if self.full is None or estimate.features.full is None:
            return float("nan"), None
        x = estimate.features.full
        raw = int(self.full.classifier.predict_one(x)) if np.isfinite(x).all() else 0
        smoothed = self.full_smoother.update(estimate.t, raw)
        return float(raw), bool(smoothed.intentional)

    @property
    def duration(self) -> float:
        return self.script.duration

    def close(self) -> None:
        if self.video is not None:
            self.video.close()
        if self.world is not None:
            self.world.close()
            self.world = None

    def __enter__(self) -> CellEnv:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class _NeverIntentional:
    def predict_one(self, x) -> int:
        return 0


def _next_multiple(step: int, every: int) -> int:
    return (step // every + 1) * every
