"""Dataset files in the paper's layout, with an optional sidecar.

``NAME.csv``: no header, one frame per line, six numbers ``TS, HP, GA, GS, HS, label``
(``DATASET_COLUMNS`` then the label, 1 = intentional), as the paper's released files.

``NAME.scaling.json`` (optional): the :class:`~pipeline.scaling.FeatureScaling` the features
were scaled with, which a model trained on them must reuse.

``NAME.sidecar.csv`` (optional, same number of frames): a header line ``episode,t,ground_truth``
then per frame the episode id (text), the time within the episode (s) and the ground truth
(0/1: the intent the scenario script knew). For generated data the label is the ground truth;
the sidecar keeps it beside the episode and time so that episode-grouped folds and per-episode
plots are possible. Extra sidecar columns are kept as text.

Malformed input raises :class:`DatasetError` naming the file, line and column.
"""
from __future__ import annotations

import csv
import hashlib
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .feature_sets import DATASET_COLUMNS
from .errors import InputError, MissingInputError

CSV_COLUMNS = DATASET_COLUMNS + ("label",)
SIDECAR_COLUMNS = ("episode", "t", "ground_truth")


class DatasetError(InputError):
    """A malformed dataset file; the message names the file, line and column."""

    def __init__(self, path, problem: str, line: int | None = None, column: int | None = None,
                 column_name: str | None = None):
        where = str(path)
        if line is not None:
            where += f", line {line}"
        if column is not None:
            where += f", column {column}" + (f" ({column_name})" if column_name else "")
        super().__init__(f"{where}: {problem}")
        self.path, self.line, self.column = str(path), line, column

    def __reduce__(self):  # rebuilt from its message in another process (a worker's error)
        return (_rebuilt_dataset_error, (str(self), self.path, self.line, self.column))


def _rebuilt_dataset_error(message: str, path: str, line, column) -> DatasetError:
    error = DatasetError.__new__(DatasetError)
    InputError.__init__(error, message)
    error.path, error.line, error.column = path, line, column
    return error


@dataclass(frozen=True)
class Sidecar:
    episode: np.ndarray  # (n,) str
    t: np.ndarray  # (n,) float, s
    ground_truth: np.ndarray  # (n,) int 0/1
    extra: dict[str, np.ndarray] = field(default_factory=dict)  # other columns, as text


@dataclass(frozen=True)
class Dataset:
    """X: (n, 5) features in ``DATASET_COLUMNS`` order; y: (n,) int labels 0/1."""

    X: np.ndarray
    y: np.ndarray
    sidecar: Sidecar | None = None
    source: str | None = None

    def __post_init__(self) -> None:
        X = np.asarray(self.X, dtype=float)
        labels = np.asarray(self.y).reshape(-1)
        try:
            exact = np.isin(labels.astype(float), (0.0, 1.0))
        except (TypeError, ValueError):
            exact = np.zeros(labels.shape, dtype=bool)
        if not exact.all():  # a 1.7 or a NaN is no label: never truncate one into 1 or 0
            bad = labels[~exact][:3].tolist()
            raise InputError(f"Dataset: labels must be 0 or 1, got {bad}{' ...' if (~exact).sum() > 3 else ''}")
        y = labels.astype(float).astype(int)
        if X.ndim != 2 or X.shape[1] != len(DATASET_COLUMNS) or X.shape[0] != y.size:
            raise InputError(f"Dataset: X must be (n, {len(DATASET_COLUMNS)}) and y (n,), got {X.shape}, {y.shape}")
        if self.sidecar is not None:
            s = self.sidecar
            sizes = {"episode": np.size(s.episode), "t": np.size(s.t), "ground_truth": np.size(s.ground_truth),
                     **{k: np.size(v) for k, v in s.extra.items()}}
            wrong = {k: n for k, n in sizes.items() if n != y.size}
            if wrong:
                raise InputError(f"Dataset: sidecar columns {wrong} have not the data's {y.size} frames")
        object.__setattr__(self, "X", X)
        object.__setattr__(self, "y", y)

    def __len__(self) -> int:
        return self.y.size

    @property
    def episodes(self) -> np.ndarray | None:
        return None if self.sidecar is None else self.sidecar.episode

    def take(self, index) -> Dataset:
        """The frames at ``index`` (e.g. a permutation), sidecar included."""
        index = np.asarray(index)
        side = None
        if self.sidecar is not None:
            s = self.sidecar
            side = Sidecar(s.episode[index], s.t[index], s.ground_truth[index],
                           {k: v[index] for k, v in s.extra.items()})
        return Dataset(self.X[index], self.y[index], side, self.source)


def companion_path(csv_path: str | Path, suffix: str) -> Path:
    """A file that travels with a dataset: ``data.csv`` + ``.sidecar.csv`` -> ``data.sidecar.csv``."""
    path = Path(csv_path)
    stem = path.name[: -len(".csv")] if path.name.endswith(".csv") else path.name
    return path.with_name(stem + suffix)


def sidecar_path(csv_path: str | Path) -> Path:
    """``data.csv`` -> ``data.sidecar.csv``."""
    return companion_path(csv_path, ".sidecar.csv")


def scaling_path(csv_path: str | Path) -> Path:
    """``data.csv`` -> ``data.scaling.json``: the feature scaling the data was made with."""
    return companion_path(csv_path, ".scaling.json")


