"""Argument checks of the scripting API (:mod:`demo.script`): every number finite, every point
a point, so a script with a NaN fails when it is built, naming the action, not in the physics."""
from __future__ import annotations

import math

import numpy as np


def target(value):
    if isinstance(value, str):
        return value
    try:
        point = tuple(float(v) for v in np.asarray(value, dtype=float).reshape(-1))
    except (TypeError, ValueError):
        raise ValueError(f"a target must be a name or a 3D point (m), got {value!r}") from None
    if len(point) != 3 or not all(math.isfinite(v) for v in point):
        raise ValueError(f"a target must be a name or a 3D point (m) of finite numbers, got {value!r}")
    return point


def finite(name: str, value) -> float:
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
    return finite(f"{name} x", values[0]), finite(f"{name} y", values[1])


def positive(name: str, value: float) -> float:
    value = finite(name, value)
    if not value > 0:
        raise ValueError(f"{name} must be > 0, got {value}")
    return value


def non_negative(name: str, value: float) -> float:
    value = finite(name, value)
    if value < 0:
        raise ValueError(f"{name} must be >= 0, got {value}")
    return value
