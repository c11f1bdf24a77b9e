"""CaseRecorder and the scenario's comparison outputs, on synthetic frames and tiny videos."""
import math

import numpy as np
import pytest
from PIL import Image

from demo.recording.case_video import VideoConfig
from demo.recording.records import FrameRecord, read_frames_csv, record_to_row
from demo.recording.recorder import CaseRecorder, case_paths, merge_frames_csv, write_scenario_outputs
from demo.recording.video import read_video


def frame(t, safety):
    return FrameRecord(
        t=t, gamma=1.0, d=0.2, d_dot=0.0, alpha=0.1, alpha_dot=0.0, raw=1, smoothed=1.0, intentional=True,
        raw_full=math.nan, intentional_full=None, valid=True, ground_truth=True, stiffness="compliant",
        safety=safety, ee_x_m=0.8, ee_y_m=-0.3, ee_z_m=1.0 + 0.01 * t, ee_speed_mps=0.01, force_n=3.0, event="C",
    )


def record_case(scenario_dir, case, safety, n_frames=6, n_video=9):
    with CaseRecorder.for_case(scenario_dir, case, video=VideoConfig(fps=15)) as recorder:
        for k in range(n_frames):
            recorder.record_frame(frame(0.25 * k, safety))
            # the CSV is complete up to the last recorded frame while the run goes on
            assert len(read_frames_csv(case_paths(scenario_dir, case).frames_csv)) == k + 1
        for k in range(n_video):
            image = np.full((48, 64, 3), 20 * k, dtype=np.uint8)
            recorder.record_video_frame(image)
        assert recorder.video_frames == n_video
        return recorder.records


def test_case_recorder_writes_frames_and_video(tmp_path):
    records = record_case(tmp_path, "case1", "on")
    paths = case_paths(tmp_path, "case1")
    # compared as CSV text: NaN fields never compare equal as floats
    assert [record_to_row(r) for r in read_frames_csv(paths.frames_csv)] == [record_to_row(r) for r in records]
    frames, fps = read_video(paths.video)
    assert len(list(frames)) == 9 and fps == pytest.approx(15.0)


def test_recorder_rejects_time_going_back_and_video_without_path(tmp_path):
    with CaseRecorder(tmp_path / "f.csv") as recorder:
        recorder.record_frame(frame(1.0, "on"))
        with pytest.raises(ValueError, match="comes after"):
            recorder.record_frame(frame(0.5, "on"))
        with pytest.raises(ValueError, match="without a video"):
            recorder.record_video_frame(np.zeros((4, 4, 3), np.uint8))
    with pytest.raises(ValueError, match="case must be one of"):
        case_paths(tmp_path, "case3")


def test_merge_keeps_both_cases_apart_by_safety(tmp_path):
    record_case(tmp_path, "case1", "on", n_video=0)
    record_case(tmp_path, "case2", "off", n_frames=4, n_video=0)
    merged = read_frames_csv(merge_frames_csv(
        [case_paths(tmp_path, c).frames_csv for c in ("case1", "case2")], tmp_path / "frames.csv"))
    assert [r.safety for r in merged] == ["on"] * 6 + ["off"] * 4


def test_scenario_outputs(tmp_path):
    case1 = record_case(tmp_path, "case1", "on")
    case2 = record_case(tmp_path, "case2", "off", n_video=5)
    written = write_scenario_outputs(tmp_path, "demo", case1, case2, {"A": 0.0, "C": 0.5})
    assert set(written) == {"frames_csv", "timeline_png", "side_by_side_mp4", "side_by_side_gif"}
    assert len(read_frames_csv(written["frames_csv"])) == 12
    frames, _ = read_video(written["side_by_side_mp4"])
    assert len(list(frames)) == 9
    with Image.open(written["side_by_side_gif"]) as gif:
        assert gif.n_frames == 5  # 9 frames at 15 fps -> every ~2nd at 8 fps
    # one case only: no comparison video
    only = write_scenario_outputs(tmp_path / "single", "demo", case1, None, {})
    assert set(only) == {"frames_csv", "timeline_png"}
