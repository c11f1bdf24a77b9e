"""Skeleton plausibility (limb lengths) and building the observation from perception."""
from __future__ import annotations

import numpy as np
import pytest

from pipeline.perception_input import build_observation, select_user
from pipeline.skeleton import BODY_25, KEYPOINT_INDEX, Skeleton, is_plausible, limb_lengths

# A standing adult (1.75 m), world frame z up, facing +x: joint centres in metres.
ADULT_POINTS = {
    "nose": (0.10, 0.0, 1.62), "neck": (0.0, 0.0, 1.45),
    "right_shoulder": (0.0, -0.19, 1.42), "right_elbow": (0.0, -0.22, 1.12), "right_wrist": (0.05, -0.22, 0.87),
    "left_shoulder": (0.0, 0.19, 1.42), "left_elbow": (0.0, 0.22, 1.12), "left_wrist": (0.05, 0.22, 0.87),
    "mid_hip": (0.0, 0.0, 0.95), "right_hip": (0.0, -0.10, 0.95), "right_knee": (0.0, -0.10, 0.50),
    "right_ankle": (0.0, -0.10, 0.08), "left_hip": (0.0, 0.10, 0.95), "left_knee": (0.0, 0.10, 0.50),
    "left_ankle": (0.0, 0.10, 0.08), "right_eye": (0.09, -0.03, 1.66), "left_eye": (0.09, 0.03, 1.66),
    "right_ear": (0.0, -0.07, 1.63), "left_ear": (0.0, 0.07, 1.63), "left_big_toe": (0.15, 0.12, 0.0),
    "left_small_toe": (0.13, 0.16, 0.0), "left_heel": (-0.05, 0.10, 0.0), "right_big_toe": (0.15, -0.12, 0.0),
    "right_small_toe": (0.13, -0.16, 0.0), "right_heel": (-0.05, -0.10, 0.0),
}
UPPER_BODY = ("neck", "nose", "right_shoulder", "right_elbow", "right_wrist", "left_shoulder",
              "left_elbow", "left_wrist", "mid_hip", "right_hip", "left_hip")


def to_pixels(points: np.ndarray) -> np.ndarray:
    return np.column_stack([160.0 + 300.0 * points[:, 1], 240.0 - 150.0 * points[:, 2]])


def skeleton(scale=1.0, offset=(0.8, -0.4, 0.0), detected=BODY_25, score=0.8, moved=None) -> Skeleton:
    points = np.array([ADULT_POINTS[name] for name in BODY_25]) * scale + np.asarray(offset)
    for name, delta in (moved or {}).items():
        points[KEYPOINT_INDEX[name]] += delta
    pixels = to_pixels(points)
    mask = np.array([name in detected for name in BODY_25])
    points[~mask] = np.nan
    pixels[~mask] = np.nan
    return Skeleton(pixels, points, np.where(mask, score, 0.0))


def test_full_size_adult_is_plausible():
    adult = skeleton()
    lengths = limb_lengths(adult)
    assert len(lengths) == 11
    assert lengths["right_forearm"] == pytest.approx(np.hypot(0.05, 0.25))
    assert is_plausible(adult)
    assert is_plausible(skeleton(detected=UPPER_BODY))  # legs hidden by the table


@pytest.mark.parametrize("scale", [0.3, 0.5])
def test_mini_and_child_size_skeletons_are_dropped(scale):
    assert not is_plausible(skeleton(scale=scale))


def test_one_occluded_wrist_lifted_onto_the_robot_keeps_the_user():
    # A reaching wrist hidden under the arm, lifted 0.64 m onto its surface (the paper's jump).
    jumped = skeleton(moved={"left_wrist": (0.3, 0.0, 0.64)})
    assert limb_lengths(jumped)["left_forearm"] > 0.45
    assert is_plausible(jumped)


def test_an_elbow_lifted_onto_the_upper_arm_keeps_a_user_seen_from_above():
    # The elbow's pixel shows the upper arm in front of it: the point lands 0.3 m nearer the
    # camera, so both limbs through the elbow read wrong (4 of the 6 measured limbs right).
    lifted = skeleton(detected=UPPER_BODY[:8], moved={"right_elbow": (-0.1, 0.0, 0.28)})
    lengths = limb_lengths(lifted)
    assert lengths["right_upper_arm"] < 0.18 and lengths["right_forearm"] > 0.45
    assert is_plausible(lifted)
    # ... but half a skeleton of centimetre limbs is no person
    assert not is_plausible(skeleton(scale=0.3, detected=UPPER_BODY))


def test_too_few_keypoints_is_not_a_person():
    assert not is_plausible(skeleton(detected=("neck", "mid_hip", "nose")))


