"""Where things are in the cell with the robot in its ready pose: touch-pad centres and points of
interest, read from a simulated world once per process.

    marks = ready_landmarks()
    marks.pad_centres_m["right_wrist"]   # mean position of the link's pads (m, world)
    marks.pois_m["tool_tip"]             # a point of interest of World.pois (m, world)
"""
from __future__ import annotations

import functools
from collections import defaultdict
from dataclasses import dataclass
from types import MappingProxyType
from typing import Mapping

import numpy as np

from .world import World, WorldConfig

Point = tuple[float, float, float]


@dataclass(frozen=True)
class Landmarks:
    """World points (m) of the default cell in the ready pose (read-only mappings)."""

    pad_centres_m: Mapping[str, Point]  # robot link -> mean of its touch pads' positions
    pois_m: Mapping[str, Point]  # point of interest (tool_tip, workpiece, screen) -> position
    pad_names: Mapping[str, tuple[str, ...]]  # robot link -> its pads' URDF link names


@functools.lru_cache(maxsize=None)
def ready_landmarks() -> Landmarks:
    """The default world's landmarks, computed once per process (about 50 ms)."""
    # Forward kinematics only: no self-collision pairs to search, no static render layer and
    # no pad colours to keep (the camera renders nothing until asked).
    world = World(WorldConfig(self_collision=False, static_layer=False, recolour_pads=False))
    try:
        carrier = {pad.name: pad.carrier for pad in world.robot.pads}  # the robot's own pad registry
        pads: dict[str, list[np.ndarray]] = defaultdict(list)
        names: dict[str, list[str]] = defaultdict(list)
        for name, position in zip(world.skin.sensor_names, world.skin.sensor_positions()):
            pads[carrier[name]].append(position)
            names[carrier[name]].append(name)
        centres = {link: _point(np.mean(positions, axis=0)) for link, positions in pads.items()}
        pois = {name: _point(position) for name, position in world.pois.positions().items()}
    finally:
        world.close()
    return Landmarks(MappingProxyType(centres), MappingProxyType(pois),
                     MappingProxyType({link: tuple(n) for link, n in names.items()}))


def _point(v) -> Point:
    return tuple(float(x) for x in v)
