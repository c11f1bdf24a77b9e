"""What the demo records at every pipeline frame, and the `frames.csv` file that holds it.

One `FrameRecord` per pipeline frame (the camera's rate, about 4-10 Hz). The CSV columns are
the record's field names, in field order, so a file reads like the dataclass. The writer flushes
every row: a run that crashes keeps every frame it finished.
"""
from __future__ import annotations

import csv
import math
from dataclasses import MISSING, dataclass, fields
from pathlib import Path
from typing import IO, Iterable, Mapping

from demo.safety import SAFETY_SWITCHES
from pipeline.errors import MissingInputError


STIFFNESS_MODES = ("compliant", "stiff")
SAFETY_STATES = SAFETY_SWITCHES  # "on" / "off": demo.safety.Case.switch


@dataclass(frozen=True)
class FrameRecord:
    """One pipeline frame as the demo saw and decided it.

    Features are the reduced vector [gamma', d', d_dot', alpha', alpha_dot'], scaled to [0, 1]
    (NaN where the pipeline could not compute them). ``raw`` is the reduced classifier's 0/1
    output, ``smoothed`` its 1 s window mean and ``intentional`` the decision (mean >= 0.5).
    ``raw_full`` / ``intentional_full`` are the full-feature classifier run beside it for the
    paper's comparison (NaN / None when not run). ``event`` is the scenario's latest event letter
    at time ``t`` ("" before the first). ``fault`` names the sensor faults acting at ``t``
    (their specs joined by ``+``), ``problem`` why the frame could not be used ("" when it could:
    a refused camera frame, stale pads, an error caught in the per-frame path).
    """

    t: float
    gamma: float
    d: float
    d_dot: float
    alpha: float
    alpha_dot: float
    raw: int
    smoothed: float
    intentional: bool
    raw_full: float
    intentional_full: bool | None
    valid: bool
    ground_truth: bool
    stiffness: str
    safety: str
    ee_x_m: float
    ee_y_m: float
    ee_z_m: float
    ee_speed_mps: float
    force_n: float
    event: str
    fault: str = ""
    problem: str = ""

    def __post_init__(self) -> None:
        for name in ("t", "gamma", "d", "d_dot", "alpha", "alpha_dot", "smoothed", "raw_full",
                     "ee_x_m", "ee_y_m", "ee_z_m", "ee_speed_mps", "force_n"):
            object.__setattr__(self, name, float(getattr(self, name)))
        if not math.isfinite(self.t):
            raise ValueError(f"FrameRecord.t must be finite, got {self.t}")
        if self.raw not in (0, 1):
            raise ValueError(f"FrameRecord.raw must be 0 or 1, got {self.raw!r}")
        object.__setattr__(self, "raw", int(self.raw))
        for name in ("intentional", "valid", "ground_truth"):
            object.__setattr__(self, name, bool(getattr(self, name)))
        if self.intentional_full is not None:
            object.__setattr__(self, "intentional_full", bool(self.intentional_full))
        if self.stiffness not in STIFFNESS_MODES:
            raise ValueError(f"FrameRecord.stiffness must be one of {STIFFNESS_MODES}, got {self.stiffness!r}")
        if self.safety not in SAFETY_STATES:
            raise ValueError(f"FrameRecord.safety must be one of {SAFETY_STATES}, got {self.safety!r}")
        if not isinstance(self.event, str) or any(c in self.event for c in ",\r\n"):
            raise ValueError(f"FrameRecord.event must be a short label such as 'C', got {self.event!r}")
        for name in ("fault", "problem"):
            object.__setattr__(self, name, one_line(getattr(self, name)))


COLUMNS = tuple(f.name for f in fields(FrameRecord))
_OPTIONAL_COLUMNS = frozenset(f.name for f in fields(FrameRecord) if f.default is not MISSING)


def one_line(text) -> str:
    """A free text as one CSV-safe field (no commas or line breaks)."""
    return " ".join(str(text).replace(",", ";").split())
