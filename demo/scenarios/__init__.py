"""Demonstration scenarios: one short module each, written with the avatar's scripting API.

A scenario module defines ``SCENARIO = Scenario(...)``: a name, a title, the body build and a
function ``script(seed) -> Script``. The storyboard's marks (``.mark("A")`` ... ``"E"``) become
the event letters of the videos and plots; ``distracted_guidance`` uses D and E as the onset and
the end of the distraction.

To add one, copy ``body_collision.py``, change the script, and run
``phri-demo run <module name> --safety on --out recordings/try``.
"""
from __future__ import annotations

import importlib
import pkgutil
from dataclasses import dataclass
from typing import Any, Callable

from demo.recording.scenario_metrics import GENERIC, resolve
from demo.script import Script
from pipeline.errors import InputError


@dataclass(frozen=True)
class Scenario:
    name: str
    title: str
    script: Callable[[int], Script]
    build: str = "male_p50"
    # What summary.json reports: a callable of the finished case (demo.recording.scenario_metrics;
    # DISTRACTED_GUIDANCE needs marks D and E), or the name of one there.
    metrics: Callable[[Any], dict] = GENERIC

    def __post_init__(self) -> None:
        object.__setattr__(self, "metrics", resolve(self.metrics))


def available() -> list[str]:
    """The scenario modules in this package."""
    return sorted(m.name for m in pkgutil.iter_modules(__path__) if not m.name.startswith("_"))


def load(name: str) -> Scenario:
    """The ``SCENARIO`` of module ``demo.scenarios.<name>``; a clear error for unknown names."""
    if name not in available():
        raise InputError(f"unknown scenario {name!r}; available: {', '.join(available())}")
    module = importlib.import_module(f"{__name__}.{name}")
    scenario = getattr(module, "SCENARIO", None)
    if not isinstance(scenario, Scenario):
        raise InputError(f"demo/scenarios/{name}.py defines no SCENARIO = Scenario(...)")
    return scenario
