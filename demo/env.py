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

Fail-safe: an exception anywhere in the per-frame path (perception, features, classifier, a bad
observation, the record) makes that frame unintentional and the arm stiff; it is counted in
``errors`` and logged, and the case goes on. With the safety stop on, a watchdog before every
physics step stiffens the arm when no valid estimate has come for ``CaseConfig.watchdog_budget_s``.
"""
from __future__ import annotations

import logging
import math
from dataclasses import replace

import numpy as np

from demo.case import CaseConfig, build_record, case_seeds, check_camera
from demo.safety import Case, arm_compliant
from pipeline.runtime import IntentionEstimate, IntentionRecognizer
from pipeline.smoothing import MovingWindowSmoother

log = logging.getLogger(__name__)


def shown_intentional(intentional, seen) -> bool:
    """What a label (the video's, the GUI's) shows for a frame: a frame whose camera input failed
    is unintentional, red, whatever the window still held (the arm is stiff on it)."""
    return bool(intentional) and not (seen is not None and seen.input_failed)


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
        self._started = self._ended = False
        self._build()

    # ------------------------------------------------------------------------------------------
    def _build(self) -> None:
        from demo.cell.world import WorldConfig
        from demo.human.person import ScriptedHuman
        from demo.perception.simulated import Perception, PerceptionConfig
        from demo.recording.case_video import open_world
        from demo.sensors import SensorSuite
        from demo.sensors.faults import check_targets

        cfg = self.config
        seeds = case_seeds(cfg.seed)
        self.script = self.scenario.script(seeds["script"])
        self.events = {label: t for t, label in self.script.events()}
        self.world = open_world(WorldConfig(physics_hz=cfg.physics_hz, camera_width=cfg.camera_width_px,
                                            camera_height=cfg.camera_height_px,
                                            connection_mode=cfg.connection_mode), cfg.video)
        self.human = ScriptedHuman(self.world, self.script, build=self.scenario.build)
        if self._sensors is not None:  # a suite of the caller's: each run starts it afresh
            self._sensors.reset()
        sensors = self._sensors if self._sensors is not None else SensorSuite.build(cfg.faults, seeds["faults"])
        check_targets(sensors.faults, self.world.skin.sensor_names)
        self.sensors = sensors
        self.perception = Perception(self.world, self.human.avatar,
                                     PerceptionConfig(camera_max_age_s=2 * cfg.pipeline_period_s, camera=cfg.camera),
                                     rng=np.random.default_rng(seeds["perception"]), sensors=sensors,
                                     gaze_rng=np.random.default_rng(seeds["gaze"]))
        self.recognizer = (IntentionRecognizer.from_model(self.model, compute_full=self.full is not None)
                           if self.model is not None else IntentionRecognizer(_NeverIntentional(), "all", None))
        self.full_smoother = MovingWindowSmoother(self.full.smoothing) if self.full is not None else None
        factory = self._video_factory
        self.video = factory(self) if callable(factory) else factory
        self.case = cfg.case
        self.pipeline_every = max(1, int(round(cfg.physics_hz / cfg.pipeline_hz)))
        self._video_k = 0  # the next video frame: k / fps seconds in, at the physics step nearest it
        self.n_steps = int(math.ceil(self.script.duration * cfg.physics_hz))
        self.errors: list[tuple[float, str]] = []  # (t, what went wrong), one per failed frame
        self.watchdog_trips = 0
        self.refused_frames = 0  # frames whose camera input was lost, seen before or too old
        self._last_valid_t = 0.0
        self.world.add_pre_step_hook(self._watchdog)

    def reset(self, seed: int | None = None):
        """Back to t = 0; a new ``seed`` rebuilds the case with it (script, noise, faults)."""
        if self._started or self.world is None or (seed is not None and seed != self.config.seed):
            if seed is not None:
                self.config = replace(self.config, seed=int(seed))
            self.close()
            self._build()
        self._started = True
        self._step_index = 0
        self._previous_ee = None
        self._perceive()
        return self._observation, {"seen": self._seen, "t": self.world.t}

    def set_case(self, case: Case) -> None:
        """Switch the safety stop from the next step on (the GUI's toggle)."""
        if not isinstance(case, Case):
            raise ValueError(f"set_case takes a demo.safety.Case (Case.SAFETY_ON or Case.SAFETY_OFF), got {case!r}")
        check_camera(case, self.config.camera)
        self.case = case

    # ------------------------------------------------------------------------------------------
    def step(self, compliant: bool | None = None):
        if self.world is None:
            raise RuntimeError("CellEnv.step() after close(); call reset() to build the case again")
        if not self._started:
            raise RuntimeError("CellEnv.step() before reset(); call reset() first")
        if self._ended:
            raise RuntimeError("CellEnv.step() after the case ended; call reset()")
        try:
            if not (compliant is None or isinstance(compliant, (bool, np.bool_))):
                # a policy's NaN or "false" is no decision: this frame is stiff, and counted
                raise ValueError(f"step(compliant=...) takes True, False or None, got {compliant!r}")
            record, estimate = self._decide(compliant)
        except Exception as exc:  # noqa: BLE001 -- whatever failed, this frame is unintentional
            record, estimate = self._failed_frame(exc)
        info = {"record": record, "estimate": estimate, "seen": self._seen, "observation": self._observation}
        reward = 1.0 if (record.stiffness == "compliant") == record.ground_truth else 0.0
        terminated = self._advance()
        if terminated:
            self._ended = True
            return info["observation"], reward, True, False, info
        self._perceive()
        return self._observation, reward, False, False, info

    def _perceive(self) -> None:
        self._ended = False
        try:
            self._observation, self._seen = self.perception.observe()
            self._perception_error = None
        except Exception as exc:  # noqa: BLE001 -- decided on (stiff) at the next step
            self._observation, self._seen, self._perception_error = None, None, exc

    def _problem(self) -> str:
        """Why this frame's inputs were not all known."""
        if self._seen is not None and self._seen.refused:
            return self._seen.refused
        return self.perception.pads_problem or "not perceived: no user, a hand during a touch, or the gaze"

    def _decide(self, compliant: bool | None):
        if self._perception_error is not None:
            raise self._perception_error
        # raised here, counted and logged by the caller's handler (_failed_frame)
        estimate: IntentionEstimate = self.recognizer.update(self._observation, fail_safe=False)
        touched = estimate.features.reduced[0] == 1.0  # gamma': a pad reads a touch (NaN: unknown)
        input_failed = self._seen is not None and self._seen.input_failed
        self.refused_frames += int(input_failed)
        if compliant is None:
            compliant = arm_compliant(self.case, estimate.intentional, bool(touched), not input_failed)
        elif compliant and self.case.safety_stop and input_failed:
            compliant = False  # a policy of the caller's does not yield on a failed input either
        if compliant and self._watchdog_due(self.world.t, estimate.valid):
            # the watchdog would stiffen the arm before the next physics step: decide so here,
            # so the record says what the arm does (and no stiff -> compliant -> stiff flicker)
            compliant = False
            self.watchdog_trips += 1
        self.world.controller.set_mode("compliant" if compliant else "stiff")
        raw_full, intentional_full = self._full_output(estimate)
        ee = self.world.pois.position("tool_tip")
        dt = self.pipeline_every / self.config.physics_hz
        speed = float(np.linalg.norm(ee - self._previous_ee) / dt) if self._previous_ee is not None else 0.0
        self._previous_ee = ee
        t = self.world.t
        record = build_record(t, estimate, raw_full, intentional_full, compliant, self.case,
                              ground_truth=bool(self.human.intent(t)), ee=ee, ee_speed=speed,
                              force_n=float(np.linalg.norm(self.human.interaction_force())), events=self.events,
                              fault=self.sensors.active_label(t), problem="" if estimate.valid else self._problem())
        if estimate.valid:
            self._last_valid_t = t
        if self.video is not None:
            self.video.pipeline_frame(self._seen, shown_intentional(estimate.intentional, self._seen), record.fault)
        return record, estimate

    def _failed_frame(self, exc: Exception):
        """The frame whose processing raised: stiff, unintentional, counted, logged."""
        world = self.world
        world.controller.set_mode("stiff")
        t = world.t
        problem = f"error: {type(exc).__name__}: {exc}"
        self.errors.append((t, problem))
        log.warning("t = %.2f s: %s; the frame counts as unintentional and the arm is stiff", t, problem)
        estimate = self.recognizer.refuse(t, problem)
        ee = world.pois.position("tool_tip")
        self._previous_ee = None
        record = build_record(t, estimate, math.nan, None, False, self.case, ground_truth=bool(self.human.intent(t)),
                              ee=ee, ee_speed=0.0, force_n=math.nan, events=self.events,
                              fault=self.sensors.active_label(t), problem=problem)
        if self.video is not None and self._seen is not None:
            self.video.pipeline_frame(self._seen, False, record.fault)
        return record, estimate

    def _watchdog(self, world) -> None:
        """Before every physics step: no valid estimate for too long, no compliance."""
        if world.controller.mode == "compliant" and self._watchdog_due(world.t, False):
            world.controller.set_mode("stiff")
            self.watchdog_trips += 1

    def _video_step(self, k: int) -> int:
        return _nearest_step(k / self.video.config.fps, self.config.physics_hz)

    def _watchdog_due(self, t: float, valid_now: bool) -> bool:
        """With the safety stop on: no valid estimate (this frame's included) for longer than
        the budget."""
        return self.case.safety_stop and not valid_now and t - self._last_valid_t > self.config.watchdog_budget_s

    def _advance(self) -> bool:
        """Physics (and video frames) up to the next pipeline frame; True when the case is over."""
        step, every = self._step_index, self.pipeline_every
        while True:
            next_video = self.n_steps + 1
            if self.video is not None:  # frames k / fps apart: a 30 fps video is 30 fps
                while (next_video := self._video_step(self._video_k)) <= step:
                    if next_video == step:
                        self.video.capture()
                    self._video_k += 1
            next_stop = min(_next_multiple(step, every), next_video)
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


def _nearest_step(t_s: float, physics_hz: float) -> int:
    return int(round(t_s * physics_hz))


def _next_multiple(step: int, every: int) -> int:
    return (step // every + 1) * every
