"""The scripted person's gaze: look at, glance and look away, by turning the neck at a bounded speed."""
from __future__ import annotations

import numpy as np
import pybullet as p

from demo.human.config import HumanConfig
from demo.human.targets import Targets
from demo.script import Action, Glance, LookAt, LookAway, Target


class GazeDriver:
    """Turns the head toward what the ``gaze`` channel's action asks (no action: straight ahead)."""

    channel = "gaze"

    def __init__(self, avatar, targets: Targets, config: HumanConfig):
        self.avatar, self.targets, self.config = avatar, targets, config
        self.action: Action | None = None
        self.neck_command = np.zeros(2)  # (yaw, pitch) rad sent to the neck, rate-limited
        self._desired_angles = {LookAt: self._look_at, Glance: self._look_at, LookAway: self._look_away}

    def target_names(self, action: Action) -> list[str]:
        target = action.target if isinstance(action, LookAt) else None
        return [target] if isinstance(target, str) else []

    def face(self, target: Target | None) -> None:
        """Put the head on ``target`` at once (straight ahead when None): the pose at t = 0."""
        if target is None:
            pos, rot = self.avatar.base_pose()
            point = self.avatar.eyes_position() + rot[:, 0]
        else:
            point = self.targets.position(target)
        self.neck_command = np.array(self.avatar.head_angles_for(point))
        self.avatar.set_head_angles(*self.neck_command)
        for name, angle in zip(("neck", "head"), self.neck_command):
            p.resetJointState(self.avatar.body_id, self.avatar.link_index(name), float(angle), 0.0,
                              physicsClientId=self.avatar.client)

    def start(self, action: Action | None, t: float) -> None:
        self.action = action

    def drive(self, t: float, dt: float) -> None:
        desired = self._desired_angles.get(type(self.action), self._ahead)(self.action)
        step = self.config.head_speed_rad_s * dt
        error = desired - self.neck_command
        norm = float(np.linalg.norm(error))
        self.neck_command = desired if norm <= step else self.neck_command + error * (step / norm)
        self.avatar.set_head_angles(*self.neck_command, apply=False)

    def _look_at(self, look: LookAt) -> np.ndarray:
        yaw, pitch = self.avatar.head_angles_for(self.targets.position(look.target))
        return np.array([yaw + look.offset[0], pitch + look.offset[1]])

    def _look_away(self, look: LookAway) -> np.ndarray:
        if not isinstance(look.direction, str):
            return np.array((float(look.direction), 0.0))
        for name, yaw, pitch in self.config.look_away_angles:
            if name == look.direction:
                return np.array((yaw, pitch))
        raise ValueError(f"unknown look_away direction {look.direction!r}")

    def _ahead(self, action: None) -> np.ndarray:
        return np.zeros(2)
