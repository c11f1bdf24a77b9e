"""Tables I and II and the McNemar tests of the paper, recomputed from its released CSV files.

The protocol (``table1_paper.json``): read each file's rows, ``numpy.random.seed(0);
numpy.random.shuffle(rows)``, X = all columns but the last, y = the last, then
``cross_val_predict(model, X, y, cv=5)`` for the four models. Rows that do not reproduce the
paper's confusion counts carry a one-line reason, worked out from the data where possible.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Callable

import numpy as np
from sklearn.model_selection import StratifiedKFold

from .datasets import read_dataset
from .evaluation import (
    PAPER_FOLDS, Confusion, McNemarResult, confusion, cross_validated_predictions,
    paper_shuffle_order, pairwise_mcnemar,
)
from .knn import FastKNN
from .models import KNN_NEIGHBORS, MODEL_NAMES, MODEL_TITLES, make_classifier
from .paper_results import PAPER_FILE_FEATURES, PAPER_FILE_NAMES, PAPER_ROWS, PAPER_TABLE2, PaperRow
from .errors import InputError, MissingInputError


def _fraction(percent: float | None) -> float | None:
    return None if percent is None else round(percent / 100.0, 6)


@dataclass(frozen=True)
class TableRow:
    model: str
    file_index: int
    file: str
    features: str
    folds: str  # "shuffled" (the paper's protocol) or "grouped" (by episode)
    counts: Confusion
    paper: PaperRow
    reason: str | None = None  # why the counts differ from the paper's, when they do

    @property
    def matches_paper(self) -> bool:
        p = self.paper
        return (self.counts.tp, self.counts.tn, self.counts.fp, self.counts.fn) == (p.tp, p.tn, p.fp, p.fn)

    def to_dict(self) -> dict:
        p = self.paper
        return {
            "model": self.model, "file": self.file, "features": self.features, "folds": self.folds,
            **self.counts.metrics(),
            "paper": {"tp": p.tp, "tn": p.tn, "fp": p.fp, "fn": p.fn, "f1": _fraction(p.f1_printed),
                      "precision": _fraction(p.precision_printed),
                      "specificity": _fraction(p.recall_printed)},
            "matches_paper": self.matches_paper, "reason": self.reason,
        }


@dataclass(frozen=True)
class Table2Row:
    """Means over the four models for one feature set (undefined values left out, as the paper)."""

    features: str
    f1_paper: float | None
    precision: float | None
    specificity: float | None
    recall: float | None
    f1: float | None
    paper: tuple[float, float, float]  # printed F1, Prec, "Recl" (%)

    def to_dict(self) -> dict:
        f1, prec, spec = self.paper
        return {"features": self.features, "f1_paper": self.f1_paper, "precision": self.precision,
                "specificity": self.specificity, "recall": self.recall, "f1": self.f1,
                "paper": {"f1": _fraction(f1), "precision": _fraction(prec), "specificity": _fraction(spec)}}


@dataclass
class TableReproduction:
    rows: list[TableRow]
    table2: list[Table2Row]
    mcnemar_models: list[McNemarResult]
    mcnemar_feature_sets: list[McNemarResult]
    notes: list[str] = field(default_factory=list)

    @property
    def n_matching(self) -> int:
        return sum(row.matches_paper for row in self.rows)

    def to_dict(self) -> dict:
        return {
            "rows": [row.to_dict() for row in self.rows],
            "table2": [row.to_dict() for row in self.table2],
            "mcnemar": [dict(m.to_dict(), comparison="models on file 1") for m in self.mcnemar_models]
            + [dict(m.to_dict(), comparison="feature sets with knn11") for m in self.mcnemar_feature_sets],
            "rows_matching_paper": self.n_matching,
            "notes": self.notes,
        }


def find_paper_files(data_dir: str | Path) -> dict[int, Path]:
    """The seven files in ``data_dir``: by their released names, else by their ``N-`` prefix."""
    data_dir = Path(data_dir)
    if not data_dir.is_dir():
        raise MissingInputError(f"--data: not a directory: {data_dir}")
    found = {}
    for index, name in PAPER_FILE_NAMES.items():
        path = data_dir / name
        if not path.is_file():
            candidates = sorted(c for c in data_dir.glob(f"{index}-*.csv") if not c.name.endswith(".sidecar.csv"))
            if len(candidates) != 1:
                raise MissingInputError(
                    f"{data_dir}: expected the paper's file {name} (or one '{index}-*.csv'), "
                    f"found {[c.name for c in candidates]}"
                )
            path = candidates[0]
        found[index] = path
    return found


def load_shuffled(path: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """X, y (and episode groups, if a sidecar exists) in the protocol's shuffled row order."""
    dataset = read_dataset(path)
    dataset = dataset.take(paper_shuffle_order(len(dataset)))
    return dataset.X, dataset.y, dataset.episodes


