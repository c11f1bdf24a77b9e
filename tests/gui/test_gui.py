"""`phri-demo gui` on a headless machine, the key handling, the window's view and texts, the live script
behind the GUI, and the real window under Xvfb."""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pybullet as p
import pytest

from demo.gui.controls import (KEY_BINDINGS, KEY_HELP, KEY_WAS_TRIGGERED, Command, commands_for_buttons,
                               commands_for_keys)
from demo.gui.display import GuiUnavailable, check_display
from demo.gui.live import LiveGuidance
from demo.gui.session import GuiConfig, InteractiveSession, gui_case_config
from demo.gui.window import TEXT_ANCHORS, ViewConfig, intention_label
from demo.recording.case_video import VideoConfig

REPO = Path(__file__).resolve().parents[2]
linux_only = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the display check is Linux's")


def _run_gui_command(env_changes: dict[str, str | None]) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    env.update({k: v for k, v in env_changes.items() if v is not None})
    return subprocess.run([sys.executable, "-m", "demo.cli", "gui"], cwd=REPO, env=env, capture_output=True,
                          text=True, timeout=60)


def _unused_x_display() -> str:
    for n in range(90, 200):
        if not Path(f"/tmp/.X11-unix/X{n}").exists():
            return f":{n}"
    pytest.skip("no unused X display number")


@linux_only
@pytest.mark.parametrize("env_changes, expected", [
    ({}, "DISPLAY is not set"),
    ({"WAYLAND_DISPLAY": "wayland-0"}, "XWayland"),
    ({"DISPLAY": "unused"}, "cannot open the X display"),
])
def test_gui_without_a_display_exits_2_with_a_clear_message(env_changes, expected):
    if env_changes.get("DISPLAY") == "unused":
        env_changes = {"DISPLAY": _unused_x_display()}
    result = _run_gui_command(env_changes)
    assert result.returncode == 2, result.stderr  # PyBullet itself would have ended it with 1
    assert "phri-demo gui:" in result.stderr and expected in result.stderr
    assert "Traceback" not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1  # the message alone, before PyBullet's banner


def test_check_display_per_platform():
    check_display({}, "darwin")  # macOS and Windows have a window system: nothing to check
    check_display({}, "win32")
    check_display({"DISPLAY": ":0"}, "linux", can_open=lambda name: True)
    with pytest.raises(GuiUnavailable, match="':5'"):
        check_display({"DISPLAY": ":5"}, "linux", can_open=lambda name: False)
    with pytest.raises(GuiUnavailable, match="libX11"):
        check_display({"DISPLAY": ":0"}, "linux", can_open=lambda name: None)


# ----------------------------------------------------------------------------------- key handling
def test_a_key_press_fires_its_command_once():
    pressed = p.KEY_WAS_TRIGGERED | p.KEY_IS_DOWN
    assert commands_for_keys({ord("t"): pressed}) == [Command.TOGGLE_SAFETY]
    assert commands_for_keys({ord("h"): pressed}) == [Command.TOGGLE_ATTENTION]
    assert commands_for_keys({ord("b"): pressed}) == [Command.BUMP]
    assert commands_for_keys({ord("q"): pressed}) == [Command.QUIT]
    assert commands_for_keys({ord("t"): p.KEY_IS_DOWN}) == []        # held down: no repeat
    assert commands_for_keys({ord("t"): p.KEY_WAS_RELEASED}) == []
    assert commands_for_keys({ord("w"): pressed, 65309: pressed}) == []  # unbound keys
    both = commands_for_keys({ord("b"): pressed, ord("t"): pressed})
    assert both == [Command.TOGGLE_SAFETY, Command.BUMP]             # binding order


def test_key_flag_matches_pybullets():
    assert KEY_WAS_TRIGGERED == p.KEY_WAS_TRIGGERED


def test_key_bindings_leave_pybullets_own_keys_alone():
    pybullet_keys = set("acdgijklpsvw")  # the window's own toggles (wireframe, shadows, pause, ...)
    assert not {chr(k) for k in KEY_BINDINGS} & pybullet_keys
    assert set(KEY_BINDINGS.values()) == set(Command)  # every command has a key


def test_a_button_fires_when_its_click_count_changes():
    before = {Command.TOGGLE_SAFETY: 0.0, Command.BUMP: 2.0}
    assert commands_for_buttons({Command.TOGGLE_SAFETY: 1.0, Command.BUMP: 2.0}, before) == [Command.TOGGLE_SAFETY]
    assert commands_for_buttons(before, before) == []


