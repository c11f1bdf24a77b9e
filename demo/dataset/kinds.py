"""The interaction kinds (see :mod:`demo.dataset.planner`), each written on a :class:`Timeline`.

The held kinds (guide, distracted, blind, other_hand) share :meth:`Timeline.hold_link` and
differ in where the eyes are as the reach starts and what happens while holding.
"""
from __future__ import annotations

import math
from typing import Callable

import numpy as np

from .plans import Segment
from .timeline import Hold, Timeline

# Links a body part can press into (their pads sit at chest height).
BUMP_LINKS = ("right_wrist", "right_upper_forearm", "left_wrist", "left_upper_forearm")
BUMP_PARTS = ("torso", "right_upper_arm", "left_upper_arm")
# arm parts that press without a hand, and how the person turns to press with them (rad from
# facing the link: side-on for an elbow or upper arm, facing it for a forearm across the chest)
PRESS_TURN = {"right_elbow": math.pi / 2, "left_elbow": -math.pi / 2, "right_forearm": 0.0,
              "left_forearm": 0.0, "right_upper_arm": math.pi / 2, "left_upper_arm": -math.pi / 2}


def guide(tl: Timeline) -> None:
    """Grasp a link and guide the arm freely, watching the task (with glances)."""

    def hold(hand: str, link: str, t_grasp: float, watching: str) -> Hold:
        t_end = t_grasp + tl.u(tl.c.hold_s)
        tl.glances(t_grasp, t_end, watching)
        return Hold(t_end, f", watching {watching}")

    tl.hold_link("guide", tl.watch_task, hold)


def distracted(tl: Timeline) -> None:
    """Guiding, but the eyes go elsewhere in the middle of the touch while the hand keeps
    pushing; sometimes they come back (intentional again), sometimes the hand lets go first."""
    c = tl.c.distracted

    def hold(hand: str, link: str, t_grasp: float, watching: str) -> Hold:
        t_away = t_grasp + tl.u(c.away_after_s)
        away = tl.u(tl.c.distraction_s)
        method, args = tl.distraction(held=link)
        tl.call(t_away, method, *args)
        tl.glances(t_grasp, t_away, watching)
        t_end = t_away + away
        detail = f", watching {watching}, {method} {args[0]} for {away:.1f} s"
        toward = None
        # drawn only when asked for, so that episodes without it keep every later draw
        if c.toward_workpiece_share > 0 and link.startswith("right_") and tl.rng.random() < c.toward_workpiece_share:
            toward = (t_away, t_end, round(tl.u(c.toward_workpiece_speed_mps), 4))
            detail += ", pushing the tool toward the workpiece"
        if tl.rng.random() < c.back_share:  # attention comes back while still holding
            t_end += tl.u(c.hold_after_back_s)
            again = tl.task_target(link)
            tl.call(t_away + away, "look_at", again)
            tl.glances(t_away + away, t_end, again)
            return Hold(t_end, detail + ", then back", toward_workpiece=toward)
        return Hold(t_end, detail + ", lets go", toward_workpiece=toward)

    tl.hold_link("distracted", tl.watch_task, hold)


def blind(tl: Timeline) -> None:
    """Reach and hold while looking away from the start."""
    c = tl.c.blind

    def look_away(link: str) -> str:
        method, args = tl.distraction(held=link)
        tl.call(max(0.0, tl.t - c.look_away_lead_s), method, *args)
        return f"{method} {args[0]}"

    def hold(hand: str, link: str, t_grasp: float, looking: str) -> Hold:
        return Hold(t_grasp + tl.u(c.hold_s), f", {looking}")

    tl.hold_link("blind", look_away, hold)


