"""Throughput of `phri-demo sweep`: paired episodes (Case 1 + Case 2) per minute, per backend.

Runs the same small sweep (default 8 episodes of 20 s, no fault, --jobs 2) with the local
backend (joblib/loky processes) and, when Ray is installed, with a local Ray started for the
run, each into a fresh folder, and prints pairs per minute (wall time from the backend's start,
Ray's start included, to the last pair written) and Ray's ratio to the local figure. The issue's
goals: >= 15 pairs/min on 2 cores without video; Ray >= 0.8x local. Also checks that both
backends wrote the same rows.

    python benchmarks/sweep_throughput.py [--episodes 8] [--seconds 20] [--jobs 2]
                                          [--faults none] [--backends loky ray] [--json FILE]
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from demo.sweep.config import PHYSICS_HZ, PIPELINE_HZ, build_config  # noqa: E402
from demo.sweep.runner import run_sweep  # noqa: E402


def measure(backend: str, episodes: int, seconds: float, jobs: int, faults: str, seed: int) -> dict:
    config = build_config(episodes, faults, seed, seconds, jobs, backend)
    with tempfile.TemporaryDirectory(prefix=f"sweep-bench-{backend}-") as folder:
        outcome = run_sweep(config, Path(folder), progress=False)
        rows = sorted((Path(folder) / "sweep.csv").read_text().splitlines()[1:])
    return {"backend": backend, "pairs": outcome.pairs_run, "wall_s": outcome.wall_s,
            "pairs_per_min": outcome.summary["throughput_pairs_per_min"],
            "cpu_s_per_pair": outcome.summary["run"]["cpu_s_per_pair_mean"],
            "cpu_bound_pairs_per_min": outcome.summary["run"]["throughput_cpu_bound_pairs_per_min"], "rows": rows}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--episodes", type=int, default=8)
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--faults", default="none")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--backends", nargs="+", default=["loky", "ray"], choices=["loky", "ray"])
    parser.add_argument("--json", type=Path, default=None)
    args = parser.parse_args(argv)

    results = []
    for backend in args.backends:
        if backend == "ray":
            try:
                import ray  # noqa: F401
            except ImportError:
                print("ray: not installed (pip install -e '.[cluster]'), skipped")
                continue
        results.append(measure(backend, args.episodes, args.seconds, args.jobs, args.faults, args.seed))
    print(f"{args.episodes} episodes x {args.faults} of {args.seconds:g} s, --jobs {args.jobs}, "
          f"{os.cpu_count()} cores ({platform.processor() or platform.machine()}); physics {PHYSICS_HZ:g} Hz, "
          f"pipeline {PIPELINE_HZ:g} Hz, "
          "no video")
    for r in results:
        print(f"  {r['backend']:>5}: {r['pairs']} pairs in {r['wall_s']:.1f} s = {r['pairs_per_min']:.1f} pairs/min "
              f"({r['cpu_s_per_pair']:.1f} CPU s per pair: {r['cpu_bound_pairs_per_min']:.1f} pairs/min with "
              f"{args.jobs} free cores)")
    by = {r["backend"]: r for r in results}
    report = {"episodes": args.episodes, "seconds": args.seconds, "jobs": args.jobs, "faults": args.faults,
              "results": [{k: v for k, v in r.items() if k != "rows"} for r in results]}
    if "loky" in by and "ray" in by:
        ratio = by["ray"]["pairs_per_min"] / by["loky"]["pairs_per_min"]
        same = by["ray"]["rows"] == by["loky"]["rows"]
        print(f"  ray / local = {ratio:.2f} (goal >= 0.8); same rows: {same}")
        report.update(ray_over_local=ratio, same_rows=same)
    if args.json:
        args.json.write_text(json.dumps(report, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
