"""The body parts a bump presses with, and how a free arm holds an arm part out to the pad.

A part is any avatar link (``torso``, ``pelvis`` for the hips, ``right_upper_arm``, ...) or one of
the arm's named places:

- ``right_elbow`` / ``left_elbow``: the upper arm's distal end, the cap of its capsule around the
  elbow joint (thicker than the forearm's, so it is what touches). The arm is raised sideways
  until the elbow is at the pad's height, the forearm forward and in, so that the elbow sticks
  out: the person presses side-on.
- ``right_forearm`` / ``left_forearm`` (also ``*_lower_arm``): the forearm held across the chest
  at the pad's height, as on a railing: the person presses facing the link.

Upper arms press as they hang (side-on), the torso and the pelvis as the person stands. An arm
takes its posture only while its hand is free (not reaching, holding, guiding or releasing).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from demo.human.avatar_ik import ArmGeometry
from demo.script import HANDS

ELBOW_RAISE_RAD = (math.radians(20.0), math.radians(110.0))  # upper arm from hanging, sideways
FOREARM_RAISE_MAX_RAD = math.radians(100.0)                  # upper arm from hanging, forward
FOREARM_IN_RAD = math.radians(35.0)   # elbow out: the forearm points this far in from straight ahead
CHEST_CLEARANCE_M = 0.03              # a forearm across the chest stays this far in front of it


@dataclass(frozen=True)
class BodyPart:
    """What presses in a bump: ``link`` (an avatar link), on the arm of ``hand`` held in
    ``posture`` ("elbow_out", "forearm_across") when it has one."""

    name: str
    link: str
    hand: str | None = None
    posture: str | None = None


@dataclass(frozen=True)
class ArmPosture:
    """A free arm's pose in the pelvis frame: the palm centre, where the elbow points, and the
    axis point of the part that presses (the elbow joint, the forearm's middle)."""

    palm: np.ndarray
    elbow_hint: np.ndarray
    part: np.ndarray


def body_part(name: str, link_names) -> BodyPart:
    """The part called ``name``: a named place on an arm, or an avatar link."""
    for hand in HANDS:
        if name == f"{hand}_elbow":
            return BodyPart(name, f"{hand}_upper_arm", hand, "elbow_out")
        if name in (f"{hand}_forearm", f"{hand}_lower_arm"):
            return BodyPart(name, f"{hand}_lower_arm", hand, "forearm_across")
    if name not in link_names:
        raise ValueError(f"bump: no body part {name!r}; parts: {list(link_names)} and "
                         f"{[f'{h}_{p}' for h in HANDS for p in ('elbow', 'forearm')]}")
    return BodyPart(name, name)


def arm_posture(part: BodyPart, arm: ArmGeometry, height: float, chest_depth: float) -> ArmPosture:
    """The pose that holds ``part`` at ``height`` (pelvis frame, m), as near as the shoulder allows;
    ``chest_depth``: how far in front of the shoulder a forearm's axis clears the chest.

    The elbow is placed first (the upper arm raised by the angle that puts it at that height),
    the palm a straight forearm's length from it, and the elbow hint points at the elbow, so the
    arm's inverse kinematics lands on exactly that pose.
    """
    shoulder, upper = arm.shoulder, arm.upper
    sign = 1.0 if arm.shoulder[1] > 0 else -1.0  # +1: the left arm
    lower = arm.forearm + arm.palm_reach
    drop = (shoulder[2] - height) / upper  # cos of the raise that puts the elbow at ``height``
    if part.posture == "elbow_out":
        low, high = ELBOW_RAISE_RAD
        raise_rad = math.acos(float(np.clip(drop, math.cos(high), math.cos(low))))
        elbow = shoulder + upper * np.array([0.0, sign * math.sin(raise_rad), -math.cos(raise_rad)])
        forearm = np.array([math.cos(FOREARM_IN_RAD), -sign * math.sin(FOREARM_IN_RAD), 0.0])
        part_point = elbow
    elif part.posture == "forearm_across":
        # far enough forward that the forearm clears the chest
        lowest = math.asin(min(1.0, (chest_depth + CHEST_CLEARANCE_M) / upper))
        raise_rad = math.acos(float(np.clip(drop, math.cos(FOREARM_RAISE_MAX_RAD), math.cos(lowest))))
        elbow = shoulder + upper * np.array([math.sin(raise_rad), 0.0, -math.cos(raise_rad)])
        forearm = np.array([0.0, -sign, 0.0])
        part_point = elbow + 0.5 * arm.forearm * forearm
    else:
        raise ValueError(f"body part {part.name!r} has no arm posture")
    return ArmPosture(elbow + lower * forearm, elbow - shoulder, part_point)
