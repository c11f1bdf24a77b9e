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
    parser.add_argument("--train", default=None, help="training CSV in the paper's layout, or 'default' "
                        "(not with a model file)")
    parser.add_argument("--test", type=Path, default=None,
                        help="test CSV, or 'default' (the committed synthetic data); without it, 5-fold "
                             "cross-validation on the training data")
    parser.add_argument("--model", default="knn11", metavar="{svm,nn,knn11,knn51} or FILE",
                        help="the classifier to train (default knn11), or a model file written by "
                        "`phri-demo train` to evaluate on --test as it is")
    parser.add_argument("--features", default=None,
                        help="feature set, e.g. TS+HP+GA+GS (default: all five; with --model FILE, the "
                             "model's own, and a different one is refused)")
    parser.add_argument("--grouped", action="store_true",
                        help="cross-validation folds grouped by episode (from the training data's sidecar)")
    parser.add_argument("--json", type=Path, default=None, help="also write the result as JSON")


def run(args) -> int:
    from demo.classifier import resolve_training_csv
    from pipeline.datasets import read_dataset
    from pipeline.evaluation import confusion, cross_validated_predictions, paper_shuffle_order
    from pipeline.feature_sets import FeatureSet
    from pipeline.models import MODEL_NAMES, make_pipeline

    from demo.commands._checks import dataset_file, output_file
    from pipeline.model_io import check_trainable

    if args.json is not None:
        from demo.classifier import named_dataset

        output_file(args.json, "--json", inputs=(("--train", named_dataset(args.train)),
                                                 ("--test", named_dataset(args.test)), ("--model", args.model)))
    features = FeatureSet.parse(args.features if args.features is not None else "all")
    if args.model not in MODEL_NAMES:
        return _eval_model_file(args)
    if args.train is None:
        raise InputError("--train is needed to train a classifier (or give --model FILE and --test)")
    train_path = resolve_training_csv(dataset_file(args.train, "--train"))
    train = read_dataset(train_path, sidecar=None if args.grouped else False)  # episodes: grouped folds only
    check_trainable(train.y, args.model, str(train_path))
    if args.test is not None:
        if args.grouped:
            raise InputError("--grouped applies to cross-validation; leave out --test to use it")
        test_path = resolve_training_csv(dataset_file(args.test, "--test"))
        test = read_dataset(test_path, sidecar=False)
        from demo.commands._checks import note_scaling_mismatch
        from pipeline.datasets import scaling_path

        note_scaling_mismatch(f"--train {train_path.name}", scaling_path(train_path), f"--test {test_path.name}",
                              scaling_path(test_path))
        pred = make_pipeline(args.model, features).fit(train.X, train.y).predict(test.X)
        counts, y_true, protocol = confusion(test.y, pred), test.y, f"trained on {train_path.name}, tested on {test_path.name}"
    else:
        if args.grouped and train.episodes is None:
            raise InputError(f"--grouped needs episode ids: {train_path} has no sidecar file")
        data = train.take(paper_shuffle_order(len(train)))
        groups = data.episodes if args.grouped else None
        pred = cross_validated_predictions(make_pipeline(args.model, features), data.X, data.y, groups)
        counts, y_true = confusion(data.y, pred), data.y
        protocol = f"5-fold cross-validation on {train_path.name} ({'episode-grouped' if args.grouped else 'frame-shuffled'} folds)"

    result = {"model": args.model, "features": features.name, "train": train_path.name,
              "test": test_path.name if args.test else None,
              "folds": None if args.test else ("grouped" if args.grouped else "shuffled"),
              "frames": int(len(y_true)), **counts.metrics()}
    _report(args, result, counts, protocol, features.name)
    return 0


def _eval_model_file(args) -> int:
    """A trained model file's classifier on --test, with the features it was trained on."""
    from demo.classifier import resolve_training_csv
    from demo.commands._checks import dataset_file, input_file
    from pipeline.datasets import read_dataset
    from pipeline.evaluation import confusion
    from pipeline.model_io import load_model

    if args.train is not None or args.test is None or args.grouped:
        raise InputError(f"--model {args.model}: a model file is already trained: give --test and no "
                         "--train or --grouped (models: svm, nn, knn11, knn51)")
    path = input_file(args.model, "--model")
    model = load_model(path, args.features)  # a --features other than the model's is refused, not ignored
    test_path = resolve_training_csv(dataset_file(args.test, "--test"))
    test = read_dataset(test_path, sidecar=False)
    from demo.commands._checks import note_scaling_mismatch
    from pipeline.datasets import scaling_path

    note_scaling_mismatch(f"--model {path.name}", model.scaling, f"--test {test_path.name}", scaling_path(test_path))
    pred = model.classifier.predict(model.feature_set.select(test.X))
    counts = confusion(test.y, pred)
    result = {"model": model.model, "features": model.feature_set.name, "train": model.training_data.get("name"),
              "model_file": path.name, "test": test_path.name, "folds": None, "frames": int(len(test.y)),
              **counts.metrics()}
    _report(args, result, counts, f"model file {path.name}, tested on {test_path.name}",
            model.feature_set.name)
    return 0


def _report(args, result: dict, counts, protocol: str, features_name: str) -> None:
    pct = lambda v: "--" if v is None else f"{100 * v:.2f}%"  # noqa: E731
    print(f"{result['model']}, features {features_name}: {protocol}")
    print(f"TP {counts.tp}  TN {counts.tn}  FP {counts.fp}  FN {counts.fn}  (positive = intentional)")
    print(f"precision {pct(counts.precision)}  recall {pct(counts.recall)}  specificity {pct(counts.specificity)}")
    print(f"F1 {pct(counts.f1)}  F1 as the paper computes it (precision, specificity) {pct(counts.f1_paper)}")
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=2) + "\n")
        print(f"wrote {args.json}")
