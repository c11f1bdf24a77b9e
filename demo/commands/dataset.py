"""`phri-demo dataset`: synthetic training data from randomized simulated episodes.

    phri-demo dataset --episodes N --seconds 20 --seed S --jobs J --out FILE.csv
                      [--physics-hz 250] [--pipeline-hz 4] [--no-progress]

Writes FILE.csv (the paper's layout), FILE.sidecar.csv (episode, time, ground truth, build,
activity), FILE.scaling.json, FILE.full.npz and FILE.recipe.json; see demo/dataset/generation.py.
Same arguments (except --jobs), same bytes.
"""
from __future__ import annotations

import math
import os
from pathlib import Path

from pipeline.errors import InputError


def add_arguments(parser) -> None:
    parser.add_argument("--episodes", type=int, default=60,
                        help="number of episodes (default 60: about 4000 usable frames; the paper's data has 3002)")
    parser.add_argument("--seconds", type=float, default=20.0, help="length of each episode in s (default 20)")
    parser.add_argument("--seed", type=int, default=0, help="dataset seed (default 0)")
    parser.add_argument("--jobs", type=int, default=1, help="episodes simulated in parallel (processes, default 1)")
    parser.add_argument("--physics-hz", type=float, default=250.0,
                        help="physics rate for generation (default 250, the lowest at which the stiff arm "
                             "stays stable; the demo runs at 1000)")
    parser.add_argument("--pipeline-hz", type=float, default=4.0,
                        help="pipeline frames per second (default 4, the paper's rate)")
    parser.add_argument("--out", type=Path, required=True, help="dataset CSV to write (NAME.csv)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")


def run(args) -> int:
    from demo.case import check_rates
    from demo.commands._checks import non_negative_int, output_file, positive
    from demo.dataset.generation import GenerationConfig, generate_dataset

    positive(args.episodes, "--episodes")
    if not (math.isfinite(args.seconds) and args.seconds >= 1.0):
        raise InputError(f"--seconds must be a number >= 1 (s), got {args.seconds:g}")
    positive(args.jobs, "--jobs")
    check_rates(args.physics_hz, args.pipeline_hz, ("--physics-hz", "--pipeline-hz"))
    non_negative_int(args.seed, "--seed")
    output_file(args.out, "--out", dataset_output=True)

    config = GenerationConfig(episodes=args.episodes, seconds=args.seconds, seed=args.seed,
                              physics_hz=args.physics_hz, pipeline_hz=args.pipeline_hz)
    from demo.dataset.generation import dataset_command

    command = dataset_command(config, args.out.name)
    summary = generate_dataset(config, args.out, jobs=args.jobs, progress=not args.no_progress, command=command)
    s = summary
    print(f"wrote {args.out}: {s.frames} frames ({s.touch_frames} with touch, {s.positives} intentional) "
          f"from {s.episodes} episodes of {config.seconds:g} s")
    print(f"left out {s.dropped_touch + s.dropped_free} of {s.simulated_frames} simulated frames whose features "
          f"perception could not give ({s.dropped_touch} during a touch)")
    print(f"scaling: {s.scaling.to_dict()}")
    if s.scaling_note:
        print(f"note: {s.scaling_note}")
    if s.script_warnings:
        print(f"{s.script_warnings} script warnings (reaches the person could not complete, or bumps that never touched, from where they stood)")
    cores = max(1, min(args.jobs, os.cpu_count() or 1))
    print(f"{s.wall_s:.1f} s wall with {args.jobs} job(s): {s.frames / (s.wall_s * cores):.1f} labelled "
          f"(written) frames per second per core, {s.simulated_frames / s.episode_cpu_s:.1f} simulated "
          f"frames per second of episode time")
    return 0
