"""The paper's published results (Wong et al., Tables I and II), as data.

Percentages as printed. The printed "Recl" is the specificity TN / (TN + FP) and the printed
"F1" the harmonic mean of precision and that specificity (see :mod:`pipeline.evaluation`).
"""
from __future__ import annotations

from typing import NamedTuple

from .feature_sets import PAPER_FEATURE_SETS

# The released files, by their number: file i holds feature set PAPER_FEATURE_SETS[i - 1].
PAPER_FILE_NAMES = {
    1: "1-Dataset_ts_hp_hs_ga_gs.csv",
    2: "2-Dataset_ts_hp_hs_ga.csv",
    3: "3-Dataset_ts_hp_ga_gs.csv",
    4: "4-Dataset_ts_hp_ga.csv",
    5: "5-Dataset_ts_hp.csv",
    6: "6-Dataset_ts.csv",
    7: "7-Dataset_hp.csv",
}
PAPER_FILE_FEATURES = {i: PAPER_FEATURE_SETS[i - 1].name for i in PAPER_FILE_NAMES}


class PaperRow(NamedTuple):
    model: str
    file: int
    tp: int
    tn: int
    fp: int
    fn: int
    f1_printed: float | None
    precision_printed: float | None
    recall_printed: float | None  # = specificity


PAPER_TABLE1 = (
    PaperRow("svm", 1, 602, 2082, 226, 92, 80.52, 72.71, 90.21),
    PaperRow("svm", 2, 603, 2075, 233, 91, 80.04, 72.13, 89.9),
    PaperRow("svm", 3, 605, 2077, 231, 89, 80.22, 72.37, 89.99),
    PaperRow("svm", 4, 606, 2073, 235, 88, 79.96, 72.06, 89.82),
    PaperRow("svm", 5, 685, 1798, 510, 9, 66.05, 57.32, 77.9),
    PaperRow("svm", 6, 694, 1760, 548, 0, 64.5, 55.88, 76.26),
    PaperRow("svm", 7, 0, 2156, 0, 846, None, None, 100.0),
    PaperRow("nn", 1, 606, 2108, 200, 88, 82.48, 75.19, 91.33),
    PaperRow("nn", 2, 612, 2097, 211, 82, 81.79, 74.36, 90.86),
    PaperRow("nn", 3, 611, 2107, 201, 83, 82.5, 75.25, 91.29),
    PaperRow("nn", 4, 616, 2103, 205, 78, 82.3, 75.03, 91.12),
    PaperRow("nn", 5, 651, 1969, 339, 43, 74.27, 65.76, 85.31),
    PaperRow("nn", 6, 694, 1760, 548, 0, 64.5, 55.88, 76.26),
    PaperRow("nn", 7, 0, 2156, 0, 846, None, None, 100.0),
    PaperRow("knn11", 1, 607, 2145, 163, 87, 85.31, 78.83, 92.94),
    PaperRow("knn11", 2, 612, 2139, 169, 82, 84.92, 78.36, 92.68),
    PaperRow("knn11", 3, 594, 2162, 146, 100, 86.46, 80.27, 93.67),
    PaperRow("knn11", 4, 595, 2139, 169, 99, 84.64, 77.88, 92.68),
    PaperRow("knn11", 5, 498, 2073, 235, 196, 77.36, 67.94, 89.82),
    PaperRow("knn11", 6, 417, 1958, 350, 277, 66.27, 54.37, 84.84),
    PaperRow("knn11", 7, 232, 1753, 403, 614, 50.42, 36.54, 81.31),
    PaperRow("knn51", 1, 627, 2111, 197, 67, 83.07, 76.09, 91.46),
    PaperRow("knn51", 2, 631, 2102, 206, 63, 82.49, 75.39, 91.07),
    PaperRow("knn51", 3, 616, 2127, 181, 78, 84.07, 77.29, 92.16),
    PaperRow("knn51", 4, 616, 2110, 198, 78, 82.81, 75.68, 91.42),
    PaperRow("knn51", 5, 519, 2075, 233, 175, 78.09, 69.02, 89.9),
    PaperRow("knn51", 6, 694, 1760, 548, 0, 64.5, 55.88, 76.26),
    PaperRow("knn51", 7, 190, 1863, 293, 656, 54.06, 39.34, 86.41),
)
PAPER_ROWS = {(row.model, row.file): row for row in PAPER_TABLE1}

# Table II: means over the four models per feature set (F1, Prec, "Recl"), printed.
PAPER_TABLE2 = {
    "TS+HP+HS+GA+GS": (82.84, 75.7, 91.49),
    "TS+HP+HS+GA": (82.31, 75.06, 91.13),
    "TS+HP+GA+GS": (83.31, 76.29, 91.78),
    "TS+HP+GA": (82.43, 75.16, 91.26),
    "TS+HP": (73.94, 65.01, 85.73),
    "TS": (64.94, 55.5, 78.4),
    "HP": (52.24, 37.94, 91.93),
}

# Sec. III-A, McNemar at alpha = 0.01.
PAPER_MCNEMAR_CLAIMS = {
    "models_file1": "all pairs differ except kNN-11 vs kNN-51",
    "feature_sets_knn11": "all pairs differ",
}


def paper_says_different(a: str, b: str) -> bool:
    """Whether the paper reports a significant McNemar difference between a and b (models on
    file 1 by model name, or feature sets with kNN-11 by feature-set name)."""
    return {a, b} != {"knn11", "knn51"}
