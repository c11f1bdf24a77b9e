"""From what perception reports (skeletons, gaze, touch, POIs) to one :class:`Observation`.

The simulated perception calls this, and so would a real robot's recordings: spurious
skeletons are dropped by their limb lengths and, when the touch sensors' positions are given,
by coming nowhere near the robot (1.2 m); the user is the most complete remaining one, and its
wrists are the hands (the user's left hand = BODY_25 ``left_wrist``).
"""
from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np

from .observation import LEFT_HAND_POI, NAN2, NAN3, RIGHT_HAND_POI, Observation
from .skeleton import Skeleton, SkeletonCheck, is_plausible, near_sensors


def select_user(skeletons: Sequence[Skeleton], check: SkeletonCheck | None = None,
                sensor_positions=None) -> Skeleton | None:
    """The plausible skeleton with the most detected keypoints (then the highest total score).
    With ``sensor_positions`` (same frame as the skeletons' points), a skeleton that comes
    nowhere near the robot (:func:`pipeline.skeleton.near_sensors`) is not the user."""
    valid = [s for s in skeletons if is_plausible(s, check)
             and (sensor_positions is None or near_sensors(s, sensor_positions, check))]
    if not valid:
        return None
    return max(valid, key=lambda s: (s.n_detected, s.total_score))


def build_observation(
    t: float,
    touch,
    sensor_positions,
    skeletons: Sequence[Skeleton],
    head_px=NAN2,
    gaze_px=NAN2,
    poi_px: Mapping[str, np.ndarray] | None = None,
    check: SkeletonCheck | None = None,
    image_size_px: tuple[float, float] | None = None,
) -> Observation:
    """One pipeline frame, the user picked among ``skeletons`` by :func:`select_user`.

    ``poi_px`` holds the scene's points of interest (tool, screen, ...); the hand POIs
    ``left_hand`` / ``right_hand`` are added from the user's wrist pixels (NaN when a wrist is
    not detected or there is no plausible skeleton, and then the 3D hand is NaN too).
    ``image_size_px``: the camera image's (width, height), if known: a head outside it is unknown.
    """
    user = select_user(skeletons, check, sensor_positions)
    return observation_for_user(t, touch, sensor_positions, user, head_px, gaze_px, poi_px, image_size_px)


def observation_for_user(
    t: float,
    touch,
    sensor_positions,
    user: Skeleton | None,
    head_px=NAN2,
    gaze_px=NAN2,
    poi_px: Mapping[str, np.ndarray] | None = None,
    image_size_px: tuple[float, float] | None = None,
) -> Observation:
    """:func:`build_observation` for a user already picked (None: no plausible skeleton).
    ``image_size_px``: the camera image's (width, height), if known (see :class:`Observation`)."""
    hands = {"left_wrist": NAN3, "right_wrist": NAN3}
    hand_px = {"left_wrist": NAN2, "right_wrist": NAN2}
    if user is not None:
        for wrist in hands:
            if user.detected(wrist):
                hands[wrist] = user.point(wrist)
                hand_px[wrist] = user.pixel(wrist)
    pois = dict(poi_px or {})
    pois[LEFT_HAND_POI] = hand_px["left_wrist"]
    pois[RIGHT_HAND_POI] = hand_px["right_wrist"]
    return Observation(
        t=t,
        touch=touch,
        sensor_positions=sensor_positions,
        hand_left=hands["left_wrist"],
        hand_right=hands["right_wrist"],
        head_px=head_px,
        gaze_px=gaze_px,
        poi_px=pois,
        image_size_px=image_size_px,
    )
