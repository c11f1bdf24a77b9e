"""How random episodes are drawn: every duration, distance and share the planner uses (SI units).

The top level of :class:`EpisodeConfig` holds the headline ranges (how long things last, where
the person stands); the nested groups hold the finer draws of the shared steps (walking,
attention, holding a link, pushing) and of each interaction kind. A ``Range`` is the (low, high)
of a uniform draw. Change one with :func:`dataclasses.replace`, e.g.
``EpisodeConfig(blind=BlindKind(hold_s=(1.0, 2.0)))``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, is_dataclass

import numpy as np

from demo.cell.camera import CameraConfig
from demo.human.builds import BUILDS

KINDS = ("guide", "distracted", "blind", "other_hand", "brush", "bump", "phantom", "press", "lean")

Range = tuple[float, float]  # (low, high) of a uniform draw; __post_init__ checks low <= high


@dataclass(frozen=True)
class EpisodeMix:
    """Relative weights of the interaction kinds (any non-negative numbers)."""

    guide: float = 4.0
    distracted: float = 3.0
    blind: float = 1.0
    other_hand: float = 1.0
    brush: float = 1.0
    bump: float = 1.5
    phantom: float = 1.0
    press: float = 1.5
    lean: float = 1.0

    def probabilities(self) -> np.ndarray:
        weights = np.array([getattr(self, k) for k in KINDS], dtype=float)
        if np.any(~np.isfinite(weights)) or np.any(weights < 0) or weights.sum() <= 0:
            raise ValueError(f"EpisodeMix weights must be finite, >= 0 and not all 0, got {self}")
        return weights / weights.sum()


@dataclass(frozen=True)
class Walking:
    """Moving between interactions."""

    speed_mps: Range = (0.5, 0.9)  # walking speed
    settle_s: float = 0.4  # standing still after arriving, before the next action
    arrived_m: float = 0.08  # already this close to the wanted distance (and facing it): stay
    spread_rad: float = 1.1  # spots within this angle of straight in front (+x) of the point
    spot_tries: int = 24  # spots drawn; the one the stand region distorts least wins
    min_walk_m: float = 1e-3  # shorter walks are not written
    face_tool_below_y_m: float = -0.2  # starting at a y below this, the person faces the tool tip...
    front_xy_m: tuple[float, float] = (0.6, 0.0)  # ...else this point in front of the robot


@dataclass(frozen=True)
class Attention:
    """What a person attending to the task watches, and the glances between task points."""

    free_watch_p: tuple[float, float, float] = (0.5, 0.3, 0.2)  # tool tip, screen, workpiece
    holding_watch_p: tuple[float, float, float] = (0.7, 0.2, 0.1)  # held link, tool tip, workpiece
    idle_task_share: float = 0.5  # idle moments spent watching the task (the rest: a distraction)
    max_glances: int = 2  # per span of attention (0 to this many)
    min_glance_span_s: float = 1.2  # no glance in a shorter span
    glance_after_start_s: float = 0.3  # glances start at least this long into the span...
    glance_before_end_s: float = 0.8  # ...and this long before its end
    glance_s: Range = (0.3, 0.7)  # how long a glance lasts


@dataclass(frozen=True)
class Distraction:
    """Where the eyes go off the task (see also the top level's face and angle limits)."""

    look_up_share: float = 0.15  # "look_away up" rather than a point in the room
    tries: int = 50  # directions drawn before giving up and looking up
    yaw_spread_rad: float = 1.35  # either side of the facing direction
    pitch_rad: Range = (-0.45, 0.75)  # + looks down
    distance_m: Range = (1.5, 3.0)  # from the eyes to the looked-at point


@dataclass(frozen=True)
class Holding:
    """The approach -> reach -> grasp -> pushes -> release steps that every held kind shares."""

    palm_share: float = 0.45  # the arm's reach: upper arm + forearm + this share of the hand
    approach_reach_share: Range = (0.4, 0.62)  # stand this share of the reach from the link's pads
    cross_hand_share: float = 0.2  # grasps with the hand on the far side of the body
    grasp_after_reach_s: float = 0.05  # the hand closes this long after the reach ends
    push_after_grasp_s: float = 0.2  # guiding starts this long after the grasp
    release_s: Range = (0.5, 0.9)  # how long letting go takes
    after_release_s: float = 0.9  # the next action starts this long after the release does


@dataclass(frozen=True)
class Pushing:
    """Free guiding while holding: back-and-forth pushes in random directions, with pauses."""

    leg_s: Range = (0.6, 1.8)  # one push's duration
    pause_share: float = 0.2  # legs spent still
    vertical_scale: float = 0.7  # up/down share of a push direction before normalising
    back_share: float = 0.6  # pushes followed by one back
    back_leg_share: Range = (0.7, 1.0)  # the push back, as a share of the push's duration
    min_leg_s: float = 0.3  # no push starts this close to the release


@dataclass(frozen=True)
class DistractedKind:
    """``distracted``: the eyes leave the task in the middle of a held touch (for ``distraction_s``)."""

    away_after_s: Range = (0.8, 3.0)  # the eyes leave this long after the grasp
    back_share: float = 0.6  # attention comes back while still holding (else the hand lets go)
    hold_after_back_s: Range = (0.8, 2.5)  # holding on once attention is back
    # A share of the distractions on the tool's (right) arm push the tool toward the workpiece
    # while the eyes are away, as in the paper's Case 1 / Case 2 demonstration: what the safety
    # stop is for. 0 in the training data (its episodes stay as they were); the sweep sets it.
    toward_workpiece_share: float = 0.0
    toward_workpiece_speed_mps: Range = (0.04, 0.08)


@dataclass(frozen=True)
class BlindKind:
    """``blind``: reach and hold while looking away from the start."""

    look_away_lead_s: float = 0.3  # the eyes leave this long before the reach starts
    hold_s: Range = (1.5, 4.0)  # from the grasp to the release


@dataclass(frozen=True)
class OtherHandKind:
    """``other_hand``: hold with one hand while watching the other, raised out to the side."""

    hold_s: Range = (2.5, 6.0)  # from the grasp to the release
    raise_after_s: Range = (0.0, 1.0)  # the free hand comes up this long after the grasp
    forward_m: Range = (0.15, 0.3)  # the raised hand in front of the body...
    lateral_m: Range = (0.3, 0.45)  # ...and well out to its side, away from the robot: in the overhead image
    # a hand raised toward the robot lies on the line of sight to the held link, and watching it
    # looked like watching the task (66 of 141 such touch frames had alpha' < 0.1)
    below_shoulder_m: Range = (0.0, 0.15)  # ...and this far below the shoulders
    raise_s: float = 0.8  # the free hand's reach
    look_after_raise_s: float = 0.4  # the eyes go to it this long after it starts rising
    lower_s: float = 0.8  # the free hand's release
    tries: int = 20  # raise points drawn for one off the task in the camera's image (see EpisodeConfig)


@dataclass(frozen=True)
class BrushKind:
    """``brush``: reach past a link so that the forearm or wrist brushes it."""

    beyond_m: Range = (0.12, 0.25)  # the reached point beyond the link's pads, away from the person
    below_m: Range = (0.0, 0.12)  # ...and below them
    task_watch_share: float = 0.6  # brushes while watching the task (the rest: a distraction)
    reach_s: Range = (0.8, 1.4)  # the reach past the link
    hold_s: Range = (1.5, 3.5)  # the arm held out, after the reach's longest duration
    release_s: float = 0.8  # how long drawing the arm back takes


@dataclass(frozen=True)
class BumpKind:
    """``bump``: the torso or an upper arm pressed into a link (for ``bump_s``)."""

    left_arm_above_y_m: float = -0.15  # standing at a y above this, the person bumps the left arm
    distance_m: Range = (0.38, 0.5)  # from the link's pads, in ``bump_region_m``
    spread_rad: float = 0.3  # the spot within this angle of straight in front of the link
    task_watch_share: float = 0.5  # bumps while watching the task (the rest: a distraction)
    start_s: float = 0.2  # the press starts this long after the eyes settle
    push_m: Range = (0.03, 0.10)  # how deep the body part presses in
    force_n: Range = (40.0, 120.0)  # how hard it presses
    after_s: float = 0.3  # the next action starts this long after the press ends


@dataclass(frozen=True)
class PhantomKind:
    """``phantom``: a pad reads a touch that no hand of the user's makes (a bystander's hand, a
    pad stuck on) while the user watches the task or looks around."""

    duration_s: Range = (1.5, 4.0)  # how long the pad reads the touch
    task_watch_share: float = 0.8  # the user watches the task meanwhile (the rest: elsewhere)


@dataclass(frozen=True)
class PressKind:
    """``press``: an elbow, forearm or upper arm pressed against a link while the user watches
    the task (leaning on the arm, working over it): a touch with no hand on it."""

    distance_m: Range = (0.36, 0.5)  # from the link's pads, in ``bump_region_m``
    spread_rad: float = 0.35  # the spot within this angle of straight in front of the link
    task_watch_share: float = 0.85  # presses while watching the task (the rest: elsewhere)
    start_s: float = 0.2  # the press starts this long after the eyes settle
    press_s: Range = (2.0, 4.5)  # how long it lasts
    push_m: Range = (0.02, 0.06)  # how deep the part presses in
    force_n: Range = (10.0, 60.0)  # how hard: from resting to leaning
    after_s: float = 0.4  # the next action starts this long after the press ends


@dataclass(frozen=True)
class LeanKind:
    """``lean``: an elbow resting on a link for a while, lightly, the eyes on the task: the
    paper's most common unintentional touch."""

    distance_m: Range = (0.36, 0.48)
    spread_rad: float = 0.3
    task_watch_share: float = 0.9
    rest_s: Range = (3.0, 6.0)
    force_n: Range = (5.0, 25.0)
    after_s: float = 0.4


@dataclass(frozen=True)
class EpisodeConfig:
    """How episodes are drawn (SI units).

    - ``stand_region_m``: (x_min, x_max, y_min, y_max) where the person may stand: in front of the
      table, where the overhead camera sees the whole body and the robot's arms hide the hands
      least; ``bump_region_m`` where a bump may start (in front of the arms' wrists).
    - ``left_arm_share``: fraction of hand interactions on the robot's left arm.
    - ``fixation_jitter_rad``: how far from its target a person's fixation lands (s.d.); people
      look *near* what they attend to, not at its exact point.
    - distractions are points in the room at least ``min_distraction_rad`` from every task
      point and link, and (but for a ``hidden_face_share`` of them) where the face stays within
      ``max_face_angle_rad`` of the camera at ``camera_position_m``: the paper's distracted
      frames have a gaze estimate, so its users' faces stayed in view. In the camera's image
      (``camera_position_m`` looking at ``camera_target_m``) the line of sight must also lie
      ``min_distraction_image_rad`` or more from the direction of every task point: the method
      measures its gaze angles there, and a look 25 degrees off in the room can run straight
      across the task in the image (a point behind and above the robot does). Without it the
      distracted touches had alpha' median 0.19 against the paper's 0.30.
    - the nested groups (``walking`` to ``bump``) hold the finer draws of the shared steps and
      of each kind; the ``*_s`` ranges here are the headline durations.
    """

    duration_s: float = 20.0
    mix: EpisodeMix = field(default_factory=EpisodeMix)
    builds: tuple[str, ...] = tuple(BUILDS)
    stand_region_m: tuple[float, float, float, float] = (1.02, 1.3, -0.3, 0.05)
    bump_region_m: tuple[float, float, float, float] = (0.95, 1.3, -0.6, 0.3)
    left_arm_share: float = 0.25
    lead_in_s: Range = (0.4, 2.0)  # idle before the first interaction
    idle_s: Range = (0.4, 1.8)  # idle after each interaction
    reach_s: Range = (0.7, 1.3)  # a hand's reach for a link
    hold_s: Range = (2.0, 7.0)  # a ``guide``'s hold
    distraction_s: Range = (1.5, 4.5)  # a ``distracted``'s eyes off the task
    bump_s: Range = (2.0, 4.5)  # a ``bump``'s press
    push_speed_mps: Range = (0.02, 0.10)  # a guiding push's speed
    fixation_jitter_rad: float = math.radians(7.0)
    camera_position_m: tuple[float, float, float] = CameraConfig().position_m
    camera_target_m: tuple[float, float, float] = CameraConfig().target_m
    max_face_angle_rad: float = math.radians(80.0)
    hidden_face_share: float = 0.1
    min_distraction_rad: float = math.radians(25.0)
    min_distraction_image_rad: float = math.radians(30.0)
    last_start_s: float = 2.5  # no interaction starts this close to the end
    walking: Walking = field(default_factory=Walking)
    attention: Attention = field(default_factory=Attention)
    distraction: Distraction = field(default_factory=Distraction)
    holding: Holding = field(default_factory=Holding)
    pushing: Pushing = field(default_factory=Pushing)
    distracted: DistractedKind = field(default_factory=DistractedKind)
    blind: BlindKind = field(default_factory=BlindKind)
    other_hand: OtherHandKind = field(default_factory=OtherHandKind)
    brush: BrushKind = field(default_factory=BrushKind)
    bump: BumpKind = field(default_factory=BumpKind)
    phantom: PhantomKind = field(default_factory=PhantomKind)
    press: PressKind = field(default_factory=PressKind)
    lean: LeanKind = field(default_factory=LeanKind)

    def __post_init__(self) -> None:
        if not self.duration_s > 0:
            raise ValueError(f"EpisodeConfig.duration_s must be > 0, got {self.duration_s}")
        unknown = [b for b in self.builds if b not in BUILDS]
        if unknown or not self.builds:
            raise ValueError(f"EpisodeConfig.builds: unknown {unknown}; choose from {sorted(BUILDS)}")
        self.mix.probabilities()
        _check_ranges_and_shares(self, "EpisodeConfig")


def _check_ranges_and_shares(group, path: str) -> None:
    """Every ``Range`` has low <= high and every ``*_share`` lies in [0, 1], nested groups too."""
    for f in fields(group):
        value, name = getattr(group, f.name), f"{path}.{f.name}"
        if is_dataclass(value):
            _check_ranges_and_shares(value, name)
        elif f.type == "Range":  # annotations are strings here (postponed evaluation)
            if not value[0] <= value[1]:
                raise ValueError(f"{name} must be (low, high) with low <= high, got {value}")
        elif f.name.endswith("_share") and not 0.0 <= value <= 1.0:
            raise ValueError(f"{name} must be in [0, 1], got {value}")
