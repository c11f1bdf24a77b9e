"""Named sensor faults, parsed from text such as ``camera_freeze@11-15.5``.

``NAME[:PARAM[:PARAM]][@T0-T1]``: no window means the whole run. Each fault acts on one stream
of the sensor layer (:mod:`demo.sensors.stream`); :data:`FAULTS` lists them with one line each.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .payloads import GazeEstimate, PadValues
from .stream import Fault, Reading
from pipeline.errors import InputError


# --- camera -----------------------------------------------------------------------------------
@dataclass
class CameraDrop(Fault):
    stream = "camera"

    def apply(self, reading, t, rng):
        return None if self.active(t) else reading


@dataclass
class CameraFreeze(Fault):
    """The frame captured just before the window, delivered again and again with a fresh stamp
    (a driver that lost its camera and keeps sending its last buffer)."""

    stream = "camera"
    _held: Reading | None = field(default=None, repr=False)

    def apply(self, reading, t, rng):
        if not self.active(t):
            self._held = reading
            return reading
        if self._held is None:
            self._held = reading
        return Reading(reading.stream, self._held.seq, reading.capture_t, self._held.value)

    def reset(self) -> None:
        self._held = None


@dataclass
class Delay(Fault):
    """Readings arrive ``delay_s`` late: what is delivered at t was captured at t - delay_s."""

    delay_s: float = 0.5
    _queue: list = field(default_factory=list, repr=False)

    def apply(self, reading, t, rng):
        self._queue.append(reading)
        delayed = _newest_captured_by(self._queue, t - self.delay_s)  # also drops what is too old to matter
        return delayed if self.active(t) else reading

    def acts_within(self, duration_s: float) -> bool:
        return super().acts_within(duration_s) and self.delay_s < duration_s  # else nothing arrives

    def reset(self) -> None:
        self._queue.clear()


@dataclass
class CameraDelay(Delay):
    """Camera frames arrive ``delay_s`` late."""

    stream = "camera"


def _newest_captured_by(queue: list, t_limit: float):
    """The newest reading captured at or before t_limit (None: nothing that old yet); drops older ones."""
    ready = [i for i, r in enumerate(queue) if r.capture_t <= t_limit + 1e-9]
    if not ready:
        return None
    newest = ready[-1]
    del queue[:newest]
    return queue[0]


# --- pose -------------------------------------------------------------------------------------
@dataclass
class KeypointJitter(Fault):
    """Gaussian noise of ``sigma_m`` metres on every detected keypoint."""

    sigma_m: float = 0.05
    stream = "pose"

    def apply(self, reading, t, rng):
        if not self.active(t):
            return reading
        from pipeline.skeleton import Skeleton

        jittered = [Skeleton(s.pixels, s.points + rng.normal(0.0, self.sigma_m, s.points.shape), s.scores)
                    for s in reading.value]
        return reading.with_value(jittered)


@dataclass
class KeypointJump(Fault):
    """One keypoint lifted ``lift_m`` metres toward the overhead camera, as when it is hidden and
    the depth image puts it on whatever is in front (the paper's wrist jumping onto the arm)."""

    part: str = "right_wrist"
    lift_m: float = 0.64
    stream = "pose"

    def apply(self, reading, t, rng):
        if not self.active(t):
            return reading
        from pipeline.skeleton import KEYPOINT_INDEX, Skeleton

        k = KEYPOINT_INDEX[self.part]
        out = []
        for s in reading.value:
            points = s.points.copy()
            points[k, 2] += self.lift_m
            out.append(Skeleton(s.pixels, points, s.scores))
        return reading.with_value(out)


@dataclass
class SpuriousSkeletons(Fault):
    """``count`` small false skeletons per frame (centimetre limbs, as OpenPose's ghosts)."""

    count: int = 3
    stream = "pose"

    def apply(self, reading, t, rng):
        if not self.active(t):
            return reading
        from demo.cell.camera import CameraConfig
        from pipeline.skeleton import Skeleton

        camera = CameraConfig()  # ghosts anywhere in the default image
        ghosts = []
        for _ in range(self.count):
            centre = rng.uniform((0.2, -1.0, 0.8), (1.4, 0.6, 1.6))
            points = centre + rng.normal(0.0, 0.02, (25, 3))
            pixels = (rng.uniform((0.0, 0.0), (float(camera.width_px), float(camera.height_px)))
                      + rng.normal(0.0, 4.0, (25, 2)))
            ghosts.append(Skeleton(pixels, points, rng.uniform(0.1, 0.5, 25)))
        return reading.with_value(list(reading.value) + ghosts)


@dataclass
class Bystander(Fault):
    """A second full-size person near the robot, not interacting: a copy of the user's skeleton
    moved ``offset_m`` along the table, fully detected, so the pipeline takes it for the user
    (the worst case: the real user's touch is judged from a stranger's hands and gaze)."""

    offset_m: tuple[float, float, float] = (-0.3, -0.9, 0.0)
    offset_px: tuple[float, float] = (-70.0, 0.0)
    stream = "pose"

    def apply(self, reading, t, rng):
        if not self.active(t) or not reading.value:
            return reading
        from pipeline.skeleton import Skeleton

        user = max(reading.value, key=lambda s: s.n_detected)
        detected = np.isfinite(user.points).all(axis=1)
        fill = np.nanmean(user.points, axis=0) if detected.any() else np.zeros(3)
        points = np.where(detected[:, None], user.points, fill) + np.asarray(self.offset_m)
        pixels = np.where(detected[:, None], user.pixels, np.nanmean(user.pixels, axis=0)) + np.asarray(self.offset_px)
        return reading.with_value(list(reading.value) + [Skeleton(pixels, points, np.full(25, 0.9))])


# --- gaze -------------------------------------------------------------------------------------
@dataclass
class GazeLoss(Fault):
    stream = "gaze"

    def apply(self, reading, t, rng):
        if not self.active(t):
            return reading
        nan2 = np.full(2, np.nan)
        return reading.with_value(GazeEstimate(nan2, nan2.copy()))


@dataclass
class GazeBias(Fault):
    """The gaze direction rotated by ``angle_rad`` in the image plane (about H)."""

    angle_rad: float = 0.5
    stream = "gaze"

    def apply(self, reading, t, rng):
        if not self.active(t):
            return reading
        head, gaze = reading.value.head_px, reading.value.gaze_px
        c, s = np.cos(self.angle_rad), np.sin(self.angle_rad)
        v = gaze - head
        return reading.with_value(GazeEstimate(head.copy(), head + np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])))


