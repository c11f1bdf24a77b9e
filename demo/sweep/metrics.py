"""One case's safety figures from its frames (:class:`~demo.recording.records.FrameRecord`) and
what the script meant (:class:`~demo.sweep.truth.Truth`).

Frame k's decision (``stiffness``) holds from its time to the next frame's (the last frame's
until ``end_s``); its ``force_n`` stands for that interval too. Times in s, lengths in m.

- *unsafe follow*: compliant while the script says unintentional;
- *pushed*: unsafe follow while the interaction force exceeds ``PUSHED_N`` (2 N);
- *pushed excess*: the part of the pushed unsafe follow more than ``DESIGNED_DELAY_S`` (1 s:
  the smoothing window) after the start of its unintentional period;
- *false stop*: stiff while the script says intentional; split by its cause, frame by frame
  (``FALSE_STOP_CAUSES``): ``no_touch`` (no pad reads a touch, so the arm stays stiff whatever
  the classifier says), ``unperceived`` (the frame was invalid: a hand, the gaze or an input
  lost), ``window`` (the classifier said intentional, the smoothing window not yet, or no more),
  ``classifier`` (a valid frame the classifier called unintentional); and the part more than
  ``DESIGNED_DELAY_S`` after the start of its intentional period (*beyond the delay*, as for
  the pushed excess);
- *stiffen latency*: from a stiffen onset to the first stiff frame before the unintentional
  period ends (none: missed); each event also carries its period's length, so that the summary
  can tell a miss from a period too short to be answered;
- *regain latency*: from the start of an intentional period to the first compliant frame
  before it ends (none: missed), with its period's length too;
- *ee travel unintentional*: the tool tip's path length (through the frames) while unintentional.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from demo.recording.metrics import ee_path_length_m
from demo.sweep.truth import EPS_S, Truth, default_end_s, overlap_s

PUSHED_N = 2.0
DESIGNED_DELAY_S = 1.0
# why a stiff frame did not yield, first cause first (see false_stop_cause), with its label
FALSE_STOP_CAUSES = {"no_touch": "no touch sensed", "unperceived": "frame unperceived",
                     "window": "smoothing window", "classifier": "classifier"}


@dataclass(frozen=True)
class Latency:
    t: float                 # onset (s)
    latency_s: float | None  # None: no such frame before the period ended
    kind: str = ""
    period_s: float | None = None  # how long the period it starts lasted

    def to_list(self) -> list:
        return [round(self.t, 6), None if self.latency_s is None else round(self.latency_s, 6), self.kind,
                None if self.period_s is None else round(self.period_s, 6)]


@dataclass
class CaseMetrics:
    unsafe_follow_s: float
    unsafe_follow_pushed_s: float
    unsafe_follow_pushed_excess_s: float
    false_stop_s: float
    ee_travel_unintentional_m: float
    invalid_fraction: float
    intentional_s: float
    unintentional_s: float
    stiffen: list[Latency] = field(default_factory=list)
    regain: list[Latency] = field(default_factory=list)
    false_stop_by_cause_s: dict[str, float] = field(default_factory=dict)
    false_stop_beyond_delay_s: float = 0.0

    @property
    def stiffen_latency_s(self) -> float | None:
        return mean_latency(self.stiffen)

    @property
    def regain_latency_s(self) -> float | None:
        return mean_latency(self.regain)


def mean_latency(events: Sequence[Latency]) -> float | None:
    found = [e.latency_s for e in events if e.latency_s is not None]
    return float(np.mean(found)) if found else None


def frame_spans(records, end_s: float | None = None) -> list[tuple[float, float]]:
    times = [r.t for r in records]
    if any(b < a for a, b in zip(times, times[1:])):
        raise ValueError("frame records must be in time order")
    end = default_end_s(times) if end_s is None else max(float(end_s), times[-1] if times else 0.0)
    return [(t, times[k + 1] if k + 1 < len(times) else end) for k, t in enumerate(times)]


def _overlap_with(span: tuple[float, float], intervals) -> float:
    return sum(overlap_s(span[0], span[1], i.start_s, i.end_s) for i in intervals)


def _first_frame(records, start_s: float, end_s: float, want_stiff: bool) -> float | None:
    for r in records:
        if r.t >= start_s - EPS_S and r.t < end_s and (r.stiffness == "stiff") == want_stiff:
            return max(0.0, r.t - start_s)
    return None


def false_stop_cause(record) -> str:
    """Why a stiff frame did not yield (see the module docstring), first cause first."""
    if record.gamma != 1.0:
        return "no_touch"
    if not record.valid:
        return "unperceived"
    return "window" if record.raw == 1 else "classifier"


def case_metrics(records: Sequence, truth: Truth | None = None, end_s: float | None = None,
                 pushed_n: float = PUSHED_N, delay_s: float = DESIGNED_DELAY_S) -> CaseMetrics:
    """The figures of one case; ``truth`` defaults to what the frames' ground truth says."""
    records = list(records)
    spans = frame_spans(records, end_s)
    if truth is None:
        truth = Truth.from_records(records, spans[-1][1] if spans else 0.0)
    unintentional, intentional = truth.of(False), truth.of(True)
    late = [(i.start_s + delay_s, i.end_s) for i in unintentional if i.end_s > i.start_s + delay_s]
    late_intentional = [(i.start_s + delay_s, i.end_s) for i in intentional if i.end_s > i.start_s + delay_s]
    follow = pushed = excess = false_stop = false_stop_late = 0.0
    by_cause = dict.fromkeys(FALSE_STOP_CAUSES, 0.0)
    for r, span in zip(records, spans):
        if r.stiffness == "compliant":
            bad = _overlap_with(span, unintentional)
            follow += bad
            if math.isfinite(r.force_n) and r.force_n > pushed_n:
                pushed += bad
                excess += sum(overlap_s(span[0], span[1], a, b) for a, b in late)
        else:
            stopped = _overlap_with(span, intentional)
            false_stop += stopped
            by_cause[false_stop_cause(r)] += stopped
            false_stop_late += sum(overlap_s(span[0], span[1], a, b) for a, b in late_intentional)
    travel = sum(ee_path_length_m(records, i.start_s, min(i.end_s, spans[-1][1])) for i in unintentional
                 if records and i.start_s < spans[-1][1])
    stiffen = [Latency(t, _first_frame(records, t, truth.period_end(t), want_stiff=True), "onset",
                       truth.period_end(t) - t) for t in truth.stiffen_onsets]
    regain = [Latency(g.t, _first_frame(records, g.t, truth.period_end(g.t), want_stiff=False), g.kind,
                      truth.period_end(g.t) - g.t) for g in truth.regains]
    invalid = sum(not r.valid for r in records) / len(records) if records else 0.0
    return CaseMetrics(follow, pushed, excess, false_stop, float(travel), invalid,
                       truth.total_s(True), truth.total_s(False), stiffen, regain, by_cause, false_stop_late)
