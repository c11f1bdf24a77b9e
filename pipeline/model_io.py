"""Model files: a trained classifier as plain JSON, whose loading cannot run code.

No pickle or joblib: a model file may come from anywhere. The file records what the model
needs and where it came from (model name and settings, feature set, scaling constants, the
training data's sha256 and size, library versions) and the training inputs themselves. Loading
refits the classifier on them: for kNN that *is* the model (exact whatever the versions); SVC
is deterministic; the MLP (random_state=1) is deterministic for one library version, so a
version change is warned about. A checksum over the arrays catches corruption.
"""
from __future__ import annotations

import hashlib
import json
import platform
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import sklearn

from .datasets import Dataset
from .feature_sets import FeatureSet
from .models import MODEL_NAMES, check_model_name, make_runtime_classifier
from .scaling import FeatureScaling
from .errors import InputError, MissingInputError

FORMAT = "phri-intention-model"
FORMAT_VERSION = 1


class ModelFileError(InputError):
    """A model file that is corrupt, of another format, or not what the caller expects."""


def library_versions() -> dict[str, str]:
    return {"python": platform.python_version(), "numpy": np.__version__, "scikit-learn": sklearn.__version__}


@dataclass(frozen=True)
class TrainedModel:
    """A fitted classifier with everything needed to run it on new frames.

    ``X`` holds the training inputs (the feature set's columns, dataset order), ``y`` the labels.
    ``training_data``: ``name``, ``sha256`` (of the CSV file's bytes), ``rows``, ``positives``.
    """

    model: str
    feature_set: FeatureSet
    scaling: FeatureScaling
    scaling_source: str
    X: np.ndarray
    y: np.ndarray
    training_data: dict
    library_versions: dict = field(default_factory=library_versions)
    classifier: object = field(default=None, repr=False, compare=False)

    def predict(self, X_selected) -> np.ndarray:
        return self.classifier.predict(np.asarray(X_selected, dtype=float))


def check_trainable(y, model: str, source: str) -> None:
    """Training needs both labels, and a kNN needs at least k rows: say so, naming the data."""
    from .models import KNN_NEIGHBORS

    labels = np.unique(np.asarray(y).astype(int))
    if labels.size < 2:
        raise InputError(f"training data {source}: needs both labels (0 and 1), has only {labels.tolist()}")
    k = KNN_NEIGHBORS.get(model)
    if k is not None and len(y) < k:
        raise InputError(f"training data {source}: {model} needs at least {k} rows, has {len(y)}")


def train_model(
    dataset: Dataset,
    model: str = "knn11",
    feature_set: FeatureSet | str = "all",
    scaling: FeatureScaling | None = None,
    scaling_source: str = "default constants (not recorded with the data)",
    data_name: str | None = None,
    data_sha256: str | None = None,
) -> TrainedModel:
    check_model_name(model)
    fs = FeatureSet.parse(feature_set)
    X = fs.select(dataset.X)
    y = dataset.y.astype(int)
    check_trainable(y, model, str(data_name or dataset.source))
    classifier = make_runtime_classifier(model).fit(X, y)
    info = {"name": data_name or (Path(dataset.source).name if dataset.source else None),
            "sha256": data_sha256, "rows": int(y.size), "positives": int(y.sum())}
    return TrainedModel(model, fs, scaling or FeatureScaling(), scaling_source, X, y, info,
                        library_versions(), classifier)


