"""`phri-demo train`: train a classifier on a dataset CSV and save it as a JSON model file.

    phri-demo train --data CSV|default [--features SET] [--model knn11] [--scaling FILE] --out FILE

``--data default`` is the robot's committed synthetic training data. The scaling constants
saved with the model are those the robot will scale its features with: ``--scaling FILE``, else
the ``NAME.scaling.json`` beside ``NAME.csv``, else the default data's (the simulated features
are computed with those), as ``run --train-data`` does, so ``--model`` and ``--train-data`` on
the same CSV give the same robot.
"""
from __future__ import annotations

from pathlib import Path


def add_arguments(parser) -> None:
    parser.add_argument("--data", required=True, help="training CSV in the paper's layout, or 'default'")
    parser.add_argument("--features", default="all",
                        help="feature set, e.g. TS+HP+GA+GS (TS, HP, HS, GA, GS; default: all five)")
    parser.add_argument("--model", default="knn11", choices=("svm", "nn", "knn11", "knn51"),
                        help="classifier (default knn11, the robot's: kNN with k = 11, distance weights)")
    parser.add_argument("--scaling", type=Path, default=None,
                        help="JSON file with the data's scaling constants (default: NAME.scaling.json beside the CSV, else the "
                             "committed default_train.scaling.json, as the README says)")
    parser.add_argument("--out", type=Path, required=True, help="model file to write (JSON)")


def run(args) -> int:
    from demo.classifier import DEFAULT_TRAIN_CSV, find_scaling, named_dataset, resolve_training_csv
    from pipeline.datasets import read_dataset, scaling_path, sha256_file
    from pipeline.model_io import save_model, train_model

    from demo.commands._checks import dataset_file, input_file, output_file

    output_file(args.out, "--out", inputs=(("--data", named_dataset(args.data)), ("--scaling", args.scaling)))
    if args.scaling is not None:
        input_file(args.scaling, "--scaling")  # a typo must not silently store placeholder constants
    path = resolve_training_csv(dataset_file(args.data, "--data"))
    dataset = read_dataset(path, sidecar=False)
    # --scaling, else the file beside the CSV, else the default data's, as --train-data takes them
    # (demo.classifier.scaling_for); the model file records which
    scaling, scaling_source = find_scaling(args.scaling, scaling_path(path), scaling_path(DEFAULT_TRAIN_CSV))
    if args.scaling is not None:
        from demo.commands._checks import note_scaling_mismatch

        note_scaling_mismatch(f"--scaling {args.scaling.name}", scaling, f"--data {path.name}", scaling_path(path))
    model = train_model(dataset, args.model, args.features, scaling, scaling_source,
                        data_name=path.name, data_sha256=sha256_file(path))
    save_model(model, args.out)
    print(f"trained {args.model} on {path.name}: {len(dataset)} frames ({int(dataset.y.sum())} intentional), "
          f"features {model.feature_set.name} (columns {', '.join(model.feature_set.columns)})")
    print(f"scaling from {scaling_source}: {scaling.to_dict()}")
    print(f"wrote {args.out}")
    return 0
