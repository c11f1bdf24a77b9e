"""The human avatar: a capsule-and-box body in PyBullet and the drive of its joints.

Body: pelvis (the base), torso, neck, head, upper and lower arms, hands, thighs, shanks, feet,
sized by a :class:`~demo.human.builds.BodyBuild`. Joints: neck yaw and pitch (hinges), ball-joint
shoulders and wrists, hinge elbows, hips and knees (the legs swing when walking). Frames for
the OpenPose BODY_25 keypoints ride on the links.

How it moves:

- The pelvis follows a planned pose through a fixed constraint whose force is capped
  (``AvatarConfig.base_max_force_n``), steered one step ahead at a time so it approaches the
  plan without overshoot (:meth:`Avatar.pre_step`): walking into the robot presses on it
  through real contacts, with at most that force, and the robot pushes back.
- The body's weight is carried by one upward force on the pelvis each step (the avatar is a
  puppet that never falls), so the constraint's cap is the push force alone.
- Contacts with the avatar are soft (``contact_stiffness_n_per_m``, about that of clothed
  human tissue), so a bump builds up over centimetres instead of as a rigid-body impulse.
- Joints are position motors with force limits; the arms place the palm by closed-form inverse
  kinematics (:mod:`demo.human.avatar_ik`) and the head aims its line of sight (the head's +x axis).
- The avatar collides with the bodies given to :meth:`Avatar.collide_only_with` (the robot), so
  its hands and any other part fire the touch pads through real contacts.

This module knows nothing of scripts or worlds: :mod:`demo.human.person` drives it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pybullet as p

from demo.human.avatar_ik import (axis_angle_matrix, cross, head_angles_to_look_at, matrix_to_quaternion,
                            quaternion_to_matrix, rotation_matrix, solve_arm)
from demo.human.builds import BodyBuild, BodyDimensions, get_build
from pipeline.skeleton import BODY_25

HANDS = ("left", "right")
GRAVITY_M_S2 = 9.81

SKIN = (0.87, 0.70, 0.58, 1.0)
SHIRT = (0.20, 0.45, 0.70, 1.0)
TROUSERS = (0.22, 0.22, 0.28, 1.0)
SHOES = (0.10, 0.08, 0.06, 1.0)
NOSE = (0.80, 0.58, 0.47, 1.0)
EYES = (0.10, 0.10, 0.12, 1.0)


@dataclass(frozen=True)
class AvatarConfig:
    """How the avatar's body is driven (forces in N, torques in N m, angles in rad)."""

    base_max_force_n: float = 400.0      # cap of the pelvis constraint: enough to walk, not to crush
    base_tracking_gain_per_s: float = 10.0  # pelvis approach rate to its planned pose (1/s)
    base_constraint_erp: float = 0.2     # PyBullet's error reduction of multibody constraints
    contact_stiffness_n_per_m: float = 8.0e3
    contact_damping_n_s_per_m: float = 3.0e2
    shoulder_max_torque_nm: float = 60.0
    elbow_max_torque_nm: float = 40.0
    wrist_max_torque_nm: float = 10.0
    neck_max_torque_nm: float = 20.0
    leg_max_torque_nm: float = 150.0
    motor_position_gain: float = 0.3     # PyBullet position-motor gain (unitless, 0..1): arms, neck
    leg_position_gain: float = 0.03      # the heavy legs limit-cycle at the arms' gain
    neck_yaw_limits: tuple[float, float] = (-1.40, 1.40)
    neck_pitch_limits: tuple[float, float] = (-0.70, 1.25)   # positive looks down (neck and eyes)
    max_elbow_flexion: float = 2.5
    max_wrist_bend: float = 1.2
    floor_clearance_m: float = 0.005     # soles float this much above z = 0


@dataclass(frozen=True)
class _LinkSpec:
    name: str
    parent: str           # "pelvis" is the base
    joint: int            # p.JOINT_*
    axis: tuple[float, float, float]
    origin: tuple[float, float, float]   # joint position in the parent link's frame
    mass: float
    shape: tuple          # ("capsule", radius, length, centre) | ("box", half_extents, centre)
    colour: tuple


