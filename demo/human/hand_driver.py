"""One hand of the scripted person: reach, grasp, guide and release, by arm inverse kinematics.

A reach to a robot link lands the palm flat on the link's touch pad that faces the person
(:mod:`demo.human.palm_anchor`); a grasp holds the robot there with a spring force
(:mod:`demo.human.hand_force`), and a guide moves that spring's goal. A release first loosens the
grip while the palm lifts off along the surface's normal, the hand still flat, then lowers the
arm: letting go never strikes the link.

While the hand reaches for, holds or lets go of a robot link, it tells the body how much closer
to step for the palm to get there (``Coupling.step_in``); a reach that still ends, or a grasp that
starts, farther than ``HumanConfig.reach_miss_m`` from its pad is recorded
(``Coupling.reach_misses``) and warned of. A free arm takes the posture a bump asks of it
(``Coupling.postures``).
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from demo.human.body_parts import ArmPosture
from demo.human.config import HumanConfig
from demo.human.coupling import Coupling, ReachMiss
from demo.human.hand_force import GraspForce
from demo.human.palm_anchor import PalmAnchor, RobotSurface
from demo.human.profiles import along_polyline, min_jerk
from demo.human.targets import Targets
from demo.script import Action, Grasp, Guide, Reach, Release

# The field of each hand action that names a target, checked against the world up front.
_TARGET_FIELD = {Reach: "target", Grasp: "link", Guide: "toward"}


class PalmAim(NamedTuple):
    """Where the palm goes now (world), the surface it lies on (outward normal) and where the
    elbow points (pelvis frame); None: wrist straight, elbow relaxed."""

    target: np.ndarray
    normal: np.ndarray | None = None
    elbow_hint: np.ndarray | None = None


@dataclass
class HandActionStart:
    """When the running hand action started and where the palm was then."""

    t: float
    palm: np.ndarray
    guide_goal: np.ndarray | None = None  # a guide: the grasp spring's goal when it began
    reach_checked: bool = False           # a reach: its end was checked against its pad
    lifted: PalmAim | None = None         # a release: where the palm was once lifted clear


@dataclass
class FreeArm:
    """The posture a free arm heads for (None: hanging), since when, and from where."""

    posture: ArmPosture | None
    since: float
    palm: np.ndarray


class HandDriver:
    """Drives the palm of ``hand`` ("left" or "right") through that channel's actions."""

    def __init__(self, hand: str, avatar, robot, surface: RobotSurface, targets: Targets, coupling: Coupling,
                 config: HumanConfig):
        self.hand = self.channel = hand
        self.avatar, self.robot, self.surface, self.targets = avatar, robot, surface, targets
        self.config = config
        self.action: Action | None = None
        self.anchor: PalmAnchor | None = None  # where the palm lies on the robot, if anywhere
        self._coupling = coupling
        self._start: HandActionStart | None = None
        self._free = FreeArm(None, -math.inf, avatar.palm_position(hand))
        self._link_names = {robot.link_index(name): name for name in robot.link_names()}
        self._starts = {Reach: self._start_reach, Grasp: self._start_grasp, Guide: self._start_guide,
                        Release: self._start_release, type(None): self._let_go}
        self._aims = {Reach: self._aim_reach, Grasp: self._aim_hold, Guide: self._aim_guide,
                      Release: self._aim_release}

    @property
    def grasp(self) -> GraspForce | None:
        return self._coupling.grasps.get(self.hand)

    def target_names(self, action: Action) -> list[str]:
        field = _TARGET_FIELD.get(type(action))
        name = getattr(action, field) if field else None
        return [name] if isinstance(name, str) else []

    def start(self, action: Action | None, t: float) -> None:
        self.action = action
        self._start = HandActionStart(t, self.avatar.palm_position(self.hand))
        self._starts[type(action)](action, t)

    def drive(self, t: float, dt: float) -> None:
        aim = self._aims.get(type(self.action), self._aim_rest)(t, dt)
        short_by = self.avatar.set_palm_target(self.hand, aim.target, surface_normal=aim.normal, apply=False,
                                               elbow_hint=aim.elbow_hint)
        self._ask_to_step_in()
        if isinstance(self.action, Reach):
            self._check_reach_end(self.action, t, short_by)

    # ------------------------------------------------------------------ action starts
    def _let_go(self, action: Action | None = None, t: float = 0.0) -> None:
        self._coupling.grasps.pop(self.hand, None)
        self.anchor = None

    def _start_reach(self, reach: Reach, t: float) -> None:
        self._let_go()
        if self.targets.is_robot_link(reach.target):
            self.anchor = self.surface.facing_pad(self.hand, reach.target, reach.jitter)

    def _start_grasp(self, action: Grasp, t: float) -> None:
        anchor = self.anchor
        link = None if action.link is None else self.robot.link_index(action.link)
        if anchor is None or (link is not None and anchor.link != link):
            anchor = self.surface.nearest(self.hand, link)
        self.anchor = anchor
        self._report_miss(t, "grasp")
        # the force acts on the link's surface, below the palm
        self._coupling.grasps[self.hand] = GraspForce(self.robot.client, self.robot.body_id, anchor.link,
                                                      anchor.local_surface_point, self.config.grasp)

    def _start_guide(self, guide: Guide, t: float) -> None:
        grasp = self.grasp
        if grasp is None:
            warnings.warn(f"t={t:.2f} s: guide({self.hand!r}) without a grasp; ignored")
            return
        # A new guiding motion starts from where the hand is, not from where a push before it
        # was straining to go: a user who looks back at a stiff arm eases off.
        self._hold_still(grasp)
        self._start.guide_goal = grasp.goal.copy()

    def _start_release(self, release: Release, t: float) -> None:
        if self.grasp is not None:  # the hand stops pushing before it lets go
            self._hold_still(self.grasp)

    # ------------------------------------------------------------------ palm aims
    def _aim_rest(self, t: float, dt: float) -> PalmAim:
        """Hanging relaxed, or in the posture a bump asks for; moving between them smoothly."""
        posture = self._coupling.postures.get(self.hand)
        if posture is not self._free.posture:
            self._free = FreeArm(posture, t, self.avatar.palm_position(self.hand))
        if posture is None:
            goal, hint = self.avatar.rest_palm_position(self.hand), None
        else:
            base_pos, base_rot = self.avatar.base_pose()
            goal, hint = base_pos + base_rot @ posture.palm, posture.elbow_hint
        progress = min_jerk((t - self._free.since) / self.config.arm_posture_s)
        return PalmAim(self._free.palm + progress * (goal - self._free.palm), None, hint)

    def _aim_reach(self, t: float, dt: float) -> PalmAim:
        """Toward the target; onto a robot link, the last ``reach_approach_m`` along the
        surface's normal, as a hand lands on a surface: a straight line from the start would
        sweep the forearm across whatever lies beside the pad (the other arm's gripper, on a
        reach across the body) and stall there."""
        reach, start = self.action, self._start
        progress = min_jerk((t - start.t) / reach.duration)
        if self.anchor is None:
            goal = self.targets.position(reach.target) + np.asarray(reach.jitter)
            return PalmAim(start.palm + progress * (goal - start.palm))
        goal, normal = self.surface.world_pose(self.anchor)
        approach = self.config.reach_approach_m
        if float(np.linalg.norm(goal - start.palm)) <= 2 * approach:
            return PalmAim(start.palm + progress * (goal - start.palm), normal)
        return PalmAim(along_polyline(np.vstack([start.palm, goal + approach * normal, goal]), progress), normal)

    def _aim_hold(self, t: float, dt: float) -> PalmAim:
        if self.grasp is None:
            return self._aim_rest(t, dt)
        return PalmAim(*self.surface.world_pose(self.anchor))

    def _aim_guide(self, t: float, dt: float) -> PalmAim:
        if self.grasp is None:  # a guide without a grasp was ignored
            return self._aim_rest(t, dt)
        self._move_goal(self.action, self.grasp, t, dt)
        return PalmAim(*self.surface.world_pose(self.anchor))

    def _aim_release(self, t: float, dt: float) -> PalmAim:
        """Lift off along the surface's normal while the grip loosens, then lower the arm.

        The hand stays flat (the surface's normal) until the arm hangs: straightening the wrist
        on the link would swing the fingers into it.
        """
        release, start, c = self.action, self._start, self.config
        share = (t - start.t) / release.duration
        if share >= 1.0:
            return self._aim_rest(t, dt)
        if self.anchor is not None and share < c.release_lift_share:
            lift = min_jerk(share / c.release_lift_share)
            if self.grasp is not None:
                self.grasp.grip = 1.0 - lift
            point, normal = self.surface.world_pose(self.anchor)
            return PalmAim(point + normal * (lift * c.release_lift_m), normal)
        if self.anchor is not None:  # lifted clear: let go for good, lower the arm from there
            point, normal = self.surface.world_pose(self.anchor)
            start.lifted = PalmAim(point + normal * c.release_lift_m, normal)
            self._let_go()
        if start.lifted is None:  # nothing was held: straight down, as from any reach
            progress = min_jerk(share)
            return PalmAim(start.palm + progress * (self.avatar.rest_palm_position(self.hand) - start.palm))
        progress = min_jerk((share - c.release_lift_share) / (1.0 - c.release_lift_share))
        lifted = start.lifted.target
        return PalmAim(lifted + progress * (self.avatar.rest_palm_position(self.hand) - lifted), start.lifted.normal)

    # ------------------------------------------------------------------ helpers
    def _hold_still(self, grasp: GraspForce) -> None:
        grasp.goal = grasp.point_state()[0].copy()
        grasp.goal_velocity = np.zeros(3)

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

    def _ask_to_step_in(self) -> None:
        """While the palm reaches for, holds or lifts off a robot link, the body is told how much
        closer to step for the arm to get there (nothing, when it does from where it stands)."""
        if self.anchor is None:
            self._coupling.step_in.pop(self.hand, None)
            return
        point, normal = self.surface.world_pose(self.anchor)
        self._coupling.step_in[self.hand] = step_in(self.avatar, self.hand, point, normal, self.config)

    def _check_reach_end(self, reach: Reach, t: float, short_by: float) -> None:
        """Once the arm has settled after the reach (its motors lag the plan, more so at a low
        physics rate), is the palm where it should lie? (A grasp before that checks itself.)"""
        start = self._start
        if start.reach_checked or t < start.t + reach.duration + self.config.reach_settle_s:
            return
        start.reach_checked = True
        if self.anchor is not None:
            self._report_miss(t, "reach")
        elif short_by > self.config.grasp_reach_warn_m / 2:  # a point: the arm may be held out on purpose
            warnings.warn(f"t={t:.2f} s: reach({self.hand!r}, {reach.target!r}) is {short_by:.2f} m out of "
                          f"the arm's reach from where the person stands; stand closer")

    def _report_miss(self, t: float, kind: str) -> None:
        """Record and warn of a palm that is not where it should lie on the robot."""
        point, _ = self.surface.world_pose(self.anchor)
        miss = float(np.linalg.norm(self.avatar.palm_position(self.hand) - point))
        if miss <= self.config.reach_miss_m:
            return
        link = self._link_names[self.anchor.link]
        self._coupling.reach_misses.append(ReachMiss(t, kind, self.hand, link, miss))
        advice = "; reach first" if kind == "grasp" and miss > self.config.grasp_reach_warn_m else ""
        warnings.warn(f"t={t:.2f} s: {kind}({self.hand!r}) on {link!r}: the palm is {1000 * miss:.0f} mm from "
                      f"where it should lie on the pad{advice}")


def step_in(avatar, hand: str, point: np.ndarray, normal: np.ndarray, config: HumanConfig) -> np.ndarray:
    """How much farther (world xy, m) the pelvis should go from its planned pose for the palm to lie
    at ``point`` with the arm ``step_in_margin_m`` short of its full reach; zeros when it does
    already, or when stepping closer would not help (a goal too high, too low or too close)."""
    planned, _ = avatar.base_target
    toward = (point - avatar.shoulder_position(hand))[:2]
    toward /= max(float(np.linalg.norm(toward)), 1e-9)

    def short(shift: float) -> float:  # as if standing the margin farther back than ``shift``
        return avatar.palm_residual(hand, point, normal, planned + toward * (shift - config.step_in_margin_m))

    shift, left = 0.0, short(0.0)
    if left <= 1e-3:
        return np.zeros(2)
    for _ in range(8):  # each step closes most of what is left: the goal is not level with the shoulder
        shift += left
        left = short(shift)
        if left <= 1e-4:
            return toward * shift
    return np.zeros(2)
