"""One episode's person on a moving time cursor: where they stand, what they watch, and the
steps the interactions of :mod:`demo.dataset.kinds` are made of."""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from types import MappingProxyType
from typing import Callable, Mapping

import numpy as np

from demo.cell.camera import look_at
from demo.cell.landmarks import Point, ready_landmarks
from demo.human.builds import BodyDimensions
from pipeline.features import angle_between_2d

from .episode_config import EpisodeConfig
from .plans import ScriptCall, Segment

TASK_POIS = ("tool_tip", "workpiece", "screen")
# Links within reach from the camera's view of the user. Links nearer the robot's body
# (shoulders, elbows) are out of reach from where the camera sees the whole person; the hand
# links' single pad faces away from a person in front, and their names would clash with the
# person's own hands ("left_hand" in a script is the palm).
GRASP_LINKS = ("right_upper_forearm", "right_lower_forearm", "right_wrist",
               "left_upper_forearm", "left_lower_forearm", "left_wrist")
_STILL = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class CellPoints:
    """What the planner uses of the cell in the robot's ready pose (m, world)."""

    pads_m: Mapping[str, Point]  # GRASP_LINKS -> centre of the link's pads
    task_m: Mapping[str, Point]  # TASK_POIS -> point


@functools.lru_cache(maxsize=None)
def ready_points_m() -> CellPoints:
    """The world's pad centres and task points, to the millimetre.

    The committed data was drawn with millimetre values; the world's own differ in the last
    bits (up to 0.4 mm: float32 kinematics), enough to change every episode, and could differ
    between PyBullet builds. Rounded, plans stay those of the data. ``+ 0.0`` turns a rounded
    -0.0 (the screen's y is -3e-18) into 0.0.
    """
    marks = ready_landmarks()

    def mm(point: Point) -> Point:
        return tuple(round(v, 3) + 0.0 for v in point)

    return CellPoints(MappingProxyType({link: mm(marks.pad_centres_m[link]) for link in GRASP_LINKS}),
                      MappingProxyType({poi: mm(marks.pois_m[poi]) for poi in TASK_POIS}))


@dataclass(frozen=True)
class Hold:
    """What a held interaction did while holding: when it lets go, the rest of its segment's
    detail, and other hands to release with it (hand, duration of the release)."""

    end_s: float
    detail: str
    also_release: tuple[tuple[str, float], ...] = ()
    # (t0, t1, speed m/s): the hand pushes the tool toward the workpiece then, not at random
    toward_workpiece: tuple[float, float, float] | None = None


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def image_angle_rad(camera_R: np.ndarray, camera_eye: np.ndarray, origin: np.ndarray, a: np.ndarray,
                    b: np.ndarray) -> float:
    """Angle in the camera image between the directions from ``origin`` to ``a`` and to ``b``
    (world points; ``camera_R`` has the camera's right, down, forward axes as columns), as the
    pipeline measures gaze angles; 0 where undefined. Uniform focal length and principal point
    do not change image angles, so the pose alone decides."""
    cam = (np.vstack([origin, a, b]) - camera_eye) @ camera_R
    uv = cam[:, :2] / cam[:, 2:3]
    (ux, uy), (vx, vy) = uv[1] - uv[0], uv[2] - uv[0]
    angle = angle_between_2d(float(ux), float(uy), float(vx), float(vy))
    return 0.0 if math.isnan(angle) else angle


def facing_yaw(xy, target_xy) -> float:
    return math.atan2(target_xy[1] - xy[1], target_xy[0] - xy[0])


