"""`phri-demo eval`: train on one dataset, evaluate on another (or cross-validate on one).

    phri-demo eval --train A.csv|default [--test B.csv] [--model knn11] [--features SET]
                   [--grouped] [--json FILE]

Without ``--test``: 5-fold cross-validation on the training data with the paper's protocol
(rows shuffled with seed 0), or episode-grouped folds with ``--grouped`` (needs the sidecar).
Prints the confusion counts and the metrics of `phri-demo table`.
"""
from __future__ import annotations

import json
from pathlib import Path
from pipeline.errors import InputError


def add_arguments(parser) -> None:
    parser.add_argument("--train", required=True, help="training CSV in the paper's layout, or 'default'")
    parser.add_argument("--test", type=Path, default=None,
                        help="test CSV (default: 5-fold cross-validation on the training data)")
    parser.add_argument("--model", default="knn11", choices=("svm", "nn", "knn11", "knn51"))
    parser.add_argument("--features", default="all", help="feature set, e.g. TS+HP+GA+GS (default: all five)")
    parser.add_argument("--grouped", action="store_true",
                        help="cross-validation folds grouped by episode (from the training data's sidecar)")
    parser.add_argument("--json", type=Path, default=None, help="also write the result as JSON")


def run(args) -> int:
    from demo.classifier import resolve_training_csv
    from pipeline.datasets import read_dataset
    from pipeline.evaluation import confusion, cross_validated_predictions, paper_shuffle_order
    from pipeline.feature_sets import FeatureSet
    from pipeline.models import make_pipeline

    features = FeatureSet.parse(args.features)
    train_path = resolve_training_csv(args.train)
    train = read_dataset(train_path, sidecar=None if args.grouped else False)  # episodes: grouped folds only
    if args.test is not None:
        if args.grouped:
            raise InputError("--grouped applies to cross-validation; leave out --test to use it")
        test = read_dataset(args.test, sidecar=False)
        pred = make_pipeline(args.model, features).fit(train.X, train.y).predict(test.X)
        counts, y_true, protocol = confusion(test.y, pred), test.y, f"trained on {train_path.name}, tested on {args.test.name}"
    else:
        if args.grouped and train.episodes is None:
            raise InputError(f"--grouped needs episode ids: {train_path} has no sidecar file")
        data = train.take(paper_shuffle_order(len(train)))
        groups = data.episodes if args.grouped else None
        pred = cross_validated_predictions(make_pipeline(args.model, features), data.X, data.y, groups)
        counts, y_true = confusion(data.y, pred), data.y
        protocol = f"5-fold cross-validation on {train_path.name} ({'episode-grouped' if args.grouped else 'frame-shuffled'} folds)"

    result = {"model": args.model, "features": features.name, "train": train_path.name,
              "test": args.test.name if args.test else None,
              "folds": None if args.test else ("grouped" if args.grouped else "shuffled"),
              "frames": int(len(y_true)), **counts.metrics()}
    pct = lambda v: "--" if v is None else f"{100 * v:.2f}%"  # noqa: E731
    print(f"{args.model}, features {features.name}: {protocol}")
    print(f"TP {counts.tp}  TN {counts.tn}  FP {counts.fp}  FN {counts.fn}  (positive = intentional)")
    print(f"precision {pct(counts.precision)}  recall {pct(counts.recall)}  specificity {pct(counts.specificity)}")
    print(f"F1 {pct(counts.f1)}  F1 as the paper computes it (precision, specificity) {pct(counts.f1_paper)}")
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=2) + "\n")
        print(f"wrote {args.json}")
    return 0
