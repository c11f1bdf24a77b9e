"""Checks every command runs on its options before any work, each failing with one clear line.

An output path is checked before the work that would fill it, so a typo costs nothing; an
input path names the option it came from.
"""
from __future__ import annotations

import os
import tempfile
from pathlib import Path

from pipeline.errors import InputError, MissingInputError


def output_file(path, option: str) -> Path:
    """A file the command will write: not a folder, in a folder that exists and takes files."""
    path = Path(path)
    if path.is_dir():
        raise InputError(f"{option} {path}: is a folder, expected a file name")
    _writable_folder(path.parent if str(path.parent) else Path("."), f"{option} {path}")
    return path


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
