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
import importlib.util
import os
import pkgutil
import re
import sys
from pathlib import Path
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
        name = self.name
        # the name is the scenario's output folder: one plain path segment
        if not isinstance(name, str) or not name.strip() or name in (".", "..") or any(c in name for c in "/\\\0"):
            raise ValueError(f"Scenario name must be a plain folder name (no '/', not '.' or '..'), got {name!r}")
        from demo.runs.outputs import TOP_FILES

        if name in TOP_FILES:  # the run folder's own files: the scenario's folder would collide with one
            raise ValueError(f"Scenario name {name!r} is the name of a file every run writes "
                             f"({', '.join(TOP_FILES)}); choose another")
        if not isinstance(self.build, str):
            raise ValueError(f"Scenario build must be a build's name (demo/human/builds.py), got {self.build!r}")
        object.__setattr__(self, "metrics", resolve(self.metrics))


def available() -> list[str]:
    """The scenario modules in this package."""
    return sorted(m.name for m in pkgutil.iter_modules(__path__) if not m.name.startswith("_"))


def is_path(name: str) -> bool:
    """A scenario given as a file (``~/my_scenarios/x.py``) rather than a module name here."""
    return str(name).endswith(".py") or "/" in str(name) or os.sep in str(name)


def load(name: str, in_cell: bool = False) -> Scenario:
    """The ``SCENARIO`` of module ``demo.scenarios.<name>``, or of the Python file ``name``;
    checked before any simulation (see :func:`check`), with one clear error. ``in_cell`` also
    sets its person up in a bare cell (:func:`check_in_cell`): what the commands do once, before
    any work, not every later load of the same scenario (each case's worker loads it again)."""
    if is_path(name):
        return check(_load_file(Path(name).expanduser()), Path(name).stem, str(name), in_cell)
    if name not in available():
        raise InputError(f"unknown scenario {name!r}; available: {', '.join(available())} "
                         "(or give the path of a scenario file, e.g. ~/my_scenarios/x.py)")
    module = importlib.import_module(f"{__name__}.{name}")
    return check(getattr(module, "SCENARIO", None), name, f"demo/scenarios/{name}.py", in_cell)


def _load_file(path: Path):
    if not path.is_file():
        raise InputError(f"scenario file not found: {path}")
    if path.suffix != ".py":
        raise InputError(f"{path}: a scenario file is Python (a .py file defining SCENARIO = Scenario(...))")
    # a module name of its own, so two files called x.py in different folders do not collide
    module_name = f"phri_scenario_{abs(hash(str(path.resolve())))}"
    spec = importlib.util.spec_from_file_location(module_name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[module_name] = module  # dataclasses and pickling look the module up here
    try:
        spec.loader.exec_module(module)
    except Exception as exc:  # noqa: BLE001 -- a user's file: say where it broke, in one line
        del sys.modules[module_name]
        raise InputError(f"{path}: cannot load the scenario: {type(exc).__name__}: {exc}") from None
    return getattr(module, "SCENARIO", None)


def check(scenario, stem: str, where: str, in_cell: bool = False) -> Scenario:
    """A scenario that will run to the end: defined, named as its file, its script builds, and
    its script has the marks its metrics need (``in_cell``: and the names it uses exist)."""
    if not isinstance(scenario, Scenario):
        raise InputError(f"{where} defines no SCENARIO = Scenario(...)")
    if scenario.name != stem:
        raise InputError(f"{where}: SCENARIO is named {scenario.name!r} but the file is {stem!r}; "
                         f"the output folder and the summary take the name, so they must match")
    try:
        script = scenario.script(0)
    except Exception as exc:  # noqa: BLE001 -- the user's script, before any simulation
        raise InputError(f"{where}: script(seed) fails: {type(exc).__name__}: {exc}") from None
    if not isinstance(script, Script):
        raise InputError(f"{where}: script(seed) must return a demo.script.Script, got {type(script).__name__}")
    if not script.duration > 0:  # one frame at t = 0 "scored" a frame accuracy of 100 %
        raise InputError(f"{where}: the scenario lasts {script.duration:g} s (no action takes time); "
                         "give it a length with end_at(...)")
    late = script.beyond_end()
    if late:
        first = late[0]
        action = re.sub(r"(?<!^)(?=[A-Z])", "_", type(first).__name__).lower()  # LookAway -> look_away
        what = f"mark {first.label!r}" if action == "mark" else action
        raise InputError(f"{where}: {what} at t={first.t:g} s starts at or after end_at({script.duration:g}) and would "
                         f"never happen ({len(late)} such); move it earlier or end the scenario later")
    marks = {label for _, label in script.events()}
    missing = [m for m in getattr(scenario.metrics, "marks", ()) if m not in marks]
    if missing:
        raise InputError(f"{where}: its metrics {getattr(scenario.metrics, 'name', '')!r} need the marks "
                         f"{list(scenario.metrics.marks)} in the script, missing {missing}")
    if in_cell:
        check_in_cell(scenario, script, where)
    return scenario


def check_in_cell(scenario: Scenario, script: Script, where: str) -> None:
    """The names a script uses mean something in the cell (robot links, points of interest, body
    parts, the build): the person is set up in a bare world, as a run will, so a misspelled name
    is one line now rather than an error once the output folder is written."""
    from demo.cell.world import World, WorldConfig
    from demo.human.person import ScriptedHuman
    from demo.human.targets import OWN_HANDS

    try:
        with World(WorldConfig(physics_hz=250.0, static_layer=False, recolour_pads=False)) as world:
            known = set(world.pois.names()) | set(OWN_HANDS)
            unknown = [name for name in script.task_pois if name not in known]
            if unknown:
                raise ValueError(f"task_pois {unknown} are not points of interest; choose from {sorted(known)}")
            ScriptedHuman(world, script, build=scenario.build)
    except ValueError as exc:
        raise InputError(f"{where}: {exc}") from None
