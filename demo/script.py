"""Human scripts: a timeline of actions that reads like a storyboard, and the user's true intent.

A scenario is written as a chain of actions placed on a time line::

    script = (Script(seed=0)
              .at(0.0).stand_at((1.15, -0.55), yaw=math.pi).look_at("workpiece").mark("A")
              .at(1.0).reach("right", "right_lower_forearm", duration=1.2)
              .at(2.3).grasp("right").mark("B")
              .at(2.5).guide("right", path=[(0.62, -0.50, 1.05)], duration=4.0).mark("C")
              .at(3.1).glance("screen", duration=0.4)
              .at(7.0).look_away("left").guide("right", toward="workpiece", speed=0.04).mark("D")
              .at(11.0).look_at("workpiece").mark("E")
              .at(14.0).release("right")
              .end_at(15.0))

``at(t)`` moves the cursor; every action starts at the cursor. Actions live on four channels,
the body, each hand and the gaze; a new action on a channel ends the one before it (a glance
ends by itself and gives the gaze back). Targets are names resolved in the world when the script
runs (points of interest, robot links, ``"left_hand"``/``"right_hand"`` = the avatar's own
palms) or world points (m).

The script is also the ground truth. The user's touch is *intentional* while a hand
deliberately manipulates the robot (grasped or guiding) and the gaze is on one of the task's
points of interest (``task_pois``), and no body part is bumping the robot; anything else
(no touch, a bump or a resting elbow, distracted pushing) is unintentional. :meth:`Script.intent`
answers from the timeline alone, so it is recorded beside the observation and never fed into it.

Randomness (small variations of where a hand lands and where the eyes fixate) is drawn from
the script's own ``numpy.random.Generator`` when an action is added, so one seed gives one
script, identical in every case it is run in.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar, Sequence, Union

import numpy as np

from demo import script_values as _v
from demo.script_values import non_negative as _non_negative
from demo.script_values import positive as _positive

Target = Union[str, tuple[float, float, float]]
HANDS = _v.HANDS
DEFAULT_TASK_POIS = ("tool_tip", "workpiece", "screen", "left_hand", "right_hand")
LOOK_AWAY_DIRECTIONS = ("left", "right", "up", "down", "back")


_name, _target, _hand = _v.name, _v.target_in_cell, _v.hand


@dataclass(frozen=True)
class Action:
    """Something the person starts doing at time ``t`` (s)."""

    t: float
    channel: ClassVar[str] = ""

    def channel_of(self) -> str:
        return self.channel


@dataclass(frozen=True)
class StandAt(Action):
    """Appear standing at ``xy`` (m), facing ``yaw`` (rad, 0 = +x): a placement, not a walk."""

    xy: tuple[float, float] = (0.0, 0.0)
    yaw: float = 0.0
    channel: ClassVar[str] = "body"


@dataclass(frozen=True)
class WalkTo(Action):
    """Walk in a straight line to ``xy`` at ``speed`` (m/s), turning to ``yaw`` (None = keep)."""

    xy: tuple[float, float] = (0.0, 0.0)
    yaw: float | None = None
    speed: float = 0.8
    channel: ClassVar[str] = "body"


@dataclass(frozen=True)
class Bump(Action):
    """Lean or step so that body part ``part`` presses into ``robot_link``.

    ``part``: an avatar link (``torso``, ``pelvis`` for the hips, ``right_upper_arm``, ...), or
    ``right_elbow``/``left_elbow`` (the upper arm's distal end; the arm is raised sideways to the
    pad's height first: stand side-on) or ``right_forearm``/``left_forearm`` (held across the
    chest at the pad's height: face the link); see :mod:`demo.human.body_parts`. Moves toward the
    link's touch pad nearest the part, slowing down as they meet, and presses with about
    ``force_n`` (at most ``push_m`` past first contact); steps back over the last ``back_s``
    (None: the last 40 % of ``duration``). Unintentional, wherever the eyes are.
    """

    part: str = "torso"
    robot_link: str = "right_upper_elbow"
    duration: float = 2.0
    push_m: float = 0.08
    force_n: float = 100.0
    back_s: float | None = None
    channel: ClassVar[str] = "body"

    @property
    def pressing_s(self) -> float:
        """How long after its start the bump presses before stepping back."""
        return 0.6 * self.duration if self.back_s is None else self.duration - min(self.back_s, self.duration)


@dataclass(frozen=True)
class HandAction(Action):
    hand: str = "right"

    def channel_of(self) -> str:
        return self.hand


@dataclass(frozen=True)
class Reach(HandAction):
    """Move the palm to ``target`` (a robot link: onto its touch pad facing the person; or a
    point) in ``duration`` s; ``jitter`` (m) is a small offset of where the palm lands."""

    target: Target = "right_lower_forearm"
    duration: float = 1.0
    jitter: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Grasp(HandAction):
    """Close the hand on the robot where it is (on ``link``, default: the link reached)."""

    link: str | None = None


@dataclass(frozen=True)
class Guide(HandAction):
    """Move the grasped point: along ``path`` (world points, m) over ``duration`` s, or at a
    constant ``velocity`` (m/s), or at ``speed`` (m/s) toward a point of interest ``toward``
    (then the tool moves toward it, e.g. "keeps pushing toward the workpiece")."""

    path: tuple[tuple[float, float, float], ...] | None = None
    velocity: tuple[float, float, float] | None = None
    toward: str | None = None
    speed: float = 0.05
    duration: float = 4.0


@dataclass(frozen=True)
class Release(HandAction):
    """Let go and let the arm hang relaxed, over ``duration`` s."""

    duration: float = 0.8


@dataclass(frozen=True)
class LookAt(Action):
    """Keep the eyes on ``target``; ``offset`` (yaw, pitch, rad) is a small fixation error."""

    target: Target = "workpiece"
    offset: tuple[float, float] = (0.0, 0.0)
    channel: ClassVar[str] = "gaze"


@dataclass(frozen=True)
class Glance(LookAt):
    """Look at ``target`` for ``duration`` s, then back to whatever the gaze was on."""

    duration: float = 0.4


@dataclass(frozen=True)
class LookAway(Action):
    """Turn the head away from the task: "left", "right", "up", "down", "back" (relative to
    the body), or a neck yaw angle (rad, + = to the person's left)."""

    direction: str | float = "left"
    channel: ClassVar[str] = "gaze"


@dataclass(frozen=True)
class Mark(Action):
    """A labelled instant of the storyboard (the paper's A-E), for plots and videos."""

    label: str = ""
    channel: ClassVar[str] = "marks"


@dataclass
class Script:
    """A person's timeline of actions, built by chaining; see the module docstring.

    ``seed`` (or a ``numpy.random.Generator``) drives the small random variations;
    ``variability`` scales them (0 = none). ``task_pois`` are the points of interest whose
    attention makes a grasp intentional.
    """

    seed: int | np.random.Generator = 0
    task_pois: Sequence[str] = DEFAULT_TASK_POIS
    variability: float = 1.0
    reach_jitter_m: float = 0.005
    fixation_jitter_rad: float = math.radians(1.0)
    _actions: list[Action] = field(default_factory=list, init=False, repr=False)
    _cursor: float = field(default=0.0, init=False, repr=False)
    _end: float | None = field(default=None, init=False, repr=False)
    _sorted: list[Action] | None = field(default=None, init=False, repr=False)

    def __post_init__(self) -> None:
        self.rng = self.seed if isinstance(self.seed, np.random.Generator) else np.random.default_rng(self.seed)
        if isinstance(self.task_pois, str) or not all(isinstance(name, str) for name in self.task_pois):
            raise ValueError(f"Script task_pois must be a list of point-of-interest names, got {self.task_pois!r}")
        self.task_pois = tuple(self.task_pois)
        for name in ("variability", "reach_jitter_m", "fixation_jitter_rad"):
            setattr(self, name, _non_negative(f"Script {name}", getattr(self, name)))

    # ------------------------------------------------------------------ building
    def at(self, t: float) -> "Script":
        """Place the following actions at time ``t`` (s)."""
        self._cursor = _non_negative("Script.at: time (s)", t)
        return self

    def after(self, dt: float) -> "Script":
        """Move the cursor ``dt`` seconds later."""
        return self.at(self._cursor + _v.finite("Script.after: dt (s)", dt))

    def end_at(self, t: float) -> "Script":
        """The scenario lasts until ``t`` (s) (default: when the last action ends)."""
        self._end = _positive("Script.end_at: time (s)", t)
        return self

    def _add(self, action: Action) -> "Script":
        self._actions.append(action)
        self._sorted = None
        return self

    def _jitter(self, scale: float, n: int) -> tuple[float, ...]:
        return tuple(float(v) for v in self.rng.normal(0.0, scale * self.variability, n))

    def stand_at(self, xy, yaw: float = 0.0) -> "Script":
        return self._add(StandAt(self._cursor, _v.point_2d("stand_at", xy), _v.angle("stand_at yaw", yaw)))

    def walk_to(self, xy, yaw: float | None = None, speed: float = 0.8) -> "Script":
        yaw = None if yaw is None else _v.angle("walk_to yaw", yaw)
        return self._add(WalkTo(self._cursor, _v.point_2d("walk_to", xy), yaw, _v.speed("walk_to speed", speed)))

    def bump(self, part: str, robot_link: str, duration: float = 2.0, push_m: float = 0.08,
             force_n: float = 100.0) -> "Script":
        return self._add(Bump(self._cursor, _name("bump part", part), _name("bump robot_link", robot_link),
                              _v.hold_s("bump duration", duration),
                              _positive("bump push_m", push_m, _v.MAX_PUSH_M, "metres"),
                              _positive("bump force_n", force_n, _v.MAX_FORCE_N, "newtons")))

    def rest_elbow(self, hand: str, robot_link: str, duration: float = 6.0, force_n: float = 15.0) -> "Script":
        """Rest the elbow of ``hand``'s arm on ``robot_link``, lightly (``force_n``), for ``duration`` s:
        a bump with that elbow (stand side-on to the link) that steps back over its last 0.8 s."""
        duration = _v.hold_s("rest_elbow duration", duration)
        return self._add(Bump(self._cursor, f"{_hand(hand, 'rest_elbow')}_elbow", _name("rest_elbow robot_link", robot_link),
                              duration, 0.05, _positive("rest_elbow force_n", force_n, _v.MAX_FORCE_N, "newtons"),
                              min(0.8, 0.4 * duration)))

    def reach(self, hand: str, target, duration: float = 1.0) -> "Script":
        return self._add(Reach(self._cursor, _hand(hand, "reach"), _target("reach target", target),
                               _v.motion_s("reach duration", duration), self._jitter(self.reach_jitter_m, 3)))

    def grasp(self, hand: str, link: str | None = None) -> "Script":
        return self._add(Grasp(self._cursor, _hand(hand, "grasp"), None if link is None else _name("grasp link", link)))

    def guide(self, hand: str, path=None, velocity=None, toward: str | None = None, speed: float = 0.05,
              duration: float = 4.0) -> "Script":
        given = [name for name, v in (("path", path), ("velocity", velocity), ("toward", toward)) if v is not None]
        if len(given) != 1:
            raise ValueError(f"guide needs exactly one of path, velocity or toward; got {given or 'none'}")
        if path is not None:
            try:
                points = None if isinstance(path, str) else list(path)
            except TypeError:
                points = None
            if not points or any(isinstance(point, (str, int, float, np.number)) for point in points):
                raise ValueError(f"guide path must be a non-empty list of 3D points (m), got {path!r:.80}")
            path = tuple(_v.in_cell("guide path point", _v.point_3d("guide path point", point)) for point in points)
        if velocity is not None:
            velocity = _v.point_3d("guide velocity (m/s)", velocity)
            _v.speed("guide velocity's length (m/s)", max(float(np.linalg.norm(velocity)), 1e-300))
        if toward is not None:
            toward = _target("guide toward", toward)
        return self._add(Guide(self._cursor, _hand(hand, "guide"), path, velocity, toward, _v.speed("guide speed", speed),
                               _v.hold_s("guide duration", duration)))

    def release(self, hand: str, duration: float = 0.8) -> "Script":
        return self._add(Release(self._cursor, _hand(hand, "release"), _v.motion_s("release duration", duration)))

    def look_at(self, target) -> "Script":
        return self._add(LookAt(self._cursor, _target("look_at target", target), self._jitter(self.fixation_jitter_rad, 2)))

    def glance(self, target, duration: float = 0.4) -> "Script":
        return self._add(Glance(self._cursor, _target("glance target", target), self._jitter(self.fixation_jitter_rad, 2),
                                _v.motion_s("glance duration", duration)))

    def look_away(self, direction: str | float = "left") -> "Script":
        if isinstance(direction, str) and direction not in LOOK_AWAY_DIRECTIONS:
            raise ValueError(f"look_away direction must be one of {LOOK_AWAY_DIRECTIONS} or an angle, "
                             f"got {direction!r}")
        return self._add(LookAway(self._cursor, direction if isinstance(direction, str)
                                  else _v.angle("look_away angle", direction)))

    def mark(self, label: str) -> "Script":
        label = _name("mark label", label)
        for action in self._actions:
            if isinstance(action, Mark) and action.label == label:
                raise ValueError(f"mark {label!r} is already at t={action.t} s; each mark's letter names one "
                                 f"moment (the events, the phases and the timeline take it)")
        return self._add(Mark(self._cursor, label))

    # ------------------------------------------------------------------ reading
    @property
    def actions(self) -> list[Action]:
        """All actions in time order (ties keep the order they were written in)."""
        if self._sorted is None:
            self._sorted = sorted(self._actions, key=lambda a: a.t)
        return list(self._sorted)

    @property
    def duration(self) -> float:
        """Length of the scenario (s): ``end_at`` if given, else when the last action ends."""
        if self._end is not None:
            return self._end
        ends = [a.t + float(getattr(a, "duration", 0.0)) for a in self._actions]
        return max(ends, default=0.0)

    def beyond_end(self) -> list[Action]:
        """Actions and marks that start at or after ``end_at``: they would never happen."""
        if self._end is None:
            return []
        return [a for a in self.actions if a.t >= self._end]

    def events(self) -> list[tuple[float, str]]:
        """The storyboard's marks: (time, label) in time order."""
        return [(a.t, a.label) for a in self.actions if isinstance(a, Mark)]

    def event_time(self, label: str) -> float:
        for t, name in self.events():
            if name == label:
                return t
        raise KeyError(f"script has no mark {label!r}; marks: {[n for _, n in self.events()]}")

    def on_channel(self, channel: str) -> list[Action]:
        return [a for a in self.actions if a.channel_of() == channel]

    def action_at(self, channel: str, t: float) -> Action | None:
        """The action running on ``channel`` ("body", "left", "right", "gaze") at time ``t``.

        For the gaze, an expired glance hands back to the action before it.
        """
        started = [a for a in self.on_channel(channel) if a.t <= t]
        for action in reversed(started):
            if isinstance(action, Glance) and t >= action.t + action.duration:
                continue
            return action
        return None

    def gaze_target(self, t: float) -> Target | None:
        """What the eyes are meant to be on at ``t`` (None when looking away or unset)."""
        action = self.action_at("gaze", t)
        return action.target if isinstance(action, LookAt) else None

    def attending(self, t: float) -> bool:
        """True while the gaze is meant to be on one of the task's points of interest."""
        target = self.gaze_target(t)
        return isinstance(target, str) and target in self.task_pois

    def hand_engaged(self, hand: str, t: float) -> bool:
        """True while ``hand`` deliberately holds the robot: grasped, or guiding after a grasp (a
        guide without one moves nothing: the person's hand ignores it, and so does the intent)."""
        channel = self.on_channel(_hand(hand))
        action = self.action_at(hand, t)
        if isinstance(action, Grasp):
            return True
        if not isinstance(action, Guide):
            return False
        for before in reversed(channel[:channel.index(action)]):  # the hold this guide moves
            if not isinstance(before, Guide):
                return isinstance(before, Grasp)
        return False

    def bumping(self, t: float) -> bool:
        action = self.action_at("body", t)
        return isinstance(action, Bump) and t < action.t + action.duration

    def intent(self, t: float) -> bool:
        """Ground truth at ``t``: is the person's touch intentional? (see the module docstring)"""
        return (any(self.hand_engaged(h, t) for h in HANDS) and self.attending(t) and not self.bumping(t))
