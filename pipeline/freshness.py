"""Inputs with identity and age: refuse a reading seen before or older than a budget.

A robot's sensor layer stamps every camera frame and pad reading with a sequence number and the
time it was captured. A frozen driver that hands over the last frame again, a queue that
delivers late, a bus that stopped refreshing: each looks like a good input unless it is checked
here, before the frame reaches the features. A refused input is no evidence about now: the
frame is unintentional and, with the safety stop on, the arm stiff (:func:`pipeline.decision.arm_compliant`).
The simulation's perception (``demo/perception/simulated.py``) uses these checks too.
"""
from __future__ import annotations

import math
import numbers

import numpy as np

# A capture time ahead of "now" by more than this is no age at all: a clock running ahead, or a
# stamp from another clock (epoch against monotonic). Left unchecked, a bus that stopped
# refreshing would look fresh for as long as the skew lasts.
FUTURE_TOLERANCE_S = 1e-6


class FreshnessCheck:
    """One stream's check (``name`` says which in the reasons): a reading must be newer than the
    last one used (by sequence number) and at most ``max_age_s`` old when it is used."""

    def __init__(self, name: str, max_age_s: float):
        if isinstance(max_age_s, bool) or not (isinstance(max_age_s, numbers.Real) and max_age_s > 0):
            raise ValueError(f"FreshnessCheck({name!r}): max_age_s must be a number > 0 (s), got {max_age_s!r}")
        self.name, self.max_age_s = name, float(max_age_s)
        self.last_used_seq: int | None = None

    def refusal(self, seq: int, capture_t: float, now: float) -> str:
        """Why the reading cannot be used now ("" when it can). A sequence number must be a whole
        number, a capture time a finite one not after ``now``."""
        if not _whole_number(seq):
            return f"{self.name} sequence number {seq!r:.40} is not a whole number"
        if self.last_used_seq is not None and seq == self.last_used_seq:
            return f"{self.name} {seq} seen before"
        if self.last_used_seq is not None and seq < self.last_used_seq:  # a late queue's older frame
            return f"{self.name} {seq} older than the last used ({self.last_used_seq})"
        try:
            age = float(now) - float(capture_t)
        except (TypeError, ValueError, OverflowError):
            return f"{self.name} capture time {capture_t!r:.40} is not a number"
        if age < -FUTURE_TOLERANCE_S:  # also an infinite capture time
            return f"{self.name} captured {-age:.3g} s after now (a clock ahead, or another clock)"
        if not age <= self.max_age_s:  # NaN ages are refused too
            return f"{self.name} {age:.2f} s old"
        return ""

    def used(self, seq: int) -> None:
        """The reading ``seq`` went into a frame: an older or equal one is refused from now on."""
        if not _whole_number(seq):
            raise ValueError(f"FreshnessCheck({self.name!r}).used: a sequence number must be a whole number, got {seq!r}")
        self.last_used_seq = int(seq)

    def reset(self) -> None:
        self.last_used_seq = None


def stale(capture_t, now: float, max_age_s: float) -> np.ndarray:
    """Per reading (e.g. per pad, stamped with its arm's last refresh): older than ``max_age_s``,
    of unknown age, or captured after ``now`` (see ``FUTURE_TOLERANCE_S``). A stale pad is
    unknown (NaN), never "not touched"."""
    with np.errstate(invalid="ignore"):
        age = now - np.asarray(capture_t, float)
        return ~((age <= max_age_s) & (age >= -FUTURE_TOLERANCE_S))


def _whole_number(value) -> bool:
    if isinstance(value, (bool, np.bool_)):
        return False
    if isinstance(value, numbers.Integral):
        return True
    return isinstance(value, numbers.Real) and math.isfinite(value) and float(value).is_integer()
