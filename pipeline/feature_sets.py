"""The five reduced features, their two column orders, and feature sets as column selections.

Two orders exist and both are fixed by the paper:

- ``REDUCED_FEATURES`` is the paper's reduced vector ``[gamma', d', d_dot', alpha', alpha_dot']``
  (TS, HP, HS, GA, GS), what :class:`~pipeline.features.FeatureExtractor` returns.
- ``DATASET_COLUMNS`` is the column order of the paper's released CSV files
  ``[TS, HP, GA, GS, HS]``. Classifiers always see their inputs in this order, so that a model
  trained on our files and one trained on the paper's behave alike (for the MLP and the kNN
  tree the column order is not cosmetic).

A :class:`FeatureSet` names a subset (the paper's seven ablations, or any other); it selects
dataset columns and says whether touch gating applies (without TS there is no gating); the
scikit-learn transformer that applies one is ``pipeline.models.ColumnSelector`` (this module
stays free of scikit-learn, whose import takes 1-1.5 s that data generation does not need).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from .errors import InputError

FEATURE_DESCRIPTIONS = {
    "TS": "touch gamma' (any sensor active)",
    "HP": "hand distance d'",
    "HS": "hand speed d_dot'",
    "GA": "gaze angle alpha'",
    "GS": "gaze speed alpha_dot'",
}
REDUCED_FEATURES = ("TS", "HP", "HS", "GA", "GS")
DATASET_COLUMNS = ("TS", "HP", "GA", "GS", "HS")
# Positions of DATASET_COLUMNS inside the reduced vector: reduced[REDUCED_TO_DATASET] is a CSV row.
REDUCED_TO_DATASET = np.array([REDUCED_FEATURES.index(name) for name in DATASET_COLUMNS])


@dataclass(frozen=True)
class FeatureSet:
    """A subset of the five features, e.g. ``FeatureSet.parse("TS+HP+GA+GS")``."""

    features: frozenset[str]

    def __post_init__(self) -> None:
        unknown = sorted(set(self.features) - set(REDUCED_FEATURES))
        if unknown or not self.features:
            raise InputError(
                f"feature set must be a non-empty combination of {'+'.join(REDUCED_FEATURES)}, "
                f"got {sorted(self.features)}"
            )
        object.__setattr__(self, "features", frozenset(self.features))

    @classmethod
    def parse(cls, text: str | FeatureSet) -> FeatureSet:
        """Parse ``"TS+HP+GA"`` (any order, any case; ``all`` = the five); a FeatureSet is returned as it is."""
        if isinstance(text, FeatureSet):
            return text
        if not isinstance(text, str) or not text.strip():
            raise InputError(f"feature set must be text like 'TS+HP+GA', got {text!r}")
        if text.strip().lower() == "all":
            return cls(frozenset(REDUCED_FEATURES))
        parts = [part.strip().upper() for part in text.split("+")]
        if "" in parts or len(set(parts)) != len(parts):
            raise InputError(f"feature set {text!r}: empty or repeated feature names")
        unknown = [part for part in parts if part not in REDUCED_FEATURES]
        if unknown:
            raise InputError(
                f"feature set {text!r}: unknown feature(s) {unknown}; known: "
                + ", ".join(f"{k} = {v}" for k, v in FEATURE_DESCRIPTIONS.items())
            )
        return cls(frozenset(parts))

    @property
    def name(self) -> str:
        """Canonical name in the paper's order, e.g. ``TS+HP+HS+GA+GS``."""
        return "+".join(f for f in REDUCED_FEATURES if f in self.features)

    @property
    def columns(self) -> tuple[str, ...]:
        """The selected features in classifier-input (dataset column) order."""
        return tuple(c for c in DATASET_COLUMNS if c in self.features)

    @property
    def dataset_indices(self) -> np.ndarray:
        """Column indices into a dataset X (n x 5, ``DATASET_COLUMNS`` order)."""
        return np.array([DATASET_COLUMNS.index(c) for c in self.columns])

    @property
    def reduced_indices(self) -> np.ndarray:
        """Indices into the reduced vector ``[gamma', d', d_dot', alpha', alpha_dot']``."""
        return np.array([REDUCED_FEATURES.index(c) for c in self.columns])

    @property
    def gating(self) -> bool:
        """Touch gating applies only when the touch sensors are among the features."""
        return "TS" in self.features

    def select(self, X: np.ndarray) -> np.ndarray:
        X = np.asarray(X, dtype=float)
        if X.ndim != 2 or X.shape[1] != len(DATASET_COLUMNS):
            raise InputError(
                f"expected X with {len(DATASET_COLUMNS)} columns {DATASET_COLUMNS}, got shape {X.shape}"
            )
        return X[:, self.dataset_indices]

    def __str__(self) -> str:
        return self.name


# The paper's seven feature sets (Table I, top to bottom = its files 1 to 7).
PAPER_FEATURE_SETS = tuple(
    FeatureSet.parse(name)
    for name in ("TS+HP+HS+GA+GS", "TS+HP+HS+GA", "TS+HP+GA+GS", "TS+HP+GA", "TS+HP", "TS", "HP")
)