def _arrays_sha256(X: list, y: list) -> str:
    text = json.dumps({"X": X, "y": y}, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def save_model(model: TrainedModel, path: str | Path) -> None:
    X = model.X.tolist()
    y = [int(v) for v in model.y]
    doc = {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "model": model.model,
        "feature_set": model.feature_set.name,
        "columns": list(model.feature_set.columns),
        "gating": model.feature_set.gating,
        "scaling": model.scaling.to_dict(),
        "scaling_source": model.scaling_source,
        "training_data": model.training_data,
        "library_versions": model.library_versions,
        "arrays_sha256": _arrays_sha256(X, y),
    }
    # Metadata readable at the top, then the arrays one training row per line.
    head = json.dumps(doc, indent=2)[: -len("\n}")]
    rows = ",\n".join("    " + json.dumps(row) for row in X)
    Path(path).write_text(f'{head},\n  "X": [\n{rows}\n  ],\n  "y": {json.dumps(y)}\n}}\n')


def load_model(path: str | Path, feature_set: FeatureSet | str | None = None) -> TrainedModel:
    """Read and refit a model file; ``feature_set``, if given, must be the one it was trained on."""
    path = Path(path)
    if not path.is_file():
        raise MissingInputError(f"model file not found: {path}")
    try:
        doc = json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise ModelFileError(f"{path}: not a valid model file (corrupt JSON: {exc})") from None

    def fail(problem: str):
        raise ModelFileError(f"{path}: {problem}")

    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        fail(f"not a {FORMAT} file")
    if doc.get("format_version") != FORMAT_VERSION:
        fail(f"format version {doc.get('format_version')!r}, this code reads {FORMAT_VERSION}")
    required = ("model", "feature_set", "columns", "scaling", "scaling_source", "training_data",
                "library_versions", "arrays_sha256", "X", "y")
    missing = [k for k in required if k not in doc]
    if missing:
        fail(f"missing fields {missing}")
    if doc["model"] not in MODEL_NAMES:
        fail(f"unknown model {doc['model']!r}")
    try:
        fs = FeatureSet.parse(doc["feature_set"])
    except ValueError as exc:
        fail(f"feature_set: {exc}")
    if list(fs.columns) != doc["columns"]:
        fail(f"columns {doc['columns']} do not belong to feature set {fs.name}")
    if feature_set is not None:
        expected = FeatureSet.parse(feature_set)
        if expected != fs:
            fail(f"trained on feature set {fs.name}, but {expected.name} was asked for; "
                 f"train a model with --features {expected.name}")
    try:
        scaling = FeatureScaling.from_dict(doc["scaling"], source="scaling")
    except ValueError as exc:
        fail(str(exc))
    if _arrays_sha256(doc["X"], doc["y"]) != doc["arrays_sha256"]:
        fail("training arrays do not match their checksum (the file was modified or corrupted)")
    try:
        X = np.array(doc["X"], dtype=float)
        labels = np.array(doc["y"], dtype=float)  # as written: a 0.5 must not pass as 0
    except (TypeError, ValueError) as exc:
        fail(f"training arrays are not numeric ({exc})")
    if X.ndim != 2 or X.shape[1] != len(fs.columns) or X.shape[0] != labels.size or labels.size == 0:
        fail(f"training arrays have shapes {X.shape} and {labels.shape}, expected (n, {len(fs.columns)}) and (n,)")
    if not np.isfinite(X).all() or not np.isin(labels, (0.0, 1.0)).all():
        fail("training arrays hold non-finite features or labels other than 0/1")
    y = labels.astype(int)
    try:  # what training would refuse, a file must not bring in (one label: always intentional)
        check_trainable(y, doc["model"], str(path.name))
    except InputError as exc:
        fail(str(exc))
    for name in ("training_data", "library_versions"):
        if not isinstance(doc[name], dict):
            fail(f"{name} must be a JSON object, got {type(doc[name]).__name__}")

    saved = doc["library_versions"]
    if doc["model"] == "nn" and saved.get("scikit-learn") != sklearn.__version__:
        warnings.warn(f"{path}: MLP trained with scikit-learn {saved.get('scikit-learn')}, refit with "
                      f"{sklearn.__version__}; its predictions may differ slightly", stacklevel=2)
    classifier = make_runtime_classifier(doc["model"]).fit(X, y)
    return TrainedModel(doc["model"], fs, scaling, str(doc["scaling_source"]), X, y,
                        dict(doc["training_data"]), dict(saved), classifier)