def _head_centre_local(d: BodyDimensions) -> tuple[float, float, float]:
    """Centre of the head in the head link's frame (the neck pitch axis): up and a bit forward."""
    return (0.01 * d.stature, 0.0, d.head_centre_height - d.head_pitch_height)


def _capsule(radius: float, segment: float, centre_z: float) -> tuple:
    """A capsule along z covering ``segment`` (its caps reach into the neighbouring links)."""
    return ("capsule", radius, max(segment - radius, 1e-3), (0.0, 0.0, centre_z))


def _link_specs(d: BodyDimensions) -> list[_LinkSpec]:
    """The kinematic tree in parent-before-child order. Frames: x forward, y left, z up."""
    s = d.stature
    torso_height = d.neck_base_height - d.pelvis_top_height
    shoulder_z = d.shoulder_height - d.pelvis_top_height
    neck_length = d.head_pitch_height - d.neck_base_height
    head_centre = _head_centre_local(d)
    head_cylinder = max(0.13 * s - 2 * d.head_radius, 1e-3)
    specs = [
        _LinkSpec("torso", "pelvis", p.JOINT_FIXED, (0, 0, 1), (0.0, 0.0, d.pelvis_top_height - d.hip_height),
                  d.mass_torso, ("box", (d.torso_half_depth, d.torso_half_width, torso_height / 2),
                                 (0.0, 0.0, torso_height / 2)), SHIRT),
        _LinkSpec("neck", "torso", p.JOINT_REVOLUTE, (0, 0, 1), (0.0, 0.0, torso_height),
                  0.3 * d.mass_head, _capsule(d.neck_radius, neck_length, neck_length / 2), SKIN),
        _LinkSpec("head", "neck", p.JOINT_REVOLUTE, (0, 1, 0), (0.0, 0.0, neck_length),
                  0.7 * d.mass_head, ("capsule", d.head_radius, head_cylinder, head_centre), SKIN),
    ]
    for side, sign in (("right", -1.0), ("left", 1.0)):
        specs += [
            _LinkSpec(f"{side}_upper_arm", "torso", p.JOINT_SPHERICAL, (0, 0, 1),
                      (0.0, sign * d.shoulder_half_width, shoulder_z), d.mass_upper_arm,
                      _capsule(d.upper_arm_radius, d.upper_arm, -d.upper_arm / 2), SHIRT),
            _LinkSpec(f"{side}_lower_arm", f"{side}_upper_arm", p.JOINT_REVOLUTE, (0, -1, 0),
                      (0.0, 0.0, -d.upper_arm), d.mass_forearm,
                      _capsule(d.forearm_radius, d.forearm, -d.forearm / 2), SKIN),
            _LinkSpec(f"{side}_hand", f"{side}_lower_arm", p.JOINT_SPHERICAL, (0, 0, 1),
                      (0.0, 0.0, -d.forearm), d.mass_hand,
                      _capsule(d.hand_radius, d.hand * 0.9, -d.hand * 0.45), SKIN),
        ]
    foot_half = (d.foot_length / 2, d.foot_half_width, d.ankle_height / 2)
    for side, sign in (("right", -1.0), ("left", 1.0)):
        specs += [
            _LinkSpec(f"{side}_thigh", "pelvis", p.JOINT_REVOLUTE, (0, -1, 0),
                      (0.0, sign * d.hip_half_width, 0.0), d.mass_thigh,
                      _capsule(d.thigh_radius, d.thigh, -d.thigh / 2), TROUSERS),
            _LinkSpec(f"{side}_shank", f"{side}_thigh", p.JOINT_REVOLUTE, (0, 1, 0),
                      (0.0, 0.0, -d.thigh), d.mass_shank,
                      _capsule(d.shank_radius, d.shank, -d.shank / 2), TROUSERS),
            _LinkSpec(f"{side}_foot", f"{side}_shank", p.JOINT_FIXED, (0, 0, 1),
                      (0.0, 0.0, -d.shank), d.mass_foot,
                      ("box", foot_half, (0.25 * d.foot_length, 0.0, -d.ankle_height / 2)), SHOES),
        ]
    return specs


