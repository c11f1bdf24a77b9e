"""How the scripted person moves: :class:`HumanConfig`, shared by its body, hand and gaze drivers."""
from __future__ import annotations

from dataclasses import dataclass

from demo.human.hand_force import GraspSpringConfig


@dataclass(frozen=True)
class HumanConfig:
    """How the scripted person moves (SI units)."""

    control_period_s: float = 0.02       # targets and IK at 50 Hz; forces every physics step
    head_speed_rad_s: float = 5.0        # head turns: a look back of 1.5 rad in 0.3 s (people turn the head at 5-8 rad/s in gaze shifts)
    turn_speed_rad_s: float = 1.5        # body yaw while walking
    walk_accel_m_s2: float = 1.0         # walking starts and stops this briskly
    step_length_m: float = 0.35          # leg swing phase advances pi per step
    gait_amplitude_rad: float = 0.35
    bump_speed_m_s: float = 0.3          # body speed moving in for a bump, far from the robot
    bump_contact_speed_m_s: float = 0.05 # ... and as it meets the robot (speed = gap x slowdown)
    bump_slowdown_per_s: float = 3.0
    bump_force_gain_m_s_per_n: float = 1.25e-3  # in contact: lean speed per N of force still wanted
    grasp_reach_warn_m: float = 0.08     # a grasp farther than this from the palm is suspicious
    reach_miss_m: float = 0.005          # a reach or grasp this far off its pad is recorded (the pads' range)
    reach_settle_s: float = 0.2          # ... the reach judged this long after its end, the arm settled
    reach_approach_m: float = 0.08       # a reach onto the robot comes in along the surface's normal for this long
    step_in_margin_m: float = 0.03       # stepping closer for a reach leaves the arm this much slack
    step_in_speed_m_s: float = 0.3
    max_step_in_m: float = 0.4
    arm_posture_s: float = 0.5           # a free arm takes a bump's posture, and the bump waits, this long
    posture_clearance_m: float = 0.03    # ... standing back first, if need be, to hold the part this clear
    palm_gap_m: float = 0.0              # palm surface this far above a pad's face (its range: 5 mm)
    release_lift_m: float = 0.05         # a release first lifts the palm this far off the surface ...
    release_lift_share: float = 0.5      # ... over this share of its duration, the grip loosening meanwhile
    # look_away directions: (name, neck yaw, neck pitch) in rad, relative to the body
    look_away_angles: tuple[tuple[str, float, float], ...] = (
        ("left", 1.3, 0.1), ("right", -1.3, 0.1), ("up", 0.0, -0.6), ("down", 0.0, 0.95), ("back", 1.4, -0.2))
    grasp: GraspSpringConfig = GraspSpringConfig()
