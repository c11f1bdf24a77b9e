"""A fast single-frame kNN with scikit-learn's exact answers, for the robot's runtime.

``KNeighborsClassifier(k, weights="distance")`` spends most of a single-sample ``predict`` in
input validation and tree bookkeeping; one frame against a few thousand training rows is
cheaper as one numpy pass. To give *exactly* scikit-learn's prediction, this class follows its
arithmetic step by step:

- squared distances accumulated feature by feature, as its KD-tree does, then ``sqrt``;
- weights ``1 / distance``, or, when some neighbour is at distance 0, 1 for those and 0 for the
  others;
- the class with the largest summed weight; an exact tie goes to the smaller class label.

Which k rows scikit-learn picks is ambiguous only when several training rows tie at the k-th
distance: its KD-tree keeps the ones it meets first. When those tied rows carry different
labels (so the choice matters), this class asks an identical ``sklearn.neighbors.KDTree``,
built like the classifier builds its own, which returns the same rows. Everything else is
decided without it.
"""
from __future__ import annotations

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.neighbors import KDTree


class FastKNN(ClassifierMixin, BaseEstimator):
    """Distance-weighted Euclidean kNN; predicts what ``KNeighborsClassifier(n_neighbors,
    weights="distance", leaf_size=leaf_size)`` predicts. ``predict_one(x)`` is the per-frame call."""

    def __init__(self, n_neighbors: int = 11, leaf_size: int = 30):
        self.n_neighbors = n_neighbors
        self.leaf_size = leaf_size

    def fit(self, X, y):
        X = np.ascontiguousarray(X, dtype=np.float64)
        y = np.asarray(y).reshape(-1)
        if X.ndim != 2 or X.shape[0] != y.size or X.shape[0] == 0:
            raise ValueError(f"FastKNN.fit: X (n x d) and y (n,) must match, got {X.shape} and {y.shape}")
        if not np.isfinite(X).all():
            raise ValueError("FastKNN.fit: X contains NaN or inf")
        k = int(self.n_neighbors)
        if not 1 <= k <= X.shape[0]:
            raise ValueError(f"FastKNN: n_neighbors = {k} must be in [1, n_samples = {X.shape[0]}]")
        self.classes_, self._y_index = np.unique(y, return_inverse=True)
        self._columns = [np.ascontiguousarray(X[:, j]) for j in range(X.shape[1])]
        self._k = k
        self._tree = KDTree(X, leaf_size=self.leaf_size, metric="euclidean")
        self.n_features_in_ = X.shape[1]
        self.tree_queries_ = 0  # how often a tie needed the tree (for curiosity and tests)
        return self

    def predict_one(self, x) -> object:
        """The class of one sample (length d); NaN in x raises, as scikit-learn does."""
        x = np.asarray(x, dtype=np.float64).reshape(-1)
        if x.size != self.n_features_in_:
            raise ValueError(f"FastKNN: expected {self.n_features_in_} features, got {x.size}")
        if not np.isfinite(x).all():
            raise ValueError(f"FastKNN: input contains NaN or inf: {x}")
        return self.classes_[self._predict_index(x)]

    def predict(self, X) -> np.ndarray:
        X = np.asarray(X, dtype=np.float64)
        if X.ndim != 2:
            raise ValueError(f"FastKNN.predict: expected a 2-D array, got shape {X.shape}")
        return np.array([self.predict_one(row) for row in X], dtype=self.classes_.dtype)

    # ------------------------------------------------------------------------------------------
    def _squared_distances(self, x: np.ndarray) -> np.ndarray:
        cols = self._columns
        r = cols[0] - x[0]
        r *= r
        for j in range(1, len(cols)):
            diff = cols[j] - x[j]
            diff *= diff
            r += diff
        return r

    def _predict_index(self, x: np.ndarray) -> int:
        k = self._k
        r = self._squared_distances(x)
        if k < r.size:
            part = np.argpartition(r, k)
            nearest = part[:k]
            kth = r[nearest].max()
            if r[part[k]] == kth and self._tie_matters(r, kth):
                return self._predict_with_tree(x)
        else:
            nearest = np.arange(r.size)
        nearest = nearest[np.argsort(r[nearest], kind="stable")]
        return self._vote(np.sqrt(r[nearest]), self._y_index[nearest])

    def _tie_matters(self, r: np.ndarray, kth: float) -> bool:
        """Rows tie at the k-th distance; does picking among them change the labels?"""
        tied_labels = self._y_index[r == kth]
        return bool(np.any(tied_labels != tied_labels[0]))

    def _predict_with_tree(self, x: np.ndarray) -> int:
        self.tree_queries_ += 1
        dist, ind = self._tree.query(x[None, :], k=self._k)
        return self._vote(dist[0], self._y_index[ind[0]])

    def _vote(self, dist: np.ndarray, labels: np.ndarray) -> int:
        zero = dist == 0.0
        weights = zero.astype(np.float64) if zero.any() else 1.0 / dist
        # Classes in increasing order, strictly larger sum wins: an exact tie goes to the smaller.
        best, best_weight = 0, 0.0
        for label in range(self.classes_.size):
            weight = np.where(labels == label, weights, 0.0).sum()
            if weight > best_weight:
                best, best_weight = label, weight
        return best
