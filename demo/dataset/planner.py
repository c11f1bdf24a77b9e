"""Randomized interaction episodes in the spirit of the paper's training videos (Sec. III-A).

The paper trained on 37 videos of 20 s in which five people touched Baxter "at random": guiding
an arm freely, touching with and without attention, bumping it with other body parts. This
module draws such episodes. One episode is one person (a body build) standing somewhere in the
camera's view in front of the robot and doing a few *interactions*, with idle time between:

- ``guide``: reach a link, grasp it, guide the arm freely (back-and-forth pushes), watching the
  hand, the tool or the workpiece, with glances between them; intentional while held.
- ``distracted``: the same, but in the middle of the touch the eyes go elsewhere while the hand
  keeps pushing; sometimes they come back (intentional again), sometimes the hand lets go first.
- ``blind``: reach and hold while looking away from the start (unintentional).
- ``other_hand``: hold with one hand while watching the other, raised hand (unintentional: the
  paper's reason for gating the hands' gaze angles).
- ``brush``: reach past a link so that the forearm or wrist brushes it (an arm contact, no
  grasp; unintentional).
- ``bump``: torso or upper arm (elbow) pressed into a link, looking at the task or away
  (unintentional; the paper's Fig. 8).

A plan (:class:`EpisodePlan`) is plain data: the build, the time-stamped :class:`demo.script.Script`
calls and the interaction segments. ``plan.script(seed)`` builds the script (the seed only
drives the script's own small jitters), ``plan.scenario(name)`` wraps it for
:class:`demo.env.CellEnv`. Everything random comes from the generator given to
:func:`plan_episode`, so one seed gives one episode.

Attention (the script's ``task_pois``): the tool tip, the workpiece, the screen and the robot
links the person grasps (looking at the grasped link is looking at the touching hand). The
person's own hands are *not* task targets: a grasp while looking at the other hand is
unintentional, and looking at the touching hand is written as looking at the link it holds.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from demo.human.builds import BUILDS, BodyDimensions
from demo.cell.camera import CameraConfig
from demo.scenarios import Scenario
from demo.script import Script

KINDS = ("guide", "distracted", "blind", "other_hand", "brush", "bump")
TASK_POIS = ("tool_tip", "workpiece", "screen")

# Mean touch-pad position (m, world) of the links within reach from the camera's view of the
# user, in the robot's ready pose (demo.cell.workcell.READY_Q); tests check them against the world.
# Links nearer the robot's body (shoulders, elbows) are out of reach from where the camera
# sees the whole person; the hand links' single pad faces away from a person in front, and
# their names would clash with the person's own hands ("left_hand" in a script is the palm).
READY_PAD_CENTRES_M: dict[str, tuple[float, float, float]] = {
    "right_upper_forearm": (0.454, -0.467, 1.531),
    "right_lower_forearm": (0.600, -0.380, 1.527),
    "right_wrist": (0.600, -0.380, 1.315),
    "left_upper_forearm": (0.454, 0.467, 1.531),
    "left_lower_forearm": (0.600, 0.380, 1.527),
    "left_wrist": (0.600, 0.380, 1.315),
}
GRASP_LINKS = tuple(READY_PAD_CENTRES_M)
# Links a body part can press into (their pads sit at chest height).
BUMP_LINKS = ("right_wrist", "right_upper_forearm", "left_wrist", "left_upper_forearm")
BUMP_PARTS = ("torso", "right_upper_arm", "left_upper_arm")


@dataclass(frozen=True)
class EpisodeMix:
    """Relative weights of the interaction kinds (any non-negative numbers)."""

    guide: float = 4.0
    distracted: float = 3.0
    blind: float = 1.0
    other_hand: float = 1.0
    brush: float = 1.0
    bump: float = 1.5

    def probabilities(self) -> np.ndarray:
        weights = np.array([getattr(self, k) for k in KINDS], dtype=float)
        if np.any(~np.isfinite(weights)) or np.any(weights < 0) or weights.sum() <= 0:
            raise ValueError(f"EpisodeMix weights must be finite, >= 0 and not all 0, got {self}")
        return weights / weights.sum()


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
      frames have a gaze estimate, so its users' faces stayed in view.
    """

    duration_s: float = 20.0
    mix: EpisodeMix = field(default_factory=EpisodeMix)
    builds: tuple[str, ...] = tuple(BUILDS)
    stand_region_m: tuple[float, float, float, float] = (1.02, 1.3, -0.3, 0.05)
    bump_region_m: tuple[float, float, float, float] = (0.95, 1.3, -0.6, 0.3)
    left_arm_share: float = 0.25
    lead_in_s: tuple[float, float] = (0.4, 2.0)
    idle_s: tuple[float, float] = (0.4, 1.8)
    reach_s: tuple[float, float] = (0.7, 1.3)
    hold_s: tuple[float, float] = (2.0, 7.0)
    distraction_s: tuple[float, float] = (1.5, 4.5)
    bump_s: tuple[float, float] = (2.0, 4.5)
    push_speed_mps: tuple[float, float] = (0.02, 0.10)
    fixation_jitter_rad: float = math.radians(7.0)
    camera_position_m: tuple[float, float, float] = CameraConfig().position_m
    max_face_angle_rad: float = math.radians(80.0)
    hidden_face_share: float = 0.1
    min_distraction_rad: float = math.radians(25.0)

    def __post_init__(self) -> None:
        if not self.duration_s > 0:
            raise ValueError(f"EpisodeConfig.duration_s must be > 0, got {self.duration_s}")
        unknown = [b for b in self.builds if b not in BUILDS]
        if unknown or not self.builds:
            raise ValueError(f"EpisodeConfig.builds: unknown {unknown}; choose from {sorted(BUILDS)}")
        if not 0.0 <= self.left_arm_share <= 1.0:
            raise ValueError(f"EpisodeConfig.left_arm_share must be in [0, 1], got {self.left_arm_share}")
        self.mix.probabilities()