def test_build_observation_takes_the_most_complete_plausible_skeleton():
    mini = skeleton(scale=0.3, offset=(1.5, 0.5, 1.0), score=0.95)  # all 25 keypoints, but tiny
    partial = skeleton(offset=(2.0, 0.0, 0.0), detected=UPPER_BODY)
    user = skeleton()
    assert select_user([mini, partial, user]) is user
    touch = np.zeros(3)
    sensors = np.zeros((3, 3))
    obs = build_observation(1.5, touch, sensors, [mini, partial, user], head_px=(10.0, 20.0),
                            gaze_px=(30.0, 40.0), poi_px={"screen": np.array([5.0, 6.0])})
    np.testing.assert_allclose(obs.hand_left, user.point("left_wrist"))
    np.testing.assert_allclose(obs.hand_right, user.point("right_wrist"))
    np.testing.assert_allclose(obs.poi_px["left_hand"], user.pixel("left_wrist"))
    np.testing.assert_allclose(obs.poi_px["right_hand"], user.pixel("right_wrist"))
    np.testing.assert_allclose(obs.poi_px["screen"], [5.0, 6.0])
    assert obs.t == 1.5 and tuple(obs.gaze_px) == (30.0, 40.0)


def test_build_observation_without_a_plausible_skeleton_has_no_hands():
    obs = build_observation(0.0, np.zeros(2), np.zeros((2, 3)), [skeleton(scale=0.3)],
                            poi_px={"tool_tip": (1.0, 2.0)})
    assert np.isnan(obs.hand_left).all() and np.isnan(obs.hand_right).all()
    assert np.isnan(obs.poi_px["left_hand"]).all() and np.isnan(obs.poi_px["right_hand"]).all()
    np.testing.assert_allclose(obs.poi_px["tool_tip"], [1.0, 2.0])


def test_undetected_wrist_gives_a_nan_hand():
    no_left = skeleton(detected=[n for n in BODY_25 if n != "left_wrist"])
    obs = build_observation(0.0, np.zeros(1), np.zeros((1, 3)), [no_left])
    assert np.isnan(obs.hand_left).all() and np.isfinite(obs.hand_right).all()


def test_a_skeleton_nowhere_near_the_robot_is_not_the_user():
    # Seen in seed 2's random episodes: the user's detection dropped for a frame and a false
    # skeleton far up the image, lifted onto the floor 3.5 m away, passed the limb test. Picked
    # as the user, its wrists made a touch "from 3.5 m" that set the data's distance scale.
    sensors = np.array([[0.6, -0.3, 0.9], [0.7, 0.3, 0.9], [np.nan, np.nan, np.nan]])
    lying = skeleton(offset=(3.5, -1.1, 0.0))
    assert is_plausible(lying)
    assert select_user([lying]) is lying                          # no sensors given: nothing rules it out
    assert select_user([lying], sensor_positions=sensors) is None
    obs = build_observation(6.4, np.array([1.0, 0.0, 0.0]), sensors, [lying])
    assert np.isnan(obs.hand_left).all() and np.isnan(obs.hand_right).all()
    # the user beside the robot, and one standing just within reach, are kept
    assert select_user([lying, skeleton()], sensor_positions=sensors) is not lying
    within = skeleton(offset=(1.75, -0.4, 0.0))                     # its hip 1.16 m from the nearest pad
    assert select_user([within], sensor_positions=sensors) is within
    assert select_user([skeleton(offset=(1.85, -0.4, 0.0))], sensor_positions=sensors) is None


def test_the_reach_check_leaves_bad_sensor_input_to_the_observation_to_name():
    user = skeleton()
    with pytest.raises(ValueError, match="Observation.sensor_positions"):
        build_observation(0.0, np.zeros(2), [[0.0, 0.0, 1.0], [0.0, 1.0]], [user])
    with pytest.raises(ValueError, match="Observation.sensor_positions"):
        build_observation(0.0, np.zeros(4), np.zeros((4, 2)), [user])
    # pads at positions the Observation reads as unknown rule nothing out, as no pads do
    assert select_user([user], sensor_positions=np.full((2, 3), 1e7)) is user
    assert select_user([user], sensor_positions=np.zeros((0, 3))) is user


class _AlwaysIntentional:
    def predict(self, X):
        return np.ones(len(X), dtype=int)


def test_a_touch_seen_only_by_a_skeleton_far_off_never_yields():
    # The user's detection drops while the pad reads a touch and a false skeleton lies 3.5 m away:
    # with a classifier that always says intentional, the frames are still refused (no user,
    # no hand) and the smoothed output stays unintentional; the real user makes them intentional.
    from pipeline.runtime import IntentionRecognizer

    sensors = np.array([[0.85, -0.6, 0.87], [0.6, 0.3, 0.9]])   # pad 0 under the user's right wrist
    pois = {"tool_tip": (200.0, 100.0), "screen": (100.0, 300.0), "workpiece": (0.0, 100.0)}
    look = dict(head_px=(100.0, 100.0), gaze_px=(200.0, 100.0), poi_px=pois)
    touch = np.array([1.0, 0.0])
    far = IntentionRecognizer(_AlwaysIntentional())
    for k in range(12):
        estimate = far.update(build_observation(0.25 * k, touch, sensors, [skeleton(offset=(3.5, -1.1, 0.0))], **look))
        assert not estimate.valid and not estimate.intentional and "hand distance" in estimate.problem
    near = IntentionRecognizer(_AlwaysIntentional())
    for k in range(12):
        estimate = near.update(build_observation(0.25 * k, touch, sensors, [skeleton()], **look))
    assert estimate.valid and estimate.intentional
