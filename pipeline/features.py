"""Per-frame features of the paper (Sec. II-C; docs/method.md, "Features").

For hand h in {L, R}, sensor j and point of interest i (all scaled to [0, 1], 1 = "as far as it
gets", values beyond the training maxima clipped to 1):

- ``d_hj = ||p_h - p_j|| / d_max`` if sensor j is active, else 1 (gamma-gating; none in the
  HP-only ablation, ``FeatureConfig.gating = False``);
- ``alpha_i = angle(HG, Hp_i) / alpha_max`` in the image plane; the angle to the left hand is
  computed only if some active sensor has ``d_Lj <= d_Rj``, to the right hand only if some has
  ``d_Rj < d_Lj``, otherwise 1 (ties go to the left hand); other POIs are never gated;
- speeds are backward differences over the real time between frames, divided by their maxima;
  the hand speed d_dot' is that of the (hand, sensor) pair that gives d', against the same
  pair's distance when it was last measured, whether that sensor was active then or not (see
  "Hand speed" below);
- the reduced vector is ``[gamma', d', d_dot', alpha', alpha_dot']`` with ``gamma' = max_j
  gamma_j``, ``d' = min_hj d_hj``, ``alpha' = min_i alpha_i`` and the speeds of d' and alpha'.

Fail-safe: every value the reduced vector needs must be finite, or that feature is NaN and the
frame is invalid (the runtime then counts it as unintentional). During a touch both hands must
be detected (the hidden one might be the one touching), and the gaze and all ungated POIs must be
known. Frames without touch need no hands (gating makes d' = 1). Speeds are taken against the
last frame whose value was known, over the real time since then, so one lost frame does not
also cost the next.

Hand speed: the backward difference of the gated d' itself jumps from 1 to the touch distance
when a touch starts and back when it ends, so every touch would start (and end) at full hand
speed. The paper's data shows no such jump (file 1: median hand speed 0.046 on the first
touch frame, 0.035 during touches, and it varies in frames without touch), so d_dot' is the
rate of change of the distance of the pair that gives d' now, measured in metres, ungated; 0
without touch (d' stays 1) and when that pair was never measured before.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from .feature_sets import REDUCED_TO_DATASET
from .observation import LEFT_HAND_POI, RIGHT_HAND_POI, Observation
from .scaling import SPEED_BASELINE_S, SPEED_EPS_S, FeatureScaling, baseline_references

DEFAULT_POIS = (LEFT_HAND_POI, RIGHT_HAND_POI, "tool_tip", "screen", "workpiece")
_HISTORY_FRAMES = 16   # frames kept for the speeds at least (more when they span under the baseline)
_SPEED_EPS_S = SPEED_EPS_S  # differences of frame times may round: 0.2 s may read 0.19999999


@dataclass(frozen=True)
class FeatureConfig:
    """What the extractor computes.

    - ``poi_names``: the points of interest, in the order of the full vector; each frame's
      ``Observation.poi_px`` must have them all (NaN when not visible).
    - ``gating``: gamma-gating of the distances (False for the HP-only ablation: every sensor
      counts, touched or not).
    - ``compute_full``: also build the full per-sensor vector (a little slower).
    - ``speed_baseline_s``: the reduced vector's speeds are taken against the newest earlier
      frame at least this much older that has the value (else the last one that has it).
    """

    poi_names: tuple[str, ...] = DEFAULT_POIS
    gating: bool = True
    compute_full: bool = True
    # Speeds span at least this long: the previous frame at the paper's 4-5 Hz, two frames back
    # at 10 Hz. Over one 0.1 s frame, estimation noise alone reads as fast motion (the gaze
    # angle's frame-to-frame jitter as 3 rad/s), and a model trained on 4 Hz data would see
    # every 10 Hz frame as a moving gaze.
    speed_baseline_s: float = SPEED_BASELINE_S

    def __post_init__(self) -> None:
        if not self.speed_baseline_s >= 0:
            raise ValueError(f"FeatureConfig.speed_baseline_s must be >= 0, got {self.speed_baseline_s}")
        names = tuple(str(n) for n in self.poi_names)
        if len(set(names)) != len(names):
            raise ValueError(f"FeatureConfig.poi_names has duplicates: {names}")
        object.__setattr__(self, "poi_names", names)


@dataclass(frozen=True, slots=True)
class FrameFeatures:
    """The features of one frame.

    ``reduced`` is ``[gamma', d', d_dot', alpha', alpha_dot']``; ``d_m``, ``d_dot_mps`` and
    ``alpha_rad`` are the unscaled d', d_dot' and alpha' (m, m/s, rad; d_m inf when the frame has
    no active sensor, alpha_rad inf with only gated POIs), what :meth:`FeatureScaling.fit_episodes`
    fits on; ``full`` is the per-sensor vector laid out
    as :func:`full_feature_names` says (None when not computed).
    """

    t: float
    reduced: np.ndarray
    d_m: float
    alpha_rad: float
    full: np.ndarray | None = field(default=None, repr=False)
    d_dot_mps: float = 0.0  # the unscaled hand speed d_dot' (m/s), what the scaling fits d_dot_max on

    @property
    def valid(self) -> bool:
        return bool(np.isfinite(self.reduced).all())

    @property
    def dataset_row(self) -> np.ndarray:
        """The reduced vector in the paper's CSV column order ``[TS, HP, GA, GS, HS]``."""
        return self.reduced[REDUCED_TO_DATASET]

    gamma = property(lambda self: float(self.reduced[0]))
    d = property(lambda self: float(self.reduced[1]))
    d_dot = property(lambda self: float(self.reduced[2]))
    alpha = property(lambda self: float(self.reduced[3]))
    alpha_dot = property(lambda self: float(self.reduced[4]))