def other_hand(tl: Timeline) -> None:
    """Hold with one hand while watching the other, raised hand (the paper's reason for gating
    the hands' gaze angles)."""
    c = tl.c.other_hand

    def hold(hand: str, link: str, t_grasp: float, watching: str) -> Hold:
        other = "left" if hand == "right" else "right"
        t_end = t_grasp + tl.u(c.hold_s)
        # the free hand comes up out to the side, away from the robot (as if holding something), and is
        # watched; where, in the camera's image, the eyes on it do not run across the task or the
        # held link (as a distraction's must not). When none of ``tries`` draws does, the hand
        # still comes up, but the eyes go to a distraction instead: watching it would look like
        # watching the task, and the touch is unintentional either way.
        t_raise = t_grasp + tl.u(c.raise_after_s)
        side = 1.0 if other == "left" else -1.0
        eyes = tl.eyes_m()
        best, best_angle = None, -1.0
        for _ in range(c.tries):
            forward = tl.u(c.forward_m)
            lateral = side * tl.u(c.lateral_m)
            point = np.array([tl.xy[0] + forward * math.cos(tl.yaw) - lateral * math.sin(tl.yaw),
                              tl.xy[1] + forward * math.sin(tl.yaw) + lateral * math.cos(tl.yaw),
                              tl.dims.shoulder_height - tl.u(c.below_shoulder_m)])
            angle = tl.image_angle_off_task(eyes, point, held=link)
            if angle > best_angle:
                best, best_angle = point, angle
            if angle >= tl.c.min_distraction_image_rad:
                break
        tl.call(t_raise, "reach", other, tuple(round(float(v), 3) for v in best), duration=c.raise_s)
        if best_angle >= tl.c.min_distraction_image_rad:
            tl.call(t_raise + c.look_after_raise_s, "look_at", f"{other}_hand")
            return Hold(t_end, f", watching the {other} hand", ((other, c.lower_s),))
        method, args = tl.distraction(held=link)
        tl.call(t_raise + c.look_after_raise_s, method, *args)
        detail = f", the {other} hand raised (no spot off the task to watch it), {method} {args[0]}"
        return Hold(t_end, detail, ((other, c.lower_s),))

    tl.hold_link("other_hand", tl.watch_task, hold)


def brush(tl: Timeline) -> None:
    """Reach for a point beyond a link, so the forearm or wrist brushes against it."""
    c = tl.c.brush
    link, hand = tl.step_up_to_link()
    pad = np.array(tl.points.pads_m[link])
    start = tl.t
    away_from_person = np.array([pad[0] - tl.xy[0], pad[1] - tl.xy[1], 0.0])
    away_from_person /= np.linalg.norm(away_from_person)
    beyond = pad + away_from_person * tl.u(c.beyond_m) + np.array([0.0, 0.0, -tl.u(c.below_m)])
    watch = tl.look_somewhere(c.task_watch_share)
    hold = tl.u(c.hold_s)
    tl.call(tl.t, "reach", hand, tuple(round(float(v), 3) for v in beyond), duration=round(tl.u(c.reach_s), 3))
    reached = c.reach_s[1]  # the arm is held out once the longest reach would be done
    tl.call(tl.t + reached + hold, "release", hand, duration=c.release_s)
    tl.t += reached + hold + tl.c.holding.after_release_s
    tl.segments.append(Segment(start, tl.t, "brush", f"{hand} arm past {link}, watching {watch}"))


def bump(tl: Timeline) -> None:
    """Torso or upper arm (elbow) pressed into a link, facing it or side-on, looking at the
    task or away (the paper's Fig. 8)."""
    c = tl.c.bump
    near_left = tl.xy[1] > c.left_arm_above_y_m
    links = [n for n in BUMP_LINKS if n.startswith("left_") == near_left]
    link = str(tl.rng.choice(links))
    part = str(tl.rng.choice(BUMP_PARTS))
    # the torso's chest-or-back draw is made whatever the part (moving it would change every later draw)
    turn = {"torso": float(tl.rng.choice([0.0, math.pi])),
            "right_upper_arm": math.pi / 2, "left_upper_arm": -math.pi / 2}[part]
    pad = tl.points.pads_m[link]
    # from straight in front of the link, where the chest and upper arms meet its pads
    tl.go_near(pad[:2], tl.u(c.distance_m), turn_rad=turn, region=tl.c.bump_region_m, spread_rad=c.spread_rad)
    start = tl.t
    watch = tl.look_somewhere(c.task_watch_share)
    duration = tl.u(tl.c.bump_s)
    tl.call(tl.t + c.start_s, "bump", part, link, duration=round(duration, 3),
            push_m=round(tl.u(c.push_m), 3), force_n=round(tl.u(c.force_n), 1))
    tl.t += c.start_s + duration + c.after_s
    tl.segments.append(Segment(start, tl.t, "bump", f"{part} into {link}, watching {watch}"))