def _keypoint_frames(d: BodyDimensions) -> dict[str, tuple[str, tuple[float, float, float]]]:
    """BODY_25 keypoint -> (link name, offset in the link frame)."""
    r = d.head_radius
    cx, _, cz = _head_centre_local(d)
    shoulder_z = d.shoulder_height - d.pelvis_top_height
    fl, fw, ah = d.foot_length, d.foot_half_width, d.ankle_height
    frames = {
        "nose": ("head", (cx + r, 0.0, cz - 0.25 * r)),
        "neck": ("torso", (0.0, 0.0, shoulder_z)),
        "mid_hip": ("pelvis", (0.0, 0.0, 0.0)),
    }
    for side, sign in (("right", -1.0), ("left", 1.0)):
        frames.update({
            f"{side}_eye": ("head", (cx + 0.85 * r, sign * 0.35 * r, cz + 0.1 * r)),
            f"{side}_ear": ("head", (cx, sign * r, cz)),
            f"{side}_shoulder": ("torso", (0.0, sign * d.shoulder_half_width, shoulder_z)),
            f"{side}_elbow": (f"{side}_lower_arm", (0.0, 0.0, 0.0)),
            f"{side}_wrist": (f"{side}_hand", (0.0, 0.0, 0.0)),
            f"{side}_hip": (f"{side}_thigh", (0.0, 0.0, 0.0)),
            f"{side}_knee": (f"{side}_shank", (0.0, 0.0, 0.0)),
            f"{side}_ankle": (f"{side}_foot", (0.0, 0.0, 0.0)),
            f"{side}_heel": (f"{side}_foot", (-0.25 * fl, 0.0, -0.8 * ah)),
            # big toe on the inner (medial) side: toward the midline
            f"{side}_big_toe": (f"{side}_foot", (0.72 * fl, -sign * 0.4 * fw, -0.7 * ah)),
            f"{side}_small_toe": (f"{side}_foot", (0.62 * fl, sign * 0.6 * fw, -0.7 * ah)),
        })
    missing = set(BODY_25) - set(frames)
    assert not missing, missing
    return frames


