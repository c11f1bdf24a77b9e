"""Recording a demonstration: what one case writes while it runs, and the scenario's outputs after.

During a case, `CaseRecorder` appends every pipeline frame to its CSV (flushed, so a crash keeps
what was written) and every video frame to its MP4. After both cases of a scenario,
`write_scenario_outputs` makes the files that compare them: the merged `frames.csv`,
`timeline.png`, `side_by_side.mp4` and the README GIF. The layout of a scenario folder:

    <scenario>/case1.mp4, case2.mp4         third-person view + pipeline camera view
    <scenario>/case1_frames.csv, case2_...  one case's frames, written as it ran
    <scenario>/frames.csv                   both cases (the `safety` column tells them apart)
    <scenario>/timeline.png                 the paper's Fig. 7b, Case 1 beside Case 2
    <scenario>/side_by_side.mp4, .gif       Case 1 beside Case 2
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from demo.recording.case_video import VideoConfig
from demo.recording.records import FrameRecord, FramesCsvWriter, read_frames_csv, write_frames_csv
from demo.recording.timeline import plot_timeline
from demo.recording.video import CASE_LABELS, VideoWriter, write_side_by_side_video
from demo.safety import CASE_STEMS, Case


@dataclass(frozen=True)
class CasePaths:
    frames_csv: Path
    video: Path


def case_paths(scenario_dir: str | Path, case: Case | str) -> CasePaths:
    stem = (case if isinstance(case, Case) else Case.from_file_stem(case)).file_stem
    scenario_dir = Path(scenario_dir)
    return CasePaths(frames_csv=scenario_dir / f"{stem}_frames.csv", video=scenario_dir / f"{stem}.mp4")


class CaseRecorder:
    """Writes one case's frames and video as the run goes; keeps the frames for the metrics.

    ``video_path=None`` records frames only (tests, batch runs without video).
    """

    def __init__(self, frames_csv_path: str | Path, video_path: str | Path | None = None, video_fps: float = 30.0) -> None:
        self._csv = FramesCsvWriter(frames_csv_path)
        self._video = VideoWriter(video_path, video_fps) if video_path is not None else None
        self._records: list[FrameRecord] = []

    @classmethod
    def for_case(cls, scenario_dir: str | Path, case: Case | str,
                 video: VideoConfig | None = VideoConfig()) -> CaseRecorder:
        """The recorder of one case in its scenario folder; ``video`` (None: frames only) sets
        the video's rate, as it sets the renderer and the camera of the case."""
        paths = case_paths(scenario_dir, case)
        return cls(paths.frames_csv, paths.video if video is not None else None,
                   video.fps if video is not None else 30.0)

    @property
    def records_video(self) -> bool:
        return self._video is not None

    def record_frame(self, record: FrameRecord) -> None:
        if self._records and record.t < self._records[-1].t:
            raise ValueError(f"frame at t = {record.t} s comes after t = {self._records[-1].t} s")
        self._csv.write(record)
        self._records.append(record)

    def record_video_frame(self, rgb: np.ndarray) -> None:
        if self._video is None:
            raise ValueError("this recorder was made without a video path")
        self._video.write(rgb)

    @property
    def records(self) -> list[FrameRecord]:
        return list(self._records)

    @property
    def video_frames(self) -> int:
        return self._video.frames_written if self._video is not None else 0

    def close(self) -> None:
        self._csv.close()
        if self._video is not None:
            self._video.close()

    def __enter__(self) -> CaseRecorder:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def merge_frames_csv(inputs: Sequence[str | Path], output: str | Path) -> Path:
    """One `frames.csv` with the rows of each input in turn."""
    records = [r for path in inputs for r in read_frames_csv(path)]
    return write_frames_csv(output, records)


def write_scenario_outputs(
    scenario_dir: str | Path,
    title: str,
    records_case1: Sequence[FrameRecord],
    records_case2: Sequence[FrameRecord] | None,
    events: Mapping[str, float],
    gif_fps: float = 8.0,
    gif_max_width: int = 640,
) -> dict[str, Path]:
    """The comparison files of a scenario whose cases have been recorded into ``scenario_dir``.

    Writes `frames.csv` and `timeline.png` always, `side_by_side.mp4` and `side_by_side.gif`
    when both case videos exist. Returns the written paths by name.
    """
    scenario_dir = Path(scenario_dir)
    records = list(records_case1) + list(records_case2 or [])
    written = {
        "frames_csv": write_frames_csv(scenario_dir / "frames.csv", records),
        "timeline_png": plot_timeline(records_case1, records_case2, events, scenario_dir / "timeline.png", title),
    }
    videos = [case_paths(scenario_dir, stem).video for stem in CASE_STEMS]
    if records_case2 is not None and all(v.is_file() for v in videos):
        gif = scenario_dir / "side_by_side.gif"
        written["side_by_side_mp4"] = write_side_by_side_video(
            videos[0], videos[1], scenario_dir / "side_by_side.mp4", CASE_LABELS,
            gif_path=gif, gif_fps=gif_fps, gif_max_width=gif_max_width)
        written["side_by_side_gif"] = gif
    return written
