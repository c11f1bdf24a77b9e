"""A scripted person in the world: runs a :class:`~demo.script.Script` on an :class:`~demo.human.avatar.Avatar`.

    human = ScriptedHuman(world, script, build="female_p50")
    world.step(1000)                 # the human acts from the world's pre-step hook
    human.intent(world.t)            # ground truth, from the script alone
    human.interaction_force()        # (3,) N on the robot: grasp springs + body contacts

Every physics step the hook carries the body's weight, steers the pelvis and applies the
grasping hands' spring forces (:mod:`demo.human.hand_force`); every ``control_period_s`` it reads the
script and turns the running actions into targets: the pelvis pose, each palm (inverse
kinematics), the neck angles. Script times are the world's clock: create the human at t = 0.

A bump is force-controlled: the body closes in slowing down, then leans on while the contact
force is below the action's ``force_n`` and backs off above it (the avatar's soft contacts make
that a smooth push), so a bump presses with a known force through real contacts.

A reach to a robot link goes for the touch pad on that link that faces the person, and the palm
lands on it flat: a grasp there is what fires the pad, as on the real robot where the user's
hand covers the copper tape. All positions are world (m); times are the world's (s).
"""
from __future__ import annotations

import math
import re
import warnings
from dataclasses import dataclass

import numpy as np
import pybullet as p

from demo.human.avatar import HANDS, Avatar, AvatarConfig
from demo.human.avatar_ik import rotation_matrix
from demo.human.builds import BodyBuild
from demo.human.hand_force import GraspForce, GraspSpringConfig
from demo.script import (Bump, Grasp, Guide, LookAt, LookAway, Reach, Release, Script, StandAt,
                         WalkTo)

OWN_HANDS = {"left_hand": "left", "right_hand": "right"}
PAD_THICKNESS_M = 0.002  # the pads in urdf/baxter.urdf: 3 x 3 cm, 2 mm thick, frame on the link surface


@dataclass(frozen=True)
class HumanConfig:
    """How the scripted person moves (SI units)."""

    control_period_s: float = 0.02       # targets and IK at 50 Hz; forces every physics step
    head_speed_rad_s: float = 3.0        # head turns (a glance of ~1 rad takes ~0.35 s)
    turn_speed_rad_s: float = 1.5        # body yaw while walking
    walk_accel_m_s2: float = 1.0         # walking starts and stops this briskly
    step_length_m: float = 0.35          # leg swing phase advances pi per step
    gait_amplitude_rad: float = 0.35
    bump_speed_m_s: float = 0.3          # body speed moving in for a bump, far from the robot
    bump_contact_speed_m_s: float = 0.05 # ... and as it meets the robot (speed = gap x slowdown)
    bump_slowdown_per_s: float = 3.0
    grasp_reach_warn_m: float = 0.08     # a grasp farther than this from the palm is suspicious
    palm_gap_m: float = 0.0              # palm surface this far above a pad's face (its range: 5 mm)
    # look_away directions: (name, neck yaw, neck pitch) in rad, relative to the body
    look_away_angles: tuple[tuple[str, float, float], ...] = (
        ("left", 1.3, 0.1), ("right", -1.3, 0.1), ("up", 0.0, -0.6), ("down", 0.0, 0.95), ("back", 1.4, -0.2))
    grasp: GraspSpringConfig = GraspSpringConfig()


def trapezoid(distance: float, v_max: float, a_max: float, elapsed: float) -> float:
    """Distance covered after ``elapsed`` s by a start-stop move with bounded speed and
    acceleration (a triangle when the distance is too short to reach ``v_max``)."""
    if distance <= 0.0 or elapsed <= 0.0:
        return 0.0
    ramp_t = v_max / a_max
    if distance < v_max * ramp_t:  # never reaches full speed
        ramp_t = math.sqrt(distance / a_max)
        v_max = a_max * ramp_t
    cruise_t = distance / v_max - ramp_t
    if elapsed < ramp_t:
        return 0.5 * a_max * elapsed ** 2
    if elapsed < ramp_t + cruise_t:
        return 0.5 * a_max * ramp_t ** 2 + v_max * (elapsed - ramp_t)
    left = max(2 * ramp_t + cruise_t - elapsed, 0.0)
    return distance - 0.5 * a_max * left ** 2


