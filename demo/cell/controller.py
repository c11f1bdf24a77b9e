"""Joint impedance by torque control, with a compliant and a stiff preset.

    tau = clip(-Kp (q - q_d) - Kd (qd - qd_d), URDF efforts) + g(q) + C(q, qd) qd

The gravity and Coriolis terms come from PyBullet's inverse dynamics of the whole multibody at
zero acceleration, once per step for all joints. The impedance part is clipped to the URDF's
efforts, the compensation is not: Baxter carries its arms' weight itself (the big springs on the
shoulder s1 joints and its own gravity compensation, which docs/method.md adds in
simulation), so the motors' 50 / 15 N m are all left for the impedance. Clipping the sum
instead would leave s1 about 16 N m in the ready pose, and the "stiff" arm would sag under a
40 N push. The same preset drives both arms (the robot
stiffens as a whole); the head pan has its own fixed gains.

Switching presets (the intention state changed):
- q_d is reset to the current q and qd_d to 0, as the method prescribes;
- the spring torque that was acting is carried over and faded out linearly over
  ``switch_ramp_s``, so the commanded torque does not jump when q_d moves;
- the gains ramp linearly from the old preset to the new one over the same time.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pybullet as p

from .robot import ARM_SIDES, Robot

MODES = ("compliant", "stiff")


@dataclass(frozen=True)
class ArmGains:
    """Per-joint stiffness (N m/rad) and damping (N m s/rad) for s0, s1, e0, e1, w0, w1, w2."""

    kp: tuple[float, ...]
    kd: tuple[float, ...]

    def __post_init__(self) -> None:
        if len(self.kp) != 7 or len(self.kd) != 7:
            raise ValueError(f"ArmGains needs 7 kp and 7 kd values, got {len(self.kp)} and {len(self.kd)}")
        if min(self.kp) < 0 or min(self.kd) < 0:
            raise ValueError("ArmGains kp and kd must be non-negative")


# Damping is set near critical, Kd ~ 2 zeta sqrt(Kp M_ii), with M_ii the diagonal of Baxter's
# joint-space inertia in the ready pose (about 1.9, 2.1, 1.2, 1.2, 0.3, 0.3, 0.003 kg m^2).
GAIN_PRESETS: dict[str, ArmGains] = {
    # Stiff: a 60 N push on the wrist moves the drill tip about 1-2 cm (shoulder and elbow springs
    # of 3-6 kN m/rad, whose 50 N m efforts cap a push of about 60 N at 0.8 m).
    # w2 (the tool's roll, about 0.003 kg m^2) stays soft enough to be stable down to 250 Hz
    # physics, the rate the training-data generator may use.
    "stiff": ArmGains(kp=(5000.0, 6000.0, 3000.0, 4000.0, 500.0, 500.0, 30.0),
                      kd=(136.0, 157.0, 84.0, 97.0, 17.0, 17.0, 0.3)),
    # Compliant: springs 100x softer, zeta ~ 0.7: the user moves the arm with a few newtons.
    "compliant": ArmGains(kp=(15.0, 15.0, 10.0, 10.0, 3.0, 3.0, 1.0),
                          kd=(7.5, 8.0, 5.0, 5.0, 1.3, 1.3, 0.07)),
}


@dataclass(frozen=True)
class ControllerConfig:
    initial_mode: str = "stiff"  # no touch or an unintentional one: the arm holds firm
    switch_ramp_s: float = 0.03
    head_kp: float = 20.0
    head_kd: float = 0.5
    presets: dict[str, ArmGains] = field(default_factory=lambda: dict(GAIN_PRESETS))

    def __post_init__(self) -> None:
        if self.initial_mode not in MODES:
            raise ValueError(f"ControllerConfig.initial_mode must be one of {MODES}, got '{self.initial_mode}'")
        if self.switch_ramp_s < 0:
            raise ValueError(f"ControllerConfig.switch_ramp_s must be >= 0, got {self.switch_ramp_s}")
        missing = [m for m in MODES if m not in self.presets]
        if missing:
            raise ValueError(f"ControllerConfig.presets lacks {missing}")


class ImpedanceController:
    """Joint impedance on all actuated joints of a ``Robot``, one ``apply()`` per physics step."""

    def __init__(self, robot: Robot, dt: float, config: ControllerConfig | None = None):
        self.robot = robot
        self.dt = float(dt)
        self.config = config or ControllerConfig()
        self._client = robot.client
        self._body = robot.body_id
        self._joints = robot.actuated_joint_indices
        self._n = len(self._joints)
        self._zeros = [0.0] * self._n
        self._effort = robot.effort_limits.copy()
        self._head = np.array([robot.actuated_joint_names.index("head_pan")])
        self._arm = {side: robot.dof_slice(side) for side in ARM_SIDES}
        self.mode = self.config.initial_mode
        self.kp, self.kd = self._preset_gains(self.mode)
        self._ramp_from = (self.kp.copy(), self.kd.copy())
        self._ramp_left_s = 0.0
        self._hold = np.zeros(self._n)  # carried-over spring torque, fading to 0
        self._hold_start = np.zeros(self._n)
        q = robot.q()
        self.q_desired = q.copy()
        self.qd_desired = np.zeros(self._n)
        self.last_torque = np.zeros(self._n)

    # --- commands -------------------------------------------------------------------------
    def set_mode(self, mode: str) -> None:
        """Switch to "compliant" or "stiff"; on a change q_d := q, qd_d := 0, gains ramp."""
        if mode not in MODES:
            raise ValueError(f"impedance mode must be one of {MODES}, got '{mode}'")
        if mode == self.mode:
            return
        q, _ = self.robot.joint_states()
        self._hold_start = self._hold + (-self.kp * (q - self.q_desired))
        self._hold = self._hold_start.copy()
        self.q_desired = q.copy()
        self.qd_desired = np.zeros(self._n)
        self._ramp_from = (self.kp.copy(), self.kd.copy())
        self._ramp_left_s = self.config.switch_ramp_s
        self.mode = mode
        if self._ramp_left_s == 0.0:
            self.kp, self.kd = self._preset_gains(mode)
            self._hold[:] = 0.0

    def set_desired(self, q_desired, qd_desired=None) -> None:
        """Set the equilibrium (all actuated joints, ``Robot.actuated_joint_names`` order)."""
        q_desired = np.asarray(q_desired, dtype=float)
        if q_desired.shape != (self._n,):
            raise ValueError(f"q_desired must have shape ({self._n},), got {q_desired.shape}")
        self.q_desired = q_desired.copy()
        self.qd_desired = np.zeros(self._n) if qd_desired is None else np.asarray(qd_desired, float).copy()

    def reset(self, q=None) -> None:
        """Hold q (default: the current q) with the current mode's gains, no ramp in progress."""
        self.q_desired = self.robot.q() if q is None else np.asarray(q, dtype=float).copy()
        self.qd_desired = np.zeros(self._n)
        self.kp, self.kd = self._preset_gains(self.mode)
        self._ramp_left_s = 0.0
        self._hold = np.zeros(self._n)
        self.last_torque = np.zeros(self._n)

    # --- per step ---------------------------------------------------------------------------
    def apply(self) -> np.ndarray:
        """Compute and send this step's torques; returns them (N m, actuated-joint order)."""
        q, qd = self.robot.joint_states()
        bias = p.calculateInverseDynamics(self._body, q.tolist(), qd.tolist(), self._zeros,
                                          physicsClientId=self._client)
        tau = self.torque(q, qd, np.asarray(bias))
        p.setJointMotorControlArray(self._body, self._joints, p.TORQUE_CONTROL, forces=tau.tolist(),
                                    physicsClientId=self._client)
        self.last_torque = tau
        self._advance_ramp()  # after use, so the first step after a switch matches the last one
        return tau

    def torque(self, q: np.ndarray, qd: np.ndarray, bias: np.ndarray) -> np.ndarray:
        """The impedance law (clipped to the efforts) plus the gravity + Coriolis torques ``bias``."""
        impedance = -self.kp * (q - self.q_desired) - self.kd * (qd - self.qd_desired) + self._hold
        return np.clip(impedance, -self._effort, self._effort) + bias

    # --- internals --------------------------------------------------------------------------
    def _preset_gains(self, mode: str) -> tuple[np.ndarray, np.ndarray]:
        kp = np.zeros(self._n)
        kd = np.zeros(self._n)
        preset = self.config.presets[mode]
        for side in ARM_SIDES:
            kp[self._arm[side]] = preset.kp
            kd[self._arm[side]] = preset.kd
        kp[self._head] = self.config.head_kp
        kd[self._head] = self.config.head_kd
        return kp, kd

    def _advance_ramp(self) -> None:
        if self._ramp_left_s <= 0.0:
            return
        self._ramp_left_s = max(0.0, self._ramp_left_s - self.dt)
        remaining = self._ramp_left_s / self.config.switch_ramp_s  # 1 -> 0
        kp_to, kd_to = self._preset_gains(self.mode)
        kp_from, kd_from = self._ramp_from
        self.kp = kp_to + remaining * (kp_from - kp_to)
        self.kd = kd_to + remaining * (kd_from - kd_to)
        self._hold = remaining * self._hold_start
