"""Output smoothing (paper Sec. II-E): the classifier's 0/1 averaged over a moving time window.

The window is by time, not by frame count, because the pipeline's rate varies (about 4 frames
per second in the paper's recordings, 4-10 Hz in the simulation). It hides gaze flicks between
two points of interest at the price of up to about half a window of delay.

Fail-safe: a frame whose classifier output is missing or not finite counts as 0 (unintentional).
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

# Frames exactly one window old are out; this absorbs time-stamp rounding (e.g. 0.1 s steps).
_TIME_TOLERANCE_S = 1e-9


@dataclass(frozen=True)
class SmoothingConfig:
    """``window_s``: length of the moving window (s); intentional iff the mean >= ``threshold``."""

    window_s: float = 1.0
    threshold: float = 0.5

    def __post_init__(self) -> None:
        if not (math.isfinite(self.window_s) and self.window_s > 0):
            raise ValueError(f"SmoothingConfig.window_s must be finite and > 0, got {self.window_s}")
        if not (0.0 <= self.threshold <= 1.0):
            raise ValueError(f"SmoothingConfig.threshold must be in [0, 1], got {self.threshold}")


@dataclass(frozen=True, slots=True)
class SmoothedOutput:
    mean: float
    intentional: bool


class MovingWindowSmoother:
    """Mean of the outputs of the frames in ``(t - window_s, t]``; the window holds the current frame."""

    def __init__(self, config: SmoothingConfig | None = None):
        self.config = config or SmoothingConfig()
        self.reset()

    def reset(self) -> None:
        self._frames: deque[tuple[float, int]] = deque()
        self._ones = 0
        self._last_t: float | None = None

    def update(self, t: float, raw) -> SmoothedOutput:
        """Add frame ``t`` with classifier output ``raw`` (1 = intentional; None/NaN/other = 0)."""
        t = float(t)
        if not math.isfinite(t):
            raise ValueError(f"smoother: time stamp must be finite, got {t}")
        if self._last_t is not None and t < self._last_t:
            raise ValueError(f"smoother: time stamps must not decrease: {t} after {self._last_t}")
        self._last_t = t
        value = 1 if _is_one(raw) else 0
        self._frames.append((t, value))
        self._ones += value
        oldest_allowed = t - self.config.window_s + _TIME_TOLERANCE_S
        while self._frames[0][0] < oldest_allowed:
            self._ones -= self._frames.popleft()[1]
        mean = self._ones / len(self._frames)
        return SmoothedOutput(mean, mean >= self.config.threshold)


def _is_one(raw) -> bool:
    try:
        value = float(raw)
    except (TypeError, ValueError):
        return False
    return value == 1.0


def smooth_series(t_s, raw, config: SmoothingConfig | None = None) -> tuple[list[float], list[bool]]:
    """Smooth a whole recorded series offline; returns (means, intentional) per frame."""
    smoother = MovingWindowSmoother(config)
    outputs = [smoother.update(t, r) for t, r in zip(t_s, raw)]
    return [o.mean for o in outputs], [o.intentional for o in outputs]
