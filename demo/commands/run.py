"""`phri-demo run SCENARIO --safety on|off --out DIR`: one case of one scenario.

SCENARIO is a module in demo/scenarios or the path of a scenario file. Writes
DIR/<scenario>/caseN.mp4, caseN_frames.csv, caseN_summary.json, frames.csv, timeline.png and
summary.json, and at the top of DIR summary.json (as `compare` does) and run.json.
"""
from __future__ import annotations

from demo.commands._case_options import add_case_options, check_case_options, run_json_fields
from demo.safety import SAFETY_SWITCHES, Case


def add_arguments(parser) -> None:
    parser.add_argument("scenario", help="scenario module in demo/scenarios (e.g. distracted_guidance) "
                        "or the path of a scenario file")
    parser.add_argument("--safety", choices=SAFETY_SWITCHES, required=True,
                        help="on = Case 1 (intention recognition gates compliance), off = Case 2")
    add_case_options(parser, default_out=None)


def run(args) -> int:
    import json

    from demo import scenarios
    from demo.recording.metrics import write_summary
    from demo.recording.report_page import write_report_page
    from demo.runs.cases import CaseJob, run_one_case
    from demo.runs.comparison import write_comparison
    from demo.runs.outputs import mark_stopped, write_run_json
    from demo.runs.pool import Interrupted, interruptible

    scenario = scenarios.load(args.scenario, in_cell=True)
    options = check_case_options(args, [scenario])
    case = Case.from_switch(args.safety)
    write_run_json(options.out, scenarios=[scenario.name], cases=[case.file_stem], **run_json_fields(options))
    try:
        with interruptible():
            name, stem, summary, events = run_one_case(CaseJob(
                args.scenario, case, options.out, options.seed, options.train_data, video=options.video,
                faults=options.faults, model_file=options.model_file))
    except Interrupted as stop:  # as compare does: the folder says the case did not finish
        write_report_page(options.out, {}, [scenario], paired=False, stopped=stop.signal_name)
        mark_stopped(options.out, stop.signal_name)
        raise
    write_comparison(options.out, args.scenario, events)
    both = {name: {stem: summary}}
    write_summary(options.out / name / "summary.json", both)
    write_summary(options.out / "summary.json", both)
    write_report_page(options.out, both, [scenario])
    print(json.dumps(both, indent=2, default=str))
    return 0