def test_intention_label_is_green_one_or_red_zero():
    text, colour = intention_label(True)
    assert text.startswith("1") and colour[1] > colour[0]
    text, colour = intention_label(False)
    assert text.startswith("0") and colour[0] > colour[1]


def test_view_yaw_pitch_puts_pybullets_camera_at_the_eye():
    view = ViewConfig()
    yaw, pitch, distance = view.yaw_pitch_distance()
    V = np.array(p.computeViewMatrixFromYawPitchRoll(list(view.target_m), distance, yaw, pitch, 0, 2)).reshape(4, 4).T
    eye = -np.linalg.inv(V[:3, :3]) @ V[:3, 3]
    np.testing.assert_allclose(eye, view.eye_m, atol=1e-4)


def test_view_opens_on_the_videos_camera():
    view, video = ViewConfig(), VideoConfig()
    assert (view.eye_m, view.target_m, view.fov_y_deg) == (video.eye_m, video.target_m, video.fov_y_deg)
    assert view.aspect == video.width_px / video.height_px


def _text_points(view: ViewConfig) -> np.ndarray:
    return np.array([view.screen_point(*anchor) for anchor in TEXT_ANCHORS.values()])


def test_texts_sit_where_the_videos_camera_sees_them():
    """Each text's point projects, in the video's own camera, to its (right, up) of the frame."""
    from demo.cell.camera import CameraConfig, OverheadCamera

    view, video = ViewConfig(), VideoConfig()
    client = p.connect(p.DIRECT)
    try:
        camera = OverheadCamera(client, CameraConfig(width_px=video.width_px, height_px=video.height_px,
                                                     fov_y_deg=video.fov_y_deg, position_m=video.eye_m,
                                                     target_m=video.target_m))
    finally:
        p.disconnect(client)
    uv, depth = camera.project(_text_points(view))
    anchors = np.array(list(TEXT_ANCHORS.values()))
    expected = np.column_stack([(1 + anchors[:, 0]) * video.width_px / 2, (1 - anchors[:, 1]) * video.height_px / 2])
    np.testing.assert_allclose(uv, expected, atol=1.5)  # the principal point sits up to a pixel off centre
    np.testing.assert_allclose(depth, view.text_depth_m)
    assert np.all((uv > 0) & (uv < [video.width_px, video.height_px]))


def test_texts_are_inside_pybullets_window_on_its_initial_view():
    """PyBullet's window projects 90 degrees vertically at its aspect (1024 x 768 unless resized;
    getDebugVisualizerCamera says so under Xvfb), from the camera resetDebugVisualizerCamera makes
    of the view's yaw, pitch and distance."""
    view = ViewConfig()
    yaw, pitch, distance = view.yaw_pitch_distance()
    V = np.array(p.computeViewMatrixFromYawPitchRoll(list(view.target_m), distance, yaw, pitch, 0, 2)).reshape(4, 4).T
    P = np.array(p.computeProjectionMatrixFOV(90.0, 1024 / 768, 0.01, 1000.0)).reshape(4, 4).T
    clip = P @ V @ np.column_stack([_text_points(view), np.ones(len(TEXT_ANCHORS))]).T
    ndc = clip[:2] / clip[3]
    assert np.all(clip[3] > 0)
    assert np.all(np.abs(ndc) < 0.5)  # between the window's side panels (a quarter of its width each)


# ----------------------------------------------------------------------------------- live script
def _drive(live: LiveGuidance, until: float, commands: dict[float, Command], dt: float = 0.1):
    """Advance the live script as the session does, applying commands at their times."""
    notes = {}
    for k in range(int(round(until / dt)) + 1):
        t = k * dt
        for at, command in commands.items():
            if abs(at - t) < dt / 2:
                before = set(map(id, live.script.actions))
                notes[at] = live.apply(command, t)
                added = [a for a in live.script.actions if id(a) not in before]
                assert all(a.t >= t for a in added), "a command wrote into the past"
        live.update(t)
    return notes


def test_live_script_distraction_look_back_and_bump():
    live = LiveGuidance()
    script = live.start(seed=0)
    notes = _drive(live, 30.0, {1.0: Command.TOGGLE_ATTENTION, 6.0: Command.TOGGLE_ATTENTION,
                                9.0: Command.TOGGLE_ATTENTION, 14.0: Command.BUMP})
    assert notes[1.0].startswith("ignored")          # still reaching for the arm
    assert script.intent(5.5)                        # guiding while watching the workpiece
    assert script.hand_engaged("right", 7.0) and not script.attending(7.0) and not script.intent(7.0)
    assert script.intent(9.2)                        # looked back
    bump = script.action_at("body", 16.5)
    assert script.bumping(16.5) and not script.intent(16.5) and not script.hand_engaged("right", 16.5)
    assert bump.t > 14.0
    assert script.intent(25.0) and live.phase == "guiding"   # grasped again and sweeping
    sweeps = [a for a in script.on_channel("right") if getattr(a, "velocity", None) is not None]
    assert len(sweeps) >= 4
    assert {np.sign(a.velocity[0]) for a in sweeps} == {-1.0, 1.0}  # back and forth


