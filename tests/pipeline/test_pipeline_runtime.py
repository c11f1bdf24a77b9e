"""The per-frame recognizer: observation -> features -> classifier -> smoothing, fail-safe."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from sklearn.svm import SVC

from pipeline.datasets import Dataset
from pipeline.feature_sets import FeatureSet
from pipeline.knn import FastKNN
from pipeline.model_io import save_model, train_model
from pipeline.observation import Observation
from pipeline.runtime import IntentionRecognizer

SENSORS = np.array([[0.5, 0.0, 1.0], [0.5, 0.3, 1.0]])
TOUCHING = np.array([0.5, 0.0, 1.02])  # left hand on sensor 0: d' = 0.02 with d_max = 1 m
ELSEWHERE = np.array([0.9, -0.4, 1.1])
HEAD = (100.0, 100.0)
AT_TOOL, AWAY = (200.0, 100.0), (100.0, 0.0)  # tool straight ahead / 90 degrees off
POIS = {"left_hand": (150.0, 150.0), "right_hand": (60.0, 140.0), "tool_tip": (300.0, 100.0),
        "screen": (100.0, 300.0), "workpiece": (0.0, 100.0)}


def training_rows(seed=0) -> Dataset:
    """Dataset columns TS, HP, GA, GS, HS: touching + small gaze angle = intentional."""
    rng = np.random.default_rng(seed)
    n = 150
    intentional = np.column_stack([np.ones(n), rng.uniform(0, 0.1, n), rng.uniform(0, 0.1, n),
                                   rng.uniform(0, 0.6, n), rng.uniform(0, 0.2, n)])
    distracted = np.column_stack([np.ones(n), rng.uniform(0, 0.1, n), rng.uniform(0.4, 1, n),
                                  rng.uniform(0, 1, n), rng.uniform(0, 0.2, n)])
    untouched = np.column_stack([np.zeros(n), np.ones(n), rng.uniform(0, 1, n), rng.uniform(0, 1, n),
                                 np.zeros(n)])
    X = np.vstack([intentional, distracted, untouched])
    return Dataset(X, np.repeat([1, 0, 0], n))


def observation(t, gaze=AT_TOOL, left=TOUCHING, touch=(1.0, 0.0), head=HEAD):
    return Observation(t, np.array(touch), SENSORS, left, ELSEWHERE, head, gaze, POIS)


def recognizer(feature_set="all", classifier=None):
    data = training_rows()
    fs = FeatureSet.parse(feature_set)
    clf = classifier if classifier is not None else FastKNN(11)
    return IntentionRecognizer(clf.fit(fs.select(data.X), data.y), fs)


def test_attention_flick_hidden_distraction_detected_failure_safe():
    rec = recognizer()
    script = [AT_TOOL] * 4 + [AWAY] + [AT_TOOL] + [AWAY] * 3
    out = [rec.update(observation(0.25 * i, gaze)) for i, gaze in enumerate(script)]
    assert [o.raw for o in out] == [1, 1, 1, 1, 0, 1, 0, 0, 0]
    assert all(o.valid for o in out)
    assert out[4].intentional and out[4].smoothed == 0.75  # the single glance away is hidden
    assert not out[7].intentional  # 1 of the last 4 frames: the distraction wins
    assert out[3].features.alpha == 0.0 and out[4].features.alpha == pytest.approx(0.5)

    lost = rec.update(observation(2.25, AT_TOOL, left=np.full(3, np.nan)))  # touching, hand not seen
    assert not lost.valid and lost.raw == 0 and not lost.intentional


def test_no_touch_is_unintentional():
    rec = recognizer()
    out = [rec.update(observation(0.25 * i, touch=(0.0, 0.0), left=ELSEWHERE)) for i in range(5)]
    assert all(o.valid and o.raw == 0 and not o.intentional for o in out)
    assert out[-1].features.d == 1.0


@pytest.mark.parametrize("feature_set", ["TS+GA", "TS+GA+GS", "TS"])
def test_a_model_with_the_touch_sensors_needs_the_whole_frame_whatever_it_reads(feature_set):
    # a TS+GA ablation read a finite gaze angle on a touch with both hands unseen (their POIs gated
    # off) and said intentional
    rec = recognizer(feature_set)
    nan3 = np.full(3, np.nan)
    unseen = Observation(0.0, np.array([1.0, 0.0]), SENSORS, nan3, nan3, HEAD, AT_TOOL,
                         {**POIS, "left_hand": (np.nan, np.nan), "right_hand": (np.nan, np.nan)})
    estimate = rec.update(unseen)
    assert not estimate.valid and estimate.raw == 0 and not estimate.intentional


def test_hp_only_model_ignores_the_gaze_and_is_ungated():
    rec = recognizer("HP")
    assert not rec.extractor.config.gating
    est = rec.update(observation(0.0, gaze=(np.nan, np.nan), head=(np.nan, np.nan), touch=(0.0, 0.0)))
    assert est.valid  # the HP-only model does not need the gaze
    assert est.features.d == pytest.approx(0.02)  # untouched sensor still counts


def test_sklearn_estimators_work_too_and_the_record_is_frozen():
    rec = recognizer(classifier=SVC(gamma="auto"))
    est = rec.update(observation(0.0))
    assert est.raw == 1 and not est.intentional  # one frame never decides
    for t in (0.1, 0.2, 0.3, 0.4, 0.5):  # 6 of a 10-frame window
        est = rec.update(observation(t))
    assert est.raw == 1 and est.intentional
    with pytest.raises(dataclasses.FrozenInstanceError):
        est.raw = 0


def test_from_model_file(tmp_path):
    path = tmp_path / "m.json"
    save_model(train_model(training_rows(), "knn11", "TS+HP+GA+GS"), path)
    rec = IntentionRecognizer.from_model_file(path, feature_set="TS+HP+GA+GS")
    assert rec.update(observation(0.0)).raw == 1
    rec.reset()
    assert rec.update(observation(0.0, AWAY)).raw == 0


@pytest.mark.parametrize("touch", [(255.0, 0.0), (2.0, 0.0), (0.5, 0.0), (0.999, 0.0)])
def test_a_touch_reading_other_than_0_or_1_is_unknown_hence_unintentional(touch):
    """An error code or a half-read value from the pads is no touch to trust."""
    assert np.isnan(observation(0.0, touch=touch).touch[0])
    rec = recognizer()
    estimates = [rec.update(observation(0.1 * k, touch=touch)) for k in range(20)]
    assert not any(e.valid or e.intentional for e in estimates)
    good = recognizer()
    assert [good.update(observation(0.1 * k)) for k in range(20)][-1].intentional  # the same with a 1


def test_a_skeleton_score_of_infinity_is_no_detection():
    from pipeline.perception_input import build_observation
    from pipeline.skeleton import Skeleton

    points = np.tile(ELSEWHERE, (25, 1))
    sure = Skeleton(np.full((25, 2), 100.0), points, np.full(25, np.inf))
    assert sure.n_detected == 0 and (sure.scores == 0).all()
    obs = build_observation(0.0, np.array([1.0, 0.0]), SENSORS, [sure], HEAD, AT_TOOL, POIS)
    assert np.isnan(obs.hand_left).all() and np.isnan(obs.hand_right).all()


def test_bad_fields_are_named_at_construction():
    with pytest.raises(ValueError, match=r"Observation.poi_px\['tool_tip'\] must have 2 values"):
        Observation(0.0, np.zeros(2), SENSORS, poi_px={"tool_tip": (1.0, 2.0, 3.0)})
    with pytest.raises(ValueError, match="Observation.poi_px must map names"):
        Observation(0.0, np.zeros(2), SENSORS, poi_px=[(1.0, 2.0)])
    with pytest.raises(ValueError, match="Observation.t must be a number"):
        Observation(None, np.zeros(2), SENSORS)
    with pytest.raises(ValueError, match="Observation.sensor_positions must be numbers"):
        Observation(0.0, np.zeros(2), [[0.0, 0.0, 1.0], [0.0, 1.0]])
    assert Observation(0.0, [], []).touch.size == 0  # no pads at all: shapes (0,) and (0, 3)
    with pytest.raises(ValueError, match="predict_one"):
        IntentionRecognizer(None)


class Crashing:
    def __init__(self):
        self.crash = False

    def predict_one(self, x):
        if self.crash:
            raise RuntimeError("model file corrupted")
        return 1


def warmed(rec, n=8):
    """Eight intentional frames at 4 Hz: the window is full of 1s (a lost frame would not empty it)."""
    out = [rec.update(observation(0.25 * i)) for i in range(n)]
    assert out[-1].intentional and out[-1].smoothed == 1.0
    return 0.25 * (n - 1)


@pytest.mark.parametrize("bad", ["repeated t", "backward t", "nan t", "pads changed", "poi missing",
                                 "not an observation", "nanoseconds", "classifier raises"])
def test_a_frame_that_cannot_be_judged_is_refused_not_intentional_and_the_stream_goes_on(bad):
    """A real recording's troubles, through the public API: the recognizer never raises on them,
    says why, calls the frame unintentional whatever the window holds, and keeps its state."""
    crashing = Crashing()
    rec = IntentionRecognizer(crashing, "all", None)
    t = warmed(rec)
    frames = {
        "repeated t": lambda: observation(t),
        "backward t": lambda: observation(t - 0.5),
        "nan t": lambda: object.__new__(Observation),  # built without its checks: no fields at all
        "pads changed": lambda: Observation(t + 0.25, np.ones(3), np.zeros((3, 3)), TOUCHING, ELSEWHERE,
                                            HEAD, AT_TOOL, POIS),
        "poi missing": lambda: Observation(t + 0.25, np.array((1.0, 0.0)), SENSORS, TOUCHING, ELSEWHERE, HEAD,
                                           AT_TOOL, {k: v for k, v in POIS.items() if k != "screen"}),
        "not an observation": lambda: {"t": t + 0.25},
        "nanoseconds": lambda: None,
        "classifier raises": lambda: observation(t + 0.25),
    }
    if bad == "nanoseconds":  # a recording's %time fed as it is: refused as it is built
        with pytest.raises(ValueError, match="must be in seconds.*nanoseconds"):
            observation(1.6262042815e18)
        return
    crashing.crash = bad == "classifier raises"
    estimate = rec.update(frames[bad]())
    assert not estimate.intentional and not estimate.valid and estimate.raw == 0
    assert estimate.problem.startswith("error: ")
    crashing.crash = False
    after = rec.update(observation(t + 0.5))  # the stream goes on from where it was
    assert after.valid and after.raw == 1


def test_a_frame_perception_could_not_use_says_which_input_was_unknown():
    rec = recognizer()
    warmed(rec)
    lost = rec.update(observation(2.0, left=np.full(3, np.nan)))
    assert not lost.valid and lost.problem == "not classified: hand distance, hand speed unknown"
    no_gaze = rec.update(observation(2.25, gaze=(np.nan, np.nan)))
    assert no_gaze.problem == "not classified: gaze angle, gaze speed unknown"
    assert rec.update(observation(2.5)).problem == ""


def test_strict_mode_raises_for_a_caller_that_counts_errors_itself():
    rec = recognizer()
    rec.update(observation(0.0))
    with pytest.raises(ValueError, match="must increase"):
        rec.update(observation(0.0), fail_safe=False)


def test_build_observation_knows_the_image_size_too():
    from pipeline.perception_input import build_observation

    obs = build_observation(0.0, np.array((1.0, 0.0)), SENSORS, [], head_px=(1000.0, 100.0), gaze_px=AT_TOOL,
                            poi_px=POIS, image_size_px=(640, 480))
    assert np.isnan(obs.head_px).all()  # outside a 640 x 480 image: no measurement




class _AlwaysOne:
    def predict_one(self, x):
        return 1


def test_every_other_frame_invalid_never_makes_the_touch_intentional():
    # found by a mutation audit: invalid frames kept out of the window doubled the frame period,
    # halved the denominator, and a flickering perception made the arm yield
    rec = IntentionRecognizer(_AlwaysOne(), "all", None)
    out = [rec.update(observation(0.1 * k, left=TOUCHING if k % 2 == 0 else np.full(3, np.nan))) for k in range(30)]
    assert [o.valid for o in out[:4]] == [True, False, True, False]
    assert not any(o.intentional for o in out)   # 5 of 10 frames in every full window: a tie
    assert out[-2].smoothed == pytest.approx(0.5)


@pytest.mark.parametrize("head, gaze", [((-5000.0, -5000.0), (-4990.0, -4990.0)), ((100.0, -300.0), (110.0, -290.0))])
def test_a_head_beyond_either_edge_of_the_image_is_unknown(head, gaze):
    from pipeline.features import FeatureExtractor

    obs = Observation(0.0, np.array([1.0, 0.0]), SENSORS, TOUCHING, ELSEWHERE, head, gaze, POIS,
                      image_size_px=(424, 240))
    assert np.isnan(obs.head_px).all()
    f = FeatureExtractor().update(obs)
    assert not f.valid and np.isnan(f.alpha)


def test_a_frame_without_gaze_does_not_cost_the_next_one():
    from pipeline.features import FeatureExtractor

    ex = FeatureExtractor()
    first, lost, after = (ex.update(observation(0.0)), ex.update(observation(0.25, gaze=(np.nan, np.nan))),
                          ex.update(observation(0.5)))
    assert first.valid and not lost.valid and after.valid and after.alpha_dot == 0.0


class Returns:
    """A classifier that answers one value, whatever it is shown (a regressor, a bad wrapper)."""

    def __init__(self, value):
        self.value = value

    def predict_one(self, x):
        return self.value


@pytest.mark.parametrize("value", [1.7, 1.0000001, np.float64(1.9), -1, 0.5, np.nan, "1", np.array([1])])
def test_a_classifier_output_that_is_not_a_label_is_refused(value):
    # int(1.7) is 1: a regressor's score would have yielded
    rec = IntentionRecognizer(Returns(value), "all", None)
    out = [rec.update(observation(0.25 * i)) for i in range(12)]
    assert all(not o.intentional and not o.valid and o.raw == 0 for o in out)
    assert "not a label 0 or 1" in out[-1].problem


@pytest.mark.parametrize("value", [1, 1.0, np.int64(1), np.float32(1.0), True, np.True_])
def test_a_classifier_label_one_in_any_numeric_type_is_one(value):
    rec = IntentionRecognizer(Returns(value), "all", None)
    assert [rec.update(observation(0.25 * i)) for i in range(8)][-1].intentional


def test_an_observation_keeps_its_own_copy_of_the_callers_arrays():
    # a robot loop that reuses its buffers wrote 1e300 into the head pixel after the frame was
    # checked: a valid frame with alpha' = 0 each time, and the arm yielded to a distracted user
    head, gaze, hand = np.array(HEAD), np.array(AWAY), TOUCHING.copy()
    obs = Observation(1.0, np.array((1.0, 0.0)), SENSORS, hand, ELSEWHERE, head, gaze, POIS)
    head[0], gaze[0], hand[0] = 1e300, 0.0, 50.0
    assert obs.head_px[0] == HEAD[0] and obs.gaze_px[0] == AWAY[0] and obs.hand_left[0] == TOUCHING[0]
    assert not any(np.shares_memory(getattr(obs, f), b) for f, b in (("head_px", head), ("gaze_px", gaze)))


def test_a_hand_too_far_to_be_measured_is_unknown_not_far():
    # 1e155 m squared overflows: the distance was infinite, "far", on a valid frame
    rec = IntentionRecognizer(Returns(0), "all", None)
    estimate = rec.update(observation(0.0, left=np.array([1e155, 0.0, 1.0])))
    assert not estimate.valid and np.isnan(estimate.features.reduced[1])
    assert np.isnan(Observation(0.0, np.array((1.0, 0.0)), np.array([[2e6, 0, 0], [0, 0, 0]]),
                                TOUCHING, ELSEWHERE).sensor_positions[0, 0])


def test_a_recognizer_without_points_of_interest_is_refused():
    # with none, a frame without any gaze estimate was valid (alpha' = 1), and yielded to a trusting model
    with pytest.raises(ValueError, match="poi_names is empty"):
        IntentionRecognizer(Returns(1), "all", None, poi_names=())
    # a robot without a gaze tracker: features that do not read the gaze need no points
    rec = IntentionRecognizer(Returns(1), "TS+HP+HS", None, poi_names=())
    out = [rec.update(Observation(0.25 * i, np.array((1.0, 0.0)), SENSORS, TOUCHING, ELSEWHERE)) for i in range(6)]
    assert out[-1].valid and out[-1].intentional
