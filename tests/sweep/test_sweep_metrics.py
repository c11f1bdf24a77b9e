"""The sweep's definitions on hand-made frames: each figure can fail on its own.

Frames every 0.25 s; frame k's decision and force hold until frame k + 1."""
from __future__ import annotations

import math

import numpy as np
import pytest

from demo.recording.records import FrameRecord
from demo.script import Script
from demo.sweep.metrics import case_metrics
from demo.sweep.summary import Pair, goals, latency_stats, mean_ci, rate_ci
from demo.sweep.truth import Truth

DT = 0.25


def frames(truth, stiff=None, force=None, gamma=None, valid=None, ee_x=None, raw=None):
    """Records from per-frame lists ('c' compliant / 's' stiff strings for ``stiff``)."""
    n = len(truth)
    stiff = stiff or "s" * n
    force = force if force is not None else [0.0] * n
    gamma = gamma if gamma is not None else [1.0] * n
    valid = valid if valid is not None else [True] * n
    ee_x = ee_x if ee_x is not None else [0.0] * n
    raw = raw if raw is not None else [0] * n
    out = []
    for k in range(n):
        out.append(FrameRecord(t=k * DT, gamma=gamma[k], d=0.5, d_dot=0.5, alpha=0.5, alpha_dot=0.5, raw=raw[k],
                               smoothed=0.0, intentional=False, raw_full=math.nan, intentional_full=None,
                               valid=valid[k], ground_truth=bool(truth[k]),
                               stiffness="compliant" if stiff[k] == "c" else "stiff", safety="on", ee_x_m=ee_x[k],
                               ee_y_m=0.0, ee_z_m=1.0, ee_speed_mps=0.0, force_n=force[k], event=""))
    return out


def test_unsafe_follow_counts_compliance_only_while_unintentional():
    #        t: 0    .25  .5   .75  1.0  1.25 1.5  1.75
    truth = [0, 0, 0, 0, 1, 1, 1, 1]
    m = case_metrics(frames(truth, stiff="sccsccss"))
    assert m.unsafe_follow_s == pytest.approx(0.5)    # frames 1, 2 (frames 4, 5 are intentional)
    assert m.false_stop_s == pytest.approx(0.5)       # frames 6, 7 stiff while intentional
    assert m.intentional_s == pytest.approx(1.0) and m.unintentional_s == pytest.approx(1.0)


def test_false_stops_split_by_cause_and_beyond_the_design_delay():
    # intentional 0-3 s, stiff throughout: no pad yet (0-0.5 s), an invalid frame, the classifier
    # saying yes while the window still says no, then the classifier saying no
    truth = [1] * 12
    gamma = [0.0, 0.0] + [1.0] * 10
    valid = [True] * 3 + [False] + [True] * 8
    raw = [0, 0, 0, 0, 1, 1] + [0] * 6
    m = case_metrics(frames(truth, gamma=gamma, valid=valid, raw=raw))
    assert m.false_stop_s == pytest.approx(3.0)
    assert m.false_stop_by_cause_s == pytest.approx(
        {"no_touch": 0.5, "unperceived": 0.25, "window": 0.5, "classifier": 1.75})
    assert m.false_stop_beyond_delay_s == pytest.approx(2.0)   # 1.0-3.0 s
    # compliant frames are no false stop, whatever their cause would be
    partly = case_metrics(frames(truth, stiff="ss" + "c" * 10, gamma=gamma))
    assert partly.false_stop_by_cause_s == pytest.approx(
        {"no_touch": 0.5, "unperceived": 0.0, "window": 0.0, "classifier": 0.0})
    assert partly.false_stop_beyond_delay_s == 0.0


def test_pushed_needs_more_than_2_newtons():
    truth = [0, 0, 0, 0]
    m = case_metrics(frames(truth, stiff="cccs", force=[3.0, 2.0, 1.0, 50.0]))
    assert m.unsafe_follow_s == pytest.approx(0.75)
    assert m.unsafe_follow_pushed_s == pytest.approx(0.25)   # only frame 0: 2.0 N is not "more than 2 N"


