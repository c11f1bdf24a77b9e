"""The output folder of a run, and ``run.json``: what made what is in it.

A folder that holds another run's outputs is refused, so new cases are never merged with stale
ones; ``--overwrite`` clears those outputs first (only the files this project writes: a
committed README or samples folder beside them stay).
"""
from __future__ import annotations

import hashlib
import json
import sys
import time
from pathlib import Path

from pipeline.errors import InputError

TOP_FILES = ("summary.json", "run.json", "index.html")
CASE_FILE_PATTERNS = ("case*_frames.csv", "case*_summary.json", "case*_events.json", "case*.mp4",
                      "frames.csv", "summary.json", "timeline.png", "side_by_side.mp4", "side_by_side.gif",
                      "index.html", "run.json")
SWEEP_FILES = ("sweep.csv", "sweep.json", "sweep_details.jsonl")


def recorded_scenarios(out_dir: Path) -> list[str] | None:
    """The scenario folders named by the ``run.json`` in ``out_dir``; None when there is no
    ``run.json`` this project wrote."""
    try:
        doc = json.loads((Path(out_dir) / "run.json").read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(doc, dict) or not str(doc.get("command", "")).startswith("phri-demo"):
        return None
    names = doc.get("scenarios")
    return [n for n in names if isinstance(n, str) and n and "/" not in n] if isinstance(names, list) else []


def previous_outputs(out_dir: Path) -> list[Path]:
    """The files of an earlier run in ``out_dir``: its top-level files and scenario folders (those
    its ``run.json`` names, and any folder holding a case's frames)."""
    out_dir = Path(out_dir)
    if not out_dir.is_dir():
        return []
    found = [out_dir / name for name in TOP_FILES if (out_dir / name).is_file()]
    named = set(recorded_scenarios(out_dir) or ())
    for folder in sorted(p for p in out_dir.iterdir() if p.is_dir()):
        if folder.name in named or any(folder.glob("case*_frames.csv")):
            found.append(folder)
    return found


def prepare_output_folder(out_dir: Path, overwrite: bool, scenario_names=()) -> Path:
    """Refuse a folder with another run's outputs, or (``overwrite``) clear them; returns it.
    Only what a run or compare of this project wrote is cleared: a folder whose top-level files
    no ``run.json`` of ours accounts for (a sweep's, a web page's) is refused even then, and so is
    a folder ``OUT/<scenario>`` of a scenario about to run (``scenario_names``) that holds files a
    case writes (``frames.csv``, ...) with no run of ours behind them: they are someone's own.
    (Whether it can be written is the command's check, after this.)"""
    out_dir = Path(out_dir)
    theirs = _unaccounted_case_files(out_dir, scenario_names)
    if theirs:
        raise InputError(f"--out {out_dir}: {', '.join(str(p) for p in theirs[:3])} there were not written by a "
                         "`phri-demo run` or `compare` (no run.json of theirs), and this run would replace them; "
                         "choose another folder")
    sweep = [name for name in SWEEP_FILES if (out_dir / name).exists()]
    if sweep:
        raise InputError(f"--out {out_dir}: holds a sweep's outputs ({', '.join(sweep)}); choose another folder")
    found = previous_outputs(out_dir)
    top = [p for p in found if p.is_file()]
    if top and recorded_scenarios(out_dir) is None:  # refused with or without --overwrite: say so first
        names = ", ".join(p.name for p in top)
        raise InputError(f"--out {out_dir}: {names} there were not written by a `phri-demo run` or `compare` "
                         "(no run.json of theirs), so --overwrite would leave them; choose another folder")
    if found and not overwrite:
        names = ", ".join(p.name for p in found[:4]) + (" ..." if len(found) > 4 else "")
        raise InputError(f"--out {out_dir}: holds another run's outputs ({names}); "
                         "choose another folder or add --overwrite to clear them first")
    for path in found:
        if path.is_dir():
            for pattern in CASE_FILE_PATTERNS:
                for f in path.glob(pattern):
                    f.unlink()
            if not any(path.iterdir()):
                path.rmdir()
        else:
            path.unlink()
    return out_dir


def _unaccounted_case_files(out_dir: Path, scenario_names) -> list[Path]:
    """Files a case would write, in the folders of ``scenario_names`` under ``out_dir``, that no
    ``run.json`` of ours there names (an earlier run's folders are handled as its outputs)."""
    named = set(recorded_scenarios(out_dir) or ())
    found = []
    for name in scenario_names:
        folder = out_dir / name
        if name in named or not folder.is_dir() or any(folder.glob("case*_frames.csv")):
            continue
        found += [f for pattern in CASE_FILE_PATTERNS for f in sorted(folder.glob(pattern)) if f.is_file()]
    return found


def model_source(train_data: str | None, model_file: str | None) -> dict:
    """Which model the robot ran, and the sha256 of the file it came from."""
    from demo.classifier import resolve_training_csv

    if model_file is not None:
        path, kind = Path(model_file), "model file"
    else:
        path, kind = resolve_training_csv(train_data), "trained on"
    return {"kind": kind, "path": str(path), "sha256": hashlib.sha256(path.read_bytes()).hexdigest()}


def write_run_json(out_dir: Path, **fields) -> Path:
    """``run.json``: the command line, the package versions and what the caller adds (scenario,
    seed, cases, model, faults)."""
    from demo.dataset.provenance import software_versions

    doc = {"command": " ".join(["phri-demo", *sys.argv[1:]]) if sys.argv else "phri-demo",
           "written": time.strftime("%Y-%m-%dT%H:%M:%S%z"), **fields, "versions": software_versions()}
    path = Path(out_dir) / "run.json"
    path.write_text(json.dumps(doc, indent=2, default=str) + "\n")
    return path


def mark_stopped(out_dir: Path, signal_name: str) -> None:
    """``run.json`` says the run was stopped before it finished (by which signal)."""
    path = Path(out_dir) / "run.json"
    try:
        doc = json.loads(path.read_text())
    except (OSError, ValueError):
        return
    doc["stopped"] = signal_name
    path.write_text(json.dumps(doc, indent=2, default=str) + "\n")
