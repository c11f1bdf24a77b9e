"""A sweep from start to end: the tasks still missing, run on a backend, written as they finish,
then the summary and the report from every row of the folder that belongs to this sweep."""
from __future__ import annotations

import json
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from demo.safety import CASE_STEMS
from demo.sweep.config import SweepConfig, check_out_dir
from demo.sweep.episodes import SweepEpisode, draw_episode, fault_window
from demo.sweep.files import (CSV_NAME, DETAILS_NAME, ERRORS_NAME, REPORT_NAME, SUMMARY_NAME, SweepWriter,
                              check_settings, read_details, read_rows, write_in_order, write_settings)
from demo.sweep.worker import PairFailure, PairTask


def plan_tasks(config: SweepConfig, episodes: list[SweepEpisode], done: dict) -> list[PairTask]:
    """One task per (episode, fault) with a row still missing; ordered by episode, then fault."""
    tasks = []
    for episode in episodes:
        for choice in config.faults:
            missing = tuple(c for c in CASE_STEMS if (episode.index, episode.seed, choice.spec, c) not in done)
            if not missing:
                continue
            window = None
            if not choice.is_none:
                window = choice.window or fault_window(config.seed, episode, choice.spec)
            tasks.append(PairTask(episode.index, episode.seed, episode.plan, choice.spec, choice.spec_with(window),
                                  window, missing, config.physics_hz, config.pipeline_hz))
    return tasks


@dataclass
class RunningFigures:
    """What the progress bar shows: totals over the pairs finished in this run."""

    pairs: int = 0
    cases: int = 0  # rows run: a pair resumed with one case missing runs one
    excess: dict = field(default_factory=lambda: {c: 0.0 for c in CASE_STEMS})
    false_stop: dict = field(default_factory=lambda: {c: 0.0 for c in CASE_STEMS})
    hits: dict = field(default_factory=lambda: {c: 0 for c in CASE_STEMS})
    errors: int = 0
    crashed: int = 0

    def add(self, rows: list[dict]) -> None:
        self.pairs += 1
        self.cases += len(rows)
        for row in rows:
            c = row["case"]
            self.excess[c] += row["unsafe_follow_pushed_excess_s"]
            self.false_stop[c] += row["false_stop_s"]
            self.hits[c] += row["tool_workpiece_contact"]
            self.errors += row["errors"]

    def postfix(self) -> str:
        return (f"pushed excess c1 {self.excess['case1']:.1f}s c2 {self.excess['case2']:.1f}s | "
                f"false stop c1 {self.false_stop['case1']:.1f}s | hits c1 {self.hits['case1']} c2 {self.hits['case2']}"
                f" | errors {self.errors}" + (f" | crashed {self.crashed}" if self.crashed else ""))


@dataclass
class SweepOutcome:
    summary: dict
    pairs_run: int
    pairs_skipped: int
    crashed: list[PairFailure]
    interrupted: bool
    wall_s: float
    out: Path

    @property
    def exit_code(self) -> int:
        return 130 if self.interrupted else (1 if self.crashed else 0)


