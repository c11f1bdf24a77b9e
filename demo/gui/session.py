"""The live case behind `phri-demo gui`: a plain loop over :class:`demo.env.CellEnv`.

    check_display()                      # GuiUnavailable (with the reason) when no window can open
    run_gui(model, GuiConfig(safety=True))

The person grasps the arm and sweeps the tool along the workpiece while watching it, until told
otherwise (:mod:`demo.gui.live`); the keys and buttons (:mod:`demo.gui.controls`) act on the
person at the current time, and on the robot's safety stop. The safety policy and the pipeline
are exactly those of the recorded demonstrations.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Callable

from demo.gui.controls import KEY_HELP, Command, GuiControls
from demo.gui.display import GuiUnavailable, check_display
from demo.gui.live import LiveGuidance, LiveGuidanceConfig
from demo.gui.window import GuiOverlay, ViewConfig, prepare_window, status_line
from demo.safety import Case

if TYPE_CHECKING:
    from demo.case import CaseConfig


class InteractiveSession:
    """One live case: at every pipeline frame, apply the commands, keep the person going, redraw.

    ``poll(t) -> list[Command]`` is the input (the window's, or a test's); ``show(intentional,
    status, note)`` the output; ``real_time`` paces simulated time to the wall clock (never faster).
    """

    def __init__(self, env, live: LiveGuidance, poll: Callable[[float], list[Command]],
                 show: Callable[[bool, str, str], None] | None = None, real_time: bool = True,
                 log: Callable[[str], None] | None = print):
        self.env, self.live, self.poll, self.show = env, live, poll, show
        self.real_time, self.log = real_time, log
        self.note = ""
        self.notes: list[tuple[float, str]] = []
        self._clock0: tuple[float, float] | None = None

    @property
    def case(self) -> Case:
        return self.env.case

    def run(self) -> None:
        """Until the script ends or a quit: at each pipeline frame the commands first (so a
        toggle acts on this frame's decision), then the env's step."""
        from demo.env import shown_intentional

        _, info = self.env.reset()
        t = info["t"]
        while True:
            commands = self.poll(t)
            if Command.QUIT in commands:
                return
            for command in commands:
                self._handle(command, t)
            self.live.update(t)
            _, _, terminated, _, info = self.env.step()
            record = info["record"]
            if self.show is not None:
                self.show(shown_intentional(record.intentional, info["seen"]),
                          status_line(t, self.case, record.stiffness), self.note)
            if self.real_time:
                self._pace(t)
            if terminated:
                return
            t = self.env.world.t

    def _handle(self, command: Command, t: float) -> None:
        if command is Command.TOGGLE_SAFETY:
            self.env.set_case(self.case.toggled())
            self.note = "safety stop " + self.case.switch
        else:
            self.note = self.live.apply(command, t)
        self.notes.append((t, self.note))
        if self.log is not None:
            self.log(f"t = {t:6.2f} s: {self.note}")

    def _pace(self, t: float) -> None:
        """Sleep while simulated time is ahead of the wall clock; when it lags, take the lag as
        the new start instead of racing to catch up."""
        now = time.perf_counter()
        if self._clock0 is None:
            self._clock0 = (now, t)
        ahead = (t - self._clock0[1]) - (now - self._clock0[0])
        if ahead > 0:
            time.sleep(ahead)
        elif ahead < 0:
            self._clock0 = (now, t)


@dataclass(frozen=True)
class GuiConfig:
    """`phri-demo gui`'s options: the case at the start, the person, the window's view."""

    safety: bool = True
    seed: int = 0
    pipeline_hz: float = 10.0
    real_time: bool = True
    person: LiveGuidanceConfig = field(default_factory=LiveGuidanceConfig)
    view: ViewConfig = field(default_factory=ViewConfig)


def gui_case_config(config: GuiConfig) -> CaseConfig:
    """The case runner's configuration for a GUI world (no video, no progress bar)."""
    from demo.case import CaseConfig

    return CaseConfig(case=Case.from_safety_stop(config.safety), seed=config.seed, pipeline_hz=config.pipeline_hz,
                      video=None, progress=False, connection_mode="gui")


def run_gui(model, config: GuiConfig | None = None) -> None:
    """Open the window and run the interactive case until quit. Raises GuiUnavailable."""
    import pybullet as p

    from demo.env import CellEnv

    config = config or GuiConfig()
    check_display()
    case_config = gui_case_config(config)
    live = LiveGuidance(config.person)
    try:
        env = CellEnv(live.scenario(), case_config, model)
    except ConnectionError as exc:  # p.connect(p.GUI) < 0, e.g. a GUI already open in this process
        raise GuiUnavailable(f"PyBullet's GUI did not connect: {exc}") from None
    try:
        live.attach(env.world)
        client = env.world.client
        prepare_window(client, config.view)
        controls = GuiControls(client)
        overlay = GuiOverlay(client, config.view)
        print(KEY_HELP + "   (or the buttons in the window's panel)")
        session = InteractiveSession(env, live, controls.poll, overlay.show, real_time=config.real_time)
        try:
            session.run()
        except p.error:
            if p.isConnected(client):
                raise
            # the window was closed between two frames: a normal end
    finally:
        env.close()