def min_jerk(tau: float) -> float:
    """Minimum-jerk time scaling: 0 -> 1 with zero speed and acceleration at both ends."""
    tau = min(max(tau, 0.0), 1.0)
    return tau ** 3 * (10 - 15 * tau + 6 * tau ** 2)


@dataclass
class _Anchor:
    """Where a palm sits on a robot link, fixed in the link's frame: the palm centre, the outward
    normal of the surface under it, and the palm centre's height above that surface."""

    link: int
    local_point: np.ndarray
    local_normal: np.ndarray
    lift: float = 0.0

    @property
    def local_surface_point(self) -> np.ndarray:
        return self.local_point - self.local_normal * self.lift


class ScriptedHuman:
    """One avatar driven by one script inside a ``demo.cell.world.World``."""

    def __init__(self, world, script: Script, build: str | BodyBuild = "male_p50",
                 config: HumanConfig | None = None, avatar_config: AvatarConfig | None = None,
                 start_xy=(1.3, -0.6), start_yaw: float = math.pi):
        self.world, self.script = world, script
        self.config = config or HumanConfig()
        self.client = world.client
        self.robot = world.robot
        first_body = next((a for a in script.on_channel("body") if a.t <= 0.0), None)
        if isinstance(first_body, StandAt):
            start_xy, start_yaw = first_body.xy, first_body.yaw
        self.avatar = Avatar(self.client, build, avatar_config, xy=start_xy, yaw=start_yaw)
        self.avatar.collide_only_with([self.robot.body_id])
        self._pad_links = self._pads_by_link()
        self._check_targets()
        self._tick_every = max(1, int(round(self.config.control_period_s / world.dt)))
        self._steps = 0
        self._running: dict[str, object] = {}
        self._state: dict[str, dict] = {c: {} for c in ("body", "left", "right", "gaze")}
        self.grasps: dict[str, GraspForce] = {}
        self._anchors: dict[str, _Anchor] = {}
        self._base_xy = np.array(start_xy, dtype=float)
        self._base_yaw = float(start_yaw)
        self._gait_phase = 0.0
        self._head_cmd = np.array(self.avatar.head_angles_for(self._gaze_point_at_start()))
        self.avatar.set_head_angles(*self._head_cmd)
        self._reset_head_joints()
        self.contact_force = np.zeros(3)
        world.add_pre_step_hook(self._pre_step)

    # ------------------------------------------------------------------ public
    def intent(self, t: float) -> bool:
        """Ground truth: is the touch intentional at ``t``? (from the script, never observed)"""
        return self.script.intent(t)

    def grasp_force(self) -> np.ndarray:
        """(3,) N: the grasping hands' spring forces on the robot, last physics step."""
        total = np.zeros(3)
        for grasp in self.grasps.values():
            total += grasp.last_force
        return total

    def interaction_force(self) -> np.ndarray:
        """(3,) N the person exerts on the robot: grasp springs plus all body contacts."""
        return self.grasp_force() + self.contact_force


    def close(self) -> None:
        """Stop acting (the body stays in the world)."""
        self.world.remove_pre_step_hook(self._pre_step)

    # ------------------------------------------------------------------ per step
    def _pre_step(self, world) -> None:
        self.avatar.pre_step()
        for grasp in self.grasps.values():
            grasp.apply()
        if self._steps % self._tick_every == 0:
            self._tick(world.t, self._tick_every * world.dt)
        self._steps += 1

    def _tick(self, t: float, dt: float) -> None:
        self.contact_force = self.avatar.contact_force_on(self.robot.body_id)
        for channel in ("body", "left", "right", "gaze"):
            action = self.script.action_at(channel, t)
            if action is not self._running.get(channel):
                self._running[channel] = action
                self._state[channel] = {"t0": t}
                self._start(channel, action, t)
        self._drive_body(t, dt)
        for hand in HANDS:
            self._drive_hand(hand, t, dt)
        self._drive_gaze(t, dt)
        self.avatar.apply_motors()

    # ------------------------------------------------------------------ action starts
    def _start(self, channel: str, action, t: float) -> None:
        s = self._state[channel]
        if channel == "body":
            s["xy0"] = self._base_xy.copy()
            if isinstance(action, StandAt):
                self._base_xy, self._base_yaw = np.array(action.xy, dtype=float), action.yaw
                if t > 0.0:
                    self.avatar.reset_pose(action.xy, action.yaw)
            elif isinstance(action, Bump):
                s["push"] = self._bump_vector(action)
        elif channel in HANDS:
            s["palm0"] = self.avatar.palm_position(channel)
            if not isinstance(action, (Grasp, Guide)):  # anything else lets go
                self.grasps.pop(channel, None)
            if isinstance(action, Reach):
                self._anchors.pop(channel, None)
                if isinstance(action.target, str) and action.target not in self.world.pois \
                        and action.target not in OWN_HANDS:
                    self._anchors[channel] = self._pad_anchor(channel, action)
            elif isinstance(action, Grasp):
                self._start_grasp(channel, action)
            elif isinstance(action, Guide):
                grasp = self.grasps.get(channel)
                if grasp is None:
                    warnings.warn(f"t={t:.2f} s: guide({channel!r}) without a grasp; ignored")
                else:
                    # A new guiding motion starts from where the hand is, not from where a push
                    # before it was straining to go: a user who looks back at a stiff arm eases off.
                    grasp.goal = grasp.point_state()[0].copy()
                    grasp.goal_velocity = np.zeros(3)
                    s["goal0"] = grasp.goal.copy()
            elif isinstance(action, Release) or action is None:
                self._anchors.pop(channel, None)

    def _start_grasp(self, hand: str, action: Grasp) -> None:
        anchor = self._anchors.get(hand)
        link = None if action.link is None else self.robot.link_index(action.link)
        if anchor is None or (link is not None and anchor.link != link):
            anchor = self._closest_anchor(hand, link)
        palm = self.avatar.palm_position(hand)
        point, _ = self._anchor_world(anchor)
        distance = float(np.linalg.norm(point - palm))
        if distance > self.config.grasp_reach_warn_m + self.avatar.dims.hand_radius:
            warnings.warn(f"grasp({hand!r}): the palm is {distance:.2f} m from the robot; reach first")
        self._anchors[hand] = anchor
        # the force acts on the link's surface, below the palm
        self.grasps[hand] = GraspForce(self.client, self.robot.body_id, anchor.link, anchor.local_surface_point,
                                       self.config.grasp)

    # ------------------------------------------------------------------ drives
    def _drive_body(self, t: float, dt: float) -> None:
        action, s = self._running.get("body"), self._state["body"]
        previous_xy, previous_yaw = self._base_xy.copy(), self._base_yaw
        moving = False
        if isinstance(action, WalkTo):
            start, goal = s["xy0"], np.array(action.xy, dtype=float)
            distance = float(np.linalg.norm(goal - start))
            travelled = trapezoid(distance, action.speed, self.config.walk_accel_m_s2, t - s["t0"])
            self._base_xy = start + (goal - start) * (travelled / distance if distance > 1e-9 else 1.0)
            moving = travelled < distance - 1e-3
            self._gait_phase += math.pi * float(np.linalg.norm(self._base_xy - previous_xy)) / self.config.step_length_m
            if action.yaw is not None:
                error = _wrap(action.yaw - self._base_yaw)
                self._base_yaw += float(np.clip(error, -self.config.turn_speed_rad_s * dt,
                                                self.config.turn_speed_rad_s * dt))
        elif isinstance(action, Bump):
            elapsed = t - s["t0"]
            if elapsed < 0.6 * action.duration:
                self._base_xy = self._lean_in(action, s, dt)
            else:
                s.setdefault("xy_out", self._base_xy.copy())
                back = min_jerk((elapsed - 0.6 * action.duration) / (0.4 * action.duration))
                self._base_xy = s["xy_out"] + back * (s["xy0"] - s["xy_out"])
        self.avatar.set_base_target(self._base_xy, self._base_yaw, (self._base_xy - previous_xy) / dt,
                                    _wrap(self._base_yaw - previous_yaw) / dt)
        amplitude = self.config.gait_amplitude_rad if moving else 0.0
        self.avatar.set_gait(self._gait_phase if moving else 0.0, amplitude, apply=False)

    def _lean_in(self, action: Bump, s: dict, dt: float) -> np.ndarray:
        """Next pelvis target of a bump, pressing with about ``force_n``.

        Free: toward the robot, slowing down as the body nears it (speed = gap x slowdown, from
        ``bump_speed_m_s`` to ``bump_contact_speed_m_s``), so the contact starts gently. In
        contact: on at the contact speed while the push is below ``force_n``, back when above
        (the soft contact turns that into a force control). Never more than ``push_m`` past the
        first-contact distance.
        """
        c = self.config
        push = s["push"]
        total = float(np.linalg.norm(push))
        force = float(np.linalg.norm(self.contact_force))
        if force > 1.0:
            speed = c.bump_contact_speed_m_s * float(np.clip((action.force_n - force) / action.force_n, -1.0, 1.0))
        else:
            near = p.getClosestPoints(self.avatar.body_id, self.robot.body_id, 0.5, physicsClientId=self.client)
            pads = set(self.robot.pad_link_indices.tolist())
            gap = min((x[8] for x in near if x[4] not in pads), default=0.5)
            speed = float(np.clip(c.bump_slowdown_per_s * gap, c.bump_contact_speed_m_s, c.bump_speed_m_s))
        s["travel"] = float(np.clip(s.get("travel", 0.0) + speed * dt, 0.0, total))
        return s["xy0"] + push * (s["travel"] / max(total, 1e-9))

    def _drive_hand(self, hand: str, t: float, dt: float) -> None:
        action, s = self._running.get(hand), self._state[hand]
        normal = None
        if isinstance(action, Reach):
            goal, normal = self._reach_goal(hand, action)
            progress = min_jerk((t - s["t0"]) / action.duration)
            target = s["palm0"] + progress * (goal - s["palm0"])
        elif isinstance(action, (Grasp, Guide)) and hand in self.grasps:
            if isinstance(action, Guide):
                self._drive_goal(hand, action, t, dt)
            target, normal = self._palm_on_anchor(hand)
        elif isinstance(action, Release):
            progress = min_jerk((t - s["t0"]) / action.duration)
            target = s["palm0"] + progress * (self.avatar.rest_palm_position(hand) - s["palm0"])
        else:
            target = self.avatar.rest_palm_position(hand)
        short_by = self.avatar.set_palm_target(hand, target, surface_normal=normal, apply=False)
        reached = isinstance(action, Reach) and t >= s["t0"] + action.duration
        if reached and short_by > self.config.grasp_reach_warn_m / 2 and not s.get("warned"):
            s["warned"] = True
            warnings.warn(f"t={t:.2f} s: reach({hand!r}, {action.target!r}) is {short_by:.2f} m out of the arm's "
                          f"reach from where the person stands; stand closer")

    def _drive_goal(self, hand: str, action: Guide, t: float, dt: float) -> None:
        grasp, s = self.grasps[hand], self._state[hand]
        if "goal0" not in s:
            s["goal0"] = grasp.goal.copy()
        elapsed = t - s["t0"]
        if action.path is not None:
            waypoints = np.vstack([s["goal0"], np.asarray(action.path, dtype=float)])
            goal = _along_polyline(waypoints, min_jerk(elapsed / action.duration))
            ahead = _along_polyline(waypoints, min_jerk((elapsed + dt) / action.duration))
            grasp.goal, grasp.goal_velocity = goal, (ahead - goal) / dt
            return
        if elapsed >= action.duration:
            grasp.goal_velocity = np.zeros(3)
            return
        if action.velocity is not None:
            velocity = np.asarray(action.velocity, dtype=float)
        else:
            start = (self.world.pois.position("tool_tip") if "tool_tip" in self.world.pois
                     else grasp.point_state()[0])
            direction = self._resolve(action.toward) - start
            velocity = action.speed * direction / max(float(np.linalg.norm(direction)), 1e-9)
        grasp.goal = grasp.goal + velocity * dt
        grasp.goal_velocity = velocity

    def _drive_gaze(self, t: float, dt: float) -> None:
        action = self._running.get("gaze")
        if isinstance(action, LookAt):  # Glance included
            yaw, pitch = self.avatar.head_angles_for(self._resolve(action.target))
            desired = np.array([yaw + action.offset[0], pitch + action.offset[1]])
        elif isinstance(action, LookAway):
            desired = np.array(self._look_away_angles(action.direction))
        else:
            desired = np.zeros(2)
        step = self.config.head_speed_rad_s * dt
        error = desired - self._head_cmd
        norm = float(np.linalg.norm(error))
        self._head_cmd = desired if norm <= step else self._head_cmd + error * (step / norm)
        self.avatar.set_head_angles(*self._head_cmd, apply=False)

    # ------------------------------------------------------------------ geometry helpers
    def _palm_lift(self) -> float:
        """Palm centre above a pad's frame: the hand's radius plus the pad's thickness."""
        return self.avatar.dims.hand_radius + PAD_THICKNESS_M + self.config.palm_gap_m

    def _pads_by_link(self) -> dict[str, list[int]]:
        pads: dict[str, list[int]] = {}
        pattern = re.compile(r"^(.*)_\d+_sensor$")
        for name in self.robot.link_names():
            match = pattern.match(name)
            if match:
                pads.setdefault(match.group(1), []).append(self.robot.link_index(name))
        return pads

    def _link_frame(self, link: int) -> tuple[np.ndarray, np.ndarray]:
        pos, orn = self.robot.link_pose(link)
        return pos, rotation_matrix(orn)

    def _anchor_world(self, anchor: _Anchor) -> tuple[np.ndarray, np.ndarray]:
        pos, rot = self._link_frame(anchor.link)
        return pos + rot @ anchor.local_point, rot @ anchor.local_normal

    def _pad_anchor(self, hand: str, action: Reach) -> _Anchor:
        """Where the palm goes on a robot link: over the pad that faces the person's shoulder."""
        link_name = action.target
        link = self.robot.link_index(link_name)
        shoulder = self.avatar.shoulder_position(hand)
        pads = self._pad_links.get(link_name, [])
        link_pos, link_rot = self._link_frame(link)
        if pads:
            best, best_score = None, -np.inf
            for pad in pads:
                pad_pos, pad_rot = self._link_frame(pad)
                toward = shoulder - pad_pos
                score = float(pad_rot[:, 2] @ toward / np.linalg.norm(toward))
                if score > best_score:
                    best, best_score = (pad_pos, pad_rot[:, 2]), score
            point, normal = best
            lift = self._palm_lift()
            point = point + normal * lift
        else:
            anchor = self._closest_anchor(hand, link)
            point, normal = self._anchor_world(anchor)
            lift = anchor.lift
        jitter = np.asarray(action.jitter)
        point = point + jitter - float(jitter @ normal) * normal  # slide along the surface only
        return _Anchor(link, link_rot.T @ (point - link_pos), link_rot.T @ normal, lift)

    def _closest_anchor(self, hand: str, link: int | None) -> _Anchor:
        """The robot surface point nearest the palm (on ``link``, or on any non-pad link)."""
        hand_link = self.avatar.link_index(f"{hand}_hand")
        kwargs = {} if link is None else {"linkIndexA": link}
        points = p.getClosestPoints(self.robot.body_id, self.avatar.body_id, 2.0, linkIndexB=hand_link,
                                    physicsClientId=self.client, **kwargs)
        pads = set(self.robot.pad_link_indices.tolist())
        points = [c for c in points if c[3] not in pads and c[3] >= 0]
        if not points:
            raise ValueError(f"grasp({hand!r}): no robot link within 2 m of the hand")
        nearest = min(points, key=lambda c: c[8])
        robot_link = int(nearest[3])
        outward = -np.asarray(nearest[7])  # contactNormalOnB points from the hand toward the robot
        lift = self.avatar.dims.hand_radius + self.config.palm_gap_m
        point = np.asarray(nearest[5]) + outward * lift
        pos, rot = self._link_frame(robot_link)
        return _Anchor(robot_link, rot.T @ (point - pos), rot.T @ outward, lift)

    def _palm_on_anchor(self, hand: str) -> tuple[np.ndarray, np.ndarray]:
        return self._anchor_world(self._anchors[hand])

    def _reach_goal(self, hand: str, action: Reach) -> tuple[np.ndarray, np.ndarray | None]:
        anchor = self._anchors.get(hand)
        if anchor is not None:
            return self._anchor_world(anchor)
        return self._resolve(action.target) + np.asarray(action.jitter), None

    def _bump_vector(self, action: Bump) -> np.ndarray:
        """Horizontal pelvis displacement that presses ``part`` ``push_m`` into the robot link,
        aimed at the link's touch pad nearest to the part (a bump elsewhere fires no pad)."""
        part = self.avatar.link_index(action.part)
        candidates = self._pad_links.get(action.robot_link) or [self.robot.link_index(action.robot_link)]

        def gap(link: int) -> float:
            found = p.getClosestPoints(self.avatar.body_id, self.robot.body_id, 5.0, linkIndexA=part,
                                       linkIndexB=link, physicsClientId=self.client)
            return min((c[8] for c in found), default=np.inf)

        link = min(candidates, key=gap)
        points = p.getClosestPoints(self.avatar.body_id, self.robot.body_id, 5.0, linkIndexA=part,
                                    linkIndexB=link, physicsClientId=self.client)
        if not points:
            raise ValueError(f"bump: no closest points between {action.part!r} and {action.robot_link!r}")
        nearest = min(points, key=lambda c: c[8])
        toward = np.asarray(nearest[6]) - np.asarray(nearest[5])
        toward[2] = 0.0
        norm = float(np.linalg.norm(toward))
        if norm < 1e-6:  # already touching: push along the contact normal
            toward = -np.asarray(nearest[7]) * np.array([1.0, 1.0, 0.0])
            norm = float(np.linalg.norm(toward)) or 1.0
        return toward[:2] / norm * (max(nearest[8], 0.0) + action.push_m)

    def _resolve(self, target) -> np.ndarray:
        """World position of a target name or point."""
        if not isinstance(target, str):
            return np.asarray(target, dtype=float)
        if target in OWN_HANDS:
            return self.avatar.palm_position(OWN_HANDS[target])
        if target in self.world.pois:
            return self.world.pois.position(target)
        return self.robot.link_position(target)

    def _look_away_angles(self, direction) -> tuple[float, float]:
        if isinstance(direction, str):
            for name, yaw, pitch in self.config.look_away_angles:
                if name == direction:
                    return yaw, pitch
            raise ValueError(f"unknown look_away direction {direction!r}")
        return float(direction), 0.0

    def _gaze_point_at_start(self) -> np.ndarray:
        target = self.script.gaze_target(0.0)
        if target is None:
            pos, rot = self.avatar.base_pose()
            return self.avatar.eyes_position() + rot[:, 0]
        return self._resolve(target)

    def _reset_head_joints(self) -> None:
        for name, angle in zip(("neck", "head"), self._head_cmd):
            p.resetJointState(self.avatar.body_id, self.avatar.link_index(name), float(angle), 0.0,
                              physicsClientId=self.client)

    def _check_targets(self) -> None:
        """Fail early, naming the action, when a target name means nothing in this world."""
        for action in self.script.actions:
            names = []
            if isinstance(action, (Reach, LookAt)) and isinstance(action.target, str):
                names.append(action.target)
            if isinstance(action, Guide) and action.toward is not None:
                names.append(action.toward)
            if isinstance(action, Grasp) and action.link is not None:
                names.append(action.link)
            if isinstance(action, Bump):
                names.append(action.robot_link)
                self.avatar.link_index(action.part)
            for name in names:
                if name in OWN_HANDS or name in self.world.pois:
                    continue
                try:
                    self.robot.link_index(name)
                except KeyError:
                    raise ValueError(
                        f"script action {type(action).__name__} at t={action.t} s: {name!r} is neither a point "
                        f"of interest {self.world.pois.names() + list(OWN_HANDS)} nor a robot link") from None


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2 * math.pi) - math.pi


def _along_polyline(points: np.ndarray, fraction: float) -> np.ndarray:
    """The point at ``fraction`` (0..1) of a polyline's length."""
    segments = np.linalg.norm(np.diff(points, axis=0), axis=1)
    total = float(segments.sum())
    if total < 1e-12:
        return points[-1].copy()
    distance = min(max(fraction, 0.0), 1.0) * total
    for k, length in enumerate(segments):
        if distance <= length or k == len(segments) - 1:
            u = 0.0 if length < 1e-12 else min(distance / length, 1.0)
            return points[k] + u * (points[k + 1] - points[k])
        distance -= length
    return points[-1].copy()
