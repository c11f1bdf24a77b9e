"""Checks every command runs on its options before any work, each failing with one clear line.

An output path is checked before the work that would fill it, so a typo costs nothing; an
input path names the option it came from.
"""
from __future__ import annotations

import os
import tempfile
from pathlib import Path

from pipeline.errors import InputError, MissingInputError


def output_file(path, option: str, inputs=(), dataset_output: bool = False) -> Path:
    """A file the command will write: not a folder, in a folder that exists and takes files, and
    nothing that writing it would lose:

    - not one of the command's own inputs (``inputs``: (option, path) pairs; None paths skipped):
      ``train --data d.csv --out d.csv`` replaced the data with the model;
    - not a dataset CSV (rows of six numbers: the paper's files are not shipped, a student who
      overwrote one had to fetch it again), unless the command writes datasets
      (``dataset_output``); then an existing file must be one it wrote (``NAME.recipe.json``
      beside it: made again, or resumed).
    """
    path = Path(path)
    if path.is_dir():
        raise InputError(f"{option} {path}: is a folder, expected a file name")
    for other_option, other in inputs:
        if other is None:
            continue
        # a dataset's companions (its scaling, sidecar, recipe) are read with it, or belong to it
        for kept in (Path(other), *_companions(Path(other))):
            if _same_file(path, kept):
                what = other_option if kept == Path(other) else f"{other_option}'s {kept.name}"
                raise InputError(f"{option} {path}: is also the command's input ({what}); writing it would "
                                 "lose that: choose another file")
    if path.is_file():
        if dataset_output:
            from demo.dataset.checkpoints import checkpoint_dir
            from demo.dataset.generation import recipe_path

            # its recipe says this command wrote it; its episodes folder, that a run stopped while writing
            if not (recipe_path(path).is_file() or checkpoint_dir(path).is_dir()):
                raise InputError(f"{option} {path}: exists and was not written by phri-demo dataset (no "
                                 f"{recipe_path(path).name} beside it): choose another name, or remove it first")
        elif looks_like_dataset(path):
            raise InputError(f"{option} {path}: is a dataset CSV (rows of six numbers); this command does not "
                             "write over one: choose another file")
    _writable_folder(path.parent if str(path.parent) else Path("."), f"{option} {path}")
    return path


def note_scaling_mismatch(what_a: str, scaling_a, what_b: str, scaling_b) -> None:
    """Say so (stderr) when two sets of scaling constants differ: features scaled one way mean
    nothing under the other (a d' of 0.1 at d_max 1.27 m is 0.44 at 0.29 m). Each is a
    FeatureScaling, a path to a scaling JSON, or None (unknown: nothing said)."""
    import sys

    from pipeline.scaling import FeatureScaling

    def constants(s):
        if s is None:
            return None
        if isinstance(s, (str, Path)):
            try:
                s = FeatureScaling.load(s) if Path(s).is_file() else None
            except Exception:  # noqa: BLE001 -- a bad file is the reader's error to report, not this note's
                return None
        return None if s is None else {k: round(float(v), 9) for k, v in s.to_dict().items()}

    a, b = constants(scaling_a), constants(scaling_b)
    if a is not None and b is not None and a != b:
        differ = ", ".join(f"{k} {a[k]:g} / {b[k]:g}" for k in a if a.get(k) != b.get(k))
        print(f"note: {what_a} and {what_b} were scaled with different constants ({differ}): the features "
              "of one mean something else under the other", file=sys.stderr)


def looks_like_dataset(path: Path) -> bool:
    """The first line is six comma-separated numbers: the paper's CSV layout (features, label)."""
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            first = f.readline(4096)
    except OSError:
        return False
    fields = first.strip().split(",")
    if len(fields) != 6:
        return False
    try:
        [float(v) for v in fields]
    except ValueError:
        return False
    return True


def _companions(path: Path) -> list[Path]:
    from pipeline.datasets import companion_path

    if not path.name.endswith(".csv"):
        return []
    return [companion_path(path, s) for s in (".scaling.json", ".sidecar.csv", ".recipe.json", ".full.npz")]


def _same_file(a: Path, b: Path) -> bool:
    try:
        return a.exists() and b.exists() and os.path.samefile(a, b)
    except OSError:
        return False


def output_dir(path, option: str) -> Path:
    """A folder the command will write into (made if missing)."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise InputError(f"{option} {path}: is a file, expected a folder")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"{option} {path}: cannot create the folder ({exc.strerror or exc})") from None
    _writable_folder(path, f"{option} {path}")
    return path


def _writable_folder(folder: Path, what: str) -> None:
    if not folder.is_dir():
        raise InputError(f"{what}: the folder {folder} does not exist")
    try:  # os.access says yes to root on a read-only mount: try it
        with tempfile.NamedTemporaryFile(dir=folder, prefix=".phri-write-check-"):
            pass
    except OSError as exc:
        raise InputError(f"{what}: cannot write in {folder} ({exc.strerror or exc})") from None


def input_file(path, option: str) -> Path:
    """A file the command reads: there, and a file."""
    path = Path(path)
    if path.is_dir():
        raise InputError(f"{option} {path}: is a folder, expected a file")
    if not path.is_file():
        raise MissingInputError(f"{option} {path}: file not found")
    if not os.access(path, os.R_OK):
        raise InputError(f"{option} {path}: cannot be read (permissions)")
    return path


def dataset_file(value, option: str):
    """A training/test CSV (or "default"); a model file given by mistake is named as such."""
    if value is None or str(value) == "default":
        return value
    path = input_file(value, option)
    with path.open("rb") as f:
        head = f.read(64).lstrip()
    if head.startswith(b"{"):
        raise InputError(f"{option} {path}: this is a model file (JSON), not a dataset CSV; "
                         "pass it with --model")
    return path


def training_data(value, option: str):
    """A training CSV (or "default"/None) that reads and that kNN-11 can be trained on: too few
    rows or one label are said now, before any work (and before --overwrite clears anything)."""
    path = dataset_file(value, option)
    if path is None or str(path) == "default":
        return path
    from pipeline.datasets import read_dataset
    from pipeline.model_io import check_trainable

    check_trainable(read_dataset(path, sidecar=False).y, "knn11", path.name)  # a malformed file: its line now
    return path


def non_negative_int(value: int, option: str) -> int:
    if value < 0:
        raise InputError(f"{option} must be >= 0, got {value}")
    return value


def positive(value, option: str):
    if not value > 0:
        raise InputError(f"{option} must be > 0, got {value}")
    return value