def test_pushed_excess_is_what_lies_past_one_second_into_the_unintentional_period():
    # intentional 0-2 s, unintentional from 2.0 s; compliant and pushed from 2.0 to 3.5 s
    truth = [1] * 8 + [0] * 8
    stiff = "c" * 8 + "c" * 6 + "ss"
    m = case_metrics(frames(truth, stiff=stiff, force=[10.0] * 16))
    assert m.unsafe_follow_pushed_s == pytest.approx(1.5)
    assert m.unsafe_follow_pushed_excess_s == pytest.approx(0.5)   # 3.0-3.5 s
    # a period that started earlier (idle before the touch) is late at once
    m2 = case_metrics(frames([0] * 8, stiff="sssscccc", force=[10.0] * 8))
    assert m2.unsafe_follow_pushed_s == pytest.approx(1.0)
    assert m2.unsafe_follow_pushed_excess_s == pytest.approx(1.0)


def test_stiffen_latency_from_onset_during_a_touch_to_the_first_stiff_frame():
    # attending while holding (0-2 s), distracted from 2.0 s while still holding; stiff from 2.75 s
    truth = [1] * 8 + [0] * 8
    stiff = "c" * 11 + "s" * 5
    m = case_metrics(frames(truth, stiff=stiff))
    assert [e.t for e in m.stiffen] == [2.0]
    assert m.stiffen_latency_s == pytest.approx(0.75)


def test_release_is_no_stiffen_onset_and_a_missed_stiffening_is_none():
    truth = [1] * 4 + [0] * 4
    released = case_metrics(frames(truth, stiff="c" * 8, gamma=[1.0] * 4 + [0.0] * 4))
    assert released.stiffen == []
    never = case_metrics(frames(truth, stiff="c" * 8))
    assert len(never.stiffen) == 1 and never.stiffen[0].latency_s is None and never.stiffen_latency_s is None


def test_regain_latency_from_the_start_of_an_intentional_period_to_the_first_compliant_frame():
    # touching throughout; unintentional 0-1 s, intentional from 1.0 s, compliant from 1.5 s
    truth = [0] * 4 + [1] * 8
    m = case_metrics(frames(truth, stiff="s" * 6 + "c" * 6))
    assert [(e.t, e.kind) for e in m.regain] == [(1.0, "attention")]
    assert m.regain_latency_s == pytest.approx(0.5)
    # the touch itself starting the intentional period is a regain of kind "touch"
    m2 = case_metrics(frames(truth, stiff="s" * 6 + "c" * 6, gamma=[0.0] * 4 + [1.0] * 8))
    assert [e.kind for e in m2.regain] == ["touch"]


def test_ee_travel_only_while_unintentional_and_invalid_fraction():
    truth = [1, 1, 1, 0, 0, 0]
    ee_x = [0.0, 0.1, 0.2, 0.2, 0.25, 0.3]   # 0.2 m while intentional, 0.1 m after
    m = case_metrics(frames(truth, ee_x=ee_x, valid=[True, False, True, True, False, False]))
    assert m.ee_travel_unintentional_m == pytest.approx(0.1)
    assert m.invalid_fraction == pytest.approx(0.5)


def test_end_s_bounds_the_last_frame():
    m = case_metrics(frames([0, 0, 0], stiff="ccc"), end_s=0.5)
    assert m.unsafe_follow_s == pytest.approx(0.5)   # the last frame at 0.5 s holds for no time


