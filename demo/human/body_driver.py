"""The scripted person's body: standing, walking and bumping, through the pelvis (the avatar's base).

A bump is force-controlled: the body closes in slowing down, then leans on while the contact
force is below the action's ``force_n`` and backs off above it (the avatar's soft contacts make
that a smooth push), so a bump presses with a known force through real contacts.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pybullet as p

from demo.human.config import HumanConfig
from demo.human.profiles import min_jerk, trapezoid, wrap_angle
from demo.script import Action, Bump, Script, StandAt, WalkTo


@dataclass
class BumpProgress:
    """How far a bump has leaned in, and where it began to step back."""

    push: np.ndarray                        # planned horizontal pelvis displacement (m)
    leaned_m: float = 0.0                   # how far along ``push`` the pelvis has gone
    backing_from_xy: np.ndarray | None = None  # where the step back began


@dataclass
class BodyActionStart:
    """When the running body action started, where the pelvis was then; a bump's progress."""

    t: float
    xy: np.ndarray
    bump: BumpProgress | None = None


def starting_pose(script: Script, xy, yaw: float) -> tuple:
    """Where the person first stands: the script's opening ``stand_at``, else ``xy``/``yaw``."""
    first = next((a for a in script.on_channel("body") if a.t <= 0.0), None)
    return (first.xy, first.yaw) if isinstance(first, StandAt) else (xy, yaw)