class Avatar:
    """One human body in a PyBullet client, standing at ``xy`` and facing ``yaw`` (rad)."""

    def __init__(self, client: int, build: str | BodyBuild = "male_p50", config: AvatarConfig | None = None,
                 xy=(1.0, -0.6), yaw: float = 0.0):
        self.client = int(client)
        self.build = get_build(build)
        self.dims = BodyDimensions.from_build(self.build)
        self.config = config or AvatarConfig()
        self._specs = _link_specs(self.dims)
        self.link_names = ["pelvis"] + [s.name for s in self._specs]
        # PyBullet numbers the base -1 and the links from 0 in creation order.
        self._index = {"pelvis": -1, **{s.name: i for i, s in enumerate(self._specs)}}
        self.body_id = self._create_body()
        self.mass = self.dims.total_mass
        self._keypoint_frames = _keypoint_frames(self.dims)
        self._keypoint_links = np.array([self._index[self._keypoint_frames[k][0]] for k in BODY_25])
        self._keypoint_offsets = np.array([self._keypoint_frames[k][1] for k in BODY_25], dtype=float)
        self._links_for_keypoints = sorted({int(i) for i in self._keypoint_links if i >= 0})

        self._base_z = self.dims.hip_height + self.config.floor_clearance_m
        position, orientation = self._base_pose(xy, yaw)
        p.resetBasePositionAndOrientation(self.body_id, position, orientation, physicsClientId=self.client)
        self._constraint = p.createConstraint(
            self.body_id, -1, -1, -1, p.JOINT_FIXED, [0, 0, 0], [0, 0, 0], position,
            childFrameOrientation=orientation, physicsClientId=self.client)
        p.changeConstraint(self._constraint, position, orientation, maxForce=self.config.base_max_force_n,
                           physicsClientId=self.client)
        self._dt = float(p.getPhysicsEngineParameters(physicsClientId=self.client)["fixedTimeStep"])
        self.set_base_target(xy, yaw)
        self._hinges = [self._index[n] for n in ("neck", "head", "right_lower_arm", "left_lower_arm",
                                                 "right_thigh", "right_shank", "left_thigh", "left_shank")]
        self._hinge_targets = {i: 0.0 for i in self._hinges}
        self._balls = [self._index[n] for n in ("right_upper_arm", "right_hand", "left_upper_arm", "left_hand")]
        self._ball_targets = {i: np.array([0.0, 0.0, 0.0, 1.0]) for i in self._balls}
        self._motor_limits = self._motor_settings()
        self._forearm_dir = {h: np.array([1.0, 0.0, 0.0]) for h in HANDS}  # body frame, for the wrist
        self.reset_pose(xy, yaw)

    # ------------------------------------------------------------------ construction
    def _create_body(self) -> int:
        c = self.client
        d = self.dims

        def shapes(spec_shape, colour):
            if spec_shape[0] == "capsule":
                _, radius, length, centre = spec_shape
                col = p.createCollisionShape(p.GEOM_CAPSULE, radius=radius, height=length,
                                             collisionFramePosition=centre, physicsClientId=c)
                vis = p.createVisualShape(p.GEOM_CAPSULE, radius=radius, length=length,
                                          visualFramePosition=centre, rgbaColor=colour, physicsClientId=c)
            else:
                _, half, centre = spec_shape
                col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, collisionFramePosition=centre,
                                             physicsClientId=c)
                vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, visualFramePosition=centre,
                                          rgbaColor=colour, physicsClientId=c)
            return col, vis

        def head_shapes(spec_shape, colour):
            # the head's visual carries a nose and eyes, so videos show where it looks
            _, radius, length, centre = spec_shape
            col = p.createCollisionShape(p.GEOM_CAPSULE, radius=radius, height=length,
                                         collisionFramePosition=centre, physicsClientId=c)
            cx, _, cz = centre
            parts = [  # (type, radius, length, position, colour)
                (p.GEOM_CAPSULE, radius, length, centre, colour),
                (p.GEOM_SPHERE, 0.22 * radius, 0.0, (cx + 0.92 * radius, 0.0, cz - 0.2 * radius), NOSE),
                (p.GEOM_SPHERE, 0.12 * radius, 0.0, (cx + 0.83 * radius, -0.35 * radius, cz + 0.12 * radius), EYES),
                (p.GEOM_SPHERE, 0.12 * radius, 0.0, (cx + 0.83 * radius, 0.35 * radius, cz + 0.12 * radius), EYES),
            ]
            vis = p.createVisualShapeArray(
                shapeTypes=[q[0] for q in parts], radii=[q[1] for q in parts], lengths=[q[2] for q in parts],
                visualFramePositions=[q[3] for q in parts], rgbaColors=[q[4] for q in parts],
                physicsClientId=c)
            return col, vis

        pelvis_half = (d.pelvis_half_depth, d.pelvis_half_width, 0.05 * d.stature)
        base_col, base_vis = shapes(("box", pelvis_half, (0.0, 0.0, 0.01 * d.stature)), TROUSERS)
        cols, viss = zip(*((head_shapes if s.name == "head" else shapes)(s.shape, s.colour) for s in self._specs))
        index = {"pelvis": 0, **{s.name: i + 1 for i, s in enumerate(self._specs)}}  # createMultiBody: 0 = base
        n = len(self._specs)
        body = p.createMultiBody(
            baseMass=d.mass_pelvis, baseCollisionShapeIndex=base_col, baseVisualShapeIndex=base_vis,
            basePosition=[0, 0, d.hip_height],
            linkMasses=[s.mass for s in self._specs],
            linkCollisionShapeIndices=list(cols), linkVisualShapeIndices=list(viss),
            linkPositions=[s.origin for s in self._specs], linkOrientations=[[0, 0, 0, 1]] * n,
            linkInertialFramePositions=[[0, 0, 0]] * n, linkInertialFrameOrientations=[[0, 0, 0, 1]] * n,
            linkParentIndices=[index[s.parent] for s in self._specs],
            linkJointTypes=[s.joint for s in self._specs], linkJointAxis=[s.axis for s in self._specs],
            physicsClientId=c)
        for link in range(-1, n):  # the motors do the work; no velocity damping of their own
            p.changeDynamics(body, link, linearDamping=0.0, angularDamping=0.0, lateralFriction=0.8,
                             contactStiffness=self.config.contact_stiffness_n_per_m,
                             contactDamping=self.config.contact_damping_n_s_per_m, physicsClientId=c)
        return body

    def _base_pose(self, xy, yaw: float):
        return ([float(xy[0]), float(xy[1]), self._base_z], p.getQuaternionFromEuler([0.0, 0.0, float(yaw)]))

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
        return pos + rot @ np.array(_head_centre_local(self.dims))

    def gaze_direction(self) -> np.ndarray:
        """Unit line of sight in the world: the head's +x axis (the eyes look straight ahead)."""
        return self.link_pose("head")[1][:, 0]

    def _eye_offset(self) -> np.ndarray:
        """Midpoint of the eyes in the head frame (as the BODY_25 eye keypoints)."""
        cx, _, cz = _head_centre_local(self.dims)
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
        position, orientation = self._base_pose(xy, yaw)
        p.resetBasePositionAndOrientation(self.body_id, position, orientation, physicsClientId=self.client)
        p.resetBaseVelocity(self.body_id, [0, 0, 0], [0, 0, 0], physicsClientId=self.client)
        self.set_base_target(xy, yaw)
        for i in self._hinges:
            self._hinge_targets[i] = 0.0
            p.resetJointState(self.body_id, i, 0.0, 0.0, physicsClientId=self.client)
        for hand in HANDS:
            self.set_palm_target(hand, self.rest_palm_position(hand), apply=False)
        for i in self._balls:
            p.resetJointStateMultiDof(self.body_id, i, list(self._ball_targets[i]), [0, 0, 0],
                                      physicsClientId=self.client)
        for name in ("right_lower_arm", "left_lower_arm"):
            i = self._index[name]
            p.resetJointState(self.body_id, i, self._hinge_targets[i], 0.0, physicsClientId=self.client)
        self.apply_motors()

    def set_base_target(self, xy, yaw: float, velocity_xy=(0.0, 0.0), yaw_rate: float = 0.0) -> None:
        """Where the pelvis should be now (and how fast that point moves): :meth:`pre_step`
        tracks it."""
        self.base_target = (np.array(xy, dtype=float), float(yaw))
        self._base_target_rate = (np.array(velocity_xy, dtype=float), float(yaw_rate))

    def pre_step(self) -> None:
        """Carry the body's weight and steer the pelvis; call before every physics step.

        The pelvis constraint is a stiff velocity servo up to its force cap; given a far target
        it would push at the cap and swing through it undamped. So each step it is given a
        target one step ahead along a velocity that closes the distance to the planned pose at
        ``base_tracking_gain_per_s``: a first-order, damped approach. Blocked by the robot, the
        pelvis presses with at most the cap.
        """
        pos, orn = p.getBasePositionAndOrientation(self.body_id, physicsClientId=self.client)
        p.applyExternalForce(self.body_id, -1, [0.0, 0.0, self.mass * GRAVITY_M_S2], pos, p.WORLD_FRAME,
                             physicsClientId=self.client)
        gain, dt = self.config.base_tracking_gain_per_s, self._dt
        (target_xy, target_yaw), (velocity_xy, yaw_rate) = self.base_target, self._base_target_rate
        yaw = p.getEulerFromQuaternion(orn)[2]
        yaw_error = (target_yaw - yaw + math.pi) % (2 * math.pi) - math.pi
        # the constraint closes only its ERP's share of an error per step: lead by 1 / ERP
        lead = dt / self.config.base_constraint_erp
        step_x = (velocity_xy[0] + gain * (target_xy[0] - pos[0])) * lead
        step_y = (velocity_xy[1] + gain * (target_xy[1] - pos[1])) * lead
        step_z = gain * (self._base_z - pos[2]) * lead
        carrot = [pos[0] + step_x, pos[1] + step_y, pos[2] + step_z]
        upright = p.getQuaternionFromEuler([0.0, 0.0, yaw + (yaw_rate + gain * yaw_error) * lead])
        p.changeConstraint(self._constraint, carrot, upright, maxForce=self.config.base_max_force_n,
                           physicsClientId=self.client)

    def rest_palm_position(self, hand: str) -> np.ndarray:
        """World position of the palm with the arm hanging relaxed, slightly bent."""
        sign = -1.0 if _check_hand(hand) == "right" else 1.0
        d = self.dims
        base_pos, base_rot = self.base_pose()
        shoulder = np.array([0.0, sign * d.shoulder_half_width, d.shoulder_height - d.hip_height])
        reach = d.upper_arm + d.forearm + 0.45 * d.hand
        local = shoulder + np.array([0.06 * reach, sign * 0.12 * reach, -0.95 * reach])
        return base_pos + base_rot @ local

    def set_palm_target(self, hand: str, target_world, surface_normal=None, apply: bool = True) -> float:
        """Place the palm at ``target_world`` by closed-form IK; returns the residual (m).

        Without ``surface_normal`` the wrist stays straight. With it (the outward normal of a
        surface the palm should lie on, world frame), the wrist bends so that the hand lies
        along the surface, in the direction the forearm points: fingers flat on the robot's
        link rather than poking into it. The residual is how far the palm would stay from the
        target (0 when reachable).
        """
        side = _check_hand(hand)
        sign = -1.0 if side == "right" else 1.0
        d = self.dims
        base_pos, base_rot = self.base_pose()
        target = base_rot.T @ (np.asarray(target_world, dtype=float) - base_pos)
        shoulder = np.array([0.0, sign * d.shoulder_half_width, d.shoulder_height - d.hip_height])
        hint = np.array([-0.3, sign * 0.5, -1.0])
        palm_reach = 0.45 * d.hand
        if surface_normal is None:
            rot, flexion = solve_arm(shoulder, target, d.upper_arm, d.forearm + palm_reach, hint,
                                     self.config.max_elbow_flexion)
            wrist = np.array([0.0, 0.0, 0.0, 1.0])
        else:
            normal = base_rot.T @ np.asarray(surface_normal, dtype=float)
            normal /= np.linalg.norm(normal)
            # the hand lies along the surface, pointing where the forearm pointed last time
            along = self._forearm_dir[side] - np.dot(self._forearm_dir[side], normal) * normal
            if np.linalg.norm(along) < 1e-3:
                along = cross(normal, (0.0, 0.0, 1.0)) if abs(normal[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
            along /= np.linalg.norm(along)
            rot, flexion = solve_arm(shoulder, target - palm_reach * along, d.upper_arm, d.forearm, hint,
                                     self.config.max_elbow_flexion)
            forearm_rot = rot @ axis_angle_matrix((0.0, -1.0, 0.0), flexion)
            self._forearm_dir[side] = -forearm_rot[:, 2]
            wrist = _rotation_between_z_and(forearm_rot.T @ -along, self.config.max_wrist_bend)
        self._ball_targets[self._index[f"{side}_upper_arm"]] = matrix_to_quaternion(rot)
        self._ball_targets[self._index[f"{side}_hand"]] = wrist
        self._hinge_targets[self._index[f"{side}_lower_arm"]] = flexion
        if apply:
            self.apply_motors()
        # where the palm lands with this solution, in the body frame
        forearm_rot = rot @ axis_angle_matrix((0.0, -1.0, 0.0), flexion)
        palm = (shoulder + rot @ np.array([0.0, 0.0, -d.upper_arm])
                + forearm_rot @ (np.array([0.0, 0.0, -d.forearm])
                                 + rotation_matrix(wrist) @ np.array([0.0, 0.0, -palm_reach])))
        return float(np.linalg.norm(palm - target))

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
        lo, hi = self.config.neck_yaw_limits
        self._hinge_targets[self._index["neck"]] = min(max(float(yaw), lo), hi)
        lo, hi = self.config.neck_pitch_limits
        self._hinge_targets[self._index["head"]] = min(max(float(pitch), lo), hi)
        if apply:
            self.apply_motors()

    def head_angles(self) -> tuple[float, float]:
        """Current (yaw, pitch) of the neck joints."""
        states = p.getJointStates(self.body_id, [self._index["neck"], self._index["head"]],
                                  physicsClientId=self.client)
        return float(states[0][0]), float(states[1][0])

    def set_gait(self, phase: float, amplitude: float, apply: bool = True) -> None:
        """Swing the legs: ``phase`` (rad) advances with the distance walked, ``amplitude`` in rad."""
        for side, offset in (("right", 0.0), ("left", math.pi)):
            swing = math.sin(phase + offset)
            self._hinge_targets[self._index[f"{side}_thigh"]] = amplitude * swing
            # the knee bends while the leg swings forward
            self._hinge_targets[self._index[f"{side}_shank"]] = 1.6 * amplitude * max(0.0, math.cos(phase + offset))
        if apply:
            self.apply_motors()

    def _motor_settings(self) -> dict[str, list]:
        """Torque caps and gains of the motors, in the order apply_motors sends them (fixed)."""
        c = self.config
        torque = {
            self._index["neck"]: c.neck_max_torque_nm, self._index["head"]: c.neck_max_torque_nm,
            self._index["right_lower_arm"]: c.elbow_max_torque_nm, self._index["left_lower_arm"]: c.elbow_max_torque_nm,
        }
        shoulder = {self._index["right_upper_arm"], self._index["left_upper_arm"]}
        return {
            "hinge_forces": [torque.get(i, c.leg_max_torque_nm) for i in self._hinges],
            "hinge_gains": [c.motor_position_gain if i in torque else c.leg_position_gain for i in self._hinges],
            "ball_forces": [[c.shoulder_max_torque_nm if i in shoulder else c.wrist_max_torque_nm] * 3
                            for i in self._balls],
            "ball_gains": [c.motor_position_gain] * len(self._balls),
        }

    def apply_motors(self) -> None:
        """Send the current joint targets to the position motors."""
        limits = self._motor_limits
        p.setJointMotorControlArray(
            self.body_id, self._hinges, p.POSITION_CONTROL,
            targetPositions=[self._hinge_targets[i] for i in self._hinges],
            forces=limits["hinge_forces"], positionGains=limits["hinge_gains"], physicsClientId=self.client)
        p.setJointMotorControlMultiDofArray(
            self.body_id, self._balls, p.POSITION_CONTROL,
            targetPositions=[list(self._ball_targets[i]) for i in self._balls],
            forces=limits["ball_forces"], positionGains=limits["ball_gains"], physicsClientId=self.client)

    # ------------------------------------------------------------------ contacts
    def contact_force_on(self, other_body: int) -> np.ndarray:
        """Total force (N, world, (3,)) the avatar exerts on ``other_body`` through contacts of the
        last physics step: normal forces plus both friction directions."""
        total = np.zeros(3)
        for c in p.getContactPoints(self.body_id, other_body, physicsClientId=self.client):
            # contact normal points from the second body (other) toward the first (the avatar)
            total -= np.asarray(c[7]) * c[9] + np.asarray(c[11]) * c[10] + np.asarray(c[13]) * c[12]
        return total

def _rotation_between_z_and(direction: np.ndarray, max_angle: float) -> np.ndarray:
    """Quaternion of the smallest rotation taking +z onto ``direction`` (angle capped)."""
    direction = direction / np.linalg.norm(direction)
    axis = cross((0.0, 0.0, 1.0), direction)
    sin_angle = float(np.linalg.norm(axis))
    angle = min(math.atan2(sin_angle, float(direction[2])), max_angle)
    if sin_angle < 1e-9:
        return np.array([0.0, 0.0, 0.0, 1.0])
    axis /= sin_angle
    return np.array([*(axis * math.sin(angle / 2)), math.cos(angle / 2)])


def _check_hand(hand: str) -> str:
    if hand not in HANDS:
        raise ValueError(f"hand must be 'left' or 'right', got {hand!r}")
    return hand
