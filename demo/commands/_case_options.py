"""The options `run` and `compare` share, and their checks before any simulation."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from pipeline.errors import InputError


def add_case_options(parser, default_out: Path | None) -> None:
    parser.add_argument("--out", type=Path, default=default_out, required=default_out is None,
                        help="output folder" + (f" (default: {default_out}/)" if default_out else ""))
    parser.add_argument("--seed", type=int, default=0, help="seed of the scripts, sensor noise and faults (default 0)")
    model = parser.add_mutually_exclusive_group()
    model.add_argument("--train-data", default=None, metavar="CSV",
                       help="train the robot's kNN-11 on this CSV instead of the committed synthetic data")
    model.add_argument("--model", default=None, metavar="FILE",
                       help="the robot's classifier from a model file written by `phri-demo train`")
    parser.add_argument("--no-video", action="store_true", help="frames, plots and summary only")
    parser.add_argument("--overwrite", action="store_true",
                        help="clear another run's outputs in --out first (without it such a folder is refused)")
    parser.add_argument("--fault", action="append", default=[], metavar="NAME[:PARAMS][@T0-T1]",
                        help="a sensor fault in every case (repeatable; no window: the whole run), "
                        "e.g. camera_freeze@11-15.5; the list is in the README and demo/sensors/faults.py")


@dataclass(frozen=True)
class CaseOptions:
    out: Path
    seed: int
    train_data: str | None
    model_file: str | None
    faults: tuple[str, ...]
    video: bool


def check_case_options(args, scenarios=()) -> CaseOptions:
    """Every option checked (files there and of the right kind, faults parsed and acting within
    ``scenarios``, the output folder free or cleared: last, once all else holds), so a mistake
    costs no simulation and no earlier output."""
    from demo.commands._checks import input_file, non_negative_int, output_dir, training_data
    from demo.runs.outputs import prepare_output_folder

    non_negative_int(args.seed, "--seed")
    train_data = training_data(args.train_data, "--train-data")
    model_file = None
    if args.model is not None:
        from pipeline.model_io import load_model

        model_file = input_file(args.model, "--model")
        load_model(model_file)
    faults = parse_faults(args.fault)
    check_fault_windows(faults, scenarios, args.seed)
    faults = tuple(f.spec for f in faults)
    names = [s.name for s in scenarios if hasattr(s, "name")]
    out = output_dir(prepare_output_folder(args.out, args.overwrite, names), "--out")
    return CaseOptions(out, args.seed, None if train_data is None else str(train_data),
                       None if model_file is None else str(model_file), faults, not args.no_video)


def parse_faults(specs) -> list:
    """The --fault options parsed (each ``.spec`` the stripped text), checked now, pads named by
    the robot's URDF."""
    from demo.sensors.faults import check_targets, parse_fault

    faults = [parse_fault(spec) for spec in specs]
    check_targets(faults)
    return faults


def check_fault_windows(faults, scenarios, seed: int) -> None:
    """A fault whose window starts after every scenario has ended would never act: refused, as
    the sweep refuses it, rather than listed in the summary as if it had."""
    from demo.case import case_seeds

    if not faults or not scenarios:
        return
    script_seed = case_seeds(seed)["script"]
    durations = {scenario.name: scenario.script(script_seed).duration for scenario in scenarios}
    longest = max(durations.values())
    # a window may start after a shorter scenario's end (it acts in the others); a delay as long
    # as any scenario delivers nothing there at all: a unit slip, refused for each scenario
    shortest_name, shortest = min(durations.items(), key=lambda item: item[1])
    for fault in faults:
        if fault.t0 >= longest:
            raise InputError(f"--fault {fault.spec!r}: the window starts at or after the end of the scenario "
                             f"({longest:g} s), so the fault would never act")
        delay = getattr(fault, "delay_s", None)
        if delay is not None and delay >= shortest:
            which = f"the scenario ({shortest:g} s)" if len(durations) == 1 else f"{shortest_name} ({shortest:g} s)"
            raise InputError(f"--fault {fault.spec!r}: a delay of {delay:g} s is as long as {which} or longer: "
                             "nothing would arrive (seconds, not milliseconds?)")


def run_json_fields(options: CaseOptions) -> dict:
    from demo.runs.outputs import model_source

    return {"seed": options.seed, "model": model_source(options.train_data, options.model_file),
            "faults": list(options.faults), "video": options.video}


def no_empty(names, option: str):
    if not names:
        raise InputError(f"{option}: no scenario given")
    return names