@dataclass(frozen=True)
class ScriptCall:
    """One call on a :class:`Script` at time ``t``: ``script.at(t).<method>(*args, **kwargs)``."""

    t: float
    method: str
    args: tuple = ()
    kwargs: tuple[tuple[str, Any], ...] = ()


@dataclass(frozen=True)
class Segment:
    """One interaction of an episode, for the dataset's sidecar and for reading the data."""

    start_s: float
    end_s: float
    kind: str
    detail: str


@dataclass(frozen=True)
class EpisodePlan:
    """A drawn episode as data; :meth:`script` turns it into the person's timeline."""

    build: str
    duration_s: float
    task_pois: tuple[str, ...]
    fixation_jitter_rad: float
    calls: tuple[ScriptCall, ...]
    segments: tuple[Segment, ...]

    def script(self, seed: int = 0) -> Script:
        script = Script(seed, task_pois=self.task_pois, fixation_jitter_rad=self.fixation_jitter_rad)
        for call in self.calls:
            getattr(script.at(call.t), call.method)(*call.args, **dict(call.kwargs))
        return script.end_at(self.duration_s)

    def scenario(self, name: str) -> Scenario:
        kinds = ", ".join(s.kind for s in self.segments) or "idle"
        return Scenario(name, f"random episode ({self.build}: {kinds})", self.script, build=self.build)

    def activity(self, t: float) -> str:
        """The interaction running at ``t`` ("idle" between them)."""
        for segment in self.segments:
            if segment.start_s <= t < segment.end_s:
                return segment.kind
        return "idle"


def plan_episode(rng: np.random.Generator, config: EpisodeConfig | None = None) -> EpisodePlan:
    """Draw one episode."""
    return _Planner(rng, config or EpisodeConfig()).plan()


# ---------------------------------------------------------------------------------------------

# Task points (m, world) in the ready pose: tool tip, workpiece top, screen.
_TASK_POINTS_M = ((0.600, -0.380, 0.960), (0.680, -0.380, 0.840), (0.183, 0.0, 1.610))


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _facing(xy, target_xy) -> float:
    return math.atan2(target_xy[1] - xy[1], target_xy[0] - xy[0])


