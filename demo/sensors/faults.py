"""Named sensor faults, parsed from text such as ``camera_freeze@11-15.5``.

``NAME[:PARAM[:PARAM]][@T0-T1]``: no window means the whole run. Each fault acts on one stream
of the sensor layer (:mod:`demo.sensors.stream`); :data:`FAULTS` lists them with one line each.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .stream import Fault, Reading
from pipeline.errors import InputError


@dataclass(frozen=True)
class PadValues:
    """The pads stream's payload: one touch value per pad, named by its URDF link, and when
    each was last read (its arm's last refresh)."""

    values: np.ndarray
    names: tuple[str, ...]
    capture_t: np.ndarray


@dataclass(frozen=True)
class SceneCapture:
    """The camera stream's payload: the rendered frame and what the scene was when it was taken
    (the simulated detectors read the true pose of that instant, so a frozen or late frame
    carries its own old pose)."""

    frame: object  # demo.cell.camera.CameraFrame
    keypoints_world: np.ndarray  # (25, 3)
    head_centre: np.ndarray  # (3,)
    gaze_direction: np.ndarray  # (3,)


@dataclass(frozen=True)
class GazeEstimate:
    """The gaze stream's payload: head centre H and gaze point G in pixels (NaN: no estimate)."""

    head_px: np.ndarray
    gaze_px: np.ndarray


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


# --- gaze -------------------------------------------------------------------------------------
@dataclass
class GazeLoss(Fault):
    stream = "gaze"

    def apply(self, reading, t, rng):
        if not self.active(t):
            return reading
        nan2 = np.full(2, np.nan)
        return reading.with_value(GazeEstimate(nan2, nan2.copy()))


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


FAULTS: dict[str, FaultType] = {
    "camera_drop": FaultType("no camera frame delivered", (), lambda **w: CameraDrop(**w)),
    "camera_freeze": FaultType("the last frame delivered again, with a fresh time stamp", (),
                               lambda **w: CameraFreeze(**w)),
    "keypoint_jitter": FaultType("Gaussian noise of M metres on every keypoint", ("M",),
                                 lambda m, **w: KeypointJitter(sigma_m=_positive("keypoint_jitter:M", m), **w)),
    "gaze_loss": FaultType("no gaze estimate", (), lambda **w: GazeLoss(**w)),
    "pad_stuck_on": FaultType("one pad (its URDF link name) forced on", ("NAME",),
                              lambda name, **w: PadStuck(pad=name, value=1.0, **w)),
    "pad_stuck_off": FaultType("one pad (its URDF link name) forced off", ("NAME",),
                               lambda name, **w: PadStuck(pad=name, value=0.0, **w)),
}


def parse_window(spec: str, text: str) -> tuple[float, float]:
    start, sep, end = text.partition("-")
    if not sep:
        raise InputError(f"fault {spec!r}: window {text!r} must be T0-T1 (seconds)")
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


def check_targets(faults, pad_names) -> None:
    """Every pad a fault names must exist: a typo is an error before the run, not a silent no-op."""
    for fault in faults:
        pad = getattr(fault, "pad", None)
        if pad is not None and pad not in pad_names:
            near = [n for n in pad_names if n.split("_")[:2] == pad.split("_")[:2]] or list(pad_names)[:3]
            raise InputError(f"fault {fault.spec!r}: no pad named {pad!r}; pads are URDF links such as "
                             f"{', '.join(near[:4])}")


def fault_help() -> str:
    """One line per fault, for --help and the README."""
    return "\n".join(f"{':'.join((n, *k.params))}: {k.summary}" for n, k in FAULTS.items())
