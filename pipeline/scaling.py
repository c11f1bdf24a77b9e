"""The four scaling constants that map the features to [0, 1], fitted on training data.

The paper scales hand distance, hand speed, gaze angle and gaze speed by their maxima "as seen
during training", constant afterwards. They belong to the model: a classifier trained on
features scaled one way is meaningless on features scaled another, so they are saved with it.

One departure: the hand speed's constant is a high quantile (``HAND_SPEED_QUANTILE``) of the
training speeds, not their maximum, and faster readings clip to 1. The fastest "hand speeds"
are keypoint jumps (a hidden wrist read on the robot's surface: 5.6-5.7 m/s in the default
data, next to 2.1 m/s for the fastest real motion), so the maximum was set by one or two frames
and squeezed every real hand motion towards 0 (median HS of touches 0.004, the paper's 0.035).
"""
from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Iterable

import numpy as np
from .errors import InputError


# the share of training hand speeds at or under d_dot_max (see the module's docstring)
HAND_SPEED_QUANTILE = 0.995
# The reduced vector's speeds are taken against the newest earlier frame at least this much older
# (pipeline.features.FeatureConfig.speed_baseline_s), and so are the gaze speeds the scale is
# fitted on. Differences of frame times may round: 0.2 s may read 0.19999999.
SPEED_BASELINE_S = 0.2
SPEED_EPS_S = 1e-6


def baseline_references(t: np.ndarray, baseline_s: float = SPEED_BASELINE_S) -> np.ndarray:
    """For each frame, the index of the newest earlier one at least ``baseline_s`` older, else of
    the one before it (index -1 for the first frame)."""
    before = np.arange(t.size) - 1
    ref = np.searchsorted(t, t - baseline_s + SPEED_EPS_S, side="right") - 1
    return np.where(ref < 0, before, np.minimum(ref, before))


@dataclass(frozen=True)
class FeatureScaling:
    """Maxima in SI units: distance (m), hand speed (m/s), gaze angle (rad), gaze speed (rad/s).

    The defaults are placeholders for data that did not record its own constants: 1 m of
    hand-sensor distance, 2 m/s, the full angle pi, and 12 rad/s (the paper's CSVs imply a gaze
    speed maximum of about 3.8 alpha_max per second). Fit them on your training data.
    """

    d_max_m: float = 1.0
    d_dot_max_mps: float = 2.0
    alpha_max_rad: float = math.pi
    alpha_dot_max_radps: float = 12.0

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if not isinstance(value, (int, float)) or isinstance(value, bool):
                raise InputError(f"FeatureScaling.{f.name} must be a number, got {value!r}")
            if not math.isfinite(value) or value <= 0:
                raise InputError(f"FeatureScaling.{f.name} must be finite and > 0, got {value!r}")
            object.__setattr__(self, f.name, float(value))

    @classmethod
    def fit(cls, d_m, d_dot_mps, alpha_rad, alpha_dot_radps,
            hand_speed_quantile: float = HAND_SPEED_QUANTILE) -> FeatureScaling:
        """The maxima of raw training values (NaN and inf, i.e. frames without a value, ignored),
        but for the hand speed: its ``hand_speed_quantile`` (1.0: the maximum, as the paper)."""
        if not 0.5 <= hand_speed_quantile <= 1.0:
            raise InputError(f"hand_speed_quantile must be in [0.5, 1], got {hand_speed_quantile!r}")
        maxima = {}
        for name, values in (
            ("d_max_m", d_m), ("d_dot_max_mps", d_dot_mps),
            ("alpha_max_rad", alpha_rad), ("alpha_dot_max_radps", alpha_dot_radps),
        ):
            v = np.asarray(values, dtype=float).reshape(-1)
            v = v[np.isfinite(v)]
            if v.size == 0 or v.max() <= 0:
                raise InputError(f"cannot fit {name}: no finite positive training value")
            if name == "d_dot_max_mps" and hand_speed_quantile < 1.0:
                positive = v[v > 0]  # a hand at rest says nothing of how fast hands move
                maxima[name] = float(np.quantile(positive, hand_speed_quantile))
            else:
                maxima[name] = float(v.max())
        return cls(**maxima)

    @classmethod
    def fit_episodes(cls, episodes: Iterable[tuple[np.ndarray, ...]]) -> FeatureScaling:
        """Fit from raw per-frame values of whole episodes: ``(t_s, d_m, alpha_rad, d_dot_mps)``
        each (``FrameFeatures.t``, ``.d_m``, ``.alpha_rad``, ``.d_dot_mps``).

        ``d_m`` is the frame's smallest hand-to-active-sensor distance (inf when it has none),
        ``d_dot_mps`` its hand speed, and ``alpha_rad`` its smallest gaze angle. The gaze speed
        is the backward difference against the frame the feature takes it against
        (:func:`baseline_references`: the one before at 4-5 Hz, two back at 10 Hz), where both
        have an angle; one-step differences at 10 Hz gave a scale that GS never reached. An
        episode given as ``(t_s, d_m, alpha_rad)`` takes its hand speeds the same way from d_m,
        between consecutive frames that both have a touch.
        """
        d_all, a_all, dd_all, da_all = [], [], [], []
        for episode in episodes:
            t, d, a, *speed = (np.asarray(x, dtype=float).reshape(-1) for x in episode)
            if not (t.size == d.size == a.size) or (speed and speed[0].size != t.size):
                raise InputError("fit_episodes: t, d_m, alpha_rad (and d_dot_mps) must have the same length")
            dt = np.diff(t)
            if np.any(dt <= 0):
                raise InputError("fit_episodes: time stamps must increase within an episode")
            d_all.append(d)
            a_all.append(a)
            with np.errstate(invalid="ignore"):
                dd_all.append(speed[0] if speed else np.abs(np.diff(d)) / dt)
                ref = baseline_references(t)[1:]
                da_all.append(np.abs(a[1:] - a[ref]) / (t[1:] - t[ref]))
        if not d_all:
            raise InputError("fit_episodes: no episodes")
        return cls.fit(np.concatenate(d_all), np.concatenate(dd_all),
                       np.concatenate(a_all), np.concatenate(da_all))

    def to_dict(self) -> dict[str, float]:
        return asdict(self)

    @classmethod
    def from_dict(cls, data, source: str = "scaling") -> FeatureScaling:
        names = [f.name for f in fields(cls)]
        if not isinstance(data, dict):
            raise InputError(f"{source}: expected an object with keys {names}, got {type(data).__name__}")
        missing = [n for n in names if n not in data]
        extra = [k for k in data if k not in names]
        if missing or extra:
            raise InputError(f"{source}: missing keys {missing}, unknown keys {extra}; expected {names}")
        try:
            return cls(**{n: data[n] for n in names})
        except ValueError as exc:
            raise InputError(f"{source}: {exc}") from None

    def save(self, path: str | Path) -> None:
        Path(path).write_text(json.dumps(self.to_dict(), indent=2) + "\n")

    @classmethod
    def load(cls, path: str | Path) -> FeatureScaling:
        path = Path(path)
        try:
            data = json.loads(path.read_text())
        except json.JSONDecodeError as exc:
            raise InputError(f"{path}: not valid JSON ({exc})") from None
        return cls.from_dict(data, source=str(path))