def test_live_script_refuses_time_going_back():
    live = LiveGuidance()
    live.start(seed=0)
    live.update(5.0)
    with pytest.raises(ValueError, match="time went back"):
        live.apply(Command.TOGGLE_ATTENTION, 4.0)


def test_gui_case_config_asks_for_a_gui_world_without_video():
    config = gui_case_config(GuiConfig(safety=False, seed=3))
    assert config.connection_mode == "gui" and config.video is None and not config.case.safety_stop


# ----------------------------------------------------------------------------------- headless session
def test_session_applies_commands_to_the_running_case():
    """The GUI's loop on a headless (p.DIRECT) case: the commands reach the physics and the policy."""
    from demo.case import CaseConfig
    from demo.env import CellEnv

    live = LiveGuidance()
    env = CellEnv(live.scenario(), CaseConfig(video=None, progress=False))
    plan = {3.5: Command.TOGGLE_SAFETY, 5.0: Command.TOGGLE_ATTENTION, 6.3: Command.QUIT}
    shown, heads, polled, hidden = [], [], [0.0], []
    view = ViewConfig()
    texts = [list(point) for point in _text_points(view)]

    def poll(t):
        polled[0] = t
        return [c for at, c in plan.items() if abs(at - t) < 0.05]

    def show(intentional, status, note):  # after the frame polled at polled[0]
        shown.append((polled[0], intentional, status, env.world.controller.mode))
        heads.append(env.human.avatar.head_angles()[0])
        rays = p.rayTestBatch([list(view.eye_m)] * len(texts), texts, physicsClientId=env.world.client)
        hidden.extend(hit[0] for hit in rays if hit[0] >= 0)

    try:
        live.attach(env.world)
        session = InteractiveSession(env, live, poll, show, real_time=False, log=None)
        session.run()
        assert env.world.t == pytest.approx(6.3, abs=0.01)  # quit ended the case's loop
    finally:
        env.close()
    t = np.array([s[0] for s in shown])
    mode = np.array([s[3] for s in shown])
    # no classifier (never intentional): stiff with the stop on, compliant on the grasp with it off
    assert np.all(mode[(t > 2.5) & (t < 3.5)] == "stiff")
    assert np.all(mode[(t > 3.45) & (t < 6.3)] == "compliant")  # the toggle acts on its own frame
    assert "safety stop off" in shown[-1][2] and "safety stop on" in shown[0][2]
    heads = np.array(heads)
    assert abs(heads[t > 6.0].mean() - heads[(t > 4.0) & (t < 5.0)].mean()) > 0.8  # the head turned away
    assert hidden == []  # no body (the person's included) between the window's eye and its texts


# ------------------------------------------------------------------- the real window, under Xvfb
def _ended_before_its_window(returncode: int, log: str) -> None:
    """The GUI ended before its window showed. Skip only where PyBullet itself gave up (no OpenGL
    under Xvfb ends the process from inside PyBullet, without a message of ours); a traceback,
    the project's own refusal (``phri-demo gui: ...``, e.g. a display check that cannot open
    the Xvfb display it was given) or a clean exit is a failure."""
    assert "Traceback" not in log, log[-3000:]
    assert "phri-demo gui:" not in log, f"the GUI refused a running Xvfb display: {log[-1000:]}"
    assert returncode != 0, f"the GUI ended with status 0 before its window showed: {log[-1000:]}"
    pytest.skip(f"PyBullet's GUI cannot start under Xvfb here (no OpenGL?): {log[-500:]}")


@pytest.mark.parametrize("returncode, log, outcome", [
    (2, "phri-demo gui: cannot open the X display DISPLAY=':93'; run `phri-demo gui` on a desktop\n", AssertionError),
    (1, "Traceback (most recent call last):\n  File ...\nAttributeError: ...\n", AssertionError),
    (0, "pybullet build time: ...\n", AssertionError),
    (1, "pybullet build time: ...\n(PyBullet's own lines on a missing OpenGL)\n", pytest.skip.Exception),
])
def test_an_early_end_under_xvfb_skips_only_when_pybullet_gave_up(returncode, log, outcome):
    with pytest.raises(outcome):
        _ended_before_its_window(returncode, log)


