"""Inputs with identity and age, checked in the robot-agnostic pipeline (a real robot's sensor
layer uses the same checks as the simulation's perception)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from pipeline.decision import arm_compliant
from pipeline.freshness import FreshnessCheck, stale


def test_a_frame_seen_before_or_too_old_is_refused_with_the_reason():
    check = FreshnessCheck("camera frame", max_age_s=0.5)
    assert check.refusal(1, capture_t=10.0, now=10.1) == ""
    check.used(1)
    assert check.refusal(1, capture_t=10.0, now=10.35) == "camera frame 1 seen before"  # frozen driver
    assert check.refusal(2, capture_t=10.0, now=10.75) == "camera frame 0.75 s old"  # a late queue
    check.used(5)
    assert check.refusal(4, capture_t=10.7, now=10.75) == "camera frame 4 older than the last used (5)"
    assert check.refusal(6, capture_t=math.nan, now=10.75).endswith("nan s old")  # no stamp: refused
    assert check.refusal(6, capture_t=10.7, now=10.75) == ""
    check.reset()
    assert check.refusal(1, capture_t=20.0, now=20.0) == ""
    with pytest.raises(ValueError, match="max_age_s"):
        FreshnessCheck("pads", 0.0)


def test_a_pad_of_an_arm_that_stopped_refreshing_is_stale():
    capture = np.array([9.9, 9.9, 9.0, np.nan])  # two pads of a live arm, one of a dead bus, one never read
    np.testing.assert_array_equal(stale(capture, now=10.0, max_age_s=0.8), [False, False, True, True])


@pytest.mark.parametrize("intentional", [True, False])
@pytest.mark.parametrize("touched", [True, False])
@pytest.mark.parametrize("arrived", [True, False])
def test_the_decision_yields_only_to_a_fresh_intentional_touch(intentional, touched, arrived):
    assert arm_compliant(True, intentional, touched, arrived) is (intentional and touched and arrived)
    assert arm_compliant(False, intentional, touched, arrived) is touched  # the pads alone


@pytest.mark.parametrize("doubt", [math.nan, None, "true", np.nan])
def test_doubt_is_no_yes(doubt):
    # bool(nan) is True: a NaN touch (the pads unknown) passed as `touched` would have yielded
    assert arm_compliant(True, True, doubt, True) is False
    assert arm_compliant(True, doubt, True, True) is False
    assert arm_compliant(False, True, doubt) is False
    assert arm_compliant(doubt, False, True, True) is False  # a safety stop in doubt stays on
    assert arm_compliant(np.False_, False, np.float64(1.0)) is True  # numpy's yes and no are plain ones


def test_implausible_stamps_never_raise_through_the_fail_safe_path():
    from pipeline.runtime import IntentionRecognizer
    from pipeline.smoothing import MovingWindowSmoother

    class Stray:  # not an Observation, with a time of its own
        t = 1e300

    rec = IntentionRecognizer(type("One", (), {"predict_one": lambda self, x: 1})(), "all", None)
    assert rec.update(Stray()).problem.startswith("error: TypeError")
    assert rec.refuse(1e16, "x").intentional is False and rec.smoother.last_t is None  # not in the window
    with pytest.raises(ValueError, match="must be in seconds"):
        MovingWindowSmoother().update(1.6262042815e18, 1)


def test_a_reading_captured_after_now_is_refused():
    # a clock ahead, or a stamp from another clock: a bus that stopped refreshing would look fresh
    check = FreshnessCheck("camera frame", max_age_s=0.5)
    assert check.refusal(2, capture_t=110.0, now=10.0).startswith("camera frame captured 100 s after now")
    assert "after now" in check.refusal(2, capture_t=math.inf, now=10.0)
    assert check.refusal(2, capture_t=10.0 + 1e-9, now=10.0) == ""  # rounding of one clock is no skew
    np.testing.assert_array_equal(stale([100.0, 10.0, np.nan, -np.inf, np.inf], now=10.0, max_age_s=0.8),
                                  [True, False, True, True, True])


@pytest.mark.parametrize("seq", [math.nan, None, "7", 5.5, True, math.inf])
def test_a_sequence_number_that_is_not_a_whole_number_is_refused(seq):
    check = FreshnessCheck("camera frame", max_age_s=0.5)
    check.used(5)
    assert "not a whole number" in check.refusal(seq, capture_t=10.0, now=10.1)
    with pytest.raises(ValueError, match="whole number"):
        check.used(seq)
    assert check.refusal(np.int64(6), 10.0, 10.1) == "" and check.refusal(6.0, 10.0, 10.1) == ""
