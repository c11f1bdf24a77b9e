"""What a scenario's summary.json reports: each scenario names its metrics, a callable here.

A metric set is called with a finished case (a :class:`demo.case.CaseResult`) and returns the
summary's numbers; ``marks`` are the storyboard marks it needs, checked before the case runs.
Write your own for a new scenario: any ``f(result) -> dict`` works as ``Scenario(metrics=f)``.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

from demo.recording import metrics as m


@dataclass(frozen=True)
class ScenarioMetrics:
    name: str
    summarize: Callable[[Any], dict]
    marks: tuple[str, ...] = ()

    def __call__(self, result) -> dict:
        missing = [k for k in self.marks if k not in result.events]
        if missing:
            raise ValueError(f"scenario {result.scenario}: its metrics {self.name!r} need the script's marks "
                             f"{list(self.marks)}, missing {missing}")
        return self.summarize(result)


def _distracted_guidance(result) -> dict:
    return m.distracted_guidance_summary(
        result.records, distraction_onset_s=result.events["D"], attention_return_s=result.events["E"],
        tool_contacts=result.tool_contacts, wall_s=result.wall_s, sim_s=result.sim_s)


def _body_collision(result) -> dict:
    return m.body_collision_summary(result.records, wall_s=result.wall_s, sim_s=result.sim_s)


def _generic(result) -> dict:
    """Any scenario: frame accuracy overall and per marked phase (from one mark to the next),
    and whether the tool hit the workpiece."""
    contacts = [float(c.t if hasattr(c, "t") else c[0]) for c in result.tool_contacts]
    return {"tool_workpiece_contact": bool(contacts), "first_contact_s": min(contacts) if contacts else None,
            "frame_accuracy": m.frame_accuracy(result.records),
            "phase_accuracy": phase_accuracy(result.records, result.events),
            "n_frames": len(result.records), "wall_s": result.wall_s, "sim_s": result.sim_s}


def phase_accuracy(records, events: dict) -> dict:
    """Frame accuracy of the smoothed decision within each marked phase: ``{"A": 0.9, ...}``
    (a phase runs from its mark to the next; None when it holds no frame)."""
    marks = sorted((t, label) for label, t in events.items())
    out = {}
    for i, (start, label) in enumerate(marks):
        end = marks[i + 1][0] if i + 1 < len(marks) else float("inf")
        out[label] = m.frame_accuracy([r for r in records if start <= r.t < end])
    return out


DISTRACTED_GUIDANCE = ScenarioMetrics("distracted_guidance", _distracted_guidance, marks=("D", "E"))
BODY_COLLISION = ScenarioMetrics("body_collision", _body_collision)
GENERIC = ScenarioMetrics("generic", _generic)
BY_NAME = {s.name: s for s in (DISTRACTED_GUIDANCE, BODY_COLLISION, GENERIC)}


def resolve(metrics) -> Callable[[Any], dict]:
    """A metric set from a callable, or from one of the names above (older scenario files)."""
    if callable(metrics):
        return metrics
    if metrics in BY_NAME:
        return BY_NAME[metrics]
    raise ValueError(f"unknown scenario metrics {metrics!r}; give a callable or one of {', '.join(BY_NAME)}")