def phantom(tl: Timeline) -> None:
    """A pad touched by someone else, or stuck on, while the user attends to the task: a touch,
    the gaze on a task point, and no hand of the user's near it. Unintentional."""
    from demo.cell.landmarks import ready_landmarks

    c = tl.c.phantom
    pads = ready_landmarks().pad_names
    link = str(tl.rng.choice(sorted(pads)))
    pad = str(tl.rng.choice(pads[link]))
    start, duration = tl.t, tl.u(c.duration_s)
    watch = tl.look_somewhere(c.task_watch_share)
    tl.faults.append((start, f"pad_stuck_on:{pad}@{start:.3f}-{start + duration:.3f}"))
    tl.t += duration
    tl.segments.append(Segment(start, tl.t, "phantom", f"{pad} touched by nobody near, watching {watch}"))


def _near_arm_link(tl: Timeline) -> str:
    near_left = tl.xy[1] > tl.c.bump.left_arm_above_y_m
    return str(tl.rng.choice([n for n in BUMP_LINKS if n.startswith("left_") == near_left]))


def press(tl: Timeline) -> None:
    """An elbow, forearm or upper arm pressed against a link while the user mostly watches the
    task: touched, attending, no hand on it. Unintentional."""
    c = tl.c.press
    link = _near_arm_link(tl)
    part = str(tl.rng.choice(sorted(PRESS_TURN)))
    pad = tl.points.pads_m[link]
    tl.go_near(pad[:2], tl.u(c.distance_m), turn_rad=PRESS_TURN[part], region=tl.c.bump_region_m,
               spread_rad=c.spread_rad)
    start = tl.t
    watch = tl.look_somewhere(c.task_watch_share)
    duration = tl.u(c.press_s)
    tl.call(tl.t + c.start_s, "bump", part, link, duration=round(duration, 3),
            push_m=round(tl.u(c.push_m), 3), force_n=round(tl.u(c.force_n), 1))
    tl.t += c.start_s + duration + c.after_s
    tl.segments.append(Segment(start, tl.t, "press", f"{part} against {link}, watching {watch}"))


def lean(tl: Timeline) -> None:
    """An elbow resting on a link, lightly and long, the eyes on the task. Unintentional."""
    c = tl.c.lean
    link = _near_arm_link(tl)
    hand = str(tl.rng.choice(["right", "left"]))
    tl.go_near(tl.points.pads_m[link][:2], tl.u(c.distance_m), turn_rad=PRESS_TURN[f"{hand}_elbow"],
               region=tl.c.bump_region_m, spread_rad=c.spread_rad)
    start = tl.t
    watch = tl.look_somewhere(c.task_watch_share)
    duration = tl.u(c.rest_s)
    tl.call(tl.t, "rest_elbow", hand, link, duration=round(duration, 3), force_n=round(tl.u(c.force_n), 1))
    tl.t += duration + c.after_s
    tl.segments.append(Segment(start, tl.t, "lean", f"{hand} elbow resting on {link}, watching {watch}"))


def idle(tl: Timeline, bounds: tuple[float, float]) -> None:
    """Stand and look around: at the task or elsewhere (no touch)."""
    duration = tl.u(bounds)
    tl.look_somewhere(tl.c.attention.idle_task_share)
    tl.t += duration


INTERACTIONS: dict[str, Callable[[Timeline], None]] = {
    "guide": guide, "distracted": distracted, "blind": blind, "other_hand": other_hand, "brush": brush, "bump": bump,
    "phantom": phantom, "press": press, "lean": lean,
}
