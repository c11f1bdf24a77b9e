"""Per-frame features against numbers worked out by hand (paper eqs. 1-5, docs/method.md)."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from pipeline.features import (
    FeatureConfig, FeatureExtractor, angle_between_2d, full_feature_names, gaze_angle_rad, reduced_from_raw,
    scale_to_unit,
)
from pipeline.observation import Observation
from pipeline.scaling import FeatureScaling

# d' = distance / 2 m; hand speed / 1 m/s; alpha' = angle / pi; gaze speed / pi rad/s.
SCALING = FeatureScaling(d_max_m=2.0, d_dot_max_mps=1.0, alpha_max_rad=math.pi, alpha_dot_max_radps=math.pi)
# s3 is exactly as far from both hands (binary-exact coordinates): a left/right tie.
SENSORS = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.5, 0.0, 0.375]])
LEFT, RIGHT = np.array([0.0, 0.0, 0.25]), np.array([1.0, 0.0, 0.5])
# Hand -> sensor distances (m): left s0 0.25, s3 sqrt(0.5^2 + 0.125^2); right s1 0.5, s3 the same.
D_TIE = math.sqrt(0.25 + 0.015625)
HEAD, GAZE = (100.0, 100.0), (200.0, 100.0)  # looking along +x in the image
# Angles to the gaze (rad) / pi: left hand atan(2)/pi, right hand 1/4, tool 1, screen 1/2, workpiece 3/4.
POIS = {"left_hand": (200.0, 300.0), "right_hand": (200.0, 200.0), "tool_tip": (0.0, 100.0),
        "screen": (100.0, 0.0), "workpiece": (0.0, 200.0)}
ALPHA_LEFT = math.atan(2.0) / math.pi


def frame(t=0.0, touched=(), left=LEFT, right=RIGHT, head=HEAD, gaze=GAZE, sensors=SENSORS, **poi_changes):
    touch = np.zeros(len(sensors))
    touch[list(touched)] = 1.0
    return Observation(t=t, touch=touch, sensor_positions=sensors, hand_left=left, hand_right=right,
                       head_px=head, gaze_px=gaze, poi_px={**POIS, **poi_changes})


def features(*observations, gating=True):
    extractor = FeatureExtractor(SCALING, FeatureConfig(gating=gating))
    return [extractor.update(o) for o in observations]


def test_no_touch_gates_distances_and_hand_angles():
    (f,) = features(frame())
    # gamma' 0, every d = 1; both hand angles gated, min over tool 1, screen 1/2, workpiece 3/4.
    np.testing.assert_allclose(f.reduced, [0.0, 1.0, 0.0, 0.5, 0.0])
    assert f.d_m == math.inf and f.alpha_rad == pytest.approx(math.pi / 2)


def test_left_hand_touch_computes_only_the_left_hand_angle():
    (f,) = features(frame(touched=[0]))
    # d' = 0.25 m / 2 m; alpha_L = atan(2)/pi = 0.3524 < screen 0.5; alpha_R (0.25) gated off.
    np.testing.assert_allclose(f.reduced, [1.0, 0.125, 0.0, ALPHA_LEFT, 0.0])


def test_right_hand_touch_computes_only_the_right_hand_angle():
    (f,) = features(frame(touched=[1]))
    np.testing.assert_allclose(f.reduced, [1.0, 0.25, 0.0, 0.25, 0.0])


def test_both_hands_touching_compute_both_angles():
    (f,) = features(frame(touched=[0, 1]))
    # d' = min(0.125, 0.25); alpha' = min(alpha_L 0.352, alpha_R 0.25).
    np.testing.assert_allclose(f.reduced, [1.0, 0.125, 0.0, 0.25, 0.0])


def test_equidistant_sensor_goes_to_the_left_hand():
    (f,) = features(frame(touched=[3]))
    # d_L3 == d_R3: "<=" gives it to the left hand, so alpha_R (0.25) stays gated.
    np.testing.assert_allclose(f.reduced, [1.0, D_TIE / 2.0, 0.0, ALPHA_LEFT, 0.0])


def test_right_hand_strictly_closer_takes_the_sensor():
    closer_right = RIGHT - np.array([0.0, 0.0, 2.0**-10])  # now d_R3 < d_L3
    (f,) = features(frame(touched=[3], right=closer_right))
    assert f.alpha == pytest.approx(0.25)  # alpha_R computed, alpha_L gated


def test_speeds_use_the_real_time_between_frames():
    moved = np.array([0.0, 0.0, 0.5])  # left hand to s0: 0.25 m -> 0.5 m, d' 0.125 -> 0.25
    for dt, expected in ((0.5, 0.5), (0.4, 0.625), (0.25, 1.0)):
        _, f = features(frame(0.0, [0]), frame(dt, [0], left=moved, left_hand=(200.0, 200.0)))
        # d_dot' = |0.25 - 0.125| * 2 m / (dt * 1 m/s); alpha' goes atan(2)/pi -> 1/4.
        assert f.d_dot == pytest.approx(expected)
        assert f.alpha_dot == pytest.approx(min(1.0, (ALPHA_LEFT - 0.25) * math.pi / (dt * math.pi)))


def test_speeds_span_the_baseline_so_a_fast_pipeline_reads_the_same_motion():
    # The gaze jitters between two directions every 0.1 s frame while the left hand comes in at
    # a steady 0.5 m/s: at 10 Hz the speeds are taken 0.2 s back, where the gaze was the same.
    def run(period, baseline):
        extractor = FeatureExtractor(SCALING, FeatureConfig(speed_baseline_s=baseline))
        out = []
        for k in range(7):
            left = LEFT + np.array([0.0, 0.0, 0.5 - 0.5 * period * k])  # 0.75 m -> closer
            gaze = GAZE if k % 2 == 0 else (200.0, 110.0)
            out.append(extractor.update(frame(period * k, [0], left=left, gaze=gaze)))
        return out
    fast = run(0.1, 0.2)
    assert all(f.alpha_dot == 0.0 for f in fast[2:])  # two frames back: the same gaze
    assert [f.d_dot_mps for f in fast[2:]] == pytest.approx([0.5] * 5)
    assert fast[1].d_dot_mps == pytest.approx(0.5)  # nothing 0.2 s back yet: the last frame
    one_frame = run(0.1, 0.0)  # the plain backward difference: jitter reads as gaze motion
    assert all(f.alpha_dot > 0.1 for f in one_frame[1:])
    slow = run(0.25, 0.2)  # at 4 Hz the baseline is the previous frame
    assert [f.alpha_dot for f in slow[1:]] == pytest.approx([f.alpha_dot for f in run(0.25, 0.0)[1:]])
    with pytest.raises(ValueError, match="speed_baseline_s"):
        FeatureConfig(speed_baseline_s=-0.1)


def test_a_lost_frame_does_not_cost_the_next_one():
    moved = np.array([0.0, 0.0, 0.5])  # left hand to s0: 0.25 m -> 0.5 m, d' 0.125 -> 0.25
    first, lost, after = features(frame(0.0, [0]), frame(0.25, [0], left=np.full(3, np.nan)),
                                  frame(0.5, [0], left=moved, left_hand=(200.0, 200.0)))
    assert first.valid and not lost.valid
    # against the last valid frame, 0.5 s earlier: |0.25 - 0.125| * 2 m / (0.5 s * 1 m/s)
    assert after.valid and after.d_dot == pytest.approx(0.5)


def test_first_frame_has_zero_speed_and_a_touch_starts_at_the_hands_own_speed():
    first, still, release = features(frame(0.0), frame(0.5, [0]), frame(1.0))
    assert first.d_dot == 0.0 and first.alpha_dot == 0.0
    # d' jumps 1 -> 0.125 as the pad starts reading, but the hand has not moved: the paper's
    # data has no speed jump where touches start or end.
    assert still.d == pytest.approx(0.125) and still.d_dot == 0.0 and still.d_dot_mps == 0.0
    assert release.d == 1.0 and release.d_dot == 0.0
    # a hand arriving: left to s0 0.5 m -> 0.25 m in 0.5 s (the pad not yet active before)
    away = LEFT + np.array([0.0, 0.0, 0.25])
    _, arriving = features(frame(0.0, left=away), frame(0.5, [0]))
    assert arriving.d_dot_mps == pytest.approx(0.5) and arriving.d_dot == pytest.approx(0.5)


def test_the_hand_speed_follows_the_pair_that_gives_d():
    # right hand holds s1 (0.5 m) while the left one comes to s0: d' passes from the right
    # hand's pair to the left's; each pair's speed is its own, not the jump of d' between them
    right_only = frame(0.0, [0, 1], left=np.array([0.0, 0.0, 0.75]))  # left to s0: 0.75 m
    both = frame(0.5, [0, 1], left=np.array([0.0, 0.0, 0.625]))        # 0.625 m: still the right's d'
    closer = frame(1.0, [0, 1])                                         # 0.25 m: now the left's
    a, b, c = features(right_only, both, closer)
    assert a.d_m == pytest.approx(0.5) and b.d_m == pytest.approx(0.5) and b.d_dot_mps == 0.0
    assert c.d_m == pytest.approx(0.25) and c.d_dot_mps == pytest.approx(0.75)  # 0.375 m in 0.5 s


def test_values_beyond_the_training_maxima_are_clipped():
    far = np.array([10.0, 10.0, 10.0])
    (f,) = features(frame(touched=[0], left=far, right=far))
    assert f.d == 1.0


def test_hp_only_ablation_has_no_gating():
    (f,) = features(frame(), gating=False)
    # Untouched sensors count: d' = left to s0 = 0.125; hands assigned over all sensors.
    assert f.d == pytest.approx(0.125)
    assert f.alpha == pytest.approx(0.25)
    assert f.gamma == 0.0


def test_full_vector_layout_and_consistency_with_reduced():
    (f,) = features(frame(touched=[0]))
    names = full_feature_names(4)
    assert f.full.shape == (len(names),) == (5 * 4 + 2 * 5,)
    full = dict(zip(names, f.full))
    assert [full[f"gamma[{j}]"] for j in range(4)] == [1.0, 0.0, 0.0, 0.0]
    assert full["d_L[0]"] == pytest.approx(0.125)
    assert full["d_R[0]"] == pytest.approx(math.sqrt(1.25) / 2.0)  # right hand to s0
    assert full["d_L[1]"] == 1.0 and full["d_R[1]"] == 1.0  # untouched: gated
    assert full["alpha[right_hand]"] == 1.0 and full["alpha[screen]"] == pytest.approx(0.5)
    d_full = f.full[4:12]
    alpha_full = f.full[20:25]
    assert f.d == d_full.min() and f.alpha == alpha_full.min()


@pytest.mark.parametrize("change, valid", [
    (dict(touched=[0], left=np.full(3, np.nan)), False),    # touching, a hand not seen
    (dict(left=np.full(3, np.nan), right=np.full(3, np.nan)), True),  # no touch: hands not needed
    (dict(touched=[1], head=(np.nan, np.nan), gaze=(np.nan, np.nan)), False),  # no gaze estimate
    (dict(left_hand=(np.nan, np.nan)), True),                # gated hand POI not visible
    (dict(touched=[0], screen=(np.nan, np.nan)), False),     # an ungated POI not visible
    (dict(gaze=HEAD), False),                                # zero-length gaze
])
def test_missing_inputs_make_the_frame_invalid_only_where_needed(change, valid):
    (f,) = features(frame(**change))
    assert f.valid is valid
    if not valid:
        assert np.isnan(f.reduced).any()


@pytest.mark.parametrize("change", [
    dict(head=(1e300, 100.0)), dict(head=(1e300, 1e300), gaze=(-1e300, -1e300)), dict(gaze=(100.0, -2e5)),
    dict(screen=(1e300, 0.0)),
])
def test_absurd_pixels_are_unknown_not_an_angle_of_zero(change):
    # a head pixel of 1e300 put every point of interest in one direction from it: alpha' = 0, a look
    # at the task, on a valid frame
    (f,) = features(frame(touched=[0], **change))
    assert not f.valid and np.isnan(f.alpha)


def test_pixels_outside_the_image_but_plausible_are_kept():
    (f,) = features(frame(touched=[0], gaze=(3000.0, 100.0), screen=(-900.0, 0.0)))
    assert f.valid and f.alpha == pytest.approx(ALPHA_LEFT)


def test_non_finite_touch_reading_is_invalid_unless_touch_is_unused():
    touch = np.array([0.0, 0.0, np.nan, 0.0])
    obs = Observation(0.0, touch, SENSORS, LEFT, RIGHT, HEAD, GAZE, POIS)
    (f,) = features(obs)
    assert not f.valid and np.isnan(f.d)
    (ungated,) = features(obs, gating=False)  # HP-only: the distance needs no touch reading
    assert ungated.d == pytest.approx(0.125) and np.isnan(ungated.gamma)


def test_bad_sequences_raise():
    extractor = FeatureExtractor(SCALING)
    extractor.update(frame(1.0))
    with pytest.raises(ValueError, match="must increase"):
        extractor.update(frame(1.0))
    with pytest.raises(ValueError, match="number of sensors"):
        extractor.update(frame(2.0, sensors=SENSORS[:3]))
    with pytest.raises(ValueError, match="no point of interest 'screen'"):
        obs = frame(3.0)
        FeatureExtractor(SCALING).update(
            Observation(3.0, obs.touch, SENSORS, LEFT, RIGHT, HEAD, GAZE,
                        {k: v for k, v in POIS.items() if k != "screen"}))


def test_angle_between_2d():
    assert angle_between_2d(1, 0, 0, 1) == pytest.approx(math.pi / 2)
    assert angle_between_2d(1, 0, -1, 0) == pytest.approx(math.pi)
    assert angle_between_2d(1, 0, 1, -1) == pytest.approx(math.pi / 4)  # unsigned
    assert math.isnan(angle_between_2d(0, 0, 1, 0))
    assert gaze_angle_rad(HEAD, GAZE, POIS["workpiece"]) == pytest.approx(3 * math.pi / 4)


def test_offline_scaling_gives_what_the_extractor_gives():
    rng = np.random.default_rng(3)
    observations, t = [], 0.0
    for _ in range(40):
        t += rng.uniform(0.1, 0.4)
        touched = list(np.flatnonzero(rng.random(4) < 0.3))
        observations.append(frame(t, touched, left=LEFT + rng.normal(0, 0.2, 3),
                                  right=RIGHT + rng.normal(0, 0.2, 3), gaze=(200.0, 100.0 + rng.normal(0, 80))))
    online = features(*observations)
    offline = reduced_from_raw([f.t for f in online], [f.gamma for f in online],
                               [f.d_m for f in online], [f.alpha_rad for f in online], SCALING,
                               [f.d_dot_mps for f in online])
    np.testing.assert_array_equal(offline, np.array([f.reduced for f in online]))


@pytest.mark.parametrize("hz, baseline_s", [(100.0, 0.2), (30.0, 1.0)])
def test_speeds_span_the_baseline_at_any_rate(hz, baseline_s):
    # 16 frames of history span under the baseline here: the gaze speed fell back to one frame's
    # difference (280 of 300 frames differed from the offline scaling at 100 Hz)
    rng = np.random.default_rng(5)
    observations = [frame(k / hz, [0], gaze=(200.0, 100.0 + 40 * math.sin(k / 7) + rng.normal(0, 3)))
                    for k in range(120)]
    extractor = FeatureExtractor(SCALING, FeatureConfig(speed_baseline_s=baseline_s))
    online = [extractor.update(o) for o in observations]
    offline = reduced_from_raw([f.t for f in online], [f.gamma for f in online], [f.d_m for f in online],
                               [f.alpha_rad for f in online], SCALING, [f.d_dot_mps for f in online],
                               speed_baseline_s=baseline_s)
    np.testing.assert_array_equal(offline, np.array([f.reduced for f in online]))
    assert len(extractor._alpha_history) <= baseline_s * hz + 2  # the history stays bounded


def test_scaling_fit_save_load(tmp_path):
    inf = math.inf
    # Speeds only between frames that both have a value: |0.3 - 0.5| / 0.5 and |0.4 - 0.2| / 0.5.
    fitted = FeatureScaling.fit_episodes([([0.0, 0.5, 1.0], [inf, 0.5, 0.3], [0.2, 0.4, inf])])
    assert fitted == FeatureScaling(d_max_m=0.5, d_dot_max_mps=0.4, alpha_max_rad=0.4, alpha_dot_max_radps=0.4)
    fitted.save(tmp_path / "s.json")
    assert FeatureScaling.load(tmp_path / "s.json") == fitted
    with pytest.raises(ValueError, match="d_max_m"):
        FeatureScaling(d_max_m=0.0)
    (tmp_path / "bad.json").write_text('{"d_max_m": 1.0}')
    with pytest.raises(ValueError, match="bad.json: missing keys"):
        FeatureScaling.load(tmp_path / "bad.json")


def test_hand_speed_scale_is_a_high_quantile_not_one_keypoint_jump():
    # 999 hand speeds of real motion (0.01-1 m/s) and one wrist keypoint jumping onto the robot
    speeds = np.append(np.linspace(0.01, 1.0, 999), 5.7)
    others = dict(d_m=[0.5], alpha_rad=[1.0], alpha_dot_radps=[2.0])
    robust = FeatureScaling.fit(d_dot_mps=speeds, **others)
    assert 0.98 < robust.d_dot_max_mps < 1.01  # the jump does not set the scale
    assert FeatureScaling.fit(d_dot_mps=speeds, hand_speed_quantile=1.0, **others).d_dot_max_mps == 5.7
    # zeros (a hand at rest, frames without a touch) do not pull the quantile down
    with_rest = FeatureScaling.fit(d_dot_mps=np.append(speeds, np.zeros(5000)), **others)
    assert with_rest.d_dot_max_mps == robust.d_dot_max_mps
    # the other constants stay maxima, and a faster reading clips to 1
    assert (robust.d_max_m, robust.alpha_max_rad, robust.alpha_dot_max_radps) == (0.5, 1.0, 2.0)
    assert scale_to_unit(5.7, robust.d_dot_max_mps) == 1.0
    with pytest.raises(ValueError, match="hand_speed_quantile"):
        FeatureScaling.fit(d_dot_mps=speeds, hand_speed_quantile=0.2, **others)


@pytest.mark.parametrize("hz", [4.0, 10.0])
def test_the_gaze_speed_scale_is_fitted_as_the_feature_takes_it(hz):
    # the feature takes its speed over at least 0.2 s; fitted on one-step differences, the scale
    # at 10 Hz was one GS never reached (its largest value 0.59)
    rng = np.random.default_rng(1)
    t = np.arange(60) / hz
    alpha = np.abs(np.cumsum(rng.normal(0.0, 0.2, t.size)))
    d = rng.uniform(0.05, 0.5, t.size)
    scaling = FeatureScaling.fit_episodes([(t, d, alpha, np.full(t.size, 0.1))])
    gs = reduced_from_raw(t, np.ones(t.size), d, alpha, scaling, np.full(t.size, 0.1))[:, 4]
    assert gs.max() == pytest.approx(1.0)


def test_a_refused_frame_leaves_the_extractor_as_it_was():
    # a frame without a point of interest was refused after the distances were already kept: the
    # same frame, mended, then divided by a zero time step
    extractor = FeatureExtractor(SCALING)
    bad = frame(0.0, touched=[0])
    with pytest.raises(ValueError, match="no point of interest 'screen'"):
        extractor.update(Observation(0.0, bad.touch, SENSORS, LEFT, RIGHT, HEAD, GAZE,
                                     {k: v for k, v in POIS.items() if k != "screen"}))
    (again,) = [extractor.update(frame(0.0, touched=[0]))]
    (fresh,) = features(frame(0.0, touched=[0]))
    np.testing.assert_array_equal(again.reduced, fresh.reduced)


@pytest.mark.parametrize("field", ["t", "hand_left", "touch"])
def test_a_number_too_large_for_a_float_is_refused_naming_the_field(field):
    big = 10 ** 400
    values = dict(t=0.0, touch=[0.0, 0.0, 0.0, 0.0], sensor_positions=SENSORS, hand_left=LEFT)
    values[field] = big if field == "t" else [big] * len(np.atleast_1d(values[field]))
    with pytest.raises(ValueError, match=f"Observation.{field}"):
        Observation(**values)


def test_a_head_outside_the_image_is_unknown_when_the_image_size_is_given():
    # (5000, 5000) with the gaze 10 px off it: every point of interest in one direction, alpha' 0,
    # "looking at the task", on a valid frame
    far = dict(head=(5000.0, 5000.0), gaze=(4990.0, 4990.0))
    (unbounded,) = features(frame(touched=[0], **far))
    assert unbounded.valid and unbounded.alpha < 0.01  # the pipeline alone cannot tell
    obs = frame(touched=[0], **far)
    (bounded,) = features(dataclasses.replace(obs, image_size_px=(424, 240)))
    assert not bounded.valid and np.isnan(bounded.alpha)
    (inside,) = features(dataclasses.replace(frame(touched=[0]), image_size_px=(424, 240)))
    assert inside.valid and inside.alpha == pytest.approx(ALPHA_LEFT)
    with pytest.raises(ValueError, match="image_size_px"):
        dataclasses.replace(obs, image_size_px=(0, 240))
