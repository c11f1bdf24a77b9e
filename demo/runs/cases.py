"""One case of a scenario into ``OUT/<scenario>/``: frames, video, the case's summary."""
from __future__ import annotations

import json
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from demo.case import CaseConfig, CaseResult, run_case
from demo.recording.case_video import VideoConfig
from demo.recording.metrics import to_json_safe
from demo.safety import Case
from demo.sensors.faults import parse_fault
from pipeline.errors import USER_ERRORS, InputError


@dataclass(frozen=True)
class CaseJob:
    scenario: str  # a module name in demo/scenarios, or the path of a scenario file
    case: Case
    out_dir: Path
    seed: int = 0
    train_data: str | None = None  # train the robot's kNN-11 on this CSV (None: the committed data)
    video: bool = True
    progress_position: int = 0
    faults: tuple[str, ...] = ()  # fault specs (demo.sensors.faults), the same for both cases
    model_file: str | None = None  # a model file written by `phri-demo train` (instead of train_data)


def robot_model(job: CaseJob):
    """The robot's classifier and, with the default model, the full-feature one beside it."""
    from demo.classifier import FullFeatureClassifier, train_robot_model
    from pipeline.model_io import load_model

    if job.model_file is not None:
        return load_model(job.model_file), None
    model = train_robot_model(job.train_data)
    return model, (FullFeatureClassifier.load() if job.train_data is None else None)


def run_one_case(job: CaseJob) -> tuple[str, str, dict, dict]:
    """Run a case into ``out_dir/<scenario>/``; returns (scenario, case, summary, events)."""
    from demo import scenarios
    from demo.recording.metrics import write_summary
    from demo.recording.recorder import CaseRecorder

    scenario = scenarios.load(job.scenario)
    model, full = robot_model(job)
    config = CaseConfig(case=job.case, seed=job.seed, video=VideoConfig() if job.video else None,
                        progress_position=job.progress_position, faults=tuple(parse_fault(f) for f in job.faults))
    scenario_dir = Path(job.out_dir) / scenario.name
    scenario_dir.mkdir(parents=True, exist_ok=True)
    stem = job.case.file_stem
    with CaseRecorder.for_case(scenario_dir, job.case, video=config.video) as rec:
        result = run_case(scenario, config, model, full, recorder=rec)
    summary = {**scenario_numbers(scenario, result), **fail_safe_counts(result, config.faults)}
    # what every case reports whatever its scenario's metrics (the comparison sums the sim time)
    summary.setdefault("wall_s", result.wall_s)
    summary.setdefault("sim_s", result.sim_s)
    write_summary(scenario_dir / f"{stem}_summary.json", {scenario.name: {stem: summary}})
    (scenario_dir / f"{stem}_events.json").write_text(json.dumps(result.events, indent=2) + "\n")
    return scenario.name, stem, summary, result.events


def scenario_numbers(scenario, result) -> dict:
    """The scenario's own numbers for summary.json. A user's metrics function that fails, or
    returns something other than a mapping, costs its numbers (``metrics_error`` says why and a
    warning names it), not the case: the frames, plots and videos are already written."""
    try:
        numbers = scenario.metrics(result)
        if not isinstance(numbers, Mapping):
            raise TypeError(f"it returned a {type(numbers).__name__}, not a dict")
        return to_json_safe(dict(numbers), "metrics")  # what summary.json can hold, checked now
    except Exception as exc:  # noqa: BLE001 -- the user's function, after the simulation
        problem = f"{type(exc).__name__}: {exc}"
        warnings.warn(f"scenario {scenario.name!r}: its metrics failed ({problem}); summary.json has "
                      "metrics_error instead of its numbers", stacklevel=2)
        return {"metrics_error": problem}


def run_one_case_in_worker(job: CaseJob):
    """:func:`run_one_case` for a worker process: a user error comes back as a plain
    InputError with its message (some error types cannot be rebuilt in the parent)."""
    try:
        return run_one_case(job)
    except USER_ERRORS as exc:
        raise InputError(str(exc)) from None


def fail_safe_counts(result: CaseResult, faults) -> dict:
    """What went wrong in a case and how the fail-safe took it: the faults (parsed, as the case
    ran them) that acted, the frames
    that could not be used, the exceptions caught, the watchdog's interventions, the reaches
    that did not reach (then the scenario's numbers are not to be trusted)."""
    invalid = sum(not r.valid for r in result.records)
    misses = [m.to_dict() for m in getattr(result, "reach_misses", ())]
    # a compare's fault window may start after a shorter scenario's end, or its delay outlast
    # it: such a fault did not act there
    return {"faults": [f.spec for f in faults if f.acts_within(result.sim_s)], "invalid_frames": invalid,
            "invalid_fraction": invalid / len(result.records) if result.records else None,
            "errors": result.errors, "refused_frames": result.refused_frames, "watchdog_trips": result.watchdog_trips,
            "reach_misses": misses, "numbers_valid": not misses}
