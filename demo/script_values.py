"""Argument checks of the scripting API (:mod:`demo.script`): every number finite, every point
a point, every value within what a person in this cell can do, so a script with a NaN or a value
in the wrong unit (degrees for radians, centimetres for metres, milliseconds for seconds) fails
when it is built, naming the action, not in the physics."""
from __future__ import annotations

import math

import numpy as np

# Beyond these a value is in another unit, not a big one: the cell is a few metres across, people
# walk at up to ~2 m/s, a reach, release or glance takes seconds.
MAX_COORDINATE_M = 10.0
MAX_ANGLE_RAD = 2.0 * math.pi
MAX_MOTION_S = 30.0        # reach, release, glance
MAX_HOLD_S = 600.0         # guide, bump, rest_elbow
MAX_SPEED_MPS = 3.0
MAX_PUSH_M = 0.5
MAX_FORCE_N = 1000.0
HANDS = ("left", "right")


def target(value, name: str = "a target"):
    """A name (resolved in the cell when the script runs) or a 3D point (m)."""
    if isinstance(value, str):
        return value
    return point_3d(name, value, names_allowed=True)


def point_3d(name: str, value, names_allowed: bool = False) -> tuple[float, float, float]:
    what = "a name or a 3D point (m): 3 finite numbers" if names_allowed else "3 finite numbers"
    try:
        point = tuple(float(v) for v in np.asarray(value, dtype=float).reshape(-1))
    except (TypeError, ValueError):
        point = ()
    if len(point) != 3 or not all(math.isfinite(v) for v in point):
        raise ValueError(f"{name} must be {what}, got {value!r}")
    return point


def finite(name: str, value) -> float:
    if isinstance(value, bool):
        raise ValueError(f"{name} must be a number, got {value!r}")
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(value):
        raise ValueError(f"{name} must be a finite number, got {value}")
    return value


def point_2d(name: str, xy) -> tuple[float, float]:
    try:
        values = tuple(np.asarray(xy, dtype=float).reshape(-1))
    except (TypeError, ValueError):
        raise ValueError(f"{name}: xy must be 2 numbers (m), got {xy!r}") from None
    if len(values) != 2:
        raise ValueError(f"{name}: xy must have 2 values, got {xy!r}")
    return coordinate(f"{name} x", values[0]), coordinate(f"{name} y", values[1])


def coordinate(name: str, value) -> float:
    """A position in the cell (m)."""
    return at_most(name, finite(name, value), MAX_COORDINATE_M, "metres: the cell is a few metres across")


def in_cell(name: str, point: tuple[float, float, float]) -> tuple[float, float, float]:
    for axis, v in zip("xyz", point):
        coordinate(f"{name} {axis}", v)
    return point


def angle(name: str, value) -> float:
    """An angle (rad)."""
    value = finite(name, value)
    if abs(value) > MAX_ANGLE_RAD:
        raise ValueError(f"{name} is {value:g}: angles are radians, within +-2 pi "
                         f"({value:g} degrees would be {math.radians(value):.3f} rad)")
    return value


def at_most(name: str, value: float, high: float, unit: str) -> float:
    if abs(value) > high:
        raise ValueError(f"{name} is {value:g}, beyond {high:g}: {unit}")
    return value


def positive(name: str, value, high: float | None = None, unit: str = "") -> float:
    value = finite(name, value)
    if not value > 0:
        raise ValueError(f"{name} must be > 0, got {value}")
    return value if high is None else at_most(name, value, high, unit)


def motion_s(name: str, value) -> float:
    """How long a reach, release or glance lasts (s)."""
    return positive(name, value, MAX_MOTION_S, "seconds (a reach, release or glance takes seconds)")


def hold_s(name: str, value) -> float:
    """How long a guide, bump or rest lasts (s)."""
    return positive(name, value, MAX_HOLD_S, "seconds")


def speed(name: str, value) -> float:
    return positive(name, value, MAX_SPEED_MPS, "metres a second")


def non_negative(name: str, value) -> float:
    value = finite(name, value)
    if value < 0:
        raise ValueError(f"{name} must be >= 0, got {value}")
    return value


def name(what: str, value) -> str:
    if not isinstance(value, str) or not value:
        raise ValueError(f"{what} must be a name (a string), got {value!r}")
    return value


def target_in_cell(what: str, value):
    """A target name, or a 3D point (m) within the cell."""
    value = target(value, what)
    return value if isinstance(value, str) else in_cell(what, value)


def hand(value: str, action: str = "") -> str:
    """``left`` or ``right``; ``action`` names the action in the error."""
    if value not in HANDS:
        raise ValueError(f"{action + ' ' if action else ''}hand must be 'left' or 'right', got {value!r}")
    return value