def run_sweep(config: SweepConfig, out: Path, progress: bool = True) -> SweepOutcome:
    from tqdm import tqdm

    from demo.sweep.backends import run_tasks

    out = check_out_dir(out)
    settings = config.settings  # draws plans and reads the robot's data: once
    check_settings(out, settings)
    done = read_rows(out / CSV_NAME)
    _warn_of_older_spellings(done, config)
    episodes = [draw_episode(config.seed, i, config.seconds) for i in range(config.episodes)]
    tasks = plan_tasks(config, episodes, done)
    skipped = len(episodes) * len(config.faults) - len(tasks)
    write_settings(out, settings)
    figures, crashed, interrupted = RunningFigures(), [], False
    start = time.perf_counter()
    with SweepWriter(out) as writer, tqdm(total=len(tasks), unit="pair", desc="pairs", disable=not progress,
                                          file=sys.stderr, dynamic_ncols=True) as bar:
        try:
            for result in run_tasks(tasks, config.backend, config.jobs, config.address):
                if isinstance(result, PairFailure):
                    crashed.append(result)
                    figures.crashed += 1
                    _log_failure(out / ERRORS_NAME, result)
                else:
                    writer.write(result.rows, result.details)
                    figures.add(result.rows)
                bar.update(1)
                bar.set_postfix_str(figures.postfix(), refresh=True)
        except KeyboardInterrupt:
            interrupted = True
    wall = time.perf_counter() - start
    rows = write_in_order(out)
    previous = _previous_summary(out)
    # over every run that filled this folder: the pairs (two cases each) and the time they took,
    # so a resume that ran half a pair in a second does not read as 48 pairs a minute
    before = previous.get("run") if isinstance(previous.get("run"), dict) else {}
    cases_total = figures.cases + _count(before.get("cases_run_total"))
    wall_total = wall + (_count(before.get("wall_s_total")) if before.get("cases_run_total") else 0.0)
    throughput = cases_total / 2 / wall_total * 60.0 if cases_total and wall_total > 0 else None
    run = {"pairs_run": figures.pairs, "cases_run": figures.cases, "pairs_already_done": skipped,
           "crashed_pairs": len(crashed), "wall_s": round(wall, 3), "cases_run_total": cases_total,
           "wall_s_total": round(wall_total, 3), "backend": config.backend, "jobs": config.jobs,
           "interrupted": interrupted}
    outside = _rows_not_asked(rows, config, episodes)
    if outside:
        run["rows_not_in_summary"] = outside
        print(f"note: {out / CSV_NAME} also holds {outside} rows of episodes or faults not asked for this time; "
              "the summary and report leave them out", file=sys.stderr)
    if not tasks:  # all done before: the outputs are made again, with the run figures measured then
        throughput = previous.get("throughput_pairs_per_min")
        if not isinstance(throughput, (int, float)) or isinstance(throughput, bool):
            throughput = None
        if isinstance(previous.get("run"), dict):
            run = dict(previous["run"])  # the run that made the rows
        run["throughput_from_previous_run"] = throughput is not None
        if outside:
            run["rows_not_in_summary"] = outside
    summary = write_outputs(config, out, episodes, throughput, run=run, settings=settings)
    return SweepOutcome(summary, figures.pairs, skipped, crashed, interrupted, wall, out)


def write_outputs(config: SweepConfig, out: Path, episodes: list[SweepEpisode], throughput: float | None,
                  run: dict, settings: dict) -> dict:
    """``settings``: ``config.settings``, computed once by the caller (they draw plans and read
    the robot's data)."""
    from demo.recording.metrics import write_summary
    from demo.sweep.report import write_report
    from demo.sweep.summary import build_summary, pairs_from

    rows, details = read_rows(out / CSV_NAME, notes=False), read_details(out / DETAILS_NAME)
    faults = [c.spec for c in config.faults]
    keys = [(e.index, e.seed, f) for e in episodes for f in faults]
    pairs = pairs_from(rows, details, keys)
    settings = {**settings, "episodes": config.episodes, "faults": faults,
                "rates": f"physics {config.physics_hz:g} Hz, pipeline {config.pipeline_hz:g} Hz, no video"}
    summary = build_summary(pairs, faults, settings, throughput, run)
    write_summary(out / SUMMARY_NAME, summary)
    if pairs:
        write_report(out / REPORT_NAME, summary, pairs, faults)
    return summary


def _warn_of_older_spellings(done: dict, config: SweepConfig) -> None:
    """Rows of a folder made before faults had one spelling (``camera_drop@1.0-3.0``) keep their
    name, and the same fault asked for now (``camera_drop@1-3``) runs again: say so."""
    from demo.sweep.config import NO_FAULT, parse_fault_choice
    from pipeline.errors import InputError

    asked = {c.spec for c in config.faults}
    for name in sorted({key[2] for key in done} - asked - {NO_FAULT}):
        try:
            spelled = parse_fault_choice(name, config.seconds).spec
        except InputError:
            continue
        if spelled in asked:
            print(f"note: the rows of {name!r} here are {spelled!r} spelled as before; they are not reused, and "
                  f"{spelled!r} runs again under its one spelling", file=sys.stderr)


def _count(value) -> float:
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) and value > 0 else 0.0


def _rows_not_asked(rows: dict, config: SweepConfig, episodes) -> int:
    """Rows of sweep.csv outside the episodes and faults of this call (a resume with fewer)."""
    asked_faults = {c.spec for c in config.faults}
    asked_episodes = {e.index for e in episodes}
    return sum(1 for r in rows.values() if r["episode"] not in asked_episodes or r["fault"] not in asked_faults)


def _previous_summary(out: Path) -> dict:
    """The folder's summary.json as a dict ({} when there is none, or it cannot be read)."""
    try:
        previous = json.loads((out / SUMMARY_NAME).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    return previous if isinstance(previous, dict) else {}


def _log_failure(path: Path, failure: PairFailure) -> None:
    t = failure.task
    with path.open("a", encoding="utf-8") as f:
        f.write(f"--- episode {t.episode} (seed {t.seed}), fault {t.fault}, cases {','.join(t.cases)}\n")
        f.write(failure.traceback.rstrip() + "\n")
