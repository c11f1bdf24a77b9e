"""The tactile skin: 46 binary capacitive pads, refreshed per arm like the real MPR121 boards.

A pad reads 1 while any body that is not the robot lies within ``sensing_distance_m`` of it
(a capacitive pad fires just before contact). A person's body parts other than the hands fire
it from ``body_sensing_distance_m``: a capacitive pad responds to the capacitance it couples,
which grows with the area in front of it, and a torso or an upper arm pressed on the link beside
a 3 cm pad couples far more than a fingertip does (register a person with :meth:`add_person`;
a fingertip-sized range alone left 99 % of body bumps unfelt, the bodies landing 2-4 cm from the
nearest pad). Each arm's 23 values are read every
``period_s`` (0.4 s on the real robot), the left arm half a period after the right one, and
held in between; ``period_s = 0`` reads every step. Distances are only computed at the reading
instants, so the skin costs nearly nothing between them.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet as p

from .robot import ARM_SIDES, Robot

N_SENSORS = 46
ACTIVE_RGBA = (1.0, 0.15, 0.1, 1.0)
IDLE_RGBA = (0.10, 0.30, 0.85, 1.0)


@dataclass(frozen=True)
class TouchSkinConfig:
    period_s: float = 0.4
    sensing_distance_m: float = 0.005
    body_sensing_distance_m: float = 0.03  # a person's arms, torso and hips (not the hands)
    stagger: bool = True  # left arm read half a period after the right one
    recolour_pads: bool = True  # draw active pads red (for videos); costs a call per change

    def __post_init__(self) -> None:
        if self.period_s < 0:
            raise ValueError(f"TouchSkinConfig.period_s must be >= 0, got {self.period_s}")
        if self.sensing_distance_m < 0:
            raise ValueError(f"TouchSkinConfig.sensing_distance_m must be >= 0, got {self.sensing_distance_m}")
        if self.body_sensing_distance_m < 0:
            raise ValueError("TouchSkinConfig.body_sensing_distance_m must be >= 0, "
                             f"got {self.body_sensing_distance_m}")


class TouchSkin:
    """The robot's touch pads, in the real recording's order (index k of ``*_k_sensor``)."""

    def __init__(self, robot: Robot, config: TouchSkinConfig | None = None):
        self.robot = robot
        self.config = config or TouchSkinConfig()
        self._client = robot.client
        pads = sorted(robot.pads, key=lambda pad: pad.number)
        numbers = [pad.number for pad in pads]
        if numbers != list(range(N_SENSORS)):
            raise ValueError(f"robot pads must be numbered 0..{N_SENSORS - 1}, got {numbers}")
        self.sensor_names: list[str] = [pad.name for pad in pads]
        self.link_indices = np.array([pad.link_index for pad in pads], dtype=int)
        self.sensor_sides: list[str] = [pad.side for pad in pads]
        self._arm_rows = {s: np.array([i for i, side in enumerate(self.sensor_sides) if side == s])
                          for s in ARM_SIDES}
        self._held = np.zeros(N_SENSORS)
        self._forced: dict[int, float] = {}
        self._drawn = np.zeros(N_SENSORS)
        self._hand_links: dict[int, frozenset[int]] = {}  # person body -> its hand links
        self.last_refresh_t = {s: -np.inf for s in ARM_SIDES}
        self._next_refresh_t = self._first_refresh_times()

    # --- readings ---------------------------------------------------------------------------
    def values(self) -> np.ndarray:
        """(46,) the held readings (0/1), forced pads applied."""
        out = self._held.copy()
        for row, value in self._forced.items():
            out[row] = value
        return out

    def sensor_positions(self) -> np.ndarray:
        """(46, 3) world positions of the pads (forward kinematics, current step)."""
        return self.robot.link_positions(self.link_indices)

    def add_person(self, body_id: int, hand_links) -> None:
        """Feel ``body_id`` as a person: its links other than ``hand_links`` from
        ``body_sensing_distance_m``, its hands from ``sensing_distance_m``."""
        self._hand_links[int(body_id)] = frozenset(int(i) for i in hand_links)

    def sense_now(self, rows=None) -> np.ndarray:
        """Ground truth now (no refresh schedule, no forcing): 1 where a foreign body is in range."""
        rows = np.arange(N_SENSORS) if rows is None else np.asarray(rows, dtype=int)
        c = self.config
        near_links: set[int] = set()
        for body in self._foreign_bodies():
            hands = self._hand_links.get(body)
            reach = c.sensing_distance_m if hands is None else max(c.sensing_distance_m, c.body_sensing_distance_m)
            # One query per body covers every robot link, pads included (their collision mask
            # only keeps them out of the physics, not out of distance queries).
            for point in p.getClosestPoints(self.robot.body_id, body, reach, physicsClientId=self._client):
                hand_or_object = hands is None or point[4] in hands
                if point[8] <= c.sensing_distance_m or not hand_or_object:
                    near_links.add(point[3])
        return np.array([1.0 if int(self.link_indices[r]) in near_links else 0.0 for r in rows])

    def force_state(self, sensor: int | str, value: float | None) -> None:
        """Stick a pad at 0 or 1 from now on (a faulty sensor); None releases it."""
        row = self._row(sensor)
        if value is None:
            self._forced.pop(row, None)
        elif value in (0, 1):
            self._forced[row] = float(value)
        else:
            raise ValueError(f"forced pad value must be 0, 1 or None, got {value!r}")
        self._redraw()

    # --- schedule ---------------------------------------------------------------------------
    def update(self, t: float) -> None:
        """Called after every physics step with the new sim time: read the arms that are due."""
        period = self.config.period_s
        for side in ARM_SIDES:
            if period == 0.0:
                self._refresh(side, t)
                continue
            # Half a step of tolerance so float accumulation of t never skips a reading.
            if t + 1e-9 >= self._next_refresh_t[side]:
                self._refresh(side, t)
                while self._next_refresh_t[side] <= t + 1e-9:
                    self._next_refresh_t[side] += period

    def reset(self) -> None:
        self._held[:] = 0.0
        self._forced.clear()
        self.last_refresh_t = {s: -np.inf for s in ARM_SIDES}
        self._next_refresh_t = self._first_refresh_times()
        self._redraw()

    # --- internals --------------------------------------------------------------------------
    def _first_refresh_times(self) -> dict[str, float]:
        offset = self.config.period_s / 2 if self.config.stagger else 0.0
        return {"right": 0.0, "left": offset}

    def _refresh(self, side: str, t: float) -> None:
        rows = self._arm_rows[side]
        self._held[rows] = self.sense_now(rows)
        self.last_refresh_t[side] = t
        self._redraw()

    def _redraw(self) -> None:
        if not self.config.recolour_pads:
            return
        shown = self.values()
        for row in np.flatnonzero(shown != self._drawn):
            rgba = ACTIVE_RGBA if shown[row] else IDLE_RGBA
            p.changeVisualShape(self.robot.body_id, int(self.link_indices[row]), rgbaColor=rgba,
                                physicsClientId=self._client)
        self._drawn = shown

    def _foreign_bodies(self) -> list[int]:
        n = p.getNumBodies(physicsClientId=self._client)
        ids = (p.getBodyUniqueId(i, physicsClientId=self._client) for i in range(n))
        return [b for b in ids if b != self.robot.body_id]

    def _row(self, sensor: int | str) -> int:
        if isinstance(sensor, str):
            try:
                return self.sensor_names.index(sensor)
            except ValueError:
                raise KeyError(f"no touch sensor named '{sensor}'") from None
        row = int(sensor)
        if not 0 <= row < N_SENSORS:
            raise IndexError(f"touch sensor index must be in 0..{N_SENSORS - 1}, got {sensor}")
        return row