def _wait_for(predicate, timeout_s: float, what: str):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(0.5)
    raise AssertionError(f"timed out after {timeout_s:.0f} s waiting for {what}")


@linux_only
@pytest.mark.skipif(not (shutil.which("Xvfb") and shutil.which("xdotool")),
                    reason="needs Xvfb and xdotool (a virtual X server and a way to press its keys)")
def test_keys_reach_the_gui_window_under_xvfb(tmp_path):
    """The whole path: PyBullet's window opens, a pressed 't' switches the safety stop off, 'q' quits."""
    display = _unused_x_display()
    env = {k: v for k, v in os.environ.items() if k != "WAYLAND_DISPLAY"}
    env["DISPLAY"] = display
    xvfb = subprocess.Popen(["Xvfb", display, "-screen", "0", "1280x800x24"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    log = tmp_path / "gui.log"
    gui = None
    try:
        _wait_for(lambda: Path(f"/tmp/.X11-unix/X{display[1:]}").exists(), 20, "Xvfb")
        with log.open("w") as out:
            gui = subprocess.Popen([sys.executable, "-m", "demo.cli", "gui", "--no-real-time"], cwd=REPO,
                                   env=env, stdout=out, stderr=subprocess.STDOUT)

        def window():
            if gui.poll() is not None:
                _ended_before_its_window(gui.returncode, log.read_text())
            found = subprocess.run(["xdotool", "search", "--name", "Bullet Physics"], env=env,
                                   capture_output=True, text=True)
            return found.stdout.split()[0] if found.stdout.split() else None

        window_id = _wait_for(window, 90, "PyBullet's window")
        _wait_for(lambda: KEY_HELP in log.read_text(), 90, "the session to start")

        def press(key: str) -> None:
            # No window manager gives focus under Xvfb: take it, and hold the key long enough
            # for a frame of the (slow, software-rendered) GUI to see it.
            subprocess.run(["xdotool", "windowfocus", "--sync", window_id], env=env, check=True, timeout=10)
            subprocess.run(["xdotool", "keydown", key], env=env, check=True, timeout=10)
            time.sleep(0.4)
            subprocess.run(["xdotool", "keyup", key], env=env, check=True, timeout=10)

        press("t")
        _wait_for(lambda: "safety stop off" in log.read_text(), 60, "'t' to switch the safety stop off")
        press("q")
        assert gui.wait(timeout=60) == 0, log.read_text()[-2000:]
    finally:
        for process in (gui, xvfb):
            if process is not None and process.poll() is None:
                process.kill()
                process.wait(timeout=10)


def test_the_bump_key_makes_the_body_press_the_arm():
    """Key b: from its old stance the torso never reached the arm (0 N, no pad): the bump showed
    nothing. Now the body presses it: Case 1 resists (stiff, the push held), Case 2 gives way."""
    from demo.case import CaseConfig
    from demo.env import CellEnv
    from demo.safety import Case

    results = {}
    for case in (Case.SAFETY_ON, Case.SAFETY_OFF):
        live = LiveGuidance()
        env = CellEnv(live.scenario(), CaseConfig(case=case, video=None, progress=False, physics_hz=250.0))
        frames = []

        def poll(t):
            return [Command.BUMP] if abs(t - 6.0) < 0.05 else ([Command.QUIT] if t >= 12.0 else [])

        try:
            live.attach(env.world)
            session = InteractiveSession(env, live, poll, lambda *a: frames.append(
                (env.world.t, env.world.skin.values().max(), env.world.controller.mode,
                 float(np.linalg.norm(env.human.interaction_force())))), real_time=False, log=None)
            with _no_miss_warning():
                session.run()
        finally:
            env.close()
        results[case] = [f for f in frames if 7.6 <= f[0] <= 11.6]
    pressed = [f for f in results[Case.SAFETY_ON] if f[1] == 1.0]
    assert len(pressed) >= 5 and all(f[2] == "stiff" for f in pressed)
    assert max(f[3] for f in results[Case.SAFETY_ON]) > 20.0  # the stiff arm holds the push
    yielded = [f for f in results[Case.SAFETY_OFF] if f[1] == 1.0]
    assert yielded and any(f[2] == "compliant" for f in yielded)


def _no_miss_warning():
    import contextlib
    import warnings

    @contextlib.contextmanager
    def check():
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            yield
        assert not [w for w in caught if "never touched the robot" in str(w.message)]
    return check()
