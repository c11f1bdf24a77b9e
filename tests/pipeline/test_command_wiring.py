"""The options change the numbers: --test is what eval predicts, --grouped changes the folds of
eval and table, --features changes what the classifier sees (each mutation of that wiring once
passed the suite)."""
from __future__ import annotations

import json

import numpy as np

from demo import cli
from pipeline.datasets import Dataset, Sidecar, write_dataset


def episode_data(path, seed: int, flip: bool = False, episodes: int = 12, frames: int = 20):
    """Each episode a tight cluster of near-identical frames with one label drawn per episode:
    neighbours leak across shuffled folds, not across episode-grouped ones. Only alpha' (GA)
    carries the label; the other columns are noise."""
    rng = np.random.default_rng(seed)
    labels = rng.permutation(np.arange(episodes) % 2)
    X, y = [], []
    for label, centre in zip(labels, rng.random((episodes, 5))):
        X.append(centre + rng.normal(0, 0.002, (frames, 5)))
        y.append(np.full(frames, label))
    X, y = np.clip(np.vstack(X), 0, 1), np.concatenate(y)
    X[:, 0] = 1.0
    X[:, 2] = np.where(y == 1, 0.1, 0.8) + rng.normal(0, 0.05, y.size)  # GA (alpha', file column 3): the telling one
    y_file = 1 - y if flip else y
    side = Sidecar(np.repeat([f"ep{i}" for i in range(episodes)], frames), np.tile(np.arange(frames) * 0.25, episodes),
                   y_file)
    write_dataset(path, Dataset(np.clip(X, 0, 1), y_file, side))
    return path


def evaluate(tmp_path, *argv) -> dict:
    out = tmp_path / "e.json"
    assert cli.main(["eval", *argv, "--json", str(out)]) == 0
    return json.loads(out.read_text())


def accuracy(result: dict) -> float:
    return (result["tp"] + result["tn"]) / result["frames"]


def test_eval_predicts_on_the_test_file(tmp_path):
    a = episode_data(tmp_path / "a.csv", 0)
    flipped = episode_data(tmp_path / "b.csv", 0, flip=True)  # the same frames, every label wrong
    same = evaluate(tmp_path, "--train", str(a), "--test", str(a))
    other = evaluate(tmp_path, "--train", str(a), "--test", str(flipped))
    assert accuracy(same) > 0.95 and accuracy(other) < 0.05 and other["test"] == "b.csv"


def test_grouped_folds_stop_the_leak_between_neighbouring_frames(tmp_path):
    a = episode_data(tmp_path / "a.csv", 1)
    shuffled = evaluate(tmp_path, "--train", str(a), "--features", "TS+HP+HS")  # noise columns only (TS is 1)
    grouped = evaluate(tmp_path, "--train", str(a), "--features", "TS+HP+HS", "--grouped")
    assert shuffled["folds"] == "shuffled" and grouped["folds"] == "grouped"
    assert accuracy(shuffled) > 0.9 and accuracy(grouped) < 0.75


def test_features_choose_the_columns_the_classifier_sees(tmp_path):
    a = episode_data(tmp_path / "a.csv", 2)
    gaze = evaluate(tmp_path, "--train", str(a), "--features", "GA", "--grouped")
    touch = evaluate(tmp_path, "--train", str(a), "--features", "TS", "--grouped")
    assert gaze["features"] == "GA" and accuracy(gaze) > 0.95
    assert touch["features"] == "TS" and accuracy(touch) < 0.75  # gamma' is 1 everywhere: no information


def test_table_grouped_changes_the_folds(tmp_path):
    for i in range(1, 8):
        episode_data(tmp_path / f"{i}-synthetic.csv", i)
    for grouped in (False, True):
        out = tmp_path / f"t{grouped}.json"
        assert cli.main(["table", "--data", str(tmp_path), "--json", str(out), *(["--grouped"] if grouped else [])]) == 0
        rows = json.loads(out.read_text())["rows"]
        assert {r["folds"] for r in rows} == {"grouped" if grouped else "shuffled"}


def test_the_robots_recognizer_feeds_its_classifier_the_model_feature_set():
    from pipeline.observation import Observation
    from pipeline.runtime import IntentionRecognizer

    seen = []

    class Recorder:
        def predict_one(self, x):
            seen.append(np.array(x))
            return 0

    obs = Observation(0.0, np.array([1.0, 0.0]), np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 1.0]]),
                      hand_left=np.array([0.1, 0.0, 1.0]), hand_right=np.array([0.9, 0.0, 1.0]),
                      head_px=np.array([100.0, 100.0]), gaze_px=np.array([140.0, 100.0]),
                      poi_px={"tool_tip": np.array([200.0, 100.0]), "screen": np.array([100.0, 10.0]),
                              "workpiece": np.array([100.0, 200.0]), "left_hand": np.array([90.0, 150.0]),
                              "right_hand": np.array([150.0, 150.0])})
    for features, columns in (("GA", [3]), ("TS+HP", [0, 1]), ("all", [0, 1, 3, 4, 2])):
        recognizer = IntentionRecognizer(Recorder(), features, None)
        estimate = recognizer.update(obs)
        assert np.array_equal(seen[-1], estimate.features.reduced[columns]), features
