"""The sweep's episodes and fault windows, each from its own seed.

Episode i of ``--seed S`` is drawn as the dataset generator draws its training episodes
(:func:`demo.dataset.planner.plan_episode`: a body build, where the person stands, a few
interactions with their timing and distraction onsets), but for half the distractions on the
tool's arm pushing the tool toward the workpiece (``TOWARD_WORKPIECE_SHARE``), from the SeedSequence
``(SWEEP_TAG, S)`` / ``(i, ...)``: ``SWEEP_TAG`` keeps these people apart from the training
episodes of the same seed (the robot's default model is trained on ``--seed 0``'s). It does not
depend on how many episodes or faults the sweep has, so a sweep can grow and keep its rows.

A fault without a fixed window gets one per episode, from the child ``(i, 2, crc32(spec))``: a
length in ``WINDOW_LENGTH_S`` centred at a random time inside one of the episode's interaction
segments (chosen at random), moved inside the episode if it would stick out. The window then
holds its centre, so it overlaps that interaction by at least half its length or the whole
interaction, whichever is shorter.
"""
from __future__ import annotations

import zlib
from dataclasses import dataclass

import numpy as np

from demo.dataset.episode_config import DistractedKind
from demo.dataset.planner import EpisodeConfig, EpisodePlan, plan_episode

SWEEP_TAG = 0x53574550  # "SWEP"
WINDOW_LENGTH_S = (1.5, 4.0)
# Half the distractions on the tool's arm push the tool toward the workpiece while the eyes
# are away: without them no random episode ever hit the workpiece, in either case, and the
# sweep could not say how often the safety stop prevents it.
TOWARD_WORKPIECE_SHARE = 0.5


def episode_config(seconds: float) -> EpisodeConfig:
    """The training episodes' draws, with pushes toward the workpiece during distractions."""
    return EpisodeConfig(duration_s=float(seconds), distracted=DistractedKind(toward_workpiece_share=TOWARD_WORKPIECE_SHARE))


@dataclass(frozen=True)
class SweepEpisode:
    index: int
    seed: int            # the cases' seed (script jitter, perception noise, fault noise)
    plan: EpisodePlan

    @property
    def kinds(self) -> tuple[str, ...]:
        return tuple(s.kind for s in self.plan.segments)


def _sequence(seed: int, *key: int) -> np.random.SeedSequence:
    return np.random.SeedSequence(entropy=[SWEEP_TAG, int(seed)], spawn_key=tuple(int(k) for k in key))


def draw_episode(seed: int, index: int, seconds: float) -> SweepEpisode:
    case_seed = int(_sequence(seed, index, 0).generate_state(1)[0])
    plan = plan_episode(np.random.default_rng(_sequence(seed, index, 1)), episode_config(seconds))
    return SweepEpisode(index, case_seed, plan)


def fault_key(spec: str) -> int:
    return zlib.crc32(spec.encode("utf-8"))


def draw_window(rng: np.random.Generator, plan: EpisodePlan,
                length_s: tuple[float, float] = WINDOW_LENGTH_S) -> tuple[float, float]:
    """(t0, t1) in s, overlapping one of the plan's interaction segments (rounded to 1 ms)."""
    duration = plan.duration_s
    length = min(float(rng.uniform(*length_s)), duration)
    segments = [s for s in plan.segments if s.end_s > s.start_s]
    if segments:
        segment = segments[int(rng.integers(len(segments)))]
        centre = float(rng.uniform(segment.start_s, segment.end_s))
    else:
        centre = float(rng.uniform(0.0, duration))
    t0 = min(max(centre - length / 2, 0.0), duration - length)
    t0 = round(t0, 3)
    t1 = round(min(t0 + length, duration), 3)
    return float(t0), float(t1)


def fault_window(seed: int, episode: SweepEpisode, spec: str) -> tuple[float, float]:
    rng = np.random.default_rng(_sequence(seed, episode.index, 2, fault_key(spec)))
    return draw_window(rng, episode.plan)