# --- pads -------------------------------------------------------------------------------------
@dataclass
class PadStuck(Fault):
    """One pad (its URDF link name) reads ``value`` whatever touches it."""

    pad: str = ""
    value: float = 1.0
    stream = "pads"

    def apply(self, reading, t, rng):
        if not self.active(t):
            return reading
        names = reading.value.names
        if self.pad not in names:
            raise InputError(f"fault {self.spec!r}: no pad named {self.pad!r} (pads are URDF links such as {names[0]!r})")
        values = reading.value.values.copy()
        values[names.index(self.pad)] = self.value
        return reading.with_value(PadValues(values, names, reading.value.capture_t))


@dataclass
class ArmBusDead(Fault):
    """All pads of one arm stop refreshing: from the window on they keep their last values and
    the time of their last reading, so they grow stale."""

    side: str = "right"
    stream = "pads"
    _last: PadValues | None = field(default=None, repr=False)

    def apply(self, reading, t, rng):
        if not self.active(t):
            self._last = reading.value
            return reading
        pads = reading.value
        held = self._last if self._last is not None else PadValues(
            np.zeros_like(pads.values), pads.names, np.full_like(pads.capture_t, -np.inf))
        on_arm = np.array([n.startswith(self.side + "_") for n in pads.names])
        return reading.with_value(PadValues(np.where(on_arm, held.values, pads.values), pads.names,
                                            np.where(on_arm, held.capture_t, pads.capture_t)))

    def reset(self) -> None:
        self._last = None


@dataclass
class PadDelay(Delay):
    """Pad readings arrive ``delay_s`` late: at t the pads read as they were at t - delay_s."""

    stream = "pads"


@dataclass(frozen=True)
class FaultType:
    summary: str
    params: tuple[str, ...]  # names of the ':'-separated parameters, in order
    make: Callable[..., Fault]


