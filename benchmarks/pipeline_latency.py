"""Per-frame latency of the robot's pipeline: features + kNN-11 + smoothing.

10,000 synthetic observations (46 sensors, both hands, gaze, five POIs, 4 Hz) go through
:class:`pipeline.runtime.IntentionRecognizer` with a kNN-11 trained on the paper's 3002 real
rows (file 1, all five features) where the data is found, otherwise on 3002 generated rows.
In the same run, scikit-learn's single-sample ``KNeighborsClassifier.predict`` on the same
training data is timed for comparison. The paper reports 8.4 ms per frame for its pipeline.

    python benchmarks/pipeline_latency.py [--frames N] [--data DIR] [--json FILE]

DIR is the folder with the paper's CSVs (default: $PHRI_WONG2023/datasets, or
../shared/reference/wong2023/datasets beside the repository).
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from sklearn.neighbors import KNeighborsClassifier  # noqa: E402

from pipeline.datasets import read_dataset  # noqa: E402
from pipeline.features import DEFAULT_POIS, FeatureConfig, FeatureExtractor  # noqa: E402
from pipeline.knn import FastKNN  # noqa: E402
from pipeline.observation import Observation  # noqa: E402
from pipeline.runtime import IntentionRecognizer  # noqa: E402

N_SENSORS = 46
FRAME_PERIOD_S = 0.25


def default_data_dir() -> Path:
    root = Path(os.environ.get("PHRI_WONG2023", REPO.parent / "shared/reference/wong2023"))
    return root / "datasets"


def synthetic_observations(n: int, rng: np.random.Generator) -> list[Observation]:
    """A plausible stream: hands wander near the arm, touches come and go, the gaze moves."""
    sensors = rng.uniform([0.2, -0.8, 0.8], [0.9, 0.8, 1.6], size=(N_SENSORS, 3))
    hands = np.array([[0.8, 0.2, 1.1], [0.8, -0.3, 1.1]])
    head = np.array([160.0, 60.0])
    gaze_dir = np.array([0.0, 1.0])
    pois = {name: rng.uniform([0, 0], [320, 240]) for name in DEFAULT_POIS}
    touch = np.zeros(N_SENSORS)
    out = []
    for i in range(n):
        hands = hands + rng.normal(0.0, 0.02, size=hands.shape)
        if rng.random() < 0.05:  # a touch starts or ends
            touch = np.zeros(N_SENSORS)
            if rng.random() < 0.6:
                touch[rng.choice(N_SENSORS, size=rng.integers(1, 4), replace=False)] = 1.0
        angle = rng.normal(0.0, 0.3)
        c, s = np.cos(angle), np.sin(angle)
        gaze_dir = np.array([c * gaze_dir[0] - s * gaze_dir[1], s * gaze_dir[0] + c * gaze_dir[1]])
        poi_px = {name: p + rng.normal(0, 2.0, 2) for name, p in pois.items()}
        out.append(Observation(
            t=i * FRAME_PERIOD_S, touch=touch.copy(), sensor_positions=sensors,
            hand_left=hands[0], hand_right=hands[1], head_px=head, gaze_px=head + 80.0 * gaze_dir,
            poi_px=poi_px,
        ))
    return out


def generated_training_rows(n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """n feature rows (dataset column order) from synthetic frames, labelled by a simple rule."""
    extractor = FeatureExtractor(config=FeatureConfig(compute_full=False))
    rows = np.array([extractor.update(o).dataset_row for o in synthetic_observations(n, rng)])
    ts, hp, ga = rows[:, 0], rows[:, 1], rows[:, 2]
    labels = ((ts == 1) & (hp < 0.3) & (ga < 0.3)).astype(int)
    labels[: 2] = [0, 1]  # both classes present whatever the draw
    return rows, labels


def _at_least_one(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {value}")
    return value


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--frames", type=_at_least_one, default=10_000)
    parser.add_argument("--data", type=Path, default=None, help="folder with the paper's CSVs")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", type=Path, default=None, help="write the figures to this file")
    args = parser.parse_args(argv)
    rng = np.random.default_rng(args.seed)

    data_file = (args.data or default_data_dir()) / "1-Dataset_ts_hp_hs_ga_gs.csv"
    if data_file.is_file():
        dataset = read_dataset(data_file)
        X, y, source = dataset.X, dataset.y, f"paper's real data ({data_file.name}, {len(dataset)} rows)"
    else:
        X, y = generated_training_rows(3002, rng)
        source = "3002 generated rows (the paper's data was not found)"

    observations = synthetic_observations(args.frames, rng)
    recognizer = IntentionRecognizer(FastKNN(11).fit(X, y), "all")  # the robot's path: reduced features
    for obs in observations[:200]:  # warm-up (caches, lazy imports)
        recognizer.update(obs)
    recognizer.reset()
    per_frame = np.empty(len(observations))
    inputs = []
    for i, obs in enumerate(observations):
        start = time.perf_counter_ns()
        estimate = recognizer.update(obs)
        per_frame[i] = time.perf_counter_ns() - start
        inputs.append(estimate.features.dataset_row)
    per_frame_ms = per_frame / 1e6

    sklearn_knn = KNeighborsClassifier(n_neighbors=11, weights="distance").fit(X, y)
    queries = [row[None, :] for row in inputs[: min(2000, len(inputs))] if np.isfinite(row).all()]
    for q in queries[:50]:
        sklearn_knn.predict(q)
    sk = np.empty(len(queries))
    for i, q in enumerate(queries):
        start = time.perf_counter_ns()
        sklearn_knn.predict(q)
        sk[i] = time.perf_counter_ns() - start
    sk_ms = sk / 1e6

    result = {
        "frames": len(observations),
        "training": source,
        "median_ms": float(np.median(per_frame_ms)),
        "p99_ms": float(np.percentile(per_frame_ms, 99)),
        "mean_ms": float(np.mean(per_frame_ms)),
        "sklearn_single_predict_median_ms": float(np.median(sk_ms)),
        "ratio_to_sklearn_predict": float(np.median(per_frame_ms) / np.median(sk_ms)),
        "tree_queries": int(recognizer.classifier.tree_queries_),
        "paper_ms_per_frame": 8.4,
        "python": platform.python_version(),
        "machine": platform.machine(),
    }
    print(f"training data: {source}")
    print(f"features + kNN-11 + smoothing over {result['frames']} frames: "
          f"median {result['median_ms']:.4f} ms, p99 {result['p99_ms']:.4f} ms, mean {result['mean_ms']:.4f} ms")
    print(f"scikit-learn KNeighborsClassifier single predict: median "
          f"{result['sklearn_single_predict_median_ms']:.4f} ms "
          f"(pipeline frame / sklearn predict = {result['ratio_to_sklearn_predict']:.2f})")
    print(f"frames whose kNN vote needed the exact tie-breaking tree: {result['tree_queries']}")
    print("paper: 8.4 ms per frame for its whole pipeline")
    if args.json:
        args.json.write_text(json.dumps(result, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