class _Planner:
    """Writes one episode's script calls on a moving time cursor."""

    def __init__(self, rng: np.random.Generator, config: EpisodeConfig):
        self.rng, self.c = rng, config
        self.build = str(rng.choice(list(config.builds)))
        self.dims = BodyDimensions.from_build(self.build)
        self.reach_m = self.dims.upper_arm + self.dims.forearm + 0.45 * self.dims.hand
        self.calls: list[ScriptCall] = []
        self.segments: list[Segment] = []
        self.grasped_links: set[str] = set()
        self.t = 0.0
        self.xy = self._random_spot()
        self.yaw = _facing(self.xy, (0.6, -0.38 if self.xy[1] < -0.2 else 0.0))

    # ------------------------------------------------------------------ helpers
    def u(self, bounds: tuple[float, float]) -> float:
        return float(self.rng.uniform(*bounds))

    def call(self, t: float, method: str, *args, **kwargs) -> None:
        self.calls.append(ScriptCall(round(float(t), 4), method, tuple(args), tuple(sorted(kwargs.items()))))

    def _random_spot(self) -> tuple[float, float]:
        x0, x1, y0, y1 = self.c.stand_region_m
        return float(self.rng.uniform(x0, x1)), float(self.rng.uniform(y0, y1))

    def _spot_near(self, point_xy, distance_m: float, region=None, spread_rad: float = 1.1) -> tuple[float, float]:
        """A standing spot in ``region`` (default: the stand region) about ``distance_m`` from
        ``point_xy``, within ``spread_rad`` of straight in front (+x) of it (the nearest the
        region allows)."""
        x0, x1, y0, y1 = region or self.c.stand_region_m
        best, best_err = None, np.inf
        for _ in range(24):
            angle = self.rng.uniform(-spread_rad, spread_rad)
            xy = (point_xy[0] + distance_m * math.cos(angle), point_xy[1] + distance_m * math.sin(angle))
            clipped = (min(max(xy[0], x0), x1), min(max(xy[1], y0), y1))
            err = abs(math.dist(clipped, point_xy) - distance_m)
            if err < best_err:
                best, best_err = clipped, err
        return float(best[0]), float(best[1])

    def _go_near(self, point_xy, distance_m: float, tolerance_m: float = 0.08, turn_rad: float = 0.0,
                 region=None, spread_rad: float = 1.1) -> None:
        """Walk to a spot ``distance_m`` from a point (unless already about there), facing it
        (``turn_rad`` = 0) or turned by ``turn_rad`` from it."""
        if abs(math.dist(self.xy, point_xy) - distance_m) <= tolerance_m and turn_rad == 0.0:
            return
        target = self._spot_near(point_xy, distance_m, region, spread_rad)
        yaw = _facing(target, point_xy) + turn_rad
        walk = math.dist(self.xy, target)
        if walk < 1e-3:
            return
        speed = self.u((0.5, 0.9))
        self.call(self.t, "walk_to", target, yaw=yaw, speed=speed)
        self.t += walk / speed + 0.4
        self.xy, self.yaw = target, yaw

    def _task_target(self, link: str | None) -> str:
        """Something task-related to watch: mostly the held link (= the hand on it), else the
        tool or the workpiece. (Looking down at the workpiece hides the face from the
        overhead camera more often than not, so the data would lose those frames.)"""
        if link is None:
            return str(self.rng.choice(["tool_tip", "screen", "workpiece"], p=[0.5, 0.3, 0.2]))
        return str(self.rng.choice([link, "tool_tip", "workpiece"], p=[0.7, 0.2, 0.1]))

    def _distraction(self) -> tuple[str, tuple]:
        """A script call that takes the eyes off the task: a point in the room (or "up").

        Mostly where the face stays within ``max_face_angle_rad`` of the camera, as in the
        paper's data (a gaze estimator needs to see the face), and at least
        ``min_distraction_rad`` from every task point and the person's hands.
        """
        c = self.c
        if self.rng.random() < 0.15:
            return "look_away", ("up",)
        eyes = np.array([self.xy[0], self.xy[1], self.dims.head_centre_height])
        to_camera = _unit(np.array(c.camera_position_m) - eyes)
        avoid = [_unit(np.array(p) - eyes) for p in (*_TASK_POINTS_M, *READY_PAD_CENTRES_M.values())]
        hidden_face_ok = self.rng.random() < c.hidden_face_share
        point = None
        for _ in range(50):
            yaw = self.yaw + self.rng.uniform(-1.35, 1.35)
            pitch = self.rng.uniform(-0.45, 0.75)  # + looks down
            direction = np.array([math.cos(pitch) * math.cos(yaw), math.cos(pitch) * math.sin(yaw), -math.sin(pitch)])
            if min(math.acos(float(np.clip(direction @ a, -1, 1))) for a in avoid) < c.min_distraction_rad:
                continue
            face = math.acos(float(np.clip(direction @ to_camera, -1, 1)))
            if face > c.max_face_angle_rad and not hidden_face_ok:
                continue
            point = eyes + direction * self.u((1.5, 3.0))
            break
        if point is None:
            return "look_away", ("up",)
        point[2] = max(point[2], 0.0)
        return "look_at", (tuple(round(float(v), 3) for v in point),)

    def _hand_for(self, link: str) -> str:
        """Mostly the hand on the link's side of the body, sometimes the other."""
        pad = READY_PAD_CENTRES_M[link]
        to_link = math.atan2(pad[1] - self.xy[1], pad[0] - self.xy[0])
        # the person's left is +90 degrees from the facing direction
        side = math.sin(to_link - self.yaw)
        natural = "left" if side > 0 else "right"
        if self.rng.random() < 0.2:
            return "left" if natural == "right" else "right"
        return natural

    def _pick_link(self) -> str:
        left = self.rng.random() < self.c.left_arm_share
        names = [n for n in GRASP_LINKS if n.startswith("left_" if left else "right_")]
        return str(self.rng.choice(names))

    def _pushes(self, hand: str, t0: float, t1: float) -> None:
        """Free guiding: back-and-forth pushes in random directions, with pauses."""
        t = t0
        while t < t1 - 0.3:
            leg = min(self.u((0.6, 1.8)), t1 - t)
            if self.rng.random() < 0.2:
                velocity = (0.0, 0.0, 0.0)
            else:
                direction = self.rng.normal(size=3)
                direction[2] *= 0.7
                direction /= np.linalg.norm(direction)
                velocity = tuple(round(float(v), 4) for v in direction * self.u(self.c.push_speed_mps))
            self.call(t, "guide", hand, velocity=velocity, duration=round(leg, 4))
            t += leg
            if velocity != (0.0, 0.0, 0.0) and t < t1 - 0.3 and self.rng.random() < 0.6:
                back = min(leg * self.u((0.7, 1.0)), t1 - t)
                self.call(t, "guide", hand, velocity=tuple(-v for v in velocity), duration=round(back, 4))
                t += back

    def _glances(self, t0: float, t1: float, watching: str) -> None:
        """Brief looks at other task points while attending (they must stay intentional)."""
        for _ in range(int(self.rng.integers(0, 3))):
            if t1 - t0 < 1.2:
                return
            t = self.u((t0 + 0.3, t1 - 0.8))
            target = str(self.rng.choice([p for p in TASK_POIS if p != watching]))
            self.call(t, "glance", target, duration=round(self.u((0.3, 0.7)), 3))

    def _reach_and_grasp(self, hand: str, link: str) -> float:
        """Reach from the cursor, grasp at the end; returns the grasp time."""
        reach = self.u(self.c.reach_s)
        self.call(self.t, "reach", hand, link, duration=round(reach, 3))
        t_grasp = self.t + reach + 0.05
        self.call(t_grasp, "grasp", hand)
        self.grasped_links.add(link)
        return t_grasp

    def _approach(self, link: str) -> None:
        pad = READY_PAD_CENTRES_M[link]
        self._go_near(pad[:2], self.u((0.4, 0.62)) * self.reach_m)

    # ------------------------------------------------------------------ interactions
    def guide(self, distracted: bool = False) -> None:
        link = self._pick_link()
        self._approach(link)
        hand = self._hand_for(link)
        watching = self._task_target(link)
        start = self.t
        self.call(self.t, "look_at", watching)
        t_grasp = self._reach_and_grasp(hand, link)
        detail = f"{hand} hand on {link}, watching {watching}"
        if distracted:
            t_away = t_grasp + self.u((0.8, 3.0))
            away = self.u(self.c.distraction_s)
            method, args = self._distraction()
            self.call(t_away, method, *args)
            self._glances(t_grasp, t_away, watching)
            t_end = t_away + away
            if self.rng.random() < 0.6:  # attention comes back while still holding
                t_end += self.u((0.8, 2.5))
                again = self._task_target(link)
                self.call(t_away + away, "look_at", again)
                self._glances(t_away + away, t_end, again)
                detail += f", {method} {args[0]} for {away:.1f} s, then back"
            else:
                detail += f", {method} {args[0]} for {away:.1f} s, lets go"
        else:
            t_end = t_grasp + self.u(self.c.hold_s)
            self._glances(t_grasp, t_end, watching)
        self._pushes(hand, t_grasp + 0.2, t_end)
        self.call(t_end, "release", hand, duration=round(self.u((0.5, 0.9)), 3))
        self.t = t_end + 0.9
        self.segments.append(Segment(start, self.t, "distracted" if distracted else "guide", detail))

    def blind(self) -> None:
        link = self._pick_link()
        self._approach(link)
        hand = self._hand_for(link)
        start = self.t
        method, args = self._distraction()
        self.call(max(0.0, self.t - 0.3), method, *args)
        t_grasp = self._reach_and_grasp(hand, link)
        t_end = t_grasp + self.u((1.5, 4.0))
        self._pushes(hand, t_grasp + 0.2, t_end)
        self.call(t_end, "release", hand, duration=round(self.u((0.5, 0.9)), 3))
        self.t = t_end + 0.9
        self.segments.append(Segment(start, self.t, "blind", f"{hand} hand on {link}, {method} {args[0]}"))

    def other_hand(self) -> None:
        link = self._pick_link()
        self._approach(link)
        hand = self._hand_for(link)
        other = "left" if hand == "right" else "right"
        start = self.t
        self.call(self.t, "look_at", self._task_target(link))
        t_grasp = self._reach_and_grasp(hand, link)
        t_end = t_grasp + self.u((2.5, 6.0))
        # the free hand comes up in front of the chest (as if holding something) and is watched
        t_raise = t_grasp + self.u((0.0, 1.0))
        side = 1.0 if other == "left" else -1.0
        forward = self.u((0.3, 0.45))
        lateral = side * self.u((0.1, 0.25))
        point = (self.xy[0] + forward * math.cos(self.yaw) - lateral * math.sin(self.yaw),
                 self.xy[1] + forward * math.sin(self.yaw) + lateral * math.cos(self.yaw),
                 self.dims.shoulder_height - self.u((0.0, 0.15)))
        self.call(t_raise, "reach", other, tuple(round(v, 3) for v in point), duration=0.8)
        self.call(t_raise + 0.4, "look_at", f"{other}_hand")
        self._pushes(hand, t_grasp + 0.2, t_end)
        self.call(t_end, "release", hand, duration=round(self.u((0.5, 0.9)), 3))
        self.call(t_end, "release", other, duration=0.8)
        self.t = t_end + 0.9
        self.segments.append(Segment(start, self.t, "other_hand", f"{hand} hand on {link}, watching the {other} hand"))

    def brush(self) -> None:
        """Reach for a point beyond a link, so the forearm or wrist brushes against it."""
        link = self._pick_link()
        self._approach(link)
        hand = self._hand_for(link)
        pad = np.array(READY_PAD_CENTRES_M[link])
        start = self.t
        away_from_person = np.array([pad[0] - self.xy[0], pad[1] - self.xy[1], 0.0])
        away_from_person /= np.linalg.norm(away_from_person)
        beyond = pad + away_from_person * self.u((0.12, 0.25)) + np.array([0.0, 0.0, -self.u((0.0, 0.12))])
        watch = self._task_target(None) if self.rng.random() < 0.6 else "away"
        if watch == "away":
            method, args = self._distraction()
            self.call(self.t, method, *args)
            watch = f"{method} {args[0]}"
        else:
            self.call(self.t, "look_at", watch)
        hold = self.u((1.5, 3.5))
        self.call(self.t, "reach", hand, tuple(round(float(v), 3) for v in beyond),
                  duration=round(self.u((0.8, 1.4)), 3))
        self.call(self.t + 1.4 + hold, "release", hand, duration=0.8)
        self.t += 1.4 + hold + 0.9
        self.segments.append(Segment(start, self.t, "brush", f"{hand} arm past {link}, watching {watch}"))

    def bump(self) -> None:
        """Torso or upper arm (elbow) pressed into a link: facing it, or side-on."""
        near_left = self.xy[1] > -0.15
        links = [n for n in BUMP_LINKS if n.startswith("left_") == near_left]
        link = str(self.rng.choice(links))
        part = str(self.rng.choice(BUMP_PARTS))
        turn = {"torso": float(self.rng.choice([0.0, math.pi])),  # chest or back first
                "right_upper_arm": math.pi / 2, "left_upper_arm": -math.pi / 2}[part]
        pad = READY_PAD_CENTRES_M[link]
        # from straight in front of the link, where the chest and upper arms meet its pads
        self._go_near(pad[:2], self.u((0.38, 0.5)), turn_rad=turn, region=self.c.bump_region_m, spread_rad=0.3)
        start = self.t
        if self.rng.random() < 0.5:
            watch = self._task_target(None)
            self.call(self.t, "look_at", watch)
        else:
            method, args = self._distraction()
            self.call(self.t, method, *args)
            watch = f"{method} {args[0]}"
        duration = self.u(self.c.bump_s)
        self.call(self.t + 0.2, "bump", part, link, duration=round(duration, 3),
                  push_m=round(self.u((0.03, 0.10)), 3), force_n=round(self.u((40.0, 120.0)), 1))
        self.t += 0.2 + duration + 0.3
        self.segments.append(Segment(start, self.t, "bump", f"{part} into {link}, watching {watch}"))

    def idle(self, bounds: tuple[float, float]) -> None:
        """Stand and look around: at the task or elsewhere (no touch)."""
        duration = self.u(bounds)
        if self.rng.random() < 0.5:
            self.call(self.t, "look_at", self._task_target(None))
        else:
            method, args = self._distraction()
            self.call(self.t, method, *args)
        self.t += duration

    # ------------------------------------------------------------------ the episode
    def plan(self) -> EpisodePlan:
        c = self.c
        self.call(0.0, "stand_at", self.xy, yaw=self.yaw)
        self.idle(c.lead_in_s)
        probabilities = c.mix.probabilities()
        while self.t < c.duration_s - 2.5:
            kind = KINDS[int(self.rng.choice(len(KINDS), p=probabilities))]
            if kind in ("guide", "distracted"):
                self.guide(distracted=kind == "distracted")
            else:
                getattr(self, kind)()
            self.idle(c.idle_s)
        # the episode may end in the middle of an interaction, as a 20 s video would
        calls = tuple(sorted((x for x in self.calls if x.t < c.duration_s), key=lambda x: x.t))
        segments = tuple(Segment(s.start_s, min(s.end_s, c.duration_s), s.kind, s.detail)
                         for s in self.segments if s.start_s < c.duration_s)
        task_pois = TASK_POIS + tuple(sorted(self.grasped_links))
        return EpisodePlan(self.build, c.duration_s, task_pois, c.fixation_jitter_rad, calls, segments)
