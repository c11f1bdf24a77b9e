"""`phri-demo compare` (also `phri-demo` with no arguments): both scenarios, safety stop on and off.

    phri-demo compare [--out recordings/] [--seed 0] [--train-data CSV] [--jobs 2] [--no-video]

Per scenario it writes case1.mp4, case2.mp4, side_by_side.mp4/.gif, timeline.png, frames.csv
and summary.json; summary.json at the top of --out holds every scenario and case.
"""
from __future__ import annotations

from pathlib import Path
from pipeline.errors import InputError


def add_arguments(parser) -> None:
    parser.add_argument("--out", type=Path, default=Path("recordings"), help="output folder (default: recordings/)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the scripts and the sensor noise (default 0)")
    parser.add_argument("--train-data", default=None, metavar="CSV",
                        help="train the robot's kNN-11 on this CSV instead of the committed synthetic data")
    parser.add_argument("--jobs", type=int, default=2, help="cases run in parallel processes (default 2)")
    parser.add_argument("--scenarios", default="distracted_guidance,body_collision",
                        help="comma-separated scenario names (default: both)")
    parser.add_argument("--no-video", action="store_true", help="frames, plots and summary only")
    add_fault_argument(parser)


def add_fault_argument(parser) -> None:
    parser.add_argument("--fault", action="append", default=[], metavar="NAME[:PARAMS][@T0-T1]",
                        help="a sensor fault for every case (repeatable; no window: the whole run). "
                        "Faults: see `demo/sensors/faults.py` or the README, e.g. camera_freeze@11-15.5")


def parse_faults(specs) -> tuple[str, ...]:
    """The --fault options, each checked now, before any simulation (one clear error)."""
    import re

    from demo.cell.robot import DEFAULT_URDF
    from demo.sensors.faults import check_targets, parse_fault

    faults = [parse_fault(spec) for spec in specs]
    if faults:
        check_targets(faults, re.findall(r'<link name="(\w+_sensor)"', DEFAULT_URDF.read_text()))
    return tuple(s.strip() for s in specs)


def run(args) -> int:
    from demo import scenarios
    from demo.demonstration import compare

    names = tuple(n.strip() for n in args.scenarios.split(",") if n.strip())
    for name in names:
        scenarios.load(name)  # unknown names fail here, before anything runs
    if args.jobs < 1:
        raise InputError(f"--jobs must be >= 1, got {args.jobs}")
    faults = parse_faults(args.fault)
    compare(args.out, names, args.seed, args.train_data, args.jobs, video=not args.no_video, faults=faults)
    return 0
