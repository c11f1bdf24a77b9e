"""Whether PyBullet's window can open here, asked before PyBullet is imported or connected.

On Linux, ``p.connect(p.GUI)`` without a reachable X server ends the whole process from inside
PyBullet (``exit(1)``, no exception), so :func:`check_display` must come first; it raises
:class:`GuiUnavailable` with the reason and what to do instead.
"""
from __future__ import annotations

import ctypes
import ctypes.util
import os
import sys
from typing import Callable, Mapping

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
