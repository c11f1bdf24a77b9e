"""The numbers in `summary.json`: what a run of a demonstration scenario showed.

Every metric is a small function of the recorded frames (`FrameRecord`, one per pipeline frame)
and of the scenario's own timeline, so the same code scores a simulated run or a real robot's
recording. Times are in s, lengths in m. "Intentional" always means the smoothed decision
(`FrameRecord.intentional`) unless a name says raw.
"""
from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from demo.recording.records import FrameRecord


def _times(records: Sequence[FrameRecord]) -> np.ndarray:
    times = np.array([r.t for r in records], dtype=float)
    if np.any(np.diff(times) < 0):
        raise ValueError("frame records must be in time order")
    return times


def _positions(records: Sequence[FrameRecord]) -> np.ndarray:
    return np.array([[r.ee_x_m, r.ee_y_m, r.ee_z_m] for r in records], dtype=float).reshape(-1, 3)


def _first_time_after(records: Sequence[FrameRecord], start_s: float, end_s: float, want_intentional: bool) -> float | None:
    """Delay from ``start_s`` to the first frame in [start_s, end_s) whose decision is ``want_intentional``."""
    for r in records:
        if start_s <= r.t < end_s and r.intentional == want_intentional:
            return r.t - start_s
    return None


def stiff_after_s(records: Sequence[FrameRecord], distraction_onset_s: float, attention_return_s: float) -> float | None:
    """Time from the onset of distraction to the first unintentional smoothed decision.

    Only frames before attention returns count: a decision that comes after the user looks
    back did not catch the distraction (None).
    """
    return _first_time_after(records, distraction_onset_s, attention_return_s, want_intentional=False)


def regain_after_s(records: Sequence[FrameRecord], attention_return_s: float) -> float | None:
    """Time from the return of attention to the first intentional smoothed decision (None if never)."""
    return _first_time_after(records, attention_return_s, math.inf, want_intentional=True)


def _interpolated_position(times: np.ndarray, positions: np.ndarray, t: float) -> np.ndarray:
    return np.array([np.interp(t, times, positions[:, k]) for k in range(3)])


def ee_path_length_m(records: Sequence[FrameRecord], start_s: float, end_s: float) -> float:
    """Length of the end-effector path between two times, through the recorded frames.

    The positions at ``start_s`` and ``end_s`` are interpolated linearly between frames, so the
    result does not depend on where the frames fall. Sampled at the pipeline's rate, it is a
    lower bound of the true path length.
    """
    if end_s < start_s:
        raise ValueError(f"path length needs start_s <= end_s, got {start_s} > {end_s}")
    times = _times(records)
    if times.size == 0:
        return 0.0
    positions = _positions(records)
    inside = (times > start_s) & (times < end_s)
    path = np.vstack([
        _interpolated_position(times, positions, start_s),
        positions[inside],
        _interpolated_position(times, positions, end_s),
    ])
    return float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1)))


def raw_flips_hidden(records: Iterable[FrameRecord]) -> int:
    """Frames the smoothing saved: raw output unintentional, smoothed intentional, truth intentional."""
    return sum(1 for r in records if r.raw == 0 and r.intentional and r.ground_truth)


def frame_accuracy(records: Sequence[FrameRecord]) -> float | None:
    """Share of frames whose smoothed decision matches the ground truth (None without frames)."""
    if not records:
        return None
    return sum(1 for r in records if r.intentional == r.ground_truth) / len(records)


def intentional_frames_smoothed(records: Iterable[FrameRecord]) -> int:
    return sum(1 for r in records if r.intentional)


