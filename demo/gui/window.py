"""What PyBullet's window shows: its initial view and the texts drawn into it.

The window opens on the videos' third-person camera (:class:`~demo.recording.case_video.
VideoConfig`), so the live case looks like the recorded ones. The intention label ("1
intentional" green / "0 unintentional" red, as in the videos), a status line, the last
command's note and the key help are redrawn at every pipeline frame.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from demo.gui.controls import KEY_HELP
from demo.recording.case_video import VideoConfig
from demo.recording.overlays import GREEN as VIDEO_GREEN
from demo.recording.overlays import RED as VIDEO_RED
from demo.safety import Case

# the videos' label colours (RGB 0-255) in PyBullet's 0-1: one palette, "as in the videos"
GREEN = tuple(c / 255.0 for c in VIDEO_GREEN)
RED = tuple(c / 255.0 for c in VIDEO_RED)
INK = (0.1, 0.1, 0.1)

_VIDEO = VideoConfig()


def intention_label(intentional: bool) -> tuple[str, tuple[float, float, float]]:
    """The label's text and colour, as in the videos: green 1 / red 0."""
    return ("1 intentional", GREEN) if intentional else ("0 unintentional", RED)


def status_line(t: float, case: Case, stiffness: str) -> str:
    return f"t {t:5.1f} s   safety stop {case.short_label}   arm {stiffness}"


@dataclass(frozen=True)
class ViewConfig:
    """The window's initial camera and where the texts sit in it (the videos' by default).

    PyBullet's window has no field-of-view setting: its projection is 90 degrees vertical, at
    the window's aspect. ``fov_y_deg`` and ``aspect`` therefore only place the texts, inside
    the video's narrower frame, which is the middle of the window's: a text in the video's
    frame is in the window's too.
    """

    eye_m: tuple[float, float, float] = _VIDEO.eye_m
    target_m: tuple[float, float, float] = _VIDEO.target_m
    fov_y_deg: float = _VIDEO.fov_y_deg
    aspect: float = _VIDEO.width_px / _VIDEO.height_px
    text_depth_m: float = 1.6     # short of the cell: the person's nearest stance (the bump's) is 2.7 m away

    def yaw_pitch_distance(self) -> tuple[float, float, float]:
        """``resetDebugVisualizerCamera``'s yaw and pitch (deg) and distance (m) for eye/target."""
        v = np.asarray(self.eye_m, dtype=float) - np.asarray(self.target_m, dtype=float)
        distance = float(np.linalg.norm(v))
        yaw = math.degrees(math.atan2(v[0], -v[1]))
        pitch = -math.degrees(math.asin(v[2] / distance))
        return yaw, pitch, distance

    def screen_point(self, right: float, up: float) -> np.ndarray:
        """World point seen at (right, up) in [-1, 1] of the initial view, at ``text_depth_m``."""
        eye = np.asarray(self.eye_m, dtype=float)
        forward = np.asarray(self.target_m, dtype=float) - eye
        forward /= np.linalg.norm(forward)
        right_axis = np.cross(forward, (0.0, 0.0, 1.0))
        right_axis /= np.linalg.norm(right_axis)
        up_axis = np.cross(right_axis, forward)
        half_h = self.text_depth_m * math.tan(math.radians(self.fov_y_deg) / 2)
        return eye + forward * self.text_depth_m + up_axis * up * half_h + right_axis * right * half_h * self.aspect


# Where each text starts, as (right, up) of ViewConfig.screen_point. PyBullet draws a text
# rightwards from its point, in fixed-size pixels over the scene: all start at the left edge, in
# the sky above the robot's and the person's heads (dark ink is lost on the robot and the
# trousers), and the note has its own line because the status and a note together run under
# the window's parameter panel.
TEXT_ANCHORS: dict[str, tuple[float, float]] = {
    "label": (-0.9, 0.8),
    "status": (-0.9, 0.68),
    "note": (-0.9, 0.58),
    "help": (-0.9, 0.45),
}


class GuiOverlay:
    """The texts in PyBullet's window, replaced in place each frame (no flicker)."""

    def __init__(self, client: int, view: ViewConfig | None = None):
        import pybullet

        self._p = pybullet
        self.client, self.view = client, view or ViewConfig()
        self._ids: dict[str, int] = {}
        self._text("help", KEY_HELP, INK, 1.0)

    def show(self, intentional: bool, status: str, note: str = "") -> None:
        text, colour = intention_label(intentional)
        self._text("label", text, colour, 2.0)
        self._text("status", status, INK, 1.0)
        self._text("note", note, INK, 1.0)

    def _text(self, key: str, text: str, colour, size: float) -> None:
        position = [float(v) for v in self.view.screen_point(*TEXT_ANCHORS[key])]
        kwargs = {"replaceItemUniqueId": self._ids[key]} if key in self._ids else {}
        self._ids[key] = self._p.addUserDebugText(text, position, textColorRGB=list(colour), textSize=size,
                                                  physicsClientId=self.client, **kwargs)


def prepare_window(client: int, view: ViewConfig) -> None:
    """The initial view; no camera-preview panes (they cost frames and hide the scene)."""
    import pybullet as p

    for flag in (p.COV_ENABLE_RGB_BUFFER_PREVIEW, p.COV_ENABLE_DEPTH_BUFFER_PREVIEW,
                 p.COV_ENABLE_SEGMENTATION_MARK_PREVIEW):
        p.configureDebugVisualizer(flag, 0, physicsClientId=client)
    yaw, pitch, distance = view.yaw_pitch_distance()
    p.resetDebugVisualizerCamera(distance, yaw, pitch, list(view.target_m), physicsClientId=client)
