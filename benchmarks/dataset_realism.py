"""How real is the synthetic training data? Distributions and cross-domain kNN-11 scores.

A figure of the distributions of d' (hand distance) and alpha' (gaze angle) in touch frames,
intentional and unintentional, synthetic against the paper's real data (file 1) where it is
found; and the numbers of issue 5's closing note, kNN-11 on all five features:

- 5-fold cross-validation on the synthetic data, frames shuffled (the paper's protocol) and
  folds grouped by episode (no touch split across folds);
- trained on the synthetic data, tested on the paper's 3002 real frames;
- trained on the real frames, tested on the synthetic data;
- 5-fold on the real frames in five contiguous blocks (a touch falls on both sides only at a
  block's edge): what kNN-11 trained on real data reaches on real frames it has not seen, the
  yardstick for the sim-to-real figure (frame-shuffled folds, the paper's protocol, leak
  neighbouring frames);
- a diagnostic of the gaze angle's scale, fitted on the real file itself (so a finding, never
  a score): alpha' is scaled by the largest angle seen in each data set, which one frame sets,
  and the unintentional touches of the two sets, mostly distractions, differ in alpha' by about
  one factor at their median and 90th percentile. The synthetic alpha' multiplied by that
  factor, tested on the real file again, tells how much of the sim-to-real gap that scale is.

    python benchmarks/dataset_realism.py [--data demo/data/default_train.csv] [--real DIR]
                                         [--png FILE] [--json FILE]

The figure goes to recordings/dataset_realism.png unless --png says otherwise.

DIR is the folder with the paper's data (default: $PHRI_WONG2023, or
../shared/reference/wong2023 beside the repository). The real file's columns are
[TS, HP, GA, GS, HS, label], the order the project's dataset reader uses.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from pipeline.datasets import Dataset, read_dataset, scaling_path  # noqa: E402
from pipeline.evaluation import confusion, cross_validated_predictions, paper_shuffle_order  # noqa: E402
from pipeline.feature_sets import DATASET_COLUMNS  # noqa: E402
from pipeline.models import make_pipeline  # noqa: E402
from pipeline.scaling import FeatureScaling  # noqa: E402

REAL_FILE = "1-Dataset_ts_hp_hs_ga_gs.csv"
TS, HP, GA = (DATASET_COLUMNS.index(c) for c in ("TS", "HP", "GA"))


def default_real_dir() -> Path:
    return Path(os.environ.get("PHRI_WONG2023", REPO.parent / "shared/reference/wong2023"))


def knn_scores(train: Dataset, test: Dataset | None = None, grouped: bool = False) -> dict:
    """kNN-11 (all five features): trained on ``train`` and tested on ``test``, or 5-fold CV."""
    model = make_pipeline("knn11", "all")
    if test is not None:
        pred = model.fit(train.X, train.y).predict(test.X)
        y_true = test.y
    else:
        data = train.take(paper_shuffle_order(len(train)))
        pred = cross_validated_predictions(model, data.X, data.y, data.episodes if grouped else None)
        y_true = data.y
    return {"frames": int(y_true.size), **confusion(y_true, pred).metrics()}


def contiguous_block_scores(data: Dataset, folds: int = 5) -> dict:
    """kNN-11 (all five features), 5-fold over ``folds`` contiguous blocks of the file's rows."""
    blocks = np.arange(len(data)) * folds // len(data)
    pred = cross_validated_predictions(make_pipeline("knn11", "all"), data.X, data.y, blocks, folds)
    return {"frames": int(len(data)), **confusion(data.y, pred).metrics()}