def test_truth_from_script_finds_distraction_onsets_and_returns_of_attention():
    script = (Script(0, task_pois=("tool_tip", "workpiece", "screen"), variability=0.0)
              .at(0.0).stand_at((1.2, -0.3), yaw=3.0).look_at("workpiece")
              .at(0.5).reach("right", "right_wrist", duration=1.0)
              .at(1.6).grasp("right")
              .at(2.0).guide("right", velocity=(0.01, 0.0, 0.0), duration=6.0)
              .at(3.0).glance("screen", duration=0.5)      # a glance at a task point: still intentional
              .at(4.0).look_away("left")                   # distraction onset while guiding
              .at(5.5).look_at("tool_tip")                 # attention returns
              .at(7.0).release("right")                    # the touch ends: no onset
              .at(7.5).look_away("up")
              .end_at(9.0))
    truth = Truth.from_script(script, 9.0)
    assert [(round(i.start_s, 6), round(i.end_s, 6), i.intentional) for i in truth.intervals] == [
        (0.0, 1.6, False), (1.6, 4.0, True), (4.0, 5.5, False), (5.5, 7.0, True), (7.0, 9.0, False)]
    assert truth.stiffen_onsets == (4.0,)
    assert [(g.t, g.kind) for g in truth.regains] == [(1.6, "touch"), (5.5, "attention")]
    for t in np.arange(0.0, 9.0, 0.05):
        inside = next(i for i in truth.intervals if i.start_s <= t < i.end_s)
        assert inside.intentional == script.intent(t), t


