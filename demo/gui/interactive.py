"""The interactive demo behind `phri-demo gui`: one case, live, in PyBullet's window.

    check_display()                      # GuiUnavailable (with the reason) when no window can open
    run_gui(model, GuiConfig(safety=True))

The person grasps the arm and sweeps the tool along the workpiece while watching it, until told
otherwise. Keys (or the buttons in the window's parameter panel) act on the person at the
current time, and on the robot's safety stop:

    t  toggle the safety stop (on: Case 1, stiff unless the touch is intentional;
       off: Case 2, compliant on any touch)
    h  look away (and keep pushing toward the workpiece, the paper's D) / look back (E)
    b  bump the arm with the body (the hand lets go first, grasps again after)
    q  quit (closing the window or Esc does too)

The intention label ("1 intentional" green / "0 unintentional" red) and a status line are
redrawn at every pipeline frame. The case itself is a :class:`demo.env.CellEnv`, so the
safety policy and the pipeline are exactly those of the recorded demonstrations.

Why a display check before connecting: on Linux, ``p.connect(p.GUI)`` without a reachable X
server ends the whole process from inside PyBullet (``exit(1)``, no exception), so the check
must come first.
"""
from __future__ import annotations

import ctypes
import ctypes.util
import math
import os
import sys
import time
from dataclasses import dataclass, field
from enum import Enum
from typing import TYPE_CHECKING, Callable, Mapping

import numpy as np

from demo.safety import Case
from demo.scenarios import Scenario
from demo.script import Script

if TYPE_CHECKING:
    from demo.case import CaseConfig


# ---------------------------------------------------------------------------------- input
class Command(Enum):
    TOGGLE_SAFETY = "toggle the safety stop"
    TOGGLE_ATTENTION = "look away / look back"
    BUMP = "bump the arm"
    QUIT = "quit"


KEY_WAS_TRIGGERED = 2  # pybullet.KEY_WAS_TRIGGERED; PyBullet itself is imported only where the
                       # window is used, so the display check speaks before PyBullet's banner

# PyBullet's window uses a, c, d, g, i, j, k, l, p, s, v, w and Esc itself.
KEY_BINDINGS: dict[int, Command] = {
    ord("t"): Command.TOGGLE_SAFETY,
    ord("h"): Command.TOGGLE_ATTENTION,
    ord("b"): Command.BUMP,
    ord("q"): Command.QUIT,
}


def commands_for_keys(key_events: Mapping[int, int],
                      bindings: Mapping[int, Command] = KEY_BINDINGS) -> list[Command]:
    """Commands for one ``p.getKeyboardEvents()`` reading ({key code: state flags}).

    A command fires once per press (``KEY_WAS_TRIGGERED``); a key held down does not repeat.
    Unbound keys are ignored. Commands come in binding order, each at most once.
    """
    return [command for key, command in bindings.items()
            if int(key_events.get(key, 0)) & KEY_WAS_TRIGGERED]


def commands_for_buttons(counts: Mapping[Command, float],
                         previous: Mapping[Command, float]) -> list[Command]:
    """Commands for the window's buttons: a PyBullet button's value goes up by one per click,
    so a button whose value changed since the last reading fires its command once."""
    return [command for command, count in counts.items() if count != previous.get(command, count)]


# ---------------------------------------------------------------------------------- the person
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
    bump_stand_xy: tuple[float, float] = (1.35, -0.95)  # a bump as in ``body_collision``, from its stance
    bump_part: str = "torso"
    bump_link: str = "right_lower_forearm"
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
                 .at(bump_t).bump(c.bump_part, c.bump_link, duration=c.bump_s)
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


# ---------------------------------------------------------------------------------- display
class GuiUnavailable(RuntimeError):
    """PyBullet's window cannot be opened here; the message says why and what to do instead."""


_HEADLESS_HINT = ("run `phri-demo gui` on a desktop (or `ssh -X`), or use the headless "
                  "`phri-demo compare` / `phri-demo run`, which write videos")


