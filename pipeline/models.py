"""The paper's four classifiers (Sec. II-D; settings from its released protocol).

scikit-learn defaults unless stated: ``SVC(gamma='auto')``; the NN [5, 10, 1] as
``MLPClassifier(hidden_layer_sizes=(10,), solver='lbfgs', max_iter=1000, random_state=1)``;
``KNeighborsClassifier(n_neighbors=11 or 51, weights='distance')`` (Euclidean). kNN-11 is the
robot's. All are plain scikit-learn estimators, so they go into Pipelines and cross-validation;
:func:`make_pipeline` puts a feature-set column selection in front.
"""
from __future__ import annotations

from sklearn.base import BaseEstimator, TransformerMixin
from sklearn.neighbors import KNeighborsClassifier
from sklearn.neural_network import MLPClassifier
from sklearn.pipeline import Pipeline
from sklearn.svm import SVC

from .feature_sets import DATASET_COLUMNS, FeatureSet
from .knn import FastKNN
from .errors import InputError

MODEL_NAMES = ("svm", "nn", "knn11", "knn51")
MODEL_TITLES = {"svm": "SVM", "nn": "NN [5,10,1]", "knn11": "kNN-11", "knn51": "kNN-51"}
KNN_NEIGHBORS = {"knn11": 11, "knn51": 51}


class ColumnSelector(TransformerMixin, BaseEstimator):
    """scikit-learn transformer keeping one feature set's columns of a 5-column dataset X.

    ``make_pipeline(ColumnSelector("TS+HP"), KNeighborsClassifier(11, weights="distance"))``.
    """

    def __init__(self, feature_set: str = "all"):
        self.feature_set = feature_set

    def fit(self, X, y=None):
        self.feature_set_ = FeatureSet.parse(str(self.feature_set))
        self.n_features_in_ = len(DATASET_COLUMNS)
        return self

    def transform(self, X):
        return FeatureSet.parse(str(self.feature_set)).select(X)


def check_model_name(name: str) -> str:
    if name not in MODEL_NAMES:
        raise InputError(f"unknown model {name!r}; choose one of {', '.join(MODEL_NAMES)}")
    return name


def make_classifier(name: str):
    """A fresh, unfitted scikit-learn estimator with the paper's settings."""
    check_model_name(name)
    if name == "svm":
        return SVC(gamma="auto")
    if name == "nn":
        return MLPClassifier(solver="lbfgs", hidden_layer_sizes=(10,), random_state=1, max_iter=1000)
    return KNeighborsClassifier(n_neighbors=KNN_NEIGHBORS[name], weights="distance")


def make_runtime_classifier(name: str):
    """The estimator the robot runs per frame: :class:`FastKNN` for kNN (same predictions,
    several times faster on one sample), the scikit-learn one otherwise."""
    check_model_name(name)
    if name in KNN_NEIGHBORS:
        return FastKNN(n_neighbors=KNN_NEIGHBORS[name])
    return make_classifier(name)


def make_pipeline(name: str, feature_set: str | FeatureSet = "all") -> Pipeline:
    """Column selection of a 5-column dataset X (``DATASET_COLUMNS``) + the paper's classifier."""
    return Pipeline([("features", ColumnSelector(str(feature_set))), ("classifier", make_classifier(name))])