def touch_summary(data: Dataset) -> dict:
    """Counts and medians of the touch frames, per label."""
    touch = data.X[:, TS] == 1
    out = {"frames": int(len(data)), "touch_frames": int(touch.sum()), "intentional": int(data.y.sum()),
           "no_touch_positives": int(data.y[~touch].sum())}
    for label, name in ((1, "intentional"), (0, "unintentional")):
        rows = data.X[touch & (data.y == label)]
        for column, key in ((HP, "d"), (GA, "alpha")):
            out[f"{key}_median_{name}"] = float(np.median(rows[:, column])) if len(rows) else None
            for q in (10, 90):  # the tails tell a far-hand or far-gaze class apart
                out[f"{key}_p{q}_{name}"] = float(np.percentile(rows[:, column], q)) if len(rows) else None
    return out


def alpha_scale_check(synthetic: Dataset, real: Dataset, synthetic_csv: Path | None = None) -> dict:
    """The factor between the two sets' alpha' in unintentional touches (real over synthetic, the
    mean of the ratios at the median and the 90th percentile), and kNN-11 trained on the
    synthetic data with its touch frames' alpha' multiplied by it, tested on the real file.
    Fitted on the test file: a diagnostic of the scaling, not a sim-to-real score."""
    def unintentional_alpha(data: Dataset) -> np.ndarray:
        return data.X[(data.X[:, TS] == 1) & (data.y == 0), GA]

    ours, theirs = unintentional_alpha(synthetic), unintentional_alpha(real)
    ratios = [float(np.percentile(theirs, q) / np.percentile(ours, q)) for q in (50, 90)]
    factor = float(np.mean(ratios))
    X = synthetic.X.copy()
    touch = X[:, TS] == 1
    X[touch, GA] = np.clip(X[touch, GA] * factor, 0.0, 1.0)
    out = {"unintentional_alpha_ratio_median": ratios[0], "unintentional_alpha_ratio_p90": ratios[1],
           "factor": factor, "synthetic_rescaled_to_real": knn_scores(Dataset(X, synthetic.y), real)}
    scaling = scaling_path(synthetic_csv) if synthetic_csv is not None else None
    if scaling is not None and scaling.is_file():
        alpha_max = FeatureScaling.load(scaling).alpha_max_rad
        # the real set's alpha_max, in the synthetic set's geometry, if the factor is all scale
        out["alpha_max_deg"] = float(np.degrees(alpha_max))
        out["alpha_max_deg_matching_real"] = float(np.degrees(alpha_max / factor))
    return out


def plot(synthetic: Dataset, real: Dataset | None, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8), constrained_layout=True)
    bins = np.linspace(0.0, 1.0, 41)
    styles = {("synthetic", 1): ("tab:green", "-"), ("synthetic", 0): ("tab:red", "-"),
              ("real", 1): ("tab:green", "--"), ("real", 0): ("tab:red", "--")}
    for ax, column, label in ((axes[0], HP, "hand distance d'"), (axes[1], GA, "gaze angle alpha'")):
        for name, data in (("synthetic", synthetic), ("real", real)):
            if data is None:
                continue
            touch = data.X[:, TS] == 1
            for y, text in ((1, "intentional"), (0, "unintentional")):
                values = data.X[touch & (data.y == y), column]
                if values.size == 0:
                    continue
                colour, line = styles[(name, y)]
                ax.hist(values, bins=bins, density=True, histtype="step", color=colour, linestyle=line,
                        linewidth=1.6, label=f"{name}, {text} (n={values.size})")
        ax.set_xlabel(f"{label} (scaled, touch frames)")
        ax.set_ylabel("density")
        ax.set_xlim(0, 1)
    axes[0].legend(fontsize=8)
    title = "Synthetic training data" + (" vs the paper's real data (file 1)" if real is not None else "")
    fig.suptitle(title)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)


