"""What a script's targets mean in the cell: points of interest, robot links, the person's own palms."""
from __future__ import annotations

import numpy as np

from demo.script import Action

OWN_HANDS = {"left_hand": "left", "right_hand": "right"}


class Targets:
    """Resolves target names and points (world, m) for one avatar in one world."""

    def __init__(self, pois, robot, avatar):
        self.pois, self.robot, self.avatar = pois, robot, avatar

    def position(self, target) -> np.ndarray:
        """World position of a target name or point."""
        if not isinstance(target, str):
            return np.asarray(target, dtype=float)
        if target in OWN_HANDS:
            return self.avatar.palm_position(OWN_HANDS[target])
        if target in self.pois:
            return self.pois.position(target)
        return self.robot.link_position(target)

    def is_robot_link(self, target) -> bool:
        """True for a name that is neither a point of interest nor one of the person's palms."""
        return isinstance(target, str) and target not in self.pois and target not in OWN_HANDS

    def check(self, name: str, action: Action, link_only: bool = False) -> None:
        """Fail early, naming ``action``, when ``name`` means nothing in this world (``link_only``:
        unless it is a robot link: a grasp or a bump presses a link, not a point of interest)."""
        if link_only and not self.is_robot_link(name):
            raise ValueError(f"script action {type(action).__name__} at t={action.t} s: {name!r} is not a robot "
                             "link (a grasp or a bump needs one, e.g. 'right_wrist')")
        if not self.is_robot_link(name):
            return
        try:
            self.robot.link_index(name)
        except KeyError:
            raise ValueError(
                f"script action {type(action).__name__} at t={action.t} s: {name!r} is neither a point "
                f"of interest {self.pois.names() + list(OWN_HANDS)} nor a robot link") from None
