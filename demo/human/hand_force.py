"""The force of a grasping hand on the robot: a saturated spring-damper, applied every step.

A hand that holds a robot link pulls the grasped point toward where the person means it to go
(the *goal*), like the endpoint impedance of a human arm:

    F = sat( K (x_goal - x) + D (v_goal - v) ),   |F| <= F_max

with x, v the grasped point's position and velocity on the robot link. Defaults: K = 800 N/m
and D = 40 N s/m, inside the range measured for the human arm's endpoint stiffness (a few
hundred to about 1000 N/m, Mussa-Ivaldi et al. 1985), and F_max = 60 N, a firm but comfortable
push. With the arm compliant the point follows the goal with a small lag; with the arm stiff
the force climbs to F_max and the point barely moves.

The goal is kept within F_max / K of the point (``max_lead_m``): a person pushing on a blocked
arm does not imagine it ever further away, so when the arm gives way it does not lunge toward
an accumulated goal.

A hand letting go loosens its grip: :attr:`GraspForce.grip` (1 = holding, 0 = let go) scales
the force down while the palm lifts off.

PyBullet clears external forces after each ``stepSimulation``: :meth:`GraspForce.apply` must be
called every physics step (from the world's pre-step hook).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pybullet as p


@dataclass(frozen=True)
class GraspSpringConfig:
    """Endpoint impedance of a grasping hand (SI units)."""

    stiffness_n_per_m: float = 800.0
    damping_n_s_per_m: float = 40.0
    saturation_n: float = 60.0

    def __post_init__(self) -> None:
        for name in ("stiffness_n_per_m", "damping_n_s_per_m", "saturation_n"):
            if getattr(self, name) < 0:
                raise ValueError(f"GraspSpringConfig.{name} must be >= 0, got {getattr(self, name)}")

    @property
    def max_lead_m(self) -> float:
        """How far ahead of the grasped point the goal may run: where the spring saturates."""
        return self.saturation_n / self.stiffness_n_per_m if self.stiffness_n_per_m > 0 else np.inf


def spring_damper_force(goal, goal_velocity, point, point_velocity, config: GraspSpringConfig) -> np.ndarray:
    """The saturated spring-damper force (N, (3,)) pulling ``point`` toward ``goal``."""
    force = (config.stiffness_n_per_m * (np.asarray(goal, dtype=float) - point)
             + config.damping_n_s_per_m * (np.asarray(goal_velocity, dtype=float) - point_velocity))
    magnitude = math.sqrt(float(force @ force))
    if magnitude > config.saturation_n:
        force *= config.saturation_n / magnitude
    return force


def clamp_lead(goal, point, max_lead_m: float) -> np.ndarray:
    """``goal`` pulled back to within ``max_lead_m`` of ``point``."""
    goal, point = np.asarray(goal, dtype=float), np.asarray(point, dtype=float)
    lead = goal - point
    distance = math.sqrt(float(lead @ lead))
    return goal if distance <= max_lead_m else point + lead * (max_lead_m / distance)


class GraspForce:
    """One hand's hold on one robot link: the grasped point, the goal, and the applied force.

    ``local_point`` is the grasped point in the link's URDF frame, so it rides with the link.
    Set :attr:`goal` and :attr:`goal_velocity` (world, m and m/s) at any time; call :meth:`apply`
    every physics step.
    """

    def __init__(self, client: int, body_id: int, link_index: int, local_point, config: GraspSpringConfig):
        self.client, self.body_id, self.link_index = int(client), int(body_id), int(link_index)
        self.local_point = np.asarray(local_point, dtype=float).reshape(3)
        self.config = config
        self.goal = self.point_state()[0]
        self.goal_velocity = np.zeros(3)
        self.grip = 1.0  # share of the spring force the hand still exerts
        self.last_force = np.zeros(3)

    def point_state(self) -> tuple[np.ndarray, np.ndarray]:
        """World position and velocity of the grasped point."""
        state = p.getLinkState(self.body_id, self.link_index, computeLinkVelocity=True,
                               computeForwardKinematics=True, physicsClientId=self.client)
        com, frame_pos, frame_orn = np.array(state[0]), np.array(state[4]), state[5]
        rot = np.array(p.getMatrixFromQuaternion(frame_orn, physicsClientId=self.client)).reshape(3, 3)
        point = frame_pos + rot @ self.local_point
        w, r = state[7], point - com
        velocity = np.array(state[6]) + np.array([w[1] * r[2] - w[2] * r[1], w[2] * r[0] - w[0] * r[2],
                                                  w[0] * r[1] - w[1] * r[0]])
        return point, velocity

    def apply(self) -> np.ndarray:
        """Push the link at the grasped point for the coming physics step; returns the force (N)."""
        point, velocity = self.point_state()
        self.goal = clamp_lead(self.goal, point, self.config.max_lead_m)
        force = self.grip * spring_damper_force(self.goal, self.goal_velocity, point, velocity, self.config)
        p.applyExternalForce(self.body_id, self.link_index, force.tolist(), point.tolist(), p.WORLD_FRAME,
                             physicsClientId=self.client)
        self.last_force = force
        return force