def pct(value) -> str:
    return "--" if value is None else f"{100 * value:.1f}%"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--data", type=Path, default=REPO / "demo/data/default_train.csv")
    parser.add_argument("--real", type=Path, default=None, help="folder with the paper's data (see above)")
    parser.add_argument("--png", type=Path, default=REPO / "recordings/dataset_realism.png")
    parser.add_argument("--json", type=Path, default=None)
    args = parser.parse_args(argv)

    synthetic = read_dataset(args.data)
    real_dir = args.real or default_real_dir()
    real_path = real_dir / "datasets" / REAL_FILE
    real = read_dataset(real_path, sidecar=False) if real_path.is_file() else None

    result = {"synthetic": str(args.data.name), "synthetic_summary": touch_summary(synthetic),
              "cv_shuffled": knn_scores(synthetic)}
    if synthetic.episodes is not None and len(np.unique(synthetic.episodes)) >= 5:
        result["cv_grouped"] = knn_scores(synthetic, grouped=True)
    if real is not None:
        result["real_summary"] = touch_summary(real)
        result["synthetic_to_real"] = knn_scores(synthetic, real)
        result["real_to_synthetic"] = knn_scores(real, synthetic)
        result["real_contiguous_blocks"] = contiguous_block_scores(real)
        result["alpha_scale"] = alpha_scale_check(synthetic, real, args.data)
    else:
        print(f"the paper's data is not at {real_path}: synthetic numbers only (set PHRI_WONG2023)")
    plot(synthetic, real, args.png)
    result["figure"] = str(args.png)

    for key in ("synthetic_summary", "real_summary"):
        if key in result:
            s = result[key]
            print(f"{key.split('_')[0]:9s}: {s['frames']} frames, {s['touch_frames']} touch, {s['intentional']} "
                  f"intentional; median d' {s['d_median_intentional']:.3f} / {s['d_median_unintentional']:.3f}, "
                  f"alpha' {s['alpha_median_intentional']:.3f} / {s['alpha_median_unintentional']:.3f} "
                  "(intentional / unintentional touches)")
            for key_name, label in (("d", "d'    "), ("alpha", "alpha'")):
                print(f"           {label} p10/p50/p90, intentional "
                      + "/".join(f"{s[f'{key_name}_{q}_intentional']:.3f}" for q in ("p10", "median", "p90"))
                      + ", unintentional "
                      + "/".join(f"{s[f'{key_name}_{q}_unintentional']:.3f}" for q in ("p10", "median", "p90")))
    print("kNN-11, all five features        TP    TN    FP    FN  precision  recall  specificity  F1     F1 (paper)")
    names = {"cv_shuffled": "5-fold synthetic, frames shuffled", "cv_grouped": "5-fold synthetic, by episode",
             "synthetic_to_real": "trained synthetic, tested real",
             "real_to_synthetic": "trained real, tested synthetic",
             "real_contiguous_blocks": "5-fold real, contiguous blocks"}
    for key, name in names.items():
        if key in result:
            m = result[key]
            print(f"{name:32s} {m['tp']:5d} {m['tn']:5d} {m['fp']:5d} {m['fn']:5d}  {pct(m['precision']):>9s} "
                  f"{pct(m['recall']):>7s} {pct(m['specificity']):>12s}  {pct(m['f1']):6s} {pct(m['f1_paper'])}")
    if "alpha_scale" in result:
        a = result["alpha_scale"]
        m = a["synthetic_rescaled_to_real"]
        print(f"alpha' scale (a diagnostic fitted on the real file): unintentional touches, real / synthetic "
              f"{a['unintentional_alpha_ratio_median']:.2f} at the median, {a['unintentional_alpha_ratio_p90']:.2f} "
              f"at p90; synthetic alpha' x {a['factor']:.2f}, tested real: F1 {pct(m['f1'])}, "
              f"F1 (paper) {pct(m['f1_paper'])}")
        if "alpha_max_deg" in a:
            print(f"  as if alpha_max were {a['alpha_max_deg_matching_real']:.0f} deg, not the "
                  f"{a['alpha_max_deg']:.1f} deg the synthetic set's largest angle gave")
    print(f"figure: {args.png}")
    if args.json:
        args.json.write_text(json.dumps(result, indent=2) + "\n")
        print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
