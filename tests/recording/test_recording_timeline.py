"""The timeline plot (paper's Fig. 7b) from synthetic frames."""
import math

import imageio.v2 as imageio
import numpy as np
import pytest
from matplotlib.patches import Polygon, Rectangle

from demo.recording.records import FrameRecord
from demo.recording.timeline import PANELS, build_timeline_figure, fault_intervals, plot_timeline, true_intervals

EVENTS = {"A": 0.0, "B": 1.0, "C": 2.0, "D": 5.0, "E": 7.0}


def frames(safety="on", with_full=True, n=40, dt=0.25):
    records = []
    for k in range(n):
        t = k * dt
        truth = 1.0 <= t < 5.0 or t >= 7.0
        records.append(FrameRecord(
            t=t, gamma=float(t >= 1.0), d=0.2 if t >= 1.0 else 1.0, d_dot=0.0, alpha=0.1 if truth else 0.9,
            alpha_dot=0.0, raw=int(truth), smoothed=float(truth), intentional=truth,
            raw_full=float(truth) if with_full else math.nan, intentional_full=truth if with_full else None,
            valid=k != 3, ground_truth=truth, stiffness="compliant" if truth else "stiff", safety=safety,
            ee_x_m=0.8 + 0.01 * t, ee_y_m=-0.3, ee_z_m=1.0, ee_speed_mps=0.01, force_n=5.0 * (not truth), event="",
        ))
    return records


def test_true_intervals_merge_runs_and_extend_the_last_frame():
    records = frames(n=4, dt=0.25)  # t = 0, .25, .5, .75: all false
    assert true_intervals(records) == []
    truth = [True, True, False, True]
    records = [FrameRecord(**{**r.__dict__, "ground_truth": g}) for r, g in zip(records, truth)]
    assert true_intervals(records) == [(0.0, 0.5), (0.75, 1.0)]


def test_two_case_figure_has_one_column_per_case_with_events_and_shading():
    fig = build_timeline_figure(frames("on"), frames("off"), EVENTS, "distracted guidance")
    axes = fig.axes
    assert len(axes) == 2 * len(PANELS)
    features_ax = axes[0]
    event_lines = [ln for ln in features_ax.get_lines() if ln.get_linestyle() == "--"]
    assert sorted(ln.get_xdata()[0] for ln in event_lines) == sorted(EVENTS.values())
    assert sorted(a.get_text() for a in features_ax.texts) == sorted(EVENTS)
    shaded = [p for p in features_ax.patches if isinstance(p, (Polygon, Rectangle))]
    assert len(shaded) == len(true_intervals(frames())) == 2
    titles = [ax.get_title() for ax in axes if ax.get_title()]
    assert titles == ["Case 1: safety stop on", "Case 2: safety stop off"]


def test_missing_full_classifier_is_said_on_the_plot():
    fig = build_timeline_figure(frames(with_full=False), None, EVENTS, "t")
    assert len(fig.axes) == len(PANELS)
    full_ax = fig.axes[PANELS.index("full")]
    assert any("not recorded" in text.get_text() for text in full_ax.texts)


def test_plot_timeline_writes_a_png_of_the_figure_size(tmp_path):
    path = plot_timeline(frames("on"), frames("off"), EVENTS, tmp_path / "plots" / "timeline.png", "x", dpi=50)
    image = imageio.imread(path)
    assert image.shape[:2] == (11 * 50, 13 * 50)
    assert np.std(image[..., :3]) > 10  # something was drawn
    with pytest.raises(ValueError, match="no frame records"):
        plot_timeline([], None, EVENTS, tmp_path / "empty.png", "x")


def test_a_lone_case_is_titled_by_its_own_safety_setting():
    """`phri-demo run --safety off` alone: the one column is Case 2's, and says so."""
    lone = build_timeline_figure(frames("off"), None, EVENTS, "body collision")
    assert lone.axes[0].get_title() == "Case 2: safety stop off"
    pair = build_timeline_figure(frames("on"), frames("off"), EVENTS, "body collision")
    assert [pair.axes[i].get_title() for i in (0, 1)] == ["Case 1: safety stop on", "Case 2: safety stop off"]


def test_sensor_faults_are_hatched_and_named_in_every_panel():
    spec = "camera_freeze@2-4"
    records = [FrameRecord(**{**r.__dict__, "fault": spec if 2.0 <= r.t < 4.0 else ""}) for r in frames()]
    assert fault_intervals(records) == [(2.0, 4.0, spec)]
    assert fault_intervals(frames()) == []
    fig = build_timeline_figure(records, records, EVENTS, "faulty")
    for ax in fig.axes:
        hatched = [q for q in ax.patches if q.get_hatch() == "//"]
        assert len(hatched) == 1 and hatched[0].get_x() == pytest.approx(2.0)  # the band, from 2 s
    assert [a.get_text() for a in fig.axes[0].texts].count(spec) == 1
    assert "sensor fault acting" in [t.get_text() for t in fig.legends[0].get_texts()]
    plain = build_timeline_figure(frames(), None, EVENTS, "plain")
    assert not any(q.get_hatch() for ax in plain.axes for q in ax.patches)


def test_a_title_or_mark_with_dollar_signs_is_drawn_as_written(tmp_path):
    # matplotlib read "$\alpha_$" as mathtext and raised after the whole case had been simulated
    path = plot_timeline(frames("on"), None, {"$x_": 1.0}, tmp_path / "t.png", r"gaze $\alpha_$ test", dpi=40)
    assert imageio.imread(path).size > 0
