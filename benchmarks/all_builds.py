"""Both shipped scenarios for every body build, in both cases: does each build still act them out?

    python benchmarks/all_builds.py [--seed 0] [--builds female_p05 male_p95] [--jobs 2] [--json FILE]

Runs ``distracted_guidance`` and ``body_collision`` with the scenario's build replaced by each of
``demo.human.builds.BUILDS``, Case 1 and Case 2, no video, the robot's default model. Prints one
row per build: whether the tool hit the workpiece in distracted guidance (Case 2 should, Case 1
should not) and when, the reaches and grasps that ended off their pad, and for the body collision
Case 1's smoothed-intentional frames and tool-tip deviation (both should stay small) beside Case
2's deviation and touched frames. JSON: {build: {scenario: {case: {...}}}}.
"""
from __future__ import annotations

import argparse
import json
import time
import warnings
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from multiprocessing import get_context

from demo import scenarios
from demo.case import CaseConfig, CaseResult
from demo.classifier import train_robot_model
from demo.env import CellEnv
from demo.human.builds import BUILDS
from demo.recording.metrics import to_json_safe
from demo.safety import CASES, Case

SCENARIOS = ("distracted_guidance", "body_collision")


def run(build: str, scenario_name: str, case_stem: str, seed: int) -> dict:
    """One case; its scenario summary plus what the person missed and how often a pad read a touch."""
    scenario = replace(scenarios.load(scenario_name), build=build)
    config = CaseConfig(case=Case.from_file_stem(case_stem), seed=seed, video=None, progress=False)
    start = time.perf_counter()
    with warnings.catch_warnings(), CellEnv(scenario, config, train_robot_model(None)) as env:
        warnings.simplefilter("ignore", UserWarning)  # reach misses are counted below
        env.reset()
        records, terminated = [], False
        while not terminated:
            _, _, terminated, _, info = env.step()
            records.append(info["record"])
        result = CaseResult(scenario.name, case_stem, records, dict(env.events), list(env.world.tool_contacts),
                            time.perf_counter() - start, env.world.t, len(env.errors), env.watchdog_trips)
        misses = [miss.to_dict() for miss in env.human.reach_misses]
    return {**scenario.metrics(result), "reach_misses": misses,
            "touched_frames": sum(1 for r in records if r.gamma == 1.0)}


def table(results: dict) -> str:
    head = ("| build | DG Case 2 tool hits workpiece | DG Case 1 | reach misses (DG) | BC Case 1 intentional "
            "frames | BC Case 1 tool deviation | BC Case 2 deviation | BC touched frames (C1/C2) |")
    lines = [head, "|" + "---|" * (head.count("|") - 1)]

    def contact(summary: dict) -> str:
        return f"yes, {summary['first_contact_s']:.1f} s" if summary["tool_workpiece_contact"] else "no"

    for build, by_scenario in results.items():
        dg, bc = by_scenario["distracted_guidance"], by_scenario["body_collision"]
        misses = {f"{m['kind']} {1000 * m['miss_m']:.0f} mm" for case in dg.values() for m in case["reach_misses"]}
        lines.append(f"| {build} | {contact(dg['case2'])} | {contact(dg['case1'])} "
                     f"| {', '.join(sorted(misses)) or 'none'} "
                     f"| {bc['case1']['intentional_frames_smoothed']} | {bc['case1']['ee_deviation_m']:.3f} m "
                     f"| {bc['case2']['ee_deviation_m']:.3f} m "
                     f"| {bc['case1']['touched_frames']}/{bc['case2']['touched_frames']} |")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--builds", nargs="+", default=list(BUILDS), choices=list(BUILDS))
    parser.add_argument("--jobs", type=int, default=1, help="processes (each case is single-threaded)")
    parser.add_argument("--json", help="also write the results here")
    args = parser.parse_args()
    jobs = [(build, name, case.file_stem, args.seed) for build in args.builds for name in SCENARIOS for case in CASES]
    start = time.perf_counter()
    with ProcessPoolExecutor(args.jobs, mp_context=get_context("spawn")) as pool:  # PyBullet dislikes fork
        outcomes = list(pool.map(run, *zip(*jobs)))
    results: dict = {}
    for (build, name, stem, _), outcome in zip(jobs, outcomes):
        results.setdefault(build, {}).setdefault(name, {})[stem] = outcome
    print(table(results))
    print(f"\n{len(jobs)} cases in {time.perf_counter() - start:.0f} s wall (seed {args.seed})")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(to_json_safe(results), f, indent=2)


if __name__ == "__main__":
    main()