def knn_tie_frames(X: np.ndarray, y: np.ndarray, n_neighbors: int) -> int:
    """Test frames of the protocol's folds whose kNN vote depends on which of several training
    rows tied at the k-th distance is taken (rows with different labels)."""
    ties = 0
    for train, test in StratifiedKFold(PAPER_FOLDS).split(X, y):
        knn = FastKNN(n_neighbors).fit(X[train], y[train])
        knn.predict(X[test])
        ties += knn.tree_queries_
    return ties


def mismatch_reason(model: str, frames_apart: int, tie_frames: int | None) -> str:
    if model in KNN_NEIGHBORS and tie_frames is not None and tie_frames >= frames_apart:
        return (f"decided by tie-breaking among identical feature vectors: {tie_frames} test frames tie "
                f"at the k-th neighbour with mixed labels, so the counts follow the training-row order")
    if model in KNN_NEIGHBORS:
        return (f"{frames_apart} frame(s) apart with no label-mixed tie at the k-th neighbour: not "
                f"tie-breaking; cause unknown (the paper's data or library version may have differed)")
    if model == "nn":
        return (f"{frames_apart} frame(s) apart: the L-BFGS MLP's optimum moves with library numerics "
                f"(scikit-learn, BLAS versions)")
    return f"{frames_apart} frame(s) apart: unexpected, this model is deterministic"


def _mean(values) -> float | None:
    values = [v for v in values if v is not None]
    return float(np.mean(values)) if values else None


def reproduce_tables(
    data_dir: str | Path,
    grouped: bool = False,
    models: tuple[str, ...] = MODEL_NAMES,
    progress: Callable[[str], None] | None = None,
) -> TableReproduction:
    files = find_paper_files(data_dir)
    rows: list[TableRow] = []
    correct: dict[tuple[str, int], np.ndarray] = {}
    notes = []
    loaded = {index: load_shuffled(path) for index, path in files.items()}  # every file read before any fit
    for index, path in files.items():
        X, y, groups = loaded[index]
        folds = "shuffled"
        if grouped:
            if groups is None:
                notes.append(f"{path.name}: no sidecar with episodes, so frame-shuffled folds")
            else:
                folds = "grouped"
        for model in models:
            if progress:
                progress(f"{MODEL_TITLES[model]} on {path.name}")
            try:
                pred = cross_validated_predictions(make_classifier(model), X, y,
                                                   groups if folds == "grouped" else None)
            except InputError as exc:
                raise InputError(f"{path}: {exc}") from None
            counts = confusion(y, pred)
            correct[model, index] = pred == y
            paper = PAPER_ROWS[model, index]
            row = TableRow(model, index, path.name, PAPER_FILE_FEATURES[index], folds, counts, paper)
            if folds == "grouped":
                row = replace(row, reason="episode-grouped folds: not the paper's protocol")
            elif not row.matches_paper:
                apart = counts.frames_apart(Confusion(paper.tp, paper.tn, paper.fp, paper.fn))
                ties = knn_tie_frames(X, y, KNN_NEIGHBORS[model]) if model in KNN_NEIGHBORS else None
                row = replace(row, reason=mismatch_reason(model, apart, ties))
            rows.append(row)

    table2 = []
    for index, features in PAPER_FILE_FEATURES.items():
        mine = [r.counts for r in rows if r.file_index == index]
        table2.append(Table2Row(
            features,
            _mean(c.f1_paper for c in mine), _mean(c.precision for c in mine),
            _mean(c.specificity for c in mine), _mean(c.recall for c in mine), _mean(c.f1 for c in mine),
            PAPER_TABLE2[features],
        ))
    mcnemar_models = pairwise_mcnemar({m: correct[m, 1] for m in models})
    mcnemar_features = (
        pairwise_mcnemar({PAPER_FILE_FEATURES[i]: correct["knn11", i] for i in files})
        if "knn11" in models else []
    )
    notes.append("McNemar on feature sets compares each file's own labels (file 7, a separate "
                 "extraction, has labels that differ from file 1 in some frames)")
    return TableReproduction(rows, table2, mcnemar_models, mcnemar_features, notes)