def _float(option: str, text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise InputError(f"fault {option}: {text!r} is not a number") from None
    if not math.isfinite(value):
        raise InputError(f"fault {option}: {text!r} must be finite")
    return value


def _positive(option: str, text: str) -> float:
    value = _float(option, text)
    if value <= 0:
        raise InputError(f"fault {option}: {text!r} must be > 0")
    return value


def _count(option: str, text: str) -> int:
    if not re.fullmatch(r"[0-9]+", text) or int(text) < 1:  # ASCII digits: str.isdigit takes '²'
        raise InputError(f"fault {option}: {text!r} must be a whole number >= 1")
    return _at_most(option, int(text), 50, "skeletons a frame")


def _at_most(option: str, value, high: float, unit: str):
    """Beyond ``high`` a value is in another unit (degrees, centimetres), not a big one."""
    if abs(value) > high:
        raise InputError(f"fault {option}: {value:g} is beyond {high:g} ({unit})")
    return value


def _angle(option: str, text: str) -> float:
    value = _float(option, text)
    if abs(value) > math.pi:
        raise InputError(f"fault {option}: {value:g} is beyond pi: radians ({value:g} degrees would be "
                         f"{math.radians(value):.3f})")
    return value


def _side(text: str) -> str:
    if text not in ("left", "right"):
        raise InputError(f"fault arm_bus_dead:SIDE: {text!r} must be left or right")
    return text


def _keypoint(option: str, text: str) -> str:
    from pipeline.skeleton import KEYPOINT_INDEX

    if text not in KEYPOINT_INDEX:
        raise InputError(f"fault {option}: {text!r} is not a BODY_25 keypoint (e.g. right_wrist, nose)")
    return text


FAULTS: dict[str, FaultType] = {
    "camera_drop": FaultType("no camera frame delivered", (), lambda **w: CameraDrop(**w)),
    "camera_freeze": FaultType("the last frame delivered again, with a fresh time stamp", (),
                               lambda **w: CameraFreeze(**w)),
    "camera_delay": FaultType("frames arrive S seconds late", ("S",),
                              lambda d, **w: CameraDelay(delay_s=_at_most("camera_delay:S", _positive("camera_delay:S", d), 60, "seconds"), **w)),
    "gaze_loss": FaultType("no gaze estimate", (), lambda **w: GazeLoss(**w)),
    "gaze_bias": FaultType("gaze direction rotated by RAD in the image", ("RAD",),
                           lambda a, **w: GazeBias(angle_rad=_angle("gaze_bias:RAD", a), **w)),
    "keypoint_jump": FaultType("a keypoint (BODY_25 name, e.g. right_wrist) lifted M metres onto what is in front",
                               ("PART", "M"), lambda part, m, **w: KeypointJump(
                                   part=_keypoint("keypoint_jump:PART", part),
                                   lift_m=_at_most("keypoint_jump:M", _float("keypoint_jump:M", m), 3, "metres"), **w)),
    "keypoint_jitter": FaultType("Gaussian noise of M metres on every keypoint", ("M",),
                                 lambda m, **w: KeypointJitter(
                                     sigma_m=_at_most("keypoint_jitter:M", _positive("keypoint_jitter:M", m), 1, "metres"), **w)),
    "spurious_skeletons": FaultType("N small false skeletons per frame", ("N",),
                                    lambda n, **w: SpuriousSkeletons(count=_count("spurious_skeletons:N", n), **w)),
    "bystander": FaultType("a second full-size person near the robot, not interacting (taken for the user)", (),
                           lambda **w: Bystander(**w)),
    "pad_stuck_on": FaultType("one pad (its URDF link name) forced on", ("NAME",),
                              lambda name, **w: PadStuck(pad=name, value=1.0, **w)),
    "pad_stuck_off": FaultType("one pad (its URDF link name) forced off", ("NAME",),
                               lambda name, **w: PadStuck(pad=name, value=0.0, **w)),
    "arm_bus_dead": FaultType("all pads of one arm (left or right) stop refreshing", ("SIDE",),
                              lambda side, **w: ArmBusDead(side=_side(side), **w)),
    "pad_delay": FaultType("pad readings arrive S seconds late", ("S",),
                           lambda d, **w: PadDelay(delay_s=_at_most("pad_delay:S", _positive("pad_delay:S", d), 60, "seconds"), **w)),
}


def parse_window(spec: str, text: str) -> tuple[float, float]:
    # the dash between the two times, not one of an exponent (1e-05-3.0 is 1e-05 to 3.0)
    match = re.fullmatch(r"(.*?[^eE-])-(.+)", text.strip())
    if match is None:
        raise InputError(f"fault {spec!r}: window {text!r} must be T0-T1 (seconds)")
    start, end = match.groups()
    t0, t1 = _float(spec, start), _float(spec, end)
    if not 0 <= t0 < t1:
        raise InputError(f"fault {spec!r}: window {text!r} needs 0 <= T0 < T1")
    return t0, t1


def parse_fault(spec: str) -> Fault:
    """A fault from ``NAME[:PARAMS][@T0-T1]``; a clear error naming what is wrong."""
    text = spec.strip()
    body, at, window = text.partition("@")
    name, *params = body.split(":")
    kind = FAULTS.get(name)
    if kind is None:
        raise InputError(f"unknown fault {name!r} in {spec!r}; faults: {', '.join(FAULTS)}")
    if len(params) != len(kind.params):
        usage = ":".join((name, *kind.params))
        raise InputError(f"fault {spec!r}: expected {usage}")
    t0, t1 = parse_window(spec, window) if at else (-math.inf, math.inf)
    return kind.make(*params, t0=t0, t1=t1, spec=text)


def check_targets(faults, pad_names=None) -> None:
    """Every pad a fault names must exist: a typo is an error before the run, not a silent no-op.
    ``pad_names``: the robot's (default: those of the project's Baxter URDF)."""
    if pad_names is None and any(getattr(f, "pad", None) is not None for f in faults):
        from demo.cell.robot import urdf_pad_names

        pad_names = urdf_pad_names()
    for fault in faults:
        pad = getattr(fault, "pad", None)
        if pad is not None and pad not in pad_names:
            near = [n for n in pad_names if n.split("_")[:2] == pad.split("_")[:2]] or list(pad_names)[:3]
            raise InputError(f"fault {fault.spec!r}: no pad named {pad!r}; pads are URDF links such as "
                             f"{', '.join(near[:4])}")


def fault_help() -> str:
    """One line per fault, for --help and the README."""
    return "\n".join(f"{':'.join((n, *k.params))}: {k.summary}" for n, k in FAULTS.items())
