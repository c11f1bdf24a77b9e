"""Readings with identity and age, and the chain of wrappers each stream passes through.

After robosuite's observables (sensor, corrupter, delayer): the producer makes a
:class:`Reading`, the chain hands it to each active :class:`Fault` in turn, and the consumer gets
what comes out, or nothing (``None``: the reading was lost).
"""
from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field, replace
from typing import Any, Sequence

import numpy as np

STREAMS = ("pads", "camera", "pose", "gaze")


@dataclass(frozen=True)
class Reading:
    """One sensor reading. ``seq`` is the producer's count (a repeated ``seq`` is the same
    reading delivered again); ``capture_t`` is when the sensor captured it (simulation clock, s)."""

    stream: str
    seq: int
    capture_t: float
    value: Any

    def with_value(self, value) -> Reading:
        return replace(self, value=value)


@dataclass
class Fault:
    """A fault on one stream, active in ``[t0, t1)`` (the whole run by default).

    Subclasses set ``stream`` and override :meth:`apply`; ``spec`` is the text it was parsed from
    (``camera_freeze@11-15.5``), which files and overlays show. A fault may keep state (a frozen
    frame, a delay buffer): :meth:`reset` clears it between runs.
    """

    t0: float = -math.inf
    t1: float = math.inf
    spec: str = ""
    stream = ""

    def active(self, t: float) -> bool:
        return self.t0 <= t < self.t1

    def acts_within(self, duration_s: float) -> bool:
        """Whether the fault can change anything in a run of ``duration_s`` (its window starts
        before the end); a fault that never would is refused, or not listed as having acted."""
        return self.t0 < duration_s

    def apply(self, reading: Reading, t: float, rng: np.random.Generator) -> Reading | None:
        raise NotImplementedError

    def reset(self) -> None:
        pass


class SensorChain:
    """One stream's wrappers. ``push(reading, t)`` returns what reaches the consumer at time t.

    Each fault is handed every reading (also outside its window, so a delay buffer stays filled
    and a freeze knows the last frame); it changes only those inside its window.
    """

    def __init__(self, stream: str, faults: Sequence[Fault] = (), rng: np.random.Generator | None = None):
        if stream not in STREAMS:
            raise ValueError(f"unknown sensor stream {stream!r}; streams: {', '.join(STREAMS)}")
        wrong = [f.spec or type(f).__name__ for f in faults if f.stream != stream]
        if wrong:
            raise ValueError(f"faults {wrong} do not act on the {stream} stream")
        self.stream = stream
        self.faults = list(faults)
        self.rng = rng if rng is not None else np.random.default_rng(0)

    def push(self, reading: Reading, t: float) -> Reading | None:
        for fault in self.faults:
            reading = fault.apply(reading, t, self.rng)
            if reading is None:
                return None
        return reading

    def active_faults(self, t: float) -> list[Fault]:
        return [f for f in self.faults if f.active(t)]

    def reset(self) -> None:
        for fault in self.faults:
            fault.reset()


@dataclass
class SensorSuite:
    """The four chains of one robot; built from a list of faults, each routed to its stream.
    Each stream's faults draw from a generator of their own, so adding a fault on one stream
    changes no other stream's randomness."""

    chains: dict[str, SensorChain] = field(default_factory=dict)

    @classmethod
    def build(cls, faults: Sequence[Fault] = (), seed: int = 0) -> SensorSuite:
        """A suite of fresh copies of ``faults``: a fault keeps state (a frozen frame, a delay
        queue, a dead bus's last values), and a run that shared it with the run before would
        start from that run's readings, stamped in what is now the future."""
        seeds = np.random.SeedSequence(seed).spawn(len(STREAMS))
        faults = [copy.deepcopy(f) for f in faults]
        for fault in faults:
            fault.reset()
        return cls({s: SensorChain(s, [f for f in faults if f.stream == s], np.random.default_rng(ss))
                    for s, ss in zip(STREAMS, seeds)})

    def push(self, stream: str, reading: Reading, t: float) -> Reading | None:
        return self.chains[stream].push(reading, t)

    @property
    def faults(self) -> list[Fault]:
        return [f for chain in self.chains.values() for f in chain.faults]

    def active_faults(self, t: float) -> list[Fault]:
        return [f for chain in self.chains.values() for f in chain.active_faults(t)]

    def active_label(self, t: float) -> str:
        """The faults acting at t, as their specs joined by ``+`` (``""`` when none)."""
        return "+".join(f.spec for f in self.active_faults(t))

    def reset(self) -> None:
        for chain in self.chains.values():
            chain.reset()
