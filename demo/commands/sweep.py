"""`phri-demo sweep`: many randomized episodes, each with the safety stop on and off, under faults.

    phri-demo sweep --episodes N --faults none,camera_freeze,... --seed S --jobs J
                    [--backend loky|ray] [--address ADDR] [--seconds 20] [--pipeline-hz 4] --out DIR

Writes DIR/sweep.csv (one row per episode x fault x case), DIR/summary.json (means and 95 %
intervals per fault and case, the goals) and DIR/report.png; see demo/sweep/. Resumable: rows
already in DIR/sweep.csv are not run again.
"""
from __future__ import annotations

import argparse
from pathlib import Path

from demo.sensors.faults import FAULTS
from demo.sweep.config import DEFAULT_PARAMS, PHYSICS_HZ, PIPELINE_HZ
from pipeline.errors import InputError

RATES = f"physics {PHYSICS_HZ:g} Hz, pipeline {PIPELINE_HZ:g} Hz unless --pipeline-hz says otherwise, no video"


def add_arguments(parser) -> None:
    parser.description = (
        "Randomized episodes (a person drawn like the training episodes: build, position, timing, "
        "interaction kinds, distraction onsets), each run with the safety stop on (Case 1) and off "
        f"(Case 2) on the same script and seeds, under each fault ({RATES}). Writes DIR/sweep.csv, "
        "DIR/summary.json and DIR/report.png; rows already in DIR/sweep.csv are not run again.")
    parser.add_argument("--episodes", type=int, required=True, help="number of random episodes (>= 1)")
    parser.add_argument("--faults", default="none", metavar="LIST",
                        help="comma-separated faults, 'none' for no fault (default: none). Each is "
                             "NAME[:PARAMS][@T0-T1] as in `phri-demo run --fault`; without a window a random one "
                             f"per episode overlaps an interaction; {', '.join(DEFAULT_PARAMS)} may omit their "
                             f"parameters (the faults' defaults). Names: {', '.join(FAULTS)}")
    parser.add_argument("--seed", type=int, default=0, help="sweep seed (default 0); episode i depends only on it and i")
    parser.add_argument("--seconds", type=float, default=20.0, help="length of each episode in s (default 20)")
    parser.add_argument("--pipeline-hz", type=float, default=PIPELINE_HZ,
                        help="frames a second the robot perceives and decides, 4 to 10 as the paper's pipeline "
                             f"(default {PIPELINE_HZ:g}, the rate of the robot's training data; the demo runs at 10)")
    parser.add_argument("--jobs", type=int, default=1,
                        help="pairs run in parallel: worker processes, or the CPUs of the local Ray started for the run "
                             "(default 1; with --address the cluster's CPUs decide)")
    parser.add_argument("--backend", choices=("loky", "ray"), default="loky",
                        help="loky: local processes (default); ray: Ray tasks (pip install -e '.[cluster]')")
    parser.add_argument("--address", default=None,
                        help="with --backend ray: 'auto' or HOST:PORT of a running Ray cluster "
                             "(default: a local Ray started for the run)")
    parser.add_argument("--out", type=Path, required=True, help="output folder")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    # run's and compare's --fault (faults acting together) is not a sweep's --faults (each
    # fault a sweep of its own): taken only to say so, rather than read as an abbreviation
    parser.add_argument("--fault", dest="single_fault", action="append", default=None, help=argparse.SUPPRESS)


def run(args) -> int:
    from demo.sweep.config import build_config, check_out_dir
    from demo.sweep.console import print_outcome
    from demo.sweep.runner import run_sweep

    if args.single_fault:
        raise InputError(f"--fault {args.single_fault[0]}: a sweep takes --faults LIST, each fault a sweep of its own "
                         f"(e.g. --faults none,{args.single_fault[0]}); --fault, faults acting together, is for run "
                         "and compare")
    config = build_config(args.episodes, args.faults, args.seed, args.seconds, args.jobs, args.backend, args.address,
                          args.pipeline_hz)
    check_out_dir(args.out)
    outcome = run_sweep(config, args.out, progress=not args.no_progress)
    print_outcome(outcome)
    return outcome.exit_code
