"""Evaluation as in the paper (Sec. III-A): the shuffle, 5-fold predictions, metrics, McNemar.

Metrics are named for what they are. The paper's "recall" column is the specificity
TN / (TN + FP), and its "F1" is the harmonic mean of precision and that specificity; both are
reported here as ``specificity`` and ``f1_paper``, beside the true ``recall`` TP / (TP + FN)
and the true ``f1``. Undefined ratios (0 / 0) are None.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from itertools import combinations
from typing import Mapping

import numpy as np
from sklearn.model_selection import GroupKFold, cross_val_predict
from .errors import InputError

PAPER_SHUFFLE_SEED = 0
PAPER_FOLDS = 5
MCNEMAR_ALPHA = 0.01


def _ratio(num: int, den: int) -> float | None:
    return num / den if den else None


def _harmonic(a: float | None, b: float | None) -> float | None:
    if a is None or b is None or a + b == 0:
        return None
    return 2 * a * b / (a + b)


@dataclass(frozen=True)
class Confusion:
    """Confusion counts, positive = intentional."""

    tp: int
    tn: int
    fp: int
    fn: int

    @property
    def n(self) -> int:
        return self.tp + self.tn + self.fp + self.fn

    @property
    def precision(self) -> float | None:
        return _ratio(self.tp, self.tp + self.fp)

    @property
    def recall(self) -> float | None:
        return _ratio(self.tp, self.tp + self.fn)

    @property
    def specificity(self) -> float | None:
        return _ratio(self.tn, self.tn + self.fp)

    @property
    def accuracy(self) -> float | None:
        return _ratio(self.tp + self.tn, self.n)

    @property
    def f1(self) -> float | None:
        return _harmonic(self.precision, self.recall)

    @property
    def f1_paper(self) -> float | None:
        """What the paper prints as F1: the harmonic mean of precision and specificity."""
        return _harmonic(self.precision, self.specificity)

    def metrics(self) -> dict:
        return {**asdict(self), "precision": self.precision, "recall": self.recall,
                "specificity": self.specificity, "f1": self.f1, "f1_paper": self.f1_paper}

    def frames_apart(self, other: Confusion) -> int:
        """The fewest frames whose prediction must differ to turn one into the other."""
        return (abs(self.tp - other.tp) + abs(self.tn - other.tn)
                + abs(self.fp - other.fp) + abs(self.fn - other.fn)) // 2


def confusion(y_true, y_pred) -> Confusion:
    y_true = np.asarray(y_true).astype(int).reshape(-1)
    y_pred = np.asarray(y_pred).astype(int).reshape(-1)
    if y_true.shape != y_pred.shape:
        raise InputError(f"confusion: {y_true.size} labels but {y_pred.size} predictions")
    return Confusion(
        tp=int(np.sum((y_true == 1) & (y_pred == 1))), tn=int(np.sum((y_true == 0) & (y_pred == 0))),
        fp=int(np.sum((y_true == 0) & (y_pred == 1))), fn=int(np.sum((y_true == 1) & (y_pred == 0))),
    )


def paper_shuffle_order(n: int, seed: int = PAPER_SHUFFLE_SEED) -> np.ndarray:
    """The row order of the paper's protocol, ``numpy.random.seed(0); numpy.random.shuffle(rows)``.

    The protocol is defined by numpy's legacy global generator; a local ``RandomState`` with
    the same seed gives the same permutation without touching global state.
    """
    order = list(range(n))
    np.random.RandomState(seed).shuffle(order)
    return np.array(order, dtype=int)


def cross_validated_predictions(estimator, X, y, groups=None, folds: int = PAPER_FOLDS) -> np.ndarray:
    """Out-of-fold predictions: the paper's ``cross_val_predict(model, X, y, cv=5)`` (stratified,
    unshuffled folds over rows already shuffled), or episode-grouped folds when ``groups`` is given."""
    check_cross_validation(estimator, y, groups, folds)
    if groups is None:
        return cross_val_predict(estimator, X, y, cv=folds)
    return cross_val_predict(estimator, X, y, cv=GroupKFold(n_splits=folds), groups=groups)


def check_cross_validation(estimator, y, groups=None, folds: int = PAPER_FOLDS) -> None:
    """Enough data for ``folds``-fold cross-validation, said in one line (not scikit-learn's
    traceback): each label in every fold, and for a kNN at least k rows in each training fold."""
    y = np.asarray(y).astype(int)
    if groups is not None:
        n_groups = len(np.unique(groups))
        if n_groups < folds:
            raise InputError(f"grouped folds need at least {folds} episodes, the data has {n_groups}")
    else:
        counts = {int(label): int((y == label).sum()) for label in np.unique(y)}
        if len(counts) < 2 or min(counts.values()) < folds:
            raise InputError(f"{folds}-fold cross-validation needs at least {folds} frames of each label (0 and 1); "
                             f"the data has {counts}")
    final = estimator.steps[-1][1] if hasattr(estimator, "steps") else estimator
    k = getattr(final, "n_neighbors", None)
    if groups is None:
        smallest_training_fold = len(y) - math.ceil(len(y) / folds)
    else:
        smallest_training_fold = min(len(train) for train, _ in GroupKFold(n_splits=folds).split(y, y, groups))
    if k is not None and smallest_training_fold < k:
        raise InputError(f"{folds}-fold cross-validation of a {k}-neighbour kNN needs {k} rows in each training "
                         f"fold, so at least {math.ceil(k * folds / (folds - 1))} rows; the data has {len(y)}")


# ---------------------------------------------------------------------------------------------
# McNemar's test, exact (binomial) form.

@dataclass(frozen=True)
class McNemarResult:
    """``n01``: frames ``a`` gets wrong and ``b`` right; ``n10``: ``a`` right and ``b`` wrong."""

    a: str
    b: str
    n01: int
    n10: int
    p: float
    significant: bool

    def to_dict(self) -> dict:
        return asdict(self)


def mcnemar_exact_p(n01: int, n10: int) -> float:
    """Two-sided exact McNemar p-value: 2 P(X <= min(n01, n10)), X ~ Binomial(n01 + n10, 1/2)."""
    n = n01 + n10
    if n == 0:
        return 1.0
    tail = sum(math.comb(n, i) for i in range(min(n01, n10) + 1))
    # Exact integers, one correctly rounded division at the end (Python's int / int).
    return min(1.0, 2 * tail / 2**n)


def mcnemar(a: str, b: str, correct_a, correct_b, alpha: float = MCNEMAR_ALPHA) -> McNemarResult:
    """McNemar's test between two classifiers from their per-frame correctness (aligned frames)."""
    ca = np.asarray(correct_a, dtype=bool)
    cb = np.asarray(correct_b, dtype=bool)
    if ca.shape != cb.shape:
        raise InputError(f"mcnemar: {a} has {ca.size} frames, {b} has {cb.size}")
    n01 = int(np.sum(~ca & cb))
    n10 = int(np.sum(ca & ~cb))
    p = mcnemar_exact_p(n01, n10)
    return McNemarResult(a, b, n01, n10, p, p < alpha)


def pairwise_mcnemar(correct: Mapping[str, np.ndarray], alpha: float = MCNEMAR_ALPHA) -> list[McNemarResult]:
    """McNemar's test for every pair, in the mapping's order."""
    return [mcnemar(a, b, correct[a], correct[b], alpha) for a, b in combinations(correct, 2)]
