"""Output smoothing (paper Sec. II-E): the classifier's 0/1 averaged over a moving time window.

The window is by time, not by frame count, because the pipeline's rate varies (about 4 frames
per second in the paper's recordings, 4-10 Hz in the simulation). It hides gaze flicks between
two points of interest at the price of up to about half a window of delay.

Fail-safe, where this project departs from a plain frame mean:

- a frame whose classifier output is missing or not finite counts as 0 (unintentional);
- history the window does not have yet counts as 0: until the window is full, the mean is
  taken over as many frames as a full window would hold at the rate seen so far, so no single
  frame decides at the start (a lone first frame gives a mean of 0);
- intentional needs a mean strictly above the threshold: a tie (5 of 10 frames) is doubt, and
  doubt keeps the arm stiff.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

# Frames exactly one window old are out; this absorbs time-stamp rounding (e.g. 0.1 s steps).
_TIME_TOLERANCE_S = 1e-9


@dataclass(frozen=True)
class SmoothingConfig:
    """``window_s``: length of the moving window (s); intentional iff the mean > ``threshold``."""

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
        self._first_t: float | None = None
        self._n_seen = 0

    @property
    def last_t(self) -> float | None:
        """The time of the latest frame (None before the first)."""
        return self._last_t

    def update(self, t: float, raw) -> SmoothedOutput:
        """Add frame ``t`` with classifier output ``raw`` (1 = intentional; None/NaN/other = 0)."""
        t = float(t)
        if not math.isfinite(t):
            raise ValueError(f"smoother: time stamp must be finite, got {t}")
        if self._last_t is not None and t < self._last_t:
            raise ValueError(f"smoother: time stamps must not decrease: {t} after {self._last_t}")
        self._last_t = t
        if self._first_t is None:
            self._first_t = t
        self._n_seen += 1
        value = 1 if _is_one(raw) else 0
        self._frames.append((t, value))
        self._ones += value
        oldest_allowed = t - self.config.window_s + _TIME_TOLERANCE_S
        while self._frames[0][0] < oldest_allowed:
            self._ones -= self._frames.popleft()[1]
        mean = self._ones / self._denominator(t)
        return SmoothedOutput(mean, mean > self.config.threshold)

    def _denominator(self, t: float) -> float:
        """The frames in the window, plus those a full window would hold before the first one."""
        n = len(self._frames)
        missing_s = self._first_t - (t - self.config.window_s)  # window time before the first frame
        if missing_s <= _TIME_TOLERANCE_S:
            return n
        if self._n_seen < 2:
            return math.inf  # no rate known yet: the whole window is missing history
        period_s = (t - self._first_t) / (self._n_seen - 1)
        # virtual frames at first_t - k * period that the window (t - w, t] would still hold
        return n + max(0, math.ceil(missing_s / period_s - 1e-6) - 1)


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
