"""The alpha' scale diagnostic of benchmarks/dataset_realism.py, on hand-made data sets."""
import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

from pipeline.datasets import Dataset, scaling_path
from pipeline.scaling import FeatureScaling

BENCHMARK = Path(__file__).resolve().parents[2] / "benchmarks" / "dataset_realism.py"


@pytest.fixture(scope="module")
def realism():
    spec = importlib.util.spec_from_file_location("dataset_realism", BENCHMARK)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _touch_set(rng, n=400) -> Dataset:
    """Touch frames, the hand near in all of them: intentional ones with the gaze near the task,
    the others with it farther off; columns TS, HP, GA, GS, HS."""
    y = (np.arange(n) % 2).astype(int)
    d = rng.uniform(0.02, 0.1, n)  # the gaze alone tells them apart
    alpha = np.where(y == 1, rng.uniform(0.0, 0.25, n), rng.uniform(0.25, 0.6, n))
    X = np.column_stack([np.ones(n), d, alpha, rng.uniform(0, 0.05, n), rng.uniform(0, 0.05, n)])
    return Dataset(X, y)


def test_the_factor_is_found_and_undoing_it_closes_the_gap(realism, tmp_path):
    synthetic = _touch_set(np.random.default_rng(0))
    X = synthetic.X.copy()
    X[:, 2] = np.clip(X[:, 2] * 1.4, 0.0, 1.0)   # the "real" set: the same touches, alpha' 1.4x
    real = Dataset(X, synthetic.y)
    csv = tmp_path / "train.csv"
    FeatureScaling(alpha_max_rad=2.8).save(scaling_path(csv))
    out = realism.alpha_scale_check(synthetic, real, csv)
    assert out["unintentional_alpha_ratio_median"] == pytest.approx(1.4, rel=1e-6)
    assert out["factor"] == pytest.approx(1.4, rel=1e-6)
    assert out["alpha_max_deg_matching_real"] == pytest.approx(math.degrees(2.8 / 1.4), rel=1e-6)
    # trained on the rescaled synthetic set, it meets the real set's own points
    assert out["synthetic_rescaled_to_real"]["f1"] == pytest.approx(1.0)
    # without the rescale the model misses the real set's wider gazes
    assert realism.knn_scores(synthetic, real)["f1"] < 0.95


def test_no_scaling_file_no_angle(realism):
    synthetic = _touch_set(np.random.default_rng(1))
    out = realism.alpha_scale_check(synthetic, synthetic)
    assert out["factor"] == pytest.approx(1.0)
    assert "alpha_max_deg" not in out
