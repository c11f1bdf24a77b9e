"""One hand of the scripted person: reach, grasp, guide and release, by arm inverse kinematics.

A reach to a robot link lands the palm flat on the link's touch pad that faces the person
(:mod:`demo.human.palm_anchor`); a grasp holds the robot there with a spring force
(:mod:`demo.human.hand_force`), and a guide moves that spring's goal.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from demo.human.config import HumanConfig
from demo.human.hand_force import GraspForce
from demo.human.palm_anchor import PalmAnchor, RobotSurface
from demo.human.profiles import along_polyline, min_jerk
from demo.human.targets import Targets
from demo.script import Action, Grasp, Guide, Reach, Release

# The field of each hand action that names a target, checked against the world up front.
_TARGET_FIELD = {Reach: "target", Grasp: "link", Guide: "toward"}


@dataclass
class HandActionStart:
    """When the running hand action started and where the palm was then."""

    t: float
    palm: np.ndarray
    guide_goal: np.ndarray | None = None  # a guide: the grasp spring's goal when it began
    warned_out_of_reach: bool = False     # a reach: its warning is given once


class HandDriver:
    """Drives the palm of ``hand`` ("left" or "right") through that channel's actions.

    ``grasps`` maps a hand to its hold on the robot; the person shares it between both hands and
    applies the grasps' forces every physics step.
    """

    def __init__(self, hand: str, avatar, robot, surface: RobotSurface, targets: Targets,
                 grasps: dict[str, GraspForce], config: HumanConfig):
        self.hand = self.channel = hand
        self.avatar, self.robot, self.surface, self.targets = avatar, robot, surface, targets
        self.config = config
        self.action: Action | None = None
        self.anchor: PalmAnchor | None = None  # where the palm lies on the robot, if anywhere
        self._grasps = grasps
        self._start: HandActionStart | None = None
        self._starts = {Reach: self._start_reach, Grasp: self._start_grasp, Guide: self._start_guide,
                        Release: self._let_go, type(None): self._let_go}
        self._aims = {Reach: self._aim_reach, Grasp: self._aim_hold, Guide: self._aim_guide,
                      Release: self._aim_release}

    @property
    def grasp(self) -> GraspForce | None:
        return self._grasps.get(self.hand)

    def target_names(self, action: Action) -> list[str]:
        field = _TARGET_FIELD.get(type(action))
        name = getattr(action, field) if field else None
        return [name] if isinstance(name, str) else []

    def start(self, action: Action | None, t: float) -> None:
        self.action = action
        self._start = HandActionStart(t, self.avatar.palm_position(self.hand))
        self._starts[type(action)](action, t)

    def drive(self, t: float, dt: float) -> None:
        target, normal = self._aims.get(type(self.action), self._aim_rest)(t, dt)
        short_by = self.avatar.set_palm_target(self.hand, target, surface_normal=normal, apply=False)
        if isinstance(self.action, Reach):
            self._warn_if_out_of_reach(self.action, t, short_by)

    # ------------------------------------------------------------------ action starts
    def _let_go(self, action: Action | None, t: float) -> None:
        self._grasps.pop(self.hand, None)
        self.anchor = None

    def _start_reach(self, reach: Reach, t: float) -> None:
        self._let_go(reach, t)
        if self.targets.is_robot_link(reach.target):
            self.anchor = self.surface.facing_pad(self.hand, reach.target, reach.jitter)

    def _start_grasp(self, action: Grasp, t: float) -> None:
        anchor = self.anchor
        link = None if action.link is None else self.robot.link_index(action.link)
        if anchor is None or (link is not None and anchor.link != link):
            anchor = self.surface.nearest(self.hand, link)
        palm = self.avatar.palm_position(self.hand)
        point, _ = self.surface.world_pose(anchor)
        distance = float(np.linalg.norm(point - palm))
        if distance > self.config.grasp_reach_warn_m + self.avatar.dims.hand_radius:
            warnings.warn(f"grasp({self.hand!r}): the palm is {distance:.2f} m from the robot; reach first")
        self.anchor = anchor
        # the force acts on the link's surface, below the palm
        self._grasps[self.hand] = GraspForce(self.robot.client, self.robot.body_id, anchor.link,
                                             anchor.local_surface_point, self.config.grasp)

    def _start_guide(self, guide: Guide, t: float) -> None:
        grasp = self.grasp
        if grasp is None:
            warnings.warn(f"t={t:.2f} s: guide({self.hand!r}) without a grasp; ignored")
            return
        # A new guiding motion starts from where the hand is, not from where a push before it
        # was straining to go: a user who looks back at a stiff arm eases off.
        grasp.goal = grasp.point_state()[0].copy()
        grasp.goal_velocity = np.zeros(3)
        self._start.guide_goal = grasp.goal.copy()

    # ------------------------------------------------------------------ palm targets (world, normal)
    def _aim_rest(self, t: float, dt: float) -> tuple[np.ndarray, None]:
        return self.avatar.rest_palm_position(self.hand), None

    def _aim_reach(self, t: float, dt: float) -> tuple[np.ndarray, np.ndarray | None]:
        reach, start = self.action, self._start
        if self.anchor is not None:
            goal, normal = self.surface.world_pose(self.anchor)
        else:
            goal, normal = self.targets.position(reach.target) + np.asarray(reach.jitter), None
        progress = min_jerk((t - start.t) / reach.duration)
        return start.palm + progress * (goal - start.palm), normal

    def _aim_hold(self, t: float, dt: float) -> tuple[np.ndarray, np.ndarray | None]:
        if self.grasp is None:
            return self._aim_rest(t, dt)
        return self.surface.world_pose(self.anchor)

    def _aim_guide(self, t: float, dt: float) -> tuple[np.ndarray, np.ndarray | None]:
        if self.grasp is None:  # a guide without a grasp was ignored
            return self._aim_rest(t, dt)
        self._move_goal(self.action, self.grasp, t, dt)
        return self.surface.world_pose(self.anchor)

    def _aim_release(self, t: float, dt: float) -> tuple[np.ndarray, None]:
        start = self._start
        progress = min_jerk((t - start.t) / self.action.duration)
        return start.palm + progress * (self.avatar.rest_palm_position(self.hand) - start.palm), None

    # ------------------------------------------------------------------ helpers
    def _move_goal(self, guide: Guide, grasp: GraspForce, t: float, dt: float) -> None:
        """Where the grasp spring pulls the robot now: along the path, or at a velocity."""
        elapsed = t - self._start.t
        if guide.path is not None:
            waypoints = np.vstack([self._start.guide_goal, np.asarray(guide.path, dtype=float)])
            goal = along_polyline(waypoints, min_jerk(elapsed / guide.duration))
            ahead = along_polyline(waypoints, min_jerk((elapsed + dt) / guide.duration))
            grasp.goal, grasp.goal_velocity = goal, (ahead - goal) / dt
            return
        if elapsed >= guide.duration:
            grasp.goal_velocity = np.zeros(3)
            return
        if guide.velocity is not None:
            velocity = np.asarray(guide.velocity, dtype=float)
        else:
            pois = self.targets.pois
            start = pois.position("tool_tip") if "tool_tip" in pois else grasp.point_state()[0]
            direction = self.targets.position(guide.toward) - start
            velocity = guide.speed * direction / max(float(np.linalg.norm(direction)), 1e-9)
        grasp.goal = grasp.goal + velocity * dt
        grasp.goal_velocity = velocity

    def _warn_if_out_of_reach(self, reach: Reach, t: float, short_by: float) -> None:
        start = self._start
        reached = t >= start.t + reach.duration
        if reached and short_by > self.config.grasp_reach_warn_m / 2 and not start.warned_out_of_reach:
            start.warned_out_of_reach = True
            warnings.warn(f"t={t:.2f} s: reach({self.hand!r}, {reach.target!r}) is {short_by:.2f} m out of "
                          f"the arm's reach from where the person stands; stand closer")
