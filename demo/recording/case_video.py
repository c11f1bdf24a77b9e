"""A case's video: one configuration decides the renderer, the camera, the rate and the file.

The third-person view of the cell with the overhead camera's image inset (what the pipeline saw
and decided: the user's keypoints, the gaze, the label), the label, time and event letter on
top. :class:`CaseVideo` renders and composes the frames, the case's recorder writes them
(:class:`demo.recording.recorder.CaseRecorder`); it is handed to :class:`demo.env.CellEnv`, which calls it at the video's
rate between pipeline frames.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Callable

import numpy as np

from demo.recording.records import active_event

RENDERERS = ("tiny", "egl", "auto")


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

    def __post_init__(self) -> None:
        if self.renderer not in RENDERERS:
            raise ValueError(f"VideoConfig.renderer must be one of {RENDERERS}, got {self.renderer!r}")
        if not self.fps > 0:
            raise ValueError(f"VideoConfig.fps must be > 0, got {self.fps}")


def open_world(world_config, video: VideoConfig | None):
    """The world for a case: with the EGL plugin when the video asks for it (and, for "auto",
    when it loads), else TinyRenderer. ``world.egl_loaded`` says which it got."""
    from demo.cell.world import World

    if video is not None and video.renderer in ("egl", "auto"):
        try:
            return World(replace(world_config, load_egl=True))
        except RuntimeError:  # no EGL here: TinyRenderer
            if video.renderer == "egl":
                raise
    return World(world_config)


class CaseVideo:
    """Renders and writes a case's video frames; the inset is drawn once per pipeline frame."""

    def __init__(self, world, config: VideoConfig, write: Callable[[np.ndarray], None], events: dict[str, float]):
        from demo.cell.camera import CameraConfig, OverheadCamera

        self.world, self.config, self.events = world, config, dict(events)
        egl = world.egl_loaded
        self.camera = OverheadCamera(world.client, CameraConfig(
            width_px=config.width_px, height_px=config.height_px, fov_y_deg=config.fov_y_deg,
            position_m=config.eye_m, target_m=config.target_m, use_egl=egl), egl_loaded=egl)
        if not egl:
            self.camera.use_static_layer(world.static_layer)
        self._write = write
        self._seen, self._intentional, self._inset = None, None, None

    def pipeline_frame(self, seen, intentional: bool, faults: str = "") -> None:
        """What the inset shows until the next pipeline frame."""
        self._seen, self._intentional, self._faults, self._inset = seen, intentional, faults, None

    def capture(self) -> None:
        from demo.recording.overlays import compose_case_frame, draw_status

        if self._inset is None:
            self._inset = _inset(self._seen, self._intentional, self._faults)
        t = self.world.t
        frame = compose_case_frame(self.camera.render_rgb(), self._inset)
        self._write(draw_status(frame, self._intentional, t, active_event(self.events, t)))

    def close(self) -> None:
        pass  # the recorder owns the file


def _inset(seen, intentional: bool, faults: str) -> np.ndarray:
    """The overhead camera's image with what the pipeline saw and decided (the user the
    pipeline picked, the gaze, the label); grey with a note when no frame was delivered."""
    from demo.recording.overlays import no_frame_view, overlay_pipeline_view

    if seen.camera_frame is None:
        return no_frame_view(seen.t, faults)
    pixels = None if seen.user is None else seen.user.pixels
    view = overlay_pipeline_view(seen.camera_frame.rgb, pixels, seen.head_px, seen.gaze_px, intentional,
                                 seen.t, show_status=False)
    if faults:
        from demo.recording.overlays import draw_fault_note

        draw_fault_note(view, faults)
    return view
