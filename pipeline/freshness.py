"""Inputs with identity and age: refuse a reading seen before or older than a budget.

A robot's sensor layer stamps every camera frame and pad reading with a sequence number and the
time it was captured. A frozen driver that hands over the last frame again, a queue that
delivers late, a bus that stopped refreshing: each looks like a good input unless it is checked
here, before the frame reaches the features. A refused input is no evidence about now: the
frame is unintentional and, with the safety stop on, the arm stiff (:func:`pipeline.decision.arm_compliant`).
The simulation's perception (``demo/perception/simulated.py``) uses these checks too.
"""
from __future__ import annotations

import numbers

import numpy as np


class FreshnessCheck:
    """One stream's check (``name`` says which in the reasons): a reading must be newer than the
    last one used (by sequence number) and at most ``max_age_s`` old when it is used."""

    def __init__(self, name: str, max_age_s: float):
        if isinstance(max_age_s, bool) or not (isinstance(max_age_s, numbers.Real) and max_age_s > 0):
            raise ValueError(f"FreshnessCheck({name!r}): max_age_s must be a number > 0 (s), got {max_age_s!r}")
        self.name, self.max_age_s = name, float(max_age_s)
        self.last_used_seq: int | None = None

    def refusal(self, seq: int, capture_t: float, now: float) -> str:
        """Why the reading cannot be used now ("" when it can)."""
        if self.last_used_seq is not None and seq == self.last_used_seq:
            return f"{self.name} {seq} seen before"
        if self.last_used_seq is not None and seq < self.last_used_seq:  # a late queue's older frame
            return f"{self.name} {seq} older than the last used ({self.last_used_seq})"
        age = now - capture_t
        if not age <= self.max_age_s:  # NaN ages are refused too
            return f"{self.name} {age:.2f} s old"
        return ""

    def used(self, seq: int) -> None:
        """The reading ``seq`` went into a frame: an older or equal one is refused from now on."""
        self.last_used_seq = int(seq)

    def reset(self) -> None:
        self.last_used_seq = None


def stale(capture_t, now: float, max_age_s: float) -> np.ndarray:
    """Per reading (e.g. per pad, stamped with its arm's last refresh): older than ``max_age_s``
    (or of unknown age). A stale pad is unknown (NaN), never "not touched"."""
    with np.errstate(invalid="ignore"):
        return ~(now - np.asarray(capture_t, float) <= max_age_s)