def check_display(environ: Mapping[str, str] | None = None, platform: str | None = None,
                  can_open: Callable[[str], bool | None] | None = None) -> None:
    """Raise :class:`GuiUnavailable` when PyBullet's window cannot open.

    On Linux PyBullet's GUI is an X11 window: it needs ``DISPLAY`` (under Wayland, XWayland's)
    and that display must accept a connection (``can_open(name)``: True, False, or None when it
    cannot tell because libX11 is missing). macOS and Windows always have a window system.
    """
    environ = os.environ if environ is None else environ
    platform = sys.platform if platform is None else platform
    if not platform.startswith("linux"):
        return
    display = environ.get("DISPLAY", "")
    if not display:
        if environ.get("WAYLAND_DISPLAY"):
            raise GuiUnavailable("no X11 display: WAYLAND_DISPLAY is set but DISPLAY is not, and PyBullet's "
                                 f"GUI is an X11 window (enable XWayland); or {_HEADLESS_HINT}")
        raise GuiUnavailable(f"no display: DISPLAY is not set (PyBullet's GUI needs one); {_HEADLESS_HINT}")
    opened = (can_open or x_display_opens)(display)
    if opened is None:
        raise GuiUnavailable(f"cannot load libX11, which PyBullet's GUI needs; {_HEADLESS_HINT}")
    if not opened:
        raise GuiUnavailable(f"cannot open the X display DISPLAY={display!r}; {_HEADLESS_HINT}")


def x_display_opens(name: str) -> bool | None:
    """Whether X display ``name`` accepts a connection (None: libX11 not found)."""
    x11 = None
    for candidate in ("libX11.so.6", ctypes.util.find_library("X11")):
        if candidate:
            try:
                x11 = ctypes.CDLL(candidate)
                break
            except OSError:
                continue
    if x11 is None:
        return None
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
    x11.XCloseDisplay.argtypes = [ctypes.c_void_p]
    handle = x11.XOpenDisplay(name.encode())
    if not handle:
        return False
    x11.XCloseDisplay(handle)
    return True


# ---------------------------------------------------------------------------------- on screen
GREEN = (0.0, 0.7, 0.0)
RED = (0.85, 0.0, 0.0)
INK = (0.1, 0.1, 0.1)
KEY_HELP = "keys: t safety stop   h look away/back   b bump   q quit"


def intention_label(intentional: bool) -> tuple[str, tuple[float, float, float]]:
    """The label's text and colour, as in the videos: green 1 / red 0."""
    return ("1 intentional", GREEN) if intentional else ("0 unintentional", RED)


def status_line(t: float, case: Case, stiffness: str, note: str = "") -> str:
    line = f"t {t:5.1f} s   safety stop {case.short_label}   arm {stiffness}"
    return f"{line}   {note}" if note else line


@dataclass(frozen=True)
class ViewConfig:
    """The window's initial camera (the videos' third-person view) and where the texts sit in it."""

    eye_m: Point = (2.3, -2.1, 1.85)
    target_m: Point = (0.55, -0.35, 1.05)
    fov_y_deg: float = 45.0       # the smaller of PyBullet's and the videos': the texts stay in view
    aspect: float = 4.0 / 3.0
    text_depth_m: float = 1.6     # texts this far in front of the eye

    def yaw_pitch_distance(self) -> tuple[float, float, float]:
        """``resetDebugVisualizerCamera``'s yaw and pitch (deg) and distance (m) for eye/target."""
        v = np.asarray(self.eye_m, dtype=float) - np.asarray(self.target_m, dtype=float)
        distance = float(np.linalg.norm(v))
        yaw = math.degrees(math.atan2(v[0], -v[1]))
        pitch = -math.degrees(math.asin(v[2] / distance))
        return yaw, pitch, distance

    def screen_point(self, right: float, up: float) -> np.ndarray:
        """World point seen at (right, up) in [-1, 1] of the initial view, at ``text_depth_m``."""
        eye = np.asarray(self.eye_m, dtype=float)
        forward = np.asarray(self.target_m, dtype=float) - eye
        forward /= np.linalg.norm(forward)
        right_axis = np.cross(forward, (0.0, 0.0, 1.0))
        right_axis /= np.linalg.norm(right_axis)
        up_axis = np.cross(right_axis, forward)
        half_h = self.text_depth_m * math.tan(math.radians(self.fov_y_deg) / 2)
        return eye + forward * self.text_depth_m + up_axis * up * half_h + right_axis * right * half_h * self.aspect


