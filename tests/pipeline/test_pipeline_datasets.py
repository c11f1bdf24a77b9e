"""Dataset files: the paper's CSV layout, the sidecar, and errors that say where."""
from __future__ import annotations

import numpy as np
import pytest

from pipeline.datasets import (
    Dataset, DatasetError, Sidecar, read_dataset, read_rows, sidecar_path, write_dataset,
)
from pipeline.feature_sets import DATASET_COLUMNS, FeatureSet


def small_dataset(with_sidecar=True) -> Dataset:
    rng = np.random.default_rng(1)
    X = np.round(rng.random((12, 5)), 3)
    X[:4] = [0.0, 1.0, 1.0, 1.0, 0.0]  # the no-touch placeholder rows
    X[5, 2] = 1 / 3  # a value that needs all 17 digits
    y = (X[:, 1] < 0.5).astype(int)
    side = None
    if with_sidecar:
        side = Sidecar(np.array(["ep0"] * 6 + ["ep1"] * 6), np.tile(np.arange(6) * 0.25, 2), y.copy(),
                       {"action": np.array(["reach"] * 12)})
    return Dataset(X, y, side)


def test_write_read_round_trip_is_exact(tmp_path):
    data = small_dataset()
    path = tmp_path / "train.csv"
    write_dataset(path, data)
    assert sidecar_path(path).name == "train.sidecar.csv"
    first = path.read_text().splitlines()[0]
    assert first == "0,1,1,1,0," + str(data.y[0])  # integers written as the paper's files
    back = read_dataset(path)
    np.testing.assert_array_equal(back.X, data.X)
    np.testing.assert_array_equal(back.y, data.y)
    np.testing.assert_array_equal(back.episodes, data.episodes)
    np.testing.assert_array_equal(back.sidecar.t, data.sidecar.t)
    np.testing.assert_array_equal(back.sidecar.extra["action"], data.sidecar.extra["action"])
    assert read_dataset(path, sidecar=False).sidecar is None


def test_without_sidecar(tmp_path):
    path = tmp_path / "plain.csv"
    write_dataset(path, small_dataset(with_sidecar=False))
    assert not sidecar_path(path).exists()
    assert read_dataset(path).sidecar is None
    with pytest.raises(FileNotFoundError, match="sidecar"):
        read_dataset(path, sidecar=True)


@pytest.mark.parametrize("content, line, column, message", [
    ("0,1,1,1,0,0\n0,1,1,1,0\n", 2, None, "expected 6 comma-separated values"),
    ("0,1,1,1,0,0\n0,1,abc,1,0,1\n", 2, 3, "not a number"),
    ("0,1,1,1,0,0\n0,1,1,nan,0,1\n", 2, 4, "not a finite number"),
    ("0,1,1,1,0,2\n", 1, 6, "label must be 0 or 1"),
    ("", None, None, "empty file"),
])
def test_malformed_files_name_file_line_and_column(tmp_path, content, line, column, message):
    path = tmp_path / "bad.csv"
    path.write_text(content)
    with pytest.raises(DatasetError, match=message) as info:
        read_dataset(path)
    text = str(info.value)
    assert str(path) in text
    assert info.value.line == line and info.value.column == column
    if line:
        assert f"line {line}" in text
    if column:
        assert f"column {column} ({(DATASET_COLUMNS + ('label',))[column - 1]})" in text


def test_malformed_sidecar(tmp_path):
    path = tmp_path / "d.csv"
    write_dataset(path, small_dataset(with_sidecar=False))
    side = sidecar_path(path)
    side.write_text("episode,t\nep0,0.0\n")
    with pytest.raises(DatasetError, match="header lacks column"):
        read_dataset(path)
    side.write_text("episode,t,ground_truth\n" + "ep0,0.0,1\n" * 11 + "ep0,x,1\n")
    with pytest.raises(DatasetError, match=r"line 13, column 2 \(t\): not a number"):
        read_dataset(path)
    side.write_text("episode,t,ground_truth\nep0,0.0,1\n")
    with pytest.raises(DatasetError, match="has 1 frames but its dataset has 12"):
        read_dataset(path)


def test_missing_file():
    with pytest.raises(FileNotFoundError, match="no_such.csv"):
        read_rows("no_such.csv")


def test_feature_set_selects_dataset_columns():
    X = np.arange(10.0).reshape(2, 5)  # columns TS, HP, GA, GS, HS
    fs = FeatureSet.parse("hs+ts+GA")
    assert fs.name == "TS+HS+GA" and fs.columns == ("TS", "GA", "HS")
    np.testing.assert_array_equal(fs.select(X), X[:, [0, 2, 4]])
    assert not FeatureSet.parse("HP").gating and fs.gating
    with pytest.raises(ValueError, match="unknown feature"):
        FeatureSet.parse("TS+XY")