class BodyDriver:
    """Plans the pelvis pose of the ``body`` channel's actions and feels the body's contacts."""

    channel = "body"

    def __init__(self, avatar, robot, config: HumanConfig, xy, yaw: float):
        self.avatar, self.robot, self.config = avatar, robot, config
        self.action: Action | None = None
        self.xy = np.array(xy, dtype=float)  # the planned pelvis pose (world m, rad)
        self.yaw = float(yaw)
        self.contact_force = np.zeros(3)  # (3,) N the body presses on the robot, last control tick
        self._start = BodyActionStart(0.0, self.xy.copy())
        self._gait_phase = 0.0
        self._starts = {StandAt: self._stand, Bump: self._plan_bump}
        self._moves = {WalkTo: self._walk, Bump: self._lean}

    def target_names(self, action: Action) -> list[str]:
        if isinstance(action, Bump):
            self.avatar.link_index(action.part)  # fails early on an unknown body part
            return [action.robot_link]
        return []

    def feel_contacts(self) -> None:
        self.contact_force = self.avatar.contact_force_on(self.robot.body_id)

    def start(self, action: Action | None, t: float) -> None:
        self.action = action
        self._start = BodyActionStart(t, self.xy.copy())
        begin = self._starts.get(type(action))
        if begin:
            begin(action, t)

    def drive(self, t: float, dt: float) -> None:
        previous_xy, previous_yaw = self.xy.copy(), self.yaw
        move = self._moves.get(type(self.action))
        moving = move(t, dt) if move else False
        self.avatar.set_base_target(self.xy, self.yaw, (self.xy - previous_xy) / dt,
                                    wrap_angle(self.yaw - previous_yaw) / dt)
        amplitude = self.config.gait_amplitude_rad if moving else 0.0
        self.avatar.set_gait(self._gait_phase if moving else 0.0, amplitude, apply=False)

    # ------------------------------------------------------------------ action starts
    def _stand(self, stand: StandAt, t: float) -> None:
        self.xy, self.yaw = np.array(stand.xy, dtype=float), stand.yaw
        if t > 0.0:
            self.avatar.reset_pose(stand.xy, stand.yaw)

    def _plan_bump(self, bump: Bump, t: float) -> None:
        self._start.bump = BumpProgress(self._bump_vector(bump))

    # ------------------------------------------------------------------ moves (True: legs swing)
    def _walk(self, t: float, dt: float) -> bool:
        walk, c = self.action, self.config
        start, goal = self._start.xy, np.array(walk.xy, dtype=float)
        distance = float(np.linalg.norm(goal - start))
        travelled = trapezoid(distance, walk.speed, c.walk_accel_m_s2, t - self._start.t)
        xy = start + (goal - start) * (travelled / distance if distance > 1e-9 else 1.0)
        self._gait_phase += math.pi * float(np.linalg.norm(xy - self.xy)) / c.step_length_m
        self.xy = xy
        if walk.yaw is not None:
            error = wrap_angle(walk.yaw - self.yaw)
            self.yaw += float(np.clip(error, -c.turn_speed_rad_s * dt, c.turn_speed_rad_s * dt))
        return travelled < distance - 1e-3

    def _lean(self, t: float, dt: float) -> bool:
        bump, progress = self.action, self._start.bump
        elapsed = t - self._start.t
        if elapsed < 0.6 * bump.duration:
            self.xy = self._lean_in(bump, dt)
        else:
            if progress.backing_from_xy is None:
                progress.backing_from_xy = self.xy.copy()
            back = min_jerk((elapsed - 0.6 * bump.duration) / (0.4 * bump.duration))
            self.xy = progress.backing_from_xy + back * (self._start.xy - progress.backing_from_xy)
        return False

    def _lean_in(self, bump: Bump, dt: float) -> np.ndarray:
        """Next pelvis target of a bump, pressing with about ``force_n``.

        Free: toward the robot, slowing down as the body nears it (speed = gap x slowdown, from
        ``bump_speed_m_s`` to ``bump_contact_speed_m_s``), so the contact starts gently. In
        contact: on at the contact speed while the push is below ``force_n``, back when above
        (the soft contact turns that into a force control). Never more than ``push_m`` past the
        first-contact distance.
        """
        c, progress = self.config, self._start.bump
        total = float(np.linalg.norm(progress.push))
        force = float(np.linalg.norm(self.contact_force))
        if force > 1.0:
            speed = c.bump_contact_speed_m_s * float(np.clip((bump.force_n - force) / bump.force_n, -1.0, 1.0))
        else:
            near = p.getClosestPoints(self.avatar.body_id, self.robot.body_id, 0.5, physicsClientId=self.robot.client)
            gap = min((x[8] for x in near if not self.robot.is_pad(x[4])), default=0.5)
            speed = float(np.clip(c.bump_slowdown_per_s * gap, c.bump_contact_speed_m_s, c.bump_speed_m_s))
        progress.leaned_m = float(np.clip(progress.leaned_m + speed * dt, 0.0, total))
        return self._start.xy + progress.push * (progress.leaned_m / max(total, 1e-9))

    def _bump_vector(self, bump: Bump) -> np.ndarray:
        """Horizontal pelvis displacement that presses ``part`` ``push_m`` into the robot link,
        aimed at the link's touch pad nearest to the part (a bump elsewhere fires no pad)."""
        part = self.avatar.link_index(bump.part)
        candidates = ([pad.link_index for pad in self.robot.pads_on(bump.robot_link)]
                      or [self.robot.link_index(bump.robot_link)])

        def closest(link: int) -> list:
            return p.getClosestPoints(self.avatar.body_id, self.robot.body_id, 5.0, linkIndexA=part,
                                      linkIndexB=link, physicsClientId=self.robot.client)

        def gap(link: int) -> float:
            return min((c[8] for c in closest(link)), default=np.inf)

        link = min(candidates, key=gap)
        points = closest(link)
        if not points:
            raise ValueError(f"bump: no closest points between {bump.part!r} and {bump.robot_link!r}")
        nearest = min(points, key=lambda c: c[8])
        toward = np.asarray(nearest[6]) - np.asarray(nearest[5])
        toward[2] = 0.0
        norm = float(np.linalg.norm(toward))
        if norm < 1e-6:  # already touching: push along the contact normal
            toward = -np.asarray(nearest[7]) * np.array([1.0, 1.0, 0.0])
            norm = float(np.linalg.norm(toward)) or 1.0
        return toward[:2] / norm * (max(nearest[8], 0.0) + bump.push_m)
