"""What the scripted person's drivers tell each other, and what the person keeps for the record.

The hands hold the robot (``grasps``) and ask the body to step closer when their goal on the robot
is beyond the arm's reach (``step_in``); the body, bumping with an arm part, asks the free arm for
a posture (``postures``); a reach or grasp that ends off its pad is recorded (``reach_misses``).
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from demo.human.body_parts import ArmPosture
from demo.human.hand_force import GraspForce


@dataclass(frozen=True)
class ReachMiss:
    """A reach that ended, or a grasp that started, ``miss_m`` from where the palm lies on the pad
    of ``robot_link`` (farther than ``HumanConfig.reach_miss_m``): that pad may never read a touch.
    A bump that never touched the robot is one too (``hand``: the body part; ``miss_m``: how far
    the body still was from the robot when the press ended)."""

    t: float
    kind: str          # "reach", "grasp" or "bump"
    hand: str
    robot_link: str
    miss_m: float

    def to_dict(self) -> dict:
        return asdict(self)


@dataclass
class Coupling:
    """Shared by one person's drivers (see the module docstring)."""

    grasps: dict[str, GraspForce] = field(default_factory=dict)   # hand -> its hold, in grasping order
    step_in: dict[str, np.ndarray] = field(default_factory=dict)  # hand -> pelvis shift (world xy, m) it needs
    postures: dict[str, ArmPosture] = field(default_factory=dict)  # hand -> the pose a bump wants its arm in
    reach_misses: list[ReachMiss] = field(default_factory=list)
