"""One case of a scenario, end to end, the way the data flows on the robot:

    scenario script -> world (physics 1 kHz) -> sensors (touch pads, overhead RGB-D camera)
      -> perception (keypoints through the rendered depth, gaze) -> pipeline (features, kNN-11,
      1 s smoothing) -> safety policy (demo.safety) -> controller (compliant or stiff)
      -> recorder (frames, video)

The loop itself is :class:`demo.env.CellEnv`; this module holds the case's configuration, the
frame record it writes and :func:`run_case`, the loop the demonstrations run. Both cases run the
identical human script and seeds, so they are paired.
"""
from __future__ import annotations

import math
import numbers
import time
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from demo.recording.case_video import VideoConfig
from demo.recording.records import FrameRecord, active_event
from demo.safety import Case
from pipeline.errors import InputError


@dataclass(frozen=True)
class CaseConfig:
    case: Case = Case.SAFETY_ON
    seed: int = 0
    physics_hz: float = 1000.0
    pipeline_hz: float = 10.0  # the paper's camera pipeline ran at about 4-10 Hz
    camera_width_px: int = 424
    camera_height_px: int = 240
    video: VideoConfig | None = field(default_factory=VideoConfig)
    faults: Sequence = ()  # demo.sensors.Fault objects (demo.sensors.faults.parse_fault)
    # With the safety stop on, the arm stiffens when no valid estimate came for this long
    # (None: 2.5 pipeline periods); the per-frame rules act first, this catches a stalled loop.
    watchdog_s: float | None = None
    progress: bool = True
    progress_position: int = 0
    connection_mode: str = "direct"  # "gui" for `phri-demo gui`
    # False: perception runs on the pads alone, nothing is rendered and nobody is seen (every
    # frame invalid). Only for a case whose decision reads the pads alone: Case 2, in sweeps.
    camera: bool = True

    def __post_init__(self) -> None:
        if not isinstance(self.case, Case):
            raise ValueError(f"CaseConfig.case must be a demo.safety.Case, got {self.case!r}")
        check_rates(self.physics_hz, self.pipeline_hz, ("CaseConfig.physics_hz", "CaseConfig.pipeline_hz"))
        check_camera(self.case, self.camera)

    @property
    def pipeline_period_s(self) -> float:
        return 1.0 / self.pipeline_hz

    @property
    def watchdog_budget_s(self) -> float:
        return self.watchdog_s if self.watchdog_s is not None else 2.5 * self.pipeline_period_s


# The pipeline runs every round(physics / pipeline) physics steps; a rate that rounding moves by
# more than this is refused (the dataset's and sweeps' "4 Hz" at 250 Hz physics is 4.03 Hz).
RATE_TOLERANCE = 0.05


def check_rates(physics_hz, pipeline_hz, names=("physics_hz", "pipeline_hz")) -> None:
    """Both rates finite numbers > 0 (Hz), a pipeline rate of at least 3 Hz (the smoothing
    window's 3 frames a second), and one the physics' steps can give: it
    runs every round(physics_hz / pipeline_hz) steps, so a faster one, or 700 Hz on 1000 Hz
    physics (every step: 1000 Hz), would silently be another rate. ``names``: how the caller
    calls them (an option, a field)."""
    for name, value in zip(names, (physics_hz, pipeline_hz)):
        if (isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real) or not math.isfinite(value)
                or value <= 0):
            raise InputError(f"{name} must be a finite number > 0 (Hz), got {value!r}")
    from pipeline.smoothing import MIN_WINDOW_FRAMES, SmoothingConfig

    slowest = MIN_WINDOW_FRAMES / SmoothingConfig().window_s
    if pipeline_hz < slowest:  # the window would never hold enough frames: never intentional
        raise InputError(f"{names[1]} ({pipeline_hz:g} Hz) is too slow for the {SmoothingConfig().window_s:g} s "
                         f"smoothing window, which needs {MIN_WINDOW_FRAMES} frames: at least {slowest:g} Hz")
    if pipeline_hz > physics_hz:
        raise InputError(f"{names[1]} ({pipeline_hz:g} Hz) cannot exceed {names[0]} ({physics_hz:g} Hz): "
                         "the pipeline runs on the physics' steps")
    every = max(1, round(physics_hz / pipeline_hz))
    actual = physics_hz / every
    if abs(actual - pipeline_hz) > RATE_TOLERANCE * pipeline_hz:
        raise InputError(f"{names[1]} ({pipeline_hz:g} Hz) would run every {every} physics step(s) of "
                         f"{names[0]} ({physics_hz:g} Hz), at {actual:g} Hz: choose {physics_hz:g} / n Hz")


