"""FastKNN predicts exactly what scikit-learn's distance-weighted kNN predicts."""
from __future__ import annotations

import numpy as np
import pytest
from sklearn.model_selection import StratifiedKFold
from sklearn.neighbors import KNeighborsClassifier

from pipeline.datasets import read_rows, rows_to_arrays
from pipeline.evaluation import paper_shuffle_order
from pipeline.knn import FastKNN
from pipeline.paper_results import PAPER_FILE_NAMES


def sklearn_knn(k):
    return KNeighborsClassifier(n_neighbors=k, weights="distance")


@pytest.mark.parametrize("k", [1, 4, 11])
def test_ties_and_zero_distances_on_a_coarse_grid(k):
    # Few distinct vectors, many duplicates with mixed labels: zero-distance neighbours and
    # ties at the k-th distance everywhere.
    rng = np.random.default_rng(k)
    X = rng.integers(0, 3, size=(300, 3)).astype(float)
    y = rng.integers(0, 2, size=300)
    queries = np.vstack([rng.integers(0, 3, size=(100, 3)).astype(float),
                         rng.integers(0, 6, size=(100, 3)) / 2.0])
    fast = FastKNN(k).fit(X, y)
    np.testing.assert_array_equal(fast.predict(queries), sklearn_knn(k).fit(X, y).predict(queries))
    if k > 1:
        assert fast.tree_queries_ > 0  # the label-mixed ties were really exercised


def test_continuous_data_and_other_labels():
    rng = np.random.default_rng(0)
    X = rng.normal(size=(500, 5))
    y = np.where(X[:, 0] + 0.3 * rng.normal(size=500) > 0, 7, 3)
    queries = rng.normal(size=(300, 5))
    fast = FastKNN(11).fit(X, y)
    np.testing.assert_array_equal(fast.predict(queries), sklearn_knn(11).fit(X, y).predict(queries))
    assert fast.predict_one(queries[0]) in (3, 7)
    assert fast.tree_queries_ == 0


def test_bad_input():
    fast = FastKNN(3).fit(np.eye(4), [0, 1, 0, 1])
    with pytest.raises(ValueError, match="NaN"):
        fast.predict_one([np.nan, 0, 0, 0])
    with pytest.raises(ValueError, match="expected 4 features"):
        fast.predict_one([0, 0])
    with pytest.raises(ValueError, match="n_neighbors"):
        FastKNN(11).fit(np.eye(4), [0, 1, 0, 1])


@pytest.mark.parametrize("k", [11, 51])
def test_same_predictions_as_sklearn_on_the_real_data(wong2023_dir, k):
    """All seven files, the paper's shuffle and folds (file 6 is all ties)."""
    for name in PAPER_FILE_NAMES.values():
        X, y = rows_to_arrays(read_rows(wong2023_dir / "datasets" / name))
        order = paper_shuffle_order(len(y))
        X, y = X[order], y[order]
        for train, test in StratifiedKFold(5).split(X, y):
            expected = sklearn_knn(k).fit(X[train], y[train]).predict(X[test])
            got = FastKNN(k).fit(X[train], y[train]).predict(X[test])
            assert np.array_equal(got, expected), f"{name}, k={k}: {np.sum(got != expected)} frames differ"
