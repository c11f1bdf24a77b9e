"""`phri-demo compare` (also `phri-demo` with no arguments): scenarios with the safety stop on and off.

    phri-demo compare [--out recordings/] [--scenarios NAME|PATH,...] [--seed 0] [--jobs 2]
                      [--train-data CSV | --model FILE] [--fault SPEC ...] [--no-video] [--overwrite]

Per scenario it writes case1.mp4, case2.mp4, side_by_side.mp4/.gif, timeline.png, frames.csv
and summary.json; at the top of --out, summary.json (every scenario and case) and run.json.
"""
from __future__ import annotations

from pathlib import Path

from pipeline.errors import InputError
from demo.commands._case_options import add_case_options, check_case_options, no_empty, run_json_fields


def add_arguments(parser) -> None:
    add_case_options(parser, default_out=Path("recordings"))
    parser.add_argument("--jobs", type=int, default=2, help="cases run in parallel processes (default 2)")
    parser.add_argument("--scenarios", default="distracted_guidance,body_collision",
                        help="comma-separated scenario names or scenario files (default: both shipped ones)")


def run(args) -> int:
    from demo import scenarios
    from demo.commands._checks import positive
    from demo.runs.comparison import compare
    from demo.runs.outputs import write_run_json

    specs = no_empty(tuple(n.strip() for n in args.scenarios.split(",") if n.strip()), "--scenarios")
    loaded = [scenarios.load(spec, in_cell=True) for spec in specs]  # unknown or broken ones fail here, before anything runs
    names = [s.name for s in loaded]
    twice = sorted({name for name in names if names.count(name) > 1})
    if twice:  # each scenario writes into DIR/<name>/: two of one name would overwrite each other
        raise InputError(f"--scenarios: more than one scenario named {', '.join(map(repr, twice))}; "
                         "each writes into its own folder by name, so rename one")
    positive(args.jobs, "--jobs")
    options = check_case_options(args, loaded)
    write_run_json(options.out, scenarios=[s.name for s in loaded], cases=["case1", "case2"],
                   **run_json_fields(options))
    compare(options.out, specs, options.seed, options.train_data, args.jobs, video=options.video,
            faults=options.faults, model_file=options.model_file)
    return 0