_FLOAT_COLUMNS = frozenset(
    ("t", "gamma", "d", "d_dot", "alpha", "alpha_dot", "smoothed", "raw_full",
     "ee_x_m", "ee_y_m", "ee_z_m", "ee_speed_mps", "force_n")
)
_BOOL_COLUMNS = frozenset(("intentional", "valid", "ground_truth"))


def active_event(events: Mapping[str, float], t: float) -> str:
    """The letter of the latest event at or before ``t`` ("" before the first event)."""
    passed = [(time, letter) for letter, time in events.items() if time <= t]
    return max(passed)[1] if passed else ""


def _format(name: str, value) -> str:
    if name in _FLOAT_COLUMNS:
        return repr(value)  # shortest text that reads back to the same float; NaN -> 'nan'
    if name in _BOOL_COLUMNS or name == "raw":
        return str(int(value))
    if name == "intentional_full":
        return "" if value is None else str(int(value))
    return value


def record_to_row(record: FrameRecord) -> list[str]:
    return [_format(name, getattr(record, name)) for name in COLUMNS]


class FramesCsvWriter:
    """Writes `frames.csv` one record at a time (header first, flushed after every row).

    Use as a context manager, or call `close()`.
    """

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._file: IO[str] | None = self.path.open("w", newline="", encoding="utf-8")
        self._csv = csv.writer(self._file)
        self._csv.writerow(COLUMNS)
        self._file.flush()
        self.rows_written = 0

    def write(self, record: FrameRecord) -> None:
        if self._file is None:
            raise ValueError(f"{self.path}: writer is closed")
        self._csv.writerow(record_to_row(record))
        self._file.flush()
        self.rows_written += 1

    def write_all(self, records: Iterable[FrameRecord]) -> None:
        for record in records:
            self.write(record)

    def close(self) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None

    def __enter__(self) -> FramesCsvWriter:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def write_frames_csv(path: str | Path, records: Iterable[FrameRecord]) -> Path:
    with FramesCsvWriter(path) as writer:
        writer.write_all(records)
    return Path(path)


def _parse(name: str, text: str, where: str):
    try:
        if name in _FLOAT_COLUMNS:
            return float(text)
        if name in _BOOL_COLUMNS or name == "raw":
            if text not in ("0", "1"):
                raise ValueError
            return int(text) if name == "raw" else text == "1"
        if name == "intentional_full":
            if text not in ("", "0", "1"):
                raise ValueError
            return None if text == "" else text == "1"
    except ValueError:
        expected = "a number" if name in _FLOAT_COLUMNS else "0 or 1" + (" or empty" if name == "intentional_full" else "")
        raise ValueError(f"{where}, column '{name}': expected {expected}, got {text!r}") from None
    return text


def read_frames_csv(path: str | Path) -> list[FrameRecord]:
    """Read a `frames.csv` back into records. Extra columns are ignored; missing ones are errors."""
    path = Path(path)
    if not path.is_file():
        raise MissingInputError(f"frames file not found: {path}")
    with path.open(newline="", encoding="utf-8") as f:
        reader = csv.reader(f)
        header = next(reader, None)
        if header is None:
            raise ValueError(f"{path}: empty file, expected a header with columns {', '.join(COLUMNS)}")
        missing = [c for c in COLUMNS if c not in header and c not in _OPTIONAL_COLUMNS]
        if missing:
            raise ValueError(f"{path}, line 1: missing column(s) {', '.join(missing)}")
        index = {name: header.index(name) for name in COLUMNS if name in header}
        records = []
        for row in reader:
            where = f"{path}, line {reader.line_num}"
            if not row:
                continue
            if len(row) != len(header):
                raise ValueError(f"{where}: {len(row)} fields, the header has {len(header)}")
            values = {name: _parse(name, row[i], where) for name, i in index.items()}
            try:
                records.append(FrameRecord(**values))
            except ValueError as exc:
                raise ValueError(f"{where}: {exc}") from None
        return records
