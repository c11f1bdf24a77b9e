"""Every scenario with the safety stop on and off, then the files that compare the two cases.

Each case runs in its own process (PyBullet, the renderer and the encoder are single-threaded),
so `compare` keeps both cores busy. A case writes its frames and video as it goes; once both
cases of a scenario are done, the comparison files (timeline, side-by-side video, GIF, merged
frames) are made in one more process while the next cases run. Stopped by Ctrl-C or SIGTERM,
it ends its workers, writes what finished and raises :class:`demo.runs.pool.Interrupted`.
"""
from __future__ import annotations

import time
from collections import Counter
from concurrent.futures import as_completed
from pathlib import Path

from demo.recording.report_page import write_report_page
from demo.runs.cases import CaseJob, run_one_case, run_one_case_in_worker
from demo.runs.outputs import mark_stopped
from demo.runs.pool import Interrupted, interruptible, stop_now, worker_pool
from demo.safety import CASE_STEMS, CASES

SCENARIOS = ("distracted_guidance", "body_collision")


def write_comparison(out_dir: Path, scenario_spec: str, events: dict) -> dict:
    """The files that compare a scenario's two cases, from what they recorded."""
    from demo import scenarios
    from demo.recording.recorder import case_paths, write_scenario_outputs
    from demo.recording.records import read_frames_csv

    scenario = scenarios.load(scenario_spec)
    scenario_dir = Path(out_dir) / scenario.name
    records = {}
    for stem in CASE_STEMS:
        path = case_paths(scenario_dir, stem).frames_csv
        records[stem] = read_frames_csv(path) if path.is_file() else None
    first, second = (records[stem] for stem in CASE_STEMS)
    if first is None:  # a lone Case 2 takes the first column
        first, second = second, None
    return write_scenario_outputs(scenario_dir, scenario.title, first, second, events)


def _run_in_parallel(case_jobs: list[CaseJob], out_dir: Path, jobs: int, outcome: list) -> None:
    """Cases in ``jobs`` processes; each scenario's comparison files as soon as its two cases are
    done, in one more process, so that the first scenario's encoding overlaps the next cases.
    ``outcome`` collects the finished cases, also when interrupted."""
    remaining = Counter(job.scenario for job in case_jobs)
    cases, comparing = worker_pool(jobs), worker_pool(1)
    comparisons = {}
    try:
        futures = {cases.submit(run_one_case_in_worker, job): job for job in case_jobs}
        for future in as_completed(futures):
            result = future.result()
            outcome.append(result)
            spec = futures[future].scenario
            remaining[spec] -= 1
            if remaining[spec] == 0:
                comparisons[spec] = comparing.submit(write_comparison, out_dir, spec, result[3])
        for future in comparisons.values():
            future.result()
    except BaseException:
        stop_now(cases)
        stop_now(comparing)
        raise
    cases.shutdown()
    comparing.shutdown()


def compare(out_dir: Path, scenario_specs=SCENARIOS, seed: int = 0, train_data: str | None = None,
            jobs: int = 2, video: bool = True, faults: tuple[str, ...] = (), model_file: str | None = None) -> dict:
    """Every scenario with the safety stop on and off; returns the summary (also summary.json)."""
    from demo import scenarios

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    loaded = {spec: scenarios.load(spec) for spec in scenario_specs}
    names = {spec: s.name for spec, s in loaded.items()}
    start = time.perf_counter()
    case_jobs = [CaseJob(spec, case, out_dir, seed, train_data, video, progress_position=i, faults=tuple(faults),
                         model_file=model_file)
                 for i, (spec, case) in enumerate((s, c) for s in scenario_specs for c in CASES)]
    outcome: list = []
    try:
        with interruptible():
            if jobs <= 1:
                for job in case_jobs:
                    outcome.append(run_one_case(job))
                for spec in scenario_specs:
                    write_comparison(out_dir, spec, next(r[3] for r in outcome if r[0] == names[spec]))
            else:
                _run_in_parallel(case_jobs, out_dir, jobs, outcome)
    except Interrupted as stop:
        summary = _write_summaries(out_dir, scenario_specs, names, outcome, finished_only=True)
        write_report_page(out_dir, summary, loaded.values(), paired=True, stopped=stop.signal_name)
        mark_stopped(out_dir, stop.signal_name)
        raise
    summary = _write_summaries(out_dir, scenario_specs, names, outcome)
    write_report_page(out_dir, summary, loaded.values(), paired=True)
    wall = time.perf_counter() - start
    sim = sum(float(c.get("sim_s") or 0.0) for s in summary.values() for c in s.values())
    print(f"{sim:.1f} simulated seconds in {wall:.1f} s wall ({sim / wall:.2f}x real time) -> {out_dir}")
    return summary


def _write_summaries(out_dir: Path, specs, names: dict, outcome: list, finished_only: bool = False) -> dict:
    """summary.json per scenario and for all; after an interruption, the scenarios whose two
    cases both finished also get their comparison files (what finished is kept)."""
    from demo.recording.metrics import write_summary

    order = [names[s] for s in specs]
    summary: dict = {name: {} for name in order}
    for scenario, case, case_summary, _ in sorted(outcome, key=lambda r: (order.index(r[0]), r[1])):
        summary[scenario][case] = case_summary
    if finished_only:
        summary = {name: cases for name, cases in summary.items() if cases}
        for spec in specs:
            if len(summary.get(names[spec], {})) == len(CASES):
                write_comparison(out_dir, spec, next(r[3] for r in outcome if r[0] == names[spec]))
    for name, cases in summary.items():
        write_summary(out_dir / name / "summary.json", {name: cases})
    write_summary(out_dir / "summary.json", summary)
    return summary
