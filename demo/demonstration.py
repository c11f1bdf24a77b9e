"""The demonstrations people run: one case (`phri-demo run`) or all of them paired (`compare`).

Each case runs in its own process (PyBullet, the renderer and the encoder are single-threaded),
so `compare` keeps both cores busy. A case writes its frames and video as it goes; once both
cases of a scenario are done, the comparison files (timeline, side-by-side video, GIF, merged
frames) and the summary are written from what the cases recorded.
"""
from __future__ import annotations

import json
import multiprocessing
import time
from collections import Counter
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path

from demo.case import CaseConfig, CaseResult, run_case
from demo.recording.case_video import VideoConfig
from demo.safety import CASE_STEMS, CASES, Case
from demo.sensors.faults import parse_fault

SCENARIOS = ("distracted_guidance", "body_collision")


@dataclass(frozen=True)
class CaseJob:
    scenario: str
    case: Case
    out_dir: Path
    seed: int = 0
    train_data: str | None = None
    video: bool = True
    progress_position: int = 0
    faults: tuple[str, ...] = ()  # fault specs (demo.sensors.faults), the same for both cases


def run_one_case(job: CaseJob) -> tuple[str, str, dict, dict]:
    """Run a case into ``out_dir/<scenario>/``; returns (scenario, case, summary, events)."""
    from demo import scenarios
    from demo.recording.metrics import write_summary
    from demo.recording.recorder import CaseRecorder
    from demo.classifier import FullFeatureClassifier, train_robot_model

    scenario = scenarios.load(job.scenario)
    model = train_robot_model(job.train_data)
    full = FullFeatureClassifier.load() if job.train_data is None else None
    config = CaseConfig(case=job.case, seed=job.seed, video=VideoConfig() if job.video else None,
                        progress_position=job.progress_position, faults=tuple(parse_fault(f) for f in job.faults))
    scenario_dir = Path(job.out_dir) / scenario.name
    scenario_dir.mkdir(parents=True, exist_ok=True)
    stem = job.case.file_stem
    with CaseRecorder.for_case(scenario_dir, job.case, video=config.video) as rec:
        result = run_case(scenario, config, model, full, recorder=rec)
    summary = {**scenario.metrics(result), **fail_safe_counts(result, job.faults)}
    write_summary(scenario_dir / f"{stem}_summary.json", {scenario.name: {stem: summary}})
    (scenario_dir / f"{stem}_events.json").write_text(json.dumps(result.events, indent=2) + "\n")
    return scenario.name, stem, summary, result.events


def fail_safe_counts(result: CaseResult, faults) -> dict:
    """What went wrong in a case and how the fail-safe took it: the faults asked for, the frames
    that could not be used, the exceptions caught, the watchdog's interventions."""
    invalid = sum(not r.valid for r in result.records)
    return {"faults": list(faults), "invalid_frames": invalid,
            "invalid_fraction": invalid / len(result.records) if result.records else None,
            "errors": result.errors, "watchdog_trips": result.watchdog_trips}


def write_comparison(out_dir: Path, scenario_name: str, events: dict) -> dict:
    """The files that compare a scenario's two cases, from what they recorded."""
    from demo import scenarios
    from demo.recording.recorder import case_paths, write_scenario_outputs
    from demo.recording.records import read_frames_csv

    scenario = scenarios.load(scenario_name)
    scenario_dir = Path(out_dir) / scenario_name
    records = {}
    for stem in CASE_STEMS:
        path = case_paths(scenario_dir, stem).frames_csv
        records[stem] = read_frames_csv(path) if path.is_file() else None
    first, second = (records[stem] for stem in CASE_STEMS)
    if first is None:  # a lone Case 2 takes the first column
        first, second = second, None
    return write_scenario_outputs(scenario_dir, scenario.title, first, second, events)


def _run_in_parallel(case_jobs: list[CaseJob], out_dir: Path, jobs: int) -> list:
    """Cases in ``jobs`` processes; each scenario's comparison files as soon as its two cases are
    done, in one more process, so that the first scenario's encoding overlaps the next cases."""
    # Fresh interpreters ("spawn"): PyBullet and its renderers do not like being forked.
    context = multiprocessing.get_context("spawn")
    remaining = Counter(job.scenario for job in case_jobs)
    outcome, comparisons = [], []
    with ProcessPoolExecutor(jobs, mp_context=context) as cases, \
            ProcessPoolExecutor(1, mp_context=context) as comparing:
        for future in as_completed([cases.submit(run_one_case, job) for job in case_jobs]):
            scenario, case, case_summary, events = future.result()
            outcome.append((scenario, case, case_summary, events))
            remaining[scenario] -= 1
            if remaining[scenario] == 0:
                comparisons.append(comparing.submit(write_comparison, out_dir, scenario, events))
        for future in comparisons:
            future.result()
    return outcome


def compare(out_dir: Path, scenario_names=SCENARIOS, seed: int = 0, train_data: str | None = None,
            jobs: int = 2, video: bool = True, faults: tuple[str, ...] = ()) -> dict:
    """Every scenario with the safety stop on and off; returns the summary (also summary.json)."""
    from demo.recording.metrics import write_summary

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    case_jobs = [CaseJob(name, case, out_dir, seed, train_data, video, progress_position=i, faults=tuple(faults))
                 for i, (name, case) in enumerate((n, c) for n in scenario_names for c in CASES)]
    if jobs <= 1:
        outcome = [run_one_case(job) for job in case_jobs]
        for name in scenario_names:
            write_comparison(out_dir, name, next(r[3] for r in outcome if r[0] == name))
    else:
        outcome = _run_in_parallel(case_jobs, out_dir, jobs)
    summary: dict = {name: {} for name in scenario_names}
    for scenario, case, case_summary, _ in sorted(outcome, key=lambda r: (scenario_names.index(r[0]), r[1])):
        summary[scenario][case] = case_summary
    for name in scenario_names:
        write_summary(out_dir / name / "summary.json", {name: summary[name]})
    write_summary(out_dir / "summary.json", summary)
    from demo.recording.report_page import write_report_page
    write_report_page(out_dir, summary, scenario_names)
    wall = time.perf_counter() - start
    sim = sum(c["sim_s"] for s in summary.values() for c in s.values())
    print(f"{sim:.1f} simulated seconds in {wall:.1f} s wall ({sim / wall:.2f}x real time) -> {out_dir}")
    return summary