class Timeline:
    """Writes one episode's script calls on a moving time cursor ``t``."""

    def __init__(self, rng: np.random.Generator, config: EpisodeConfig):
        self.rng, self.c = rng, config
        self.points = ready_points_m()
        self._camera_pose = (look_at(config.camera_position_m, config.camera_target_m)[:3, :3],
                             np.array(config.camera_position_m))
        self.build = str(rng.choice(list(config.builds)))
        self.dims = BodyDimensions.from_build(self.build)
        self.reach_m = self.dims.upper_arm + self.dims.forearm + config.holding.palm_share * self.dims.hand
        self.calls: list[ScriptCall] = []
        self.segments: list[Segment] = []
        self.grasped_links: set[str] = set()
        self.faults: list[tuple[float, str]] = []  # (start, fault spec) of the episode's sensor faults
        self.t = 0.0
        self.xy = self.random_spot()
        walking = config.walking
        facing = self.points.task_m["tool_tip"] if self.xy[1] < walking.face_tool_below_y_m else walking.front_xy_m
        self.yaw = facing_yaw(self.xy, facing)

    # ------------------------------------------------------------------ writing
    def u(self, bounds: tuple[float, float]) -> float:
        return float(self.rng.uniform(*bounds))

    def call(self, t: float, method: str, *args, **kwargs) -> None:
        self.calls.append(ScriptCall(round(float(t), 4), method, tuple(args), tuple(sorted(kwargs.items()))))

    # ------------------------------------------------------------------ standing and walking
    def random_spot(self) -> tuple[float, float]:
        x0, x1, y0, y1 = self.c.stand_region_m
        return float(self.rng.uniform(x0, x1)), float(self.rng.uniform(y0, y1))

    def spot_near(self, point_xy, distance_m: float, region, spread_rad: float) -> tuple[float, float]:
        """A standing spot in ``region`` about ``distance_m`` from ``point_xy``, within
        ``spread_rad`` of straight in front (+x) of it (the nearest the region allows)."""
        x0, x1, y0, y1 = region
        best, best_err = None, np.inf
        for _ in range(self.c.walking.spot_tries):
            angle = self.rng.uniform(-spread_rad, spread_rad)
            xy = (point_xy[0] + distance_m * math.cos(angle), point_xy[1] + distance_m * math.sin(angle))
            clipped = (min(max(xy[0], x0), x1), min(max(xy[1], y0), y1))
            err = abs(math.dist(clipped, point_xy) - distance_m)
            if err < best_err:
                best, best_err = clipped, err
        return float(best[0]), float(best[1])

    def go_near(self, point_xy, distance_m: float, turn_rad: float = 0.0, region=None,
                spread_rad: float | None = None) -> None:
        """Walk to a spot ``distance_m`` from a point (unless already about there), facing it
        (``turn_rad`` = 0) or turned by ``turn_rad`` from it. Defaults: the stand region and
        the walking spread."""
        walking = self.c.walking
        if abs(math.dist(self.xy, point_xy) - distance_m) <= walking.arrived_m and turn_rad == 0.0:
            return
        target = self.spot_near(point_xy, distance_m, region or self.c.stand_region_m,
                                walking.spread_rad if spread_rad is None else spread_rad)
        yaw = facing_yaw(target, point_xy) + turn_rad
        walk = math.dist(self.xy, target)
        if walk < walking.min_walk_m:
            return
        speed = self.u(walking.speed_mps)
        self.call(self.t, "walk_to", target, yaw=yaw, speed=speed)
        self.t += walk / speed + walking.settle_s
        self.xy, self.yaw = target, yaw

    # ------------------------------------------------------------------ the eyes
    def task_target(self, link: str | None) -> str:
        """Something task-related to watch: mostly the held link (= the hand on it), else the
        tool or the workpiece. (Looking down at the workpiece hides the face from the
        overhead camera more often than not, so the data would lose those frames.)"""
        attention = self.c.attention
        if link is None:
            return str(self.rng.choice(["tool_tip", "screen", "workpiece"], p=list(attention.free_watch_p)))
        return str(self.rng.choice([link, "tool_tip", "workpiece"], p=list(attention.holding_watch_p)))

    def eyes_m(self) -> np.ndarray:
        return np.array([self.xy[0], self.xy[1], self.dims.head_centre_height])

    def image_angle_off_task(self, eyes: np.ndarray, looked_at: np.ndarray, held: str | None = None) -> float:
        """Smallest angle in the camera's image between the line of sight from ``eyes`` to
        ``looked_at`` and the direction from the eyes to a task point, or to the ``held`` link
        (the touching hand lies on it, and the method's hand points of interest count) (rad)."""
        R, eye = self._camera_pose
        points = [*self.points.task_m.values(), *([self.points.pads_m[held]] if held else [])]
        return min(image_angle_rad(R, eye, eyes, looked_at, np.array(q)) for q in points)

    def distraction(self, held: str | None = None) -> tuple[str, tuple]:
        """A script call that takes the eyes off the task: a point in the room (or "up").

        Mostly where the face stays within ``max_face_angle_rad`` of the camera, as in the
        paper's data (a gaze estimator needs to see the face), at least
        ``min_distraction_rad`` from every task point and the robot's links, and in the camera's
        image at least ``min_distraction_image_rad`` from the direction of every task point and
        of the ``held`` link, if any.
        """
        c, d = self.c, self.c.distraction
        if self.rng.random() < d.look_up_share:
            return "look_away", ("up",)
        eyes = self.eyes_m()
        to_camera = _unit(np.array(c.camera_position_m) - eyes)
        avoid = [_unit(np.array(p) - eyes) for p in (*self.points.task_m.values(), *self.points.pads_m.values())]
        hidden_face_ok = self.rng.random() < c.hidden_face_share
        point = None
        for _ in range(d.tries):
            yaw = self.yaw + self.rng.uniform(-d.yaw_spread_rad, d.yaw_spread_rad)
            pitch = self.rng.uniform(*d.pitch_rad)  # + looks down
            direction = np.array([math.cos(pitch) * math.cos(yaw), math.cos(pitch) * math.sin(yaw), -math.sin(pitch)])
            if min(math.acos(float(np.clip(direction @ a, -1, 1))) for a in avoid) < c.min_distraction_rad:
                continue
            face = math.acos(float(np.clip(direction @ to_camera, -1, 1)))
            if face > c.max_face_angle_rad and not hidden_face_ok:
                continue
            if self.image_angle_off_task(eyes, eyes + 0.3 * direction, held) < c.min_distraction_image_rad:
                continue
            point = eyes + direction * self.u(d.distance_m)
            break
        if point is None:
            return "look_away", ("up",)
        point[2] = max(point[2], 0.0)  # not below the floor
        return "look_at", (tuple(round(float(v), 3) for v in point),)

    def watch_task(self, link: str | None) -> str:
        """Look at a task target (see :meth:`task_target`) from now on; returns it."""
        watching = self.task_target(link)
        self.call(self.t, "look_at", watching)
        return watching

    def look_somewhere(self, task_share: float) -> str:
        """From now on watch the task (a ``task_share`` of the time) or a distraction; returns
        what the eyes are on, for a segment's detail."""
        if self.rng.random() < task_share:
            return self.watch_task(None)
        method, args = self.distraction()
        self.call(self.t, method, *args)
        return f"{method} {args[0]}"

    def glances(self, t0: float, t1: float, watching: str) -> None:
        """Brief looks at other task points while attending (they must stay intentional)."""
        attention = self.c.attention
        for _ in range(int(self.rng.integers(0, attention.max_glances + 1))):
            if t1 - t0 < attention.min_glance_span_s:
                return
            t = self.u((t0 + attention.glance_after_start_s, t1 - attention.glance_before_end_s))
            target = str(self.rng.choice([p for p in TASK_POIS if p != watching]))
            self.call(t, "glance", target, duration=round(self.u(attention.glance_s), 3))

    # ------------------------------------------------------------------ hands on a link
    def pick_link(self) -> str:
        left = self.rng.random() < self.c.left_arm_share
        names = [n for n in GRASP_LINKS if n.startswith("left_" if left else "right_")]
        return str(self.rng.choice(names))

    def hand_for(self, link: str) -> str:
        """Mostly the hand on the link's side of the body, sometimes the other."""
        pad = self.points.pads_m[link]
        to_link = math.atan2(pad[1] - self.xy[1], pad[0] - self.xy[0])
        # the person's left is +90 degrees from the facing direction
        side = math.sin(to_link - self.yaw)
        natural = "left" if side > 0 else "right"
        if self.rng.random() < self.c.holding.cross_hand_share:
            return "left" if natural == "right" else "right"
        return natural

    def step_up_to_link(self) -> tuple[str, str]:
        """Pick a link, walk to within arm's reach of it and pick the hand: (link, hand)."""
        link = self.pick_link()
        pad = self.points.pads_m[link]
        self.go_near(pad[:2], self.u(self.c.holding.approach_reach_share) * self.reach_m)
        return link, self.hand_for(link)

    def reach_and_grasp(self, hand: str, link: str) -> float:
        """Reach from the cursor, grasp at the end; returns the grasp time."""
        reach = self.u(self.c.reach_s)
        self.call(self.t, "reach", hand, link, duration=round(reach, 3))
        t_grasp = self.t + reach + self.c.holding.grasp_after_reach_s
        self.call(t_grasp, "grasp", hand)
        self.grasped_links.add(link)
        return t_grasp

    def pushes(self, hand: str, t0: float, t1: float) -> None:
        """Free guiding: back-and-forth pushes in random directions, with pauses."""
        pushing = self.c.pushing
        t = t0
        while t < t1 - pushing.min_leg_s:
            leg = min(self.u(pushing.leg_s), t1 - t)
            if self.rng.random() < pushing.pause_share:
                velocity = _STILL
            else:
                direction = self.rng.normal(size=3)
                direction[2] *= pushing.vertical_scale
                direction /= np.linalg.norm(direction)
                velocity = tuple(round(float(v), 4) for v in direction * self.u(self.c.push_speed_mps))
            self.call(t, "guide", hand, velocity=velocity, duration=round(leg, 4))
            t += leg
            if velocity != _STILL and t < t1 - pushing.min_leg_s and self.rng.random() < pushing.back_share:
                back = min(leg * self.u(pushing.back_leg_share), t1 - t)
                self.call(t, "guide", hand, velocity=tuple(-v for v in velocity), duration=round(back, 4))
                t += back

    def hold_link(self, kind: str, attend: Callable[[str], str],
                  hold: Callable[[str, str, float, str], Hold]) -> None:
        """One held interaction: step up to a link, ``attend(link)`` (the eyes as the reach
        starts; returns what they are on), reach and grasp, ``hold(hand, link, t_grasp,
        attending)`` (the rest of the eyes' story while holding), guiding pushes until the
        release, and the segment."""
        holding = self.c.holding
        link, hand = self.step_up_to_link()
        start = self.t
        attending = attend(link)
        t_grasp = self.reach_and_grasp(hand, link)
        held = hold(hand, link, t_grasp, attending)
        if held.toward_workpiece is None:
            self.pushes(hand, t_grasp + holding.push_after_grasp_s, held.end_s)
        else:
            t0, t1, speed = held.toward_workpiece
            self.pushes(hand, t_grasp + holding.push_after_grasp_s, t0)
            self.call(t0, "guide", hand, toward="workpiece", speed=speed, duration=round(t1 - t0, 4))
            self.pushes(hand, t1, held.end_s)
        self.call(held.end_s, "release", hand, duration=round(self.u(holding.release_s), 3))
        for other, duration in held.also_release:
            self.call(held.end_s, "release", other, duration=duration)
        self.t = held.end_s + holding.after_release_s
        self.segments.append(Segment(start, self.t, kind, f"{hand} hand on {link}{held.detail}"))
