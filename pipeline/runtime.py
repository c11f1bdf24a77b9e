"""The per-frame recognizer the robot calls: observation -> features -> classifier -> smoothing.

One call per pipeline frame (the paper's about 4 Hz, 4-10 Hz in the simulation). A frame whose
classifier inputs are not all finite (a perception failure) is not classified: its raw output
is 0 and it counts as unintentional in the smoothing window.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .feature_sets import FeatureSet
from .features import DEFAULT_POIS, FeatureConfig, FeatureExtractor, FrameFeatures
from .observation import Observation
from .scaling import FeatureScaling
from .smoothing import MovingWindowSmoother, SmoothingConfig

if TYPE_CHECKING:  # model files need scikit-learn (1-1.5 s to import): only when one is loaded
    from .model_io import TrainedModel


@dataclass(frozen=True, slots=True)
class IntentionEstimate:
    """One frame's decision. ``raw``: the classifier's 0/1 (0 when not ``valid``); ``smoothed``:
    the mean of ``raw`` over the window; ``intentional``: ``smoothed > threshold`` (strictly)."""

    t: float
    features: FrameFeatures
    raw: int
    smoothed: float
    intentional: bool
    valid: bool


class IntentionRecognizer:
    """Stateful; ``update(observation)`` once per frame, ``reset()`` between episodes.

    ``classifier`` is fitted on the feature set's columns (dataset order); a :class:`FastKNN`
    is called through its ``predict_one``, anything else through ``predict`` on one row.
    ``compute_full=True`` also fills ``estimate.features.full`` (for plots; a little slower).
    """

    def __init__(
        self,
        classifier,
        feature_set: FeatureSet | str = "all",
        scaling: FeatureScaling | None = None,
        poi_names: tuple[str, ...] = DEFAULT_POIS,
        smoothing: SmoothingConfig | None = None,
        compute_full: bool = False,
    ):
        self.feature_set = FeatureSet.parse(feature_set)
        self.classifier = classifier
        config = FeatureConfig(poi_names=tuple(poi_names), gating=self.feature_set.gating,
                               compute_full=compute_full)
        self.extractor = FeatureExtractor(scaling, config)
        self.smoother = MovingWindowSmoother(smoothing)
        self._inputs = self.feature_set.reduced_indices
        predict_one = getattr(classifier, "predict_one", None)
        if predict_one is None and not callable(getattr(classifier, "predict", None)):
            raise ValueError(f"IntentionRecognizer: the classifier must have predict_one(x) or predict(X), "
                             f"got {type(classifier).__name__}")
        self._predict_one = predict_one or (lambda x: classifier.predict(x[None, :])[0])

    @classmethod
    def from_model(cls, model: TrainedModel, **kwargs) -> IntentionRecognizer:
        return cls(model.classifier, model.feature_set, model.scaling, **kwargs)

    @classmethod
    def from_model_file(cls, path: str | Path, feature_set: FeatureSet | str | None = None,
                        **kwargs) -> IntentionRecognizer:
        from .model_io import load_model

        return cls.from_model(load_model(path, feature_set), **kwargs)

    def reset(self) -> None:
        self.extractor.reset()
        self.smoother.reset()

    def update(self, obs: Observation) -> IntentionEstimate:
        features = self.extractor.update(obs)
        x = features.reduced[self._inputs]
        # A model with the touch sensors needs the whole frame, whatever columns it reads: a TS+GA
        # ablation on a touch with both hands unseen read a finite gaze angle (the hands' POIs
        # gated off) and said intentional. Without them (HP-only) its own columns decide.
        valid = features.valid if self.feature_set.gating else bool(np.isfinite(x).all())
        raw = int(self._predict_one(x)) if valid else 0
        smoothed = self.smoother.update(features.t, raw)
        return IntentionEstimate(features.t, features, raw, smoothed.mean, smoothed.intentional, valid)
