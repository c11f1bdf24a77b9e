"""The check for a distance scale set by one frame (demo/dataset/scaling_check.py)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from demo.dataset.scaling_check import lone_distance_maximum
from pipeline.datasets import read_dataset

DEFAULT = Path(__file__).resolve().parents[2] / "demo" / "data" / "default_train.csv"


def test_the_committed_data_has_no_lone_maximum():
    data = read_dataset(DEFAULT, sidecar=True)
    assert lone_distance_maximum(data.X, data.sidecar.episode, data.sidecar.t) is None


def test_one_frame_far_beyond_the_rest_is_named():
    # as seed 2's data was before the reach check: d_max 3.53 m, the other touches within 1.07 m
    data = read_dataset(DEFAULT, sidecar=True)
    X = data.X.copy()
    touch = np.flatnonzero(X[:, 0] == 1)
    X[touch, 1] *= 1.07 / 3.53
    X[touch[40], 1] = 1.0
    note = lone_distance_maximum(X, data.sidecar.episode, data.sidecar.t)
    assert note is not None
    assert str(data.sidecar.episode[touch[40]]) in note and f"{data.sidecar.t[touch[40]]:.3f} s" in note
    # too few touch frames to tell: no note
    assert lone_distance_maximum(X[touch[:50]]) is None