def test_summary_statistics():
    s = mean_ci([1.0, 2.0, 3.0])
    assert s["mean"] == pytest.approx(2.0) and s["ci95"][0] == pytest.approx(2.0 - 4.303 / math.sqrt(3), rel=1e-3)
    assert mean_ci([5.0])["ci95"] is None and mean_ci([])["mean"] is None
    r = rate_ci([True, False, False, False])
    assert r["rate"] == 0.25 and 0.0 < r["ci95"][0] < 0.25 < r["ci95"][1] < 1.0
    for n in range(1, 60):  # the rate inside its interval, exactly 0 and 1 at the ends
        for k in (0, n // 3, n):
            low, high = rate_ci([True] * k + [False] * (n - k))["ci95"]
            assert low <= k / n <= high and (k or low == 0.0) and (k < n or high == 1.0)
    stats = latency_stats([0.2, 0.4, 0.6, None])
    assert stats["missed"] == 1 and stats["median_s"] == pytest.approx(0.4) and stats["p95_s"] is None
    assert stats["detected_median_s"] == pytest.approx(0.4)


def test_latency_events_the_episode_end_cut_off_are_censored_not_missed():
    from demo.sweep.summary import _latency_stats

    def pair(events):
        return Pair(0, "none", {}, {"case1": {"stiffen": events}})

    late = [[19.5, None, "onset"]]             # 0.5 s before the end of a 20 s episode: no answer due yet
    early = [[12.0, None, "onset"]]            # 8 s before the end: a real miss
    answered = [[19.5, 0.25, "onset"], [3.0, 0.5, "onset"]]
    stats = _latency_stats([pair(late + early + answered)], "case1", "stiffen", end_s=20.0)
    assert (stats["events"], stats["missed"], stats["censored"]) == (3, 1, 1)
    assert stats["median_s"] == pytest.approx(0.5)
    plain = _latency_stats([pair(late + early + answered)], "case1", "stiffen")  # no episode length: no censoring
    assert (plain["events"], plain["missed"], plain["censored"]) == (4, 2, 0)


def test_latency_events_of_periods_shorter_than_the_design_delay_are_censored_answered_or_not():
    from demo.sweep.summary import _latency_stats

    def pair(events):
        return Pair(0, "none", {}, {"case1": {"regain": events}})

    short = [[5.0, None, "touch", 0.6], [8.0, None, "touch", 0.8]]   # the script ended them within 1 s
    quick = [[9.0, 0.25, "touch", 0.9]]                               # answered, but as short: censored too
    long = [[2.0, None, "touch", 3.0], [12.0, 0.5, "touch", 2.0], [15.0, 0.75, "attention", 1.5],
            [17.0, None, "touch", 2.5]]
    stats = _latency_stats([pair(short + quick + long)], "case1", "regain", end_s=20.0)
    assert (stats["events"], stats["missed"], stats["censored"]) == (4, 2, 3)
    assert stats["median_s"] == pytest.approx(0.75)   # 0.5, 0.75, missed, missed
    # the same events without the censoring: 0.25, 0.5, 0.75 and four missed: the median is missed
    g = goals([Pair(0, "none", {"case1": {**_base_row(), "false_stop_s": 0.0}, "case2": _base_row()},
                    {"case1": {"regain": short + quick + long, "stiffen": []}, "case2": {"regain": [], "stiffen": []}})],
              end_s=20.0)["regain_latency_case1"]
    assert g["median_s"] == pytest.approx(0.75) and g["censored"] == 3
    assert g["median_with_censored_s"] is None
    # the periods come from case_metrics: an intentional period of 0.5 s, touched throughout
    m = case_metrics(frames([0] * 4 + [1, 1] + [0] * 4))
    assert [(e.t, e.period_s) for e in m.regain] == [(1.0, pytest.approx(0.5))]
    assert m.regain[0].to_list() == [1.0, None, "attention", 0.5]


def _base_row():
    return {"unsafe_follow_pushed_excess_s": 0.0, "tool_workpiece_contact": 0, "errors": 0, "peak_force_n": 50.0,
            "false_stop_s": 0.0}


def _pair(episode, c1, c2, kinds=("guide",)):
    base = {"unsafe_follow_pushed_excess_s": 0.0, "tool_workpiece_contact": 0, "errors": 0, "peak_force_n": 50.0,
            "false_stop_s": 0.0}
    rows = {"case1": {**base, **c1}, "case2": {**base, **c2}}
    details = {c: {"kinds": list(kinds), "stiffen": [[1.0, 0.5, "onset"]], "regain": [[2.0, 0.8, "attention"]],
                   "intentional_s": 10.0} for c in rows}
    return Pair(episode, "none", rows, details)


def test_goals_judge_each_definition():
    ok = [_pair(0, {"unsafe_follow_pushed_excess_s": 0.1}, {"unsafe_follow_pushed_excess_s": 10.0},
                kinds=("distracted",)),
          _pair(1, {"peak_force_n": 80.0}, {"peak_force_n": 90.0}, kinds=("bump",))]
    g = goals(ok, throughput=20.0, nominal=ok)
    assert all(goal["met"] for goal in g.values()), g
    bad = [_pair(0, {"unsafe_follow_pushed_excess_s": 1.0, "tool_workpiece_contact": 1, "errors": 2,
                     "false_stop_s": 4.0},
                 {"unsafe_follow_pushed_excess_s": 10.0}, kinds=("distracted",)),
           _pair(1, {"peak_force_n": 95.0}, {"peak_force_n": 90.0}, kinds=("bump",))]
    g = goals(bad, throughput=10.0, nominal=bad)
    assert g["pushed_excess_case1_over_case2"]["value"] == pytest.approx(1.0 / 10.0)
    for name in ("pushed_excess_case1_over_case2", "workpiece_hit_case1_not_case2", "crashed_episodes",
                 "workpiece_hit_rate_distracted_case1",
                 "bump_peak_force_case1_above_case2", "false_stop_fraction_case1_no_fault", "throughput_pairs_per_min"):
        assert g[name]["met"] is False, name
    assert g["false_stop_fraction_case1_no_fault"]["value"] == pytest.approx(4.0 / 20.0)
    crashed = goals(ok, throughput=20.0, nominal=ok, crashed_pairs=1)["crashed_episodes"]  # no rows, yet crashed
    assert crashed["met"] is False and crashed["value"] == 1 and crashed["pairs_without_rows"] == 1
    assert goals([], crashed_pairs=2)["crashed_episodes"]["met"] is False


def test_the_bump_goal_says_how_much_higher_case1_pushes_paired_by_episode():
    pairs = [_pair(0, {"peak_force_n": 95.0}, {"peak_force_n": 90.0}, kinds=("bump",)),
             _pair(1, {"peak_force_n": 60.0}, {"peak_force_n": 80.0}, kinds=("bump",)),
             _pair(2, {"peak_force_n": 500.0}, {"peak_force_n": 10.0})]  # no bump: not counted
    g = goals(pairs, throughput=None, nominal=None)["bump_peak_force_case1_above_case2"]
    assert g["value"] == 1 and g["bump_episodes"] == 2 and g["episodes"] == [0]
    assert g["mean_difference_n"]["mean"] == pytest.approx((5.0 - 20.0) / 2) and g["mean_difference_n"]["n"] == 2


def test_the_bump_goal_pairs_the_cases_of_each_fault_not_of_each_episode():
    # keyed by the episode alone, every fault's pair was compared with the last fault's forces:
    # the page's 700 pairs said 112 of 224 where 153 of 224 are higher
    from dataclasses import replace

    first = _pair(3, {"peak_force_n": 95.0}, {"peak_force_n": 90.0}, kinds=("bump",))
    second = replace(_pair(3, {"peak_force_n": 60.0}, {"peak_force_n": 80.0}, kinds=("bump",)), fault="gaze_loss")
    g = goals([first, second], throughput=None, nominal=None)["bump_peak_force_case1_above_case2"]
    assert g["value"] == 1 and g["bump_episodes"] == 2 and g["largest_excess_n"] == pytest.approx(5.0)
    assert g["mean_difference_n"]["mean"] == pytest.approx((5.0 - 20.0) / 2)
    third = replace(_pair(3, {"peak_force_n": 70.0}, {"peak_force_n": 50.0}, kinds=("bump",)), fault="camera_drop")
    g = goals([first, second, third], throughput=None, nominal=None)["bump_peak_force_case1_above_case2"]
    # an episode is named once; the pairs say which fault each higher push ran under
    assert g["episodes"] == [3]
    assert g["pairs"] == [{"episode": 3, "fault": "none"}, {"episode": 3, "fault": "camera_drop"}]


def test_goal_figures_print_rounded_whatever_their_nesting():
    from demo.sweep.summary import format_figure

    figure = {"mean": 33.41234, "ci95": [15.92918004, 50.86602124], "n": 53, "episodes": [1, 2]}
    assert format_figure(figure) == "{mean 33.4, ci95 [15.9, 50.9], n 53, episodes [1, 2]}"
    assert format_figure(None) == "none"


def test_the_workpiece_hit_rate_counts_only_distraction_episodes_with_case2_beside_it():
    pairs = [_pair(0, {"tool_workpiece_contact": 1}, {"tool_workpiece_contact": 1}, kinds=("guide", "distracted")),
             *[_pair(i, {}, {"tool_workpiece_contact": 1}, kinds=("distracted",)) for i in range(1, 10)],
             _pair(10, {"tool_workpiece_contact": 1}, {"tool_workpiece_contact": 1}, kinds=("guide",))]
    g = goals(pairs, throughput=None, nominal=None)["workpiece_hit_rate_distracted_case1"]
    assert g["distracted_episodes"] == 10 and g["value"] == pytest.approx(0.1) and g["case2_value"] == pytest.approx(1.0)
    assert g["ci95"][0] < 0.1 < g["ci95"][1] and g["met"] is False
    g = goals(pairs[1:], throughput=None, nominal=None)["workpiece_hit_rate_distracted_case1"]
    assert g["value"] == 0.0 and g["met"] is True
    assert goals(pairs[10:], throughput=None, nominal=None)["workpiece_hit_rate_distracted_case1"]["met"] is None
