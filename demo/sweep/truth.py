"""What the script meant, as time intervals: intentional or not, and the moments that call for
the arm to stiffen or to give way again.

:meth:`Truth.from_script` reads them off the person's :class:`demo.script.Script` exactly
(the intent changes only where an action starts, a glance ends or a bump ends);
:meth:`Truth.from_records` rebuilds them from recorded frames (their ``ground_truth`` and
``gamma``), at the frames' resolution, for recordings without their script.

- a *stiffen onset*: the intent turns unintentional while the person still touches the robot
  (a hand holds it or a body part presses on it): a distraction onset, the eyes going to the
  other hand, a bump while holding;
- a *regain*: the start of an intentional period; ``kind`` is ``"attention"`` when a hand was
  already holding just before (the return of attention), ``"touch"`` when the touch starts it.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

from demo.script import HANDS, Bump, Glance

EPS_S = 1e-9


@dataclass(frozen=True)
class Interval:
    start_s: float
    end_s: float
    intentional: bool

    @property
    def length_s(self) -> float:
        return self.end_s - self.start_s


@dataclass(frozen=True)
class Regain:
    t: float
    kind: str  # "attention" | "touch"


@dataclass(frozen=True)
class Truth:
    intervals: tuple[Interval, ...]   # cover [0, end_s] in order, alternating
    stiffen_onsets: tuple[float, ...]
    regains: tuple[Regain, ...]

    @property
    def end_s(self) -> float:
        return self.intervals[-1].end_s if self.intervals else 0.0

    def total_s(self, intentional: bool) -> float:
        return sum(i.length_s for i in self.intervals if i.intentional == intentional)

    def of(self, intentional: bool) -> list[Interval]:
        return [i for i in self.intervals if i.intentional == intentional]

    def period_end(self, t: float) -> float:
        """End of the interval holding ``t``."""
        for i in self.intervals:
            if i.start_s <= t < i.end_s:
                return i.end_s
        return self.end_s

    @classmethod
    def from_flags(cls, times: Sequence[float], flags: Sequence[bool], end_s: float,
                   touching: Sequence[bool]) -> Truth:
        """Intervals from piecewise-constant flags starting at ``times`` (``touching[k]``: the
        person touches the robot on [times[k], times[k+1]))."""
        intervals: list[Interval] = []
        onsets: list[float] = []
        regains: list[Regain] = []
        for k, (t, flag) in enumerate(zip(times, flags)):
            t_next = times[k + 1] if k + 1 < len(times) else end_s
            if t_next <= t:
                continue
            if intervals and intervals[-1].intentional == flag:
                last = intervals[-1]
                intervals[-1] = Interval(last.start_s, t_next, flag)
                continue
            if intervals:  # a change at t
                if flag:
                    regains.append(Regain(t, "attention" if touching[k - 1] else "touch"))
                elif touching[k]:
                    onsets.append(t)
            elif flag:
                regains.append(Regain(t, "touch"))
            intervals.append(Interval(t, t_next, bool(flag)))
        return cls(tuple(intervals), tuple(onsets), tuple(regains))

    @classmethod
    def from_script(cls, script, end_s: float) -> Truth:
        changes = {0.0}
        for action in script.actions:
            changes.add(float(action.t))
            if isinstance(action, (Glance, Bump)):
                changes.add(float(action.t + action.duration))
        times = sorted(t for t in changes if 0.0 <= t < end_s)
        flags = [bool(script.intent(t)) for t in times]
        touching = [any(script.hand_engaged(h, t) for h in HANDS) or script.bumping(t) for t in times]
        return cls.from_flags(times, flags, end_s, touching)

    @classmethod
    def from_records(cls, records, end_s: float | None = None) -> Truth:
        """From the frames alone: a pad reading a touch (``gamma == 1``) stands for touching."""
        times = [r.t for r in records]
        if end_s is None:
            end_s = default_end_s(times)
        touching = [r.gamma == 1.0 for r in records]
        return cls.from_flags(times, [r.ground_truth for r in records], end_s, touching)


def default_end_s(times: Sequence[float]) -> float:
    """Where the last frame's interval ends when nobody says: one typical frame period on."""
    if not times:
        return 0.0
    if len(times) == 1:
        return times[0]
    periods = sorted(b - a for a, b in zip(times, times[1:]))
    return times[-1] + periods[len(periods) // 2]


def overlap_s(a0: float, a1: float, b0: float, b1: float) -> float:
    return max(0.0, min(a1, b1) - max(a0, b0))
