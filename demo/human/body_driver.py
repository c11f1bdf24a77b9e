"""The scripted person's body: standing, walking and bumping, through the pelvis (the avatar's base).

A bump is force-controlled: the body closes in slowing down, then leans on while the contact
force is below the action's ``force_n`` and backs off above it (the avatar's soft contacts make
that a smooth push), so a bump presses with a known force through real contacts. A bump with an
arm part (:mod:`demo.human.body_parts`) first asks the free arm to hold the part out at the
pad's height, and moves in once it does.

On top of the planned pose the person steps closer while a hand's goal on the robot is beyond
the arm's reach (``Coupling.step_in``, the hands' requests), and back once no hand needs it.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np
import pybullet as p

from demo.human.avatar_ik import rotation_matrix
from demo.human.body_parts import BodyPart, arm_posture, body_part
from demo.human.config import HumanConfig
from demo.human.coupling import Coupling, ReachMiss
from demo.human.profiles import min_jerk, trapezoid, wrap_angle
from demo.script import Action, Bump, Script, StandAt, WalkTo


@dataclass
class BumpProgress:
    """What presses, where the lean starts, how far it has gone, and where it began to step back."""

    part: BodyPart
    origin: np.ndarray                      # planned pelvis xy the lean starts from
    push: np.ndarray | None = None          # planned horizontal pelvis displacement (m); None: not yet
    leaned_m: float = 0.0                   # how far along ``push`` the pelvis has gone
    backing_from_xy: np.ndarray | None = None  # where the step back began
    peak_force_n: float = 0.0               # the largest contact force while pressing
    met_link: bool = False                  # the press came within a pad's reach on the link it names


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

    def __init__(self, avatar, robot, config: HumanConfig, coupling: Coupling, xy, yaw: float):
        self.avatar, self.robot, self.config = avatar, robot, config
        self.action: Action | None = None
        self.xy = np.array(xy, dtype=float)  # the planned pelvis pose (world m, rad)
        self.yaw = float(yaw)
        self.step = np.zeros(2)  # where the person stands off the plan to reach the robot (world xy, m)
        self.contact_force = np.zeros(3)  # (3,) N the body presses on the robot, last control tick
        self._coupling = coupling
        self._start = BodyActionStart(0.0, self.xy.copy())
        self._gait_phase = 0.0
        self._starts = {StandAt: self._stand, Bump: self._plan_bump}
        self._moves = {WalkTo: self._walk, Bump: self._lean}

    def target_names(self, action: Action) -> list[str]:
        if isinstance(action, Bump):
            body_part(action.part, self.avatar.link_names)  # fails early on an unknown body part
            return [action.robot_link]
        return []

    def feel_contacts(self) -> None:
        self.contact_force = self.avatar.contact_force_on(self.robot.body_id)

    def start(self, action: Action | None, t: float) -> None:
        self.action = action
        self._start = BodyActionStart(t, self.xy.copy())
        self._coupling.postures.clear()
        begin = self._starts.get(type(action))
        if begin:
            begin(action, t)

    def drive(self, t: float, dt: float) -> None:
        previous_xy, previous_yaw, previous_step = self.xy.copy(), self.yaw, self.step.copy()
        move = self._moves.get(type(self.action))
        moving = move(t, dt) if move else False
        self._step_in(dt)
        velocity = (self.xy + self.step - previous_xy - previous_step) / dt
        self.avatar.set_base_target(self.xy + self.step, self.yaw, velocity, wrap_angle(self.yaw - previous_yaw) / dt)
        amplitude = self.config.gait_amplitude_rad if moving else 0.0
        self.avatar.set_gait(self._gait_phase if moving else 0.0, amplitude, apply=False)

    def _step_in(self, dt: float) -> None:
        """Toward the stance the hands need (the largest request; none: back to the plan)."""
        c, requests = self.config, list(self._coupling.step_in.values())
        wanted = self.step + max(requests, key=lambda v: float(v @ v)) if requests else np.zeros(2)
        norm = float(np.linalg.norm(wanted))
        if norm > c.max_step_in_m:
            wanted *= c.max_step_in_m / norm
        error = wanted - self.step
        distance = float(np.linalg.norm(error))
        most = c.step_in_speed_m_s * dt
        self.step = wanted if distance <= most else self.step + error * (most / distance)

    # ------------------------------------------------------------------ action starts
    def _stand(self, stand: StandAt, t: float) -> None:
        self.xy, self.yaw = np.array(stand.xy, dtype=float), stand.yaw
        self.step = np.zeros(2)
        if t > 0.0:
            self.avatar.reset_pose(stand.xy, stand.yaw)

    def _plan_bump(self, bump: Bump, t: float) -> None:
        part = body_part(bump.part, self.avatar.link_names)
        self._start.bump = BumpProgress(part, self.xy.copy())
        if part.posture is None:
            self._start.bump.push = self._bump_vector(bump, part)
            return
        d = self.avatar.dims
        pad, normal = self._facing_pad(bump.robot_link, part.hand)
        base_pos, base_rot = self.avatar.base_pose()
        posture = arm_posture(part, self.avatar.arm_geometry(part.hand), pad[2] - base_pos[2],
                              d.torso_half_depth + d.forearm_radius)
        self._coupling.postures[part.hand] = posture
        # Standing too close, the arm would swing into the link on its way out: back off first,
        # so that the part ends up in front of the pad's face.
        radius = d.upper_arm_radius if part.posture == "elbow_out" else d.forearm_radius
        normal = np.array([normal[0], normal[1], 0.0]) / max(float(np.linalg.norm(normal[:2])), 1e-9)
        clear = float((base_pos + base_rot @ posture.part - pad) @ normal)
        self._start.bump.origin = self.xy + normal[:2] * max(0.0, radius + self.config.posture_clearance_m - clear)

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
        if progress.push is None:  # an arm part: aim once the arm holds it out
            if elapsed < self.config.arm_posture_s:
                back = min_jerk(elapsed / self.config.arm_posture_s)
                self.xy = self._start.xy + back * (progress.origin - self._start.xy)
                return False
            progress.push = self._bump_vector(bump, progress.part)
        if elapsed < bump.pressing_s:
            self.xy = self._lean_in(bump, dt)
            force = float(np.linalg.norm(self.contact_force))
            progress.peak_force_n = max(progress.peak_force_n, force)
            if force > 0.0 and not progress.met_link:
                progress.met_link = self._near_a_pad_of(bump.robot_link)
            return False
        if progress.backing_from_xy is None:
            progress.backing_from_xy = self.xy.copy()
            if progress.peak_force_n < 1.0:
                self._report_missed_bump(bump, t)
            elif not progress.met_link:
                self._report_bump_elsewhere(bump, t)
        if elapsed < bump.duration:  # back to where the lean started, the arm still held out
            back = min_jerk((elapsed - bump.pressing_s) / max(bump.duration - bump.pressing_s, 1e-9))
            self.xy = progress.backing_from_xy + back * (progress.origin - progress.backing_from_xy)
            return False
        # over: the arm hangs again, and the person steps back to where they stood
        self._coupling.postures.clear()
        back = min_jerk((elapsed - bump.duration) / self.config.arm_posture_s)
        self.xy = progress.origin + back * (self._start.xy - progress.origin)
        return False

    def _report_missed_bump(self, bump: Bump, t: float) -> None:
        """A bump that never touched the robot (the person stood too far): recorded as a miss, so
        the case's numbers are not taken for a bump's, and warned of."""
        gap = self._gap_to_robot()
        self._coupling.reach_misses.append(ReachMiss(t, "bump", bump.part, bump.robot_link, gap))
        if gap < 0.005:  # touching, but never pressing: "still -0 cm away" said otherwise
            warnings.warn(f"t={t:.2f} s: bump({bump.part!r}, {bump.robot_link!r}) only grazed the robot (peak "
                          f"{self._start.bump.peak_force_n:.1f} N); walk closer first")
            return
        warnings.warn(f"t={t:.2f} s: bump({bump.part!r}, {bump.robot_link!r}) never touched the robot (still "
                      f"{100 * gap:.0f} cm away when the press ended); walk closer first")

    def _near_a_pad_of(self, link: str) -> bool:
        """Is the body within a pad's sensing reach of one of ``link``'s pads (as the skin feels a
        body part: demo.cell.skin)? A link without pads counts when touched."""
        from demo.cell.skin import TouchSkinConfig

        reach = TouchSkinConfig().body_sensing_distance_m
        pads = [pad.link_index for pad in self.robot.pads_on(link)] or [self.robot.link_index(link)]
        return any(p.getClosestPoints(self.robot.body_id, self.avatar.body_id, reach, linkIndexA=pad,
                                      physicsClientId=self.robot.client) for pad in pads)

    def _report_bump_elsewhere(self, bump: Bump, t: float) -> None:
        """A bump that pressed the robot, but never came within reach of a pad of the link it names
        (another link was in the way): those pads read nothing, so the case's numbers are not a
        bump's on that link."""
        gap = self._gap_to_robot(self.robot.link_index(bump.robot_link))
        self._coupling.reach_misses.append(ReachMiss(t, "bump", bump.part, bump.robot_link, gap))
        warnings.warn(f"t={t:.2f} s: bump({bump.part!r}, {bump.robot_link!r}) pressed the robot (peak "
                      f"{self._start.bump.peak_force_n:.0f} N) but no pad of {bump.robot_link!r} felt it "
                      f"({100 * gap:.0f} cm away): another link was in the way; stand elsewhere")

    def _gap_to_robot(self, link: int | None = None) -> float:
        """How far the body is from the robot (or from its ``link``), m; 2 m or more reads 2."""
        where = {} if link is None else {"linkIndexB": link}
        near = p.getClosestPoints(self.avatar.body_id, self.robot.body_id, 2.0, physicsClientId=self.robot.client,
                                  **where)
        return max(0.0, min((x[8] for x in near), default=2.0))

    def _lean_in(self, bump: Bump, dt: float) -> np.ndarray:
        """Next pelvis target of a bump, pressing with about ``force_n``.

        Free: toward the robot, slowing down as the body nears it (speed = gap x slowdown, from
        ``bump_speed_m_s`` to ``bump_contact_speed_m_s``), so the contact starts gently. In
        contact: on while the push is below ``force_n``, back when above, at a speed proportional
        to the difference (at most the contact speed; the soft contact turns that into a force
        control). Never more than ``push_m`` past the first-contact distance.
        """
        c, progress = self.config, self._start.bump
        total = float(np.linalg.norm(progress.push))
        force = float(np.linalg.norm(self.contact_force))
        if force > 1.0:  # a fixed gain: a light press would chatter on the soft contact with a relative one
            speed = float(np.clip(c.bump_force_gain_m_s_per_n * (bump.force_n - force), -c.bump_contact_speed_m_s,
                                  c.bump_contact_speed_m_s))
        else:
            near = p.getClosestPoints(self.avatar.body_id, self.robot.body_id, 0.5, physicsClientId=self.robot.client)
            gap = min((x[8] for x in near if not self.robot.is_pad(x[4])), default=0.5)
            speed = float(np.clip(c.bump_slowdown_per_s * gap, c.bump_contact_speed_m_s, c.bump_speed_m_s))
        progress.leaned_m = float(np.clip(progress.leaned_m + speed * dt, 0.0, total))
        return progress.origin + progress.push * (progress.leaned_m / max(total, 1e-9))

    def _bump_vector(self, bump: Bump, part: BodyPart) -> np.ndarray:
        """Horizontal pelvis displacement that presses ``part`` ``push_m`` into the robot link,
        aimed at the link's touch pad nearest to the part, of those level with it if any (a bump
        elsewhere fires no pad)."""
        part_link = self.avatar.link_index(part.link)
        candidates = ([pad.link_index for pad in self.robot.pads_on(bump.robot_link)]
                      or [self.robot.link_index(bump.robot_link)])

        def closest(link: int) -> list:
            return p.getClosestPoints(self.avatar.body_id, self.robot.body_id, 5.0, linkIndexA=part_link,
                                      linkIndexB=link, physicsClientId=self.robot.client)

        def nearest(link: int):
            return min(closest(link), key=lambda c: c[8], default=None)

        def rank(link: int) -> tuple[bool, float]:
            # a pad level with the part first: a horizontal push closes that gap, not one above or below
            point = nearest(link)
            return (True, np.inf) if point is None else (abs(point[5][2] - point[6][2]) > 0.01, point[8])

        nearest = nearest(min(candidates, key=rank))
        if nearest is None:
            raise ValueError(f"bump: no closest points between {bump.part!r} and {bump.robot_link!r}")
        toward = np.asarray(nearest[6]) - np.asarray(nearest[5])
        toward[2] = 0.0
        norm = float(np.linalg.norm(toward))
        if norm < 1e-6:  # already touching: push along the contact normal
            toward = -np.asarray(nearest[7]) * np.array([1.0, 1.0, 0.0])
            norm = float(np.linalg.norm(toward)) or 1.0
        return toward[:2] / norm * (max(nearest[8], 0.0) + bump.push_m)

    def _facing_pad(self, robot_link: str, hand: str) -> tuple[np.ndarray, np.ndarray]:
        """World (position, outward normal) of the pad of ``robot_link`` that faces the shoulder of
        ``hand``'s arm (the link itself, facing the shoulder, when it has no pads)."""
        shoulder = self.avatar.shoulder_position(hand)
        pads = self.robot.pads_on(robot_link)
        if not pads:
            position = self.robot.link_position(robot_link)
            return position, (shoulder - position) / max(float(np.linalg.norm(shoulder - position)), 1e-9)

        def frame(pad) -> tuple[np.ndarray, np.ndarray]:
            position, orientation = self.robot.link_pose(pad.link_index)
            return np.asarray(position), rotation_matrix(orientation)[:, 2]

        def facing(pad) -> float:
            position, normal = frame(pad)
            return float(normal @ (shoulder - position) / np.linalg.norm(shoulder - position))

        return frame(max(pads, key=facing))
