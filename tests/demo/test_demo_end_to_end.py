"""The whole chain on the paper's demonstrations: cell, avatar, perception, pipeline, controller.

These run the real scenarios (no video, to stay quick) with the robot's default model, and check
the paper's narrative: Case 2 drives the tool into the workpiece, Case 1 stiffens within a
second of the distraction and gives control back within a second of attention returning; a body
bump is never intentional and moves the stiff arm little. One short compare run checks the
files a user gets.
"""
from __future__ import annotations

import json

import imageio.v3 as iio
import pytest

from demo import cli
from demo.runs.cases import CaseJob, run_one_case
from demo.safety import CASES, Case
from demo.recording.records import read_frames_csv


@pytest.fixture(scope="module")
def guidance_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("guidance")
    summaries = {case.file_stem: run_one_case(CaseJob("distracted_guidance", case, out, video=False))[2]
                 for case in CASES}
    return out, summaries


@pytest.fixture(scope="module")
def guidance(guidance_dir):
    return guidance_dir[1]


def test_case2_hits_the_workpiece_and_case1_does_not(guidance):
    assert guidance["case2"]["tool_workpiece_contact"] is True
    assert guidance["case2"]["first_contact_s"] > guidance["case2"]["distraction_onset_s"]
    assert guidance["case1"]["tool_workpiece_contact"] is False
    assert guidance["case1"]["first_contact_s"] is None


def test_case1_stiffens_and_regains_within_a_second(guidance):
    case1 = guidance["case1"]
    assert case1["stiff_after_s"] is not None and case1["stiff_after_s"] <= 1.0
    assert case1["regain_after_s"] is not None and case1["regain_after_s"] <= 1.0
    # the arm held: far less tool travel while distracted than without the safety stop
    assert case1["ee_travel_during_distraction_m"] < 0.5 * guidance["case2"]["ee_travel_during_distraction_m"]


def test_smoothing_hides_the_gaze_switches(guidance):
    assert guidance["case1"]["raw_flips_hidden"] >= 1


def test_the_method_beats_a_touch_only_rule_on_the_same_frames(guidance_dir):
    """A touch-only rule (intentional whenever a pad reads a touch) scores 0.786 here, the
    method 0.831 (the smoothing's delays at grasp, look-away, look-back and release cost it the
    rest)."""
    out, summaries = guidance_dir
    records = read_frames_csv(out / "distracted_guidance" / "case1_frames.csv")
    touch_only = sum((r.gamma == 1.0) == r.ground_truth for r in records) / len(records)
    assert summaries["case1"]["frame_accuracy"] > touch_only + 0.03


def test_body_collision_is_never_intentional_and_the_stiff_arm_holds(tmp_path):
    _, case, summary, _ = run_one_case(CaseJob("body_collision", Case.SAFETY_ON, tmp_path, video=False))
    assert case == "case1"
    assert summary["intentional_frames_smoothed"] == 0
    assert summary["ee_deviation_m"] <= 0.03
    records = read_frames_csv(tmp_path / "body_collision" / "case1_frames.csv")
    assert len(records) == summary["n_frames"] > 50
    assert max(r.force_n for r in records) > 20.0  # the body really pushed on the arm


def test_compare_writes_videos_plots_frames_and_summary(body_collision_compared):
    tmp_path, summary = body_collision_compared
    folder = tmp_path / "body_collision"
    for name in ("case1.mp4", "case2.mp4", "side_by_side.mp4", "side_by_side.gif", "timeline.png",
                 "frames.csv", "summary.json"):
        assert (folder / name).is_file() and (folder / name).stat().st_size > 0, name
    on_disk = json.loads((tmp_path / "summary.json").read_text())
    assert set(on_disk["body_collision"]) == {"case1", "case2"}
    assert on_disk["body_collision"]["case1"]["intentional_frames_smoothed"] == 0
    assert summary["body_collision"]["case2"]["ee_deviation_m"] > summary["body_collision"]["case1"]["ee_deviation_m"]
    frame = iio.imread(folder / "case1.mp4", index=0)
    assert frame.shape == (480, 640, 3)
    records = read_frames_csv(folder / "frames.csv")
    assert {r.safety for r in records} == {"on", "off"}


def test_no_arguments_means_compare_into_recordings(monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)  # it writes run.json into ./recordings before compare
    calls = []
    monkeypatch.setattr("demo.runs.comparison.compare", lambda *a, **k: calls.append((a, k)) or {})
    assert cli.main([]) == 0
    (args, kwargs), = calls
    assert str(args[0]).rstrip("/") == "recordings" and args[1] == ("distracted_guidance", "body_collision")
    assert (tmp_path / "recordings" / "run.json").is_file()
    assert cli.main([]) == 0  # again: the default run overwrites its own outputs


def test_unknown_scenario_is_a_clear_error(capsys, tmp_path):
    assert cli.main(["run", "no_such_scenario", "--safety", "on", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "unknown scenario 'no_such_scenario'" in err and "distracted_guidance" in err
