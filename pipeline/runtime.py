"""The per-frame recognizer the robot calls: observation -> features -> classifier -> smoothing.

One call per pipeline frame (the paper's about 4 Hz, 4-10 Hz in the simulation). A frame whose
classifier inputs are not all finite (a perception failure) is not classified: its raw output
is 0 and it counts as unintentional in the smoothing window; ``problem`` says which input was
unknown. A frame that cannot be judged at all (an observation that is not one, a time stamp
not after the last, a sensor count that changed, a classifier that raised) is refused: raw 0,
*intentional False*, the reason in ``problem``; the window counts it as 0 when its stamp is after
the last, and the features keep their history (the extractor refuses a bad frame before it
changes anything; a frame whose classifier raised keeps its features). An ``Observation`` with a
bad field cannot be built at all: its constructor raises ``ValueError`` naming the field, in the
caller's loop, which must then decide stiff. Whether the arm yields is
:func:`pipeline.decision.arm_compliant`'s rule on top (a touch now, inputs fresh).
"""
from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .feature_sets import FeatureSet
from .features import DEFAULT_POIS, FeatureConfig, FeatureExtractor, FrameFeatures
from .observation import MAX_TIME_S, Observation
from .scaling import FeatureScaling
from .smoothing import MovingWindowSmoother, SmoothingConfig

if TYPE_CHECKING:  # model files need scikit-learn (1-1.5 s to import): only when one is loaded
    from .model_io import TrainedModel


REDUCED_NAMES = ("touch", "hand distance", "hand speed", "gaze angle", "gaze speed")
NAN5 = np.full(5, np.nan)


@dataclass(frozen=True, slots=True)
class IntentionEstimate:
    """One frame's decision. ``raw``: the classifier's 0/1 (0 when not ``valid``); ``smoothed``:
    the mean of ``raw`` over the window; ``intentional``: ``smoothed > threshold`` (strictly;
    False on a refused frame); ``problem``: why the frame was not classified ("" when it was)."""

    t: float
    features: FrameFeatures
    raw: int
    smoothed: float
    intentional: bool
    valid: bool
    problem: str = ""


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
        if not tuple(poi_names) and {"GA", "GS"} & set(self.feature_set.columns):
            # no point to attend to: a frame without any gaze estimate would have been valid
            raise ValueError(f"IntentionRecognizer: poi_names is empty, but the features {self.feature_set.name} "
                             "read the gaze angle, which needs at least one point of interest")
        self.classifier = classifier
        config = FeatureConfig(poi_names=tuple(poi_names), gating=self.feature_set.gating,
                               compute_full=compute_full)
        self.extractor = FeatureExtractor(scaling, config)
        self.smoother = MovingWindowSmoother(smoothing)
        self._inputs = self.feature_set.reduced_indices
        # what an unclassified frame lacked is said over the columns that decide its validity
        self._checked_names = (REDUCED_NAMES if self.feature_set.gating
                               else tuple(REDUCED_NAMES[i] for i in self._inputs))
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

    def update(self, obs: Observation, *, fail_safe: bool = True) -> IntentionEstimate:
        """This frame's estimate. ``fail_safe=False`` raises what a bad frame raised instead of
        refusing it (for a caller that counts and logs the exceptions itself, as ``demo.env``)."""
        if not fail_safe:
            return self._update(obs)
        try:
            return self._update(obs)
        except Exception as exc:  # noqa: BLE001 -- a frame that cannot be judged is unintentional
            # only an Observation's own stamp enters the window: a stray object's "t" of 1e9
            # would have refused every later frame as going back in time
            t = getattr(obs, "t", math.nan) if isinstance(obs, Observation) else math.nan
            return self.refuse(t, f"error: {type(exc).__name__}: {exc}")

    def refuse(self, t, problem: str) -> IntentionEstimate:
        """A frame that could not be judged: raw 0, not intentional, no features; the window counts
        it as 0 when its time stamp is a plausible one after the last (a repeated or backward stamp
        adds no frame: it tells nothing new)."""
        try:
            t = float(t)
        except (TypeError, ValueError, OverflowError):
            t = math.nan
        smoother, mean = self.smoother, 0.0
        if math.isfinite(t) and abs(t) <= MAX_TIME_S and (smoother.last_t is None or t > smoother.last_t):
            mean = smoother.update(t, 0).mean
        return IntentionEstimate(t, FrameFeatures(t, NAN5.copy(), math.nan, math.nan), 0, mean, False, False, problem)

    def _update(self, obs: Observation) -> IntentionEstimate:
        if not isinstance(obs, Observation):
            raise TypeError(f"IntentionRecognizer.update takes a pipeline.observation.Observation, got {type(obs).__name__}")
        features = self.extractor.update(obs)
        x = features.reduced[self._inputs]
        # A model with the touch sensors needs the whole frame, whatever columns it reads: a TS+GA
        # ablation on a touch with both hands unseen read a finite gaze angle (the hands' POIs
        # gated off) and said intentional. Without them (HP-only) its own columns decide.
        valid = features.valid if self.feature_set.gating else bool(np.isfinite(x).all())
        raw = classifier_label(self._predict_one(x)) if valid else 0
        smoothed = self.smoother.update(features.t, raw)
        problem = "" if valid else unknown_inputs(features.reduced if self.feature_set.gating else x,
                                                  self._checked_names)
        return IntentionEstimate(features.t, features, raw, smoothed.mean, smoothed.intentional, valid, problem)


def classifier_label(value) -> int:
    """The classifier's output as the label 0 or 1. Anything else (1.7 from a regressor, NaN, a
    string, an array) raises, and the frame is refused: ``int(1.7)`` would have said 1, yield."""
    if isinstance(value, (bool, np.bool_)):
        return int(value)
    if isinstance(value, numbers.Real) and (value == 0 or value == 1):
        return int(value)
    raise ValueError(f"the classifier returned {value!r:.40}, not a label 0 or 1")


def unknown_inputs(values, names) -> str:
    """Which of the classifier's inputs a frame lacked, in words."""
    missing = [n for n, v in zip(names, values) if not math.isfinite(float(v))]
    return "not classified: " + ", ".join(missing) + " unknown" if missing else ""
