"""The per-frame observation: everything the method needs from one moment of the robot's senses."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

NAN3 = np.full(3, np.nan)
NAN2 = np.full(2, np.nan)

# Names of the two points of interest that are the user's own hands (their gaze angles are gated).
LEFT_HAND_POI = "left_hand"
RIGHT_HAND_POI = "right_hand"


@dataclass(frozen=True)
class Observation:
    """One pipeline frame, from a real robot's recording or from the simulation.

    - ``t``: time stamp (s).
    - ``touch``: (n_s,) binary touch states of the sensors (1 = touched).
    - ``sensor_positions``: (n_s, 3) sensor positions (m), same frame as the hands.
    - ``hand_left`` / ``hand_right``: (3,) the user's left / right hand (m); NaN when not detected.
    - ``head_px`` / ``gaze_px``: (2,) head centroid H and gaze point G (image pixels); NaN when
      there is no gaze estimate.
    - ``poi_px``: points of interest by name -> (2,) image pixels (NaN when not visible).

    Every value must be finite to be used: an infinite one is stored as NaN, unknown, so a
    sensor that reports "infinitely far" can never make a frame valid.
    """

    t: float
    touch: np.ndarray
    sensor_positions: np.ndarray
    hand_left: np.ndarray = field(default_factory=lambda: NAN3.copy())
    hand_right: np.ndarray = field(default_factory=lambda: NAN3.copy())
    head_px: np.ndarray = field(default_factory=lambda: NAN2.copy())
    gaze_px: np.ndarray = field(default_factory=lambda: NAN2.copy())
    poi_px: Mapping[str, np.ndarray] = field(default_factory=dict)

    def __post_init__(self) -> None:
        touch = np.asarray(self.touch, dtype=float).reshape(-1)
        sensors = np.asarray(self.sensor_positions, dtype=float)
        if sensors.shape != (touch.size, 3):
            raise ValueError(
                f"Observation.sensor_positions must have shape ({touch.size}, 3) to match "
                f"touch, got {sensors.shape}"
            )
        object.__setattr__(self, "touch", _unknown_if_infinite(touch))
        object.__setattr__(self, "sensor_positions", _unknown_if_infinite(sensors))
        for name, size in (("hand_left", 3), ("hand_right", 3), ("head_px", 2), ("gaze_px", 2)):
            value = np.asarray(getattr(self, name), dtype=float).reshape(-1)
            if value.size != size:
                raise ValueError(f"Observation.{name} must have {size} values, got {value.size}")
            object.__setattr__(self, name, _unknown_if_infinite(value))
        object.__setattr__(
            self, "poi_px", {str(k): _unknown_if_infinite(np.asarray(v, dtype=float).reshape(2))
                             for k, v in self.poi_px.items()}
        )


def _unknown_if_infinite(values: np.ndarray) -> np.ndarray:
    if np.isinf(values).any():
        return np.where(np.isinf(values), np.nan, values)
    return values
