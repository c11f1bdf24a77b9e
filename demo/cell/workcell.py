"""The workcell around Baxter: floor, table, workpiece and the robot's ready pose.

World frame: z up, floor at z = 0, Baxter's torso origin at (0, 0, 0.924) facing +x. The user
works in front-right of the robot (x > 0, y < 0), where the right arm holds the drill pointing
down about 0.12 m above a workpiece lying on a table.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet as p

from .robot import ARM_JOINT_SUFFIXES

# Joint angles (rad) in the robot's s0, s1, e0, e1, w0, w1, w2 order. The right arm holds the
# drill vertical, tip down, at (0.600, -0.380, 0.960) m, 0.12 m above the workpiece. The elbow
# points out to the side (e0 = 1.67) rather than up, which keeps the forearm out of the overhead
# camera's view of the table; every joint is >= 0.45 rad inside its limits and s1, the most
# loaded joint, needs 68 % of its 50 N m effort against gravity. The left arm holds the mirror
# image of that pose over the empty left side (Baxter's "neutral" pose would need all of s1's
# 50 N m).
READY_Q: dict[str, tuple[float, ...]] = {
    "right": (-0.366, -0.56, 1.668, 1.654, -1.005, 1.608, 0.541),
    "left": (0.366, -0.56, -1.668, 1.654, 1.005, 1.608, -0.541),
}
READY_TOOL_TIP_M = (0.600, -0.380, 0.960)  # where READY_Q puts the drill tip (world)
READY_HEAD_PAN_RAD = 0.0


@dataclass(frozen=True)
class Box:
    """An axis-aligned box: centre and full size (m), colour RGBA."""

    center: tuple[float, float, float]
    size: tuple[float, float, float]
    rgba: tuple[float, float, float, float]

    @property
    def top_z(self) -> float:
        return self.center[2] + self.size[2] / 2


@dataclass(frozen=True)
class WorkcellLayout:
    """Sizes and places (m). Defaults: a 0.74 m table in front-right of Baxter, a 0.30 m long
    workpiece block on it running along x under the drill, and a small flat-coloured floor."""

    table_top: Box = Box((0.70, -0.40, 0.72), (0.50, 0.70, 0.04), (0.55, 0.40, 0.25, 1.0))
    table_leg_size: tuple[float, float] = (0.05, 0.05)  # x, y; legs reach the floor
    workpiece: Box = Box((0.68, -0.38, 0.79), (0.30, 0.12, 0.10), (0.35, 0.55, 0.75, 1.0))
    floor_half_extent_m: float = 4.0
    floor_rgba: tuple[float, float, float, float] = (0.80, 0.80, 0.78, 1.0)


@dataclass
class WorkcellBodies:
    floor: int
    table: int
    workpiece: int


def build_workcell(client: int, layout: WorkcellLayout) -> WorkcellBodies:
    """Create the floor, table and workpiece as static bodies; return their ids."""
    return WorkcellBodies(
        floor=_floor(client, layout),
        table=_table(client, layout),
        workpiece=_static_box(client, layout.workpiece),
    )


def _floor(client: int, layout: WorkcellLayout) -> int:
    # Infinite collision plane, but a small flat-coloured visual slab: a large textured plane
    # would dominate TinyRenderer's frame time.
    half = layout.floor_half_extent_m
    col = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=client)
    vis = p.createVisualShape(p.GEOM_BOX, halfExtents=[half, half, 0.005],
                              visualFramePosition=[0, 0, -0.005], rgbaColor=layout.floor_rgba,
                              physicsClientId=client)
    return p.createMultiBody(0.0, col, vis, [0, 0, 0], physicsClientId=client)


def _static_box(client: int, box: Box) -> int:
    half = [s / 2 for s in box.size]
    col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=client)
    vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=box.rgba, physicsClientId=client)
    return p.createMultiBody(0.0, col, vis, list(box.center), physicsClientId=client)


def table_boxes(layout: WorkcellLayout) -> list[Box]:
    """The table as boxes: the top, then four legs down to the floor."""
    top = layout.table_top
    leg_h = top.center[2] - top.size[2] / 2
    lx, ly = layout.table_leg_size
    boxes = [top]
    for sx in (-1, 1):
        for sy in (-1, 1):
            cx = top.center[0] + sx * (top.size[0] / 2 - lx / 2)
            cy = top.center[1] + sy * (top.size[1] / 2 - ly / 2)
            boxes.append(Box((cx, cy, leg_h / 2), (lx, ly, leg_h), top.rgba))
    return boxes


def _table(client: int, layout: WorkcellLayout) -> int:
    boxes = table_boxes(layout)
    kwargs = dict(shapeTypes=[p.GEOM_BOX] * len(boxes),
                  halfExtents=[[s / 2 for s in b.size] for b in boxes],
                  physicsClientId=client)
    col = p.createCollisionShapeArray(collisionFramePositions=[list(b.center) for b in boxes], **kwargs)
    vis = p.createVisualShapeArray(visualFramePositions=[list(b.center) for b in boxes],
                                   rgbaColors=[list(b.rgba) for b in boxes], **kwargs)
    return p.createMultiBody(0.0, col, vis, [0, 0, 0], physicsClientId=client)


def ready_q(actuated_joint_names: list[str]) -> np.ndarray:
    """The ready pose as a vector over the robot's actuated joints (head_pan included)."""
    values = {"head_pan": READY_HEAD_PAN_RAD}
    for side, q in READY_Q.items():
        for suffix, angle in zip(ARM_JOINT_SUFFIXES, q, strict=True):
            values[f"{side}_{suffix}"] = angle
    missing = [n for n in actuated_joint_names if n not in values]
    if missing:
        raise ValueError(f"no ready angle for joints {missing}")
    return np.array([values[n] for n in actuated_joint_names], dtype=float)
