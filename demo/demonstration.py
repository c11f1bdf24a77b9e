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
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, replace
from pathlib import Path

from demo.episode import CaseConfig, CaseResult, VideoConfig, run_case

SCENARIOS = ("distracted_guidance", "body_collision")


@dataclass(frozen=True)
class CaseJob:
    scenario: str
    safety: bool
    out_dir: Path
    seed: int = 0
    train_data: str | None = None
    video: bool = True
    progress_position: int = 0


def summarize(metrics: str, result: CaseResult) -> dict:
    from demo import metrics as m

    if metrics == "distracted_guidance":
        missing = [k for k in ("D", "E") if k not in result.events]
        if missing:
            raise ValueError(f"scenario {result.scenario}: its script needs marks D and E, missing {missing}")
        return m.distracted_guidance_summary(
            result.records, distraction_onset_s=result.events["D"], attention_return_s=result.events["E"],
            tool_contacts=result.tool_contacts, wall_s=result.wall_s, sim_s=result.sim_s)
    if metrics == "body_collision":
        return m.body_collision_summary(result.records, wall_s=result.wall_s, sim_s=result.sim_s)
    return {"frame_accuracy": m.frame_accuracy(result.records), "n_frames": len(result.records),
            "wall_s": result.wall_s, "sim_s": result.sim_s}


def run_one_case(job: CaseJob) -> tuple[str, str, dict, dict]:
    """Run a case into ``out_dir/<scenario>/``; returns (scenario, case, summary, events)."""
    from demo import scenarios
    from demo.metrics import write_summary
    from demo.recorder import CaseRecorder
    from demo.robot_model import FullFeatureClassifier, train_robot_model

    scenario = scenarios.load(job.scenario)
    model = train_robot_model(job.train_data)
    full = FullFeatureClassifier.load() if job.train_data is None else None
    config = CaseConfig(safety=job.safety, seed=job.seed, video=VideoConfig() if job.video else None,
                        progress_position=job.progress_position)
    scenario_dir = Path(job.out_dir) / scenario.name
    scenario_dir.mkdir(parents=True, exist_ok=True)
    with CaseRecorder.for_case(scenario_dir, config.case_name, video=job.video, video_fps=VideoConfig().fps) as rec:
        result = run_case(scenario, config, model, full, recorder=rec)
    summary = summarize(scenario.metrics, result)
    write_summary(scenario_dir / f"{config.case_name}_summary.json", {scenario.name: {config.case_name: summary}})
    (scenario_dir / f"{config.case_name}_events.json").write_text(json.dumps(result.events, indent=2) + "\n")
    return scenario.name, config.case_name, summary, result.events


def write_comparison(out_dir: Path, scenario_name: str, events: dict) -> dict:
    """The files that compare a scenario's two cases, from what they recorded."""
    from demo import scenarios
    from demo.recorder import case_paths, write_scenario_outputs
    from demo.records import read_frames_csv

    scenario = scenarios.load(scenario_name)
    scenario_dir = Path(out_dir) / scenario_name
    records = {}
    for case in ("case1", "case2"):
        path = case_paths(scenario_dir, case).frames_csv
        records[case] = read_frames_csv(path) if path.is_file() else None
    if records["case1"] is None:
        records["case1"], records["case2"] = records["case2"], None
    return write_scenario_outputs(scenario_dir, scenario.title, records["case1"], records["case2"], events)


def compare(out_dir: Path, scenario_names=SCENARIOS, seed: int = 0, train_data: str | None = None,
            jobs: int = 2, video: bool = True) -> dict:
    """Every scenario with the safety stop on and off; returns the summary (also summary.json)."""
    from demo.metrics import write_summary

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    case_jobs = [CaseJob(name, safety, out_dir, seed, train_data, video, progress_position=i)
                 for i, (name, safety) in enumerate((n, s) for n in scenario_names for s in (True, False))]
    # Fresh interpreters ("spawn"): PyBullet and its renderers do not like being forked.
    pool = ProcessPoolExecutor(jobs, mp_context=multiprocessing.get_context("spawn")) if jobs > 1 else None
    try:
        run = pool.map if pool else map
        outcome = list(run(run_one_case, case_jobs))
        events = {scenario: case_events for scenario, _, _, case_events in outcome}
        list(run(write_comparison, [out_dir] * len(scenario_names), scenario_names,
                 [events[name] for name in scenario_names]))
    finally:
        if pool:
            pool.shutdown()
    summary: dict = {name: {} for name in scenario_names}
    for scenario, case, case_summary, _ in outcome:
        summary[scenario][case] = case_summary
    for name in scenario_names:
        write_summary(out_dir / name / "summary.json", {name: summary[name]})
    write_summary(out_dir / "summary.json", summary)
    wall = time.perf_counter() - start
    sim = sum(c["sim_s"] for s in summary.values() for c in s.values())
    print(f"{sim:.1f} simulated seconds in {wall:.1f} s wall ({sim / wall:.2f}x real time) -> {out_dir}")
    return summary
