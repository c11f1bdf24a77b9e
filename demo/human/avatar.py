"""The human avatar: a capsule-and-box body in PyBullet and the drive of its joints.

The body (links, shapes, keypoint frames) is built in :mod:`demo.human.avatar_body`, sized by a
:class:`~demo.human.builds.BodyBuild`; the pelvis servo and the joint motors are in
:mod:`demo.human.avatar_drive`. :class:`Avatar` puts them together:

- The pelvis follows a planned pose with a capped force (:meth:`Avatar.set_base_target`,
  :meth:`Avatar.pre_step`), the body's weight carried: walking into the robot presses on it
  through real contacts, with at most that force, and the robot pushes back.
- Contacts with the avatar are soft (``contact_stiffness_n_per_m``, about that of clothed
  human tissue), so a bump builds up over centimetres instead of as a rigid-body impulse.
- Joints are position motors with force limits; the arms place the palm by closed-form inverse
  kinematics (:mod:`demo.human.avatar_ik`) and the head aims its line of sight (the head's +x axis).
- The avatar collides with the bodies given to :meth:`Avatar.collide_only_with` (the robot), so
  its hands and any other part fire the touch pads through real contacts.

This module knows nothing of scripts or worlds: :mod:`demo.human.person` drives it.
"""
from __future__ import annotations

import numpy as np
import pybullet as p

from demo.human.avatar_body import create_body, head_centre_local, keypoint_frames, link_specs
from demo.human.avatar_drive import AvatarConfig, JointMotors, PelvisServo
from demo.human.avatar_ik import (ArmGeometry, PalmSolution, axis_angle_matrix, head_angles_to_look_at,
                                  matrix_to_quaternion, quaternion_to_matrix, rotation_matrix, solve_palm)
from demo.human.builds import BodyBuild, BodyDimensions, get_build
from pipeline.skeleton import BODY_25

HANDS = ("left", "right")


