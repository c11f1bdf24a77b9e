"""A drawn episode as plain data: the script calls, the interaction segments, the person's build."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from demo.scenarios import Scenario
from demo.script import Script


@dataclass(frozen=True)
class ScriptCall:
    """One call on a :class:`Script` at time ``t``: ``script.at(t).<method>(*args, **kwargs)``."""

    t: float
    method: str
    args: tuple = ()
    kwargs: tuple[tuple[str, Any], ...] = ()


@dataclass(frozen=True)
class Segment:
    """One interaction of an episode, for the dataset's sidecar and for reading the data."""

    start_s: float
    end_s: float
    kind: str
    detail: str


@dataclass(frozen=True)
class EpisodePlan:
    """A drawn episode as data; :meth:`script` turns it into the person's timeline."""

    build: str
    duration_s: float
    task_pois: tuple[str, ...]
    fixation_jitter_rad: float
    calls: tuple[ScriptCall, ...]
    segments: tuple[Segment, ...]
    faults: tuple[str, ...] = ()  # sensor faults of the episode (demo.sensors.faults specs)

    def script(self, seed: int = 0) -> Script:
        script = Script(seed, task_pois=self.task_pois, fixation_jitter_rad=self.fixation_jitter_rad)
        for call in self.calls:
            getattr(script.at(call.t), call.method)(*call.args, **dict(call.kwargs))
        return script.end_at(self.duration_s)

    def scenario(self, name: str) -> Scenario:
        kinds = ", ".join(s.kind for s in self.segments) or "idle"
        return Scenario(name, f"random episode ({self.build}: {kinds})", self.script, build=self.build)

    def activity(self, t: float) -> str:
        """The interaction running at ``t`` ("idle" between them)."""
        for segment in self.segments:
            if segment.start_s <= t < segment.end_s:
                return segment.kind
        return "idle"
