"""The GUI's person: the distracted-guidance storyboard as a script written while it runs.

:class:`LiveGuidance` turns the window's person commands (look away / back, bump) into script
actions at the current time; the session calls ``update(t)`` every pipeline frame so the person
keeps sweeping the tool along the workpiece in between.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from demo.gui.controls import Command
from demo.scenarios import Scenario
from demo.script import Script

Point = tuple[float, float, float]


@dataclass(frozen=True)
class LiveGuidanceConfig:
    """The GUI's person: the distracted-guidance storyboard, open-ended (SI units)."""

    build: str = "male_p50"
    stand_xy: tuple[float, float] = (1.15, -0.55)
    stand_yaw: float = math.pi
    hand: str = "right"
    grasp_link: str = "right_lower_forearm"
    sweep_velocity_m_s: Point = (0.025, 0.0, 0.0)  # along the workpiece's length, then back
    sweep_s: float = 4.5
    look_away: str = "left"
    push_speed_m_s: float = 0.05   # distracted, the hand keeps pushing toward the workpiece
    push_s: float = 4.0
    home_poi: str = "interactive_home"  # the tool tip's start: where the tool returns after D
    return_speed_m_s: float = 0.04
    return_s: float = 3.0
    # a bump as in ``body_collision`` (its push and force), from a stance that reaches the arm
    # wherever the guiding left it: from (1.35, -0.95) the torso never touched it
    bump_stand_xy: tuple[float, float] = (1.15, -0.7)
    bump_part: str = "torso"
    bump_link: str = "right_lower_forearm"
    bump_push_m: float = 0.15
    bump_force_n: float = 60.0
    bump_s: float = 4.0
    walk_s: float = 1.0            # to the bump's stance and back
    release_s: float = 0.6
    reach_s: float = 1.2
    session_s: float = 1800.0      # the script's end; the session usually ends by a key first


class LiveGuidance:
    """A :class:`~demo.script.Script` written while it runs.

    :class:`~demo.human.person.ScriptedHuman` reads the script's running actions at every control tick,
    so an action added at the current time (never earlier: the past is the ground truth already
    recorded) takes effect at the next tick. Sweeps are added one at a time when the previous
    one ends, so a command never has to cancel a scheduled action.

    Phases: "approach" (standing, reaching, grasping), "guiding", "distracted", "bumping".
    Commands outside "guiding"/"distracted" are ignored (their note says so).
    """

    def __init__(self, config: LiveGuidanceConfig | None = None):
        self.config = config or LiveGuidanceConfig()
        self.script: Script | None = None
        self.phase = "approach"
        self._now = 0.0
        self._resume_at = 0.0      # when the current scripted segment hands over to sweeping
        self._segment_end = 0.0    # when the running guide ends and the next sweep is due
        self._sweep_sign = 1.0

    def scenario(self) -> Scenario:
        """The case runner's scenario: its script is this live one, started with the case's seed."""
        return Scenario("interactive", "Interactive guidance (phri-demo gui)", self.start, build=self.config.build)

    def attach(self, world) -> None:
        """Register the home point (the tool tip's position now, at the ready pose) in the world."""
        home = world.pois.position("tool_tip")
        world.pois.register(self.config.home_poi, lambda: home.copy())

    def start(self, seed: int | np.random.Generator = 0) -> Script:
        """The opening (as in ``distracted_guidance``): stand beside the robot, reach, grasp, then
        sweep the tool along the workpiece while watching it."""
        c = self.config
        grasp_t = 0.6 + c.reach_s + 0.2
        guide_t = grasp_t + 0.4
        self.script = (Script(seed)
                       .at(0.0).stand_at(c.stand_xy, yaw=c.stand_yaw).look_at("tool_tip")
                       .at(0.6).reach(c.hand, c.grasp_link, duration=c.reach_s)
                       .at(grasp_t).grasp(c.hand)
                       .at(guide_t).look_at("workpiece").guide(c.hand, velocity=c.sweep_velocity_m_s,
                                                                duration=c.sweep_s)
                       .end_at(c.session_s))
        self.phase, self._now = "approach", 0.0
        self._resume_at, self._segment_end, self._sweep_sign = guide_t, guide_t + c.sweep_s, -1.0
        return self.script

    def update(self, t: float) -> None:
        """Keep the person busy: end the scripted segments, add the next sweep when one ends."""
        self._advance(t)
        if self.phase in ("approach", "bumping") and t >= self._resume_at:
            self.phase = "guiding"
        if self.phase == "guiding" and t >= self._segment_end:
            c = self.config
            velocity = tuple(self._sweep_sign * v for v in c.sweep_velocity_m_s)
            self.script.at(t).guide(c.hand, velocity=velocity, duration=c.sweep_s)
            self._segment_end, self._sweep_sign = t + c.sweep_s, -self._sweep_sign

    def apply(self, command: Command, t: float) -> str:
        """Add the actions of a person command at time ``t``; returns a note for the status line."""
        self._advance(t)
        c = self.config
        if command is Command.TOGGLE_ATTENTION:
            if self.phase == "guiding":
                self.script.at(t).look_away(c.look_away).guide(
                    c.hand, toward="workpiece", speed=c.push_speed_m_s, duration=c.push_s)
                self.phase = "distracted"
                return "looks away, keeps pushing toward the workpiece"
            if self.phase == "distracted":
                self.script.at(t).look_at("workpiece")
                self._go_home(t)
                self.phase = "guiding"
                return "looks back at the workpiece"
        elif command is Command.BUMP:
            if self.phase in ("guiding", "distracted"):
                walk_t = t + c.release_s
                bump_t = walk_t + c.walk_s
                back_t = bump_t + c.bump_s
                reach_t = back_t + c.walk_s
                grasp_t = reach_t + c.reach_s + 0.2
                resume_t = grasp_t + 0.4
                (self.script.at(t).release(c.hand, duration=c.release_s)
                 .at(walk_t).walk_to(c.bump_stand_xy, yaw=c.stand_yaw)
                 .at(bump_t).bump(c.bump_part, c.bump_link, duration=c.bump_s, push_m=c.bump_push_m,
                                  force_n=c.bump_force_n)
                 .at(back_t).walk_to(c.stand_xy, yaw=c.stand_yaw)
                 .at(reach_t).reach(c.hand, c.grasp_link, duration=c.reach_s)
                 .at(grasp_t).grasp(c.hand).look_at("workpiece"))
                self._go_home(resume_t)
                self.phase, self._resume_at = "bumping", resume_t
                return f"lets go, bumps the arm with the {c.bump_part}, comes back and grasps again"
        else:
            raise ValueError(f"LiveGuidance.apply: {command} is not a command for the person")
        return f"ignored ({self.phase}): wait until the person guides the arm"

    def _go_home(self, t: float) -> None:
        """Guide the tool back to the home point, then sweep along the workpiece again."""
        c = self.config
        self.script.at(t).guide(c.hand, toward=c.home_poi, speed=c.return_speed_m_s, duration=c.return_s)
        self._segment_end, self._sweep_sign = t + c.return_s, 1.0

    def _advance(self, t: float) -> None:
        if self.script is None:
            raise RuntimeError("LiveGuidance: call start(seed) first (the case runner does)")
        if t < self._now:
            raise ValueError(f"LiveGuidance: time went back from {self._now} s to {t} s")
        self._now = float(t)
