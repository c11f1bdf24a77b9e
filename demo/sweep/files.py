"""The sweep folder: ``sweep.csv`` (one row per episode x fault x case), ``sweep_details.jsonl``
(one record per row: event latencies, intentional time, peak force by region, the fault's
window), ``sweep.json`` (the settings every row of the folder shares), ``summary.json`` and
``report.png``.

Rows are appended and flushed as each pair finishes, so an interrupted sweep keeps every
finished pair; :func:`read_rows` gives what is done, keyed by (episode, seed, fault, case).
A details record is written before its row, so every row has one (the last record of a key wins).
A last line without its newline was cut by a crash: it is not a row, and the writer removes it
before appending. When the sweep ends, :func:`write_in_order` writes both files again in key
order, one line per key, so the folder's bytes do not depend on ``--jobs``, on the order pairs
finished in, or on an interruption and resume.
"""
from __future__ import annotations

import csv
import io
import json
import math
import os
import sys
from pathlib import Path
from typing import Iterable

from pipeline.errors import InputError

CSV_NAME, DETAILS_NAME, SETTINGS_NAME = "sweep.csv", "sweep_details.jsonl", "sweep.json"
SUMMARY_NAME, REPORT_NAME, ERRORS_NAME = "summary.json", "report.png", "sweep_errors.log"
HEADER = ("episode", "seed", "fault", "case", "build", "unsafe_follow_s", "unsafe_follow_pushed_s", "false_stop_s",
          "tool_workpiece_contact", "unsafe_follow_pushed_excess_s", "stiffen_latency_s", "regain_latency_s",
          "ee_travel_unintentional_m", "peak_force_n", "peak_force_region", "peak_force_ratio_iso",
          "invalid_fraction", "errors")
INT_COLUMNS = frozenset(("episode", "seed", "tool_workpiece_contact", "errors"))
TEXT_COLUMNS = frozenset(("fault", "case", "build", "peak_force_region"))
DECIMALS = 6

Key = tuple  # (episode, seed, fault, case)


def row_key(row: dict) -> Key:
    return (int(row["episode"]), int(row["seed"]), str(row["fault"]), str(row["case"]))


def format_value(name: str, value) -> str:
    if name in TEXT_COLUMNS:
        return "" if value is None else str(value)
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return ""
    if name in INT_COLUMNS:
        return str(int(value))
    return repr(round(float(value), DECIMALS) + 0.0)


def parse_value(name: str, text: str, where: str):
    if name in TEXT_COLUMNS:
        return text
    if text == "":
        return None
    try:
        return int(text) if name in INT_COLUMNS else float(text)
    except ValueError:
        raise InputError(f"{where}, column {name!r}: not a number: {text!r}") from None


def format_row(row: dict) -> list[str]:
    return [format_value(name, row.get(name)) for name in HEADER]


def read_rows(path: Path, notes: bool = True) -> dict[Key, dict]:
    """The rows of ``sweep.csv`` (none if it is not there); a different header is an error.
    ``notes``: say which lines are left out (once per run: later reads are quiet)."""
    if not path.is_file() or path.stat().st_size == 0:
        return {}
    rows: dict[Key, dict] = {}
    reader = csv.reader(_complete_lines(path))
    header = next(reader, None)
    if tuple(header or ()) != HEADER:
        raise InputError(f"--out: {path} is not a sweep file of this version (its header differs); "
                         "choose another --out")
    for n, fields in enumerate(reader, start=2):
        if len(fields) != len(HEADER):
            # a crash cuts only the last line, which _complete_lines dropped; a line like this
            # inside the file is from an older version's resume, or an edit: said, and run again
            if notes:
                print(f"note: {path}, line {n}: {len(fields)} fields, not {len(HEADER)}; that pair runs again",
                      file=sys.stderr)
            continue
        where = f"{path}, line {n}"
        row = {name: parse_value(name, text, where) for name, text in zip(HEADER, fields)}
        rows[row_key(row)] = row
    return rows


