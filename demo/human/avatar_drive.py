"""How the avatar's body is driven: the pelvis servo that carries it, and its joints' motors.

- The pelvis follows a planned pose through a fixed constraint whose force is capped
  (``AvatarConfig.base_max_force_n``), steered one step ahead at a time so it approaches the
  plan without overshoot (:meth:`PelvisServo.pre_step`): walking into the robot presses on it
  through real contacts, with at most that force, and the robot pushes back.
- The body's weight is carried by one upward force on the pelvis each step (the avatar is a
  puppet that never falls), so the constraint's cap is the push force alone.
- Joints are position motors with force limits (:class:`JointMotors`); the legs swing with a
  gait phase and the neck turns within its limits.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pybullet as p

GRAVITY_M_S2 = 9.81
HINGES = ("neck", "head", "right_lower_arm", "left_lower_arm", "right_thigh", "right_shank", "left_thigh",
          "left_shank")
BALLS = ("right_upper_arm", "right_hand", "left_upper_arm", "left_hand")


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


class PelvisServo:
    """Holds the pelvis (the base) at ``height_m`` and steers it toward its planned pose."""

    def __init__(self, client: int, body_id: int, mass: float, height_m: float, config: AvatarConfig,
                 xy, yaw: float):
        self.client, self.body_id, self.mass, self.height_m, self.config = client, body_id, mass, height_m, config
        position, orientation = self.pose(xy, yaw)
        p.resetBasePositionAndOrientation(self.body_id, position, orientation, physicsClientId=self.client)
        self._constraint = p.createConstraint(
            self.body_id, -1, -1, -1, p.JOINT_FIXED, [0, 0, 0], [0, 0, 0], position,
            childFrameOrientation=orientation, physicsClientId=self.client)
        p.changeConstraint(self._constraint, position, orientation, maxForce=self.config.base_max_force_n,
                           physicsClientId=self.client)
        self._dt = float(p.getPhysicsEngineParameters(physicsClientId=self.client)["fixedTimeStep"])
        self.set_target(xy, yaw)

    def pose(self, xy, yaw: float) -> tuple[list[float], tuple]:
        """World (position, quaternion) of the pelvis standing at ``xy`` facing ``yaw``."""
        return [float(xy[0]), float(xy[1]), self.height_m], p.getQuaternionFromEuler([0.0, 0.0, float(yaw)])

    def teleport(self, xy, yaw: float) -> None:
        """Put the pelvis at ``xy``/``yaw`` at rest, and plan to stay there."""
        position, orientation = self.pose(xy, yaw)
        p.resetBasePositionAndOrientation(self.body_id, position, orientation, physicsClientId=self.client)
        p.resetBaseVelocity(self.body_id, [0, 0, 0], [0, 0, 0], physicsClientId=self.client)
        self.set_target(xy, yaw)

    def set_target(self, xy, yaw: float, velocity_xy=(0.0, 0.0), yaw_rate: float = 0.0) -> None:
        self.target = (np.array(xy, dtype=float), float(yaw))
        self._target_rate = (np.array(velocity_xy, dtype=float), float(yaw_rate))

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
        (target_xy, target_yaw), (velocity_xy, yaw_rate) = self.target, self._target_rate
        yaw = p.getEulerFromQuaternion(orn)[2]
        yaw_error = (target_yaw - yaw + math.pi) % (2 * math.pi) - math.pi
        # the constraint closes only its ERP's share of an error per step: lead by 1 / ERP
        lead = dt / self.config.base_constraint_erp
        step_x = (velocity_xy[0] + gain * (target_xy[0] - pos[0])) * lead
        step_y = (velocity_xy[1] + gain * (target_xy[1] - pos[1])) * lead
        step_z = gain * (self.height_m - pos[2]) * lead
        carrot = [pos[0] + step_x, pos[1] + step_y, pos[2] + step_z]
        upright = p.getQuaternionFromEuler([0.0, 0.0, yaw + (yaw_rate + gain * yaw_error) * lead])
        p.changeConstraint(self._constraint, carrot, upright, maxForce=self.config.base_max_force_n,
                           physicsClientId=self.client)


@dataclass(frozen=True)
class MotorLimits:
    """Torque caps and gains of the motors, in the order :meth:`JointMotors.apply` sends them."""

    hinge_forces: list[float]
    hinge_gains: list[float]
    ball_forces: list[list[float]]
    ball_gains: list[float]


class JointMotors:
    """The position motors of the avatar's hinges (an angle each) and ball joints (a quaternion
    each), their targets, and the leg swing and neck turn set through them."""

    def __init__(self, client: int, body_id: int, link_index: dict[str, int], config: AvatarConfig):
        self.client, self.body_id, self.config = client, body_id, config
        self._index = link_index
        self._hinges = [link_index[n] for n in HINGES]
        self._hinge_targets = {i: 0.0 for i in self._hinges}
        self._balls = [link_index[n] for n in BALLS]
        self._ball_targets = {i: np.array([0.0, 0.0, 0.0, 1.0]) for i in self._balls}
        self._limits = self._motor_limits()

    def set_angle(self, hinge: str, angle: float) -> None:
        self._hinge_targets[self._index[hinge]] = angle

    def set_rotation(self, ball: str, quaternion: np.ndarray) -> None:
        self._ball_targets[self._index[ball]] = quaternion

    def zero_hinges(self) -> None:
        """Every hinge straight, its target too."""
        for i in self._hinges:
            self._hinge_targets[i] = 0.0
            p.resetJointState(self.body_id, i, 0.0, 0.0, physicsClientId=self.client)

    def snap_to_targets(self, joints) -> None:
        """Teleport ``joints`` (names) to their targets, at rest."""
        for name in joints:
            i = self._index[name]
            if i in self._hinge_targets:
                p.resetJointState(self.body_id, i, self._hinge_targets[i], 0.0, physicsClientId=self.client)
            else:
                p.resetJointStateMultiDof(self.body_id, i, list(self._ball_targets[i]), [0, 0, 0],
                                          physicsClientId=self.client)

    def set_neck(self, yaw: float, pitch: float) -> None:
        lo, hi = self.config.neck_yaw_limits
        self._hinge_targets[self._index["neck"]] = min(max(float(yaw), lo), hi)
        lo, hi = self.config.neck_pitch_limits
        self._hinge_targets[self._index["head"]] = min(max(float(pitch), lo), hi)

    def set_gait(self, phase: float, amplitude: float) -> None:
        """Swing the legs: ``phase`` (rad) advances with the distance walked, ``amplitude`` in rad."""
        for side, offset in (("right", 0.0), ("left", math.pi)):
            swing = math.sin(phase + offset)
            self._hinge_targets[self._index[f"{side}_thigh"]] = amplitude * swing
            # the knee bends while the leg swings forward
            self._hinge_targets[self._index[f"{side}_shank"]] = 1.6 * amplitude * max(0.0, math.cos(phase + offset))

    def apply(self) -> None:
        """Send the current joint targets to the position motors."""
        limits = self._limits
        p.setJointMotorControlArray(
            self.body_id, self._hinges, p.POSITION_CONTROL,
            targetPositions=[self._hinge_targets[i] for i in self._hinges],
            forces=limits.hinge_forces, positionGains=limits.hinge_gains, physicsClientId=self.client)
        p.setJointMotorControlMultiDofArray(
            self.body_id, self._balls, p.POSITION_CONTROL,
            targetPositions=[list(self._ball_targets[i]) for i in self._balls],
            forces=limits.ball_forces, positionGains=limits.ball_gains, physicsClientId=self.client)

    def _motor_limits(self) -> MotorLimits:
        c, index = self.config, self._index
        torque = {
            index["neck"]: c.neck_max_torque_nm, index["head"]: c.neck_max_torque_nm,
            index["right_lower_arm"]: c.elbow_max_torque_nm, index["left_lower_arm"]: c.elbow_max_torque_nm,
        }
        shoulder = {index["right_upper_arm"], index["left_upper_arm"]}
        return MotorLimits(
            hinge_forces=[torque.get(i, c.leg_max_torque_nm) for i in self._hinges],
            hinge_gains=[c.motor_position_gain if i in torque else c.leg_position_gain for i in self._hinges],
            ball_forces=[[c.shoulder_max_torque_nm if i in shoulder else c.wrist_max_torque_nm] * 3
                         for i in self._balls],
            ball_gains=[c.motor_position_gain] * len(self._balls),
        )
