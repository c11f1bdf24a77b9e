"""A scripted person in the world: runs a :class:`~demo.script.Script` on an :class:`~demo.human.avatar.Avatar`.

    human = ScriptedHuman(world, script, build="female_p50")
    world.step(1000)                 # the human acts from the world's pre-step hook
    human.intent(world.t)            # ground truth, from the script alone
    human.interaction_force()        # (3,) N on the robot: grasp springs + body contacts
    human.reach_misses               # reaches and grasps that ended off their pad (ReachMiss)

Every physics step the hook carries the body's weight, steers the pelvis and applies the
grasping hands' spring forces (:mod:`demo.human.hand_force`); every ``control_period_s`` it reads the
script and hands each channel's running action to the driver of that channel: the body
(:mod:`~demo.human.body_driver`: the pelvis pose), each hand (:mod:`~demo.human.hand_driver`: the palm,
by inverse kinematics) and the gaze (:mod:`~demo.human.gaze_driver`: the neck angles); the body
and the hands tell each other what they need through one :class:`~demo.human.coupling.Coupling`
(the hands' holds, how much closer to step, a bump's arm posture, the reaches that missed). Script times
are the world's clock: create the human at t = 0. All positions are world (m); times are the
world's (s).
"""
from __future__ import annotations

import math
from typing import Protocol

import numpy as np

from demo.human.avatar import HANDS, Avatar, AvatarConfig
from demo.human.body_driver import BodyDriver, starting_pose
from demo.human.builds import BodyBuild
from demo.human.config import HumanConfig
from demo.human.coupling import Coupling, ReachMiss
from demo.human.gaze_driver import GazeDriver
from demo.human.hand_driver import HandDriver
from demo.human.palm_anchor import RobotSurface
from demo.human.targets import Targets
from demo.script import Action, Bump, Grasp, Script


class ChannelDriver(Protocol):
    """What the person asks of the driver of one script channel."""

    channel: str
    action: Action | None  # the action it runs (None: none yet, or the channel is idle)

    def target_names(self, action: Action) -> list[str]: ...
    def start(self, action: Action | None, t: float) -> None: ...
    def drive(self, t: float, dt: float) -> None: ...


class ScriptedHuman:
    """One avatar driven by one script inside a ``demo.cell.world.World``."""

    def __init__(self, world, script: Script, build: str | BodyBuild = "male_p50",
                 config: HumanConfig | None = None, avatar_config: AvatarConfig | None = None,
                 start_xy=(1.3, -0.6), start_yaw: float = math.pi):
        self.world, self.script = world, script
        self.config = config or HumanConfig()
        self.client = world.client
        self.robot = world.robot
        start_xy, start_yaw = starting_pose(script, start_xy, start_yaw)
        self.avatar = Avatar(self.client, build, avatar_config, xy=start_xy, yaw=start_yaw)
        self.avatar.collide_only_with([self.robot.body_id])
        # the pads feel the body beyond the fingertip range (see demo.cell.skin)
        world.skin.add_person(self.avatar.body_id, [self.avatar.link_index(f"{h}_hand") for h in HANDS])
        targets = Targets(world.pois, self.robot, self.avatar)
        surface = RobotSurface(self.robot, self.avatar, self.config.palm_gap_m)
        self._coupling = Coupling()
        self.grasps = self._coupling.grasps  # hand -> its hold on the robot (GraspForce), in grasping order
        self._body = BodyDriver(self.avatar, self.robot, self.config, self._coupling, start_xy, start_yaw)
        self._gaze = GazeDriver(self.avatar, targets, self.config)
        hands = [HandDriver(hand, self.avatar, self.robot, surface, targets, self._coupling, self.config)
                 for hand in HANDS]
        # Starts, then drives, run in this order every control tick.
        self._drivers: tuple[ChannelDriver, ...] = (self._body, *hands, self._gaze)
        self._check_targets(targets)
        self._tick_every = max(1, int(round(self.config.control_period_s / world.dt)))
        self._steps = 0
        self._gaze.face(script.gaze_target(0.0))
        world.add_pre_step_hook(self._pre_step)

    # ------------------------------------------------------------------ public
    @property
    def contact_force(self) -> np.ndarray:
        """(3,) N the body's contacts exert on the robot, as of the last control tick."""
        return self._body.contact_force

    @property
    def reach_misses(self) -> list[ReachMiss]:
        """Reaches that ended, and grasps that started, off their pad (by more than
        ``HumanConfig.reach_miss_m``), in time order: each also gave a warning."""
        return list(self._coupling.reach_misses)

    def intent(self, t: float) -> bool:
        """Ground truth: is the touch intentional at ``t``? (from the script, never observed)"""
        return self.script.intent(t)

    def grasp_force(self) -> np.ndarray:
        """(3,) N: the grasping hands' spring forces on the robot, last physics step."""
        total = np.zeros(3)
        for grasp in self.grasps.values():
            total += grasp.last_force
        return total

    def interaction_force(self) -> np.ndarray:
        """(3,) N the person exerts on the robot: grasp springs plus all body contacts."""
        return self.grasp_force() + self.contact_force

    def close(self) -> None:
        """Stop acting (the body stays in the world)."""
        self.world.remove_pre_step_hook(self._pre_step)

    # ------------------------------------------------------------------ per step
    def _pre_step(self, world) -> None:
        self.avatar.pre_step()
        for grasp in self.grasps.values():
            grasp.apply()
        if self._steps % self._tick_every == 0:
            self._tick(world.t, self._tick_every * world.dt)
        self._steps += 1

    def _tick(self, t: float, dt: float) -> None:
        self._body.feel_contacts()
        for driver in self._drivers:
            action = self.script.action_at(driver.channel, t)
            if action is not driver.action:
                driver.start(action, t)
        for driver in self._drivers:
            driver.drive(t, dt)
        self.avatar.apply_motors()

    def _check_targets(self, targets: Targets) -> None:
        """Fail early, naming the action, when a target name means nothing in this world."""
        drivers = {driver.channel: driver for driver in self._drivers}
        for action in self.script.actions:
            driver = drivers.get(action.channel_of())
            if driver is None:  # a mark: no target
                continue
            link_only = isinstance(action, (Bump, Grasp))  # they press a link, not a point
            for name in driver.target_names(action):
                targets.check(name, action, link_only=link_only)