def full_feature_names(n_sensors: int, poi_names: tuple[str, ...] = DEFAULT_POIS) -> list[str]:
    """Names of the full vector: gamma_j, d_Lj, d_Rj, d_dot_Lj, d_dot_Rj, alpha_i, alpha_dot_i."""
    names = []
    for prefix in ("gamma", "d_L", "d_R", "d_dot_L", "d_dot_R"):
        names += [f"{prefix}[{j}]" for j in range(n_sensors)]
    names += [f"alpha[{p}]" for p in poi_names]
    names += [f"alpha_dot[{p}]" for p in poi_names]
    return names


# ---------------------------------------------------------------------------------------------
# The equations, as pure functions.

def hand_sensor_distances_m(hands: np.ndarray, sensors: np.ndarray) -> np.ndarray:
    """(2, n) Euclidean distances (m) from the hands (2 x 3: left, right) to the sensors (n x 3)."""
    diff = sensors[None, :, :] - hands[:, None, :]
    with np.errstate(over="ignore"):
        distances = np.sqrt((diff * diff).sum(axis=2))
    # a distance that overflowed is no measurement: unknown, never "far"
    return np.where(np.isinf(distances), np.nan, distances)


def scale_to_unit(value, maximum: float):
    """``value / maximum`` clipped at 1 (inf, the "none" marker, becomes 1; NaN stays NaN)."""
    return np.minimum(np.asarray(value, dtype=float) / maximum, 1.0)


def gated_distances(distances_m: np.ndarray, active: np.ndarray, d_max_m: float) -> np.ndarray:
    """Eq. (1): scaled distances where the sensor is active, 1 where it is not."""
    return np.where(active, scale_to_unit(distances_m, d_max_m), 1.0)


def hand_gaze_gates(distances_m: np.ndarray) -> tuple[bool, bool]:
    """Eq. (3)'s conditions: (alpha_L computed, alpha_R computed), over the sensor columns
    given (the active ones when gated): left if one has d_Lj <= d_Rj, right if one has
    d_Rj < d_Lj (both when each hand is the closer one to at least one of them)."""
    d_left, d_right = distances_m
    return bool((d_left <= d_right).any()), bool((d_right < d_left).any())