def check_camera(case: Case, camera: bool) -> None:
    """Only a case whose decision reads the pads alone (Case 2) may run without the camera."""
    if case.safety_stop and not camera:
        raise ValueError("CaseConfig.camera=False is for Case 2 only: with the safety stop on, "
                         "the decision needs it (the camera)")


@dataclass
class CaseResult:
    scenario: str
    case: str
    records: list[FrameRecord]
    events: dict[str, float]
    tool_contacts: list
    wall_s: float
    sim_s: float
    errors: int = 0  # exceptions caught in the per-frame path (each made its frame stiff)
    watchdog_trips: int = 0
    reach_misses: list = field(default_factory=list)  # reaches that ended off their pad
    refused_frames: int = 0  # frames whose camera input was lost, seen before or too old (stiff in Case 1)


def case_seeds(seed: int) -> dict[str, int]:
    """Independent, reproducible streams: the script, each sensor's noise (pose, gaze), the faults."""
    children = np.random.SeedSequence(seed).spawn(4)
    return {name: int(s.generate_state(1)[0])
            for name, s in zip(("script", "perception", "gaze", "faults"), children)}


def build_record(t: float, estimate, raw_full: float, intentional_full, compliant: bool, case: Case, *,
                 ground_truth: bool, ee: np.ndarray, ee_speed: float, force_n: float,
                 events: dict[str, float], fault: str = "", problem: str = "") -> FrameRecord:
    """One pipeline frame as recorded in frames.csv."""
    r = estimate.features.reduced
    return FrameRecord(
        t=t, gamma=r[0], d=r[1], d_dot=r[2], alpha=r[3], alpha_dot=r[4],
        raw=estimate.raw, smoothed=estimate.smoothed, intentional=estimate.intentional,
        raw_full=raw_full, intentional_full=intentional_full, valid=estimate.valid,
        ground_truth=ground_truth, stiffness="compliant" if compliant else "stiff",
        safety=case.switch, ee_x_m=ee[0], ee_y_m=ee[1], ee_z_m=ee[2],
        ee_speed_mps=ee_speed, force_n=force_n, event=active_event(events, t), fault=fault, problem=problem)


def run_case(scenario, config: CaseConfig, model, full_classifier=None, recorder=None) -> CaseResult:
    """Run the whole script; frames (and the video, when the config has one and the recorder
    records it) go to ``recorder``, a :class:`demo.recording.recorder.CaseRecorder` or None."""
    from demo.env import CellEnv

    video = None
    if config.video is not None and recorder is not None and recorder.records_video:
        from demo.recording.case_video import CaseVideo

        video = lambda env: CaseVideo(env.world, config.video, recorder.record_video_frame, env.events)  # noqa: E731
    env = CellEnv(scenario, config, model, full_classifier, video=video)
    records = []
    try:
        progress = _progress(config, scenario.name, env.duration)
        start = time.perf_counter()
        try:
            env.reset()
            terminated = False
            while not terminated:
                _, _, terminated, _, info = env.step()
                record = info["record"]
                records.append(record)
                if recorder is not None:
                    recorder.record_frame(record)
                progress.update(min(env.world.t, env.duration) - progress.n)
        finally:
            progress.close()
        wall = time.perf_counter() - start
        return CaseResult(scenario.name, config.case.file_stem, records, dict(env.events),
                          list(env.world.tool_contacts), wall, env.world.t, len(env.errors), env.watchdog_trips,
                          list(getattr(env.human, "reach_misses", [])), env.refused_frames)
    finally:
        env.close()


class _NoProgress:
    n = 0.0

    def update(self, n) -> None:
        pass

    def close(self) -> None:
        pass


def _progress(cfg: CaseConfig, name: str, duration: float):
    if not cfg.progress:
        return _NoProgress()
    from tqdm import tqdm

    return tqdm(total=round(duration, 2), desc=f"{name} {cfg.case.file_stem}", unit="sim s",
                position=cfg.progress_position, leave=True,
                bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.1f}/{total:.1f} sim s [{elapsed}<{remaining}]")