class GuiOverlay:
    """The texts in PyBullet's window, replaced in place each frame (no flicker)."""

    def __init__(self, client: int, view: ViewConfig | None = None):
        import pybullet

        self._p = pybullet
        self.client, self.view = client, view or ViewConfig()
        self._ids: dict[str, int] = {}
        self._text("help", KEY_HELP, self.view.screen_point(-0.9, -0.85), INK, 1.0)

    def show(self, intentional: bool, status: str) -> None:
        text, colour = intention_label(intentional)
        self._text("label", text, self.view.screen_point(-0.9, 0.8), colour, 2.0)
        self._text("status", status, self.view.screen_point(-0.9, 0.68), INK, 1.0)

    def _text(self, key: str, text: str, position, colour, size: float) -> None:
        kwargs = {"replaceItemUniqueId": self._ids[key]} if key in self._ids else {}
        self._ids[key] = self._p.addUserDebugText(text, [float(v) for v in position], textColorRGB=list(colour),
                                            textSize=size, physicsClientId=self.client, **kwargs)


class GuiControls:
    """Keys and buttons of PyBullet's window, read once per pipeline frame."""

    def __init__(self, client: int):
        import pybullet as p

        self._p = p
        self.client = client
        self._buttons = {command: p.addUserDebugParameter(command.value, 1, 0, 0, physicsClientId=client)
                         for command in Command}
        self._counts = self._read_buttons()

    def poll(self, t: float) -> list[Command]:
        p = self._p
        if not p.isConnected(self.client):  # the window was closed
            return [Command.QUIT]
        keys = p.getKeyboardEvents(physicsClientId=self.client)
        counts = self._read_buttons()
        commands = commands_for_keys(keys) + commands_for_buttons(counts, self._counts)
        self._counts = counts
        return list(dict.fromkeys(commands))  # a key and its button in one frame: once

    def _read_buttons(self) -> dict[Command, float]:
        return {command: self._p.readUserDebugParameter(uid, physicsClientId=self.client)
                for command, uid in self._buttons.items()}


def prepare_window(client: int, view: ViewConfig) -> None:
    """The third-person view; no camera-preview panes (they cost frames and hide the scene)."""
    import pybullet as p

    for flag in (p.COV_ENABLE_RGB_BUFFER_PREVIEW, p.COV_ENABLE_DEPTH_BUFFER_PREVIEW,
                 p.COV_ENABLE_SEGMENTATION_MARK_PREVIEW):
        p.configureDebugVisualizer(flag, 0, physicsClientId=client)
    yaw, pitch, distance = view.yaw_pitch_distance()
    p.resetDebugVisualizerCamera(distance, yaw, pitch, list(view.target_m), physicsClientId=client)


# ---------------------------------------------------------------------------------- the session
class InteractiveSession:
    """One live case: at every pipeline frame, apply the commands, keep the person going, redraw.

    ``poll(t) -> list[Command]`` is the input (the window's, or a test's); ``show(intentional,
    status)`` the output; ``real_time`` paces simulated time to the wall clock (never faster).
    """

    def __init__(self, env, live: LiveGuidance, poll: Callable[[float], list[Command]],
                 show: Callable[[bool, str], None] | None = None, real_time: bool = True,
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
                self.show(bool(record.intentional), status_line(t, self.case, record.stiffness, self.note))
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

    return CaseConfig(case=Case.from_safety_stop(config.safety), seed=config.seed, pipeline_hz=config.pipeline_hz, video=None,
                      progress=False, connection_mode="gui")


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
