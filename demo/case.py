"""One case of a scenario, end to end, the way the data flows on the robot:

    scenario script -> world (physics 1 kHz) -> sensors (touch pads, overhead RGB-D camera)
      -> perception (keypoints through the rendered depth, gaze) -> pipeline (features, kNN-11,
      1 s smoothing) -> controller (compliant or stiff) -> recorder (frames, video)

Case 1 (safety stop on): the arm is compliant only while the smoothed output says the touch is
intentional. Case 2 (safety stop off): the arm is compliant whenever a touch pad reads a touch,
which is what a robot without intention recognition does. Both cases run the identical human
script and seeds, so they are paired.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from typing import Callable

import numpy as np

from demo.recording.records import FrameRecord, active_event
from demo.scenarios import Scenario
from pipeline.runtime import IntentionEstimate, IntentionRecognizer
from pipeline.smoothing import MovingWindowSmoother


@dataclass(frozen=True)
class VideoConfig:
    """The third-person video of a case (the overhead camera's view is inset at its own rate)."""

    fps: float = 30.0
    width_px: int = 640
    height_px: int = 480
    # "tiny" (TinyRenderer), "egl" (fail if the plugin cannot load) or "auto" (EGL when it
    # loads). TinyRenderer draws this view in about 17 ms (27 without the static layer of
    # demo/cell/static_layer.py), EGL on a CPU (llvmpipe) in about 30; and once loaded the plugin
    # renders *every* camera of the client, the pipeline's included, so what the robot perceives
    # (and summary.json) would differ from a run without video. The default keeps every run on
    # TinyRenderer: same seed, same numbers, video or not.
    renderer: str = "tiny"
    eye_m: tuple[float, float, float] = (0.9, -3.6, 1.45)  # from the right, at chest height: the
    # sky above the cell keeps the inset clear of the user, and little floor keeps TinyRenderer fast
    target_m: tuple[float, float, float] = (0.4, -0.3, 1.62)
    fov_y_deg: float = 45.0


@dataclass(frozen=True)
class CaseConfig:
    safety: bool = True
    seed: int = 0
    physics_hz: float = 1000.0
    pipeline_hz: float = 10.0  # the paper's camera pipeline ran at about 4-10 Hz
    camera_width_px: int = 320
    camera_height_px: int = 240
    video: VideoConfig | None = field(default_factory=VideoConfig)
    progress: bool = True
    progress_position: int = 0
    connection_mode: str = "direct"  # "gui" for `phri-demo gui`

    @property
    def case_name(self) -> str:
        return "case1" if self.safety else "case2"


@dataclass
class CaseResult:
    scenario: str
    case: str
    records: list[FrameRecord]
    events: dict[str, float]
    tool_contacts: list
    wall_s: float
    sim_s: float


def _seeds(seed: int) -> dict[str, int]:
    """Independent, reproducible streams for the script, the perception noise and the world."""
    children = np.random.SeedSequence(seed).spawn(3)
    return {name: int(s.generate_state(1)[0]) for name, s in zip(("script", "perception", "world"), children)}


class CaseRunner:
    """Builds the cell, the scripted person and the robot's pipeline; runs one case."""

    def __init__(self, scenario: Scenario, config: CaseConfig, model, full_classifier=None):
        from demo.human.person import ScriptedHuman
        from demo.perception.simulated import Perception
        from demo.cell.world import World, WorldConfig

        self.scenario, self.config = scenario, config
        seeds = _seeds(config.seed)
        self.script = scenario.script(seeds["script"])
        video = config.video
        want_egl = video is not None and video.renderer in ("egl", "auto")
        world_config = WorldConfig(physics_hz=config.physics_hz, camera_width=config.camera_width_px,
                                   camera_height=config.camera_height_px,
                                   connection_mode=config.connection_mode)
        self.world = self._make_world(World, world_config, seeds["world"], want_egl, video)
        self.human = ScriptedHuman(self.world, self.script, build=scenario.build)
        self.perception = Perception(self.world, self.human.avatar, rng=np.random.default_rng(seeds["perception"]))
        # model=None: no classifier (data generation): every frame's raw output is 0 and the
        # features use placeholder scaling; callers read the raw values from on_frame.
        self.recognizer = (IntentionRecognizer.from_model(model, compute_full=full_classifier is not None) if model is not None
                           else IntentionRecognizer(_NeverIntentional(), "all", None))
        self.full = full_classifier
        self.full_smoother = MovingWindowSmoother(full_classifier.smoothing) if full_classifier else None
        self.events = {label: t for t, label in self.script.events()}
        self.third_person = self._make_third_person_camera(video) if video is not None else None

    def _make_world(self, World, world_config, seed, want_egl, video):
        if want_egl:
            try:
                return World(replace(world_config, video_egl=True), seed=seed)
            except RuntimeError:  # no EGL here: TinyRenderer
                if video.renderer == "egl":
                    raise
        return World(world_config, seed=seed)

    def _make_third_person_camera(self, video: VideoConfig):
        from demo.cell.camera import CameraConfig, OverheadCamera

        egl = bool(getattr(self.world, "video_egl", False))
        camera = OverheadCamera(self.world.client, CameraConfig(
            width_px=video.width_px, height_px=video.height_px, fov_y_deg=video.fov_y_deg,
            position_m=video.eye_m, target_m=video.target_m, use_egl=egl), egl_loaded=egl)
        if not egl:
            camera.use_static_layer(self.world.static_layer)
        return camera

    def set_safety(self, on: bool) -> None:
        """Switch the safety stop from the next pipeline frame on (the GUI's toggle)."""
        self.config = replace(self.config, safety=bool(on))

    # ------------------------------------------------------------------------------------------
    def run(self, recorder=None, on_frame: Callable | None = None) -> CaseResult:
        """Run the whole script. ``recorder``: a :class:`demo.recording.recorder.CaseRecorder` or None;
        ``on_frame(record, estimate, observation)`` is called at every pipeline frame."""
        cfg = self.config
        world = self.world
        duration = self.script.duration
        pipeline_every = max(1, int(round(cfg.physics_hz / cfg.pipeline_hz)))
        video_every = (max(1, int(round(cfg.physics_hz / cfg.video.fps))) if cfg.video is not None
                       and recorder is not None else None)
        n_steps = int(math.ceil(duration * cfg.physics_hz))
        progress = _progress(cfg, self.scenario.name, duration)
        start = time.perf_counter()
        seen, intentional, inset = None, None, None  # what the video's inset shows, drawn once per pipeline frame
        previous_ee = None
        step = 0
        try:
            while step <= n_steps:
                if step % pipeline_every == 0:
                    record, estimate, observation, seen, previous_ee = self._pipeline_frame(
                        previous_ee, pipeline_every)
                    intentional, inset = estimate.intentional, None
                    if recorder is not None:
                        recorder.record_frame(record)
                    if on_frame is not None:
                        on_frame(record, estimate, observation)
                    progress.update(min(world.t, duration) - progress.n)
                if video_every is not None and step % video_every == 0:
                    inset = inset if inset is not None else _inset(seen, intentional)
                    recorder.record_video_frame(self._video_frame(inset, intentional))
                next_stop = min(_next_multiple(step, pipeline_every),
                                _next_multiple(step, video_every) if video_every else n_steps + 1)
                next_stop = min(next_stop, n_steps + 1)
                if next_stop > n_steps:
                    break
                world.step(next_stop - step)
                step = next_stop
        finally:
            progress.close()
        wall = time.perf_counter() - start
        return CaseResult(self.scenario.name, cfg.case_name, recorder.records if recorder else [],
                          dict(self.events), list(world.tool_contacts), wall, world.t)

    def _pipeline_frame(self, previous_ee, pipeline_every):
        world, cfg = self.world, self.config
        t = world.t
        frame = world.camera.render(t)
        observation, seen = self.perception.observe(frame)
        estimate: IntentionEstimate = self.recognizer.update(observation)
        touched = estimate.features.reduced[0] == 1.0  # gamma': a pad reads a touch (NaN: unknown)
        compliant = estimate.intentional if cfg.safety else bool(touched)
        world.controller.set_mode("compliant" if compliant else "stiff")
        raw_full, intentional_full = self._full_output(estimate)
        ee = world.pois.position("tool_tip")
        dt = pipeline_every / cfg.physics_hz
        speed = float(np.linalg.norm(ee - previous_ee) / dt) if previous_ee is not None else 0.0
        r = estimate.features.reduced
        record = FrameRecord(
            t=t, gamma=r[0], d=r[1], d_dot=r[2], alpha=r[3], alpha_dot=r[4],
            raw=estimate.raw, smoothed=estimate.smoothed, intentional=estimate.intentional,
            raw_full=raw_full, intentional_full=intentional_full, valid=estimate.valid,
            ground_truth=bool(self.human.intent(t)), stiffness="compliant" if compliant else "stiff",
            safety="on" if cfg.safety else "off", ee_x_m=ee[0], ee_y_m=ee[1], ee_z_m=ee[2],
            ee_speed_mps=speed, force_n=float(np.linalg.norm(self.human.interaction_force())),
            event=active_event(self.events, t))
        return record, estimate, observation, seen, ee

    def _full_output(self, estimate: IntentionEstimate):
        if self.full is None or estimate.features.full is None:
            return float("nan"), None
        x = estimate.features.full
        raw = int(self.full.classifier.predict_one(x)) if np.isfinite(x).all() else 0
        smoothed = self.full_smoother.update(estimate.t, raw)
        return float(raw), bool(smoothed.intentional)

    def _video_frame(self, inset: np.ndarray, intentional: bool) -> np.ndarray:
        from demo.recording.video import compose_case_frame, draw_status

        t = self.world.t
        frame = compose_case_frame(self.third_person.render_rgb(), inset)
        return draw_status(frame, intentional, t, active_event(self.events, t))

    def close(self) -> None:
        self.world.close()


class _NeverIntentional:
    def predict_one(self, x) -> int:
        return 0


def _inset(seen, intentional: bool) -> np.ndarray:
    """The overhead camera's image with what the pipeline saw and decided (the user the
    pipeline picked, the gaze, the label): the same for every video frame until the next."""
    from demo.recording.video import overlay_pipeline_view

    pixels = None if seen.user is None else seen.user.pixels
    return overlay_pipeline_view(seen.camera_frame.rgb, pixels, seen.head_px, seen.gaze_px, intentional,
                                 seen.t, show_status=False)


def _next_multiple(step: int, every: int) -> int:
    return (step // every + 1) * every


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

    return tqdm(total=round(duration, 2), desc=f"{name} {cfg.case_name}", unit="sim s",
                position=cfg.progress_position, leave=True,
                bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.1f}/{total:.1f} sim s [{elapsed}<{remaining}]")


def run_case(scenario: Scenario, config: CaseConfig, model, full_classifier=None, recorder=None) -> CaseResult:
    runner = CaseRunner(scenario, config, model, full_classifier)
    try:
        return runner.run(recorder)
    finally:
        runner.close()
