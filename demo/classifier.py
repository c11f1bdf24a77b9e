"""The robot's intention classifier: kNN-11 trained on the committed synthetic data, or on any CSV.

The default training set (``demo/data/default_train.csv``) is made by ``phri-demo dataset`` (its
recipe beside it) and comes with the scaling constants its features were computed with
(``default_train.scaling.json``); the robot's feature extractor must use the same constants, so
a model trained on another CSV (say the paper's real data, whose constants were not published)
still scales the simulated features with these unless that CSV brings its own.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pipeline.datasets import read_dataset, scaling_path, sha256_file
from pipeline.knn import FastKNN
from pipeline.model_io import TrainedModel, train_model
from pipeline.scaling import FeatureScaling
from pipeline.smoothing import SmoothingConfig
from pipeline.errors import MissingInputError

DATA_DIR = Path(__file__).resolve().parent / "data"
DEFAULT_TRAIN_CSV = DATA_DIR / "default_train.csv"
DEFAULT_FULL_NPZ = DATA_DIR / "default_train.full.npz"


def named_dataset(value):
    """``"default"`` -> the committed synthetic data's path; anything else (None too) as it is."""
    return DEFAULT_TRAIN_CSV if value is not None and str(value) == "default" else value


def resolve_training_csv(path: str | Path | None) -> Path:
    """``None`` or ``"default"`` -> the committed synthetic data; anything else must exist."""
    if path is None or str(path) == "default":
        if not DEFAULT_TRAIN_CSV.is_file():
            raise MissingInputError(
                f"the default synthetic training data {DEFAULT_TRAIN_CSV} is missing; regenerate it with "
                "the recipe in demo/data/README.md (`phri-demo dataset ...`) or pass a CSV path")
        return DEFAULT_TRAIN_CSV
    path = Path(path)
    if not path.is_file():
        raise MissingInputError(f"dataset file not found: {path}")
    return path


def find_scaling(*candidates: Path | None) -> tuple[FeatureScaling, str]:
    """The first scaling file that exists among ``candidates`` (and where it came from), else the
    placeholder constants."""
    for candidate in candidates:
        if candidate is not None and Path(candidate).is_file():
            return FeatureScaling.load(candidate), f"file {Path(candidate).name}"
    return FeatureScaling(), "default constants (not recorded with the data)"


def scaling_for(csv_path: Path) -> tuple[FeatureScaling, str]:
    """The scaling recorded beside a CSV, else the default data's (the simulated features are
    computed with those), else the placeholder constants."""
    return find_scaling(scaling_path(csv_path), scaling_path(DEFAULT_TRAIN_CSV))


def train_robot_model(train_csv: str | Path | None = None, model: str = "knn11",
                      feature_set: str = "all") -> TrainedModel:
    csv_path = resolve_training_csv(train_csv)
    scaling, source = scaling_for(csv_path)
    dataset = read_dataset(csv_path, sidecar=False)
    return train_model(dataset, model, feature_set, scaling, source, csv_path.name, sha256_file(csv_path))


@dataclass
class FullFeatureClassifier:
    """kNN-11 on the full per-sensor vector, run beside the reduced one for the paper's comparison."""

    classifier: FastKNN
    smoothing: SmoothingConfig

    @classmethod
    def load(cls, path: Path = DEFAULT_FULL_NPZ, smoothing: SmoothingConfig | None = None):
        """None when the full-vector training file is absent (the plot then says so)."""
        if not Path(path).is_file():
            return None
        with np.load(path, allow_pickle=False) as data:
            X, y = data["X"], data["y"].astype(int)
        return cls(FastKNN(11).fit(X, y), smoothing or SmoothingConfig())