class Avatar:
    """One human body in a PyBullet client, standing at ``xy`` and facing ``yaw`` (rad)."""

    def __init__(self, client: int, build: str | BodyBuild = "male_p50", config: AvatarConfig | None = None,
                 xy=(1.0, -0.6), yaw: float = 0.0):
        self.client = int(client)
        self.build = get_build(build)
        self.dims = BodyDimensions.from_build(self.build)
        self.config = config or AvatarConfig()
        specs = link_specs(self.dims)
        self.link_names = ["pelvis"] + [s.name for s in specs]
        # PyBullet numbers the base -1 and the links from 0 in creation order.
        self._index = {"pelvis": -1, **{s.name: i for i, s in enumerate(specs)}}
        self.body_id = create_body(self.client, self.dims, specs, self.config.contact_stiffness_n_per_m,
                                   self.config.contact_damping_n_s_per_m)
        self.mass = self.dims.total_mass
        frames = keypoint_frames(self.dims)
        self._keypoint_links = np.array([self._index[frames[k][0]] for k in BODY_25])
        self._keypoint_offsets = np.array([frames[k][1] for k in BODY_25], dtype=float)
        self._links_for_keypoints = sorted({int(i) for i in self._keypoint_links if i >= 0})

        self._pelvis = PelvisServo(self.client, self.body_id, self.mass,
                                   self.dims.hip_height + self.config.floor_clearance_m, self.config, xy, yaw)
        self._motors = JointMotors(self.client, self.body_id, self._index, self.config)
        self._forearm_dir = {h: np.array([1.0, 0.0, 0.0]) for h in HANDS}  # body frame, for the wrist
        self.reset_pose(xy, yaw)

    def collide_only_with(self, body_ids) -> None:
        """Disable collisions with every body in the client except ``body_ids`` (e.g. the robot).

        The floor, the table and the workpiece would otherwise catch the feet and the legs; the
        avatar is a puppet whose pelvis is carried, so it needs no floor.
        """
        keep = {int(b) for b in body_ids} | {self.body_id}
        n_links = p.getNumJoints(self.body_id, physicsClientId=self.client)
        for k in range(p.getNumBodies(physicsClientId=self.client)):
            other = p.getBodyUniqueId(k, physicsClientId=self.client)
            if other in keep:
                continue
            for other_link in range(-1, p.getNumJoints(other, physicsClientId=self.client)):
                for link in range(-1, n_links):
                    p.setCollisionFilterPair(self.body_id, other, link, other_link, 0, physicsClientId=self.client)

    # ------------------------------------------------------------------ names and state
    def link_index(self, name: str) -> int:
        try:
            return self._index[name]
        except KeyError:
            raise ValueError(f"avatar has no link {name!r}; links: {self.link_names}") from None

    def base_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """(position (3,), rotation matrix 3x3) of the pelvis frame in the world."""
        pos, orn = p.getBasePositionAndOrientation(self.body_id, physicsClientId=self.client)
        return np.array(pos), rotation_matrix(orn)

    def link_pose(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """(position, rotation matrix) of a link frame (the joint centre) in the world."""
        index = self.link_index(name)
        if index < 0:
            return self.base_pose()
        state = p.getLinkState(self.body_id, index, computeForwardKinematics=True, physicsClientId=self.client)
        return np.array(state[4]), rotation_matrix(state[5])

    def _palm_offset(self) -> np.ndarray:
        return np.array([0.0, 0.0, -0.45 * self.dims.hand])

    def palm_position(self, hand: str) -> np.ndarray:
        """World position of the palm centre (the point the arm's inverse kinematics places)."""
        pos, rot = self.link_pose(f"{_check_hand(hand)}_hand")
        return pos + rot @ self._palm_offset()

    def shoulder_position(self, hand: str) -> np.ndarray:
        return self.link_pose(f"{_check_hand(hand)}_upper_arm")[0]

    def eyes_position(self) -> np.ndarray:
        """World position of the midpoint between the eyes: the origin of the line of sight."""
        pos, rot = self.link_pose("head")
        return pos + rot @ self._eye_offset()

    def head_centre(self) -> np.ndarray:
        """World position of the head's centre (the gaze estimator's H)."""
        pos, rot = self.link_pose("head")
        return pos + rot @ np.array(head_centre_local(self.dims))

    def gaze_direction(self) -> np.ndarray:
        """Unit line of sight in the world: the head's +x axis (the eyes look straight ahead)."""
        return self.link_pose("head")[1][:, 0]

    def _eye_offset(self) -> np.ndarray:
        """Midpoint of the eyes in the head frame (as the BODY_25 eye keypoints)."""
        cx, _, cz = head_centre_local(self.dims)
        return np.array([cx + 0.85 * self.dims.head_radius, 0.0, cz + 0.1 * self.dims.head_radius])

    def keypoints_world(self) -> np.ndarray:
        """(25, 3) world positions of the BODY_25 keypoints, from one batched state query."""
        states = p.getLinkStates(self.body_id, self._links_for_keypoints, computeForwardKinematics=True,
                                 physicsClientId=self.client)
        base_pos, base_orn = p.getBasePositionAndOrientation(self.body_id, physicsClientId=self.client)
        positions = {-1: base_pos, **{i: s[4] for i, s in zip(self._links_for_keypoints, states)}}
        orientations = {-1: base_orn, **{i: s[5] for i, s in zip(self._links_for_keypoints, states)}}
        links = self._keypoint_links
        pos = np.array([positions[int(i)] for i in links])
        rot = quaternion_to_matrix(np.array([orientations[int(i)] for i in links]))
        return pos + np.einsum("nij,nj->ni", rot, self._keypoint_offsets)

    def reset_pose(self, xy, yaw: float) -> None:
        """Teleport to a standing pose at ``xy``/``yaw``, arms relaxed, head level."""
        self._pelvis.teleport(xy, yaw)
        self._motors.zero_hinges()
        for hand in HANDS:
            self.set_palm_target(hand, self.rest_palm_position(hand), apply=False)
        self._motors.snap_to_targets(("right_upper_arm", "right_hand", "left_upper_arm", "left_hand",
                                      "right_lower_arm", "left_lower_arm"))
        self.apply_motors()

    @property
    def base_target(self) -> tuple[np.ndarray, float]:
        """The pelvis's planned (xy, yaw) now."""
        return self._pelvis.target

    def set_base_target(self, xy, yaw: float, velocity_xy=(0.0, 0.0), yaw_rate: float = 0.0) -> None:
        """Where the pelvis should be now (and how fast that point moves): :meth:`pre_step`
        tracks it."""
        self._pelvis.set_target(xy, yaw, velocity_xy, yaw_rate)

    def pre_step(self) -> None:
        """Carry the body's weight and steer the pelvis; call before every physics step."""
        self._pelvis.pre_step()

    def rest_palm_position(self, hand: str) -> np.ndarray:
        """World position of the palm with the arm hanging relaxed, slightly bent."""
        sign = -1.0 if _check_hand(hand) == "right" else 1.0
        d = self.dims
        base_pos, base_rot = self.base_pose()
        shoulder = np.array([0.0, sign * d.shoulder_half_width, d.shoulder_height - d.hip_height])
        reach = d.upper_arm + d.forearm + 0.45 * d.hand
        local = shoulder + np.array([0.06 * reach, sign * 0.12 * reach, -0.95 * reach])
        return base_pos + base_rot @ local

    def set_palm_target(self, hand: str, target_world, surface_normal=None, apply: bool = True,
                        elbow_hint=None) -> float:
        """Place the palm at ``target_world`` by closed-form IK; returns the residual (m).

        Without ``surface_normal`` the wrist stays straight. With it (the outward normal of a
        surface the palm should lie on, world frame), the wrist bends so that the hand lies
        along the surface, in the direction the forearm points: fingers flat on the robot's
        link rather than poking into it. ``elbow_hint`` (pelvis frame) is where the elbow should
        point (default: down and out, a relaxed arm). The residual is how far the palm would
        stay from the target (0 when reachable).
        """
        side = _check_hand(hand)
        solution = self._solve_palm(side, target_world, surface_normal, elbow_hint, self.base_pose())
        if surface_normal is not None:
            self._forearm_dir[side] = solution.forearm_dir
        self._motors.set_rotation(f"{side}_upper_arm", matrix_to_quaternion(solution.shoulder))
        self._motors.set_rotation(f"{side}_hand", solution.wrist)
        self._motors.set_angle(f"{side}_lower_arm", solution.flexion)
        if apply:
            self.apply_motors()
        return solution.residual

    def palm_residual(self, hand: str, target_world, surface_normal=None, base_xy=None) -> float:
        """How far (m) the palm would stay from ``target_world`` with the pelvis at ``base_xy``
        (default: its planned pose), once there, changing nothing: may the person reach it?"""
        side = _check_hand(hand)
        planned_xy, yaw = self.base_target
        xy = planned_xy if base_xy is None else np.asarray(base_xy, dtype=float)
        base = (np.array([xy[0], xy[1], self.base_pose()[0][2]]), axis_angle_matrix((0.0, 0.0, 1.0), yaw))
        solution = self._solve_palm(side, target_world, surface_normal, None, base)
        for _ in range(3):  # the hand lies along the forearm's direction there, not the current one
            solution = self._solve_palm(side, target_world, surface_normal, None, base, solution.forearm_dir)
        return solution.residual

    def arm_geometry(self, hand: str) -> ArmGeometry:
        """The arm of ``hand`` in the pelvis frame (x forward, y left, z up)."""
        sign = -1.0 if _check_hand(hand) == "right" else 1.0
        d = self.dims
        return ArmGeometry(np.array([0.0, sign * d.shoulder_half_width, d.shoulder_height - d.hip_height]),
                           d.upper_arm, d.forearm, 0.45 * d.hand, self.config.max_elbow_flexion,
                           self.config.max_wrist_bend)

    def _solve_palm(self, side: str, target_world, surface_normal, elbow_hint, base,
                    forearm_dir=None) -> PalmSolution:
        base_pos, base_rot = base
        sign = -1.0 if side == "right" else 1.0
        target = base_rot.T @ (np.asarray(target_world, dtype=float) - base_pos)
        normal = None if surface_normal is None else base_rot.T @ np.asarray(surface_normal, dtype=float)
        hint = np.array([-0.3, sign * 0.5, -1.0]) if elbow_hint is None else np.asarray(elbow_hint, dtype=float)
        forearm_dir = self._forearm_dir[side] if forearm_dir is None else forearm_dir
        return solve_palm(self.arm_geometry(side), target, hint, normal, forearm_dir)

    def head_angles_for(self, point_world) -> tuple[float, float]:
        """Neck (yaw, pitch) that aim the line of sight at ``point_world`` (clamped to limits)."""
        base_pos, base_rot = self.base_pose()
        d = self.dims
        neck_axis = np.array([0.0, 0.0, d.neck_base_height - d.hip_height])
        target = base_rot.T @ (np.asarray(point_world, dtype=float) - base_pos) - neck_axis
        pitch_joint = np.array([0.0, 0.0, d.head_pitch_height - d.neck_base_height])
        return head_angles_to_look_at(target, pitch_joint, self._eye_offset(), self.config.neck_yaw_limits,
                                      self.config.neck_pitch_limits)

    def set_head_angles(self, yaw: float, pitch: float, apply: bool = True) -> None:
        self._motors.set_neck(yaw, pitch)
        if apply:
            self.apply_motors()

    def head_angles(self) -> tuple[float, float]:
        """Current (yaw, pitch) of the neck joints."""
        states = p.getJointStates(self.body_id, [self._index["neck"], self._index["head"]],
                                  physicsClientId=self.client)
        return float(states[0][0]), float(states[1][0])

    def set_gait(self, phase: float, amplitude: float, apply: bool = True) -> None:
        """Swing the legs: ``phase`` (rad) advances with the distance walked, ``amplitude`` in rad."""
        self._motors.set_gait(phase, amplitude)
        if apply:
            self.apply_motors()

    def apply_motors(self) -> None:
        """Send the current joint targets to the position motors."""
        self._motors.apply()

    # ------------------------------------------------------------------ contacts
    def contact_force_on(self, other_body: int) -> np.ndarray:
        """Total force (N, world, (3,)) the avatar exerts on ``other_body`` through contacts of the
        last physics step: normal forces plus both friction directions."""
        total = np.zeros(3)
        for c in p.getContactPoints(self.body_id, other_body, physicsClientId=self.client):
            # contact normal points from the second body (other) toward the first (the avatar)
            total -= np.asarray(c[7]) * c[9] + np.asarray(c[11]) * c[10] + np.asarray(c[13]) * c[12]
        return total


def _check_hand(hand: str) -> str:
    if hand not in HANDS:
        raise ValueError(f"hand must be 'left' or 'right', got {hand!r}")
    return hand