def gaze_angle_rad(head_px, gaze_px, poi_px) -> float:
    """Angle in [0, pi] between the gaze H->G and H->p_i (image plane, pixels).

    NaN where undefined: a missing point, a zero-length gaze, or a POI on the head centroid.
    """
    hx, hy = float(head_px[0]), float(head_px[1])
    return angle_between_2d(float(gaze_px[0]) - hx, float(gaze_px[1]) - hy,
                            float(poi_px[0]) - hx, float(poi_px[1]) - hy)


def angle_between_2d(ux: float, uy: float, vx: float, vy: float) -> float:
    """Unsigned angle between two 2D vectors (rad); NaN if one is zero-length or not finite."""
    if (ux == 0.0 and uy == 0.0) or (vx == 0.0 and vy == 0.0):
        return math.nan
    return math.atan2(abs(ux * vy - uy * vx), ux * vx + uy * vy)  # NaN in, NaN out


def backward_speed(now, before, dt_s: float, value_max: float, speed_max: float):
    """Eq. (2)/(4): ``|x(t) - x(t - dt)| / dt``, with x scaled by value_max, over speed_max, clipped."""
    return np.minimum(np.abs(np.asarray(now) - before) * value_max / (dt_s * speed_max), 1.0)


def reduced_from_raw(t_s, gamma, d_m, alpha_rad, scaling: FeatureScaling, d_dot_mps,
                     speed_baseline_s: float | None = None) -> np.ndarray:
    """The reduced vectors (n x 5) of one episode from its raw per-frame values
    (``FrameFeatures.t``, ``.gamma``, ``.d_m``, ``.alpha_rad``, ``.d_dot_mps``).

    Gives exactly what :class:`FeatureExtractor` gives frame by frame (for an episode without
    invalid frames), so that data can be recorded raw and scaled once the constants are fitted.
    """
    t, g, d_raw, a_raw, dd_raw = (np.asarray(x, dtype=float).reshape(-1)
                                  for x in (t_s, gamma, d_m, alpha_rad, d_dot_mps))
    if not (t.size == g.size == d_raw.size == a_raw.size == dd_raw.size):
        raise ValueError("reduced_from_raw: t_s, gamma, d_m, alpha_rad and d_dot_mps must have the same length")
    dt = np.diff(t)
    if np.any(~(dt > 0)):
        raise ValueError("reduced_from_raw: time stamps must increase")
    d = scale_to_unit(d_raw, scaling.d_max_m)
    a = scale_to_unit(a_raw, scaling.alpha_max_rad)
    d_dot = scale_to_unit(dd_raw, scaling.d_dot_max_mps)
    baseline = FeatureConfig().speed_baseline_s if speed_baseline_s is None else speed_baseline_s
    ref = baseline_references(t, baseline)  # the newest frame at least the baseline older, else the one before
    a_dot = np.zeros_like(a)
    a_dot[1:] = backward_speed(a[1:], a[ref[1:]], t[1:] - t[ref[1:]], scaling.alpha_max_rad,
                               scaling.alpha_dot_max_radps)
    return np.column_stack([g, d, d_dot, a, a_dot])


def _unit(value: float) -> float:
    """Scalar clip at 1 that keeps NaN (Python's min() would not)."""
    return 1.0 if value >= 1.0 else value


# ---------------------------------------------------------------------------------------------