def sha256_file(path: str | Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def read_rows(path: str | Path) -> list[list[str]]:
    """The data lines of a paper-layout CSV, as text, in file order, each checked."""
    path = Path(path)
    if path.is_dir():
        raise InputError(f"{path}: is a folder, expected a dataset CSV file")
    if not path.is_file():
        raise MissingInputError(f"dataset file not found: {path}")
    rows = []
    with path.open(newline="", encoding="utf-8") as f:
        line_no = 0
        try:
            for line_no, row in enumerate(csv.reader(f), start=1):
                _check_row(path, line_no, row)
                rows.append(row)
        except UnicodeDecodeError as exc:
            raise DatasetError(path, f"not a text CSV file (undecodable byte 0x{exc.object[exc.start]:02x})",
                               line_no + 1) from None
    if not rows:
        raise DatasetError(path, "empty file: expected one frame per line, "
                           f"{len(CSV_COLUMNS)} numbers: {', '.join(CSV_COLUMNS)}")
    return rows


def rows_to_arrays(rows: list[list[str]]) -> tuple[np.ndarray, np.ndarray]:
    """X (n x 5) and y (n,) from checked rows (see :func:`read_rows`)."""
    data = np.array(rows, dtype=float)
    return data[:, :-1], data[:, -1].astype(int)


def _parse_number(path, text: str, line_no: int, col: int, name: str, binary: bool = False) -> float:
    """One field as a finite float (0 or 1 when ``binary``), or a DatasetError saying where."""
    try:
        value = float(text)
    except ValueError:
        raise DatasetError(path, f"not a number: {text!r}", line_no, col, name) from None
    if not math.isfinite(value):
        raise DatasetError(path, f"not a finite number: {text!r}", line_no, col, name)
    if binary and value not in (0.0, 1.0):
        raise DatasetError(path, f"{name} must be 0 or 1, got {text!r}", line_no, col, name)
    return value


def _check_row(path: Path, line_no: int, row: list[str]) -> None:
    if len(row) != len(CSV_COLUMNS):
        raise DatasetError(path, f"expected {len(CSV_COLUMNS)} comma-separated values "
                           f"({', '.join(CSV_COLUMNS)}), got {len(row)}", line_no)
    for col, text in enumerate(row, start=1):
        name = CSV_COLUMNS[col - 1]
        _parse_number(path, text, line_no, col, name, binary=name == "label")


def read_sidecar(path: str | Path, n_rows: int | None = None) -> Sidecar:
    path = Path(path)
    try:
        with path.open(newline="", encoding="utf-8") as f:
            lines = list(csv.reader(f))
    except UnicodeDecodeError as exc:
        raise DatasetError(path, f"not a UTF-8 text CSV (byte {exc.start})") from None
    if not lines:
        raise DatasetError(path, f"empty file: expected a header {','.join(SIDECAR_COLUMNS)}")
    header = [h.strip() for h in lines[0]]
    missing = [c for c in SIDECAR_COLUMNS if c not in header]
    if missing:
        raise DatasetError(path, f"header lacks column(s) {missing}; got {header}", 1)
    if len(set(header)) != len(header):
        raise DatasetError(path, f"repeated column names in header {header}", 1)
    index = {name: header.index(name) for name in header}
    episode, times, truth = [], [], []
    for line_no, row in enumerate(lines[1:], start=2):
        if len(row) != len(header):
            raise DatasetError(path, f"expected {len(header)} values, got {len(row)}", line_no)
        episode.append(row[index["episode"]])
        for name, out in (("t", times), ("ground_truth", truth)):
            col = index[name] + 1
            out.append(_parse_number(path, row[col - 1], line_no, col, name, binary=name == "ground_truth"))
    if n_rows is not None and len(times) != n_rows:
        raise DatasetError(path, f"has {len(times)} frames but its dataset has {n_rows}")
    extra = {name: np.array([row[i] for row in lines[1:]], dtype=str)
             for name, i in index.items() if name not in SIDECAR_COLUMNS}
    return Sidecar(np.array(episode, dtype=str), np.array(times), np.array(truth, dtype=int), extra)


def read_dataset(path: str | Path, sidecar: bool | None = None) -> Dataset:
    """Read ``path``; the sidecar too if it exists (``sidecar=None``), must exist (True) or not (False)."""
    path = Path(path)
    X, y = rows_to_arrays(read_rows(path))
    side_path = sidecar_path(path)
    side = None
    if sidecar or (sidecar is None and side_path.is_file()):
        if not side_path.is_file():
            raise MissingInputError(f"sidecar file not found: {side_path}")
        side = read_sidecar(side_path, n_rows=y.size)
    return Dataset(X, y, side, str(path))


def format_number(value: float) -> str:
    """Shortest text that reads back to the same float; integers without '.0' (as the paper's files)."""
    value = float(value)
    if not math.isfinite(value):
        raise InputError(f"cannot write a non-finite value: {value}")
    if value.is_integer() and abs(value) < 1e15:
        return str(int(value))
    return repr(value)


def write_dataset(path: str | Path, dataset: Dataset) -> None:
    """Write ``path`` in the paper's layout (and its sidecar when the dataset has one)."""
    path = Path(path)
    if not np.isfinite(dataset.X).all():
        raise InputError(f"{path}: refusing to write NaN or inf features")
    if not np.isin(dataset.y, (0, 1)).all():
        raise InputError(f"{path}: labels must be 0 or 1")
    with path.open("w", newline="") as f:
        for x, label in zip(dataset.X, dataset.y):
            f.write(",".join([format_number(v) for v in x] + [str(int(label))]) + "\n")
    if dataset.sidecar is not None:
        s = dataset.sidecar
        names = list(SIDECAR_COLUMNS) + list(s.extra)
        with sidecar_path(path).open("w", newline="") as f:
            writer = csv.writer(f, lineterminator="\n")
            writer.writerow(names)
            for i in range(len(dataset)):
                writer.writerow([s.episode[i], format_number(s.t[i]), int(s.ground_truth[i])]
                                + [s.extra[k][i] for k in s.extra])
