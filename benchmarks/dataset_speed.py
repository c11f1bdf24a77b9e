"""Speed of synthetic data generation: labelled frames per second on one core.

Runs the first episodes of a dataset recipe one after the other in this process (one core),
through the full perception path (rendering included), at each physics rate asked for, and
reports per rate: simulated frames per second (every pipeline frame carries the script's
label) and written frames per second (those whose features perception could give), plus
what the physics rate does to the data (touch frames, intentional frames), to show whether a
lower rate stays faithful. Issue 5's goal: >= 20 labelled frames per second per core.

    python benchmarks/dataset_speed.py [--episodes 4] [--seconds 20] [--seed 0]
                                       [--physics-hz 250 1000] [--json FILE]
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from pipeline.errors import InputError  # noqa: E402
from demo.dataset.generation import (GenerationConfig, episode_rows, episode_specs, fit_scaling,  # noqa: E402
                              record_episode)


def measure(episodes: int, seconds: float, seed: int, physics_hz: float) -> dict:
    config = GenerationConfig(episodes=episodes, seconds=seconds, seed=seed, physics_hz=physics_hz)
    start = time.perf_counter()
    recordings = [record_episode(spec, config.physics_hz, config.pipeline_hz) for spec in episode_specs(config)]
    simulate_s = time.perf_counter() - start
    scaling = fit_scaling(recordings)
    rows = [episode_rows(r, scaling) for r in recordings]
    total_s = time.perf_counter() - start
    simulated = sum(len(r.observations) for r in recordings)
    written = sum(r.y.size for r in rows)
    touch = sum(int(np.sum([o.touch.max() >= 0.5 for o in r.observations])) for r in recordings)
    return {"physics_hz": physics_hz, "episodes": episodes, "seconds": seconds, "wall_s": total_s,
            "simulate_s": simulate_s, "simulated_frames": simulated, "written_frames": written,
            "simulated_frames_per_s": simulated / total_s, "written_frames_per_s": written / total_s,
            "touch_frames": touch, "intentional_frames": int(sum(r.ground_truth.sum() for r in recordings)),
            "written_touch_frames": int(sum((r.X[:, 0] == 1).sum() for r in rows))}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--episodes", type=int, default=4)
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--physics-hz", type=float, nargs="+", default=[250.0, 1000.0])
    parser.add_argument("--json", type=Path, default=None)
    args = parser.parse_args(argv)

    try:
        results = [measure(args.episodes, args.seconds, args.seed, hz) for hz in args.physics_hz]
    except InputError as exc:  # a bad --episodes, --seconds or rate: one line, as the CLI says it
        parser.error(str(exc))
    print(f"{args.episodes} episodes of {args.seconds:g} s, one core ({platform.processor() or platform.machine()}, "
          f"{os.cpu_count()} cores on the machine)")
    print("physics  wall   simulated fr/s  written fr/s  touch  intentional  written touch")
    for r in results:
        print(f"{r['physics_hz']:5.0f} Hz {r['wall_s']:6.1f} s {r['simulated_frames_per_s']:10.1f} "
              f"{r['written_frames_per_s']:13.1f} {r['touch_frames']:7d} {r['intentional_frames']:9d} "
              f"{r['written_touch_frames']:12d}")
    if args.json:
        args.json.write_text(json.dumps({"python": platform.python_version(), "results": results}, indent=2) + "\n")
        print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
