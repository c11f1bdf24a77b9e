"""Model files: JSON only, complete, and loud about corruption or the wrong feature set."""
from __future__ import annotations

import json

import numpy as np
import pytest

from pipeline.datasets import Dataset
from pipeline.model_io import ModelFileError, load_model, save_model, train_model
from pipeline.scaling import FeatureScaling


def dataset(n=200, seed=0) -> Dataset:
    rng = np.random.default_rng(seed)
    X = rng.random((n, 5))
    X[:, 0] = rng.integers(0, 2, n)
    y = ((X[:, 0] == 1) & (X[:, 1] < 0.4) & (X[:, 2] < 0.5)).astype(int)
    return Dataset(X, y)


SCALING = FeatureScaling(d_max_m=1.2, d_dot_max_mps=1.5, alpha_max_rad=3.0, alpha_dot_max_radps=9.0)


@pytest.mark.parametrize("model", ["knn11", "svm"])
def test_round_trip_predicts_the_same(tmp_path, model):
    trained = train_model(dataset(), model, "TS+HP+GA", SCALING, "fitted", "train.csv", "ab" * 32)
    path = tmp_path / "model.json"
    save_model(trained, path)
    doc = json.loads(path.read_text())  # plain JSON: loading it runs no code
    assert doc["feature_set"] == "TS+HP+GA" and doc["columns"] == ["TS", "HP", "GA"]
    assert doc["training_data"] == {"name": "train.csv", "sha256": "ab" * 32, "rows": 200,
                                    "positives": int(dataset().y.sum())}
    assert {"python", "numpy", "scikit-learn"} <= set(doc["library_versions"])
    loaded = load_model(path, feature_set="ts+hp+ga")
    assert loaded.scaling == SCALING and loaded.scaling_source == "fitted"
    queries = np.random.default_rng(5).random((100, 3))
    np.testing.assert_array_equal(loaded.predict(queries), trained.predict(queries))


def test_wrong_feature_set_is_refused(tmp_path):
    path = tmp_path / "model.json"
    save_model(train_model(dataset(), "knn11", "TS+HP"), path)
    with pytest.raises(ModelFileError, match="trained on feature set TS\\+HP, but TS\\+HP\\+GA\\+GS"):
        load_model(path, feature_set="TS+HP+GA+GS")


def test_corrupt_files_are_refused(tmp_path):
    path = tmp_path / "model.json"
    save_model(train_model(dataset(), "knn11", "all"), path)
    text = path.read_text()

    (tmp_path / "truncated.json").write_text(text[: len(text) // 2])
    with pytest.raises(ModelFileError, match="corrupt JSON"):
        load_model(tmp_path / "truncated.json")

    doc = json.loads(text)
    doc["X"][3][1] += 0.25
    (tmp_path / "edited.json").write_text(json.dumps(doc))
    with pytest.raises(ModelFileError, match="checksum"):
        load_model(tmp_path / "edited.json")

    doc = json.loads(text)
    doc["columns"] = ["TS", "HP"]
    (tmp_path / "columns.json").write_text(json.dumps(doc))
    with pytest.raises(ModelFileError, match="do not belong to feature set"):
        load_model(tmp_path / "columns.json")

    (tmp_path / "other.json").write_text('{"format": "something-else"}')
    with pytest.raises(ModelFileError, match="not a phri-intention-model file"):
        load_model(tmp_path / "other.json")

    with pytest.raises(FileNotFoundError):
        load_model(tmp_path / "absent.json")


def test_training_needs_both_labels():
    data = dataset()
    with pytest.raises(ValueError, match="needs both labels"):
        train_model(Dataset(data.X, np.zeros(len(data), dtype=int)), "knn11")


def test_a_consistent_file_that_training_would_refuse_is_refused(tmp_path):
    """Edited with its checksum made again: one label only (a robot that says intentional to every
    valid frame), a label of 0.5, too few rows for kNN-11, metadata that is not an object."""
    from pipeline.model_io import _arrays_sha256

    path = tmp_path / "model.json"
    save_model(train_model(dataset(), "knn11", "all"), path)
    original = json.loads(path.read_text())

    def edited(name, **changes):
        doc = {**original, **changes}
        doc["arrays_sha256"] = _arrays_sha256(doc["X"], doc["y"])
        (tmp_path / name).write_text(json.dumps(doc))
        return tmp_path / name

    with pytest.raises(ModelFileError, match="needs both labels"):
        load_model(edited("ones.json", y=[1] * len(original["y"])))
    with pytest.raises(ModelFileError, match="labels other than 0/1"):
        load_model(edited("half.json", y=[0.5] + original["y"][1:]))
    with pytest.raises(ModelFileError, match="needs at least 11 rows, has 5"):
        load_model(edited("few.json", X=original["X"][:5], y=[0, 1, 0, 1, 0]))
    with pytest.raises(ModelFileError, match="training_data must be a JSON object"):
        load_model(edited("meta.json", training_data=[1, 2]))
    with pytest.raises(ValueError, match=r"labels must be 0 or 1, got \[1.7"):
        Dataset(np.zeros((2, 5)), [1.7, 0.0])
