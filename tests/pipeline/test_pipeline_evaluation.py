"""Metrics named honestly, the paper's shuffle, grouped folds, McNemar's exact test."""
from __future__ import annotations

import numpy as np
import pytest
from sklearn.neighbors import KNeighborsClassifier

from pipeline.evaluation import (
    Confusion, confusion, cross_validated_predictions, mcnemar, mcnemar_exact_p, paper_shuffle_order,
)
from pipeline.models import MODEL_NAMES, make_classifier, make_pipeline


def test_metrics_of_the_papers_knn11_row():
    # kNN-11, TS+HP+GA+GS (docs/method.md): the printed "Recl" is specificity, "F1" its harmonic mean.
    c = Confusion(tp=594, tn=2162, fp=146, fn=100)
    assert c.precision == pytest.approx(594 / 740)
    assert c.specificity == pytest.approx(2162 / 2308)
    assert 100 * c.f1_paper == pytest.approx(86.46, abs=0.005)
    assert 100 * c.recall == pytest.approx(85.59, abs=0.005)
    assert c.f1 == pytest.approx(2 * 594 / (2 * 594 + 146 + 100))  # 82.85 %


def test_undefined_metrics_are_none():
    c = Confusion(tp=0, tn=2156, fp=0, fn=846)  # the paper's HP-only SVM: never positive
    assert c.precision is None and c.f1 is None and c.f1_paper is None
    assert c.recall == 0.0 and c.specificity == 1.0


def test_confusion_counts():
    c = confusion([1, 1, 0, 0, 1], [1, 0, 0, 1, 1])
    assert (c.tp, c.tn, c.fp, c.fn) == (2, 1, 1, 1)
    assert c.frames_apart(Confusion(3, 1, 1, 0)) == 1


def test_paper_shuffle_is_numpy_legacy_seed_0_on_the_rows():
    rows = [[str(i), str(i % 2)] for i in range(50)]
    state = np.random.get_state()
    try:
        np.random.seed(0)
        shuffled = list(rows)
        np.random.shuffle(shuffled)
    finally:
        np.random.set_state(state)
    order = paper_shuffle_order(len(rows))
    assert [rows[i] for i in order] == shuffled


def test_mcnemar_exact_binomial():
    assert mcnemar_exact_p(0, 10) == pytest.approx(2 / 2**10)
    assert mcnemar_exact_p(3, 12) == pytest.approx(2 * (1 + 15 + 105 + 455) / 2**15)
    assert mcnemar_exact_p(5, 5) == 1.0 and mcnemar_exact_p(0, 0) == 1.0
    a = np.array([True] * 20 + [False] * 2)
    b = np.array([False] * 20 + [True] * 2)
    result = mcnemar("a", "b", a, b)
    assert (result.n01, result.n10) == (2, 20) and result.significant
    assert not mcnemar("a", "a", a, a).significant


def test_grouped_folds_stop_episode_leakage():
    # Each episode is one repeated feature value with one label: frame-shuffled folds always
    # find the same episode's frames in training (perfect), grouped folds never do.
    rng = np.random.default_rng(0)
    episodes = np.repeat(np.arange(20), 10)
    X = np.repeat(rng.random((20, 1)), 10, axis=0)
    y = np.repeat(rng.integers(0, 2, 20), 10)
    order = paper_shuffle_order(len(y))
    X, y, episodes = X[order], y[order], episodes[order]
    knn1 = KNeighborsClassifier(n_neighbors=1)
    assert np.all(cross_validated_predictions(knn1, X, y) == y)
    grouped = cross_validated_predictions(knn1, X, y, groups=episodes)
    assert np.any(grouped != y)
    with pytest.raises(ValueError, match="at least 5 episodes"):
        cross_validated_predictions(knn1, X, y, groups=episodes % 3)


def test_paper_models_and_pipelines():
    assert set(MODEL_NAMES) == {"svm", "nn", "knn11", "knn51"}
    assert make_classifier("svm").get_params()["gamma"] == "auto"
    nn = make_classifier("nn").get_params()
    assert (nn["solver"], nn["hidden_layer_sizes"], nn["max_iter"]) == ("lbfgs", (10,), 1000)
    knn = make_classifier("knn51").get_params()
    assert (knn["n_neighbors"], knn["weights"]) == (51, "distance")
    rng = np.random.default_rng(0)
    X = rng.random((60, 5))
    y = (X[:, 1] > 0.5).astype(int)  # HP decides
    pipe = make_pipeline("knn11", "HP").fit(X, y)
    assert pipe[-1].n_features_in_ == 1
    assert np.mean(pipe.predict(X) == y) > 0.9
    with pytest.raises(ValueError, match="unknown model"):
        make_classifier("rf")