def ee_deviation_m(records: Sequence[FrameRecord], reference_t_s: float | None = None) -> float:
    """Largest distance of the end effector from where it was at ``reference_t_s``.

    The default reference is the first frame: the arm at rest before the bump. That also counts
    any motion in the up to 0.4 s before the touch pads report the contact.
    """
    if not records:
        return 0.0
    times, positions = _times(records), _positions(records)
    t_ref = times[0] if reference_t_s is None else reference_t_s
    reference = _interpolated_position(times, positions, t_ref)
    after = times >= t_ref
    if not np.any(after):
        return 0.0
    return float(np.max(np.linalg.norm(positions[after] - reference, axis=1)))


def _contact_time(contact) -> float:
    """Time of a tool contact given as an object with ``.t`` or a ``(t, depth)`` pair."""
    return float(contact.t if hasattr(contact, "t") else contact[0])


def distracted_guidance_summary(
    records: Sequence[FrameRecord],
    *,
    distraction_onset_s: float,
    attention_return_s: float,
    tool_contacts: Sequence,
    wall_s: float,
    sim_s: float,
) -> dict[str, Any]:
    """Summary of one case of the distracted-guidance scenario (Fig. 7 of the paper).

    ``tool_contacts``: the tool-workpiece contacts of the run, each with a time (``.t`` or
    ``(t, depth)``); any contact counts as a hit.
    """
    if attention_return_s < distraction_onset_s:
        raise ValueError(
            f"attention_return_s ({attention_return_s}) must not be before distraction_onset_s ({distraction_onset_s})"
        )
    contact_times = [_contact_time(c) for c in tool_contacts]
    return {
        "tool_workpiece_contact": bool(contact_times),
        "first_contact_s": min(contact_times) if contact_times else None,
        "distraction_onset_s": distraction_onset_s,
        "attention_return_s": attention_return_s,
        "stiff_after_s": stiff_after_s(records, distraction_onset_s, attention_return_s),
        "regain_after_s": regain_after_s(records, attention_return_s),
        "ee_travel_during_distraction_m": ee_path_length_m(records, distraction_onset_s, attention_return_s),
        "raw_flips_hidden": raw_flips_hidden(records),
        "frame_accuracy": frame_accuracy(records),
        "n_frames": len(records),
        "wall_s": wall_s,
        "sim_s": sim_s,
    }


def body_collision_summary(
    records: Sequence[FrameRecord],
    *,
    wall_s: float,
    sim_s: float,
    reference_t_s: float | None = None,
) -> dict[str, Any]:
    """Summary of one case of the body-collision scenario (Fig. 8 of the paper)."""
    return {
        "intentional_frames_smoothed": intentional_frames_smoothed(records),
        "ee_deviation_m": ee_deviation_m(records, reference_t_s),
        "frame_accuracy": frame_accuracy(records),
        "n_frames": len(records),
        "wall_s": wall_s,
        "sim_s": sim_s,
    }


def to_json_safe(value: Any, where: str = "summary") -> Any:
    """Plain JSON types: numpy scalars and arrays to Python, NaN/inf to None, paths to str."""
    if isinstance(value, Mapping):
        out = {}
        for key, item in value.items():
            if not isinstance(key, str):
                raise ValueError(f"{where}: keys must be strings, got {key!r}")
            out[key] = to_json_safe(item, f"{where}.{key}")
        return out
    if isinstance(value, np.ndarray):
        return to_json_safe(value.tolist(), where)
    if isinstance(value, (list, tuple)):
        return [to_json_safe(v, f"{where}[{i}]") for i, v in enumerate(value)]
    if isinstance(value, np.generic):
        value = value.item()
    if value is None or isinstance(value, (bool, int, str)):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    raise ValueError(f"{where}: cannot write {type(value).__name__} value {value!r} to JSON")


def write_summary(path: str | Path, summary: Mapping[str, Any]) -> Path:
    """Write ``{"scenario": {"case1": {...}, "case2": {...}}, ...}`` as JSON.

    Written to a temporary file and renamed, so a reader never sees half a file.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    text = json.dumps(to_json_safe(summary), indent=2, allow_nan=False)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text + "\n", encoding="utf-8")
    tmp.replace(path)
    return path
