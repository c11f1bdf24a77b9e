"""Where a palm lies on the robot: over the touch pad that faces the person, or on bare surface.

A hand that reaches for a robot link goes for the pad on it that faces the person's shoulder and
lands on it flat: a grasp there is what fires the pad, as on the real robot where the user's hand
covers the copper tape. An anchor is fixed in the link's frame, so it rides with the arm.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet as p

from demo.human.avatar_ik import rotation_matrix


@dataclass
class PalmAnchor:
    """Where a palm sits on a robot link, fixed in the link's frame: the palm centre, the outward
    normal of the surface under it, and the palm centre's height above that surface."""

    link: int
    local_point: np.ndarray
    local_normal: np.ndarray
    lift: float = 0.0

    @property
    def local_surface_point(self) -> np.ndarray:
        return self.local_point - self.local_normal * self.lift


class RobotSurface:
    """Finds palm anchors on the robot for one avatar; ``palm_gap_m`` leaves air under the palm."""

    def __init__(self, robot, avatar, palm_gap_m: float):
        self.robot, self.avatar, self.palm_gap_m = robot, avatar, palm_gap_m

    def world_pose(self, anchor: PalmAnchor) -> tuple[np.ndarray, np.ndarray]:
        """(palm centre, outward surface normal) of ``anchor`` in the world, now."""
        pos, rot = self._link_frame(anchor.link)
        return pos + rot @ anchor.local_point, rot @ anchor.local_normal

    def facing_pad(self, hand: str, link_name: str, jitter) -> PalmAnchor:
        """Where the palm goes on a robot link: over the pad that faces the person's shoulder
        (the nearest bare surface on a link without pads), moved by ``jitter`` along the surface."""
        link = self.robot.link_index(link_name)
        shoulder = self.avatar.shoulder_position(hand)
        pads = self.robot.pads_on(link_name)
        link_pos, link_rot = self._link_frame(link)
        if pads:
            best, best_score = None, -np.inf
            for pad in pads:
                pad_pos, pad_rot = self._link_frame(pad.link_index)
                toward = shoulder - pad_pos
                score = float(pad_rot[:, 2] @ toward / np.linalg.norm(toward))
                if score > best_score:
                    best, best_score = (pad, pad_pos, pad_rot[:, 2]), score
            pad, point, normal = best
            # the palm centre over the pad's frame: the hand's radius and the pad's thickness
            lift = self.avatar.dims.hand_radius + pad.thickness_m + self.palm_gap_m
            point = point + normal * lift
        else:
            anchor = self.nearest(hand, link)
            point, normal = self.world_pose(anchor)
            lift = anchor.lift
        jitter = np.asarray(jitter)
        point = point + jitter - float(jitter @ normal) * normal  # slide along the surface only
        return PalmAnchor(link, link_rot.T @ (point - link_pos), link_rot.T @ normal, lift)

    def nearest(self, hand: str, link: int | None) -> PalmAnchor:
        """The robot surface point nearest the palm (on ``link``, or on any non-pad link)."""
        hand_link = self.avatar.link_index(f"{hand}_hand")
        kwargs = {} if link is None else {"linkIndexA": link}
        points = p.getClosestPoints(self.robot.body_id, self.avatar.body_id, 2.0, linkIndexB=hand_link,
                                    physicsClientId=self.robot.client, **kwargs)
        points = [c for c in points if not self.robot.is_pad(c[3]) and c[3] >= 0]
        if not points:
            raise ValueError(f"grasp({hand!r}): no robot link within 2 m of the hand")
        nearest = min(points, key=lambda c: c[8])
        robot_link = int(nearest[3])
        outward = -np.asarray(nearest[7])  # contactNormalOnB points from the hand toward the robot
        lift = self.avatar.dims.hand_radius + self.palm_gap_m
        point = np.asarray(nearest[5]) + outward * lift
        pos, rot = self._link_frame(robot_link)
        return PalmAnchor(robot_link, rot.T @ (point - pos), rot.T @ outward, lift)

    def _link_frame(self, link: int) -> tuple[np.ndarray, np.ndarray]:
        pos, orn = self.robot.link_pose(link)
        return pos, rotation_matrix(orn)
