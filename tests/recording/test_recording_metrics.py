"""summary.json metrics on hand-made frame sequences (answers worked out by hand in comments)."""
import json
import math

import numpy as np
import pytest

from demo.recording.metrics import (
    body_collision_summary, distracted_guidance_summary, ee_deviation_m, ee_path_length_m,
    frame_accuracy, raw_flips_hidden, regain_after_s, stiff_after_s, write_summary,
)
from demo.recording.records import FrameRecord


def frame(t, truth, raw, intentional, xyz=(0.0, 0.0, 1.0)):
    return FrameRecord(
        t=t, gamma=1.0, d=0.1, d_dot=0.0, alpha=0.1, alpha_dot=0.0, raw=raw, smoothed=0.75 if intentional else 0.25,
        intentional=intentional, raw_full=math.nan, intentional_full=None, valid=True, ground_truth=truth,
        stiffness="compliant" if intentional else "stiff", safety="on",
        ee_x_m=xyz[0], ee_y_m=xyz[1], ee_z_m=xyz[2], ee_speed_mps=0.0, force_n=0.0, event="",
    )


# 4 Hz, distraction from t = 1.0 s to attention's return at t = 2.0 s.
#   t      0    .25  .5   .75  1.0  1.25 1.5  1.75 2.0  2.25 2.5
#   truth  T    T    T    T    F    F    F    F    T    T    T
#   raw    1    0    1    1    0    0    0    0    1    1    1
#   smooth T    T    T    T    T    T    F    F    F    T    T
# The ee moves +x at 0.4 m/s until t = 1.5 s, then +y at 0.2 m/s until 2.0 s, then rests.
TRUTH = [1, 1, 1, 1, 0, 0, 0, 0, 1, 1, 1]
RAW = [1, 0, 1, 1, 0, 0, 0, 0, 1, 1, 1]
SMOOTH = [1, 1, 1, 1, 1, 1, 0, 0, 0, 1, 1]


def ee_at(t):
    x = 0.4 * min(t, 1.5)
    y = 0.2 * min(max(t - 1.5, 0.0), 0.5)
    return (x, y, 1.0)


def guidance_frames():
    times = [0.25 * k for k in range(11)]
    return [frame(t, bool(g), r, bool(s), ee_at(t)) for t, g, r, s in zip(times, TRUTH, RAW, SMOOTH)]


def test_stiff_and_regain_delays():
    records = guidance_frames()
    assert stiff_after_s(records, 1.0, 2.0) == pytest.approx(0.5)  # first unintentional at 1.5
    assert regain_after_s(records, 2.0) == pytest.approx(0.25)  # first intentional at 2.25
    # a decision only after attention is back did not catch the distraction
    assert stiff_after_s(records, 1.0, 1.5) is None
    assert regain_after_s(records[:9], 2.0) is None


def test_hidden_flips_and_accuracy():
    records = guidance_frames()
    assert raw_flips_hidden(records) == 1  # t = 0.25 only; t = 1.0, 1.25 are truly unintentional
    assert frame_accuracy(records) == pytest.approx(8 / 11)  # wrong at 1.0, 1.25 and 2.0
    assert frame_accuracy([]) is None


def test_path_length_follows_the_corner_and_interpolates_the_ends():
    records = guidance_frames()
    assert ee_path_length_m(records, 1.0, 2.0) == pytest.approx(0.2 + 0.1)  # not the 0.224 straight line
    assert ee_path_length_m(records, 1.1, 1.4) == pytest.approx(0.4 * 0.3)  # between frames
    assert ee_path_length_m(records, 2.0, 2.5) == pytest.approx(0.0)
    with pytest.raises(ValueError, match="start_s <= end_s"):
        ee_path_length_m(records, 2.0, 1.0)


def test_distracted_guidance_summary_collects_the_keys():
    summary = distracted_guidance_summary(
        guidance_frames(), distraction_onset_s=1.0, attention_return_s=2.0,
        tool_contacts=[(5.0, 0.01), (3.2, 0.002)], wall_s=4.0, sim_s=2.5,
    )
    assert summary["tool_workpiece_contact"] is True
    assert summary["first_contact_s"] == 3.2
    assert summary["stiff_after_s"] == pytest.approx(0.5)
    assert summary["regain_after_s"] == pytest.approx(0.25)
    assert summary["ee_travel_during_distraction_m"] == pytest.approx(0.3)
    assert summary["raw_flips_hidden"] == 1
    assert (summary["wall_s"], summary["sim_s"], summary["n_frames"]) == (4.0, 2.5, 11)
    no_contact = distracted_guidance_summary(
        guidance_frames(), distraction_onset_s=1.0, attention_return_s=2.0, tool_contacts=[], wall_s=1.0, sim_s=1.0,
    )
    assert no_contact["tool_workpiece_contact"] is False and no_contact["first_contact_s"] is None
    with pytest.raises(ValueError, match="attention_return_s"):
        distracted_guidance_summary(guidance_frames(), distraction_onset_s=2.0, attention_return_s=1.0,
                                    tool_contacts=[], wall_s=1.0, sim_s=1.0)


def test_body_collision_deviation_and_intentional_count():
    # at rest at (1, 0, 1), pushed 2 cm along y, settles back to 5 mm
    ys = [0.0, 0.01, 0.02, 0.005]
    intentional = [False, False, True, False]
    records = [frame(0.5 * k, False, 0, s, (1.0, y, 1.0)) for k, (y, s) in enumerate(zip(ys, intentional))]
    assert ee_deviation_m(records) == pytest.approx(0.02)
    assert ee_deviation_m(records, reference_t_s=0.5) == pytest.approx(0.01)  # from y = 0.01
    assert ee_deviation_m(records, reference_t_s=0.25) == pytest.approx(0.015)  # reference y = 0.005
    summary = body_collision_summary(records, wall_s=2.0, sim_s=1.5)
    assert summary["intentional_frames_smoothed"] == 1
    assert summary["ee_deviation_m"] == pytest.approx(0.02)
    assert summary["frame_accuracy"] == pytest.approx(3 / 4)


def test_write_summary_makes_plain_json(tmp_path):
    summary = {
        "distracted_guidance": {
            "case1": {"stiff_after_s": np.float64(0.5), "first_contact_s": None, "tool_workpiece_contact": np.bool_(False),
                      "raw_flips_hidden": np.int64(2), "frame_accuracy": math.nan},
            "case2": {"ee": np.array([0.1, 0.2])},
        },
        "body_collision": {"case1": {"ee_deviation_m": 0.02}},
    }
    path = write_summary(tmp_path / "out" / "summary.json", summary)
    back = json.loads(path.read_text())
    assert back["distracted_guidance"]["case1"] == {
        "stiff_after_s": 0.5, "first_contact_s": None, "tool_workpiece_contact": False,
        "raw_flips_hidden": 2, "frame_accuracy": None,
    }
    assert back["distracted_guidance"]["case2"]["ee"] == [0.1, 0.2]
    assert type(back["distracted_guidance"]["case1"]["raw_flips_hidden"]) is int
    with pytest.raises(ValueError, match=r"summary\.body_collision\.case1\.bad"):
        write_summary(tmp_path / "bad.json", {"body_collision": {"case1": {"bad": object()}}})
