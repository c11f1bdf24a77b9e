"""The window's input: the commands, their keys and buttons, read once per pipeline frame.

    t  toggle the safety stop (on: Case 1, stiff unless the touch is intentional;
       off: Case 2, compliant on any touch)
    h  look away (and keep pushing toward the workpiece, the paper's D) / look back (E)
    b  bump the arm with the body (the hand lets go first, grasps again after)
    q  quit (Esc does too; closing the window with the window manager's button ends PyBullet's
       connection to it: exit status 1)
"""
from __future__ import annotations

from enum import Enum
from typing import Mapping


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
KEY_HELP = "keys: t safety stop   h look away/back   b bump   q quit"  # beside the bindings it names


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
