"""What each sensor stream carries: the payloads of :class:`demo.sensors.stream.Reading`."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PadValues:
    """The pads stream's payload: one touch value per pad, named by its URDF link, and when
    each was last read (its arm's last refresh)."""

    values: np.ndarray
    names: tuple[str, ...]
    capture_t: np.ndarray


@dataclass(frozen=True)
class SceneCapture:
    """The camera stream's payload: the rendered frame and what the scene was when it was taken
    (the simulated detectors read the true pose of that instant, so a frozen or late frame
    carries its own old pose)."""

    frame: object  # demo.cell.camera.CameraFrame
    keypoints_world: np.ndarray  # (25, 3)
    head_centre: np.ndarray  # (3,)
    gaze_direction: np.ndarray  # (3,)


@dataclass(frozen=True)
class GazeEstimate:
    """The gaze stream's payload: head centre H and gaze point G in pixels (NaN: no estimate)."""

    head_px: np.ndarray
    gaze_px: np.ndarray
