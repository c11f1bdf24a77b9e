"""Output smoothing (paper Sec. II-E): the classifier's 0/1 averaged over a moving time window.

The window is by time, not by frame count, because the pipeline's rate varies (about 4 frames
per second in the paper's recordings, 4-10 Hz in the simulation). It hides gaze flicks between
two points of interest at the price of up to about half a window of delay.

Fail-safe, where this project departs from a plain frame mean:

- a frame whose classifier output is missing or not finite counts as 0 (unintentional);
- history the window does not have counts as 0: the mean is taken over at least as many frames
  as a full window holds at the pipeline's rate (the median of its recent frame intervals), and
  over at least ``MIN_WINDOW_FRAMES`` (3), so no single frame decides, neither at the start (a
  lone first frame gives a mean of 0), nor after a gap in the stream (a camera down for a while,
  a caller that skipped frames), nor in a stream too slow to fill a window;
- intentional needs a mean strictly above the threshold: a tie (5 of 10 frames) is doubt, and
  doubt keeps the arm stiff.
"""
from __future__ import annotations

import math
import statistics
from collections import deque
from dataclasses import dataclass

from .observation import MAX_TIME_S

# Frames exactly one window old are out; this absorbs time-stamp rounding (e.g. 0.1 s steps),
# and with stamps in seconds since 1970 (1.6e9 s, where a double resolves 2.4e-7 s) the rounding
# of the stamps themselves: a few units in their last place.
_TIME_TOLERANCE_S = 1e-9
_TIME_TOLERANCE_ULPS = 8
# The pipeline's rate is the median of this many recent frame intervals: a gap does not move it,
# a lasting change of rate does within a few seconds.
_RATE_INTERVALS = 16
# The mean is never over fewer frames than this: below 3 frames a window (a stream slower than
# 3 Hz for a 1 s window) the window would hold one frame, and one attentive frame after eight
# distracted ones would have decided alone. Such a stream is never intentional: stiff.
MIN_WINDOW_FRAMES = 3


@dataclass(frozen=True)
class SmoothingConfig:
    """``window_s``: length of the moving window (s); intentional iff the mean > ``threshold``.
    The mean is never over fewer than ``MIN_WINDOW_FRAMES`` (3) frames: a window that holds fewer
    at the pipeline's rate (0.5 s at 4 Hz: 2) reaches at most 2/3, so with a threshold of 2/3 or
    more it never says intentional. The cases' rate check (``demo.case.check_rates``) assumes the
    default 1 s window."""

    window_s: float = 1.0
    threshold: float = 0.5

    def __post_init__(self) -> None:
        for name in ("window_s", "threshold"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ValueError(f"SmoothingConfig.{name} must be a number, got {value!r}")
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
        self._intervals: deque[float] = deque(maxlen=_RATE_INTERVALS)

    @property
    def last_t(self) -> float | None:
        """The time of the latest frame (None before the first)."""
        return self._last_t

    def update(self, t: float, raw) -> SmoothedOutput:
        """Add frame ``t`` with classifier output ``raw`` (1 = intentional; None/NaN/other = 0)."""
        t = float(t)
        if not math.isfinite(t):
            raise ValueError(f"smoother: time stamp must be finite, got {t}")
        if abs(t) > MAX_TIME_S:  # nanoseconds: the window would hold one frame, or none
            raise ValueError(f"smoother: time stamps must be in seconds, got {t!r} (beyond {MAX_TIME_S:g} s)")
        if self._last_t is not None and not t > self._last_t:  # a frame again adds no evidence
            raise ValueError(f"smoother: time stamps must increase: {t} after {self._last_t}")
        if self._last_t is not None:
            self._intervals.append(t - self._last_t)
        self._last_t = t
        value = 1 if _is_one(raw) else 0
        self._frames.append((t, value))
        self._ones += value
        oldest_allowed = t - self.config.window_s + max(_TIME_TOLERANCE_S, _TIME_TOLERANCE_ULPS * math.ulp(t))
        while self._frames[0][0] < oldest_allowed:
            self._ones -= self._frames.popleft()[1]
        mean = self._ones / self._denominator()
        return SmoothedOutput(mean, mean > self.config.threshold)

    def _denominator(self) -> float:
        """The frames in the window, or as many as a full window holds at the pipeline's rate if
        that is more (the frames it lacks count as 0)."""
        n = len(self._frames)
        if not self._intervals:
            return math.inf  # no rate known yet: the whole window is missing history
        period_s = statistics.median(self._intervals)
        # frames at t, t - p, t - 2p, ... inside (t - w, t]; the slack absorbs the rounding of
        # stamps since 1970 (10 frames a second read 1 s / 0.0999998 s = 10.00002 there)
        return max(n, MIN_WINDOW_FRAMES, math.ceil(self.config.window_s / period_s - 1e-4))


def _is_one(raw) -> bool:
    try:
        value = float(raw)
    except (TypeError, ValueError):
        return False
    return value == 1.0


def smooth_series(t_s, raw, config: SmoothingConfig | None = None) -> tuple[list[float], list[bool]]:
    """Smooth a whole recorded series offline; returns (means, intentional) per frame."""
    t_s, raw = list(t_s), list(raw)
    if len(t_s) != len(raw):
        raise ValueError(f"smooth_series: {len(t_s)} time stamps but {len(raw)} outputs")
    smoother = MovingWindowSmoother(config)
    outputs = [smoother.update(t, r) for t, r in zip(t_s, raw)]
    return [o.mean for o in outputs], [o.intentional for o in outputs]
