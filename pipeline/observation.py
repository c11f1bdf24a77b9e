"""The per-frame observation: everything the method needs from one moment of the robot's senses."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

NAN3 = np.full(3, np.nan)
NAN2 = np.full(2, np.nan)

# A pixel coordinate farther than this from the image origin is no measurement (no camera image is
# 100 000 pixels wide; the gaze point G lies a gaze vector's length from H): it is unknown. Without
# it a head pixel of 1e300 put every point of interest in one direction, an angle of 0 to each:
# "looking at the task" on a valid frame.
MAX_PIXEL_ABS = 1e5
# Positions (m) beyond this are no measurement either: a hand at 1e155 m overflowed the distance
# to infinity, which read as "far" on a valid frame.
MAX_POSITION_ABS_M = 1e6
# Time stamps are seconds: from any start, or since 1970 (1.7e9 s). A stamp beyond 1e10 s (the year
# 2286) is in another unit, most likely a recording's nanoseconds (1.7e18), where a 1 s window
# would hold one frame: refused, not reinterpreted.
MAX_TIME_S = 1e10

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
    - ``image_size_px``: (width, height) of the camera image, if known: a head centroid outside it
      (by more than a pixel) is no measurement and is unknown. The gaze point G may lie outside:
      it is H plus a direction.

    Every value must be finite to be used: an infinite one is stored as NaN, unknown, so a
    sensor that reports "infinitely far" can never make a frame valid; so is a pixel coordinate
    beyond ``MAX_PIXEL_ABS`` (1e5) in magnitude, and a position beyond ``MAX_POSITION_ABS_M``
    (1e6 m). Each array is copied: a caller that reuses its buffers cannot change a frame after
    it was checked. A touch reading other than
    0 or 1 (an error code, a half-read value) is unknown too: the pads are binary.
    """

    t: float
    touch: np.ndarray
    sensor_positions: np.ndarray
    hand_left: np.ndarray = field(default_factory=lambda: NAN3.copy())
    hand_right: np.ndarray = field(default_factory=lambda: NAN3.copy())
    head_px: np.ndarray = field(default_factory=lambda: NAN2.copy())
    gaze_px: np.ndarray = field(default_factory=lambda: NAN2.copy())
    poi_px: Mapping[str, np.ndarray] = field(default_factory=dict)
    image_size_px: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        if not math.isfinite(_number("Observation.t", self.t)):
            raise ValueError(f"Observation.t must be a finite time stamp (s), got {self.t!r}")
        if abs(float(self.t)) > MAX_TIME_S:
            raise ValueError(f"Observation.t must be in seconds, got {self.t!r} (beyond {MAX_TIME_S:g} s: "
                             "nanoseconds? divide by 1e9)")
        object.__setattr__(self, "t", float(self.t))
        touch = _array("Observation.touch", self.touch).reshape(-1)
        sensors = _array("Observation.sensor_positions", self.sensor_positions)
        if sensors.size == 0 and touch.size == 0:
            sensors = sensors.reshape(0, 3)
        if sensors.shape != (touch.size, 3):
            raise ValueError(
                f"Observation.sensor_positions must have shape ({touch.size}, 3) to match "
                f"touch, got {sensors.shape}"
            )
        object.__setattr__(self, "touch", np.where((touch == 0.0) | (touch == 1.0), touch, np.nan))
        object.__setattr__(self, "sensor_positions", unknown_if_implausible_m(sensors))
        for name, size in (("hand_left", 3), ("hand_right", 3), ("head_px", 2), ("gaze_px", 2)):
            value = _array(f"Observation.{name}", getattr(self, name)).reshape(-1)
            if value.size != size:
                raise ValueError(f"Observation.{name} must have {size} values, got {value.size}")
            known = _unknown_if_implausible_px if name.endswith("_px") else unknown_if_implausible_m
            object.__setattr__(self, name, known(value))
        if not isinstance(self.poi_px, Mapping):
            raise ValueError(f"Observation.poi_px must map names to (2,) pixels, got {type(self.poi_px).__name__}")
        pois = {}
        for key, value in self.poi_px.items():
            pixel = _array(f"Observation.poi_px[{key!r}]", value).reshape(-1)
            if pixel.size != 2:
                raise ValueError(f"Observation.poi_px[{key!r}] must have 2 values (pixels), got {pixel.size}")
            pois[str(key)] = _unknown_if_implausible_px(pixel)
        object.__setattr__(self, "poi_px", pois)
        if self.image_size_px is not None:
            size = _array("Observation.image_size_px", self.image_size_px).reshape(-1)
            if size.size != 2 or not (np.isfinite(size).all() and (size > 0).all()):
                raise ValueError(f"Observation.image_size_px must be (width, height) > 0, got {self.image_size_px!r}")
            object.__setattr__(self, "image_size_px", (float(size[0]), float(size[1])))
            head = self.head_px
            with np.errstate(invalid="ignore"):
                outside = bool(((head < -1.0) | (head > size + 1.0)).any())
            if outside:  # a head centroid of 5000 px in a 424 px image put every POI in one direction
                object.__setattr__(self, "head_px", np.full(2, np.nan))


def _number(name: str, value) -> float:
    try:
        return float(value)
    except (TypeError, ValueError, OverflowError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None


def _array(name: str, value) -> np.ndarray:
    """``value`` as a float array of its own (a copy), or a ValueError naming the field (not
    numpy's own words)."""
    try:
        return np.array(value, dtype=float)
    except (TypeError, ValueError, OverflowError) as exc:
        raise ValueError(f"{name} must be numbers of one shape, got {value!r:.80} ({exc})") from None


def _unknown_if_implausible_px(values: np.ndarray) -> np.ndarray:
    """Pixels: NaN where infinite or beyond ``MAX_PIXEL_ABS`` (NaN stays NaN)."""
    with np.errstate(invalid="ignore"):
        far = ~(np.abs(values) <= MAX_PIXEL_ABS) & ~np.isnan(values)
    return np.where(far, np.nan, values) if far.any() else values


def unknown_if_implausible_m(values: np.ndarray) -> np.ndarray:
    """Positions (m): NaN where infinite or beyond ``MAX_POSITION_ABS_M`` (NaN stays NaN); the
    Observation's rule, for others that read positions (``pipeline.skeleton.near_sensors``)."""
    with np.errstate(invalid="ignore"):
        far = ~(np.abs(values) <= MAX_POSITION_ABS_M) & ~np.isnan(values)
    return np.where(far, np.nan, values) if far.any() else values