class FeatureExtractor:
    """Stateful per-frame extractor: keeps the previous frame for the speeds.

    ``update(observation)`` returns :class:`FrameFeatures`. The first frame (and the first after
    :meth:`reset`) has zero speeds. Time stamps must increase.
    """

    def __init__(self, scaling: FeatureScaling | None = None, config: FeatureConfig | None = None):
        self.scaling = scaling or FeatureScaling()
        self.config = config or FeatureConfig()
        names = self.config.poi_names
        self._left_poi = names.index(LEFT_HAND_POI) if LEFT_HAND_POI in names else None
        self._right_poi = names.index(RIGHT_HAND_POI) if RIGHT_HAND_POI in names else None
        self.reset()

    def reset(self) -> None:
        self._last_t: float | None = None  # the previous frame, for the time check
        self._prev_t: float | None = None  # the last frame with d' and alpha' known, for speeds
        self._prev_alpha = math.nan
        self._prev_d_full = self._prev_alpha_full = None
        self._n_sensors: int | None = None
        # every (hand, sensor) distance when last measured, and when: for the hand speed
        self._pair_m = self._pair_t = None
        # the last frames' distances and (valid frames') alpha', for speeds over the baseline
        self._dist_history: deque = deque()
        self._alpha_history: deque = deque()

    def update(self, obs: Observation) -> FrameFeatures:
        s, cfg = self.scaling, self.config
        t = float(obs.t)
        if not math.isfinite(t):
            raise ValueError(f"Observation.t must be finite, got {t}")
        dt = None
        if self._last_t is not None and not t > self._last_t:
            raise ValueError(f"Observation.t must increase: {t} after {self._last_t}")
        if self._prev_t is not None:
            dt = t - self._prev_t
        touch = obs.touch
        if self._n_sensors is None:
            self._n_sensors = touch.size
            self._pair_m = np.full((2, touch.size), np.nan)
            self._pair_t = np.full((2, touch.size), np.nan)
        elif touch.size != self._n_sensors:
            raise ValueError(f"number of sensors changed from {self._n_sensors} to {touch.size}")

        touch_known = math.isfinite(touch.sum())
        touched = touch == 1.0  # Observation keeps 0, 1 and NaN (anything else is unknown)
        any_touch = bool(touched.any())
        gamma = (1.0 if any_touch else 0.0) if touch_known else math.nan
        used = touched if cfg.gating else np.ones(touch.size, dtype=bool)
        any_used = any_touch if cfg.gating else touch.size > 0

        dist_m = hand_sensor_distances_m(np.array((obs.hand_left, obs.hand_right)), obs.sensor_positions)
        if any_used:
            near = dist_m[:, used] if cfg.gating else dist_m
            d_m = float(near.min())
            left_on, right_on = hand_gaze_gates(near)
        else:
            d_m, left_on, right_on = math.inf, False, False
        # before any state changes: a frame refused here leaves the extractor as it was
        angles = self._gaze_angles(obs, left_on, right_on)
        d_dot_mps = self._pair_speed(dist_m, used, d_m, t) if any_used else 0.0
        seen = np.isfinite(dist_m)
        self._pair_m[seen], self._pair_t[seen] = dist_m[seen], t
        self._remember(self._dist_history, t, dist_m)

        if any(a != a for a in angles):  # NaN anywhere: Python's min() would hide it
            alpha_rad = math.nan
        else:
            alpha_rad = min(angles, default=math.inf)
        if not touch_known and cfg.gating:  # which sensors gate d' and the hand angles is unknown
            d_m = alpha_rad = d_dot_mps = math.nan

        d = _unit(d_m / s.d_max_m)
        alpha = _unit(alpha_rad / s.alpha_max_rad)
        d_dot = _unit(d_dot_mps / s.d_dot_max_mps)
        reference = self._alpha_reference(t)
        if reference is None:
            alpha_dot = 0.0
        else:
            t_ref, alpha_ref = reference
            alpha_dot = _unit(abs(alpha - alpha_ref) * s.alpha_max_rad / ((t - t_ref) * s.alpha_dot_max_radps))

        full = None
        if cfg.compute_full:
            full = self._full_vector(touched, touch_known, used, dist_m, np.array(angles), dt)
        if math.isfinite(d) and math.isfinite(alpha):
            self._prev_t, self._prev_alpha = t, alpha
            self._remember(self._alpha_history, t, alpha)
            if full is not None:
                self._prev_d_full, self._prev_alpha_full = self._d_full, self._alpha_full
        self._last_t = t
        return FrameFeatures(t, np.array((gamma, d, d_dot, alpha, alpha_dot)), d_m, alpha_rad, full, d_dot_mps)

    def _remember(self, history: deque, t: float, value) -> None:
        """Keep the last frames for the speeds: at least ``_HISTORY_FRAMES``, and as many more as
        the baseline needs (a count alone spans less than 0.2 s above 80 Hz, and the speeds fell
        back to one frame's difference: the scale fitted by ``baseline_references`` no longer fit)."""
        history.append((t, value))
        reach = t - self.config.speed_baseline_s + _SPEED_EPS_S
        while len(history) > _HISTORY_FRAMES and history[1][0] <= reach:
            history.popleft()  # a newer frame is a baseline back already

    def _pair_speed(self, dist_m: np.ndarray, used: np.ndarray, d_m: float, t: float) -> float:
        """|rate of change| (m/s) of the distance of the (hand, sensor) pair that gives d' now,
        against that pair when last measured (NaN when d' is not known, 0 when never measured)."""
        if not math.isfinite(d_m):
            return math.nan
        candidates = np.where(used[None, :], dist_m, np.inf)
        hand, sensor = np.unravel_index(int(np.argmin(candidates)), candidates.shape)
        before, t_before = self._pair_m[hand, sensor], self._pair_t[hand, sensor]  # the last measured
        for t_old, dist_old in reversed(self._dist_history):  # ... or one a baseline back
            if t_old <= t - self.config.speed_baseline_s + _SPEED_EPS_S and math.isfinite(dist_old[hand, sensor]):
                before, t_before = dist_old[hand, sensor], t_old
                break
        if not math.isfinite(before):
            return 0.0
        return abs(d_m - float(before)) / (t - float(t_before))

    def _alpha_reference(self, t: float) -> tuple[float, float] | None:
        """(t, alpha') of the frame the gaze speed is taken against; None before any."""
        if self._prev_t is None:
            return None
        for t_old, alpha_old in reversed(self._alpha_history):
            if t_old <= t - self.config.speed_baseline_s + _SPEED_EPS_S:
                return t_old, alpha_old
        return self._prev_t, self._prev_alpha

    def _gaze_angles(self, obs: Observation, left_on: bool, right_on: bool) -> list[float]:
        """alpha_i (rad) per POI; inf for a hand POI that eq. (3) gates off."""
        hx, hy = obs.head_px.tolist()
        gx, gy = obs.gaze_px.tolist()
        ux, uy = gx - hx, gy - hy
        angles = []
        for i, name in enumerate(self.config.poi_names):
            if (i == self._left_poi and not left_on) or (i == self._right_poi and not right_on):
                angles.append(math.inf)
                continue
            try:
                px, py = obs.poi_px[name].tolist()
            except KeyError:
                raise ValueError(
                    f"observation at t={obs.t} has no point of interest {name!r} "
                    f"(it has {sorted(obs.poi_px)}); set FeatureConfig.poi_names to match"
                ) from None
            angles.append(angle_between_2d(ux, uy, px - hx, py - hy))
        return angles

    def _full_vector(self, touched, touch_known, used, dist_m, angles, dt) -> np.ndarray:
        s = self.scaling
        gamma_vec = touched.astype(float) if touch_known else np.full(touched.size, np.nan)
        d_full = gated_distances(dist_m, used, s.d_max_m)
        if not touch_known and self.config.gating:
            d_full[:] = np.nan
        alpha_full = scale_to_unit(angles, s.alpha_max_rad)
        if dt is None:
            d_dot_full = np.zeros_like(d_full)
            alpha_dot_full = np.zeros_like(alpha_full)
        else:
            d_dot_full = backward_speed(d_full, self._prev_d_full, dt, s.d_max_m, s.d_dot_max_mps)
            alpha_dot_full = backward_speed(alpha_full, self._prev_alpha_full, dt, s.alpha_max_rad,
                                            s.alpha_dot_max_radps)
        self._d_full, self._alpha_full = d_full, alpha_full  # kept by update() if the frame is valid
        return np.concatenate((gamma_vec, d_full.ravel(), d_dot_full.ravel(), alpha_full, alpha_dot_full))