def _complete_lines(path: Path) -> io.StringIO:
    """The file up to its last newline (a last line without one was cut by a crash)."""
    text = path.read_text(encoding="utf-8")
    return io.StringIO(text[: text.rfind("\n") + 1], newline="")


def read_details(path: Path) -> dict[Key, dict]:
    if not path.is_file():
        return {}
    details: dict[Key, dict] = {}
    for line in _complete_lines(path):
        try:
            record = json.loads(line)
        except json.JSONDecodeError:  # a line cut short by a crash, then ended by an older version
            continue
        details[row_key(record)] = record
    return details


def write_in_order(out: Path) -> dict[Key, dict]:
    """Both files again, in key order, one line per key (the last written wins), each replaced at
    once: what a finished sweep leaves, whatever order its pairs finished in. Returns the rows."""
    csv_path, details_path = out / CSV_NAME, out / DETAILS_NAME
    if not csv_path.is_file():
        return {}
    rows, details = read_rows(csv_path, notes=False), read_details(details_path)
    keys = sorted(rows)
    _replace(csv_path, lambda f: csv.writer(f).writerows([HEADER] + [format_row(rows[k]) for k in keys]))
    _replace(details_path, lambda f: f.writelines(json.dumps(details[k], sort_keys=True, allow_nan=False) + "\n"
                                                  for k in keys if k in details))
    return rows


def _replace(path: Path, write) -> None:
    partial = path.with_name(path.name + ".partial")
    with partial.open("w", newline="", encoding="utf-8") as f:
        write(f)
        f.flush()
        os.fsync(f.fileno())
    os.replace(partial, path)


class SweepWriter:
    """Appends finished rows (and their details) to the folder's files, flushing each pair."""

    def __init__(self, out: Path):
        self.csv_path, self.details_path = out / CSV_NAME, out / DETAILS_NAME
        new = not self.csv_path.is_file() or self.csv_path.stat().st_size == 0
        _drop_cut_line(self.csv_path)
        _drop_cut_line(self.details_path)
        self._csv_file = self.csv_path.open("a", newline="", encoding="utf-8")
        self._csv = csv.writer(self._csv_file)
        if new:
            self._csv.writerow(HEADER)
        self._details = self.details_path.open("a", encoding="utf-8")

    def write(self, rows: Iterable[dict], details: Iterable[dict]) -> None:
        for record in details:
            self._details.write(json.dumps(record, sort_keys=True, allow_nan=False) + "\n")
        self._details.flush()
        for row in rows:
            self._csv.writerow(format_row(row))
        self._csv_file.flush()
        os.fsync(self._csv_file.fileno())

    def close(self) -> None:
        self._csv_file.close()
        self._details.close()

    def __enter__(self) -> SweepWriter:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _drop_cut_line(path: Path) -> None:
    """A file cut in the middle of a line (a crash) loses that line, so the next starts clean."""
    if not path.is_file() or path.stat().st_size == 0:
        return
    data = path.read_bytes()
    if not data.endswith(b"\n"):
        with path.open("r+b") as f:
            f.truncate(data.rfind(b"\n") + 1)


def check_settings(out: Path, settings: dict) -> None:
    """A folder holds one sweep's settings (seed, seconds, rates): others would mix rows."""
    path = out / SETTINGS_NAME
    if path.is_file():
        try:
            previous = json.loads(path.read_text())
        except json.JSONDecodeError:
            raise InputError(f"--out: {path} is not valid JSON; remove it or choose another --out") from None
        differs = {k: (previous.get(k), v) for k, v in settings.items() if previous.get(k) != v}
        if differs:
            what = ", ".join(f"{k} {old!r} (now {new!r})" for k, (old, new) in differs.items())
            raise InputError(f"--out {out} holds a sweep with other settings: {what}; choose another --out")
    elif (out / CSV_NAME).is_file() and (out / CSV_NAME).stat().st_size > 0:
        raise InputError(f"--out: {out / CSV_NAME} has no {SETTINGS_NAME} beside it; choose another --out")


def write_settings(out: Path, settings: dict) -> None:
    path = out / SETTINGS_NAME
    if not path.is_file():
        path.write_text(json.dumps(settings, indent=2) + "\n")
