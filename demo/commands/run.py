"""`phri-demo run SCENARIO --safety on|off --out DIR`: one case of one scenario.

Writes DIR/<scenario>/caseN.mp4, caseN_frames.csv, caseN_summary.json and timeline.png.
"""
from __future__ import annotations

from pathlib import Path

from demo.commands.compare import add_fault_argument, parse_faults
from demo.safety import SAFETY_SWITCHES, Case


def add_arguments(parser) -> None:
    parser.add_argument("scenario", help="scenario module in demo/scenarios (e.g. distracted_guidance)")
    parser.add_argument("--safety", choices=SAFETY_SWITCHES, required=True,
                        help="on = Case 1 (intention recognition gates compliance), off = Case 2")
    parser.add_argument("--out", type=Path, required=True, help="output folder")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--train-data", default=None, metavar="CSV",
                        help="train the robot's kNN-11 on this CSV instead of the committed synthetic data")
    parser.add_argument("--no-video", action="store_true", help="frames, plot and summary only")
    add_fault_argument(parser)


def run(args) -> int:
    import json

    from demo import scenarios
    from demo.demonstration import CaseJob, run_one_case, write_comparison

    scenarios.load(args.scenario)
    faults = parse_faults(args.fault)
    name, case, summary, events = run_one_case(CaseJob(args.scenario, Case.from_switch(args.safety), args.out, args.seed,
                                                       args.train_data, video=not args.no_video, faults=faults))
    write_comparison(args.out, name, events)
    print(json.dumps({name: {case: summary}}, indent=2, default=str))
    return 0
